#!/usr/bin/env bash
# The bad-input catalogue: every case of cases.txt runs swingopt on a bad
# file or flag and must
#   - exit with the expected code (2 for bad input, 1 for a numerical
#     failure such as an integrator that gives up),
#   - print exactly one message on stderr (the "(see swingopt CMD --help)"
#     hint of a usage error aside) that matches the case's regex, which names
#     the file, the line where there is one, and the problem,
#   - leave the files it would write untouched: each case runs in a fresh
#     directory in which every output the command could write (the values of
#     --out, --summary, --plot, --dat and the commands' default outputs) is
#     created beforehand with known content; afterwards every file is
#     unchanged and no file or directory has appeared (no temporary files).
# An exit code written "2 bug" marks a case that fails because of a known bug
# in code that is still being written elsewhere: it runs, and a failure is
# reported as a TAP skip naming the bug (so the catalogue stays honest
# without failing the suite); once fixed it passes like any other case.
# Inputs are the committed files in files/ (seen by each case as in/) and a
# few large ones generated here (gen/).  A token @gen/NAME in a command line
# is replaced by the contents of gen/NAME (for very long arguments).
#
#   run_cases.sh [CASES_FILE] [ID_REGEX]
# Prints TAP, then the count and pass rate.
set -u
export LC_ALL=C
. "$(dirname "$0")/../cli/tap.sh"
exe=${SWINGOPT_EXE:?set SWINGOPT_EXE to the swingopt program}
here=$(cd "$(dirname "$0")" && pwd)
cases=${1:-$here/cases.txt}
only=${2:-}
# valgrind or another wrapper, if wanted: SWINGOPT_WRAP="valgrind -q ..."
read -ra wrap <<< "${SWINGOPT_WRAP:-}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# ---- large inputs, generated --------------------------------------------
gen=$tmp/gen
mkdir -p "$gen"
python3 - "$gen" "$here/files" <<'PY'
import os, sys
g, files = sys.argv[1], sys.argv[2]
def w(name, text):
    with open(os.path.join(g, name), "w") as f:
        f.write(text)
rows = open(os.path.join(files, "no_torques.mot")).read().split("\n")
head = rows[:rows.index("endheader") + 2]          # header and labels
data = [r for r in rows[len(head):] if r.strip()]
# a data row of 2 MB (200,000 fields)
w("long_row.mot", "\n".join(head + data[:3] + ["\t".join(["1.5"] * 200000)] + data[4:]) + "\n")
# one field of a million digits: overflows to infinity
w("long_field.mot", "\n".join(head + data[:2] + [data[2].replace("\t", "\t" + "9" * 1000000, 1)] + data[3:]) + "\n")
# a label line of 100,000 labels
labels = "\t".join(["time"] + ["c%d" % i for i in range(100000)])
w("long_labels.mot", "\n".join(head[:-1] + [labels] + data) + "\n")
# 200 labels, two of them equal (columns 150 and 170), then one row
labs = ["time"] + ["c%d" % i for i in range(1, 200)]
labs[169] = "c149"
w("dup_wide.sto", "wide\nversion=1\ninDegrees=yes\nendheader\n" + "\t".join(labs) + "\n" +
  "\t".join(["0"] * 200) + "\n")
# 100,000 good .dat rows, the last one truncated
dat = []
for k in range(100000):
    t = k * 1e-4
    dat.append("%.4f 0.9 0.96 0.8 %.6f -40.5 -13.0" % (t, 10 * (t - 5)))
dat[-1] = " ".join(dat[-1].split()[:4])
w("huge_truncated.dat", "\n".join(dat) + "\n")
# .sd: one statement with 100,000 numbers on one line, one token of 1 MB,
# and 40 bodies (more than the 32 a model may have)
sd = open(os.path.join(files, "zero_mass.sd")).read().replace("mass = 0", "mass = 7.76")
w("long_line.sd", sd.replace("gravity = 0 -9.81 0", "gravity = " + " 0" * 100000))
w("long_token.sd", sd.replace("body = tibia", "body = " + "t" * 1000000))
chain = ["gravity = 0 -9.81 0"]
for i in range(40):
    chain.append("body = b%d inb = %s joint = pin\nmass = 1\ninertia = 1 1 1\n"
                 "bodytojoint = 0 0.1 0\ninbtojoint = 0 -0.1 0\npin = 0 0 1" % (i, "ground" if i == 0 else "b%d" % (i - 1)))
w("many_bodies.sd", "\n".join(chain) + "\n")
# problem file: a line longer than inih takes
w("long_line.ini", "[problem]\ntask = inverse\n; " + "x" * 10000 + "\n")
# issue 13.7: a problem file over the 4 MiB limit of problem files
w("p13_big.ini", "[problem]\ntask = inverse\n" + ("; " + "x" * 1000 + "\n") * 5000)
# a very long command-line value
w("long_map", "hip_angle=" + "h" * 100000)
# hostile (issues 13/14, session 5): file names longer than a file name
# option holds (they were cut and another file written), an XML document
# nested 100,000 deep
w("long_out", "d/" * 600 + "x.mot")
w("long_summary", "d/" * 600 + "x.json")
w("long_dir", "d/" * 600 + "lab")
w("deep.osim", '<?xml version="1.0"?>\n<OpenSimDocument Version="40000">' + "<a>" * 100000 +
  "</a>" * 100000 + "</OpenSimDocument>\n")
