#include "io/checkpoint.h"

#include <charconv>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <type_traits>

#include "core/error.h"
#include "io/hdf5_file.h"
#include "io/toml_reader.h"

namespace screwdem {
namespace {

constexpr const char* kFormat = "screwdem checkpoint";
constexpr const char* kVersion = "1";

// ---- hashes of the scene text

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

// the resolved text without what may differ between the runs compared
std::string normalised(const std::string& resolved, bool bed) {
  toml::table t = parse_toml(resolved, "<resolved scene>");
  auto erase = [&](const char* table, const char* key) {
    if (toml::table* sub = t[table].as_table()) sub->erase(key);
  };
  erase("scene", "threads");
  erase("scene", "thread_balance");  // how the threads split the work, not what they compute
  erase("neighbours", "wall_free_travel");  // exact: the same state with it on or off
  erase("output", "checkpoint_interval");
  erase("output", "checkpoint_at_settle");
  if (bed) {
    erase("scene", "name");
    erase("feeder", "rpm");
    erase("feeder", "sense");
    erase("run", "duration");
    t.erase("output");
    t.erase("measure");
    if (toml::array* walls = t["walls"].as_array())
      for (toml::node& w : *walls)
        if (toml::table* wt = w.as_table())
          if (toml::table* motion = (*wt)["motion"].as_table()) motion->erase("rpm");
  }
  return to_toml_text(t);
}

// the first line where two texts differ, for the message
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(sa, la)),
               gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga) la = "(end)";
    if (!gb) lb = "(end)";
    if (la != lb)
      return "line " + std::to_string(line) + " of the resolved scene is '" + lb + "' here, '" +
             la + "' in the checkpoint";
  }
}

// ---- typed arrays

template <class T>
constexpr h5::Type h5_type() {
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, Vec3>)
    return h5::Type::f64;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return h5::Type::u64;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return h5::Type::i32;
  else
    return h5::Type::u32;
}

template <class T>
void put(std::int64_t g, const std::string& name, const std::vector<T>& v) {
  static_assert(!std::is_same_v<T, Vec3> || sizeof(Vec3) == 3 * sizeof(double));
  h5::write_array(g, name, h5_type<T>(), std::is_same_v<T, Vec3> ? 3 : 1, v.data(), v.size());
}

template <class T>
void put1(std::int64_t g, const std::string& name, T value) {
  put(g, name, std::vector<T>{value});
}

template <class T>
std::vector<T> get(std::int64_t g, const std::string& name) {
  if constexpr (std::is_same_v<T, Vec3>) {
    std::vector<std::size_t> shape;
    const std::vector<double> d = h5::read_doubles(g, name, &shape);
    const bool empty = !shape.empty() && shape[0] == 0;
    if (!empty && (shape.size() != 2 || shape[1] != 3))
      throw Error("dataset " + name + " is not [rows, 3]");
    std::vector<Vec3> v(d.size() / 3);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
    return v;
  } else if constexpr (std::is_same_v<T, double>) {
    return h5::read_doubles(g, name);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return h5::read_u64(g, name);
  } else if constexpr (std::is_same_v<T, std::int32_t>) {
    return h5::read_i32(g, name);
  } else {
    return h5::read_u32(g, name);
  }
}

template <class T>
T get1(std::int64_t g, const std::string& name) {
  const std::vector<T> v = get<T>(g, name);
  if (v.size() != 1) throw Error("dataset " + name + " should hold one value");
  return v[0];
}

// make a file's data reach the disk
void sync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw Error(path + ": cannot open to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw Error(path + ": fsync failed");
}

