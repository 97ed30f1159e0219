// The adhesive contact laws against their closed forms: JKR's pull-off
// force (3/2) pi w R* for two spheres and a sphere on a wall, its contact
// radius under load (a^3 relation) and the hysteresis of its bond; SJKR's
// force k_coh A with LIGGGHTS's contact areas at several overlaps.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/contact_law.h"
#include "dem/simulation.h"
#include "support.h"

using namespace screwdem;

namespace {

const Material kGlass{"glass", 1e8, 0.3, 2500};
const double kEstar = 1e8 / (2 * (1 - 0.3 * 0.3));

double mass_of(double r) { return 2500 * 4.0 / 3.0 * M_PI * r * r * r; }

// r_j = 0: a wall
PairCoefficients coefficients(double r_i, double r_j, const ContactParameters& p) {
  return pair_coefficients(kGlass, kGlass, p, r_i, mass_of(r_i), r_j, r_j > 0 ? mass_of(r_j) : 0.0,
                           false, 0.0, 0.0, 1e-6);
}

// EffectSet index of one cohesion law and nothing else (effects.h: bits 3-4)
using SjkrOnly = EffectSet<2 << 3>;
using JkrOnly = EffectSet<3 << 3>;
using JkrFriction = EffectSet<2 | (3 << 3)>;

// the force on i along n (> 0: toward j, an attraction) at `overlap`, with
// the history `h` in and out
template <class Fx>
double pull(const PairCoefficients& c, double overlap, Vec3& h) {
  ContactResult out;
  const Vec3 n = Vec3::UnitX();
  contact_law<Fx>(c, n, overlap, c.arm_i, c.arm_j, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                  Vec3::Zero(), 1e-6, h, out);
  return out.force_i.dot(n);
}

// the largest tension over the bonded branch, from the snap to a small load
template <class Fx>
double largest_tension(const PairCoefficients& c) {
  const double lo = -c.jkr_separation, hi = 2 * c.jkr_separation;
  double best = -1e300;
  const int n = 40000;
  for (int k = 0; k <= n; ++k) {
    Vec3 h(0, 0, kBondMark);  // bonded
    best = std::max(best, pull<JkrOnly>(c, lo + (hi - lo) * k / n, h));
  }
  return best;
}

}  // namespace

TEST_CASE("JKR pull-off force is 3/2 pi w R* for two spheres and for a sphere on a wall",
          "[adhesion]") {
  ContactParameters p;
  p.surface_energy = 0.05;  // J/m^2
  struct Case {
    double r_i, r_j, r_star;
  };
  for (const Case& k : {Case{0.002, 0.002, 0.001}, Case{0.002, 0.001, 0.002 / 3.0},
                        Case{0.0015, 0.0, 0.0015}}) {
    const PairCoefficients c = coefficients(k.r_i, k.r_j, p);
    CHECK(c.r_star == Approx(k.r_star).epsilon(1e-14));
    const double pull_off = 1.5 * M_PI * p.surface_energy * k.r_star;
    INFO("R_i " << k.r_i << " R_j " << k.r_j);
    CHECK(largest_tension<JkrOnly>(c) == Approx(pull_off).epsilon(1e-6));
    // the snap gap delta_c = 3/4 (pi^2 w^2 R* / E*^2)^(1/3), and at it 5/9 of the pull-off
    const double snap = 0.75 * std::cbrt(M_PI * M_PI * 0.05 * 0.05 * k.r_star / (kEstar * kEstar));
    CHECK(c.jkr_separation == Approx(snap).epsilon(1e-12));
    Vec3 h(0, 0, kBondMark);
    CHECK(pull<JkrOnly>(c, -snap * (1 - 1e-9), h) == Approx(5.0 / 9.0 * pull_off).epsilon(1e-4));
  }
}

