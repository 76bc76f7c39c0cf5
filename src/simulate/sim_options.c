/* Options of a forward simulation given as text (see so_sim_option in
 * simulate.h): what `swingopt forward --KEY VALUE` and a problem file's
 * [forward] KEY = VALUE both mean. */
#include "swingopt/options.h"
#include "swingopt/simulate.h"

#include <string.h>

int so_sim_option(so_sim_opts *o, const so_model *m, const char *key, const char *v,
                  const char *file, int line, so_error *err)
{
    int rc = SO_OK;
    if (!strcmp(key, "prescribe")) return so_opt_dofs(m, v, key, file, line, o->prescribed, err);
    if (!strcmp(key, "passive")) return so_opt_dofs(m, v, key, file, line, o->passive, err);
    if (!strcmp(key, "init-vel"))
        return so_opt_dof_values(m, v, key, file, line, 1, o->init_u_set, o->init_u, err);
    if (so_opt_integrator(key, v, file, line, &o->rtol, &o->atol, &o->max_steps, &rc, err)) return rc;
    return so_error_at(err, SO_EINPUT, file, line, "%s: not an option of the forward simulation", key);
}

int so_sim_check_options(const so_sim_opts *o, const so_model *m, const char *file, so_error *err)
{
    for (int i = 0; i < m->ndof; i++) {
        if (o->passive[i] && o->prescribed[i])
            return so_error_at(err, SO_EINPUT, file, 0, "passive: '%s' cannot be both prescribed and passive",
                               m->dof_name[i]);
        if (o->init_u_set[i] && o->prescribed[i])
            return so_error_at(err, SO_EINPUT, file, 0,
                               "init-vel: '%s' is prescribed, its speed comes from the data", m->dof_name[i]);
    }
    return SO_OK;
}
