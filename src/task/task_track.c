/* Task "track": forward dynamics with inverse-dynamics feedforward and
 * computed-torque feedback, as swingopt track. */
#include "task_internal.h"

#include "swingopt/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    {"bandwidth", "HZ", SO_OPT_BOTH, NULL, "feedback",
     "natural frequency f of the error dynamics: wn = 2 pi f,\n"
     "Kp = wn^2, Kd = 2 zeta wn (default 10 Hz; 0 = no feedback)"},
    {"damping", "ZETA", SO_OPT_BOTH, NULL, "feedback",
     "damping ratio (default 1: critically damped)"},
    {"gains", "KP,KD", SO_OPT_BOTH, NULL, "feedback",
     "gains on the acceleration, 1/s^2 and 1/s (instead of\n"
     "--bandwidth); the same for every coordinate"},
    {"torques", "SRC", SO_OPT_BOTH, NULL, "problem",
     "feedforward:\n"
     "  consistent  inverse dynamics at every integrator step from\n"
     "              the smooth interpolant of the data (default)\n"
     "  sampled     inverse dynamics at the data samples, linearly\n"
     "              interpolated (the lab's torques); the feedback\n"
     "              then removes their drift\n"
     "Why the default differs from swingopt forward's (sampled):\n"
     "the feedback design (e'' + Kd e' + Kp e = 0 exactly) needs\n"
     "consistent feedforward; forward reproduces the lab's sampled\n"
     "torques and the drift they cause."},
    {"prescribe", "LIST", SO_OPT_BOTH, NULL, "problem",
     "coordinates that follow the data exactly, e.g.\n"
     "pelvis_tx,pelvis_ty,pelvis_rotation,ankle_angle; the others are\n"
     "free and tracked (default none: all six tracked, pelvis too)"},
    {"init-vel-offset", "LIST", SO_OPT_BOTH, NULL, "problem",
     "start off the data: NAME=VALUE added to the initial\n"
     "speed, deg/s (m/s for tx, ty), to watch the error decay"},
    SO_TASK_INTEGRATOR_ROWS,
    SO_TASK_OUTPUT_ROWS3("tracked motion with total <q>_torque and feedback\n"
                         "<q>_feedback_torque columns (default results/track_swing.mot)",
                         "hip/knee/ankle angles, data against the tracked motion\n"
                         "(PNG, SVG or PDF by the extension; default: --out with\n"
                         ".svg; none: no figure)",
                         "JSON: status, rms_error_deg, max_error_deg,\n"
                         "feedback_torque_rms_nm, torque_rms_nm, feedback_share,\n"
                         "bandwidth_hz, damping, kp, kd, rhs_evaluations, steps,\n"
                         "wall_seconds"),
    {"plot-torques", "FILE", SO_OPT_BOTH, NULL, "input and output",
     "hip/knee/ankle total and feedback torques, a second\n"
     "figure drawn only when asked for (PNG, SVG or PDF)"},
};

static const char *const metrics[] = {
    "rms_error_deg.hip_angle", "rms_error_deg.knee_angle", "rms_error_deg.ankle_angle",
    "max_error_deg.hip_angle", "max_error_deg.knee_angle", "max_error_deg.ankle_angle",
    "feedback_torque_rms_nm.hip_angle", "feedback_torque_rms_nm.knee_angle",
    "feedback_torque_rms_nm.ankle_angle",
    "torque_rms_nm.hip_angle", "torque_rms_nm.knee_angle", "torque_rms_nm.ankle_angle",
    "feedback_share.hip_angle", "feedback_share.knee_angle", "feedback_share.ankle_angle",
    "steps", "rhs_evaluations",
};

static int defaults(so_task_spec *t, so_error *err)
{
    (void)err;
    so_track_defaults(&t->trk);
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *v, const char *file, int line,
               so_error *err)
{
    return so_track_option(&t->trk, t->m, key, v, file, line, err);
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    return so_task_flag_message(file, so_track_check_options(&t->trk, t->m, file, err), err);
}

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    so_track_opts o = t->trk;
    o.cancel = t->cancel;
    o.cancel_user = t->cancel_user;
    int rc = so_track(t->m, t->s, &o, &r->trk, err);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    return rc;
}

static void free_result(so_task_result *r) { so_track_result_free(&r->trk); }

static void metrics_of(const so_task_result *r, double *x)
{
    const so_model *m = r->spec->m;
    const so_track_result *res = &r->trk;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0) continue;
        double s = so_task_unit(m, i);
        x[j] = res->rms_err[i] * s;
        x[3 + j] = res->max_err[i] * s;
        x[6 + j] = res->fb_rms[i];
        x[9 + j] = res->tau_rms[i];
        x[12 + j] = res->fb_share[i];
    }
    x[15] = (double)res->sim.steps;
    x[16] = (double)res->sim.rhs_evals;
}

