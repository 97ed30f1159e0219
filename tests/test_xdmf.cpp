// The XDMF index of a run's snapshots: written whole, and a write that fails
// names the file and the reason and leaves the previous index.
#include "io/xdmf.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "disk_support.h"
#include "file_damage.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

TEST_CASE("an XDMF file that cannot be written names it and keeps the last one", "[xdmf]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "xdmf";
  fs::remove_all(dir);
  fs::create_directories(dir);
  XdmfSnapshots s;
  s.h5_file = "run.h5";
  s.times = {0.0};
  s.offsets = {0};
  s.counts = {2};
  s.total_rows = 2;
  s.fields = {{"position", 3}, {"radius", 1}};
  const std::string path = (dir / "run.xmf").string();
  write_xdmf_file(path, s);
  const std::string first = test::file_bytes(path);
  CHECK_THAT(first, Contains("<Time Value=\"0\""));

  s.times.push_back(0.01);
  s.offsets.push_back(2);
  s.counts.push_back(2);
  s.total_rows = 4;
  test::link_to_dev_full(path + ".tmp");
  CHECK_THROWS_WITH(write_xdmf_file(path, s),
                    Contains(path + ": cannot write") && Contains("No space left on device"));
  CHECK(test::file_bytes(path) == first);
  CHECK(fs::is_regular_file(fs::symlink_status(path)));
}
