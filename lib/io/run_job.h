// The main job: run a scene from start to end, writing its HDF5 file, XDMF
// companion and summary into one output folder.
#pragma once

#include <cstdint>
#include <string>

#include "dem/scene.h"

namespace screwdem {

struct RunOptions {
  std::string out_dir = "screwdem-out";  ///< created if missing
  int threads = 0;                        ///< 0: the scene's setting
  bool progress = true;                   ///< on a terminal only
};

/// What a run did, also written as summary.json in the output folder.
struct RunSummary {
  std::string status;  ///< "completed", "interrupted" (signal) or "failed"
  std::string message;
  std::string h5_path, xdmf_path, summary_path;
  double simulated_time = 0;  ///< s
  std::uint64_t steps = 0;
  std::uint64_t particles = 0, inserted = 0, discharged = 0, lost = 0;
  double settle_time = -1;    ///< s when the settle phase ended (-1: never)
  double wall_time = 0;       ///< s
  double particle_steps_per_second = 0;
  int threads = 1;
};

/// Run `scene` to its end. SIGINT and SIGTERM stop it cleanly (last
/// snapshot written, file closed). An Error during the run (a NaN, say) is
/// reported in the summary after what was written is saved, then rethrown.
RunSummary run_job(const Scene& scene, const RunOptions& options);

}  // namespace screwdem
