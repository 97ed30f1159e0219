// PNG plots of a run's results (gnuplot): flowrate and other time series.
#pragma once

#include <string>
#include <vector>

#include "feeder/flowrate.h"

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

}  // namespace screwdem
