/* The exact sinusoidal base and the tabulated energy input (docs/sine_base.md).
   - <Delta v^2>(c) on the sine base against a direct event-driven Monte-Carlo simulation of one grain meeting
     A0 sin(omega t + phi0) (independent code: conservative-advancement contact search, its own collapse test),
     at several (c, e_b), within 4.5 standard errors;
   - the limits derived in docs/sine_base.md: one impact for c >= (2+e) sqrt2 V/e (and already where the
     quadrature finds one), 8 V^2 for e_b = 1, the slow-grain asymptote D ~ 2 pi (1+e)^2 kappa;
   - the scaling I_e*(T, V) = V^4 G(T/V^2) for Warr-Huntley, to round-off;
   - the tables: measured worst error <= 1e-9 (WH against the closed form over its whole domain and over the
     solver's (T0*, V*) range; the sine against the rule it interpolates), the closed forms outside the
     domain, the critical temperature (also above the domain for e_b next to 1), the table check. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"
#include <stdint.h>

static const double PI = 3.14159265358979323846;

/* ==================================================================================================
   Event-driven simulation in units U = A0 omega = 1, omega = 1, A0 = 1. The grain starts level with the
   crest (x = 1) moving at -kappa when the base phase is phi0, uniform: uniform arrival times, so the
   first contact is weighted by the approach speed and the shadowed phases (kappa < 1) are excluded
   automatically. No gravity: x(t) = x + v t between impacts. The next contact is found by conservative
   advancement: with g = x - sin(t + phi0) >= 0, g' = v - cos(t + phi0) and |g''| <= 1, no contact can occur
   before h = g' + sqrt(g'^2 + 2 g), so stepping by h never skips one and converges quadratically onto a
   crossing. An impact (g <= 1e-12, approaching) sets v = u - e (v - u). A grain that meets the
   accelerating base (sin < 0) with relative speed below 1e-7 has collapsed onto it (the next ~150 bounces
   would take < 1e-6 of a period): it rides to phase 0 mod 2 pi, where the base stops accelerating, and
   leaves at the base's velocity 1. Escape: v >= 1, or rising above the crest.
   ================================================================================================== */
static int sim_one(double kappa, double e, double phi0, double *vout)
{
    double t = 0.0, x = 1.0, v = -kappa;
    long step;
    for (step = 0; step < 4000000; ++step) {
        double ph = t + phi0, g = x - sin(ph), gp = v - cos(ph), h;
        if (v >= 1.0 || (v > 0.0 && x > 1.0)) {
            *vout = v;
            return 0;
        }
        if (g <= 1e-12 && gp < 0.0) {
            double u = cos(ph), rel = u - v;
            if (rel < 1e-7 && sin(ph) < 0.0) {
                *vout = 1.0;
                return 0;
            }
            v = u + e * rel;
            continue;
        }
        if (g < 0.0) g = 0.0;
        h = gp + sqrt(gp * gp + 2.0 * g);
        if (h < 1e-13) h = 1e-13; /* separating from a contact with a near-zero relative speed */
        x += v * h;
        t += h;
    }
    return 1; /* did not finish */
}

/* Mean of v_f^2 - kappa^2 over n random phases, and its standard error. */
static double sim_mean(double kappa, double e, long n, uint64_t *seed, double *se)
{
    double s = 0.0, s2 = 0.0, m;
    long i;
    for (i = 0; i < n; ++i) {
        double vf = 0.0, d;
        assert_int_equal(sim_one(kappa, e, 2.0 * PI * vb_test_splitmix(seed), &vf), 0);
        d = vf * vf - kappa * kappa;
        s += d;
        s2 += d * d;
    }
    m = s / n;
    *se = sqrt((s2 / n - m * m) / (n - 1));
    return m;
}

/* Points across the regimes: shadowed slow grains (0.3, 0.7), the double-bounce band, the collapse band at
   kappa ~ 1 (e = 0.91 and, wider, e = 0.5), multi-impact chains at 1.2-2, and e = 1 (no collapse). */
