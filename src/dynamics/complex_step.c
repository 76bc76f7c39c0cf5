/* The dynamics algorithms instantiated for double complex, for
 * complex-step differentiation (see swingopt/dynamics_cs.h).  The same
 * template files as the real versions: one source of truth. */
#include "swingopt/dynamics_cs.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "dynamics/data_fields.h"

/* complex.h defines I as the imaginary unit; the templates use I for
 * inertias */
#undef I

#define SO_T double complex
#define SO_RE(x) creal(x)
#define SO_SIN csin
#define SO_COS ccos
#define SO_SQRT csqrt
#define SO_SINCOS(x, s, c) (*(s) = csin(x), *(c) = ccos(x))
#define SO_DATA so_data_cs
#define SO_TLINK static

#include "util/spatial_t.h"

struct so_data_cs {
    SO_DATA_FIELDS(double complex, so_rbi, so_prbi)
};

#include "dynamics/transforms_t.h"
#include "dynamics/rnea_t.h"
#include "dynamics/crba_t.h"
#include "dynamics/solve_t.h"
#include "dynamics/planar_t.h"
#include "dynamics/dispatch_t.h"

so_data_cs *so_data_cs_create(const so_model *m)
{
    /* malloc, not calloc, as so_data_create: every algorithm writes the
     * scratch it reads (156 kB) */
    so_data_cs *d = malloc(sizeof *d);
    if (d) d->ndof = m->ndof;
    return d;
}

void so_data_cs_free(so_data_cs *d) { free(d); }

void so_inverse_cs(const so_model *m, so_data_cs *d, const double complex *q,
                   const double complex *u, const double complex *udot, double complex *tau)
{
    dyn_inverse(m, d, q, u, udot, tau);
}

void so_mass_matrix_cs(const so_model *m, so_data_cs *d, const double complex *q,
                       double complex *M)
{
    dyn_mass_matrix(m, d, q, M);
}

int so_forward_cs(const so_model *m, so_data_cs *d, const double complex *q,
                  const double complex *u, const double complex *tau, double complex *udot)
{
    return dyn_forward(m, d, q, u, tau, udot);
}

int so_mixed_cs(const so_model *m, so_data_cs *d, const double complex *q,
                const double complex *u, const int *prescribed, double complex *udot,
                double complex *tau)
{
    return dyn_mixed(m, d, q, u, prescribed, udot, tau);
}
