/* so_data: per-evaluation scratch of the dynamics algorithms. */
#ifndef SWINGOPT_DATA_INTERNAL_H
#define SWINGOPT_DATA_INTERNAL_H

#include "swingopt/dynamics.h"
#include "util/spatial.h"
#include "dynamics/data_fields.h"
#include "dynamics/sincos.h"

struct so_data {
    SO_DATA_FIELDS(double, so_rbi, so_prbi)
};

/* Joint transforms for q (E, r of every link). */
void so_joint_transforms(const so_model *m, so_data *d, const double *q);
/* Ground poses from the joint transforms (call after so_joint_transforms). */
void so_link_poses(const so_model *m, so_data *d);
/* RNEA with the transforms already set; gravity_on = 0 omits gravity;
 * udot may be NULL (zero). */
void so_rnea(const so_model *m, so_data *d, const double *u, const double *udot,
             int gravity_on, double *tau);
/* CRBA with the transforms already set. */
void so_crba(const so_model *m, so_data *d, double *M);
/* In-place Cholesky of the n x n SPD matrix A (lower triangle, stride lda);
 * returns 0 or the 1-based failing pivot.  so_chol_solve solves
 * L L^T x = b in place. */
int so_chol(double *A, int n, int lda);
void so_chol_solve(const double *L, int n, int lda, double *b);
/* M, c already computed in d; solve the forward or mixed problem. */
int so_solve_forward(const so_model *m, so_data *d, const double *tau, double *udot);
int so_solve_mixed(const so_model *m, so_data *d, const int *prescribed, double *udot,
                   double *tau);

/* The same in planar algebra, for models with m->planar (planar_t.h). */
void so_pl_transforms(const so_model *m, so_data *d, const double *q);
void so_pl_rnea(const so_model *m, so_data *d, const double *u, const double *udot,
                int gravity_on, double *tau);
void so_pl_crba(const so_model *m, so_data *d, const int *rows, double *M);
int so_pl_aba(const so_model *m, so_data *d, const double *u, const int *prescribed,
              double *udot, double *tau);

/* Instantiation macros for the *_t.h algorithm templates (double). */
#define SO_T double
#define SO_RE(x) (x)
#define SO_SIN sin
#define SO_COS cos
#define SO_SQRT sqrt
#define SO_SINCOS(x, s, c) so_sincos((x), (s), (c))
#define SO_DATA so_data
#define SO_TLINK

#include "dynamics/dispatch_t.h"

#endif
