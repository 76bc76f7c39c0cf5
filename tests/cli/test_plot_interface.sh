#!/usr/bin/env bash
# Issue 15 item 6: one plotting interface.  Every command that draws a
# figure takes --plot none and then writes no image; the commands that write
# a result file draw its figure beside it by default (--out with .svg); the
# help texts that name PNG name PDF too, and PDF output works; the top-level
# help lists every exit status; a successful passive search says in words
# what stopped it instead of printing NLopt's FORCED_STOP.
set -u
. "$(dirname "$0")/tap.sh"
exe=${SWINGOPT_EXE:?}
src=${SWINGOPT_SOURCE_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
cp -r "$src/problems" "$src/data" .

images() { find "$1" -name '*.png' -o -name '*.svg' -o -name '*.pdf' | sort; }

# quick settings of the slower tasks (the interface, not the numbers, is tested)
declare -A fast=(
    [inverse]=""
    [forward]=""
    [track]=""
    [passive]="--global none --maxeval 5 --rtol 1e-6"
    [collocate]="--nodes 11 --scheme trapezoidal --max-iter 30"
)
for c in inverse forward track passive collocate; do
    d=none_$c; mkdir -p $d
    "$exe" $c ${fast[$c]} --quiet --out $d/x.mot --plot none > /dev/null 2>&1
    r=$?
    [ $r -le 1 ] && [ -f $d/x.mot ] && [ -z "$(images $d)" ]
    ok $? "$c --plot none: result written (exit $r), no image ($(images $d | tr '\n' ' '))"
    d=default_$c; mkdir -p $d
    "$exe" $c ${fast[$c]} --quiet --out $d/x.mot > /dev/null 2>&1
    [ -s $d/x.svg ] && [ "$(images $d)" = "$d/x.svg" ] && grep -q "<text" $d/x.svg
    ok $? "$c without --plot: its figure beside --out ($(images $d | tr '\n' ' '))"
done
# --out none: no result file at all (it wrote the default results/... file,
# exit 0); the summary, when asked for, is still written (polish13)
for c in inverse forward track passive collocate; do
    d=outnone_$c; mkdir -p $d
    (cd $d && "$exe" $c ${fast[$c]} --quiet --out none --summary s.json > /dev/null 2>&1); r=$?
    [ $r -le 1 ] && [ "$(cd $d && find . -type f)" = "./s.json" ] && [ ! -e $d/results ]
    ok $? "$c --out none: no trajectory, no figure, no default file; the summary only (exit $r; $(cd $d && find . -type f | tr '\n' ' '))"
done
# track's second figure only when asked for
[ ! -e default_track/x_torques.png ]; ok $? "track: no torque figure unless --plot-torques"

mkdir -p cmp
"$exe" inverse --quiet --out cmp/a.mot --plot none > /dev/null 2>&1
"$exe" compare cmp/a.mot cmp/a.mot --columns hip_angle_torque --plot none --quiet; r=$?
[ $r -eq 0 ] && [ -z "$(images cmp)" ]; ok $? "compare --plot none: exit $r, no image"
"$exe" compare cmp/a.mot cmp/a.mot --plot cmp/all.png --labels 'inverse dynamics,again' --quiet; r=$?
[ $r -eq 0 ] && [ -s cmp/all.png ]; ok $? "compare --plot with more than 12 matched columns draws the first 12 (exit $r)"

"$exe" run problems/inverse.ini --plot none --out run/x.mot --quiet > /dev/null 2>&1; r=$?
[ $r -eq 0 ] && [ -f run/x.mot ] && [ ! -e results/inv_torques.png ] && [ -z "$(images run)" ]
ok $? "run --plot none: no image although the problem file names one (exit $r)"

cat > tiny.ini <<'EOF'
[sweep]
base = problems/inverse.ini
w = 70, 80
out = sw/tiny.csv
[model]
mass = ${w}
[plot]
file = sw/tiny.png
x = w
EOF
"$exe" sweep tiny.ini --jobs 1 --quiet --plot none > /dev/null 2>&1; r=$?
[ $r -eq 0 ] && [ -s sw/tiny.csv ] && [ -z "$(images sw)" ]; ok $? "sweep --plot none: CSV, no image (exit $r)"
"$exe" sweep tiny.ini --plot-only --quiet > /dev/null 2>&1; r=$?
[ $r -eq 0 ] && [ -s sw/tiny.png ]; ok $? "sweep [plot] drawn by default (--plot-only, exit $r)"

# PDF
"$exe" inverse --quiet --out pdf/x.mot --plot pdf/x.pdf > /dev/null 2>&1; r=$?
[ $r -eq 0 ] && head -c 5 pdf/x.pdf | grep -q '^%PDF-'; ok $? "inverse --plot x.pdf writes a PDF (exit $r)"
"$exe" plot --stick data/gait_swing.mot --out pdf/stick.pdf --quiet > /dev/null 2>&1; r=$?
[ $r -eq 0 ] && head -c 5 pdf/stick.pdf | grep -q '^%PDF-'; ok $? "plot --stick to PDF (exit $r)"

# help texts: PNG named -> PDF named too
"$exe" --help > top.txt
bad=""
for c in $(sed -n '/^commands:/,/^$/p' top.txt | awk 'NF>1 {print $1}' | grep -v commands:); do
    "$exe" $c --help > h_$c.txt 2>&1
    # format names (the lab's file names like inv_torques.png are no choice)
    if grep -q 'PNG' h_$c.txt && ! grep -q 'PDF' h_$c.txt; then bad="$bad $c"; fi
    if grep -q 'PNG/SVG' h_$c.txt && ! grep -q 'PNG/SVG/PDF' h_$c.txt; then bad="$bad $c(PNG/SVG)"; fi
done
grep -q 'PNG/SVG' top.txt && ! grep -q 'PNG/SVG/PDF' top.txt && bad="$bad top"
[ -z "$bad" ]; ok $? "every help text naming PNG names PDF too (missing:${bad:- none})"
grep -q '3 interrupted' top.txt && grep -q '4 environment (disk full, read-only file system, permission denied' top.txt
ok $? "top-level help lists exit codes 3 and 4"
grep -q 'swingopt track.s (consistent)' h_forward.txt && grep -q 'swingopt forward.s (sampled)' h_track.txt
ok $? "forward and track --help say why their default torque sources differ"

# a successful passive search: what stopped it, in words
"$exe" passive --out pas/x.mot --plot none > pas.txt 2> pas.err; r=$?
[ $r -eq 0 ] && grep -q '^  converged' pas.txt; ok $? "passive: converged (exit $r)"
! grep -q 'FORCED_STOP' pas.txt pas.err; ok $? "passive: no FORCED_STOP on stdout or stderr of a successful run"
grep -q 'stopped' pas.txt && grep -q 'stopped: the Gauss-Newton step fell below --step-tol' pas.err
ok $? "passive: the stop reason in words ($(grep -o 'stopped[^)]*' pas.txt | head -1))"

# the SVG device with hostile text: a legend from a file name and a title
# with XML's special characters and non-ASCII letters give a well-formed
# document whose text reads back as given
cp none_inverse/x.mot 'a<&>"b.mot'
"$exe" plot --quiet 'a<&>"b.mot' none_inverse/x.mot --out hostile.svg --title 'T <&> "q" ünï ω' 2> hostile.err
r=$?
texts=$(python3 - hostile.svg <<'PY' 2>&1
import sys, xml.dom.minidom as m
d = m.parse(sys.argv[1])
def text(n):
    return ''.join(c.data if c.nodeType == c.TEXT_NODE else text(c) for c in n.childNodes)
print('|'.join(text(n) for n in d.getElementsByTagName('text')))
PY
)
[ $r -eq 0 ] && case "$texts" in *'|a<&>"b|'*) true ;; *) false ;; esac &&
    case "$texts" in *'T <&> "q" ünï ω'*) true ;; *) false ;; esac
ok $? "SVG with <, &, >, quotes and UTF-8 in its text: well-formed, the text read back (exit $r; ${texts:0:120})"

done_testing
