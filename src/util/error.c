/* Error reporting and the wall clock. */
#include "swingopt/common.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

int so_error_set(so_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->code = code;
    }
    return code;
}

int so_error_at(so_error *err, int code, const char *file, int line,
                const char *fmt, ...)
{
    if (!err) return code;
    int n = !file     ? 0 /* no location: the message alone */
            : line > 0 ? snprintf(err->msg, sizeof err->msg, "%s:%d: ", file, line)
                       : snprintf(err->msg, sizeof err->msg, "%s: ", file);
    if (n < 0 || (size_t)n >= sizeof err->msg) n = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg + n, sizeof err->msg - (size_t)n, fmt, ap);
    va_end(ap);
    err->code = code;
    return code;
}

void so_error_clear(so_error *err)
{
    if (err) { err->code = SO_OK; err->msg[0] = '\0'; }
}

double so_wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
