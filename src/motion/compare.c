/* Comparing two motion tables: matched columns, B interpolated to A's
 * times, RMS and largest differences and the correlation over a window. */
#include "swingopt/compare.h"
#include "swingopt/plot.h"
#include "swingopt/prepare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void so_compare_result_free(so_compare_result *r)
{
    if (!r) return;
    free(r->col);
    free(r->t);
    free(r->a);
    free(r->b);
    memset(r, 0, sizeof *r);
}

static void list_columns(const so_motion *mo, char *out, size_t n)
{
    out[0] = '\0';
    for (int c = 1; c < mo->ncol; c++) {
        size_t len = strlen(out);
        if (len + strlen(mo->label[c]) + 6 >= n) {
            if (len + 5 < n) strcat(out, " ...");
            return;
        }
        snprintf(out + len, n - len, "%s%s", c > 1 ? " " : "", mo->label[c]);
    }
}

static const char *unit_of(so_label_kind k, int angle, int rot)
{
    switch (k) {
    case SO_LABEL_VALUE: return angle ? "deg" : "m";
    case SO_LABEL_SPEED: return angle ? "deg/s" : "m/s";
    case SO_LABEL_ACCEL: return angle ? "deg/s^2" : "m/s^2";
    case SO_LABEL_FORCE: return rot ? "N m" : "N";
    default: return "";
    }
}

/* Is this column's name in the comma list? */
static int in_list(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = list; *p;) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && !strncmp(p, name, n)) return 1;
        if (!e) break;
        p = e + 1;
    }
    return 0;
}

/* Pairs (column of A, column of B) with the same key and kind. */
static int match_columns(const so_motion *A, const so_motion *B, char side, int *pa, int *pb)
{
    int a3 = so_motion_uses_3d_names(A), b3 = so_motion_uses_3d_names(B), np = 0;
    char ka[512], kb[512];
    for (int c = 1; c < A->ncol; c++) {
        so_label_kind k = so_label_key(A->label[c], side, a3, ka, sizeof ka);
        if (k == SO_LABEL_OTHER) continue;
        for (int d = 1; d < B->ncol; d++) {
            if (so_label_key(B->label[d], side, b3, kb, sizeof kb) != k || strcmp(ka, kb))
                continue;
            pa[np] = c;
            pb[np++] = d;
            break;
        }
    }
    return np;
}

static double scale_of(const so_motion *mo, int angle)
{
    return angle && !mo->in_degrees ? 180.0 / M_PI : 1.0;
}

/* The column pairs compared (pa[k] in A, pb[k] in B): all matched pairs,
 * or those o->columns names (each name must be one of a pair). */
static int select_columns(const so_motion *A, const so_motion *B, const so_compare_opts *o,
                          char side, int *pa, int *pb, int *npair, so_error *err)
{
    int np = match_columns(A, B, side, pa, pb);
    if (np == 0) {
        char la[1024], lb[1024];
        list_columns(A, la, sizeof la);
        list_columns(B, lb, sizeof lb);
        return so_error_set(err, SO_EINPUT, "%s and %s have no column in common (side %c; "
                            "A: %s; B: %s)", A->path, B->path, side, la, lb);
    }
    if (o->columns && *o->columns) {
        char buf[2048];
        snprintf(buf, sizeof buf, "%s", o->columns);
        char *save = NULL;
        for (char *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
            int found = 0;
            for (int k = 0; k < np && !found; k++)
                found = !strcmp(A->label[pa[k]], w) || !strcmp(B->label[pb[k]], w);
            if (!found) {
                int ia = so_motion_column(A, w), ib = so_motion_column(B, w);
                return so_error_set(err, SO_EINPUT, "column '%s': %s", w,
                                    ia > 0 || ib > 0 ? "it has no matching column in the other "
                                    "file" : "in neither file");
            }
        }
        int m = 0;
        for (int k = 0; k < np; k++)
            if (in_list(o->columns, A->label[pa[k]]) || in_list(o->columns, B->label[pb[k]])) {
                pa[m] = pa[k];
                pb[m++] = pb[k];
            }
        np = m;
    }
    *npair = np;
    return SO_OK;
}

/* The rows of A compared: inside the window (o->from..o->to, else the
 * common time range) and inside B's time range (to 1 % of B's step);
 * they are consecutive, as time increases: first, first + 1, ... */
