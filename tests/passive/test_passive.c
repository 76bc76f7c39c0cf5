/* The passive search: the knee ligament's closed-form partials, the
 * sensitivity gradient of the objective against central differences, and
 * recovery of known initial velocities from a passive swing fed back as
 * data (hip and knee; with the ligament; with a free ankle). */
#include "swingopt/ligament.h"
#include "swingopt/passive.h"
#include "../tap.h"
#include "passive_util.h"

#include <nlopt.h>

#define DEG (180.0 / M_PI)

static so_model *model;
static so_traj *base;

/* d tau/dq, d tau/du of the closed form against central differences, and
 * the moment at the limit against its definition. */
static void test_ligament(void)
{
    so_error err = {0};
    so_ligament l[2];
    so_ligament_knee_default(model, &l[0], &err);
    so_ligament_knee_riener(model, &l[1], &err);
    const char *name[2] = {"Anderson-Pandy knee", "Riener-Edrich knee"};
    for (int k = 0; k < 2; k++) {
        double worst = 0, scale = 0;
        for (double q = -2.0; q <= 0.3; q += 0.05)
            for (double u = -8; u <= 8; u += 4) {
                double dq, du, h = 1e-6;
                so_ligament_torque(&l[k], q, u, &dq, &du);
                double fq = (so_ligament_torque(&l[k], q + h, u, NULL, NULL) -
                             so_ligament_torque(&l[k], q - h, u, NULL, NULL)) / (2 * h);
                double fu = (so_ligament_torque(&l[k], q, u + h, NULL, NULL) -
                             so_ligament_torque(&l[k], q, u - h, NULL, NULL)) / (2 * h);
                worst = fmax(worst, fmax(fabs(dq - fq) / (1 + fabs(fq)), fabs(du - fu) / (1 + fabs(fu))));
                scale = fmax(scale, fabs(fq));
            }
        tap_ok(worst < 1e-6, "%s: closed-form partials vs central differences, q -2..0.3 rad, u -8..8 rad/s: "
                             "worst relative difference %.2g (< 1e-6; largest stiffness %.3g N m/rad)",
               name[k], worst, scale);
    }
    /* at the hyperextension limit, at rest: -k_upper (the flexion stop adds
     * 11.03 exp(-11.33 * 2.53) = 6e-12 N m) */
    TAP_NEAR(so_ligament_torque(&l[0], l[0].upper, 0.0, NULL, NULL), -6.09, 1e-9,
             "Anderson-Pandy knee moment at 7.45 deg hyperextension, at rest (N m)");
    /* Riener & Edrich: exp(2.220 - 0.150 phi) N m at phi = 10 deg flexion */
    TAP_NEAR(-so_ligament_torque(&l[1], -10.0 / DEG, 0.0, NULL, NULL), exp(2.220 - 1.50), 1e-12,
             "Riener-Edrich term at 10 deg knee flexion: exp(2.220 - 0.150 * 10) N m");
    /* damping */
    TAP_NEAR(so_ligament_torque(&l[0], -0.5, 3.0, NULL, NULL) - so_ligament_torque(&l[0], -0.5, 0.0, NULL, NULL),
             -0.3, 1e-12, "damping moment at 3 rad/s, 0.1 N m s/rad (N m)");
    /* so_ligament_extra adds at the knee, partials on the diagonal */
    so_ligaments set = {.n = 1, .ndof = model->ndof};
    set.lig[0] = l[0];
    double q[SO_MAX_DOF] = {0}, u[SO_MAX_DOF] = {0}, tau[SO_MAX_DOF], J[2][SO_MAX_DOF * SO_MAX_DOF];
    int knee = so_model_dof(model, "knee_angle"), n = model->ndof;
    q[knee] = 0.15;
    u[knee] = 2.0;
    for (int i = 0; i < n; i++) tau[i] = 1.0;
    memset(J, 0, sizeof J);
    so_ligament_extra(0.0, q, u, tau, J[0], J[1], &set);
    double dq, du, t = so_ligament_torque(&l[0], 0.15, 2.0, &dq, &du);
    int others = 1;
    for (int i = 0; i < n; i++) {
        if (i != knee && tau[i] != 1.0) others = 0;
        for (int j = 0; j < n; j++)
            if ((i != knee || j != knee) && (J[0][i * n + j] != 0 || J[1][i * n + j] != 0)) others = 0;
    }
    tap_ok(others && tau[knee] == 1.0 + t && J[0][knee * n + knee] == dq && J[1][knee * n + knee] == du,
           "so_ligament_extra adds %.4g N m and the partials (%.4g, %.4g) at knee_angle only", t, dq, du);
    so_ligament bad = l[0];
    bad.damping = -1;
    tap_ok(so_ligament_check(model, &bad, &err) == SO_EINPUT && strstr(err.msg, "damping"),
           "negative damping is rejected: %s", err.msg);
}

