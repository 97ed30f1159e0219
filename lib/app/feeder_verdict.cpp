#include "app/feeder_verdict.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/hdf5_file.h"
#include "app/run_summary_file.h"

namespace screwdem {

BedLevel bed_level(const RunRecord& record, const Feeder& feeder) {
  BedLevel bed;
  bed.particles = record.series("bed_over_screw");
  if (!bed.particles.empty()) {
    bed.time = record.series("time");
    return bed;
  }
  record.for_each_snapshot([&](const SnapshotParticles& s) {
    bed.time.push_back(s.time);
    bed.particles.push_back(
        bed_over_screw(s.position, feeder.dimensions.bin_length, feeder.dimensions.casing_radius));
  });
  return bed;
}

FeederJudgement judge_feeder_run(const SceneSetup& setup, const RunRecord& record,
                                 double run_start, double run_end,
                                 const std::string& picture_dir, const std::string& title) {
  FeederJudgement j;
  const Feeder& feeder = setup.feeder;
  const double d = 2 * setup.scene.particle_types.at(0).radius;
  j.bed = bed_level(record, feeder);
  const std::vector<double> time = record.series("time"), power = record.series("drive_power");
  const FeederVerdict v = judge_feeder_discharge(
      feeder, setup.measure, d,
      {record.discharge_times(), record.discharge_masses(), j.bed, run_start, run_end, time, power});
  j.regime = v.regime;
  j.figures = v.figures;
  j.min_bed = v.empty_bin_level;

  if (picture_dir.empty() || record.snapshot_times().empty()) return j;
  namespace fs = std::filesystem;
  const SnapshotParticles last = record.snapshot(record.snapshot_times().size() - 1);
  const SlabPicture slab = feeder_slab(
      feeder, d, last.position, last.velocity, last.radius,
      title + ": " + regime_name(j.regime.regime) + " at t = " + std::to_string(last.time).substr(0, 5) +
          " s (slab |y| < d through the axis)");
  const std::string arch = (fs::path(picture_dir) / "arch.png").string();
  plot_slab(arch, slab);
  j.pictures.push_back(arch);
  const std::string spectrum = (fs::path(picture_dir) / "spectrum.png").string();
  plot_discharge_spectrum(spectrum, j.figures, title + ": discharge spectrum");
  j.pictures.push_back(spectrum);
  return j;
}

std::string judgement_json(const FeederJudgement& j) {
  const RegimeVerdict& v = j.regime;
  const DischargeFigures& f = j.figures;
  nlohmann::ordered_json o;
  o["regime"] = regime_name(v.regime);
  o["regime_reason"] = v.reason;
  o["stopped_since_s"] = v.stopped_since;
  o["start_rate_particles_per_s"] = v.start_rate;
  o["end_rate_particles_per_s"] = v.end_rate;
  o["bed_above_screw_at_end"] = v.bed_at_end;
  o["empty_bin_level"] = j.min_bed;
  o["bin_emptied_at_s"] = v.emptied_at;
  o["judged_period_s"] = {f.from, f.to};
  o["mean_mass_flow_kg_per_s"] = f.mean_mass_flow;
  o["cv_blade_pass"] = f.cv_blade_pass;
  o["cv_revolution"] = f.cv_revolution;
  o["blade_pass_frequency_hz"] = f.blade_pass_frequency;
  o["spectrum_peak_hz"] = f.peak_frequency;
  o["volumetric_efficiency"] = f.volumetric_efficiency;
  o["specific_drive_energy_J_per_kg"] = f.specific_drive_energy;
  o["bed_above_screw"] = {{"time_s", j.bed.time}, {"particles", j.bed.particles}};
  return o.dump(2) + "\n";
}

namespace {

// the scene a run recorded in its HDF5 file (/scene/source, as given),
// read as from the file it came from (its folder resolves relative paths)
SceneSetup recorded_setup(const std::string& h5_path) {
  const h5::Handle file = h5::open_file(h5_path);
  if (!h5::exists(file.id(), "/scene/source"))
    throw Error(h5_path + ": no /scene/source recorded (give --scene)");
  const std::string text = h5::read_string(file.id(), "/scene/source");
  const h5::Handle group = h5::open_group(file.id(), "/scene");
  const std::string origin = h5::has_attribute(group.id(), "file")
                                 ? h5::read_attribute(group.id(), "file")
                                 : h5_path + ":/scene/source";
  return read_setup_text(text, origin);
}

// A verdict by another scene's geometry would be wrong: a scene named on
// the command line that resolves to other values than the run recorded
// (every default written out) is said to be so. A warning, not a refusal:
// a run recorded by an older build lacks the defaults added since.
void warn_unless_scene_of_run(const SceneSetup& setup, const std::string& scene,
                              const std::string& h5_path) {
  const h5::Handle file = h5::open_file(h5_path);
  if (!h5::exists(file.id(), "/scene/resolved")) return;
  if (h5::read_string(file.id(), "/scene/resolved") == setup.scene.resolved_text) return;
  std::fprintf(stderr,
               "warning: %s resolves to other values than the scene recorded in %s "
               "(/scene/resolved): the verdict is by %s; leave --scene out to judge by the "
               "run's own scene\n",
               scene.c_str(), h5_path.c_str(), scene.c_str());
}

}  // namespace

std::optional<FeederJudgement> judge_run_folder(const std::string& folder,
                                                const std::string& scene_file,
                                                const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path dir(folder);
  const auto summary = RunSummaryFile::read((dir / "summary.json").string());
  if (!summary || !summary->completed()) return std::nullopt;
  // the run's file is NAME.h5 beside its summary, wherever the folder has
  // moved since (the path summary.json gives may be another run's by now)
  const fs::path h5 = dir / (summary->text("scene") + ".h5");
  if (!fs::exists(h5))
    throw Error(folder + ": no " + h5.filename().string() +
                " beside summary.json: the run's record is needed to judge it");
  const fs::path beside = dir / "scene.toml";
  const bool from_file = !scene_file.empty() || fs::exists(beside);
  const std::string scene = !scene_file.empty() ? scene_file
                            : from_file         ? beside.string()
                                                : h5.string() + ":/scene/source";
  const SceneSetup setup = from_file ? read_setup_file(scene) : recorded_setup(h5.string());
  if (!setup.feeder.present) throw Error(scene + ": judging a run needs a [feeder] scene");
  if (!scene_file.empty()) warn_unless_scene_of_run(setup, scene, h5.string());
  const RunRecord record(h5.string());
  // a record copied in from another run: the two files count the
  // discharges of one run each
  const double discharged = summary->number("discharged");
  if (discharged >= 0 && static_cast<double>(record.discharge_times().size()) != discharged)
    throw Error(h5.string() + ": records " + std::to_string(record.discharge_times().size()) +
                " discharged particles where summary.json counts " +
                std::to_string(static_cast<long long>(discharged)) +
                ": the HDF5 file is not this run's");
  FeederJudgement j = judge_feeder_run(setup, record, summary->number("run_start_s"),
                                       summary->number("simulated_time_s"), folder, title);
  write_file_atomically((dir / "judgement.json").string(), judgement_json(j));
  return j;
}

}  // namespace screwdem