static void test_sine_vs_event_driven(void **state)
{
    static const double pts[][2] = {{0.3, 0.91}, {0.7, 0.91}, {0.98, 0.91}, {1.0, 0.91}, {1.2, 0.91}, {2.0, 0.91},
                                    {0.7, 0.5},  {1.0, 0.5},  {1.5, 0.5},  {0.6, 1.0},  {1.6, 1.0}};
    uint64_t seed = 12345;
    int i;
    (void)state;
    for (i = 0; i < (int)(sizeof pts / sizeof pts[0]); ++i) {
        double kappa = pts[i][0], e = pts[i][1], se;
        double mc = sim_mean(kappa, e, 200000, &seed, &se);
        /* V = 1/sqrt2 makes U = 1: vb_sine_delta_v2(kappa, ...) is D(kappa) */
        double d = vb_sine_delta_v2(kappa, 1.0 / sqrt(2.0), e);
        printf("    kappa %.2f e %.2f: quadrature %.9f  simulation %.6f +- %.6f  (%+.2f sigma)\n", kappa, e, d, mc, se,
               (d - mc) / se);
        VB_ASSERT_CLOSE(d, mc, 0.0, 4.5 * se, "event-driven simulation, 2e5 trials, 4.5 standard errors");
    }
}

/* One impact: v1 = e c + (1+e) u with u = U cos(phase), weighted by (c + u)/c: <Delta v^2> = (e^2-1) c^2 +
   (1+e)(1+3e) <u^2> + (1+e)^2 <u^3>/c, <u^2> = V^2, <u^3> = 0. It holds at every phase once v1 >= U for the
   slowest exit, c >= (2+e) U/e (closed form there); below that the quadrature must find it wherever no chain
   re-impacts, e.g. kappa = 2.5 for e = 0.91 (the last double bounce ends near kappa = 2.35). */
static void test_sine_single_impact(void **state)
{
    double V = 0.8, U = sqrt(2.0) * V, e = 0.91, c;
    (void)state;
    c = 2.5 * U;
    VB_ASSERT_CLOSE(vb_sine_delta_v2(c, V, e), (e * e - 1.0) * c * c + (1.0 + e) * (1.0 + 3.0 * e) * V * V, 1e-12, 0,
                    "phase quadrature of a one-impact kappa: only round-off");
    c = 5.0 * U;
    VB_ASSERT_CLOSE(vb_sine_delta_v2(c, V, e), (e * e - 1.0) * c * c + (1.0 + e) * (1.0 + 3.0 * e) * V * V, 1e-14, 0,
                    "closed form beyond (2+e) U/e");
    /* e_b = 1: 8 V^2 exactly for c >= 3 U (and at kappa 2.9 the quadrature, one impact there too) */
    VB_ASSERT_CLOSE(vb_sine_delta_v2(3.5 * U, V, 1.0), 8.0 * V * V, 1e-14, 0, "elastic, one impact");
    VB_ASSERT_CLOSE(vb_sine_delta_v2(2.9 * U, V, 1.0), 8.0 * V * V, 1e-12, 0, "elastic, quadrature, one impact");
    /* motionless base */
    VB_ASSERT_CLOSE(vb_sine_delta_v2(1.3, 0.0, 0.7), (0.49 - 1.0) * 1.69, 1e-15, 0, "V = 0: one bounce");
}

/* Slow grains meet the base near its crest, where its speed is |u| ~ sqrt(4 pi kappa) U at most: averaged
   with the approach weight, <u^2> = 2 pi kappa U^2 and D -> 2 pi (1+e)^2 kappa; the next correction is
   O(sqrt kappa) (1e-3 at kappa = 1e-6, measured 6e-4). */
static void test_sine_slow_grains(void **state)
{
    double e = 0.91, k = 1e-6, a = 2.0 * PI * (1.0 + e) * (1.0 + e) * k;
    (void)state;
    VB_ASSERT_CLOSE(vb_sine_delta_v2(k, 1.0 / sqrt(2.0), e), a, 2e-3, 0, "small-kappa asymptote, O(sqrt kappa)");
}

