/* The passive swing: initial joint velocities that make a torque-free leg
 * follow the data (NLopt around CVODES with forward sensitivities).  The
 * method is described in swingopt/passive.h. */
#include "swingopt/passive.h"
#include "swingopt/common.h"

#include <math.h>
#include <nlopt.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define NF_MAX SO_PASSIVE_MAX_FREE
#define DEG (180.0 / M_PI)

/* ---- the problem, read-only during the search -------------------------- */

typedef struct pctx {
    const so_model *m;
    const so_traj *s;
    const so_passive_opts *o;    /* = &opt */
    so_passive_opts opt;         /* the caller's, defaults resolved */
    int nf;
    int fd[NF_MAX];              /* free coordinates */
    double w[SO_MAX_DOF], wsum;  /* objective weights */
    double lo[NF_MAX], hi[NF_MAX];
    int bounded[NF_MAX];
    double data_p[NF_MAX];       /* the data's initial speeds */
    int grad;                    /* the local algorithm uses gradients */
    double step_tol;             /* effective convergence test (rad/s) */
    int maxeval;                 /* effective per local search */
    so_sim_opts base;
    so_traj *knots;              /* base.knots when not every row (so_swing_knots) */
    /* the rows the grid and local stages sum the error over: a subsample
     * of the swing above PASSIVE_SUB_ROWS rows (so_swing_rows), else s */
    so_traj *sub;
    double *sub_w;               /* the weight of each of sub's rows */
    const so_traj *search_rows;
    atomic_int *stop;            /* o->cancel has returned non-zero (latched) */
} pctx;

/* o->cancel, latched: once it said stop, every later check says so too
 * (without calling it again), so the search and its result agree. */
static int cancelled(const pctx *c)
{
    if (!c->o->cancel) return 0;
    if (atomic_load(c->stop)) return 1;
    if (!c->o->cancel(c->o->cancel_user)) return 0;
    atomic_store(c->stop, 1);
    return 1;
}

/* One local search (or grid slice): its own counters, cache and best. */
typedef struct worker {
    const pctx *c;
    const so_traj *rows;         /* the rows of the error: c->s or c->search_rows */
    double rtol;
    int sims, sens_sims;
    /* the last evaluation with sensitivities */
    int have_cache;
    double cache_p[NF_MAX], cache_f, cache_g[NF_MAX], cache_H[NF_MAX * NF_MAX];
    so_sim_result cache_sim;     /* with keep_sim */
    /* best point of this search */
    double best_f, best_p[NF_MAX];
    int best_has_grad;
    double best_g[NF_MAX], best_H[NF_MAX * NF_MAX];
    double best_rtol;            /* the tolerance best_f was computed at */
    int best_sens;               /* and whether with sensitivities */
    int keep_sim;
    so_sim_result best_sim;
    /* p = p0 + T z */
    double p0[NF_MAX], T[NF_MAX * NF_MAX];
    nlopt_opt opt;
    int failed;
    so_error err;
    int nlopt_result;
    double result_p[NF_MAX], result_f;
    int grad_alg;                /* the algorithm uses gradients */
    double step_stop;            /* stop when the Gauss-Newton step is below */
    int stopped_by_step;
    int sens_loose;              /* sensitivities outside the error test (so_sim_opts.sens_errcon_off) */
    double step;                 /* Gauss-Newton step at the result (rad/s) */
} worker;

static double newton_step(const pctx *c, const double *p, const double *g, const double *H, int *at_bound);

static void worker_init(worker *w, const pctx *c, double rtol, int keep_sim)
{
    memset(w, 0, sizeof *w);
    w->c = c;
    w->rows = c->s;
    w->rtol = rtol;
    w->keep_sim = keep_sim;
    w->best_f = HUGE_VAL;
}

