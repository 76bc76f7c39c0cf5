/* OpenSim import and the moving knee: mass and centre of mass against the
 * XML numbers by hand, SIMM's spline against an independent formulation,
 * energy conservation, inverse-forward round trip, inverse dynamics against
 * Lagrange's equations, the .sd round trip, the 3-D reduction and hostile
 * inputs. */
#include "swingopt/dynamics.h"
#include "swingopt/dynamics_cs.h"
#include "swingopt/osim.h"
#include "swingopt/simulate.h"
#include "../tap.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char path_gait[4096], path_3d[4096], path_pat[4096];

/* ---- the reference spline ------------------------------------------------
 * From the documented algorithm (SIMM's spline: a cubic spline with
 * continuous second derivative whose third derivative on the first and last
 * interval equals that of the cubic through the four end knots; with three
 * knots, zero third derivative at the ends; beyond the ends, the tangent
 * line), in second-derivative form: unknowns M_i = S''(x_i), dense Gaussian
 * elimination with partial pivoting, evaluation by the textbook formula. */
typedef struct refspline { int n; double x[16], y[16], M[16]; } refspline;

static double dd3(const double *x, const double *y)
{
    double a[4];
    for (int i = 0; i < 4; i++) a[i] = y[i];
    for (int l = 1; l < 4; l++)
        for (int i = 3; i >= l; i--) a[i] = (a[i] - a[i - 1]) / (x[i] - x[i - l]);
    return a[3];
}

static void ref_init(refspline *s, int n, const double *x, const double *y)
{
    s->n = n;
    memcpy(s->x, x, n * sizeof *x);
    memcpy(s->y, y, n * sizeof *y);
    double A[16][17];
    memset(A, 0, sizeof A);
    if (n == 2) { s->M[0] = s->M[1] = 0; return; }
    double h0 = x[1] - x[0], hl = x[n - 1] - x[n - 2];
    /* (M1 - M0)/h0 = 6 f[x0..x3]; three knots: M1 = M0 */
    A[0][0] = -1.0 / h0; A[0][1] = 1.0 / h0; A[0][n] = n > 3 ? 6.0 * dd3(x, y) : 0.0;
    A[n - 1][n - 2] = -1.0 / hl; A[n - 1][n - 1] = 1.0 / hl;
    A[n - 1][n] = n > 3 ? 6.0 * dd3(x + n - 4, y + n - 4) : 0.0;
    for (int i = 1; i < n - 1; i++) {
        double ha = x[i] - x[i - 1], hb = x[i + 1] - x[i];
        A[i][i - 1] = ha; A[i][i] = 2 * (ha + hb); A[i][i + 1] = hb;
        A[i][n] = 6 * ((y[i + 1] - y[i]) / hb - (y[i] - y[i - 1]) / ha);
    }
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++) if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
        for (int k = 0; k <= n; k++) { double t = A[c][k]; A[c][k] = A[p][k]; A[p][k] = t; }
        for (int r = 0; r < n; r++) {
            if (r == c) continue;
            double f = A[r][c] / A[c][c];
            for (int k = c; k <= n; k++) A[r][k] -= f * A[c][k];
        }
    }
    for (int i = 0; i < n; i++) s->M[i] = A[i][n] / A[i][i];
}

static double ref_eval(const refspline *s, double t, double *d1, double *d2)
{
    int n = s->n;
    const double *x = s->x, *y = s->y, *M = s->M;
    if (t < x[0] || t > x[n - 1]) {
        int e = t < x[0] ? 0 : n - 1;
        double slope;
        ref_eval(s, x[e], &slope, NULL);
        *d1 = slope;
        *d2 = 0;
        return y[e] + (t - x[e]) * slope;
    }
    int k = 0;
    while (k < n - 2 && t > x[k + 1]) k++;
    double h = x[k + 1] - x[k], A = x[k + 1] - t, B = t - x[k];
    double v = M[k] * A * A * A / (6 * h) + M[k + 1] * B * B * B / (6 * h) +
               (y[k] / h - M[k] * h / 6) * A + (y[k + 1] / h - M[k + 1] * h / 6) * B;
    *d1 = -M[k] * A * A / (2 * h) + M[k + 1] * B * B / (2 * h) - (y[k] / h - M[k] * h / 6) +
          (y[k + 1] / h - M[k + 1] * h / 6);
    if (d2) *d2 = M[k] * A / h + M[k + 1] * B / h;
    return v;
}

