/* The reference swing: column mapping (with the pelvis_rotation trap),
 * units, differentiation, quintic Hermite evaluation, round trips. */
#include "../tap.h"
#include "swingopt/swing.h"
#include "../traj_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const simm_q[6] = {"pelvis_tx", "pelvis_ty", "pelvis_rotation",
                                      "hip_angle", "knee_angle", "ankle_angle"};

/* A table with the given labels; column c, row r holds 10 c + r / 10. */
static so_motion *table(int nrow, int ncol, const char *const *labels, int in_degrees)
{
    so_motion *mo = so_motion_create(nrow, ncol, labels);
    for (int r = 0; r < nrow; r++) {
        so_motion_set(mo, r, 0, 0.01 * r);
        for (int c = 1; c < ncol; c++) so_motion_set(mo, r, c, 10.0 * c + 0.1 * r);
    }
    mo->in_degrees = in_degrees;
    snprintf(mo->path, sizeof mo->path, "table.mot");
    return mo;
}

static int dof(const so_model *m, const char *name)
{
    for (int i = 0; i < m->ndof; i++)
        if (!strcmp(m->dof_name[i], name)) return i;
    return -1;
}

static void test_mapping(const so_model *m)
{
    so_error err = {0};
    so_column_map map;
    so_map_opts o = {0};
    int P = dof(m, "pelvis_rotation"), H = dof(m, "hip_angle");

    /* SIMM names, shuffled, with _vel/_acc */
    const char *l1[] = {"time", "ankle_angle", "hip_angle", "knee_angle", "pelvis_rotation",
                        "pelvis_ty", "pelvis_tx", "hip_angle_vel", "hip_angle_acc"};
    so_motion *mo = table(5, 9, l1, 1);
    int rc = so_motion_map(m, mo, &o, &map, &err);
    int okq = rc == SO_OK;
    for (int i = 0; okq && i < 6; i++)
        okq = !strcmp(mo->label[map.q[i]], m->dof_name[i]);
    tap_ok(okq, "SIMM names map to themselves, in any column order (rc %d: %s)", rc, err.msg);
    tap_ok(rc == SO_OK && map.u[H] == 7 && map.udot[H] == 8 && map.u[P] == -1,
           "speed/acceleration columns found by _vel/_acc, absent ones -1");
    so_motion_free(mo);

    /* OpenSim names with BOTH pelvis_tilt and OpenSim's pelvis_rotation
     * (about the vertical axis): the planar rotation must be pelvis_tilt */
    const char *l2[] = {"time", "pelvis_rotation", "pelvis_tilt", "pelvis_tx", "pelvis_ty",
                        "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l",
                        "knee_angle_l", "ankle_angle_l", "pelvis_tilt_u"};
    mo = table(5, 12, l2, 1);
    rc = so_motion_map(m, mo, &o, &map, &err);
    tap_ok(rc == SO_OK && !strcmp(mo->label[map.q[P]], "pelvis_tilt"),
           "trap: OpenSim file with pelvis_tilt and pelvis_rotation -> planar rotation is "
           "pelvis_tilt (got '%s'; rc %d: %s)", rc == SO_OK ? mo->label[map.q[P]] : "-", rc, err.msg);
    tap_ok(rc == SO_OK && !strcmp(mo->label[map.q[H]], "hip_flexion_r") &&
           !strcmp(mo->label[map.q[dof(m, "knee_angle")]], "knee_angle_r") &&
           !strcmp(mo->label[map.q[dof(m, "ankle_angle")]], "ankle_angle_r") &&
           map.u[P] == 11,
           "OpenSim right side: hip_flexion_r, knee_angle_r, ankle_angle_r; speed pelvis_tilt_u");
    so_traj *s = NULL;
    o.differentiate = 1;
    rc = so_swing_from_motion(m, mo, &o, &s, &err);
    tap_ok(rc == SO_OK && s && fabs(s->q[2 * 6 + P] - (20.0 + 0.2) * M_PI / 180.0) < 1e-15,
           "trap: swing's pelvis_rotation holds pelvis_tilt's values in radians (%.15g)",
           s ? s->q[2 * 6 + P] : NAN);
    so_traj_delete(s);
    s = NULL;
    o.differentiate = 0;
    o.side = 'l';
    rc = so_motion_map(m, mo, &o, &map, &err);
    tap_ok(rc == SO_OK && !strcmp(mo->label[map.q[H]], "hip_flexion_l") &&
           !strcmp(mo->label[map.q[P]], "pelvis_tilt"),
           "side l: hip_flexion_l, pelvis still pelvis_tilt");
    o.side = 0;
    /* explicit override may take OpenSim's pelvis_rotation on purpose */
    o.map = "pelvis_rotation = pelvis_rotation, hip_angle=hip_flexion_l";
    rc = so_motion_map(m, mo, &o, &map, &err);
    tap_ok(rc == SO_OK && map.q[P] == 1 && !strcmp(mo->label[map.q[H]], "hip_flexion_l"),
           "override 'q=column' wins (rc %d: %s)", rc, err.msg);
    o.map = NULL;
    so_motion_free(mo);

    /* OpenSim naming without pelvis_tilt: never fall back on pelvis_rotation */
    const char *l3[] = {"time", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "hip_flexion_r",
                        "knee_angle_r", "ankle_angle_r"};
    mo = table(5, 7, l3, 1);
    rc = so_motion_map(m, mo, &o, &map, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "pelvis_tilt") && strstr(err.msg, "vertical"),
           "trap: OpenSim names, pelvis_rotation but no pelvis_tilt -> error (%s)", err.msg);
    so_motion_free(mo);

    /* right side asked, only left columns */
    const char *l4[] = {"time", "pelvis_tilt", "pelvis_tx", "pelvis_ty", "hip_flexion_l",
                        "knee_angle_l", "ankle_angle_l"};
    mo = table(5, 7, l4, 1);
    rc = so_motion_map(m, mo, &o, &map, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "hip_flexion_r") && strstr(err.msg, "side l"),
           "missing right-side column: error names it and suggests side l (%s)", err.msg);
    const char *badmaps[][2] = {{"hip=knee_angle_l", "not a coordinate"},
                                {"hip_angle=nosuch", "no column 'nosuch'"},
                                {"hip_angle", "q=column"},
                                {"hip_angle=time", "time"},
                                {"hip_angle=hip_flexion_l,hip_angle=knee_angle_l", "twice"},
                                {"knee_angle=hip_flexion_l", "both"}};
    for (size_t k = 0; k < sizeof badmaps / sizeof badmaps[0]; k++) {
        o.map = badmaps[k][0];
        o.side = 'l';
        rc = so_motion_map(m, mo, &o, &map, &err);
        tap_ok(rc == SO_EINPUT && strstr(err.msg, badmaps[k][1]),
               "bad override '%s' -> SO_EINPUT mentioning '%s' (%s)", badmaps[k][0],
               badmaps[k][1], err.msg);
    }
    o.map = NULL;
    o.side = 0;
    so_motion_free(mo);
}

