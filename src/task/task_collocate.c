/* Task "collocate": minimal-torque swing by direct collocation (Ipopt), as
 * swingopt collocate. */
#include "task_internal.h"

#include "swingopt/plot_collocate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"nodes", "N", SO_OPT_BOTH, NULL, "problem",
     "mesh nodes, N - 1 equal intervals (default 101); Hermite-\n"
     "Simpson adds the N - 1 midpoints as collocation points;\n"
     "3..12801.  Measured (Hermite-Simpson, 3 Ipopt iterations,\n"
     "release build, 2 cores under a load of 1.5-2.8): memory\n"
     "about 17 kB per node (14 MB at N = 101, 68 MB at 3201,\n"
     "231 MB at 12801); time about linear up to 3201 (N^0.94),\n"
     "then MUMPS's factorisation grows (N^1.23 overall):\n"
     "N = 101 0.13 s, 1601 1.9 s, 3201 3.4 s, 6401 15 s,\n"
     "12801 51 s, i.e. 1.3, 1.0 and 4.0 ms per node"},
    {"scheme", "S", SO_OPT_BOTH, NULL, "problem",
     "trapezoidal (2nd order) or hermite-simpson (4th order;\n"
     "default)"},
    {"track-weight", "W", SO_OPT_BOTH, NULL, "problem",
     "W in N^2 m^2 / rad^2 (default 1e6); W <= 1e10 converges\n"
     "to Ipopt's tolerance, beyond that rounding limits it"},
    {"free", "LIST", SO_OPT_BOTH, NULL, "problem",
     "torque-driven coordinates (default hip,knee; names or\n"
     "hip, knee, ankle)"},
    {"torque-bound", "T", SO_OPT_BOTH, NULL, "problem", "|tau| <= T N m at every point (default: no bound)"},
    {"fix-initial", NULL, SO_OPT_BOTH, NULL, "problem", "free coordinates' q and u at t0 fixed to the data"},
    {"fix-final", NULL, SO_OPT_BOTH, NULL, "problem",
     "... and at the end (default: both ends free; a free end\n"
     "has zero optimal torque, the natural boundary condition)"},
    {"hessian", "H", SO_OPT_BOTH, NULL, "solver",
     "exact (default: Newton; the dynamics' second derivatives\n"
     "from complex-step first derivatives) or lbfgs (Ipopt's\n"
     "limited-memory quasi-Newton)"},
    {"derivatives", "D", SO_OPT_BOTH, NULL, "solver",
     "cs (complex step, exact; default) or fd (central finite\n"
     "differences, the fallback)"},
    {"tol", "X", SO_OPT_BOTH, NULL, "solver", "Ipopt tol and constr_viol_tol (default 1e-8)"},
    {"max-iter", "K", SO_OPT_BOTH, NULL, "solver", "Ipopt iteration limit (default 500)"},
    {"derivative-test", "first|second", SO_OPT_BOTH, NULL, "solver",
     "run Ipopt's derivative checker at the\n"
     "initial guess, report flagged entries, then solve"},
    {"verify", NULL, SO_OPT_BOTH, NULL, "solver",
     "forward-simulate (CVODES) the free joints driven by the\n"
     "collocation torques, interpolated as the scheme implies,\n"
     "and report the deviation from the collocation trajectory"},
    {"mumps-ordering", "O", SO_OPT_BOTH, NULL, "solver",
     "MUMPS fill-reducing ordering: default (swingopt's choice,\n"
     "measured: amd, or auto with --hessian lbfgs; bench/README.md),\n"
     "auto (MUMPS chooses), amd, amf, scotch, pord, metis or qamd"},
    {"ipopt-options", "FILE", SO_OPT_BOTH, NULL, "solver",
     "an Ipopt options file (\"name value\" lines), read after\n"
     "swingopt's options so its settings win; the report and\n"
     "the summary list what it set.  Without it no options file\n"
     "is read (Ipopt's ./ipopt.opt default is switched off)"},
    {"verbose", NULL, SO_OPT_CLI, NULL, "solver", "Ipopt's iteration log on stdout"},
    SO_TASK_LIG_ROWS(SO_OPT_BOTH, SO_OPT_INI),
    SO_TASK_OUTPUT_ROWS3("q, q_vel, q_acc, q_torque at the collocation points (SIMM\n"
                         "motion file; default results/collocate_swing.mot)",
                         "torques against inverse dynamics and angles against the\n"
                         "data (PNG, SVG or PDF by the extension; default: --out\n"
                         "with .svg; none: no figure)",
                         "JSON: status, iterations, objective, constraint_violation,\n"
                         "rms_error_deg, peak_torque_nm, torque_rms_nm, nodes,\n"
                         "scheme, wall_seconds, ..."),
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
    so_colloc_defaults(&t->col); /* the library's defaults are swingopt collocate's */
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    if (!strcmp(key, "verify")) return so_opt_bool(v, key, file, line, &t->verify, err);
    if (!strcmp(key, "verbose")) {
        int on = 0;
        int rc = so_opt_bool(v, key, file, line, &on, err);
        if (!rc) t->col.print_level = on ? 5 : 0;
        return rc;
    }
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
        so_error e2 = {0};
        if (so_colloc_verify(t->m, t->s, res, 0, 0, &r->chk, &e2) == SO_OK) r->verify_max_dev = r->chk.max_dev;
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
    so_motion *mo = so_traj_motion(r->spec->m, &r->col.traj, NULL, SO_TRAJ_ALL);
    if (mo)
        snprintf(mo->name, sizeof mo->name, "%s",
                 r->col.converged     ? "collocate_swing"
                 : r->col.interrupted ? "collocate_swing_INTERRUPTED_best_iterate"
                                      : "collocate_swing_NOT_CONVERGED_best_iterate");
    return mo;
}

