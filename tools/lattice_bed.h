// A box bin holding a jittered cubic lattice of 4 mm particles (the study's
// material), for benchmarks and studies: gravity compresses it into a
// dense bed. Columns of side x side, as many layers as the count needs.
#pragma once

#include <string>

#include "dem/effects.h"
#include "dem/simulation.h"

namespace screwdem::cli {

struct LatticeBed {
  int particles = 20000;
  Effects effects;        ///< all on by default
  double cohesion = 5.0;  ///< k |mg| when cohesion is on
  double skin = -1;       ///< m (< 0: the scene default)
  double jitter = 2e-5;   ///< m, in x and y, seeded
  int side() const;       ///< particles along x and y
  int layers() const;
  /// The scene file text of the bin (no particles).
  std::string scene_text() const;
  /// Place the lattice into `sim` (then refresh()).
  void place(Simulation& sim) const;
};

}  // namespace screwdem::cli
