/* Task "forward": forward dynamics (CVODES) from the data's initial state,
 * as swingopt forward. */
#include "task_internal.h"

#include "swingopt/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"torques", "SRC", SO_OPT_BOTH, NULL, "problem",
     "generalized forces at the free coordinates:\n"
     "  sampled     inverse dynamics at the data samples, linearly\n"
     "              interpolated between them (the lab's main.c;\n"
     "              default)\n"
     "  FILE.mot    the <q>_torque columns of a file such as\n"
     "              results/inv_swing.mot, linearly interpolated\n"
     "  consistent  inverse dynamics evaluated at every integrator\n"
     "              step from the smooth interpolant of the data\n"
     "              (Risher et al. 1997)\n"
     "Why the default differs from swingopt track's (consistent):\n"
     "forward reproduces the lab, whose question is how far the\n"
     "sampled torques drift; track's error dynamics are exactly\n"
     "e'' + Kd e' + Kp e = 0 only with consistent feedforward."},
    {"prescribe", "LIST", SO_OPT_BOTH, NULL, "problem",
     "coordinates that follow the data (q, u, udot), e.g.\n"
     "pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle (default none)"},
    {"passive", "LIST", SO_OPT_BOTH, NULL, "problem",
     "free coordinates with zero torque, e.g. hip_angle,knee_angle"},
    {"init-vel", "LIST", SO_OPT_BOTH, NULL, "problem",
     "initial speed overrides, NAME=VALUE in deg/s (m/s for tx, ty)"},
    SO_TASK_INTEGRATOR_ROWS,
    SO_TASK_LIG_ROWS(SO_OPT_INI, SO_OPT_INI),
    SO_TASK_OUTPUT_ROWS3("output (default results/for_swing.mot): the simulated q, u,\n"
                         "udot and <q>_torque",
                         "hip/knee/ankle angles, data against simulation\n"
                         "(PNG, SVG or PDF by the extension; default: --out with\n"
                         ".svg; none: no figure)",
                         "JSON: status, rms_error_deg, max_error_deg, rhs_evaluations,\n"
                         "steps, wall_seconds"),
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
        int rp = so__task_path(t->fwd_tau_file, key, v, file, line, err);
        if (rp) return rp;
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

/* A torques file must cover the swing's time span (within a microsecond
 * per second of swing): torques are not extrapolated. */
static int torques_cover(const so_task_spec *t, so_error *err)
{
    if (t->fwd_drive != 2 || !t->s || t->s->n < 1 || t->fwd_tau.n < 1) return SO_OK;
    double s0 = t->s->t[0], s1 = t->s->t[t->s->n - 1];
    double a = t->fwd_tau.t[0], b = t->fwd_tau.t[t->fwd_tau.n - 1];
    double eps = 1e-9 + 1e-6 * (s1 - s0);
    if (a > s0 + eps || b < s1 - eps)
        return so_error_set(err, SO_EINPUT,
                            "torques: %s covers %g .. %g s, but the swing runs %g .. %g s (torques "
                            "are not extrapolated)", t->fwd_tau_file, a, b, s0, s1);
    return SO_OK;
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    so_sim_opts *o = &t->sim;
    if (so_task_flag_message(file, so_sim_check_options(o, t->m, file, err), err)) return SO_EINPUT;
    int rc = so_task_lig_finish(t, file, err);
    if (rc) return rc;
    if ((rc = torques_cover(t, err))) return rc;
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
        if (!tau) return so_error_set(err, SO_EENV, "out of memory");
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

static so_motion *motion(const so_task_result *r) { return so_traj_motion(r->spec->m, &r->sim.traj, "for_swing", SO_TRAJ_ALL); }

/* The torques as given: "consistent", "sampled" or the file. */
static const char *torques_name(const so_task_spec *t)
{
    return t->fwd_drive == 1 ? "consistent" : t->fwd_drive == 2 ? t->fwd_tau_file : "sampled";
}

static void errors3(const so_task_result *r, double rms3[3], double max3[3])
{
    double all;
    so_task_sim_metrics(r->spec->m, r->spec->s, &r->sim, r->spec->sim.prescribed, &all, rms3, max3);
}

static int summary(const so_task_result *r, so_summary *js, so_error *err)
{
    const so_task_spec *t = r->spec;
    double jr[3], jm[3];
    errors3(r, jr, jm);
    int rc = 0;
    rc |= so_summary_set_string(js, "status", so_run_state_name(r->state), err);
    rc |= so_summary_set_string(js, "command", "forward", err);
    rc |= so_summary_set_string(js, "torques", torques_name(t), err);
    rc |= so_summary_set_joints(js, "rms_error_deg", jr, err);
    rc |= so_summary_set_joints(js, "max_error_deg", jm, err);
    rc |= so_summary_set_int(js, "rhs_evaluations", r->sim.rhs_evals, err);
    rc |= so_summary_set_int(js, "steps", r->sim.steps, err);
    /* the tolerances used: as asked unless CVODES needed them scaled */
    const int adj = r->sim.tol_adjusted;
    rc |= so_summary_set_number(js, "rtol", adj ? r->sim.rtol_used : t->sim.rtol, err);
    rc |= so_summary_set_number(js, "atol", adj ? r->sim.atol_used : t->sim.atol, err);
    rc |= so_summary_set_bool(js, "tolerances_adjusted", adj, err);
    rc |= so_summary_set_number(js, "wall_seconds", r->sim.wall_seconds, err);
    return rc ? (err && err->code ? err->code : SO_ENUMERIC) : SO_OK;
}

static void report(const so_task_result *r, FILE *f)
{
    const so_task_spec *t = r->spec;
    static const char *const jn[3] = {"hip_angle", "knee_angle", "ankle_angle"};
    double jr[3], jm[3];
    errors3(r, jr, jm);
    fprintf(f, "forward dynamics (CVODES, rtol %g, atol %g), torques: %s\n", t->sim.rtol, t->sim.atol,
            t->fwd_drive == 1 ? "consistent inverse dynamics at every step" : torques_name(t));
    fprintf(f, "  %ld steps, %ld right-hand-side evaluations, %.3f s\n", r->sim.steps, r->sim.rhs_evals,
            r->sim.wall_seconds);
    fprintf(f, "  angle error against the data   RMS (deg)   max (deg)\n");
    for (int j = 0; j < 3; j++) fprintf(f, "    %-28s %9.4f %11.4f\n", jn[j], jr[j], jm[j]);
}

static int plot(const so_task_result *r, const char *path, so_error *err)
{
    /* the legend says what the curve is, not which file holds it */
    char label[64];
    snprintf(label, sizeof label, "forward dynamics, %s torques",
             r->spec->fwd_drive == 2 ? "given" : torques_name(r->spec));
    return so_task_plot_angles(r, motion(r), label, path, err);
}

const so_task_def so_task_forward_def = {
    .task = SO_TASK_FORWARD,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt forward [--data FILE] [--model FILE.sd]\n"
             "                        [--torques sampled|consistent|FILE.mot]\n"
             "                        [--prescribe LIST] [--passive LIST] [--init-vel NAME=DEG_S,...]\n"
             "                        [--rtol X] [--atol X] [--out FILE.mot] [--plot FILE]\n"
             "                        [--summary FILE.json]",
    .description = "Forward dynamics with SUNDIALS CVODES from the data's initial state, and the joint\n"
                   "angle error against the data.",
    .epilogue = "exit status 1 if the integrator fails (the message says when and what was tried),\n"
                "2 on bad input,\n"
                SO_EENV_HELP,
    .default_out = "results/for_swing.mot",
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
