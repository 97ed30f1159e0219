// Which particles each thread takes in the per-particle stages.
#pragma once

#include <cstddef>
#include <vector>

namespace screwdem {

/// Contiguous ranges of particle slots, one per thread: thread t takes
/// begin[t] .. begin[t+1]. The force stage sets them from the contact lists
/// (ranges of equal work) and the integrator uses the same ones, so that a
/// particle's data stays with the core that last wrote it (a cache line
/// moved between the cores of the project's VM costs about 250 ns:
/// docs/design.md). The neighbour build uses even ranges as chunks.
struct ThreadRanges {
  std::vector<std::size_t> begin;  ///< size threads + 1; begin.back() = particles
  int threads() const { return begin.empty() ? 0 : static_cast<int>(begin.size()) - 1; }
  /// True if these ranges cover n particles with nt threads.
  bool fit(std::size_t n, int nt) const {
    return threads() == nt && begin.back() == n && begin[0] == 0;
  }
  std::size_t lo(int t) const { return begin[static_cast<std::size_t>(t)]; }
  std::size_t hi(int t) const { return begin[static_cast<std::size_t>(t) + 1]; }
};

/// n particles in nt ranges of equal size.
inline ThreadRanges even_ranges(std::size_t n, int nt) {
  ThreadRanges r;
  r.begin.resize(static_cast<std::size_t>(nt) + 1);
  for (int t = 0; t <= nt; ++t)
    r.begin[static_cast<std::size_t>(t)] =
        n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
  return r;
}

}  // namespace screwdem
