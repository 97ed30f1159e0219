#!/usr/bin/env bash
# Run the libFuzzer harnesses for a bounded time each (docs/fuzzing.md).
#
#   tools/fuzz/run.sh [--build DIR] [--seconds N] [--jobs J] [TARGET...]
#   tools/fuzz/run.sh --merge [--build DIR] [TARGET...]
#
# Build first: cmake --preset fuzz && cmake --build --preset fuzz -j2
# (or `cmake --build --preset fuzz --target fuzz`, which runs this).
# Each target (default: all five) fuzzes for N seconds (default 60) at
# nice 19, J at a time (default 1), from the committed corpus
# tests/fuzz/corpus/<target>/ plus a working corpus in DIR/fuzz-work/<target>/
# that grows between runs. Inputs that crash, hang (-timeout), or allocate
# too much (-rss_limit_mb, -malloc_limit_mb) land in
# DIR/fuzz-findings/<target>/; the script exits 1 if any did.
# --merge minimizes the working corpus into the committed one (-merge=1,
# inputs of at most 4 KiB), for a commit.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build/fuzz seconds=60 jobs=1 merge=0 targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --merge) merge=1; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    -*) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(scene stl obj ply checkpoint)
limits=(-rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=20 -max_len=4096)
# go on after a finding (each is kept), so every target runs its full time
keep_going=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)

run_one() {
  local t=$1 bin="$build/tests/fuzz/screwdem_fuzz_$1"
  [ -x "$bin" ] || { echo "run.sh: $bin is missing: cmake --build --preset fuzz" >&2; return 2; }
  local work="$build/fuzz-work/$t" findings="$build/fuzz-findings/$t"
  mkdir -p "$work" "$findings" "tests/fuzz/corpus/$t"
  if [ "$merge" = 1 ]; then
    local merged
    merged=$(mktemp -d)
    "$bin" -merge=1 "${limits[@]}" -max_len=1024 "$merged" "tests/fuzz/corpus/$t" "$work" >"$build/fuzz-merge-$t.log" 2>&1
    rm -f "tests/fuzz/corpus/$t"/*
    cp "$merged"/* "tests/fuzz/corpus/$t/"
    rm -rf "$merged"
    echo "run.sh: $t: $(ls "tests/fuzz/corpus/$t" | wc -l) inputs in tests/fuzz/corpus/$t"
    return 0
  fi
  # ASan's own limit agrees with libFuzzer's; leaks are reported at exit
  nice -n 19 env ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
    LSAN_OPTIONS=suppressions="$(realpath tests/fuzz/lsan.supp)" \
    SCREWDEM_FUZZ_CACHE="$(realpath "$build")/fuzz-work/level-set-cache" \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin" "${limits[@]}" "${keep_going[@]}" -max_total_time="$seconds" -print_final_stats=1 \
    -artifact_prefix="$findings/" "$work" "tests/fuzz/corpus/$t" >"$build/fuzz-$t.log" 2>&1 || true
  local stats
  # the last status line (fork mode prints no final stats)
  stats=$(grep -E "^#[0-9]+" "$build/fuzz-$t.log" | tail -n 1 || true)
  local found
  found=$(ls "$findings" | wc -l)
  echo "run.sh: $t: ${seconds}s, $stats findings $found (log $build/fuzz-$t.log)"
  [ "$found" = 0 ]
}

status=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
