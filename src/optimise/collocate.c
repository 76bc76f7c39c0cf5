/* Minimal-torque swing by direct collocation, solved with Ipopt through its
 * C interface.  See swingopt/collocate.h for the problem.
 *
 * Why the implicit (inverse-dynamics) form of the dynamics,
 *     ID_F(q, u, a) - tau_F = 0   at every collocation point,
 * with the accelerations a_F as unknowns, rather than the explicit form
 * a_F = M_FF^-1 (tau_F - c_F - M_FP a_P):
 *  - it needs one recursive Newton-Euler pass per point, no factorisation,
 *    and stays well defined where the explicit form would divide by a badly
 *    conditioned mass matrix;
 *  - its derivatives are simple: d/da = M_FF (exact, the mass matrix),
 *    d/dtau = -I, and d/dq, d/du by complex step through RNEA; ID is linear
 *    in a and quadratic in u, which makes most of the Hessian exact too;
 *  - all nonlinearity sits in small per-point blocks, while the
 *    discretisation (defect) constraints become linear in the unknowns
 *    (q' = u and u' = a are linear), so their Jacobian is constant and their
 *    Hessian zero.
 * The price is nf more unknowns per point, which the sparse solver absorbs
 * (van den Bogert et al. 2011, Procedia IUTAM 2:297-304, argue the same for
 * implicit musculoskeletal dynamics).
 *
 * Variables, per collocation point p (block of 4 nf):
 *     [ q_F (nf) | u_F (nf) | a_F (nf) | tau_F (nf) ]
 * Constraints: the nf dynamics rows of every point, then per interval the
 * defects, divided by the interval length h so that they are rates:
 *   trapezoidal:  (x1 - x0)/h - (f0 + f1)/2                  x = q, u
 *   Hermite-Simpson (separated form; Kelly 2017, SIAM Rev 59:849-904):
 *                 (x1 - x0)/h - (f0 + 4 fm + f1)/6            Simpson
 *                 (xm - (x0 + x1)/2)/h - (f0 - f1)/8          Hermite
 * with f = u for x = q and f = a for x = u. */
#include "collocate_internal.h"
#include "swingopt/collocate.h"
#include "swingopt/dynamics.h"
#include "swingopt/dynamics_cs.h"
#include "swingopt/ligament.h"

#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <coin/IpStdCInterface.h>

#define CS_STEP 1e-30       /* complex step (any tiny value works) */
#define FD_STEP_Q 1e-4      /* Hessian: difference step in the coordinates */
#define FD_STEP_U 1.0       /* ... in the speeds: exact for a quadratic */
#define FD_JAC_STEP 1e-6    /* finite-difference fallback for the Jacobian */
#define FD_STEP_LIG 1e-5    /* second derivative of a ligament from its exact first */

typedef struct colloc_ctx {
    const so_model *m;
    const so_colloc_opts *o;
    int ndof, nf;
    int fi[SO_MAX_DOF];
    int N, P;               /* nodes, points */
    so_colloc_scheme scheme;
    double h;               /* interval length */
    double T;               /* duration */
    double *t, *w;          /* P: times, quadrature weights */
    double *qd, *ud, *ad;   /* P * ndof: the swing at the points */
    double W;
    int nv, ng, nnz_jac, nnz_h;
    int fault;              /* testing: corrupt one Jacobian entry */
    const so_ligaments *lig; /* passive moments at free coordinates, or NULL */
    int lig_slot[SO_LIGAMENT_MAX]; /* free index j of each element */
    so_data *d;
    so_data_cs *dc;
    /* iterate tracking (best point) */
    double *x_iter;         /* last x given to eval_jac_g */
    double *x_best;
    double *gtmp;
    double best_viol, best_obj;
    int have_best, have_iter;
    int iters;
    int interrupted;   /* o->cancel returned non-zero: Ipopt asked to stop */
} colloc_ctx;

/* ---- layout ------------------------------------------------------------ */

static inline int vq(const colloc_ctx *c, int p, int j) { return p * 4 * c->nf + j; }
static inline int vu(const colloc_ctx *c, int p, int j) { return p * 4 * c->nf + c->nf + j; }
static inline int va(const colloc_ctx *c, int p, int j) { return p * 4 * c->nf + 2 * c->nf + j; }
static inline int vt(const colloc_ctx *c, int p, int j) { return p * 4 * c->nf + 3 * c->nf + j; }

/* Full q, u, a at point p from x (free) and the data (prescribed). */
static void point_state(const colloc_ctx *c, const double *x, int p, double *q, double *u,
                        double *a)
{
    const int n = c->ndof;
    memcpy(q, c->qd + (size_t)p * n, sizeof(double) * n);
    memcpy(u, c->ud + (size_t)p * n, sizeof(double) * n);
    memcpy(a, c->ad + (size_t)p * n, sizeof(double) * n);
    for (int j = 0; j < c->nf; j++) {
        q[c->fi[j]] = x[vq(c, p, j)];
        u[c->fi[j]] = x[vu(c, p, j)];
        a[c->fi[j]] = x[va(c, p, j)];
    }
}

/* Passive moments at the free coordinates: lig[j] (N m) and, if not NULL,
 * their exact partials dq[j], du[j] (the elements are single-coordinate, so
 * the partials are diagonal) and d2q[j] (a central difference of the exact
 * first derivative: O(FD_STEP_LIG^2)). */
static void ligament_moments(const colloc_ctx *c, const double *q, const double *u, double *lig,
                             double *dq, double *du, double *d2q)
{
    for (int j = 0; j < c->nf; j++) {
        lig[j] = 0.0;
        if (dq) dq[j] = du[j] = 0.0;
        if (d2q) d2q[j] = 0.0;
    }
    if (!c->lig) return;
    for (int k = 0; k < c->lig->n; k++) {
        const so_ligament *l = &c->lig->lig[k];
        int j = c->lig_slot[k], i = l->dof;
        double a, b;
        lig[j] += so_ligament_torque(l, q[i], u[i], &a, &b);
        if (dq) {
            dq[j] += a;
            du[j] += b;
        }
        if (d2q) {
            double gp, gm;
            so_ligament_torque(l, q[i] + FD_STEP_LIG, u[i], &gp, NULL);
            so_ligament_torque(l, q[i] - FD_STEP_LIG, u[i], &gm, NULL);
            d2q[j] += (gp - gm) / (2 * FD_STEP_LIG);
        }
    }
}

/* ---- objective --------------------------------------------------------- */

static void objective_terms(const colloc_ctx *c, const double *x, double *torque, double *track)
{
    double st = 0.0, sq = 0.0;
    for (int p = 0; p < c->P; p++) {
        for (int j = 0; j < c->nf; j++) {
            double tau = x[vt(c, p, j)];
            double e = x[vq(c, p, j)] - c->qd[(size_t)p * c->ndof + c->fi[j]];
            st += c->w[p] * tau * tau;
            sq += c->w[p] * e * e;
        }
    }
    *torque = st;
    *track = sq;
}

static Bool eval_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr user)
{
    (void)n; (void)new_x;
    colloc_ctx *c = user;
    double st, sq;
    objective_terms(c, x, &st, &sq);
    *obj = st + c->W * sq;
    return isfinite(*obj);
}

static Bool eval_grad_f(Index n, Number *x, Bool new_x, Number *g, UserDataPtr user)
{
    (void)new_x;
    colloc_ctx *c = user;
    memset(g, 0, sizeof(double) * (size_t)n);
    for (int p = 0; p < c->P; p++)
        for (int j = 0; j < c->nf; j++) {
            double e = x[vq(c, p, j)] - c->qd[(size_t)p * c->ndof + c->fi[j]];
            g[vq(c, p, j)] = 2.0 * c->W * c->w[p] * e;
            g[vt(c, p, j)] = 2.0 * c->w[p] * x[vt(c, p, j)];
        }
    return TRUE;
}

