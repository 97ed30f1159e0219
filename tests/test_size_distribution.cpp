// Particle size distributions: a large fill's realised d10, d50, d90 and
// class fractions against the target (discrete by mass as a sieve report
// gives it, log-normal by mass, normal by number, truncated); seeded
// draws; and a 3:1 mixture's time step, neighbour lists (against brute
// force) and cohesion coefficients as docs/physics.md defines them.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "app/run_job.h"
#include "dem/contact_law.h"
#include "dem/forces.h"
#include "dem/mixtures.h"
#include "dem/neighbours.h"
#include "dem/sources.h"
#include "dem/time_step.h"
#include "io/hdf5_file.h"
#include "support.h"

using namespace screwdem;

namespace {

// a test scene whose particle type "powder" has `distribution` (a TOML
// inline table), with a random fill of `count` of them in a 0.3 m box
std::string powder_scene(const std::string& distribution, int count, const std::string& extra = "") {
  return "[[particle_types]]\nname = \"powder\"\nmaterial = \"glass\"\nsize_distribution = " +
         distribution +
         "\n[domain]\nmin = [0, 0, 0]\nmax = [0.3, 0.3, 0.3]\n"
         "[[fill]]\ntype = \"powder\"\nregion = { min = [0.01, 0.01, 0.01], max = [0.29, 0.29, "
         "0.29] }\ncount = " +
         std::to_string(count) + "\n" + extra;
}

// 2000 particles, 80 % of 2 mm and 20 % of 6 mm by number, cohesion 5
// |mg|, in a denser box than powder_scene's (a solid fraction of 0.07), so
// that unlike pairs are near
Scene mixture_3_to_1(const test::TestEffects& fx) {
  const std::string mix =
      "{ kind = \"discrete\", basis = \"number\", diameters = [0.002, 0.006], "
      "fractions = [0.8, 0.2] }";
  std::string text = test::scene_text(fx, powder_scene(mix, 2000, "[contact]\ncohesion = 5\n"));
  text.replace(text.find("max = [0.3, 0.3, 0.3]"), 21, "max = [0.1, 0.1, 0.1]");
  text.replace(text.find("max = [0.29, 0.29, 0.29]"), 24, "max = [0.09, 0.09, 0.09]");
  return read_scene_text(text, "test.toml");
}

const std::string kSieve =
    "{ kind = \"discrete\", basis = \"mass\", diameters = [0.0015, 0.002, 0.003, 0.0045], "
    "fractions = [0.05, 0.30, 0.45, 0.20] }";
const std::string kLogNormal =
    "{ kind = \"lognormal\", basis = \"mass\", median = 0.003, sigma = 0.3, min = 0.0015, "
    "max = 0.0045, classes = 16 }";
const std::string kNormal =
    "{ kind = \"normal\", basis = \"number\", mean = 0.003, sigma = 0.0006, min = 0.0015, "
    "max = 0.0045, classes = 12 }";

// the fill placed without dynamics => the fraction of each class, in the basis
std::vector<double> realised_fractions(const Scene& scene, const State& state, bool by_mass) {
  const SizeMixture& m = scene.mixtures.front();
  std::vector<double> w(m.types.size(), 0.0);
  double total = 0;
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    const double d = 2 * state.particles.radius[i];
    const double x = by_mass ? d * d * d : 1.0;
    for (std::size_t k = 0; k < m.types.size(); ++k)
      if (static_cast<int>(state.particles.type[i]) == m.types[k]) w[k] += x;
    total += x;
  }
  for (double& x : w) x /= total;
  return w;
}

}  // namespace

