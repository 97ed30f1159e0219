// Closed triangle meshes built in code for the mesh tests: a box, an
// icosphere, a UV sphere and a capped cylinder, all outward oriented.
#pragma once

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "core/triangle_mesh.h"

namespace screwdem::test {

/// Flip every triangle of a convex mesh whose normal points toward `inside` (m).
inline void orient_outward(TriangleMesh& mesh, const Vec3& inside) {
  for (auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    if ((b - a).cross(c - a).dot((a + b + c) / 3 - inside) < 0) std::swap(t[1], t[2]);
  }
}

/// The box [lo, hi] (m): 8 vertices, 12 triangles, counter-clockwise from outside.
inline TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return m;
}

/// An icosahedron refined `levels` times, vertices on the sphere of `radius`
/// (m) about `centre`: 20 * 4^levels triangles.
inline TriangleMesh icosphere(double radius, int levels, const Vec3& centre = Vec3::Zero()) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  const double base[12][3] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                              {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                              {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  for (const auto& v : base) m.vertices.push_back(Vec3(v[0], v[1], v[2]).normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return middle[key] = static_cast<std::uint32_t>(m.vertices.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    for (const auto& t : m.triangles) {
      const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    m.triangles = std::move(finer);
  }
  orient_outward(m, Vec3::Zero());
  for (auto& v : m.vertices) v = centre + radius * v;
  return m;
}

/// A UV sphere of `radius` (m) with `rings` latitude bands and `segments`
/// longitudes: 2 * segments * (rings - 1) triangles.
inline TriangleMesh uv_sphere(double radius, int rings, int segments) {
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, radius);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = std::numbers::pi * i / rings, phi = 2 * std::numbers::pi * j / segments;
      m.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi),
                              radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
    }
  m.vertices.emplace_back(0, 0, -radius);
  const auto ring = [&](int i, int j) {
    return static_cast<std::uint32_t>(1 + (i - 1) * segments + (j % segments));
  };
  const auto south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    m.triangles.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  }
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  orient_outward(m, Vec3::Zero());
  return m;
}

/// A closed cylinder of `radius` (m) along x from x0 to x1 (m), its cross
/// section a regular polygon of `segments` sides; capped by fans.
inline TriangleMesh cylinder_mesh(double radius, double x0, double x1, int segments) {
  TriangleMesh m;
  for (double x : {x0, x1})
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      m.vertices.emplace_back(x, radius * std::cos(phi), radius * std::sin(phi));
    }
  m.vertices.emplace_back(x0, 0, 0);
  m.vertices.emplace_back(x1, 0, 0);
  const auto n = static_cast<std::uint32_t>(segments);
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::uint32_t k = (j + 1) % n;
    m.triangles.push_back({j, k, n + k});
    m.triangles.push_back({j, n + k, n + j});
    m.triangles.push_back({2 * n, k, j});
    m.triangles.push_back({2 * n + 1, n + j, n + k});
  }
  orient_outward(m, Vec3(0.5 * (x0 + x1), 0, 0));
  return m;
}

}  // namespace screwdem::test
