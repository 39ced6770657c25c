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

/* a small linear congruential generator in [0, 1) for vb_dem_init */
static double fm_uniform(void *user)
{
    unsigned long *s = (unsigned long *)user;
    *s = (*s * 1103515245UL + 12345UL) & 0x7fffffffUL;
    return (double)*s / 2147483648.0;
}

/* a generator that returns the bad value it is given */
static double fm_bad_uniform(void *user) { return *(const double *)user; }

static double fm_line(void *user, double x, int *fail)
{
    (void)user;
    (void)fail;
    return x - 0.5;
}

static int fm_decay(void *user, double t, const double *y, double *dydt)
{
    (void)user;
    (void)t;
    dydt[0] = -y[0];
    return 0;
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
    /* every public entry point with a checked double refuses NaN and both infinities */
    {
        static vb_profile_node nodes[VB_MAX_STEPS];
        static double xyz[3 * 4], vel[3 * 4];
        static int work[2 * 4];
        vb_profile prof;
        vb_params q;
        vb_result rr;
        vb_ode_problem op;
        vb_ode_options oo;
        vb_ode_report rep;
        vb_root root;
        unsigned long seed = 1;
        int k;
        p = vb_params_default();
        vb_profile_init(&prof, nodes, VB_MAX_STEPS);
        status_is("the profile for the checks", vb_solve(&p, &r, &prof), VB_OK);
        for (k = 0; k < 3; ++k) {
            double bad = k == 0 ? nan_ : (k == 1 ? inf_ : -inf_), z = 0.0, y1[1] = {1.0}, ie = 0.0;
            char what[96];
            const char *name = k == 0 ? "NaN" : (k == 1 ? "inf" : "-inf");
#define FM_CHECK(call, label)                                                                                   \
    do {                                                                                                        \
        snprintf(what, sizeof what, "%s = %s", label, name);                                                     \
        status_is(what, call, VB_ERR_INVALID_ARGUMENT);                                                          \
    } while (0)
            FM_CHECK(vb_dem_init(&prof, &p, bad, 1.0, 4, fm_uniform, &seed, xyz, vel, work), "vb_dem_init d");
            FM_CHECK(vb_dem_init(&prof, &p, 1.0, bad, 4, fm_uniform, &seed, xyz, vel, work), "vb_dem_init g");
            FM_CHECK(vb_dem_init(&prof, &p, 1.0, 1.0, 4, fm_bad_uniform, &bad, xyz, vel, work),
                     "vb_dem_init random number");
            FM_CHECK(vb_profile_sample_height(&prof, bad, &z), "vb_profile_sample_height u");
            FM_CHECK(vb_solve_target(&p, VB_TARGET_ZM, bad, 0.0, &q, &rr), "vb_solve_target target");
            FM_CHECK(vb_solve_target(&p, VB_TARGET_ZM, 4.0, bad, &q, &rr), "vb_solve_target V_guess");
            FM_CHECK(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, bad, 1.0, 0.91, &ie), "vb_energy_input_eval T");
            FM_CHECK(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, 1.0, bad, 0.91, &ie), "vb_energy_input_eval V");
            FM_CHECK(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, 1.0, 1.0, bad, &ie), "vb_energy_input_eval e_b");
            FM_CHECK(vb_brent(fm_line, NULL, 0.0, 1.0, NULL, NULL, bad, 0.0, 50, &root), "vb_brent xtol");
            FM_CHECK(vb_brent(fm_line, NULL, 0.0, 1.0, NULL, NULL, 1e-12, bad, 50, &root), "vb_brent ftol");
            FM_CHECK(vb_brent(fm_line, NULL, bad, 1.0, NULL, NULL, 1e-12, 0.0, 50, &root), "vb_brent a");
            memset(&op, 0, sizeof op);
            op.dim = 1;
            op.rhs = fm_decay;
            memset(&oo, 0, sizeof oo);
            oo.rtol = 1e-8;
            oo.atol[0] = 1e-12;
            oo.rtol = bad;
            FM_CHECK(vb_dopri5(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dopri5 rtol");
            FM_CHECK(vb_dop853(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dop853 rtol");
            oo.rtol = 1e-8;
            oo.h0 = bad;
            FM_CHECK(vb_dopri5(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dopri5 h0");
            FM_CHECK(vb_dop853(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dop853 h0");
            oo.h0 = 0.0;
            oo.hmax = bad;
            FM_CHECK(vb_dopri5(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dopri5 hmax");
            FM_CHECK(vb_dop853(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dop853 hmax");
            oo.hmax = 0.0;
            oo.atol[0] = bad;
            FM_CHECK(vb_dopri5(&op, 0.0, 1.0, y1, &oo, &rep), "vb_dopri5 atol");
            FM_CHECK(vb_dop853(&op, 1.0, bad, y1, &oo, &rep), "vb_dop853 t1");
            q = vb_params_default();
            q.e_b = bad;
            FM_CHECK(vb_solve(&q, &rr, NULL), "vb_solve e_b");
            q = vb_params_default();
            q.e_w = bad;
            FM_CHECK(vb_solve(&q, &rr, NULL), "vb_solve e_w");
            q = vb_params_default();
            q.e_lid = bad;
            FM_CHECK(vb_solve(&q, &rr, NULL), "vb_solve e_lid");
            q = vb_params_default();
            q.guess_eta0 = bad; /* a warm start that is no number: ignored (a cold solve), never a NaN result */
            q.guess_T0 = 4.0;
            status_is("vb_solve with a non-finite warm start", vb_solve(&q, &rr, NULL), VB_OK);
            close_to("... its z_m*, as cold", rr.zm, zm_open[1], 1e-7);
#undef FM_CHECK
        }
        status_is("vb_profile_sample_height at u = 0.5 still works", vb_profile_sample_height(&prof, 0.5, &r.zm), VB_OK);
    }
    printf("fastmath: %s (%s)\n", failures ? "FAILED" : "passed", __VERSION__);
    return failures != 0;
}
