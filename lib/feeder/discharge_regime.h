// The working-range protocol's verdict on a feeder run: how the discharge
// ended, told apart from the bed's level above the screw, so that an
// emptied bin, a slow decay and an intermittent flow are never called an
// arch (docs/feeder.md, "Flow regimes").
#pragma once

#include <string>
#include <vector>

#include "core/vec3.h"

namespace screwdem {

/// How a run's discharge ended, from the most to the least flowing.
enum class FlowRegime {
  continuous,    ///< every window near the mean
  intermittent,  ///< the flow stops and restarts, or varies more than the threshold
  slow_decay,    ///< still flowing at the end, but at a fraction of its start
  bin_emptied,   ///< the powder above the screw ran out: the bin flowed until empty
  stable_arch,   ///< stopped while the bin still holds powder above the screw
  too_short,     ///< too few windows to judge
};

/// The name written in summary.json and tables: "continuous", "stable arch", ...
const char* regime_name(FlowRegime regime);

/// True for the regimes that end a working range: only a stable arch.
inline bool ends_working_range(FlowRegime regime) { return regime == FlowRegime::stable_arch; }

/// Particles in the bin above the top of the screw's casing, sampled in time.
struct BedLevel {
  std::vector<double> time;       ///< s
  std::vector<double> particles;  ///< particles above the screw at each time
};

/// Particles whose centres are in the bin's column over the trough opening
/// (-bin_length < x < 0, |y| < casing_radius, z > casing_radius, m): where
/// an arch stands; the dead zones on the floor beside the trough do not count.
double bed_over_screw(const std::vector<Vec3>& positions, double bin_length, double casing_radius);

/// The protocol's thresholds (scene keys under [measure], docs/feeder.md).
struct RegimeCriteria {
  double window = 0.1;          ///< s, the flowrate windows
  double steady_after = 0.3;    ///< s after the screw starts: the judged period begins
  double arch_time = 0.5;       ///< s the flow must stay stopped to be an arch
  double arch_fraction = 0.02;  ///< stopped: below this fraction of the swept throughput
  double swept_throughput = 0;  ///< particles/s the screw could carry (0: only no flow is stopped)
  /// particles above the screw below which the bin counts as empty: about
  /// one layer over the trough opening
  double min_bed = 0;
  double decay_fraction = 0.5;  ///< slow decay: the end rate below this fraction of the start
};

/// The verdict with its evidence.
struct RegimeVerdict {
  FlowRegime regime = FlowRegime::too_short;
  std::string reason;      ///< the criterion that decided, with its figures
  double stopped_since = -1;  ///< s: the flow has stayed stopped since (arch, emptied), else -1
  double end_rate = 0;     ///< particles/s over the last arch_time
  double start_rate = 0;   ///< particles/s over the first half of the judged period
  double bed_at_end = 0;   ///< particles above the screw at the last sample
  double emptied_at = -1;  ///< s: the first sample with the bed below min_bed, else -1
};

/// Judge the discharge times (s) between `run_start` and `run_end` (s),
/// with the bed's level above the screw over the same time (may be empty:
/// then a stopped flow cannot be told from an emptied bin, and is called a
/// stable arch only when the record says nothing against it; the reason says so).
RegimeVerdict classify_discharge(const std::vector<double>& discharge_times, double run_start,
                                 double run_end, const BedLevel& bed, const RegimeCriteria& criteria);

}  // namespace screwdem
