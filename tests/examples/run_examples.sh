#!/usr/bin/env bash
# The programs of examples/ built as a user builds them, with
# `cc prog.c $(pkg-config --cflags --libs swingopt)`, against the build's
# uninstalled swingopt.pc (BUILD/meson-uninstalled), and run:
#   run_examples.sh SRCDIR BUILD SWINGOPT CC        (TAP output)
# SANITIZE_FLAGS (sanitizer builds) are added to every compile.
set -u
src=$1; build=$2; so=$3; cc=$4
export PKG_CONFIG_PATH="$build/meson-uninstalled${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cflags="-std=c11 -Wall -Wextra -Werror -pedantic ${SANITIZE_FLAGS:-}"
n=0; fail=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
bad() { n=$((n + 1)); fail=$((fail + 1)); echo "not ok $n - $1"; [ -f "$work/log" ] && sed 's/^/# /' "$work/log" | head -20; }
# |a - b| <= tol
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }

for p in inverse_dynamics passive_search; do
    # shellcheck disable=SC2046
    if $cc $cflags "$src/examples/$p.c" $(pkg-config --cflags --libs swingopt) -lm \
        -Wl,-rpath,"$build" -o "$work/$p" > "$work/log" 2>&1; then ok "$p builds with pkg-config --cflags --libs swingopt"
    else bad "$p builds with pkg-config --cflags --libs swingopt"; fi
done
# the static library: the same program with no libswingopt.so needed
# shellcheck disable=SC2046
if $cc $cflags "$src/examples/inverse_dynamics.c" $(pkg-config --cflags swingopt) \
    $(pkg-config --static --libs swingopt | sed 's/-lswingopt/-l:libswingopt.a/') -lm \
    -o "$work/inverse_static" > "$work/log" 2>&1 && ! ldd "$work/inverse_static" | grep -q libswingopt; then
    ok "inverse_dynamics links the static libswingopt.a (pkg-config --static)"
else bad "inverse_dynamics links the static libswingopt.a (pkg-config --static)"; fi

# inverse dynamics of the shipped swing: RMS and peak of the hip and knee
# torques equal those of `swingopt inverse` (the task layer, written to a
# motion file with 10 significant digits, then read back here by awk)
cd "$work" || exit 1
"$so" inverse --data "$src/data/gait_swing.mot" --out "$work/inv.mot" --plot none > /dev/null 2>&1
cli=$(awk -F'\t' '/^endheader/ { h = 1; next }
    h == 1 { for (i = 1; i <= NF; i++) c[$i] = i; h = 2; next }
    h == 2 { for (j = 0; j < 2; j++) { x = $(c[j ? "knee_angle_torque" : "hip_angle_torque"]); s[j] += x * x;
             if ((x < 0 ? -x : x) > (p[j] < 0 ? -p[j] : p[j])) p[j] = x } n++ }
    END { printf "%.6f %.6f %.6f %.6f", sqrt(s[0] / n), p[0], sqrt(s[1] / n), p[1] }' "$work/inv.mot")
for prog in inverse_dynamics inverse_static; do
    "./$prog" "$src/data/gait_swing.mot" > "$work/inv.txt" 2> "$work/log"
    rc=$?
    got=$(awk '$1 == "hip_angle" { h = $2 " " $3 } $1 == "knee_angle" { k = $2 " " $3 } END { print h, k }' "$work/inv.txt")
    read -r a1 a2 a3 a4 <<< "$got"; read -r b1 b2 b3 b4 <<< "$cli"
    # the README's built-in figures (30.4 / 16.1 N m RMS) and the CLI's file to 1e-6 N m
    if [ $rc = 0 ] && near "$a1" 30.43 0.01 && near "$a3" 16.07 0.01 && near "$a1" "$b1" 1e-6 &&
       near "$a2" "$b2" 1e-6 && near "$a3" "$b3" 1e-6 && near "$a4" "$b4" 1e-6; then
        ok "$prog: hip RMS $a1 peak $a2, knee RMS $a3 peak $a4 N m = swingopt inverse ($cli)"
    else cat "$work/inv.txt" >> "$work/log"; bad "$prog: hip/knee RMS, peak $got against swingopt inverse $cli (rc $rc)"; fi
done
"./inverse_dynamics" "$work/missing.mot" > /dev/null 2> "$work/err"; rc=$?
if [ $rc = 1 ] && grep -q "missing.mot" "$work/err"; then ok "inverse_dynamics on a missing file: exit 1, message names it"
else bad "inverse_dynamics on a missing file: rc $rc, $(cat "$work/err")"; fi

# the passive search with custom options: a derivative-free local
# algorithm on a finer grid, one thread, finds the optimum of the default
# gradient search (185.0 / -349.6 deg/s, RMS 6.24 / 11.43 deg, README);
# its step test is 2e-3 rad/s = 0.11 deg/s, hence 0.3 deg/s
for args in "" "algorithm=LN_BOBYQA grid=9 threads=1"; do
    # shellcheck disable=SC2086
    ./passive_search $args > "$work/pas.txt" 2> "$work/log"; rc=$?
    read -r hip knee <<< "$(awk '/^initial speed/ { print $4, $6 }' "$work/pas.txt")"
    read -r eh ek <<< "$(awk '/^RMS error/ { print $4, $6 }' "$work/pas.txt")"
    if [ $rc = 0 ] && near "${hip:-x}" 185.0 0.3 && near "${knee:-x}" -349.6 0.3 && near "${eh:-x}" 6.24 0.02 &&
       near "${ek:-x}" 11.43 0.02; then ok "passive_search ${args:-(defaults)}: $hip / $knee deg/s, RMS $eh / $ek deg"
    else cat "$work/pas.txt" >> "$work/log"; bad "passive_search ${args:-(defaults)}: $hip / $knee deg/s, RMS $eh / $ek (rc $rc)"; fi
done
./passive_search grid=1 > /dev/null 2> "$work/err"; rc=$?
if [ $rc = 1 ] && grep -q "grid" "$work/err"; then ok "passive_search grid=1: refused by so_passive_option ($(head -1 "$work/err"))"
else bad "passive_search grid=1: rc $rc, $(cat "$work/err")"; fi
echo "1..$n"
[ $fail -eq 0 ]
