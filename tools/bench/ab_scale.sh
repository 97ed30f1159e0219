#!/usr/bin/env bash
# Two screwdem binaries' rates on the beds of `screwdem bench scale`,
# interleaved: for each round, each bed, cohesion and thread count, OLD
# and NEW run one timing each, OLD first in odd rounds and NEW first in
# even ones; the table gives each one's median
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
# again if its scene differs).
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
# each build's binary, the checkout it runs in (its scenes) and its beds
declare -A binary=([old]=$old [new]=$new) tree=([old]=$root [new]=$root) bed_dir=([old]=$beds [new]=$beds)
if [[ -n $old_tree ]]; then
  tree[old]=$old_tree bed_dir[old]=$old_tree/build/bench-beds-old
  mkdir -p "${bed_dir[old]}"
  for size in $sizes; do
    [[ -f ${bed_dir[old]}/$size.h5 || ! -f $beds/$size.h5 ]] || cp "$beds/$size.h5" "${bed_dir[old]}/"
  done
fi
rate() {  # old|new [taskset -c CORE] size threads case => M particle-steps/s of one timing
  local who=$1 pin=()
  shift
  [[ $1 == taskset ]] && { pin=(taskset -c "$3"); shift 3; }
  (cd "${tree[$who]}" && OMP_WAIT_POLICY=active "${pin[@]}" "${binary[$who]}" bench scale --sizes "$1" \
    --threads "$2" --cases "$3" --steps "$steps" --repeats 1 --beds "${bed_dir[$who]}" \
    --scenes "${tree[$who]}/data/scenes" --plot "$(mktemp -p "$work" XXXX.png)" |
    awk -F'|' -v s="$1" '$2 ~ "^ *" s " *$" { gsub(/ /, "", $6); print $6; exit }')
}
for ((r = 1; r <= rounds; ++r)); do
  for size in $sizes; do
    for t in $threads; do
      for c in $cases; do
        if [[ $pinned == yes ]]; then
          a=$((r % 2)) b=$(((r + 1) % 2))
          rate old taskset -c $a "$size" 1 "$c" > "$work/a" &
          rate new taskset -c $b "$size" 1 "$c" > "$work/b" &
          wait
          echo "$size $c 1 old $(cat "$work/a")" >> "$work/rates"
          echo "$size $c 1 new $(cat "$work/b")" >> "$work/rates"
        else
          first=old second=new
          ((r % 2 == 0)) && { first=new second=old; }
          x=$(rate $first "$size" "$t" "$c") y=$(rate $second "$size" "$t" "$c")
          echo "$size $c $t $first $x" >> "$work/rates"
          echo "$size $c $t $second $y" >> "$work/rates"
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