static int time_window(const so_motion *A, const so_motion *B, const so_compare_opts *o, int *pfirst,
                       int *pn, so_error *err)
{
    double ta0 = so_motion_get(A, 0, 0), ta1 = so_motion_get(A, A->nrow - 1, 0);
    double tb0 = so_motion_get(B, 0, 0), tb1 = so_motion_get(B, B->nrow - 1, 0);
    double tol = 0.01 * (tb1 - tb0) / (B->nrow - 1);
    double w0 = o->has_from ? o->from : fmax(ta0, tb0);
    double w1 = o->has_to ? o->to : fmin(ta1, tb1);
    if (!(w1 > w0))
        return so_error_set(err, SO_EINPUT, "time window %g to %g s is empty (%s: %g to %g s, "
                            "%s: %g to %g s)", w0, w1, A->path, ta0, ta1, B->path, tb0, tb1);
    int first = -1, n = 0;
    for (int k = 0; k < A->nrow; k++) {
        double t = so_motion_get(A, k, 0);
        if (t >= w0 && t <= w1 && t >= tb0 - tol && t <= tb1 + tol) {
            if (first < 0) first = k;
            n++;
        }
    }
    if (n < 2)
        return so_error_set(err, SO_EINPUT, "time window %g to %g s holds %d row%s of %s inside "
                            "the time range of %s (%g to %g s); A covers %g to %g s", w0, w1, n,
                            n == 1 ? "" : "s", A->path, B->path, tb0, tb1, ta0, ta1);
    *pfirst = first;
    *pn = n;
    return SO_OK;
}

/* One column pair: A's values at its rows, B's spline through them (tb:
 * B's times, yb: room for B's column), and the statistics. */
static int compare_column(const so_motion *A, const so_motion *B, int ia, int ib, char side,
                          int first, const double *tb, double *yb, so_compare_result *r, int c,
                          so_error *err)
{
    const int n = r->n;
    const double tb0 = tb[0], tb1 = tb[B->nrow - 1];
    so_compare_column *cc = &r->col[c];
    snprintf(cc->name_a, sizeof cc->name_a, "%s", A->label[ia]);
    snprintf(cc->name_b, sizeof cc->name_b, "%s", B->label[ib]);
    cc->kind = so_label_key(A->label[ia], side, so_motion_uses_3d_names(A), cc->key, sizeof cc->key);
    int rot = so_label_is_angle(cc->key);
    cc->angle = rot && cc->kind != SO_LABEL_FORCE;
    cc->unit = unit_of(cc->kind, cc->angle, rot);
    double sa = scale_of(A, cc->angle), sb = scale_of(B, cc->angle);
    for (int k = 0; k < B->nrow; k++) yb[k] = so_motion_get(B, k, ib) * sb;
    so_spline sp;
    int rc = so_spline_interp(&sp, B->nrow, tb, yb, err);
    if (rc) return rc;
    double *a = r->a + (size_t)c * n, *b = r->b + (size_t)c * n;
    double saa = 0, sbb = 0, sdd = 0, ma = 0, mb = 0;
    cc->max_diff = -1;
    for (int k = 0; k < n; k++) {
        double t = r->t[k];
        a[k] = so_motion_get(A, first + k, ia) * sa;
        so_spline_eval(&sp, fmin(fmax(t, tb0), tb1), &b[k], NULL, NULL);
        double d = a[k] - b[k];
        saa += a[k] * a[k]; sbb += b[k] * b[k]; sdd += d * d;
        ma += a[k]; mb += b[k];
        if (fabs(d) > cc->max_diff) { cc->max_diff = fabs(d); cc->t_max_diff = t; }
    }
    so_spline_free(&sp);
    cc->rms_a = sqrt(saa / n);
    cc->rms_b = sqrt(sbb / n);
    cc->rms_diff = sqrt(sdd / n);
    ma /= n; mb /= n;
    double cab = 0, caa = 0, cbb = 0;
    for (int k = 0; k < n; k++) {
        cab += (a[k] - ma) * (b[k] - mb);
        caa += (a[k] - ma) * (a[k] - ma);
        cbb += (b[k] - mb) * (b[k] - mb);
    }
    cc->corr = caa > 0 && cbb > 0 ? cab / sqrt(caa * cbb) : NAN;
    return SO_OK;
}

