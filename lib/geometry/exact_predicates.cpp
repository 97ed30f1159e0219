// Orientation predicates with a floating-point filter and an exact fallback.
//
// The filter computes the determinant in double and returns its sign when
// it exceeds a bound on the round-off (Shewchuk's error bound A, taken
// with margin so that it also holds where the compiler contracts a
// multiply and an add into one fused step). Otherwise the determinant is
// computed exactly with floating-point expansions (Shewchuk 1997, "Adaptive
// precision floating-point arithmetic and fast robust geometric
// predicates"): a number is kept as a sum of doubles of increasing,
// non-overlapping magnitude, and sums and products are formed without loss
// by error-free transformations (two-sum; two-product by fused
// multiply-add). The sign of an expansion is the sign of its largest
// component.
//
// Why expansions rather than a library or big integers: CGAL's predicates
// are GPL-licensed and would bind the whole project to it; big integers on
// the doubles' mantissas need 2000-bit numbers to span the exponent range,
// where an expansion holds only the bits that are there, and most calls
// never leave the filter. The exact path is the non-adaptive one (the whole
// determinant at once): simpler to check, and rare enough not to matter.
#include "geometry/exact_predicates.h"

#include <algorithm>
#include <cmath>

namespace screwdem {
namespace {

// error-free transformations: x + y equals the exact result
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}

inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x, av = x + bv;
  y = (a - av) + (bv - b);
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// A sum of doubles, smallest magnitude first, no two overlapping; zeros are
// left out. 192 components hold orient3d's determinant; copies copy only
// the components in use.
struct Expansion {
  static constexpr int kCapacity = 192;
  double e[kCapacity];
  int n = 0;
  Expansion() = default;
  Expansion(const Expansion& o) : n(o.n) { std::copy(o.e, o.e + o.n, e); }
  Expansion& operator=(const Expansion& o) {
    n = o.n;
    std::copy(o.e, o.e + o.n, e);
    return *this;
  }
  void push(double x) {
    if (x != 0) e[n++] = x;
  }
  int sign() const { return n == 0 ? 0 : e[n - 1] > 0 ? 1 : -1; }
};

Expansion difference(double a, double b) {
  Expansion h;
  double x, y;
  two_diff(a, b, x, y);
  h.push(y);
  h.push(x);
  return h;
}

// h += b in place (Shewchuk's GROW-EXPANSION with zero elimination: each
// output component lands at or before the input it came from)
void grow(Expansion& h, double b) {
  double q = b;
  int out = 0;
  for (int i = 0; i < h.n; ++i) {
    double s, small;
    two_sum(q, h.e[i], s, small);
    if (small != 0) h.e[out++] = small;
    q = s;
  }
  if (q != 0) h.e[out++] = q;
  h.n = out;
}

// e + f by growing e with each component of f
Expansion sum(const Expansion& e, const Expansion& f) {
  Expansion h = e;
  for (int i = 0; i < f.n; ++i) grow(h, f.e[i]);
  return h;
}

Expansion negated(Expansion e) {
  for (int i = 0; i < e.n; ++i) e.e[i] = -e.e[i];
  return e;
}

// e * b (SCALE-EXPANSION with zero elimination)
Expansion scale(const Expansion& e, double b) {
  Expansion h;
  if (e.n == 0 || b == 0) return h;
  double q, low;
  two_product(e.e[0], b, q, low);
  h.push(low);
  for (int i = 1; i < e.n; ++i) {
    double high, product_low, s, small;
    two_product(e.e[i], b, high, product_low);
    two_sum(q, product_low, s, small);
    h.push(small);
    two_sum(high, s, q, small);
    h.push(small);
  }
  h.push(q);
  return h;
}

Expansion product(const Expansion& e, const Expansion& f) {
  Expansion h;
  for (int i = 0; i < f.n; ++i) {
    const Expansion part = scale(e, f.e[i]);
    for (int k = 0; k < part.n; ++k) grow(h, part.e[k]);
  }
  return h;
}

// a * d - b * c, exactly
Expansion cross(const Expansion& a, const Expansion& b, const Expansion& c, const Expansion& d) {
  return sum(product(a, d), negated(product(b, c)));
}

// 2^-53: half a unit in the last place of 1
constexpr double kEpsilon = 1.1102230246251565e-16;
// Shewchuk's bounds A, (3 + 16 eps) eps and (7 + 56 eps) eps, doubled
constexpr double kBound2 = 2 * (3 + 16 * kEpsilon) * kEpsilon;
constexpr double kBound3 = 2 * (7 + 56 * kEpsilon) * kEpsilon;
// below this the round-off is no longer relative (subnormal results)
constexpr double kTiny = 1e-280;

int orient3d_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Expansion adx = difference(a.x(), d.x()), ady = difference(a.y(), d.y()),
                  adz = difference(a.z(), d.z());
  const Expansion bdx = difference(b.x(), d.x()), bdy = difference(b.y(), d.y()),
                  bdz = difference(b.z(), d.z());
  const Expansion cdx = difference(c.x(), d.x()), cdy = difference(c.y(), d.y()),
                  cdz = difference(c.z(), d.z());
  const Expansion bc = cross(bdy, bdz, cdy, cdz);  // bdy cdz - bdz cdy
  const Expansion ca = cross(cdy, cdz, ady, adz);  // cdy adz - cdz ady
  const Expansion ab = cross(ady, adz, bdy, bdz);  // ady bdz - adz bdy
  return sum(sum(product(adx, bc), product(bdx, ca)), product(cdx, ab)).sign();
}

}  // namespace

double orient3d_double(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 ad = a - d, bd = b - d, cd = c - d;
  return ad.x() * (bd.y() * cd.z() - bd.z() * cd.y()) +
         bd.x() * (cd.y() * ad.z() - cd.z() * ad.y()) +
         cd.x() * (ad.y() * bd.z() - ad.z() * bd.y());
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y(), adz = a.z() - d.z();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y(), bdz = b.z() - d.z();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y(), cdz = c.z() - d.z();
  const double bdycdz = bdy * cdz, bdzcdy = bdz * cdy;
  const double cdyadz = cdy * adz, cdzady = cdz * ady;
  const double adybdz = ady * bdz, adzbdy = adz * bdy;
  const double det =
      adx * (bdycdz - bdzcdy) + bdx * (cdyadz - cdzady) + cdx * (adybdz - adzbdy);
  const double permanent = (std::abs(bdycdz) + std::abs(bdzcdy)) * std::abs(adx) +
                           (std::abs(cdyadz) + std::abs(cdzady)) * std::abs(bdx) +
                           (std::abs(adybdz) + std::abs(adzbdy)) * std::abs(cdx);
  const double bound = kBound3 * permanent;
  if (permanent > kTiny && (det > bound || -det > bound)) return det > 0 ? 1 : -1;
  if (permanent == 0) return 0;  // every product is exactly zero
  return orient3d_exact(a, b, c, d);
}

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double left = (ax - cx) * (by - cy), right = (ay - cy) * (bx - cx);
  const double det = left - right;
  const double permanent = std::abs(left) + std::abs(right);
  const double bound = kBound2 * permanent;
  if (permanent > kTiny && (det > bound || -det > bound)) return det > 0 ? 1 : -1;
  if (permanent == 0) return 0;
  return cross(difference(ax, cx), difference(ay, cy), difference(bx, cx), difference(by, cy))
      .sign();
}

}  // namespace screwdem
