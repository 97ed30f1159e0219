// The fuzz targets: one entry function per reader, each taking any bytes.
// A screwdem::Error is the expected outcome of bad input and is swallowed;
// anything else (a crash, another exception, a sanitizer report, a hang, a
// huge allocation, a broken promise checked by `require`) is a finding.
// The same functions serve libFuzzer (libfuzzer_main.cpp, SCREWDEM_FUZZ=ON)
// and the replay that ctest runs over tests/fuzz/corpus/<target>/
// (replay_main.cpp, every preset).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.h"

namespace screwdem::fuzz {

int scene(const std::uint8_t* data, std::size_t size);
int stl(const std::uint8_t* data, std::size_t size);
int obj(const std::uint8_t* data, std::size_t size);
int ply(const std::uint8_t* data, std::size_t size);
int checkpoint(const std::uint8_t* data, std::size_t size);

/// The targets by name, for the replay and the run script.
struct Target {
  const char* name;
  int (*entry)(const std::uint8_t*, std::size_t);
};
inline constexpr Target kTargets[] = {
    {"scene", scene}, {"stl", stl}, {"obj", obj}, {"ply", ply}, {"checkpoint", checkpoint}};

/// Run `read`; an Error is the expected answer to bad input.
template <class F>
int expect_errors(F&& read) {
  try {
    read();
  } catch (const Error&) {
  }
  return 0;
}

/// A promise the reader makes about what it returns: broken, it is a
/// finding, so stop as a crash would (libFuzzer then keeps the input).
inline void require(bool promise, const char* what) {
  if (promise) return;
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
  std::abort();
}

/// A folder of this process's own for files the targets write (checkpoint
/// copies, the level-set cache), removed at exit.
const std::string& scratch_dir();

inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace screwdem::fuzz
