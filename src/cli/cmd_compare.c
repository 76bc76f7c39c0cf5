/* swingopt compare: two motion files column by column. */
#include "cli.h"
#include "swingopt/compare.h"
#include "swingopt/plot.h"
#include "swingopt/summary.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void help(void)
{
    printf("usage: swingopt compare A B [--columns C1,C2,...] [--from T0] [--to T1]\n"
           "                        [--side r|l] [--plot FILE] [--summary FILE.json]\n\n"
           "Compare two motion files (SIMM .mot, OpenSim .mot/.sto, Moco .sto) column by\n"
           "column over a time window: for each column of A with a match in B, the RMS of\n"
           "each, the RMS and the largest difference A - B (and when), the difference as\n"
           "a percentage of B's RMS, and the correlation.  B is interpolated to A's times\n"
           "(not-a-knot cubic spline through B's samples).  Columns match through the\n"
           "column mapping of the other commands: our names and OpenSim's for the side\n"
           "(hip_angle = hip_flexion_r, pelvis_rotation = pelvis_tilt, ...), Moco labels\n"
           "(/jointset/<joint>/<coordinate>/value, /speed, /accel), and generalized forces\n"
           "as <q>_torque, <q>_moment or <q>_force: hip_angle_torque of swingopt inverse\n"
           "matches hip_flexion_r_moment of OpenSim's Inverse Dynamics tool.  Angles and\n"
           "their derivatives are compared in degrees whatever each file stores.\n\n"
           "  --columns LIST   columns to compare (labels of A or of B; default: all\n"
           "                   matched)\n"
           "  --from T0        window start (s; default: where both files have data)\n"
           "  --to T1          window end (s)\n"
           "  --side r|l       side of OpenSim names (default r)\n"
           "  --plot FILE      overlay plot, one panel per column (.png, .svg or .pdf;\n"
           "                   default and none: no plot, compare writes only what\n"
           "                   it is asked for; at most 12 panels: the first 12\n"
           "                   matched columns, choose others with --columns)\n"
           "  --labels A,B     legend texts of A and B, e.g. 'swingopt inverse,OpenSim\n"
           "                   ID' (default: the file names)\n"
           "  --summary FILE   JSON summary: window, and per column (by A's label) rms_a,\n"
           "                   rms_b, rms_diff, rms_diff_percent_of_b, max_diff,\n"
           "                   t_max_diff, correlation, column_b, unit\n"
           "  --quiet          no table on stdout\n\n"
           "exit status: 0 success, 1 numerical failure, 2 bad input or usage,\n"
           SO_EENV_HELP);
}

static int write_summary(const char *path, const char *fa, const char *fb,
                         const so_compare_result *r, so_error *err)
{
    so_summary *js = so_summary_create();
    if (!js) return so_error_set(err, SO_EENV, "out of memory");
    int rc = so_summary_set_string(js, "command", "compare", err);
    if (!rc) rc = so_summary_set_string(js, "a", fa, err);
    if (!rc) rc = so_summary_set_string(js, "b", fb, err);
    if (!rc) rc = so_summary_set_number(js, "window.from", r->t0, err);
    if (!rc) rc = so_summary_set_number(js, "window.to", r->t1, err);
    if (!rc) rc = so_summary_set_int(js, "rows", r->n, err);
    for (int c = 0; c < r->ncol && !rc; c++) {
        const so_compare_column *cc = &r->col[c];
        char p[400];
        struct { const char *k; double v; } f[] = {
            {"rms_a", cc->rms_a}, {"rms_b", cc->rms_b}, {"rms_diff", cc->rms_diff},
            {"rms_diff_percent_of_b", cc->rms_b > 0 ? 100.0 * cc->rms_diff / cc->rms_b : NAN},
            {"max_diff", cc->max_diff}, {"t_max_diff", cc->t_max_diff},
            {"correlation", cc->corr}};
        for (size_t i = 0; i < sizeof f / sizeof f[0] && !rc; i++) {
            snprintf(p, sizeof p, "columns.%s.%s", cc->name_a, f[i].k);
            rc = isfinite(f[i].v) ? so_summary_set_number(js, p, f[i].v, err)
                                  : so_summary_set_null(js, p, err);
        }
        snprintf(p, sizeof p, "columns.%s.column_b", cc->name_a);
        if (!rc) rc = so_summary_set_string(js, p, cc->name_b, err);
        snprintf(p, sizeof p, "columns.%s.unit", cc->name_a);
        if (!rc) rc = so_summary_set_string(js, p, cc->unit, err);
    }
    if (!rc) rc = so_summary_write(js, path, err);
    so_summary_free(js);
    return rc;
}

