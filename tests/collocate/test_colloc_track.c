/* Collocation against inverse dynamics.
 *
 * 1. With a very high tracking weight and both end states fixed to the
 *    data, the optimal torques are the inverse-dynamics torques of the data.
 *    On the analytic swing (no corners in its accelerations) at W = 1e10:
 *    the remaining difference has two parts, both from the finite W
 *    (linearise tau = tau_ID + M e'' for an angle error e: minimising
 *    int (tau_ID + M e'')^2 + W e^2 gives M^2 e'''' + W e = -M tau_ID''):
 *      - in the interior e ~ -M tau_ID'' / W, so tau - tau_ID ~ M^2 tau_ID''''/W,
 *        O(1/W);
 *      - at a fixed end e(0) = e'(0) = 0 forces a boundary layer of width
 *        l = (M^2/W)^(1/4) (~2 ms at W = 1e10, M ~ 0.5 kg m^2) carrying
 *        tau - tau_ID ~ M tau_ID''/sqrt(W), O(W^-1/2).
 *    Hence the tolerances: 1% of the peak torque anywhere (boundary
 *    layers), 0.2% in the interior (10%..90% of the swing), and a fall by
 *    at least 3x per decade of W from 1e8 to 1e10.  The discretisation
 *    error of Hermite-Simpson at N = 101 (h = 4 ms) is far smaller at the
 *    nodes; the midpoint accelerations carry O(h^2) ~ 0.1% of the peak.
 *    (With an end free the optimum has zero torque there, the natural
 *    boundary condition, at any W: no agreement is possible at a free end.)
 * 2. As W falls the torques shrink and the tracking error grows
 *    (monotonically), down to W = 0: zero torque, a passive swing.
 * 3. The real trial (data/opensim-gait10dof, prepared like swingopt prepare) solves
 *    and its forward check agrees. */
#include "../tap.h"
#include "smooth_swing.h"
#include "swingopt/collocate.h"
#include "swingopt/motion.h"
#include "swingopt/prepare.h"

static void id_diff(const so_colloc_result *r, int dof, double *all, double *interior, double *peak)
{
    *all = *interior = *peak = 0;
    double T = r->traj.t[r->traj.n - 1] - r->traj.t[0];
    for (int p = 0; p < r->traj.n; p++) {
        size_t k = (size_t)p * r->traj.ndof + dof;
        double d = fabs(r->traj.tau[k] - r->tau_id[k]);
        *all = fmax(*all, d);
        double x = (r->traj.t[p] - r->traj.t[0]) / T;
        if (x >= 0.1 && x <= 0.9) *interior = fmax(*interior, d);
        *peak = fmax(*peak, fabs(r->tau_id[k]));
    }
}

