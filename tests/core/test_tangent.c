/* The real tangent of the mixed forward dynamics (dynamics/tangent.h) and
 * the simulation's right-hand-side derivatives built on it, against
 * complex-step differentiation of the same dynamics.
 *
 * Both are derivatives exact up to rounding, computed by different
 * arithmetic (a forward-mode tangent of the RNEA solved with M_FF's
 * Cholesky factor, against the imaginary part of the complex
 * articulated-body algorithm), so they differ by rounding only.  Each is a
 * few hundred double operations on numbers of order 1-100 whose terms
 * partly cancel, then a solve with M_FF; its rounding error is about
 * eps = 2.2e-16 times cond(M_FF) times the ratio of the terms' size to the
 * result's.  The tests bound the largest difference at a state, over all
 * its directions, relative to the largest derivative there (the scale of
 * that state's Jacobian: a single entry may be small by cancellation) by
 * 1e-10.  cond(M_FF) is printed (up to about 1e4 for these models) and the
 * observed differences are 1e-15 to 2e-13, so the bound leaves a margin
 * of about 500 over rounding, while a wrong term (a sign, a missing
 * product-rule term, a force not passed inward) gives differences of order
 * 1e-3 to 1 (checked by planting such errors).
 * Directions move every coordinate (prescribed ones too), so every term
 * of the tangent is exercised, not only those the integrator needs. */
#include "swingopt/dynamics.h"
#include "swingopt/dynamics_cs.h"
#include "swingopt/ligament.h"
#include "swingopt/simulate.h"
#include "swingopt/swing.h"
#include "swingopt/traj.h"
#include "dynamics/tangent.h"
#include "simulate/sim_internal.h"
#include "../tap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define REL_TOL 1e-10

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0;
}

/* The built-in leg with a second, branched limb on the pelvis: a hip pin
 * about -z, a slider along an in-plane axis (a translation away from the
 * root) and a foot pin, so that the tangent meets a tree, both axis signs
 * and both joint types. */
static const char branched_sd[] =
    "gravity = 0 -9.81 0\n"
    "body = pelvis inb = ground joint = planar\n"
    "mass = 11.77\ninertia = 0.1030 0 0\n 0 0.0871 0\n 0 0 0.0579\n"
    "bodytojoint = 0.0707 0 0\ninbtojoint = 0 0 0\npin = 1 0 0\npin = 0 1 0\npin = 0 0 1\n"
    "body = femur inb = pelvis joint = pin\n"
    "mass = 7.76\ninertia = 0.15225 0 0\n 0 0.02183 0\n 0 0 0.15225\n"
    "bodytojoint = 0 0.18777 0\ninbtojoint = 0 -0.0661 0\npin = 0 0 1\n"
    "body = tibia inb = femur joint = pin\n"
    "mass = 3.71\ninertia = 0.06415 0 0\n 0 0.00464 0\n 0 0 0.06415\n"
    "bodytojoint = 0 0.18854 0\ninbtojoint = 0 -0.24588 0\npin = 0 0 1\n"
    "body = femur2 inb = pelvis joint = pin\n"
    "mass = 7.0\ninertia = 0.15 0 0\n 0 0.02 0\n 0 0 0.14\n"
    "bodytojoint = 0.01 0.19 0\ninbtojoint = 0.02 -0.07 0\npin = 0 0 -1\n"
    "body = shank2 inb = femur2 joint = slider\n"
    "mass = 3.5\ninertia = 0.06 0 0\n 0 0.005 0\n 0 0 0.062\n"
    "bodytojoint = 0 0.19 0\ninbtojoint = 0 -0.25 0\npin = 0.6 -0.8 0\n"
    "body = foot2 inb = shank2 joint = pin\n"
    "mass = 1.4\ninertia = 0.0015 0 0\n 0 0.004 0\n 0 0 0.0041\n"
    "bodytojoint = -0.03 0.02 0\ninbtojoint = 0 -0.24 0\npin = 0 0 1\n";

/* condition number of the SPD matrix A (n x n) in the 1-norm, from its
 * inverse by Gauss-Jordan (small n) */
