// A level set as a wall shape: trilinear distance and its gradient at any
// point, read through a flat table of the tree's leaves.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "geometry/level_set.h"
#include "geometry/shape.h"

namespace screwdem {

/// A solid wall given by a narrow-band level set (body frame, m). sample()
/// returns the trilinear interpolant of the voxel distances at `p` and the
/// normalised gradient of that interpolant as the normal. The tree is read
/// through a flat lookup table built once (a few MB: one pointer per leaf
/// position of the active box), so a query is two table loads and the
/// eight corner values, the same cost from every thread and with no
/// per-thread state: const and thread-safe. Not copyable; share it as
/// std::shared_ptr<const Shape>.
class LevelSetShape final : public Shape {
 public:
  /// `name` goes into describe() (e.g. "screw blade").
  explicit LevelSetShape(LevelSet level_set, std::string name = "level set");
  ~LevelSetShape() override;
  LevelSetShape(const LevelSetShape&) = delete;
  LevelSetShape& operator=(const LevelSetShape&) = delete;

  /// Signed distance (m, negative inside) and unit outward normal at `p`
  /// (m). False when the interpolated distance is >= `reach` (m) or the point
  /// lies outside the exterior band, where the field only knows the distance
  /// is at least exterior_band: see reach_limit(). A point inside the solid
  /// deeper than the interior band reads -interior_band with a +z normal
  /// (the field holds no direction there), so it is never missed.
  bool sample(const Vec3& p, double reach, SurfaceSample& out) const override;
  /// On a miss, free_travel = (value - reach) / lipschitz(), or the distance
  /// to the active box from outside it: the interpolant cannot fall faster.
  bool sample_or_free_travel(const Vec3& p, double reach, SurfaceSample& out,
                             double& free_travel) const override;
  bool has_free_travel() const override { return true; }
  /// Box of the active voxels (surface and bands), m.
  Aabb bounds() const override;
  std::string describe() const override;

  /// The largest reach (m) for which distances are those of the mesh:
  /// the exterior band less two voxels of interpolation stencil. A scene
  /// needs particle radius + skin + overlap below this.
  double reach_limit() const;
  const LevelSet& level_set() const { return level_set_; }
  /// A Lipschitz constant of the interpolated distance (dimensionless, >= 1):
  /// the norm of the per-axis largest difference between neighbouring voxels
  /// over the voxel size. A trilinear interpolant's partial derivative along
  /// an axis never exceeds its largest edge difference along that axis, so
  /// the field changes by at most lipschitz() * |move| (a sign error in a
  /// thin part shows up as a large constant, not as a missed contact).
  double lipschitz() const { return lipschitz_; }
  /// Memory of the lookup table, bytes (the grid's own is in level_set().stats()).
  std::size_t table_bytes() const;

 private:
  struct Table;
  LevelSet level_set_;
  std::string name_;
  std::shared_ptr<const void> grid_;  // the openvdb::FloatGrid, whose leaves the table points into
  std::unique_ptr<const Table> table_;
  const float* const* const* nodes_ = nullptr;  // the table's blocks, one per 128^3 voxels
  int table_origin_[3] = {0, 0, 0};             // first voxel of the table, index space
  int table_dims_[3] = {0, 0, 0};               // blocks along each axis
  Vec3 origin_ = Vec3::Zero();                  // world position of voxel (0, 0, 0), m
  double voxel_ = 0, inv_voxel_ = 0;            // m, 1/m
  double exterior_ = 0;                         // value beyond the exterior band, m
  double index_lo_[3] = {0, 0, 0}, index_hi_[3] = {0, 0, 0};  // stencil bases that touch the band
  Aabb bounds_;
  double lipschitz_ = 1;
  template <bool kFreeTravel>
  bool sample_impl(const Vec3& p, double reach, SurfaceSample& out, double* free_travel) const;
};

}  // namespace screwdem
