/* Sweeps and scaling laws (section 6): vb_sweep equals independent cold solves point by point and costs
   less; vb_scaling_fit recovers known exponents exactly from a synthetic power-law grid, its standard errors
   match an independent closed form, it skips failed points, and it rejects grids it cannot fit; on the paper's
   grid the exponents are finite and near Table 2; with e_w = 1 every bed is hotter and taller (Figure 8). */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#define NN 4
#define NV 6
static const double GN[NN] = {350.0, 500.0, 700.0, 1000.0};
static double GV[NV]; /* 0.74:1.544:6, as the CLI's default grid */

static int setup_grid(void **state)
{
    int j;
    (void)state;
    for (j = 0; j < NV; ++j) GV[j] = 0.74 + (1.544 - 0.74) * j / (NV - 1.0);
    return 0;
}

/* A synthetic grid: zm = 3 N^-0.5 V^1.3, Tm = 2 N^-0.9 V^1.7, status ok (a vb_result filled by hand). */
static void fill_synthetic(vb_result *g, const double *N, int nN, const double *V, int nV)
{
    int i, j;
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            vb_result *r = &g[i * nV + j];
            memset(r, 0, sizeof *r);
            r->status = VB_OK;
            r->zm = 3.0 * pow(N[i], -0.5) * pow(V[j], 1.3);
            r->Tm = 2.0 * pow(N[i], -0.9) * pow(V[j], 1.7);
        }
}

/* Every point of a sweep is the bed a cold solve finds: 10 rtol relative on z_m*, T_m*, eta0, T0* (both
   are converged to rtol from different starts; measured differences are up to 2e-8 = 2 rtol), and for
   a Knudsen top the same z_c. */
static void check_sweep_equals_cold(vb_top top)
{
    static vb_result grid[NN * NV];
    vb_params base = vb_paper_params();
    int i, j;
    base.top = top;
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, grid), VB_OK);
    for (i = 0; i < NN; ++i)
        for (j = 0; j < NV; ++j) {
            vb_params p = base;
            vb_result c;
            const vb_result *w = &grid[i * NV + j];
            const double tol = 10.0 * base.rtol;
            p.N = GN[i];
            p.V = GV[j];
            assert_int_equal(w->status, VB_OK);
            assert_int_equal(vb_solve(&p, &c, NULL), VB_OK);
            VB_ASSERT_CLOSE(w->zm, c.zm, tol, 0, "sweep z_m* = cold solve, 10 rtol");
            VB_ASSERT_CLOSE(w->Tm, c.Tm, tol, 0, "sweep T_m* = cold solve, 10 rtol");
            VB_ASSERT_CLOSE(w->eta0, c.eta0, tol, 0, "sweep eta0 = cold solve, 10 rtol");
            VB_ASSERT_CLOSE(w->T0, c.T0, tol, 0, "sweep T0* = cold solve, 10 rtol");
            VB_ASSERT_CLOSE(w->N, GN[i], base.rtol, 0, "sweep point holds its own N");
            assert_int_equal(w->has_zc, c.has_zc);
            VB_ASSERT_CLOSE(w->zc, c.zc, tol, 0, "sweep z_c = cold solve, 10 rtol");
        }
}

static void test_sweep_equals_cold_hydro(void **state)
{
    (void)state;
    check_sweep_equals_cold(VB_TOP_HYDRO);
}

static void test_sweep_equals_cold_knudsen(void **state)
{
    (void)state;
    check_sweep_equals_cold(VB_TOP_KNUDSEN_V);
    check_sweep_equals_cold(VB_TOP_KNUDSEN_R);
}

/* A warm-started sweep costs measurably less per solve than independent cold solves: each solve starts
   from its neighbour's solution and Jacobian (guesses from the parallelogram rule or the row's secant), so
   it skips the cold start and the finite-difference Jacobian. The last Newton shots at full tolerance
   dominate either way, and a cold start from the isothermal atmosphere is itself a short Newton run, hence
   the bound: at most 0.9 of the cold cost in right-hand sides. */
