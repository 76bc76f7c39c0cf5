/* Dynamics core against closed forms and independent derivations. */
#include "swingopt/dynamics.h"
#include "swingopt/dynamics_cs.h"
#include "dynamics/sincos.h"
#include "../tap.h"

#include <math.h>
#include <string.h>

/* Double pendulum hanging along -y, pins about z; the same numbers as in
 * two_link_sd below. */
static const double m1 = 3.0, m2 = 2.0, I1 = 0.05, I2 = 0.02;
static const double l1 = 0.5, lc1 = 0.2, lc2 = 0.3, g = 9.81;

static const char two_link_sd[] =
    "gravity = 0 -9.81 0\n"
    "body = upper inb = ground joint = pin\n"
    "mass = 3.0\ninertia = 0.06 0.01 0.05\n"
    "bodytojoint = 0 0.2 0\ninbtojoint = 0 0 0\npin = 0 0 1\n"
    "body = lower inb = upper joint = pin\n"
    "mass = 2.0\n"
    "inertia = 0.03 0.004 0\n 0.004 0.01 0\n 0 0 0.02\n"
    "bodytojoint = 0 0.3 0\ninbtojoint = 0 -0.3 0\npin = 0 0 1\n";

static double frand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0;
}

static void two_link_closed_form(const double q[2], const double u[2], double M[4], double c[2])
{
    double c2 = cos(q[1]), s2 = sin(q[1]);
    M[0] = I1 + I2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2);
    M[1] = M[2] = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    M[3] = I2 + m2 * lc2 * lc2;
    double h = m2 * l1 * lc2 * s2;
    double G1 = m1 * g * lc1 * sin(q[0]) + m2 * g * (l1 * sin(q[0]) + lc2 * sin(q[0] + q[1]));
    double G2 = m2 * g * lc2 * sin(q[0] + q[1]);
    c[0] = -h * (2 * u[0] * u[1] + u[1] * u[1]) + G1;
    c[1] = h * u[0] * u[0] + G2;
}

static void test_two_link(void)
{
    so_error err = {0};
    so_model *m = so_model_parse(two_link_sd, "two_link.sd", &err);
    if (!tap_ok(m != NULL, "two-link model parses (%s)", m ? "ok" : err.msg)) return;
    so_data *d = so_data_create(m);
    unsigned seed = 7;
    double emax_M = 0, emax_c = 0, emax_f = 0;
    for (int k = 0; k < 200; k++) {
        double q[2] = {3 * frand(&seed), 3 * frand(&seed)}, u[2] = {5 * frand(&seed), 5 * frand(&seed)};
        double M[4], c[2], Mw[4], cw[2];
        so_mass_matrix(m, d, q, M);
        so_bias(m, d, q, u, c);
        two_link_closed_form(q, u, Mw, cw);
        for (int i = 0; i < 4; i++) emax_M = fmax(emax_M, fabs(M[i] - Mw[i]));
        for (int i = 0; i < 2; i++) emax_c = fmax(emax_c, fabs(c[i] - cw[i]));
        /* forward dynamics inverts M udot + c = tau */
        double tau[2] = {4 * frand(&seed), 4 * frand(&seed)}, udot[2];
        so_forward(m, d, q, u, tau, udot);
        for (int i = 0; i < 2; i++)
            emax_f = fmax(emax_f, fabs(Mw[2 * i] * udot[0] + Mw[2 * i + 1] * udot[1] + cw[i] - tau[i]));
    }
    TAP_NEAR(emax_M, 0, 1e-13, "two-link mass matrix vs closed form, max abs error (kg m^2)");
    TAP_NEAR(emax_c, 0, 1e-12, "two-link bias forces vs closed form, max abs error (N m)");
    TAP_NEAR(emax_f, 0, 1e-11, "two-link forward dynamics residual vs closed form (N m)");
    so_data_free(d);
    so_model_free(m);
}

