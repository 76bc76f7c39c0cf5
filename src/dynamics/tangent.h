/* Directional derivatives of the mixed forward dynamics in real
 * arithmetic, for planar models (src/dynamics/tangent.c).
 *
 * so_mixed solves ID(q, u, udot)_F = tau_F for the free accelerations
 * udot_F, the prescribed ones (P) given.  ID is linear in udot with
 * dID/dudot = M, so along a direction (dq, du, dtau) with udot_P fixed
 *
 *     M_FF dudot_F = dtau_F - dID_F,
 *
 * dID the tangent of the inverse dynamics (RNEA) in (q, u) at the fixed
 * full acceleration udot.  One Cholesky factor of M_FF serves every
 * direction.  The complex-step instantiation (swingopt/dynamics_cs.h)
 * computes the same numbers, one complex evaluation per direction; it
 * stays the way for the 3-D algorithms and the reference in tests. */
#ifndef SWINGOPT_DYNAMICS_TANGENT_H
#define SWINGOPT_DYNAMICS_TANGENT_H

#include "swingopt/dynamics.h"

/* K directions, row k of each K x ndof array (row-major) being one:
 * dq, du (every coordinate may move), dtau (its free entries are used;
 * NULL: zero).  udot is the full acceleration at (q, u): the prescribed
 * entries given, the free ones so_mixed's solution.  prescribed NULL: all
 * free (so_forward's tangent).  dudot gets the free accelerations'
 * derivatives and 0 at the prescribed coordinates.  Returns SO_OK,
 * SO_ENUMERIC if M_FF is not positive definite, SO_EINPUT for a model
 * that is not planar (m->planar = 0: use complex step). */
int so_mixed_tangent(const so_model *m, so_data *d, const double *q, const double *u,
                     const int *prescribed, const double *udot, int K, const double *dq,
                     const double *du, const double *dtau, double *dudot);

#endif
