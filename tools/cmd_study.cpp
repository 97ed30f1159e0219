// `screwdem study ...`: accuracy against time. Each study prints a table,
// writes it as CSV and draws error against cost (docs/accuracy.md).
#include "tools/commands.h"

namespace screwdem::cli {

void add_study_command(CLI::App& app) {
  auto* study = app.add_subcommand(
      "study", "Accuracy against time: voxel size, mesh resolution, time step, skin");
  study->require_subcommand(1);
  add_study_geometry_commands(*study);
  add_study_timestep_command(*study);
  add_study_skin_command(*study);
}

}  // namespace screwdem::cli
