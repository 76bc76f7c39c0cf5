/* Task "track": forward dynamics with inverse-dynamics feedforward and
 * computed-torque feedback, as swingopt track. */
#include "task_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"torques", "consistent|sampled", SO_OPT_BOTH, NULL, "options",
     "feedforward: inverse dynamics at every step (default consistent) or at the samples"},
    {"prescribe", "LIST", SO_OPT_BOTH, NULL, "options",
     "coordinates that follow the data exactly (default none)"},
    {"bandwidth", "HZ", SO_OPT_BOTH, NULL, "options",
     "natural frequency of the error dynamics (default 10 Hz; 0 = no feedback)"},
    {"damping", "ZETA", SO_OPT_BOTH, NULL, "options",
     "damping ratio (default 1)"},
    {"gains", "KP,KD", SO_OPT_BOTH, NULL, "options",
     "gains on the acceleration, 1/s^2 and 1/s (instead of bandwidth)"},
    {"init-vel-offset", "NAME=DEG_S,...", SO_OPT_BOTH, NULL, "options",
     "added to the initial speeds, deg/s (m/s for tx, ty)"},
    {"rtol", "X", SO_OPT_BOTH, NULL, "options",
     "CVODES relative tolerance (default 1e-8)"},
    {"atol", "X", SO_OPT_BOTH, NULL, "options",
     "CVODES absolute tolerance (default 1e-10)"},
    {"max-steps", "N", SO_OPT_BOTH, NULL, "options",
     "CVODES step limit (default 200000)"},
    SO_TASK_OUTPUT_ROWS("the tracked q, u, udot and total <q>_torque", "tracked against measured angles"),
};

static const char *const metrics[] = {
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "feedback_torque_rms_nm.hip_angle", "feedback_torque_rms_nm.knee_angle",
    "feedback_torque_rms_nm.ankle_angle",
    "torque_rms_nm.hip_angle", "torque_rms_nm.knee_angle", "torque_rms_nm.ankle_angle",
    "feedback_share.hip_angle", "feedback_share.knee_angle", "feedback_share.ankle_angle",
    "steps", "rhs_evaluations",
};

static int defaults(so_task_spec *t, so_error *err)
{
    (void)err;
    so_track_defaults(&t->trk);
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    return so_track_option(&t->trk, t->m, key, v, file, line, err);
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    return so_track_check_options(&t->trk, t->m, file, err);
}

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    so_track_opts o = t->trk;
    o.cancel = t->cancel;
    o.cancel_user = t->cancel_user;
    int rc = so_track(t->m, t->s, &o, &r->trk, err);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

static void free_result(so_task_result *r) { so_track_result_free(&r->trk); }

static void metrics_of(const so_task_result *r, double *x)
{
    const so_model *m = r->spec->m;
    const so_track_result *res = &r->trk;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0) continue;
        double s = so_task_unit(m, i);
        x[j] = res->rms_err[i] * s;
        x[3 + j] = res->max_err[i] * s;
        x[6 + j] = res->fb_rms[i];
        x[9 + j] = res->tau_rms[i];
        x[12 + j] = res->fb_share[i];
    }
    x[15] = (double)res->sim.steps;
    x[16] = (double)res->sim.rhs_evals;
}

static so_motion *motion(const so_task_result *r)
{
    char name[256] = "track_swing";
    if (r->spec->out[0]) so_path_stem(r->spec->out, name, sizeof name);
    return so_traj_motion(r->spec->m, &r->trk.sim.traj, name, SO_TRAJ_ALL);
}

const so_task_def so_task_track_def = {
    .task = SO_TASK_TRACK,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt track [--data FILE] [--model FILE.sd] [--out FILE.mot] [options]",
    .description = "Computed-torque feedback tracking of the swing.",
    .epilogue = "",
    .default_out = "results/track_swing.mot",
    .defaults = defaults,
    .set = set,
    .check = check,
    .run = run,
    .free_result = free_result,
    .metrics_of = metrics_of,
    .motion = motion,
};
