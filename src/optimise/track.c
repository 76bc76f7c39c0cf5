/* Tracking the reference swing: forward dynamics with inverse-dynamics
 * feedforward and computed-torque feedback.  See swingopt/track.h.
 *
 * Why computed torque rather than joint-space PD with scalar gains.
 * The plain law tau = tau_ff - Kp_i e_i - Kd_i e_i' gives the error
 * dynamics M(q) e'' + Kd e' + Kp e = -(disturbance): the closed-loop
 * frequencies are those of M(q)^-1 Kp, which change along the swing, and the
 * coordinates are coupled through the off-diagonal terms of M (a hip torque
 * accelerates knee and ankle too).  The leg's inertias span two orders of
 * magnitude (the whole leg about the hip, the foot about the ankle, the
 * pelvis translations in kg rather than kg m^2), so one set of gains is at
 * once sluggish at the hip and stiff at the ankle, and "gains from a stated
 * bandwidth" has no exact meaning.  Scaling the feedback by the mass matrix
 * instead,
 *     tau = ID(q, u, udot_ref - Kp e - Kd e') = M(q)(udot_ref + w) + c(q, u),
 * cancels the inertia and the velocity/gravity terms exactly (the model is
 * the plant here), leaving e'' + Kd e' + Kp e = 0 for every tracked
 * coordinate, decoupled, linear and time-invariant: the gains then follow
 * from a bandwidth exactly, Kp = wn^2, Kd = 2 zeta wn, and zeta = 1 is the
 * fastest decay without overshoot.  This is the computed-torque (inverse
 * dynamics) control of robotics (Spong, Hutchinson and Vidyasagar 2006,
 * Robot Modeling and Control, ch. on inverse dynamics), and the same
 * desired-acceleration law that computed muscle control uses to track
 * measured gait (Thelen, Anderson and Delp 2003, J Biomech 36:321-328).
 * It costs one inverse dynamics (or one mass matrix) per evaluation.
 *
 * Partial derivatives for the integrator's Newton iteration: the feedback
 * torque is passed to so_simulate as its `extra` term, with d tau / d q and
 * d tau / d u by complex step through the complex instantiation of the same
 * RNEA / CRBA code (dynamics_cs.h), so the Jacobian stays exact to rounding
 * (the mass matrix's dependence on q included). */
#include "swingopt/track.h"
#include "swingopt/dynamics.h"
#include "swingopt/dynamics_cs.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CS_STEP 1e-30

void so_track_defaults(so_track_opts *o)
{
    memset(o, 0, sizeof *o);
    o->feedforward = SO_DRIVE_CONSISTENT;
    o->bandwidth_hz = SO_TRACK_DEFAULT_BANDWIDTH_HZ;
    o->damping = 1.0;
    o->rtol = 1e-8;
    o->atol = 1e-10;
    o->max_steps = 200000;
}

void so_track_gains(double f, double zeta, double *kp, double *kd)
{
    double wn = 2.0 * M_PI * f;
    *kp = wn * wn;
    *kd = 2.0 * zeta * wn;
}

typedef struct track_ctx {
    const so_model *m;
    const so_traj *s;
    int pres[SO_MAX_DOF];
    int consistent;         /* 1: tau = ID(q, u, udot_ref + w); 0: M(q) w */
    double kp, kd;
    so_data *d;
    so_data_cs *dc;
} track_ctx;

/* Feedback acceleration w = -(kp e + kd e'), zero at prescribed rows.
 * Generic over real and complex q, u (the reference is real). */
#define FEEDBACK_ACC(c, q, u, qr, ur, w)                                      \
    do {                                                                      \
        for (int i_ = 0; i_ < (c)->m->ndof; i_++)                             \
            (w)[i_] = (c)->pres[i_] ? 0.0                                     \
                      : -((c)->kp * ((q)[i_] - (qr)[i_]) +                    \
                          (c)->kd * ((u)[i_] - (ur)[i_]));                    \
    } while (0)

/* The controller's torque at all rows (prescribed rows are overwritten
 * by the mixed problem; they are left untouched here). */
