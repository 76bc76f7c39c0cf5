/* Result files of sweeps: CSV fields, reading rows back (resume, merge),
 * and merging shards. */
#include "sweep_internal.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void so_csv_field(const char *in, char *out, size_t n)
{
    int quote = strpbrk(in, ",\"\n\r") != NULL;
    size_t j = 0;
    if (n == 0) return;
    if (quote && j + 1 < n) out[j++] = '"';
    for (const char *p = in; *p && j + 3 < n; p++) {
        char c = *p;
        if (c == '\n' || c == '\r') c = ' ';
        if (c == '"') out[j++] = '"';
        out[j++] = c;
    }
    if (quote && j + 1 < n) out[j++] = '"';
    out[j] = '\0';
}

int so_csv_split(const char *line, char *buf, size_t bufsz, char **fields, int max)
{
    size_t len = strlen(line);
    if (len + 1 > bufsz) return -1;
    int nf = 0;
    size_t j = 0;
    const char *p = line;
    for (;;) {
        if (nf == max) return -1;
        fields[nf++] = buf + j;
        if (*p == '"') {
            p++;
            for (;;) {
                if (!*p) return -1;
                if (*p == '"') {
                    if (p[1] == '"') { buf[j++] = '"'; p += 2; continue; }
                    p++;
                    break;
                }
                buf[j++] = *p++;
            }
            if (*p && *p != ',') return -1;
        } else {
            while (*p && *p != ',') buf[j++] = *p++;
        }
        buf[j++] = '\0';
        if (!*p) break;
        p++; /* the comma */
    }
    return nf;
}

static int count_fields(const char *line)
{
    size_t n = strlen(line) + 1;
    char *buf = malloc(n);
    char **f = malloc(sizeof *f * 4096);
    int k = buf && f ? so_csv_split(line, buf, n, f, 4096) : -1;
    free(buf);
    free(f);
    return k;
}

static int add_row(so_csv_rows *r, int index, const char *line, size_t len)
{
    if (r->n == r->cap) {
        int nc = r->cap ? 2 * r->cap : 256;
        int *ni = realloc(r->index, (size_t)nc * sizeof *ni);
        if (!ni) return -1;
        r->index = ni;
        char **nl = realloc(r->line, (size_t)nc * sizeof *nl);
        if (!nl) return -1;
        r->line = nl;
        r->cap = nc;
    }
    char *c = malloc(len + 1);
    if (!c) return -1;
    memcpy(c, line, len);
    c[len] = '\0';
    r->index[r->n] = index;
    r->line[r->n] = c;
    r->n++;
    return 0;
}

int so_csv_rows_read(const char *path, int ncol, so_csv_rows *r, so_error *err)
{
    memset(r, 0, sizeof *r);
    char *text = NULL;
    size_t len = 0;
    errno = 0;
    int rc = so_read_file(path, so_input_limit(SO_INPUT_CSV), &text, &len, err);
    if (rc == SO_EINPUT && errno == ENOENT) { /* no file yet: a fresh run */
        so_error_clear(err);
        return -1;
    }
    if (rc) return rc;
    char *p = text;
    /* header and columns */
    char *nl1 = strchr(p, '\n');
    /* a journal lists the files the sweep read between header and columns */
    char *cols = nl1 ? nl1 + 1 : NULL;
    while (cols && !strncmp(cols, "# input ", 8)) {
        char *e = strchr(cols, '\n');
        cols = e ? e + 1 : NULL;
    }
    char *nl2 = cols ? strchr(cols, '\n') : NULL;
    if (!nl1 || !nl2 || strncmp(p, "# swingopt sweep ", 17)) {
        int empty_or_cut = !nl2 && !strncmp(p, "# swingopt sweep ", strlen(p) < 17 ? strlen(p) : 17);
        free(text);
        so_error_set(err, SO_EINPUT, "%s:1: not a swingopt sweep result (no '# swingopt "
                     "sweep' header line and column line)", path);
        return empty_or_cut ? -2 : SO_EINPUT;
    }
    snprintf(r->header, sizeof r->header, "%.*s", (int)(nl1 - p), p);
    snprintf(r->columns, sizeof r->columns, "%.*s", (int)(nl2 - cols), cols);
    if (cols > nl1 + 1 && (r->inputs = malloc((size_t)(cols - nl1)))) {
        size_t j = 0;
        for (char *q = nl1 + 1; q < cols; q = strchr(q, '\n') + 1) {
            size_t l = (size_t)(strchr(q, '\n') - q) - 8;
            memcpy(r->inputs + j, q + 8, l);
            j += l;
            r->inputs[j++] = '\n';
        }
        r->inputs[j] = '\0';
    }
    if (ncol <= 0) ncol = count_fields(r->columns);
    p = nl2 + 1;
    r->good_bytes = (long)(p - text);
    while (*p) {
        char *nl = strchr(p, '\n');
        if (!nl) {            /* an interrupted write: not a row */
            r->bad_lines++;
            break;
        }
        *nl = '\0';
        int nf = count_fields(p);
        char *end = NULL;
        long idx = strtol(p, &end, 10);
        int ok = nf == ncol && end != p && *end == ',' && idx >= 0 && idx < SO_SWEEP_MAX_POINTS;
        if (ok) {
            *nl = '\n';
            if (add_row(r, (int)idx, p, (size_t)(nl - p + 1))) {
                rc = so_error_set(err, SO_EENV, "%s: out of memory", path);
                break;
            }
        } else {
            r->bad_lines++;
        }
        p = nl + 1;
        r->good_bytes = (long)(p - text);
    }
    free(text);
    if (rc) so_csv_rows_free(r);
    return rc;
}

