/* An analytic swing for the collocation tests: every coordinate is
 *     q(t) = a + b t + c sin(w t + phi),
 * so u and udot are exact, and there are no corners in the accelerations
 * (the built-in synthetic swing is a cubic spline through landmarks: its
 * accelerations are piecewise linear, its inverse-dynamics torques have
 * corners).  Sampled densely (the swing's quintic Hermite interpolant is
 * then exact to ~1e-12 rad). */
#ifndef COLLOC_SMOOTH_SWING_H
#define COLLOC_SMOOTH_SWING_H

#include <math.h>
#include <stdio.h>

#include "swingopt/swing.h"
#include "../traj_util.h"

static so_traj *smooth_swing(int n)
{
    so_traj *s = traj_new(n, 6);
    if (!s) return NULL;
    const double T = 0.4;
    /* pelvis_tx, pelvis_ty, pelvis_rotation, hip, knee, ankle (m, rad):
     * forward progression, a vertical bob, a tilt; hip from extension to
     * flexion, the knee flexing to ~70 deg and extending again. */
    static const double A[6] = {0.0, 0.95, 0.01, -0.05, -0.70, -0.26};
    static const double B[6] = {1.35, 0.0, 0.0, 1.4, 0.0, 0.3};
    static const double C[6] = {0.01, 0.012, 0.03, 0.35, 0.55, 0.12};
    const double w1 = M_PI / T;
    const double W[6] = {4 * w1, 4 * w1, 2 * w1, w1, 2 * w1, 2 * w1};
    static const double PH[6] = {0.0, 0.5, 0.3, -0.4, 0.2, 1.0};
    for (int k = 0; k < n; k++) {
        double t = T * k / (n - 1);
        s->t[k] = t;
        for (int i = 0; i < 6; i++) {
            double a = W[i] * t + PH[i];
            s->q[k * 6 + i] = A[i] + B[i] * t + C[i] * sin(a);
            s->u[k * 6 + i] = B[i] + C[i] * W[i] * cos(a);
            s->udot[k * 6 + i] = -C[i] * W[i] * W[i] * sin(a);
        }
    }
    snprintf(s->source, sizeof s->source, "analytic test swing");
    return s;
}

#endif
