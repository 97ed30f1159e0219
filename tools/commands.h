// Subcommands of the `screwdem` tool; each file adds one to the app.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace screwdem::cli {

/// Exit statuses, the same for every command (README, "Exit codes").
inline constexpr int kExitCompleted = 0;    ///< done
inline constexpr int kExitInputError = 1;   ///< bad input or environment (scene, mesh, disk)
inline constexpr int kExitUsage = 2;        ///< bad command line
inline constexpr int kExitRunFailed = 3;    ///< a run (a sweep's case) failed: summary.json says why
inline constexpr int kExitInterrupted = 4;  ///< stopped by SIGINT/SIGTERM: resume with --resume

/// The statuses in words, for --help.
inline constexpr const char* kExitCodesHelp =
    "Exit status: 0 completed; 1 error in the input or the environment (bad scene, mesh, design, "
    "checkpoint; a file that cannot be written); 2 bad command line; 3 the run failed "
    "(non-finite state, particles lost beyond [run] max_lost_fraction; for a sweep: a case "
    "failed; summary.json says why); 4 interrupted by SIGINT or SIGTERM (checkpoint written, "
    "continue with --resume, or the same sweep command).";

/// Checks of option values, refused with exit 2 before anything runs: a
/// thread count (0: the scene's setting or all cores; no more than the
/// scene key allows), a count of concurrent jobs (0: as the cores allow), a
/// case or bed index, and lengths and times that must be above zero.
inline constexpr int kMaxThreads = 1024;
inline const CLI::Range kThreadCount(0, kMaxThreads, "THREADS in [0, 1024]");
inline const CLI::Range kJobCount(0, kMaxThreads, "JOBS in [0, 1024]");
inline const CLI::Range kIndex(0, 1 << 30, "INDEX >= 0");
/// The benchmarks' and studies' counts: thread counts to time (at least 1),
/// steps or queries a timing, timings a case (a count of 0 divided by zero).
inline const CLI::Range kTimedThreads(1, kMaxThreads, "THREADS in [1, 1024]");
inline const CLI::Range kStepCount(1, 1000000000, "COUNT in [1, 1e9]");
inline const CLI::Range kRepeatCount(1, 1000, "REPEATS in [1, 1000]");
inline const CLI::Range kParticleCount(1, 100000000, "PARTICLES in [1, 1e8]");
inline const CLI::Validator kAboveZero(
    [](std::string& text) {
      const double v = std::strtod(text.c_str(), nullptr);
      return v > 0 && v < 1e30 ? std::string() : "expected a number above 0, got " + text;
    },
    "> 0");

/// A number in [lo, hi], not NaN (CLI::Range lets NaN through: no comparison holds).
inline CLI::Validator finite_range(double lo, double hi) {
  char bounds[64];
  std::snprintf(bounds, sizeof bounds, "[%g, %g]", lo, hi);
  const std::string range = bounds;
  return CLI::Validator(
      [lo, hi, range](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && v >= lo && v <= hi) return std::string();
        return "expected a number in " + range + ", got " + text;
      },
      "NUMBER in " + range);
}

/// Thrown by a command to end with `code` (no message: the command printed its own).
inline CLI::RuntimeError exit_with(int code) { return CLI::RuntimeError(code); }

void add_run_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_screw_command(CLI::App& app);
void add_sdf_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_range_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_judge_command(CLI::App& app);
void add_bench_core_command(CLI::App& bench);
void add_bench_threads_command(CLI::App& bench);
void add_bench_feeder_command(CLI::App& bench);
void add_bench_scale_command(CLI::App& bench);
void add_study_command(CLI::App& app);
void add_study_timestep_command(CLI::App& study);
void add_study_skin_command(CLI::App& study);
void add_study_geometry_commands(CLI::App& study);
void add_bench_sdf_command(CLI::App& bench);

}  // namespace screwdem::cli
