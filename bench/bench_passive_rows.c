/* bench_passive_rows: passive search time against the number of data rows.
 *
 * The built-in swing (101 rows, 0.41 s) is resampled at R rows evenly
 * spaced over the same interval, from its quintic Hermite interpolant
 * (so_swing_eval: q, u and udot at each new time), so every case is the
 * same motion, only sampled more or less densely.  For each R, so_passive()
 * with the default options runs --reps times (interleaved over R); reported:
 * median wall time, simulations, ms per simulation, and the exponent of a
 * least-squares fit time ~ R^p over the cases up to 3201 rows and over all.
 *
 * --big R (e.g. 1000000): additionally writes the resampled swing of R rows
 * to a SIMM motion file, and times reading it (so_swing_read) against one
 * search on it (once: this takes seconds).
 *
 * --all-rows: every row in every stage of the search (so_passive_opts
 * all_rows; the default subsamples the grid and local stages above 1024
 * rows), the search as it was before the subsample, for comparison.
 *
 * usage: bench_passive_rows [--reps N] [--min-ms T] [--max-rows R] [--big R]
 *                           [--threads N] [--all-rows] */
#include "swingopt/motion.h"
#include "swingopt/passive.h"
#include "swingopt/swing.h"
#include "swingopt/traj.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the swing s resampled at R evenly spaced rows over its range */
static so_traj *resample(const so_model *m, const so_traj *s, int R)
{
    so_traj *r = calloc(1, sizeof *r);
    if (!r || so_traj_alloc(r, R, s->ndof, 0)) { free(r); return NULL; }
    double t0 = s->t[0], t1 = s->t[s->n - 1];
    for (int k = 0; k < R; k++) {
        double t = k == R - 1 ? t1 : t0 + (t1 - t0) * k / (R - 1);
        r->t[k] = t;
        so_swing_eval(s, t, r->q + (size_t)k * s->ndof, r->u + (size_t)k * s->ndof,
                      r->udot + (size_t)k * s->ndof);
    }
    so_traj_label(r, m);
    snprintf(r->source, sizeof r->source, "resampled %d", R);
    return r;
}

