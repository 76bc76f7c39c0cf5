/* OpenSim 4's coordinate processing (prepare --smoother opensim): the
 * third-order IIR against its closed-form response, the natural quintic
 * spline against functions it must reproduce, and the whole chain (pad,
 * resample, filter, spline) on a sine whose derivatives are known. */
#include "../tap.h"
#include "swingopt/prepare.h"
#include "fit_sine.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* squared gain of the two passes, from the analog prototype by the
 * bilinear map: |H|^2 per pass = 1/(1 + (tan(pi f/fs)/tan(pi fc/fs))^6) */
static double iir3_gain2(double f, double fs, double fc)
{
    double r = tan(M_PI * f / fs) / tan(M_PI * fc / fs);
    return 1.0 / (1.0 + r * r * r * r * r * r);
}

static void test_iir3(void)
{
    double fs = 60.0, fc = 6.0;
    int n = 3001;
    double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    for (int i = 0; i < n; i++) t[i] = i / fs;
    so_error err = {0};
    static const double freqs[] = {0.0, 1.0, 6.0, 12.0};
    for (int k = 0; k < 4; k++) {
        double f = freqs[k], w = 2 * M_PI * f;
        for (int i = 0; i < n; i++) x[i] = f == 0.0 ? 1.0 : sin(w * t[i]);
        int rc = so_lowpass_iir3(x, n, fs, fc, y, &err);
        double g, ph = 0.0;
        if (f == 0.0) g = y[n / 2];
        else fit_sine(t, y, n / 5, 4 * n / 5, w, &g, &ph);
        double want = iir3_gain2(f, fs, fc);
        tap_ok(rc == SO_OK && fabs(g - want) <= 1e-6, "3rd-order IIR twice, %g Hz (fs %g, "
               "cutoff %g): gain %.9f, closed form %.9f%s", f, fs, fc, g, want,
               f == fc ? " (= 1/2: -3 dB per pass)" : "");
        tap_ok(fabs(ph) < 1e-6 || g < 1e-3, "3rd-order IIR twice, %g Hz: zero phase (%.2g rad)",
               f, ph);
    }
    tap_ok(so_lowpass_iir3(x, n, fs, 30.0, y, &err) == SO_EINPUT,
           "cutoff at the Nyquist frequency refused: %s", err.msg);
    free(t); free(x); free(y);
}

static void test_quintic(void)
{
    so_error err = {0};
    int n = 40;
    double t[40], y[40];
    /* uneven knots; a quadratic has s''' = s'''' = 0, so the natural quintic
     * interpolant is the quadratic itself */
    for (int i = 0; i < n; i++) {
        t[i] = 0.1 * i + 0.03 * sin(1.7 * i);
        y[i] = 2.0 - 3.0 * t[i] + 1.5 * t[i] * t[i];
    }
    so_spline5 s;
    int rc = so_spline5_interp(&s, n, t, y, &err);
    double emax = 0, dmax = 0, d2max = 0;
    for (int k = 0; k <= 1000 && !rc; k++) {
        double tt = t[0] + (t[n - 1] - t[0]) * k / 1000.0, v, d, d2;
        so_spline5_eval(&s, tt, &v, &d, &d2);
        emax = fmax(emax, fabs(v - (2.0 - 3.0 * tt + 1.5 * tt * tt)));
        dmax = fmax(dmax, fabs(d - (-3.0 + 3.0 * tt)));
        d2max = fmax(d2max, fabs(d2 - 3.0));
    }
    tap_ok(rc == SO_OK && emax < 1e-12 && dmax < 1e-10 && d2max < 1e-8,
           "natural quintic through a quadratic (uneven knots) is that quadratic: max error "
           "%.2g, slope %.2g, curvature %.2g", emax, dmax, d2max);
    so_spline5_free(&s);

    /* a sine at 100 samples per period: interior errors of order (w h)^6 */
    n = 201;
    double *tt = malloc(n * sizeof *tt), *yy = malloc(n * sizeof *yy);
    double w = 2 * M_PI, h = 0.01;
    for (int i = 0; i < n; i++) { tt[i] = i * h; yy[i] = sin(w * tt[i]); }
    rc = so_spline5_interp(&s, n, tt, yy, &err);
    emax = dmax = d2max = 0;
    double cont = 0;
    for (int i = 40; i < n - 40 && !rc; i++) {
        double tm = tt[i] + 0.37 * h, v, d, d2;
        so_spline5_eval(&s, tm, &v, &d, &d2);
        emax = fmax(emax, fabs(v - sin(w * tm)));
        dmax = fmax(dmax, fabs(d - w * cos(w * tm)) / w);
        d2max = fmax(d2max, fabs(d2 + w * w * sin(w * tm)) / (w * w));
        /* slope continuous across the knot: both neighbouring pieces */
        double dl, dr, tk = tt[i];
        so_spline5_eval(&s, tk - 1e-9, NULL, &dl, NULL);
        so_spline5_eval(&s, tk + 1e-9, NULL, &dr, NULL);
        cont = fmax(cont, fabs(dl - dr));
    }
    tap_ok(rc == SO_OK && emax < 1e-9 && dmax < 1e-8 && d2max < 1e-6,
           "natural quintic through sin(2 pi t), h = 0.01, away from the ends: value %.2g, "
           "slope %.2g, curvature %.2g (relative)", emax, dmax, d2max);
    tap_ok(cont < 1e-6, "slope continuous at the knots (jump %.2g)", cont);
    so_spline5_free(&s);
    tap_ok(so_spline5_interp(&s, 5, tt, yy, &err) == SO_EINPUT, "5 points refused: %s", err.msg);
    free(tt); free(yy);
}

