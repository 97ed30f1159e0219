// The fuzz targets' scratch folder: one per process (libFuzzer's -jobs and
// -fork run several), under the system's temporary folder, gone at exit.
// The name is never destroyed, so the exit handler can still read it.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "fuzz_entry.h"

namespace screwdem::fuzz {

const std::string& scratch_dir() {
  static const std::string* const dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("screwdem-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    auto* name = new std::string(d.string());
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch_dir(), ignored);
    });
    return name;
  }();
  return *dir;
}

}  // namespace screwdem::fuzz
