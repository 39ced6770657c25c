/* The top of the bed: the hydrostatic identity behind top_weight, the open cell against tall lids, the
   truncation estimate and its warning, lids from a container height, and the Knudsen tops' independence
   of z_top. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

static vb_profile_node nodes[VB_MAX_STEPS];

/* The 1 mm beads in a 7 cm cell at 50 Hz and 1.5 mm: V* = A0 omega / sqrt(2 g d), R* = 70. */
static vb_params small_beads(void)
{
    vb_params p = vb_params_default();
    p.R = 70.0;
    p.V = 0.0015 * 2.0 * 3.14159265358979323846 * 50.0 / sqrt(2.0 * 9.81 * 0.001);
    return p;
}

/* Carnahan-Starling pressure p* = eta T* Z, written out here independently of the library. */
static double cs_pressure(double eta, double T)
{
    double om = 1.0 - eta;
    return eta * T * (1.0 + eta + eta * eta - eta * eta * eta) / (om * om * om);
}

static double prof_eta(const vb_profile *prof, double z)
{
    double eta = 0.0;
    assert_int_equal(vb_profile_eval(prof, z, &eta, NULL), VB_OK);
    return eta;
}

static double prof_pressure(const vb_profile *prof, double z)
{
    double eta = 0.0, T = 0.0;
    assert_int_equal(vb_profile_eval(prof, z, &eta, &T), VB_OK);
    return cs_pressure(eta, T);
}

/* Composite Simpson of eta over [a, b] on the profile, n (even) intervals. */
static double simpson_eta(const vb_profile *prof, double a, double b, int n)
{
    double h = (b - a) / n, s = prof_eta(prof, a) + prof_eta(prof, b);
    int i;
    for (i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * prof_eta(prof, a + i * h);
    return s * h / 3.0;
}

/* p*(z) = the grains above z per unit area: on a lid's profile p(z) - p(z_top) is Simpson's integral of eta
   over [z, z_top] (Simpson with 4000 intervals: ~1e-10; the solve at rtol 1e-10), and top_weight is
   p(z_top)/p(0). The lid at 20 holds a few per mille of the weight. */
static void test_hydrostatic_identity(void **state)
{
    static const double zs[] = {0.0, 2.0, 5.0, 10.0, 15.0};
    vb_params p = vb_params_default();
    vb_result r;
    vb_profile prof;
    double p0, ptop;
    int i;
    (void)state;
    p.z_top = 20.0;
    p.lid = 1;
    p.rtol = 1e-10;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    p0 = prof_pressure(&prof, 0.0);
    ptop = prof_pressure(&prof, 20.0);
    VB_ASSERT_CLOSE(r.top_weight, ptop / p0, 1e-9, 0, "top_weight = p(z_top)/p(0) from the profile");
    assert_true(r.top_weight > 1e-3 && r.top_weight < 1e-2);
    for (i = 0; i < 5; ++i) {
        double above = simpson_eta(&prof, zs[i], 20.0, 4000);
        VB_ASSERT_CLOSE(prof_pressure(&prof, zs[i]) - ptop, above, 1e-8, 1e-12, "p(z) - p(z_top) = grains between");
    }
    /* the base carries the grains (N / 6 R*^2) and the lid's push */
    VB_ASSERT_CLOSE(p0, r.N / (6.0 * 14.0 * 14.0) + ptop, 1e-8, 0, "p(0) = M0 + p(z_top)");
}

/* In the open cell the mass above any z is p*(z): Simpson's integral of eta up to the tail plus the tail's
   analytic share p*(z_tail), against the profile's own p*(z). */
static void test_open_cell_pressure_is_mass_above(void **state)
{
    static const double zs[] = {0.0, 3.0, 10.0, 25.0};
    vb_params p = vb_params_default();
    vb_result r;
    vb_profile prof;
    int i;
    (void)state;
    p.rtol = 1e-10;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(r.z_tail > 40.0 && prof.has_tail);
    VB_ASSERT_CLOSE(r.top_weight, 0.0, 0, 0, "nothing rests on an open cell's top");
    for (i = 0; i < 4; ++i) {
        double above = simpson_eta(&prof, zs[i], r.z_tail, 8000) + prof_pressure(&prof, r.z_tail);
        VB_ASSERT_CLOSE(prof_pressure(&prof, zs[i]), above, 1e-8, 1e-13, "p(z) = the grains above z");
    }
}

/* The open cell against lids so high that the weight on them is below 1e-12 (20 times the height where the
   tail takes over): the same bed to the open cell's error estimate, on beds whose limit converges (Brey at
   e = 0.91, at two base velocities, the 1 mm beads, Jenkins, the ideal gas, Fourier without g0). */
static void test_open_cell_against_tall_lids(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < 6; ++k) {
        vb_params p = k == 3 ? small_beads() : vb_params_default();
        vb_result ro, rl;
        if (k == 1) p.V = 1.544;
        if (k == 2) p.flux = VB_FLUX_JENKINS;
        if (k == 4) p.eos = VB_EOS_IDEAL;
        if (k == 5) p.flux = VB_FLUX_FOURIER_NOG0;
        p.rtol = 1e-10;
        assert_int_equal(vb_solve(&p, &ro, NULL), VB_OK);
        assert_int_equal(ro.warnings & ~VB_WARN_KNUDSEN, 0); /* the 1 mm beads are collisionless (test_regime.c) */
        p.z_top = 20.0 * ro.z_tail;
        p.lid = 1;
        assert_int_equal(vb_solve(&p, &rl, NULL), VB_OK);
        if (!(rl.top_weight < 1e-12)) fail_msg("case %d: the lid at %g holds %g", k, p.z_top, rl.top_weight);
        if (!(fabs(ro.zm - rl.zm) <= ro.err_zm + rl.err_zm) || !(fabs(ro.Tm - rl.Tm) <= ro.err_Tm + rl.err_Tm))
            fail_msg("case %d: open zm %.12g Tm %.12g, lid at %g: %.12g %.12g (errors %.3g %.3g)", k, ro.zm, ro.Tm,
                     p.z_top, rl.zm, rl.Tm, ro.err_zm, ro.err_Tm);
        VB_ASSERT_CLOSE(ro.zm, rl.zm, 1e-8, 0, "open cell = the limit of tall lids");
        VB_ASSERT_CLOSE(ro.Tm, rl.Tm, 1e-8, 0, "open cell = the limit of tall lids");
    }
}