/* the knee functions of subject01.osim (translation1, translation2) */
static const double kx1[12] = {-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066,
                               -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2.0944};
static const double ky1[12] = {-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031,
                               -0.005227, -0.005435, -0.005574, -0.005435, -0.00525};
static const double kx2[7] = {-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944};
static const double ky2[7] = {-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396};
static const double kscale = 1.14724;

static void test_spline(void)
{
    struct { int n; const double *x, *y; } sets[3] = {{12, kx1, ky1}, {7, kx2, ky2}, {3, kx2 + 2, ky2 + 2}};
    for (int s = 0; s < 3; s++) {
        so_func f;
        memset(&f, 0, sizeof f);
        f.kind = SO_FN_SIMMSPLINE;
        f.n = sets[s].n;
        f.scale = 1.0;
        memcpy(f.x, sets[s].x, f.n * sizeof(double));
        memcpy(f.y, sets[s].y, f.n * sizeof(double));
        so_error err = {0};
        tap_ok(so_func_init(&f, "t", 1, "spline", &err) == 0, "spline of %d knots initialises", f.n);
        refspline r;
        ref_init(&r, f.n, f.x, f.y);
        double ev = 0, e1 = 0, e2 = 0;
        int npts = 0;
        for (int k = -1; k < f.n; k++) {
            /* knots, and 1/4, 1/2, 3/4 of each interval; 0.3 beyond the ends */
            double lo = k < 0 ? f.x[0] - 0.3 : f.x[k];
            double hi = k < 0 ? f.x[0] : k == f.n - 1 ? f.x[k] + 0.3 : f.x[k + 1];
            for (int j = 0; j < 4; j++) {
                double t = lo + 0.25 * j * (hi - lo);
                double a1, a2, b1, b2;
                double a = so_func_eval(&f, t, &a1, &a2), b = ref_eval(&r, t, &b1, &b2);
                ev = fmax(ev, fabs(a - b));
                e1 = fmax(e1, fabs(a1 - b1));
                if (!(t < f.x[0] || t > f.x[f.n - 1])) e2 = fmax(e2, fabs(a2 - b2));
                npts++;
            }
        }
        tap_ok(ev < 1e-14, "SimmSpline(%d knots) value = reference at %d points: max diff %.2g (< 1e-14)", f.n, npts, ev);
        tap_ok(e1 < 1e-12, "SimmSpline(%d knots) slope = reference: max diff %.2g (< 1e-12)", f.n, e1);
        tap_ok(e2 < 1e-10, "SimmSpline(%d knots) curvature = reference: max diff %.2g (< 1e-10)", f.n, e2);
        double v0 = so_func_eval(&f, f.x[1], NULL, NULL);
        tap_ok(v0 == f.y[1] || fabs(v0 - f.y[1]) < 1e-16, "SimmSpline interpolates knot 2 (%.17g)", v0);
    }
}

/* ---- the imported gait model ---------------------------------------------- */

