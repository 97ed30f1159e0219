// Fuzz target: the checkpoint reader, and the fit check a resume does next
// (Simulation's constructor from a saved State).
//
// The input is not an HDF5 file but a list of edits to a valid checkpoint
// of a small bed (30 particles in a box, friction on, so contact lists and
// histories are filled): each edit removes an attribute or dataset, or
// replaces it with text, with an array of another type, rank or shape, with
// an array whose shape is huge but whose storage is not, or overwrites one
// element's bytes. The edits are made through the HDF5 library, so every
// file is well-formed HDF5 and the fuzzer's effort goes to what screwdem
// reads from it, not to HDF5's own parser (whose robustness against
// malformed files is its own; checkpoints carry a checksum against those).
#include <hdf5.h>

#include <bit>
#include <fstream>
#include <iterator>
#include <vector>

#include "dem/simulation.h"
#include "fuzz_entry.h"
#include "io/checkpoint.h"
#include "io/hdf5_file.h"
#include "io/scene_file.h"

namespace screwdem::fuzz {
namespace {

constexpr const char* kScene = R"(
[scene]
name = "fuzz"
threads = 1
[effects]
gravity = true
damping = true
tangential_friction = true
rolling_friction = true
cohesion = true
[[materials]]
name = "glass"
youngs_modulus = 1e8
poisson_ratio = 0.3
density = 2500
[[particle_types]]
name = "p"
material = "glass"
diameter = 0.004
[domain]
min = [-0.01, -0.01, -0.01]
max = [0.03, 0.03, 0.04]
[[walls]]
name = "bin"
material = "glass"
shape = "box"
min = [0, 0, 0]
max = [0.02, 0.02, 0.03]
[[fill]]
type = "p"
region = { min = [0.001, 0.001, 0.001], max = [0.019, 0.019, 0.029] }
count = 30
[settle]
enabled = false
[run]
duration = 0.01
)";

const char* const kAttributes[] = {"format",    "version",  "kind",   "scene_name",
                                   "scene_hash", "bed_hash", "threads"};

// the bed, its checkpoint's bytes and the datasets in it
struct Baseline {
  Scene scene;
  std::string bytes;
  std::vector<std::string> datasets;
};

herr_t collect_dataset(hid_t group, const char* name, const H5L_info_t*, void* out) {
  const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
  if (set >= 0) {
    static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
    H5Dclose(set);
  }
  return 0;
}

const Baseline& baseline() {
  static const Baseline b = [] {
    Baseline out;
    out.scene = read_scene_text(kScene, scratch_dir() + "/fuzz.toml");
    Simulation sim(out.scene, 1);
    for (int k = 0; k < 200; ++k) sim.step();  // falling onto the floor: contacts, histories
    const std::string path = scratch_dir() + "/baseline.h5";
    write_checkpoint(path, out.scene, sim.state(), JobCounters{}, 1, "periodic");
    std::ifstream in(path, std::ios::binary);
    out.bytes.assign(std::istreambuf_iterator<char>(in), {});
    h5::Handle f = h5::open_file(path);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    H5Lvisit(f.id(), H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &out.datasets);
    return out;
  }();
  return b;
}

// the input as a stream of numbers; zeros once it is used up
class Recipe {
 public:
  Recipe(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool more() const { return at_ < size_; }
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  std::uint64_t number(int bytes) {
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v = v << 8 | byte();
    return v;
  }
  std::string bytes(std::size_t n) {
    std::string s;
    while (n-- > 0 && more()) s.push_back(static_cast<char>(byte()));
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

hid_t type_of(std::uint8_t code) {
  switch (code % 5) {
    case 0: return H5T_NATIVE_DOUBLE;
    case 1: return H5T_NATIVE_UINT64;
    case 2: return H5T_NATIVE_UINT32;
    case 3: return H5T_NATIVE_INT32;
    default: return H5T_NATIVE_INT8;
  }
}

// a new object `path` replaces the old (missing parents are no matter:
// the edit then simply fails and the file keeps what it had)
void unlink(hid_t file, const std::string& path) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, path.c_str(), H5P_DEFAULT);
}

void write_text(hid_t file, const std::string& path, const std::string& text) {
  unlink(file, path);
  const std::size_t slash = path.rfind('/');
  h5::Handle group(H5Gopen2(file, slash == 0 ? "/" : path.substr(0, slash).c_str(), H5P_DEFAULT));
  if (group.valid()) h5::write_string(group.id(), path.substr(slash + 1), text);
}

// an array of a chosen type and shape, values from the recipe's bytes
void write_array(hid_t file, const std::string& path, Recipe& r) {
  const hid_t type = type_of(r.byte());
  const int rank = r.byte() % 4;  // 0: a scalar
  hsize_t dims[3] = {1, 1, 1};
  std::size_t n = 1;
  for (int k = 0; k < rank; ++k) n *= (dims[k] = r.byte() % 40);
  std::vector<std::uint8_t> values(n * H5Tget_size(type));
  for (std::uint8_t& v : values) v = r.byte();
  unlink(file, path);
  h5::Handle space(rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr));
  h5::Handle set(
      H5Dcreate2(file, path.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (set.valid() && n > 0)
    H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
}

// a shape of up to 2^40 rows that costs nothing on disk: chunked, nothing
// written, so every element reads as the fill value
void write_huge(hid_t file, const std::string& path, Recipe& r) {
  const hid_t type = type_of(r.byte());
  const int rank = 1 + r.byte() % 2;
  hsize_t dims[2] = {1 + r.number(5), rank == 2 ? 3u : 1u};
  hsize_t chunk[2] = {1024, dims[1]};
  unlink(file, path);
  h5::Handle space(H5Screate_simple(rank, dims, nullptr));
  h5::Handle props(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(props.id(), rank, chunk);
  h5::Handle set(
      H5Dcreate2(file, path.c_str(), type, space.id(), H5P_DEFAULT, props.id(), H5P_DEFAULT));
}

// one element's bytes overwritten, in the dataset's own type
void poke(hid_t file, const std::string& path, Recipe& r) {
  h5::Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!set.valid()) return;
  h5::Handle type(H5Dget_type(set.id()));
  h5::Handle space(H5Dget_space(set.id()));
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  const std::size_t width = H5Tget_size(type.id());
  if (n <= 0 || n > (1 << 20) || H5Tget_class(type.id()) == H5T_STRING) return;
  std::vector<std::uint8_t> values(static_cast<std::size_t>(n) * width);
  if (H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) return;
  const std::size_t at = r.number(2) % static_cast<std::size_t>(n);
  for (std::size_t k = 0; k < width; ++k) values[at * width + k] = r.byte();
  H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
}

void edit_attribute(hid_t file, const char* name, std::uint8_t op, Recipe& r) {
  if (H5Aexists(file, name) > 0) H5Adelete(file, name);
  if (op % 2 == 0) return;  // removed
  if (op % 4 == 1) {
    h5::write_attribute(file, name, r.bytes(r.byte()));
  } else {
    const double value = std::bit_cast<double>(r.number(8));
    h5::write_attribute(file, name, value);
  }
}

void apply(hid_t file, Recipe& r) {
  const Baseline& b = baseline();
  const std::size_t attributes = std::size(kAttributes);
  for (int edits = 0; r.more() && edits < 64; ++edits) {
    const std::uint8_t op = r.byte();
    const std::size_t target = r.byte() % (attributes + b.datasets.size());
    if (target < attributes) {
      edit_attribute(file, kAttributes[target], op, r);
      continue;
    }
    const std::string& path = b.datasets[target - attributes];
    switch (op % 5) {
      case 0: unlink(file, path); break;
      case 1: write_text(file, path, r.bytes(r.byte())); break;
      case 2: write_array(file, path, r); break;
      case 3: write_huge(file, path, r); break;
      default: poke(file, path, r); break;
    }
  }
}

}  // namespace

int checkpoint(const std::uint8_t* data, std::size_t size) {
  const Baseline& b = baseline();
  const std::string path = scratch_dir() + "/edited.h5";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(b.bytes.data(), static_cast<std::streamsize>(b.bytes.size()));
  }
  {
    h5::Handle file = h5::open_file_rw(path);
    Recipe recipe(data, size);
    apply(file.id(), recipe);
  }
  return expect_errors([&] {
    Checkpoint c = read_checkpoint(path);
    Simulation resumed(b.scene, std::move(c.state), 1);
  });
}

}  // namespace screwdem::fuzz
