/* Task "forward": forward dynamics (CVODES) from the data's initial state,
 * as swingopt forward. */
#include "task_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"torques", "sampled|consistent|FILE.mot", SO_OPT_BOTH, NULL, "options",
     "generalized forces of the free coordinates: inverse dynamics at the samples, "
     "interpolated (default sampled), at every step (consistent), or a file's <q>_torque columns"},
    {"prescribe", "LIST", SO_OPT_BOTH, NULL, "options",
     "coordinates that follow the data (default none)"},
    {"passive", "LIST", SO_OPT_BOTH, NULL, "options",
     "free coordinates with zero torque, e.g. hip,knee"},
    {"init-vel", "NAME=DEG_S,...", SO_OPT_BOTH, NULL, "options",
     "initial speed overrides, deg/s (m/s for tx, ty)"},
    {"rtol", "X", SO_OPT_BOTH, NULL, "options",
     "CVODES relative tolerance (default 1e-8)"},
    {"atol", "X", SO_OPT_BOTH, NULL, "options",
     "CVODES absolute tolerance (default 1e-10)"},
    {"max-steps", "N", SO_OPT_BOTH, NULL, "options",
     "CVODES step limit (default 200000)"},
    SO_TASK_LIG_ROWS(SO_OPT_INI, SO_OPT_INI),
    SO_TASK_OUTPUT_ROWS("the simulated q, u, udot and <q>_torque", "joint angles against the data"),
};

static const char *const metrics[] = {
    "error_rms_deg",
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "steps", "rhs_evaluations",
};

static int defaults(so_task_spec *t, so_error *err)
{
    (void)err;
    so_sim_defaults(&t->sim);
    t->fwd_drive = 0;
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    if (strcmp(key, "torques")) return so_sim_option(&t->sim, t->m, key, v, file, line, err);
    free(t->fwd_tau.t);
    free(t->fwd_tau.tau);
    memset(&t->fwd_tau, 0, sizeof t->fwd_tau);
    if (!strcmp(v, "sampled")) t->fwd_drive = 0;
    else if (!strcmp(v, "consistent")) t->fwd_drive = 1;
    else {
        t->fwd_drive = 2;
        snprintf(t->fwd_tau_file, sizeof t->fwd_tau_file, "%s", v);
        so_motion *mo = NULL;
        so_error e = {0};
        int rc = so_motion_read(v, NULL, &mo, &e);
        if (rc) return so_error_at(err, SO_EINPUT, file, line, "torques: %s", e.msg);
        rc = so_motion_torques(t->m, mo, v, &t->fwd_tau.t, &t->fwd_tau.tau, &t->fwd_tau.n, &e);
        so_motion_free(mo);
        if (rc == SO_EINPUT) return so_error_at(err, SO_EINPUT, file, line, "torques: %s", e.msg);
        if (rc) return so_error_set(err, rc, "%s", e.msg);
        t->fwd_tau.ndof = t->m->ndof;
    }
    return SO_OK;
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    so_sim_opts *o = &t->sim;
    if (so_sim_check_options(o, t->m, file, err)) return SO_EINPUT;
    int rc = so_task_lig_finish(t, file, err);
    if (rc) return rc;
    if (t->lig.n) {
        o->extra = so_ligament_extra;
        o->extra_user = &t->lig;
    }
    return SO_OK;
}

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    const so_model *m = t->m;
    const so_traj *s = t->s;
    so_sim_opts o = t->sim;
    o.cancel = t->cancel;
    o.cancel_user = t->cancel_user;
    double *tau = NULL;
    int rc;
    if (t->fwd_drive == 1) {
        o.drive = SO_DRIVE_CONSISTENT;
    } else if (t->fwd_drive == 2) {
        o.drive = SO_DRIVE_SAMPLED;
        o.ntau = t->fwd_tau.n;
        o.tau_t = t->fwd_tau.t;
        o.tau = t->fwd_tau.tau;
    } else {
        o.drive = SO_DRIVE_SAMPLED;
        tau = malloc((size_t)s->n * (size_t)m->ndof * sizeof *tau);
        if (!tau) return so_error_set(err, SO_ENUMERIC, "out of memory");
        if ((rc = so_swing_inverse(m, s, tau, err))) { free(tau); return rc; }
        o.ntau = s->n;
        o.tau_t = s->t;
        o.tau = tau;
    }
    rc = so_simulate(m, s, &o, &r->sim, err);
    free(tau);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

static void free_result(so_task_result *r) { so_sim_result_free(&r->sim); }

static void metrics_of(const so_task_result *r, double *x)
{
    so_task_sim_metrics(r->spec->m, r->spec->s, &r->sim, r->spec->sim.prescribed, &x[0], &x[1], &x[4]);
    x[7] = (double)r->sim.steps;
    x[8] = (double)r->sim.rhs_evals;
}

static so_motion *motion(const so_task_result *r)
{
    char name[256] = "for_swing";
    if (r->spec->out[0]) so_path_stem(r->spec->out, name, sizeof name);
    return so_traj_motion(r->spec->m, &r->sim.traj, name, SO_TRAJ_ALL);
}

const so_task_def so_task_forward_def = {
    .task = SO_TASK_FORWARD,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt forward [--data FILE] [--model FILE.sd] [--out FILE.mot] [options]",
    .description = "Forward dynamics (CVODES) from the data's initial state.",
    .epilogue = "",
    .default_out = "results/for_swing.mot",
    .defaults = defaults,
    .set = set,
    .check = check,
    .run = run,
    .free_result = free_result,
    .metrics_of = metrics_of,
    .motion = motion,
};