static void test_mass_com(const so_model *m)
{
    /* subject01.osim's numbers (BodySet and JointSet) */
    static const double mass[6] = {11.3751712907406, 8.9840382307628808, 3.5810008966987099,
                                   0.096588021488839201, 1.20735026861049, 0.20920965454482601};
    refspline s1, s2;
    ref_init(&s1, 12, kx1, ky1);
    ref_init(&s2, 7, kx2, ky2);
    double d;
    double knee[3] = {kscale * ref_eval(&s1, 0, &d, NULL), kscale * ref_eval(&s2, 0, &d, NULL), 0};
    double pel[3] = {0, 1.0149999999999999, 0.02}; /* pelvis_ty default, translation3 0.02 */
    double fem[3], tib[3], tal[3], cal[3], toe[3];
    const double hip[3] = {-0.072437799999999997, -0.067724699999999999, 0.085552400000000001};
    const double ank[3] = {0, -0.42506500000000003, 0};
    const double sub[3] = {-0.054328799999999997, -0.046731500000000002, 0.0088227199999999992};
    const double mtp[3] = {0.183642, -0.0020541600000000002, 0.00110925};
    for (int k = 0; k < 3; k++) {
        fem[k] = pel[k] + hip[k];
        tib[k] = fem[k] + knee[k];
        tal[k] = tib[k] + ank[k];
        cal[k] = tal[k] + sub[k];
        toe[k] = cal[k] + mtp[k];
    }
    const double cp[3] = {-0.072437799999999997, 0, 0}, cf[3] = {0, -0.19503100000000001, 0},
                 ct[3] = {0, -0.184557, 0}, cc[3] = {0.10270799999999999, 0.0308124, 0},
                 cx[3] = {0.035536999999999999, 0.0061624799999999997, -0.017973900000000001};
    const double *org[6] = {pel, fem, tib, tal, cal, toe};
    const double zero3[3] = {0, 0, 0};
    const double *com[6] = {cp, cf, ct, zero3, cc, cx};
    double M = 0, C[3] = {0, 0, 0};
    for (int b = 0; b < 6; b++) {
        M += mass[b];
        for (int k = 0; k < 3; k++) C[k] += mass[b] * (org[b][k] + com[b][k]);
    }
    for (int k = 0; k < 3; k++) C[k] /= M;
    TAP_NEAR(m->total_mass, M, 1e-12, "imported leg mass = pelvis + femur + tibia + talus + calcn + toes (kg)");
    so_data *dd = so_data_create(m);
    double q[6] = {0}, u[6] = {0}, pos[3], vel[3], acc[3];
    q[so_model_dof(m, "pelvis_ty")] = 1.0149999999999999;
    so_com_motion(m, dd, q, u, u, pos, vel, acc);
    TAP_NEAR(pos[0], C[0], 1e-12, "whole-leg COM x at the default posture (m)");
    TAP_NEAR(pos[1], C[1], 1e-12, "whole-leg COM y at the default posture (m)");
    TAP_NEAR(pos[2], C[2], 1e-12, "whole-leg COM z at the default posture (m)");
    /* the foot's Izz about its COM by the parallel-axis theorem */
    static const double izz[3] = {0.0011986099999999999, 0.0041774899999999998, 0.00010189};
    double mf = mass[3] + mass[4] + mass[5], cfoot[2] = {0, 0}, Izf = 0;
    const double *fo[3] = {tal, cal, toe}, *fc[3] = {zero3, cc, cx};
    for (int b = 0; b < 3; b++)
        for (int k = 0; k < 2; k++) cfoot[k] += mass[3 + b] * (fo[b][k] + fc[b][k]) / mf;
    for (int b = 0; b < 3; b++) {
        double dx = fo[b][0] + fc[b][0] - cfoot[0], dy = fo[b][1] + fc[b][1] - cfoot[1];
        Izf += izz[b] + mass[3 + b] * (dx * dx + dy * dy);
    }
    int foot = so_model_body(m, "talus_r");
    tap_ok(foot == 3, "the foot body is talus_r");
    TAP_NEAR(m->body[3].mass, mf, 1e-15, "foot mass = talus + calcn + toes (kg)");
    TAP_NEAR(m->body[3].inertia[8], Izf, 1e-15, "foot Izz about its COM, parallel-axis theorem (kg m^2)");
    /* knee translation wired through: so_model_moving = scale * reference */
    double emax = 0;
    int kd = so_model_dof(m, "knee_angle_r");
    for (double t = -2.3; t <= 2.3; t += 0.0173) {
        double p[3], dp[3], ddp[3], d1, d2a, d1b, d2b;
        so_model_moving(m, kd, t, p, dp, ddp);
        double a = kscale * ref_eval(&s1, t, &d1, &d2a), b = kscale * ref_eval(&s2, t, &d1b, &d2b);
        emax = fmax(emax, fmax(fabs(p[0] - a), fabs(p[1] - b)));
        emax = fmax(emax, fmax(fabs(dp[0] - kscale * d1), fabs(dp[1] - kscale * d1b)) * 1e-2);
    }
    tap_ok(emax < 1e-14, "knee centre p(q) and p'(q) of the model = 1.14724 x reference spline over "
           "-2.3..2.3 rad: max diff %.2g", emax);
    tap_ok(m->dof_role[kd] == SO_ROLE_KNEE && so_model_role_dof(m, SO_ROLE_HIP) == so_model_dof(m, "hip_flexion_r") &&
           so_model_role_dof(m, SO_ROLE_PELVIS_TILT) == so_model_dof(m, "pelvis_tilt") &&
           so_model_role_dof(m, SO_ROLE_ANKLE) == so_model_dof(m, "ankle_angle_r") &&
           so_model_role_dof(m, SO_ROLE_PELVIS_TX) == so_model_dof(m, "pelvis_tx"),
           "roles: pelvis_tilt, pelvis_tx, hip_flexion_r, knee_angle_r, ankle_angle_r");
    tap_ok(strstr(m->note, "the 18 forces of the ForceSet") != NULL, "the note says the 18 forces are ignored");
    so_data_free(dd);
}

