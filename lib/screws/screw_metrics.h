// Measures of a screw: the study's blade area per pitch, the exact integrals
// of the design's continuous surface, and the volume and area of a mesh.
#pragma once

#include "core/triangle_mesh.h"
#include "screws/design.h"

namespace screwdem {

/// Integrals of the design's continuous blade(s), summed over flights, from
/// its exact profile (closed form across the radius, Gauss-Legendre quadrature
/// along the turn angle phi; exact for constant radius and pitch).
///
/// With r_s the shaft radius, R(phi) the tip radius, c(phi) = pitch / (2 pi)
/// and t the axial thickness:
///   projected area = integral of (R^2 - r_s^2) / 2 dphi (the blade seen along the axis)
///   volume         = t * projected area (each line along the axis crosses t of blade)
///   face area      = 2 * integral over phi of integral_{r_s}^{R} sqrt(r^2 + c^2) dr
///   rim area       = t * integral of sqrt(R^2 + R'^2) dphi
///   step area      = t * |jump of R| at each sharp step
///   end area       = t * (R - r_s) at both ends
///   root area      = t * r_s * total angle (where the blade meets the shaft)
struct BladeIntegrals {
  double turns = 0;           ///< pitches along the screw: turns of one flight
  double projected_area = 0;  ///< m^2
  /// m^2: the study's "blade area": total blade cross-sectional area divided by
  /// the number of pitches, taking the cross-section as the blade projected
  /// on a plane normal to the axis (projected_area / turns).
  double area_per_pitch = 0;
  double volume = 0;     ///< m^3
  double face_area = 0;  ///< m^2, both helicoid faces
  double rim_area = 0;   ///< m^2
  double step_area = 0;  ///< m^2
  double end_area = 0;   ///< m^2
  double root_area = 0;  ///< m^2
  /// m^2: the blade surface in contact with the powder (without the root).
  double exposed_area() const { return face_area + rim_area + step_area + end_area; }
  /// m^2: the blade as a closed solid of its own (with the root).
  double closed_area() const { return exposed_area() + root_area; }
};

BladeIntegrals blade_integrals(const ScrewDesign& design);

/// The study's blade area per pitch (m^2); see BladeIntegrals::area_per_pitch.
double blade_area_per_pitch(const ScrewDesign& design);

/// Volume (m^3) and area (m^2) of the whole continuous screw: a cylindrical
/// shaft with end caps plus the blades, less the blade roots on the shaft.
struct ScrewIntegrals {
  double volume = 0;
  double area = 0;
};

ScrewIntegrals screw_integrals(const ScrewDesign& design);

/// Volume (m^3, divergence theorem: sum of a . (b x c) / 6, positive for an
/// outward, closed mesh) and area (m^2, sum of triangle areas) of a mesh.
struct MeshIntegrals {
  double volume = 0;
  double area = 0;
};

MeshIntegrals mesh_integrals(const TriangleMesh& mesh);

}  // namespace screwdem
