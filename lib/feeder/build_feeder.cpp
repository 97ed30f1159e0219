#include "feeder/feeder.h"

#include "dem/mixtures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/error.h"
#include "dem/mixtures.h"
#include "geometry/analytic_shapes.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "geometry/mesh_check.h"
#include "geometry/surface_shape.h"
#include "feeder/housing_surface.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "screws/screw_metrics.h"

namespace screwdem {
namespace {

std::shared_ptr<const Shape> rect(const Vec3& corner, const Vec3& u, const Vec3& v,
                                  std::optional<RectangleHole> hole = std::nullopt,
                                  std::optional<DiscHole> disc = std::nullopt) {
  return std::make_shared<Rectangle>(corner, u, v, hole, disc);
}

// the bin: floor with the slot over the trough, four walls; the back wall
// closes the trough's end, the front wall has the casing's opening. The
// front wall reaches down to the axis, not only to the floor: with a floor
// above the axis the trough's straight sides rise above the tube, and
// between the tube's top and the floor the trough would be open into the
// space outside the tube (particles leaked there, even without cohesion)
Body make_bin(const FeederDimensions& d, int material) {
  const double L = d.bin_length, W = d.bin_width, H = d.bin_height;
  const double rc = d.casing_radius, hf = d.floor_height, zb = d.trough_bottom;
  Body bin;
  bin.name = "bin";
  bin.material = material;
  bin.parts = {
      rect(Vec3(-L, -W / 2, hf), Vec3(L, 0, 0), Vec3(0, W, 0),
           RectangleHole{0.0, L, W / 2 - rc, W / 2 + rc}),
      rect(Vec3(-L, -W / 2, zb), Vec3(0, W, 0), Vec3(0, 0, H - zb)),  // back, down to the trough
      rect(Vec3(0, -W / 2, 0), Vec3(0, W, 0), Vec3(0, 0, H), std::nullopt,
           DiscHole{W / 2, 0, rc}),  // front, from the axis up, with the tube's upper half open
      rect(Vec3(-L, -W / 2, hf), Vec3(L, 0, 0), Vec3(0, 0, H - hf)),
      rect(Vec3(-L, W / 2, hf), Vec3(L, 0, 0), Vec3(0, 0, H - hf))};
  bin.part_names = {"floor", "back", "front", "side_y_min", "side_y_max"};
  // the lid: where the blade squeezes a particle against the casing's entry
  // rim (a 1 mm blade clearance for 4 mm particles) it can spring free at
  // several m/s; the lid keeps it in the bin instead of losing it
  if (d.lid) {
    bin.parts.push_back(rect(Vec3(-L, -W / 2, H), Vec3(L, 0, 0), Vec3(0, W, 0)));
    bin.part_names.push_back("lid");
  }
  if (hf > 0) {
    // the trough's straight sides from the casing's top up to the floor
    bin.parts.push_back(rect(Vec3(-L, -rc, 0), Vec3(L, 0, 0), Vec3(0, 0, hf)));
    bin.parts.push_back(rect(Vec3(-L, rc, 0), Vec3(L, 0, 0), Vec3(0, 0, hf)));
    bin.part_names.push_back("trough_side_y_min");
    bin.part_names.push_back("trough_side_y_max");
  }
  return bin;
}

// edges are reported once: the floor's slot owns the trough's straight rims,
// the front wall's opening owns the tube's entrance, the trough runs on into
// the tube; only the outlet's rim is the tube's own
Body make_casing(const FeederDimensions& d, int material) {
  Body casing;
  casing.name = "casing";
  casing.material = material;
  const double L = d.bin_length, rc = d.casing_radius;
  casing.parts = {std::make_shared<CylinderShell>(Vec3(-L, 0, 0), Vec3(0, 0, 0), rc, Vec3(0, 0, -1),
                                                  M_PI / 2, ShellRims{false, false, false}),
                  std::make_shared<CylinderShell>(Vec3(0, 0, 0), Vec3(d.casing_length, 0, 0), rc,
                                                  Vec3::UnitZ(), M_PI, ShellRims{false, true, true})};
  casing.part_names = {"trough", "tube"};
  return casing;
}

// the housing as one surface wall: bin, trough and tube in one part
Body make_housing(const FeederSpec::Housing& h, int material) {
  Body housing;
  housing.name = "housing";
  housing.material = material;
  housing.parts = {std::make_shared<SurfaceShape>(h.mesh, h.thickness, h.sides,
                                                  "housing surface " + h.name)};
  housing.part_names = {"surface"};
  return housing;
}

// the screw: the fitted design's blade as a level set, the shaft exact; a
// mesh screw: each closed shell of the mesh a level set of its own
Body make_screw(const Feeder& f, const BladeLevelSet& level_set, int material) {
  LevelSetSettings ls;
  ls.voxel_size = f.spec.voxel_size;
  ls.exterior_band = 1.1 * level_set.required_reach + 3.0 * ls.voxel_size;
  ls.interior_band = kBladeInteriorBand;
  Body screw;
  screw.name = "screw";
  screw.material = material;
  if (f.spec.mesh_screw.present()) {
    const std::vector<TriangleMesh>& shells = f.spec.mesh_screw.shells;
    for (std::size_t k = 0; k < shells.size(); ++k) {
      const std::string part = "shell_" + std::to_string(k + 1);
      screw.parts.push_back(std::make_shared<LevelSetShape>(
          load_or_build(shells[k], ls, level_set.cache_dir),
          part + " of screw " + f.spec.mesh_screw.file));
      screw.part_names.push_back(part);
    }
  } else {
    MeshResolution res;
    res.facets_per_turn = f.spec.facets_per_turn;
    const ScrewMesh blade = generate_blade_mesh(f.design, res);
    screw.parts = {std::make_shared<LevelSetShape>(load_or_build(blade.mesh, ls, level_set.cache_dir),
                                                   "blade of screw " + f.design.name),
                   std::make_shared<SolidCylinder>(Vec3(-f.dimensions.bin_length, 0, 0),
                                                   Vec3(f.dimensions.casing_length, 0, 0),
                                                   f.design.shaft_radius())};
    screw.part_names = {"blade", "shaft"};
  }
  screw.motion.kind = Motion::Kind::rotation;
  screw.motion.axis_origin = Vec3::Zero();
  screw.motion.axis_direction = Vec3::UnitX();
  screw.motion.speed = f.rpm * 2 * M_PI / 60;
  return screw;
}

// the sense of rotation: "conveying" turns the screw the way its blade
// pushes material toward the outlet at +x; "reverse" the other way
double signed_rpm(const FeederSpec& spec, const ScrewDesign& fitted) {
  const double omega = spec.rpm * 2 * M_PI / 60;
  const bool plus_conveys = conveying_velocity(fitted, omega, 0.0) > 0;
  const double sense = spec.sense == FeederSpec::Sense::conveying ? 1.0 : -1.0;
  return (plus_conveys ? 1.0 : -1.0) * sense * spec.rpm;
}

// particles poured into the top of the bin, in batches that fill a fifth of
// the pour region each unless the spec gives a rate
FillSpec make_fill(const FeederSpec& spec, const FeederDimensions& d, const Scene& s) {
  FillSpec fill;
  fill.name = "bin";
  fill.type = spec.particle_type;
  fill.mixture = spec.mixture;
  // a mixture's largest particle keeps off the walls, its mean one sets the batch
  const double L = d.bin_length, W = d.bin_width, H = d.bin_height;
  const double r = fill_largest_radius(s, fill);
  fill.count = spec.particles;
  fill.method = FillSpec::Method::pour;
  const double pour_depth =
      spec.pour_depth > 0 ? spec.pour_depth : std::min(0.05, 0.5 * (H - d.floor_height));
  fill.region = Aabb::from(Vec3(-L + r, -W / 2 + r, H - pour_depth), Vec3(-r, W / 2 - r, H - r));
  fill.rate = spec.pour_rate;
  if (fill.rate == 0) {
    const double batch = 0.2 * fill.region.volume() / fill_mean_volume(s, fill);
    fill.rate = batch / fill.interval;
  }
  fill.velocity = Vec3(0, 0, -0.5);
  fill.replenish = spec.refill;
  return fill;
}

std::string mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(metres) < 1 ? "%.3f mm" : "%.4g mm", metres * 1e3);
  return text;
}

