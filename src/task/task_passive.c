/* Task "passive": the initial hip and knee velocities that make a
 * torque-free leg (pelvis and ankle prescribed) follow the measured swing
 * (NLopt around CVODES with forward sensitivities).  The options, the run,
 * the summary, the report, the metrics and the figure, for swingopt
 * passive, problem files, sweeps and the lab alike. */
#include "task_internal.h"

#include "swingopt/plot.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (180.0 / M_PI)

static const so_task_option opts[] = {
    SO_TASK_OUTPUT_ROWS("best passive simulation, SIMM motion file with q, _vel,\n"
                        "_acc and _torque (the prescribed coordinates' generalized\n"
                        "forces; ligament moments at free joints)\n"
                        "(default results/for_pass_swing.mot)",
                        "overlay of passive and measured hip, knee and ankle angles\n"
                        "(PNG, SVG or PDF by the extension; default: --out with\n"
                        ".svg; none: no figure)"),
    {"free", "LIST", SO_OPT_BOTH, NULL, "problem",
     "passive joints whose initial velocity is searched\n"
     "(hip,knee; --free hip,knee,ankle frees the ankle too)"},
    {"weights", "Q=W,...", SO_OPT_BOTH, NULL, "problem", "objective weight per joint (1 for each free joint)"},
    {"end-weight", "W", SO_OPT_BOTH, NULL, "problem",
     "weight of the squared angle errors at the last sample,\n"
     "relative to the mean over all samples (0)"},
    SO_TASK_LIG_ROWS(SO_OPT_BOTH, SO_OPT_BOTH),
    {"algorithm", "NAME", SO_OPT_BOTH, NULL, "search",
     "NLopt local algorithm (LD_SLSQP); gradient-based LD_*\n"
     "(LD_SLSQP, LD_LBFGS, LD_MMA, ...) or derivative-free LN_*\n"
     "(LN_BOBYQA, LN_NELDERMEAD, LN_SBPLX, LN_COBYLA)"},
    {"global", "grid|none", SO_OPT_BOTH, NULL, "search",
     "grid: stages 1-3 (default); none: one local search\n"
     "from --start (default: the data's initial velocities)"},
    {"bounds", "LO,HI", SO_OPT_BOTH, NULL, "search", "bounds on every initial velocity, deg/s (-1000,1000)"},
    {"start", "Q=V,...", SO_OPT_BOTH, NULL, "search", "start of --global none, deg/s"},
    {"grid", "N", SO_OPT_BOTH, "7; 5 for 4 free joints", "search",
     "grid points per free joint: N^2 points for 2 joints,\nN^3 for 3"},
    {"starts", "N", SO_OPT_BOTH, "2 for up to two free joints; 4 else", "search",
     "at least N local searches: the grid points lower than\n"
     "their neighbours (at most --max-starts), then other low\n"
     "grid points that are not neighbours of a start\n"
     "(two run in parallel)"},
    {"max-starts", "N", SO_OPT_BOTH, "3", "search", "grid minima searched at most"},
    {"rtol-grid", "R", SO_OPT_BOTH, NULL, "search", "CVODES relative tolerance of the grid (1e-3)"},
    {"rtol-coarse", "R", SO_OPT_BOTH, NULL, "search", "of the local searches (1e-6)"},
    {"rtol", "R", SO_OPT_BOTH, NULL, "search",
     "of the polish and the written result (1e-8)\n(absolute tolerance: rtol / 100 each)"},
    {"step-tol", "X", SO_OPT_BOTH, "1e-5; 2e-3 for LN_*", "search",
     "convergence: Gauss-Newton step below X rad/s (LN_*\n"
     "algorithms compare values of f, which cannot resolve a\n"
     "smaller step at this integration noise)"},
    {"maxeval", "N", SO_OPT_BOTH, "50; 200 for LN_*", "search", "simulations per local search at most"},
    {"threads", "N", SO_OPT_BOTH, "2; in a sweep 1", "search",
     "threads for the grid and the local searches (in a sweep\nthe points run in parallel)"},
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

static int defaults(so_task_spec *t, so_error *err) { return so_passive_defaults(t->m, &t->pas, err); }

static int set(so_task_spec *t, const char *key, const char *v, const char *file, int line, so_error *err)
{
    return so_passive_option(&t->pas, t->m, key, v, file, line, err);
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    int rc = so_task_lig_finish(t, file, err);
    if (rc) return rc;
    so_passive_resolve_defaults(&t->pas);
    if (t->lig.n) {
        if (!t->pas.free[t->lig.lig[0].dof])
            return file ? so_error_at(err, SO_EINPUT, file, 0,
                                      "[passive] ligament = knee needs a free knee (free includes knee)")
                        : so_error_set(err, SO_EINPUT, "--ligament knee needs a free knee (--free includes knee)");
        t->pas.extra = so_ligament_extra;
        t->pas.extra_user = &t->lig;
    }
    return SO_OK;
}

/* The widened box of a coordinate whose answer lay on a bound of [lo, hi]:
 * centred on the data's initial velocity d, half-width twice the larger
 * distance from d to an end of the old box, so it holds the old box and
 * is at least twice as wide. */
static void widen(double d, double *lo, double *hi)
{
    double w = 2 * fmax(fabs(*hi - d), fabs(d - *lo));
    *lo = d - w;
    *hi = d + w;
}

/* Names and values of the coordinates of mask (non-zero entries) as
 * "hip_angle 1000 deg/s, ..." with their box */
static void bound_list(const so_task_result *r, const int *mask, const double *u, const double *lo,
                       const double *hi, char *buf, size_t n)
{
    const so_model *m = r->spec->m;
    buf[0] = 0;
    for (int j = 0; j < r->pas.nfree; j++) {
        int i = r->pas.free_dof[j];
        if (!mask[i]) continue;
        size_t l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s %.2f deg/s on the %s bound of [%.0f, %.0f]", l ? ", " : "", m->dof_name[i],
                 u[i] * DEG, mask[i] > 0 ? "upper" : "lower", lo[i] * DEG, hi[i] * DEG);
    }
}

