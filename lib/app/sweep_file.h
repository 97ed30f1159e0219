// Sweep files (TOML): a base scene and the scene values to vary, as a
// cartesian product of any values addressed by key path. The format is
// described in docs/sweeps.md:
//
//   [sweep]
//   name = "study"                        # default: the file's stem
//   base = "../scenes/study-A.toml"       # relative to this file; "builtin" (default): the
//   built-in scene output = "study-sweep"                # default output folder (default:
//   NAME-sweep) checkpoint_interval = 1.0             # s of simulated time (default: a tenth of
//   [run] duration) share_beds = true                     # speeds of one bed start from one
//   settled bed [set]                                 # the same in every case "run.duration"
//   = 20.0 [parameters]                          # varied; the first varies slowest "feeder.screw"
//   = ["A", "B", "C"] "contact.cohesion" = [0, 17, 18, 19, 20] "feeder.rpm" = [300, 600, 900]
//   [labels]                              # short names in case names and tables (default: the last
//   key) "feeder.screw" = "screw" [report]                              # which parameters the
//   plots use design = "feeder.screw" cohesion = "contact.cohesion" speed = "feeder.rpm"
//   compare_speed = 600                   # rpm of the study's comparison plot
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <vector>

#include "app/key_path.h"

namespace screwdem {

/// One value set in every case ([set]) or one varied parameter ([parameters]).
struct SweepParameter {
  KeyPath path;
  std::string label;             ///< short name: case names, table columns ("cohesion")
  toml::array values;            ///< [set]: one value; [parameters]: the values in order
  std::vector<int> value_lines;  ///< line of each value in the sweep file
  int line = 0;                  ///< line of the key in the sweep file
};

/// Which parameters the plots and the report treat as design, cohesion and
/// speed (each "" when not varied).
struct SweepReportSpec {
  std::string design, cohesion, speed;  ///< key paths
  double compare_speed = -1;  ///< value of `speed` for the comparison plot (-1: the middle one)
};

struct SweepSpec {
  std::string file;    ///< the sweep file (as given)
  std::string folder;  ///< its folder, absolute: relative paths in values start here
  std::string text;    ///< the sweep file's text (copied into the output)
  std::string name;
  std::string base_file;            ///< absolute path of the base scene ("" for the built-in one)
  std::string base_label;           ///< the base scene as said in messages and the report
  std::string base_text;            ///< the base scene's text
  std::string output;               ///< default output folder ("" : NAME-sweep)
  double checkpoint_interval = -1;  ///< s (< 0: a tenth of the run duration)
  bool share_beds = true;
  std::vector<SweepParameter> settings;    ///< [set], in file order
  std::vector<SweepParameter> parameters;  ///< [parameters], in file order
  SweepReportSpec report;

  /// Number of cases: the product of the parameters' value counts.
  std::size_t case_count() const;
  /// `file:line` for messages about the sweep file.
  std::string where(int line) const;
  /// The parameter with this key path (nullptr: not varied).
  const SweepParameter* parameter(const std::string& key) const;
};

/// Read and check a sweep file: every key known, every key path well formed,
/// every parameter a non-empty array of distinct values. Throws Error naming
/// the file, line and key. The key paths are checked against the base scene
/// when the plan is made (sweep_plan.h).
SweepSpec read_sweep_file(const std::string& path);
SweepSpec read_sweep_text(std::string_view text, const std::string& file);

/// A value as it appears in a case name: strings as they are (a path: its
/// file name without extension), numbers in their shortest form, arrays
/// joined by "x".
std::string value_label(const toml::node& value);

/// `text` with every character outside [A-Za-z0-9._+-] made "-", for file names.
std::string sanitise_name(std::string_view text);

}  // namespace screwdem
