// Mesh files: write and read back in every format, scale and axis options,
// and one case per kind of broken file, each of which must give an Error
// naming the file and the problem (never a crash). Bad files are made here,
// in a scratch folder of the build tree.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/random.h"
#include "geometry/mesh_check.h"
#include "io/mesh_io.h"
#include "mesh_shapes.h"

using namespace screwdem;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// a clean folder for one test case's files
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test_scratch" / "mesh_io" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// the message of the Error that reading `path` throws ("" if none)
std::string read_error(const std::string& path, const MeshImportOptions& options = {}) {
  try {
    read_mesh(path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// the little-endian bytes of a binary STL with the given facets (12 floats each)
std::string binary_stl(const std::vector<std::array<float, 12>>& facets, std::uint32_t count) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : facets) {
    s.append(reinterpret_cast<const char*>(f.data()), 48);
    s.append(2, '\0');
  }
  return s;
}

const std::array<float, 12> kFacet = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};

// the same triangles at the same places (float precision), corners in the
// same cyclic order
void check_same_triangles(const TriangleMesh& a, const TriangleMesh& b, double tolerance) {
  REQUIRE(a.size() == b.size());
  int differ = 0;
  for (std::size_t t = 0; t < a.size(); ++t) {
    bool match = false;
    for (int shift = 0; shift < 3 && !match; ++shift) {
      match = true;
      for (int k = 0; k < 3; ++k)
        match = match && (a.corner(t, k) - b.corner(t, (k + shift) % 3)).norm() <= tolerance;
    }
    if (!match) ++differ;
  }
  CHECK(differ == 0);
}

}  // namespace

TEST_CASE("write and read back in each format keeps the mesh", "[mesh_io]") {
  const fs::path dir = scratch("round_trip");
  const TriangleMesh sphere = test::icosphere(0.02, 2, Vec3(0.1, -0.05, 0.3));  // m
  const MeshReport original = check_mesh(sphere);
  REQUIRE(original.ok());
  for (const auto& [format, name] :
       {std::pair{MeshFormat::stl_binary, "sphere_binary.stl"},
        std::pair{MeshFormat::stl_ascii, "sphere_ascii.stl"},
        std::pair{MeshFormat::obj, "sphere.obj"}, std::pair{MeshFormat::ply, "sphere.ply"}}) {
    INFO(name);
    const std::string path = (dir / name).string();
    write_mesh(sphere, path, format);
    const TriangleMesh back = read_mesh(path);
    CHECK(back.size() == sphere.size());
    CHECK(back.vertices.size() == sphere.vertices.size());  // welded again
    check_same_triangles(sphere, back, 1e-7 * 0.3);         // float precision
    const MeshReport r = check_mesh(back);
    INFO((r.problems.empty() ? "" : r.problems.front()));
    CHECK(r.ok());  // still watertight and outward
    CHECK(r.volume == Approx(original.volume).epsilon(1e-5));
  }
  // the format follows the extension; binary STL for .stl
  CHECK(mesh_format_for("a/b.STL") == MeshFormat::stl_binary);
  CHECK(mesh_format_for("b.obj") == MeshFormat::obj);
  CHECK(mesh_format_for("b.ply") == MeshFormat::ply);
  CHECK_THROWS_WITH(mesh_format_for("b.dae"), Contains("unknown extension '.dae'"));
  CHECK(read_bytes(dir / "sphere_binary.stl").size() == 84 + 50 * sphere.size());
}

TEST_CASE("an OBJ of quads is triangulated and welded, materials are not opened", "[mesh_io]") {
  const fs::path dir = scratch("obj_quads");
  const std::string path = write_bytes(dir / "cube.obj",
                                       "# a unit cube in mm\nmtllib missing.mtl\no cube\n"
                                       "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 10 10 0\n"
                                       "v 0 0 10\nv 10 0 10\nv 0 10 10\nv 10 10 10\n"
                                       "usemtl steel\n"
                                       "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\n"
                                       "f -4 -3 -1 -2\n");
  MeshImportOptions mm;
  mm.scale = 1e-3;
  const TriangleMesh cube = read_mesh(path, mm);
  CHECK(cube.size() == 12);
  CHECK(cube.vertices.size() == 8);
  const MeshReport r = check_mesh(cube);
  CHECK(r.ok());
  CHECK(r.volume == Approx(1e-6).epsilon(1e-6));
}

