#include "dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "dem/diagnostics.h"
#include "dem/initial_state.h"
#include "dem/integrator.h"
#include "dem/neighbours.h"
#include "dem/sinks.h"
#include "dem/sources.h"

namespace screwdem {

int resolve_threads(int requested) { return requested > 0 ? requested : std::max(1, omp_get_num_procs()); }

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::fill: return "fill";
    case Phase::settle: return "settle";
    case Phase::run: return "run";
    case Phase::done: return "done";
  }
  return "?";
}

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::integrate: return "integrate";
    case Stage::bodies: return "bodies";
    case Stage::sinks_sources: return "sinks_sources";
    case Stage::neighbours: return "neighbours";
    case Stage::forces: return "forces";
    case Stage::phases: return "phases";
  }
  return "?";
}

namespace {

// adds the time since the last lap to a stage (a few clock reads a step:
// the breakdown costs nothing next to a step)
class StageClock {
 public:
  explicit StageClock(StageTimes& times) : times_(times), last_(Clock::now()) {}
  void lap(Stage s) {
    const Clock::time_point now = Clock::now();
    times_[static_cast<std::size_t>(s)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  StageTimes& times_;
  Clock::time_point last_;
};

}  // namespace

std::string saved_state_problem(const Scene& scene, const State& s) {
  const std::size_t n = s.particles.size();
  std::string why;
  if (s.poses.size() != scene.bodies.size() || s.body_force.size() != scene.bodies.size() ||
      s.body_torque.size() != scene.bodies.size())
    why = "it has " + std::to_string(s.poses.size()) + " bodies, the scene " +
          std::to_string(scene.bodies.size());
  else if (s.fill_inserted.size() != scene.fills.size() ||
           s.fill_next_batch.size() != scene.fills.size())
    why = "it has " + std::to_string(s.fill_inserted.size()) + " fills, the scene " +
          std::to_string(scene.fills.size());
  for (std::size_t i = 0; i < n && why.empty(); ++i)
    if (s.particles.type[i] >= scene.particle_types.size())
      why = "particle id " + std::to_string(s.particles.id[i]) + " has type " +
            std::to_string(s.particles.type[i]) + ", the scene has " +
            std::to_string(scene.particle_types.size()) + " types";
  if (why.empty() && !s.detached) {
    const bool history = keeps_history(scene.effects);
    const auto& pl = s.pairs;
    const auto& wl = s.walls;
    if (pl.offset.size() != n + 1 || wl.offset.size() != n + 1 ||
        pl.offset.back() != pl.partner.size() || wl.offset.back() != wl.part.size() ||
        pl.history.size() != (history ? pl.partner.size() : 0) ||
        wl.history.size() != (history ? wl.part.size() : 0))
      why = "its contact lists do not match its particles";
    for (std::size_t i = 0; i < n && why.empty(); ++i) {
      if (pl.offset[i] > pl.offset[i + 1] || wl.offset[i] > wl.offset[i + 1])
        why = "its contact lists are not ordered";
      for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1] && why.empty(); ++k)
        if (pl.partner[k] <= i || pl.partner[k] >= n)
          why = "its pair list names a particle out of range";
      for (std::uint32_t k = wl.offset[i]; k < wl.offset[i + 1] && why.empty(); ++k)
        if (wl.part[k] >= scene.wall_parts.size())
          why = "its wall list names a wall part out of range";
    }
  }
  return why;
}

// what depends on the scene and the threads only, not on the state
void Simulation::set_up(int threads) {
  threads_ = resolve_threads(threads > 0 ? threads : scene_.threads);
  forces_ = select_force_kernel(scene_.effects);
  grid_ = CellGrid(scene_.domain, 2.0 * scene_.max_radius + list_margin(scene_));
  tag_wall_parts(scene_, grid_);
  settle_check_every_ = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(scene_.output.series_interval / scene_.dt)));
}

Simulation::Simulation(const Scene& scene, int threads) : scene_(scene) {
  set_up(threads);
  state_.rng = Random(scene.seed);
  for (const Body& b : scene.bodies) state_.poses.push_back(BodyPose::of(b.motion, 0.0, 0.0));
  state_.body_force.assign(scene.bodies.size(), Vec3::Zero());
  state_.body_torque.assign(scene.bodies.size(), Vec3::Zero());
  start_phase(Phase::fill);
  // forces at t = 0, so the first half kick has F(0); the scene's own
  // particles first, then the fills around them
  insert_explicit_particles(scene_, state_);
  insert_particles(scene_, state_);
  refresh();
  advance_phase();
}

