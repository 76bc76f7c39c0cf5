/* Forward simulation of the free coordinates with CVODES, prescribed
 * coordinates following the swing.  See swingopt/simulate.h. */
#include "swingopt/simulate.h"
#include "swingopt/dynamics.h"
#include "swingopt/dynamics_cs.h"
#include "dynamics/tangent.h"
#include "simulate/sim_internal.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>


void so_sim_defaults(so_sim_opts *o)
{
    memset(o, 0, sizeof *o);
    o->drive = SO_DRIVE_CONSISTENT;
    o->rtol = 1e-8;
    o->atol = 1e-10;
    o->max_steps = 200000;
    o->nout = 101;
}

typedef struct sim_ctx {
    const so_model *m;
    const so_traj *swing;
    const so_traj *interp;  /* the prescribed motion's knots (so_swing_knots) */
    const so_sim_opts *o;
    so_data *d;
    so_data_cs *dc;
    int nf;                 /* free coordinates */
    int fi[SO_MAX_DOF];     /* their indices */
    int pres[SO_MAX_DOF];
    int sampled_last;       /* interpolation cursor */
    int cursor;             /* the swing's: so_swing_eval_at */
    long nrhs;
    int user_stop;
    char cvmsg[512];
} sim_ctx;

/* torque at the free, driven coordinates (not the extra term) */
static void drive_torque(sim_ctx *c, double t, double *tau)
{
    const so_model *m = c->m;
    const so_sim_opts *o = c->o;
    for (int i = 0; i < m->ndof; i++) tau[i] = 0.0;
    if (o->drive == SO_DRIVE_CONSISTENT) {
        double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF];
        so_swing_eval_at(c->interp, &c->cursor, t, q, u, a);
        so_inverse(m, c->d, q, u, a, tau);
    } else if (o->drive == SO_DRIVE_SAMPLED) {
        const double *ts = o->tau_t;
        int n = o->ntau, k = c->sampled_last;
        if (k < 0 || k > n - 2) k = 0;
        while (k > 0 && t < ts[k]) k--;
        while (k < n - 2 && t > ts[k + 1]) k++;
        c->sampled_last = k;
        double w = (t - ts[k]) / (ts[k + 1] - ts[k]);
        if (w < 0) w = 0;
        if (w > 1) w = 1;
        for (int i = 0; i < m->ndof; i++)
            tau[i] = (1 - w) * o->tau[k * m->ndof + i] + w * o->tau[(k + 1) * m->ndof + i];
    }
    for (int i = 0; i < m->ndof; i++)
        if (o->passive[i]) tau[i] = 0.0;
}

/* full q, u from the state y (free) and the swing (prescribed) */
static void assemble(sim_ctx *c, double t, const double *y, double *q, double *u, double *a)
{
    const so_model *m = c->m;
    if (c->interp) so_swing_eval_at(c->interp, &c->cursor, t, q, u, a);
    else
        for (int i = 0; i < m->ndof; i++) q[i] = u[i] = a[i] = 0.0;
    for (int k = 0; k < c->nf; k++) {
        q[c->fi[k]] = y[k];
        u[c->fi[k]] = y[c->nf + k];
    }
}

/* the right-hand side y' = (u_F, udot_F) at (t, y) into yd */
static int rhs_eval(sim_ctx *c, double t, const double *y, double *yd)
{
    const so_model *m = c->m;
    double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF], tau[SO_MAX_DOF];
    c->nrhs++;
    assemble(c, t, y, q, u, a);
    drive_torque(c, t, tau);
    if (c->o->extra && c->o->extra(t, q, u, tau, NULL, NULL, c->o->extra_user)) {
        c->user_stop = 1;
        return -1;
    }
    if (so_mixed(m, c->d, q, u, c->pres, a, tau)) return 1; /* recoverable */
    for (int k = 0; k < c->nf; k++) {
        yd[k] = y[c->nf + k];
        yd[c->nf + k] = a[c->fi[k]];
        if (!isfinite(yd[c->nf + k])) return 1;
    }
    return 0;
}

static int rhs(realtype t, N_Vector yv, N_Vector ydv, void *user)
{
    return rhs_eval(user, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydv));
}

/* One direction (dq, du) of the free accelerations by complex step
 * (swingopt/dynamics_cs.h): q, u, the prescribed accelerations in a and
 * the torques tau at (t, y) given, dtau the torques' derivative along the
 * direction (NULL: none).  da gets every coordinate's derivative. */
