/* Line plots: generic stacked panels, and the lab's torque and joint-angle
 * figures from motion tables. */
#include "swingopt/plot.h"
#include "plot_priv.h"
#include "swingopt/swing.h"

#include <plplot.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_WIDTH 1200
#define DEFAULT_HEIGHT 900
#define MAX_LEGEND 32

static const char *const default_coords[3] = {"hip_angle", "knee_angle", "ankle_angle"};

/* Finite range of v[0..n-1]; returns 0 if there is none. */
static int range_of(const double *v, int n, double *lo, double *hi)
{
    int any = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(v[i])) continue;
        if (!any || v[i] < *lo) *lo = v[i];
        if (!any || v[i] > *hi) *hi = v[i];
        any = 1;
    }
    return any;
}

static void pad_range(double *lo, double *hi, double frac)
{
    double span = *hi - *lo;
    if (!(span > 1e-12 * fmax(1.0, fmax(fabs(*lo), fabs(*hi))))) {
        double d = fmax(1.0, 0.1 * fabs(*lo));
        *lo -= d;
        *hi += d;
        return;
    }
    *lo -= frac * span;
    *hi += frac * span;
}

static int check_panels(const char *path, const so_plot_panel *p, int np, so_error *err)
{
    if (!p || np < 1) return so_error_set(err, SO_EINPUT, "%s: nothing to plot", path);
    if (np > 12) return so_error_set(err, SO_EINPUT, "%s: %d panels, at most 12", path, np);
    int drawable = 0;
    for (int k = 0; k < np; k++) {
        if (p[k].nseries < 0 || (p[k].nseries > 0 && !p[k].series))
            return so_error_set(err, SO_EINPUT, "%s: panel %d: bad series list", path, k + 1);
        for (int i = 0; i < p[k].nseries; i++) {
            const so_plot_line *s = &p[k].series[i];
            if (s->n < 0 || (s->n > 0 && (!s->x || !s->y)))
                return so_error_set(err, SO_EINPUT, "%s: panel %d series %d: no data", path,
                                    k + 1, i + 1);
            double lo = 0, hi = 0;
            if (range_of(s->x, s->n, &lo, &hi) && range_of(s->y, s->n, &lo, &hi)) drawable = 1;
        }
    }
    if (!drawable)
        return so_error_set(err, SO_EINPUT, "%s: no finite data points to plot", path);
    return SO_OK;
}

typedef struct legend_entry {
    char text[256];
    int style;
    double width;
} legend_entry;

static int collect_legend(const so_plot_panel *p, int np, legend_entry *e)
{
    int n = 0;
    for (int k = 0; k < np; k++) {
        if (!p[k].legend) continue;
        for (int i = 0; i < p[k].nseries; i++) {
            const so_plot_line *s = &p[k].series[i];
            if (!s->label || !*s->label) continue;
            int style = s->style >= 0 ? s->style : i;
            int dup = 0;
            char text[256];
            so_plot_text(text, sizeof text, s->label);
            for (int j = 0; j < n && !dup; j++)
                dup = e[j].style == style && !strcmp(e[j].text, text);
            if (dup || n == MAX_LEGEND) continue;
            memcpy(e[n].text, text, sizeof text);
            e[n].style = style;
            e[n].width = s->width > 0 ? s->width : 2.0;
            n++;
        }
    }
    return n;
}

/* Layout of the figure legend: a centred block of ncol columns.  PLplot's
 * own pllegend sizes text with Hershey metrics, which under-estimates the
 * cairo fonts, so the block is laid out here from an estimate of the text
 * width (0.62 character heights per character, generous for sans fonts). */
typedef struct legend_layout {
    int ncol, nrow;
    double sample, gap, colw;  /* fractions of the page width */
} legend_layout;

static legend_layout legend_plan(const legend_entry *e, int n, double avail, double cx)
{
    legend_layout L = {0};
    if (n <= 0) return L;
    size_t longest = 1;
    for (int i = 0; i < n; i++) {
        size_t len = strlen(e[i].text);
        if (len > longest) longest = len;
    }
    L.sample = 3.5 * cx;
    L.gap = 0.8 * cx;
    L.colw = L.sample + L.gap + 0.62 * cx * (double)longest + 2.5 * cx;
    L.ncol = n < 4 ? n : 4;
    while (L.ncol > 1 && L.ncol * L.colw > avail) L.ncol--;
    L.nrow = (n + L.ncol - 1) / L.ncol;
    return L;
}

