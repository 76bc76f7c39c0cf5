#!/usr/bin/env bash
# Build and run the libFuzzer targets (Debian's clang and libclang-rt-14-dev):
#   sd       the .sd parser                 so_model_parse
#   motion   the motion-file reader         so_motion_parse (+ column map)
#   problem  the problem-file reader        so_ptext_parse (+ ${NAME} substitution)
# Each target is compiled with clang -fsanitize=fuzzer,address,undefined from
# the library sources it needs, and started from its seed corpus in
# tests/fuzz/corpus/TARGET/ (read only: inputs libFuzzer finds go to a
# scratch directory, crashes to OUT/artifacts/).
#
#   tests/fuzz/run.sh [--runs N | --time S] [--out DIR] [TARGET...]
#     --runs N   executions per target (default 1000000)
#     --time S   seconds per target instead
#     --out DIR  build and scratch directory (default build-fuzz)
#     --build    only compile
# Exit status: 0 all targets ran clean, 1 a target found a crash, 2 usage or
# build failure.  Every target prints "fuzz TARGET: N executions in S s".
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
runs=1000000 secs="" out=$root/build-fuzz build_only=0 targets=()
while [ $# -gt 0 ]; do
    case "$1" in
    --runs) runs=$2; shift 2 ;;
    --time) secs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build_only=1; shift ;;
    sd|motion|problem) targets+=("$1"); shift ;;
    *) echo "usage: $0 [--runs N | --time S] [--out DIR] [--build] [sd|motion|problem]..." >&2; exit 2 ;;
    esac
done
[ ${#targets[@]} -gt 0 ] || targets=(sd motion problem)
cc=${FUZZ_CC:-clang}
command -v "$cc" > /dev/null || { echo "fuzz: $cc not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
mkdir -p "$out/artifacts"

flags=(-g -O1 -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -fsanitize=fuzzer,address,undefined
       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -I"$root/include" -I"$root/src" -I"$out"
       $(pkg-config --cflags libxml-2.0))
# the built-in model, compiled in as the library does
if [ ! -f "$out/default_model.c" ] || [ "$root/problems/leg_model.sd" -nt "$out/default_model.c" ]; then
    "$cc" -O1 -o "$out/so-embed" "$root/tools/embed.c"
    "$out/so-embed" "$root/problems/leg_model.sd" "$out/default_model.c" so_embedded_model
fi
model_src=("$root/src/model/sd_parse.c" "$root/src/model/joint.c" "$root/src/model/build.c"
           "$root/src/model/model.c" "$root/src/model/role.c" "$root/src/model/scale.c"
           "$out/default_model.c" "$root/src/util/error.c" "$root/src/util/cancel.c" "$root/src/util/outfile.c"
           "$root/src/util/files.c" "$root/src/model/function.c" "$root/src/model/moving.c"
           "$root/src/model/osim.c" "$root/src/util/options.c")
xml_libs=($(pkg-config --libs libxml-2.0))
for t in "${targets[@]}"; do
    case $t in
    sd) src=("${model_src[@]}"); libs=("${xml_libs[@]}" -lm) ;;
    motion) src=("${model_src[@]}" "$root/src/motion/motion_read.c" "$root/src/motion/motion.c"
                 "$root/src/motion/columns.c"); libs=("${xml_libs[@]}" -lm) ;;
    problem) src=("$root/src/problem/ptext.c" "$root/src/util/error.c" "$root/src/util/files.c" "$root/src/util/cancel.c"); libs=($(pkg-config --libs inih) -lm) ;;
    esac
    "$cc" "${flags[@]}" -o "$out/fuzz_$t" "$root/tests/fuzz/fuzz_$t.c" "${src[@]}" "${libs[@]}" ||
        { echo "fuzz: building fuzz_$t failed" >&2; exit 2; }
done
[ "$build_only" -eq 0 ] || exit 0

status=0
for t in "${targets[@]}"; do
    scratch=$out/corpus_$t
    mkdir -p "$scratch"
    if [ -n "$secs" ]; then limit=(-max_total_time="$secs"); else limit=(-runs="$runs"); fi
    log=$out/fuzz_$t.log
    start=$(date +%s.%N)
    set +e
    # leak detection stays on; -max_len 64 KiB lets long lines through
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        "$out/fuzz_$t" "${limit[@]}" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="$out/artifacts/$t-" -print_final_stats=1 \
        "$scratch" "$root/tests/fuzz/corpus/$t" > "$log" 2>&1
    rc=$?
    set -e
    end=$(date +%s.%N)
    n=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    el=$(python3 -c "print('%.1f' % ($end - $start))")
    if [ $rc -eq 0 ]; then
        echo "fuzz $t: ${n:-?} executions in $el s, no crash (corpus: $(ls "$scratch" | wc -l) new inputs)"
    else
        echo "fuzz $t: FAILED after ${n:-?} executions in $el s (exit $rc); see $log and $out/artifacts/"
        grep -E "ERROR|SUMMARY|runtime error|rejected" "$log" | head -5 || true
        status=1
    fi
done
exit $status