static const double q0[6] = {0.1, 0.95, 0.15, 0.5, -1.1, 0.2};
static const double u0[6] = {1.2, -0.3, 0.8, 4.0, -6.0, 3.0};

static void test_energy(const so_model *m)
{
    so_error err = {0};
    so_sim_opts o;
    so_sim_defaults(&o);
    o.drive = SO_DRIVE_ZERO;
    o.q0 = q0;
    o.u0 = u0;
    o.t0 = 0;
    o.t1 = 1.0;
    o.nout = 101;
    o.rtol = 1e-12;
    o.atol = 1e-12;
    so_sim_result r;
    int rc = so_simulate(m, NULL, &o, &r, &err);
    if (!tap_ok(rc == 0, "passive swing with the moving knee integrates (%s)", rc ? err.msg : "ok")) return;
    so_data *d = so_data_create(m);
    double ke, pe, e0, emag, drift = 0, kmin = 1e300, kmax = -1e300;
    so_energy(m, d, q0, u0, &ke, &pe);
    e0 = ke + pe;
    emag = fabs(ke) + fabs(pe);
    for (int k = 0; k < r.traj.n; k++) {
        so_energy(m, d, r.traj.q + 6 * k, r.traj.u + 6 * k, &ke, &pe);
        drift = fmax(drift, fabs(ke + pe - e0) / emag);
        kmin = fmin(kmin, r.traj.q[6 * k + 4]);
        kmax = fmax(kmax, r.traj.q[6 * k + 4]);
    }
    tap_ok(kmax - kmin > 1.0, "the knee swings through %.2f rad (the centre moves)", kmax - kmin);
    tap_ok(drift < 1e-8, "energy drift of a passive swing with the moving knee, 1 s at rtol 1e-12: %.3g (< 1e-8)", drift);
    so_sim_result_free(&r);
    so_data_free(d);
}

static void test_round_trip(const so_model *m)
{
    so_data *d = so_data_create(m);
    so_data_cs *dc = so_data_cs_create(m);
    double udot[6] = {2.0, -1.0, 5.0, -20.0, 30.0, 10.0}, tau[6], back[6];
    so_inverse(m, d, q0, u0, udot, tau);
    int rc = so_forward(m, d, q0, u0, tau, back);
    double e = 0;
    for (int i = 0; i < 6; i++) e = fmax(e, fabs(back[i] - udot[i]));
    tap_ok(rc == 0 && e < 1e-9, "inverse then forward with the moving knee gives udot back: %.2g (< 1e-9)", e);
    /* mixed: hip, knee, ankle prescribed, pelvis free */
    int pres[6] = {0, 0, 0, 1, 1, 1};
    double ud2[6], t2[6];
    for (int i = 0; i < 6; i++) { ud2[i] = pres[i] ? udot[i] : 0; t2[i] = pres[i] ? 0 : tau[i]; }
    rc = so_mixed(m, d, q0, u0, pres, ud2, t2);
    e = 0;
    for (int i = 0; i < 6; i++) e = fmax(e, fabs(pres[i] ? t2[i] - tau[i] : ud2[i] - udot[i]));
    tap_ok(rc == 0 && e < 1e-8, "mixed problem (legs prescribed) agrees with inverse: %.2g", e);
    /* the complex-step path: same values, and d tau / d q_knee by complex
     * step = central difference */
    double complex qc[6], uc[6], ac[6], tc[6];
    double hcs = 1e-30;
    for (int i = 0; i < 6; i++) { qc[i] = q0[i]; uc[i] = u0[i]; ac[i] = udot[i]; }
    qc[4] += I * hcs;
    so_inverse_cs(m, dc, qc, uc, ac, tc);
    double tp[6], tm[6], qp[6], qm[6], h = 1e-6, ev = 0, ed = 0;
    memcpy(qp, q0, sizeof qp);
    memcpy(qm, q0, sizeof qm);
    qp[4] += h;
    qm[4] -= h;
    so_inverse(m, d, qp, u0, udot, tp);
    so_inverse(m, d, qm, u0, udot, tm);
    for (int i = 0; i < 6; i++) {
        ev = fmax(ev, fabs(creal(tc[i]) - tau[i]));
        ed = fmax(ed, fabs(cimag(tc[i]) / hcs - (tp[i] - tm[i]) / (2 * h)) / (1 + fabs(cimag(tc[i]) / hcs)));
    }
    tap_ok(ev < 1e-10, "complex-step inverse = real inverse with the moving knee: %.2g", ev);
    tap_ok(ed < 1e-6, "d tau/d knee by complex step = central difference: %.2g (< 1e-6)", ed);
    so_data_cs_free(dc);
    so_data_free(d);
}