// a mesh screw must surround the axis (its shaft on it), turn clear of the
// casing and lie between the bin's back wall and the outlet
std::vector<FeederProblem> mesh_screw_problems(const MeshScrew& screw, const FeederDimensions& d) {
  const TriangleMesh mesh = merge_shells(screw.shells);
  const std::string file = screw.file + ": ";
  if (const std::string why = check_encloses_axis(mesh, Vec3::Zero(), Vec3::UnitX()); !why.empty())
    return {{"screw", file + why + " (the feeder turns it about +x through its origin: check "
                                   "screw_axis and screw_origin)"}};
  double reach = 0, lo = 1e300, hi = -1e300;
  for (const Vec3& v : mesh.vertices)
    reach = std::max(reach, std::hypot(v.y(), v.z())), lo = std::min(lo, v.x()), hi = std::max(hi, v.x());
  const double rc = d.casing_radius;
  if (reach >= rc)
    return {{"screw", file + "the screw reaches " + mm(reach) + " from the axis, beyond the casing radius " +
                          mm(rc) + " (clearance " + mm(rc - reach) + "): it does not fit the casing"}};
  if (lo < -d.bin_length - 1e-9 || hi > d.casing_length + 1e-9)
    return {{"screw", file + "the screw runs from x = " + mm(lo) + " to " + mm(hi) +
                          ", beyond the casing from the back wall at " + mm(-d.bin_length) +
                          " to the outlet at " + mm(d.casing_length) + " (clearance " +
                          mm(std::min(lo + d.bin_length, d.casing_length - hi)) +
                          "): it does not fit the casing; check screw_origin and screw_units"}};
  return {};
}

}  // namespace

