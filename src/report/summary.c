/* Summary files: a thin layer over cJSON addressed by dotted paths. */
#include "swingopt/summary.h"

#include <cjson/cJSON.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct so_summary {
    cJSON *root;
};

const char *const so_summary_joint_names[3] = {"hip_angle", "knee_angle", "ankle_angle"};

so_summary *so_summary_create(void)
{
    so_summary *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->root = cJSON_CreateObject();
    if (!s->root) { free(s); return NULL; }
    return s;
}

void so_summary_free(so_summary *s)
{
    if (!s) return;
    cJSON_Delete(s->root);
    free(s);
}

struct cJSON *so_summary_root(so_summary *s) { return s ? s->root : NULL; }

/* Split path at its last '.', walking (and with create, making) the
 * objects before it.  Returns the parent object and puts the last key in
 * key (a buffer of keysz bytes). */
static cJSON *walk(cJSON *root, const char *path, int create, char *key,
                   size_t keysz, so_error *err)
{
    if (!path || !*path) {
        so_error_set(err, SO_EINPUT, "summary: empty key path");
        return NULL;
    }
    cJSON *obj = root;
    const char *p = path;
    for (;;) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        if (len == 0) {
            so_error_set(err, SO_EINPUT, "summary: key path '%s' has an empty component", path);
            return NULL;
        }
        if (len >= keysz) {
            so_error_set(err, SO_EINPUT, "summary: key in '%s' is too long", path);
            return NULL;
        }
        memcpy(key, p, len);
        key[len] = '\0';
        if (!dot) return obj;
        cJSON *next = cJSON_GetObjectItemCaseSensitive(obj, key);
        if (!next) {
            if (!create) return NULL;
            next = cJSON_AddObjectToObject(obj, key);
            if (!next) {
                so_error_set(err, SO_ENUMERIC, "summary: out of memory");
                return NULL;
            }
        } else if (!cJSON_IsObject(next)) {
            if (create)
                so_error_set(err, SO_EINPUT,
                             "summary: cannot set '%s': '%.*s' is not an object", path,
                             (int)(dot - path), path);
            return NULL;
        }
        obj = next;
        p = dot + 1;
    }
}

/* Put item at path (takes ownership of item in every case). */
static int put(so_summary *s, const char *path, cJSON *item, so_error *err)
{
    if (!s) { cJSON_Delete(item); return so_error_set(err, SO_EINPUT, "summary: NULL summary"); }
    if (!item) return so_error_set(err, SO_ENUMERIC, "summary: out of memory");
    char key[256];
    cJSON *parent = walk(s->root, path, 1, key, sizeof key, err);
    if (!parent) { cJSON_Delete(item); return err ? err->code : SO_EINPUT; }
    int ok = cJSON_GetObjectItemCaseSensitive(parent, key)
                 ? cJSON_ReplaceItemInObjectCaseSensitive(parent, key, item)
                 : cJSON_AddItemToObject(parent, key, item);
    if (!ok) {
        cJSON_Delete(item);
        return so_error_set(err, SO_ENUMERIC, "summary: out of memory");
    }
    return SO_OK;
}

static cJSON *number_or_null(double x)
{
    return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
}

int so_summary_set_number(so_summary *s, const char *path, double x, so_error *err)
{
    return put(s, path, number_or_null(x), err);
}

int so_summary_set_int(so_summary *s, const char *path, long long x, so_error *err)
{
    /* cJSON keeps numbers as doubles: exact up to 2^53. */
    return put(s, path, cJSON_CreateNumber((double)x), err);
}

int so_summary_set_bool(so_summary *s, const char *path, int x, so_error *err)
{
    return put(s, path, cJSON_CreateBool(x != 0), err);
}

int so_summary_set_string(so_summary *s, const char *path, const char *str, so_error *err)
{
    return put(s, path, str ? cJSON_CreateString(str) : cJSON_CreateNull(), err);
}

int so_summary_set_null(so_summary *s, const char *path, so_error *err)
{
    return put(s, path, cJSON_CreateNull(), err);
}

int so_summary_set_array(so_summary *s, const char *path, const double *x, int n,
                         so_error *err)
{
    if (n < 0 || (n > 0 && !x))
        return so_error_set(err, SO_EINPUT, "summary: bad array for '%s'", path ? path : "");
    cJSON *a = cJSON_CreateArray();
    if (!a) return so_error_set(err, SO_ENUMERIC, "summary: out of memory");
    for (int i = 0; i < n; i++) {
        cJSON *v = number_or_null(x[i]);
        if (!v || !cJSON_AddItemToArray(a, v)) {
            cJSON_Delete(v);
            cJSON_Delete(a);
            return so_error_set(err, SO_ENUMERIC, "summary: out of memory");
        }
    }
    return put(s, path, a, err);
}

int so_summary_set_named(so_summary *s, const char *path, int n,
                         const char *const *names, const double *x, so_error *err)
{
    if (n < 0 || (n > 0 && (!x || !names)))
        return so_error_set(err, SO_EINPUT, "summary: bad object for '%s'", path ? path : "");
    cJSON *o = cJSON_CreateObject();
    if (!o) return so_error_set(err, SO_ENUMERIC, "summary: out of memory");
    for (int i = 0; i < n; i++) {
        if (!names[i] || !*names[i]) {
            cJSON_Delete(o);
            return so_error_set(err, SO_EINPUT, "summary: empty name %d in '%s'", i,
                                path ? path : "");
        }
        cJSON *v = number_or_null(x[i]);
        if (!v || !cJSON_AddItemToObject(o, names[i], v)) {
            cJSON_Delete(v);
            cJSON_Delete(o);
            return so_error_set(err, SO_ENUMERIC, "summary: out of memory");
        }
    }
    return put(s, path, o, err);
}

