/* The task layer's generic part: names, tables, the spec's life cycle,
 * running, outputs and help.  Each task's own part is in task_<name>.c. */
#include "task_internal.h"

#include "swingopt/plot.h"
#include "swingopt/common.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const task_names[SO_TASK_COUNT] = {"inverse", "forward", "passive", "track",
                                                      "collocate", "prepare"};

const char *so_task_name(so_task t) { return t >= 0 && t < SO_TASK_COUNT ? task_names[t] : "?"; }

int so_task_from_name(const char *name, so_task *t)
{
    for (int i = 0; i < SO_TASK_COUNT; i++)
        if (!strcmp(name, task_names[i])) {
            *t = (so_task)i;
            return 0;
        }
    return -1;
}

const so_task_def *so_task_def_of(so_task t)
{
    static const so_task_def *const defs[SO_TASK_COUNT] = {
        &so_task_inverse_def, &so_task_forward_def, &so_task_passive_def, &so_task_track_def,
        &so_task_collocate_def, &so_task_prepare_def};
    return t >= 0 && t < SO_TASK_COUNT ? defs[t] : NULL;
}

int so_task_options(so_task t, const so_task_option **opts)
{
    const so_task_def *d = so_task_def_of(t);
    *opts = d ? d->opts : NULL;
    return d ? d->nopts : 0;
}

const so_task_option *so_task_option_find(so_task t, const char *key)
{
    const so_task_def *d = so_task_def_of(t);
    for (int i = 0; d && i < d->nopts; i++)
        if (!strcmp(d->opts[i].key, key)) return &d->opts[i];
    return NULL;
}

int so_task_metrics_names(so_task t, const char *const **names)
{
    const so_task_def *d = so_task_def_of(t);
    *names = d ? d->metrics : NULL;
    return d ? d->nmetrics : 0;
}

int so_task_reads_swing(so_task t) { return so_task_def_of(t) && !so_task_def_of(t)->no_swing; }
const char *so_task_data_key(so_task t) { return so_task_def_of(t) ? so_task_def_of(t)->data_key : NULL; }

const char *so_task_usage(so_task t) { return so_task_def_of(t) ? so_task_def_of(t)->usage : ""; }
const char *so_task_description(so_task t)
{
    return so_task_def_of(t) ? so_task_def_of(t)->description : "";
}
const char *so_task_epilogue(so_task t) { return so_task_def_of(t) ? so_task_def_of(t)->epilogue : ""; }

const char *so_run_state_name(so_run_state s)
{
    switch (s) {
    case SO_RUN_OK: return "ok";
    case SO_RUN_NOT_CONVERGED: return "not_converged";
    case SO_RUN_INTERRUPTED: return "interrupted";
    default: return "failed";
    }
}

/* ---- helpers for the task files ------------------------------------------------ */

double so_task_unit(const so_model *m, int i) { return m->dof_kind[i] == SO_AXIS_ROT ? 180.0 / M_PI : 1.0; }

void so_task_hka(const so_model *m, int hka[3])
{
    hka[0] = so_model_role_dof(m, SO_ROLE_HIP);
    hka[1] = so_model_role_dof(m, SO_ROLE_KNEE);
    hka[2] = so_model_role_dof(m, SO_ROLE_ANKLE);
}

void so_task_sim_metrics(const so_model *m, const so_traj *s, const so_sim_result *res,
                         const int *prescribed, double *err_rms_deg, double rms3[3], double max3[3])
{
    double rms[SO_MAX_DOF], mx[SO_MAX_DOF];
    so_sim_error(m, s, res, rms, mx);
    const double deg = 180.0 / M_PI;
    int hka[3];
    so_task_hka(m, hka);
    for (int j = 0; j < 3; j++) {
        rms3[j] = hka[j] >= 0 ? rms[hka[j]] * deg : NAN;
        max3[j] = hka[j] >= 0 ? mx[hka[j]] * deg : NAN;
    }
    /* mean square over the free rotations: the passive objective with unit
     * weights (passive.h), so forward landscapes and passive searches agree */
    double ss = 0;
    int nf = 0;
    for (int i = 0; i < m->ndof; i++)
        if (!prescribed[i] && m->dof_kind[i] == SO_AXIS_ROT) {
            ss += rms[i] * rms[i];
            nf++;
        }
    *err_rms_deg = nf ? sqrt(ss / nf) * deg : NAN;
}

