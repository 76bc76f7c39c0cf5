/* Task "forward": forward dynamics (CVODES) from the data's initial state,
 * as swingopt forward. */
#include "problem_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"torques", "sampled|consistent|FILE.mot", 1,
     "generalized forces of the free coordinates: inverse dynamics at the samples, "
     "interpolated (default sampled), at every step (consistent), or a file's <q>_torque columns"},
    {"prescribe", "LIST", 1, "coordinates that follow the data (default none)"},
    {"passive", "LIST", 1, "free coordinates with zero torque, e.g. hip,knee"},
    {"init-vel", "NAME=DEG_S,...", 1, "initial speed overrides, deg/s (m/s for tx, ty)"},
    {"rtol", "X", 1, "CVODES relative tolerance (default 1e-8)"},
    {"atol", "X", 1, "CVODES absolute tolerance (default 1e-10)"},
    {"max-steps", "N", 1, "CVODES step limit (default 200000)"},
    SO_LIG_OPTION_ROWS(0, 0),
    SO_OUTPUT_ROWS("the simulated q, u, udot and <q>_torque"),
};

static const char *const metrics[] = {
    "error_rms_deg",
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "steps", "rhs_evaluations",
};

static void defaults(so_problem *p)
{
    so_sim_defaults(&p->sim);
    p->fwd_drive = 0;
}

static int set(so_problem *p, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    const so_model *m = p->m;
    so_sim_opts *o = &p->sim;
    int rc = SO_OK;
    if (!strcmp(key, "torques")) {
        if (!strcmp(v, "sampled")) p->fwd_drive = 0;
        else if (!strcmp(v, "consistent")) p->fwd_drive = 1;
        else {
            p->fwd_drive = 2;
            p->fwd_tau = so_res_tau(p->res, m, v, file, line, err);
            if (!p->fwd_tau) return err && err->code ? err->code : SO_EINPUT;
        }
    } else {
        rc = so_sim_option(o, m, key, v, file, line, err);
    }
    return rc;
}

static int finish(so_problem *p, so_error *err)
{
    const so_model *m = p->m;
    so_sim_opts *o = &p->sim;
    if (so_sim_check_options(o, m, p->file, err)) return SO_EINPUT;
    int rc = so_lig_finish(p, err);
    if (rc) return rc;
    if (p->lig.n) {
        o->extra = so_ligament_extra;
        o->extra_user = &p->lig;
    }
    return SO_OK;
}

static int run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    const so_model *m = p->m;
    const so_traj *s = p->s;
    so_sim_opts o = p->sim;
    double *tau = NULL;
    int rc;
    if (p->fwd_drive == 1) {
        o.drive = SO_DRIVE_CONSISTENT;
    } else if (p->fwd_drive == 2) {
        o.drive = SO_DRIVE_SAMPLED;
        o.ntau = p->fwd_tau->n;
        o.tau_t = p->fwd_tau->t;
        o.tau = p->fwd_tau->tau;
    } else {
        o.drive = SO_DRIVE_SAMPLED;
        tau = malloc((size_t)s->n * (size_t)m->ndof * sizeof *tau);
        if (!tau) return so_error_set(err, SO_ENUMERIC, "out of memory");
        if ((rc = so_swing_inverse(m, s, tau, err))) { free(tau); return rc; }
        o.ntau = s->n;
        o.tau_t = s->t;
        o.tau = tau;
    }
    so_sim_result res;
    memset(&res, 0, sizeof res);
    rc = so_simulate(m, s, &o, &res, err);
    free(tau);
    if (rc) {
        r->state = SO_RUN_FAILED;
        so_sim_result_free(&res);
        return rc;
    }
    so_sim_metrics(m, s, &res, o.prescribed, &r->metric[0], &r->metric[1], &r->metric[4]);
    r->metric[7] = (double)res.steps;
    r->metric[8] = (double)res.rhs_evals;
    if (want_motion) {
        r->motion = so_traj_motion(m, &res.traj, "for_swing", SO_TRAJ_ALL);
        if (!r->motion) rc = so_error_set(err, SO_ENUMERIC, "out of memory");
    }
    so_sim_result_free(&res);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

const so_task_def so_task_forward_def = {
    SO_TASK_FORWARD, opts, (int)(sizeof opts / sizeof *opts), metrics,
    (int)(sizeof metrics / sizeof *metrics), defaults, set, finish, run,
};