static void control_real(track_ctx *c, const double *q, const double *u, const double *qr,
                         const double *ur, const double *ar, double *out)
{
    const int n = c->m->ndof;
    double w[SO_MAX_DOF];
    FEEDBACK_ACC(c, q, u, qr, ur, w);
    if (c->consistent) {
        double v[SO_MAX_DOF];
        for (int i = 0; i < n; i++) v[i] = ar[i] + w[i];
        so_inverse(c->m, c->d, q, u, v, out);
    } else {
        double M[SO_MAX_DOF * SO_MAX_DOF];
        so_mass_matrix(c->m, c->d, q, M);
        for (int i = 0; i < n; i++) {
            double s = 0;
            for (int j = 0; j < n; j++) s += M[i * n + j] * w[j];
            out[i] = s;
        }
    }
}

static void control_cs(track_ctx *c, const double complex *q, const double complex *u,
                       const double *qr, const double *ur, const double *ar,
                       double complex *out)
{
    const int n = c->m->ndof;
    double complex w[SO_MAX_DOF];
    FEEDBACK_ACC(c, q, u, qr, ur, w);
    if (c->consistent) {
        double complex v[SO_MAX_DOF];
        for (int i = 0; i < n; i++) v[i] = ar[i] + w[i];
        so_inverse_cs(c->m, c->dc, q, u, v, out);
    } else {
        double complex M[SO_MAX_DOF * SO_MAX_DOF];
        so_mass_matrix_cs(c->m, c->dc, q, M);
        for (int i = 0; i < n; i++) {
            double complex s = 0;
            for (int j = 0; j < n; j++) s += M[i * n + j] * w[j];
            out[i] = s;
        }
    }
}

/* so_extra_fn: adds the controller torque (and its partials) at the free
 * rows. */
static int track_extra(double t, const double *q, const double *u, double *tau,
                       double *dtau_dq, double *dtau_du, void *user)
{
    track_ctx *c = user;
    const int n = c->m->ndof;
    double qr[SO_MAX_DOF], ur[SO_MAX_DOF], ar[SO_MAX_DOF], f[SO_MAX_DOF];
    so_swing_eval(c->s, t, qr, ur, ar);
    control_real(c, q, u, qr, ur, ar, f);
    for (int i = 0; i < n; i++)
        if (!c->pres[i]) tau[i] += f[i];
    if (dtau_dq && dtau_du) {
        double complex qc[SO_MAX_DOF], uc[SO_MAX_DOF], fc[SO_MAX_DOF];
        for (int i = 0; i < n; i++) {
            qc[i] = q[i];
            uc[i] = u[i];
        }
        for (int j = 0; j < n; j++) {
            if (c->pres[j]) continue; /* not a state: never differentiated */
            qc[j] = q[j] + CS_STEP * _Complex_I;
            control_cs(c, qc, uc, qr, ur, ar, fc);
            qc[j] = q[j];
            for (int i = 0; i < n; i++)
                if (!c->pres[i]) dtau_dq[i * n + j] += cimag(fc[i]) / CS_STEP;
            uc[j] = u[j] + CS_STEP * _Complex_I;
            control_cs(c, qc, uc, qr, ur, ar, fc);
            uc[j] = u[j];
            for (int i = 0; i < n; i++)
                if (!c->pres[i]) dtau_du[i * n + j] += cimag(fc[i]) / CS_STEP;
        }
    }
    return 0;
}

void so_track_result_free(so_track_result *r)
{
    if (!r) return;
    so_sim_result_free(&r->sim);
    free(r->tau_fb);
    free(r->err);
    memset(r, 0, sizeof *r);
}

