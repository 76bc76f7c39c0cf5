/* Forward simulation: conservation of energy, sensitivities against
 * central differences. */
#include "swingopt/dynamics.h"
#include "swingopt/simulate.h"
#include "swingopt/swing.h"
#include "swingopt/traj.h"

#include <string.h>
#include "../tap.h"

/* The whole leg free in gravity, no torques, from a fixed state. */
static void free_fall(so_sim_opts *o, double *q0, double *u0, double t1, int nout, double rtol, double atol)
{
    static const double q[6] = {0, 1.0, 0.1, 0.4, -0.8, 0.1}, u[6] = {1.3, 0.2, -0.5, 3.0, -4.0, 2.0};
    memcpy(q0, q, sizeof q);
    memcpy(u0, u, sizeof u);
    so_sim_defaults(o);
    o->drive = SO_DRIVE_ZERO;
    o->q0 = q0;
    o->u0 = u0;
    o->t0 = 0;
    o->t1 = t1;
    o->nout = nout;
    o->rtol = rtol;
    o->atol = atol;
}

static void test_energy(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_data *d = so_data_create(m);
    /* the whole leg free in gravity, no torques: T + V is constant */
    double q0[6], u0[6];
    so_sim_opts o;
    free_fall(&o, q0, u0, 1.0, 51, 1e-12, 1e-12);
    so_sim_result r;
    int rc = so_simulate(m, NULL, &o, &r, &err);
    if (!tap_ok(rc == 0, "free fall of the leg integrates (%s)", rc ? err.msg : "ok")) return;
    double ke, pe, e0, drift = 0, emag;
    so_energy(m, d, q0, u0, &ke, &pe);
    e0 = ke + pe;
    emag = fabs(ke) + fabs(pe);
    for (int k = 0; k < r.traj.n; k++) {
        so_energy(m, d, r.traj.q + 6 * k, r.traj.u + 6 * k, &ke, &pe);
        drift = fmax(drift, fabs(ke + pe - e0) / emag);
    }
    tap_ok(drift < 1e-8, "energy drift of a free passive swing over 1 s at rtol 1e-12: %.3g (< 1e-8)", drift);
    /* the COM falls freely: x_com(t) linear, y_com parabolic */
    double c0[3], v0[3], a0[3], c1[3];
    double zero[6] = {0};
    so_com_motion(m, d, q0, u0, zero, c0, v0, a0);
    so_body_com(m, d, r.traj.q, 0, c1); /* exercise the API */
    double cN[3];
    so_com_motion(m, d, r.traj.q + 6 * (r.traj.n - 1), r.traj.u + 6 * (r.traj.n - 1), zero, cN, v0, a0);
    double vx0, vy0, tmp[3];
    so_com_motion(m, d, q0, u0, zero, tmp, v0, a0);
    vx0 = v0[0];
    vy0 = v0[1];
    TAP_NEAR(cN[0], c0[0] + vx0 * 1.0, 1e-9, "free fall: COM x after 1 s (m)");
    TAP_NEAR(cN[1], c0[1] + vy0 * 1.0 - 0.5 * 9.81, 1e-9, "free fall: COM y after 1 s (m)");
    so_sim_result_free(&r);
    so_data_free(d);
    so_model_free(m);
}

/* planar = 0: the same leg through the 3-D algorithms, whose
 * sensitivities and Newton matrix come from complex step (the planar
 * model's from the real tangent, dynamics/tangent.h) */
