#include "screws/blade_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/error.h"

namespace screwdem {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kPhiTolerance = 1e-9;  // radians: two turn angles closer than this are one

// the fractional part in [0, 1)
double frac(double x) {
  const double f = x - std::floor(x);
  return f >= 1.0 ? 0.0 : f;
}

// the integral of dx / (p + k x) from 0 to x, stable for small k
double inverse_linear_integral(double p, double k, double x) {
  const double q = k * x / p;
  if (std::abs(q) < 1e-9) return x / p * (1.0 - 0.5 * q);
  return std::log1p(q) / k;
}

// the x at which that integral reaches g
double inverse_linear_solve(double p, double k, double g) {
  const double q = k * g;
  if (std::abs(q) < 1e-9) return p * g * (1.0 + 0.5 * q);
  return p * std::expm1(q) / k;
}

// turns from the first profile point to s (negative before it)
double turns_from_first(const std::vector<PitchPoint>& pts, double s) {
  if (s <= pts.front().at) return (s - pts.front().at) / pts.front().pitch;
  double g = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double a = pts[i].at, b = pts[i + 1].at;
    const double k = (pts[i + 1].pitch - pts[i].pitch) / (b - a);
    if (s <= b) return g + inverse_linear_integral(pts[i].pitch, k, s - a);
    g += inverse_linear_integral(pts[i].pitch, k, b - a);
  }
  return g + (s - pts.back().at) / pts.back().pitch;
}

// the axial position reached after g turns from the first profile point
double axial_from_first(const std::vector<PitchPoint>& pts, double g) {
  if (g <= 0) return pts.front().at + g * pts.front().pitch;
  double g0 = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double a = pts[i].at, b = pts[i + 1].at;
    const double k = (pts[i + 1].pitch - pts[i].pitch) / (b - a);
    const double piece = inverse_linear_integral(pts[i].pitch, k, b - a);
    if (g <= g0 + piece) return a + inverse_linear_solve(pts[i].pitch, k, g - g0);
    g0 += piece;
  }
  return pts.back().at + (g - g0) * pts.back().pitch;
}

double pattern_radius(const PitchPattern& pattern, double u) {
  for (const RadiusSegment& s : pattern.segments)
    if (u < s.to) return s.radius;
  return pattern.segments.back().radius;
}

// the constant-radius stretches of one flight, without checks
BladeProfile build_profile(const ScrewDesign& design, int flight) {
  BladeProfile b;
  b.design = design;
  b.flight = flight;
  b.theta0 = kTwoPi * flight / design.flights;
  b.total_angle = kTwoPi * design.blade_turns;
  b.mid_start = design.blade_start + 0.5 * design.blade_thickness;
  b.half_blend = std::numbers::pi * design.transition;

  // per turn: cut where the body angle crosses a segment boundary
  const double h = design.hand();
  const double uk = static_cast<double>(flight) / design.flights;
  const int turns = static_cast<int>(std::ceil(design.blade_turns - 1e-12));
  for (int n = 0; n < std::max(turns, 1); ++n) {
    const PitchPattern& pat = design.patterns[static_cast<std::size_t>(n) % design.patterns.size()];
    std::vector<double> vs{0.0, 1.0};
    for (const RadiusSegment& s : pat.segments) vs.push_back(frac(h * (s.from - uk)));
    std::sort(vs.begin(), vs.end());
    for (std::size_t i = 0; i + 1 < vs.size(); ++i) {
      const double va = vs[i], vb = vs[i + 1];
      if (vb - va < 1e-12) continue;
      const double r = pattern_radius(pat, frac(uk + h * 0.5 * (va + vb)));
      const double phi0 = std::max(0.0, kTwoPi * (n + va));
      const double phi1 = std::min(b.total_angle, kTwoPi * (n + vb));
      if (phi1 - phi0 <= 0) continue;
      // merge with the previous stretch when the radius does not change
      if (!b.pieces.empty() && b.pieces.back().radius == r)
        b.pieces.back().phi1 = phi1;
      else
        b.pieces.push_back({phi0, phi1, r});
    }
  }
  b.pieces.front().phi0 = 0;
  b.pieces.back().phi1 = b.total_angle;
  return b;
}

std::size_t piece_index(const BladeProfile& b, double phi) {
  auto it = std::upper_bound(b.pieces.begin(), b.pieces.end(), phi,
                             [](double x, const BladePiece& p) { return x < p.phi0; });
  if (it == b.pieces.begin()) return 0;
  return static_cast<std::size_t>(it - b.pieces.begin()) - 1;
}

// cosine blend from ra to rb over [b - w, b + w]; value and slope at phi
void blend(double ra, double rb, double b, double w, double phi, double& r, double& slope) {
  const double tau = std::clamp((phi - b + w) / (2 * w), 0.0, 1.0);
  r = ra + (rb - ra) * 0.5 * (1.0 - std::cos(std::numbers::pi * tau));
  slope = (rb - ra) * 0.5 * std::numbers::pi * std::sin(std::numbers::pi * tau) / (2 * w);
}

void radius_and_slope(const BladeProfile& b, double phi, double& r, double& slope) {
  const std::size_t i = piece_index(b, phi);
  const BladePiece& p = b.pieces[i];
  r = p.radius;
  slope = 0;
  if (b.half_blend <= 0) return;
  const double w = b.half_blend;
  if (i > 0 && phi - p.phi0 < w)
    blend(b.pieces[i - 1].radius, p.radius, p.phi0, w, phi, r, slope);
  else if (i + 1 < b.pieces.size() && p.phi1 - phi < w)
    blend(p.radius, b.pieces[i + 1].radius, p.phi1, w, phi, r, slope);
}

}  // namespace