/* df/dp from the forward sensitivities against central differences of f. */
static void gradient_case(const char *what, so_passive_opts *o, const double *p)
{
    so_error err = {0};
    int nf = 0, fd[SO_MAX_DOF];
    for (int i = 0; i < model->ndof; i++)
        if (o->free[i]) fd[nf++] = i;
    o->rtol = 1e-11;
    double f, g[SO_MAX_DOF], H[SO_PASSIVE_MAX_FREE * SO_PASSIVE_MAX_FREE];
    int rc = so_passive_objective(model, base, o, p, &f, g, H, NULL, &err);
    if (!tap_ok(rc == 0, "%s: objective with sensitivities (%s)", what, rc ? err.msg : "ok")) return;
    /* h = 1e-3 rad/s: truncation error f''' h^2 / 6 ~ 2e-7 (f''' ~ 1
     * rad^2 s^3/rad^3 here); the integration noise of f at rtol 1e-11 is
     * ~1e-11 of f, 2e-12 / h = 2e-9 in the difference quotient */
    double h = 1e-3, worst = 0, gmax = 0;
    for (int j = 0; j < nf; j++) {
        double pp[SO_MAX_DOF], pm[SO_MAX_DOF], fp, fm;
        memcpy(pp, p, sizeof pp);
        memcpy(pm, p, sizeof pm);
        pp[fd[j]] += h;
        pm[fd[j]] -= h;
        so_passive_objective(model, base, o, pp, &fp, NULL, NULL, NULL, &err);
        so_passive_objective(model, base, o, pm, &fm, NULL, NULL, NULL, &err);
        double cd = (fp - fm) / (2 * h);
        worst = fmax(worst, fabs(cd - g[j]));
        gmax = fmax(gmax, fabs(g[j]));
    }
    tap_ok(worst <= 1e-5 * gmax, "%s: sensitivity gradient vs central differences (h = 1e-3 rad/s): max "
                                 "difference %.3g, |g| %.3g (relative %.2g < 1e-5)",
           what, worst, gmax, worst / gmax);
    int spd = 1;
    for (int a = 0; a < nf; a++) {
        if (!(H[a * nf + a] > 0)) spd = 0;
        for (int b = 0; b < nf; b++)
            if (fabs(H[a * nf + b] - H[b * nf + a]) > 1e-14 * fabs(H[a * nf + a])) spd = 0;
    }
    if (nf == 2) spd = spd && H[0] * H[3] - H[1] * H[2] > 0;
    tap_ok(spd, "%s: Gauss-Newton matrix symmetric positive definite (diagonal %.4g, %.4g)", what, H[0],
           H[nf + 1]);
}

static void test_gradient(void)
{
    so_error err = {0};
    so_passive_opts o;
    so_passive_defaults(model, &o, &err);
    double p[SO_MAX_DOF] = {0};
    int hip = so_model_dof(model, "hip_angle"), knee = so_model_dof(model, "knee_angle"),
        ankle = so_model_dof(model, "ankle_angle");
    p[hip] = 2.5;
    p[knee] = -5.0;
    gradient_case("hip, knee free", &o, p);
    o.end_weight = 2.0;
    o.weight[hip] = 0.5;
    gradient_case("weights 0.5/1 and end-of-swing term 2", &o, p);
    so_passive_defaults(model, &o, &err);
    so_ligaments set = {.n = 1, .ndof = model->ndof};
    so_ligament_knee_default(model, &set.lig[0], &err);
    set.lig[0].upper = -0.1; /* acts during the swing's late extension */
    o.extra = so_ligament_extra;
    o.extra_user = &set;
    gradient_case("knee ligament (limit -5.7 deg, so it acts)", &o, p);
    so_passive_defaults(model, &o, &err);
    o.free[ankle] = 1;
    o.weight[ankle] = 1;
    p[ankle] = -1.0;
    gradient_case("hip, knee, ankle free", &o, p);
}

