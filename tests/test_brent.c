#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#include <float.h>
#include <string.h>

/* Unit tests of vb_brent. Expected roots are known in closed form (or to 17 digits). */

/* Counts evaluations and records where f was evaluated. */
typedef struct counter {
    int calls;
    int fail_at;    /* set *fail on this call (1-based), 0 = never */
    int fail_status;
    double xs[256];
} counter;

static void count(void *user, double x)
{
    counter *c = (counter *)user;
    if (!c) return;
    if (c->calls < 256) c->xs[c->calls] = x;
    ++c->calls;
}

static double f_sqrt2(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return x * x - 2.0;
}
static double f_dottie(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return cos(x) - x;
}
static double f_wilkinson(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return (x * x - 2.0) * x - 5.0;
}
static double f_exp10(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return exp(x) - 10.0;
}
static double f_tanh(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return tanh(50.0 * (x - 0.3));
}
static double f_pow9(void *u, double x, int *fail)
{
    double d = x - 1.0, d3 = d * d * d;
    (void)fail;
    count(u, x);
    return d3 * d3 * d3;
}

/* The final bracket contains the root, its end values have opposite signs (or one is zero) and, unless
   f(x) = 0 exactly, it is at most `width` wide. */
static void check_bracket(const vb_root *r, double root, double width, const char *why)
{
    if (!(r->a <= r->b)) fail_msg("%s: bracket [%.17g, %.17g] not ordered", why, r->a, r->b);
    if (!(r->a <= root && root <= r->b)) fail_msg("%s: root %.17g outside [%.17g, %.17g]", why, root, r->a, r->b);
    if (!(r->fa == 0.0 || r->fb == 0.0 || (r->fa < 0.0) != (r->fb < 0.0)))
        fail_msg("%s: fa = %g, fb = %g do not bracket", why, r->fa, r->fb);
    /* converged by width unless it hit an exact zero (then it stops at once, bracket as it was) */
    if (r->fx != 0.0) VB_ASSERT_CLOSE(r->b - r->a, 0.0, 0.0, width, why);
    /* x is one of the bracket ends, and fx its value */
    if (!(r->x == r->a || r->x == r->b)) fail_msg("%s: x = %.17g not an end of the bracket", why, r->x);
    VB_ASSERT_CLOSE(r->fx, r->x == r->a ? r->fa : r->fb, 0.0, 0.0, "fx is the value at x");
}

typedef struct root_case {
    const char *name;
    vb_scalar_fn f;
    double a, b, root;
    int max_evals; /* bound on evaluations, see below */
} root_case;

/* Bounds: smooth simple roots converge superlinearly, 8..19 evaluations measured; 60 is about one
   bisection run (log2(width/xtol) ~ 51..54 for these brackets). */
static const root_case cases[] = {
    {"x^2 - 2", f_sqrt2, 0.0, 2.0, 1.41421356237309504880, 60},
    {"cos x - x", f_dottie, 0.0, 1.0, 0.73908513321516064166, 60},
    {"x^3 - 2x - 5", f_wilkinson, 2.0, 3.0, 2.09455148154232659148, 60},
    {"exp x - 10", f_exp10, 0.0, 5.0, 2.30258509299404568402, 60},
    {"tanh(50(x - 0.3))", f_tanh, -10.0, 10.0, 0.3, 60},
    {"tanh(50(x - 0.3)), wide", f_tanh, -100.0, 100.0, 0.3, 60},
};

