/* swingopt collocate on the command line: bad options exit 2 and write
 * nothing; a run writes the motion file, plot and summary, whose numbers
 * match each other; an iteration limit gives exit 1 with the best iterate
 * written and labelled as not converged. */
#include "../files.h"
#include "../tap.h"
#include "swingopt/motion.h"
#include "swingopt/summary.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *exe;
static char dir[256];

static int run(const char *args)
{
    return run_in(dir, "'%s' collocate %s", exe, args);
}

static int stderr_has(const char *s)
{
    char p[512];
    snprintf(p, sizeof p, "%s/stderr", dir);
    return file_has(p, s);
}

int main(void)
{
    exe = tap_env("SWINGOPT_EXE", "build/src/cli/swingopt");
    snprintf(dir, sizeof dir, "/tmp/swingopt-colloc-cli-%ld", (long)getpid());
    mkdir(dir, 0700);
    char out[512], png[512], js[512], args[4096];
    snprintf(out, sizeof out, "%s/c.mot", dir);
    snprintf(png, sizeof png, "%s/c.png", dir);
    snprintf(js, sizeof js, "%s/c.json", dir);

    static const struct { const char *args, *msg; } bad[] = {
        {"--nodes 2", "--nodes"},
        {"--nodes ten", "--nodes"},
        {"--scheme simpson", "--scheme"},
        {"--track-weight -1", "--track-weight"},
        {"--track-weight nan", "--track-weight"},
        {"--free hip,elbow", "elbow"},
        {"--free none", "--free"},
        {"--ligament hip", "--ligament"},
        {"--torque-bound 0", "--torque-bound"},
        {"--hessian newton", "--hessian"},
        {"--derivative-test third", "--derivative-test"},
        {"--bogus", "--bogus"},
        {"--data /nonexistent/swing.mot", "/nonexistent/swing.mot"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(args, sizeof args, "%s --out '%s' --plot '%s' --summary '%s'", bad[i].args, out, png, js);
        int rc = run(args);
        tap_ok(rc == 2 && stderr_has(bad[i].msg) && !file_exists(out) && !file_exists(js) && !file_exists(png),
               "'%s': exit %d (want 2), message names '%s', no output written", bad[i].args, rc, bad[i].msg);
    }

    /* a normal run */
    snprintf(args, sizeof args, "--nodes 51 --verify --out '%s' --plot '%s' --summary '%s'", out, png, js);
    int rc = run(args);
    tap_ok(rc == 0 && file_exists(out) && file_exists(png) && file_exists(js), "default run: exit %d, outputs written", rc);
    so_summary *s = NULL;
    so_error err = {0};
    so_motion *mo = NULL;
    if (so_summary_read(js, &s, &err) || so_motion_read(out, NULL, &mo, &err)) {
        tap_ok(0, "read the outputs: %s", err.msg);
    } else {
        const char *st = so_summary_get_string(s, "status");
        const char *sch = so_summary_get_string(s, "scheme");
        double it = NAN, nodes = NAN, viol = NAN, pk = NAN, wall = NAN, obj = NAN, rms = NAN, dev = NAN;
        so_summary_get_number(s, "iterations", &it);
        so_summary_get_number(s, "nodes", &nodes);
        so_summary_get_number(s, "constraint_violation", &viol);
        so_summary_get_number(s, "peak_torque_nm.knee_angle", &pk);
        so_summary_get_number(s, "wall_seconds", &wall);
        so_summary_get_number(s, "objective", &obj);
        so_summary_get_number(s, "torque_rms_nm.hip_angle", &rms);
        so_summary_get_number(s, "forward_check.max_dev_deg.hip_angle", &dev);
        tap_ok(st && !strcmp(st, "converged") && sch && !strcmp(sch, "hermite-simpson") && nodes == 51 &&
                   it >= 1 && viol < 1e-6 && wall > 0 && obj > 0 && rms > 0 &&
                   so_summary_has(s, "rms_error_deg.hip_angle") && so_summary_has(s, "peak_torque_nm.hip_angle"),
               "summary: status %s, scheme %s, nodes %g, iterations %g, violation %.1e, wall %.3f s",
               st ? st : "?", sch ? sch : "?", nodes, it, viol, wall);
        tap_ok(dev < 1e-3, "summary: forward check deviation %.2e deg", dev);
        int c = so_motion_column(mo, "knee_angle_torque");
        double mx = 0;
        for (int k = 0; c >= 0 && k < mo->nrow; k++) mx = fmax(mx, fabs(so_motion_get(mo, k, c)));
        tap_ok(mo->nrow == 101 && c >= 0 && fabs(mx - pk) < 1e-4 * (1 + pk) && !strcmp(mo->name, "collocate_swing"),
               "motion file: %d rows (101 points), knee torque peak %.4f = summary %.4f N m, name %s", mo->nrow,
               mx, pk, mo->name);
        tap_ok(so_motion_column(mo, "hip_angle_vel") > 0 && so_motion_column(mo, "hip_angle_acc") > 0,
               "motion file has speeds and accelerations");
    }
    so_summary_free(s);
    so_motion_free(mo);
    s = NULL;
    mo = NULL;

    /* an iteration limit: exit 1, best iterate written and labelled */
    snprintf(args, sizeof args, "--max-iter 1 --track-weight 1 --out '%s' --plot none --summary '%s'", out, js);
    rc = run(args);
    tap_ok(rc == 1 && stderr_has("without converging"), "--max-iter 1: exit %d (want 1), reported", rc);
    if (so_summary_read(js, &s, &err) || so_motion_read(out, NULL, &mo, &err)) {
        tap_ok(0, "read the outputs: %s", err.msg);
    } else {
        const char *st = so_summary_get_string(s, "status"), *pt = so_summary_get_string(s, "point");
        tap_ok(st && !strcmp(st, "not_converged") && pt && strstr(pt, "best iterate") &&
                   strstr(mo->name, "NOT_CONVERGED"),
               "outputs labelled: status %s, point '%s', motion name %s", st ? st : "?", pt ? pt : "?", mo->name);
    }
    so_summary_free(s);
    so_motion_free(mo);

    /* the ligament and trapezoidal scheme from the command line */
    snprintf(args, sizeof args, "--ligament knee --scheme trapezoidal --free hip,knee,ankle --out '%s' "
             "--plot none --quiet", out);
    rc = run(args);
    tap_ok(rc == 0, "--ligament knee --scheme trapezoidal --free hip,knee,ankle: exit %d", rc);

    char cmd[1024];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd)) {}
    return tap_done();
}
