/* The reference swing: mapping a motion table to model coordinates (SI),
 * smooth evaluation between samples. */
#include "motion_internal.h"
#include "swingopt/prepare.h"
#include "swingopt/swing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int column_all_zero(const so_motion *mo, int c)
{
    for (int r = 0; r < mo->nrow; r++)
        if (so_motion_get(mo, r, c) != 0.0) return 0;
    return 1;
}

static int column_varies(const so_motion *mo, int c)
{
    for (int r = 1; r < mo->nrow; r++)
        if (so_motion_get(mo, r, c) != so_motion_get(mo, 0, c)) return 1;
    return 0;
}

/* Defaults: calibrated on the shipped data (see README, "Checks of the
 * input data"). */
#define SO_SWING_TOL_Q_DEG 1.0
#define SO_SWING_TOL_U_DEG_S 10.0

/* The tolerance of the speed and acceleration check (deg, deg/s), or its
 * override SWINGOPT_CONSISTENCY_TOL (a number of degrees; 0 turns the
 * check off). */
static double tol_override = -1;

void so_set_consistency_tol(double deg) { tol_override = isfinite(deg) ? deg : -1; }

static double consistency_tol(int acc)
{
    if (tol_override >= 0) return acc ? 10.0 * tol_override : tol_override;
    const char *e = getenv("SWINGOPT_CONSISTENCY_TOL");
    if (e && *e) {
        char *end;
        double v = strtod(e, &end);
        if (!*end && v >= 0 && isfinite(v)) return acc ? 10.0 * v : v;
    }
    return acc ? SO_SWING_TOL_U_DEG_S : SO_SWING_TOL_Q_DEG;
}

int so__check_jumps(const char *path, const int *line, const char *dof, int rotation,
                    const double *t, const double *q, size_t stride, int n, so_error *err)
{
    const double k = rotation ? 180.0 / M_PI : 1.0, lim = rotation ? SO_SWING_JUMP_DEG : SO_SWING_JUMP_M;
    const char *unit = rotation ? "deg" : "m";
    for (int r = 1; r < n; r++) {
        double d = (q[(size_t)r * stride] - q[(size_t)(r - 1) * stride]) * k;
        if (fabs(d) > lim || !isfinite(d))
            return so_error_at(err, SO_EINPUT, path, line ? line[r] : 0,
                               "coordinate '%s' jumps by %.4g %s between t = %g and %g s (more "
                               "than %g %s between two rows: %sa unit mix-up or a corrupt "
                               "sample?)", dof, d, unit, t[r - 1], t[r], lim, unit,
                               rotation ? "a wrapped angle, " : "");
    }
    return SO_OK;
}

/* Inputs that disagree with themselves (issue 13 item 8): a given speed
 * column integrated over the swing (trapezoid rule from the first row)
 * must give the positions, a given acceleration column the speeds; the
 * worst mismatch of a rotation is reported in degrees (deg/s): refused
 * above the tolerance, a warning above a quarter of it.  A jump between
 * two rows larger than SO_SWING_JUMP_DEG is refused (an angle that wraps,
 * a unit mix-up). */
