#!/usr/bin/env bash
# Wait for a quiet host, then take the timings of issue 24 that need one:
# `screwdem bench scale` on the cohesive 50 000- and 100 000-particle beds
# (1 and 2 threads, 5 repeats) and the study-scale slice
# (tools/bench/study_slice.sh 2 0.5). Gives up at UNTIL.
#
#   tools/bench/when_quiet.sh UNTIL [OUT_DIR]      e.g. when_quiet.sh "16:05 UTC"
#
# The host's speed is probed with LIGGGHTS-PUBLIC 3.8, the Debian package,
# the same binary in every session: 500 steps of the 50 000-particle cohesive
# bed of tools/peer/compare_liggghts.sh (its folder build/peer-compare-50k,
# made by that script with --scene data/scenes/study-50k.toml --bed lattice
# --cohesion 17). Its quiet rate there is 2.68e6 particle-steps/s (run 17,
# 2026-12-24, docs/peer-comparison.md). The host counts as quiet when two
# probes in a row run at QUIET_FRACTION (default 0.92) of that or more; a
# probe after the timings says whether it stayed so. A screwdem probe would
# not do: its quiet rate is what is to be measured.
#
# Writes OUT_DIR/probes.txt (every probe: time, rate, fraction of quiet),
# OUT_DIR/scale.txt, OUT_DIR/slice.txt and OUT_DIR/verdict.txt. Make the
# beds first (build/bench-beds/50k.h5 and 100k.h5: `screwdem bench scale
# --sizes 50k 100k --steps 1 --repeats 1`), so that a quiet window is not
# spent making them.
set -euo pipefail
cd "$(dirname "$0")/../.."
until_text=${1:?usage: when_quiet.sh UNTIL [OUT_DIR]}
out=${2:-build/when-quiet}
until_s=$(date -d "$until_text" +%s)
bin=${SCREWDEM:-build/release/bin/screwdem}
deck=build/peer-compare-50k/deck-time
quiet_rate=2.68e6
fraction=${QUIET_FRACTION:-0.92}
mkdir -p "$out"
[ -f "$deck/in.feeder" ] || { echo "when_quiet: no $deck/in.feeder: run tools/peer/compare_liggghts.sh --scene data/scenes/study-50k.toml --bed lattice --cohesion 17 first" >&2; exit 2; }
for b in 50k 100k; do
  [ -f "build/bench-beds/$b.h5" ] || { echo "when_quiet: no build/bench-beds/$b.h5: make the beds first" >&2; exit 2; }
done

probe() {  # => the fraction of LIGGGHTS's quiet rate, one line in probes.txt
  local log rate
  log=$(realpath -m "$out/probe.log")
  (cd "$deck" && liggghts -in in.feeder -log "$log" > /dev/null 2>&1) || { echo 0; return; }
  rate=$(awk '/^Loop time of/ { t += $4; ps += $9 * $12 } END { printf "%.6g", ps / t }' "$log")
  local f
  f=$(awk -v r="$rate" -v q="$quiet_rate" 'BEGIN { printf "%.3f", r / q }')
  echo "$(date -u +%H:%M:%S) liggghts $rate particle-steps/s, $f of quiet, load $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/probes.txt"
  echo "$f"
}
is_quiet() { awk -v f="$1" -v t="$fraction" 'BEGIN { exit !(f >= t) }'; }

streak=0
while [ "$(date +%s)" -lt "$until_s" ]; do
  if [ -e /tmp/building ]; then sleep 30; continue; fi  # a build is under way
  if is_quiet "$(probe)"; then streak=$((streak + 1)); else streak=0; fi
  if [ "$streak" -ge 2 ]; then
    echo "$(date -u +%H:%M:%S) quiet: timing" >> "$out/probes.txt"
    OMP_WAIT_POLICY=active "$bin" bench scale --sizes 50k 100k --threads 1 2 --cases cohesive \
      --repeats 5 > "$out/scale.txt" 2>&1
    tools/bench/study_slice.sh 2 0.5 "$out/slice" > "$out/slice.txt" 2>&1
    after=$(probe)
    if is_quiet "$after"; then verdict="quiet before and after"; else verdict="quiet before, $after of quiet after: not a quiet timing"; fi
    echo "$(date -u +%H:%M:%S) $verdict" | tee "$out/verdict.txt" >> "$out/probes.txt"
    exit 0
  fi
  sleep 45
done
echo "$(date -u +%H:%M:%S) never quiet before $until_text" | tee "$out/verdict.txt" >> "$out/probes.txt"
