#include "dem/forces.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>

#include "core/error.h"
#include "dem/contact_block.h"
#include "dem/contact_law.h"

namespace screwdem {

// the share of pair entries within reach (of the last stage) from which
// the gather runs without a branch on the reach: out of reach an entry's
// slot is written for nothing, within reach the branch would be missed
// about as often as it is out (measured: a cohesive bed, about 0.65 within,
// is faster without the branch; a dry one, about 0.25 within, with it;
// docs/log/2026-12-24-gather-branches.md)
inline constexpr double kBranchFreeWithin = 0.4;
// the particles of a thread's range from which its gather asks ahead for
// the lines the flush of its block reads and writes (prefetch_pair): on
// fewer, their fields stay in the core's caches, and the requests cost
// more than they save (docs/log/2026-12-25-prefetch-in-one-process.md)
inline constexpr std::size_t kPrefetchFrom = 20000;
// how many entries ahead the reach pass asks for its partner's position,
// with the same threshold (8 entries ahead gained less; 32 and 64 the same)
inline constexpr std::uint32_t kPositionAhead = 32;
// the work of a particle, a pair entry and a wall entry in balance_threads
// (measured in the turning feeder: with these both threads end the contact
// loop together)
inline constexpr std::uint64_t kParticleWork = 2, kPairWork = 1, kWallWork = 4;

// Unused bytes around each thread's buffers. Two threads' data must not
// share a cache line, and must not lie just past each other's either: a
// core streaming to the end of its buffer prefetches the lines after it,
// and on the project's VM (cores ~500 ns apart) thread 0's prefetches of
// the start of thread 1's block, allocated right after its own, made
// thread 1's contact loop 20 to 30 % slower whenever both loops ran.
// Alignment to 64 bytes alone (192 bytes apart) did not help; 256 and 1024
// bytes did (docs/performance.md, "the contact blocks' neighbours").
inline constexpr std::size_t kGuardBytes = 1024;

// A zeroed buffer of Vec3 with kGuardBytes of its own on each side (the
// guards are zeroed once, when the size changes; the buffer every time).
class GuardedVec3s {
 public:
  Vec3* zeroed(std::size_t n) {
    if (buffer_.size() != n + 2 * kGuard)
      buffer_.assign(n + 2 * kGuard, Vec3::Zero());
    else
      std::fill(buffer_.begin() + kGuard, buffer_.end() - kGuard, Vec3::Zero());
    return buffer_.data() + kGuard;
  }
  Vec3* data() { return buffer_.data() + kGuard; }

