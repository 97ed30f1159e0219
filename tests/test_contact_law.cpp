// Contact laws against closed forms: Hertz collisions, restitution, static
// overlap, sliding and rolling deceleration, cohesion balance.
#include <catch2/catch.hpp>
#include <cmath>

#include "dem/contact_law.h"
#include "dem/simulation.h"
#include "dem/time_step.h"
#include "support.h"

using namespace screwdem;
using test::TestEffects;

namespace {

constexpr double kR = 0.002;  // m, the study's particle radius
const double kE = 1e8, kNu = 0.3, kRho = 2500;
const double kMass = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
const double kEstar = kE / (2 * (1 - kNu * kNu));

struct Collision {
  double restitution;  // |v_rel after| / |v_rel before|
  double duration;     // s, from interpolated first touch to interpolated release
};

// two equal spheres approaching head-on at relative speed v (m/s)
Collision head_on(double v, bool damping, const std::string& contact = "") {
  TestEffects fx;
  fx.damping = damping;
  const Scene scene = test::make_scene(
      fx, "[domain]\nmin = [-0.02, -0.02, -0.02]\nmax = [0.02, 0.02, 0.02]\n"
          "[time_step]\nrayleigh_fraction = 0.02\n[contact]\n" + contact);
  Simulation sim(scene, 1);
  const double gap = 0.5 * v * 20 * scene.dt;  // touch after about 10 steps
  sim.add_particle(0, Vec3(-kR - gap, 0, 0), Vec3(0.5 * v, 0, 0));
  sim.add_particle(0, Vec3(kR + gap, 0, 0), Vec3(-0.5 * v, 0, 0));
  sim.refresh();
  auto overlap = [&]() {
    const auto& p = sim.state().particles.position;
    return 2 * kR - (p[1] - p[0]).norm();
  };
  double t_in = -1, t_out = -1, prev = overlap(), prev_t = 0;
  while (t_out < 0 && sim.state().time < 0.01) {
    sim.step();
    const double o = overlap(), t = sim.state().time;
    if (t_in < 0 && o > 0) t_in = prev_t + (t - prev_t) * (-prev) / (o - prev);
    if (t_in >= 0 && o <= 0 && prev > 0) t_out = prev_t + (t - prev_t) * prev / (prev - o);
    prev = o;
    prev_t = t;
  }
  for (int k = 0; k < 5; ++k) sim.step();  // leave the contact fully
  const auto& vel = sim.state().particles.velocity;
  return {(vel[1] - vel[0]).norm() / v, t_out - t_in};
}

}  // namespace

TEST_CASE("head-on Hertz collision without damping: restitution 1 and Hertz duration",
          "[contact_law]") {
  for (double v : {0.1, 1.0}) {
    const Collision c = head_on(v, false);
    const double expected = hertz_contact_time(kEstar, kR / 2, kMass / 2, v);
    INFO("impact speed " << v << " m/s");
    CHECK(c.restitution == Approx(1.0).epsilon(0.005));
    CHECK(c.duration == Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("restitution with damping does not depend on impact speed", "[contact_law]") {
  std::vector<double> e;
  for (double v : {0.1, 0.3, 1.0, 2.0}) e.push_back(head_on(v, true).restitution);
  const double mean = (e[0] + e[1] + e[2] + e[3]) / 4;
  for (double x : e) CHECK(x == Approx(mean).epsilon(0.01));
  // and it is the restitution the damping law predicts (c_n = 0.3 by default)
  CHECK(mean == Approx(restitution_of_damping(0.3)).epsilon(0.01));
}

TEST_CASE("a scene may give the restitution instead of the normal damping", "[contact_law]") {
  for (double e : {0.2, 0.5, 0.9}) {
    INFO("restitution " << e);
    CHECK(head_on(1.0, true, "restitution = " + std::to_string(e) + "\n").restitution ==
          Approx(e).epsilon(0.01));
  }
  CHECK(damping_for_restitution(1.0) == 0.0);
  CHECK(restitution_of_damping(0.0) == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("the tangential history turns into the tangent plane keeping its length",
          "[contact_law]") {
  const Material glass{"glass", kE, kNu, kRho};
  ContactParameters params;
  const PairCoefficients c =
      pair_coefficients(glass, glass, params, kR, kMass, 0.0, 0.0, false, 0.0, 0.0, 1e-5);
  // a history left from a contact whose normal has turned; no motion now
  Vec3 h(1e-7, 2e-7, -0.5e-7);
  const double before = h.norm();
  const Vec3 n = Vec3(0.3, -0.2, 0.9).normalized();
  ContactResult r;
  contact_law<EffectSet<2>>(c, n, 1e-5, kR, 0.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                            Vec3::Zero(), 1e-5, h, r);
  CHECK(h.norm() == Approx(before).epsilon(1e-12));
  CHECK(std::abs(h.dot(n)) < 1e-20);
  // and a contact that ends clears it
  contact_law<EffectSet<2>>(c, n, -1e-6, kR, 0.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                            Vec3::Zero(), 1e-5, h, r);
  CHECK(h.isZero(0));
  CHECK(r.force_i.isZero(0));
}

TEST_CASE("the Mindlin force reaches the Coulomb limit continuously", "[contact_law]") {
  const Material glass{"glass", kE, kNu, kRho};
  ContactParameters params;
  params.sliding_friction = 0.3;
  const PairCoefficients c =
      pair_coefficients(glass, glass, params, kR, kMass, 0.0, 0.0, false, 0.0, 0.0, 1e-5);
  const double overlap = 1e-5, dt = 1e-5;
  // displace tangentially in small steps; force grows monotonically to mu |f_en|
  Vec3 h = Vec3::Zero();
  double last = 0;
  const double limit_disp = c.sliding * overlap * c.mindlin;
  ContactResult r;
  const Vec3 v(limit_disp / 100 / dt, 0, 0);
  for (int k = 1; k <= 200; ++k) {
    contact_law<EffectSet<2>>(c, Vec3::UnitZ(), overlap, kR, 0.0, v, Vec3::Zero(), Vec3::Zero(),
                              Vec3::Zero(), dt, h, r);
    const double ft = std::abs(r.force_i.x());
    CHECK(ft >= last - 1e-15);
    CHECK(ft <= c.sliding * r.normal_elastic * (1 + 1e-12));
    // the closed form while sticking: mu |f_en| (1 - (1 - x)^(3/2)), x = delta_t / delta_t,max
    const double x = std::min(1.0, k / 100.0);
    CHECK(ft == Approx(c.sliding * r.normal_elastic * (1 - std::pow(1 - x, 1.5))).epsilon(1e-9));
    last = ft;
  }
  CHECK(last == Approx(c.sliding * r.normal_elastic).epsilon(1e-9));
  CHECK(h.norm() == Approx(limit_disp).epsilon(1e-9));  // history stays at the limit
}
