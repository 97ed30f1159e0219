// Uses the installed library: reads the built-in scene and takes a few steps.
#include <cstdio>

#include "dem/simulation.h"
#include "io/scene_file.h"

int main() {
  const screwdem::Scene scene = screwdem::read_scene_text(screwdem::builtin_scene_text(), "built-in");
  screwdem::Simulation sim(scene, 1);
  for (int k = 0; k < 10; ++k) sim.step();
  std::printf("consumer: %zu particles after %llu steps\n", sim.state().particles.size(),
              static_cast<unsigned long long>(sim.state().step));
  return sim.state().step == 10 ? 0 : 1;
}
