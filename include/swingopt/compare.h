/* swingopt: comparing two motion tables column by column (swingopt
 * compare), e.g. swingopt inverse's torques against OpenSim's Inverse
 * Dynamics result. */
#ifndef SWINGOPT_COMPARE_H
#define SWINGOPT_COMPARE_H

#include "swingopt/motion.h"
#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef struct so_compare_opts {
    char side;            /* side of OpenSim names, 'r' or 'l' (0: 'r') */
    /* Comma list of columns to compare, each a label of A or of B; NULL or
     * "": every column of A that has a match in B. */
    const char *columns;
    int has_from, has_to; /* window [from, to] (s); default the overlap */
    double from, to;
} so_compare_opts;

typedef struct so_compare_column {
    char name_a[256], name_b[256];
    char key[256];        /* the shared key (so_label_key) */
    so_label_kind kind;
    int angle;            /* compared in degrees (rotation, its speed, ...) */
    const char *unit;     /* "deg", "deg/s", "deg/s^2", "m", "m/s", "m/s^2",
                           * "N m", "N" or "" */
    double rms_a, rms_b;  /* RMS of each over the window */
    double rms_diff;      /* RMS of A - B */
    double max_diff;      /* largest |A - B| and when */
    double t_max_diff;
    double corr;          /* Pearson correlation (NAN if either is constant) */
} so_compare_column;

typedef struct so_compare_result {
    double t0, t1;        /* first and last time of A used */
    int n;                /* rows of A in the window */
    int ncol;
    so_compare_column *col;
    double *t;            /* n */
    double *a, *b;        /* ncol * n: column c at a + c * n; B interpolated */
} so_compare_result;

/* Compare A and B over the window: the rows of A inside it (and inside
 * B's time range, to 1 % of B's sample interval), B interpolated to those
 * times by a not-a-knot cubic spline through its samples.  Columns match
 * by so_label_key (hip_angle_torque in A and hip_flexion_r_moment in B);
 * angles (and their speeds and accelerations) are compared in degrees
 * whatever each table stores.  Errors (SO_EINPUT): no common column (the
 * message lists both tables' columns), a requested column in neither
 * table or without a match, an empty window, fewer than 2 rows of A in it,
 * B with fewer than 4 rows. */
int so_compare(const so_motion *A, const so_motion *B, const so_compare_opts *o,
               so_compare_result *r, so_error *err);
void so_compare_result_free(so_compare_result *r);

/* Overlay plot: one panel per compared column, A solid, B dashed,
 * labelled label_a and label_b. */
int so_compare_plot(const char *path, const so_compare_result *r, const char *label_a,
                    const char *label_b, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
