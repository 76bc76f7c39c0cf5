/* Task "inverse": joint torques of the swing by inverse dynamics. */
#include "problem_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    SO_OUTPUT_ROWS("q, u, udot and the <q>_torque columns"),
};

static const char *const metrics[] = {
    "peak_torque.hip_angle", "peak_torque.knee_angle", "peak_torque.ankle_angle",
    "torque_rms.hip_angle",  "torque_rms.knee_angle",  "torque_rms.ankle_angle",
};

static void defaults(so_problem *p) { (void)p; }

static int set(so_problem *p, const char *key, const char *value, const char *file, int line,
               so_error *err)
{
    (void)p; (void)value;
    return so_error_at(err, SO_EINPUT, file, line, "[inverse] unknown key '%s'", key);
}

static int finish(so_problem *p, so_error *err)
{
    (void)p; (void)err;
    return SO_OK;
}

static int run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    const so_model *m = p->m;
    const so_traj *s = p->s;
    const int n = m->ndof;
    double *tau = calloc((size_t)s->n * (size_t)n, sizeof *tau);
    if (!tau) return so_error_set(err, SO_ENUMERIC, "out of memory");
    int rc = so_swing_inverse(m, s, tau, err);
    if (rc) { free(tau); return rc; }
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, so_joint3[j]);
        if (i < 0) continue;
        double peak = 0, ss = 0;
        for (int k = 0; k < s->n; k++) {
            double x = tau[(size_t)k * n + i];
            ss += x * x;
            if (fabs(x) > fabs(peak)) peak = x;
        }
        r->metric[j] = peak;
        r->metric[3 + j] = sqrt(ss / s->n);
    }
    if (want_motion) {
        so_traj with_tau = *s;  /* a view: the swing's arrays and these torques */
        with_tau.tau = tau;
        r->motion = so_traj_motion(m, &with_tau, "inv_swing", SO_TRAJ_ALL);
        if (!r->motion) rc = so_error_set(err, SO_ENUMERIC, "out of memory");
    }
    free(tau);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

const so_task_def so_task_inverse_def = {
    SO_TASK_INVERSE, opts, (int)(sizeof opts / sizeof *opts), metrics,
    (int)(sizeof metrics / sizeof *metrics), defaults, set, finish, run,
};
