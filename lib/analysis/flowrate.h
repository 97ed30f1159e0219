// Flowrate at the outlet and the flow regime, from the discharge records.
#pragma once

#include <string>
#include <vector>

#include "dem/state.h"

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

/// Windows of `window` s from `run_start` to `run_end` (s); the steady period
/// starts `steady_after` s after run_start. Regime criteria (docs/feeder.md):
/// stable arch when nothing is discharged in the last `arch_time` s (or in
/// the whole steady period); intermittent when some steady window falls
/// below 10 % of the steady mean or their coefficient of variation exceeds
/// 0.5; continuous otherwise. `blade_area` m^2 per pitch (0: unknown).
FlowAnalysis analyse_flow(const std::vector<DischargeRecord>& discharges, double run_start,
                          double run_end, double window, double steady_after, double arch_time,
                          double blade_area);

}  // namespace screwdem