 private:
  static constexpr std::size_t kGuard = (kGuardBytes + sizeof(Vec3) - 1) / sizeof(Vec3);
  std::vector<Vec3> buffer_;
};

// One thread's working memory in the force stage, allocated by that thread
// (its own malloc arena, first touched on its own core).
struct alignas(64) ThreadScratch {
  char guard_before[kGuardBytes];
  ContactBlock block;       // pair contacts
  ContactBlock wall_block;  // wall contacts
  char guard_after[kGuardBytes];
  GuardedVec3s spill_force, spill_torque;  // [particle - ranges.hi(t)]
  GuardedVec3s body_force, body_torque;    // [body]
  std::uint64_t pairs_within = 0;          // the stage's pair entries within reach
};

namespace {

// Spins until another thread's loop of this stage has ended: at once as a
// rule, since the balance ends the loops together. Yields after a while,
// so that a thread waiting on a descheduled one gives its core back.
void wait_for_loop_end(const std::atomic<std::uint64_t>& loop_end, std::uint64_t stage) {
  for (int spins = 0; loop_end.load(std::memory_order_acquire) != stage; ++spins) {
    if (spins < 4096) {
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }
}

// Each thread's particles: contiguous ranges of equal estimated work (list
// entries; a wall entry weighs more, a query being dearer than a pair
// test), so that no thread waits at the end of the contact loop; and how far
// each thread's partners reach past its range. A function of the lists
// only, so results stay the same for a thread count; with measured balance,
// of the threads' measured speeds too.
void balance_threads(const State& state, int nt, bool measured, ForceWorkspace& ws) {
  const std::size_t n = state.particles.size();
  if (ws.ranges.fit(n, nt) && ws.ranges_rebuild == state.rebuilds) return;
  const PairList& pairs = state.pairs;
  const WallList& walls = state.walls;
  auto work_before = [&](std::size_t i) {
    return kParticleWork * i + kPairWork * pairs.offset[i] + kWallWork * walls.offset[i];
  };
  const std::uint64_t total = work_before(n);
  const auto nts = static_cast<std::size_t>(nt);
  if (measured) {
    if (ws.share.size() != nts) {
      ws.share.assign(nts, 1.0 / nt);
    } else if (ws.stage_time.size() == nts) {
      std::vector<double> seconds(nts);
      for (std::size_t t = 0; t < nts; ++t) seconds[t] = ws.stage_time[t].seconds;
      ws.share = shares_from_speeds(ws.share, ws.range_work, seconds);
    }
  }
  std::vector<std::size_t>& begin = ws.ranges.begin;
  begin.assign(nts + 1, n);
  begin[0] = 0;
  std::size_t i = 0;
  double before = 0;  // the shares of the threads before t
  for (int t = 1; t < nt; ++t) {
    before += measured ? ws.share[static_cast<std::size_t>(t) - 1] : 0.0;
    const std::uint64_t goal =
        measured ? static_cast<std::uint64_t>(static_cast<double>(total) * before)
                 : total * static_cast<std::uint64_t>(t) / static_cast<std::uint64_t>(nt);
    while (i < n && work_before(i) < goal) ++i;
    begin[static_cast<std::size_t>(t)] = i;
  }
  if (measured) {
    ws.range_work.resize(nts);
    for (int t = 0; t < nt; ++t)
      ws.range_work[static_cast<std::size_t>(t)] =
          static_cast<double>(work_before(ws.ranges.hi(t)) - work_before(ws.ranges.lo(t)));
    ws.stage_time.assign(nts, {});
  }
  ws.spill_end.assign(static_cast<std::size_t>(nt), 0);
  for (int t = 0; t < nt; ++t) {
    std::size_t end = ws.ranges.hi(t);
    for (std::uint32_t k = pairs.offset[ws.ranges.lo(t)]; k < pairs.offset[ws.ranges.hi(t)]; ++k)
      end = std::max<std::size_t>(end, pairs.partner[k] + 1);
    ws.spill_end[static_cast<std::size_t>(t)] = end;
  }
  ws.ranges_rebuild = state.rebuilds;
}

// the lists => each pair entry's centre and the particles with wall
// entries (ForceWorkspace), when the lists changed
void index_entries(const State& state, ForceWorkspace& ws) {
  const PairList& pairs = state.pairs;
  const WallList& walls = state.walls;
  const std::size_t n = state.particles.size();
  if (ws.entries_rebuild == state.rebuilds && ws.entries_particles == n &&
      ws.entry_centre.size() == pairs.partner.size() && !ws.entry_centre.empty())
    return;
  ws.entry_centre.resize(pairs.partner.size());
  ws.wall_centres.clear();
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(ws.entry_centre.begin() + pairs.offset[i],
              ws.entry_centre.begin() + pairs.offset[i + 1], static_cast<std::uint32_t>(i));
    if (walls.offset[i + 1] > walls.offset[i])
      ws.wall_centres.push_back(static_cast<std::uint32_t>(i));
  }
  ws.entries_rebuild = state.rebuilds;
  ws.entries_particles = n;
}

// the lists and the thread count => ranges of equal work, each thread's
// scratch slot and loop-end flag, the wall entries' free travels (lists
// from a checkpoint or a detached state query every wall once; a rebuild
// carries the rooms it had); returns the stage's number
std::uint64_t prepare_stage(const Scene& scene, State& state, ForceWorkspace& ws, int nt,
                            bool timed) {
  WallList& walls = state.walls;
  if (scene.wall_free_travel && walls.free_travel.size() != walls.part.size()) {
    walls.free_travel.assign(walls.part.size(), 0.0);
    walls.anchor.assign(walls.part.size(), Vec3::Zero());
  }
  balance_threads(state, nt, timed, ws);
  index_entries(state, ws);
  ws.scratch.resize(static_cast<std::size_t>(nt));
  // atomics do not move: a new vector when the thread count changes
  if (ws.loop_end.size() != static_cast<std::size_t>(nt))
    ws.loop_end = std::vector<ForceWorkspace::LoopEnd>(static_cast<std::size_t>(nt));
  return ++ws.stages;
}

// thread t's particles lo..hi => their forces and torques zeroed, its
// scratch made (by the thread itself), its spill and body buffers zeroed:
// where its contacts' results go
SCREWDEM_HOT ForceSink open_sink(const Scene& scene, State& state, ForceWorkspace& ws, int t) {
  Particles& p = state.particles;
  const std::size_t lo = ws.ranges.lo(t), hi = ws.ranges.hi(t);
  std::fill(p.force.begin() + lo, p.force.begin() + hi, Vec3::Zero());
  std::fill(p.torque.begin() + lo, p.torque.begin() + hi, Vec3::Zero());
  std::unique_ptr<ThreadScratch>& mine = ws.scratch[static_cast<std::size_t>(t)];
  if (!mine) mine = std::make_unique<ThreadScratch>();
  ThreadScratch& scratch = *mine;
  scratch.block.size = 0;
  scratch.wall_block.size = 0;
  const std::size_t spills = ws.spill_end[static_cast<std::size_t>(t)] - hi;
  const std::size_t n_bodies = scene.bodies.size();
  return {p.force.data(),
          p.torque.data(),
          static_cast<std::uint32_t>(hi),
          scratch.spill_force.zeroed(spills),
          scratch.spill_torque.zeroed(spills),
          scratch.body_force.zeroed(n_bodies),
          scratch.body_torque.zeroed(n_bodies)};
}

// One thread's contacts: its particles' list entries => contacts in its
// blocks, one of pairs and one of walls => (a block at a time) forces,
// torques and histories through its sink. The loops read the pass's fields
// into locals first: the block's stores could alias the fields, and the
// compiler would load them again at every entry.
template <class Fx>
struct ContactPass {
  using Model = ContactModel<Fx>;
  const Scene& scene;
  State& state;
  const ForceSink& sink;
  ContactBlock& block;       // pairs
  ContactBlock& wall_block;  // walls
  const ForceWorkspace& workspace;
  std::uint64_t& within_count;  // the pair entries within reach, counted as they pass
  // the gather without a branch on the reach when the last stage had
  // kBranchFreeWithin or more of its entries within reach (a cohesive bed:
  // about two thirds, few slots written for nothing; a dry one: a quarter,
  // where most writes would be wasted)
  bool branch_free = workspace.within_fraction >= kBranchFreeWithin;
  const PairCoefficients* table = scene.contact_table.data();
  std::size_t n_types = scene.particle_types.size(), n_bodies = scene.bodies.size();
  std::uint32_t wall_base = static_cast<std::uint32_t>(n_types * n_types);  // walls' first row
  bool free_travel = scene.wall_free_travel;
  bool one_type = n_types == 1;

