#include "feeder/feeder_judgement.h"

#include <algorithm>
#include <cmath>

namespace screwdem {

double empty_bin_level(const Feeder& feeder, double particle_diameter) {
  return std::floor(feeder.dimensions.bin_length * 2 * feeder.dimensions.casing_radius /
                    (particle_diameter * particle_diameter));
}

namespace {

// mean of `values` over the samples with time in [from, to), 0 when none
double mean_over(const std::vector<double>& time, const std::vector<double>& values, double from,
                 double to) {
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < time.size() && i < values.size(); ++i)
    if (time[i] >= from && time[i] < to) sum += values[i], n += 1;
  return n > 0 ? sum / n : 0.0;
}

}  // namespace

FeederVerdict judge_feeder_discharge(const Feeder& feeder, const MeasureSpec& m,
                                     double particle_diameter, const FeederRecord& r) {
  FeederVerdict v;
  v.empty_bin_level = empty_bin_level(feeder, particle_diameter);
  RegimeCriteria k;
  k.window = m.flowrate_window;
  k.steady_after = m.steady_after;
  k.arch_time = m.arch_time;
  k.arch_fraction = m.arch_fraction;
  k.swept_throughput = feeder.swept_throughput;
  k.min_bed = v.empty_bin_level;
  v.regime = classify_discharge(r.times, r.run_start, r.run_end, r.bed, k);

  // while it flowed: up to an arch or an emptied bin, the figures of a
  // feeder running, not of one stopped or empty
  const double from = r.run_start + k.steady_after;
  double to = r.run_end;
  for (const double end : {v.regime.stopped_since, v.regime.emptied_at})
    if (end > from) to = std::min(to, end);
  DischargeContext c;
  c.rpm = std::abs(feeder.rpm);
  c.flights = feeder.design.flights;
  c.swept_throughput = feeder.swept_throughput;
  c.mean_drive_power = std::abs(mean_over(r.series_time, r.drive_power, from, to));
  v.figures = discharge_figures(r.times, r.masses, from, to, c);
  return v;
}

SlabPicture feeder_slab(const Feeder& feeder, double particle_diameter,
                        const std::vector<Vec3>& position, const std::vector<Vec3>& velocity,
                        const std::vector<double>& radius, const std::string& title) {
  SlabPicture p;
  p.position = position;
  p.velocity = velocity;
  p.radius = radius;
  p.slab_half_width = particle_diameter;
  p.casing_radius = feeder.dimensions.casing_radius;
  p.bin_length = feeder.dimensions.bin_length;
  p.bin_height = feeder.dimensions.bin_height;
  p.casing_length = feeder.dimensions.casing_length;
  p.title = title;
  return p;
}

}  // namespace screwdem