PY

# outputs every case pre-creates (the commands' default output paths)
defaults=(results/inv_swing.mot results/for_swing.mot results/for_pass_swing.mot
          results/for_pass_swing.png results/track_swing.mot results/leg_model_scaled.sd
          results/collocate_swing.mot data/gait_swing.mot data/gait_swing.dat)

snapshot() {  # every file with its checksum, and every directory
    (cd "$1" && {
        find . -mindepth 1 \( -path ./in -o -path ./gen \) -prune -o -type f -exec md5sum {} +
        find . -mindepth 1 \( -path ./in -o -path ./gen \) -prune -o -printf '%p %M %l\n'
    } | sort)
}

total=0 passed=0 bugs=0
while IFS= read -r line || [ -n "$line" ]; do
    case "$line" in ''|'#'*) continue ;; esac
    # id | exit | regex | command line
    id=${line%% | *}; rest=${line#* | }
    want=${rest%% | *}; rest=${rest#* | }
    regex=${rest%% | *}; cmdline=${rest#* | }
    id=${id// /}
    known_bug=0
    case "$want" in *bug*) known_bug=1; want=${want%% *} ;; esac
    if [ -n "$only" ] && ! [[ "$id" =~ $only ]]; then continue; fi
    total=$((total + 1))
    case "$cmdline" in *'$'*|*'`'*)
        ok 1 "$id: command line must not hold \$ or backquotes"; continue ;;
    esac
    # "SETUP ;; ARGS": shell commands run in the case directory after the
    # outputs are pre-created and before the snapshot (copies of inputs,
    # links, directories; issue 13.1-4)
    setup=""
    case "$cmdline" in *' ;; '*) setup=${cmdline%% ;; *}; cmdline=${cmdline#* ;; } ;; esac
    eval "args=($cmdline)"
    for i in "${!args[@]}"; do
        case "${args[$i]}" in @gen/*) args[$i]=$(cat "$gen/${args[$i]#@gen/}") ;; esac
    done
    dir=$tmp/case/$id
    mkdir -p "$dir"
    ln -s "$here/files" "$dir/in"
    ln -s "$gen" "$dir/gen"
    outs=("${defaults[@]}")
    for ((i = 0; i + 1 < ${#args[@]}; i++)); do
        case "${args[$i]}" in
        --out|--summary|--plot|--dat) outs+=("${args[$((i + 1))]}") ;;
        --out=*|--summary=*|--plot=*) outs+=("${args[$i]#*=}") ;;
        esac
    done
    for f in "${outs[@]}"; do
        # a name that is a directory's ("d/", "d/."): nothing to pre-create
        case "$f" in none|in/*|gen/*|/*|*/|*/.) continue ;; esac
        case "$f" in */*) [ -d "$dir/${f%/*}" ] || mkdir -p "$dir/${f%/*}" ;; esac
        printf 'known content of %s before case %s\n' "$f" "$id" > "$dir/$f"
    done
    if [ -n "$setup" ] && ! (cd "$dir" && eval "$setup"); then
        ok 1 "$id: setup failed: $setup"; continue
    fi
    before=$(snapshot "$dir")
    (cd "$dir" && umask 022 && exec timeout 120 "${wrap[@]}" "$exe" "${args[@]}") \
        > "$tmp/$id.out" 2> "$tmp/$id.err" < /dev/null
    got=$?
    after=$(snapshot "$dir")
    # one message: the usage hint and warnings (the data's own, e.g. a
    # swing close to the trial's ends) are not the error
    msgs=$(grep -av '^(see swingopt .* --help)$' "$tmp/$id.err" | grep -av '^swingopt [a-z]*: warning: ' | grep -ac .)
    first=$(grep -av '^(see swingopt .* --help)$' "$tmp/$id.err" | grep -av '^swingopt [a-z]*: warning: ' | head -1 | cut -c1-400)
    why=""
    [ "$got" -eq "$want" ] || why="$why exit $got, want $want;"
    [ "$msgs" -eq 1 ] || why="$why $msgs stderr lines, want 1;"
    grep -aEq -- "$regex" "$tmp/$id.err" || why="$why stderr does not match /$regex/;"
    # bad input says nothing on stdout (a failed run may report on stdout first)
    [ "$want" -ne 2 ] || [ ! -s "$tmp/$id.out" ] || why="$why stdout not empty ($(head -c 100 "$tmp/$id.out"));"
    if [ "$before" != "$after" ]; then
        why="$why files changed: $(diff <(echo "$before") <(echo "$after") | grep '^[<>]' | tr '\n' ' ' | cut -c1-300);"
    fi
    if [ -z "$why" ]; then
        passed=$((passed + 1))
        ok 0 "$id (exit $got): $first"
    elif [ "$known_bug" -eq 1 ]; then
        bugs=$((bugs + 1))
        skip "$id: known bug (reported):$why"
    else
        ok 1 "$id:$why"
        sed 's/^/#   stderr: /' "$tmp/$id.err" | head -5
    fi
done < "$cases"
pct=$(python3 -c "print('%.1f' % (100.0 * $passed / max($total, 1)))")
echo "# bad-input catalogue: $passed of $total cases passed ($pct %)$([ "$bugs" -gt 0 ] && echo ", $bugs skipped as known bugs")"
[ "$total" -ge 1 ] || ok 1 "the catalogue has cases"
done_testing
