/* swingopt: the synthetic reference swing.
 *
 * The project's default swing (data/gait_swing.mot) is not measured data: it
 * is built here from a table of normal-gait landmarks -- joint angles and
 * pelvis motion at chosen percentages of the gait cycle, read from published
 * mean curves at natural cadence (sources in src/motion/synth.c).  Each
 * coordinate over the whole cycle is
 *
 *     q(t) = rate * t + S(t),   0 <= t < T (t = time since heel strike),
 *
 * with S a truncated Fourier series of the stride frequency w = 2 pi / T,
 *
 *     S(t) = a0 + sum_{h=1..H} (a_h cos(h w t) + b_h sin(h w t)),
 *
 * fitted to the landmarks by penalised least squares: the coefficients
 * minimise
 *
 *     J = sum_i (S(t_i) - y_i)^2 + smooth * n * R,
 *     R = 1/2 sum_h h^4 (a_h^2 + b_h^2)
 *       = mean over the cycle of (d2S/dphi2)^2,  phi = w t,
 *
 * (n landmarks at times t_i with values y_i), a small penalty on the
 * curvature that falls mostly on the high harmonics.  q is C-infinity and
 * periodic apart from the trend; u = dq/dt and udot = d2q/dt2 are analytic.
 * The swing is the piece from toe-off to the next heel strike, sampled
 * uniformly; its time starts at 0 at toe-off. */
#ifndef SWINGOPT_SYNTH_H
#define SWINGOPT_SYNTH_H

#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define SO_SYNTH_MAX_KNOTS 64
#define SO_SYNTH_MAX_HARMONICS 20

/* One coordinate's landmarks.  Values in file units: degrees for angles,
 * metres for translations; `rate` in the same units per second (the mean
 * forward speed for pelvis_tx, 0 for periodic coordinates). */
typedef struct so_synth_coord {
    const char *name;    /* model coordinate (SIMM name) */
    int angle;           /* 1: degrees in the table, radians in the swing */
    double rate;
    int harmonics;       /* H, 1..SO_SYNTH_MAX_HARMONICS */
    double smooth;       /* curvature penalty (dimensionless, >= 0); 0 needs
                          * n >= 2H + 1 landmarks */
    int n;               /* landmarks, 3..SO_SYNTH_MAX_KNOTS */
    const double *gc;    /* % of the gait cycle, strictly increasing in [0, 100) */
    const double *value;
} so_synth_coord;

typedef struct so_synth_spec {
    const char *name;      /* "name" of the motion file written */
    double stride_time;    /* T, s (heel strike to heel strike) */
    double toe_off;        /* % of the gait cycle; the swing is toe_off..100 */
    int ncoord;
    const so_synth_coord *coord;
} so_synth_spec;

/* The built-in landmark table (natural cadence, 1.77 m / 75 kg adult). */
const so_synth_spec *so_synth_default_spec(void);

/* Check a spec: positive stride time, 0 < toe_off < 100, 3..64 landmarks
 * strictly increasing in [0, 100), finite values, 1..20 harmonics, a
 * finite smooth >= 0 (> 0 when there are fewer than 2H + 1 landmarks).
 * SO_EINPUT with a message naming the coordinate and landmark otherwise. */
int so_synth_check(const so_synth_spec *spec, so_error *err);

/* The fitted series of coordinate k: coef[0] = a0, coef[2h-1] = a_h,
 * coef[2h] = b_h (h = 1..H), SI units (radians for angles, metres); coef
 * holds 2 SO_SYNTH_MAX_HARMONICS + 1 values.  *harmonics (may be NULL) is
 * set to H.  SO_EINPUT for a bad spec or k, SO_ENUMERIC if the landmarks do
 * not determine the coefficients (smooth 0 and a singular fit). */
int so_synth_series(const so_synth_spec *spec, int k, double *coef, int *harmonics,
                    so_error *err);

/* Coordinate k of the spec over the gait cycle at time t (s since heel
 * strike; any t, the periodic part wraps), SI units.  Any output may be
 * NULL.  Returns SO_OK, SO_EINPUT (bad spec or k) or SO_ENUMERIC (as for
 * so_synth_series). */
int so_synth_cycle(const so_synth_spec *spec, int k, double t, double *q,
                   double *u, double *udot, so_error *err);

/* Build the swing: `rows` (>= 2) uniform samples from toe-off (time 0) to
 * heel strike (time (1 - toe_off/100) T), q, u and udot in SI.  With m the
 * columns follow the model's coordinate order and every model coordinate
 * must be in the spec; with m NULL they follow the spec. */
int so_synth_swing(const so_synth_spec *spec, const so_model *m, int rows,
                   so_traj **out, so_error *err);

/* Write the swing as a SIMM motion file (time, q, _vel, _acc; angles in
 * degrees) at mot_path and, if dat_path is not NULL, the same rows without
 * header at dat_path.  Each file is written atomically. */
int so_synth_write(const so_synth_spec *spec, const so_model *m,
                   const so_traj *s, const char *mot_path,
                   const char *dat_path, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
