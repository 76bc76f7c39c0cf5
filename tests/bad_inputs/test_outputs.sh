#!/usr/bin/env bash
# Issue 13.1-4: how outputs are written.
#   - symlinks planted at every plausible temporary name (the old
#     OUT.tmp.PID and .part-PID-K-OUT names for the next pids, and links
#     that point outside) are never followed: the files they point to stay
#     byte-identical, the links stay links;
#   - an output whose directory entry is a symlink to a file elsewhere is
#     replaced by a regular file; the file elsewhere is untouched;
#   - outputs get mode 0666 less the umask (mkstemps gives 0600);
#   - a FIFO output is written in place (not renamed over);
#   - --out /dev/full: exit 4, "No space left on device", /dev/full stays a
#     device; with a figure and a summary written beside it, neither;
#   - a small tmpfs (mounted in a private mount namespace; skipped with a
#     message when mounting is not allowed) filled up: exit 4 and every
#     pre-existing output unchanged, no temporary file; read-only: exit 4.
set -u
export LC_ALL=C
. "$(dirname "$0")/../cli/tap.sh"
exe=${SWINGOPT_EXE:?set SWINGOPT_EXE to the swingopt program}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
umask 022

sums() { (cd "$1" && find . -type f -exec md5sum {} + | sort); }
links() { (cd "$1" && find . -type l -printf '%p -> %l\n' | sort); }
temps() { find "$1" -name '.so-*' -o -name '*.tmp.*' -o -name '.part-*' | sort; }

# ---- planted symlinks ----------------------------------------------------
mkdir -p outside work
for i in 1 2 3; do printf 'victim %d\n' "$i" > "outside/victim$i"; done
before_out=$(sums outside)
next=$(cat /proc/sys/kernel/ns_last_pid 2>/dev/null || echo 1000)
for ((p = next; p < next + 300; p++)); do
    ln -s ../outside/victim1 "work/o.mot.tmp.$p"
    ln -s ../outside/victim2 "work/.part-$p-0-o.mot"
    ln -s ../outside/victim3 "work/o.json.tmp.$p"
    ln -s ../outside/victim3 "work/.part-$p-1-o.json"
done
# a temporary name of the new form: a link there must not be used either
ln -s ../outside/victim1 work/.so-XXXXXX-o.mot
nlinks=$(find work -type l | wc -l)
"$exe" inverse --quiet --plot none --out work/o.mot --summary work/o.json
rc=$?
[ $rc -eq 0 ] && [ -f work/o.mot ] && [ ! -L work/o.mot ] && [ -f work/o.json ]; ok $? "planted links: inverse writes its outputs (exit $rc)"
[ "$(sums outside)" = "$before_out" ]; ok $? "planted links: the $nlinks files they point to are unchanged"
[ "$(find work -type l | wc -l)" -eq "$nlinks" ] && [ "$(find work -type f | wc -l)" -eq 2 ]
ok $? "planted links: every link is still a link, no other file appeared"

# ---- an output that is a symlink to a file elsewhere ------------------------
mkdir -p w2
printf 'elsewhere\n' > outside/target.mot
ln -s ../outside/target.mot w2/o.mot
before_out=$(sums outside)
"$exe" inverse --quiet --out w2/o.mot
rc=$?
[ $rc -eq 0 ] && [ -f w2/o.mot ] && [ ! -L w2/o.mot ] && grep -q '^endheader' w2/o.mot
ok $? "a symlink as the output's entry is replaced by the output (exit $rc)"
[ "$(sums outside)" = "$before_out" ]; ok $? "the file the link pointed to is unchanged"

