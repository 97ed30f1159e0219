// `screwdem sweep SWEEP`: every case of a sweep file, here N at a time, under
// mpirun across ranks, or one case per job-array element (--case I); then
// the table, plots and report of what has finished.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "core/error.h"
#include "app/child_process.h"
#include "app/rank_channel.h"
#include "app/sweep_file.h"
#include "app/sweep_plan.h"
#include "app/sweep_report.h"
#include "app/sweep_runner.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string file, out;
  int jobs = 0, threads = 0;
  int case_index = -1, bed_index = -1;
  bool quiet = false, list = false, report_only = false;
};

void print_list(const SweepPlan& plan, const std::string& out) {
  std::printf("sweep %s: %zu cases, %zu shared beds, output %s\n", plan.spec.name.c_str(),
              plan.cases(), plan.beds, out.c_str());
  for (std::size_t b = 0; b < plan.beds; ++b)
    std::printf("bed  %3zu  %s  (%zu cases start from it)\n", b, plan.tasks[b].name.c_str(),
                plan.tasks[b].runs.size());
  for (std::size_t c = 0; c < plan.cases(); ++c) {
    const SweepTask& t = plan.tasks[plan.beds + c];
    std::printf("case %3zu  %s%s\n", c, t.name.c_str(),
                t.bed >= 0 ? ("  (bed " + std::to_string(t.bed) + ")").c_str() : "");
  }
  double work = 0;
  for (const SweepTask& t : plan.tasks) work += t.work;
  std::printf(
      "estimated work: %.3g particle-steps (divide by a measured particle-steps/s, e.g. "
      "from a case's summary.json, for the time)\n",
      work);
  std::printf("job arrays: --bed 0..%zd first (optional), then --case 0..%zu\n",
              static_cast<std::ptrdiff_t>(plan.beds) - 1, plan.cases() - 1);
}

void print_report(const SweepReportFiles& r) {
  std::printf("results: %d of %d cases finished\n  %s\n  %s\n", r.finished, r.cases, r.csv.c_str(),
              r.h5.c_str());
  for (const std::string& p : r.plots) std::printf("  %s\n", p.c_str());
  std::printf("  %s   (report)\n", r.markdown.c_str());
  for (const std::string& n : r.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
}

int finish(const SweepPlan& plan, const SweepArgs& a, const SweepOutcome& o, bool report) {
  if (report) print_report(write_sweep_report(plan, a.out));
  for (const std::string& f : o.failures) std::fprintf(stderr, "failed: %s\n", f.c_str());
  if (!o.ok()) {
    std::fprintf(
        stderr,
        "screwdem sweep: %d done, %d finished before, %d failed, %d not started%s; run the "
        "same command again to continue (finished tasks are skipped, stopped ones resume)\n",
        o.done, o.skipped, o.failed, o.not_started, o.stopped ? " (stopped)" : "");
    // a stopped sweep's running cases end as interrupted, not failed
    return o.stopped ? kExitInterrupted : kExitRunFailed;
  }
  std::printf("screwdem sweep: %d done, %d finished before\n", o.done, o.skipped);
  return kExitCompleted;
}

int run_sweep_command(const SweepArgs& args) {
  SweepArgs a = args;
  const SweepSpec spec = read_sweep_file(a.file);
  if (a.out.empty()) a.out = spec.output.empty() ? spec.name + "-sweep" : spec.output;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  SweepRunOptions o;
  o.out = a.out;
  o.jobs = a.jobs;
  o.threads = a.threads;
  o.progress = !a.quiet;

  if (launched_by_mpi()) {
    if (a.list || a.report_only || a.case_index >= 0 || a.bed_index >= 0)
      throw Error("--list, --report, --case and --bed are for one process, not under mpirun");
    std::unique_ptr<RankChannel> channel = open_mpi_channel();
    try {
      const SweepPlan plan = make_plan(spec, cores);
      o.screwdem = self_executable();
      if (channel->rank() != 0) {
        run_sweep_worker(plan, o, *channel);
        return 0;
      }
      const SweepOutcome outcome = run_sweep_coordinator(plan, o, *channel);
      return finish(plan, a, outcome, true);
    } catch (const Error& e) {
      std::fprintf(stderr, "screwdem: error (rank %d): %s\n", channel->rank(), e.what());
      std::fflush(stderr);
      channel->abort(1);
    }
  }

  const SweepPlan plan = make_plan(spec, cores);
  if (a.list) {
    print_list(plan, a.out);
    return 0;
  }
  if (a.report_only) {
    print_report(write_sweep_report(plan, a.out));
    return 0;
  }
  o.screwdem = self_executable();
  if (a.case_index >= 0 || a.bed_index >= 0) {
    // one element of a job array: its task (and a case's bed, which another
    // element may be running: then it waits for it)
    std::size_t task = 0;
    if (a.case_index >= 0) {
      if (static_cast<std::size_t>(a.case_index) >= plan.cases())
        throw Error("--case " + std::to_string(a.case_index) + ": the sweep has cases 0.." +
                    std::to_string(plan.cases() - 1));
      task = plan.beds + static_cast<std::size_t>(a.case_index);
    } else {
      if (static_cast<std::size_t>(a.bed_index) >= plan.beds)
        throw Error("--bed " + std::to_string(a.bed_index) + ": the sweep has " +
                    std::to_string(plan.beds) + " shared beds");
      task = static_cast<std::size_t>(a.bed_index);
    }
    o.selected.assign(plan.tasks.size(), false);
    o.selected[task] = true;
    o.job_array = true;
    o.jobs = 1;
    return finish(plan, a, run_sweep_here(plan, o), false);
  }
  return finish(plan, a, run_sweep_here(plan, o), true);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sweep", "Run every case of a sweep file (a product of scene values) and compare them");
  cmd->footer(kExitCodesHelp);
  auto args = std::make_shared<SweepArgs>();
  cmd->add_option("sweep", args->file, "Sweep file (TOML, see docs/sweeps.md)")->required();
  cmd->add_option(
      "-o,--out", args->out,
      "Output folder (default: [sweep] output, or NAME-sweep); a second run continues it");
  cmd->add_option("-j,--jobs", args->jobs,
                  "Tasks at a time on this machine (on each rank under mpirun); 0: as many as the "
                  "cores allow")
      ->check(kJobCount);
  cmd->add_option("-t,--threads", args->threads,
                  "Threads per task (0: the cores shared among the jobs)")
      ->check(kThreadCount);
  cmd->add_flag("-q,--quiet", args->quiet, "No live progress line (task lines are still printed)");
  auto* list =
      cmd->add_flag("--list", args->list, "List the cases and shared beds with their numbers");
  auto* one = cmd->add_option("--case", args->case_index,
                              "Run only case I (a job-array element), its bed first if needed")
                 ->check(kIndex);
  auto* bed =
      cmd->add_option("--bed", args->bed_index, "Run only shared bed I (a job-array element)")
          ->check(kIndex);
  auto* report = cmd->add_flag("--report", args->report_only,
                               "Only write the table, plots and report of what has finished");
  one->excludes(bed)->excludes(list)->excludes(report);
  bed->excludes(list)->excludes(report);
  list->excludes(report);
  cmd->callback([args]() {
    const int rc = run_sweep_command(*args);
    if (rc != kExitCompleted) throw exit_with(rc);
  });
}

}  // namespace screwdem::cli
