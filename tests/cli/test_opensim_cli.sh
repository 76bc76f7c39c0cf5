#!/usr/bin/env bash
# OpenSim interchange through the command line: prepare --smoother opensim,
# .sto / --format opensim output, swingopt compare and its bad inputs.
set -u
. "$(dirname "$0")/tap.sh"
exe=${SWINGOPT_EXE:?}
data=${SWINGOPT_SHARED_DATA:?}/opensim-gait10dof
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

"$exe" compare --help | grep -q "usage: swingopt compare"; ok $? "compare --help"
"$exe" prepare --quiet --kinematics "$data/subject01_walk_IK.mot" --grf "$data/subject01_walk_grf.mot" \
    --smoother opensim --rows 0 --out s1.mot --summary p.json; ok $? "prepare --smoother opensim"
[ "$(json p.json smoother)" = opensim ]; ok $? "summary names the opensim smoother"
"$exe" prepare --kinematics x --events 0,1 --out a.mot --smoother bogus 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "butterworth, spline or opensim" err.txt; ok $? "unknown smoother: exit 2"

"$exe" inverse --quiet --data s1.mot --out inv.sto; ok $? "inverse --out FILE.sto"
head -6 inv.sto | tr '\n' ' ' | grep -q "version=1 nRows=28 nColumns=25 inDegrees=yes endheader"
ok $? "inv.sto has OpenSim's storage header with nRows and nColumns"
sed -n 7p inv.sto | tr '\t' '\n' | grep -qx hip_flexion_r_moment; ok $? "inv.sto names hip_flexion_r_moment"
sed -n 7p inv.sto | tr '\t' '\n' | grep -qx pelvis_tx_force; ok $? "inv.sto names pelvis_tx_force"
"$exe" inverse --quiet --data s1.mot --out inv.mot; ok $? "inverse --out FILE.mot"
head -1 inv.mot | grep -q '^name '; ok $? "a .mot stays a SIMM motion file"
"$exe" inverse --quiet --data s1.mot --out inv_os.mot --format opensim
sed -n 2p inv_os.mot | grep -qx "version=1"; ok $? "--format opensim on a .mot"
"$exe" inverse --format sto 2> err.txt; [ $? -eq 2 ]; ok $? "--format sto: exit 2"

# compare: the same result in two namings is identical
"$exe" compare inv.mot inv.sto --summary c.json > c.txt; ok $? "compare SIMM and OpenSim output"
[ "$(json c.json columns.hip_angle_torque.column_b)" = hip_flexion_r_moment ]; ok $? "hip_angle_torque matched to hip_flexion_r_moment"
lt "$(json c.json columns.knee_angle_torque.rms_diff)" 1e-6; ok $? "same values: RMS difference < 1e-6"
lt 0.999999 "$(json c.json columns.knee_angle.correlation)"; ok $? "same values: correlation 1"
"$exe" compare inv.mot "$data/subject01_walk_ID.sto" --from 0.1948 --to 0.5882 \
    --columns hip_angle_torque,knee_angle_torque,ankle_angle_torque --plot cmp.png > c2.txt
ok $? "compare with OpenSim's ID result, plot"
[ -s cmp.png ] && [ "$(grep -c _moment c2.txt)" -eq 3 ]; ok $? "three rows and a plot"

"$exe" compare inv.mot missing.sto 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "missing.sto" err.txt; ok $? "missing file: exit 2 naming it"
"$exe" compare inv.mot "$data/subject01_walk_grf.mot" 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "no column in common" err.txt; ok $? "no common column: exit 2"
"$exe" compare inv.mot inv.sto --from 5 --to 6 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "holds 0 rows" err.txt; ok $? "window outside the data: exit 2"
"$exe" compare inv.mot 2> err.txt; [ $? -eq 2 ]; ok $? "one file only: exit 2"
"$exe" compare inv.mot inv.sto --from 1 --to 0.5 2> err.txt; [ $? -eq 2 ]; ok $? "--to before --from: exit 2"
# prepare is a task: the same swing from a problem file, no --data, no
# half-written output
"$exe" prepare --quiet --kinematics "$data/subject01_walk_IK.mot" --grf "$data/subject01_walk_grf.mot" \
    --swing 2 --out p2/s2.mot --summary p2.json; ok $? "prepare --swing 2"
[ -s p2/s2.mot ] && [ -s p2/s2.dat ]; ok $? "NAME.mot and NAME.dat written"
[ "$(grep -c . p2/s2.dat)" -eq "$(json p2.json rows)" ]; ok $? "the .dat holds one line per row ($(json p2.json rows))"
printf '[problem]\ntask = prepare\n[prepare]\nkinematics = %s\ngrf = %s\nswing = 2\n' \
    "$data/subject01_walk_IK.mot" "$data/subject01_walk_grf.mot" > prep.ini
"$exe" run prep.ini --quiet --summary run.json; ok $? "swingopt run: task = prepare"
[ "$(json run.json duration_s)" = "$(json p2.json duration_s)" ] &&
    [ "$(python3 -c 'import json; print(json.load(open("run.json"))["events"][0])')" = "$(python3 -c 'import json; print(json.load(open("p2.json"))["events"][0])')" ]
ok $? "the problem's toe-off and swing duration are the command's"
X
printf '[problem]\ntask = prepare\ndata = x.mot\n[prepare]\nkinematics = k.mot\nevents = 0,1\n' > bad.ini
"$exe" run bad.ini 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "bad.ini:3: \[problem\] data: task prepare reads its own data" err.txt
ok $? "[problem] data with task prepare: exit 2 naming file:line"
"$exe" prepare --data x.mot --kinematics x --events 0,1 --out a.mot 2> err.txt; [ $? -eq 2 ]
ok $? "prepare takes no --data"
: > blocker
"$exe" prepare --quiet --kinematics "$data/subject01_walk_IK.mot" --events 0.5,0.9 --out p3/s.mot \
    --summary blocker/s.json 2> err.txt; r=$?
[ $r -ne 0 ] && [ ! -e p3/s.mot ] && [ ! -e p3/s.dat ] && [ -z "$(ls -A p3 2>/dev/null)" ]
ok $? "an output that cannot be written: no .mot, no .dat, no temporary left"
done_testing