/* The exit map itself: a grain faster than the base's slowest exit needs one impact at any phase. */
static void test_sine_exit_speed(void **state)
{
    int n;
    double V = 1.0, U = sqrt(2.0), e = 0.8, c = 4.0, ph = 1.1;
    (void)state;
    VB_ASSERT_CLOSE(vb_sine_exit_speed(c, V, e, ph, &n), e * c + (1.0 + e) * U * cos(ph), 1e-15, 0, "v1 = e c + (1+e) u");
    assert_int_equal(n, 1);
    /* kappa = 1 at phase 3.2 (base near its fastest descent): inside the collapse band [2.97, 3.53] of
       e = 0.91: the chain collapses, rides, leaves at U */
    VB_ASSERT_CLOSE(vb_sine_exit_speed(U, V, 0.91, 3.2, &n), U, 1e-15, 0, "collapse: leaves at the peak velocity");
    assert_int_equal(n, -1);
}

/* I_e*(T, V) = V^4 G(T/V^2): Warr-Huntley's closed form obeys it to round-off. */
static void test_scaling_wh(void **state)
{
    uint64_t seed = 7;
    double worst = 0.0;
    int i;
    (void)state;
    for (i = 0; i < 20000; ++i) {
        double V = 0.05 * pow(400.0, vb_test_splitmix(&seed)), th = 1e-8 * pow(1e12, vb_test_splitmix(&seed)),
               e = 0.05 + 0.95 * vb_test_splitmix(&seed);
        double a = vb_ie_warr_huntley(th * V * V, V, e), b = V * V * V * V * vb_ie_warr_huntley(th, 1.0, e);
        double scale = 2.0 * (1.0 + e) * (1.0 + e) * th + 4.0 * (1.0 - e * e) * th * th;
        double r = fabs(a - b) / (V * V * V * V * fmax(fabs(b / (V * V * V * V)), 0.1 * scale));
        if (r > worst) worst = r;
    }
    printf("    WH scaling: worst relative difference %.2e\n", worst);
    assert_true(worst <= 1e-13);
}

static double err_metric(const vb_ie_table *t, double th, double exact)
{
    double loss = 4.0 * (1.0 - t->e_b * t->e_b) * th * th, r = sqrt(th), sig;
    if (t->kind == VB_IE_SINE)
        sig = 4.0 * PI * sqrt(PI) * (1.0 + t->e_b) * (1.0 + t->e_b) * th * r / (1.0 + r) + loss;
    else
        sig = 2.0 * (1.0 + t->e_b) * (1.0 + t->e_b) * th + loss;
    return fabs(vb_ie_table_G(t, th) - exact) / fmax(fabs(exact), 0.1 * sig);
}

/* The WH table against the closed form: 1e5 log-uniform theta over the domain, for several e_b; then the
   (T0*, V*) range the solver uses, T0* in [1e-9 T_crit, T_crit], V* in [0.05, 20], through vb_ie_table_eval. */
