/* Tracking by computed-torque control (src/optimise/track.c):
 *  - gains from a bandwidth (closed form);
 *  - the control law: tau - tau_fb = ID(q, u, udot_ref), tau_fb = M(q) w;
 *  - its partial derivatives (complex step) against central differences;
 *  - max hip/knee/ankle error below 0.01 deg with the default gains, on the
 *    built-in swing and on the real trial, and feedback removing the drift
 *    of the sampled torques;
 *  - the error decay after an initial-state error against the closed-form
 *    solution of e'' + Kd e' + Kp e = 0 (critically and under-damped);
 *  - bad options. */
#include "swingopt/dynamics.h"
#include "swingopt/motion.h"
#include "swingopt/prepare.h"
#include "swingopt/track.h"
#include "../tap.h"

static const char *const joints[3] = {"hip_angle", "knee_angle", "ankle_angle"};
#define DEG (180.0 / M_PI)

/* the pelvis and the ankle prescribed, as in the lab's section X */
static void prescribe_pelvis_ankle(const so_model *m, int *pres)
{
    const char *names[4] = {"pelvis_tx", "pelvis_ty", "pelvis_rotation", "ankle_angle"};
    for (int k = 0; k < 4; k++) pres[so_model_dof(m, names[k])] = 1;
}

static void test_gains(void)
{
    double kp, kd;
    so_track_gains(10.0, 1.0, &kp, &kd);
    TAP_NEAR(kp, 400.0 * M_PI * M_PI, 1e-9, "Kp at 10 Hz = (2 pi 10)^2 (1/s^2)");
    TAP_NEAR(kd, 40.0 * M_PI, 1e-12, "Kd at 10 Hz, zeta 1 = 2 (2 pi 10) (1/s)");
    so_track_gains(2.0, 0.5, &kp, &kd);
    TAP_NEAR(kd, 4.0 * M_PI, 1e-12, "Kd at 2 Hz, zeta 0.5 = 2 0.5 (2 pi 2) (1/s)");
    so_track_opts o;
    so_track_defaults(&o);
    int none = 1;
    for (int i = 0; i < SO_MAX_DOF; i++) none = none && !o.prescribed[i];
    tap_ok(o.feedforward == SO_DRIVE_CONSISTENT && o.bandwidth_hz == 10.0 && o.damping == 1.0 &&
               !o.gains_set && none,
           "defaults: consistent feedforward, 10 Hz, zeta 1, nothing prescribed");
}

