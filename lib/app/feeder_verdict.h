// The working-range protocol's judgement of a finished feeder run: its
// regime told apart from an emptied bin by the bed above the screw, the
// designer's discharge figures, and the pictures (the bed in the slab
// through the axis at the end, the discharge spectrum).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "feeder/feeder_judgement.h"
#include "io/run_record.h"
#include "io/scene_file.h"

namespace screwdem {

struct FeederJudgement {
  RegimeVerdict regime;
  DischargeFigures figures;
  BedLevel bed;
  double min_bed = 0;                ///< particles: below it the bin counts as empty
  std::vector<std::string> pictures;  ///< PNG files written
};

/// Particles in the bin's column over the trough's opening (-bin_length <
/// x < 0, |y| < casing radius, z > casing radius: where an arch stands; the
/// dead zones on the floor beside the trough do not count) in each snapshot
/// of `record`.
BedLevel bed_level(const RunRecord& record, const Feeder& feeder);

/// Judge the run of `setup` recorded in `record` between `run_start` and
/// `run_end` (s, the screw turning). With `picture_dir` non-empty, writes
/// arch.png (the last snapshot's slab through the axis) and spectrum.png
/// there.
FeederJudgement judge_feeder_run(const SceneSetup& setup, const RunRecord& record,
                                 double run_start, double run_end,
                                 const std::string& picture_dir, const std::string& title);

/// Judge the finished run in `folder` (its scene.toml, summary.json and
/// HDF5 file: a sweep case, a range probe, or a run's --out folder with the
/// scene given), writing judgement.json, arch.png and spectrum.png there.
/// nullopt when the run has not completed; throws Error naming the file when
/// it is not a feeder run.
std::optional<FeederJudgement> judge_run_folder(const std::string& folder,
                                                const std::string& scene_file,
                                                const std::string& title);

/// judgement.json: the regime, its reason and the designer's figures.
std::string judgement_json(const FeederJudgement& j);

}  // namespace screwdem
