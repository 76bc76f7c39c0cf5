#!/usr/bin/env bash
# Every command of the README's ```sh blocks, in order, verbatim, in one
# shell (so D=... carries over), from the root of a fresh copy of the
# repository (the tracked files only: no results/, no build/), with the
# build's swingopt first on the PATH and its uninstalled swingopt.pc on
# PKG_CONFIG_PATH: what the quick start's `meson install` provides.
#   run_readme.sh SRCDIR SWINGOPT BUILD_ROOT        (TAP output)
# Skipped, with the reason in the TAP line: the quick start itself
# (`bash scripts/quickstart.sh [test]`: it installs packages with apt and
# builds, i.e. made the build this test runs in; running it here would
# recurse into this test), and any command marked `# readme-test: skip
# (REASON)` in the README (commands that need a cluster).
set -u
src=$(cd "$1" && pwd); so=$(readlink -f "$2"); build=$(cd "$3" && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
repo="$work/repo"; mkdir -p "$repo" "$work/bin"
if git -C "$src" rev-parse --git-dir > /dev/null 2>&1; then
    git -C "$src" ls-files -z | tar -C "$src" --null -T - -cf - | tar -C "$repo" -xf -
else
    (cd "$src" && tar --exclude='./build*' --exclude='./results/*' -cf - .) | tar -C "$repo" -xf -
fi
ln -s "$so" "$work/bin/swingopt"
export PATH="$work/bin:$PATH"
export PKG_CONFIG_PATH="$build/meson-uninstalled${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
export LD_LIBRARY_PATH="$build${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
# one command per record (continued lines kept together), NUL-separated
python3 - "$repo/README.md" > "$work/commands" <<'PY'
import sys
text = open(sys.argv[1]).read().split('\n')
cmds, inblock, cur = [], False, ''
for line in text:
    if line.startswith('```'):
        inblock = line.strip() == '```sh'
        continue
    if not inblock:
        continue
    if cur:
        cur += '\n' + line
    else:
        if not line.strip() or line.lstrip().startswith('#'):
            continue
        cur = line
    # a command goes on after a trailing backslash, && , || or |
    if not line.rstrip().endswith(('\\', '&&', '||', '|')):
        cmds.append(cur)
        cur = ''
sys.stdout.write(''.join(c + '\0' for c in cmds))
PY
cd "$repo" || exit 1
n=0; fail=0
while IFS= read -r -d '' cmd; do
    n=$((n + 1))
    short=$(printf '%s' "$cmd" | tr -s ' \n\\' ' ' | cut -c1-110)
    case "$cmd" in
    "bash scripts/quickstart.sh"*)
        echo "ok $n - $short # SKIP the quick start itself: installs packages with apt and builds (made this build; would recurse into this test)"
        continue ;;
    *"readme-test: skip"*)
        echo "ok $n - $short # SKIP ${cmd##*readme-test: skip}"; continue ;;
    esac
    t0=$(date +%s.%N)
    eval "$cmd" < /dev/null > "$work/out" 2>&1; rc=$?
    dt=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    if [ $rc -eq 0 ]; then
        echo "ok $n - $short (${dt} s)"
    else
        fail=$((fail + 1)); echo "not ok $n - $short (exit $rc)"; tail -15 "$work/out" | sed 's/^/# /'
    fi
done < "$work/commands"
# the test can fail: at least the lab's and the real trial's commands ran
[ $n -ge 15 ] || { n=$((n + 1)); fail=$((fail + 1)); echo "not ok $n - only $((n - 1)) commands found in README.md"; }
echo "1..$n"
[ $fail -eq 0 ]
