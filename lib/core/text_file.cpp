#include "core/text_file.h"

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(path + ": cannot read " + what + " to its end");
  return text.str();
}

}  // namespace screwdem
