#!/usr/bin/env bash
# Issue 14 through the command line: what real trials hold (header row counts
# that disagree with the rows, a repeated last time, a swing at the trial's
# ends) and lab taking prepare's options.
set -u
. "$(dirname "$0")/tap.sh"
exe=${SWINGOPT_EXE:?}
data=${SWINGOPT_SHARED_DATA:?}/opensim-gait10dof
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
ik=$data/subject01_walk_IK.mot grf=$data/subject01_walk_grf.mot

# ---- item 2: tolerant readers --------------------------------------------
# a GRF header claiming more rows than it holds (the published file: 901 / 601)
sed 's/^nRows=1501\t*$/nRows=2001/' "$grf" > grf_rows.mot
"$exe" prepare --quiet --kinematics "$ik" --grf grf_rows.mot --out a.mot --summary a.json 2> err.txt
ok $? "prepare reads a GRF whose nRows=2001 holds 1501 rows (exit 0)"
grep -q "^swingopt: warning: grf_rows.mot:3: nRows=2001 but the file has 1501 data rows" err.txt
ok $? "the warning names the file, the header value and the count: $(head -1 err.txt)"
"$exe" prepare --quiet --kinematics "$ik" --grf "$grf" --out b.mot --summary b.json 2> err0.txt
cmp -s a.dat b.dat; ok $? "the swing is the one prepared from the consistent file"
[ ! -s err0.txt ]; ok $? "the consistent file gives no warning"
# RRA-style repeated final time
{ cat "$ik"; tail -1 "$ik"; } > ik_rep.mot
"$exe" prepare --quiet --kinematics ik_rep.mot --grf "$grf" --out c.mot 2> err.txt
ok $? "prepare reads kinematics whose last time repeats (exit 0)"
grep -q "warning: ik_rep.mot:[0-9]*: time 2.5 repeats the previous row's .*dropped" err.txt
ok $? "the repeated last row is dropped with a warning: $(grep repeats err.txt | head -1)"
cmp -s c.dat b.dat; ok $? "the swing is unchanged by the dropped duplicate"
done_testing
