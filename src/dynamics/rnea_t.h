/* Recursive Newton-Euler algorithm (Featherstone 2008, Table 5.1), one
 * single-axis link per coordinate; transforms already in d (template). */

#include "dynamics/rnea_helpers_t.h"

SO_TLINK void so_rnea(const so_model *m, SO_DATA *d, const SO_T *u, const SO_T *udot,
                   int gravity_on, SO_T *tau)
{
    const int n = m->ndof;
    /* the base accelerates upward at -g: gravity without a force term */
    SO_T a0[6] = {0, 0, 0, 0, 0, 0};
    if (gravity_on) { a0[3] = -m->gravity[0]; a0[4] = -m->gravity[1]; a0[5] = -m->gravity[2]; }
    const SO_T v0[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < n; i++) {
        int par = m->dof_parent[i];
        const SO_T *vp = par < 0 ? v0 : d->v[par];
        const SO_T *ap = par < 0 ? a0 : d->a[par];
        SO_T S[6], vJ[6], t[6];
        subspace(m, d, i, S);
        for (int k = 0; k < 6; k++) vJ[k] = S[k] * u[i];
        sx_motion(d->E[i], d->r[i], vp, d->v[i]);
        for (int k = 0; k < 6; k++) d->v[i][k] += vJ[k];
        sx_motion(d->E[i], d->r[i], ap, d->a[i]);
        s_crm(d->v[i], vJ, t);
        SO_T qdd = udot ? udot[i] : 0.0;
        for (int k = 0; k < 6; k++) d->a[i][k] += S[k] * qdd + t[k];
        if (m->dof_moving[i]) /* c_J = (dS/dq) u^2 of a moving joint centre */
            for (int k = 0; k < 3; k++) d->a[i][3 + k] += d->cj[i][k] * u[i] * u[i];
        if (m->link_mass[i] > 0.0) {
            so_rbi I;
            link_inertia(m, i, &I);
            SO_T Ia[6], Iv[6], vxIv[6];
            rbi_mul(&I, d->a[i], Ia);
            rbi_mul(&I, d->v[i], Iv);
            s_crf(d->v[i], Iv, vxIv);
            for (int k = 0; k < 6; k++) d->f[i][k] = Ia[k] + vxIv[k];
        } else {
            for (int k = 0; k < 6; k++) d->f[i][k] = 0.0;
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        SO_T S[6];
        subspace(m, d, i, S);
        SO_T s = 0.0;
        for (int k = 0; k < 6; k++) s += S[k] * d->f[i][k];
        tau[i] = s;
        int par = m->dof_parent[i];
        if (par >= 0) {
            SO_T fp[6];
            sx_force_t(d->E[i], d->r[i], d->f[i], fp);
            for (int k = 0; k < 6; k++) d->f[par][k] += fp[k];
        }
    }
}
