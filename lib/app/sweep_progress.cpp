#include "app/sweep_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace screwdem {
namespace {

// the fraction a running task's `screwdem run` last wrote (0: none yet)
double read_fraction(const std::string& file) {
  std::ifstream in(file);
  double f = 0;
  if (!(in >> f)) return 0;
  return std::clamp(f, 0.0, 1.0);
}

}  // namespace

std::string format_duration(double s) {
  char buf[64];
  if (s < 90)
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  else
    std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600),
                  static_cast<int>(s / 60) % 60);
  return buf;
}

SweepProgress::SweepProgress(const SweepPlan& plan, const TaskQueue& queue, bool live)
    : plan_(plan),
      queue_(queue),
      live_(live && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  for (std::size_t t = 0; t < plan.tasks.size(); ++t) {
    if (!queue.takes_part(static_cast<int>(t))) continue;
    total_work_ += plan.tasks[t].work;
    if (queue.state(static_cast<int>(t)) == TaskQueue::State::skipped)
      start_work_ += plan.tasks[t].work;
  }
}

double SweepProgress::done_work(const std::vector<std::pair<int, std::string>>& running) const {
  double w = 0;
  for (std::size_t t = 0; t < plan_.tasks.size(); ++t) {
    const TaskQueue::State s = queue_.state(static_cast<int>(t));
    if (!queue_.takes_part(static_cast<int>(t))) continue;
    if (s == TaskQueue::State::done || s == TaskQueue::State::skipped ||
        s == TaskQueue::State::failed)
      w += plan_.tasks[t].work;
  }
  for (const auto& [task, file] : running)
    w += plan_.tasks[static_cast<std::size_t>(task)].work * read_fraction(file);
  return w;
}

std::string SweepProgress::line(const std::vector<std::pair<int, std::string>>& running) const {
  const double done = done_work(running);
  const double fraction = total_work_ > 0 ? std::min(1.0, done / total_work_) : 1.0;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = wall > 0 ? (done - start_work_) / wall : 0;
  const int finished =
      queue_.count(TaskQueue::State::done) + queue_.count(TaskQueue::State::skipped);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "sweep %s: %d/%d tasks done, %d running, %d failed, %.1f%% of the work",
                plan_.spec.name.c_str(), finished, queue_.total(), queue_.running(),
                queue_.count(TaskQueue::State::failed), 100.0 * fraction);
  std::string s = buf;
  if (rate > 0 && fraction < 1)
    s += ", about " + format_duration((total_work_ - done) / rate) + " left";
  s += ", " + format_duration(wall) + " so far";
  return s;
}

void SweepProgress::tick(const std::vector<std::pair<int, std::string>>& running) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < (live_ ? std::chrono::seconds(1) : std::chrono::seconds(60))) return;
  last_ = now;
  if (live_) {
    std::fprintf(stderr, "\r%s   ", line(running).c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line(running).c_str());
  }
  std::fflush(stderr);
}

void SweepProgress::event(const std::string& text,
                          const std::vector<std::pair<int, std::string>>& running) {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
  std::fflush(stderr);
  std::printf("%s\n", text.c_str());
  std::fflush(stdout);
  if (!live_) return;  // a log gets the progress once a minute
  last_ = std::chrono::steady_clock::now() - std::chrono::hours(1);
  tick(running);
}

void SweepProgress::finish() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");  // the final line goes to stdout instead
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace screwdem
