// Which task runs next: beds before the cases that start from them, in
// plan order, each handed out once. A bed that fails fails its cases.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/sweep_plan.h"

namespace screwdem {

class TaskQueue {
 public:
  enum class State { waiting, running, done, failed, skipped };

  /// `selected`: the tasks to run (a case pulls in its bed); `finished`:
  /// those done before (skipped).
  TaskQueue(const SweepPlan& plan, const std::vector<bool>& selected,
            const std::vector<bool>& finished);

  /// The next task that can start now, marked running; nullopt when none
  /// can (all handed out, or the rest wait for a bed that is running).
  std::optional<int> next();
  /// Tasks that could start now.
  int ready() const;
  /// A running task ended. A failed bed fails the cases that need it; a
  /// task that fails after stop() (it was stopped) goes back to waiting.
  void finish(int task, bool ok, const std::string& message);
  /// No task waits or runs.
  bool settled() const { return waiting_ == 0 && running_ == 0; }
  bool stopped() const { return stopped_; }
  /// Hand nothing more out (a stop signal); settled once the running end.
  void stop();

  State state(int task) const { return states_[static_cast<std::size_t>(task)]; }
  const std::string& message(int task) const { return messages_[static_cast<std::size_t>(task)]; }
  bool takes_part(int task) const { return in_[static_cast<std::size_t>(task)]; }
  int running() const { return running_; }
  int count(State s) const;
  /// Tasks that take part (selected, or a selected case's bed).
  int total() const { return total_; }

 private:
  bool can_start(std::size_t task) const;
  const SweepPlan& plan_;
  std::vector<State> states_;
  std::vector<bool> in_;
  std::vector<std::string> messages_;
  int waiting_ = 0, running_ = 0, total_ = 0;
  bool stopped_ = false;
};

}  // namespace screwdem