/* Draw inside the band [left,right] x [y0,y1] of the page. */
static void draw_legend(const legend_entry *e, int n, const legend_layout *L, double left,
                        double right, double y0, double y1)
{
    plvpor(left, right, y0, y1);
    const double W = right - left;
    plwind(0.0, W, 0.0, 1.0);
    const double used = fmin(W, L->ncol * L->colw);
    const double x0 = 0.5 * (W - used);
    for (int i = 0; i < n; i++) {
        const int r = i / L->ncol, c = i % L->ncol;
        const double x = x0 + c * L->colw, y = 1.0 - (r + 0.5) / L->nrow;
        const double lx[2] = {x, x + L->sample}, ly[2] = {y, y};
        so_plot_pen(e[i].style, e[i].width);
        plline(2, lx, ly);
        pllsty(1);
        plwidth(1.0);
        plcol0(SO_PLOT_COL_FG);
        plptex(x + L->sample + L->gap, y, 1.0, 0.0, 0.0, e[i].text);
    }
}

/* Widens lo..hi (when *any, else sets it) to the finite x (or y) ranges
 * of n series; *any set when one had a finite value. */
static void series_range(const so_plot_line *s, int n, int use_y, int *any, double *xlo, double *xhi)
{
    for (int i = 0; i < n; i++) {
        double lo = 0, hi = 0;
        if (!range_of(use_y ? s[i].y : s[i].x, s[i].n, &lo, &hi)) continue;
        if (!*any || lo < *xlo) *xlo = lo;
        if (!*any || hi > *xhi) *xhi = hi;
        *any = 1;
    }
}

/* Layout in normalised page coordinates, in units of the character height
 * so it holds for any page size. */
typedef struct panels_layout {
    double cx, cy, fs;
    double title_h, left, right, legend_h, bottom, top, gap, ph;
    double xlo, xhi; /* the common x range */
    legend_layout lay;
} panels_layout;

static void panels_layout_of(const so_plot_panel *panels, int npanel, const so_plot_ctx *c,
                             int has_title, const legend_entry *leg, int nleg, panels_layout *L)
{
    const double cx = c->ch_x, cy = c->ch_y;
    L->cx = cx;
    L->cy = cy;
    int any_ptitle = 0;
    for (int k = 1; k < npanel; k++) any_ptitle |= panels[k].title && *panels[k].title;
    L->title_h = has_title ? 2.6 * cy : 0.0;
    L->left = 9.0 * cx;
    L->right = 1.0 - 3.0 * cx;
    L->lay = legend_plan(leg, nleg, L->right - L->left, cx);
    L->legend_h = nleg ? L->lay.nrow * 1.9 * cy + 0.6 * cy : 0.0;
    L->bottom = 4.8 * cy;
    L->top = 1.0 - 1.2 * cy - L->title_h - L->legend_h;
    if (panels[0].title && *panels[0].title) L->top -= 1.8 * cy;
    L->gap = (any_ptitle ? 3.2 : 1.4) * cy;
    L->ph = (L->top - L->bottom - L->gap * (npanel - 1)) / npanel;
}

/* The power of ten, a multiple of 3, that brings a panel whose largest
 * |y| is amax into [1, 1000) when PLplot would otherwise write its own
 * "(x10^e)" above the axis (where it runs into the panel above and the
 * label): below 0.1 or from 1e4 on.  0: no scaling. */
int so_plot_y_exponent(double amax)
{
    if (!(amax > 0) || !isfinite(amax) || (amax >= 0.1 && amax < 1e4)) return 0;
    return 3 * (int)floor(log10(amax) / 3.0);
}

void so_plot_force_label(char *dst, size_t n, const char *coord, int rotation)
{
    if (!n) return;
    snprintf(dst, n, "%s %s", coord ? coord : "", rotation ? "moment (N m)" : "force (N)");
    for (char *u = dst; *u; u++)
        if (*u == '_') *u = ' ';
}

/* Label text for PLplot (escaped) with the panel's scale 10^e put into the
 * unit: "hip error (deg)" -> "hip error (10^-3 deg)", or appended when
 * the label has no unit in parentheses. */
