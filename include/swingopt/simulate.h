/* swingopt: forward simulation with SUNDIALS CVODES.
 *
 * The state holds the free (not prescribed) coordinates and their speeds;
 * prescribed coordinates follow the reference swing (q, u, udot at every
 * integrator step, as SD/FAST's sdpres/sdpresacc did).  The free
 * coordinates are driven by the chosen generalized forces plus an optional
 * extra torque (ligament, feedback).  Forward sensitivities with respect to
 * the initial speeds of chosen coordinates are integrated alongside when
 * asked.  The sensitivity right-hand side and the Newton matrix are exact
 * to rounding: for planar models (model.h: planar) from a real tangent of
 * the dynamics, all directions in one pass; for the others by complex-step
 * differentiation (swingopt/dynamics_cs.h). */
#ifndef SWINGOPT_SIMULATE_H
#define SWINGOPT_SIMULATE_H

#include "swingopt/model.h"
#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum so_drive {
    SO_DRIVE_ZERO = 0,     /* no torque: passive */
    SO_DRIVE_SAMPLED,      /* torque samples, linearly interpolated (the lab's way) */
    SO_DRIVE_CONSISTENT    /* inverse dynamics of the swing at every step */
} so_drive;

/* Extra generalized forces added at the free coordinates (ligaments,
 * feedback).  Adds to tau[] (ndof entries); if dq/du are not NULL also adds
 * the partial derivatives d tau_i / d q_j and d tau_i / d u_j (ndof x ndof
 * row-major).  Return 0, or non-zero to stop the integration. */
typedef int (*so_extra_fn)(double t, const double *q, const double *u, double *tau,
                           double *dtau_dq, double *dtau_du, void *user);

#define SO_SIM_MAX_SENS 8

typedef struct so_sim_opts {
    int prescribed[SO_MAX_DOF];  /* 1: follows the swing */
    int passive[SO_MAX_DOF];     /* 1: zero torque at this free coordinate */
    so_drive drive;              /* torque of the other free coordinates */
    /* SO_DRIVE_SAMPLED: ntau samples at tau_t[k] of tau[k * ndof + i] */
    int ntau;
    const double *tau_t;
    const double *tau;
    /* initial state: from the swing at t0, then these overrides */
    int init_u_set[SO_MAX_DOF];
    double init_u[SO_MAX_DOF];   /* rad/s or m/s */
    const double *q0, *u0;       /* whole initial state (swing may be NULL) */
    double t0, t1;               /* default: the swing's range */
    int nout;                    /* outputs when there is no swing */
    double rtol, atol;
    long max_steps;
    so_extra_fn extra;
    void *extra_user;
    /* sensitivities of the trajectory w.r.t. initial speeds of these
     * coordinates (each must be free) */
    int nsens;
    int sens_dof[SO_SIM_MAX_SENS];
    /* Polled at every output time (common.h): non-zero stops the
     * integration with SO_EINTERRUPT, the outputs so far kept.  NULL:
     * never. */
    so_cancel_fn cancel;
    void *cancel_user;
    /* When set, called at every output time instead of storing the
     * trajectory (res->traj then has no rows: n = 0, arrays NULL; dq_dp,
     * du_dp NULL): k the output index (0 .. nout - 1), row the swing row
     * of that time (-1 without a swing), y the state of the free
     * coordinates (their q in coordinate order, then their u), yS[j] its
     * derivative with respect to sensitivity parameter j (same layout;
     * NULL without sensitivities).  For a caller that only needs a sum
     * over the samples (the passive search's error): the cost per sample
     * is then one interpolation of the integrator's dense output. */
    void (*sample)(int k, int nout, int row, double t, const double *y,
                   const double *const *yS, void *user);
    void *sample_user;
    /* 1: the sample callback reads only the positions, y[0 .. nf - 1] and
     * yS[j][0 .. nf - 1]; the speeds may then be left uninterpolated. */
    int sample_q_only;
    /* The prescribed motion's interpolant (so_swing_knots of the swing);
     * NULL: so_simulate makes it (O(rows log rows) per call; a caller
     * that simulates the same swing many times makes it once).  The
     * output times are the swing's rows either way. */
    const so_traj *knots;
    /* 1: the sensitivities are integrated (so the steps are the same as
     * with them stored) but not kept: res->nsens 0, dq_dp and du_dp NULL.
     * For a caller that wants the trajectory of a simulation whose
     * derivatives it already has (the passive result at a million rows:
     * 0.22 GB fewer). */
    int sens_unstored;
    /* 1: the sensitivities are left out of CVODES's error test
     * (CVodeSetSensErrCon false, CVODES's own default): the steps are
     * chosen for the state alone, so the sensitivities are accurate to
     * about the state's tolerance but not controlled.  0 (the default
     * here): every step also passes the sensitivities' error test, as
     * the gradients of a converged answer need.  The passive search's
     * local stage uses 1 (about a fifth fewer steps); its polish, which
     * decides convergence, uses 0. */
    int sens_errcon_off;
} so_sim_opts;

