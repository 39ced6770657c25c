/* The solver: both shooting conditions met, N recovered, Table 1, convergence, and the error codes. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

static const double TABLE1_V[3] = {0.740, 1.142, 1.544};
static const double TABLE1_ZM[3] = {2.69, 4.76, 7.45}, TABLE1_TM[3] = {1.72, 3.71, 6.41};

static vb_profile_node nodes[VB_MAX_STEPS];

/* Brey + Warr-Huntley reproduce the paper's Table 1 model columns within 1 % (the bound; the
   printed values have 3 significant figures, so 0.2 % of the gap is rounding alone). */
static void test_table1(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_paper_params();
        vb_result r;
        p.V = TABLE1_V[i];
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        VB_ASSERT_CLOSE(r.zm, TABLE1_ZM[i], 0.01, 0, "Table 1 z_m*, 1 %");
        VB_ASSERT_CLOSE(r.Tm, TABLE1_TM[i], 0.01, 0, "Table 1 T_m*, 1 %");
    }
}

/* Both conditions hold on the final shot, and an independent quadrature of its profile recovers N, z_m*
   and T_m*: composite Simpson on the dense output with dz = 0.005 (error ~ dz^4 eta'''' ~ 1e-9 relative). */
static void test_conditions_and_profile_quadrature(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    double s0 = 0, s1 = 0, s2 = 0, dz = 0.005, eta, T;
    int i, n;
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(fabs(r.flux_residual) <= p.rtol);
    assert_true(fabs(r.number_residual) <= p.rtol);
    VB_ASSERT_CLOSE(r.N, 700.0, p.rtol, 0, "N recovered to the solver tolerance");
    n = (int)(50.0 / dz + 0.5);
    for (i = 0; i <= n; ++i) {
        double z = i * dz, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        assert_int_equal(vb_profile_eval(&prof, z, &eta, &T), VB_OK);
        s0 += w * eta;
        s1 += w * z * eta;
        s2 += w * T * eta;
    }
    s0 *= dz / 3.0; s1 *= dz / 3.0; s2 *= dz / 3.0;
    VB_ASSERT_CLOSE(6.0 * 14.0 * 14.0 * s0, 700.0, 1e-7, 0, "N from Simpson on the dense output");
    VB_ASSERT_CLOSE(s1 / s0, r.zm, 1e-7, 0, "z_m* from Simpson on the dense output");
    VB_ASSERT_CLOSE(s2 / s0, r.Tm, 1e-7, 0, "T_m* from Simpson on the dense output");
    assert_int_equal(vb_profile_eval(&prof, 0.0, &eta, &T), VB_OK);
    VB_ASSERT_CLOSE(eta, r.eta0, 1e-15, 0, "profile starts at eta0");
    VB_ASSERT_CLOSE(T, r.T0, 1e-15, 0, "profile starts at T0");
    assert_int_equal(vb_profile_eval(&prof, 50.0, &eta, &T), VB_OK);
    assert_int_equal(vb_profile_eval(&prof, 50.01, &eta, &T), VB_ERR_OUT_OF_DOMAIN);
    assert_int_equal(vb_profile_eval(&prof, -0.01, &eta, &T), VB_ERR_OUT_OF_DOMAIN);
    assert_int_equal(vb_profile_eval(&prof, NAN, &eta, &T), VB_ERR_OUT_OF_DOMAIN);
    assert_true(r.n_rhs_last > 0 && r.work.n_rhs > r.n_rhs_last && r.work.n_shots > 2);
}

/* rtol 1e-8 and 1e-10 agree to 1e-6 relative on z_m* and T_m*, for every law and input that solves. */
static void test_converged(void **state)
{
    int law, in, i;
    (void)state;
    for (law = 0; law < VB_FLUX_COUNT; ++law)
        for (in = 0; in < 3; ++in)
            for (i = 0; i < 3; ++i) {
                vb_params p = vb_paper_params();
                vb_result a, b;
                int st;
                if (law != 0 && in != 0) continue;
                p.flux = (vb_flux_law)law;
                p.input = (vb_energy_input)in;
                p.V = TABLE1_V[i];
                p.rtol = 1e-8;
                st = vb_solve(&p, &a, NULL);
                if (st == VB_ERR_TOO_DENSE) continue; /* Fourier at V* = 0.74: checked below */
                assert_int_equal(st, VB_OK);
                p.rtol = 1e-10;
                assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
                VB_ASSERT_CLOSE(a.zm, b.zm, 1e-6, 0, "z_m* at rtol 1e-8 vs 1e-10");
                VB_ASSERT_CLOSE(a.Tm, b.Tm, 1e-6, 0, "T_m* at rtol 1e-8 vs 1e-10");
                assert_true(fabs(b.flux_residual) <= 1e-10 && fabs(b.number_residual) <= 1e-10);
            }
}

