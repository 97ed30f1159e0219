#!/usr/bin/env bash
# Free travel on and off, alternating, with one binary: `bench feeder` on a
# settled bed with [neighbours] wall_free_travel = true and = false.
#
#   tools/bench/free_travel_ab.sh BED_FOLDER [ROUNDS]
#
# BED_FOLDER holds a bed's scene.toml and settled.h5, e.g. a shared bed of
# a sweep (OUT/beds/screw=A_cohesion=10). The table of
# docs/log/2026-12-15-blade-free-travel.md came from the study's reduced
# sweep's bed screw=A_cohesion=10.
set -euo pipefail
bed=${1:?usage: tools/bench/free_travel_ab.sh BED_FOLDER [ROUNDS]}
rounds=${2:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
screwdem=${SCREWDEM:-$root/build/release/bin/screwdem}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for v in true false; do
  sed "/^wall_free_travel/d; s/^\[neighbours\]/[neighbours]\nwall_free_travel = $v/" \
    "$bed/scene.toml" > "$work/skip-$v.toml"
  grep -q "^wall_free_travel = $v" "$work/skip-$v.toml" ||
    { echo "free_travel_ab: no [neighbours] table in $bed/scene.toml" >&2; exit 1; }
done
for r in $(seq "$rounds"); do
  for v in true false; do
    echo "== wall_free_travel = $v, round $r"
    OMP_WAIT_POLICY=passive "$screwdem" bench feeder "$work/skip-$v.toml" --bed "$bed/settled.h5" \
      --threads 1 2 --all-only --steps 1500 --repeats 3 | grep "everything on"
  done
done