/* the grid and the local searches run on --threads threads; the polish
 * on one (so_passive_opts.serial) */
static int busy_threads(const so_task_spec *t) { return so_passive_busy_threads(&t->pas); }

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    so_passive_opts o = t->pas;
    o.progress = t->progress;
    o.progress_user = t->progress_user;
    o.cancel = t->cancel;
    o.cancel_user = t->cancel_user;
    o.serial = t->serial;
    o.serial_user = t->serial_user;
    int rc = so_passive(t->m, t->s, &o, &r->pas, err);
    if (rc == SO_EINPUT) return rc;
    /* Issue 14 item 5: an answer on a bound of the box is the best point in
     * the box, not the minimum the search is for (the box is a search aid,
     * not a property of the leg).  Search once more in a widened box. */
    if ((rc == SO_OK || rc == SO_ENUMERIC) && r->pas.sim.traj.t && !r->pas.interrupted && r->pas.at_bound) {
        r->pas_widened = 1;
        memcpy(r->pas_first_at, r->pas.at_bound_dof, sizeof r->pas_first_at);
        memcpy(r->pas_first_u, r->pas.init_u, sizeof r->pas_first_u);
        for (int i = 0; i < t->m->ndof; i++) {
            if (r->pas.at_bound_dof[i]) widen(r->pas.data_u[i], &o.lower[i], &o.upper[i]);
            r->pas_lower[i] = o.lower[i];
            r->pas_upper[i] = o.upper[i];
        }
        const so_passive_result first = r->pas;
        so_passive_result_free(&r->pas);
        memset(&r->pas, 0, sizeof r->pas);
        so_error_clear(err);
        rc = so_passive(t->m, t->s, &o, &r->pas, err);
        if (rc == SO_EINPUT) return rc;
        /* the counts cover both searches */
        r->pas.simulations += first.simulations;
        r->pas.sim_grid += first.sim_grid;
        r->pas.sim_local += first.sim_local;
        r->pas.sim_polish += first.sim_polish;
        r->pas.sim_sens += first.sim_sens;
        if ((rc == SO_OK || rc == SO_ENUMERIC) && r->pas.sim.traj.t && !r->pas.interrupted && r->pas.at_bound) {
            char list[400];
            bound_list(r, r->pas.at_bound_dof, r->pas.init_u, o.lower, o.upper, list, sizeof list);
            snprintf(r->pas.note, sizeof r->pas.note, "at the bound of the widened box (%.200s)", list);
            r->pas.converged = 0;
            rc = so_error_set(err, SO_ENUMERIC, "passive search: %s", r->pas.note);
        }
    }
    if (rc && !r->pas.sim.traj.t) {
        r->state = SO_RUN_FAILED;
        return rc;
    }
    r->state = rc == SO_OK ? SO_RUN_OK : r->pas.interrupted ? SO_RUN_INTERRUPTED : SO_RUN_NOT_CONVERGED;
    if (rc) snprintf(r->note, sizeof r->note, "%.500s", r->pas.note[0] ? r->pas.note : (err ? err->msg : ""));
    return rc;
}