static void recovery_case(const char *what, const int *free, const double *p_true, so_extra_fn extra,
                          void *user)
{
    so_error err = {0};
    so_traj *s = recovery_swing(model, base, free, p_true, extra, user, &err);
    if (!tap_ok(s != NULL, "%s: recovery data simulated (%s)", what, s ? "ok" : err.msg)) return;
    so_passive_opts o;
    so_passive_defaults(model, &o, &err);
    for (int i = 0; i < model->ndof; i++) {
        o.free[i] = free[i];
        o.weight[i] = free[i];
    }
    o.extra = extra;
    o.extra_user = user;
    so_passive_result r;
    int rc = so_passive(model, s, &o, &r, &err);
    tap_ok(rc == 0 && r.converged, "%s: search converged (%s; %d simulations, Gauss-Newton step %.2g rad/s)",
           what, rc ? err.msg : "ok", r.simulations, r.newton_step);
    double worst = 0, emax = 0;
    char buf[256] = "";
    for (int i = 0; i < model->ndof; i++)
        if (free[i]) {
            worst = fmax(worst, fabs(r.init_u[i] - p_true[i]));
            emax = fmax(emax, r.rms[i]);
            char one[64];
            snprintf(one, sizeof one, " %s %.7f (true %.4f)", model->dof_name[i], r.init_u[i], p_true[i]);
            strncat(buf, one, sizeof buf - strlen(buf) - 1);
        }
    tap_ok(worst < 1e-4, "%s: initial velocities recovered to %.2g rad/s (< 1e-4):%s", what, worst, buf);
    tap_ok(emax * DEG < 1e-3, "%s: RMS angle error at the recovered point %.2g deg (~0: < 1e-3)", what,
           emax * DEG);
    tap_ok(r.local_minima >= 1 && r.local_searches >= 1 && r.minima[0].starts >= 1,
           "%s: %d local searches, %d distinct local minima reported", what, r.local_searches, r.local_minima);
    so_passive_result_free(&r);
    so_traj_delete(s);
}

static void test_recovery(void)
{
    int hip = so_model_dof(model, "hip_angle"), knee = so_model_dof(model, "knee_angle"),
        ankle = so_model_dof(model, "ankle_angle");
    int free[SO_MAX_DOF] = {0};
    double p[SO_MAX_DOF] = {0};
    free[hip] = free[knee] = 1;
    /* not the data's initial velocities, and not a grid point */
    p[hip] = 2.8;
    p[knee] = -5.5;
    recovery_case("recovery, hip and knee", free, p, NULL, NULL);
    so_error err = {0};
    so_ligaments set = {.n = 1, .ndof = model->ndof};
    so_ligament_knee_default(model, &set.lig[0], &err);
    p[hip] = 3.3;
    p[knee] = -6.0;
    recovery_case("recovery with the knee ligament", free, p, so_ligament_extra, &set);
    free[ankle] = 1;
    p[hip] = 2.8;
    p[knee] = -5.5;
    p[ankle] = -1.0;
    recovery_case("recovery, hip, knee and ankle", free, p, NULL, NULL);
}

/* Options the search must refuse. */
static void test_bad_options(void)
{
    so_error err = {0};
    so_passive_opts o;
    so_passive_result r;
    so_passive_defaults(model, &o, &err);
    memset(o.free, 0, sizeof o.free);
    tap_ok(so_passive(model, base, &o, &r, &err) == SO_EINPUT, "no free coordinate: %s", err.msg);
    so_passive_defaults(model, &o, &err);
    o.algorithm = NLOPT_GN_DIRECT;
    tap_ok(so_passive(model, base, &o, &r, &err) == SO_EINPUT, "global NLopt algorithm as local stage: %s",
           err.msg);
    so_passive_defaults(model, &o, &err);
    o.free[0] = 1;
    tap_ok(so_passive(model, base, &o, &r, &err) == SO_EINPUT, "a free translation: %s", err.msg);
    so_passive_defaults(model, &o, &err);
    o.rtol = 0;
    tap_ok(so_passive(model, base, &o, &r, &err) == SO_EINPUT, "rtol 0: %s", err.msg);
    so_passive_defaults(model, &o, &err);
    o.weight[3] = -1;
    tap_ok(so_passive(model, base, &o, &r, &err) == SO_EINPUT, "negative weight: %s", err.msg);
    so_passive_defaults(model, &o, &err);
    o.lower[3] = o.upper[3] = 0;
    tap_ok(so_passive(model, base, &o, &r, &err) == SO_EINPUT, "grid without bounds: %s", err.msg);
    /* weights the option parser refuses (above SO_WEIGHT_MAX) reach the
     * library from C: the objective overflows (w * end_w * e^2 = inf for
     * any error above 1e-154 rad) and that is a numerical failure that
     * names what was tried, never a result */
    so_passive_defaults(model, &o, &err);
    o.weight[3] = 1.7e308;
    o.weight[4] = 0;
    o.end_weight = 1e300;
    o.global = SO_PASSIVE_GLOBAL_NONE;
    so_error_clear(&err);
    int rc = so_passive(model, base, &o, &r, &err);
    tap_ok(rc == SO_ENUMERIC && strstr(err.msg, "the objective is not finite (inf") &&
               strstr(err.msg, "at initial velocities hip_angle="),
           "an overflowing objective is a numerical failure: %s", err.msg);
    if (rc == SO_OK || rc == SO_ENUMERIC) so_passive_result_free(&r);
}

