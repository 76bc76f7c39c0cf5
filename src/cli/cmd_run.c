/* swingopt run: one problem file (swingopt/problem.h). */
#include "cli.h"
#include "swingopt/problem.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CMD "run"
#define MAX_SET 64

static void help(void)
{
    printf(
        "usage: swingopt run PROBLEM.ini [--set SECTION.KEY=VALUE]... [--out FILE.mot]\n"
        "                    [--summary FILE.json] [--plot FILE] [--quiet]\n"
        "       swingopt run --keys [TASK]\n\n"
        "Run the task a problem file describes (problems/*.ini):\n\n"
        "    [problem]\n"
        "    task  = inverse | forward | passive | track | collocate\n"
        "    model = FILE.sd        (default: the built-in leg)\n"
        "    data  = FILE.mot       (default: the built-in swing); side = r|l; map = Q=COL,...\n"
        "    [model]                optional: mass = KG, height = M (a scaled subject), and\n"
        "                           BODY.CHANGE = VALUE with CHANGE mass, mass-scale,\n"
        "                           inertia-scale, izz, added-mass, added-mass-at (X Y Z)\n"
        "    [TASK]                 the options of swingopt TASK, named like its flags\n"
        "                           without '--' (see --keys TASK), e.g. free = hip,knee\n"
        "                           (sections of other tasks are checked, not used: one\n"
        "                           file may hold several; any other section is an error)\n\n"
        "It runs the task as swingopt TASK does with the same options: the same report on\n"
        "stdout and the same outputs, but only those the task section's out, summary and\n"
        "plot keys or the flags here name (no default outputs).  File names in a problem\n"
        "file are relative to the file's folder (problems/passive.ini writes\n"
        "../results/... = results/...); those of --set and the flags to the working\n"
        "directory.\n\n"
        "  --set S.K=V      override an entry, e.g. --set passive.grid=9 or\n"
        "                   --set model.calcn.added-mass=0.5 (repeatable)\n"
        "  --out FILE.mot   the trajectory (as the task's --out; overrides the file)\n"
        "  --summary FILE   the task's JSON summary (as swingopt TASK --summary)\n"
        "  --plot FILE      the task's figure (as swingopt TASK --plot; none: no figure)\n"
        "  --keys [TASK]    list the keys of a task section (all tasks without TASK)\n"
        "  --quiet          no report on stdout\n"
        "exit status: 0 ok; 1 numerical failure or not converged (outputs of the best\n"
        "point are still written); 2 bad input; 3 interrupted (the best point so far);\n"
        SO_EENV_HELP);
}

static void list_keys(const char *only)
{
    for (int t = 0; t < SO_TASK_COUNT; t++)
        if (!only || !strcmp(only, so_task_name((so_task)t))) so_task_print_keys((so_task)t, stdout);
}

int cmd_run(int argc, char **argv)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 'S'},  {"out", required_argument, 0, 'o'},
        {"summary", required_argument, 0, 's'}, {"plot", required_argument, 0, 'p'},
        {"keys", no_argument, 0, 'k'},       {"quiet", no_argument, 0, 'q'},
        {"help", no_argument, 0, 'h'},       {0, 0, 0, 0}};
    const char *sets[MAX_SET];
    int nset = 0, keys = 0, c;
    const char *out = NULL, *summary = NULL, *plot = NULL;
    cli_seen seen = {0}; /* an option given twice is refused */
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (cli_once_getopt(CMD, &seen, opts, "S", c, optarg)) return SO_EINPUT;
        switch (c) {
        case 'S':
            if (nset == MAX_SET) return cli_usage(CMD, "at most %d --set", MAX_SET);
            sets[nset++] = optarg;
            break;
        case 'o': out = optarg; break;
        case 's': summary = optarg; break;
        case 'p': plot = optarg; break;
        case 'k': keys = 1; break;
        case 'q': cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(CMD, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (keys) {
        const char *only = optind < argc ? argv[optind] : NULL;
        so_task t;
        if (only && so_task_from_name(only, &t))
            return cli_usage(CMD, "--keys: '%s' is not a task (inverse, forward, passive, track, collocate)", only);
        list_keys(only);
        return 0;
    }
    if (optind >= argc) return cli_usage(CMD, "no problem file given");
    if (optind + 1 < argc) return cli_usage(CMD, "unexpected argument '%s'", argv[optind + 1]);
    const char *file = argv[optind];
    so_error err = {0};
    so_problem *p = NULL;
    /* the flags' outputs are planned with the file's, before its model and
     * data are parsed (a broken m.sd that --out names is refused as the
     * output it is) */
    const char *keys_given[3] = {"out", "summary", "plot"}, *values[3] = {out, summary, plot};
    int rc = so_problem_read_outputs(file, sets, nset, values, &p, &err);
    if (rc) return cli_fail(CMD, &err);
    /* the flags override the file's outputs (so_task_set checks them; the
     * rest of the spec was checked by so_problem_read); nothing is written
     * unless the file or a flag names it */
    so_task_spec *t = so_problem_spec_mut(p);
    for (int i = 0; !rc && i < 3; i++)
        if (values[i] && so_task_set(t, keys_given[i], values[i], NULL, 0, &err)) rc = cli_option_error(CMD, &err);
    if (!rc) rc = cli_task_execute(CMD, t);
    so_problem_free(p);
    return rc;
}