static const char *status_word(const so_colloc_result *r)
{
    return r->converged ? "converged" : r->interrupted ? "interrupted" : "not_converged";
}

/* The figure (plot_collocate.h), titled with the scheme, N and W. */
static int plot(const so_task_result *r, const char *path, so_error *err)
{
    const so_colloc_result *res = &r->col;
    char title[256];
    snprintf(title, sizeof title, "%s, N = %d, W = %.3g%s", so_colloc_scheme_name(res->scheme), res->nodes,
             r->spec->col.track_weight, res->ligaments.n ? ", ligament" : "");
    return so_plot_collocation(path, r->spec->m, res, title, err);
}

static int summary(const so_task_result *r, so_summary *js, so_error *err)
{
    const so_model *m = r->spec->m;
    const so_colloc_opts *o = &r->spec->col;
    const so_colloc_result *res = &r->col;
    const so_colloc_check *chk = isnan(r->verify_max_dev) ? NULL : &r->chk;
    const int n = res->traj.ndof;
    const char *names[SO_MAX_DOF];
    double v[8][SO_MAX_DOF];
    int nf = 0;
    for (int i = 0; i < n; i++)
        if (res->free[i]) {
            names[nf] = m->dof_name[i];
            v[0][nf] = res->rms_error_deg[i];
            v[1][nf] = res->max_error_deg[i];
            v[2][nf] = res->peak_torque[i];
            v[3][nf] = res->torque_rms[i];
            v[4][nf] = res->id_rms[i];
            v[5][nf] = res->id_max_diff[i];
            if (chk) {
                v[6][nf] = chk->max_dev_deg[i];
                v[7][nf] = chk->rms_dev_deg[i];
            }
            nf++;
        }
    int rc = 0;
    rc |= so_summary_set_string(js, "command", "collocate", err);
    rc |= so_summary_set_string(js, "status", status_word(res), err);
    rc |= so_summary_set_string(js, "ipopt_status", res->ipopt_message, err);
    rc |= so_summary_set_string(js, "point", res->point, err);
    rc |= so_summary_set_int(js, "iterations", res->iterations, err);
    rc |= so_summary_set_number(js, "objective", res->objective, err);
    rc |= so_summary_set_number(js, "torque_term", res->torque_term, err);
    rc |= so_summary_set_number(js, "track_term", res->track_term, err);
    rc |= so_summary_set_number(js, "constraint_violation", res->constraint_violation, err);
    rc |= so_summary_set_named(js, "rms_error_deg", nf, names, v[0], err);
    rc |= so_summary_set_named(js, "max_error_deg", nf, names, v[1], err);
    rc |= so_summary_set_named(js, "peak_torque_nm", nf, names, v[2], err);
    rc |= so_summary_set_named(js, "torque_rms_nm", nf, names, v[3], err);
    rc |= so_summary_set_named(js, "id_torque_rms_nm", nf, names, v[4], err);
    rc |= so_summary_set_named(js, "max_diff_from_id_nm", nf, names, v[5], err);
    rc |= so_summary_set_int(js, "nodes", res->nodes, err);
    rc |= so_summary_set_int(js, "collocation_points", res->traj.n, err);
    rc |= so_summary_set_string(js, "scheme", so_colloc_scheme_name(res->scheme), err);
    rc |= so_summary_set_number(js, "track_weight", o->track_weight, err);
    if (o->torque_bound > 0) rc |= so_summary_set_number(js, "torque_bound_nm", o->torque_bound, err);
    else rc |= so_summary_set_null(js, "torque_bound_nm", err);
    rc |= so_summary_set_bool(js, "fix_initial", o->fix_initial, err);
    rc |= so_summary_set_bool(js, "fix_final", o->fix_final, err);
    rc |= so_summary_set_bool(js, "ligament", res->ligaments.n > 0, err);
    rc |= so_summary_set_string(js, "hessian", o->hessian == SO_COLLOC_HESS_EXACT ? "exact" : "limited-memory", err);
    rc |= so_summary_set_string(js, "derivatives", o->deriv == SO_COLLOC_DERIV_CS ? "complex-step" : "finite-difference", err);
    if (o->derivative_test) rc |= so_summary_set_int(js, "derivative_check_flagged", res->derivative_errors, err);
    if (chk) {
        rc |= so_summary_set_named(js, "forward_check.max_dev_deg", nf, names, v[6], err);
        rc |= so_summary_set_named(js, "forward_check.rms_dev_deg", nf, names, v[7], err);
        rc |= so_summary_set_int(js, "forward_check.samples", chk->nsamples, err);
        rc |= so_summary_set_number(js, "forward_check.rtol", chk->rtol, err);
        rc |= so_summary_set_number(js, "forward_check.atol", chk->atol, err);
        rc |= so_summary_set_bool(js, "forward_check.tolerances_adjusted", chk->tol_adjusted, err);
    }
    rc |= so_summary_set_string(js, "mumps_ordering", so_colloc_ordering_name(res->mumps_ordering), err);
    if (o->ipopt_options[0]) {
        rc |= so_summary_set_string(js, "ipopt_options_file", o->ipopt_options, err);
        for (int k = 0; k < res->n_file_options; k++) {
            char key[96];
            snprintf(key, sizeof key, "ipopt_options.%s", res->file_option[k][0]);
            rc |= so_summary_set_string(js, key, res->file_option[k][1], err);
        }
    } else {
        rc |= so_summary_set_null(js, "ipopt_options_file", err);
    }
    rc |= so_summary_set_number(js, "wall_seconds", res->wall_seconds, err);
    return rc ? (err && err->code ? err->code : SO_ENUMERIC) : SO_OK;
}

