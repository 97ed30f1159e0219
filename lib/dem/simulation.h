// One run: a Scene, its State, and the step as a flat list of named stages.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/cell_grid.h"
#include "dem/forces.h"
#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// The stages of a step, in order, for the wall-time breakdown.
enum class Stage { integrate, bodies, sinks_sources, neighbours, forces, phases };
inline constexpr int kStages = 6;
const char* stage_name(Stage s);
/// Wall time spent in each stage since the Simulation was made, s.
using StageTimes = std::array<double, kStages>;

/// Why a saved state (a checkpoint's) does not fit `scene`, empty if it does:
/// the counts of bodies and fills, the particle types, and the contact lists
/// (ordered, in range, with their histories), all that a step indexes by.
std::string saved_state_problem(const Scene& scene, const State& state);

/// Drives a State through the phases fill -> settle -> run -> done.
class Simulation {
 public:
  /// `threads` = 0 uses the scene's setting (0 there: all cores).
  explicit Simulation(const Scene& scene, int threads = 0);
  /// Continue from a saved state (a checkpoint): `state` is adopted as it is,
  /// lists, tangential histories, forces and all, and nothing is recomputed,
  /// so the next step() is bitwise the step the saved run would have taken
  /// (with the same thread count). Throws Error when `state` does not fit
  /// `scene` (bodies, fills, particle types, wall parts).
  Simulation(const Scene& scene, State state, int threads);

  /// Advance one time step (see step() in simulation.cpp for the stages).
  void step();
  /// Step until `time` (s), whatever the phase (tests and tools; a job
  /// steps until done()).
  void run_until(double time);

  bool done() const { return state_.phase == Phase::done; }
  const Scene& scene() const { return scene_; }
  const State& state() const { return state_; }
  State& state() { return state_; }
  /// The threads asked for (the most a step uses).
  int threads() const { return threads_; }
  /// The threads a step uses now: fewer for small systems, one per
  /// kParticlesPerThread particles, so a thread is never woken for too little
  /// work. A function of the particle count only, so runs stay reproducible.
  int active_threads() const;
  static constexpr std::size_t kParticlesPerThread = 2000;
  /// Wall time each stage of step() has taken so far (this object's steps), s:
  /// where a run's time goes, like LIGGGHTS's timing breakdown.
  const StageTimes& stage_times() const { return stage_times_; }
  /// Mean kinetic energy per particle at the last settle check, J.
  double last_kinetic_energy_per_particle() const { return last_ke_; }

  /// Add a particle now (tests, restarts, tools); call refresh() after the
  /// last one so that the next step starts from forces of the new state.
  void add_particle(int type, const Vec3& position, const Vec3& velocity,
                    const Vec3& angular_velocity = Vec3::Zero());
  /// Rebuild neighbour lists and forces for the state as it is now (after
  /// particles or the state were edited from outside). Throws Error naming
  /// the particle when a position, velocity or force is not finite; warns
  /// (once per particle) when a particle overlaps a wall by more than
  /// kDeepOverlapFraction of its radius.
  void refresh();
  /// Overlap with a wall, as a fraction of the radius, above which a particle
  /// added or restored gets a warning: no fill places one there, and the
  /// Hertz energy it stores throws it out fast.
  static constexpr double kDeepOverlapFraction = 0.5;
  /// The warnings given so far (each also printed on stderr).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void set_up(int threads);
  void start_phase(Phase phase);
  void advance_phase();
  void move_bodies();
  void check_state(const char* stage) const;
  void warn_deep_wall_overlaps();

  const Scene& scene_;
  State state_;
  CellGrid grid_;
  ForceKernel forces_;
  ForceWorkspace workspace_;
  int threads_ = 1;
  std::uint64_t settle_check_every_ = 1;
  double last_ke_ = 0;
  std::vector<std::string> warnings_;
  std::vector<std::uint64_t> warned_;  // particle ids warned about a deep overlap
  StageTimes stage_times_{};
};

/// The number of threads "0 = all cores" means here.
int resolve_threads(int requested);

}  // namespace screwdem