int so_task_flag_message(const char *file, int rc, so_error *err)
{
    if (rc && !file && err) {
        char msg[sizeof err->msg];
        msg[0] = msg[1] = '-';
        snprintf(msg + 2, sizeof msg - 2, "%.*s", (int)sizeof msg - 3, err->msg);
        memcpy(err->msg, msg, sizeof msg);
    }
    return rc;
}

int so_task_plot_angles(const so_task_result *r, so_motion *mo, const char *label, const char *path,
                        so_error *err)
{
    so_motion *dmo = so_traj_motion(r->spec->m, r->spec->s, NULL, 0);
    int rc;
    if (!mo || !dmo) {
        rc = so_error_set(err, SO_EENV, "out of memory");
    } else {
        const so_motion *list[2] = {dmo, mo};
        const char *labels[2] = {"data", label};
        rc = so_plot_angles(path, list, labels, 2, NULL, err);
    }
    so_motion_free(mo);
    so_motion_free(dmo);
    return rc;
}

int so_task_lig_finish(so_task_spec *t, const char *file, so_error *err)
{
    return so_ligament_build(t->m, &t->ligc, &t->lig, file, err);
}


/* ---- the spec ------------------------------------------------------------------- */

/* A zeroed spec of task (swing: whether one is given; a plan needs none). */
static so_task_spec *spec_new(so_task task, int swing, int plan_only, so_error *err)
{
    const so_task_def *d = so_task_def_of(task);
    if (!d) {
        so_error_set(err, SO_EINPUT, "unknown task %d", (int)task);
        return NULL;
    }
    if (!plan_only && !swing && !d->no_swing) {
        so_error_set(err, SO_EINPUT, "%s needs a swing", so_task_name(task));
        return NULL;
    }
    so_task_spec *t = calloc(1, sizeof *t);
    if (!t) {
        so_error_set(err, SO_EENV, "out of memory");
        return NULL;
    }
    t->task = task;
    t->def = d;
    t->plan_only = plan_only;
    return t;
}

so_task_spec *so_task_create(so_task task, const so_model *m, const so_traj *s, so_error *err)
{
    so_task_spec *t = spec_new(task, s != NULL, 0, err);
    if (!t) return NULL;
    t->m = m;
    t->s = s;
    so_get_cancel(&t->cancel, &t->cancel_user); /* the process-wide test (common.h) */
    if (t->def->defaults(t, err)) {
        free(t);
        return NULL;
    }
    return t;
}

so_task_spec *so_task_create_plan(so_task task, so_error *err) { return spec_new(task, 0, 1, err); }

void so_task_free(so_task_spec *t)
{
    if (!t) return;
    free(t->fwd_tau.t);
    free(t->fwd_tau.tau);
    free(t);
}

so_task so_task_kind(const so_task_spec *t) { return t->task; }
const so_model *so_task_model(const so_task_spec *t) { return t->m; }
const so_traj *so_task_swing(const so_task_spec *t) { return t->s; }

static int is_plot2(const so_task_spec *t, const char *key)
{
    return t->def->plot2_key && !strcmp(key, t->def->plot2_key);
}

static char *output_slot(so_task_spec *t, const char *key)
{
    return !strcmp(key, "out") ? t->out : !strcmp(key, "summary") ? t->summary
         : !strcmp(key, "plot") ? t->plot : is_plot2(t, key) ? t->plot2 : NULL;
}

