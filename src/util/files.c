/* Reading whole files, and file names. */
#include "swingopt/common.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int so_read_file(const char *path, size_t max_bytes, char **text, size_t *len, so_error *err)
{
    *text = NULL;
    if (len) *len = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        int e = errno;
        so_error_set(err, SO_EINPUT, "%s: cannot open: %s", path, strerror(e));
        errno = e;
        return SO_EINPUT;
    }
    size_t cap = (size_t)1 << 16, n = 0;
    char *buf = malloc(cap);
    int rc = buf ? SO_OK : so_error_set(err, SO_ENUMERIC, "%s: out of memory", path);
    while (!rc) {
        if (cap - n < 4097) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                rc = so_error_set(err, SO_ENUMERIC, "%s: out of memory", path);
                break;
            }
            buf = nb;
            cap *= 2;
        }
        /* at most 8 MiB at a time, polling the process-wide cancel test
         * (common.h) between them */
        if (so_cancel_requested()) {
            rc = so_error_set(err, SO_EINTERRUPT, "%s: interrupted while reading", path);
            break;
        }
        size_t want = cap - n - 1 < ((size_t)8 << 20) ? cap - n - 1 : (size_t)8 << 20;
        size_t got = fread(buf + n, 1, want, fp);
        n += got;
        if (max_bytes && n > max_bytes)
            rc = so_error_set(err, SO_EINPUT, "%s: file too large (over %zu MiB)", path,
                              max_bytes >> 20);
        if (got == 0) break;
    }
    if (!rc && ferror(fp)) rc = so_error_set(err, SO_EINPUT, "%s: read error", path);
    fclose(fp);
    if (rc) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    if (len) *len = n;
    return SO_OK;
}

void so_path_stem(const char *path, char *out, size_t n)
{
    if (!n) return;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(out, n, "%s", base);
    char *dot = strrchr(out, '.');
    if (dot && dot != out) *dot = '\0';
}
