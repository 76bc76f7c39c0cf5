/* Heat maps over a two-parameter grid, with a colour bar, contours and
 * marked points (swingopt/plot_heatmap.h). */
#include "swingopt/plot_heatmap.h"
#include "plot_priv.h"

#include <plplot.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_WIDTH 1000
#define DEFAULT_HEIGHT 850
#define NANCHOR 9

/* viridis at 0, 1/8, ..., 1 (van der Walt and Smith, matplotlib 2015) */
static const int anchor[NANCHOR][3] = {
    {0x44, 0x01, 0x54}, {0x47, 0x2d, 0x7b}, {0x3b, 0x52, 0x8b}, {0x2c, 0x72, 0x8e}, {0x21, 0x90, 0x8c},
    {0x27, 0xad, 0x81}, {0x5d, 0xc8, 0x63}, {0xaa, 0xdc, 0x32}, {0xfd, 0xe7, 0x25},
};

void so_heatmap_colour(double t, int rgb[3])
{
    if (!(t > 0)) t = 0;
    if (t > 1) t = 1;
    double s = t * (NANCHOR - 1);
    int k = (int)floor(s);
    if (k >= NANCHOR - 1) k = NANCHOR - 2;
    double f = s - k;
    for (int c = 0; c < 3; c++)
        rgb[c] = (int)lround(anchor[k][c] + f * (anchor[k + 1][c] - anchor[k][c]));
}

static int check(const char *path, const so_heatmap *h, so_error *err)
{
    if (!h || h->nx < 1 || h->ny < 1 || !h->x || !h->y || !h->z)
        return so_error_set(err, SO_EINPUT, "%s: heat map: empty grid", path);
    if (h->nx > 4096 || h->ny > 4096)
        return so_error_set(err, SO_EINPUT, "%s: heat map: grid over 4096 x 4096", path);
    for (int i = 0; i < h->nx; i++)
        if (!isfinite(h->x[i]) || (i && !(h->x[i] > h->x[i - 1])))
            return so_error_set(err, SO_EINPUT, "%s: heat map: x values must be finite and increasing",
                                path);
    for (int j = 0; j < h->ny; j++)
        if (!isfinite(h->y[j]) || (j && !(h->y[j] > h->y[j - 1])))
            return so_error_set(err, SO_EINPUT, "%s: heat map: y values must be finite and increasing",
                                path);
    return SO_OK;
}

/* the value coloured: z or log10 z; NaN if missing */
static double cval(const so_heatmap *h, double z)
{
    if (!isfinite(z)) return NAN;
    if (h->zlog) return z > 0 ? log10(z) : NAN;
    return z;
}

/* cell edges: halfway to the neighbours, the outer ones mirrored */
static void edges(const double *v, int n, double *e)
{
    if (n == 1) {
        double d = fabs(v[0]) > 0 ? 0.1 * fabs(v[0]) : 0.5;
        e[0] = v[0] - d;
        e[1] = v[0] + d;
        return;
    }
    for (int i = 1; i < n; i++) e[i] = 0.5 * (v[i - 1] + v[i]);
    e[0] = v[0] - (e[1] - v[0]);
    e[n] = v[n - 1] + (v[n - 1] - e[n - 1]);
}

static int mark_code(so_mark_symbol s)
{
    /* PLplot's plpoin codes: 2 plus, 3 asterisk, 4 circle, 5 cross */
    switch (s) {
    case SO_MARK_CIRCLE: return 4;
    case SO_MARK_PLUS: return 2;
    case SO_MARK_STAR: return 3;
    default: return 5;
    }
}

static void draw_mark(double x, double y, so_mark_symbol s, double size)
{
    PLFLT px = x, py = y;
    plssym(0.0, size);
    /* a white halo under a black mark: visible on dark and light cells */
    plcol0(SO_PLOT_COL_BG);
    plwidth(6.0);
    plpoin(1, &px, &py, mark_code(s));
    plcol0(SO_PLOT_COL_FG);
    plwidth(2.5);
    plpoin(1, &px, &py, mark_code(s));
    plwidth(1.0);
}

