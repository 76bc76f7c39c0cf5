/* Coordinate roles (see so_role in swingopt/model.h). */
#include "swingopt/model.h"

#include <string.h>

static const char *const role_names[SO_ROLE_COUNT] = {
    "", "pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle", "knee_angle", "ankle_angle"};

const char *so_role_name(so_role r) { return r > 0 && r < SO_ROLE_COUNT ? role_names[r] : ""; }

so_role so_role_from_name(const char *name)
{
    for (int r = 1; r < SO_ROLE_COUNT; r++)
        if (!strcmp(role_names[r], name)) return (so_role)r;
    return SO_ROLE_NONE;
}

int so_model_role_dof(const so_model *m, so_role r)
{
    if (r <= SO_ROLE_NONE || r >= SO_ROLE_COUNT) return -1;
    for (int i = 0; i < m->ndof; i++)
        if (m->dof_role[i] == (int)r) return i;
    return -1;
}
