/* Task "track": forward dynamics with inverse-dynamics feedforward and
 * computed-torque feedback, as swingopt track. */
#include "problem_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"torques", "consistent|sampled", 1,
     "feedforward: inverse dynamics at every step (default consistent) or at the samples"},
    {"prescribe", "LIST", 1, "coordinates that follow the data exactly (default none)"},
    {"bandwidth", "HZ", 1, "natural frequency of the error dynamics (default 10 Hz; 0 = no feedback)"},
    {"damping", "ZETA", 1, "damping ratio (default 1)"},
    {"gains", "KP,KD", 1, "gains on the acceleration, 1/s^2 and 1/s (instead of bandwidth)"},
    {"init-vel-offset", "NAME=DEG_S,...", 1, "added to the initial speeds, deg/s (m/s for tx, ty)"},
    {"rtol", "X", 1, "CVODES relative tolerance (default 1e-8)"},
    {"atol", "X", 1, "CVODES absolute tolerance (default 1e-10)"},
    {"max-steps", "N", 1, "CVODES step limit (default 200000)"},
    SO_OUTPUT_ROWS("the tracked q, u, udot and total <q>_torque"),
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

static void defaults(so_problem *p)
{
    so_track_defaults(&p->trk);
}

static int set(so_problem *p, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    return so_track_option(&p->trk, p->m, key, v, file, line, err);
}

static int finish(so_problem *p, so_error *err)
{
    return so_track_check_options(&p->trk, p->m, p->file, err);
}

static int run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    const so_model *m = p->m;
    so_track_result res;
    memset(&res, 0, sizeof res);
    int rc = so_track(m, p->s, &p->trk, &res, err);
    if (rc) {
        r->state = SO_RUN_FAILED;
        so_track_result_free(&res);
        return rc;
    }
    const double deg = 180.0 / M_PI;
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, so_joint3[j]);
        if (i < 0) continue;
        double s = m->dof_kind[i] == SO_AXIS_ROT ? deg : 1.0;
        r->metric[j] = res.rms_err[i] * s;
        r->metric[3 + j] = res.max_err[i] * s;
        r->metric[6 + j] = res.fb_rms[i];
        r->metric[9 + j] = res.tau_rms[i];
        r->metric[12 + j] = res.fb_share[i];
    }
    r->metric[15] = (double)res.sim.steps;
    r->metric[16] = (double)res.sim.rhs_evals;
    if (want_motion) {
        r->motion = so_traj_motion(m, &res.sim.traj, "track_swing", SO_TRAJ_ALL);
        if (!r->motion) rc = so_error_set(err, SO_ENUMERIC, "out of memory");
    }
    so_track_result_free(&res);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

const so_task_def so_task_track_def = {
    SO_TASK_TRACK, opts, (int)(sizeof opts / sizeof *opts), metrics,
    (int)(sizeof metrics / sizeof *metrics), defaults, set, finish, run,
};
