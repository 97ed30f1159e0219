// Mesh files checked byte by byte before assimp parses them: the binary STL
// size rule, a small grammar for ASCII STL, index ranges for OBJ, and a full
// walk of a PLY's header and data. Every error names the file and the line
// or record where the problem is.
#include "io/mesh_file_check.h"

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

namespace screwdem {
namespace {

// assimp counts vertices in 31 bits; three per STL facet
constexpr std::uint64_t kMaxElements = 0x7fffffffull / 3;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw Error("mesh file '" + path + "': " + what);
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kShown = 40;
  std::string s(token.substr(0, kShown));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + s + (token.size() > kShown ? "...'" : "'");
}

std::string byte_text(unsigned char b) {
  static const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[b >> 4] + digits[b & 15];
}

// a byte that has no place in a text file: NUL and control characters other
// than tab, line feed, vertical tab, form feed and carriage return
bool is_binary_byte(unsigned char c) {
  return (c < 0x20 && c != '\t' && c != '\n' && c != '\v' && c != '\f' && c != '\r') || c == 0x7f;
}

// the line number (from 1) of byte `offset`
std::size_t line_of(std::string_view text, std::size_t offset) {
  return 1 + static_cast<std::size_t>(std::count(
                 text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

void require_text(const std::string& path, std::string_view text, const char* what) {
  for (std::size_t i = 0; i < text.size(); ++i)
    if (is_binary_byte(static_cast<unsigned char>(text[i])))
      fail(path, std::string("is not a text ") + what + " file: byte " +
                     byte_text(static_cast<unsigned char>(text[i])) + " at offset " +
                     std::to_string(i) + " (line " + std::to_string(line_of(text, i)) +
                     ") is binary");
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; }

// a number in C locale; "+1" allowed; out of range reads as infinite (or 0
// for a tiny magnitude)
bool parse_double(std::string_view token, double& out) {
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

bool parse_integer(std::string_view token, std::int64_t& out) {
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

std::uint32_t read_u32_le(const char* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(p[i]);
  return v;
}

float read_f32_le(const char* p) { return std::bit_cast<float>(read_u32_le(p)); }

// ---------------------------------------------------------------- STL

MeshFileFacts check_binary_stl(const std::string& path, std::string_view bytes, std::uint32_t n) {
  if (n == 0)
    fail(path, "binary STL whose header says 0 triangles: the file contains no triangles");
  if (n > kMaxElements)
    fail(path, "binary STL with " + std::to_string(n) + " triangles, more than the " +
                   std::to_string(kMaxElements) + " that can be read");
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* record = bytes.data() + 84 + 50 * static_cast<std::size_t>(t);
    for (int k = 0; k < 9; ++k) {
      const float x = read_f32_le(record + 12 + 4 * k);
      if (!std::isfinite(x)) {
        std::ostringstream s;
        s << "binary STL triangle " << t << " (of " << n << ") has a non-finite coordinate " << x
          << " at vertex " << k / 3 + 1 << ", coordinate "
          << "xyz"[k % 3];
        fail(path, s.str());
      }
    }
  }
  MeshFileFacts facts;
  facts.binary = true;
  facts.faces = n;
  facts.vertices = 3 * static_cast<std::size_t>(n);
  return facts;
}

MeshFileFacts check_ascii_stl(const std::string& path, std::string_view text) {
  require_text(path, text, "ASCII STL");
  Scanner scan(text);
  std::string_view token;
  std::size_t facets = 0;

  // messages are built only on failure: files have millions of facets
  const auto facet = [&] { return "facet " + std::to_string(facets + 1); };
  const auto at = [&] { return "ASCII STL line " + std::to_string(scan.line()) + ": "; };
  const auto truncated = [&](const std::string& where) {
    fail(path,
         "ASCII STL ends at line " + std::to_string(scan.line()) + " " + where + " (truncated?)");
  };
  const auto expect = [&](const char* word) {
    if (!scan.next(token)) truncated("in " + facet() + ", where '" + word + "' was expected");
    if (token != word)
      fail(path, at() + "expected '" + word + "' in " + facet() + ", found " + quoted(token));
  };
  // one coordinate of the normal (vertex 0) or of vertex 1..3
  const auto number = [&](int vertex) {
    const auto what = [&] {
      return vertex == 0 ? "the normal of " + facet()
                         : "vertex " + std::to_string(vertex) + " of " + facet();
    };
    if (!scan.next(token)) truncated("in " + what());
    double x = 0;
    if (!parse_double(token, x))
      fail(path, at() + what() + " needs three numbers, found " + quoted(token));
    if (vertex > 0 && !std::isfinite(x))
      fail(path, at() + what() + " has a non-finite coordinate " + quoted(token));
  };

  // solid name / facet* / endsolid name, one or more times
  while (scan.next(token)) {
    if (token.substr(0, 5) != "solid")
      fail(path, at() + "expected 'solid', found " + quoted(token));
    scan.skip_line();  // the solid's name
    bool ended = false;
    while (scan.next(token)) {
      if (token.substr(0, 8) == "endsolid") {
        scan.skip_line();
        ended = true;
        break;
      }
      if (token != "facet")
        fail(path, at() + "expected 'facet' or 'endsolid', found " + quoted(token));
      expect("normal");
      for (int k = 0; k < 3; ++k) number(0);
      expect("outer");
      expect("loop");
      for (int v = 1; v <= 3; ++v) {
        expect("vertex");
        for (int k = 0; k < 3; ++k) number(v);
      }
      if (!scan.next(token)) truncated("in " + facet());
      if (token == "vertex")
        fail(path, at() + facet() + " has more than 3 vertices (STL facets are triangles)");
      if (token != "endloop")
        fail(path, at() + "expected 'endloop' in " + facet() + ", found " + quoted(token));
      expect("endfacet");
      ++facets;
    }
    if (!ended) truncated("before 'endsolid'");
  }
  if (facets == 0) fail(path, "ASCII STL with no 'facet': the file contains no triangles");
  MeshFileFacts facts;
  facts.faces = facets;
  facts.vertices = 3 * facets;
  return facts;
}

// binary when the size matches the header's count (assimp's rule too), else
// ASCII when it reads 'solid' first and is text
MeshFileFacts check_stl(const std::string& path, std::string_view bytes) {
  const std::uint64_t size = bytes.size();
  const std::uint64_t n = size >= 84 ? read_u32_le(bytes.data() + 80) : 0;
  const std::uint64_t expected = 84 + 50 * n;
  if (size >= 84 && size == expected)
    return check_binary_stl(path, bytes, static_cast<std::uint32_t>(n));

  std::size_t first = 0;
  while (first < bytes.size() && (is_space(bytes[first]) || bytes[first] == '\n')) ++first;
  const bool says_solid = bytes.substr(first, 5) == "solid";
  const bool text = std::none_of(bytes.begin(), bytes.end(), [](char c) {
    return is_binary_byte(static_cast<unsigned char>(c));
  });
  if (says_solid && text) return check_ascii_stl(path, bytes);

  if (size < 84)
    fail(path, "is " + std::to_string(size) +
                   " bytes, too short for a binary STL (an 80-byte header and a 4-byte triangle "
                   "count come first), and it is not an ASCII STL starting with 'solid'");
  std::string what = "binary STL header says " + std::to_string(n) +
                     " triangles, which need 84 + 50 x " + std::to_string(n) + " = " +
                     std::to_string(expected) + " bytes, but the file has " + std::to_string(size) +
                     " bytes";
  if (size < expected)
    what += " (truncated: it ends inside triangle " + std::to_string((size - 84) / 50 + 1) + ")";
  else
    what += " (" + std::to_string(size - expected) + " bytes too many)";
  fail(path, what + "; nor is it an ASCII STL, which starts with 'solid' and is text");
}

// ---------------------------------------------------------------- OBJ

// one corner of an 'f', 'l' or 'p' line: v, v/t, v//n or v/t/n
struct ObjCounts {
  std::int64_t v = 0, vt = 0, vn = 0;
};

struct ObjLimit {  // the largest positive index seen, and where
  std::int64_t index = 0;
  std::size_t line = 0;
};

MeshFileFacts check_obj(const std::string& path, std::string_view text) {
  require_text(path, text, "OBJ");
  MeshFileFacts facts;
  ObjCounts count;
  std::array<ObjLimit, 3> largest{};  // v, vt, vn
  static const char* kNames[3] = {"vertex", "texture coordinate", "normal"};
  static const char* kPlurals[3] = {"vertices", "texture coordinates", "normals"};
  Lines lines(text);
  std::string_view line, token;
  while (lines.next(line)) {
    const auto at = [&] { return "OBJ line " + std::to_string(lines.number()); };
    line = line.substr(0, line.find('#'));
    Tokens tokens(line);
    if (!tokens.next(token)) continue;

    if (token == "v") {
      ++count.v;
      for (int k = 0; k < 3; ++k) {
        double x = 0;
        if (!tokens.next(token) || !parse_double(token, x))
          fail(path, at() + ": a vertex needs three numbers x y z, found " +
                         (token.empty() ? std::string("fewer") : quoted(token)));
        if (!std::isfinite(x))
          fail(path, at() + ": vertex " + std::to_string(count.v) +
                         " has a non-finite coordinate " + quoted(token));
      }
    } else if (token == "vt") {
      ++count.vt;
    } else if (token == "vn") {
      ++count.vn;
    } else if (token == "f" || token == "l" || token == "p") {
      const std::size_t needed = token == "f" ? 3 : token == "l" ? 2 : 1;
      const std::string_view what = token == "f" ? "face" : token == "l" ? "line" : "point";
      std::size_t corners = 0;
      while (tokens.next(token)) {
        ++corners;
        // up to three slash-separated indices; the first is required
        std::string_view rest = token;
        for (int part = 0; part < 3 && !rest.empty(); ++part) {
          const std::size_t slash = rest.find('/');
          const std::string_view field = rest.substr(0, slash);
          rest = slash == std::string_view::npos ? std::string_view() : rest.substr(slash + 1);
          if (field.empty() && part > 0) continue;
          std::int64_t index = 0;
          if (!parse_integer(field, index) || index == 0)
            fail(path, at() + ": " + std::string(what) + " corner " + quoted(token) +
                           " is not a vertex reference (a non-zero integer, as in 3, 3/1 or 3//2)");
          const std::int64_t have = part == 0 ? count.v : part == 1 ? count.vt : count.vn;
          if (index < 0 && -index > have)
            fail(path, at() + ": " + std::string(what) + " refers to " + kNames[part] + " " +
                           std::to_string(index) + ", but only " + std::to_string(have) + " " +
                           (have == 1 ? kNames[part] : kPlurals[part]) + " come before it");
          if (index > largest[part].index) largest[part] = {index, lines.number()};
        }
        if (!rest.empty())
          fail(path, at() + ": " + std::string(what) + " corner " + quoted(token) +
                         " has more than three indices");
      }
      if (corners < needed)
        fail(path, at() + ": a " + std::string(what) + " needs at least " + std::to_string(needed) +
                       " vertices, found " + std::to_string(corners));
      if (what == "face") ++facts.faces;
    } else if (token == "mtllib") {
      facts.material_libraries.push_back(lines.start() +
                                         static_cast<std::size_t>(token.data() - line.data()));
    }
  }

  // positive indices may point forward, so they are checked at the end
  const std::int64_t have[3] = {count.v, count.vt, count.vn};
  for (int part = 0; part < 3; ++part)
    if (largest[part].index > have[part])
      fail(path, "OBJ line " + std::to_string(largest[part].line) + ": refers to " + kNames[part] +
                     " " + std::to_string(largest[part].index) + ", but the file has only " +
                     std::to_string(have[part]) + " " +
                     (have[part] == 1 ? kNames[part] : kPlurals[part]));
  if (facts.faces == 0) fail(path, "OBJ with no faces ('f' lines): the file contains no triangles");
  if (static_cast<std::uint64_t>(count.v) > kMaxElements)
    fail(path, "OBJ with " + std::to_string(count.v) + " vertices, more than can be read");
  facts.vertices = static_cast<std::size_t>(count.v);
  return facts;
}

// ---------------------------------------------------------------- PLY

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view name, PlyType& type) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::i8},    {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},   {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16}, {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},  {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},  {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, t] : kTypes)
    if (name == n) return type = t, true;
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 1;
}

bool ply_is_float(PlyType t) { return t == PlyType::f32 || t == PlyType::f64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;  // of the value, or of a list's items
  bool list = false;
  PlyType count_type = PlyType::u8;  // of a list's length
  int role = 0;                      // 1..3: vertex x, y, z; 4: face indices
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { ascii, little, big };

// one value read from binary data
class PlyReader {
 public:
  PlyReader(std::string_view data, bool big_endian) : data_(data), big_(big_endian) {}
  bool has(std::size_t n) const { return data_.size() - pos_ >= n; }
  std::size_t left() const { return data_.size() - pos_; }
  // the value as a double (integers exactly up to 2^53)
  double read(PlyType t) {
    const std::size_t n = ply_size(t);
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    // assemble the integer from the most significant byte down
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < n; ++i) u = u << 8 | b[big_ ? i : n - 1 - i];
    switch (t) {
      case PlyType::i8:
        return static_cast<std::int8_t>(u);
      case PlyType::u8:
        return static_cast<double>(u);
      case PlyType::i16:
        return static_cast<std::int16_t>(u);
      case PlyType::u16:
        return static_cast<double>(u);
      case PlyType::i32:
        return static_cast<std::int32_t>(u);
      case PlyType::u32:
        return static_cast<double>(u);
      case PlyType::f32:
        return std::bit_cast<float>(static_cast<std::uint32_t>(u));
      case PlyType::f64:
        return std::bit_cast<double>(u);
    }
    return 0;
  }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  bool big_;
};

// the checks of one value whatever the encoding; `line` is the ASCII line,
// 0 for binary data
struct PlyChecks {
  const std::string& path;
  std::uint64_t vertices;
  static std::string where(std::size_t line) {
    return line > 0 ? "ASCII PLY line " + std::to_string(line) + ": " : "binary PLY: ";
  }
  void value(const PlyElement& e, std::uint64_t i, const PlyProperty& p, double x,
             std::size_t line) const {
    if (p.role >= 1 && p.role <= 3 && !std::isfinite(x)) {
      std::ostringstream s;
      s << where(line) << "vertex " << i << " has a non-finite coordinate " << p.name << " = " << x;
      fail(path, s.str());
    }
    if (p.role == 4 && !(x >= 0 && x < static_cast<double>(vertices)))
      fail(path, where(line) + e.name + " " + std::to_string(i) + " refers to vertex " +
                     std::to_string(static_cast<long long>(x)) + ", but the file has " +
                     std::to_string(vertices) + " vertices (indices 0 to " +
                     std::to_string(vertices == 0 ? 0 : vertices - 1) + ")");
  }
  void list_length(const PlyElement& e, std::uint64_t i, const PlyProperty& p, double n,
                   std::size_t line) const {
    if (!(n >= 0) || n != std::floor(n))
      fail(path, where(line) + e.name + " " + std::to_string(i) + " has a list '" + p.name +
                     "' of negative length");
    if (p.role == 4 && n < 3)
      fail(path, where(line) + e.name + " " + std::to_string(i) + " has " +
                     std::to_string(static_cast<long long>(n)) +
                     " vertex indices; a face needs at least 3");
  }
};

MeshFileFacts check_ply(const std::string& path, std::string_view bytes) {
  // header: text lines up to end_header
  Lines lines(bytes);
  std::string_view line, token;
  if (!lines.next(line) || line != "ply")
    fail(path, "does not start with the line 'ply', so it is not a PLY file");
  PlyFormat format = PlyFormat::ascii;
  bool have_format = false, ended = false;
  std::vector<PlyElement> elements;
  while (lines.next(line)) {
    const std::string at = "PLY header line " + std::to_string(lines.number());
    for (char c : line)
      if (is_binary_byte(static_cast<unsigned char>(c)))
        fail(path, at + " has binary byte " + byte_text(static_cast<unsigned char>(c)) +
                       " (the header ends with 'end_header'; is it missing?)");
    Tokens tokens(line);
    if (!tokens.next(token)) continue;
    if (token == "end_header") {
      ended = true;
      break;
    }
    if (token == "comment" || token == "obj_info") continue;
    if (token == "format") {
      tokens.next(token);
      if (token == "ascii")
        format = PlyFormat::ascii;
      else if (token == "binary_little_endian")
        format = PlyFormat::little;
      else if (token == "binary_big_endian")
        format = PlyFormat::big;
      else
        fail(path, at + ": unknown format " + quoted(token) +
                       " (ascii, binary_little_endian or binary_big_endian)");
      have_format = true;
    } else if (token == "element") {
      PlyElement e;
      std::string_view name, n;
      std::int64_t count = -1;
      if (!tokens.next(name) || !tokens.next(n) || !parse_integer(n, count) || count < 0)
        fail(path, at + ": expected 'element <name> <count>'");
      if (static_cast<std::uint64_t>(count) > kMaxElements)
        fail(path, at + ": element '" + std::string(name) + "' count " + std::to_string(count) +
                       " is more than can be read");
      e.name = name;
      e.count = static_cast<std::uint64_t>(count);
      elements.push_back(e);
    } else if (token == "property") {
      if (elements.empty()) fail(path, at + ": a property before any element");
      PlyProperty p;
      std::string_view type;
      tokens.next(type);
      if (type == "list") {
        p.list = true;
        std::string_view count_type;
        tokens.next(count_type);
        if (!ply_type(count_type, p.count_type) || ply_is_float(p.count_type))
          fail(path,
               at + ": a list's length type must be an integer type, found " + quoted(count_type));
        tokens.next(type);
      }
      if (!ply_type(type, p.type)) fail(path, at + ": unknown property type " + quoted(type));
      std::string_view name;
      if (!tokens.next(name)) fail(path, at + ": property without a name");
      p.name = name;
      elements.back().properties.push_back(p);
    } else {
      fail(path, at + ": unknown header keyword " + quoted(token));
    }
  }
  if (!ended) fail(path, "PLY header has no 'end_header' line (truncated, or not a PLY file)");
  if (!have_format) fail(path, "PLY header has no 'format' line");

  // the vertex and face elements and the properties that matter
  PlyElement* vertex = nullptr;
  PlyElement* face = nullptr;
  for (auto& e : elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "face" && !face) face = &e;
    if (e.count > 0 && e.properties.empty())
      fail(path, "PLY element '" + e.name + "' has no properties");
  }
  if (!vertex) fail(path, "PLY header has no 'vertex' element");
  for (int axis = 0; axis < 3; ++axis) {
    const char* name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
    auto it = std::find_if(vertex->properties.begin(), vertex->properties.end(),
                           [&](const PlyProperty& p) { return p.name == name; });
    if (it == vertex->properties.end() || it->list)
      fail(path, std::string("PLY 'vertex' element has no property '") + name + "'");
    it->role = axis + 1;
  }
  if (!face || face->count == 0)
    fail(path, "PLY with no faces ('element face' missing or 0): the file contains no triangles");
  {
    auto it =
        std::find_if(face->properties.begin(), face->properties.end(), [](const PlyProperty& p) {
          return p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
        });
    if (it == face->properties.end())
      fail(path, "PLY 'face' element has no list property 'vertex_indices' or 'vertex_index'");
    if (ply_is_float(it->type)) fail(path, "PLY face vertex indices must be of an integer type");
    it->role = 4;
  }