# ---- modes from the umask ---------------------------------------------------
for m in 022 027 077 000; do
    rm -rf w3 && mkdir w3
    (umask $m && "$exe" inverse --quiet --out w3/o.mot --summary w3/o.json)
    want=$(printf '%o' $((0666 & ~8#$m)))
    got=$(stat -c '%a' w3/o.mot)/$(stat -c '%a' w3/o.json)
    [ "$got" = "$want/$want" ]; ok $? "umask $m: outputs have mode $want (got $got)"
done

# ---- a FIFO output is written in place -----------------------------------------
mkdir -p w4 && mkfifo w4/s.json
(cat w4/s.json > w4/got.json) &
reader=$!
timeout 60 "$exe" inverse --quiet --out w4/o.mot --summary w4/s.json
rc=$?
wait $reader
[ $rc -eq 0 ] && [ -p w4/s.json ] && python3 -c 'import json,sys; json.load(open(sys.argv[1]))' w4/got.json
ok $? "a FIFO output is written in place and stays a FIFO (exit $rc)"
[ -z "$(temps w4)" ]; ok $? "no temporary file beside the FIFO"

# ---- /dev/full -----------------------------------------------------------------
if [ -c /dev/full ]; then
    "$exe" inverse --quiet --out /dev/full 2> err.txt
    rc=$?
    [ $rc -eq 4 ] && grep -q 'No space left on device' err.txt && [ -c /dev/full ]
    ok $? "--out /dev/full: exit $rc (want 4), $(head -1 err.txt)"
    # a temporary of this output would be named .so-XXXXXX-full; other
    # tests running at the same time may have their own beside /dev/null
    ls -a /dev | grep -q '^\.so-.*-full$' ; [ $? -ne 0 ]; ok $? "no temporary file for /dev/full in /dev"
    "$exe" model --out /dev/full 2> err.txt
    rc=$?
    [ $rc -eq 4 ] && grep -q 'No space left on device' err.txt; ok $? "model --out /dev/full: exit $rc (want 4)"
    # plotfast (issue 17 item 4): the output and the summary are written in
    # a thread while the figure is drawn; the output's failure still stops
    # everything: its message, and neither the figure nor the summary
    mkdir -p wfull
    "$exe" passive --quiet --out /dev/full --summary wfull/s.json --plot wfull/p.png 2> err.txt
    rc=$?
    [ $rc -eq 4 ] && grep -q '/dev/full.*No space left on device' err.txt && [ -z "$(ls -A wfull)" ]
    ok $? "passive --out /dev/full with a figure and a summary: exit $rc (want 4), no other output, $(head -1 err.txt)"
else
    skip "/dev/full is not a character device here"
    skip "/dev/full is not a character device here"
    skip "/dev/full is not a character device here"
    skip "/dev/full is not a character device here"
fi

# ---- a file size limit (ulimit -f): the figure cut short --------------------------
# PLplot's devices do not check their writes; a figure that cannot be
# written whole is an error (exit 4), and nothing is renamed into place.
# 48 KB holds passive's motion file (31 KB) but not its SVG (~118 KB); 8 KB
# not the PDF of a torque plot (~12 KB, cairo's PDF device)
mkdir -p fsz && printf 'old\n' | tee fsz/a.mot fsz/a.svg fsz/b.pdf > /dev/null
"$exe" inverse --quiet --out fsz/inv.mot --plot none
(trap '' XFSZ; ulimit -f 48; exec "$exe" passive --quiet --out fsz/a.mot --plot fsz/a.svg) 2> err.txt
rc=$?
[ $rc -eq 4 ] && grep -q "fsz/a.svg: cannot write: " err.txt && [ "$(cat fsz/a.mot)" = old ] &&
    [ "$(cat fsz/a.svg)" = old ] && [ -z "$(ls -A fsz | grep '^\.so-')" ]
ok $? "file size limit, passive's SVG: exit $rc (want 4), the old files kept, no temporary: $(head -1 err.txt)"
(trap '' XFSZ; ulimit -f 8; exec "$exe" plot --quiet fsz/inv.mot --out fsz/b.pdf) 2> err.txt
rc=$?
[ $rc -eq 4 ] && grep -q "fsz/b.pdf: cannot write: the file was cut short" err.txt &&
    [ "$(cat fsz/b.pdf)" = old ] && [ -z "$(ls -A fsz | grep '^\.so-')" ]
ok $? "file size limit, a PDF: exit $rc (want 4), the old file kept, no temporary: $(head -1 err.txt)"

# ---- a small file system, full and read-only ----------------------------------
inner=$tmp/inner.sh
cat > "$inner" <<'IN'
set -u
exe=$1 dir=$2
res() { if [ "$1" -eq 0 ]; then echo "PASS $2"; else echo "FAIL $2"; fi; }
mount -t tmpfs -o size=256k tmpfs "$dir" || { echo "NOMOUNT"; exit 0; }
cd "$dir" || exit 1
sums() { find . -type f -exec md5sum {} + | sort; }
printf 'old out\n' > o.mot; printf 'old summary\n' > o.json; printf 'old plot\n' > o.png
# fill all but ~60 KB: o.mot (31 KB) fits, the figure (~100 KB) does not
avail=$(df -k --output=avail . | tail -1)
head -c $(( (avail - 60) * 1024 )) /dev/zero > filler 2>/dev/null
before=$(sums)
"$exe" passive --quiet --out o.mot --summary o.json --plot o.png 2> ../err.txt
rc=$?
res $(( rc != 4 )) "full tmpfs: exit $rc (want 4): $(head -1 ../err.txt)"
grep -q 'No space left on device' ../err.txt; res $? "full tmpfs: the message says no space left"
[ "$(sums)" = "$before" ]; res $? "full tmpfs: every pre-existing output unchanged (all or nothing)"
[ -z "$(find . -name '.so-*')" ]; res $? "full tmpfs: no temporary file left"
# the default figure, an SVG written by PLplot's own device, which does not
# check its writes: the file cut short is found (session 8)
printf 'old svg\n' > o.svg
before=$(sums)
"$exe" passive --quiet --out o.mot --summary o.json 2> ../err.txt
rc=$?
res $(( rc != 4 )) "full tmpfs, default SVG figure: exit $rc (want 4): $(head -1 ../err.txt)"
[ "$(sums)" = "$before" ] && [ -z "$(find . -name '.so-*')" ]
res $? "full tmpfs, default SVG figure: every pre-existing output unchanged, no temporary file"
rm -f filler
mount -o remount,ro "$dir"
"$exe" inverse --quiet --out o.mot 2> ../err.txt
rc=$?
res $(( rc != 4 )) "read-only tmpfs: exit $rc (want 4): $(head -1 ../err.txt)"
grep -q 'Read-only file system' ../err.txt; res $? "read-only tmpfs: the message says read-only"
cd /; umount "$dir"
IN
mkdir -p mnt
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
    how=(unshare -m)
elif unshare -rm true 2>/dev/null; then
    how=(unshare -rm)
else
    how=()
fi
if [ ${#how[@]} -eq 0 ]; then
    for i in 1 2 3 4 5 6 7 8; do skip "no private mount namespace (unshare -m / -rm not allowed): tmpfs test not run"; done
else
    out=$("${how[@]}" bash "$inner" "$exe" "$tmp/mnt" 2>&1)
    if grep -q NOMOUNT <<< "$out"; then
        for i in 1 2 3 4 5 6 7 8; do skip "mounting a tmpfs is not allowed here: tmpfs test not run"; done
    else
        while IFS= read -r line; do
            case "$line" in
            PASS*) ok 0 "${line#PASS }" ;;
            FAIL*) ok 1 "${line#FAIL }" ;;
            esac
        done <<< "$out"
    fi
fi
done_testing
