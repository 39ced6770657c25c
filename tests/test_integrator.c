#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#include <string.h>

/* Unit tests of vb_dopri5 (Dormand-Prince 5(4)), its dense output and its terminal events.
   Every expected value comes from an exact solution of the test equation. */

#include "vb_ode_test.h"

static const ode_case cases[] = {
    {"y' = -y", rhs_decay, exact_decay, 1, 2.0},
    {"y' = cos t", rhs_cos, exact_cos, 1, 2.0},
    {"harmonic oscillator", rhs_osc, exact_osc, 2, 4.0},
};
#define N_CASES ((int)(sizeof cases / sizeof cases[0]))

/* Collects the dense-output steps handed to on_step. */
#define MAX_COLLECT 1024
typedef struct collector {
    vb_dense_step steps[MAX_COLLECT];
    int n, overflow;
} collector;
static collector g_coll;

static int collect_step(void *user, const vb_dense_step *step, int dim)
{
    collector *c = (collector *)user;
    (void)dim;
    if (c->n < MAX_COLLECT)
        c->steps[c->n++] = *step;
    else
        c->overflow = 1;
    return 0;
}

/* Runs a case with fixed step h from y(0); checks that the run really used fixed steps. Returns the
   global error at t1 (max norm). */
static double run_fixed(const ode_case *c, double h, collector *coll)
{
    vb_ode_problem p = make_problem(c->dim, c->rhs, coll);
    vb_ode_options o = fixed_options(h);
    vb_ode_report rep;
    double y[VB_ODE_MAX_DIM], ex[VB_ODE_MAX_DIM];
    int st;
    if (coll) {
        coll->n = 0;
        coll->overflow = 0;
        p.on_step = collect_step;
    }
    c->exact(0.0, y);
    st = vb_dopri5(&p, 0.0, c->t1, y, &o, &rep);
    assert_int_equal(st, VB_OK);
    assert_int_equal(rep.status, VB_OK);
    assert_int_equal(rep.n_rejected, 0);
    /* h is a power of two dividing t1, so t advances exactly: the step count is exactly t1/h */
    VB_ASSERT_CLOSE((double)rep.n_steps, c->t1 / h, 0.0, 0.0, "fixed step: t1/h steps, each of size h");
    VB_ASSERT_CLOSE(rep.t, c->t1, 0.0, 0.0, "integration must end exactly at t1");
    if (coll) {
        assert_int_equal(coll->overflow, 0);
        VB_ASSERT_CLOSE((double)coll->n, (double)rep.n_steps, 0.0, 0.0, "on_step called once per accepted step");
    }
    c->exact(c->t1, ex);
    return max_abs_err(c->dim, y, ex);
}

/* ------------------------------------------------------------------------------------------------
   Order of convergence
   ------------------------------------------------------------------------------------------------ */
static void test_order_fixed_step(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < N_CASES; ++k) {
        const double h = 0.125;
        double e1 = run_fixed(&cases[k], h, NULL);
        double e2 = run_fixed(&cases[k], h / 2, NULL);
        double e4 = run_fixed(&cases[k], h / 4, NULL);
        double p1 = log2(e1 / e2), p2 = log2(e2 / e4);
        /* errors here are 1e-13 .. 1e-8, well above round-off, so the asymptotic order 5 shows */
        VB_ASSERT_CLOSE(p1, 5.1, 0.0, 0.4, "DOPRI5 is 5th order: log2(err(h)/err(h/2)) in [4.7, 5.5]");
        VB_ASSERT_CLOSE(p2, 5.1, 0.0, 0.4, "DOPRI5 is 5th order: log2(err(h/2)/err(h/4)) in [4.7, 5.5]");
        /* absolute sanity: h = 1/8 on these smooth problems is already accurate to < 1e-6 */
        VB_ASSERT_CLOSE(e1, 0.0, 0.0, 1e-6, "global error at h = 1/8 on a smooth problem");
    }
}

