// Meshes and exact signed distances shared by the level-set tests: closed
// cylinders and boxes, built here so the tests need no mesh files.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/vec3.h"
#include "core/triangle_mesh.h"

namespace screwdem::test {

/// A closed cylinder about the x axis from x0 to x1 (m), radius r (m), as a
/// prism of `segments` sides with vertices on the circle, capped by fans.
/// (Not mesh_shapes.h's cylinder_mesh, which takes the radius first: one
/// name for both broke the one-definition rule and the linker kept one.)
inline TriangleMesh capped_cylinder_mesh(double x0, double x1, double r, int segments) {
  TriangleMesh m;
  const auto n = static_cast<std::uint32_t>(segments);
  for (int end = 0; end < 2; ++end) {
    for (std::uint32_t s = 0; s < n; ++s) {
      const double a = 2 * M_PI * s / n;
      m.vertices.emplace_back(end ? x1 : x0, r * std::cos(a), r * std::sin(a));
    }
  }
  const std::uint32_t c0 = 2 * n, c1 = 2 * n + 1;
  m.vertices.emplace_back(x0, 0, 0);
  m.vertices.emplace_back(x1, 0, 0);
  for (std::uint32_t s = 0; s < n; ++s) {
    const std::uint32_t t = (s + 1) % n;
    // side quad, outward; caps face -x and +x
    m.triangles.push_back({s, t, n + t});
    m.triangles.push_back({s, n + t, n + s});
    m.triangles.push_back({c0, t, s});
    m.triangles.push_back({c1, n + s, n + t});
  }
  return m;
}

/// Exact signed distance (m) to the capped cylinder of capped_cylinder_mesh (the
/// circle, not the prism: they differ by r (1 - cos(pi / segments))).
inline double cylinder_sdf(const Vec3& p, double x0, double x1, double r) {
  const double radial = std::hypot(p.y(), p.z()) - r;
  const double axial = std::abs(p.x() - 0.5 * (x0 + x1)) - 0.5 * (x1 - x0);
  const double out = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  return out + std::min(std::max(radial, axial), 0.0);
}

/// A box with centre `c`, half sizes `h` (m) along the columns of the
/// rotation `R` (its local axes), 12 outward triangles.
inline TriangleMesh box_mesh(const Vec3& c, const Vec3& h, const Mat3& R) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k) {
    const Vec3 local((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
    m.vertices.push_back(c + R * local);
  }
  // corners by bits (x, y, z); each face as two counter-clockwise triangles seen from outside
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                 {4, 5, 7}, {4, 7, 6},   // +z
                 {0, 1, 5}, {0, 5, 4},   // -y
                 {2, 6, 7}, {2, 7, 3},   // +y
                 {0, 4, 6}, {0, 6, 2},   // -x
                 {1, 3, 7}, {1, 7, 5}};  // +x
  return m;
}

/// Exact signed distance (m) to the box of box_mesh.
inline double box_sdf(const Vec3& p, const Vec3& c, const Vec3& h, const Mat3& R) {
  const Vec3 q = (R.transpose() * (p - c)).cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// The angle between two unit vectors, degrees.
inline double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI;
}

}  // namespace screwdem::test
