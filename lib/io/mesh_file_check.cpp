// Mesh files checked byte by byte before assimp parses them, one format per
// file (mesh_file_stl.cpp, mesh_file_obj.cpp, mesh_file_ply.cpp). Every
// error names the file and the line or record where the problem is.
#include "io/mesh_file_check.h"

#include "io/mesh_file_reading.h"

namespace screwdem {

MeshFileFacts check_mesh_file(const std::string& path, std::string_view bytes, MeshFileKind kind) {
  if (bytes.empty()) mesh_file::fail(path, "is empty (0 bytes)");
  switch (kind) {
    case MeshFileKind::stl:
      return mesh_file::check_stl(path, bytes);
    case MeshFileKind::obj:
      return mesh_file::check_obj(path, bytes);
    case MeshFileKind::ply:
      return mesh_file::check_ply(path, bytes);
  }
  mesh_file::fail(path, "unknown mesh file kind");
}

}  // namespace screwdem
