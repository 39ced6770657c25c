/* Energy-input micro-benchmark: ns per exact Warr-Huntley evaluation, per WH table lookup, per
   sine table lookup (and Richman for scale), the tables' build times and size, and one exact sine
   evaluation. Inputs cycle through 4096 log-spaced (T*, V*) pairs over the solver's range (V* in [0.05, 20],
   T0* in [1e-9, 1] T_crit), so nothing is loop-invariant; results fold into a volatile sink. Each figure is
   the median of 15 batches of ~20 ms.
   Part of `make bench` (bench_energy, called from main.c), with full solves by each input. */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"
#include "vibrobed.h"
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <math.h>

#define NPT 4096
#define NBATCH 15

static volatile double sink;
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double Ts[NPT], Vs[NPT];
static vb_ie_table wh, sine;

enum { K_WH, K_WH_TABLE, K_SINE_TABLE, K_RICHMAN };

static double run(int kind, long reps)
{
    double s = 0.0;
    long r;
    int i;
    for (r = 0; r < reps; ++r)
        for (i = 0; i < NPT; ++i) {
            switch (kind) {
            case K_WH: s += vb_ie_warr_huntley(Ts[i], Vs[i], 0.91); break;
            case K_WH_TABLE: s += vb_ie_table_eval(&wh, Ts[i], Vs[i]); break;
            case K_SINE_TABLE: s += vb_ie_table_eval(&sine, Ts[i], Vs[i]); break;
            default: s += vb_ie_richman(Ts[i], Vs[i], 0.91); break;
            }
        }
    return s;
}

static double ns_per(int kind)
{
    double b[NBATCH], t0, dt;
    long reps = 1;
    int k;
    for (;;) { /* calibrate a batch to ~20 ms */
        t0 = now();
        sink += run(kind, reps);
        dt = now() - t0;
        if (dt > 0.02) break;
        reps *= 2;
    }
    for (k = 0; k < NBATCH; ++k) {
        t0 = now();
        sink += run(kind, reps);
        b[k] = (now() - t0) / ((double)reps * NPT) * 1e9;
    }
    qsort(b, NBATCH, sizeof b[0], cmp);
    return b[NBATCH / 2];
}

void bench_energy(void)
{
    double t0, t_wh, t_sine, t_exact, x;
    int i;
    unsigned s = 12345u;
    t0 = now();
    for (i = 0; i < 101; ++i) vb_ie_table_init(&wh, VB_IE_WARR_HUNTLEY, 0.91);
    t_wh = (now() - t0) / 101.0;
    t0 = now();
    vb_ie_table_init(&sine, VB_IE_SINE, 0.91);
    t_sine = now() - t0;
    for (i = 0; i < NPT; ++i) { /* log-uniform, scrambled order (an LCG) so lookups hit pieces at random */
        double u1, u2;
        s = s * 1664525u + 1013904223u;
        u1 = (double)(s >> 8) / 16777216.0;
        s = s * 1664525u + 1013904223u;
        u2 = (double)(s >> 8) / 16777216.0;
        Vs[i] = 0.05 * pow(400.0, u1);
        Ts[i] = wh.theta_crit * Vs[i] * Vs[i] * pow(1e-9, u2);
    }
    t0 = now();
    x = vb_ie_sine(2.0, 1.142, 0.91);
    t_exact = now() - t0;
    sink += x;
    printf("energy input, e_b = 0.91, %d (T0*, V*) points over the solver's range, median of %d batches\n", NPT, NBATCH);
    printf("  exact Warr-Huntley (vb_ie_warr_huntley)    %7.1f ns/eval\n", ns_per(K_WH));
    printf("  WH table lookup (vb_ie_table_eval)         %7.1f ns/eval\n", ns_per(K_WH_TABLE));
    printf("  sine table lookup (vb_ie_table_eval)       %7.1f ns/eval\n", ns_per(K_SINE_TABLE));
    printf("  Richman closed form (for scale)            %7.1f ns/eval\n", ns_per(K_RICHMAN));
    printf("  exact sine (vb_ie_sine, one call)          %7.3f s\n", t_exact);
    printf("  build: WH table %.3f ms, sine table %.2f s; size %u bytes each (%d pieces x %d coefficients)\n",
           t_wh * 1e3, t_sine, (unsigned)sizeof(vb_ie_table), VB_IE_TABLE_PIECES, VB_IE_TABLE_NCOEF);
    printf("  measured max_err at build: WH %.2e, sine %.2e\n", wh.max_err, sine.max_err);
    {
        /* a full default solve (Table 1's middle bed) with each input: median of 31 solves */
        static const char *const name[3] = {"exact Warr-Huntley", "WH table", "sine table"};
        int k, j;
        for (k = 0; k < 3; ++k) {
            double t[31];
            vb_params p = vb_params_default();
            vb_result r;
            if (k == 1) { p.input = VB_INPUT_WH_TABLE; p.ie_table = &wh; }
            if (k == 2) { p.input = VB_INPUT_SINE; p.ie_table = &sine; }
            for (j = 0; j < 31; ++j) {
                double t1 = now();
                vb_solve(&p, &r, NULL);
                t[j] = now() - t1;
            }
            printf("  full solve (N 700, V* 1.142, rtol 1e-8) with %-18s %7.1f us  z_m* %.10f  T_m* %.10f\n", name[k],
                   bench_median(t, 31) * 1e6, r.zm, r.Tm);
        }
    }
}
