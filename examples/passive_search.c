/* A passive-swing search with custom options, with libswingopt.
 *
 *   cc passive_search.c $(pkg-config --cflags --libs swingopt) -o passive_search
 *   ./passive_search [--data MOTION.mot] [KEY=VALUE ...]
 *
 * Loads the built-in leg and swing (or the swing of --data), sets each
 * KEY=VALUE as `swingopt passive --KEY VALUE` would (so_passive_option:
 * algorithm=LN_BOBYQA, grid=9, threads=1, rtol=1e-9, ...), runs the
 * search and prints the best initial hip and knee speeds and the RMS
 * angle errors.  Exit status 0 when the search converged, 1 otherwise. */
#include <swingopt/model.h>
#include <swingopt/passive.h>
#include <swingopt/swing.h>
#include <swingopt/traj.h>

#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    int a = 1, rc = 1;
    if (m && argc > 2 && !strcmp(argv[1], "--data")) {
        if (so_swing_read(m, argv[2], NULL, &s, &err)) s = NULL;
        a = 3;
    } else if (m && so_swing_default(m, &s, &err)) {
        s = NULL;
    }
    so_passive_opts o;
    if (!m || !s || so_passive_defaults(m, &o, &err)) goto fail;
    for (; a < argc; a++) {
        char key[64];
        const char *eq = strchr(argv[a], '=');
        if (!eq || eq - argv[a] >= (int)sizeof key) {
            fprintf(stderr, "%s: not KEY=VALUE\n", argv[a]);
            goto done;
        }
        snprintf(key, sizeof key, "%.*s", (int)(eq - argv[a]), argv[a]);
        if (so_passive_option(&o, m, key, eq + 1, NULL, 0, &err)) goto fail;
    }
    so_passive_result res;
    rc = so_passive(m, s, &o, &res, &err);
    if (rc == SO_OK || rc == SO_ENUMERIC) {
        const double deg = 180.0 / 3.14159265358979323846;
        int hip = so_model_role_dof(m, SO_ROLE_HIP), knee = so_model_role_dof(m, SO_ROLE_KNEE);
        printf("converged %s, %d simulations, %d local minima\n", res.converged ? "yes" : "no",
               res.simulations, res.local_minima);
        printf("initial speed hip %.2f knee %.2f deg/s (data %.2f %.2f)\n", res.init_u[hip] * deg,
               res.init_u[knee] * deg, res.data_u[hip] * deg, res.data_u[knee] * deg);
        printf("RMS error hip %.3f knee %.3f deg\n", res.rms[hip] * deg, res.rms[knee] * deg);
        rc = res.converged ? 0 : 1;
        so_passive_result_free(&res);
        goto done;
    }
fail:
    fprintf(stderr, "%s\n", err.msg);
    rc = 1;
done:
    so_traj_delete(s);
    so_model_free(m);
    return rc;
}
