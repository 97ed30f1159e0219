// Small vector types used everywhere: 3-vectors of doubles (metres, m/s, N, ...).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace screwdem {

/// A 3-vector in world or body coordinates; the unit is stated where it is used.
using Vec3 = Eigen::Vector3d;
/// A 3x3 matrix (rotations, inertia).
using Mat3 = Eigen::Matrix3d;
/// Integer cell coordinates of a grid.
using Int3 = Eigen::Vector3i;

/// Squared Euclidean norm, spelled out so hot loops read plainly.
inline double norm2(const Vec3& v) { return v.squaredNorm(); }

}  // namespace screwdem