void so_sim_defaults(so_sim_opts *o);

/* Set one option from text, as `swingopt forward --KEY VALUE` and a problem
 * file's [forward] KEY = VALUE take it (swingopt/options.h for the
 * messages; file NULL for the command line).  Keys: prescribe, passive
 * (coordinate lists), init-vel (NAME=DEG_S,...; m/s for translations),
 * rtol, atol, max-steps.  The torques are the caller's (data, files). */
int so_sim_option(so_sim_opts *o, const so_model *m, const char *key, const char *value,
                  const char *file, int line, so_error *err);
/* After the options: no coordinate both prescribed and passive, no initial
 * speed for a prescribed one.  file: named in the message (NULL: none). */
int so_sim_check_options(const so_sim_opts *o, const so_model *m, const char *file, so_error *err);

typedef struct so_sim_result {
    /* the trajectory at the output times (SI; tau: all generalized forces,
     * never NULL; source "simulation") */
    so_traj traj;
    /* n * nsens * ndof: d q_i(t_k) / d p_j at sens[(k * nsens + j) * ndof + i]
     * (zero for prescribed i); likewise d u / d p */
    int nsens;
    double *dq_dp, *du_dp;
    long rhs_evals, steps, sens_rhs_evals;
    double wall_seconds;
    /* the tolerances used: those asked for, unless CVODES found them too
     * tight for the machine's precision (CV_TOO_MUCH_ACC) and they were
     * scaled by its suggested factor (tol_adjusted 1) */
    double rtol_used, atol_used;
    int tol_adjusted;
} so_sim_result;

/* Integrate.  swing may be NULL if q0, u0, t0, t1, nout are given and
 * nothing is prescribed.  On integrator failure returns SO_ENUMERIC with
 * the time reached and what was tried; bad options give SO_EINPUT; then
 * *res is freed.  Cancelled (o->cancel): SO_EINTERRUPT, *res holds the
 * outputs so far (so_sim_result_free it; that is harmless after a
 * failure too). */
int so_simulate(const so_model *m, const so_traj *swing, const so_sim_opts *o,
                so_sim_result *res, so_error *err);
/* Frees the trajectory (so_traj_free) and the sensitivities, zeroes *res. */
void so_sim_result_free(so_sim_result *res);

/* Joint-angle error of a result against the swing at the result's times:
 * RMS and max of (q_sim - q_swing) per coordinate (SI units). */
void so_sim_error(const so_model *m, const so_traj *swing, const so_sim_result *res,
                  double *rms, double *max);

/* Generalized forces of the swing by inverse dynamics at its samples
 * (n * ndof). */
int so_swing_inverse(const so_model *m, const so_traj *s, double *tau, so_error *err);


#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
