/* Stick figures of the swing: stroboscopic side view at equal scales. */
#include "swingopt/stick.h"
#include "plot_priv.h"

#include <plplot.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* See stick.h for how these follow from the calcn geometry. */
const double so_stick_heel_default[3] = {-0.084, -0.049, 0.0};
const double so_stick_toe_default[3] = {0.185, -0.049, 0.0};
const double so_stick_ball_default[3] = {0.095, -0.049, 0.0};

/* Layout in pixels around the plot box. */
#define MARGIN_LEFT 120
#define MARGIN_RIGHT 30
#define MARGIN_BOTTOM 100
#define MARGIN_TOP_TITLE 56
#define MARGIN_TOP_LEGEND 40
#define MARGIN_TOP_CAPTION 30

void so_stick_defaults(so_stick_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width = 1200;
    o->frames = 11;
    o->belt_speed = -1.0;
}

int so_stick_geometry(const so_model *m, so_stick_geom *g, so_error *err)
{
    static const char *const names[4] = {"pelvis", "femur", "tibia", "calcn"};
    /* an imported model's bodies keep their names (femur_r, ..., the foot
     * welded onto talus_r): the body moved by the coordinate of each role */
    static const so_role roles[4] = {SO_ROLE_PELVIS_TILT, SO_ROLE_HIP, SO_ROLE_KNEE, SO_ROLE_ANKLE};
    int idx[4];
    for (int k = 0; k < 4; k++) {
        idx[k] = so_model_body(m, names[k]);
        const int dof = so_model_role_dof(m, roles[k]);
        if (idx[k] < 0 && dof >= 0) idx[k] = m->dof_body[dof];
        if (idx[k] < 0)
            return so_error_set(err, SO_EINPUT,
                                "%s: no body '%s' for the stick figure (it needs pelvis, femur, "
                                "tibia and calcn)", m->source, names[k]);
    }
    g->pelvis = idx[0];
    g->femur = idx[1];
    g->tibia = idx[2];
    g->foot = idx[3];
    memcpy(g->heel, so_stick_heel_default, sizeof g->heel);
    memcpy(g->toe, so_stick_toe_default, sizeof g->toe);
    memcpy(g->ball, so_stick_ball_default, sizeof g->ball);
    return SO_OK;
}

void so_stick_points(const so_model *m, so_data *d, const so_stick_geom *g, const double *q,
                     double pts[SO_STICK_NPOINTS][2])
{
    double p[3];
    so_joint_centre(m, d, q, g->pelvis, p);
    pts[SO_STICK_PELVIS][0] = p[0], pts[SO_STICK_PELVIS][1] = p[1];
    so_joint_centre(m, d, q, g->femur, p);
    pts[SO_STICK_HIP][0] = p[0], pts[SO_STICK_HIP][1] = p[1];
    so_joint_centre(m, d, q, g->tibia, p);
    pts[SO_STICK_KNEE][0] = p[0], pts[SO_STICK_KNEE][1] = p[1];
    so_joint_centre(m, d, q, g->foot, p);
    pts[SO_STICK_ANKLE][0] = p[0], pts[SO_STICK_ANKLE][1] = p[1];
    so_body_point(m, d, q, g->foot, g->heel, p);
    pts[SO_STICK_HEEL][0] = p[0], pts[SO_STICK_HEEL][1] = p[1];
    so_body_point(m, d, q, g->foot, g->ball, p);
    const double bx = p[0], by = p[1];
    pts[SO_STICK_BALL][0] = bx, pts[SO_STICK_BALL][1] = by;
    so_body_point(m, d, q, g->foot, g->toe, p);
    /* the toes bend up at the ball rather than go into the ground */
    if (p[1] < 0.0) {
        const double len = hypot(p[0] - bx, p[1] - by), dir = p[0] >= bx ? 1.0 : -1.0;
        if (by > 0.0 && by < len) p[0] = bx + dir * sqrt(len * len - by * by), p[1] = 0.0;
        else if (by <= 0.0) p[0] = bx + dir * len, p[1] = by;
    }
    pts[SO_STICK_TOE][0] = p[0], pts[SO_STICK_TOE][1] = p[1];
}