static void test_sweep_cheaper_than_cold(void **state)
{
    static vb_result grid[NN * NV];
    vb_params base = vb_paper_params();
    long warm = 0, cold = 0;
    int i, j;
    (void)state;
    /* the second-solution search costs the same warm or cold (it follows the curve from the answer) and
       runs on this grid's densest beds: it would only dilute the warm start's saving measured here */
    base.second_check = VB_SECOND_NEVER;
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, grid), VB_OK);
    for (i = 0; i < NN; ++i)
        for (j = 0; j < NV; ++j) {
            vb_params p = base;
            vb_result c;
            p.N = GN[i];
            p.V = GV[j];
            assert_int_equal(vb_solve(&p, &c, NULL), VB_OK);
            warm += grid[i * NV + j].work.n_rhs;
            cold += c.work.n_rhs;
        }
    print_message("sweep 4x6 (hydro): %ld RHS warm, %ld cold, %.0f vs %.0f per solve (ratio %.3f)\n", warm, cold,
                  warm / (double)(NN * NV), cold / (double)(NN * NV), warm / (double)cold);
    if (!(warm < 0.9 * cold))
        fail_msg("warm-started sweep: %ld RHS evaluations, cold solves %ld (ratio %.3f, need < 0.9)", warm, cold,
                 warm / (double)cold);
}

/* vb_sweep_point is vb_sweep one point at a time: the same grid bit for bit (the same guesses from the same
   neighbours), and bad arguments are refused. */
static void test_sweep_point_equals_sweep(void **state)
{
    static vb_result a[NN * NV], b[NN * NV];
    vb_params base = vb_paper_params();
    int i, j;
    (void)state;
    base.rtol = 1e-6; /* cheap: the comparison is exact at any tolerance */
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, a), VB_OK);
    for (i = 0; i < NN; ++i)
        for (j = 0; j < NV; ++j) assert_int_equal(vb_sweep_point(&base, GN, GV, NV, i, j, b), VB_OK);
    for (i = 0; i < NN * NV; ++i) {
        assert_true(a[i].zm == b[i].zm && a[i].Tm == b[i].Tm);
        assert_int_equal(a[i].work.n_rhs, b[i].work.n_rhs);
    }
    assert_int_equal(vb_sweep_point(&base, GN, GV, NV, 0, NV, b), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_sweep_point(NULL, GN, GV, NV, 0, 0, b), VB_ERR_INVALID_ARGUMENT);
}

/* The step the sweep takes most often: the left neighbour, V* lower by 0.16, as vb_sweep_point carries it
   (T0* ~ V*^1.75, eta0 ~ V*^-1.3). The warm start takes fewer shots than a cold solve, and no more work: on
   this bed the cold start (the atmosphere's guess) is as good (measured: 9 shots, 3129 RHS warm against 10,
   3062 cold), so the bound allows 5 %, about one cheap shot. */
static void test_warm_start_from_lower_V(void **state)
{
    static vb_result grid[2];
    vb_params p = vb_paper_params();
    vb_result cold;
    double N = 700.0, V[2];
    (void)state;
    p.second_check = VB_SECOND_NEVER; /* eta_max is 0.13-0.15 here: the search would run in both, equally */
    V[0] = GV[0];
    V[1] = GV[1];
    assert_int_equal(vb_sweep_point(&p, &N, V, 2, 0, 0, grid), VB_OK);
    assert_int_equal(vb_sweep_point(&p, &N, V, 2, 0, 1, grid), VB_OK);
    p.V = GV[1];
    assert_int_equal(vb_solve(&p, &cold, NULL), VB_OK);
    VB_ASSERT_CLOSE(grid[1].zm, cold.zm, 10.0 * p.rtol, 0, "same bed, 10 rtol");
    if (!(grid[1].work.n_shots < cold.work.n_shots && grid[1].work.n_rhs <= 1.05 * cold.work.n_rhs))
        fail_msg("warm start from V* = %.4f to %.4f (N = 700): %ld shots, %ld RHS; cold: %ld shots, %ld RHS", GV[0], GV[1],
                 grid[1].work.n_shots, grid[1].work.n_rhs, cold.work.n_shots, cold.work.n_rhs);
}