/* The answer does not depend on the tolerance's luck: loose tolerances stay near the tight answer
   (the trap of docs/model.md: converging onto a collapse jump would be off by percents). */
static void test_loose_tolerance_same_root(void **state)
{
    int law;
    (void)state;
    for (law = 0; law < 2; ++law) {
        vb_params p = vb_paper_params();
        vb_result a, b;
        p.flux = (vb_flux_law)law;
        p.rtol = 1e-4;
        assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
        p.rtol = 1e-11;
        assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
        VB_ASSERT_CLOSE(a.zm, b.zm, 1e-3, 0, "rtol 1e-4 within 0.1 % of rtol 1e-11");
        VB_ASSERT_CLOSE(a.Tm, b.Tm, 1e-3, 0, "rtol 1e-4 within 0.1 % of rtol 1e-11");
    }
}

/* Physics the paper states: both z_m* and T_m* rise with V* and fall with N; no wall loss (e_w = 1) raises
   both (figure 8); Kumaran's input never extracts energy, so it gives a hotter bed than Warr-Huntley. */
static void test_trends(void **state)
{
    vb_params p = vb_paper_params();
    vb_result base, hotter, more, nowall, kum;
    (void)state;
    assert_int_equal(vb_solve(&p, &base, NULL), VB_OK);
    p.V = 1.3;
    assert_int_equal(vb_solve(&p, &hotter, NULL), VB_OK);
    p = vb_paper_params();
    p.N = 1000;
    assert_int_equal(vb_solve(&p, &more, NULL), VB_OK);
    p = vb_paper_params();
    p.e_w = 1.0;
    assert_int_equal(vb_solve(&p, &nowall, NULL), VB_OK);
    p = vb_paper_params();
    p.input = VB_INPUT_KUMARAN;
    assert_int_equal(vb_solve(&p, &kum, NULL), VB_OK);
    assert_true(hotter.zm > base.zm && hotter.Tm > base.Tm);
    assert_true(more.zm < base.zm && more.Tm < base.Tm);
    assert_true(nowall.zm > base.zm && nowall.Tm > base.Tm);
    assert_true(kum.Tm > base.Tm);
}

static void expect_invalid(vb_params p, int code)
{
    vb_result r;
    memset(&r, 0x7f, sizeof r);
    assert_int_equal(vb_solve(&p, &r, NULL), code);
    assert_int_equal(r.status, code);
    VB_ASSERT_CLOSE(r.zm, 0.0, 0, 0, "no half-written result");
    VB_ASSERT_CLOSE(r.eta0, 0.0, 0, 0, "no half-written result");
}

static void test_invalid_inputs(void **state)
{
    vb_params d = vb_paper_params(), p;
    (void)state;
    p = d; p.N = 0; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.N = -5; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.R = 0.5; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.V = 0; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.V = -1; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.e = 0; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.e = 1.01; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.e_w = -0.2; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.e_b = 1.5; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.N = NAN; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.V = INFINITY; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.e = NAN; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.z_top = -1; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.rtol = 0.5; expect_invalid(p, VB_ERR_INVALID_ARGUMENT);
    p = d; p.e = 0.1; expect_invalid(p, VB_ERR_ILL_POSED);
    assert_int_equal(vb_solve(NULL, NULL, NULL), VB_ERR_INVALID_ARGUMENT);
}

/* More grains than the model's cell holds: the base layer would need eta = 1/4. A distinct code. */
static void test_too_dense(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    (void)state;
    p.N = 5000;
    expect_invalid(p, VB_ERR_TOO_DENSE);
    p = vb_paper_params();
    p.flux = VB_FLUX_FOURIER;
    p.V = 0.74; /* the Fourier law's dense layer reaches eta = 1/4 below N = 700 (README) */
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    p.N = 600;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(r.N, 600.0, 1e-8, 0, "the same law solves a lighter bed");
}

