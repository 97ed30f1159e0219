// Files written whole or not at all: a failed write names the file and the
// system's reason, and leaves the previous file whole.
#include "core/atomic_file.h"

#include <catch2/catch.hpp>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "disk_support.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "atomic_file" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("write_file_atomically replaces a file whole and leaves nothing beside it",
          "[atomic_file]") {
  const fs::path dir = fresh_dir("replace");
  const std::string path = (dir / "table.csv").string();
  write_file_atomically(path, "old\n");
  CHECK(slurp(path) == "old\n");
  const std::string big(1 << 20, 'z');
  write_file_atomically(path, big);
  CHECK(slurp(path) == big);
  write_file_atomically(path, "");
  CHECK(fs::file_size(path) == 0);
  CHECK_FALSE(fs::exists(path + ".tmp"));
}

TEST_CASE("a write to a full disk names the file and ENOSPC and keeps the old file",
          "[atomic_file]") {
  const fs::path dir = fresh_dir("dev-full");
  const std::string path = (dir / "report.md").string();
  write_file_atomically(path, "the last good report\n");
  // the temporary file is /dev/full: every write fails with ENOSPC
  test::link_to_dev_full(path + ".tmp");
  CHECK_THROWS_WITH(write_file_atomically(path, "a new report\n"),
                    Contains(path + ": cannot write") && Contains("No space left on device"));
  CHECK(slurp(path) == "the last good report\n");
  CHECK_FALSE(fs::exists(fs::symlink_status(path + ".tmp")));
}

TEST_CASE("a write to a full tmpfs names the file and ENOSPC and keeps the old file",
          "[atomic_file]") {
  const fs::path dir = fresh_dir("tmpfs");
  test::SmallDisk disk(dir / "disk", 64 * 1024);
  if (!disk.mounted()) {
    WARN("skipped: " << disk.why());
    return;
  }
  const std::string path = (disk.folder() / "results.csv").string();
  write_file_atomically(path, "case,flowrate\nA,1\n");
  disk.fill();
  CHECK_THROWS_WITH(write_file_atomically(path, std::string(32 * 1024, 'x')),
                    Contains(path) && Contains("No space left on device"));
  CHECK(slurp(path) == "case,flowrate\nA,1\n");
  CHECK_FALSE(fs::exists(path + ".tmp"));
}

TEST_CASE("a write into a missing folder names the file and the reason", "[atomic_file]") {
  const fs::path dir = fresh_dir("missing");
  const std::string path = (dir / "no" / "such" / "summary.json").string();
  CHECK_THROWS_WITH(write_file_atomically(path, "{}"),
                    Contains(path) && Contains("No such file or directory"));
}

TEST_CASE("sync_and_rename moves a written file into place and names the target on failure",
          "[atomic_file]") {
  const fs::path dir = fresh_dir("rename");
  const std::string tmp = (dir / "results.h5.tmp").string(), target = (dir / "results.h5").string();
  std::ofstream(tmp) << "data";
  sync_and_rename(tmp, target);
  CHECK(slurp(target) == "data");
  CHECK_FALSE(fs::exists(tmp));
  CHECK_THROWS_WITH(sync_and_rename(tmp, target),
                    Contains(target) && Contains("No such file or directory"));
  CHECK(slurp(target) == "data");
}

TEST_CASE("system_reason is the system's text for an errno", "[atomic_file]") {
  CHECK(system_reason(ENOSPC) == "No space left on device");
  CHECK(system_reason(ENOENT) == "No such file or directory");
}
