// The sweep's progress: tasks done, running and failed, the fraction of the
// estimated work done (each running case's own fraction read from its
// progress file) and the time left at the rate of this session.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "app/sweep_plan.h"
#include "app/task_queue.h"

namespace screwdem {

class SweepProgress {
 public:
  /// `live`: rewrite one line on a terminal (stderr); else print a line at
  /// most once a minute, and at every call of event().
  SweepProgress(const SweepPlan& plan, const TaskQueue& queue, bool live);

  /// Called often: redraws the line when due. `running`: the progress files
  /// of the tasks running now.
  void tick(const std::vector<std::pair<int, std::string>>& running);
  /// A task started or ended: `line` printed on stdout (then the live line again).
  void event(const std::string& line, const std::vector<std::pair<int, std::string>>& running);
  /// Clear the live line.
  void finish();
  /// The progress line now.
  std::string line(const std::vector<std::pair<int, std::string>>& running) const;

 private:
  double done_work(const std::vector<std::pair<int, std::string>>& running) const;
  const SweepPlan& plan_;
  const TaskQueue& queue_;
  bool live_;
  bool drawn_ = false;
  double total_work_ = 0, start_work_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

/// "1 h 05 min", "42 s".
std::string format_duration(double seconds);

}  // namespace screwdem
