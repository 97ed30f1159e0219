#include "feeder/plots.h"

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

}  // namespace screwdem