/* least-squares slope of log y against log x */
static double slope(const double *x, const double *y, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        double a = log(x[i]), b = log(y[i]);
        sx += a; sy += b; sxx += a * a; sxy += a * b;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* mo (NULL: it could not be made) to a new file named from the template
 * path (mkstemps, suffix ".mot"); 0, or -1 with the reason on stderr */
static int write_temp(const so_motion *mo, char *path)
{
    so_error err = {0};
    int fd = mkstemps(path, 4);
    if (!mo || fd < 0) return -1;
    close(fd);
    if (so_motion_write_simm(path, mo, &err)) {
        fprintf(stderr, "bench_passive_rows: %s\n", err.msg);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    int reps = 5, max_rows = 10000, big = 0, threads = 0, all_rows = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--reps") && a + 1 < argc) reps = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--min-ms") && a + 1 < argc) a++; /* accepted, unused */
        else if (!strcmp(argv[a], "--max-rows") && a + 1 < argc) max_rows = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--big") && a + 1 < argc) big = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--threads") && a + 1 < argc) threads = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--all-rows")) all_rows = 1;
        else {
            fprintf(stderr, "usage: bench_passive_rows [--reps N] [--max-rows R] [--big R] [--threads N] [--all-rows]\n");
            return 2;
        }
    }
    if (reps < 1 || reps > 101) reps = 5;
    static const int rows_all[] = {26, 51, 101, 201, 401, 801, 1601, 3201, 6401, 10000};
    int nc = 0;
    while (nc < 10 && rows_all[nc] <= max_rows) nc++;
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        fprintf(stderr, "bench_passive_rows: %s\n", err.msg);
        return 1;
    }
    so_passive_opts o;
    so_passive_defaults(m, &o, &err);
    if (threads > 0) o.threads = threads;
    o.all_rows = all_rows;
    so_traj *sw[10];
    for (int c = 0; c < nc; c++)
        if (!(sw[c] = resample(m, s, rows_all[c]))) return 1;
    static double t[10][101], tc[10][101];
    int sims[10] = {0};
    double obj[10] = {0}, u0[10][2] = {{0}};
    for (int r = 0; r < reps; r++)
        for (int cc = 0; cc < nc; cc++) {
            int c = (cc + r) % nc;
            so_passive_result res;
            double w0 = now(), c0 = cpu();
            int rc = so_passive(m, sw[c], &o, &res, &err);
            t[c][r] = now() - w0;
            tc[c][r] = cpu() - c0;
            if (rc && rc != SO_ENUMERIC) {
                fprintf(stderr, "bench_passive_rows: %d rows: %s\n", rows_all[c], err.msg);
                return 1;
            }
            sims[c] = res.simulations;
            obj[c] = res.objective_rms;
            u0[c][0] = res.init_u[res.free_dof[0]];
            u0[c][1] = res.init_u[res.free_dof[1]];
            so_passive_result_free(&res);
        }
    printf("passive search (so_passive, default options%s) on the built-in swing resampled, %d reps\n",
           all_rows ? ", every row in every stage" : "", reps);
    printf("  %7s %10s %10s %6s %9s %12s %12s %12s\n", "rows", "median ms", "cpu ms", "sims", "ms/sim",
           "rms (deg)", "hip0 (d/s)", "knee0 (d/s)");
    double xs[10], ys[10], yc[10];
    int n_to_3201 = 0;
    for (int c = 0; c < nc; c++) {
        qsort(t[c], (size_t)reps, sizeof(double), cmp);
        qsort(tc[c], (size_t)reps, sizeof(double), cmp);
        double med = t[c][reps / 2] * 1e3;
        xs[c] = rows_all[c];
        ys[c] = med;
        yc[c] = tc[c][reps / 2] * 1e3;
        if (rows_all[c] <= 3201) n_to_3201++;
        printf("  %7d %10.1f %10.1f %6d %9.3f %12.6f %12.4f %12.4f\n", rows_all[c], med, yc[c], sims[c],
               med / sims[c], obj[c] * 180 / M_PI, u0[c][0] * 180 / M_PI, u0[c][1] * 180 / M_PI);
    }
    if (n_to_3201 >= 2)
        printf("  fitted exponent, rows <= 3201: %.3f (wall), %.3f (cpu)\n", slope(xs, ys, n_to_3201),
               slope(xs, yc, n_to_3201));
    if (nc >= 2) printf("  fitted exponent, all: %.3f (wall), %.3f (cpu)\n", slope(xs, ys, nc), slope(xs, yc, nc));
    for (int c = 0; c < nc; c++)
        if (rows_all[c] == 101)
            for (int d = 0; d < nc; d++)
                if (rows_all[d] == 3201)
                    printf("  3201 rows / 101 rows: %.2fx (wall), %.2fx (cpu)\n", ys[d] / ys[c], yc[d] / yc[c]);
    if (big > 0) {
        so_traj *b = resample(m, s, big);
        so_motion *mo = b ? so_traj_motion(m, b, "big", SO_TRAJ_VEL | SO_TRAJ_ACC) : NULL;
        char path[] = "/tmp/bench-rows-XXXXXX.mot";
        if (write_temp(mo, path)) return 1;
        so_motion_free(mo);
        so_traj_delete(b);
        /* each stage of `swingopt passive --data FILE --out FILE`, CPU
         * time of the process (the search's two threads summed) and wall */
        so_traj *rb = NULL, *kn = NULL;
        so_motion *mi = NULL;
        double c[8], w[8];
        int st = 0, stride = 1;
        c[st] = cpu(), w[st++] = now();
        if (so_motion_read(path, NULL, &mi, &err)) {
            fprintf(stderr, "bench_passive_rows: %s\n", err.msg);
            return 1;
        }
        c[st] = cpu(), w[st++] = now();
        if (so_swing_from_motion(m, mi, NULL, &rb, &err)) {
            fprintf(stderr, "bench_passive_rows: %s\n", err.msg);
            return 1;
        }
        so_motion_free(mi);
        c[st] = cpu(), w[st++] = now();
        so_swing_knots(rb, &kn, &stride, &err);
        c[st] = cpu(), w[st++] = now();
        so_passive_result res;
        int rc = so_passive(m, rb, &o, &res, &err);
        c[st] = cpu(), w[st++] = now();
        so_motion *mr = so_traj_motion(m, &res.sim.traj, "out", SO_TRAJ_ALL);
        char opath[] = "/tmp/bench-rows-out-XXXXXX.mot";
        if (write_temp(mr, opath)) return 1;
        c[st] = cpu(), w[st++] = now();
        static const char *const what[] = {"read (so_motion_read)", "map and check (so_swing_from_motion)",
                                           "knots (so_swing_knots, again inside the search)",
                                           "search (so_passive)", "write the result (all rows: q, u, udot, tau)"};
        printf("  %d rows (%s): the interpolant's knots every %d rows (%d); %d simulations, rc %d\n", big, path,
               stride, kn ? kn->n : big, res.simulations, rc);
        printf("    %-50s %10s %10s\n", "stage", "cpu ms", "wall ms");
        for (int k = 0; k + 1 < st; k++)
            printf("    %-50s %10.0f %10.0f\n", what[k], 1e3 * (c[k + 1] - c[k]), 1e3 * (w[k + 1] - w[k]));
        printf("    %-50s %10.0f %10.0f\n", "total", 1e3 * (c[st - 1] - c[0]), 1e3 * (w[st - 1] - w[0]));
        so_motion_free(mr);
        so_traj_delete(kn);
        so_passive_result_free(&res);
        so_traj_delete(rb);
        unlink(opath);
        unlink(path);
    }
    return 0;
}
