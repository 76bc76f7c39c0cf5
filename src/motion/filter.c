/* Zero-lag Butterworth low-pass (Winter's standard for gait kinematics).
 *
 * One pass is the bilinear transform of H(s) = 1/(s^2 + sqrt2 s + 1) with
 * the cutoff prewarped, K = tan(pi fc1 / fs):
 *   b0 = K^2 / (1 + sqrt2 K + K^2), b1 = 2 b0, b2 = b0,
 *   a1 = 2 (K^2 - 1) / (1 + sqrt2 K + K^2),
 *   a2 = (1 - sqrt2 K + K^2) / (1 + sqrt2 K + K^2),
 * so |H(f)|^2 = 1 / (1 + (tan(pi f/fs) / K)^4) exactly.  Running it forward
 * then backward squares the amplitude response and cancels the phase. */
#include "motion_internal.h"
#include "swingopt/prepare.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void biquad(const double *x, double *y, int n, const double b[3], const double a[3])
{
    /* start in the steady state of a constant input x[0] (DC gain 1) */
    double x1 = x[0], x2 = x[0], y1 = x[0], y2 = x[0];
    for (int i = 0; i < n; i++) {
        double xi = x[i];
        double yi = b[0] * xi + b[1] * x1 + b[2] * x2 - a[1] * y1 - a[2] * y2;
        x2 = x1; x1 = xi;
        y2 = y1; y1 = yi;
        y[i] = yi;
    }
}

/* ---- end padding ------------------------------------------------------
 *
 * A recursive filter run over a finite record needs values beyond its ends.
 * Odd reflection, 2 x0 - x_k, keeps value and slope continuous but makes the
 * padded signal odd about the end sample, so every even derivative of the
 * smoothed signal is zero there: the acceleration at the first and last
 * sample is forced to 0 whatever the data do (on a swing cut at the ends of
 * the record the heel-strike torques come out wrong).
 *
 * Trend padding (SO_PAD_TREND) reflects about the end point AND the
 * data's trend there.  A cubic p(d) = c0 + c1 d + c2 d^2 + c3 d^3 (d the
 * distance inward from the end) is fitted by least squares to the `win`
 * samples nearest the end, and the record is continued outward by
 *   x(-d) = x(d) - 2 c1 d - 2 c3 d^3 exp(-(d/L)^2):
 * the data reflected evenly, less the odd part of the local cubic.  For a
 * cubic signal this is its exact continuation (p(-d) = p(d) - 2 c1 d -
 * 2 c3 d^3), so value, slope, acceleration AND jerk stay continuous at the
 * end and the smoothed acceleration there is the data's own.  Why not
 * extrapolate p itself, or p plus the residual reflected oddly: their
 * padding grows like d^2..d^3 beyond the fitted window and, run through
 * the filter, its curvature leaks into the end (measured: 30 % error on
 * the test of tests/motion/test_prepare.c).  Here only the jerk term is
 * extrapolated and it is tapered over L = 2 (win - 1) samples (about
 * fs/fc), beyond which the padding is the data mirrored about the end's
 * tangent line, bounded by the data.  The window is about half a period of
 * the cutoff, ceil(fs/(2 fc)) + 1 samples (6 at 60 Hz and 6 Hz): short
 * enough for a cubic to follow the signal's band, long enough to
 * average noise (the slope from 6 samples).  On the test's swing-only
 * trial (1 Hz + 2 Hz, cut where the acceleration is large) the end
 * acceleration comes out within 5 % of the peak for the Butterworth, 16 %
 * for OpenSim's wider 3rd-order filter; odd reflection misses by 56-65 %. */
#define PAD_DEGREE 3

/* Least-squares polynomial of degree PAD_DEGREE through (u_k, x_k), k < w,
 * u scaled to [0, 1]: sum c[j] u^j.  Normal equations by Gaussian
 * elimination with partial pivoting (4 x 4, u on [0, 1]). */
