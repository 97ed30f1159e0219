// The raw bytes of a mesh file checked before assimp sees them: assimp's
// parsers trust sizes, counts and indices, and may crash or run wild on a
// truncated or garbage file. Used by mesh_io.cpp; knows nothing of assimp.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace screwdem {

enum class MeshFileKind { stl, obj, ply };

/// What the check learned about a file that passed it.
struct MeshFileFacts {
  bool binary = false;       ///< binary STL or binary PLY
  std::size_t faces = 0;     ///< facets (STL) or faces (OBJ, PLY; polygons count once)
  std::size_t vertices = 0;  ///< vertex records (OBJ 'v' lines, PLY vertices; 3 per STL facet)
  /// Byte offsets of OBJ 'mtllib' keywords: materials are not needed, and
  /// assimp would open whatever file they name.
  std::vector<std::size_t> material_libraries;
};

/// Check that `bytes` is a well-formed file of `kind`: STL (binary by the
/// size rule 84 + 50 N bytes, else ASCII starting with 'solid'), OBJ or PLY
/// (ASCII or binary). Structure, counts, indices (within the vertex list) and
/// finite vertex coordinates are checked; at least one face is required.
/// Throws Error "mesh file '<path>': <what is wrong, with line or record>".
MeshFileFacts check_mesh_file(const std::string& path, std::string_view bytes, MeshFileKind kind);

}  // namespace screwdem