/* Exact power laws come back exactly: exponents to 1e-12 (round-off of a 3x3 normal-equation solve on
   ln N ~ 6-7: measured 7e-14), standard errors ~0 (below 1e-12), every local slope equal to the exponent. */
static void test_fit_synthetic_exact(void **state)
{
    static vb_result g[NN * NV];
    vb_scaling s;
    (void)state;
    fill_synthetic(g, GN, NN, GV, NV);
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, g, &s), VB_OK);
    assert_int_equal(s.n_points, NN * NV);
    VB_ASSERT_CLOSE(s.zm_N, -0.5, 0, 1e-12, "exact zm N exponent");
    VB_ASSERT_CLOSE(s.zm_V, 1.3, 0, 1e-12, "exact zm V exponent");
    VB_ASSERT_CLOSE(s.Tm_N, -0.9, 0, 1e-12, "exact Tm N exponent");
    VB_ASSERT_CLOSE(s.Tm_V, 1.7, 0, 1e-12, "exact Tm V exponent");
    VB_ASSERT_CLOSE(s.err_zm_N, 0.0, 0, 1e-12, "no residual, no error");
    VB_ASSERT_CLOSE(s.err_zm_V, 0.0, 0, 1e-12, "no residual, no error");
    VB_ASSERT_CLOSE(s.err_Tm_N, 0.0, 0, 1e-12, "no residual, no error");
    VB_ASSERT_CLOSE(s.err_Tm_V, 0.0, 0, 1e-12, "no residual, no error");
    VB_ASSERT_CLOSE(s.zm_N_lo, -0.5, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.zm_N_hi, -0.5, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.zm_V_lo, 1.3, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.zm_V_hi, 1.3, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.Tm_N_lo, -0.9, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.Tm_N_hi, -0.9, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.Tm_V_lo, 1.7, 0, 1e-12, "local slopes all equal");
    VB_ASSERT_CLOSE(s.Tm_V_hi, 1.7, 0, 1e-12, "local slopes all equal");

    /* a failed point (garbage in its fields) is left out of the fit and of the local slopes */
    g[1 * NV + 2].status = VB_ERR_TOO_DENSE;
    g[1 * NV + 2].zm = 1e6;
    g[1 * NV + 2].Tm = 1e-6;
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, g, &s), VB_OK);
    assert_int_equal(s.n_points, NN * NV - 1);
    VB_ASSERT_CLOSE(s.zm_N, -0.5, 0, 1e-12, "failed point skipped");
    VB_ASSERT_CLOSE(s.Tm_V, 1.7, 0, 1e-12, "failed point skipped");
    VB_ASSERT_CLOSE(s.zm_N_lo, -0.5, 0, 1e-12, "failed point skipped in the local slopes");
    VB_ASSERT_CLOSE(s.Tm_V_hi, 1.7, 0, 1e-12, "failed point skipped in the local slopes");

    /* the smallest fittable grid: 2 x 2 */
    fill_synthetic(g, GN, 2, GV, 2);
    assert_int_equal(vb_scaling_fit(GN, 2, GV, 2, g, &s), VB_OK);
    VB_ASSERT_CLOSE(s.zm_N, -0.5, 0, 1e-12, "2 x 2 grid");
    VB_ASSERT_CLOSE(s.Tm_V, 1.7, 0, 1e-12, "2 x 2 grid");
}

/* A range without neighbours is absent, never infinite: N = 350, 3000, 700 in that order with the middle row
   failed (too dense, as the CLI's grid of that name) leaves no solved pair of N neighbours, while the fit
   (two N, two V* solved) and the V* ranges exist. The V* slopes are the exact exponents (1e-12, as above);
   the absent N ranges are 0 with n_N_pairs = 0. On the full grid every neighbour pair counts: (NN-1) NV
   pairs along N and NN (NV-1) along V*. */
