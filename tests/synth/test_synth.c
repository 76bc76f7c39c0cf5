/* The synthetic reference swing: the penalised Fourier fit against closed
 * forms and its own optimality conditions, landmarks reproduced within the
 * fit tolerance, derivatives consistent, periodic, no wiggles between the
 * landmarks, smooth and plausible inverse-dynamics torques, plausible
 * angles, the committed data file equal to what the library builds, and
 * bad input rejected. */
#include "swingopt/synth.h"
#include "swingopt/dynamics.h"
#include "swingopt/simulate.h"
#include "../tap.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const double PI = 3.14159265358979323846;
#define RAD2DEG (180.0 / PI)
#define NCOEF (2 * SO_SYNTH_MAX_HARMONICS + 1)

static const so_synth_spec *spec;
static double T;        /* stride time */
static double t_to;     /* toe-off time in the cycle */

static double cyc_q(int k, double t)
{
    double q = NAN;
    so_synth_cycle(spec, k, t, &q, NULL, NULL, NULL);
    return q;
}
static double cyc_u(int k, double t)
{
    double u = NAN;
    so_synth_cycle(spec, k, t, NULL, &u, NULL, NULL);
    return u;
}
static double cyc_a(int k, double t)
{
    double a = NAN;
    so_synth_cycle(spec, k, t, NULL, NULL, &a, NULL);
    return a;
}

static int find_coord(const char *name)
{
    for (int k = 0; k < spec->ncoord; k++)
        if (!strcmp(spec->coord[k].name, name)) return k;
    return -1;
}

/* Derivative r (0..4) at t of the series with coefficients c (a0, a1, b1,
 * ...), evaluated here independently of the library. */
static double series_d(const double *c, int H, double Tp, int r, double t)
{
    double w = 2.0 * PI / Tp, sum = r == 0 ? c[0] : 0.0;
    for (int h = 1; h <= H; h++) {
        double x = h * w * t, f = pow(h * w, r);
        /* d^r/dx^r of (cos x, sin x) */
        double ca, cb;
        switch (r % 4) {
        case 0: ca = cos(x); cb = sin(x); break;
        case 1: ca = -sin(x); cb = cos(x); break;
        case 2: ca = -cos(x); cb = -sin(x); break;
        default: ca = sin(x); cb = -cos(x); break;
        }
        sum += f * (c[2 * h - 1] * ca + c[2 * h] * cb);
    }
    return sum;
}

/* sup |d^r S / dt^r| <= sum_h (h w)^r |(a_h, b_h)| */
static double deriv_bound(const double *c, int H, double Tp, int r)
{
    double w = 2.0 * PI / Tp, b = 0.0;
    for (int h = 1; h <= H; h++) b += pow(h * w, r) * hypot(c[2 * h - 1], c[2 * h]);
    return b;
}

/* Closed forms of the fit on made-up tables. */
/* -Dnative=true (SWINGOPT_NATIVE=1): fused multiply-adds change the
 * rounding, and values whose exact value is zero come out as a different
 * rounding residue (measured: |x| <= 2e-16 in deg or m, two values of the
 * file), so there a difference up to NATIVE_ATOL counts as equal; every
 * other value still agrees to the file's 10 digits. */
#define NATIVE_ATOL 1e-12
static int native;

