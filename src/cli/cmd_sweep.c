/* swingopt sweep: run a problem over a grid of parameters on a pool of
 * threads, resumably (swingopt/sweep.h). */
#include "cli.h"
#include "swingopt/sweep.h"
#include "swingopt/plot.h"

#include <getopt.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CMD "sweep"

static void help(void)
{
    printf(
        "usage: swingopt sweep SWEEP.ini [--jobs N] [--shard K/N] [--out FILE.csv]\n"
        "                      [--restart] [--plot FILE|none] [--plot-only]\n"
        "                      [--dry-run] [--quiet]\n\n"
        "Run a problem (see swingopt run --help) at every point of a parameter grid and\n"
        "write one CSV row per point: index, the parameters, status (ok, not_converged,\n"
        "failed), the task's metrics, note.  The sweep file is a problem file with a\n"
        "[sweep] section; values refer to the parameters as ${NAME}; file names are\n"
        "relative to the folder of the file that names them:\n\n"
        "    [sweep]\n"
        "    base = passive.ini            ; optional: the problem to start from\n"
        "    foot = linspace 0 2 11        ; or logspace A B N, range A B STEP, or a\n"
        "                                  ; list V1, V2, ... (numbers or text)\n"
        "    combine = grid                ; every combination (default) or zip\n"
        "    out = ../results/foot.csv     ; default results/<file stem>.csv (in the\n"
        "                                  ; working directory)\n"
        "    [model]\n"
        "    calcn.added-mass = ${foot}\n\n"
        "Every point is checked before anything runs.  Points that share model\n"
        "parameters share one model.  In a sweep the task section's out, summary and\n"
        "plot keys are ignored, a passive search uses one thread unless it sets\n"
        "threads, and collocations run one at a time (MUMPS, Ipopt's linear solver, is\n"
        "not thread-safe: spread collocation sweeps over processes with --shard).\n\n"
        "An optional [plot] section draws the result after a complete run:\n"
        "    file = results/x.png   (default: the CSV's name with .png)\n"
        "    kind = auto|line|heatmap   auto: a heat map when x and y are two grid\n"
        "                           parameters, else a line plot\n"
        "    x = COLUMN             a parameter or a metric (default: the first parameter)\n"
        "    y = COLUMN[,COLUMN]    line: metrics to draw (default error_rms_deg or the\n"
        "                           first metric); heat map: the second parameter\n"
        "    z = COLUMN             heat map colour (default as y of a line plot)\n"
        "    xlog, zlog = yes       log10 scale of x (line) or of the colour (heat map)\n"
        "    contours = N           heat map contour lines\n"
        "    mark-min = yes|no      mark the lowest cell (default yes)\n"
        "    mark-problem = F.ini   heat map: run this problem (e.g. problems/passive.ini)\n"
        "    mark-x, mark-y = METRIC  and mark its result there (e.g.\n"
        "                           initial_velocity_deg_s.hip_angle), labelled mark-label\n"
        "    title, xlabel, ylabel, zlabel, width, height\n"
        "The metrics of each task: swingopt run --keys TASK.\n\n"
        "  --jobs N       worker threads (default: the number of CPUs).  The CSV is the\n"
        "                 same, byte for byte, whatever N (each point is computed alone,\n"
        "                 rows are sorted by index)\n"
        "  --shard K/N    run only the points with index mod N = K - 1, for a SLURM job\n"
        "                 array or GNU parallel; join the shard CSVs with swingopt merge\n"
        "                 (default --out: results/<stem>.shardKofN.csv)\n"
        "  --out FILE     result CSV (default: the [sweep] out or results/<stem>.csv)\n"
        "  --restart      discard the rows of an earlier, interrupted run\n"
        "  --plot FILE    draw the figure to FILE (PNG/SVG/PDF) after the run\n"
        "  --plot none    do not draw it (the same as --no-plot; default: drawn when\n"
        "                 [plot] exists and the run is complete and not a shard)\n"
        "  --plot-only    only redraw the figure from an existing CSV\n"
        "  --dry-run      list the points and exit\n"
        "  --max-points N stop after N new points, as if interrupted (for tests)\n"
        "  --quiet        no progress line on stderr\n\n"
        "Resume: completed rows are appended to FILE.csv.part as they finish; SIGINT or\n"
        "SIGTERM stops cleanly (running points finish, their rows are kept; a second\n"
        "signal stops at once); the same command then resumes.  FILE.csv appears, sorted\n"
        "and complete, only at the end.\n"
        "exit status: 0 complete (failed points are rows with status failed); 2 bad input;\n"
        "3 interrupted (rerun to resume);\n"
        SO_EENV_HELP);
}

typedef struct prog {
    int tty;
    double last;
} prog;

static void progress_line(const char *line, int final, void *user)
{
    prog *p = user;
    double now = so_wall_seconds();
    if (p->tty) {
        fprintf(stderr, "\r%s\033[K%s", line, final ? "\n" : "");
    } else if (final || now - p->last >= 10.0) {
        fprintf(stderr, "%s\n", line);
        p->last = now;
    }
    fflush(stderr);
}

