// The measurements a scene asks for, sampled between steps: box forces,
// drive torque and power, blade tip heights, the force network and the
// velocity field. Each adds columns to the time series or files of its own.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feeder/measure_spec.h"
#include "dem/scene.h"
#include "dem/state.h"
#include "io/run_output.h"
#include "screws/blade_profile.h"

namespace screwdem {

/// What the measurements need to know about the screw (none: screw_body < 0).
struct ScrewContext {
  int screw_body = -1;                 ///< index into Scene::bodies
  std::vector<BladeProfile> blades;    ///< of the design as fitted to the casing
  double blade_area_per_pitch = 0;     ///< m^2
};

class Measurements {
 public:
  /// `out_dir` receives the force-network files. Throws Error when a
  /// measurement needs a screw the scene does not have.
  Measurements(const Scene& scene, const MeasureSpec& spec, ScrewContext screw,
               const std::string& out_dir);
  ~Measurements();

  /// The extra time-series columns, in the order sample() appends them.
  const std::vector<SeriesColumn>& columns() const { return columns_; }
  /// Append the values of the extra columns for the state now.
  void sample(const State& state, std::vector<double>& values);
  /// Files due at this time (force network), and the velocity field sum.
  void after_sample(const State& state);
  /// Write what is kept to the end (velocity field) into the output.
  void finish(RunOutput& out) const;
  /// The |mg| unit of the box forces, N.
  double weight() const { return weight_; }

 private:
  const Scene& scene_;
  MeasureSpec spec_;
  ScrewContext screw_;
  std::string out_dir_;
  std::vector<SeriesColumn> columns_;
  double weight_ = 1;
  double next_network_ = 0;
  int network_files_ = 0;
  std::vector<std::pair<double, std::string>> network_index_;  // time, file
  struct VelocityGrid;
  std::unique_ptr<VelocityGrid> velocity_;
};

}  // namespace screwdem
