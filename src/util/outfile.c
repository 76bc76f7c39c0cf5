/* Atomic output files: write to a new temporary file beside the output,
 * rename it into place when everything was written. */
#define _GNU_SOURCE
#include "swingopt/common.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int so_errno_status(int e)
{
    switch (e) {
    case ENOSPC: case EROFS: case EACCES: case EPERM: case ENOMEM: case EIO: case EFBIG:
    case EMFILE: case ENFILE:
#ifdef EDQUOT
    case EDQUOT:
#endif
        return SO_EENV;
    default: return SO_EINPUT;
    }
}

int so_make_parent_dirs(const char *path, so_error *err)
{
    char buf[4096];
    size_t n = strlen(path);
    if (n >= sizeof buf)
        return so_error_set(err, SO_EINPUT, "%s: path too long", path);
    memcpy(buf, path, n + 1);
    char *slash = strrchr(buf, '/');
    if (!slash || slash == buf) return SO_OK;
    *slash = '\0';
    for (char *p = buf + 1; ; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                int e = errno;
                return so_error_set(err, so_errno_status(e), "%s: cannot create directory %s: %s",
                                    path, buf, strerror(e));
            }
            *p = c;
            if (c == '\0') break;
        }
    }
    return SO_OK;
}

/* The process's umask, read without changing it where /proc tells it
 * (umask(2) sets while it reads: racy with other threads). */
static mode_t current_umask(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (f) {
        char line[256];
        unsigned m;
        while (fgets(line, sizeof line, f))
            if (sscanf(line, "Umask: %o", &m) == 1) {
                fclose(f);
                return (mode_t)m;
            }
        fclose(f);
    }
    mode_t old = umask(022);
    umask(old);
    return old;
}

int so_temp_beside(const char *path, char *tmp, size_t n, so_error *err)
{
    const char *slash = strrchr(path, '/');
    int dir = slash ? (int)(slash - path + 1) : 0;
    const char *name = path + dir;
    if (!*name) return so_error_set(err, SO_EINPUT, "%s: is a directory", path), -1;
    int len = snprintf(tmp, n, "%.*s.so-XXXXXX-%s", dir, path, name);
    if (len < 0 || (size_t)len >= n) return so_error_set(err, SO_EINPUT, "%s: path too long", path), -1;
    int fd = mkostemps(tmp, (int)strlen(name) + 1, O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        tmp[0] = '\0';
        if (e == ENAMETOOLONG) return so_error_set(err, SO_EINPUT, "%s: file name too long", path), -1;
        return so_error_set(err, so_errno_status(e), "%s: cannot write: %s", path, strerror(e)), -1;
    }
    if (fchmod(fd, 0666 & ~current_umask()) != 0) {
        int e = errno;
        close(fd);
        unlink(tmp);
        tmp[0] = '\0';
        return so_error_set(err, so_errno_status(e), "%s: cannot write: %s", path, strerror(e)), -1;
    }
    return fd;
}

int so_path_is_special(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

int so_file_open(so_outfile *of, const char *path, so_error *err)
{
    memset(of, 0, sizeof *of);
    if (!path[0]) return so_error_set(err, SO_EINPUT, "empty output file name");
    if (strlen(path) >= sizeof of->path)
        return so_error_set(err, SO_EINPUT, "%s: path too long", path);
    snprintf(of->path, sizeof of->path, "%s", path);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return so_error_set(err, SO_EINPUT, "%s: is a directory", path);
    if (so_path_is_special(path)) {
        /* a device or FIFO: written in place (renaming over it would
         * replace /dev/null with a file) */
        FILE *fp = fopen(path, "w");
        if (!fp) {
            int e = errno;
            return so_error_set(err, so_errno_status(e), "%s: cannot write: %s", path, strerror(e));
        }
        of->fp = fp;
        return SO_OK;
    }
    int rc = so_make_parent_dirs(path, err);
    if (rc) return rc;
    int fd = so_temp_beside(path, of->tmp, sizeof of->tmp, err);
    if (fd < 0) return err && err->code ? err->code : SO_EINPUT;
    FILE *fp = fdopen(fd, "w");
    if (!fp) {
        int e = errno;
        close(fd);
        unlink(of->tmp);
        of->tmp[0] = '\0';
        return so_error_set(err, so_errno_status(e), "%s: cannot write: %s", path, strerror(e));
    }
    of->fp = fp;
    return SO_OK;
}

int so_file_commit(so_outfile *of, so_error *err)
{
    FILE *fp = of->fp;
    of->fp = NULL;
    if (!fp) return so_error_set(err, SO_EINPUT, "%s: not open", of->path);
    int e = 0;
    if (ferror(fp)) e = errno ? errno : EIO;
    if (fflush(fp) != 0 && !e) e = errno;
    /* fsync of a device or pipe fails with EINVAL: nothing to sync */
    if (!e && fsync(fileno(fp)) != 0 && errno != EINVAL && errno != EROFS) e = errno;
    if (fclose(fp) != 0 && !e) e = errno;
    if (e) {
        if (of->tmp[0]) unlink(of->tmp);
        of->tmp[0] = '\0';
        return so_error_set(err, so_errno_status(e), "%s: write failed: %s", of->path, strerror(e));
    }
    if (of->tmp[0] && rename(of->tmp, of->path) != 0) {
        e = errno;
        unlink(of->tmp);
        of->tmp[0] = '\0';
        return so_error_set(err, so_errno_status(e), "%s: cannot rename into place: %s", of->path,
                            strerror(e));
    }
    of->tmp[0] = '\0';
    return SO_OK;
}

void so_file_abort(so_outfile *of)
{
    if (of->fp) fclose(of->fp);
    of->fp = NULL;
    if (of->tmp[0]) unlink(of->tmp);
    of->tmp[0] = '\0';
}
