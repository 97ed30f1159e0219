// The force stage's contact block (lib/dem/forces.cpp): the passes a
// block of contacts goes through between the gather and the particles,
// and the block itself. Internal to the force stage.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/vec3.h"
#include "dem/contact_law.h"
#include "dem/scene.h"

namespace screwdem {

// Pair contacts go through five passes: reach (each list entry's reach
// test, without a branch, and what it read, x_j - x_i, into the block's
// next slot, counted within reach), fill (the motion, coefficients and
// history of the pairs counted), pair geometry (each pair's normal, overlap
// and relative motion, SIMD over the block), compute (the laws over the
// whole block, SIMD: the laws are long chains of roots and divisions, so
// running several contacts side by side is what makes them fast), scatter
// (forces, torques and histories back to the particles). Wall contacts
// have a block of their own: the gather writes a wall's whole geometry,
// then compute and scatter. A block is 372 bytes a contact; 64 contacts
// (24 kB) stay in the first-level data cache (48 kB) beside the particles
// the gather reads, where blocks of twice the bytes were evicted between
// the passes (docs/log/2026-12-24-speed-at-scale.md). The size does not
// change a result: contacts are scattered in the same order whatever the
// blocks (the wall block's flush scatters the pairs gathered before it
// first; forces.cpp).
inline constexpr int kBlock = 64;

// The pair entries out of reach, to have their histories cleared
// (clear_history) in a loop of their own: the reach pass adds every entry
// and counts it only out of reach, so it has no branch on the reach, and
// the clearing loop's branch is on a history not zero, rare among entries
// out of reach (only those that left reach since the last step) and so
// predicted.
struct OutOfReach {
  int size = 0;
  std::uint32_t entry[kBlock];
  std::uint64_t counted = 0;  // entries cleared since the stage began
  void clear_histories(Vec3* history) {
    for (int o = 0; o < size; ++o) clear_history(history[entry[o]]);
    counted += static_cast<std::uint64_t>(size);
    size = 0;
  }
};

// A block of pair contacts or of wall contacts (a thread has one of each):
// the fields the laws read and write are common, the others are one kind's.
struct ContactBlockStorage {
  int size = 0;
  // where each contact's results go
  std::uint32_t i[kBlock], j[kBlock], coeff[kBlock];  // walls: j unused
  std::uint32_t entry[kBlock];                        // pairs: the list entry (its history)
  Vec3* history[kBlock];                              // walls: the entry's history
  OutOfReach out;  // pairs: entries out of reach with a history to clear
  int body[kBlock];
  double px[kBlock], py[kBlock], pz[kBlock];  // walls: the contact point, m
  // pairs, as the gather read them (the pair geometry pass forms the
  // normal, overlap, arms and relative motion from them): x_j - x_i, m, and
  // its square, m^2; v_i - v_j, m/s; w_i and w_j, rad/s; the pair's arm
  // fractions R_i / (R_i + R_j), R_j / (R_i + R_j) and R_i + R_j, m
  double dx[kBlock], dy[kBlock], dz[kBlock], dist2[kBlock];
  double dvx[kBlock], dvy[kBlock], dvz[kBlock];
  double wix[kBlock], wiy[kBlock], wiz[kBlock], wjx[kBlock], wjy[kBlock], wjz[kBlock];
  double fraction_i[kBlock], fraction_j[kBlock], radius_sum[kBlock];
  // geometry and relative motion (walls: the gather's; pairs: the pair
  // geometry pass's; a one-type scene's pairs leave fraction_i, fraction_j
  // and radius_sum unwritten, as every pair's are the same)
  double nx[kBlock], ny[kBlock], nz[kBlock], overlap[kBlock];
  double vx[kBlock], vy[kBlock], vz[kBlock], wx[kBlock], wy[kBlock], wz[kBlock];
  double arm_i[kBlock], arm_j[kBlock];
  // history in, history out; results
  double hx[kBlock], hy[kBlock], hz[kBlock];
  double fx[kBlock], fy[kBlock], fz[kBlock];
  double tix[kBlock], tiy[kBlock], tiz[kBlock], tjx[kBlock], tjy[kBlock], tjz[kBlock];
};

using ContactBlock = ContactBlockStorage;

// one slot of the wall block filled from a contact's geometry, and its
// history slot where the kernel keeps one (without, the laws never read it)
template <bool kHistory>
void put_wall(ContactBlock& b, std::uint32_t i, std::uint32_t coeff, Vec3* history, const Vec3& n,
              double overlap, double arm_i, double arm_j, const Vec3& v, const Vec3& w) {
  const int c = b.size++;
  b.i[c] = i;
  b.coeff[c] = coeff;
  if constexpr (kHistory) b.history[c] = history;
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
  if constexpr (kHistory) {
    b.hx[c] = history->x();
    b.hy[c] = history->y();
    b.hz[c] = history->z();
  }
}

// The gather in two passes. The reach pass (put_reach) writes what the
// reach test read into the next slot and counts the slot only within
// reach, with no branch; the fill pass (fill_pairs), at the flush, reads
// the motion, coefficients and history of the slots counted. An entry out
// of reach (a third of a cohesive bed's, three quarters of a dry one's)
// costs the first pass only.
// kOneType: the block's coefficient rows are not written (every pass
// reads the scene's one row).
template <bool kOneType>
SCREWDEM_HOT void put_reach(ContactBlock& b, int c, std::uint32_t i, std::uint32_t j,
                            std::uint32_t coeff, std::uint32_t entry, const Vec3& d, double dist2) {
  // slot c: the caller counts it if the pair is within reach
  b.i[c] = i;
  b.j[c] = j;
  if constexpr (!kOneType) b.coeff[c] = coeff;
  b.entry[c] = entry;
  b.dx[c] = d.x();
  b.dy[c] = d.y();
  b.dz[c] = d.z();
  b.dist2[c] = dist2;
}

// The block's pair slots (of put_reach) => what the gather reads of their
// particles: v_i - v_j, w_i, w_j, the history; with many types, the arm
// fractions and R_i + R_j (one type: pair_geometry takes its one row's).
template <bool kHistory, bool kOneType>
void fill_pairs(ContactBlock& b, const Vec3* velocity, const Vec3* spin,
                const PairCoefficients* table, const Vec3* history) {
  const int size = b.size;
  for (int c = 0; c < size; ++c) {
    const std::uint32_t i = b.i[c], j = b.j[c];
    const Vec3 dv = velocity[i] - velocity[j];
    const Vec3& wi = spin[i];
    const Vec3& wj = spin[j];
    b.dvx[c] = dv.x();
    b.dvy[c] = dv.y();
    b.dvz[c] = dv.z();
    b.wix[c] = wi.x();
    b.wiy[c] = wi.y();
    b.wiz[c] = wi.z();
    b.wjx[c] = wj.x();
    b.wjy[c] = wj.y();
    b.wjz[c] = wj.z();
    if constexpr (!kOneType) {
      const PairCoefficients& k = table[b.coeff[c]];
      b.fraction_i[c] = k.arm_i;
      b.fraction_j[c] = k.arm_j;
      b.radius_sum[c] = k.radius_sum;
    }
    if constexpr (kHistory) {
      const Vec3& h = history[b.entry[c]];
      b.hx[c] = h.x();
      b.hy[c] = h.y();
      b.hz[c] = h.z();
    }
  }
}

// The pair block => its unit normal, overlap, arms, relative velocity of
// the contact points v = v_i - v_j + (a_i w_i + a_j w_j) x n and relative
// spin w_i - w_j in the geometry arrays. SIMD over the block, from
// contiguous arrays only: the square root and the division, a long chain
// in the scalar gather, run side by side here. kOneType: every pair's arm
// fractions and R_i + R_j are `one`'s. Inlined: as a call of its own (the
// release build's choice) the x86-64-v3 build ran 8 % more instructions a
// particle-step.
template <bool kOneType>
SCREWDEM_HOT void pair_geometry(ContactBlock& b, const PairCoefficients& one) {
  const int size = b.size;
  const double one_fraction_i = one.arm_i, one_fraction_j = one.arm_j;
  const double one_radius_sum = one.radius_sum;
#pragma omp simd
  for (int c = 0; c < size; ++c) {
    const double dist = std::sqrt(b.dist2[c]);
    const double inverse = 1.0 / dist;
    const double nx = b.dx[c] * inverse, ny = b.dy[c] * inverse, nz = b.dz[c] * inverse;
    const double fraction_i = kOneType ? one_fraction_i : b.fraction_i[c];
    const double fraction_j = kOneType ? one_fraction_j : b.fraction_j[c];
    const double arm_i = fraction_i * dist, arm_j = fraction_j * dist;
    // a = a_i w_i + a_j w_j, then a x n; the fused multiply-adds spelt out
    // as the compiler fused them in the scalar gather this pass replaced,
    // so that a run's bits stay those of tests/test_forces.cpp's digests
    const double ax = std::fma(arm_j, b.wjx[c], arm_i * b.wix[c]);
    const double ay = std::fma(arm_j, b.wjy[c], arm_i * b.wiy[c]);
    const double az = std::fma(arm_j, b.wjz[c], arm_i * b.wiz[c]);
    b.nx[c] = nx;
    b.ny[c] = ny;
    b.nz[c] = nz;
    b.overlap[c] = (kOneType ? one_radius_sum : b.radius_sum[c]) - dist;
    b.arm_i[c] = arm_i;
    b.arm_j[c] = arm_j;
    b.vx[c] = b.dvx[c] + std::fma(ay, nz, -(az * ny));
    b.vy[c] = b.dvy[c] + std::fma(az, nx, -(ax * nz));
    b.vz[c] = b.dvz[c] + std::fma(ax, ny, -(ay * nx));
    b.wx[c] = b.wix[c] - b.wjx[c];
    b.wy[c] = b.wiy[c] - b.wjy[c];
    b.wz[c] = b.wiz[c] - b.wjz[c];
  }
}

// The block's laws, SIMD over its contacts. Each lane reads its pair's row
// of coefficients, table[coeff]: the compiler gathers every coefficient
// the laws read, lane by lane, a third of the laws' instructions. kOneRow:
// every contact's row is table[0] (a one-type scene's pairs), read once for
// the whole block.
template <class Fx, bool kOneRow>
void compute_block(const PairCoefficients* table, double dt, ContactBlock& b) {
  const int size = b.size;
  const PairCoefficients& one = table[0];
#pragma omp simd
  for (int c = 0; c < size; ++c)
    contact_lane<Fx>(kOneRow ? one : table[b.coeff[c]], b.nx[c], b.ny[c], b.nz[c], b.overlap[c],
                     b.vx[c], b.vy[c], b.vz[c], b.wx[c], b.wy[c], b.wz[c], b.arm_i[c], b.arm_j[c],
                     dt, b.hx[c], b.hy[c], b.hz[c], b.fx[c], b.fy[c], b.fz[c], b.tix[c], b.tiy[c],
                     b.tiz[c], b.tjx[c], b.tjy[c], b.tjz[c]);
}

// Where a thread's forces go: its own particles' straight into the
// particle arrays; a partner beyond its range (j > i, so only forward, near
// the range's end: particles are sorted by cell) into its spill buffers,
// added after the loop. No thread writes another's particles, and no thread
// zeroes or sums a full-size buffer of its own.
struct ForceSink {
  Vec3* force;
  Vec3* torque;
  std::uint32_t own_end;  // particles below it are the thread's own (or earlier ones')
  Vec3* spill_force;      // [j - own_end]
  Vec3* spill_torque;
  Vec3* body_force;
  Vec3* body_torque;
  void add_partner(std::uint32_t j, const Vec3& f, const Vec3& t) const {
    if (j < own_end) {
      force[j] -= f;
      torque[j] += t;
    } else {
      spill_force[j - own_end] -= f;
      spill_torque[j - own_end] += t;
    }
  }
};

// The pair block => its forces and torques onto both particles, its
// histories back to the list entries; the block emptied.
// The sink and the block's size are copied into locals: the stores to the
// forces could otherwise change them, as far as the compiler can tell, and
// it loaded the sink's pointers and the size again at every contact.
template <class Fx>
void scatter_pairs(ContactBlock& b, const ForceSink& to, Vec3* history) {
  const ForceSink sink = to;
  const int size = b.size;
  for (int c = 0; c < size; ++c) {
    const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
    const std::uint32_t i = b.i[c];
    sink.force[i] += f;
    sink.torque[i] += Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
    sink.add_partner(b.j[c], f, Vec3(b.tjx[c], b.tjy[c], b.tjz[c]));
    if constexpr (ContactModel<Fx>::keeps_history)
      history[b.entry[c]] = Vec3(b.hx[c], b.hy[c], b.hz[c]);
  }
  b.size = 0;
}

// The wall block => its forces and torques onto the particles, the load on
// each body (-f at the contact point about the body's axis origin, and the
// rolling reaction), its histories; the block emptied.
template <class Fx>
void scatter_walls(const Scene& scene, ContactBlock& b, const ForceSink& to) {
  const ForceSink sink = to;  // in locals, as in scatter_pairs
  const int size = b.size;
  for (int c = 0; c < size; ++c) {
    const Vec3 f(b.fx[c], b.fy[c], b.fz[c]);
    const std::uint32_t i = b.i[c];
    sink.force[i] += f;
    sink.torque[i] += Vec3(b.tix[c], b.tiy[c], b.tiz[c]);
    const int body = b.body[c];
    const Vec3 arm = Vec3(b.px[c], b.py[c], b.pz[c]) - scene.bodies[body].motion.axis_origin;
    sink.body_force[body] -= f;
    sink.body_torque[body] += arm.cross(Vec3(-f)) + Vec3(b.tjx[c], b.tjy[c], b.tjz[c]);
    if constexpr (ContactModel<Fx>::keeps_history) *b.history[c] = Vec3(b.hx[c], b.hy[c], b.hz[c]);
  }
  b.size = 0;
}

}  // namespace screwdem
