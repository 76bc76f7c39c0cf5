/* swingopt: the reference swing, q(t), u(t), udot(t) for every model
 * coordinate, in SI units, with smooth evaluation between samples.
 *
 * Between samples the swing is a C2 piecewise quintic Hermite interpolant
 * of (q, u, udot) at the samples, so u(t) is exactly dq/dt and udot(t) is
 * exactly du/dt everywhere: the "consistent" kinematics that Risher et al.
 * (1997) ask for. */
#ifndef SWINGOPT_SWING_H
#define SWINGOPT_SWING_H

#include "swingopt/model.h"
#include "swingopt/motion.h"
#include "swingopt/traj.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

/* The reference swing is a trajectory (traj.h) without tau; heap
 * swings are freed with so_traj_delete. */

/* Column mapping options for so_swing_from_motion. */
typedef struct so_map_opts {
    char side;                 /* 'r' or 'l' for OpenSim names; 0 = 'r' */
    /* Overrides "q=column,q=column"; NULL for none. */
    const char *map;
    /* If the motion lacks speed/acceleration columns, differentiate the
     * positions with a cubic spline (else that is an error). */
    int differentiate;
} so_map_opts;

/* Which column of a motion table holds each coordinate's position, speed
 * and acceleration (-1: none).  Speeds of the column C are looked for as
 * C_vel, C_u, C_speed; accelerations as C_acc, C_accel, C_udot. */
typedef struct so_column_map {
    int ndof;
    int q[SO_MAX_DOF];
    int u[SO_MAX_DOF];
    int udot[SO_MAX_DOF];
} so_column_map;

/* The column mapping alone (no unit conversion).  Every coordinate needs a
 * position column; the rule for pelvis_rotation is in columns.c. */
int so_motion_map(const so_model *m, const so_motion *mo,
                  const so_map_opts *opts, so_column_map *map, so_error *err);

/* What a column holds, by its name. */
typedef enum so_label_kind {
    SO_LABEL_VALUE = 0,   /* a coordinate (no suffix, or Moco .../value) */
    SO_LABEL_SPEED,       /* _vel, _u, _speed, Moco .../speed */
    SO_LABEL_ACCEL,       /* _acc, _accel, _udot, Moco .../accel */
    SO_LABEL_FORCE,       /* _torque, _moment, _force: a generalized force */
    SO_LABEL_OTHER        /* another Moco label (.../activation, ...) */
} so_label_kind;

/* The matching key of a column: its coordinate under our planar name
 * (hip_flexion_<side> -> hip_angle, knee_angle_<side> -> knee_angle,
 * ankle_angle_<side> -> ankle_angle, pelvis_tilt -> pelvis_rotation; Moco
 * labels by their coordinate; a pelvis_rotation in a table with 3D names
 * (names3d) never matches the planar one) and what it holds.  Two columns
 * of two tables hold the same quantity when key and kind agree, e.g.
 * hip_angle_torque and hip_flexion_r_moment. */
so_label_kind so_label_key(const char *label, char side, int names3d, char *key,
                           size_t n);
/* The table uses OpenSim/3D coordinate names (the pelvis_rotation rule of
 * columns.c). */
int so_motion_uses_3d_names(const so_motion *mo);
/* A column's name as OpenSim writes it for that side: our planar names
 * become OpenSim's (hip_angle -> hip_flexion_<side>, knee_angle ->
 * knee_angle_<side>, ankle_angle -> ankle_angle_<side>, pelvis_rotation ->
 * pelvis_tilt unless names3d), other names are kept; generalized forces
 * are named as OpenSim's Inverse Dynamics tool names them: <coordinate>_moment
 * for rotations, <coordinate>_force for translations.  -1 if it does not
 * fit in n. */
int so_opensim_label(const char *label, char side, int names3d, char *out, size_t n);

/* Map the table's columns to the model's coordinates (SIMM names first,
 * then OpenSim names: pelvis_tilt -> pelvis_rotation, hip_flexion_r ->
 * hip_angle, ...; OpenSim's pelvis_rotation is never used as the planar
 * rotation) and convert to SI.  Errors name the file and the column. */