/* ---- constraints ------------------------------------------------------- */

static int ndefect_rows(const colloc_ctx *c)
{
    return (c->N - 1) * 2 * c->nf * (c->scheme == SO_COLLOC_HERMITE_SIMPSON ? 2 : 1);
}

static void constraints(colloc_ctx *c, const double *x, double *g)
{
    const int nf = c->nf, n = c->ndof;
    double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF], tau[SO_MAX_DOF];
    int r = 0;
    for (int p = 0; p < c->P; p++) {
        point_state(c, x, p, q, u, a);
        so_inverse(c->m, c->d, q, u, a, tau);
        double lig[SO_MAX_DOF];
        ligament_moments(c, q, u, lig, NULL, NULL, NULL);
        for (int j = 0; j < nf; j++) g[r++] = tau[c->fi[j]] - lig[j] - x[vt(c, p, j)];
    }
    (void)n;
    const double ih = 1.0 / c->h;
    for (int k = 0; k < c->N - 1; k++) {
        if (c->scheme == SO_COLLOC_TRAPEZOIDAL) {
            int p0 = k, p1 = k + 1;
            for (int j = 0; j < nf; j++) {
                g[r++] = (x[vq(c, p1, j)] - x[vq(c, p0, j)]) * ih -
                         0.5 * (x[vu(c, p0, j)] + x[vu(c, p1, j)]);
                g[r++] = (x[vu(c, p1, j)] - x[vu(c, p0, j)]) * ih -
                         0.5 * (x[va(c, p0, j)] + x[va(c, p1, j)]);
            }
        } else {
            int p0 = 2 * k, pm = 2 * k + 1, p1 = 2 * k + 2;
            for (int j = 0; j < nf; j++) {
                double q0 = x[vq(c, p0, j)], qm = x[vq(c, pm, j)], q1 = x[vq(c, p1, j)];
                double u0 = x[vu(c, p0, j)], um = x[vu(c, pm, j)], u1 = x[vu(c, p1, j)];
                double a0 = x[va(c, p0, j)], am = x[va(c, pm, j)], a1 = x[va(c, p1, j)];
                g[r++] = (q1 - q0) * ih - (u0 + 4.0 * um + u1) / 6.0;
                g[r++] = (u1 - u0) * ih - (a0 + 4.0 * am + a1) / 6.0;
                g[r++] = (qm - 0.5 * (q0 + q1)) * ih - (u0 - u1) / 8.0;
                g[r++] = (um - 0.5 * (u0 + u1)) * ih - (a0 - a1) / 8.0;
            }
        }
    }
}

static Bool eval_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr user)
{
    (void)n; (void)new_x; (void)m;
    colloc_ctx *c = user;
    constraints(c, x, g);
    for (int i = 0; i < m; i++)
        if (!isfinite(g[i])) return FALSE;
    return TRUE;
}

/* Jacobian of ID_F at point p with respect to q_F, u_F (nf x nf each,
 * row-major, row = equation) and a_F (= M_FF). */
static void dyn_jacobian(colloc_ctx *c, const double *x, int p, double *Jq, double *Ju, double *Ja)
{
    const int nf = c->nf, n = c->ndof;
    double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF];
    point_state(c, x, p, q, u, a);
    if (c->o->deriv == SO_COLLOC_DERIV_CS) {
        double complex qc[SO_MAX_DOF], uc[SO_MAX_DOF], ac[SO_MAX_DOF], tc[SO_MAX_DOF];
        for (int i = 0; i < n; i++) {
            qc[i] = q[i];
            uc[i] = u[i];
            ac[i] = a[i];
        }
        for (int k = 0; k < nf; k++) {
            int dk = c->fi[k];
            qc[dk] = q[dk] + CS_STEP * I;
            so_inverse_cs(c->m, c->dc, qc, uc, ac, tc);
            qc[dk] = q[dk];
            for (int i = 0; i < nf; i++) Jq[i * nf + k] = cimag(tc[c->fi[i]]) / CS_STEP;
            uc[dk] = u[dk] + CS_STEP * I;
            so_inverse_cs(c->m, c->dc, qc, uc, ac, tc);
            uc[dk] = u[dk];
            for (int i = 0; i < nf; i++) Ju[i * nf + k] = cimag(tc[c->fi[i]]) / CS_STEP;
        }
    } else {
        double tp[SO_MAX_DOF], tm[SO_MAX_DOF];
        for (int k = 0; k < nf; k++) {
            int dk = c->fi[k];
            double s = FD_JAC_STEP * (1.0 + fabs(q[dk]));
            double q0 = q[dk];
            q[dk] = q0 + s;
            so_inverse(c->m, c->d, q, u, a, tp);
            q[dk] = q0 - s;
            so_inverse(c->m, c->d, q, u, a, tm);
            q[dk] = q0;
            for (int i = 0; i < nf; i++) Jq[i * nf + k] = (tp[c->fi[i]] - tm[c->fi[i]]) / (2 * s);
            double u0 = u[dk];
            s = FD_JAC_STEP * (1.0 + fabs(u0));
            u[dk] = u0 + s;
            so_inverse(c->m, c->d, q, u, a, tp);
            u[dk] = u0 - s;
            so_inverse(c->m, c->d, q, u, a, tm);
            u[dk] = u0;
            for (int i = 0; i < nf; i++) Ju[i * nf + k] = (tp[c->fi[i]] - tm[c->fi[i]]) / (2 * s);
        }
    }
    if (c->lig) {
        double lig[SO_MAX_DOF], dq[SO_MAX_DOF], du[SO_MAX_DOF];
        ligament_moments(c, q, u, lig, dq, du, NULL);
        for (int j = 0; j < nf; j++) {
            Jq[j * nf + j] -= dq[j];
            Ju[j * nf + j] -= du[j];
        }
    }
    double M[SO_MAX_DOF * SO_MAX_DOF];
    so_mass_matrix(c->m, c->d, q, M);
    for (int i = 0; i < nf; i++)
        for (int k = 0; k < nf; k++) Ja[i * nf + k] = M[c->fi[i] * n + c->fi[k]];
}

/* Ipopt asks for a sparse matrix twice: first its structure (iRow, jCol),
 * then its values (val), in the same order.  PUT(row, col, v) stores entry
 * e of whichever is asked for; v is not used in the structure pass.  The
 * Jacobian and the Hessian below both fill their entries with it. */
#define PUT(row, col, v)                      \
    do {                                      \
        if (iRow) {                           \
            iRow[e] = (row);                  \
            jCol[e] = (col);                  \
        } else                                \
            val[e] = (v);                     \
        e++;                                  \
    } while (0)

