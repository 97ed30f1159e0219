// The main job: run a scene from start to end, writing its HDF5 file, XDMF
// companion, plots and summary into one output folder.
#pragma once

#include <string>

#include "app/run_summary.h"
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

/// Run a scene to its end. SIGINT and SIGTERM stop it cleanly (last
/// snapshot and a checkpoint written, file closed). With
/// [output] checkpoint_interval > 0 a checkpoint.h5 is written at that
/// interval and at the end; with checkpoint_at_settle, settled.h5 when the
/// bodies start moving. A run that fails (RunFailure: a non-finite state,
/// particles lost beyond [run] max_lost_fraction; or any other Error while
/// it steps) is reported as failed in the summary after what was written is
/// saved, and the exception is rethrown.
RunSummary run_job(const SceneSetup& setup, const RunOptions& options);
RunSummary run_job(const Scene& scene, const RunOptions& options);

}  // namespace screwdem
