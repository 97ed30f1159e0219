// OBJ files: vertex, face, line and point records with their index ranges.
#include "io/mesh_file_reading.h"

namespace screwdem::mesh_file {
namespace {

// one corner of an 'f', 'l' or 'p' line: v, v/t, v//n or v/t/n
struct ObjCounts {
  std::int64_t v = 0, vt = 0, vn = 0;
};

struct ObjLimit {  // the largest positive index seen, and where
  std::int64_t index = 0;
  std::size_t line = 0;
};

}  // namespace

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

}  // namespace screwdem::mesh_file
