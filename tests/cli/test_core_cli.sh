#!/usr/bin/env bash
# The lab's torque-driven checks through the command line.
set -u
. "$(dirname "$0")/tap.sh"
exe=${SWINGOPT_EXE:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

"$exe" --version | grep -q '^swingopt [0-9]'; ok $? "--version prints the version"
for c in inverse forward model prepare plot synth passive collocate; do
    "$exe" $c --help > help.txt 2>&1; r=$?
    grep -q "usage: swingopt $c" help.txt; ok $(( r + $? )) "swingopt $c --help (exit 0, usage line)"
done
"$exe" frobnicate 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "unknown command 'frobnicate'" err.txt; ok $? "unknown command: exit 2 with a message"
"$exe" inverse --bogus 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "bogus" err.txt; ok $? "unknown option: exit 2 naming it"
"$exe" forward --rtol -1 2> err.txt; [ $? -eq 2 ]; ok $? "negative --rtol: exit 2"
"$exe" forward --prescribe hip_angle,shoulder 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "unknown coordinate 'shoulder'" err.txt; ok $? "unknown coordinate in a list: exit 2"

# inverse then forward with consistent torques reproduces the data
"$exe" inverse --quiet --out inv_swing.mot --summary inv.json; ok $? "inverse on the built-in data"
grep -q '^endheader' inv_swing.mot && head -1 inv_swing.mot | grep -q '^name '; ok $? "inv_swing.mot has a SIMM header"
head -20 inv_swing.mot | grep -q 'hip_angle_torque'; ok $? "inv_swing.mot has hip_angle_torque"
"$exe" forward --quiet --torques consistent --out con.mot --summary con.json; ok $? "forward --torques consistent"
for j in hip_angle knee_angle ankle_angle; do
    e=$(json con.json max_error_deg.$j)
    lt "$e" 0.0057; ok $? "consistent torques: max $j error $e deg < 1e-4 rad"
done
# the lab's way: sampled torques from the file drift, but stay close on
# smooth densely sampled data
"$exe" forward --quiet --torques inv_swing.mot --out for_swing.mot --summary for.json; ok $? "forward --torques inv_swing.mot"
"$exe" forward --quiet --torques sampled --out for2.mot --summary for2.json; ok $? "forward --torques sampled"
a=$(json for.json max_error_deg.knee_angle); b=$(json for2.json max_error_deg.knee_angle)
python3 -c "import sys; sys.exit(0 if abs($a-$b) < 1e-3 else 1)"; ok $? "torques read back from inv_swing.mot = sampled in memory (knee max err $a vs $b deg)"
lt "$(json for.json rms_error_deg.knee_angle)" 0.5; ok $? "sampled torques drift but less than 0.5 deg RMS on the built-in data"
# the lab's check: pelvis and ankle prescribed, hip/knee torques applied
"$exe" forward --quiet --torques consistent --prescribe pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle \
    --out pres.mot --summary pres.json; ok $? "prescribed pelvis and ankle with hip/knee torques"
python3 - con.mot pres.mot <<'PY'; ok $? "prescribed run reproduces the all-torque run (hip, knee within 1e-4 deg)"
import sys
def load(p):
    rows = open(p).read().split("endheader")[1].split("\n")
    rows = [r.split() for r in rows if r.strip()]
    lab = rows[0]; return lab, [[float(x) for x in r] for r in rows[1:]]
la, a = load(sys.argv[1]); lb, b = load(sys.argv[2])
worst = 0
for name in ("hip_angle", "knee_angle"):
    i, j = la.index(name), lb.index(name)
    worst = max(worst, max(abs(ra[i] - rb[j]) for ra, rb in zip(a, b)))
print("# worst", worst)
sys.exit(0 if worst < 1e-4 else 1)
PY
# passive hip and knee with zero initial speeds must not match
"$exe" forward --quiet --torques consistent --prescribe pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle \
    --passive hip_angle,knee_angle --out pass.mot --summary pass.json; ok $? "passive hip/knee run"
python3 -c "import sys; sys.exit(0 if float('$(json pass.json rms_error_deg.knee_angle)') > 1.0 else 1)"; ok $? "a passive swing with the data's initial speeds does not match the data by itself"

# bad model: file:line, exit 2, no output written
printf 'body = femur inb = pelvis joint = pin\nmass = 1\n' > bad.sd
"$exe" inverse --model bad.sd --out badout.mot 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "bad.sd:1: unknown inboard body 'pelvis'" err.txt && [ ! -e badout.mot ]
ok $? "bad .sd: exit 2, bad.sd:1 message, no output file"
printf 'time hip_angle\n0 1\n' > bad.mot
"$exe" inverse --data bad.mot --out badout.mot 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "bad.mot" err.txt && [ ! -e badout.mot ]; ok $? "bad motion file: exit 2 naming it ($(head -c 120 err.txt))"
# model scaling
"$exe" model --mass 90 --height 1.9 --out scaled.sd > /dev/null; ok $? "model --mass 90 --height 1.9"
"$exe" inverse --quiet --model scaled.sd --out inv90.mot; ok $? "inverse with the scaled model"
"$exe" model --mass -3 2> err.txt; [ $? -eq 2 ]; ok $? "model --mass -3: exit 2"

# ---- issue 15.3: default output folders, 'wrote' lines, problem-relative paths
src=${SWINGOPT_SOURCE_ROOT:?}
mkdir -p d15 && cd d15
"$exe" inverse > out.txt; ok $? "inverse on the built-in data"
[ -f results/inv_swing.mot ] && grep -qx 'wrote results/inv_swing.mot' out.txt; ok $? "built-in data: results/inv_swing.mot, reported as written"
cp "$src/data/gait_swing.mot" mine.mot
"$exe" inverse --data mine.mot --summary s.json > out.txt; ok $? "inverse --data mine.mot"
[ -f results/mine/inv_swing.mot ] && grep -qx 'wrote results/mine/inv_swing.mot' out.txt &&
    grep -qx 'wrote s.json' out.txt; ok $? "--data mine.mot: results/mine/inv_swing.mot and the summary, each on a wrote line"
cmp -s <(tail -n +2 results/inv_swing.mot) <(tail -n +2 results/mine/inv_swing.mot); ok $? "the built-in run's file was not replaced (same data: same rows)"
"$exe" passive --data mine.mot --global none > out.txt; ok $? "passive --data mine.mot"
[ -f results/mine/for_pass_swing.mot ] && [ -f results/mine/for_pass_swing.svg ] &&
    [ "$(grep -c '^wrote results/mine/' out.txt)" -eq 2 ]; ok $? "passive: motion file and figure under results/mine/"
"$exe" plot results/mine/inv_swing.mot --out t.png > out.txt 2> err.txt; r=$?
[ $r -eq 0 ] && grep -q '^wrote t.png ' out.txt && ! grep -q wrote err.txt; ok $? "plot: its wrote line on stdout"
"$exe" synth --out syn.mot > out.txt 2> err.txt; r=$?
[ $r -eq 0 ] && grep -q '^wrote syn.mot: ' out.txt && grep -qx 'wrote syn.dat' out.txt; ok $? "synth: a wrote line for each of its two files"
# a problem file elsewhere: its relative names are relative to its folder
mkdir -p p/sub && cp mine.mot p/
printf '[problem]\ntask = inverse\ndata = mine.mot\n[inverse]\nout = ../out/inv.mot\nsummary = sub/inv.json\n' > p/sub/../prob.ini
mkdir -p elsewhere && (cd elsewhere && "$exe" run ../p/prob.ini > out.txt); ok $? "run ../p/prob.ini from another folder"
[ -f out/inv.mot ] && [ -f p/sub/inv.json ] && grep -qx 'wrote ../out/inv.mot' elsewhere/out.txt; ok $? "problem-relative data, out and summary (wrote ../out/inv.mot)"
(cd elsewhere && "$exe" run ../p/prob.ini --set inverse.out=here.mot --quiet) && [ -f elsewhere/here.mot ]; ok $? "--set values are relative to the working directory"
(cd elsewhere && "$exe" sweep "$src/problems/sweep_track_weight.ini" --jobs 2 --quiet --out tw.csv --no-plot) &&
    [ "$(grep -c '^[0-9]' elsewhere/tw.csv)" -eq 21 ]; ok $? "a shipped sweep runs from another folder"
printf '[sweep]\nbase = prob.ini\nm = 0, 0.5\nout = ../out/sw.csv\n[model]\ncalcn.added-mass = ${m}\n' > p/sw.ini
(cd elsewhere && "$exe" sweep ../p/sw.ini --jobs 1 --quiet --no-plot) && [ "$(grep -c '^[0-9]' out/sw.csv)" -eq 2 ]
ok $? "a sweep's base and out are relative to the sweep file's folder"
cd ..
ls | grep -q '\.tmp\.' ; [ $? -ne 0 ]; ok $? "no temporary files left behind"
done_testing