static void test_fit_absent_range(void **state)
{
    static const double N3[3] = {350.0, 3000.0, 700.0}, V2[2] = {1.0, 1.5};
    static vb_result g[NN * NV];
    vb_scaling s;
    (void)state;
    fill_synthetic(g, N3, 3, V2, 2);
    g[2].status = g[3].status = VB_ERR_TOO_DENSE;
    assert_int_equal(vb_scaling_fit(N3, 3, V2, 2, g, &s), VB_OK);
    assert_int_equal(s.n_points, 4);
    assert_int_equal(s.n_N_pairs, 0);
    assert_int_equal(s.n_V_pairs, 2);
    VB_ASSERT_CLOSE(s.zm_N, -0.5, 0, 1e-12, "the fit exists without the N ranges");
    VB_ASSERT_CLOSE(s.Tm_V, 1.7, 0, 1e-12, "the fit exists without the N ranges");
    assert_true(s.zm_N_lo == 0.0 && s.zm_N_hi == 0.0 && s.Tm_N_lo == 0.0 && s.Tm_N_hi == 0.0);
    VB_ASSERT_CLOSE(s.zm_V_lo, 1.3, 0, 1e-12, "V* neighbours solved in both rows");
    VB_ASSERT_CLOSE(s.zm_V_hi, 1.3, 0, 1e-12, "V* neighbours solved in both rows");
    VB_ASSERT_CLOSE(s.Tm_V_lo, 1.7, 0, 1e-12, "V* neighbours solved in both rows");
    VB_ASSERT_CLOSE(s.Tm_V_hi, 1.7, 0, 1e-12, "V* neighbours solved in both rows");

    /* a point marked ok but holding no usable z_m* is left out of the slopes as of the fit */
    fill_synthetic(g, N3, 3, V2, 2);
    g[2].zm = -1.0;
    g[3].status = VB_ERR_TOO_DENSE;
    assert_int_equal(vb_scaling_fit(N3, 3, V2, 2, g, &s), VB_OK);
    assert_int_equal(s.n_points, 4);
    assert_int_equal(s.n_N_pairs, 0);
    assert_true(s.zm_N_lo == 0.0 && s.zm_N_hi == 0.0);

    fill_synthetic(g, GN, NN, GV, NV);
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, g, &s), VB_OK);
    assert_int_equal(s.n_N_pairs, (NN - 1) * NV);
    assert_int_equal(s.n_V_pairs, NN * (NV - 1));
}

/* With noise, the fit and its standard errors agree with the closed form for a full factorial grid: after
   centring, ln N and ln V are orthogonal, so b = sum (x - xbar) y / S_xx, var b = s^2 / S_xx with
   s^2 = SSR/(n - 3) and S_xx = sum over all points of (x - xbar)^2. 1e-10 relative: both are sums of ~24 terms
   of size 1 (round-off ~1e-14), the difference of noise and power law cancels nothing. */