/* Jacobian structure and values in one pass (values NULL: structure). */
static void jacobian(colloc_ctx *c, const double *x, int *iRow, int *jCol, double *val)
{
    const int nf = c->nf;
    int e = 0, r = 0;
    double Jq[SO_MAX_DOF * SO_MAX_DOF], Ju[SO_MAX_DOF * SO_MAX_DOF], Ja[SO_MAX_DOF * SO_MAX_DOF];
    for (int p = 0; p < c->P; p++) {
        if (!iRow) dyn_jacobian(c, x, p, Jq, Ju, Ja);
        for (int i = 0; i < nf; i++, r++) {
            for (int k = 0; k < nf; k++) PUT(r, vq(c, p, k), Jq[i * nf + k]);
            for (int k = 0; k < nf; k++) PUT(r, vu(c, p, k), Ju[i * nf + k]);
            for (int k = 0; k < nf; k++) PUT(r, va(c, p, k), Ja[i * nf + k]);
            PUT(r, vt(c, p, i), -1.0);
        }
    }
    const double ih = 1.0 / c->h;
    for (int k = 0; k < c->N - 1; k++) {
        if (c->scheme == SO_COLLOC_TRAPEZOIDAL) {
            int p0 = k, p1 = k + 1;
            for (int j = 0; j < nf; j++) {
                PUT(r, vq(c, p0, j), -ih);
                PUT(r, vq(c, p1, j), ih);
                PUT(r, vu(c, p0, j), -0.5);
                PUT(r, vu(c, p1, j), -0.5);
                r++;
                PUT(r, vu(c, p0, j), -ih);
                PUT(r, vu(c, p1, j), ih);
                PUT(r, va(c, p0, j), -0.5);
                PUT(r, va(c, p1, j), -0.5);
                r++;
            }
        } else {
            int p0 = 2 * k, pm = 2 * k + 1, p1 = 2 * k + 2;
            for (int j = 0; j < nf; j++) {
                /* Simpson, q */
                PUT(r, vq(c, p0, j), -ih);
                PUT(r, vq(c, p1, j), ih);
                PUT(r, vu(c, p0, j), -1.0 / 6.0);
                PUT(r, vu(c, pm, j), -4.0 / 6.0);
                PUT(r, vu(c, p1, j), -1.0 / 6.0);
                r++;
                /* Simpson, u */
                PUT(r, vu(c, p0, j), -ih);
                PUT(r, vu(c, p1, j), ih);
                PUT(r, va(c, p0, j), -1.0 / 6.0);
                PUT(r, va(c, pm, j), -4.0 / 6.0);
                PUT(r, va(c, p1, j), -1.0 / 6.0);
                r++;
                /* Hermite, q */
                PUT(r, vq(c, p0, j), -0.5 * ih);
                PUT(r, vq(c, pm, j), ih);
                PUT(r, vq(c, p1, j), -0.5 * ih);
                PUT(r, vu(c, p0, j), -1.0 / 8.0);
                PUT(r, vu(c, p1, j), 1.0 / 8.0);
                r++;
                /* Hermite, u */
                PUT(r, vu(c, p0, j), -0.5 * ih);
                PUT(r, vu(c, pm, j), ih);
                PUT(r, vu(c, p1, j), -0.5 * ih);
                PUT(r, va(c, p0, j), -1.0 / 8.0);
                PUT(r, va(c, p1, j), 1.0 / 8.0);
                r++;
            }
        }
    }
    if (val && c->fault == 1) val[0] *= 1.01; /* testing: a wrong derivative */
}

static int count_jacobian(const colloc_ctx *c)
{
    int nf = c->nf;
    int per_point = nf * (3 * nf + 1);
    int per_interval = c->scheme == SO_COLLOC_TRAPEZOIDAL ? nf * 8 : nf * 20;
    return c->P * per_point + (c->N - 1) * per_interval;
}

static Bool eval_jac_g(Index n, Number *x, Bool new_x, Index m, Index nele, Index *iRow,
                       Index *jCol, Number *val, UserDataPtr user)
{
    (void)new_x; (void)m; (void)nele;
    colloc_ctx *c = user;
    if (!val) {
        jacobian(c, NULL, iRow, jCol, NULL);
        return TRUE;
    }
    jacobian(c, x, NULL, NULL, val);
    memcpy(c->x_iter, x, sizeof(double) * (size_t)n);
    c->have_iter = 1;
    for (int i = 0; i < nele; i++)
        if (!isfinite(val[i])) return FALSE;
    return TRUE;
}

/* ---- Hessian of the Lagrangian ----------------------------------------- */

/* phi = sum_i lam_i ID_{F_i}.  Directional derivative of phi along free
 * coordinate k of q (kind 0) or u (kind 1), at the full state q, u, a. */
static double dphi(colloc_ctx *c, const double *lam, const double *q, const double *u,
                   const double *a, int kind, int k)
{
    const int n = c->ndof, nf = c->nf, dk = c->fi[k];
    if (c->o->deriv == SO_COLLOC_DERIV_CS) {
        double complex qc[SO_MAX_DOF], uc[SO_MAX_DOF], ac[SO_MAX_DOF], tc[SO_MAX_DOF];
        for (int i = 0; i < n; i++) {
            qc[i] = q[i];
            uc[i] = u[i];
            ac[i] = a[i];
        }
        if (kind == 0) qc[dk] += CS_STEP * I;
        else uc[dk] += CS_STEP * I;
        so_inverse_cs(c->m, c->dc, qc, uc, ac, tc);
        double s = 0.0;
        for (int i = 0; i < nf; i++) s += lam[i] * cimag(tc[c->fi[i]]);
        return s / CS_STEP;
    }
    double qq[SO_MAX_DOF], uu[SO_MAX_DOF], tp[SO_MAX_DOF], tm[SO_MAX_DOF];
    memcpy(qq, q, sizeof(double) * n);
    memcpy(uu, u, sizeof(double) * n);
    double *v = kind == 0 ? qq : uu;
    double x0 = v[dk], s = 1e-5 * (1.0 + fabs(x0));
    v[dk] = x0 + s;
    so_inverse(c->m, c->d, qq, uu, a, tp);
    v[dk] = x0 - s;
    so_inverse(c->m, c->d, qq, uu, a, tm);
    double r = 0.0;
    for (int i = 0; i < nf; i++) r += lam[i] * (tp[c->fi[i]] - tm[c->fi[i]]);
    return r / (2 * s);
}

/* Second derivative of phi: d/d(kind_j, j) of dphi(kind_k, k), by a
 * central difference of the first derivative.  In the speeds the
 * difference is exact (dphi is at most quadratic in u); in q it is
 * O(FD_STEP_Q^2). */
static double d2phi(colloc_ctx *c, const double *lam, const double *q, const double *u,
                    const double *a, int kind_j, int j, int kind_k, int k)
{
    const int n = c->ndof, dj = c->fi[j];
    double qq[SO_MAX_DOF], uu[SO_MAX_DOF];
    memcpy(qq, q, sizeof(double) * n);
    memcpy(uu, u, sizeof(double) * n);
    double *v = kind_j == 0 ? qq : uu;
    double s = kind_j == 0 ? FD_STEP_Q : FD_STEP_U;
    double x0 = v[dj];
    v[dj] = x0 + s;
    double fp = dphi(c, lam, qq, uu, a, kind_k, k);
    v[dj] = x0 - s;
    double fm = dphi(c, lam, qq, uu, a, kind_k, k);
    return (fp - fm) / (2 * s);
}