TEST_CASE("JKR contact radius under load follows a^3 = R*/K (P + 3 pi w R* + root)",
          "[adhesion]") {
  ContactParameters p;
  p.surface_energy = 0.2;
  const double r_star = 0.002 * 0.001 / 0.003;
  const PairCoefficients c = coefficients(0.002, 0.001, p);
  for (double overlap : {-0.9 * c.jkr_separation, -0.3 * c.jkr_separation, 0.0, 1e-7, 1e-6, 1e-5,
                         1e-4}) {
    Vec3 h(0, 0, kBondMark);
    const double load = -pull<JkrOnly>(c, overlap, h);  // > 0 pushing
    const double x = JkrLaw::root_of_radius(c, overlap);
    const double a = x * x;
    INFO("overlap " << overlap << " m, load " << load << " N");
    // the branch: at or above the radius of the pull-off, (9 pi w R*^2 / (8 E*))^(1/3)
    const bool held = a >= std::cbrt(9 * M_PI * 0.2 * r_star * r_star / (8 * kEstar));
    CHECK(held == (overlap > -0.5 * c.jkr_separation));
    CHECK(a ==
          Approx(jkr_contact_radius_under_load(kEstar, r_star, 0.2, load, held)).epsilon(1e-9));
    // and the overlap JKR gives that radius: a^2 / R* - sqrt(2 pi w a / E*)
    CHECK(a * a / r_star - std::sqrt(2 * M_PI * 0.2 * a / kEstar) ==
          Approx(overlap).margin(1e-12 * std::max(1e-6, std::abs(overlap))));
  }
  // without load the radius is JKR's a_0 = (9 pi w R*^2 / (2 E*))^(1/3)
  const double a0 = std::cbrt(9 * M_PI * 0.2 * r_star * r_star / (2 * kEstar));
  CHECK(jkr_contact_radius_under_load(kEstar, r_star, 0.2, 0.0) == Approx(a0).epsilon(1e-12));
}

TEST_CASE("JKR bonds at contact and holds in tension to the snap gap, not before touching",
          "[adhesion]") {
  ContactParameters p;
  p.surface_energy = 0.05;
  const PairCoefficients c = coefficients(0.002, 0.002, p);
  const double gap = -0.5 * c.jkr_separation;
  Vec3 apart = Vec3::Zero();  // never touched: no force across the gap
  CHECK(pull<JkrOnly>(c, gap, apart) == 0.0);
  CHECK(apart.isZero(0.0));
  Vec3 h = Vec3::Zero();  // touching forms the bond, kept in the history
  pull<JkrOnly>(c, 1e-7, h);
  CHECK(h.norm() > 0);
  CHECK(pull<JkrOnly>(c, gap, h) > 0.0);  // still bonded, now pulling
  CHECK(h.norm() > 0);
  CHECK(pull<JkrOnly>(c, -1.01 * c.jkr_separation, h) == 0.0);  // past the snap: broken
  CHECK(h.isZero(0.0));
  CHECK(pull<JkrOnly>(c, gap, h) == 0.0);  // and not formed again until touching
  // with friction the tangential history carries the bond while touching
  Vec3 hf = Vec3::Zero();
  pull<JkrFriction>(c, 1e-7, hf);
  CHECK(hf.norm() > 0);
  CHECK(pull<JkrFriction>(c, gap, hf) > 0.0);
  // without surface energy JKR is Hertz
  const PairCoefficients hertz_only = coefficients(0.002, 0.002, ContactParameters{});
  Vec3 h0 = Vec3::Zero();
  const double f = -pull<JkrOnly>(hertz_only, 1e-5, h0);
  CHECK(f == Approx(4.0 / 3.0 * kEstar * std::sqrt(0.001) * std::pow(1e-5, 1.5)).epsilon(1e-12));
}