int cmd_compare(int argc, char **argv)
{
    static const struct option opts[] = {
        {"columns", required_argument, 0, 'c'}, {"from", required_argument, 0, 'f'},
        {"to", required_argument, 0, 't'},      {"side", required_argument, 0, 'S'},
        {"plot", required_argument, 0, 'p'},    {"summary", required_argument, 0, 's'},
        {"quiet", no_argument, 0, 'q'},         {"help", no_argument, 0, 'h'},
        {"labels", required_argument, 0, 'L'},  {0, 0, 0, 0}};
    char labbuf[512] = "";
    const char *lab_a = NULL, *lab_b = NULL;
    const char *cmd = "compare", *plot = NULL, *summary = NULL;
    so_compare_opts o = {0};
    int c, rc;
    cli_seen seen = {0}; /* an option given twice is refused */
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (cli_once_getopt(cmd, &seen, opts, NULL, c, optarg)) return SO_EINPUT;
        switch (c) {
        case 'c': o.columns = optarg; break;
        case 'f':
            if ((rc = cli_parse_double(cmd, "--from", optarg, &o.from))) return rc;
            o.has_from = 1;
            break;
        case 't':
            if ((rc = cli_parse_double(cmd, "--to", optarg, &o.to))) return rc;
            o.has_to = 1;
            break;
        case 'S':
            if (strcmp(optarg, "r") && strcmp(optarg, "l"))
                return cli_usage(cmd, "--side '%s': expected r or l", optarg);
            o.side = optarg[0];
            break;
        case 'p': plot = strcmp(optarg, "none") ? optarg : NULL; break;
        case 's': summary = optarg; break;
        case 'L': {
            snprintf(labbuf, sizeof labbuf, "%s", optarg);
            char *comma = strchr(labbuf, ',');
            if (!comma || strchr(comma + 1, ',') || comma == labbuf || !comma[1])
                return cli_usage(cmd, "--labels '%s': expected two labels A,B", optarg);
            *comma = '\0';
            lab_a = labbuf, lab_b = comma + 1;
            break;
        }
        case 'q': cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(cmd, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (argc - optind != 2)
        return cli_usage(cmd, "expected two motion files A B, got %d argument%s",
                         argc - optind, argc - optind == 1 ? "" : "s");
    const char *fa = argv[optind], *fb = argv[optind + 1];
    if (o.has_from && o.has_to && !(o.to > o.from))
        return cli_usage(cmd, "--to %g must be after --from %g", o.to, o.from);
    if (plot && !so_plot_device_for(plot))
        return cli_usage(cmd, "--plot '%s': cannot tell the plot format from the extension "
                         "(use .png, .svg or .pdf)", plot);
    so_error err = {0};
    so_outplan *plan = cli_plan_begin();
    rc = cli_plan_io(plan, 0, 0, fa, "A", &err);
    rc = cli_plan_io(plan, rc, 0, fb, "B", &err);
    rc = cli_plan_io(plan, rc, 1, plot, "--plot", &err);
    rc = cli_plan_io(plan, rc, 1, summary, "--summary", &err);
    if ((rc = cli_plan_check(cmd, &plan, rc, &err))) return rc;
    so_motion *A = NULL, *B = NULL;
    so_compare_result r = {0};
    cli_interrupt_arm(1); /* nothing is written before cli_interrupt_checkpoint */
    rc = so_motion_read(fa, NULL, &A, &err);
    if (!rc) rc = so_motion_read(fb, NULL, &B, &err);
    if (!rc) rc = so_compare(A, B, &o, &r, &err);
    if (!rc) rc = cli_interrupt_checkpoint(&err);
    const char *ba = strrchr(fa, '/'), *bb = strrchr(fb, '/');
    const char *tmp;
    if (!rc && plot)
        rc = (tmp = cli_plan_stage(plan, plot, &err))
                 ? so_compare_plot(tmp, &r, lab_a ? lab_a : ba ? ba + 1 : fa, lab_b ? lab_b : bb ? bb + 1 : fb, &err)
                 : err.code;
    if (!rc && summary) rc = (tmp = cli_plan_stage(plan, summary, &err)) ? write_summary(tmp, fa, fb, &r, &err) : err.code;
    if (rc) so_outplan_explain(plan, &err);
    if (!rc) rc = so_outplan_commit(plan, &err);
    so_outplan_free(plan);
    if (!rc && !cli_quiet) {
        printf("%s vs %s: %d rows of A, %.4f to %.4f s\n", fa, fb, r.n, r.t0, r.t1);
        printf("  %-24s %-24s %-7s %10s %10s %10s %8s %10s %9s %7s\n", "column A", "column B",
               "unit", "RMS A", "RMS B", "RMS diff", "% of B", "max diff", "at t (s)", "r");
        for (int k = 0; k < r.ncol; k++) {
            const so_compare_column *cc = &r.col[k];
            printf("  %-24s %-24s %-7s %10.4g %10.4g %10.4g %8.1f %10.4g %9.4f %7.4f\n",
                   cc->name_a, cc->name_b, cc->unit, cc->rms_a, cc->rms_b, cc->rms_diff,
                   cc->rms_b > 0 ? 100.0 * cc->rms_diff / cc->rms_b : NAN, cc->max_diff,
                   cc->t_max_diff, cc->corr);
        }
        if (plot) printf("wrote %s\n", plot);
        if (summary) printf("wrote %s\n", summary);
    }
    so_compare_result_free(&r);
    so_motion_free(A);
    so_motion_free(B);
    return rc ? cli_fail(cmd, &err) : SO_OK;
}