/* Lagrange's equations from the energy: tau = d/dt(dL/du) - dL/dq, all by
 * central differences of so_energy (T is quadratic in u: its u-difference
 * is exact but for rounding). */
static double lagrangian(const so_model *m, so_data *d, const double *q, const double *u)
{
    double ke, pe;
    so_energy(m, d, q, u, &ke, &pe);
    return ke - pe;
}

static void momentum(const so_model *m, so_data *d, const double *q, const double *u, double *p)
{
    for (int i = 0; i < 6; i++) {
        double up[6], um[6], h = 1e-3;
        memcpy(up, u, sizeof up);
        memcpy(um, u, sizeof um);
        up[i] += h;
        um[i] -= h;
        p[i] = (lagrangian(m, d, q, up) - lagrangian(m, d, q, um)) / (2 * h);
    }
}

static void test_lagrange(const so_model *m)
{
    so_data *d = so_data_create(m);
    double udot[6] = {1.0, 2.0, -4.0, 15.0, -25.0, 8.0}, tau[6];
    so_inverse(m, d, q0, u0, udot, tau);
    double ht = 1e-5, pp[6], pm[6], qa[6], ua[6];
    for (int s = 0; s < 2; s++) {
        double t = s ? -ht : ht;
        for (int i = 0; i < 6; i++) {
            qa[i] = q0[i] + u0[i] * t + 0.5 * udot[i] * t * t;
            ua[i] = u0[i] + udot[i] * t;
        }
        momentum(m, d, qa, ua, s ? pm : pp);
    }
    double e = 0, scale = 0;
    for (int i = 0; i < 6; i++) {
        double qp[6], qm[6], hq = 1e-6;
        memcpy(qp, q0, sizeof qp);
        memcpy(qm, q0, sizeof qm);
        qp[i] += hq;
        qm[i] -= hq;
        double dLdq = (lagrangian(m, d, qp, u0) - lagrangian(m, d, qm, u0)) / (2 * hq);
        double lag = (pp[i] - pm[i]) / (2 * ht) - dLdq;
        e = fmax(e, fabs(lag - tau[i]));
        scale = fmax(scale, fabs(tau[i]));
    }
    tap_ok(e < 1e-5 * scale, "inverse dynamics with the moving knee = Lagrange's equations from the energy: "
           "max diff %.3g N m of %.3g (< 1e-5 relative)", e, scale);
    /* the same with the knee centre fixed would differ: the test can fail */
    so_model *fixed = malloc(sizeof *fixed);
    *fixed = *m;
    fixed->dof_moving[4] = 0;
    double tf[6];
    so_inverse(fixed, d, q0, u0, udot, tf);
    double df = 0;
    for (int i = 0; i < 6; i++) df = fmax(df, fabs(tf[i] - tau[i]));
    tap_ok(df > 1e3 * e, "a fixed knee centre differs by %.3g N m (the moving centre matters)", df);
    free(fixed);
    so_data_free(d);
}

