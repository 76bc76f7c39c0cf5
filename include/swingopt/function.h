/* swingopt: scalar functions of one coordinate, as OpenSim's CustomJoint
 * uses them for a joint centre that moves with the joint angle (the knee of
 * the gait models: the tibia's translation follows knee_angle).
 *
 * Kinds (after OpenSim 4's Function classes, read from its documentation
 * and source, opensim-core OpenSim/Common/{Constant,LinearFunction,
 * PiecewiseLinearFunction,PolynomialFunction,SimmSpline}.cpp):
 *   constant      f = c0
 *   linear        f = c0 x + c1
 *   piecewise     linear interpolation of the knots, the end segments'
 *                 slopes outside
 *   polynomial    f = c0 x^(n-1) + ... + c(n-1) (OpenSim's order: highest
 *                 power first)
 *   simmspline    SIMM's cubic spline (see so_func_init)
 * and every kind carries a scale (OpenSim's MultiplierFunction around it;
 * 1 when there is none).  A function is plain data (no pointers): a model
 * that holds some is still copied with memcpy. */
#ifndef SWINGOPT_FUNCTION_H
#define SWINGOPT_FUNCTION_H

#include "swingopt/common.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define SO_FN_MAX 40 /* knots or coefficients */

typedef enum so_func_kind {
    SO_FN_CONSTANT = 0,
    SO_FN_LINEAR,
    SO_FN_PIECEWISE,
    SO_FN_POLYNOMIAL,
    SO_FN_SIMMSPLINE,
    SO_FN_NKINDS
} so_func_kind;

typedef struct so_func {
    int kind;           /* so_func_kind */
    int n;              /* knots (piecewise, simmspline) or coefficients */
    double scale;
    double x[SO_FN_MAX], y[SO_FN_MAX];    /* knots; coefficients in y */
    double b[SO_FN_MAX], c[SO_FN_MAX], d[SO_FN_MAX]; /* spline, derived */
} so_func;

/* Check the data (n in range, knots increasing) and compute the derived
 * coefficients.  `what` names the function in messages (file:line given
 * by the caller's file, line).  SO_EINPUT on bad data. */
int so_func_init(so_func *f, const char *file, int line, const char *what, so_error *err);
/* Value and first two derivatives at x (any of d1, d2 may be NULL). */
double so_func_eval(const so_func *f, double x, double *d1, double *d2);
/* Kind names as written in .sd annotations: "constant", "linear",
 * "piecewise", "polynomial", "simmspline". */
const char *so_func_kind_name(int kind);
int so_func_kind_from_name(const char *name);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
