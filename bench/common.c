/* What the benchmark's parts (main.c, micro.c, energy.c, dop853.c) share: the library's implementation
   (this is its one translation unit), a clock, medians and a repeat-until-enough loop around one solve. */
#define _POSIX_C_SOURCE 199309L
#define VIBROBED_IMPLEMENTATION
#include "bench.h"

#include <math.h>
#include <stdlib.h>
#include <time.h>

volatile double bench_sink;

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

double bench_median(double *v, int n)
{
    if (n < 1) return NAN;
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double bench_time_solve(bench_solve_fn solve, void *ctx, bench_solve *out, double min_total, int min_reps,
                        int max_reps, int *reps)
{
    static double t[BENCH_MAX_REPS];
    double total = 0.0;
    int n = 0;
    if (max_reps > BENCH_MAX_REPS) max_reps = BENCH_MAX_REPS;
    while (n < max_reps && (n < min_reps || total < min_total)) {
        double t0 = bench_now();
        solve(ctx, out);
        t[n] = bench_now() - t0;
        total += t[n];
        ++n;
        if (out->status != VB_OK) break;
        if (n == 1 && t[0] >= 3.0 * min_total) break; /* one slow solve is its own median */
    }
    *reps = n;
    return bench_median(t, n);
}
