// Small helpers shared by the tests: tiny scenes written as TOML strings.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/scene.h"
#include "io/scene_file.h"

namespace screwdem::test {

/// Effects for a test scene, all off unless switched on.
struct TestEffects {
  bool gravity = false, damping = false, friction = false, rolling = false, cohesion = false;
};

/// A scene with one material ("glass", the study's particle values), one
/// particle type "p" of diameter `diameter` (m), the given effects, and
/// `extra` TOML appended (walls, fills, [time_step], [contact] ...).
inline std::string scene_text(const TestEffects& fx, const std::string& extra,
                              double diameter = 0.004) {
  auto b = [](bool v) { return v ? "true" : "false"; };
  std::string s;
  s += "[scene]\nname = \"test\"\nthreads = 1\n";
  s += std::string("[effects]\ngravity = ") + b(fx.gravity) + "\ndamping = " + b(fx.damping) +
       "\ntangential_friction = " + b(fx.friction) + "\nrolling_friction = " + b(fx.rolling) +
       "\ncohesion = " + b(fx.cohesion) + "\n";
  s += "[[materials]]\nname = \"glass\"\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\ndensity = 2500\n";
  s += "[[particle_types]]\nname = \"p\"\nmaterial = \"glass\"\ndiameter = " + std::to_string(diameter) + "\n";
  s += "[settle]\nenabled = false\n";
  s += extra;
  return s;
}

inline Scene make_scene(const TestEffects& fx, const std::string& extra, double diameter = 0.004) {
  return read_scene_text(scene_text(fx, extra, diameter), "test.toml");
}

/// 200 particles dropped into a closed 30 x 30 x 60 mm box, snapshots every
/// `snapshot_interval` (a TOML number, s): the run tests' small scene.
inline std::string dropped_bin(const std::string& snapshot_interval) {
  return "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
         "max = [0.03, 0.03, 0.06]\n"
         "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.01], max = [0.028, 0.028, 0.05] }\n"
         "count = 200\n"
         "[output]\nsnapshot_interval = " +
         snapshot_interval + "\nseries_interval = 0.001\n";
}

/// The Hertz overlap (m) that carries `force` (N): 4/3 E* sqrt(R*) delta^(3/2)
/// = force solved for delta, with E* in Pa and R* in m.
inline double hertz_static_overlap(double force, double e_star, double r_star) {
  return std::pow(3 * force / (4 * e_star * std::sqrt(r_star)), 2.0 / 3.0);
}

/// A head-on impact on a wall in units m* = E* = R* = 1 at speed 1: the
/// overlap x'' = accel(x, x') (accel a law's force over the mass, from
/// x = 0), integrated by RK4 with step h until the sphere leaves (x <= 0).
/// The deepest overlap and the speed it leaves with: an integration of
/// the law alone, independent of the simulation's integrator and contacts.
struct UnitImpact {
  double deepest = 0, rebound = 0;
};
template <class Accel>
UnitImpact unit_impact(Accel accel, double h = 1e-4) {
  double x = 0, v = 1, deepest = 0;
  do {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    deepest = std::max(deepest, x);
  } while (x > 0);
  return {deepest, -v};
}

}  // namespace screwdem::test
