/* Output plans: every input and output of a command, checked for
 * collisions before anything runs, and written all or nothing. */
#define _GNU_SOURCE
#include "swingopt/common.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct entry {
    char *path;          /* as given */
    char *what;          /* "--out", ... */
    char *canon;         /* realpath of the directory + "/" + name (NULL: unknown) */
    char *dir;           /* the deepest existing directory on the way (NULL: unknown) */
    int exists;          /* stat succeeded (following symlinks) */
    int special;         /* exists, not a regular file nor a directory */
    int isdir;
    int bad_parent;      /* an ancestor exists and is not a directory */
    dev_t dev;
    ino_t ino;
    int output;
    char *tmp;           /* staged temporary name (outputs; NULL: none) */
    int in_place;        /* staged as the path itself */
} entry;

struct so_outplan {
    entry *e;
    int n, cap;
    int (*cancel)(void *);
    void *cancel_user;
    int cancelled_at_start;
};

so_outplan *so_outplan_create(void) { return calloc(1, sizeof(so_outplan)); }

void so_outplan_free(so_outplan *p)
{
    if (!p) return;
    so_outplan_abort(p);
    for (int i = 0; i < p->n; i++) {
        free(p->e[i].path);
        free(p->e[i].what);
        free(p->e[i].canon);
        free(p->e[i].dir);
    }
    free(p->e);
    free(p);
}

void so_outplan_set_cancel(so_outplan *p, int (*cancel)(void *), void *user)
{
    p->cancel = cancel;
    p->cancel_user = user;
    p->cancelled_at_start = cancel ? cancel(user) != 0 : 0;
}

/* The canonical name of path: its realpath when it exists; else the
 * realpath of its deepest existing ancestor followed by the rest of the
 * path with "." and ".." resolved by name (those directories do not exist
 * yet, so no link can be among them).  *ancestor_not_dir is set when that
 * ancestor is not a directory (the path can never be created); *ancestor
 * gets that ancestor (NULL when the path exists). */
static char *canonical(const char *path, int *ancestor_not_dir, char **ancestor)
{
    *ancestor_not_dir = 0;
    *ancestor = NULL;
    char *full = realpath(path, NULL);
    if (full) return full;
    size_t n = strlen(path);
    char *buf = malloc(n + 3);
    if (!buf) return NULL;
    memcpy(buf, path, n + 1);
    /* the deepest existing ancestor: cut the last component until realpath
     * takes the rest ("." when the path is relative and no part exists) */
    char *base = NULL;
    size_t cut = n;
    while (!base) {
        while (cut > 0 && buf[cut - 1] == '/') cut--;
        while (cut > 0 && buf[cut - 1] != '/') cut--;
        if (cut == 0) {
            base = realpath(path[0] == '/' ? "/" : ".", NULL);
            break;
        }
        size_t end = cut > 1 ? cut - 1 : cut; /* "f/" of a file fails: ask for "f" */
        char keep = buf[end];
        buf[end] = '\0';
        base = realpath(buf, NULL);
        buf[end] = keep;
        if (!base && cut == 1) break;
    }
    if (!base) {
        free(buf);
        return NULL;
    }
    struct stat st;
    if (stat(base, &st) == 0 && !S_ISDIR(st.st_mode)) *ancestor_not_dir = 1;
    size_t cap = strlen(base) + n + 2;
    char *out = malloc(cap);
    if (!out) {
        free(base);
        free(buf);
        return NULL;
    }
    snprintf(out, cap, "%s", strcmp(base, "/") ? base : "");
    *ancestor = base;
    size_t len = strlen(out);
    for (char *tok = strtok(buf + cut, "/"); tok; tok = strtok(NULL, "/")) {
        if (!strcmp(tok, ".")) continue;
        if (!strcmp(tok, "..")) {
            char *sl = strrchr(out, '/');
            if (sl) *sl = '\0';
            len = strlen(out);
            continue;
        }
        len += (size_t)snprintf(out + len, cap - len, "/%s", tok);
    }
    if (!out[0]) strcpy(out, "/");
    free(buf);
    return out;
}