/* The truncating top's estimate and its error: at z_top = 50 the error estimate covers the change to the
   open cell, which trunc_* estimates to 10 % (first order in the weight on the top, measured within 4 %
   up to 10 % of the weight); the warning is on whenever that change exceeds the numerical error. */
static void test_truncation_estimate_and_warning(void **state)
{
    static const double Vs[] = {0.740, 1.142, 1.544, 2.5};
    int k;
    (void)state;
    for (k = 0; k < 5; ++k) {
        vb_params p = vb_params_default();
        vb_result ro, rt;
        double dzm, dTm;
        if (k < 4) p.V = Vs[k];
        else p.flux = VB_FLUX_JENKINS;
        if (k == 3) p.N = 350.0; /* 10 % of the weight on the top */
        assert_int_equal(vb_solve(&p, &ro, NULL), VB_OK);
        p.z_top = VB_ZTOP_PAPER;
        assert_int_equal(vb_solve(&p, &rt, NULL), VB_OK);
        dzm = ro.zm - rt.zm;
        dTm = ro.Tm - rt.Tm;
        if (!(fabs(dzm) <= rt.err_zm) || !(fabs(dTm) <= rt.err_Tm))
            fail_msg("V* %g: the open cell is %.3g, %.3g away; errors %.3g, %.3g", p.V, dzm, dTm, rt.err_zm, rt.err_Tm);
        VB_ASSERT_CLOSE(rt.trunc_zm, dzm, 0.1, 0, "trunc_zm estimates the change");
        VB_ASSERT_CLOSE(rt.trunc_Tm, dTm, 0.1, 0, "trunc_Tm estimates the change");
        assert_true(rt.err_zm <= 3.0 * fabs(dzm) + 1e-6 * rt.zm); /* the margin is not loose */
        assert_true(rt.warnings & VB_WARN_TOP_TRUNCATION);     /* all exceed 3 rtol at rtol 1e-8 */
    }
}