static int rhs_dir_cs(sim_ctx *c, const double *q, const double *u, const double *a, const double *tau,
                      const double *dtau, const double *dq, const double *du, double *da)
{
    const so_model *m = c->m;
    const int n = m->ndof;
    const double h = 1e-30;
    double complex qc[SO_MAX_DOF], uc[SO_MAX_DOF], ac[SO_MAX_DOF], tc[SO_MAX_DOF];
    for (int i = 0; i < n; i++) {
        double s = dtau ? dtau[i] : 0.0;
        tc[i] = tau[i] + h * s * _Complex_I;
        qc[i] = q[i] + h * dq[i] * _Complex_I;
        uc[i] = u[i] + h * du[i] * _Complex_I;
        ac[i] = a[i];
    }
    if (so_mixed_cs(m, c->dc, qc, uc, c->pres, ac, tc)) return 1;
    for (int i = 0; i < n; i++) da[i] = cimag(ac[i]) / h;
    return 0;
}

/* Directional derivatives J v_k of the right-hand side for K <= SIM_DIRS
 * directions v[k] (2 nf entries each, laid out as the state) into out[k]:
 * the Newton matrix's columns and the sensitivities' right-hand side.
 * With y' = (u_F, udot_F(q, u)), J v = (v_u, dudot_F), dudot_F along
 * (dq, du) = v and dtau = J0 dq + J1 du from the extra torque.  Planar
 * models take the real tangent (dynamics/tangent.h), all directions in one
 * pass; with c->dc (3-D models, or asked for) one complex-step evaluation
 * per direction.  yd, when not NULL, is the right-hand side at (t, y):
 * CVODES passes f(t, y) to both callers (CVODES guide, CVLsJacFn's fy and
 * CVSensRhsFn's ydot), and its free accelerations complete the full
 * acceleration the tangent is taken at; without it so_mixed computes them. */
#define SIM_DIRS 8
_Static_assert(SIM_DIRS >= SO_SIM_MAX_SENS, "sens_rhs passes every sensitivity in one call");
static int rhs_dirs(sim_ctx *c, double t, const double *y, const double *yd, int K, const double *const *v,
                    double *const *out)
{
    const so_model *m = c->m;
    const int n = m->ndof, nf = c->nf;
    double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF], tau[SO_MAX_DOF];
    assemble(c, t, y, q, u, a);
    drive_torque(c, t, tau);
    double J[2][SO_MAX_DOF * SO_MAX_DOF];
    const double *J0 = NULL, *J1 = NULL;
    if (c->o->extra) {
        memset(J[0], 0, (size_t)n * n * sizeof J[0][0]);
        memset(J[1], 0, (size_t)n * n * sizeof J[1][0]);
        if (c->o->extra(t, q, u, tau, J[0], J[1], c->o->extra_user)) return -1;
        J0 = J[0];
        J1 = J[1];
    }
    double dq[SIM_DIRS * SO_MAX_DOF], du[SIM_DIRS * SO_MAX_DOF], da[SIM_DIRS * SO_MAX_DOF];
    for (int k = 0; k < K; k++) {
        double *dqk = dq + k * n, *duk = du + k * n;
        for (int i = 0; i < n; i++) dqk[i] = duk[i] = 0.0;
        for (int f = 0; f < nf; f++) {
            dqk[c->fi[f]] = v[k][f];
            duk[c->fi[f]] = v[k][nf + f];
        }
    }
    /* the extra torque's derivative along each direction, J0 dq + J1 du */
    double dtau[SIM_DIRS * SO_MAX_DOF];
    for (int k = 0; J0 && k < K; k++)
        for (int i = 0; i < n; i++) {
            double s = 0;
            for (int j = 0; j < n; j++) s += J0[i * n + j] * dq[k * n + j] + J1[i * n + j] * du[k * n + j];
            dtau[k * n + i] = s;
        }
    if (c->dc) {
        for (int k = 0; k < K; k++)
            if (rhs_dir_cs(c, q, u, a, tau, J0 ? dtau + k * n : NULL, dq + k * n, du + k * n, da + k * n))
                return 1;
    } else {
        if (yd) {
            for (int f = 0; f < nf; f++) a[c->fi[f]] = yd[nf + f];
        } else {
            double tx[SO_MAX_DOF];
            memcpy(tx, tau, sizeof tx);
            if (so_mixed(m, c->d, q, u, c->pres, a, tx)) return 1;
        }
        if (so_mixed_tangent(m, c->d, q, u, c->pres, a, K, dq, du, J0 ? dtau : NULL, da)) return 1;
    }
    for (int k = 0; k < K; k++)
        for (int f = 0; f < nf; f++) {
            out[k][f] = v[k][nf + f];
            out[k][nf + f] = da[k * n + c->fi[f]];
        }
    return 0;
}

