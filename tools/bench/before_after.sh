#!/usr/bin/env bash
# A before/after speed comparison in one run: build REV in a worktree
# (build/before-REV), then time `bench core --all-only` with that binary and
# with this checkout's, alternating ROUNDS times, so both see the same
# machine load. docs/log/2026-12-14-simd-contact-kernel.md came from
#   tools/bench/before_after.sh 9579ce3 2
set -euo pipefail
rev=${1:?usage: tools/bench/before_after.sh REV [ROUNDS]}
rounds=${2:-2}
root=$(cd "$(dirname "$0")/../.." && pwd)
tree="$root/build/before-$rev"
[ -d "$tree" ] || git -C "$root" worktree add --detach "$tree" "$rev"
(cd "$tree" && cmake --preset release -DSCREWDEM_BUILD_TESTS=OFF >/dev/null &&
  cmake --build --preset release -j"$(nproc)" --target screwdem_cli)
after="$root/build/release/bin/screwdem"
before="$tree/build/release/bin/screwdem"
for i in $(seq "$rounds"); do
  echo "== before ($rev), round $i"; "$before" bench core --all-only --repeats 3
  echo "== after ($(git -C "$root" rev-parse --short HEAD)), round $i"; "$after" bench core --all-only --repeats 3
done
