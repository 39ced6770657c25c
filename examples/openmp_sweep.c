/* An OpenMP parameter sweep over V*: one vb_result and one profile buffer per thread (the library has no
   global state, so that is all a thread needs). The sweep runs serially and then in parallel and checks that
   the results agree exactly (each solve is deterministic and independent of the others).
     cc -std=c99 -fopenmp -O2 -I. examples/openmp_sweep.c -lm      (or: make examples)
   Without -fopenmp the pragmas are ignored and the program still runs (serially, twice). */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define N_POINTS 24
#define PROBE_Z 5.0 /* also read each profile at z* = 5, so the profile buffers are exercised too */

typedef struct point {
    double V;
    int status;
    double zm, Tm, eta0, T0, eta_probe;
} point;

/* One solve with a caller-given workspace (result + profile buffer). */
static void solve_point(point *pt, vb_profile *prof)
{
    vb_params p = vb_params_default();
    vb_result r;
    p.V = pt->V;
    pt->status = vb_solve(&p, &r, prof);
    pt->zm = r.zm;
    pt->Tm = r.Tm;
    pt->eta0 = r.eta0;
    pt->T0 = r.T0;
    pt->eta_probe = 0.0;
    if (pt->status == VB_OK && vb_profile_eval(prof, PROBE_Z, &pt->eta_probe, NULL) != VB_OK) pt->eta_probe = -1.0;
}

static int same(const point *a, const point *b)
{
    return a->status == b->status && a->zm == b->zm && a->Tm == b->Tm && a->eta0 == b->eta0 && a->T0 == b->T0 &&
           a->eta_probe == b->eta_probe;
}

int main(void)
{
    static point serial[N_POINTS], parallel[N_POINTS];
    vb_profile_node *buf;
    vb_profile prof;
    int i, n_threads = 1, mismatches = 0, failed = 0;

    for (i = 0; i < N_POINTS; ++i) serial[i].V = parallel[i].V = 0.6 + 0.06 * i; /* V* from 0.6 to 1.98 */

    /* serial reference: one workspace */
    buf = (vb_profile_node *)malloc(sizeof *buf * VB_MAX_STEPS);
    if (!buf) return 1;
    vb_profile_init(&prof, buf, VB_MAX_STEPS);
    for (i = 0; i < N_POINTS; ++i) solve_point(&serial[i], &prof);
    free(buf);

    /* parallel: each thread allocates its own profile buffer once and reuses it for its points */
#pragma omp parallel private(i)
    {
        vb_profile_node *tbuf = (vb_profile_node *)malloc(sizeof *tbuf * VB_MAX_STEPS);
        vb_profile tprof;
#ifdef _OPENMP
#pragma omp single
        n_threads = omp_get_num_threads();
#endif
        if (tbuf) {
            vb_profile_init(&tprof, tbuf, VB_MAX_STEPS);
#pragma omp for schedule(dynamic, 1)
            for (i = 0; i < N_POINTS; ++i) solve_point(&parallel[i], &tprof);
            free(tbuf);
        } else {
#pragma omp critical
            failed = 1;
        }
    }
    if (failed) {
        printf("openmp_sweep: out of memory\n");
        return 1;
    }

    printf("    V*   status      z_m*      T_m*     eta0      T0*   eta(z*=5)\n");
    for (i = 0; i < N_POINTS; ++i) {
        const point *q = &parallel[i];
        if (q->status == VB_OK)
            printf("%6.3f   %-8s %8.4f  %8.4f  %7.5f  %7.4f  %.6f\n", q->V, vb_status_name(q->status), q->zm, q->Tm,
                   q->eta0, q->T0, q->eta_probe);
        else
            printf("%6.3f   %s\n", q->V, vb_status_name(q->status));
        if (!same(q, &serial[i])) {
            printf("  MISMATCH at V* = %.3f: serial z_m* %.17g, parallel %.17g\n", q->V, serial[i].zm, q->zm);
            ++mismatches;
        }
        if (q->status != VB_OK) ++failed;
    }
    printf("openmp_sweep: %d points on %d thread(s); parallel == serial (bitwise) for %d of %d\n", N_POINTS, n_threads,
           N_POINTS - mismatches, N_POINTS);
    return (mismatches || failed) ? 1 : 0;
}
