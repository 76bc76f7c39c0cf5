/* Inverse dynamics: the recursive Newton-Euler algorithm (rnea_t.h). */
#include "dynamics/data_internal.h"

#include <math.h>

#include "dynamics/rnea_t.h"

void so_inverse(const so_model *m, so_data *d, const double *q, const double *u,
                const double *udot, double *tau)
{
    dyn_inverse(m, d, q, u, udot, tau);
}

void so_bias(const so_model *m, so_data *d, const double *q, const double *u, double *c)
{
    dyn_inverse(m, d, q, u, NULL, c); /* udot = 0 */
}