/* The law at an off-reference state, and its Jacobian. */
static void test_control(const so_model *m, const so_traj *s)
{
    const int n = m->ndof;
    so_data *d = so_data_create(m);
    double t = s->t[0] + 0.37 * (s->t[s->n - 1] - s->t[0]);
    double qr[SO_MAX_DOF], ur[SO_MAX_DOF], ar[SO_MAX_DOF], q[SO_MAX_DOF], u[SO_MAX_DOF];
    so_swing_eval(s, t, qr, ur, ar);
    for (int i = 0; i < n; i++) {
        q[i] = qr[i] + 0.03 * (i % 3 - 1) + 0.01;
        u[i] = ur[i] - 0.2 * (i % 2) + 0.1;
    }
    for (int mode = 0; mode < 2; mode++) {
        for (int pp = 0; pp < 2; pp++) {
            so_track_opts o;
            so_track_defaults(&o);
            o.feedforward = mode ? SO_DRIVE_SAMPLED : SO_DRIVE_CONSISTENT;
            o.bandwidth_hz = 3.0;
            if (pp) prescribe_pelvis_ankle(m, o.prescribed);
            const char *what = mode ? "sampled" : "consistent";
            const char *pw = pp ? "pelvis+ankle prescribed" : "all free";
            double tau[SO_MAX_DOF], fb[SO_MAX_DOF];
            double J[2][SO_MAX_DOF * SO_MAX_DOF];
            so_error err = {0};
            int rc = so_track_control(m, s, &o, t, q, u, tau, fb, J[0], J[1], &err);
            if (!tap_ok(rc == 0, "so_track_control %s, %s (%s)", what, pw, rc ? err.msg : "ok"))
                continue;
            /* independent: w, M(q) w and ID(q, u, a_ref) from the dynamics */
            double kp, kd, w[SO_MAX_DOF], M[SO_MAX_DOF * SO_MAX_DOF], id[SO_MAX_DOF];
            so_track_gains(3.0, 1.0, &kp, &kd);
            for (int i = 0; i < n; i++)
                w[i] = o.prescribed[i] ? 0 : -(kp * (q[i] - qr[i]) + kd * (u[i] - ur[i]));
            so_mass_matrix(m, d, q, M);
            so_inverse(m, d, q, u, ar, id);
            double efb = 0, etau = 0, scale = 0;
            for (int i = 0; i < n; i++) {
                double mw = 0;
                for (int j = 0; j < n; j++) mw += M[i * n + j] * w[j];
                if (o.prescribed[i]) mw = 0;
                double want = o.prescribed[i] ? 0 : (mode ? mw : id[i] + mw);
                efb = fmax(efb, fabs(fb[i] - mw));
                etau = fmax(etau, fabs(tau[i] - want));
                scale = fmax(scale, fabs(want));
            }
            tap_ok(efb <= 1e-12 * (1 + scale) && etau <= 1e-10 * (1 + scale),
                   "%s, %s: feedback = M(q) w (err %.2g), torque = %s (err %.2g, scale %.3g)", what,
                   pw, efb, mode ? "M(q) w" : "ID(q, u, udot_ref) + M(q) w", etau, scale);
            /* Jacobian against central differences */
            double jerr = 0, jmax = 0;
            for (int j = 0; j < n; j++) {
                for (int v = 0; v < 2; v++) {
                    double h = 1e-6, xp[SO_MAX_DOF], xm[SO_MAX_DOF], tp[SO_MAX_DOF], tm[SO_MAX_DOF];
                    const double *x = v ? u : q;
                    memcpy(xp, x, sizeof xp);
                    memcpy(xm, x, sizeof xm);
                    xp[j] += h;
                    xm[j] -= h;
                    so_track_control(m, s, &o, t, v ? q : xp, v ? xp : u, tp, NULL, NULL, NULL, &err);
                    so_track_control(m, s, &o, t, v ? q : xm, v ? xm : u, tm, NULL, NULL, NULL, &err);
                    for (int i = 0; i < n; i++) {
                        double fd = o.prescribed[j] ? 0 : (tp[i] - tm[i]) / (2 * h);
                        jerr = fmax(jerr, fabs(J[v][i * n + j] - fd));
                        jmax = fmax(jmax, fabs(fd));
                    }
                }
            }
            tap_ok(jerr <= 1e-6 * jmax,
                   "%s, %s: d tau/d(q, u) by complex step against central differences: max "
                   "difference %.3g of max entry %.3g (tol 1e-6 relative)",
                   what, pw, jerr, jmax);
        }
    }
    so_data_free(d);
}

/* max hip/knee/ankle error (deg) of a run */
static double worst_joint_error(const so_model *m, const so_track_result *r, double *hka)
{
    double w = 0;
    for (int j = 0; j < 3; j++) {
        hka[j] = r->max_err[so_model_dof(m, joints[j])] * DEG;
        w = fmax(w, hka[j]);
    }
    return w;
}

/* Default gains: error < 0.01 deg with both feedforwards; sampled torques
 * without feedback drift visibly more than with it. */
