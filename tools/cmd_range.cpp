// `screwdem range [SCREW]`: up to what cohesion a screw keeps the powder
// flowing at one speed, by bisection on probe runs of the working-range
// protocol (docs/reproduction.md, "The working range"); under mpirun each
// round's probes run across the ranks.
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "app/range_job.h"
#include "app/rank_channel.h"
#include "core/error.h"
#include "io/toml_reader.h"
#include "core/stop_signals.h"
#include "app/child_process.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

struct RangeArgs {
  RangeJobSpec spec;
  std::vector<std::string> settings;
  bool no_confirm = false, quiet = false;
};

int run_range_command(RangeArgs& a) {
  RangeJobSpec& s = a.spec;
  // bad command-line values: status 2, as CLI11's own checks
  for (const std::string& kv : a.settings) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CLI::ValidationError(
          "--set", kv + ": expected KEY=VALUE, e.g. --set contact.sliding_friction=0.5");
    const std::string key = kv.substr(0, eq);
    // the range's own values, each with its option (a --set would override it unseen)
    for (const auto& [owned, option] :
         {std::pair{"contact.cohesion", "--low, --high"}, std::pair{"run.duration", "--duration"},
          std::pair{"feeder.rpm", "--rpm"}, std::pair{"feeder.screw", "the screw argument"}})
      if (key == owned)
        throw CLI::ValidationError("--set", kv + ": the range sets " + key + " itself; give " +
                                                option + " instead");
    const std::string value = kv.substr(eq + 1);
    try {
      parse_toml("value = " + value, "--set");  // written into each round's sweep file as it is
    } catch (const Error&) {
      throw CLI::ValidationError("--set", kv + ": the value '" + value +
                                              "' is not a TOML value (a number, true or false, "
                                              "or a string in quotes: KEY='\"text\"')");
    }
    s.settings.emplace_back(kv.substr(0, eq), value);
  }
  if (!(s.search.high > s.search.low))
    throw CLI::ValidationError("--high", "must be above --low (|mg|)");
  s.search.confirm = !a.no_confirm;
  s.progress = !a.quiet;
  if (s.out.empty()) s.out = "range-" + s.screw + "-" + cohesion_label(s.rpm) + "rpm";
  s.screwdem = self_executable();
  StopSignals stop;
  // under mpirun each round's probes are spread over the ranks; rank 0
  // searches and reports, the others run the probes it hands them
  std::unique_ptr<RankChannel> channel;
  if (launched_by_mpi()) channel = open_mpi_channel();
  RangeJobResult r;
  try {
    if (channel && channel->rank() != 0) {
      run_range_worker(s, *channel);
      return 0;
    }
    r = run_range_job(s, channel.get());
  } catch (const Error& e) {
    if (!channel) throw;
    std::fprintf(stderr, "screwdem: error (rank %d): %s\n", channel->rank(), e.what());
    std::fflush(stderr);
    channel->abort(1);
  }
  std::printf("\nscrew %s at %s rpm: %s\n", s.screw.c_str(), cohesion_label(s.rpm).c_str(),
              r.answer.summary.c_str());
  std::printf("evidence (%zu probes, each judged by the protocol):\n", r.probes.size());
  for (const RangeProbe& p : r.probes)
    std::printf("  k = %5s |mg|  %-13s %s\n", cohesion_label(p.cohesion).c_str(), p.regime.c_str(),
                p.reason.c_str());
  std::printf("  %s\n", r.json.c_str());
  if (r.stopped) {
    std::fprintf(stderr, "screwdem range: interrupted; run the same command again to continue\n");
    return 4;
  }
  if (r.failed > 0) {
    std::fprintf(stderr, "screwdem range: %d probe runs failed (their run.log says why)\n", r.failed);
    return 3;
  }
  return 0;
}

}  // namespace

void add_range_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "range", "The end of a screw's working range: the cohesion where its flow turns into a "
               "stable arch, by bisection on probe runs (docs/reproduction.md)");
  auto a = std::make_shared<RangeArgs>();
  cmd->add_option("screw", a->spec.screw,
                  "A built-in design (A, B, C, D), a design .toml or a mesh file (default A)");
  cmd->add_option("--rpm", a->spec.rpm, "Screw speed, rev/min (default 600)")
      ->check(finite_range(1e-6, 1e5));  // feeder.rpm's range, above 0
  cmd->add_option("--base", a->spec.base,
                  "Base feeder scene (default: builtin, the reduced feeder)");
  cmd->add_option("--low", a->spec.search.low, "Least cohesion probed, |mg| (default 0)")
      ->check(finite_range(0.0, 1e6));
  cmd->add_option("--high", a->spec.search.high, "Most cohesion probed, |mg| (default 25)")
      ->check(finite_range(0.0, 1e6));
  cmd->add_option("--resolution", a->spec.search.resolution,
                  "Bracket width to stop at, |mg| (default 0.5)")
      ->check(kAboveZero);
  cmd->add_option("--duration", a->spec.duration, "Seconds of turning per probe (default 4)")
      ->check(kAboveZero);
  cmd->add_option("-j,--jobs", a->spec.search.parallel,
                  "Probes side by side in each round (default 1; under mpirun at least one a "
                  "rank, spread over the ranks)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->add_option("-t,--threads", a->spec.threads, "Threads per probe (0: the cores shared)")
      ->check(kThreadCount);
  cmd->add_option("-o,--out", a->spec.out,
                  "Output folder (default range-SCREW-RPMrpm); a second run continues it");
  cmd->add_option("--set", a->settings, "KEY=VALUE set in every probe's scene (repeatable)");
  cmd->add_flag("--no-confirm", a->no_confirm,
                "Skip the probe one step above the first arch (which catches a noisy boundary)");
  cmd->add_flag("-q,--quiet", a->quiet, "No live progress line");
  cmd->callback([a]() {
    const int rc = run_range_command(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace screwdem::cli
