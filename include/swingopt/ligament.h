/* swingopt: passive joint moments (ligaments, joint capsule, passive
 * tissue) as an extra generalized force for the simulator, collocation and
 * tracking.
 *
 * Each element acts at one coordinate q (rad) with speed u (rad/s):
 *
 *   tau(q, u) = - k_upper * exp( s_upper * (q - upper))     stop beyond `upper`
 *               + k_lower * exp(-s_lower * (q - lower))     stop below `lower`
 *               - damping * u                               joint viscosity
 *
 * (N m, positive in the direction of positive q).  This is the
 * double-exponential passive moment used by Davy & Audu (1987, J Biomech
 * 20:187-201) and Anderson & Pandy (2001, J Biomech Eng 123:381-390) plus a
 * linear damper: each exponential is k at its limit and grows (or decays)
 * by a factor e per 1/s rad.  A zero k switches that side off.
 *
 * The knee default (so_ligament_knee_default): knee_angle is
 * extension-positive in this model (as in OpenSim's knee_angle), so the
 * upper limit is the hyperextension stop.  Constants: the knee
 * passive-moment coefficients as Falisse et al. (2019, J R Soc Interface
 * 16:20190402) use them, in the same sign convention; that paper is the
 * source used here.  They trace to F. C. Anderson's dissertation (1999,
 * University of Texas at Austin), not to the Anderson & Pandy 2001 paper
 * cited above for the functional form (issue 14 item 7; the dissertation's
 * table was not checked here):
 *   k_upper = 6.09 N m, s_upper = 33.94 /rad, upper = 0.13 rad (7.45 deg of
 *   hyperextension); k_lower = 11.03 N m, s_lower = 11.33 /rad,
 *   lower = -2.4 rad (137 deg of flexion; below 1e-4 N m anywhere in a
 *   swing); damping 0.1 N m s/rad (the joint damping of the same study).
 * A softer alternative (so_ligament_knee_riener) is the hyperextension term
 * of Riener & Edrich (1999, J Biomech 32:539-544), exp(2.220 - 0.150 phi_K)
 * N m with phi_K the knee flexion in degrees: k_upper = exp(2.220) =
 * 9.21 N m at upper = 0, s_upper = 0.150 /deg = 8.594 /rad.
 *
 * The partial derivatives are exact (closed form). */
#ifndef SWINGOPT_LIGAMENT_H
#define SWINGOPT_LIGAMENT_H

#include "swingopt/model.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef struct so_ligament {
    int dof;            /* coordinate index in the model */
    double k_upper;     /* N m at the upper limit (0: no upper stop) */
    double s_upper;     /* 1/rad, > 0 */
    double upper;       /* rad */
    double k_lower;     /* N m at the lower limit (0: no lower stop) */
    double s_lower;     /* 1/rad, > 0 */
    double lower;       /* rad */
    double damping;     /* N m s/rad, >= 0 */
} so_ligament;

#define SO_LIGAMENT_MAX 8

/* A set of elements; pass a pointer to it as the `user` of
 * so_ligament_extra. */
typedef struct so_ligaments {
    int n;
    so_ligament lig[SO_LIGAMENT_MAX];
    int ndof;           /* model->ndof: size of the rows of the partials */
} so_ligaments;

/* Default constants (above) for the knee of model m ("knee_angle").
 * Returns SO_EINPUT if the model has no knee_angle. */
int so_ligament_knee_default(const so_model *m, so_ligament *l, so_error *err);
/* The Riener & Edrich (1999) hyperextension term (above), no damping. */
int so_ligament_knee_riener(const so_model *m, so_ligament *l, so_error *err);

/* Check an element (finite values, k >= 0, s > 0 where k > 0, damping >= 0,
 * dof inside the model).  SO_EINPUT with a message naming the field. */
int so_ligament_check(const so_model *m, const so_ligament *l, so_error *err);

/* The knee ligament as options give it, on the command line and in
 * problem files alike: ligament = none|knee, ligament-model =
 * anderson|riener, and overrides ligament-k (N m), ligament-shape (1/rad),
 * ligament-limit (deg of extension), ligament-damping (N m s/rad). */
typedef struct so_ligament_spec {
    int knee;           /* 1: ligament = knee */
    int model;          /* 0 anderson (the default above), 1 riener */
    int set[4];         /* k, shape, limit, damping given */
    double v[4];
} so_ligament_spec;
/* 1 if key is one of those keys. */
int so_ligament_is_key(const char *key);
/* Set one of them from text (swingopt/options.h for the messages). */
int so_ligament_option(so_ligament_spec *s, const char *key, const char *value, const char *file,
                       int line, so_error *err);
/* The set it describes for model m: empty, or the knee element with the
 * overrides applied and checked.  Overrides without ligament = knee are an
 * error; file is named in messages (NULL: none). */
int so_ligament_build(const so_model *m, const so_ligament_spec *s, so_ligaments *out, const char *file,
                      so_error *err);

/* Moment of one element; *dq, *du (may be NULL) get d tau/d q and
 * d tau/d u. */
double so_ligament_torque(const so_ligament *l, double q, double u, double *dq,
                          double *du);

/* so_extra_fn (simulate.h): adds the moments of the set `user` (a
 * so_ligaments *) to tau and the partials to dtau_dq/dtau_du (ndof x ndof
 * row-major, diagonal entries).  Always returns 0. */
int so_ligament_extra(double t, const double *q, const double *u, double *tau,
                      double *dtau_dq, double *dtau_du, void *user);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