Simulation::Simulation(const Scene& scene, State state, int threads)
    : scene_(scene), state_(std::move(state)) {
  set_up(threads);
  // what the step indexes must fit the scene, or a step reads out of bounds
  const State& s = state_;
  const std::string why = saved_state_problem(scene, s);
  if (!why.empty()) throw Error("the saved state does not fit scene '" + scene.name + "': " + why);
  // non-finite values are reported by the first step (inside the job, which
  // then saves what it has); deep overlaps are worth a warning at the start
  if (std::all_of(s.particles.position.begin(), s.particles.position.end(),
                  [](const Vec3& x) { return x.allFinite(); }))
    warn_deep_wall_overlaps();
}

void Simulation::add_particle(int type, const Vec3& position, const Vec3& velocity,
                              const Vec3& angular_velocity) {
  screwdem::add_particle(scene_, state_, type, position, velocity);
  state_.particles.angular_velocity.back() = angular_velocity;
}

void Simulation::refresh() {
  check_state("refresh");
  warn_deep_wall_overlaps();
  state_.rebuild_needed = true;
  update_neighbours(scene_, state_, grid_, active_threads(), workspace_.ranges);
  forces_(scene_, state_, workspace_, active_threads(), {});
}

int Simulation::active_threads() const {
  // a thread needs enough particles to pay for waking it at every stage
  const auto n = static_cast<int>(std::min<std::size_t>(state_.particles.size() / kParticlesPerThread, 1 << 20));
  return std::clamp(n, 1, threads_);
}

// One time step: a flat list of named stages.
void Simulation::step() {
  const int threads = active_threads();
  StageClock clock(stage_times_);

  // 1. integrate, first half: kick with F(t), drift to x(t + dt)
  const DriftResult drift = kick_drift(scene_, state_.particles, workspace_.ranges, threads);
  state_.max_displacement2 = std::max(state_.max_displacement2, drift.max_displacement2);
  ++state_.step;
  state_.time = static_cast<double>(state_.step) * scene_.dt;
  // a non-finite particle (an edited or restored state) stops here, before
  // the sinks would remove it as lost and the cell grid could not bin it
  if (!drift.finite) check_state("integrate, first half");
  clock.lap(Stage::integrate);

  // 2. bodies: prescribed motion to t + dt
  move_bodies();
  clock.lap(Stage::bodies);

  // 3. sinks and sources: outlets, domain, fills
  remove_particles(scene_, state_, drift.leaving);
  insert_particles(scene_, state_);
  clock.lap(Stage::sinks_sources);

  // 4. neighbours: rebuild the lists when the skin is used up
  update_neighbours(scene_, state_, grid_, threads, workspace_.ranges);
  clock.lap(Stage::neighbours);

  // 5. forces: every contact law the scene names; and 6. integrate, second
  // half: each thread kicks its own particles with F(t + dt) as soon as their
  // forces are complete, inside the force stage's parallel region
  Particles& p = state_.particles;
  auto second_half = [&](std::size_t lo, std::size_t hi) { return kick(scene_, p, lo, hi); };
  const bool finite = forces_(scene_, state_, workspace_, threads, second_half);
  if (!finite) check_state("forces and second half kick");
  clock.lap(Stage::forces);

  // 7. phases: fill -> settle -> run -> done
  advance_phase();
  clock.lap(Stage::phases);
}

void Simulation::run_until(double time) {
  while (state_.time < time - 0.5 * scene_.dt) step();
}

void Simulation::start_phase(Phase phase) {
  state_.phase = phase;
  state_.phase_start = state_.time;
  for (std::size_t b = 0; b < scene_.bodies.size(); ++b) {
    const Motion& m = scene_.bodies[b].motion;
    if (m.kind == Motion::Kind::translation) {
      // from where it stands at the run's start; it stays where it stopped after
      if (phase == Phase::run) state_.poses[b] = BodyPose{};
      continue;
    }
    const double speed = phase == Phase::run ? m.speed : 0.0;
    state_.poses[b] = BodyPose::of(m, state_.poses[b].angle, speed);
  }
}

void Simulation::move_bodies() {
  if (state_.phase != Phase::run) return;
  const double elapsed = state_.time - state_.phase_start;
  for (std::size_t b = 0; b < scene_.bodies.size(); ++b) {
    const Motion& m = scene_.bodies[b].motion;
    if (!m.moving()) continue;
    if (m.kind == Motion::Kind::translation) {
      state_.poses[b] = BodyPose::translated(m, elapsed);
      continue;
    }
    // the angle from the phase start, in double: no drift over long runs
    state_.poses[b] = BodyPose::of(m, m.speed * elapsed, m.speed);
  }
}

