// summary.json, the run's summary as a JSON object (written by the run
// driver, read back by the sweep), through a JSON library.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "app/run_summary.h"

namespace screwdem {

/// Write `summary` for scene `scene_name` to summary.path, whole or not at
/// all (core/atomic_file.h). Values not measured (NaN) are null.
void write_run_summary(const RunSummary& summary, const std::string& scene_name);

/// A summary.json read back.
class RunSummaryFile {
 public:
  /// Read `path`; nullopt when it is missing or not a summary.
  static std::optional<RunSummaryFile> read(const std::string& path);
  /// Parse the text of one (throws Error when it is not a JSON object).
  static RunSummaryFile parse(const std::string& text);

  /// A string value; another value as compact JSON ("[0.1,0.2]"); "" when absent.
  std::string text(const std::string& key) const;
  /// A number (NaN when absent, null or not a number).
  double number(const std::string& key) const;
  bool completed() const { return text("status") == status_name(RunStatus::completed); }

 private:
  std::map<std::string, std::string> texts_;  ///< strings, and other values as JSON
  std::map<std::string, double> numbers_;
};

}  // namespace screwdem