/* Speeds missing: error without differentiate; with it, a cubic in time is
 * differentiated exactly (the not-a-knot spline reproduces cubics). */
static void test_differentiate(const so_model *m)
{
    const char *labels[7] = {"time", "pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle",
                             "knee_angle", "ankle_angle"};
    int n = 23;
    so_motion *mo = so_motion_create(n, 7, labels);
    snprintf(mo->path, sizeof mo->path, "cubic.mot");
    double t = 0;
    for (int r = 0; r < n; r++) {
        t += 0.01 + 0.004 * (r % 3);   /* uneven steps */
        so_motion_set(mo, r, 0, t);
        for (int c = 1; c < 7; c++)
            so_motion_set(mo, r, c, c - 3.0 * c * t + 2.0 * t * t - (5.0 + c) * t * t * t);
    }
    so_error err = {0};
    so_traj *s = NULL;
    so_map_opts o = {0};
    int rc = so_swing_from_motion(m, mo, &o, &s, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "cubic.mot") && strstr(err.msg, "speed"),
           "no speed columns and no differentiate: SO_EINPUT (%s)", err.msg);
    o.differentiate = 1;
    rc = so_swing_from_motion(m, mo, &o, &s, &err);
    double eu = 0, ea = 0;
    for (int r = 0; rc == SO_OK && r < n; r++)
        for (int c = 1; c < 7; c++) {
            double tt = s->t[r];
            double sc = m->dof_kind[c - 1] == SO_AXIS_ROT ? M_PI / 180.0 : 1.0;
            double du = (-3.0 * c + 4.0 * tt - 3.0 * (5.0 + c) * tt * tt) * sc;
            double dd = (4.0 - 6.0 * (5.0 + c) * tt) * sc;
            eu = fmax(eu, fabs(s->u[r * 6 + c - 1] - du));
            ea = fmax(ea, fabs(s->udot[r * 6 + c - 1] - dd));
        }
    tap_ok(rc == SO_OK && eu < 1e-10 && ea < 1e-8,
           "differentiate: cubic q(t) gives exact u (err %.2g) and udot (err %.2g)", eu, ea);
    so_traj_delete(s);
    so_motion_free(mo);

    /* an all-zero speed column (IK output) is not taken for a speed */
    const char *l2[13] = {"time", "pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle",
                          "knee_angle", "ankle_angle", "pelvis_tx_u", "pelvis_ty_u",
                          "pelvis_rotation_u", "hip_angle_u", "knee_angle_u", "ankle_angle_u"};
    mo = so_motion_create(6, 13, l2);
    snprintf(mo->path, sizeof mo->path, "zeros.mot");
    for (int r = 0; r < 6; r++) {
        so_motion_set(mo, r, 0, 0.1 * r);
        for (int c = 1; c < 7; c++) so_motion_set(mo, r, c, c * 0.1 * r);
    }
    o.differentiate = 0;
    rc = so_swing_from_motion(m, mo, &o, &s, &err);
    tap_ok(rc == SO_EINPUT && strstr(err.msg, "all zeros"),
           "all-zero speed column rejected as a speed (%s)", err.msg);
    so_motion_free(mo);
}

