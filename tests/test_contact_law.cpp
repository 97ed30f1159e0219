// Contact laws against closed forms: Hertz collisions, restitution, the
// tangential history and the Mindlin force, and each law's part (law_*.h)
// on its own and composed.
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
    // the literature's form of the same duration, 2.868 (m*^2 / (R* E*^2 v))^(1/5)
    // (Johnson, Contact Mechanics), independent of the library's constant
    const double m_star = kMass / 2, r_star = kR / 2;
    CHECK(expected ==
          Approx(2.868 * std::pow(m_star * m_star / (r_star * kEstar * kEstar * v), 0.2)).epsilon(1e-3));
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
  // delta_t,max = mu_s delta (2 - nu) / (2 (1 - nu)), from the material, not
  // the library's coefficient (a wrong Mindlin factor moves the limit)
  const double mindlin = (2 - kNu) / (2 * (1 - kNu));
  CHECK(c.mindlin == Approx(mindlin).epsilon(1e-14));
  const double limit_disp = 0.3 * overlap * mindlin;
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

// ---- each law on its own, as the composition runs it ----

namespace {

// one contact's lane with its own memory for the history and the results
struct LaneFixture {
  double hx = 0, hy = 0, hz = 0, fx = 0, fy = 0, fz = 0;
  double tix = 0, tiy = 0, tiz = 0, tjx = 0, tjy = 0, tjz = 0;
  ContactLane lane;
  LaneFixture(const Vec3& n, double overlap, const Vec3& v, const Vec3& w, double dt)
      : lane{n.x(), n.y(), n.z(), overlap, v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), kR,  0.0, dt,
             hx,    hy,    hz,    fx,      fy,    fz,    tix,   tiy,   tiz,   tjx,   tjy, tjz} {
    lane.begin();
  }
  Vec3 force() const { return Vec3(fx, fy, fz); }
  Vec3 torque_i() const { return Vec3(tix, tiy, tiz); }
  Vec3 torque_j() const { return Vec3(tjx, tjy, tjz); }
  Vec3 tangential() const { return Vec3(lane.ftx, lane.fty, lane.ftz); }
};

// a particle against a wall: R* = R, m* = m
PairCoefficients wall_pair(const ContactParameters& params, bool cohesion = false) {
  const Material glass{"glass", kE, kNu, kRho};
  return pair_coefficients(glass, glass, params, kR, kMass, 0.0, 0.0, cohesion, kMass * 9.81,
                           2 * kR, 1e-5);
}

}  // namespace

TEST_CASE("the Hertz law alone gives 4/3 E* sqrt(R*) delta^(3/2) and nothing apart",
          "[contact_law]") {
  const PairCoefficients c = wall_pair(ContactParameters{});
  const double delta = 1e-5;
  LaneFixture touching(Vec3::UnitZ(), delta, Vec3::Zero(), Vec3::Zero(), 1e-5);
  HertzLaw::apply(c, touching.lane);
  const double expected = 4.0 / 3.0 * kEstar * std::sqrt(kR) * std::pow(delta, 1.5);
  CHECK(touching.lane.elastic == Approx(expected).epsilon(1e-12));
  CHECK(touching.lane.normal == touching.lane.elastic);
  LaneFixture apart(Vec3::UnitZ(), -delta, Vec3::Zero(), Vec3::Zero(), 1e-5);
  HertzLaw::apply(c, apart.lane);
  CHECK(apart.lane.elastic == 0.0);
}

TEST_CASE("normal damping adds c_n sqrt(6 m* E* sqrt(R* delta)) v_n to the repulsion",
          "[contact_law]") {
  ContactParameters params;
  params.normal_damping = 0.4;
  const PairCoefficients c = wall_pair(params);
  const double delta = 2e-6, v_n = 0.3;  // approaching
  LaneFixture f(Vec3::UnitZ(), delta, Vec3(0, 0, v_n), Vec3::Zero(), 1e-5);
  HertzLaw::apply(c, f.lane);
  f.lane.approach();
  const double elastic = f.lane.elastic;
  NormalDampingLaw::apply(c, f.lane);
  const double expected = 0.4 * std::sqrt(6 * kMass * kEstar * std::sqrt(kR * delta)) * v_n;
  CHECK(f.lane.normal - elastic == Approx(expected).epsilon(1e-12));
  // the lane turns the repulsion into a force on i away from j
  f.lane.apply_normal();
  CHECK(f.force().z() == Approx(-(elastic + expected)).epsilon(1e-12));
}

