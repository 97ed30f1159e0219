#include "io/scene_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/text_file.h"
#include "dem/contact_law.h"
#include "geometry/mesh_check.h"
#include "feeder/feeder.h"
#include "feeder/measurements.h"
#include "io/bulk_reader.h"
#include "io/feeder_reader.h"
#include "io/measure_reader.h"
#include "io/powder_reader.h"
#include "io/particles_reader.h"
#include "io/toml_reader.h"
#include "io/wall_shapes.h"

namespace screwdem {
namespace {

Aabb read_box(TomlTable& t) {
  const Vec3 lo = t.vec3("min"), hi = t.vec3("max");
  if (!((hi - lo).array() > 0).all()) t.fail("max", "expected max > min on every axis");
  t.finish();
  return Aabb::from(lo, hi);
}

int find_name(const std::vector<std::string>& names, TomlTable& t, std::string_view key,
              const char* what) {
  const std::string name = t.text(key);
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + n + "\"";
  t.fail(key, std::string("no ") + what + " named \"" + name + "\"; defined: " + list);
}

void read_contact_parameters(TomlTable& t, ContactParameters& c) {
  c.sliding_friction = t.number("sliding_friction", c.sliding_friction, Range::between(0, 10));
  c.rolling_friction = t.number("rolling_friction", c.rolling_friction, Range::between(0, 10));
  // the normal damping, or the restitution it gives (EDEM and LIGGGHTS users think in e)
  t.allow("restitution");
  if (t.has("restitution")) {
    if (t.has("normal_damping")) t.fail("restitution", "give restitution or normal_damping, not both");
    c.normal_damping = damping_for_restitution(t.number("restitution", Range{0.0, 1.0, true}));
  } else {
    c.normal_damping = t.number("normal_damping", c.normal_damping, Range::between(0, 100));
  }
  c.tangential_damping = t.number("tangential_damping", c.tangential_damping, Range::between(0, 100));
  c.cohesion = t.number("cohesion", c.cohesion, Range::between(0, 1e6));
  c.cohesion_range = t.number("cohesion_range", c.cohesion_range, Range::between(0, 1));
  read_adhesion_parameters(t, c);
}

Motion read_motion(TomlTable& t) {
  Motion m;
  const std::string type = t.text("type", "fixed", {"fixed", "rotation", "translation"});
  if (type == "translation") {
    // stretches of constant velocity from the run phase's start, at rest after the last
    m.kind = Motion::Kind::translation;
    double last = 0;
    for (TomlTable& seg : t.tables("segments")) {
      MotionSegment g;
      g.until = seg.number("until", Range::positive());
      if (!(g.until > last)) seg.fail("until", "expected the stretches in time order (until rising)");
      g.velocity = seg.vec3("velocity");
      if (!(g.velocity.stableNorm() <= 1e4))
        seg.fail("velocity", "expected a wall speed up to 1e4 m/s");
      seg.finish();
      last = g.until;
      m.segments.push_back(g);
    }
    if (m.segments.empty()) t.fail("segments", "expected at least one {until, velocity} stretch");
  } else if (type == "rotation") {
    m.kind = Motion::Kind::rotation;
    m.axis_origin = t.vec3("origin", Vec3::Zero());
    const Vec3 axis = t.vec3("axis");
    if (!(axis.norm() > 0)) t.fail("axis", "expected a non-zero direction");
    m.axis_direction = axis.normalized();
    const double rpm = t.number("rpm", Range::between(-1e5, 1e5));
    m.speed = rpm * 2.0 * M_PI / 60.0;
  }
  t.finish();
  return m;
}

// [scene] => name, seed, threads and their balance
void read_identity(TomlTable& root, Scene& s) {
  TomlTable meta = root.table("scene");
  s.name = meta.text("name", "scene");
  // the name is the stem of the run's files in its output folder
  const bool control = std::any_of(s.name.begin(), s.name.end(),
                                   [](char c) { return static_cast<unsigned char>(c) < 0x20; });
  if (s.name.empty() || s.name.front() == '.' || control ||
      s.name.find_first_of("/\\") != std::string::npos)
    meta.fail("name", "expected a file stem for the run's outputs (NAME.h5): not empty, not "
                      "starting with '.', without '/', '\\' or control characters; got \"" +
                          s.name + "\"");
  s.seed = static_cast<std::uint64_t>(meta.integer("seed", 1, 0, std::int64_t{1} << 62));
  s.threads = static_cast<int>(meta.integer("threads", 0, 0, 1024));
  s.thread_balance = meta.text("thread_balance", "lists", {"lists", "measured"}) == "measured"
                         ? Scene::ThreadBalance::measured
                         : Scene::ThreadBalance::lists;
  meta.finish();
}

// [effects], [gravity], [domain] => the laws in force and the world
void read_world(TomlTable& root, Scene& s) {
  TomlTable fx = root.table("effects");
  s.effects.gravity = fx.boolean("gravity", true);
  s.effects.damping = fx.boolean("damping", true);
  s.effects.tangential_friction = fx.boolean("tangential_friction", true);
  s.effects.rolling_friction = fx.boolean("rolling_friction", true);
  s.effects.cohesion = fx.boolean("cohesion", false);
  read_adhesion_effects(fx, s.effects);
  fx.finish();

  TomlTable grav = root.table("gravity");
  s.gravity = grav.vec3("vector", Vec3(0, 0, -9.81));
  grav.finish();

  if (root.has("domain")) {
    TomlTable dom = root.table("domain");
    s.domain = read_box(dom);
  }
}

// [[materials]] => materials; returns their names
std::vector<std::string> read_materials(TomlTable& root, Scene& s) {
  std::vector<std::string> material_names;
  for (TomlTable& t : root.tables("materials")) {
    Material m;
    m.name = t.text("name");
    m.youngs_modulus = t.number("youngs_modulus", m.youngs_modulus, Range::positive());
    m.poisson_ratio = t.number("poisson_ratio", m.poisson_ratio, Range::between(0, 0.49));
    m.density = t.number("density", m.density, Range::positive());
    t.finish();
    for (const auto& n : material_names)
      if (n == m.name) t.fail("name", "material \"" + m.name + "\" is defined twice");
    material_names.push_back(m.name);
    s.materials.push_back(m);
  }
  if (s.materials.empty()) root.fail("materials", "at least one [[materials]] table is needed");
  return material_names;
}

// [contact] for all pairs, [[contact.pairs]] overrides => the coefficient table
void read_contacts(TomlTable& root, const std::vector<std::string>& material_names, Scene& s) {
  TomlTable ct = root.table("contact");
  ContactParameters all;
  read_contact_parameters(ct, all);
  const std::size_t nm = s.materials.size();
  s.contact_parameters.assign(nm * nm, all);
  for (TomlTable& pt : ct.tables("pairs")) {
    const std::vector<std::string> pair = pt.strings("materials");
    if (pair.size() != 2) pt.fail("materials", "expected two material names");
    int idx[2];
    for (int k = 0; k < 2; ++k) {
      idx[k] = -1;
      for (std::size_t m = 0; m < nm; ++m)
        if (material_names[m] == pair[k]) idx[k] = static_cast<int>(m);
      if (idx[k] < 0) pt.fail("materials", "no material named \"" + pair[k] + "\"");
    }
    ContactParameters c = all;
    read_contact_parameters(pt, c);
    pt.finish();
    s.contact_parameters[idx[0] * nm + idx[1]] = c;
    s.contact_parameters[idx[1] * nm + idx[0]] = c;
  }
  ct.finish();
}

// [[particle_types]] => particle types; returns their names
std::vector<std::string> read_particle_types(TomlTable& root,
                                             const std::vector<std::string>& material_names,
                                             Scene& s) {
  std::vector<std::string> type_names;
  for (TomlTable& t : root.tables("particle_types")) {
    ParticleType p;
    p.name = t.text("name");
    // fills, the feeder and outputs name a type
    for (const ParticleType& q : s.particle_types)
      if (q.name == p.name) t.fail("name", "two particle types named \"" + p.name + "\"");
    for (const SizeMixture& m : s.mixtures)
      if (m.name == p.name) t.fail("name", "two particle types named \"" + p.name + "\"");
    p.material = find_name(material_names, t, "material", "material");
    if (t.has("size_distribution")) {  // a mixture of size classes (io/powder_reader.h)
      read_distributed_type(t, p.name, p.material, s, type_names);
      t.finish();
      continue;
    }
    p.radius = 0.5 * t.number("diameter", Range::positive());
    t.finish();
    type_names.push_back(p.name);
    s.particle_types.push_back(p);
  }
  if (s.particle_types.empty())
    root.fail("particle_types", "at least one [[particle_types]] table is needed");
  return type_names;
}

// [neighbours] => the skin; returns what mesh walls need for their level-set
// bands (the particles' reach) and where level sets are cached
WallShapeContext read_neighbours(TomlTable& root, const std::string& folder, Scene& s) {
  TomlTable nb = root.table("neighbours");
  s.skin = nb.number("skin", s.skin, Range::positive());
  s.wall_free_travel = nb.boolean("wall_free_travel", s.wall_free_travel);
  nb.finish();
  WallShapeContext wall_context;
  wall_context.folder = folder;
  wall_context.cache_dir = level_set_cache_dir();
  for (const ParticleType& p : s.particle_types) {
    const ContactParameters& c = s.parameters(p.material, p.material);
    const double range = s.effects.cohesion ? c.cohesion_range * 2 * p.radius
                         : s.effects.jkr ? adhesion_wall_gap(s, p)
                                         : 0.0;
    wall_context.required_reach = std::max(wall_context.required_reach, p.radius + s.skin + range);
    wall_context.largest_diameter = std::max(wall_context.largest_diameter, 2 * p.radius);
  }
  return wall_context;
}

// [[walls]] => bodies
void read_walls(TomlTable& root, const std::vector<std::string>& material_names,
                const WallShapeContext& wall_context, Scene& s) {
  for (TomlTable& t : root.tables("walls")) {
    Body b;
    b.name = t.text("name");
    for (const Body& other : s.bodies)
      if (other.name == b.name)
        t.fail("name", "two walls named \"" + b.name + "\" (loads and messages name a wall)");
    b.material = find_name(material_names, t, "material", "material");
    WallShapes shapes = read_wall_shape(t, wall_context);
    b.parts = std::move(shapes.parts);
    b.part_names = std::move(shapes.names);
    if (t.has("motion")) {
      TomlTable mt = t.table("motion");
      b.motion = read_motion(mt);
    }
    // a turning mesh must surround its axis, or it is not what the user meant
    if (b.motion.kind == Motion::Kind::rotation)
      for (const TriangleMesh& m : shapes.meshes)
        if (const std::string why = check_encloses_axis(m, b.motion.axis_origin, b.motion.axis_direction);
            !why.empty())
          t.fail("motion", "the wall turns about an axis its mesh does not surround: " + why);
    t.finish();
    s.bodies.push_back(std::move(b));
  }
}

// [[fill]] and [[outlets]] => sources and sinks
void read_fills_and_outlets(TomlTable& root, const std::vector<std::string>& type_names, Scene& s) {
  for (TomlTable& t : root.tables("fill")) {
    FillSpec f;
    f.name = t.text("name", "fill");
    for (const FillSpec& other : s.fills)
      if (t.given("name") && other.name == f.name)
        t.fail("name", "two fills named \"" + f.name + "\" (messages name a fill)");
    read_particles_named(t, "type", "", type_names, s, f.type, f.mixture);
    const std::string method = t.text("method", "random", {"random", "pour"});
    f.method = method == "pour" ? FillSpec::Method::pour : FillSpec::Method::random;
    TomlTable region = t.table("region");
    f.region = read_box(region);
    f.count = static_cast<std::uint64_t>(t.integer("count", 0, 0, std::int64_t{1} << 31));
    if (f.method == FillSpec::Method::pour) {
      f.rate = t.number("rate", Range::positive());
      f.interval = t.number("interval", f.interval, Range::positive());
    }
    f.velocity = t.vec3("velocity", Vec3::Zero());
    read_fill_motion(t, f);
    f.start_time = t.number("start_time", 0.0, Range::non_negative());
    f.max_time = t.number("max_time", 0.0, Range::non_negative());
    t.finish();
    s.fills.push_back(f);
  }
  for (TomlTable& t : root.tables("outlets")) {
    Outlet o;
    o.name = t.text("name", "outlet");
    TomlTable region = t.table("region");
    o.region = read_box(region);
    t.finish();
    s.outlets.push_back(o);
  }
}

// [time_step], [settle], [run] => the step and the phases
void read_time_and_phases(TomlTable& root, Scene& s) {
  TomlTable ts = root.table("time_step");
  s.time_step.rayleigh_fraction =
      ts.number("rayleigh_fraction", s.time_step.rayleigh_fraction, Range{0, 10, true});
  s.time_step.value = ts.number("value", 0.0, Range::non_negative());
  s.time_step.force = ts.boolean("force", false);
  ts.finish();

  TomlTable st = root.table("settle");
  s.settle_enabled = st.boolean("enabled", true);
  s.settle.min_time = st.number("min_time", s.settle.min_time, Range::non_negative());
  s.settle.max_time = st.number("max_time", s.settle.max_time, Range::non_negative());
  if (s.settle.max_time < s.settle.min_time) {
    std::ostringstream why;
    why << "expected at least min_time (" << s.settle.min_time
        << " s): settling would stop before it may end";
    st.fail("max_time", why.str());
  }
  s.settle.kinetic_energy_per_particle =
      st.number("kinetic_energy_per_particle", s.settle.kinetic_energy_per_particle, Range::positive());
  st.finish();

  TomlTable run = root.table("run");
  s.run_duration = run.number("duration", 0.0, Range::non_negative());
  s.max_lost_fraction =
      run.number("max_lost_fraction", s.max_lost_fraction, Range::between(0, 1));
  run.finish();
}

// [output] => intervals of series, snapshots and checkpoints
void read_output(TomlTable& root, Scene& s) {
  TomlTable out = root.table("output");
  s.output.snapshot_interval = out.number("snapshot_interval", s.output.snapshot_interval, Range::non_negative());
  s.output.series_interval = out.number("series_interval", s.output.series_interval, Range::positive());
  s.output.checkpoint_interval =
      out.number("checkpoint_interval", s.output.checkpoint_interval, Range::non_negative());
  s.output.checkpoint_at_settle =
      out.boolean("checkpoint_at_settle", s.output.checkpoint_at_settle);
  out.finish();
}

// The tables a scene file may have at its top level. Only the message of a
// scene that already failed uses it (see read_setup), so a table missing
// here can never refuse a valid scene.
constexpr std::string_view kSceneTables[] = {
    "bulk",  "contact",  "domain",     "effects",        "feeder",    "fill",     "gravity",
    "initial_overlap", "materials", "measure", "neighbours", "outlets", "output",
    "particle_types", "particles", "run", "scene", "settle", "time_step", "walls"};

// A velocity field too fine for the domain => refused at its cell's line,
// before a run makes its output folder (the domain is known only now:
// a feeder sets it)
void check_velocity_field(TomlTable& root, const SceneSetup& setup) {
  if (!setup.measure.velocity_field.enabled) return;
  const double cell = setup.measure.velocity_field.cell;
  const double count = velocity_cells_along(setup.scene.domain, cell).prod();
  if (count <= kMaxVelocityCells) return;
  const Vec3 size = setup.scene.domain.size();
  char why[320];
  std::snprintf(why, sizeof why,
                "%g m makes %g cells over the domain (%g x %g x %g m), more than %g; "
                "expected a larger cell",
                cell, count, size.x(), size.y(), size.z(), kMaxVelocityCells);
  root.table("measure").table("velocity_field").fail("cell", why);
}

// The scene file's tables in order, each by its stage; the feeder after the
// walls, so that its bodies follow theirs.
SceneSetup read_tables(TomlTable& root, const std::string& file) {
  SceneSetup setup;
  Scene& s = setup.scene;
  const std::string folder = std::filesystem::path(file).parent_path().string();

  read_identity(root, s);
  read_world(root, s);
  const std::vector<std::string> material_names = read_materials(root, s);
  read_contacts(root, material_names, s);
  const std::vector<std::string> type_names = read_particle_types(root, material_names, s);
  const WallShapeContext wall_context = read_neighbours(root, folder, s);
  read_walls(root, material_names, wall_context, s);
  if (root.has("feeder")) {
    TomlTable feeder = root.table("feeder");
    const FeederSpec spec = read_feeder_spec(feeder, s, folder);
    try {
      setup.feeder = build_feeder(spec, {wall_context.required_reach, wall_context.cache_dir}, s);
    } catch (const FeederKeyError& e) {
      if (feeder.has(e.key())) feeder.fail(e.key(), e.reason());  // the file, the key's line
      throw Error(file + ": " + e.what());
    }
  }
  read_fills_and_outlets(root, type_names, s);
  read_explicit_particles(root, type_names, folder, s);
  read_time_and_phases(root, s);
  if (root.has("measure")) {
    TomlTable measure = root.table("measure");
    ScrewExtent screw;
    if (setup.feeder.present)
      screw = {true, setup.feeder.design.start, setup.feeder.design.end()};
    setup.measure = read_measure_spec(measure, screw);
  }
  if (root.has("bulk")) {
    TomlTable bulk = root.table("bulk");
    setup.bulk = read_bulk_spec(bulk);
    if (setup.bulk.test == BulkSpec::Test::strength) {
      const auto& bodies = s.bodies;
      for (std::size_t b = 0; b < bodies.size(); ++b)
        if (bodies[b].name == setup.bulk.piston) setup.bulk.piston_body = static_cast<int>(b);
      if (setup.bulk.piston_body < 0 ||
          bodies[setup.bulk.piston_body].motion.kind != Motion::Kind::translation)
        bulk.fail("piston", "expected the name of a wall with motion type = \"translation\", got \"" +
                                setup.bulk.piston + "\"");
    }
  }
  read_output(root, s);

  root.finish();
  try {
    finalize_scene(s);
  } catch (const Error& e) {
    throw Error(file + ": " + e.what());
  }
  check_output_intervals(root, s);
  check_velocity_field(root, setup);
  return setup;
}

// read_tables, with a misspelt table named first: a reader that fails for
// want of a table ([[xmaterials]]: "no material named ...") would
// otherwise hide the misspelling, which root.finish() finds only at the end.
SceneSetup read_setup(toml::table& root_table, const std::string& file) {
  TomlTable root(root_table, file, "");
  try {
    return read_tables(root, file);
  } catch (const Error& e) {
    for (auto&& [key, value] : root_table) {
      const std::string_view k = key.str();
      if (std::find(std::begin(kSceneTables), std::end(kSceneTables), k) != std::end(kSceneTables))
        continue;
      std::string known;
      for (std::string_view t : kSceneTables) known += " " + std::string(t);
      root.fail(k, "unknown table or key at the top level; expected one of:" + known +
                       " (reading on, the scene failed with: " + e.what() + ")");
    }
    throw;
  }
}

}  // namespace

SceneSetup read_setup_text(std::string_view text, const std::string& file) {
  toml::table table = parse_toml(text, file);
  SceneSetup setup = read_setup(table, file);
  setup.scene.source_file = file;
  setup.scene.source_text = std::string(text);
  setup.scene.resolved_text = to_toml_text(table);
  return setup;
}

SceneSetup read_setup_file(const std::string& path) {
  return read_setup_text(read_text_file(path, "a scene file"), path);
}

Scene read_scene_text(std::string_view text, const std::string& file) {
  return read_setup_text(text, file).scene;
}

Scene read_scene_file(const std::string& path) { return read_setup_file(path).scene; }

}  // namespace screwdem
