/* Energy input at the base (section 3 and docs/model.md §4):
   - <Delta v^2>(c) for the triangular base against a deterministic event-driven simulation of a grain meeting
     a zig-zag base, averaged over a fine uniform grid of arrival phases;
   - I_e* (Warr-Huntley) against brute-force composite Gauss-Legendre quadrature of its defining integral;
   - the limits the notes state (V = 0, and e_b = 1 with T >> V^2), Richman, Kumaran, the checked dispatcher,
     and the base flux (3.1). */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

static const double PI = 3.14159265358979323846;
static const double EPS = 2.220446049250313e-16;

/* ==================================================================================================
   Event-driven simulation. Base period 1 (the result is scale-free without gravity), base height
   z_b(u) = V frac(u) on the rising half frac(u) < 1/2, V (1 - frac(u)) on the falling half: velocity +V / -V.
   The grain starts level with the crest, z = V/2, moving at -c, at base time u = phase. A uniform grid of
   phases is a uniform distribution of arrival times, i.e. arrivals weighted by the relative approach speed
   automatically (a segment of slope s is met at a rate proportional to c + s). Gravity is neglected during
   the encounter (period << flight time). Impacts: v' - s = -e_b (v - s). The grain is followed segment by
   segment until it moves up faster than V, or until 6 half-periods pass without an impact (with 0 < v < V
   the gap only grows after a missed rising half-period).
   ================================================================================================== */
static double sim_one(double c, double V, double e, double phase)
{
    double u = phase, z = 0.5 * V, v = -c;
    long j = (long)floor(2.0 * phase), last = j;
    int n = 0;
    while (j <= last + 6 && n < 64) {
        double u0 = 0.5 * (double)j, u1 = 0.5 * (double)(j + 1);
        double us = u > u0 ? u : u0;
        int rising = (j % 2 == 0);
        double s = rising ? V : -V;
        double zb = rising ? V * (us - u0) : V * (0.5 - (us - u0));
        double g = z + v * (us - u) - zb, r = v - s;
        if (r < 0.0) {
            double dt = g > 0.0 ? g / (-r) : 0.0; /* g <= 0 only by round-off at a vertex: impact now */
            if (us + dt <= u1) {
                u = us + dt;
                z = zb + s * dt;
                v = s - e * (v - s);
                ++n;
                last = j;
                if (v >= V) break;
            }
        }
        ++j;
    }
    return v * v - c * c;
}

/* Mean over nph midpoint phases. The outcome is piecewise constant in the phase (each branch's exit speed does
   not depend on where along a segment the impact is), so the midpoint rule errs only in the cells holding a
   jump, by at most |jump|/nph each. *tol = (jumps seen + 1) * (max - min)/nph, plus round-off. */
static double sim_mean(double c, double V, double e, long nph, double *tol)
{
    double sum = 0.0, comp = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL, prev = 0.0, first = 0.0;
    long i, jumps = 0;
    for (i = 0; i < nph; ++i) {
        double d = sim_one(c, V, e, (i + 0.5) / (double)nph);
        double scale = c * c + 4.0 * V * V, y, t;
        if (i == 0) first = d;
        else if (fabs(d - prev) > 1e-12 * scale) ++jumps;
        prev = d;
        y = d - comp; /* Kahan summation: 2e5 terms would otherwise carry ~1e-11 relative round-off */
        t = sum + y;
        comp = (t - sum) - y;
        sum = t;
        if (d < lo) lo = d;
        if (d > hi) hi = d;
    }
    if (fabs(prev - first) > 1e-12 * (c * c + 4.0 * V * V)) ++jumps; /* the grid is periodic */
    *tol = (double)(jumps + 1) * (hi - lo) / (double)nph + 1e-13 * (c * c + 4.0 * V * V);
    return sum / (double)nph;
}

