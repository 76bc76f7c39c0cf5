/* bench_passive: wall time of the whole `swingopt passive` process on the
 * default data (the built-in model and synthetic swing), and the number of
 * simulations the search needed.
 *
 * Cases, interleaved run by run (one of each per repetition) so that a
 * change in machine load hits all of them alike:
 *   process        swingopt passive --quiet --out TMP --summary TMP
 *                  (the default overlay figure, SVG, is written too)
 *   process-png    the same with --plot TMP.png (the figure as a PNG)
 *   process-noplot the same with --plot none
 *   library        so_passive() alone in this process (no start-up, no
 *                  output), wall and CPU time
 * Reported: median, min and max per case; the simulations by stage from
 * the summary of the last run (the search is deterministic).
 *
 * usage: bench_passive [--exe PATH] [--runs N] [--threads N]
 *   --exe      the swingopt program (default: ../src/cli/swingopt next to
 *              this program's directory)
 *   --runs     repetitions (default 21)
 *   --threads  passed to --threads and so_passive (default: the program's
 *              default, 2) */
#include "swingopt/passive.h"
#include "swingopt/summary.h"

#include <errno.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

#define MAXRUNS 201

static double now(clockid_t c)
{
    struct timespec ts;
    clock_gettime(c, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void report(const char *name, double *v, int n, const char *unit)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    printf("  %-30s median %8.1f %s   min %8.1f   max %8.1f   (%d runs)\n", name, v[n / 2], unit, v[0], v[n - 1], n);
}

/* exe passive ARGS (split at spaces: the benchmark's own arguments, its
 * temporary folder from mkdtemp has none), started with posix_spawn, not
 * through a shell, so the figure is the process's own wall time. */
static int run_process(const char *exe, const char *args, double *wall)
{
    char buf[8192], *argv[64];
    int n = 0;
    snprintf(buf, sizeof buf, "%s", args);
    argv[n++] = (char *)exe;
    argv[n++] = "passive";
    for (char *tok = strtok(buf, " "); tok && n < 63; tok = strtok(NULL, " ")) argv[n++] = tok;
    argv[n] = NULL;
    double t0 = now(CLOCK_MONOTONIC);
    pid_t pid;
    if (posix_spawn(&pid, exe, NULL, NULL, argv, environ) != 0) return -1;
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    *wall = now(CLOCK_MONOTONIC) - t0;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int main(int argc, char **argv)
{
    char exe[4096] = "";
    int runs = 21, threads = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--exe") && a + 1 < argc) snprintf(exe, sizeof exe, "%s", argv[++a]);
        else if (!strcmp(argv[a], "--runs") && a + 1 < argc) runs = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--threads") && a + 1 < argc) threads = atoi(argv[++a]);
        else {
            fprintf(stderr, "usage: bench_passive [--exe PATH] [--runs N] [--threads N]\n");
            return 2;
        }
    }
    if (runs < 1 || runs > MAXRUNS) {
        fprintf(stderr, "bench_passive: --runs must be 1..%d\n", MAXRUNS);
        return 2;
    }
    if (!exe[0]) {
        char self[4000];
        ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        if (n <= 0) {
            fprintf(stderr, "bench_passive: cannot find myself; give --exe\n");
            return 2;
        }
        self[n] = '\0';
        char *slash = strrchr(self, '/');
        if (slash) *slash = '\0';
        snprintf(exe, sizeof exe, "%s/../src/cli/swingopt", self);
    }
    if (access(exe, X_OK)) {
        fprintf(stderr, "bench_passive: %s is not executable; give --exe\n", exe);
        return 2;
    }
    char tmp[] = "/tmp/bench-passive-XXXXXX";
    if (!mkdtemp(tmp)) {
        perror("mkdtemp");
        return 1;
    }
    char targs[64] = "";
    if (threads > 0) snprintf(targs, sizeof targs, " --threads %d", threads);
    char a_full[4096], a_png[4096], a_noplot[4096];
    snprintf(a_full, sizeof a_full, "--quiet --out %s/for_pass_swing.mot --summary %s/passive.json%s", tmp, tmp, targs);
    snprintf(a_png, sizeof a_png, "--quiet --plot %s/p.png --out %s/p.mot --summary %s/p.json%s", tmp, tmp, tmp, targs);
    snprintf(a_noplot, sizeof a_noplot, "--quiet --plot none --out %s/np.mot --summary %s/np.json%s", tmp, tmp, targs);

    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        fprintf(stderr, "bench_passive: %s\n", err.msg);
        return 1;
    }
    so_passive_opts o;
    so_passive_defaults(m, &o, &err);
    if (threads > 0) o.threads = threads; /* else the default (2) */

    static double t_full[MAXRUNS], t_png[MAXRUNS], t_noplot[MAXRUNS], t_lib[MAXRUNS], c_lib[MAXRUNS];
    int sims = 0, bad = 0;
    /* one warm-up of each (page cache, fontconfig cache) */
    double w;
    if (run_process(exe, a_full, &w) || run_process(exe, a_png, &w) || run_process(exe, a_noplot, &w)) {
        fprintf(stderr, "bench_passive: %s passive failed\n", exe);
        return 1;
    }
    for (int r = 0; r < runs; r++) {
        int rc1 = run_process(exe, a_full, &t_full[r]);
        int rc2 = run_process(exe, a_noplot, &t_noplot[r]) | run_process(exe, a_png, &t_png[r]);
        so_passive_result res;
        double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
        int rc3 = so_passive(m, s, &o, &res, &err);
        t_lib[r] = now(CLOCK_MONOTONIC) - w0;
        c_lib[r] = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
        sims = res.simulations;
        so_passive_result_free(&res);
        if (rc1 || rc2 || rc3) bad++;
    }
    for (int r = 0; r < runs; r++) {
        t_full[r] *= 1e3;
        t_noplot[r] *= 1e3;
        t_png[r] *= 1e3;
        t_lib[r] *= 1e3;
        c_lib[r] *= 1e3;
    }
    printf("swingopt passive on the default data (built-in leg and synthetic swing), %s\n", exe);
    report("process (default SVG figure)", t_full, runs, "ms");
    double median_full = t_full[runs / 2];
    report("process, --plot x.png", t_png, runs, "ms");
    report("process, --plot none", t_noplot, runs, "ms");
    report("so_passive() wall", t_lib, runs, "ms");
    report("so_passive() CPU", c_lib, runs, "ms");

    char sp[4200];
    snprintf(sp, sizeof sp, "%s/passive.json", tmp);
    so_summary *js = NULL;
    if (so_summary_read(sp, &js, &err) == 0) {
        double x[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
        so_summary_get_number(js, "simulations", &x[0]);
        so_summary_get_number(js, "simulations_by_stage.grid", &x[1]);
        so_summary_get_number(js, "simulations_by_stage.local", &x[2]);
        so_summary_get_number(js, "simulations_by_stage.polish", &x[3]);
        so_summary_get_number(js, "simulations_by_stage.with_sensitivities", &x[4]);
        so_summary_get_number(js, "local_minima", &x[5]);
        printf("  simulations per run: %.0f (grid %.0f, local %.0f, polish %.0f; %.0f with sensitivities); "
               "%.0f local minimum(a); library count %d\n",
               x[0], x[1], x[2], x[3], x[4], x[5], sims);
        so_summary_free(js);
    }
    /* issue 17 item 4 (the target was 100 ms before it) */
    printf("  target: whole process under 50 ms: with the default figure %s (median %.1f ms), without %s "
           "(%.1f ms); a PNG figure adds %.1f ms\n",
           median_full < 50 ? "met" : "NOT met", median_full, t_noplot[runs / 2] < 50 ? "met" : "NOT met",
           t_noplot[runs / 2], t_png[runs / 2] - t_noplot[runs / 2]);
    if (bad) printf("  %d runs failed\n", bad);
    char cmd[256];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd)) {}
    so_traj_delete(s);
    so_model_free(m);
    return bad ? 1 : 0;
}