TEST_CASE("STL quirks: several solids, CRLF, 'endsolidname', a binary header saying solid",
          "[mesh_io]") {
  const fs::path dir = scratch("stl_quirks");
  const std::string facet =
      "facet normal 0 0 1\r\n outer loop\r\n  vertex 0 0 0\r\n  vertex 1 0 0\r\n"
      "  vertex 0 1 0\r\n endloop\r\nendfacet\r\n";
  const std::string two = write_bytes(dir / "two.stl", "solid a\r\n" + facet + "endsolid a\r\n" +
                                                           "solid b\r\n" + facet + "endsolidb\r\n");
  const TriangleMesh m = read_mesh(two);
  CHECK(m.size() == 2);
  CHECK(m.vertices.size() == 3);  // the two solids share their corners
  CHECK(check_mesh(m).duplicate_triangles == 1);

  // many CAD tools write "solid" at the start of a binary header
  std::string binary = binary_stl({kFacet}, 1);
  binary.replace(0, 11, "solid part1");
  const TriangleMesh b = read_mesh(write_bytes(dir / "solid_header.stl", binary));
  CHECK(b.size() == 1);
  CHECK(b.vertices[1] == Vec3(1, 0, 0));
}

TEST_CASE("binary PLY reads the same in either byte order", "[mesh_io]") {
  const fs::path dir = scratch("ply_endian");
  // a tetrahedron with double coordinates and uint32 indices
  const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::uint32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") +
                    (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment a tetrahedron\nelement vertex 4\nproperty double x\n"
                    "property double y\nproperty double z\nelement face 4\n"
                    "property list uchar uint vertex_indices\nend_header\n";
    auto append = [&](const void* data, std::size_t n) {
      std::string bytes(static_cast<const char*>(data), n);
      if (big) std::reverse(bytes.begin(), bytes.end());
      s += bytes;
    };
    for (const auto& v : xyz)
      for (double c : v) append(&c, 8);
    for (const auto& f : faces) {
      s.push_back(3);
      for (std::uint32_t i : f) append(&i, 4);
    }
    INFO((big ? "big endian" : "little endian"));
    const MeshReport r =
        check_mesh(read_mesh(write_bytes(dir / (big ? "big.ply" : "little.ply"), s)));
    CHECK(r.ok());
    CHECK(r.triangles == 4);
    CHECK(r.volume == Approx(1.0 / 6.0));
  }
}

TEST_CASE("scale and axis options map file units and axes to the world", "[mesh_io]") {
  const fs::path dir = scratch("options");
  // a box 10 x 20 x 30 file units (mm)
  const std::string path = (dir / "box_mm.stl").string();
  write_mesh(test::box_mesh(Vec3::Zero(), Vec3(10, 20, 30)), path, MeshFormat::stl_binary);
  for (const auto& [axis, size] :
       {std::pair{"x", Vec3(0.01, 0.02, 0.03)}, std::pair{"y", Vec3(0.02, 0.03, 0.01)},
        std::pair{"z", Vec3(0.03, 0.01, 0.02)}}) {
    INFO("axis " << axis);
    const MeshImportOptions options{1e-3, axis};
    const MeshReport r = check_mesh(read_mesh(path, options));
    CHECK(r.ok());  // a cyclic permutation keeps the mesh outward
    CHECK((r.bounds.size() - size).norm() < 1e-12);
    CHECK(r.volume == Approx(6e-6).epsilon(1e-6));
  }
  CHECK_THAT(read_error(path, MeshImportOptions{1e-3, "w"}), Contains("axis 'w' is not one of"));
  CHECK_THAT(read_error(path, MeshImportOptions{-1, "x"}),
             Contains("is not a positive number of metres per file unit"));
}

