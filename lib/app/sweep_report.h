// The sweep's report: results.csv, results.h5, the plots and report.md (a
// Markdown page that puts them together), from whatever cases have finished.
#pragma once

#include <string>
#include <vector>

#include "app/sweep_plan.h"

namespace screwdem {

struct SweepReportFiles {
  std::string csv, h5, markdown;
  std::vector<std::string> plots;
  std::vector<std::string> notes;  ///< plots not drawn and why
  int finished = 0, cases = 0;
};

/// Write the table, plots and report into `out` (the sweep's folder).
SweepReportFiles write_sweep_report(const SweepPlan& plan, const std::string& out);

}  // namespace screwdem