void write_all(const std::string& path, const Scene& scene, const State& s, const JobCounters& job,
               int threads, const std::string& kind) {
  h5::Handle f = h5::create_file(path);
  const auto root = f.id();
  h5::write_attribute(root, "format", kFormat);
  h5::write_attribute(root, "version", kVersion);
  h5::write_attribute(root, "kind", kind);
  h5::write_attribute(root, "scene_name", scene.name);
  h5::write_attribute(root, "scene_hash", scene_hash(scene));
  h5::write_attribute(root, "bed_hash", bed_hash(scene));
  h5::write_attribute(root, "threads", std::to_string(threads));
  {
    h5::Handle g = h5::create_group(root, "scene");
    h5::write_string(g.id(), "resolved", scene.resolved_text);
  }

  // scalars of the state, and the random stream
  {
    h5::Handle g = h5::create_group(root, "state");
    const auto id = g.id();
    put1(id, "time", s.time);
    put1(id, "phase_start", s.phase_start);
    put1(id, "max_displacement2", s.max_displacement2);
    put1<std::uint64_t>(id, "step", s.step);
    put1<std::uint64_t>(id, "next_id", s.next_id);
    put1<std::uint64_t>(id, "rebuilds", s.rebuilds);
    put1<std::uint64_t>(id, "phase", static_cast<std::uint64_t>(s.phase));
    put1<std::uint64_t>(id, "detached", s.detached);
    put1<std::uint64_t>(id, "rebuild_needed", s.rebuild_needed);
    std::ostringstream rng;
    rng << s.rng;
    h5::write_string(id, "rng", rng.str());
  }

  // every particle field, from the one table
  {
    h5::Handle g = h5::create_group(root, "particles");
    for_each_field(s.particles, [&](const char* name, const char* unit, bool, const auto& v) {
      put(g.id(), name, v);
      (void)unit;
    });
  }

  // body poses and loads
  {
    h5::Handle g = h5::create_group(root, "bodies");
    std::vector<double> angle, rotation;
    std::vector<Vec3> omega;
    for (const BodyPose& p : s.poses) {
      angle.push_back(p.angle);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) rotation.push_back(p.rotation(r, c));
      omega.push_back(p.angular_velocity);
    }
    put(g.id(), "angle", angle);
    h5::write_array(g.id(), "rotation", h5::Type::f64, 9, rotation.data(), s.poses.size());
    put(g.id(), "angular_velocity", omega);
    put(g.id(), "force", s.body_force);
    put(g.id(), "torque", s.body_torque);
  }

  // contact lists verbatim, and the carry
  {
    h5::Handle g = h5::create_group(root, "contacts");
    h5::Handle pg = h5::create_group(g.id(), "pairs");
    put(pg.id(), "offset", s.pairs.offset);
    put(pg.id(), "partner", s.pairs.partner);
    put(pg.id(), "history", s.pairs.history);
    h5::Handle wg = h5::create_group(g.id(), "walls");
    put(wg.id(), "offset", s.walls.offset);
    put(wg.id(), "part", s.walls.part);
    put(wg.id(), "history", s.walls.history);
    h5::Handle cg = h5::create_group(g.id(), "carry");
    put(cg.id(), "pair_keys", s.carry.pair_keys);
    put(cg.id(), "pair_values", s.carry.pair_values);
    put(cg.id(), "wall_keys", s.carry.wall_keys);
    put(cg.id(), "wall_values", s.carry.wall_values);
  }

  // sources, sinks and the ledger
  {
    h5::Handle g = h5::create_group(root, "fills");
    put(g.id(), "inserted", s.fill_inserted);
    put(g.id(), "next_batch", s.fill_next_batch);
  }
  {
    h5::Handle g = h5::create_group(root, "ledger");
    put1<std::uint64_t>(g.id(), "inserted", s.ledger.inserted);
    put1<std::uint64_t>(g.id(), "discharged", s.ledger.discharged);
    put1<std::uint64_t>(g.id(), "lost", s.ledger.lost);
  }
  {
    h5::Handle g = h5::create_group(root, "discharges");
    std::vector<std::uint64_t> id;
    std::vector<double> time, mass;
    std::vector<std::int32_t> outlet;
    for (const DischargeRecord& d : s.discharges) {
      id.push_back(d.id);
      time.push_back(d.time);
      outlet.push_back(d.outlet);
      mass.push_back(d.mass);
    }
    put(g.id(), "id", id);
    put(g.id(), "time", time);
    put(g.id(), "outlet", outlet);
    put(g.id(), "mass", mass);
  }

  // the job's counters
  {
    h5::Handle g = h5::create_group(root, "job");
    put1(g.id(), "settle_time", job.settle_time);
    put1(g.id(), "run_start", job.run_start);
    put1(g.id(), "wall_time", job.wall_time);
    put1<std::uint64_t>(g.id(), "particle_steps", job.particle_steps);
  }
  h5::flush(root);
}