static void test_leg(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    if (!tap_ok(m != NULL, "default leg model parses (%s)", m ? "ok" : err.msg)) return;
    tap_ok(m->ndof == 6 && !strcmp(m->dof_name[2], "pelvis_rotation") &&
               !strcmp(m->dof_name[5], "ankle_angle"),
           "leg has 6 coordinates in SD/FAST order (ndof %d)", m->ndof);
    TAP_NEAR(m->total_mass, 11.77 + 7.76 + 3.71 + 1.45, 1e-12, "leg total mass (kg)");
    so_data *d = so_data_create(m);
    const int n = m->ndof;
    unsigned seed = 11;
    double e_crba = 0, e_ke = 0, e_mix = 0, e_com = 0, e_fwd = 0;
    for (int k = 0; k < 100; k++) {
        double q[6], u[6], udot[6], tau[6], c[6], M[36];
        for (int i = 0; i < n; i++) {
            q[i] = frand(&seed) * (i < 2 ? 1.0 : 1.5);
            u[i] = 3 * frand(&seed);
            udot[i] = 20 * frand(&seed);
        }
        so_inverse(m, d, q, u, udot, tau);
        so_mass_matrix(m, d, q, M);
        so_bias(m, d, q, u, c);
        /* CRBA against RNEA: tau = M udot + c */
        for (int i = 0; i < n; i++) {
            double s = c[i];
            for (int j = 0; j < n; j++) s += M[i * n + j] * udot[j];
            e_crba = fmax(e_crba, fabs(s - tau[i]) / (1 + fabs(tau[i])));
        }
        /* kinetic energy from link velocities against 1/2 u'Mu */
        double ke, pe, uMu = 0;
        so_energy(m, d, q, u, &ke, &pe);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) uMu += u[i] * M[i * n + j] * u[j];
        e_ke = fmax(e_ke, fabs(ke - 0.5 * uMu));
        /* forward inverts inverse */
        double ud2[6];
        so_forward(m, d, q, u, tau, ud2);
        for (int i = 0; i < n; i++) e_fwd = fmax(e_fwd, fabs(ud2[i] - udot[i]));
        /* mixed: prescribe a random subset, recover the rest */
        int pres[6];
        double um[6], tm[6];
        for (int i = 0; i < n; i++) {
            pres[i] = frand(&seed) > 0;
            um[i] = pres[i] ? udot[i] : 1e300;
            tm[i] = pres[i] ? 1e300 : tau[i];
        }
        so_mixed(m, d, q, u, pres, um, tm);
        for (int i = 0; i < n; i++)
            e_mix = fmax(e_mix, fmax(fabs(um[i] - udot[i]), fabs(tm[i] - tau[i]) / (1 + fabs(tau[i]))));
        /* pelvis translational forces = total mass x (COM acc - g) */
        double pc[3], vc[3], ac[3];
        so_com_motion(m, d, q, u, udot, pc, vc, ac);
        e_com = fmax(e_com, fabs(tau[0] - m->total_mass * ac[0]));
        e_com = fmax(e_com, fabs(tau[1] - m->total_mass * (ac[1] + 9.81)));
    }
    TAP_NEAR(e_crba, 0, 1e-12, "leg: RNEA tau = CRBA M udot + c (max relative error)");
    TAP_NEAR(e_ke, 0, 1e-12, "leg: kinetic energy from link velocities = u'Mu/2 (J)");
    TAP_NEAR(e_fwd, 0, 1e-10, "leg: forward(inverse(udot)) = udot (rad/s^2)");
    TAP_NEAR(e_mix, 0, 1e-10, "leg: mixed problem recovers free udot and prescribed tau");
    TAP_NEAR(e_com, 0, 1e-10, "leg: pelvis_tx/ty forces = total mass (COM acc - g) (N)");

    /* reference pose geometry: hip 0.0661 below the pelvis COM, ankle
     * below the knee by 0.18854 + 0.243 */
    double q0[6] = {0, 0, 0, 0, 0, 0}, hip[3], knee[3], ankle[3], pel[3];
    so_joint_centre(m, d, q0, so_model_body(m, "femur"), hip);
    so_joint_centre(m, d, q0, so_model_body(m, "tibia"), knee);
    so_joint_centre(m, d, q0, so_model_body(m, "calcn"), ankle);
    so_joint_centre(m, d, q0, so_model_body(m, "pelvis"), pel);
    TAP_NEAR(pel[0], 0, 1e-15, "pelvis origin at ground origin in the reference pose");
    TAP_NEAR(hip[0], -0.0707, 1e-12, "hip x = -0.0707 (below the pelvis COM)");
    TAP_NEAR(hip[1], -0.0661, 1e-12, "hip y = -0.0661");
    TAP_NEAR(knee[1] - hip[1], -(0.18777 + 0.24588), 1e-12, "thigh length (m)");
    TAP_NEAR(ankle[1] - knee[1], -(0.18854 + 0.243), 1e-12, "shank length (m)");
    /* a flexed hip moves the knee forward: sign convention */
    double q1[6] = {0, 0, 0, 0.5, 0, 0};
    so_joint_centre(m, d, q1, so_model_body(m, "tibia"), knee);
    TAP_NEAR(knee[0], -0.0707 + 0.43365 * sin(0.5), 1e-12, "hip flexion +0.5 rad moves the knee forward");
    so_data_free(d);
    so_model_free(m);
}