TEST_CASE("a large fill from a sieve report by mass realises its fractions and d10 d50 d90",
          "[size_distribution]") {
  const Scene scene = test::make_scene({}, powder_scene(kSieve, 20000));
  REQUIRE(scene.mixtures.size() == 1);
  const SizeMixture& m = scene.mixtures.front();
  REQUIRE(m.types.size() == 4);
  State state;
  insert_particles(scene, state);
  REQUIRE(state.particles.size() == 20000);
  // the mass fractions within 4 standard deviations of the multinomial draw
  const std::vector<double> mass = realised_fractions(scene, state, true);
  const double target[] = {0.05, 0.30, 0.45, 0.20};
  for (std::size_t k = 0; k < 4; ++k) {
    const double p = m.classes[k].number_fraction;
    const double sd = std::sqrt(p * (1 - p) / 20000) / p * target[k];  // of the class's mass share
    INFO("class " << k);
    CHECK(std::abs(mass[k] - target[k]) < 4 * sd + 1e-3);
  }
  // a sieve report's quantiles: the smallest sieve whose cumulative mass reaches 10, 50, 90 %
  const MixtureReport r = mixture_report(scene, state.particles, 0);
  CHECK(r.target.d10 == 0.002);
  CHECK(r.target.d50 == 0.003);
  CHECK(r.target.d90 == 0.0045);
  CHECK(r.realised.d10 == r.target.d10);
  CHECK(r.realised.d50 == r.target.d50);
  CHECK(r.realised.d90 == r.target.d90);
  CHECK(r.particles == 20000);
  CHECK(r.basis == "mass");
}

TEST_CASE("log-normal by mass and normal by number fills realise their truncated targets",
          "[size_distribution]") {
  struct Case {
    std::string distribution;
    bool by_mass;
    int classes;
    bool geometric;
  };
  for (const Case& c : {Case{kLogNormal, true, 16, true}, Case{kNormal, false, 12, false}}) {
    const Scene scene = test::make_scene({}, powder_scene(c.distribution, 20000));
    const SizeMixture& m = scene.mixtures.front();
    REQUIRE(static_cast<int>(m.types.size()) == c.classes);
    // the smallest class is the smallest particle: the time step is its own
    CHECK(scene.rayleigh_time ==
          Approx(rayleigh_time(scene.materials[0], 0.5 * m.classes.front().diameter)));
    State state;
    insert_particles(scene, state);
    REQUIRE(state.particles.size() == 20000);
    // every class's share against the law's between the class's edges
    const std::vector<double> realised = realised_fractions(scene, state, c.by_mass);
    const double lo = 0.0015, hi = 0.0045;
    auto law_cdf = [&](double d) {
      const double z = c.geometric ? std::log(d / 0.003) / 0.3 : (d - 0.003) / 0.0006;
      return 0.5 * std::erfc(-z / std::sqrt(2.0));
    };
    for (int k = 0; k < c.classes; ++k) {
      const double a = c.geometric ? lo * std::pow(hi / lo, double(k) / c.classes)
                                   : lo + (hi - lo) * k / c.classes;
      const double b = c.geometric ? lo * std::pow(hi / lo, double(k + 1) / c.classes)
                                   : lo + (hi - lo) * (k + 1) / c.classes;
      const double share = (law_cdf(b) - law_cdf(a)) / (law_cdf(hi) - law_cdf(lo));
      INFO("class " << k << " share " << share);
      CHECK(std::abs(realised[k] - share) < 5 * std::sqrt(share / 20000 * 27) + 2e-3);
    }
    // d10 d50 d90 within half a class of the law's (each class simulated at its centre)
    const MixtureReport r = mixture_report(scene, state.particles, 0);
    const double half = c.geometric ? std::pow(hi / lo, 0.5 / c.classes) : 1.0;
    const double half_width = c.geometric ? 0.0 : 0.5 * (hi - lo) / c.classes;
    const double targets[3] = {r.target.d10, r.target.d50, r.target.d90};
    const double got[3] = {r.realised.d10, r.realised.d50, r.realised.d90};
    for (int q = 0; q < 3; ++q) {
      INFO("quantile " << q << ": target " << targets[q] << " realised " << got[q]);
      if (c.geometric)
        CHECK(std::abs(std::log(got[q] / targets[q])) <= std::log(half) * (1 + 1e-9) + 0.01);
      else
        CHECK(std::abs(got[q] - targets[q]) <= half_width * (1 + 1e-9) + 1e-5);
    }
    // the target's quantiles are the truncated law's: its cumulative fraction there
    const double p[3] = {0.1, 0.5, 0.9};
    for (int q = 0; q < 3; ++q)
      CHECK((law_cdf(targets[q]) - law_cdf(lo)) / (law_cdf(hi) - law_cdf(lo)) ==
            Approx(p[q]).epsilon(1e-9));
    // a normal truncated symmetrically about its mean has d50 = mean
    if (!c.geometric) CHECK(r.target.d50 == Approx(0.003).epsilon(1e-9));
  }
}

