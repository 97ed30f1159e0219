// The sources stage: a large random fill answers a stop request and goes
// on from its count, as if it had not been stopped.
#include <catch2/catch.hpp>

#include <csignal>

#include "core/stop_signals.h"
#include "dem/sources.h"
#include "support.h"

using namespace screwdem;

TEST_CASE("a random fill stopped by SIGTERM stops within a batch and resumes to the same particles",
          "[sources]") {
  // 20 000 particles in a 0.5 m box: a solid fraction of 0.005, no jamming
  const Scene scene = test::make_scene(
      {}, "[domain]\nmin = [0, 0, 0]\nmax = [0.5, 0.5, 0.5]\n"
          "[[fill]]\ntype = \"p\"\nregion = { min = [0.01, 0.01, 0.01], max = [0.49, 0.49, 0.49] }\n"
          "count = 20000\n");
  State whole;
  insert_particles(scene, whole);
  REQUIRE(whole.particles.size() == 20000);

  State stopped;
  {
    StopSignals signals;
    std::raise(SIGTERM);  // the handler only sets the flag
    REQUIRE(StopSignals::requested() == SIGTERM);
    // answered within one batch of 4096 placements, not after all 20 000
    const std::size_t placed = insert_particles(scene, stopped);
    CHECK(placed == 4095);
    CHECK_FALSE(fills_complete(scene, stopped));
  }
  {
    StopSignals fresh;  // a resumed run: no stop requested
    insert_particles(scene, stopped);
  }
  REQUIRE(stopped.particles.size() == 20000);
  CHECK(stopped.particles.position == whole.particles.position);
  CHECK(stopped.particles.id == whole.particles.id);
}
