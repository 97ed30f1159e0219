// `screwdem judge RUN...`: the working-range protocol's verdict on finished
// feeder runs (a run's --out folder, a sweep case, a range probe): the
// regime told apart from an emptied bin, the designer's figures, pictures.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/feeder_verdict.h"
#include "core/error.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

struct JudgeArgs {
  std::vector<std::string> folders;
  std::string scene;
};

// a figure, or "-" where the run gives none (DischargeFigures' -1)
std::string figure(double v, const char* format) {
  if (!(v >= 0)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

int judge(const JudgeArgs& a) {
  int unfinished = 0;
  for (const std::string& folder : a.folders) {
    if (!std::filesystem::is_directory(folder)) {
      std::fprintf(stderr, "screwdem: error: %s: no such folder, expected a run's folder\n",
                   folder.c_str());
      ++unfinished;
      continue;
    }
    const auto j = judge_run_folder(folder, a.scene, folder);
    if (!j) {
      std::fprintf(stderr,
                   "screwdem: error: %s: not a completed run (no summary.json saying completed)\n",
                   folder.c_str());
      ++unfinished;
      continue;
    }
    const DischargeFigures& f = j->figures;
    std::printf("%s: %s: %s\n", folder.c_str(), regime_name(j->regime.regime),
                j->regime.reason.c_str());
    std::printf("  bed above the screw at the end: %.0f particles (empty below %.0f)\n",
                j->regime.bed_at_end, j->min_bed);
    std::printf("  mass flow %.4g kg/s, volumetric efficiency %s, CV over a blade pass %s, "
                "over a revolution %s, specific drive energy %s J/kg\n",
                f.mean_mass_flow, figure(f.volumetric_efficiency, "%.3g").c_str(),
                figure(f.cv_blade_pass, "%.3g").c_str(), figure(f.cv_revolution, "%.3g").c_str(),
                figure(f.specific_drive_energy, "%.4g").c_str());
    for (const std::string& p : j->pictures) std::printf("  %s\n", p.c_str());
  }
  return unfinished ? 1 : 0;
}

}  // namespace

void add_judge_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "judge", "The working-range protocol's verdict on finished feeder runs: regime (an emptied "
               "bin told from an arch), flow figures, pictures");
  auto a = std::make_shared<JudgeArgs>();
  cmd->add_option("runs", a->folders, "Run folders (with summary.json and the run's HDF5 file)")
      ->required();
  cmd->add_option("--scene", a->scene,
                  "The run's scene file (default: scene.toml in each folder, as sweeps write; "
                  "else the scene the run recorded in its HDF5 file)");
  cmd->callback([a]() {
    const int rc = judge(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace screwdem::cli
