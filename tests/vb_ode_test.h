/* Test equations with exact solutions, small helpers, and the tests both integrators run: one body each,
   given the integrator and what is expected of it (an ode_method, cmocka's state). Shared by
   tests/test_integrator.c (DOPRI5) and tests/test_dop853.c (DOP853), which add the tests of their own
   method. Include after vibrobed.h and vb_test.h. */
#ifndef VB_ODE_TEST_H
#define VB_ODE_TEST_H

#include <string.h>

#define PI 3.14159265358979323846

/* ------------------------------------------------------------------------------------------------
   Right-hand sides with exact solutions
   ------------------------------------------------------------------------------------------------ */
static int rhs_decay(void *u, double t, const double *y, double *d) /* y = exp(-t) */
{
    (void)u;
    (void)t;
    d[0] = -y[0];
    return 0;
}
static void exact_decay(double t, double *y) { y[0] = exp(-t); }

static int rhs_cos(void *u, double t, const double *y, double *d) /* y = sin t */
{
    (void)u;
    (void)y;
    d[0] = cos(t);
    return 0;
}
static void exact_cos(double t, double *y) { y[0] = sin(t); }

static int rhs_ycos(void *u, double t, const double *y, double *d) /* y = exp(sin t) */
{
    (void)u;
    d[0] = y[0] * cos(t);
    return 0;
}
static void exact_ycos(double t, double *y) { y[0] = exp(sin(t)); }

static int rhs_osc(void *u, double t, const double *y, double *d) /* (cos t, -sin t) */
{
    (void)u;
    (void)t;
    d[0] = y[1];
    d[1] = -y[0];
    return 0;
}
static void exact_osc(double t, double *y)
{
    y[0] = cos(t);
    y[1] = -sin(t);
}

static int rhs_one(void *u, double t, const double *y, double *d) /* y = y0 + t */
{
    (void)u;
    (void)t;
    (void)y;
    d[0] = 1.0;
    return 0;
}

static int rhs_msin(void *u, double t, const double *y, double *d) /* y = cos t */
{
    (void)u;
    (void)y;
    d[0] = -sin(t);
    return 0;
}

/* y' = (-y0, 0), y(0) = (1, 0): y0(1) = exp(-1), and a component that stays exactly 0 */
static int rhs_decay_and_zero(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)t;
    d[0] = -y[0];
    d[1] = 0.0;
    return 0;
}

/* y = 1 - 30 (t^3 - 1.5 t^2 + 0.5 t): 1 at t = 0, 1/2 and 1, zero first at t = 0.0890384251383194
   (bisection) */
static int rhs_cubic(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)y;
    d[0] = -30.0 * (3.0 * t * t - 3.0 * t + 0.5);
    return 0;
}

typedef struct ode_case {
    const char *name;
    vb_ode_rhs_fn rhs;
    void (*exact)(double t, double *y);
    int dim;
    double t1;
} ode_case;

static vb_ode_problem make_problem(int dim, vb_ode_rhs_fn rhs, void *user)
{
    vb_ode_problem p;
    memset(&p, 0, sizeof p);
    p.dim = dim;
    p.rhs = rhs;
    p.user = user;
    return p;
}

static vb_ode_options make_options(double rtol, double atol)
{
    vb_ode_options o;
    int i;
    memset(&o, 0, sizeof o);
    o.rtol = rtol;
    for (i = 0; i < VB_ODE_MAX_DIM; ++i) o.atol[i] = atol;
    return o;
}

/* Fixed step h: a huge tolerance so that no step is rejected, h0 = hmax = h so that it never grows. */
static vb_ode_options fixed_options(double h)
{
    vb_ode_options o = make_options(1e3, 1e3);
    o.h0 = h;
    o.hmax = h;
    return o;
}

static double max_abs_err(int dim, const double *y, const double *ex)
{
    double e = 0.0;
    int i;
    for (i = 0; i < dim; ++i)
        if (fabs(y[i] - ex[i]) > e) e = fabs(y[i] - ex[i]);
    return e;
}

/* ------------------------------------------------------------------------------------------------
   The integrators under test and what the shared tests expect of each, with where it comes from
   ------------------------------------------------------------------------------------------------ */
typedef int (*ode_integrator)(const vb_ode_problem *prob, double t0, double t1, double *y,
                              const vb_ode_options *opt, vb_ode_report *rep);