static void test_known_roots(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        const root_case *c = &cases[k];
        counter cnt;
        vb_root r;
        const double xtol = 1e-15;
        memset(&cnt, 0, sizeof cnt);
        assert_int_equal(vb_brent(c->f, &cnt, c->a, c->b, NULL, NULL, xtol, 0.0, 200, &r), VB_OK);
        assert_int_equal(r.status, VB_OK);
        /* stopping rule: bracket <= 4 eps |x| + xtol, so |x - root| <= that; 1e-14 covers |root| <= 2.3 */
        VB_ASSERT_CLOSE(r.x, c->root, 0.0, 1e-14, c->name);
        check_bracket(&r, c->root, 4.0 * DBL_EPSILON * fabs(c->root) + xtol + 1e-300, c->name);
        VB_ASSERT_CLOSE((double)r.iterations, (double)cnt.calls, 0.0, 0.0, "iterations = evaluations made");
        VB_ASSERT_CLOSE((double)r.iterations, 0.0, 0.0, (double)c->max_evals, c->name);
        VB_ASSERT_CLOSE(r.fx, 0.0, 0.0, 1e-13, "|f(x)| at the root: slope <= 50 times 2e-15");
    }
}

/* (x - 1)^9: a root of multiplicity 9, where interpolation crawls and Brent's bisection safeguard does
   the work. Measured 135 evaluations, the same as Netlib's zeroin; bound 3 x the bisection count. */
static void test_multiple_root(void **state)
{
    counter cnt;
    vb_root r;
    const double a = -2.0, b = 3.0, xtol = 1e-15;
    double bisect = ceil(log2((b - a) / xtol));
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_pow9, &cnt, a, b, NULL, NULL, xtol, 0.0, 500, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 1.0, 0.0, 4.0 * DBL_EPSILON + xtol, "(x - 1)^9: bracket below 4 eps + xtol");
    check_bracket(&r, 1.0, 4.0 * DBL_EPSILON + xtol, "(x - 1)^9");
    VB_ASSERT_CLOSE((double)r.iterations, 0.0, 0.0, 3.0 * bisect, "at most 3 bisection runs of evaluations");
}

static double f_x2p1(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return x * x + 1.0;
}

static void test_no_sign_change(void **state)
{
    counter cnt;
    vb_root r;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_x2p1, &cnt, -1.0, 1.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_NO_SIGN_CHANGE);
    assert_int_equal(r.status, VB_ERR_NO_SIGN_CHANGE);
    VB_ASSERT_CLOSE(r.fa, 2.0, 0.0, 0.0, "fa = f(-1) = 2");
    VB_ASSERT_CLOSE(r.fb, 2.0, 0.0, 0.0, "fb = f(1) = 2");
    VB_ASSERT_CLOSE(r.a, -1.0, 0.0, 0.0, "a = the given end");
    VB_ASSERT_CLOSE(r.b, 1.0, 0.0, 0.0, "b = the given end");
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "only the two ends are evaluated");

    /* both negative, unequal: x is the end with the smaller |f| */
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 1.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_NO_SIGN_CHANGE);
    VB_ASSERT_CLOSE(r.fa, -2.0, 0.0, 0.0, "f(0) = -2");
    VB_ASSERT_CLOSE(r.fb, -1.0, 0.0, 0.0, "f(1) = -1");
    VB_ASSERT_CLOSE(r.x, 1.0, 0.0, 0.0, "x = the end closer to a root");
    VB_ASSERT_CLOSE(r.fx, -1.0, 0.0, 0.0, "fx = f(1)");
}

/* NaN inside (0.45, 0.65); the line from (0, -0.55) to (1, 0.45) points to 0.55, inside the hole. */
static double f_nan_hole(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return (x > 0.45 && x < 0.65) ? NAN : x - 0.55;
}
static double f_nan_at_zero(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return x == 0.0 ? NAN : x - 0.5;
}
static double f_inv(void *u, double x, int *fail) /* +inf at 0 */
{
    (void)fail;
    count(u, x);
    return 1.0 / x - 2.0;
}

