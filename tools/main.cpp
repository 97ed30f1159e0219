// screwdem: DEM simulation of screw feeders on signed-distance geometry.
#include <cstdio>
#include <exception>

#include "core/error.h"
#include "core/memory_reuse.h"
#include "tools/commands.h"

int main(int argc, char** argv) {
  screwdem::keep_freed_memory();  // no page faults for each rebuild's new lists
  CLI::App app{"screwdem: DEM of screw feeders for cohesive powders, on signed-distance geometry"};
  app.require_subcommand(1);
  screwdem::cli::add_run_command(app);
  screwdem::cli::add_bench_command(app);
  screwdem::cli::add_screw_command(app);
  screwdem::cli::add_sdf_command(app);
  screwdem::cli::add_export_command(app);
  screwdem::cli::add_study_command(app);
  screwdem::cli::add_sweep_command(app);
  screwdem::cli::add_range_command(app);
  screwdem::cli::add_judge_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const screwdem::Error& e) {
    std::fprintf(stderr, "screwdem: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screwdem: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
