// A screw design: the parameters of a shaft with one or two helical blades,
// as a design file gives them (io/design_file.h reads one; schema in
// screws/README.md).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace screwdem {

/// A blade radius over part of a turn. `from` and `to` are fractions of a turn
/// of the body angle theta (0 = the axis frame's zero direction, increasing
/// about +axis by the right-hand rule); `radius` is the tip radius in metres,
/// measured from the axis.
struct RadiusSegment {
  double from = 0, to = 1;
  double radius = 0;
};

/// The blade radius over one pitch: segments that cover [0, 1] of a turn in
/// order, without gaps.
struct PitchPattern {
  std::vector<RadiusSegment> segments;
};

/// One point of the pitch profile: at axial position `at` (m along the axis
/// from the origin) the pitch is `pitch` (m per turn). Between points the pitch
/// is linearly interpolated; outside it is held at the end values.
struct PitchPoint {
  double at = 0;
  double pitch = 0;
};

/// Which way the blade winds. A right-handed blade advances toward +axis as
/// the body angle theta increases about +axis (like an ordinary screw thread);
/// a left-handed one toward -axis.
enum class Handedness { right, left };

/// Everything that defines a screw. Lengths in metres, angles in radians or
/// fractions of a turn where said. Positions along the axis ("axial") are
/// measured from `origin` along `axis`.
struct ScrewDesign {
  std::string name;
  std::string description;
  std::string source_file;  ///< where it was read from, for messages

  // the axis frame
  Vec3 origin{0, 0, 0};          ///< m, a point of the axis
  Vec3 axis{1, 0, 0};            ///< unit direction of the axis
  Vec3 zero_direction{0, 1, 0};  ///< unit, normal to the axis: body angle theta = 0

  // the shaft: a cylinder from axial `start` to `start + length`
  double start = -0.150;          ///< m
  double length = 0.300;          ///< m
  double shaft_diameter = 0.012;  ///< m (study: 12 mm)

  // the blade(s)
  std::vector<PitchPoint> pitch{{0.0, 0.036}};  ///< m; one point = constant pitch (study: 36 mm)
  double blade_thickness = 0.002;               ///< m, measured along the axis (study: open)
  int flights = 1;                              ///< 1 or 2 blades, the second turned by half a turn
  Handedness handedness = Handedness::right;
  double blade_start = -0.149;  ///< m, axial position of the blade's first face
  double blade_turns = 8;       ///< turns of the blade's mid-surface (need not be whole)
  /// Fraction of a turn over which the radius blends (cosine) from one segment
  /// to the next; 0 = sharp radial steps.
  double transition = 0;
  /// Blade radius patterns, one per pitch (turn), repeating along the blade:
  /// turn n of a flight uses patterns[n % patterns.size()].
  std::vector<PitchPattern> patterns{{{{0.0, 1.0, 0.019}}}};

  double shaft_radius() const { return 0.5 * shaft_diameter; }
  double end() const { return start + length; }
  /// Unit vector normal to the axis at body angle theta = 90 degrees (axis x zero_direction).
  Vec3 quarter_direction() const { return axis.cross(zero_direction); }
  /// +1 for right-handed, -1 for left-handed.
  double hand() const { return handedness == Handedness::right ? 1.0 : -1.0; }
  /// The point at radius r (m), body angle theta (radians) and axial position s (m).
  Vec3 point(double r, double theta, double s) const {
    return origin + s * axis +
           r * (std::cos(theta) * zero_direction + std::sin(theta) * quarter_direction());
  }
};

/// One thing wrong with a design, at the key of a design file that sets it.
struct DesignProblem {
  std::string key;  ///< full key path, e.g. "blade.pitches[1].segments[0].radius"
  std::string what;
};

/// Everything geometrically inconsistent in a design (empty: nothing), each
/// named by the design-file key that sets it, so a reader can point at its line.
std::vector<DesignProblem> design_problems(const ScrewDesign& design);

/// The zero direction of a design that gives none: +y made normal to the
/// axis (+z for an axis along y).
Vec3 default_zero_direction(const Vec3& axis);

/// Check the geometric consistency of a design built in code (the design-file
/// reader does this too, with file, line and key). Throws Error saying what is wrong.
void validate_design(const ScrewDesign& design);

}  // namespace screwdem
