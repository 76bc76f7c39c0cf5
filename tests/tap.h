/* Minimal TAP output for the test programs.  Each check prints one
 * "ok N - name" or "not ok N - name" line with the numbers that decided it;
 * main returns tap_done(), non-zero if anything failed. */
#ifndef SWINGOPT_TAP_H
#define SWINGOPT_TAP_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int tap_n = 0, tap_failed = 0;

static inline int tap_ok(int cond, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static inline int tap_ok(int cond, const char *fmt, ...)
{
    va_list ap;
    tap_n++;
    if (!cond) tap_failed++;
    printf("%s %d - ", cond ? "ok" : "not ok", tap_n);
    /* one line: a description that quotes a program's output (which may
     * hold newlines) would otherwise break the TAP stream */
    char buf[4096];
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    for (char *c = buf; *c; c++)
        if (*c == '\n' || *c == '\r') *c = ' ';
    printf("%s\n", buf);
    fflush(stdout);
    return cond;
}

/* |got - want| <= tol, reported with both values. */
#define TAP_NEAR(got, want, tol, name)                                          \
    tap_ok(fabs((double)(got) - (double)(want)) <= (tol) && isfinite((double)(got)), \
           "%s: got %.12g want %.12g (tol %.3g)", name, (double)(got),          \
           (double)(want), (double)(tol))

static inline void tap_skip(const char *why)
{
    tap_n++;
    printf("ok %d # SKIP %s\n", tap_n, why);
    fflush(stdout);
}

static inline int tap_done(void)
{
    printf("1..%d\n", tap_n);
    return tap_failed ? 1 : 0;
}

/* Paths handed in by meson (tests/meson.build). */
static inline const char *tap_env(const char *name, const char *fallback)
{
    const char *v = getenv(name);
    return v && *v ? v : fallback;
}

#endif
