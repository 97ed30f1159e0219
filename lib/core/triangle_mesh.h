// A plain triangle list: what every mesh becomes once it is inside screwdem
// (the OpenVDB MeshDataAdapter idea: file formats stop at lib/io).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace screwdem {

/// Vertices in metres; triangles index them, counter-clockwise when seen
/// from outside, so (b - a) x (c - a) points out of the solid.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t size() const { return triangles.size(); }
  const Vec3& corner(std::size_t t, int k) const { return vertices[triangles[t][k]]; }
};

}  // namespace screwdem
