// One task's folder in the sweep's output (cases/NAME, beds/NAME): its
// scene file, and what is there already, which says how the task starts:
// skipped when finished, resumed from its checkpoint when stopped, started
// from its bed's settled.h5, or run from the start.
#pragma once

#include <string>
#include <vector>

#include "app/sweep_plan.h"

namespace screwdem {

struct TaskStart {
  enum class How { skip, fresh, resume, from_bed };
  How how = How::fresh;
  std::string dir;         ///< the task's folder
  std::string scene_file;  ///< dir/scene.toml
  std::string settled;     ///< from_bed: the bed's settled.h5
  std::string log;         ///< dir/run.log, the child's output
  std::string progress;    ///< dir/progress, the child's fraction done
  /// "skip (finished)", "resume from t = ...", "from bed ...", "run"
  std::string describe() const;
};

/// The task's folder under `out`.
std::string task_dir(const SweepPlan& plan, int task, const std::string& out);

/// Whether the task finished: summary.json says completed (and a bed has
/// its settled.h5).
bool task_finished(const SweepPlan& plan, int task, const std::string& out);

/// Make the folder and its scene file, and say how the task starts. Throws
/// Error when the folder holds another sweep's task (its scene differs), or
/// a case's bed has not finished.
TaskStart prepare_task(const SweepPlan& plan, int task, const std::string& out);

/// The `screwdem run` command line of a prepared task.
std::vector<std::string> run_command(const std::string& screwdem, const TaskStart& start,
                                     int threads);

/// An advisory lock on a file (flock), held while the object lives.
class FileLock {
 public:
  /// wait = false: throws Error when another process holds it.
  FileLock(const std::string& path, bool exclusive, bool wait, const std::string& what);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace screwdem
