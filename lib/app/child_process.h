// A `screwdem run` child of the sweep: started with its output to a log
// file, polled without blocking, asked to stop with SIGTERM (it writes a
// checkpoint and exits). Each case is its own process, so a case that
// crashes or is killed leaves the others running, and no two cases share a
// process's signal handlers or HDF5 library.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace screwdem {

/// How a child ended.
struct ChildExit {
  int code = -1;                 ///< exit status (-1: killed by a signal)
  int signal = 0;                ///< the signal that killed it (0: none)
  std::string describe() const;  ///< "exit status 1", "killed by signal 9"
};

class ChildProcess {
 public:
  /// fork and exec `argv` (argv[0] the program's path), stdout and stderr
  /// appended to `log`. The child gets SIGTERM if this process dies.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log);
  ChildProcess(ChildProcess&& o) noexcept : pid_(o.pid_) { o.pid_ = -1; }
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  /// A child still running here is asked to stop and waited for.
  ~ChildProcess();

  /// Its exit, once it has ended (never blocks).
  std::optional<ChildExit> poll();
  /// Ask it to stop cleanly (SIGTERM).
  void terminate();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

/// A path that executes the running executable: /proc/self/exe, which
/// keeps naming this binary even if its file is replaced by a rebuild.
std::string self_executable();

}  // namespace screwdem