/* p(t) = sum a_k t^k, k = 0..5 */
static const double qa[6] = {0.3, -1.2, 0.8, 2.5, -1.7, 0.9};
static double quintic(double t, int d)
{
    double v = 0;
    for (int k = d; k < 6; k++) {
        double c = qa[k];
        for (int j = 0; j < d; j++) c *= (k - j);
        v += c * pow(t, k - d);
    }
    return v;
}

static void test_hermite(void)
{
    int n = 9, nd = 2;
    so_traj *s = traj_new(n, nd);
    double t = -0.3;
    for (int r = 0; r < n; r++) {
        s->t[r] = t;
        t += 0.07 + 0.05 * (r % 2);
        for (int i = 0; i < nd; i++) {
            double sc = i ? -2.0 : 1.0;
            s->q[r * nd + i] = sc * quintic(s->t[r], 0);
            s->u[r * nd + i] = sc * quintic(s->t[r], 1);
            s->udot[r * nd + i] = sc * quintic(s->t[r], 2);
        }
    }
    double e[3] = {0, 0, 0};
    for (int k = 0; k <= 1000; k++) {
        double tt = s->t[0] + (s->t[n - 1] - s->t[0]) * k / 1000.0;
        double q[2], u[2], a[2];
        so_swing_eval(s, tt, q, u, a);
        e[0] = fmax(e[0], fabs(q[1] + 2.0 * quintic(tt, 0)));
        e[1] = fmax(e[1], fabs(u[1] + 2.0 * quintic(tt, 1)));
        e[2] = fmax(e[2], fabs(a[1] + 2.0 * quintic(tt, 2)));
    }
    tap_ok(e[0] < 1e-13 && e[1] < 1e-12 && e[2] < 1e-10,
           "quintic Hermite reproduces a quintic polynomial: errors q %.2g, u %.2g, udot %.2g",
           e[0], e[1], e[2]);
    double q[2], u[2], a[2];
    so_swing_eval(s, -5.0, q, u, a);
    so_swing_eval(s, s->t[0], NULL, NULL, NULL);
    tap_ok(q[0] == s->q[0] && u[0] == s->u[0] && a[0] == s->udot[0],
           "before the first sample: clamped to the first sample");
    so_swing_eval(s, 99.0, q, u, a);
    tap_ok(q[1] == s->q[(n - 1) * nd + 1] && u[1] == s->u[(n - 1) * nd + 1],
           "after the last sample: clamped to the last sample");
    so_traj_delete(s);

    /* sin(t) sampled at h = 0.05 on [0, 2].  Hermite interpolation error
     * (q, u, udot matched at both ends): e = f^(6)(xi)/6! w(t) with
     * w = ((t - t_i)(t - t_i+1))^3, so |sin - p| <= (h/2)^6 / 720 = 3.4e-13.
     * The derivative errors are led by f^(6)/720 w' and w'':
     * max|w'| = 0.05367 h^5 and max|w''| = 0.375 h^4 give 2.33e-11 and
     * 3.26e-9; the tolerances allow 1.5 times that for the next-order
     * term. */
    double h = 0.05;
    n = 41;
    s = traj_new(n, 1);
    for (int r = 0; r < n; r++) {
        s->t[r] = r * h;
        s->q[r] = sin(s->t[r]);
        s->u[r] = cos(s->t[r]);
        s->udot[r] = -sin(s->t[r]);
    }
    e[0] = e[1] = e[2] = 0;
    for (int k = 0; k < 4000; k++) {
        double tt = 2.0 * (k + 0.5) / 4000.0;
        double qq, uu, aa;
        so_swing_eval(s, tt, &qq, &uu, &aa);
        e[0] = fmax(e[0], fabs(qq - sin(tt)));
        e[1] = fmax(e[1], fabs(uu - cos(tt)));
        e[2] = fmax(e[2], fabs(aa + sin(tt)));
    }
    tap_ok(e[0] <= 3.5e-13, "sin(t), h = 0.05: |q err| %.3g <= 3.5e-13", e[0]);
    tap_ok(e[1] <= 3.5e-11, "sin(t): |u err| %.3g <= 3.5e-11", e[1]);
    tap_ok(e[2] <= 4.9e-9, "sin(t): |udot err| %.3g <= 4.9e-9", e[2]);
    /* continuity at a knot: left and right limits of udot agree */
    double al, ar;
    so_swing_eval(s, s->t[20] - 1e-9, NULL, NULL, &al);
    so_swing_eval(s, s->t[20] + 1e-9, NULL, NULL, &ar);
    tap_ok(fabs(al - ar) < 1e-6, "C2 at a knot: udot jump %.2g", fabs(al - ar));
    so_traj_delete(s);
}