static void test_wh_delta_v2_vs_event_driven(void **state)
{
    static const double Vs[] = {0.5, 2.0};
    static const double es[] = {0.5, 0.91, 1.0};
    const long nph = 200000;
    size_t i, j, k;
    (void)state;
    for (i = 0; i < 2; ++i)
        for (j = 0; j < 3; ++j) {
            double V = Vs[i], e = es[j];
            double c1 = (1.0 + e) * V / e, c2 = (2.0 + e) * V / e;
            /* regimes: c <= V; V < c < c1 (always a double bounce after a falling hit); c1 < c < c2 (double
               bounce with probability P2); c > c2 (single impacts only) */
            double cs[7];
            cs[0] = 0.3 * V;
            cs[1] = 0.95 * V;
            cs[2] = V + 0.4 * (c1 - V);
            cs[3] = c1 + 0.25 * (c2 - c1);
            cs[4] = c1 + 0.8 * (c2 - c1);
            cs[5] = 1.3 * c2;
            cs[6] = 6.0 * c2;
            for (k = 0; k < 7; ++k) {
                double tol, m = sim_mean(cs[k], V, e, nph, &tol);
                VB_ASSERT_CLOSE(vb_wh_delta_v2(cs[k], V, e), m, 0, tol,
                                "event-driven mean over 2e5 phases: midpoint error <= jumps*range/nph");
            }
        }
}

/* <Delta v^2>(c) of docs/model.md typed branch by branch, as a second, exact (round-off) check */
static double notes_delta_v2(double c, double V, double e)
{
    double up = e * c + (1.0 + e) * V, v1, P2, v2, fall;
    if (c <= V) return up * up - c * c;
    v1 = e * c - (1.0 + e) * V;
    if (v1 >= V) {
        fall = v1 * v1 - c * c;
    } else {
        P2 = v1 <= 0.0 ? 1.0 : (V - v1) / (V + v1);
        v2 = -e * v1 + (1.0 + e) * V;
        fall = P2 * (v2 * v2 - c * c) + (1.0 - P2) * (v1 * v1 - c * c);
    }
    return (c + V) / (2.0 * c) * (up * up - c * c) + (c - V) / (2.0 * c) * fall;
}

static void test_wh_delta_v2_vs_notes(void **state)
{
    static const double Vs[] = {0.1, 1.0, 3.0};
    static const double es[] = {0.3, 0.5, 0.91, 1.0};
    size_t i, j;
    int k;
    (void)state;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 4; ++j)
            for (k = 1; k <= 400; ++k) {
                double V = Vs[i], e = es[j], c = k * 0.025 * (2.0 + e) * V / e; /* to 10 c2 */
                double scale = c * c + 4.0 * V * V;
                VB_ASSERT_CLOSE(vb_wh_delta_v2(c, V, e), notes_delta_v2(c, V, e), 0, 64 * EPS * scale,
                                "docs/model.md branches typed again: round-off relative to c^2 + (2V)^2");
            }
}

/* ==================================================================================================
   Brute-force I_e* = 2 integral_0^inf c exp(-c^2/(2T)) <Dv^2>(c) dc: composite 20-point Gauss-Legendre
   (nodes by Newton on the Legendre recurrence), pieces split at the kinks V, (1+e)V/e, (2+e)V/e, truncated at
   V + 40 sqrt(T) (tail ~ exp(-800)), panels of width <= sqrt(T)/q. The integrand is analytic on each piece, so
   the rule converges geometrically; the test checks its own accuracy by comparing q and 2q.
   ================================================================================================== */
#define NGL 20
static double gl_x[NGL], gl_w[NGL];
static void gl_init(void)
{
    int i, k;
    for (i = 0; i < NGL; ++i) {
        double x = cos(PI * (i + 0.75) / (NGL + 0.5)), dp = 1.0;
        for (k = 0; k < 100; ++k) {
            double p0 = 1.0, p1 = x, dx;
            int n;
            for (n = 2; n <= NGL; ++n) {
                double p2 = ((2.0 * n - 1.0) * x * p1 - (n - 1.0) * p0) / n;
                p0 = p1;
                p1 = p2;
            }
            dp = NGL * (x * p1 - p0) / (x * x - 1.0);
            dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16) break;
        }
        gl_x[i] = x;
        gl_w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
}

