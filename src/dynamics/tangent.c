/* Directional derivatives of the mixed forward dynamics in real
 * arithmetic for planar models (dynamics/tangent.h): a forward-mode
 * tangent of the planar RNEA, the planar CRBA and a Cholesky factor of the
 * free block of the mass matrix. */
#include "dynamics/tangent.h"
#include "dynamics/data_internal.h"

#include <math.h>

#include "dynamics/planar_helpers_t.h"

#define TAN_K 8 /* directions carried together through one RNEA pass */

/* Forward-mode tangent of the recursive Newton-Euler algorithm
 * (Featherstone 2008, Table 5.1) in planar algebra (sec. 2.16),
 * with gravity, at the fixed acceleration udot; transforms already in d.
 * Each line of the table is differentiated along K directions
 * (dq_k, du_k) at once, value and tangents side by side.  The only
 * derivative the table itself does not contain is that of the joint
 * transform: X_i(q_i) = X_J(q_i) X_T for a revolute or a prismatic joint,
 * and dX_J/dq_i = -(S_i x) X_J (the joint's motion S_i seen in the child
 * frame; Featherstone 2008, ch. 2 and the joint models of ch. 4), so
 *     d(X_i m)     = X_i dm - dq_i S_i x (X_i m)        (motion vectors)
 *     d(X_i^T f)   = X_i^T (df + dq_i S_i x* f)          (force vectors).
 * Per link i:
 *     v_i = X_i v_par + S_i u_i
 *     a_i = X_i a_par + S_i udot_i + v_i x S_i u_i
 *     f_i = I_i a_i + v_i x* I_i v_i,   f_par += X_i^T f_i (inward)
 *     tau_i = S_i . f_i
 * and their tangents dv, da, df, dtau by the product rule.  Only the rows
 * with want[i] are returned (row k of dtau, stride ld); links with no
 * moving input above them (act) carry no tangent, and forces flow inward
 * only as far as a wanted row needs them (need). */
