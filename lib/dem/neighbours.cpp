#include "dem/neighbours.h"

#include <omp.h>

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "dem/owner_chunks.h"
#include "dem/thread_ranges.h"

namespace screwdem {
namespace {

// sort (key, value) pairs by key
void sort_carry(std::vector<std::uint64_t>& keys, std::vector<Vec3>& values) {
  std::vector<std::size_t> idx(keys.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<std::uint64_t> k(keys.size());
  std::vector<Vec3> v(keys.size());
  for (std::size_t n = 0; n < idx.size(); ++n) {
    k[n] = keys[idx[n]];
    v[n] = values[idx[n]];
  }
  keys.swap(k);
  values.swap(v);
}

Vec3 find_carry(const std::vector<std::uint64_t>& keys, const std::vector<Vec3>& values,
                std::uint64_t key) {
  const auto it = std::lower_bound(keys.begin(), keys.end(), key);
  if (it == keys.end() || *it != key) return Vec3::Zero();
  return values[static_cast<std::size_t>(it - keys.begin())];
}

// CSR offsets from per-chunk counts (chunks of contiguous slots, in order)
void set_offsets(const std::vector<std::vector<std::uint32_t>>& counts,
                 std::vector<std::uint32_t>& offset, std::size_t n) {
  offset.assign(n + 1, 0);
  std::size_t i = 0;
  for (const auto& c : counts)
    for (std::uint32_t k : c) {
      offset[i + 1] = offset[i] + k;
      ++i;
    }
}

// the history of a against b in lists numbered by old slots, zero if the
// pair was not listed (a half list holds it under the lower slot, as the
// lower slot's history against the higher)
Vec3 old_pair_history(const PairList& old, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  for (std::uint32_t k = old.offset[lo]; k < old.offset[lo + 1]; ++k) {
    if (old.partner[k] != hi) continue;
    const Vec3& h = old.history[k];
    // a zero stays +0 whichever way round, as the id-keyed carry gives it
    if (h.isZero(0.0)) return Vec3::Zero();
    return a < b ? h : Vec3(-h);
  }
  return Vec3::Zero();
}

// the entry of slot a against a wall part in lists numbered by old slots,
// or kNoEntry
constexpr std::uint32_t kNoEntry = ~std::uint32_t{0};
std::uint32_t old_wall_entry(const WallList& old, std::uint32_t a, std::uint32_t part) {
  for (std::uint32_t k = old.offset[a]; k < old.offset[a + 1]; ++k)
    if (old.part[k] == part) return k;
  return kNoEntry;
}

}  // namespace

void detach_contacts(const Scene& scene, State& state) {
  if (state.detached) return;
  const bool friction = scene.effects.tangential_friction;
  HistoryCarry& carry = state.carry;
  carry.clear();
  if (friction) {
    // the id of each slot the lists are numbered by (kGone: removed since)
    constexpr std::uint64_t kGone = ~std::uint64_t{0};
    const auto& p = state.particles;
    const std::size_t n_list = state.pairs.offset.empty() ? 0 : state.pairs.offset.size() - 1;
    std::vector<std::uint64_t> id(n_list, kGone);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::uint32_t s = state.list_slot.empty() ? static_cast<std::uint32_t>(i) : state.list_slot[i];
      if (s != State::kNewSlot) id[s] = p.id[i];
    }
    for (std::size_t i = 0; i < n_list; ++i) {
      if (id[i] == kGone) continue;
      for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k) {
        const Vec3& h = state.pairs.history[k];
        const std::uint64_t j_id = id[state.pairs.partner[k]];
        if (h.isZero(0.0) || j_id == kGone) continue;
        // carried as the lower id's history against the higher id's: after the
        // rebuild the pair may be listed the other way round
        carry.pair_keys.push_back(pair_key(id[i], j_id));
        carry.pair_values.push_back(id[i] < j_id ? h : Vec3(-h));
      }
      for (std::uint32_t k = state.walls.offset[i]; k < state.walls.offset[i + 1]; ++k) {
        const Vec3& h = state.walls.history[k];
        if (h.isZero(0.0)) continue;
        carry.wall_keys.push_back(wall_key(id[i], state.walls.part[k]));
        carry.wall_values.push_back(h);
      }
    }
    sort_carry(carry.pair_keys, carry.pair_values);
    sort_carry(carry.wall_keys, carry.wall_values);
  }
  state.pairs = PairList{};
  state.walls = WallList{};
  state.list_slot.clear();
  state.detached = true;
  state.rebuild_needed = true;
}