/* *abs_integral: 2 int |integrand|, the scale of cancellation in I. *roundoff: 2 int c exp() 16 eps
   ((e c + a)^2 + c^2), a worst-case budget for evaluating <Dv^2> as differences of squares of size c^2 (for
   e_b = 1 and c >> V it returns ~8 V^2 from terms ~c^2, so the integrand itself is only good to ~eps c^2). */
static double ref_ie(double T, double V, double e, double q, double *abs_integral, double *roundoff)
{
    double cuts[5], L = V + 40.0 * sqrt(T), h = sqrt(T) / q, sum = 0.0, asum = 0.0, rsum = 0.0;
    double ab = (1.0 + e) * V;
    int n = 0, p;
    cuts[n++] = 0.0;
    if (V > 0.0 && V < L) cuts[n++] = V;
    if ((1.0 + e) * V / e < L) cuts[n++] = (1.0 + e) * V / e;
    if ((2.0 + e) * V / e < L) cuts[n++] = (2.0 + e) * V / e;
    cuts[n++] = L;
    for (p = 0; p + 1 < n; ++p) {
        double a = cuts[p], b = cuts[p + 1];
        long np = (long)ceil((b - a) / h), k;
        double w;
        if (np < 1) np = 1;
        w = (b - a) / np;
        for (k = 0; k < np; ++k) {
            double mid = a + (k + 0.5) * w;
            int i;
            for (i = 0; i < NGL; ++i) {
                double c = mid + 0.5 * w * gl_x[i];
                double g = c * exp(-c * c / (2.0 * T)), f = g * vb_wh_delta_v2(c, V, e);
                sum += 0.5 * w * gl_w[i] * f;
                asum += 0.5 * w * gl_w[i] * fabs(f);
                rsum += 0.5 * w * gl_w[i] * g * 16.0 * EPS * ((e * c + ab) * (e * c + ab) + c * c);
            }
        }
    }
    *abs_integral = 2.0 * asum;
    *roundoff = 2.0 * rsum;
    return 2.0 * sum;
}

static void test_ie_wh_vs_quadrature(void **state)
{
    static const double Vs[] = {0.1, 0.3, 0.74, 1.544, 3.0};
    static const double es[] = {0.5, 0.91, 1.0};
    int i, j, k;
    (void)state;
    gl_init();
    {
        double s = 0.0;
        for (i = 0; i < NGL; ++i) s += gl_w[i] * gl_x[i] * gl_x[i] * gl_x[i] * gl_x[i];
        VB_ASSERT_CLOSE(s, 2.0 / 5.0, 1e-14, 0, "GL-20 integrates x^4 exactly: node/weight round-off only");
    }
    for (k = 0; k <= 12; ++k) {
        double T = pow(10.0, -3.0 + 0.5 * k); /* 1e-3 .. 1e3 */
        for (i = 0; i < 5; ++i)
            for (j = 0; j < 3; ++j) {
                double V = Vs[i], e = es[j], S, S2, R, R2;
                double ref = ref_ie(T, V, e, 4.0, &S, &R), ref2 = ref_ie(T, V, e, 8.0, &S2, &R2);
                /* the reference against itself at half the panel width: analytic integrand, GL-20 */
                VB_ASSERT_CLOSE(ref, ref2, 1e-13, 1e-15 * S + R + R2,
                                "GL-20 quadrature, panels sqrt(T)/4 vs sqrt(T)/8, plus integrand round-off budgets");
                /* relative 1e-10; near the sign change of I_e* an absolute floor of 1e-12 of integral |.|, plus the
                   reference integrand's own round-off budget */
                VB_ASSERT_CLOSE(vb_ie_warr_huntley(T, V, e), ref2, 1e-10, 1e-12 * S + R2,
                                "closed form vs brute-force GL-20 quadrature: 1e-10 rel, 1e-12 int|f| + ref round-off");
            }
    }
}

