/* Cubic splines: interpolating (not-a-knot) and smoothing (Reinsch).
 *
 * A spline is stored as knot values y_i and second derivatives M_i; on
 * [t_i, t_i+1] with h = t_i+1 - t_i, A = (t_i+1 - t)/h, B = 1 - A:
 *   s   = A y_i + B y_i+1 + ((A^3 - A) M_i + (B^3 - B) M_i+1) h^2 / 6
 *   s'  = (y_i+1 - y_i)/h - (3A^2 - 1) h M_i / 6 + (3B^2 - 1) h M_i+1 / 6
 *   s'' = A M_i + B M_i+1. */
#include "motion_internal.h"
#include "swingopt/prepare.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void so_spline_free(so_spline *s)
{
    if (!s) return;
    free(s->t);
    free(s->y);
    free(s->m);
    s->t = s->y = s->m = NULL;
    s->n = 0;
}

static int spline_alloc(so_spline *s, int n, const double *t, so_error *err)
{
    memset(s, 0, sizeof *s);
    if (n < 4) return so_error_set(err, SO_EINPUT, "spline: %d points, at least 4 needed", n);
    for (int i = 0; i < n; i++)
        if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
            return so_error_set(err, SO_EINPUT, "spline: abscissae not strictly increasing "
                                "at point %d", i + 1);
    s->t = malloc((size_t)n * sizeof *s->t);
    s->y = malloc((size_t)n * sizeof *s->y);
    s->m = calloc((size_t)n, sizeof *s->m);
    if (!s->t || !s->y || !s->m) {
        so_spline_free(s);
        return so_error_set(err, SO_ENUMERIC, "spline: out of memory");
    }
    s->n = n;
    memcpy(s->t, t, (size_t)n * sizeof *t);
    return SO_OK;
}

int so_spline_interp(so_spline *s, int n, const double *t, const double *y, so_error *err)
{
    int rc = spline_alloc(s, n, t, err);
    if (rc) return rc;
    memcpy(s->y, y, (size_t)n * sizeof *y);
    /* Tridiagonal system for M_1..M_n-2 after eliminating M_0 and M_n-1
     * with the not-a-knot conditions (s''' continuous at t_1 and t_n-2):
     *   M_0 = ((h0 + h1) M_1 - h0 M_2) / h1, and symmetrically at the end.
     * The reduced system stays diagonally dominant, so no pivoting. */
    int k = n - 2;
    double *a = malloc((size_t)k * sizeof *a), *b = malloc((size_t)k * sizeof *b);
    double *c = malloc((size_t)k * sizeof *c), *r = malloc((size_t)k * sizeof *r);
    if (!a || !b || !c || !r) {
        free(a); free(b); free(c); free(r);
        so_spline_free(s);
        return so_error_set(err, SO_ENUMERIC, "spline: out of memory");
    }
    for (int i = 1; i <= n - 2; i++) {
        double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        a[i - 1] = h0;
        b[i - 1] = 2.0 * (h0 + h1);
        c[i - 1] = h1;
        r[i - 1] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
    }
    double h0 = t[1] - t[0], h1 = t[2] - t[1];
    b[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
    c[0] = (h1 * h1 - h0 * h0) / h1;
    a[0] = 0.0;
    double ha = t[n - 2] - t[n - 3], hb = t[n - 1] - t[n - 2];
    a[k - 1] = (ha * ha - hb * hb) / ha;
    b[k - 1] = (ha + hb) * (2.0 * ha + hb) / ha;
    c[k - 1] = 0.0;
    /* Thomas algorithm */
    for (int i = 1; i < k; i++) {
        double w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1];
        r[i] -= w * r[i - 1];
    }
    s->m[k] = r[k - 1] / b[k - 1];
    for (int i = k - 2; i >= 0; i--) s->m[i + 1] = (r[i] - c[i] * s->m[i + 2]) / b[i];
    s->m[0] = ((h0 + h1) * s->m[1] - h0 * s->m[2]) / h1;
    s->m[n - 1] = ((ha + hb) * s->m[n - 2] - hb * s->m[n - 3]) / ha;
    free(a); free(b); free(c); free(r);
    for (int i = 0; i < n; i++)
        if (!isfinite(s->m[i])) {
            so_spline_free(s);
            return so_error_set(err, SO_ENUMERIC, "spline: non-finite result");
        }
    return SO_OK;
}

/* Reinsch's algorithm with unit weights.  With Q the n x (n-2) second
 * difference matrix and R the (n-2) x (n-2) tridiagonal matrix of the
 * natural spline, the interior second derivatives gamma solve
 *   (R + lambda Q^T Q) gamma = Q^T y,
 * and the smoothed values are g = y - lambda Q gamma.  R + lambda Q^T Q is
 * symmetric positive definite and pentadiagonal: banded LDL^T. */
