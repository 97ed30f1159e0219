// Fuzz target: the scene reader (TOML through toml++, every key checked,
// walls, feeder, fills, measurements). A scene that reads must read again
// from its resolved text to the same resolved text: the defaults written
// back are a scene of their own.
#include <cstdlib>

#include "fuzz_entry.h"
#include "io/scene_file.h"

namespace screwdem::fuzz {

int scene(const std::uint8_t* data, std::size_t size) {
  // relative paths resolve in the scratch folder (empty); level sets are
  // cached there, not in the user's cache, unless SCREWDEM_FUZZ_CACHE names
  // a folder kept between runs (tools/fuzz/run.sh does: a screw's level set
  // takes seconds to build, and mutated scenes mostly ask for the same one)
  static const std::string file = [] {
    const char* kept = std::getenv("SCREWDEM_FUZZ_CACHE");
    ::setenv("SCREWDEM_CACHE", kept && *kept ? kept : (scratch_dir() + "/cache").c_str(), 1);
    return scratch_dir() + "/scene.toml";
  }();
  return expect_errors([&] {
    const SceneSetup first = read_setup_text(text_of(data, size), file);
    const std::string& resolved = first.scene.resolved_text;
    std::string again;
    try {
      again = read_setup_text(resolved, file).scene.resolved_text;
    } catch (const Error& e) {
      std::fprintf(stderr, "fuzz: the resolved text does not read: %s\n", e.what());
      require(false, "a scene's resolved text reads back");
    }
    require(again == resolved, "a scene's resolved text reads back to itself");
  });
}

}  // namespace screwdem::fuzz