/* Complex step against the real algorithms: Re part equals the real
 * result, Im/h of a udot perturbation is a column of M (exact, since tau is
 * linear in udot), and the q derivative matches central differences. */
static void test_complex_step(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_data *d = so_data_create(m);
    so_data_cs *dc = so_data_cs_create(m);
    const int n = m->ndof;
    unsigned seed = 3;
    double e_re = 0, e_M = 0, e_fd = 0, e_fwd = 0;
    const double h = 1e-30;
    for (int k = 0; k < 20; k++) {
        double q[6], u[6], udot[6], tau[6], M[36];
        for (int i = 0; i < n; i++) { q[i] = frand(&seed); u[i] = 2 * frand(&seed); udot[i] = 10 * frand(&seed); }
        so_inverse(m, d, q, u, udot, tau);
        so_mass_matrix(m, d, q, M);
        for (int j = 0; j < n; j++) {
            double complex qc[6], uc[6], ac[6], tc[6];
            for (int i = 0; i < n; i++) { qc[i] = q[i]; uc[i] = u[i]; ac[i] = udot[i]; }
            ac[j] += h * I;
            so_inverse_cs(m, dc, qc, uc, ac, tc);
            for (int i = 0; i < n; i++) {
                e_re = fmax(e_re, fabs(creal(tc[i]) - tau[i]));
                e_M = fmax(e_M, fabs(cimag(tc[i]) / h - M[i * n + j]));
            }
            ac[j] = udot[j];
            qc[j] += h * I;
            so_inverse_cs(m, dc, qc, uc, ac, tc);
            double qp[6], qm[6], tp[6], tm[6], eps = 1e-6;
            for (int i = 0; i < n; i++) qp[i] = qm[i] = q[i];
            qp[j] += eps; qm[j] -= eps;
            so_inverse(m, d, qp, u, udot, tp);
            so_inverse(m, d, qm, u, udot, tm);
            for (int i = 0; i < n; i++)
                e_fd = fmax(e_fd, fabs(cimag(tc[i]) / h - (tp[i] - tm[i]) / (2 * eps)) / (1 + fabs(tau[i])));
            /* forward dynamics: d udot / d tau_j = column j of M^-1 */
            double complex tcx[6], udc[6];
            for (int i = 0; i < n; i++) { qc[i] = q[i]; tcx[i] = tau[i]; }
            tcx[j] += h * I;
            so_forward_cs(m, dc, qc, uc, tcx, udc);
            double Mcol[6];
            for (int i = 0; i < n; i++) Mcol[i] = 0;
            for (int i = 0; i < n; i++)
                for (int l = 0; l < n; l++) Mcol[i] += M[i * n + l] * cimag(udc[l]) / h;
            for (int i = 0; i < n; i++) e_fwd = fmax(e_fwd, fabs(Mcol[i] - (i == j)));
        }
    }
    TAP_NEAR(e_re, 0, 1e-12, "complex step: real part equals the real RNEA (N m)");
    TAP_NEAR(e_M, 0, 1e-12, "complex step: d tau / d udot = CRBA mass matrix");
    TAP_NEAR(e_fd, 0, 1e-7, "complex step: d tau / d q matches central differences (relative, h=1e-6)");
    TAP_NEAR(e_fwd, 0, 1e-11, "complex step: M (d udot / d tau) = identity");
    so_data_cs_free(dc);
    so_data_free(d);
    so_model_free(m);
}

