/* Collocation derivatives: Ipopt's derivative checker (first and second
 * order) on small instances must flag nothing; a deliberately wrong
 * Jacobian entry must be flagged (so the check can fail); the
 * finite-difference fallback and the limited-memory Hessian must reach the
 * same solution as the complex-step / exact-Hessian default. */
#include "../tap.h"
#include "swingopt/collocate.h"
#include "swingopt/ligament.h"
#include "collocate_internal.h" /* the fault-injection hook */

static so_model *m;
static so_traj *sw;

static int check_fault(const char *name, so_colloc_opts *o, int order, int want_flagged, int fault)
{
    so_colloc_result r;
    so_error err = {0};
    o->derivative_test = order;
    o->derivative_only = 1;
    int rc = so_collocate_with_fault(m, sw, o, fault, &r, &err);
    int ok;
    if (want_flagged)
        ok = tap_ok(rc == SO_OK && r.derivative_errors >= 1,
                    "%s: the checker flags the corrupted entry (%d flagged, rc %d %s)", name,
                    r.derivative_errors, rc, err.msg);
    else
        ok = tap_ok(rc == SO_OK && r.derivative_errors == 0,
                    "%s: derivative checker (%s, tol %g) flags %d entries (rc %d %s)",
                    name, order == 2 ? "first and second order" : "first order", o->derivative_tol, r.derivative_errors, rc, err.msg);
    so_colloc_result_free(&r);
    return ok;
}

static int check(const char *name, so_colloc_opts *o, int order, int want_flagged)
{
    return check_fault(name, o, order, want_flagged, 0);
}

static double max_tau_diff(const so_colloc_result *a, const so_colloc_result *b)
{
    double d = 0;
    for (int k = 0; k < a->traj.n * a->traj.ndof; k++) d = fmax(d, fabs(a->traj.tau[k] - b->traj.tau[k]));
    return d;
}

int main(void)
{
    so_error err = {0};
    m = so_model_default(&err);
    if (!m || so_swing_default(m, &sw, &err)) {
        tap_ok(0, "default model and swing: %s", err.msg);
        return tap_done();
    }
    so_colloc_opts o;

    so_colloc_defaults(&o);
    o.nodes = 5;
    o.track_weight = 1e4;
    check("Hermite-Simpson, hip+knee", &o, 2, 0);

    so_colloc_defaults(&o);
    o.nodes = 5;
    o.track_weight = 1e4;
    o.scheme = SO_COLLOC_TRAPEZOIDAL;
    check("trapezoidal, hip+knee", &o, 2, 0);

    /* free ankle, knee ligament (exponential stops, damping), fixed start */
    so_ligaments lig = {0};
    lig.ndof = m->ndof;
    lig.n = 1;
    so_ligament_knee_default(m, &lig.lig[0], &err);
    so_colloc_defaults(&o);
    o.nodes = 5;
    o.track_weight = 1e4;
    o.free[so_model_dof(m, "hip_angle")] = 1;
    o.free[so_model_dof(m, "knee_angle")] = 1;
    o.free[so_model_dof(m, "ankle_angle")] = 1;
    o.ligaments = &lig;
    o.fix_initial = 1;
    /* (at W >~ 1e6 the objective at the checker's perturbed point is large
     * enough that its forward differences of the trivially exact objective
     * gradient err by ~2e-4 and are flagged: the checker's limit, not ours) */
    check("Hermite-Simpson, hip+knee+ankle, knee ligament, fixed start", &o, 2, 0);

    so_colloc_defaults(&o);
    o.nodes = 5;
    o.track_weight = 1e4;
    o.deriv = SO_COLLOC_DERIV_FD;
    /* first order only: a second-order check differences the fallback's
     * own finite-difference Jacobian, whose rounding noise (~1e-9) the
     * checker's 1e-8 step magnifies to O(1) */
    check("finite-difference fallback", &o, 1, 0);

    so_colloc_defaults(&o);
    o.nodes = 5;
    o.track_weight = 1e4;
    check_fault("one Jacobian entry 1% wrong", &o, 1, 1, 1);
    check_fault("one Hessian entry 1% wrong", &o, 2, 1, 2);

    /* the fallback and the quasi-Newton Hessian solve the same problem */
    so_colloc_result ref, fd, lb;
    so_colloc_defaults(&o);
    o.nodes = 21;
    o.track_weight = 1e4;
    int rc0 = so_collocate(m, sw, &o, &ref, &err);
    o.deriv = SO_COLLOC_DERIV_FD;
    int rc1 = so_collocate(m, sw, &o, &fd, &err);
    o.deriv = SO_COLLOC_DERIV_CS;
    o.hessian = SO_COLLOC_HESS_LBFGS;
    o.max_iter = 1000;
    o.tol = 1e-6; /* L-BFGS crawls; its iterations are measured in bench/ */
    int rc2 = so_collocate(m, sw, &o, &lb, &err);
    tap_ok(rc0 == SO_OK && rc1 == SO_OK && rc2 == SO_OK, "N=21 solves converge (cs %d its, fd %d its, "
           "lbfgs %d its)", ref.iterations, fd.iterations, lb.iterations);
    /* same optimum: the exact and FD runs stop at tol 1e-8 (torques agree
     * to ~1e-9 N m; 1e-6 N m allowed), L-BFGS at 1e-6 (1e-3 N m allowed,
     * against peak torques of tens of N m) */
    double dfd = max_tau_diff(&ref, &fd), dlb = max_tau_diff(&ref, &lb);
    tap_ok(dfd < 1e-6, "finite-difference Jacobian: same torques (max diff %.2e N m)", dfd);
    tap_ok(dlb < 1e-3, "limited-memory Hessian: same torques (max diff %.2e N m)", dlb);
    tap_ok(ref.iterations < lb.iterations, "exact Hessian needs fewer iterations (%d) than L-BFGS (%d)",
           ref.iterations, lb.iterations);
    so_colloc_result_free(&ref);
    so_colloc_result_free(&fd);
    so_colloc_result_free(&lb);

    so_traj_delete(sw);
    so_model_free(m);
    return tap_done();
}
