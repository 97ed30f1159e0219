#include "io/run_job.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/error.h"
#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "io/progress.h"
#include "io/run_output.h"

namespace screwdem {
namespace {

std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

// installs the handlers for the job's lifetime, restores them after
struct StopSignals {
  StopSignals() {
    g_stop_signal = 0;
    old_int_ = std::signal(SIGINT, on_stop_signal);
    old_term_ = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  void (*old_int_)(int);
  void (*old_term_)(int);
};

std::vector<SeriesColumn> series_columns() {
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

std::vector<double> series_sample(const Scene& scene, const State& s) {
  const ContactCensus c = contact_census(scene, s);
  return {s.time,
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
    fill_end = std::max(fill_end, f.start_time + (f.method == FillSpec::Method::pour ? f.count / f.rate : 0.0));
  double settle_end = std::max(fill_end, s.time) + (scene.settle_enabled ? scene.settle.max_time : 0.0);
  if (s.phase == Phase::run || s.phase == Phase::done) settle_end = s.phase_start;
  return settle_end + scene.run_duration;
}

std::string json_escape(const std::string& in) {
  std::ostringstream o;
  for (char c : in) {
    if (c == '"' || c == '\\') o << '\\' << c;
    else if (c == '\n') o << "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o << ' ';
    else o << c;
  }
  return o.str();
}

void write_summary(const RunSummary& r, const Scene& scene) {
  std::ofstream f(r.summary_path + ".tmp");
  f << std::setprecision(10) << "{\n"
    << "  \"scene\": \"" << json_escape(scene.name) << "\",\n"
    << "  \"status\": \"" << r.status << "\",\n"
    << "  \"message\": \"" << json_escape(r.message) << "\",\n"
    << "  \"hdf5\": \"" << json_escape(r.h5_path) << "\",\n"
    << "  \"xdmf\": \"" << json_escape(r.xdmf_path) << "\",\n"
    << "  \"simulated_time_s\": " << r.simulated_time << ",\n"
    << "  \"time_step_s\": " << scene.dt << ",\n"
    << "  \"steps\": " << r.steps << ",\n"
    << "  \"particles\": " << r.particles << ",\n"
    << "  \"inserted\": " << r.inserted << ",\n"
    << "  \"discharged\": " << r.discharged << ",\n"
    << "  \"lost\": " << r.lost << ",\n"
    << "  \"settle_time_s\": " << r.settle_time << ",\n"
    << "  \"wall_time_s\": " << r.wall_time << ",\n"
    << "  \"threads\": " << r.threads << ",\n"
    << "  \"particle_steps_per_second\": " << r.particle_steps_per_second << "\n"
    << "}\n";
  f.close();
  std::filesystem::rename(r.summary_path + ".tmp", r.summary_path);
}

}  // namespace

RunSummary run_job(const Scene& scene, const RunOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw Error(options.out_dir + ": cannot create the output folder: " + ec.message());

  RunSummary r;
  const std::string stem = (fs::path(options.out_dir) / scene.name).string();
  r.h5_path = stem + ".h5";
  r.xdmf_path = stem + ".xmf";
  r.summary_path = (fs::path(options.out_dir) / "summary.json").string();

  StopSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim(scene, options.threads);
  r.threads = sim.threads();
  RunOutput out(r.h5_path, r.xdmf_path, scene, series_columns());
  Progress progress(options.progress);

  const double dt = scene.dt;
  const auto every = [dt](double interval) {
    return interval > 0 ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt))) : 0;
  };
  const std::uint64_t series_every = every(scene.output.series_interval);
  const std::uint64_t snapshot_every = every(scene.output.snapshot_interval);
  std::uint64_t particle_steps = 0;
  Phase last_phase = sim.state().phase;

  out.append_series(series_sample(scene, sim.state()));
  if (snapshot_every) out.write_snapshot(sim.state());
  r.status = "completed";
  try {
    while (!sim.done()) {
      if (g_stop_signal) {
        r.status = "interrupted";
        r.message = std::string("stopped by signal ") + std::to_string(g_stop_signal.load());
        break;
      }
      particle_steps += sim.state().particles.size();
      sim.step();
      const State& s = sim.state();
      if (s.phase != last_phase) {
        if (last_phase == Phase::settle) r.settle_time = s.time;
        last_phase = s.phase;
      }
      if (s.step % series_every == 0) out.append_series(series_sample(scene, s));
      if (snapshot_every && s.step % snapshot_every == 0) out.write_snapshot(s);
      progress.update(std::min(1.0, s.time / std::max(expected_end(scene, s), 1e-30)),
                      phase_name(s.phase), s.time, particle_steps, s.particles.size());
    }
  } catch (const Error& e) {
    r.status = "failed";
    r.message = e.what();
  }
  progress.finish();

  // the last state is always written, whatever ended the run
  const State& s = sim.state();
  if (s.step % series_every != 0) out.append_series(series_sample(scene, s));
  if (snapshot_every && s.step % snapshot_every != 0) out.write_snapshot(s);
  out.append_discharges(s);
  out.close();

  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.simulated_time = s.time;
  r.steps = s.step;
  r.particles = s.particles.size();
  r.inserted = s.ledger.inserted;
  r.discharged = s.ledger.discharged;
  r.lost = s.ledger.lost;
  r.particle_steps_per_second = r.wall_time > 0 ? static_cast<double>(particle_steps) / r.wall_time : 0;
  write_summary(r, scene);
  if (r.status == "failed") throw Error(r.message);
  return r;
}

}  // namespace screwdem
