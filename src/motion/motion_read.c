/* Reading motion files: SIMM motion files, OpenSim .mot/.sto (v1 header)
 * and headerless .dat, detected from the text.  Every problem is reported as
 * "file:line: problem" with SO_EINPUT.
 *
 * Detection: a file with an "endheader" line has a header.  The header is
 * SIMM's if it uses SIMM's keywords (datacolumns, datarows, range), else
 * OpenSim's (free-text first line, key=value lines).  Both kinds of line are
 * understood in either header, so hybrids read correctly.  A file without
 * "endheader" whose first line is all numbers is a .dat. */
#include "motion_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MIN_ROWS 4

/* The .dat layout of the lab's gait_swing.dat: time, q1..q6, u1..u6,
 * udot1..udot6 (model-and-data.md); a file may stop after q or after u. */
static const char *const dat_default_labels[19] = {
    "time",
    "pelvis_tx", "pelvis_ty", "pelvis_rotation", "hip_angle", "knee_angle", "ankle_angle",
    "pelvis_tx_vel", "pelvis_ty_vel", "pelvis_rotation_vel", "hip_angle_vel",
    "knee_angle_vel", "ankle_angle_vel",
    "pelvis_tx_acc", "pelvis_ty_acc", "pelvis_rotation_acc", "hip_angle_acc",
    "knee_angle_acc", "ankle_angle_acc"};

typedef struct {
    char *s;    /* NUL-terminated, trailing CR/whitespace removed */
    int no;     /* 1-based line number */
} text_line;

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
    return s;
}

static int is_blank(const char *s)
{
    for (; *s; s++)
        if (!isspace((unsigned char)*s)) return 0;
    return 1;
}

/* Split on spaces and tabs in place; returns the number of fields. */
static int split_fields(char *s, char ***fields, int *cap)
{
    int n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(s, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        if (n == *cap) {
            int nc = *cap ? 2 * *cap : 32;
            char **f = realloc(*fields, (size_t)nc * sizeof *f);
            if (!f) return -1;
            *fields = f;
            *cap = nc;
        }
        (*fields)[n++] = tok;
    }
    return n;
}

/* Strict number: the whole token, finite. 0 ok, 1 not a number, 2 not finite. */
static int parse_num(const char *tok, double *x)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(tok, &end);
    if (end == tok || *end != '\0') return 1;
    if (!isfinite(v) || errno == ERANGE) {
        /* ERANGE is also set on underflow to a subnormal/zero: accept those */
        if (isfinite(v) && fabs(v) < 1.0) { *x = v; return 0; }
        return 2;
    }
    *x = v;
    return 0;
}

static int parse_int_tok(const char *s, long *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || errno == ERANGE) return 1;
    while (*end == ' ' || *end == '\t') end++;
    if (*end) return 1;
    *out = v;
    return 0;
}

/* The first pair of equal labels (a < b, smallest b), in O(n log n): a
 * label line may hold many thousands of columns. */
typedef struct { const char *s; int i; } label_ref;
static int cmp_label_ref(const void *x, const void *y)
{
    const label_ref *a = x, *b = y;
    int c = strcmp(a->s, b->s);
    return c ? c : (a->i > b->i) - (a->i < b->i);
}

static int find_duplicate(const char *const *labels, int n, int *first, int *second)
{
    if (n < 64) {
        for (int b = 1; b < n; b++)
            for (int a = 0; a < b; a++)
                if (!strcmp(labels[a], labels[b])) { *first = a; *second = b; return 1; }
        return 0;
    }
    label_ref *r = malloc((size_t)n * sizeof *r);
    if (!r) return 0;
    for (int i = 0; i < n; i++) r[i] = (label_ref){labels[i], i};
    qsort(r, (size_t)n, sizeof *r, cmp_label_ref);
    /* equal labels are adjacent, ascending by column: the second of each
     * run pairs with the first; report the pair whose second is leftmost */
    int found = 0;
    for (int i = 1; i < n; i++)
        if (!strcmp(r[i - 1].s, r[i].s) && (i < 2 || strcmp(r[i - 2].s, r[i].s)) &&
            (!found || r[i].i < *second)) {
            *first = r[i - 1].i;
            *second = r[i].i;
            found = 1;
        }
    free(r);
    return found;
}

typedef struct {
    int have_name;
    char name[256];
    int simm_keywords;
    long datacolumns, datarows; int datacolumns_line, datarows_line;
    long nrows_kv, ncols_kv; int nrows_line, ncols_line;
    int in_degrees;          /* -1 unknown */
    char comment[512];
} header_info;