static void test_nonfinite(void **state)
{
    counter cnt;
    vb_root r;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_nan_hole, &cnt, 0.0, 1.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_NONFINITE);
    assert_int_equal(r.status, VB_ERR_NONFINITE);
    VB_ASSERT_CLOSE((double)cnt.calls, 3.0, 0.0, 0.0, "stops at the first NaN (the 3rd evaluation)");
    VB_ASSERT_CLOSE((double)r.iterations, 3.0, 0.0, 0.0, "iterations counts it");

    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_nan_at_zero, &cnt, 0.0, 1.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_NONFINITE);
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "NaN at an end: no interior evaluation");
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_nan_at_zero, &cnt, 1.0, 0.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_NONFINITE);
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "NaN at the b end: no interior evaluation");
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_inv, &cnt, 0.0, 1.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_NONFINITE);
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "infinite end value: no interior evaluation");
    {
        /* a NaN passed in as a known end value */
        const double fa = NAN, fb = 0.45;
        memset(&cnt, 0, sizeof cnt);
        assert_int_equal(vb_brent(f_nan_hole, &cnt, 0.0, 1.0, &fa, &fb, 1e-12, 0.0, 100, &r), VB_ERR_NONFINITE);
        VB_ASSERT_CLOSE((double)cnt.calls, 0.0, 0.0, 0.0, "given ends are not re-evaluated");
    }
}

/* f reports failure on call number fail_at (1, 2: the ends; 3, 4: interior points). */
static double f_failing(void *u, double x, int *fail)
{
    counter *c = (counter *)u;
    count(u, x);
    if (c->calls == c->fail_at) *fail = c->fail_status;
    return x * x - 2.0;
}

static void test_user_failure(void **state)
{
    int at;
    (void)state;
    for (at = 1; at <= 4; ++at) {
        counter cnt;
        vb_root r;
        memset(&cnt, 0, sizeof cnt);
        cnt.fail_at = at;
        cnt.fail_status = VB_ERR_OUT_OF_DOMAIN;
        /* x^2 - 2 on [0, 2] with xtol 1e-15 needs 10 evaluations, so every failure point is reached */
        assert_int_equal(vb_brent(f_failing, &cnt, 0.0, 2.0, NULL, NULL, 1e-15, 0.0, 100, &r),
                         VB_ERR_OUT_OF_DOMAIN);
        assert_int_equal(r.status, VB_ERR_OUT_OF_DOMAIN);
        VB_ASSERT_CLOSE((double)cnt.calls, (double)at, 0.0, 0.0, "no evaluation after the failing one");
    }
}

static void test_max_iterations(void **state)
{
    counter cnt;
    vb_root r;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, NULL, NULL, 1e-15, 0.0, 4, &r), VB_ERR_MAX_ITERATIONS);
    assert_int_equal(r.status, VB_ERR_MAX_ITERATIONS);
    VB_ASSERT_CLOSE((double)r.iterations, 4.0, 0.0, 0.0, "exactly max_iter evaluations");
    VB_ASSERT_CLOSE((double)cnt.calls, 4.0, 0.0, 0.0, "counter agrees");
    /* the partial result is still a valid bracket of sqrt 2 */
    check_bracket(&r, sqrt(2.0), 2.0, "bracket after 4 evaluations");
}

static void test_ftol(void **state)
{
    static const double ftols[3] = {1e-1, 1e-3, 1e-6};
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        counter cnt;
        vb_root r;
        memset(&cnt, 0, sizeof cnt);
        assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, NULL, NULL, 0.0, ftols[k], 100, &r), VB_OK);
        VB_ASSERT_CLOSE(r.fx, 0.0, 0.0, ftols[k], "stops with |f(x)| <= ftol");
        VB_ASSERT_CLOSE(r.fx, r.x * r.x - 2.0, 0.0, 0.0, "fx = f(x)");
        /* |x - sqrt 2| <= |f| / min|f'| on the bracket [1, 2] where f' >= 2 */
        VB_ASSERT_CLOSE(r.x, sqrt(2.0), 0.0, ftols[k] / 2.0 + 1e-15, "root error bounded by ftol / min f'");
        /* it stops at the first evaluation meeting ftol: every earlier one had |f| > ftol */
        {
            int i;
            assert_true(cnt.calls <= 256);
            for (i = 0; i + 1 < cnt.calls; ++i)
                if (!(fabs(cnt.xs[i] * cnt.xs[i] - 2.0) > ftols[k]))
                    fail_msg("evaluation %d at x = %.17g already met ftol %g", i + 1, cnt.xs[i], ftols[k]);
            VB_ASSERT_CLOSE(cnt.xs[cnt.calls - 1], r.x, 0.0, 0.0, "x is the evaluation that met ftol");
        }
        /* the early stop saves work over the full run (10 evaluations to xtol = 0) */
        VB_ASSERT_CLOSE((double)r.iterations, 0.0, 0.0, 9.0, "ftol stops before full convergence");
    }
}