typedef struct ode_method {
    const char *name;
    ode_integrator integrate;
    int degree; /* of its dense output */
    /* fixed steps h, h/2, h/4 on the cases: log2 of successive global-error ratios within order +- band,
       and the error at h below err_at_h */
    const ode_case *cases;
    int n_cases;
    double h, order, order_band, err_at_h;
    /* the same for the dense output at interior points (band for h -> h/2, band_fine for h/2 -> h/4) */
    double dense_order, dense_band, dense_band_fine, dense_err_at_h;
    /* the dense-output error an event location (or the state there) carries at rtol = atol = 1e-10 */
    double dense_err_1e10;
    /* |y - exp(-0.375)| after three fixed steps of 1/8 on y' = -y */
    double err_three_eighths;
    /* RHS calls: per attempted step, then more per accepted step, and more per accepted step when events or
       on_step read the dense output; on top, 1 at t0 and 1 for the automatic first step's probe */
    double rhs_per_attempt, rhs_per_accepted, rhs_per_dense_step;
} ode_method;

static const ode_case ode_dopri5_cases[] = {
    {"y' = -y", rhs_decay, exact_decay, 1, 2.0},
    {"y' = cos t", rhs_cos, exact_cos, 1, 2.0},
    {"harmonic oscillator", rhs_osc, exact_osc, 2, 4.0},
};
static const ode_case ode_dop853_cases[] = {
    {"y' = -y", rhs_decay, exact_decay, 1, 4.0},
    {"y' = cos t", rhs_cos, exact_cos, 1, 4.0},
    {"y' = y cos t", rhs_ycos, exact_ycos, 1, 4.0},
    {"harmonic oscillator", rhs_osc, exact_osc, 2, 4.0},
};

enum { ODE_DOPRI5, ODE_DOP853 };
static const ode_method ode_methods[2] = {
    [ODE_DOPRI5] = {
        .name = "DOPRI5", .integrate = vb_dopri5, .degree = 4,
        /* errors here are 6e-14 .. 3e-8, well above round-off, so the asymptotic order 5 shows: [4.7, 5.5];
           h = 1/8 on these smooth problems is already accurate to < 1e-6 */
        .cases = ode_dopri5_cases, .n_cases = 3, .h = 0.125, .order = 5.1, .order_band = 0.4, .err_at_h = 1e-6,
        /* Shampine's continuous extension is 4th order (local error O(h^5)): [4, 5.5] both ways */
        .dense_order = 4.75, .dense_band = 0.75, .dense_band_fine = 0.75, .dense_err_at_h = 1e-5,
        /* 100 x rtol (measured 3.8e-10) */
        .dense_err_1e10 = 1e-8,
        /* measured 2.7e-9 */
        .err_three_eighths = 1e-8,
        /* stages 2..7, 6 a step; stage 7 is the next step's stage 1 (FSAL); the dense output needs no more */
        .rhs_per_attempt = 6.0, .rhs_per_accepted = 0.0, .rhs_per_dense_step = 0.0,
    },
    [ODE_DOP853] = {
        .name = "DOP853", .integrate = vb_dop853, .degree = 7,
        /* errors 1e-6 .. 1e-14 on [0, 4], above round-off: the asymptotic order 8 shows (measured 7.9-8.3);
           the global error at h = 1 on [0, 4] measured <= 1.1e-6 */
        .cases = ode_dop853_cases, .n_cases = 4, .h = 1.0, .order = 8.1, .order_band = 0.5, .err_at_h = 2e-6,
        /* the continuous extension is 7th order (local error O(h^8)), like the step: ratio ~2^8; measured
           7.2 .. 8.1 (y cos t at h = 1 is not yet asymptotic): [6.8, 9.2], then [7, 9]; the error at h = 1
           measured <= 2.3e-5 */
        .dense_order = 8.0, .dense_band = 1.2, .dense_band_fine = 1.0, .dense_err_at_h = 1e-4,
        /* 10 x rtol (measured 5e-12) */
        .dense_err_1e10 = 1e-9,
        /* measured 1e-15 */
        .err_three_eighths = 1e-12,
        /* stages 2..12, 11 an attempt; f at the end of an accepted step (the next one's first stage); 3 more
           stages for its degree-7 dense output */
        .rhs_per_attempt = 11.0, .rhs_per_accepted = 1.0, .rhs_per_dense_step = 3.0,
    },
};

/* the method a shared test runs, from cmocka's state */
#define ODE_METHOD(state) ((const ode_method *)*(state))
/* a shared test in a file's list, run with method m */
#define ODE_SHARED_TEST(f, m) cmocka_unit_test_prestate(f, (void *)(m))

/* Brent stops once its bracket is below 4 eps |t| + 1e-2 rtol |h|: both integrators locate events so */
static double brent_tol(double rtol, double h, double t) { return 1e-2 * rtol * fabs(h) + 4.0 * DBL_EPSILON * fabs(t); }

/* ------------------------------------------------------------------------------------------------
   Fixed steps and their dense output
   ------------------------------------------------------------------------------------------------ */
