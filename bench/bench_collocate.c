/* bench_collocate: wall time and Ipopt iterations of swingopt's direct
 * collocation on the built-in swing.
 *
 * Target case: Hermite-Simpson, N = 101 nodes (201 collocation points),
 * hip and knee free, the swingopt collocate defaults (W = 1e6, free ends,
 * exact Hessian, complex-step derivatives).  Target: median wall time under
 * 0.5 s and under 60 iterations.  For context, the trapezoidal scheme and
 * N = 201.  (Ipopt's limited-memory Hessian is not timed here: on this
 * problem it needs hundreds to thousands of iterations at ~15 ms each; see
 * tests/collocate/test_colloc_deriv.c for a small instance.)  The cases
 * are interleaved (one solve of each per repetition, starting case
 * rotated), --reps repetitions; the median, min and max wall time of
 * so_collocate (set-up, Ipopt, and the statistics) are reported.  Exits 1
 * if a case does not converge or the target is missed.
 *
 * usage: bench_collocate [--reps N] [--min-ms T (accepted, unused: each
 *                        solve is timed on its own)] */
#include "swingopt/collocate.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXREPS 101

typedef struct bcase {
    const char *name;
    so_colloc_scheme scheme;
    int nodes;
    so_colloc_hessian hessian;
    double wall[MAXREPS];
    int iters;
    int ok;
} bcase;

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    int reps = 15;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--min-ms") && i + 1 < argc) i++;
        else {
            fprintf(stderr, "usage: bench_collocate [--reps N] [--min-ms T]\n");
            return 2;
        }
    }
    if (reps < 1) reps = 1;
    if (reps > MAXREPS) reps = MAXREPS;
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        fprintf(stderr, "bench_collocate: %s\n", err.msg);
        return 1;
    }
    bcase cases[] = {
        {"hermite-simpson N=101, exact Hessian (target)", SO_COLLOC_HERMITE_SIMPSON, 101, SO_COLLOC_HESS_EXACT, {0}, 0, 1},
        {"trapezoidal N=101, exact Hessian", SO_COLLOC_TRAPEZOIDAL, 101, SO_COLLOC_HESS_EXACT, {0}, 0, 1},
        {"hermite-simpson N=201, exact Hessian", SO_COLLOC_HERMITE_SIMPSON, 201, SO_COLLOC_HESS_EXACT, {0}, 0, 1},
    };
    const int nc = (int)(sizeof cases / sizeof cases[0]);
    for (int r = 0; r < reps; r++) {
        for (int j = 0; j < nc; j++) {
            bcase *c = &cases[(j + r) % nc];
            so_colloc_opts o;
            so_colloc_defaults(&o);
            o.nodes = c->nodes;
            o.scheme = c->scheme;
            o.hessian = c->hessian;
            o.track_weight = 1e6; /* the swingopt collocate default */
            so_colloc_result res;
            double t0 = so_wall_seconds();
            int rc = so_collocate(m, s, &o, &res, &err);
            c->wall[r] = so_wall_seconds() - t0;
            c->iters = res.iterations;
            if (rc) c->ok = 0;
            so_colloc_result_free(&res);
        }
    }
    printf("direct collocation on the built-in swing (hip + knee free, W = 1e6, free ends), "
           "%d repetitions\n", reps);
    printf("  %-48s %10s %10s %10s %6s\n", "case", "median s", "min s", "max s", "iters");
    int status = 0;
    for (int j = 0; j < nc; j++) {
        bcase *c = &cases[j];
        qsort(c->wall, (size_t)reps, sizeof(double), cmp);
        double med = reps % 2 ? c->wall[reps / 2] : 0.5 * (c->wall[reps / 2 - 1] + c->wall[reps / 2]);
        printf("  %-48s %10.4f %10.4f %10.4f %6d%s\n", c->name, med, c->wall[0], c->wall[reps - 1], c->iters,
               c->ok ? "" : "  NOT CONVERGED");
        if (!c->ok) status = 1;
        if (j == 0) {
            int met = med < 0.5 && c->iters < 60;
            printf("  target (< 0.5 s, < 60 iterations): %s\n", met ? "met" : "MISSED");
            if (!met) status = 1;
        }
    }
    so_traj_delete(s);
    so_model_free(m);
    return status;
}