double so_stick_lowest(const double pts[SO_STICK_NPOINTS][2])
{
    return fmin(pts[SO_STICK_HEEL][1], fmin(pts[SO_STICK_BALL][1], pts[SO_STICK_TOE][1]));
}

/* The poses of one swing: nf frames at times tf, plus the toe path at the
 * swing's own samples. */
typedef struct stick_track {
    int nf, ns;
    double (*frame)[SO_STICK_NPOINTS][2];
    double *toe_x, *toe_y;
} stick_track;

static void track_free(stick_track *t)
{
    free(t->frame);
    free(t->toe_x);
    free(t->toe_y);
    memset(t, 0, sizeof *t);
}

static int track_build(const so_model *m, so_data *d, const so_stick_geom *g, const so_traj *s,
                       const double *tf, int nf, double t0, double belt, stick_track *t, double *lowest)
{
    memset(t, 0, sizeof *t);
    t->nf = nf;
    t->ns = s->n;
    t->frame = calloc((size_t)nf, sizeof *t->frame);
    t->toe_x = malloc((size_t)s->n * sizeof *t->toe_x);
    t->toe_y = malloc((size_t)s->n * sizeof *t->toe_y);
    double *q = malloc((size_t)m->ndof * sizeof *q);
    if (!t->frame || !t->toe_x || !t->toe_y || !q) {
        free(q);
        track_free(t);
        return -1;
    }
    double pts[SO_STICK_NPOINTS][2];
    *lowest = INFINITY;
    for (int k = 0; k < s->n; k++) {
        so_stick_points(m, d, g, s->q + (size_t)k * s->ndof, pts);
        t->toe_x[k] = pts[SO_STICK_TOE][0] + belt * (s->t[k] - t0);
        t->toe_y[k] = pts[SO_STICK_TOE][1];
        *lowest = fmin(*lowest, so_stick_lowest(pts));
    }
    for (int f = 0; f < nf; f++) {
        so_swing_eval(s, tf[f], q, NULL, NULL);
        so_stick_points(m, d, g, q, t->frame[f]);
        for (int p = 0; p < SO_STICK_NPOINTS; p++) t->frame[f][p][0] += belt * (tf[f] - t0);
    }
    free(q);
    return 0;
}

static void extend(double *lo, double *hi, double v)
{
    if (!isfinite(v)) return;
    if (v < *lo) *lo = v;
    if (v > *hi) *hi = v;
}

static void draw_pose(double p[SO_STICK_NPOINTS][2])
{
    static const int chain[] = {SO_STICK_PELVIS, SO_STICK_HIP, SO_STICK_KNEE, SO_STICK_ANKLE, SO_STICK_HEEL,
                                SO_STICK_BALL,   SO_STICK_TOE, SO_STICK_BALL, SO_STICK_ANKLE};
    const int n = (int)(sizeof chain / sizeof chain[0]);
    double x[10], y[10];
    for (int i = 0; i < n; i++) {
        x[i] = p[chain[i]][0];
        y[i] = p[chain[i]][1];
    }
    so_plot_polyline(x, y, n);
}

/* The arguments a stick figure needs: 1 or 2 swings on the model's
 * coordinates, a sane width and frame count. */