/* the Newton matrix df/dy, its columns SIM_DIRS at a time */
static int jac(realtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
               N_Vector t2, N_Vector t3)
{
    (void)t1; (void)t2; (void)t3;
    sim_ctx *c = user;
    const double *y = N_VGetArrayPointer(yv), *f = N_VGetArrayPointer(fy);
    const int ny = 2 * c->nf;
    double e[SIM_DIRS][2 * SO_MAX_DOF];
    const double *v[SIM_DIRS];
    double *col[SIM_DIRS];
    for (int j0 = 0; j0 < ny; j0 += SIM_DIRS) {
        const int K = ny - j0 < SIM_DIRS ? ny - j0 : SIM_DIRS;
        for (int k = 0; k < K; k++) {
            for (int r = 0; r < ny; r++) e[k][r] = r == j0 + k;
            v[k] = e[k];
            col[k] = SUNDenseMatrix_Column(J, j0 + k);
        }
        int rc = rhs_dirs(c, t, y, f, K, v, col);
        if (rc) return rc;
    }
    return 0;
}

static int sens_rhs(int Ns, realtype t, N_Vector yv, N_Vector ydot, N_Vector *yS, N_Vector *ySdot,
                    void *user, N_Vector tmp1, N_Vector tmp2)
{
    (void)tmp1; (void)tmp2;
    const double *v[SO_SIM_MAX_SENS];
    double *out[SO_SIM_MAX_SENS];
    for (int j = 0; j < Ns; j++) {
        v[j] = N_VGetArrayPointer(yS[j]);
        out[j] = N_VGetArrayPointer(ySdot[j]);
    }
    return rhs_dirs(user, t, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydot), Ns, v, out);
}

static void err_handler(int code, const char *module, const char *function, char *msg, void *user)
{
    sim_ctx *c = user;
    (void)module;
    if (code < 0) snprintf(c->cvmsg, sizeof c->cvmsg, "%s: %s", function, msg);
}

void so_sim_result_free(so_sim_result *r)
{
    if (!r) return;
    so_traj_free(&r->traj);
    free(r->dq_dp);
    free(r->du_dp);
    memset(r, 0, sizeof *r);
}

static void record(sim_ctx *c, so_sim_result *r, int k, double t, const double *y,
                   N_Vector *yS)
{
    const so_model *m = c->m;
    int n = m->ndof;
    double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF], tau[SO_MAX_DOF];
    assemble(c, t, y, q, u, a);
    drive_torque(c, t, tau);
    if (c->o->extra) c->o->extra(t, q, u, tau, NULL, NULL, c->o->extra_user);
    so_mixed(m, c->d, q, u, c->pres, a, tau);
    so_traj *tr = &r->traj;
    tr->t[k] = t;
    memcpy(tr->q + (size_t)k * n, q, (size_t)n * sizeof *q);
    memcpy(tr->u + (size_t)k * n, u, (size_t)n * sizeof *u);
    memcpy(tr->udot + (size_t)k * n, a, (size_t)n * sizeof *a);
    memcpy(tr->tau + (size_t)k * n, tau, (size_t)n * sizeof *tau);
    for (int j = 0; j < r->nsens; j++) {
        double *dq = r->dq_dp + ((size_t)k * r->nsens + j) * n;
        double *du = r->du_dp + ((size_t)k * r->nsens + j) * n;
        for (int i = 0; i < n; i++) dq[i] = du[i] = 0.0;
        const double *s = N_VGetArrayPointer(yS[j]);
        for (int f = 0; f < c->nf; f++) {
            dq[c->fi[f]] = s[f];
            du[c->fi[f]] = s[c->nf + f];
        }
    }
}

/* so_simulate's options against the model and the swing; fills the
 * prescribed mask and free coordinates of c, and the state index of each
 * sensitivity parameter. */