int so_summary_set_joints(so_summary *s, const char *path, const double hka[3],
                          so_error *err)
{
    return so_summary_set_named(s, path, 3, so_summary_joint_names, hka, err);
}

/* cJSON prints 15 significant digits whenever they come back within a
 * relative DBL_EPSILON, which may lose the last bit.  Numbers are written
 * here with the fewest digits (15 to 17) that read back exactly. */
static int exact_numbers(cJSON *node)
{
    for (cJSON *it = node->child; it;) {
        cJSON *next = it->next;
        if (cJSON_IsNumber(it)) {
            char buf[40];
            const double x = it->valuedouble;
            if (!isfinite(x)) {
                snprintf(buf, sizeof buf, "null");
            } else {
                for (int prec = 15; prec <= 17; prec++) {
                    snprintf(buf, sizeof buf, "%.*g", prec, x);
                    if (strtod(buf, NULL) == x) break;
                }
            }
            /* Turn the item into raw text in place (keeps its key). */
            char *text = cJSON_malloc(strlen(buf) + 1);
            if (!text) return 0;
            strcpy(text, buf);
            it->type = cJSON_Raw;
            it->valuestring = text;
        } else if ((cJSON_IsObject(it) || cJSON_IsArray(it)) && !exact_numbers(it)) {
            return 0;
        }
        it = next;
    }
    return 1;
}

char *so_summary_print(const so_summary *s)
{
    if (!s) return NULL;
    cJSON *copy = cJSON_Duplicate(s->root, 1);
    if (!copy) return NULL;
    char *text = exact_numbers(copy) ? cJSON_Print(copy) : NULL;
    cJSON_Delete(copy);
    if (!text) return NULL;
    size_t n = strlen(text);
    char *out = malloc(n + 2);
    if (out) {
        memcpy(out, text, n);
        out[n] = '\n';
        out[n + 1] = '\0';
    }
    cJSON_free(text);
    return out;
}

int so_summary_write(const so_summary *s, const char *path, so_error *err)
{
    char *text = so_summary_print(s);
    if (!text) return so_error_set(err, SO_EENV, "%s: out of memory", path);
    so_outfile of;
    int rc = so_file_open(&of, path, err);
    if (rc) { free(text); return rc; }
    size_t n = strlen(text);
    if (fwrite(text, 1, n, (FILE *)of.fp) != n) {
        int e = errno;
        free(text);
        so_file_abort(&of);
        return so_error_set(err, so_errno_status(e), "%s: write failed: %s", path, strerror(e));
    }
    free(text);
    return so_file_commit(&of, err);
}

int so_summary_parse(const char *text, const char *name, so_summary **out, so_error *err)
{
    *out = NULL;
    if (!name) name = "(json)";
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithOpts(text, &end, 1);
    if (!root) {
        /* cJSON reports where it stopped; turn that into a line number. */
        int line = 1;
        const char *stop = end && end >= text ? end : text;
        for (const char *p = text; p < stop && *p; p++)
            if (*p == '\n') line++;
        if (!*text)
            return so_error_at(err, SO_EINPUT, name, 0, "empty file, expected a JSON object");
        char near[24];
        size_t k = 0;
        for (; k + 1 < sizeof near && stop[k] && stop[k] != '\n' && stop[k] != '\r'; k++)
            near[k] = (unsigned char)stop[k] < 32 ? ' ' : stop[k];
        near[k] = '\0';
        return so_error_at(err, SO_EINPUT, name, line, "invalid JSON near '%s'", near);
    }
    if (!cJSON_IsObject(root)) {
        cJSON_Delete(root);
        return so_error_at(err, SO_EINPUT, name, 1, "top level is not a JSON object");
    }
    so_summary *s = calloc(1, sizeof *s);
    if (!s) {
        cJSON_Delete(root);
        return so_error_set(err, SO_EENV, "%s: out of memory", name);
    }
    s->root = root;
    *out = s;
    return SO_OK;
}

int so_summary_read(const char *path, so_summary **out, so_error *err)
{
    *out = NULL;
    char *buf = NULL;
    size_t n = 0;
    int rc = so_read_file(path, so_input_limit(SO_INPUT_CSV), &buf, &n, err);
    if (rc) return rc;
    if (strlen(buf) != n) {
        free(buf);
        return so_error_set(err, SO_EINPUT, "%s: contains a NUL byte, not JSON text", path);
    }
    rc = so_summary_parse(buf, path, out, err);
    free(buf);
    return rc;
}

static const cJSON *lookup(const so_summary *s, const char *path)
{
    if (!s || !path) return NULL;
    char key[256];
    cJSON *parent = walk(s->root, path, 0, key, sizeof key, NULL);
    return parent ? cJSON_GetObjectItemCaseSensitive(parent, key) : NULL;
}

int so_summary_get_number(const so_summary *s, const char *path, double *x)
{
    const cJSON *v = lookup(s, path);
    if (cJSON_IsNumber(v)) { *x = v->valuedouble; return 1; }
    if (cJSON_IsNull(v)) { *x = NAN; return 0; }
    return -1;
}

const char *so_summary_get_string(const so_summary *s, const char *path)
{
    const cJSON *v = lookup(s, path);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

int so_summary_has(const so_summary *s, const char *path)
{
    return lookup(s, path) != NULL;
}