static void free_result(so_task_result *r) { so_passive_result_free(&r->pas); }

static void metrics_of(const so_task_result *r, double *x)
{
    const so_model *m = r->spec->m;
    const so_passive_result *res = &r->pas;
    x[0] = res->objective_rms * DEG;
    double ss = 0;
    int nf = 0;
    for (int j = 0; j < res->nfree; j++) {
        int i = res->free_dof[j];
        ss += res->rms[i] * res->rms[i];
        nf++;
    }
    x[1] = nf ? sqrt(ss / nf) * DEG : NAN;
    x[2] = res->objective;
    x[3] = res->converged;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0) continue;
        if (r->spec->pas.free[i]) {
            x[4 + j] = res->init_u[i] * DEG;
            x[7 + j] = res->data_u[i] * DEG;
        }
        x[10 + j] = res->rms[i] * DEG;
        x[13 + j] = res->max[i] * DEG;
    }
    x[16] = res->newton_step;
    x[17] = res->at_bound;
    x[18] = res->local_minima;
    x[19] = res->simulations;
}

/* The motion table's name: the output's stem (or the default), marked when
 * the point is not a converged one. */
static void motion_name(const so_task_result *r, const char *fallback, char *name, size_t n)
{
    if (r->spec->out[0]) so_path_stem(r->spec->out, name, n);
    else snprintf(name, n, "%s", fallback);
    if (r->state == SO_RUN_INTERRUPTED) strncat(name, "_interrupted", n - strlen(name) - 1);
    else if (r->state != SO_RUN_OK) strncat(name, "_not_converged", n - strlen(name) - 1);
}

static so_motion *motion(const so_task_result *r)
{
    char name[256];
    motion_name(r, "for_pass_swing", name, sizeof name);
    return so_traj_motion(r->spec->m, &r->pas.sim.traj, name, SO_TRAJ_ALL);
}

static int plot(const so_task_result *r, const char *path, so_error *err)
{
    const so_model *m = r->spec->m;
    so_motion *mo = motion(r), *md = so_traj_motion(m, r->spec->s, NULL, 0);
    int rc = (mo && md) ? SO_OK : so_error_set(err, SO_EENV, "out of memory");
    if (!rc) {
        const so_motion *tabs[2] = {md, mo};
        const char *labels[2] = {"measured", r->state == SO_RUN_OK            ? "passive"
                                             : r->state == SO_RUN_INTERRUPTED ? "passive (interrupted, best so far)"
                                                                              : "passive (not converged)"};
        char title[256];
        int ankle = so_model_role_dof(m, SO_ROLE_ANKLE);
        snprintf(title, sizeof title, "Passive swing%s%s vs measured",
                 ankle >= 0 && r->spec->pas.free[ankle] ? ", free ankle," : "", r->spec->lig.n ? ", knee ligament," : "");
        so_plot_opts popt = {0};
        popt.title = title;
        rc = so_plot_angles(path, tabs, labels, 2, &popt, err);
    }
    so_motion_free(mo);
    so_motion_free(md);
    return rc;
}

static const char *status_of(const so_task_result *r)
{
    return r->state == SO_RUN_OK ? "converged" : r->state == SO_RUN_INTERRUPTED ? "interrupted" : "not_converged";
}

static void joint_errors(const so_task_result *r, int hka[3], double rms3[3], double max3[3])
{
    so_task_hka(r->spec->m, hka);
    for (int k = 0; k < 3; k++) {
        rms3[k] = hka[k] >= 0 ? r->pas.rms[hka[k]] * DEG : NAN;
        max3[k] = hka[k] >= 0 ? r->pas.max[hka[k]] * DEG : NAN;
    }
}

