#include "app/feeder_verdict.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "feeder/feeder_pictures.h"
#include "app/run_summary_file.h"

namespace screwdem {

BedLevel bed_level(const RunRecord& record, const Feeder& feeder) {
  BedLevel bed;
  record.for_each_snapshot([&](const SnapshotParticles& s) {
    bed.time.push_back(s.time);
    bed.particles.push_back(
        bed_over_screw(s.position, feeder.dimensions.bin_length, feeder.dimensions.casing_radius));
  });
  return bed;
}

double empty_bin_level(const Feeder& feeder, double particle_diameter) {
  return std::floor(feeder.dimensions.bin_length * 2 * feeder.dimensions.casing_radius /
                    (particle_diameter * particle_diameter));
}

namespace {

// mean drive power over [from, to) from the series, 0 when not measured
double mean_drive_power(const RunRecord& record, double from, double to) {
  const std::vector<double> t = record.series("time"), p = record.series("drive_power");
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < t.size() && i < p.size(); ++i)
    if (t[i] >= from && t[i] < to) sum += p[i], n += 1;
  return n > 0 ? sum / n : 0.0;
}

}  // namespace

FeederJudgement judge_feeder_run(const SceneSetup& setup, const RunRecord& record,
                                 double run_start, double run_end,
                                 const std::string& picture_dir, const std::string& title) {
  FeederJudgement j;
  const Feeder& feeder = setup.feeder;
  const double d = 2 * setup.scene.particle_types.at(0).radius;
  j.bed = bed_level(record, feeder);
  j.min_bed = empty_bin_level(feeder, d);

  RegimeCriteria k;
  k.window = setup.measure.flowrate_window;
  k.steady_after = setup.measure.steady_after;
  k.arch_time = setup.measure.arch_time;
  k.arch_fraction = setup.measure.arch_fraction;
  k.swept_throughput = feeder.swept_throughput;
  k.min_bed = j.min_bed;
  j.regime = classify_discharge(record.discharge_times(), run_start, run_end, j.bed, k);

  // the designer's figures over the judged period
  DischargeContext c;
  c.rpm = std::abs(feeder.rpm);
  c.flights = feeder.design.flights;
  c.swept_throughput = feeder.swept_throughput;
  // while it flowed: up to an arch or an emptied bin, the figures of a
  // feeder running, not of one stopped or empty
  const double from = run_start + k.steady_after;
  double to = run_end;
  for (const double end : {j.regime.stopped_since, j.regime.emptied_at})
    if (end > from) to = std::min(to, end);
  c.mean_drive_power = std::abs(mean_drive_power(record, from, to));
  j.figures = discharge_figures(record.discharge_times(), record.discharge_masses(), from, to, c);

  if (picture_dir.empty() || record.snapshot_times().empty()) return j;
  namespace fs = std::filesystem;
  SlabPicture slab;
  const SnapshotParticles last = record.snapshot(record.snapshot_times().size() - 1);
  slab.position = last.position;
  slab.velocity = last.velocity;
  slab.radius = last.radius;
  slab.slab_half_width = d;
  slab.casing_radius = feeder.dimensions.casing_radius;
  slab.bin_length = feeder.dimensions.bin_length;
  slab.bin_height = feeder.dimensions.bin_height;
  slab.casing_length = feeder.dimensions.casing_length;
  slab.title = title + ": " + regime_name(j.regime.regime) + " at t = " +
               std::to_string(last.time).substr(0, 5) + " s (slab |y| < d through the axis)";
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

std::optional<FeederJudgement> judge_run_folder(const std::string& folder,
                                                const std::string& scene_file,
                                                const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path dir(folder);
  const auto summary = RunSummaryFile::read((dir / "summary.json").string());
  if (!summary || !summary->completed()) return std::nullopt;
  const std::string scene = scene_file.empty() ? (dir / "scene.toml").string() : scene_file;
  const SceneSetup setup = read_setup_file(scene);
  if (!setup.feeder.present) throw Error(scene + ": judging a run needs a [feeder] scene");
  // the run's file is NAME.h5 beside its summary (the folder may have moved since)
  fs::path h5 = summary->text("hdf5");
  if (h5.empty() || !fs::exists(h5)) h5 = dir / (summary->text("scene") + ".h5");
  const RunRecord record(h5.string());
  FeederJudgement j = judge_feeder_run(setup, record, summary->number("run_start_s"),
                                       summary->number("simulated_time_s"), folder, title);
  write_file_atomically((dir / "judgement.json").string(), judgement_json(j));
  return j;
}

}  // namespace screwdem