int so_spline_smooth(so_spline *s, int n, const double *t, const double *y, double lambda,
                     so_error *err)
{
    if (!(lambda >= 0.0) || !isfinite(lambda))
        return so_error_set(err, SO_EINPUT, "smoothing spline: lambda %g must be >= 0", lambda);
    int rc = spline_alloc(s, n, t, err);
    if (rc) return rc;
    int k = n - 2;
    double *h = malloc((size_t)(n - 1) * sizeof *h);
    double *d = calloc((size_t)k, sizeof *d), *e = calloc((size_t)k, sizeof *e);
    double *f = calloc((size_t)k, sizeof *f), *z = calloc((size_t)k, sizeof *z);
    if (!h || !d || !e || !f || !z) {
        free(h); free(d); free(e); free(f); free(z);
        so_spline_free(s);
        return so_error_set(err, SO_ENUMERIC, "spline: out of memory");
    }
    for (int i = 0; i < n - 1; i++) h[i] = t[i + 1] - t[i];
    /* row j of the interior system corresponds to knot j + 1 */
    for (int j = 0; j < k; j++) {
        double hl = h[j], hr = h[j + 1];          /* h_{i-1}, h_i for knot i = j+1 */
        double il = 1.0 / hl, ir = 1.0 / hr;
        d[j] = (hl + hr) / 3.0 + lambda * (il * il + (il + ir) * (il + ir) + ir * ir);
        if (j + 1 < k) {
            double irr = 1.0 / h[j + 2];
            e[j] = hr / 6.0 + lambda * (-(il + ir) * ir - ir * (ir + irr));
        }
        if (j + 2 < k) f[j] = lambda * ir * (1.0 / h[j + 2]);
        z[j] = (y[j + 2] - y[j + 1]) * ir - (y[j + 1] - y[j]) * il;
    }
    /* LDL^T in place: d <- D, e <- L(j+1, j), f <- L(j+2, j) */
    for (int j = 0; j < k; j++) {
        if (j >= 1) d[j] -= e[j - 1] * e[j - 1] * d[j - 1];
        if (j >= 2) d[j] -= f[j - 2] * f[j - 2] * d[j - 2];
        if (!(d[j] > 0.0)) {
            free(h); free(d); free(e); free(f); free(z);
            so_spline_free(s);
            return so_error_set(err, SO_ENUMERIC, "smoothing spline: matrix not positive definite");
        }
        if (j + 1 < k) {
            double a = e[j];
            if (j >= 1) a -= f[j - 1] * e[j - 1] * d[j - 1];
            e[j] = a / d[j];
        }
        if (j + 2 < k) f[j] /= d[j];
    }
    for (int j = 1; j < k; j++) {
        z[j] -= e[j - 1] * z[j - 1];
        if (j >= 2) z[j] -= f[j - 2] * z[j - 2];
    }
    for (int j = 0; j < k; j++) z[j] /= d[j];
    for (int j = k - 1; j >= 0; j--) {
        if (j + 1 < k) z[j] -= e[j] * z[j + 1];
        if (j + 2 < k) z[j] -= f[j] * z[j + 2];
    }
    /* gamma = z at knots 1..n-2; natural ends */
    s->m[0] = s->m[n - 1] = 0.0;
    for (int j = 0; j < k; j++) s->m[j + 1] = z[j];
    /* g = y - lambda Q gamma: (Q gamma)_i = sum over the columns touching row i */
    for (int i = 0; i < n; i++) {
        double qg = 0.0;
        if (i >= 1 && i <= n - 2) qg += (-1.0 / h[i - 1] - 1.0 / h[i]) * s->m[i];
        if (i + 1 <= n - 2) qg += (1.0 / h[i]) * s->m[i + 1];
        if (i - 1 >= 1) qg += (1.0 / h[i - 1]) * s->m[i - 1];
        s->y[i] = y[i] - lambda * qg;
    }
    free(h); free(d); free(e); free(f); free(z);
    for (int i = 0; i < n; i++)
        if (!isfinite(s->y[i]) || !isfinite(s->m[i])) {
            so_spline_free(s);
            return so_error_set(err, SO_ENUMERIC, "smoothing spline: non-finite result");
        }
    return SO_OK;
}

/* In the continuum limit (uniform h, long record) sum_i f(t_i)^2 ~
 * (1/h) int f^2 dt, and the minimiser's Fourier transform is
 * S = Y / (1 + lambda h w^4): a zero-phase filter with |H| = 1/2 at
 * w1 = (lambda h)^(-1/4).  Matching the squared per-pass response of the
 * forward-backward Butterworth, 1/(1 + (f/fc1)^4) with fc1 = fc/0.802, gives
 * lambda = 1 / (h (2 pi fc1)^4). */
double so_spline_lambda_for_cutoff(double h, double fc)
{
    double w1 = 2.0 * M_PI * fc / SO_BUTTER_PASS2_CORRECTION;
    return 1.0 / (h * w1 * w1 * w1 * w1);
}

int so__knot_interval(const double *knots, int n, double t)
{
    int lo = 0, hi = n - 1;
    if (t <= knots[0]) hi = 1;
    else if (t >= knots[n - 1]) lo = n - 2;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (knots[mid] <= t) lo = mid; else hi = mid;
    }
    return lo < n - 1 ? lo : n - 2;
}

void so_spline_eval(const so_spline *s, double t, double *y, double *dy, double *d2y)
{
    int i = so__knot_interval(s->t, s->n, t);
    double h = s->t[i + 1] - s->t[i];
    double A = (s->t[i + 1] - t) / h, B = (t - s->t[i]) / h;
    double mi = s->m[i], mj = s->m[i + 1], yi = s->y[i], yj = s->y[i + 1];
    if (y) *y = A * yi + B * yj + ((A * A * A - A) * mi + (B * B * B - B) * mj) * h * h / 6.0;
    if (dy) *dy = (yj - yi) / h - (3.0 * A * A - 1.0) * h * mi / 6.0 + (3.0 * B * B - 1.0) * h * mj / 6.0;
    if (d2y) *d2y = A * mi + B * mj;
}