static void progress(const so_passive_opts *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void progress(const so_passive_opts *o, const char *fmt, ...)
{
    if (!o->progress) return;
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    o->progress(line, o->progress_user);
}

/* ---- objective ---------------------------------------------------------- */

/* f, and with sensitivities df/dp and the Gauss-Newton matrix, from one
 * simulation result. */
static void objective_of(const pctx *c, const so_sim_result *r, double *f, double *g, double *H)
{
    const so_model *m = c->m;
    const int n = m->ndof, nf = c->nf, N = r->traj.n;
    const double wend = c->o->end_weight;
    double qd[SO_MAX_DOF];
    double F = 0, G[NF_MAX] = {0}, HH[NF_MAX * NF_MAX] = {0};
    for (int k = 0; k < N; k++) {
        so_swing_eval(c->s, r->traj.t[k], qd, NULL, NULL);
        double wk = 1.0 / N + (k == N - 1 ? wend : 0.0);
        for (int i = 0; i < n; i++) {
            if (c->w[i] == 0.0) continue;
            double e = r->traj.q[(size_t)k * n + i] - qd[i];
            double a = c->w[i] * wk;
            F += a * e * e;
            if (!g || !r->dq_dp) continue;
            double S[NF_MAX];
            for (int j = 0; j < nf; j++) S[j] = r->dq_dp[((size_t)k * nf + j) * n + i];
            for (int j = 0; j < nf; j++) {
                G[j] += 2.0 * a * e * S[j];
                for (int l = 0; l < nf; l++) HH[j * nf + l] += 2.0 * a * S[j] * S[l];
            }
        }
    }
    *f = F / c->wsum;
    if (g)
        for (int j = 0; j < nf; j++) g[j] = G[j] / c->wsum;
    if (H)
        for (int j = 0; j < nf * nf; j++) H[j] = HH[j] / c->wsum;
}

/* objective_of's sums, accumulated at each output time while the
 * integrator runs (so_sim_opts.sample) instead of from a stored
 * trajectory: the same terms in the same order, so the same bits.  The
 * output times are the swing's rows, where so_swing_eval gives the row's
 * q exactly, so the data are read, not interpolated.  State layout: the
 * free coordinates (= c->fd, in coordinate order) are the simulation's
 * free coordinates. */
typedef struct objsum {
    const pctx *c;
    const so_traj *rows;         /* the swing simulated: row indexes it */
    int grad;
    double F, G[NF_MAX], HH[NF_MAX * NF_MAX];
} objsum;

static void objective_sample(int k, int N, int row, double t, const double *y, const double *const *yS,
                             void *user)
{
    (void)t;
    objsum *o = user;
    const pctx *c = o->c;
    const int n = c->m->ndof, nf = c->nf;
    const double wk = (o->rows == c->sub ? c->sub_w[row] : 1.0 / N) + (k == N - 1 ? c->o->end_weight : 0.0);
    const double *qd = o->rows->q + (size_t)row * n;
    for (int f = 0; f < nf; f++) {
        int i = c->fd[f];
        if (c->w[i] == 0.0) continue;
        double e = y[f] - qd[i];
        double a = c->w[i] * wk;
        o->F += a * e * e;
        if (!o->grad) continue;
        double S[NF_MAX];
        for (int j = 0; j < nf; j++) S[j] = yS[j][f];
        for (int j = 0; j < nf; j++) {
            o->G[j] += 2.0 * a * e * S[j];
            for (int l = 0; l < nf; l++) o->HH[j * nf + l] += 2.0 * a * S[j] * S[l];
        }
    }
}

/* One simulation at p.  Returns 0, or the so_simulate error (w->err).
 * With keep and f NULL, only the trajectory is wanted: no objective. */
static int evaluate(worker *w, const double *p, double rtol, int sens, double *f, double *g, double *H,
                    so_sim_result *keep)
{
    const pctx *c = w->c;
    so_sim_opts so = c->base;
    so.rtol = rtol;
    so.atol = rtol * 1e-2;
    for (int j = 0; j < c->nf; j++) {
        so.init_u_set[c->fd[j]] = 1;
        so.init_u[c->fd[j]] = p[j];
    }
    so.nsens = sens ? c->nf : 0;
    so.sens_unstored = keep && !f;     /* finish: the trajectory only */
    so.sens_errcon_off = w->sens_loose;
    so_sim_result r;
    w->sims++;
    if (sens) w->sens_sims++;
    objsum acc;
    if (!keep) {
        /* only the sums are needed: no trajectory is stored */
        memset(&acc, 0, sizeof acc);
        acc.c = c;
        acc.rows = w->rows;
        acc.grad = sens;
        so.sample = objective_sample;
        so.sample_user = &acc;
        so.sample_q_only = 1;
    }
    /* the output times are w->rows' rows; the prescribed motion is the
     * whole swing's (so.knots, never NULL after setup) */
    int rc = so_simulate(c->m, w->rows, &so, &r, &w->err);
    if (rc) {
        so_sim_result_free(&r);
        return rc;
    }
    if (keep) {
        if (!f) {               /* the trajectory only (finish) */
            *keep = r;
            return 0;
        }
        objective_of(c, &r, f, sens ? g : NULL, sens ? H : NULL);
        *keep = r;
    } else {
        so_sim_result_free(&r);
        *f = acc.F / c->wsum;
        if (sens) {
            for (int j = 0; j < c->nf; j++) g[j] = acc.G[j] / c->wsum;
            for (int j = 0; j < c->nf * c->nf; j++) H[j] = acc.HH[j] / c->wsum;
        }
    }
    /* a simulation that ran but whose objective overflowed (or is NaN) is
     * a numerical failure, named with what was tried (issue 13 item 8) */
    int finite = isfinite(*f);
    for (int j = 0; sens && finite && j < c->nf; j++) finite = isfinite(g[j]);
    if (!finite) {
        char tried[256] = "";
        for (int j = 0; j < c->nf; j++) {
            size_t u = strlen(tried);
            snprintf(tried + u, sizeof tried - u, "%s%s=%.6g", j ? "," : "", c->m->dof_name[c->fd[j]],
                     p[j] * 180.0 / M_PI);
        }
        if (keep) so_sim_result_free(keep);
        return so_error_set(&w->err, SO_ENUMERIC,
                            "the objective is not finite (%g%s) at initial velocities %s deg/s (rtol %g, "
                            "weights sum %g, end-weight %g): an overflow in the angle errors; try smaller "
                            "weights or tighter bounds", *f, sens && isfinite(*f) ? ", its gradient" : "",
                            tried, rtol, c->wsum, c->o->end_weight);
    }
    return 0;
}

static int sim_copy(so_sim_result *dst, const so_sim_result *src)
{
    memset(dst, 0, sizeof *dst);
    *dst = *src;
    dst->traj.t = dst->traj.q = dst->traj.u = dst->traj.udot = dst->traj.tau = dst->dq_dp = dst->du_dp = NULL;
    size_t n = (size_t)src->traj.n, nd = (size_t)src->traj.ndof, ns = (size_t)src->nsens;
    dst->traj.t = malloc(n * sizeof(double));
    dst->traj.q = malloc(n * nd * sizeof(double));
    dst->traj.u = malloc(n * nd * sizeof(double));
    dst->traj.udot = malloc(n * nd * sizeof(double));
    dst->traj.tau = malloc(n * nd * sizeof(double));
    if (ns) {
        dst->dq_dp = malloc(n * ns * nd * sizeof(double));
        dst->du_dp = malloc(n * ns * nd * sizeof(double));
    }
    if (!dst->traj.t || !dst->traj.q || !dst->traj.u || !dst->traj.udot || !dst->traj.tau || (ns && (!dst->dq_dp || !dst->du_dp))) {
        so_sim_result_free(dst);
        return -1;
    }
    memcpy(dst->traj.t, src->traj.t, n * sizeof(double));
    memcpy(dst->traj.q, src->traj.q, n * nd * sizeof(double));
    memcpy(dst->traj.u, src->traj.u, n * nd * sizeof(double));
    memcpy(dst->traj.udot, src->traj.udot, n * nd * sizeof(double));
    memcpy(dst->traj.tau, src->traj.tau, n * nd * sizeof(double));
    if (ns) {
        memcpy(dst->dq_dp, src->dq_dp, n * ns * nd * sizeof(double));
        memcpy(dst->du_dp, src->du_dp, n * ns * nd * sizeof(double));
    }
    return 0;
}

/* Record p as the best point if f is lower (or if force); sim (may be
 * NULL) is copied. */
static void note_best(worker *w, const double *p, double f, const double *g, const double *H,
                      const so_sim_result *sim, int force)
{
    const int nf = w->c->nf;
    if (!(force || f < w->best_f)) return;
    w->best_f = f;
    memcpy(w->best_p, p, (size_t)nf * sizeof *p);
    w->best_rtol = w->rtol;
    w->best_sens = g != NULL;
    w->best_has_grad = g != NULL;
    if (g) {
        memcpy(w->best_g, g, (size_t)nf * sizeof *g);
        memcpy(w->best_H, H, (size_t)nf * nf * sizeof *H);
    }
    if (sim && sim->traj.t) {
        so_sim_result_free(&w->best_sim);
        if (sim_copy(&w->best_sim, sim)) w->failed = 1;
    }
}

/* Remember the last evaluation with sensitivities. */
static void set_cache(worker *w, const double *p, double f, const double *g, const double *H,
                      const so_sim_result *sim)
{
    const int nf = w->c->nf;
    w->have_cache = 1;
    memcpy(w->cache_p, p, (size_t)nf * sizeof *p);
    w->cache_f = f;
    memcpy(w->cache_g, g, (size_t)nf * sizeof *g);
    memcpy(w->cache_H, H, (size_t)nf * nf * sizeof *H);
    so_sim_result_free(&w->cache_sim);
    if (sim && sim->traj.t && sim_copy(&w->cache_sim, sim)) w->failed = 1;
}

/* ---- small dense algebra ------------------------------------------------ */

/* Cholesky A = L L^T in place (lower triangle); 0 or -1 if not positive. */
static int cholesky(double *A, int n)
{
    for (int j = 0; j < n; j++) {
        double d = A[j * n + j];
        for (int k = 0; k < j; k++) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0)) return -1;
        d = sqrt(d);
        A[j * n + j] = d;
        for (int i = j + 1; i < n; i++) {
            double s = A[i * n + j];
            for (int k = 0; k < j; k++) s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / d;
        }
        for (int k = j + 1; k < n; k++) A[j * n + k] = 0.0;
    }
    return 0;
}

/* x = A^-1 b for symmetric positive definite A (n <= NF_MAX); -1 if singular. */
static int spd_solve(const double *A, const double *b, double *x, int n)
{
    double L[NF_MAX * NF_MAX];
    memcpy(L, A, (size_t)n * n * sizeof *L);
    if (cholesky(L, n)) return -1;
    double y[NF_MAX];
    for (int i = 0; i < n; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++) s -= L[i * n + k] * y[k];
        y[i] = s / L[i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = y[i];
        for (int k = i + 1; k < n; k++) s -= L[k * n + i] * x[k];
        x[i] = s / L[i * n + i];
    }
    return 0;
}

/* Preconditioner: T with T^T H T = I.  full: T = L^-T; else diagonal. */
static void make_transform(const double *H, int n, int full, double *T)
{
    double Hr[NF_MAX * NF_MAX];
    double tr = 0;
    for (int i = 0; i < n; i++) tr += H[i * n + i];
    /* a ridge of 1e-10 of the trace keeps L regular if a direction has no
     * effect on the error (e.g. zero weights) */
    double ridge = 1e-10 * (tr > 0 ? tr : 1.0);
    memcpy(Hr, H, (size_t)n * n * sizeof *Hr);
    for (int i = 0; i < n; i++) Hr[i * n + i] += ridge;
    memset(T, 0, (size_t)n * n * sizeof *T);
    if (full && !cholesky(Hr, n)) {
        /* T = L^-T: solve L^T T = I column by column (upper triangular) */
        for (int col = 0; col < n; col++)
            for (int i = n - 1; i >= 0; i--) {
                double s = (i == col);
                for (int k = i + 1; k < n; k++) s -= Hr[k * n + i] * T[k * n + col];
                T[i * n + col] = s / Hr[i * n + i];
            }
        return;
    }
    for (int i = 0; i < n; i++) {
        double d = H[i * n + i] + ridge;
        T[i * n + i] = 1.0 / sqrt(d > 0 ? d : 1.0);
    }
}

static int takes_constraints(int alg)
{
    return alg == NLOPT_LD_SLSQP || alg == NLOPT_LD_MMA || alg == NLOPT_LD_CCSAQ || alg == NLOPT_LN_COBYLA;
}

int so_passive_uses_gradient(int alg)
{
    /* NLopt names its algorithms G|L (global, local) then D|N (derivative,
     * no derivative): LD_SLSQP, LN_BOBYQA, GN_DIRECT (nlopt.h) */
    if (alg < 0 || alg >= NLOPT_NUM_ALGORITHMS) return 0;
    const char *name = nlopt_algorithm_to_string((nlopt_algorithm)alg);
    return name && name[0] && name[1] == 'D';
}

/* ---- NLopt callbacks ---------------------------------------------------- */

static void z_to_p(const worker *w, const double *z, double *p)
{
    const int n = w->c->nf;
    for (int i = 0; i < n; i++) {
        double s = w->p0[i];
        for (int l = 0; l < n; l++) s += w->T[i * n + l] * z[l];
        p[i] = s;
    }
}

