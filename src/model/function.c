/* Scalar functions of one coordinate (swingopt/function.h): checking the
 * data, SIMM's spline coefficients, and real-valued evaluation (the
 * template in dynamics/function_t.h, shared with the complex-step path). */
#include "swingopt/function.h"

#include <math.h>
#include <string.h>

#define SO_T double
#define SO_RE(x) (x)
#include "dynamics/function_t.h"
#undef SO_T
#undef SO_RE

static const char *const kind_names[SO_FN_NKINDS] = {
    "constant", "linear", "piecewise", "polynomial", "simmspline"};

const char *so_func_kind_name(int kind)
{ return kind >= 0 && kind < SO_FN_NKINDS ? kind_names[kind] : "?"; }

int so_func_kind_from_name(const char *name)
{
    for (int k = 0; k < SO_FN_NKINDS; k++)
        if (!strcmp(name, kind_names[k])) return k;
    return -1;
}

/* SIMM's cubic spline through the knots (the algorithm of opensim-core
 * OpenSim/Common/SimmSpline.cpp, calcCoefficients, re-implemented here from
 * its description): the spline has continuous first and second
 * derivatives; at each end its third derivative equals that of the cubic
 * through the four end knots (the divided-difference end conditions of
 * Forsythe, Malcolm and Moler 1977, "Computer Methods for Mathematical
 * Computations", routine SPLINE); three knots use zero end curvature
 * terms, two knots a straight line.  The tridiagonal system for the
 * curvatures sigma_i (c_i = 3 sigma_i) is solved by elimination without
 * pivoting.  Knot spacings below 1e-7 (SimmMacros.h TINY_NUMBER) are
 * raised to it, as SIMM does. */
static void simm_coefficients(so_func *f)
{
    const double tiny = 1e-7;
    int n = f->n;
    double *x = f->x, *y = f->y, *b = f->b, *c = f->c, *d = f->d;
    if (n == 2) {
        double h = fmax(tiny, x[1] - x[0]);
        b[0] = b[1] = (y[1] - y[0]) / h;
        c[0] = c[1] = d[0] = d[1] = 0.0;
        return;
    }
    int last = n - 1;
    /* h_i in d, diagonal in b, right-hand side in c */
    double h[SO_FN_MAX], slope[SO_FN_MAX];
    for (int i = 0; i < last; i++) {
        h[i] = fmax(tiny, x[i + 1] - x[i]);
        slope[i] = (y[i + 1] - y[i]) / h[i];
    }
    double diag[SO_FN_MAX], rhs[SO_FN_MAX];
    for (int i = 1; i < last; i++) {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = slope[i] - slope[i - 1];
    }
    diag[0] = -h[0];
    diag[last] = -h[last - 1];
    rhs[0] = rhs[last] = 0.0;
    if (n > 3) {
        /* second divided differences over three knots, then the third
         * divided differences at both ends */
        double dd_a = rhs[1] / fmax(tiny, x[2] - x[0]);
        double dd_b = rhs[2] / fmax(tiny, x[3] - x[1]);
        double dd_y = rhs[n - 3] / fmax(tiny, x[n - 2] - x[n - 4]);
        double dd_z = rhs[n - 2] / fmax(tiny, x[n - 1] - x[n - 3]);
        rhs[0] = (dd_b - dd_a) * h[0] * h[0] / fmax(tiny, x[3] - x[0]);
        rhs[last] = -(dd_z - dd_y) * h[last - 1] * h[last - 1] / fmax(tiny, x[last] - x[n - 4]);
    }
    /* elimination (the off-diagonal of row i and column i+1 is h_i) */
    for (int i = 1; i < n; i++) {
        double t = h[i - 1] / diag[i - 1];
        diag[i] -= t * h[i - 1];
        rhs[i] -= t * rhs[i - 1];
    }
    double sigma[SO_FN_MAX];
    sigma[last] = rhs[last] / diag[last];
    for (int i = last - 1; i >= 0; i--) sigma[i] = (rhs[i] - h[i] * sigma[i + 1]) / diag[i];
    for (int i = 0; i < last; i++) {
        b[i] = slope[i] - h[i] * (sigma[i + 1] + 2.0 * sigma[i]);
        d[i] = (sigma[i + 1] - sigma[i]) / h[i];
        c[i] = 3.0 * sigma[i];
    }
    b[last] = slope[last - 1] + h[last - 1] * (sigma[last - 1] + 2.0 * sigma[last]);
    c[last] = 3.0 * sigma[last];
    d[last] = d[last - 1];
}

int so_func_init(so_func *f, const char *file, int line, const char *what, so_error *err)
{
    static const int min_n[SO_FN_NKINDS] = {1, 2, 1, 1, 2};
    if (f->kind < 0 || f->kind >= SO_FN_NKINDS)
        return so_error_at(err, SO_EINPUT, file, line, "%s: unknown function kind", what);
    if (f->kind == SO_FN_CONSTANT) f->n = 1;
    if (f->kind == SO_FN_LINEAR) f->n = 2;
    if (f->n < min_n[f->kind] || f->n > SO_FN_MAX)
        return so_error_at(err, SO_EINPUT, file, line, "%s: a %s function needs %d to %d %s, "
                           "found %d", what, kind_names[f->kind], min_n[f->kind], SO_FN_MAX,
                           f->kind == SO_FN_PIECEWISE || f->kind == SO_FN_SIMMSPLINE
                               ? "knots" : "coefficients", f->n);
    if (!isfinite(f->scale))
        return so_error_at(err, SO_EINPUT, file, line, "%s: scale is not a finite number", what);
    for (int i = 0; i < f->n; i++) {
        if (!isfinite(f->y[i]) ||
            ((f->kind == SO_FN_PIECEWISE || f->kind == SO_FN_SIMMSPLINE) && !isfinite(f->x[i])))
            return so_error_at(err, SO_EINPUT, file, line, "%s: value %d is not a finite number",
                               what, i + 1);
    }
    if (f->kind == SO_FN_PIECEWISE || f->kind == SO_FN_SIMMSPLINE) {
        for (int i = 1; i < f->n; i++)
            if (!(f->x[i] > f->x[i - 1]))
                return so_error_at(err, SO_EINPUT, file, line, "%s: the knots must increase "
                                   "(x%d = %g after x%d = %g)", what, i + 1, f->x[i], i, f->x[i - 1]);
    }
    memset(f->b, 0, sizeof f->b);
    memset(f->c, 0, sizeof f->c);
    memset(f->d, 0, sizeof f->d);
    if (f->kind == SO_FN_SIMMSPLINE) simm_coefficients(f);
    if (f->kind == SO_FN_PIECEWISE && f->n > 1) {
        /* OpenSim's PiecewiseLinearFunction: segment slopes; the last
         * segment's slope also beyond the last knot */
        for (int i = 0; i + 1 < f->n; i++) f->b[i] = (f->y[i + 1] - f->y[i]) / (f->x[i + 1] - f->x[i]);
        f->b[f->n - 1] = f->b[f->n - 2];
    }
    return SO_OK;
}

double so_func_eval(const so_func *f, double x, double *d1, double *d2)
{
    double v;
    fn_eval_t(f, x, &v, d1, d2);
    return v;
}
