#!/usr/bin/env bash
# swingopt run / sweep / merge: results independent of --jobs and of
# sharding, resume after an interruption or a kill, bad input.
set -u
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cli/tap.sh"
exe=${SWINGOPT_EXE:?}
src=${SWINGOPT_SOURCE_ROOT:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1

# rows of a CSV or journal (not its header, "# input" and column lines),
# distinct point indices
rows() { grep -c '^[0-9]' "$1"; }
distinct() { tail -n +3 "$1" | cut -d, -f1 | sort -u | wc -l; }
sorted() { tail -n +3 "$1" | cut -d, -f1 | sort -c -n 2>/dev/null; }

# a small landscape: passive hip and knee, 6 x 4 initial velocities
cat > small.ini <<'EOF'
[sweep]
hip = range 100 350 50
knee = list -450, -350, -250, -150
[problem]
task = forward
[forward]
torques = consistent
prescribe = pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle
passive = hip,knee
init-vel = hip=${hip},knee=${knee}
rtol = 1e-6
atol = 1e-8
[plot]
file = small.png
zlog = yes
EOF

"$exe" sweep small.ini --dry-run > dry.txt; r=$?
[ $r -eq 0 ] && [ "$(sed -n 2p dry.txt)" = "index,hip,knee" ] && [ "$(sed -n 3p dry.txt)" = "0,100,-450" ] \
    && [ "$(tail -1 dry.txt)" = "23,350,-150" ] && [ "$(wc -l < dry.txt)" -eq 26 ]
ok $? "--dry-run lists 24 points, the first parameter varying slowest"
# it names the file the run would write (it named the default whatever
# --out or --shard said)
[ "$(head -1 dry.txt)" = "small.ini: 24 points, task forward, out results/small.csv" ] &&
    [ "$("$exe" sweep small.ini --dry-run --out x/o.csv | head -1)" = "small.ini: 24 points, task forward, out x/o.csv" ] &&
    [ "$("$exe" sweep small.ini --dry-run --shard 2/3 | head -1)" = "small.ini: 24 points, task forward, out results/small.shard2of3.csv" ] &&
    [ ! -e x ] && [ ! -e results ]
ok $? "--dry-run names the output of --out and of a shard, and writes nothing"

"$exe" sweep small.ini --jobs 1 --out j1.csv --quiet > /dev/null; r1=$?
"$exe" sweep small.ini --jobs 2 --out j2.csv --quiet > /dev/null; r2=$?
[ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ "$(rows j1.csv)" -eq 24 ]; ok $? "sweep with --jobs 1 and --jobs 2 (24 rows)"
cmp -s j1.csv j2.csv; ok $? "--jobs 1 and --jobs 2 give byte-identical CSVs"
head -1 j1.csv | grep -q '^# swingopt sweep small: 24 points, task forward, id [0-9a-f]\{16\}$'; ok $? "header line names sweep, points, task, id"
sed -n 2p j1.csv | grep -q '^index,hip,knee,status,error_rms_deg,.*,note$'; ok $? "columns: index, parameters, status, metrics, note"
[ "$(tail -n +3 j1.csv | cut -d, -f4 | sort -u)" = "ok" ]; ok $? "every point ok"
[ -f small.png ] && [ ! -f j1.csv.part ]; ok $? "the [plot] figure is drawn, no journal left"

# a row equals swingopt run of the same point (the sweep substitutes the
# values where the problem says)
row=$(grep '^9,' j1.csv)   # hip 200, knee -350
[ "$(echo "$row" | cut -d, -f2,3)" = "200,-350" ]; ok $? "point 9 is hip 200, knee -350"
sed -e '/^\[sweep\]/,/^\[problem\]/{/^\[problem\]/!d}' -e 's/\${hip}/200/' -e 's/\${knee}/-350/' \
    -e '/^\[plot\]/,$d' small.ini > point9.ini
"$exe" run point9.ini --summary p9.json --quiet; ok $? "swingopt run of that point"
# run writes swingopt forward's summary: error_rms_deg is the RMS over the
# free rotations (hip, knee) of their RMS errors
a=$(echo "$row" | cut -d, -f5)
h=$(json p9.json rms_error_deg.hip_angle); k=$(json p9.json rms_error_deg.knee_angle)
b=$(python3 -c "import math; print(math.sqrt(($h**2 + $k**2) / 2))")
python3 -c "import sys; sys.exit(0 if abs($a - $b) <= 1e-9 * abs($b) else 1)"
ok $? "the sweep row's error_rms_deg $a = swingopt run's sqrt((hip^2 + knee^2)/2) $b"

# shards through GNU parallel, merged
if command -v parallel > /dev/null; then
    parallel --will-cite -j 2 "$exe" sweep small.ini --jobs 1 --shard {}/3 --out shard{}.csv --quiet ::: 1 2 3 > /dev/null
    ok $? "three shards run by GNU parallel"
    head -1 shard2.csv | grep -q ', shard 2/3$' && [ "$(rows shard2.csv)" -eq 8 ]; ok $? "shard 2/3 holds 8 rows and says so"
    [ "$(tail -n +3 shard2.csv | cut -d, -f1 | tr '\n' ' ')" = "1 4 7 10 13 16 19 22 " ]; ok $? "shard 2/3 = the points with index mod 3 = 1"
    "$exe" merge --out merged.csv shard3.csv shard1.csv shard2.csv --quiet; ok $? "swingopt merge of the shards"
    cmp -s merged.csv j1.csv; ok $? "merged shards = the single run, byte for byte"
    "$exe" merge --out part.csv shard1.csv shard2.csv 2> err.txt; r=$?
    [ $r -eq 2 ] && grep -q "8 of 24 points missing" err.txt && [ ! -f part.csv ]; ok $? "merge of two of three shards: exit 2, no output"
    "$exe" merge --out part.csv --allow-partial shard1.csv shard2.csv --quiet && [ "$(rows part.csv)" -eq 16 ]
    ok $? "--allow-partial writes the 16 rows there are"
else
    for i in 1 2 3 4 5 6 7; do skip "GNU parallel not installed (apt-get install parallel)"; done
fi
sed 's/rtol = 1e-6/rtol = 1e-7/' small.ini > other.ini
"$exe" sweep other.ini --jobs 2 --shard 2/2 --out other2.csv --quiet > /dev/null
"$exe" sweep small.ini --jobs 2 --shard 1/2 --out small1.csv --quiet > /dev/null
"$exe" merge --out mix.csv small1.csv other2.csv 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "from another sweep" err.txt && [ ! -f mix.csv ]; ok $? "merge refuses shards of different sweeps"

# resume: stop after 5 points, rerun
"$exe" sweep small.ini --jobs 2 --max-points 5 --out res.csv --no-plot 2> err.txt > /dev/null; r=$?
[ $r -eq 3 ] && [ ! -f res.csv ] && [ -f res.csv.part ] && [ "$(rows res.csv.part)" -eq 5 ]
ok $? "stopped after 5 points: exit 3, no CSV, 5 rows in the journal"
grep -q "rerun\|again to resume" err.txt; ok $? "the message says how to resume"
"$exe" sweep small.ini --jobs 2 --out res.csv --no-plot > out.txt 2>&1; r=$?
[ $r -eq 0 ] && grep -q "19 run now, 5 from an earlier run" out.txt; ok $? "rerun runs the other 19 points only"
cmp -s res.csv j1.csv && [ ! -f res.csv.part ]; ok $? "resumed result = uninterrupted result, journal removed"
"$exe" sweep small.ini --out res.csv --no-plot > out.txt 2>&1
grep -q "0 run now, 24 from an earlier run" out.txt && cmp -s res.csv j1.csv; ok $? "rerun of a finished sweep runs nothing"
"$exe" sweep other.ini --out res.csv --max-points 2 --no-plot --quiet 2>/dev/null
"$exe" sweep small.ini --out res.csv --no-plot 2> err.txt > /dev/null; r=$?
[ $r -eq 2 ] && grep -q "journal of another sweep" err.txt; ok $? "a journal of another sweep: exit 2 (use --restart)"
"$exe" sweep small.ini --out res.csv --no-plot --restart --quiet > /dev/null && cmp -s res.csv j1.csv
ok $? "--restart discards it"

# the identity is the content of the files read (issue 13 item 6): an
# edited model reruns a finished sweep and stops a resume
"$exe" model --out leg.sd > /dev/null
sed -e 's/^\[forward\]$/[forward]/' -e '/^\[problem\]$/a model = leg.sd' -e '/^\[plot\]/,$d' small.ini > ed.ini
"$exe" sweep ed.ini --jobs 2 --out ed.csv --quiet > /dev/null; r=$?
id1=$(head -1 ed.csv | sed 's/.*id //'); cp ed.csv ed_before.csv
"$exe" sweep ed.ini --out ed.csv > out.txt 2>&1
[ $r -eq 0 ] && grep -q "0 run now, 24 from an earlier run" out.txt; ok $? "a finished sweep on leg.sd: the rerun runs nothing"
# the femur 10 % heavier (its first 'mass =' line)
awk '!d && /^mass = / { printf "mass = %.5f\n", $3 * 1.1; d = 1; next } { print }' leg.sd > leg2.sd && mv leg2.sd leg.sd
"$exe" sweep ed.ini --jobs 2 --out ed.csv > out.txt 2>&1; r=$?
id2=$(head -1 ed.csv | sed 's/.*id //')
[ $r -eq 0 ] && grep -q "24 run now, 0 from an earlier run" out.txt && [ "$id1" != "$id2" ] && ! cmp -s ed.csv ed_before.csv
ok $? "leg.sd edited: the finished sweep reruns all 24 points (id $id1 -> $id2, other rows)"
"$exe" sweep ed.ini --jobs 2 --out ed2.csv --max-points 3 --quiet > /dev/null 2>&1
cp ed2.csv.part journal_before
awk '!d && /^mass = / { printf "mass = %.5f\n", $3 * 1.1; d = 1; next } { print }' leg.sd > leg2.sd && mv leg2.sd leg.sd
"$exe" sweep ed.ini --out ed2.csv --quiet > /dev/null 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "ed2.csv.part: cannot resume: leg.sd has changed since the journal was written.*--restart" err.txt \
    && [ "$(wc -l < err.txt)" -eq 1 ] && cmp -s ed2.csv.part journal_before && [ ! -f ed2.csv ]
ok $? "resume after editing leg.sd: exit 2 naming leg.sd and --restart; the journal untouched"
"$exe" sweep ed.ini --jobs 2 --out ed2.csv --restart --quiet > /dev/null && [ "$(rows ed2.csv)" -eq 24 ] && [ ! -f ed2.csv.part ]
ok $? "--restart after the edit runs the 24 points"
# an empty or cut journal header is no journal
: > res.csv.part
"$exe" sweep small.ini --jobs 2 --out res.csv --no-plot --quiet > /dev/null 2> err.txt && cmp -s res.csv j1.csv && [ ! -f res.csv.part ]
ok $? "an empty journal is no journal: the sweep runs, = the reference"
printf '# swingopt sweep small: 24 po' > res.csv.part
"$exe" sweep small.ini --jobs 2 --out res.csv --no-plot --quiet > /dev/null 2>&1 && cmp -s res.csv j1.csv && [ ! -f res.csv.part ]
ok $? "a journal cut inside its header line is no journal"
head -1 j1.csv > res.csv.part
"$exe" sweep small.ini --jobs 2 --out res.csv --no-plot --quiet > /dev/null 2>&1 && cmp -s res.csv j1.csv
ok $? "a journal cut before its column line is no journal"

# killed: SIGKILL in the middle of a longer sweep, rerun
cp "$here/long_sweep.ini" long.ini
"$exe" sweep long.ini --jobs 2 --out ref.csv --quiet > /dev/null; ok $? "reference run of a 184-point sweep"
"$exe" sweep long.ini --jobs 2 --out kill.csv --quiet > /dev/null 2>&1 &
pid=$!
n=0
for _ in $(seq 1 2000); do
    [ -f kill.csv.part ] && n=$(rows kill.csv.part)
    [ "$n" -ge 30 ] && break
    sleep 0.01
done
kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
n=$(rows kill.csv.part)
[ ! -f kill.csv ] && [ "$n" -ge 30 ] && [ "$n" -lt 184 ]; ok $? "SIGKILL after $n of 184 rows: no CSV, the journal kept"
"$exe" sweep long.ini --jobs 2 --out kill.csv --quiet > out.txt 2>&1; ok $? "rerun after the kill"
[ "$(rows kill.csv)" -eq 184 ] && [ "$(distinct kill.csv)" -eq 184 ] && sorted kill.csv; ok $? "184 rows, 184 distinct indices, sorted"
cmp -s kill.csv ref.csv; ok $? "killed and resumed = uninterrupted, byte for byte"
# SIGTERM: clean stop
"$exe" sweep long.ini --jobs 2 --out term.csv --quiet > /dev/null 2> err.txt &
pid=$!
for _ in $(seq 1 2000); do
    [ -f term.csv.part ] && [ $(rows term.csv.part) -ge 20 ] && break
    sleep 0.01
done
kill -TERM $pid; wait $pid; r=$?
n=$(rows term.csv.part)
[ $r -eq 3 ] && [ ! -f term.csv ] && [ -z "$(find . -maxdepth 1 -name '*.tmp.*')" ]; ok $? "SIGTERM: exit 3 after $n rows, no CSV, no temporary files"
[ "$(tail -c 1 term.csv.part | od -An -c | tr -d ' ')" = '\n' ]; ok $? "the journal ends with a whole line"
"$exe" sweep long.ini --jobs 1 --out term.csv --quiet > /dev/null && cmp -s term.csv ref.csv; ok $? "resumed with --jobs 1 = reference"
# a torn last line (a write cut short) is dropped and recomputed
"$exe" sweep long.ini --jobs 2 --max-points 10 --out torn.csv --quiet > /dev/null 2>&1
printf '57,130,-300,ok,12.3' >> torn.csv.part
"$exe" sweep long.ini --jobs 2 --out torn.csv --quiet > /dev/null 2>&1 && cmp -s torn.csv ref.csv
ok $? "a torn last line in the journal is recomputed"

# a point that fails numerically is a row, not the end of the sweep
printf '[sweep]\nlimit = 5, 100000\n[problem]\ntask = forward\n[forward]\nmax-steps = ${limit}\n' > fail.ini
"$exe" sweep fail.ini --out fail.csv --quiet > /dev/null 2>&1; r=$?
[ $r -eq 0 ] && grep -q '^0,5,failed,nan,.*,"CVODES failed at t = ' fail.csv && grep -q '^1,100000,ok,' fail.csv
ok $? "a failing point: status failed, metrics nan, the reason in the note; the sweep completes"

# bad input
printf '[sweep]\nh = 1, 2\n[problem]\ntask = forward\n[forward]\ninit-vel = hip=${hp}\n' > bad1.ini
"$exe" sweep bad1.ini 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "bad1.ini:6:.*hp" err.txt; ok $? "unknown \${hp}: exit 2 naming file:line"
printf '[sweep]\nh = range 0 1 -0.1\n[problem]\ntask = forward\n[forward]\ninit-vel = hip=${h}\n' > bad2.ini
"$exe" sweep bad2.ini 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "bad2.ini:2:.*empty" err.txt; ok $? "range with the wrong sign: exit 2 at its line"
printf '[sweep]\nh = 1, 2\n[problem]\ntask = forward\n[forward]\ninit-vel = hip=${h}\n[plot]\ny = bogus\n' > bad3.ini
"$exe" sweep bad3.ini 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "no column 'bogus'" err.txt; ok $? "[plot] with an unknown column: exit 2 before running"
"$exe" sweep small.ini --shard 4/3 2> err.txt; [ $? -eq 2 ]; ok $? "--shard 4/3: exit 2"
"$exe" run small.ini 2> err.txt; r=$?
[ $r -eq 2 ] && grep -q "sweep file" err.txt; ok $? "swingopt run of a sweep file: exit 2"

# the SLURM script, with a stand-in sbatch that runs each job at once
mkdir -p fakebin slurm/problems
cat > fakebin/sbatch <<'SBATCH'
#!/usr/bin/env bash
array=""; args=()
while [ $# -gt 0 ]; do
    case "$1" in
    --array) array=$2; shift 2 ;;
    --parsable) shift ;;
    --job-name|--cpus-per-task|--time|--output|--dependency|--partition) shift 2 ;;
    *) args+=("$1"); shift ;;
    esac
