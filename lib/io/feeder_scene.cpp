#include "io/feeder_scene.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "geometry/analytic_shapes.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "io/builtin_designs.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "screws/screw_metrics.h"

namespace screwdem {
namespace {

int material_named(TomlTable& t, std::string_view key, const Scene& s, std::string_view fallback) {
  const std::string name = t.text(key, fallback);
  for (std::size_t k = 0; k < s.materials.size(); ++k)
    if (s.materials[k].name == name) return static_cast<int>(k);
  t.fail(key, "no material named \"" + name + "\"");
}

// the screw runs from the bin's back wall to the outlet; its blade from 1 mm
// after the back wall to 1 mm before the outlet
void fit_to_casing(ScrewDesign& d, double x0, double x1) {
  d.origin = Vec3::Zero();
  d.axis = Vec3::UnitX();
  d.start = x0;
  d.length = x1 - x0;
  d.blade_start = x0 + 1e-3;
  const double t = d.blade_thickness;
  d.blade_turns = turns_between(d, d.blade_start + 0.5 * t, x1 - 1e-3 - 0.5 * t);
  validate_design(d);
}

std::shared_ptr<const Shape> rect(const Vec3& corner, const Vec3& u, const Vec3& v,
                                  std::optional<RectangleHole> hole = std::nullopt,
                                  std::optional<DiscHole> disc = std::nullopt) {
  return std::make_shared<Rectangle>(corner, u, v, hole, disc);
}

}  // namespace

FeederInfo read_feeder(TomlTable& f, const WallShapeContext& context, Scene& s) {
  FeederInfo info;
  info.present = true;

  // geometry of the study (paper-model.md): bin x in [-L, 0], y in [-W/2, W/2]
  info.bin_length = f.number("bin_length", 0.150, Range::positive());
  info.bin_width = f.number("bin_width", 0.150, Range::positive());
  info.bin_height = f.number("bin_height", 0.300, Range::positive());
  info.casing_radius = 0.5 * f.number("casing_diameter", 0.040, Range::positive());
  info.casing_length = f.number("casing_length", 0.150, Range::positive());
  info.floor_height = f.number("floor_height", 0.0, Range::non_negative());
  const int wall_material = material_named(f, "wall_material", s, s.materials.back().name);
  const double L = info.bin_length, W = info.bin_width, H = info.bin_height;
  const double rc = info.casing_radius, hf = info.floor_height;
  if (2 * rc >= W) f.fail("casing_diameter", "the casing must be narrower than the bin");
  if (hf >= H) f.fail("floor_height", "the floor must be below the top of the bin");

  // the bin: floor with the slot over the trough, four walls; the back wall
  // closes the trough's end, the front wall has the casing's opening
  Body bin;
  bin.name = "bin";
  bin.material = wall_material;
  const double zb = std::min(hf, 0.0) - rc;  // bottom of the trough
  bin.parts = {
      rect(Vec3(-L, -W / 2, hf), Vec3(L, 0, 0), Vec3(0, W, 0),
           RectangleHole{0.0, L, W / 2 - rc, W / 2 + rc}),
      rect(Vec3(-L, -W / 2, zb), Vec3(0, W, 0), Vec3(0, 0, H - zb)),  // back, down to the trough
      rect(Vec3(0, -W / 2, hf), Vec3(0, W, 0), Vec3(0, 0, H - hf), std::nullopt,
           DiscHole{W / 2, -hf, rc}),  // front, with the casing's opening
      rect(Vec3(-L, -W / 2, hf), Vec3(L, 0, 0), Vec3(0, 0, H - hf)),
      rect(Vec3(-L, W / 2, hf), Vec3(L, 0, 0), Vec3(0, 0, H - hf))};
  bin.part_names = {"floor", "back", "front", "side_y_min", "side_y_max"};
  // the lid: where the blade squeezes a particle against the casing's entry
  // rim (a 1 mm blade clearance for 4 mm particles) it can spring free at
  // several m/s; the lid keeps it in the bin instead of losing it
  info.lid = f.boolean("lid", true);
  if (info.lid) {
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
  s.bodies.push_back(bin);

  Body trough;
  trough.name = "casing";
  trough.material = wall_material;
  // edges are reported once: the floor's slot owns the trough's straight rims,
  // the front wall's opening owns the tube's entrance, the trough runs on into
  // the tube; only the outlet's rim is the tube's own
  trough.parts = {std::make_shared<CylinderShell>(Vec3(-L, 0, 0), Vec3(0, 0, 0), rc, Vec3(0, 0, -1),
                                                  M_PI / 2, ShellRims{false, false, false}),
                  std::make_shared<CylinderShell>(Vec3(0, 0, 0), Vec3(info.casing_length, 0, 0), rc,
                                                  Vec3::UnitZ(), M_PI, ShellRims{false, true, true})};
  trough.part_names = {"trough", "tube"};
  s.bodies.push_back(trough);

  // the screw: its design fitted to the casing, blade as a level set, exact shaft
  try {
    info.design = design_by_name_or_file(f.text("screw", "A"), context.folder);
  } catch (const Error& e) {
    f.fail("screw", e.what());
  }
  fit_to_casing(info.design, -L, info.casing_length);
  // the blade must turn inside the casing
  for (const BladeProfile& b : blade_profiles(info.design))
    for (double phi = 0; phi < b.total_angle; phi += M_PI / 45)
      if (b.radius(phi) >= rc)
          f.fail("screw", "the blade reaches " + std::to_string(b.radius(phi) * 1e3) +
                              " mm from the axis, beyond the casing radius " + std::to_string(rc * 1e3) + " mm");
  LevelSetSettings ls;
  ls.voxel_size = f.number("voxel_size", 2e-4, Range::between(1e-6, 0.01));
  ls.exterior_band = 1.1 * context.required_reach + 3.0 * ls.voxel_size;
  ls.interior_band = 1e-3;
  // the level set keeps at least two voxels inside the blade's surface
  if (ls.voxel_size > 0.5 * ls.interior_band) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "%g m leaves less than two voxels in the blade level set's %g m interior band; "
                  "at most %g m works (default 0.0002 m, docs/accuracy.md)",
                  ls.voxel_size, ls.interior_band, 0.5 * ls.interior_band);
    f.fail("voxel_size", why);
  }
  MeshResolution res;
  res.facets_per_turn = static_cast<int>(f.integer("facets_per_turn", res.facets_per_turn, 8, 4096));