int so__task_path(char *slot, const char *key, const char *value, const char *file, int line,
                  so_error *err)
{
    if (!value[0])
        return so_error_at(err, SO_EINPUT, file, line, "%s '': an empty file name (give a path)", key);
    size_t n = strlen(value);
    if (n >= SO_TASK_PATH_MAX)
        return so_error_at(err, SO_EINPUT, file, line,
                           "%s: file name too long (%zu characters; at most %d)", key, n,
                           SO_TASK_PATH_MAX - 1);
    memcpy(slot, value, n + 1);
    return SO_OK;
}

int so_task_set(so_task_spec *t, const char *key, const char *value, const char *file, int line,
                so_error *err)
{
    const so_task_option *o = so_task_option_find(t->task, key);
    if (!o) return so_error_at(err, SO_EINPUT, file, line, "%s: unknown option '%s'", so_task_name(t->task), key);
    char *slot = output_slot(t, key);
    if (slot) {
        if (!strcmp(key, "plot")) t->plot_none = !strcmp(value, "none");
        if (!strcmp(key, "out")) t->out_none = !strcmp(value, "none");
        if (!strcmp(value, "none")) slot[0] = '\0';
        else {
            int rc = so__task_path(slot, key, value, file, line, err);
            if (rc) return rc;
        }
        if (slot != t->out && slot != t->summary && slot[0] && !so_plot_device_for(slot))
            return so_error_at(err, SO_EINPUT, file, line,
                               "%s '%s': cannot tell the plot format from the extension "
                               "(use .png, .svg or .pdf)", key, value);
        return SO_OK;
    }
    if (t->plan_only) { /* the paths only; the values are checked by the real spec */
        if (t->task == SO_TASK_FORWARD && !strcmp(key, "torques")) {
            t->fwd_drive = strcmp(value, "sampled") && strcmp(value, "consistent") ? 2 : 0;
            snprintf(t->fwd_tau_file, sizeof t->fwd_tau_file, "%s", value);
        } else if (t->task == SO_TASK_PREPARE && (!strcmp(key, "kinematics") || !strcmp(key, "grf"))) {
            snprintf(key[0] == 'k' ? t->prep_kin : t->prep_grf, SO_TASK_PATH_MAX, "%s", value);
        }
        return SO_OK;
    }
    if (!strcmp(key, "format")) {
        if (!strcmp(value, "simm")) t->wfmt.format = SO_FMT_SIMM;
        else if (!strcmp(value, "opensim")) t->wfmt.format = SO_FMT_OPENSIM;
        else return so_error_at(err, SO_EINPUT, file, line, "format: '%s' is not simm or opensim", value);
        return SO_OK;
    }
    if (so_ligament_is_key(key)) return so_ligament_option(&t->ligc, key, value, file, line, err);
    if (!strcmp(key, "threads")) t->threads_set = 1;
    return t->def->set(t, key, value, file, line, err);
}

int so_task_check(so_task_spec *t, const char *file, so_error *err) { return t->def->check(t, file, err); }

void so_task_set_data_file(so_task_spec *t, const char *path)
{
    t->data_stem[0] = '\0';
    if (path && path[0]) so_path_stem(path, t->data_stem, sizeof t->data_stem);
    /* a stem that is no folder name ("", ".", ".."; "/" cannot occur) */
    if (!strcmp(t->data_stem, ".") || !strcmp(t->data_stem, "..")) t->data_stem[0] = '\0';
}

/* A default path "results/NAME" of the table, for data file X under
 * results/<stem of X>/NAME (the built-in swing: as it is). */
static void default_path(const so_task_spec *t, const char *def, char *buf, size_t n)
{
    if (t->data_stem[0] && !strncmp(def, "results/", 8))
        snprintf(buf, n, "results/%.255s/%.700s", t->data_stem, def + 8);
    else
        snprintf(buf, n, "%s", def);
}