static int sim_check(const so_model *m, const so_traj *swing, const so_sim_opts *o, sim_ctx *c,
                     int *sens_state, so_error *err)
{
    const int n = m->ndof;
    for (int i = 0; i < n; i++) {
        c->pres[i] = o->prescribed[i] != 0;
        if (!c->pres[i]) c->fi[c->nf++] = i;
    }
    if (!swing) {
        for (int i = 0; i < n; i++)
            if (c->pres[i]) return so_error_set(err, SO_EINPUT, "prescribed coordinates need a swing");
        if (!o->q0 || !o->u0 || !(o->t1 > o->t0) || o->nout < 2)
            return so_error_set(err, SO_EINPUT, "a simulation without a swing needs q0, u0, t0 < t1, nout >= 2");
        if (o->drive == SO_DRIVE_CONSISTENT)
            return so_error_set(err, SO_EINPUT, "consistent torques need a swing");
    }
    if (c->nf == 0) return so_error_set(err, SO_EINPUT, "every coordinate is prescribed: nothing to integrate");
    if (o->drive == SO_DRIVE_SAMPLED) {
        if (o->ntau < 2 || !o->tau || !o->tau_t)
            return so_error_set(err, SO_EINPUT, "sampled torques need at least 2 samples");
        for (int k = 1; k < o->ntau; k++)
            if (!(o->tau_t[k] > o->tau_t[k - 1]))
                return so_error_set(err, SO_EINPUT, "torque sample times must increase (sample %d)", k + 1);
    }
    if (!(o->rtol > 0 && o->rtol < 1) || !(o->atol > 0 && isfinite(o->atol)))
        return so_error_set(err, SO_EINPUT, "tolerances must be positive (rtol %g, atol %g)", o->rtol, o->atol);
    if (o->nsens < 0 || o->nsens > SO_SIM_MAX_SENS)
        return so_error_set(err, SO_EINPUT, "at most %d sensitivities", SO_SIM_MAX_SENS);
    for (int j = 0; j < o->nsens; j++) {
        int i = o->sens_dof[j];
        sens_state[j] = -1;
        for (int f = 0; f < c->nf; f++)
            if (c->fi[f] == i) sens_state[j] = c->nf + f;
        if (sens_state[j] < 0)
            return so_error_set(err, SO_EINPUT, "sensitivity to the initial speed of '%s': it is not free",
                                i >= 0 && i < n ? m->dof_name[i] : "?");
    }

    return SO_OK;
}

/* The prescribed motion's interpolant into c->interp: o->knots, else the
 * swing's knots made here (*own, for so_traj_delete; NULL when every row
 * is a knot) or the swing itself. */
static int sim_interp(sim_ctx *c, const so_traj *swing, const so_sim_opts *o, so_traj **own, so_error *err)
{
    *own = NULL;
    c->interp = o->knots ? o->knots : swing;
    if (!swing || o->knots) return SO_OK;
    int rc = so_swing_knots(swing, own, NULL, err);
    if (!rc && *own) c->interp = *own;
    return rc;
}

/* The output times: the swing's samples inside [t0, t1] (default: its
 * range), or nout even steps without a swing. */
static int sim_output_times(const so_traj *swing, const so_sim_opts *o, double *t0p, double *t1p,
                            int *noutp, so_error *err)
{
    double t0, t1;
    int nout;
    if (swing) {
        t0 = o->t1 > o->t0 ? o->t0 : swing->t[0];
        t1 = o->t1 > o->t0 ? o->t1 : swing->t[swing->n - 1];
        nout = 0;
        for (int k = 0; k < swing->n; k++)
            if (swing->t[k] >= t0 - 1e-12 && swing->t[k] <= t1 + 1e-12) nout++;
    } else {
        t0 = o->t0;
        t1 = o->t1;
        nout = o->nout;
    }
    if (nout < 2) return so_error_set(err, SO_EINPUT, "fewer than 2 output times in [%g, %g]", t0, t1);

    *t0p = t0;
    *t1p = t1;
    *noutp = nout;
    return SO_OK;
}

/* The last step's interpolant as a Taylor polynomial about tn: c[k] =
 * y^(k)(tn) / k!, k = 0..q (q the order of the step), for the state and
 * each sensitivity.  When a step passed many output times, one such
 * expansion (q + 1 CVodeGetDky calls per vector) and a Horner sum of 2 nf
 * numbers per output replace a CVodeGetDky per output (a linear
 * combination of q + 1 N_Vectors each); the two are the same polynomial,
 * so they differ by rounding only. */
#define DENSE_BATCH 4           /* outputs in one step from which it pays */
typedef struct taylor {
    int q, ny, ns;
    double tn;
    double c[13][2 * SO_MAX_DOF];
    double cs[13][SO_SIM_MAX_SENS][2 * SO_MAX_DOF];
} taylor;

static int taylor_make(void *cv, double tn, int ny, int ns, N_Vector tmp, N_Vector *tmpS, taylor *T)
{
    int q = 0;
    if (CVodeGetLastOrder(cv, &q) || q < 0 || q > 12) return -1;
    T->q = q;
    T->ny = ny;
    T->ns = ns;
    T->tn = tn;
    double fact = 1.0;
    for (int k = 0; k <= q; k++) {
        if (k > 0) fact *= k;
        if (CVodeGetDky(cv, tn, k, tmp)) return -1;
        const double *v = N_VGetArrayPointer(tmp);
        for (int i = 0; i < ny; i++) T->c[k][i] = v[i] / fact;
        if (ns && CVodeGetSensDky(cv, tn, k, tmpS)) return -1;
        for (int j = 0; j < ns; j++) {
            const double *w = N_VGetArrayPointer(tmpS[j]);
            for (int i = 0; i < ny; i++) T->cs[k][j][i] = w[i] / fact;
        }
    }
    return 0;
}