/* ------------------------------------------------------------------------------------------------
   Dense output
   ------------------------------------------------------------------------------------------------ */
static double dense_error(const ode_case *c, double h)
{
    static const double thetas[3] = {0.3, 0.5, 0.77};
    double emax = 0.0, ex[VB_ODE_MAX_DIM];
    int s, j, i;
    run_fixed(c, h, &g_coll);
    for (s = 0; s < g_coll.n; ++s) {
        const vb_dense_step *st = &g_coll.steps[s];
        VB_ASSERT_CLOSE(st->h, h, 0.0, 0.0, "fixed-step run: every dense step has size h");
        for (j = 0; j < 3; ++j) {
            double t = st->t + thetas[j] * st->h;
            c->exact(t, ex);
            for (i = 0; i < c->dim; ++i) {
                double e = fabs(vb_dense_eval(st, i, t) - ex[i]);
                if (e > emax) emax = e;
            }
        }
    }
    return emax;
}

static void test_dense_output_order(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < N_CASES; ++k) {
        const double h = 0.125;
        double e1 = dense_error(&cases[k], h);
        double e2 = dense_error(&cases[k], h / 2);
        double e4 = dense_error(&cases[k], h / 4);
        /* Shampine's continuous extension is 4th order (local error O(h^5)); band [4, 5.5] */
        VB_ASSERT_CLOSE(log2(e1 / e2), 4.75, 0.0, 0.75, "dense output order in [4, 5.5] (h -> h/2)");
        VB_ASSERT_CLOSE(log2(e2 / e4), 4.75, 0.0, 0.75, "dense output order in [4, 5.5] (h/2 -> h/4)");
        VB_ASSERT_CLOSE(e1, 0.0, 0.0, 1e-5, "dense output error at h = 1/8 on a smooth problem");
    }
}

/* The interpolant reproduces the step's end points and is continuous from one step to the next. */
static void test_dense_output_endpoints(void **state)
{
    const ode_case *c = &cases[2]; /* oscillator, dim 2 */
    double ex[2];
    int s, i;
    (void)state;
    run_fixed(c, 0.25, &g_coll);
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
   Events
   ------------------------------------------------------------------------------------------------ */
static void ev_y_minus_07(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)t;
    g[0] = y[0] - 0.7;
}

static void ev_cos_t(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)y;
    g[0] = cos(t);
}

static void ev_y(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)t;
    g[0] = y[0];
}

static void ev_minus_y(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)t;
    g[0] = -y[0];
}

/* levels held in user data: g[i] = y - level[i] */
typedef struct levels {
    double level[VB_ODE_MAX_EVENTS];
} levels;
static void ev_levels(void *u, double t, const double *y, double *g)
{
    const levels *L = (const levels *)u;
    int i;
    (void)t;
    for (i = 0; i < VB_ODE_MAX_EVENTS; ++i) g[i] = y[0] - L->level[i];
}

static void test_event_rising(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_one, NULL);
    vb_ode_options o = make_options(1e-10, 1e-10);
    vb_ode_report rep;
    double y[1] = {0.0};
    (void)state;
    p.n_events = 1;
    p.events = ev_y_minus_07;
    p.event_dir[0] = +1;
    assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    /* y = t is integrated exactly; Brent's tolerance is 1e-2 rtol h ~ 1e-12 */
    VB_ASSERT_CLOSE(rep.t, 0.7, 0.0, 1e-10, "event y = 0.7 on y = t");
    VB_ASSERT_CLOSE(y[0], 0.7, 0.0, 1e-10, "state at the event is y(0.7)");
}