static void fit_trend(const double *u, const double *x, int w, double c[PAD_DEGREE + 1])
{
    enum { D = PAD_DEGREE + 1 };
    double A[D][D + 1];
    memset(A, 0, sizeof A);
    for (int k = 0; k < w; k++) {
        double pw[2 * D];
        pw[0] = 1.0;
        for (int j = 1; j < 2 * D; j++) pw[j] = pw[j - 1] * u[k];
        for (int i = 0; i < D; i++) {
            for (int j = 0; j < D; j++) A[i][j] += pw[i + j];
            A[i][D] += pw[i] * x[k];
        }
    }
    for (int i = 0; i < D; i++) {
        int p = i;
        for (int r = i + 1; r < D; r++)
            if (fabs(A[r][i]) > fabs(A[p][i])) p = r;
        for (int j = 0; j <= D; j++) { double t = A[i][j]; A[i][j] = A[p][j]; A[p][j] = t; }
        for (int r = i + 1; r < D; r++) {
            double f = A[r][i] / A[i][i];
            for (int j = i; j <= D; j++) A[r][j] -= f * A[i][j];
        }
    }
    for (int i = D - 1; i >= 0; i--) {
        double v = A[i][D];
        for (int j = i + 1; j < D; j++) v -= A[i][j] * c[j];
        c[i] = v / A[i][i];
    }
}

/* One end: x read inward from the end sample e with stride s (+1 at the
 * start, -1 at the finish); writes xout[k-1] (and tout[k-1]) for the k-th
 * padded sample beyond the end, k = 1..pad. */
static void pad_one_end(const double *t, const double *x, int n, int e, int s, int pad, int win,
                        so_pad_mode mode, double *tout, double *xout)
{
    double u[512], xv[512], c[PAD_DEGREE + 1] = {0};
    int w = win < n ? win : n;
    if (w > 512) w = 512;
    double span = t ? fabs(t[e + s * (w - 1)] - t[e]) : (double)(w - 1);
    int fitted = mode == SO_PAD_TREND && w > PAD_DEGREE + 1;
    if (fitted) {
        for (int k = 0; k < w; k++) {
            u[k] = (t ? fabs(t[e + s * k] - t[e]) : (double)k) / span;
            xv[k] = x[e + s * k];
        }
        fit_trend(u, xv, w, c);
    }
    /* the cubic's odd coefficients per abscissa unit (inward) */
    double v = c[1] / span, c3 = c[3] / (span * span * span), L = 2.0 * span;
    for (int k = 1; k <= pad; k++) {
        int i = e + s * k;
        double dk = t ? fabs(t[i] - t[e]) : (double)k;
        if (tout) tout[k - 1] = 2.0 * t[e] - t[i];
        if (fitted)
            /* even reflection less the odd part of the cubic (header) */
            xout[k - 1] = x[i] - 2.0 * v * dk - 2.0 * c3 * dk * dk * dk * exp(-(dk / L) * (dk / L));
        else
            xout[k - 1] = 2.0 * x[e] - x[i];
    }
}

int so_pad_ends(const double *t, const double *x, int n, int pad, int win, so_pad_mode mode,
                double *tp, double *xp)
{
    if (n < 2 || pad < 0 || pad > n - 1) return -1;
    double *tl = tp, *tr = tp ? tp + pad + n : NULL;
    double *xl = malloc((size_t)(pad ? pad : 1) * sizeof *xl);
    double *tl2 = tp ? malloc((size_t)(pad ? pad : 1) * sizeof *tl2) : NULL;
    if (!xl || (tp && !tl2)) { free(xl); free(tl2); return -1; }
    pad_one_end(t, x, n, 0, +1, pad, win, mode, tl2, xl);
    for (int k = 1; k <= pad; k++) {
        xp[pad - k] = xl[k - 1];
        if (tl) tl[pad - k] = tl2[k - 1];
    }
    free(xl);
    free(tl2);
    for (int i = 0; i < n; i++) {
        xp[pad + i] = x[i];
        if (tp) tp[pad + i] = t[i];
    }
    pad_one_end(t, x, n, n - 1, -1, pad, win, mode, tr, xp + pad + n);
    return 0;
}

int so_pad_window(double fs, double fc)
{
    int w = (int)ceil(0.5 * fs / fc) + 1;
    return w < PAD_DEGREE + 3 ? PAD_DEGREE + 3 : w;
}

/* The time beyond which the forward-backward impulse response of the
 * low-pass (pass = one pass's impulse response, computed here) stays below
 * 1 % of its peak: the autocorrelation of one pass's response. */
