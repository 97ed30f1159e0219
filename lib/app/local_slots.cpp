#include "app/local_slots.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "app/run_summary_file.h"

namespace screwdem {
namespace {

namespace fs = std::filesystem;

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

TaskResult read_task_result(const SweepPlan& plan, int task, const std::string& out) {
  TaskResult r;
  r.task = task;
  const fs::path dir = task_dir(plan, task, out);
  const std::optional<RunSummaryFile> s = RunSummaryFile::read((dir / "summary.json").string());
  if (!s) {
    r.message = "no summary.json (see " + (dir / "run.log").string() + ")";
    return r;
  }
  r.ok = task_finished(plan, task, out);
  if (!r.ok) {
    const std::string why = s->text("message");
    r.message = s->text("status") + (why.empty() ? "" : ": " + why) + " (see " +
                (dir / "run.log").string() + ")";
    if (s->completed()) r.message = "completed without writing settled.h5 (did the bed settle?)";
    return r;
  }
  if (plan.tasks[static_cast<std::size_t>(task)].is_bed()) {
    r.message = "settled at t = " + format("%.3f", s->number("run_start_s")) + " s, " +
                format("%.0f", s->number("particles")) + " particles";
  } else {
    const std::string regime = s->text("regime");
    r.message = (regime.empty() ? std::string("no outlet flow measured") : regime) + ", " +
                format("%.0f", s->number("mean_flowrate_particles_per_s")) + " particles/s";
    const double torque = s->number("mean_drive_torque_N_m");
    if (std::isfinite(torque)) r.message += ", torque " + format("%.3g", torque) + " N m";
  }
  r.message += ", " + format("%.1f", s->number("wall_time_s")) + " s wall";
  return r;
}

LocalSlots::LocalSlots(const SweepPlan& plan, std::string out, std::string screwdem, int threads,
                       bool wait_for_locks)
    : plan_(plan),
      out_(std::move(out)),
      screwdem_(std::move(screwdem)),
      threads_(threads),
      wait_for_locks_(wait_for_locks) {}

LocalSlots::~LocalSlots() { terminate_all(); }

std::optional<TaskResult> LocalSlots::start(int task, std::string* how, int threads) {
  if (threads <= 0) threads = threads_;
  TaskResult failed;
  failed.task = task;
  try {
    const std::string dir = task_dir(plan_, task, out_);
    std::error_code ec;
    fs::create_directories(dir, ec);
    auto lock = std::make_unique<FileLock>((fs::path(dir) / "lock").string(), true, wait_for_locks_,
                                           dir + " is being run by another process");
    TaskStart start = prepare_task(plan_, task, out_);
    if (how) *how = start.describe();
    if (start.how == TaskStart::How::skip) {
      TaskResult r = read_task_result(plan_, task, out_);
      r.message = "finished before: " + r.message;
      return r;
    }
    // what an earlier, unfinished try left would be read as this one's end
    fs::remove(start.progress, ec);
    fs::remove(fs::path(start.dir) / "summary.json", ec);
    auto child = std::make_unique<ChildProcess>(run_command(screwdem_, start, threads), start.log);
    running_.push_back({task, threads, std::move(start), std::move(lock), std::move(child)});
    return std::nullopt;
  } catch (const Error& e) {
    failed.message = e.what();
    return failed;
  }
}

std::vector<TaskResult> LocalSlots::poll() {
  std::vector<TaskResult> ended;
  for (std::size_t k = 0; k < running_.size();) {
    const std::optional<ChildExit> e = running_[k].child->poll();
    if (!e) {
      ++k;
      continue;
    }
    TaskResult r = read_task_result(plan_, running_[k].task, out_);
    if (!r.ok && (e->signal || e->code != 0) && r.message.rfind("no summary.json", 0) == 0)
      r.message = "screwdem run " + e->describe() + " (see " + running_[k].start.log + ")";
    ended.push_back(std::move(r));
    running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
  }
  return ended;
}

void LocalSlots::terminate_all() {
  for (Running& r : running_) r.child->terminate();
}

int LocalSlots::threads_in_use() const {
  int n = 0;
  for (const Running& r : running_) n += r.threads;
  return n;
}

std::vector<std::pair<int, std::string>> LocalSlots::progress_files() const {
  std::vector<std::pair<int, std::string>> out;
  for (const Running& r : running_) out.emplace_back(r.task, r.start.progress);
  return out;
}

}  // namespace screwdem
