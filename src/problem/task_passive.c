/* Task "passive": the initial joint velocities of the passive swing (NLopt
 * around CVODES), as swingopt passive. */
#include "problem_internal.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)

static const so_task_option opts[] = {
    {"free", "LIST", 1, "passive joints whose initial velocity is searched (default hip,knee)"},
    {"weights", "Q=W,...", 1, "objective weight per joint (default 1 for each free joint)"},
    {"end-weight", "W", 1, "weight of the squared errors at the last sample (default 0)"},
    SO_LIG_OPTION_ROWS(1, 1),
    {"algorithm", "NAME", 1, "NLopt local algorithm (default LD_SLSQP)"},
    {"global", "grid|none", 1, "coarse grid then local searches (default), or one local search"},
    {"bounds", "LO,HI", 1, "bounds on every initial velocity, deg/s (default -1000,1000)"},
    {"start", "Q=V,...", 1, "start of global = none, deg/s (default: the data's)"},
    {"grid", "N", 1, "grid points per free joint (default 7 for 2 joints)"},
    {"starts", "N", 1, "local searches at least (default 2 for two free joints, 4 for three)"},
    {"max-starts", "N", 1, "grid minima searched at most (default 3)"},
    {"rtol-grid", "R", 1, "CVODES rtol of the grid (default 1e-3)"},
    {"rtol-coarse", "R", 1, "of the local searches (default 1e-6)"},
    {"rtol", "R", 1, "of the polish (default 1e-8)"},
    {"step-tol", "X", 1, "convergence: Gauss-Newton step below X rad/s"},
    {"maxeval", "N", 1, "simulations per local search at most"},
    {"threads", "N", 1, "threads of one search (default 2; in a sweep 1: the points run in parallel)"},
    SO_OUTPUT_ROWS("the best passive simulation"),
};

static const char *const metrics[] = {
    "objective", "error_rms_deg", "objective_mean_square_rad2", "converged",
    "initial_velocity_deg_s.hip_angle", "initial_velocity_deg_s.knee_angle",
    "initial_velocity_deg_s.ankle_angle",
    "data_initial_velocity_deg_s.hip_angle", "data_initial_velocity_deg_s.knee_angle",
    "data_initial_velocity_deg_s.ankle_angle",
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "newton_step", "at_bound", "local_minima", "simulations",
};

static void defaults(so_problem *p)
{
    so_error e = {0};
    p->pas_defaults_rc = so_passive_defaults(p->m, &p->pas, &e);
}

static int set(so_problem *p, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    if (p->pas_defaults_rc)
        return so_error_at(err, SO_EINPUT, file, line, "passive: the model needs hip_angle and knee_angle");
    if (!strcmp(key, "threads")) p->pas_threads_set = 1;
    return so_passive_option(&p->pas, p->m, key, v, file, line, err);
}

static int finish(so_problem *p, so_error *err)
{
    if (p->pas_defaults_rc)
        return so_error_at(err, SO_EINPUT, p->file, 0, "passive: the model needs hip_angle and knee_angle");
    int rc = so_lig_finish(p, err);
    if (rc) return rc;
    if (p->lig.n) {
        if (!p->pas.free[p->lig.lig[0].dof])
            return so_error_at(err, SO_EINPUT, p->file, 0,
                               "[passive] ligament = knee needs a free knee (free includes knee)");
        p->pas.extra = so_ligament_extra;
        p->pas.extra_user = &p->lig;
    }
    return SO_OK;
}

static int run(const so_problem *p, int want_motion, so_run_result *r, so_error *err)
{
    const so_model *m = p->m;
    so_passive_result res;
    memset(&res, 0, sizeof res);
    int rc = so_passive(m, p->s, &p->pas, &res, err);
    if (rc == SO_EINPUT || (rc && !res.sim.traj.t)) {
        r->state = SO_RUN_FAILED;
        so_passive_result_free(&res);
        return rc;
    }
    r->state = rc == SO_OK ? SO_RUN_OK : SO_RUN_NOT_CONVERGED;
    if (rc) snprintf(r->note, sizeof r->note, "%.500s", res.note[0] ? res.note : (err ? err->msg : ""));
    double *x = r->metric;
    x[0] = res.objective_rms * DEG;
    double ss = 0;
    int nf = 0;
    for (int j = 0; j < res.nfree; j++) {
        int i = res.free_dof[j];
        ss += res.rms[i] * res.rms[i];
        nf++;
    }
    x[1] = nf ? sqrt(ss / nf) * DEG : NAN;
    x[2] = res.objective;
    x[3] = res.converged;
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, so_joint3[j]);
        if (i < 0) continue;
        if (p->pas.free[i]) {
            x[4 + j] = res.init_u[i] * DEG;
            x[7 + j] = res.data_u[i] * DEG;
        }
        x[10 + j] = res.rms[i] * DEG;
        x[13 + j] = res.max[i] * DEG;
    }
    x[16] = res.newton_step;
    x[17] = res.at_bound;
    x[18] = res.local_minima;
    x[19] = res.simulations;
    if (want_motion) {
        r->motion = so_traj_motion(m, &res.sim.traj, res.converged ? "for_pass_swing"
                                                             : "for_pass_swing_not_converged", SO_TRAJ_ALL);
        if (!r->motion) {
            r->state = SO_RUN_FAILED;
            rc = so_error_set(err, SO_ENUMERIC, "out of memory");
        }
    }
    so_passive_result_free(&res);
    return rc;
}

const so_task_def so_task_passive_def = {
    SO_TASK_PASSIVE, opts, (int)(sizeof opts / sizeof *opts), metrics,
    (int)(sizeof metrics / sizeof *metrics), defaults, set, finish, run,
};