static double margin_of(const double *b, const double *a, int order, double fs, double fc)
{
    /* one pass decays as exp(-zeta wn t), zeta wn >= 0.5 * 2 pi fc for both
     * filters here: 20 fs/fc samples take it below 1e-27 */
    int L = (int)ceil(20.0 * fs / fc) + 64, span = (int)ceil(fs / fc) + 4;
    double *h = malloc((size_t)L * sizeof *h);
    if (!h) return 0.0;
    double xs[4] = {0}, ys[4] = {0};
    for (int i = 0; i < L; i++) {
        double xi = i == 0 ? 1.0 : 0.0, yi = b[0] * xi;
        for (int j = 1; j <= order; j++) yi += b[j] * xs[j - 1] - a[j] * ys[j - 1];
        for (int j = order - 1; j > 0; j--) { xs[j] = xs[j - 1]; ys[j] = ys[j - 1]; }
        xs[0] = xi; ys[0] = yi;
        h[i] = yi;
    }
    double g0 = 0.0;
    for (int j = 0; j < L; j++) g0 += h[j] * h[j];
    int last = 0;
    for (int k = 1; k < L && k <= last + span; k++) {
        double g = 0.0;
        for (int j = 0; j + k < L; j++) g += h[j] * h[j + k];
        if (fabs(g) > 0.01 * g0) last = k;
    }
    free(h);
    return last / fs;
}

static void butter2_coefficients(double fs, double fc, double b[3], double a[3])
{
    double K = tan(M_PI * fc / fs) / SO_BUTTER_PASS2_CORRECTION;
    double norm = 1.0 / (1.0 + M_SQRT2 * K + K * K);
    b[0] = K * K * norm; b[1] = 2.0 * K * K * norm; b[2] = K * K * norm;
    a[0] = 1.0; a[1] = 2.0 * (K * K - 1.0) * norm; a[2] = (1.0 - M_SQRT2 * K + K * K) * norm;
}

static void iir3_coefficients(double wa, double b[4], double a[4]);

double so_smoother_margin(so_smoother sm, double fs, double fc)
{
    if (!(fs > 0.0) || !(fc > 0.0) || !(fc < 0.5 * fs)) return 0.0;
    if (sm == SO_SMOOTH_OPENSIM) {
        double b[4], a[4];
        iir3_coefficients(tan(M_PI * fc / fs), b, a);
        return margin_of(b, a, 3, fs, fc);
    }
    double b[3], a[3];
    butter2_coefficients(fs, fc, b, a);
    return margin_of(b, a, 2, fs, fc);
}

int so_filtfilt_lowpass(const double *x, int n, double fs, double fc, double *y, so_error *err)
{
    return so_filtfilt_lowpass_padded(x, n, fs, fc, SO_PAD_TREND, y, err);
}

int so_filtfilt_lowpass_padded(const double *x, int n, double fs, double fc, so_pad_mode mode,
                               double *y, so_error *err)
{
    if (!(fs > 0.0) || !isfinite(fs))
        return so_error_set(err, SO_EINPUT, "low-pass: sample rate %g Hz must be positive", fs);
    if (!(fc > 0.0) || !(fc < 0.5 * fs))
        return so_error_set(err, SO_EINPUT, "low-pass: cutoff %g Hz must lie between 0 and "
                            "the Nyquist frequency %g Hz", fc, 0.5 * fs);
    if (n < 4) return so_error_set(err, SO_EINPUT, "low-pass: %d samples, at least 4 needed", n);

    double b[3], a[3];
    butter2_coefficients(fs, fc, b, a);

    /* The impulse response decays with time constant ~1/(0.7 * 2 pi fc1),
     * about a sixth of fs/fc samples: padding by 3 fs/fc covers ~18 time
     * constants, so the recursion's start-up has died out before the data
     * begin.  The padding itself (above) decides what the ends look like. */
    int pad = (int)ceil(3.0 * fs / fc);
    if (pad < 6) pad = 6;
    if (pad > n - 1) pad = n - 1;
    int m = n + 2 * pad;
    double *ext = malloc((size_t)m * sizeof *ext), *tmp = malloc((size_t)m * sizeof *tmp);
    if (!ext || !tmp || so_pad_ends(NULL, x, n, pad, so_pad_window(fs, fc), mode, NULL, ext)) {
        free(ext); free(tmp);
        return so_error_set(err, SO_ENUMERIC, "low-pass: out of memory");
    }
    biquad(ext, tmp, m, b, a);
    /* backward pass: reverse, filter, reverse */
    for (int i = 0; i < m / 2; i++) {
        double t = tmp[i]; tmp[i] = tmp[m - 1 - i]; tmp[m - 1 - i] = t;
    }
    biquad(tmp, ext, m, b, a);
    for (int i = 0; i < n; i++) y[i] = ext[m - 1 - (pad + i)];
    free(ext);
    free(tmp);
    for (int i = 0; i < n; i++)
        if (!isfinite(y[i])) return so_error_set(err, SO_ENUMERIC, "low-pass: non-finite output");
    return SO_OK;
}