void so_task_default_outputs(so_task_spec *t)
{
    if (!t->out[0] && !t->out_none && t->def->default_out) default_path(t, t->def->default_out, t->out, sizeof t->out);
    if (!t->plot[0] && !t->plot_none && t->def->plot && t->def->default_plot && t->def->default_plot[0]) {
        default_path(t, t->def->default_plot, t->plot, sizeof t->plot);
    } else if (!t->plot[0] && !t->plot_none && t->def->plot && t->def->default_plot && t->out[0]) {
        char stem[SO_TASK_PATH_MAX];
        snprintf(stem, sizeof stem, "%s", t->out);
        char *dot = strrchr(stem, '.'), *slash = strrchr(stem, '/');
        if (dot && (!slash || dot > slash)) *dot = '\0';
        snprintf(t->plot, sizeof t->plot, "%.1000s.svg", stem);
    }
}

const char *so_task_output(const so_task_spec *t, const char *key)
{
    const char *v = output_slot((so_task_spec *)t, key);
    return v && v[0] ? v : NULL;
}

const char *so_task_written(const so_task_result *r, int k)
{
    const so_task_spec *t = r->spec;
    const int ok = r->state != SO_RUN_FAILED;
    const char *list[4];
    int n = 0;
    if (ok && t->out[0] && !t->def->silent_out) list[n++] = t->out;
    if (ok && t->plot[0] && t->def->plot) list[n++] = t->plot;
    if (ok && t->plot2[0] && t->def->plot2) list[n++] = t->plot2;
    if (t->summary[0] && !t->def->silent_summary) list[n++] = t->summary;
    return k >= 0 && k < n ? list[k] : NULL;
}

void so_task_set_cancel(so_task_spec *t, so_cancel_fn cancel, void *user)
{
    t->cancel = cancel;
    t->cancel_user = user;
}

void so_task_set_serial(so_task_spec *t, so_serial_fn serial, void *user)
{
    t->serial = serial;
    t->serial_user = user;
}

int so_task_busy_threads(const so_task_spec *t)
{
    return t->def->busy_threads ? t->def->busy_threads(t) : 1;
}

void so_task_set_progress(so_task_spec *t, void (*progress)(const char *line, void *user), void *user)
{
    t->progress = progress;
    t->progress_user = user;
}

void so_task_set_side(so_task_spec *t, char side) { t->wfmt.side = side; }

int so_task_set_map(so_task_spec *t, const char *map, so_error *err)
{
    if (map && strlen(map) >= sizeof t->map) return so_error_set(err, SO_EINPUT, "map: too long");
    snprintf(t->map, sizeof t->map, "%s", map ? map : "");
    return SO_OK;
}

int so_task_companion(const so_task_spec *t, char *buf, size_t n)
{
    const char *ext = t->def->out_companion_ext;
    if (!ext || !t->out[0]) return -1;
    const char *dot = strrchr(t->out, '.'), *slash = strrchr(t->out, '/');
    size_t stem = dot && (!slash || dot > slash) ? (size_t)(dot - t->out) : strlen(t->out);
    if (stem + strlen(ext) >= n) return -1;
    memcpy(buf, t->out, stem);
    strcpy(buf + stem, ext);
    return 0;
}

void so_task_set_out_optional(so_task_spec *t, int optional) { t->out_optional = optional; }

int so_task_add_input(so_task_spec *t, const char *path, const char *what, so_error *err)
{
    if (!path || !path[0]) return SO_OK;
    if (t->ninputs == 8 || strlen(path) >= SO_TASK_PATH_MAX)
        return so_error_set(err, SO_EINPUT, "%s: too many inputs or path too long", path);
    snprintf(t->inputs[t->ninputs], SO_TASK_PATH_MAX, "%s", path);
    snprintf(t->input_what[t->ninputs], sizeof t->input_what[0], "%s", what ? what : "input");
    t->ninputs++;
    return SO_OK;
}