void so_csv_rows_free(so_csv_rows *r)
{
    for (int i = 0; i < r->n; i++) free(r->line[i]);
    free(r->line);
    free(r->index);
    free(r->inputs);
    memset(r, 0, sizeof *r);
}

/* "# swingopt sweep NAME: N points, task T, id HEX[, shard K/M]": the part
 * before ", shard", and N. */
static int base_header(const char *h, char *base, size_t n, int *npoints)
{
    snprintf(base, n, "%s", h);
    char *sh = strstr(base, ", shard ");
    if (sh) *sh = '\0';
    const char *colon = strstr(base, ": ");
    if (!colon || sscanf(colon + 2, "%d points", npoints) != 1 || *npoints < 1) return -1;
    return 0;
}

/* a row of a merge: its point, its line and the file it came from */
typedef struct merge_row {
    int index;
    char *line;
    const char *from;
} merge_row;

static int by_index(const void *a, const void *b)
{
    const merge_row *x = a, *y = b;
    return (x->index > y->index) - (x->index < y->index);
}

/* Memory grows with the rows read, not with the point count a header
 * claims: the rows are collected, sorted, then checked. */
int so_sweep_merge(const char *const *inputs, int n, const char *out, int allow_partial,
                   so_error *err)
{
    if (n < 1) return so_error_set(err, SO_EINPUT, "merge: no input files");
    char base[512] = "", columns[4096] = "";
    int npoints = 0, rc = SO_OK;
    merge_row *row = NULL;
    size_t nrow = 0, cap = 0;
    for (int k = 0; k < n && !rc; k++) {
        so_csv_rows r;
        int got = so_csv_rows_read(inputs[k], 0, &r, err);
        if (got == -1) { rc = so_error_set(err, SO_EINPUT, "%s: no such file", inputs[k]); break; }
        if (got) { rc = SO_EINPUT; break; }
        char b[512];
        int np = 0;
        if (base_header(r.header, b, sizeof b, &np)) {
            rc = so_error_set(err, SO_EINPUT, "%s:1: cannot read the point count from '%s'",
                              inputs[k], r.header);
        } else if (k == 0) {
            snprintf(base, sizeof base, "%s", b);
            snprintf(columns, sizeof columns, "%s", r.columns);
            npoints = np;
        } else if (strcmp(b, base) || strcmp(r.columns, columns)) {
            rc = so_error_set(err, SO_EINPUT,
                              "%s is from another sweep than %s:\n  '%s'\n  '%s'\n(the id is a "
                              "hash of the sweep's points and problem)", inputs[k], inputs[0], b, base);
        }
        if (!rc && r.bad_lines)
            fprintf(stderr, "swingopt merge: %s: %d incomplete or malformed line%s skipped\n",
                    inputs[k], r.bad_lines, r.bad_lines == 1 ? "" : "s");
        for (int i = 0; !rc && i < r.n; i++) {
            if (r.index[i] >= npoints) {
                rc = so_error_set(err, SO_EINPUT, "%s: row of point %d, but the sweep has %d points",
                                  inputs[k], r.index[i], npoints);
                break;
            }
            if (nrow == cap) {
                size_t nc = cap ? 2 * cap : 256;
                merge_row *nr = realloc(row, nc * sizeof *nr);
                if (!nr) { rc = so_error_set(err, SO_EENV, "out of memory"); break; }
                row = nr;
                cap = nc;
            }
            row[nrow++] = (merge_row){r.index[i], r.line[i], inputs[k]};
            r.line[i] = NULL;
        }
        so_csv_rows_free(&r);
    }
    /* sorted by point; a point in two files must have equal rows (one kept) */
    if (!rc && nrow) qsort(row, nrow, sizeof *row, by_index);
    size_t distinct = 0;
    int first_missing = -1;
    for (size_t i = 0; !rc && i < nrow; i++) {
        if (i && row[i].index == row[i - 1].index) {
            if (strcmp(row[i].line, row[i - 1].line))
                rc = so_error_set(err, SO_EINPUT,
                                  "point %d differs between %s and %s (results of different "
                                  "builds or options?)", row[i].index, row[i - 1].from, row[i].from);
            free(row[i].line);
            row[i].line = NULL;
            continue;
        }
        if (first_missing < 0 && row[i].index != (int)distinct) first_missing = (int)distinct;
        distinct++;
    }
    int missing = npoints - (int)distinct;
    if (!rc && missing && first_missing < 0) first_missing = (int)distinct;
    if (!rc && missing && !allow_partial)
        rc = so_error_set(err, SO_EINPUT,
                          "merge: %d of %d points missing (first: %d); are all shards complete? "
                          "(--allow-partial writes what there is)", missing, npoints, first_missing);
    if (!rc) {
        so_outfile of;
        rc = so_file_open(&of, out, err);
        if (!rc) {
            FILE *fp = of.fp;
            fprintf(fp, "%s\n%s\n", base, columns);
            for (size_t i = 0; i < nrow; i++)
                if (row[i].line) fputs(row[i].line, fp);
            rc = so_file_commit(&of, err);
        }
    }
    for (size_t i = 0; i < nrow; i++) free(row[i].line);
    free(row);
    return rc;
}
