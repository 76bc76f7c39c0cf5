#!/usr/bin/env bash
# swingopt quick start: install what is missing (Debian 12, as root), build,
# then either run the main job on the built-in data or run the test suite.
#
#   bash scripts/quickstart.sh          # build and run: swingopt passive
#   bash scripts/quickstart.sh test     # build and run every test, twice:
#                                       # BUILD_DIR, then a second build with
#                                       # address and undefined-behaviour
#                                       # sanitizers (-Db_sanitize=address,undefined)
#
# Both modes install the build (meson install: swingopt, libswingopt,
# include/swingopt, swingopt.pc) into PREFIX, /usr/local by default, when
# run as root; `ninja -C build uninstall` removes it again.
#
# Environment: BUILD_DIR (default build), SANITIZE_BUILD_DIR (default
# BUILD_DIR-sanitize; SANITIZE=0 skips that run), MESON_ARGS (extra meson
# setup args), PREFIX (install prefix of a new build dir; INSTALL=0: none).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-run}
build=${BUILD_DIR:-build}

packages=(gcc pkg-config meson ninja-build python3
          libsundials-dev libnlopt-dev coinor-libipopt-dev libcjson-dev
          libplplot-dev plplot-driver-cairo libcairo2-dev libpng-dev zlib1g-dev
          libinih-dev libxml2-dev
          python3-dev python3-numpy python3-pytest)   # the Python module (issue 16)
if [ "$mode" = test ]; then
    packages+=(valgrind parallel clang libclang-rt-14-dev)
fi
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "quickstart: installing ${missing[*]}"
    if [ "$(id -u)" -ne 0 ]; then
        echo "quickstart: missing packages and not root: run as root or apt-get install ${missing[*]}" >&2
        exit 2
    fi
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ ! -f "$build/build.ninja" ]; then
    meson setup "$build" ${PREFIX:+--prefix "$PREFIX"} ${MESON_ARGS:-} >/dev/null
fi
ninja -C "$build" >/dev/null
# swingopt on the PATH: install into the prefix (/usr/local/bin, ...);
# the same install puts the Python module where Debian's python3 finds it
# (/usr/local/lib/python3.X/dist-packages), so `python3 -c "import swingopt"` works
so="$build/src/cli/swingopt"
if [ "${INSTALL:-1}" = 0 ]; then
    :
elif [ "$(id -u)" -eq 0 ] || [ -n "${PREFIX:-}" ]; then
    meson install -C "$build" --no-rebuild --quiet
    [ "$(id -u)" -eq 0 ] && ldconfig
    bindir=$(meson introspect "$build" --buildoptions |
             python3 -c 'import json,sys; o={x["name"]: x["value"] for x in json.load(sys.stdin)}; print(o["prefix"] + "/" + o["bindir"])')
    echo "quickstart: installed $bindir/swingopt (uninstall: ninja -C $build uninstall)"
    case ":$PATH:" in *":$bindir:"*) so=swingopt ;; *) echo "quickstart: $bindir is not on the PATH" ;; esac
else
    echo "quickstart: not root: not installed (as root: meson install -C $build)"
fi

case "$mode" in
run)
    "$so" passive
    ;;
test)
    set +e
    meson test -C "$build" --num-processes 2 --print-errorlogs > "$build/test-output.txt" 2>&1
    status=$?
    logs=("$build/meson-logs/testlog.json")
    tail -n 25 "$build/test-output.txt"
    # the same suite built with ASan and UBSan (the fuzz smoke runs already
    # are sanitized; valgrind does not run sanitized programs)
    if [ "${SANITIZE:-1}" != 0 ]; then
        san=${SANITIZE_BUILD_DIR:-$build-sanitize}
        echo "quickstart: the test suite again with -Db_sanitize=address,undefined ($san)"
        if [ ! -f "$san/build.ninja" ]; then
            meson setup "$san" -Db_sanitize=address,undefined ${MESON_ARGS:-} >/dev/null || status=1
        fi
        ninja -C "$san" >/dev/null || status=1
        meson test -C "$san" --num-processes 2 --print-errorlogs --no-suite fuzz --no-suite valgrind --no-suite readme \
            > "$san/test-output.txt" 2>&1 || status=1
        tail -n 12 "$san/test-output.txt"
        logs+=("$san/meson-logs/testlog.json")
    fi
    set -e
    python3 scripts/count_tests.py "${logs[@]}" || status=1
    exit $status
    ;;
*)
    echo "usage: bash scripts/quickstart.sh [run|test]" >&2
    exit 2
    ;;
esac
