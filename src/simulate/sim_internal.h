/* so_simulate's right-hand side from outside, for tests. */
#ifndef SWINGOPT_SIM_INTERNAL_H
#define SWINGOPT_SIM_INTERNAL_H

#include "swingopt/simulate.h"

/* The directional derivatives J v_k (k < K <= 8) of the right-hand side
 * y' = f(t, y) that so_simulate integrates with swing and o (the same
 * checks, knots and torques), at (t, y), into out[k]: y and each v[k],
 * out[k] hold 2 nf numbers (the free coordinates' q, then their u), as
 * the Newton matrix's columns and the sensitivities' right-hand side see
 * them.  complex_step = 1 takes complex-step differentiation (the 3-D
 * models' way and the reference), 0 the real tangent where the model is
 * planar. */
int so_sim_rhs_dirs(const so_model *m, const so_traj *swing, const so_sim_opts *o, int complex_step,
                    double t, const double *y, int K, const double *const *v, double *const *out,
                    so_error *err);

#endif
