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

}  // namespace screwdem::test
