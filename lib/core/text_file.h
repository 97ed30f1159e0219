// Whole input files (scenes, sweeps, designs) read into memory, with the
// reasons one cannot be: a folder given where a file was meant is named as
// such instead of reading as an empty file.
#pragma once

#include <cstddef>
#include <string>

namespace screwdem {

/// Input files larger than this are refused (a particle table of a million
/// rows is about 80 MiB; a device such as /dev/zero never ends).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{512} << 20;

/// The bytes of the file at `path`. Throws Error naming `path` and `what`
/// ("the scene file"): "PATH: is a folder, expected the scene file", or
/// "PATH: cannot open the scene file: No such file or directory", or
/// "PATH: more than 512 MiB, expected the scene file (a text file)".
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace screwdem