/* Where the parts of a heat map go, in page fractions, and its colour range. */
typedef struct hm_layout {
    double cx, cy;             /* character height, page fractions */
    double left, right, bottom, top; /* the map's viewport */
    double legend_h;           /* height of the marks' legend, 0 if none */
    int nleg;                  /* marks with a label */
    double lo, hi;             /* the coloured range (of cval) */
} hm_layout;

/* The colour range: the finite values' span, or the caller's zmin..zmax;
 * widened when flat. */
static int colour_range(const so_heatmap *h, const char *where, double *plo, double *phi,
                        so_error *err)
{
    double lo = 0, hi = 0;
    int any = 0;
    for (int k = 0; k < h->nx * h->ny; k++) {
        double v = cval(h, h->z[k]);
        if (!isfinite(v)) continue;
        if (!any || v < lo) lo = v;
        if (!any || v > hi) hi = v;
        any = 1;
    }
    if (!any) return so_error_set(err, SO_EINPUT, "%s: heat map: no finite values to plot", where);
    if (h->zmin < h->zmax) {
        double a = cval(h, h->zmin), b = cval(h, h->zmax);
        if (!(isfinite(a) && isfinite(b) && a < b))
            return so_error_set(err, SO_EINPUT, "%s: heat map: bad colour range %g..%g", where, h->zmin,
                                h->zmax);
        lo = a;
        hi = b;
    }
    if (!(hi > lo)) {
        double d = fabs(lo) > 0 ? 0.05 * fabs(lo) : 0.5;
        lo -= d;
        hi += d;
    }
    *plo = lo;
    *phi = hi;
    return SO_OK;
}

static void layout(const so_heatmap *h, const so_plot_ctx *c, int has_title, hm_layout *L)
{
    L->cx = c->ch_x;
    L->cy = c->ch_y;
    L->nleg = 0;
    for (int m = 0; m < h->nmarks; m++) L->nleg += h->marks[m].label && *h->marks[m].label;
    L->left = 9.0 * L->cx;
    L->right = 1.0 - 16.0 * L->cx;
    L->legend_h = L->nleg ? L->nleg * 1.9 * L->cy + 0.5 * L->cy : 0.0;
    L->bottom = 4.8 * L->cy + L->legend_h;
    L->top = 1.0 - (has_title ? 4.0 : 1.5) * L->cy;
}

/* colour map 1: the scale's anchors */
static void set_colour_map(void)
{
    PLFLT pos[NANCHOR], r[NANCHOR], g[NANCHOR], b[NANCHOR];
    for (int k = 0; k < NANCHOR; k++) {
        pos[k] = (double)k / (NANCHOR - 1);
        r[k] = anchor[k][0] / 255.0;
        g[k] = anchor[k][1] / 255.0;
        b[k] = anchor[k][2] / 255.0;
    }
    plscmap1n(256);
    plscmap1l(1, NANCHOR, pos, r, g, b, NULL);
}

static void draw_cells(const so_heatmap *h, const double *ex, const double *ey, const hm_layout *L)
{
    const int nx = h->nx, ny = h->ny;
    const double lo = L->lo, hi = L->hi;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            double v = cval(h, h->z[j * nx + i]);
            /* a sliver of overlap hides anti-aliasing seams between cells */
            double ox = 0.004 * (ex[i + 1] - ex[i]), oy = 0.004 * (ey[j + 1] - ey[j]);
            PLFLT xs[4] = {ex[i] - ox, ex[i + 1] + ox, ex[i + 1] + ox, ex[i] - ox};
            PLFLT ys[4] = {ey[j] - oy, ey[j] - oy, ey[j + 1] + oy, ey[j + 1] + oy};
            if (isfinite(v)) {
                double t = (v - lo) / (hi - lo);
                plcol1(t < 0 ? 0 : t > 1 ? 1 : t);
            } else {
                plcol0(SO_PLOT_COL_GRID);
            }
            plfill(4, xs, ys);
        }
}