static void test_profile_capacity(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    int needed;
    (void)state;
    vb_profile_init(&prof, nodes, 10);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_ERR_PROFILE_CAPACITY);
    assert_int_equal(prof.count, 0);
    assert_true(prof.needed > 10);
    needed = prof.needed;
    vb_profile_init(&prof, nodes, needed);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_int_equal(prof.count, needed);
}

/* Bulk-only and profile solves report the same numbers (the profile is only a recording). */
static void test_bulk_equals_profile_solve(void **state)
{
    vb_params p = vb_paper_params();
    vb_result a, b;
    vb_profile prof;
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
    assert_int_equal(vb_solve(&p, &b, &prof), VB_OK);
    VB_ASSERT_CLOSE(a.zm, b.zm, 0, 0, "identical arithmetic with or without a profile");
    VB_ASSERT_CLOSE(a.Tm, b.Tm, 0, 0, "identical arithmetic with or without a profile");
}

/* The status and warning lists are walked as the header defines them (VB_STATUS_LIST, VB_WARNING_LIST):
   codes run 0, -1, ... without a gap up to VB_STATUS_END_, and every one has its own short name (the CLI's
   "status", so lower case and underscores only) and its own message. A code added without a name or
   message, a duplicate, or a gap in the numbering fails here. */
#define VB_TEST_STATUS_ROW(name, value, shortname, message) {name, value, shortname, message},
#define VB_TEST_WARN_ROW(name, value, shortname, message) {name, value, shortname, message},
typedef struct { int code, value; const char *name, *message; } status_row;

/* The law lists: values 0..count-1 in order, words unique and made of [a-z0-9-] (they are CLI words),
   parse and name inverse to each other, nothing outside; an unknown law is refused by vb_params_problem
   (never solved as another law) and the dispatchers give NaN for it, not a fallback law's value. */
