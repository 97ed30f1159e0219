// Damaged files for the tests: find a byte pattern (a dataset's values, a
// header's dimensions) in a file and change it in place, as a bad disk or a
// bad copy would.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace screwdem::test {

inline std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The bytes of `values` as they lie in memory (and in an HDF5 file written
/// from memory on this machine).
template <class T>
std::string bytes_of(const T* values, std::size_t count) {
  return std::string(reinterpret_cast<const char*>(values), count * sizeof(T));
}

inline std::string u64_bytes(std::uint64_t v) { return bytes_of(&v, 1); }

/// Where `pattern` first occurs in the file; throws if it does not, or occurs
/// twice (the damage would not be where the test means it).
inline std::size_t find_once(const std::filesystem::path& path, const std::string& pattern) {
  const std::string bytes = file_bytes(path);
  const std::size_t at = bytes.find(pattern);
  if (at == std::string::npos) throw std::runtime_error("pattern not in " + path.string());
  if (bytes.find(pattern, at + 1) != std::string::npos)
    throw std::runtime_error("pattern twice in " + path.string());
  return at;
}

/// Where `pattern` first occurs in the file; throws if it does not.
inline std::size_t find_first(const std::filesystem::path& path, const std::string& pattern) {
  const std::size_t at = file_bytes(path).find(pattern);
  if (at == std::string::npos) throw std::runtime_error("pattern not in " + path.string());
  return at;
}

/// Overwrite the file's bytes at `offset` with `with`.
inline void patch(const std::filesystem::path& path, std::size_t offset, const std::string& with) {
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(with.data(), static_cast<std::streamsize>(with.size()));
}

/// Flip the bits of `mask` in the byte at `offset`.
inline void flip(const std::filesystem::path& path, std::size_t offset, unsigned char mask) {
  const std::string bytes = file_bytes(path);
  patch(path, offset, std::string(1, static_cast<char>(bytes.at(offset) ^ mask)));
}

}  // namespace screwdem::test
