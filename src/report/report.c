/* The lab report: report.md and a self-contained report.html written from
 * the JSON summaries of one `swingopt lab` run (src/lab/lab.c).  Every number in
 * the text and the tables is read from those files. */
#include "swingopt/passive.h"
#include "swingopt/report.h"
#include "swingopt/summary.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- growing strings -------------------------------------------------- */

typedef struct sbuf {
    char *s;
    size_t n, cap;
    int oom;
} sbuf;

static void sb_put(sbuf *b, const char *s, size_t n)
{
    if (b->oom) return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->n + n + 1) cap *= 2;
        char *t = realloc(b->s, cap);
        if (!t) { b->oom = 1; return; }
        b->s = t;
        b->cap = cap;
    }
    memcpy(b->s + b->n, s, n);
    b->n += n;
    b->s[b->n] = '\0';
}

static void sb_str(sbuf *b, const char *s) { sb_put(b, s, strlen(s)); }

static void sb_vprintf(sbuf *b, const char *fmt, va_list ap)
{
    char tmp[4096];
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(tmp, sizeof tmp, fmt, aq);
    va_end(aq);
    if (n < 0) return;
    if ((size_t)n < sizeof tmp) { sb_put(b, tmp, (size_t)n); return; }
    char *big = malloc((size_t)n + 1);
    if (!big) { b->oom = 1; return; }
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    sb_put(b, big, (size_t)n);
    free(big);
}

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(b, fmt, ap);
    va_end(ap);
}

/* ---- the document: every block rendered to Markdown and HTML at once -- */

typedef struct doc {
    sbuf md, html;
    const char *dir;
    int in_list;
    int nfig;
    int ncol;                 /* open table's columns, 0 if none */
    char align[16];           /* 'l' or 'r' per column */
} doc;

/* Inline text: `code` and **bold**; the rest literal. */
static void html_inline(sbuf *b, const char *s)
{
    int code = 0, bold = 0;
    for (const char *p = s; *p; p++) {
        if (*p == '`') { sb_str(b, code ? "</code>" : "<code>"); code = !code; continue; }
        if (!code && p[0] == '*' && p[1] == '*') { sb_str(b, bold ? "</b>" : "<b>"); bold = !bold; p++; continue; }
        switch (*p) {
        case '&': sb_str(b, "&amp;"); break;
        case '<': sb_str(b, "&lt;"); break;
        case '>': sb_str(b, "&gt;"); break;
        case '"': sb_str(b, "&quot;"); break;
        default: sb_put(b, p, 1);
        }
    }
    if (code) sb_str(b, "</code>");
    if (bold) sb_str(b, "</b>");
}

static void md_cell(sbuf *b, const char *s)
{
    for (const char *p = s; *p; p++) {
        if (*p == '|') sb_str(b, "\\|");
        else if (*p == '\n') sb_str(b, " ");
        else sb_put(b, p, 1);
    }
}

static void close_list(doc *d)
{
    if (!d->in_list) return;
    sb_str(&d->md, "\n");
    sb_str(&d->html, "</ul>\n");
    d->in_list = 0;
}

static void doc_h(doc *d, int level, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void doc_h(doc *d, int level, const char *fmt, ...)
{
    close_list(d);
    sbuf t = {0};
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&t, fmt, ap);
    va_end(ap);
    const char *text = t.s ? t.s : "";
    for (int i = 0; i < level; i++) sb_str(&d->md, "#");
    sb_printf(&d->md, " %s\n\n", text);
    sb_printf(&d->html, "<h%d>", level);
    html_inline(&d->html, text);
    sb_printf(&d->html, "</h%d>\n", level);
    free(t.s);
}

static void doc_p(doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void doc_p(doc *d, const char *fmt, ...)
{
    close_list(d);
    sbuf t = {0};
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&t, fmt, ap);
    va_end(ap);
    const char *text = t.s ? t.s : "";
    sb_printf(&d->md, "%s\n\n", text);
    sb_str(&d->html, "<p>");
    html_inline(&d->html, text);
    sb_str(&d->html, "</p>\n");
    free(t.s);
}

static void doc_li(doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void doc_li(doc *d, const char *fmt, ...)
{
    if (!d->in_list) {
        sb_str(&d->html, "<ul>\n");
        d->in_list = 1;
    }
    sbuf t = {0};
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&t, fmt, ap);
    va_end(ap);
    const char *text = t.s ? t.s : "";
    sb_printf(&d->md, "- %s\n", text);
    sb_str(&d->html, "<li>");
    html_inline(&d->html, text);
    sb_str(&d->html, "</li>\n");
    free(t.s);
}

/* A table: the header, then rows of the same number of cells.  align: 'l'
 * or 'r' per column; NULL: the first column left (labels), the others right
 * (numbers). */
static void doc_table_al(doc *d, int ncol, const char *const *head, const char *align)
{
    close_list(d);
    d->ncol = ncol;
    for (int c = 0; c < ncol && c < 15; c++)
        d->align[c] = align && align[c] ? align[c] : (c ? 'r' : 'l');
    sb_str(&d->md, "|");
    sb_str(&d->html, "<table>\n<thead><tr>");
    for (int c = 0; c < ncol; c++) {
        sb_str(&d->md, " ");
        md_cell(&d->md, head[c]);
        sb_str(&d->md, " |");
        sb_str(&d->html, d->align[c] == 'r' ? "<th class=\"n\">" : "<th>");
        html_inline(&d->html, head[c]);
        sb_str(&d->html, "</th>");
    }
    sb_str(&d->md, "\n|");
    for (int c = 0; c < ncol; c++) sb_str(&d->md, d->align[c] == 'r' ? " ---: |" : " --- |");
    sb_str(&d->md, "\n");
    sb_str(&d->html, "</tr></thead>\n<tbody>\n");
}

static void doc_table(doc *d, int ncol, const char *const *head) { doc_table_al(d, ncol, head, NULL); }

static void doc_row(doc *d, const char *const *cells)
{
    sb_str(&d->md, "|");
    sb_str(&d->html, "<tr>");
    for (int c = 0; c < d->ncol; c++) {
        sb_str(&d->md, " ");
        md_cell(&d->md, cells[c] ? cells[c] : "");
        sb_str(&d->md, " |");
        sb_str(&d->html, d->align[c] == 'r' ? "<td class=\"n\">" : "<td>");
        html_inline(&d->html, cells[c] ? cells[c] : "");
        sb_str(&d->html, "</td>");
    }
    sb_str(&d->md, "\n");
    sb_str(&d->html, "</tr>\n");
}

static void doc_table_end(doc *d)
{
    sb_str(&d->md, "\n");
    sb_str(&d->html, "</tbody></table>\n");
    d->ncol = 0;
}

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void base64(sbuf *b, const unsigned char *p, size_t n)
{
    char q[4];
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16;
        if (i + 1 < n) v |= (unsigned)p[i + 1] << 8;
        if (i + 2 < n) v |= p[i + 2];
        q[0] = b64[(v >> 18) & 63];
        q[1] = b64[(v >> 12) & 63];
        q[2] = i + 1 < n ? b64[(v >> 6) & 63] : '=';
        q[3] = i + 2 < n ? b64[v & 63] : '=';
        sb_put(b, q, 4);
    }
}

/* A figure from a PNG in the report's directory: linked in Markdown,
 * embedded as a data URI in HTML. */
