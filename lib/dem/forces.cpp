#include "dem/forces.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <utility>

#include "dem/contact_law.h"

namespace screwdem {
namespace {

template <class Fx>
void contact_forces(const Scene& scene, State& state, ForceWorkspace& ws, int threads) {
  Particles& p = state.particles;
  const std::size_t n = p.size();
  const std::size_t n_types = scene.particle_types.size();
  const std::size_t n_bodies = scene.bodies.size();
  const int nt = std::max(1, threads);
  const double dt = scene.dt;
  const PairList& pairs = state.pairs;
  WallList& walls = state.walls;
  [[maybe_unused]] std::vector<Vec3>& pair_history = state.pairs.history;

  ws.force.resize(nt);
  ws.torque.resize(nt);
  ws.body_force.resize(nt);
  ws.body_torque.resize(nt);

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    // thread 0 accumulates straight into the particle arrays
    std::vector<Vec3>& force = t == 0 ? p.force : ws.force[t];
    std::vector<Vec3>& torque = t == 0 ? p.torque : ws.torque[t];
    force.assign(n, Vec3::Zero());
    torque.assign(n, Vec3::Zero());
    ws.body_force[t].assign(n_bodies, Vec3::Zero());
    ws.body_torque[t].assign(n_bodies, Vec3::Zero());
    Vec3 dummy_history = Vec3::Zero();
#pragma omp barrier

#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = p.position[i];
      const Vec3 vi = p.velocity[i];
      const Vec3 wi = p.angular_velocity[i];
      const std::size_t ti = p.type[i];
      const PairCoefficients* row = &scene.particle_pairs[ti * n_types];
      Vec3 fi = Vec3::Zero(), tqi = Vec3::Zero();
      ContactResult r;

      // particle-particle contacts (half list: j > i)
      for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
        const std::uint32_t j = pairs.partner[k];
        const Vec3 d = p.position[j] - xi;
        const double dist2 = d.squaredNorm();
        const PairCoefficients& c = row[p.type[j]];
        Vec3& h = [&]() -> Vec3& {
          if constexpr (Fx::friction) return pair_history[k];
          else return dummy_history;
        }();
        const double reach2 = Fx::cohesion ? c.reach2 : c.radius_sum * c.radius_sum;
        if (dist2 >= reach2) {
          if constexpr (Fx::friction) clear_history(h);
          continue;
        }
        const double dist = std::sqrt(dist2);
        const Vec3 normal = d * (1.0 / dist);
        contact_law<Fx>(c, normal, c.radius_sum - dist, c.arm_i * dist, c.arm_j * dist, vi,
                        p.velocity[j], wi, p.angular_velocity[j], dt, h, r);
        fi += r.force_i;
        tqi += r.torque_i;
        force[j] -= r.force_i;
        torque[j] += r.torque_j;
      }

      // particle-wall contacts
      const double ri = p.radius[i];
      for (std::uint32_t k = walls.offset[i]; k < walls.offset[i + 1]; ++k) {
        const WallPart& wp = scene.wall_parts[walls.part[k]];
        const Body& body = scene.bodies[wp.body];
        const BodyPose& pose = state.poses[wp.body];
        const PairCoefficients& c = scene.wall_pairs[ti * n_bodies + wp.body];
        double reach = ri;
        if constexpr (Fx::cohesion) reach += c.cohesion_range;
        WallSample s;
        Vec3& h = [&]() -> Vec3& {
          if constexpr (Fx::friction) return walls.history[k];
          else return dummy_history;
        }();
        if (!query_wall(body, pose, *body.parts[wp.part], xi, reach, s) || s.distance >= reach) {
          if constexpr (Fx::friction) clear_history(h);
          continue;
        }
        // a wall is a partner of infinite mass and radius; the arm is R_i
        contact_law<Fx>(c, -s.normal, ri - s.distance, ri, 0.0, vi, s.velocity, wi,
                        pose.angular_velocity, dt, h, r);
        fi += r.force_i;
        tqi += r.torque_i;
        // load on the body: -force at the contact point, about its axis origin
        ws.body_force[t][wp.body] -= r.force_i;
        ws.body_torque[t][wp.body] +=
            (s.point - body.motion.axis_origin).cross(Vec3(-r.force_i)) + r.torque_j;
      }
      force[i] += fi;
      torque[i] += tqi;
    }

    // reduce the other threads' buffers, in thread order
    if (nt > 1) {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        for (int u = 1; u < nt; ++u) {
          p.force[i] += ws.force[u][i];
          p.torque[i] += ws.torque[u][i];
        }
      }
    }
  }
  state.body_force.assign(n_bodies, Vec3::Zero());
  state.body_torque.assign(n_bodies, Vec3::Zero());
  for (int u = 0; u < nt; ++u)
    for (std::size_t b = 0; b < n_bodies; ++b) {
      state.body_force[b] += ws.body_force[u][b];
      state.body_torque[b] += ws.body_torque[u][b];
    }
}

template <std::size_t... I>
constexpr std::array<ForceKernel, sizeof...(I)> make_kernels(std::index_sequence<I...>) {
  return {&contact_forces<EffectSet<static_cast<int>(I)>>...};
}

constexpr auto kKernels = make_kernels(std::make_index_sequence<kEffectCombinations>{});

}  // namespace

ForceKernel select_force_kernel(const Effects& effects) { return kKernels[effects.kernel_index()]; }

}  // namespace screwdem
