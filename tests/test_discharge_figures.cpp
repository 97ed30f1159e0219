// A feeder designer's figures against a discharge record built with a
// known period and variance.
#include <catch2/catch.hpp>

#include <cmath>

#include "feeder/discharge_figures.h"

using namespace screwdem;

namespace {

// discharges whose rate is q0 (1 + a sin(2 pi f t)), placed deterministically:
// the n-th particle leaves when the integral of the rate reaches n
std::vector<double> periodic_record(double q0, double a, double f, double end) {
  std::vector<double> times;
  double integral = 0, next = 0.5;
  const double dt = 1e-6;
  for (double t = 0; t < end; t += dt) {
    integral += q0 * (1 + a * std::sin(2 * M_PI * f * t)) * dt;
    while (integral >= next) times.push_back(t), next += 1;
  }
  return times;
}

}  // namespace

TEST_CASE("the spectrum peaks at the blade-passing frequency with the record's amplitude",
          "[discharge_figures]") {
  // 600 rpm, one flight: 10 Hz; the rate swings by 40 % at that frequency
  const double q0 = 3000, a = 0.4, f = 10.0;
  const auto times = periodic_record(q0, a, f, 4.0);
  const std::vector<double> masses(times.size(), 2e-5);
  DischargeContext k;
  k.rpm = 600;
  k.flights = 1;
  k.swept_throughput = 6000;
  k.mean_drive_power = 12.0;
  const DischargeFigures g = discharge_figures(times, masses, 1.0, 4.0, k);
  CHECK(g.blade_pass_frequency == Approx(10.0));
  CHECK(g.peak_frequency == Approx(10.0).margin(0.34));  // the resolution is 1 / 3 s
  const double peak = *std::max_element(g.amplitude.begin(), g.amplitude.end());
  CHECK(peak == Approx(a * q0).epsilon(0.05));
  CHECK(g.mean_rate == Approx(q0).epsilon(0.005));
  CHECK(g.volumetric_efficiency == Approx(0.5).epsilon(0.005));
  // 12 W over 3000 x 2e-5 = 0.06 kg/s: 200 J/kg
  CHECK(g.specific_drive_energy == Approx(200).epsilon(0.005));
  // windows of a whole period average the sine away: almost no variation
  CHECK(g.cv_blade_pass >= 0);
  CHECK(g.cv_blade_pass < 0.01);
  CHECK(g.cv_revolution == Approx(g.cv_blade_pass).margin(1e-12));  // one flight
}

TEST_CASE("the windowed coefficient of variation is the record's known variance",
          "[discharge_figures]") {
  // windows alternate between 20 and 40 discharges: mean 30, standard deviation 10
  std::vector<double> times;
  const double w = 0.05;
  for (int i = 0; i < 40; ++i) {
    const int n = i % 2 ? 40 : 20;
    for (int j = 0; j < n; ++j) times.push_back(i * w + (j + 0.5) * w / n);
  }
  CHECK(windowed_cv(times, 0.0, 40 * w, w) == Approx(10.0 / 30.0).epsilon(1e-9));
  // windows of two alternations hold 60 each: no variation
  CHECK(windowed_cv(times, 0.0, 40 * w, 2 * w) == Approx(0.0).margin(1e-12));
  // fewer than two windows: unknown
  CHECK(windowed_cv(times, 0.0, 40 * w, 30 * w) == -1);
  // two flights halve the blade-passing period
  DischargeContext k;
  k.rpm = 600;
  k.flights = 2;
  const DischargeFigures g = discharge_figures(times, {}, 0.0, 2.0, k);
  CHECK(g.blade_pass_period == Approx(0.05));
  CHECK(g.specific_drive_energy == -1);  // no drive power measured
}
