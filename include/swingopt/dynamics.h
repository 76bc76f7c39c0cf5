/* swingopt: rigid-body dynamics of a so_model (Featherstone's algorithms).
 *
 * Equations of motion:  M(q) udot + c(q, u) = tau,
 * where c holds Coriolis, centrifugal and gravity terms and tau are the
 * generalized forces (N for translations, N m for rotations).  Coordinates
 * are in SI units (m, rad).  All arrays have model->ndof entries, matrices
 * are ndof x ndof row-major.
 *
 * so_data is per-evaluation scratch: one per thread. */
#ifndef SWINGOPT_DYNAMICS_H
#define SWINGOPT_DYNAMICS_H

#include "swingopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef struct so_data so_data;

so_data *so_data_create(const so_model *m);
void so_data_free(so_data *d);

/* Inverse dynamics, recursive Newton-Euler: tau = M udot + c. */
void so_inverse(const so_model *m, so_data *d, const double *q,
                const double *u, const double *udot, double *tau);

/* Bias forces c(q, u) (RNEA with udot = 0). */
void so_bias(const so_model *m, so_data *d, const double *q, const double *u,
             double *c);

/* Joint-space mass matrix, composite rigid body algorithm. */
void so_mass_matrix(const so_model *m, so_data *d, const double *q, double *M);

/* Forward dynamics: udot = M^-1 (tau - c).  Returns SO_OK, or SO_ENUMERIC
 * if M is not positive definite at q. */
int so_forward(const so_model *m, so_data *d, const double *q, const double *u,
               const double *tau, double *udot);

/* Mixed problem.  For coordinates with prescribed[i] != 0, udot[i] is given
 * (input) and tau[i] is returned (the generalized force needed to follow the
 * prescribed motion, SD/FAST's sdpresacc + sdcomptrq); for the others tau[i]
 * is given and udot[i] is returned.  Returns SO_OK or SO_ENUMERIC. */
int so_mixed(const so_model *m, so_data *d, const double *q, const double *u,
             const int *prescribed, double *udot, double *tau);

/* Kinetic and potential energy (J); potential is -sum m_i g . x_com_i. */
void so_energy(const so_model *m, so_data *d, const double *q, const double *u,
               double *kinetic, double *potential);

/* Positions in the ground frame at q.  Body COM of body b and the joint
 * centre (the point of its inboard joint). */
void so_body_com(const so_model *m, so_data *d, const double *q, int b,
                 double com[3]);
void so_joint_centre(const so_model *m, so_data *d, const double *q, int b,
                     double pos[3]);
/* Orientation of body b (columns are body axes in ground), row-major. */
void so_body_rotation(const so_model *m, so_data *d, const double *q, int b,
                      double R[9]);
/* A body-fixed point (given relative to the body COM, body axes) in ground. */
void so_body_point(const so_model *m, so_data *d, const double *q, int b,
                   const double p_body[3], double out[3]);

/* Whole-system centre of mass position, velocity and acceleration. */
void so_com_motion(const so_model *m, so_data *d, const double *q,
                   const double *u, const double *udot, double pos[3],
                   double vel[3], double acc[3]);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
