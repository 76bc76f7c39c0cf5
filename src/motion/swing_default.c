/* The built-in reference swing: data/gait_swing.mot compiled into the
 * library as the string so_embedded_swing (generated at build time by the
 * so-embed custom_target in src/motion/meson.build).  Kept in its own file
 * so that programs which never ask for the default swing do not need the
 * generated object. */
#include "swingopt/swing.h"

#include <stdio.h>

extern const char so_embedded_swing[];

const char *so_swing_default_text(void)
{
    return so_embedded_swing;
}

int so_swing_default(const so_model *m, so_traj **out, so_error *err)
{
    static const char name[] = "<built-in data/gait_swing.mot>";
    so_motion *mo = NULL;
    *out = NULL;
    int rc = so_motion_parse(so_embedded_swing, name, NULL, &mo, err);
    if (rc) return rc;
    so_map_opts opts = {0};
    rc = so_swing_from_motion(m, mo, &opts, out, err);
    so_motion_free(mo);
    if (rc == SO_OK) snprintf((*out)->source, sizeof (*out)->source, "%s", name);
    return rc;
}
