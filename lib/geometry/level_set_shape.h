// A level set as a wall shape: trilinear distance and its gradient at any
// point, read through a per-thread cache of the tree's nodes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "geometry/level_set.h"
#include "geometry/shape.h"

namespace screwdem {

/// A solid wall given by a narrow-band level set (body frame, m). sample()
/// returns the trilinear interpolant of the voxel distances at `p` and the
/// normalised gradient of that interpolant as the normal. Thread-safe: each
/// thread keeps its own cache of the last leaf and internal node it read for
/// each shape (up to 8 shapes per thread), so coherent queries (particles
/// sorted in space) mostly read one leaf. Not copyable; share it as
/// std::shared_ptr<const Shape>.
class LevelSetShape final : public Shape {
 public:
  /// `name` goes into describe() (e.g. "screw blade").
  explicit LevelSetShape(LevelSet level_set, std::string name = "level set");
  LevelSetShape(const LevelSetShape&) = delete;
  LevelSetShape& operator=(const LevelSetShape&) = delete;

  /// Signed distance (m, negative inside) and unit outward normal at `p`
  /// (m). False when the interpolated distance is >= `reach` (m) or the point
  /// lies outside the exterior band, where the field only knows the distance
  /// is at least exterior_band: see reach_limit(). A point inside the solid
  /// deeper than the interior band reads -interior_band with a +z normal
  /// (the field holds no direction there), so it is never missed.
  bool sample(const Vec3& p, double reach, SurfaceSample& out) const override;
  /// Box of the active voxels (surface and bands), m.
  Aabb bounds() const override;
  std::string describe() const override;

  /// The largest reach (m) for which distances are those of the mesh:
  /// the exterior band less two voxels of interpolation stencil. A scene
  /// needs particle radius + skin + overlap below this.
  double reach_limit() const;
  const LevelSet& level_set() const { return level_set_; }

 private:
  LevelSet level_set_;
  std::string name_;
  std::shared_ptr<const void> grid_;  // the openvdb::FloatGrid, kept alive
  const void* tree_ = nullptr;        // its tree, read by the samplers
  std::uint64_t id_ = 0;              // never reused, keys the per-thread caches
  Vec3 origin_ = Vec3::Zero();        // world position of voxel (0, 0, 0), m
  double voxel_ = 0, inv_voxel_ = 0;  // m, 1/m
  double exterior_ = 0;               // value beyond the exterior band, m
  double index_lo_[3] = {0, 0, 0}, index_hi_[3] = {0, 0, 0};  // stencil bases that touch the band
  Aabb bounds_;
};

}  // namespace screwdem