/* contours through the grid values */
static void draw_contours(const so_heatmap *h, const hm_layout *L)
{
    const int nx = h->nx, ny = h->ny;
    const double lo = L->lo, hi = L->hi;
    if (!(h->contours > 0 && nx >= 2 && ny >= 2)) return;
    PLFLT **f = malloc(sizeof *f * (size_t)nx);
    PLFLT *fz = malloc(sizeof *fz * (size_t)nx * (size_t)ny);
    PLFLT *xg = malloc(sizeof *xg * (size_t)nx), *yg = malloc(sizeof *yg * (size_t)ny);
    int nl = h->contours > 64 ? 64 : h->contours;
    PLFLT lev[64];
    if (f && fz && xg && yg) {
        for (int i = 0; i < nx; i++) {
            f[i] = fz + (size_t)i * ny;
            xg[i] = h->x[i];
            for (int j = 0; j < ny; j++) {
                double v = cval(h, h->z[j * nx + i]);
                /* missing values: above every level, so no line runs there */
                f[i][j] = isfinite(v) ? v : hi + 10 * (hi - lo);
            }
        }
        for (int j = 0; j < ny; j++) yg[j] = h->y[j];
        for (int k = 0; k < nl; k++) lev[k] = lo + (hi - lo) * (k + 0.5) / nl;
        PLcGrid cg;
        cg.xg = xg;
        cg.yg = yg;
        cg.zg = NULL;
        cg.nx = nx;
        cg.ny = ny;
        plcol0(SO_PLOT_COL_BG);
        plwidth(1.0);
        pllsty(1);
        plcont((PLFLT_MATRIX)f, nx, ny, 1, nx, 1, ny, lev, nl, pltr1, &cg);
    }
    free(f);
    free(fz);
    free(xg);
    free(yg);
}

/* the frame and the x and y labels of the map */
static void draw_axes(const so_heatmap *h)
{
    char buf[1024];
    plcol0(SO_PLOT_COL_FG);
    plwidth(1.0);
    pllsty(1);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    if (h->xlabel) {
        so_plot_text(buf, sizeof buf, h->xlabel);
        plmtex("b", 3.2, 0.5, 0.5, buf);
    }
    if (h->ylabel) {
        so_plot_text(buf, sizeof buf, h->ylabel);
        plmtex("l", 5.6, 0.5, 0.5, buf);
    }
}

/* PLplot's log axis labels only whole decades: label 1, 2, 5 (and 3 when
 * the range is short) times powers of ten instead */
static void log_ticks(double lo, double hi)
{
    plbox("bc", 0.0, 0, "bc", 0.0, 0);
    static const double mant_short[4] = {1, 2, 3, 5}, mant_long[3] = {1, 2, 5};
    const int shortr = hi - lo < 1.2;
    const double *mant = shortr ? mant_short : mant_long;
    const int nm = hi - lo > 3.5 ? 1 : shortr ? 4 : 3;
    const double tick = 0.35;
    for (int e = (int)floor(lo) - 1; e <= (int)ceil(hi); e++)
        for (int k = 0; k < nm; k++) {
            double v = mant[k] * pow(10.0, e), lv = log10(v);
            if (lv < lo - 1e-9 || lv > hi + 1e-9) continue;
            PLFLT tx[2] = {1.0 - tick, 1.0}, ty[2] = {lv, lv};
            plline(2, tx, ty);
            char lab[32];
            snprintf(lab, sizeof lab, "%g", v);
            /* plmtex, unlike plptex, is not clipped at the viewport */
            plmtex("rv", 0.6, (lv - lo) / (hi - lo), 0.0, lab);
        }
}

