#include "app/run_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>

#include "feeder/flowrate.h"
#include "feeder/measurements.h"
#include "feeder/plots.h"
#include "core/error.h"
#include "core/stop_signals.h"
#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "io/checkpoint.h"
#include "app/progress.h"
#include "io/run_output.h"

namespace screwdem {
namespace {

std::vector<SeriesColumn> base_columns() {
  return {
      {"time", "s", "simulated time"},
      {"step", "-", "time step number"},
      {"phase", "-", "0 fill, 1 settle, 2 run, 3 done"},
      {"particles", "-", "particles in the domain"},
      {"inserted", "-", "particles created so far"},
      {"discharged", "-", "particles that left through an outlet so far"},
      {"lost", "-", "particles that left the domain elsewhere (should stay 0)"},
      {"kinetic_energy", "J", "translational kinetic energy"},
      {"rotational_energy", "J", "rotational kinetic energy"},
      {"gravitational_energy", "J", "-m g . x summed"},
      {"elastic_energy", "J", "Hertz energy stored in contacts"},
      {"particle_contacts", "-", "particle pairs in contact"},
      {"wall_contacts", "-", "particle-wall contacts"},
      {"rebuilds", "-", "neighbour list rebuilds so far"},
  };
}

void base_sample(const Scene& scene, const State& s, std::vector<double>& v) {
  const ContactCensus c = contact_census(scene, s);
  v = {s.time,
       static_cast<double>(s.step),
       static_cast<double>(static_cast<int>(s.phase)),
       static_cast<double>(s.particles.size()),
       static_cast<double>(s.ledger.inserted),
       static_cast<double>(s.ledger.discharged),
       static_cast<double>(s.ledger.lost),
       c.energies.translational,
       c.energies.rotational,
       c.energies.gravitational,
       c.energies.elastic,
       static_cast<double>(c.particle_contacts),
       static_cast<double>(c.wall_contacts),
       static_cast<double>(s.rebuilds)};
}

// the expected end of the run, s, for the progress fraction
double expected_end(const Scene& scene, const State& s) {
  double fill_end = 0;
  for (const FillSpec& f : scene.fills)
    fill_end = std::max(
        fill_end, f.start_time + (f.method == FillSpec::Method::pour ? f.count / f.rate : 0.0));
  double settle_end =
      std::max(fill_end, s.time) + (scene.settle_enabled ? scene.settle.max_time : 0.0);
  if (s.phase == Phase::run || s.phase == Phase::done) settle_end = s.phase_start;
  return settle_end + scene.run_duration;
}

std::string json_escape(const std::string& in) {
  std::ostringstream o;
  for (char c : in) {
    if (c == '"' || c == '\\')
      o << '\\' << c;
    else if (c == '\n')
      o << "\\n";
    else if (static_cast<unsigned char>(c) < 0x20)
      o << ' ';
    else
      o << c;
  }
  return o.str();
}

// JSON has no NaN: a value not measured is null
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

// the mean of `values` over the rows whose time is in [from, to]
double mean_between(const std::vector<double>& time, const std::vector<double>& values, double from,
                    double to) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < time.size() && k < values.size(); ++k)
    if (time[k] >= from && time[k] <= to) sum += values[k], ++n;
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

void write_summary(const RunSummary& r, const Scene& scene) {
  std::ofstream f(r.summary_path + ".tmp");
  f << std::setprecision(10) << "{\n"
    << "  \"scene\": \"" << json_escape(scene.name) << "\",\n"
    << "  \"status\": \"" << r.status << "\",\n"
    << "  \"message\": \"" << json_escape(r.message) << "\",\n"
    << "  \"regime\": \"" << r.regime << "\",\n"
    << "  \"regime_reason\": \"" << json_escape(r.regime_reason) << "\",\n"
    << "  \"mean_flowrate_particles_per_s\": " << r.mean_flowrate << ",\n"
    << "  \"mean_flowrate_kg_per_s\": " << r.mean_flowrate_kg << ",\n"
    << "  \"mean_flowrate_per_blade_area_per_s_m2\": " << r.mean_flowrate_per_blade_area << ",\n"
    << "  \"mean_drive_torque_N_m\": " << json_number(r.mean_drive_torque) << ",\n"
    << "  \"steady_period_s\": [" << r.steady_from << ", " << r.steady_to << "],\n"
    << "  \"settle_time_s\": " << r.settle_time << ",\n"
    << "  \"run_start_s\": " << r.run_start << ",\n"
    << "  \"simulated_time_s\": " << r.simulated_time << ",\n"
    << "  \"time_step_s\": " << scene.dt << ",\n"
    << "  \"steps\": " << r.steps << ",\n"
    << "  \"particles\": " << r.particles << ",\n"
    << "  \"inserted\": " << r.inserted << ",\n"
    << "  \"discharged\": " << r.discharged << ",\n"
    << "  \"lost\": " << r.lost << ",\n"
    << "  \"wall_time_s\": " << r.wall_time << ",\n"
    << "  \"threads\": " << r.threads << ",\n"
    << "  \"particle_steps_per_second\": " << r.particle_steps_per_second << ",\n"
    << "  \"stepping_wall_time_s\": " << r.stepping_time << ",\n"
    << "  \"stepping_particle_steps_per_second\": " << r.stepping_particle_steps_per_second << ",\n"
    << "  \"neighbour_rebuilds\": " << r.rebuilds << ",\n"
    << "  \"stage_wall_time_s\": {";
  for (std::size_t k = 0; k < r.stage_times.size(); ++k)
    f << (k ? ", " : "") << "\"" << r.stage_times[k].first << "\": " << r.stage_times[k].second;
  f << "},\n"
    << "  \"hdf5\": \"" << json_escape(r.h5_path) << "\",\n"
    << "  \"xdmf\": \"" << json_escape(r.xdmf_path) << "\",\n"
    << "  \"plots\": [";
  for (std::size_t k = 0; k < r.plots.size(); ++k)
    f << (k ? ", " : "") << "\"" << json_escape(r.plots[k]) << "\"";
  f << "]\n}\n";
  f.close();
  std::filesystem::rename(r.summary_path + ".tmp", r.summary_path);
}

}  // namespace