/* Stages: the column pairs, the time window, then each pair compared. */
int so_compare(const so_motion *A, const so_motion *B, const so_compare_opts *o,
               so_compare_result *r, so_error *err)
{
    static const so_compare_opts defaults = {0};
    if (!o) o = &defaults;
    memset(r, 0, sizeof *r);
    char side = o->side == 'l' ? 'l' : 'r';
    if (A->nrow < 2) return so_error_set(err, SO_EINPUT, "%s: %d rows, at least 2 needed",
                                         A->path, A->nrow);
    if (B->nrow < 4) return so_error_set(err, SO_EINPUT, "%s: %d rows, at least 4 needed to "
                                         "interpolate", B->path, B->nrow);
    int *pa = malloc((size_t)A->ncol * sizeof *pa), *pb = malloc((size_t)A->ncol * sizeof *pb);
    if (!pa || !pb) { free(pa); free(pb); return so_error_set(err, SO_EENV, "out of memory"); }
    int np = 0, first = 0, n = 0;
    int rc = select_columns(A, B, o, side, pa, pb, &np, err);
    if (!rc) rc = time_window(A, B, o, &first, &n, err);
    if (rc) goto fail;
    r->n = n;
    r->ncol = np;
    r->col = calloc((size_t)np, sizeof *r->col);
    r->t = malloc((size_t)n * sizeof *r->t);
    r->a = malloc((size_t)n * np * sizeof *r->a);
    r->b = malloc((size_t)n * np * sizeof *r->b);
    double *tb = malloc((size_t)B->nrow * sizeof *tb), *yb = malloc((size_t)B->nrow * sizeof *yb);
    if (!r->col || !r->t || !r->a || !r->b || !tb || !yb) {
        free(tb); free(yb);
        rc = so_error_set(err, SO_EENV, "out of memory");
        goto fail;
    }
    for (int k = 0; k < n; k++) r->t[k] = so_motion_get(A, first + k, 0);
    r->t0 = r->t[0];
    r->t1 = r->t[n - 1];
    for (int k = 0; k < B->nrow; k++) tb[k] = so_motion_get(B, k, 0);
    for (int c = 0; c < np && !rc; c++)
        rc = compare_column(A, B, pa[c], pb[c], side, first, tb, yb, r, c, err);
    free(tb);
    free(yb);
    if (rc) goto fail;
    free(pa);
    free(pb);
    return SO_OK;
fail:
    free(pa);
    free(pb);
    so_compare_result_free(r);
    return rc;
}

int so_compare_plot(const char *path, const so_compare_result *r, const char *label_a,
                    const char *label_b, so_error *err)
{
    /* so_plot_panels draws at most 12 panels: the first 12 columns */
    int np = r->ncol < 12 ? r->ncol : 12;
    so_plot_panel *p = calloc((size_t)np, sizeof *p);
    so_plot_line *l = calloc((size_t)np * 2, sizeof *l);
    char (*yl)[300] = calloc((size_t)np, sizeof *yl);
    char (*ti)[600] = calloc((size_t)np, sizeof *ti);
    if (!p || !l || !yl || !ti) {
        free(p); free(l); free(yl); free(ti);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    for (int c = 0; c < np; c++) {
        const so_compare_column *cc = &r->col[c];
        l[2 * c] = (so_plot_line){r->t, r->a + (size_t)c * r->n, r->n, label_a, 0, 0};
        l[2 * c + 1] = (so_plot_line){r->t, r->b + (size_t)c * r->n, r->n, label_b, 1, 0};
        /* generalized forces: a force (N) along a translation, a moment
         * (N m) about a rotation */
        if (!strcmp(cc->unit, "N") || !strcmp(cc->unit, "N m")) {
            so_plot_force_label(yl[c], sizeof yl[c], cc->key, !strcmp(cc->unit, "N m"));
        } else {
            snprintf(yl[c], sizeof yl[c], "%s%s%s%s", cc->key, cc->unit[0] ? " (" : "", cc->unit,
                     cc->unit[0] ? ")" : "");
            for (char *u = yl[c]; *u; u++)
                if (*u == '_') *u = ' ';
        }
        snprintf(ti[c], sizeof ti[c], "%s: RMS diff %.3g %s (%.0f %%), r %.3f", cc->name_b,
                 cc->rms_diff, cc->unit, cc->rms_b > 0 ? 100.0 * cc->rms_diff / cc->rms_b : NAN,
                 cc->corr);
        p[c] = (so_plot_panel){ti[c], "time (s)", yl[c], &l[2 * c], 2, c == 0, 0, 0};
    }
    so_plot_opts po = {0};
    po.width = 1000;
    po.font_scale = 0.7;
    po.height = 120 + 260 * (np < 8 ? np : 8);
    int rc = so_plot_panels(path, p, np, &po, err);
    free(p); free(l); free(yl); free(ti);
    return rc;
}