static void hessian(colloc_ctx *c, const double *x, double sigma, const double *lambda,
                    int *iRow, int *jCol, double *val)
{
    const int nf = c->nf, n = c->ndof;
    int e = 0;
    for (int p = 0; p < c->P; p++) {
        double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF];
        const double *lam = lambda ? lambda + p * nf : NULL;
        double dMq[SO_MAX_DOF * SO_MAX_DOF]; /* d (M^T lam)_i / d q_k */
        double ligq2[SO_MAX_DOF] = {0};      /* d2 lig_j / d q_j^2 */
        if (!iRow) {
            point_state(c, x, p, q, u, a);
            if (c->lig) {
                double lig[SO_MAX_DOF];
                ligament_moments(c, q, u, lig, NULL, NULL, ligq2);
            }
            for (int k = 0; k < nf; k++) {
                if (c->o->deriv == SO_COLLOC_DERIV_CS) {
                    double complex qc[SO_MAX_DOF], Mc[SO_MAX_DOF * SO_MAX_DOF];
                    for (int i = 0; i < n; i++) qc[i] = q[i];
                    qc[c->fi[k]] += CS_STEP * I;
                    so_mass_matrix_cs(c->m, c->dc, qc, Mc);
                    for (int i = 0; i < nf; i++) {
                        double s = 0.0;
                        for (int l = 0; l < nf; l++) s += lam[l] * cimag(Mc[c->fi[l] * n + c->fi[i]]);
                        dMq[i * nf + k] = s / CS_STEP;
                    }
                } else {
                    double Mp[SO_MAX_DOF * SO_MAX_DOF], Mm[SO_MAX_DOF * SO_MAX_DOF];
                    double qq[SO_MAX_DOF];
                    memcpy(qq, q, sizeof(double) * n);
                    double x0 = qq[c->fi[k]], s = 1e-6 * (1.0 + fabs(x0));
                    qq[c->fi[k]] = x0 + s;
                    so_mass_matrix(c->m, c->d, qq, Mp);
                    qq[c->fi[k]] = x0 - s;
                    so_mass_matrix(c->m, c->d, qq, Mm);
                    for (int i = 0; i < nf; i++) {
                        double r = 0.0;
                        for (int l = 0; l < nf; l++)
                            r += lam[l] * (Mp[c->fi[l] * n + c->fi[i]] - Mm[c->fi[l] * n + c->fi[i]]);
                        dMq[i * nf + k] = r / (2 * s);
                    }
                }
            }
        }
        /* qq block (lower triangle), objective W term on the diagonal */
        for (int i = 0; i < nf; i++)
            for (int j = 0; j <= i; j++) {
                double v = 0.0;
                if (!iRow) {
                    v = d2phi(c, lam, q, u, a, 0, i, 0, j);
                    if (i == j) v += sigma * 2.0 * c->W * c->w[p] - lam[i] * ligq2[i];
                }
                PUT(vq(c, p, i), vq(c, p, j), v);
            }
        /* uq block: d/du_i of d phi/dq_j (difference in u: exact) */
        for (int i = 0; i < nf; i++)
            for (int j = 0; j < nf; j++)
                PUT(vu(c, p, i), vq(c, p, j), iRow ? 0.0 : d2phi(c, lam, q, u, a, 1, i, 0, j));
        /* uu block */
        for (int i = 0; i < nf; i++)
            for (int j = 0; j <= i; j++)
                PUT(vu(c, p, i), vu(c, p, j), iRow ? 0.0 : d2phi(c, lam, q, u, a, 1, i, 1, j));
        /* aq block: d/dq_j (M_FF^T lam)_i */
        for (int i = 0; i < nf; i++)
            for (int j = 0; j < nf; j++) PUT(va(c, p, i), vq(c, p, j), iRow ? 0.0 : dMq[i * nf + j]);
        /* tau diagonal: objective */
        for (int i = 0; i < nf; i++) PUT(vt(c, p, i), vt(c, p, i), sigma * 2.0 * c->w[p]);
    }
}

static int count_hessian(const colloc_ctx *c)
{
    int nf = c->nf;
    return c->P * (nf * (nf + 1) + 2 * nf * nf + nf);
}

static Bool eval_h(Index n, Number *x, Bool new_x, Number obj_factor, Index m, Number *lambda,
                   Bool new_lambda, Index nele, Index *iRow, Index *jCol, Number *val,
                   UserDataPtr user)
{
    (void)n; (void)new_x; (void)m; (void)new_lambda;
    colloc_ctx *c = user;
    if (!val) {
        hessian(c, NULL, 0.0, NULL, iRow, jCol, NULL);
        return TRUE;
    }
    hessian(c, x, obj_factor, lambda, NULL, NULL, val);
    if (c->fault == 2) val[0] = 1.01 * val[0] + 1e-2; /* testing: a wrong second derivative */
    for (int i = 0; i < nele; i++)
        if (!isfinite(val[i])) return FALSE;
    return TRUE;
}

/* ---- iterate tracking -------------------------------------------------- */

static double max_abs(const double *g, int n)
{
    double v = 0.0;
    for (int i = 0; i < n; i++)
        if (fabs(g[i]) > v || !isfinite(g[i])) v = isfinite(g[i]) ? fabs(g[i]) : INFINITY;
    return v;
}

/* Feasible (violation below feas_tol) beats infeasible; among feasible
 * points the lower objective wins, among infeasible the lower violation. */
static int better(double viol, double obj, double bviol, double bobj, double feas_tol)
{
    int f = viol <= feas_tol, bf = bviol <= feas_tol;
    if (f != bf) return f;
    if (f) return obj < bobj;
    return viol < bviol;
}

static Bool intermediate(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du,
                         Number mu, Number d_norm, Number reg, Number alpha_du, Number alpha_pr,
                         Index ls, UserDataPtr user)
{
    (void)alg_mod; (void)obj; (void)inf_pr; (void)inf_du; (void)mu; (void)d_norm; (void)reg;
    (void)alpha_du; (void)alpha_pr; (void)ls;
    colloc_ctx *c = user;
    c->iters = iter;
    if (c->o->cancel && c->o->cancel(c->o->cancel_user)) c->interrupted = 1;
    if (c->have_iter) {
        constraints(c, c->x_iter, c->gtmp);
        double viol = max_abs(c->gtmp, c->ng);
        double st, sq;
        objective_terms(c, c->x_iter, &st, &sq);
        double f = st + c->W * sq;
        if (!c->have_best || better(viol, f, c->best_viol, c->best_obj, c->o->constr_tol)) {
            memcpy(c->x_best, c->x_iter, sizeof(double) * (size_t)c->nv);
            c->best_viol = viol;
            c->best_obj = f;
            c->have_best = 1;
        }
    }
    return c->interrupted ? FALSE : TRUE; /* FALSE: Ipopt stops (User_Requested_Stop) */
}

/* ---- public ------------------------------------------------------------ */

/* Ipopt 3.11 with the sequential MUMPS is not reentrant (MUMPS keeps
 * Fortran module state, its dummy MPI layer is global), so the Ipopt calls
 * of every so_collocate call -- CreateIpoptProblem through
 * FreeIpoptProblem, the solve with its callbacks included -- are
 * serialised process-wide by this lock, and nothing else is: the set-up
 * (mesh, guess, bounds) and the extraction of the result (trajectory,
 * statistics) of concurrent calls run in parallel. */
static pthread_mutex_t ipopt_mutex = PTHREAD_MUTEX_INITIALIZER;

void so_colloc_defaults(so_colloc_opts *o)
{
    memset(o, 0, sizeof *o);
    o->nodes = 101;
    o->scheme = SO_COLLOC_HERMITE_SIMPSON;
    o->track_weight = 1e6;
    o->torque_bound = 0.0;
    o->fix_initial = 0;
    o->deriv = SO_COLLOC_DERIV_CS;
    o->hessian = SO_COLLOC_HESS_EXACT;
    o->tol = 1e-8;
    o->constr_tol = 1e-8;
    o->max_iter = 500;
    o->max_cpu_seconds = 0.0;
    o->print_level = 0;
    o->derivative_test = 0;
    o->derivative_only = 0;
    o->derivative_tol = 1e-4;
    o->mumps_ordering = SO_COLLOC_ORDER_DEFAULT;
    o->ipopt_options[0] = '\0';
}