static const char *ligament_model_name(const so_task_spec *t) { return t->ligc.model ? "riener" : "anderson"; }

static int summary(const so_task_result *r, so_summary *js, so_error *err)
{
    const so_task_spec *t = r->spec;
    const so_model *m = t->m;
    const so_passive_opts *po = &t->pas;
    const so_passive_result *res = &r->pas;
    int hka[3];
    double rms3[3], max3[3];
    joint_errors(r, hka, rms3, max3);
    so_summary_set_string(js, "status", status_of(r), err);
    so_summary_set_string(js, "command", "passive", err);
    so_summary_set_string(js, "data", t->s->source, err);
    so_summary_set_string(js, "model", m->source, err);
    char freenames[256] = "";
    for (int j = 0; j < res->nfree; j++) {
        char path[128];
        int i = res->free_dof[j];
        snprintf(path, sizeof path, "initial_velocity_deg_s.%s", m->dof_name[i]);
        so_summary_set_number(js, path, res->init_u[i] * DEG, err);
        snprintf(path, sizeof path, "data_initial_velocity_deg_s.%s", m->dof_name[i]);
        so_summary_set_number(js, path, res->data_u[i] * DEG, err);
        snprintf(path, sizeof path, "gradient.%s", m->dof_name[i]);
        so_summary_set_number(js, path, res->gradient[i], err);
        if (j) strcat(freenames, ",");
        strncat(freenames, m->dof_name[i], sizeof freenames - strlen(freenames) - 1);
    }
    so_summary_set_string(js, "free", freenames, err);
    so_summary_set_joints(js, "rms_error_deg", rms3, err);
    so_summary_set_joints(js, "max_error_deg", max3, err);
    so_summary_set_number(js, "objective", res->objective_rms * DEG, err);
    so_summary_set_string(js, "objective_is", "sqrt of the weighted mean square joint-angle error plus end term, deg",
                          err);
    so_summary_set_number(js, "objective_mean_square_rad2", res->objective, err);
    so_summary_set_int(js, "simulations", res->simulations, err);
    so_summary_set_int(js, "simulations_by_stage.grid", res->sim_grid, err);
    so_summary_set_int(js, "simulations_by_stage.local", res->sim_local, err);
    so_summary_set_int(js, "simulations_by_stage.polish", res->sim_polish, err);
    so_summary_set_int(js, "simulations_by_stage.with_sensitivities", res->sim_sens, err);
    so_summary_set_int(js, "local_minima", res->local_minima, err);
    so_summary_set_int(js, "local_searches", res->local_searches, err);
    cJSON *arr = cJSON_AddArrayToObject(so_summary_root(js), "minima");
    for (int q = 0; arr && q < res->local_minima; q++) {
        cJSON *o = cJSON_CreateObject(), *iv = cJSON_AddObjectToObject(o, "initial_velocity_deg_s");
        for (int j = 0; j < res->nfree; j++) {
            int i = res->free_dof[j];
            cJSON_AddNumberToObject(iv, m->dof_name[i], res->minima[q].p[i] * DEG);
        }
        cJSON_AddNumberToObject(o, "objective", sqrt(res->minima[q].objective) * DEG);
        cJSON_AddNumberToObject(o, "starts", res->minima[q].starts);
        cJSON_AddItemToArray(arr, o);
    }
    so_summary_set_string(js, "search.global", po->global == SO_PASSIVE_GLOBAL_GRID ? "grid" : "none", err);
    so_summary_set_int(js, "search.grid_points", res->grid_points, err);
    so_summary_set_number(js, "search.bounds_deg_s.lower", po->lower[res->free_dof[0]] * DEG, err);
    so_summary_set_number(js, "search.bounds_deg_s.upper", po->upper[res->free_dof[0]] * DEG, err);
    so_summary_set_string(js, "search.algorithm", nlopt_algorithm_to_string((nlopt_algorithm)po->algorithm), err);
    so_summary_set_string(js, "search.nlopt_result", res->nlopt_result_name, err);
    so_summary_set_bool(js, "search.stopped_by_step_test", res->stopped_by_step, err);
    so_summary_set_int(js, "search.quasi_newton_steps_after_nlopt", res->gn_steps, err);
    so_summary_set_number(js, "search.gauss_newton_step_rad_s", res->newton_step, err);
    so_summary_set_bool(js, "search.at_bound", res->at_bound, err);
    so_summary_set_number(js, "search.rtol_grid", po->rtol_grid, err);
    so_summary_set_number(js, "search.rtol_coarse", po->rtol_coarse, err);
    so_summary_set_number(js, "search.rtol", po->rtol, err);
    /* the tolerances of the written result's simulation: rtol, or rtol/10
     * after a stalled polish; atol = rtol/100; as CVODES used them */
    so_summary_set_number(js, "search.rtol_result", res->sim.tol_adjusted ? res->sim.rtol_used : res->rtol_final, err);
    so_summary_set_number(js, "search.atol_result",
                          res->sim.tol_adjusted ? res->sim.atol_used : res->rtol_final / 100, err);
    so_summary_set_bool(js, "search.tolerances_adjusted", res->sim.tol_adjusted, err);
    so_summary_set_number(js, "search.step_tol_rad_s", res->step_tol, err);
    so_summary_set_number(js, "search.end_weight", po->end_weight, err);
    if (r->pas_widened) {
        /* only when it happened (the summaries of searches that end inside
         * the box are as before) */
        for (int j = 0; j < res->nfree; j++) {
            int i = res->free_dof[j];
            if (!r->pas_first_at[i]) continue;
            char path[160];
            snprintf(path, sizeof path, "search.widened.first_answer_deg_s.%s", m->dof_name[i]);
            so_summary_set_number(js, path, r->pas_first_u[i] * DEG, err);
            snprintf(path, sizeof path, "search.widened.bounds_deg_s.%s.lower", m->dof_name[i]);
            so_summary_set_number(js, path, r->pas_lower[i] * DEG, err);
            snprintf(path, sizeof path, "search.widened.bounds_deg_s.%s.upper", m->dof_name[i]);
            so_summary_set_number(js, path, r->pas_upper[i] * DEG, err);
        }
        so_summary_set_bool(js, "search.widened.at_bound", res->at_bound, err);
    }
    if (res->note[0]) so_summary_set_string(js, "note", res->note, err);
    if (t->lig.n) {
        const so_ligament *l = &t->lig.lig[0];
        so_summary_set_string(js, "ligament.joint", m->dof_name[l->dof], err);
        so_summary_set_string(js, "ligament.model", ligament_model_name(t), err);
        so_summary_set_number(js, "ligament.k_Nm", l->k_upper, err);
        so_summary_set_number(js, "ligament.shape_per_rad", l->s_upper, err);
        so_summary_set_number(js, "ligament.limit_deg", l->upper * DEG, err);
        so_summary_set_number(js, "ligament.damping_Nms_per_rad", l->damping, err);
        double peak = 0;
        for (int k = 0; k < res->sim.traj.n; k++) {
            double x = res->sim.traj.tau[(size_t)k * m->ndof + l->dof];
            if (fabs(x) > fabs(peak)) peak = x;
        }
        so_summary_set_number(js, "ligament.peak_moment_Nm", peak, err);
    } else {
        so_summary_set_null(js, "ligament", err);
    }
    if (t->out[0]) so_summary_set_string(js, "out", t->out, err);
    if (t->plot[0]) so_summary_set_string(js, "plot", t->plot, err);
    return so_summary_set_number(js, "wall_seconds", r->wall_seconds, err);
}

