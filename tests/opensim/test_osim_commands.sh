#!/usr/bin/env bash
# Every command with the subject's own OpenSim model (subject01.osim, right
# leg, the knee's moving centre) on the real right swing 1 of the shipped
# trial, prepared with --smoother opensim.
. "${SWINGOPT_SOURCE_ROOT:?}/tests/opensim/common.sh"
# py EXPR FILE: evaluate a Python expression over the JSON file d
py() { python3 -c 'import json,sys
d=json.load(open(sys.argv[2]))
def q(x, name):  # a per-joint entry under the model name or the canonical one
    return x[name] if name in x else x[{"hip_flexion_r":"hip_angle","knee_angle_r":"knee_angle"}[name]]
r=eval(sys.argv[1])
if r is True or r is False: sys.exit(0 if r else 1)
print(r)' "$1" "$2"; }

"$exe" prepare --quiet --kinematics "$data/subject01_walk_IK.mot" --grf "$data/subject01_walk_grf.mot" \
    --side r --swing 1 --smoother opensim --out s1.mot
ok $? "prepare right swing 1 (--smoother opensim)"

# passive: converged, and no worse than the data's own initial velocities
# (a feasible point of the search): the same zero-torque swing simulated by
# forward from the data's initial state
"$exe" passive --quiet --model "$osim" --data s1.mot --out pas.sto --plot pas.png --summary pas.json 2> /dev/null
ok $? "passive --model subject01.osim"
py 'd["status"] == "converged"' pas.json; ok $? "passive: converged"
[ -s pas.png ] && python3 "$here/check_sto.py" pas.sto "$osim"; ok $? "passive: plot, and an OpenSim .sto"
"$exe" forward --quiet --model "$osim" --data s1.mot --prescribe pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle \
    --passive hip,knee --out fp.sto --summary fp.json 2> /dev/null
ok $? "forward, zero hip and knee torque from the data's initial state"
e0=$(py '((q(d["rms_error_deg"],"hip_flexion_r")**2 + q(d["rms_error_deg"],"knee_angle_r")**2) / 2) ** 0.5' fp.json)
lt "$(json pas.json objective)" "$e0"; ok $? "passive: RMS error $(json pas.json objective) deg < $e0 deg of the data's initial velocities"
py 'abs(d["objective"] - ((q(d["rms_error_deg"],"hip_flexion_r")**2 + q(d["rms_error_deg"],"knee_angle_r")**2) / 2) ** 0.5) < 1e-6' pas.json
ok $? "passive: the objective is the RMS of the hip and knee errors"

# collocation: converged; tracks the data (W = 1e6 N^2 m^2/rad^2 by
# default: 0.5 deg is under 1 % of the hip's and knee's swing range, 35
# and 75 deg); and its torques are no larger than inverse dynamics', since
# the inverse-dynamics torques with the data's motion are a feasible point
# with (nearly) zero tracking error
"$exe" collocate --quiet --model "$osim" --data s1.mot --out col.sto --plot col.png --summary col.json 2> /dev/null
ok $? "collocate --model subject01.osim"
py 'd["status"] == "converged"' col.json; ok $? "collocate: converged"
py 'q(d["rms_error_deg"],"hip_flexion_r") < 0.5 and q(d["rms_error_deg"],"knee_angle_r") < 0.5' col.json
ok $? "collocate: hip and knee RMS tracking error < 0.5 deg"
py 'sum(q(d["torque_rms_nm"],j)**2 for j in ("hip_flexion_r","knee_angle_r")) <= sum(q(d["id_torque_rms_nm"],j)**2 for j in ("hip_flexion_r","knee_angle_r"))' col.json
ok $? "collocate: hip and knee torques' mean square <= inverse dynamics'"
python3 "$here/check_sto.py" col.sto "$osim"; ok $? "collocate: an OpenSim .sto"

# forward with the sampled inverse-dynamics torques of the same model
# reproduces the data (the inverse-forward round trip on real data; the
# torques are linear between samples, hence not to the integrator tolerance)
"$exe" forward --quiet --model "$osim" --data s1.mot --out fw.sto --plot fw.png --summary fw.json 2> /dev/null
ok $? "forward --model subject01.osim"
py 'max(d["rms_error_deg"].values()) < 0.1' fw.json; ok $? "forward: every joint within 0.1 deg RMS of the data"
"$exe" track --quiet --model "$osim" --data s1.mot --out tr.sto --summary tr.json 2> /dev/null
ok $? "track --model subject01.osim"
py 'd["status"] == "ok" and max(d["rms_error_deg"].values()) < 1e-3' tr.json; ok $? "track: within 1e-3 deg RMS"
"$exe" inverse --quiet --model "$osim" --data s1.mot --out inv.sto --plot inv.png 2> /dev/null
[ $? -eq 0 ] && [ -s inv.png ]; ok $? "inverse --model subject01.osim --plot"

# run and sweep: a problem file naming the .osim and the side
cat > pas.ini <<INI
[problem]
task = passive
model = $osim
side = r
data = s1.mot

[passive]
free = hip,knee
out = run.sto
plot = run.png
summary = run.json
INI
"$exe" run --quiet pas.ini > /dev/null 2>&1; ok $? "run a problem file with model = subject01.osim"
py 'd["status"] == "converged" and d["command"] == "passive"' run.json && [ -s run.png ]; ok $? "run: converged, plot written"
python3 "$here/check_sto.py" run.sto "$osim"; ok $? "run: an OpenSim .sto"
lt "$(py 'abs(d["objective"] - '"$(json pas.json objective)"')' run.json)" 1e-9; ok $? "run: the same optimum as passive"
cat > sw.ini <<INI
[sweep]
base = pas.ini
fm = list 0,1
out = sw.csv

[model]
talus_r.added-mass = \${fm}
INI
"$exe" sweep --quiet sw.ini > /dev/null 2>&1; ok $? "sweep over the foot mass of subject01.osim"
python3 -c 'import csv,sys
rows=list(csv.DictReader(l for l in open("sw.csv") if not l.startswith("#")))
o=float(sys.argv[1])
sys.exit(0 if len(rows)==2 and all(r["status"]=="ok" for r in rows) and abs(float(rows[0]["objective"])-o)<1e-9 else 1)' \
    "$(json pas.json objective)"
ok $? "sweep: 2 points ok, added mass 0 gives passive's optimum"

"$exe" lab --quiet --model "$osim" --data s1.mot --out lab > /dev/null 2>&1; ok $? "lab --model subject01.osim"
py 'd["status"] == "ok"' lab/lab.json && [ -s lab/report.md ]; ok $? "lab: every step ok, report written"

# the generic leg's passive swing differs from the subject's (the model is used)
"$exe" passive --quiet --data s1.mot --out gp.sto --summary gp.json
lt 0.1 "$(py 'abs(d["objective"] - '"$(json pas.json objective)"')' gp.json)"; ok $? "the generic leg gives another passive swing"
done_testing
