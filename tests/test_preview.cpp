// The design preview: a PNG drawn with gnuplot, or an error saying how to get gnuplot.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/design_file.h"
#include "core/error.h"
#include "screws/design.h"
#include "screws/preview.h"

using namespace screwdem;

TEST_CASE("the preview of a design is a PNG file", "[screws]") {
  const std::string dir = std::string(SCREWDEM_BINARY_DIR) + "/test_output";
  std::filesystem::create_directories(dir);
  for (const char* name : {"B", "D"}) {
    const ScrewDesign d =
        read_design_file(std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs/" + name + ".toml");
    const std::string png = dir + "/preview_" + name + ".png";
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
      CHECK_THROWS_WITH(write_preview_png(d, png), Catch::Contains("apt-get install gnuplot-nox"));
      continue;
    }
    write_preview_png(d, png);
    std::ifstream in(png, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    CHECK(std::string(sig + 1, 3) == "PNG");
    CHECK(std::filesystem::file_size(png) > 10000);
  }
}

TEST_CASE("a preview into a missing folder is an error naming the file", "[screws]") {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    WARN("skipped: no gnuplot here (the test above checks the install hint)");
    return;
  }
  const ScrewDesign d =
      read_design_file(std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs/A.toml");
  CHECK_THROWS_WITH(write_preview_png(d, "/nonexistent/folder/a.png"),
                    Catch::Contains("/nonexistent/folder/a.png") &&
                        Catch::Contains("is the folder writable") &&
                        Catch::Contains("cannot open file"));
  CHECK_FALSE(std::filesystem::exists("/nonexistent/folder/a.png"));
}
