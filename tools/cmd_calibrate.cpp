// `screwdem calibrate FILE`: fit scene parameters (friction, cohesion, ...)
// to measured bulk-test targets by rounds of probe runs, each round a sweep
// (here, or under mpirun across the ranks); a second run continues.
#include <cstdio>
#include <memory>
#include <string>

#include "app/calibration_file.h"
#include "app/calibration_job.h"
#include "app/child_process.h"
#include "app/rank_channel.h"
#include "core/error.h"
#include "core/stop_signals.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

struct CalibrateArgs {
  std::string file;
  CalibrationJobOptions options;
  bool quiet = false;
};

int run_calibrate_command(CalibrateArgs& a) {
  const CalibrationSpec spec = read_calibration_file(a.file);
  CalibrationJobOptions o = a.options;
  if (o.out.empty()) o.out = spec.output.empty() ? spec.name + "-calibration" : spec.output;
  o.progress = !a.quiet;
  o.screwdem = self_executable();
  StopSignals stop;
  std::unique_ptr<RankChannel> channel;
  if (launched_by_mpi()) channel = open_mpi_channel();
  CalibrationJobResult r;
  try {
    if (channel && channel->rank() != 0) {
      run_calibration_worker(spec, o, *channel);
      return kExitCompleted;
    }
    r = run_calibration_job(spec, o, channel.get());
  } catch (const Error& e) {
    if (!channel) throw;
    std::fprintf(stderr, "screwdem: error (rank %d): %s\n", channel->rank(), e.what());
    std::fflush(stderr);
    channel->abort(1);
  }
  std::printf("\n%s\n  %s\n  %s\n", r.report.c_str(), r.markdown.c_str(), r.json.c_str());
  if (r.fit.stopped) {
    std::fprintf(stderr,
                 "screwdem calibrate: interrupted; run the same command again to continue "
                 "(finished probe runs are not run again)\n");
    return kExitInterrupted;
  }
  if (r.failed > 0) {
    std::fprintf(stderr, "screwdem calibrate: %d probe runs failed (their run.log says why)\n",
                 r.failed);
    return kExitRunFailed;
  }
  return kExitCompleted;
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "calibrate", "Fit scene parameters (friction, cohesion, ...) to measured bulk-test targets "
                   "by rounds of probe runs (docs/powder.md, \"Calibration\")");
  cmd->footer(kExitCodesHelp);
  auto a = std::make_shared<CalibrateArgs>();
  cmd->add_option("file", a->file, "Calibration file (TOML, see docs/powder.md)")->required();
  cmd->add_option("-o,--out", a->options.out,
                  "Output folder (default: [calibration] output, or NAME-calibration); a second "
                  "run continues it");
  cmd->add_option("-j,--jobs", a->options.jobs,
                  "Probe runs at a time on this machine (on each rank under mpirun); 0: as many "
                  "as the cores allow")
      ->check(kJobCount);
  cmd->add_option("-t,--threads", a->options.threads,
                  "Threads per probe run (0: the cores shared among the jobs)")
      ->check(kThreadCount);
  cmd->add_flag("-q,--quiet", a->quiet, "No live progress line");
  cmd->callback([a]() {
    const int rc = run_calibrate_command(*a);
    if (rc != kExitCompleted) throw exit_with(rc);
  });
}

}  // namespace screwdem::cli