static void test_event_falling(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_msin, NULL);
    vb_ode_options o = make_options(1e-10, 1e-10);
    vb_ode_report rep;
    double y[1] = {1.0};
    (void)state;
    /* g = cos t (time only): accuracy is Brent's tolerance 1e-2 rtol h */
    p.n_events = 1;
    p.events = ev_cos_t;
    p.event_dir[0] = -1;
    assert_int_equal(vb_dopri5(&p, 0.0, 3.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, PI / 2, 0.0, 1e-10, "falling zero of cos t at pi/2");
    VB_ASSERT_CLOSE(y[0], 0.0, 0.0, 1e-8, "y = cos t at pi/2 (dense output error ~ a few rtol)");

    /* g = y with y = cos t: the location also carries the dense-output error (measured 3.8e-10) */
    y[0] = 1.0;
    p.events = ev_y;
    assert_int_equal(vb_dopri5(&p, 0.0, 3.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, PI / 2, 0.0, 1e-8, "falling zero of y = cos t; 100 x rtol for dense-output error");
    VB_ASSERT_CLOSE(y[0], 0.0, 0.0, 1e-12, "g = y is zeroed by Brent on the dense output");
}

static void test_event_zero_at_t0(void **state)
{
    static const int dirs[3] = {-1, 0, +1};
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        /* y = t: g = y is exactly 0 at t0 and positive afterwards: never fires, for any direction */
        vb_ode_problem p = make_problem(1, rhs_one, NULL);
        vb_ode_options o = make_options(1e-10, 1e-10);
        vb_ode_report rep;
        double y[1] = {0.0};
        p.n_events = 1;
        p.events = ev_y;
        p.event_dir[0] = dirs[k];
        assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.event, -1);
        VB_ASSERT_CLOSE(rep.t, 2.0, 0.0, 0.0, "no event: integration reaches t1 exactly");
        VB_ASSERT_CLOSE(y[0], 2.0, 0.0, 1e-12, "y = t integrated exactly");
    }
    {
        /* y = sin t, g = -y: zero at t0 (ignored), negative on (0, pi), crosses upward at pi */
        vb_ode_problem p = make_problem(1, rhs_cos, NULL);
        vb_ode_options o = make_options(1e-10, 1e-10);
        vb_ode_report rep;
        double y[1] = {0.0};
        p.n_events = 1;
        p.events = ev_minus_y;
        p.event_dir[0] = +1;
        assert_int_equal(vb_dopri5(&p, 0.0, 5.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.event, 0);
        VB_ASSERT_CLOSE(rep.t, PI, 0.0, 1e-8, "later upward crossing of -sin t at pi still fires");
    }
}

static void test_event_direction_filter(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_one, NULL);
    vb_ode_options o = make_options(1e-10, 1e-10);
    vb_ode_report rep;
    double y[1] = {0.0};
    (void)state;
    p.n_events = 1;
    p.events = ev_y_minus_07;
    p.event_dir[0] = -1; /* y - 0.7 only rises: filtered out */
    assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, -1);
    VB_ASSERT_CLOSE(rep.t, 2.0, 0.0, 0.0, "upward crossing ignored by a dir = -1 event: reaches t1");
    VB_ASSERT_CLOSE(y[0], 2.0, 0.0, 1e-12, "y(2) = 2");

    y[0] = 0.0;
    p.event_dir[0] = 0; /* either direction: fires */
    assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, 0.7, 0.0, 1e-10, "dir = 0 fires on the upward crossing");
}