/* Near the sign change of I_e* the relative tolerance is meaningless: locate the root T_s of the reference by
   bisection in ln T (bracket [1e-3 V^2, 1e3 (1+e)V^2/(1-e)], where the signs are checked below) and require the
   closed form to vanish there to 1e-12 of integral |integrand| (plus the reference's round-off budget). Also
   I(l^2 T, l V) = l^4 I(T, V) (c and Dv^2 scale with V), so T_s/V^2 is the same for every V: bisection to 2^-50
   in ln T and reference noise ~1e-15 int|f| locate it to ~1e-12 relative; 1e-9 allowed. */
static void test_ie_wh_sign_change(void **state)
{
    static const double Vs[] = {0.1, 0.74, 3.0};
    static const double es[] = {0.5, 0.91};
    size_t i, j;
    (void)state;
    gl_init();
    for (j = 0; j < 2; ++j) {
        double first = 0.0;
        for (i = 0; i < 3; ++i) {
            double V = Vs[i], e = es[j], S, R, lo = 1e-3 * V * V, hi = 1e3 * (1.0 + e) * V * V / (1.0 - e), Ts, ref;
            int k;
            if (!(ref_ie(lo, V, e, 4.0, &S, &R) > 0.0 && ref_ie(hi, V, e, 4.0, &S, &R) < 0.0))
                fail_msg("reference I_e* must be > 0 at T = 1e-3 V^2 and < 0 at T = 1e3 (1+e)V^2/(1-e)");
            for (k = 0; k < 56; ++k) {
                double mid = sqrt(lo * hi);
                if (ref_ie(mid, V, e, 4.0, &S, &R) > 0.0) lo = mid;
                else hi = mid;
            }
            Ts = sqrt(lo * hi);
            ref = ref_ie(Ts, V, e, 8.0, &S, &R);
            VB_ASSERT_CLOSE(ref, 0.0, 0, 1e-12 * S, "reference at its own root: bisection to 2^-56 in ln T");
            VB_ASSERT_CLOSE(vb_ie_warr_huntley(Ts, V, e), ref, 0, 1e-12 * S + R,
                            "at the sign change: absolute, 1e-12 of int|integrand| + reference round-off budget");
            if (i == 0) first = Ts / (V * V);
            else VB_ASSERT_CLOSE(Ts / (V * V), first, 1e-9, 0, "I(l^2 T, l V) = l^4 I(T,V): root T_s/V^2 independent of V");
        }
    }
}

/* V -> 0. For c > (2+e)V/e the grain meets a single segment, and the rising/falling average is
   Dv^2 = (e^2 - 1) c^2 + (1+e)(1+3e) V^2; the region c < (2+e)V/e changes I by O(V^4). So
   I = -4 (1-e^2) T^2 + 2 (1+e)(1+3e) T V^2 + O(V^4): at V = 1e-8 the V^2 term is ~1e-16 relative. */
static void test_ie_wh_motionless_base(void **state)
{
    static const double es[] = {0.3, 0.5, 0.91, 1.0};
    static const double Ts[] = {1e-3, 0.1, 1.0, 10.0, 1e3};
    size_t i, j;
    (void)state;
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 5; ++j) {
            double e = es[i], T = Ts[j], V = 1e-8;
            double lim = -4.0 * (1.0 - e * e) * T * T;
            double next = lim + 2.0 * (1.0 + e) * (1.0 + 3.0 * e) * T * V * V;
            VB_ASSERT_CLOSE(vb_ie_warr_huntley(T, 0.0, e), lim, 4 * EPS, 0, "V = 0: -4(1-e_b^2)T^2 (docs/model.md)");
            VB_ASSERT_CLOSE(vb_ie_warr_huntley(T, V, e), next, 1e-13, 1e-3 * 2.0 * (1.0 + e) * (1.0 + 3.0 * e) * T * V * V,
                            "V = 1e-8: -4(1-e^2)T^2 + 2(1+e)(1+3e)TV^2, O(V^4) remainder and round-off");
            if (e < 1.0)
                VB_ASSERT_CLOSE(vb_ie_warr_huntley(T, V, e), lim, (1.0 + 3.0 * e) * V * V / ((1.0 - e) * T) + 1e-13, 0,
                                "V = 1e-8 vs the V -> 0 limit: 2x the next term (1+3e)V^2/(2(1-e)T) + round-off");
        }
}

