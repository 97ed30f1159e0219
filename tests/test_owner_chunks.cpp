// The rebuild's chunk queue (each chunk once, owners first) and the sort of
// the particles by owner (the same permutation on any ranges).
#include <omp.h>

#include <catch2/catch.hpp>
#include <numeric>
#include <vector>

#include "core/random.h"
#include "dem/owner_chunks.h"
#include "dem/particles.h"

using namespace screwdem;

namespace {

ThreadRanges ranges_of(std::vector<std::size_t> begin) { return ThreadRanges{std::move(begin)}; }

}  // namespace

TEST_CASE("owner chunks cut each range apart, and a lone thread takes its own, then the rest",
          "[neighbours]") {
  // 3 ranges of 10, 0 and 7 slots in chunks of 4
  OwnerChunks chunks(ranges_of({0, 10, 10, 17}), 4);
  REQUIRE(chunks.count() == 5);
  const std::vector<std::size_t> lo{0, 4, 8, 10, 14}, hi{4, 8, 10, 14, 17};
  for (std::size_t c = 0; c < chunks.count(); ++c) {
    CHECK(chunks.lo(c) == lo[c]);
    CHECK(chunks.hi(c) == hi[c]);
  }
  CHECK(chunks.first(1) == chunks.end(1));  // an empty range has no chunk
  // ranges out of order do not fit (update_neighbours then cuts even ones)
  CHECK(ranges_of({0, 10, 10, 17}).fit(17, 3));
  CHECK_FALSE(ranges_of({0, 12, 10, 17}).fit(17, 3));
  CHECK_FALSE(ranges_of({0, 10, 10, 17}).fit(17, 2));
  CHECK_FALSE(ThreadRanges{}.fit(0, 0));
  // thread 2 alone: its own chunks from the front, then range 0's from the back
  std::vector<std::size_t> taken;
  std::size_t c = 0;
  while (chunks.next(2, c)) taken.push_back(c);
  CHECK(taken == std::vector<std::size_t>{3, 4, 2, 1, 0});
  CHECK_FALSE(chunks.next(0, c));
}

TEST_CASE("owner chunks give every chunk to exactly one of several racing threads",
          "[neighbours]") {
  // uneven ranges, so that the threads run out at different times and help
  const int nt = 4;
  std::vector<std::size_t> begin{0, 3000, 3100, 9000, 9001};
  for (int round = 0; round < 20; ++round) {
    OwnerChunks chunks(ranges_of(begin), 7);
    std::vector<int> times_taken(chunks.count(), 0);
    std::vector<std::vector<std::size_t>> own(nt);
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num();
      std::size_t c = 0;
      while (chunks.next(t, c)) {
#pragma omp atomic
        ++times_taken[c];
        if (c >= chunks.first(t) && c < chunks.end(t))
          own[static_cast<std::size_t>(t)].push_back(c);
      }
    }
    for (int k : times_taken) REQUIRE(k == 1);
    // a thread takes its own range's chunks in order, from the front
    for (int t = 0; t < omp_get_max_threads() && t < nt; ++t)
      for (std::size_t k = 0; k < own[static_cast<std::size_t>(t)].size(); ++k)
        CHECK(own[static_cast<std::size_t>(t)][k] == chunks.first(t) + k);
  }
}

TEST_CASE("sorting the particles by owner gives the same permutation on any ranges",
          "[neighbours]") {
  const std::size_t n = 1001;
  Particles p;
  p.resize(n);
  Random rng(7);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = 1000 + i;
    p.type[i] = static_cast<std::uint32_t>(i % 3);
    p.radius[i] = rng.uniform(1e-3, 2e-3);
    p.mass[i] = rng.uniform(1, 2);
    p.inv_mass[i] = 1 / p.mass[i];
    p.inv_inertia[i] = rng.uniform(1, 2);
    p.position[i] = rng.uniform(Vec3::Zero(), Vec3::Ones());
    p.velocity[i] = rng.uniform(Vec3::Zero(), Vec3::Ones());
    p.angular_velocity[i] = rng.uniform(Vec3::Zero(), Vec3::Ones());
    p.force[i] = rng.uniform(Vec3::Zero(), Vec3::Ones());
    p.torque[i] = rng.uniform(Vec3::Zero(), Vec3::Ones());
    p.position_at_rebuild[i] = rng.uniform(Vec3::Zero(), Vec3::Ones());
  }
  // a shuffle that moves slots across the ranges' boundaries
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  for (std::size_t i = n - 1; i > 0; --i)
    std::swap(order[i], order[static_cast<std::size_t>(rng.uniform(0.0, double(i + 1))) % (i + 1)]);
  for (const ThreadRanges& owners :
       {ranges_of({0, n}), ranges_of({0, 10, n}), ranges_of({0, 500, 500, 900, n}),
        ranges_of({0, 5}) /* does not fit: one range */, ThreadRanges{}}) {
    Particles q = p;
    q.permute(order, owners);
    REQUIRE(q.size() == n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t from = order[k];
      // every field of the table, so that a field added later is checked too
#define SCREWDEM_CHECK_FIELD(type, name, unit, writer, snapshot) CHECK(q.name[k] == p.name[from]);
      SCREWDEM_PARTICLE_FIELDS(SCREWDEM_CHECK_FIELD)
#undef SCREWDEM_CHECK_FIELD
    }
  }
}