ScrewContext screw_context(const SceneSetup& setup) {
  ScrewContext c;
  if (!setup.feeder.present) return c;
  c.screw_body = setup.feeder.screw_body;
  c.blades = blade_profiles(setup.feeder.design);
  c.blade_area_per_pitch = setup.feeder.blade_area_per_pitch;
  return c;
}

namespace {

// a plot that fails (no gnuplot, say) is a warning, not a failed run
void try_plot(RunSummary& r, const std::string& png, const std::function<void()>& draw) {
  try {
    draw();
    r.plots.push_back(png);
  } catch (const Error& e) {
    std::fprintf(stderr, "warning: %s\n", e.what());
  }
}

}  // namespace

RunSummary run_job(const Scene& scene, const RunOptions& options) {
  SceneSetup setup;
  setup.scene = scene;
  return run_job(setup, options);
}

RunSummary run_job(const SceneSetup& setup, const RunOptions& options) {
  namespace fs = std::filesystem;
  const Scene& scene = setup.scene;
  if (options.resume && !options.start_from.empty())
    throw Error(
        "--resume continues the run in the output folder, --from starts a new one: give one of "
        "them");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw Error(options.out_dir + ": cannot create the output folder: " + ec.message());

  RunSummary r;
  const fs::path dir(options.out_dir);
  const std::string stem = (dir / scene.name).string();
  r.h5_path = stem + ".h5";
  r.xdmf_path = stem + ".xmf";
  r.summary_path = (dir / "summary.json").string();
  const std::string checkpoint_path = (dir / "checkpoint.h5").string();
  const std::string settled_path = (dir / "settled.h5").string();
  auto note = [&](const std::string& what) {
    std::fprintf(stderr, "note: %s\n", what.c_str());
    r.notes.push_back(what);
  };

  // the state: new, resumed, or a settled bed
  StopSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  JobCounters job;
  std::unique_ptr<Simulation> sim_ptr;
  if (options.resume) {
    Checkpoint c = read_checkpoint(checkpoint_path);
    check_same_scene(c, scene, checkpoint_path);
    job = c.job;
    r.resumed_at = c.state.time;
    sim_ptr = std::make_unique<Simulation>(scene, std::move(c.state), options.threads);
    if (c.threads != sim_ptr->threads())
      note("the checkpoint was written with " + std::to_string(c.threads) +
           " threads and this run uses " + std::to_string(sim_ptr->threads()) +
           ": the result differs from an uninterrupted run in the last bits");
  } else if (!options.start_from.empty()) {
    Checkpoint c = read_checkpoint(options.start_from);
    adopt_bed(c, scene, options.start_from);
    job.settle_time = c.job.settle_time;  // the same timeline; the work is this run's
    job.run_start = c.job.run_start;
    r.started_at = c.state.time;
    sim_ptr = std::make_unique<Simulation>(scene, std::move(c.state), options.threads);
  } else {
    sim_ptr = std::make_unique<Simulation>(scene, options.threads);
  }
  Simulation& sim = *sim_ptr;
  r.threads = sim.threads();
  const bool fresh = !options.resume && options.start_from.empty();
  // the bodies may start at once (no settling, a fill placed at t = 0)
  bool entered_run = fresh && sim.state().phase == Phase::run;
  if (entered_run) job.run_start = sim.state().phase_start;

  Measurements measure(scene, setup.measure, screw_context(setup), options.out_dir);
  if (!fresh && (setup.measure.force_network.enabled || setup.measure.velocity_field.enabled)) {
    const std::string at = std::to_string(sim.state().time);
    note(
        "the force-network files and the velocity field are not in checkpoints: they start again "
        "at t = " +
        at + " s (earlier network files are overwritten)");
  }
  std::vector<SeriesColumn> columns = base_columns();
  const std::size_t n_base = columns.size();
  columns.insert(columns.end(), measure.columns().begin(), measure.columns().end());
  Progress progress(options.progress, options.progress_file);

  const double dt = scene.dt;
  const auto every = [dt](double interval) {
    return interval > 0
               ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)))
               : 0;
  };
  const std::uint64_t series_every = every(scene.output.series_interval);
  const std::uint64_t snapshot_every = every(scene.output.snapshot_interval);
  const std::uint64_t checkpoint_every = every(scene.output.checkpoint_interval);
  std::uint64_t particle_steps = job.particle_steps;
  Phase last_phase = sim.state().phase;

  // the output file: continued at the checkpoint, or new
  std::unique_ptr<RunOutput> out;
  std::vector<std::vector<double>> series(columns.size());  // kept in memory too, for the plots
  if (options.resume) {
    try {
      const ContinueAt at{sim.state().step, series_every, snapshot_every,
                          sim.state().discharges.size()};
      out = std::make_unique<RunOutput>(r.h5_path, r.xdmf_path, columns, at);
      series = out->read_series();
    } catch (const Error& e) {
      std::string kept;
      if (fs::exists(r.h5_path)) {
        fs::rename(r.h5_path, r.h5_path + ".unreadable", ec);
        kept = ec ? "" : " (the old file is kept as " + r.h5_path + ".unreadable)";
      }
      note("cannot continue " + r.h5_path + ": " + e.what() +
           "; a new file starts at the checkpoint, t = " + std::to_string(sim.state().time) + " s" +
           kept);
    }
  }
  const bool new_file = !out;
  if (new_file) out = std::make_unique<RunOutput>(r.h5_path, r.xdmf_path, scene, columns);

  std::vector<double> row;
  auto sample = [&](const State& s) {
    base_sample(scene, s, row);
    measure.sample(s, row);
    out->append_series(row);
    for (std::size_t k = 0; k < row.size(); ++k) series[k].push_back(row[k]);
    measure.after_sample(s);
  };
  // the output file first, so that it holds every row up to the checkpoint
  auto checkpoint = [&](const std::string& path, const char* kind) {
    out->flush();
    JobCounters j = job;
    j.particle_steps = particle_steps;
    j.wall_time = job.wall_time +
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_checkpoint(path, scene, sim.state(), j, sim.threads(), kind);
    if (path == checkpoint_path) r.checkpoint_path = path;
  };

  if (new_file) {
    sample(sim.state());
    if (snapshot_every) out->write_snapshot(sim.state());
  }
  r.status = "completed";
  // the stepping loop's own time and work, to compare with another code's
  // loop time (LIGGGHTS's "Loop time"): without reading the scene or the
  // bed, and without the final output and plots
  const std::uint64_t particle_steps_before_loop = particle_steps;
  const StageTimes stage_times_before_loop = sim.stage_times();
  const auto loop_start = std::chrono::steady_clock::now();
  try {
    if (entered_run && scene.output.checkpoint_at_settle) checkpoint(settled_path, "settled");
    while (!sim.done()) {
      if (StopSignals::requested()) {
        r.status = "interrupted";
        r.message = std::string("stopped by signal ") + std::to_string(StopSignals::requested());
        break;
      }
      if (options.stop_at_time >= 0 && sim.state().time >= options.stop_at_time - 0.5 * dt) {
        r.status = "interrupted";
        r.message = "stopped at t = " + std::to_string(sim.state().time) + " s as asked";
        break;
      }
      particle_steps += sim.state().particles.size();
      sim.step();
      const State& s = sim.state();
      entered_run = false;
      if (s.phase != last_phase) {
        if (last_phase == Phase::settle) job.settle_time = s.time;
        if (s.phase == Phase::run) {
          job.run_start = s.time;
          entered_run = true;
        }
        last_phase = s.phase;
      }
      if (s.step % series_every == 0) sample(s);
      if (snapshot_every && s.step % snapshot_every == 0) out->write_snapshot(s);
      if (entered_run && scene.output.checkpoint_at_settle) checkpoint(settled_path, "settled");
      if (checkpoint_every && s.step % checkpoint_every == 0)
        checkpoint(checkpoint_path, "periodic");
      progress.update(std::min(1.0, s.time / std::max(expected_end(scene, s), 1e-30)),
                      phase_name(s.phase), s.time, particle_steps, s.particles.size());
    }
  } catch (const Error& e) {
    r.status = "failed";
    r.message = e.what();
  }
  r.stepping_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  double in_stages = 0;
  for (int k = 0; k < kStages; ++k) {
    const auto at = static_cast<std::size_t>(k);
    const double t = sim.stage_times()[at] - stage_times_before_loop[at];
    r.stage_times.emplace_back(stage_name(static_cast<Stage>(k)), t);
    in_stages += t;
  }
  r.stage_times.emplace_back("output", std::max(0.0, r.stepping_time - in_stages));
  if (r.stepping_time > 0)
    r.stepping_particle_steps_per_second =
        static_cast<double>(particle_steps - particle_steps_before_loop) / r.stepping_time;
  progress.finish();

  // where a stopped run resumes, and a finished run's end state (also when
  // resumed, so that no older checkpoint is left behind the file)
  if (r.status == "interrupted" ||
      (r.status == "completed" && (checkpoint_every || options.resume))) {
    try {
      checkpoint(checkpoint_path, "final");
    } catch (const Error& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      r.message += std::string(r.message.empty() ? "" : "; ") + e.what();
    }
  }
  r.settle_time = job.settle_time;
  r.run_start = job.run_start;

  // the last state is always written, whatever ended the run
  const State& s = sim.state();
  if (s.step % series_every != 0) sample(s);
  if (snapshot_every && s.step % snapshot_every != 0) out->write_snapshot(s);
  out->append_discharges(s);
  measure.finish(*out);

  // the flow at the outlet over the run phase
  if (!scene.outlets.empty() && r.run_start >= 0) {
    FlowCriteria criteria;
    criteria.window = setup.measure.flowrate_window;
    criteria.steady_after = setup.measure.steady_after;
    criteria.arch_time = setup.measure.arch_time;
    criteria.arch_fraction = setup.measure.arch_fraction;
    if (setup.feeder.present) {
      criteria.blade_area = setup.feeder.blade_area_per_pitch;
      criteria.swept_throughput = setup.feeder.swept_throughput;
    }
    const FlowAnalysis flow = analyse_flow(s.discharges, r.run_start, s.time, criteria);
    r.regime = flow.regime;
    r.regime_reason = flow.reason;
    r.steady_from = flow.steady_from;
    r.steady_to = flow.steady_to;
    r.mean_flowrate = flow.mean_particles_per_s;
    r.mean_flowrate_kg = flow.mean_kg_per_s;
    r.mean_flowrate_per_blade_area = flow.mean_per_blade_area;
    out->write_table("flowrate",
                     {{"window_start", "s", flow.window_start},
                      {"particles_per_s", "1/s", flow.particles_per_s},
                      {"kg_per_s", "kg/s", flow.kg_per_s},
                      {"per_blade_area", "1/(s m^2)", flow.per_blade_area}},
                     {{"regime", flow.regime},
                      {"reason", flow.reason},
                      {"window_s", std::to_string(setup.measure.flowrate_window)},
                      {"steady_from_s", std::to_string(flow.steady_from)},
                      {"mean_particles_per_s", std::to_string(flow.mean_particles_per_s)}});
    if (options.plots && !flow.window_start.empty()) {
      const std::string png = (dir / "flowrate.png").string();
      try_plot(r, png, [&] { plot_flowrate(png, flow, scene.name); });
    }
  }
  // the mean drive torque, over the steady period where the flow has one
  for (std::size_t k = n_base; k < columns.size(); ++k)
    if (columns[k].name == "drive_torque" && r.run_start >= 0) {
      const bool steady = r.steady_to > r.steady_from;
      r.mean_drive_torque = mean_between(series[0], series[k], steady ? r.steady_from : r.run_start,
                                         steady ? r.steady_to : s.time);
    }
  // box forces, drive torque and blade tips over time
  if (options.plots && series[0].size() > 1) {
    auto lines_of = [&](const std::string& prefix, double scale) {
      std::vector<PlotLine> l;
      for (std::size_t k = n_base; k < columns.size(); ++k)
        if (columns[k].name.rfind(prefix, 0) == 0) {
          std::vector<double> v = series[k];
          for (double& x : v) x *= scale;
          l.push_back({columns[k].name, v});
        }
      return l;
    };
    const std::vector<PlotLine> boxes = lines_of("force_", 1.0);
    if (!boxes.empty()) {
      const std::string png = (dir / "box_forces.png").string();
      try_plot(r, png, [&] {
        plot_time_series(png, scene.name + ": total normal contact force in boxes", "force (|mg|)",
                         series[0], boxes);
      });
    }
    const std::vector<PlotLine> torque = lines_of("drive_torque", 1.0);
    if (!torque.empty()) {
      const std::string png = (dir / "drive_torque.png").string();
      try_plot(r, png, [&] {
        plot_time_series(png, scene.name + ": drive torque", "torque (N m)", series[0], torque);
      });
    }
    std::vector<PlotLine> tips = lines_of("tip_", 1e3);
    if (!tips.empty()) {
      const std::string png = (dir / "blade_tips.png").string();
      try_plot(r, png, [&] {
        plot_time_series(png, scene.name + ": blade tip height above and below the axis",
                         "tip (mm)", series[0], tips);
      });
    }
  }
  out->close();

  r.wall_time =
      job.wall_time + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.simulated_time = s.time;
  r.steps = s.step;
  r.particles = s.particles.size();
  r.inserted = s.ledger.inserted;
  r.discharged = s.ledger.discharged;
  r.lost = s.ledger.lost;
  r.rebuilds = s.rebuilds;
  r.particle_steps_per_second =
      r.wall_time > 0 ? static_cast<double>(particle_steps) / r.wall_time : 0;
  write_summary(r, scene);
  if (r.status == "failed") throw Error(r.message);
  return r;
}

}  // namespace screwdem