int so_colloc_ordering_used(const so_colloc_opts *o)
{
    if (o->mumps_ordering != SO_COLLOC_ORDER_DEFAULT) return o->mumps_ordering;
    /* Approximate minimum degree at every size, by measurement
     * (bench/bench_mumps.c; bench/README.md, "MUMPS ordering"): against
     * MUMPS's own choice (auto) it took 0.70-1.04 of the CPU time from
     * N = 201 to 6401 (median 0.83), and no other ordering was faster by
     * more than the machine's noise at more than one size.  The ordering
     * changes only rounding: the objective agrees to 1e-12.  Measured for
     * the exact (Newton) Hessian, the default; the limited-memory Hessian
     * keeps MUMPS's own choice: its long quasi-Newton runs are sensitive
     * to rounding, and with AMD the N = 21 case of test_colloc_deriv.c
     * ends in Restoration_Failed one iteration before the tolerance that
     * auto (and metis) reach. */
    return o->hessian == SO_COLLOC_HESS_LBFGS ? SO_COLLOC_ORDER_AUTO : SO_COLLOC_ORDER_AMD;
}

const char *so_colloc_scheme_name(so_colloc_scheme s)
{
    return s == SO_COLLOC_TRAPEZOIDAL ? "trapezoidal" : "hermite-simpson";
}

int so_colloc_scheme_parse(const char *name, so_colloc_scheme *s)
{
    if (!strcmp(name, "trapezoidal") || !strcmp(name, "trap")) *s = SO_COLLOC_TRAPEZOIDAL;
    else if (!strcmp(name, "hermite-simpson") || !strcmp(name, "hs")) *s = SO_COLLOC_HERMITE_SIMPSON;
    else return SO_EINPUT;
    return SO_OK;
}

void so_colloc_result_free(so_colloc_result *r)
{
    if (!r) return;
    so_traj_free(&r->traj);
    free(r->q_data);
    free(r->tau_id);
    r->q_data = r->tau_id = NULL;
}

static const char *ipopt_status_name(int s)
{
    switch (s) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Unrecoverable_Exception: return "Unrecoverable_Exception";
    case NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Insufficient_Memory: return "Insufficient_Memory";
    case Internal_Error: return "Internal_Error";
    default: return "unknown Ipopt status";
    }
}

/* Count the entries the derivative checker flagged in Ipopt's output file:
 * it marks each with a '*' in the first column and ends with
 * "Derivative checker detected N error(s)." or "No errors detected by
 * derivative checker." */
static int parse_derivative_check(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[4096];
    int stars = 0, reported = -1, seen = 0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '*' && strstr(line, "[")) stars++;
        int k;
        if (sscanf(line, " Derivative checker detected %d error", &k) == 1) {
            reported = (reported < 0 ? 0 : reported) + k;
            seen = 1;
        }
        if (strstr(line, "No errors detected by derivative checker")) {
            if (reported < 0) reported = 0;
            seen = 1;
        }
    }
    fclose(fp);
    if (!seen) return -1;
    return stars > reported ? stars : reported;
}

static int check_opts(const so_model *m, const so_traj *sw, const so_colloc_opts *o, so_error *err)
{
    if (!sw || sw->n < 2 || sw->ndof != m->ndof)
        return so_error_set(err, SO_EINPUT, "the swing does not fit the model (%d coordinates, model %d)",
                            sw ? sw->ndof : 0, m->ndof);
    if (!(sw->t[sw->n - 1] > sw->t[0]))
        return so_error_set(err, SO_EINPUT, "the swing has no duration");
    if (o->nodes < 3 || o->nodes > 100000)
        return so_error_set(err, SO_EINPUT, "nodes: %d (need 3..100000)", o->nodes);
    if (o->scheme != SO_COLLOC_TRAPEZOIDAL && o->scheme != SO_COLLOC_HERMITE_SIMPSON)
        return so_error_set(err, SO_EINPUT, "scheme: unknown (%d)", (int)o->scheme);
    if (!(o->track_weight >= 0) || !isfinite(o->track_weight))
        return so_error_set(err, SO_EINPUT, "track weight: %g (need a finite W >= 0)", o->track_weight);
    if (!isfinite(o->torque_bound))
        return so_error_set(err, SO_EINPUT, "torque bound: not finite");
    if (!(o->tol > 0) || !(o->constr_tol > 0) || (o->derivative_test && !(o->derivative_tol > 0)))
        return so_error_set(err, SO_EINPUT, "tolerances must be positive");
    if (o->max_iter < 0)
        return so_error_set(err, SO_EINPUT, "max_iter: %d (need >= 0)", o->max_iter);
    if (o->deriv != SO_COLLOC_DERIV_CS && o->deriv != SO_COLLOC_DERIV_FD)
        return so_error_set(err, SO_EINPUT, "derivatives: unknown method");
    if (o->hessian != SO_COLLOC_HESS_EXACT && o->hessian != SO_COLLOC_HESS_LBFGS)
        return so_error_set(err, SO_EINPUT, "hessian: unknown method");
    if (o->derivative_test < 0 || o->derivative_test > 2)
        return so_error_set(err, SO_EINPUT, "derivative_test: %d (0, 1 or 2)", o->derivative_test);
    return SO_OK;
}

/* The NLP's vectors: x and its bounds, g and its bounds. */
typedef struct nlp_vecs {
    double *x, *xl, *xu;         /* nv */
    double *gl, *gu, *g;         /* ng */
} nlp_vecs;

/* Problem set-up, part 1: the free coordinates (default hip and knee) and
 * the ligament elements at them. */
static int setup_free(const so_model *m, const so_colloc_opts *o, colloc_ctx *c, int *freemask,
                      so_error *err)
{
    const int n = m->ndof;
    int rc;
    int any = 0;
    for (int i = 0; i < n; i++) any |= o->free[i] != 0;
    if (any) {
        for (int i = 0; i < n; i++) freemask[i] = o->free[i] != 0;
    } else {
        int h = so_model_dof(m, "hip_angle"), k = so_model_dof(m, "knee_angle");
        if (h < 0 || k < 0)
            return so_error_set(err, SO_EINPUT,
                                "the model has no hip_angle/knee_angle: say which coordinates are free");
        freemask[h] = freemask[k] = 1;
    }
    for (int i = 0; i < n; i++)
        if (freemask[i]) c->fi[c->nf++] = i;
    if (o->ligaments && o->ligaments->n > 0) {
        if (o->ligaments->n > SO_LIGAMENT_MAX)
            return so_error_set(err, SO_EINPUT, "at most %d ligament elements", SO_LIGAMENT_MAX);
        c->lig = o->ligaments;
        for (int k = 0; k < c->lig->n; k++) {
            const so_ligament *l = &c->lig->lig[k];
            if ((rc = so_ligament_check(m, l, err))) return rc;
            c->lig_slot[k] = -1;
            for (int j = 0; j < c->nf; j++)
                if (c->fi[j] == l->dof) c->lig_slot[k] = j;
            if (c->lig_slot[k] < 0)
                return so_error_set(err, SO_EINPUT,
                                    "ligament at %s: that coordinate is prescribed, not free",
                                    m->dof_name[l->dof]);
        }
    }
    return SO_OK;
}

/* Problem set-up, part 2: sizes, the result's header, and every array
 * (freed by free_work and so_colloc_result_free, also after a failure). */
