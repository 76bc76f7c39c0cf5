#!/usr/bin/env bash
# What -Dnative=true buys: bench_dynamics built portable (the default build)
# and native (-march=native, fused multiply-add contraction), both release,
# run alternately in one session so the machine's load drifts across both
# alike; prints the median ns per call of swingopt's cases for each build
# and the ratio.  Figures in bench/README.md ("Native build").
# usage: bash bench/native.sh [ROUNDS (default 7)]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
rounds=${1:-7}
for v in portable native; do
    dir=build-bench-$v
    flag=false; [ $v = native ] && flag=true
    if [ -f "$dir/build.ninja" ]; then
        meson configure "$dir" -Dbench=true -Dbuildtype=release -Dnative=$flag >/dev/null
    else
        meson setup "$dir" -Dbench=true -Dbuildtype=release -Dnative=$flag >/dev/null
    fi
    ninja -C "$dir" bench/bench_dynamics >/dev/null
done
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
for r in $(seq "$rounds"); do
    for v in portable native; do
        build-bench-$v/bench/bench_dynamics --reps 5 --min-ms 30 > "$out/$v.$r" || {
            echo "native.sh: bench_dynamics ($v) failed" >&2; exit 1; }
    done
done
python3 - "$out" "$rounds" <<'PY'
import re, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
cases = ['so_forward', 'so_inverse', 'so_mass_matrix', 'so_mixed']
med = {}
for v in ('portable', 'native'):
    for c in cases:
        xs = []
        for r in range(1, rounds + 1):
            for line in open(f'{out}/{v}.{r}'):
                m = re.match(r'\s+swingopt ' + c + r'\s+([0-9.]+)', line)
                if m:
                    xs.append(float(m.group(1)))
        med[v, c] = statistics.median(xs)
print(f'bench_dynamics, {rounds} alternating rounds of 5 repetitions each; median ns per call')
print(f'  {"case":16s} {"portable":>9s} {"native":>9s} {"native/portable":>16s}')
for c in cases:
    p, n = med['portable', c], med['native', c]
    print(f'  {c:16s} {p:9.1f} {n:9.1f} {n / p:16.3f}')
PY
