#!/usr/bin/env bash
# The figures of docs/performance.md: the DEM core, the turning feeder, the
# signed-distance queries and what a second thread costs, each a median of
# several timings. Run it on a
# quiet machine (nothing else running); timings on a shared machine are
# only comparable as ratios within one run.
#
#   tools/bench/performance.sh [OUT_DIR]      (default: bench-out)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/release/bin/screwdem"
out=${1:-bench-out}
mkdir -p "$out"
[ -x "$bin" ] || { echo "build first: ./setup.sh build" >&2; exit 1; }
{
  echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(git -C "$root" rev-parse --short HEAD)"
  echo "# $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/machine.txt"
"$bin" bench core --repeats 5 | tee "$out/core.txt"
"$bin" bench feeder --repeats 3 | tee "$out/feeder.txt"
"$bin" bench sdf --cache --repeats 5 | tee "$out/sdf.txt"
OMP_WAIT_POLICY=active "$bin" bench threads --repeats 5 | tee "$out/threads.txt"
OMP_WAIT_POLICY=passive "$bin" bench threads --repeats 5 | tail -n +3 | head -1 | tee -a "$out/threads.txt"
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt"