static void test_fit_closed_forms(void)
{
    so_error err = {0};
    double c[NCOEF];
    int H = 0;
    /* (1) s = 0 and a trig polynomial of degree 3 sampled at 9 uneven
     * points: least squares reproduces it (7 coefficients, 9 consistent
     * equations, full rank).  Values in degrees:
     * y = 1 + 2 cos phi + 0.25 cos 2 phi - 0.5 sin 3 phi. */
    static const double gc1[] = {3, 11, 19, 33, 41, 57, 66, 80, 92};
    double v1[9];
    for (int i = 0; i < 9; i++) {
        double ph = 2.0 * PI * gc1[i] / 100.0;
        v1[i] = 1.0 + 2.0 * cos(ph) - 0.5 * sin(3.0 * ph) + 0.25 * cos(2.0 * ph);
    }
    so_synth_coord c1 = {"hip_angle", 1, 0.0, 3, 0.0, 9, gc1, v1};
    so_synth_spec s1 = {"t1", 1.0, 60.0, 1, &c1};
    int rc = so_synth_series(&s1, 0, c, &H, &err);
    double want1[7] = {1.0, 2.0, 0.0, 0.25, 0.0, 0.0, -0.5}, e1 = 0.0;
    for (int j = 0; j < 7 && !rc; j++) e1 = fmax(e1, fabs(c[j] / (PI / 180.0) - want1[j]));
    for (int j = 7; j < NCOEF && !rc; j++) e1 = fmax(e1, fabs(c[j]));
    tap_ok(rc == SO_OK && H == 3 && e1 <= 1e-12,
           "s = 0, degree-3 trig polynomial at 9 uneven points: coefficients exact (max error "
           "%.2g deg; %s)", e1, err.msg);

    /* (2) the penalty: n = 16 evenly spaced landmarks of y = cos phi +
     * sin 4 phi, H = 5.  The sampled harmonics are orthogonal (sum cos^2 =
     * n/2 for 0 < h < n/2), so J decouples: c_h = c_h(LS) / (1 + s h^4). */
    static double gc2[16], v2[16];
    for (int i = 0; i < 16; i++) {
        gc2[i] = 100.0 * i / 16.0;
        double ph = 2.0 * PI * i / 16.0;
        v2[i] = cos(ph) + sin(4.0 * ph);
    }
    double sm = 0.01;
    so_synth_coord c2 = {"pelvis_ty", 0, 0.0, 5, sm, 16, gc2, v2};
    so_synth_spec s2 = {"t2", 1.3, 60.0, 1, &c2};
    so_error_clear(&err);
    rc = so_synth_series(&s2, 0, c, &H, &err);
    double want2[11] = {0};
    want2[1] = 1.0 / (1.0 + sm);            /* a_1 */
    want2[8] = 1.0 / (1.0 + sm * 256.0);    /* b_4 */
    double e2 = 0.0;
    for (int j = 0; j < 11 && !rc; j++) e2 = fmax(e2, fabs(c[j] - want2[j]));
    tap_ok(rc == SO_OK && e2 <= 1e-13,
           "penalty, evenly spaced landmarks: a1 = 1/(1+s) = %.6f, b4 = 1/(1+256 s) = %.6f "
           "(got %.6f, %.6f; max error %.2g)", want2[1], want2[8], c[1], c[8], e2);

    /* (3) the built-in pelvis height: a pure second harmonic, lowest at
     * 6 %, 0.96..1.00 m; with 2 harmonics and no smoothing the fit is
     * 0.98 - 0.02 cos(2 (phi - phi6)). */
    int ky = find_coord("pelvis_ty");
    so_error_clear(&err);
    rc = so_synth_series(spec, ky, c, &H, &err);
    double ph6 = 2.0 * PI * 0.06;
    double wa2 = -0.02 * cos(2.0 * ph6), wb2 = -0.02 * sin(2.0 * ph6);
    double e3 = fmax(fmax(fabs(c[0] - 0.98), fabs(c[1])), fmax(fabs(c[2]), fabs(c[3] - wa2)));
    e3 = fmax(e3, fabs(c[4] - wb2));
    tap_ok(rc == SO_OK && H == 2 && e3 <= 1e-15,
           "pelvis_ty series is 0.98 - 0.02 cos(2 (phi - phi_6%%)) (max coefficient error %.2g m)",
           e3);
}

/* The built-in fits: the library's curves are the series it reports, and
 * the series satisfies the optimality conditions of the penalised least
 * squares, derived here from J (synth.h) directly:
 *   dJ/da_h = 2 sum_i r_i cos(h phi_i) + s n h^4 a_h = 0,  likewise b_h,
 *   dJ/da_0 = 2 sum_i r_i = 0,    r_i = S(t_i) - y_i. */
static void test_fit_builtin(void)
{
    for (int k = 0; k < spec->ncoord; k++) {
        const so_synth_coord *c = &spec->coord[k];
        so_error err = {0};
        double cf[NCOEF];
        int H = 0;
        int rc = so_synth_series(spec, k, cf, &H, &err);
        if (!tap_ok(rc == SO_OK && H == c->harmonics, "%s: series of %d harmonics (%s)", c->name,
                    H, err.msg))
            continue;
        double scale = c->angle ? PI / 180.0 : 1.0, rate = c->rate * scale, e = 0.0, mag = 0.0;
        for (int i = 0; i <= 97; i++) {
            double t = -0.3 * T + 1.6 * T * i / 97.0;   /* beyond one period too */
            double q, u, a;
            so_synth_cycle(spec, k, t, &q, &u, &a, NULL);
            /* relative weights: u ~ 10 x q, udot ~ 100 x q per second */
            e = fmax(e, fabs(q - rate * t - series_d(cf, H, T, 0, t)));
            e = fmax(e, fabs(u - rate - series_d(cf, H, T, 1, t)) / 10.0);
            e = fmax(e, fabs(a - series_d(cf, H, T, 2, t)) / 100.0);
            mag = fmax(mag, fabs(q));
        }
        tap_ok(e <= 1e-12 * (1.0 + mag),
               "%s: q, u, udot are rate t + the reported series and its derivatives "
               "(max difference %.2g)", c->name, e);
        double g[NCOEF] = {0}, gs = 0.0;
        for (int i = 0; i < c->n; i++) {
            double t = c->gc[i] / 100.0 * T, ph = 2.0 * PI * c->gc[i] / 100.0;
            double r = series_d(cf, H, T, 0, t) - c->value[i] * scale;
            g[0] += 2.0 * r;
            for (int h = 1; h <= H; h++) {
                g[2 * h - 1] += 2.0 * r * cos(h * ph);
                g[2 * h] += 2.0 * r * sin(h * ph);
            }
            gs = fmax(gs, fabs(c->value[i] * scale));
        }
        double gmax = fabs(g[0]);
        for (int h = 1; h <= H; h++) {
            double p = c->smooth * c->n * pow(h, 4);
            gmax = fmax(gmax, fabs(g[2 * h - 1] + p * cf[2 * h - 1]));
            gmax = fmax(gmax, fabs(g[2 * h] + p * cf[2 * h]));
        }
        /* rounding: n terms of size ~ data scale, times the conditioning */
        tap_ok(gmax <= 1e-11 * c->n * gs,
               "%s: gradient of J at the fit is zero (max |dJ/dc| %.2g, data scale %.3g)",
               c->name, gmax, gs);
    }
}

