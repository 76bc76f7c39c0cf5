/* Helpers for the lab tests: scratch directories, running the program,
 * reading files, and finding numbers in report.md. */
#ifndef SWINGOPT_TEST_LAB_UTIL_H
#define SWINGOPT_TEST_LAB_UTIL_H

#include "../files.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static inline char *scratch(char *buf, size_t n, const char *tag)
{
    snprintf(buf, n, "/tmp/swingopt_lab_%s_XXXXXX", tag);
    return mkdtemp(buf);
}

static inline int run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* rm -rf of a scratch directory made by scratch() */
static inline void rm_tree(const char *dir)
{
    if (strncmp(dir, "/tmp/swingopt_lab_", 18) == 0) run("rm -rf '%s'", dir);
}

static inline int exists(const char *dir, const char *file)
{
    char p[4400];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, file);
    return stat(p, &st) == 0 && st.st_size > 0;
}

/* Run a shell command line; its exit status (or -1). */
static inline int run(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static inline int run(const char *fmt, ...)
{
    char cmd[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    return st >= 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The text from the first occurrence of `after` (NULL: start) to the next
 * heading line ("\n#") after it. */
static inline void region(const char *md, const char *after, const char **b, const char **e)
{
    *b = after ? strstr(md, after) : md;
    if (!*b) { *e = NULL; return; }
    const char *p = strstr(*b + 1, "\n#");
    *e = p ? p : *b + strlen(*b);
}

/* Cell `col` (0 = the label) of the table row "| label | ..." in the region
 * after `after`; copied to out.  1 if found. */
static inline int cell_text(const char *md, const char *after, const char *label, int col, char *out,
                            size_t n)
{
    const char *b, *e;
    region(md, after, &b, &e);
    if (!b) return 0;
    char key[300];
    snprintf(key, sizeof key, "\n| %s |", label);
    const char *r = strstr(b, key);
    if (!r || r >= e) return 0;
    r += 1;  /* at the first pipe */
    for (int c = 0; c <= col; c++) {
        r = strchr(r, '|');
        if (!r) return 0;
        r++;
    }
    while (*r == ' ') r++;
    const char *end = strchr(r, '|');
    if (!end) return 0;
    while (end > r && end[-1] == ' ') end--;
    size_t len = (size_t)(end - r);
    if (len >= n) len = n - 1;
    memcpy(out, r, len);
    out[len] = '\0';
    return 1;
}

/* Half a unit of the last printed digit of a number as text ("1.23" ->
 * 0.005, "4.5e-07" -> 5e-09, "12" -> 0.5). */
static inline double print_tol(const char *s)
{
    const char *dot = strchr(s, '.'), *ex = strpbrk(s, "eE");
    int dec = 0;
    if (dot) {
        const char *p = dot + 1;
        while (*p >= '0' && *p <= '9') p++, dec++;
    }
    int e10 = ex ? atoi(ex + 1) : 0;
    return 0.5 * pow(10.0, e10 - dec);
}

/* The number in a cell; tol gets its print resolution.  NaN if absent. */
static inline double cell_num(const char *md, const char *after, const char *label, int col, double *tol)
{
    char buf[128];
    if (!cell_text(md, after, label, col, buf, sizeof buf)) return NAN;
    char *end = NULL;
    double x = strtod(buf, &end);
    if (end == buf) return NAN;
    if (tol) *tol = print_tol(buf);
    return x;
}

/* The number right after the text `prefix` in the region after `after`. */
static inline double text_num(const char *md, const char *after, const char *prefix, double *tol)
{
    const char *b, *e;
    region(md, after, &b, &e);
    if (!b) return NAN;
    const char *p = strstr(b, prefix);
    if (!p || p >= e) return NAN;
    p += strlen(prefix);
    char *end = NULL;
    double x = strtod(p, &end);
    if (end == p) return NAN;
    char buf[64];
    size_t len = (size_t)(end - p) < sizeof buf - 1 ? (size_t)(end - p) : sizeof buf - 1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    if (tol) *tol = print_tol(buf);
    return x;
}

#endif
