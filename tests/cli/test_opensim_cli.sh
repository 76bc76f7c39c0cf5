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
done_testing