/* Landmarks reproduced within the fit tolerance: the pelvis coordinates
 * are exact two-per-stride sinusoids (reproduced to rounding with 2
 * harmonics, no smoothing); the joints are fitted, not interpolated, and
 * stay within 2 deg, the stated accuracy of the readings (synth.c). */
static void test_landmarks(void)
{
    for (int k = 0; k < spec->ncoord; k++) {
        const so_synth_coord *c = &spec->coord[k];
        double scale = c->angle ? PI / 180.0 : 1.0, worst = 0.0, rms = 0.0;
        for (int i = 0; i < c->n; i++) {
            double t = c->gc[i] / 100.0 * T;
            double got = cyc_q(k, t) - c->rate * scale * t;
            double e = fabs(got - c->value[i] * scale);
            if (!(e <= worst)) worst = e;
            rms += e * e;
        }
        rms = sqrt(rms / c->n);
        if (!strncmp(c->name, "pelvis_", 7)) {
            tap_ok(worst <= 1e-12, "%s: %d landmarks reproduced exactly (max error %.3g SI)",
                   c->name, c->n, worst);
        } else {
            double wd = worst * RAD2DEG, rd = rms * RAD2DEG;
            /* and not interpolated either: the smoothing does some work */
            tap_ok(wd <= 2.0 && rd >= 0.1, "%s: %d landmarks within 2 deg of the fit (max %.2f "
                   "deg, rms %.2f deg)", c->name, c->n, wd, rd);
        }
    }
}

static void test_consistency(void)
{
    /* u against the central difference of q with step d:
     *   |(q(t+d) - q(t-d)) / 2d - q'(t)| <= d^2/6 sup|q'''|,
     * udot against the central difference of u likewise with sup|q''''|;
     * both sups are bounded by the coefficients (deriv_bound).  Plus
     * rounding, 4 eps |q| / d. */
    for (int k = 0; k < spec->ncoord; k++) {
        const so_synth_coord *c = &spec->coord[k];
        double cf[NCOEF];
        int H = 0;
        so_synth_series(spec, k, cf, &H, NULL);
        double Q3 = deriv_bound(cf, H, T, 3), Q4 = deriv_bound(cf, H, T, 4);
        double d = 1e-4, eu = 0.0, ea = 0.0, qmax = 0.0, umax = 0.0, amax = 0.0;
        for (int i = 0; i <= 1000; i++) {
            double t = T * i / 1000.0 + 1.234e-5;
            double nu = (cyc_q(k, t + d) - cyc_q(k, t - d)) / (2 * d);
            double na = (cyc_u(k, t + d) - cyc_u(k, t - d)) / (2 * d);
            double u = cyc_u(k, t), a = cyc_a(k, t);
            eu = fmax(eu, fabs(nu - u));
            ea = fmax(ea, fabs(na - a));
            qmax = fmax(qmax, fabs(cyc_q(k, t)) + d * fabs(u));
            umax = fmax(umax, fabs(u) + d * fabs(a));
            amax = fmax(amax, fabs(a));
        }
        double tol_u = d * d / 6.0 * Q3 + 4 * DBL_EPSILON * qmax / d;
        double tol_a = d * d / 6.0 * Q4 + 4 * DBL_EPSILON * umax / d;
        tap_ok(eu <= tol_u, "%s: u = dq/dt, max |u - dq/dt| %.3g <= %.3g (max |u| %.3g, "
               "sup|q'''| <= %.3g)", c->name, eu, tol_u, umax, Q3);
        tap_ok(ea <= tol_a, "%s: udot = du/dt, max |udot - du/dt| %.3g <= %.3g (max |udot| "
               "%.3g, sup|q''''| <= %.3g)", c->name, ea, tol_a, amax, Q4);
        double scale = c->angle ? PI / 180.0 : 1.0;
        double dper = fabs(cyc_q(k, T) - cyc_q(k, 0.0) - c->rate * scale * T);
        double uper = fabs(cyc_u(k, T) - cyc_u(k, 0.0));
        double aper = fabs(cyc_a(k, T) - cyc_a(k, 0.0));
        tap_ok(dper <= 1e-12 && uper <= 1e-12 && aper <= 1e-10,
               "%s: periodic over the stride (q %.2g, u %.2g, udot %.2g)", c->name, dper, uper,
               aper);
    }
}

