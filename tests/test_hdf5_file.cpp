// The HDF5 layer: sizes in a file are checked before anything is allocated
// for them, and every failure names the file and, for a failed write, the
// system's reason (a full disk says "No space left on device").
#include "io/hdf5_file.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "disk_support.h"
#include "file_damage.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "hdf5_file" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// a file with one [rows, 3] dataset of doubles, "points"
void write_points(const std::string& path, std::size_t rows) {
  std::vector<double> v(3 * rows);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = 0.5 * static_cast<double>(k);
  h5::Handle f = h5::create_file(path);
  h5::write_array(f.id(), "points", h5::Type::f64, 3, v.data(), rows);
  h5::close_file(f);
}

}  // namespace

TEST_CASE("a dataset whose header claims more rows than the file holds is refused before reading",
          "[hdf5_file]") {
  const fs::path dir = fresh_dir("claims");
  const std::string path = (dir / "points.h5").string();
  write_points(path, 211);
  // the dataspace's dimensions and maximum dimensions [211, 3] in the
  // header, made [2^31, 3]
  const std::string dims = test::u64_bytes(211) + test::u64_bytes(3);
  const std::string claimed = test::u64_bytes(std::uint64_t{1} << 31) + test::u64_bytes(3);
  test::patch(path, test::find_once(path, dims + dims), claimed + claimed);
  h5::Handle f = h5::open_file(path);
  CHECK_THROWS_WITH(h5::read_doubles(f.id(), "points"),
                    Contains(path) && Contains("dataset points") && Contains("2147483648 x 3") &&
                        Contains("more than the whole file's"));
  CHECK(h5::shape(f.id(), "points") == std::vector<std::size_t>{std::size_t{1} << 31, 3});
}

TEST_CASE("a missing dataset or group or attribute is named with its file", "[hdf5_file]") {
  const fs::path dir = fresh_dir("missing");
  const std::string path = (dir / "points.h5").string();
  write_points(path, 4);
  h5::Handle f = h5::open_file(path);
  CHECK(h5::read_doubles(f.id(), "points").size() == 12);
  CHECK_THROWS_WITH(h5::read_doubles(f.id(), "/none/points"),
                    Contains(path) && Contains("no dataset /none/points"));
  CHECK_THROWS_WITH(h5::open_group(f.id(), "series"), Contains(path) && Contains("no group series"));
  CHECK_THROWS_WITH(h5::read_attribute(f.id(), "format"),
                    Contains(path) && Contains("no attribute format"));
  CHECK_THROWS_WITH(h5::open_file((dir / "none.h5").string()),
                    Contains("none.h5: cannot open as an HDF5 file"));
}

TEST_CASE("an HDF5 file on /dev/full fails naming the file and ENOSPC", "[hdf5_file]") {
  const fs::path dir = fresh_dir("dev-full");
  const fs::path path = dir / "run.h5";
  test::link_to_dev_full(path);
  CHECK_THROWS_WITH(h5::create_file(path.string()),
                    Contains(path.string()) && Contains("No space left on device"));
}

TEST_CASE("writing and flushing on a full disk fail naming the file and ENOSPC", "[hdf5_file]") {
  const fs::path dir = fresh_dir("tmpfs");
  test::SmallDisk disk(dir / "disk", 256 * 1024);
  if (!disk.mounted()) {
    WARN("skipped: " << disk.why());
    return;
  }
  const std::string path = (disk.folder() / "run.h5").string();
  h5::Handle f = h5::create_file(path);
  h5::Growing rows(f.id(), "time", h5::Type::f64, 1, 1024, "s");
  h5::flush(f.id());
  disk.fill();
  // rows go to HDF5's cache first; a write or the flush meets the full disk
  const std::vector<double> block(64 * 1024, 1.0);
  const auto write_and_flush = [&] {
    for (int k = 0; k < 8; ++k) rows.append(block.data(), block.size());
    h5::flush(f.id());
  };
  CHECK_THROWS_WITH(write_and_flush(), Contains(path) && Contains("No space left on device"));
}

TEST_CASE("closing a file on a full disk fails naming the file and ENOSPC", "[hdf5_file]") {
  const fs::path dir = fresh_dir("tmpfs-close");
  test::SmallDisk disk(dir / "disk", 256 * 1024);
  if (!disk.mounted()) {
    WARN("skipped: " << disk.why());
    return;
  }
  const std::string path = (disk.folder() / "results.h5").string();
  h5::Handle f = h5::create_file(path);
  // the headers of many small datasets stay in HDF5's cache until the file
  // is flushed or closed
  const std::vector<double> v(1, 2.0);
  for (int k = 0; k < 400; ++k)
    h5::write_array(f.id(), "column_" + std::to_string(k), h5::Type::f64, 1, v.data(), v.size());
  disk.fill();
  CHECK_THROWS_WITH(h5::close_file(f), Contains(path) && Contains("No space left on device"));
  CHECK_FALSE(f.valid());
}