int so_swing_from_motion(const so_model *m, const so_motion *mo,
                         const so_map_opts *opts, so_traj **out,
                         so_error *err);
/* Read a file and map it (convenience). */
int so_swing_read(const so_model *m, const char *path,
                  const so_map_opts *opts, so_traj **out, so_error *err);
/* The default swing compiled into the library (data/gait_swing.mot). */
int so_swing_default(const so_model *m, so_traj **out, so_error *err);
const char *so_swing_default_text(void);


/* Evaluate at time t (clamped to the sample range).  Any output may be
 * NULL. */
void so_swing_eval(const so_traj *s, double t, double *q, double *u,
                   double *udot);
/* The same values, with *cursor (start at 0; one per caller and thread)
 * remembering the sample interval of the last call: O(1) per call when
 * successive times are close, as an integrator asks for them; NULL: a
 * bisection, O(log n). */
void so_swing_eval_at(const so_traj *s, int *cursor, double t, double *q, double *u,
                      double *udot);

/* The rows the prescribed motion is interpolated through (its knots).
 * Every knot costs the integrator work: the quintic interpolant is C2, its
 * third derivative jumps at every knot, and at each jump CVODES fails an
 * error test and drops its order, so with every row a knot the steps grow
 * with the rows (the built-in swing at rtol 1e-8: 580 steps at 101 rows,
 * 1219 at 201) although the motion is the same.  So the knots are every
 * stride-th row (and the last), stride the largest power of two that keeps
 * 4 or more knots and for which
 *   - smooth rows: the quintic through the knots reproduces the rows
 *     between them (checked a quarter, half and three quarters of the way
 *     through every interval) within SO_SWING_KNOT_REL of the swing's
 *     largest |udot|, |u| and span of q (of any coordinate, each at least
 *     1e-2): the built-in swing keeps every 2nd row (2.2e-6 of max|udot|
 *     off; every 4th would be 3.3e-5), and denser rows of the same motion
 *     thin to about as many knots, so the steps follow the dynamics (288 at
 *     101 rows, 285 at 3201); or
 *   - noisy rows: dense rows printed to finite precision disagree with
 *     themselves at the scale of their spacing h (the position difference
 *     of two rows is off the one their speeds and accelerations imply by
 *     delta, the rounding of q and of the times), which the quintic turns
 *     into an acceleration of about 5.8 delta / h^2 inside the interval,
 *     noise that grows as 1 / h^2 (10-digit rows a million to 0.41 s: some
 *     1e3 rad/s^2); while that noise is above the tolerance and a doubling
 *     at least halves it, the stride doubles.
 * Data that are rough rather than smooth or noisy keep every row.  *out
 * NULL and *stride 1 when every row is a knot, else a new trajectory of
 * the knot rows (so_traj_delete).  The samples themselves are still every
 * row (the passive search's error, the written results): this is only the
 * interpolant of the prescribed motion between them. */
#define SO_SWING_KNOT_REL 1e-5
int so_swing_knots(const so_traj *s, so_traj **out, int *stride, so_error *err);
/* The rows 0, stride, 2 stride, ... of s and its last row, a last interval
 * shorter than stride / 2 joined to the one before (the knots' rows, and
 * the passive search's subsample): a new trajectory (t, q, u, udot; no
 * tau) to so_traj_delete; index (NULL, or so_swing_rows_count entries)
 * gets the row of s each comes from.  so_swing_rows_count gives its row
 * count for n rows (n itself when n < 2). */
int so_swing_rows(const so_traj *s, int stride, so_traj **out, int *index, so_error *err);
int so_swing_rows_count(int n, int stride);

/* The generalized forces in a table's <q>_torque columns (as swingopt
 * inverse writes them), one per model coordinate: *t (nrow) and *tau
 * (nrow * ndof, row-major), both to free; *n the row count.  A missing
 * column is SO_EINPUT "NAME: no column 'hip_angle_torque' (...)", with
 * NAME the table's file name as given. */
int so_motion_torques(const so_model *m, const so_motion *mo, const char *name, double **t,
                      double **tau, int *n, so_error *err);


#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