int so_task_plan(const so_task_spec *t, so_outplan *plan, so_error *err)
{
    int rc = SO_OK;
    for (int i = 0; !rc && i < t->ninputs; i++) rc = so_outplan_input(plan, t->inputs[i], t->input_what[i], err);
    if (!rc && t->fwd_drive == 2) rc = so_outplan_input(plan, t->fwd_tau_file, "--torques", err);
    if (!rc && t->task == SO_TASK_PREPARE) rc = so_outplan_input(plan, t->prep_kin, "--kinematics", err);
    if (!rc && t->task == SO_TASK_PREPARE) rc = so_outplan_input(plan, t->prep_grf, "--grf", err);
    if (!rc) rc = so_outplan_output(plan, t->out, "--out", err);
    char comp[SO_TASK_PATH_MAX], what[64];
    if (!rc && so_task_companion(t, comp, sizeof comp) == 0) {
        snprintf(what, sizeof what, "the %s beside --out", t->def->out_companion_ext);
        rc = so_outplan_output(plan, comp, what, err);
    }
    if (!rc && t->def->plot) rc = so_outplan_output(plan, t->plot, "--plot", err);
    if (!rc && t->def->plot2) {
        snprintf(what, sizeof what, "--%s", t->def->plot2_key);
        rc = so_outplan_output(plan, t->plot2, what, err);
    }
    if (!rc) rc = so_outplan_output(plan, t->summary, "--summary", err);
    return rc;
}

int so_task_check_outputs(const so_task_spec *t, so_error *err)
{
    if (!t->out[0] && !t->summary[0] && !t->plot[0] && !t->plot2[0]) return SO_OK; /* a sweep's point */
    so_outplan *plan = so_outplan_create();
    if (!plan) return so_error_set(err, SO_EENV, "out of memory");
    int rc = so_task_plan(t, plan, err);
    if (!rc) rc = so_outplan_check(plan, err);
    so_outplan_free(plan);
    return rc;
}

void so_task_set_default_threads(so_task_spec *t, int threads)
{
    if (!t->threads_set && threads > 0) t->pas.threads = threads;
}

/* ---- running ---------------------------------------------------------------------- */

/* A result holding NaN or an overflow is a numerical failure, never a
 * summary of nulls: the first non-finite value of the trajectory is named. */
static int result_finite(so_task_result *r, so_error *err)
{
    const so_traj *tr = so_task_traj(r);
    if (!tr || !tr->t) return SO_OK;
    const size_t nd = (size_t)tr->ndof, n = (size_t)tr->n;
    const double *arr[4] = {tr->q, tr->u, tr->udot, tr->tau};
    static const char *const what[4] = {"angle", "speed", "acceleration", "torque"};
    for (int a = 0; a < 4; a++) {
        if (!arr[a]) continue;
        for (size_t k = 0; k < n * nd; k++)
            if (!isfinite(arr[a][k])) {
                size_t row = k / nd;
                const char *lab = tr->label[k % nd][0] ? tr->label[k % nd] : "?";
                return so_error_set(err, SO_ENUMERIC,
                                    "the result is not finite (%s of %s = %g at t = %g "
                                    "s): a numerical failure (overflow or NaN); try a tighter rtol, "
                                    "smaller gains or weights", what[a], lab, arr[a][k], tr->t[row]);
            }
    }
    return SO_OK;
}

int so_task_run(const so_task_spec *t, so_task_result **out, so_error *err)
{
    *out = NULL;
    so_task_result *r = calloc(1, sizeof *r);
    if (!r) return so_error_set(err, SO_EENV, "out of memory");
    r->spec = t;
    r->verify_max_dev = NAN;
    int prc = so_task_check_outputs(t, err);
    if (prc) {
        free(r);
        return prc;
    }
    double t0 = so_wall_seconds();
    int rc = t->def->run(t, r, err);
    r->wall_seconds = so_wall_seconds() - t0;
    if (rc == SO_EINPUT) {
        so_task_result_free(r);
        return rc;
    }
    if (!rc) rc = result_finite(r, err);
    if (rc && r->state == SO_RUN_OK) r->state = SO_RUN_FAILED;
    if (rc) r->run_err = err ? *err : (so_error){0};
    if (rc && !r->note[0] && err) snprintf(r->note, sizeof r->note, "%.500s", err->msg);
    *out = r;
    return rc;
}