static void test_event_earliest_wins(void **state)
{
    levels L;
    vb_ode_problem p = make_problem(1, rhs_one, &L);
    vb_ode_options o = make_options(1e-10, 1e-10);
    vb_ode_report rep;
    double y[1];
    int k;
    (void)state;
    p.n_events = 2;
    p.events = ev_levels;
    p.event_dir[0] = p.event_dir[1] = +1;
    for (k = 0; k < 2; ++k) {
        /* one single step of size 2 (y = t is exact): both crossings 0.4 and 0.6 fall in the same
           probe interval [0, 2/3], so the location must compare them; the earlier is event 1 - k */
        L.level[k] = 0.6;
        L.level[1 - k] = 0.4;
        L.level[2] = L.level[3] = 100.0;
        o.h0 = 2.0;
        y[0] = 0.0;
        assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
        VB_ASSERT_CLOSE((double)rep.n_steps, 1.0, 0.0, 0.0, "one step covers both crossings");
        assert_int_equal(rep.event, 1 - k);
        VB_ASSERT_CLOSE(rep.t, 0.4, 0.0, 1e-10, "the earlier crossing y = 0.4 wins");

        /* automatic steps: the crossings may fall in different steps; still the earlier one wins */
        o.h0 = 0.0;
        y[0] = 0.0;
        L.level[k] = 1.2;
        L.level[1 - k] = 0.5;
        assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.event, 1 - k);
        VB_ASSERT_CLOSE(rep.t, 0.5, 0.0, 1e-10, "the earlier crossing y = 0.5 wins");
    }

    /* three events, only the last one can fire: index 2 reported */
    p.n_events = 3;
    L.level[0] = -5.0; /* y - (-5) > 0 always: no zero */
    L.level[1] = 0.3;  /* rises through zero but dir = -1: filtered */
    L.level[2] = 0.9;  /* rises through zero, dir = +1: fires */
    p.event_dir[0] = 0;
    p.event_dir[1] = -1;
    p.event_dir[2] = +1;
    y[0] = 0.0;
    assert_int_equal(vb_dopri5(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 2);
    VB_ASSERT_CLOSE(rep.t, 0.9, 0.0, 1e-10, "event 2 at y = 0.9");
    VB_ASSERT_CLOSE(y[0], 0.9, 0.0, 1e-10, "state at event 2");
}

/* ------------------------------------------------------------------------------------------------
   Failures: NaN safety, invalid arguments, step limits, callback status
   ------------------------------------------------------------------------------------------------ */
static int rhs_reject_beyond_half(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)t;
    d[0] = 1.0;
    return y[0] > 0.5; /* y = t leaves its domain at 0.5 */
}

static int rhs_nan_after_half(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)y;
    d[0] = t > 0.5 ? NAN : 1.0;
    return 0;
}

static int rhs_square(void *u, double t, const double *y, double *d) /* y = 1/(1 - t): blows up at 1 */
{
    (void)u;
    (void)t;
    d[0] = y[0] * y[0];
    return 0;
}

static int rhs_fail_after_t0(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)y;
    d[0] = 1.0;
    return t > 0.0;
}

static int rhs_nan_always(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)t;
    (void)y;
    d[0] = NAN;
    return 0;
}

/* t_tol: how close rep.t must come to t_fail; strict: rep.t may not pass t_fail (hard domain limit) */
static void check_failure_near(vb_ode_rhs_fn rhs, double y0, double t_fail, double t_tol, int strict,
                               const char *why)
{
    vb_ode_problem p = make_problem(1, rhs, NULL);
    vb_ode_options o = make_options(1e-8, 1e-8);
    vb_ode_report rep;
    double y[1];
    int st;
    y[0] = y0;
    st = vb_dopri5(&p, 0.0, 3.0, y, &o, &rep);
    if (st != VB_ERR_STEP_TOO_SMALL && st != VB_ERR_NONFINITE) fail_msg("%s: status %d", why, st);
    assert_int_equal(rep.status, st);
    /* the step shrinks to round-off against the failure point before giving up */
    VB_ASSERT_CLOSE(rep.t, t_fail, 0.0, t_tol, why);
    if (strict) assert_true(rep.t <= t_fail);
    VB_ASSERT_FINITE(y[0]);
    /* no hang: far fewer attempts than the default cap VB_MAX_STEPS */
    VB_ASSERT_CLOSE((double)(rep.n_steps + rep.n_rejected), 0.0, 0.0, 2000.0, "gives up within 2000 attempts");
}