static double nl_objective(unsigned nz, const double *z, double *grad, void *data)
{
    worker *w = data;
    const int n = (int)nz;
    double p[NF_MAX], f, g[NF_MAX], H[NF_MAX * NF_MAX];
    z_to_p(w, z, p);
    if (w->failed || w->stopped_by_step || cancelled(w->c)) {
        /* cancelled (common.h): the best point so far is the result */
        nlopt_force_stop(w->opt);
        return w->failed ? HUGE_VAL : w->best_f;
    }
    int cached = w->have_cache;
    for (int i = 0; i < n && cached; i++)
        if (w->cache_p[i] != p[i]) cached = 0;
    /* Gradient algorithms get sensitivities at every point: a line search
     * that accepts a trial point asks for its gradient next, and a second
     * simulation would cost more than the sensitivities. */
    int sens = cached || w->grad_alg || grad;
    so_sim_result sim;
    memset(&sim, 0, sizeof sim);
    const so_sim_result *psim = NULL;
    if (cached) {
        f = w->cache_f;
        memcpy(g, w->cache_g, sizeof g);
        memcpy(H, w->cache_H, sizeof H);
        psim = &w->cache_sim;
    } else {
        if (evaluate(w, p, w->rtol, sens, &f, g, H, w->keep_sim ? &sim : NULL)) {
            w->failed = 1;
            nlopt_force_stop(w->opt);
            return HUGE_VAL;
        }
        psim = &sim;
        if (sens) set_cache(w, p, f, g, H, psim);
    }
    double step = HUGE_VAL;
    if (sens) {
        int atb;
        step = newton_step(w->c, p, g, H, &atb);
    }
    if (step <= w->step_stop) {
        /* Converged: the objective is noisy at the level of the integration
         * error, so near the minimum the step test on exact gradients
         * decides, not comparisons of f.  This point is the result. */
        w->stopped_by_step = 1;
        w->step = step;
        note_best(w, p, f, g, H, psim, 1);
        nlopt_force_stop(w->opt);
    } else {
        note_best(w, p, f, sens ? g : NULL, sens ? H : NULL, psim, 0);
    }
    so_sim_result_free(&sim);
    if (grad)
        for (int l = 0; l < n; l++) {
            double s = 0;
            for (int i = 0; i < n; i++) s += w->T[i * n + l] * g[i];
            grad[l] = s;
        }
    return f;
}

/* bounds as linear constraints in z: rows p_i - hi_i <= 0, lo_i - p_i <= 0 */
static void nl_bounds(unsigned mc, double *result, unsigned nz, const double *z, double *grad, void *data)
{
    worker *w = data;
    const pctx *c = w->c;
    const int n = (int)nz;
    double p[NF_MAX];
    z_to_p(w, z, p);
    int r = 0;
    for (int i = 0; i < n; i++) {
        if (!c->bounded[i]) continue;
        result[r] = p[i] - c->hi[i];
        result[r + 1] = c->lo[i] - p[i];
        if (grad)
            for (int l = 0; l < n; l++) {
                grad[r * n + l] = w->T[i * n + l];
                grad[(r + 1) * n + l] = -w->T[i * n + l];
            }
        r += 2;
    }
    (void)mc;
}

/* One local search from p_start at w->rtol; result in w->result_*. */
static void local_search(worker *w, const double *p_start, double step_stop, double xtol_p, int maxeval)
{
    const pctx *c = w->c;
    const so_passive_opts *o = c->o;
    const int n = c->nf;
    double p[NF_MAX];
    for (int i = 0; i < n; i++) {
        p[i] = p_start[i];
        if (c->bounded[i]) p[i] = fmin(c->hi[i], fmax(c->lo[i], p[i]));
    }
    /* the start with sensitivities: preconditioner (and NLopt's first
     * evaluation, from the cache) */
    double f, g[NF_MAX], H[NF_MAX * NF_MAX];
    so_sim_result sim;
    memset(&sim, 0, sizeof sim);
    w->grad_alg = so_passive_uses_gradient(o->algorithm);
    w->step_stop = step_stop;
    w->step = HUGE_VAL;
    w->stopped_by_step = 0;
    int cached = w->have_cache && (!w->keep_sim || w->cache_sim.traj.t);
    for (int i = 0; i < n && cached; i++)
        if (w->cache_p[i] != p[i]) cached = 0;
    if (cached) {
        /* a restart from the last point evaluated with sensitivities */
        f = w->cache_f;
        memcpy(g, w->cache_g, sizeof g);
        memcpy(H, w->cache_H, sizeof H);
    } else {
        if (evaluate(w, p, w->rtol, 1, &f, g, H, w->keep_sim ? &sim : NULL)) {
            w->failed = 1;
            w->nlopt_result = NLOPT_FAILURE;
            memcpy(w->result_p, p, sizeof p);
            w->result_f = HUGE_VAL;
            return;
        }
        set_cache(w, p, f, g, H, &sim);
        note_best(w, p, f, g, H, &sim, 0);
        so_sim_result_free(&sim);
    }

    const int alg = o->algorithm;
    const int full = takes_constraints(alg);
    memcpy(w->p0, p, sizeof p);
    make_transform(H, n, full, w->T);

    nlopt_opt opt = nlopt_create((nlopt_algorithm)alg, (unsigned)n);
    w->opt = opt;
    double z[NF_MAX] = {0}, zl[NF_MAX], zu[NF_MAX];
    nlopt_set_min_objective(opt, nl_objective, w);
    int nbound = 0;
    for (int i = 0; i < n; i++) nbound += c->bounded[i];
    if (full) {
        if (nbound) {
            double tol[2 * NF_MAX];
            for (int i = 0; i < 2 * NF_MAX; i++) tol[i] = 0.0;
            nlopt_add_inequality_mconstraint(opt, (unsigned)(2 * nbound), nl_bounds, w, tol);
        }
    } else {
        for (int i = 0; i < n; i++) {
            zl[i] = c->bounded[i] ? (c->lo[i] - p[i]) / w->T[i * n + i] : -HUGE_VAL;
            zu[i] = c->bounded[i] ? (c->hi[i] - p[i]) / w->T[i * n + i] : HUGE_VAL;
        }
        nlopt_set_lower_bounds(opt, zl);
        nlopt_set_upper_bounds(opt, zu);
    }
    /* a step of xtol_p in every p_i is at most this step in z */
    double tmax = 0;
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int l = 0; l < n; l++) s += fabs(w->T[i * n + l]);
        tmax = fmax(tmax, s);
    }
    nlopt_set_xtol_abs1(opt, xtol_p / tmax);
    nlopt_set_maxeval(opt, maxeval);
    if (!so_passive_uses_gradient(alg)) {
        /* in z the objective is about f* + |z - z*|^2 / 2 */
        double dz = fmax(0.5 * sqrt(2.0 * f), 10.0 * xtol_p / tmax);
        nlopt_set_initial_step1(opt, dz);
    }
    double fz = HUGE_VAL;
    nlopt_result nr = nlopt_optimize(opt, z, &fz);
    nlopt_destroy(opt);
    w->opt = NULL;
    w->nlopt_result = nr;
    memcpy(w->result_p, w->best_p, sizeof w->result_p);
    w->result_f = w->best_f;
}

/* Quasi-Newton steps on the exact gradient alone, from the best point:
 * p <- p - B^-1 g, B starting as the Gauss-Newton matrix and updated with
 * BFGS from the change in gradient (which adds the residual curvature the
 * Gauss-Newton matrix lacks when the fit is poor).  Coordinates held at a
 * bound by an outward gradient stay there.  NLopt's line searches compare
 * values of f, and near a minimum with a non-zero residual the integration
 * noise of f (about 1e-7 of f) exceeds the decrease that a step of 1e-4
 * rad/s makes, so they stall; these steps do not look at f.  The point
 * with the smallest Gauss-Newton step (the convergence measure) is the
 * result; w->stopped_by_step is set if it passes the test.  Returns the
 * number of steps taken. */
