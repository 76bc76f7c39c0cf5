/* Task "collocate": minimal-torque swing by direct collocation (Ipopt), as
 * swingopt collocate. */
#include "problem_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"nodes", "N", 1, "mesh nodes (default 101)"},
    {"scheme", "trapezoidal|hermite-simpson", 1, "collocation scheme (default hermite-simpson)"},
    {"track-weight", "W", 1, "tracking weight W, N^2 m^2 / rad^2 (default 1e6)"},
    {"free", "LIST", 1, "torque-driven coordinates (default hip,knee)"},
    {"torque-bound", "T", 1, "|tau| <= T N m (default none)"},
    {"fix-initial", NULL, 1, "free coordinates' q, u at t0 fixed to the data (default no)"},
    {"fix-final", NULL, 1, "... and at the end (default no)"},
    {"hessian", "exact|lbfgs", 1, "Hessian of the Lagrangian (default exact)"},
    {"derivatives", "cs|fd", 1, "complex step (default) or finite differences"},
    {"tol", "X", 1, "Ipopt tol and constr_viol_tol (default 1e-8)"},
    {"max-iter", "K", 1, "Ipopt iteration limit (default 500)"},
    {"verify", NULL, 1, "forward-simulate the solution and report the deviation (default no)"},
    SO_LIG_OPTION_ROWS(1, 0),
    SO_OUTPUT_ROWS("q, q_vel, q_acc, q_torque at the collocation points"),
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

static void defaults(so_problem *p)
{
    so_colloc_defaults(&p->col);
    /* the defaults of swingopt collocate */
    p->col.nodes = 101;
    p->col.track_weight = 1e6;
}

static int set(so_problem *p, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    if (!strcmp(key, "verify")) return so_opt_bool(v, key, file, line, &p->verify, err);
    return so_colloc_option(&p->col, p->m, key, v, file, line, err);
}

static int finish(so_problem *p, so_error *err)
{
    int rc = so_lig_finish(p, err);
    if (rc) return rc;
    p->col.ligaments = p->lig.n ? &p->lig : NULL;
    return SO_OK;
}

static int run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    const so_model *m = p->m;
    so_colloc_result res;
    memset(&res, 0, sizeof res);
    int rc = so_collocate(m, p->s, &p->col, &res, err);  /* serialises its Ipopt calls itself */
    if (rc == SO_EINPUT || !res.traj.t) {
        r->state = SO_RUN_FAILED;
        so_colloc_result_free(&res);
        return rc ? rc : so_error_set(err, SO_ENUMERIC, "collocation gave no result");
    }
    r->state = rc == SO_OK ? SO_RUN_OK : SO_RUN_NOT_CONVERGED;
    double *x = r->metric;
    x[0] = res.converged;
    x[1] = res.iterations;
    x[2] = res.objective;
    x[3] = res.torque_term;
    x[4] = res.track_term;
    x[5] = res.constraint_violation;
    double T = res.traj.t[res.traj.n - 1] - res.traj.t[0];
    int nf = 0;
    for (int i = 0; i < m->ndof; i++) nf += res.free[i] != 0;
    x[6] = T > 0 ? sqrt(res.torque_term / T) : NAN;
    x[7] = T > 0 && nf ? sqrt(res.track_term / (T * nf)) * 180.0 / M_PI : NAN;
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, so_joint3[j]);
        if (i < 0 || !res.free[i]) continue;
        x[8 + j] = res.rms_error_deg[i];
        x[11 + j] = res.max_error_deg[i];
        x[14 + j] = res.peak_torque[i];
        x[17 + j] = res.torque_rms[i];
    }
    so_error solve_err = err ? *err : (so_error){0};
    if (p->verify) {
        so_colloc_check chk;
        so_error e2 = {0};
        if (so_colloc_verify(m, p->s, &res, 0, 0, &chk, &e2) == SO_OK) x[20] = chk.max_dev;
        else if (!r->note[0]) snprintf(r->note, sizeof r->note, "verify: %.480s", e2.msg);
    }
    if (want_motion) {
        r->motion = so_traj_motion(m, &res.traj, "collocate_swing", SO_TRAJ_ALL);
        if (!r->motion) {
            so_colloc_result_free(&res);
            r->state = SO_RUN_FAILED;
            return so_error_set(err, SO_ENUMERIC, "out of memory");
        }
        snprintf(r->motion->name, sizeof r->motion->name, "%s",
                 res.converged ? "collocate_swing" : "collocate_swing_NOT_CONVERGED_best_iterate");
    }
    if (rc && !r->note[0]) snprintf(r->note, sizeof r->note, "%.400s (%.60s kept)", solve_err.msg, res.point);
    so_colloc_result_free(&res);
    return rc;
}

const so_task_def so_task_collocate_def = {
    SO_TASK_COLLOCATE, opts, (int)(sizeof opts / sizeof *opts), metrics,
    (int)(sizeof metrics / sizeof *metrics), defaults, set, finish, run,
};