typedef struct choice_row {
    int value;
    const char *word, *what;
} choice_row;
#define VB_TEST_CHOICE_ROW(name, value, word, what) {value, word, what},
static void check_family(vb_choice fam, const choice_row *rows, int n)
{
    int i, j;
    const char *c;
    assert_int_equal(vb_choice_count(fam), n);
    for (i = 0; i < n; ++i) {
        assert_int_equal(rows[i].value, i);
        assert_string_equal(vb_choice_name(fam, i), rows[i].word);
        assert_string_equal(vb_choice_what(fam, i), rows[i].what);
        assert_int_equal(vb_choice_parse(fam, rows[i].word), i);
        for (c = rows[i].word; *c; ++c) assert_true((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '-');
        for (j = 0; j < i; ++j) assert_string_not_equal(rows[i].word, rows[j].word);
    }
    assert_null(vb_choice_name(fam, n));
    assert_null(vb_choice_name(fam, -1));
    assert_int_equal(vb_choice_parse(fam, "no-such-law"), -1);
    assert_int_equal(vb_choice_parse(fam, NULL), -1);
}

static void test_choice_lists(void **state)
{
    static const choice_row flux[] = {VB_FLUX_LAW_LIST(VB_TEST_CHOICE_ROW)};
    static const choice_row input[] = {VB_ENERGY_INPUT_LIST(VB_TEST_CHOICE_ROW)};
    static const choice_row eos[] = {VB_EOS_LIST(VB_TEST_CHOICE_ROW)};
    static const choice_row top[] = {VB_TOP_LIST(VB_TEST_CHOICE_ROW)};
    static const choice_row branch[] = {VB_BRANCH_LIST(VB_TEST_CHOICE_ROW)};
    static const choice_row integ[] = {VB_INTEGRATOR_LIST(VB_TEST_CHOICE_ROW)};
    static const choice_row wall[] = {VB_WALL_LOSS_LIST(VB_TEST_CHOICE_ROW)};
    vb_params p = vb_params_default();
    double ie = 1.0;
    (void)state;
    check_family(VB_CHOICE_FLUX, flux, (int)(sizeof flux / sizeof flux[0]));
    check_family(VB_CHOICE_INPUT, input, (int)(sizeof input / sizeof input[0]));
    check_family(VB_CHOICE_EOS, eos, (int)(sizeof eos / sizeof eos[0]));
    check_family(VB_CHOICE_TOP, top, (int)(sizeof top / sizeof top[0]));
    check_family(VB_CHOICE_BRANCH, branch, (int)(sizeof branch / sizeof branch[0]));
    check_family(VB_CHOICE_INTEGRATOR, integ, (int)(sizeof integ / sizeof integ[0]));
    check_family(VB_CHOICE_WALL_LOSS, wall, (int)(sizeof wall / sizeof wall[0]));
    assert_int_equal(vb_choice_count(VB_CHOICE_COUNT), 0);
    assert_null(vb_choice_name(VB_CHOICE_COUNT, 0));
    /* unknown values: refused, and NaN from the dispatchers rather than another law's number */
    p.flux = VB_FLUX_COUNT;
    assert_non_null(vb_params_problem(&p));
    assert_true(isnan(vb_energy_flux(VB_FLUX_COUNT, VB_EOS_CARNAHAN_STARLING, 0.9, 0.1, 1.0, -0.5)));
    assert_true(isnan(vb_deta_dz(VB_EOS_COUNT, 0.1, 1.0, -0.5)));
    assert_true(isnan(vb_wall_loss_eval(VB_WALL_LOSS_COUNT, 0.1, 1.0, 0.91, 0.68, 14.0)));
    assert_int_equal(vb_energy_input_eval(VB_INPUT_COUNT, 1.0, 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_energy_input_eval(VB_INPUT_SINE, 1.0, 1.0, 0.9, &ie), VB_ERR_INVALID_ARGUMENT); /* needs a table */
}

static void test_status_strings(void **state)
{
    static const status_row status[] = {VB_STATUS_LIST(VB_TEST_STATUS_ROW)};
    static const status_row warn[] = {VB_WARNING_LIST(VB_TEST_WARN_ROW)};
    int n = (int)(sizeof status / sizeof status[0]), nw = (int)(sizeof warn / sizeof warn[0]), i, j;
    const char *c;
    (void)state;
    assert_int_equal(VB_STATUS_END_, -n);
    for (i = 0; i < n; ++i) {
        assert_int_equal(status[i].code, -i); /* the list is in order, no gaps */
        assert_string_equal(vb_status_name(-i), status[i].name);
        assert_string_equal(vb_status_string(-i), status[i].message);
        assert_true(strlen(status[i].message) >= 7); /* "success" is the shortest */
        for (c = status[i].name; *c; ++c) assert_true((*c >= 'a' && *c <= 'z') || *c == '_');
        for (j = 0; j < i; ++j) {
            assert_string_not_equal(status[i].name, status[j].name);
            assert_string_not_equal(status[i].message, status[j].message);
        }
    }
    /* outside the list */
    assert_string_equal(vb_status_name(VB_STATUS_END_), "unknown");
    assert_string_equal(vb_status_string(1), "unknown status code");
    assert_string_equal(vb_status_string(12345), "unknown status code");
    /* warnings: one bit each, 1, 2, 4, ..., VB_WARN_COUNT_ of them */
    assert_int_equal(VB_WARN_COUNT_, nw);
    for (i = 0; i < nw; ++i) {
        assert_int_equal(warn[i].code, 1 << i);
        assert_string_equal(vb_warning_name(1 << i), warn[i].name);
        assert_string_equal(vb_warning_string(1 << i), warn[i].message);
        for (j = 0; j < i; ++j) assert_string_not_equal(warn[i].name, warn[j].name);
    }
    assert_null(vb_warning_name(1 << nw));
    assert_null(vb_warning_string(3)); /* one bit at a time */
    assert_string_equal(vb_version(), VB_VERSION_STRING);
}

/* A controller's path: V* drifting by 1e-4 a step, each solve warm-started from the last (vb_params_warm_start
   copies its V* and its tangent, the secant of its own warm step, and moves the start by the solution's own
   remaining Newton step). Each step lands on the cold solve's bed within the rtol-1e-8 solve error (2e-7, as
   above) and, once the path has a tangent, takes at most two shots (one or two full-tolerance shots: measured
   1.0-2.0 final-shot units on the Table 1 beds, docs/performance.md); tangent_V is the secant, near the
   paper's table 2 scaling (d ln eta0 / d ln V* about -1.3, d ln T0 / d ln V* about 1.75). */
static void test_warm_path_along_the_tangent(void **state)
{
    int i, k;
    (void)state;
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_paper_params();
        vb_result r, cold;
        p.V = TABLE1_V[i];
        p.z_top = VB_ZTOP_OPEN; /* (a cut at 50 adds its truncation estimate's two shots to every solve) */
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        for (k = 0; k < 6; ++k) {
            vb_params q = p, c;
            q.V = p.V * (1.0 + 1e-4);
            vb_params_warm_start(&q, &r);
            assert_int_equal(vb_solve(&q, &r, NULL), VB_OK);
            c = q;
            c.guess_eta0 = c.guess_T0 = 0.0;
            assert_int_equal(vb_solve(&c, &cold, NULL), VB_OK);
            VB_ASSERT_CLOSE(r.zm, cold.zm, 2e-7, 0, "a warm step of the path: the cold solve's bed");
            VB_ASSERT_CLOSE(r.Tm, cold.Tm, 2e-7, 0, "a warm step of the path: the cold solve's bed");
            if (k >= 2) assert_true(r.work.n_shots <= 2);
            p = q;
        }
        assert_true(r.tangent_V[0] < -0.3 && r.tangent_V[0] > -3.0);
        assert_true(r.tangent_V[1] > 0.5 && r.tangent_V[1] < 3.0);
    }
}

/* Along a controller's path of 1 % steps in V* the result carries the cubic through its last four
   solutions (tangent_V at V*, curvature_V and cubic_V, V_before the two previous V*), the next start's
   predictor. Against central differences (h = 0.01 in ln V*) of cold solves at rtol 1e-12: the slope to 2e-4
   (the reference's own error, and the cubic's smaller one, are about x''' h^2 / 6 ~ 1e-4; measured at most 8e-5)
   and ten times closer than the bare secant of the last step (whose error is the curvature times half the
   step, 2e-3 to 5e-3 here); the curvature (half the second derivative) to 1.5e-2 (the divided difference is
   centred a step back: x''' h ~ 1e-2; measured at most 7e-3). */
static void log_base_state(double V, double *l_eta0, double *l_T0)
{
    vb_params p = vb_paper_params();
    vb_result r;
    p.V = V;
    p.z_top = VB_ZTOP_OPEN;
    p.rtol = 1e-12;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    *l_eta0 = log(r.eta0);
    *l_T0 = log(r.T0);
}

static void test_warm_path_curvature(void **state)
{
    int i, k, j;
    (void)state;
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_paper_params();
        vb_result r;
        const double h = 0.01;
        double x0[2], xp[2], xm[2], prev_V = 0.0, secant[2] = {0.0, 0.0};
        p.V = TABLE1_V[i];
        p.z_top = VB_ZTOP_OPEN;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        for (k = 0; k < 4; ++k) {
            vb_params q = p;
            vb_result before = r;
            q.V = p.V * exp(h);
            vb_params_warm_start(&q, &r);
            assert_int_equal(vb_solve(&q, &r, NULL), VB_OK);
            secant[0] = log(r.eta0 / before.eta0) / h;
            secant[1] = log(r.T0 / before.T0) / h;
            prev_V = p.V;
            p = q;
        }
        VB_ASSERT_CLOSE(r.V_before[0], prev_V, 1e-15, 0, "the node before this one");
        VB_ASSERT_CLOSE(r.V_before[1], prev_V / exp(h), 1e-14, 0, "and the one before it");
        log_base_state(p.V, &x0[0], &x0[1]);
        log_base_state(p.V * exp(h), &xp[0], &xp[1]);
        log_base_state(p.V * exp(-h), &xm[0], &xm[1]);
        for (j = 0; j < 2; ++j) {
            double t = (xp[j] - xm[j]) / (2.0 * h), c = (xp[j] - 2.0 * x0[j] + xm[j]) / (2.0 * h * h);
            VB_ASSERT_CLOSE(r.tangent_V[j], t, 0, 2e-4, "the slope of the path's cubic at V*");
            assert_true(fabs(r.tangent_V[j] - t) < 0.1 * fabs(secant[j] - t));
            VB_ASSERT_CLOSE(r.curvature_V[j], c, 0, 1.5e-2, "its second divided difference");
        }
    }
}

