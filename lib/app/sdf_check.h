// How well a level set stands for its mesh: sample points on shells around
// the surface, sorted into regions (faces and sharp edges of any mesh; faces,
// rim, root, steps and ends of a screw blade), compared with the exact
// closest distance to the mesh (MeshDistance, double precision). Reports the
// distance and normal errors, sign errors and missed contacts per region and
// per shell, and the cost of a query. The core of `screwdem sdf check` and of
// accuracy-versus-time studies.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "core/vec3.h"
#include "geometry/mesh_distance.h"
#include "core/triangle_mesh.h"

namespace screwdem {

class LevelSetShape;
struct ScrewDesign;

/// Names of the regions and which one a sample point falls in.
struct SdfRegions {
  std::vector<std::string> names;
  /// Index into `names` of the point `p` (m) whose exact closest point on the
  /// mesh is `closest`; -1 leaves the point out (inside a screw's shaft, where
  /// no particle centre goes). Must be thread-safe.
  std::function<int(const Vec3& p, const MeshClosest& closest)> classify;
};

/// Regions of any closed mesh by its edges: "edges" when the closest point lies
/// within `margin` (m) of an edge whose two faces' normals differ by more than
/// `angle_deg` degrees (or an open edge), else "faces".
SdfRegions edge_regions(const TriangleMesh& mesh, double angle_deg, double margin);

/// Regions of a screw's blade (the mesh of generate_blade_mesh(design), body
/// frame), by where the closest point lies on the blade: "faces"; "rim"
/// (within `margin` (m) of the tip radius); "root" (within `margin` of the
/// shaft surface: the blade-shaft corner); "steps" (within `margin` along the
/// blade of a sharp radius step; only for designs that have one); "ends"
/// (within `margin` of the blade's two end faces). The first that applies of
/// ends, steps, rim, root, faces. Points closer to the axis than the shaft
/// radius are left out: no particle centre gets inside the exact shaft.
SdfRegions screw_blade_regions(const ScrewDesign& design, double margin);

/// What to sample and how to time it.
struct SdfCheckOptions {
  /// m: contact reach, the largest centre-to-surface distance at which a
  /// particle must see the wall (radius + skin + cohesion range; the feeder's
  /// 2 mm particles with 0.4 mm skin and 0.04 mm range: 2.44 mm). Points are
  /// sampled out to this distance; at most the shape's reach_limit().
  double reach = 2.44e-3;
  /// m, the deepest point inside sampled, <= 0; NaN: the interior band less
  /// two voxels (where the field still holds distances).
  double inner = std::numeric_limits<double>::quiet_NaN();
  /// Signed distances (m) that bound the shells reported, increasing; empty:
  /// inner, 0, then 0.2, 0.4, 0.6 and 0.75 reach, and reach. The outermost
  /// shell is where the centres of touching spheres sit (for 2 mm particles
  /// and a 2.44 mm reach, 1.83 to 2.44 mm: overlaps up to 0.17 mm).
  std::vector<double> shell_edges;
  std::size_t points = 20000;  ///< points per region (fewer where a region is small, see max_draws)
  std::size_t max_draws = 0;   ///< candidate points at most; 0: 100 per wanted point
  std::uint64_t seed = 1;
  int threads = 0;  ///< OpenMP threads for sampling and the "all threads" timing; 0: all
  int repeats = 5;  ///< timings of each kind; the median is reported
  /// A point within sign_tolerance * voxel of the surface may read either sign.
  double sign_tolerance = 0.1;
};

/// The errors of one region or shell. Distance errors over all its points,
/// normal errors over its points outside the solid (exact distance above the
/// sign tolerance), where particle centres are.
struct SdfErrorStats {
  std::string name;
  std::size_t points = 0;                                        ///< sample points
  std::size_t outside_points = 0;                                ///< of those, outside the solid
  double distance_mean = 0, distance_p99 = 0, distance_max = 0;  ///< |phi - exact|, m
  double angle_mean = 0, angle_p99 = 0, angle_max = 0;           ///< normal error, degrees
  /// Points farther than the sign tolerance from the surface whose level-set
  /// value has the other sign (inside read as outside, or the reverse).
  std::size_t sign_errors = 0;
  /// Points within `reach` of the mesh where the level set says nothing is in
  /// reach: a contact that would vanish.
  std::size_t missed_contacts = 0;
};

/// What check_sdf found, and what the level set costs.
struct SdfCheckReport {
  double voxel_size = 0, exterior_band = 0, interior_band = 0;  ///< m
  double reach = 0, inner = 0;                                  ///< m, the sampled range
  double sign_tolerance = 0;                                    ///< m
  std::size_t triangles = 0;
  std::uint64_t active_voxels = 0;
  std::uint64_t grid_bytes = 0;        ///< the OpenVDB tree
  std::uint64_t table_bytes = 0;       ///< the shape's lookup table
  double build_seconds = 0;            ///< conversion, s (0 when read from a file)
  double read_seconds = 0;             ///< reading the .vdb file, s (0 when built)
  std::size_t draws = 0;               ///< candidate points drawn
  std::vector<SdfErrorStats> regions;  ///< one per region over all shells, then "all"
  std::vector<SdfErrorStats> shells;   ///< one per shell over all regions
  /// [region][shell], regions as in `regions` ("all" last): the outermost
  /// shell of each region is what particle contacts read.
  std::vector<std::vector<SdfErrorStats>> region_shells;
  /// ns per query (value + gradient) over the sample points in 2 mm cell
  /// order (DEM-like coherence): one thread (wall time), and `threads`
  /// threads together (wall time / queries, and CPU time of all threads /
  /// queries, which is steadier on a busy machine).
  double ns_one_thread = 0, ns_all_threads = 0, cpu_ns_all_threads = 0;
  int threads = 1;
  double exact_ns_one_thread = 0;  ///< the same for MeshDistance (the reference), ns
};

/// Compare `shape` with `exact` (the mesh it was built from) on sample points
/// drawn uniformly from the band [inner, reach] around the surface, until
/// every region has options.points points or max_draws are drawn. The same
/// seed gives the same points and errors for any thread count. Throws Error
/// when the reach exceeds the shape's reach_limit() or the options are bad.
SdfCheckReport check_sdf(const LevelSetShape& shape, const MeshDistance& exact,
                         const SdfRegions& regions, const SdfCheckOptions& options);

/// How far a generated blade mesh lies from the design's exact blade: the
/// distance along the normal from points on the mesh's face triangles (all
/// but the rim, the ends and the steps, and `margin` (m) off them) to the
/// exact helicoid face. The mesh's own error, which the level set inherits.
struct BladeMeshDeviation {
  std::size_t points = 0;
  double mean = 0, p99 = 0, max = 0;  ///< m
  double max_radius = 0;              ///< m from the axis, where the largest deviation is
};

/// Samples `points` points uniformly over the face triangles of `blade` (the
/// mesh of generate_blade_mesh(design)).
BladeMeshDeviation blade_mesh_deviation(const ScrewDesign& design, const TriangleMesh& blade,
                                        double margin, std::size_t points = 100000,
                                        std::uint64_t seed = 1);

/// The report as readable tables (lengths in um, angles in degrees).
void print_sdf_report(const SdfCheckReport& report, std::ostream& out);

/// The report as CSV, one row per region and shell, SI units (m, degrees,
/// s, bytes, ns). Throws Error naming the file when it cannot be written.
void write_sdf_csv(const SdfCheckReport& report, const std::string& path);

}  // namespace screwdem
