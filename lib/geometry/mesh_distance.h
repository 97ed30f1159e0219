// Exact distance to a triangle mesh in double precision (a BVH of
// triangles): the independent reference for level-set accuracy.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/aabb.h"
#include "geometry/triangle_mesh.h"

namespace screwdem {

struct MeshClosest {
  double distance = 0;        ///< m, signed: negative inside a closed outward mesh
  Vec3 point = Vec3::Zero();  ///< nearest point on the mesh, m
  Vec3 normal = Vec3::UnitZ();  ///< unit, from the surface toward the query (outward inside-out corrected)
  std::uint32_t triangle = 0; ///< index of the nearest triangle
};

/// A bounding volume hierarchy over a mesh's triangles. Queries are const
/// and thread-safe.
class MeshDistance {
 public:
  explicit MeshDistance(TriangleMesh mesh);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;
  /// Nearest point and signed distance at `p` (m). The sign uses
  /// angle-weighted pseudo-normals, so it is right near edges and corners.
  MeshClosest closest(const Vec3& p) const;
  const TriangleMesh& mesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace screwdem