static void report(const so_task_result *r, FILE *f)
{
    const so_task_spec *t = r->spec;
    const so_model *m = t->m;
    const so_passive_opts *po = &t->pas;
    const so_passive_result *res = &r->pas;
    const char *algname = nlopt_algorithm_to_string((nlopt_algorithm)po->algorithm);
    int hka[3];
    double rms3[3], max3[3];
    joint_errors(r, hka, rms3, max3);
    const char *state = r->state == SO_RUN_OK ? "converged" : r->state == SO_RUN_INTERRUPTED ? "INTERRUPTED" : "NOT CONVERGED";
    fprintf(f, "passive swing of %s: pelvis", t->s->source);
    for (int i = 0; i < m->ndof; i++)
        if (!po->free[i] && m->dof_kind[i] == SO_AXIS_ROT && m->dof_role[i] != SO_ROLE_PELVIS_TILT)
            fprintf(f, ", %s", m->dof_name[i]);
    fprintf(f, " follow the data; ");
    for (int j = 0; j < res->nfree; j++) fprintf(f, "%s%s", j ? ", " : "", m->dof_name[res->free_dof[j]]);
    fprintf(f, " free with zero torque%s\n", t->lig.n ? " plus the knee ligament moment" : "");
    if (t->lig.n) {
        const so_ligament *l = &t->lig.lig[0];
        fprintf(f, "  knee ligament (%s): %.3g N m x exp(%.4g/rad x (knee_angle - %.2f deg)), damping %.3g N m s/rad\n",
                ligament_model_name(t), l->k_upper, l->s_upper, l->upper * DEG, l->damping);
    }
    fprintf(f, "  %s: best initial velocities", state);
    for (int j = 0; j < res->nfree; j++) {
        int i = res->free_dof[j];
        fprintf(f, "%s %s %.3f deg/s", j ? "," : "", m->dof_name[i], res->init_u[i] * DEG);
    }
    fprintf(f, "\n    (the data's initial velocities:");
    for (int j = 0; j < res->nfree; j++) fprintf(f, "%s %.3f deg/s", j ? "," : "", res->data_u[res->free_dof[j]] * DEG);
    fprintf(f, ")\n");
    fprintf(f, "  joint-angle error of the passive swing against the data (%d samples):\n", res->sim.traj.n);
    fprintf(f, "    %-12s %10s %10s\n", "", "RMS (deg)", "max (deg)");
    for (int k = 0; k < 3; k++)
        if (hka[k] >= 0)
            fprintf(f, "    %-12s %10.3f %10.3f%s\n", m->dof_name[hka[k]], rms3[k], max3[k],
                    po->free[hka[k]] ? "" : "  (prescribed)");
    fprintf(f, "  objective (weighted RMS angle error): %.4f deg\n", res->objective_rms * DEG);
    if (po->global == SO_PASSIVE_GLOBAL_GRID)
        fprintf(f, "  search: %d-point grid over [%.0f, %.0f] deg/s, %d local search%s with %s -> %d distinct local minim%s\n",
                res->grid_points, po->lower[res->free_dof[0]] * DEG, po->upper[res->free_dof[0]] * DEG,
                res->local_searches, res->local_searches == 1 ? "" : "es", algname, res->local_minima,
                res->local_minima == 1 ? "um" : "a");
    else
        fprintf(f, "  search: one local search with %s from the start point\n", algname);
    for (int q = 0; q < res->local_minima && res->local_minima > 1; q++) {
        fprintf(f, "    minimum %d:", q + 1);
        for (int j = 0; j < res->nfree; j++)
            fprintf(f, " %s %.2f", m->dof_name[res->free_dof[j]], res->minima[q].p[res->free_dof[j]] * DEG);
        fprintf(f, " deg/s, objective %.4f deg (%d start%s)\n", sqrt(res->minima[q].objective) * DEG,
                res->minima[q].starts, res->minima[q].starts == 1 ? "" : "s");
    }
    if (r->pas_widened) {
        char list[400];
        bound_list(r, r->pas_first_at, r->pas_first_u, po->lower, po->upper, list, sizeof list);
        fprintf(f, "  warning: the first search ended on a bound of the box (%s);\n", list);
        fprintf(f, "    searched again in a box widened around the data's initial velocity:");
        for (int j = 0, k = 0; j < res->nfree; j++) {
            int i = res->free_dof[j];
            if (r->pas_first_at[i])
                fprintf(f, "%s %s [%.0f, %.0f] deg/s", k++ ? "," : "", m->dof_name[i], r->pas_lower[i] * DEG,
                        r->pas_upper[i] * DEG);
        }
        fprintf(f, "\n    %s\n", res->at_bound ? "the answer is still on a bound of the widened box: not converged"
                                               : "the answer lies inside the widened box");
    }
    if (r->state == SO_RUN_OK) {
        if (res->gn_steps)
            fprintf(f, "  converged: Gauss-Newton step %.2g rad/s <= %.2g (NLopt stopped: %s; then %d quasi-Newton step%s)\n",
                    res->newton_step, res->step_tol, so_passive_stop_words(res->nlopt_result_name, 0), res->gn_steps,
                    res->gn_steps == 1 ? "" : "s");
        else
            fprintf(f, "  converged: Gauss-Newton step %.2g rad/s <= %.2g (%s%s)\n", res->newton_step, res->step_tol,
                    res->stopped_by_step ? "the search stopped at this step test" : "NLopt stopped: ",
                    res->stopped_by_step ? "" : so_passive_stop_words(res->nlopt_result_name, 0));
    } else {
        fprintf(f, "  %s: %s; the best point found is written\n", state, res->note);
    }
    fprintf(f, "  %d simulations (%d grid, %d local, %d polish; %d with sensitivities), %.3f s\n", res->simulations,
            res->sim_grid, res->sim_local, res->sim_polish, res->sim_sens, r->wall_seconds);
}

