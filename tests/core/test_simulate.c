/* Forward simulation: conservation of energy, sensitivities against
 * central differences. */
#include "swingopt/dynamics.h"
#include "swingopt/simulate.h"
#include "../tap.h"

static void test_energy(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_data *d = so_data_create(m);
    /* the whole leg free in gravity, no torques: T + V is constant */
    double q0[6] = {0, 1.0, 0.1, 0.4, -0.8, 0.1}, u0[6] = {1.3, 0.2, -0.5, 3.0, -4.0, 2.0};
    so_sim_opts o;
    so_sim_defaults(&o);
    o.drive = SO_DRIVE_ZERO;
    o.q0 = q0;
    o.u0 = u0;
    o.t0 = 0;
    o.t1 = 1.0;
    o.nout = 51;
    o.rtol = 1e-12;
    o.atol = 1e-12;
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

static void test_sensitivity(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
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
    if (!tap_ok(rc == 0, "simulation with sensitivities (%s)", rc ? err.msg : "ok")) return;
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
    tap_ok(emax < 1e-6 * fmax(1, smax), "CVODES sensitivities dq/du0 vs central differences: max diff %.3g (scale %.3g)",
           emax, smax);
    /* dq/du0 = t + O(t^2): at the first output (t = 0.02 s) within 10 % */
    TAP_NEAR(r.dq_dp[(1 * 2 + 0) * 6 + 3], r.traj.t[1], 0.1 * r.traj.t[1],
             "dq_hip/du_hip(0) ~ t at the first output");
    so_sim_result_free(&r);
    so_model_free(m);
}

int main(void)
{
    test_energy();
    test_sensitivity();
    return tap_done();
}