static void test_wh_table(void **state)
{
    static const double es[] = {0.05, 0.5, 0.91, 0.99, 1.0};
    static vb_ie_table t;
    uint64_t seed = 99;
    int k, i;
    (void)state;
    for (k = 0; k < (int)(sizeof es / sizeof es[0]); ++k) {
        double worst = 0.0, worst_tv = 0.0, e = es[k], Tc;
        assert_int_equal(vb_ie_table_init(&t, VB_IE_WARR_HUNTLEY, e), VB_OK);
        assert_true(t.max_err <= 1e-9);
        for (i = 0; i < 100000; ++i) {
            double th = VB_IE_TABLE_THETA_LO * pow(VB_IE_TABLE_THETA_HI / VB_IE_TABLE_THETA_LO, vb_test_splitmix(&seed));
            double r = err_metric(&t, th, vb_ie_warr_huntley(th, 1.0, e));
            if (!(r <= worst)) worst = r;
        }
        Tc = e < 1.0 ? vb_ie_table_critical_T(&t, 1.0) : 1e6;
        for (i = 0; i < 20000; ++i) {
            double V = 0.05 * pow(400.0, vb_test_splitmix(&seed)), T = Tc * V * V * pow(1e-9, vb_test_splitmix(&seed));
            double ex = vb_ie_warr_huntley(T, V, e), tb = vb_ie_table_eval(&t, T, V);
            double sc = V * V * V * V * (2.0 * (1.0 + e) * (1.0 + e) * T / (V * V) + 4.0 * (1.0 - e * e) * T * T / (V * V * V * V));
            double r = fabs(tb - ex) / fmax(fabs(ex), 0.1 * sc);
            if (!(r <= worst_tv)) worst_tv = r;
        }
        printf("    WH table e_b %.2f: max_err at build %.2e, over the domain %.2e, over the solver's (T0, V) %.2e, "
               "theta_crit %.10g\n", e, t.max_err, worst, worst_tv, t.theta_crit);
        assert_true(worst <= 1e-9);
        assert_true(worst_tv <= 1e-9);
        /* outside the domain: exactly the closed form */
        assert_true(vb_ie_table_eval(&t, 1e-14, 1.0) == vb_ie_warr_huntley(1e-14, 1.0, e));
        assert_true(vb_ie_table_eval(&t, 2e9 * 4.0, 2.0) == vb_ie_warr_huntley(2e9 * 4.0, 2.0, e));
        assert_true(vb_ie_table_eval(&t, 3.0, 0.0) == vb_ie_warr_huntley(3.0, 0.0, e));
        if (e < 1.0) { /* the sign change: the exact input straddles theta_crit */
            assert_true(vb_ie_warr_huntley(t.theta_crit * (1.0 - 1e-8), 1.0, e) > 0.0);
            assert_true(vb_ie_warr_huntley(t.theta_crit * (1.0 + 1e-8), 1.0, e) < 0.0);
        } else {
            assert_true(!isfinite(t.theta_crit));
        }
    }
    assert_int_equal(vb_ie_table_init(&t, VB_IE_WARR_HUNTLEY, 0.0), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_ie_table_init(&t, VB_IE_WARR_HUNTLEY, 1.5), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_ie_table_init(NULL, VB_IE_WARR_HUNTLEY, 0.5), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_ie_table_init(&t, (vb_ie_kind)7, 0.5), VB_ERR_INVALID_ARGUMENT);
}

/* The sine table against the rule it interpolates (the same D at the rule's nodes, computed once here),
   at 20000 log-uniform theta; and two direct vb_ie_sine calls. */
