// Flowrate at the outlet and the flow regime, from the discharge records.
#pragma once

#include <string>
#include <vector>

#include "dem/state.h"
#include "feeder/feeder.h"
#include "feeder/measure_spec.h"

namespace screwdem {

/// The flowrate series and what it says about the flow.
struct FlowAnalysis {
  std::vector<double> window_start;      ///< s, start of each window (run phase only)
  std::vector<double> particles_per_s;   ///< particles/s in each window
  std::vector<double> kg_per_s;          ///< kg/s in each window
  std::vector<double> per_blade_area;    ///< particles/s per m^2 of blade area per pitch
  double steady_from = 0, steady_to = 0; ///< s, the averaging period
  double mean_particles_per_s = 0;       ///< over the steady period
  double mean_kg_per_s = 0;
  double mean_per_blade_area = 0;        ///< particles/(s m^2)
  double stopped_since = -1;             ///< s, last discharge time if the flow stopped (-1: flowing)
  /// "continuous", "intermittent", "stable arch", or "too short" when the
  /// steady period holds fewer than 3 windows.
  std::string regime;
  std::string reason;  ///< the criterion that decided, in words
};

/// How the flow is judged.
struct FlowCriteria {
  double window = 0.1;        ///< s, width of the flowrate windows
  double steady_after = 0.5;  ///< s after the run starts: the steady period begins
  double arch_time = 0.5;     ///< s at the end of the run judged for a stable arch
  /// particles/s the screw could carry: its swept volume times the turns per
  /// second and a solid fraction of 0.55 (0: unknown, then only a flow of
  /// exactly zero counts as stopped)
  double swept_throughput = 0;
  double arch_fraction = 0.02;  ///< stopped: below this fraction of swept_throughput
  double blade_area = 0;        ///< m^2 per pitch, for the normalised flowrate (0: unknown)
};

/// The criteria a scene asks for ([measure]), with the feeder's blade area
/// and swept throughput (both unknown without a feeder).
FlowCriteria flow_criteria(const MeasureSpec& spec, const Feeder& feeder);

/// Windows from `run_start` to `run_end` (s). Regime criteria (docs/feeder.md):
/// stable arch when the mean flowrate over the last arch_time is below
/// arch_fraction of the swept throughput (what still trickles out is the
/// casing emptying: the bed above has stopped feeding); intermittent when
/// some steady window falls below 10 % of the steady mean or their
/// coefficient of variation exceeds 0.5; continuous otherwise.
FlowAnalysis analyse_flow(const std::vector<DischargeRecord>& discharges, double run_start,
                          double run_end, const FlowCriteria& criteria);

}  // namespace screwdem
