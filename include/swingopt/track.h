/* swingopt: tracking the reference swing by forward dynamics with
 * inverse-dynamics feedforward plus feedback (computed-torque control), the
 * lab's first stretch: "implement corrections such that the joint angles
 * determined from the forward dynamics simulation agree exactly with
 * experimental data (hint: consider feedback control)".
 *
 * Control law, at the free (tracked) coordinates F, with e = q - q_ref,
 * e' = u - u_ref (reference = the swing at time t):
 *
 *     w    = -(Kp e + Kd e')                    (zero at prescribed coordinates)
 *     tau  = ID(q, u, udot_ref + w)             feedforward "consistent"
 *          = ID(q, u, udot_ref) + M(q) w
 *     tau  = tau_sampled(t) + M(q) w            feedforward "sampled"
 *
 * The feedback torque is M(q) w in both cases.  With the consistent
 * feedforward the closed loop is M (udot - udot_ref - w) = 0 on the free
 * rows, so every tracked coordinate obeys exactly the linear, decoupled
 * error dynamics
 *
 *     e'' + Kd e' + Kp e = 0,
 *
 * also when some coordinates are prescribed (their e is zero and the
 * mixed problem sees the prescribed accelerations on both sides).  Gains
 * from a bandwidth f: wn = 2 pi f, Kp = wn^2, Kd = 2 zeta wn, zeta = 1
 * (critically damped: no overshoot, fastest decay without oscillation).
 * With sampled torques the interpolation error d(t) of the torque is a
 * disturbance: e'' + Kd e' + Kp e = -M^-1 d + O(e), so the error is bounded
 * near |M^-1 d| / wn^2 instead of drifting.  See track.c for why this law
 * rather than joint-space PD with scalar gains. */
#ifndef SWINGOPT_TRACK_H
#define SWINGOPT_TRACK_H

#include "swingopt/model.h"
#include "swingopt/simulate.h"
#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define SO_TRACK_DEFAULT_BANDWIDTH_HZ 10.0

typedef struct so_track_opts {
    /* 1: follows the swing exactly (q, u, udot); the others are free and
     * tracked.  Default: all zero (everything free, pelvis too). */
    int prescribed[SO_MAX_DOF];
    /* Feedforward: SO_DRIVE_CONSISTENT (default) or SO_DRIVE_SAMPLED. */
    so_drive feedforward;
    /* Sampled feedforward: ntau samples tau[k * ndof + i] at tau_t[k],
     * linearly interpolated.  ntau = 0: inverse dynamics of the swing at
     * its own samples (the lab's torques). */
    int ntau;
    const double *tau_t, *tau;
    /* Gains.  gains_set = 1: kp, kd as given (1/s^2 and 1/s, both >= 0:
     * the computed-torque law acts on accelerations, so one pair serves
     * every coordinate, translations and rotations alike).  Otherwise
     * (default) from bandwidth_hz >= 0 and damping > 0; bandwidth 0 turns
     * the feedback off (plain forward dynamics). */
    double bandwidth_hz;         /* default SO_TRACK_DEFAULT_BANDWIDTH_HZ */
    double damping;              /* zeta, default 1 */
    int gains_set;
    int bandwidth_set;           /* bandwidth or damping given (so_track_option) */
    double kp, kd;
    /* Initial state: the swing at its start, then these offsets (to test
     * the error decay).  SI units; only free coordinates may be offset. */
    double init_q_offset[SO_MAX_DOF];
    double init_u_offset[SO_MAX_DOF];
    double rtol, atol;           /* default 1e-8, 1e-10 (as so_simulate) */
    long max_steps;              /* default 200000 */
    /* Handed to the simulation (so_sim_opts.cancel): polled at every
     * output time; NULL: never. */
    so_cancel_fn cancel;
    void *cancel_user;
} so_track_opts;

void so_track_defaults(so_track_opts *o);

/* Set one option from text, as `swingopt track --KEY VALUE` and a problem
 * file's [track] KEY = VALUE take it (swingopt/options.h for the messages;
 * file NULL for the command line).  Keys: torques (consistent|sampled),
 * prescribe (coordinate list), bandwidth (Hz, >= 0), damping (> 0), gains
 * (KP,KD), init-vel-offset (NAME=DEG_S,...), rtol, atol, max-steps. */
int so_track_option(so_track_opts *o, const so_model *m, const char *key, const char *value,
                    const char *file, int line, so_error *err);
/* After the options: gains exclude bandwidth/damping; no speed offset on a
 * prescribed coordinate.  file: named in the message (NULL: none). */
int so_track_check_options(const so_track_opts *o, const so_model *m, const char *file, so_error *err);

typedef struct so_track_result {
    so_sim_result sim;           /* trajectory at the swing's samples; sim.tau
                                    holds the total generalized forces */
    int n, ndof;
    double *tau_fb;              /* n * ndof: feedback part M(q) w at the free
                                    coordinates, 0 at prescribed ones */
    double *err;                 /* n * ndof: q - q_ref (SI) */
    double rms_err[SO_MAX_DOF], max_err[SO_MAX_DOF];     /* |q - q_ref|, SI */
    double fb_rms[SO_MAX_DOF];   /* RMS of the feedback torque */
    double tau_rms[SO_MAX_DOF];  /* RMS of the total torque */
    double fb_share[SO_MAX_DOF]; /* fb_rms / tau_rms; NaN at prescribed ones
                                    (or where tau_rms is 0) */
    double kp, kd;               /* gains used */
    double wn, zeta;             /* sqrt(kp), kd / (2 sqrt(kp)) */
    double bandwidth_hz;         /* wn / (2 pi) */
} so_track_result;

/* Gains of a critically damped (zeta) loop at natural frequency f Hz:
 * kp = (2 pi f)^2, kd = 2 zeta (2 pi f). */
void so_track_gains(double bandwidth_hz, double zeta, double *kp, double *kd);

/* Simulate.  Bad options give SO_EINPUT; integrator failure SO_ENUMERIC
 * (message from so_simulate).  On failure res is left empty. */
int so_track(const so_model *m, const so_traj *swing, const so_track_opts *o,
             so_track_result *res, so_error *err);
void so_track_result_free(so_track_result *res);

/* The generalized forces the controller adds at (t, q, u) (full ndof
 * vectors, SI): consistent feedforward ID(q, u, udot_ref + w), sampled
 * feedforward M(q) w (the sampled torque itself is added by the
 * simulator); zero at prescribed rows.  If dtau_dq and dtau_du are not
 * NULL they receive d tau / d q and d tau / d u (ndof x ndof row-major,
 * columns of prescribed coordinates zero), by complex step - what so_track
 * hands to the integrator.  The feedback part M(q) w goes to tau_fb if not
 * NULL.  Options are checked as by so_track. */
int so_track_control(const so_model *m, const so_traj *swing, const so_track_opts *o,
                     double t, const double *q, const double *u, double *tau,
                     double *tau_fb, double *dtau_dq, double *dtau_du, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