void so_task_result_free(so_task_result *r)
{
    if (!r) return;
    if (r->spec->def->free_result) r->spec->def->free_result(r);
    free(r);
}

so_run_state so_task_state(const so_task_result *r) { return r->state; }
const char *so_task_note(const so_task_result *r) { return r->note; }
double so_task_wall_seconds(const so_task_result *r) { return r->wall_seconds; }
const so_task_spec *so_task_result_spec(const so_task_result *r) { return r->spec; }

so_motion *so_task_motion(const so_task_result *r, so_error *err)
{
    if (r->state == SO_RUN_FAILED) {
        so_error_set(err, SO_ENUMERIC, "%s failed: no trajectory", so_task_name(r->spec->task));
        return NULL;
    }
    so_motion *mo = r->spec->def->motion(r);
    if (!mo) so_error_set(err, SO_EENV, "out of memory");
    return mo;
}

const so_traj *so_task_traj(const so_task_result *r)
{
    if (r->state == SO_RUN_FAILED) return NULL;
    switch (r->spec->task) {
    case SO_TASK_INVERSE: return &r->inv_view;
    case SO_TASK_FORWARD: return &r->sim.traj;
    case SO_TASK_PASSIVE: return &r->pas.sim.traj;
    case SO_TASK_TRACK: return &r->trk.sim.traj;
    case SO_TASK_COLLOCATE: return &r->col.traj;
    case SO_TASK_PREPARE: return r->prep.swing;
    default: return NULL;
    }
}

so_motion *so_task_out_motion(const so_task_result *r, so_error *err)
{
    if (!r->spec->def->out_motion) return so_task_motion(r, err);
    so_motion *mo = r->state == SO_RUN_FAILED ? NULL : r->spec->def->out_motion(r);
    if (!mo) so_error_set(err, SO_ENUMERIC, r->state == SO_RUN_FAILED ? "no result" : "out of memory");
    return mo;
}

const so_track_result *so_task_track_result(const so_task_result *r)
{
    return r->spec->task == SO_TASK_TRACK && r->state != SO_RUN_FAILED ? &r->trk : NULL;
}

const so_colloc_result *so_task_colloc_result(const so_task_result *r)
{
    return r->spec->task == SO_TASK_COLLOCATE && r->state != SO_RUN_FAILED ? &r->col : NULL;
}

int so_task_summary(const so_task_result *r, so_summary *js, so_error *err)
{
    return r->spec->def->summary(r, js, err);
}

void so_task_report(const so_task_result *r, FILE *f) { r->spec->def->report(r, f); }

int so_task_metrics(const so_task_result *r, double *x)
{
    const so_task_def *d = r->spec->def;
    for (int i = 0; i < d->nmetrics; i++) x[i] = NAN;
    if (r->state != SO_RUN_FAILED) d->metrics_of(r, x);
    return d->nmetrics;
}

int so_task_plot(const so_task_result *r, const char *path, so_error *err)
{
    if (!r->spec->def->plot) return so_error_set(err, SO_EINPUT, "%s has no figure", so_task_name(r->spec->task));
    return r->spec->def->plot(r, path, err);
}

static int write_summary(const so_task_result *r, const char *path, so_error *err)
{
    so_summary *js = so_summary_create();
    if (!js) return so_error_set(err, SO_EENV, "out of memory");
    int rc = so_task_summary(r, js, err);
    if (!rc) rc = so_summary_write(js, path, err);
    so_summary_free(js);
    return rc;
}

static int write_out(const so_task_result *r, const char *path, const char *companion, so_error *err)
{
    const so_task_spec *t = r->spec;
    if (t->def->write_out) return t->def->write_out(r, path, companion, err);
    so_motion *mo = t->def->out_motion ? t->def->out_motion(r) : so_task_motion(r, err);
    if (!mo && t->def->out_motion) so_error_set(err, SO_EENV, "out of memory");
    int rc = mo ? so_motion_write(path, mo, &t->wfmt, err) : SO_ENUMERIC;
    so_motion_free(mo);
    return rc;
}