/* The planar algebra against the 3-D algorithms on the same model. */
static void test_planar_vs_3d(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    tap_ok(m->planar == 1, "the leg is recognised as planar");
    so_model *m3 = malloc(sizeof *m3);
    *m3 = *m;
    m3->planar = 0;
    so_data *d = so_data_create(m), *d3 = so_data_create(m3);
    so_data_cs *dc = so_data_cs_create(m), *dc3 = so_data_cs_create(m3);
    unsigned seed = 5;
    double e_tau = 0, e_M = 0, e_f = 0, e_cs = 0;
    for (int k = 0; k < 50; k++) {
        double q[6], u[6], a[6], t1[6], t3[6], M1[36], M3[36], f1[6], f3[6];
        for (int i = 0; i < 6; i++) { q[i] = 2 * frand(&seed); u[i] = 4 * frand(&seed); a[i] = 30 * frand(&seed); }
        so_inverse(m, d, q, u, a, t1);
        so_inverse(m3, d3, q, u, a, t3);
        so_mass_matrix(m, d, q, M1);
        so_mass_matrix(m3, d3, q, M3);
        so_forward(m, d, q, u, t1, f1);
        so_forward(m3, d3, q, u, t1, f3);
        for (int i = 0; i < 6; i++) {
            e_tau = fmax(e_tau, fabs(t1[i] - t3[i]) / (1 + fabs(t3[i])));
            e_f = fmax(e_f, fabs(f1[i] - f3[i]) / (1 + fabs(f3[i])));
        }
        for (int i = 0; i < 36; i++) e_M = fmax(e_M, fabs(M1[i] - M3[i]));
        double complex qc[6], uc[6], ac[6], tc1[6], tc3[6];
        for (int i = 0; i < 6; i++) { qc[i] = q[i] + (i == k % 6 ? 1e-30 * I : 0); uc[i] = u[i]; ac[i] = a[i]; }
        so_inverse_cs(m, dc, qc, uc, ac, tc1);
        so_inverse_cs(m3, dc3, qc, uc, ac, tc3);
        for (int i = 0; i < 6; i++) e_cs = fmax(e_cs, fabs(cimag(tc1[i]) - cimag(tc3[i])) / 1e-30 / (1 + fabs(t3[i])));
    }
    TAP_NEAR(e_tau, 0, 1e-12, "planar RNEA = 3-D RNEA (max relative difference)");
    TAP_NEAR(e_M, 0, 1e-13, "planar CRBA = 3-D CRBA (kg m^2)");
    TAP_NEAR(e_f, 0, 1e-11, "planar forward = 3-D forward (relative)");
    TAP_NEAR(e_cs, 0, 1e-11, "planar complex step = 3-D complex step (relative)");
    /* a model with an out-of-plane axis is not planar */
    so_model *mg = so_model_parse("body = a inb = ground joint = pin\nmass = 1\ninertia = 1 1 1\npin = 1 0 0\n",
                                  "x.sd", &err);
    tap_ok(mg && mg->planar == 0, "a pin about x makes the model non-planar");
    so_model_free(mg);
    so_data_cs_free(dc); so_data_cs_free(dc3);
    so_data_free(d); so_data_free(d3);
    free(m3);
    so_model_free(m);
}

/* The joint transforms' sincos against libm. */
static void test_sincos(void)
{
    unsigned seed = 9;
    double worst = 0, wx = 0;
    for (int k = 0; k < 1000000; k++) {
        double x = k < 1000 ? (k - 500) * (M_PI / 4) : (k < 2000 ? ldexp(frand(&seed), -(k % 60)) : 200 * frand(&seed));
        if (k % 100000 == 7) x = 99999.5 * frand(&seed);
        double s, c;
        so_sincos(x, &s, &c);
        double es = fabs(s - sin(x)) / fmax(fabs(sin(x)), 1e-300), ec = fabs(c - cos(x)) / fmax(fabs(cos(x)), 1e-300);
        /* relative error in ulp, except near zeros of the function where
         * the absolute error (in ulp of 1) is what matters */
        double e = fmin(fmax(es, ec) / 2.220446049250313e-16, fmax(fabs(s - sin(x)), fabs(c - cos(x))) / 2.220446049250313e-16);
        if (e > worst) { worst = e; wx = x; }
    }
    tap_ok(worst <= 4, "so_sincos within 4 ulp of libm over 1e6 arguments (worst %.2f ulp at x = %.17g)", worst, wx);
    double s, c;
    so_sincos(NAN, &s, &c);
    tap_ok(isnan(s) && isnan(c), "so_sincos(NaN) is NaN");
    so_sincos(1e7, &s, &c);
    tap_ok(s == sin(1e7) && c == cos(1e7), "so_sincos falls back to libm for large arguments");
}

int main(void)
{
    test_sincos();
    test_planar_vs_3d();
    test_complex_step();
    test_two_link();
    test_leg();
    return tap_done();
}
