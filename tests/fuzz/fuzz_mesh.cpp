#include "fuzz_mesh.h"

#include "geometry/mesh_check.h"
#include "io/mesh_io.h"

namespace screwdem::fuzz {

int read_mesh_file(const std::uint8_t* data, std::size_t size, const char* name) {
  return expect_errors([&] {
    const TriangleMesh mesh = read_mesh_bytes(std::string(text_of(data, size)), name);
    // read_mesh promises triangles on finite, listed vertices
    require(!mesh.triangles.empty(), "read_mesh returned no triangles");
    for (const Vec3& v : mesh.vertices) require(v.allFinite(), "read_mesh returned a non-finite vertex");
    for (const auto& t : mesh.triangles)
      for (std::uint32_t i : t) require(i < mesh.vertices.size(), "read_mesh returned a bad index");
    const MeshReport report = check_mesh(mesh);
    require(report.invalid_triangles == 0 && report.non_finite_vertices == 0,
            "check_mesh found invalid triangles in what read_mesh returned");
  });
}

}  // namespace screwdem::fuzz