  const std::size_t data_start =
      lines.start() + line.size() + 1 +
      (bytes.size() > lines.start() + line.size() && bytes[lines.start() + line.size()] == '\r'
           ? 1
           : 0);
  const std::string_view data = bytes.substr(std::min(data_start, bytes.size()));
  const PlyChecks checks{path, vertex->count};
  MeshFileFacts facts;
  facts.binary = format != PlyFormat::ascii;
  facts.faces = face->count;
  facts.vertices = vertex->count;

  if (format == PlyFormat::ascii) {
    // one element per line, values as the header says
    require_text(path, data, "ASCII PLY");
    Lines body(data, lines.number() + 1);
    for (const auto& e : elements)
      for (std::uint64_t i = 0; i < e.count; ++i) {
        do {
          if (!body.next(line))
            fail(path, "ASCII PLY ends after " + std::to_string(i) + " of " +
                           std::to_string(e.count) + " '" + e.name + "' elements (truncated?)");
        } while (line.find_first_not_of(" \t\r\v\f") == std::string_view::npos);
        const std::size_t at = body.number();
        Tokens tokens(line);
        // the next value of property p (its length when `length`)
        const auto value = [&](const PlyProperty& p, bool length) {
          const PlyType type = length ? p.count_type : p.type;
          const auto what = [&] { return (length ? "the length of '" : "'") + p.name + "'"; };
          if (!tokens.next(token))
            fail(path, PlyChecks::where(at) + e.name + " " + std::to_string(i) +
                           " has too few values (" + what() + " missing)");
          double x = 0;
          std::int64_t k = 0;
          if (ply_is_float(type) ? !parse_double(token, x) : !parse_integer(token, k))
            fail(path, PlyChecks::where(at) + e.name + " " + std::to_string(i) + ": " + what() +
                           " " + quoted(token) +
                           (ply_is_float(type) ? " is not a number" : " is not an integer"));
          return ply_is_float(type) ? x : static_cast<double>(k);
        };
        for (const auto& p : e.properties) {
          if (!p.list) {
            checks.value(e, i, p, value(p, false), at);
            continue;
          }
          const double n = value(p, true);
          checks.list_length(e, i, p, n, at);
          for (double j = 0; j < n; ++j) checks.value(e, i, p, value(p, false), at);
        }
        if (tokens.next(token))
          fail(path, PlyChecks::where(at) + e.name + " " + std::to_string(i) +
                         " has more values than the header's properties, first extra " +
                         quoted(token));
      }
    return facts;
  }