TEST_CASE(
    "tangential damping while sticking is c_t sqrt(6 mu_s m* |f_en| sqrt(1 - x) / delta_t_max)",
    "[contact_law]") {
  ContactParameters params;
  params.sliding_friction = 0.3;
  params.tangential_damping = 0.5;
  const PairCoefficients c = wall_pair(params);
  const double delta = 1e-5, dt = 1e-5;
  const double limit = 0.3 * (2 - kNu) / (2 * (1 - kNu)) * delta;  // delta_t,max
  const double v_t = 0.25 * limit / dt;                // x = 1/4 after one step from rest
  LaneFixture f(Vec3::UnitZ(), delta, Vec3(v_t, 0, 0), Vec3::Zero(), dt);
  HertzLaw::apply(c, f.lane);
  f.lane.approach();
  NormalDampingLaw::apply(c, f.lane);
  MindlinLaw::apply(c, f.lane);
  REQUIRE_FALSE(f.lane.sliding);
  const double elastic_part = f.lane.ftx;
  TangentialDampingLaw::apply(c, f.lane);
  const double x = 0.25;
  const double expected =
      -0.5 * std::sqrt(6 * 0.3 * kMass * f.lane.elastic * std::sqrt(1 - x) / limit) * v_t;
  CHECK(f.lane.ftx - elastic_part == Approx(expected).epsilon(1e-9));
  // and none while sliding
  LaneFixture sliding(Vec3::UnitZ(), delta, Vec3(8 * limit / dt, 0, 0), Vec3::Zero(), dt);
  HertzLaw::apply(c, sliding.lane);
  sliding.lane.approach();
  NormalDampingLaw::apply(c, sliding.lane);
  MindlinLaw::apply(c, sliding.lane);
  REQUIRE(sliding.lane.sliding);
  const double before = sliding.lane.ftx;
  TangentialDampingLaw::apply(c, sliding.lane);
  CHECK(sliding.lane.ftx == before);
}

TEST_CASE("rolling friction alone is mu_r R* |f_en| against the spin and equal and opposite on j",
          "[contact_law]") {
  ContactParameters params;
  params.rolling_friction = 0.05;
  const PairCoefficients c = wall_pair(params);
  const Vec3 w(0, 40.0, 0);  // rad/s: the cap (one step's stopping torque) is far above
  LaneFixture f(Vec3::UnitZ(), 1e-5, Vec3::Zero(), w, 1e-5);
  HertzLaw::apply(c, f.lane);
  f.lane.apply_normal();
  RollingFrictionLaw::apply(c, f.lane);
  const double expected = 0.05 * kR * f.lane.elastic;
  REQUIRE(expected < c.spin_cap * w.norm());
  CHECK(f.torque_i().y() == Approx(-expected).epsilon(1e-12));
  CHECK(f.torque_i().x() == 0.0);
  CHECK(f.torque_j() == Vec3(-f.torque_i()));
  // a slow spin gets the capped torque, which stops it in one step and no
  // more: against a wall (j of infinite inertia) the cap is a hair under
  // I_i / dt, I_i = 2/5 m R^2, so one step's change of spin, T dt / I_i,
  // lands between zero and a millionth of the spin, never past zero
  const double w_slow = 1e-6, dt = 1e-5, inertia = 0.4 * kMass * kR * kR;
  CHECK(c.spin_cap == Approx(inertia / dt * (1 - 1e-6)).epsilon(1e-12));
  LaneFixture slow(Vec3::UnitZ(), 1e-5, Vec3::Zero(), Vec3(0, w_slow, 0), dt);
  HertzLaw::apply(c, slow.lane);
  slow.lane.apply_normal();
  RollingFrictionLaw::apply(c, slow.lane);
  const double w_after = w_slow + slow.torque_i().y() * dt / inertia;
  CHECK(w_after >= 0.0);
  CHECK(w_after <= 1.01e-6 * w_slow);
}