static int check_consistent(const so_model *m, const so_motion *mo, const so_traj *s,
                            const int *given_u, const int *given_a, so_error *err)
{
    const int n = s->n, nd = s->ndof;
    for (int i = 0; i < nd; i++) {
        int rc = so__check_jumps(mo->path, mo->nrow == n ? mo->line : NULL, m->dof_name[i],
                                 m->dof_kind[i] == SO_AXIS_ROT, s->t, s->q + i, (size_t)nd, n, err);
        if (rc) return rc;
        if (m->dof_kind[i] != SO_AXIS_ROT) continue;
        const double deg = 180.0 / M_PI;
        for (int pass = 0; pass < 2; pass++) {
            if (!(pass ? given_a[i] : given_u[i])) continue;
            const double *x = pass ? s->u : s->q, *dx = pass ? s->udot : s->u;
            /* the derivative of dx at the rows, for the end correction
             * below: the accelerations for the speeds, and for the
             * accelerations the jerk of a cubic spline through them */
            double *ddx = malloc((size_t)n * sizeof *ddx), *y = malloc((size_t)n * sizeof *y);
            if (!ddx || !y) {
                free(ddx);
                free(y);
                return so_error_set(err, SO_EENV, "out of memory");
            }
            for (int r = 0; r < n; r++) {
                y[r] = dx[(size_t)r * nd + i];
                ddx[r] = s->udot[(size_t)r * nd + i];
            }
            so_spline sp;
            if (pass) {
                if (so_spline_interp(&sp, n, s->t, y, NULL)) memset(ddx, 0, (size_t)n * sizeof *ddx);
                else {
                    for (int r = 0; r < n; r++) so_spline_eval(&sp, s->t[r], NULL, &ddx[r], NULL);
                    so_spline_free(&sp);
                }
            }
            double integral = x[i], worst = 0, at = s->t[0];
            for (int r = 1; r < n; r++) {
                double h = s->t[r] - s->t[r - 1];
                /* the trapezoid with its end correction (Euler-Maclaurin,
                 * exact for cubics): a consistent file sampled coarsely
                 * (11 rows in a swing) is not refused */
                integral += 0.5 * h * (y[r - 1] + y[r]) + h * h / 12.0 * (ddx[r - 1] - ddx[r]);
                double e = fabs(integral - x[(size_t)r * nd + i]) * deg;
                if (e > worst) { worst = e; at = s->t[r]; }
            }
            free(ddx);
            free(y);
            double tol = consistency_tol(pass);
            const char *unit = pass ? "deg/s" : "deg";
            const char *what = pass ? "acceleration" : "speed";
            const char *of = pass ? "speeds" : "positions";
            if (tol > 0 && worst > tol)
                return so_error_set(err, SO_EINPUT,
                                    "%s: the %s column of '%s' disagrees with its %s: integrated "
                                    "over the swing it is off by %.3g %s at t = %g s (tolerance %g "
                                    "%s; --consistency-tol DEG or SWINGOPT_CONSISTENCY_TOL=DEG changes it)", mo->path, what,
                                    m->dof_name[i], of, worst, unit, at, tol, unit);
            if (tol > 0 && worst > 0.25 * tol)
                fprintf(stderr, "swingopt: warning: %s: the %s column of '%s' is off its %s by %.3g "
                        "%s (tolerance %g %s)\n", mo->path, what, m->dof_name[i], of, worst, unit, tol,
                        unit);
        }
    }
    return SO_OK;
}