/* How far the interpolant through the knots k misses every row of s,
 * relative to so_swing_knots' tolerances (SO_SWING_KNOT_REL times the
 * largest |udot|, |u| and span of q, each at least 1e-2): the largest of
 * |q - q_r| / tq, |u - u_r| / tu, |udot - udot_r| / ta over rows and
 * coordinates. */
static double knots_miss_every_row(const so_traj *s, const so_traj *k)
{
    const int n = s->n, nd = s->ndof;
    double amax = 1e-2, umax = 1e-2, span = 1e-2, worst = 0;
    for (int i = 0; i < nd; i++) {
        double lo = s->q[i], hi = s->q[i];
        for (int r = 0; r < n; r++) {
            amax = fmax(amax, fabs(s->udot[(size_t)r * nd + i]));
            umax = fmax(umax, fabs(s->u[(size_t)r * nd + i]));
            lo = fmin(lo, s->q[(size_t)r * nd + i]);
            hi = fmax(hi, s->q[(size_t)r * nd + i]);
        }
        span = fmax(span, hi - lo);
    }
    for (int r = 0; r < n; r++) {
        double q[SO_MAX_DOF], u[SO_MAX_DOF], a[SO_MAX_DOF];
        so_swing_eval(k, s->t[r], q, u, a);
        for (int i = 0; i < nd; i++) {
            size_t ri = (size_t)r * nd + i;
            worst = fmax(worst, fabs(q[i] - s->q[ri]) / (SO_SWING_KNOT_REL * span));
            worst = fmax(worst, fabs(u[i] - s->u[ri]) / (SO_SWING_KNOT_REL * umax));
            worst = fmax(worst, fabs(a[i] - s->udot[ri]) / (SO_SWING_KNOT_REL * amax));
        }
    }
    return worst;
}