/* The whole chain on x = sin(w t) over whole half-periods from t = 0: the
 * odd reflection of the padding continues the sine exactly, so after the
 * filter the record is G sin(w t) with G the two-pass gain, and the spline's
 * derivatives are G w cos(w t) and -G w^2 sin(w t). */
static void test_chain(int rounded)
{
    so_error err = {0};
    double fs = 60.0, fc = 6.0, f = 1.0, w = 2 * M_PI * f;
    int n = 181; /* 3 s = 6 half-periods */
    double *t = malloc(n * sizeof *t), *x = malloc(n * sizeof *x);
    for (int i = 0; i < n; i++) {
        t[i] = i / fs;
        /* the times as an 8-decimal file prints them: not uniform to the
         * double epsilon, so the chain resamples */
        if (rounded) t[i] = round(t[i] * 1e8) / 1e8;
        x[i] = sin(w * t[i]);
    }
    so_spline5 s;
    int rc = so_opensim_coordinate(t, x, n, fc, &s, &err);
    double G = iir3_gain2(f, fs, fc), e0 = 0, e1 = 0, e2 = 0;
    for (int k = 0; k <= 500 && !rc; k++) {
        double tt = t[0] + (t[n - 1] - t[0]) * k / 500.0, v, d, d2;
        so_spline5_eval(&s, tt, &v, &d, &d2);
        e0 = fmax(e0, fabs(v - G * sin(w * tt)));
        e1 = fmax(e1, fabs(d - G * w * cos(w * tt)) / w);
        e2 = fmax(e2, fabs(d2 + G * w * w * sin(w * tt)) / (w * w));
    }
    /* limits: the spline's own error at 60 samples per period is ~(w h)^6
     * ~ 1e-5 relative in the second derivative; the transient of the filter
     * start, 90 samples before t = 0, has decayed by far more */
    tap_ok(rc == SO_OK && e0 < 1e-6 && e1 < 1e-5 && e2 < 1e-4,
           "OpenSim chain on a 1 Hz sine (60 Hz, cutoff 6 Hz%s), over the whole record: "
           "value %.2g, speed %.2g, acceleration %.2g (relative to gain %.6f x the exact)",
           rounded ? ", times rounded to 1e-8 s: resampled" : "", e0, e1, e2, G);
    so_spline5_free(&s);
    free(t); free(x);
}

int main(void)
{
    test_iir3();
    test_quintic();
    test_chain(0);
    test_chain(1);
    return tap_done();
}