/* No wiggles: over the cycle the fitted curve turns exactly as often as
 * the landmark sequence does (cyclic direction changes of successive
 * landmarks, equal neighbours skipped), so the fit adds no extremum of its
 * own between the landmarks. */
static void test_no_ringing(void)
{
    for (int k = 0; k < spec->ncoord; k++) {
        const so_synth_coord *c = &spec->coord[k];
        int want = 0, first = 0, last = 0;
        for (int i = 0; i < c->n; i++) {
            double dv = c->value[(i + 1) % c->n] - c->value[i];
            int sg = dv > 0 ? 1 : dv < 0 ? -1 : 0;
            if (!sg) continue;
            if (!first) first = sg;
            else if (sg != last) want++;
            last = sg;
        }
        if (last != first) want++;
        double scale = c->angle ? PI / 180.0 : 1.0, rate = c->rate * scale;
        int got = 0, prev = 0, n = 20000;
        for (int i = 0; i < n; i++) {
            double up = cyc_u(k, T * i / n) - rate;
            int sg = up > 0 ? 1 : up < 0 ? -1 : 0;
            if (sg && prev && sg != prev) got++;
            if (sg) prev = sg;
        }
        /* close the cycle: compare the last sign with the first */
        double u0 = cyc_u(k, 0.0) - rate;
        int s0 = u0 > 0 ? 1 : u0 < 0 ? -1 : 0;
        if (s0 && prev && s0 != prev) got++;
        tap_ok(got == want, "%s: %d extrema over the cycle, as many as the landmarks turn (%d)",
               c->name, got, want);
    }
}

/* Inverse dynamics of the swing: smooth (no corners) and plausible for a
 * 75 kg adult (model-and-data.md): tens of N m at most; the hip flexes the
 * thigh in early swing and decelerates it late; the knee moment is small
 * until late swing, when its flexors decelerate the shank; the ankle moment
 * is a few N m.
 * Smoothness: on samples dt apart, the fourth difference of a curve whose
 * content lies below the angular frequency W is at most about (W dt)^2
 * times its second difference: 8 harmonics (46 rad/s, x1.5 for the
 * products in the dynamics) and dt = 4.1 ms give about 0.1.  A corner (a
 * jump in slope) makes the second difference spike at one sample, and the
 * fourth difference there exceeds the spike (the spline swing this
 * replaced: ratio 1.9). */
static void test_torques(const so_model *m)
{
    so_error err = {0};
    so_traj *s = NULL;
    int rc = so_synth_swing(spec, m, 101, &s, &err);
    double *tau = s ? calloc((size_t)s->n * (size_t)m->ndof, sizeof *tau) : NULL;
    if (!rc && tau) rc = so_swing_inverse(m, s, tau, &err);
    if (!tap_ok(rc == SO_OK && tau, "inverse dynamics of the synthetic swing (%s)", err.msg)) {
        free(tau);
        so_traj_delete(s);
        return;
    }
    const char *jn[3] = {"hip_angle", "knee_angle", "ankle_angle"};
    double lo[3][3], hi[3][3];  /* [joint][third of the swing] */
    double kfirst = 0.0;        /* max |knee torque| in the first half */
    int n = s->n, nd = m->ndof;
    for (int j = 0; j < 3; j++) {
        int col = so_model_dof(m, jn[j]);
        if (col < 0) {
            tap_ok(0, "model has %s", jn[j]);
            free(tau);
            so_traj_delete(s);
            return;
        }
#define TAU(i) tau[(size_t)(i) * (size_t)nd + (size_t)col]
        double d2max = 0.0, d4max = 0.0;
        for (int p = 0; p < 3; p++) {
            lo[j][p] = INFINITY;
            hi[j][p] = -INFINITY;
        }
        for (int i = 0; i < n; i++) {
            int p = i * 3 / n;
            if (j == 1 && 2 * i < n) kfirst = fmax(kfirst, fabs(TAU(i)));
            lo[j][p] = fmin(lo[j][p], TAU(i));
            hi[j][p] = fmax(hi[j][p], TAU(i));
            if (i >= 1 && i + 1 < n) d2max = fmax(d2max, fabs(TAU(i + 1) - 2 * TAU(i) + TAU(i - 1)));
            if (i >= 2 && i + 2 < n)
                d4max = fmax(d4max, fabs(TAU(i + 2) - 4 * TAU(i + 1) + 6 * TAU(i)
                                         - 4 * TAU(i - 1) + TAU(i - 2)));
        }
#undef TAU
        tap_ok(d4max <= 0.1 * d2max, "%s torque smooth: max 4th difference %.3g <= 0.1 x max "
               "2nd difference %.3g", jn[j], d4max, d2max);
    }
    tap_ok(lo[0][0] > 0.0 && hi[0][0] <= 60.0,
           "hip flexor through early swing: %.1f..%.1f N m (> 0, <= 60)", lo[0][0], hi[0][0]);
    tap_ok(lo[0][2] < -20.0 && lo[0][2] >= -80.0,
           "hip extensor in late swing: down to %.1f N m (-80..-20)", lo[0][2]);
    tap_ok(kfirst <= 15.0, "knee small in the first half of the swing: |torque| <= %.1f N m "
           "(<= 15)", kfirst);
    tap_ok(lo[1][2] < -10.0 && lo[1][2] >= -50.0 && lo[1][2] <= fmin(lo[1][0], lo[1][1]),
           "knee flexor in late swing: down to %.1f N m (-50..-10, its minimum)", lo[1][2]);
    double amax = 0.0;
    for (int p = 0; p < 3; p++) amax = fmax(amax, fmax(fabs(lo[2][p]), fabs(hi[2][p])));
    tap_ok(amax <= 5.0 && amax >= 0.1, "ankle torque a few N m at most (max |.| %.2f N m)", amax);
    free(tau);
    so_traj_delete(s);
}