static so_motion *motion(const so_task_result *r) { return so_traj_motion(r->spec->m, &r->trk.sim.traj, "track_swing", SO_TRAJ_ALL); }

/* The tracked motion with <q>_feedback_torque columns appended (out). */
static so_motion *out_motion(const so_task_result *r)
{
    const so_model *m = r->spec->m;
    so_motion *base = motion(r);
    if (!base) return NULL;
    int n = m->ndof, nc = base->ncol + n;
    char **labels = calloc((size_t)nc, sizeof *labels);
    char (*extra)[SO_NAME_LEN + 24] = calloc((size_t)n, sizeof *extra);
    so_motion *mo = NULL;
    if (labels && extra) {
        for (int c = 0; c < base->ncol; c++) labels[c] = base->label[c];
        for (int i = 0; i < n; i++) {
            snprintf(extra[i], sizeof extra[i], "%s_feedback_torque", m->dof_name[i]);
            labels[base->ncol + i] = extra[i];
        }
        mo = so_motion_create(base->nrow, nc, (const char *const *)labels);
    }
    if (mo) {
        for (int k = 0; k < base->nrow; k++) {
            for (int c = 0; c < base->ncol; c++) so_motion_set(mo, k, c, so_motion_get(base, k, c));
            for (int i = 0; i < n; i++) so_motion_set(mo, k, base->ncol + i, r->trk.tau_fb[(size_t)k * n + i]);
        }
        mo->in_degrees = base->in_degrees;
        snprintf(mo->name, sizeof mo->name, "track_swing");
    }
    free(labels);
    free(extra);
    so_motion_free(base);
    return mo;
}

static int summary(const so_task_result *r, so_summary *js, so_error *err)
{
    const so_model *m = r->spec->m;
    const so_track_opts *o = &r->spec->trk;
    const so_track_result *res = &r->trk;
    double x[17];
    for (int i = 0; i < 15; i++) x[i] = NAN;
    metrics_of(r, x);
    int rc = 0;
    rc |= so_summary_set_string(js, "status", so_run_state_name(r->state), err);
    rc |= so_summary_set_string(js, "command", "track", err);
    rc |= so_summary_set_string(js, "torques", o->feedforward == SO_DRIVE_CONSISTENT ? "consistent" : "sampled", err);
    rc |= so_summary_set_joints(js, "rms_error_deg", x, err);
    rc |= so_summary_set_joints(js, "max_error_deg", x + 3, err);
    rc |= so_summary_set_joints(js, "feedback_torque_rms_nm", x + 6, err);
    rc |= so_summary_set_joints(js, "torque_rms_nm", x + 9, err);
    rc |= so_summary_set_joints(js, "feedback_share", x + 12, err);
    rc |= so_summary_set_number(js, "bandwidth_hz", res->bandwidth_hz, err);
    rc |= so_summary_set_number(js, "damping", res->zeta, err);
    rc |= so_summary_set_number(js, "kp", res->kp, err);
    rc |= so_summary_set_number(js, "kd", res->kd, err);
    char plist[1024] = "";
    for (int i = 0; i < m->ndof; i++)
        if (o->prescribed[i]) {
            if (plist[0]) strncat(plist, ",", sizeof plist - strlen(plist) - 1);
            strncat(plist, m->dof_name[i], sizeof plist - strlen(plist) - 1);
        }
    rc |= so_summary_set_string(js, "prescribed", plist, err);
    rc |= so_summary_set_int(js, "rhs_evaluations", res->sim.rhs_evals, err);
    rc |= so_summary_set_int(js, "steps", res->sim.steps, err);
    /* the tolerances used: as asked unless CVODES needed them scaled */
    const int adj = res->sim.tol_adjusted;
    rc |= so_summary_set_number(js, "rtol", adj ? res->sim.rtol_used : o->rtol, err);
    rc |= so_summary_set_number(js, "atol", adj ? res->sim.atol_used : o->atol, err);
    rc |= so_summary_set_bool(js, "tolerances_adjusted", adj, err);
    rc |= so_summary_set_number(js, "wall_seconds", res->sim.wall_seconds, err);
    return rc ? (err && err->code ? err->code : SO_ENUMERIC) : SO_OK;
}

