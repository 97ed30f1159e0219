// `screwdem bench ...`: benchmarks (not tests): they print rates, never judge.
#include "tools/commands.h"

namespace screwdem::cli {

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Benchmarks: particle-steps per second, ns per query");
  cmd->require_subcommand(1);
  add_bench_core_command(*cmd);
}

}  // namespace screwdem::cli