/* The built-in swing resampled at R rows from its own interpolant. */
static so_traj *resampled(int R)
{
    so_traj *r = traj_new(R, base->ndof);
    double t0 = base->t[0], t1 = base->t[base->n - 1];
    const int nd = base->ndof;
    for (int k = 0; k < R; k++) {
        r->t[k] = k == R - 1 ? t1 : t0 + (t1 - t0) * k / (R - 1);
        so_swing_eval(base, r->t[k], r->q + (size_t)k * nd, r->u + (size_t)k * nd, r->udot + (size_t)k * nd);
    }
    so_traj_label(r, model);
    return r;
}

/* Issue 17 item 1: the same swing at 101, 201 and 3201 rows.  Resampled
 * at 100 k + 1 rows from the 101-row quintic interpolant, every case has
 * the same prescribed motion to SO_SWING_KNOT_REL (a quintic Hermite
 * reproduces the quintic of each original interval, and the knots thin
 * until it misses the rows by that much), so only the objective's
 * quadrature changes:
 * f_N = (1/N) sum_k e(t_k)^2, a Riemann sum whose endpoint terms make it
 * differ from the time average by c/N + O(1/N^2).  Hence the answer moves
 * with N as u_N = u_inf + b/N + O(1/N^2) (observed u_101 - u_3201 = -0.56
 * deg/s), and the 1/N extrapolations from (101, 3201) and (201, 3201)
 * must agree: to the 1/N^2 term, |b| / 101^2 = 0.0055 deg/s for |b| = 56
 * deg/s (b from the observed difference), plus twice the search's step
 * test (1e-5 rad/s = 6e-4 deg/s) amplified by the extrapolation (x2 for
 * 201).  Tolerance 0.02 deg/s.  And the answers themselves within 1 deg/s
 * (0.5 %) of each other. */
static void test_rows(void)
{
    static const int R[3] = {101, 201, 3201};
    double u[3][2], p0[SO_MAX_DOF] = {0};
    long steps[3] = {0};
    int ok = 1;
    for (int c = 0; c < 3; c++) {
        so_traj *s = resampled(R[c]);
        so_passive_opts o;
        so_error err = {0};
        so_passive_defaults(model, &o, &err);
        so_passive_result res;
        int rc = so_passive(model, s, &o, &res, &err);
        ok = ok && rc == SO_OK;
        u[c][0] = res.init_u[res.free_dof[0]] * DEG;
        u[c][1] = res.init_u[res.free_dof[1]] * DEG;
        tap_ok(rc == SO_OK, "%d rows: converged (%s), hip %.4f knee %.4f deg/s", R[c], err.msg, u[c][0], u[c][1]);
        if (c == 0) memcpy(p0, res.init_u, sizeof p0);
        /* the work of one polish simulation (rtol 1e-8, sensitivities) at
         * the 101-row answer */
        double f, g[SO_MAX_DOF], H[SO_MAX_DOF * SO_MAX_DOF];
        so_sim_result sim;
        if (so_passive_objective(model, s, &o, p0, &f, g, H, &sim, &err) == SO_OK) {
            steps[c] = sim.steps;
            so_sim_result_free(&sim);
        }
        so_passive_result_free(&res);
        so_traj_delete(s);
    }
    /* Issue 17 item 1: the integrator takes the steps the dynamics need,
     * whatever the rows.  The knots of the prescribed motion thin until
     * their interpolant misses the rows by SO_SWING_KNOT_REL, so 201 and
     * 3201 rows of the same motion end with about as many knots as 101
     * (every 2nd of 101, 8.2 ms apart).  Measured 288, 296 and 285 steps.
     * With every row a knot (the previous so_swing_knots on these rows)
     * the third derivative of the prescribed motion jumped at every row,
     * each jump cost CVODES an error-test failure and its order, and one
     * simulation took 580 steps at 101 rows and 1219 at 201.  Bound: 1.25 x
     * the 101-row count. */
    tap_ok(steps[0] > 0 && steps[1] <= 1.25 * steps[0] && steps[2] <= 1.25 * steps[0],
           "one polish simulation: %ld, %ld and %ld integrator steps at 101, 201 and 3201 rows (each <= 1.25 x "
           "the first)", steps[0], steps[1], steps[2]);
    if (!ok) return;
    for (int j = 0; j < 2; j++) {
        double lim[2];
        for (int c = 0; c < 2; c++) {
            double w = (1.0 / R[2]) / (1.0 / R[c] - 1.0 / R[2]);
            lim[c] = u[2][j] + (u[2][j] - u[c][j]) * w;
        }
        tap_ok(fabs(lim[0] - lim[1]) < 0.02 && fabs(u[0][j] - u[2][j]) < 1.0,
               "%s: the answer moves with the rows as the quadrature's 1/N: limits %.4f (101, 3201) and %.4f "
               "(201, 3201) deg/s agree within 0.02; 101 vs 3201 rows %.3f deg/s apart (< 1)",
               j ? "knee" : "hip", lim[0], lim[1], fabs(u[0][j] - u[2][j]));
    }
}

