// `screwdem study skin`: the neighbour skin trades list length (work per
// step) against rebuilds. A lattice of particles collapses into a bed under
// gravity with each skin; the rebuild count and wall time change, the
// result must not: every skin finds every contact, so the states differ
// only by the rounding of sums taken in another order.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "io/scene_file.h"
#include "tools/commands.h"
#include "tools/lattice_bed.h"
#include "tools/study_table.h"

namespace screwdem::cli {
namespace {

struct SkinStudy {
  std::vector<double> skins_mm{0.1, 0.2, 0.4, 0.8, 1.6};
  int particles = 4000;
  double time = 0.03;  // s
  int threads = 1;
  std::string out = "study-skin";
};

struct Outcome {
  Particles particles;
  std::uint64_t rebuilds = 0, steps = 0;
  double wall = 0, kinetic = 0, list_per_particle = 0;
};

Outcome collapse(const SkinStudy& o, double skin, double nudge = 0.0) {
  LatticeBed lattice;
  lattice.particles = o.particles;
  lattice.skin = skin;
  lattice.jitter = 2e-4;  // a loose lattice that collapses: particles travel many skins
  const Scene scene = read_scene_text(lattice.scene_text(), "<study skin>");
  Simulation sim(scene, o.threads);
  lattice.place(sim);
  sim.state().particles.position[0].x() += nudge;  // the control run: chaos from one tiny change
  sim.refresh();
  Outcome r;
  const auto t0 = std::chrono::steady_clock::now();
  double list = 0;
  while (sim.state().time < o.time) {
    sim.step();
    list += static_cast<double>(sim.state().pairs.partner.size());
    ++r.steps;
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rebuilds = sim.state().rebuilds;
  r.particles = sim.state().particles;
  r.kinetic = contact_census(scene, sim.state()).energies.translational;
  r.list_per_particle = list / r.steps / o.particles;
  return r;
}

// largest distance between the same particle (by id) in two outcomes, m
double largest_move(const Particles& a, const Particles& b) {
  std::vector<std::size_t> at(a.size() + b.size() + 1, 0);
  double worst = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b.id[i] < at.size()) at[b.id[i]] = i;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, (a.position[i] - b.position[at[a.id[i]]]).norm());
  return worst;
}

void run_skin_study(const SkinStudy& o) {
  std::printf(
      "screwdem study skin: %d particles of 4 mm collapsing from a lattice under gravity "
      "(cohesion 5 |mg|, every effect on) for %g s, %d thread(s)\n\n",
      o.particles, o.time, o.threads);
  std::vector<Outcome> runs;
  for (double s : o.skins_mm) runs.push_back(collapse(o, s * 1e-3));
  StudyTable t;
  t.title = "neighbour skin: rebuilds and wall time; the result unchanged";
  t.columns = {"skin_mm",   "rebuilds",    "list_per_particle", "wall_s",
               "Mps_per_s", "max_shift_m", "kinetic_rel_diff"};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Outcome& r = runs[k];
    t.rows.push_back({o.skins_mm[k], static_cast<double>(r.rebuilds), r.list_per_particle, r.wall,
                      o.particles * r.steps / r.wall / 1e6,
                      largest_move(r.particles, runs[0].particles),
                      std::abs(r.kinetic - runs[0].kinetic) / runs[0].kinetic});
  }
  // the control: the first skin again with one particle moved by 1e-12 m.
  // A dense collapse is chaotic: rounding differences grow to this size by
  // themselves, so a skin whose differences are no larger changed nothing.
  const Outcome control = collapse(o, o.skins_mm[0] * 1e-3, 1e-12);
  t.rows.push_back({o.skins_mm[0], static_cast<double>(control.rebuilds), control.list_per_particle,
                    control.wall, o.particles * control.steps / control.wall / 1e6,
                    largest_move(control.particles, runs[0].particles),
                    std::abs(control.kinetic - runs[0].kinetic) / runs[0].kinetic});
  t.print();
  std::printf(
      "(max_shift and kinetic_rel_diff: against the first skin; the last row is the first skin "
      "again with one particle moved by 1e-12 m at the start: the chaos floor)\n");
  t.save(o.out, "skin", 0, {1, 3});
}

}  // namespace

void add_study_skin_command(CLI::App& study) {
  auto o = std::make_shared<SkinStudy>();
  auto* cmd = study.add_subcommand(
      "skin", "Neighbour skin: rebuilds and wall time, with the result unchanged");
  cmd->add_option("--skins", o->skins_mm, "Skins, mm")
      ->check(finite_range(1e-3, 100.0))->capture_default_str();
  cmd->add_option("--particles", o->particles, "Particles")
      ->check(kParticleCount)->capture_default_str();
  cmd->add_option("--time", o->time, "Simulated time, s")
      ->check(finite_range(1e-6, 10.0))->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads")->check(kTimedThreads)->capture_default_str();
  cmd->add_option("--out", o->out, "Folder for the CSV table and the plot")->capture_default_str();
  cmd->callback([o]() { run_skin_study(*o); });
}

}  // namespace screwdem::cli