static void test_swing(const so_model *m)
{
    so_error err = {0};
    so_traj *s = NULL;
    int rc = so_synth_swing(spec, m, 101, &s, &err);
    if (!tap_ok(rc == SO_OK && s, "so_synth_swing builds 101 rows (%s)", err.msg)) return;
    double dur = T - t_to;
    TAP_NEAR(s->t[0], 0.0, 0.0, "swing starts at time 0 (toe-off)");
    TAP_NEAR(s->t[s->n - 1], dur, 1e-15, "swing ends at heel strike, (1 - toe_off/100) T");
    tap_ok(dur >= 0.38 && dur <= 0.46, "swing duration %.4f s in [0.38, 0.46] (natural cadence)",
           dur);
    double dt_err = 0.0;
    for (int i = 1; i < s->n; i++)
        dt_err = fmax(dt_err, fabs(s->t[i] - s->t[i - 1] - dur / 100.0));
    tap_ok(dt_err <= 1e-15, "uniform spacing %.6f s (max deviation %.2g)", dur / 100.0, dt_err);

    /* Columns follow the model and equal the cycle curves at t_to + t. */
    double e = 0.0;
    for (int j = 0; j < m->ndof; j++) {
        int k = find_coord(m->dof_name[j]);
        if (k < 0) { e = INFINITY; break; }
        for (int i = 0; i < s->n; i++) {
            size_t at = (size_t)i * (size_t)m->ndof + (size_t)j;
            double t = t_to + s->t[i];
            e = fmax(e, fabs(s->q[at] - cyc_q(k, t)));
            e = fmax(e, fabs(s->u[at] - cyc_u(k, t)));
            e = fmax(e, fabs(s->udot[at] - cyc_a(k, t)) / 100.0);
        }
    }
    tap_ok(e <= 1e-12, "swing samples are the cycle curves from toe-off, model order "
           "(max difference %.3g)", e);

    /* Plausibility against the published curves. */
    int kx = so_model_dof(m, "pelvis_tx"), ky = so_model_dof(m, "pelvis_ty");
    int kr = so_model_dof(m, "pelvis_rotation"), kh = so_model_dof(m, "hip_angle");
    int kk = so_model_dof(m, "knee_angle"), ka = so_model_dof(m, "ankle_angle");
    if (!tap_ok(kx >= 0 && ky >= 0 && kr >= 0 && kh >= 0 && kk >= 0 && ka >= 0,
                "model has the six SIMM coordinates")) {
        so_traj_delete(s);
        return;
    }
    int kcx = find_coord("pelvis_tx"), kcy = find_coord("pelvis_ty"), kcr = find_coord("pelvis_rotation");
    int kch = find_coord("hip_angle"), kck = find_coord("knee_angle"), kca = find_coord("ankle_angle");
    /* fine scan of the swing for the extremes */
    double kmin = 1e9, tkmin = 0, hmax = -1e9, thmax = 0, kmaxs = -1e9, amax = -1e9;
    double tymin = 1e9, tymax = -1e9, rabs = 0, uxmin = 1e9, uxmax = -1e9;
    for (int i = 0; i <= 4000; i++) {
        double t = t_to + (T - t_to) * i / 4000.0;
        double kn = cyc_q(kck, t) * RAD2DEG, hp = cyc_q(kch, t) * RAD2DEG;
        if (kn < kmin) { kmin = kn; tkmin = t; }
        if (hp > hmax) { hmax = hp; thmax = t; }
        kmaxs = fmax(kmaxs, kn);
        amax = fmax(amax, cyc_q(kca, t) * RAD2DEG);
        tymin = fmin(tymin, cyc_q(kcy, t));
        tymax = fmax(tymax, cyc_q(kcy, t));
        rabs = fmax(rabs, fabs(cyc_q(kcr, t)) * RAD2DEG);
        uxmin = fmin(uxmin, cyc_u(kcx, t));
        uxmax = fmax(uxmax, cyc_u(kcx, t));
    }
    double gk = 100.0 * tkmin / T, gh = 100.0 * thmax / T;
    tap_ok(kmin >= -65.0 && kmin <= -55.0 && gk >= 70.0 && gk <= 76.0,
           "peak knee flexion %.2f deg at %.1f %% GC (want -65..-55 at 70..76 %%)", kmin, gk);
    tap_ok(hmax >= 25.0 && hmax <= 35.0 && gh >= 80.0 && gh <= 95.0,
           "peak hip flexion %.2f deg at %.1f %% GC (want 25..35 at 80..95 %%)", hmax, gh);
    tap_ok(kmaxs < 0.0, "knee never hyperextends in swing (max %.2f deg < 0)", kmaxs);
    double a0 = s->q[ka] * RAD2DEG, a1 = s->q[(size_t)(s->n - 1) * m->ndof + ka] * RAD2DEG;
    tap_ok(a0 >= -20.0 && a0 <= -10.0, "ankle at toe-off %.2f deg (plantar flexed, -20..-10)", a0);
    tap_ok(fabs(a1) <= 5.0 && amax <= 5.0, "ankle near neutral at heel strike (%.2f deg) and "
           "never over 5 deg dorsiflexion (max %.2f)", a1, amax);
    double k0 = s->q[kk] * RAD2DEG, h0 = s->q[kh] * RAD2DEG;
    double k1 = s->q[(size_t)(s->n - 1) * m->ndof + kk] * RAD2DEG;
    tap_ok(k0 >= -45.0 && k0 <= -30.0 && k1 >= -10.0 && k1 <= 0.0,
           "knee %.1f deg at toe-off (-45..-30), %.1f at heel strike (-10..0)", k0, k1);
    tap_ok(h0 >= -10.0 && h0 <= 5.0, "hip %.1f deg at toe-off (-10..5)", h0);
    tap_ok(tymin >= 0.95 && tymax <= 1.01 && tymax - tymin >= 0.01,
           "pelvis height %.4f..%.4f m (in 0.95..1.01, moving)", tymin, tymax);
    tap_ok(rabs <= 3.0 && rabs >= 0.5, "pelvis tilt within +-%.2f deg (small, 0.5..3)", rabs);
    double vmean = (cyc_q(kcx, T) - cyc_q(kcx, t_to)) / (T - t_to);
    tap_ok(uxmin > 1.2 && uxmax < 1.5 && vmean >= 1.3 && vmean <= 1.4,
           "pelvis moves forward: speed %.3f..%.3f m/s, mean %.3f (1.3..1.4)", uxmin, uxmax,
           vmean);
    /* per stride: forward travel is the stride length, ty back where it started */
    TAP_NEAR(cyc_q(kcx, T) - cyc_q(kcx, 0.0), spec->coord[kcx].rate * T, 1e-12,
             "pelvis travels speed x stride time per stride");

    /* Foot near the floor: with the model's segment lengths, the ankle
     * centre stays above its standing (foot flat) height, 0.073 m, and
     * below 0.25 m through the swing. */
    so_data *d = so_data_create(m);
    int foot = so_model_body(m, "calcn");
    if (d && foot >= 0) {
        double hmin = 1e9, hmx = -1e9, p[3];
        for (int i = 0; i < s->n; i++) {
            so_joint_centre(m, d, &s->q[(size_t)i * m->ndof], foot, p);
            hmin = fmin(hmin, p[1]);
            hmx = fmax(hmx, p[1]);
        }
        tap_ok(hmin > 0.073 && hmx < 0.25, "ankle centre height %.3f..%.3f m in swing "
               "(above foot-flat 0.073 m, below 0.25 m)", hmin, hmx);
    } else {
        tap_ok(0, "model has a calcn body and so_data");
    }
    so_data_free(d);
    so_traj_delete(s);
}