void Simulation::advance_phase() {
  // each test may move on to the next phase, so one step can pass several
  if (state_.phase == Phase::fill && fills_complete(scene_, state_))
    start_phase(scene_.settle_enabled ? Phase::settle : Phase::run);
  if (state_.phase == Phase::fill) stop_overdue_fills(scene_, state_);

  if (state_.phase == Phase::settle && state_.step % settle_check_every_ == 0) {
    const double elapsed = state_.time - state_.phase_start;
    const std::size_t n = state_.particles.size();
    last_ke_ = n ? kinetic_energies(scene_, state_).kinetic() / static_cast<double>(n) : 0.0;
    const bool settled =
        elapsed >= scene_.settle.min_time && last_ke_ < scene_.settle.kinetic_energy_per_particle;
    const bool out_of_time = elapsed >= scene_.settle.max_time;
    if (!settled && out_of_time)
      std::fprintf(stderr,
                   "warning: not settled after settle.max_time = %g s (kinetic energy %.3g J "
                   "per particle, threshold %.3g J); going on\n",
                   scene_.settle.max_time, last_ke_, scene_.settle.kinetic_energy_per_particle);
    if (settled || out_of_time) start_phase(Phase::run);
  }

  if (state_.phase == Phase::run &&
      state_.time - state_.phase_start >= scene_.run_duration - 0.5 * scene_.dt)
    start_phase(Phase::done);
}

void Simulation::warn_deep_wall_overlaps() {
  const Particles& p = state_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    for (const WallPart& wp : scene_.wall_parts) {
      if (!wp.reach.near(p.position[i], r)) continue;
      const Body& body = scene_.bodies[wp.body];
      WallSample w;
      if (!query_wall(body, state_.poses[wp.body], *body.parts[wp.part], p.position[i], r, w))
        continue;
      const double overlap = r - w.distance;
      if (overlap <= kDeepOverlapFraction * r) continue;
      if (std::find(warned_.begin(), warned_.end(), p.id[i]) != warned_.end()) break;
      warned_.push_back(p.id[i]);
      // the Hertz energy stored is what pushes it out: its exit speed is at
      // most sqrt(2 U / m) (less with damping); nothing caps it (docs/physics.md)
      const PairCoefficients& c = scene_.wall_pair(static_cast<int>(p.type[i]), wp.body);
      const double u = hertz_energy(c.e_star, c.r_star, overlap);
      std::ostringstream m;
      m << "particle id " << p.id[i] << " overlaps wall '" << body.name << "' ("
        << body.part_names[wp.part] << ") by " << overlap * 1e3 << " mm, " << overlap / r
        << " of its radius, at step " << state_.step << " (t = " << state_.time
        << " s); the stored Hertz energy " << u << " J pushes it out at up to "
        << std::sqrt(2 * u / p.mass[i]) << " m/s";
      warnings_.push_back(m.str());
      std::fprintf(stderr, "warning: %s\n", m.str().c_str());
      break;
    }
  }
}

void Simulation::check_state(const char* stage) const {
  const Particles& p = state_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool finite = p.position[i].allFinite() && p.velocity[i].allFinite() &&
                        p.angular_velocity[i].allFinite() && p.force[i].allFinite() &&
                        p.torque[i].allFinite();
    if (finite) continue;
    // the fields that are not finite first, then the rest of the particle
    const std::pair<const char*, const Vec3*> fields[] = {
        {"position", &p.position[i]},         {"velocity", &p.velocity[i]},
        {"angular velocity", &p.angular_velocity[i]}, {"force", &p.force[i]},
        {"torque", &p.torque[i]}};
    std::string bad;
    for (const auto& [name, value] : fields)
      if (!value->allFinite()) bad += (bad.empty() ? "" : ", ") + std::string(name);
    std::ostringstream m;
    m << "non-finite state after stage '" << stage << "' at step " << state_.step
      << " (t = " << state_.time << " s): particle id " << p.id[i] << " has a non-finite " << bad
      << "; position (" << p.position[i].transpose() << ") m, velocity ("
      << p.velocity[i].transpose() << ") m/s, angular velocity ("
      << p.angular_velocity[i].transpose() << ") rad/s, force (" << p.force[i].transpose()
      << ") N, torque (" << p.torque[i].transpose() << ") N m, mass " << p.mass[i]
      << " kg; the run stops here (what was written so far is kept)";
    throw RunFailure(m.str());
  }
}

}  // namespace screwdem
