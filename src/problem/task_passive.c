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
    {"starts", "N", 1, "local searches from the grid at most (default 3)"},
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

/* Q=V,... as given (deg/s or plain weights), as swingopt passive takes them. */
static int named(const so_problem *p, const char *v, const char *key, const char *file, int line,
                 double *val, int *set, so_error *err)
{
    return so_opt_dof_values(p->m, v, key, file, line, 0, set ? set : (int[SO_MAX_DOF]){0}, val, err);
}

static int set(so_problem *p, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    const so_model *m = p->m;
    so_passive_opts *o = &p->pas;
    int rc = SO_OK;
    if (p->pas_defaults_rc)
        return so_error_at(err, SO_EINPUT, file, line, "passive: the model needs hip_angle and knee_angle");
    if (!strcmp(key, "free")) {
        int mask[SO_MAX_DOF];
        if ((rc = so_opt_dofs(m, v, key, file, line, mask, err))) return rc;
        int nfree = 0;
        for (int i = 0; i < m->ndof; i++) {
            if (mask[i] && (m->dof_kind[i] != SO_AXIS_ROT || !strncmp(m->dof_name[i], "pelvis", 6)))
                return so_error_at(err, SO_EINPUT, file, line,
                                   "free: %s cannot be free (the pelvis follows the data)", m->dof_name[i]);
            nfree += mask[i];
        }
        if (nfree == 0) return so_error_at(err, SO_EINPUT, file, line, "free: no joint given");
        if (nfree > SO_PASSIVE_MAX_FREE)
            return so_error_at(err, SO_EINPUT, file, line, "free: at most %d joints", SO_PASSIVE_MAX_FREE);
        for (int i = 0; i < m->ndof; i++) {
            o->free[i] = mask[i];
            o->weight[i] = mask[i] ? 1.0 : 0.0;
        }
    } else if (!strcmp(key, "weights")) {
        if ((rc = named(p, v, key, file, line, o->weight, NULL, err))) return rc;
        for (int i = 0; i < m->ndof; i++)
            if (o->weight[i] < 0)
                return so_error_at(err, SO_EINPUT, file, line, "weights: weight of %s must be >= 0",
                                   m->dof_name[i]);
    } else if (!strcmp(key, "end-weight")) {
        if (!(rc = so_opt_double(v, key, file, line, &o->end_weight, err)) && o->end_weight < 0)
            rc = so_error_at(err, SO_EINPUT, file, line, "end-weight must be >= 0");
    } else if (!strcmp(key, "algorithm")) {
        char up[64];
        snprintf(up, sizeof up, "%s", v);
        for (char *q = up; *q; q++)
            if (*q >= 'a' && *q <= 'z') *q = (char)(*q - 'a' + 'A');
        int alg = (int)nlopt_algorithm_from_string(!strncmp(up, "NLOPT_", 6) ? up + 6 : up);
        if (alg < 0)
            return so_error_at(err, SO_EINPUT, file, line,
                               "algorithm: unknown NLopt algorithm '%s' (e.g. LD_SLSQP, LN_BOBYQA)", v);
        const char *name = nlopt_algorithm_to_string((nlopt_algorithm)alg);
        if (name[0] != 'L' || !strncmp(name, "LD_AUGLAG", 9) || !strncmp(name, "LN_AUGLAG", 9))
            return so_error_at(err, SO_EINPUT, file, line,
                               "algorithm: %s is not a local algorithm (use LD_* or LN_*)", name);
        o->algorithm = alg;
    } else if (!strcmp(key, "global")) {
        static const char *const g[2] = {"grid", "none"};
        int k = 0;
        if (!(rc = so_opt_choice(v, key, file, line, g, 2, &k, err)))
            o->global = k ? SO_PASSIVE_GLOBAL_NONE : SO_PASSIVE_GLOBAL_GRID;
    } else if (!strcmp(key, "bounds")) {
        char buf[SO_VALUE_MAX];
        snprintf(buf, sizeof buf, "%s", v);
        char *comma = strchr(buf, ',');
        double lo, hi;
        if (!comma) return so_error_at(err, SO_EINPUT, file, line, "bounds: expected LO,HI in deg/s, got '%s'", v);
        *comma = '\0';
        if ((rc = so_opt_double(buf, key, file, line, &lo, err))) return rc;
        if ((rc = so_opt_double(comma + 1, key, file, line, &hi, err))) return rc;
        if (!(lo < hi)) return so_error_at(err, SO_EINPUT, file, line, "bounds: LO must be below HI");
        for (int i = 0; i < m->ndof; i++) {
            o->lower[i] = lo / DEG;
            o->upper[i] = hi / DEG;
        }
    } else if (!strcmp(key, "start")) {
        double st[SO_MAX_DOF] = {0};
        int s2[SO_MAX_DOF] = {0};
        if ((rc = named(p, v, key, file, line, st, s2, err))) return rc;
        for (int i = 0; i < m->ndof; i++)
            if (s2[i]) {
                o->start_set[i] = 1;
                o->start[i] = st[i] / DEG;
            }
    } else if (!strcmp(key, "grid")) {
        if (!(rc = so_opt_int(v, key, file, line, &o->grid, err)) && (o->grid < 2 || o->grid > 101))
            rc = so_error_at(err, SO_EINPUT, file, line, "grid must be 2..101");
    } else if (!strcmp(key, "starts")) {
        if (!(rc = so_opt_int(v, key, file, line, &o->max_starts, err)) &&
            (o->max_starts < 1 || o->max_starts > SO_PASSIVE_MAX_MINIMA))
            rc = so_error_at(err, SO_EINPUT, file, line, "starts must be 1..%d", SO_PASSIVE_MAX_MINIMA);
    } else if (!strcmp(key, "rtol-grid") || !strcmp(key, "rtol-coarse") || !strcmp(key, "rtol")) {
        double *x = !strcmp(key, "rtol") ? &o->rtol : !strcmp(key, "rtol-grid") ? &o->rtol_grid : &o->rtol_coarse;
        if (!(rc = so_opt_double(v, key, file, line, x, err)) && !(*x > 0 && *x < 0.1))
            rc = so_error_at(err, SO_EINPUT, file, line, "%s must be in (0, 0.1)", key);
    } else if (!strcmp(key, "step-tol")) {
        if (!(rc = so_opt_double(v, key, file, line, &o->step_tol, err)) && !(o->step_tol > 0))
            rc = so_error_at(err, SO_EINPUT, file, line, "step-tol must be > 0");
    } else if (!strcmp(key, "maxeval")) {
        if (!(rc = so_opt_int(v, key, file, line, &o->maxeval, err)) && o->maxeval < 2)
            rc = so_error_at(err, SO_EINPUT, file, line, "maxeval must be >= 2");
    } else if (!strcmp(key, "threads")) {
        if (!(rc = so_opt_int(v, key, file, line, &o->threads, err)) && (o->threads < 1 || o->threads > 16))
            rc = so_error_at(err, SO_EINPUT, file, line, "threads must be 1..16");
        p->pas_threads_set = 1;
    } else {
        rc = so_error_at(err, SO_EINPUT, file, line, "[passive] unhandled key '%s'", key);
    }
    return rc;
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
    if (rc == SO_EINPUT || (rc && !res.sim.t)) {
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
        r->motion = so_sim_motion(m, &res.sim, res.converged ? "for_pass_swing"
                                                             : "for_pass_swing_not_converged");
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
