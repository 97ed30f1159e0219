// Axis-aligned boxes: domains, regions, bounds of walls.
#pragma once

#include <limits>

#include "core/vec3.h"

namespace screwdem {

/// An axis-aligned box [lo, hi] in metres.
struct Aabb {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  static Aabb from(const Vec3& lo, const Vec3& hi) { return Aabb{lo, hi}; }
  bool empty() const { return (hi.array() < lo.array()).any(); }
  bool contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  Vec3 size() const { return hi - lo; }
  Vec3 centre() const { return 0.5 * (lo + hi); }
  double volume() const { return empty() ? 0.0 : size().prod(); }
  /// The box grown by `margin` metres on every side.
  Aabb grown(double margin) const {
    return Aabb{lo.array() - margin, hi.array() + margin};
  }
  void include(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void include(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
};

}  // namespace screwdem