TEST_CASE("SJKR pulls with k_coh times LIGGGHTS's contact area at several overlaps",
          "[adhesion]") {
  ContactParameters p;
  p.cohesion_energy_density = 3e5;  // J/m^3
  for (const auto& [r_i, r_j] : {std::pair{0.002, 0.002}, std::pair{0.003, 0.001},
                                 std::pair{0.002, 0.0}}) {
    const PairCoefficients c = coefficients(r_i, r_j, p);
    for (double overlap : {1e-7, 1e-6, 1e-5, 1e-4, 4e-4}) {
      Vec3 h = Vec3::Zero();
      const double hertz = c.hertz * std::sqrt(c.r_star * overlap) * overlap;
      const double attraction = pull<SjkrOnly>(c, overlap, h) + hertz;
      // LIGGGHTS-PUBLIC 3.8, cohesion_model_sjkr.h: the areas at centre distance r
      const double r = r_i + r_j - overlap;
      const double area =
          r_j > 0 ? -M_PI / 4 * (r - r_i - r_j) * (r + r_i - r_j) * (r - r_i + r_j) *
                        (r + r_i + r_j) / (r * r)
                  : M_PI * (r_i * r_i - r * r);
      INFO("R_i " << r_i << " R_j " << r_j << " overlap " << overlap);
      CHECK(attraction == Approx(3e5 * area).epsilon(1e-9));
    }
    Vec3 h = Vec3::Zero();
    CHECK(pull<SjkrOnly>(c, -1e-6, h) == 0.0);  // none at a gap
  }
}

static Scene scene_with(const test::TestEffects& fx, const std::string& law,
                        const std::string& extra);
// a test scene with `law` = true added to its [effects]
Scene scene_with(const test::TestEffects& fx, const std::string& law, const std::string& extra) {
  std::string text = test::scene_text(fx, extra);
  const std::string key = "\ncohesion = ";
  text.insert(text.find(key) + 1, law + " = true\n");
  return read_scene_text(text, "test.toml");
}

TEST_CASE("the scene reader takes one cohesion law and the adhesive coefficients",
          "[adhesion]") {
  test::TestEffects fx;
  const std::string domain = "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n";
  const Scene jkr = scene_with(fx, "jkr", domain + "[contact]\nsurface_energy = 0.05\n");
  CHECK(jkr.effects.kernel_index() == (3 << 3));
  CHECK(jkr.pair(0, 0).jkr_separation > 0);
  CHECK(jkr.max_cohesion_range == jkr.pair(0, 0).jkr_separation);
  const Scene sjkr = scene_with(fx, "sjkr", domain + "[contact]\ncohesion_energy_density = 3e5\n");
  CHECK(sjkr.effects.kernel_index() == (2 << 3));
  CHECK(sjkr.pair(0, 0).sjkr_density == 3e5);
  const Scene off = test::make_scene(fx, domain + "[contact]\nsurface_energy = 0.05\n");
  CHECK(off.pair(0, 0).gap == 0.0);  // a law left out adds no reach
  test::TestEffects both;
  both.cohesion = true;
  CHECK_THROWS_WITH(scene_with(both, "sjkr", domain), Catch::Contains("one cohesion law at most"));
}

TEST_CASE("a slow sphere sticks to a wall with JKR and rebounds without it", "[adhesion]") {
  test::TestEffects fx;
  fx.damping = true;
  const std::string box =
      "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.02, 0.02, 0.02]\n[contact]\nsurface_energy = 0.5\n";
  auto final_state = [&](bool jkr) {
    const Scene scene = jkr ? scene_with(fx, "jkr", box) : test::make_scene(fx, box);
    Simulation sim(scene, 1);
    sim.add_particle(0, Vec3(0.01, 0.01, 0.002 + 2e-5), Vec3(0, 0, -0.01));
    sim.refresh();
    while (sim.state().time < 0.01) sim.step();
    const Particles& p = sim.state().particles;
    return std::pair{p.position[0].z() - 0.002, p.velocity[0].z()};  // gap to the floor, m; m/s
  };
  const auto [gap_jkr, v_jkr] = final_state(true);
  const auto [gap_hertz, v_hertz] = final_state(false);
  // Hertz with c_n = 0.3 gives back e(c_n) = 0.39 of the 0.01 m/s (the
  // damping law's restitution, checked against head-on collisions in
  // test_contact_law.cpp and LIGGGHTS's rebound in test_liggghts_export.cpp);
  // JKR holds it within its snap gap
  CHECK(v_hertz == Approx(0.01 * restitution_of_damping(0.3)).epsilon(0.02));
  CHECK(gap_hertz > 1e-5);
  CHECK(std::abs(v_jkr) < 1e-4);
  CHECK(gap_jkr < 0.75 * std::cbrt(M_PI * M_PI * 0.25 * 0.002 / (kEstar * kEstar)));
}