/* e_b = 1: Dv^2 = 8 V^2 for c >= 3V, so I - 16 T V^2 = 2 int_0^{3V} c exp(-c^2/2T) (Dv^2 - 8V^2) dc exactly.
   By hand from the three branches (u = c/V): Dv^2/V^2 - 8 = 4u - 4 on [0,1], 8 - 2u - 6/u on [1,2],
   2u - 12 + 18/u on [2,3]; with exp = 1 their integrals 2 int c (.) dc are -4/3, 8/3, 4/3 (times V^4), so
   I = 16 T V^2 + (8/3) V^4 (1 + r), |r| <= (9 V^2/(2T)) (16/3)/(8/3) = 9 V^2/T from 1 - c^2/2T <= exp <= 1.
   Hence I/(16 T V^2) - 1 = V^2/(6T) (1 + r) -> 0. Round-off of I - 16TV^2: ~10 eps 16 T V^2. */
static void test_ie_wh_elastic_hot_limit(void **state)
{
    static const double ratios[] = {1e2, 1e3, 1e4, 1e6};
    static const double Vs[] = {0.1, 1.0, 3.0};
    size_t i, j;
    (void)state;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 4; ++j) {
            double V = Vs[i], T = ratios[j] * V * V;
            double I = vb_ie_warr_huntley(T, V, 1.0), K16 = 16.0 * T * V * V, roff = 10.0 * EPS * K16;
            VB_ASSERT_CLOSE(I / K16, 1.0, V * V / (6.0 * T) * (1.0 + 9.0 * V * V / T) + 10.0 * EPS, 0,
                            "e_b = 1, T >> V^2: I/(16TV^2) - 1 = V^2/(6T)(1+r), |r| <= 9V^2/T");
            VB_ASSERT_CLOSE(I - K16, 8.0 / 3.0 * pow(V, 4), 9.0 * V * V / T, roff,
                            "e_b = 1: I - 16TV^2 = (8/3)V^4 (1 + r), |r| <= 9V^2/T, plus round-off of I");
            VB_ASSERT_CLOSE(vb_ie_kumaran(T, V) / I, 1.0, V * V / (6.0 * T) * (1.0 + 9.0 * V * V / T) + 10.0 * EPS, 0,
                            "Kumaran = WH's elastic hot limit: same bound");
        }
}

static void test_richman_kumaran(void **state)
{
    static const double Vs[] = {0.1, 0.74, 1.544, 3.0};
    static const double es[] = {0.5, 0.68, 0.91, 1.0};
    size_t i, j;
    int k;
    (void)state;
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 4; ++j)
            for (k = 0; k <= 12; ++k) {
                double V = Vs[i], e = es[j], T = pow(10.0, -3.0 + 0.5 * k);
                double pos = (1.0 + e) * V * V, neg = (1.0 - e) * T;
                double pre = 4.0 * sqrt(T) * sqrt(T + V * V) * (1.0 + e);
                VB_ASSERT_CLOSE(vb_ie_richman(T, V, e), pre * (pos - neg), 1e-14, 8 * EPS * pre * (pos + neg),
                                "Richman from docs/model.md typed again; atol covers cancellation of the bracket");
                VB_ASSERT_CLOSE(vb_ie_kumaran(T, V), 16.0 * T * V * V, 2 * EPS, 0, "Kumaran 16 T V^2: round-off");
            }
    for (i = 0; i < 4; ++i)
        for (j = 0; j < 3; ++j) { /* e < 1 */
            double V = Vs[i], e = es[j], Ts = (1.0 + e) * V * V / (1.0 - e);
            double pre = 4.0 * sqrt(Ts) * sqrt(Ts + V * V) * (1.0 + e), scale = pre * 2.0 * (1.0 + e) * V * V;
            double lo = 1e-3 * V * V, hi = 1e3 * Ts;
            VB_ASSERT_CLOSE(vb_ie_richman(Ts, V, e), 0.0, 0, 4 * EPS * scale,
                            "Richman vanishes at T = (1+e)V^2/(1-e): bracket cancels to round-off");
            if (!(vb_ie_richman(Ts * (1.0 - 1e-9), V, e) > 0.0 && vb_ie_richman(Ts * (1.0 + 1e-9), V, e) < 0.0))
                fail_msg("Richman must change sign exactly at T = (1+e)V^2/(1-e) (V = %g, e = %g)", V, e);
            if (!(vb_ie_richman(lo, V, e) > 0.0 && vb_ie_warr_huntley(lo, V, e) > 0.0))
                fail_msg("Richman and WH must feed the bed at T = 1e-3 V^2 (V = %g, e = %g): %g, %g", V, e,
                         vb_ie_richman(lo, V, e), vb_ie_warr_huntley(lo, V, e));
            if (!(vb_ie_richman(hi, V, e) < 0.0 && vb_ie_warr_huntley(hi, V, e) < 0.0))
                fail_msg("Richman and WH must extract energy at T = 1e3 (1+e)V^2/(1-e) (V = %g, e = %g)", V, e);
            /* hot limits: Richman -> -4 (1-e^2) T^2 like WH (both lose (1-e^2) of the normal energy) */
            VB_ASSERT_CLOSE(vb_ie_richman(hi, V, e) / vb_ie_warr_huntley(hi, V, e), 1.0, 1e-2, 0,
                            "T = 1e3 T_sign: both -> -4(1-e^2)T^2, corrections O(V^2/T) ~ 1e-3");
        }
}