static void add_comment(header_info *h, const char *text)
{
    size_t len = strlen(h->comment);
    if (len + 3 >= sizeof h->comment) return;
    snprintf(h->comment + len, sizeof h->comment - len, "%s%s", len ? "; " : "", text);
}

static int parse_header(const char *file, text_line *ln, int nlines, header_info *h,
                        so_error *err)
{
    int first = 1;
    for (int i = 0; i < nlines; i++) {
        char *s = trim(ln[i].s);
        if (!*s) continue;
        int was_first = first;
        first = 0;
        char *eq = strchr(s, '=');
        if (eq) {
            *eq = '\0';
            char *key = trim(s), *val = trim(eq + 1);
            long iv;
            if (!strcasecmp(key, "nRows") || !strcasecmp(key, "nColumns")) {
                if (parse_int_tok(val, &iv) || iv < 0)
                    return so_error_at(err, SO_EINPUT, file, ln[i].no,
                                       "%s=%s: not a non-negative integer", key, val);
                if (!strcasecmp(key, "nRows")) { h->nrows_kv = iv; h->nrows_line = ln[i].no; }
                else { h->ncols_kv = iv; h->ncols_line = ln[i].no; }
            } else if (!strcasecmp(key, "inDegrees")) {
                if (!strcasecmp(val, "yes")) h->in_degrees = 1;
                else if (!strcasecmp(val, "no")) h->in_degrees = 0;
                else
                    return so_error_at(err, SO_EINPUT, file, ln[i].no,
                                       "inDegrees=%s: expected yes or no", val);
            }
            /* version=, DataType=, OpenSimVersion=... carry no information
             * the reader needs */
            continue;
        }
        char word[32] = "";
        size_t wl = strcspn(s, " \t");
        if (wl < sizeof word) { memcpy(word, s, wl); word[wl] = '\0'; }
        char *rest = trim(s + wl);
        if (!strcasecmp(word, "name")) {
            snprintf(h->name, sizeof h->name, "%s", rest);
            h->have_name = 1;
        } else if (!strcasecmp(word, "datacolumns") || !strcasecmp(word, "datarows")) {
            long iv;
            if (parse_int_tok(rest, &iv) || iv < 0)
                return so_error_at(err, SO_EINPUT, file, ln[i].no,
                                   "%s '%s': not a non-negative integer", word, rest);
            if (!strcasecmp(word, "datacolumns")) { h->datacolumns = iv; h->datacolumns_line = ln[i].no; }
            else { h->datarows = iv; h->datarows_line = ln[i].no; }
            h->simm_keywords = 1;
        } else if (!strcasecmp(word, "range")) {
            char buf[256], *f[3];
            snprintf(buf, sizeof buf, "%s", rest);
            int nf = 0;
            char *save = NULL;
            for (char *t = strtok_r(buf, " \t", &save); t && nf < 3; t = strtok_r(NULL, " \t", &save))
                f[nf++] = t;
            double a, b;
            if (nf != 2 || parse_num(f[0], &a) || parse_num(f[1], &b))
                return so_error_at(err, SO_EINPUT, file, ln[i].no,
                                   "range '%s': expected two numbers", rest);
            h->simm_keywords = 1;
        } else if (was_first && !h->have_name) {
            /* OpenSim's free-text first line is the table's name */
            snprintf(h->name, sizeof h->name, "%s", s);
            h->have_name = 1;
        } else {
            add_comment(h, s);
        }
    }
    return SO_OK;
}

static int check_units(const char *file, so_motion *mo, so_error *err)
{
    /* Joint angles of gait stay well inside +-10 rad (573 deg); a larger
     * value in a file read as radians is a degrees file mislabelled. */
    if (mo->in_degrees) return SO_OK;
    for (int c = 1; c < mo->ncol; c++) {
        if (!so_label_is_angle(mo->label[c]) || so__label_is_derivative(mo->label[c]))
            continue;
        for (int r = 0; r < mo->nrow; r++) {
            double x = so_motion_get(mo, r, c);
            if (fabs(x) > 10.0)
                return so_error_at(err, SO_EINPUT, file, mo->line[r],
                                   "column '%s' is %g in a file read as radians: that looks "
                                   "like degrees (say inDegrees=yes, or force the units)",
                                   mo->label[c], x);
        }
    }
    return SO_OK;
}

