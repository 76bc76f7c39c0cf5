#!/usr/bin/env bash
# Numerical faults and interrupted runs through the command line (the
# integrator failures with their exit code 1 and messages are num_* cases of
# cases.txt):
#   - an optimiser that stops early exits 1 and writes its best point,
#     labelled not converged (file name inside the motion file, JSON status,
#     the report on stdout);
#   - SIGINT or SIGTERM during a long passive search: exit 3, the best point
#     so far written whole and labelled interrupted, no temporary file;
#   - SIGINT during a long collocation: exit 3, the best iterate written
#     whole and labelled interrupted;
#   - SIGINT during a sweep: exit 3, completed rows kept in the journal, no
#     result CSV; the rerun resumes and equals an uninterrupted run.
set -u
export LC_ALL=C
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/tap.sh"
exe=${SWINGOPT_EXE:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
json() { python3 -c 'import json,sys
v=json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): v=v[k]
print(v)' "$1" "$2"; }
# complete SIMM motion file: datarows equals the rows after the labels
whole() { python3 - "$1" <<'PY'
import sys
t = open(sys.argv[1]).read()
h, b = t.split("endheader\n", 1)
n = int([l for l in h.split("\n") if l.startswith("datarows")][0].split()[1])
rows = [l for l in b.split("\n")[1:] if l.strip()]
sys.exit(0 if t.endswith("\n") and len(rows) == n and n > 0 else 1)
PY
}
notmp() { [ "$(find . -name '*.tmp.*' | wc -l)" -eq 0 ]; }

# ---- optimisers that stop early ------------------------------------------
"$exe" passive --global none --maxeval 2 --plot none --out early.mot --summary early.json \
    > out.txt 2> err.txt; r=$?
[ $r -eq 1 ]; ok $? "passive --maxeval 2: exit 1 (got $r)"
head -1 early.mot | grep -q '^name early_not_converged$' && whole early.mot
ok $? "its best point is written whole, named early_not_converged"
[ "$(json early.json status)" = not_converged ] && [ "$(json early.json search.nlopt_result)" = MAXEVAL_REACHED ]
ok $? "summary: status not_converged, NLopt MAXEVAL_REACHED"
grep -q "NOT CONVERGED: NLopt stopped with MAXEVAL_REACHED" out.txt && grep -q "did not converge" err.txt
ok $? "stdout and stderr say it did not converge and why"

"$exe" collocate --max-iter 1 --plot none --out col.mot --summary col.json --quiet > out.txt 2> err.txt; r=$?
[ $r -eq 1 ] && head -1 col.mot | grep -q 'NOT_CONVERGED' && whole col.mot &&
    [ "$(json col.json status)" = not_converged ] && grep -q "Maximum_Iterations_Exceeded" err.txt
ok $? "collocate --max-iter 1: exit 1 (got $r), best iterate written whole and labelled NOT_CONVERGED"

printf '[problem]\ntask = passive\n\n[passive]\nglobal = none\nmaxeval = 2\nplot = none\n' > early.ini
"$exe" run early.ini --out run.mot --summary run.json > out.txt 2> err.txt; r=$?
[ $r -eq 1 ] && [ "$(json run.json status)" = not_converged ] && [ "$(json run.json command)" = passive ] &&
    grep -q "NOT CONVERGED: NLopt stopped with MAXEVAL_REACHED" out.txt && whole run.mot &&
    head -1 run.mot | grep -q '^name run_not_converged$'
ok $? "run of a passive problem with maxeval 2: exit 1 (got $r), as swingopt passive: status not_converged"
notmp; ok $? "no temporary files after the early stops"

# ---- a long passive search interrupted -----------------------------------
# 101^3 grid points take minutes; the signal comes after four seconds (a
# sanitizer build on a loaded machine needs more than one to reach a first
# grid point)
long=(passive --free hip,knee,ankle --grid 101 --summary int.json --plot int.png --out int.mot)
for sig in INT TERM; do
    rm -f int.mot int.json int.png
    timeout --preserve-status -s $sig 4 "$exe" "${long[@]}" > out.txt 2> err.txt; r=$?
    [ $r -eq 3 ]; ok $? "SIG$sig during the grid: exit 3 (got $r)"
    head -1 int.mot | grep -q '^name int_interrupted$' && whole int.mot && [ -s int.png ]
    ok $? "SIG$sig: best point so far written whole (int.mot named int_interrupted, int.png)"
    [ "$(json int.json status)" = interrupted ] && grep -q "INTERRUPTED" out.txt &&
        grep -q "was interrupted by a signal" err.txt
    ok $? "SIG$sig: summary status interrupted; stdout and stderr say so"
    python3 -c "import sys; sys.exit(0 if 0 < $(json int.json simulations) < 1030301 else 1)"
    ok $? "SIG$sig: stopped early ($(json int.json simulations) of 1030301 grid simulations)"
    notmp; ok $? "SIG$sig: no temporary files"
done
# swingopt run: the same interrupt handler and exit status as the command
printf '[problem]\ntask = passive\n\n[passive]\nfree = hip,knee,ankle\ngrid = 101\n' > long.ini
rm -f int.mot int.json int.png
timeout --preserve-status -s INT 4 "$exe" run long.ini --out int.mot --summary int.json > out.txt 2> err.txt; r=$?
[ $r -eq 3 ] && head -1 int.mot | grep -q '^name int_interrupted$' && whole int.mot &&
    [ "$(json int.json status)" = interrupted ] && [ ! -f int.png ] && notmp
ok $? "SIGINT during swingopt run: exit 3 (got $r), best point written whole, labelled interrupted, no default plot"
# the same interruption delivered twice within microseconds (a wrapper
# signalling the process and its group) is one interruption, not "stop now"
rm -f int.mot int.json int.png
"$exe" "${long[@]}" > out.txt 2> err.txt &
pid=$!
sleep 4
kill -INT $pid; kill -INT $pid; wait $pid; r=$?
[ $r -eq 3 ] && head -1 int.mot | grep -q '^name int_interrupted$' && whole int.mot &&
    [ "$(json int.json status)" = interrupted ]
ok $? "two SIGINTs at once: exit 3 (got $r), the best point still written and labelled interrupted"
"$exe" passive --quiet --plot none --out int.mot --summary int.json; r=$?
[ $r -eq 0 ] && [ "$(json int.json status)" = converged ] && head -1 int.mot | grep -q '^name int$'
ok $? "the rerun converges and replaces the interrupted result"

# ---- a long collocation interrupted ----------------------------------------
# the limited-memory Hessian needs thousands of iterations on this problem
# (tens of ms each): 300 iterations take ~25 s, the signal comes after 4 s
# In the sanitizer build this run once crashed LeakSanitizer's tracer at
# exit (signal 11, exit 134) after the figure was drawn: GCC 12's guess at a
# dlopen-ed library's TLS bounds (google/sanitizers#1322); tests/meson.build
# sets intercept_tls_get_addr=0 for every test, and leak checking is on here.
rm -f col.mot col.json
timeout --preserve-status -s INT 4 "$exe" collocate --hessian lbfgs --max-iter 300 --nodes 201 \
    --plot col.png --out col.mot --summary col.json > out.txt 2> err.txt; r=$?
[ $r -eq 3 ]; ok $? "SIGINT during collocation: exit 3 (got $r)"
head -1 col.mot | grep -q 'INTERRUPTED_best_iterate$' && whole col.mot && [ -s col.png ] &&
    [ "$(json col.json status)" = interrupted ] && [ "$(json col.json point)" = "best iterate (interrupted)" ]
ok $? "collocation: best iterate written whole, labelled interrupted (motion file, plot, JSON)"
it=$(json col.json iterations)
[ "$it" -gt 0 ] && [ "$it" -lt 300 ] && grep -q "INTERRUPTED" out.txt &&
    grep -q "collocation was interrupted by a signal after $it Ipopt iterations" err.txt
ok $? "collocation stopped early ($it of 300 iterations); stdout and stderr say so"
notmp; ok $? "collocation: no temporary files"

# ---- a sweep interrupted by SIGINT and resumed ----------------------------
cp "$here/../sweep/long_sweep.ini" long.ini
"$exe" sweep long.ini --jobs 2 --out ref.csv --quiet --no-plot > /dev/null; ok $? "reference run of the 184-point sweep"
"$exe" sweep long.ini --jobs 2 --out int.csv --quiet --no-plot > /dev/null 2> err.txt &
pid=$!
n=0
for _ in $(seq 1 3000); do
    [ -f int.csv.part ] && n=$(($(wc -l < int.csv.part) - 2))
    [ "$n" -ge 20 ] && break
    sleep 0.01
done
kill -INT $pid; wait $pid; r=$?
n=$(($(wc -l < int.csv.part) - 2))
[ $r -eq 3 ] && [ ! -f int.csv ] && [ "$n" -ge 20 ] && [ "$n" -lt 184 ] && notmp
ok $? "SIGINT after $n of 184 rows: exit 3 (got $r), rows kept in int.csv.part, no int.csv, no temporary file"
"$exe" sweep long.ini --jobs 1 --out int.csv --quiet --no-plot > /dev/null && cmp -s int.csv ref.csv && [ ! -f int.csv.part ]
ok $? "the rerun resumes: result = uninterrupted run, byte for byte"
done_testing