  // what the contacts of one particle share (passed by value)
  struct Centre {
    std::uint32_t i;
    Vec3 x, v, w;
    std::size_t type;
  };

  // the particles lo..hi => every contact of theirs computed and scattered,
  // in the order of the particles: each one's pairs, then its walls. The
  // pair entries of the particles up to the next one with walls run as one
  // flat loop over the entries. The walls wait in their block; since a
  // particle's partners come after it, no later pair adds to a particle
  // whose walls wait, so scattering the pairs gathered so far before the
  // walls (flush_walls) adds every particle's terms in the order of the
  // gather, as a single block in that order would.
  SCREWDEM_HOT void run(std::size_t lo, std::size_t hi) {
    const Particles& p = state.particles;
    const std::vector<std::uint32_t>& with_walls = workspace.wall_centres;
    const bool ask_ahead = hi - lo >= kPrefetchFrom;
    auto next = std::lower_bound(with_walls.begin(), with_walls.end(), lo);
    block.out.counted = 0;
    std::uint32_t k = state.pairs.offset[lo];
    for (;; ++next) {
      const bool walls_here = next != with_walls.end() && *next < hi;
      const std::size_t last = walls_here ? *next + std::size_t{1} : hi;  // pairs up to here
      const std::uint32_t k_end = state.pairs.offset[last];
      // what wall_contacts reads first of the particle with walls, read
      // nowhere else in the loop (in a one-type scene), asked for while
      // the pairs before it run
      if (ask_ahead && walls_here) {
        __builtin_prefetch(p.type.data() + *next);
        __builtin_prefetch(p.radius.data() + *next);
        __builtin_prefetch(state.walls.offset.data() + *next);
      }
      if (one_type)
        branch_free ? pair_entries<true, true>(k, k_end, ask_ahead)
                    : pair_entries<false, true>(k, k_end, ask_ahead);
      else
        branch_free ? pair_entries<true, false>(k, k_end, ask_ahead)
                    : pair_entries<false, false>(k, k_end, ask_ahead);
      k = k_end;
      if (!walls_here) break;
      const std::size_t i = *next;
      wall_contacts(Centre{static_cast<std::uint32_t>(i), p.position[i], p.velocity[i],
                           p.angular_velocity[i], p.type[i]});
    }
    if (wall_block.size > 0)
      flush_walls();
    else if (block.size > 0)
      flush_pairs();
    if constexpr (Model::keeps_history) {
      // the entries out of reach, counted by the branch-free gather
      block.out.clear_histories(state.pairs.history.data());
      if (branch_free)
        within_count += (state.pairs.offset[hi] - state.pairs.offset[lo]) - block.out.counted;
    }
  }

