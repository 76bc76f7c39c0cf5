/* Small helpers of the problem layer. */
#include "problem_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- metrics and names ------------------------------------------------------- */

int so_metric_index(so_task t, const char *name)
{
    const char *const *names;
    int n = so_task_metrics_names(t, &names);
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name)) return i;
    return -1;
}

void so_run_result_free(so_run_result *r)
{
    if (!r) return;
    so_motion_free(r->motion);
    r->motion = NULL;
}


/* ---- paths in problem files ---------------------------------------------------- */

/* Is value of [section] key a file name?  [problem] model and data (not
 * builtin/default), [sweep] base and out, [plot] file, and a task's
 * options whose argument is FILE... (not none), or SRC naming a file (it
 * has a '.' or '/'; not sampled or consistent). */
static int is_path_entry(const char *section, const char *key, const char *value)
{
    if (!strcmp(section, "problem"))
        return (!strcmp(key, "model") || !strcmp(key, "data")) && strcmp(value, "builtin") &&
               strcmp(value, "default");
    if (!strcmp(section, "sweep")) return !strcmp(key, "base") || !strcmp(key, "out");
    if (!strcmp(section, "plot")) return !strcmp(key, "file") || !strcmp(key, "mark-problem");
    so_task t;
    if (so_task_from_name(section, &t)) return 0;
    const so_task_option *o = so_task_option_find(t, key);
    if (!o || !o->arg) return 0;
    if (!strncmp(o->arg, "FILE", 4)) return strcmp(value, "none") != 0;
    if (!strcmp(o->arg, "SRC")) return strpbrk(value, "./") != NULL;
    return 0;
}

/* dir/rel with "." segments dropped and "NAME/.." pairs folded, into out. */
static void join_normal(const char *dir, const char *rel, char *out, size_t n)
{
    char buf[2 * SO_VALUE_MAX + 2];
    snprintf(buf, sizeof buf, "%s/%s", dir, rel);
    const int absolute = buf[0] == '/';
    const char *seg[sizeof buf / 2 + 1]; /* segments are at least 1 byte and a slash */
    int ns = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, "/", &save); tok; tok = strtok_r(NULL, "/", &save)) {
        if (!strcmp(tok, ".")) continue;
        if (!strcmp(tok, "..") && ns > 0 && strcmp(seg[ns - 1], "..")) {
            ns--;
            continue;
        }
        if (!strcmp(tok, "..") && absolute) continue; /* /.. is / */
        seg[ns++] = tok;
    }
    size_t len = 0;
    out[0] = '\0';
    if (absolute && len + 1 < n) out[len++] = '/', out[len] = '\0';
    for (int i = 0; i < ns; i++)
        len += (size_t)snprintf(out + len, len < n ? n - len : 0, "%s%s", i ? "/" : "", seg[i]);
    if (ns == 0 && !absolute) snprintf(out, n, ".");
}

int so_entry_resolve_path(so_entry *e, const char *dir)
{
    if (!dir[0] || !e->value[0] || e->value[0] == '/' || e->value[0] == '$' ||
        !is_path_entry(e->section, e->key, e->value))
        return SO_OK;
    char out[SO_VALUE_MAX];
    join_normal(dir, e->value, out, sizeof out);
    /* a directory's name ("d/", "d/.", "..") stays one: normalised to "p/d"
     * it named a file, and out = d/ wrote the file p/d */
    const char *base = strrchr(e->value, '/');
    base = base ? base + 1 : e->value;
    size_t lo = strlen(out);
    if ((!*base || !strcmp(base, ".") || !strcmp(base, "..")) && lo && out[lo - 1] != '/' &&
        lo + 1 < sizeof out)
        out[lo] = '/', out[lo + 1] = '\0';
    if (strlen(out) + 1 >= sizeof e->value) return SO_EINPUT;
    snprintf(e->value, sizeof e->value, "%s", out);
    return SO_OK;
}

int so_ptext_read_file(so_ptext *t, const char *path, so_error *err)
{
    int rc = so_ptext_read(t, path, err);
    char dir[SO_PATH_MAX] = "";
    const char *slash = strrchr(path, '/');
    if (slash) snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    /* the entries this file gave (later files replace earlier entries) */
    for (int i = 0; !rc && i < t->n; i++)
        if (!strcmp(t->e[i].file, path) && so_entry_resolve_path(&t->e[i], dir))
            rc = so_error_at(err, SO_EINPUT, path, t->e[i].line,
                             "%s: the file name relative to the problem file's folder is too long",
                             t->e[i].key);
    return rc;
}