static int add(so_outplan *p, const char *path, const char *what, int output, so_error *err)
{
    if (!path || !path[0]) return SO_OK;
    if (p->n == p->cap) {
        int cap = p->cap ? 2 * p->cap : 16;
        entry *ne = realloc(p->e, (size_t)cap * sizeof *ne);
        if (!ne) return so_error_set(err, SO_EENV, "out of memory");
        p->e = ne;
        p->cap = cap;
    }
    entry *e = &p->e[p->n];
    memset(e, 0, sizeof *e);
    e->path = strdup(path);
    e->what = strdup(what ? what : "");
    if (!e->path || !e->what) {
        free(e->path);
        free(e->what);
        return so_error_set(err, SO_EENV, "out of memory");
    }
    e->output = output;
    struct stat st;
    if (stat(path, &st) == 0) {
        e->exists = 1;
        e->dev = st.st_dev;
        e->ino = st.st_ino;
        e->isdir = S_ISDIR(st.st_mode);
        e->special = !S_ISREG(st.st_mode) && !e->isdir;
    }
    e->canon = canonical(path, &e->bad_parent, &e->dir);
    if (e->canon && !e->dir) {
        /* it exists: its own directory receives the staged file */
        const char *sl = strrchr(e->canon, '/');
        e->dir = sl == e->canon ? strdup("/") : strndup(e->canon, (size_t)(sl ? sl - e->canon : 0));
    }
    p->n++;
    return SO_OK;
}

int so_outplan_input(so_outplan *p, const char *path, const char *what, so_error *err)
{
    return add(p, path, what, 0, err);
}

int so_outplan_output(so_outplan *p, const char *path, const char *what, so_error *err)
{
    return add(p, path, what, 1, err);
}

static int same_file(const entry *a, const entry *b)
{
    if (a->exists && b->exists) return a->dev == b->dev && a->ino == b->ino;
    return a->canon && b->canon && !strcmp(a->canon, b->canon);
}

/* Whether the output can be written at all, asked before anything is
 * computed: an existing special file (written in place) must be writable;
 * otherwise the deepest existing directory on the way to it must let us
 * create entries (the staged file and any missing directories go there).
 * A permission or read-only file system is then reported up front (exit 4)
 * instead of after the computation. */
static int check_writable(const entry *o, so_error *err)
{
    if (o->special) {
        if (faccessat(AT_FDCWD, o->path, W_OK, AT_EACCESS) == 0) return SO_OK;
        int x = errno;
        return so_error_set(err, so_errno_status(x), "%s %s: cannot be written: %s", o->what, o->path,
                            strerror(x));
    }
    if (!o->dir) return SO_OK; /* unknown: the write will tell */
    struct stat st;
    if (stat(o->dir, &st) != 0 || !S_ISDIR(st.st_mode) || faccessat(AT_FDCWD, o->dir, W_OK | X_OK, AT_EACCESS) == 0)
        return SO_OK;
    int x = errno;
    return so_error_set(err, so_errno_status(x), "%s %s: cannot be written: %s: %s", o->what, o->path, o->dir,
                        strerror(x));
}