  // the pair block => its laws computed, their results scattered; the block emptied
  SCREWDEM_HOT void flush_pairs() {
    ContactBlock& b = block;
    const Vec3* velocity = state.particles.velocity.data();
    const Vec3* spin = state.particles.angular_velocity.data();
    Vec3* history = state.pairs.history.data();
    if (one_type) {
      fill_pairs<Model::keeps_history, true>(b, velocity, spin, table, history);
      pair_geometry<true>(b, table[0]);
      compute_block<Fx, true>(table, scene.dt, b);
    } else {
      fill_pairs<Model::keeps_history, false>(b, velocity, spin, table, history);
      pair_geometry<false>(b, table[0]);
      compute_block<Fx, false>(table, scene.dt, b);
    }
    scatter_pairs<Fx>(b, sink, history);
  }

  // the pairs gathered so far, then the wall block => computed and
  // scattered, in that order (see run); both blocks emptied
  SCREWDEM_HOT void flush_walls() {
    if (block.size > 0) flush_pairs();
    compute_block<Fx, false>(table, scene.dt, wall_block);
    scatter_walls<Fx>(scene, wall_block, sink);
  }

  // entry k's pair (partner j) => a request for the lines its block's flush
  // reads and writes: the partner's velocity and spin, the entry's history
  // (fill_pairs), the partner's force and torque (scatter_pairs; the spill's
  // for a partner past the thread's range, so no line of another thread's is
  // asked for). Between here and the flush lie up to a block of entries.
  [[gnu::always_inline]] inline void prefetch_pair(std::uint32_t j, std::uint32_t k,
                                                   const Vec3* velocity, const Vec3* spin,
                                                   const Vec3* history) const {
    __builtin_prefetch(velocity + j);
    __builtin_prefetch(spin + j);
    if constexpr (Model::keeps_history) __builtin_prefetch(history + k);
    const std::uint32_t own = sink.own_end;
    const Vec3* force = j < own ? sink.force + j : sink.spill_force + (j - own);
    const Vec3* torque = j < own ? sink.torque + j : sink.spill_torque + (j - own);
    __builtin_prefetch(force, 1);
    __builtin_prefetch(torque, 1);
  }

