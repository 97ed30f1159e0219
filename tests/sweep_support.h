// The tiny feeder and 2 x 2 sweep that the sweep tests run: 300 particles
// of a softer powder (a longer time step) in a shallow bin, a short casing,
// a coarse blade level set and runs of a tenth of a second, so that a whole
// sweep takes seconds and still discharges.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace screwdem::test {

namespace fs = std::filesystem;

inline std::string tiny_feeder_text() {
  return "[scene]\nname = \"tiny-feeder\"\nthreads = 1\n"
         "[effects]\ncohesion = true\n"
         "[[materials]]\nname = \"powder\"\nyoungs_modulus = 1e7\n"
         "[[materials]]\nname = \"steel\"\nyoungs_modulus = 1e7\n"
         "[contact]\ncohesion = 5.0\n"
         "[[particle_types]]\nname = \"particle\"\nmaterial = \"powder\"\ndiameter = 0.004\n"
         "[feeder]\nbin_length = 0.072\nbin_width = 0.050\nbin_height = 0.030\n"
         "casing_length = 0.008\nwall_material = \"steel\"\nscrew = \"A\"\nvoxel_size = 0.0004\n"
         "facets_per_turn = 64\nparticles = 300\npour_depth = 0.010\nrpm = 600\n"
         "[settle]\nmin_time = 0.01\nmax_time = 0.1\nkinetic_energy_per_particle = 1e-7\n"
         "[run]\nduration = 0.2\n"
         "[measure]\nflowrate_window = 0.02\nsteady_after = 0.02\narch_time = 0.04\n"
         "drive_torque = true\n"
         "[output]\nsnapshot_interval = 0.05\nseries_interval = 0.002\n";
}

/// 2 cohesion levels x 2 speeds over the tiny feeder; each speed starts
/// from the bed of its cohesion level.
inline std::string tiny_sweep_text() {
  return "[sweep]\nname = \"tiny\"\nbase = \"tiny-feeder.toml\"\ncheckpoint_interval = 0.01\n"
         "[set]\n\"run.duration\" = 0.1\n"
         "[parameters]\n\"contact.cohesion\" = [0, 5]\n\"feeder.rpm\" = [300, 600]\n";
}

/// A folder for one test with the tiny feeder and sweep in it.
inline fs::path tiny_sweep_dir(const std::string& name) {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  const fs::path d = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "sweep" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "tiny-feeder.toml") << tiny_feeder_text();
  std::ofstream(d / "tiny.toml") << tiny_sweep_text();
  return d;
}

inline std::string slurp(const fs::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

/// A command in its own process group, stdout and stderr to `log`.
inline pid_t start_command(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (!std::freopen(log.c_str(), "w", stdout)) _exit(126);
    dup2(fileno(stdout), STDERR_FILENO);
    std::vector<std::string> all = args;
    std::vector<char*> argv;
    for (std::string& s : all) argv.push_back(s.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

/// Wait for it; past `timeout` its whole group is killed and the test fails.
inline int wait_command(pid_t pid, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      FAIL("the command did not end in " << timeout_s << " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// `screwdem sweep tiny.toml --out OUT ARGS...` in `dir`, its output in
/// dir/LOG; the exit status.
inline int run_sweep(const fs::path& dir, const std::string& log,
                     const std::vector<std::string>& args, double timeout_s = 120) {
  std::vector<std::string> all = {
      SCREWDEM_CLI,           "sweep",  (dir / "tiny.toml").string(), "--out",
      (dir / "out").string(), "--quiet"};
  all.insert(all.end(), args.begin(), args.end());
  return wait_command(start_command(all, dir / log), timeout_s);
}

}  // namespace screwdem::test
