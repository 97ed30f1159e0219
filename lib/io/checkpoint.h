// Checkpoints: the whole State of a run in one HDF5 file, so a run can go
// on bitwise where it stopped (`screwdem run --resume`), or a sweep can start
// every speed from one settled bed (`screwdem run --from settled.h5`).
//
// Layout of checkpoint.h5 (and settled.h5), SI units:
//   /  attributes   format = "screwdem checkpoint", version = "2",
//                   kind = periodic | final | settled, scene_name,
//                   scene_hash, bed_hash (FNV-1a 64 of the normalised resolved
//                   scene text, hex; see scene_hash() and bed_hash()), threads,
//                   attributes_checksum (of the attributes before it)
//   /scene/resolved                       the resolved scene text (to name a difference)
//   /state/{time, phase_start, max_displacement2}        f64 [1]
//   /state/{step, next_id, rebuilds, phase, detached, rebuild_needed}  u64 [1]
//   /state/rng                            std::mt19937_64 state as text (operator<<)
//   /particles/<field>                    every field of particle_fields.h, in slot
//                                         order: [N] or [N, 3]
//   /bodies/{angle [B], rotation [B, 9] (row-major world_from_body),
//            angular_velocity, force, torque [B, 3]}
//   /contacts/pairs/{offset [N+1], partner [P], history [P or 0, 3]}
//   /contacts/walls/{offset [N+1], part [W], history [W or 0, 3]}
//   /contacts/carry/{pair_keys, pair_values, wall_keys, wall_values}
//                                         the Verlet lists verbatim (as the last
//                                         rebuild made them, with their histories)
//                                         and the id-keyed carry when detached
//   /fills/{inserted u64, next_batch f64} [F]
//   /ledger/{inserted, discharged, lost}  u64 [1]
//   /discharges/{id u64, time f64, outlet i32, mass f64} [D]
//   /job/{settle_time, run_start, wall_time} f64 [1], /job/particle_steps u64 [1]
// Every dataset carries an attribute `checksum`: FNV-1a 64 (hex) of its values
// as stored (native byte order, row after row; text: its bytes). Reading
// verifies each one and refuses a checkpoint whose values do not match,
// naming the file and the dataset; every size is checked against the file's
// size and the other datasets' counts before anything is allocated. Version 1
// files (before the checksums) are read unverified, with a note saying so.
// Written to a temporary file, fsync'ed, then renamed over the old one, so a
// kill or a full disk during the write leaves the previous checkpoint whole.
#pragma once

#include <cstdint>
#include <string>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// The run job's own counters, saved so a resumed run writes the same summary.
struct JobCounters {
  double settle_time = -1;           ///< s when the settle phase ended (-1: not yet)
  double run_start = -1;             ///< s when the bodies started moving (-1: not yet)
  std::uint64_t particle_steps = 0;  ///< particle-steps computed so far
  double wall_time = 0;              ///< s of wall time so far
};

/// What a checkpoint holds.
struct Checkpoint {
  State state;
  JobCounters job;
  std::string kind;  ///< periodic, final or settled
  std::string scene_name;
  std::string scene_hash, bed_hash;  ///< hex
  std::string resolved_text;
  int threads = 0;  ///< threads of the run that wrote it
  std::string warning;  ///< why its contents are not verified (format version 1), empty if they are
};

/// Hash of the scene for --resume: the resolved text with what cannot change
/// a result left out ([scene] threads, [output] checkpoint_interval and
/// checkpoint_at_settle). FNV-1a 64, hex.
std::string scene_hash(const Scene& scene);
/// Hash of the bed for --from: as scene_hash(), and also without the scene's
/// name, the speeds ([feeder] rpm and sense, [[walls]] motion rpm), the run
/// duration ([run] duration) and everything about output ([output],
/// [measure]). Two scenes with equal bed hashes have the same particles,
/// materials, contact laws, walls, fills, outlets, time step and settling.
std::string bed_hash(const Scene& scene);

/// Write `state` and `job` for `scene` to `path` atomically (path.tmp, fsync,
/// rename). `kind`: periodic, final or settled. Throws Error naming the path.
void write_checkpoint(const std::string& path, const Scene& scene, const State& state,
                      const JobCounters& job, int threads, const std::string& kind);

/// Read a checkpoint. Throws Error naming the path if it is missing, not a
/// checkpoint, incomplete, or damaged (a checksum or a size that does not
/// match, naming the dataset). A version 1 checkpoint is read unverified and
/// its `warning` says so (also printed to stderr as a note).
Checkpoint read_checkpoint(const std::string& path);

/// Refuse (Error naming `path` and the first line that differs) a checkpoint
/// of another scene than `scene`, for --resume; and one whose state does not
/// fit the scene (bodies, fills, particle types, contact lists), naming `path`.
void check_same_scene(const Checkpoint& c, const Scene& scene, const std::string& path);

/// Refuse a checkpoint whose bed differs from `scene`'s (bed_hash), or whose
/// bodies have already turned, for --from. Then make the state `scene`'s:
/// body poses at the saved angles with `scene`'s speeds; and refuse it, naming
/// `path`, when the state does not fit the scene.
void adopt_bed(Checkpoint& c, const Scene& scene, const std::string& path);

}  // namespace screwdem