  // binary: walk every value, so a short file is found before assimp reads it
  PlyReader reader(data, format == PlyFormat::big);
  for (const auto& e : elements)
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const auto& p : e.properties) {
        const auto truncated = [&] {
          fail(path, "binary PLY is truncated: it ends inside " + e.name + " " + std::to_string(i) +
                         " of " + std::to_string(e.count) + " (property '" + p.name + "'), " +
                         std::to_string(data.size()) + " bytes of data after the header");
        };
        if (!p.list) {
          if (!reader.has(ply_size(p.type))) truncated();
          checks.value(e, i, p, reader.read(p.type), 0);
          continue;
        }
        if (!reader.has(ply_size(p.count_type))) truncated();
        const double n = reader.read(p.count_type);
        checks.list_length(e, i, p, n, 0);
        if (n * static_cast<double>(ply_size(p.type)) > static_cast<double>(reader.left()))
          truncated();
        for (double j = 0; j < n; ++j) checks.value(e, i, p, reader.read(p.type), 0);
      }
  return facts;
}

}  // namespace

MeshFileFacts check_mesh_file(const std::string& path, std::string_view bytes, MeshFileKind kind) {
  if (bytes.empty()) fail(path, "is empty (0 bytes)");
  switch (kind) {
    case MeshFileKind::stl:
      return check_stl(path, bytes);
    case MeshFileKind::obj:
      return check_obj(path, bytes);
    case MeshFileKind::ply:
      return check_ply(path, bytes);
  }
  fail(path, "unknown mesh file kind");
}

}  // namespace screwdem
