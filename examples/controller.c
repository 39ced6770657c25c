/* A controller loop: hold the bed height z_m* = 4.75 while grains
   are added or drained, by warm-started inverse solves; print the base velocity V* and the amplitude A0 a
   50 Hz shaker needs for 5 mm grains, with each step's cost.
     cc -std=c99 -O2 -I. examples/controller.c -lm */
#define _POSIX_C_SOURCE 199309L
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <stdio.h>
#include <time.h>

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

int main(void)
{
    const double N_steps[] = {700, 720, 750, 800, 900, 1000, 800, 600, 500, 400};
    const double zm_target = 4.75, freq = 50.0, d = 0.005, g = 9.81;
    vb_params p = vb_params_default(); /* R* 14, e = e_b 0.91, e_w 0.68 */
    double V = 0.0;                    /* no guess at the first step */
    int i, n = (int)(sizeof N_steps / sizeof N_steps[0]);
    printf("  N      V*        A0 [mm]   z_m*        T_m*     shots  time [ms]\n");
    for (i = 0; i < n; ++i) {
        vb_params next;
        vb_result r;
        double t0 = now_ms(), ms;
        int st;
        p.N = N_steps[i];
        st = vb_solve_target(&p, VB_TARGET_ZM, zm_target, V, &next, &r);
        ms = now_ms() - t0;
        if (st != VB_OK) {
            printf("%5.0f  %s: %s\n", p.N, vb_status_name(st), vb_status_string(st));
            continue;
        }
        V = next.V;               /* the next step starts from this answer ... */
        p.guess_eta0 = next.guess_eta0; /* ... and from this solution */
        p.guess_T0 = next.guess_T0;
        printf("%5.0f  %.6f  %.5f  %.8f  %.5f  %5ld  %7.2f\n", p.N, V, 1e3 * vb_amplitude_from_V(V, freq, d, g), r.zm,
               r.Tm, r.work.n_shots, ms);
    }
    return 0;
}
