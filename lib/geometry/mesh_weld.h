// Vertices at exactly the same position, found and merged: what edge checks,
// pseudo-normals and file import need from a triangle soup.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "core/triangle_mesh.h"

namespace screwdem {

/// For each vertex, the id of its position: vertices at exactly the same
/// position (bit for bit, with -0 and +0 alike) share an id. Ids count from 0
/// in order of first appearance; `distinct` receives how many there are.
std::vector<std::uint32_t> position_ids(const std::vector<Vec3>& vertices, std::size_t& distinct);

/// The mesh with vertices at exactly the same position merged into one (kept
/// in order of first appearance, coordinates unchanged, m). Triangles keep
/// their order and corner order. Throws Error if a triangle refers to a
/// vertex past the list.
TriangleMesh weld_exact(const TriangleMesh& mesh);

}  // namespace screwdem
