#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#include <string.h>

/* Unit tests of vb_dopri5 (Dormand-Prince 5(4)), its dense output and its terminal events: the tests both
   integrators share (tests/vb_ode_test.h) run with DOPRI5's expectations, then DOPRI5's own. Every
   expected value comes from an exact solution of the test equation. */

#include "vb_ode_test.h"

#define DOPRI5 (&ode_methods[ODE_DOPRI5])

/* ------------------------------------------------------------------------------------------------
   Dense output (its order: test_dense_output_order, shared)
   ------------------------------------------------------------------------------------------------ */
/* The interpolant reproduces the step's end points and is continuous from one step to the next. */
static void test_dense_output_endpoints(void **state)
{
    const ode_case *c = &ode_dopri5_cases[2]; /* oscillator, dim 2 */
    double ex[2];
    int s, i;
    (void)state;
    run_fixed(DOPRI5, c, 0.25, &g_coll);
    for (s = 0; s < g_coll.n; ++s) {
        const vb_dense_step *st = &g_coll.steps[s];
        c->exact(st->t, ex);
        for (i = 0; i < 2; ++i) {
            /* at theta = 0 the formula is exactly c0 = y_n */
            VB_ASSERT_CLOSE(vb_dense_eval(st, i, st->t), st->c[0][i], 0.0, 0.0, "theta = 0 gives c0 = y_n");
            VB_ASSERT_CLOSE(st->c[0][i], ex[i], 0.0, 1e-5, "y_n close to the exact solution (h = 1/4: ~1e-6)");
            if (s + 1 < g_coll.n) {
                const vb_dense_step *nx = &g_coll.steps[s + 1];
                VB_ASSERT_CLOSE(nx->t, st->t + st->h, 0.0, 0.0, "consecutive steps abut");
                /* theta = 1: c0 + c1 = y_n + (y_{n+1} - y_n), exact up to one rounding */
                VB_ASSERT_CLOSE(vb_dense_eval(st, i, st->t + st->h), nx->c[0][i], 0.0, 4e-16,
                                "theta = 1 gives y_{n+1}: the dense output is continuous");
            }
        }
    }
}

/* ------------------------------------------------------------------------------------------------
   Adaptive accuracy
   ------------------------------------------------------------------------------------------------ */
static void test_adaptive_accuracy(void **state)
{
    static const double tols[3] = {1e-6, 1e-9, 1e-12};
    const struct {
        vb_ode_rhs_fn rhs;
        void (*exact)(double, double *);
        double t1;
    } probs[2] = {{rhs_decay, exact_decay, 5.0}, {rhs_ycos, exact_ycos, 10.0}};
    int k, i;
    (void)state;
    for (k = 0; k < 2; ++k) {
        double prev_err = 0.0;
        long prev_steps = 0;
        for (i = 0; i < 3; ++i) {
            vb_ode_problem p = make_problem(1, probs[k].rhs, NULL);
            vb_ode_options o = make_options(tols[i], tols[i]);
            vb_ode_report rep;
            double y[1], ex[1], err;
            probs[k].exact(0.0, y);
            assert_int_equal(vb_dopri5(&p, 0.0, probs[k].t1, y, &o, &rep), VB_OK);
            VB_ASSERT_CLOSE(rep.t, probs[k].t1, 0.0, 0.0, "ends at t1");
            probs[k].exact(probs[k].t1, ex);
            err = fabs(y[0] - ex[0]);
            /* global error within 20x the local tolerance atol + rtol |y| (measured: 0.1x .. 1.2x) */
            VB_ASSERT_CLOSE(y[0], ex[0], 20.0 * tols[i], 20.0 * tols[i], "global error <= 20 x tolerance");
            if (i > 0) {
                /* 1000x tighter tolerance: error at least 50x smaller (DOPRI5 is tolerance proportional) */
                VB_ASSERT_CLOSE(err, 0.0, 0.0, prev_err / 50.0, "error falls with the tolerance");
                VB_ASSERT_CLOSE((double)rep.n_steps, 0.0, 0.0, (double)prev_steps * 10.0,
                                "steps grow at most like tol^(-1/5) ~ 4x per 1000x");
                assert_true(rep.n_steps > prev_steps);
            }
            prev_err = err;
            prev_steps = rep.n_steps;
        }
    }
}

/* ------------------------------------------------------------------------------------------------
   The controller's power
   ------------------------------------------------------------------------------------------------ */
/* The step-size controller's x^a (vb__pow_rough, internal): within 2e-3 of pow over the range it sees
   (err from 1e-300 to 1e100, facold in [1e-4, 1]). Measured worst 9.1e-4; the controller needs two digits
   (its factor is clamped to [0.1, 5] and multiplied by 0.9). */
static void test_pow_rough(void **state)
{
    static const double expo[4] = {0.17, 0.04, 0.2, -0.2};
    double worst = 0.0;
    int i, j;
    (void)state;
    for (j = 0; j < 4; ++j)
        for (i = -3000; i <= 1000; ++i) {
            double x = pow(10.0, i / 10.0), rel = fabs(vb__pow_rough(x, expo[j]) / pow(x, expo[j]) - 1.0);
            if (rel > worst) worst = rel;
        }
    VB_ASSERT_CLOSE(worst, 0.0, 0.0, 2e-3, "rough power within 2e-3 of pow");
    VB_ASSERT_CLOSE(vb__pow_rough(1.0, 0.17), 1.0, 0.0, 1e-12, "1^a = 1 exactly up to rounding");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        ODE_SHARED_TEST(test_order_fixed_step, DOPRI5),
        ODE_SHARED_TEST(test_zero_atol, DOPRI5),
        ODE_SHARED_TEST(test_dense_output_order, DOPRI5),
        cmocka_unit_test(test_dense_output_endpoints),
        cmocka_unit_test(test_adaptive_accuracy),
        ODE_SHARED_TEST(test_event_rising, DOPRI5),
        ODE_SHARED_TEST(test_event_falling, DOPRI5),
        ODE_SHARED_TEST(test_event_zero_at_t0, DOPRI5),
        ODE_SHARED_TEST(test_event_direction_filter, DOPRI5),
        ODE_SHARED_TEST(test_event_earliest_wins, DOPRI5),
        ODE_SHARED_TEST(test_nan_safety, DOPRI5),
        ODE_SHARED_TEST(test_invalid_arguments, DOPRI5),
        ODE_SHARED_TEST(test_max_steps, DOPRI5),
        ODE_SHARED_TEST(test_on_step_stop, DOPRI5),
        ODE_SHARED_TEST(test_counters, DOPRI5),
        cmocka_unit_test(test_pow_rough),
        ODE_SHARED_TEST(test_event_narrow_dip, DOPRI5),
        ODE_SHARED_TEST(test_event_cubic_in_one_step, DOPRI5),
    };
    return cmocka_run_group_tests_name("integrator", tests, NULL, NULL);
}