/* Issue 17 item 1: rows closer than 1 ms.  1 + sin(t) at h = 1e-4 s:
 * q, u and udot must be continuous at every row to rounding (the monomial
 * coefficients used before jumped by about 30 eps |q| / h^2 = 1.3e-6 rad/s^2
 * here), and udot inside the intervals is limited by the rows' own
 * rounding: ulp(q) max|H5''| / h^2 = 4.4e-16 * 5.8 / 1e-8 = 2.6e-7 (the
 * interpolation error, (h/2)^4 0.375 / 720 * ..., is far below). */
static void test_dense(const so_model *m)
{
    const double h = 1e-4;
    const int n = 4101;
    so_traj *s = traj_new(n, 1);
    for (int r = 0; r < n; r++) {
        s->t[r] = r * h;
        s->q[r] = 1.0 + sin(s->t[r]);
        s->u[r] = cos(s->t[r]);
        s->udot[r] = -sin(s->t[r]);
    }
    double jq = 0, ju = 0, ja = 0, ea = 0;
    int cur = 0;
    for (int r = 1; r < n - 1; r++) {
        double ql, ul, al, qr, ur, ar;
        so_swing_eval_at(s, &cur, nextafter(s->t[r], -1.0), &ql, &ul, &al);
        so_swing_eval_at(s, &cur, s->t[r], &qr, &ur, &ar);
        jq = fmax(jq, fabs(ql - qr));
        ju = fmax(ju, fabs(ul - ur));
        ja = fmax(ja, fabs(al - ar));
        double a;
        double tm = s->t[r] + 0.37 * h;
        so_swing_eval_at(s, &cur, tm, NULL, NULL, &a);
        ea = fmax(ea, fabs(a + sin(tm)));
    }
    tap_ok(jq < 1e-15 && ju < 1e-12 && ja < 1e-8,
           "h = 1e-4: C2 at every row to rounding: jumps q %.2g (< 1e-15), u %.2g (< 1e-12), udot %.2g (< 1e-8)",
           jq, ju, ja);
    tap_ok(ea < 1e-6, "h = 1e-4: udot inside the intervals within %.2g of -sin (< 1e-6)", ea);
    /* consistent rows of a smooth motion thin until the interpolation
     * error shows: here to the limit of 4 intervals (stride 1024, H =
     * 0.1024 s), where the quintic's udot error, 0.375 H^4 / 720 = 5.7e-8,
     * is still far below SO_SWING_KNOT_REL max|udot| = 4e-6.  The knots
     * are chosen on three rows per interval; every row is checked here,
     * against twice the tolerance. */
    so_traj *k = NULL;
    int stride = 0;
    so_error err = {0};
    int rc = so_swing_knots(s, &k, &stride, &err);
    double miss = k ? knots_miss_every_row(s, k) : HUGE_VAL;
    tap_ok(rc == SO_OK && k && stride == 1024 && miss <= 2.0,
           "consistent rows at h = 1e-4: knots every %d rows (1024, the limit of 4 intervals), every row "
           "reproduced to %.2g of the tolerance (<= 2)", stride, miss);
    so_traj_delete(k);
    k = NULL;
    /* the same rows printed to 8 significant digits: the noise (up to
     * 5e-8) amplified by 5.8 / h^2 would be some 30 rad/s^2 inside every
     * interval, against max |udot| = 0.4; the knots thin, here to the
     * limit of 4 intervals (stride 1024, H = 0.1 s), and what is left of
     * the noise in udot is 5.8 * 5e-8 / H^2, plus the interpolation error
     * 0.375 H^4 / 720 (test_hermite's bound) */
    char b[64];
    for (int r = 0; r < n; r++) {
        snprintf(b, sizeof b, "%.8g", s->q[r]);
        s->q[r] = strtod(b, NULL);
    }
    rc = so_swing_knots(s, &k, &stride, &err);
    double eq = 0, e2 = 0;
    if (k) {
        for (int r = 0; r < n; r++) {
            double q, a;
            so_swing_eval(k, s->t[r], &q, NULL, &a);
            eq = fmax(eq, fabs(q - 1.0 - sin(s->t[r])));
            e2 = fmax(e2, fabs(a + sin(s->t[r])));
        }
    }
    double H = stride * h, bound = 1.5 * (5.8 * 5e-8 / (H * H) + 0.375 * pow(H, 4) / 720);
    tap_ok(rc == SO_OK && k && stride > 1 && eq < 1e-7 && e2 < bound,
           "8-digit rows at h = 1e-4: knots every %d rows (%d), q within %.2g of the signal (< 1e-7: noise "
           "5e-8 and (H/2)^6/720), udot within %.2g (< %.2g, 1.5 x the noise and interpolation bound; "
           "every row: 30)", stride, k ? k->n : 0, eq, e2, bound);
    so_traj_delete(k);
    so_traj_delete(s);
    /* the shipped swing keeps every row */
    so_traj *d = NULL;
    k = NULL;
    stride = 0;
    rc = so_swing_default(m, &d, &err);
    if (!rc) rc = so_swing_knots(d, &k, &stride, &err);
    /* 101 rows 4.1 ms apart: through every other row the quintic misses the
     * rows between by 2.2e-6 of max|udot| (below SO_SWING_KNOT_REL), through
     * every fourth by 3.3e-5 (above); measured with tools outside this test
     * and checked here at every row */
    miss = k ? knots_miss_every_row(d, k) : HUGE_VAL;
    tap_ok(rc == SO_OK && k && stride == 2 && miss <= 1.0,
           "the built-in swing: knots every %d rows (2), every row reproduced to %.2g of the tolerance (<= 1)",
           stride, miss);
    so_traj_delete(k);
    so_traj_delete(d);
}

