/* swingopt: the dynamics in complex arithmetic, for complex-step
 * differentiation (Squire and Trapp 1998; Martins et al. 2003).
 *
 * With a perturbation h i (h ~ 1e-30) on one input, Im(output) / h is the
 * exact derivative of the output to machine precision: no subtractive
 * cancellation, unlike finite differences.  The algorithms are the same
 * source as the real ones (src/dynamics/dyn_template.h), instantiated for
 * double complex. */
#ifndef SWINGOPT_DYNAMICS_CS_H
#define SWINGOPT_DYNAMICS_CS_H

#include <complex.h>
#include "swingopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef struct so_data_cs so_data_cs;

so_data_cs *so_data_cs_create(const so_model *m);
void so_data_cs_free(so_data_cs *d);

void so_inverse_cs(const so_model *m, so_data_cs *d, const double complex *q,
                   const double complex *u, const double complex *udot,
                   double complex *tau);
void so_mass_matrix_cs(const so_model *m, so_data_cs *d, const double complex *q,
                       double complex *M);
int so_forward_cs(const so_model *m, so_data_cs *d, const double complex *q,
                  const double complex *u, const double complex *tau,
                  double complex *udot);
int so_mixed_cs(const so_model *m, so_data_cs *d, const double complex *q,
                const double complex *u, const int *prescribed,
                double complex *udot, double complex *tau);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