static void test_sd_round_trip(const so_model *m)
{
    char path[] = "/tmp/so_osim_rt_XXXXXX";
    int fd = mkstemp(path);
    if (fd >= 0) close(fd);
    so_error err = {0};
    int rc = so_model_write(m, path, &err);
    so_model *b = rc ? NULL : so_model_read(path, &err);
    if (!tap_ok(b != NULL, "the written .sd reads back (%s)", b ? "ok" : err.msg)) { unlink(path); return; }
    int same = b->ndof == m->ndof && b->nmoving == m->nmoving && b->planar == m->planar;
    for (int i = 0; same && i < m->ndof; i++) {
        same = same && !strcmp(b->dof_name[i], m->dof_name[i]) && b->dof_role[i] == m->dof_role[i] &&
               b->link_mass[i] == m->link_mass[i] && b->dof_moving[i] == m->dof_moving[i];
        for (int k = 0; k < 3; k++)
            same = same && b->dof_axis[i][k] == m->dof_axis[i][k] && b->dof_offset[i][k] == m->dof_offset[i][k] &&
                   b->link_com[i][k] == m->link_com[i][k];
        for (int k = 0; k < 9; k++) same = same && b->link_icom[i][k] == m->link_icom[i][k];
    }
    for (int k = 0; same && k < m->nmoving; k++)
        for (int c = 0; c < m->moving[k].ncomp; c++) {
            const so_func *f = &m->moving[k].f[c], *g = &b->moving[k].f[c];
            same = same && f->kind == g->kind && f->n == g->n && f->scale == g->scale &&
                   !memcmp(f->x, g->x, sizeof f->x) && !memcmp(f->y, g->y, sizeof f->y) &&
                   !memcmp(f->b, g->b, sizeof f->b) && !memcmp(f->c, g->c, sizeof f->c);
        }
    tap_ok(same, "the .sd read back is the same model: every link number and knee function bit for bit");
    so_data *d = so_data_create(m);
    double udot[6] = {1, 2, 3, 4, 5, 6}, ta[6], tb[6];
    so_inverse(m, d, q0, u0, udot, ta);
    so_inverse(b, d, q0, u0, udot, tb);
    tap_ok(!memcmp(ta, tb, sizeof ta), "and gives the same inverse dynamics");
    FILE *fp = fopen(path, "r");
    char buf[65536];
    size_t n = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
    buf[n] = 0;
    if (fp) fclose(fp);
    tap_ok(strstr(buf, "#@ translation = 1 0 0 simmspline 1.14724 12") && strstr(buf, "joint knee_r (CustomJoint, line 819)") &&
           strstr(buf, "child frame tibia_r_offset") && strstr(buf, "calcn_r (by WeldJoint subtalar_r"),
           "the .sd names its sources (bodies, joints, frames) and carries the knee as #@ translation");
    so_data_free(d);
    so_model_free(b);
    unlink(path);
}

