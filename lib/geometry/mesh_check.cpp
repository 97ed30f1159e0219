// Mesh validation: edges grouped by their two end positions tell
// watertightness, manifoldness and orientation; the divergence theorem
// gives the volume; winding numbers tell whether the axis is inside.
#include "geometry/mesh_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/vec3_text.h"
#include "geometry/mesh_weld.h"
#include "geometry/self_intersection.h"

namespace screwdem {
namespace {

// "1 boundary edge" / "12 boundary edges"
std::string count_text(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// the first case of a problem: lowest triangle index wins
struct First {
  std::size_t count = 0;
  std::size_t triangle = std::numeric_limits<std::size_t>::max();
  std::string where;
  // `location` builds the text only when this case is the first so far
  template <class F>
  void add(std::size_t t, F&& location) {
    ++count;
    if (t < triangle) triangle = t, where = location();
  }
};

// one directed use of an edge: position ids (i -> j) and its triangle
struct EdgeUse {
  std::uint64_t key;  // min id << 32 | max id
  std::uint32_t triangle;
  bool forward;  // i < j along the triangle's orientation
  bool operator<(const EdgeUse& o) const {
    return key != o.key ? key < o.key : triangle < o.triangle;
  }
};

// solid angle of triangle abc seen from the origin (Van Oosterom and
// Strackee 1983), sr, signed by orientation
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2 * std::atan2(numerator, denominator);
}

// the first case of each problem check_mesh looks for
struct Findings {
  First non_finite, invalid, degenerate, duplicate, boundary, non_manifold, inconsistent;
};

// the vertices => which are finite; the bounds of those in r, the others
// counted in f.non_finite
std::vector<bool> check_vertices(const TriangleMesh& mesh, MeshReport& r, Findings& f) {
  std::vector<bool> finite(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    finite[v] = mesh.vertices[v].allFinite();
    if (finite[v]) {
      r.bounds.include(mesh.vertices[v]);
    } else {
      ++f.non_finite.count;
      if (f.non_finite.where.empty())
        f.non_finite.where =
            "first vertex " + std::to_string(v) + " " + point_text(mesh.vertices[v]);
    }
  }
  return finite;
}

// the triangles and finite vertices => which triangles can be used at all;
// the others (a missing or non-finite vertex) counted in f.invalid
std::vector<bool> check_indices(const TriangleMesh& mesh, const std::vector<bool>& finite,
                                Findings& f) {
  std::vector<bool> usable(mesh.triangles.size(), true);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= mesh.vertices.size() || !finite[i]) {
        usable[t] = false;
        f.invalid.add(t, [&] {
          return "first triangle " + std::to_string(t) + " (vertex " + std::to_string(i) +
                 (i >= mesh.vertices.size()
                      ? " of a list of " + std::to_string(mesh.vertices.size()) + ")"
                      : " is not finite)");
        });
        break;
      }
  return usable;
}

// usable triangles, position ids => area and volume (about the box centre,
// to keep digits) in r; degenerate triangles in f.degenerate
void measure_triangles(const TriangleMesh& mesh, const std::vector<bool>& usable,
                       const std::vector<std::uint32_t>& id, MeshReport& r, Findings& f) {
  const Vec3 centre = r.bounds.empty() ? Vec3::Zero() : r.bounds.centre();
  double volume6 = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!usable[t]) continue;
    const Vec3 a = mesh.corner(t, 0) - centre, b = mesh.corner(t, 1) - centre,
               c = mesh.corner(t, 2) - centre;
    const Vec3 n = (b - a).cross(c - a);
    r.area += 0.5 * n.norm();
    volume6 += a.dot(b.cross(c));
    const double longest2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const auto& tri = mesh.triangles[t];
    const bool repeated =
        id[tri[0]] == id[tri[1]] || id[tri[1]] == id[tri[2]] || id[tri[2]] == id[tri[0]];
    if (repeated || !(n.norm() > 1e-12 * longest2))
      f.degenerate.add(t, [&] {
        return "first triangle " + std::to_string(t) + " at " + point_text(mesh.corner(t, 0)) +
               ", " + point_text(mesh.corner(t, 1)) + ", " + point_text(mesh.corner(t, 2));
      });
  }
  r.volume = volume6 / 6;
}