static void test_sine_table(void **state)
{
    static vb_ie_table t;
    static double D[VB__SINE_MAX_NODES];
    vb__sine_rule R;
    uint64_t seed = 5;
    double e = 0.91, worst = 0.0;
    int i;
    (void)state;
    assert_int_equal(vb_ie_table_init(&t, VB_IE_SINE, e), VB_OK);
    assert_true(t.max_err <= 1e-9);
    vb__sine_rule_init(&R, e);
    for (i = 0; i < R.n; ++i) {
        double x, wx;
        vb__sine_rule_node(&R, i, &x, &wx);
        D[i] = vb__sine_D(x, e);
    }
    for (i = 0; i < 20000; ++i) {
        double th = VB_IE_TABLE_THETA_LO * pow(VB_IE_TABLE_THETA_HI / VB_IE_TABLE_THETA_LO, vb_test_splitmix(&seed));
        double r = err_metric(&t, th, 4.0 * vb__sine_Ghat(&R, 0.5 * th, D));
        if (!(r <= worst)) worst = r;
    }
    printf("    sine table e_b 0.91: max_err at build %.2e, against its rule at 2e4 theta %.2e, theta_crit %.10g\n",
           t.max_err, worst, t.theta_crit);
    assert_true(worst <= 1e-9);
    /* the public exact evaluation is that rule (T* = 2, V* = 1.142: theta = 1.53) */
    VB_ASSERT_CLOSE(vb_ie_table_eval(&t, 2.0, 1.142), vb_ie_sine(2.0, 1.142, e), 1e-9, 0, "table vs vb_ie_sine");
    /* the motionless base and the sign change */
    VB_ASSERT_CLOSE(vb_ie_sine(2.0, 0.0, e), -4.0 * (1.0 - e * e) * 4.0, 1e-15, 0, "V = 0");
    assert_true(vb_ie_table_G(&t, t.theta_crit * (1.0 - 1e-6)) > 0.0);
    assert_true(vb_ie_table_G(&t, t.theta_crit * (1.0 + 1e-6)) < 0.0);
    /* slow-grain asymptote of I_e*: G -> 4 pi^(3/2) (1+e)^2 theta^(3/2); D's O(sqrt kappa) correction with
       kappa ~ sqrt theta makes it O(theta^(1/4)) = 3e-3 at theta = 1e-10 (measured 1.3e-3) */
    VB_ASSERT_CLOSE(vb_ie_table_G(&t, 1e-10), 4.0 * PI * sqrt(PI) * (1.0 + e) * (1.0 + e) * 1e-15, 3e-3, 0,
                    "small theta, O(theta^(1/4)) correction");
    /* outside the domain the table evaluates the same rule in closed form: above from its moments, below
       from its interpolant. Tolerance 1e-13: the two differ by the order of summation only (measured
       <= 1.5e-15); the far form's dropped term is below 1e-16 there. */
    {
        static const double th_out[6] = {1.0000001e9, 3e9, 1e12, 1e30, 0.9999999e-12, 1e-16};
        for (i = 0; i < 6; ++i) {
            double rule = 4.0 * vb__sine_Ghat(&R, 0.5 * th_out[i], D);
            VB_ASSERT_CLOSE(vb_ie_table_G(&t, th_out[i]), rule, 1e-13, 0, "outside the domain: the rule in closed form");
            VB_ASSERT_CLOSE(vb_ie_table_eval(&t, th_out[i] * 1e-6, 1e-3), 1e-12 * rule, 1e-13, 0, "eval = V^4 G(T/V^2)");
        }
        /* powers of V that over- or underflow on their own: I_e* = 8 V^2 T + ... and 16 V T^(3/2) J */
        assert_true(isfinite(vb_ie_table_eval(&t, 1.0, 1e-200)) && vb_ie_table_eval(&t, 1.0, 1e-200) < 0.0);
        assert_true(isfinite(vb_ie_table_eval(&t, 1e-200, 1.0)) && vb_ie_table_eval(&t, 1e-200, 1.0) > 0.0);
    }
}

/* e_b next to 1: the sign change above the domain is found on the closed form (e_b = 1 - 1e-12: theta_crit
   ~2e12, where 4 (1 - e_b^2) theta^2 overtakes the gain ~16 theta); none for e_b = 1, whose input stays
   positive and ~16 theta (twice the elastic single-impact gain 8 V^2 T of a slow base) at any theta. */
static void test_sine_table_elastic_base(void **state)
{
    static vb_ie_table t;
    double th;
    (void)state;
    assert_int_equal(vb_ie_table_init(&t, VB_IE_SINE, 1.0 - 1e-12), VB_OK);
    assert_int_equal(vb_ie_table_check(&t), VB_OK);
    assert_true(t.theta_crit > VB_IE_TABLE_THETA_HI && isfinite(t.theta_crit));
    VB_ASSERT_CLOSE(t.theta_crit, 16.0 / (4.0 * (1.0 - (1.0 - 1e-12) * (1.0 - 1e-12))), 1e-3, 0,
                    "theta_crit ~ 16/(4 (1 - e^2)) (gain 16 theta against the loss)");
    assert_true(vb_ie_table_G(&t, t.theta_crit * (1.0 - 1e-9)) > 0.0);
    assert_true(vb_ie_table_G(&t, t.theta_crit * (1.0 + 1e-9)) < 0.0);
    assert_int_equal(vb_ie_table_init(&t, VB_IE_SINE, 1.0), VB_OK);
    assert_int_equal(vb_ie_table_check(&t), VB_OK);
    assert_true(!isfinite(t.theta_crit));
    for (th = 1e10; th < 1e300; th *= 1e10) /* 16 theta + O(1): the mean gain of the elastic base */
        VB_ASSERT_CLOSE(vb_ie_table_G(&t, th), 16.0 * th, 1e-8, 0, "e_b = 1, theta >> 1: 16 theta");
    /* a bed that asks the table for theta ~1e13 at every shot (V* 4e-4: each lookup used to be a 0.5 s rule
       evaluation, 160 s a solve): it ends as its Warr-Huntley twin does, with the same few shots' work */
    {
        vb_params p = vb_params_default();
        vb_result a, b;
        int sa, sb;
        p.N = 0.863;
        p.R = 21.24;
        p.V = 0.000394;
        p.e = 0.514;
        p.e_w = p.e_b = 1.0;
        p.flux = VB_FLUX_FOURIER_NOG0;
        p.top = VB_TOP_KNUDSEN_V;
        p.rtol = 0.0111;
        sa = vb_solve(&p, &a, NULL);
        p.input = VB_INPUT_SINE;
        p.ie_table = &t;
        sb = vb_solve(&p, &b, NULL);
        assert_int_equal(sb, sa);
        assert_true(b.work.n_shots <= 2 * a.work.n_shots + 10);
    }
}