static void test_sensitivity(int planar)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    if (!planar) m->planar = m->planar_root = 0;
    const char *how = planar ? "planar, real tangent" : "3-D, complex step";
    /* pelvis fixed in space (all free but simulated as a fixed-base leg
     * through large initial state only): here everything free, p = initial
     * hip and knee speed */
    double q0[6] = {0, 0.9, 0.0, -0.2, -0.7, -0.2}, u0[6] = {1.2, 0.0, 0.0, 2.5, -1.0, 0.5};
    so_sim_opts o;
    so_sim_defaults(&o);
    o.drive = SO_DRIVE_ZERO;
    o.q0 = q0;
    o.u0 = u0;
    o.t1 = 0.4;
    o.nout = 21;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    o.nsens = 2;
    o.sens_dof[0] = 3;
    o.sens_dof[1] = 4;
    so_sim_result r;
    int rc = so_simulate(m, NULL, &o, &r, &err);
    if (!tap_ok(rc == 0, "simulation with sensitivities, %s (%s)", how, rc ? err.msg : "ok")) return;
    double emax = 0, smax = 0;
    for (int j = 0; j < 2; j++) {
        double h = 1e-5, up[6], um[6];
        memcpy(up, u0, sizeof up);
        memcpy(um, u0, sizeof um);
        up[3 + j] += h;
        um[3 + j] -= h;
        so_sim_opts o2 = o;
        o2.nsens = 0;
        so_sim_result rp, rm;
        o2.u0 = up;
        so_simulate(m, NULL, &o2, &rp, &err);
        o2.u0 = um;
        so_simulate(m, NULL, &o2, &rm, &err);
        for (int k = 0; k < r.traj.n; k++)
            for (int i = 0; i < 6; i++) {
                double fd = (rp.traj.q[6 * k + i] - rm.traj.q[6 * k + i]) / (2 * h);
                double s = r.dq_dp[(k * 2 + j) * 6 + i];
                emax = fmax(emax, fabs(fd - s));
                smax = fmax(smax, fabs(s));
            }
        so_sim_result_free(&rp);
        so_sim_result_free(&rm);
    }
    tap_ok(emax < 1e-6 * fmax(1, smax),
           "CVODES sensitivities dq/du0 vs central differences, %s: max diff %.3g (scale %.3g)", how, emax, smax);
    /* dq/du0 = t + O(t^2): at the first output (t = 0.02 s) within 10 % */
    TAP_NEAR(r.dq_dp[(1 * 2 + 0) * 6 + 3], r.traj.t[1], 0.1 * r.traj.t[1],
             "dq_hip/du_hip(0) ~ t at the first output");
    /* sens_unstored: the same integration (sensitivities in the error
     * test), so the same trajectory to the bit, without dq_dp, du_dp */
    {
        so_sim_opts o3 = o;
        o3.sens_unstored = 1;
        so_sim_result r3;
        rc = so_simulate(m, NULL, &o3, &r3, &err);
        size_t nq = (size_t)r.traj.n * 6;
        int same = rc == 0 && r3.traj.n == r.traj.n && r3.steps == r.steps &&
                   !memcmp(r3.traj.t, r.traj.t, (size_t)r.traj.n * sizeof(double)) &&
                   !memcmp(r3.traj.q, r.traj.q, nq * sizeof(double)) &&
                   !memcmp(r3.traj.u, r.traj.u, nq * sizeof(double)) &&
                   !memcmp(r3.traj.udot, r.traj.udot, nq * sizeof(double)) &&
                   !memcmp(r3.traj.tau, r.traj.tau, nq * sizeof(double));
        tap_ok(same && r3.nsens == 0 && !r3.dq_dp && !r3.du_dp,
               "sensitivities integrated but not stored: the same %d outputs bit for bit (%ld steps), "
               "no dq_dp/du_dp (rc %d)", r3.traj.n, (long)r3.steps, rc);
        /* and without sensitivities at all the steps differ (else the
         * test above would not tell the two apart) */
        so_sim_opts o4 = o;
        o4.nsens = 0;
        so_sim_result r4;
        rc = so_simulate(m, NULL, &o4, &r4, &err);
        tap_ok(rc == 0 && (r4.steps != r.steps || memcmp(r4.traj.q, r.traj.q, nq * sizeof(double))),
               "without sensitivities the integration differs (%ld vs %ld steps)", (long)r4.steps,
               (long)r.steps);
        if (!rc) so_sim_result_free(&r4);
        so_sim_result_free(&r3);
    }
    /* sens_errcon_off (the passive search's local stage): at rtol 1e-6
     * the steps follow the state alone, so there are fewer of them, and
     * the uncontrolled sensitivities still agree with the rtol-1e-10
     * reference above to the coarse tolerance's order (the bound is 20
     * times rtol of the sensitivities' scale); with the error test on,
     * the same set-up takes more steps */
    {
        so_sim_opts oc = o;
        oc.rtol = 1e-6;
        oc.atol = 1e-8;
        so_sim_result ron, roff;
        int rc_on = so_simulate(m, NULL, &oc, &ron, &err);
        oc.sens_errcon_off = 1;
        int rc_off = so_simulate(m, NULL, &oc, &roff, &err);
        double eoff = 0, eon = 0, sc = 0;
        for (size_t k = 0; !rc_on && !rc_off && k < (size_t)r.traj.n * 2 * 6; k++) {
            eoff = fmax(eoff, fabs(roff.dq_dp[k] - r.dq_dp[k]));
            eon = fmax(eon, fabs(ron.dq_dp[k] - r.dq_dp[k]));
            sc = fmax(sc, fabs(r.dq_dp[k]));
        }
        tap_ok(!rc_on && !rc_off && roff.steps < ron.steps && eoff < 2e-5 * fmax(1, sc),
               "sensitivities outside the error test, %s, rtol 1e-6: %ld steps (in it: %ld), dq/du0 within "
               "%.3g of the rtol-1e-10 reference (in it: %.3g; scale %.3g)",
               how, (long)roff.steps, (long)ron.steps, eoff, eon, sc);
        if (!rc_on) so_sim_result_free(&ron);
        if (!rc_off) so_sim_result_free(&roff);
    }
    so_sim_result_free(&r);
    so_model_free(m);
}