done
if [ -n "$array" ]; then
    for k in $(seq "${array%-*}" "${array#*-}"); do
        SLURM_ARRAY_TASK_ID=$k SLURM_CPUS_PER_TASK=2 bash "${args[@]}" > /dev/null 2>&1 || exit 1
    done
else
    bash "${args[@]}" > /dev/null 2>&1 || exit 1
fi
echo 4242
SBATCH
chmod +x fakebin/sbatch
{ sed -n '1,/^\[problem\]/p' small.ini | sed '$d'; echo "out = ../results/small.csv"  # relative to the file (problems/)
  sed -n '/^\[problem\]/,/^\[plot\]/p' small.ini | sed '$d'; } > slurm/problems/small.ini
(cd slurm && PATH="$tmp/fakebin:$PATH" SWINGOPT="$exe" bash "$src/problems/slurm_sweep.sh" problems/small.ini 3 > ../slurm.txt 2>&1)
ok $? "problems/slurm_sweep.sh submits (a stand-in sbatch runs the jobs)"
[ -f slurm/results/slurm/small.shard3of3.csv ] && cmp -s slurm/results/small.csv j1.csv
ok $? "its array of 3 shards and the merge job give the single-run CSV"

# a problem file = the command with the same flags, to the last digit
same() {  # same TASK JSON-KEY "FLAGS" "INI LINES"
    local t=$1 key=$2 flags=$3 lines=$4
    local noplot="--plot none"   # passive and collocate plot by default
    [ "$t" = forward ] || [ "$t" = track ] && noplot=""
    # shellcheck disable=SC2086
    "$exe" "$t" --quiet $flags $noplot --out "cli_$t.mot" --summary "cli_$t.json" > /dev/null 2>&1
    printf '[problem]\ntask = %s\n[%s]\n%b\n' "$t" "$t" "$lines" > "eq_$t.ini"
    "$exe" run "eq_$t.ini" --quiet --summary "run_$t.json" > /dev/null 2>&1
    a=$(json "cli_$t.json" "$key"); b=$(json "run_$t.json" "$key")
    [ -n "$a" ] && [ "$a" = "$b" ]; ok $? "swingopt run [$t] = swingopt $t $flags: $key $a = $b"
}
same passive objective "--ligament knee --ligament-k 8 --ligament-limit 5 --grid 5 --bounds -800,800" \
    "ligament = knee\nligament-k = 8\nligament-limit = 5\ngrid = 5\nbounds = -800,800"
