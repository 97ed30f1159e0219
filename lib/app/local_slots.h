// The tasks this process runs at once, each as a `screwdem run` child in
// its own folder, with a lock on the folder so that no two processes (two
// job-array elements, say) run the same task.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/child_process.h"
#include "app/sweep_plan.h"
#include "app/task_folder.h"

namespace screwdem {

/// How a task ended: ok, and a line for the log ("continuous, 812 particles/s ...").
struct TaskResult {
  int task = -1;
  bool ok = false;
  std::string message;
};

/// A line saying what a finished task's summary.json reports.
TaskResult read_task_result(const SweepPlan& plan, int task, const std::string& out);

class LocalSlots {
 public:
  /// `wait_for_locks`: a task locked by another process is waited for (job
  /// arrays) rather than refused.
  LocalSlots(const SweepPlan& plan, std::string out, std::string screwdem, int threads,
             bool wait_for_locks);
  ~LocalSlots();

  /// Start a task. Returns its result at once when it does not run here (it
  /// finished before, or it cannot start); else nullopt, and poll() reports it.
  /// `threads` > 0: this task's threads instead of the default.
  std::optional<TaskResult> start(int task, std::string* how = nullptr, int threads = 0);
  /// Tasks that ended since the last call.
  std::vector<TaskResult> poll();
  /// Ask every running task to stop (it writes a checkpoint).
  void terminate_all();
  int running() const { return static_cast<int>(running_.size()); }
  int threads() const { return threads_; }
  /// Threads of the tasks running now.
  int threads_in_use() const;
  /// The progress files of the running tasks, by task.
  std::vector<std::pair<int, std::string>> progress_files() const;

 private:
  struct Running {
    int task;
    int threads;
    TaskStart start;
    std::unique_ptr<FileLock> lock;
    std::unique_ptr<ChildProcess> child;
  };
  const SweepPlan& plan_;
  std::string out_, screwdem_;
  int threads_;
  bool wait_for_locks_;
  std::vector<Running> running_;
};

}  // namespace screwdem
