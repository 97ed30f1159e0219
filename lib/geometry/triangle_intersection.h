// Whether two triangles of a mesh intersect, decided exactly (on
// exact_predicates.h): the narrow phase of the self-intersection check.
#pragma once

#include <array>
#include <cstdint>

#include "core/vec3.h"

namespace screwdem {

/// A triangle's corners with their position ids (equal ids: the same point).
struct MeshTriangle {
  std::array<Vec3, 3> corner;
  std::array<std::uint32_t, 3> id;
};

/// The coordinate a triangle drops to be seen in a plane without
/// collapsing (0, 1 or 2: x, y or z), or -1 if its corners are collinear.
int projection_axis(const MeshTriangle& t);

/// Whether closed triangles `p` and `q` meet anywhere beyond what they share
/// by position id: nothing, a corner (then only that point may be common)
/// or an edge (then only that edge may be). So neighbours that touch at
/// their shared edge or corner do not intersect; a crossing, a corner or
/// edge of one touching the other elsewhere, and a coplanar overlap do.
/// Triangles with the same three ids (duplicates) do not; the mesh check
/// reports those on its own. Both must be non-degenerate
/// (projection_axis >= 0, three distinct ids); `p_axis` and `q_axis` are
/// their projection_axis.
bool triangles_intersect(const MeshTriangle& p, int p_axis, const MeshTriangle& q, int q_axis);

}  // namespace screwdem
