/* Shared pieces of the command-line layer. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_quiet = 0;

int cli_fail(const char *cmd, const so_error *err)
{
    fprintf(stderr, "swingopt %s: %s\n", cmd, err->msg[0] ? err->msg : "failed");
    return err->code ? err->code : 1;
}

int cli_usage(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "swingopt %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see swingopt %s --help)\n", cmd);
    return SO_EINPUT;
}

int cli_load_model(const char *cmd, const char *path, so_model **m)
{
    so_error err = {0};
    *m = path ? so_model_read(path, &err) : so_model_default(&err);
    if (!*m) return cli_fail(cmd, &err);
    return SO_OK;
}

int cli_load_swing(const char *cmd, const so_model *m, const char *path,
                   const so_map_opts *map, so_swing **s)
{
    so_error err = {0};
    if (!path && map && map->map) {
        *s = NULL;
        return cli_usage(cmd, "--map '%s' renames the columns of a --data file; the built-in "
                              "swing already uses the model's names", map->map);
    }
    int rc = path ? so_swing_read(m, path, map, s, &err) : so_swing_default(m, s, &err);
    if (rc) return cli_fail(cmd, &err);
    return SO_OK;
}

int cli_parse_double(const char *cmd, const char *opt, const char *s, double *x)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return cli_usage(cmd, "%s: '%s' is not a finite number", opt, s);
    *x = v;
    return SO_OK;
}

int cli_parse_int(const char *cmd, const char *opt, const char *s, int *x)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < -1000000000L || v > 1000000000L)
        return cli_usage(cmd, "%s: '%s' is not an integer", opt, s);
    *x = (int)v;
    return SO_OK;
}

int cli_parse_dof_list(const char *cmd, const char *opt, const so_model *m,
                       const char *list, int *mask)
{
    char buf[1024];
    if (strlen(list) >= sizeof buf) return cli_usage(cmd, "%s: list too long", opt);
    strcpy(buf, list);
    for (int i = 0; i < m->ndof; i++) mask[i] = 0;
    if (!strcmp(buf, "none") || buf[0] == '\0') return SO_OK;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        int k = so_model_dof(m, tok);
        if (k < 0) {
            /* accept the short joint names hip, knee, ankle */
            char longer[SO_NAME_LEN + 8];
            snprintf(longer, sizeof longer, "%s_angle", tok);
            k = so_model_dof(m, longer);
        }
        if (k < 0) {
            char names[1024] = "";
            for (int i = 0; i < m->ndof; i++) {
                strncat(names, m->dof_name[i], sizeof names - strlen(names) - 2);
                if (i + 1 < m->ndof) strncat(names, ",", sizeof names - strlen(names) - 1);
            }
            return cli_usage(cmd, "%s: unknown coordinate '%s' (the model has %s)", opt, tok, names);
        }
        mask[k] = 1;
    }
    return SO_OK;
}

int cli_input_option(const char *cmd, int c, const char *arg, cli_inputs *in, int *rc)
{
    *rc = SO_OK;
    switch (c) {
    case 'd': in->data = arg; return 1;
    case 'm': in->model = arg; return 1;
    case 'M': in->map.map = arg; return 1;
    case 'q': cli_quiet = 1; return 1;
    case 'S':
        if (strcmp(arg, "r") && strcmp(arg, "l"))
            *rc = cli_usage(cmd, "--side must be r or l, not '%s'", arg);
        else
            in->map.side = arg[0];
        return 1;
    default: return 0;
    }
}

int cli_integrator_option(const char *cmd, int c, const char *arg, double *rtol, double *atol,
                          long *max_steps, int *rc)
{
    *rc = SO_OK;
    int n = 0;
    switch (c) {
    case 'r':
        if (!(*rc = cli_parse_double(cmd, "--rtol", arg, rtol)) && !(*rtol > 0 && *rtol < 1))
            *rc = cli_usage(cmd, "--rtol must be in (0, 1)");
        return 1;
    case 'a':
        if (!(*rc = cli_parse_double(cmd, "--atol", arg, atol)) && !(*atol > 0))
            *rc = cli_usage(cmd, "--atol must be positive");
        return 1;
    case 'x':
        if (!(*rc = cli_parse_int(cmd, "--max-steps", arg, &n))) {
            if (n < 1) *rc = cli_usage(cmd, "--max-steps must be at least 1");
            else *max_steps = n;
        }
        return 1;
    default: return 0;
    }
}

int cli_parse_speed_list(const char *cmd, const char *opt, const so_model *m, const char *list,
                         int *set, double *value)
{
    char buf[1024];
    if (strlen(list) >= sizeof buf) return cli_usage(cmd, "%s: list too long", opt);
    strcpy(buf, list);
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq) return cli_usage(cmd, "%s: '%s' is not NAME=VALUE", opt, tok);
        *eq = '\0';
        int mask[SO_MAX_DOF];
        int rc = cli_parse_dof_list(cmd, opt, m, tok, mask);
        if (rc) return rc;
        double v = 0;
        if ((rc = cli_parse_double(cmd, opt, eq + 1, &v))) return rc;
        for (int i = 0; i < m->ndof; i++)
            if (mask[i]) {
                set[i] = 1;
                value[i] = m->dof_kind[i] == SO_AXIS_ROT ? v * M_PI / 180.0 : v;
            }
    }
    return SO_OK;
}
