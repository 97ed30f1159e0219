#include "feeder/flowrate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace screwdem {

FlowCriteria flow_criteria(const MeasureSpec& spec, const Feeder& feeder) {
  FlowCriteria criteria;
  criteria.window = spec.flowrate_window;
  criteria.steady_after = spec.steady_after;
  criteria.arch_time = spec.arch_time;
  criteria.arch_fraction = spec.arch_fraction;
  if (feeder.present) {
    criteria.blade_area = feeder.blade_area_per_pitch;
    criteria.swept_throughput = feeder.swept_throughput;
  }
  return criteria;
}

FlowAnalysis analyse_flow(const std::vector<DischargeRecord>& discharges, double run_start,
                          double run_end, const FlowCriteria& k) {
  const double window = k.window, steady_after = k.steady_after, arch_time = k.arch_time;
  const double blade_area = k.blade_area;
  FlowAnalysis a;
  const auto n_windows = static_cast<std::size_t>(std::max(0.0, std::floor((run_end - run_start) / window + 1e-9)));
  std::vector<double> count(n_windows, 0.0), mass(n_windows, 0.0);
  double last_discharge = -1;
  std::size_t at_end = 0;  // discharged in the last arch_time
  for (const DischargeRecord& d : discharges) {
    if (d.time < run_start) continue;
    last_discharge = std::max(last_discharge, d.time);
    if (d.time >= run_start + n_windows * window - arch_time) ++at_end;
    const auto w = static_cast<std::size_t>((d.time - run_start) / window);
    if (w >= n_windows) continue;
    count[w] += 1;
    mass[w] += d.mass;
  }
  for (std::size_t w = 0; w < n_windows; ++w) {
    a.window_start.push_back(run_start + w * window);
    a.particles_per_s.push_back(count[w] / window);
    a.kg_per_s.push_back(mass[w] / window);
    a.per_blade_area.push_back(blade_area > 0 ? count[w] / window / blade_area : 0.0);
  }

  // the steady period: whole windows from steady_after to the end
  a.steady_from = run_start + steady_after;
  a.steady_to = run_start + n_windows * window;
  std::vector<double> steady;
  double steady_mass = 0;
  for (std::size_t w = 0; w < n_windows; ++w)
    if (a.window_start[w] >= a.steady_from - 1e-12) {
      steady.push_back(a.particles_per_s[w]);
      steady_mass += a.kg_per_s[w];
    }
  if (steady.size() < 3) {
    a.regime = "too short";
    a.reason = "fewer than 3 windows of " + std::to_string(window) + " s after the steady period starts";
    return a;
  }
  double sum = 0, sum2 = 0;
  for (double q : steady) sum += q, sum2 += q * q;
  const double n = static_cast<double>(steady.size());
  a.mean_particles_per_s = sum / n;
  a.mean_kg_per_s = steady_mass / n;
  a.mean_per_blade_area = blade_area > 0 ? a.mean_particles_per_s / blade_area : 0.0;
  const double var = std::max(0.0, sum2 / n - a.mean_particles_per_s * a.mean_particles_per_s);
  const double cv = a.mean_particles_per_s > 0 ? std::sqrt(var) / a.mean_particles_per_s : 0.0;
  const double low = *std::min_element(steady.begin(), steady.end());

  std::ostringstream why;
  const double end_rate = static_cast<double>(at_end) / arch_time;
  const bool stopped = k.swept_throughput > 0 ? end_rate < k.arch_fraction * k.swept_throughput
                                              : at_end == 0;
  if (stopped) {
    a.stopped_since = last_discharge;
    a.regime = "stable arch";
    why << "mean flowrate " << end_rate << " particles/s over the last " << arch_time << " s";
    if (k.swept_throughput > 0)
      why << ", below " << k.arch_fraction * 100 << " % of the swept throughput " << k.swept_throughput;
  } else if (low < 0.1 * a.mean_particles_per_s || cv > 0.5) {
    a.regime = "intermittent";
    why << "lowest window " << low << " particles/s against a mean of " << a.mean_particles_per_s
        << " (threshold 10 %), coefficient of variation " << cv << " (threshold 0.5)";
  } else {
    a.regime = "continuous";
    why << "every window within the thresholds; coefficient of variation " << cv;
  }
  a.reason = why.str();
  return a;
}

}  // namespace screwdem