static int check_args(const char *path, const so_model *m, const so_traj *const *sw, int n,
                      const so_stick_opts *o, const so_stick_opts *def, int *width, int *nf,
                      so_error *err)
{
    if (!path || !*path) return so_error_set(err, SO_EINPUT, "stick figure: no output file given");
    if (n < 1 || n > 2 || !sw)
        return so_error_set(err, SO_EINPUT, "%s: a stick figure shows 1 or 2 swings, not %d", path, n);
    for (int i = 0; i < n; i++) {
        if (!sw[i] || sw[i]->n < 2)
            return so_error_set(err, SO_EINPUT, "%s: swing %d has fewer than 2 samples", path, i + 1);
        if (sw[i]->ndof != m->ndof)
            return so_error_set(err, SO_EINPUT, "%s: swing %d has %d coordinates, the model %d", path,
                                i + 1, sw[i]->ndof, m->ndof);
    }
    *width = o->width > 0 ? o->width : def->width;
    *nf = o->frames > 0 ? o->frames : def->frames;
    if (*width < 300 || *width > 20000)
        return so_error_set(err, SO_EINPUT, "%s: width %d out of range (300..20000)", path, *width);
    if (*nf < 2 || *nf > 200)
        return so_error_set(err, SO_EINPUT, "%s: %d frames, use 2..200", path, *nf);
    return SO_OK;
}

/* The belt speed: the caller's, or (when negative) SO_STICK_BELT_SPEED
 * when the pelvis of the first swing barely travels, else 0. */
static double belt_speed(const so_model *m, so_data *d, const so_stick_geom *g, const so_traj *s,
                         double given)
{
    if (given >= 0) return given;
    double a[SO_STICK_NPOINTS][2], b[SO_STICK_NPOINTS][2];
    so_stick_points(m, d, g, s->q, a);
    so_stick_points(m, d, g, s->q + (size_t)(s->n - 1) * s->ndof, b);
    return b[SO_STICK_PELVIS][0] - a[SO_STICK_PELVIS][0] < SO_STICK_BELT_MIN_TRAVEL ? SO_STICK_BELT_SPEED
                                                                                   : 0.0;
}

/* World window: everything drawn, and the ground (y = 0), padded. */
typedef struct stick_win {
    double xlo, xhi, ylo, yhi;
} stick_win;

static int world_window(const stick_track *tr, int n, stick_win *w)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = 0.0, yhi = 0.0;
    for (int i = 0; i < n; i++) {
        for (int f = 0; f < tr[i].nf; f++)
            for (int p = 0; p < SO_STICK_NPOINTS; p++) {
                extend(&xlo, &xhi, tr[i].frame[f][p][0]);
                extend(&ylo, &yhi, tr[i].frame[f][p][1]);
            }
        for (int k = 0; k < tr[i].ns; k++) {
            extend(&xlo, &xhi, tr[i].toe_x[k]);
            extend(&ylo, &yhi, tr[i].toe_y[k]);
        }
    }
    if (!(xhi > xlo) || !(yhi > ylo)) return -1;
    const double padx = 0.04 * (xhi - xlo), pady = 0.06 * (yhi - ylo);
    w->xlo = xlo - padx, w->xhi = xhi + padx, w->ylo = ylo - pady, w->yhi = yhi + pady;
    return 0;
}

/* grid, ground */
static void draw_ground(const stick_win *w)
{
    plcol0(SO_PLOT_COL_GRID);
    pllsty(1);
    plwidth(1.0);
    plbox("g", 0.1, 0, "g", 0.1, 0);
    const double gx[2] = {w->xlo, w->xhi}, gy[2] = {0.0, 0.0};
    plcol0(SO_PLOT_COL_FG);
    plwidth(3.0);
    plline(2, gx, gy);
    plwidth(1.0);
    plschr(0.0, 0.8);
    plptex(w->xlo + 0.01 * (w->xhi - w->xlo), 0.0 - 0.012 * (w->yhi - w->ylo), 1.0, 0.0, 0.0,
           "ground (y = 0)");
    plschr(0.0, 1.0);
}

static const int swing_style[2] = {0, 2};

/* toe paths and poses; the second swing under the first, so the data stays
 * on top; then the frame and axis labels */
