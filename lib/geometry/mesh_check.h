// Validation and integral properties of a triangle mesh.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/aabb.h"
#include "core/triangle_mesh.h"

namespace screwdem {

/// What is wrong with a mesh, and its integrals. Empty problem lists mean a
/// closed, consistently and outward oriented, clean mesh.
struct MeshReport {
  std::size_t triangles = 0, vertices = 0;
  std::size_t non_finite_vertices = 0;   ///< vertices with a NaN or infinite coordinate
  std::size_t invalid_triangles = 0;     ///< triangles that refer to a missing or non-finite vertex
  std::size_t boundary_edges = 0;        ///< edges used by one triangle (not watertight)
  std::size_t non_manifold_edges = 0;    ///< edges used by more than two triangles
  std::size_t degenerate_triangles = 0;  ///< zero area or repeated vertex
  std::size_t duplicate_triangles = 0;   ///< same three vertices as another
  std::size_t inconsistent_edges = 0;    ///< neighbours that disagree on orientation
  std::size_t intersecting_pairs = 0;    ///< pairs of triangles that meet beyond what they share
  bool inward = false;                   ///< closed but oriented inside out (volume < 0)
  /// m^3: the divergence-theorem integral over the triangles, signed by
  /// orientation (positive when outward). A solid's volume only when the
  /// mesh is ok(): overlapping shells count their common part twice.
  double volume = 0;
  double area = 0;                       ///< m^2
  Aabb bounds;                           ///< m
  /// One line per problem, each with a count and the location (vertex
  /// coordinates or triangle index) of the first case, for error messages.
  std::vector<std::string> problems;
  bool ok() const { return problems.empty(); }
};

/// Check a mesh: watertightness, manifoldness, degenerate and duplicate
/// triangles, orientation, self-intersection (exact: self_intersection.h);
/// compute volume (m^3), area (m^2) and bounds (m).
/// Vertices at exactly the same position count as one, so an unwelded
/// triangle soup is judged by its geometry. Invalid triangles (a missing or
/// non-finite vertex) are reported and left out of everything else.
MeshReport check_mesh(const TriangleMesh& mesh);

/// A problem line if the mesh does not surround the axis through `origin`
/// (m) along `direction` (any length; it is normalised) as a screw's shaft
/// does; empty if it does. Points sampled on the axis over the mesh's axial
/// extent must be inside by the generalised winding number (robust to small
/// holes); the line says how many are not, and where the first one is.
std::string check_encloses_axis(const TriangleMesh& mesh, const Vec3& origin,
                                const Vec3& direction);

}  // namespace screwdem