static int gauss_newton_refine(worker *w, double step_stop, int maxsteps, int reeval)
{
    const pctx *c = w->c;
    const int n = c->nf;
    double p[NF_MAX], g[NF_MAX], H[NF_MAX * NF_MAX], B[NF_MAX * NF_MAX], f;
    memcpy(p, w->best_p, sizeof p);
    int atb, taken = 0;
    if (reeval) {
        /* the best point again at this (new) tolerance, so that steps are
         * compared at one noise level */
        so_sim_result sim;
        memset(&sim, 0, sizeof sim);
        if (evaluate(w, p, w->rtol, 1, &f, g, H, w->keep_sim ? &sim : NULL)) return 0;
        note_best(w, p, f, g, H, &sim, 1);
        so_sim_result_free(&sim);
    }
    memcpy(g, w->best_g, sizeof g);
    memcpy(H, w->best_H, sizeof H);
    memcpy(B, H, sizeof B);
    double step = newton_step(c, p, g, H, &atb), best_step = step;
    for (int k = 0; k < maxsteps && best_step > step_stop && !cancelled(c); k++) {
        int idx[NF_MAX], nfr = 0;
        for (int i = 0; i < n; i++) {
            double tol = 1e-9 * fmax(1.0, fabs(c->hi[i] - c->lo[i]));
            int act = c->bounded[i] && ((p[i] >= c->hi[i] - tol && g[i] < 0) || (p[i] <= c->lo[i] + tol && g[i] > 0));
            if (!act) idx[nfr++] = i;
        }
        double A[NF_MAX * NF_MAX], b[NF_MAX], x[NF_MAX], pn[NF_MAX];
        for (int a = 0; a < nfr; a++) {
            b[a] = g[idx[a]];
            for (int bb = 0; bb < nfr; bb++) A[a * nfr + bb] = B[idx[a] * n + idx[bb]];
        }
        if (spd_solve(A, b, x, nfr)) break;
        memcpy(pn, p, sizeof pn);
        for (int a = 0; a < nfr; a++) {
            int i = idx[a];
            pn[i] = p[i] - x[a];
            if (c->bounded[i]) pn[i] = fmin(c->hi[i], fmax(c->lo[i], pn[i]));
        }
        double gn[NF_MAX], Hn[NF_MAX * NF_MAX];
        so_sim_result sim;
        memset(&sim, 0, sizeof sim);
        if (evaluate(w, pn, w->rtol, 1, &f, gn, Hn, w->keep_sim ? &sim : NULL)) break;
        taken++;
        double sn = newton_step(c, pn, gn, Hn, &atb);
        if (sn < best_step) {
            best_step = sn;
            note_best(w, pn, f, gn, Hn, &sim, 1);
        }
        so_sim_result_free(&sim);
        /* BFGS update of B with s = pn - p, y = gn - g */
        double sv[NF_MAX], yv[NF_MAX], Bs[NF_MAX], sBs = 0, ys = 0, ss = 0, yy = 0;
        for (int i = 0; i < n; i++) {
            sv[i] = pn[i] - p[i];
            yv[i] = gn[i] - g[i];
        }
        for (int i = 0; i < n; i++) {
            Bs[i] = 0;
            for (int j = 0; j < n; j++) Bs[i] += B[i * n + j] * sv[j];
            sBs += sv[i] * Bs[i];
            ys += yv[i] * sv[i];
            ss += sv[i] * sv[i];
            yy += yv[i] * yv[i];
        }
        if (ys > 1e-10 * sqrt(ss * yy) && sBs > 0)
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) B[i * n + j] += yv[i] * yv[j] / ys - Bs[i] * Bs[j] / sBs;
        memcpy(p, pn, sizeof p);
        memcpy(g, gn, sizeof g);
        step = sn;
    }
    w->step = best_step;
    if (best_step <= step_stop) w->stopped_by_step = 1;
    return taken;
}

static void worker_free(worker *w)
{
    so_sim_result_free(&w->cache_sim);
    so_sim_result_free(&w->best_sim);
}

/* ---- setup -------------------------------------------------------------- */

int so_passive_defaults(const so_model *m, so_passive_opts *o, so_error *err)
{
    memset(o, 0, sizeof *o);
    int hip = so_model_dof(m, "hip_angle"), knee = so_model_dof(m, "knee_angle");
    if (hip < 0 || knee < 0)
        return so_error_set(err, SO_EINPUT, "%s: the model needs hip_angle and knee_angle coordinates",
                            m->source);
    o->free[hip] = o->free[knee] = 1;
    o->weight[hip] = o->weight[knee] = 1.0;
    for (int i = 0; i < m->ndof; i++) {
        o->lower[i] = -1000.0 / DEG;
        o->upper[i] = 1000.0 / DEG;
    }
    o->algorithm = NLOPT_LD_SLSQP;
    o->global = SO_PASSIVE_GLOBAL_GRID;
    o->max_starts = 3;
    o->rtol_grid = 1e-3;
    o->rtol_coarse = 1e-6;
    o->rtol = 1e-8;
    o->xtol_coarse = 1e-4;
    o->xtol = 1e-7;
    o->minima_merge_tol = 0.02;
    o->threads = 2;
    o->set = 0;
    so_passive_resolve_defaults(o);
    return SO_OK;
}

void so_passive_resolve_defaults(so_passive_opts *o)
{
    int nf = 0;
    for (int i = 0; i < SO_MAX_DOF; i++) nf += o->free[i] != 0;
    const int grad = so_passive_uses_gradient(o->algorithm);
    if (!(o->set & SO_PASSIVE_SET_GRID)) o->grid = nf <= 3 ? 7 : 5;
    if (!(o->set & SO_PASSIVE_SET_MIN_STARTS)) o->min_starts = nf <= 2 ? 2 : 4;
    if (!(o->set & SO_PASSIVE_SET_MAXEVAL)) o->maxeval = grad ? 50 : 200;
    if (!(o->set & SO_PASSIVE_SET_STEP_TOL)) o->step_tol = grad ? 1e-5 : 2e-3;
}

/* Above this many rows the grid and the local searches sum the angle
 * error over a subsample of the rows instead of every row: every k-th row
 * and the last (so_swing_rows), k the smallest stride that leaves at most
 * this many.  The objective is a mean over the N rows (weight 1/N each,
 * plus end_weight on the last row); over the subsample each row weighs
 * the rows it stands for, half-way to its neighbours (k / N inside), and
 * the first and last rows their own half row more ((k + 1) / 2N): the
 * trapezoid rule of the same sum, so the two objectives differ by its
 * O(k^2 h^2) error and not by the endpoint terms of a plain mean over
 * fewer rows (which move the minimum by ~b (1/M - 1/N), b ~ 56 deg/s on
 * the built-in swing: 0.05 deg/s at 3201 rows, and cost the polish more
 * steps).  The polish, the result and its objective are
 * on every row, so the answer is the full objective's optimum; the cost of
 * the grid and local stages no longer grows with the rows.
 * so_passive_opts.all_rows switches it off.  Why 256 (1024 until session
 * 6): over a 0.41 s swing that is a row every 1.6 ms, denser than the
 * built-in 101 rows (4.1 ms) on which these stages find the basin and the
 * polish the answer; at 3201 rows (every 13th row) the subsampled and
 * every-row searches end 3.1e-6 rad/s apart, below the step test, and the
 * search at 3201 rows took 1.25x its time at 101 rows instead of 1.53x
 * (bench_passive_rows, same run). */
#define PASSIVE_SUB_ROWS 256