double pitch_at(const ScrewDesign& design, double s) {
  const auto& pts = design.pitch;
  if (s <= pts.front().at) return pts.front().pitch;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (s <= pts[i + 1].at) {
      const double f = (s - pts[i].at) / (pts[i + 1].at - pts[i].at);
      return pts[i].pitch + f * (pts[i + 1].pitch - pts[i].pitch);
    }
  }
  return pts.back().pitch;
}

double turns_between(const ScrewDesign& design, double s0, double s1) {
  return turns_from_first(design.pitch, s1) - turns_from_first(design.pitch, s0);
}

double axial_after_turns(const ScrewDesign& design, double s0, double turns) {
  return axial_from_first(design.pitch, turns_from_first(design.pitch, s0) + turns);
}

double conveying_velocity(const ScrewDesign& design, double omega, double axial) {
  return -design.hand() * pitch_at(design, axial) * omega / kTwoPi;
}

double BladeProfile::axial(double phi) const {
  return axial_after_turns(design, mid_start, phi / kTwoPi);
}

double BladeProfile::axial_rate(double phi) const { return pitch_at(design, axial(phi)) / kTwoPi; }

double BladeProfile::phi_at_axial(double s) const {
  return kTwoPi * turns_between(design, mid_start, s);
}

double BladeProfile::radius(double phi) const {
  double r, slope;
  radius_and_slope(*this, phi, r, slope);
  return r;
}

double BladeProfile::radius_slope(double phi) const {
  double r, slope;
  radius_and_slope(*this, phi, r, slope);
  return slope;
}

double BladeProfile::radius_before(double phi) const {
  if (half_blend <= 0) {
    const std::size_t i = piece_index(*this, phi + kPhiTolerance);
    if (i > 0 && std::abs(phi - pieces[i].phi0) < kPhiTolerance) return pieces[i - 1].radius;
  }
  return radius(phi);
}

double BladeProfile::radius_after(double phi) const {
  if (half_blend <= 0) {
    const std::size_t i = piece_index(*this, phi + kPhiTolerance);
    if (std::abs(phi - pieces[i].phi0) < kPhiTolerance) return pieces[i].radius;
  }
  return radius(phi);
}

std::vector<double> BladeProfile::steps() const {
  std::vector<double> out;
  if (half_blend > 0) return out;
  for (std::size_t i = 1; i < pieces.size(); ++i) out.push_back(pieces[i].phi0);
  return out;
}

std::vector<double> BladeProfile::knots() const {
  std::vector<double> out{0.0, total_angle};
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    const double b = pieces[i].phi0;
    if (half_blend <= 0) {
      out.push_back(b);
    } else {
      out.push_back(std::max(0.0, b - half_blend));
      out.push_back(std::min(total_angle, b + half_blend));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(
      std::unique(out.begin(), out.end(), [](double a, double c) { return c - a < kPhiTolerance; }),
      out.end());
  out.back() = total_angle;
  return out;
}

std::string transition_problem(const ScrewDesign& design) {
  if (design.transition <= 0) return "";
  for (int k = 0; k < design.flights; ++k) {
    const BladeProfile b = build_profile(design, k);
    const double w = b.half_blend;
    for (std::size_t i = 0; i < b.pieces.size(); ++i) {
      const BladePiece& p = b.pieces[i];
      // a stretch needs room for half a transition at each end that has a neighbour
      const double need = w * ((i > 0 ? 1 : 0) + (i + 1 < b.pieces.size() ? 1 : 0));
      if (p.phi1 - p.phi0 < need * (1 - 1e-9)) {
        std::ostringstream m;
        m << design.transition << " turn is wider than a stretch of constant radius of "
          << (p.phi1 - p.phi0) / kTwoPi << " turn (flight " << k << ", turn "
          << static_cast<int>(p.phi0 / kTwoPi) << "); make the transition at most that wide";
        return m.str();
      }
    }
  }
  return "";
}

std::vector<BladeProfile> blade_profiles(const ScrewDesign& design) {
  const std::string problem = transition_problem(design);
  if (!problem.empty()) throw Error("design '" + design.name + "': blade.transition: " + problem);
  std::vector<BladeProfile> out;
  for (int k = 0; k < design.flights; ++k) out.push_back(build_profile(design, k));
  return out;
}

BladeCrossing nearest_blade_crossing(const std::vector<BladeProfile>& blades, double theta,
                                     double s) {
  BladeCrossing best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const BladeProfile& b : blades) {
    // phi = base + 2 pi m passes theta; the m nearest to s and the ends
    const double base = kTwoPi * frac(b.design.hand() * (theta - b.theta0) / kTwoPi);
    if (base > b.total_angle + kPhiTolerance) continue;
    const int m_max = static_cast<int>(std::floor((b.total_angle - base) / kTwoPi + 1e-12));
    const int m_near = static_cast<int>(std::lround((b.phi_at_axial(s) - base) / kTwoPi));
    for (int m : {m_near - 1, m_near, m_near + 1, 0, m_max}) {
      if (m < 0 || m > m_max) continue;
      const double phi = std::min(base + kTwoPi * m, b.total_angle);
      const double a = b.axial(phi);
      if (std::abs(a - s) < best_gap) {
        best_gap = std::abs(a - s);
        best = {b.flight, phi, a, b.radius(phi)};
      }
    }
  }
  return best;
}

double blade_tip_radius(const ScrewDesign& design, double theta, double s) {
  const BladeCrossing c = nearest_blade_crossing(blade_profiles(design), theta, s);
  return c.flight < 0 ? design.shaft_radius() : c.radius;
}

}  // namespace screwdem
