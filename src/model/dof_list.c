/* Coordinate lists given as text ("hip,knee", "hip=10,knee=-5"): the
 * parsers behind the command line's and the problem files' coordinate
 * options (declared in swingopt/model.h). */
#include "swingopt/model.h"
#include "swingopt/options.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SO_DOF_LIST_MAX 1024

static int find_dof(const so_model *m, const char *name)
{
    int k = so_model_dof(m, name);
    if (k < 0) {
        char longer[SO_NAME_LEN + 8];
        snprintf(longer, sizeof longer, "%s_angle", name);
        k = so_model_dof(m, longer);
    }
    return k;
}

static int unknown_dof(const so_model *m, const char *tok, const char *key, const char *file,
                       int line, so_error *err)
{
    char names[1024] = "";
    for (int i = 0; i < m->ndof; i++) {
        strncat(names, m->dof_name[i], sizeof names - strlen(names) - 2);
        if (i + 1 < m->ndof) strncat(names, ",", sizeof names - strlen(names) - 1);
    }
    return so_error_at(err, SO_EINPUT, file, line, "%s: unknown coordinate '%s' (the model has %s)",
                       key, tok, names);
}

static void trim(char *s)
{
    char *p = s;
    while (*p == ' ' || *p == '\t') p++;
    memmove(s, p, strlen(p) + 1);
    for (size_t n = strlen(s); n && (s[n - 1] == ' ' || s[n - 1] == '\t'); n--) s[n - 1] = '\0';
}

int so_opt_dofs(const so_model *m, const char *v, const char *key, const char *file, int line,
               int *mask, so_error *err)
{
    char buf[SO_DOF_LIST_MAX];
    if (strlen(v) >= sizeof buf) return so_error_at(err, SO_EINPUT, file, line, "%s: list too long", key);
    snprintf(buf, sizeof buf, "%s", v);
    for (int i = 0; i < m->ndof; i++) mask[i] = 0;
    trim(buf);
    if (!strcmp(buf, "none") || !buf[0]) return SO_OK;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        trim(tok);
        int k = find_dof(m, tok);
        if (k < 0) return unknown_dof(m, tok, key, file, line, err);
        if (mask[k]) /* harmless, but likely a typo for another joint */
            return so_error_at(err, SO_EINPUT, file, line, "%s: %s named twice", key, m->dof_name[k]);
        mask[k] = 1;
    }
    return SO_OK;
}

int so_opt_dof_values(const so_model *m, const char *v, const char *key, const char *file,
                     int line, int to_si, int *set, double *val, so_error *err)
{
    char buf[SO_DOF_LIST_MAX];
    if (strlen(v) >= sizeof buf) return so_error_at(err, SO_EINPUT, file, line, "%s: list too long", key);
    snprintf(buf, sizeof buf, "%s", v);
    char *save = NULL;
    /* a coordinate named twice ("hip=1,hip=2") kept the last value silently */
    const char *first[SO_MAX_DOF] = {0};
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq) return so_error_at(err, SO_EINPUT, file, line, "%s: '%s' is not NAME=VALUE", key, tok);
        *eq = '\0';
        trim(tok);
        char *num = eq + 1;
        trim(num);
        int k = find_dof(m, tok);
        if (k < 0) return unknown_dof(m, tok, key, file, line, err);
        if (first[k])
            return so_error_at(err, SO_EINPUT, file, line, "%s: %s given twice ('%s' and '%s')", key,
                               m->dof_name[k], first[k], num);
        first[k] = num;
        double x;
        int rc = so_opt_double(num, key, file, line, &x, err);
        if (rc) return rc;
        set[k] = 1;
        val[k] = to_si && m->dof_kind[k] == SO_AXIS_ROT ? x * M_PI / 180.0 : x;
    }
    return SO_OK;
}
