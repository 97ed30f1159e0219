#include "feeder/measurements.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "feeder/contact_survey.h"
#include "feeder/discharge_regime.h"
#include "screws/blade_profile.h"
#include "core/error.h"

namespace screwdem {

// mean velocity on a grid of cells over the domain, summed over samples
struct Measurements::VelocityGrid {
  Vec3 origin;
  double cell = 0;
  Int3 dims;
  std::vector<Vec3> sum;
  std::vector<double> count;
  std::size_t samples = 0;
};

Vec3 velocity_cells_along(const Aabb& domain, double cell) {
  return (domain.size() / cell).array().ceil().max(1.0).matrix();
}

ScrewContext screw_context(const Feeder& feeder) {
  ScrewContext c;
  if (!feeder.present) return c;
  c.screw_body = feeder.screw_body;
  if (feeder.mesh_geometry)
    c.mesh = feeder.mesh_geometry;
  else
    c.blades = blade_profiles(feeder.design);
  c.blade_area_per_pitch = feeder.blade_area_per_pitch;
  c.bin_length = feeder.dimensions.bin_length;
  c.casing_radius = feeder.dimensions.casing_radius;
  return c;
}

Measurements::Measurements(const Scene& scene, const MeasureSpec& spec, ScrewContext screw)
    : scene_(scene), spec_(spec), screw_(std::move(screw)) {
  // the |mg| unit: the weight cohesion's k multiplies, the least of any
  // type: the lightest particle's, or a mixture's d50 particle's
  double m = 1e300;
  for (const ParticleType& t : scene.particle_types) m = std::min(m, t.cohesion_mass);
  weight_ = m * (scene.gravity.norm() > 0 ? scene.gravity.norm() : 9.81);

  for (const MeasureBox& b : spec_.boxes) {
    where_.box_forces.push_back(columns_.size());
    columns_.push_back({"force_" + b.name, "|mg|", "sum of normal contact forces with the contact point in " + b.name});
  }
  if ((spec_.drive_torque || !spec_.blade_tips.empty()) && screw_.screw_body < 0)
    throw Error("[measure]: drive_torque and blade_tips need a screw ([feeder])");
  if (spec_.drive_torque) {
    where_.screw_angle = columns_.size();
    where_.drive_torque = columns_.size() + 1;
    where_.drive_power = columns_.size() + 2;
    columns_.push_back({"screw_angle", "rad", "angle the screw has turned"});
    columns_.push_back({"drive_torque", "N m", "torque the drive applies about +x (minus the particles' torque)"});
    columns_.push_back({"drive_power", "W", "drive torque times angular speed"});
  }
  for (std::size_t k = 0; k < spec_.blade_tips.size(); ++k) {
    const std::string at = std::to_string(k);
    where_.blade_tips.push_back(columns_.size());
    where_.blade_tips.push_back(columns_.size() + 1);
    columns_.push_back({"tip_above_" + at, "m", "blade tip height above the axis at x = " + std::to_string(spec_.blade_tips[k]) + " m"});
    columns_.push_back({"tip_below_" + at, "m", "blade tip depth below the axis at x = " + std::to_string(spec_.blade_tips[k]) + " m"});
  }
  if (screw_.bin_length > 0) {
    where_.bed_over_screw = columns_.size();
    columns_.push_back({"bed_over_screw", "particles",
                        "particles in the bin's column over the trough opening"});
  }
  if (spec_.velocity_field.enabled) {
    velocity_ = std::make_unique<VelocityGrid>();
    velocity_->origin = scene.domain.lo;
    velocity_->cell = spec_.velocity_field.cell;
    // the scene reader refused a grid past the limit, at its key
    const Vec3 along = velocity_cells_along(scene.domain, velocity_->cell);
    const double count = along.prod();
    if (count > kMaxVelocityCells) {
      std::ostringstream why;
      why << "measure.velocity_field.cell = " << velocity_->cell << " m makes " << count
          << " cells over the domain, more than " << kMaxVelocityCells << "; enlarge cell";
      throw Error(why.str());
    }
    for (int k = 0; k < 3; ++k) velocity_->dims[k] = static_cast<int>(along[k]);
    const std::size_t cells = static_cast<std::size_t>(velocity_->dims.prod());
    velocity_->sum.assign(cells, Vec3::Zero());
    velocity_->count.assign(cells, 0.0);
  }
}

Measurements::~Measurements() = default;

void Measurements::sample(const State& s, std::vector<double>& values) {
  if (!spec_.boxes.empty()) {
    std::vector<double> sums(spec_.boxes.size(), 0.0);
    for_each_pair_contact(scene_, s, [&](const PairContact& c) {
      for (std::size_t b = 0; b < spec_.boxes.size(); ++b)
        if (spec_.boxes[b].box.contains(c.point)) sums[b] += c.normal_force;
    });
    for (double v : sums) values.push_back(v / weight_);
  }
  if (spec_.drive_torque) {
    const BodyPose& pose = s.poses[screw_.screw_body];
    const Vec3& axis = scene_.bodies[screw_.screw_body].motion.axis_direction;
    const double torque = -s.body_torque[screw_.screw_body].dot(axis);
    values.push_back(pose.angle);
    values.push_back(torque);
    values.push_back(torque * pose.angular_velocity.dot(axis));
  }
  if (!spec_.blade_tips.empty()) {
    // the body angle under the world's +z (90 degrees) and -z (270) after turning by alpha
    const double alpha = s.poses[screw_.screw_body].angle;
    for (double x : spec_.blade_tips) {
      for (double psi : {0.5 * M_PI, 1.5 * M_PI}) {
        if (screw_.mesh) {
          values.push_back(screw_.mesh->tip_radius(psi - alpha, x));
          continue;
        }
        const BladeCrossing c = nearest_blade_crossing(screw_.blades, psi - alpha, x);
        values.push_back(c.flight < 0 ? 0.0 : c.radius);
      }
    }
  }
  if (where_.bed_over_screw)
    values.push_back(bed_over_screw(s.particles.position, screw_.bin_length, screw_.casing_radius));
}

ForceNetwork Measurements::network_at(const State& s) const {
  const ForceNetworkSpec& spec = spec_.force_network;
  ForceNetwork n;
  n.time = s.time;
  for_each_pair_contact(scene_, s, [&](const PairContact& c) {
    const double x = c.point[spec.axis];
    if (x < spec.lo || x > spec.hi) return;
    n.from.push_back(s.particles.position[c.i]);
    n.to.push_back(s.particles.position[c.j]);
    n.normal_force_mg.push_back(c.normal_force / weight_);
  });
  return n;
}

std::optional<ForceNetwork> Measurements::after_sample(const State& s) {
  if (s.phase != Phase::run) return std::nullopt;
  std::optional<ForceNetwork> network;
  if (spec_.force_network.enabled && s.time >= next_network_) {
    network = network_at(s);
    next_network_ = s.time + spec_.force_network.interval - 0.5 * scene_.dt;
  }
  if (velocity_) {
    VelocityGrid& g = *velocity_;
    const Particles& p = s.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      Int3 c;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        c[k] = static_cast<int>(std::floor((p.position[i][k] - g.origin[k]) / g.cell));
        inside = inside && c[k] >= 0 && c[k] < g.dims[k];
      }
      if (!inside) continue;
      const std::size_t idx = static_cast<std::size_t>(c.x() + g.dims.x() * (c.y() + g.dims.y() * c.z()));
      g.sum[idx] += p.velocity[i];
      g.count[idx] += 1;
    }
    ++g.samples;
  }
  return network;
}

std::optional<VelocityField> Measurements::velocity_field() const {
  if (!velocity_) return std::nullopt;
  const VelocityGrid& g = *velocity_;
  VelocityField f;
  f.origin = g.origin;
  f.cell = g.cell;
  f.dims = g.dims;
  f.mean.assign(3 * g.sum.size(), 0.0);
  f.occupancy.assign(g.count.size(), 0.0);
  for (std::size_t k = 0; k < g.sum.size(); ++k) {
    if (g.count[k] > 0)
      for (int d = 0; d < 3; ++d) f.mean[3 * k + d] = g.sum[k][d] / g.count[k];
    f.occupancy[k] = g.samples ? g.count[k] / static_cast<double>(g.samples) : 0.0;
  }
  return f;
}

}  // namespace screwdem