/* Collects the dense output of each step handed to on_step, and whether each had the method's degree. */
#define MAX_COLLECT 1024
typedef struct collector {
    vb_dense_step steps[MAX_COLLECT];
    int n, overflow, degree, mismatch;
} collector;
static collector g_coll;

static int collect_step(void *user, const vb_dense_step *step, int dim)
{
    collector *c = (collector *)user;
    (void)dim;
    if (step->degree != c->degree) c->mismatch = 1;
    if (c->n < MAX_COLLECT)
        c->steps[c->n++] = *step;
    else
        c->overflow = 1;
    return 0;
}

/* Runs a case with fixed step h from y(0); checks that the run really used fixed steps. Returns the
   global error at t1 (max norm). */
static double run_fixed(const ode_method *M, const ode_case *c, double h, collector *coll)
{
    vb_ode_problem p = make_problem(c->dim, c->rhs, coll);
    vb_ode_options o = fixed_options(h);
    vb_ode_report rep;
    double y[VB_ODE_MAX_DIM], ex[VB_ODE_MAX_DIM];
    int st;
    if (coll) {
        coll->n = coll->overflow = coll->mismatch = 0;
        coll->degree = M->degree;
        p.on_step = collect_step;
    }
    c->exact(0.0, y);
    st = M->integrate(&p, 0.0, c->t1, y, &o, &rep);
    assert_int_equal(st, VB_OK);
    assert_int_equal(rep.status, VB_OK);
    assert_int_equal(rep.n_rejected, 0);
    /* h is a power of two dividing t1, so t advances exactly: the step count is exactly t1/h */
    VB_ASSERT_CLOSE((double)rep.n_steps, c->t1 / h, 0.0, 0.0, "fixed step: t1/h steps, each of size h");
    VB_ASSERT_CLOSE(rep.t, c->t1, 0.0, 0.0, "integration must end exactly at t1");
    if (coll) {
        assert_int_equal(coll->overflow, 0);
        assert_int_equal(coll->mismatch, 0); /* on_step sees the method's own dense output */
        VB_ASSERT_CLOSE((double)coll->n, (double)rep.n_steps, 0.0, 0.0, "on_step called once per accepted step");
    }
    c->exact(c->t1, ex);
    return max_abs_err(c->dim, y, ex);
}

static void test_order_fixed_step(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    int k;
    for (k = 0; k < M->n_cases; ++k) {
        const ode_case *c = &M->cases[k];
        double e1 = run_fixed(M, c, M->h, NULL), e2 = run_fixed(M, c, M->h / 2, NULL);
        double e4 = run_fixed(M, c, M->h / 4, NULL);
        double p1 = log2(e1 / e2), p2 = log2(e2 / e4);
        printf("measured: %-20s err(h=%g,h/2,h/4) = %.2e %.2e %.2e, log2 ratios %.2f %.2f\n", c->name, M->h, e1, e2,
               e4, p1, p2);
        VB_ASSERT_CLOSE(p1, M->order, 0.0, M->order_band, "the method's order: log2(err(h)/err(h/2))");
        VB_ASSERT_CLOSE(p2, M->order, 0.0, M->order_band, "the method's order: log2(err(h/2)/err(h/4))");
        VB_ASSERT_CLOSE(e1, 0.0, 0.0, M->err_at_h, "global error at the largest h on a smooth problem");
    }
}

/* The largest error, at interior points of every step of a fixed-step run, of the dense output or (fit not
   NULL) of fit(step). */
static double dense_error(const ode_method *M, const ode_case *c, double h,
                          vb_dense_step (*fit)(const vb_dense_step *))
{
    static const double thetas[4] = {0.1, 0.3, 0.5, 0.77};
    double emax = 0.0, ex[VB_ODE_MAX_DIM];
    int s, j, i;
    run_fixed(M, c, h, &g_coll);
    for (s = 0; s < g_coll.n; ++s) {
        const vb_dense_step *st = &g_coll.steps[s];
        vb_dense_step f = fit ? fit(st) : *st;
        VB_ASSERT_CLOSE(st->h, h, 0.0, 0.0, "fixed-step run: every dense step has size h");
        for (j = 0; j < 4; ++j) {
            double t = st->t + thetas[j] * st->h;
            c->exact(t, ex);
            for (i = 0; i < c->dim; ++i) {
                double e = fabs(vb_dense_eval(&f, i, t) - ex[i]);
                if (e > emax) emax = e;
            }
        }
    }
    return emax;
}

