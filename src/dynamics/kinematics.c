/* Joint transforms, link poses and point positions. */
#include "dynamics/data_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

so_data *so_data_create(const so_model *m)
{
    /* malloc, not calloc: every algorithm writes the scratch it reads
     * (the transforms, then its passes in order), and clearing these 78 kB
     * once per simulation was 2.6 % of the instructions of the passive
     * search (tests/valgrind's memcheck runs would see a read before a
     * write) */
    so_data *d = malloc(sizeof *d);
    if (d) d->ndof = m->ndof;
    return d;
}

void so_data_free(so_data *d) { free(d); }

#include "dynamics/transforms_t.h"

void so_link_poses(const so_model *m, so_data *d)
{
    for (int i = 0; i < m->ndof; i++) {
        int par = m->dof_parent[i];
        if (par < 0) {
            /* R = E^T */
            const double *E = d->E[i];
            double *R = d->R[i];
            R[0] = E[0]; R[1] = E[3]; R[2] = E[6];
            R[3] = E[1]; R[4] = E[4]; R[5] = E[7];
            R[6] = E[2]; R[7] = E[5]; R[8] = E[8];
            v3_copy(d->r[i], d->p[i]);
        } else {
            double t[3];
            m3_mul_t(d->R[par], d->E[i], d->R[i]);
            m3_mul_v(d->R[par], d->r[i], t);
            v3_add(d->p[par], t, d->p[i]);
        }
    }
}

/* ground position of point x given in the frame of link (or ground, -1) */
static void link_point(const so_data *d, int link, const double x[3], double out[3])
{
    if (link < 0) { v3_copy(x, out); return; }
    double t[3];
    m3_mul_v(d->R[link], x, t);
    v3_add(d->p[link], t, out);
}

void so_body_com(const so_model *m, so_data *d, const double *q, int b, double com[3])
{
    so_joint_transforms(m, d, q);
    so_link_poses(m, d);
    link_point(d, m->body_dof[b], m->body_offset[b], com);
}

void so_joint_centre(const so_model *m, so_data *d, const double *q, int b, double pos[3])
{
    double rel[3];
    so_joint_transforms(m, d, q);
    so_link_poses(m, d);
    /* joint point = COM + btj, in the body's (= its link's) axes */
    v3_add(m->body_offset[b], m->body[b].btj, rel);
    link_point(d, m->body_dof[b], rel, pos);
}

void so_body_rotation(const so_model *m, so_data *d, const double *q, int b, double R[9])
{
    so_joint_transforms(m, d, q);
    so_link_poses(m, d);
    int l = m->body_dof[b];
    if (l < 0) {
        memset(R, 0, 9 * sizeof *R);
        R[0] = R[4] = R[8] = 1.0;
    } else {
        memcpy(R, d->R[l], 9 * sizeof *R);
    }
}

void so_body_point(const so_model *m, so_data *d, const double *q, int b,
                   const double p_body[3], double out[3])
{
    double rel[3];
    so_joint_transforms(m, d, q);
    so_link_poses(m, d);
    v3_add(m->body_offset[b], p_body, rel);
    link_point(d, m->body_dof[b], rel, out);
}
