/* Forward dynamics and the mixed (partly prescribed) problem: mass matrix
 * by CRBA, bias by RNEA, Cholesky solve (solve_t.h). */
#include "dynamics/data_internal.h"

#include <math.h>

#include "dynamics/solve_t.h"

int so_forward(const so_model *m, so_data *d, const double *q, const double *u,
               const double *tau, double *udot)
{
    return dyn_forward(m, d, q, u, tau, udot);
}

int so_mixed(const so_model *m, so_data *d, const double *q, const double *u,
             const int *prescribed, double *udot, double *tau)
{
    return dyn_mixed(m, d, q, u, prescribed, udot, tau);
}