// usable triangles, position ids => f.duplicate: the same three positions,
// in any order or orientation
void find_duplicates(const TriangleMesh& mesh, const std::vector<bool>& usable,
                     const std::vector<std::uint32_t>& id, Findings& f) {
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> sorted;
  sorted.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!usable[t]) continue;
    std::array<std::uint32_t, 3> k{id[mesh.triangles[t][0]], id[mesh.triangles[t][1]],
                                   id[mesh.triangles[t][2]]};
    std::sort(k.begin(), k.end());
    sorted.emplace_back(k, static_cast<std::uint32_t>(t));
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t g = 0, i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first != sorted[g].first) {
      g = i;  // a new group starts
      continue;
    }
    const std::uint32_t t = sorted[i].second, original = sorted[g].second;
    f.duplicate.add(t, [&] {
      return "first triangle " + std::to_string(t) + " repeats triangle " +
             std::to_string(original) + " at " + point_text(mesh.corner(t, 0)) + ", " +
             point_text(mesh.corner(t, 1)) + ", " + point_text(mesh.corner(t, 2));
    });
  }
}

// usable triangles, position ids (`distinct` of them) => f.boundary,
// f.non_manifold, f.inconsistent: every directed use of an edge, grouped by
// the pair of end positions; one triangle: boundary; more than two:
// non-manifold; two the same way: flipped
void check_edges(const TriangleMesh& mesh, const std::vector<bool>& usable,
                 const std::vector<std::uint32_t>& id, std::size_t distinct, Findings& f) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!usable[t]) continue;
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t i = id[mesh.triangles[t][k]], j = id[mesh.triangles[t][(k + 1) % 3]];
      if (i == j) continue;  // a collapsed edge of a degenerate triangle
      uses.push_back({std::min(i, j) << 32 | std::max(i, j), static_cast<std::uint32_t>(t), i < j});
    }
  }
  std::sort(uses.begin(), uses.end());
  std::vector<Vec3> first_vertex(distinct);
  for (std::size_t v = mesh.vertices.size(); v-- > 0;) first_vertex[id[v]] = mesh.vertices[v];
  auto edge_text = [&](std::uint64_t key) {
    return point_text(first_vertex[key >> 32]) + " - " +
           point_text(first_vertex[key & 0xffffffffu]);
  };
  for (std::size_t g = 0; g < uses.size();) {
    std::size_t h = g + 1;
    while (h < uses.size() && uses[h].key == uses[g].key) ++h;
    const std::size_t n = h - g;
    const std::uint32_t t = uses[g].triangle;  // the lowest triangle on the edge
    if (n == 1) {
      f.boundary.add(t, [&] {
        return "first at " + edge_text(uses[g].key) + " (triangle " + std::to_string(t) + ")";
      });
    } else if (n > 2) {
      f.non_manifold.add(t, [&] {
        return "first at " + edge_text(uses[g].key) + " (" + std::to_string(n) +
               " triangles, the first " + std::to_string(t) + ")";
      });
    } else if (uses[g].forward == uses[g + 1].forward) {
      f.inconsistent.add(t, [&] {
        return "first between triangles " + std::to_string(t) + " and " +
               std::to_string(uses[g + 1].triangle) + " at " + edge_text(uses[g].key);
      });
    }
    g = h;
  }
}

// the findings, self-intersections and r's counts => r.problems, one line
// per problem, most basic problems first
void list_problems(const TriangleMesh& mesh, const Findings& f, const SelfIntersections& crossing,
                   MeshReport& r) {
  auto line = [&](const First& first, const std::string& one, const std::string& many) {
    if (first.count > 0) r.problems.push_back(count_text(first.count, one, many) + ", " + first.where);
  };
  if (mesh.triangles.empty()) r.problems.push_back("the mesh has no triangles");
  line(f.non_finite, "vertex is not finite", "vertices are not finite");
  line(f.invalid, "triangle refers to a missing or non-finite vertex",
       "triangles refer to missing or non-finite vertices");
  line(f.boundary, "boundary edge (not watertight)", "boundary edges (not watertight)");
  line(f.non_manifold, "non-manifold edge (used by more than two triangles)",
       "non-manifold edges (used by more than two triangles)");
  line(f.inconsistent, "edge where neighbouring triangles disagree on orientation",
       "edges where neighbouring triangles disagree on orientation");
  line(f.degenerate, "degenerate triangle (zero area or a repeated vertex)",
       "degenerate triangles (zero area or a repeated vertex)");
  line(f.duplicate, "duplicate triangle (the same three vertices as another)",
       "duplicate triangles (the same three vertices as another)");
  if (crossing.pairs > 0) {
    auto triangle_text = [&](std::uint32_t t) {
      return std::to_string(t) + " at " + point_text(mesh.corner(t, 0)) + ", " +
             point_text(mesh.corner(t, 1)) + ", " + point_text(mesh.corner(t, 2));
    };
    r.problems.push_back(
        count_text(crossing.pairs, "pair of intersecting triangles", "pairs of intersecting triangles") +
        " (the surface passes through itself, so it bounds no solid and the volume is not one), "
        "first triangle " + triangle_text(crossing.first) + " and triangle " +
        triangle_text(crossing.second));
  }
  if (r.inward)
    r.problems.push_back("oriented inside out: the signed volume is " + number_text(r.volume) +
                         " m^3 < 0 (triangles must be counter-clockwise seen from outside; "
                         "flip them all)");
}

}  // namespace