static void test_3d(void)
{
    so_error err = {0};
    so_model *m = so_model_read_osim(path_3d, 'r', &err);
    if (!tap_ok(m != NULL, "3-D leg model imports (%s)", m ? "ok" : err.msg)) return;
    tap_ok(m->ndof == 6 && m->nbody == 4, "reduced to 4 bodies, 6 coordinates");
    const char *held[] = {"pelvis_list", "pelvis_rotation", "pelvis_tz", "hip_adduction_r",
                          "hip_rotation_r", "subtalar_angle_r", "mtp_angle_r"};
    int all = 1;
    for (int k = 0; k < 7; k++) {
        char s[128];
        snprintf(s, sizeof s, "held at zero: coordinate %s of joint", held[k]);
        all = all && strstr(m->note, s);
    }
    tap_ok(all, "the note names each held coordinate with its joint");
    /* ankle frames oriented (0.175895, -0.105208, 0.0186622): F's z axis in
     * the tibia is Rx(a) Ry(b) Rz(c) e_z, off z by acos(cos a cos b) */
    double off = acos(cos(0.175895) * cos(-0.105208)) * 180 / M_PI;
    char want[160];
    snprintf(want, sizeof want, "joint ankle_r: rotation axis (%.6g %.6g %.6g) is %.3f deg off the z axis: projected",
             sin(-0.105208), -sin(0.175895) * cos(-0.105208), cos(0.175895) * cos(-0.105208), off);
    tap_ok(strstr(m->note, want) != NULL, "the note gives the ankle's projection: '%s'", want);
    int a = so_model_dof(m, "ankle_angle_r");
    tap_ok(a >= 0 && m->dof_axis[a][0] == 0 && m->dof_axis[a][1] == 0 && m->dof_axis[a][2] == 1,
           "the ankle axis is z after the projection");
    TAP_NEAR(m->total_mass, 10.5 + 8.2 + 3.4 + 0.1 + 1.2 + 0.2, 1e-12, "3-D leg mass (kg)");
    tap_ok(strstr(m->note, "ignored bodies (not on the r leg, 38.2 kg): femur_l, torso") != NULL,
           "the other leg and the torso are ignored, with their mass");
    /* the subtalar and mtp frames have equal orientations on both sides:
     * the foot's COM in the talus frame is plain sums */
    double mf = 1.5, cx = (1.2 * (-0.049 + 0.1) + 0.2 * (-0.049 + 0.179 + 0.03)) / mf;
    double cy = (1.2 * (-0.042 + 0.03) + 0.2 * (-0.042 - 0.002 + 0.006)) / mf;
    TAP_NEAR(-m->body[3].btj[0], cx, 1e-12, "foot COM x in the talus frame (m)");
    TAP_NEAR(-m->body[3].btj[1], cy, 1e-12, "foot COM y in the talus frame (m)");
    tap_ok(m->nmoving == 1 && m->moving[0].ncomp == 2 && m->moving[0].f[0].scale == 1.1,
           "the knee's two translation functions, the multiplier's scale 1.1 kept");
    so_model_free(m);
}

/* ---- hostile input -------------------------------------------------------- */

