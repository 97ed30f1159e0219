// Fuzz target: the PLY reader (mesh_file_ply.cpp's check, then assimp).
#include "fuzz_mesh.h"

namespace screwdem::fuzz {

int ply(const std::uint8_t* data, std::size_t size) {
  return read_mesh_file(data, size, "fuzz.ply");
}

}  // namespace screwdem::fuzz
