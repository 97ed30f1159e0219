#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"

namespace screwdem {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int code) {
  throw Error(path + ": " + what + ": " + system_reason(code));
}

// fsync on a file and on its folder, so that the rename itself is durable
void sync_path(const std::string& path, const std::string& name_for_errors) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) fail(name_for_errors, "cannot open to sync", errno);
  const int rc = ::fsync(fd);
  const int code = errno;
  ::close(fd);
  if (rc != 0) fail(name_for_errors, "cannot sync to disk", code);
}

void sync_folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // a folder that cannot be opened to sync is not an error of the write
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string system_reason(int code) { return std::strerror(code); }

void write_file_atomically(const std::string& path, std::string_view contents) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) fail(path, "cannot write (" + tmp + ")", errno);
  const std::size_t written = std::fwrite(contents.data(), 1, contents.size(), f);
  int code = errno;
  bool ok = written == contents.size();
  if (ok && std::fflush(f) != 0) ok = false, code = errno;
  if (ok && ::fsync(fileno(f)) != 0) ok = false, code = errno;
  if (std::fclose(f) != 0 && ok) ok = false, code = errno;
  if (!ok) {
    std::remove(tmp.c_str());
    fail(path, "cannot write", code);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    code = errno;
    std::remove(tmp.c_str());
    fail(path, "cannot rename " + tmp + " into place", code);
  }
  sync_folder_of(path);
}

void sync_and_rename(const std::string& path, const std::string& target) {
  sync_path(path, target);
  if (std::rename(path.c_str(), target.c_str()) != 0) fail(target, "cannot rename " + path + " into place", errno);
  sync_folder_of(target);
}

}  // namespace screwdem