int so_swing_from_motion(const so_model *m, const so_motion *mo, const so_map_opts *opts,
                         so_traj **out, so_error *err)
{
    int given_u[SO_MAX_DOF] = {0}, given_a[SO_MAX_DOF] = {0};
    static const so_map_opts defaults = {0};
    if (!opts) opts = &defaults;
    *out = NULL;
    so_column_map map;
    int rc = so_motion_map(m, mo, opts, &map, err);
    if (rc) return rc;
    int n = mo->nrow, nd = m->ndof;
    if (n < 4) return so_error_set(err, SO_EINPUT, "%s: only %d rows, at least 4 needed", mo->path, n);
    so_traj *s = so__traj_new(n, nd, m);
    double *col = malloc((size_t)n * sizeof *col);
    if (!s || !col) {
        so_traj_delete(s); free(col);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    for (int r = 0; r < n; r++) s->t[r] = so_motion_get(mo, r, 0);
    snprintf(s->source, sizeof s->source, "%s", mo->path);

    for (int i = 0; i < nd; i++) {
        double scale = (m->dof_kind[i] == SO_AXIS_ROT && mo->in_degrees) ? M_PI / 180.0 : 1.0;
        int cq = map.q[i], cu = map.u[i], ca = map.udot[i];
        const char *why_u = "", *why_a = "";
        /* IK output may carry speed columns that are all zeros */
        if (cu >= 0 && column_all_zero(mo, cu) && column_varies(mo, cq)) {
            why_u = " (its speed column is all zeros although the position changes)";
            cu = -1;
        }
        if (ca >= 0 && column_all_zero(mo, ca) &&
            (cu >= 0 ? column_varies(mo, cu) : column_varies(mo, cq))) {
            why_a = " (its acceleration column is all zeros although the speed changes)";
            ca = -1;
        }
        if ((cu < 0 || ca < 0) && !opts->differentiate) {
            const char *c = mo->label[cq];
            so_traj_delete(s); free(col);
            return so_error_set(err, SO_EINPUT,
                                "%s: no %s for coordinate '%s' (column %s)%s; looked for %s_%s; "
                                "differentiate the positions instead (swingopt prepare filters "
                                "and differentiates a trial)", mo->path,
                                cu < 0 ? "speed" : "acceleration", m->dof_name[i], c,
                                cu < 0 ? why_u : why_a, c,
                                cu < 0 ? "vel, _u, _speed" : "acc, _accel, _udot");
        }
        given_u[i] = cu >= 0;
        given_a[i] = ca >= 0;
        for (int r = 0; r < n; r++) {
            s->q[(size_t)r * nd + i] = so_motion_get(mo, r, cq) * scale;
            if (cu >= 0) s->u[(size_t)r * nd + i] = so_motion_get(mo, r, cu) * scale;
            if (ca >= 0) s->udot[(size_t)r * nd + i] = so_motion_get(mo, r, ca) * scale;
        }
        if (cu < 0 || ca < 0) {
            /* cubic spline (not-a-knot) through the positions, or through
             * the given speeds when only accelerations are missing */
            so_spline sp;
            int from_u = cu >= 0;
            for (int r = 0; r < n; r++)
                col[r] = from_u ? s->u[(size_t)r * nd + i] : s->q[(size_t)r * nd + i];
            rc = so_spline_interp(&sp, n, s->t, col, err);
            if (rc) { so_traj_delete(s); free(col); return rc; }
            for (int r = 0; r < n; r++) {
                double d1, d2;
                so_spline_eval(&sp, s->t[r], NULL, &d1, &d2);
                if (from_u) s->udot[(size_t)r * nd + i] = d1;
                else {
                    if (cu < 0) s->u[(size_t)r * nd + i] = d1;
                    if (ca < 0) s->udot[(size_t)r * nd + i] = d2;
                }
            }
            so_spline_free(&sp);
        }
    }
    free(col);
    if ((rc = check_consistent(m, mo, s, given_u, given_a, err))) {
        so_traj_delete(s);
        return rc;
    }
    *out = s;
    return SO_OK;
}

int so_swing_read(const so_model *m, const char *path, const so_map_opts *opts, so_traj **out,
                  so_error *err)
{
    so_motion *mo = NULL;
    *out = NULL;
    int rc = so_motion_read(path, NULL, &mo, err);
    if (rc) return rc;
    rc = so_swing_from_motion(m, mo, opts, out, err);
    so_motion_free(mo);
    return rc;
}

/* The interval [t_lo, t_lo+1] holding t (t_0 < t < t_n-1): t_lo <= t <
 * t_lo+1, the same interval a bisection finds.  Guess and walk: start at
 * *cursor (the interval of the previous call), step to a neighbour while t
 * lies beyond it, and bisect only the rest if t is more than a few
 * intervals away; an integrator asks for times a fraction of a step apart,
 * so this costs O(1) per call whatever the number of rows.  *cursor is
 * updated. */
static int swing_interval(const so_traj *s, int *cursor, double t)
{
    int n = s->n, lo = cursor ? *cursor : 0;
    if (lo < 0 || lo > n - 2) lo = 0;
    int walk = 0;
    while (walk < 4 && lo < n - 2 && s->t[lo + 1] <= t) lo++, walk++;
    while (walk < 4 && lo > 0 && s->t[lo] > t) lo--, walk++;
    if (s->t[lo] > t || s->t[lo + 1] <= t) {
        /* bisect between the bracket the walk left and the end it faces */
        int a = 0, b = n - 1;
        if (s->t[lo] <= t) a = lo; else b = lo;
        while (b - a > 1) {
            int mid = a + (b - a) / 2;
            if (s->t[mid] <= t) a = mid; else b = mid;
        }
        lo = a;
    }
    if (cursor) *cursor = lo;
    return lo;
}

/* Quintic Hermite on [t_i, t_i+1]: with x = (t - t_i)/h the polynomial
 * matches q, u and udot at both ends.  In the basis
 *   H1 = x - 6x^3 + 8x^4 - 3x^5,    H4 = -4x^3 + 7x^4 - 3x^5,
 *   H2 = x^2 (1 - x)^3 / 2,         H3 = x^3 (1 - x)^2 / 2,
 *   H5 = 10x^3 - 15x^4 + 6x^5       (H0 = 1 - H5)
 * it is q(x) = q0 + (q1 - q0) H5 + h (u0 H1 + u1 H4) + h^2 (a0 H2 + a1 H3),
 * evaluated so, with the difference q1 - q0 formed once and u and udot
 * from the basis' derivatives divided by h and h^2 term by term.  Why this
 * form and not only the monomial coefficients about t_i: the
 * monomial form subtracts multiples of q0 and q1 (c3 = 10 (q1 - q0) - ...)
 * and divides the rounding by h^2, so at row spacing h its udot jumped by
 * about 30 eps |q| / h^2 at every row (7e-6 rad/s^2 at 3201 rows, 0.9 at
 * a million), a discontinuity the integrator had to resolve with steps.
 * Here every basis function and derivative is exactly 0 or 1 at x = 0 and
 * x = 1, so q, u and udot at a row are the row's values to an ulp from
 * both sides: the interpolant is C2 to rounding whatever h.
 *
 * Rows at least SO_SWING_MONOMIAL_H (1 ms) apart keep the monomial form:
 * there its jump is below 7e-9 |q| rad/s^2 (for |q| ~ 1, 1e-10 of a
 * swing's accelerations, under any tolerance the integrator is run at),
 * and it is what every recorded result (tests/golden) was computed with,
 * bit for bit.  The two forms are the same polynomial; they differ by
 * rounding only. */
#define SO_SWING_MONOMIAL_H 1e-3
/* The quintic through rows lo and hi of s (hi = lo + 1 for the
 * interpolant of every row; so_swing_knots also asks for rows further
 * apart) at t, t_lo < t < t_hi. */
static void hermite_eval(const so_traj *s, int lo, int hi, double t, double *q, double *u, double *udot)
{
    const int nd = s->ndof;
    double h = s->t[hi] - s->t[lo];
    double x = (t - s->t[lo]) / h, y = 1.0 - x, x2 = x * x;
    const double *q0 = s->q + (size_t)lo * nd, *q1 = s->q + (size_t)hi * nd;
    const double *u0 = s->u + (size_t)lo * nd, *u1 = s->u + (size_t)hi * nd;
    const double *a0 = s->udot + (size_t)lo * nd, *a1 = s->udot + (size_t)hi * nd;
    if (h >= SO_SWING_MONOMIAL_H) {
        for (int i = 0; i < nd; i++) {
            double p0 = q0[i], p1 = q1[i];
            double v0 = h * u0[i], v1 = h * u1[i];
            double w0 = h * h * a0[i], w1 = h * h * a1[i];
            double c0 = p0, c1 = v0, c2 = 0.5 * w0;
            double c3 = -10.0 * p0 - 6.0 * v0 - 1.5 * w0 + 0.5 * w1 - 4.0 * v1 + 10.0 * p1;
            double c4 = 15.0 * p0 + 8.0 * v0 + 1.5 * w0 - w1 + 7.0 * v1 - 15.0 * p1;
            double c5 = -6.0 * p0 - 3.0 * v0 - 0.5 * w0 + 0.5 * w1 - 3.0 * v1 + 6.0 * p1;
            if (q) q[i] = c0 + x * (c1 + x * (c2 + x * (c3 + x * (c4 + x * c5))));
            if (u) u[i] = (c1 + x * (2.0 * c2 + x * (3.0 * c3 + x * (4.0 * c4 + x * 5.0 * c5)))) / h;
            if (udot) udot[i] = (2.0 * c2 + x * (6.0 * c3 + x * (12.0 * c4 + x * 20.0 * c5))) / (h * h);
        }
        return;
    }
    /* the basis and its derivatives at x (d/dx) */
    const double H5 = x2 * x * (10.0 + x * (-15.0 + 6.0 * x)), H1 = x * (1.0 + x2 * (-6.0 + x * (8.0 - 3.0 * x))),
                 H4 = x2 * x * (-4.0 + x * (7.0 - 3.0 * x)), H2 = 0.5 * x2 * y * y * y, H3 = 0.5 * x2 * x * y * y;
    const double D5 = 30.0 * x2 * y * y, D1 = 1.0 + x2 * (-18.0 + x * (32.0 - 15.0 * x)),
                 D4 = x2 * (-12.0 + x * (28.0 - 15.0 * x)), D2 = 0.5 * x * y * y * (2.0 - 5.0 * x),
                 D3 = 0.5 * x2 * y * (3.0 - 5.0 * x);
    const double E5 = 60.0 * x * y * (1.0 - 2.0 * x), E1 = x * (-36.0 + x * (96.0 - 60.0 * x)),
                 E4 = x * (-24.0 + x * (84.0 - 60.0 * x)), E2 = y * (1.0 + x * (-8.0 + 10.0 * x)),
                 E3 = x * (3.0 + x * (-12.0 + 10.0 * x));
    for (int i = 0; i < nd; i++) {
        double dq = q1[i] - q0[i];
        if (q) q[i] = q0[i] + (dq * H5 + h * (u0[i] * H1 + u1[i] * H4 + h * (a0[i] * H2 + a1[i] * H3)));
        if (u) u[i] = dq / h * D5 + u0[i] * D1 + u1[i] * D4 + h * (a0[i] * D2 + a1[i] * D3);
        if (udot) udot[i] = (dq / h * E5 + u0[i] * E1 + u1[i] * E4) / h + a0[i] * E2 + a1[i] * E3;
    }
}

void so_swing_eval_at(const so_traj *s, int *cursor, double t, double *q, double *u, double *udot)
{
    int n = s->n, nd = s->ndof;
    if (n == 1 || t <= s->t[0] || t >= s->t[n - 1]) {
        int r = (n == 1 || t <= s->t[0]) ? 0 : n - 1;
        for (int i = 0; i < nd; i++) {
            if (q) q[i] = s->q[(size_t)r * nd + i];
            if (u) u[i] = s->u[(size_t)r * nd + i];
            if (udot) udot[i] = s->udot[(size_t)r * nd + i];
        }
        return;
    }
    int lo = swing_interval(s, cursor, t);
    hermite_eval(s, lo, lo + 1, t, q, u, udot);
}

void so_swing_eval(const so_traj *s, double t, double *q, double *u, double *udot)
{
    so_swing_eval_at(s, NULL, t, q, u, udot);
}

/* the next row after a: a + stride, or the last row when that passes it
 * or leaves less than stride / 2 rows to it */
static int rows_next(int n, int stride, int a)
{
    int b = a + stride;
    return (b > n - 1 || n - 1 - b < stride / 2) ? n - 1 : b;
}

/* How far the rows at stride `stride` (and the last row) disagree with
 * themselves, relative to the tolerance tol[i] of each coordinate: the
 * largest over knot intervals of 5.78 |delta| / h^2 / tol[i], with
 * delta = q1 - q0 - h (u0 + u1) / 2 + h^2 (a1 - a0) / 12, the remainder
 * of the corrected trapezoid rule (exact for quintics; O(h^5 q^(5)) for
 * smooth data).  A quintic Hermite interpolant whose end values leave such
 * a remainder carries delta H5(x), whose acceleration peaks at
 * |H5''| / h^2 = 10/sqrt(3) / h^2 times delta inside the interval. */
static double knots_excess(const so_traj *s, int stride, const double *tol)
{
    const int n = s->n, nd = s->ndof;
    double worst = 0;
    for (int a = 0; a < n - 1;) {
        int b = rows_next(n, stride, a);
        double h = s->t[b] - s->t[a];
        for (int i = 0; i < nd; i++) {
            size_t ia = (size_t)a * nd + i, ib = (size_t)b * nd + i;
            double d = s->q[ib] - s->q[ia] - 0.5 * h * (s->u[ia] + s->u[ib]) +
                       h * h / 12.0 * (s->udot[ib] - s->udot[ia]);
            double e = 5.78 * fabs(d) / (h * h) / tol[i];
            if (e > worst || !(e == e)) worst = e == e ? e : HUGE_VAL;
        }
        a = b;
    }
    return worst;
}

/* How far the quintic through the knots at stride `stride` misses the
 * rows between them, relative to the tolerances: the largest over knot
 * intervals, coordinates and the rows a quarter, a half and three quarters
 * of the way through each interval of |q - q_r| / tq, |u - u_r| / tu and
 * |udot - udot_r| / ta (O(n / stride) evaluations). */
static double knots_miss(const so_traj *s, int stride, double tq, double tu, double ta)
{
    const int n = s->n, nd = s->ndof;
    double worst = 0;
    for (int a = 0; a < n - 1;) {
        int b = rows_next(n, stride, a), last = a;
        for (int k = 1; k <= 3; k++) {
            int r = a + (int)((long)(b - a) * k / 4);
            if (r <= last || r >= b) continue;
            last = r;
            double q[SO_MAX_DOF], u[SO_MAX_DOF], ad[SO_MAX_DOF];
            hermite_eval(s, a, b, s->t[r], q, u, ad);
            for (int i = 0; i < nd; i++) {
                size_t ri = (size_t)r * nd + i;
                double e = fmax(fabs(q[i] - s->q[ri]) / tq, fmax(fabs(u[i] - s->u[ri]) / tu, fabs(ad[i] - s->udot[ri]) / ta));
                if (e > worst || !(e == e)) worst = e == e ? e : HUGE_VAL;
            }
        }
        a = b;
    }
    return worst;
}

int so_swing_knots(const so_traj *s, so_traj **out, int *stride_out, so_error *err)
{
    const int n = s->n, nd = s->ndof;
    *out = NULL;
    if (stride_out) *stride_out = 1;
    if (n < 3) return SO_OK;
    double tol[SO_MAX_DOF], amax = 1e-2, umax = 1e-2, qspan = 1e-2;
    for (size_t r = 0; r < (size_t)n * nd; r++) {
        amax = fmax(amax, fabs(s->udot[r]));
        umax = fmax(umax, fabs(s->u[r]));
    }
    for (int i = 0; i < nd; i++) {
        double lo = s->q[i], hi = s->q[i];
        for (int r = 1; r < n; r++) {
            lo = fmin(lo, s->q[(size_t)r * nd + i]);
            hi = fmax(hi, s->q[(size_t)r * nd + i]);
        }
        qspan = fmax(qspan, hi - lo);
    }
    for (int i = 0; i < nd; i++) tol[i] = SO_SWING_KNOT_REL * amax;
    /* Double the stride while the knots still reproduce the rows between
     * them within SO_SWING_KNOT_REL (of the largest |udot|, |u| and span
     * of q: smooth rows, however dense, thin until the interpolation error
     * shows), or while they are noisy and a doubling at least halves the
     * noise (noise falls as 1/stride^2); data that are rough rather than
     * noisy keep every row. */
    int stride = 1;
    double e = knots_excess(s, 1, tol);
    for (int st = 2; st <= (n - 1) / 4; st *= 2) {
        double e2 = knots_excess(s, st, tol);
        int noisy = e > 1.0 && e2 < 0.5 * e;
        if (!noisy && !(knots_miss(s, st, SO_SWING_KNOT_REL * qspan, SO_SWING_KNOT_REL * umax, SO_SWING_KNOT_REL * amax) <= 1.0))
            break;
        stride = st;
        e = e2;
    }
    if (stride == 1) return SO_OK;
    int rc = so_swing_rows(s, stride, out, NULL, err);
    if (!rc && stride_out) *stride_out = stride;
    return rc;
}


int so_swing_rows_count(int n, int stride)
{
    if (n < 2 || stride < 1) return n;
    int nk = 1;
    for (int a = 0; a < n - 1; nk++) a = rows_next(n, stride, a);
    return nk;
}

int so_swing_rows(const so_traj *s, int stride, so_traj **out, int *index, so_error *err)
{
    const int n = s->n, nd = s->ndof;
    *out = NULL;
    if (stride < 1) return so_error_set(err, SO_EINPUT, "row stride %d (want >= 1)", stride);
    so_traj *k = calloc(1, sizeof *k);
    if (!k || so_traj_alloc(k, so_swing_rows_count(n, stride), nd, 0)) {
        free(k);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    memcpy(k->label, s->label, sizeof k->label);
    snprintf(k->source, sizeof k->source, "%s", s->source);
    for (int a = 0, j = 0;; j++) {
        k->t[j] = s->t[a];
        if (index) index[j] = a;
        memcpy(k->q + (size_t)j * nd, s->q + (size_t)a * nd, (size_t)nd * sizeof(double));
        memcpy(k->u + (size_t)j * nd, s->u + (size_t)a * nd, (size_t)nd * sizeof(double));
        memcpy(k->udot + (size_t)j * nd, s->udot + (size_t)a * nd, (size_t)nd * sizeof(double));
        if (a >= n - 1) break;
        a = rows_next(n, stride, a);
    }
    *out = k;
    return SO_OK;
}
