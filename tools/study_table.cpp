#include "tools/study_table.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/gnuplot.h"

namespace screwdem::cli {

void StudyTable::print() const {
  std::printf("%s\n", title.c_str());
  for (const std::string& c : columns) std::printf(" %14s", c.c_str());
  std::printf("\n");
  for (const auto& row : rows) {
    for (double v : row) std::printf(" %14.5g", v);
    std::printf("\n");
  }
  std::fflush(stdout);
}

void StudyTable::write_csv(const std::string& path) const {
  std::ostringstream f;
  for (std::size_t c = 0; c < columns.size(); ++c) f << (c ? "," : "") << columns[c];
  f << "\n";
  f.precision(10);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) f << (c ? "," : "") << row[c];
    f << "\n";
  }
  write_file_atomically(path, f.str());
}

void StudyTable::plot(const std::string& png, int cost, const std::vector<int>& errors) const {
  std::ostringstream data, gp;
  for (const auto& row : rows) {
    for (double v : row) data << v << " ";
    data << "\n";
  }
  gp << "set terminal pngcairo size 900,560 noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(png) << "\n"
     << "set title " << gnuplot_quoted(title) << "\n"
     << "set logscale xy\nset grid\nset key outside right top\n"
     << "set xlabel " << gnuplot_quoted(columns[cost] + " (cost)") << "\n"
     << "set ylabel 'error'\nplot ";
  for (std::size_t k = 0; k < errors.size(); ++k)
    gp << (k ? ", " : "") << "$DATA using " << cost + 1 << ":" << errors[k] + 1
       << " with linespoints pt 7 title " << gnuplot_quoted(columns[errors[k]]);
  gp << "\n";
  try {
    run_gnuplot(gp.str(), data.str(), png, "the study's plot");
    std::printf("wrote %s\n", png.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "warning: %s\n", e.what());
  }
}

void StudyTable::save(const std::string& dir, const std::string& name, int cost,
                      const std::vector<int>& errors) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the study's folder (" + ec.message() + ")");
  const std::string csv = dir + "/" + name + ".csv";
  write_csv(csv);
  std::printf("wrote %s\n", csv.c_str());
  plot(dir + "/" + name + ".png", cost, errors);
}

}  // namespace screwdem::cli
