#include "app/task_queue.h"

namespace screwdem {

TaskQueue::TaskQueue(const SweepPlan& plan, const std::vector<bool>& selected,
                     const std::vector<bool>& finished)
    : plan_(plan),
      states_(plan.tasks.size(), State::waiting),
      in_(plan.tasks.size(), false),
      messages_(plan.tasks.size()) {
  for (std::size_t t = 0; t < plan.tasks.size(); ++t) {
    if (!selected[t]) continue;
    in_[t] = true;
    if (plan.tasks[t].bed >= 0) in_[static_cast<std::size_t>(plan.tasks[t].bed)] = true;
  }
  for (std::size_t t = 0; t < plan.tasks.size(); ++t) {
    if (!in_[t]) continue;
    ++total_;
    if (finished[t])
      states_[t] = State::skipped;
    else
      ++waiting_;
  }
}

bool TaskQueue::can_start(std::size_t t) const {
  if (stopped_ || !in_[t] || states_[t] != State::waiting) return false;
  const int bed = plan_.tasks[t].bed;
  if (bed < 0) return true;
  const State b = states_[static_cast<std::size_t>(bed)];
  return b == State::done || b == State::skipped;
}

int TaskQueue::ready() const {
  int n = 0;
  for (std::size_t t = 0; t < plan_.tasks.size(); ++t) n += can_start(t);
  return n;
}

std::optional<int> TaskQueue::next() {
  for (std::size_t t = 0; t < plan_.tasks.size(); ++t) {
    if (!can_start(t)) continue;
    states_[t] = State::running;
    --waiting_;
    ++running_;
    return static_cast<int>(t);
  }
  return std::nullopt;
}

void TaskQueue::finish(int task, bool ok, const std::string& message) {
  const auto t = static_cast<std::size_t>(task);
  if (states_[t] != State::running) return;
  --running_;
  messages_[t] = message;
  if (!ok && stopped_) {
    // stopped with the sweep: not failed, it continues from its checkpoint
    states_[t] = State::waiting;
    return;
  }
  states_[t] = ok ? State::done : State::failed;
  if (ok || !plan_.tasks[t].is_bed()) return;
  for (int r : plan_.tasks[t].runs) {
    const auto c = static_cast<std::size_t>(r);
    if (!in_[c] || states_[c] != State::waiting) continue;
    states_[c] = State::failed;
    messages_[c] = "its bed " + plan_.tasks[t].name + " failed";
    --waiting_;
  }
}

void TaskQueue::stop() {
  stopped_ = true;
  for (std::size_t t = 0; t < states_.size(); ++t)
    if (in_[t] && states_[t] == State::waiting)
      messages_[t] = "not started (the sweep was stopped)";
  waiting_ = 0;  // what waits now is not started; settled once the running end
}

int TaskQueue::count(State s) const {
  int n = 0;
  for (std::size_t t = 0; t < states_.size(); ++t) n += in_[t] && states_[t] == s;
  return n;
}

}  // namespace screwdem