static void test_round_trip(const so_model *m)
{
    int n = 11;
    so_traj *s = traj_new(n, 6);
    snprintf(s->source, sizeof s->source, "made up");
    for (int r = 0; r < n; r++) {
        s->t[r] = 0.5 + 0.04 * r;
        for (int i = 0; i < 6; i++) {
            s->q[r * 6 + i] = 0.1 * (i + 1) * sin(r + i);
            s->u[r * 6 + i] = (i - 2.5) * cos(r * 0.3 + i);
            s->udot[r * 6 + i] = 20.0 * (i + 1) * sin(r * 0.2 - i);
        }
    }
    so_motion *mo = so_traj_motion(m, s, NULL, SO_TRAJ_VEL | SO_TRAJ_ACC);
    tap_ok(mo && mo->ncol == 19 && mo->in_degrees &&
           !strcmp(mo->label[dof(m, "hip_angle") + 1], "hip_angle") &&
           !strcmp(mo->label[7 + dof(m, "knee_angle")], "knee_angle_vel") &&
           !strcmp(mo->label[13 + dof(m, "ankle_angle")], "ankle_angle_acc"),
           "to_motion: time, q, q_vel, q_acc");
    int H = dof(m, "hip_angle"), X = dof(m, "pelvis_tx");
    tap_ok(mo && fabs(so_motion_get(mo, 3, 1 + H) - s->q[3 * 6 + H] * 180.0 / M_PI) < 1e-12 &&
           so_motion_get(mo, 3, 1 + X) == s->q[3 * 6 + X],
           "to_motion: angles in degrees, translations in metres");
    char path[256];
    snprintf(path, sizeof path, "/tmp/so_swing_rt_%ld.mot", (long)getpid());
    so_error err = {0};
    int rc = so_motion_write_simm(path, mo, &err);
    so_traj *b = NULL;
    if (!rc) rc = so_swing_read(m, path, NULL, &b, &err);
    double w = 0;
    for (int k = 0; rc == SO_OK && k < n * 6; k++) {
        w = fmax(w, fabs(b->q[k] - s->q[k]) / fmax(fabs(s->q[k]), 1e-3));
        w = fmax(w, fabs(b->u[k] - s->u[k]) / fmax(fabs(s->u[k]), 1e-3));
        w = fmax(w, fabs(b->udot[k] - s->udot[k]) / fmax(fabs(s->udot[k]), 1e-3));
    }
    tap_ok(rc == SO_OK && w < 1e-9, "swing -> SIMM file -> swing: relative error %.2g < 1e-9 "
           "(rc %d: %s)", w, rc, err.msg);
    unlink(path);
    so_traj_delete(b);

    /* with torques */
    double *tau = calloc((size_t)n * 6, sizeof *tau);
    for (int k = 0; k < n * 6; k++) tau[k] = 1.5 * k;
    so_traj with_tau = *s;
    with_tau.tau = tau;
    so_motion *mt = so_traj_motion(m, &with_tau, NULL, SO_TRAJ_TAU);
    tap_ok(mt && mt->ncol == 13 && !strcmp(mt->label[7 + H], "hip_angle_torque") &&
           so_motion_get(mt, 2, 7 + H) == tau[2 * 6 + H],
           "to_motion with torques: <q>_torque columns, unscaled");
    /* and back: so_motion_torques returns the same numbers, in model order */
    double *bt = NULL, *btau = NULL;
    int bn = 0;
    rc = mt ? so_motion_torques(m, mt, "mt.mot", &bt, &btau, &bn, &err) : -1;
    double dmax = rc == SO_OK ? 0.0 : INFINITY;
    for (int k = 0; rc == SO_OK && k < n; k++) {
        dmax = fmax(dmax, fabs(bt[k] - s->t[k]));
        for (int i = 0; i < 6; i++) dmax = fmax(dmax, fabs(btau[k * 6 + i] - tau[k * 6 + i]));
    }
    tap_ok(rc == SO_OK && bn == n && dmax == 0.0,
           "motion -> so_motion_torques: %d rows, max difference %g (rc %d: %s)", bn, dmax, rc, err.msg);
    free(bt);
    free(btau);
    rc = so_motion_torques(m, mo, "plain.mot", &bt, &btau, &bn, &err);
    tap_ok(rc == SO_EINPUT && !bt && !btau && bn == 0 &&
               strstr(err.msg, "plain.mot: no column 'pelvis_tx_torque'"),
           "no torque columns: SO_EINPUT naming the table and the column ('%s')", err.msg);
    so_motion_free(mt);
    free(tau);
    so_motion_free(mo);
    so_traj_delete(s);
}