static void test_nan_safety(void **state)
{
    (void)state;
    /* hard limits: the step shrinks to round-off at the limit (measured 0.5 - 2.2e-16) */
    check_failure_near(rhs_reject_beyond_half, 0.0, 0.5, 1e-9, 1, "RHS rejecting y > 0.5 (y = t): stops at 0.5");
    check_failure_near(rhs_nan_after_half, 0.0, 0.5, 1e-9, 1, "RHS NaN for t > 0.5: stops at t = 0.5");
    /* blow-up: the numerical singularity is shifted by the global error (rtol 1e-8; measured 1.1e-9) */
    check_failure_near(rhs_square, 1.0, 1.0, 1e-6, 0, "y' = y^2, y(0) = 1 blows up at t = 1");
    {
        /* fails at every t > t0: no step is ever accepted */
        vb_ode_problem p = make_problem(1, rhs_fail_after_t0, NULL);
        vb_ode_options o = make_options(1e-8, 1e-8);
        vb_ode_report rep;
        double y[1] = {0.25};
        int st = vb_dopri5(&p, 0.0, 1.0, y, &o, &rep);
        assert_int_equal(st, VB_ERR_STEP_TOO_SMALL);
        VB_ASSERT_CLOSE(rep.t, 0.0, 0.0, 0.0, "no accepted step: stops at t0");
        VB_ASSERT_CLOSE((double)rep.n_steps, 0.0, 0.0, 0.0, "no accepted step");
        VB_ASSERT_CLOSE(y[0], 0.25, 0.0, 0.0, "y untouched");
    }
    {
        /* non-finite derivative at t0, or non-finite y0: VB_ERR_NONFINITE at once */
        vb_ode_problem p = make_problem(1, rhs_nan_always, NULL);
        vb_ode_options o = make_options(1e-8, 1e-8);
        vb_ode_report rep;
        double y[1] = {1.0};
        assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_NONFINITE);
        VB_ASSERT_CLOSE(rep.t, 0.0, 0.0, 0.0, "fails at t0");
        p.rhs = rhs_decay;
        y[0] = NAN;
        assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_NONFINITE);
        y[0] = INFINITY;
        assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_NONFINITE);
        VB_ASSERT_CLOSE((double)rep.n_rhs, 0.0, 0.0, 0.0, "non-finite y0 is caught before any RHS call");
    }
}

static void expect_invalid(const vb_ode_problem *p, double t0, double t1, double *y, const vb_ode_options *o,
                           const char *why)
{
    vb_ode_report rep;
    int st = vb_dopri5(p, t0, t1, y, o, &rep);
    if (st != VB_ERR_INVALID_ARGUMENT || rep.status != VB_ERR_INVALID_ARGUMENT)
        fail_msg("%s: status %d / %d", why, st, rep.status);
    VB_ASSERT_CLOSE((double)rep.n_rhs, 0.0, 0.0, 0.0, why);
    assert_int_equal(rep.event, -1);
    /* a NULL report is allowed */
    assert_int_equal(vb_dopri5(p, t0, t1, y, o, NULL), VB_ERR_INVALID_ARGUMENT);
}