/* Horner's rule per component, the components side by side (the same
 * operations on each as one at a time, so the same bits; the inner loop
 * over components runs in vector registers).  The first ny components
 * (all, or the positions a sample callback reads). */
static void taylor_eval(const taylor *T, double t, int ny, double *y, double *const *yS)
{
    const double dt = t - T->tn;
    const int q = T->q;
    double v[2 * SO_MAX_DOF];   /* local: no aliasing with T, in registers */
    for (int i = 0; i < ny; i++) v[i] = T->c[q][i];
    for (int k = q - 1; k >= 0; k--)
        for (int i = 0; i < ny; i++) v[i] = v[i] * dt + T->c[k][i];
    for (int i = 0; i < ny; i++) y[i] = v[i];
    for (int j = 0; j < T->ns; j++) {
        for (int i = 0; i < ny; i++) v[i] = T->cs[q][j][i];
        for (int k = q - 1; k >= 0; k--)
            for (int i = 0; i < ny; i++) v[i] = v[i] * dt + T->cs[k][j][i];
        for (int i = 0; i < ny; i++) yS[j][i] = v[i];
    }
}

/* Long on purpose (~140 lines): the checks and the output times are their
 * own functions (sim_check, sim_output_times); what stays is the life of
 * the SUNDIALS objects -- context, state vector, CVODES memory, matrix,
 * linear solver, sensitivity vectors -- created in order, used by the
 * output loop and destroyed under the one `done` label.  Split, each piece
 * would take and hand back most of these handles, and a failure half-way
 * through a piece would need its own clean-up. */
