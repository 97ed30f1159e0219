// Chunks of particle slots for the per-particle passes of a rebuild, handed
// out so that each core mostly builds the data it will use next.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/error.h"
#include "dem/thread_ranges.h"

namespace screwdem {

/// The owners' ranges (those of the force stage) cut into chunks. Thread t
/// takes its own range's chunks from the front and then, when they are
/// done, the other ranges' chunks from the back. A core so writes the lists
/// and particles that it reads in the steps after the rebuild (a cache line
/// moved between cores costs far more than one read from the core's own
/// cache: docs/design.md), and a thread held up by the host is helped by the
/// others at the end instead of being waited for. Chunks never straddle two
/// ranges; which thread took a chunk does not change what the chunk holds.
class OwnerChunks {
 public:
  /// owners: ranges covering the slots, in order (ThreadRanges::fit);
  /// chunk: slots per chunk (at least 1)
  OwnerChunks(const ThreadRanges& owners, std::size_t chunk)
      : threads_(owners.threads()),
        first_(static_cast<std::size_t>(threads_) + 1, 0),
        cursor_(new Cursor[static_cast<std::size_t>(std::max(threads_, 1))]) {
    chunk = std::max<std::size_t>(chunk, 1);
    bounds_.push_back(threads_ > 0 ? owners.lo(0) : 0);
    for (int t = 0; t < threads_; ++t) {
      for (std::size_t lo = owners.lo(t); lo < owners.hi(t); lo += chunk)
        bounds_.push_back(std::min(lo + chunk, owners.hi(t)));
      first_[static_cast<std::size_t>(t) + 1] = bounds_.size() - 1;
      // both ends of the range's untaken chunks fit in one 64-bit word
      const auto n = static_cast<std::uint64_t>(chunks_of(t));
      if (n > 0xffffffffu) throw Error("owner chunks: more than 2^32 chunks in a range");
      cursor_[static_cast<std::size_t>(t)].front_back.store(n, std::memory_order_relaxed);
    }
  }

  std::size_t count() const { return bounds_.size() - 1; }
  std::size_t lo(std::size_t chunk) const { return bounds_[chunk]; }
  std::size_t hi(std::size_t chunk) const { return bounds_[chunk + 1]; }
  /// The first chunk of range t, and one past its last.
  std::size_t first(int t) const { return first_[static_cast<std::size_t>(t)]; }
  std::size_t end(int t) const { return first_[static_cast<std::size_t>(t) + 1]; }

  /// The next chunk for thread t into `chunk`; false when none is left. A
  /// thread without a range (t at or past the ranges' count) takes nothing.
  bool next(int t, std::size_t& chunk) {
    if (t < 0 || t >= threads_) return false;
    if (take(t, true, chunk)) return true;
    for (int d = 1; d < threads_; ++d)
      if (take((t + d) % threads_, false, chunk)) return true;
    return false;
  }

 private:
  // (front << 32) | back: the range's chunks not yet taken are front .. back
  // - 1, both ends in one word so that owner and helper never take the same
  struct alignas(64) Cursor {
    std::atomic<std::uint64_t> front_back{0};
  };

  std::size_t chunks_of(int t) const { return end(t) - first(t); }

  bool take(int t, bool from_front, std::size_t& chunk) {
    std::atomic<std::uint64_t>& word = cursor_[static_cast<std::size_t>(t)].front_back;
    std::uint64_t now = word.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = now >> 32, back = now & 0xffffffffu;
      if (front >= back) return false;
      const std::uint64_t next =
          from_front ? ((front + 1) << 32) | back : (front << 32) | (back - 1);
      if (word.compare_exchange_weak(now, next, std::memory_order_relaxed)) {
        chunk = first(t) + static_cast<std::size_t>(from_front ? front : back - 1);
        return true;
      }
    }
  }

  int threads_;
  std::vector<std::size_t> bounds_;  // chunk c is bounds_[c] .. bounds_[c + 1]
  std::vector<std::size_t> first_;   // range t's chunks are first_[t] .. first_[t + 1]
  std::unique_ptr<Cursor[]> cursor_;
};

}  // namespace screwdem
