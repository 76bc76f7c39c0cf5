/* The same algorithms in planar spatial algebra (Featherstone 2008,
 * sec. 2.16): when every rotation axis is along z and every translation
 * lies in the xy plane, motion and force vectors reduce to three numbers
 * (angular z; linear x, y), Plucker transforms to (cos, sin, rx, ry) and a
 * rigid-body inertia to (m, cx, cy, Izz).  The generalized forces are
 * exactly those of the 3-D algorithms (tests/core/test_dynamics.c checks
 * it); products of inertia with z and z offsets only change the
 * out-of-plane constraint forces, which no coordinate feels.
 * Template: SO_T, SO_RE, SO_SIN, SO_COS, SO_DATA, SO_TLINK as in the other *_t.h files. */

#include "dynamics/planar_helpers_t.h"

SO_TLINK void so_pl_transforms(const so_model *m, SO_DATA *d, const SO_T *q)
{
    for (int i = 0; i < m->ndof; i++) {
        const double *ax = m->dof_axis[i], *off = m->dof_offset[i];
        if (m->dof_kind[i] == SO_AXIS_ROT) {
            SO_T ph = ax[2] * q[i];  /* axis is +z or -z */
            SO_SINCOS(ph, &d->ps[i], &d->pc[i]);
            d->pr[i][0] = off[0];
            d->pr[i][1] = off[1];
        } else {
            d->pc[i] = 1.0;
            d->ps[i] = 0.0;
            d->pr[i][0] = off[0] + ax[0] * q[i];
            d->pr[i][1] = off[1] + ax[1] * q[i];
        }
    }
}

