// An independent exact reference for the orientation predicates: every
// double is an integer times a power of two, so after shifting all
// coordinates to the smallest exponent among them the determinant is a
// big-integer determinant (boost::multiprecision::cpp_int), computed with
// no rounding at all.
#pragma once

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace screwdem::test {

using BigInt = boost::multiprecision::cpp_int;

/// Doubles as integers over one common power of two.
class CommonScale {
 public:
  explicit CommonScale(const std::vector<double>& values) {
    for (double v : values)
      if (v != 0) {
        int e;
        std::frexp(v, &e);
        lowest_ = std::min(lowest_, e - 53);
      }
  }
  BigInt operator()(double v) const {
    if (v == 0) return 0;
    int e;
    const double f = std::frexp(v, &e);
    BigInt m = static_cast<std::int64_t>(std::ldexp(f, 53));  // exact: 53 bits
    return m << (e - 53 - lowest_);
  }

 private:
  int lowest_ = INT_MAX;
};

inline int sign(const BigInt& x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }

/// The sign of (a - d) . ((b - d) x (c - d)), exactly.
inline int orient3d_reference(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const CommonScale s({a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z(), d.x(),
                       d.y(), d.z()});
  const BigInt adx = s(a.x()) - s(d.x()), ady = s(a.y()) - s(d.y()), adz = s(a.z()) - s(d.z());
  const BigInt bdx = s(b.x()) - s(d.x()), bdy = s(b.y()) - s(d.y()), bdz = s(b.z()) - s(d.z());
  const BigInt cdx = s(c.x()) - s(d.x()), cdy = s(c.y()) - s(d.y()), cdz = s(c.z()) - s(d.z());
  return sign(adx * (bdy * cdz - bdz * cdy) + bdx * (cdy * adz - cdz * ady) +
              cdx * (ady * bdz - adz * bdy));
}

/// The sign of (a - c) x (b - c), exactly.
inline int orient2d_reference(double ax, double ay, double bx, double by, double cx, double cy) {
  const CommonScale s({ax, ay, bx, by, cx, cy});
  return sign((s(ax) - s(cx)) * (s(by) - s(cy)) - (s(ay) - s(cy)) * (s(bx) - s(cx)));
}

}  // namespace screwdem::test
