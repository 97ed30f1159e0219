// Self-intersection of a triangle mesh: pairs of triangles that meet beyond
// the corner or edge they share (triangle_intersection.h), found through a
// bounding-volume hierarchy over the triangles' boxes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/triangle_mesh.h"

namespace screwdem {

struct SelfIntersections {
  std::size_t pairs = 0;  ///< intersecting pairs of triangles
  /// The first pair (lowest first index, then lowest second; first < second)
  /// when pairs > 0.
  std::uint32_t first = 0, second = 0;
};

/// Every pair of triangles of `mesh` that intersects. Vertices at exactly the
/// same position count as one (position_ids). Triangles on a missing or
/// non-finite vertex, with a repeated vertex or with collinear corners are
/// left out (the mesh check reports them on their own).
SelfIntersections find_self_intersections(const TriangleMesh& mesh);

/// The same by testing every pair (for tests: the reference for the
/// hierarchy).
SelfIntersections find_self_intersections_all_pairs(const TriangleMesh& mesh);

}  // namespace screwdem
