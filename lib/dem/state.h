// The mutable state of a run (MuJoCo's mjData): everything a step changes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "dem/contact_lists.h"
#include "dem/particles.h"
#include "geometry/body.h"

namespace screwdem {

/// Phases of a run: particles are created (fill), come to rest with the
/// bodies still (settle), then the bodies move (run).
enum class Phase : int { fill = 0, settle = 1, run = 2, done = 3 };
const char* phase_name(Phase p);

/// A particle that left through an outlet.
struct DischargeRecord {
  std::uint64_t id;
  double time;      ///< s
  int outlet;       ///< index into Scene::outlets
  double mass;      ///< kg
};

/// Counters that prove particles are conserved:
/// inserted = in the domain + discharged + lost.
struct ParticleLedger {
  std::uint64_t inserted = 0;
  std::uint64_t discharged = 0;
  std::uint64_t lost = 0;  ///< left the domain elsewhere than an outlet (a leak)
};

/// Everything that changes during a run.
struct State {
  Particles particles;
  double time = 0;          ///< s
  std::uint64_t step = 0;
  Phase phase = Phase::fill;
  double phase_start = 0;   ///< s, when the current phase began
  std::vector<BodyPose> poses;  ///< one per Scene::bodies

  // contacts: lists are valid unless `detached` (then history is in carry)
  PairList pairs;
  WallList walls;
  HistoryCarry carry;
  bool detached = true;
  /// Particles removed or inserted since the last rebuild leave the lists
  /// numbered by the slots they had then: list_slot[i] is particle i's slot
  /// in the lists (kNewSlot: inserted since). Empty when lists and particles
  /// agree, which they do between steps. The next rebuild carries the
  /// histories across through it (neighbours.h).
  std::vector<std::uint32_t> list_slot;
  static constexpr std::uint32_t kNewSlot = 0xffffffffu;
  /// The lists describe the current particles: forces and measurements may read them.
  bool lists_current() const { return !detached && list_slot.empty(); }
  bool rebuild_needed = true;
  double max_displacement2 = 0;  ///< m^2, largest squared move since the last rebuild
  std::uint64_t rebuilds = 0;

  // sources and sinks
  std::uint64_t next_id = 0;
  std::vector<std::uint64_t> fill_inserted;  ///< per Scene::fills
  std::vector<double> fill_next_batch;       ///< s, per Scene::fills (pour)
  std::vector<DischargeRecord> discharges;   ///< all so far, in order
  ParticleLedger ledger;
  Random rng{1};

  // wall loads, for the drive torque: per body, world frame, about its axis origin
  std::vector<Vec3> body_force;   ///< N, force of the particles on the body
  std::vector<Vec3> body_torque;  ///< N m
};

}  // namespace screwdem
