/* Shared pieces of the passive tests: a swing whose free joints follow a
 * known passive simulation (the recovery data). */
#ifndef SWINGOPT_TEST_PASSIVE_UTIL_H
#define SWINGOPT_TEST_PASSIVE_UTIL_H

#include "swingopt/passive.h"
#include "../traj_util.h"

#include <string.h>

/* The base swing with the coordinates in free[] replaced by a passive
 * simulation (zero torque plus `extra`) from the base's initial angles and
 * the initial speeds p_true[dof] (rad/s), the other coordinates prescribed;
 * integrated at rtol 1e-12, far tighter than any search tolerance. */
static so_traj *recovery_swing(const so_model *m, const so_traj *base, const int *free,
                                const double *p_true, so_extra_fn extra, void *extra_user,
                                so_error *err)
{
    so_sim_opts o;
    so_sim_defaults(&o);
    o.drive = SO_DRIVE_ZERO;
    for (int i = 0; i < m->ndof; i++) {
        o.prescribed[i] = !free[i];
        o.passive[i] = free[i];
        if (free[i]) {
            o.init_u_set[i] = 1;
            o.init_u[i] = p_true[i];
        }
    }
    o.extra = extra;
    o.extra_user = extra_user;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    o.max_steps = 1000000;
    so_sim_result r;
    if (so_simulate(m, base, &o, &r, err)) return NULL;
    so_traj *s = traj_dup(base);
    if (!s || r.traj.n != base->n) {
        so_sim_result_free(&r);
        so_traj_delete(s);
        return NULL;
    }
    const int n = m->ndof;
    for (int k = 0; k < r.traj.n; k++)
        for (int i = 0; i < n; i++)
            if (free[i]) {
                s->q[(size_t)k * n + i] = r.traj.q[(size_t)k * n + i];
                s->u[(size_t)k * n + i] = r.traj.u[(size_t)k * n + i];
                s->udot[(size_t)k * n + i] = r.traj.udot[(size_t)k * n + i];
            }
    strcpy(s->source, "<recovery swing>");
    so_sim_result_free(&r);
    return s;
}

#endif