static void test_data_file(const so_model *m)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/data/gait_swing.mot", tap_env("SWINGOPT_SOURCE_ROOT", "."));
    so_error err = {0};
    so_motion *mo = NULL;
    int rc = so_motion_read(path, NULL, &mo, &err);
    if (!tap_ok(rc == SO_OK && mo, "read %s (%s)", path, err.msg)) return;
    tap_ok(strstr(mo->name, "synthetic") != NULL, "header name '%s' says it is synthetic",
           mo->name);
    tap_ok(mo->nrow == 101 && mo->ncol == 1 + 3 * m->ndof, "%d rows x %d columns (101 x %d)",
           mo->nrow, mo->ncol, 1 + 3 * m->ndof);
    so_traj *s = NULL;
    rc = so_synth_swing(spec, m, 101, &s, &err);
    if (rc || mo->nrow != 101 || mo->ncol != 1 + 3 * m->ndof) {
        so_traj_delete(s);
        so_motion_free(mo);
        return;
    }
    /* %.10g in the file: relative rounding <= 5e-10; degrees -> +1e-15. */
    double worst = 0.0;
    int bad_label = 0;
    for (int c = 0; c < mo->ncol; c++) {
        int j = (c - 1) % m->ndof, part = c == 0 ? -1 : (c - 1) / m->ndof;
        char want[SO_NAME_LEN + 8];
        if (c == 0) snprintf(want, sizeof want, "time");
        else snprintf(want, sizeof want, "%s%s", m->dof_name[j],
                      part == 0 ? "" : part == 1 ? "_vel" : "_acc");
        if (strcmp(mo->label[c], want)) bad_label = 1;
        double f = (c > 0 && m->dof_kind[j] == SO_AXIS_ROT) ? RAD2DEG : 1.0;
        for (int i = 0; i < mo->nrow; i++) {
            double lib;
            size_t at = (size_t)i * (size_t)m->ndof + (size_t)(c > 0 ? j : 0);
            if (c == 0) lib = s->t[i];
            else lib = f * (part == 0 ? s->q[at] : part == 1 ? s->u[at] : s->udot[at]);
            double e = fabs(so_motion_get(mo, i, c) - lib) / (fabs(lib) + 1e-300);
            if (lib == 0.0) e = fabs(so_motion_get(mo, i, c));
            if (native && fabs(so_motion_get(mo, i, c) - lib) <= NATIVE_ATOL) e = 0.0;
            worst = fmax(worst, e);
        }
    }
    tap_ok(!bad_label, "labels time, q, q_vel, q_acc in model order");
    tap_ok(worst <= 6e-10, "data/gait_swing.mot equals the library's swing to the file's 10 "
           "digits (max relative difference %.3g)", worst);
    so_traj_delete(s);
    so_motion_free(mo);
}