/* ---- OpenSim 4's coordinate processing --------------------------------
 *
 * What OpenSim 4's Inverse Dynamics tool does to the coordinates before it
 * differentiates them (opensim-core, OpenSim/Tools/InverseDynamicsTool.cpp,
 * run(): Storage::pad(size/2), Storage::lowpassIIR(cutoff), then
 * GCVSplineSet(5, ...) with the default error variance 0; the pieces are in
 * OpenSim/Common/Storage.cpp, Signal.cpp, GCVSplineSet.cpp, GCVSpline.cpp).
 * Written here from that description, not translated:
 *   1. pad n/2 samples (integer division) at each end by odd reflection,
 *      2 x0 - x_k, of values and of times alike;
 *   2. when the smallest sample interval is below the mean one by more than
 *      the double epsilon (as printed times always are), resample the padded
 *      record at the smallest interval, from its first time while t <= its
 *      last, with the interpolating quintic spline below;
 *   3. third-order Butterworth (bilinear, prewarped to the cutoff) run
 *      forward then backward, each pass started from the first three raw
 *      samples: per pass -3 dB at the cutoff, so -6 dB after both;
 *   4. an interpolating natural quintic spline through the filtered padded
 *      record (GCVSPL with error variance 0 interpolates), differentiated
 *      analytically. */


/* 3rd-order Butterworth prototype 1/((s + 1)(s^2 + s + 1)) through the
 * bilinear transform s = (1/wa)(1 - z^-1)/(1 + z^-1), wa = tan(pi fc T):
 * numerator wa^3 (1 + z^-1)^3, denominator the product of
 * (wa + 1) + (wa - 1) z^-1 and (wa^2 + wa + 1) + 2 (wa^2 - 1) z^-1 +
 * (wa^2 - wa + 1) z^-2, normalised to a leading 1. */
static void iir3_coefficients(double wa, double b[4], double a[4])
{
    double p[2] = {wa + 1.0, wa - 1.0};
    double q[3] = {wa * wa + wa + 1.0, 2.0 * (wa * wa - 1.0), wa * wa - wa + 1.0};
    double d[4] = {p[0] * q[0], p[0] * q[1] + p[1] * q[0], p[0] * q[2] + p[1] * q[1],
                   p[1] * q[2]};
    double g = wa * wa * wa / d[0];
    b[0] = g; b[1] = 3.0 * g; b[2] = 3.0 * g; b[3] = g;
    for (int k = 0; k < 4; k++) a[k] = d[k] / d[0];
}

static void iir3_pass(const double *x, double *y, int n, const double b[4], const double a[4])
{
    for (int i = 0; i < n && i < 3; i++) y[i] = x[i];
    for (int i = 3; i < n; i++)
        y[i] = b[0] * x[i] + b[1] * x[i - 1] + b[2] * x[i - 2] + b[3] * x[i - 3]
             - a[1] * y[i - 1] - a[2] * y[i - 2] - a[3] * y[i - 3];
}

int so_lowpass_iir3(const double *x, int n, double fs, double fc, double *y, so_error *err)
{
    if (!(fs > 0.0) || !isfinite(fs))
        return so_error_set(err, SO_EINPUT, "low-pass: sample rate %g Hz must be positive", fs);
    if (!(fc > 0.0) || !(fc < 0.5 * fs))
        return so_error_set(err, SO_EINPUT, "low-pass: cutoff %g Hz must lie between 0 and "
                            "the Nyquist frequency %g Hz", fc, 0.5 * fs);
    if (n < 4) return so_error_set(err, SO_EINPUT, "low-pass: %d samples, at least 4 needed", n);
    double b[4], a[4];
    iir3_coefficients(tan(M_PI * fc / fs), b, a);
    double *f = malloc((size_t)n * sizeof *f), *r = malloc((size_t)n * sizeof *r);
    if (!f || !r) {
        free(f); free(r);
        return so_error_set(err, SO_ENUMERIC, "low-pass: out of memory");
    }
    iir3_pass(x, f, n, b, a);
    for (int i = 0; i < n; i++) r[i] = f[n - 1 - i];
    iir3_pass(r, f, n, b, a);
    for (int i = 0; i < n; i++) y[i] = f[n - 1 - i];
    free(f);
    free(r);
    for (int i = 0; i < n; i++)
        if (!isfinite(y[i])) return so_error_set(err, SO_ENUMERIC, "low-pass: non-finite output");
    return SO_OK;
}

