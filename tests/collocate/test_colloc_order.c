/* Is the collocation solution physical?  CVODES (rtol 1e-11) integrates
 * the free joints driven by the collocation torques, interpolated as the
 * scheme implies (piecewise linear / piecewise quadratic), and must
 * reproduce the collocation trajectory to the scheme's discretisation
 * error: O(h^2) for trapezoidal, O(h^4) for Hermite-Simpson.  The observed
 * order log(dev(N1)/dev(N2)) / log(h1/h2) over N = 25, 51, 101, 201 must be
 * 2 +- 0.25 and 4 +- 0.5 on the analytic swing.  (On the built-in swing,
 * whose accelerations have corners at the data samples and landmarks, the
 * Hermite-Simpson order is erratic - the corners fall at nodes or
 * midpoints depending on N - so there only the size of the deviation is
 * checked.)  Also: the interpolants meet the solution at its points. */
#include "../tap.h"
#include "smooth_swing.h"
#include "swingopt/collocate.h"
#include "swingopt/ligament.h"

static double run(const so_model *m, const so_traj *s, so_colloc_scheme sch, int N,
                  const so_ligaments *lig, so_colloc_result *keep)
{
    so_error err = {0};
    so_colloc_opts o;
    so_colloc_defaults(&o);
    o.nodes = N;
    o.scheme = sch;
    o.track_weight = 1e4;
    o.ligaments = lig;
    so_colloc_result r;
    int rc = so_collocate(m, s, &o, &r, &err);
    so_colloc_check c;
    int rc2 = rc ? rc : so_colloc_verify(m, s, &r, 0, 0, &c, &err);
    if (rc || rc2) {
        tap_ok(0, "%s N=%d: %s", so_colloc_scheme_name(sch), N, err.msg);
        so_colloc_result_free(&r);
        return NAN;
    }
    if (keep) *keep = r;
    else so_colloc_result_free(&r);
    return c.max_dev;
}

int main(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *smooth = smooth_swing(2001), *data = NULL;
    if (!m || !smooth || so_swing_default(m, &data, &err)) {
        tap_ok(0, "model / swings: %s", err.msg);
        return tap_done();
    }
    const int Ns[4] = {25, 51, 101, 201};
    for (int sch = 0; sch < 2; sch++) {
        double want = sch == SO_COLLOC_TRAPEZOIDAL ? 2.0 : 4.0, tol = sch == SO_COLLOC_TRAPEZOIDAL ? 0.25 : 0.5;
        double dev[4];
        for (int k = 0; k < 4; k++) dev[k] = run(m, smooth, (so_colloc_scheme)sch, Ns[k], NULL, NULL);
        for (int k = 1; k < 4; k++) {
            double order = log(dev[k - 1] / dev[k]) / log((Ns[k] - 1.0) / (Ns[k - 1] - 1.0));
            tap_ok(fabs(order - want) <= tol, "%s, analytic swing: N %d -> %d, deviation %.3e -> %.3e deg, "
                   "order %.2f (want %.0f +- %.2f)", so_colloc_scheme_name(sch), Ns[k - 1], Ns[k], dev[k - 1],
                   dev[k], order, want, tol);
        }
    }
    /* default data: sizes only (bounds ~3x the observed values) */
    double dtr = run(m, data, SO_COLLOC_TRAPEZOIDAL, 101, NULL, NULL);
    double dhs = run(m, data, SO_COLLOC_HERMITE_SIMPSON, 101, NULL, NULL);
    tap_ok(dtr < 0.08, "built-in swing, trapezoidal N=101: forward deviation %.3e deg (< 0.08)", dtr);
    tap_ok(dhs < 1e-5, "built-in swing, Hermite-Simpson N=101: forward deviation %.3e deg (< 1e-5)", dhs);

    /* with the knee ligament the simulator must see the same passive moment */
    so_ligaments lig = {0};
    lig.ndof = m->ndof;
    lig.n = 1;
    so_ligament_knee_default(m, &lig.lig[0], &err);
    so_colloc_result r;
    memset(&r, 0, sizeof r);
    double dl = run(m, data, SO_COLLOC_HERMITE_SIMPSON, 101, &lig, &r);
    tap_ok(dl < 1e-5, "with the knee ligament: forward deviation %.3e deg", dl);

    /* the interpolants pass through the solution's points */
    if (r.traj.t) {
        double et = 0, eq = 0, tau[SO_MAX_DOF], q[SO_MAX_DOF], u[SO_MAX_DOF];
        for (int p = 0; p < r.traj.n; p++) {
            so_colloc_torque(&r, r.traj.t[p], tau);
            so_colloc_state(&r, r.traj.t[p], q, u);
            for (int i = 0; i < r.traj.ndof; i++) {
                if (!r.free[i]) continue;
                et = fmax(et, fabs(tau[i] - r.traj.tau[(size_t)p * r.traj.ndof + i]));
                if (p % 2 == 0) /* nodes: the state interpolant is exact there */
                    eq = fmax(eq, fabs(q[i] - r.traj.q[(size_t)p * r.traj.ndof + i]) +
                                      fabs(u[i] - r.traj.u[(size_t)p * r.traj.ndof + i]));
            }
        }
        tap_ok(et < 1e-9, "torque interpolant = tau at every point (max diff %.1e N m)", et);
        tap_ok(eq < 1e-9, "state interpolant = (q, u) at every node (max diff %.1e)", eq);
        so_colloc_result_free(&r);
    }
    so_traj_delete(data);
    so_traj_delete(smooth);
    so_model_free(m);
    return tap_done();
}
