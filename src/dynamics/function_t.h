/* Evaluation of an so_func (swingopt/function.h) for scalar type SO_T, with
 * SO_RE(x) its real part: double for the dynamics and the model code, double
 * complex for complex-step derivatives.  The interval of a spline or
 * piecewise function is chosen from the real part; within it the function
 * is a polynomial in x, so the complex step differentiates it exactly.
 *
 * SIMM's spline (opensim-core OpenSim/Common/SimmSpline.cpp, calcValue and
 * calcDerivative, read, not copied): outside [x0, xn-1] the function goes on
 * as the straight line of the end value and end slope b (second derivative
 * 0); within 2e-13 of an end knot (SimmMacros.h ROUNDOFF_ERROR) the end
 * value, slope b and curvature 2c; elsewhere, on the interval k with
 * x_k <= x <= x_k+1 found by bisection, y_k + h (b_k + h (c_k + h d_k)),
 * h = x - x_k. */
#define SO_FN_ROUNDOFF 2e-13

static inline int fn_interval(const so_func *f, double x)
{
    int n = f->n;
    if (n < 3) return 0;
    /* bisection as SIMM does it: the first k found with x_k <= x <= x_k+1 */
    int i = 0, j = n, k;
    for (;;) {
        k = (i + j) / 2;
        if (x < f->x[k]) j = k;
        else if (x > f->x[k + 1]) i = k;
        else break;
    }
    return k;
}

static inline void fn_eval_t(const so_func *f, SO_T x, SO_T *v, SO_T *d1, SO_T *d2)
{
    SO_T val = 0.0, g = 0.0, h2 = 0.0;
    double xr = SO_RE(x);
    int n = f->n;
    switch (f->kind) {
    case SO_FN_CONSTANT:
        val = f->y[0];
        break;
    case SO_FN_LINEAR:
        val = f->y[0] * x + f->y[1];
        g = f->y[0];
        break;
    case SO_FN_POLYNOMIAL:
        /* Horner with the first two derivatives carried along */
        for (int k = 0; k < n; k++) {
            h2 = h2 * x + 2.0 * g;
            g = g * x + val;
            val = val * x + f->y[k];
        }
        break;
    case SO_FN_PIECEWISE:
        if (n == 1) { val = f->y[0]; break; }
        if (xr < f->x[0]) { val = f->y[0] + (x - f->x[0]) * f->b[0]; g = f->b[0]; }
        else if (xr > f->x[n - 1]) { val = f->y[n - 1] + (x - f->x[n - 1]) * f->b[n - 1]; g = f->b[n - 1]; }
        else {
            int k = fn_interval(f, xr);
            if (k > n - 2) k = n - 2;
            val = f->y[k] + (x - f->x[k]) * f->b[k];
            g = f->b[k];
        }
        break;
    case SO_FN_SIMMSPLINE:
        if (xr < f->x[0]) {
            val = f->y[0] + (x - f->x[0]) * f->b[0];
            g = f->b[0];
        } else if (xr > f->x[n - 1]) {
            val = f->y[n - 1] + (x - f->x[n - 1]) * f->b[n - 1];
            g = f->b[n - 1];
        } else if (fabs(xr - f->x[0]) <= SO_FN_ROUNDOFF) {
            /* SIMM's knot value; (x - xr) is 0 for a real x and carries a
             * complex step's derivative */
            val = f->y[0] + (x - xr) * f->b[0]; g = f->b[0]; h2 = 2.0 * f->c[0];
        } else if (fabs(xr - f->x[n - 1]) <= SO_FN_ROUNDOFF) {
            val = f->y[n - 1] + (x - xr) * f->b[n - 1]; g = f->b[n - 1]; h2 = 2.0 * f->c[n - 1];
        } else {
            int k = n < 3 ? 0 : fn_interval(f, xr);
            SO_T h = x - f->x[k];
            val = f->y[k] + h * (f->b[k] + h * (f->c[k] + h * f->d[k]));
            g = f->b[k] + h * (2.0 * f->c[k] + 3.0 * h * f->d[k]);
            h2 = 2.0 * f->c[k] + 6.0 * h * f->d[k];
        }
        break;
    default:
        break;
    }
    if (v) *v = f->scale * val;
    if (d1) *d1 = f->scale * g;
    if (d2) *d2 = f->scale * h2;
}