TEST_CASE("the reference meshes in data/meshes read as clean closed solids", "[mesh_io]") {
  MeshImportOptions mm;
  mm.scale = 1e-3;
  const fs::path data = fs::path(SCREWDEM_SOURCE_DIR) / "data" / "meshes";
  const MeshReport cube = check_mesh(read_mesh((data / "cube_10mm.stl").string(), mm));
  CHECK(cube.ok());
  CHECK(cube.volume == Approx(1e-6).epsilon(1e-6));
  CHECK(cube.bounds.size().isApprox(Vec3(0.01, 0.01, 0.01)));
  const TriangleMesh shaft = read_mesh((data / "shaft_d12_l36.obj").string(), mm);
  CHECK(check_mesh(shaft).ok());
  CHECK(check_encloses_axis(shaft, Vec3::Zero(), Vec3::UnitX()) == "");
  CHECK(check_mesh(shaft).bounds.size().isApprox(Vec3(0.036, 0.012, 0.012), 1e-6));
}

TEST_CASE("a missing file is named", "[mesh_io]") {
  const std::string path = (scratch("missing") / "nowhere.stl").string();
  const std::string e = read_error(path);
  CHECK_THAT(e, Contains("mesh file '" + path + "'"));
  CHECK_THAT(e, Contains("does not exist"));
  CHECK_THAT(read_error((scratch("folder") / "mesh.dae").string()), Contains("unknown extension"));
  const fs::path dir = scratch("dir.stl");
  CHECK_THAT(read_error(dir.string()), Contains("is a folder"));
}

TEST_CASE("an empty file is named as empty", "[mesh_io]") {
  const fs::path dir = scratch("empty");
  for (const char* name : {"empty.stl", "empty.obj", "empty.ply"}) {
    const std::string path = write_bytes(dir / name, "");
    const std::string e = read_error(path);
    CHECK_THAT(e, Contains("mesh file '" + path + "'"));
    CHECK_THAT(e, Contains("is empty (0 bytes)"));
  }
}

TEST_CASE("a truncated binary STL says how many bytes it lacks", "[mesh_io]") {
  const fs::path dir = scratch("truncated_stl");
  const std::string whole = (dir / "whole.stl").string();
  write_mesh(test::icosphere(0.02, 2), whole, MeshFormat::stl_binary);  // 320 triangles
  const std::string bytes = read_bytes(whole);
  const std::string path = write_bytes(dir / "cut.stl", bytes.substr(0, 84 + 50 * 10 + 17));
  const std::string e = read_error(path);
  INFO(e);
  CHECK_THAT(e, Contains("mesh file '" + path + "'"));
  CHECK_THAT(e, Contains("header says 320 triangles, which need 84 + 50 x 320 = 16084 bytes, "
                         "but the file has 601 bytes (truncated: it ends inside triangle 11)"));
  // shorter than the header
  CHECK_THAT(read_error(write_bytes(dir / "short.stl", bytes.substr(0, 50))),
             Contains("is 50 bytes, too short for a binary STL"));
  // an ASCII STL cut in the middle of a facet
  const std::string ascii = (dir / "ascii.stl").string();
  write_mesh(test::icosphere(0.02, 1), ascii, MeshFormat::stl_ascii);
  const std::string text = read_bytes(ascii);
  const std::string cut = write_bytes(dir / "ascii_cut.stl", text.substr(0, text.size() / 2));
  CHECK_THAT(read_error(cut), Contains("ASCII STL ends at line"));
  CHECK_THAT(read_error(cut), Contains("(truncated?)"));
}

TEST_CASE("random binary garbage is refused with a reason for each format", "[mesh_io]") {
  const fs::path dir = scratch("garbage");
  Random rng(2024);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(static_cast<int>(rng.uniform() * 256) - 128);
  const std::string stl = write_bytes(dir / "garbage.stl", garbage);
  CHECK_THAT(read_error(stl), Contains("mesh file '" + stl + "': binary STL header says"));
  CHECK_THAT(read_error(stl), Contains("nor is it an ASCII STL"));
  const std::string obj = write_bytes(dir / "garbage.obj", garbage);
  CHECK_THAT(read_error(obj), Contains("mesh file '" + obj + "': is not a text OBJ file: byte"));
  const std::string ply = write_bytes(dir / "garbage.ply", garbage);
  CHECK_THAT(read_error(ply),
             Contains("mesh file '" + ply + "': does not start with the line 'ply'"));
  // garbage after a PLY magic line, and text that is no mesh at all
  const std::string ply2 = write_bytes(dir / "garbage2.ply", "ply\n" + garbage);
  CHECK_THAT(read_error(ply2), Contains("binary byte"));
  const std::string words = write_bytes(dir / "words.stl", "solid but then just words\n");
  CHECK_THAT(read_error(words), Contains("before 'endsolid' (truncated?)"));
}

