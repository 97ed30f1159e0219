#include "io/checkpoint.h"

#include <charconv>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <new>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dem/simulation.h"
#include "io/hdf5_file.h"
#include "io/toml_reader.h"

namespace screwdem {
namespace {

constexpr const char* kFormat = "screwdem checkpoint";
// version 2 added the checksums; version 1 files are read unverified
constexpr const char* kVersion = "2";
constexpr const char* kUnverifiedVersion = "1";

// ---- hashes of the scene text

std::string fnv1a_hex(std::string_view text) {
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

// ---- checksums: FNV-1a 64 of a dataset's values as stored (native byte
// order, rows one after another), kept as the dataset's attribute "checksum"

std::string digest(const void* data, std::size_t bytes) {
  return fnv1a_hex(std::string_view(static_cast<const char*>(data), bytes));
}

// the root attributes, in one text: a flipped byte in the scene hash would
// otherwise read as a checkpoint of another scene
std::string attributes_text(const std::vector<std::string>& values) {
  std::string all;
  for (const std::string& v : values) all += v + '\0';
  return all;
}

constexpr const char* kRootAttributes[] = {"format",    "version",  "kind",   "scene_name",
                                           "scene_hash", "bed_hash", "threads"};

void put_checksum(std::int64_t g, const std::string& name, const void* data, std::size_t bytes) {
  h5::Handle set = h5::open_dataset(g, name);
  h5::write_attribute(set.id(), "checksum", digest(data, bytes));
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
  put_checksum(g, name, v.data(), v.size() * sizeof(T));
}

template <class T>
void put1(std::int64_t g, const std::string& name, T value) {
  put(g, name, std::vector<T>{value});
}

void put_text(std::int64_t g, const std::string& name, const std::string& text) {
  h5::write_string(g, name, text);
  put_checksum(g, name, text.data(), text.size());
}

// What a dataset's row count must be, from another dataset read before it:
// checked before the values are allocated and read.
struct Rows {
  std::size_t count = 0;
  std::string because;  // "(the rows of /particles/id)", for the message
};

// Reads the datasets of one checkpoint, each checked against its checksum
// (format version 2 on) and its rows against what the others say.
class Reader {
 public:
  Reader(std::int64_t root, bool verify) : root_(root), verify_(verify) {}

  template <class T>
  std::vector<T> get(const std::string& name, const std::optional<Rows>& rows = std::nullopt) {
    if (rows) {
      const std::vector<std::size_t> dims = h5::shape(root_, name);
      const std::size_t have = dims.empty() ? 1 : dims[0];
      if (have != rows->count)
        throw Error("dataset " + name + " has " + std::to_string(have) + " rows, expected " +
                    std::to_string(rows->count) + " " + rows->because);
    }
    std::vector<T> v;
    if constexpr (std::is_same_v<T, Vec3>) {
      std::vector<std::size_t> shape;
      const std::vector<double> d = h5::read_doubles(root_, name, &shape);
      const bool empty = !shape.empty() && shape[0] == 0;
      if (!empty && (shape.size() != 2 || shape[1] != 3))
        throw Error("dataset " + name + " is not [rows, 3]");
      v.resize(d.size() / 3);
      for (std::size_t k = 0; k < v.size(); ++k) v[k] = Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
    } else if constexpr (std::is_same_v<T, double>) {
      v = h5::read_doubles(root_, name);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      v = h5::read_u64(root_, name);
    } else if constexpr (std::is_same_v<T, std::int32_t>) {
      v = h5::read_i32(root_, name);
    } else {
      v = h5::read_u32(root_, name);
    }
    verify(name, v.data(), v.size() * sizeof(T));
    return v;
  }

  template <class T>
  T get1(const std::string& name) {
    const std::vector<T> v = get<T>(name);
    if (v.size() != 1) throw Error("dataset " + name + " should hold one value");
    return v[0];
  }

  std::string text(const std::string& name) {
    const std::string t = h5::read_string(root_, name);
    verify(name, t.data(), t.size());
    return t;
  }

  // the root attributes against their checksum
  void verify_attributes(const std::vector<std::string>& values) {
    if (!verify_) return;
    const std::string stored = h5::read_attribute(root_, "attributes_checksum");
    const std::string all = attributes_text(values);
    const std::string computed = digest(all.data(), all.size());
    if (stored != computed)
      throw Error("the root attributes (format, kind, scene name and hashes, threads) do not match "
                  "their checksum (stored " + stored + ", computed " + computed +
                  "): the file is corrupted" + kCorruptAdvice);
  }

  static constexpr const char* kCorruptAdvice =
      "; resume from an earlier copy, or run afresh without --resume";

 private:
  void verify(const std::string& name, const void* data, std::size_t bytes) {
    if (!verify_) return;
    std::string stored;
    {
      h5::Handle set = h5::open_dataset(root_, name);
      try {
        stored = h5::read_attribute(set.id(), "checksum");
      } catch (const Error&) {
        throw Error("dataset " + name + " has no checksum: the file is damaged");
      }
    }
    const std::string computed = digest(data, bytes);
    if (stored != computed)
      throw Error("dataset " + name + ": its values do not match their checksum (stored " + stored +
                  ", computed " + computed + "): the file is corrupted" + kCorruptAdvice);
  }

  std::int64_t root_;
  bool verify_;
};

void write_all(const std::string& path, const Scene& scene, const State& s, const JobCounters& job,
               int threads, const std::string& kind) {
  h5::Handle f = h5::create_file(path);
  const auto root = f.id();
  const std::vector<std::string> attributes = {kFormat,          kVersion,        kind,
                                               scene.name,       scene_hash(scene), bed_hash(scene),
                                               std::to_string(threads)};
  for (std::size_t k = 0; k < attributes.size(); ++k)
    h5::write_attribute(root, kRootAttributes[k], attributes[k]);
  const std::string all = attributes_text(attributes);
  h5::write_attribute(root, "attributes_checksum", digest(all.data(), all.size()));
  {
    h5::Handle g = h5::create_group(root, "scene");
    put_text(g.id(), "resolved", scene.resolved_text);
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
    put_text(id, "rng", rng.str());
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
    put_checksum(g.id(), "rotation", rotation.data(), rotation.size() * sizeof(double));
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
  h5::close_file(f);  // what HDF5 still holds is written here, and checked
}

// the root's attributes => c's kind, names, hashes, thread count and
// warning; a reader that verifies checksums when the version has them
Reader read_attributes(std::int64_t root, Checkpoint& c) {
  std::string format;
  try {
    format = h5::read_attribute(root, "format");
  } catch (const Error&) {
  }
  if (format != kFormat) throw Error("not a screwdem checkpoint");
  const std::string version = h5::read_attribute(root, "version");
  if (version != kVersion && version != kUnverifiedVersion)
    throw Error("checkpoint format version " + version + ", this screwdem reads versions " +
                kUnverifiedVersion + " and " + kVersion);
  const bool verify = version == kVersion;
  if (!verify)
    c.warning = "format version " + version +
                ", written by an older screwdem without checksums: its contents cannot be verified";
  c.kind = h5::read_attribute(root, "kind");
  c.scene_name = h5::read_attribute(root, "scene_name");
  c.scene_hash = h5::read_attribute(root, "scene_hash");
  c.bed_hash = h5::read_attribute(root, "bed_hash");
  const std::string threads = h5::read_attribute(root, "threads");
  Reader in(root, verify);
  in.verify_attributes({format, version, c.kind, c.scene_name, c.scene_hash, c.bed_hash, threads});
  // std::stoi would throw its own exception on text that is not a number
  const auto [end, ec] = std::from_chars(threads.data(), threads.data() + threads.size(), c.threads);
  if (ec != std::errc() || end != threads.data() + threads.size() || c.threads < 0)
    throw Error("attribute threads is '" + threads + "', not a thread count");
  return in;
}

// /state => s's clock, counters, phase and random stream
void read_counters(Reader& in, State& s) {
  s.time = in.get1<double>("/state/time");
  s.phase_start = in.get1<double>("/state/phase_start");
  s.max_displacement2 = in.get1<double>("/state/max_displacement2");
  s.step = in.get1<std::uint64_t>("/state/step");
  s.next_id = in.get1<std::uint64_t>("/state/next_id");
  s.rebuilds = in.get1<std::uint64_t>("/state/rebuilds");
  const std::uint64_t phase = in.get1<std::uint64_t>("/state/phase");
  if (phase > static_cast<std::uint64_t>(Phase::done))
    throw Error("unknown phase " + std::to_string(phase));
  s.phase = static_cast<Phase>(phase);
  s.detached = in.get1<std::uint64_t>("/state/detached") != 0;
  s.rebuild_needed = in.get1<std::uint64_t>("/state/rebuild_needed") != 0;
  std::istringstream rng(in.text("/state/rng"));
  rng >> s.rng;
  if (!rng) throw Error("the random stream state is unreadable");
}

// A field of the state that a run writes finite and a step would stop on:
// refused at the read, naming the dataset and row, not at the first step
// (or never, by a reader that only inspects the state).
template <class T>
void require_finite(const std::string& dataset, const std::vector<T>& v) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    bool finite = true;
    if constexpr (std::is_same_v<T, Vec3>)
      finite = v[k].allFinite();
    else if constexpr (std::is_same_v<T, double>)
      finite = std::isfinite(v[k]);
    if (!finite) {
      std::ostringstream value;
      if constexpr (std::is_same_v<T, Vec3>)
        value << v[k].x() << ", " << v[k].y() << ", " << v[k].z();
      else
        value << v[k];
      throw Error("dataset " + dataset + " row " + std::to_string(k) + " is not finite (" +
                  value.str() + "): a damaged checkpoint");
    }
  }
}

// /particles => s.particles, every field with the rows of the first, every
// value finite; the particle count
std::size_t read_particles(Reader& in, State& s) {
  std::optional<Rows> particles;
  for_each_field(s.particles, [&](const char* name, const char*, bool, auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    const std::string dataset = std::string("/particles/") + name;
    v = in.get<T>(dataset, particles);
    require_finite(dataset, v);
    if (!particles) particles = Rows{v.size(), "(the rows of " + dataset + ")"};
  });
  return particles ? particles->count : 0;
}

// /bodies => s's body poses, forces and torques
void read_bodies(Reader& in, State& s) {
  const std::vector<double> angle = in.get<double>("/bodies/angle");
  const Rows bodies{angle.size(), "(the rows of /bodies/angle)"};
  const std::vector<double> rotation = in.get<double>("/bodies/rotation", bodies);
  const std::vector<Vec3> omega = in.get<Vec3>("/bodies/angular_velocity", bodies);
  require_finite("/bodies/angle", angle);
  require_finite("/bodies/rotation", rotation);
  require_finite("/bodies/angular_velocity", omega);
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
  s.body_force = in.get<Vec3>("/bodies/force", bodies);
  s.body_torque = in.get<Vec3>("/bodies/torque", bodies);
}

// /contacts, n particles => s's pair and wall lists (offsets of every
// particle, then as many entries as they end at) and the carry
void read_contacts(Reader& in, std::int64_t root, std::size_t n, State& s) {
  const auto list = [&](const std::string& group, const char* entries, auto& offset, auto& index,
                        std::vector<Vec3>& history) {
    const std::string at = "/contacts/" + group + "/";
    offset = in.get<std::uint32_t>(at + "offset");
    if (!offset.empty() && offset.size() != n + 1)
      throw Error("dataset " + at + "offset has " + std::to_string(offset.size()) +
                  " rows, expected " + std::to_string(n + 1) + " (the particles and one)");
    const std::size_t count = offset.empty() ? 0 : offset.back();
    index = in.get<std::uint32_t>(at + entries,
                                  Rows{count, "(the end of " + at + "offset)"});
    const std::vector<std::size_t> dims = h5::shape(root, at + "history");
    if (!dims.empty() && dims[0] != 0 && dims[0] != count)
      throw Error("dataset " + at + "history has " + std::to_string(dims[0]) + " rows, expected 0 or " +
                  std::to_string(count) + " (the rows of " + at + entries + ")");
    history = in.get<Vec3>(at + "history");
    require_finite(at + "history", history);
  };
  list("pairs", "partner", s.pairs.offset, s.pairs.partner, s.pairs.history);
  list("walls", "part", s.walls.offset, s.walls.part, s.walls.history);
  s.carry.pair_keys = in.get<std::uint64_t>("/contacts/carry/pair_keys");
  s.carry.pair_values = in.get<Vec3>("/contacts/carry/pair_values",
                                     Rows{s.carry.pair_keys.size(), "(the rows of pair_keys)"});
  s.carry.wall_keys = in.get<std::uint64_t>("/contacts/carry/wall_keys");
  s.carry.wall_values = in.get<Vec3>("/contacts/carry/wall_values",
                                     Rows{s.carry.wall_keys.size(), "(the rows of wall_keys)"});
}

// /fills, /ledger, /discharges => s's sources, ledger and discharge records
void read_ledger(Reader& in, State& s) {
  s.fill_inserted = in.get<std::uint64_t>("/fills/inserted");
  s.fill_next_batch =
      in.get<double>("/fills/next_batch", Rows{s.fill_inserted.size(), "(the rows of /fills/inserted)"});
  s.ledger.inserted = in.get1<std::uint64_t>("/ledger/inserted");
  s.ledger.discharged = in.get1<std::uint64_t>("/ledger/discharged");
  s.ledger.lost = in.get1<std::uint64_t>("/ledger/lost");
  const auto id = in.get<std::uint64_t>("/discharges/id");
  const Rows records{id.size(), "(the rows of /discharges/id)"};
  const auto time = in.get<double>("/discharges/time", records);
  const auto outlet = in.get<std::int32_t>("/discharges/outlet", records);
  const auto mass = in.get<double>("/discharges/mass", records);
  for (std::size_t k = 0; k < id.size(); ++k)
    s.discharges.push_back({id[k], time[k], outlet[k], mass[k]});
}

// the file => its checkpoint, each group read in the order written
Checkpoint read_all(const std::string& path) {
  Checkpoint c;
  h5::Handle f = h5::open_file(path);
  const auto root = f.id();
  Reader in = read_attributes(root, c);
  c.resolved_text = in.text("/scene/resolved");
  read_counters(in, c.state);
  const std::size_t n = read_particles(in, c.state);
  read_bodies(in, c.state);
  read_contacts(in, root, n, c.state);
  read_ledger(in, c.state);
  c.job.settle_time = in.get1<double>("/job/settle_time");
  c.job.run_start = in.get1<double>("/job/run_start");
  c.job.wall_time = in.get1<double>("/job/wall_time");
  c.job.particle_steps = in.get1<std::uint64_t>("/job/particle_steps");
  return c;
}

// `message` without a leading "path: ", which the caller's message already names
std::string without_path(const std::string& message, const std::string& path) {
  const std::string prefix = path + ": ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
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
  // lists saved verbatim must describe the particles saved with them; they
  // do between steps, not between a removal and the rebuild that follows it
  if (!state.list_slot.empty())
    throw Error(path + ": cannot write a checkpoint between a removal or insertion and the "
                       "neighbour rebuild (the contact lists are renumbered at the rebuild)");
  const std::string tmp = path + ".tmp";
  try {
    write_all(tmp, scene, state, job, threads, kind);  // written, flushed and closed here
    sync_and_rename(tmp, path);
  } catch (const Error& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw Error(path + ": cannot write the checkpoint (the previous one, if any, is kept whole): " +
                without_path(e.what(), path));
  }
}

Checkpoint read_checkpoint(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error(path +
                ": no checkpoint there (a run writes one every [output] checkpoint_interval and "
                "when Ctrl-C or SIGTERM stops it)");
  if (fs::is_directory(status)) throw Error(path + ": is a folder, expected a checkpoint file");
  Checkpoint c;
  try {
    c = read_all(path);
  } catch (const Error& e) {
    throw Error(path + ": cannot read the checkpoint: " + without_path(e.what(), path));
  } catch (const std::bad_alloc&) {
    throw Error(path + ": cannot read the checkpoint: out of memory");
  }
  if (!c.warning.empty()) std::fprintf(stderr, "note: %s: %s\n", path.c_str(), c.warning.c_str());
  return c;
}

namespace {
// every refusal names the checkpoint
void check_fits(const Checkpoint& c, const Scene& scene, const std::string& path) {
  if (const std::string why = saved_state_problem(scene, c.state); !why.empty())
    throw Error(path + ": the saved state does not fit scene '" + scene.name + "': " + why +
                " (a damaged checkpoint, or one of another build of the scene)");
}
}  // namespace

void check_same_scene(const Checkpoint& c, const Scene& scene, const std::string& path) {
  if (c.scene_hash == scene_hash(scene)) return check_fits(c, scene, path);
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
    s.poses[b] = m.kind == Motion::Kind::translation
                     ? BodyPose{}  // before the run phase: where the scene puts it
                     : BodyPose::of(m, s.poses[b].angle, s.phase == Phase::run ? m.speed : 0.0);
  }
  check_fits(c, scene, path);
}

}  // namespace screwdem
