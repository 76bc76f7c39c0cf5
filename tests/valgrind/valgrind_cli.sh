#!/usr/bin/env bash
# The command-line smoke tests under valgrind: no invalid read or write, no
# use of uninitialised memory, no definite leak (suppressions.supp: caches of
# fontconfig, pango, glib, cairo and PLplot, which are not ours).  Each
# command must also keep its exit status.  Skips when valgrind is missing or
# the program is built with sanitizers (they do not mix).
set -u
. "$(dirname "$0")/../cli/tap.sh"
exe=${SWINGOPT_EXE:?}
src=${SWINGOPT_SOURCE_ROOT:?}
supp=$(dirname "$0")/swingopt.supp
if ! command -v valgrind > /dev/null; then
    skip "valgrind not installed (apt-get install valgrind)"; done_testing; exit 0
fi
if [ "${SWINGOPT_SANITIZE:-none}" != none ]; then
    skip "built with -Db_sanitize=$SWINGOPT_SANITIZE: valgrind does not run sanitized programs"
    done_testing; exit 0
fi
# -Dnative=true may use instructions valgrind cannot emulate (it stops with
# SIGILL, exit 132, e.g. on AVX-512): then there is nothing valgrind can say
if [ "${SWINGOPT_NATIVE:-0}" = 1 ]; then
    (valgrind -q "$exe" inverse --help > /dev/null 2>&1)
    if [ $? -eq 132 ]; then
        skip "built with -Dnative=true for an instruction set valgrind does not emulate (SIGILL under valgrind); the portable build runs these checks"
        done_testing; exit 0
    fi
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
vg() {  # vg WANT_EXIT DESCRIPTION ARGS...
    local want=$1 what=$2; shift 2
    valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
        --show-leak-kinds=definite --track-origins=yes --suppressions="$supp" \
        "$exe" "$@" > out.txt 2> err.txt
    local r=$?
    if [ $r -eq "$want" ]; then
        ok 0 "valgrind clean, exit $r: $what"
    else
        ok 1 "$what: exit $r (want $want; 99 = valgrind found errors)"
        grep -E '^==[0-9]+==' err.txt | head -30 | sed 's/^/#   /'
    fi
}
vg 0 "swingopt --version" --version
vg 0 "inverse with PNG plot and JSON summary" inverse --quiet --out inv.mot --plot inv.png --summary inv.json
vg 0 "forward, consistent torques, SVG plot" forward --quiet --torques consistent --out con.mot --plot con.svg
vg 0 "forward with the torques of inv.mot, prescribed pelvis" forward --quiet --torques inv.mot \
    --prescribe pelvis_tx,pelvis_ty,pelvis_rotation --out for.mot
vg 0 "model scaled to 90 kg, 1.9 m" model --mass 90 --height 1.9 --out m90.sd
vg 0 "inverse with the scaled model" inverse --quiet --model m90.sd --out inv90.mot
vg 0 "prepare with explicit events" prepare --quiet --kinematics "$src/data/gait_swing.mot" \
    --events 0.05,0.35 --rows 31 --out p/swing.mot --summary p/prep.json
vg 0 "plot angles of two files" plot --quiet inv.mot con.mot --out angles.png
vg 0 "track" track --quiet --out track.mot
vg 0 "passive, one local search, PNG plot preloaded in a thread" passive --quiet --global none --maxeval 6 --plot pas.png --out pas.mot --summary pas.json
# tangent (issue 17 item 4): the sensitivities' real tangent with the
# ligament's partials, and the complex-step path of a 3-D model (a moving
# knee centre), both on malloc'ed (not cleared) dynamics scratch
vg 0 "passive with the knee ligament, one local search" passive --quiet --ligament knee --global none \
    --plot none --out lig.mot
vg 0 "model of a 3-D leg with a moving knee centre" model --osim "$src/tests/core/files/leg3d_patella.osim" \
    --out l3.sd
vg 0 "passive on that 3-D model (complex step), one local search" passive --quiet --model l3.sd \
    --global none --plot none --out l3.mot
# bad input: the error paths must free what they allocated too
printf 'gravity = 0 -9.81 0\nbody = a inb = ground joint = pin\nmass = -1\n' > bad.sd
vg 2 "bad model file (exit 2)" inverse --model bad.sd --out bad.mot
vg 2 "bad motion file (exit 2)" inverse --data "$src/tests/bad_inputs/files/time_backwards.mot" --out bad.mot
vg 2 "unknown option (exit 2)" forward --frobnicate
vg 1 "integrator failure (exit 1)" forward --init-vel hip_angle=1e9,knee_angle=-1e9 --max-steps 200 --out fail.mot
done_testing