static int setup(const so_model *m, const so_traj *s, const so_passive_opts *o, pctx *c, so_error *err)
{
    memset(c, 0, sizeof *c);
    c->m = m;
    c->s = s;
    c->opt = *o;
    so_passive_resolve_defaults(&c->opt);
    o = c->o = &c->opt;
    if (!s || s->n < 2) return so_error_set(err, SO_EINPUT, "the passive search needs a swing with >= 2 samples");
    if (o->threads < 1 || o->threads > SO_PASSIVE_MAX_THREADS)
        return so_error_set(err, SO_EINPUT, "threads: %d (want 1..%d)", o->threads,
                            SO_PASSIVE_MAX_THREADS);
    if (s->ndof != m->ndof)
        return so_error_set(err, SO_EINPUT, "%s: swing has %d coordinates, model %s has %d", s->source, s->ndof,
                            m->name, m->ndof);
    for (int i = 0; i < m->ndof; i++) {
        if (!o->free[i]) continue;
        if (c->nf == NF_MAX)
            return so_error_set(err, SO_EINPUT, "at most %d free coordinates", NF_MAX);
        if (m->dof_kind[i] != SO_AXIS_ROT)
            return so_error_set(err, SO_EINPUT, "free coordinate '%s' is not a joint angle", m->dof_name[i]);
        c->fd[c->nf++] = i;
    }
    if (c->nf == 0) return so_error_set(err, SO_EINPUT, "no free coordinate: nothing to search");
    for (int i = 0; i < m->ndof; i++) {
        double wi = o->weight[i];
        if (!isfinite(wi) || wi < 0)
            return so_error_set(err, SO_EINPUT, "weight of '%s' must be finite and >= 0 (got %g)", m->dof_name[i],
                                wi);
        c->w[i] = wi;
        c->wsum += wi;
    }
    if (!(c->wsum > 0)) return so_error_set(err, SO_EINPUT, "all objective weights are zero");
    if (!isfinite(o->end_weight) || o->end_weight < 0)
        return so_error_set(err, SO_EINPUT, "end-of-swing weight must be finite and >= 0 (got %g)", o->end_weight);
    double u0[SO_MAX_DOF];
    so_swing_eval(s, s->t[0], NULL, u0, NULL);
    for (int j = 0; j < c->nf; j++) {
        int i = c->fd[j];
        c->data_p[j] = u0[i];
        if (!isfinite(o->lower[i]) || !isfinite(o->upper[i]))
            return so_error_set(err, SO_EINPUT, "bounds of '%s' must be finite", m->dof_name[i]);
        c->bounded[j] = o->lower[i] < o->upper[i];
        c->lo[j] = o->lower[i];
        c->hi[j] = o->upper[i];
        if (o->start_set[i] && !isfinite(o->start[i]))
            return so_error_set(err, SO_EINPUT, "start of '%s' is not finite", m->dof_name[i]);
    }
    if (o->global == SO_PASSIVE_GLOBAL_GRID)
        for (int j = 0; j < c->nf; j++)
            if (!c->bounded[j])
                return so_error_set(err, SO_EINPUT, "the grid search needs bounds lower < upper for '%s'",
                                    m->dof_name[c->fd[j]]);
    if (o->algorithm < 0 || o->algorithm >= NLOPT_NUM_ALGORITHMS)
        return so_error_set(err, SO_EINPUT, "unknown NLopt algorithm %d", o->algorithm);
    {
        const char *an = nlopt_algorithm_to_string((nlopt_algorithm)o->algorithm);
        if (!an || an[0] != 'L')
            return so_error_set(err, SO_EINPUT, "the local stage needs a local NLopt algorithm (LD_* or LN_*), not %s",
                                an ? an : "?");
    }
    if (o->global != SO_PASSIVE_GLOBAL_GRID && o->global != SO_PASSIVE_GLOBAL_NONE)
        return so_error_set(err, SO_EINPUT, "unknown global stage %d", (int)o->global);
    const double tols[3] = {o->rtol_grid, o->rtol_coarse, o->rtol};
    for (int k = 0; k < 3; k++)
        if (!(tols[k] > 0 && tols[k] < 0.1))
            return so_error_set(err, SO_EINPUT, "integration tolerances must be in (0, 0.1) (got %g)", tols[k]);
    if (!(o->xtol > 0) || !(o->xtol_coarse > 0) || !(o->step_tol > 0) || !(o->minima_merge_tol > 0))
        return so_error_set(err, SO_EINPUT, "step tolerances must be > 0");
    if (o->maxeval < 2)
        return so_error_set(err, SO_EINPUT, "maxeval must be >= 2 (got %d)", o->maxeval);
    c->grad = so_passive_uses_gradient(o->algorithm);
    c->step_tol = o->step_tol;
    c->maxeval = o->maxeval;
    if (o->grid < 2 || o->grid > 101)
        return so_error_set(err, SO_EINPUT, "grid points per coordinate must be 2..101 (got %d)", o->grid);
    if (o->max_starts < 1 || o->max_starts > SO_PASSIVE_MAX_MINIMA)
        return so_error_set(err, SO_EINPUT, "max-starts must be 1..%d (got %d)", SO_PASSIVE_MAX_MINIMA, o->max_starts);
    if (o->min_starts < 1 || o->min_starts > SO_PASSIVE_MAX_MINIMA)
        return so_error_set(err, SO_EINPUT, "starts must be 1..%d (got %d)", SO_PASSIVE_MAX_MINIMA, o->min_starts);

    so_sim_defaults(&c->base);
    c->base.drive = SO_DRIVE_ZERO;
    for (int i = 0; i < m->ndof; i++) {
        c->base.prescribed[i] = !o->free[i];
        c->base.passive[i] = o->free[i] != 0;
    }
    c->base.extra = o->extra;
    c->base.extra_user = o->extra_user;
    c->base.max_steps = 100000;
    for (int j = 0; j < c->nf; j++) c->base.sens_dof[j] = c->fd[j];
    /* the prescribed motion's interpolant, once for every simulation */
    int rc = so_swing_knots(s, &c->knots, NULL, err);
    c->base.knots = c->knots ? c->knots : s;
    c->search_rows = s;
    if (!rc && !o->all_rows && s->n > PASSIVE_SUB_ROWS) {
        /* the smallest stride that leaves at most PASSIVE_SUB_ROWS rows */
        int k = (s->n - 1) / (PASSIVE_SUB_ROWS - 1);
        if (k < 2) k = 2;
        int M = so_swing_rows_count(s->n, k);
        while (M > PASSIVE_SUB_ROWS) M = so_swing_rows_count(s->n, ++k);
        int *idx = malloc((size_t)M * sizeof *idx);
        c->sub_w = malloc((size_t)M * sizeof *c->sub_w);
        rc = idx && c->sub_w ? so_swing_rows(s, k, &c->sub, idx, err) : so_error_set(err, SO_EENV, "out of memory");
        /* row j stands for the rows half-way to its neighbours, and the
         * end rows for their own half row too: the trapezoid rule of the
         * full objective's sum over rows (weights sum to 1) */
        for (int j = 0; !rc && j < M; j++) {
            int a = idx[j > 0 ? j - 1 : 0], b = idx[j < M - 1 ? j + 1 : M - 1];
            c->sub_w[j] = (0.5 * (b - a) + (j == 0 || j == M - 1 ? 0.5 : 0.0)) / s->n;
        }
        free(idx);
        if (c->sub) c->search_rows = c->sub;
    }
    return rc;
}

/* so_passive's and so_passive_objective's set-up, undone */
static void setup_free(pctx *c)
{
    so_traj_delete(c->knots);
    so_traj_delete(c->sub);
    free(c->sub_w);
    c->knots = c->sub = NULL;
    c->sub_w = NULL;
}

/* ---- threads ------------------------------------------------------------ */

typedef struct grid_job {
    const pctx *c;
    int npts, first, stride;
    const int *dims;
    double *F;
    int sims;
    int ran;                     /* set when the job has run */
} grid_job;

static void grid_point(const pctx *c, const int *dims, int idx, double *p)
{
    for (int j = c->nf - 1; j >= 0; j--) {
        int k = idx % dims[j];
        idx /= dims[j];
        p[j] = c->lo[j] + (c->hi[j] - c->lo[j]) * k / (dims[j] - 1);
    }
}

static void *grid_run(void *arg)
{
    grid_job *g = arg;
    worker w;
    worker_init(&w, g->c, g->c->o->rtol_grid, 0);
    w.rows = g->c->search_rows;
    for (int idx = g->first; idx < g->npts; idx += g->stride) {
        double p[NF_MAX], f;
        grid_point(g->c, g->dims, idx, p);
        if (cancelled(g->c) || evaluate(&w, p, w.rtol, 0, &f, NULL, NULL, NULL)) f = HUGE_VAL;
        g->F[idx] = f;
    }
    g->sims = w.sims;
    g->ran = 1;
    return NULL;
}

typedef struct local_job {
    worker w;
    double start[NF_MAX];
    double step_stop, xtol;
    int maxeval;
    int ran;                     /* set when the search has run */
} local_job;

static void *local_run(void *arg)
{
    local_job *j = arg;
    local_search(&j->w, j->start, j->step_stop, j->xtol, j->maxeval);
    j->ran = 1;
    return NULL;
}

static int nthreads(const so_passive_opts *o)
{
    return o->threads;
}

int so_passive_busy_threads(const so_passive_opts *o)
{
    return o->global == SO_PASSIVE_GLOBAL_GRID && nthreads(o) > 1 ? nthreads(o) : 1;
}

/* A queue of njob jobs of `size` bytes each: every thread takes the next
 * job index until none is left. */
typedef struct job_queue {
    void *(*fn)(void *);
    char *jobs;
    size_t size;
    int njob, next;
    pthread_mutex_t mu;
} job_queue;

static void *queue_drain(void *arg)
{
    job_queue *q = arg;
    for (;;) {
        pthread_mutex_lock(&q->mu);
        int k = q->next < q->njob ? q->next++ : -1;
        pthread_mutex_unlock(&q->mu);
        if (k < 0) return NULL;
        q->fn(q->jobs + (size_t)k * q->size);
    }
}

/* Run every job, on up to nt threads (the caller's among them).  The
 * calling thread drains the queue too, so all jobs run even when no
 * thread can be started. */
static void run_parallel(void *(*fn)(void *), void *jobs, size_t size, int njob, int nt)
{
    job_queue q = {fn, jobs, size, njob, 0, PTHREAD_MUTEX_INITIALIZER};
    if (nt > njob) nt = njob;
    pthread_t *th = nt > 1 ? malloc((size_t)(nt - 1) * sizeof *th) : NULL;
    int started = 0;
    while (th && started < nt - 1 && pthread_create(&th[started], NULL, queue_drain, &q) == 0) started++;
    queue_drain(&q);
    for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
    free(th);
    pthread_mutex_destroy(&q.mu);
}

