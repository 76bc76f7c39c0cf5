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

/* The parsers of swingopt/options.h with the option's name (--key) in the
 * message, reported as a usage error. */
int cli_parse_double(const char *cmd, const char *opt, const char *s, double *x)
{
    so_error e = {0};
    return so_opt_double(s, opt, NULL, 0, x, &e) ? cli_usage(cmd, "%s", e.msg) : SO_OK;
}

int cli_parse_int(const char *cmd, const char *opt, const char *s, int *x)
{
    so_error e = {0};
    return so_opt_int(s, opt, NULL, 0, x, &e) ? cli_usage(cmd, "%s", e.msg) : SO_OK;
}

int cli_parse_dof_list(const char *cmd, const char *opt, const so_model *m,
                       const char *list, int *mask)
{
    so_error e = {0};
    return so_opt_dofs(m, list, opt, NULL, 0, mask, &e) ? cli_usage(cmd, "%s", e.msg) : SO_OK;
}

int cli_option_error(const char *cmd, const so_error *err)
{
    return cli_usage(cmd, "--%s", err->msg);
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

int cli_parse_speed_list(const char *cmd, const char *opt, const so_model *m, const char *list,
                         int *set, double *value)
{
    so_error e = {0};
    return so_opt_dof_values(m, list, opt, NULL, 0, 1, set, value, &e) ? cli_usage(cmd, "%s", e.msg)
                                                                        : SO_OK;
}

int cli_keyval_option(const char *cmd, cli_keyvals *kv, const struct option *o, const char *value)
{
    if (kv->n == (int)(sizeof kv->key / sizeof kv->key[0])) return cli_usage(cmd, "too many options");
    kv->key[kv->n] = o->name;
    kv->value[kv->n++] = o->has_arg == no_argument ? "yes" : value;
    return SO_OK;
}

int cli_parse_format(const char *cmd, const char *arg, so_write_opts *w)
{
    if (!strcmp(arg, "simm")) w->format = SO_FMT_SIMM;
    else if (!strcmp(arg, "opensim")) w->format = SO_FMT_OPENSIM;
    else return cli_usage(cmd, "--format '%s': simm or opensim", arg);
    return SO_OK;
}