same collocate objective "--nodes 31 --track-weight 1e4 --scheme trapezoidal --ligament knee" \
    "nodes = 31\ntrack-weight = 1e4\nscheme = trapezoidal\nligament = knee"
same track rms_error_deg.hip_angle "--bandwidth 4 --damping 0.7 --torques sampled --init-vel-offset hip=20" \
    "bandwidth = 4\ndamping = 0.7\ntorques = sampled\ninit-vel-offset = hip=20"
same forward max_error_deg.knee_angle "--torques sampled --prescribe ankle --rtol 1e-9" \
    "torques = sampled\nprescribe = ankle\nrtol = 1e-9"

# the shipped problem files all run
for f in inverse forward passive track collocate; do
    "$exe" run "$src/problems/$f.ini" --quiet --set "$f.out=$f.mot" --set "$f.plot=none" --set "$f.summary=$f.json"
    ok $? "problems/$f.ini runs"
done
[ "$(json passive.json status)" = converged ]; ok $? "problems/passive.ini converges"
"$exe" run --keys passive | grep -q "ligament-limit = DEG"; ok $? "run --keys lists a task's keys"
for f in sweep_foot_mass sweep_track_weight sweep_landscape; do
    (cd "$src" && "$exe" sweep "problems/$f.ini" --dry-run > "$tmp/$f.txt"); ok $? "problems/$f.ini reads and checks"
