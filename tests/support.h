// Small helpers shared by the tests: tiny scenes written as TOML strings.
#pragma once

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

}  // namespace screwdem::test
