#include "dem/forces.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>

#include "dem/contact_law.h"

namespace screwdem {

// Contacts go through three passes: gather (geometry and relative motion of
// each contact into a block), compute (the laws over the whole block, SIMD:
// the laws are long chains of roots and divisions, so running several
// contacts side by side is what makes them fast), scatter (forces, torques
// and histories back to the particles).
inline constexpr int kBlock = 128;
inline constexpr std::uint32_t kWall = 0xffffffffu;

struct ContactBlockStorage {
  int size = 0;
  // where each contact's results go
  std::uint32_t i[kBlock], j[kBlock], coeff[kBlock];  // j = kWall: a wall part
  Vec3* history[kBlock];
  int body[kBlock];
  double px[kBlock], py[kBlock], pz[kBlock];  // walls: the contact point, m
  // geometry and relative motion
  double nx[kBlock], ny[kBlock], nz[kBlock], overlap[kBlock];
  double vx[kBlock], vy[kBlock], vz[kBlock], wx[kBlock], wy[kBlock], wz[kBlock];
  double arm_i[kBlock], arm_j[kBlock];
  // history in, history out; results
  double hx[kBlock], hy[kBlock], hz[kBlock];
  double fx[kBlock], fy[kBlock], fz[kBlock];
  double tix[kBlock], tiy[kBlock], tiz[kBlock], tjx[kBlock], tjy[kBlock], tjz[kBlock];
};

using ContactBlock = ContactBlockStorage;

namespace {

// one slot of the block filled from a contact's geometry
void put(ContactBlock& b, std::uint32_t i, std::uint32_t j, std::uint32_t coeff, Vec3* history,
         const Vec3& n, double overlap, double arm_i, double arm_j, const Vec3& v, const Vec3& w) {
  const int c = b.size++;
  b.i[c] = i;
  b.j[c] = j;
  b.coeff[c] = coeff;
  b.history[c] = history;
  b.nx[c] = n.x();
  b.ny[c] = n.y();
  b.nz[c] = n.z();
  b.overlap[c] = overlap;
  b.vx[c] = v.x();
  b.vy[c] = v.y();
  b.vz[c] = v.z();
  b.wx[c] = w.x();
  b.wy[c] = w.y();
  b.wz[c] = w.z();
  b.arm_i[c] = arm_i;
  b.arm_j[c] = arm_j;
  b.hx[c] = history->x();
  b.hy[c] = history->y();
  b.hz[c] = history->z();
}

template <class Fx>
void compute_block(const PairCoefficients* table, double dt, ContactBlock& b) {
  const int size = b.size;
#pragma omp simd
  for (int c = 0; c < size; ++c)
    contact_lane<Fx>(table[b.coeff[c]], b.nx[c], b.ny[c], b.nz[c], b.overlap[c], b.vx[c], b.vy[c],
                     b.vz[c], b.wx[c], b.wy[c], b.wz[c], b.arm_i[c], b.arm_j[c], dt, b.hx[c],
                     b.hy[c], b.hz[c], b.fx[c], b.fy[c], b.fz[c], b.tix[c], b.tiy[c], b.tiz[c],
                     b.tjx[c], b.tjy[c], b.tjz[c]);
}

template <class Fx>
void scatter_block(const Scene& scene, ContactBlock& b, Vec3* force, Vec3* torque,
                   Vec3* body_force, Vec3* body_torque) {
  for (int c = 0; c < b.size; ++c) {
    const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
    const std::uint32_t i = b.i[c], j = b.j[c];
    force[i] += f;
    torque[i] += Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
    if (j != kWall) {
      force[j] -= f;
      torque[j] += Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
    } else {
      // load on the body: -f at the contact point about its axis origin, and the rolling reaction
      const int body = b.body[c];
      const Vec3 arm = Vec3(b.px[c], b.py[c], b.pz[c]) - scene.bodies[body].motion.axis_origin;
      body_force[body] -= f;
      body_torque[body] += arm.cross(Vec3(-f)) + Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
    }
    if constexpr (Fx::friction) *b.history[c] = Vec3(b.hx[c], b.hy[c], b.hz[c]);
  }
  b.size = 0;
}

template <class Fx>
void contact_forces(const Scene& scene, State& state, ForceWorkspace& ws, int threads) {
  Particles& p = state.particles;
  const std::size_t n = p.size();
  const std::size_t n_types = scene.particle_types.size();
  const std::size_t n_bodies = scene.bodies.size();
  const auto wall_base = static_cast<std::uint32_t>(n_types * n_types);
  const int nt = std::max(1, threads);
  const double dt = scene.dt;
  const PairCoefficients* table = scene.contact_table.data();
  const PairList& pairs = state.pairs;
  WallList& walls = state.walls;
  // a list fresh from a rebuild or a checkpoint: every wall is queried once
  const bool free_travel = scene.wall_free_travel;
  if (free_travel && walls.free_travel.size() != walls.part.size()) {
    walls.free_travel.assign(walls.part.size(), 0.0);
    walls.anchor.assign(walls.part.size(), Vec3::Zero());
  }

  ws.force.resize(nt);
  ws.torque.resize(nt);
  ws.body_force.resize(nt);
  ws.body_torque.resize(nt);
  ws.blocks.resize(nt);
  for (auto& b : ws.blocks)
    if (!b) b = std::make_unique<ContactBlockStorage>();

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    // thread 0 accumulates straight into the particle arrays
    std::vector<Vec3>& force_buffer = t == 0 ? p.force : ws.force[t];
    std::vector<Vec3>& torque_buffer = t == 0 ? p.torque : ws.torque[t];
    force_buffer.assign(n, Vec3::Zero());
    torque_buffer.assign(n, Vec3::Zero());
    ws.body_force[t].assign(n_bodies, Vec3::Zero());
    ws.body_torque[t].assign(n_bodies, Vec3::Zero());
    Vec3* force = force_buffer.data();
    Vec3* torque = torque_buffer.data();
    Vec3* body_force = ws.body_force[t].data();
    Vec3* body_torque = ws.body_torque[t].data();
    ContactBlock& block = *ws.blocks[t];
    block.size = 0;
    Vec3 no_history = Vec3::Zero();
    auto flush_if_full = [&] {
      if (block.size < kBlock) return;
      compute_block<Fx>(table, dt, block);
      scatter_block<Fx>(scene, block, force, torque, body_force, body_torque);
    };
#pragma omp barrier

#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = p.position[i];
      const Vec3 vi = p.velocity[i];
      const Vec3 wi = p.angular_velocity[i];
      const std::size_t ti = p.type[i];
      const auto row = static_cast<std::uint32_t>(ti * n_types);

      // particle-particle contacts (half list: j > i)
      for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
        const std::uint32_t j = pairs.partner[k];
        const Vec3 d = p.position[j] - xi;
        const double dist2 = d.squaredNorm();
        const std::uint32_t ci = row + p.type[j];
        const PairCoefficients& c = table[ci];
        Vec3* h = Fx::friction ? &state.pairs.history[k] : &no_history;
        const double reach2 = Fx::cohesion ? c.reach2 : c.radius_sum * c.radius_sum;
        if (dist2 >= reach2) {
          if constexpr (Fx::friction) clear_history(*h);
          continue;
        }
        const double dist = std::sqrt(dist2);
        const Vec3 normal = d * (1.0 / dist);
        const double arm_i = c.arm_i * dist, arm_j = c.arm_j * dist;
        const Vec3 wj = p.angular_velocity[j];
        const Vec3 v = vi - p.velocity[j] + (arm_i * wi + arm_j * wj).cross(normal);
        put(block, static_cast<std::uint32_t>(i), j, ci, h, normal, c.radius_sum - dist, arm_i,
            arm_j, v, Vec3(wi - wj));
        flush_if_full();
      }