void so_plot_scaled_label(char *dst, size_t n, const char *label, int e)
{
    char esc[1024];
    so_plot_text(esc, sizeof esc, label);
    if (!e) {
        snprintf(dst, n, "%s", esc);
        return;
    }
    const size_t len = strlen(esc);
    const char *open = strrchr(esc, '(');
    /* the exponent's sign as a real minus (U+2212): a hyphen is lost at
     * superscript size */
    char pw[32];
    snprintf(pw, sizeof pw, "10#u%s%d#d", e < 0 ? "\xe2\x88\x92" : "", e < 0 ? -e : e);
    if (open && len && esc[len - 1] == ')')
        snprintf(dst, n, "%.*s%s %s", (int)(open - esc + 1), esc, pw, open + 1);
    else
        snprintf(dst, n, "%s (%s)", esc, pw);
}

/* Text length estimate for the cairo sans font: 0.8 character heights per
 * character (measured: "ankle angle (deg)" is 0.78 per character). */
#define TEXT_WIDTH_PER_CHAR 0.8

/* Characters of PLplot text as drawn: escapes (#u, #d, ##) and UTF-8
 * continuation bytes not counted. */
static size_t visible_len(const char *t, size_t n)
{
    size_t v = 0;
    for (size_t i = 0; i < n; i++) {
        if (t[i] == '#' && i + 1 < n) { i++; if (t[i] == '#') v++; continue; }
        if (((unsigned char)t[i] & 0xc0) != 0x80) v++;
    }
    return v;
}

/* A y label along the left of the current viewport that never runs past
 * its panel (height ph, page fraction): one line if it fits, else two
 * lines split at the space nearest the middle, shrunk if they still do
 * not fit (one line shrunk when there is no space to split at). */
static void draw_ylabel(const char *text, double ph, double cy, double fs)
{
    const size_t len = strlen(text), vis = visible_len(text, len);
    const double room = 0.95 * ph, per = TEXT_WIDTH_PER_CHAR * cy;
    if (per * (double)vis <= room) {
        plmtex("l", 5.6, 0.5, 0.5, text);
        return;
    }
    /* the split: a space outside PLplot escapes, nearest the middle */
    size_t best = 0;
    int depth = 0;
    for (size_t i = 0; i < len; i++) {
        if (text[i] == '#' && i + 1 < len && (text[i + 1] == 'u' || text[i + 1] == 'd')) depth ^= 1;
        if (text[i] != ' ' || depth) continue;
        const double d = fabs((double)i - 0.5 * (double)len), db = fabs((double)best - 0.5 * (double)len);
        if (!best || d < db) best = i;
    }
    const size_t va = visible_len(text, best), vb = best ? visible_len(text + best + 1, len - best - 1) : vis;
    const size_t longest = best ? (va > vb ? va : vb) : vis;
    /* two lines, shrunk if even they are too long */
    const double shrink = fmin(1.0, fmax(0.5, room / (per * (double)longest)));
    if (shrink < 1.0) plschr(0.0, fs * shrink);
    if (best) {
        char a[1024];
        snprintf(a, sizeof a, "%.*s", (int)best, text);
        plmtex("l", 7.6 / shrink, 0.5, 0.5, a);
        plmtex("l", 5.6 / shrink, 0.5, 0.5, text + best + 1);
    } else {
        plmtex("l", 5.6 / shrink, 0.5, 0.5, text);
    }
    if (shrink < 1.0) plschr(0.0, fs);
}

/* Panel k: its y range, grid, series, frame and labels (the x axis and
 * label on the last panel only).  Values too small or too large for plain
 * tick labels are drawn scaled by a power of ten named in the y label. */