/* The 1 mm beads: at z_top = 50 two thirds of the weight rest on the top; z_m* is a quarter of the open
   cell's, the warning says so and the error covers it. The paper's coldest bed, V* = 0.74, moves by 5e-6
   relative at 50: no warning at rtol 1e-5 (its numerical error is larger), one at 1e-8. */
static void test_warning_small_beads_not_cold_bed(void **state)
{
    vb_params p = small_beads();
    vb_result ro, rt;
    (void)state;
    assert_int_equal(vb_solve(&p, &ro, NULL), VB_OK);
    assert_int_equal(ro.warnings, VB_WARN_KNUDSEN); /* nothing about the top; the beads are collisionless */
    VB_ASSERT_CLOSE(ro.zm, 83.7377, 1e-5, 0, "open-cell z_m* of the 1 mm beads (tall lids give 83.7377)");
    p.z_top = VB_ZTOP_PAPER;
    assert_int_equal(vb_solve(&p, &rt, NULL), VB_OK);
    assert_true(rt.warnings & VB_WARN_TOP_TRUNCATION);
    assert_true(rt.top_weight > 0.5);
    assert_true(fabs(ro.zm - rt.zm) <= rt.err_zm && fabs(ro.Tm - rt.Tm) <= rt.err_Tm);
    assert_string_equal(vb_warning_name(VB_WARN_TOP_TRUNCATION), "top_truncation");
    assert_non_null(strstr(vb_warning_string(VB_WARN_TOP_TRUNCATION), "open cell"));
    p = vb_params_default();
    p.V = 0.74;
    p.z_top = VB_ZTOP_PAPER;
    p.rtol = 1e-5;
    assert_int_equal(vb_solve(&p, &rt, NULL), VB_OK);
    assert_int_equal(rt.warnings, 0);
    p.rtol = 1e-8;
    assert_int_equal(vb_solve(&p, &rt, NULL), VB_OK);
    assert_true(rt.warnings & VB_WARN_TOP_TRUNCATION);
    assert_true(fabs(rt.trunc_zm) < 1e-5 * rt.zm);
}

/* A lid is physics, not an approximation: no truncation estimate, no warning, only its weight. */
static void test_lid_is_no_truncation(void **state)
{
    vb_params p = small_beads();
    vb_result r;
    (void)state;
    p.z_top = VB_ZTOP_PAPER;
    p.lid = 1;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    p.e_lid = 1.0; /* elastic: J = 0 at the lid */
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_int_equal(r.warnings, VB_WARN_KNUDSEN); /* no top warning; the 1 mm beads are collisionless */
    VB_ASSERT_CLOSE(r.trunc_zm, 0.0, 0, 0, "a lid has no truncation");
    assert_true(r.top_weight > 0.5 && r.err_zm < 1e-6 * r.zm);
    p.e_lid = 0.0; /* the default, e_w: a lid that dissipates is no truncation either */
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_int_equal(r.warnings, VB_WARN_KNUDSEN);
    VB_ASSERT_CLOSE(r.trunc_zm, 0.0, 0, 0, "a lid has no truncation");
    assert_true(r.lid_loss > 0.0 && r.err_zm < 1e-6 * r.zm);
}

/* A container height H: the lid at z_top = H/d - 1 (z* = 0 is a resting centre, a grain touching the lid
   has its centre at H - d/2); the same bed as that z_top with lid = 1, to the last bit. */
