/* Value parsers for problem files, the ligament keys shared by several
 * tasks, and small helpers. */
#include "problem_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const char *const so_joint3[3] = {"hip_angle", "knee_angle", "ankle_angle"};

/* ---- ligaments: the library's option setter (ligament.h) ------------------- */

int so_lig_finish(so_problem *p, so_error *err)
{
    return so_ligament_build(p->m, &p->ligc, &p->lig, p->file, err);
}

int so_output_set(so_problem *p, const char *key, const char *value)
{
    char *dst = !strcmp(key, "out") ? p->out : !strcmp(key, "summary") ? p->summary
              : !strcmp(key, "plot") ? p->plot : NULL;
    if (!dst) return 0;
    snprintf(dst, SO_PATH_MAX, "%s", strcmp(value, "none") ? value : "");
    return 1;
}

/* ---- metrics and names ------------------------------------------------------- */

void so_metrics_nan(so_run_result *r, int n)
{
    r->nmetric = n;
    for (int i = 0; i < n && i < SO_RUN_MAX_METRICS; i++) r->metric[i] = NAN;
}

int so_metric_index(so_task t, const char *name)
{
    const char *const *names;
    int n = so_task_metrics(t, &names);
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name)) return i;
    return -1;
}

static const char *const task_names[SO_TASK_COUNT] = {"inverse", "forward", "passive", "track",
                                                      "collocate"};

const char *so_task_name(so_task t)
{
    return t >= 0 && t < SO_TASK_COUNT ? task_names[t] : "?";
}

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
    switch (t) {
    case SO_TASK_INVERSE: return &so_task_inverse_def;
    case SO_TASK_FORWARD: return &so_task_forward_def;
    case SO_TASK_PASSIVE: return &so_task_passive_def;
    case SO_TASK_TRACK: return &so_task_track_def;
    case SO_TASK_COLLOCATE: return &so_task_collocate_def;
    default: return NULL;
    }
}

int so_task_options(so_task t, const so_task_option **opts)
{
    const so_task_def *d = so_task_def_of(t);
    if (!d) { *opts = NULL; return 0; }
    *opts = d->opts;
    return d->nopts;
}

int so_task_metrics(so_task t, const char *const **names)
{
    const so_task_def *d = so_task_def_of(t);
    if (!d) { *names = NULL; return 0; }
    *names = d->metrics;
    return d->nmetrics;
}

const char *so_run_state_name(so_run_state s)
{
    return s == SO_RUN_OK ? "ok" : s == SO_RUN_NOT_CONVERGED ? "not_converged" : "failed";
}

void so_run_result_free(so_run_result *r)
{
    if (!r) return;
    so_motion_free(r->motion);
    r->motion = NULL;
}

void so_sim_metrics(const so_model *m, const so_traj *s, const so_sim_result *res,
                    const int *prescribed, double *err_rms_deg, double rms3[3], double max3[3])
{
    double rms[SO_MAX_DOF], mx[SO_MAX_DOF];
    so_sim_error(m, s, res, rms, mx);
    const double deg = 180.0 / M_PI;
    for (int j = 0; j < 3; j++) {
        int i = so_model_dof(m, so_joint3[j]);
        rms3[j] = i >= 0 ? rms[i] * deg : NAN;
        max3[j] = i >= 0 ? mx[i] * deg : NAN;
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

