/* Models, swings and torque tables shared by the problems of a sweep: each
 * distinct one is built once (under a lock) and then only read, so every
 * worker thread can use it. */
#include "problem_internal.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { RES_MODEL = 0, RES_SWING };

typedef struct res_item {
    int kind;
    unsigned long long hash;   /* of key: a sweep may hold thousands */
    char *key;
    void *ptr;
} res_item;

static unsigned long long key_hash(const char *s)
{
    unsigned long long h = 1469598103934665603ULL;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) h = (h ^ *p) * 1099511628211ULL;
    return h;
}

struct so_resources {
    pthread_mutex_t mu;
    res_item *it;
    int n, cap;
};

so_resources *so_resources_create(void)
{
    so_resources *r = calloc(1, sizeof *r);
    if (r) pthread_mutex_init(&r->mu, NULL);
    return r;
}

void so_resources_free(so_resources *r)
{
    if (!r) return;
    for (int i = 0; i < r->n; i++) {
        if (r->it[i].kind == RES_MODEL) so_model_free(r->it[i].ptr);
        else so_traj_delete(r->it[i].ptr);
        free(r->it[i].key);
    }
    free(r->it);
    pthread_mutex_destroy(&r->mu);
    free(r);
}

/* under r->mu */
static void *lookup(so_resources *r, int kind, const char *key)
{
    unsigned long long h = key_hash(key);
    for (int i = 0; i < r->n; i++)
        if (r->it[i].hash == h && r->it[i].kind == kind && !strcmp(r->it[i].key, key)) return r->it[i].ptr;
    return NULL;
}

static int insert(so_resources *r, int kind, const char *key, void *ptr)
{
    if (r->n == r->cap) {
        int nc = r->cap ? 2 * r->cap : 16;
        res_item *ni = realloc(r->it, (size_t)nc * sizeof *ni);
        if (!ni) return -1;
        r->it = ni;
        r->cap = nc;
    }
    char *k = strdup(key);
    if (!k) return -1;
    r->it[r->n++] = (res_item){kind, key_hash(key), k, ptr};
    return 0;
}

static void base_key(const so_model_spec *s, char *key, size_t n)
{
    if (s->scaled) snprintf(key, n, "scaled:%.17g:%.17g", s->mass, s->height);
    else if (s->file[0]) snprintf(key, n, "file:%c:%s", s->side ? s->side : 'r', s->file);
    else snprintf(key, n, "builtin");
}

/* under r->mu */
static so_model *base_model(so_resources *r, const so_model_spec *s, const char *file, int line,
                            so_error *err)
{
    char key[SO_PATH_MAX + 64];
    base_key(s, key, sizeof key);
    so_model *m = lookup(r, RES_MODEL, key);
    if (m) return m;
    so_error e = {0};
    if (s->scaled) {
        char *text = so_model_scaled_text(s->mass, s->height, &e);
        if (text) {
            char name[128];
            snprintf(name, sizeof name, "leg scaled to %g kg, %g m", s->mass, s->height);
            m = so_model_parse(text, name, &e);
            free(text);
        }
    } else if (s->file[0]) {
        m = so_model_load(s->file, s->side, &e);
    } else {
        m = so_model_default(&e);
    }
    if (!m) {
        so_error_at(err, e.code ? e.code : SO_EINPUT, file, line, "model: %s", e.msg);
        return NULL;
    }
    if (insert(r, RES_MODEL, key, m)) {
        so_model_free(m);
        so_error_set(err, SO_EENV, "out of memory");
        return NULL;
    }
    return m;
}

const so_model *so_res_model(so_resources *r, const so_model_spec *s, const char *file, int line,
                             so_error *err)
{
    pthread_mutex_lock(&r->mu);
    so_model *base = base_model(r, s, file, line, err);
    if (!base || s->nchange == 0) {
        pthread_mutex_unlock(&r->mu);
        return base;
    }
    /* key: base + the changes in order, values bit-exact */
    char key[8192];
    base_key(s, key, sizeof key);
    so_body_change ch[64];
    for (int i = 0; i < s->nchange; i++) {
        ch[i] = s->change[i];
        size_t used = strlen(key);
        snprintf(key + used, sizeof key - used, "|%s:%d:%a:%a:%a:%a", s->change_name[i],
                 (int)ch[i].kind, ch[i].value, ch[i].at[0], ch[i].at[1], ch[i].at[2]);
    }
    so_model *m = lookup(r, RES_MODEL, key);
    if (m) {
        pthread_mutex_unlock(&r->mu);
        return m;
    }
    for (int i = 0; i < s->nchange; i++) {
        ch[i].body = so_model_body(base, s->change_name[i]);
        if (ch[i].body < 0) {
            char names[512] = "";
            for (int b = 0; b < base->nbody; b++) {
                strncat(names, base->body[b].name, sizeof names - strlen(names) - 2);
                if (b + 1 < base->nbody) strncat(names, ", ", sizeof names - strlen(names) - 1);
            }
            so_error_at(err, SO_EINPUT, s->where_file[i], s->where_line[i],
                        "[model] no body '%s' in %s (bodies: %s)", s->change_name[i],
                        base->source, names);
            pthread_mutex_unlock(&r->mu);
            return NULL;
        }
    }
    so_error e = {0};
    m = so_model_change(base, ch, s->nchange, &e);
    if (!m) {
        /* name the line of the first change as the place */
        so_error_at(err, SO_EINPUT, s->where_file[0], s->where_line[0], "[model] %s", e.msg);
        pthread_mutex_unlock(&r->mu);
        return NULL;
    }
    if (insert(r, RES_MODEL, key, m)) {
        so_model_free(m);
        so_error_set(err, SO_EENV, "out of memory");
        m = NULL;
    }
    pthread_mutex_unlock(&r->mu);
    return m;
}

/* Coordinate names are all a swing depends on (the mapping of columns). */
static void dof_key(const so_model *m, char *key, size_t n)
{
    key[0] = '\0';
    for (int i = 0; i < m->ndof; i++) {
        size_t used = strlen(key);
        snprintf(key + used, n - used, "%s%s:%d", i ? "," : "", m->dof_name[i], m->dof_kind[i]);
    }
}

const so_traj *so_res_swing(so_resources *r, const so_model *m, const char *data, char side,
                             const char *map, const char *file, int line, so_error *err)
{
    char key[SO_PATH_MAX * 3];
    char dk[2048];
    dof_key(m, dk, sizeof dk);
    snprintf(key, sizeof key, "%s|%c|%s|%s", data ? data : "<builtin>", side ? side : 'r',
             map ? map : "", dk);
    pthread_mutex_lock(&r->mu);
    so_traj *s = lookup(r, RES_SWING, key);
    if (!s) {
        so_error e = {0};
        so_map_opts mo = {0};
        mo.side = side;
        mo.map = map && map[0] ? map : NULL;
        int rc = data ? so_swing_read(m, data, &mo, &s, &e) : so_swing_default(m, &s, &e);
        if (rc) {
            s = NULL;
            so_error_at(err, e.code ? e.code : SO_EINPUT, file, line, "data: %s", e.msg);
        } else if (insert(r, RES_SWING, key, s)) {
            so_traj_delete(s);
            s = NULL;
            so_error_set(err, SO_EENV, "out of memory");
        }
    }
    pthread_mutex_unlock(&r->mu);
    return s;
}