static void test_invalid_arguments(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_decay, NULL);
    vb_ode_options o = make_options(1e-8, 1e-8);
    double y[VB_ODE_MAX_DIM + 1] = {1.0};
    (void)state;
    p.dim = 0;
    expect_invalid(&p, 0.0, 1.0, y, &o, "dim 0");
    p.dim = VB_ODE_MAX_DIM + 1;
    expect_invalid(&p, 0.0, 1.0, y, &o, "dim > VB_ODE_MAX_DIM");
    p.dim = 1;
    expect_invalid(&p, 1.0, 1.0, y, &o, "t1 == t0");
    expect_invalid(&p, 1.0, 0.0, y, &o, "t1 < t0");
    expect_invalid(&p, NAN, 1.0, y, &o, "t0 NaN");
    expect_invalid(&p, 0.0, INFINITY, y, &o, "t1 infinite");
    expect_invalid(NULL, 0.0, 1.0, y, &o, "NULL problem");
    expect_invalid(&p, 0.0, 1.0, NULL, &o, "NULL y");
    expect_invalid(&p, 0.0, 1.0, y, NULL, "NULL options");
    p.rhs = NULL;
    expect_invalid(&p, 0.0, 1.0, y, &o, "NULL rhs");
    p.rhs = rhs_decay;
    o.rtol = 0.0;
    expect_invalid(&p, 0.0, 1.0, y, &o, "rtol 0");
    o.rtol = -1e-6;
    expect_invalid(&p, 0.0, 1.0, y, &o, "rtol < 0");
    o.rtol = NAN;
    expect_invalid(&p, 0.0, 1.0, y, &o, "rtol NaN");
    o.rtol = 1e-8;
    p.n_events = VB_ODE_MAX_EVENTS + 1;
    p.events = ev_y;
    expect_invalid(&p, 0.0, 1.0, y, &o, "too many events");
    p.n_events = -1;
    expect_invalid(&p, 0.0, 1.0, y, &o, "negative event count");
    p.n_events = 1;
    p.events = NULL;
    expect_invalid(&p, 0.0, 1.0, y, &o, "events without an event function");
    VB_ASSERT_CLOSE(y[0], 1.0, 0.0, 0.0, "y untouched by rejected calls");
}

static void test_max_steps(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_decay, NULL);
    vb_ode_options o = fixed_options(0.125);
    vb_ode_report rep;
    double y[1] = {1.0};
    (void)state;
    o.max_steps = 3;
    assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_TOO_MANY_STEPS);
    assert_int_equal(rep.status, VB_ERR_TOO_MANY_STEPS);
    VB_ASSERT_CLOSE((double)rep.n_steps, 3.0, 0.0, 0.0, "3 steps allowed");
    VB_ASSERT_CLOSE(rep.t, 0.375, 0.0, 0.0, "stops after 3 steps of 1/8");
    VB_ASSERT_CLOSE(y[0], exp(-0.375), 0.0, 1e-8, "y holds the last accepted state y(0.375)");

    /* adaptive: the cap counts attempts (accepted + rejected) */
    p.rhs = rhs_ycos;
    o = make_options(1e-12, 1e-12);
    o.max_steps = 10;
    y[0] = 1.0;
    assert_int_equal(vb_dopri5(&p, 0.0, 10.0, y, &o, &rep), VB_ERR_TOO_MANY_STEPS);
    VB_ASSERT_CLOSE((double)(rep.n_steps + rep.n_rejected), 10.0, 0.0, 0.0, "10 attempts allowed");
    VB_ASSERT_CLOSE(y[0], exp(sin(rep.t)), 0.0, 1e-10, "state is the solution at rep.t");
}

typedef struct stopper {
    int calls, stop_at, status;
} stopper;
static int stop_callback(void *user, const vb_dense_step *step, int dim)
{
    stopper *s = (stopper *)user;
    (void)step;
    (void)dim;
    return ++s->calls == s->stop_at ? s->status : 0;
}

static void test_on_step_stop(void **state)
{
    static const int statuses[2] = {VB_ERR_NO_CONVERGENCE, 12345};
    int k;
    (void)state;
    for (k = 0; k < 2; ++k) {
        stopper s;
        vb_ode_problem p = make_problem(1, rhs_decay, &s);
        vb_ode_options o = fixed_options(0.125);
        vb_ode_report rep;
        double y[1] = {1.0};
        s.calls = 0;
        s.stop_at = 3;
        s.status = statuses[k];
        p.on_step = stop_callback;
        assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), statuses[k]);
        assert_int_equal(rep.status, statuses[k]);
        VB_ASSERT_CLOSE((double)s.calls, 3.0, 0.0, 0.0, "no call after the stopping one");
        VB_ASSERT_CLOSE((double)rep.n_steps, 3.0, 0.0, 0.0, "stopped in the 3rd step");
        VB_ASSERT_CLOSE(rep.t, 0.375, 0.0, 0.0, "rep.t = end of the 3rd step");
        VB_ASSERT_CLOSE(y[0], exp(-0.375), 0.0, 1e-8, "y = y(0.375)");
    }
}

