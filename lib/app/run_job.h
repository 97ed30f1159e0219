// The main job: run a scene from start to end, writing its HDF5 file, XDMF
// companion, plots and summary into one output folder.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "feeder/measurements.h"
#include "io/scene_file.h"

namespace screwdem {

struct RunOptions {
  std::string out_dir = "screwdem-out";  ///< created if missing
  int threads = 0;                        ///< 0: the scene's setting
  bool progress = true;                   ///< on a terminal only
  /// Keep this file up to date with the fraction done (a sweep's progress
  /// line reads it); "": none.
  std::string progress_file;
  bool plots = true;                      ///< PNG plots (gnuplot); a failure only warns
  /// Continue the run in out_dir from out_dir/checkpoint.h5 (a run of this
  /// scene): bitwise the run that was stopped, for the same thread count,
  /// its HDF5 file cut back to the checkpoint and continued.
  bool resume = false;
  /// Start from this checkpoint instead of filling: one written before the
  /// bodies moved (settled.h5) by a scene that differs only in speeds, run
  /// duration and output (see bed_hash in io/checkpoint.h). Speeds and
  /// durations are this scene's; the output is new.
  std::string start_from;
  /// Stop as if signalled once the simulated time reaches this, s (< 0: never).
  double stop_at_time = -1;
};

/// What a run did, also written as summary.json in the output folder.
struct RunSummary {
  std::string status;  ///< "completed", "interrupted" (signal) or "failed"
  std::string message;
  std::string h5_path, xdmf_path, summary_path;
  std::vector<std::string> plots;  ///< PNG files written
  double simulated_time = 0;  ///< s
  std::uint64_t steps = 0;
  std::uint64_t particles = 0, inserted = 0, discharged = 0, lost = 0;
  double settle_time = -1;    ///< s when the settle phase ended (-1: never)
  double run_start = -1;      ///< s when the bodies started moving (-1: never)
  double wall_time = 0;       ///< s
  double particle_steps_per_second = 0;  ///< over wall_time: loading the bed and writing the results included
  /// The stepping loop alone (this invocation's steps, with the run's own
  /// sampling and checkpoints), s and particle-steps/s
  double stepping_time = 0;
  double stepping_particle_steps_per_second = 0;
  /// Where this invocation's stepping loop's time went (a resumed run's
  /// only, like stepping_time; unlike wall_time and rebuilds): each stage of
  /// a step, and "output" (sampling, snapshots, checkpoints, progress: the
  /// loop's rest), s
  std::vector<std::pair<std::string, double>> stage_times;
  std::uint64_t rebuilds = 0;  ///< neighbour list rebuilds since t = 0 (a resumed run's included)
  int threads = 1;
  // the flow at the outlet, when the scene has one and the run phase ran
  std::string regime;         ///< continuous, intermittent, stable arch, too short
  std::string regime_reason;
  double steady_from = 0, steady_to = 0;  ///< s
  double mean_flowrate = 0;               ///< particles/s over the steady period
  double mean_flowrate_kg = 0;            ///< kg/s
  double mean_flowrate_per_blade_area = 0;  ///< particles/(s m^2)
  /// Mean of the drive_torque series over the steady period (over the run
  /// phase when there is none), N m; NaN without [measure] drive_torque.
  double mean_drive_torque = std::numeric_limits<double>::quiet_NaN();
  // where this run began, when it did not begin at t = 0
  double resumed_at = -1;          ///< s, the checkpoint's time (--resume)
  double started_at = -1;          ///< s, the start_from checkpoint's time (--from)
  std::string checkpoint_path;     ///< the last checkpoint written ("": none)
  std::vector<std::string> notes;  ///< what the user should know (also on stderr)
};

/// What the measurements need to know of the feeder's screw (none without [feeder]).
ScrewContext screw_context(const SceneSetup& setup);

/// Run a scene to its end. SIGINT and SIGTERM stop it cleanly (last
/// snapshot and a checkpoint written, file closed). With
/// [output] checkpoint_interval > 0 a checkpoint.h5 is written at that
/// interval and at the end; with checkpoint_at_settle, settled.h5 when the
/// bodies start moving. An Error during the run (a NaN, say) is reported in
/// the summary after what was written is saved, then rethrown.
RunSummary run_job(const SceneSetup& setup, const RunOptions& options);
RunSummary run_job(const Scene& scene, const RunOptions& options);

}  // namespace screwdem
