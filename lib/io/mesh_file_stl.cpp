// STL files: binary when the size is 84 + 50 N bytes for the N facets its
// header names (assimp's rule too), else ASCII by a small grammar.
#include "io/mesh_file_reading.h"

namespace screwdem::mesh_file {
namespace {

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

}  // namespace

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

}  // namespace screwdem::mesh_file
