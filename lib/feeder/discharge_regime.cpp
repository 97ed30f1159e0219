#include "feeder/discharge_regime.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace screwdem {

const char* regime_name(FlowRegime regime) {
  switch (regime) {
    case FlowRegime::continuous: return "continuous";
    case FlowRegime::intermittent: return "intermittent";
    case FlowRegime::slow_decay: return "slow decay";
    case FlowRegime::bin_emptied: return "bin emptied";
    case FlowRegime::stable_arch: return "stable arch";
    case FlowRegime::too_short: return "too short";
  }
  return "unknown";
}

double bed_over_screw(const std::vector<Vec3>& positions, double bin_length, double casing_radius) {
  double n = 0;
  for (const Vec3& x : positions)
    if (x.x() > -bin_length && x.x() < 0 && std::abs(x.y()) < casing_radius && x.z() > casing_radius)
      n += 1;
  return n;
}

namespace {

// the judged windows: their start times (s) and flowrates (particles/s)
struct Windows {
  std::vector<double> start, rate;
  double end = 0;  // s, the end of the last whole window
};

Windows windows_of(const std::vector<double>& times, double run_start, double run_end,
                   const RegimeCriteria& k) {
  Windows w;
  const auto n = static_cast<std::size_t>(
      std::max(0.0, std::floor((run_end - run_start) / k.window + 1e-9)));
  std::vector<double> count(n, 0.0);
  for (double t : times) {
    if (t < run_start) continue;
    const auto i = static_cast<std::size_t>((t - run_start) / k.window);
    if (i < n) count[i] += 1;
  }
  w.end = run_start + static_cast<double>(n) * k.window;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = run_start + static_cast<double>(i) * k.window;
    if (t < run_start + k.steady_after - 1e-12) continue;
    w.start.push_back(t);
    w.rate.push_back(count[i] / k.window);
  }
  return w;
}

double mean_of(const std::vector<double>& v, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += v[i];
  return to > from ? s / static_cast<double>(to - from) : 0.0;
}

// the bed's level at time t: the last sample at or before t (linear search: few samples)
double bed_at(const BedLevel& bed, double t) {
  double level = bed.particles.empty() ? 0.0 : bed.particles.front();
  for (std::size_t i = 0; i < bed.time.size() && bed.time[i] <= t + 1e-12; ++i) level = bed.particles[i];
  return level;
}

}  // namespace

RegimeVerdict classify_discharge(const std::vector<double>& discharge_times, double run_start,
                                 double run_end, const BedLevel& bed, const RegimeCriteria& k) {
  RegimeVerdict v;
  const Windows w = windows_of(discharge_times, run_start, run_end, k);
  const std::size_t n = w.rate.size();
  std::ostringstream why;
  if (n < 3) {
    why << "fewer than 3 windows of " << k.window << " s after the judged period starts ("
        << k.steady_after << " s after the screw starts)";
    v.reason = why.str();
    return v;
  }

  // the rates the verdict compares
  const double mean = mean_of(w.rate, 0, n);
  v.start_rate = mean_of(w.rate, 0, std::max<std::size_t>(1, n / 2));
  std::size_t end_from = n;
  while (end_from > 0 && w.start[end_from - 1] >= w.end - k.arch_time - 1e-9) --end_from;
  v.end_rate = mean_of(w.rate, std::min(end_from, n - 1), n);
  const double stop_rate = k.swept_throughput > 0 ? k.arch_fraction * k.swept_throughput : 0.0;
  auto is_stopped = [&](double q) { return stop_rate > 0 ? q < stop_rate : q == 0; };

  // the bed: known only when sampled
  const bool bed_known = !bed.time.empty();
  v.bed_at_end = bed_at(bed, w.end);
  if (bed_known)
    for (std::size_t i = 0; i < bed.time.size(); ++i)
      if (bed.time[i] >= run_start && bed.particles[i] < k.min_bed) {
        v.emptied_at = bed.time[i];
        break;
      }
  const bool emptied = bed_known && v.bed_at_end < k.min_bed;

  // stopped: every window of at least the last arch_time below the stop rate
  std::size_t stop_from = n;
  while (stop_from > 0 && is_stopped(w.rate[stop_from - 1])) --stop_from;
  const double stopped_for = w.end - (stop_from < n ? w.start[stop_from] : w.end);
  if (stop_from < n && stopped_for >= k.arch_time - 1e-9) {
    v.stopped_since = w.start[stop_from];
    if (emptied) {
      v.regime = FlowRegime::bin_emptied;
      why << "the flow stopped at " << v.stopped_since << " s because the bin ran out: "
          << v.bed_at_end << " particles above the screw at the end, fewer than " << k.min_bed
          << " (emptied at " << v.emptied_at << " s)";
    } else {
      v.regime = FlowRegime::stable_arch;
      why << "flowrate below " << stop_rate << " particles/s";
      if (stop_rate > 0) why << " (" << k.arch_fraction * 100 << " % of the swept throughput)";
      why << " since " << v.stopped_since << " s, for " << stopped_for << " s (at least "
          << k.arch_time << " s)";
      if (bed_known)
        why << ", while " << v.bed_at_end << " particles remain above the screw (at least "
            << k.min_bed << ")";
      else
        why << "; the bed above the screw was not recorded, so an emptied bin is not ruled out";
    }
    v.reason = why.str();
    return v;
  }

  // still flowing at the end
  if (emptied) {
    v.regime = FlowRegime::bin_emptied;
    why << "the bin ran out at " << v.emptied_at << " s (" << v.bed_at_end
        << " particles above the screw at the end, fewer than " << k.min_bed
        << "); what still leaves is the casing emptying, at " << v.end_rate << " particles/s";
    v.reason = why.str();
    return v;
  }
  // a stop followed by a restart: the arch forms and breaks again
  for (std::size_t i = 0; i < n; ++i) {
    if (!(w.rate[i] < 0.1 * mean)) continue;
    for (std::size_t j = i + 1; j < n; ++j)
      if (w.rate[j] > 0.5 * mean) {
        v.regime = FlowRegime::intermittent;
        why << "the flow stops and restarts: " << w.rate[i] << " particles/s at " << w.start[i]
            << " s (below 10 % of the mean " << mean << "), then " << w.rate[j] << " at "
            << w.start[j] << " s (above 50 %)";
        v.reason = why.str();
        return v;
      }
  }
  if (v.end_rate < k.decay_fraction * v.start_rate) {
    v.regime = FlowRegime::slow_decay;
    why << "the flowrate fell from " << v.start_rate << " particles/s (first half) to "
        << v.end_rate << " (last " << k.arch_time << " s), below " << k.decay_fraction * 100
        << " % of its start, without stopping";
    v.reason = why.str();
    return v;
  }
  double var = 0;
  for (double q : w.rate) var += (q - mean) * (q - mean);
  const double cv = mean > 0 ? std::sqrt(var / static_cast<double>(n)) / mean : 0.0;
  if (cv > 0.5) {
    v.regime = FlowRegime::intermittent;
    why << "coefficient of variation " << cv << " of the windows (threshold 0.5)";
  } else {
    v.regime = FlowRegime::continuous;
    why << "every window within the thresholds: coefficient of variation " << cv << ", mean "
        << mean << " particles/s";
  }
  v.reason = why.str();
  return v;
}

}  // namespace screwdem