/* --dry-run: the points (of this shard) with their parameter values, as CSV on stdout. */
static void print_points(so_sweep *s, const so_sweep_opts *so, const char *file, const char *out)
{
    int np = so_sweep_points(s), npar = so_sweep_nparams(s);
    printf("%s: %d points, task %s, out %s\n", file, np, so_task_name(so_sweep_task(s)), out);
    const char *vals[32];
    printf("index");
    for (int k = 0; k < npar; k++) printf(",%s", so_sweep_param_name(s, k));
    printf("\n");
    for (int i = 0; i < np; i++) {
        if (so->nshard > 1 && i % so->nshard != so->shard - 1) continue;
        so_sweep_point(s, i, vals);
        printf("%d", i);
        for (int k = 0; k < npar; k++) printf(",%s", vals[k]);
        printf("\n");
    }
}

/* The sweep's default output file, with .shardKofN before the extension for a shard. */
static void default_out(so_sweep *s, const so_sweep_opts *so, char *outbuf, size_t size)
{
    snprintf(outbuf, size, "%s", so_sweep_default_out(s));
    if (so->nshard <= 1) return;
    char *dot = strrchr(outbuf, '.'), *sl = strrchr(outbuf, '/');
    char ext[32] = ".csv";
    if (dot && (!sl || dot > sl)) {
        snprintf(ext, sizeof ext, "%s", dot);
        *dot = '\0';
    }
    size_t u = strlen(outbuf);
    snprintf(outbuf + u, size - u, ".shard%dof%d%s", so->shard, so->nshard, ext);
}

/* The figure of a sweep, staged in plan (so_sweep_opts.before_commit) */
typedef struct fig_job {
    so_sweep *s;
    so_outplan *plan;
    char fig[4096];
    int drawn;
    int hook;  /* called before the CSV's rename */
} fig_job;

static int draw_staged(const char *csv, void *user, so_error *err)
{
    fig_job *j = user;
    const char *tmp = so_outplan_stage(j->plan, j->fig, err);
    int rc = tmp ? so_sweep_plot_file(j->s, csv, tmp, err) : err->code ? err->code : SO_EENV;
    if (rc) {
        so_outplan_explain(j->plan, err);
        size_t n = strlen(err->msg);
        if (j->hook && n + 100 < sizeof err->msg)
            snprintf(err->msg + n, sizeof err->msg - n,
                     " (neither the figure nor the CSV was written; the rows are kept: rerun to "
                     "retry)");
    }
    j->drawn = !rc;
    return rc;
}

/* Run the points, interruptibly, with progress unless quiet; reports a failure itself. */
static int run_points(so_sweep *s, so_sweep_opts *so, const char *out, so_error *err)
{
    /* the journal holds whole lines: a second signal may end it at once */
    cli_interrupt_install("\nswingopt sweep: stopping: running points finish, their "
                                          "rows are kept (signal again to stop now)\n");
    so->cancel = cli_cancelled;
    prog pr = {isatty(2), 0};
    if (!cli_quiet) {
        so->progress = progress_line;
        so->progress_user = &pr;
    }
    so_sweep_stats st;
    int rc = so_sweep_run(s, so, &st, err);
    if (rc) {
        cli_fail(CMD, err);
        return rc;
    }
    if (!cli_quiet)
        printf("wrote %s: %d points (%d run now, %d from an earlier run; %d failed, %d not converged)\n",
               out, st.points, st.ran, st.resumed, st.failed, st.not_converged);
    return SO_OK;
}