static void test_dense_output_order(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    int k;
    for (k = 0; k < M->n_cases; ++k) {
        const ode_case *c = &M->cases[k];
        double e1 = dense_error(M, c, M->h, NULL), e2 = dense_error(M, c, M->h / 2, NULL);
        double e4 = dense_error(M, c, M->h / 4, NULL);
        double s1 = run_fixed(M, c, M->h, NULL), s2 = run_fixed(M, c, M->h / 2, NULL);
        printf("measured: %-20s dense err(h=%g,h/2,h/4) %.2e %.2e %.2e (log2 %.2f %.2f); end-point err %.2e %.2e\n",
               c->name, M->h, e1, e2, e4, log2(e1 / e2), log2(e2 / e4), s1, s2);
        VB_ASSERT_CLOSE(log2(e1 / e2), M->dense_order, 0.0, M->dense_band, "dense output order (h -> h/2)");
        VB_ASSERT_CLOSE(log2(e2 / e4), M->dense_order, 0.0, M->dense_band_fine, "dense output order (h/2 -> h/4)");
        VB_ASSERT_CLOSE(e1, 0.0, 0.0, M->dense_err_at_h, "dense output error at the largest h on a smooth problem");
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

static void ev_never(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)t;
    (void)y;
    g[0] = 1.0;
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

/* g = (y - 0.5)^2 - 1e-6 on y = t: positive at both ends of a single step over [0, 1] and at 1/3, 2/3,
   negative only on (0.499, 0.501). The cubic screen sees the dip, the twelfths bracket it: falls at 0.499. */
static void ev_narrow_dip(void *u, double t, const double *y, double *g)
{
    (void)u;
    (void)t;
    g[0] = (y[0] - 0.5) * (y[0] - 0.5) - 1e-6;
}

/* y' = rhs from y(0) = y0 to t1 at rtol = atol = tol (h0 > 0: the first step) with one event, ev in direction
   dir; y[0] and rep hold the result. Returns the status. */
static int run_one_event(const ode_method *M, vb_ode_rhs_fn rhs, vb_ode_event_fn ev, int dir, double y0, double t1,
                         double tol, double h0, double *y, vb_ode_report *rep)
{
    vb_ode_problem p = make_problem(1, rhs, NULL);
    vb_ode_options o = make_options(tol, tol);
    o.h0 = h0;
    p.n_events = 1;
    p.events = ev;
    p.event_dir[0] = dir;
    y[0] = y0;
    return M->integrate(&p, 0.0, t1, y, &o, rep);
}

static void test_event_rising(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_report rep;
    double y[1];
    assert_int_equal(run_one_event(M, rhs_one, ev_y_minus_07, +1, 0.0, 2.0, 1e-10, 0.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    /* y = t is integrated exactly: the location error is Brent's tolerance 1e-2 rtol h */
    VB_ASSERT_CLOSE(rep.t, 0.7, 0.0, brent_tol(1e-10, rep.h, 0.7), "event y = 0.7 on y = t, to 1e-2 rtol h");
    VB_ASSERT_CLOSE(y[0], 0.7, 0.0, brent_tol(1e-10, rep.h, 0.7), "state at the event is y(0.7)");
}

static void test_event_falling(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_report rep;
    double y[1];
    /* g = cos t (time only): accuracy is Brent's tolerance */
    assert_int_equal(run_one_event(M, rhs_msin, ev_cos_t, -1, 1.0, 3.0, 1e-10, 0.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, PI / 2, 0.0, brent_tol(1e-10, rep.h, PI), "falling zero of cos t at pi/2");
    VB_ASSERT_CLOSE(y[0], 0.0, 0.0, M->dense_err_1e10, "y = cos t at pi/2, to the dense-output error");

    /* g = y = cos t: the location also carries the dense-output error */
    assert_int_equal(run_one_event(M, rhs_msin, ev_y, -1, 1.0, 3.0, 1e-10, 0.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, PI / 2, 0.0, M->dense_err_1e10, "falling zero of y = cos t, to the dense-output error");
    VB_ASSERT_CLOSE(y[0], 0.0, 0.0, 1e-12, "g = y is zeroed by Brent on the dense output");
}

static void test_event_zero_at_t0(void **state)
{
    static const int dirs[3] = {-1, 0, +1};
    const ode_method *M = ODE_METHOD(state);
    vb_ode_report rep;
    double y[1];
    int k;
    for (k = 0; k < 3; ++k) {
        /* y = t: g = y is exactly 0 at t0 and positive afterwards: never fires, for any direction */
        assert_int_equal(run_one_event(M, rhs_one, ev_y, dirs[k], 0.0, 2.0, 1e-10, 0.0, y, &rep), VB_OK);
        assert_int_equal(rep.event, -1);
        VB_ASSERT_CLOSE(rep.t, 2.0, 0.0, 0.0, "no event: integration reaches t1 exactly");
        VB_ASSERT_CLOSE(y[0], 2.0, 0.0, 1e-12, "y = t integrated exactly");
    }
    /* y = sin t, g = -y: zero at t0 (ignored), negative on (0, pi), crosses upward at pi */
    assert_int_equal(run_one_event(M, rhs_cos, ev_minus_y, +1, 0.0, 5.0, 1e-10, 0.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, PI, 0.0, M->dense_err_1e10, "later upward crossing of -sin t at pi still fires");
}

static void test_event_direction_filter(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_report rep;
    double y[1];
    /* y - 0.7 only rises: filtered out by dir = -1 */
    assert_int_equal(run_one_event(M, rhs_one, ev_y_minus_07, -1, 0.0, 2.0, 1e-10, 0.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, -1);
    VB_ASSERT_CLOSE(rep.t, 2.0, 0.0, 0.0, "upward crossing ignored by a dir = -1 event: reaches t1");
    VB_ASSERT_CLOSE(y[0], 2.0, 0.0, 1e-12, "y(2) = 2");

    /* either direction: fires */
    assert_int_equal(run_one_event(M, rhs_one, ev_y_minus_07, 0, 0.0, 2.0, 1e-10, 0.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    VB_ASSERT_CLOSE(rep.t, 0.7, 0.0, brent_tol(1e-10, rep.h, 0.7), "dir = 0 fires on the upward crossing");
}

static void test_event_earliest_wins(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    levels L;
    vb_ode_problem p = make_problem(1, rhs_one, &L);
    vb_ode_options o = make_options(1e-10, 1e-10);
    vb_ode_report rep;
    double y[1];
    int k;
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
        assert_int_equal(M->integrate(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
        VB_ASSERT_CLOSE((double)rep.n_steps, 1.0, 0.0, 0.0, "one step covers both crossings");
        assert_int_equal(rep.event, 1 - k);
        VB_ASSERT_CLOSE(rep.t, 0.4, 0.0, brent_tol(1e-10, 2.0, 0.4), "the earlier crossing y = 0.4 wins");

        /* automatic steps: the crossings may fall in different steps; still the earlier one wins */
        o.h0 = 0.0;
        y[0] = 0.0;
        L.level[k] = 1.2;
        L.level[1 - k] = 0.5;
        assert_int_equal(M->integrate(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.event, 1 - k);
        VB_ASSERT_CLOSE(rep.t, 0.5, 0.0, brent_tol(1e-10, rep.h, 0.5), "the earlier crossing y = 0.5 wins");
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
    assert_int_equal(M->integrate(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
    assert_int_equal(rep.event, 2);
    VB_ASSERT_CLOSE(rep.t, 0.9, 0.0, brent_tol(1e-10, rep.h, 0.9), "event 2 at y = 0.9");
    VB_ASSERT_CLOSE(y[0], 0.9, 0.0, brent_tol(1e-10, rep.h, 0.9), "state at event 2");
}

static void test_event_narrow_dip(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_report rep;
    double y[1];
    /* one step, h0 = 1: y = t is integrated exactly, so it is accepted */
    assert_int_equal(run_one_event(M, rhs_one, ev_narrow_dip, -1, 0.0, 1.0, 1e-8, 1.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    assert_int_equal(rep.n_steps, 1);
    VB_ASSERT_CLOSE(rep.t, 0.499, 0.0, brent_tol(1e-8, 1.0, 0.5), "dip inside one step: its falling edge");
}

/* rhs_cubic in one step (h0 = 1; both methods and their dense outputs are exact for a cubic), the event in
   either direction. A screen from the start, middle and end alone would see 1, 1, 1 and miss it (this once
   happened); the probes at 1/3 and 2/3 see the sign change. */
static void test_event_cubic_in_one_step(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_report rep;
    double y[1];
    assert_int_equal(run_one_event(M, rhs_cubic, ev_y, 0, 1.0, 1.0, 1e-8, 1.0, y, &rep), VB_OK);
    assert_int_equal(rep.event, 0);
    assert_int_equal(rep.n_steps, 1);
    VB_ASSERT_CLOSE(rep.t, 0.0890384251383194, 0.0, 1e-9, "first zero of the cubic (Brent tolerance 1e-10)");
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

static int rhs_inf_after_half(void *u, double t, const double *y, double *d)
{
    (void)u;
    (void)y;
    d[0] = t > 0.5 ? INFINITY : cos(t);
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

static int count_steps(void *user, const vb_dense_step *step, int dim)
{
    (void)step;
    (void)dim;
    ++*(long *)user;
    return 0;
}

/* t_tol: how close rep.t must come to t_fail; strict: rep.t may not pass t_fail (hard domain limit);
   dense = 1 adds an event (never firing) and on_step, so that the dense output takes part */
static void check_failure_near(const ode_method *M, vb_ode_rhs_fn rhs, double y0, double t_fail, double t_tol,
                               int strict, int dense, const char *why)
{
    long calls = 0;
    vb_ode_problem p = make_problem(1, rhs, &calls);
    vb_ode_options o = make_options(1e-8, 1e-8);
    vb_ode_report rep;
    double y[1];
    int st;
    if (dense) {
        p.n_events = 1;
        p.events = ev_never;
        p.on_step = count_steps;
    }
    y[0] = y0;
    st = M->integrate(&p, 0.0, 3.0, y, &o, &rep);
    if (st != VB_ERR_STEP_TOO_SMALL && st != VB_ERR_NONFINITE) fail_msg("%s: status %d", why, st);
    assert_int_equal(rep.status, st);
    printf("measured: %s (dense %d): status %d at t = %.17g after %ld steps, %ld rejected\n", why, dense, st,
           rep.t, rep.n_steps, rep.n_rejected);
    /* the step shrinks to round-off against the failure point before giving up */
    VB_ASSERT_CLOSE(rep.t, t_fail, 0.0, t_tol, why);
    if (strict) assert_true(rep.t <= t_fail);
    VB_ASSERT_FINITE(y[0]);
    /* no hang: far fewer attempts than the default cap VB_MAX_STEPS */
    VB_ASSERT_CLOSE((double)(rep.n_steps + rep.n_rejected), 0.0, 0.0, 2000.0, "gives up within 2000 attempts");
    if (dense) VB_ASSERT_CLOSE((double)calls, (double)rep.n_steps, 0.0, 0.0, "on_step once per accepted step");
}

static void test_nan_safety(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    int dense;
    for (dense = 0; dense <= 1; ++dense) {
        /* hard limits: the step shrinks to round-off at the limit (measured 0.5 - 2.2e-16 .. 1e-15) */
        check_failure_near(M, rhs_reject_beyond_half, 0.0, 0.5, 1e-9, 1, dense, "RHS rejecting y > 0.5 (y = t)");
        check_failure_near(M, rhs_nan_after_half, 0.0, 0.5, 1e-9, 1, dense, "RHS NaN for t > 0.5");
        check_failure_near(M, rhs_inf_after_half, 0.0, 0.5, 1e-9, 1, dense, "RHS +inf for t > 0.5");
        /* blow-up: the numerical singularity is shifted by the global error (rtol 1e-8; measured 1.1e-9
           DOPRI5, 1.9e-9 DOP853) */
        check_failure_near(M, rhs_square, 1.0, 1.0, 1e-6, 0, dense, "y' = y^2, y(0) = 1 blows up at t = 1");
    }
    {
        /* fails at every t > t0: no step is ever accepted */
        vb_ode_problem p = make_problem(1, rhs_fail_after_t0, NULL);
        vb_ode_options o = make_options(1e-8, 1e-8);
        vb_ode_report rep;
        double y[1] = {0.25};
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_STEP_TOO_SMALL);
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
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_NONFINITE);
        VB_ASSERT_CLOSE(rep.t, 0.0, 0.0, 0.0, "fails at t0");
        p.rhs = rhs_decay;
        y[0] = NAN;
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_NONFINITE);
        y[0] = INFINITY;
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_NONFINITE);
        VB_ASSERT_CLOSE((double)rep.n_rhs, 0.0, 0.0, 0.0, "non-finite y0 is caught before any RHS call");
    }
}

static void expect_invalid(const ode_method *M, const vb_ode_problem *p, double t0, double t1, double *y,
                           const vb_ode_options *o, const char *why)
{
    vb_ode_report rep;
    int st = M->integrate(p, t0, t1, y, o, &rep);
    if (st != VB_ERR_INVALID_ARGUMENT || rep.status != VB_ERR_INVALID_ARGUMENT)
        fail_msg("%s: status %d / %d", why, st, rep.status);
    VB_ASSERT_CLOSE((double)rep.n_rhs, 0.0, 0.0, 0.0, why);
    assert_int_equal(rep.event, -1);
    /* a NULL report is allowed */
    assert_int_equal(M->integrate(p, t0, t1, y, o, NULL), VB_ERR_INVALID_ARGUMENT);
}

static void test_invalid_arguments(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_problem p = make_problem(1, rhs_decay, NULL);
    vb_ode_options o = make_options(1e-8, 1e-8);
    double y[VB_ODE_MAX_DIM + 1] = {1.0};
    p.dim = 0;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "dim 0");
    p.dim = VB_ODE_MAX_DIM + 1;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "dim > VB_ODE_MAX_DIM");
    p.dim = 1;
    expect_invalid(M, &p, 1.0, 1.0, y, &o, "t1 == t0");
    expect_invalid(M, &p, 1.0, 0.0, y, &o, "t1 < t0");
    expect_invalid(M, &p, NAN, 1.0, y, &o, "t0 NaN");
    expect_invalid(M, &p, 0.0, INFINITY, y, &o, "t1 infinite");
    expect_invalid(M, NULL, 0.0, 1.0, y, &o, "NULL problem");
    expect_invalid(M, &p, 0.0, 1.0, NULL, &o, "NULL y");
    expect_invalid(M, &p, 0.0, 1.0, y, NULL, "NULL options");
    p.rhs = NULL;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "NULL rhs");
    p.rhs = rhs_decay;
    o.rtol = 0.0;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "rtol 0");
    o.rtol = -1e-6;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "rtol < 0");
    o.rtol = NAN;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "rtol NaN");
    o.rtol = 1e-8;
    o.atol[0] = -1e-9;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "negative atol");
    o.atol[0] = 1e-8;
    p.n_events = VB_ODE_MAX_EVENTS + 1;
    p.events = ev_y;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "too many events");
    p.n_events = -1;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "negative event count");
    p.n_events = 1;
    p.events = NULL;
    expect_invalid(M, &p, 0.0, 1.0, y, &o, "events without an event function");
    VB_ASSERT_CLOSE(y[0], 1.0, 0.0, 0.0, "y untouched by rejected calls");
}

static void test_max_steps(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_problem p = make_problem(1, rhs_decay, NULL);
    vb_ode_options o = fixed_options(0.125);
    vb_ode_report rep;
    double y[1] = {1.0};
    o.max_steps = 3;
    assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &rep), VB_ERR_TOO_MANY_STEPS);
    assert_int_equal(rep.status, VB_ERR_TOO_MANY_STEPS);
    VB_ASSERT_CLOSE((double)rep.n_steps, 3.0, 0.0, 0.0, "3 steps allowed");
    VB_ASSERT_CLOSE(rep.t, 0.375, 0.0, 0.0, "stops after 3 steps of 1/8");
    VB_ASSERT_CLOSE(y[0], exp(-0.375), 0.0, M->err_three_eighths, "y holds the last accepted state y(0.375)");

    /* adaptive: the cap counts attempts (accepted + rejected) */
    p.rhs = rhs_ycos;
    o = make_options(1e-12, 1e-12);
    o.max_steps = 10;
    y[0] = 1.0;
    assert_int_equal(M->integrate(&p, 0.0, 10.0, y, &o, &rep), VB_ERR_TOO_MANY_STEPS);
    VB_ASSERT_CLOSE((double)(rep.n_steps + rep.n_rejected), 10.0, 0.0, 0.0, "10 attempts allowed");
    /* 10 x tol (measured 5e-14 DOPRI5, 1.2e-12 DOP853) */
    VB_ASSERT_CLOSE(y[0], exp(sin(rep.t)), 0.0, 1e-11, "state is the solution at rep.t");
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
    const ode_method *M = ODE_METHOD(state);
    int k;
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
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &rep), statuses[k]);
        assert_int_equal(rep.status, statuses[k]);
        VB_ASSERT_CLOSE((double)s.calls, 3.0, 0.0, 0.0, "no call after the stopping one");
        VB_ASSERT_CLOSE((double)rep.n_steps, 3.0, 0.0, 0.0, "stopped in the 3rd step");
        VB_ASSERT_CLOSE(rep.t, 0.375, 0.0, 0.0, "rep.t = end of the 3rd step");
        VB_ASSERT_CLOSE(y[0], exp(-0.375), 0.0, M->err_three_eighths, "y = y(0.375)");
    }
}

/* ------------------------------------------------------------------------------------------------
   Counters, from the implementation: n_rhs = a (n_steps + n_rejected) + b n_steps + c, with a and b the
   method's (rhs_per_attempt, and rhs_per_accepted plus, with events or on_step, rhs_per_dense_step) and
   c = 2 (1 at t0, 1 for the automatic first step's probe) or 1 (h0 > 0). Event functions are not counted.
   ------------------------------------------------------------------------------------------------ */
static double expected_rhs(const ode_method *M, const vb_ode_report *rep, int dense, double c)
{
    /* the dense output's own stages on the steps that computed it (n_dense: every accepted step with an
       on_step callback, those an event needs it on when there are only events) */
    double b = M->rhs_per_accepted * (double)rep->n_steps + (dense ? M->rhs_per_dense_step * (double)rep->n_dense : 0.0);
    return M->rhs_per_attempt * (double)(rep->n_steps + rep->n_rejected) + b + c;
}

static void test_counters(void **state)
{
    const ode_method *M = ODE_METHOD(state);
    vb_ode_problem p = make_problem(1, rhs_ycos, NULL);
    vb_ode_options o = make_options(1e-9, 1e-9);
    vb_ode_report rep;
    double y[1] = {1.0};
    levels L;
    assert_int_equal(M->integrate(&p, 0.0, 10.0, y, &o, &rep), VB_OK);
    assert_true(rep.n_rejected > 0); /* this run has rejections, so they are counted too */
    VB_ASSERT_CLOSE((double)rep.n_rhs, expected_rhs(M, &rep, 0, 2.0), 0.0, 0.0, "automatic h0: + 2");

    o.h0 = 0.01;
    y[0] = 1.0;
    assert_int_equal(M->integrate(&p, 0.0, 10.0, y, &o, &rep), VB_OK);
    VB_ASSERT_CLOSE((double)rep.n_rhs, expected_rhs(M, &rep, 0, 1.0), 0.0, 0.0, "given h0: + 1");
    /* 20 x tol (measured 0.8 x DOPRI5, 2.8 x DOP853) */
    VB_ASSERT_CLOSE(y[0], exp(sin(10.0)), 0.0, 2e-8, "still accurate");

    {
        /* fixed steps: exactly (a + b) t1/h + 1 */
        vb_ode_problem q = make_problem(1, rhs_decay, NULL);
        vb_ode_options f = fixed_options(0.0625);
        y[0] = 1.0;
        assert_int_equal(M->integrate(&q, 0.0, 1.0, y, &f, &rep), VB_OK);
        VB_ASSERT_CLOSE((double)rep.n_rhs, (M->rhs_per_attempt + M->rhs_per_accepted) * 16.0 + 1.0, 0.0, 0.0,
                        "16 fixed steps");
    }
    {
        /* with an event that fires */
        vb_ode_problem q = make_problem(1, rhs_one, &L);
        vb_ode_options f = make_options(1e-10, 1e-10);
        L.level[0] = 0.7;
        q.n_events = 1;
        q.events = ev_levels;
        q.event_dir[0] = +1;
        y[0] = 0.0;
        assert_int_equal(M->integrate(&q, 0.0, 2.0, y, &f, &rep), VB_OK);
        assert_int_equal(rep.event, 0);
        VB_ASSERT_CLOSE((double)rep.n_rhs, expected_rhs(M, &rep, 1, 2.0), 0.0, 0.0, "with an event that fires");
    }
    /* with an event that never fires, over rejections */
    L.level[0] = 100.0;
    p.user = &L;
    p.n_events = 1;
    p.events = ev_levels;
    p.event_dir[0] = +1;
    o.h0 = 0.0;
    y[0] = 1.0;
    assert_int_equal(M->integrate(&p, 0.0, 10.0, y, &o, &rep), VB_OK);
    assert_true(rep.n_rejected > 0);
    VB_ASSERT_CLOSE((double)rep.n_rhs, expected_rhs(M, &rep, 1, 2.0), 0.0, 0.0, "with an event that never fires");
    /* an event far from firing needs no dense output of its own; an on_step callback (without on_step_needs)
       gets the full output on every accepted step */
    if (M->rhs_per_dense_step > 0.0) assert_true(rep.n_dense < rep.n_steps);
    else assert_int_equal(rep.n_dense, 0);
    {
        long steps = 0;
        vb_ode_problem q = make_problem(1, rhs_decay, NULL);
        q.on_step = count_steps;
        q.user = &steps;
        y[0] = 1.0;
        assert_int_equal(M->integrate(&q, 0.0, 10.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.n_dense, M->rhs_per_dense_step > 0.0 ? rep.n_steps : 0);
        VB_ASSERT_CLOSE((double)rep.n_rhs, expected_rhs(M, &rep, 1, 2.0), 0.0, 0.0, "with on_step");
    }
}

/* atol = 0 is allowed: a component that stays exactly 0 must not turn the error norm into 0/0. A negative
   atol is an invalid argument. */
static void test_zero_atol(void **state)
{
    static const double rtols[2] = {1e-8, 1e-10};
    const ode_method *M = ODE_METHOD(state);
    vb_ode_problem p = make_problem(2, rhs_decay_and_zero, NULL);
    vb_ode_options o;
    vb_ode_report r;
    int k;
    memset(&o, 0, sizeof o);
    for (k = 0; k < 2; ++k) {
        double y[2] = {1.0, 0.0};
        o.rtol = rtols[k];
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &r), VB_OK);
        VB_ASSERT_CLOSE(y[0], exp(-1.0), 10.0 * rtols[k], 0, "global error within 10 x rtol");
        VB_ASSERT_CLOSE(y[1], 0.0, 0, 0, "a zero component stays zero");
    }
    {
        double y[2] = {1.0, 0.0};
        o.atol[1] = -1e-9;
        assert_int_equal(M->integrate(&p, 0.0, 1.0, y, &o, &r), VB_ERR_INVALID_ARGUMENT);
    }
}

#endif