static void test_accuracy(const so_model *m, const so_traj *s, const char *name)
{
    for (int pp = 0; pp < 2; pp++) {
        for (int mode = 0; mode < 2; mode++) {
            so_track_opts o;
            so_track_defaults(&o);
            o.feedforward = mode ? SO_DRIVE_SAMPLED : SO_DRIVE_CONSISTENT;
            if (pp) prescribe_pelvis_ankle(m, o.prescribed);
            const char *what = mode ? "sampled" : "consistent";
            const char *pw = pp ? "pelvis+ankle prescribed" : "all free";
            so_track_result r;
            so_error err = {0};
            int rc = so_track(m, s, &o, &r, &err);
            if (!tap_ok(rc == 0, "%s: track, %s, %s, default gains (%s)", name, what, pw,
                        rc ? err.msg : "ok"))
                continue;
            double e[3], worst = worst_joint_error(m, &r, e);
            tap_ok(worst < 0.01,
                   "%s, %s, %s, 10 Hz: max error hip %.3g, knee %.3g, ankle %.3g deg (< 0.01)",
                   name, what, pw, e[0], e[1], e[2]);
            if (mode == 1) {
                /* same run without feedback: the lab's forward drift */
                so_track_result r0;
                o.bandwidth_hz = 0;
                if (so_track(m, s, &o, &r0, &err) == 0) {
                    double e0[3], worst0 = worst_joint_error(m, &r0, e0);
                    tap_ok(worst0 > 5 * worst,
                           "%s, sampled, %s: feedback cuts the drift: worst joint %.3g deg "
                           "without feedback, %.3g deg at 10 Hz (factor > 5)",
                           name, pw, worst0, worst);
                    so_track_result_free(&r0);
                } else {
                    tap_ok(0, "%s: run without feedback (%s)", name, err.msg);
                }
            } else {
                /* exact law: the feedback has almost nothing to do */
                double share = 0;
                for (int j = 0; j < 3; j++) {
                    double x = r.fb_share[so_model_dof(m, joints[j])];
                    if (isfinite(x)) share = fmax(share, x);
                }
                tap_ok(share < 1e-4, "%s, consistent, %s: feedback share of the joint torque "
                       "%.3g (< 1e-4)", name, pw, share);
            }
            so_track_result_free(&r);
        }
    }
}

/* e(t) for e'' + 2 zeta wn e' + wn^2 e = 0 */
static double closed_form(double e0, double v0, double wn, double zeta, double t)
{
    if (zeta == 1.0) return (e0 + (v0 + wn * e0) * t) * exp(-wn * t);
    double wd = wn * sqrt(1 - zeta * zeta);
    return exp(-zeta * wn * t) * (e0 * cos(wd * t) + (v0 + zeta * wn * e0) / wd * sin(wd * t));
}

/* Start off the data; consistent feedforward must give the linear error
 * dynamics exactly, coordinate by coordinate. */
static void test_decay(const so_model *m, const so_traj *s)
{
    const int n = m->ndof;
    const double f = 2.0;
    for (int cse = 0; cse < 3; cse++) {
        double zeta = cse == 2 ? 0.5 : 1.0;
        int pp = cse == 1;
        so_track_opts o;
        so_track_defaults(&o);
        o.bandwidth_hz = f;
        o.damping = zeta;
        if (pp) prescribe_pelvis_ankle(m, o.prescribed);
        int hip = so_model_dof(m, "hip_angle"), knee = so_model_dof(m, "knee_angle");
        int ankle = so_model_dof(m, "ankle_angle"), tx = so_model_dof(m, "pelvis_tx");
        o.init_u_offset[hip] = 20.0 / DEG;    /* +20 deg/s */
        o.init_q_offset[knee] = -3.0 / DEG;   /* -3 deg ... */
        o.init_u_offset[knee] = 40.0 / DEG;   /* ... and +40 deg/s */
        if (!pp) {
            o.init_u_offset[ankle] = -50.0 / DEG;
            o.init_u_offset[tx] = 0.05;       /* m/s */
        }
        so_track_result r;
        so_error err = {0};
        const char *what = cse == 0 ? "zeta 1, all free" : cse == 1 ? "zeta 1, pelvis+ankle prescribed"
                                                                    : "zeta 0.5, all free";
        int rc = so_track(m, s, &o, &r, &err);
        if (!tap_ok(rc == 0, "decay run, %s (%s)", what, rc ? err.msg : "ok")) continue;
        double wn = 2 * M_PI * f, dmax = 0, peak = 0, dmid = 0, emid = 0;
        int kmid = r.n / 4;
        for (int k = 0; k < r.n; k++) {
            double t = r.sim.traj.t[k] - r.sim.traj.t[0];
            for (int i = 0; i < n; i++) {
                double want = closed_form(o.init_q_offset[i], o.init_u_offset[i], wn, zeta, t);
                double got = r.err[(size_t)k * n + i];
                dmax = fmax(dmax, fabs(got - want));
                peak = fmax(peak, fabs(want));
                if (k == kmid && i == hip) {
                    dmid = got;
                    emid = want;
                }
            }
        }
        /* tolerance: the integrator's (rtol 1e-8, atol 1e-10) error on an
         * error signal of about 1e-2 rad, well below the 1e-6 rad used */
        tap_ok(dmax < 1e-6 && peak > 1e-3,
               "%s: e(t) of every coordinate follows the closed form: max deviation %.3g rad "
               "(< 1e-6) on errors up to %.3g rad; hip at t = %.3f s: %.9f vs %.9f rad",
               what, dmax, peak, r.sim.traj.t[kmid] - r.sim.traj.t[0], dmid, emid);
        so_track_result_free(&r);
    }
}