static void draw_panel(const so_plot_panel *p, int k, int last, const panels_layout *L)
{
    const double cy = L->cy, ph = L->ph, fs = L->fs, xlo = L->xlo, xhi = L->xhi;
    const double y1 = L->top - k * (ph + L->gap), y0 = y1 - ph;
    double ylo = 0, yhi = 0;
    if (p->ymin < p->ymax) {
        ylo = p->ymin;
        yhi = p->ymax;
    } else {
        int any = 0;
        series_range(p->series, p->nseries, 1, &any, &ylo, &yhi);
        if (!any) { ylo = -1; yhi = 1; }
        pad_range(&ylo, &yhi, 0.06);
    }
    const int e = so_plot_y_exponent(fmax(fabs(ylo), fabs(yhi)));
    const double scale = pow(10.0, -e);
    plvpor(L->left, L->right, y0, y1);
    plwind(xlo, xhi, scale * ylo, scale * yhi);

    /* Grid under the data, light grey; zero line a little darker. */
    plcol0(SO_PLOT_COL_GRID);
    pllsty(1);
    plwidth(1.0);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    if (ylo < 0 && yhi > 0) {
        const double zx[2] = {xlo, xhi}, zy[2] = {0.0, 0.0};
        plwidth(2.0);
        plline(2, zx, zy);
    }
    for (int i = 0; i < p->nseries; i++) {
        const so_plot_line *s = &p->series[i];
        so_plot_pen(s->style >= 0 ? s->style : i, s->width);
        double *ys = e && s->n > 0 ? malloc((size_t)s->n * sizeof *ys) : NULL;
        if (ys) {
            for (int j = 0; j < s->n; j++) ys[j] = scale * s->y[j];
            so_plot_polyline(s->x, ys, s->n);
            free(ys);
        } else if (!e) {
            so_plot_polyline(s->x, s->y, s->n);
        }
    }
    pllsty(1);
    plwidth(1.0);
    plcol0(SO_PLOT_COL_FG);
    plbox(last ? "bcnst" : "bcst", 0.0, 0, "bcnstv", 0.0, 0);
    char buf[1100];
    if (p->ylabel && *p->ylabel) {
        so_plot_scaled_label(buf, sizeof buf, p->ylabel, e);
        draw_ylabel(buf, ph, cy, fs);
    }
    if (p->title && *p->title) {
        so_plot_text(buf, sizeof buf, p->title);
        plmtex("t", 0.9, 0.5, 0.5, buf);
    }
    if (last && p->xlabel && *p->xlabel) {
        so_plot_text(buf, sizeof buf, p->xlabel);
        plmtex("b", 3.2, 0.5, 0.5, buf);
    }
}

/* Stages: check, the common x range, the legend entries, the layout, each
 * panel, the legend and the title. */
int so_plot_panels(const char *path, const so_plot_panel *panels, int npanel,
                   const so_plot_opts *opts, so_error *err)
{
    int rc = check_panels(path ? path : "(plot)", panels, npanel, err);
    if (rc) return rc;
    int width = opts && opts->width > 0 ? opts->width : DEFAULT_WIDTH;
    int height = opts && opts->height > 0 ? opts->height : DEFAULT_HEIGHT;
    panels_layout L;
    memset(&L, 0, sizeof L);
    L.fs = opts && opts->font_scale > 0 ? opts->font_scale : 1.0;
    const char *title = opts && opts->title && *opts->title ? opts->title : NULL;

    int anyx = 0;
    for (int k = 0; k < npanel; k++)
        series_range(panels[k].series, panels[k].nseries, 0, &anyx, &L.xlo, &L.xhi);
    if (!(L.xhi > L.xlo)) pad_range(&L.xlo, &L.xhi, 0.0);

    legend_entry *leg = calloc(MAX_LEGEND, sizeof *leg);
    if (!leg) return so_error_set(err, SO_EENV, "%s: out of memory", path);
    int nleg = collect_legend(panels, npanel, leg);

    so_plot_ctx c;
    rc = so_plot_begin(&c, path, width, height, L.fs, err);
    if (rc) { free(leg); return rc; }
    panels_layout_of(panels, npanel, &c, title != NULL, leg, nleg, &L);
    int ok = 1, fail = SO_OK;
    if (!(L.ph > 4.0 * L.cy)) {
        ok = 0;
        fail = so_error_set(err, SO_EINPUT, "%s: %dx%d is too small for %d panels", path,
                            width, height, npanel);
    }
    for (int k = 0; ok && k < npanel; k++) draw_panel(&panels[k], k, k == npanel - 1, &L);
    if (ok && nleg) {
        const double ltop = 1.0 - 1.2 * L.cy - L.title_h;
        draw_legend(leg, nleg, &L.lay, L.left, L.right, ltop - L.legend_h, ltop);
    }
    if (ok && title)
        so_plot_title(title, 0.5 * (L.left + L.right), 1.0 - 1.2 * L.cy - 0.5 * L.title_h, L.fs);
    free(leg);
    rc = so_plot_end(&c, ok, err);
    return ok ? rc : fail;
}

int so_plot_series(const char *path, const so_plot_line *series, int nseries,
                   const char *xlabel, const char *ylabel, const char *title,
                   const so_plot_opts *opts, so_error *err)
{
    so_plot_panel p = {0};
    p.xlabel = xlabel;
    p.ylabel = ylabel;
    p.series = series;
    p.nseries = nseries;
    p.legend = 1;
    so_plot_opts o = opts ? *opts : (so_plot_opts){0};
    if (title) o.title = title;
    return so_plot_panels(path, &p, 1, &o, err);
}

