/* Test helper shared by the smoothing tests. */
#ifndef SWINGOPT_TEST_FIT_SINE_H
#define SWINGOPT_TEST_FIT_SINE_H

#include <math.h>

/* least-squares fit y ~ A sin(w t) + B cos(w t) over [i0, i1) */
static void fit_sine(const double *t, const double *y, int i0, int i1, double w, double *gain,
                     double *phase)
{
    double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
    for (int i = i0; i < i1; i++) {
        double s = sin(w * t[i]), c = cos(w * t[i]);
        ss += s * s; cc += c * c; sc += s * c;
        ys += y[i] * s; yc += y[i] * c;
    }
    double det = ss * cc - sc * sc;
    double A = (ys * cc - yc * sc) / det, B = (yc * ss - ys * sc) / det;
    *gain = hypot(A, B);
    *phase = atan2(B, A);
}

#endif
