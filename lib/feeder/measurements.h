// The measurements a scene asks for, sampled between steps: box forces,
// drive torque and power, blade tip heights, the force network and the
// velocity field. Each adds columns to the time series or a result of its
// own; writing them is the run driver's (lib/app), through lib/io.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/series_column.h"
#include "dem/scene.h"
#include "dem/state.h"
#include "feeder/feeder.h"
#include "feeder/measure_spec.h"
#include "screws/blade_profile.h"

namespace screwdem {

/// What the measurements need to know about the screw (none: screw_body < 0).
struct ScrewContext {
  int screw_body = -1;                 ///< index into Scene::bodies
  std::vector<BladeProfile> blades;    ///< of the design as fitted to the casing
  /// a mesh screw's tip radii, measured from its mesh (used instead of `blades`)
  std::shared_ptr<const MeshScrewGeometry> mesh;
  double blade_area_per_pitch = 0;     ///< m^2
  /// the bin's column over the trough, m (0: no bin): the bed over the screw
  double bin_length = 0, casing_radius = 0;
};

/// The cells along x, y and z of a velocity field of cubic cells of `cell`
/// m over `domain`, in doubles (a cell of 1e-7 m makes an axis's count
/// overflow an int); their product may be at most kMaxVelocityCells.
Vec3 velocity_cells_along(const Aabb& domain, double cell);
inline constexpr double kMaxVelocityCells = 5e7;

/// The screw of a built feeder (none when it is not present).
ScrewContext screw_context(const Feeder& feeder);

/// Where each measurement's columns are among Measurements::columns().
struct MeasurementColumns {
  std::vector<std::size_t> box_forces;   ///< one per [measure] box, in |mg|
  std::optional<std::size_t> screw_angle, drive_torque, drive_power;
  std::vector<std::size_t> blade_tips;   ///< above, below for each blade_tips position, m
  /// particles over the screw (bed_over_screw), in every feeder run: what
  /// the working-range protocol tells an arch from an emptied bin by
  std::optional<std::size_t> bed_over_screw;
};

/// Contacts in the force-network slab at one time: lines between the
/// centres of the particles in contact, with their normal force.
struct ForceNetwork {
  double time = 0;  ///< s
  std::vector<Vec3> from, to;             ///< m
  std::vector<double> normal_force_mg;    ///< in units of the lightest particle's weight
};

/// The mean velocity binned on a grid of cubic cells over the run phase.
struct VelocityField {
  Vec3 origin;       ///< m, the corner of cell (0, 0, 0)
  double cell = 0;   ///< m
  Int3 dims;         ///< cells along x, y, z
  std::vector<double> mean;       ///< m/s, 3 per cell, x fastest
  std::vector<double> occupancy;  ///< mean particles per cell per sample
};

class Measurements {
 public:
  /// Throws Error when a measurement needs a screw the scene does not have.
  Measurements(const Scene& scene, const MeasureSpec& spec, ScrewContext screw);
  ~Measurements();

  /// The extra time-series columns, in the order sample() appends them.
  const std::vector<SeriesColumn>& columns() const { return columns_; }
  /// Which of them is which.
  const MeasurementColumns& where() const { return where_; }
  /// Append the values of the extra columns for the state now.
  void sample(const State& state, std::vector<double>& values);
  /// Add the state to the velocity field; the force network when one is due
  /// (run phase only, every force_network.interval).
  std::optional<ForceNetwork> after_sample(const State& state);
  /// The velocity field so far (none unless the scene asks for it).
  std::optional<VelocityField> velocity_field() const;
  /// The |mg| unit of the box forces, N.
  double weight() const { return weight_; }

 private:
  ForceNetwork network_at(const State& state) const;

  const Scene& scene_;
  MeasureSpec spec_;
  ScrewContext screw_;
  std::vector<SeriesColumn> columns_;
  MeasurementColumns where_;
  double weight_ = 1;
  double next_network_ = 0;
  struct VelocityGrid;
  std::unique_ptr<VelocityGrid> velocity_;
};

}  // namespace screwdem
