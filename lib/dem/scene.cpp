#include "dem/scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/memory_reuse.h"
#include "dem/mixtures.h"
#include "dem/time_step.h"

namespace screwdem {

namespace {

// a count that no packing of the region (random fill) or of the whole domain
// (a pour, whose particles leave its region) can hold is refused before the
// particles are allocated, with the figures
void check_fill_capacity(const Scene& s, const FillSpec& f) {
  const double r = fill_largest_radius(s, f);
  const double particle_volume = fill_mean_volume(s, f);
  const bool random = f.method == FillSpec::Method::random;
  // a random fill's centres lie in the region, so its particles lie in the region grown by r
  const Aabb room = random ? f.region.grown(r) : s.domain;
  const double capacity = kDensestPacking * room.volume() / particle_volume;
  std::ostringstream m;
  if (static_cast<double>(f.count) > capacity) {
    m << "fill '" << f.name << "': count = " << f.count << " particles of "
      << (f.mixture < 0 ? "diameter " : "largest diameter ") << 2 * r
      << " m cannot fit: the " << (random ? "fill region (grown by a radius)" : "domain")
      << " of " << room.volume() << " m^3 holds at most " << static_cast<std::uint64_t>(capacity)
      << " at the densest packing (" << kDensestPacking << "); lower count or enlarge the "
      << (random ? "region" : "domain");
    throw Error(m.str());
  }
  // a particle with its lists and the step's buffers takes under 1 kB
  // (docs/performance.md); a count whose state cannot fit the machine's
  // memory is refused before the run allocates it
  constexpr double kBytesPerParticle = 1024;
  const double memory = physical_memory_bytes();
  if (memory > 0 && static_cast<double>(f.count) * kBytesPerParticle > memory) {
    m << "fill '" << f.name << "': count = " << f.count << " particles need about "
      << static_cast<double>(f.count) * kBytesPerParticle / 1e9 << " GB (" << kBytesPerParticle
      << " bytes each), more than this machine's " << memory / 1e9 << " GB of memory";
    throw Error(m.str());
  }
}

// the user's coefficients with those of the adhesive laws the scene leaves
// out set to zero: a law that is off adds no reach to its pairs
ContactParameters in_force(const ContactParameters& p, const Effects& fx) {
  ContactParameters q = p;
  if (!fx.sjkr) q.cohesion_energy_density = 0;
  if (!fx.jkr) q.surface_energy = 0;
  return q;
}

// Every time the scene gives, in steps of dt, below kMaxSteps: a run
// takes one step after another, so a time of more steps would never be
// reached (at ten million particle-steps a second, 1e12 steps of a single
// particle are three years), and a step count above 2^63 no longer fits
// the integers the run counts in.
inline constexpr double kMaxSteps = 1e12;

void check_step_counts(const Scene& s) {
  auto check = [&](const std::string& key, double time) {
    if (time / s.dt <= kMaxSteps) return;
    std::ostringstream m;
    m << key << " = " << time << " s is " << time / s.dt << " time steps of dt = " << s.dt
      << " s, more than the " << kMaxSteps << " steps a run can take";
    if (s.time_step.value <= 0 && s.dt < 1e-9)
      m << " (dt is time_step.rayleigh_fraction = " << s.time_step.rayleigh_fraction
        << " of the Rayleigh time " << s.rayleigh_time
        << " s of the smallest, softest particle: check youngs_modulus and density)";
    throw Error(m.str());
  };
  check("settle.min_time", s.settle.min_time);
  check("settle.max_time", s.settle.max_time);
  check("run.duration", s.run_duration);
  check("output.snapshot_interval", s.output.snapshot_interval);
  check("output.series_interval", s.output.series_interval);
  check("output.checkpoint_interval", s.output.checkpoint_interval);
  for (const FillSpec& f : s.fills) {
    check("fill '" + f.name + "': start_time", f.start_time);
    // a pour's default max_time is five times its count at its rate
    check("fill '" + f.name + "': max_time", f.max_time);
  }
}

// Initial motions far beyond any granular flow's (a bullet is 1e3 m/s): a
// particle at them leaves the bed in a step, and their energies overflow (a
// spin of 1e300 rad/s wrote an infinite rotational energy in every row).
inline constexpr double kMaxSpeed = 1e4;  // m/s
inline constexpr double kMaxSpin = 1e8;   // rad/s

void check_initial_motion(const std::string& who, const std::string& key, double value,
                          double limit, const char* unit) {
  if (value <= limit) return;
  std::ostringstream m;
  m << who << ": " << key << " " << value << " " << unit << " is above the " << limit << " "
    << unit << " a particle may start at";
  throw Error(m.str());
}

void check_initial_motions(const Scene& s) {
  for (const FillSpec& f : s.fills) {
    const std::string who = "fill '" + f.name + "'";
    check_initial_motion(who, "|velocity|", f.velocity.stableNorm(), kMaxSpeed, "m/s");
    check_initial_motion(who, "velocity_spread", f.velocity_spread, kMaxSpeed, "m/s");
    check_initial_motion(who, "|angular_velocity|", f.angular_velocity.stableNorm(), kMaxSpin, "rad/s");
    check_initial_motion(who, "angular_velocity_spread", f.angular_velocity_spread, kMaxSpin,
                         "rad/s");
  }
  for (const ExplicitParticle& p : s.explicit_particles) {
    const std::string who = "particle " + p.origin;
    check_initial_motion(who, "|velocity|", p.velocity.stableNorm(), kMaxSpeed, "m/s");
    check_initial_motion(who, "|angular_velocity|", p.angular_velocity.stableNorm(), kMaxSpin, "rad/s");
  }
}

}  // namespace

void finalize_scene(Scene& s) {
  if (s.materials.empty()) throw Error("scene: no materials");
  if (s.particle_types.empty()) throw Error("scene: no particle types");
  const std::size_t nm = s.materials.size();
  if (s.contact_parameters.size() != nm * nm)
    s.contact_parameters.assign(nm * nm, ContactParameters{});

  // particle types: mass and inertia of a solid sphere
  s.max_radius = 0;
  s.rayleigh_time = std::numeric_limits<double>::infinity();
  for (ParticleType& t : s.particle_types) {
    if (t.material < 0 || static_cast<std::size_t>(t.material) >= nm)
      throw Error("particle type '" + t.name + "': unknown material");
    if (!(t.radius > 0)) throw Error("particle type '" + t.name + "': radius must be > 0");
    const Material& m = s.materials[t.material];
    t.mass = m.density * 4.0 / 3.0 * M_PI * t.radius * t.radius * t.radius;
    t.inertia = 0.4 * t.mass * t.radius * t.radius;
    s.max_radius = std::max(s.max_radius, t.radius);
    s.rayleigh_time = std::min(s.rayleigh_time, rayleigh_time(m, t.radius));
    // |mg| of cohesion: the type's own weight, or of its mixture's d50 particle
    const double d_ref = t.mixture < 0 ? 0.0 : s.mixtures[t.mixture].reference_diameter;
    t.cohesion_mass = t.mixture < 0 ? t.mass : m.density * M_PI / 6.0 * d_ref * d_ref * d_ref;
  }

  // the time step, refused above the stable limit unless forced
  s.dt = s.time_step.value > 0 ? s.time_step.value : s.time_step.rayleigh_fraction * s.rayleigh_time;
  const double limit = kMaxRayleighFraction * s.rayleigh_time;
  if (!(s.dt > 0) || !std::isfinite(s.dt)) throw Error("time_step: the step must be > 0");
  if (s.dt > limit && !s.time_step.force) {
    std::ostringstream m;
    m << "time_step: dt = " << s.dt << " s is above the stable limit " << limit << " s ("
      << kMaxRayleighFraction << " x the Rayleigh time " << s.rayleigh_time
      << " s of the smallest particle); lower time_step.value or rayleigh_fraction, or set "
         "time_step.force = true to run anyway";
    throw Error(m.str());
  }

  // coefficient tables: particle pairs, then particle type x body
  const double g = s.gravity.norm() > 0 ? s.gravity.norm() : 9.81;  // |g| defines the cohesion unit
  const std::size_t nt = s.particle_types.size(), nb = s.bodies.size();
  s.particle_pairs.assign(nt * nt, PairCoefficients{});
  s.wall_pairs.assign(nt * nb, PairCoefficients{});
  s.max_cohesion_range = 0;
  for (std::size_t a = 0; a < nt; ++a) {
    const ParticleType& ta = s.particle_types[a];
    for (std::size_t b = 0; b < nt; ++b) {
      const ParticleType& tb = s.particle_types[b];
      const PairCoefficients c = pair_coefficients(
          s.materials[ta.material], s.materials[tb.material],
          in_force(s.parameters(ta.material, tb.material), s.effects),
          ta.radius, ta.mass, tb.radius, tb.mass, s.effects.cohesion,
          g * std::min(ta.cohesion_mass, tb.cohesion_mass), 2.0 * std::min(ta.radius, tb.radius),
          s.dt);
      s.particle_pairs[a * nt + b] = c;
      s.max_cohesion_range = std::max(s.max_cohesion_range, c.gap);
    }
    for (std::size_t b = 0; b < nb; ++b) {
      const Body& body = s.bodies[b];
      if (body.material < 0 || static_cast<std::size_t>(body.material) >= nm)
        throw Error("wall '" + body.name + "': unknown material");
      const PairCoefficients c = pair_coefficients(
          s.materials[ta.material], s.materials[body.material],
          in_force(s.parameters(ta.material, body.material), s.effects), ta.radius, ta.mass, 0.0, 0.0,
          s.effects.cohesion, g * ta.cohesion_mass, 2.0 * ta.radius, s.dt);
      s.wall_pairs[a * nb + b] = c;
      s.max_cohesion_range = std::max(s.max_cohesion_range, c.gap);
    }
  }

  s.contact_table = s.particle_pairs;
  s.contact_table.insert(s.contact_table.end(), s.wall_pairs.begin(), s.wall_pairs.end());

  // every part of every body, numbered scene-wide
  s.wall_parts.clear();
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t k = 0; k < s.bodies[b].parts.size(); ++k)
      s.wall_parts.push_back({static_cast<int>(b), static_cast<int>(k),
                              PartReach::of(s.bodies[b], *s.bodies[b].parts[k]),
                              s.bodies[b].parts[k]->has_free_travel()});

