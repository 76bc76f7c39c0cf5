/* swingopt: entry point and subcommand dispatch. */
#include "cli.h"

#include "swingopt/options.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swingopt/common.h"

static void profile_exit(void) { so_profile_mark("exit"); }

static int cmd_passive(int argc, char **argv) { return cli_task_main(SO_TASK_PASSIVE, argc, argv); }
static int cmd_inverse(int argc, char **argv) { return cli_task_main(SO_TASK_INVERSE, argc, argv); }
static int cmd_forward(int argc, char **argv) { return cli_task_main(SO_TASK_FORWARD, argc, argv); }
static int cmd_track(int argc, char **argv) { return cli_task_main(SO_TASK_TRACK, argc, argv); }
static int cmd_collocate(int argc, char **argv) { return cli_task_main(SO_TASK_COLLOCATE, argc, argv); }
static int cmd_prepare(int argc, char **argv) { return cli_task_main(SO_TASK_PREPARE, argc, argv); }

static const struct {
    const char *name;
    cli_cmd_fn fn;
    const char *what;
} commands[] = {
    {"lab", cmd_lab, "the whole lab in one run: every step, plot and a report (md, html)"},
    {"passive", cmd_passive, "passive swing: search initial hip/knee velocities (NLopt)"},
    {"collocate", cmd_collocate, "minimal hip/knee torques by direct collocation (Ipopt)"},
    {"inverse", cmd_inverse, "inverse dynamics of a swing: joint torques, pelvis forces"},
    {"forward", cmd_forward, "forward dynamics (CVODES) with sampled or consistent torques"},
    {"track", cmd_track, "forward dynamics that tracks the data (computed-torque feedback)"},
    {"prepare", cmd_prepare, "filter an IK trial, find a swing from the GRF, write .mot/.dat"},
    {"compare", cmd_compare, "compare two motion files column by column (RMS, max, r, plot)"},
    {"plot", cmd_plot, "plot torques, joint angles or a stick figure (PNG/SVG/PDF)"},
    {"model", cmd_model, "write a model scaled to another subject (--mass, --height)"},
    {"synth", cmd_synth, "regenerate the built-in synthetic reference swing"},
    {"run", cmd_run, "run a problem file (problems/*.ini): model, data, task, options"},
    {"sweep", cmd_sweep, "run a problem over a parameter grid (threads, shards, resume)"},
    {"merge", cmd_merge, "join the shard CSVs of a sweep into the single-run result"},
};

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: swingopt COMMAND [OPTIONS]\n"
            "       swingopt COMMAND --help\n"
            "       swingopt --version\n\n"
            "Simulate and optimise the swing phase of gait with a four-link leg\n"
            "(pelvis, femur, tibia, foot).  Without --data and --model every command\n"
            "uses the built-in model (problems/leg_model.sd) and the built-in synthetic\n"
            "swing (data/gait_swing.mot).\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(fp, "  %-10s %s\n", commands[i].name, commands[i].what);
    /* every exit status a command can return (issues 13 and 15) */
    fprintf(fp, "\nexit status: 0 success, 1 numerical failure, 2 bad input or usage,\n"
                "  3 interrupted (SIGINT/SIGTERM; the best result so far is written),\n"
                "  4 environment (disk full, read-only file system, permission denied, out of memory)\n"
                "Commands that write a result file draw its figure beside it by default,\n"
                "an SVG (--plot FILE.png or .pdf: those formats; --plot none: no figure;\n"
                "--out none: no result file).\n");
    fprintf(fp, "\ninput checks (see README, \"Bad input\"):\n"
                "  file size limits: .sd/.osim models 64 MiB, motion, GRF and CSV files 512 MiB,\n"
                "    problem files 4 MiB; --max-input-mib N (or SWINGOPT_MAX_INPUT_MIB=N)\n"
                "    sets all of them to N MiB\n"
                "  motion files with speed or acceleration columns: integrated over the swing\n"
                "    they must match the positions within 1 deg (speeds within 10 deg/s);\n"
                "    --consistency-tol DEG (or SWINGOPT_CONSISTENCY_TOL=DEG) changes it (0: off)\n"
                "  --max-input-mib and --consistency-tol are global: every command takes them,\n"
                "    before or after its own options; the flag wins over the variable\n");
}

/* The global options every command takes (issue 13 item 7-8): the limits
 * that the environment variables SWINGOPT_MAX_INPUT_MIB and
 * SWINGOPT_CONSISTENCY_TOL also set; the flags win.  They are taken out of
 * argv (up to a "--") before the command parses the rest. */
static int global_options(const char *cmd, int *argc, char **argv)
{
    static const char *const names[2] = {"max-input-mib", "consistency-tol"};
    int k = 1;
    cli_seen seen = {0}; /* given twice: refused, as every option with a value */
    for (int i = 1; i < *argc; i++) {
        if (!strcmp(argv[i], "--")) {
            while (i < *argc) argv[k++] = argv[i++];
            break;
        }
        int which = -1;
        const char *v = NULL;
        for (int o = 0; o < 2 && which < 0; o++) {
            size_t n = strlen(names[o]);
            if (strncmp(argv[i], "--", 2) || strncmp(argv[i] + 2, names[o], n)) continue;
            if (argv[i][2 + n] == '=') which = o, v = argv[i] + 3 + n;
            else if (!argv[i][2 + n]) which = o, v = i + 1 < *argc ? argv[++i] : NULL;
        }
        if (which < 0) {
            argv[k++] = argv[i];
            continue;
        }
        if (!v) return cli_usage(cmd, "--%s needs a value", names[which]);
        if (cli_once(cmd, &seen, which, names[which], v)) return SO_EINPUT;
        so_error err = {0};
        double x = 0;
        if (so_opt_double(v, names[which], NULL, 0, &x, &err)) return cli_usage(cmd, "--%s", err.msg);
        if (which == 0) {
            if (!(x >= 1 && x <= 1048576 && x == (double)(unsigned long)x))
                return cli_usage(cmd, "--max-input-mib '%s': a whole number of MiB from 1 to 1048576 "
                                 "(the size limit of every input file)", v);
            so_set_input_limit_mib((unsigned long)x);
        } else {
            if (!(x >= 0 && x <= 360))
                return cli_usage(cmd, "--consistency-tol '%s': degrees from 0 (off) to 360 (the "
                                 "tolerance of speeds and accelerations against the positions)", v);
            so_set_consistency_tol(x);
        }
    }
    argv[k] = NULL;
    *argc = k;
    return SO_OK;
}

int main(int argc, char **argv)
{
    so_profile_mark("main"); /* SWINGOPT_PROFILE=1: stage times (util/profile.h) */
    atexit(profile_exit);
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        printf("swingopt %s\n", SO_VERSION);
        return 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name)) {
            /* issue 13 item 5: every command stops on SIGINT/SIGTERM; the
             * library's readers and tasks poll the same flag */
            cli_interrupt_install(NULL);
            so_set_cancel(cli_cancelled, NULL);
            int cargc = argc - 1;
            int rc = global_options(commands[i].name, &cargc, argv + 1);
            if (!rc) rc = commands[i].fn(cargc, argv + 1);
            return rc == SO_OK && cli_cancelled(NULL) ? SO_EINTERRUPT : rc;
        }
    fprintf(stderr, "swingopt: unknown command '%s' (see swingopt --help)\n", argv[1]);
    return 2;
}