TEST_CASE("a fill's size draws are seeded and reproducible", "[size_distribution]") {
  const Scene scene = test::make_scene({}, powder_scene(kSieve, 500));
  auto types = [&](int seed) {
    State state;
    state.rng = Random(static_cast<std::uint64_t>(seed));
    insert_particles(scene, state);
    return state.particles.type;
  };
  CHECK(types(3) == types(3));
  CHECK(types(3) != types(4));
}

TEST_CASE("a 3 to 1 mixture: time step of the smallest, lists as brute force, cohesion per pair",
          "[size_distribution]") {
  test::TestEffects fx;
  fx.cohesion = fx.friction = true;
  const Scene scene = mixture_3_to_1(fx);
  const SizeMixture& m = scene.mixtures.front();
  REQUIRE(m.types.size() == 2);
  const int small = m.types[0], large = m.types[1];
  CHECK(scene.particle_types[large].radius == 3 * scene.particle_types[small].radius);
  // the step: 0.2 of the Rayleigh time of the small particle (the study's type "p" is 4 mm)
  CHECK(scene.dt == Approx(0.2 * rayleigh_time(scene.materials[0], 0.001)).epsilon(1e-14));
  // cohesion: k |m g| of the d50 particle (by number: 2 mm) for every pair,
  // acting within 1 % of the pair's smaller diameter
  const double m50 = 2500 * M_PI / 6 * 0.002 * 0.002 * 0.002;
  for (int a : {small, large})
    for (int b : {small, large}) {
      CHECK(scene.pair(a, b).cohesion_force == Approx(5 * m50 * 9.81).epsilon(1e-14));
      CHECK(scene.pair(a, b).cohesion_range ==
            Approx(0.01 * 2 * std::min(scene.particle_types[a].radius,
                                       scene.particle_types[b].radius)).epsilon(1e-14));
    }
  CHECK(scene.wall_pairs.empty());
  // the lists: the cells are sized by the largest particle, and every pair
  // within R_i + R_j + skin + range is listed, as a search of all pairs finds
  State state;
  insert_particles(scene, state);
  REQUIRE(state.particles.size() == 2000);
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  REQUIRE(update_neighbours(scene, state, grid, 2));
  auto id_pairs = [&](const PairList& l) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> s;
    for (std::size_t i = 0; i + 1 < l.offset.size(); ++i)
      for (std::uint32_t k = l.offset[i]; k < l.offset[i + 1]; ++k) {
        const auto a = state.particles.id[i], b = state.particles.id[l.partner[k]];
        s.insert({std::min(a, b), std::max(a, b)});
      }
    return s;
  };
  const auto fast = id_pairs(state.pairs);
  CHECK(fast == id_pairs(brute_force_pairs(scene, state)));
  // and unlike pairs are among them
  int unlike = 0;
  for (std::size_t i = 0; i + 1 < state.pairs.offset.size(); ++i)
    for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k)
      unlike += state.particles.type[i] != state.particles.type[state.pairs.partner[k]];
  CHECK(unlike > 50);
}

