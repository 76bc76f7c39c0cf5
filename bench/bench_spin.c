/* bench_spin: what the machine gives two spinning threads.  The same
 * arithmetic loop (no memory traffic) runs on one thread, then on two
 * threads at once (each the same loop); reported: the parallel speed-up
 * 2 T1 / T2 (2.0 on two idle cores), median of --reps repetitions.  Quoted
 * next to a parallel benchmark (sweep --jobs 2) measured in the same run.
 *
 * usage: bench_spin [--reps N] [--min-ms T] */
#include <pthread.h>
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

static long iters = 20000000;

static void *spin(void *arg)
{
    volatile double *out = arg;
    double x = 1.0;
    for (long i = 0; i < iters; i++) x = x * 1.0000001 + 1e-9;
    *out = x;
    return NULL;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    int reps = 7;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--reps") && a + 1 < argc) reps = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--min-ms") && a + 1 < argc) a++;
    }
    if (reps < 1 || reps > 101) reps = 7;
    double sp[101], t1s[101];
    for (int r = 0; r < reps; r++) {
        double o1, o2;
        double w0 = now();
        spin(&o1);
        double t1 = now() - w0;
        pthread_t a, b;
        w0 = now();
        pthread_create(&a, NULL, spin, &o1);
        pthread_create(&b, NULL, spin, &o2);
        pthread_join(a, NULL);
        pthread_join(b, NULL);
        double t2 = now() - w0;
        sp[r] = 2 * t1 / t2;
        t1s[r] = t1;
    }
    qsort(sp, (size_t)reps, sizeof *sp, cmp);
    qsort(t1s, (size_t)reps, sizeof *t1s, cmp);
    printf("two spinning threads: speed-up 2 T1 / T2 median %.2f (min %.2f, max %.2f; T1 median %.0f ms; %d reps)\n",
           sp[reps / 2], sp[0], sp[reps - 1], t1s[reps / 2] * 1e3, reps);
    return 0;
}