static void report(const so_task_result *r, FILE *f)
{
    const so_model *m = r->spec->m;
    const so_track_opts *o = &r->spec->trk;
    const so_track_result *res = &r->trk;
    fprintf(f, "tracking (CVODES, rtol %g, atol %g), feedforward: %s, computed-torque feedback\n", o->rtol,
            o->atol,
            o->feedforward == SO_DRIVE_CONSISTENT ? "consistent inverse dynamics at every step"
                                                  : "sampled inverse dynamics, interpolated");
    fprintf(f, "  Kp %.6g 1/s^2, Kd %.6g 1/s (natural frequency %.4g Hz, damping ratio %.3g)\n", res->kp,
            res->kd, res->bandwidth_hz, res->zeta);
    fprintf(f, "  %ld steps, %ld right-hand-side evaluations, %.3f s\n", res->sim.steps, res->sim.rhs_evals,
            res->sim.wall_seconds);
    fprintf(f, "  %-16s %12s %12s %14s %12s %9s\n", "coordinate", "RMS err", "max err", "feedback RMS",
            "total RMS", "share");
    for (int i = 0; i < m->ndof; i++) {
        int rot = m->dof_kind[i] == SO_AXIS_ROT;
        double sc = so_task_unit(m, i);
        if (o->prescribed[i]) {
            fprintf(f, "  %-16s %12s %12s %14s %9.4g %-2s %9s\n", m->dof_name[i], "prescribed", "", "",
                    res->tau_rms[i], rot ? "Nm" : "N", "");
            continue;
        }
        fprintf(f, "  %-16s %8.2e %-3s %8.2e %-3s %11.4g %-2s %9.4g %-2s %9.3g\n", m->dof_name[i],
                res->rms_err[i] * sc, rot ? "deg" : "m", res->max_err[i] * sc, rot ? "deg" : "m",
                res->fb_rms[i], rot ? "Nm" : "N", res->tau_rms[i], rot ? "Nm" : "N", res->fb_share[i]);
    }
}

static int plot(const so_task_result *r, const char *path, so_error *err)
{
    return so_task_plot_angles(r, out_motion(r), "tracked", path, err);
}

/* Total and feedback torques of hip, knee and ankle. */
static int plot_torques(const so_task_result *r, const char *path, so_error *err)
{
    static const char *yl[3] = {"hip torque (N m)", "knee torque (N m)", "ankle torque (N m)"};
    const so_model *m = r->spec->m;
    const so_track_result *res = &r->trk;
    int n = m->ndof, np = 0, hka[3];
    so_task_hka(m, hka);
    double *buf = malloc((size_t)6 * res->n * sizeof *buf);
    if (!buf) return so_error_set(err, SO_EENV, "out of memory");
    so_plot_line lines[3][2];
    so_plot_panel panels[3];
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0) continue;
        double *tot = buf + (size_t)(2 * np) * res->n, *fb = tot + res->n;
        for (int k = 0; k < res->n; k++) {
            tot[k] = res->sim.traj.tau[(size_t)k * n + i];
            fb[k] = res->tau_fb[(size_t)k * n + i];
        }
        lines[np][0] = (so_plot_line){res->sim.traj.t, tot, res->n, "total torque", 0, 0};
        lines[np][1] = (so_plot_line){res->sim.traj.t, fb, res->n, "feedback part", 2, 0};
        panels[np] = (so_plot_panel){NULL, "time (s)", yl[j], lines[np], 2, np == 0, 0, 0};
        np++;
    }
    int rc = np ? so_plot_panels(path, panels, np, NULL, err)
                : so_error_set(err, SO_EINPUT, "the model has no hip/knee/ankle coordinates");
    free(buf);
    return rc;
}

const so_task_def so_task_track_def = {
    .task = SO_TASK_TRACK,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt track [--data FILE] [--model FILE.sd]\n"
             "                      [--bandwidth HZ [--damping ZETA] | --gains KP,KD]\n"
             "                      [--torques consistent|sampled] [--prescribe LIST]\n"
             "                      [--init-vel-offset NAME=DEG_S,...] [--rtol X] [--atol X]\n"
             "                      [--out FILE.mot] [--plot FILE] [--plot-torques FILE]\n"
             "                      [--summary FILE.json]",
    .description =
        "Forward dynamics (CVODES) that tracks the data: inverse-dynamics feedforward plus\n"
        "computed-torque feedback at every free coordinate,\n"
        "    tau = ID(q, u, udot_data - Kp e - Kd e'),   e = q - q_data,\n"
        "i.e. feedforward ID(q, u, udot_data) plus feedback torque M(q)(-Kp e - Kd e').\n"
        "With consistent feedforward every tracked coordinate then obeys exactly\n"
        "e'' + Kd e' + Kp e = 0 (decoupled, whatever the inertias).",
    .epilogue = "exit status 1 if the integrator fails, 2 on bad input,\n"
                SO_EENV_HELP,
    .default_out = "results/track_swing.mot",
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
    .plot2_key = "plot-torques",
    .plot2 = plot_torques,
    .out_motion = out_motion,
};