namespace {

// The force stage against the law summed over every pair of particles,
// found by brute force: a state compressed so that pairs touch (unlike pairs
// too in a mixture), moving and spinning at random (so that rolling
// friction acts without tangential friction), its histories those of a
// first stage. Kernel C of the study's laws (EffectSet<C>).
template <int C>
void check_forces_against_brute_force(const Scene& scene, bool mixture) {
  using Fx = EffectSet<C>;
  CAPTURE(C, mixture);
  REQUIRE(scene.effects.kernel_index() == C);
  State state;
  insert_particles(scene, state);
  Particles& p = state.particles;
  REQUIRE(p.size() == 2000);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Vec3 centre(0.05, 0.05, 0.05);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position[i] = centre + 0.7 * (p.position[i] - centre);
    p.velocity[i] = 0.1 * Vec3(unit(random), unit(random), unit(random));           // m/s
    p.angular_velocity[i] = 50.0 * Vec3(unit(random), unit(random), unit(random));  // rad/s
  }
  state.rebuild_needed = true;
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  REQUIRE(update_neighbours(scene, state, grid, 1));
  const ForceKernel kernel = select_force_kernel(scene.effects);
  ForceWorkspace ws;
  REQUIRE(kernel(scene, state, ws, 1, {}));  // histories for the touching pairs
  const State before = state;
  REQUIRE(kernel(scene, state, ws, 2, {}));  // two threads: spills too

  // the reference: every pair i < j within reach, in no list's order
  const std::size_t n = p.size();
  std::vector<Vec3> force(n, Vec3::Zero()), torque(n, Vec3::Zero());
  std::vector<Vec3> history(before.pairs.history.size(), Vec3::Zero());
  int within = 0, touching = 0, unlike = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Particles& b = before.particles;
      const PairCoefficients& c = scene.pair(b.type[i], b.type[j]);
      const Vec3 d = b.position[j] - b.position[i];
      if (d.squaredNorm() >= c.reach2) continue;
      // its list entry (the lists are half lists: j > i, from i)
      std::uint32_t k = before.pairs.offset[i];
      while (k < before.pairs.offset[i + 1] && before.pairs.partner[k] != j) ++k;
      REQUIRE(k < before.pairs.offset[i + 1]);
      const double dist = d.norm();
      // (a kernel without Mindlin keeps no histories: the lists hold none)
      const bool kept = !before.pairs.history.empty();
      Vec3 h = kept ? before.pairs.history[k] : Vec3::Zero();
      ContactResult out;
      contact_law<Fx>(c, d / dist, c.radius_sum - dist, c.arm_i * dist, c.arm_j * dist,
                      b.velocity[i], b.velocity[j], b.angular_velocity[i], b.angular_velocity[j],
                      scene.dt, h, out);
      if (kept) history[k] = h;
      force[i] += out.force_i;
      force[j] -= out.force_i;
      torque[i] += out.torque_i;
      torque[j] += out.torque_j;
      ++within;
      touching += dist < c.radius_sum ? 1 : 0;
      unlike += b.type[i] != b.type[j] ? 1 : 0;
    }
  INFO(within << " pairs within reach, " << touching << " touching, " << unlike << " unlike");
  REQUIRE(touching > 200);
  if (mixture) REQUIRE(unlike > 50);
  // the same to rounding: the sums run in another order
  auto largest = [](const std::vector<Vec3>& v) {
    double m = 0;
    for (const Vec3& x : v) m = std::max(m, x.norm());
    return m;
  };
  const double f_scale = largest(force), t_scale = largest(torque), h_scale = largest(history);
  // every kernel pushes touching pairs apart; only those with a torque law
  // turn them, only Mindlin keeps a history
  REQUIRE(f_scale > 0);
  CHECK((t_scale > 0) == (Fx::friction || Fx::rolling));
  CHECK((h_scale > 0) == Fx::friction);
  CHECK(before.pairs.history.empty() == !Fx::friction);
  double f_error = 0, t_error = 0, h_error = 0;
  for (std::size_t i = 0; i < n; ++i) {
    f_error = std::max(f_error, (p.force[i] - force[i]).norm());
    t_error = std::max(t_error, (p.torque[i] - torque[i]).norm());
  }
  for (std::size_t k = 0; k < history.size(); ++k)
    h_error = std::max(h_error, (state.pairs.history[k] - history[k]).norm());
  CHECK(f_error <= 1e-10 * f_scale);
  CHECK(t_error <= 1e-10 * t_scale);
  CHECK(h_error <= 1e-10 * h_scale);
}

