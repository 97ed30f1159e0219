// A one-line progress report on a terminal; silent when not on one. It can
// also keep a file up to date with the fraction done, for a sweep that runs
// this job as a child and reports the progress of all its cases.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace screwdem {

class Progress {
 public:
  /// `enabled` = false, or stderr not a terminal: prints nothing.
  explicit Progress(bool enabled, std::string file = {});
  /// Report at most a few times a second. `fraction` in [0, 1] of the
  /// expected run; `particle_steps` done so far. The file is written whole
  /// (write_file_atomically): throws Error naming it when it cannot be.
  void update(double fraction, const std::string& phase, double sim_time,
              std::uint64_t particle_steps, std::size_t particles);
  void finish();

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
  std::string file_;  ///< "": none; else "fraction particle_steps sim_time" about once a second
  std::chrono::steady_clock::time_point file_last_;
};

}  // namespace screwdem
