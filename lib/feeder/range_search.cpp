#include "feeder/range_search.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace screwdem {

namespace {

double snap(const RangeSpec& s, double k) {
  const double steps = std::round((k - s.low) / s.resolution);
  return std::clamp(s.low + steps * s.resolution, s.low, s.high);
}

bool probed(const std::vector<RangeProbe>& probes, double k) {
  return std::any_of(probes.begin(), probes.end(),
                     [&](const RangeProbe& p) { return std::abs(p.cohesion - k) < 1e-9; });
}

// the bracket the search narrows: the highest flow below the lowest arch
struct Bracket {
  double flow = -1, arch = -1;  // -1: none
};

Bracket bracket_of(const std::vector<RangeProbe>& probes) {
  Bracket b;
  for (const RangeProbe& p : probes)
    if (p.arched && (b.arch < 0 || p.cohesion < b.arch)) b.arch = p.cohesion;
  for (const RangeProbe& p : probes)
    if (!p.arched && (b.arch < 0 || p.cohesion < b.arch) && p.cohesion > b.flow) b.flow = p.cohesion;
  return b;
}

}  // namespace

std::string cohesion_label(double cohesion) {
  std::ostringstream s;
  s << std::round(cohesion * 1000) / 1000;
  return s.str();
}

RangeAnswer range_answer(const RangeSpec& spec, const std::vector<RangeProbe>& probes) {
  RangeAnswer a;
  if (probes.empty()) {
    a.summary = "no probe has finished";
    return a;
  }
  const auto lowest = std::min_element(probes.begin(), probes.end(),
      [](const RangeProbe& x, const RangeProbe& y) { return x.cohesion < y.cohesion; });
  const auto highest = std::max_element(probes.begin(), probes.end(),
      [](const RangeProbe& x, const RangeProbe& y) { return x.cohesion < y.cohesion; });
  a.flows_at_low = !lowest->arched && std::abs(lowest->cohesion - spec.low) < 1e-9;
  a.arches_at_high = highest->arched && std::abs(highest->cohesion - spec.high) < 1e-9;
  const Bracket b = bracket_of(probes);
  a.flows_up_to = b.flow;
  // the lowest arch above every flow, and whether flows and arches mix
  double last_flow = -1;
  for (const RangeProbe& p : probes)
    if (!p.arched) last_flow = std::max(last_flow, p.cohesion);
  for (const RangeProbe& p : probes)
    if (p.arched && p.cohesion > last_flow && (a.arch_from < 0 || p.cohesion < a.arch_from))
      a.arch_from = p.cohesion;
  a.monotone = b.arch < 0 || last_flow < b.arch;
  if (!a.monotone) a.mixed_from = b.arch, a.mixed_to = last_flow;

  std::ostringstream s;
  if (lowest->arched && std::abs(lowest->cohesion - spec.low) < 1e-9 && a.monotone) {
    s << "stable arch already at the lowest cohesion probed, k = " << cohesion_label(spec.low) << " |mg|";
    a.done = true;
  } else if (b.arch < 0) {
    s << "flows at every cohesion probed, up to k = " << cohesion_label(last_flow) << " |mg|";
    a.done = std::abs(last_flow - spec.high) < 1e-9;
  } else {
    s << "flows up to k = " << cohesion_label(a.flows_up_to) << " |mg|, stable arch from "
      << (a.arch_from < 0 ? "no cohesion probed" : "k = " + cohesion_label(a.arch_from) + " |mg|");
    if (!a.monotone)
      s << "; between k = " << cohesion_label(a.mixed_from) << " and " << cohesion_label(a.mixed_to)
        << " |mg| arches and flows mix (a noisy boundary: the range ends somewhere in "
        << cohesion_label(a.flows_up_to) << " to " << cohesion_label(a.arch_from < 0 ? spec.high : a.arch_from)
        << " |mg|)";
    else
      s << " (bracket " << cohesion_label(a.arch_from - a.flows_up_to) << " |mg|)";
  }
  a.summary = s.str();
  if (!a.done) a.done = next_probes(spec, probes).empty();
  return a;
}

std::vector<double> next_probes(const RangeSpec& spec, const std::vector<RangeProbe>& probes) {
  std::vector<double> next;
  auto want = [&](double k) {
    k = snap(spec, k);
    if (!probed(probes, k) && std::find(next.begin(), next.end(), k) == next.end() &&
        static_cast<int>(next.size()) < std::max(1, spec.parallel))
      next.push_back(k);
  };
  // the two ends first: a range needs a flow below and an arch above
  if (!probed(probes, spec.low) || !probed(probes, spec.high)) {
    want(spec.high);
    want(spec.low);
    return next;
  }
  const Bracket b = bracket_of(probes);
  if (b.arch < 0) return next;                            // flows everywhere up to high
  if (b.flow < 0) return next;                            // arches at low already
  double last_flow = -1;
  for (const RangeProbe& p : probes)
    if (!p.arched) last_flow = std::max(last_flow, p.cohesion);
  const bool mixed = last_flow > b.arch;
  if (b.arch - b.flow > spec.resolution * (1 + 1e-9)) {
    // split the bracket into parallel + 1 parts on the grid
    const int parts = std::max(1, spec.parallel) + 1;
    for (int i = 1; i < parts; ++i) want(b.flow + (b.arch - b.flow) * i / parts);
    // a bracket of two grid steps splits only at its middle
    if (next.empty()) want(b.flow + spec.resolution);
    return next;
  }
  // sharp: confirm one step above the first arch (once), unless already mixed
  if (spec.confirm && !mixed && b.arch + spec.resolution <= spec.high + 1e-9)
    want(b.arch + spec.resolution);
  return next;
}

}  // namespace screwdem
