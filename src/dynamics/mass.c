/* Joint-space mass matrix: the composite rigid body algorithm (crba_t.h). */
#include "dynamics/data_internal.h"

#include "dynamics/rnea_helpers_t.h"
#include "dynamics/crba_t.h"

void so_mass_matrix(const so_model *m, so_data *d, const double *q, double *M)
{
    dyn_mass_matrix(m, d, q, M);
}
