#!/usr/bin/env bash
# Issue 13 item 5: every command stops on SIGINT/SIGTERM.  Each command is
# started on an input big enough to be still running after DELAY seconds
# (a 200,000-row motion file, a 12,801-node mesh, a sweep of slow points;
# the passive search on 20,000 rows with a 101 x 101 grid at rtol 1e-9,
# some 15 s: the search itself no longer grows with the rows),
# signalled, and then:
#   - exit status 3;
#   - no file in its directory that was not there before, other than the
#     complete outputs it declares on stdout ("wrote FILE") -- whatever the
#     temporary names are, a leftover is any other new file;
#   - every pre-existing output byte-identical unless declared written;
#   - the latency from the signal to the exit is measured and printed; the
#     assertion is only a sanity bound (5 s), the worst is reported.
set -u
export LC_ALL=C
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/tap.sh"
exe=${SWINGOPT_EXE:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
set -m  # background jobs keep SIGINT (a non-interactive shell ignores it in them)

"$exe" synth --rows 200000 --out big.mot --no-dat --quiet &&
    "$exe" synth --rows 20000 --out mid.mot --no-dat --quiet
[ -s big.mot ] && [ -s mid.mot ]; ok $? "motion files of 200000 rows (to read) and 20000 rows (to compute on)"
cat > passive_big.ini <<EOF
[problem]
task = passive
data = $tmp/mid.mot
[passive]
grid = 101
rtol-grid = 1e-9
out = res.mot
plot = res.png
summary = res.json
EOF
cat > sweep_big.ini <<EOF
[sweep]
weight = logspace 1 1e10 2000
out = sweep.csv
[problem]
task = collocate
[collocate]
nodes = 51
track-weight = \${weight}
EOF

worst=0 worst_cmd=""
# run NAME SIGNAL DELAY ARGS...: in a fresh directory w/NAME holding a
# pre-existing "old" output res.*; ARGS refer to outputs as res.*.  The
# outputs it may write whole are those it names on stdout ("wrote FILE";
# the summary res.json too when it names one), and new files matching the
# extended regex $ALLOW (the lab's finished steps, a sweep's journal).
run() {
    local name=$1 sig=$2 delay=$3
    shift 3
    local d="w/$name"
    mkdir -p "$d"
    for f in res.mot res.png res.json res.csv res.sd res.dat; do echo "old $f" > "$d/$f"; done
    mkdir -p "$d/lab" && echo "old" > "$d/lab/old.txt"
    (cd "$d" && find . -type f | sort > ../../before.txt && md5sum $(find . -type f | sort) > ../../sums.txt)
    (cd "$d" && exec "$exe" "$@" > ../../out.txt 2> ../../err.txt) &
    local pid=$!
    sleep "$delay"
    local running=1
    kill -0 $pid 2> /dev/null || running=0
    local t0 t1 r
    t0=$(date +%s%N)
    kill -"$sig" $pid 2> /dev/null
    wait $pid
    r=$?
    t1=$(date +%s%N)
    local lat
    lat=$(python3 -c "print('%.3f' % (($t1 - $t0) / 1e9))")
    [ $running -eq 1 ]; ok $? "$name: still running after ${delay} s when SIG$sig was sent"
    [ $r -eq 3 ]; ok $? "$name: SIG$sig -> exit 3 (got $r; $(tail -1 err.txt))"
    # new files must be declared complete outputs
    local written leftovers changed
    written=$(sed -n 's/^wrote //p' out.txt | tr ' ,:' '\n\n\n' | sed 's|^\./||' | grep -v '^$' | grep -v '^and$')
    [ -n "$written" ] && written="$written res.json"
    leftovers=$(cd "$d" && find . -type f | sort | comm -13 ../../before.txt - | sed 's|^\./||' |
        while read -r f; do
            case " $(echo $written) " in *" $f "*) ;; *) echo "$f" | grep -Ev "${ALLOW:-^$}" ;; esac
        done)
    [ -z "$leftovers" ]; ok $? "$name: no new file other than declared outputs (left: ${leftovers:-none})"
    changed=$(cd "$d" && md5sum -c ../../sums.txt 2> /dev/null | sed -n 's/: FAILED$//p' | sed 's|^\./||' |
        while read -r f; do
            case " $(echo $written) " in *" $f "*) ;; *) echo "$f" ;; esac
        done)
    [ -z "$changed" ]; ok $? "$name: pre-existing outputs unchanged unless declared written (changed: ${changed:-none})"
    lt "$lat" 5; ok $? "$name: latency $lat s (sanity bound 5 s)"
    echo "# latency $name SIG$sig after ${delay} s: $lat s"
    if python3 -c "import sys; sys.exit(0 if $lat > $worst else 1)"; then worst=$lat worst_cmd=$name; fi
}

B=$tmp/big.mot M=$tmp/mid.mot
run passive_read INT 0.3 passive --data "$B" --out res.mot --plot res.png --summary res.json
run passive INT 3 passive --data "$M" --grid 101 --rtol-grid 1e-9 --out res.mot --plot res.png --summary res.json
run forward TERM 0.5 forward --data "$B" --rtol 1e-13 --atol 1e-15 --out res.mot --plot none --summary res.json
run inverse INT 0.3 inverse --data "$B" --out res.mot --plot res.png --summary res.json
run track INT 3 track --data "$M" --out res.mot --plot res.png --summary res.json
run collocate INT 3 collocate --nodes 12801 --out res.mot --plot res.png --summary res.json
run collocate_term TERM 1 collocate --nodes 12801 --out res.mot --plot res.png --summary res.json
run prepare INT 0.3 prepare --kinematics "$B" --events 0.05,0.35 --out res.mot
run run INT 3 run "$tmp/passive_big.ini"
ALLOW='^lab/[a-z_]+\.(mot|dat|json|png)$' run lab INT 3 lab --data "$M" --out-dir lab
[ ! -e w/lab/lab/lab.json ] && [ -z "$(ls w/lab/lab | grep report)" ]
ok $? "lab: an interrupted lab directory does not look complete (no lab.json, no report)"
run synth INT 0.5 synth --rows 1000000 --out res.mot --dat res.dat
run plot INT 0.3 plot "$B" --out res.png
run compare TERM 0.3 compare "$B" "$B" --plot res.png --summary res.json
ALLOW='^sweep\.csv\.part$' run sweep INT 3 sweep "$tmp/sweep_big.ini" --jobs 1
[ ! -e w/sweep/sweep.csv ]; ok $? "sweep: no result CSV from an interrupted sweep (the journal is kept to resume)"
echo "# worst latency: $worst s ($worst_cmd)"
done_testing
