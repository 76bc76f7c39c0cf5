#!/usr/bin/env bash
# sweep --jobs 1 against --jobs 2 on problems/sweep_track_weight.ini
# (collocation: Ipopt), alternated --reps times in one run, with
# bench_spin (what the machine gives two spinning threads) before and
# after; medians, and the CSVs compared byte for byte.
#   bash bench/sweep_jobs.sh [BUILD_DIR] [REPS]
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build-bench}
reps=${2:-3}
exe=$build/src/cli/swingopt
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
uptime
"$build/bench/bench_spin" --reps 5
t1=(); t2=()
for r in $(seq 1 "$reps"); do
    for j in 1 2; do
        s=$(date +%s.%N)
        "$exe" sweep "$src/problems/sweep_track_weight.ini" --jobs $j --out "$tmp/j$j.csv" --restart --quiet --no-plot > /dev/null
        e=$(date +%s.%N)
        dt=$(echo "$e - $s" | bc)
        if [ $j = 1 ]; then t1+=("$dt"); else t2+=("$dt"); fi
    done
    cmp "$tmp/j1.csv" "$tmp/j2.csv" && echo "rep $r: jobs 1 ${t1[-1]} s, jobs 2 ${t2[-1]} s, CSVs identical"
done
"$build/bench/bench_spin" --reps 5
med() { printf '%s\n' "$@" | sort -n | sed -n "$((($# + 1) / 2))p"; }
m1=$(med "${t1[@]}"); m2=$(med "${t2[@]}")
echo "median: jobs 1 $m1 s, jobs 2 $m2 s, speed-up $(echo "scale=2; $m1 / $m2" | bc)"
uptime
