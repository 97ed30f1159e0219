// The working range's bisection on constructed regime functions.
#include <catch2/catch.hpp>

#include <functional>

#include "feeder/range_search.h"

using namespace screwdem;
using Catch::Matchers::Contains;

namespace {

// run the search to its end on a regime function, counting the probes
RangeAnswer search(const RangeSpec& spec, const std::function<bool(double)>& arches,
                   std::vector<RangeProbe>& probes) {
  for (int round = 0; round < 100; ++round) {
    const std::vector<double> next = next_probes(spec, probes);
    if (next.empty()) break;
    REQUIRE(static_cast<int>(next.size()) <= spec.parallel);
    for (double k : next) probes.push_back({k, arches(k), arches(k) ? "stable arch" : "continuous", ""});
  }
  return range_answer(spec, probes);
}

}  // namespace

TEST_CASE("bisection finds a sharp end of the range to the resolution", "[range_search]") {
  RangeSpec spec;  // 0 to 25 |mg| at 0.5
  std::vector<RangeProbe> probes;
  const RangeAnswer a = search(spec, [](double k) { return k >= 13.3; }, probes);
  CHECK(a.done);
  CHECK(a.monotone);
  CHECK(a.flows_up_to == Approx(13.0));
  CHECK(a.arch_from == Approx(13.5));
  CHECK_THAT(a.summary, Contains("flows up to k = 13 |mg|, stable arch from k = 13.5 |mg|"));
  // bisection: the ends, about log2(50) splits, one confirmation
  CHECK(probes.size() <= 2 + 6 + 1);
  // every probe on the grid
  for (const RangeProbe& p : probes) CHECK(std::fmod(p.cohesion, 0.5) == Approx(0.0).margin(1e-12));
}

TEST_CASE("probes in parallel narrow the bracket in fewer rounds", "[range_search]") {
  RangeSpec spec;
  spec.parallel = 3;
  std::vector<RangeProbe> probes;
  int rounds = 0;
  for (; rounds < 50; ++rounds) {
    const auto next = next_probes(spec, probes);
    if (next.empty()) break;
    for (double k : next) probes.push_back({k, k >= 17.8, "", ""});
  }
  const RangeAnswer a = range_answer(spec, probes);
  CHECK(a.flows_up_to == Approx(17.5));
  CHECK(a.arch_from == Approx(18.0));
  CHECK(rounds <= 5);
}

TEST_CASE("a noisy boundary is reported as the band it found and not as a sharp end",
          "[range_search]") {
  // arches from 12, except for a flowing island at 12.5 to 13 (the noise of one run)
  RangeSpec spec;
  spec.low = 10;
  spec.high = 14;
  std::vector<RangeProbe> probes;
  const RangeAnswer a =
      search(spec, [](double k) { return k >= 12 && !(k >= 12.5 && k <= 13); }, probes);
  CHECK(a.done);
  CHECK_FALSE(a.monotone);
  CHECK(a.mixed_from == Approx(12.0));
  CHECK(a.mixed_to == Approx(12.5));
  CHECK(a.flows_up_to == Approx(11.5));
  CHECK(a.arch_from == Approx(14.0));  // the lowest arch above every flow it saw
  CHECK_THAT(a.summary, Contains("arches and flows mix"));
}

TEST_CASE("a range that does not end within the bounds says so", "[range_search]") {
  RangeSpec spec;
  std::vector<RangeProbe> flows, arches;
  const RangeAnswer f = search(spec, [](double) { return false; }, flows);
  CHECK(f.done);
  CHECK(f.arch_from == -1);
  CHECK_THAT(f.summary, Contains("flows at every cohesion probed, up to k = 25 |mg|"));
  const RangeAnswer a = search(spec, [](double) { return true; }, arches);
  CHECK(a.done);
  CHECK_THAT(a.summary, Contains("stable arch already at the lowest cohesion probed"));
  CHECK(arches.size() == 2);
}