  // the sense of rotation: "conveying" turns the screw the way its blade
  // pushes material toward the outlet at +x; "reverse" the other way
  const double rpm = f.number("rpm", 600.0, Range::between(0.0, 1e5));
  const std::string sense = f.text("sense", "conveying", {"conveying", "reverse"});
  const double omega = rpm * 2 * M_PI / 60;
  const bool plus_conveys = conveying_velocity(info.design, omega, 0.0) > 0;
  const double sign = (plus_conveys ? 1.0 : -1.0) * (sense == "conveying" ? 1.0 : -1.0);
  info.rpm = sign * rpm;

  Body screw;
  screw.name = "screw";
  screw.material = material_named(f, "screw_material", s, s.materials[wall_material].name);
  const ScrewMesh blade = generate_blade_mesh(info.design, res);
  screw.parts = {std::make_shared<LevelSetShape>(load_or_build(blade.mesh, ls, context.cache_dir),
                                                 "blade of screw " + info.design.name),
                 std::make_shared<SolidCylinder>(Vec3(-L, 0, 0), Vec3(info.casing_length, 0, 0),
                                                 info.design.shaft_radius())};
  screw.part_names = {"blade", "shaft"};
  screw.motion.kind = Motion::Kind::rotation;
  screw.motion.axis_origin = Vec3::Zero();
  screw.motion.axis_direction = Vec3::UnitX();
  screw.motion.speed = info.rpm * 2 * M_PI / 60;
  info.screw_body = static_cast<int>(s.bodies.size());
  s.bodies.push_back(screw);
  info.blade_area_per_pitch = blade_area_per_pitch(info.design);


  // the fill: particles poured into the top of the bin
  FillSpec fill;
  fill.name = "bin";
  {
    const std::string type = f.text("particle_type", s.particle_types.front().name);
    fill.type = -1;
    for (std::size_t k = 0; k < s.particle_types.size(); ++k)
      if (s.particle_types[k].name == type) fill.type = static_cast<int>(k);
    if (fill.type < 0) f.fail("particle_type", "no particle type named \"" + type + "\"");
  }
  const double r = s.particle_types[fill.type].radius;
  const double particle_volume = 4.0 / 3.0 * M_PI * r * r * r;
  info.swept_throughput =
      info.blade_area_per_pitch * pitch_at(info.design, 0.0) * rpm / 60.0 * 0.55 / particle_volume;
  fill.count = static_cast<std::uint64_t>(f.integer("particles", 100000, 1, std::int64_t{1} << 31));
  fill.method = FillSpec::Method::pour;
  const double pour_depth = f.number("pour_depth", std::min(0.05, 0.5 * (H - hf)), Range::positive());
  fill.region = Aabb::from(Vec3(-L + r, -W / 2 + r, H - pour_depth), Vec3(-r, W / 2 - r, H - r));
  fill.rate = f.number("pour_rate", 0.0, Range::non_negative());
  if (fill.rate == 0) {
    // batches that fill a fifth of the pour region each, every interval
    const double batch = 0.2 * fill.region.volume() / (4.0 / 3.0 * M_PI * r * r * r);
    fill.rate = batch / fill.interval;
  }
  fill.velocity = Vec3(0, 0, -0.5);
  // keep the bin's level: particles discharged are poured in again (open)
  fill.replenish = f.boolean("refill", true);
  s.fills.push_back(fill);

  // the outlet: past the open end of the casing
  Outlet out;
  out.name = "outlet";
  const double xe = info.casing_length;
  out.region = Aabb::from(Vec3(xe, -W, -H), Vec3(xe + 0.1, W, H));
  info.outlet = static_cast<int>(s.outlets.size());
  s.outlets.push_back(out);

  // the domain: everything, with room for the outlet (unless the scene gives one)
  if (s.domain.empty())
    // headroom above the open top: a particle flung up falls back in
    s.domain = Aabb::from(Vec3(-L - 0.01, -W / 2 - 0.01, zb - 0.01), Vec3(xe + 0.05, W / 2 + 0.01, 1.5 * H));
  f.finish();
  return info;
}

}  // namespace screwdem