static void test_default(const so_model *m)
{
    const char *text = so_swing_default_text();
    tap_ok(text && !strncmp(text, "name ", 5), "embedded default swing text starts with 'name'");
    so_traj *s = NULL;
    so_error err = {0};
    int rc = so_swing_default(m, &s, &err);
    tap_ok(rc == SO_OK && s && s->n >= 4 && s->ndof == m->ndof,
           "so_swing_default parses (%d samples; rc %d: %s)", s ? s->n : 0, rc, err.msg);
    if (s) {
        /* the embedded file's speeds must be consistent with its positions:
         * a trapezoid integral of hip u over the swing matches the change
         * of hip q to within the rule's error */
        int H = dof(m, "hip_angle");
        double integral = 0;
        for (int r = 1; r < s->n; r++)
            integral += 0.5 * (s->u[r * 6 + H] + s->u[(r - 1) * 6 + H]) * (s->t[r] - s->t[r - 1]);
        double dq = s->q[(s->n - 1) * 6 + H] - s->q[H];
        tap_ok(fabs(integral - dq) < 1e-3 * fmax(1.0, fabs(dq)),
               "default swing: integral of hip u %.6f = change of hip q %.6f", integral, dq);
    }
    so_traj_delete(s);
}

/* so_swing_eval_at (a cursor, guess and walk) gives the bits of
 * so_swing_eval (bisection) at times in any order: increasing in small
 * steps, jumping far, outside the range. */
static void test_eval_cursor(const so_model *m)
{
    so_error err = {0};
    so_traj *s = NULL;
    if (!tap_ok(!so_swing_default(m, &s, &err), "default swing (%s)", err.msg)) return;
    int cur = 0, bad = 0, n = 0, nd = m->ndof;
    double span = s->t[s->n - 1] - s->t[0];
    unsigned x = 12345;
    for (int k = 0; k < 5000; k++) {
        double t;
        if (k < 3000) t = s->t[0] - 0.01 + (span + 0.02) * k / 2999.0;
        else {
            x = x * 1103515245u + 12345u;
            t = s->t[0] - 0.01 + (span + 0.02) * (x >> 8) / 16777216.0;
        }
        if (k % 97 == 0) t = s->t[(k / 97) % s->n]; /* exactly on a row */
        double q1[SO_MAX_DOF], u1[SO_MAX_DOF], a1[SO_MAX_DOF], q2[SO_MAX_DOF], u2[SO_MAX_DOF], a2[SO_MAX_DOF];
        so_swing_eval(s, t, q1, u1, a1);
        so_swing_eval_at(s, &cur, t, q2, u2, a2);
        n++;
        if (memcmp(q1, q2, nd * sizeof *q1) || memcmp(u1, u2, nd * sizeof *u1) || memcmp(a1, a2, nd * sizeof *a1))
            bad++;
    }
    tap_ok(bad == 0, "so_swing_eval_at with a cursor = so_swing_eval bit for bit at %d times (%d differ)", n, bad);
    so_traj_delete(s);
}