/* ---- motion tables ---------------------------------------------------- */

static const char *table_name(const so_motion *mo)
{
    return mo->path[0] ? mo->path : (mo->name[0] ? mo->name : "(motion)");
}

static int has_torques(const so_motion *mo)
{
    for (int j = 0; j < mo->ncol; j++) {
        size_t n = strlen(mo->label[j]);
        if (n > 7 && !strcmp(mo->label[j] + n - 7, "_torque")) return 1;
    }
    return 0;
}

so_plot_kind so_plot_kind_for(const so_motion *const *mo, int n, const so_plot_opts *opts)
{
    (void)opts;
    if (n == 1 && mo && mo[0] && has_torques(mo[0])) return SO_PLOT_TORQUES;
    return SO_PLOT_ANGLES;
}

/* Axis text for a coordinate: "hip_angle" -> "hip angle", or with
 * strip_angle "hip"; other names with spaces for underscores. */
static void pretty(char *dst, size_t n, const char *coord, int strip_angle)
{
    snprintf(dst, n, "%s", coord);
    size_t len = strlen(dst);
    if (strip_angle && len > 6 && !strcmp(dst + len - 6, "_angle")) dst[len - 6] = '\0';
    for (char *p = dst; *p; p++)
        if (*p == '_') *p = ' ';
}

static int missing_column(const so_motion *mo, const char *col, const char *what,
                          so_error *err)
{
    char have[600] = "";
    size_t used = 0;
    for (int j = 0; j < mo->ncol; j++) {
        int w = snprintf(have + used, sizeof have - used, "%s%s", j ? " " : "", mo->label[j]);
        if (w < 0 || (size_t)w >= sizeof have - used) {
            snprintf(have + (sizeof have - 5), 5, "...");
            break;
        }
        used += (size_t)w;
    }
    return so_error_set(err, SO_EINPUT, "%s: no column '%s' for a %s plot (columns: %s)",
                        table_name(mo), col, what, have);
}

/* The column of a table holding coordinate column `col` (hip_angle,
 * hip_angle_torque): that label, else the one with the same matching key
 * under OpenSim's names for the right side, then the left (so_label_key:
 * hip_flexion_r, hip_flexion_r_moment of an imported model or an OpenSim
 * file), or -1. */
static int coord_column(const so_motion *mo, const char *col)
{
    int j = so_motion_column(mo, col);
    for (int s = 0; s < 2 && j < 0; s++) {
        const char side = s ? 'l' : 'r';
        const int names3d = so_motion_uses_3d_names(mo);
        char want[300], key[300];
        const so_label_kind kind = so_label_key(col, side, names3d, want, sizeof want);
        for (int c = 0; c < mo->ncol && j < 0; c++)
            if (so_label_key(mo->label[c], side, names3d, key, sizeof key) == kind && !strcmp(key, want))
                j = c;
    }
    return j;
}

