// Subcommands of the `screwdem` tool; each file adds one to the app.
#pragma once

#include <CLI/CLI.hpp>

namespace screwdem::cli {

void add_run_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_screw_command(CLI::App& app);
void add_sdf_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_range_command(CLI::App& app);
void add_judge_command(CLI::App& app);
void add_bench_core_command(CLI::App& bench);
void add_bench_threads_command(CLI::App& bench);
void add_bench_feeder_command(CLI::App& bench);
void add_study_command(CLI::App& app);
void add_study_timestep_command(CLI::App& study);
void add_study_skin_command(CLI::App& study);
void add_study_geometry_commands(CLI::App& study);
void add_bench_sdf_command(CLI::App& bench);

}  // namespace screwdem::cli
