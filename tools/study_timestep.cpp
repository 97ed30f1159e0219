// `screwdem study timestep`: what the time step costs and buys. For each
// fraction of the Rayleigh step: a head-on collision with a wall against
// Hertz theory (contact duration, undamped) and the damped restitution
// against restitution_of_damping(c_n); the energy drift of particles in a
// closed box without damping or friction; and the wall time of each.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "dem/contact_law.h"
#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "io/scene_file.h"
#include "tools/commands.h"
#include "tools/study_table.h"

namespace screwdem::cli {
namespace {

constexpr double kE = 1e8, kNu = 0.3, kDensity = 2500, kRadius = 0.002;  // the study's particle

struct TimestepStudy {
  std::vector<double> fractions{0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7};
  double impact_speed = 1.0;  // m/s
  double damping = 0.3;       // c_n of the damped collision
  int box_particles = 500;
  double box_time = 0.02;  // s simulated in the box
  std::string out = "study-timestep";
};

std::string scene(double fraction, bool damping, bool gravity, const std::string& walls) {
  char head[1024];
  std::snprintf(
      head, sizeof head,
      "[scene]\nname = \"study-timestep\"\nthreads = 1\n"
      "[effects]\ngravity = %s\ndamping = %s\ntangential_friction = false\n"
      "rolling_friction = false\ncohesion = false\n"
      "[[materials]]\nname = \"powder\"\nyoungs_modulus = %g\npoisson_ratio = %g\ndensity = %g\n"
      "[[particle_types]]\nname = \"p\"\nmaterial = \"powder\"\ndiameter = %g\n"
      "[settle]\nenabled = false\n"
      "[time_step]\nrayleigh_fraction = %g\nforce = %s\n",
      gravity ? "true" : "false", damping ? "true" : "false", kE, kNu, kDensity, 2 * kRadius,
      fraction, fraction > 0.5 ? "true" : "false");
  return head + walls;
}

struct Collision {
  double restitution = 0, duration = 0, wall = 0, dt = 0;
};

// a sphere flying at a wall; contact start and end interpolated between steps
Collision collide(const TimestepStudy& o, double fraction, bool damped) {
  const std::string floor =
      "[domain]\nmin = [-0.1, -0.1, -0.01]\nmax = [0.1, 0.1, 0.05]\n"
      "[contact]\nnormal_damping = " +
      std::to_string(o.damping) +
      "\n"
      "[[walls]]\nname = \"floor\"\nmaterial = \"powder\"\nshape = \"plane\"\n"
      "point = [0, 0, 0]\nnormal = [0, 0, 1]\n";
  const Scene s = read_scene_text(scene(fraction, damped, false, floor), "<study timestep>");
  Simulation sim(s, 1);
  sim.add_particle(0, Vec3(0, 0, kRadius + 0.5 * o.impact_speed * s.dt),
                   Vec3(0, 0, -o.impact_speed));
  sim.refresh();
  Collision c;
  c.dt = s.dt;
  double t_in = -1, t_out = -1, previous_gap = 0.5 * o.impact_speed * s.dt, previous_time = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (t_out < 0 && sim.state().time < 1.0) {
    sim.step();
    const double gap = sim.state().particles.position[0].z() - kRadius, t = sim.state().time;
    if (t_in < 0 && gap < 0)
      t_in = previous_time + (t - previous_time) * previous_gap / (previous_gap - gap);
    if (t_in >= 0 && gap >= 0)
      t_out = previous_time + (t - previous_time) * -previous_gap / (gap - previous_gap);
    previous_gap = gap;
    previous_time = t;
  }
  c.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.duration = t_out - t_in;
  c.restitution = sim.state().particles.velocity[0].z() / o.impact_speed;
  return c;
}

struct Drift {
  double worst = 0, wall = 0;
};

// particles thrown about a closed box under gravity: without damping or
// friction the total energy (kinetic, potential, elastic) must stay
Drift box_drift(const TimestepStudy& o, double fraction) {
  const std::string box =
      "[[walls]]\nname = \"box\"\nmaterial = \"powder\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.04, 0.04, 0.06]\nopen_top = false\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.002], max = [0.038, 0.038, 0.058] "
      "}\n"
      "count = " +
      std::to_string(o.box_particles) + "\nvelocity = [0.3, -0.2, 0.0]\n";
  const Scene s = read_scene_text(scene(fraction, false, true, box), "<study timestep>");
  Simulation sim(s, 1);
  const double e0 = contact_census(s, sim.state()).energies.total();
  Drift d;
  const auto steps = static_cast<long>(std::ceil(o.box_time / s.dt));
  const long every = std::max<long>(1, steps / 100);
  double wall = 0;
  for (long k = 1; k <= steps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (k % every == 0)
      d.worst =
          std::max(d.worst, std::abs(contact_census(s, sim.state()).energies.total() - e0) / e0);
  }
  d.wall = wall;
  return d;
}

void run_timestep_study(const TimestepStudy& o) {
  // Hertz: t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5), sphere on a wall of its material
  const double m = kDensity * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
  const double e_star = kE / (2 * (1 - kNu * kNu));
  const double t_hertz =
      2.868 * std::pow(m * m / (kRadius * e_star * e_star * o.impact_speed), 0.2);
  const double e_ref = restitution_of_damping(o.damping);
  std::printf(
      "screwdem study timestep: 4 mm particle, E = %g Pa, nu = %g, at %g m/s on a wall: Hertz "
      "duration %.4g s; restitution with c_n = %g: %.4f; %d particles in a closed box for %g s\n\n",
      kE, kNu, o.impact_speed, t_hertz, o.damping, e_ref, o.box_particles, o.box_time);
  StudyTable t;
  t.title = "time step: collision and energy errors against cost";
  t.columns = {"dt/t_Rayleigh",       "dt_s",
               "steps/contact",       "duration_err",
               "restit_err_undamped", "restit_err_damped",
               "box_energy_drift",    "box_wall_s"};
  for (double f : o.fractions) {
    const Collision free = collide(o, f, false), damped = collide(o, f, true);
    const Drift d = box_drift(o, f);
    t.rows.push_back({f, free.dt, t_hertz / free.dt, std::abs(free.duration - t_hertz) / t_hertz,
                      std::abs(free.restitution - 1.0),
                      std::abs(damped.restitution - e_ref) / e_ref, d.worst, d.wall});
  }
  t.print();
  // cost as steps per contact (proportional to 1 / dt): wall times on a shared machine are noisy
  t.save(o.out, "timestep", 2, {3, 5, 6});
}

}  // namespace

void add_study_timestep_command(CLI::App& study) {
  auto o = std::make_shared<TimestepStudy>();
  auto* cmd = study.add_subcommand("timestep",
                                   "Time step as a fraction of the Rayleigh step: collision and "
                                   "energy errors against wall time");
  cmd->add_option("--fractions", o->fractions, "Fractions of the Rayleigh step")
      ->check(finite_range(1e-3, 2.0))->capture_default_str();
  cmd->add_option("--box-particles", o->box_particles, "Particles in the closed box")
      ->check(kParticleCount)->capture_default_str();
  cmd->add_option("--box-time", o->box_time, "Simulated time in the box, s")
      ->check(finite_range(1e-6, 10.0))->capture_default_str();
  cmd->add_option("--out", o->out, "Folder for the CSV table and the plot")->capture_default_str();
  cmd->callback([o]() { run_timestep_study(*o); });
}

}  // namespace screwdem::cli
