#include "core/text_file.h"

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"

namespace screwdem {

std::string read_text_file(const std::string& path, const std::string& what) {
  // a folder opens as a stream that reads nothing: it would pass as empty
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(path + ": is a folder, expected " + what);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(path + ": cannot open " + what +
                (errno != 0 ? ": " + system_reason(errno) : std::string()));
  // read in pieces up to the limit: a device or a pipe (/dev/zero) has no
  // size to check first, and would fill the memory
  std::string text;
  char piece[1 << 16];
  while (in.read(piece, sizeof piece) || in.gcount() > 0) {
    text.append(piece, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTextFileBytes)
      throw Error(path + ": more than " + std::to_string(kMaxTextFileBytes >> 20) +
                  " MiB, expected " + what + " (a text file)");
  }
  if (in.bad()) throw Error(path + ": cannot read " + what + " to its end");
  return text;
}

}  // namespace screwdem