/* The library embeds data/gait_swing.mot as its default swing. */
static void test_embedded(const so_model *m)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/data/gait_swing.mot", tap_env("SWINGOPT_SOURCE_ROOT", "."));
    FILE *fp = fopen(path, "rb");
    const char *txt = so_swing_default_text();
    size_t at = 0;
    int same = fp != NULL && txt != NULL;
    if (same) {
        int ch;
        while ((ch = fgetc(fp)) != EOF && same) {
            if (txt[at] != (char)ch) same = 0;
            else at++;
        }
        if (txt[at] != '\0') same = 0;
    }
    if (fp) fclose(fp);
    tap_ok(same, "so_swing_default_text() is data/gait_swing.mot byte for byte (%zu bytes "
           "matched)", at);
    so_error err = {0};
    so_traj *d = NULL, *s = NULL;
    int rc = so_swing_default(m, &d, &err);
    if (!rc) rc = so_synth_swing(spec, m, 101, &s, &err);
    double worst = INFINITY;
    if (!rc && d->n == s->n && d->ndof == s->ndof) {
        /* 10 significant digits in the file; u, udot read from its columns */
        worst = 0.0;
        for (size_t i = 0; i < (size_t)s->n * (size_t)s->ndof; i++) {
            double fl = native ? NATIVE_ATOL / 1e-9 : 1e-9; /* see NATIVE_ATOL */
            worst = fmax(worst, fabs(d->q[i] - s->q[i]) / (fabs(s->q[i]) + fl));
            worst = fmax(worst, fabs(d->u[i] - s->u[i]) / (fabs(s->u[i]) + fl));
            worst = fmax(worst, fabs(d->udot[i] - s->udot[i]) / (fabs(s->udot[i]) + fl));
        }
        for (int i = 0; i < s->n; i++) worst = fmax(worst, fabs(d->t[i] - s->t[i]));
    }
    tap_ok(worst <= 1e-9, "so_swing_default equals the synthesised swing (max relative "
           "difference %.3g; %s)", worst, err.msg);
    so_traj_delete(d);
    so_traj_delete(s);
}