// the effects of kernel `c` of the study's laws
test::TestEffects effects_of(int c) {
  test::TestEffects fx;
  fx.damping = (c & 1) != 0;
  fx.friction = (c & 2) != 0;
  fx.rolling = (c & 4) != 0;
  fx.cohesion = (c & 8) != 0;
  return fx;
}

// 2000 particles of 4 mm, cohesion 5 |mg|, in mixture_3_to_1's box: a
// scene of one type, whose kernels read its one row of coefficients once
Scene one_type(const test::TestEffects& fx) {
  const std::string one = "{ kind = \"discrete\", diameters = [0.004], fractions = [1] }";
  std::string text = test::scene_text(fx, powder_scene(one, 2000, "[contact]\ncohesion = 5\n"));
  text.replace(text.find("max = [0.3, 0.3, 0.3]"), 21, "max = [0.1, 0.1, 0.1]");
  text.replace(text.find("max = [0.29, 0.29, 0.29]"), 24, "max = [0.09, 0.09, 0.09]");
  return read_scene_text(text, "test.toml");
}

}  // namespace

TEST_CASE(
    "every kernel's forces are the contact law summed over all pairs found by brute force",
    "[size_distribution][forces]") {
  // a 3 to 1 mixture (several rows of coefficients, read per pair) and a
  // scene of one type, each kernel of the study's laws
  [&]<int... C>(std::integer_sequence<int, C...>) {
    (check_forces_against_brute_force<C>(mixture_3_to_1(effects_of(C)), true), ...);
    (check_forces_against_brute_force<C>(one_type(effects_of(C)), false), ...);
  }(std::make_integer_sequence<int, kStudyEffectCombinations>{});
}

TEST_CASE("a size distribution's errors name the key", "[size_distribution]") {
  CHECK_THROWS_WITH(
      test::make_scene({}, powder_scene("{ kind = \"discrete\", diameters = [0.002, 0.003], "
                                        "fractions = [1] }",
                                        10)),
      Catch::Contains("fractions") && Catch::Contains("one per diameter"));
  CHECK_THROWS_WITH(
      test::make_scene({}, powder_scene("{ kind = \"lognormal\", median = 0.003, sigma = 0.3, "
                                        "min = 0.004, max = 0.002 }",
                                        10)),
      Catch::Contains("min") && Catch::Contains("truncated"));
  CHECK_THROWS_WITH(test::make_scene({}, powder_scene(kSieve, 10, "") + "[[fill]]\ntype = \"dust\"\n"
                                         "region = { min = [0, 0, 0], max = [0.1, 0.1, 0.1] }\n"),
                    Catch::Contains("no particle type named \"dust\"") &&
                        Catch::Contains("\"powder\""));
}