/* ------------------------------------------------------------------------------------------------
   Counters. From the implementation: 1 RHS call at t0, plus 1 for the Euler probe of the automatic
   initial step (none when h0 > 0), plus stages 2..7 = 6 calls per attempt (stage 7 is reused as the
   next step's stage 1, FSAL). So n_rhs = 6 (n_steps + n_rejected) + c, c = 2 (h0 = 0) or 1 (h0 > 0).
   Event functions are not counted.
   ------------------------------------------------------------------------------------------------ */
static void test_counters(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_ycos, NULL);
    vb_ode_options o = make_options(1e-9, 1e-9);
    vb_ode_report rep;
    double y[1] = {1.0};
    (void)state;
    assert_int_equal(vb_dopri5(&p, 0.0, 10.0, y, &o, &rep), VB_OK);
    assert_true(rep.n_rejected > 0); /* this run has rejections, so they are counted too */
    VB_ASSERT_CLOSE((double)rep.n_rhs, 6.0 * (rep.n_steps + rep.n_rejected) + 2.0, 0.0, 0.0,
                    "automatic h0: n_rhs = 6 attempts + 2");

    o.h0 = 0.01;
    y[0] = 1.0;
    assert_int_equal(vb_dopri5(&p, 0.0, 10.0, y, &o, &rep), VB_OK);
    VB_ASSERT_CLOSE((double)rep.n_rhs, 6.0 * (rep.n_steps + rep.n_rejected) + 1.0, 0.0, 0.0,
                    "given h0: n_rhs = 6 attempts + 1");
    VB_ASSERT_CLOSE(y[0], exp(sin(10.0)), 0.0, 2e-8, "still accurate (20 x tol)");

    {
        /* fixed steps: exactly 6 t1/h + 1 */
        vb_ode_problem q = make_problem(1, rhs_decay, NULL);
        vb_ode_options f = fixed_options(0.0625);
        y[0] = 1.0;
        assert_int_equal(vb_dopri5(&q, 0.0, 1.0, y, &f, &rep), VB_OK);
        VB_ASSERT_CLOSE((double)rep.n_rhs, 6.0 * 16.0 + 1.0, 0.0, 0.0, "16 fixed steps: 97 RHS calls");
    }
    {
        /* events do not cost RHS calls */
        levels L;
        vb_ode_problem q = make_problem(1, rhs_one, &L);
        vb_ode_options f = make_options(1e-10, 1e-10);
        L.level[0] = 0.7;
        q.n_events = 1;
        q.events = ev_levels;
        q.event_dir[0] = +1;
        y[0] = 0.0;
        assert_int_equal(vb_dopri5(&q, 0.0, 2.0, y, &f, &rep), VB_OK);
        assert_int_equal(rep.event, 0);
        VB_ASSERT_CLOSE((double)rep.n_rhs, 6.0 * (rep.n_steps + rep.n_rejected) + 2.0, 0.0, 0.0,
                        "with events: n_rhs = 6 attempts + 2");
    }
}

/* atol = 0 is allowed: a component that stays exactly 0 must not turn the error norm into 0/0. A
   negative atol is an invalid argument. y' = (-y0, 0), y(0) = (1, 0): y0(1) = exp(-1). */
static int rhs_decay_and_zero(void *u, double t, const double *y, double *d)
{
    (void)u; (void)t;
    d[0] = -y[0];
    d[1] = 0.0;
    return 0;
}

