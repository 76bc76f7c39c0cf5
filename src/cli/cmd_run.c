/* swingopt run: one problem file (swingopt/problem.h). */
#include "cli.h"
#include "swingopt/plot.h"
#include "swingopt/problem.h"
#include "swingopt/summary.h"

#include <getopt.h>
#include <math.h>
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
        "                           without '--' (see --keys TASK), e.g. free = hip,knee\n\n"
        "It prints the task's metrics (the columns a sweep writes) and writes the outputs\n"
        "given by the task section's out, summary and plot keys or the flags here.\n\n"
        "  --set S.K=V      override an entry, e.g. --set passive.grid=9 or\n"
        "                   --set model.calcn.added-mass=0.5 (repeatable)\n"
        "  --out FILE.mot   the trajectory (SIMM motion file)\n"
        "  --summary FILE   JSON: task, status, the metrics, wall_seconds\n"
        "  --plot FILE      joint angles against the data (torques for inverse)\n"
        "  --keys [TASK]    list the keys of a task section (all tasks without TASK)\n"
        "  --quiet          no report on stdout\n"
        "exit status: 0 ok; 1 numerical failure or not converged (outputs of the best\n"
        "point are still written); 2 bad input\n");
}

static void list_keys(const char *only)
{
    for (int t = 0; t < SO_TASK_COUNT; t++)
        if (!only || !strcmp(only, so_task_name((so_task)t))) so_task_print_keys((so_task)t, stdout);
}

static int write_summary(const char *path, const so_problem *p, const char *file, const so_run_result *r,
                         so_error *err)
{
    so_summary *js = so_summary_create();
    if (!js) return so_error_set(err, SO_ENUMERIC, "out of memory");
    so_task t = so_problem_task(p);
    int rc = 0;
    rc |= so_summary_set_string(js, "command", "run", err);
    rc |= so_summary_set_string(js, "problem", file, err);
    rc |= so_summary_set_string(js, "task", so_task_name(t), err);
    rc |= so_summary_set_string(js, "status", so_run_state_name(r->state), err);
    if (r->note[0]) rc |= so_summary_set_string(js, "note", r->note, err);
    rc |= so_summary_set_string(js, "model", so_problem_model(p)->source, err);
    rc |= so_summary_set_string(js, "data", so_problem_swing(p)->source, err);
    const char *const *mn;
    int nm = so_task_metrics_names(t, &mn);
    for (int i = 0; i < nm && i < r->nmetric; i++) {
        char key[160];
        snprintf(key, sizeof key, "metrics.%s", mn[i]);
        rc |= so_summary_set_number(js, key, r->metric[i], err);
    }
    rc |= so_summary_set_number(js, "wall_seconds", r->wall_seconds, err);
    if (!rc) rc = so_summary_write(js, path, err);
    so_summary_free(js);
    return rc;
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
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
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
    int rc = so_problem_read(file, sets, nset, &p, &err);
    if (rc) return cli_fail(CMD, &err);
    if (!out) out = so_problem_output(p, "out");
    if (!summary) summary = so_problem_output(p, "summary");
    if (!plot) plot = so_problem_output(p, "plot");
    if (plot && !strcmp(plot, "none")) plot = NULL;
    if (plot && !so_plot_device_for(plot)) {
        so_problem_free(p);
        return cli_usage(CMD, "plot '%s': use .png, .svg or .pdf", plot);
    }
    so_task t = so_problem_task(p);
    so_run_result r;
    int want = out || plot;
    int run_rc = so_problem_run(p, want, &r, &err);
    so_error run_err = err;
    memset(&err, 0, sizeof err);
    rc = SO_OK;
    if (r.state != SO_RUN_FAILED) {
        if (out && r.motion) rc = so_motion_write_simm(out, r.motion, &err);
        if (!rc && plot && r.motion) {
            if (t == SO_TASK_INVERSE) {
                rc = so_plot_torques(plot, r.motion, NULL, &err);
            } else {
                so_motion *dm = so_traj_motion(so_problem_model(p), so_problem_swing(p), NULL, 0);
                if (!dm) rc = so_error_set(&err, SO_ENUMERIC, "out of memory");
                else {
                    const so_motion *tabs[2] = {dm, r.motion};
                    char lab[64];
                    snprintf(lab, sizeof lab, "%s%s", so_task_name(t),
                             r.state == SO_RUN_OK ? "" : " (not converged)");
                    const char *labels[2] = {"data", lab};
                    rc = so_plot_angles(plot, tabs, labels, 2, NULL, &err);
                    so_motion_free(dm);
                }
            }
        }
    }
    if (!rc && summary) rc = write_summary(summary, p, file, &r, &err);
    if (!cli_quiet) {
        printf("%s: task %s, %s (%.3f s)\n", file, so_task_name(t), so_run_state_name(r.state), r.wall_seconds);
        if (r.note[0]) printf("  note: %s\n", r.note);
        const char *const *mn;
        int nm = so_task_metrics_names(t, &mn);
        for (int i = 0; i < nm && i < r.nmetric; i++)
            if (!isnan(r.metric[i])) printf("  %-42s %.6g\n", mn[i], r.metric[i]);
        if (!rc) {
            if (out && r.motion) printf("wrote %s\n", out);
            if (plot && r.motion) printf("wrote %s\n", plot);
            if (summary) printf("wrote %s\n", summary);
        }
    }
    so_run_result_free(&r);
    so_problem_free(p);
    if (rc) return cli_fail(CMD, &err);
    if (run_rc) {
        if (run_rc == SO_EINPUT || r.state == SO_RUN_FAILED) return cli_fail(CMD, &run_err);
        return run_rc;
    }
    return SO_OK;
}