static int setup_problem(const so_model *m, const so_traj *sw, const so_colloc_opts *o, colloc_ctx *c,
                         const int *freemask, so_colloc_result *res, nlp_vecs *v, so_error *err)
{
    const int n = m->ndof;
    c->N = o->nodes;
    c->P = c->scheme == SO_COLLOC_HERMITE_SIMPSON ? 2 * c->N - 1 : c->N;
    c->T = sw->t[sw->n - 1] - sw->t[0];
    c->h = c->T / (c->N - 1);
    c->nv = 4 * c->nf * c->P;
    c->ng = c->nf * c->P + ndefect_rows(c);
    c->nnz_jac = count_jacobian(c);
    c->nnz_h = o->hessian == SO_COLLOC_HESS_EXACT ? count_hessian(c) : 0;

    res->scheme = c->scheme;
    res->nodes = c->N;
    for (int i = 0; i < n; i++) res->free[i] = freemask[i];
    if (c->lig) res->ligaments = *c->lig;
    res->ligaments.ndof = n;

    const size_t PN = (size_t)c->P * n;
    c->t = calloc((size_t)c->P, sizeof(double));
    c->w = calloc((size_t)c->P, sizeof(double));
    c->qd = calloc(PN, sizeof(double));
    c->ud = calloc(PN, sizeof(double));
    c->ad = calloc(PN, sizeof(double));
    c->x_iter = calloc((size_t)c->nv, sizeof(double));
    c->x_best = calloc((size_t)c->nv, sizeof(double));
    c->gtmp = calloc((size_t)c->ng, sizeof(double));
    v->x = calloc((size_t)c->nv, sizeof(double));
    v->xl = calloc((size_t)c->nv, sizeof(double));
    v->xu = calloc((size_t)c->nv, sizeof(double));
    v->gl = calloc((size_t)c->ng, sizeof(double));
    v->gu = calloc((size_t)c->ng, sizeof(double));
    v->g = calloc((size_t)c->ng, sizeof(double));
    c->d = so_data_create(m);
    c->dc = so_data_cs_create(m);
    int traj_rc = so_traj_alloc(&res->traj, c->P, n, 1);
    so_traj_label(&res->traj, m);
    snprintf(res->traj.source, sizeof res->traj.source, "collocation");
    res->q_data = calloc(PN, sizeof(double));
    res->tau_id = calloc(PN, sizeof(double));
    if (!c->t || !c->w || !c->qd || !c->ud || !c->ad || !c->x_iter || !c->x_best || !c->gtmp || !v->x || !v->xl ||
        !v->xu || !v->gl || !v->gu || !v->g || !c->d || !c->dc || traj_rc || !res->q_data || !res->tau_id) {
        return so_error_set(err, SO_EENV, "out of memory (%d collocation points)", c->P);
    }

    return SO_OK;
}

/* The mesh, the quadrature weights (trapezoidal or Simpson) and the data at
 * the points. */
static void build_mesh(colloc_ctx *c, const so_traj *sw)
{
    const int n = c->ndof;
    double t0 = sw->t[0], t1 = sw->t[sw->n - 1];
    for (int p = 0; p < c->P; p++) {
        double frac = (double)p / (c->P - 1);
        c->t[p] = p == c->P - 1 ? t1 : t0 + frac * c->T;
        so_swing_eval(sw, c->t[p], c->qd + (size_t)p * n, c->ud + (size_t)p * n, c->ad + (size_t)p * n);
    }
    if (c->scheme == SO_COLLOC_TRAPEZOIDAL) {
        for (int k = 0; k < c->N - 1; k++) {
            c->w[k] += 0.5 * c->h;
            c->w[k + 1] += 0.5 * c->h;
        }
    } else {
        for (int k = 0; k < c->N - 1; k++) {
            c->w[2 * k] += c->h / 6.0;
            c->w[2 * k + 1] += 4.0 * c->h / 6.0;
            c->w[2 * k + 2] += c->h / 6.0;
        }
    }

}

/* The initial guess (the data and its inverse dynamics, the actuator
 * torque the data needs: also res->tau_id) and the bounds. */
static void initial_guess(const so_model *m, const so_colloc_opts *o, colloc_ctx *c, so_colloc_result *res,
                          nlp_vecs *v)
{
    const int n = m->ndof;
    const double big = 1e20;
    const double tb = o->torque_bound > 0 ? o->torque_bound : big;
    for (int p = 0; p < c->P; p++) {
        double tau[SO_MAX_DOF];
        so_inverse(m, c->d, c->qd + (size_t)p * n, c->ud + (size_t)p * n, c->ad + (size_t)p * n, tau);
        {
            /* the actuator torque the data needs on top of any ligament */
            double lig[SO_MAX_DOF];
            ligament_moments(c, c->qd + (size_t)p * n, c->ud + (size_t)p * n, lig, NULL, NULL, NULL);
            for (int j = 0; j < c->nf; j++) tau[c->fi[j]] -= lig[j];
        }
        memcpy(res->tau_id + (size_t)p * n, tau, sizeof(double) * n);
        for (int j = 0; j < c->nf; j++) {
            int dj = c->fi[j];
            v->x[vq(c, p, j)] = c->qd[(size_t)p * n + dj];
            v->x[vu(c, p, j)] = c->ud[(size_t)p * n + dj];
            v->x[va(c, p, j)] = c->ad[(size_t)p * n + dj];
            double tg = tau[dj];
            if (tg > tb) tg = tb;
            if (tg < -tb) tg = -tb;
            v->x[vt(c, p, j)] = tg;
            v->xl[vq(c, p, j)] = v->xl[vu(c, p, j)] = v->xl[va(c, p, j)] = -big;
            v->xu[vq(c, p, j)] = v->xu[vu(c, p, j)] = v->xu[va(c, p, j)] = big;
            v->xl[vt(c, p, j)] = -tb;
            v->xu[vt(c, p, j)] = tb;
            if ((p == 0 && o->fix_initial) || (p == c->P - 1 && o->fix_final)) {
                v->xl[vq(c, p, j)] = v->xu[vq(c, p, j)] = v->x[vq(c, p, j)];
                v->xl[vu(c, p, j)] = v->xu[vu(c, p, j)] = v->x[vu(c, p, j)];
            }
        }
    }
    /* all constraints are equalities (gl = gu = 0) */
}

/* The Ipopt solve: problem, options (scaling, derivative checker), the
 * iterations, the checker's verdict.  Everything from CreateIpoptProblem to
 * FreeIpoptProblem holds ipopt_mutex (see there); nothing else does. */
