#include "screws/screw_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "screws/blade_profile.h"

namespace screwdem {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// integral of sqrt(r^2 + c^2) dr
double helicoid_primitive(double r, double c) {
  const double q = std::sqrt(r * r + c * c);
  if (c == 0) return 0.5 * r * r;
  return 0.5 * (r * q + c * c * std::log(r + q));
}

// the turn angles where an integrand along the blade is not smooth
std::vector<double> breaks(const BladeProfile& b) {
  std::vector<double> out = b.knots();
  for (const PitchPoint& p : b.design.pitch) {
    const double phi = b.phi_at_axial(p.at);
    if (phi > 0 && phi < b.total_angle) out.push_back(phi);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// 4-point Gauss-Legendre on [a, b], in pieces no longer than a 256th of a turn
template <class F>
double integrate(const std::vector<double>& cuts, F&& f) {
  static constexpr std::array<double, 4> x{-0.8611363115940526, -0.3399810435848563,
                                           0.3399810435848563, 0.8611363115940526};
  static constexpr std::array<double, 4> w{0.3478548451374538, 0.6521451548625461,
                                           0.6521451548625461, 0.3478548451374538};
  double sum = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (!(b > a)) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / (kTwoPi / 256))));
    const double h = (b - a) / n;
    for (int k = 0; k < n; ++k) {
      const double mid = a + (k + 0.5) * h;
      for (int q = 0; q < 4; ++q) sum += 0.5 * h * w[q] * f(mid + 0.5 * h * x[q]);
    }
  }
  return sum;
}

}  // namespace

BladeIntegrals blade_integrals(const ScrewDesign& design) {
  BladeIntegrals out;
  const double rs = design.shaft_radius(), t = design.blade_thickness;
  out.turns = design.blade_turns;
  for (const BladeProfile& b : blade_profiles(design)) {
    const std::vector<double> cuts = breaks(b);
    out.projected_area += integrate(cuts, [&](double phi) {
      const double r = b.radius(phi);
      return 0.5 * (r * r - rs * rs);
    });
    out.face_area += 2 * integrate(cuts, [&](double phi) {
                       const double c = b.axial_rate(phi);
                       return helicoid_primitive(b.radius(phi), c) - helicoid_primitive(rs, c);
                     });
    out.rim_area += t * integrate(cuts, [&](double phi) {
                      return std::hypot(b.radius(phi), b.radius_slope(phi));
                    });
    for (double phi : b.steps())
      out.step_area += t * std::abs(b.radius_after(phi) - b.radius_before(phi));
    out.end_area += t * (b.radius(0) - rs) + t * (b.radius(b.total_angle) - rs);
    out.root_area += t * rs * b.total_angle;
  }
  out.volume = t * out.projected_area;
  out.area_per_pitch = out.projected_area / out.turns;
  return out;
}

double blade_area_per_pitch(const ScrewDesign& design) {
  return blade_integrals(design).area_per_pitch;
}

ScrewIntegrals screw_integrals(const ScrewDesign& design) {
  const BladeIntegrals b = blade_integrals(design);
  const double rs = design.shaft_radius();
  const double cap = std::numbers::pi * rs * rs;
  ScrewIntegrals out;
  out.volume = cap * design.length + b.volume;
  out.area = 2 * cap + kTwoPi * rs * design.length - b.root_area + b.exposed_area();
  return out;
}

MeshIntegrals mesh_integrals(const TriangleMesh& mesh) {
  MeshIntegrals out;
  for (std::size_t i = 0; i < mesh.size(); ++i) {
    const Vec3& a = mesh.corner(i, 0);
    const Vec3& b = mesh.corner(i, 1);
    const Vec3& c = mesh.corner(i, 2);
    out.volume += a.dot(b.cross(c)) / 6.0;
    out.area += 0.5 * (b - a).cross(c - a).norm();
  }
  return out;
}

}  // namespace screwdem