done
# issue 17 item 2: collocation (Ipopt) points run in worker processes with
# --jobs > 1; the CSV is byte-identical to --jobs 1, and a worker killed
# with SIGKILL is a failed point saying so, not a hung sweep
cat > coll.ini <<'EOF'
[sweep]
weight = list 1e2, 1e3, 1e4, 1e5, 1e6, 1e7
[problem]
task = collocate
[collocate]
nodes = 41
track-weight = ${weight}
free = hip,knee
plot = none
EOF
"$exe" sweep coll.ini --jobs 1 --out c1.csv --quiet --no-plot > /dev/null; r1=$?
"$exe" sweep coll.ini --jobs 2 --out c2.csv --quiet --no-plot > /dev/null; r2=$?
[ $r1 -eq 0 ] && [ $r2 -eq 0 ] && [ "$(rows c1.csv)" -eq 6 ] && [ "$(grep -c ',ok,' c1.csv)" -eq 6 ]
ok $? "collocation sweep with --jobs 1 and --jobs 2 (6 points, all ok)"
cmp -s c1.csv c2.csv; ok $? "collocation: --jobs 1 and --jobs 2 (worker processes) byte-identical"
"$exe" sweep coll.ini --jobs 2 --out ck.csv --quiet --no-plot > /dev/null 2>&1 &
pid=$!
child=""
for _ in $(seq 1 200); do
    child=$(pgrep -P $pid | head -1)
    [ -n "$child" ] && break
    sleep 0.02
done
[ -n "$child" ]; ok $? "--jobs 2 on a collocation sweep starts worker processes"
[ -n "$child" ] && kill -KILL "$child"
wait $pid; r=$?
nfail=$(grep -c ',failed,' ck.csv 2>/dev/null)
[ $r -eq 0 ] && [ "$(rows ck.csv)" -eq 6 ] && [ "$nfail" -eq 1 ] \
    && grep ',failed,' ck.csv | grep -q "killed by signal 9"
ok $? "a worker killed with SIGKILL: the sweep completes, its point failed with the signal named"
# every other row is the uninterrupted run's
failed_ix=$(grep ',failed,' ck.csv | cut -d, -f1)
[ "$(grep -v ',failed,' ck.csv | tail -n +3)" = "$(grep -v "^$failed_ix," c1.csv | tail -n +3)" ]
ok $? "the other 5 rows equal --jobs 1's"
done_testing