/* so_swing_rows: rows 0, k, 2k, ... and the last, a last interval shorter
 * than k / 2 joined to the one before.  3201 rows at stride 4: 0..3200 by
 * 4, 801 rows; 10 rows at stride 4: 0, 4, 9 (9 - 8 = 1 < 2 joins); 11 rows
 * at stride 4: 0, 4, 8, 10 (10 - 8 = 2, not < 2).  The rows are copies,
 * bit for bit. */
static void test_rows(void)
{
    const int n = 3201, nd = 2;
    so_traj *s = traj_new(n, nd);
    for (int k = 0; k < n; k++) {
        s->t[k] = 1e-4 * k;
        for (int i = 0; i < nd; i++) {
            s->q[k * nd + i] = sin(k + i);
            s->u[k * nd + i] = cos(k + i);
            s->udot[k * nd + i] = -sin(k + i);
        }
    }
    so_traj *r = NULL;
    so_error err = {0};
    int rc = so_swing_rows(s, 4, &r, NULL, &err);
    int same = rc == SO_OK && r && r->n == 801 && so_swing_rows_count(n, 4) == 801;
    for (int j = 0; same && j < r->n; j++) {
        int k = 4 * j;
        same = r->t[j] == s->t[k] && r->q[j * nd + 1] == s->q[k * nd + 1] && r->u[j * nd] == s->u[k * nd] &&
               r->udot[j * nd + 1] == s->udot[k * nd + 1];
    }
    tap_ok(same, "every 4th of 3201 rows: 801 rows, copies of rows 0, 4, .., 3200 (rc %d %s)", rc, err.msg);
    so_traj_delete(r);
    tap_ok(so_swing_rows_count(10, 4) == 3 && so_swing_rows_count(11, 4) == 4 && so_swing_rows_count(5, 1) == 5,
           "row counts: 10 rows by 4 -> 3 (short last interval joined), 11 by 4 -> 4, stride 1 keeps all");
    s->n = 10;
    int idx[3] = {-1, -1, -1};
    rc = so_swing_rows(s, 4, &r, idx, &err);
    tap_ok(rc == SO_OK && r->n == 3 && r->t[1] == s->t[4] && r->t[2] == s->t[9] && idx[0] == 0 && idx[1] == 4 &&
               idx[2] == 9,
           "10 rows by 4: rows 0, 4, 9 (index %d %d %d)", idx[0], idx[1], idx[2]);
    so_traj_delete(r);
    s->n = n;
    so_traj_delete(s);
}

int main(void)
{
    /* the tables here carry synthetic speed columns that are not the
     * derivatives of their positions (mapping and round-trip tests): the
     * speed-against-position check of the readers is off for them (it has
     * its cases in tests/bad_inputs) */
    setenv("SWINGOPT_CONSISTENCY_TOL", "0", 1);
    so_error err = {0};
    so_model *m = so_model_default(&err);
    if (!m) {
        tap_ok(0, "default model: %s", err.msg);
        return tap_done();
    }
    int names = m->ndof == 6;
    for (int i = 0; names && i < 6; i++) names = dof(m, simm_q[i]) >= 0;
    tap_ok(names, "default model has the six SIMM coordinates");
    if (!names) return tap_done();
    test_mapping(m);
    test_eval_cursor(m);
    test_differentiate(m);
    test_hermite();
    test_rows();
    test_dense(m);
    test_round_trip(m);
    test_default(m);
    so_model_free(m);
    return tap_done();
}