static void test_zero_atol(void **state)
{
    vb_ode_problem p;
    vb_ode_options o;
    vb_ode_report r;
    double y[2] = {1.0, 0.0};
    (void)state;
    memset(&p, 0, sizeof p);
    memset(&o, 0, sizeof o);
    p.dim = 2;
    p.rhs = rhs_decay_and_zero;
    o.rtol = 1e-8;
    assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &r), VB_OK);
    VB_ASSERT_CLOSE(y[0], exp(-1.0), 1e-7, 0, "rtol 1e-8 global error within 10x");
    VB_ASSERT_CLOSE(y[1], 0.0, 0, 0, "a zero component stays zero");
    y[0] = 1.0;
    o.atol[1] = -1e-9;
    assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &r), VB_ERR_INVALID_ARGUMENT);
}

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

/* g = (y - 0.5)^2 - 1e-6 on y = t: positive at both ends of a single step over [0, 1] (h0 = 1, and y = t
   is integrated exactly, so the step is accepted), negative only on (0.499, 0.501). The screen's midpoint
   sees the dip and the quarter scan brackets it: the falling event is found at t = 0.499. */
static void ev_narrow_dip(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)t;
    g[0] = (y[0] - 0.5) * (y[0] - 0.5) - 1e-6;
}

static void test_event_narrow_dip(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_one, NULL);
    vb_ode_options o = make_options(1e-8, 1e-8);
    vb_ode_report rep;
    double y[1] = {0.0};
    (void)state;
    o.h0 = 1.0;
    p.n_events = 1;
    p.events = ev_narrow_dip;
    p.event_dir[0] = -1;
    assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    assert_int_equal(rep.n_steps, 1);
    VB_ASSERT_CLOSE(rep.t, 0.499, 0.0, 1e-9, "dip inside one step: its falling edge (Brent tolerance 1e-10)");
}

/* A cubic that is 1 at both ends and the middle of one step: y' = -30 (3t^2 - 3t + 1/2), y(0) = 1, so
   y = 1 - 30 (t^3 - 1.5 t^2 + 0.5 t), zero at t = 0.0890384251 (bisection). A screen from the start, middle
   and end alone would see 1, 1, 1 and miss it (this once happened); the probes at 1/3 and 2/3 see the sign
   change. One step (h0 = 1; DOPRI5 integrates a cubic exactly), event in either direction. */
static int rhs_cubic(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)y;
    d[0] = -30.0 * (3.0 * t * t - 3.0 * t + 0.5);
    return 0;
}

static void test_event_cubic_in_one_step(void **state)
{
    vb_ode_problem p = make_problem(1, rhs_cubic, NULL);
    vb_ode_options o = make_options(1e-8, 1e-8);
    vb_ode_report rep;
    double y[1] = {1.0};
    (void)state;
    o.h0 = 1.0;
    p.n_events = 1;
    p.events = ev_y;
    p.event_dir[0] = 0;
    assert_int_equal(vb_dopri5(&p, 0.0, 1.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, 0.0890384251383194, 0.0, 1e-9, "first zero of the cubic (Brent tolerance 1e-10)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_fixed_step),
        cmocka_unit_test(test_zero_atol),
        cmocka_unit_test(test_dense_output_order),
        cmocka_unit_test(test_dense_output_endpoints),
        cmocka_unit_test(test_adaptive_accuracy),
        cmocka_unit_test(test_event_rising),
        cmocka_unit_test(test_event_falling),
        cmocka_unit_test(test_event_zero_at_t0),
        cmocka_unit_test(test_event_direction_filter),
        cmocka_unit_test(test_event_earliest_wins),
        cmocka_unit_test(test_nan_safety),
        cmocka_unit_test(test_invalid_arguments),
        cmocka_unit_test(test_max_steps),
        cmocka_unit_test(test_on_step_stop),
        cmocka_unit_test(test_counters),
        cmocka_unit_test(test_pow_rough),
        cmocka_unit_test(test_event_narrow_dip),
        cmocka_unit_test(test_event_cubic_in_one_step),
    };
    return cmocka_run_group_tests_name("integrator", tests, NULL, NULL);
}
