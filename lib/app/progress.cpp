#include "app/progress.h"

#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "core/atomic_file.h"

namespace screwdem {

Progress::Progress(bool enabled, std::string file)
    : on_(enabled && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      file_(std::move(file)),
      file_last_(start_) {}

void Progress::update(double fraction, const std::string& phase, double sim_time,
                      std::uint64_t particle_steps, std::size_t particles) {
  const auto now = std::chrono::steady_clock::now();
  if (!file_.empty() && now - file_last_ >= std::chrono::seconds(1)) {
    file_last_ = now;
    // written beside and renamed, so a reader never sees half a line
    std::ostringstream line;
    line << fraction << " " << particle_steps << " " << sim_time << "\n";
    write_file_atomically(file_, line.str());
  }
  if (!on_) return;
  if (printed_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  printed_ = true;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double rate = wall > 0 ? static_cast<double>(particle_steps) / wall : 0.0;
  const double left = fraction > 1e-6 ? wall * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr,
               "\r%5.1f%%  %-6s  t = %.4f s  %zu particles  %.3g particle-steps/s  %.0f s left   ",
               100.0 * fraction, phase.c_str(), sim_time, particles, rate, left);
  std::fflush(stderr);
}

void Progress::finish() {
  if (on_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace screwdem