static void test_bad_options(const so_model *m, const so_traj *s)
{
    so_track_opts o;
    so_track_result r;
    so_error err = {0};
    so_track_defaults(&o);
    o.gains_set = 1;
    o.kp = -1;
    tap_ok(so_track(m, s, &o, &r, &err) == SO_EINPUT, "negative Kp rejected: %s", err.msg);
    so_track_defaults(&o);
    o.damping = 0;
    tap_ok(so_track(m, s, &o, &r, &err) == SO_EINPUT, "zero damping rejected: %s", err.msg);
    so_track_defaults(&o);
    for (int i = 0; i < m->ndof; i++) o.prescribed[i] = 1;
    tap_ok(so_track(m, s, &o, &r, &err) == SO_EINPUT, "all prescribed rejected: %s", err.msg);
    so_track_defaults(&o);
    o.prescribed[0] = 1;
    o.init_u_offset[0] = 0.1;
    tap_ok(so_track(m, s, &o, &r, &err) == SO_EINPUT, "offset on a prescribed coordinate rejected: %s",
           err.msg);
    so_track_defaults(&o);
    o.feedforward = SO_DRIVE_ZERO;
    tap_ok(so_track(m, s, &o, &r, &err) == SO_EINPUT, "feedforward 'zero' rejected: %s", err.msg);
}

static so_traj *real_swing(const so_model *m)
{
    const char *dir = tap_env("SWINGOPT_SHARED_DATA", NULL);
    if (!dir) return NULL;
    char kin[4096], grf[4096];
    snprintf(kin, sizeof kin, "%s/opensim-gait10dof/subject01_walk_IK.mot", dir);
    snprintf(grf, sizeof grf, "%s/opensim-gait10dof/subject01_walk_grf.mot", dir);
    so_motion *mk = NULL, *mg = NULL;
    so_error err = {0};
    if (so_motion_read(kin, NULL, &mk, &err) || so_motion_read(grf, NULL, &mg, &err)) {
        so_motion_free(mk);
        return NULL;
    }
    so_prepare_opts po;
    so_prepare_opts_default(&po);
    so_prepare_result pr;
    so_traj *s = NULL;
    if (so_prepare(m, mk, mg, &po, &pr, &err) == 0) {
        s = pr.swing;
        pr.swing = NULL;
        so_prepare_result_free(&pr);
    } else {
        printf("# prepare failed: %s\n", err.msg);
    }
    so_motion_free(mk);
    so_motion_free(mg);
    return s;
}

int main(void)
{
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!tap_ok(m && so_swing_default(m, &s, &err) == 0, "default model and swing (%s)",
                err.msg[0] ? err.msg : "ok"))
        return tap_done();
    test_gains();
    test_control(m, s);
    test_accuracy(m, s, "built-in swing");
    test_decay(m, s);
    test_bad_options(m, s);
    so_traj *rs = real_swing(m);
    if (rs) {
        test_accuracy(m, rs, "subject01 right swing");
        so_traj_delete(rs);
    } else {
        tap_skip("real trial not found under SWINGOPT_SHARED_DATA (or not preparable)");
    }
    so_traj_delete(s);
    so_model_free(m);
    return tap_done();
}