static void test_fit_noisy_standard_errors(void **state)
{
    static vb_result g[NN * NV];
    vb_scaling s;
    double xn[NN], xv[NV], mn = 0, mv = 0, Snn = 0, Svv = 0, bn = 0, bv = 0, a, ssr = 0, y[NN * NV], ym = 0;
    int i, j;
    (void)state;
    fill_synthetic(g, GN, NN, GV, NV);
    for (i = 0; i < NN; ++i)
        for (j = 0; j < NV; ++j) { /* deterministic "noise" of a few per cent in z_m* */
            double eps = 0.03 * sin(1.0 + 3.7 * i + 1.3 * j * j);
            g[i * NV + j].zm *= exp(eps);
            y[i * NV + j] = log(g[i * NV + j].zm);
            ym += y[i * NV + j] / (NN * NV);
        }
    for (i = 0; i < NN; ++i) mn += (xn[i] = log(GN[i])) / NN;
    for (j = 0; j < NV; ++j) mv += (xv[j] = log(GV[j])) / NV;
    for (i = 0; i < NN; ++i)
        for (j = 0; j < NV; ++j) {
            Snn += (xn[i] - mn) * (xn[i] - mn);
            Svv += (xv[j] - mv) * (xv[j] - mv);
            bn += (xn[i] - mn) * y[i * NV + j];
            bv += (xv[j] - mv) * y[i * NV + j];
        }
    bn /= Snn;
    bv /= Svv;
    a = ym - bn * mn - bv * mv;
    for (i = 0; i < NN; ++i)
        for (j = 0; j < NV; ++j) {
            double r = y[i * NV + j] - (a + bn * xn[i] + bv * xv[j]);
            ssr += r * r;
        }
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, g, &s), VB_OK);
    VB_ASSERT_CLOSE(s.zm_N, bn, 1e-10, 0, "zm N exponent = closed form");
    VB_ASSERT_CLOSE(s.zm_V, bv, 1e-10, 0, "zm V exponent = closed form");
    VB_ASSERT_CLOSE(s.err_zm_N, sqrt(ssr / (NN * NV - 3) / Snn), 1e-10, 0, "standard error = closed form");
    VB_ASSERT_CLOSE(s.err_zm_V, sqrt(ssr / (NN * NV - 3) / Svv), 1e-10, 0, "standard error = closed form");
    assert_true(s.err_zm_N > 1e-3 && s.err_zm_V > 1e-3); /* the noise shows */
    VB_ASSERT_CLOSE(s.Tm_N, -0.9, 0, 1e-12, "T_m* untouched");
    assert_true(s.zm_N_lo <= s.zm_N && s.zm_N <= s.zm_N_hi);
    assert_true(s.zm_V_lo <= s.zm_V && s.zm_V <= s.zm_V_hi);
}

/* The paper's grid (N = 350..1000 x V* = 0.74:1.544:6), with and without wall dissipation: exponents finite,
   of the physical sign, with standard errors in (0, 0.1), inside their own ranges of local slopes, and
   within twice the paper's +- of its Table 2 values (a regression guard; README compares them exactly). */
static void check_real_fit(double e_w, const double paper[4], const double pm[4])
{
    static vb_result grid[NN * NV];
    vb_params base = vb_paper_params();
    vb_scaling s;
    double ex[4], er[4], lo[4], hi[4];
    int k;
    base.e_w = e_w;
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, grid), VB_OK);
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, grid, &s), VB_OK);
    assert_int_equal(s.n_points, NN * NV);
    ex[0] = s.zm_N; ex[1] = s.zm_V; ex[2] = s.Tm_N; ex[3] = s.Tm_V;
    er[0] = s.err_zm_N; er[1] = s.err_zm_V; er[2] = s.err_Tm_N; er[3] = s.err_Tm_V;
    lo[0] = s.zm_N_lo; lo[1] = s.zm_V_lo; lo[2] = s.Tm_N_lo; lo[3] = s.Tm_V_lo;
    hi[0] = s.zm_N_hi; hi[1] = s.zm_V_hi; hi[2] = s.Tm_N_hi; hi[3] = s.Tm_V_hi;
    print_message("e_w = %g: zm_N %.3f+-%.3f zm_V %.3f+-%.3f Tm_N %.3f+-%.3f Tm_V %.3f+-%.3f\n", e_w, ex[0], er[0], ex[1],
                  er[1], ex[2], er[2], ex[3], er[3]);
    for (k = 0; k < 4; ++k) {
        VB_ASSERT_FINITE(ex[k]);
        VB_ASSERT_FINITE(er[k]);
        assert_true(er[k] > 0.0 && er[k] < 0.1);
        assert_true(lo[k] <= ex[k] && ex[k] <= hi[k]);
        VB_ASSERT_CLOSE(ex[k], paper[k], 0, 2.0 * pm[k], "Table 2, within twice the paper's +-");
    }
    assert_true(ex[0] < 0.0 && ex[2] < 0.0 && ex[1] > 0.0 && ex[3] > 0.0);
}