static int solve_nlp(const so_colloc_opts *o, colloc_ctx *c, so_colloc_result *res, nlp_vecs *v,
                     enum ApplicationReturnStatus *stp, so_error *err)
{
    const int n = c->ndof;
    int rc = SO_OK;
    char logpath[64] = "";
    IpoptProblem nlp = NULL;
    int locked = 0;
    /* what the named options file sets, as Ipopt will read it (read again
     * here: the file is what this solve uses, whatever it held when the
     * option was set) */
    if (o->ipopt_options[0] && (rc = so_colloc_read_ipopt_options(o->ipopt_options, res->file_option,
                                                                  SO_COLLOC_MAX_FILE_OPTIONS, &res->n_file_options,
                                                                  err)))
        return rc;
    pthread_mutex_lock(&ipopt_mutex);
    locked = 1;
    nlp = CreateIpoptProblem(c->nv, v->xl, v->xu, c->ng, v->gl, v->gu, c->nnz_jac, c->nnz_h, 0, eval_f, eval_g,
                             eval_grad_f, eval_jac_g, eval_h);
    if (!nlp) {
        rc = so_error_set(err, SO_ENUMERIC, "Ipopt rejected the problem definition");
        goto out;
    }
    AddIpoptIntOption(nlp, "print_level", o->print_level);
    AddIpoptStrOption(nlp, "sb", "yes");
    /* No options file unless the user names one: Ipopt would otherwise
     * read ./ipopt.opt from whatever the working directory is.  A named
     * file is read by Ipopt after these options, so its settings win. */
    char optfile[sizeof o->ipopt_options];
    snprintf(optfile, sizeof optfile, "%s", o->ipopt_options);
    AddIpoptStrOption(nlp, "option_file_name", optfile);
    res->mumps_ordering = so_colloc_ordering_used(o);
    AddIpoptIntOption(nlp, "mumps_pivot_order", res->mumps_ordering);
    AddIpoptNumOption(nlp, "tol", o->tol);
    AddIpoptNumOption(nlp, "constr_viol_tol", o->constr_tol);
    AddIpoptIntOption(nlp, "max_iter", o->derivative_only ? 0 : o->max_iter);
    AddIpoptStrOption(nlp, "mu_strategy", "adaptive");
    AddIpoptNumOption(nlp, "nlp_upper_bound_inf", 1e19);
    AddIpoptNumOption(nlp, "nlp_lower_bound_inf", -1e19);
    if (o->max_cpu_seconds > 0) AddIpoptNumOption(nlp, "max_cpu_time", o->max_cpu_seconds);
    if (o->hessian == SO_COLLOC_HESS_LBFGS) {
        AddIpoptStrOption(nlp, "hessian_approximation", "limited-memory");
        /* the default history of 6 pairs stalls on this problem */
        AddIpoptIntOption(nlp, "limited_memory_max_history", 30);
    }
    if (o->hessian == SO_COLLOC_HESS_LBFGS) {
        /* Variable scaling from the data: each unknown divided by the
         * largest magnitude of its kind and coordinate in the data (or the
         * inverse-dynamics torque), with a floor.  Without it the
         * quasi-Newton Hessian needs many times more iterations (the
         * unknowns span 1 rad .. 100 rad/s^2).  Not used with the Newton
         * Hessian: there it changes nothing at moderate W and at W ~ 1e10
         * it lifts the scaled dual infeasibility's rounding floor above
         * tol (the torque gradients are multiplied by ~100). */
        double *xs = malloc(sizeof(double) * (size_t)c->nv);
        if (!xs) {
            rc = so_error_set(err, SO_EENV, "out of memory");
            goto out;
        }
        static const double floor_[4] = {0.1, 1.0, 1.0, 1.0};
        for (int j = 0; j < c->nf; j++) {
            double mx[4] = {0, 0, 0, 0};
            for (int p = 0; p < c->P; p++) {
                size_t k = (size_t)p * n + c->fi[j];
                mx[0] = fmax(mx[0], fabs(c->qd[k]));
                mx[1] = fmax(mx[1], fabs(c->ud[k]));
                mx[2] = fmax(mx[2], fabs(c->ad[k]));
                mx[3] = fmax(mx[3], fabs(res->tau_id[k]));
            }
            for (int p = 0; p < c->P; p++) {
                xs[vq(c, p, j)] = 1.0 / fmax(floor_[0], mx[0]);
                xs[vu(c, p, j)] = 1.0 / fmax(floor_[1], mx[1]);
                xs[va(c, p, j)] = 1.0 / fmax(floor_[2], mx[2]);
                xs[vt(c, p, j)] = 1.0 / fmax(floor_[3], mx[3]);
            }
        }
        /* user scaling of x; Ipopt's gradient-based scaling of f and g
         * is replaced by none: the defect rows are already rates */
        SetIpoptProblemScaling(nlp, 1.0, xs, NULL);
        AddIpoptStrOption(nlp, "nlp_scaling_method", "user-scaling");
        free(xs);
    }
    if (o->derivative_test) {
        AddIpoptStrOption(nlp, "derivative_test", o->derivative_test == 2 ? "second-order" : "first-order");
        AddIpoptNumOption(nlp, "derivative_test_tol", o->derivative_tol);
        AddIpoptStrOption(nlp, "derivative_test_print_all", "no");
        /* check near the data rather than at Ipopt's default random point
         * up to 10 away: there the objective is so large that the
         * checker's own forward differences lose digits to rounding */
        AddIpoptNumOption(nlp, "point_perturbation_radius", 0.1);
        snprintf(logpath, sizeof logpath, "/tmp/swingopt-ipopt-%ld-XXXXXX", (long)getpid());
        int fd = mkstemp(logpath);
        if (fd < 0) {
            rc = so_error_set(err, SO_ENUMERIC, "cannot create a temporary file for Ipopt's output");
            logpath[0] = '\0';
            goto out;
        }
        close(fd);
        AddIpoptStrOption(nlp, "output_file", logpath);
        AddIpoptIntOption(nlp, "file_print_level", 5);
    }
    SetIntermediateCallback(nlp, intermediate);

    double obj = 0.0;
    enum ApplicationReturnStatus st = IpoptSolve(nlp, v->x, v->g, &obj, NULL, NULL, NULL, c);
    if (st == Invalid_Option && o->ipopt_options[0]) {
        rc = so_error_set(err, SO_EINPUT,
                          "%s: Ipopt rejected an option of this file (an unknown name or an invalid "
                          "value: Ipopt's message above)",
                          o->ipopt_options);
        goto out;
    }
    res->ipopt_status = (int)st;
    snprintf(res->ipopt_message, sizeof res->ipopt_message, "%s", ipopt_status_name(st));
    res->iterations = c->iters;
    FreeIpoptProblem(nlp);
    nlp = NULL;
    pthread_mutex_unlock(&ipopt_mutex);
    locked = 0;
    if (o->derivative_test) res->derivative_errors = parse_derivative_check(logpath);

    *stp = st;
out:
    if (nlp) FreeIpoptProblem(nlp);
    if (locked) pthread_mutex_unlock(&ipopt_mutex);
    if (logpath[0]) unlink(logpath);
    return rc;
}

/* Per-coordinate statistics of the point kept, with the scheme's
 * quadrature. */
static void point_statistics(const so_model *m, const colloc_ctx *c, so_colloc_result *res)
{
    const int n = m->ndof;
    for (int i = 0; i < n; i++) {
        double se = 0, mx = 0, pk = 0, s2 = 0, id2 = 0, dmx = 0;
        for (int p = 0; p < c->P; p++) {
            size_t k = (size_t)p * n + i;
            double e = res->traj.q[k] - res->q_data[k];
            se += c->w[p] * e * e;
            if (fabs(e) > mx) mx = fabs(e);
            if (fabs(res->traj.tau[k]) > pk) pk = fabs(res->traj.tau[k]);
            s2 += c->w[p] * res->traj.tau[k] * res->traj.tau[k];
            id2 += c->w[p] * res->tau_id[k] * res->tau_id[k];
            double dd = fabs(res->traj.tau[k] - res->tau_id[k]);
            if (dd > dmx) dmx = dd;
        }
        double deg = m->dof_kind[i] == SO_AXIS_ROT ? 180.0 / M_PI : 1.0;
        res->rms_error_deg[i] = sqrt(se / c->T) * deg;
        res->max_error_deg[i] = mx * deg;
        res->peak_torque[i] = pk;
        res->torque_rms[i] = sqrt(s2 / c->T);
        res->id_rms[i] = sqrt(id2 / c->T);
        res->id_max_diff[i] = dmx;
    }
}

/* The outcome of the solve, the point kept (solution or best iterate) as
 * the result's trajectory and torques, its statistics, and the message
 * when it did not converge. */