      // particle-wall contacts: a wall is a partner of infinite mass and radius
      const double ri = p.radius[i];
      for (std::uint32_t k = walls.offset[i]; k < walls.offset[i + 1]; ++k) {
        const WallPart& wp = scene.wall_parts[walls.part[k]];
        const Body& body = scene.bodies[wp.body];
        const BodyPose& pose = state.poses[wp.body];
        const auto ci = static_cast<std::uint32_t>(wall_base + ti * n_bodies + wp.body);
        const PairCoefficients& c = table[ci];
        double reach = ri;
        if constexpr (Fx::cohesion) reach += c.cohesion_range;
        Vec3* h = Fx::friction ? &walls.history[k] : &no_history;
        const Shape& part = *body.parts[wp.part];
        WallSample s;
        bool touching = false;
        if (free_travel && wp.free_travel) {
          // skip the query while the particle has not moved (in the body's
          // frame) as far as its last miss said it could: it still misses,
          // and its history was cleared then
          const Vec3 q = to_body_frame(body, pose, xi);
          double& room = walls.free_travel[k];
          if (room > 0 && (q - walls.anchor[k]).squaredNorm() < room * room) continue;
          double travel = 0;
          touching = query_wall_or_free_travel(body, pose, part, xi, q, reach, s, travel) &&
                     s.distance < reach;
          room = touching ? 0.0 : travel;
          if (!touching) walls.anchor[k] = q;
        } else {
          touching = query_wall(body, pose, part, xi, reach, s) && s.distance < reach;
        }
        if (!touching) {
          if constexpr (Fx::friction) clear_history(*h);
          continue;
        }
        const Vec3 normal = -s.normal;
        const Vec3 v = vi - s.velocity + (ri * wi).cross(normal);
        const int slot = block.size;
        put(block, static_cast<std::uint32_t>(i), kWall, ci, h, normal, ri - s.distance, ri, 0.0, v,
            Vec3(wi - pose.angular_velocity));
        block.body[slot] = wp.body;
        block.px[slot] = s.point.x();
        block.py[slot] = s.point.y();
        block.pz[slot] = s.point.z();
        flush_if_full();
      }
    }
    if (block.size > 0) {
      compute_block<Fx>(table, dt, block);
      scatter_block<Fx>(scene, block, force, torque, body_force, body_torque);
    }
    // every thread's last block is in its buffers before any buffer is summed
#pragma omp barrier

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

ForceWorkspace::ForceWorkspace() = default;
ForceWorkspace::~ForceWorkspace() = default;
ForceWorkspace::ForceWorkspace(ForceWorkspace&&) noexcept = default;
ForceWorkspace& ForceWorkspace::operator=(ForceWorkspace&&) noexcept = default;

ForceKernel select_force_kernel(const Effects& effects) { return kKernels[effects.kernel_index()]; }

}  // namespace screwdem
