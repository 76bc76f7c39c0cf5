/* bench_mumps: which MUMPS fill-reducing ordering makes swingopt's direct
 * collocation fastest, as a function of the mesh.
 *
 * Case: the swingopt collocate defaults on the built-in swing (Hermite-
 * Simpson, hip and knee free, W = 1e6, exact Hessian, complex-step
 * derivatives) at N = 101, 201, ... doubling up to --max-nodes (default
 * 12801), each solved with every ordering MUMPS offers through Ipopt's
 * mumps_pivot_order (auto = 7, Ipopt's default, MUMPS chooses; amd 0, amf
 * 2, scotch 3, pord 4, metis 5, qamd 6; an ordering MUMPS was built
 * without falls back to its automatic choice, which shows here as the same
 * time as auto).  Per repetition the orderings run interleaved, the start
 * rotated, so the machine's load drifts across all of them alike; the
 * median CPU time (and wall time) of so_collocate is reported with its ratio to auto at
 * the same N (ratios within one N are what to compare on a shared
 * machine), and the objective is checked to agree across orderings
 * (relative 1e-6: the ordering changes only rounding).
 *
 * usage: bench_mumps [--reps R (default 3; the two largest meshes run
 *                    once)] [--min-nodes N] [--max-nodes N] (the meshes
 *                    101, 201, ... between them) [--min-ms T (accepted,
 *                    unused)] */
#include "swingopt/collocate.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

/* CPU seconds of this process (user + system): on a shared machine far
 * steadier than wall time, and the same thing here (the solve is one
 * thread: sequential MUMPS, reference BLAS). */
static double cpu_seconds(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

#define MAXREPS 15
#define NORD 7

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof(double), cmp);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

int main(int argc, char **argv)
{
    int reps = 3, min_nodes = 101, max_nodes = 12801;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--max-nodes") && i + 1 < argc) max_nodes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--min-nodes") && i + 1 < argc) min_nodes = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--min-ms") && i + 1 < argc) i++;
        else {
            fprintf(stderr, "usage: bench_mumps [--reps R] [--min-nodes N] [--max-nodes N] [--min-ms T]\n");
            return 2;
        }
    }
    if (reps < 1) reps = 1;
    if (reps > MAXREPS) reps = MAXREPS;
    static const int ord[NORD] = {SO_COLLOC_ORDER_AUTO,   SO_COLLOC_ORDER_AMD,   SO_COLLOC_ORDER_AMF,
                                  SO_COLLOC_ORDER_SCOTCH, SO_COLLOC_ORDER_PORD,  SO_COLLOC_ORDER_METIS,
                                  SO_COLLOC_ORDER_QAMD};
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        fprintf(stderr, "bench_mumps: %s\n", err.msg);
        return 1;
    }
    so_colloc_opts def;
    so_colloc_defaults(&def);
    printf("MUMPS ordering against the mesh: swingopt collocate defaults on the built-in swing\n"
           "(Hermite-Simpson, hip + knee free, W = 1e6); medians of so_collocate's CPU and wall time,\n"
           "the CPU time's ratio to auto at the same N;\n"
           "swingopt's default ordering at each N is marked *\n");
    printf("  %6s %-7s %9s %7s %9s %6s %14s\n", "N", "order", "CPU s", "/auto", "wall s", "iters", "objective");
    int status = 0;
    for (int N = 101; N <= max_nodes; N = 2 * N - 1) {
        if (N < min_nodes) continue;
        int R = N >= 6401 ? 1 : reps;
        double wall[NORD][MAXREPS], cpu[NORD][MAXREPS], obj[NORD];
        int iters[NORD], ok[NORD];
        for (int k = 0; k < NORD; k++) ok[k] = 1;
        for (int r = 0; r < R; r++)
            for (int j = 0; j < NORD; j++) {
                int k = (j + r) % NORD;
                so_colloc_opts o = def;
                o.nodes = N;
                o.mumps_ordering = ord[k];
                so_colloc_result res;
                double t0 = so_wall_seconds(), c0 = cpu_seconds();
                int rc = so_collocate(m, s, &o, &res, &err);
                wall[k][r] = so_wall_seconds() - t0;
                cpu[k][r] = cpu_seconds() - c0;
                iters[k] = res.iterations;
                obj[k] = res.objective;
                if (rc) {
                    ok[k] = 0;
                    fprintf(stderr, "bench_mumps: N = %d, %s: %s\n", N, so_colloc_ordering_name(ord[k]), err.msg);
                }
                so_colloc_result_free(&res);
            }
        so_colloc_opts o = def;
        o.nodes = N;
        int chosen = so_colloc_ordering_used(&o);
        double med[NORD], medw[NORD];
        for (int k = 0; k < NORD; k++) {
            med[k] = median(cpu[k], R);
            medw[k] = median(wall[k], R);
        }
        for (int k = 0; k < NORD; k++) {
            int agree = fabs(obj[k] - obj[0]) <= 1e-6 * fabs(obj[0]);
            printf("  %6d %-7s %9.3f %7.3f %9.3f %6d %14.8g%s%s%s\n", N, so_colloc_ordering_name(ord[k]), med[k],
                   med[k] / med[0], medw[k], iters[k], obj[k], ord[k] == chosen ? " *" : "", ok[k] ? "" : "  FAILED",
                   agree ? "" : "  OBJECTIVE DIFFERS");
            if (!ok[k] || !agree) status = 1;
        }
        fflush(stdout);
    }
    so_traj_delete(s);
    so_model_free(m);
    return status;
}
