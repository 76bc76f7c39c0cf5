/* swingopt: plots of motion tables and of any x-y series (PLplot).
 *
 * The output format follows the file extension: .png (PLplot device
 * pngcairo), .svg (svgcairo, text drawn as paths so it looks the same
 * everywhere; falls back to PLplot's own svg device) and .pdf (pdfcairo).
 * Files are written under a temporary name and renamed into place, so no
 * half-written plot ever appears under the final name; on any error no
 * output file is left behind.
 *
 * Threads: PLplot keeps global state, so every plotting call in this module
 * holds one process-wide mutex for its whole duration (plots from several
 * threads are serialised, not parallel).  Do not call PLplot directly from
 * other threads while a plot is being written.  While the mutex is held,
 * file descriptor 2 is redirected to a temporary file so PLplot, cairo and
 * fontconfig chatter does not reach the terminal; afterwards the captured
 * lines that do not look like such chatter (e.g. messages another thread
 * printed meanwhile) are written back to stderr, and on failure the captured
 * text is appended to the error message.  Set SWINGOPT_PLOT_VERBOSE=1 to
 * let everything through. */
#ifndef SWINGOPT_PLOT_H
#define SWINGOPT_PLOT_H

#include "swingopt/common.h"
#include "swingopt/motion.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

/* One line on a panel.  Points with a non-finite x or y break the line. */
typedef struct so_plot_line {
    const double *x, *y;
    int n;
    const char *label;  /* legend text; NULL or "" keeps it out of the legend */
    int style;          /* colour and line style index: 0 solid black,
                         * 1 blue long dashes, 2 vermillion short dashes,
                         * 3 green, 4 purple, 5 orange, 6 sky blue (other
                         * dash patterns); -1: the series' index */
    double width;       /* line width (pen units, ~pixels at 100 dpi); 0: 2 */
} so_plot_line;

/* One set of axes. */
typedef struct so_plot_panel {
    const char *title;   /* above the panel; may be NULL */
    const char *xlabel;  /* with units, e.g. "time (s)" */
    const char *ylabel;  /* with units, e.g. "hip torque (N m)" */
    const so_plot_line *series;
    int nseries;
    int legend;          /* 1: draw a legend of the labelled series */
    double ymin, ymax;   /* fixed y range; ymin >= ymax means automatic */
} so_plot_panel;

typedef struct so_plot_opts {
    int width, height;   /* pixels (PNG) / pt (SVG, PDF); 0: defaults */
    const char *title;   /* figure title; NULL for none */
    double font_scale;   /* character size multiplier; 0: 1 */
    /* For so_plot_motions: the coordinates to plot, one panel each;
     * NULL: hip_angle, knee_angle, ankle_angle. */
    const char *const *coords;
    int ncoords;
} so_plot_opts;

/* Panels stacked vertically and sharing the x range (x tick labels only on
 * the bottom panel, x label there too).  Text is taken literally (PLplot's
 * '#' escapes are neutralised). */
int so_plot_panels(const char *path, const so_plot_panel *panels, int npanel,
                   const so_plot_opts *opts, so_error *err);

/* A single panel: lines with labels, axis titles and a title.  A legend is
 * drawn when at least one series is labelled. */
int so_plot_series(const char *path, const so_plot_line *series, int nseries,
                   const char *xlabel, const char *ylabel, const char *title,
                   const so_plot_opts *opts, so_error *err);

typedef enum so_plot_kind {
    SO_PLOT_AUTO = 0,  /* torques if one table with <q>_torque columns */
    SO_PLOT_TORQUES,   /* <q>_torque columns, N m (N for translations) */
    SO_PLOT_ANGLES     /* <q> columns, deg (m for translations) */
} so_plot_kind;

/* Resolve SO_PLOT_AUTO for these tables (never returns SO_PLOT_AUTO). */
so_plot_kind so_plot_kind_for(const so_motion *const *mo, int n,
                              const so_plot_opts *opts);

/* One panel per coordinate (opts->coords, default hip/knee/ankle), each
 * overlaying the n tables against their "time" column: table 0 is drawn as
 * a thick solid black line (the data), the others in distinct colours and
 * dash patterns.  labels[i] names table i in the legend (NULL: the table's
 * name); the legend is drawn when n > 1.  Angles stored in radians
 * (in_degrees == 0) are shown in degrees.  A table lacking a needed column
 * gives SO_EINPUT naming the file and the column, and no output file. */
int so_plot_motions(const char *path, so_plot_kind kind,
                    const so_motion *const *mo, const char *const *labels, int n,
                    const so_plot_opts *opts, so_error *err);

/* Lab figures: joint torques of one inverse-dynamics table; joint angles of
 * several tables overlaid (first = data). */
int so_plot_torques(const char *path, const so_motion *mo,
                    const so_plot_opts *opts, so_error *err);
int so_plot_angles(const char *path, const so_motion *const *mo,
                   const char *const *labels, int n,
                   const so_plot_opts *opts, so_error *err);

/* Axis text.  so_plot_panels draws a panel whose values are below 0.1 or
 * from 1e4 on (PLplot would put an "(x10^e)" above the axis, into the
 * panel above) scaled by 10^-e, e = so_plot_y_exponent(largest |y|), a
 * multiple of 3 (0: no scaling), and writes 10^e into the y label's unit:
 * so_plot_scaled_label gives "hip error (10^-3 deg)" as PLplot text (with
 * #u #d superscript escapes, '#' of the label doubled) for
 * "hip error (deg)" and e = -3. */
int so_plot_y_exponent(double amax);
void so_plot_scaled_label(char *dst, size_t n, const char *label, int e);
/* The label of a generalized force at coordinate coord: a force in N
 * along a translation, a moment in N m about a rotation (OpenSim's
 * *_force and *_moment), underscores as spaces: "pelvis tx force (N)",
 * "pelvis rotation moment (N m)". */
void so_plot_force_label(char *dst, size_t n, const char *coord, int rotation);

/* Pay the plotting libraries' one-time start-up (driver, fonts) for the
 * figure path (its extension; NULL: a PNG) now, e.g. in a thread while a
 * computation runs, so that the figure afterwards is quicker.  The cairo
 * devices (PNG, PDF) have most to load; PLplot's SVG device next to
 * nothing.  Thread-safe; writes nothing. */
void so_plot_preload(const char *path);

/* The PLplot device used for path's extension, or NULL (unsupported). */
const char *so_plot_device_for(const char *path);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
