/* The command line of a task (swingopt inverse, forward, passive, track,
 * collocate, prepare): the getopt table and --help come from the task's option table
 * (src/task); the command is argument parsing, one so_task_run and the
 * outputs.  Nothing here knows one task from another. */
#include "cli.h"
#include "swingopt/plot.h"
#include "swingopt/task.h"
#include "swingopt/common.h"

#include <getopt.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { O_DATA = 1, O_MODEL, O_SIDE, O_MAP, O_QUIET, O_HELP, O_TABLE = 256 };

static void *preload_plot(void *arg)
{
    so_plot_preload(arg);
    return NULL;
}

/* The plotter's start-up thread, started when a core is free: at once for
 * a run on one thread, else when the run goes on in one (so_serial_fn). */
typedef struct preloader {
    pthread_t th;
    int started;
    const char *path; /* the figure */
} preloader;

static void preload_start(void *user)
{
    preloader *p = user;
    if (!p->started) p->started = pthread_create(&p->th, NULL, preload_plot, (void *)p->path) == 0;
}

static void progress_line(const char *line, void *user)
{
    fprintf(stderr, "swingopt %s: %s\n", (const char *)user, line);
}

/* The values given, in the order of the task's table (so an option that
 * resets another, as --free resets --weights, is applied first). */
typedef struct given {
    const char *value[128];
} given;

static int parse(so_task task, int argc, char **argv, cli_inputs *in, given *g, int *help)
{
    const char *cmd = so_task_name(task);
    const so_task_option *to;
    int n = so_task_options(task, &to);
    if (n > 128) return cli_usage(cmd, "internal: option table too long");
    struct option opts[128 + 8];
    int k = 0;
    if (so_task_reads_swing(task)) opts[k++] = (struct option){"data", required_argument, 0, O_DATA};
    opts[k++] = (struct option){"model", required_argument, 0, O_MODEL};
    opts[k++] = (struct option){"side", required_argument, 0, O_SIDE};
    opts[k++] = (struct option){"map", required_argument, 0, O_MAP};
    opts[k++] = (struct option){"quiet", no_argument, 0, O_QUIET};
    opts[k++] = (struct option){"help", no_argument, 0, O_HELP};
    for (int i = 0; i < n; i++)
        if (to[i].where & SO_OPT_CLI)
            opts[k++] = (struct option){to[i].key, to[i].arg ? required_argument : no_argument, 0, O_TABLE + i};
    opts[k] = (struct option){0, 0, 0, 0};
    optind = 1;
    opterr = 0;
    int c, rc;
    cli_seen seen = {0}; /* an option given twice is refused */
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if ((rc = cli_once_getopt(cmd, &seen, opts, NULL, c, optarg))) return rc;
        if (c >= O_TABLE) {
            const char *key = to[c - O_TABLE].key;
            if (to[c - O_TABLE].arg && !optarg[0] &&
                (!strcmp(key, "out") || !strcmp(key, "summary") || !strncmp(key, "plot", 4)))
                return cli_usage(cmd, "--%s '': an empty file name (give a path%s)", key,
                                 strcmp(key, "out") ? ", or none" : "");
            g->value[c - O_TABLE] = to[c - O_TABLE].arg ? optarg : "yes";
            continue;
        }
        static const char map_code[] = {0, 'd', 'm', 'S', 'M', 'q'};
        if (c >= O_DATA && c <= O_QUIET) {
            cli_input_option(cmd, map_code[c], optarg, in, &rc);
            if (rc) return rc;
            continue;
        }
        if (c == O_HELP || c == 'h') {
            *help = 1;
            return SO_OK;
        }
        return cli_usage(cmd, "unknown or incomplete option '%s'", argv[optind - 1]);
    }
    if (optind < argc) return cli_usage(cmd, "unexpected argument '%s'", argv[optind]);
    return SO_OK;
}

/* The spec of the command line: the task's defaults, the options given,
 * the default outputs, the cross-checks. */
static int build(so_task task, const so_model *m, const so_traj *s, const cli_inputs *in,
                 const given *g, so_task_spec **out)
{
    const char *cmd = so_task_name(task);
    so_error err = {0};
    so_task_spec *t = so_task_create(task, m, s, &err);
    if (!t) return cli_fail(cmd, &err);
    so_task_set_side(t, in->map.side);
    if (so_task_reads_swing(task)) so_task_set_data_file(t, in->data);
    const so_task_option *to;
    int n = so_task_options(task, &to);
    int rc = SO_OK;
    /* the column overrides of the files a task reads itself (the swing
     * was read with them) */
    if (!so_task_reads_swing(task) && so_task_set_map(t, in->map.map, &err)) rc = cli_usage(cmd, "--%s", err.msg);
    for (int i = 0; !rc && i < n; i++)
        if (g->value[i] && so_task_set(t, to[i].key, g->value[i], NULL, 0, &err)) rc = cli_option_error(cmd, &err);
    if (!rc && (so_task_add_input(t, in->data, "--data", &err) || so_task_add_input(t, in->model, "--model", &err)))
        rc = cli_fail(cmd, &err);
    if (!rc) {
        so_task_default_outputs(t);
        if (so_task_check(t, NULL, &err)) rc = cli_usage(cmd, "%s", err.msg);
    }
    if (rc) {
        so_task_free(t);
        return rc;
    }
    *out = t;
    return SO_OK;
}

