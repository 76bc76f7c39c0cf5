/* The 3-D joint types of the .sd parser (gimbal, ujoint, bushing,
 * cylinder), each in a small three-body chain with full inertia tensors,
 * offsets, oblique axes and oblique gravity, checked against identities
 * that hold for any correct Lagrangian dynamics (q' = u for every
 * coordinate here):
 *
 *  - power balance: along q' = u, u' = forward(q, u, tau) the total energy
 *    E = K + V changes at the rate u . tau (d/dt dL/du - dL/dq = tau, dotted
 *    with u; Goldstein, Classical Mechanics, 3rd ed., sec. 2.7).  dE/dt is
 *    a central difference of so_energy along that direction, Richardson-
 *    extrapolated (error O(h^4));
 *  - the mass matrix is symmetric positive definite, and u^T M u = 2 K with
 *    K from so_energy (link velocities, a separate code path from CRBA);
 *  - inverse dynamics equals M udot + c (RNEA against CRBA + bias);
 *  - forward(q, u, inverse(q, u, udot)) = udot. */
#include "swingopt/dynamics.h"
#include "../tap.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Three bodies: a pin to ground, the joint under test, a pin below it.  The
 * inertias are full, symmetric, positive definite and obey the triangle
 * inequality of principal moments. */
static const char sd_fmt[] =
    "gravity = 0.7 -9.81 1.3\n"
    "body = base inb = ground joint = pin\n"
    "mass = 2.5\n"
    "inertia = 0.040 0.004 -0.002\n 0.004 0.030 0.003\n -0.002 0.003 0.035\n"
    "bodytojoint = 0.02 0.15 -0.01\ninbtojoint = 0 0 0\npin = 0.2 0.1 1\n"
    "body = mid inb = base joint = %s\n"
    "mass = 3.2\n"
    "inertia = 0.060 -0.005 0.004\n -0.005 0.020 0.006\n 0.004 0.006 0.055\n"
    "bodytojoint = -0.03 0.21 0.04\ninbtojoint = 0.01 -0.14 0.02\n"
    "%s"
    "body = tip inb = mid joint = pin\n"
    "mass = 1.4\n"
    "inertia = 0.012 0.001 0.002\n 0.001 0.009 -0.001\n 0.002 -0.001 0.010\n"
    "bodytojoint = 0.05 0.12 0.02\ninbtojoint = -0.02 -0.19 0.03\npin = 1 0.3 -0.2\n";

static const struct {
    const char *type, *axes;
    int ndof; /* of the joint under test */
} joints[] = {
    {"gimbal", "pin = 1 0.2 0\npin = 0 1 0.3\npin = 0.1 0 1\n", 3},
    {"ujoint", "pin = 1 0 0.2\npin = 0.3 1 0\n", 2},
    {"bushing", "pin = 1 0 0\npin = 0.2 1 0\npin = 0 0.3 1\n"
                "pin = 1 0.1 0\npin = 0 1 0\npin = 0 0.2 1\n", 6},
    {"cylinder", "pin = 0.3 0.4 1\n", 2},
};

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0;
}

static double energy(const so_model *m, so_data *d, const double *q, const double *u)
{
    double k, v;
    so_energy(m, d, q, u, &k, &v);
    return k + v;
}

/* dE/dt along (q', u') = (u, udot) by a central difference with step h */
static double dEdt(const so_model *m, so_data *d, const double *q, const double *u,
                   const double *udot, double h)
{
    double qp[SO_MAX_DOF], up[SO_MAX_DOF], qm[SO_MAX_DOF], um[SO_MAX_DOF];
    for (int i = 0; i < m->ndof; i++) {
        qp[i] = q[i] + h * u[i], up[i] = u[i] + h * udot[i];
        qm[i] = q[i] - h * u[i], um[i] = u[i] - h * udot[i];
    }
    return (energy(m, d, qp, up) - energy(m, d, qm, um)) / (2 * h);
}

/* Cholesky without pivoting: 1 if every pivot is positive */
static int spd(const double *M, int n)
{
    double L[SO_MAX_DOF * SO_MAX_DOF];
    memcpy(L, M, sizeof(double) * (size_t)(n * n));
    for (int j = 0; j < n; j++) {
        double s = L[j * n + j];
        for (int k = 0; k < j; k++) s -= L[j * n + k] * L[j * n + k];
        if (!(s > 0)) return 0;
        L[j * n + j] = sqrt(s);
        for (int i = j + 1; i < n; i++) {
            double t = L[i * n + j];
            for (int k = 0; k < j; k++) t -= L[i * n + k] * L[j * n + k];
            L[i * n + j] = t / L[j * n + j];
        }
    }
    return 1;
}

