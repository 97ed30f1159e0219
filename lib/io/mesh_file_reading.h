// What the mesh-file checks (mesh_file_check.h) share: errors that name the
// file, number parsing in the C locale, line and token readers for the text
// formats, little-endian reads for the binary ones; and the three format
// checks, one file each (mesh_file_stl.cpp, _obj.cpp, _ply.cpp). Internal to
// lib/io.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "io/mesh_file_check.h"

namespace screwdem::mesh_file {

// assimp counts vertices in 31 bits; three per STL facet
constexpr std::uint64_t kMaxElements = 0x7fffffffull / 3;

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw Error("mesh file '" + path + "': " + what);
}

inline std::string quoted(std::string_view token) {
  constexpr std::size_t kShown = 40;
  std::string s(token.substr(0, kShown));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + s + (token.size() > kShown ? "...'" : "'");
}

inline std::string byte_text(unsigned char b) {
  static const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[b >> 4] + digits[b & 15];
}

// a byte that has no place in a text file: NUL and control characters other
// than tab, line feed, vertical tab, form feed and carriage return
inline bool is_binary_byte(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r') || c == 0x7f;
}

// the line number (from 1) of byte `offset`
inline std::size_t line_of(std::string_view text, std::size_t offset) {
  return 1 + static_cast<std::size_t>(std::count(
                 text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

inline void require_text(const std::string& path, std::string_view text, const char* what) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (is_binary_byte(static_cast<unsigned char>(text[i])))
      fail(path, std::string("is not a text ") + what + " file: byte " +
                     byte_text(static_cast<unsigned char>(text[i])) + " at offset " +
                     std::to_string(i) + " (line " + std::to_string(line_of(text, i)) +
                     ") is binary");
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r';
}

// a number in C locale; "+1" allowed; out of range reads as infinite (or 0
// for a tiny magnitude)
inline bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  if (end != token.data() + token.size()) return false;
  if (ec == std::errc::result_out_of_range) {
    const std::size_t e = token.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
    const double inf = std::numeric_limits<double>::infinity();
    out = tiny ? 0.0 : token.front() == '-' ? -inf : inf;
    return true;
  }
  return ec == std::errc();
}

inline bool parse_integer(std::string_view token, std::int64_t& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && end == token.data() + token.size();
}

// whitespace-separated tokens of one line
class Tokens {
 public:
  explicit Tokens(std::string_view line) : rest_(line) {}
  bool next(std::string_view& token) {
    std::size_t i = 0;
    while (i < rest_.size() && is_space(rest_[i])) ++i;
    std::size_t j = i;
    while (j < rest_.size() && !is_space(rest_[j])) ++j;
    token = rest_.substr(i, j - i);
    rest_.remove_prefix(j);
    return !token.empty();
  }

 private:
  std::string_view rest_;
};

// the lines of a text, numbered from 1, without their line ends
class Lines {
 public:
  explicit Lines(std::string_view text, std::size_t first_line = 1)
      : text_(text), number_(first_line - 1) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    start_ = pos_;
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t start() const { return start_; }  ///< offset of the current line

 private:
  std::string_view text_;
  std::size_t pos_ = 0, start_ = 0, number_;
};

// all tokens of a text with their line numbers
class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && (is_space(text_[pos_]) || text_[pos_] == '\n')) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    token = text_.substr(start, pos_ - start);
    token_line_ = line_;
    return !token.empty();
  }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  std::size_t line() const { return token_line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0, line_ = 1, token_line_ = 1;
};

inline std::uint32_t read_u32_le(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(p[i]);
  return v;
}

inline float read_f32_le(const char* p) { return std::bit_cast<float>(read_u32_le(p)); }

/// The checks of one format; `bytes` is the whole, non-empty file.
MeshFileFacts check_stl(const std::string& path, std::string_view bytes);
MeshFileFacts check_obj(const std::string& path, std::string_view text);
MeshFileFacts check_ply(const std::string& path, std::string_view bytes);

}  // namespace screwdem::mesh_file