static void test_known_end_values(void **state)
{
    counter cnt, ref;
    vb_root r, rr;
    const double fa = -2.0, fb = 2.0; /* f(0), f(2) for x^2 - 2 */
    int i;
    (void)state;
    memset(&ref, 0, sizeof ref);
    assert_int_equal(vb_brent(f_sqrt2, &ref, 0.0, 2.0, NULL, NULL, 1e-15, 0.0, 100, &rr), VB_OK);
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, &fa, &fb, 1e-15, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE((double)cnt.calls, (double)ref.calls - 2.0, 0.0, 0.0, "both ends given: 2 calls saved");
    VB_ASSERT_CLOSE((double)r.iterations, (double)cnt.calls, 0.0, 0.0, "iterations counts real calls only");
    for (i = 0; i < cnt.calls && i < 256; ++i)
        if (cnt.xs[i] == 0.0 || cnt.xs[i] == 2.0) fail_msg("end point %g evaluated although given", cnt.xs[i]);
    VB_ASSERT_CLOSE(r.x, rr.x, 0.0, 0.0, "same iterates as with evaluated ends");
    VB_ASSERT_CLOSE(r.x, sqrt(2.0), 0.0, 1e-14, "sqrt 2");

    /* only fa given: b is evaluated, a is not */
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, &fa, NULL, 1e-15, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE((double)cnt.calls, (double)ref.calls - 1.0, 0.0, 0.0, "fa given: 1 call saved");
    VB_ASSERT_CLOSE(cnt.xs[0], 2.0, 0.0, 0.0, "first call is at b");
    /* only fb given */
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, NULL, &fb, 1e-15, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE((double)cnt.calls, (double)ref.calls - 1.0, 0.0, 0.0, "fb given: 1 call saved");
    VB_ASSERT_CLOSE(cnt.xs[0], 0.0, 0.0, 0.0, "first call is at a");
}

/* A known end value of exactly 0 is a root: returned at once. */
static void test_given_zero_end(void **state)
{
    counter cnt;
    vb_root r;
    const double zero = 0.0;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 1.0, 5.0, &zero, NULL, 1e-12, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 1.0, 0.0, 0.0, "fa = 0 given: x = a");
    VB_ASSERT_CLOSE(r.fx, 0.0, 0.0, 0.0, "fx = 0");
    VB_ASSERT_CLOSE((double)cnt.calls, 1.0, 0.0, 0.0, "only b evaluated");
}

static double f_x2m4(void *u, double x, int *fail) /* exact roots +-2 */
{
    (void)fail;
    count(u, x);
    return x * x - 4.0;
}

static void test_endpoint_root_exact(void **state)
{
    counter cnt;
    vb_root r;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_x2m4, &cnt, 2.0, 5.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 2.0, 0.0, 0.0, "a = 2 is a root: returned exactly");
    VB_ASSERT_CLOSE(r.fx, 0.0, 0.0, 0.0, "fx = 0");
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "no interior evaluation");
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_x2m4, &cnt, 0.0, 2.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 2.0, 0.0, 0.0, "b = 2 is a root: returned exactly");
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "no interior evaluation");
    /* a root at an end with the same sign elsewhere is still a root, not a no-sign-change */
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_x2m4, &cnt, -2.0, 0.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, -2.0, 0.0, 0.0, "a = -2 is a root");
}

