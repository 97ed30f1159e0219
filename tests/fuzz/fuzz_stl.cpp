// Fuzz target: the STL reader (mesh_file_stl.cpp's check, then assimp).
#include "fuzz_mesh.h"

namespace screwdem::fuzz {

int stl(const std::uint8_t* data, std::size_t size) {
  return read_mesh_file(data, size, "fuzz.stl");
}

}  // namespace screwdem::fuzz
