// What the three mesh targets share: read a file of one format from memory,
// then check what came back against read_mesh's promises and run the mesh
// checks (self-intersection included) over it.
#pragma once

#include "fuzz_entry.h"

namespace screwdem::fuzz {

/// `name` gives the format by its extension ("fuzz.stl").
int read_mesh_file(const std::uint8_t* data, std::size_t size, const char* name);

}  // namespace screwdem::fuzz