TEST_CASE("constant cohesion pulls k |m g| toward j up to its range and not beyond",
          "[contact_law]") {
  ContactParameters params;
  params.cohesion = 2.0;
  params.cohesion_range = 0.01;
  const PairCoefficients c = wall_pair(params, true);
  const double range = 0.01 * 2 * kR;
  CHECK(c.gap == range);
  CHECK(c.reach2 == (kR + range) * (kR + range));
  const Vec3 n = Vec3(1, 2, 2).normalized();
  for (double gap : {0.5 * range, 1.5 * range}) {
    LaneFixture f(n, -gap, Vec3::Zero(), Vec3::Zero(), 1e-5);
    HertzLaw::apply(c, f.lane);
    f.lane.apply_normal();
    ConstantCohesionLaw::apply(c, f.lane);
    const double pull = gap < range ? 2.0 * kMass * 9.81 : 0.0;
    INFO("gap " << gap << " m");
    CHECK((f.force() - pull * n).norm() < 1e-15);
  }
}

TEST_CASE("the composed kernel is the sum of its laws and keeps only the parts its effects name",
          "[contact_law]") {
  static_assert(ContactModel<EffectSet<2>>::keeps_history);
  static_assert(!ContactModel<EffectSet<13>>::keeps_history);
  static_assert(ContactModel<EffectSet<8>>::acts_across_gap);
  static_assert(!ContactModel<EffectSet<7>>::acts_across_gap);
  static_assert(!ContactModel<EffectSet<0>>::any<LawPhase::tangential>);
  Effects friction, none;
  none.tangential_friction = false;
  CHECK(keeps_history(friction));
  CHECK_FALSE(keeps_history(none));

  ContactParameters params;
  params.cohesion = 3.0;
  params.rolling_friction = 0.02;
  const PairCoefficients c = wall_pair(params, true);
  const Vec3 n = Vec3(0.2, -0.3, 0.9).normalized(), v(0.05, 0.02, -0.1), w(3.0, -1.0, 2.0);
  const double delta = 4e-6, dt = 1e-5;
  // every law by hand, in the composition's order
  LaneFixture parts(n, delta, v, w, dt);
  HertzLaw::apply(c, parts.lane);
  parts.lane.approach();
  NormalDampingLaw::apply(c, parts.lane);
  const double repulsion = parts.lane.normal;
  MindlinLaw::apply(c, parts.lane);
  TangentialDampingLaw::apply(c, parts.lane);
  const Vec3 tangential = parts.tangential();
  // the kernel
  ContactResult r;
  Vec3 history = Vec3::Zero();
  contact_law<EffectSet<15>>(c, n, delta, kR, 0.0, v, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), dt,
                             history, r);
  // (contact_law forms the contact point's velocity itself: here v_i = v, w_i = 0)
  LaneFixture spun(n, delta, v, w, dt);
  ContactModel<EffectSet<15>>::apply(c, spun.lane);
  const Vec3 expected = -repulsion * n + tangential + 3.0 * kMass * 9.81 * n;
  CHECK((spun.force() - expected).norm() < 1e-12 * expected.norm());
  CHECK((r.force_i - expected).norm() < 1e-12 * expected.norm());
  // the torques: the tangential force's about each centre, and rolling against the spin
  const Vec3 t_t = kR * n.cross(tangential);
  const double t_r = std::min(0.02 * kR * parts.lane.elastic, c.spin_cap * w.norm());
  CHECK((spun.torque_i() - (t_t - t_r * w.normalized())).norm() < 1e-12 * t_t.norm());
  // a kernel without friction leaves the history alone
  LaneFixture frictionless(n, delta, v, w, dt);
  frictionless.hx = 1e-7;
  ContactModel<EffectSet<13>>::apply(c, frictionless.lane);
  CHECK(frictionless.hx == 1e-7);
  CHECK(frictionless.tangential().isZero(0.0));
}
