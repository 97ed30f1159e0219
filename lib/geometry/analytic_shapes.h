// Exact signed distances for the simple walls of a feeder: planes, flat
// rectangles (optionally with a rectangular hole), thin cylindrical shells
// (tube, trough) and solid capped cylinders (a shaft). All lengths in metres.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "geometry/shape.h"

namespace screwdem {

/// An infinite plane through `point` with unit `normal`; the solid is on the
/// side opposite the normal, so distance is signed.
class HalfSpace final : public Shape {
 public:
  HalfSpace(const Vec3& point, const Vec3& normal);
  bool sample(const Vec3& p, double reach, SurfaceSample& out) const override;
  Aabb bounds() const override;
  std::string describe() const override;

 private:
  Vec3 point_, normal_;
};

/// A rectangular hole in a rectangle, in the rectangle's (s, t) coordinates, m.
struct RectangleHole {
  double s0, s1, t0, t1;
};

/// A circular hole in a rectangle: centre (s, t) and radius, m. The centre
/// may lie on the rectangle's edge (a half-disc opening, where a tube enters).
struct DiscHole {
  double s, t, radius;
};

/// A flat rectangle `corner + s u + t v`, s in [0, |edge_u|], t in [0,
/// |edge_v|], a thin sheet met from either side; optionally with a
/// rectangular hole (a slot in a bin floor).
class Rectangle final : public Shape {
 public:
  Rectangle(const Vec3& corner, const Vec3& edge_u, const Vec3& edge_v,
            std::optional<RectangleHole> hole = std::nullopt,
            std::optional<DiscHole> disc = std::nullopt);
  bool sample(const Vec3& p, double reach, SurfaceSample& out) const override;
  Aabb bounds() const override;
  std::string describe() const override;

 private:
  Vec3 corner_, u_, v_, normal_;
  double length_u_, length_v_;
  std::optional<RectangleHole> hole_;
  std::optional<DiscHole> disc_;
};

/// Which edges of a shell are its own. Where two parts of a wall meet along
/// an edge (a trough under a floor's slot, a tube entering a wall), exactly
/// one of them must report the edge, or a particle there feels it twice.
struct ShellRims {
  bool start = true;  ///< the circular edge at `start`
  bool end = true;    ///< the circular edge at `end`
  bool arc = true;    ///< the straight edges where a partial arc ends
};

/// A thin cylindrical shell of `radius` from `start` to `end`, met from
/// either side; `arc_centre` and `arc_half_angle` (rad) keep only part of
/// the circumference (a trough: the lower half is arc_centre = -z, pi/2).
/// A point whose nearest point is on an edge the shell does not own
/// (`rims`) is no contact of this shell.
class CylinderShell final : public Shape {
 public:
  CylinderShell(const Vec3& start, const Vec3& end, double radius, const Vec3& arc_centre,
                double arc_half_angle, ShellRims rims = {});
  bool sample(const Vec3& p, double reach, SurfaceSample& out) const override;
  Aabb bounds() const override;
  std::string describe() const override;

 private:
  Vec3 start_, axis_, e1_, e2_;  // axis unit; (e1, e2) span the cross-section, e1 = arc centre
  double length_, radius_, half_angle_;
  ShellRims rims_;
};

/// A solid cylinder with flat ends (a shaft), signed distance.
class SolidCylinder final : public Shape {
 public:
  SolidCylinder(const Vec3& start, const Vec3& end, double radius);
  bool sample(const Vec3& p, double reach, SurfaceSample& out) const override;
  Aabb bounds() const override;
  std::string describe() const override;

 private:
  Vec3 start_, axis_;
  double length_, radius_;
};

/// The parts of an axis-aligned box container [lo, hi]: floor, four sides,
/// and a lid unless `open_top`; the floor may have a hole (x, y range, m).
struct BoxContainerSpec {
  Vec3 lo, hi;
  bool open_top = true;
  std::optional<RectangleHole> floor_hole;  ///< in (x - lo.x, y - lo.y)
};
std::vector<std::shared_ptr<const Shape>> make_box_container(const BoxContainerSpec& spec);

}  // namespace screwdem
