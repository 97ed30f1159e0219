// `screwdem run [SCENE] [--out DIR] [--resume | --from CHECKPOINT]`: the main job.
#include <cstdio>
#include <memory>
#include <string>

#include "app/run_job.h"
#include "core/error.h"
#include "io/scene_file.h"
#include "tools/commands.h"

namespace screwdem::cli {

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "Run a scene (default: the built-in scene) and write its results");
  cmd->footer(kExitCodesHelp);
  auto scene_path = std::make_shared<std::string>();
  auto options = std::make_shared<RunOptions>();
  auto quiet = std::make_shared<bool>(false);
  cmd->add_option("scene", *scene_path, "Scene file (TOML); omitted: the built-in default scene");
  cmd->add_option("-o,--out", options->out_dir, "Output folder (created if missing)")
      ->capture_default_str();
  cmd->add_option("-t,--threads", options->threads, "Threads (0: the scene's setting, all cores)")
      ->check(kThreadCount);
  cmd->add_flag("-q,--quiet", *quiet, "No progress line");
  // for `screwdem sweep`, which runs each case as a child and reads this file
  cmd->add_option("--progress-file", options->progress_file,
                  "Keep FILE up to date with the fraction done")
      ->group("");
  auto* resume =
      cmd->add_flag("--resume", options->resume,
                    "Continue the run in the output folder from its checkpoint.h5 (same scene; "
                    "the same threads give the same bits as an uninterrupted run)");
  cmd->add_option("--from", options->start_from,
                  "Start from a checkpoint written before the bodies moved (settled.h5) by a scene "
                  "that differs "
                  "only in speeds, run duration and output")
      ->excludes(resume);
  cmd->callback([=]() {
    const SceneSetup setup = scene_path->empty()
                                 ? read_setup_text(builtin_scene_text(), "<built-in default scene>")
                                 : read_setup_file(*scene_path);
    const Scene& scene = setup.scene;
    options->progress = !*quiet;
    std::printf("screwdem run: scene '%s' (%s), dt = %.3g s, writing to %s\n", scene.name.c_str(),
                scene.source_file.c_str(), scene.dt, options->out_dir.c_str());
    if (setup.feeder.present)
      std::printf("  screw %s turns at %+.0f rpm about +x: conveys toward the outlet at x = %.3f m\n",
                  setup.feeder.design.name.c_str(), setup.feeder.rpm,
                  setup.feeder.dimensions.casing_length);
    if (options->resume)
      std::printf("  resuming from %s/checkpoint.h5\n", options->out_dir.c_str());
    if (!options->start_from.empty())
      std::printf("  starting from %s\n", options->start_from.c_str());
    std::fflush(stdout);
    const RunSummary r = run_job(setup, *options);
    if (r.resumed_at >= 0) std::printf("screwdem run: resumed at t = %.6g s\n", r.resumed_at);
    if (r.started_at >= 0)
      std::printf("screwdem run: started from the bed at t = %.6g s\n", r.started_at);
    std::printf("screwdem run: %s after %.4f s simulated in %.1f s wall (%.3g particle-steps/s, %d threads)\n",
                status_name(r.status), r.simulated_time, r.wall_time, r.particle_steps_per_second, r.threads);
    if (r.stepping_time > 0) {
      std::printf("  stepping loop %.1f s:", r.stepping_time);
      for (const auto& [stage, t] : r.stage_times)
        std::printf(" %s %.0f%%", stage.c_str(), 100.0 * t / r.stepping_time);
      std::printf("\n");
    }
    std::printf("  particles %llu in the domain, %llu inserted, %llu discharged, %llu lost\n",
                static_cast<unsigned long long>(r.particles), static_cast<unsigned long long>(r.inserted),
                static_cast<unsigned long long>(r.discharged), static_cast<unsigned long long>(r.lost));
    if (!r.regime.empty())
      std::printf("  flow: %s, mean %.0f particles/s (%.4g kg/s) from t = %.2f s to %.2f s\n", r.regime.c_str(),
                  r.mean_flowrate, r.mean_flowrate_kg, r.steady_from, r.steady_to);
    if (!r.bulk_line.empty()) std::printf("  bulk test: %s\n", r.bulk_line.c_str());
    std::printf(
        "outputs:\n  %s   (HDF5: series, snapshots, scene)\n  %s   (XDMF: open in ParaView with "
        "the Xdmf3 reader: particles, walls, the turning screw)\n",
        r.h5_path.c_str(), r.xdmf_path.c_str());
    for (const std::string& p : r.paraview_files) std::printf("  %s   (ParaView)\n", p.c_str());
    std::printf("  %s\n", r.summary_path.c_str());
    for (const std::string& p : r.plots) std::printf("  %s\n", p.c_str());
    if (!r.checkpoint_path.empty())
      std::printf("  %s   (checkpoint: the last state)\n", r.checkpoint_path.c_str());
    if (r.status == RunStatus::interrupted) {
      if (!r.checkpoint_path.empty())
        std::printf("continue with: screwdem run %s--out %s --resume\n",
                    scene_path->empty() ? "" : (*scene_path + " ").c_str(), options->out_dir.c_str());
      std::fflush(stdout);
      throw exit_with(kExitInterrupted);
    }
  });
}

}  // namespace screwdem::cli
