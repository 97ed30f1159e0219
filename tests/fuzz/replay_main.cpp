// Replay of a fuzz corpus without libFuzzer, in every build (ctest runs it
// over tests/fuzz/corpus/<target>/, so the sanitize preset replays it under
// ASan and UBSan):
//
//   screwdem_fuzz_replay TARGET FILE_OR_FOLDER...
//
// Each file goes to the target's entry. Exit 0 when every input ended in a
// result or a screwdem::Error; 1 at the first other exception (a crash or a
// sanitizer report ends the process on its own); 2 for a bad command line or
// when there was nothing to replay (a corpus that moved must not pass).
#include <algorithm>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_entry.h"

namespace fs = std::filesystem;
using screwdem::fuzz::kTargets;
using screwdem::fuzz::Target;

int main(int argc, char** argv) {
  const Target* target = nullptr;
  for (const Target& t : kTargets)
    if (argc > 1 && std::strcmp(argv[1], t.name) == 0) target = &t;
  if (!target || argc < 3) {
    std::fprintf(stderr, "usage: %s TARGET FILE_OR_FOLDER...\n  targets:", argv[0]);
    for (const Target& t : kTargets) std::fprintf(stderr, " %s", t.name);
    std::fprintf(stderr, "\n");
    return 2;
  }
  std::vector<fs::path> inputs;
  for (int a = 2; a < argc; ++a) {
    std::error_code ec;
    if (fs::is_directory(argv[a], ec)) {
      for (const auto& e : fs::directory_iterator(argv[a]))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else if (fs::is_regular_file(argv[a], ec)) {
      inputs.emplace_back(argv[a]);
    } else {
      std::fprintf(stderr, "replay: %s is neither a file nor a folder\n", argv[a]);
      return 2;
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs for target %s\n", target->name);
    return 2;
  }
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
    try {
      target->entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "replay: %s: %s: not a screwdem::Error: %s\n", target->name,
                   p.string().c_str(), e.what());
      return 1;
    } catch (...) {
      std::fprintf(stderr, "replay: %s: %s: an exception that is not std::exception\n",
                   target->name, p.string().c_str());
      return 1;
    }
  }
  std::printf("replay: %s: %zu inputs, each read or refused with a screwdem::Error\n",
              target->name, inputs.size());
  return 0;
}
