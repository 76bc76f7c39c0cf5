/* bench_task_call: the C side of the Python module's per-call overhead
 * (bench/python_bench.py): one `swingopt inverse` through the task layer on
 * the built-in swing, as the module makes it: so_task_create, so_task_check,
 * so_task_run, so_task_result_free, so_task_free (model and swing loaded
 * once).  Reported: median, min and max microseconds per call over --reps
 * loops of at least --min-ms each.
 *
 * usage: bench_task_call [--reps N] [--min-ms T] */
#include "swingopt/swing.h"
#include "swingopt/task.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int one_call(const so_model *m, const so_traj *s)
{
    so_error err = {0};
    so_task_spec *t = so_task_create(SO_TASK_INVERSE, m, s, &err);
    so_task_result *r = NULL;
    int rc = !t || so_task_check(t, NULL, &err) || so_task_run(t, &r, &err);
    so_task_result_free(r);
    so_task_free(t);
    if (rc) fprintf(stderr, "bench_task_call: %s\n", err.msg);
    return rc;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    int reps = 15;
    double min_ms = 30;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--reps")) reps = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--min-ms")) min_ms = atof(argv[i + 1]);
    }
    if (reps < 1 || reps > 1000) reps = 15;
    so_error err = {0};
    so_model *m = so_model_default(&err);
    so_traj *s = NULL;
    if (!m || so_swing_default(m, &s, &err)) {
        fprintf(stderr, "bench_task_call: %s\n", err.msg);
        return 1;
    }
    long iters = 1;
    for (;;) { /* calibrate: one loop lasts at least min_ms */
        double t0 = now();
        for (long k = 0; k < iters; k++)
            if (one_call(m, s)) return 1;
        if ((now() - t0) * 1e3 >= min_ms) break;
        iters *= 2;
    }
    double us[1000];
    for (int r = 0; r < reps; r++) {
        double t0 = now();
        for (long k = 0; k < iters; k++) one_call(m, s);
        us[r] = (now() - t0) / iters * 1e6;
    }
    qsort(us, reps, sizeof *us, cmp);
    printf("inverse task call (C): median %.2f us, min %.2f, max %.2f (%d loops of %ld calls)\n",
           us[reps / 2], us[0], us[reps - 1], reps, iters);
    so_traj_delete(s);
    so_model_free(m);
    return 0;
}