static void report(const so_task_result *r, FILE *f)
{
    const so_model *m = r->spec->m;
    const so_colloc_opts *o = &r->spec->col;
    const so_colloc_result *res = &r->col;
    fprintf(f, "direct collocation, %s, %d nodes (%d collocation points), W = %g%s%s\n",
            so_colloc_scheme_name(res->scheme), res->nodes, res->traj.n, o->track_weight,
            o->fix_initial ? ", initial state fixed" : "", o->fix_final ? ", final state fixed" : "");
    fprintf(f, "  Ipopt: %s after %d iterations, %.3f s (%s Hessian, %s derivatives)\n", res->ipopt_message,
            res->iterations, res->wall_seconds, o->hessian == SO_COLLOC_HESS_EXACT ? "exact" : "limited-memory",
            o->deriv == SO_COLLOC_DERIV_CS ? "complex-step" : "finite-difference");
    if (o->ipopt_options[0]) {
        fprintf(f, "  Ipopt options file %s:", o->ipopt_options);
        for (int k = 0; k < res->n_file_options; k++)
            fprintf(f, "%s %s %s", k ? "," : "", res->file_option[k][0], res->file_option[k][1]);
        fprintf(f, "%s\n", res->n_file_options ? "" : " (sets nothing)");
    }
    if (o->derivative_test) fprintf(f, "  derivative checker: %d flagged entries\n", res->derivative_errors);
    fprintf(f, "  objective %.6g (torque %.6g N^2 m^2 s, tracking %.6g rad^2 s), constraint violation %.2g\n",
            res->objective, res->torque_term, res->track_term, res->constraint_violation);
    fprintf(f, "  %-14s %11s %11s %10s %10s %12s\n", "coordinate", "RMS err deg", "max err deg", "peak N m",
            "RMS N m", "ID RMS N m");
    for (int i = 0; i < m->ndof; i++)
        if (res->free[i])
            fprintf(f, "  %-14s %11.4f %11.4f %10.3f %10.3f %12.3f\n", m->dof_name[i], res->rms_error_deg[i],
                    res->max_error_deg[i], res->peak_torque[i], res->torque_rms[i], res->id_rms[i]);
    if (!isnan(r->verify_max_dev)) {
        fprintf(f, "  forward simulation with the collocation torques (CVODES rtol %g): max deviation\n",
                r->chk.rtol);
        for (int i = 0; i < m->ndof; i++)
            if (res->free[i])
                fprintf(f, "    %-14s %.3g deg, %.3g deg/s\n", m->dof_name[i], r->chk.max_dev_deg[i],
                        r->chk.max_dev_speed[i]);
    }
    if (!res->converged)
        fprintf(f, "  %s: the outputs hold the %s\n", res->interrupted ? "INTERRUPTED" : "NOT CONVERGED", res->point);
}

