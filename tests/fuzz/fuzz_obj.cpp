// Fuzz target: the OBJ reader (mesh_file_obj.cpp's check, then assimp).
#include "fuzz_mesh.h"

namespace screwdem::fuzz {

int obj(const std::uint8_t* data, std::size_t size) {
  return read_mesh_file(data, size, "fuzz.obj");
}

}  // namespace screwdem::fuzz
