#include "feeder/plots.h"

#include <filesystem>
#include <sstream>

#include "core/gnuplot.h"

namespace screwdem {

void plot_flowrate(const std::string& png, const FlowAnalysis& f, const std::string& title) {
  std::ostringstream data;
  for (std::size_t k = 0; k < f.window_start.size(); ++k)
    data << f.window_start[k] << " " << f.particles_per_s[k] << "\n";
  const double width = f.window_start.size() > 1 ? f.window_start[1] - f.window_start[0] : 0.1;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,500 noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(png) << "\n"
     << "set title " << gnuplot_quoted(title + ": " + f.regime) << "\n"
     << "set xlabel 'time (s)'\nset ylabel 'flowrate (particles/s)'\nset grid\n"
     << "set boxwidth " << width << " absolute\nset style fill solid 0.5\nset yrange [0:*]\n"
     // room above the bars for the key
     << "set offsets 0, 0, graph 0.25, 0\nset key top left\n"
     << "set arrow from " << f.steady_from << ", graph 0 to " << f.steady_from
     << ", graph 1 nohead dt 2 lc rgb '#808080'\n"
     << "plot $DATA using ($1 + " << 0.5 * width << "):2 with boxes lc rgb '#1f77b4' title "
     << gnuplot_quoted("windows of " + std::to_string(static_cast<int>(width * 1000 + 0.5)) + " ms") << ", "
     << f.mean_particles_per_s << " with lines lw 2 lc rgb '#d62728' title "
     << gnuplot_quoted("steady mean " + std::to_string(static_cast<long>(f.mean_particles_per_s + 0.5)) +
                       " particles/s (after the dashed line)")
     << "\n";
  run_gnuplot(gp.str(), data.str(), png, "the flowrate plot");
}

void plot_time_series(const std::string& png, const std::string& title, const std::string& y_label,
                      const std::vector<double>& time, const std::vector<PlotLine>& lines) {
  std::ostringstream data;
  for (std::size_t k = 0; k < time.size(); ++k) {
    data << time[k];
    for (const PlotLine& l : lines) data << " " << (k < l.values.size() ? l.values[k] : 0.0);
    data << "\n";
  }
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,500 noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(png) << "\n"
     << "set title " << gnuplot_quoted(title) << "\n"
     << "set xlabel 'time (s)'\nset ylabel " << gnuplot_quoted(y_label) << "\nset grid\nset key outside\n"
     << "plot ";
  for (std::size_t k = 0; k < lines.size(); ++k)
    gp << (k ? ", " : "") << "$DATA using 1:" << k + 2 << " with lines lw 1.5 title "
       << gnuplot_quoted(lines[k].label);
  gp << "\n";
  run_gnuplot(gp.str(), data.str(), png, "the plot '" + title + "'");
}

std::vector<PlotJob> measurement_plots(
    const std::string& out_dir, const std::string& scene_name, const Measurements& measurements,
    const std::vector<double>& time,
    const std::function<const std::vector<double>&(std::size_t)>& series) {
  const std::vector<SeriesColumn>& columns = measurements.columns();
  const MeasurementColumns& where = measurements.where();
  const auto lines_of = [&](const std::vector<std::size_t>& which, double scale) {
    std::vector<PlotLine> l;
    for (std::size_t k : which) {
      std::vector<double> v = series(k);
      for (double& x : v) x *= scale;
      l.push_back({columns[k].name, v});
    }
    return l;
  };
  const auto png = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };
  std::vector<PlotJob> jobs;
  const auto add = [&](const std::string& file, const std::string& title, const std::string& y_label,
                       std::vector<PlotLine> lines) {
    if (lines.empty()) return;
    jobs.push_back({file, [=, &time] { plot_time_series(file, title, y_label, time, lines); }});
  };
  add(png("box_forces.png"), scene_name + ": total normal contact force in boxes", "force (|mg|)",
      lines_of(where.box_forces, 1.0));
  std::vector<std::size_t> torque;
  if (where.drive_torque) torque.push_back(*where.drive_torque);
  add(png("drive_torque.png"), scene_name + ": drive torque", "torque (N m)", lines_of(torque, 1.0));
  add(png("blade_tips.png"), scene_name + ": blade tip height above and below the axis",
      "tip (mm)", lines_of(where.blade_tips, 1e3));
  return jobs;
}

}  // namespace screwdem
