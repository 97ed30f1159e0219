// `screwdem bench threads`: what the machine charges a step for running on
// two threads, apart from the step itself: starting an OpenMP parallel
// region, and moving cache lines between the two cores. These set how much
// work a thread needs per step before a second one pays (docs/performance.md).
#include <omp.h>

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <vector>

#include "tools/bench_stats.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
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
      while (turn.load(std::memory_order_acquire) != 2 * k + 1) {
      }
      turn.store(2 * k + 2, std::memory_order_release);
    }
  });
  for (int k = 0; k < trips; ++k) {
    while (turn.load(std::memory_order_acquire) != 2 * k) {
    }
    turn.store(2 * k + 1, std::memory_order_release);
  }
  other.join();
  return seconds_since(t0) / trips * 1e9;
}

// a block one thread writes and the other then reads, as a particle's data
// goes from the thread that integrates it to one that reads it as a
// partner; ns per 64-byte line, both directions included
double handoff_ns_per_line(std::size_t bytes, int rounds) {
  std::vector<double> block(bytes / sizeof(double), 1.0);
  std::atomic<int> turn{0};
  double sum = 0;
  const Clock::time_point t0 = Clock::now();
  std::thread writer([&] {
    for (int k = 0; k < rounds; ++k) {
      while (turn.load(std::memory_order_acquire) != 2 * k) {
      }
      for (double& v : block) v += 1.0;
      turn.store(2 * k + 1, std::memory_order_release);
    }
  });
  for (int k = 0; k < rounds; ++k) {
    while (turn.load(std::memory_order_acquire) != 2 * k + 1) {
    }
    for (double v : block) sum += v;
    turn.store(2 * k + 2, std::memory_order_release);
  }
  writer.join();
  const double lines = static_cast<double>(bytes) / 64.0;
  return sum > 0 ? seconds_since(t0) / rounds / lines * 1e9 : 0.0;
}

// the same block written and read by one thread: what the hand-off costs
// without crossing, ns per line
double same_core_ns_per_line(std::size_t bytes, int rounds) {
  std::vector<double> block(bytes / sizeof(double), 1.0);
  double sum = 0;
  const Clock::time_point t0 = Clock::now();
  for (int k = 0; k < rounds; ++k) {
    for (double& v : block) v += 1.0;
    asm volatile("" ::: "memory");
    for (double v : block) sum += v;
  }
  const double lines = static_cast<double>(bytes) / 64.0;
  return sum > 0 ? seconds_since(t0) / rounds / lines * 1e9 : 0.0;
}

struct ThreadsBenchCommand {
  int repeats = 5;
};

void run_threads_bench(const ThreadsBenchCommand& c) {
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