/* Warm starts land on the same bed as a cold solve (to the tolerance) for less work; a bad guess falls back
   to the cold path and still finds the right bed. */
static void test_warm_start(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_paper_params();
        vb_result prev, cold, warm, warm2;
        p.V = 0.99 * TABLE1_V[i];
        assert_int_equal(vb_solve(&p, &prev, NULL), VB_OK);
        p.V = TABLE1_V[i];
        assert_int_equal(vb_solve(&p, &cold, NULL), VB_OK);
        vb_params_warm_start(&p, &prev);
        assert_int_equal(vb_solve(&p, &warm, NULL), VB_OK);
        VB_ASSERT_CLOSE(warm.zm, cold.zm, 2e-7, 0, "warm and cold agree within the rtol-1e-8 solve error");
        VB_ASSERT_CLOSE(warm.Tm, cold.Tm, 2e-7, 0, "warm and cold agree within the rtol-1e-8 solve error");
        assert_true(fabs(warm.flux_residual) <= p.rtol && fabs(warm.number_residual) <= p.rtol);
        assert_true(warm.work.n_rhs < cold.work.n_rhs);
        p.guess_jac[0][0] = p.guess_jac[0][1] = p.guess_jac[1][0] = p.guess_jac[1][1] = 0.0; /* eta0, T0 only */
        assert_int_equal(vb_solve(&p, &warm2, NULL), VB_OK);
        VB_ASSERT_CLOSE(warm2.zm, cold.zm, 2e-7, 0, "guess without Jacobian: same bed");
        p.guess_eta0 = 0.2449; /* far off: the polish fails and the cold path takes over */
        p.guess_T0 = 40.0;
        assert_int_equal(vb_solve(&p, &warm2, NULL), VB_OK);
        VB_ASSERT_CLOSE(warm2.zm, cold.zm, 2e-7, 0, "a bad guess still converges to the right bed");
    }
}