/* The output file and the summary, written while the figures are drawn
 * (issue 17 item 4: they need no PLplot and cost the figure's wall time
 * otherwise: a few ms of formatting and each file's fsync).  tmp and stmp
 * are their staged names (NULL: none); the summary is not written once the
 * output failed, as when they ran one after the other. */
typedef struct side_writes {
    const so_task_result *r;
    const char *tmp, *ctmp, *stmp;
    int rc_out, rc_sum;
    so_error e_out, e_sum;
} side_writes;

static void *write_side(void *arg)
{
    side_writes *w = arg;
    if (w->tmp) w->rc_out = write_out(w->r, w->tmp, w->ctmp, &w->e_out);
    so_profile_mark("write: output");
    if (!w->rc_out && w->stmp) w->rc_sum = write_summary(w->r, w->stmp, &w->e_sum);
    so_profile_mark("write: summary");
    return NULL;
}

int so_task_write(const so_task_result *r, so_error *err)
{
    const so_task_spec *t = r->spec;
    const int ok = r->state != SO_RUN_FAILED;
    so_error local = {0};
    if (!err) err = &local;
    so_outplan *plan = so_outplan_create();
    if (!plan) return so_error_set(err, SO_EENV, "out of memory");
    /* an interrupt that comes while writing stops before any rename (one
     * that stopped the run is already set: its best point is written) */
    if (t->cancel) so_outplan_set_cancel(plan, t->cancel, t->cancel_user);
    int rc = so_task_plan(t, plan, err);
    if (!rc) rc = so_outplan_check(plan, err);
    /* every staged name first (the plan is not shared between threads),
     * in the order the files were written before they overlapped */
    side_writes w = {.r = r};
    const char *ptmp = NULL, *p2tmp = NULL;
    const int out = ok && t->out[0], fig = ok && t->plot[0] && t->def->plot,
              fig2 = ok && t->plot2[0] && t->def->plot2, sum = t->summary[0] != 0;
    if (!rc && out) {
        char comp[SO_TASK_PATH_MAX];
        int has_comp = so_task_companion(t, comp, sizeof comp) == 0;
        if (!(w.tmp = so_outplan_stage(plan, t->out, err)) || (has_comp && !(w.ctmp = so_outplan_stage(plan, comp, err))))
            rc = err->code ? err->code : SO_EINPUT;
    }
    if (!rc && fig && !(ptmp = so_outplan_stage(plan, t->plot, err))) rc = err->code;
    if (!rc && fig2 && !(p2tmp = so_outplan_stage(plan, t->plot2, err))) rc = err->code;
    if (!rc && sum && !(w.stmp = so_outplan_stage(plan, t->summary, err))) rc = err->code;
    if (!rc) {
        /* with a figure to draw, the other files in a thread beside it */
        pthread_t th;
        const int side = (fig || fig2) && pthread_create(&th, NULL, write_side, &w) == 0;
        if (!side) write_side(&w);
        so_error e_fig = {0};
        int rc_fig = SO_OK;
        if (fig && (!w.rc_out || side)) rc_fig = t->def->plot(r, ptmp, &e_fig);
        if (!rc_fig && fig2 && (!w.rc_out || side)) rc_fig = t->def->plot2(r, p2tmp, &e_fig);
        so_profile_mark("write: plot");
        if (side) pthread_join(th, NULL);
        /* the first failure in the files' order: output, figures, summary */
        rc = w.rc_out ? w.rc_out : rc_fig ? rc_fig : w.rc_sum;
        if (rc) *err = w.rc_out ? w.e_out : rc_fig ? e_fig : w.e_sum;
    }
    if (rc) so_outplan_explain(plan, err);
    if (!rc) rc = so_outplan_commit(plan, err);
    so_profile_mark("write: commit");
    so_outplan_free(plan);
    return rc;
}