SO_TLINK void so_pl_rnea(const so_model *m, SO_DATA *d, const SO_T *u, const SO_T *udot, int gravity_on,
                      SO_T *tau)
{
    const int n = m->ndof;
    SO_T a0[3] = {0, 0, 0};
    if (gravity_on) { a0[1] = -m->gravity[0]; a0[2] = -m->gravity[1]; }
    const SO_T v0[3] = {0, 0, 0};
    for (int i = 0; i < n; i++) {
        int par = m->dof_parent[i];
        const SO_T *vp = par < 0 ? v0 : d->pv[par];
        const SO_T *ap = par < 0 ? a0 : d->pa[par];
        SO_T c = d->pc[i], s = d->ps[i], rx = d->pr[i][0], ry = d->pr[i][1];
        SO_T S[3], *v = d->pv[i], *a = d->pa[i];
        pl_subspace(m, i, S);
        SO_T qd = u[i], qdd = udot ? udot[i] : 0.0;
        pl_xm(c, s, rx, ry, vp, v);
        pl_xm(c, s, rx, ry, ap, a);
        SO_T vJ0 = S[0] * qd, vJx = S[1] * qd, vJy = S[2] * qd;
        v[0] += vJ0; v[1] += vJx; v[2] += vJy;
        /* a += S qdd + v x vJ */
        a[0] += S[0] * qdd;
        a[1] += S[1] * qdd - v[0] * vJy + v[2] * vJ0;
        a[2] += S[2] * qdd + v[0] * vJx - v[1] * vJ0;
        SO_T *f = d->pf[i];
        if (m->link_mass[i] > 0.0) {
            so_prbi I;
            pl_link_inertia(m, i, &I);
            SO_T Ia[3], Iv[3];
            pl_imul(&I, a, Ia);
            pl_imul(&I, v, Iv);
            /* f = I a + v x* I v */
            f[0] = Ia[0] + v[1] * Iv[2] - v[2] * Iv[1];
            f[1] = Ia[1] - v[0] * Iv[2];
            f[2] = Ia[2] + v[0] * Iv[1];
        } else {
            f[0] = f[1] = f[2] = 0.0;
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        SO_T S[3], *f = d->pf[i];
        pl_subspace(m, i, S);
        tau[i] = S[0] * f[0] + S[1] * f[1] + S[2] * f[2];
        int par = m->dof_parent[i];
        if (par >= 0) {
            SO_T fp[3];
            pl_xft(d->pc[i], d->ps[i], d->pr[i][0], d->pr[i][1], f, fp);
            d->pf[par][0] += fp[0];
            d->pf[par][1] += fp[1];
            d->pf[par][2] += fp[2];
        }
    }
}

/* CRBA (Featherstone 2008, Table 6.2).  rows NULL: all of M; else only the
 * entries M_ij with rows[i] and rows[j] (the others stay 0), from the
 * composite inertias of the links at or below such a coordinate: the
 * same operations on those entries, skipping the rest (the tangent's
 * M_FF, dynamics/tangent.c). */
SO_TLINK void so_pl_crba(const so_model *m, SO_DATA *d, const int *rows, SO_T *M)
{
    const int n = m->ndof;
    so_prbi *Ic = d->pIc;
    int below[SO_MAX_DOF]; /* a wanted row at or above link i */
    for (int k = 0; k < n * n; k++) M[k] = 0.0;
    for (int i = 0; i < n; i++) {
        pl_link_inertia(m, i, &Ic[i]);
        below[i] = !rows || rows[i] || (m->dof_parent[i] >= 0 && below[m->dof_parent[i]]);
    }
    for (int i = n - 1; i >= 0; i--) {
        int par = m->dof_parent[i];
        if (par < 0 || !below[par] || !(SO_RE(Ic[i].m) > 0.0)) continue;
        /* child inertia in parent coordinates, added to the parent's */
        SO_T c = d->pc[i], s = d->ps[i];
        SO_T cx = c * Ic[i].cx - s * Ic[i].cy + d->pr[i][0];
        SO_T cy = s * Ic[i].cx + c * Ic[i].cy + d->pr[i][1];
        so_prbi *P = &Ic[par];
        SO_T mt = P->m + Ic[i].m;
        SO_T gx = (P->m * P->cx + Ic[i].m * cx) / mt, gy = (P->m * P->cy + Ic[i].m * cy) / mt;
        SO_T d1x = P->cx - gx, d1y = P->cy - gy, d2x = cx - gx, d2y = cy - gy;
        P->Ic = P->Ic + Ic[i].Ic + P->m * (d1x * d1x + d1y * d1y) + Ic[i].m * (d2x * d2x + d2y * d2y);
        P->m = mt;
        P->cx = gx;
        P->cy = gy;
    }
    for (int i = n - 1; i >= 0; i--) {
        if (rows && !rows[i]) continue;
        SO_T S[3], F[3];
        pl_subspace(m, i, S);
        pl_imul(&Ic[i], S, F);
        M[i * n + i] = S[0] * F[0] + S[1] * F[1] + S[2] * F[2];
        int j = i;
        /* up the path to the root, while a wanted row remains above */
        while (m->dof_parent[j] >= 0 && below[m->dof_parent[j]]) {
            SO_T Fp[3];
            pl_xft(d->pc[j], d->ps[j], d->pr[j][0], d->pr[j][1], F, Fp);
            F[0] = Fp[0]; F[1] = Fp[1]; F[2] = Fp[2];
            j = m->dof_parent[j];
            if (rows && !rows[j]) continue;
            pl_subspace(m, j, S);
            M[i * n + j] = M[j * n + i] = S[0] * F[0] + S[1] * F[1] + S[2] * F[2];
        }
    }
}

/* The planar root joint of so_pl_aba as one 3-dof joint: with the
 * articulated inertia IA and bias pA of link 2 complete, solve
 * D qdd = tau - S'(pA + IA a'), D = S' IA S, a' = X a_ground + c_J, or, if
 * the joint is prescribed, return tau = S'(IA a + pA).  Sets d->pa[2]. */
static int pl_root3(const so_model *m, SO_DATA *d, int pres, SO_T *udot, SO_T *tau)
{
    SO_T c = d->pc[2], s = d->ps[2];
    const SO_T *A = d->pIA[2], *pA = d->ppA[2], *cb = d->pcb[2];
    /* columns of S: x slider, y slider, rotation */
    const SO_T S[3][3] = {{0.0, c, -s}, {0.0, s, c}, {1.0, 0.0, 0.0}};
    SO_T gx = -m->gravity[0], gy = -m->gravity[1];
    SO_T ap[3] = {0.0, c * gx + s * gy + cb[1], -s * gx + c * gy + cb[2]};
    SO_T *a = d->pa[2];
    SO_T IAa[3];
    if (pres) {
        for (int r = 0; r < 3; r++) a[r] = ap[r] + S[0][r] * udot[0] + S[1][r] * udot[1] + S[2][r] * udot[2];
    } else {
        SO_T U[3][3], Dm[3][3], rhs[3];
        for (int j = 0; j < 3; j++)
            for (int r = 0; r < 3; r++) U[j][r] = A[3 * r] * S[j][0] + A[3 * r + 1] * S[j][1] + A[3 * r + 2] * S[j][2];
        for (int r = 0; r < 3; r++) IAa[r] = A[3 * r] * ap[0] + A[3 * r + 1] * ap[1] + A[3 * r + 2] * ap[2];
        for (int j = 0; j < 3; j++) {
            for (int k = 0; k < 3; k++) Dm[j][k] = S[j][0] * U[k][0] + S[j][1] * U[k][1] + S[j][2] * U[k][2];
            rhs[j] = tau[j] - (S[j][0] * (pA[0] + IAa[0]) + S[j][1] * (pA[1] + IAa[1]) + S[j][2] * (pA[2] + IAa[2]));
        }
        /* D is 3x3 SPD and well conditioned (masses and a rotational
         * inertia): solve with its adjugate, one division, no square roots */
        SO_T a11 = Dm[0][0], a12 = Dm[0][1], a13 = Dm[0][2], a22 = Dm[1][1], a23 = Dm[1][2], a33 = Dm[2][2];
        SO_T c11 = a22 * a33 - a23 * a23, c12 = a13 * a23 - a12 * a33, c13 = a12 * a23 - a13 * a22;
        SO_T c22 = a11 * a33 - a13 * a13, c23 = a12 * a13 - a11 * a23, c33 = a11 * a22 - a12 * a12;
        SO_T det = a11 * c11 + a12 * c12 + a13 * c13;
        if (!(SO_RE(det) > 0.0) || !(SO_RE(c11) > 0.0)) return 1;
        SO_T id = 1.0 / det;
        SO_T x0 = (c11 * rhs[0] + c12 * rhs[1] + c13 * rhs[2]) * id;
        SO_T x1 = (c12 * rhs[0] + c22 * rhs[1] + c23 * rhs[2]) * id;
        SO_T x2 = (c13 * rhs[0] + c23 * rhs[1] + c33 * rhs[2]) * id;
        udot[0] = x0;
        udot[1] = x1;
        udot[2] = x2;
        for (int r = 0; r < 3; r++) a[r] = ap[r] + S[0][r] * x0 + S[1][r] * x1 + S[2][r] * x2;
        return 0;
    }
    for (int r = 0; r < 3; r++) IAa[r] = A[3 * r] * a[0] + A[3 * r + 1] * a[1] + A[3 * r + 2] * a[2] + pA[r];
    for (int j = 0; j < 3; j++) tau[j] = S[j][0] * IAa[0] + S[j][1] * IAa[1] + S[j][2] * IAa[2];
    return 0;
}

/* Hybrid articulated-body algorithm (Featherstone 2008, Table 7.1 with the
 * known-acceleration joints of sec. 9.2) in planar algebra.  Joints with
 * prescribed[i] take udot[i] as given and return tau[i]; the others take
 * tau[i] and return udot[i].  O(n), no mass matrix.  Transforms already in
 * d.  Returns SO_ENUMERIC if an articulated pivot is not positive.
 *
 * Kept as one function (about 160 lines) on purpose, so that it reads
 * line by line against the book's table: its three passes share the
 * per-link quantities (v, c, IA, pA, U, D, u) of Table 7.1 and the
 * planar-root special case runs through all three.  The passes, each
 * marked by its loop below:
 *   1. outward (i = first..n-1): velocities v_i, velocity-product
 *      accelerations c_i (cb), rigid-body inertias I_i (IA) and bias
 *      forces p_i (pA);
 *   2. inward (i = n-1..first): articulated inertias IA_i and bias forces
 *      pA_i, with U_i, D_i, u_i for the free joints, each passed on to the
 *      parent; the 3-dof root ends it (pl_root3 solves its accelerations);
 *   3. outward (i = (root3 ? 3 : 0)..n-1): accelerations a_i, then udot_i
 *      of the free joints and tau_i of the prescribed ones.
 * Splitting a pass out would need those arrays and the root flags as
 * parameters and hide the book's order of operations. */
SO_TLINK int so_pl_aba(const so_model *m, SO_DATA *d, const SO_T *u, const int *prescribed, SO_T *udot,
                    SO_T *tau)
{
    const int n = m->ndof;
    const SO_T v0[3] = {0, 0, 0};
    SO_T (*IA)[9] = d->pIA, (*pA)[3] = d->ppA, (*cb)[3] = d->pcb, (*U)[3] = d->pU;
    SO_T *D = d->pD, *uu = d->puu;
    /* A planar pelvis joint to ground (model.h: planar_root) is handled as
     * one 3-dof joint on link 2 (Featherstone 2008, Table 7.1 with a 3x3
     * D), which takes the two massless slider links out of the serial
     * chain.  Its motion subspace in the pelvis frame is
     * S = [e_rot, E (x), E (y)] with E the 2x2 rotation by -q2, so
     * S depends on q2 and contributes the velocity product c_J = dS/dt u. */
    const int root3 = m->planar_root &&
                      (!prescribed || (prescribed[0] == prescribed[1] && prescribed[1] == prescribed[2]));
    const int first = root3 ? 2 : 0;
    for (int i = first; i < n; i++) {
        int par = m->dof_parent[i];
        SO_T S[3], *v = d->pv[i];
        if (root3 && i == 2) {
            SO_T c = d->pc[2], s = d->ps[2];
            v[0] = u[2];
            v[1] = c * u[0] + s * u[1];
            v[2] = -s * u[0] + c * u[1];
            cb[2][0] = 0.0;
            cb[2][1] = u[2] * v[2];
            cb[2][2] = -u[2] * v[1];
        } else {
            pl_subspace(m, i, S);
            pl_xm(d->pc[i], d->ps[i], d->pr[i][0], d->pr[i][1], par < 0 ? v0 : d->pv[par], v);
            SO_T vJ0 = S[0] * u[i], vJx = S[1] * u[i], vJy = S[2] * u[i];
            v[0] += vJ0; v[1] += vJx; v[2] += vJy;
            cb[i][0] = 0.0;
            cb[i][1] = -v[0] * vJy + v[2] * vJ0;
            cb[i][2] = v[0] * vJx - v[1] * vJ0;
        }
        SO_T *A = IA[i];
        if (!(m->link_mass[i] > 0.0)) {
            for (int k = 0; k < 9; k++) A[k] = 0.0;
            pA[i][0] = pA[i][1] = pA[i][2] = 0.0;
            continue;
        }
        so_prbi I;
        pl_link_inertia(m, i, &I);
        /* 3x3 inertia matrix of (m, c, Ic): f = I v as in pl_imul */
        SO_T mm = I.m, cx = I.cx, cy = I.cy;
        A[0] = I.Ic + mm * (cx * cx + cy * cy); A[1] = -mm * cy; A[2] = mm * cx;
        A[3] = -mm * cy; A[4] = mm; A[5] = 0.0;
        A[6] = mm * cx; A[7] = 0.0; A[8] = mm;
        SO_T Iv[3];
        pl_imul(&I, v, Iv);
        pA[i][0] = v[1] * Iv[2] - v[2] * Iv[1];
        pA[i][1] = -v[0] * Iv[2];
        pA[i][2] = v[0] * Iv[1];
    }
    for (int i = n - 1; i >= first; i--) {
        SO_T S[3], pa[3];
        int par = m->dof_parent[i];
        if (root3 && i == 2) {
            if (pl_root3(m, d, prescribed != NULL && prescribed[0], udot, tau)) return SO_ENUMERIC;
            break;
        }
        pl_subspace(m, i, S);
        /* A: the articulated inertia of the subtree; a free joint reduces
         * it in place to Ia (the third pass needs IA only at prescribed
         * joints, which pass it on unreduced) */
        const SO_T *A = IA[i];
        SO_T *Ia = IA[i];
        if (prescribed && prescribed[i]) {
            if (par < 0) continue; /* nothing to pass on */
            SO_T ck[3] = {cb[i][0] + S[0] * udot[i], cb[i][1] + S[1] * udot[i], cb[i][2] + S[2] * udot[i]};
            for (int r = 0; r < 3; r++)
                pa[r] = pA[i][r] + A[3 * r] * ck[0] + A[3 * r + 1] * ck[1] + A[3 * r + 2] * ck[2];
        } else {
            if (m->dof_kind[i] == SO_AXIS_ROT) { /* S = (+-1, 0, 0) */
                U[i][0] = S[0] * A[0]; U[i][1] = S[0] * A[3]; U[i][2] = S[0] * A[6];
                D[i] = A[0];
            } else {
                for (int r = 0; r < 3; r++) U[i][r] = A[3 * r + 1] * S[1] + A[3 * r + 2] * S[2];
                D[i] = S[1] * U[i][1] + S[2] * U[i][2];
            }
            if (!(SO_RE(D[i]) > 0.0)) return SO_ENUMERIC;
            uu[i] = tau[i] - (S[0] * pA[i][0] + S[1] * pA[i][1] + S[2] * pA[i][2]);
            SO_T invD = 1.0 / D[i];
            D[i] = invD;  /* kept as the reciprocal for the third pass */
            /* for the third pass, U . a_i = U . (X a_par + cb) =
             * (X^T U) . a_par + U . cb: keep X^T U and fold U . cb into uu,
             * so that udot_i waits only on one dot product with a_par */
            pl_xft(d->pc[i], d->ps[i], d->pr[i][0], d->pr[i][1], U[i], d->pUx[i]);
            d->puc[i] = uu[i] - (U[i][1] * cb[i][1] + U[i][2] * cb[i][2]);
            if (par < 0) continue; /* the root passes nothing on */
            SO_T U0 = U[i][0] * invD, U1 = U[i][1] * invD, U2 = U[i][2] * invD;
            Ia[0] -= U[i][0] * U0;
            Ia[4] -= U[i][1] * U1;
            Ia[8] -= U[i][2] * U2;
            Ia[1] -= U[i][0] * U1; Ia[3] = Ia[1];
            Ia[2] -= U[i][0] * U2; Ia[6] = Ia[2];
            Ia[5] -= U[i][1] * U2; Ia[7] = Ia[5];
            SO_T w = uu[i] * invD;
            /* the angular part of the velocity-product acceleration is 0 */
            for (int r = 0; r < 3; r++)
                pa[r] = pA[i][r] + Ia[3 * r + 1] * cb[i][1] + Ia[3 * r + 2] * cb[i][2] + U[i][r] * w;
        }
        if (par < 0) continue;
        /* IA_par += X^T Ia X with the planar motion transform
         * X = [[1, 0], [w, E]], w = (s rx - c ry, s ry + c rx), E the 2x2
         * rotation: with Ia = [[p, q'], [q, R]] and g = q + R w,
         * X^T Ia X = [[p + q.w + w.g, (E'g)'], [E'g, E'R E]]. */
        SO_T c = d->pc[i], s = d->ps[i], rx = d->pr[i][0], ry = d->pr[i][1];
        SO_T wx = s * rx - c * ry, wy = s * ry + c * rx;
        SO_T gx = Ia[3] + Ia[4] * wx + Ia[5] * wy, gy = Ia[6] + Ia[7] * wx + Ia[8] * wy;
        SO_T tl = Ia[0] + Ia[3] * wx + Ia[6] * wy + wx * gx + wy * gy;
        SO_T ex = c * gx - s * gy, ey = s * gx + c * gy;  /* E^T g */
        /* E^T R E, R = [[r11, r12], [r12, r22]] */
        SO_T r11 = Ia[4], r12 = Ia[5], r22 = Ia[8];
        SO_T a11 = c * r11 - s * r12, a12 = c * r12 - s * r22;   /* row 1 of E^T R */
        SO_T a21 = s * r11 + c * r12, a22 = s * r12 + c * r22;   /* row 2 */
        SO_T b11 = a11 * c - a12 * s, b12 = a11 * s + a12 * c, b22 = a21 * s + a22 * c;
        SO_T *P = IA[par];
        P[0] += tl;
        P[1] += ex; P[3] += ex;
        P[2] += ey; P[6] += ey;
        P[4] += b11;
        P[5] += b12; P[7] += b12;
        P[8] += b22;
        SO_T fp[3];
        pl_xft(c, s, rx, ry, pa, fp);
        pA[par][0] += fp[0];
        pA[par][1] += fp[1];
        pA[par][2] += fp[2];
    }
    SO_T a0[3] = {0.0, -m->gravity[0], -m->gravity[1]};
    for (int i = root3 ? 3 : 0; i < n; i++) {
        int par = m->dof_parent[i];
        SO_T S[3], a[3];
        pl_subspace(m, i, S);
        /* locals, not d->pa[i], so that the stores to udot cannot alias */
        pl_xm(d->pc[i], d->ps[i], d->pr[i][0], d->pr[i][1], par < 0 ? a0 : d->pa[par], a);
        a[1] += cb[i][1];
        a[2] += cb[i][2];
        int pres = prescribed && prescribed[i];
        const SO_T *ap = par < 0 ? a0 : d->pa[par];
        SO_T qdd = pres ? udot[i] : (d->puc[i] - (d->pUx[i][0] * ap[0] + d->pUx[i][1] * ap[1] +
                                               d->pUx[i][2] * ap[2])) * D[i];
        a[0] += S[0] * qdd;
        a[1] += S[1] * qdd;
        a[2] += S[2] * qdd;
        d->pa[i][0] = a[0];
        d->pa[i][1] = a[1];
        d->pa[i][2] = a[2];
        if (pres) {
            /* tau = S . (IA a + pA) with the subtree's articulated inertia */
            const SO_T *A = IA[i];
            SO_T f0 = A[0] * a[0] + A[1] * a[1] + A[2] * a[2] + pA[i][0];
            SO_T f1 = A[3] * a[0] + A[4] * a[1] + A[5] * a[2] + pA[i][1];
            SO_T f2 = A[6] * a[0] + A[7] * a[1] + A[8] * a[2] + pA[i][2];
            tau[i] = S[0] * f0 + S[1] * f1 + S[2] * f2;
        } else {
            udot[i] = qdd;
        }
    }
    return SO_OK;
}
