// Self-intersection: a bounding-volume hierarchy (median splits of the
// triangles' centres, leaves of a few triangles) traversed against itself,
// so only triangles whose boxes overlap reach the exact pair test. Boxes
// are compared with <=, so touching boxes count as overlapping: the broad
// phase never drops a pair the exact test would call intersecting.
#include "geometry/self_intersection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/mesh_weld.h"
#include "geometry/triangle_intersection.h"

namespace screwdem {
namespace {

struct Box {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void include(const Box& b) { lo = lo.cwiseMin(b.lo), hi = hi.cwiseMax(b.hi); }
  bool overlaps(const Box& b) const {
    return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
};

// the triangles that take part, scaled by one power of two (exact) so that
// the predicates' products stay in the normal range whatever the units
struct Prepared {
  std::vector<MeshTriangle> triangles;
  std::vector<int> axis;
  std::vector<Box> box;
  std::vector<std::uint32_t> index;  // the triangle's index in the mesh
};

Prepared prepare(const TriangleMesh& mesh) {
  Prepared out;
  double largest = 0;
  for (const Vec3& v : mesh.vertices)
    if (v.allFinite()) largest = std::max(largest, v.cwiseAbs().maxCoeff());
  int exponent = 0;
  if (largest > 0) std::frexp(largest, &exponent);
  std::size_t distinct = 0;
  const std::vector<std::uint32_t> id = position_ids(mesh.vertices, distinct);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    MeshTriangle m;
    bool usable = true;
    for (int k = 0; k < 3; ++k) {
      usable = usable && tri[k] < mesh.vertices.size() && mesh.vertices[tri[k]].allFinite();
      if (!usable) break;
      const Vec3& v = mesh.vertices[tri[k]];
      m.corner[k] = Vec3(std::ldexp(v.x(), -exponent), std::ldexp(v.y(), -exponent),
                         std::ldexp(v.z(), -exponent));
      m.id[k] = id[tri[k]];
    }
    if (!usable || m.id[0] == m.id[1] || m.id[1] == m.id[2] || m.id[2] == m.id[0]) continue;
    const int axis = projection_axis(m);
    if (axis < 0) continue;
    Box b;
    for (const Vec3& c : m.corner) b.lo = b.lo.cwiseMin(c), b.hi = b.hi.cwiseMax(c);
    out.triangles.push_back(m);
    out.axis.push_back(axis);
    out.box.push_back(b);
    out.index.push_back(static_cast<std::uint32_t>(t));
  }
  return out;
}

struct Node {
  Box box;
  std::uint32_t begin, end;  // range of `order` (a leaf) ...
  std::int32_t left = -1, right = -1;  // ... or two children
  bool leaf() const { return left < 0; }
};

class Hierarchy {
 public:
  explicit Hierarchy(const Prepared& p) : p_(p) {
    order_.resize(p.triangles.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    if (!order_.empty()) build(0, static_cast<std::uint32_t>(order_.size()));
  }

  // every intersecting pair, each once
  SelfIntersections search() const {
    SelfIntersections found;
    if (nodes_.empty()) return found;
    std::vector<std::pair<std::int32_t, std::int32_t>> stack{{0, 0}};
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const Node &na = nodes_[a], &nb = nodes_[b];
      if (a == b) {
        if (na.leaf()) {
          for (std::uint32_t i = na.begin; i < na.end; ++i)
            for (std::uint32_t j = i + 1; j < na.end; ++j) test(order_[i], order_[j], found);
        } else {
          stack.push_back({na.left, na.left});
          stack.push_back({na.right, na.right});
          stack.push_back({na.left, na.right});
        }
        continue;
      }
      if (!na.box.overlaps(nb.box)) continue;
      if (na.leaf() && nb.leaf()) {
        for (std::uint32_t i = na.begin; i < na.end; ++i)
          for (std::uint32_t j = nb.begin; j < nb.end; ++j) test(order_[i], order_[j], found);
      } else if (nb.leaf() || (!na.leaf() && na.end - na.begin >= nb.end - nb.begin)) {
        stack.push_back({na.left, b});
        stack.push_back({na.right, b});
      } else {
        stack.push_back({a, nb.left});
        stack.push_back({a, nb.right});
      }
    }
    return found;
  }

 private:
  static constexpr std::uint32_t kLeaf = 4;

  std::int32_t build(std::uint32_t begin, std::uint32_t end) {
    const auto at = static_cast<std::int32_t>(nodes_.size());
    nodes_.push_back({});
    Box box, centres;
    for (std::uint32_t i = begin; i < end; ++i) {
      const Box& b = p_.box[order_[i]];
      box.include(b);
      const Vec3 c = 0.5 * (b.lo + b.hi);
      centres.include(Box{c, c});
    }
    nodes_[at].box = box;
    nodes_[at].begin = begin;
    nodes_[at].end = end;
    if (end - begin <= kLeaf) return at;
    int axis = 0;
    (centres.hi - centres.lo).maxCoeff(&axis);
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                     [&](std::uint32_t i, std::uint32_t j) {
                       return p_.box[i].lo[axis] + p_.box[i].hi[axis] <
                              p_.box[j].lo[axis] + p_.box[j].hi[axis];
                     });
    const std::int32_t left = build(begin, middle);
    const std::int32_t right = build(middle, end);
    nodes_[at].left = left;
    nodes_[at].right = right;
    return at;
  }

  void test(std::uint32_t i, std::uint32_t j, SelfIntersections& found) const {
    if (!p_.box[i].overlaps(p_.box[j])) return;
    if (!triangles_intersect(p_.triangles[i], p_.axis[i], p_.triangles[j], p_.axis[j])) return;
    std::uint32_t a = p_.index[i], b = p_.index[j];
    if (a > b) std::swap(a, b);
    if (found.pairs == 0 || a < found.first || (a == found.first && b < found.second))
      found.first = a, found.second = b;
    ++found.pairs;
  }

  const Prepared& p_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace

SelfIntersections find_self_intersections(const TriangleMesh& mesh) {
  const Prepared p = prepare(mesh);
  return Hierarchy(p).search();
}

SelfIntersections find_self_intersections_all_pairs(const TriangleMesh& mesh) {
  const Prepared p = prepare(mesh);
  SelfIntersections found;
  for (std::size_t i = 0; i < p.triangles.size(); ++i)
    for (std::size_t j = i + 1; j < p.triangles.size(); ++j)
      if (triangles_intersect(p.triangles[i], p.axis[i], p.triangles[j], p.axis[j])) {
        if (found.pairs++ == 0) found.first = p.index[i], found.second = p.index[j];
      }
  return found;
}

}  // namespace screwdem