int so_plot_motions(const char *path, so_plot_kind kind, const so_motion *const *mo,
                    const char *const *labels, int n, const so_plot_opts *opts,
                    so_error *err)
{
    if (!path || !*path) return so_error_set(err, SO_EINPUT, "plot: no output file given");
    if (!mo || n < 1) return so_error_set(err, SO_EINPUT, "%s: no motion tables to plot", path);
    if (n > MAX_LEGEND)
        return so_error_set(err, SO_EINPUT, "%s: %d tables, at most %d", path, n, MAX_LEGEND);
    for (int i = 0; i < n; i++)
        if (!mo[i] || mo[i]->nrow < 1 || mo[i]->ncol < 2)
            return so_error_set(err, SO_EINPUT, "%s: motion table %d is empty", path, i + 1);
    if (kind == SO_PLOT_AUTO) kind = so_plot_kind_for(mo, n, opts);
    const char *const *coords = opts && opts->coords && opts->ncoords > 0 ? opts->coords
                                                                         : default_coords;
    const int nc = opts && opts->coords && opts->ncoords > 0 ? opts->ncoords : 3;
    if (nc > 12) return so_error_set(err, SO_EINPUT, "%s: %d coordinates, at most 12", path, nc);
    const int torques = kind == SO_PLOT_TORQUES;
    const char *what = torques ? "torque" : "joint-angle";

    /* Find every column before anything is drawn or written. */
    int *tcol = calloc((size_t)n, sizeof *tcol);
    int *ycol = calloc((size_t)n * (size_t)nc, sizeof *ycol);
    if (!tcol || !ycol) {
        free(tcol);
        free(ycol);
        return so_error_set(err, SO_EENV, "%s: out of memory", path);
    }
    int rc = SO_OK;
    for (int i = 0; i < n && !rc; i++) {
        tcol[i] = so_motion_column(mo[i], "time");
        if (tcol[i] < 0) { rc = missing_column(mo[i], "time", what, err); break; }
        for (int k = 0; k < nc && !rc; k++) {
            char col[300];
            snprintf(col, sizeof col, "%s%s", coords[k], torques ? "_torque" : "");
            ycol[i * nc + k] = coord_column(mo[i], col);
            if (ycol[i * nc + k] < 0) rc = missing_column(mo[i], col, what, err);
        }
    }
    if (rc) { free(tcol); free(ycol); return rc; }

    size_t total = 0;
    for (int i = 0; i < n; i++) total += (size_t)mo[i]->nrow * (size_t)(1 + nc);
    double *store = malloc(total * sizeof *store);
    so_plot_line *series = calloc((size_t)n * (size_t)nc, sizeof *series);
    so_plot_panel *panels = calloc((size_t)nc, sizeof *panels);
    char (*ylabels)[160] = calloc((size_t)nc, sizeof *ylabels);
    if (!store || !series || !panels || !ylabels) {
        rc = so_error_set(err, SO_EENV, "%s: out of memory", path);
        goto done;
    }

    double *at = store;
    for (int i = 0; i < n; i++) {
        const so_motion *m = mo[i];
        double *t = at;
        at += m->nrow;
        for (int r = 0; r < m->nrow; r++) t[r] = so_motion_get(m, r, tcol[i]);
        for (int k = 0; k < nc; k++) {
            double *y = at;
            at += m->nrow;
            const int col = ycol[i * nc + k];
            /* Angles are shown in degrees; torques are N m as stored. */
            const double scale = !torques && !m->in_degrees && so_label_is_angle(coords[k])
                                     ? 180.0 / M_PI : 1.0;
            for (int r = 0; r < m->nrow; r++) y[r] = scale * so_motion_get(m, r, col);
            so_plot_line *s = &series[k * n + i];
            s->x = t;
            s->y = y;
            s->n = m->nrow;
            s->label = labels && labels[i] ? labels[i] : (m->name[0] ? m->name : table_name(m));
            s->style = i;
            s->width = i == 0 ? 3.5 : 2.2;
        }
    }
    for (int k = 0; k < nc; k++) {
        char name[100];
        pretty(name, sizeof name, coords[k], torques);
        const int rot = so_label_is_angle(coords[k]);
        if (torques)
            snprintf(ylabels[k], sizeof ylabels[k], "%s %s", name, rot ? "torque (N m)" : "force (N)");
        else
            snprintf(ylabels[k], sizeof ylabels[k], "%s %s", name, rot ? "(deg)" : "(m)");
        panels[k].ylabel = ylabels[k];
        panels[k].xlabel = "time (s)";
        panels[k].series = &series[k * n];
        panels[k].nseries = n;
        panels[k].legend = n > 1;
    }

    so_plot_opts o = opts ? *opts : (so_plot_opts){0};
    char title[512];
    if (!o.title) {
        if (n == 1)
            snprintf(title, sizeof title, "%s: %s", torques ? "Joint torques" : "Joint angles",
                     series[0].label);
        else
            snprintf(title, sizeof title, "%s", torques ? "Joint torques" : "Joint angles");
        o.title = title;
    }
    if (o.width <= 0) o.width = 1000;
    if (o.height <= 0) o.height = nc <= 1 ? 700 : 300 + (nc <= 3 ? 300 : 220) * nc;
    rc = so_plot_panels(path, panels, nc, &o, err);

done:
    free(ylabels);
    free(panels);
    free(series);
    free(store);
    free(tcol);
    free(ycol);
    return rc;
}

int so_plot_torques(const char *path, const so_motion *mo, const so_plot_opts *opts,
                    so_error *err)
{
    return so_plot_motions(path, SO_PLOT_TORQUES, &mo, NULL, 1, opts, err);
}

int so_plot_angles(const char *path, const so_motion *const *mo, const char *const *labels,
                   int n, const so_plot_opts *opts, so_error *err)
{
    return so_plot_motions(path, SO_PLOT_ANGLES, mo, labels, n, opts, err);
}