/* -x (x + 1): at x = 0 this is (-0) * 1 = -0.0, and f(1) = -2 has the same sign bit. */
static double f_negzero(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return (-x) * (x + 1.0);
}
/* 0.5 - x evaluated as -(x - 0.5): -0.0 at x = 0.5, which the first secant step hits exactly. */
static double f_negzero_mid(void *u, double x, int *fail)
{
    (void)fail;
    count(u, x);
    return -(x - 0.5);
}

static void test_negative_zero(void **state)
{
    counter cnt;
    vb_root r;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_true(signbit(f_negzero(NULL, 0.0, NULL)) != 0); /* the test really feeds -0.0 */
    assert_int_equal(vb_brent(f_negzero, &cnt, 0.0, 1.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 0.0, 0.0, 0.0, "f(a) = -0.0 is a root at a = 0");
    VB_ASSERT_CLOSE(r.fa, 0.0, 0.0, 0.0, "fa == 0");
    VB_ASSERT_CLOSE(r.fx, 0.0, 0.0, 0.0, "fx == 0");
    VB_ASSERT_CLOSE((double)cnt.calls, 2.0, 0.0, 0.0, "no interior evaluation");

    /* -0.0 at b, +0.0 cannot arise from (-x)(x+1) at b = 0 with a = -0.5 (f(-0.5) = 0.25 > 0) */
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_negzero, &cnt, -0.5, 0.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 0.0, 0.0, 0.0, "f(b) = -0.0 is a root at b = 0");
    VB_ASSERT_CLOSE(r.fb, 0.0, 0.0, 0.0, "fb == 0");

    /* -0.0 reached inside: stops there with VB_OK */
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(f_negzero_mid, &cnt, 0.0, 1.0, NULL, NULL, 1e-15, 0.0, 100, &r), VB_OK);
    VB_ASSERT_CLOSE(r.x, 0.5, 0.0, 0.0, "interior -0.0 at 0.5 is the root");
    VB_ASSERT_CLOSE(r.fx, 0.0, 0.0, 0.0, "fx == 0");
    check_bracket(&r, 0.5, 1.0, "bracket around an interior -0.0");
}

static void test_invalid_arguments(void **state)
{
    counter cnt;
    vb_root r;
    (void)state;
    memset(&cnt, 0, sizeof cnt);
    assert_int_equal(vb_brent(NULL, &cnt, 0.0, 2.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(r.status, VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, NAN, 2.0, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, NAN, NULL, NULL, 1e-12, 0.0, 100, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, -INFINITY, 2.0, NULL, NULL, 1e-12, 0.0, 100, &r),
                     VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, INFINITY, NULL, NULL, 1e-12, 0.0, 100, &r),
                     VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, NULL, NULL, 1e-12, 0.0, 0, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, NULL, NULL, 1e-12, 0.0, -5, &r), VB_ERR_INVALID_ARGUMENT);
    VB_ASSERT_CLOSE((double)cnt.calls, 0.0, 0.0, 0.0, "invalid arguments: f never called");
    /* a NULL result pointer is allowed */
    assert_int_equal(vb_brent(f_sqrt2, &cnt, 0.0, 2.0, NULL, NULL, 1e-15, 0.0, 100, NULL), VB_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_roots),
        cmocka_unit_test(test_multiple_root),
        cmocka_unit_test(test_no_sign_change),
        cmocka_unit_test(test_nonfinite),
        cmocka_unit_test(test_user_failure),
        cmocka_unit_test(test_max_iterations),
        cmocka_unit_test(test_ftol),
        cmocka_unit_test(test_known_end_values),
        cmocka_unit_test(test_given_zero_end),
        cmocka_unit_test(test_endpoint_root_exact),
        cmocka_unit_test(test_negative_zero),
        cmocka_unit_test(test_invalid_arguments),
    };
    return cmocka_run_group_tests_name("brent", tests, NULL, NULL);
}
