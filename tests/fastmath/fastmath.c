/* Built with -ffast-math (gcc and clang; `make test` runs both): the library must still solve Table 1 and
   refuse NaN and infinite inputs. Under -ffast-math the compiler may assume every double is finite, so this
   file never tests finiteness itself: it compares numbers with tolerances and reads statuses. The reference
   values are the library's at IEEE semantics (tests/test_solver.c, test_top.c); -ffast-math reassociates
   sums, so they agree to a few rounding errors amplified by the shooting: 1e-7 relative is the tolerance
   (the solves' own error estimates are 1e-7 to 3e-3: the z_top = 50 rows include the truncation). */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include <stdio.h>
#include <stdint.h>
#include <string.h>

static int failures;

static void close_to(const char *what, double got, double want, double rtol)
{
    double d = got - want;
    if (d < 0.0) d = -d;
    if (!(d <= rtol * (want < 0.0 ? -want : want))) {
        printf("fastmath: %s = %.15g, expected %.15g (rtol %g)\n", what, got, want, rtol);
        ++failures;
    }
}

static void status_is(const char *what, int got, int want)
{
    if (got != want) {
        printf("fastmath: %s: status %s, expected %s\n", what, vb_status_name(got), vb_status_name(want));
        ++failures;
    }
}

int main(void)
{
    static const double V[3] = {0.740, 1.142, 1.544};
    /* the paper's truncation at z_top = 50 (an elastic lid, lid = 1 and e_lid = 1: the bare model) and the open cell, IEEE builds */
    static const double zm50[3] = {2.7007860678898, 4.75391438464095, 7.45047158187072};
    static const double Tm50[3] = {1.7188635014407, 3.69382627386251, 6.40789817618565};
    static const double zm_open[3] = {2.70080039960762, 4.7573623915878, 7.52593816255085};
    double nan_, inf_;
    uint64_t nan_bits = 0x7ff8000000000000ULL, inf_bits = 0x7ff0000000000000ULL;
    vb_params p;
    vb_result r;
    int i;
    memcpy(&nan_, &nan_bits, sizeof nan_); /* from bits: arithmetic could be folded to anything here */
    memcpy(&inf_, &inf_bits, sizeof inf_);
    for (i = 0; i < 3; ++i) {
        p = vb_params_default();
        p.V = V[i];
        p.z_top = VB_ZTOP_PAPER;
        p.lid = 1;
        p.e_lid = 1.0; /* elastic: J = 0 there */
        status_is("Table 1", vb_solve(&p, &r, NULL), VB_OK);
        close_to("Table 1 z_m* (z_top = 50)", r.zm, zm50[i], 1e-7);
        close_to("Table 1 T_m* (z_top = 50)", r.Tm, Tm50[i], 1e-7);
        p = vb_params_default();
        p.V = V[i];
        status_is("open cell", vb_solve(&p, &r, NULL), VB_OK);
        close_to("open-cell z_m*", r.zm, zm_open[i], 1e-7);
    }
    p = vb_params_default();
    p.N = 1532.0;
    status_is("beyond the capacity", vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    close_to("the capacity", r.N_max, 1531.13165105, 1e-6);
    {
        double *fields[6];
        const char *names[6] = {"N", "R*", "V*", "e", "z_top", "rtol"};
        int k, j;
        for (k = 0; k < 6; ++k)
            for (j = 0; j < 3; ++j) {
                double bad = j == 0 ? nan_ : (j == 1 ? inf_ : -inf_);
                char what[64];
                p = vb_params_default();
                fields[0] = &p.N; fields[1] = &p.R; fields[2] = &p.V; fields[3] = &p.e; fields[4] = &p.z_top; fields[5] = &p.rtol;
                *fields[k] = bad;
                snprintf(what, sizeof what, "%s = %s", names[k], j == 0 ? "NaN" : (j == 1 ? "inf" : "-inf"));
                status_is(what, vb_solve(&p, &r, NULL), VB_ERR_INVALID_ARGUMENT);
            }
    }
    printf("fastmath: %s (%s)\n", failures ? "FAILED" : "passed", __VERSION__);
    return failures != 0;
}
