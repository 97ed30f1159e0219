#include "geometry/analytic_shapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace screwdem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_vec(const Vec3& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

Vec3 unit(const Vec3& v, const char* what) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw Error(std::string(what) + ": expected a non-zero finite vector, got " + format_vec(v));
  return v / n;
}

// a unit vector perpendicular to `a` (any one)
Vec3 perpendicular(const Vec3& a) {
  const Vec3 trial = std::abs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return a.cross(trial).normalized();
}

// fill `out` from the nearest point `q` on a thin sheet whose plane normal is `n`
void sheet_sample(const Vec3& p, const Vec3& q, const Vec3& n, SurfaceSample& out) {
  const Vec3 d = p - q;
  const double dist = d.norm();
  out.distance = dist;
  if (dist > 1e-300) {
    out.normal = d / dist;
  } else {
    out.normal = n;  // on the sheet itself: either side will do
  }
}

}  // namespace

// ---- half space ----

HalfSpace::HalfSpace(const Vec3& point, const Vec3& normal)
    : point_(point), normal_(unit(normal, "plane normal")) {}

bool HalfSpace::sample(const Vec3& p, double reach, SurfaceSample& out) const {
  const double d = (p - point_).dot(normal_);
  if (d > reach) return false;
  out.distance = d;
  out.normal = normal_;
  return true;
}

Aabb HalfSpace::bounds() const {
  // a plane is unbounded except along an axis it is normal to
  Aabb b{Vec3::Constant(-kInf), Vec3::Constant(kInf)};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(normal_[k]) - 1.0) < 1e-12) b.lo[k] = b.hi[k] = point_[k];
  }
  return b;
}

std::string HalfSpace::describe() const {
  return "plane through " + format_vec(point_) + " with normal " + format_vec(normal_);
}

// ---- rectangle ----

Rectangle::Rectangle(const Vec3& corner, const Vec3& edge_u, const Vec3& edge_v,
                     std::optional<RectangleHole> hole, std::optional<DiscHole> disc)
    : corner_(corner),
      u_(unit(edge_u, "rectangle edge")),
      v_(unit(edge_v, "rectangle edge")),
      normal_(edge_u.cross(edge_v).normalized()),
      length_u_(edge_u.norm()),
      length_v_(edge_v.norm()),
      hole_(hole),
      disc_(disc) {
  if (disc_ && !(disc_->radius > 0)) throw Error("rectangle disc hole: expected radius > 0");
  if (std::abs(u_.dot(v_)) > 1e-9) throw Error("rectangle: edges must be perpendicular");
  if (hole_ && !(hole_->s0 < hole_->s1 && hole_->t0 < hole_->t1))
    throw Error("rectangle hole: expected s0 < s1 and t0 < t1");
}

bool Rectangle::sample(const Vec3& p, double reach, SurfaceSample& out) const {
  const Vec3 d = p - corner_;
  const double h = d.dot(normal_);
  if (std::abs(h) > reach) return false;
  const double s = d.dot(u_);
  const double t = d.dot(v_);
  double sc = std::clamp(s, 0.0, length_u_);
  double tc = std::clamp(t, 0.0, length_v_);
  // inside the hole, its edges included: a point beyond the rectangle's edge
  // is clamped onto it, and where the hole reaches that edge there is no material
  if (hole_ && sc >= hole_->s0 && sc <= hole_->s1 && tc >= hole_->t0 && tc <= hole_->t1) {
    // inside the hole: the nearest material is on the hole's rim; a side of
    // the hole on the rectangle's own edge has no material beyond it
    constexpr double far = std::numeric_limits<double>::infinity();
    const double to_s0 = hole_->s0 > 0 ? sc - hole_->s0 : far;
    const double to_s1 = hole_->s1 < length_u_ ? hole_->s1 - sc : far;
    const double to_t0 = hole_->t0 > 0 ? tc - hole_->t0 : far;
    const double to_t1 = hole_->t1 < length_v_ ? hole_->t1 - tc : far;
    const double nearest = std::min(std::min(to_s0, to_s1), std::min(to_t0, to_t1));
    if (nearest == to_s0) sc = hole_->s0;
    else if (nearest == to_s1) sc = hole_->s1;
    else if (nearest == to_t0) tc = hole_->t0;
    else tc = hole_->t1;
  }
  if (disc_) {
    // inside the disc: the nearest material is on its rim, radially out
    const double ds = sc - disc_->s, dt = tc - disc_->t;
    const double r = std::hypot(ds, dt);
    if (r < disc_->radius) {
      const double f = r > 0 ? disc_->radius / r : 0.0;
      sc = r > 0 ? disc_->s + f * ds : disc_->s + disc_->radius;
      tc = r > 0 ? disc_->t + f * dt : disc_->t;
      sc = std::clamp(sc, 0.0, length_u_);
      tc = std::clamp(tc, 0.0, length_v_);
    }
  }
  sheet_sample(p, corner_ + sc * u_ + tc * v_, h >= 0 ? normal_ : Vec3(-normal_), out);
  return true;
}

Aabb Rectangle::bounds() const {
  Aabb b;
  b.include(corner_);
  b.include(Vec3(corner_ + length_u_ * u_));
  b.include(Vec3(corner_ + length_v_ * v_));
  b.include(Vec3(corner_ + length_u_ * u_ + length_v_ * v_));
  return b;
}

std::string Rectangle::describe() const {
  return "rectangle at " + format_vec(corner_) + " spanning " + format_vec(length_u_ * u_) +
         " and " + format_vec(length_v_ * v_) + (hole_ || disc_ ? " with a hole" : "");
}

// ---- cylindrical shell ----