  // default domain: the finite walls and fill regions, with room to spare
  if (s.domain.empty()) {
    Aabb d;
    for (const WallPart& wp : s.wall_parts) {
      const Aabb b = s.bodies[wp.body].parts[wp.part]->bounds();
      for (int k = 0; k < 3; ++k) {
        if (std::isfinite(b.lo[k])) d.lo[k] = std::min(d.lo[k], b.lo[k]);
        if (std::isfinite(b.hi[k])) d.hi[k] = std::max(d.hi[k], b.hi[k]);
      }
    }
    for (const FillSpec& f : s.fills) d.include(f.region);
    for (const ExplicitParticle& p : s.explicit_particles) d.include(p.position);
    if (d.empty() || !d.lo.allFinite() || !d.hi.allFinite())
      throw Error("domain: cannot be derived from the walls and fills; give [domain] min and max");
    s.domain = d.grown(4.0 * s.max_radius);
  }
  for (FillSpec& f : s.fills) {
    if (f.type < 0 || static_cast<std::size_t>(f.type) >= nt)
      throw Error("fill '" + f.name + "': unknown particle type");
    if (f.mixture >= static_cast<int>(s.mixtures.size()))
      throw Error("fill '" + f.name + "': unknown size mixture");
    if (f.region.empty()) throw Error("fill '" + f.name + "': empty region");
    if (f.method == FillSpec::Method::pour && !(f.rate > 0))
      throw Error("fill '" + f.name + "': a pour needs rate > 0 (particles/s)");
    check_fill_capacity(s, f);
    if (f.max_time == 0)
      f.max_time = f.method == FillSpec::Method::pour
                       ? 5.0 * static_cast<double>(f.count) / f.rate + 2.0
                       : 0.0;
  }
  for (const ExplicitParticle& p : s.explicit_particles)
    if (p.type < 0 || static_cast<std::size_t>(p.type) >= nt)
      throw Error("particle " + p.origin + ": unknown particle type");
  if (!(s.skin > 0)) throw Error("neighbours.skin must be > 0");
  check_step_counts(s);
  check_initial_motions(s);
}

}  // namespace screwdem