/* Issue 17 item 1: outputs from the dense output.  A passive swing with
 * pelvis and ankle prescribed, on the built-in swing resampled at 4001
 * rows (many outputs per CVODES step: the Taylor path) and at its own 101
 * rows (one CVodeGetDky per output); both integrate the same motion to
 * rtol 1e-10, so at the common times they agree to the integration error
 * (bound 1e-7 rad, against hip and knee excursions of about 1 rad).  The
 * sample callback gets exactly what the stored trajectory holds. */
typedef struct seen {
    int n, bad;
    const so_sim_result *ref;
    const int *fi;
    int nf;
} seen;

static void on_sample(int k, int nout, int row, double t, const double *y, const double *const *yS,
                      void *user)
{
    (void)yS;
    seen *s = user;
    s->n++;
    const so_traj *tr = &s->ref->traj;
    if (k >= tr->n || nout != tr->n || row != k || t != tr->t[k]) {
        s->bad++;
        return;
    }
    for (int f = 0; f < s->nf; f++)
        if (y[f] != tr->q[(size_t)k * tr->ndof + s->fi[f]] || y[s->nf + f] != tr->u[(size_t)k * tr->ndof + s->fi[f]])
            s->bad++;
}

static void test_dense_output(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!tap_ok(m && !so_swing_default(m, &s, &err), "default model and swing (%s)", err.msg)) return;
    const int R = 4001, nd = m->ndof;
    so_traj dense;
    so_traj_alloc(&dense, R, nd, 0);
    for (int k = 0; k < R; k++) {
        dense.t[k] = k == R - 1 ? s->t[s->n - 1] : s->t[0] + (s->t[s->n - 1] - s->t[0]) * k / (R - 1);
        so_swing_eval(s, dense.t[k], dense.q + (size_t)k * nd, dense.u + (size_t)k * nd, dense.udot + (size_t)k * nd);
    }
    so_sim_opts o;
    so_sim_defaults(&o);
    o.drive = SO_DRIVE_ZERO;
    int fi[SO_MAX_DOF], nf = 0;
    for (int i = 0; i < nd; i++) {
        int hk = !strcmp(m->dof_name[i], "hip_angle") || !strcmp(m->dof_name[i], "knee_angle");
        o.prescribed[i] = !hk;
        o.passive[i] = hk;
        if (hk) fi[nf++] = i;
    }
    o.rtol = 1e-10;
    o.atol = 1e-12;
    so_sim_result a, b;
    int rc1 = so_simulate(m, &dense, &o, &a, &err);
    int rc2 = so_simulate(m, s, &o, &b, &err);
    if (!tap_ok(!rc1 && !rc2 && a.traj.n == R && b.traj.n == s->n, "4001- and 101-row simulations (%s)",
                err.msg))
        return;
    double dmax = 0;
    int common = 0;
    for (int k = 0; k < s->n; k++) {
        int j = 40 * k; /* 4001 = 40 * 100 + 1 rows: the same times */
        if (fabs(a.traj.t[j] - b.traj.t[k]) > 1e-12) continue;
        common++;
        for (int f = 0; f < nf; f++)
            dmax = fmax(dmax, fabs(a.traj.q[(size_t)j * nd + fi[f]] - b.traj.q[(size_t)k * nd + fi[f]]));
    }
    tap_ok(common == s->n && dmax < 1e-7,
           "hip and knee at 4001 rows (%ld steps) vs 101 rows (%ld steps), %d common times: max diff %.3g rad (< 1e-7)",
           a.steps, b.steps, common, dmax);
    seen sn = {0, 0, &a, fi, nf};
    so_sim_opts oc = o;
    oc.sample = on_sample;
    oc.sample_user = &sn;
    so_sim_result c;
    int rc3 = so_simulate(m, &dense, &oc, &c, &err);
    tap_ok(!rc3 && sn.n == R && !sn.bad && c.traj.n == 0 && !c.traj.q,
           "the sample callback gets every output time and exactly the stored state (%d calls, %d differences)",
           sn.n, sn.bad);
    so_sim_result_free(&a);
    so_sim_result_free(&b);
    so_sim_result_free(&c);
    so_traj_free(&dense);
    so_traj_delete(s);
    so_model_free(m);
}