static void test_fit_real_grid(void **state)
{
    static const double walls[4] = {-0.47, 1.29, -0.87, 1.69}, walls_pm[4] = {0.14, 0.20, 0.04, 0.06};
    static const double nowall[4] = {-0.58, 1.40, -0.99, 1.85}, nowall_pm[4] = {0.17, 0.24, 0.09, 0.11};
    (void)state;
    check_real_fit(0.68, walls, walls_pm);
    check_real_fit(1.0, nowall, nowall_pm);
}

/* Figure 8: without wall dissipation (e_w = 1) every bed is hotter and taller, by 2-40 % in the paper (here
   2.8-35 %; bounds 1-45 %), and the more grains the smaller the increase. */
static void test_no_wall_dissipation(void **state)
{
    static vb_result w[NN * NV], nw[NN * NV];
    vb_params base = vb_paper_params();
    int i, j;
    (void)state;
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, w), VB_OK);
    base.e_w = 1.0;
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, nw), VB_OK);
    for (j = 0; j < NV; ++j)
        for (i = 0; i < NN; ++i) {
            double dz = nw[i * NV + j].zm / w[i * NV + j].zm - 1.0, dT = nw[i * NV + j].Tm / w[i * NV + j].Tm - 1.0;
            assert_true(dz > 0.01 && dz < 0.45);
            assert_true(dT > 0.01 && dT < 0.45);
            if (i > 0) {
                assert_true(dz < nw[(i - 1) * NV + j].zm / w[(i - 1) * NV + j].zm - 1.0);
                assert_true(dT < nw[(i - 1) * NV + j].Tm / w[(i - 1) * NV + j].Tm - 1.0);
            }
        }
}

/* A sweep with beds that cannot be solved: the others are still solved, the return is the first failure, and
   the fit uses the rest. */
static void test_sweep_partial_failure(void **state)
{
    static const double Ns[3] = {350.0, 700.0, 5000.0}, Vs[2] = {1.0, 1.3};
    vb_result g[6];
    vb_params base = vb_paper_params();
    vb_scaling s;
    int k;
    (void)state;
    assert_int_equal(vb_sweep(&base, Ns, 3, Vs, 2, g), VB_ERR_TOO_DENSE);
    for (k = 0; k < 4; ++k) assert_int_equal(g[k].status, VB_OK);
    assert_int_equal(g[4].status, VB_ERR_TOO_DENSE);
    assert_int_equal(g[5].status, VB_ERR_TOO_DENSE);
    assert_int_equal(vb_scaling_fit(Ns, 3, Vs, 2, g, &s), VB_OK);
    assert_int_equal(s.n_points, 4);
    VB_ASSERT_FINITE(s.zm_N);
    VB_ASSERT_FINITE(s.Tm_V);
}

