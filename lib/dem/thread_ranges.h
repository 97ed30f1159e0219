// Which particles each thread takes in the per-particle stages.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace screwdem {

/// Contiguous ranges of particle slots, one per thread: thread t takes
/// begin[t] .. begin[t+1]. The force stage sets them from the contact lists
/// (ranges of equal work) and the integrator uses the same ones, so that a
/// particle's data stays with the core that last wrote it (a cache line
/// moved between cores costs far more than one read from the core's own
/// cache: docs/design.md). The neighbour build uses even ranges as chunks.
struct ThreadRanges {
  std::vector<std::size_t> begin;  ///< size threads + 1; begin.back() = particles
  int threads() const { return begin.empty() ? 0 : static_cast<int>(begin.size()) - 1; }
  /// True if these ranges cover n particles with nt threads, in order.
  bool fit(std::size_t n, int nt) const {
    if (nt < 1 || threads() != nt || begin[0] != 0 || begin.back() != n) return false;
    return std::is_sorted(begin.begin(), begin.end());
  }
  std::size_t lo(int t) const { return begin[static_cast<std::size_t>(t)]; }
  std::size_t hi(int t) const { return begin[static_cast<std::size_t>(t) + 1]; }
};

/// Each thread's share of the work for the next ranges ([scene]
/// thread_balance = "measured"), from the shares it had, the work its range
/// held (any unit) and the seconds its loop took over it: a thread that got
/// through more work a second gets more. Half the old share and half the
/// measured one, since one interval between rebuilds is short and noisy, and
/// none below a tenth of an equal share (before the shares are normalised
/// to a sum of 1); the old shares where a time or a work is missing.
inline std::vector<double> shares_from_speeds(const std::vector<double>& share,
                                              const std::vector<double>& work,
                                              const std::vector<double>& seconds) {
  const std::size_t nt = share.size();
  if (work.size() != nt || seconds.size() != nt) return share;
  std::vector<double> speed(nt);
  double total = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!(seconds[t] > 0) || !(work[t] > 0)) return share;
    speed[t] = work[t] / seconds[t];
    total += speed[t];
  }
  std::vector<double> next(nt);
  double sum = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    next[t] = std::max(0.5 * share[t] + 0.5 * speed[t] / total, 0.1 / static_cast<double>(nt));
    sum += next[t];
  }
  for (double& s : next) s /= sum;
  return next;
}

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
