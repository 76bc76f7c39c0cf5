/* The trajectory type: allocation, copy, conversion to a motion table. */
#include "motion_internal.h"
#include "swingopt/traj.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int so_traj_alloc(so_traj *tr, int n, int ndof, int with_tau)
{
    memset(tr, 0, sizeof *tr);
    if (n < 1 || ndof < 1 || ndof > SO_MAX_DOF)
        return SO_EINPUT;
    size_t nn = (size_t)n * (size_t)ndof;
    tr->n = n;
    tr->ndof = ndof;
    tr->t = calloc((size_t)n, sizeof *tr->t);
    tr->q = calloc(nn, sizeof *tr->q);
    tr->u = calloc(nn, sizeof *tr->u);
    tr->udot = calloc(nn, sizeof *tr->udot);
    if (with_tau) tr->tau = calloc(nn, sizeof *tr->tau);
    if (!tr->t || !tr->q || !tr->u || !tr->udot || (with_tau && !tr->tau)) {
        so_traj_free(tr);
        return SO_ENUMERIC;
    }
    return SO_OK;
}

void so_traj_free(so_traj *tr)
{
    if (!tr) return;
    free(tr->t);
    free(tr->q);
    free(tr->u);
    free(tr->udot);
    free(tr->tau);
    memset(tr, 0, sizeof *tr);
}

void so_traj_delete(so_traj *tr)
{
    so_traj_free(tr);
    free(tr);
}

int so_traj_copy(so_traj *dst, const so_traj *src)
{
    int rc = so_traj_alloc(dst, src->n, src->ndof, src->tau != NULL);
    if (rc) return rc;
    size_t nn = (size_t)src->n * (size_t)src->ndof;
    memcpy(dst->t, src->t, (size_t)src->n * sizeof *src->t);
    memcpy(dst->q, src->q, nn * sizeof *src->q);
    memcpy(dst->u, src->u, nn * sizeof *src->u);
    memcpy(dst->udot, src->udot, nn * sizeof *src->udot);
    if (src->tau) memcpy(dst->tau, src->tau, nn * sizeof *src->tau);
    memcpy(dst->label, src->label, sizeof dst->label);
    memcpy(dst->source, src->source, sizeof dst->source);
    return SO_OK;
}

so_traj *so__traj_new(int n, int ndof, const so_model *m)
{
    so_traj *tr = malloc(sizeof *tr);
    if (!tr) return NULL;
    if (so_traj_alloc(tr, n, ndof, 0)) { free(tr); return NULL; }
    if (m) so_traj_label(tr, m);
    return tr;
}

void so_traj_label(so_traj *tr, const so_model *m)
{
    for (int i = 0; i < tr->ndof && i < m->ndof; i++)
        snprintf(tr->label[i], sizeof tr->label[i], "%s", m->dof_name[i]);
}

so_motion *so_traj_motion(const so_model *m, const so_traj *tr, const char *name, int columns)
{
    int nd = tr->ndof;
    if (nd != m->ndof) return NULL;
    static const char *const sfx[4] = {"", "_vel", "_acc", "_torque"};
    const double *src[4] = {tr->q, tr->u, tr->udot, tr->tau};
    int use[4] = {1, (columns & SO_TRAJ_VEL) != 0, (columns & SO_TRAJ_ACC) != 0,
                  (columns & SO_TRAJ_TAU) != 0 && tr->tau != NULL};
    int ncol = 1 + (use[0] + use[1] + use[2] + use[3]) * nd;
    char (*names)[SO_NAME_LEN + 16] = calloc((size_t)ncol, sizeof *names);
    const char **labels = calloc((size_t)ncol, sizeof *labels);
    if (!names || !labels) { free(names); free(labels); return NULL; }
    int c = 0;
    snprintf(names[c++], sizeof names[0], "time");
    for (int g = 0; g < 4; g++)
        if (use[g])
            for (int i = 0; i < nd; i++)
                snprintf(names[c++], sizeof names[0], "%s%s", m->dof_name[i], sfx[g]);
    for (int k = 0; k < ncol; k++) labels[k] = names[k];
    so_motion *mo = so_motion_create(tr->n, ncol, labels);
    free(labels);
    free(names);
    if (!mo) return NULL;
    mo->in_degrees = 1;
    mo->format = SO_FMT_SIMM;
    snprintf(mo->path, sizeof mo->path, "%s", tr->source);
    if (name) snprintf(mo->name, sizeof mo->name, "%s", name);
    for (int r = 0; r < tr->n; r++) {
        c = 0;
        so_motion_set(mo, r, c++, tr->t[r]);
        for (int g = 0; g < 4; g++) {
            if (!use[g]) continue;
            for (int i = 0; i < nd; i++) {
                double scale = (g < 3 && m->dof_kind[i] == SO_AXIS_ROT) ? 180.0 / M_PI : 1.0;
                so_motion_set(mo, r, c++, src[g][(size_t)r * nd + i] * scale);
            }
        }
    }
    return mo;
}