/* Check the options and fill the context (gains, masks, scratch). */
static int ctx_init(track_ctx *c, const so_model *m, const so_traj *swing,
                    const so_track_opts *o, so_error *err)
{
    memset(c, 0, sizeof *c);
    const int n = m->ndof;
    if (!swing) return so_error_set(err, SO_EINPUT, "tracking needs a reference swing");
    if (swing->ndof != n)
        return so_error_set(err, SO_EINPUT, "the swing has %d coordinates, the model %d",
                            swing->ndof, n);
    if (o->feedforward != SO_DRIVE_CONSISTENT && o->feedforward != SO_DRIVE_SAMPLED)
        return so_error_set(err, SO_EINPUT, "feedforward must be consistent or sampled");
    double kp, kd;
    if (o->gains_set) {
        if (!(o->kp >= 0 && isfinite(o->kp)) || !(o->kd >= 0 && isfinite(o->kd)))
            return so_error_set(err, SO_EINPUT, "gains must be finite and >= 0 (kp %g, kd %g)",
                                o->kp, o->kd);
        kp = o->kp;
        kd = o->kd;
    } else {
        if (!(o->bandwidth_hz >= 0 && isfinite(o->bandwidth_hz)))
            return so_error_set(err, SO_EINPUT, "bandwidth must be finite and >= 0 Hz, not %g",
                                o->bandwidth_hz);
        if (!(o->damping > 0 && isfinite(o->damping)))
            return so_error_set(err, SO_EINPUT, "damping ratio must be positive, not %g",
                                o->damping);
        so_track_gains(o->bandwidth_hz, o->damping, &kp, &kd);
    }
    int nfree = 0;
    for (int i = 0; i < n; i++) {
        if (!o->prescribed[i]) nfree++;
        else if (o->init_q_offset[i] != 0 || o->init_u_offset[i] != 0)
            return so_error_set(err, SO_EINPUT,
                                "'%s' is prescribed: its initial state comes from the data",
                                m->dof_name[i]);
    }
    if (nfree == 0)
        return so_error_set(err, SO_EINPUT, "every coordinate is prescribed: nothing to track");
    c->m = m;
    c->s = swing;
    c->consistent = o->feedforward == SO_DRIVE_CONSISTENT;
    c->kp = kp;
    c->kd = kd;
    for (int i = 0; i < n; i++) c->pres[i] = o->prescribed[i] != 0;
    c->d = so_data_create(m);
    c->dc = so_data_cs_create(m);
    if (!c->d || !c->dc) {
        so_data_free(c->d);
        so_data_cs_free(c->dc);
        c->d = NULL;
        c->dc = NULL;
        return so_error_set(err, SO_EENV, "out of memory");
    }
    return SO_OK;
}

static void ctx_free(track_ctx *c)
{
    so_data_free(c->d);
    so_data_cs_free(c->dc);
    c->d = NULL;
    c->dc = NULL;
}

/* feedback torque M(q) w at the free rows */
static void feedback_torque(track_ctx *c, double t, const double *q, const double *u,
                            double *fb)
{
    const int n = c->m->ndof;
    double qr[SO_MAX_DOF], ur[SO_MAX_DOF], w[SO_MAX_DOF], M[SO_MAX_DOF * SO_MAX_DOF];
    so_swing_eval(c->s, t, qr, ur, NULL);
    FEEDBACK_ACC(c, q, u, qr, ur, w);
    so_mass_matrix(c->m, c->d, q, M);
    for (int i = 0; i < n; i++) {
        fb[i] = 0;
        if (!c->pres[i])
            for (int j = 0; j < n; j++) fb[i] += M[i * n + j] * w[j];
    }
}

int so_track_control(const so_model *m, const so_traj *swing, const so_track_opts *o,
                     double t, const double *q, const double *u, double *tau,
                     double *tau_fb, double *dtau_dq, double *dtau_du, so_error *err)
{
    track_ctx c;
    int rc = ctx_init(&c, m, swing, o, err);
    if (rc) return rc;
    const int n = m->ndof;
    for (int i = 0; i < n; i++) tau[i] = 0;
    if (dtau_dq && dtau_du)
        for (int k = 0; k < n * n; k++) dtau_dq[k] = dtau_du[k] = 0;
    track_extra(t, q, u, tau, dtau_dq, dtau_du, &c);
    if (tau_fb) feedback_torque(&c, t, q, u, tau_fb);
    ctx_free(&c);
    return SO_OK;
}