int main(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *smooth = smooth_swing(2001);
    if (!m || !smooth) {
        tap_ok(0, "model / analytic swing: %s", err.msg);
        return tap_done();
    }
    const int hip = so_model_dof(m, "hip_angle"), knee = so_model_dof(m, "knee_angle");
    const int dofs[2] = {hip, knee};
    const char *names[2] = {"hip", "knee"};

    /* 1. high W, both ends fixed */
    double prev[2] = {0, 0};
    const double Ws[3] = {1e8, 1e9, 1e10};
    for (int w = 0; w < 3; w++) {
        so_colloc_opts o;
        so_colloc_defaults(&o);
        o.nodes = 101;
        o.track_weight = Ws[w];
        o.fix_initial = o.fix_final = 1;
        so_colloc_result r;
        int rc = so_collocate(m, smooth, &o, &r, &err);
        tap_ok(rc == SO_OK, "analytic swing, W = %g, fixed ends: converged (%s, %d iterations) %s", Ws[w],
               r.ipopt_message, r.iterations, rc ? err.msg : "");
        for (int j = 0; j < 2; j++) {
            double all, in, peak;
            id_diff(&r, dofs[j], &all, &in, &peak);
            if (w == 2) {
                tap_ok(all <= 0.01 * peak, "W = 1e10: %s torque = inverse dynamics within 1%% of the peak "
                       "at every point (max diff %.3f N m, peak %.1f N m)", names[j], all, peak);
                tap_ok(in <= 0.002 * peak, "W = 1e10: %s, interior points within 0.2%% of the peak "
                       "(max diff %.4f N m)", names[j], in);
            }
            if (w > 0)
                tap_ok(all * 3 <= prev[j], "%s: max |tau - tau_ID| falls >= 3x from W = %g to %g "
                       "(%.3f -> %.3f N m)", names[j], Ws[w - 1], Ws[w], prev[j], all);
            prev[j] = all;
        }
        so_colloc_result_free(&r);
    }
    /* the same on the trapezoidal scheme, interior only (its end
     * accelerations are only loosely tied to the motion) */
    {
        so_colloc_opts o;
        so_colloc_defaults(&o);
        o.nodes = 101;
        o.scheme = SO_COLLOC_TRAPEZOIDAL;
        o.track_weight = 1e10;
        o.fix_initial = o.fix_final = 1;
        so_colloc_result r;
        int rc = so_collocate(m, smooth, &o, &r, &err);
        for (int j = 0; j < 2; j++) {
            double all, in, peak;
            id_diff(&r, dofs[j], &all, &in, &peak);
            tap_ok(rc == SO_OK && in <= 0.002 * peak, "trapezoidal, W = 1e10: %s interior within 0.2%% "
                   "of the peak (%.4f N m of %.1f)", names[j], in, peak);
        }
        so_colloc_result_free(&r);
    }

    /* 2. W sweep on the default data, default (free) ends */
    so_traj *data = NULL;
    if (so_swing_default(m, &data, &err)) {
        tap_ok(0, "default swing: %s", err.msg);
        return tap_done();
    }
    const double sweep[6] = {0, 1e2, 1e4, 1e6, 1e8, 1e10};
    double trms_prev = -1, arms_prev = 1e300;
    for (int w = 0; w < 6; w++) {
        so_colloc_opts o;
        so_colloc_defaults(&o);
        o.nodes = 101;
        o.track_weight = sweep[w];
        so_colloc_result r;
        int rc = so_collocate(m, data, &o, &r, &err);
        double trms = hypot(r.torque_rms[hip], r.torque_rms[knee]);
        double arms = hypot(r.rms_error_deg[hip], r.rms_error_deg[knee]);
        tap_ok(rc == SO_OK, "default swing, W = %g: converged in %d iterations; torque RMS hip %.3f knee "
               "%.3f N m, angle RMS hip %.4f knee %.4f deg", sweep[w], r.iterations, r.torque_rms[hip],
               r.torque_rms[knee], r.rms_error_deg[hip], r.rms_error_deg[knee]);
        if (w == 0)
            tap_ok(r.peak_torque[hip] < 1e-3 && r.peak_torque[knee] < 1e-3,
                   "W = 0: no torque at all (peak %.1e, %.1e N m): a passive swing", r.peak_torque[hip],
                   r.peak_torque[knee]);
        else
            tap_ok(trms > trms_prev && arms < arms_prev,
                   "W %g -> %g: torque RMS grows (%.3f -> %.3f N m), angle RMS falls (%.4f -> %.4f deg)",
                   sweep[w - 1], sweep[w], trms_prev, trms, arms_prev, arms);
        trms_prev = trms;
        arms_prev = arms;
        so_colloc_result_free(&r);
    }

    /* 3. the real trial */
    const char *shared = tap_env("SWINGOPT_SHARED_DATA", "data");
    char kin[4096], grf[4096];
    snprintf(kin, sizeof kin, "%s/opensim-gait10dof/subject01_walk_IK.mot", shared);
    snprintf(grf, sizeof grf, "%s/opensim-gait10dof/subject01_walk_grf.mot", shared);
    so_motion *mk = NULL, *mg = NULL;
    so_error e2 = {0};
    if (so_motion_read(kin, NULL, &mk, &e2) || so_motion_read(grf, NULL, &mg, &e2)) {
        tap_skip("real trial not available (SWINGOPT_SHARED_DATA)");
    } else {
        so_prepare_opts po;
        so_prepare_opts_default(&po);
        so_prepare_result pr;
        int rc = so_prepare(m, mk, mg, &po, &pr, &e2);
        if (rc) {
            tap_ok(0, "prepare the real trial: %s", e2.msg);
        } else {
            so_colloc_opts o;
            so_colloc_defaults(&o);
            o.nodes = 101;
            o.track_weight = 1e6;
            so_colloc_result r;
            rc = so_collocate(m, pr.swing, &o, &r, &e2);
            tap_ok(rc == SO_OK, "real trial, W = 1e6: converged in %d iterations (torque RMS hip %.2f knee "
                   "%.2f N m; angle RMS %.3f, %.3f deg) %s", r.iterations, r.torque_rms[hip], r.torque_rms[knee],
                   r.rms_error_deg[hip], r.rms_error_deg[knee], rc ? e2.msg : "");
            so_colloc_check chk;
            rc = so_colloc_verify(m, pr.swing, &r, 0, 0, &chk, &e2);
            tap_ok(rc == SO_OK && chk.max_dev < 1e-3, "real trial: forward simulation reproduces the "
                   "collocation (max deviation %.2e deg)", chk.max_dev);
            so_colloc_result_free(&r);
            so_prepare_result_free(&pr);
        }
    }
    so_motion_free(mk);
    so_motion_free(mg);
    so_traj_delete(data);
    so_traj_delete(smooth);
    so_model_free(m);
    return tap_done();
}
