/* swingopt synth: regenerates data/gait_swing.mot and .dat byte for byte;
 * options and bad input. */
#include "../files.h"
#include "../tap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *exe, *root;
static char tmpdir[256];

/* Run `exe synth ARGS` with output to files in tmpdir; exit status. */
static int run(const char *args)
{
    return run_in(tmpdir, "'%s' synth %s", exe, args);
}

/* -Dnative=true (SWINGOPT_NATIVE=1): the files agree number by number to
 * 10 digits (the file's precision) or 1e-12 absolute where the exact value
 * is zero (a rounding residue; measured 2e-16), instead of byte for byte.
 * Returns the number of tokens that differ beyond that, -1 if the token
 * counts differ. */
static long numeric_diff(const char *x, const char *y)
{
    long bad = 0;
    for (;;) {
        while (*x == ' ' || *x == '\t' || *x == '\n' || *x == '\r') x++;
        while (*y == ' ' || *y == '\t' || *y == '\n' || *y == '\r') y++;
        if (!*x || !*y) return *x || *y ? -1 : bad;
        size_t lx = strcspn(x, " \t\r\n"), ly = strcspn(y, " \t\r\n");
        if (lx != ly || strncmp(x, y, lx)) {
            char *ex, *ey;
            double u = strtod(x, &ex), v = strtod(y, &ey);
            if (ex != x + lx || ey != y + ly || !(fabs(u - v) <= 1e-9 * fabs(u) + 1e-12)) bad++;
        }
        x += lx;
        y += ly;
    }
}

static void same_file(const char *a, const char *b, const char *what)
{
    const char *nat = getenv("SWINGOPT_NATIVE");
    if (nat && !strcmp(nat, "1")) {
        char *x = slurp(a, NULL), *y = slurp(b, NULL);
        long bad = x && y ? numeric_diff(x, y) : -1;
        tap_ok(bad == 0, "%s: regenerated %s agrees with %s number by number (native build: 10 digits "
               "or 1e-12 absolute; %ld differ)", what, a, b, bad);
        free(x);
        free(y);
        return;
    }
    long na = 0, nb = 0;
    char *x = slurp(a, &na), *y = slurp(b, &nb);
    long at = 0;
    if (x && y)
        while (at < na && at < nb && x[at] == y[at]) at++;
    tap_ok(x && y && na == nb && at == na,
           "%s: regenerated %s is byte-identical to %s (%ld and %ld bytes, %ld equal "
           "leading bytes)", what, a, b, na, nb, at);
    free(x);
    free(y);
}

int main(void)
{
    exe = tap_env("SWINGOPT_EXE", NULL);
    root = tap_env("SWINGOPT_SOURCE_ROOT", NULL);
    if (!exe || !root) {
        tap_skip("SWINGOPT_EXE or SWINGOPT_SOURCE_ROOT not set (run through meson test)");
        return tap_done();
    }
    snprintf(tmpdir, sizeof tmpdir, "/tmp/swingopt-synth-XXXXXX");
    if (!mkdtemp(tmpdir)) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }
    char out[512], dat[512], ref_mot[4200], ref_dat[4200], args[2048];
    snprintf(out, sizeof out, "%s/gait_swing.mot", tmpdir);
    snprintf(dat, sizeof dat, "%s/gait_swing.dat", tmpdir);
    snprintf(ref_mot, sizeof ref_mot, "%s/data/gait_swing.mot", root);
    snprintf(ref_dat, sizeof ref_dat, "%s/data/gait_swing.dat", root);

    /* the documented regenerate command, into a temporary directory */
    snprintf(args, sizeof args, "--out '%s'", out);
    int rc = run(args);
    tap_ok(rc == 0, "swingopt synth --out TMP/gait_swing.mot exits 0 (got %d)", rc);
    same_file(out, ref_mot, ".mot");
    same_file(dat, ref_dat, ".dat (default name beside --out)");
    long n = 0;
    char *err = slurp(strcat(strcpy(args, tmpdir), "/stdout"), &n);
    tap_ok(err && strstr(err, "101 rows") && strstr(err, "swing 0.") && strstr(err, "wrote ") &&
               strstr(err, "gait_swing.dat\n"),
           "wrote lines on stdout name both files, rows and swing duration: %s", err ? err : "(none)");
    free(err);

    /* --rows sets the sample count in the header; --no-dat writes no .dat */
    snprintf(out, sizeof out, "%s/r11.mot", tmpdir);
    snprintf(dat, sizeof dat, "%s/r11.dat", tmpdir);
    snprintf(args, sizeof args, "--rows 11 --no-dat --quiet --out '%s'", out);
    rc = run(args);
    char *txt = slurp(out, NULL);
    tap_ok(rc == 0 && txt && strstr(txt, "\ndatarows 11\n") && !file_exists(dat),
           "--rows 11 --no-dat: datarows 11, no .dat (exit %d)", rc);
    free(txt);

    /* usage errors: exit 2, nothing written */
    static const struct { const char *args; const char *what; } bad[] = {
        {"--rows 1", "--rows 1"},
        {"--rows 12x", "--rows 12x"},
        {"--rows", "--rows without value"},
        {"--frobnicate", "unknown option"},
        {"--dat a.dat --no-dat", "--dat with --no-dat"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(out, sizeof out, "%s/bad%zu.mot", tmpdir, i);
        snprintf(args, sizeof args, "%s --out '%s'", bad[i].args, out);
        rc = run(args);
        tap_ok(rc == 2 && !file_exists(out), "%s: exit 2 (got %d), no file written", bad[i].what, rc);
    }
    /* unwritable destination: exit 2 with the path named */
    rc = run("--out /proc/swingopt-no-such-dir/x.mot");
    err = slurp(strcat(strcpy(args, tmpdir), "/stderr"), NULL);
    tap_ok(rc == 2 && err && strstr(err, "/proc/swingopt-no-such-dir"),
           "unwritable --out: exit 2 naming the path (got %d: %s)", rc, err ? err : "");
    free(err);
    rc = run("--help");
    txt = slurp(strcat(strcpy(args, tmpdir), "/stdout"), NULL);
    tap_ok(rc == 0 && txt && strstr(txt, "--rows N") && strstr(txt, "default 101"),
           "--help exits 0 and documents --rows and its default");
    free(txt);

    snprintf(args, sizeof args, "rm -rf '%s'", tmpdir);
    if (system(args) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
    return tap_done();
}