static void check_joint(int which)
{
    const char *type = joints[which].type;
    char text[4096];
    snprintf(text, sizeof text, sd_fmt, type, joints[which].axes);
    so_error err = {0};
    so_model *m = so_model_parse(text, type, &err);
    if (!tap_ok(m != NULL, "%s: model parses (%s)", type, m ? "ok" : err.msg)) return;
    const int n = m->ndof;
    tap_ok(n == 2 + joints[which].ndof && !m->planar,
           "%s: %d coordinates (want %d), 3-D algorithms (planar = %d)", type, n,
           2 + joints[which].ndof, m->planar);
    so_data *d = so_data_create(m);
    unsigned seed = 12345u + (unsigned)which;
    double e_pow = 0, e_sym = 0, e_ke = 0, e_rnea = 0, e_trip = 0;
    int all_spd = 1, fwd_ok = 1;
    const int nstates = 40;
    for (int s = 0; s < nstates; s++) {
        double q[SO_MAX_DOF], u[SO_MAX_DOF], tau[SO_MAX_DOF], udot[SO_MAX_DOF];
        for (int i = 0; i < n; i++) {
            q[i] = 1.5 * frand(&seed);
            u[i] = 3.0 * frand(&seed);
            tau[i] = 20.0 * frand(&seed);
        }
        /* power balance */
        if (so_forward(m, d, q, u, tau, udot)) { fwd_ok = 0; continue; }
        double power = 0, pscale = 0;
        for (int i = 0; i < n; i++) power += u[i] * tau[i], pscale += fabs(u[i] * tau[i]);
        /* the step shrinks with the state's own time scale: near gimbal
         * singularities |udot| reaches 1e4-1e5 */
        double amax0 = 0;
        for (int i = 0; i < n; i++) amax0 = fmax(amax0, fabs(udot[i]));
        double h = 1e-3 / sqrt(1.0 + amax0 / 10.0);
        double D1 = dEdt(m, d, q, u, udot, h), D2 = dEdt(m, d, q, u, udot, h / 2);
        double rate = (4 * D2 - D1) / 3;
        double ke, pe;
        so_energy(m, d, q, u, &ke, &pe);
        e_pow = fmax(e_pow, fabs(rate - power) / (pscale + fabs(ke) + fabs(pe)));

        /* mass matrix */
        double M[SO_MAX_DOF * SO_MAX_DOF], Mmax = 0;
        so_mass_matrix(m, d, q, M);
        for (int i = 0; i < n * n; i++) Mmax = fmax(Mmax, fabs(M[i]));
        for (int i = 0; i < n; i++)
            for (int j = 0; j < i; j++) e_sym = fmax(e_sym, fabs(M[i * n + j] - M[j * n + i]) / Mmax);
        all_spd = all_spd && spd(M, n);
        double uMu = 0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) uMu += u[i] * M[i * n + j] * u[j];
        e_ke = fmax(e_ke, fabs(uMu - 2 * ke) / (2 * ke));

        /* RNEA against M udot + c, and the round trip */
        double a[SO_MAX_DOF], t[SO_MAX_DOF], c[SO_MAX_DOF], back[SO_MAX_DOF];
        for (int i = 0; i < n; i++) a[i] = 30.0 * frand(&seed);
        so_inverse(m, d, q, u, a, t);
        so_bias(m, d, q, u, c);
        double tmax = 0, amax = 0;
        for (int i = 0; i < n; i++) tmax = fmax(tmax, fabs(t[i])), amax = fmax(amax, fabs(a[i]));
        for (int i = 0; i < n; i++) {
            double Ma = c[i];
            for (int j = 0; j < n; j++) Ma += M[i * n + j] * a[j];
            e_rnea = fmax(e_rnea, fabs(Ma - t[i]) / tmax);
        }
        if (so_forward(m, d, q, u, t, back)) { fwd_ok = 0; continue; }
        for (int i = 0; i < n; i++) e_trip = fmax(e_trip, fabs(back[i] - a[i]) / amax);
    }
    tap_ok(fwd_ok, "%s: forward dynamics solves at all %d states", type, nstates);
    /* Richardson-extrapolated central difference: the error falls as h^4
     * (measured: 100x per factor sqrt(10) in h) to ~1e-11 at these steps,
     * and rounding (~eps E / h) stays below that; 1e-9 leaves room and
     * still catches a wrong Coriolis, gravity or inertia term (O(1)) */
    tap_ok(e_pow < 1e-9, "%s: dE/dt = u . tau along the motion (max rel error %.2e)", type, e_pow);
    tap_ok(e_sym < 1e-14, "%s: mass matrix symmetric (max rel asymmetry %.2e)", type, e_sym);
    tap_ok(all_spd, "%s: mass matrix positive definite at every state", type);
    tap_ok(e_ke < 1e-12, "%s: u^T M u = 2 K (max rel error %.2e)", type, e_ke);
    tap_ok(e_rnea < 1e-12, "%s: inverse = M udot + c (max rel error %.2e)", type, e_rnea);
    tap_ok(e_trip < 1e-10, "%s: forward(inverse(udot)) = udot (max rel error %.2e)", type, e_trip);
    so_data_free(d);
    so_model_free(m);
}

int main(void)
{
    for (int j = 0; j < (int)(sizeof joints / sizeof joints[0]); j++) check_joint(j);
    return tap_done();
}