static int extract(const so_model *m, const so_colloc_opts *o, colloc_ctx *c, so_colloc_result *res,
                   nlp_vecs *v, enum ApplicationReturnStatus st, so_error *err)
{
    const int n = m->ndof;
    int rc;
    /* converged only on Ipopt's success; "acceptable level" and every
     * early stop count as failures.  Then the best iterate seen (the
     * intermediate callback tracked them) is kept, labelled. */
    int success = st == Solve_Succeeded;
    if (o->derivative_only) success = res->derivative_errors >= 0;
    res->converged = st == Solve_Succeeded;
    res->interrupted = c->interrupted && !res->converged;
    res->point = "solution";
    if (o->derivative_only) {
        res->point = "initial guess (derivative check only)";
    } else if (!res->converged) {
        res->point = "final iterate (not converged)";
        if (c->have_best) {
            constraints(c, v->x, v->g);
            double viol = max_abs(v->g, c->ng);
            double st2, sq2;
            objective_terms(c, v->x, &st2, &sq2);
            double f = st2 + c->W * sq2;
            if (!isfinite(f) || better(c->best_viol, c->best_obj, viol, f, o->constr_tol))
                memcpy(v->x, c->x_best, sizeof(double) * (size_t)c->nv);
            res->point = res->interrupted ? "best iterate (interrupted)" : "best iterate (not converged)";
        }
    }
    res->status = success ? SO_OK : res->interrupted ? SO_EINTERRUPT : SO_ENUMERIC;

    /* the point kept: trajectory, torques, statistics */
    constraints(c, v->x, v->g);
    res->constraint_violation = max_abs(v->g, c->ng);
    objective_terms(c, v->x, &res->torque_term, &res->track_term);
    res->objective = res->torque_term + c->W * res->track_term;
    for (int p = 0; p < c->P; p++) {
        double *q = res->traj.q + (size_t)p * n, *u = res->traj.u + (size_t)p * n, *a = res->traj.udot + (size_t)p * n;
        res->traj.t[p] = c->t[p];
        point_state(c, v->x, p, q, u, a);
        memcpy(res->q_data + (size_t)p * n, c->qd + (size_t)p * n, sizeof(double) * n);
        double tau[SO_MAX_DOF];
        so_inverse(m, c->d, q, u, a, tau);
        for (int j = 0; j < c->nf; j++) tau[c->fi[j]] = v->x[vt(c, p, j)];
        memcpy(res->traj.tau + (size_t)p * n, tau, sizeof(double) * n);
    }
    point_statistics(m, c, res);
    if (!success && res->interrupted)
        rc = so_error_set(err, SO_EINTERRUPT,
                          "collocation was interrupted by a signal after %d Ipopt iterations "
                          "(kept the %s: constraint violation %.3g, objective %.6g)",
                          res->iterations, res->point, res->constraint_violation, res->objective);
    else if (!success)
        rc = so_error_set(err, SO_ENUMERIC,
                          "Ipopt stopped without converging: %s after %d iterations "
                          "(kept the %s: constraint violation %.3g, objective %.6g)",
                          res->ipopt_message, res->iterations, res->point,
                          res->constraint_violation, res->objective);
    else
        rc = SO_OK;
    return rc;
}

/* The working arrays of so_collocate. */
static void free_work(colloc_ctx *c, nlp_vecs *v)
{
    so_data_free(c->d);
    so_data_cs_free(c->dc);
    free(c->t);
    free(c->w);
    free(c->qd);
    free(c->ud);
    free(c->ad);
    free(c->x_iter);
    free(c->x_best);
    free(c->gtmp);
    free(v->x);
    free(v->xl);
    free(v->xu);
    free(v->gl);
    free(v->gu);
    free(v->g);
}

int so_collocate(const so_model *m, const so_traj *sw, const so_colloc_opts *o,
                 so_colloc_result *res, so_error *err)
{
    return so_collocate_with_fault(m, sw, o, 0, res, err);
}

int so_collocate_with_fault(const so_model *m, const so_traj *sw, const so_colloc_opts *o, int fault,
                            so_colloc_result *res, so_error *err)
{
    double wall0 = so_wall_seconds();
    memset(res, 0, sizeof *res);
    res->derivative_errors = -1;
    res->point = "none";
    int rc = check_opts(m, sw, o, err);
    if (rc) return rc;

    colloc_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.o = o;
    c.ndof = m->ndof;
    c.scheme = o->scheme;
    c.W = o->track_weight;
    c.fault = fault;
    int freemask[SO_MAX_DOF] = {0};
    if ((rc = setup_free(m, o, &c, freemask, err))) return rc;
    nlp_vecs v;
    memset(&v, 0, sizeof v);
    rc = setup_problem(m, sw, o, &c, freemask, res, &v, err);
    enum ApplicationReturnStatus st = Internal_Error;
    if (!rc) {
        build_mesh(&c, sw);
        initial_guess(m, o, &c, res, &v);
        rc = solve_nlp(o, &c, res, &v, &st, err);
    }
    if (!rc) rc = extract(m, o, &c, res, &v, st, err);
    free_work(&c, &v);
    res->wall_seconds = so_wall_seconds() - wall0;
    return rc;
}

/* ---- interpolants -------------------------------------------------------- */

/* Interval k and local time s in [0, h] of time t (clamped). */
static int locate(const so_colloc_result *r, double t, double *s, double *h)
{
    double t0 = r->traj.t[0], t1 = r->traj.t[r->traj.n - 1];
    *h = (t1 - t0) / (r->nodes - 1);
    if (t < t0) t = t0;
    if (t > t1) t = t1;
    int k = (int)floor((t - t0) / *h);
    if (k > r->nodes - 2) k = r->nodes - 2;
    if (k < 0) k = 0;
    *s = t - (t0 + k * *h);
    return k;
}

void so_colloc_torque(const so_colloc_result *r, double t, double *tau)
{
    const int n = r->traj.ndof;
    double s, h;
    int k = locate(r, t, &s, &h);
    double x = s / h;
    for (int i = 0; i < n; i++) {
        tau[i] = 0.0;
        if (!r->free[i]) continue;
        if (r->scheme == SO_COLLOC_TRAPEZOIDAL) {
            double a = r->traj.tau[(size_t)k * n + i], b = r->traj.tau[(size_t)(k + 1) * n + i];
            tau[i] = a + x * (b - a);
        } else {
            /* Lagrange quadratic through x = 0, 1/2, 1 */
            double a = r->traj.tau[(size_t)(2 * k) * n + i], mid = r->traj.tau[(size_t)(2 * k + 1) * n + i],
                   b = r->traj.tau[(size_t)(2 * k + 2) * n + i];
            tau[i] = a * (2 * x - 1) * (x - 1) + mid * 4 * x * (1 - x) + b * x * (2 * x - 1);
        }
    }
}

void so_colloc_state(const so_colloc_result *r, double t, double *q, double *u)
{
    const int n = r->traj.ndof;
    double s, h;
    int k = locate(r, t, &s, &h);
    for (int i = 0; i < n; i++) {
        if (r->scheme == SO_COLLOC_TRAPEZOIDAL) {
            /* x' is linear between the nodes, so x is quadratic */
            size_t i0 = (size_t)k * n + i, i1 = (size_t)(k + 1) * n + i;
            double q0 = r->traj.q[i0], u0 = r->traj.u[i0], u1 = r->traj.u[i1], a0 = r->traj.udot[i0], a1 = r->traj.udot[i1];
            if (q) q[i] = q0 + u0 * s + 0.5 * s * s / h * (u1 - u0);
            if (u) u[i] = r->traj.u[i0] + a0 * s + 0.5 * s * s / h * (a1 - a0);
        } else {
            /* x' is the quadratic through the node, midpoint and node
             * values; x is its integral from the left node (Kelly 2017) */
            size_t i0 = (size_t)(2 * k) * n + i, im = (size_t)(2 * k + 1) * n + i,
                   i1 = (size_t)(2 * k + 2) * n + i;
            double x = s / h;
            /* integral_0^x of the Lagrange basis L0, Lm, L1 on [0, 1] */
            double I0 = x - 1.5 * x * x + (2.0 / 3.0) * x * x * x;
            double Im = 2.0 * x * x - (4.0 / 3.0) * x * x * x;
            double I1 = -0.5 * x * x + (2.0 / 3.0) * x * x * x;
            if (q) q[i] = r->traj.q[i0] + h * (I0 * r->traj.u[i0] + Im * r->traj.u[im] + I1 * r->traj.u[i1]);
            if (u) u[i] = r->traj.u[i0] + h * (I0 * r->traj.udot[i0] + Im * r->traj.udot[im] + I1 * r->traj.udot[i1]);
        }
    }
}