/* The outputs (given and default) against the inputs, from the command
 * line alone: an output that is an input is refused before the model or
 * the data are parsed (a broken m.sd given as --model and --out is named
 * as the output it is, not as a parse error).  The values are checked
 * later, by build. */
static int plan_early(so_task task, const cli_inputs *in, const given *g)
{
    const char *cmd = so_task_name(task);
    so_error err = {0};
    so_task_spec *t = so_task_create_plan(task, &err);
    if (!t) return cli_fail(cmd, &err);
    if (so_task_reads_swing(task)) so_task_set_data_file(t, in->data);
    const so_task_option *to;
    int n = so_task_options(task, &to);
    for (int i = 0; i < n; i++)
        if (g->value[i]) (void)so_task_set(t, to[i].key, g->value[i], NULL, 0, NULL);
    int rc = so_task_add_input(t, in->data, "--data", &err) || so_task_add_input(t, in->model, "--model", &err);
    if (!rc) {
        so_task_default_outputs(t);
        rc = so_task_check_outputs(t, &err);
    }
    so_task_free(t);
    return rc ? cli_fail(cmd, &err) : SO_OK;
}

static void print_written(const so_task_result *r)
{
    for (int k = 0; so_task_written(r, k); k++) printf("wrote %s\n", so_task_written(r, k));
}

int cli_task_execute(const char *cmd, so_task_spec *t)
{
    if (!cli_quiet) so_task_set_progress(t, progress_line, (void *)cmd);
    so_task_set_cancel(t, cli_cancelled, NULL);
    cli_interrupt_install(NULL);

    /* The plotter's start-up (~20 ms: the cairo driver, fonts) runs on the
     * side while the task runs: when the task runs on one thread, from its
     * start; else (the passive search's grid and local searches on two)
     * from when it goes on in one, so that it does not take a core from
     * the search (issue 17 item 4: the whole process). */
    preloader preload = {.path = so_task_output(t, "plot")};
    if (preload.path) {
        if (so_task_busy_threads(t) > 1) so_task_set_serial(t, preload_start, &preload);
        else preload_start(&preload);
    }
    so_error err = {0};
    so_task_result *r = NULL;
    /* The run writes nothing: a task that has not polled the cancel test
     * within 0.5 s of a signal (inside a MUMPS factorisation, a long
     * simulation) is ended then; one that has is winding down to its best
     * result and is left to write it. */
    cli_interrupt_arm(1);
    int rc, run_rc = so_task_run(t, &r, &err);
    so_profile_mark("task: run");
    cli_interrupt_arm(0);
    if (preload.started) pthread_join(preload.th, NULL);
    so_profile_mark("task: plot preload joined");
    so_error run_err = err;
    if (!r || so_task_state(r) == SO_RUN_FAILED) {
        rc = cli_fail(cmd, &run_err);
    } else {
        so_error_clear(&err);
        rc = so_task_write(r, &err);
        if (rc) {
            cli_fail(cmd, &err);
        } else {
            if (!cli_quiet) {
                so_task_report(r, stdout);
                print_written(r);
            }
            if (run_rc) {
                fprintf(stderr, "swingopt %s: %s\n", cmd, run_err.msg);
                rc = run_rc;
            }
        }
    }
    so_task_result_free(r);
    so_profile_mark("task: freed");
    return rc;
}

int cli_task_main(so_task task, int argc, char **argv)
{
    const char *cmd = so_task_name(task);
    cli_inputs in;
    memset(&in, 0, sizeof in);
    given g;
    memset(&g, 0, sizeof g);
    int help = 0;
    int rc = parse(task, argc, argv, &in, &g, &help);
    if (rc) return rc;
    if (help) {
        so_task_print_help(task, stdout);
        return 0;
    }
    so_model *m = NULL;
    so_traj *s = NULL;
    so_task_spec *t = NULL;
    if ((rc = plan_early(task, &in, &g))) return rc;
    cli_interrupt_arm(1); /* reading writes nothing */
    if ((rc = cli_load_model(cmd, in.model, in.map.side, &m))) return rc;
    so_profile_mark("read: model");
    if ((!so_task_reads_swing(task) || !(rc = cli_load_swing(cmd, m, in.data, &in.map, &s))) &&
        (so_profile_mark("read: data"), !(rc = build(task, m, s, &in, &g, &t)))) {
        so_profile_mark("task: options, checks");
        cli_interrupt_arm(0);
        rc = cli_task_execute(cmd, t);
    }
    so_task_free(t);
    so_traj_delete(s);
    so_model_free(m);
    return rc;
}
