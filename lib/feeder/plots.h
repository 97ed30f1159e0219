// PNG plots of a feeder run's results (gnuplot): the flowrate, and the
// measurements over time.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "feeder/flowrate.h"
#include "feeder/measurements.h"

namespace screwdem {

/// Flowrate windows over time, with the steady mean and its period.
void plot_flowrate(const std::string& png, const FlowAnalysis& flow, const std::string& title);

/// One or more series against time on one plot.
struct PlotLine {
  std::string label;
  std::vector<double> values;
};
void plot_time_series(const std::string& png, const std::string& title, const std::string& y_label,
                      const std::vector<double>& time, const std::vector<PlotLine>& lines);

/// One plot to draw: its file, and the function that draws it (throws Error
/// when it cannot, gnuplot missing say).
struct PlotJob {
  std::string png;
  std::function<void()> draw;
};

/// The plots of the measurements over time, each only when measured: box
/// forces, drive torque, blade tips, into `out_dir`. `time` is the series'
/// time column; `series(k)` gives measurement column k (Measurements::columns()).
std::vector<PlotJob> measurement_plots(
    const std::string& out_dir, const std::string& scene_name, const Measurements& measurements,
    const std::vector<double>& time,
    const std::function<const std::vector<double>&(std::size_t)>& series);

}  // namespace screwdem
