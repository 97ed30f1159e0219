#include "feeder/discharge_figures.h"

#include <algorithm>
#include <cmath>

namespace screwdem {

namespace {

std::vector<double> counts_in_bins(const std::vector<double>& times, double from, double width,
                                   std::size_t bins) {
  std::vector<double> c(bins, 0.0);
  for (double t : times) {
    if (t < from) continue;
    const auto i = static_cast<std::size_t>((t - from) / width);
    if (i < bins) c[i] += 1;
  }
  return c;
}

std::size_t whole_bins(double from, double to, double width) {
  return width > 0 ? static_cast<std::size_t>(std::max(0.0, std::floor((to - from) / width + 1e-9)))
                   : 0;
}

}  // namespace

double windowed_cv(const std::vector<double>& times, double from, double to, double window) {
  const std::size_t n = whole_bins(from, to, window);
  if (n < 2) return -1;
  const std::vector<double> c = counts_in_bins(times, from, window, n);
  double mean = 0;
  for (double x : c) mean += x;
  mean /= static_cast<double>(n);
  if (mean == 0) return -1;
  double var = 0;
  for (double x : c) var += (x - mean) * (x - mean);
  return std::sqrt(var / static_cast<double>(n)) / mean;
}

DischargeFigures discharge_figures(const std::vector<double>& times,
                                   const std::vector<double>& masses, double from, double to,
                                   const DischargeContext& k) {
  DischargeFigures f;
  f.from = from;
  f.to = to;
  const double span = to - from;
  if (!(span > 0)) return f;
  double count = 0, mass = 0;
  for (std::size_t i = 0; i < times.size(); ++i)
    if (times[i] >= from && times[i] < to) {
      count += 1;
      mass += i < masses.size() ? masses[i] : 0.0;
    }
  f.mean_rate = count / span;
  f.mean_mass_flow = mass / span;
  if (k.swept_throughput > 0) f.volumetric_efficiency = f.mean_rate / k.swept_throughput;
  if (k.mean_drive_power > 0 && f.mean_mass_flow > 0)
    f.specific_drive_energy = k.mean_drive_power / f.mean_mass_flow;
  if (!(k.rpm > 0)) return f;

  // steadiness over a blade pass and a revolution
  const double revolution = 60.0 / k.rpm;
  f.blade_pass_period = revolution / std::max(1, k.flights);
  f.blade_pass_frequency = 1.0 / f.blade_pass_period;
  f.cv_blade_pass = windowed_cv(times, from, to, f.blade_pass_period);
  f.cv_revolution = windowed_cv(times, from, to, revolution);

  // the spectrum: a plain DFT of the binned rate (a few thousand bins at most)
  const double bin = f.blade_pass_period / 20.0;
  const std::size_t n = whole_bins(from, to, bin);
  if (n < 4) return f;
  std::vector<double> rate = counts_in_bins(times, from, bin, n);
  double mean = 0;
  for (double& r : rate) mean += (r /= bin);
  mean /= static_cast<double>(n);
  double best = -1;
  for (std::size_t h = 1; h <= n / 2; ++h) {
    double re = 0, im = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double phase = 2.0 * M_PI * static_cast<double>(h * i) / static_cast<double>(n);
      re += (rate[i] - mean) * std::cos(phase);
      im -= (rate[i] - mean) * std::sin(phase);
    }
    // one-sided amplitude: a sinusoid of amplitude a gives a
    const double a = (h == n - h ? 1.0 : 2.0) * std::hypot(re, im) / static_cast<double>(n);
    const double freq = static_cast<double>(h) / (static_cast<double>(n) * bin);
    f.frequency.push_back(freq);
    f.amplitude.push_back(a);
    if (a > best) best = a, f.peak_frequency = freq;
  }
  return f;
}

}  // namespace screwdem