/* A nearly plastic base, e_b = 1e-4: its one-impact threshold x_tail = 2e4 puts the moments' reach at
   theta = 20 x_tail^2 = 8e9, beyond the domain; the build passes its own check, and above the domain the
   table gives the rule (vb_ie_sine) to 1e-13, at 2e9 (the rule itself) and 1e10 (the moments). A base
   so fast that V^4 overflows gives -infinity (the loss dominates), as the rule does, not NaN. */
static void test_sine_table_plastic_base(void **state)
{
    static vb_ie_table t;
    double e = 1e-4;
    (void)state;
    assert_int_equal(vb_ie_table_init(&t, VB_IE_SINE, e), VB_OK);
    assert_int_equal(vb_ie_table_check(&t), VB_OK);
    VB_ASSERT_CLOSE(vb_ie_table_G(&t, 2e9), vb_ie_sine(2e9, 1.0, e), 1e-13, 0, "between the domain and the moments");
    VB_ASSERT_CLOSE(vb_ie_table_G(&t, 1e10), vb_ie_sine(1e10, 1.0, e), 1e-13, 0, "the moments");
    assert_true(vb_ie_table_eval(&t, 2e209, 1e100) == -HUGE_VAL);
}

/* vb_ie_table_check: the tables a build makes pass; each field a file could carry wrong fails it, and the
   solver refuses a table whose grid is wrong (the arithmetic a lookup rests on). */
static void test_table_check(void **state)
{
    static vb_ie_table good, t;
    vb_params p = vb_paper_params();
    vb_result r;
    (void)state;
    assert_int_equal(vb_ie_table_init(&good, VB_IE_WARR_HUNTLEY, 0.91), VB_OK);
    assert_int_equal(vb_ie_table_check(&good), VB_OK);
    assert_int_equal(vb_ie_table_check(NULL), VB_ERR_INVALID_ARGUMENT);
#define VB_CORRUPT(stmt)                                                            \
    do {                                                                            \
        t = good;                                                                   \
        stmt;                                                                       \
        assert_int_equal(vb_ie_table_check(&t), VB_ERR_INVALID_ARGUMENT);           \
    } while (0)
    VB_CORRUPT(t.kind = 7);
    VB_CORRUPT(t.e_b = 1.5);
    VB_CORRUPT(t.e_b = 0.9);             /* coefficients of another e_b */
    VB_CORRUPT(t.u_lo = NAN);
    VB_CORRUPT(t.inv_du *= 1.0 + 1e-9);
    VB_CORRUPT(t.coef[17][3] = NAN);
    VB_CORRUPT(t.coef[17][3] += 1e-7);   /* breaks both the closed form and the pieces' continuity */
    VB_CORRUPT(t.coef[0][0] = 1e200);
    VB_CORRUPT(t.theta_crit *= 1.001);
    VB_CORRUPT(t.theta_crit = HUGE_VAL);
    VB_CORRUPT(t.max_err = NAN);
    VB_CORRUPT(t.max_err = 0.5);
    VB_CORRUPT(t.build_s = INFINITY);
    VB_CORRUPT(t.near_ok = 2);
    VB_CORRUPT(t.far_m[1] = 1.0);        /* WH has no moments */
#undef VB_CORRUPT
    p.input = VB_INPUT_WH_TABLE;
    p.ie_table = &t;
    t = good;
    t.inv_du = NAN;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_INVALID_ARGUMENT);
    t = good;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
}