static char *slurp(const char *p)
{
    FILE *fp = fopen(p, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc(n + 1);
    if (fread(s, 1, n, fp) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(fp);
    return s;
}

static int line_of_text(const char *s, const char *needle)
{
    const char *p = strstr(s, needle);
    if (!p) return -1;
    int line = 1;
    for (const char *q = s; q < p; q++) line += *q == '\n';
    return line;
}

/* the 3-D model with `from` replaced by `to`; expect an error naming
 * file:LINE (the line of `at` in the changed text) and containing `msg` */
static void hostile(const char *base, const char *from, const char *to, const char *at,
                    const char *msg, const char *what)
{
    char *s = slurp(base);
    char *p = s ? strstr(s, from) : NULL;
    if (!p) { tap_ok(0, "%s: fixture text not found", what); free(s); return; }
    char path[] = "/tmp/so_osim_bad_XXXXXX.osim";
    int fd = mkstemps(path, 5);
    FILE *fp = fdopen(fd, "w");
    fwrite(s, 1, p - s, fp);
    fputs(to, fp);
    fputs(p + strlen(from), fp);
    fclose(fp);
    char *t = slurp(path);
    int line = line_of_text(t, at);
    so_error err = {0};
    so_model *m = so_model_read_osim(path, 'r', &err);
    char want[4200];
    snprintf(want, sizeof want, "%s:%d: ", path, line);
    tap_ok(!m && err.code == SO_EINPUT && strstr(err.msg, want) && strstr(err.msg, msg),
           "%s: refused at file:line (%s)", what, err.msg);
    so_model_free(m);
    unlink(path);
    free(s);
    free(t);
}

static void test_hostile(void)
{
    hostile(path_3d, "<socket_child_frame>tibia_r_offset</socket_child_frame>",
            "<socket_child_frame>shank_r</socket_child_frame>", "<CustomJoint name=\"knee_r\">",
            "frame 'shank_r' is neither", "missing body");
    hostile(path_3d, "</BodySet>", "</BodySe>\n", "</BodySe>", "XML", "broken XML");
    hostile(path_3d, "<SimmSpline name=\"function\"><x> -2.0944 -0.523599 0.159149 2.0944</x><y> -0.42 -0.399 -0.3953 -0.396</y></SimmSpline>",
            "<GCVSpline name=\"function\"><x> -2.0944 -0.523599 0.159149 2.0944</x><y> -0.42 -0.399 -0.3953 -0.396</y></GCVSpline>",
            "<GCVSpline", "function type <GCVSpline> is not supported", "unknown function type");
    hostile(path_3d, "<objects />\n\t\t</ConstraintSet>",
            "<objects>\n<CoordinateCouplerConstraint name=\"knee_coupler\"><independent_coordinate_names>knee_angle_r"
            "</independent_coordinate_names></CoordinateCouplerConstraint>\n</objects>\n\t\t</ConstraintSet>",
            "<CoordinateCouplerConstraint", "constraint knee_coupler (CoordinateCouplerConstraint) acts on the r leg",
            "coordinate coupler on the leg");
    hostile(path_3d, "<mass>8.2</mass>", "<mass>heavy</mass>", "<mass>heavy", "not a finite number",
            "a mass that is not a number");
    hostile(path_3d, "tibia_r_offset</socket_parent_frame>\n\t\t\t\t\t<socket_child_frame>talus_r_offset",
            "tibia_r_offset</socket_parent_frame>\n\t\t\t\t\t<socket_child_frame>/bodyset/femur_l",
            "<PinJoint name=\"hip_l\">", "a closed loop", "closed loop (a body with two parent joints)");
    so_error err = {0};
    so_model *m = so_model_read_osim(path_3d, 'l', &err);
    tap_ok(!m && strstr(err.msg, "no coordinate knee_angle_l"), "a side the model lacks is refused (%s)", err.msg);
}

/* the Rajagopal family's patella: a body on the femur whose coordinate a
 * CoordinateCouplerConstraint drives from the knee angle; markers, wrap
 * objects and contact geometry ignored */
static void test_patella(void)
{
    so_error err = {0};
    so_model *m = so_model_read_osim(path_pat, 'r', &err);
    if (!tap_ok(m != NULL, "leg with a coupled patella imports (%s)", m ? "ok" : err.msg)) return;
    /* pelvis 10.5 + femur 8.2 + patella 0.0975 + tibia 3.4 + talus 0.1 +
     * calcn 1.2 + toes 0.2 kg */
    tap_ok(fabs(m->total_mass - 23.6975) < 1e-12, "leg mass %.15g kg includes the patella (23.6975)",
           m->total_mass);
    int fem = so_model_body(m, "femur_r");
    tap_ok(fem >= 0 && fabs(m->body[fem].mass - 8.2975) < 1e-12, "the patella is welded to femur_r (8.2975 kg)");
    tap_ok(strstr(m->note, "ignored: constraint patellofemoral_knee_angle_r_con (CoordinateCouplerConstraint, "
                           "line 399): its dependent coordinate knee_angle_r_beta") != NULL,
           "the note names the dropped coupler, its line and its dependent coordinate");
    tap_ok(strstr(m->note, "held at zero: coordinate knee_angle_r_beta of joint patellofemoral_r") != NULL,
           "the note holds the patella's coordinate at zero");
    tap_ok(m->ndof == 6 && m->nmoving == 1, "6 coordinates, the moving knee kept");
    so_model_free(m);
    hostile(path_pat, "<dependent_coordinate_name>knee_angle_r_beta</dependent_coordinate_name>",
            "<dependent_coordinate_name>knee_angle_r</dependent_coordinate_name>", "<CoordinateCouplerConstraint",
            "constraint patellofemoral_knee_angle_r_con (CoordinateCouplerConstraint) acts on the r leg",
            "a coupler that drives the knee angle");
}

int main(void)
{
    const char *root = tap_env("SWINGOPT_SOURCE_ROOT", ".");
    snprintf(path_gait, sizeof path_gait, "%s/data/opensim-gait10dof/subject01.osim", root);
    snprintf(path_3d, sizeof path_3d, "%s/tests/core/files/leg3d.osim", root);
    snprintf(path_pat, sizeof path_pat, "%s/tests/core/files/leg3d_patella.osim", root);
    test_spline();
    so_error err = {0};
    so_model *m = so_model_load(path_gait, 'r', &err);
    if (tap_ok(m != NULL, "subject01.osim imports (%s)", m ? "ok" : err.msg)) {
        tap_ok(!m->planar && m->nmoving == 1, "the moving knee runs the 3-D algorithms");
        test_mass_com(m);
        test_energy(m);
        test_round_trip(m);
        test_lagrange(m);
        test_sd_round_trip(m);
        so_model_free(m);
    }
    test_3d();
    test_hostile();
    test_patella();
    return tap_done();
}
