#include "app/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace screwdem {

std::string ChildExit::describe() const {
  if (signal) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit status " + std::to_string(code);
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log) {
  // everything the child needs is made before fork: it only calls
  // async-signal-safe functions until exec
  std::vector<std::string> args = argv;
  std::vector<char*> c_args;
  for (std::string& a : args) c_args.push_back(a.data());
  c_args.push_back(nullptr);
  const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (out < 0) throw Error(log + ": cannot open the log: " + std::strerror(errno));
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) {
    close(out);
    throw Error(std::string("cannot start a process: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    // a sweep that dies (killed, its job cancelled) stops its cases cleanly
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(125);
    dup2(out, STDOUT_FILENO);
    dup2(out, STDERR_FILENO);
    const int null_in = open("/dev/null", O_RDONLY);
    if (null_in >= 0) dup2(null_in, STDIN_FILENO);
    execv(c_args[0], c_args.data());
    const char msg[] = "screwdem sweep: cannot execute the case's screwdem run\n";
    [[maybe_unused]] const ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  close(out);
}

ChildProcess::~ChildProcess() {
  if (pid_ <= 0) return;
  terminate();
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

std::optional<ChildExit> ChildProcess::poll() {
  if (pid_ <= 0) return std::nullopt;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0 || (r < 0 && errno == EINTR)) return std::nullopt;
  pid_ = -1;
  ChildExit e;
  if (r > 0 && WIFEXITED(status)) e.code = WEXITSTATUS(status);
  if (r > 0 && WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  return e;
}

void ChildProcess::terminate() {
  if (pid_ > 0) kill(pid_, SIGTERM);
}

std::string self_executable() {
  // The children exec /proc/self/exe itself rather than the path it names:
  // it stays the binary this sweep started with even when a rebuild
  // replaces the file meanwhile (the path then reads "... (deleted)" and
  // cannot be executed). A fork's /proc/self/exe is its parent's.
  std::error_code ec;
  const bool found = !std::filesystem::read_symlink("/proc/self/exe", ec).empty();
  if (ec || !found)
    throw Error("cannot find the screwdem executable (/proc/self/exe): " + ec.message());
  return "/proc/self/exe";
}

}  // namespace screwdem