  // pair entries k0..k1 (half list: j > i) => their particle contacts in
  // the block, in order; an entry out of reach has its history cleared.
  // kBranchFree: the same, without a branch on the reach (see below).
  // kOneType: every particle of the scene is of one type (one row of
  // coefficients for every pair, read once). ask_ahead: prefetch what the
  // reach test and the flush will read (kPrefetchFrom).
  template <bool kBranchFree, bool kOneType>
  SCREWDEM_HOT void pair_entries(std::uint32_t k0, std::uint32_t k1, bool ask_ahead) {
    const Particles& p = state.particles;
    PairList& pairs = state.pairs;
    const PairCoefficients* const coefficients = table;
    ContactBlock& b = block;
    // the arrays' addresses and the block's counts in locals: the block's
    // stores and the flush could otherwise change them, as far as the
    // compiler can tell, and it would load them again at every entry
    const Vec3* const position = p.position.data();
    const auto* const type = p.type.data();
    const std::uint32_t* const partner = pairs.partner.data();
    const std::uint32_t* const centre_of = workspace.entry_centre.data();
    Vec3* const history = pairs.history.data();
    const Vec3* const velocity = p.velocity.data();
    const Vec3* const spin = p.angular_velocity.data();
    const auto last_entry = static_cast<std::uint32_t>(pairs.partner.size()) - 1;
    const auto types = static_cast<std::uint32_t>(n_types);
    auto reach2_of = [&](std::uint32_t ci) {
      const PairCoefficients& c = coefficients[ci];
      return Model::acts_across_gap ? c.reach2 : c.radius_sum * c.radius_sum;
    };
    const double one_reach2 = reach2_of(0);
    int slot = b.size, outs = b.out.size;
    std::uint64_t within_here = 0;
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t i = centre_of[k], j = partner[k];
      if (ask_ahead) {
        // the reach test's own load, a partner's position, kPositionAhead
        // entries on (the last entry's for the last ones)
        __builtin_prefetch(position + partner[std::min(k + kPositionAhead, last_entry)]);
        if constexpr (kBranchFree) prefetch_pair(j, k, velocity, spin, history);
      }
      const Vec3 d = position[j] - position[i];
      const double dist2 = d.squaredNorm();
      const std::uint32_t ci = kOneType ? 0 : type[i] * types + type[j];
      const bool within = dist2 < (kOneType ? one_reach2 : reach2_of(ci));
      if constexpr (kBranchFree) {
        // Without a branch on the reach: the slot is written either way and
        // counted only within reach, and an entry is listed either way and
        // counted only out of reach (its history to be cleared). When a
        // third or more of the entries are out of reach, in no order a
        // predictor could learn, its misses cost more than the stores this
        // writes for nothing.
        put_reach<kOneType>(b, slot, i, j, ci, k, d, dist2);
        // one comparison for both counts (a count of !within would be a
        // second, as it must also hold for a NaN)
        const int in = within ? 1 : 0;
        slot += in;
        if constexpr (Model::keeps_history) {
          b.out.entry[outs] = k;
          outs += 1 - in;
        } else {
          within_here += static_cast<std::uint64_t>(in);
        }
        // either is full (both counts are below 2 kBlock, a power of two)
        static_assert((kBlock & (kBlock - 1)) == 0);
        if ((slot | outs) >= kBlock) {
          b.size = slot;
          b.out.size = outs;
          if (slot >= kBlock) flush_pairs();
          if constexpr (Model::keeps_history)
            if (outs >= kBlock) b.out.clear_histories(history);
          slot = b.size;
          outs = b.out.size;
        }
      } else {
        if (!within) {
          if constexpr (Model::keeps_history) clear_history(history[k]);
          continue;
        }
        ++within_here;
        if (ask_ahead) prefetch_pair(j, k, velocity, spin, history);
        put_reach<kOneType>(b, slot, i, j, ci, k, d, dist2);
        if (++slot >= kBlock) {
          b.size = slot;
          flush_pairs();
          slot = b.size;
        }
      }
    }
    b.size = slot;
    b.out.size = outs;
    within_count += within_here;
  }