static void pl_rnea_tangent(const so_model *m, so_data *d, const double *u, const double *udot, int K,
                            const double *dq, const double *du, int ld, const int *want, double *dtau)
{
    const int n = m->ndof;
    const double v0[3] = {0.0, 0.0, 0.0};
    const double a0[3] = {0.0, -m->gravity[0], -m->gravity[1]}; /* the base accelerates at -g */
    double dv[SO_MAX_DOF][TAN_K][3], da[SO_MAX_DOF][TAN_K][3], df[SO_MAX_DOF][TAN_K][3];
    int act[SO_MAX_DOF], need[SO_MAX_DOF], nzf[SO_MAX_DOF];
    for (int i = 0; i < n; i++) {
        const int par = m->dof_parent[i];
        need[i] = want[i] || (par >= 0 && need[par]);
        int a_i = par >= 0 && act[par];
        for (int k = 0; k < K && !a_i; k++) a_i = dq[k * ld + i] != 0.0 || du[k * ld + i] != 0.0;
        act[i] = nzf[i] = a_i;
        const double *vp = par < 0 ? v0 : d->pv[par], *ap = par < 0 ? a0 : d->pa[par];
        const double c = d->pc[i], s = d->ps[i], rx = d->pr[i][0], ry = d->pr[i][1];
        double S[3], xv[3], xa[3], vJ[3], vxvJ[3];
        double *v = d->pv[i], *a = d->pa[i], *f = d->pf[i];
        pl_subspace(m, i, S);
        pl_xm(c, s, rx, ry, vp, xv);
        pl_xm(c, s, rx, ry, ap, xa);
        for (int r = 0; r < 3; r++) {
            vJ[r] = S[r] * u[i];
            v[r] = xv[r] + vJ[r];
        }
        pl_crm(v, vJ, vxvJ);
        for (int r = 0; r < 3; r++) a[r] = xa[r] + S[r] * udot[i] + vxvJ[r];
        const int massive = m->link_mass[i] > 0.0;
        so_prbi I;
        double Iv[3] = {0.0, 0.0, 0.0};
        pl_link_inertia(m, i, &I);
        if (massive) {
            double vIv[3];
            pl_imul(&I, a, f);
            pl_imul(&I, v, Iv);
            pl_crf(v, Iv, vIv);
            for (int r = 0; r < 3; r++) f[r] += vIv[r];
        } else {
            f[0] = f[1] = f[2] = 0.0;
        }
        if (!act[i]) {
            for (int k = 0; k < K; k++) df[i][k][0] = df[i][k][1] = df[i][k][2] = 0.0;
            continue;
        }
        /* S x (X v_par), S x (X a_par): the transform's derivative */
        double Sxv[3], Sxa[3];
        pl_crm(S, xv, Sxv);
        pl_crm(S, xa, Sxa);
        const int pact = par >= 0 && act[par];
        for (int k = 0; k < K; k++) {
            const double dqi = dq[k * ld + i], dui = du[k * ld + i];
            double tv[3] = {0.0, 0.0, 0.0}, ta[3] = {0.0, 0.0, 0.0}, dvJ[3], t1[3], t2[3];
            if (pact) {
                pl_xm(c, s, rx, ry, dv[par][k], tv);
                pl_xm(c, s, rx, ry, da[par][k], ta);
            }
            double *w = dv[i][k], *b = da[i][k], *g = df[i][k];
            for (int r = 0; r < 3; r++) {
                dvJ[r] = S[r] * dui;
                w[r] = tv[r] - dqi * Sxv[r] + dvJ[r];
            }
            /* d(v x vJ) = dv x vJ + v x dvJ */
            pl_crm(w, vJ, t1);
            pl_crm(v, dvJ, t2);
            for (int r = 0; r < 3; r++) b[r] = ta[r] - dqi * Sxa[r] + t1[r] + t2[r];
            if (massive) {
                /* d(I a + v x* I v) = I da + dv x* I v + v x* I dv */
                double Iw[3], wIv[3], vIw[3];
                pl_imul(&I, b, g);
                pl_imul(&I, w, Iw);
                pl_crf(w, Iv, wIv);
                pl_crf(v, Iw, vIw);
                for (int r = 0; r < 3; r++) g[r] += wIv[r] + vIw[r];
            } else {
                g[0] = g[1] = g[2] = 0.0;
            }
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        const int par = m->dof_parent[i];
        double S[3];
        pl_subspace(m, i, S);
        if (want[i])
            for (int k = 0; k < K; k++)
                dtau[k * ld + i] = S[0] * df[i][k][0] + S[1] * df[i][k][1] + S[2] * df[i][k][2];
        if (par < 0) continue;
        const double c = d->pc[i], s = d->ps[i], rx = d->pr[i][0], ry = d->pr[i][1];
        const double *f = d->pf[i];
        if (nzf[i] && need[par]) {
            double Sxf[3] = {0.0, 0.0, 0.0};
            if (act[i]) pl_crf(S, f, Sxf);
            for (int k = 0; k < K; k++) {
                const double dqi = act[i] ? dq[k * ld + i] : 0.0;
                double h[3], hp[3];
                for (int r = 0; r < 3; r++) h[r] = df[i][k][r] + dqi * Sxf[r];
                pl_xft(c, s, rx, ry, h, hp);
                for (int r = 0; r < 3; r++) df[par][k][r] += hp[r];
            }
            nzf[par] = 1;
        }
        double fp[3];
        pl_xft(c, s, rx, ry, f, fp);
        for (int r = 0; r < 3; r++) d->pf[par][r] += fp[r];
    }
}

int so_mixed_tangent(const so_model *m, so_data *d, const double *q, const double *u,
                     const int *prescribed, const double *udot, int K, const double *dq,
                     const double *du, const double *dtau, double *dudot)
{
    if (!m->planar) return SO_EINPUT;
    const int n = m->ndof;
    int fi[SO_MAX_DOF], want[SO_MAX_DOF], nf = 0;
    for (int i = 0; i < n; i++) {
        want[i] = !prescribed || !prescribed[i];
        if (want[i]) fi[nf++] = i;
    }
    so_pl_transforms(m, d, q);
    /* M_FF by the composite rigid body algorithm (Featherstone 2008,
     * Table 6.2) over the free coordinates, and its Cholesky factor
     * M_FF = L L^T */
    so_pl_crba(m, d, want, d->M);
    for (int a = 0; a < nf; a++)
        for (int b = 0; b < nf; b++) d->L[a * nf + b] = d->M[fi[a] * n + fi[b]];
    if (nf > 0 && so_chol(d->L, nf, nf)) return SO_ENUMERIC;
    for (int k0 = 0; k0 < K; k0 += TAN_K) {
        const int kk = K - k0 < TAN_K ? K - k0 : TAN_K;
        double *out = dudot + (size_t)k0 * n;
        /* dID_F into the free entries of out, then M_FF^-1 (dtau_F - dID_F) */
        pl_rnea_tangent(m, d, u, udot, kk, dq + (size_t)k0 * n, du + (size_t)k0 * n, n, want, out);
        for (int k = 0; k < kk; k++) {
            double r[SO_MAX_DOF], *o = out + (size_t)k * n;
            const double *dt = dtau ? dtau + (size_t)(k0 + k) * n : NULL;
            for (int a = 0; a < nf; a++) r[a] = (dt ? dt[fi[a]] : 0.0) - o[fi[a]];
            so_chol_solve(d->L, nf, nf, r);
            for (int i = 0; i < n; i++) o[i] = 0.0;
            for (int a = 0; a < nf; a++) o[fi[a]] = r[a];
        }
    }
    return SO_OK;
}