TEST_CASE("an OBJ with bad indices names the line and the index", "[mesh_io]") {
  const fs::path dir = scratch("obj_indices");
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string past = write_bytes(dir / "past.obj", vertices + "f 1 2 9\n");
  CHECK_THAT(read_error(past), Contains("mesh file '" + past +
                                        "': OBJ line 4: refers to vertex 9, "
                                        "but the file has only 3 vertices"));
  const std::string negative = write_bytes(dir / "negative.obj", vertices + "f -1 -2 -4\n");
  CHECK_THAT(read_error(negative), Contains("OBJ line 4: face refers to vertex -4, but only 3 "
                                            "vertices come before it"));
  const std::string zero = write_bytes(dir / "zero.obj", vertices + "f 0 1 2\n");
  CHECK_THAT(read_error(zero), Contains("OBJ line 4: face corner '0' is not a vertex reference"));
  const std::string normal =
      write_bytes(dir / "normal.obj", vertices + "vn 0 0 1\nf 1//1 2//1 3//2\n");
  CHECK_THAT(read_error(normal), Contains("refers to normal 2, but the file has only 1 normal"));
  const std::string two = write_bytes(dir / "two.obj", vertices + "f 1 2\n");
  CHECK_THAT(read_error(two), Contains("a face needs at least 3 vertices, found 2"));
}