namespace {

// list_slot, made explicit where it is empty (lists and particles agreed)
std::vector<std::uint32_t>& list_slots(State& state, std::size_t particles_in_lists) {
  std::vector<std::uint32_t>& slot = state.list_slot;
  if (slot.empty()) {
    slot.resize(particles_in_lists);
    std::iota(slot.begin(), slot.end(), 0u);
  }
  return slot;
}

}  // namespace

void track_removed_particles(State& state, const std::vector<char>& removed) {
  if (state.detached) return;
  std::vector<std::uint32_t>& slot = list_slots(state, removed.size());
  std::size_t kept = 0;
  for (std::size_t k = 0; k < slot.size(); ++k)
    if (!removed[k]) slot[kept++] = slot[k];
  slot.resize(kept);
  // an empty slot list means "the lists index the particles directly", so
  // when the last particle goes (an emptied bin) the lists must say so too:
  // empty lists of zero particles, which a later fill appends to as usual
  if (kept == 0) {
    state.pairs = PairList{};
    state.pairs.offset.assign(1, 0);
    state.walls = WallList{};
    state.walls.offset.assign(1, 0);
    state.rebuild_needed = true;
  }
}

void track_appended_particle(State& state) {
  if (state.detached) return;
  list_slots(state, state.particles.size() - 1).push_back(State::kNewSlot);
}

void tag_wall_parts(const Scene& scene, CellGrid& grid) {
  // a particle of the cell within reach of a part has its centre within its
  // reach of the part's bounds, so the cell's centre is within that reach
  // plus half the cell's diagonal (and a rounding's worth: a particle on a
  // cell face may fall either side)
  const double reach = scene.max_radius + list_margin(scene);
  grid.tag_cells(static_cast<std::uint32_t>(scene.wall_parts.size()),
                 [&](const Aabb& cell, std::uint32_t g) {
                   const double half_diagonal = 0.5 * cell.size().norm();
                   return scene.wall_parts[g].reach.near(cell.centre(),
                                                         (reach + half_diagonal) * (1 + 1e-9));
                 });
}