static void doc_fig(doc *d, const char *file, const char *caption)
{
    close_list(d);
    char path[4300];
    snprintf(path, sizeof path, "%s/%s", d->dir, file);
    size_t n = 0;
    char *png = NULL;
    so_read_file(path, 0, &png, &n, NULL);
    if (!png || n < 8) {
        free(png);
        doc_p(d, "(Plot `%s` is missing: the step that draws it did not finish.)", file);
        return;
    }
    d->nfig++;
    sb_printf(&d->md, "![%s](%s)\n\n*Figure %d. ", caption, file, d->nfig);
    sb_str(&d->md, caption);
    sb_str(&d->md, "*\n\n");
    sb_str(&d->html, "<figure><img alt=\"");
    html_inline(&d->html, caption);
    sb_str(&d->html, "\" src=\"data:image/png;base64,");
    base64(&d->html, (const unsigned char *)png, n);
    sb_printf(&d->html, "\"><figcaption>Figure %d. ", d->nfig);
    html_inline(&d->html, caption);
    sb_str(&d->html, "</figcaption></figure>\n");
    free(png);
}

/* ---- numbers ---------------------------------------------------------- */

/* Formatted numbers live in a ring of buffers owned by the report being
 * written (no state shared between reports), enough for one table row or
 * one sentence. */
typedef struct numring {
    char s[64][48];
    int at;
} numring;

static char *slot(numring *r)
{
    char *s = r->s[r->at];
    r->at = (r->at + 1) % 64;
    return s;
}

/* fixed decimals */
static const char *fx(numring *r, double x, int dec)
{
    char *s = slot(r);
    if (!isfinite(x)) snprintf(s, 48, "n/a");
    else snprintf(s, 48, "%.*f", dec, fabs(x) < 0.5 * pow(10, -dec) ? 0.0 : x);
    return s;
}

/* significant digits (%.3g style, exponent when small) */
static const char *sg(numring *r, double x)
{
    char *s = slot(r);
    if (!isfinite(x)) snprintf(s, 48, "n/a");
    else snprintf(s, 48, "%.3g", x);
    return s;
}

/* signed fixed decimals, "+1.23" */
static const char *sx(numring *r, double x, int dec)
{
    char *s = slot(r);
    if (!isfinite(x)) snprintf(s, 48, "n/a");
    else snprintf(s, 48, "%+.*f", dec, x);
    return s;
}

/* ---- the summaries ---------------------------------------------------- */

typedef struct rep {
    doc d;
    numring nr;
    so_summary *S[SO_LAB_NSTEPS];
    so_summary *lab;
} rep;

