// A seeded random stream whose numbers are the same on every platform.
#pragma once

#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <random>

#include "core/vec3.h"

namespace screwdem {

/// mt19937_64 with our own conversions, so a seed gives the same particles
/// whatever standard library is used (std distributions are not portable).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform point in the box [lo, hi).
  Vec3 uniform(const Vec3& lo, const Vec3& hi) {
    const double x = uniform(lo.x(), hi.x());
    const double y = uniform(lo.y(), hi.y());
    const double z = uniform(lo.z(), hi.z());
    return {x, y, z};
  }
  /// Standard normal deviate (Box-Muller, one of the pair).
  double normal() {
    const double u1 = 1.0 - uniform();  // in (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  std::uint64_t next() { return engine_(); }

  /// The whole engine state as text (std::mt19937_64's own format), so a
  /// checkpoint continues the stream exactly.
  friend std::ostream& operator<<(std::ostream& o, const Random& r) { return o << r.engine_; }
  friend std::istream& operator>>(std::istream& i, Random& r) { return i >> r.engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace screwdem
