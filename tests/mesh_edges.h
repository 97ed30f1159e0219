// A small, independent check of a triangle mesh for the screw tests: every
// edge used by exactly two triangles in opposite directions, no zero-area
// triangles, and (for small meshes) no two triangles crossing each other.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/vec3.h"
#include "core/triangle_mesh.h"

namespace screwdem::test {

struct EdgeReport {
  std::size_t edges = 0;       // undirected edges
  std::size_t bad_edges = 0;   // not exactly one use in each direction
  std::size_t degenerate = 0;  // triangles of zero area or with a repeated vertex
  std::string first_problem;   // where, for the failure message
  bool closed() const { return bad_edges == 0 && degenerate == 0; }
};

inline EdgeReport check_edges(const TriangleMesh& mesh) {
  EdgeReport r;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;  // directed edge -> count
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3 n =
        (mesh.corner(t, 1) - mesh.corner(t, 0)).cross(mesh.corner(t, 2) - mesh.corner(t, 0));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] || !(n.norm() > 0)) {
      if (r.first_problem.empty()) r.first_problem = "degenerate triangle " + std::to_string(t);
      ++r.degenerate;
    }
    for (int k = 0; k < 3; ++k) ++uses[{tri[k], tri[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : uses) {
    if (e.first < e.second || !uses.count({e.second, e.first})) ++r.edges;
    const auto back = uses.find({e.second, e.first});
    const bool ok = n == 1 && back != uses.end() && back->second == 1;
    if (!ok) {
      ++r.bad_edges;
      if (r.first_problem.empty()) {
        const Vec3& p = mesh.vertices[e.first];
        r.first_problem = "edge " + std::to_string(e.first) + "-" + std::to_string(e.second) +
                          " used " + std::to_string(n) + " times forward, " +
                          std::to_string(back == uses.end() ? 0 : back->second) +
                          " backward, near (" + std::to_string(p.x()) + ", " +
                          std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
      }
    }
  }
  return r;
}

// does the open segment p-q pass through the interior of triangle abc?
inline bool segment_hits_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                  const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  const double scale = n.norm() * (q - p).norm();
  if (dp * dq >= 0 || std::abs(dp - dq) < 1e-12 * scale) return false;
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  const double inside = 1e-12 * n.squaredNorm();  // strictly inside, not on an edge
  return n.dot((b - a).cross(x - a)) > inside && n.dot((c - b).cross(x - b)) > inside &&
         n.dot((a - c).cross(x - c)) > inside;
}

// pairs of triangles without a shared vertex whose edges pierce each other
// (brute force with bounding boxes: for meshes of a few thousand triangles)
inline std::size_t count_crossings(const TriangleMesh& mesh) {
  const std::size_t n = mesh.size();
  std::vector<Vec3> lo(n), hi(n);
  for (std::size_t t = 0; t < n; ++t) {
    lo[t] = mesh.corner(t, 0).cwiseMin(mesh.corner(t, 1)).cwiseMin(mesh.corner(t, 2));
    hi[t] = mesh.corner(t, 0).cwiseMax(mesh.corner(t, 1)).cwiseMax(mesh.corner(t, 2));
  }
  std::size_t crossings = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((lo[i].array() > hi[j].array()).any() || (lo[j].array() > hi[i].array()).any()) continue;
      const auto& ti = mesh.triangles[i];
      const auto& tj = mesh.triangles[j];
      bool shared = false;
      for (auto a : ti)
        for (auto b : tj) shared = shared || a == b;
      if (shared) continue;
      bool hit = false;
      for (int k = 0; k < 3 && !hit; ++k) {
        hit = segment_hits_triangle(mesh.corner(i, k), mesh.corner(i, (k + 1) % 3),
                                    mesh.corner(j, 0), mesh.corner(j, 1), mesh.corner(j, 2)) ||
              segment_hits_triangle(mesh.corner(j, k), mesh.corner(j, (k + 1) % 3),
                                    mesh.corner(i, 0), mesh.corner(i, 1), mesh.corner(i, 2));
      }
      if (hit) ++crossings;
    }
  }
  return crossings;
}

}  // namespace screwdem::test
