#!/usr/bin/env bash
# Golden outputs: run every case of cases.txt and compare what it writes
# (files and stdout) with expected/NAME/, after masking wall-clock times.
#   golden.sh SWINGOPT SRCDIR            compare (the test; TAP output)
#   golden.sh SWINGOPT SRCDIR --record   write expected/ (done once, by the
#                                        version before the redesign)
set -u
so=$(readlink -f "$1"); src=$(readlink -f "$2"); mode=${3:-compare}
here="$src/tests/golden"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
# wall-clock figures: "1.234 s", "56.7 ms", JSON *_seconds and *_ms keys
mask() {
    sed -E -e 's/[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)? (s|ms)([,;)]|$| )/<T> \3\4/g' \
           -e 's/("[a-z_]*(seconds|_ms)"[[:space:]]*:[[:space:]]*)[-0-9.eE+]+/\1<T>/g' \
           -e 's/(wall_seconds|seconds)([,=])[-0-9.eE+]+/\1\2<T>/g' \
           -e 's/\| (ok|not_converged|failed|interrupted|skipped) \| [0-9.]+ \|/| \1 | <T> |/' \
           -e 's/<td>(ok|not_converged|failed|interrupted|skipped)<\/td><td class="n">[0-9.]+</<td>\1<\/td><td class="n"><T></' "$1"
}
n=0; fail=0
while IFS='|' read -r name args; do
    name=$(echo "$name" | sed -E "s/^[[:space:]]+|[[:space:]]+$//g"); [ -z "$name" ] && continue
    case "$name" in \#*) continue ;; esac
    d="$work/$name"; mkdir -p "$d"; cp -r "$src/problems" "$src/data" "$d/"
    # cases on the real swing need it prepared first
    case "$args" in *results/real/swing1.mot*) case "$name" in prepare*) ;; *)
        (cd "$d" && "$so" prepare --kinematics data/opensim-gait10dof/subject01_walk_IK.mot \
            --grf data/opensim-gait10dof/subject01_walk_grf.mot --side r --swing 1 \
            --out results/real/swing1.mot >/dev/null 2>&1; rm -f results/real/swing1.dat.keep) ;; esac ;; esac
    pre=$(cd "$d" && find . -type f | sort)
    args=${args//\$D/data/opensim-gait10dof}
    (cd "$d" && eval "\"$so\" $args" > "$d/.stdout" 2> "$d/.stderr"; echo $? > "$d/.rc")
    out="$work/out.$name"; mkdir -p "$out"
    (cd "$d" && find . -type f ! -name '.stderr' | sort) | while read -r f; do
        case "$f" in ./problems/*|./data/*) continue ;; esac
        if echo "$pre" | grep -qxF "$f" && [ "$f" != ./results/real/swing1.mot ]; then continue; fi
        mkdir -p "$out/$(dirname "$f")"
        case "$f" in
        *.png|*.pdf|*.svg) sha256sum < "$d/$f" | cut -d' ' -f1 > "$out/$f.sha256" ;;
        *) mask "$d/$f" > "$out/$f" ;;
        esac
    done
    if [ "$mode" = --record ]; then
        rm -rf "$here/expected/$name"; mkdir -p "$here/expected"; cp -r "$out" "$here/expected/$name"
        echo "recorded $name (rc $(cat "$d/.rc"))"
        continue
    fi
    n=$((n + 1))
    # -Dnative=true (SWINGOPT_NATIVE=1): numbers to numdiff.py's stated
    # tolerance instead of digit for digit
    if [ "${SWINGOPT_NATIVE:-0}" = 1 ]; then cmpr() { python3 "$here/numdiff.py" "$1" "$2"; }
    else cmpr() { diff -r "$1" "$2"; }; fi
    if cmpr "$here/expected/$name" "$out" > "$work/diff.$name" 2>&1; then
        echo "ok $n - $name"
    else
        fail=$((fail + 1)); echo "not ok $n - $name"; head -40 "$work/diff.$name" | sed 's/^/# /'
    fi
done < "$here/cases.txt"
[ "$mode" = --record ] && exit 0
echo "1..$n"
[ $fail -eq 0 ]