static void test_bad_arguments(void **state)
{
    static vb_result g[NN * NV];
    vb_params base = vb_paper_params(), bad = vb_paper_params();
    vb_scaling s;
    double Nbad[NN] = {0.0, 500.0, 700.0, 1000.0};
    int k;
    (void)state;
    assert_int_equal(vb_sweep(NULL, GN, NN, GV, NV, g), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_sweep(&base, NULL, NN, GV, NV, g), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_sweep(&base, GN, NN, NULL, NV, g), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_sweep(&base, GN, NN, GV, NV, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_sweep(&base, GN, 0, GV, NV, g), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_sweep(&base, GN, NN, GV, -1, g), VB_ERR_INVALID_ARGUMENT);
    bad.e = 1.5; /* every point invalid */
    assert_int_equal(vb_sweep(&bad, GN, 2, GV, 2, g), VB_ERR_INVALID_ARGUMENT);
    for (k = 0; k < 4; ++k) assert_int_equal(g[k].status, VB_ERR_INVALID_ARGUMENT);
    /* a grid point with N <= 0 or V* <= 0 is that point's invalid_argument */
    assert_int_equal(vb_sweep(&base, Nbad, 1, GV, 1, g), VB_ERR_INVALID_ARGUMENT);

    fill_synthetic(g, GN, NN, GV, NV);
    assert_int_equal(vb_scaling_fit(NULL, NN, GV, NV, g, &s), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_scaling_fit(GN, NN, NULL, NV, g, &s), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, NULL, &s), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, g, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_scaling_fit(GN, 0, GV, NV, g, &s), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_scaling_fit(GN, NN, GV, 0, g, &s), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_scaling_fit(GN, 2, GV, 1, g, &s), VB_ERR_INVALID_ARGUMENT); /* 2 points < 4 */
    assert_int_equal(vb_scaling_fit(Nbad, NN, GV, NV, g, &s), VB_ERR_INVALID_ARGUMENT); /* ln 0 */
    for (k = 0; k < NN * NV; ++k) g[k].status = VB_ERR_NO_CONVERGENCE; /* nothing solved */
    assert_int_equal(vb_scaling_fit(GN, NN, GV, NV, g, &s), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(s.n_points, 0);
}

/* A grid with a single N (or V*) value, or with repeated values, cannot determine that exponent: the fit must
   say invalid_argument (the header: "needs at least two N and two V values"), not return numbers. */
static void test_fit_rank_deficient(void **state)
{
    static vb_result g[NN * NV];
    static const double Ndup[2] = {700.0, 700.0}, Vdup[3] = {1.0, 1.0, 1.0};
    vb_scaling s;
    int st;
    (void)state;
    fill_synthetic(g, GN, 1, GV, NV);
    st = vb_scaling_fit(GN, 1, GV, NV, g, &s);
    if (st != VB_ERR_INVALID_ARGUMENT)
        fail_msg("one N value, 6 V*: status %s, zm_N = %g +- %g", vb_status_name(st), s.zm_N, s.err_zm_N);
    fill_synthetic(g, GN, NN, GV, 1);
    st = vb_scaling_fit(GN, NN, GV, 1, g, &s);
    if (st != VB_ERR_INVALID_ARGUMENT)
        fail_msg("4 N values, one V*: status %s, zm_V = %g +- %g", vb_status_name(st), s.zm_V, s.err_zm_V);
    fill_synthetic(g, Ndup, 2, GV, NV);
    st = vb_scaling_fit(Ndup, 2, GV, NV, g, &s);
    if (st != VB_ERR_INVALID_ARGUMENT)
        fail_msg("N = {700, 700}: status %s, zm_N = %g", vb_status_name(st), s.zm_N);
    fill_synthetic(g, GN, NN, Vdup, 3);
    st = vb_scaling_fit(GN, NN, Vdup, 3, g, &s);
    if (st != VB_ERR_INVALID_ARGUMENT)
        fail_msg("V* = {1, 1, 1}: status %s, zm_V = %g", vb_status_name(st), s.zm_V);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweep_equals_cold_hydro),
        cmocka_unit_test(test_sweep_equals_cold_knudsen),
        cmocka_unit_test(test_sweep_cheaper_than_cold),
        cmocka_unit_test(test_sweep_point_equals_sweep),
        cmocka_unit_test(test_warm_start_from_lower_V),
        cmocka_unit_test(test_fit_synthetic_exact),
        cmocka_unit_test(test_fit_absent_range),
        cmocka_unit_test(test_fit_noisy_standard_errors),
        cmocka_unit_test(test_fit_real_grid),
        cmocka_unit_test(test_no_wall_dissipation),
        cmocka_unit_test(test_sweep_partial_failure),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_fit_rank_deficient),
    };
    return cmocka_run_group_tests(tests, setup_grid, NULL);
}