int so_simulate(const so_model *m, const so_traj *swing, const so_sim_opts *o,
                so_sim_result *res, so_error *err)
{
    double wall0 = so_wall_seconds();
    memset(res, 0, sizeof *res);
    sim_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.swing = swing;
    c.o = o;
    const int n = m->ndof;
    int sens_state[SO_SIM_MAX_SENS];
    double t0 = 0, t1 = 0;
    int nout = 0;
    int rc0 = sim_check(m, swing, o, &c, sens_state, err);
    if (!rc0) rc0 = sim_output_times(swing, o, &t0, &t1, &nout, err);
    if (rc0) return rc0;

    int traj_rc = o->sample ? SO_OK : so_traj_alloc(&res->traj, nout, n, 1);
    res->traj.ndof = n;
    so_traj_label(&res->traj, m);
    snprintf(res->traj.source, sizeof res->traj.source, "simulation");
    const int store_sens = o->nsens && !o->sample && !o->sens_unstored;
    res->nsens = o->sens_unstored && !o->sample ? 0 : o->nsens;
    if (store_sens) {
        res->dq_dp = calloc((size_t)nout * o->nsens * n, sizeof(double));
        res->du_dp = calloc((size_t)nout * o->nsens * n, sizeof(double));
    }
    so_traj *own_knots = NULL;
    if ((rc0 = sim_interp(&c, swing, o, &own_knots, err))) {
        so_sim_result_free(res);
        return rc0;
    }
    c.d = so_data_create(m);
    /* complex-step scratch only for the 3-D algorithms (rhs_dirs) */
    c.dc = m->planar ? NULL : so_data_cs_create(m);
    SUNContext sunctx = NULL;
    void *cv = NULL;
    N_Vector y = NULL, *yS = NULL, ydense = NULL, *ySdense = NULL;
    taylor *T = NULL;           /* the last step's expansion, when used */
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    int rc = SO_OK;
    if (traj_rc || !c.d || (!m->planar && !c.dc) ||
        (store_sens && (!res->dq_dp || !res->du_dp))) {
        rc = so_error_set(err, SO_EENV, "out of memory");
        goto done;
    }
    if (SUNContext_Create(NULL, &sunctx)) {
        rc = so_error_set(err, SO_ENUMERIC, "SUNContext_Create failed");
        goto done;
    }
    int ny = 2 * c.nf;
    y = N_VNew_Serial(ny, sunctx);
    /* the fused vector operations (linear combinations of several vectors
     * in one call; every clone, CVODES's own included, inherits them):
     * with a state of a few numbers, CVODES's cost is mostly per call
     * (Nordsieck history, sensitivity arrays), and one call for many
     * vectors saves 5 % of the passive search's instructions, with the
     * same results (SUNDIALS 6 N_Vector guide, "fused operations") */
    if (y) N_VEnableFusedOps_Serial(y, SUNTRUE);
    double *yv = N_VGetArrayPointer(y);
    {
        double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF];
        if (swing) so_swing_eval(swing, t0, q, u, a);
        if (o->q0)
            for (int i = 0; i < n; i++) q[i] = o->q0[i];
        if (o->u0)
            for (int i = 0; i < n; i++) u[i] = o->u0[i];
        for (int i = 0; i < n; i++)
            if (o->init_u_set[i]) u[i] = o->init_u[i];
        for (int f = 0; f < c.nf; f++) {
            yv[f] = q[c.fi[f]];
            yv[c.nf + f] = u[c.fi[f]];
        }
    }
    cv = CVodeCreate(CV_ADAMS, sunctx);
    if (!cv || CVodeInit(cv, rhs, t0, y) || CVodeSStolerances(cv, o->rtol, o->atol) ||
        CVodeSetUserData(cv, &c) || CVodeSetErrHandlerFn(cv, err_handler, &c) ||
        CVodeSetMaxNumSteps(cv, o->max_steps > 0 ? o->max_steps : 200000) ||
        CVodeSetStopTime(cv, t1)) {
        rc = so_error_set(err, SO_ENUMERIC, "CVODES set-up failed: %s", c.cvmsg);
        goto done;
    }
    A = SUNDenseMatrix(ny, ny, sunctx);
    LS = SUNLinSol_Dense(y, A, sunctx);
    if (!A || !LS || CVodeSetLinearSolver(cv, LS, A) || CVodeSetJacFn(cv, jac)) {
        rc = so_error_set(err, SO_ENUMERIC, "CVODES linear solver set-up failed: %s", c.cvmsg);
        goto done;
    }
    if (o->nsens) {
        yS = N_VCloneVectorArray(o->nsens, y);
        for (int j = 0; j < o->nsens; j++) {
            N_VConst(0.0, yS[j]);
            N_VGetArrayPointer(yS[j])[sens_state[j]] = 1.0;
        }
        double abstolS[SO_SIM_MAX_SENS];
        for (int j = 0; j < o->nsens; j++) abstolS[j] = o->atol;
        if (CVodeSensInit(cv, o->nsens, CV_SIMULTANEOUS, sens_rhs, yS) ||
            CVodeSensSStolerances(cv, o->rtol, abstolS) || CVodeSetSensErrCon(cv, o->sens_errcon_off ? SUNFALSE : SUNTRUE)) {
            rc = so_error_set(err, SO_ENUMERIC, "CVODES sensitivity set-up failed: %s", c.cvmsg);
            goto done;
        }
    }
    /* The integrator takes the steps the dynamics need (CV_ONE_STEP, up to
     * the stop time t1); after each step, every output time it passed is
     * interpolated from its dense output (CVodeGetDky, CVodeGetSensDky:
     * the Nordsieck history of the last step, order <= 12), so the number
     * of samples costs one interpolation each and never a step.  The
     * first call's tout is the first output time after t0, as when the
     * loop stopped at every sample (CV_NORMAL): CVODES bounds its initial
     * step by it, and with the same first step the steps and the
     * interpolated values are the same as before, bit for bit.
     * max_steps keeps its meaning, steps between two output times
     * (CVODES's mxstep counts steps per CV_NORMAL call). */
    ydense = N_VClone(y);
    if (o->nsens) ySdense = N_VCloneVectorArray(o->nsens, y);
    if (!ydense || (o->nsens && !ySdense)) {
        rc = so_error_set(err, SO_EENV, "out of memory");
        goto done;
    }
    int k = 0, s = 0, ns = swing ? swing->n : nout, first = 1, at_end = 0, adjusted = 0;
    res->rtol_used = o->rtol;
    res->atol_used = o->atol;
    res->tol_adjusted = 0;
    long since_output = 0;
    double t = t0, tlast = t0;  /* the integrator's time, the last output's */
    const double *yS_at[SO_SIM_MAX_SENS] = {0};
    double *yd_arr = N_VGetArrayPointer(ydense), *yp[SO_SIM_MAX_SENS] = {0};
    for (int j = 0; j < o->nsens; j++) yp[j] = N_VGetArrayPointer(ySdense[j]);
    int use_taylor = 0;
    for (;;) {
        /* the output times the integrator has passed: many of them, from
         * the step's Taylor expansion */
        double ts = 0;
        use_taylor = 0;
        if (!first && !at_end) {
            int m = 0;
            for (int s2 = s; s2 < ns && m < DENSE_BATCH; s2++) {
                double t2 = swing ? swing->t[s2] : t0 + (t1 - t0) * s2 / (nout - 1);
                if (t2 > t) break;
                m++;
            }
            if (m >= DENSE_BATCH) {
                if (!T) T = malloc(sizeof *T);
                use_taylor = T && !taylor_make(cv, t, ny, o->nsens, ydense, ySdense, T);
            }
        }
        for (; s < ns; s++) {
            ts = swing ? swing->t[s] : t0 + (t1 - t0) * s / (nout - 1);
            if (swing && (ts < t0 - 1e-12 || ts > t1 + 1e-12)) continue;
            /* before the first step: t0 (within rounding) from the
             * initial state; at the stop time: the times within 1e-12 of
             * t1 from the state at t1 */
            if (first ? ts > t + 1e-14 * (1 + fabs(ts)) : !at_end && ts > t) break;
            /* polled at every output time (so_sim_opts.cancel) */
            if (o->cancel && o->cancel(o->cancel_user)) {
                res->traj.n = o->sample ? 0 : k;
                rc = so_error_set(err, SO_EINTERRUPT, "simulation interrupted at t = %.6g s "
                                  "(%d outputs kept)", tlast, o->sample ? 0 : k);
                goto done;
            }
            N_Vector yo = y, *ySo = yS;
            if (use_taylor && o->sample) {
                /* the callback reads arrays: no N_Vector lookups per sample */
                taylor_eval(T, ts, o->sample_q_only ? c.nf : ny, yd_arr, yp);
                for (int j = 0; j < o->nsens; j++) yS_at[j] = yp[j];
                o->sample(k++, nout, swing ? s : -1, ts, yd_arr, o->nsens ? yS_at : NULL, o->sample_user);
                since_output = 0;
                tlast = ts;
                continue;
            }
            if (use_taylor) {
                taylor_eval(T, ts, ny, yd_arr, yp);
                yo = ydense;
                ySo = ySdense;
            } else if (!first) {
                double ti = ts < t ? ts : t;
                CVodeGetDky(cv, ti, 0, ydense);
                yo = ydense;
                if (o->nsens) {
                    CVodeGetSensDky(cv, ti, 0, ySdense);
                    ySo = ySdense;
                }
            }
            if (o->sample) {
                for (int j = 0; j < o->nsens; j++) yS_at[j] = N_VGetArrayPointer(ySo[j]);
                o->sample(k++, nout, swing ? s : -1, ts, N_VGetArrayPointer(yo), o->nsens ? yS_at : NULL,
                          o->sample_user);
            } else {
                record(&c, res, k++, ts, N_VGetArrayPointer(yo), ySo);
            }
            since_output = 0;
            tlast = ts;
        }
        if (s >= ns) break;
        long mxstep = o->max_steps > 0 ? o->max_steps : 200000;
        int flag = 0;
        if (since_output >= mxstep) {
            snprintf(c.cvmsg, sizeof c.cvmsg, "CVode: At t = %g, mxstep steps taken before reaching tout.", t);
            flag = -1;
        } else {
            flag = CVode(cv, first ? ts : t1, y, &t, CV_ONE_STEP);
            first = 0;
            since_output++;
            at_end = flag == CV_TSTOP_RETURN;
        }
        /* tolerances below what the machine's precision allows: CVODES
         * returns before the step with the factor they need (tolsf, CVODE
         * guide, CVodeGetTolScaleFactor); they are scaled by it, at most
         * 4 times, and the result says so (the command line refuses such
         * tolerances before: SO_RTOL_MIN, options.h) */
        if (flag == CV_TOO_MUCH_ACC && adjusted < 4) {
            double tolsf = 0;
            if (CVodeGetTolScaleFactor(cv, &tolsf) == CV_SUCCESS && tolsf > 1 && isfinite(tolsf)) {
                double r = res->rtol_used * tolsf, a = res->atol_used * tolsf;
                double abstolS[SO_SIM_MAX_SENS];
                for (int j = 0; j < o->nsens; j++) abstolS[j] = a;
                if (r < 1 && CVodeSStolerances(cv, r, a) == CV_SUCCESS &&
                    (!o->nsens || CVodeSensSStolerances(cv, r, abstolS) == CV_SUCCESS)) {
                    res->rtol_used = r;
                    res->atol_used = a;
                    res->tol_adjusted = 1;
                    adjusted++;
                    continue;
                }
            }
        }
        if (flag < 0) {
            double tc = t;
            CVodeGetCurrentTime(cv, &tc);
            if (c.user_stop)
                rc = so_error_set(err, SO_ENUMERIC,
                                  "simulation stopped by the torque model at t = %.6g s", tc);
            else
                rc = so_error_set(err, SO_ENUMERIC,
                                  "CVODES failed at t = %.6g s (of %.6g..%.6g) with Adams-Newton, "
                                  "rtol %g, atol %g%s, max %ld steps: %s",
                                  tc, t0, t1, res->rtol_used, res->atol_used,
                                  res->tol_adjusted ? " (scaled up by CVODES's factor)" : "", o->max_steps,
                                  c.cvmsg);
            goto done;
        }
    }
    res->traj.n = o->sample ? 0 : k;
    long nst = 0, nfe = 0, nfse = 0;
    CVodeGetNumSteps(cv, &nst);
    CVodeGetNumRhsEvals(cv, &nfe);
    if (o->nsens) CVodeGetSensNumRhsEvals(cv, &nfse);
    res->steps = nst;
    res->rhs_evals = c.nrhs;
    res->sens_rhs_evals = nfse;