/* ---- natural quintic interpolating spline ----
 *
 * s'' = g is a cubic spline (s is C4), held as knot values G_i and second
 * derivatives W_i = s''''(t_i).  On [t_i, t_i+1], h, A = (t_i+1 - t)/h,
 * B = 1 - A:
 *   s = A y_i + B y_i+1 + h^2 (G_i c(A) + G_i+1 c(B)) + h^4 (W_i q(A) + W_i+1 q(B)),
 *   c(A) = (A^3 - A)/6,  q(A) = (3A^5 - 10A^3 + 7A)/360  (q'' = c, q(0) = q(1) = 0),
 * so s interpolates and s'' = g.  Unknowns G, W (2n): s' and s''' continuous
 * at the n - 2 inner knots, and the natural end conditions of a spline of
 * degree 2m - 1 = 5 (derivatives m..2m-2, i.e. s''' and s'''', vanish at
 * both ends).  Unknowns interleaved (G_0, W_0, G_1, ...) make the system
 * banded, 3 below and 3 above the diagonal; it is solved by Gaussian
 * elimination with partial pivoting. */
#define Q5_KL 3
#define Q5_KU 3
#define Q5_BW (2 * Q5_KL + Q5_KU + 1)

static double *band(double *ab, int i, int j)
{
    return &ab[(size_t)i * Q5_BW + (size_t)(j - i + Q5_KL)];
}

static int band_solve(double *ab, double *rhs, int n)
{
    for (int k = 0; k < n; k++) {
        int last = k + Q5_KL < n - 1 ? k + Q5_KL : n - 1;
        int jmax = k + Q5_KU + Q5_KL < n - 1 ? k + Q5_KU + Q5_KL : n - 1;
        int p = k;
        for (int i = k + 1; i <= last; i++)
            if (fabs(*band(ab, i, k)) > fabs(*band(ab, p, k))) p = i;
        if (!(fabs(*band(ab, p, k)) > 0.0)) return -1;
        if (p != k) {
            for (int j = k; j <= jmax; j++) {
                double t = *band(ab, k, j); *band(ab, k, j) = *band(ab, p, j); *band(ab, p, j) = t;
            }
            double t = rhs[k]; rhs[k] = rhs[p]; rhs[p] = t;
        }
        double piv = *band(ab, k, k);
        for (int i = k + 1; i <= last; i++) {
            double f = *band(ab, i, k) / piv;
            if (f == 0.0) continue;
            for (int j = k; j <= jmax; j++) *band(ab, i, j) -= f * *band(ab, k, j);
            rhs[i] -= f * rhs[k];
        }
    }
    for (int k = n - 1; k >= 0; k--) {
        int jmax = k + Q5_KU + Q5_KL < n - 1 ? k + Q5_KU + Q5_KL : n - 1;
        double s = rhs[k];
        for (int j = k + 1; j <= jmax; j++) s -= *band(ab, k, j) * rhs[j];
        rhs[k] = s / *band(ab, k, k);
    }
    return 0;
}

void so_spline5_free(so_spline5 *s)
{
    if (!s) return;
    free(s->t);
    free(s->y);
    free(s->g);
    free(s->w);
    memset(s, 0, sizeof *s);
}

