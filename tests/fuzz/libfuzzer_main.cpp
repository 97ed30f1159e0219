// libFuzzer's entry for one target, chosen at compile time
// (SCREWDEM_FUZZ_ENTRY, e.g. screwdem::fuzz::stl); built with
// -fsanitize=fuzzer only when SCREWDEM_FUZZ=ON (tests/fuzz/CMakeLists.txt).
#include "fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return SCREWDEM_FUZZ_ENTRY(data, size);
}