FeederDimensions feeder_dimensions(const FeederSpec& spec) {
  FeederDimensions d;
  d.bin_length = spec.bin_length;
  d.bin_width = spec.bin_width;
  d.bin_height = spec.bin_height;
  d.floor_height = spec.floor_height;
  d.casing_radius = 0.5 * spec.casing_diameter;
  d.casing_length = spec.casing_length;
  d.trough_bottom = std::min(d.floor_height, 0.0) - d.casing_radius;
  d.lid = spec.lid;
  return d;
}

ScrewDesign fit_to_casing(const ScrewDesign& design, const FeederDimensions& dimensions) {
  ScrewDesign d = design;
  const double x0 = -dimensions.bin_length, x1 = dimensions.casing_length;
  d.origin = Vec3::Zero();
  d.axis = Vec3::UnitX();
  d.start = x0;
  d.length = x1 - x0;
  d.blade_start = x0 + 1e-3;
  const double t = d.blade_thickness;
  d.blade_turns = turns_between(d, d.blade_start + 0.5 * t, x1 - 1e-3 - 0.5 * t);
  validate_design(d);
  return d;
}

std::vector<FeederProblem> feeder_problems(const FeederSpec& spec) {
  const FeederDimensions d = feeder_dimensions(spec);
  std::vector<FeederProblem> out;
  if (2 * d.casing_radius >= d.bin_width)
    out.push_back({"casing_diameter", "the casing must be narrower than the bin"});
  if (d.floor_height >= d.bin_height)
    out.push_back({"floor_height", "the floor must be below the top of the bin"});
  // the front wall runs from the casing's top to the bin's: a bin no higher
  // than the casing leaves the trough open (the particles left the domain)
  if (d.bin_height <= d.casing_radius)
    out.push_back({"bin_height", "the bin's top (" + mm(d.bin_height) +
                                     " above the axis) must be above the casing's (" +
                                     mm(d.casing_radius) + ")"});
  if (spec.pour_depth > d.bin_height - d.floor_height)
    out.push_back({"pour_depth", "the pour region (" + mm(spec.pour_depth) +
                                     " under the bin's top) must stay above the floor, " +
                                     mm(d.bin_height - d.floor_height) + " under it"});
  if (!out.empty()) return out;
  if (spec.mesh_screw.present()) return mesh_screw_problems(spec.mesh_screw, d);
  // the blade must turn inside the casing
  const double rc = d.casing_radius;
  for (const BladeProfile& b : blade_profiles(fit_to_casing(spec.design, d)))
    for (double phi = 0; phi < b.total_angle; phi += M_PI / 45)
      if (b.radius(phi) >= rc) {
        out.push_back({"screw", "the blade reaches " + std::to_string(b.radius(phi) * 1e3) +
                                    " mm from the axis, beyond the casing radius " +
                                    std::to_string(rc * 1e3) + " mm"});
        return out;
      }
  return out;
}

