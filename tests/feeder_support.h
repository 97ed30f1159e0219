#pragma once
// Feeder tests' common runs: a bed filled and settled once, and the flow
// of a run started from it, judged as the tests' short runs are.
#include "dem/simulation.h"
#include "feeder/flowrate.h"
#include "io/scene_file.h"

namespace screwdem {

// fill and settle once; every run of a test starts from this bed
inline State settled_bed(const SceneSetup& setup) {
  Simulation sim(setup.scene);
  while (sim.state().phase == Phase::fill || sim.state().phase == Phase::settle) sim.step();
  return sim.state();
}

// the scene turned from the bed on 2 threads => its discharge analysed
// (0.1 s windows, steady from 0.3 s); the state at the end in `end`, if given
inline FlowAnalysis run_from(const SceneSetup& setup, const State& bed, State* end = nullptr) {
  Simulation sim(setup.scene, bed, 2);
  const double start = sim.state().time;
  while (!sim.done()) sim.step();
  if (end) *end = sim.state();
  FlowCriteria k;
  k.window = 0.1;
  k.steady_after = 0.3;
  k.arch_time = 0.3;
  k.swept_throughput = setup.feeder.swept_throughput;
  k.blade_area = setup.feeder.blade_area_per_pitch;
  return analyse_flow(sim.state().discharges, start, sim.state().time, k);
}

}  // namespace screwdem
