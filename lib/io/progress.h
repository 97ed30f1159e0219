// A one-line progress report on a terminal; silent when not on one.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace screwdem {

class Progress {
 public:
  /// `enabled` = false, or stderr not a terminal: prints nothing.
  explicit Progress(bool enabled);
  /// Report at most a few times a second. `fraction` in [0, 1] of the
  /// expected run; `particle_steps` done so far.
  void update(double fraction, const std::string& phase, double sim_time,
              std::uint64_t particle_steps, std::size_t particles);
  void finish();

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace screwdem
