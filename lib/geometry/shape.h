// The one interface every wall surface implements: analytic shapes here,
// signed-distance level sets of meshes in geometry/level_set_shape.h.
#pragma once

#include <string>

#include "core/aabb.h"
#include "core/vec3.h"

namespace screwdem {

/// The nearest surface point of a shape as seen from a query point.
struct SurfaceSample {
  /// Distance from the query point to the surface, m. Signed for solids
  /// (negative inside the material); never negative for thin sheets, which
  /// particles meet from either side.
  double distance = 0;
  /// Unit normal of the surface at the nearest point, pointing from the
  /// surface toward the query point's side (outward for solids).
  Vec3 normal = Vec3::UnitZ();
};

/// A rigid surface in its body's frame (metres). Implementations must be
/// safe to call from many threads at once.
class Shape {
 public:
  virtual ~Shape() = default;
  /// The nearest surface point to `p`. Returns false, leaving `out` as is,
  /// when the surface is certainly farther than `reach` (m) from `p`, which
  /// lets a shape skip work; returning true with a larger distance is allowed.
  virtual bool sample(const Vec3& p, double reach, SurfaceSample& out) const = 0;
  /// sample(), and on a miss also `free_travel` (m, >= 0): how far `p` may
  /// move in any direction with sample() still missing at this `reach`. A
  /// caller may skip its queries until the point has moved that far. The
  /// default knows no such bound and says 0 (ask again next time).
  virtual bool sample_or_free_travel(const Vec3& p, double reach, SurfaceSample& out,
                                     double& free_travel) const {
    free_travel = 0;
    return sample(p, reach, out);
  }
  /// True when sample_or_free_travel gives a free travel worth keeping:
  /// shapes whose query costs more than remembering when to skip it.
  virtual bool has_free_travel() const { return false; }
  /// A box containing the whole surface, m (may be unbounded for planes).
  virtual Aabb bounds() const = 0;
  /// A one-line description for logs and errors, e.g. "plane z = 0".
  virtual std::string describe() const = 0;
};

}  // namespace screwdem