/* ---- help --------------------------------------------------------------------------- */

/* head, then the help's lines in a column of width col; tail after the
 * last line */
static void print_entry(FILE *f, const char *head, int col, const char *help, const char *def,
                        const char *tail)
{
    const char *h = help;
    int first = 1;
    while (*h || first) {
        const char *nl = strchr(h, '\n');
        int len = nl ? (int)(nl - h) : (int)strlen(h);
        if (first && (int)strlen(head) < col) fprintf(f, "%-*s%.*s", col, head, len, h);
        else if (first) fprintf(f, "%s\n%-*s%.*s", head, col, "", len, h);
        else fprintf(f, "%-*s%.*s", col, "", len, h);
        first = 0;
        h += len;
        if (*h == '\n') h++;
        if (!*h) fprintf(f, "%s%s%s%s", def ? " (" : "", def ? def : "", def ? ")" : "", tail);
        fprintf(f, "\n");
    }
}

static void print_option(FILE *f, const so_task_option *o)
{
    char head[96];
    snprintf(head, sizeof head, "  --%s%s%s", o->key, o->arg ? " " : "", o->arg ? o->arg : "");
    print_entry(f, head, 21, o->help, o->def, "");
}

void so_task_print_keys(so_task task, FILE *f)
{
    const so_task_def *d = so_task_def_of(task);
    if (!d) return;
    fprintf(f, "[%s]\n", so_task_name(task));
    for (int i = 0; i < d->nopts; i++) {
        const so_task_option *o = &d->opts[i];
        if (!(o->where & SO_OPT_INI)) continue;
        char head[96];
        snprintf(head, sizeof head, "  %s = %s", o->key, o->arg ? o->arg : "yes|no");
        print_entry(f, head, 43, o->help, o->def, (o->where & SO_OPT_CLI) ? "" : "  [problem files only]");
    }
    fprintf(f, "  metrics:");
    for (int i = 0; i < d->nmetrics; i++) fprintf(f, "%s %s", i ? "," : "", d->metrics[i]);
    fprintf(f, "\n\n");
}

void so_task_print_help(so_task task, FILE *f)
{
    const so_task_def *d = so_task_def_of(task);
    if (!d) return;
    fprintf(f, "%s\n\n%s\n", d->usage, d->description);
    const char *groups[16];
    int ng = 0;
    for (int i = 0; i < d->nopts; i++) {
        if (!(d->opts[i].where & SO_OPT_CLI)) continue; /* groups of flags only */
        int seen = 0;
        for (int g = 0; g < ng; g++) seen |= !strcmp(groups[g], d->opts[i].group);
        if (!seen && ng < 16) groups[ng++] = d->opts[i].group;
    }
    for (int g = 0; g < ng; g++) {
        fprintf(f, "\n%s:\n", groups[g]);
        if (!strcmp(groups[g], "input and output") && d->inputs_help) {
            fputs(d->inputs_help, f);
        } else if (!strcmp(groups[g], "input and output")) {
            fprintf(f, "  --data FILE        swing kinematics with q, u, udot (.mot/.sto/.dat; default\n"
                       "                     the built-in synthetic swing data/gait_swing.mot), e.g.\n"
                       "                     the output of swingopt prepare; the default outputs\n"
                       "                     then go to results/<stem of FILE>/\n"
                       "  --side r|l         OpenSim column side (r)\n"
                       "  --map Q=COL,...    column overrides\n"
                       "  --model FILE       model, .sd (built-in problems/leg_model.sd)\n"
                       "  --quiet            no progress on stderr, no report on stdout\n");
        }
        for (int i = 0; i < d->nopts; i++)
            if ((d->opts[i].where & SO_OPT_CLI) && !strcmp(d->opts[i].group, groups[g])) print_option(f, &d->opts[i]);
    }
    if (d->epilogue && d->epilogue[0]) fprintf(f, "\n%s", d->epilogue);
}