/* Issue 17 item 1: above 256 rows the grid and local stages sum the
 * error over a subsample (every 13th row of 3201 and the last: 247 rows), the polish
 * over every row.  Against a search on every row in every stage
 * (all_rows), the answer is the same minimum of the same full objective:
 * each polish stops when its Gauss-Newton step, the distance to that
 * minimum of the quadratic model, is below step_tol (1e-5 rad/s), so the
 * two lie within 2 step_tol of each other, plus what the integration
 * noise of the gradient at rtol 1e-8 moves the minimum (the fits here
 * agree to about 1e-7 rad/s): tolerance 2.5e-5 rad/s.  Their objectives,
 * both on every row at rtol 1e-8, agree to the integration noise of f
 * (about 1e-7 of f, observed 2e-8: two simulations at points 5e-6
 * rad/s apart; f being flat at the minimum, the distance itself changes
 * it by ~H dp^2 / f ~ 1e-9): tolerance 1e-6 relative.  And the subsample
 * was used (247 rows) or not (3201). */
static void test_subsample(void)
{
    so_traj *s = resampled(3201);
    so_passive_result res[2];
    int rc[2];
    for (int c = 0; c < 2; c++) {
        so_passive_opts o;
        so_error err = {0};
        so_passive_defaults(model, &o, &err);
        o.all_rows = c;
        rc[c] = so_passive(model, s, &o, &res[c], &err);
        tap_ok(rc[c] == SO_OK, "3201 rows, %s: converged (%s) after %d simulations", c ? "every row" : "subsample",
               err.msg, res[c].simulations);
    }
    if (rc[0] == SO_OK && rc[1] == SO_OK) {
        double dmax = 0;
        for (int j = 0; j < res[0].nfree; j++) {
            int i = res[0].free_dof[j];
            dmax = fmax(dmax, fabs(res[0].init_u[i] - res[1].init_u[i]));
        }
        tap_ok(dmax < 2.5e-5, "subsampled and every-row search: the same answer, %.3g rad/s apart (< 2.5e-5)", dmax);
        double rel = fabs(res[0].objective - res[1].objective) / res[1].objective;
        tap_ok(rel < 1e-6, "the same objective on every row: %.10g vs %.10g rad^2 (rel %.2g < 1e-6)",
               res[0].objective, res[1].objective, rel);
        tap_ok(res[0].search_rows == 247 && res[1].search_rows == 3201,
               "the grid and local stages summed over %d rows (every 13th and the last), with all_rows over %d",
               res[0].search_rows, res[1].search_rows);
    }
    so_passive_result_free(&res[0]);
    so_passive_result_free(&res[1]);
    so_traj_delete(s);
}

int main(void)
{
    so_error err = {0};
    model = so_model_default(&err);
    if (!model || so_swing_default(model, &base, &err)) {
        tap_ok(0, "default model and swing: %s", err.msg);
        return tap_done();
    }
    test_ligament();
    test_gradient();
    test_recovery();
    test_bad_options();
    test_rows();
    test_subsample();
    so_traj_delete(base);
    so_model_free(model);
    return tap_done();
}
