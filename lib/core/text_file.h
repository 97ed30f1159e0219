// Whole input files (scenes, sweeps, designs) read into memory, with the
// reasons one cannot be: a folder given where a file was meant is named as
// such instead of reading as an empty file.
#pragma once

#include <string>

namespace screwdem {

/// The bytes of the file at `path`. Throws Error naming `path` and `what`
/// ("the scene file"): "PATH: is a folder, expected the scene file", or
/// "PATH: cannot open the scene file: No such file or directory".
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace screwdem