static void test_bad_input(const so_model *m)
{
    double q0;
    so_error err = {0};
    so_traj *s = NULL;
    int rc = so_synth_swing(spec, m, 1, &s, &err);
    tap_ok(rc == SO_EINPUT && !s && strstr(err.msg, "rows"), "1 row rejected: %s", err.msg);

    /* a copy of the table with one thing wrong at a time */
    so_synth_coord co[SO_MAX_DOF];
    so_synth_spec bad = *spec;
    memcpy(co, spec->coord, (size_t)spec->ncoord * sizeof co[0]);
    bad.coord = co;
    static const double gc_bad[] = {0, 50, 40}, v3[] = {1, 2, 3};
    int kk = find_coord("knee_angle");
    co[kk].gc = gc_bad; co[kk].value = v3; co[kk].n = 3;
    so_error_clear(&err);
    rc = so_synth_swing(&bad, m, 101, &s, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "knee_angle") && strstr(err.msg, "landmark 3"),
           "non-increasing landmarks rejected: %s", err.msg);
    co[kk] = spec->coord[kk];
    co[kk].n = 2;
    so_error_clear(&err);
    rc = so_synth_check(&bad, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "knee_angle"), "2 landmarks rejected: %s", err.msg);
    co[kk] = spec->coord[kk];
    static const double gc_out[] = {0, 50, 100};
    co[kk].gc = gc_out; co[kk].value = v3; co[kk].n = 3;
    so_error_clear(&err);
    rc = so_synth_check(&bad, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "100"), "landmark at 100 %% rejected: %s", err.msg);
    co[kk] = spec->coord[kk];
    bad.toe_off = 100.0;
    so_error_clear(&err);
    rc = so_synth_check(&bad, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "toe-off"), "toe-off at 100 %% rejected: %s",
           err.msg);
    bad.toe_off = spec->toe_off;
    co[kk].harmonics = 0;
    so_error_clear(&err);
    rc = so_synth_check(&bad, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "knee_angle") && strstr(err.msg, "harmonics"),
           "0 harmonics rejected: %s", err.msg);
    co[kk] = spec->coord[kk];
    co[kk].smooth = -1e-3;
    so_error_clear(&err);
    rc = so_synth_check(&bad, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "smoothing"), "negative smoothing rejected: %s",
           err.msg);
    /* 2H + 1 coefficients from fewer landmarks need the penalty */
    co[kk].smooth = 0.0;
    co[kk].harmonics = co[kk].n / 2;   /* 2H + 1 > n */
    so_error_clear(&err);
    rc = so_synth_swing(&bad, m, 101, &s, &err);
    tap_ok(rc == SO_EINPUT && !s && strstr(err.msg, "without smoothing"),
           "%d landmarks, %d harmonics, no smoothing rejected: %s", co[kk].n, co[kk].harmonics,
           err.msg);
    /* landmarks 1e-9 % apart: the fit is numerically rank deficient */
    static const double gc_close[] = {10, 10 + 1e-9, 10 + 2e-9};
    co[kk].gc = gc_close; co[kk].value = v3; co[kk].n = 3; co[kk].harmonics = 1;
    so_error_clear(&err);
    rc = so_synth_cycle(&bad, kk, 0.1, &q0, NULL, NULL, &err);
    tap_ok(rc == SO_ENUMERIC && strstr(err.msg, "do not determine"),
           "nearly coincident landmarks: numerical failure (rc %d): %s", rc, err.msg);
    co[kk] = spec->coord[kk];
    /* the model asks for a coordinate the table lacks */
    bad.ncoord = spec->ncoord - 1;
    so_error_clear(&err);
    rc = so_synth_swing(&bad, m, 101, &s, &err);
    tap_ok(rc == SO_EINPUT && !s && strstr(err.msg, spec->coord[spec->ncoord - 1].name),
           "model coordinate missing from the table rejected: %s", err.msg);
    double q;
    so_error_clear(&err);
    rc = so_synth_cycle(spec, spec->ncoord, 0.0, &q, NULL, NULL, &err);
    tap_ok(rc == SO_EINPUT, "coordinate index out of range rejected: %s", err.msg);
}

int main(void)
{
    native = getenv("SWINGOPT_NATIVE") && !strcmp(getenv("SWINGOPT_NATIVE"), "1");
    spec = so_synth_default_spec();
    so_error err = {0};
    tap_ok(so_synth_check(spec, &err) == SO_OK, "built-in landmark table is valid (%s)", err.msg);
    T = spec->stride_time;
    t_to = spec->toe_off / 100.0 * T;
    so_model *m = so_model_default(&err);
    if (!tap_ok(m != NULL, "default model (%s)", err.msg)) return tap_done();
    test_fit_closed_forms();
    test_fit_builtin();
    test_landmarks();
    test_consistency();
    test_no_ringing();
    test_torques(m);
    test_swing(m);
    test_data_file(m);
    test_embedded(m);
    test_bad_input(m);
    so_model_free(m);
    return tap_done();
}
