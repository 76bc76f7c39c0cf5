/* swingopt: heat maps of a quantity over a two-parameter grid (PLplot),
 * e.g. the passive error over initial hip and knee velocities.
 *
 * Each grid value z(x_i, y_j) fills the cell around (x_i, y_j) reaching
 * halfway to the neighbouring grid values (so uneven grids are drawn
 * faithfully), coloured on a perceptually uniform dark-blue-to-yellow scale
 * (the anchor colours of matplotlib's viridis: van der Walt and Smith 2015)
 * with a colour bar.  Cells with a non-finite z are left light grey.
 * Optional contour lines and marked points (e.g. an optimum) with a legend
 * below the plot.  Output format by extension (.png, .svg, .pdf), written
 * atomically, serialised with the other plots (see plot.h). */
#ifndef SWINGOPT_PLOT_HEATMAP_H
#define SWINGOPT_PLOT_HEATMAP_H

#include "swingopt/plot.h"

#ifdef __cplusplus
extern "C" {
#endif
/* the library is built with hidden visibility: this header is its API */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum so_mark_symbol {
    SO_MARK_CROSS = 0,   /* x */
    SO_MARK_CIRCLE,      /* o */
    SO_MARK_PLUS,        /* + */
    SO_MARK_STAR         /* * */
} so_mark_symbol;

typedef struct so_plot_mark {
    double x, y;
    const char *label;        /* legend text; NULL: not in the legend */
    so_mark_symbol symbol;
} so_plot_mark;

typedef struct so_heatmap {
    int nx, ny;               /* >= 1 each */
    const double *x, *y;      /* strictly increasing grid values */
    const double *z;          /* z[j * nx + i] at (x[i], y[j]) */
    const char *xlabel, *ylabel, *zlabel, *title;
    int zlog;                 /* colour by log10 z (z <= 0 counts as missing) */
    double zmin, zmax;        /* colour range (of z, not log z); zmin >= zmax:
                                 the finite range of z */
    int contours;             /* contour lines at this many levels (0: none) */
    const so_plot_mark *marks;
    int nmarks;
} so_heatmap;

/* SO_EINPUT for a bad grid (not increasing, no finite z, ...) or output
 * path; no file is left behind on error. */
int so_plot_heatmap(const char *path, const so_heatmap *h, const so_plot_opts *opts,
                    so_error *err);

/* The colour of t in [0, 1] on the heat map's scale (0-255 RGB). */
void so_heatmap_colour(double t, int rgb[3]);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif
#endif
