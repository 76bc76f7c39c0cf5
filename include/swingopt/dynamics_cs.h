/* swingopt: the dynamics in complex arithmetic, for complex-step
 * differentiation (Squire and Trapp 1998; Martins et al. 2003).
 *
 * With a perturbation h i (h ~ 1e-30) on one input, Im(output) / h is the
 * exact derivative of the output to machine precision: no subtractive
 * cancellation, unlike finite differences.  The algorithms are the same
 * source as the real ones (src/dynamics/dyn_template.h), instantiated for
 * double complex.
 *
 * In C the arrays are of double complex (C99 <complex.h>); in C++ of
 * so_complex = std::complex<double>, which has the same layout (C++11
 * [complex.numbers]: an array of std::complex<double> is an array of
 * alternating real and imaginary parts, as C's double complex is). */
#ifndef SWINGOPT_DYNAMICS_CS_H
#define SWINGOPT_DYNAMICS_CS_H

#include "swingopt/model.h"

#ifdef __cplusplus
#include <complex>
typedef std::complex<double> so_complex;
#else
#include <complex.h>
typedef double complex so_complex;
#endif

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

void so_inverse_cs(const so_model *m, so_data_cs *d, const so_complex *q,
                   const so_complex *u, const so_complex *udot,
                   so_complex *tau);
void so_mass_matrix_cs(const so_model *m, so_data_cs *d, const so_complex *q,
                       so_complex *M);
int so_forward_cs(const so_model *m, so_data_cs *d, const so_complex *q,
                  const so_complex *u, const so_complex *tau,
                  so_complex *udot);
int so_mixed_cs(const so_model *m, so_data_cs *d, const so_complex *q,
                const so_complex *u, const int *prescribed,
                so_complex *udot, so_complex *tau);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
