// Exact orientation predicates on double coordinates: the sign of a 2x2 or
// 3x3 determinant, never wrong by round-off (docs/geometry.md). The
// self-intersection check (self_intersection.h) is built on these alone.
#pragma once

#include "core/vec3.h"

namespace screwdem {

/// The sign (+1, 0, -1) of (a - d) . ((b - d) x (c - d)): positive when d
/// lies below the plane through a, b, c, those counter-clockwise seen from
/// above; 0 exactly when the four points are coplanar. Exact for finite
/// coordinates whose differences' products neither overflow nor fall into
/// the subnormal range (differences between about 1e-90 and 1e90 times
/// each other; self_intersection.cpp scales meshes by a power of two,
/// which is exact, to sit there).
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The sign of (a - c) x (b - c) in the plane: positive when a, b, c turn
/// counter-clockwise; 0 exactly when they are collinear. Exact as orient3d.
int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

/// orient3d's determinant in plain double arithmetic, without the filter or
/// the exact fallback: what a naive test computes (for tests and comparison).
double orient3d_double(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace screwdem
