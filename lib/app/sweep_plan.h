// A sweep's plan: every case of the product as a scene file, and the shared
// settled beds. Cases whose scenes differ only in speeds, run duration and
// output (equal bed_hash, io/checkpoint.h) share one bed: a run that fills
// and settles once and writes settled.h5, from which each of them starts
// (`screwdem run --from`). Task indices are stable: beds first, then the
// cases in product order (the first parameter varies slowest).
#pragma once

#include <string>
#include <vector>

#include "app/sweep_file.h"

namespace screwdem {

struct SweepTask {
  enum class Kind { bed, run };
  Kind kind = Kind::run;
  /// Stable name from the parameter values: "screw=B_cohesion=5_rpm=600";
  /// a bed is named by the values its cases share ("screw=B_cohesion=5").
  std::string name;
  std::string folder;      ///< relative to the sweep's output folder: cases/NAME, beds/NAME
  std::string scene_text;  ///< its scene file (case.toml)
  std::vector<int>
      values;    ///< per parameter, the index of its value (-1: varies among a bed's cases)
  int bed = -1;  ///< runs: task index of the bed they start from (-1: none)
  std::vector<int> runs;    ///< beds: task indices of the runs that start from it
  double dt = 0;            ///< s
  double particles = 0;     ///< particles the scene fills
  double run_duration = 0;  ///< s with the bodies turning
  double work = 0;          ///< particle-steps, estimated (for the time left)
  bool is_bed() const { return kind == Kind::bed; }
};

struct SweepPlan {
  SweepSpec spec;
  std::vector<SweepTask> tasks;  ///< beds first, then the cases
  std::size_t beds = 0;          ///< tasks[0 .. beds) are beds
  std::string hash;              ///< of every task's name and scene (FNV-1a 64, hex)
  std::size_t cases() const { return tasks.size() - beds; }
  /// The display value of parameter `p` in task `t` ("" where it varies).
  std::string value(const SweepTask& t, std::size_t p) const;
};

/// Expand `spec` into tasks, reading every case's scene exactly as a scene
/// file is read (so each value is checked), `threads` at a time. A key path
/// or value the scene refuses is an Error naming the sweep file's line.
SweepPlan make_plan(const SweepSpec& spec, int threads);

}  // namespace screwdem
