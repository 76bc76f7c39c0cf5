/* Optional: swingopt's dynamics against MuJoCo on the same leg (bench/leg.xml
 * is the MJCF twin of problems/leg_model.sd; see its header for how the
 * frames correspond).  so_inverse against mj_inverse and so_forward against
 * mj_forward at a few states, for the planar algorithms the model selects
 * and for the general 3-D ones (a copy with planar = 0): max |difference| /
 * max(1, max |MuJoCo value|) <= 1e-10.  Built without libmujoco the program
 * reports a TAP skip. */
#include "swingopt/dynamics.h"
#include "../tap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef SO_TEST_HAVE_MUJOCO
int main(void)
{
    printf("1..0 # SKIP libmujoco (mujoco/mujoco.h) was not found when the build was configured\n");
    return 0;
}
#else
#include <mujoco/mujoco.h>

#define NDOF 6

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0;
}

/* max |a - b| / max(1, max |b|) */
static double rel_diff(const double *a, const double *b, int n)
{
    double e = 0.0, s = 1.0;
    for (int i = 0; i < n; i++) {
        e = fmax(e, fabs(a[i] - b[i]));
        s = fmax(s, fabs(b[i]));
    }
    return isfinite(e) ? e / s : INFINITY;
}

int main(void)
{
    char xml[4096];
    snprintf(xml, sizeof xml, "%s/bench/leg.xml", tap_env("SWINGOPT_SOURCE_ROOT", "."));
    so_error err = {0};
    so_model *m = so_model_default(&err);
    char mjerr[1000] = "";
    mjModel *mm = mj_loadXML(xml, NULL, mjerr, sizeof mjerr);
    if (!tap_ok(m && mm, "built-in model and %s load%s%s%s", xml, m && mm ? "" : ": ",
                m ? "" : err.msg, mm ? "" : mjerr))
        return tap_done();
    if (!tap_ok(m->ndof == NDOF && mm->nq == NDOF && mm->nv == NDOF,
                "both have %d coordinates (swingopt %d, MuJoCo nq %d nv %d)", NDOF, m->ndof,
                mm->nq, mm->nv))
        return tap_done();
    mjData *md = mj_makeData(mm);
    so_model *m3 = malloc(sizeof *m3);
    *m3 = *m;
    m3->planar = m3->planar_root = 0;
    const so_model *models[2] = {m, m3};
    const char *names[2] = {"planar algorithms", "3-D algorithms"};
    for (int which = 0; which < 2; which++) {
        so_data *d = so_data_create(models[which]);
        unsigned seed = 99;
        double e_inv = 0, e_fwd = 0;
        const int nstates = 8;
        for (int k = 0; k < nstates; k++) {
            double q[NDOF], u[NDOF], udot[NDOF], tau[NDOF], a[NDOF];
            for (int i = 0; i < NDOF; i++) {
                /* k = 0: upright and at rest, gravity alone */
                q[i] = k ? (i < 2 ? 0.5 : 2.5) * frand(&seed) : 0.0;
                u[i] = k ? 5.0 * frand(&seed) : 0.0;
                udot[i] = k ? 30.0 * frand(&seed) : 0.0;
                tau[i] = k ? 50.0 * frand(&seed) : 0.0;
            }
            for (int i = 0; i < NDOF; i++) {
                md->qpos[i] = q[i];
                md->qvel[i] = u[i];
                md->qacc[i] = udot[i];
                md->qfrc_applied[i] = 0.0;
            }
            so_inverse(models[which], d, q, u, udot, a);
            mj_inverse(mm, md);
            e_inv = fmax(e_inv, rel_diff(a, md->qfrc_inverse, NDOF));
            for (int i = 0; i < NDOF; i++) {
                md->qpos[i] = q[i];
                md->qvel[i] = u[i];
                md->qfrc_applied[i] = tau[i];
            }
            if (so_forward(models[which], d, q, u, tau, a) != SO_OK) e_fwd = INFINITY;
            mj_forward(mm, md);
            e_fwd = fmax(e_fwd, rel_diff(a, md->qacc, NDOF));
        }
        tap_ok(e_inv <= 1e-10, "%s: so_inverse = mj_inverse at %d states (max rel diff %.2e)",
               names[which], nstates, e_inv);
        tap_ok(e_fwd <= 1e-10, "%s: so_forward = mj_forward at %d states (max rel diff %.2e)",
               names[which], nstates, e_fwd);
        so_data_free(d);
    }
    free(m3);
    mj_deleteData(md);
    mj_deleteModel(mm);
    so_model_free(m);
    return tap_done();
}
#endif