int cmd_sweep(int argc, char **argv)
{
    static const struct option opts[] = {
        {"jobs", required_argument, 0, 'j'},   {"shard", required_argument, 0, 'k'},
        {"out", required_argument, 0, 'o'},    {"restart", no_argument, 0, 'r'},
        {"plot", required_argument, 0, 'p'},   {"no-plot", no_argument, 0, 'n'},
        {"plot-only", no_argument, 0, 'P'},    {"dry-run", no_argument, 0, 'd'},
        {"max-points", required_argument, 0, 'm'}, {"quiet", no_argument, 0, 'q'},
        {"help", no_argument, 0, 'h'},         {0, 0, 0, 0}};
    so_sweep_opts so;
    memset(&so, 0, sizeof so);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    so.jobs = ncpu > 0 ? (int)ncpu : 1;
    const char *plot = NULL;
    int no_plot = 0, plot_only = 0, dry = 0, c, rc;
    cli_seen seen = {0}; /* an option given twice is refused */
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "hj:", opts, NULL)) != -1) {
        if (cli_once_getopt(CMD, &seen, opts, NULL, c, optarg)) return SO_EINPUT;
        switch (c) {
        case 'j':
            if ((rc = cli_parse_int(CMD, "--jobs", optarg, &so.jobs))) return rc;
            if (so.jobs < 1 || so.jobs > 1024) return cli_usage(CMD, "--jobs must be 1..1024");
            break;
        case 'k': {
            /* strtol, not sscanf("%d"): a number beyond int is no shard
             * (sscanf's overflow is undefined and wrapped 99999999999) */
            char *slash = NULL, *end = NULL;
            errno = 0;
            long k = strtol(optarg, &slash, 10), n = 0;
            int ok = slash != optarg && *slash == '/' && errno != ERANGE;
            if (ok) {
                n = strtol(slash + 1, &end, 10);
                ok = end != slash + 1 && !*end && errno != ERANGE;
            }
            if (!ok || n < 1 || n > 1000000 || k < 1 || k > n)
                return cli_usage(CMD, "--shard: expected K/N with 1 <= K <= N <= 1000000 (the most "
                                 "points a sweep may have), not '%s'", optarg);
            so.shard = (int)k;
            so.nshard = (int)n;
            break;
        }
        case 'o':
            if (!optarg[0]) return cli_usage(CMD, "--out '': an empty file name (give a path)");
            so.out = optarg;
            break;
        case 'r': so.restart = 1; break;
        case 'p':
            /* --plot none, as every command that plots takes it */
            if (!strcmp(optarg, "none")) no_plot = 1;
            else plot = optarg;
            break;
        case 'n': no_plot = 1; break;
        case 'P': plot_only = 1; break;
        case 'd': dry = 1; break;
        case 'm':
            if ((rc = cli_parse_int(CMD, "--max-points", optarg, &so.max_points))) return rc;
            if (so.max_points < 1) return cli_usage(CMD, "--max-points must be >= 1");
            break;
        case 'q': cli_quiet = 1; break;
        case 'h': help(); return 0;
        default: return cli_usage(CMD, "unknown or incomplete option '%s'", argv[optind - 1]);
        }
    }
    if (optind >= argc) return cli_usage(CMD, "no sweep file given");
    if (optind + 1 < argc) return cli_usage(CMD, "unexpected argument '%s'", argv[optind + 1]);
    if (plot && no_plot) return cli_usage(CMD, "--plot and --no-plot contradict each other");
    /* before the sweep runs, not after hours of it */
    if (plot && !so_plot_device_for(plot))
        return cli_usage(CMD, "--plot '%s': cannot tell the plot format from the extension (use "
                         ".png, .svg or .pdf)", plot);
    so_error err = {0};
    so_sweep *s = NULL;
    if ((rc = so_sweep_read(argv[optind], &s, &err))) return cli_fail(CMD, &err);
    char outbuf[4096];
    const char *out = so.out;
    if (!out) {
        default_out(s, &so, outbuf, sizeof outbuf);
        out = outbuf;
        so.out = out;
    }
    if (dry) { /* the file the run would write: --out, or the shard's default */
        print_points(s, &so, argv[optind], out);
        so_sweep_free(s);
        return 0;
    }
    /* the outputs planned before anything runs: the CSV and the figure
     * must not be an input nor one file */
    int draw = !no_plot && (plot || plot_only || (so.nshard <= 1 && so_sweep_has_plot(s)));
    fig_job fj = {s, NULL, "", 0, 0};
    so_outplan *pl = cli_plan_begin();
    {
        const char *ins[16];
        int nin = so_sweep_inputs(s, ins, 16);
        rc = 0;
        for (int i = 0; i < nin; i++) rc = cli_plan_io(pl, rc, 0, ins[i], "the sweep file", &err);
        if (plot_only) rc = cli_plan_io(pl, rc, 0, out, "the sweep result", &err);
        else rc = cli_plan_io(pl, rc, 1, out, "--out", &err);
        if (!rc && draw && !(rc = so_sweep_plot_path(s, out, plot, fj.fig, sizeof fj.fig, &err)))
            rc = cli_plan_io(pl, rc, 1, fj.fig, plot ? "--plot" : "the figure", &err);
        if ((rc = cli_plan_check(CMD, &pl, rc, &err))) {
            so_sweep_free(s);
            return rc;
        }
    }
    /* the CSV and its figure are all or nothing: the figure is drawn from
     * the staged CSV, both are renamed only when both were written */
    fj.plan = pl;
    if (draw && !plot_only) {
        so.before_commit = draw_staged;
        so.before_commit_user = &fj;
        fj.hook = 1;
    }
    if (!plot_only && (rc = run_points(s, &so, out, &err))) {
        so_outplan_free(pl);
        so_sweep_free(s);
        return rc;
    }
    if (draw && !fj.drawn) rc = draw_staged(out, &fj, &err);
    if (!rc && draw) rc = so_outplan_commit(pl, &err);
    if (rc == SO_OK && draw && !cli_quiet) printf("wrote %s\n", fj.fig);
    if (rc && draw) cli_fail(CMD, &err);
    so_outplan_free(pl);
    so_sweep_free(s);
    return rc;
}
