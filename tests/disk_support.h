// Full disks for the tests: a small tmpfs mounted for one test (root only),
// filled to the last byte, and /dev/full behind a file name.
#pragma once

#include <sys/mount.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace screwdem::test {

/// A tmpfs of `bytes` mounted at `folder` while this lives. Mounting needs
/// root (CAP_SYS_ADMIN); when it fails, mounted() is false and why() says
/// why, for the test to WARN and skip.
class SmallDisk {
 public:
  SmallDisk(const std::filesystem::path& folder, std::size_t bytes) : folder_(folder) {
    std::error_code ec;
    std::filesystem::create_directories(folder_, ec);
    const std::string options = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", folder_.c_str(), "tmpfs", 0, options.c_str()) == 0)
      mounted_ = true;
    else
      why_ = "cannot mount a tmpfs at " + folder_.string() + " (" + std::strerror(errno) +
             "); run the tests as root to check full disks";
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  ~SmallDisk() {
    if (mounted_) ::umount2(folder_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::filesystem::path& folder() const { return folder_; }

  /// Fill what is left with one file, but for about `leave` bytes (0: to
  /// the last byte the disk takes).
  void fill(std::size_t leave = 0) const {
    const std::string path = (folder_ / "filler").string();
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) return;
    std::setvbuf(f, nullptr, _IONBF, 0);
    const std::vector<char> block(4096, 'x');
    if (leave > 0) {
      std::vector<char> rest(free_bytes() > leave ? free_bytes() - leave : 0, 'x');
      std::fwrite(rest.data(), 1, rest.size(), f);
      std::fclose(f);
      return;
    }
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
    }
    while (std::fwrite(block.data(), 1, 1, f) == 1) {
    }
    std::fclose(f);
  }

 private:
  std::size_t free_bytes() const {
    struct statvfs fs {};
    if (::statvfs(folder_.c_str(), &fs) != 0) return 0;
    return static_cast<std::size_t>(fs.f_bavail) * fs.f_frsize;
  }

  std::filesystem::path folder_;
  bool mounted_ = false;
  std::string why_;
};

/// Make `path` a symbolic link to /dev/full, where every write fails with
/// ENOSPC ("No space left on device"): a full disk behind one file name.
inline void link_to_dev_full(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  std::filesystem::create_symlink("/dev/full", path);
}

}  // namespace screwdem::test