int so_track(const so_model *m, const so_traj *swing, const so_track_opts *o,
             so_track_result *res, so_error *err)
{
    memset(res, 0, sizeof *res);
    const int n = m->ndof;
    track_ctx c;
    int rc = ctx_init(&c, m, swing, o, err);
    if (rc) return rc;
    double *tt = NULL, *tau = NULL;

    so_sim_opts so;
    so_sim_defaults(&so);
    for (int i = 0; i < n; i++) so.prescribed[i] = c.pres[i];
    if (c.consistent) {
        /* the whole torque comes from the controller: ID(q, u, udot_ref + w) */
        so.drive = SO_DRIVE_ZERO;
    } else {
        so.drive = SO_DRIVE_SAMPLED;
        if (o->ntau > 0) {
            so.ntau = o->ntau;
            so.tau_t = o->tau_t;
            so.tau = o->tau;
        } else {
            tt = malloc((size_t)swing->n * sizeof *tt);
            tau = malloc((size_t)swing->n * n * sizeof *tau);
            if (!tt || !tau) {
                rc = so_error_set(err, SO_EENV, "out of memory");
                goto done;
            }
            memcpy(tt, swing->t, (size_t)swing->n * sizeof *tt);
            if ((rc = so_swing_inverse(m, swing, tau, err))) goto done;
            so.ntau = swing->n;
            so.tau_t = tt;
            so.tau = tau;
        }
    }
    double q0[SO_MAX_DOF], u0[SO_MAX_DOF];
    so_swing_eval(swing, swing->t[0], q0, u0, NULL);
    for (int i = 0; i < n; i++) {
        q0[i] += o->init_q_offset[i];
        u0[i] += o->init_u_offset[i];
    }
    so.q0 = q0;
    so.u0 = u0;
    so.rtol = o->rtol;
    so.atol = o->atol;
    so.max_steps = o->max_steps;
    so.extra = track_extra;
    so.extra_user = &c;
    so.cancel = o->cancel;
    so.cancel_user = o->cancel_user;
    if ((rc = so_simulate(m, swing, &so, &res->sim, err))) goto done;

    /* feedback torque and error at the output samples */
    const so_sim_result *r = &res->sim;
    res->n = r->traj.n;
    res->ndof = n;
    res->tau_fb = calloc((size_t)r->traj.n * n, sizeof *res->tau_fb);
    res->err = calloc((size_t)r->traj.n * n, sizeof *res->err);
    if (!res->tau_fb || !res->err) {
        rc = so_error_set(err, SO_EENV, "out of memory");
        goto done;
    }
    double s_fb[SO_MAX_DOF] = {0}, s_tau[SO_MAX_DOF] = {0}, s_e[SO_MAX_DOF] = {0};
    for (int k = 0; k < r->traj.n; k++) {
        const double *q = r->traj.q + (size_t)k * n, *u = r->traj.u + (size_t)k * n;
        double qr[SO_MAX_DOF], fb[SO_MAX_DOF];
        so_swing_eval(swing, r->traj.t[k], qr, NULL, NULL);
        feedback_torque(&c, r->traj.t[k], q, u, fb);
        for (int i = 0; i < n; i++) {
            double e = q[i] - qr[i];
            res->tau_fb[(size_t)k * n + i] = fb[i];
            res->err[(size_t)k * n + i] = e;
            s_fb[i] += fb[i] * fb[i];
            s_tau[i] += r->traj.tau[(size_t)k * n + i] * r->traj.tau[(size_t)k * n + i];
            s_e[i] += e * e;
            if (fabs(e) > res->max_err[i]) res->max_err[i] = fabs(e);
        }
    }
    for (int i = 0; i < n; i++) {
        res->rms_err[i] = sqrt(s_e[i] / r->traj.n);
        res->fb_rms[i] = sqrt(s_fb[i] / r->traj.n);
        res->tau_rms[i] = sqrt(s_tau[i] / r->traj.n);
        res->fb_share[i] = c.pres[i] || !(res->tau_rms[i] > 0) ? NAN : res->fb_rms[i] / res->tau_rms[i];
    }
    res->kp = c.kp;
    res->kd = c.kd;
    res->wn = sqrt(c.kp);
    res->zeta = c.kp > 0 ? c.kd / (2.0 * sqrt(c.kp)) : NAN;
    res->bandwidth_hz = res->wn / (2.0 * M_PI);
done:
    free(tt);
    free(tau);
    ctx_free(&c);
    if (rc) so_track_result_free(res);
    return rc;
}
