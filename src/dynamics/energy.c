/* Energy and whole-body centre of mass. */
#include "dynamics/data_internal.h"

#include <string.h>

void so_energy(const so_model *m, so_data *d, const double *q, const double *u,
               double *kinetic, double *potential)
{
    so_joint_transforms(m, d, q);
    so_link_poses(m, d);
    /* link velocities by the forward pass of RNEA; T = 1/2 v . I v */
    double ke = 0.0, pe = 0.0;
    const double v0[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < m->ndof; i++) {
        int par = m->dof_parent[i];
        sx_motion(d->E[i], d->r[i], par < 0 ? v0 : d->v[par], d->v[i]);
        const double *ax = m->dof_axis[i];
        if (m->dof_kind[i] == SO_AXIS_ROT) {
            for (int k = 0; k < 3; k++) d->v[i][k] += ax[k] * u[i];
            if (m->dof_moving[i]) /* the moving centre's own velocity */
                for (int k = 0; k < 3; k++) d->v[i][3 + k] += d->sj[i][k] * u[i];
        } else
            for (int k = 0; k < 3; k++) d->v[i][3 + k] += ax[k] * u[i];
        if (m->link_mass[i] > 0.0) {
            so_rbi I;
            I.m = m->link_mass[i];
            v3_copy(m->link_com[i], I.c);
            memcpy(I.Ic, m->link_icom[i], sizeof I.Ic);
            double f[6];
            rbi_mul(&I, d->v[i], f);
            ke += 0.5 * (v3_dot(d->v[i], f) + v3_dot(d->v[i] + 3, f + 3));
            double c[3], t[3];
            m3_mul_v(d->R[i], m->link_com[i], t);
            v3_add(d->p[i], t, c);
            pe -= m->link_mass[i] * v3_dot(m->gravity, c);
        }
    }
    *kinetic = ke;
    *potential = pe;
}

void so_com_motion(const so_model *m, so_data *d, const double *q, const double *u,
                   const double *udot, double pos[3], double vel[3], double acc[3])
{
    /* the RNEA forward pass gives each link's spatial velocity and
     * acceleration; the COM's classical velocity/acceleration follow */
    so_joint_transforms(m, d, q);
    so_link_poses(m, d);
    double tau[SO_MAX_DOF];
    so_rnea(m, d, u, udot, 0, tau);
    double P[3] = {0, 0, 0}, V[3] = {0, 0, 0}, A[3] = {0, 0, 0}, mt = 0.0;
    for (int i = 0; i < m->ndof; i++) {
        double mi = m->link_mass[i];
        if (!(mi > 0.0)) continue;
        const double *c = m->link_com[i], *w = d->v[i], *vo = d->v[i] + 3;
        const double *al = d->a[i], *ao = d->a[i] + 3;
        double wc[3], vc[3], t1[3], t2[3], ac[3], wvc[3];
        /* COM velocity in link coords: vo + w x c */
        v3_cross(w, c, wc);
        v3_add(vo, wc, vc);
        /* spatial acc -> classical: a_c = ao + al x c + w x (vo + w x c) */
        v3_cross(al, c, t1);
        v3_cross(w, vc, wvc);
        v3_add(ao, t1, t2);
        v3_add(t2, wvc, ac);
        double cg[3], vg[3], ag[3], tt[3];
        m3_mul_v(d->R[i], c, tt);
        v3_add(d->p[i], tt, cg);
        m3_mul_v(d->R[i], vc, vg);
        m3_mul_v(d->R[i], ac, ag);
        for (int k = 0; k < 3; k++) {
            P[k] += mi * cg[k];
            V[k] += mi * vg[k];
            A[k] += mi * ag[k];
        }
        mt += mi;
    }
    for (int k = 0; k < 3; k++) {
        if (pos) pos[k] = P[k] / mt;
        if (vel) vel[k] = V[k] / mt;
        if (acc) acc[k] = A[k] / mt;
    }
}