int so_outplan_check(const so_outplan *p, so_error *err)
{
    for (int i = 0; i < p->n; i++) {
        const entry *o = &p->e[i];
        if (!o->output) continue;
        if (o->isdir) return so_error_set(err, SO_EINPUT, "%s %s: is a directory, not a file", o->what, o->path);
        /* "out/", "x/." name a directory even before it exists: refused
         * here, not after the computation (and after creating it) */
        const char *base = strrchr(o->path, '/');
        base = base ? base + 1 : o->path;
        if (!*base || !strcmp(base, ".") || !strcmp(base, ".."))
            return so_error_set(err, SO_EINPUT, "%s %s: names a directory, not a file", o->what, o->path);
        if (o->bad_parent)
            return so_error_set(err, SO_EINPUT, "%s %s: cannot be created: a file is in the way of its directory",
                                o->what, o->path);
        for (int j = 0; j < p->n; j++) {
            const entry *x = &p->e[j];
            if (j == i || !same_file(o, x)) continue;
            if (!x->output)
                return so_error_set(err, SO_EINPUT,
                                    "%s %s is the same file as %s %s: refusing to overwrite "
                                    "an input", o->what, o->path, x->what, x->path);
            /* two outputs on one device (/dev/null twice) do no harm */
            if (j < i && !o->special)
                return so_error_set(err, SO_EINPUT, "%s %s and %s %s are the same file", x->what, x->path,
                                    o->what, o->path);
        }
    }
    for (int i = 0; i < p->n; i++)
        if (p->e[i].output) {
            int rc = check_writable(&p->e[i], err);
            if (rc) return rc;
        }
    return SO_OK;
}

const char *so_outplan_stage(so_outplan *p, const char *path, so_error *err)
{
    entry *e = NULL;
    for (int i = 0; i < p->n && !e; i++)
        if (p->e[i].output && !strcmp(p->e[i].path, path) && !p->e[i].tmp) e = &p->e[i];
    if (!e) {
        /* not planned: plan it now (the check was the caller's) */
        if (so_outplan_output(p, path, "output", err)) return NULL;
        e = &p->e[p->n - 1];
    }
    if (so_path_is_special(path)) {
        e->in_place = 1;
        e->tmp = strdup(path);
        if (!e->tmp) so_error_set(err, SO_EENV, "out of memory");
        return e->tmp;
    }
    if (so_make_parent_dirs(path, err)) return NULL;
    size_t n = strlen(path) + 32;
    char *tmp = malloc(n);
    if (!tmp) {
        so_error_set(err, SO_EENV, "out of memory");
        return NULL;
    }
    int fd = so_temp_beside(path, tmp, n, err);
    if (fd < 0) {
        free(tmp);
        return NULL;
    }
    close(fd);
    e->tmp = tmp;
    return tmp;
}

int so_outplan_commit(so_outplan *p, so_error *err)
{
    if (p->cancel && !p->cancelled_at_start && p->cancel(p->cancel_user)) {
        so_outplan_abort(p);
        return so_error_set(err, SO_EINTERRUPT, "interrupted while writing the outputs: none was written");
    }
    int rc = SO_OK;
    for (int i = 0; i < p->n; i++) {
        entry *e = &p->e[i];
        if (!e->tmp || e->in_place) continue;
        if (!rc && rename(e->tmp, e->path) != 0) {
            int x = errno;
            rc = so_error_set(err, so_errno_status(x), "%s: cannot rename into place: %s", e->path, strerror(x));
        }
        if (rc) unlink(e->tmp);
        free(e->tmp);
        e->tmp = NULL;
    }
    for (int i = 0; i < p->n; i++) {
        free(p->e[i].tmp);
        p->e[i].tmp = NULL;
    }
    return rc;
}

void so_outplan_explain(const so_outplan *p, so_error *err)
{
    if (!err) return;
    for (int i = 0; i < p->n; i++) {
        const entry *e = &p->e[i];
        if (!e->tmp || e->in_place) continue;
        char *at = strstr(err->msg, e->tmp);
        if (!at) continue;
        char buf[sizeof err->msg];
        snprintf(buf, sizeof buf, "%.*s%s%s", (int)(at - err->msg), err->msg, e->path, at + strlen(e->tmp));
        memcpy(err->msg, buf, sizeof buf);
    }
}

void so_outplan_abort(so_outplan *p)
{
    for (int i = 0; i < p->n; i++) {
        entry *e = &p->e[i];
        if (e->tmp && !e->in_place) unlink(e->tmp);
        free(e->tmp);
        e->tmp = NULL;
    }
}
