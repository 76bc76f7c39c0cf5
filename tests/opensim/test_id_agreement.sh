#!/usr/bin/env bash
# Agreement with OpenSim 4's Inverse Dynamics tool on the shipped trial
# (data/opensim-gait10dof, see its SOURCE.md): right swings 1 and 2 prepared
# with --smoother opensim, inverse dynamics with the subject's own model
# subject01.osim, compared with subject01_walk_ID.sto over the swing less
# its first and last 30 ms (issue 12's window).  Bounds (issue 12): hip and
# knee RMS difference below 3 % of OpenSim's RMS moment, ankle below
# 0.1 N m RMS.  The generic built-in leg must miss them (93 / 29 / 46 % when
# the issue was filed), which shows the checks can fail.  The .sto written
# must parse by OpenSim's storage rules (check_sto.py) and name the
# subject's coordinates.
. "${SWINGOPT_SOURCE_ROOT:?}/tests/opensim/common.sh"

# window: the swing's events from prepare's summary, less 30 ms each end
window() { python3 -c 'import json,sys
e=json.load(open(sys.argv[1]))["events"]; print("%.6f %.6f" % (e[0]+0.03, e[1]-0.03))' "$1"; }
# agree SUMMARY: exit 0 if the three bounds hold (prints the numbers)
agree() { python3 -c 'import json,sys
c=json.load(open(sys.argv[1]))["columns"]
h=c["hip_flexion_r_moment"]["rms_diff_percent_of_b"]
k=c["knee_angle_r_moment"]["rms_diff_percent_of_b"]
a=c["ankle_angle_r_moment"]["rms_diff"]
print("# hip %.2f %%, knee %.2f %% of OpenSim RMS, ankle %.4f N m RMS" % (h, k, a))
sys.exit(0 if h < 3 and k < 3 and a < 0.1 else 1)' "$1"; }

cols=hip_flexion_r_moment,knee_angle_r_moment,ankle_angle_r_moment
for s in 1 2; do
    "$exe" prepare --quiet --kinematics "$data/subject01_walk_IK.mot" --grf "$data/subject01_walk_grf.mot" \
        --side r --swing $s --smoother opensim --out s$s.mot --summary p$s.json
    ok $? "swing $s: prepare --smoother opensim"
    read -r t0 t1 <<< "$(window p$s.json)"
    "$exe" inverse --quiet --model "$osim" --data s$s.mot --out inv$s.sto 2> /dev/null
    ok $? "swing $s: inverse --model subject01.osim --out inv$s.sto"
    python3 "$here/check_sto.py" inv$s.sto "$osim"
    ok $? "swing $s: inv$s.sto parses by OpenSim's storage rules, subject01's coordinate names"
    "$exe" compare --quiet inv$s.sto "$data/subject01_walk_ID.sto" --from "$t0" --to "$t1" \
        --columns $cols --summary c$s.json
    ok $? "swing $s: compare with OpenSim's ID over [$t0, $t1] s"
    [ "$(json c$s.json rows)" -ge 80 ]; ok $? "swing $s: the window holds >= 80 rows"
    agree c$s.json; ok $? "swing $s: hip, knee < 3 % of OpenSim's RMS, ankle < 0.1 N m"
    lt 0.998 "$(json c$s.json columns.hip_flexion_r_moment.correlation)"
    ok $? "swing $s: hip correlation > 0.998"

    # on OpenSim's own sample times (60 Hz; swingopt's 101 rows interpolated
    # to them) the agreement is tighter: most of the difference above is the
    # cubic interpolation of OpenSim's samples across the corner of the
    # moments near heel strike (hip 0.4 % / 0.2 % measured)
    "$exe" compare --quiet "$data/subject01_walk_ID.sto" inv$s.sto --from "$t0" --to "$t1" \
        --columns $cols --summary r$s.json
    py_lt() { python3 -c 'import json,sys
c=json.load(open(sys.argv[1]))["columns"]
sys.exit(0 if max(c[k]["rms_diff_percent_of_b"] for k in ("hip_flexion_r_moment","knee_angle_r_moment")) < 1
         and c["ankle_angle_r_moment"]["rms_diff"] < 0.01 else 1)' "$1"; }
    py_lt r$s.json; ok $? "swing $s: at OpenSim's sample times hip, knee < 1 %, ankle < 0.01 N m"

    # the same pipeline with the generic built-in leg must fail the bounds
    "$exe" inverse --quiet --data s$s.mot --out gen$s.sto
    "$exe" compare --quiet gen$s.sto "$data/subject01_walk_ID.sto" --from "$t0" --to "$t1" \
        --columns $cols --summary g$s.json
    ok $? "swing $s: compare the generic leg's result"
    ! agree g$s.json; ok $? "swing $s: the generic leg misses the bounds (the check can fail)"
done

# the checker rejects what OpenSim would not read
sed 's/^nRows=101$/nRows=100/' inv1.sto > bad_rows.sto
! python3 "$here/check_sto.py" bad_rows.sto "$osim" > /dev/null; ok $? "checker: wrong nRows rejected"
sed '7s/hip_flexion_r\t/hip_angle\t/' inv1.sto > bad_name.sto
! python3 "$here/check_sto.py" bad_name.sto "$osim" > /dev/null; ok $? "checker: a name not in the model rejected"
"$exe" inverse --quiet --data s1.mot --out simm.mot
! python3 "$here/check_sto.py" simm.mot "$osim" > /dev/null; ok $? "checker: a SIMM .mot rejected"
done_testing