static double cond1(const double *A, int n)
{
    double a[SO_MAX_DOF * 2 * SO_MAX_DOF];
    const int w = 2 * n;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < w; j++) a[i * w + j] = j < n ? A[i * n + j] : (j - n == i);
    for (int c = 0; c < n; c++) {
        double p = a[c * w + c];
        for (int j = 0; j < w; j++) a[c * w + j] /= p;
        for (int i = 0; i < n; i++)
            if (i != c) {
                double f = a[i * w + c];
                for (int j = 0; j < w; j++) a[i * w + j] -= f * a[c * w + j];
            }
    }
    double na = 0, ni = 0;
    for (int j = 0; j < n; j++) {
        double sa = 0, si = 0;
        for (int i = 0; i < n; i++) {
            sa += fabs(A[i * n + j]);
            si += fabs(a[i * w + n + j]);
        }
        na = fmax(na, sa);
        ni = fmax(ni, si);
    }
    return na * ni;
}

/* so_mixed_tangent against so_mixed_cs at `trials` random states, K
 * random directions each (K > 8: more than one pass of the tangent).
 * Returns the largest relative difference; *zero_ok = 0 if a prescribed
 * entry of the result is not 0; *cond the largest cond(M_FF) seen. */
static double mixed_vs_cs(const so_model *m, const int *pres, int trials, unsigned seed, int *zero_ok,
                          double *cond)
{
    enum { K = 11 };
    const int n = m->ndof;
    so_data *d = so_data_create(m);
    so_data_cs *dc = so_data_cs_create(m);
    double worst = 0;
    *zero_ok = 1;
    *cond = 0;
    for (int t = 0; t < trials; t++) {
        double q[SO_MAX_DOF] = {0}, u[SO_MAX_DOF] = {0}, a[SO_MAX_DOF] = {0}, tau[SO_MAX_DOF] = {0};
        for (int i = 0; i < n; i++) {
            q[i] = 0.8 * frand(&seed);
            u[i] = 3.0 * frand(&seed);
            a[i] = 10.0 * frand(&seed); /* the prescribed ones are used */
            tau[i] = 20.0 * frand(&seed);
        }
        double tx[SO_MAX_DOF];
        memcpy(tx, tau, sizeof tx);
        if (so_mixed(m, d, q, u, pres, a, tx)) {
            worst = INFINITY;
            break;
        }
        double dq[K * SO_MAX_DOF], du[K * SO_MAX_DOF], dt[K * SO_MAX_DOF], da[K * SO_MAX_DOF];
        for (int k = 0; k < K * n; k++) {
            dq[k] = frand(&seed);
            du[k] = 2.0 * frand(&seed);
            dt[k] = 10.0 * frand(&seed);
        }
        if (so_mixed_tangent(m, d, q, u, pres, a, K, dq, du, dt, da)) {
            worst = INFINITY;
            break;
        }
        double M[SO_MAX_DOF * SO_MAX_DOF], Mff[SO_MAX_DOF * SO_MAX_DOF];
        so_mass_matrix(m, d, q, M);
        int fi[SO_MAX_DOF], nf = 0;
        for (int i = 0; i < n; i++)
            if (!pres || !pres[i]) fi[nf++] = i;
        for (int r = 0; r < nf; r++)
            for (int c = 0; c < nf; c++) Mff[r * nf + c] = M[fi[r] * n + fi[c]];
        *cond = fmax(*cond, cond1(Mff, nf));
        const double h = 1e-30;
        double e = 0, s = 0; /* this state's largest difference and derivative */
        for (int k = 0; k < K; k++) {
            double complex qc[SO_MAX_DOF], uc[SO_MAX_DOF], ac[SO_MAX_DOF], tc[SO_MAX_DOF];
            for (int i = 0; i < n; i++) {
                qc[i] = q[i] + h * dq[k * n + i] * I;
                uc[i] = u[i] + h * du[k * n + i] * I;
                tc[i] = tau[i] + h * dt[k * n + i] * I;
                ac[i] = a[i];
            }
            if (so_mixed_cs(m, dc, qc, uc, pres, ac, tc)) {
                worst = INFINITY;
                break;
            }
            for (int i = 0; i < n; i++) {
                if (pres && pres[i]) {
                    if (da[k * n + i] != 0.0) *zero_ok = 0;
                    continue;
                }
                double ref = cimag(ac[i]) / h;
                e = fmax(e, fabs(da[k * n + i] - ref));
                s = fmax(s, fabs(ref));
            }
        }
        worst = fmax(worst, e / s);
    }
    so_data_cs_free(dc);
    so_data_free(d);
    return worst;
}