Checkpoint read_all(const std::string& path) {
  Checkpoint c;
  h5::Handle f = h5::open_file(path);
  const auto root = f.id();
  std::string format;
  try {
    format = h5::read_attribute(root, "format");
  } catch (const Error&) {
  }
  if (format != kFormat) throw Error("not a screwdem checkpoint");
  if (const std::string v = h5::read_attribute(root, "version"); v != kVersion)
    throw Error("checkpoint format version " + v + ", this screwdem reads version " + kVersion);
  c.kind = h5::read_attribute(root, "kind");
  c.scene_name = h5::read_attribute(root, "scene_name");
  c.scene_hash = h5::read_attribute(root, "scene_hash");
  c.bed_hash = h5::read_attribute(root, "bed_hash");
  {
    // std::stoi would throw its own exception on text that is not a number
    const std::string text = h5::read_attribute(root, "threads");
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), c.threads);
    if (ec != std::errc() || end != text.data() + text.size() || c.threads < 0)
      throw Error("attribute threads is '" + text + "', not a thread count");
  }
  c.resolved_text = h5::read_string(root, "/scene/resolved");

  State& s = c.state;
  s.time = get1<double>(root, "/state/time");
  s.phase_start = get1<double>(root, "/state/phase_start");
  s.max_displacement2 = get1<double>(root, "/state/max_displacement2");
  s.step = get1<std::uint64_t>(root, "/state/step");
  s.next_id = get1<std::uint64_t>(root, "/state/next_id");
  s.rebuilds = get1<std::uint64_t>(root, "/state/rebuilds");
  const std::uint64_t phase = get1<std::uint64_t>(root, "/state/phase");
  if (phase > static_cast<std::uint64_t>(Phase::done))
    throw Error("unknown phase " + std::to_string(phase));
  s.phase = static_cast<Phase>(phase);
  s.detached = get1<std::uint64_t>(root, "/state/detached") != 0;
  s.rebuild_needed = get1<std::uint64_t>(root, "/state/rebuild_needed") != 0;
  {
    std::istringstream rng(h5::read_string(root, "/state/rng"));
    rng >> s.rng;
    if (!rng) throw Error("the random stream state is unreadable");
  }

  std::size_t n = 0;
  bool first = true;
  for_each_field(s.particles, [&](const char* name, const char*, bool, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    v = get<T>(root, std::string("/particles/") + name);
    if (first) n = v.size();
    first = false;
    if (v.size() != n)
      throw Error(std::string("particle field ") + name + " has a different length");
  });

  {
    const std::vector<double> angle = get<double>(root, "/bodies/angle");
    std::vector<std::size_t> shape;
    const std::vector<double> rotation = h5::read_doubles(root, "/bodies/rotation", &shape);
    const std::vector<Vec3> omega = get<Vec3>(root, "/bodies/angular_velocity");
    if (rotation.size() != 9 * angle.size() || omega.size() != angle.size())
      throw Error("the body poses are incomplete");
    for (std::size_t b = 0; b < angle.size(); ++b) {
      BodyPose p;
      p.angle = angle[b];
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col) p.rotation(r, col) = rotation[9 * b + 3 * r + col];
      p.angular_velocity = omega[b];
      s.poses.push_back(p);
    }
    s.body_force = get<Vec3>(root, "/bodies/force");
    s.body_torque = get<Vec3>(root, "/bodies/torque");
  }

  s.pairs.offset = get<std::uint32_t>(root, "/contacts/pairs/offset");
  s.pairs.partner = get<std::uint32_t>(root, "/contacts/pairs/partner");
  s.pairs.history = get<Vec3>(root, "/contacts/pairs/history");
  s.walls.offset = get<std::uint32_t>(root, "/contacts/walls/offset");
  s.walls.part = get<std::uint32_t>(root, "/contacts/walls/part");
  s.walls.history = get<Vec3>(root, "/contacts/walls/history");
  s.carry.pair_keys = get<std::uint64_t>(root, "/contacts/carry/pair_keys");
  s.carry.pair_values = get<Vec3>(root, "/contacts/carry/pair_values");
  s.carry.wall_keys = get<std::uint64_t>(root, "/contacts/carry/wall_keys");
  s.carry.wall_values = get<Vec3>(root, "/contacts/carry/wall_values");
  if (s.carry.pair_keys.size() != s.carry.pair_values.size() ||
      s.carry.wall_keys.size() != s.carry.wall_values.size())
    throw Error("the tangential history carry is incomplete");

  s.fill_inserted = get<std::uint64_t>(root, "/fills/inserted");
  s.fill_next_batch = get<double>(root, "/fills/next_batch");
  s.ledger.inserted = get1<std::uint64_t>(root, "/ledger/inserted");
  s.ledger.discharged = get1<std::uint64_t>(root, "/ledger/discharged");
  s.ledger.lost = get1<std::uint64_t>(root, "/ledger/lost");
  {
    const auto id = get<std::uint64_t>(root, "/discharges/id");
    const auto time = get<double>(root, "/discharges/time");
    const auto outlet = get<std::int32_t>(root, "/discharges/outlet");
    const auto mass = get<double>(root, "/discharges/mass");
    if (time.size() != id.size() || outlet.size() != id.size() || mass.size() != id.size())
      throw Error("the discharge records are incomplete");
    for (std::size_t k = 0; k < id.size(); ++k)
      s.discharges.push_back({id[k], time[k], outlet[k], mass[k]});
  }

  c.job.settle_time = get1<double>(root, "/job/settle_time");
  c.job.run_start = get1<double>(root, "/job/run_start");
  c.job.wall_time = get1<double>(root, "/job/wall_time");
  c.job.particle_steps = get1<std::uint64_t>(root, "/job/particle_steps");
  return c;
}

}  // namespace

