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

so_outplan *cli_plan_begin(void)
{
    so_outplan *p = so_outplan_create();
    if (p) so_outplan_set_cancel(p, cli_cancelled, NULL);
    return p;
}

int cli_plan_io(so_outplan *p, int rc, int out, const char *path, const char *what, so_error *err)
{
    if (rc) return rc;
    if (!p) return so_error_set(err, SO_EENV, "out of memory");
    return out ? so_outplan_output(p, path, what, err) : so_outplan_input(p, path, what, err);
}

int cli_plan_check(const char *cmd, so_outplan **p, int rc, so_error *err)
{
    if (!rc && !*p) rc = so_error_set(err, SO_EENV, "out of memory");
    if (!rc) rc = so_outplan_check(*p, err);
    if (rc) {
        so_outplan_free(*p);
        *p = NULL;
        return cli_fail(cmd, err);
    }
    return SO_OK;
}

const char *cli_plan_stage(so_outplan *p, const char *path, so_error *err)
{
    return path ? so_outplan_stage(p, path, err) : NULL;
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

void cli_print_lines(FILE *fp, const char *prefix, const char *text)
{
    const char *p = text;
    while (*p) {
        const char *e = strchr(p, '\n');
        int len = e ? (int)(e - p) : (int)strlen(p);
        fprintf(fp, "%s%.*s\n", prefix, len, p);
        p = e ? e + 1 : p + len;
    }
}

int cli_load_model(const char *cmd, const char *path, char side, so_model **m)
{
    so_error err = {0};
    *m = path ? so_model_load(path, side, &err) : so_model_default(&err);
    if (!*m) return cli_fail(cmd, &err);
    if ((*m)->note[0] && !cli_quiet) {
        char prefix[64];
        snprintf(prefix, sizeof prefix, "swingopt %s: ", cmd);
        cli_print_lines(stderr, prefix, (*m)->note);
    }
    return SO_OK;
}

int cli_load_swing(const char *cmd, const so_model *m, const char *path,
                   const so_map_opts *map, so_traj **s)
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
    if ((c == 'd' || c == 'm') && !arg[0]) {
        *rc = cli_usage(cmd, "--%s '': an empty file name (give a path)", c == 'd' ? "data" : "model");
        return 1;
    }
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


int cli_once(const char *cmd, cli_seen *seen, int id, const char *name, const char *value)
{
    for (int i = 0; i < seen->n; i++)
        if (seen->id[i] == id)
            return cli_usage(cmd, "--%s given twice ('%s' and '%s'): give it once", name,
                             seen->value[i], value);
    if (seen->n == (int)(sizeof seen->id / sizeof seen->id[0])) return cli_usage(cmd, "too many options");
    seen->id[seen->n] = id;
    seen->value[seen->n++] = value;
    return SO_OK;
}

int cli_once_getopt(const char *cmd, cli_seen *seen, const struct option *opts,
                    const char *repeatable, int c, const char *arg)
{
    if (c <= 0 || (repeatable && c < 256 && strchr(repeatable, c))) return SO_OK;
    for (const struct option *o = opts; o->name; o++)
        if (o->val == c) return o->has_arg == no_argument ? SO_OK : cli_once(cmd, seen, c, o->name, arg);
    return SO_OK;
}
