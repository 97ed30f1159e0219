// `screwdem bench threads`: what the machine charges a step for running on
// two threads, apart from the step itself: starting an OpenMP parallel
// region, and moving cache lines between the two cores. These set how much
// work a thread needs per step before a second one pays (docs/performance.md).
#include <omp.h>

#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "tools/bench_stats.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// wait until `turn` reads `value`; yields now and then, so that two threads
// sharing one CPU still get through (slowly) instead of spinning a time slice each
void wait_for(const std::atomic<int>& turn, int value) {
  for (int spins = 0; turn.load(std::memory_order_acquire) != value; ++spins)
    if (spins % 4096 == 4095) std::this_thread::yield();
}

// an empty parallel region with two threads, us (under the OMP_WAIT_POLICY
// of the environment: spinning waits start it fast, sleeping ones wake a thread)
double empty_region_us(int regions) {
  const Clock::time_point t0 = Clock::now();
  for (int k = 0; k < regions; ++k) {
#pragma omp parallel num_threads(2)
    {
      asm volatile("" ::: "memory");
    }
  }
  return seconds_since(t0) / regions * 1e6;
}

// one cache line handed back and forth between two threads, ns a round trip
double line_round_trip_ns(int trips) {
  alignas(64) std::atomic<int> turn{0};
  const Clock::time_point t0 = Clock::now();
  std::thread other([&] {
    for (int k = 0; k < trips; ++k) {
      wait_for(turn, 2 * k + 1);
      turn.store(2 * k + 2, std::memory_order_release);
    }
  });
  for (int k = 0; k < trips; ++k) {
    wait_for(turn, 2 * k);
    turn.store(2 * k + 1, std::memory_order_release);
  }
  other.join();
  return seconds_since(t0) / trips * 1e9;
}

// a block one thread writes and the other then reads, as a particle's data
// goes from the thread that integrates it to one that reads it as a
// partner; ns per 64-byte line for one write pass and one read pass.
// Integer adds, four chains: the passes wait on the memory, not on adds.
using Word = std::uint64_t;
Word read_block(const std::vector<Word>& block) {
  Word a = 0, b = 0, c = 0, d = 0;
  for (std::size_t i = 0; i + 3 < block.size(); i += 4) {
    a += block[i];
    b += block[i + 1];
    c += block[i + 2];
    d += block[i + 3];
  }
  return a + b + c + d;
}

double handoff_ns_per_line(std::size_t bytes, int rounds) {
  std::vector<Word> block(bytes / sizeof(Word), 1);
  std::atomic<int> turn{0};
  Word sum = 0;
  const Clock::time_point t0 = Clock::now();
  std::thread writer([&] {
    for (int k = 0; k < rounds; ++k) {
      wait_for(turn, 2 * k);
      for (Word& v : block) v += 1;
      turn.store(2 * k + 1, std::memory_order_release);
    }
  });
  for (int k = 0; k < rounds; ++k) {
    wait_for(turn, 2 * k + 1);
    sum += read_block(block);
    turn.store(2 * k + 2, std::memory_order_release);
  }
  writer.join();
  const double lines = static_cast<double>(bytes) / 64.0;
  return sum > 0 ? seconds_since(t0) / rounds / lines * 1e9 : 0.0;
}

// the same block written and read by one thread: what the hand-off costs
// without crossing, ns per line
double same_core_ns_per_line(std::size_t bytes, int rounds) {
  std::vector<Word> block(bytes / sizeof(Word), 1);
  Word sum = 0;
  const Clock::time_point t0 = Clock::now();
  for (int k = 0; k < rounds; ++k) {
    for (Word& v : block) v += 1;
    asm volatile("" ::: "memory");
    sum += read_block(block);
  }
  const double lines = static_cast<double>(bytes) / 64.0;
  return sum > 0 ? seconds_since(t0) / rounds / lines * 1e9 : 0.0;
}

struct ThreadsBenchCommand {
  int repeats = 5;
};

void run_threads_bench(const ThreadsBenchCommand& c) {
  // two threads on one CPU would measure the scheduler, not the cores
  cpu_set_t cpus;
  if (sched_getaffinity(0, sizeof(cpus), &cpus) == 0 && CPU_COUNT(&cpus) < 2)
    throw Error("bench threads: this process may run on " + std::to_string(CPU_COUNT(&cpus)) +
                " CPU; it needs 2 (check taskset, the cgroup's cpuset, OMP_PLACES)");
  std::vector<double> region, trip, handoff, same;
  // the lines first: once a region has run, OpenMP's threads may go on
  // spinning (OMP_WAIT_POLICY=active) on the core these need
  for (int r = 0; r < c.repeats; ++r) {
    trip.push_back(line_round_trip_ns(200000));
    handoff.push_back(handoff_ns_per_line(96 * 1024, 20000));
    same.push_back(same_core_ns_per_line(96 * 1024, 20000));
  }
  for (int r = 0; r < c.repeats; ++r) region.push_back(empty_region_us(20000));
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  std::printf("| what two threads cost (median of %d) | |\n| --- | --- |\n", c.repeats);
  std::printf("| an empty parallel region (OMP_WAIT_POLICY=%s) | %.2f us |\n",
              policy ? policy : "unset", median(region));
  std::printf("| one cache line, there and back between two threads | %.0f ns |\n", median(trip));
  std::printf("| a 96 kB block written by one thread, read by the other | %.1f ns per line |\n",
              median(handoff));
  std::printf("| the same block written and read by one thread | %.1f ns per line |\n", median(same));
}

}  // namespace

void add_bench_threads_command(CLI::App& bench) {
  auto c = std::make_shared<ThreadsBenchCommand>();
  auto* cmd = bench.add_subcommand(
      "threads", "What two threads cost: a parallel region's start, cache lines between cores");
  cmd->add_option("--repeats", c->repeats, "Timings of each (the median is printed)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([c]() { run_threads_bench(*c); });
}

}  // namespace screwdem::cli