static void draw_colour_bar(const so_heatmap *h, const hm_layout *L)
{
    const double lo = L->lo, hi = L->hi;
    const double cb0 = L->right + 2.5 * L->cx, cb1 = cb0 + 2.2 * L->cx;
    plvpor(cb0, cb1, L->bottom, L->top);
    plwind(0.0, 1.0, lo, hi);
    const int nstrip = 128;
    for (int k = 0; k < nstrip; k++) {
        double a = lo + (hi - lo) * k / nstrip, bb = lo + (hi - lo) * (k + 1) / nstrip;
        PLFLT xs[4] = {0, 1, 1, 0}, ys[4] = {a, a, bb + 0.002 * (hi - lo), bb + 0.002 * (hi - lo)};
        if (k == nstrip - 1) ys[2] = ys[3] = hi;
        plcol1((k + 0.5) / nstrip);
        plfill(4, xs, ys);
    }
    plcol0(SO_PLOT_COL_FG);
    double label_off = 6.0;
    if (h->zlog) {
        log_ticks(lo, hi);
        label_off = 5.0;
    } else {
        plbox("bc", 0.0, 0, "cmstv", 0.0, 0);
    }
    if (h->zlabel) {
        char buf[1024];
        so_plot_text(buf, sizeof buf, h->zlabel);
        plmtex("r", label_off, 0.5, 0.5, buf);
    }
}

/* legend of the marks, below the x label */
static void draw_legend(const so_heatmap *h, const hm_layout *L)
{
    if (!L->nleg) return;
    const double cx = L->cx, left = L->left;
    char buf[1024];
    /* the whole page width: PLplot clips text at the viewport */
    plvpor(left, 1.0 - 1.0 * cx, 0.0, L->legend_h + 0.6 * L->cy);
    plwind(0.0, 1.0, 0.0, 1.0);
    int row = 0;
    for (int m = 0; m < h->nmarks; m++) {
        if (!(h->marks[m].label && *h->marks[m].label)) continue;
        double y = 1.0 - (row + 0.8) / (L->nleg + 0.6);
        const double w = 1.0 - 1.0 * cx - left;
        draw_mark(1.2 * cx / w, y, h->marks[m].symbol, 1.1);
        plcol0(SO_PLOT_COL_FG);
        so_plot_text(buf, sizeof buf, h->marks[m].label);
        plptex(3.0 * cx / w, y, 1.0, 0.0, 0.0, buf);
        row++;
    }
}

/* Stages: check, colour range, cell edges, layout, then the map (cells,
 * contours, marks, axes), the colour bar, the legend and the title. */
int so_plot_heatmap(const char *path, const so_heatmap *h, const so_plot_opts *opts, so_error *err)
{
    const char *where = path ? path : "(plot)";
    int rc = check(where, h, err);
    if (rc) return rc;
    const int nx = h->nx, ny = h->ny;
    hm_layout L;
    memset(&L, 0, sizeof L);
    rc = colour_range(h, where, &L.lo, &L.hi, err);
    if (rc) return rc;
    double *ex = malloc(sizeof *ex * (size_t)(nx + 1)), *ey = malloc(sizeof *ey * (size_t)(ny + 1));
    if (!ex || !ey) {
        free(ex);
        free(ey);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    edges(h->x, nx, ex);
    edges(h->y, ny, ey);

    int width = opts && opts->width > 0 ? opts->width : DEFAULT_WIDTH;
    int height = opts && opts->height > 0 ? opts->height : DEFAULT_HEIGHT;
    double fs = opts && opts->font_scale > 0 ? opts->font_scale : 1.0;
    const char *title = h->title && *h->title ? h->title : (opts && opts->title ? opts->title : NULL);
    so_plot_ctx c;
    rc = so_plot_begin(&c, path, width, height, fs, err);
    if (rc) {
        free(ex);
        free(ey);
        return rc;
    }
    layout(h, &c, title != NULL, &L);
    set_colour_map();
    plvpor(L.left, L.right, L.bottom, L.top);
    plwind(ex[0], ex[nx], ey[0], ey[ny]);
    draw_cells(h, ex, ey, &L);
    draw_contours(h, &L);
    for (int m = 0; m < h->nmarks; m++) draw_mark(h->marks[m].x, h->marks[m].y, h->marks[m].symbol, 1.3);
    draw_axes(h);
    draw_colour_bar(h, &L);
    draw_legend(h, &L);
    if (title) so_plot_title(title, 0.5 * (L.left + L.right), 1.0 - 2.0 * L.cy, fs);
    free(ex);
    free(ey);
    return so_plot_end(&c, 1, err);
}