std::string scene_hash(const Scene& scene) {
  return fnv1a_hex(normalised(scene.resolved_text, false));
}
std::string bed_hash(const Scene& scene) {
  return fnv1a_hex(normalised(scene.resolved_text, true));
}

void write_checkpoint(const std::string& path, const Scene& scene, const State& state,
                      const JobCounters& job, int threads, const std::string& kind) {
  namespace fs = std::filesystem;
  // lists saved verbatim must describe the particles saved with them; they
  // do between steps, not between a removal and the rebuild that follows it
  if (!state.list_slot.empty())
    throw Error(path + ": cannot write a checkpoint between a removal or insertion and the "
                       "neighbour rebuild (the contact lists are renumbered at the rebuild)");
  const std::string tmp = path + ".tmp";
  try {
    write_all(tmp, scene, state, job, threads, kind);  // the file is closed here
    sync_path(tmp);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw Error("cannot rename " + tmp + " to it: " + ec.message());
    // the rename itself reaches the disk with its folder
    const fs::path folder = fs::path(path).parent_path();
    sync_path(folder.empty() ? std::string(".") : folder.string());
  } catch (const Error& e) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(path + ": cannot write the checkpoint: " + e.what());
  }
}

Checkpoint read_checkpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path +
                ": no checkpoint there (a run writes one every [output] checkpoint_interval and "
                "when Ctrl-C or SIGTERM stops it)");
  try {
    return read_all(path);
  } catch (const Error& e) {
    throw Error(path + ": cannot read the checkpoint: " + e.what());
  }
}

void check_same_scene(const Checkpoint& c, const Scene& scene, const std::string& path) {
  if (c.scene_hash == scene_hash(scene)) return;
  const std::string why =
      first_difference(normalised(c.resolved_text, false), normalised(scene.resolved_text, false));
  throw Error(path + ": written by a run of another scene ('" + c.scene_name + "', hash " +
              c.scene_hash + "; this scene '" + scene.name + "' has hash " + scene_hash(scene) +
              ")" + (why.empty() ? "" : ": " + why) +
              "; resume with the scene the run started with, or run afresh without --resume");
}

void adopt_bed(Checkpoint& c, const Scene& scene, const std::string& path) {
  if (c.bed_hash != bed_hash(scene)) {
    const std::string why =
        first_difference(normalised(c.resolved_text, true), normalised(scene.resolved_text, true));
    throw Error(path + ": the bed of scene '" + c.scene_name +
                "' differs from this scene's in more than speeds, durations and output" +
                (why.empty() ? "" : ": " + why));
  }
  State& s = c.state;
  const bool turned =
      s.phase == Phase::done || (s.phase == Phase::run && s.time > s.phase_start + 0.5 * scene.dt);
  if (turned)
    throw Error(path + ": taken at t = " + std::to_string(s.time) +
                " s, after the bodies started moving at t = " + std::to_string(s.phase_start) +
                " s; --from needs a checkpoint from before (settled.h5, written with [output] "
                "checkpoint_at_settle = true)");
  if (s.poses.size() != scene.bodies.size())
    throw Error(path + ": the number of bodies differs from the scene's");
  // the poses this scene's bodies would have now: speeds are the new scene's
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const Motion& m = scene.bodies[b].motion;
    s.poses[b] = BodyPose::of(m, s.poses[b].angle, s.phase == Phase::run ? m.speed : 0.0);
  }
}

}  // namespace screwdem