static void test_energy_input_eval_checks(void **state)
{
    const double nan = NAN, inf = HUGE_VAL;
    static const double bad_T[] = {0.0, -1.0, -1e-300};
    double ie = 1.0;
    int in;
    size_t i;
    (void)state;
    for (in = 0; in < 3; ++in) {
        vb_energy_input inp = (vb_energy_input)in;
        for (i = 0; i < 3; ++i) assert_int_equal(vb_energy_input_eval(inp, bad_T[i], 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, nan, 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, inf, 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, -1e-12, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, nan, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, inf, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, 1.0, 0.0, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, 1.0, -0.5, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, 1.0, 1.0 + 1e-15, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, 1.0, nan, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_int_equal(vb_energy_input_eval(inp, 1.0, 1.0, 0.9, NULL), VB_ERR_INVALID_ARGUMENT);
        /* finite inputs whose I_e* overflows (T* V*^2 ~ 1e900, T*^2 ~ 1e600 at V* = 0): out of range like any
           input, not a stray non-finite value; *ie is 0, never infinite */
        ie = 1.0;
        assert_int_equal(vb_energy_input_eval(inp, 1e300, 1e300, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
        assert_true(ie == 0.0);
        ie = 1.0;
        assert_int_equal(vb_energy_input_eval(inp, 1e300, in == VB_INPUT_KUMARAN ? 1e150 : 0.0, 0.9, &ie),
                         VB_ERR_INVALID_ARGUMENT);
        assert_true(ie == 0.0);
        /* just inside: T*^2 = 1e300 holds */
        assert_int_equal(vb_energy_input_eval(inp, 1e150, in == VB_INPUT_KUMARAN ? 1e70 : 0.0, 0.9, &ie), VB_OK);
        assert_true(ie != 0.0 && fabs(ie) < 1e302);
    }
    assert_int_equal(vb_energy_input_eval((vb_energy_input)3, 1.0, 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_energy_input_eval((vb_energy_input)-1, 1.0, 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
    {
        static const double Ts[] = {1e-3, 0.7, 5.0, 400.0};
        static const double Vs[] = {0.0, 0.2, 1.142};
        static const double es[] = {1e-3, 0.91, 1.0};
        size_t a, b, c;
        for (a = 0; a < 4; ++a)
            for (b = 0; b < 3; ++b)
                for (c = 0; c < 3; ++c) {
                    double T = Ts[a], V = Vs[b], e = es[c];
                    double direct[3];
                    direct[0] = vb_ie_warr_huntley(T, V, e);
                    direct[1] = vb_ie_richman(T, V, e);
                    direct[2] = vb_ie_kumaran(T, V);
                    for (in = 0; in < 3; ++in) {
                        ie = nan;
                        assert_int_equal(vb_energy_input_eval((vb_energy_input)in, T, V, e, &ie), VB_OK);
                        VB_ASSERT_CLOSE(ie, direct[in], 0, 0, "the dispatcher calls the same function: bit-identical");
                    }
                }
    }
}

static void test_base_flux_3_1(void **state)
{
    static const double etas[] = {1e-6, 0.01, 0.1, 0.2, 0.245};
    static const double Ts[] = {1e-3, 1.0, 6.4, 500.0};
    static const double ies[] = {-3.0, 1e-9, 2.5, 4e4};
    size_t i, j, k;
    (void)state;
    for (i = 0; i < 5; ++i)
        for (j = 0; j < 4; ++j)
            for (k = 0; k < 4; ++k) {
                double eta = etas[i], T = Ts[j], I = ies[k];
                double chi = (1.0 - 2.0 * eta) / (1.0 - 4.0 * eta);
                /* (3.1) with m/(kB T0) = 1/(g d T0*), I_e = g^2 d^2 I_e*: J0* = 3 eta0 chi I/((2 pi)^1.5 sqrt(T0)) */
                VB_ASSERT_CLOSE(vb_base_flux(eta, T, I), 3.0 * eta * chi * I / (pow(2.0 * PI, 1.5) * sqrt(T)), 1e-14, 0,
                                "(3.1) typed with pow((2 pi), 1.5): round-off only");
            }
    VB_ASSERT_CLOSE(vb_base_flux(0.1, 2.0, 0.0), 0.0, 0, 0, "no input, no flux");
}

/* A nearly plastic base: the kinks c1, c2 ~ V/e_b run off to infinity. Below e_b ~ 1e-200 they used to give
   inf * 0 = NaN (a fuzz-adjacent finding); I_e* is continuous in e_b with an O(e_b) dependence, so the values
   at e_b = 1e-250 and 1e-300 must equal the one at 1e-20 to round-off (1e-12 relative), and e_b = 1e-8 lies
   within 1e-7 of them. */
static void test_nearly_plastic_base(void **state)
{
    double ref, ie;
    (void)state;
    assert_int_equal(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, 0.5, 11.0, 1e-20, &ref), VB_OK);
    assert_int_equal(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, 0.5, 11.0, 1e-250, &ie), VB_OK);
    VB_ASSERT_CLOSE(ie, ref, 1e-12, 0, "e_b = 1e-250 continuous with 1e-20");
    assert_int_equal(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, 0.5, 11.0, 1e-300, &ie), VB_OK);
    VB_ASSERT_CLOSE(ie, ref, 1e-12, 0, "e_b = 1e-300 continuous with 1e-20");
    assert_int_equal(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, 0.5, 11.0, 1e-8, &ie), VB_OK);
    VB_ASSERT_CLOSE(ie, ref, 1e-7, 0, "e_b = 1e-8: O(e_b) away");
    VB_ASSERT_CLOSE(vb_ie_warr_huntley(50.0, 0.3, 1e-300), vb_ie_warr_huntley(50.0, 0.3, 1e-20), 1e-12, 0,
                    "hot bed, slow base: continuous too");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nearly_plastic_base),
        cmocka_unit_test(test_wh_delta_v2_vs_event_driven),
        cmocka_unit_test(test_wh_delta_v2_vs_notes),
        cmocka_unit_test(test_ie_wh_vs_quadrature),
        cmocka_unit_test(test_ie_wh_sign_change),
        cmocka_unit_test(test_ie_wh_motionless_base),
        cmocka_unit_test(test_ie_wh_elastic_hot_limit),
        cmocka_unit_test(test_richman_kumaran),
        cmocka_unit_test(test_energy_input_eval_checks),
        cmocka_unit_test(test_base_flux_3_1),
    };
    return cmocka_run_group_tests_name("energy_input", tests, NULL, NULL);
}