static void test_container_height(void **state)
{
    vb_physical ph = vb_physical_default();
    vb_params p = vb_params_default(), q;
    vb_result a, b;
    (void)state;
    VB_ASSERT_CLOSE(ph.amp * 2.0 * 3.14159265358979323846 * ph.freq / sqrt(2.0 * ph.g * ph.d), 1.142, 1e-4, 0,
                    "the default physical bed is V* = 1.142");
    ph.H = 0.3; /* the experiment's 300 mm cell */
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    VB_ASSERT_CLOSE(p.z_top, 59.0, 1e-15, 0, "H/d - 1");
    assert_int_equal(p.lid, 1);
    q = p;
    q.z_top = 0.3 / 0.005 - 1.0;
    assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
    assert_int_equal(vb_solve(&q, &b, NULL), VB_OK);
    VB_ASSERT_CLOSE(a.zm, b.zm, 0, 0, "H is z_top = H/d - 1");
    ph.H = 0.004; /* below one grain */
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_ERR_INVALID_ARGUMENT);
    ph.H = 0.0; /* no lid: the open cell stays */
    p = vb_params_default();
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_true(p.z_top == VB_ZTOP_OPEN && p.lid == 0);
}

/* Brey at e = 0.6: mu* / (kappa* - mu*) = 0.94, so the zero-flux tail's dissipation diverges and the open
   cell has no limit (z_m* drifts without bound as the top rises); a finite answer with top_unconverged. */
static void test_unconverged_open_cell(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    (void)state;
    p.e = 0.6;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.warnings & VB_WARN_TOP_UNCONVERGED);
    VB_ASSERT_FINITE(r.zm);
    VB_ASSERT_FINITE(r.err_zm);
    assert_non_null(strstr(vb_warning_string(VB_WARN_TOP_UNCONVERGED), "Knudsen"));
    p.e = 0.91; /* converged: no warning */
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_int_equal(r.warnings, 0);
}

/* A Knudsen top caps the bed where eta falls below the criterion: z_top above that height does not matter,
   open cell included (the same bed to the solves' errors: the searches take other paths to it). */
static void test_knudsen_independent_of_ztop(void **state)
{
    static const vb_top tops[] = {VB_TOP_KNUDSEN_V, VB_TOP_KNUDSEN_R};
    static const double zts[] = {VB_ZTOP_OPEN, 200.0, VB_ZTOP_PAPER};
    int k, j;
    (void)state;
    for (k = 0; k < 2; ++k) {
        vb_result ref;
        memset(&ref, 0, sizeof ref);
        for (j = 0; j < 3; ++j) {
            vb_params p = vb_params_default();
            vb_result r;
            p.top = tops[k];
            p.z_top = zts[j];
            assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
            assert_true(r.has_zc && r.zc < 50.0);
            assert_true(r.top_weight == 0.0 && r.trunc_zm == 0.0 && r.warnings == 0);
            if (j == 0) ref = r;
            VB_ASSERT_CLOSE(r.zm, ref.zm, 0, r.err_zm + ref.err_zm, "Knudsen tops: z_top above z_c does not matter");
            VB_ASSERT_CLOSE(r.Tm, ref.Tm, 0, r.err_Tm + ref.err_Tm, "Knudsen tops: z_top above z_c does not matter");
        }
    }
}

/* The open cell's profile: continuous at the tail, defined above it, and the DEM sampler's inverse CDF is
   exact across it (Simpson up to z_tail plus the tail's mass eta_c T_c (1 - (1 + s u)^(-1/s)) above). */
static void test_open_profile_tail(void **state)
{
    vb_params p = small_beads();
    vb_result r;
    vb_profile prof;
    double eta_a, T_a, eta_b, T_b, z, below, total, s, u;
    (void)state;
    p.rtol = 1e-10;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(prof.has_tail && prof.tail_slope > 0.09 && prof.tail_slope < 0.12); /* Brey: 0.107 at e = 0.91 */
    assert_int_equal(vb_profile_eval(&prof, r.z_tail * (1.0 - 1e-12), &eta_a, &T_a), VB_OK);
    assert_int_equal(vb_profile_eval(&prof, r.z_tail, &eta_b, &T_b), VB_OK);
    VB_ASSERT_CLOSE(eta_b, eta_a, 1e-9, 0, "continuous at the tail");
    VB_ASSERT_CLOSE(T_b, T_a, 1e-9, 0, "continuous at the tail");
    assert_int_equal(vb_profile_eval(&prof, 10.0 * r.z_tail, &eta_b, &T_b), VB_OK);
    assert_true(eta_b > 0.0 && eta_b < 1e-9 * eta_a && T_b > T_a);
    s = prof.tail_slope;
    below = simpson_eta(&prof, 0.0, r.z_tail, 20000);
    total = below + prof.eta_c * prof.T_c;
    assert_int_equal(vb_profile_sample_height(&prof, 1.0 - 0.5 * prof.eta_c * prof.T_c / total, &z), VB_OK);
    assert_true(z > r.z_tail);
    u = (z - prof.z_c) / prof.T_c;
    VB_ASSERT_CLOSE(below + prof.eta_c * prof.T_c * (1.0 - pow(1.0 + s * u, -1.0 / s)), total - 0.5 * prof.eta_c * prof.T_c,
                    1e-9, 0, "the sampler's inverse CDF in the tail");
}