static void draw_swings(const stick_track *tr, int n)
{
    for (int i = n - 1; i >= 0; i--) {
        plcol0(so_plot_colour(swing_style[i]));
        pllsty(1);
        plwidth(1.0);
        so_plot_polyline(tr[i].toe_x, tr[i].toe_y, tr[i].ns);
        plwidth(i == 0 ? 2.6 : 2.2);
        for (int f = 0; f < tr[i].nf; f++) draw_pose(tr[i].frame[f]);
    }
    plcol0(SO_PLOT_COL_FG);
    plwidth(1.0);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("b", 3.2, 0.5, 0.5, "forward position x (m)");
    plmtex("l", 4.2, 0.5, 0.5, "height y (m)");
}

/* The page around the box, in pixels: the top margin holds the title, the
 * legend and ncap caption lines. */
typedef struct stick_page {
    double W, H;
    int top, ncap;
    double ch_x;
} stick_page;

/* legend, captions and title in page coordinates */
static void draw_legend(const stick_page *pg, const char *const *labels, int n)
{
    const double W = pg->W, H = pg->H;
    const double ly = 1.0 - (pg->top - pg->ncap * MARGIN_TOP_CAPTION - MARGIN_TOP_LEGEND / 2.0) / H;
    double lx = MARGIN_LEFT / W;
    for (int i = 0; i < n; i++) {
        char lab[200];
        if (labels && labels[i]) so_plot_text(lab, sizeof lab, labels[i]);
        else snprintf(lab, sizeof lab, "swing %d", i + 1);
        const double sx[2] = {lx, lx + 40.0 / W}, sy[2] = {ly, ly};
        plcol0(so_plot_colour(swing_style[i]));
        plwidth(3.0);
        plline(2, sx, sy);
        plwidth(1.0);
        plcol0(SO_PLOT_COL_FG);
        plptex(lx + 50.0 / W, ly, 1.0, 0.0, 0.0, lab);
        lx += (110.0 + 0.8 * pg->ch_x * W * (double)strlen(lab)) / W;
    }
}

static void draw_captions(const stick_page *pg, const char *title, int nf, double t0, double t1,
                          double belt)
{
    const double W = pg->W, H = pg->H;
    char buf[256];
    snprintf(buf, sizeof buf, "%d poses, t = %.3f to %.3f s every %.3f s; thin line: toe path", nf,
             t0, t1, (t1 - t0) / (nf - 1));
    plschr(0.0, 0.85);
    plptex(MARGIN_LEFT / W, 1.0 - (pg->top - (pg->ncap - 0.5) * MARGIN_TOP_CAPTION) / H, 1.0, 0.0, 0.0,
           buf);
    if (belt > 0) {
        snprintf(buf, sizeof buf, "pelvis nearly still: x shifted by %.2f m/s x (t - t0), as if over ground", belt);
        plptex(MARGIN_LEFT / W, 1.0 - (pg->top - 0.5 * MARGIN_TOP_CAPTION) / H, 1.0, 0.0, 0.0, buf);
    }
    plschr(0.0, 1.0);
    if (*title) {
        so_plot_text(buf, sizeof buf, title);
        plschr(0.0, 1.25);
        plptex(0.5, 1.0 - 28.0 / H, 1.0, 0.0, 0.5, buf);
        plschr(0.0, 1.0);
    }
}

