#!/usr/bin/env bash
# Two screwdem binaries' rates on the beds of `screwdem bench scale`,
# interleaved: for each round, each bed, cohesion and thread count, OLD
# runs and then NEW, one timing each; the table gives each one's median
# over the rounds, their ratio, and the median of the rounds' own ratios
# (paired). On a shared machine only such a ratio,
# taken within one run, says which is faster (docs/performance.md, "How to
# measure"); the medians themselves move with the machine's load.
# --pinned (one thread only): OLD and NEW run at the same time, each pinned
# to one of cores 0 and 1, and swap cores every other round, so that both
# see the same moments of a host whose speed drifts (this VM's did by a
# third within an hour); both then share the last-level cache.
# --old-tree DIR: OLD reads its scenes from the checkout DIR of its own
# commit (an old binary may not know today's keys) and its beds from
# DIR/build/bench-beds-old (copied from --beds when absent; OLD makes them
# again if its scene differs). Each round then turns the order (OLD first
# in odd rounds, NEW first in even ones).
#
#   tools/bench/ab_scale.sh OLD NEW [--sizes "16k 50k 100k"] [--threads "1 2"]
#                           [--cases "cohesive dry"] [--rounds 3] [--steps 300]
#                           [--beds build/bench-beds] [--pinned] [--old-tree DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
[[ $# -ge 2 ]] || { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 2; }
old=$(realpath "$1") new=$(realpath "$2"); shift 2
sizes="16k 50k 100k" threads="1 2" cases="cohesive dry" rounds=3 steps=300 beds=$root/build/bench-beds
pinned=no old_tree=""
while [[ $# -gt 0 ]]; do
  case $1 in
    --sizes) sizes=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --beds) beds=$2; shift 2 ;;
    --pinned) pinned=yes threads=1; shift ;;
    --old-tree) old_tree=$(realpath "$2"); shift 2 ;;
    *) echo "ab_scale: unknown option $1" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
old_scenes=$root/data/scenes old_beds=$beds
if [[ -n $old_tree ]]; then
  old_scenes=$old_tree/data/scenes old_beds=$old_tree/build/bench-beds-old
  mkdir -p "$old_beds"
  for size in $sizes; do
    [[ -f $old_beds/$size.h5 || ! -f $beds/$size.h5 ]] || cp "$beds/$size.h5" "$old_beds/"
  done
fi
rate() {  # [taskset -c CORE] binary size threads case => M particle-steps/s of one timing
  local pin=()
  [[ $1 == taskset ]] && { pin=(taskset -c "$3"); shift 3; }
  local scenes=$root/data/scenes bed_dir=$beds dir=$root
  [[ $1 == "$old" && -n $old_tree ]] && { scenes=$old_scenes bed_dir=$old_beds dir=$old_tree; }
  (cd "$dir" && OMP_WAIT_POLICY=active "${pin[@]}" "$1" bench scale --sizes "$2" --threads "$3" --cases "$4" \
    --steps "$steps" --repeats 1 --beds "$bed_dir" --scenes "$scenes" --plot "$(mktemp -p "$work" XXXX.png)" |
    awk -F'|' -v s="$2" '$2 ~ "^ *" s " *$" { gsub(/ /, "", $6); print $6; exit }')
}
for ((r = 1; r <= rounds; ++r)); do
  for size in $sizes; do
    for t in $threads; do
      for c in $cases; do
        if [[ $pinned == yes ]]; then
          a=$((r % 2)) b=$(((r + 1) % 2))
          rate taskset -c $a "$old" "$size" 1 "$c" > "$work/a" &
          rate taskset -c $b "$new" "$size" 1 "$c" > "$work/b" &
          wait
          echo "$size $c 1 old $(cat "$work/a")" >> "$work/rates"
          echo "$size $c 1 new $(cat "$work/b")" >> "$work/rates"
        elif [[ -n $old_tree && $((r % 2)) == 0 ]]; then
          n=$(rate "$new" "$size" "$t" "$c")
          echo "$size $c $t old $(rate "$old" "$size" "$t" "$c")" >> "$work/rates"
          echo "$size $c $t new $n" >> "$work/rates"
        else
          echo "$size $c $t old $(rate "$old" "$size" "$t" "$c")" >> "$work/rates"
          echo "$size $c $t new $(rate "$new" "$size" "$t" "$c")" >> "$work/rates"
        fi
      done
    done
  done
  echo "ab_scale: round $r of $rounds done" >&2
done
echo "OLD $old"
echo "NEW $new"
echo "$rounds rounds, $steps steps a timing, $(date -u +%Y-%m-%dT%H:%MZ), load average $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$work/rates" <<'PY'
import statistics, sys
rates = {}
for line in open(sys.argv[1]):
    size, case, threads, which, value = line.split()
    rates.setdefault((size, case, int(threads)), {}).setdefault(which, []).append(float(value))
# "paired": the median of each round's new / old, the two timed next to
# each other, which a drift of the host between rounds moves less than the
# ratio of the medians
print("| bed | cohesion | threads | old M p-steps/s | new M p-steps/s | new / old | paired | rounds (old; new) |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for (size, case, threads), r in rates.items():
    o, n = statistics.median(r["old"]), statistics.median(r["new"])
    paired = statistics.median(b / a for a, b in zip(r["old"], r["new"]))
    cases = " ".join(f"{v:.2f}" for v in r["old"]) + "; " + " ".join(f"{v:.2f}" for v in r["new"])
    print(f"| {size} | {case} | {threads} | {o:.2f} | {n:.2f} | {n / o:.3f} | {paired:.3f} | {cases} |")
PY
