#!/usr/bin/env bash
# Build the benchmarks in a separate release build directory and run them all.
# usage: bash bench/run.sh [arguments passed to every bench program]
# env: BENCH_BUILD_DIR (default build-bench, relative to the repository root)
#      BENCH_NATIVE (default 1: -Dnative=true, code for this CPU with fused
#      multiply-adds, as a user tuning for speed would build; 0: portable)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
dir="${BENCH_BUILD_DIR:-build-bench}"
native=true; [ "${BENCH_NATIVE:-1}" = 0 ] && native=false
if [ -f "$dir/build.ninja" ]; then
    meson configure "$dir" -Dbench=true -Dbuildtype=release -Dnative=$native >/dev/null
else
    meson setup "$dir" -Dbench=true -Dbuildtype=release -Dnative=$native >/dev/null
fi
ninja -C "$dir" build.ninja >/dev/null   # regenerate after meson.build edits
# Build only the benchmark programs (and what they need), so that unrelated
# targets do not stop the benchmarks.
targets=$(ninja -C "$dir" -t targets all | sed -n 's|^\(bench/bench_[A-Za-z0-9_]*\): .*|\1|p' | sort -u)
if [ -z "$targets" ]; then
    echo "run.sh: no bench_* targets in $dir (is bench/meson.build listing them?)" >&2
    exit 1
fi
# shellcheck disable=SC2086
ninja -C "$dir" $targets src/cli/swingopt >/dev/null   # bench_passive times the program
status=0
found=0
for t in $targets; do
    exe="$dir/$t"
    [ -x "$exe" ] && [ -f "$exe" ] || continue
    found=1
    echo "=== $(basename "$exe") ==="
    "$exe" "$@" || status=$?
    echo
done
if [ "$found" = 0 ]; then
    echo "run.sh: no bench_* programs in $dir/bench" >&2
    exit 1
fi
exit "$status"
