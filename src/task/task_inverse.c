/* Task "inverse": joint torques of the swing by inverse dynamics. */
#include "task_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    SO_TASK_OUTPUT_ROWS("q, u, udot and the <q>_torque columns", "torque plot"),
};

static const char *const metrics[] = {
    "peak_torque.hip_angle", "peak_torque.knee_angle", "peak_torque.ankle_angle",
    "torque_rms.hip_angle",  "torque_rms.knee_angle",  "torque_rms.ankle_angle",
};

static int defaults(so_task_spec *t, so_error *err)
{
    (void)t; (void)err;
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *value, const char *file, int line,
               so_error *err)
{
    (void)t; (void)value;
    return so_error_at(err, SO_EINPUT, file, line, "[inverse] unknown key '%s'", key);
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    (void)t; (void)file; (void)err;
    return SO_OK;
}

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    const so_traj *s = t->s;
    r->tau = calloc((size_t)s->n * (size_t)t->m->ndof, sizeof *r->tau);
    if (!r->tau) return so_error_set(err, SO_ENUMERIC, "out of memory");
    int rc = so_swing_inverse(t->m, s, r->tau, err);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

static void free_result(so_task_result *r) { free(r->tau); }

static void metrics_of(const so_task_result *r, double *x)
{
    const so_model *m = r->spec->m;
    const so_traj *s = r->spec->s;
    const int n = m->ndof;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0) continue;
        double peak = 0, ss = 0;
        for (int k = 0; k < s->n; k++) {
            double v = r->tau[(size_t)k * n + i];
            ss += v * v;
            if (fabs(v) > fabs(peak)) peak = v;
        }
        x[j] = peak;
        x[3 + j] = sqrt(ss / s->n);
    }
}

static so_motion *motion(const so_task_result *r)
{
    so_traj with_tau = *r->spec->s; /* a view: the swing's arrays and these torques */
    with_tau.tau = r->tau;
    return so_traj_motion(r->spec->m, &with_tau, "inv_swing", SO_TRAJ_ALL);
}

const so_task_def so_task_inverse_def = {
    .task = SO_TASK_INVERSE,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt inverse [--data FILE] [--model FILE.sd] [--out FILE.mot] [options]",
    .description = "Inverse dynamics (recursive Newton-Euler) of the swing.",
    .epilogue = "",
    .default_out = "results/inv_swing.mot",
    .defaults = defaults,
    .set = set,
    .check = check,
    .run = run,
    .free_result = free_result,
    .metrics_of = metrics_of,
    .motion = motion,
};