int so_spline5_interp(so_spline5 *s, int n, const double *t, const double *y, so_error *err)
{
    memset(s, 0, sizeof *s);
    if (n < 6)
        return so_error_set(err, SO_EINPUT, "quintic spline: %d points, at least 6 needed", n);
    for (int i = 0; i < n; i++)
        if (!isfinite(t[i]) || !isfinite(y[i]) || (i > 0 && !(t[i] > t[i - 1])))
            return so_error_set(err, SO_EINPUT, "quintic spline: abscissae not strictly "
                                "increasing or values not finite at point %d", i + 1);
    int N = 2 * n;
    double *ab = calloc((size_t)N * Q5_BW, sizeof *ab), *x = calloc((size_t)N, sizeof *x);
    s->t = malloc((size_t)n * sizeof *s->t);
    s->y = malloc((size_t)n * sizeof *s->y);
    s->g = malloc((size_t)n * sizeof *s->g);
    s->w = malloc((size_t)n * sizeof *s->w);
    if (!ab || !x || !s->t || !s->y || !s->g || !s->w) {
        free(ab); free(x); so_spline5_free(s);
        return so_error_set(err, SO_ENUMERIC, "quintic spline: out of memory");
    }
    s->n = n;
    memcpy(s->t, t, (size_t)n * sizeof *t);
    memcpy(s->y, y, (size_t)n * sizeof *y);
    /* scaled unknowns G hs^2 and W hs^4 (hs the mean interval) keep the
     * coefficients of one size */
    double hs = (t[n - 1] - t[0]) / (n - 1), sg = 1.0 / (hs * hs), sw = sg * sg;
#define G(i) (2 * (i))
#define W(i) (2 * (i) + 1)
    double h0 = t[1] - t[0], hn = t[n - 1] - t[n - 2];
    /* row 0: s'''(t_0) = 0; row 1: W_0 = 0 */
    *band(ab, 0, G(0)) = -sg / h0;
    *band(ab, 0, G(1)) = sg / h0;
    *band(ab, 0, W(0)) = -sw * h0 / 3.0;
    *band(ab, 0, W(1)) = -sw * h0 / 6.0;
    *band(ab, 1, W(0)) = 1.0;
    for (int i = 1; i < n - 1; i++) {
        double hl = t[i] - t[i - 1], hr = t[i + 1] - t[i];
        int r = 2 * i;
        /* s' continuous at t_i */
        *band(ab, r, G(i - 1)) = sg * hl / 6.0;
        *band(ab, r, G(i)) = sg * (hl + hr) / 3.0;
        *band(ab, r, G(i + 1)) = sg * hr / 6.0;
        *band(ab, r, W(i - 1)) = -sw * 7.0 * hl * hl * hl / 360.0;
        *band(ab, r, W(i)) = -sw * (hl * hl * hl + hr * hr * hr) / 45.0;
        *band(ab, r, W(i + 1)) = -sw * 7.0 * hr * hr * hr / 360.0;
        x[r] = (y[i + 1] - y[i]) / hr - (y[i] - y[i - 1]) / hl;
        /* s''' continuous at t_i */
        *band(ab, r + 1, G(i - 1)) = -sg / hl;
        *band(ab, r + 1, G(i)) = sg * (1.0 / hl + 1.0 / hr);
        *band(ab, r + 1, G(i + 1)) = -sg / hr;
        *band(ab, r + 1, W(i - 1)) = sw * hl / 6.0;
        *band(ab, r + 1, W(i)) = sw * (hl + hr) / 3.0;
        *band(ab, r + 1, W(i + 1)) = sw * hr / 6.0;
    }
    /* last rows: s'''(t_n-1) = 0, W_n-1 = 0 */
    *band(ab, N - 2, G(n - 2)) = -sg / hn;
    *band(ab, N - 2, G(n - 1)) = sg / hn;
    *band(ab, N - 2, W(n - 2)) = sw * hn / 6.0;
    *band(ab, N - 2, W(n - 1)) = sw * hn / 3.0;
    *band(ab, N - 1, W(n - 1)) = 1.0;
    int bad = band_solve(ab, x, N);
    for (int i = 0; i < n && !bad; i++) {
        s->g[i] = x[G(i)] * sg;
        s->w[i] = x[W(i)] * sw;
        if (!isfinite(s->g[i]) || !isfinite(s->w[i])) bad = 1;
    }
#undef G
#undef W
    free(ab);
    free(x);
    if (bad) {
        so_spline5_free(s);
        return so_error_set(err, SO_ENUMERIC, "quintic spline: singular or non-finite system");
    }
    return SO_OK;
}

