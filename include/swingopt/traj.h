/* swingopt: a trajectory, q(t), u(t), udot(t) (and optionally the
 * generalized forces tau(t)) of every model coordinate at n samples, in SI
 * units.  The one type for the reference swing (swing.h), a simulation
 * (simulate.h) and a collocation solution (collocate.h). */
#ifndef SWINGOPT_TRAJ_H
#define SWINGOPT_TRAJ_H

#include "swingopt/model.h"
#include "swingopt/motion.h"

#pragma GCC visibility push(default)
#ifdef __cplusplus
extern "C" {
#endif

typedef struct so_traj {
    int n, ndof;                          /* samples, coordinates */
    double *t;                            /* n */
    double *q, *u, *udot;                 /* n * ndof, row-major, SI */
    double *tau;                          /* n * ndof generalized forces, or NULL */
    char label[SO_MAX_DOF][SO_NAME_LEN];  /* coordinate names ("" if unknown) */
    char source[4096];                    /* where it came from (a file, "simulation") */
} so_traj;

/* Allocate the arrays of *tr (zeroed; tau only if with_tau) and clear the
 * labels and source.  1 <= n, 1 <= ndof <= SO_MAX_DOF.  SO_EINPUT for bad
 * sizes, SO_ENUMERIC when out of memory (then *tr is all zero). */
int so_traj_alloc(so_traj *tr, int n, int ndof, int with_tau);
/* Free the arrays and zero the struct (NULL is fine). */
void so_traj_free(so_traj *tr);
/* For a trajectory on the heap (as so_swing_read gives): so_traj_free, then
 * free(tr) (NULL is fine). */
void so_traj_delete(so_traj *tr);
/* dst = a deep copy of src (dst's old contents are not freed). */
int so_traj_copy(so_traj *dst, const so_traj *src);
/* Set the labels to the model's coordinate names. */
void so_traj_label(so_traj *tr, const so_model *m);

/* Columns of so_traj_motion besides time and q. */
enum {
    SO_TRAJ_VEL = 1,   /* <q>_vel */
    SO_TRAJ_ACC = 2,   /* <q>_acc */
    SO_TRAJ_TAU = 4,   /* <q>_torque, if tr->tau is not NULL */
    SO_TRAJ_ALL = 7
};

/* The trajectory as a motion table named name (NULL: unnamed): time, the
 * model's coordinate names and, as `columns` asks, _vel, _acc, _torque;
 * angles (not torques) in degrees; the table's path is tr->source.  NULL
 * when out of memory or the coordinate count is not the model's. */
so_motion *so_traj_motion(const so_model *m, const so_traj *tr, const char *name, int columns);

#ifdef __cplusplus
}
#endif
#pragma GCC visibility pop
#endif