CylinderShell::CylinderShell(const Vec3& start, const Vec3& end, double radius,
                             const Vec3& arc_centre, double arc_half_angle, ShellRims rims)
    : start_(start),
      axis_(unit(end - start, "cylinder axis (end - start)")),
      length_((end - start).norm()),
      radius_(radius),
      half_angle_(arc_half_angle),
      rims_(rims) {
  if (!(radius > 0.0)) throw Error("cylinder: expected radius > 0");
  if (!(arc_half_angle > 0.0 && arc_half_angle <= M_PI))
    throw Error("cylinder arc: expected a half angle in (0, pi]");
  Vec3 c = arc_centre - arc_centre.dot(axis_) * axis_;
  e1_ = c.norm() > 1e-12 ? Vec3(c.normalized()) : perpendicular(axis_);
  e2_ = axis_.cross(e1_);
}

bool CylinderShell::sample(const Vec3& p, double reach, SurfaceSample& out) const {
  const Vec3 d = p - start_;
  const double a = d.dot(axis_);
  const double x = d.dot(e1_), y = d.dot(e2_);
  const double r = std::hypot(x, y);
  if (std::abs(r - radius_) > reach) return false;
  // nearest point: clamp the axial position and the angle independently;
  // a nearest point on an edge this shell does not own is not a contact
  if ((a < 0.0 && !rims_.start) || (a > length_ && !rims_.end)) return false;
  const double ac = std::clamp(a, 0.0, length_);
  const double phi0 = r > 0.0 ? std::atan2(y, x) : 0.0;  // angle from the arc centre, (-pi, pi]
  const double phi = std::clamp(phi0, -half_angle_, half_angle_);
  if (phi != phi0 && !rims_.arc) return false;
  const Vec3 radial = std::cos(phi) * e1_ + std::sin(phi) * e2_;
  const Vec3 q = start_ + ac * axis_ + radius_ * radial;
  sheet_sample(p, q, r <= radius_ ? Vec3(-radial) : radial, out);
  return true;
}

Aabb CylinderShell::bounds() const {
  Aabb b;
  for (double s : {0.0, length_}) {
    const Vec3 c = start_ + s * axis_;
    for (int k = 0; k < 3; ++k) {
      // extent of a circle of radius R normal to axis along world axis k
      const double e = radius_ * std::sqrt(std::max(0.0, 1.0 - axis_[k] * axis_[k]));
      Vec3 lo = c, hi = c;
      lo[k] -= e;
      hi[k] += e;
      b.include(lo);
      b.include(hi);
    }
  }
  return b;
}

std::string CylinderShell::describe() const {
  return "cylindrical shell of radius " + std::to_string(radius_) + " m from " + format_vec(start_) +
         " along " + format_vec(length_ * axis_);
}

// ---- solid cylinder ----

SolidCylinder::SolidCylinder(const Vec3& start, const Vec3& end, double radius)
    : start_(start),
      axis_(unit(end - start, "cylinder axis (end - start)")),
      length_((end - start).norm()),
      radius_(radius) {
  if (!(radius > 0.0)) throw Error("solid cylinder: expected radius > 0");
}

bool SolidCylinder::sample(const Vec3& p, double reach, SurfaceSample& out) const {
  const Vec3 d = p - start_;
  const double a = d.dot(axis_);
  const Vec3 radial_vec = d - a * axis_;
  const double r = radial_vec.norm();
  const Vec3 radial = r > 1e-300 ? Vec3(radial_vec / r) : perpendicular(axis_);
  // exact signed distance of a capped cylinder (2-D in (r, a))
  const double dr = r - radius_;
  const double da = std::max(-a, a - length_);  // > 0 beyond an end
  if (std::min(dr, da) > reach) return false;
  const Vec3 end_normal = a < 0.5 * length_ ? Vec3(-axis_) : axis_;
  if (dr > 0 && da > 0) {
    out.distance = std::hypot(dr, da);
    out.normal = (dr * radial + da * end_normal) / out.distance;
  } else if (dr > da) {
    out.distance = dr;
    out.normal = radial;
  } else {
    out.distance = da;
    out.normal = end_normal;
  }
  return true;
}

Aabb SolidCylinder::bounds() const {
  return CylinderShell(start_, start_ + length_ * axis_, radius_, perpendicular(axis_), M_PI)
      .bounds();
}

std::string SolidCylinder::describe() const {
  return "solid cylinder of radius " + std::to_string(radius_) + " m from " + format_vec(start_) +
         " along " + format_vec(length_ * axis_);
}

// ---- box container ----

std::vector<std::shared_ptr<const Shape>> make_box_container(const BoxContainerSpec& b) {
  if (!((b.hi - b.lo).array() > 0).all()) throw Error("box: expected min < max on every axis");
  const Vec3 size = b.hi - b.lo;
  const Vec3 ex(size.x(), 0, 0), ey(0, size.y(), 0), ez(0, 0, size.z());
  std::vector<std::shared_ptr<const Shape>> parts;
  parts.push_back(std::make_shared<Rectangle>(b.lo, ex, ey, b.floor_hole));  // floor
  parts.push_back(std::make_shared<Rectangle>(b.lo, ey, ez, std::nullopt));  // x = lo
  parts.push_back(std::make_shared<Rectangle>(Vec3(b.lo + ex), ey, ez, std::nullopt));
  parts.push_back(std::make_shared<Rectangle>(b.lo, ez, ex, std::nullopt));  // y = lo
  parts.push_back(std::make_shared<Rectangle>(Vec3(b.lo + ey), ez, ex, std::nullopt));
  if (!b.open_top) parts.push_back(std::make_shared<Rectangle>(Vec3(b.lo + ez), ex, ey, std::nullopt));
  return parts;
}

}  // namespace screwdem