// the mesh => its report: vertices, indices, then (positions standing for
// vertices) triangles, duplicates, edges, self-intersections, orientation
MeshReport check_mesh(const TriangleMesh& mesh) {
  MeshReport r;
  r.triangles = mesh.triangles.size();
  r.vertices = mesh.vertices.size();
  Findings f;
  const std::vector<bool> finite = check_vertices(mesh, r, f);
  r.non_finite_vertices = f.non_finite.count;
  const std::vector<bool> usable = check_indices(mesh, finite, f);
  r.invalid_triangles = f.invalid.count;

  // positions stand for vertices from here on
  std::size_t distinct = 0;
  const std::vector<std::uint32_t> id = position_ids(mesh.vertices, distinct);
  measure_triangles(mesh, usable, id, r, f);
  r.degenerate_triangles = f.degenerate.count;
  find_duplicates(mesh, usable, id, f);
  r.duplicate_triangles = f.duplicate.count;
  check_edges(mesh, usable, id, distinct, f);
  r.boundary_edges = f.boundary.count;
  r.non_manifold_edges = f.non_manifold.count;
  r.inconsistent_edges = f.inconsistent.count;

  // triangles that pass through (or touch, or overlap) one another
  const SelfIntersections crossing = find_self_intersections(mesh);
  r.intersecting_pairs = crossing.pairs;

  // a closed, consistent surface with negative volume is inside out
  const bool closed =
      r.boundary_edges == 0 && r.non_manifold_edges == 0 && r.invalid_triangles == 0;
  r.inward = closed && r.inconsistent_edges == 0 && r.volume < 0;
  list_problems(mesh, f, crossing, r);
  return r;
}

std::string check_encloses_axis(const TriangleMesh& mesh, const Vec3& origin,
                                const Vec3& direction) {
  const std::string axis_text = "the axis through " + point_text(origin) + " along (" +
                                number_text(direction.x()) + ", " + number_text(direction.y()) +
                                ", " + number_text(direction.z()) + ")";
  const double length = direction.norm();
  if (!origin.allFinite() || !std::isfinite(length) || !(length > 0))
    return axis_text + " is not a valid axis (finite origin and non-zero direction expected)";
  const Vec3 u = direction / length;

  // the mesh must be usable: every triangle on finite, listed vertices
  if (mesh.triangles.empty())
    return "the mesh has no triangles, so it cannot surround " + axis_text;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= mesh.vertices.size() || !mesh.vertices[i].allFinite())
        return "triangle " + std::to_string(t) +
               " refers to a missing or non-finite vertex, so "
               "the mesh cannot be checked against " +
               axis_text;

  // the axial extent of the mesh
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t i : tri) {
      const double s = (mesh.vertices[i] - origin).dot(u);
      lo = std::min(lo, s), hi = std::max(hi, s);
    }
  if (!(hi > lo)) return "the mesh has no extent along " + axis_text;

  // sample points in the middle of equal slices, away from the end caps;
  // each is inside when its winding number is about one
  constexpr int kSamples = 41;
  std::array<double, kSamples> winding{};
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 p = origin + (lo + (i + 0.5) / kSamples * (hi - lo)) * u;
    double omega = 0;
    for (const auto& tri : mesh.triangles)
      omega += solid_angle(mesh.vertices[tri[0]] - p, mesh.vertices[tri[1]] - p,
                           mesh.vertices[tri[2]] - p);
    winding[i] = omega / (4 * std::numbers::pi);
  }
  int outside = 0, first = -1;
  for (int i = 0; i < kSamples; ++i)
    if (!(std::abs(winding[i]) > 0.5)) {
      ++outside;
      if (first < 0) first = i;
    }
  if (outside == 0) return "";
  const Vec3 at = origin + (lo + (first + 0.5) / kSamples * (hi - lo)) * u;
  return "the mesh does not surround " + axis_text + ": " + std::to_string(outside) + " of " +
         std::to_string(kSamples) + " points sampled on the axis between " + number_text(lo) +
         " m and " + number_text(hi) + " m along it are outside the mesh, first at " +
         point_text(at) + " (winding number " + number_text(winding[first]) + ")";
}

}  // namespace screwdem
