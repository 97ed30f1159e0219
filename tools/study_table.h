// A study's result: a table printed on the terminal, written as CSV, and
// drawn as error against cost (log-log) with gnuplot.
#pragma once

#include <string>
#include <vector>

namespace screwdem::cli {

struct StudyTable {
  std::string title;
  std::vector<std::string> columns;       ///< with units: "dt / t_Rayleigh", "wall s"
  std::vector<std::vector<double>> rows;  ///< one value per column

  void print() const;
  /// CSV with the columns as header. Throws Error naming the file.
  void write_csv(const std::string& path) const;
  /// Each of `errors` (column indices) against column `cost`, log-log. A
  /// failed plot (no gnuplot) is a warning: the table is the result.
  void plot(const std::string& png, int cost, const std::vector<int>& errors) const;
  /// The study's files: folder `dir` (created), `dir/name.csv` and
  /// `dir/name.png` (plot(), same arguments). Throws Error naming the file.
  void save(const std::string& dir, const std::string& name, int cost,
            const std::vector<int>& errors) const;
};

}  // namespace screwdem::cli