/* The paper's preset is its truncation at 50, rtol 1e-8; a failed solve leaves no readable profile. */
static void test_paper_preset_and_stale_profile(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    vb_profile prof;
    double eta;
    (void)state;
    assert_int_equal(vb_params_preset(&p, VB_PRESET_PAPER), VB_OK);
    assert_true(p.z_top == VB_ZTOP_PAPER && p.lid == 0 && p.rtol == 1e-8);
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_profile_eval(&prof, 1.0, &eta, NULL), VB_ERR_NO_PROFILE);
    p.top = VB_TOP_KNUDSEN_V; /* a profile with a tail, then a failure */
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_int_equal(vb_profile_eval(&prof, 100.0, &eta, NULL), VB_OK);
    p.N = 5000.0;
    assert_int_not_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_int_equal(vb_profile_eval(&prof, 100.0, &eta, NULL), VB_ERR_NO_PROFILE);
    assert_int_equal(vb_profile_eval(&prof, 1.0, &eta, NULL), VB_ERR_NO_PROFILE);
}

/* e = e_w = 1: the bed is isothermal at the T* where I_e* = 0 and has no flux to linearize, so a truncating
   top's estimate is the open cell solved outright: trunc_zm equals the open cell's z_m* minus the truncated
   one, to both solves' tolerances (1e-6 relative at rtol 1e-8 covers them with room), and err_zm covers it. */
static void test_isothermal_truncation(void **state)
{
    vb_params p = vb_params_default();
    vb_result open, cut;
    (void)state;
    p.e = 1.0;
    p.e_w = 1.0;
    assert_int_equal(vb_solve(&p, &open, NULL), VB_OK);
    p.z_top = 50.0;
    assert_int_equal(vb_solve(&p, &cut, NULL), VB_OK);
    assert_true(cut.top_weight > 0.01); /* a bed this hot leans on a top at 50 */
    VB_ASSERT_CLOSE(cut.trunc_zm, open.zm - cut.zm, 1e-6, 0, "the open cell's change, solved outright");
    VB_ASSERT_CLOSE(cut.Tm + cut.trunc_Tm, open.Tm, 1e-6, 0, "isothermal: the same T* either way");
    assert_true(fabs(open.zm - cut.zm) <= cut.err_zm);
    assert_true(cut.warnings & VB_WARN_TOP_TRUNCATION);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hydrostatic_identity),
        cmocka_unit_test(test_open_cell_pressure_is_mass_above),
        cmocka_unit_test(test_open_cell_against_tall_lids),
        cmocka_unit_test(test_truncation_estimate_and_warning),
        cmocka_unit_test(test_warning_small_beads_not_cold_bed),
        cmocka_unit_test(test_lid_is_no_truncation),
        cmocka_unit_test(test_container_height),
        cmocka_unit_test(test_unconverged_open_cell),
        cmocka_unit_test(test_knudsen_independent_of_ztop),
        cmocka_unit_test(test_open_profile_tail),
        cmocka_unit_test(test_paper_preset_and_stale_profile),
        cmocka_unit_test(test_isothermal_truncation),
    };
    return cmocka_run_group_tests_name("top of the bed", tests, NULL, NULL);
}
