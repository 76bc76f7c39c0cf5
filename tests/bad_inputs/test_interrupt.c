/* so_interrupted() stops so_passive deterministically: with the flag set
 * before the call, the grid and the local searches are skipped and the
 * polish stops after evaluating its start, which is the data's initial
 * speeds (no grid point was evaluated).  The result is that point,
 * simulated, labelled interrupted, with SO_EINTERRUPT.  Cleared, the same
 * search converges.  so_collocate likewise: Ipopt stops at its first
 * iteration and the result is the initial guess, labelled interrupted. */
#include "swingopt/collocate.h"
#include "swingopt/model.h"
#include "swingopt/passive.h"
#include "swingopt/swing.h"

#include "tap.h"

int main(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        tap_ok(0, "built-in model and swing: %s", err.msg);
        return tap_done();
    }
    so_passive_opts o;
    so_passive_defaults(m, &o, &err);
    o.threads = 1;
    so_passive_result r;

    tap_ok(!so_interrupted(), "no interrupt before any request");
    so_interrupt_request();
    int rc = so_passive(m, s, &o, &r, &err);
    tap_ok(rc == SO_EINTERRUPT, "interrupted search returns SO_EINTERRUPT (got %d: %s)", rc, err.msg);
    tap_ok(r.interrupted == 1 && r.converged == 0, "result labelled interrupted, not converged (%d, %d)",
           r.interrupted, r.converged);
    tap_ok(r.sim_grid == 0 && r.local_searches == 0 && r.sim_polish == 1,
           "grid %d, local searches %d, polish simulations %d: want 0, 0, 1", r.sim_grid, r.local_searches,
           r.sim_polish);
    int hip = so_model_dof(m, "hip_angle"), knee = so_model_dof(m, "knee_angle");
    TAP_NEAR(r.init_u[hip], r.data_u[hip], 0.0, "best point = the data's initial hip speed (rad/s)");
    TAP_NEAR(r.init_u[knee], r.data_u[knee], 0.0, "best point = the data's initial knee speed (rad/s)");
    tap_ok(r.sim.traj.t != NULL && r.sim.traj.n == s->n && isfinite(r.objective) && r.objective > 0,
           "the best point is simulated (%d samples, objective %g rad^2)", r.sim.traj.n, r.objective);
    tap_ok(strstr(r.note, "interrupted") != NULL, "note: %s", r.note);
    so_passive_result_free(&r);

    so_interrupt_clear();
    tap_ok(!so_interrupted(), "cleared");
    rc = so_passive(m, s, &o, &r, &err);
    tap_ok(rc == SO_OK && r.converged && !r.interrupted && r.sim_grid == 49,
           "after clearing, the search converges (rc %d, %d grid simulations)", rc, r.sim_grid);
    so_passive_result_free(&r);

    so_colloc_opts co;
    so_colloc_defaults(&co);
    so_colloc_result cr;
    so_interrupt_request();
    rc = so_collocate(m, s, &co, &cr, &err);
    tap_ok(rc == SO_EINTERRUPT && cr.status == SO_EINTERRUPT && strstr(err.msg, "interrupted"),
           "interrupted collocation returns SO_EINTERRUPT (got %d: %s)", rc, err.msg);
    tap_ok(cr.interrupted == 1 && cr.converged == 0 && cr.iterations == 0 && cr.point &&
               !strcmp(cr.point, "best iterate (interrupted)"),
           "result labelled interrupted after %d iterations, point '%s'", cr.iterations,
           cr.point ? cr.point : "(null)");
    tap_ok(cr.traj.t != NULL && cr.traj.n > 0 && isfinite(cr.objective),
           "the kept iterate is there (%d points, objective %g)", cr.traj.n, cr.objective);
    so_colloc_result_free(&cr);
    so_interrupt_clear();
    so_error_clear(&err);
    rc = so_collocate(m, s, &co, &cr, &err);
    tap_ok(rc == SO_OK && cr.converged && !cr.interrupted,
           "after clearing, the collocation converges (rc %d, %d iterations)", rc, cr.iterations);
    so_colloc_result_free(&cr);
    so_traj_delete(s);
    so_model_free(m);
    return tap_done();
}
