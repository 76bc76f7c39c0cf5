/* swingopt track: summary keys and values, output file, usage errors
 * (exit 2, no output left behind). */
#include "swingopt/motion.h"
#include "swingopt/summary.h"
#include "../files.h"
#include "../tap.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *exe;
static char tmpdir[256];

static int run(const char *args)
{
    return run_in(tmpdir, "'%s' track %s", exe, args);
}

int main(void)
{
    exe = tap_env("SWINGOPT_EXE", NULL);
    if (!exe) {
        tap_skip("SWINGOPT_EXE not set (run through meson test)");
        return tap_done();
    }
    snprintf(tmpdir, sizeof tmpdir, "/tmp/swingopt-track-XXXXXX");
    if (!mkdtemp(tmpdir)) {
        tap_ok(0, "mkdtemp");
        return tap_done();
    }
    char out[512], js[512], args[2048], so[600], se[600];
    snprintf(out, sizeof out, "%s/track.mot", tmpdir);
    snprintf(js, sizeof js, "%s/track.json", tmpdir);
    snprintf(so, sizeof so, "%s/stdout", tmpdir);
    snprintf(se, sizeof se, "%s/stderr", tmpdir);

    int rc = run("--help");
    tap_ok(rc == 0 && file_has(so, "default 10 Hz") && file_has(so, "default none: all six"),
           "--help exits 0 and states the default bandwidth and the default (nothing "
           "prescribed) (exit %d)", rc);

    snprintf(args, sizeof args, "--quiet --out '%s' --summary '%s'", out, js);
    rc = run(args);
    so_summary *s = NULL;
    so_error err = {0};
    if (tap_ok(rc == 0 && so_summary_read(js, &s, &err) == 0, "default run, exit %d (%s)", rc,
               err.msg)) {
        const char *st = so_summary_get_string(s, "status");
        tap_ok(st && !strcmp(st, "ok"), "status is ok");
        const char *jn[3] = {"hip_angle", "knee_angle", "ankle_angle"};
        int keys = 1;
        double worst = 0;
        for (int j = 0; j < 3; j++) {
            char p[128];
            double x;
            const char *groups[5] = {"rms_error_deg", "max_error_deg", "feedback_torque_rms_nm",
                                     "torque_rms_nm", "feedback_share"};
            for (int g = 0; g < 5; g++) {
                snprintf(p, sizeof p, "%s.%s", groups[g], jn[j]);
                keys = keys && so_summary_get_number(s, p, &x) == 1;
            }
            snprintf(p, sizeof p, "max_error_deg.%s", jn[j]);
            if (so_summary_get_number(s, p, &x) == 1) worst = fmax(worst, x);
            else worst = INFINITY;
        }
        double kp = NAN, kd = NAN, bw = NAN, rhs = NAN, wall = NAN;
        so_summary_get_number(s, "kp", &kp);
        so_summary_get_number(s, "kd", &kd);
        so_summary_get_number(s, "bandwidth_hz", &bw);
        so_summary_get_number(s, "rhs_evaluations", &rhs);
        so_summary_get_number(s, "wall_seconds", &wall);
        tap_ok(keys && rhs > 0 && wall >= 0,
               "summary has error, feedback torque, share per joint, rhs_evaluations %g, "
               "wall_seconds", rhs);
        tap_ok(worst < 0.01, "default run: worst max joint angle error %.3g deg (< 0.01)", worst);
        TAP_NEAR(bw, 10.0, 1e-12, "default bandwidth_hz");
        TAP_NEAR(kp, 400 * M_PI * M_PI, 1e-9, "kp = (2 pi 10)^2");
        TAP_NEAR(kd, 40 * M_PI, 1e-12, "kd = 2 (2 pi 10)");
        so_summary_free(s);
        s = NULL;
    }
    so_motion *mo = NULL;
    if (tap_ok(so_motion_read(out, NULL, &mo, &err) == 0, "output motion reads back (%s)", err.msg)) {
        tap_ok(so_motion_column(mo, "hip_angle") > 0 && so_motion_column(mo, "hip_angle_torque") > 0 &&
                   so_motion_column(mo, "hip_angle_feedback_torque") > 0 && mo->nrow > 10,
               "output has hip_angle, hip_angle_torque, hip_angle_feedback_torque, %d rows", mo->nrow);
        so_motion_free(mo);
    }

    /* explicit gains: Kp 100, Kd 20 = critically damped at 10 rad/s */
    snprintf(args, sizeof args, "--quiet --gains 100,20 --torques sampled --out '%s' --summary '%s'",
             out, js);
    rc = run(args);
    if (tap_ok(rc == 0 && so_summary_read(js, &s, &err) == 0, "--gains 100,20 --torques sampled, "
               "exit %d", rc)) {
        double bw = NAN, z = NAN;
        so_summary_get_number(s, "bandwidth_hz", &bw);
        so_summary_get_number(s, "damping", &z);
        TAP_NEAR(bw, 10 / (2 * M_PI), 1e-12, "bandwidth_hz of Kp 100 = 10 rad/s / 2 pi");
        TAP_NEAR(z, 1.0, 1e-12, "damping of Kp 100, Kd 20");
        const char *t = so_summary_get_string(s, "torques");
        tap_ok(t && !strcmp(t, "sampled"), "torques: sampled");
        so_summary_free(s);
    }

    /* usage errors: exit 2 and no output */
    struct {
        const char *args, *what;
    } bad[] = {
        {"--gains 1,2 --bandwidth 5", "--gains with --bandwidth"},
        {"--gains 5", "--gains without KD"},
        {"--bandwidth -1", "negative bandwidth"},
        {"--torques bogus", "unknown feedforward"},
        {"--prescribe pelvis_tx,pelvis_ty,pelvis_rotation,hip,knee,ankle", "everything prescribed"},
        {"--prescribe ankle --init-vel-offset ankle=10", "offset on a prescribed coordinate"},
        {"--data /nonexistent/swing.mot", "missing data file"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char o2[600];
        snprintf(o2, sizeof o2, "%s/bad%zu.mot", tmpdir, k);
        snprintf(args, sizeof args, "%s --out '%s'", bad[k].args, o2);
        rc = run(args);
        tap_ok(rc == 2 && !file_exists(o2) && file_has(se, "swingopt track"),
               "%s: exit %d (want 2), no output file, message on stderr", bad[k].what, rc);
    }

    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0) printf("# could not remove %s\n", tmpdir);
    return tap_done();
}