/* Draws the figure of the built tracks; fills info on success. */
static int draw_figure(const char *path, const stick_track *tr, int n, const char *const *labels,
                       const so_stick_opts *o, int width, double t0, double t1, double belt,
                       const double lowest[2], so_stick_info *info, so_error *err)
{
    stick_win w;
    if (world_window(tr, n, &w))
        return so_error_set(err, SO_EINPUT, "%s: the swing has no finite extent to draw", path);
    const int nf = tr[0].nf;
    const char *title = o->title ? o->title : "Stick figure of the swing";
    stick_page pg;
    pg.ncap = belt > 0 ? 2 : 1;
    pg.top = (*title ? MARGIN_TOP_TITLE : 12) + MARGIN_TOP_LEGEND + pg.ncap * MARGIN_TOP_CAPTION;
    const double box_w = width - MARGIN_LEFT - MARGIN_RIGHT;
    double hh = box_w * (w.yhi - w.ylo) / (w.xhi - w.xlo) + MARGIN_BOTTOM + pg.top;
    const int height = (int)fmin(6000.0, fmax(320.0, ceil(hh)));

    so_plot_ctx c;
    int rc = so_plot_begin(&c, path, width, height, 1.0, err);
    if (rc) return rc;
    pg.W = width, pg.H = height, pg.ch_x = c.ch_x;
    const double W = width, H = height;
    plvpas(MARGIN_LEFT / W, 1.0 - MARGIN_RIGHT / W, MARGIN_BOTTOM / H, 1.0 - pg.top / H,
           (w.yhi - w.ylo) / (w.xhi - w.xlo));
    plwind(w.xlo, w.xhi, w.ylo, w.yhi);
    PLFLT vx0, vx1, vy0, vy1;
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    draw_ground(&w);
    draw_swings(tr, n);
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    draw_legend(&pg, labels, n);
    draw_captions(&pg, title, nf, t0, t1, belt);
    rc = so_plot_end(&c, 1, err);

    if (!rc && info) {
        memset(info, 0, sizeof *info);
        info->frames = nf;
        info->dt = (t1 - t0) / (nf - 1);
        info->belt_speed = belt;
        info->xmin = w.xlo, info->xmax = w.xhi, info->ymin = w.ylo, info->ymax = w.yhi;
        info->px_per_m_x = (vx1 - vx0) * W / (w.xhi - w.xlo);
        info->px_per_m_y = (vy1 - vy0) * H / (w.yhi - w.ylo);
        info->width = width;
        info->height = height;
        info->lowest_foot[0] = lowest[0];
        info->lowest_foot[1] = lowest[1];
    }
    return rc;
}

/* Stages: check the arguments, the frame times and belt speed, the tracks
 * of each swing, then the figure (draw_figure). */
int so_plot_stick(const char *path, const so_model *m, const so_traj *const *sw,
                  const char *const *labels, int n, const so_stick_opts *o,
                  so_stick_info *info, so_error *err)
{
    so_stick_opts def;
    so_stick_defaults(&def);
    if (!o) o = &def;
    int width = 0, nf = 0;
    int rc = check_args(path, m, sw, n, o, &def, &width, &nf, err);
    if (rc) return rc;
    so_stick_geom g;
    rc = so_stick_geometry(m, &g, err);
    if (rc) return rc;
    if (o->foot_set) {
        memcpy(g.heel, o->heel, sizeof g.heel);
        memcpy(g.toe, o->toe, sizeof g.toe);
    }

    /* Frame times from the first swing. */
    const double t0 = sw[0]->t[0], t1 = sw[0]->t[sw[0]->n - 1];
    double *tf = malloc((size_t)nf * sizeof *tf);
    so_data *d = so_data_create(m);
    stick_track tr[2];
    memset(tr, 0, sizeof tr);
    double lowest[2] = {NAN, NAN};
    if (!tf || !d) {
        free(tf);
        so_data_free(d);
        return so_error_set(err, SO_EENV, "%s: out of memory", path);
    }
    for (int f = 0; f < nf; f++) tf[f] = t0 + (t1 - t0) * f / (nf - 1);
    double belt = belt_speed(m, d, &g, sw[0], o->belt_speed);
    if (!isfinite(belt) || belt > 100)
        rc = so_error_set(err, SO_EINPUT, "%s: belt speed %g m/s out of range", path, belt);
    for (int i = 0; i < n && !rc; i++)
        if (track_build(m, d, &g, sw[i], tf, nf, t0, belt, &tr[i], &lowest[i]))
            rc = so_error_set(err, SO_EENV, "%s: out of memory", path);
    so_data_free(d);
    if (!rc) rc = draw_figure(path, tr, n, labels, o, width, t0, t1, belt, lowest, info, err);
    for (int i = 0; i < n; i++) track_free(&tr[i]);
    free(tf);
    return rc;
}
