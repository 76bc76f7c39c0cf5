/* Private plotting plumbing shared by the plot modules of src/report
 * (line plots now, stick figures later): one PLplot stream per output file,
 * serialised by a process-wide mutex, written atomically, with PLplot's
 * stderr chatter captured. */
#ifndef SWINGOPT_REPORT_PLOT_PRIV_H
#define SWINGOPT_REPORT_PLOT_PRIV_H

#include "swingopt/common.h"

#include <stddef.h>
#include <stdio.h>

typedef struct so_plot_ctx {
    char path[4096];     /* final name */
    char tmp[4200];      /* PLplot writes here */
    FILE *cap;           /* captured stderr, or NULL */
    int saved_fd;        /* original fd 2, or -1 */
    int stream, old_stream;
    int begun;           /* plinit done */
    const char *dev;     /* the PLplot device writing the file ("extcairo": our PNG writer) */
    /* PNG: the page PLplot's extcairo device draws in (see plot_core.c) */
    unsigned char *page; /* mapped memory, page_bytes long */
    size_t page_bytes;
    int page_w, page_h, page_stride;
    void *surface, *cairo; /* cairo_surface_t, cairo_t */
    double ch_x, ch_y;   /* character height as a fraction of page width/height */
} so_plot_ctx;

/* Colour map 0 entries set up by so_plot_begin. */
enum { SO_PLOT_COL_BG = 0, SO_PLOT_COL_FG = 1, SO_PLOT_COL_GRID = 2, SO_PLOT_COL_SERIES = 3 };
#define SO_PLOT_NCOLOURS 7

/* Lock, check the device and the output location, redirect stderr, open a
 * PLplot stream on a temporary file, white background, one subpage
 * already advanced to (pladv done).  On failure everything is undone. */
int so_plot_begin(so_plot_ctx *c, const char *path, int width, int height,
                  double font_scale, so_error *err);
/* Close the stream; if ok, rename the file into place (else remove it);
 * restore stderr and unlock.  Returns SO_OK or the error. */
int so_plot_end(so_plot_ctx *c, int ok, so_error *err);

/* Copy text for PLplot, doubling its escape character '#'. */
void so_plot_text(char *dst, size_t n, const char *src);
/* A page title centred at (x, y) in page coordinates, 1.25 times the font
 * scale fs; leaves the whole page as viewport and window. */
void so_plot_title(const char *title, double x, double y, double fs);
/* Pen for series style k (colour, dash pattern) and width; the colour
 * map 0 index and the pllsty number behind it. */
void so_plot_pen(int k, double width);
int so_plot_colour(int k);
int so_plot_line_style(int k);
/* Draw one polyline, broken at non-finite points. */
void so_plot_polyline(const double *x, const double *y, int n);

/* Before the first stream: a font configuration made in memory instead of
 * parsing the system's, when the system's is Debian's untouched default
 * (plot_fonts.c); once per process. */
void so_plot_fonts(void);
/* The same with the configuration directory etc (/etc/fonts) and the
 * system font directory fonts (/usr/share/fonts), for tests: 1 if the
 * configuration was made current, else 0 with the reason in why. */
int so_plot_fonts_setup(const char *etc, const char *fonts, char *why, size_t n);

/* Device name for path's extension (no lock). */
const char *so_plot_device_unlocked(const char *path);

#endif
