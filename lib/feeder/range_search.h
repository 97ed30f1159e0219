// The end of a design's working range: the cohesion at which its flow
// turns into a stable arch, found by bisection on probe runs. Pure logic:
// what to probe next, and what the probes say (the runs are the app's).
#pragma once

#include <string>
#include <vector>

namespace screwdem {

/// Where and how finely to look, cohesion in units of |mg|.
struct RangeSpec {
  double low = 0;           ///< |mg|, the least cohesion probed
  double high = 25;         ///< |mg|, the most
  double resolution = 0.5;  ///< |mg|: probes lie on this grid; stop when the bracket is this wide
  int parallel = 1;         ///< probes per round (the runs that can go side by side)
  /// probe once more one step above the first arch, so that a flow above it
  /// (a noisy boundary) is seen instead of reported as a sharp end
  bool confirm = true;
};

/// One probe run's outcome.
struct RangeProbe {
  double cohesion = 0;   ///< |mg|
  bool arched = false;   ///< its regime ends the working range (stable arch)
  std::string regime;    ///< the regime's name, for the evidence
  std::string reason;
};

/// What the probes say about the working range.
struct RangeAnswer {
  bool flows_at_low = false;   ///< the lowest probe flowed (a range was found above it)
  bool arches_at_high = false; ///< the highest probe arched
  double flows_up_to = -1;     ///< |mg|: the highest flowing probe below every arch (-1: none)
  double arch_from = -1;       ///< |mg|: the lowest arching probe above every flow (-1: none)
  bool monotone = true;        ///< no flowing probe above an arching one
  double mixed_from = -1, mixed_to = -1;  ///< |mg|: where arches and flows mix (not monotone)
  bool done = false;           ///< nothing more to probe at this resolution
  std::string summary;         ///< "flows up to k = X |mg|, stable arch from Y |mg|", or why not
};

/// The cohesions to probe next (at most spec.parallel, none already probed);
/// empty when the answer is done.
std::vector<double> next_probes(const RangeSpec& spec, const std::vector<RangeProbe>& probes);

/// The answer the probes give so far.
RangeAnswer range_answer(const RangeSpec& spec, const std::vector<RangeProbe>& probes);

/// A cohesion on the spec's grid, as a short name: "12.5", "18".
std::string cohesion_label(double cohesion);

}  // namespace screwdem