static double num(const so_summary *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static double num(const so_summary *s, const char *fmt, ...)
{
    if (!s) return NAN;
    char path[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(path, sizeof path, fmt, ap);
    va_end(ap);
    double x = NAN;
    if (so_summary_get_number(s, path, &x) != 1) return NAN;
    return x;
}

static const char *str(const so_summary *s, const char *path)
{
    const char *v = s ? so_summary_get_string(s, path) : NULL;
    return v ? v : "";
}

static int ok_state(const rep *R, int k)
{
    const char *st = str(R->S[k], "lab_state");
    return !strcmp(st, "ok") || !strcmp(st, "not_converged");
}

/* A line saying a step did not produce a result; 1 if it did not. */
static int step_missing(rep *R, int k)
{
    if (ok_state(R, k)) {
        if (!strcmp(str(R->S[k], "lab_state"), "not_converged"))
            doc_p(&R->d, "**NOT CONVERGED**: %s. The numbers below are those of the best point found.",
                  str(R->S[k], "error")[0] ? str(R->S[k], "error") : str(R->S[k], "note"));
        return 0;
    }
    const char *st = str(R->S[k], "lab_state");
    doc_p(&R->d, "**%s**: step `%s` gave no result%s%s.", !strcmp(st, "skipped") ? "SKIPPED" : "FAILED",
          so_lab_step_name((so_lab_step_id)k), str(R->S[k], "error")[0] ? ": " : "", str(R->S[k], "error"));
    return 1;
}

static const char *const joints[3] = {"hip_angle", "knee_angle", "ankle_angle"};
static const char *const jshort[3] = {"hip", "knee", "ankle"};

/* ---- sections --------------------------------------------------------- */

static void sec_run(rep *R)
{
    doc *d = &R->d;
    const so_summary *D = R->S[SO_LAB_DATA];
    char belt[300];
    snprintf(belt, sizeof belt,
             " (the pelvis stays nearly in place in the data's frame, as on a treadmill; the stick figures shift "
             "every pose forward by %s m/s x (t - t0) so that the poses do not overlap)",
             fx(&R->nr, num(R->S[SO_LAB_PASSIVE], "stick.belt_speed_m_s"), 2));
    doc_h(d, 1, "Swing phase of gait: Simulation Lab 2 report");
    const char *from = str(D, "from");
    if (!strcmp(from, "kinematics"))
        doc_p(d,
              "Data: swing %s of the inverse-kinematics trial `%s` (side %s), cut at toe-off t0 = %s s and heel "
              "strike t1 = %s s where `%s` of `%s` crosses %s N. The whole trial was low-pass filtered (%s, %s Hz, "
              "zero lag; end padding %s, which needs %s s of trial beyond each end of the swing) and "
              "differentiated before the cut; %s rows every %s s, swing duration %s s.",
              fx(&R->nr, num(D, "swing"), 0), str(D, "kinematics"), str(D, "side"), fx(&R->nr, num(D, "t0"), 4),
              fx(&R->nr, num(D, "t1"), 4), str(D, "grf_column"), str(D, "grf"), fx(&R->nr, num(D, "threshold_n"), 0),
              str(D, "smoother"), fx(&R->nr, num(D, "cutoff_hz"), 1), str(D, "pad"),
              fx(&R->nr, num(D, "smoothing_margin_s"), 3), fx(&R->nr, num(D, "rows"), 0),
              fx(&R->nr, num(D, "sample_interval_s"), 5), fx(&R->nr, num(D, "duration_s"), 4));
    else
        doc_p(d, "Data: %s `%s`, %s rows from t0 = %s s to t1 = %s s (swing duration %s s).",
              !strcmp(from, "builtin") ? "the built-in synthetic swing" : "the swing file", str(D, "source"),
              fx(&R->nr, num(D, "rows"), 0), fx(&R->nr, num(D, "t0"), 4), fx(&R->nr, num(D, "t1"), 4), fx(&R->nr, num(D, "duration_s"), 4));
    doc_p(d,
          "Every number below is read from the JSON summaries that this run of `swingopt lab` (swingopt %s) wrote "
          "next to this report; the motion files and plots are in the same directory. Mean forward speed of the "
          "pelvis over the swing: %s m/s%s. Joint angles: hip flexion, knee extension and ankle dorsiflexion are "
          "positive; torques are positive in the same directions.",
          str(R->lab, "version"), fx(&R->nr, num(D, "mean_pelvis_speed_m_s"), 3),
          num(R->S[SO_LAB_PASSIVE], "stick.belt_speed_m_s") > 0 ? belt : "");

    doc_h(d, 2, "Steps of this run");
    static const char *const head[5] = {"step", "status", "time (s)", "summary", "note"};
    doc_table_al(d, 5, head, "llrll");
    for (int k = 0; k < SO_LAB_NSTEPS; k++) {
        char file[128], note[220];
        snprintf(file, sizeof file, "`%s.json`", so_lab_step_name((so_lab_step_id)k));
        const char *msg = str(R->S[k], "error");
        if (!msg[0] && !strcmp(str(R->S[k], "lab_state"), "not_converged")) msg = str(R->S[k], "note");
        snprintf(note, sizeof note, "%.200s%s", msg, strlen(msg) > 200 ? "..." : "");
        const char *st = R->S[k] ? str(R->S[k], "lab_state") : "missing";
        char stb[64];
        snprintf(stb, sizeof stb, strcmp(st, "ok") ? "**%s**" : "%s", st);
        const char *cells[5] = {so_lab_step_title((so_lab_step_id)k), stb,
                                fx(&R->nr, num(R->S[k], "lab_step_seconds"), 3), file, note};
        doc_row(d, cells);
    }
    doc_table_end(d);
    doc_p(d, "All steps together took %s s (wall clock).", fx(&R->nr, num(R->lab, "steps_wall_seconds"), 2));
}

static void sec_model(rep *R)
{
    doc *d = &R->d;
    const so_summary *M = R->S[SO_LAB_MODEL];
    doc_h(d, 2, "1. The model (leg_model.sd)");
    if (step_missing(R, SO_LAB_MODEL)) return;
    doc_p(d,
          "`leg_model.sd` in this directory is the SD/FAST system description used (from `%s`): pelvis on a planar "
          "joint to ground (x, y, rotation), hip, knee and ankle pins about z; total mass %s kg.%s",
          str(M, "source"), fx(&R->nr, num(M, "total_mass_kg"), 2),
          strstr(str(M, "source"), "builtin")
              ? " Its comments derive the femur and tibia entries from Winter (1990) for a 75 kg, 1.77 m subject "
                "and state the Ix, Iy assumptions (Ix = Iz for the long segments, Iy of a cylinder)."
              : "");
    static const char *const head[4] = {"segment", "mass (kg)", "Iz (kg m^2)", "length (m)"};
    static const char *const body[4] = {"pelvis", "femur", "tibia", "calcn"};
    static const char *const seg[4] = {"pelvis_origin_to_hip", "thigh_hip_to_knee", "shank_knee_to_ankle",
                                       "foot_heel_to_toe"};
    static const char *const what[4] = {"pelvis (origin to hip)", "femur (hip to knee)", "tibia (knee to ankle)",
                                        "calcn (heel to toe, drawing)"};
    doc_table(d, 4, head);
    for (int b = 0; b < 4; b++) {
        const char *cells[4] = {what[b], fx(&R->nr, num(M, "bodies.%s.mass_kg", body[b]), 2),
                                fx(&R->nr, num(M, "bodies.%s.Iz_kgm2", body[b]), 4), fx(&R->nr, num(M, "segments_m.%s", seg[b]), 4)};
        doc_row(d, cells);
    }
    doc_table_end(d);
    doc_p(d,
          "Stick-figure foot points (drawing only, calcn frame about its COM): heel (%s, %s) m and toe (%s, %s) m, "
          "i.e. the sole 0.069 m (0.039 H) below the ankle and a 0.269 m (0.152 H) foot, heel 0.05 m behind the "
          "ankle. Standing upright (all q = 0) the pelvis origin is %s m above the sole.",
          fx(&R->nr, num(M, "stick_foot_points_m.heel_x"), 3), fx(&R->nr, num(M, "stick_foot_points_m.heel_y"), 3),
          fx(&R->nr, num(M, "stick_foot_points_m.toe_x"), 3), fx(&R->nr, num(M, "stick_foot_points_m.toe_y"), 3),
          fx(&R->nr, num(M, "segments_m.pelvis_origin_to_sole"), 3));
}

static void sec_torques(rep *R)
{
    doc *d = &R->d;
    const so_summary *I = R->S[SO_LAB_INVERSE];
    doc_h(d, 2, "2. Joint torques from inverse dynamics");
    if (step_missing(R, SO_LAB_INVERSE)) return;
    doc_fig(d, "inv_torques.png", "Hip, knee and ankle torques from inverse dynamics (inv_swing.mot).");
    static const char *const head[6] = {"joint", "max (N m)", "at t (s)", "min (N m)", "at t (s)", "RMS (N m)"};
    doc_table(d, 6, head);
    for (int j = 0; j < 3; j++) {
        const char *cells[6] = {jshort[j], fx(&R->nr, num(I, "max_torque.%s", joints[j]), 2),
                                fx(&R->nr, num(I, "max_torque_time_s.%s", joints[j]), 3),
                                fx(&R->nr, num(I, "min_torque.%s", joints[j]), 2),
                                fx(&R->nr, num(I, "min_torque_time_s.%s", joints[j]), 3),
                                fx(&R->nr, num(I, "torque_rms.%s", joints[j]), 2)};
        doc_row(d, cells);
    }
    doc_table_end(d);
    doc_p(d, "What each torque does (mean torque over the first, middle and last third of the swing):");
    double e[3], mi[3], l[3];
    for (int j = 0; j < 3; j++) {
        e[j] = num(I, "mean_torque_early.%s", joints[j]);
        mi[j] = num(I, "mean_torque_mid.%s", joints[j]);
        l[j] = num(I, "mean_torque_late.%s", joints[j]);
    }
    doc_li(d,
           "**Hip** (%s, %s, %s N m): %s in early swing, %s at the end (down to %s N m at t = %s s). %s",
           sx(&R->nr, e[0], 2), sx(&R->nr, mi[0], 2), sx(&R->nr, l[0], 2), e[0] > 0 ? "flexor" : "extensor", l[0] < 0 ? "extensor" : "flexor",
           fx(&R->nr, num(I, "min_torque.hip_angle"), 2), fx(&R->nr, num(I, "min_torque_time_s.hip_angle"), 3),
           e[0] > 0 && l[0] < 0
               ? "The flexor torque (iliopsoas, rectus femoris) swings the thigh forward after toe-off; the extensor "
                 "torque (hamstrings, gluteus maximus) brakes the thigh and, through the knee, the shank before heel "
                 "strike."
               : "This is not the usual flexor-then-extensor pattern of swing.");
    doc_li(d,
           "**Knee** (%s, %s, %s N m; positive = extensor): %s early, %s late (down to %s N m at t = %s s). %s",
           sx(&R->nr, e[1], 2), sx(&R->nr, mi[1], 2), sx(&R->nr, l[1], 2), e[1] > 0 ? "extensor" : "flexor", l[1] < 0 ? "flexor" : "extensor",
           fx(&R->nr, num(I, "min_torque.knee_angle"), 2), fx(&R->nr, num(I, "min_torque_time_s.knee_angle"), 3),
           l[1] < 0 ? (fabs(mi[1]) < 0.25 * fmax(fabs(e[1]), fabs(l[1]))
                           ? "The late flexor torque (hamstrings) decelerates the extending shank so the knee does not "
                             "snap into hyperextension before heel strike; the small torque in mid swing lets the "
                             "shank swing almost freely."
                           : "The late flexor torque (hamstrings) decelerates the extending shank so the knee does not "
                             "snap into hyperextension before heel strike.")
                    : "There is no late flexor torque braking the shank.");
    doc_li(d,
           "**Ankle** (%s, %s, %s N m; positive = dorsiflexor): RMS only %s N m. %s",
           sx(&R->nr, e[2], 2), sx(&R->nr, mi[2], 2), sx(&R->nr, l[2], 2), fx(&R->nr, num(I, "torque_rms.ankle_angle"), 2),
           (e[2] + mi[2] + l[2]) > 0
               ? "Mostly dorsiflexor (tibialis anterior): it lifts and holds the foot against gravity so the toes "
                 "clear the ground."
               : "Mostly plantarflexor here: the foot's weight is not what dominates.");
    /* dynamic coupling */
    const double at = num(I, "induced_acceleration.at_s");
    if (isfinite(at)) {
        doc_p(d,
              "How a torque at one joint moves the others (dynamic coupling): angular accelerations produced by "
              "1 N m at each joint alone, at t = %s s (mid-swing) with the pelvis held and zero speeds, from the "
              "mass matrix (M_FF^-1):",
              fx(&R->nr, at, 3));
        static const char *const h2[4] = {"1 N m at", "hip (deg/s^2)", "knee (deg/s^2)", "ankle (deg/s^2)"};
        doc_table(d, 4, h2);
        for (int c = 0; c < 3; c++) {
            const char *cells[4] = {jshort[c]};
            for (int r = 0; r < 3; r++)
                cells[1 + r] = fx(&R->nr, num(I, "induced_acceleration.deg_s2_per_Nm.%s.%s", joints[c], joints[r]), 1);
            doc_row(d, cells);
        }
        doc_table_end(d);
        const double hk = num(I, "induced_acceleration.deg_s2_per_Nm.hip_angle.knee_angle");
        const double ha = num(I, "induced_acceleration.deg_s2_per_Nm.hip_angle.ankle_angle");
        const double kh = num(I, "induced_acceleration.deg_s2_per_Nm.knee_angle.hip_angle");
        doc_p(d,
              "A hip flexor torque flexes the hip and %s the knee (%s deg/s^2 per N m) and %s the ankle (%s): the "
              "thigh swings forward and the shank, hanging from the knee, lags behind; a hip extensor torque does "
              "the opposite. A knee extensor torque extends the knee and %s the hip (%s deg/s^2 per N m).",
              hk < 0 ? "flexes" : "extends", fx(&R->nr, hk, 1), ha > 0 ? "dorsiflexes" : "plantarflexes", fx(&R->nr, ha, 1),
              kh > 0 ? "flexes" : "extends", fx(&R->nr, kh, 1));
    }
}

static void sec_pelvis(rep *R)
{
    doc *d = &R->d;
    const so_summary *I = R->S[SO_LAB_INVERSE];
    doc_h(d, 2, "3. The pelvis generalized forces");
    if (!ok_state(R, SO_LAB_INVERSE)) {
        doc_p(d, "No result: the inverse dynamics failed (Section 2).");
        return;
    }
    doc_p(d,
          "`pelvis_tx_torque` and `pelvis_ty_torque` (N) are the horizontal and vertical force, and "
          "`pelvis_rotation_torque` (N m) the moment about the pelvis origin, that must act on the pelvis from "
          "outside the model - the trunk above it and the other (stance) leg through the other hip - to move the "
          "pelvis and swing leg as measured. They are not muscle torques: they are the net external load that the "
          "rest of the body applies to the modelled segments. Check, by Newton and Euler for the whole pelvis-leg "
          "system of mass M = %s kg: the force must equal M (a_G - g), with the centre-of-mass acceleration a_G from "
          "`so_com_motion`, and the moment about the pelvis origin P must equal the sum over the segments of "
          "Iz alpha + (r_i - P) x m_i (a_i - g).",
          fx(&R->nr, num(I, "pelvis_check.total_mass_kg"), 2));
    static const char *const head[5] = {"generalized force", "mean", "largest magnitude", "max discrepancy",
                                        "relative"};
    static const char *const pq[3] = {"pelvis_tx", "pelvis_ty", "pelvis_rotation"};
    static const char *const lab3[3] = {"pelvis_tx_torque (N)", "pelvis_ty_torque (N)",
                                        "pelvis_rotation_torque (N m)"};
    doc_table(d, 5, head);
    double worst_f = 0, worst_m = NAN;
    for (int k = 0; k < 3; k++) {
        double md = num(I, "pelvis_check.max_discrepancy.%s", pq[k]);
        if (k < 2) worst_f = fmax(worst_f, md);
        else worst_m = md;
        const char *cells[5] = {lab3[k], fx(&R->nr, num(I, "pelvis_check.mean.%s", pq[k]), 2),
                                fx(&R->nr, num(I, "pelvis_check.peak_abs.%s", pq[k]), 2), sg(&R->nr, md),
                                sg(&R->nr, num(I, "pelvis_check.relative_discrepancy.%s", pq[k]))};
        doc_row(d, cells);
    }
    doc_table_end(d);
    const double W = num(I, "pelvis_check.weight_N"), fy = num(I, "pelvis_check.mean.pelvis_ty");
    doc_p(d,
          "Largest discrepancy over the %s samples: %s N for the forces and %s N m for the moment - the inverse "
          "dynamics and the Newton-Euler balance agree to rounding, so the pelvis generalized forces are exactly "
          "that external load. The mean vertical force, %s N, is close to the weight of the modelled segments, "
          "M g = %s N: the rest of the body carries the pelvis and leg; the difference, %s N, is the mean rate of "
          "change of their vertical momentum.",
          fx(&R->nr, num(I, "pelvis_check.samples"), 0), sg(&R->nr, worst_f), sg(&R->nr, worst_m), fx(&R->nr, fy, 2), fx(&R->nr, W, 2), sx(&R->nr, fy - W, 2));
    doc_fig(d, "pelvis_forces.png",
            "Pelvis generalized forces from inverse dynamics (black) and from Newton-Euler for the whole system "
            "(dashed): the curves coincide.");
}

static void fwd_row(rep *R, int k, const char *label)
{
    const so_summary *F = R->S[k];
    const char *cells[7] = {label};
    for (int j = 0; j < 3; j++) {
        cells[1 + 2 * j] = sg(&R->nr, num(F, "rms_error_deg.%s", joints[j]));
        cells[2 + 2 * j] = sg(&R->nr, num(F, "max_error_deg.%s", joints[j]));
    }
    if (!ok_state(R, k))
        for (int c = 1; c < 7; c++) cells[c] = "n/a";
    doc_row(&R->d, cells);
}

static double max3(const so_summary *s, const char *key)
{
    double m = NAN;
    for (int j = 0; j < 3; j++) {
        double x = num(s, "%s.%s", key, joints[j]);
        if (isfinite(x) && !(x <= m)) m = x;
    }
    return m;
}

static void sec_forward(rep *R)
{
    doc *d = &R->d;
    const so_summary *Fs = R->S[SO_LAB_FORWARD_SAMPLED], *Fc = R->S[SO_LAB_FORWARD_CONSISTENT];
    doc_h(d, 2, "4. Inverse against forward dynamics");
    for (int k = SO_LAB_FORWARD_SAMPLED; k <= SO_LAB_FORWARD_PRESCRIBED; k++)
        if (!ok_state(R, k)) step_missing(R, k);
    doc_fig(d, "for_angles.png", "Hip, knee and ankle angles: data (inv_swing.mot) and forward dynamics (for_swing.mot, "
                                 "for_swing_consistent.mot, for_pres_swing.mot).");
    doc_fig(d, "for_errors.png", "Forward dynamics minus data, per joint.");
    static const char *const head[7] = {"run", "hip RMS (deg)", "hip max (deg)", "knee RMS (deg)",
                                        "knee max (deg)", "ankle RMS (deg)", "ankle max (deg)"};
    doc_table(d, 7, head);
    fwd_row(R, SO_LAB_FORWARD_SAMPLED, "sampled torques");
    fwd_row(R, SO_LAB_FORWARD_CONSISTENT, "consistent torques");
    fwd_row(R, SO_LAB_FORWARD_PRESCRIBED, "pelvis and ankle prescribed");
    doc_table_end(d);
    if (!ok_state(R, SO_LAB_FORWARD_SAMPLED) || !ok_state(R, SO_LAB_FORWARD_CONSISTENT)) return;
    const double ms = max3(Fs, "max_error_deg"), mc = max3(Fc, "max_error_deg");
    const double fs = max3(Fs, "final_error_deg");
    const char *verdict = ms > 1.0    ? "They do not agree"
                          : ms > 0.05 ? "They agree closely but not exactly"
                                      : "They agree closely";
    doc_p(d,
          "**Do they agree?** %s. Driven by the torques sampled at the %s data rows and interpolated linearly "
          "between them (the lab's `main.c`), the forward angles depart from the data by up to %s deg (largest over "
          "hip, knee and ankle; %s deg at the end of the swing); the free pelvis departs from the data by up to %s m "
          "horizontally, %s m vertically and %s deg in rotation. With the inverse dynamics evaluated at every integrator step from the "
          "smooth interpolant of the data (consistent torques) the largest error is %s deg, the integration error "
          "at rtol %s.",
          verdict, fx(&R->nr, num(Fs, "torque_samples"), 0), sg(&R->nr, ms), sg(&R->nr, fs), sg(&R->nr, num(Fs, "max_error_all.pelvis_tx")),
          sg(&R->nr, num(Fs, "max_error_all.pelvis_ty")), sg(&R->nr, num(Fs, "max_error_all.pelvis_rotation")), sg(&R->nr, mc),
          sg(&R->nr, num(Fs, "rtol")));
    doc_p(d,
          "**Why** (Risher, Schutte and Runge 1997, J Biomech Eng 119:417-422): forward integration of "
          "inverse-dynamics torques drifts away from the measured motion because (1) the torques are known only at "
          "the samples and interpolated, so between samples the leg is driven by torques that do not belong to the "
          "motion; (2) speeds and accelerations estimated from noisy positions are not the derivatives of one "
          "motion, so the torques are inconsistent with the positions; (3) the integrator adds its own error; and "
          "(4) the open-loop swing is sensitive - the chain of segments amplifies small torque errors as they "
          "exchange momentum. Here source (2) is absent by construction: the swing's speeds and accelerations are "
          "the exact derivatives of one C2 interpolant (quintic Hermite through q, u and udot), which is why the "
          "sampled-torque drift stays at %s deg; what remains is the interpolation of the torques (1) and the "
          "sensitivity (4).",
          sg(&R->nr, ms));
    doc_p(d,
          "**Modifications that make forward dynamics reproduce the data:** smooth the kinematics and take "
          "consistent derivatives (one filter or spline for q, u and udot); evaluate the inverse-dynamics torques "
          "at every integrator step from that smooth motion instead of interpolating samples (error %s deg above); "
          "integrate with tight tolerances; and close the loop with feedback control, which bounds whatever drift "
          "remains (Section 7.1).",
          sg(&R->nr, mc));
}

static void sec_prescribed(rep *R)
{
    doc *d = &R->d;
    const so_summary *Fp = R->S[SO_LAB_FORWARD_PRESCRIBED], *Fs = R->S[SO_LAB_FORWARD_SAMPLED];
    doc_h(d, 2, "5. Pelvis and ankle prescribed, hip and knee torques");
    if (step_missing(R, SO_LAB_FORWARD_PRESCRIBED)) return;
    doc_p(d,
          "The first step of `main_mod.c`: the pelvis (tx, ty, rotation) and the ankle follow the data - positions, "
          "speeds and accelerations at every integrator step, as `sdpres`/`sdpresacc` did - and only the hip and "
          "knee are driven, by their sampled inverse-dynamics torques (the generalized forces of the prescribed "
          "coordinates are computed, not applied). Largest hip error %s deg, knee %s deg (table of Section 4), "
          "against %s and %s deg with everything free: the simulation reproduces the forward dynamics, and with "
          "the pelvis held to the data nothing upstream can drift.",
          sg(&R->nr, num(Fp, "max_error_deg.hip_angle")), sg(&R->nr, num(Fp, "max_error_deg.knee_angle")),
          sg(&R->nr, num(Fs, "max_error_deg.hip_angle")), sg(&R->nr, num(Fs, "max_error_deg.knee_angle")));
}

/* rows of a passive result: initial velocities, errors */
static void passive_table(rep *R, const so_summary *S, int nj)
{
    doc *d = &R->d;
    const char *head[4] = {"quantity", "hip", "knee", "ankle"};
    doc_table(d, 1 + nj, head);
    struct {
        const char *label, *key;
        int dec;
    } rows[5] = {{"initial velocity found (deg/s)", "initial_velocity_deg_s", 2},
                 {"data's initial velocity (deg/s)", "data_initial_velocity_deg_s", 2},
                 {"RMS angle error (deg)", "rms_error_deg", 3},
                 {"max angle error (deg)", "max_error_deg", 3},
                 {"time of the max error (s)", "max_error_time_s", 3}};
    for (int r = 0; r < 5; r++) {
        const char *cells[4] = {rows[r].label};
        for (int j = 0; j < nj; j++) cells[1 + j] = fx(&R->nr, num(S, "%s.%s", rows[r].key, joints[j]), rows[r].dec);
        doc_row(d, cells);
    }
    doc_table_end(d);
}

/* What stopped the passive search, in words (a converged search that
 * NLopt reports as FORCED_STOP was stopped by its own step test). */
static const char *stop_words(const so_summary *S)
{
    const char *name = S ? so_summary_get_string(S, "search.nlopt_result") : NULL;
    const char *status = S ? so_summary_get_string(S, "status") : NULL;
    if (!name) return "-";
    const int by_step = status && !strcmp(status, "converged") && !strcmp(name, "FORCED_STOP");
    return so_passive_stop_words(name, by_step);
}

/* Issue 14 item 5: a passive search whose first answer was on a bound of
 * the initial-velocity box says so, and what the widened search gave. */
static void passive_bound_note(rep *R, const so_summary *S)
{
    if (!S || !so_summary_has(S, "search.widened")) return;
    doc *d = &R->d;
    char first[512] = "", wide[512] = "";
    for (int j = 0; j < 3; j++) {
        double u = num(S, "search.widened.first_answer_deg_s.%s", joints[j]);
        if (!isfinite(u)) continue;
        size_t l = strlen(first), w = strlen(wide);
        snprintf(first + l, sizeof first - l, "%s%s %s deg/s", l ? ", " : "", joints[j], fx(&R->nr, u, 2));
        snprintf(wide + w, sizeof wide - w, "%s%s [%s, %s] deg/s", w ? ", " : "", joints[j],
                 fx(&R->nr, num(S, "search.widened.bounds_deg_s.%s.lower", joints[j]), 0),
                 fx(&R->nr, num(S, "search.widened.bounds_deg_s.%s.upper", joints[j]), 0));
    }
    const int still = strstr(str(S, "note"), "at the bound of the widened box") != NULL;
    doc_p(d,
          "**Warning: the first search ended on a bound** of the [%s, %s] deg/s box (%s): the best point of the "
          "box, not a minimum of the error. It was searched again in a box widened around the data's initial "
          "velocity (%s). %s",
          fx(&R->nr, num(S, "search.bounds_deg_s.lower"), 0), fx(&R->nr, num(S, "search.bounds_deg_s.upper"), 0), first,
          wide,
          still ? "The answer is **still on a bound of the widened box**: no minimum was found, the passive leg would "
                  "need a still larger initial velocity, and the numbers below are the best point of the box (status "
                  "not converged)."
                : "The answer lies inside the widened box: it is an interior minimum, and the numbers below are its.");
}

static void sec_passive(rep *R)
{
    doc *d = &R->d;
    const so_summary *S = R->S[SO_LAB_PASSIVE], *I = R->S[SO_LAB_INVERSE], *C = R->S[SO_LAB_COLLOCATE];
    doc_h(d, 2, "6. The passive swing");
    if (step_missing(R, SO_LAB_PASSIVE)) return;
    doc_p(d,
          "Hip and knee torques off, pelvis and ankle prescribed from the data; the initial hip and knee angular "
          "velocities are searched to minimise the mean square hip and knee angle error over the swing: a "
          "%s-point grid over [%s, %s] deg/s, NLopt %s local searches from its lowest points (gradients from "
          "CVODES sensitivities), a polish at rtol %s. Search: **%s** (stopped: %s; Gauss-Newton step %s rad/s; "
          "%s simulations, %s s).",
          fx(&R->nr, num(S, "search.grid_points"), 0), fx(&R->nr, num(S, "search.bounds_deg_s.lower"), 0),
          fx(&R->nr, num(S, "search.bounds_deg_s.upper"), 0), str(S, "search.algorithm"), sg(&R->nr, num(S, "search.rtol")),
          str(S, "status"), stop_words(S), sg(&R->nr, num(S, "search.gauss_newton_step_rad_s")),
          fx(&R->nr, num(S, "simulations"), 0), fx(&R->nr, num(S, "wall_seconds"), 2));
    passive_bound_note(R, S);
    passive_table(R, S, 2);
    doc_fig(d, "pass_angles.png", "Passive swing (for_pass_swing.mot) against the data (inv_swing.mot).");
    doc_fig(d, "stick_passive.png",
            "Stick figure, data (black) and passive swing (vermillion) at the same instants: pelvis origin to hip, "
            "thigh, shank, foot (ankle, heel, ball, toes bent up at the ball where they meet the ground); equal "
            "scales; ground line y = 0.");
    const double hr = num(S, "rms_error_deg.hip_angle"), kr = num(S, "rms_error_deg.knee_angle");
    const double fwd = max3(R->S[SO_LAB_FORWARD_PRESCRIBED], "max_error_deg");
    char below[400] = "";
    /* more than 1 cm under the ground (the drawn foot's accuracy; the toes
     * bend at the ball, see stick.h) */
    if (num(S, "stick.lowest_foot_m.data") < -0.01)
        snprintf(below, sizeof below,
                 "; the data's own foot dips below the ground line because the model's leg (pelvis origin %s m "
                 "above the sole standing) is longer than the data's pelvis height allows (pelvis_ty %s to %s m)",
                 fx(&R->nr, num(R->S[SO_LAB_MODEL], "segments_m.pelvis_origin_to_sole"), 3),
                 fx(&R->nr, num(R->S[SO_LAB_DATA], "pelvis_ty_min_m"), 3), fx(&R->nr, num(R->S[SO_LAB_DATA], "pelvis_ty_max_m"), 3));
    doc_p(d,
          "**How good?** The best passive swing follows the data with an RMS error of %s deg at the hip and %s deg "
          "at the knee; the largest errors are %s deg (hip, t = %s s) and %s deg (knee, t = %s s), against %s deg "
          "for the torque-driven run of Section 5. The lowest point of the foot (heel, ball or toe) over the swing is at "
          "y = %s m in the data and %s m in the passive swing (ground line y = 0)%s. %s",
          fx(&R->nr, hr, 2), fx(&R->nr, kr, 2), fx(&R->nr, num(S, "max_error_deg.hip_angle"), 2), fx(&R->nr, num(S, "max_error_time_s.hip_angle"), 3),
          fx(&R->nr, num(S, "max_error_deg.knee_angle"), 2), fx(&R->nr, num(S, "max_error_time_s.knee_angle"), 3), sg(&R->nr, fwd),
          fx(&R->nr, num(S, "stick.lowest_foot_m.data"), 3), fx(&R->nr, num(S, "stick.lowest_foot_m.simulation"), 3), below,
          fmax(hr, kr) > 2.0
              ? "A passive leg with the right initial velocities gives the overall shape of the swing - the "
                "ballistic walking idea of Mochon and McMahon (J Biomech 13:49-57, 1980) - but not its timing and "
                "amplitude."
              : "The passive leg follows the data closely, as the ballistic walking idea of Mochon and McMahon (J "
                "Biomech 13:49-57, 1980) suggests.");
    doc_p(d, "**What is missing from the model** to make the passive swing agree better:");
    doc_li(d,
           "Muscle action: inverse dynamics needs hip torque from %s to %s N m and knee torque down to %s N m "
           "(Section 2); the passive leg gets none. The smallest torques that keep the swing within %s / %s deg RMS "
           "of the data (hip / knee, collocation, Section 7.4) are still %s and %s N m RMS.",
           fx(&R->nr, num(I, "max_torque.hip_angle"), 2), fx(&R->nr, num(I, "min_torque.hip_angle"), 2),
           fx(&R->nr, num(I, "min_torque.knee_angle"), 2), fx(&R->nr, num(C, "rms_error_deg.hip_angle"), 3),
           fx(&R->nr, num(C, "rms_error_deg.knee_angle"), 3), fx(&R->nr, num(C, "torque_rms_nm.hip_angle"), 2),
           fx(&R->nr, num(C, "torque_rms_nm.knee_angle"), 2));
    doc_li(d,
           "Passive joint structures: ligaments and the joint capsule that stop knee hyperextension (the passive "
           "knee reaches %s deg of extension, the data %s deg; Section 7.3), passive stiffness of muscles and "
           "tendons crossing the hip and knee, and joint damping.",
           fx(&R->nr, num(S, "max_knee_angle_deg"), 2), fx(&R->nr, num(S, "data_max_knee_angle_deg"), 2));
    doc_li(d, "Two-joint muscles (rectus femoris, hamstrings) that couple hip and knee, and the ankle muscles, "
              "replaced here by prescribing the ankle.");
    doc_li(d, "Model simplifications: rigid planar segments, a pin knee (SIMM's knee rolls and slides), and the "
              "pelvis motion taken from the data rather than from the rest of the body.");
}

/* Section 7.1: tracking with feedback. */
static void stretch_track(rep *R)
{
    doc *d = &R->d;
    const so_summary *T = R->S[SO_LAB_TRACK], *Fs = R->S[SO_LAB_FORWARD_SAMPLED];
    doc_h(d, 3, "7.1 Forward dynamics that agrees with the data: feedback");
    if (!step_missing(R, SO_LAB_TRACK)) {
        doc_p(d,
              "All six coordinates free; feedforward: the sampled inverse-dynamics torques (the lab's); feedback: "
              "computed torque M(q)(-Kp e - Kd e'), e = q - q_data, with Kp = %s 1/s^2 and Kd = %s 1/s (natural "
              "frequency %s Hz, damping ratio %s), so every coordinate's error obeys e'' + Kd e' + Kp e = d(t), "
              "d being the effect of the torque interpolation error: the error stays bounded instead of drifting.",
              fx(&R->nr, num(T, "kp"), 1), fx(&R->nr, num(T, "kd"), 2), fx(&R->nr, num(T, "bandwidth_hz"), 2), fx(&R->nr, num(T, "damping"), 2));
        static const char *const head[6] = {"joint", "RMS error (deg)", "max error (deg)", "feedback RMS (N m)",
                                            "total RMS (N m)", "feedback share"};
        doc_table(d, 6, head);
        for (int j = 0; j < 3; j++) {
            const char *cells[6] = {jshort[j], sg(&R->nr, num(T, "rms_error_deg.%s", joints[j])),
                                    sg(&R->nr, num(T, "max_error_deg.%s", joints[j])),
                                    sg(&R->nr, num(T, "feedback_torque_rms_nm.%s", joints[j])),
                                    fx(&R->nr, num(T, "torque_rms_nm.%s", joints[j]), 3),
                                    sg(&R->nr, num(T, "feedback_share.%s", joints[j]))};
            doc_row(d, cells);
        }
        doc_table_end(d);
        doc_p(d,
              "What it changes: the largest joint-angle error falls from %s deg (same torques, no feedback, Section "
              "4) to %s deg, with a feedback torque of at most a fraction %s of the total torque (RMS)%s.",
              sg(&R->nr, max3(Fs, "max_error_deg")), sg(&R->nr, max3(T, "max_error_deg")), sg(&R->nr, max3(T, "feedback_share")),
              max3(T, "feedback_share") < 0.1 ? ": the feedback only corrects the drift, the feedforward still does "
                                                "the work"
                                              : "");
        doc_fig(d, "track_torques.png", "Tracking: total torque and its feedback part at hip, knee and ankle.");
    }
}

/* Section 7.2: passive swing with a free ankle. */
static void stretch_free_ankle(rep *R)
{
    doc *d = &R->d;
    const so_summary *P0 = R->S[SO_LAB_PASSIVE], *PA = R->S[SO_LAB_PASSIVE_FREE_ANKLE];
    doc_h(d, 3, "7.2 Passive swing with a free ankle");
    if (!step_missing(R, SO_LAB_PASSIVE_FREE_ANKLE)) {
        doc_p(d, "The ankle is passive too; initial hip, knee and ankle velocities searched (%s-point grid). "
                 "Search: **%s** (%s simulations, %s s).",
              fx(&R->nr, num(PA, "search.grid_points"), 0), str(PA, "status"), fx(&R->nr, num(PA, "simulations"), 0),
              fx(&R->nr, num(PA, "wall_seconds"), 2));
        passive_bound_note(R, PA);
        passive_table(R, PA, 3);
        doc_p(d,
              "What it changes: without the dorsiflexor torque that holds it (inverse dynamics: RMS %s N m), the "
              "foot is free to swing: ankle RMS error %s deg (max %s deg), and hip and knee RMS errors %s and %s "
              "deg against %s and %s deg with the ankle prescribed. The lowest foot point is at y = %s m (data %s "
              "m)%s.",
              fx(&R->nr, num(R->S[SO_LAB_INVERSE], "torque_rms.ankle_angle"), 2), fx(&R->nr, num(PA, "rms_error_deg.ankle_angle"), 2),
              fx(&R->nr, num(PA, "max_error_deg.ankle_angle"), 2), fx(&R->nr, num(PA, "rms_error_deg.hip_angle"), 2),
              fx(&R->nr, num(PA, "rms_error_deg.knee_angle"), 2), fx(&R->nr, num(P0, "rms_error_deg.hip_angle"), 2),
              fx(&R->nr, num(P0, "rms_error_deg.knee_angle"), 2), fx(&R->nr, num(PA, "stick.lowest_foot_m.simulation"), 3),
              fx(&R->nr, num(PA, "stick.lowest_foot_m.data"), 3),
              num(PA, "stick.lowest_foot_m.simulation") < 0 && !(num(PA, "stick.lowest_foot_m.data") < 0)
                  ? ": below the ground line, the passive foot would strike the floor"
                  : "");
        doc_fig(d, "stick_passive_free_ankle.png",
                "Stick figure, data (black) and passive swing with a free ankle (vermillion).");
    }
}

/* Section 7.3: passive knee ligament. */
static void stretch_ligament(rep *R)
{
    doc *d = &R->d;
    const so_summary *P0 = R->S[SO_LAB_PASSIVE];
    const so_summary *PL = R->S[SO_LAB_PASSIVE_LIGAMENT];
    doc_h(d, 3, "7.3 Passive knee ligament against hyperextension");
    if (!step_missing(R, SO_LAB_PASSIVE_LIGAMENT)) {
        doc_p(d,
              "A passive knee moment -k exp(s (q - limit)) - c u (plus a far flexion stop) with k = %s N m, s = %s "
              "/rad, limit = %s deg of extension, c = %s N m s/rad (Anderson and Pandy's constants as used by "
              "Falisse et al. 2019, J R Soc Interface 16:20190402); the initial velocities searched again. Search: "
              "**%s** (%s distinct local minima, %s simulations, %s s).",
              fx(&R->nr, num(PL, "ligament.k_Nm"), 2), fx(&R->nr, num(PL, "ligament.shape_per_rad"), 2),
              fx(&R->nr, num(PL, "ligament.limit_deg"), 2), fx(&R->nr, num(PL, "ligament.damping_Nms_per_rad"), 2), str(PL, "status"),
              fx(&R->nr, num(PL, "local_minima"), 0), fx(&R->nr, num(PL, "simulations"), 0), fx(&R->nr, num(PL, "wall_seconds"), 2));
        passive_bound_note(R, PL);
        passive_table(R, PL, 2);
        const double k0 = num(P0, "rms_error_deg.knee_angle"), k1 = num(PL, "rms_error_deg.knee_angle");
        /* issue 14 item 4: who makes the peak, from its parts (lab.c) */
        const double ps = num(PL, "ligament.peak_stop_Nm"), pd = num(PL, "ligament.peak_damping_Nm");
        const double gap = num(PL, "ligament.closest_to_limit_deg");
        const double share = fabs(ps) / (fabs(ps) + fabs(pd)); /* of the stop */
        const int stop = share > 0.6, damp = share < 0.4;
        char parts[512];
        snprintf(parts, sizeof parts,
                 "%s N m from the exponential stop and %s N m from damping: %s (%s %%); the knee %s %s deg %s the "
                 "%s deg limit",
                 fx(&R->nr, ps, 2), fx(&R->nr, pd, 2),
                 stop ? "mostly the stop" : damp ? "mostly damping" : "stop and damping in comparable parts",
                 fx(&R->nr, 100 * (damp ? 1 - share : share), 0), gap >= 0 ? "stays" : "goes",
                 fx(&R->nr, fabs(gap), 2), gap >= 0 ? "short of" : "beyond",
                 fx(&R->nr, num(PL, "ligament.limit_deg"), 2));
        doc_p(d,
              "What it changes: the knee now extends to at most %s deg (without the ligament %s deg, data %s deg); "
              "the ligament moment peaks at %s N m at t = %s s, %s%s. Knee RMS error %s deg (without: %s), hip %s deg "
              "(without: %s): the %s %s.",
              fx(&R->nr, num(PL, "max_knee_angle_deg"), 2), fx(&R->nr, num(P0, "max_knee_angle_deg"), 2),
              fx(&R->nr, num(PL, "data_max_knee_angle_deg"), 2), fx(&R->nr, num(PL, "ligament.peak_moment_Nm"), 2),
              fx(&R->nr, num(PL, "ligament.peak_time_s"), 3), parts,
              stop && gap < 0 ? " (the stiff exponential is what stops the knee)"
              : damp          ? " (the damping, not the stop, makes the peak)"
                              : "",
              fx(&R->nr, k1, 2), fx(&R->nr, k0, 2), fx(&R->nr, num(PL, "rms_error_deg.hip_angle"), 2),
              fx(&R->nr, num(P0, "rms_error_deg.hip_angle"), 2), stop ? "stop" : "ligament",
              k1 >= k0 ? "does not bring the passive swing closer to the data"
              : stop   ? "brings the passive swing closer to the data by keeping the knee out of hyperextension late "
                         "in swing"
                       : "brings the passive swing closer to the data, by its damping more than by the stop");
        doc_fig(d, "pass_stretch_angles.png", "Passive swings: plain, free ankle and knee ligament, against the data.");
        doc_fig(d, "stick_passive_ligament.png",
                "Stick figure, data (black) and passive swing with the knee ligament (vermillion).");
    }
}

/* Section 7.4: direct collocation. */
static void stretch_collocate(rep *R)
{
    doc *d = &R->d;
    const so_summary *C = R->S[SO_LAB_COLLOCATE];
    doc_h(d, 3, "7.4 The smallest hip and knee torques: direct collocation");
    if (!step_missing(R, SO_LAB_COLLOCATE)) {
        doc_p(d,
              "Ipopt minimises the integral of the squared hip and knee torques plus W = %s times the integral of "
              "the squared angle errors, subject to the equations of motion at every collocation point (%s, %s "
              "nodes, %s points; pelvis and ankle prescribed). Ipopt: **%s** after %s iterations, %s s; largest "
              "constraint violation %s.",
              sg(&R->nr, num(C, "track_weight")), str(C, "scheme"), fx(&R->nr, num(C, "nodes"), 0),
              fx(&R->nr, num(C, "collocation_points"), 0), str(C, "ipopt_status"), fx(&R->nr, num(C, "iterations"), 0),
              fx(&R->nr, num(C, "wall_seconds"), 3), sg(&R->nr, num(C, "constraint_violation")));
        static const char *const head[7] = {"joint", "RMS error (deg)", "max error (deg)", "peak torque (N m)",
                                            "RMS torque (N m)", "inverse dynamics RMS (N m)",
                                            "forward check (deg)"};
        doc_table(d, 7, head);
        for (int j = 0; j < 2; j++) {
            const char *cells[7] = {jshort[j], fx(&R->nr, num(C, "rms_error_deg.%s", joints[j]), 3),
                                    fx(&R->nr, num(C, "max_error_deg.%s", joints[j]), 3),
                                    fx(&R->nr, num(C, "peak_torque_nm.%s", joints[j]), 2),
                                    fx(&R->nr, num(C, "torque_rms_nm.%s", joints[j]), 2),
                                    fx(&R->nr, num(C, "id_torque_rms_nm.%s", joints[j]), 2),
                                    sg(&R->nr, num(C, "forward_check.max_dev_deg.%s", joints[j]))};
            doc_row(d, cells);
        }
        doc_table_end(d);
        doc_p(d,
              "What it changes: following the data with RMS errors of %s deg (hip) and %s deg (knee) takes %s N m "
              "RMS at the hip and %s at the knee, against %s and %s N m for the exact inverse-dynamics torques: the "
              "rest of the inverse-dynamics torque only removes the last %s deg (RMS) of error. A forward "
              "simulation (CVODES, rtol %s) driven by these torques stays within %s deg of the collocation motion%s.",
              fx(&R->nr, num(C, "rms_error_deg.hip_angle"), 3), fx(&R->nr, num(C, "rms_error_deg.knee_angle"), 3),
              fx(&R->nr, num(C, "torque_rms_nm.hip_angle"), 2), fx(&R->nr, num(C, "torque_rms_nm.knee_angle"), 2),
              fx(&R->nr, num(C, "id_torque_rms_nm.hip_angle"), 2), fx(&R->nr, num(C, "id_torque_rms_nm.knee_angle"), 2),
              fx(&R->nr, max3(C, "rms_error_deg"), 3), sg(&R->nr, num(C, "forward_check.rtol")), sg(&R->nr, max3(C, "forward_check.max_dev_deg")),
              max3(C, "forward_check.max_dev_deg") < 0.01 ? ", so the solution is physical (its torques really "
                                                           "produce its motion)"
                                                         : "");
        doc_fig(d, "collocate.png", "Collocation: hip and knee torques against inverse dynamics, and angles against "
                                    "the data.");
    }
}

static void sec_stretches(rep *R)
{
    doc_h(&R->d, 2, "7. Stretches");
    stretch_track(R);
    stretch_free_ankle(R);
    stretch_ligament(R);
    stretch_collocate(R);
}

static void sec_files(rep *R)
{
    doc *d = &R->d;
    static const char *const files[] = {
        "leg_model.sd", "gait_swing.mot", "gait_swing.dat", "inv_swing.mot", "for_swing.mot",
        "for_swing_consistent.mot", "for_pres_swing.mot", "for_pass_swing.mot", "for_pass_swing_free_ankle.mot",
        "for_pass_swing_ligament.mot", "track_swing.mot", "collocate_swing.mot"};
    doc_h(d, 2, "Files");
    sbuf b = {0};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[4300];
        snprintf(path, sizeof path, "%s/%s", d->dir, files[i]);
        FILE *fp = fopen(path, "rb");
        if (!fp) continue;
        fclose(fp);
        sb_printf(&b, "%s`%s`", b.n ? ", " : "", files[i]);
    }
    doc_p(d, "Model and motion files (SIMM format, angles in degrees): %s. Summaries: `lab.json` and one "
             "`STEP.json` per step. Plots: the PNG files shown above. Stick figures of any two motion files: "
             "`swingopt plot --stick gait_swing.mot for_pass_swing.mot --out stick.png`.",
          b.s ? b.s : "(none)");
    free(b.s);
}

static const char *const css =
    "body{font-family:sans-serif;max-width:62em;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}"
    "table{border-collapse:collapse;margin:0.8em 0}th,td{border:1px solid #bbb;padding:0.25em 0.6em}"
    "th{background:#eee}td.n,th.n{text-align:right}code{background:#f3f3f3;padding:0 0.2em}"
    "figure{margin:1em 0}img{max-width:100%;width:46em;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}"
    "h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:1px solid #ccc;margin-top:1.6em}h3{font-size:1.1em}";

int so_lab_report(const char *dir, so_error *err)
{
    rep R;
    memset(&R, 0, sizeof R);
    R.d.dir = dir;
    char path[4300];
    snprintf(path, sizeof path, "%s/lab.json", dir);
    int rc = so_summary_read(path, &R.lab, err);
    if (rc) return rc;
    for (int k = 0; k < SO_LAB_NSTEPS; k++) {
        snprintf(path, sizeof path, "%s/%s.json", dir, so_lab_step_name((so_lab_step_id)k));
        so_error e2 = {0};
        if (so_summary_read(path, &R.S[k], &e2)) R.S[k] = NULL;
    }
    sb_str(&R.d.html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                      "<title>Swing phase of gait: Simulation Lab 2 report</title><style>");
    sb_str(&R.d.html, css);
    sb_str(&R.d.html, "</style></head><body>\n");
    sec_run(&R);
    sec_model(&R);
    sec_torques(&R);
    sec_pelvis(&R);
    sec_forward(&R);
    sec_prescribed(&R);
    sec_passive(&R);
    sec_stretches(&R);
    sec_files(&R);
    close_list(&R.d);
    sb_str(&R.d.html, "</body></html>\n");

    if (R.d.md.oom || R.d.html.oom) rc = so_error_set(err, SO_ENUMERIC, "report: out of memory");
    const char *names[2] = {"report.md", "report.html"};
    const sbuf *bufs[2] = {&R.d.md, &R.d.html};
    for (int i = 0; i < 2 && !rc; i++) {
        so_outfile of;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        rc = so_file_open(&of, path, err);
        if (rc) break;
        if (fwrite(bufs[i]->s, 1, bufs[i]->n, of.fp) != bufs[i]->n) {
            int e = errno;
            so_file_abort(&of);
            rc = so_error_set(err, so_errno_status(e), "%s: write failed: %s", path, strerror(e));
            break;
        }
        rc = so_file_commit(&of, err);
    }
    free(R.d.md.s);
    free(R.d.html.s);
    so_summary_free(R.lab);
    for (int k = 0; k < SO_LAB_NSTEPS; k++) so_summary_free(R.S[k]);
    return rc;
}
