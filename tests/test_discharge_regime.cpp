// The working-range protocol's regimes on constructed discharge records:
// each kind of ending is named as what it is, never as an arch.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/random.h"
#include "feeder/discharge_regime.h"

using namespace screwdem;
using Catch::Matchers::Contains;

namespace {

constexpr double kSwept = 5000;  // particles/s the screw could carry

RegimeCriteria criteria() {
  RegimeCriteria k;
  k.window = 0.1;
  k.steady_after = 0.3;
  k.arch_time = 0.5;
  k.arch_fraction = 0.02;
  k.swept_throughput = kSwept;
  k.min_bed = 180;
  return k;
}

// discharges at `rate(t)` particles/s over [0, end), as a Poisson stream
template <class Rate>
std::vector<double> stream(Rate rate, double end, std::uint64_t seed = 7) {
  Random rng(seed);
  std::vector<double> times;
  const double dt = 1e-4;
  for (double t = 0; t < end; t += dt)
    if (rng.uniform(0.0, 1.0) < rate(t) * dt) times.push_back(t);
  return times;
}

BedLevel level(double start, double slope_per_s, double floor_level, double end) {
  BedLevel b;
  for (double t = 0; t <= end + 1e-9; t += 0.1) {
    b.time.push_back(t);
    b.particles.push_back(std::max(floor_level, start - slope_per_s * t));
  }
  return b;
}

}  // namespace

TEST_CASE("a flow that stops while the bin holds powder is a stable arch", "[discharge_regime]") {
  const auto times = stream([](double t) { return t < 1.2 ? 3000.0 : 0.0; }, 4.0);
  const BedLevel bed = level(3000, 800, 2000, 4.0);  // stays at 2000 above the screw
  const RegimeVerdict v = classify_discharge(times, 0.0, 4.0, bed, criteria());
  CHECK(v.regime == FlowRegime::stable_arch);
  CHECK(ends_working_range(v.regime));
  CHECK(v.stopped_since == Approx(1.2).margin(0.11));
  CHECK(v.bed_at_end == 2000);
  CHECK_THAT(v.reason, Contains("particles remain above the screw"));
}

TEST_CASE("a flow that stops because the bin ran out is an emptied bin and no arch",
          "[discharge_regime]") {
  // the case: A at 10 |mg| stopped with the bin empty above the screw
  const auto times = stream([](double t) { return t < 1.5 ? 2500.0 : 0.0; }, 4.0);
  const BedLevel bed = level(3000, 2200, 20, 4.0);  // below 180 from 1.3 s on
  const RegimeVerdict v = classify_discharge(times, 0.0, 4.0, bed, criteria());
  CHECK(v.regime == FlowRegime::bin_emptied);
  CHECK_FALSE(ends_working_range(v.regime));
  CHECK(v.emptied_at == Approx(1.3).margin(0.11));
  CHECK_THAT(v.reason, Contains("ran out"));
  // still trickling out of the casing after the bin emptied: emptied too
  const auto trickle = stream([](double t) { return t < 1.5 ? 2500.0 : 400.0; }, 4.0);
  CHECK(classify_discharge(trickle, 0.0, 4.0, bed, criteria()).regime == FlowRegime::bin_emptied);
}

TEST_CASE("a flow that falls steadily without stopping is a slow decay", "[discharge_regime]") {
  const auto times = stream([](double t) { return 3000.0 * std::exp(-t / 1.5); }, 4.0);
  const BedLevel bed = level(3000, 500, 1000, 4.0);
  const RegimeVerdict v = classify_discharge(times, 0.0, 4.0, bed, criteria());
  CHECK(v.regime == FlowRegime::slow_decay);
  CHECK(v.end_rate < 0.5 * v.start_rate);
  CHECK(v.end_rate > kSwept * 0.02);
}

TEST_CASE("a flow that stops and starts again is intermittent", "[discharge_regime]") {
  // 0.4 s bursts and 0.3 s gaps: arches that form and break
  const auto times = stream([](double t) { return std::fmod(t, 0.7) < 0.4 ? 3000.0 : 0.0; }, 4.0);
  const BedLevel bed = level(3000, 300, 1500, 4.0);
  const RegimeVerdict v = classify_discharge(times, 0.0, 4.0, bed, criteria());
  CHECK(v.regime == FlowRegime::intermittent);
  CHECK_THAT(v.reason, Contains("stops and restarts"));
}

TEST_CASE("a steady flow is continuous", "[discharge_regime]") {
  const auto times = stream([](double) { return 3000.0; }, 4.0);
  const BedLevel bed = level(4000, 300, 2000, 4.0);
  const RegimeVerdict v = classify_discharge(times, 0.0, 4.0, bed, criteria());
  CHECK(v.regime == FlowRegime::continuous);
  CHECK(v.start_rate == Approx(3000).epsilon(0.05));
}

TEST_CASE("a stop shorter than arch_time is not an arch and too few windows are too short",
          "[discharge_regime]") {
  // stopped only for the last 0.3 s: not yet judged stable
  const auto times = stream([](double t) { return t < 3.7 ? 3000.0 : 0.0; }, 4.0);
  const BedLevel bed = level(4000, 300, 2000, 4.0);
  CHECK(classify_discharge(times, 0.0, 4.0, bed, criteria()).regime != FlowRegime::stable_arch);
  CHECK(classify_discharge(times, 0.0, 0.5, bed, criteria()).regime == FlowRegime::too_short);
  // without a bed record a stop is an arch, and the reason says the bin was not checked
  const auto stop = stream([](double t) { return t < 1.0 ? 3000.0 : 0.0; }, 4.0);
  const RegimeVerdict v = classify_discharge(stop, 0.0, 4.0, BedLevel{}, criteria());
  CHECK(v.regime == FlowRegime::stable_arch);
  CHECK_THAT(v.reason, Contains("not recorded"));
}