/* prescribed masks from a list of free coordinate names; returns the
 * number of names the model does not have */
static int mask_free(const so_model *m, const char *const *names, int *pres)
{
    int missing = 0;
    for (int i = 0; i < m->ndof; i++) pres[i] = 1;
    for (int k = 0; names[k]; k++) {
        int found = 0;
        for (int i = 0; i < m->ndof; i++)
            if (!strcmp(m->dof_name[i], names[k])) pres[i] = 0, found = 1;
        missing += !found;
    }
    return missing;
}

static void test_mixed_tangent(void)
{
    so_error err = {0};
    so_model *leg = so_model_default(&err);
    so_model *br = so_model_parse(branched_sd, "branched.sd", &err);
    if (!tap_ok(leg && br && br->planar && br->planar_root, "the leg and a branched planar model (%s)",
                br ? "ok" : err.msg))
        return;
    static const char *const knee_ankle[] = {"knee_angle", "ankle_angle", NULL};
    static const char *const hip_knee_ankle[] = {"hip_angle", "knee_angle", "ankle_angle", NULL};
    static const char *const tx_knee[] = {"pelvis_tx", "knee_angle", NULL};
    static const char *const tx_only[] = {"pelvis_tx", NULL};
    /* the branched model's coordinates are named after its bodies */
    static const char *const br_limbs[] = {"tibia_q", "shank2_q", "foot2_q", NULL};
    static const char *const br_hips[] = {"femur_q", "femur2_q", NULL};
    struct {
        const so_model *m;
        const char *const *free; /* NULL: every coordinate free (so_forward's tangent) */
        const char *what;
    } cases[] = {
        {leg, knee_ankle, "leg, knee and ankle free (the passive search)"},
        {leg, hip_knee_ankle, "leg, hip, knee and ankle free"},
        {leg, tx_knee, "leg, pelvis_tx and knee free (a translation)"},
        {leg, tx_only, "leg, only pelvis_tx free"},
        {leg, NULL, "leg, all free (the planar root as one joint)"},
        {br, br_limbs, "branched model, a knee, the other limb's slider and foot free"},
        {br, br_hips, "branched model, both hips free"},
        {br, NULL, "branched model, all free"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int pres[SO_MAX_DOF], zero_ok, missing = 0;
        if (cases[c].free) missing = mask_free(cases[c].m, cases[c].free, pres);
        double cond;
        double e = mixed_vs_cs(cases[c].m, cases[c].free ? pres : NULL, 40, 11u + (unsigned)c, &zero_ok, &cond);
        tap_ok(e < REL_TOL && zero_ok && !missing,
               "tangent = complex step, %s: max relative difference %.3g (< %g), cond(M_FF) up to %.3g%s",
               cases[c].what, e, REL_TOL, cond, zero_ok ? "" : ", a prescribed entry is not 0");
    }
    /* the 3-D algorithms have no real tangent: the caller falls back */
    so_model *m3 = malloc(sizeof *m3);
    *m3 = *leg;
    m3->planar = m3->planar_root = 0;
    so_data *d = so_data_create(m3);
    double z[SO_MAX_DOF] = {0}, out[SO_MAX_DOF];
    tap_ok(so_mixed_tangent(m3, d, z, z, NULL, z, 1, z, z, NULL, out) == SO_EINPUT,
           "a model that is not planar: SO_EINPUT (complex step instead)");
    so_data_free(d);
    free(m3);
    so_model_free(br);
    so_model_free(leg);
}

/* The simulation's right-hand-side derivatives (Newton matrix columns and
 * sensitivity right-hand sides), real against complex step, at states
 * near the built-in swing and random directions. */
static void sim_case(const so_model *m, const so_traj *sw, const char *const *free, so_drive drive,
                     const so_ligaments *lig, const char *what)
{
    so_sim_opts o;
    so_sim_defaults(&o);
    o.drive = drive;
    int pres[SO_MAX_DOF];
    if (!tap_ok(!mask_free(m, free, pres), "%s: the model has these coordinates", what)) return;
    int nf = 0;
    for (int i = 0; i < m->ndof; i++) {
        o.prescribed[i] = pres[i];
        o.passive[i] = !pres[i] && drive == SO_DRIVE_ZERO;
        nf += !pres[i];
    }
    if (lig) {
        o.extra = so_ligament_extra;
        o.extra_user = (void *)lig;
    }
    so_error err = {0};
    unsigned seed = 7;
    double worst = 0;
    int rc = 0;
    const int ny = 2 * nf, K = ny < 8 ? ny : 8;
    for (int trial = 0; trial < 30 && !rc; trial++) {
        double t = sw->t[0] + (sw->t[sw->n - 1] - sw->t[0]) * (0.5 + 0.5 * frand(&seed));
        double q[SO_MAX_DOF], u[SO_MAX_DOF], y[2 * SO_MAX_DOF];
        so_swing_eval(sw, t, q, u, NULL);
        for (int f = 0, i = 0; i < m->ndof; i++)
            if (!pres[i]) {
                y[f] = q[i] + 0.2 * frand(&seed);
                y[nf + f] = u[i] + 2.0 * frand(&seed);
                f++;
            }
        double vs[8][2 * SO_MAX_DOF], o_re[8][2 * SO_MAX_DOF], o_cs[8][2 * SO_MAX_DOF];
        const double *v[8];
        double *pr[8], *pc[8];
        for (int k = 0; k < K; k++) {
            /* odd trials: the unit directions of the Newton matrix's columns */
            for (int r = 0; r < ny; r++) vs[k][r] = trial % 2 ? (r == k) : frand(&seed);
            v[k] = vs[k];
            pr[k] = o_re[k];
            pc[k] = o_cs[k];
        }
        rc = so_sim_rhs_dirs(m, sw, &o, 0, t, y, K, v, pr, &err);
        if (!rc) rc = so_sim_rhs_dirs(m, sw, &o, 1, t, y, K, v, pc, &err);
        double e = 0, s = 0;
        for (int k = 0; !rc && k < K; k++)
            for (int r = 0; r < ny; r++) {
                e = fmax(e, fabs(o_re[k][r] - o_cs[k][r]));
                s = fmax(s, fabs(o_cs[k][r]));
            }
        if (!rc) worst = fmax(worst, e / s);
    }
    tap_ok(!rc && worst < REL_TOL, "right-hand-side derivatives, tangent = complex step, %s: %.3g (< %g)%s%s",
           what, worst, REL_TOL, rc ? ": " : "", rc ? err.msg : "");
}

static void test_sim_dirs(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *sw = NULL;
    if (!tap_ok(m && !so_swing_default(m, &sw, &err), "the built-in leg and swing")) return;
    so_ligament_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.knee = 1;
    so_ligaments lig;
    int lrc = so_ligament_build(m, &spec, &lig, NULL, &err);
    tap_ok(lrc == 0 && lig.n == 1, "the knee ligament (%s)", lrc ? err.msg : "ok");
    static const char *const knee_ankle[] = {"knee_angle", "ankle_angle", NULL};
    static const char *const three[] = {"hip_angle", "knee_angle", "ankle_angle", NULL};
    static const char *const tx_knee[] = {"pelvis_tx", "knee_angle", NULL};
    static const char *const all[] = {"pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle", "knee_angle",
                                      "ankle_angle", NULL};
    sim_case(m, sw, knee_ankle, SO_DRIVE_ZERO, NULL, "passive knee and ankle");
    sim_case(m, sw, knee_ankle, SO_DRIVE_ZERO, &lig, "passive knee and ankle with the knee ligament");
    sim_case(m, sw, three, SO_DRIVE_ZERO, &lig, "passive hip, knee, ankle with the ligament");
    sim_case(m, sw, tx_knee, SO_DRIVE_CONSISTENT, NULL, "pelvis_tx and knee driven by the swing's torques");
    sim_case(m, sw, all, SO_DRIVE_ZERO, NULL, "everything free (8 of 12 directions)");
    so_traj_delete(sw);
    so_model_free(m);
}

int main(void)
{
    test_mixed_tangent();
    test_sim_dirs();
    return tap_done();
}
