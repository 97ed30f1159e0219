#include "tools/lattice_bed.h"

#include <cmath>
#include <cstdio>

#include "core/random.h"

namespace screwdem::cli {
namespace {
constexpr double kDiameter = 0.004;  // m
}

int LatticeBed::side() const { return static_cast<int>(std::ceil(std::sqrt(particles / 20.0))); }

int LatticeBed::layers() const { return (particles + side() * side() - 1) / (side() * side()); }

std::string LatticeBed::scene_text() const {
  auto b = [](bool v) { return v ? "true" : "false"; };
  const double w = side() * kDiameter + 0.001, h = layers() * kDiameter + 0.01;
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "[scene]\nname = \"lattice-bed\"\n"
                "[effects]\ngravity = %s\ndamping = %s\ntangential_friction = %s\n"
                "rolling_friction = %s\ncohesion = %s\n"
                "[[materials]]\nname = \"powder\"\n"
                "[[particle_types]]\nname = \"p\"\nmaterial = \"powder\"\ndiameter = %g\n"
                "[contact]\ncohesion = %g\n"
                "[[walls]]\nname = \"bin\"\nmaterial = \"powder\"\nshape = \"box\"\n"
                "min = [0, 0, 0]\nmax = [%g, %g, %g]\n"
                "[settle]\nenabled = false\n",
                b(effects.gravity), b(effects.damping), b(effects.tangential_friction),
                b(effects.rolling_friction), b(effects.cohesion), kDiameter, cohesion, w, w, h);
  std::string text = buf;
  if (skin >= 0) text += "[neighbours]\nskin = " + std::to_string(skin) + "\n";
  return text;
}

void LatticeBed::place(Simulation& sim) const {
  Random rng(7);
  const int n = side();
  for (int k = 0; k < particles; ++k) {
    const int ix = k % n, iy = (k / n) % n, iz = k / (n * n);
    const Vec3 shake(rng.uniform(-1, 1), rng.uniform(-1, 1), 0);
    sim.add_particle(0,
                     Vec3(0.0005 + kDiameter * (ix + 0.5), 0.0005 + kDiameter * (iy + 0.5),
                          kDiameter * (iz + 0.5)) +
                         jitter * shake,
                     Vec3::Zero());
  }
}

}  // namespace screwdem::cli
