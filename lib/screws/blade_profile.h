// The blade of a design as functions of its turn angle: where its mid-surface
// lies along the axis and how far its tip reaches, exactly as the design says.
// The mesh generator, the metrics, the preview and the DEM analysis (blade tip
// height above and below the axis) all read the blade through this header.
#pragma once

#include <string>
#include <vector>

#include "screws/design.h"

namespace screwdem {

/// Pitch at axial position s (m): the design's profile, linearly interpolated
/// and held constant beyond its end points. Metres per turn.
double pitch_at(const ScrewDesign& design, double s);

/// Turns of the helix between axial positions s0 and s1 (m): the integral of
/// ds / pitch(s); negative when s1 < s0.
double turns_between(const ScrewDesign& design, double s0, double s1);

/// The axial position (m) reached from s0 (m) after `turns` turns of the helix.
double axial_after_turns(const ScrewDesign& design, double s0, double turns);

/// The axial speed (m/s, along +axis) of the blade surface seen at a fixed
/// angle in the world while the screw turns at `omega` (rad/s about +axis):
/// -hand * pitch * omega / (2 pi). Material that the blade pushes (and the
/// casing keeps from turning) moves this way, so a right-handed screw conveys
/// toward -axis when omega > 0 and toward +axis when omega < 0.
double conveying_velocity(const ScrewDesign& design, double omega, double axial);

/// A stretch of constant design radius along a blade: turn angle phi in
/// [phi0, phi1] (radians from the blade's first end), tip radius in metres.
struct BladePiece {
  double phi0 = 0, phi1 = 0;
  double radius = 0;
};

/// One flight's blade along its turn angle phi in [0, total_angle] (radians,
/// counted from the blade's first end, positive along the blade). Body angle
/// theta = theta0 + hand * phi; mid-surface axial position axial(phi), the
/// blade occupying axial(phi) -/+ thickness / 2; tip radius radius(phi).
struct BladeProfile {
  ScrewDesign design;
  int flight = 0;
  double theta0 = 0;       ///< radians, body angle of the blade's first end (2 pi flight / flights)
  double total_angle = 0;  ///< radians, 2 pi blade_turns
  double mid_start = 0;    ///< m, axial position of the mid-surface at phi = 0
  double half_blend = 0;   ///< radians of phi: half the width of a radius transition
  std::vector<BladePiece> pieces;  ///< constant design radius, in order, covering [0, total_angle]

  double body_angle(double phi) const { return theta0 + design.hand() * phi; }
  double axial(double phi) const;       ///< m, mid-surface
  double axial_rate(double phi) const;  ///< m per radian: pitch / (2 pi) at axial(phi)
  /// Tip radius (m) at phi, with the design's transitions; at a sharp step the
  /// value after the step (larger phi).
  double radius(double phi) const;
  /// One-sided tip radius (m) at phi: coming from smaller phi (`before`) or
  /// larger phi (after); they differ only at a sharp step.
  double radius_before(double phi) const;
  double radius_after(double phi) const;
  /// d radius / d phi (m per radian), zero inside constant stretches and at sharp steps.
  double radius_slope(double phi) const;
  /// The turn angle (radians) at which the mid-surface reaches axial position s (m).
  double phi_at_axial(double s) const;
  /// Turn angles (radians) where the radius is not smooth: 0, total_angle,
  /// each sharp step, or both ends of each transition; sorted.
  std::vector<double> knots() const;
  /// Turn angles (radians) of the sharp steps (none when transitions blend).
  std::vector<double> steps() const;
};

/// What is wrong with the design's transition width (wider than a stretch of
/// constant radius leaves room for), or empty when it fits.
std::string transition_problem(const ScrewDesign& design);

/// The blade of every flight (one profile per flight). Throws Error for a
/// design whose transition is wider than a stretch of constant radius.
std::vector<BladeProfile> blade_profiles(const ScrewDesign& design);

/// A place where a blade passes a given body angle.
struct BladeCrossing {
  int flight = -1;    ///< -1: no blade passes that angle
  double phi = 0;     ///< radians, turn angle along that flight
  double axial = 0;   ///< m, the blade's mid-surface there
  double radius = 0;  ///< m, the blade's tip radius there
};

/// The blade crossing at body angle theta (radians) whose mid-surface is
/// nearest to axial position s (m).
BladeCrossing nearest_blade_crossing(const std::vector<BladeProfile>& blades, double theta,
                                     double s);

/// The blade tip radius r(theta, s) in metres: the tip radius of the blade that
/// passes body angle theta (radians) nearest to axial position s (m); the shaft
/// radius where no blade passes that angle. The blade tip height above the axis
/// of a screw turned by angle alpha about +axis, at world angle psi, is
/// blade_tip_radius(design, psi - alpha, s).
double blade_tip_radius(const ScrewDesign& design, double theta, double s);

}  // namespace screwdem
