/* The options' cancel function (common.h) stops so_passive
 * deterministically: when it says stop from the first call, the grid and
 * the local searches are skipped and the polish stops after evaluating its
 * start, which is the data's initial speeds (no grid point was evaluated).
 * The result is that point, simulated, labelled interrupted, with
 * SO_EINTERRUPT.  When it never says stop, the same search converges.
 * so_collocate likewise: Ipopt stops at its first iteration and the result
 * is the initial guess, labelled interrupted.  so_simulate stops at the
 * output where it is told to and keeps the outputs before it, identical to
 * those of a full run. */
#include "swingopt/collocate.h"
#include "swingopt/model.h"
#include "swingopt/passive.h"
#include "swingopt/simulate.h"
#include "swingopt/swing.h"

#include "tap.h"

#include <stdatomic.h>
#include <string.h>

/* Says stop once it has been called more than `after` times (-1: never);
 * counts its calls (the passive search calls it from its threads). */
typedef struct stopper {
    atomic_int calls;
    int after;
} stopper;

static int stop_after(void *user)
{
    stopper *st = user;
    int k = atomic_fetch_add(&st->calls, 1) + 1;
    return st->after >= 0 && k > st->after;
}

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
    stopper st = {0, 0};
    o.cancel = stop_after;
    o.cancel_user = &st;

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

    st.after = -1;
    atomic_store(&st.calls, 0);
    rc = so_passive(m, s, &o, &r, &err);
    tap_ok(rc == SO_OK && r.converged && !r.interrupted && r.sim_grid == 49,
           "never cancelled, the search converges (rc %d, %d grid simulations)", rc, r.sim_grid);
    tap_ok(atomic_load(&st.calls) >= r.sim_grid,
           "the cancel function was polled before every grid simulation (%d calls, %d grid "
           "simulations)", atomic_load(&st.calls), r.sim_grid);
    so_passive_result_free(&r);

    so_colloc_opts co;
    so_colloc_defaults(&co);
    so_colloc_result cr;
    st.after = 0;
    co.cancel = stop_after;
    co.cancel_user = &st;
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
    st.after = -1;
    atomic_store(&st.calls, 0);
    so_error_clear(&err);
    rc = so_collocate(m, s, &co, &cr, &err);
    tap_ok(rc == SO_OK && cr.converged && !cr.interrupted,
           "never cancelled, the collocation converges (rc %d, %d iterations)", rc, cr.iterations);
    tap_ok(atomic_load(&st.calls) == cr.iterations + 1,
           "polled at every Ipopt iteration, 0 included (%d calls, %d iterations)",
           atomic_load(&st.calls), cr.iterations);
    so_colloc_result_free(&cr);

    /* a simulation told to stop before its 6th output keeps 5 */
    so_sim_opts so;
    so_sim_defaults(&so);
    for (int i = 0; i < m->ndof; i++) so.prescribed[i] = 1;
    so.prescribed[hip] = so.prescribed[knee] = 0;
    so.passive[hip] = so.passive[knee] = 1;
    so_sim_result full, part;
    rc = so_simulate(m, s, &so, &full, &err);
    tap_ok(rc == SO_OK && full.traj.n == s->n, "full simulation: %d outputs (%s)", full.traj.n, err.msg);
    st.after = 5;
    atomic_store(&st.calls, 0);
    so.cancel = stop_after;
    so.cancel_user = &st;
    rc = so_simulate(m, s, &so, &part, &err);
    tap_ok(rc == SO_EINTERRUPT && part.traj.n == 5 && strstr(err.msg, "interrupted"),
           "cancelled simulation: SO_EINTERRUPT with 5 outputs (rc %d, %d: %s)", rc, part.traj.n,
           err.msg);
    int same = rc == SO_EINTERRUPT && part.traj.n == 5 && full.traj.n == s->n;
    for (int k = 0; same && k < 5 * m->ndof; k++)
        same = part.traj.q[k] == full.traj.q[k] && part.traj.u[k] == full.traj.u[k];
    tap_ok(same, "the 5 outputs kept are those of the full run, bit for bit");
    so_sim_result_free(&full);
    so_sim_result_free(&part);
    so_traj_delete(s);
    so_model_free(m);
    return tap_done();
}
