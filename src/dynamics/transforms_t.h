/* Joint transforms of every link for coordinates q (template: SO_T, SO_SIN, SO_COS,
 * SO_DATA, SO_TLINK defined by the including file). */
#include "dynamics/function_t.h"

/* A pin joint whose centre moves, p(q) in the parent's axes: the link's
 * origin is at offset + p(q); its velocity in link axes is E p'(q) u, so
 * the motion subspace is S(q) = [a; E p'], and since dE/dq = -E [a x] the
 * velocity-product term c_J = (dS/dt) u = [0; E (p'' - a x p')] u^2. */
static inline void moving_centre(const so_model *m, SO_DATA *d, int i, const SO_T q)
{
    const so_moving *mv = &m->moving[m->dof_moving[i] - 1];
    SO_T p[3] = {0, 0, 0}, dp[3] = {0, 0, 0}, ddp[3] = {0, 0, 0};
    for (int c = 0; c < mv->ncomp; c++) {
        SO_T v, d1, d2;
        fn_eval_t(&mv->f[c], q, &v, &d1, &d2);
        for (int k = 0; k < 3; k++) {
            p[k] += mv->dir[c][k] * v;
            dp[k] += mv->dir[c][k] * d1;
            ddp[k] += mv->dir[c][k] * d2;
        }
    }
    const double *ax = m->dof_axis[i];
    SO_T axp[3], a[3] = {ax[0], ax[1], ax[2]}, w[3];
    v3_cross(a, dp, axp);
    v3_sub(ddp, axp, w);
    for (int k = 0; k < 3; k++) d->r[i][k] = m->dof_offset[i][k] + p[k];
    m3_mul_v(d->E[i], dp, d->sj[i]);
    m3_mul_v(d->E[i], w, d->cj[i]);
}

SO_TLINK void so_joint_transforms(const so_model *m, SO_DATA *d, const SO_T *q)
{
    for (int i = 0; i < m->ndof; i++) {
        const double *ax = m->dof_axis[i];
        SO_T *E = d->E[i];
        if (m->dof_kind[i] == SO_AXIS_ROT) {
            SO_T R[9];
            rot_axis(ax, SO_SIN(q[i]), SO_COS(q[i]), R);
            /* E = R^T : parent coordinates -> link coordinates */
            E[0] = R[0]; E[1] = R[3]; E[2] = R[6];
            E[3] = R[1]; E[4] = R[4]; E[5] = R[7];
            E[6] = R[2]; E[7] = R[5]; E[8] = R[8];
            for (int k = 0; k < 3; k++) d->r[i][k] = m->dof_offset[i][k];
            if (m->dof_moving[i]) moving_centre(m, d, i, q[i]);
        } else {
            for (int k = 0; k < 9; k++) E[k] = 0.0;
            E[0] = E[4] = E[8] = 1.0;
            for (int k = 0; k < 3; k++) d->r[i][k] = m->dof_offset[i][k] + ax[k] * q[i];
        }
    }
}