/* The error estimate bounds the true error against a solve at rtol 1e-12 (whose own error is ~1e-13), for
   a lid at the paper's z_top = 50 (integration and root errors only) and for the open cell (where the
   analytic tail's error adds), and it is not uselessly loose: below 100 rtol. */
static void test_error_estimate(void **state)
{
    static const double tols[] = {1e-4, 1e-6, 1e-8};
    int i, k, open;
    (void)state;
    for (open = 0; open < 2; ++open)
        for (i = 0; i < 3; ++i) {
            vb_params p = vb_params_default();
            vb_result ref, r;
            if (!open) {
                p.z_top = VB_ZTOP_PAPER;
                p.lid = 1;
                p.e_lid = 1.0; /* elastic: J = 0 at z_top, the paper's model without a truncation estimate */
            }
            p.V = TABLE1_V[i];
            p.rtol = 1e-12;
            assert_int_equal(vb_solve(&p, &ref, NULL), VB_OK);
            for (k = 0; k < 3; ++k) {
                p.rtol = tols[k];
                assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
                VB_ASSERT_FINITE(r.err_zm);
                assert_true(r.err_zm > 0.0 && r.err_Tm > 0.0);
                if (!(fabs(r.zm - ref.zm) <= r.err_zm) || !(fabs(r.Tm - ref.Tm) <= r.err_Tm))
                    fail_msg("%s V* %.3f rtol %g: |dzm| %.3g vs est %.3g, |dTm| %.3g vs est %.3g", open ? "open" : "lid",
                             p.V, tols[k], fabs(r.zm - ref.zm), r.err_zm, fabs(r.Tm - ref.Tm), r.err_Tm);
                assert_true(r.err_zm < 100.0 * tols[k] * r.zm);
                assert_true(r.err_Tm < 100.0 * tols[k] * r.Tm);
            }
        }
}

static void test_presets(void **state)
{
    vb_params p = vb_paper_params();
    (void)state;
    assert_int_equal(vb_params_preset(&p, VB_PRESET_FAST), VB_OK);
    VB_ASSERT_CLOSE(p.rtol, 1e-5, 0, 0, "fast");
    assert_int_equal(vb_params_preset(&p, VB_PRESET_PRECISE), VB_OK);
    VB_ASSERT_CLOSE(p.rtol, 1e-11, 0, 0, "precise");
    assert_int_equal(vb_params_preset(&p, VB_PRESET_DEFAULT), VB_OK);
    VB_ASSERT_CLOSE(p.rtol, 1e-8, 0, 0, "default");
    assert_int_equal(vb_params_preset(&p, (vb_preset)9), VB_ERR_INVALID_ARGUMENT);
}

