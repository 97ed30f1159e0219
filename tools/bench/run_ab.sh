#!/usr/bin/env bash
# Binaries against each other on one scene and bed, alternating within each
# round: `screwdem run SCENE --from BED` with each BINARY:THREADS in turn,
# ROUNDS times; prints each configuration's median particle-steps/s (over
# the whole job, and over the stepping loop alone where the binary reports
# it). Copy the binaries first: a rebuild during the rounds would replace them.
# Threads wait as OMP_WAIT_POLICY says (passive when it is unset: on a shared
# machine a spinning thread takes the core its partner needs; on cores given
# to the run alone, active starts a parallel region several times faster:
# `screwdem bench threads`).
#
#   tools/bench/run_ab.sh SCENE BED ROUNDS BINARY:THREADS...
#
# docs/log/2026-12-15-rebuilds-and-two-threads.md compared the session's
# first and last binaries on the LIGGGHTS comparison's bed
# (tools/peer/compare_liggghts.sh leaves time.toml and bed/ in its --work
# folder; the scene there had its duration set to 5000 steps).
set -euo pipefail
scene=${1:?usage: tools/bench/run_ab.sh SCENE BED ROUNDS BINARY:THREADS...}
bed=${2:?usage: tools/bench/run_ab.sh SCENE BED ROUNDS BINARY:THREADS...}
rounds=${3:?usage: tools/bench/run_ab.sh SCENE BED ROUNDS BINARY:THREADS...}
shift 3
(($#)) || { echo "run_ab: name at least one BINARY:THREADS" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rate() { sed -n "s/.*\"$1\": \([0-9.e+-]*\).*/\1/p" "$work/out/summary.json"; }
for r in $(seq "$rounds"); do
  for c in "$@"; do
    bin=${c%:*} threads=${c#*:}
    rm -rf "$work/out"
    OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} "$bin" run "$scene" --from "$bed" --out "$work/out" -t "$threads" -q \
      > "$work/log" 2>&1 || { echo "run_ab: $c failed:" >&2; cat "$work/log" >&2; exit 1; }
    echo "$c $(rate particle_steps_per_second) $(rate stepping_particle_steps_per_second)" >> "$work/rates"
    echo "round $r: $c $(rate particle_steps_per_second)"
  done
done
median() { sort -g | awk '{ a[NR] = $1 } END { if (NR) print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
echo
echo "| binary:threads | job (particle-steps/s) | stepping loop |"
echo "| --- | --- | --- |"
for c in "$@"; do
  job=$(awk -v c="$c" '$1 == c { print $2 }' "$work/rates" | median)
  loop=$(awk -v c="$c" '$1 == c && NF > 2 { print $3 }' "$work/rates" | median)
  echo "| $c | $job | ${loop:--} |"
done
