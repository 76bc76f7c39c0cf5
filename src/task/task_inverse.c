/* Task "inverse": joint torques of the swing by inverse dynamics. */
#include "task_internal.h"

#include "swingopt/plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const so_task_option opts[] = {
    SO_TASK_OUTPUT_ROWS3("output SIMM motion file: q, u, udot and the <q>_torque\n"
                         "columns (default results/inv_swing.mot)",
                         "joint torques against time (PNG, SVG or PDF by the\n"
                         "extension; default: --out with .svg; none: no figure)",
                         "JSON summary (peak and RMS torques per joint)"),
};

static const char *const metrics[] = {
    "peak_torque.hip_angle", "peak_torque.knee_angle", "peak_torque.ankle_angle",
    "torque_rms.hip_angle",  "torque_rms.knee_angle",  "torque_rms.ankle_angle",
};

static int defaults(so_task_spec *t, so_error *err)
{
    (void)t; (void)err;
    return SO_OK;
}

static int set(so_task_spec *t, const char *key, const char *value, const char *file, int line,
               so_error *err)
{
    (void)t; (void)value;
    return so_error_at(err, SO_EINPUT, file, line, "[inverse] unknown key '%s'", key);
}

static int check(so_task_spec *t, const char *file, so_error *err)
{
    (void)t; (void)file; (void)err;
    return SO_OK;
}

static int run(const so_task_spec *t, so_task_result *r, so_error *err)
{
    const so_traj *s = t->s;
    r->tau = calloc((size_t)s->n * (size_t)t->m->ndof, sizeof *r->tau);
    if (!r->tau) return so_error_set(err, SO_EENV, "out of memory");
    int rc = so_swing_inverse(t->m, s, r->tau, err);
    r->state = rc ? SO_RUN_FAILED : SO_RUN_OK;
    r->inv_view = *s; /* a view: the swing's arrays and these torques */
    r->inv_view.tau = r->tau;
    return rc;
}

static void free_result(so_task_result *r) { free(r->tau); }

/* Peak (signed, at the largest magnitude), its sample and the RMS of
 * coordinate i's torque. */
static void torque_stats(const so_task_result *r, int i, double *peak, int *kpeak, double *rms)
{
    const so_traj *s = r->spec->s;
    const int n = r->spec->m->ndof;
    double pk = 0, ss = 0;
    int kp = 0;
    for (int k = 0; k < s->n; k++) {
        double v = r->tau[(size_t)k * n + i];
        ss += v * v;
        if (fabs(v) > fabs(pk)) {
            pk = v;
            kp = k;
        }
    }
    *peak = pk;
    *kpeak = kp;
    *rms = sqrt(ss / s->n);
}

static void metrics_of(const so_task_result *r, double *x)
{
    const so_model *m = r->spec->m;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        int i = hka[j];
        if (i < 0) continue;
        int kp;
        torque_stats(r, i, &x[j], &kp, &x[3 + j]);
    }
}

static int summary(const so_task_result *r, so_summary *js, so_error *err)
{
    const so_model *m = r->spec->m;
    const so_traj *s = r->spec->s;
    int rc = 0;
    rc |= so_summary_set_string(js, "status", so_run_state_name(r->state), err);
    rc |= so_summary_set_string(js, "command", "inverse", err);
    rc |= so_summary_set_string(js, "data", s->source, err);
    rc |= so_summary_set_int(js, "rows", s->n, err);
    for (int i = 0; r->tau && i < m->ndof; i++) {
        double peak, rms;
        int kp;
        torque_stats(r, i, &peak, &kp, &rms);
        char path[128];
        snprintf(path, sizeof path, "peak_torque.%s", m->dof_name[i]);
        rc |= so_summary_set_number(js, path, peak, err);
        snprintf(path, sizeof path, "torque_rms.%s", m->dof_name[i]);
        rc |= so_summary_set_number(js, path, rms, err);
        snprintf(path, sizeof path, "peak_time_s.%s", m->dof_name[i]);
        rc |= so_summary_set_number(js, path, s->t[kp], err);
    }
    rc |= so_summary_set_number(js, "wall_seconds", r->wall_seconds, err);
    return rc ? (err && err->code ? err->code : SO_ENUMERIC) : SO_OK;
}

static void report(const so_task_result *r, FILE *f)
{
    const so_model *m = r->spec->m;
    const so_traj *s = r->spec->s;
    fprintf(f, "inverse dynamics of %s: %d samples, %.3f s to %.3f s\n", s->source, s->n, s->t[0],
            s->t[s->n - 1]);
    fprintf(f, "  %-24s %12s %10s %12s\n", "generalized force", "peak", "at t (s)", "RMS");
    for (int i = 0; i < m->ndof; i++) {
        double peak, rms;
        int kp;
        torque_stats(r, i, &peak, &kp, &rms);
        const char *unit = m->dof_kind[i] == SO_AXIS_TRANS ? "N" : "N m";
        fprintf(f, "  %-24s %8.2f %-3s %10.3f %8.2f %-3s\n", m->dof_name[i], peak, unit, s->t[kp], rms,
                unit);
    }
}

static so_motion *motion(const so_task_result *r)
{
    return so_traj_motion(r->spec->m, &r->inv_view, "inv_swing", SO_TRAJ_ALL);
}

static int plot(const so_task_result *r, const char *path, so_error *err)
{
    so_motion *mo = motion(r);
    if (!mo) return so_error_set(err, SO_EENV, "out of memory");
    so_plot_opts po = {0};
    po.title = "Joint torques, inverse dynamics";
    int rc = so_plot_torques(path, mo, &po, err);
    so_motion_free(mo);
    return rc;
}

const so_task_def so_task_inverse_def = {
    .task = SO_TASK_INVERSE,
    .opts = opts,
    .nopts = (int)(sizeof opts / sizeof *opts),
    .metrics = metrics,
    .nmetrics = (int)(sizeof metrics / sizeof *metrics),
    .usage = "usage: swingopt inverse [--data FILE] [--model FILE.sd] [--out FILE.mot]\n"
             "                        [--plot FILE.png|svg|pdf|none] [--summary FILE.json]",
    .description =
        "Inverse dynamics (recursive Newton-Euler) of the swing at every sample: the\n"
        "generalized forces pelvis_tx_torque, pelvis_ty_torque (N), pelvis_rotation_torque,\n"
        "hip_angle_torque, knee_angle_torque, ankle_angle_torque (N m) that reproduce the\n"
        "data's q, u and udot.  The pelvis forces are the net external force and moment\n"
        "that the rest of the body (and the ground) must apply to the leg.",
    .epilogue = "exit status: 0 ok; 1 numerical failure; 2 bad input;\n"
                SO_EENV_HELP,
    .default_out = "results/inv_swing.mot",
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
