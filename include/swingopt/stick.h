/* swingopt: stick figures of the swing.
 *
 * A stroboscopic picture: the leg drawn at evenly spaced instants of the
 * swing, side view (x forward, y up), equal scales on both axes, with the
 * ground line y = 0.  Segments: pelvis origin to hip (pelvis), hip to knee
 * (thigh), knee to ankle (shank), and the foot as the triangle ankle - heel
 * - toe.  One swing is drawn in black; a second one, evaluated at the same
 * instants, is overlaid in vermillion (e.g. data against a simulation).
 *
 * Treadmill-like data, in which the pelvis hardly moves forward, would draw
 * every pose on top of the others; such swings are drawn as if over ground:
 * every point at time t is shifted forward by v_belt (t - t0), the same
 * shift for both swings, and the caption says so.
 *
 * The foot points are for drawing only (they do not enter the dynamics).
 * They are chosen from the calcn geometry of problems/leg_model.sd, in
 * calcn axes relative to the calcn COM, which lies 0.034 m anterior and
 * 0.020 m inferior of the ankle (bodytojoint = -0.034 0.020 0):
 *   sole 0.069 m below the ankle centre: the ankle height 0.039 H of
 *     Drillis and Contini (as reported by Winter 1990), H = 1.77 m;
 *   foot length 0.269 m = 0.152 H (same source), heel 0.050 m behind the
 *     ankle (an assumption: the malleoli sit about a fifth of the foot
 *     length in front of the heel), toe 0.219 m in front of it;
 * so heel = (-0.084, -0.049, 0) m and toe = (0.185, -0.049, 0) m.
 *
 * The toes bend at the ball of the foot (the metatarsophalangeal joints)
 * as the real foot does at push-off: drawn rigidly, the 0.219 m lever of
 * a foot 55 deg plantar flexed to the floor at the built-in swing's
 * toe-off put the toe tip 7.6 cm below the ground, although the pelvis
 * height and the joint angles of the data are plausible (the heel is
 * 2 cm above the ground at heel strike).  The ball lies 0.129 m in front
 * of the ankle centre on the sole: the mtp_r joint of the shipped
 * data/opensim-gait10dof/subject01.osim sits 0.1836 m in front of the
 * calcaneus origin, which is 0.0543 m behind the ankle.  So ball =
 * (0.095, -0.049, 0) m.  The toe segment, ball to toe tip, follows the
 * foot unless the tip would go below the ground (y = 0); then it is turned
 * up about the ball until the tip is on the ground (flat at the ball's
 * height when the ball itself is lower).  The foot is drawn ankle - heel -
 * ball - toe - ball - ankle. */
#ifndef SWINGOPT_STICK_H
#define SWINGOPT_STICK_H

#include "swingopt/dynamics.h"
#include "swingopt/swing.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

/* Default foot points, calcn COM frame (m). */
extern const double so_stick_heel_default[3];
extern const double so_stick_toe_default[3];
extern const double so_stick_ball_default[3];

/* The points of one pose, in this order. */
enum {
    SO_STICK_PELVIS = 0,  /* pelvis origin (the pelvis joint point) */
    SO_STICK_HIP,
    SO_STICK_KNEE,
    SO_STICK_ANKLE,
    SO_STICK_HEEL,
    SO_STICK_TOE,      /* toe tip, after the toes' bend at the ball */
    SO_STICK_BALL,     /* ball of the foot (metatarsophalangeal joints) */
    SO_STICK_NPOINTS
};

/* Which bodies carry the segments, and the foot points. */
typedef struct so_stick_geom {
    int pelvis, femur, tibia, foot;   /* body indices */
    double heel[3], toe[3], ball[3];  /* foot body's COM frame (m) */
} so_stick_geom;

/* Bodies named pelvis, femur, tibia, calcn (SO_EINPUT naming the missing
 * one otherwise); the default foot points. */
int so_stick_geometry(const so_model *m, so_stick_geom *g, so_error *err);

/* Ground-frame x, y (m) of the points at coordinates q (SI). */
void so_stick_points(const so_model *m, so_data *d, const so_stick_geom *g,
                     const double *q, double pts[SO_STICK_NPOINTS][2]);

/* The lowest of heel, ball and toe tip of a pose (m; below 0: under the
 * ground). */
double so_stick_lowest(const double pts[SO_STICK_NPOINTS][2]);

typedef struct so_stick_opts {
    int width;            /* pixels (default 1200); the height follows from
                             the extent of the motion at equal scales */
    const char *title;    /* NULL: "Stick figure of the swing" */
    int frames;           /* poses drawn, evenly spaced in time over the
                             first swing's range, ends included (default 11) */
    int foot_set;         /* 1: use heel/toe below instead of the defaults */
    double heel[3], toe[3];
    /* Forward shift speed v_belt (m/s): < 0 (default) automatic,
     * SO_STICK_BELT_SPEED when the first swing's pelvis origin moves less
     * than SO_STICK_BELT_MIN_TRAVEL forward over the swing, else 0; 0: never;
     * > 0: that speed. */
    double belt_speed;
} so_stick_opts;

#define SO_STICK_BELT_SPEED 1.3       /* m/s, a natural walking speed */
#define SO_STICK_BELT_MIN_TRAVEL 0.3  /* m */

void so_stick_defaults(so_stick_opts *o);

/* What was drawn (for captions and tests). */
typedef struct so_stick_info {
    int frames;
    double dt;                      /* time between frames (s) */
    double belt_speed;              /* forward shift used (m/s), 0: none */
    double xmin, xmax, ymin, ymax;  /* world window (m) */
    double px_per_m_x, px_per_m_y;  /* scales of the plot box (pixels per m) */
    int width, height;              /* image size (pixels) */
    double lowest_foot[2];          /* lowest heel, ball or toe height of each
                                       swing over all its samples (m) */
} so_stick_info;

/* Draw n (1 or 2) swings of model m into path (.png, .svg, .pdf; written
 * atomically).  labels[i] names swing i in the legend (NULL: "swing 1",
 * "swing 2").  info may be NULL. */
int so_plot_stick(const char *path, const so_model *m, const so_traj *const *sw,
                  const char *const *labels, int n, const so_stick_opts *o,
                  so_stick_info *info, so_error *err);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
