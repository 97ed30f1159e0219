// A feeder run judged by the working-range protocol, the one place that
// turns a feeder, its [measure] criteria and a run's record into the
// regime and the designer's figures (the run driver and `screwdem judge`
// both call it).
#pragma once

#include <string>
#include <vector>

#include "feeder/discharge_figures.h"
#include "feeder/discharge_regime.h"
#include "feeder/feeder.h"
#include "feeder/feeder_pictures.h"
#include "feeder/measure_spec.h"

namespace screwdem {

struct FeederVerdict {
  RegimeVerdict regime;
  DischargeFigures figures;   ///< while the feeder ran: to an arch or an emptied bin
  double empty_bin_level = 0; ///< particles: below it the bin counts as empty
};

/// About one layer of particles over the trough's opening (bin length x
/// casing diameter / d^2): the bed below which a bin counts as empty.
double empty_bin_level(const Feeder& feeder, double particle_diameter);

/// What a run's record says: discharge `times` (s) and `masses` (kg), the
/// bed over the screw, the screw turning from `run_start` to `run_end` (s),
/// and the series' time (s) and drive power (W; empty when not measured).
struct FeederRecord {
  const std::vector<double>& times;
  const std::vector<double>& masses;
  const BedLevel& bed;
  double run_start, run_end;
  const std::vector<double>& series_time;
  const std::vector<double>& drive_power;
};

FeederVerdict judge_feeder_discharge(const Feeder& feeder, const MeasureSpec& measure,
                                     double particle_diameter, const FeederRecord& record);

/// The slab picture of a feeder's particles: |y| < d, its bin and casing outlined.
SlabPicture feeder_slab(const Feeder& feeder, double particle_diameter,
                        const std::vector<Vec3>& position, const std::vector<Vec3>& velocity,
                        const std::vector<double>& radius, const std::string& title);

}  // namespace screwdem
