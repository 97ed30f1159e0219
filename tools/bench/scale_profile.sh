#!/usr/bin/env bash
# What one particle-step of the turning feeder costs on a bed of
# `screwdem bench scale`, by part of the step, in a unit the machine's load
# cannot move: callgrind's instructions and simulated cache misses (D1: the
# first-level data cache; LL: the last level, a miss there goes to memory,
# 64 bytes a line) per particle-step, collected only inside
# Simulation::step(), on one thread. Parts (tools/bench/callgrind_parts.py:
# each function's own instructions, inlined code included, counted once):
# the gather (the force stage's loop over the list entries, the reach
# pass, with the pair geometry pass inlined into it, and its bookkeeping),
# the fill (fill_pairs: the motion, coefficients and history of the pairs
# within reach), the laws (compute_block), the scatter (scatter_pairs and
# scatter_walls), the walls (the queries and the level-set and analytic
# samples), the neighbours (rebuilds), the integrator (both halves of the
# kick and the drift), other (what no part claims: libc's memset and
# memcpy, for example) and serial: what runs outside the parallel regions
# (on P threads it does not split).
#   tools/bench/scale_profile.sh [--size 50k] [--steps 100] [--cohesion 17|0] [--no-cache-sim]
#                                [--binary BIN] [--beds build/bench-beds]
# The binary defaults to build/callgrind/bin/screwdem, built here for
# x86-64-v3 as tools/bench/instruction_counts.sh builds it. Beds are made by
# `screwdem bench scale` (the release build) when absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
size=50k steps=100 cohesion=17 cache_sim=yes binary="" beds=$root/build/bench-beds
while [[ $# -gt 0 ]]; do
  case $1 in
    --size) size=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --cohesion) cohesion=$2; shift 2 ;;
    --no-cache-sim) cache_sim=no; shift ;;
    --binary) binary=$2; shift 2 ;;
    --beds) beds=$2; shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) echo "scale_profile: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
if [[ -z $binary ]]; then
  binary=$root/build/callgrind/bin/screwdem
  cmake -S "$root" -B "$root/build/callgrind" -DCMAKE_BUILD_TYPE=Release -DSCREWDEM_NATIVE=OFF \
    -DCMAKE_CXX_FLAGS=-march=x86-64-v3 -DSCREWDEM_BUILD_TESTS=OFF >/dev/null
  nice -n 10 cmake --build "$root/build/callgrind" -j2 --target screwdem_cli >/dev/null
fi
if [[ ! -f $beds/$size.h5 ]]; then
  nice "$root/build/release/bin/screwdem" bench scale --sizes "$size" --beds "$beds" --steps 1 \
    --repeats 1 --threads 1 --cases cohesive --scenes "$root/data/scenes" >/dev/null
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cohesion_args=(--cohesion "$cohesion" --cases cohesive)
[[ $cohesion == 0 ]] && cohesion_args=(--cases dry)  # the bed stays the cohesive scene's
sim=()
# the caches of the project's VM (lscpu: AMD EPYC, 48 kB L1d, 1 MB L2 a core,
# 32 MB L3): callgrind simulates two levels, D1 and LL (given as the L3)
[[ $cache_sim == yes ]] && sim=(--cache-sim=yes --D1=49152,12,64 --LL=33554432,16,64)
cd "$root"
nice valgrind --tool=callgrind "${sim[@]}" --toggle-collect='screwdem::Simulation::step()' \
  --callgrind-out-file="$work/cg" "$binary" bench scale --sizes "$size" --beds "$beds" \
  --steps "$steps" --repeats 1 --threads 1 "${cohesion_args[@]}" --plot "$work/plot.png" \
  --scenes "$root/data/scenes" > "$work/bench.txt" 2> "$work/valgrind.txt"
particles=$(awk -F'|' -v s="$size" '$2 ~ "^ *" s " *$" { gsub(/ /, "", $3); print $3; exit }' "$work/bench.txt")
cases=1
PYTHONPATH="$root/tools/bench" python3 - "$work/cg" "$particles" "$steps" "$cases" "$size" "$cohesion" <<'EOF'
import sys
from callgrind_parts import parts, self_costs
path, n, steps, cases, size, k = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5], sys.argv[6]
events, costs, called = self_costs(path)
sums = parts(costs, len(events))
total = [sum(row[e] for row in costs.values()) for e in range(len(events))]  # the steps
# inside the parallel regions: the outlined ._omp_fn. bodies and what they call
region = [0] * len(events)
for fn, row in costs.items():
    if "._omp_fn." in fn:
        region = [r + a + b for r, a, b in zip(region, row, called[fn])]
sums["step"] = total
sums["serial"] = [t - r for t, r in zip(total, region)]
ps = n * (steps + 20) * cases
def ev(name, *keys):
    return sum(sums[name][events.index(key)] for key in keys if key in events) / ps
rows = ["step", "gather", "fill", "laws", "scatter", "walls", "neighbours", "integrate", "other",
        "serial"]
cache = "D1mr" in events
print(f"bed {size}, {n} particles, cohesion {k}, 1 thread, {steps} + 20 steps; per particle-step:")
print("| part | instructions |" + (" D1 misses | LL misses | LL bytes |" if cache else ""))
print("| --- | --- |" + (" --- | --- | --- |" if cache else ""))
for name in rows:
    line = f"| {name} | {ev(name, 'Ir'):.0f} |"
    if cache:
        d1 = ev(name, "D1mr", "D1mw")
        ll = ev(name, "DLmr", "DLmw")
        line += f" {d1:.2f} | {ll:.3f} | {64 * ll:.1f} |"
    print(line)
EOF
grep -A30 '^| bed' "$work/bench.txt" | sed -n '1,3p;/^| '"$size"' /p' | head -4