done:
    if (yS) N_VDestroyVectorArray(yS, o->nsens);
    if (ySdense) N_VDestroyVectorArray(ySdense, o->nsens);
    if (ydense) N_VDestroy(ydense);
    free(T);
    if (cv) CVodeFree(&cv);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (sunctx) SUNContext_Free(&sunctx);
    so_data_free(c.d);
    so_data_cs_free(c.dc);
    so_traj_delete(own_knots);
    res->wall_seconds = so_wall_seconds() - wall0;
    if (rc && rc != SO_EINTERRUPT) so_sim_result_free(res);
    return rc;
}

int so_sim_rhs_dirs(const so_model *m, const so_traj *swing, const so_sim_opts *o, int complex_step,
                    double t, const double *y, int K, const double *const *v, double *const *out,
                    so_error *err)
{
    if (K < 1 || K > SIM_DIRS) return so_error_set(err, SO_EINPUT, "1..%d directions (got %d)", SIM_DIRS, K);
    sim_ctx c;
    memset(&c, 0, sizeof c);
    c.m = m;
    c.swing = swing;
    c.o = o;
    int sens_state[SO_SIM_MAX_SENS];
    int rc = sim_check(m, swing, o, &c, sens_state, err);
    if (rc) return rc;
    so_traj *own_knots = NULL;
    if ((rc = sim_interp(&c, swing, o, &own_knots, err))) return rc;
    c.d = so_data_create(m);
    c.dc = complex_step || !m->planar ? so_data_cs_create(m) : NULL;
    double yd[2 * SO_MAX_DOF];
    if (!c.d || ((complex_step || !m->planar) && !c.dc)) rc = so_error_set(err, SO_EENV, "out of memory");
    else if (rhs_eval(&c, t, y, yd) || rhs_dirs(&c, t, y, yd, K, v, out))
        rc = so_error_set(err, SO_ENUMERIC, "the right-hand side failed at t = %g", t);
    so_data_free(c.d);
    so_data_cs_free(c.dc);
    so_traj_delete(own_knots);
    return rc;
}

