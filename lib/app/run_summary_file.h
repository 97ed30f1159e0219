// Reading back the summary.json that `screwdem run` writes (io/run_job.cpp):
// a flat JSON object of strings, numbers, null and arrays, which is all the
// sweep needs to know about a finished case.
#pragma once

#include <map>
#include <optional>
#include <string>

namespace screwdem {

class RunSummaryFile {
 public:
  /// Read `path`; nullopt when it is missing or not a summary.
  static std::optional<RunSummaryFile> read(const std::string& path);
  /// Parse the text of one (throws Error when it is not a flat object).
  static RunSummaryFile parse(const std::string& text);

  /// A string value ("" when absent).
  std::string text(const std::string& key) const;
  /// A number (NaN when absent or null).
  double number(const std::string& key) const;
  bool completed() const { return text("status") == "completed"; }

 private:
  std::map<std::string, std::string> values_;  ///< strings unescaped, others as written
};

}  // namespace screwdem
