#include "app/run_checks.h"

#include <cmath>
#include <sstream>

#include "dem/time_step.h"

namespace screwdem {

bool time_step_forced_past_limit(const Scene& scene) {
  return scene.time_step.force && scene.dt > kMaxRayleighFraction * scene.rayleigh_time;
}

std::string losses_beyond_limit(const Scene& scene, const State& state) {
  const std::uint64_t lost = state.ledger.lost, inserted = state.ledger.inserted;
  if (lost == 0) return {};
  const bool forced = time_step_forced_past_limit(scene);
  const double allowed = forced ? 0.0 : scene.max_lost_fraction * static_cast<double>(inserted);
  if (static_cast<double>(lost) <= allowed) return {};
  std::ostringstream m;
  m << lost << " of the " << inserted
    << " particles inserted were lost (left the domain elsewhere than through an outlet) by t = "
    << state.time << " s, step " << state.step << ": ";
  if (forced)
    m << "the time step " << scene.dt << " s is forced past its stable limit "
      << kMaxRayleighFraction * scene.rayleigh_time
      << " s ([time_step] force = true), which loses particles; lower the step";
  else
    m << "more than [run] max_lost_fraction = " << scene.max_lost_fraction
      << " of them; a wall leaks, the domain is too small or the step too long";
  return m.str();
}

}  // namespace screwdem