/* Tolerances the machine cannot meet (rtol below the unit roundoff):
 * CVODES stops with CV_TOO_MUCH_ACC and its scale factor; so_simulate
 * scales the tolerances by it and says so; honourable ones are kept. */
static void test_tolerance_adjust(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    double q0[6], u0[6];
    so_sim_opts o;
    free_fall(&o, q0, u0, 0.01, 3, 1e-18, 1e-20);
    so_sim_result r;
    int rc = so_simulate(m, NULL, &o, &r, &err);
    tap_ok(rc == 0 && r.tol_adjusted == 1, "rtol 1e-18: integrated with tolerances scaled up (rc %d, %s)", rc,
           rc ? err.msg : "ok");
    /* scaled until CVODES's test U ||y||_WRMS <= 1 holds: rtol >= U / 2 at least */
    tap_ok(r.rtol_used >= 1.1e-16 && r.rtol_used < 1e-13 && r.atol_used / r.rtol_used > 0.99e-2 &&
               r.atol_used / r.rtol_used < 1.01e-2,
           "... to rtol %.3g, atol %.3g (same ratio as asked, rtol >= U/2, below SO_RTOL_MIN)", r.rtol_used,
           r.atol_used);
    so_sim_result_free(&r);
    o.rtol = 1e-13;
    o.atol = 1e-15;
    rc = so_simulate(m, NULL, &o, &r, &err);
    tap_ok(rc == 0 && r.tol_adjusted == 0 && r.rtol_used == 1e-13 && r.atol_used == 1e-15,
           "rtol 1e-13, atol 1e-15 (the least the options take) are kept as they are (rc %d)", rc);
    so_sim_result_free(&r);
    so_model_free(m);
}

int main(void)
{
    test_tolerance_adjust();
    test_energy();
    test_sensitivity(1);
    test_sensitivity(0);
    test_dense_output();
    return tap_done();
}
