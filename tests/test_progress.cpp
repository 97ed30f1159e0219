// The progress file a sweep reads: written whole about once a second, and a
// write that fails stops the run with the file and the reason.
#include "app/progress.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <thread>

#include "core/error.h"
#include "disk_support.h"
#include "file_damage.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

TEST_CASE("the progress file is written whole and a full disk is named", "[progress]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "progress";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "progress").string();
  Progress progress(false, path);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  progress.update(0.25, "run", 0.5, 1000, 10);
  CHECK(test::file_bytes(path) == "0.25 1000 0.5\n");

  test::link_to_dev_full(path + ".tmp");
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  CHECK_THROWS_WITH(progress.update(0.5, "run", 1.0, 2000, 10),
                    Contains(path + ": cannot write") && Contains("No space left on device"));
  CHECK(test::file_bytes(path) == "0.25 1000 0.5\n");
}