bool update_neighbours(const Scene& scene, State& state, CellGrid& grid, int threads,
                       const ThreadRanges& owners_hint) {
  const double half_skin = 0.5 * scene.skin;
  if (!state.rebuild_needed && state.max_displacement2 <= half_skin * half_skin) return false;
  const bool friction = scene.effects.tangential_friction;
  // histories come across from the old lists (the usual case) or, for a
  // detached state, from the id-keyed carry
  const bool transfer = friction && !state.detached;
  PairList old_pairs = std::move(state.pairs);
  WallList old_walls = std::move(state.walls);
  // so do the skipped wall queries' free travels ([neighbours]
  // wall_free_travel): a miss's room is a bound on the distance to the part,
  // not on the lists, so it holds across a rebuild; without it the first
  // step after each rebuild queries every wall again (twice a usual step's
  // cost in the turning feeder, docs/performance.md)
  const bool carry_travel = scene.wall_free_travel && !state.detached &&
                            old_walls.free_travel.size() == old_walls.part.size() &&
                            old_walls.anchor.size() == old_walls.part.size();
  state.pairs = PairList{};
  state.walls = WallList{};
  Particles& p = state.particles;
  const std::size_t n = p.size();
  if (!state.detached && (state.list_slot.empty() ? old_pairs.offset.size() != n + 1
                                                  : state.list_slot.size() != n))
    throw Error("neighbours: the contact lists do not match the particles (a particle was "
                "added or removed without track_appended_particle or track_removed_particles)");
  const int nt = std::max(1, threads);
  // each pass below writes a slot's data on the core that owns the slot in
  // the force stage: particles barely move between rebuilds, so a slot's
  // owner before the sort is mostly its owner after (docs/performance.md)
  const ThreadRanges owners = owners_hint.fit(n, nt) ? owners_hint : even_ranges(n, nt);

  // sort particles by cell so that neighbours are near in memory; from_list
  // is each new slot's slot in the old lists
  grid.bin(p.position);
  const std::vector<std::uint32_t>& order = grid.order();
  std::vector<std::uint32_t> from_list;
  if (transfer || carry_travel) {
    from_list.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      from_list[k] = state.list_slot.empty() ? order[k] : state.list_slot[order[k]];
  }
  p.permute(order, owners);
  state.list_slot.clear();
  state.max_displacement2 = 0;

  const double margin = list_margin(scene);
  const auto& start = grid.start();
  const std::size_t n_parts = scene.wall_parts.size();
  // every part, for particles outside the grid's box (binned into an edge
  // cell that need not be near them) and grids without the cells' parts
  std::vector<std::uint32_t> all_parts(n_parts);
  std::iota(all_parts.begin(), all_parts.end(), 0u);
  const Aabb grid_box = grid.box();
  // many more chunks than threads: particles are sorted by cell, so a range
  // of equal force work need not be one of equal search work (the trough
  // and its walls against the open bin above), and a thread that is done
  // helps. Each chunk's lists are its own, put in place in order, so the
  // lists do not depend on who built which
  const std::size_t chunk =
      nt == 1 ? n : std::max<std::size_t>(64, n / (32 * static_cast<std::size_t>(nt)));
  OwnerChunks search_chunks(owners, chunk);
  const std::size_t n_chunks = search_chunks.count();
  std::vector<std::vector<std::uint32_t>> pair_counts(n_chunks), pair_items(n_chunks),
      wall_counts(n_chunks), wall_items(n_chunks);

#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    std::size_t g = 0;
    while (search_chunks.next(t, g)) {
      const std::size_t lo = search_chunks.lo(g), hi = search_chunks.hi(g);
      // built in the thread's own vectors and moved into place at the end:
      // neighbouring chunks' vector headers share cache lines, and a push_back
      // into them from two threads made each thread as slow as both together
      std::vector<std::uint32_t> pc, pi, wc, wi;
      pc.reserve(hi - lo);
      wc.reserve(hi - lo);
      // the forward cells' particles, the same for every particle of a cell
      CellGrid::Run runs[5];
      int n_runs = 0;
      std::uint32_t runs_of = ~std::uint32_t{0};
      for (std::size_t i = lo; i < hi; ++i) {
        const Vec3 xi = p.position[i];
        p.position_at_rebuild[i] = xi;
        const double ri = p.radius[i];
        std::uint32_t found = 0;
        // own cell: partners after i; forward cells: all of them
        auto scan = [&](std::uint32_t from, std::uint32_t to) {
          for (std::uint32_t j = from; j < to; ++j) {
            const double reach = ri + p.radius[j] + margin;
            if ((p.position[j] - xi).squaredNorm() < reach * reach) {
              pi.push_back(j);
              ++found;
            }
          }
        };
        const std::uint32_t c = grid.cell_of_particle()[order[i]];
        if (c != runs_of) {
          n_runs = grid.forward_runs(c, runs);
          runs_of = c;
        }
        scan(static_cast<std::uint32_t>(i) + 1, start[c + 1]);
        for (int r = 0; r < n_runs; ++r) scan(runs[r].from, runs[r].to);
        pc.push_back(found);

        // wall parts within reach, of those the cell can touch
        std::uint32_t walls = 0;
        const double reach = ri + margin;
        const bool by_cell = grid.tagged() && grid_box.contains(xi);
        const std::uint32_t* part = by_cell ? grid.tags_begin(c) : all_parts.data();
        const std::uint32_t* parts_end = by_cell ? grid.tags_end(c) : all_parts.data() + n_parts;
        for (; part != parts_end; ++part) {
          const std::uint32_t gp = *part;
          const WallPart& wp = scene.wall_parts[gp];
          if (!wp.reach.near(xi, reach)) continue;
          if (!wp.reach.rotating) {
            SurfaceSample s;
            const Shape& shape = *scene.bodies[wp.body].parts[wp.part];
            if (!shape.sample(xi, reach, s) || s.distance >= reach) continue;
          }
          wi.push_back(gp);
          ++walls;
        }
        wc.push_back(walls);
      }
      pair_counts[g] = std::move(pc);
      pair_items[g] = std::move(pi);
      wall_counts[g] = std::move(wc);
      wall_items[g] = std::move(wi);
    }
  }

  // the lists in place, and what they bring across from the old lists:
  // histories through the slot map (the usual case) and the wall entries'
  // free travel. Histories are written for every entry there, so they are
  // not zeroed first (Eigen leaves a new Vec3 unset)
  PairList& pairs = state.pairs;
  WallList& walls = state.walls;
  set_offsets(pair_counts, pairs.offset, n);
  set_offsets(wall_counts, walls.offset, n);
  pairs.partner.resize(pairs.offset[n]);
  walls.part.resize(walls.offset[n]);
  if (transfer) {
    pairs.history.resize(pairs.partner.size());
    walls.history.resize(walls.part.size());
  } else if (friction) {
    pairs.history.assign(pairs.partner.size(), Vec3::Zero());
    walls.history.assign(walls.part.size(), Vec3::Zero());
  }
  if (carry_travel) {
    walls.free_travel.resize(walls.part.size());
    walls.anchor.resize(walls.part.size());
  }
  constexpr std::uint32_t kNew = State::kNewSlot;
  OwnerChunks place_chunks(owners, chunk);
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    std::size_t g = 0;
    while (place_chunks.next(t, g)) {
      const std::size_t lo = place_chunks.lo(g), hi = place_chunks.hi(g);
      std::copy(pair_items[g].begin(), pair_items[g].end(),
                pairs.partner.begin() + pairs.offset[lo]);
      std::copy(wall_items[g].begin(), wall_items[g].end(), walls.part.begin() + walls.offset[lo]);
      if (!transfer && !carry_travel) continue;
      for (std::size_t i = lo; i < hi; ++i) {
        const std::uint32_t a = from_list[i];
        if (transfer)
          for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
            const std::uint32_t b = a == kNew ? kNew : from_list[pairs.partner[k]];
            pairs.history[k] = b == kNew ? Vec3::Zero() : old_pair_history(old_pairs, a, b);
          }
        // each wall entry found once in the old lists, for its history and its free travel
        for (std::uint32_t k = walls.offset[i]; k < walls.offset[i + 1]; ++k) {
          const std::uint32_t e =
              a == kNew ? kNoEntry : old_wall_entry(old_walls, a, walls.part[k]);
          if (transfer)
            walls.history[k] = e == kNoEntry || old_walls.history[e].isZero(0.0)
                                   ? Vec3::Zero()
                                   : old_walls.history[e];
          if (carry_travel) {
            walls.free_travel[k] = e == kNoEntry ? 0.0 : old_walls.free_travel[e];
            walls.anchor[k] = e == kNoEntry ? Vec3::Zero() : old_walls.anchor[e];
          }
        }
      }
    }
  }
  // a detached state: from the id-keyed carry
  const HistoryCarry& carry = state.carry;
  if (friction && !transfer && !carry.empty()) {
    const auto& id = p.id;
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = pairs.offset[i]; k < pairs.offset[i + 1]; ++k) {
        const std::uint64_t j_id = id[pairs.partner[k]];
        const Vec3 h = find_carry(carry.pair_keys, carry.pair_values, pair_key(id[i], j_id));
        pairs.history[k] = id[i] < j_id ? h : Vec3(-h);
      }
      for (std::uint32_t k = walls.offset[i]; k < walls.offset[i + 1]; ++k)
        walls.history[k] =
            find_carry(carry.wall_keys, carry.wall_values, wall_key(id[i], walls.part[k]));
    }
  }
  state.carry.clear();
  state.detached = false;
  state.rebuild_needed = false;
  ++state.rebuilds;
  return true;
}

PairList brute_force_pairs(const Scene& scene, const State& state) {
  const Particles& p = state.particles;
  const std::size_t n = p.size();
  const double margin = list_margin(scene);
  PairList list;
  list.offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = p.radius[i] + p.radius[j] + margin;
      if ((p.position[j] - p.position[i]).squaredNorm() < reach * reach)
        list.partner.push_back(static_cast<std::uint32_t>(j));
    }
    list.offset[i + 1] = static_cast<std::uint32_t>(list.partner.size());
  }
  return list;
}

}  // namespace screwdem
