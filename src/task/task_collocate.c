/* Task "collocate": minimal-torque swing by direct collocation (Ipopt), as
 * swingopt collocate. */
#include "task_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"nodes", "N", SO_OPT_BOTH, NULL, "options",
     "mesh nodes (default 101)"},
    {"scheme", "trapezoidal|hermite-simpson", SO_OPT_BOTH, NULL, "options",
     "collocation scheme (default hermite-simpson)"},
    {"track-weight", "W", SO_OPT_BOTH, NULL, "options",
     "tracking weight W, N^2 m^2 / rad^2 (default 1e6)"},
    {"free", "LIST", SO_OPT_BOTH, NULL, "options",
     "torque-driven coordinates (default hip,knee)"},
    {"torque-bound", "T", SO_OPT_BOTH, NULL, "options",
     "|tau| <= T N m (default none)"},
    {"fix-initial", NULL, SO_OPT_BOTH, NULL, "options",
     "free coordinates' q, u at t0 fixed to the data (default no)"},
    {"fix-final", NULL, SO_OPT_BOTH, NULL, "options",
     "... and at the end (default no)"},
    {"hessian", "exact|lbfgs", SO_OPT_BOTH, NULL, "options",
     "Hessian of the Lagrangian (default exact)"},
    {"derivatives", "cs|fd", SO_OPT_BOTH, NULL, "options",
     "complex step (default) or finite differences"},
    {"tol", "X", SO_OPT_BOTH, NULL, "options",
     "Ipopt tol and constr_viol_tol (default 1e-8)"},
    {"max-iter", "K", SO_OPT_BOTH, NULL, "options",
     "Ipopt iteration limit (default 500)"},
    {"verify", NULL, SO_OPT_BOTH, NULL, "options",
     "forward-simulate the solution and report the deviation (default no)"},
    SO_TASK_LIG_ROWS(SO_OPT_BOTH, SO_OPT_INI),
    SO_TASK_OUTPUT_ROWS("q, q_vel, q_acc, q_torque at the collocation points", "torques and angles of the solution"),
};

static const char *const metrics[] = {
    "converged", "iterations", "objective", "torque_term", "track_term", "constraint_violation",
    "torque_rms_total_nm", "error_rms_deg",
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "peak_torque_nm.hip_angle", "peak_torque_nm.knee_angle", "peak_torque_nm.ankle_angle",
    "torque_rms_nm.hip_angle", "torque_rms_nm.knee_angle", "torque_rms_nm.ankle_angle",
    "forward_check_max_dev_deg",
};

static int defaults(so_task_spec *t, so_error *err)
{
    (void)err;
    so_colloc_defaults(&t->col);
    /* the defaults of swingopt collocate */
    t->col.nodes = 101;
    t->col.track_weight = 1e6;
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    if (!strcmp(key, "verify")) return so_opt_bool(v, key, file, line, &t->verify, err);
    return so_colloc_option(&t->col, t->m, key, v, file, line, err);
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    int rc = so_task_lig_finish(t, file, err);
    if (rc) return rc;
    t->col.ligaments = t->lig.n ? &t->lig : NULL;
    return SO_OK;
}

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    so_colloc_result *res = &r->col;
    so_colloc_opts o = t->col;
    o.cancel = t->cancel;
    o.cancel_user = t->cancel_user;
    int rc = so_collocate(t->m, t->s, &o, res, err);
    if (rc == SO_EINPUT) return rc;
    if (!res->traj.t) {
        r->state = SO_RUN_FAILED;
        return rc ? rc : so_error_set(err, SO_ENUMERIC, "collocation gave no result");
    }
    r->state = rc == SO_OK ? SO_RUN_OK : res->interrupted ? SO_RUN_INTERRUPTED : SO_RUN_NOT_CONVERGED;
    so_error solve_err = err ? *err : (so_error){0};
    if (t->verify) {
        so_colloc_check chk;
        so_error e2 = {0};
        if (so_colloc_verify(t->m, t->s, res, 0, 0, &chk, &e2) == SO_OK) r->verify_max_dev = chk.max_dev;
        else if (!r->note[0]) snprintf(r->note, sizeof r->note, "verify: %.480s", e2.msg);
    }
    if (rc && !r->note[0]) snprintf(r->note, sizeof r->note, "%.400s (%.60s kept)", solve_err.msg, res->point);
    return rc;
}

static void free_result(so_task_result *r) { so_colloc_result_free(&r->col); }

static void metrics_of(const so_task_result *r, double *x)
{
    const so_model *m = r->spec->m;
    const so_colloc_result *res = &r->col;
    x[0] = res->converged;
    x[1] = res->iterations;
    x[2] = res->objective;
    x[3] = res->torque_term;
    x[4] = res->track_term;
    x[5] = res->constraint_violation;
    double T = res->traj.t[res->traj.n - 1] - res->traj.t[0];
    int nf = 0;
    for (int i = 0; i < m->ndof; i++) nf += res->free[i] != 0;
    x[6] = T > 0 ? sqrt(res->torque_term / T) : NAN;
    x[7] = T > 0 && nf ? sqrt(res->track_term / (T * nf)) * 180.0 / M_PI : NAN;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0 || !res->free[i]) continue;
        x[8 + j] = res->rms_error_deg[i];
        x[11 + j] = res->max_error_deg[i];
        x[14 + j] = res->peak_torque[i];
        x[17 + j] = res->torque_rms[i];
    }
    x[20] = r->verify_max_dev;
}

static so_motion *motion(const so_task_result *r)
{
    return so_traj_motion(r->spec->m, &r->col.traj,
                          r->col.converged ? "collocate_swing" : "collocate_swing_NOT_CONVERGED_best_iterate",
                          SO_TRAJ_ALL);
}

const so_task_def so_task_collocate_def = {
    .task = SO_TASK_COLLOCATE,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt collocate [--data FILE] [--model FILE.sd] [--out FILE.mot] [options]",
    .description = "Direct collocation (Ipopt): minimal hip and knee torques that track the data.",
    .epilogue = "",
    .default_out = "results/collocate_swing.mot",
    .defaults = defaults,
    .set = set,
    .check = check,
    .run = run,
    .free_result = free_result,
    .metrics_of = metrics_of,
    .motion = motion,
};