Feeder build_feeder(const FeederSpec& spec, const BladeLevelSet& level_set, Scene& s) {
  if (const std::vector<FeederProblem> problems = feeder_problems(spec); !problems.empty())
    throw FeederKeyError(problems.front().key, problems.front().what);
  const auto count = [](const auto& v) { return static_cast<int>(v.size()); };
  const int wall_material = spec.wall_material < 0 ? count(s.materials) - 1 : spec.wall_material;
  const int screw_material = spec.screw_material < 0 ? wall_material : spec.screw_material;
  if (wall_material < 0 || wall_material >= count(s.materials) ||
      screw_material >= count(s.materials))
    throw Error("feeder: a material index beyond the scene's " +
                std::to_string(s.materials.size()) + " materials");
  if (spec.particle_type < 0 || spec.particle_type >= count(s.particle_types))
    throw Error("feeder: particle type " + std::to_string(spec.particle_type) +
                " beyond the scene's " + std::to_string(s.particle_types.size()));
  if (spec.mixture >= count(s.mixtures))
    throw Error("feeder: size mixture " + std::to_string(spec.mixture) + " beyond the scene's " +
                std::to_string(s.mixtures.size()));

  Feeder f;
  f.present = true;
  f.spec = spec;
  f.dimensions = feeder_dimensions(spec);
  if (spec.mesh_screw.present()) {
    auto g = std::make_shared<MeshScrewGeometry>(measure_mesh_screw(spec.mesh_screw.shells));
    if (g->flights == 0)
      throw FeederKeyError("screw", spec.mesh_screw.file +
                                        ": no blade found: nothing of the mesh reaches a tenth of "
                                        "the way from its shaft (" + mm(g->shaft_radius) +
                                        ") to its tip (" + mm(g->max_radius) +
                                        ") in a helix about +x");
    f.design = stand_in_design(*g, std::filesystem::path(spec.mesh_screw.file).stem().string());
    f.blade_area_per_pitch = g->area_per_pitch;
    f.mesh_geometry = std::move(g);
  } else {
    f.design = fit_to_casing(spec.design, f.dimensions);
    f.blade_area_per_pitch = blade_area_per_pitch(f.design);
  }
  f.rpm = signed_rpm(spec, f.design);
  const FeederDimensions& d = f.dimensions;

  f.bin_body = count(s.bodies);
  if (spec.housing.present) {
    if (const std::string why = housing_clearance_problem(spec); !why.empty())
      throw FeederKeyError("housing", why);
    s.bodies.push_back(make_housing(spec.housing, wall_material));
  } else {
    s.bodies.push_back(make_bin(d, wall_material));
    f.casing_body = count(s.bodies);
    s.bodies.push_back(make_casing(d, wall_material));
  }
  f.screw_body = count(s.bodies);
  s.bodies.push_back(make_screw(f, level_set, screw_material));

  const FillSpec fill = make_fill(spec, d, s);
  const double particle_volume = fill_mean_volume(s, fill);
  f.swept_throughput =
      f.blade_area_per_pitch * pitch_at(f.design, 0.0) * spec.rpm / 60.0 * 0.55 / particle_volume;
  s.fills.push_back(fill);

  // the outlet: past the open end of the casing
  Outlet out;
  out.name = "outlet";
  const double xe = d.casing_length, W = d.bin_width, H = d.bin_height;
  out.region = Aabb::from(Vec3(xe, -W, -H), Vec3(xe + 0.1, W, H));
  f.outlet = count(s.outlets);
  s.outlets.push_back(out);

  // the domain: everything, with room for the outlet and headroom above the
  // open top (a particle flung up falls back in)
  if (s.domain.empty())
    s.domain = Aabb::from(Vec3(-d.bin_length - 0.01, -W / 2 - 0.01, d.trough_bottom - 0.01),
                          Vec3(xe + 0.05, W / 2 + 0.01, 1.5 * H));
  return f;
}

}  // namespace screwdem
