// Triangle-triangle intersection from orientation signs alone, so every
// decision is exact. Two closed triangles meet iff an edge of one meets the
// other; for triangles that share a corner v, their common set is more than
// {v} iff the edge opposite v in one meets the other, or an edge from v runs
// inside the other's angle at v (in its plane); triangles that share an edge
// have more than it in common only when coplanar and on the same side.
#include "geometry/triangle_intersection.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry/exact_predicates.h"

namespace screwdem {
namespace {

struct Point2 {
  double x, y;
};

Point2 drop(const Vec3& p, int axis) {
  return axis == 0 ? Point2{p.y(), p.z()} : axis == 1 ? Point2{p.z(), p.x()} : Point2{p.x(), p.y()};
}

int orient(const Point2& a, const Point2& b, const Point2& c) {
  return orient2d(a.x, a.y, b.x, b.y, c.x, c.y);
}

// collinear p between a and b (closed)
bool between(const Point2& a, const Point2& b, const Point2& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// closed segments pq and ab in the plane
bool segments_meet(const Point2& p, const Point2& q, const Point2& a, const Point2& b) {
  const int o1 = orient(p, q, a), o2 = orient(p, q, b), o3 = orient(a, b, p), o4 = orient(a, b, q);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && between(p, q, a)) || (o2 == 0 && between(p, q, b)) ||
         (o3 == 0 && between(a, b, p)) || (o4 == 0 && between(a, b, q));
}

// p in the closed triangle abc (not collinear)
bool inside(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  const int s = orient(a, b, c);
  return s * orient(a, b, p) >= 0 && s * orient(b, c, p) >= 0 && s * orient(c, a, p) >= 0;
}

// closed segment pq and closed triangle t; sp, sq: the sides of p and q of
// t's plane (orient3d signs)
bool segment_meets(const Vec3& p, const Vec3& q, int sp, int sq, const MeshTriangle& t, int axis) {
  if (sp * sq > 0) return false;  // both strictly on one side
  const Vec3 &a = t.corner[0], &b = t.corner[1], &c = t.corner[2];
  if (sp == 0 && sq == 0) {  // in the plane
    const Point2 p2 = drop(p, axis), q2 = drop(q, axis);
    const Point2 a2 = drop(a, axis), b2 = drop(b, axis), c2 = drop(c, axis);
    return inside(p2, a2, b2, c2) || inside(q2, a2, b2, c2) || segments_meet(p2, q2, a2, b2) ||
           segments_meet(p2, q2, b2, c2) || segments_meet(p2, q2, c2, a2);
  }
  // one point in the plane: the line through p and q passes through the
  // closed triangle iff it passes every edge on the same side (or on it)
  const int o1 = orient3d(p, q, a, b), o2 = orient3d(p, q, b, c), o3 = orient3d(p, q, c, a);
  return (o1 >= 0 && o2 >= 0 && o3 >= 0) || (o1 <= 0 && o2 <= 0 && o3 <= 0);
}

// x, coplanar with triangle (v, c, d), within its closed angle at v
bool in_angle(const Vec3& v, const Vec3& c, const Vec3& d, const Vec3& x, int axis) {
  const Point2 v2 = drop(v, axis), c2 = drop(c, axis), d2 = drop(d, axis), x2 = drop(x, axis);
  const int s = orient(v2, c2, d2);
  return s * orient(v2, c2, x2) >= 0 && s * orient(v2, x2, d2) >= 0;
}

int side(const MeshTriangle& t, const Vec3& x) {
  return orient3d(t.corner[0], t.corner[1], t.corner[2], x);
}

// the triangle's corners turned so that corner `k` comes first (the same
// triangle, the same orientation)
MeshTriangle turned(const MeshTriangle& t, int k) {
  MeshTriangle r;
  for (int i = 0; i < 3; ++i) {
    r.corner[i] = t.corner[(i + k) % 3];
    r.id[i] = t.id[(i + k) % 3];
  }
  return r;
}

}  // namespace

int projection_axis(const MeshTriangle& t) {
  const Vec3 n = (t.corner[1] - t.corner[0]).cross(t.corner[2] - t.corner[0]);
  std::array<int, 3> axes{0, 1, 2};
  std::sort(axes.begin(), axes.end(),
            [&](int i, int j) { return std::abs(n[i]) > std::abs(n[j]); });
  for (int axis : axes)
    if (orient(drop(t.corner[0], axis), drop(t.corner[1], axis), drop(t.corner[2], axis)) != 0)
      return axis;
  return -1;
}

bool triangles_intersect(const MeshTriangle& p_in, int p_axis, const MeshTriangle& q_in,
                         int q_axis) {
  // which corners are shared
  int shared = 0, pi = -1, qi = -1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (p_in.id[i] == q_in.id[j]) ++shared, pi = i, qi = j;
  if (shared == 3) return false;

  if (shared == 2) {
    // turn p so that its unshared corner is last: p = (v, w, a)
    int lone = 0;
    for (int i = 0; i < 3; ++i)
      if (std::find(q_in.id.begin(), q_in.id.end(), p_in.id[i]) == q_in.id.end()) lone = i;
    const MeshTriangle p = turned(p_in, (lone + 1) % 3);
    Vec3 b = q_in.corner[0];
    for (int j = 0; j < 3; ++j)
      if (std::find(p_in.id.begin(), p_in.id.end(), q_in.id[j]) == p_in.id.end())
        b = q_in.corner[j];
    if (side(p, b) != 0) return false;  // they meet along the edge's line only
    const Point2 v = drop(p.corner[0], p_axis), w = drop(p.corner[1], p_axis);
    return orient(v, w, drop(p.corner[2], p_axis)) * orient(v, w, drop(b, p_axis)) > 0;
  }

  if (shared == 1) {
    // p = (v, a, b), q = (v, c, d)
    const MeshTriangle p = turned(p_in, pi), q = turned(q_in, qi);
    const Vec3 &v = p.corner[0], &a = p.corner[1], &b = p.corner[2];
    const Vec3 &c = q.corner[1], &d = q.corner[2];
    const int sc = side(p, c), sd = side(p, d);
    if (sc * sd > 0) return false;  // q meets p's plane at v alone
    const int sa = side(q, a), sb = side(q, b);
    if (sa * sb > 0) return false;
    if (segment_meets(a, b, sa, sb, q, q_axis) || segment_meets(c, d, sc, sd, p, p_axis))
      return true;
    return (sa == 0 && in_angle(v, c, d, a, q_axis)) || (sb == 0 && in_angle(v, c, d, b, q_axis)) ||
           (sc == 0 && in_angle(v, a, b, c, p_axis)) || (sd == 0 && in_angle(v, a, b, d, p_axis));
  }

  // nothing shared: they meet iff an edge of one meets the other
  int sp[3], sq[3];
  for (int i = 0; i < 3; ++i) sp[i] = side(q_in, p_in.corner[i]), sq[i] = side(p_in, q_in.corner[i]);
  auto one_side = [](const int* s) {
    return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0);
  };
  if (one_side(sp) || one_side(sq)) return false;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (segment_meets(p_in.corner[i], p_in.corner[j], sp[i], sp[j], q_in, q_axis)) return true;
    if (segment_meets(q_in.corner[i], q_in.corner[j], sq[i], sq[j], p_in, p_axis)) return true;
  }
  return false;
}

}  // namespace screwdem
