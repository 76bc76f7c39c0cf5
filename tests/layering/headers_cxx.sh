#!/usr/bin/env bash
# Every public header compiles on its own as C++ (C++11 and C++17, g++ -Wall
# -Wextra -Werror -pedantic) and as C11 (-pedantic), and declares its
# functions with C linkage from C++ (a C++ translation unit that takes the
# address of one function of the header links against the C library).
#   headers_cxx.sh CXX CC INCLUDE_DIR BUILD_ROOT     (TAP output)
# The link uses the build's uninstalled pkg-config file
# (BUILD_ROOT/meson-uninstalled/swingopt-uninstalled.pc) and the shared
# library; SANITIZE_FLAGS are added to the link (sanitizer builds).
set -u
cxx=$1; cc=$2; inc=$3; build=$4
export PKG_CONFIG_PATH="$build/meson-uninstalled${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
n=0; fail=0
check() { # description, command...
    local what=$1; shift
    n=$((n + 1))
    if "$@" > "$work/log" 2>&1; then echo "ok $n - $what"
    else fail=$((fail + 1)); echo "not ok $n - $what"; sed 's/^/# /' "$work/log" | head -20; fi
}
for h in "$inc"/swingopt/*.h; do
    b=$(basename "$h")
    printf '#include "swingopt/%s"\n#include "swingopt/%s"\nint main(void) { return 0; }\n' "$b" "$b" > "$work/t.cpp"
    for std in c++11 c++17; do
        check "$b compiles as $std (twice: include guard)" \
            "$cxx" -std=$std -Wall -Wextra -Werror -pedantic -I"$inc" -c "$work/t.cpp" -o "$work/t.o"
    done
    cp "$work/t.cpp" "$work/t.c"
    check "$b compiles as C11 -pedantic" "$cc" -std=c11 -Wall -Wextra -Werror -pedantic -I"$inc" -c "$work/t.c" -o "$work/t.o"
done
# C linkage: a C++ program calls the library (the model's text, the default
# swing's row count; with C++ linkage the names would be mangled and the
# link would fail)
cat > "$work/link.cpp" <<'CPP'
#include "swingopt/model.h"
#include "swingopt/swing.h"
#include "swingopt/traj.h"
#include "swingopt/dynamics_cs.h"
#include <cstdio>
int main()
{
    so_error err = so_error();
    so_model *m = so_model_default(&err);
    if (!m) { std::printf("%s\n", err.msg); return 1; }
    so_traj *s = 0;
    if (so_swing_default(m, &s, &err)) { std::printf("%s\n", err.msg); return 1; }
    int n = s->n;
    so_data_cs *d = so_data_cs_create(m);
    /* complex step through the C++ type: d tau / d udot_hip = M(hip, hip) > 0 */
    so_complex q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF], tau[SO_MAX_DOF];
    for (int i = 0; i < m->ndof; i++) { q[i] = s->q[i]; u[i] = s->u[i]; a[i] = s->udot[i]; }
    int hip = so_model_role_dof(m, SO_ROLE_HIP);
    a[hip] += so_complex(0, 1e-30);
    so_inverse_cs(m, d, q, u, a, tau);
    double mhh = tau[hip].imag() / 1e-30;
    so_data_cs_free(d);
    so_traj_delete(s);
    so_model_free(m);
    std::printf("rows %d M_hiphip %.6f\n", n, mhh);
    return n == 101 && mhh > 0.1 && mhh < 10 ? 0 : 1;
}
CPP
check "a C++ program links the C library and runs (C linkage, std::complex ABI)" \
    bash -c "\"$cxx\" -std=c++11 -Wall -Wextra -Werror -pedantic \"$work/link.cpp\" \
        \$(pkg-config --cflags --libs swingopt) -Wl,-rpath,\"$build\" ${SANITIZE_FLAGS:-} \
        -o \"$work/link\" && \"$work/link\""
echo "1..$n"
[ $fail -eq 0 ]