void so_sim_error(const so_model *m, const so_traj *swing, const so_sim_result *r,
                  double *rms, double *max)
{
    int n = m->ndof;
    for (int i = 0; i < n; i++) rms[i] = max[i] = 0.0;
    double q[SO_MAX_DOF];
    const so_traj *tr = &r->traj;
    int cursor = 0;             /* times ascend: the interval walks, no bisection per row */
    for (int k = 0; k < tr->n; k++) {
        so_swing_eval_at(swing, &cursor, tr->t[k], q, NULL, NULL);
        for (int i = 0; i < n; i++) {
            double e = fabs(tr->q[(size_t)k * n + i] - q[i]);
            rms[i] += e * e;
            if (e > max[i]) max[i] = e;
        }
    }
    for (int i = 0; i < n; i++) rms[i] = tr->n ? sqrt(rms[i] / tr->n) : 0.0;
}

int so_swing_inverse(const so_model *m, const so_traj *s, double *tau, so_error *err)
{
    so_data *d = so_data_create(m);
    if (!d) return so_error_set(err, SO_EENV, "out of memory");
    int n = m->ndof;
    for (int k = 0; k < s->n; k++)
        so_inverse(m, d, s->q + (size_t)k * n, s->u + (size_t)k * n, s->udot + (size_t)k * n,
                   tau + (size_t)k * n);
    so_data_free(d);
    return SO_OK;
}