const so_task_def so_task_collocate_def = {
    .task = SO_TASK_COLLOCATE,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt collocate [--data FILE] [--model FILE.sd] [--nodes N]\n"
             "                          [--scheme trapezoidal|hermite-simpson] [--track-weight W]\n"
             "                          [--free hip,knee[,ankle]] [--ligament knee]\n"
             "                          [--torque-bound T] [--fix-initial] [--fix-final]\n"
             "                          [--out FILE.mot] [--plot FILE] [--summary FILE.json]",
    .description =
        "Direct collocation of the swing with Ipopt: find the free joints' torques\n"
        "tau(t) and motion q(t) that minimise\n\n"
        "    J = int sum tau^2 dt  +  W int sum (q - q_data)^2 dt      (N m, rad, s)\n\n"
        "subject to the equations of motion M(q) udot + c(q, u) = tau (+ ligament) at\n"
        "every collocation point.  The pelvis (and the ankle unless freed) follows the\n"
        "data.  The initial guess is the data and its inverse dynamics.  Small W: a\n"
        "nearly passive swing; large W: the inverse-dynamics torques.",
    .epilogue = "exit status: 0 converged; 1 Ipopt failed or stopped early (outputs then hold the\n"
                "best iterate, labelled NOT_CONVERGED); 2 bad input or usage; 3 interrupted by\n"
                "SIGINT/SIGTERM: Ipopt stops at its next iteration and the best iterate is\n"
                "written, labelled INTERRUPTED (a second signal stops at once); inside a\n"
                "step that cannot stop (a MUMPS factorisation of a large mesh) the program\n"
                "ends 0.5 s after the signal and writes nothing\n"
                SO_EENV_HELP,
    .default_out = "results/collocate_swing.mot",
    .default_plot = "",
    .defaults = defaults,
    .set = set,
    .check = check,
    .run = run,
    .free_result = free_result,
    .summary = summary,
    .report = report,
    .metrics_of = metrics_of,
    .motion = motion,
    .plot = plot,
};