/* Re-solving from a solution verifies it: one cheap shot finds it within its noise, one shot at full
   tolerance confirms it (2 shots, the numbers of the first solve within its error). A guess off by 1e-4 is
   not a solution at rtol 1e-8: it fails the verification and Newton runs from it to the same bed. */
static void test_verify_first(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_params_default();
        vb_result a, b, c;
        p.V = TABLE1_V[i];
        assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
        p.guess_eta0 = a.eta0;
        p.guess_T0 = a.T0;
        assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
        assert_int_equal(b.work.n_shots, 2);
        VB_ASSERT_CLOSE(b.zm, a.zm, 0, a.err_zm, "the same solution, within the first solve's error");
        VB_ASSERT_CLOSE(b.Tm, a.Tm, 0, a.err_Tm, "the same solution, within the first solve's error");
        p.guess_T0 = a.T0 * (1.0 + 1e-4);
        assert_int_equal(vb_solve(&p, &c, NULL), VB_OK);
        assert_true(c.work.n_shots > 2);
        VB_ASSERT_CLOSE(c.zm, a.zm, 0, a.err_zm + c.err_zm, "Newton from a near guess: the same bed");
    }
}

/* A cold solve starts from the isothermal atmosphere's (eta0, T0): on the Table 1 beds it lands within
   10-40 % of the solution, on its hot side, so Newton needs no collapsed shots and no nested search: at
   most 10 shots (the nested search alone took 12-14). Counts, not times: deterministic. */
static void test_cold_start_from_atmosphere(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_params_default();
        vb_result r;
        p.V = TABLE1_V[i];
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        if (r.work.n_shots > 10) fail_msg("V* = %g: %ld shots for a cold solve", p.V, r.work.n_shots);
    }
}

/* Work that is bounded by the bed, not by the caps. A shot whose base sits at the collapse threshold
   (eta0 within 1e-6 of 1/4: the coarse search's upper end) is a collapse at once, without a step: before,
   it crept towards the pole to the step cap (~90 000 right-hand sides a shot) and the paper's bed at V* 0.27
   took 2.1 million right-hand sides (now ~11 000; 2e5 leaves room for any change of strategy that is not
   a return of that creep). A target search shares twice one solve's caps: the paper's out-of-reach z_m* 1
   stays a verdict (target_out_of_reach, not work_limit) and within that budget plus one final shot. */
static void test_bounded_work(void **state)
{
    vb_params p = vb_paper_params(), op;
    vb_model m;
    vb_shot sh;
    vb_result r;
    (void)state;
    assert_int_equal(vb_model_init(&m, &p), VB_OK);
    assert_int_equal(vb_shoot(&m, VB__ETA_COLLAPSE, 1.5, &sh, NULL), VB_OK);
    assert_int_equal(sh.outcome, VB_SHOT_COLLAPSED_ETA);
    assert_true(sh.n_rhs == 0 && sh.z_end == 0.0);
    assert_true(sh.residual > 1.0); /* on the collapsed side: never a root */
    p.V = 0.27;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.work.n_rhs < 200000);
    p = vb_paper_params();
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 1.0, 0.0, &op, &r), VB_ERR_TARGET_OUT_OF_REACH);
    assert_true(r.work.n_rhs <= 2 * VB_MAX_RHS + 16 * VB_MAX_STEPS && r.work.n_shots <= 2 * VB_MAX_SHOTS + 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table1),
        cmocka_unit_test(test_conditions_and_profile_quadrature),
        cmocka_unit_test(test_converged),
        cmocka_unit_test(test_loose_tolerance_same_root),
        cmocka_unit_test(test_trends),
        cmocka_unit_test(test_invalid_inputs),
        cmocka_unit_test(test_too_dense),
        cmocka_unit_test(test_profile_capacity),
        cmocka_unit_test(test_bulk_equals_profile_solve),
        cmocka_unit_test(test_status_strings),
        cmocka_unit_test(test_choice_lists),
        cmocka_unit_test(test_warm_start),
        cmocka_unit_test(test_warm_path_along_the_tangent),
        cmocka_unit_test(test_warm_path_curvature),
        cmocka_unit_test(test_verify_first),
        cmocka_unit_test(test_cold_start_from_atmosphere),
        cmocka_unit_test(test_error_estimate),
        cmocka_unit_test(test_presets),
        cmocka_unit_test(test_bounded_work),
    };
    return cmocka_run_group_tests_name("solver", tests, NULL, NULL);
}