static int guess_degrees(const so_motion *mo)
{
    /* No header says: a real joint-angle trace in degrees exceeds 2 pi
     * somewhere (the hip alone moves ~40 deg in a stride); in radians it
     * cannot. */
    for (int c = 1; c < mo->ncol; c++) {
        if (!so_label_is_angle(mo->label[c]) || so__label_is_derivative(mo->label[c]))
            continue;
        for (int r = 0; r < mo->nrow; r++)
            if (fabs(so_motion_get(mo, r, c)) > 2.0 * M_PI) return 1;
    }
    return 0;
}

int so_motion_parse(const char *text, const char *name,
                    const so_motion_read_opts *opts, so_motion **out,
                    so_error *err)
{
    static const so_motion_read_opts defaults = {0};
    if (!opts) opts = &defaults;
    if (!name) name = "<text>";
    *out = NULL;

    int rc = SO_OK;
    char *buf = strdup(text ? text : "");
    text_line *ln = NULL;
    char **fields = NULL;
    int fcap = 0;
    so_motion *mo = NULL;
    /* declared before the first goto: done frees it */
    const char **label_tok = NULL;
    if (!buf) return so_error_set(err, SO_ENUMERIC, "%s: out of memory", name);

    /* lines */
    int nlines = 0, lcap = 0;
    for (char *p = buf; *p || p == buf; ) {
        if (nlines == lcap) {
            lcap = lcap ? 2 * lcap : 256;
            text_line *t = realloc(ln, (size_t)lcap * sizeof *t);
            if (!t) { rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", name); goto done; }
            ln = t;
        }
        char *nl = strchr(p, '\n');
        if (nl) *nl = '\0';
        size_t len = strlen(p);
        if (len && p[len - 1] == '\r') p[len - 1] = '\0';
        ln[nlines].s = p;
        ln[nlines].no = nlines + 1;
        nlines++;
        if (!nl) break;
        p = nl + 1;
        if (!*p) break;
    }
    /* control characters other than whitespace mean a binary file (the
     * bytes would also garble every message that quotes a field) */
    for (int i = 0; i < nlines; i++)
        for (const unsigned char *c = (const unsigned char *)ln[i].s; *c; c++)
            if ((*c < 32 && !isspace(*c)) || *c == 127) {
                rc = so_error_at(err, SO_EINPUT, name, ln[i].no,
                                 "control character (byte 0x%02x, column %d): not a text "
                                 "motion file", *c, (int)(c - (const unsigned char *)ln[i].s) + 1);
                goto done;
            }
    int first_text = -1;
    for (int i = 0; i < nlines; i++)
        if (!is_blank(ln[i].s)) { first_text = i; break; }
    if (first_text < 0) {
        rc = so_error_at(err, SO_EINPUT, name, 0, "empty file (no header, no data)");
        goto done;
    }

    int endheader = -1;
    for (int i = 0; i < nlines; i++) {
        char tmp[32];
        const char *s = ln[i].s;
        while (*s == ' ' || *s == '\t') s++;
        size_t n = strcspn(s, " \t");
        if (n == 9 && n < sizeof tmp) {
            memcpy(tmp, s, n); tmp[n] = '\0';
            if (!strcasecmp(tmp, "endheader") && is_blank(s + n)) { endheader = i; break; }
        }
    }

    header_info h;
    memset(&h, 0, sizeof h);
    h.datacolumns = h.datarows = h.nrows_kv = h.ncols_kv = -1;
    h.in_degrees = -1;
    so_motion_format fmt;
    int label_idx = -1, body_start;
    if (endheader >= 0) {
        if (opts->format == SO_FMT_DAT) {
            rc = so_error_at(err, SO_EINPUT, name, ln[endheader].no,
                             "'endheader' in a file read as headerless .dat");
            goto done;
        }
        rc = parse_header(name, ln, endheader, &h, err);
        if (rc) goto done;
        fmt = opts->format != SO_FMT_AUTO ? opts->format
              : h.simm_keywords ? SO_FMT_SIMM : SO_FMT_OPENSIM;
        for (int i = endheader + 1; i < nlines; i++)
            if (!is_blank(ln[i].s)) { label_idx = i; break; }
        if (label_idx < 0) {
            rc = so_error_at(err, SO_EINPUT, name, ln[endheader].no,
                             "nothing after endheader: expected a line of column labels");
            goto done;
        }
        body_start = label_idx + 1;
    } else {
        if (opts->format == SO_FMT_SIMM || opts->format == SO_FMT_OPENSIM) {
            rc = so_error_at(err, SO_EINPUT, name, 0, "no 'endheader' line in a %s file",
                             opts->format == SO_FMT_SIMM ? "SIMM motion" : "OpenSim motion");
            goto done;
        }
        fmt = SO_FMT_DAT;
        body_start = first_text;
    }

    /* labels */
    int ncol;
    const char *const *labels;
    int label_line = 0;
    if (fmt != SO_FMT_DAT) {
        label_line = ln[label_idx].no;
        char *copy = ln[label_idx].s;
        ncol = split_fields(copy, &fields, &fcap);
        if (ncol < 0) { rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", name); goto done; }
        double x;
        if (parse_num(fields[0], &x) == 0) {
            rc = so_error_at(err, SO_EINPUT, name, label_line,
                             "expected the column labels after endheader, found numbers");
            goto done;
        }
        if (strcasecmp(fields[0], "time")) {
            rc = so_error_at(err, SO_EINPUT, name, label_line,
                             "the first column is '%s'; it must be 'time'", fields[0]);
            goto done;
        }
        int dup_a = 0, dup_b = 0;
        if (find_duplicate((const char *const *)fields, ncol, &dup_a, &dup_b)) {
            rc = so_error_at(err, SO_EINPUT, name, label_line,
                             "column label '%s' appears twice (columns %d and %d)",
                             fields[dup_a], dup_a + 1, dup_b + 1);
            goto done;
        }
        if (h.datacolumns >= 0 && h.datacolumns != ncol) {
            rc = so_error_at(err, SO_EINPUT, name, h.datacolumns_line,
                             "datacolumns says %ld but the label line (line %d) has %d columns",
                             h.datacolumns, label_line, ncol);
            goto done;
        }
        if (h.ncols_kv >= 0 && h.ncols_kv != ncol) {
            rc = so_error_at(err, SO_EINPUT, name, h.ncols_line,
                             "nColumns=%ld but the label line (line %d) has %d columns",
                             h.ncols_kv, label_line, ncol);
            goto done;
        }
        label_tok = malloc((size_t)ncol * sizeof *label_tok);
        if (!label_tok) { rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", name); goto done; }
        memcpy(label_tok, fields, (size_t)ncol * sizeof *label_tok);
        label_tok[0] = "time";
        labels = label_tok;
    } else {
        /* column count from the first row */
        char *tmp = strdup(ln[first_text].s);
        ncol = tmp ? split_fields(tmp, &fields, &fcap) : -1;
        if (ncol < 0) { free(tmp); rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", name); goto done; }
        for (int c = 0; c < ncol; c++) {
            double x;
            if (parse_num(fields[c], &x) == 1) {
                rc = so_error_at(err, SO_EINPUT, name, ln[first_text].no,
                                 "no 'endheader' line, and this first line is not numeric "
                                 "data ('%s'): expected a SIMM or OpenSim header, or a "
                                 "headerless .dat", fields[c]);
                free(tmp);
                goto done;
            }
        }
        free(tmp);
        if (opts->dat_labels) {
            if (opts->dat_nlabels != ncol) {
                rc = so_error_at(err, SO_EINPUT, name, ln[first_text].no,
                                 "the .dat row has %d columns but %d column labels were given",
                                 ncol, opts->dat_nlabels);
                goto done;
            }
            labels = opts->dat_labels;
        } else {
            if (ncol != 7 && ncol != 13 && ncol != 19) {
                rc = so_error_at(err, SO_EINPUT, name, ln[first_text].no,
                                 "the .dat row has %d columns; the .dat layout is time, "
                                 "q1..q6 [, u1..u6 [, udot1..udot6]] (7, 13 or 19 columns)",
                                 ncol);
                goto done;
            }
            labels = dat_default_labels;
        }
        for (int a = 0; a < ncol; a++)
            for (int b = a + 1; b < ncol; b++)
                if (!strcmp(labels[a], labels[b])) {
                    rc = so_error_at(err, SO_EINPUT, name, 0,
                                     "column label '%s' given twice", labels[a]);
                    goto done;
                }
    }

    /* count rows */
    int nrow = 0;
    for (int i = body_start; i < nlines; i++)
        if (!is_blank(ln[i].s)) nrow++;
    mo = so_motion_create(nrow, ncol, labels);
    free(label_tok);
    label_tok = NULL;
    if (!mo || !(mo->line = calloc((size_t)(nrow > 0 ? nrow : 1), sizeof *mo->line))) {
        rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", name);
        goto done;
    }
    if (nrow == 0) {
        rc = so_error_at(err, SO_EINPUT, name, fmt == SO_FMT_DAT ? 0 : label_line,
                         "no data rows after the column labels");
        goto done;
    }
    int r = 0;
    for (int i = body_start; i < nlines; i++) {
        if (is_blank(ln[i].s)) continue;
        int nf = split_fields(ln[i].s, &fields, &fcap);
        if (nf < 0) { rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", name); goto done; }
        if (nf != ncol) {
            rc = so_error_at(err, SO_EINPUT, name, ln[i].no,
                             "row has %d fields, expected %d (%s)%s", nf, ncol,
                             fmt == SO_FMT_DAT ? "as many as the first row" : "one per column label",
                             nf < ncol ? ": truncated row?" : "");
            goto done;
        }
        for (int c = 0; c < ncol; c++) {
            double x;
            int e = parse_num(fields[c], &x);
            if (e) {
                rc = so_error_at(err, SO_EINPUT, name, ln[i].no,
                                 "field %d (column '%s') is %s: '%s'", c + 1, mo->label[c],
                                 e == 1 ? "not a number" : "not finite (NaN/Inf/overflow)",
                                 fields[c]);
                goto done;
            }
            so_motion_set(mo, r, c, x);
        }
        mo->line[r] = ln[i].no;
        if (r > 0) {
            double tp = so_motion_get(mo, r - 1, 0), t = so_motion_get(mo, r, 0);
            if (!(t > tp)) {
                rc = so_error_at(err, SO_EINPUT, name, ln[i].no,
                                 "time %.10g %s the previous row's %.10g (line %d): time must "
                                 "increase strictly", t, t == tp ? "repeats" : "is before",
                                 tp, mo->line[r - 1]);
                goto done;
            }
        }
        r++;
    }
    if (h.datarows >= 0 && h.datarows != nrow) {
        rc = so_error_at(err, SO_EINPUT, name, h.datarows_line,
                         "datarows says %ld but the file has %d data rows", h.datarows, nrow);
        goto done;
    }
    if (h.nrows_kv >= 0 && h.nrows_kv != nrow) {
        rc = so_error_at(err, SO_EINPUT, name, h.nrows_line,
                         "nRows=%ld but the file has %d data rows", h.nrows_kv, nrow);
        goto done;
    }
    if (nrow < MIN_ROWS) {
        rc = so_error_at(err, SO_EINPUT, name, mo->line[nrow - 1],
                         "only %d data row%s; at least %d are needed", nrow,
                         nrow == 1 ? "" : "s", MIN_ROWS);
        goto done;
    }

    mo->format = fmt;
    snprintf(mo->path, sizeof mo->path, "%s", name);
    if (h.have_name && h.name[0]) snprintf(mo->name, sizeof mo->name, "%s", h.name);
    else so_path_stem(name, mo->name, sizeof mo->name);
    snprintf(mo->comment, sizeof mo->comment, "%s", h.comment);
    mo->header_lines = fmt == SO_FMT_DAT ? 0 : ln[label_idx].no;
    if (opts->units == SO_UNITS_DEG) mo->in_degrees = 1;
    else if (opts->units == SO_UNITS_RAD) mo->in_degrees = 0;
    else if (h.in_degrees >= 0) mo->in_degrees = h.in_degrees;
    else if (fmt == SO_FMT_SIMM || fmt == SO_FMT_DAT) mo->in_degrees = 1; /* their convention */
    else mo->in_degrees = guess_degrees(mo);
    rc = check_units(name, mo, err);

done:
    free(label_tok);
    free(fields);
    free(ln);
    free(buf);
    if (rc) { so_motion_free(mo); mo = NULL; }
    *out = mo;
    return rc;
}

int so_motion_read(const char *path, const so_motion_read_opts *opts,
                   so_motion **out, so_error *err)
{
    *out = NULL;
    char *text = NULL;
    size_t n = 0;
    int rc = so_read_file(path, 0, &text, &n, err);
    if (rc) return rc;
    if (memchr(text, '\0', n)) {
        free(text);
        return so_error_set(err, SO_EINPUT, "%s: binary file (contains NUL bytes)", path);
    }
    rc = so_motion_parse(text, path, opts, out, err);
    free(text);
    return rc;
}