TEST_CASE("a PLY with bad indices names the face and the index", "[mesh_io]") {
  const fs::path dir = scratch("ply_indices");
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  const std::string ascii =
      write_bytes(dir / "ascii.ply", header + vertices + "3 0 1 2\n3 0 7 3\n");
  CHECK_THAT(read_error(ascii), Contains("mesh file '" + ascii +
                                         "': ASCII PLY line 15: face 1 "
                                         "refers to vertex 7, but the file has 4 vertices"));
  const std::string negative =
      write_bytes(dir / "negative.ply", header + vertices + "3 0 1 2\n3 0 -1 3\n");
  CHECK_THAT(read_error(negative), Contains("face 1 refers to vertex -1"));

  // binary little-endian: the same second face, written byte by byte
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float xyz[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  for (const std::array<std::int32_t, 3>& f : {std::array<std::int32_t, 3>{0, 1, 2}, {0, 7, 3}}) {
    binary.push_back(3);
    binary.append(reinterpret_cast<const char*>(f.data()), 12);
  }
  const std::string bin = write_bytes(dir / "binary.ply", binary);
  CHECK_THAT(read_error(bin),
             Contains("mesh file '" + bin + "': binary PLY: face 1 refers to vertex 7"));
  // and cut short inside the faces
  const std::string cut = write_bytes(dir / "cut.ply", binary.substr(0, binary.size() - 5));
  CHECK_THAT(read_error(cut), Contains("binary PLY is truncated: it ends inside face 1 of 2"));
}

TEST_CASE("a file with no triangles says so", "[mesh_io]") {
  const fs::path dir = scratch("no_triangles");
  const std::string obj = write_bytes(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n");
  CHECK_THAT(read_error(obj), Contains("mesh file '" + obj + "': OBJ with no faces"));
  CHECK_THAT(read_error(obj), Contains("contains no triangles"));
  const std::string stl = write_bytes(dir / "empty_solid.stl", "solid nothing\nendsolid nothing\n");
  CHECK_THAT(read_error(stl), Contains("mesh file '" + stl + "': ASCII STL with no 'facet'"));
  const std::string bin = write_bytes(dir / "zero.stl", binary_stl({}, 0));
  CHECK_THAT(read_error(bin), Contains("header says 0 triangles: the file contains no triangles"));
  const std::string ply =
      write_bytes(dir / "no_faces.ply",
                  "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                  "property float y\nproperty float z\nelement face 0\n"
                  "property list uchar int vertex_indices\nend_header\n0 0 0\n");
  CHECK_THAT(read_error(ply), Contains("mesh file '" + ply + "': PLY with no faces"));
}

TEST_CASE("non-finite coordinates are refused in every format", "[mesh_io]") {
  const fs::path dir = scratch("non_finite");
  const std::string ascii =
      write_bytes(dir / "nan.stl",
                  "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                  "vertex 1 nan 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n");
  CHECK_THAT(read_error(ascii), Contains("mesh file '" + ascii +
                                         "': ASCII STL line 5: vertex 2 of "
                                         "facet 1 has a non-finite coordinate 'nan'"));
  auto facet = kFacet;
  facet[7] = INFINITY;  // vertex 2, y
  const std::string binary = write_bytes(dir / "inf.stl", binary_stl({kFacet, facet}, 2));
  CHECK_THAT(read_error(binary), Contains("binary STL triangle 1 (of 2) has a non-finite "
                                          "coordinate inf at vertex 2, coordinate y"));
  const std::string obj = write_bytes(dir / "inf.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK_THAT(read_error(obj), Contains("OBJ line 2: vertex 2 has a non-finite coordinate '1e999'"));
  const std::string ply = write_bytes(dir / "nan.ply",
                                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                      "property float y\nproperty float z\nelement face 1\n"
                                      "property list uchar int vertex_indices\nend_header\n"
                                      "0 0 0\n1 0 -inf\n0 1 0\n3 0 1 2\n");
  CHECK_THAT(read_error(ply),
             Contains("ASCII PLY line 11: vertex 1 has a non-finite coordinate z = -inf"));
}

TEST_CASE("cut and corrupted files give an Error or a mesh, never a crash", "[mesh_io]") {
  // every prefix of a small file in each format, and random byte changes
  const fs::path dir = scratch("fuzz");
  const TriangleMesh cube = test::box_mesh(Vec3::Zero(), Vec3::Ones());
  Random rng(99);
  int errors = 0, meshes = 0;
  for (const auto& [format, name] :
       {std::pair{MeshFormat::stl_binary, "b.stl"}, std::pair{MeshFormat::stl_ascii, "a.stl"},
        std::pair{MeshFormat::obj, "c.obj"}, std::pair{MeshFormat::ply, "d.ply"}}) {
    const std::string path = (dir / name).string();
    write_mesh(cube, path, format);
    const std::string bytes = read_bytes(path);
    const fs::path probe = dir / (std::string("probe_") + name);
    auto attempt = [&](const std::string& b) {
      write_bytes(probe, b);
      try {
        const TriangleMesh m = read_mesh(probe.string());
        for (const Vec3& v : m.vertices) REQUIRE(v.allFinite());
        ++meshes;
      } catch (const Error& e) {
        REQUIRE_THAT(e.what(), Contains(probe.string()));
        ++errors;
      }
    };
    for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 32) attempt(bytes.substr(0, n));
    for (int i = 0; i < 100; ++i) {
      std::string b = bytes;
      const int changes = 1 + static_cast<int>(rng.uniform() * 4);
      for (int k = 0; k < changes; ++k)
        b[static_cast<std::size_t>(rng.uniform() * static_cast<double>(b.size()))] =
            static_cast<char>(static_cast<int>(rng.uniform() * 256) - 128);
      attempt(b);
    }
  }
  CHECK(errors > 0);
  CHECK(meshes > 0);
}

TEST_CASE("writing a bad mesh or to a missing folder gives an Error", "[mesh_io]") {
  const fs::path dir = scratch("write_errors");
  const TriangleMesh cube = test::box_mesh(Vec3::Zero(), Vec3::Ones());
  CHECK_THROWS_WITH(write_mesh(TriangleMesh{}, (dir / "e.stl").string(), MeshFormat::stl_binary),
                    Contains("the mesh has no triangles"));
  TriangleMesh bad = cube;
  bad.triangles[2][0] = 42;
  CHECK_THROWS_WITH(write_mesh(bad, (dir / "b.obj").string(), MeshFormat::obj),
                    Contains("triangle 2 refers to vertex 42"));
  const std::string nowhere = (dir / "no" / "such" / "folder.ply").string();
  CHECK_THROWS_WITH(write_mesh(cube, nowhere, MeshFormat::ply),
                    Contains("cannot write mesh file '" + nowhere + "'"));
}
