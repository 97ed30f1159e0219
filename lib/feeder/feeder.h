// The screw feeder of the study as a parametric scene: a plain FeederSpec
// (io/feeder_reader.h reads one from a [feeder] table) becomes the bin,
// trough, casing and turning screw, the fill and the outlet.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/triangle_mesh.h"
#include "dem/scene.h"
#include "feeder/mesh_screw.h"
#include "geometry/surface_shape.h"
#include "screws/design.h"

namespace screwdem {

/// Everything that defines a feeder, lengths in metres. The defaults are the
/// study's values (Li, Hou, Dong, Zou and Yu, Powder Technology 2019).
/// Materials and the particle type are indices into the scene the feeder is
/// built into.
struct FeederSpec {
  // the bin: x in [-bin_length, 0], y in [-bin_width / 2, bin_width / 2],
  // floor at floor_height, open or closed (lid) at bin_height
  double bin_length = 0.150, bin_width = 0.150, bin_height = 0.300;
  double floor_height = 0.0;
  bool lid = true;
  // the casing: a trough under the bin, then a tube to the outlet at +x
  double casing_diameter = 0.040, casing_length = 0.150;
  int wall_material = -1;   ///< -1: the scene's last material
  int screw_material = -1;  ///< -1: the wall material
  // the screw: its design (fitted to the casing when built), its blade as a
  // level set of this voxel size, turning at rpm in the given sense
  ScrewDesign design;
  /// A screw given as a mesh (present: used instead of `design`), already in
  /// the feeder's frame: axis +x, starting at the bin's back wall.
  MeshScrew mesh_screw;
  double voxel_size = 2e-4;
  int facets_per_turn = 128;
  double rpm = 600;
  enum class Sense { conveying, reverse };
  Sense sense = Sense::conveying;  ///< conveying: toward the outlet at +x
  // the fill: particles poured into the top of the bin
  int particle_type = 0;
  int mixture = -1;  ///< index into Scene::mixtures: the fill draws its sizes from it (-1: one type)
  std::uint64_t particles = 100000;
  double pour_depth = 0;  ///< m; 0: min(0.05, half the bin's height above its floor)
  double pour_rate = 0;   ///< particles/s; 0: batches of a fifth of the pour region
  bool refill = true;     ///< discharged particles are poured in again
  // the housing: the built-in bin, trough and casing, or, when `present`,
  // one surface mesh in their place (a CAD housing: io's [feeder.housing]).
  // The lengths above still place the screw, the fill and the outlet.
  struct Housing {
    bool present = false;
    TriangleMesh mesh;      ///< m, need not be closed
    double thickness = 0;   ///< m, of the sheet centred on the mesh
    SurfaceSides sides = SurfaceSides::both;
    std::string name;       ///< the file it came from, for messages
  } housing;
};

/// The lengths the walls are made of, derived once from a spec (for the
/// bodies, the exported wall meshes and the measurements alike).
struct FeederDimensions {
  double bin_length = 0, bin_width = 0, bin_height = 0, floor_height = 0;
  double casing_radius = 0, casing_length = 0;
  double trough_bottom = 0;  ///< z of the trough's bottom: min(floor, 0) - casing radius
  bool lid = true;
};
FeederDimensions feeder_dimensions(const FeederSpec& spec);

/// One inconsistency of a spec, named by its [feeder] key.
struct FeederProblem {
  std::string key;
  std::string what;
};

/// The screw's design fitted to the casing: it runs from the bin's back wall
/// to the outlet, its blade from 1 mm after the one to 1 mm before the other.
/// Throws Error when the fitted design is inconsistent.
ScrewDesign fit_to_casing(const ScrewDesign& design, const FeederDimensions& dimensions);

/// What is inconsistent in a spec (empty: nothing): a casing as wide as the
/// bin, a floor above its top, a blade that reaches the casing; for a mesh
/// screw also a mesh that does not surround the axis, reaches the casing
/// (with the clearance found) or reaches past the back wall or the outlet.
std::vector<FeederProblem> feeder_problems(const FeederSpec& spec);

/// m inside the blade's surface that its level set covers (its thinnest
/// part is 2 mm thick); a voxel must fit in it at least twice.
inline constexpr double kBladeInteriorBand = 1e-3;

/// What the blade's level set must cover and where it is cached.
struct BladeLevelSet {
  double required_reach = 0;  ///< m: largest particle radius + skin + cohesion range
  std::string cache_dir;      ///< see level_set_cache_dir (io/wall_shapes.h)
};

/// A built feeder: its spec, dimensions and screw, and where its parts are in
/// the scene (kept with the scene for the measurements and exports).
struct Feeder {
  bool present = false;
  FeederSpec spec;
  FeederDimensions dimensions;
  ScrewDesign design;  ///< the screw, fitted to the casing (a mesh screw: stand_in_design)
  /// A mesh screw's measured geometry (tip radii, shaft, pitch); null for a design.
  std::shared_ptr<const MeshScrewGeometry> mesh_geometry;
  /// indices into Scene::bodies; with a housing surface, bin_body is the
  /// housing's one body and casing_body is -1
  int bin_body = -1, casing_body = -1, screw_body = -1;
  int outlet = -1;                                        ///< index into Scene::outlets
  double rpm = 0;  ///< signed, about +x (the sense that conveys toward the outlet)
  double blade_area_per_pitch = 0;  ///< m^2, the study's normalisation
  /// particles/s the screw sweeps at its speed: blade area per pitch x pitch
  /// x turns per second x solid fraction 0.55 / particle volume (the swept-volume
  /// throughput of a screw, a sanity reference next to the study's flowrates)
  double swept_throughput = 0;
};

/// Add the feeder's walls, fill, outlet and domain (unless the scene has one)
/// to `scene`. Particle types, materials and the skin must already be in it.
/// What build_feeder finds wrong with one [feeder] key, so that a reader
/// can name the key's file and line ("feeder.KEY: what" as a message).
class FeederKeyError : public Error {
 public:
  FeederKeyError(std::string key, const std::string& what)
      : Error("feeder." + key + ": " + what), key_(std::move(key)), what_(what) {}
  const std::string& key() const { return key_; }
  const std::string& reason() const { return what_; }

 private:
  std::string key_, what_;
};

/// Throws FeederKeyError for a spec with problems (feeder_problems), a mesh
/// screw without a blade or a housing too close to it; Error for bad indices.
Feeder build_feeder(const FeederSpec& spec, const BladeLevelSet& level_set, Scene& scene);

}  // namespace screwdem