void so_spline5_eval(const so_spline5 *s, double t, double *y, double *dy, double *d2y)
{
    int i = so__knot_interval(s->t, s->n, t);
    double h = s->t[i + 1] - s->t[i];
    double A = (s->t[i + 1] - t) / h, B = (t - s->t[i]) / h;
    double A2 = A * A, B2 = B * B, h2 = h * h;
    double gi = s->g[i], gj = s->g[i + 1], wi = s->w[i], wj = s->w[i + 1];
    if (y)
        *y = A * s->y[i] + B * s->y[i + 1] + h2 * (gi * (A2 * A - A) + gj * (B2 * B - B)) / 6.0
           + h2 * h2 * (wi * (3 * A2 * A2 * A - 10 * A2 * A + 7 * A)
                        + wj * (3 * B2 * B2 * B - 10 * B2 * B + 7 * B)) / 360.0;
    if (dy)
        *dy = (s->y[i + 1] - s->y[i]) / h + h * (-gi * (3 * A2 - 1) + gj * (3 * B2 - 1)) / 6.0
            + h2 * h * (-wi * (15 * A2 * A2 - 30 * A2 + 7) + wj * (15 * B2 * B2 - 30 * B2 + 7))
                  / 360.0;
    if (d2y) *d2y = A * gi + B * gj + h2 * (wi * (A2 * A - A) + wj * (B2 * B - B)) / 6.0;
}

int so_opensim_coordinate(const double *t, const double *x, int n, double fc, so_spline5 *out,
                          so_error *err)
{
    return so_opensim_coordinate_padded(t, x, n, fc, SO_PAD_REFLECT, out, err);
}

int so_opensim_coordinate_padded(const double *t, const double *x, int n, double fc,
                                 so_pad_mode mode, so_spline5 *out, so_error *err)
{
    memset(out, 0, sizeof *out);
    if (n < 6)
        return so_error_set(err, SO_EINPUT, "OpenSim processing: %d samples, at least 6 "
                            "needed", n);
    int pad = fc > 0.0 ? n / 2 : 0;
    int m = n + 2 * pad;
    double *tp = malloc((size_t)m * sizeof *tp), *xp = malloc((size_t)m * sizeof *xp);
    double *tr = NULL, *xr = NULL;
    int rc = SO_OK;
    if (!tp || !xp) { rc = so_error_set(err, SO_EENV, "out of memory"); goto done; }
    /* OpenSim pads by odd reflection (SO_PAD_REFLECT); SO_PAD_TREND pads
     * about the trend of the first and last fs/fc samples instead */
    double fs_mean = (n - 1) / (t[n - 1] - t[0]);
    if (so_pad_ends(t, x, n, pad, fc > 0.0 ? so_pad_window(fs_mean, fc) : 10, mode, tp, xp)) {
        rc = so_error_set(err, SO_EENV, "out of memory");
        goto done;
    }
    if (fc <= 0.0) { rc = so_spline5_interp(out, m, tp, xp, err); goto done; }
    double dtmin = INFINITY;
    for (int i = 1; i < m; i++)
        if (tp[i] - tp[i - 1] < dtmin) dtmin = tp[i] - tp[i - 1];
    double avg = (tp[m - 1] - tp[0]) / (m - 1);
    if (!(dtmin > 0.0)) {
        rc = so_error_set(err, SO_EINPUT, "OpenSim processing: times not strictly increasing");
        goto done;
    }
    int mr = m;
    if (avg - dtmin > DBL_EPSILON) {
        /* step 2: resample at the smallest interval, times accumulated as
         * OpenSim does (x += dt while x <= last) */
        if ((tp[m - 1] - tp[0]) / dtmin > 4.0 * m + 16) {
            rc = so_error_set(err, SO_EINPUT, "OpenSim processing: the smallest sample "
                              "interval %g s is far below the mean %g s (uneven sampling)",
                              dtmin, avg);
            goto done;
        }
        so_spline5 rs;
        rc = so_spline5_interp(&rs, m, tp, xp, err);
        if (rc) goto done;
        int cap = (int)((tp[m - 1] - tp[0]) / dtmin) + 4;
        tr = malloc((size_t)cap * sizeof *tr);
        xr = malloc((size_t)cap * sizeof *xr);
        if (!tr || !xr) {
            so_spline5_free(&rs);
            rc = so_error_set(err, SO_EENV, "out of memory");
            goto done;
        }
        mr = 0;
        for (double tt = tp[0]; tt <= tp[m - 1] && mr < cap; tt += dtmin) {
            tr[mr] = tt;
            so_spline5_eval(&rs, tt, &xr[mr], NULL, NULL);
            mr++;
        }
        so_spline5_free(&rs);
    } else {
        tr = tp; xr = xp; tp = xp = NULL;
    }
    rc = so_lowpass_iir3(xr, mr, 1.0 / dtmin, fc, xr, err);
    if (!rc) rc = so_spline5_interp(out, mr, tr, xr, err);
done:
    free(tp);
    free(xp);
    free(tr);
    free(xr);
    return rc;
}