  // the centre's wall entries => its wall contacts in the wall block (a wall
  // is a partner of infinite mass and radius); a miss has its history
  // cleared, and, where the part allows, the room to move before the next
  // query
  SCREWDEM_HOT void wall_contacts(const Centre centre) {
    WallList& walls = state.walls;
    const PairCoefficients* const coefficients = table;
    ContactBlock& b = wall_block;
    const std::uint32_t first_row = wall_base;
    const std::size_t bodies = n_bodies;
    const bool skip_free = free_travel;
    const double ri = state.particles.radius[centre.i];
    for (std::uint32_t k = walls.offset[centre.i]; k < walls.offset[centre.i + 1]; ++k) {
      const WallPart& wp = scene.wall_parts[walls.part[k]];
      const Body& body = scene.bodies[wp.body];
      const BodyPose& pose = state.poses[wp.body];
      const auto ci = static_cast<std::uint32_t>(first_row + centre.type * bodies + wp.body);
      const PairCoefficients& c = coefficients[ci];
      double reach = ri;
      if constexpr (Model::acts_across_gap) reach += c.gap;
      Vec3* h = Model::keeps_history ? &walls.history[k] : nullptr;
      const Shape& part = *body.parts[wp.part];
      WallSample s;
      bool touching = false;
      if (skip_free && wp.free_travel) {
        // skip the query while the particle has not moved (in the body's
        // frame) as far as its last miss said it could: it still misses,
        // and its history was cleared then
        const Vec3 q = to_body_frame(body, pose, centre.x);
        double& room = walls.free_travel[k];
        if (room > 0 && (q - walls.anchor[k]).squaredNorm() < room * room) continue;
        double travel = 0;
        touching = query_wall_or_free_travel(body, pose, part, centre.x, q, reach, s, travel) &&
                   s.distance < reach;
        room = touching ? 0.0 : travel;
        if (!touching) walls.anchor[k] = q;
      } else {
        touching = query_wall(body, pose, part, centre.x, reach, s) && s.distance < reach;
      }
      if (!touching) {
        if constexpr (Model::keeps_history) clear_history(*h);
        continue;
      }
      const Vec3 normal = -s.normal;
      const Vec3 v = centre.v - s.velocity + (ri * centre.w).cross(normal);
      const int slot = b.size;
      put_wall<Model::keeps_history>(b, centre.i, ci, h, normal, ri - s.distance, ri, 0.0, v,
                                     Vec3(centre.w - pose.angular_velocity));
      b.body[slot] = wp.body;
      b.px[slot] = s.point.x();
      b.py[slot] = s.point.y();
      b.pz[slot] = s.point.z();
      if (b.size >= kBlock) flush_walls();
    }
  }
};

// the earlier threads' spills onto thread t's particles lo..hi => added to
// their forces and torques, in thread order (the earlier loops have ended)
void add_earlier_spills(ForceWorkspace& ws, Particles& p, int t, std::size_t lo, std::size_t hi) {
  for (int u = 0; u < t; ++u) {
    const std::size_t spill_lo = ws.ranges.hi(u);
    const std::size_t from = std::max(lo, spill_lo), to = std::min(hi, ws.spill_end[u]);
    const Vec3* spill_force = ws.scratch[static_cast<std::size_t>(u)]->spill_force.data();
    const Vec3* spill_torque = ws.scratch[static_cast<std::size_t>(u)]->spill_torque.data();
    for (std::size_t i = from; i < to; ++i) {
      p.force[i] += spill_force[i - spill_lo];
      p.torque[i] += spill_torque[i - spill_lo];
    }
  }
}

// thread t's contact loop ended => its end call on its particles, each once
// their forces are complete; false if a call was. No barrier: this thread's
// spills are complete and it reads no other thread's particles from here
// on; the particles that no earlier thread reads as partners are kicked at
// once, the others once those threads' loops have ended (their spills are
// in then). `waited`: the seconds spent waiting on them, if timed.
bool end_thread_stage(ForceWorkspace& ws, Particles& p, int t, int nt, std::uint64_t stage,
                      const ForceStageEnd& end, bool timed, double& waited) {
  const std::size_t lo = ws.ranges.lo(t), hi = ws.ranges.hi(t);
  if (nt == 1) return end ? end(lo, hi) : true;
  ws.loop_end[static_cast<std::size_t>(t)].stage.store(stage, std::memory_order_release);
  std::size_t read_by_earlier = lo;
  for (int u = 0; u < t; ++u) read_by_earlier = std::max(read_by_earlier, ws.spill_end[u]);
  const std::size_t shared_end = std::min(hi, read_by_earlier);
  bool ended = end ? end(shared_end, hi) : true;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point wait_start = timed ? Clock::now() : Clock::time_point{};
  for (int u = 0; u < t; ++u)
    wait_for_loop_end(ws.loop_end[static_cast<std::size_t>(u)].stage, stage);
  if (timed) waited = std::chrono::duration<double>(Clock::now() - wait_start).count();
  add_earlier_spills(ws, p, t, lo, hi);
  // complete now: no later thread spills backwards
  if (end) ended = end(lo, shared_end) && ended;
  return ended;
}

// thread t's share of the stage => its particles' forces, its spills and
// body loads, its end call; with `timed`, its time without its waits
template <class Fx>
bool thread_stage(const Scene& scene, State& state, ForceWorkspace& ws, int t, int nt,
                  std::uint64_t stage, bool timed, const ForceStageEnd& end) {
  const ForceSink sink = open_sink(scene, state, ws, t);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point loop_start = timed ? Clock::now() : Clock::time_point{};
  ThreadScratch& scratch = *ws.scratch[static_cast<std::size_t>(t)];
  scratch.pairs_within = 0;
  ContactPass<Fx>{scene, state, sink, scratch.block, scratch.wall_block, ws, scratch.pairs_within}
      .run(ws.ranges.lo(t), ws.ranges.hi(t));
  double waited = 0;  // s, for the earlier threads' loops to end
  const bool ended = end_thread_stage(ws, state.particles, t, nt, stage, end, timed, waited);
  // the whole stage's work, spill sums and kick included, but not the
  // wait: a thread's wait is the others' lateness, not its own slowness
  if (timed)
    ws.stage_time[static_cast<std::size_t>(t)].seconds +=
        std::chrono::duration<double>(Clock::now() - loop_start).count() - waited;
  return ended;
}

// every thread's body loads => State::body_force and body_torque, summed in thread order
void sum_body_loads(const Scene& scene, State& state, const ForceWorkspace& ws) {
  const std::size_t n_bodies = scene.bodies.size();
  state.body_force.assign(n_bodies, Vec3::Zero());
  state.body_torque.assign(n_bodies, Vec3::Zero());
  for (const auto& scratch : ws.scratch) {
    const Vec3* body_force = scratch->body_force.data();
    const Vec3* body_torque = scratch->body_torque.data();
    for (std::size_t b = 0; b < n_bodies; ++b) {
      state.body_force[b] += body_force[b];
      state.body_torque[b] += body_torque[b];
    }
  }
}

// The stage, a list of the stages above: prepare, each thread's share in
// one parallel region, the body loads.
template <class Fx>
bool contact_forces(const Scene& scene, State& state, ForceWorkspace& ws, int threads,
                    const ForceStageEnd& end) {
  const int nt = std::max(1, threads);
  // measured balance: each thread times its part of the stage (one thread
  // has nothing to balance)
  const bool timed = scene.thread_balance == Scene::ThreadBalance::measured && nt > 1;
  const std::uint64_t stage = prepare_stage(scene, state, ws, nt, timed);
  bool all_ended = true;
  int team = nt;
#pragma omp parallel num_threads(nt) reduction(&& : all_ended)
  {
    const int t = omp_get_thread_num();
    // every range needs its thread (OMP_DYNAMIC or a thread limit could give fewer)
    if (t == 0) team = omp_get_num_threads();
    all_ended = thread_stage<Fx>(scene, state, ws, t, nt, stage, timed, end);
  }
  if (team != nt)
    throw Error("forces: OpenMP gave " + std::to_string(team) + " threads of the " +
                std::to_string(nt) + " asked for (unset OMP_DYNAMIC and OMP_THREAD_LIMIT)");
  sum_body_loads(scene, state, ws);
  std::uint64_t within = 0;
  for (const auto& scratch : ws.scratch) within += scratch->pairs_within;
  ws.within_fraction =
      state.pairs.partner.empty()
          ? 1.0
          : static_cast<double>(within) / static_cast<double>(state.pairs.partner.size());
  return all_ended;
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