/* ---- the search --------------------------------------------------------- */

const char *so_passive_stop_words(const char *name, int stopped_by_step)
{
    static const struct { const char *name, *words; } tab[] = {
        {"SUCCESS", "NLopt reported success"},
        {"STOPVAL_REACHED", "the error reached the stop value"},
        {"FTOL_REACHED", "the change of the error fell below ftol"},
        {"XTOL_REACHED", "the change of the initial velocities fell below xtol"},
        {"MAXEVAL_REACHED", "the simulation budget (--maxeval) ran out"},
        {"MAXTIME_REACHED", "the time limit ran out"},
        {"ROUNDOFF_LIMITED", "integration noise stopped further progress (roundoff limited)"},
        {"FORCED_STOP", "the search was stopped (interrupted)"},
        {"FAILURE", "NLopt failed"},
        {"INVALID_ARGS", "NLopt rejected its arguments"},
        {"OUT_OF_MEMORY", "NLopt ran out of memory"},
    };
    if (stopped_by_step) return "the Gauss-Newton step fell below --step-tol";
    if (!name) return "no search ran";
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++)
        if (!strcmp(name, tab[i].name)) return tab[i].words;
    return name;
}

void so_passive_result_free(so_passive_result *res)
{
    if (!res) return;
    so_sim_result_free(&res->sim);
}

/* +1 if free coordinate i's value x lies on its upper bound, -1 on the
 * lower, 0 inside (or unbounded) */
static int on_bound(const pctx *c, int i, double x)
{
    double tol = 1e-9 * fmax(1.0, fabs(c->hi[i] - c->lo[i]));
    if (!c->bounded[i]) return 0;
    return x >= c->hi[i] - tol ? 1 : x <= c->lo[i] + tol ? -1 : 0;
}

/* projected Gauss-Newton step at the best point */
static double newton_step(const pctx *c, const double *p, const double *g, const double *H, int *at_bound)
{
    const int n = c->nf;
    int act[NF_MAX], idx[NF_MAX], nfree = 0;
    *at_bound = 0;
    for (int i = 0; i < n; i++) {
        int ob = on_bound(c, i, p[i]);
        act[i] = (ob > 0 && g[i] < 0) || (ob < 0 && g[i] > 0);
        if (ob) *at_bound = 1;
        if (!act[i]) idx[nfree++] = i;
    }
    if (nfree == 0) return 0.0;
    double A[NF_MAX * NF_MAX], b[NF_MAX], x[NF_MAX];
    for (int a = 0; a < nfree; a++) {
        b[a] = g[idx[a]];
        for (int bb = 0; bb < nfree; bb++) A[a * nfree + bb] = H[idx[a] * n + idx[bb]];
    }
    if (spd_solve(A, b, x, nfree)) return HUGE_VAL;
    double s = 0;
    for (int a = 0; a < nfree; a++) s = fmax(s, fabs(x[a]));
    return s;
}

/* so_passive, stage by stage. */

/* Stage 1a: f at every point of the grid (HUGE_VAL where the simulation
 * failed), on nt threads; the grid simulations are counted in res. */
static void grid_evaluate(const pctx *c, const int *dims, int npts, double *F, int nt, so_passive_result *res)
{
    /* a point no job evaluated counts as failed, never as a start */
    for (int idx = 0; idx < npts; idx++) F[idx] = HUGE_VAL;
    grid_job jobs[SO_PASSIVE_MAX_THREADS];
    int njob = nt < npts ? nt : npts;
    for (int k = 0; k < njob; k++)
        jobs[k] = (grid_job){.c = c, .npts = npts, .first = k, .stride = njob, .dims = dims, .F = F};
    run_parallel(grid_run, jobs, sizeof jobs[0], njob, njob);
    for (int k = 0; k < njob; k++) res->sim_grid += jobs[k].ran ? jobs[k].sims : 0;
    res->grid_points = npts;
}

/* Stage 1b: the starts of the local searches from the grid values (see
 * inside), best first, into starts[0..]; returns their count, or -1 when
 * out of memory. */
static int grid_pick_starts(const pctx *c, const int *dims, int npts, const double *F,
                            double (*starts)[NF_MAX + 1], so_passive_result *res)
{
    const so_passive_opts *o = c->o;
    const int nf = c->nf;
    int nstart = 0;
    if (npts < 1) return 0;
    /* Starts: the grid points lower than all their neighbours (diagonals
     * included), lowest first, at most max_starts; then, up to
     * min_starts, greedily the lowest remaining points that are not
     * neighbours of a start already taken (basins the coarse grid cannot
     * separate: with three free joints a 5-point grid hides some). */
    int *order = malloc((size_t)npts * sizeof *order), nfin = 0;
    int (*chosen)[NF_MAX] = malloc((size_t)(npts + 1) * sizeof *chosen);
    unsigned char *isminv = calloc((size_t)npts, 1);
    if (!order || !chosen || !isminv) {
        free(order);
        free(chosen);
        free(isminv);
        return -1;
    }
    for (int idx = 0; idx < npts; idx++) {
        if (!isfinite(F[idx])) continue;
        order[nfin++] = idx;
        int sub[NF_MAX], r = idx, ismin = 1;
        for (int j = nf - 1; j >= 0; j--) {
            sub[j] = r % dims[j];
            r /= dims[j];
        }
        int nnb = 1;
        for (int j = 0; j < nf; j++) nnb *= 3;
        for (int nb = 0; nb < nnb && ismin; nb++) {
            int t = nb, nidx = 0, self = 1, inside = 1;
            for (int j = 0; j < nf; j++) {
                int d = t % 3 - 1;
                t /= 3;
                if (d) self = 0;
                int sj = sub[j] + d;
                if (sj < 0 || sj >= dims[j]) inside = 0;
                nidx = nidx * dims[j] + sj;
            }
            if (self || !inside) continue;
            if (!(F[nidx] > F[idx])) ismin = 0;
        }
        isminv[idx] = (unsigned char)ismin;
        res->grid_minima += ismin;
    }
    /* insertion sort by F (npts is small) */
    for (int a1 = 1; a1 < nfin; a1++)
        for (int b1 = a1; b1 > 0 && F[order[b1]] < F[order[b1 - 1]]; b1--) {
            int t = order[b1];
            order[b1] = order[b1 - 1];
            order[b1 - 1] = t;
        }
    int maxs = o->max_starts;
    int mins = o->min_starts;
    if (mins > maxs) maxs = mins;
    for (int pass = 0; pass < 2; pass++)
        for (int a1 = 0; a1 < nfin && nstart < (pass ? mins : maxs); a1++) {
            int idx = order[a1], sub[NF_MAX] = {0}, r = idx;
            if (pass == 0 && !isminv[idx]) continue;
            if (pass == 1 && isminv[idx]) continue; /* taken, or left out by max_starts */
            for (int j = nf - 1; j >= 0; j--) {
                sub[j] = r % dims[j];
                r /= dims[j];
            }
            int near = 0;
            for (int k = 0; k < nstart && !near && pass == 1; k++) {
                int far = 0;
                for (int j = 0; j < nf; j++)
                    if (abs(sub[j] - chosen[k][j]) > 1) far = 1;
                near = !far;
            }
            if (near) continue;
            memcpy(chosen[nstart], sub, sizeof sub);
            starts[nstart][0] = F[idx];
            grid_point(c, dims, idx, &starts[nstart][1]);
            nstart++;
        }
    /* best first */
    for (int a1 = 1; a1 < nstart; a1++)
        for (int b1 = a1; b1 > 0 && starts[b1][0] < starts[b1 - 1][0]; b1--) {
            double t[NF_MAX + 1];
            memcpy(t, starts[b1], sizeof t);
            memcpy(starts[b1], starts[b1 - 1], sizeof t);
            memcpy(starts[b1 - 1], t, sizeof t);
        }
    free(isminv);
    free(order);
    free(chosen);
    return nstart;
}