/* The rule's interpolant of D below x = 1/4 against the phase quadrature it replaces, at nodes other than
   its own check nodes, for e_b from 0.1 to 1. Tolerance 1e-10 relative (VB__SINE_T_TOL): the interpolant's
   coefficients reach the quadrature's own noise (~1e-12) well before its degree, so a deviation of 1e-10
   means D/x is not smooth in t there and the build must fall back to the quadrature at every node. */
static void test_sine_small_interpolant(void **state)
{
    static const double es[4] = {0.1, 0.5, 0.91, 1.0};
    static const int nodes[5] = {3, 111, 333, 555, 777}; /* spread over t = 2^-22 .. 1/2, none a check node */
    int k, j;
    (void)state;
    for (k = 0; k < 4; ++k) {
        vb__sine_rule R;
        double worst = 0.0;
        vb__sine_rule_init(&R, es[k]);
        assert_true(R.t_ok);
        assert_true(R.t_err <= VB__SINE_T_TOL);
        for (j = 0; j < 5; ++j) {
            double x, wx, d, r;
            vb__sine_rule_node(&R, nodes[j], &x, &wx);
            d = vb__sine_D(x, es[k]);
            r = fabs(vb__sine_node_D(&R, nodes[j], x) - d) / d;
            if (!(r <= worst)) worst = r;
        }
        printf("    small-x interpolant e_b %.2f: check %.2e, other nodes %.2e\n", es[k], R.t_err, worst);
        assert_true(worst <= VB__SINE_T_TOL);
    }
}

/* The solver takes a table in place of the exact evaluation: Table 1 with the WH table agrees with exact WH
   to 1e-8 relative (the table's error is ~1e-14; the rest is the solve's own variation, far below rtol). A
   table of the wrong kind or e_b is refused. */
static void test_table1_with_tables(void **state)
{
    static const double V[3] = {0.740, 1.142, 1.544};
    static vb_ie_table wh;
    int i;
    (void)state;
    assert_int_equal(vb_ie_table_init(&wh, VB_IE_WARR_HUNTLEY, 0.91), VB_OK);
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_paper_params();
        vb_result a, b;
        p.V = V[i];
        assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
        p.input = VB_INPUT_WH_TABLE;
        p.ie_table = &wh;
        assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
        VB_ASSERT_CLOSE(b.zm, a.zm, 1e-8, 0, "Table 1, WH table vs exact WH");
        VB_ASSERT_CLOSE(b.Tm, a.Tm, 1e-8, 0, "Table 1, WH table vs exact WH");
    }
    {
        vb_params p = vb_paper_params();
        vb_result r;
        p.input = VB_INPUT_WH_TABLE;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_INVALID_ARGUMENT); /* no table */
        p.ie_table = &wh;
        p.e_b = 0.8;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_INVALID_ARGUMENT); /* built for another e_b */
        p.e_b = 0.91;
        p.input = VB_INPUT_SINE;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_INVALID_ARGUMENT); /* a WH table for the sine */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine_exit_speed),
        cmocka_unit_test(test_sine_single_impact),
        cmocka_unit_test(test_sine_slow_grains),
        cmocka_unit_test(test_scaling_wh),
        cmocka_unit_test(test_wh_table),
        cmocka_unit_test(test_sine_small_interpolant),
        cmocka_unit_test(test_sine_table),
        cmocka_unit_test(test_sine_table_elastic_base),
        cmocka_unit_test(test_sine_table_plastic_base),
        cmocka_unit_test(test_table_check),
        cmocka_unit_test(test_table1_with_tables),
        cmocka_unit_test(test_sine_vs_event_driven),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