const so_task_def so_task_passive_def = {
    .task = SO_TASK_PASSIVE,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt passive [--data FILE] [--model FILE.sd] [--out FILE.mot]\n"
             "                        [--plot FILE.png|svg|pdf|none] [--summary FILE.json] [options]",
    .description =
        "The lab's passive swing: pelvis (tx, ty, rotation) and ankle follow the data\n"
        "(positions, speeds and accelerations at every integrator step, as sdpres and\n"
        "sdpresacc did); hip and knee are free with zero joint torque.  NLopt searches\n"
        "the initial hip and knee angular velocities that minimise the joint-angle\n"
        "error against the data over the swing; the initial angles are the data's.\n\n"
        "Objective: the weighted mean square of the free joints' angle errors over\n"
        "all samples, plus an optional end-of-swing term; reported as its square\n"
        "root in degrees (by default the RMS of the hip and knee errors).\n"
        "Gradients: CVODES forward sensitivities of the trajectory with respect to\n"
        "the initial velocities (exact to integration tolerance; in the polish,\n"
        "which decides convergence, they pass CVODES's error test at every step,\n"
        "in the local searches they follow the state's steps).\n"
        "Search: (1) a coarse grid over the bounds at loose tolerance; (2) a local\n"
        "search (--algorithm) from each grid point lower than all its neighbours\n"
        "(see --starts); results within 0.02 rad/s are one local minimum; (3) the\n"
        "best minimum polished at --rtol (then, if NLopt stops short, up to 4\n"
        "quasi-Newton steps on the exact gradient, and 4 more at rtol/10).\n"
        "Converged means the Gauss-Newton step H^-1 g at the result (H from the\n"
        "sensitivities) is below --step-tol.\n\n"
        "At a bound: --bounds only confine the search; an answer on a bound is the\n"
        "best point of the box, not a minimum of the objective.  Then the search runs\n"
        "once more, each coordinate on a bound in a box centred on the data's initial\n"
        "velocity with twice the half-width that holds the old box, and the output\n"
        "gives a warning line (summary: search.widened).  Exit status: 0 if the answer\n"
        "lies inside the widened box (it is an interior minimum: the result stands,\n"
        "only the first box was too small); 1 if it is still on a bound (the passive\n"
        "leg needs an initial velocity beyond twice the box to follow the data: no\n"
        "minimum was found, which scripts must notice; the best point is written,\n"
        "labelled not converged).",
    .epilogue = "exit status: 0 converged (inside the box, or inside the widened box: see above);\n"
                "1 the search stopped early, a simulation failed or the answer is on a bound of\n"
                "the widened box (the best point is still written, labelled not converged);\n"
                "2 bad input;\n"
                "3 interrupted by SIGINT/SIGTERM: the search stops at its next simulation and\n"
                "the best point so far is written, labelled interrupted (a second signal stops\n"
                "at once, writing nothing)\n"
                SO_EENV_HELP,
    .default_out = "results/for_pass_swing.mot",
    .default_plot = "",
    .defaults = defaults,
    .set = set,
    .check = check,
    .run = run,
    .busy_threads = busy_threads,
    .free_result = free_result,
    .summary = summary,
    .report = report,
    .metrics_of = metrics_of,
    .motion = motion,
    .plot = plot,
};