namespace {

// docs/powder.md's examples under "Size distributions": its indented
// lines up to the key table, as a user would paste them into a scene
std::string powder_page_examples() {
  std::ifstream page(std::string(SCREWDEM_SOURCE_DIR) + "/docs/powder.md");
  REQUIRE(page);
  std::string line, examples;
  bool in_section = false;
  while (std::getline(page, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Size distributions";
    if (!in_section) continue;
    if (line.rfind("| key", 0) == 0) break;
    if (line.rfind("    ", 0) == 0) examples += line.substr(4) + "\n";
  }
  return examples;
}

}  // namespace

TEST_CASE("docs/powder.md's size distribution examples are scenes the reader accepts",
          "[size_distribution]") {
  const std::string examples = powder_page_examples();
  REQUIRE(examples.find("[[particle_types]]") != std::string::npos);
  const Scene s = read_scene_text(
      "[[materials]]\nname = \"powder\"\n" + examples +
          "[domain]\nmin = [0, 0, 0]\nmax = [0.3, 0.3, 0.3]\n"
          "[[fill]]\ntype = \"sieved\"\nregion = { min = [0.01, 0.01, 0.01], max = [0.29, 0.29, "
          "0.29] }\ncount = 10\n",
      "powder.md");
  REQUIRE(s.mixtures.size() == 2);
  CHECK(s.mixtures[0].name == "sieved");
  CHECK(s.mixtures[0].target.kind == SizeDistribution::Kind::discrete);
  CHECK(s.mixtures[0].target.basis == SizeDistribution::Basis::mass);
  CHECK(s.mixtures[0].classes.size() == 4);
  CHECK(s.mixtures[1].name == "fitted");
  CHECK(s.mixtures[1].target.kind == SizeDistribution::Kind::lognormal);
  CHECK(s.mixtures[1].classes.size() == 16);
}

TEST_CASE("a run reports its realised size distribution after filling and stores it in HDF5",
          "[size_distribution]") {
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const std::string text =
      "[[particle_types]]\nname = \"powder\"\nmaterial = \"glass\"\nsize_distribution = " +
      kSieve + "\n" +
      "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.05, 0.05, 0.06]\n"
      "[[fill]]\ntype = \"powder\"\nregion = { min = [0.003, 0.003, 0.003], max = [0.047, 0.047, "
      "0.057] }\ncount = 400\n[run]\nduration = 0.002\n[output]\nsnapshot_interval = 0\n";
  const Scene scene = test::make_scene(fx, text);
  RunOptions o;
  o.out_dir = (std::filesystem::path(SCREWDEM_BINARY_DIR) / "test-output" / "size_run").string();
  std::filesystem::remove_all(o.out_dir);
  o.progress = false;
  o.plots = false;
  const RunSummary r = run_job(scene, o);
  REQUIRE(r.status == RunStatus::completed);
  bool noted = false;
  for (const std::string& n : r.notes)
    noted = noted || n.find("size distribution after filling: powder (discrete, by mass): 400 "
                            "particles") != std::string::npos;
  CHECK(noted);
  h5::Handle f = h5::open_file(r.h5_path);
  CHECK(h5::read_doubles(f.id(), "/size_distribution/particles") == std::vector<double>{400});
  CHECK(h5::read_doubles(f.id(), "/size_distribution/target_d50") == std::vector<double>{0.003});
  const MixtureReport expected = [&] {
    State state;
    state.rng = Random(scene.seed);
    insert_particles(scene, state);
    return mixture_report(scene, state.particles, 0);
  }();
  CHECK(h5::read_doubles(f.id(), "/size_distribution/d50") ==
        std::vector<double>{expected.realised.d50});
  CHECK(h5::read_doubles(f.id(), "/size_distribution/d90") ==
        std::vector<double>{expected.realised.d90});
}

TEST_CASE("the feeder fills from a size distribution", "[size_distribution]") {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  const std::string text =
      "[scene]\nname = \"feeder-mixture\"\nthreads = 1\n"
      "[[materials]]\nname = \"powder\"\n[[materials]]\nname = \"steel\"\n"
      "[[particle_types]]\nname = \"sieved\"\nmaterial = \"powder\"\nsize_distribution = " +
      kSieve +
      "\n[feeder]\nbin_length = 0.072\nbin_width = 0.060\nbin_height = 0.100\n"
      "casing_length = 0.072\nwall_material = \"steel\"\nscrew = \"A\"\nvoxel_size = 0.0004\n"
      "facets_per_turn = 32\nparticles = 300\npour_depth = 0.03\nrefill = false\n";
  const SceneSetup setup = read_setup_text(text, "feeder-mixture.toml");
  const Scene& s = setup.scene;
  REQUIRE(s.mixtures.size() == 1);
  CHECK(setup.feeder.spec.mixture == 0);
  const FillSpec& fill = s.fills.back();
  CHECK(fill.mixture == 0);
  // the pour region keeps the largest particle (4.5 mm) off the bin's walls
  CHECK(fill.region.hi.x() == Approx(-0.00225));
  // the swept throughput counts particles of the mixture's mean volume
  const double mean_volume = fill_mean_volume(s, fill);
  CHECK(mean_volume < M_PI / 6 * 0.003 * 0.003 * 0.003);
  // a pour of the feeder's first batch draws from the classes
  State state;
  state.rng = Random(s.seed);
  insert_particles(s, state);
  std::set<std::uint32_t> types(state.particles.type.begin(), state.particles.type.end());
  CHECK(types.size() == 4);
}
