// The byte checks that run before assimp, called directly: what they learn
// from good files (kind, counts, material libraries to neutralise).
#include <catch2/catch.hpp>
#include <cstring>

#include "core/error.h"
#include "io/mesh_file_check.h"

using namespace screwdem;
using Catch::Matchers::Contains;

TEST_CASE("facts about good files", "[mesh_file_check]") {
  // a binary STL of two facets: 84 + 2 x 50 bytes
  std::string stl(84 + 100, '\0');
  const std::uint32_t two = 2;
  std::memcpy(stl.data() + 80, &two, 4);
  const MeshFileFacts b = check_mesh_file("b.stl", stl, MeshFileKind::stl);
  CHECK(b.binary);
  CHECK(b.faces == 2);
  CHECK(b.vertices == 6);

  const std::string obj = "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\n";
  const MeshFileFacts o = check_mesh_file("o.obj", obj, MeshFileKind::obj);
  CHECK_FALSE(o.binary);
  CHECK(o.faces == 1);  // a quad counts once
  CHECK(o.vertices == 4);
  REQUIRE(o.material_libraries.size() == 1);
  CHECK(obj.substr(o.material_libraries[0], 6) == "mtllib");

  const std::string ply =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_index\r\nend_header\r\n"
      "0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n";
  const MeshFileFacts p = check_mesh_file("p.ply", ply, MeshFileKind::ply);
  CHECK(p.faces == 1);
  CHECK(p.vertices == 3);
}

TEST_CASE("every refusal names the file", "[mesh_file_check]") {
  CHECK_THROWS_WITH(check_mesh_file("x/e.ply", "", MeshFileKind::ply),
                    Contains("mesh file 'x/e.ply': is empty"));
  CHECK_THROWS_WITH(
      check_mesh_file("q.ply", "ply\nformat ascii 1.0\nelement vertex 1\n", MeshFileKind::ply),
      Contains("mesh file 'q.ply': PLY header has no 'end_header' line"));
  CHECK_THROWS_WITH(
      check_mesh_file("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1\n", MeshFileKind::obj),
      Contains("mesh file 'f.obj'") &&
          Contains("refers to texture coordinate 1, but the file has only 0 texture coordinates"));
  CHECK_THROWS_WITH(check_mesh_file("s.stl",
                                    "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                    "vertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n",
                                    MeshFileKind::stl),
                    Contains("mesh file 's.stl'") && Contains("facet 1 has more than 3 vertices"));
}

TEST_CASE("a header claiming more elements than the file holds is refused naming the file",
          "[mesh_file_check]") {
  // binary STL: 2^31 - 1 triangles claimed, one present
  std::string stl(84 + 50, '\0');
  const std::uint32_t claimed = 0x7fffffff;
  std::memcpy(stl.data() + 80, &claimed, 4);
  CHECK_THROWS_WITH(check_mesh_file("big.stl", stl, MeshFileKind::stl),
                    Contains("mesh file 'big.stl': binary STL header says 2147483647 triangles") &&
                        Contains("but the file has 134 bytes"));
  // binary PLY: 2^28 faces claimed after 3 vertices
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 268435456\n"
      "property list uchar int vertex_indices\nend_header\n";
  ply += std::string(36, '\0');
  ply += std::string("\x03\0\0\0\0\x01\0\0\0\x02\0\0\0", 13);
  CHECK_THROWS_WITH(check_mesh_file("big.ply", ply, MeshFileKind::ply),
                    Contains("mesh file 'big.ply': binary PLY is truncated: it ends inside face 1 "
                             "of 268435456"));
  // ASCII PLY: 10^8 vertices claimed, 3 given
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 100000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  CHECK_THROWS_WITH(check_mesh_file("big_ascii.ply", ascii, MeshFileKind::ply),
                    Contains("mesh file 'big_ascii.ply': ASCII PLY ends after 3 of 100000000 "
                             "'vertex' elements"));
  // more than can be read at all
  const std::string huge =
      "ply\nformat ascii 1.0\nelement vertex 3000000000\nproperty float x\nend_header\n";
  CHECK_THROWS_WITH(check_mesh_file("huge.ply", huge, MeshFileKind::ply),
                    Contains("mesh file 'huge.ply': PLY header line 3") &&
                        Contains("count 3000000000 is more than can be read"));
}
