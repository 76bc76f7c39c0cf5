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

# ---- item 1: a swing at the trial's ends is warned about ------------------
"$exe" prepare --quiet --kinematics "$ik" --events 0,0.45 --out e.mot --summary e.json 2> err.txt
ok $? "prepare --events from the trial's first sample (exit 0)"
grep -q "warning: .*subject01_walk_IK.mot: the swing 0.0000-0.4500 s starts 0.0000 s after the trial's first sample .*needs 0.133 s" err.txt
ok $? "the margin warning names the room and the margin: $(head -c 200 err.txt)"
[ "$(json e.json pad)" = trend ] && lt 0.13 "$(json e.json smoothing_margin_s)"
ok $? "summary: pad trend, smoothing_margin_s $(json e.json smoothing_margin_s)"
! grep -q warning err0.txt; ok $? "swing 1 of the shipped trial (0.165 s from the start) is not warned about"

# ---- item 3: lab takes prepare's options (the prepare task's own table) ----
"$exe" lab --quiet --cutoff 1000 --kinematics "$ik" --grf "$grf" --out-dir labx 2> err.txt
[ $? -eq 2 ] && grep -q "cutoff 1000 Hz is not below the Nyquist frequency 30 Hz" err.txt
ok $? "lab --cutoff reaches the preparation (prepare's own check refuses 1000 Hz: exit 2)"
"$exe" lab --quiet --smoother bogus --kinematics "$ik" --grf "$grf" --out-dir labx 2> err.txt
[ $? -eq 2 ] && grep -q "butterworth, spline or opensim" err.txt
ok $? "lab --smoother is parsed by the prepare task's setter"
"$exe" lab --quiet --cutoff 12 2> err.txt
[ $? -eq 2 ] && grep -q "give --kinematics and --grf" err.txt
ok $? "lab --cutoff without a trial to prepare: exit 2"
"$exe" lab --help | grep -q -- "--cutoff, --smoother"; ok $? "lab --help lists prepare's options"

# ---- item 7: the help's ligament limit is the one the program uses --------
lim=$(python3 -c 'import math; print("%.2f" % (0.13 * 180 / math.pi))')
"$exe" passive --help | grep -q "limit 0.13 rad ($lim deg)"; ok $? "passive --help gives the limit as 0.13 rad ($lim deg)"
# ---- item 6: `swingopt model` with no options writes the built-in model ---
"$exe" model --out dflt.sd > model_out.txt; ok $? "model with no options (exit 0)"
grep -q "femur 7.760 kg, tibia 3.710 kg" model_out.txt; ok $? "it reports the lab's masses: $(cat model_out.txt)"
# the numbers of every body equal the built-in model's to the printed digits
"$exe" model --print-default > builtin.sd
python3 - dflt.sd builtin.sd <<'PY'
import re, sys
def nums(path):
    out = []
    for line in open(path):
        line = line.split('#')[0]
        if re.match(r'\s*(mass|inertia|bodytojoint|inbtojoint|gravity)\s*=|\s+[-0-9.]', line):
            out += [float(x) for x in re.findall(r'-?[0-9]+\.?[0-9]*(?:e[-+]?[0-9]+)?', line.split('=')[-1])]
    return out
a, b = nums(sys.argv[1]), nums(sys.argv[2])
sys.exit(0 if len(a) == len(b) == 67 and a == b else 1)
PY
ok $? "the written masses, inertias and joint points are the built-in model's (67 numbers with gravity)"
"$exe" inverse --quiet --model dflt.sd --out inv_d.mot && "$exe" inverse --quiet --out inv_b.mot
cmp -s inv_d.mot inv_b.mot; ok $? "inverse dynamics with it is byte-identical to the built-in model's"
"$exe" model --segments winter --out w.sd | grep -q "femur 7.500 kg, tibia 3.487 kg"
ok $? "model --segments winter gives Winter's fractions (0.100 M, 0.0465 M)"
grep -q "^inbtojoint = 0 -0.24688" w.sd; ok $? "winter: ankle 0.567 L = 0.24688 m below the tibia COM"
# ---- item 5: a passive answer on a bound of the box ----------------------
"$exe" passive --plot none --out p0.mot --summary p0.json > p0.txt; ok $? "passive, default box (exit 0)"
! grep -q "warning" p0.txt && [ "$(json p0.json search.at_bound)" = False ] && ! grep -q widened p0.json
ok $? "default box: the answer is inside, no warning, no search.widened"
"$exe" passive --bounds -20,20 --plot none --out p1.mot --summary p1.json > p1.txt; ok $? "passive --bounds -20,20: exit 0 (inside the widened box)"
grep -q "^  warning: the first search ended on a bound of the box (hip_angle 20.00 deg/s on the upper bound of \[-20, 20\], knee_angle -20.00 deg/s on the lower bound of \[-20, 20\])" p1.txt
ok $? "the output's warning line names the coordinates and the bounds"
grep -q "the answer lies inside the widened box" p1.txt; ok $? "and says the widened search ended inside"
python3 - p0.json p1.json <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:])
w = b["search"]["widened"]
ok = b["status"] == "converged" and w["at_bound"] is False
for q, first in (("hip_angle", 20), ("knee_angle", -20)):
    d = b["data_initial_velocity_deg_s"][q]
    h = 2 * max(abs(20 - d), abs(d + 20))       # twice the larger distance to an end
    box = w["bounds_deg_s"][q]
    ok &= abs(w["first_answer_deg_s"][q] - first) < 1e-9
    ok &= abs(box["lower"] - (d - h)) < 1e-9 and abs(box["upper"] - (d + h)) < 1e-9
    u = b["initial_velocity_deg_s"][q]
    ok &= box["lower"] < u < box["upper"]
    # the same interior minimum as the default box: two answers each within
    # the step test (1e-5 rad/s = 5.7e-4 deg/s) of it
    ok &= abs(u - a["initial_velocity_deg_s"][q]) < 2e-3
ok &= b["simulations"] > a["simulations"]          # both searches counted
sys.exit(0 if ok else 1)
PY
ok $? "widened box = data's velocity +- twice the larger distance to an end; same minimum as the default box ($(json p1.json initial_velocity_deg_s.hip_angle) vs $(json p0.json initial_velocity_deg_s.hip_angle) deg/s)"
"$exe" passive --bounds 120,130 --plot none --out p2.mot --summary p2.json > p2.txt 2> err.txt; r=$?
[ $r -eq 1 ] && grep -q "at the bound of the widened box (hip_angle 141.02 deg/s on the upper bound of \[113, 141\])" err.txt
ok $? "passive --bounds 120,130: still on a bound of the widened box: exit 1 ($(tail -1 err.txt))"
[ "$(json p2.json status)" = not_converged ] && [ -s p2.mot ] && grep -q "still on a bound of the widened box: not converged" p2.txt
ok $? "its best point is written, labelled not converged"
done_testing