/* Stage 1: the grid and the starts it gives ([f, p...], best first). */
static int grid_stage(const pctx *c, int nt, double wall0, double (**startsp)[NF_MAX + 1], int *nstartp,
                      so_passive_result *res, so_error *err)
{
    const so_passive_opts *o = c->o;
    const int nf = c->nf;
    int G = o->grid;
    int dims[NF_MAX], npts = 1;
    for (int j = 0; j < nf; j++) {
        dims[j] = G;
        npts *= G;
    }
    double *F = malloc((size_t)npts * sizeof *F);
    double (*starts)[NF_MAX + 1] = malloc((size_t)(npts + 1) * sizeof *starts);
    if (!F || !starts) {
        free(F);
        free(starts);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    grid_evaluate(c, dims, npts, F, nt, res);
    int nstart = grid_pick_starts(c, dims, npts, F, starts, res);
    free(F);
    if (nstart < 0) {
        free(starts);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    if (nstart == 0 && cancelled(c)) {
        /* interrupted before any grid point: start from the data */
        starts[0][0] = HUGE_VAL;
        for (int j = 0; j < nf; j++) starts[0][1 + j] = c->data_p[j];
        nstart = 1;
    } else if (nstart == 0) {
        free(starts);
        return so_error_set(err, SO_ENUMERIC, "every simulation of the %d-point grid failed", npts);
    }
    progress(o, "grid: %d simulations (rtol %g) in %.1f ms, %d grid minima, %d starts; best %.3f deg RMS",
             res->sim_grid, o->rtol_grid, 1e3 * (so_wall_seconds() - wall0), res->grid_minima, nstart,
             sqrt(starts[0][0]) * DEG);
    *startsp = starts;
    *nstartp = nstart;
    return SO_OK;
}

/* Stage 3 (of a search with a grid): add a local search's result to the
 * minima, merged with one closer than minima_merge_tol; 0 when the list
 * is full. */
static int add_minimum(const pctx *c, const worker *w, so_passive_result *res)
{
    const so_passive_opts *o = c->o;
    const int nf = c->nf;
    int hit = -1;
    for (int q = 0; q < res->local_minima; q++) {
        double d = 0;
        for (int j = 0; j < nf; j++) d = fmax(d, fabs(res->minima[q].p[c->fd[j]] - w->result_p[j]));
        if (d <= o->minima_merge_tol) hit = q;
    }
    if (hit < 0 && res->local_minima < SO_PASSIVE_MAX_MINIMA) {
        hit = res->local_minima++;
        res->minima[hit].objective = HUGE_VAL;
    }
    if (hit < 0) return 0;
    res->minima[hit].starts++;
    if (w->result_f < res->minima[hit].objective) {
        res->minima[hit].objective = w->result_f;
        for (int j = 0; j < nf; j++) res->minima[hit].p[c->fd[j]] = w->result_p[j];
    }
    return 1;
}

/* Stage 3: the minima best first. */
static void sort_minima(so_passive_result *res)
{
    /* best first */
    for (int a = 1; a < res->local_minima; a++)
        for (int b = a; b > 0 && res->minima[b].objective < res->minima[b - 1].objective; b--) {
            so_passive_minimum t = res->minima[b];
            res->minima[b] = res->minima[b - 1];
            res->minima[b - 1] = t;
        }
}

/* Stage 2: a local search at the coarse tolerance from every start, on nt
 * threads; their results become the minima (stage 3).  lfailed, lerr: the
 * first search that failed. */
static int local_stage(const pctx *c, int nt, double (*starts)[NF_MAX + 1], int nstart, so_passive_result *res,
                       int *lfailed, so_error *lerr, so_error *err)
{
    const so_passive_opts *o = c->o;
    const int nf = c->nf;
    local_job *jobs = calloc((size_t)nstart, sizeof *jobs);
    if (!jobs) return so_error_set(err, SO_EENV, "out of memory");
    for (int k = 0; k < nstart; k++) {
        worker_init(&jobs[k].w, c, o->rtol_coarse, 0);
        jobs[k].w.rows = c->search_rows;
        /* the local searches only bring the polish into the basin's
         * minimum (within --step-tol at --rtol-coarse); the polish, with
         * the sensitivities in the error test, decides convergence.  So
         * here the steps follow the state alone: 83-91 instead of 103-119
         * steps per simulation on the built-in swing, 21 % fewer
         * instructions in this stage */
        jobs[k].w.sens_loose = 1;
        memcpy(jobs[k].start, &starts[k][1], (size_t)nf * sizeof(double));
        jobs[k].step_stop = o->xtol_coarse;
        jobs[k].xtol = 0.1 * o->xtol_coarse;
        jobs[k].maxeval = c->maxeval;
    }
    run_parallel(local_run, jobs, sizeof jobs[0], nstart, nt);
    res->local_searches = nstart;
    for (int k = 0; k < nstart; k++) {
        worker *w = &jobs[k].w;
        res->sim_local += w->sims;
        res->sim_sens += w->sens_sims;
        if (w->failed && !*lfailed) {
            *lfailed = 1;
            *lerr = w->err;
        }
        /* only a search that ran to its end counts as a minimum */
        int usable = jobs[k].ran && !w->failed && isfinite(w->result_f);
        if (usable) usable = add_minimum(c, w, res);
        worker_free(w);
        if (usable)
            progress(o, "local search %d/%d (%s, rtol %g): %.4f deg RMS after %d simulations, stopped: %s", k + 1,
                     nstart, nlopt_algorithm_to_string((nlopt_algorithm)o->algorithm), o->rtol_coarse,
                     sqrt(w->result_f) * DEG, w->sims,
                     so_passive_stop_words(nlopt_result_to_string((nlopt_result)w->nlopt_result), w->stopped_by_step));
    }
    free(jobs);
    return SO_OK;
}

/* Stage 4: the polish of the best point at the fine tolerance (pw, set up
 * by the caller), with Gauss-Newton steps when NLopt stops short. */
static void polish_stage(const pctx *c, worker *pw, const double *polish_start, so_passive_result *res)
{
    const so_passive_opts *o = c->o;
    /* 3. polish the best at the fine tolerance */
    local_search(pw, polish_start, c->step_tol, o->xtol, c->maxeval);
    /* not after MAXEVAL/MAXTIME: a search that ran out of budget is
     * reported as such */
    if (!pw->stopped_by_step && !pw->failed && isfinite(pw->best_f) && pw->best_has_grad && !cancelled(c) &&
        pw->nlopt_result != NLOPT_MAXEVAL_REACHED && pw->nlopt_result != NLOPT_MAXTIME_REACHED) {
        progress(o, "polish: NLopt stopped (%s) short of the step test; quasi-Newton steps on the exact "
                    "gradient from its best point",
                 so_passive_stop_words(nlopt_result_to_string((nlopt_result)pw->nlopt_result), 0));
        res->gn_steps = gauss_newton_refine(pw, c->step_tol, 4, 0);
        if (!pw->stopped_by_step && !pw->failed) {
            /* stalled: the integration noise of the gradient is above the
             * test; it scales with the tolerance */
            pw->rtol = 0.1 * o->rtol;
            progress(o, "polish: the steps stalled at a Gauss-Newton step of %.2g rad/s; again at rtol %g", pw->step,
                     pw->rtol);
            res->gn_steps += gauss_newton_refine(pw, c->step_tol, 4, 1);
        }
    }
}

/* Stage 5: the result at the polished point (gradient, errors, the
 * simulation), whether it converged, and the note saying why not. */
static int finish(const pctx *c, worker *pw, int lfailed, const so_error *lerr, double wall0, double wall_polish,
                  so_passive_result *res, so_error *err)
{
    const so_passive_opts *o = c->o;
    const int nf = c->nf;
    res->rtol_final = pw->rtol;
    res->sim_polish = pw->sims;
    res->sim_sens += pw->sens_sims;
    res->nlopt_result = pw->nlopt_result;
    res->nlopt_result_name = nlopt_result_to_string((nlopt_result)pw->nlopt_result);
    if (o->global == SO_PASSIVE_GLOBAL_NONE) {
        res->local_searches = 1;
        res->local_minima = 1;
        res->minima[0].starts = 1;
        res->minima[0].objective = pw->best_f;
        for (int j = 0; j < nf; j++) res->minima[0].p[c->fd[j]] = pw->best_p[j];
    }
    res->simulations = res->sim_grid + res->sim_local + res->sim_polish;

    if (!isfinite(pw->best_f)) {
        worker_free(pw);
        res->wall_seconds = so_wall_seconds() - wall0;
        return so_error_set(err, SO_ENUMERIC, "the polish failed: %s", pw->err.msg);
    }
    /* gradient and Gauss-Newton matrix at the best point (derivative-free
     * searches did not compute them) */
    if (!pw->best_has_grad) {
        double f, g[NF_MAX], H[NF_MAX * NF_MAX];
        worker tw;
        worker_init(&tw, c, o->rtol, 0);
        if (!evaluate(&tw, pw->best_p, o->rtol, 1, &f, g, H, NULL)) {
            memcpy(pw->best_g, g, sizeof g);
            memcpy(pw->best_H, H, sizeof H);
            pw->best_has_grad = 1;
        }
        res->sim_polish += tw.sims;
        res->sim_sens += tw.sens_sims;
        res->simulations += tw.sims;
    }
    for (int j = 0; j < nf; j++) {
        res->init_u[c->fd[j]] = pw->best_p[j];
        res->gradient[c->fd[j]] = pw->best_has_grad ? pw->best_g[j] : NAN;
    }
    res->objective = pw->best_f;
    res->objective_rms = sqrt(pw->best_f);
    res->newton_step = pw->best_has_grad ? newton_step(c, pw->best_p, pw->best_g, pw->best_H, &res->at_bound) : NAN;
    res->at_bound = 0;
    for (int j = 0; j < nf; j++) {
        res->at_bound_dof[c->fd[j]] = on_bound(c, j, pw->best_p[j]);
        if (res->at_bound_dof[c->fd[j]]) res->at_bound = 1;
    }
    /* The best point's simulation, stored by the polish or (above
     * PASSIVE_STORE_ROWS) run again: the same simulation, so the same bits
     * as when it was found, rather than storing the trajectory and
     * sensitivities of every polish step (at a million rows, 0.4 GB each
     * and a record() per row). */
    if (pw->best_sim.traj.t) {
        res->sim = pw->best_sim;
        memset(&pw->best_sim, 0, sizeof pw->best_sim);
    } else {
        /* its objective was found with it: not summed again (a pass
         * over every row, 0.2 s at a million) */
        worker tw;
        worker_init(&tw, c, pw->best_rtol, 0);
        if (evaluate(&tw, pw->best_p, pw->best_rtol, pw->best_sens, NULL, NULL, NULL, &res->sim))
            memset(&res->sim, 0, sizeof res->sim);
    }
    worker_free(pw);
    so_sim_error(c->m, c->s, &res->sim, res->rms, res->max);

    int nlopt_ok = pw->nlopt_result > 0 && pw->nlopt_result != NLOPT_MAXEVAL_REACHED &&
                   pw->nlopt_result != NLOPT_MAXTIME_REACHED;
    if (pw->nlopt_result == NLOPT_ROUNDOFF_LIMITED || pw->stopped_by_step) nlopt_ok = 1;
    res->stopped_by_step = pw->stopped_by_step;
    int step_ok = res->newton_step <= c->step_tol;
    res->step_tol = c->step_tol;
    res->interrupted = cancelled(c);
    res->converged = nlopt_ok && step_ok && !pw->failed && !res->interrupted;
    if (res->interrupted)
        snprintf(res->note, sizeof res->note,
                 "interrupted by a signal after %d simulations: the best point found so far",
                 res->simulations);
    else if (pw->failed)
        snprintf(res->note, sizeof res->note, "a simulation failed during the polish: %.200s", pw->err.msg);
    else if (!nlopt_ok)
        snprintf(res->note, sizeof res->note, "NLopt stopped with %s after %d simulations",
                 res->nlopt_result_name, pw->sims);
    else if (!step_ok)
        snprintf(res->note, sizeof res->note,
                 "NLopt reported %s but the Gauss-Newton step at the best point is %.3g rad/s (> %.3g)",
                 res->nlopt_result_name, res->newton_step, c->step_tol);
    else if (lfailed)
        snprintf(res->note, sizeof res->note, "a local search from the grid failed (%.150s); the others agree",
                 lerr->msg);
    progress(o, "polish (rtol %g): %.5f deg RMS after %d simulations in %.1f ms, stopped: %s, Gauss-Newton step "
                "%.2g rad/s",
             o->rtol, res->objective_rms * DEG, res->sim_polish, 1e3 * (so_wall_seconds() - wall_polish),
             so_passive_stop_words(res->nlopt_result_name, res->stopped_by_step), res->newton_step);
    res->wall_seconds = so_wall_seconds() - wall0;
    so_profile_mark("passive: result");
    if (res->interrupted)
        return so_error_set(err, SO_EINTERRUPT, "the passive search was %s", res->note);
    if (!res->converged)
        return so_error_set(err, SO_ENUMERIC, "the passive search did not converge: %s", res->note);
    return SO_OK;
}

/* Up to this many rows the polish stores every simulation it runs (a
 * record() per row, cheaper than one more simulation); above it, storing
 * would cost more than simulating the best point once more at the end
 * (finish), which gives the same bits. */
#define PASSIVE_STORE_ROWS 1024

static int passive_run(pctx *cp, const so_passive_opts *o, so_passive_result *res, double wall0, so_error *err);

int so_passive(const so_model *m, const so_traj *swing, const so_passive_opts *o, so_passive_result *res,
               so_error *err)
{
    double wall0 = so_wall_seconds();
    memset(res, 0, sizeof *res);
    res->nlopt_result = NLOPT_FAILURE;
    res->nlopt_result_name = "none";
    pctx c;
    atomic_int stop = 0;
    int rc = setup(m, swing, o, &c, err);
    if (!rc) {
        so_profile_mark("passive: setup");
        c.stop = &stop;
        rc = passive_run(&c, o, res, wall0, err);
    }
    setup_free(&c);
    return rc;
}

/* so_passive after the set-up */
static int passive_run(pctx *cp, const so_passive_opts *o, so_passive_result *res, double wall0, so_error *err)
{
    pctx c = *cp;
    int rc;
    const int nf = c.nf;
    res->nfree = nf;
    res->search_rows = c.search_rows->n;
    for (int j = 0; j < nf; j++) {
        res->free_dof[j] = c.fd[j];
        res->data_u[c.fd[j]] = c.data_p[j];
    }
    const int nt = nthreads(o);

    /* 1. starts: from the grid, or the one given */
    double (*starts)[NF_MAX + 1] = NULL;  /* [f, p...] */
    int nstart = 0;
    if (o->global == SO_PASSIVE_GLOBAL_GRID) {
        if ((rc = grid_stage(&c, nt, wall0, &starts, &nstart, res, err))) return rc;
        so_profile_mark("passive: grid");
    } else {
        starts = malloc(sizeof *starts);
        if (!starts) return so_error_set(err, SO_EENV, "out of memory");
        starts[0][0] = 0;
        for (int j = 0; j < nf; j++)
            starts[0][1 + j] = o->start_set[c.fd[j]] ? o->start[c.fd[j]] : c.data_p[j];
        nstart = 1;
    }

    /* 2, 3. local searches at the coarse tolerance and their minima
     * (skipped without a global stage: the polish is the one local
     * search; and when cancelled: the best grid point goes straight to
     * the polish, which stops after evaluating it) */
    double polish_start[NF_MAX];
    so_error lerr = {0};
    int lfailed = 0;
    for (int j = 0; j < nf; j++) polish_start[j] = starts[0][1 + j];
    if (o->global == SO_PASSIVE_GLOBAL_GRID && !cancelled(&c)) {
        rc = local_stage(&c, nt, starts, nstart, res, &lfailed, &lerr, err);
        if (!rc && res->local_minima == 0)
            rc = so_error_set(err, SO_ENUMERIC, "every local search failed: %s", lerr.msg);
        if (rc) {
            free(starts);
            res->wall_seconds = so_wall_seconds() - wall0;
            return rc;
        }
        sort_minima(res);
        for (int j = 0; j < nf; j++) polish_start[j] = res->minima[0].p[c.fd[j]];
        so_profile_mark("passive: local searches");
    }
    free(starts);

    /* 4. polish the best at the fine tolerance, 5. the result; from here
     * on one thread computes */
    if (o->serial && so_passive_busy_threads(o) > 1) o->serial(o->serial_user);
    double wall_polish = so_wall_seconds();
    worker pw;
    worker_init(&pw, &c, o->rtol, c.s->n <= PASSIVE_STORE_ROWS);
    polish_stage(&c, &pw, polish_start, res);
    so_profile_mark("passive: polish");
    return finish(&c, &pw, lfailed, &lerr, wall0, wall_polish, res, err);
}

int so_passive_objective(const so_model *m, const so_traj *swing, const so_passive_opts *o, const double *p,
                         double *f, double *grad, double *H, so_sim_result *sim, so_error *err)
{
    pctx c;
    atomic_int stop = 0;
    int rc = setup(m, swing, o, &c, err);
    if (rc) {
        setup_free(&c);
        return rc;
    }
    c.stop = &stop;
    worker w;
    worker_init(&w, &c, o->rtol, 0);
    double pf[NF_MAX], g[NF_MAX], HH[NF_MAX * NF_MAX];
    for (int j = 0; j < c.nf; j++) pf[j] = p[c.fd[j]];
    int sens = grad != NULL || H != NULL;
    so_sim_result r;
    rc = evaluate(&w, pf, o->rtol, sens, f, g, HH, &r);
    setup_free(&c);
    if (rc) {
        if (err) *err = w.err;
        return rc;
    }
    if (grad)
        for (int j = 0; j < c.nf; j++) grad[j] = g[j];
    if (H)
        for (int j = 0; j < c.nf * c.nf; j++) H[j] = HH[j];
    if (sim) *sim = r;
    else so_sim_result_free(&r);
    return SO_OK;
}
