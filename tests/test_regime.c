/* Where the model applies: the regime diagnostics of every result against hand calculations on the profile,
   the warnings knudsen and dense_layer, a lid that dissipates against a direct quadrature of the impacts on
   it, and the plausibility of physical inputs. docs/model.md section 11 derives what is checked here. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"
#include <string.h>

static vb_profile_node nodes[VB_MAX_STEPS];

#define PI 3.14159265358979323846
#define KN_ETA_T (sqrt(PI) / 24.0) /* eta T* where the vertical Knudsen number is 1 (5.1) */

/* The small glass beads of a laboratory bed: 0.12 mm in a 5 cm cell at 33.6 Hz and 0.36 mm, 1026 grains. */
static vb_physical small_glass_beads(void)
{
    vb_physical ph = vb_physical_default();
    ph.d = 0.0001219;
    ph.R = 0.04985;
    ph.freq = 33.6;
    ph.amp = 0.0003611;
    ph.N = 1026.0;
    ph.e = 0.9121;
    ph.e_w = 0.8617;
    ph.e_b = 0.9029;
    return ph;
}

/* Carnahan-Starling's g0 (2.20), written out here. */
static double g0_cs(double eta) { return (2.0 - eta) / (2.0 * pow(1.0 - eta, 3)); }

static double prof_eta(const vb_profile *prof, double z)
{
    double eta = 0.0;
    assert_int_equal(vb_profile_eval(prof, z, &eta, NULL), VB_OK);
    return eta;
}

/* Composite Simpson of eta over [a, b] on the profile (n even). */
static double simpson_eta(const vb_profile *prof, double a, double b, int n)
{
    double h = (b - a) / n, s = prof_eta(prof, a) + prof_eta(prof, b);
    int i;
    for (i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * prof_eta(prof, a + i * h);
    return s * h / 3.0;
}

/* The grains above z per unit area on a solved profile, by quadrature: Simpson over the nodes up to the
   tail, plus the tail's integral, eta_c T_c (1 + s u)^(-1/s) from u (exp(-u) for s = 0). */
static double mass_above(const vb_profile *prof, double z)
{
    double ztail = prof->has_tail ? prof->z_c : prof->z_top, m = 0.0, u;
    if (z < ztail) m += simpson_eta(prof, z, ztail, 20000);
    if (prof->has_tail) {
        double s = prof->tail_slope;
        u = (vb__max(z, ztail) - prof->z_c) / prof->T_c;
        m += prof->eta_c * prof->T_c * (s > 0.0 ? pow(1.0 + s * u, -1.0 / s) : exp(-u));
    }
    return m;
}

/* Every diagnostic by hand on the solved profile. The base's numbers are closed forms of eta0, T0* (to
   rounding); at z_m* the profile's own eta, T* (a bulk solve gets them from the final shot's state near
   z_m*, carried there by one Taylor step: 1e-4); the Knudsen height is where eta T* = sqrt(pi)/24 on the
   profile (its dense output: 1e-8), and the share above it a Simpson quadrature of eta over the profile
   against the integral of eta below (20000 intervals: 1e-6). Default bed and Table 1's densest, open. */
static void test_diagnostics_by_hand(void **state)
{
    static const double Vs[] = {1.142, 0.74};
    int k;
    (void)state;
    for (k = 0; k < 2; ++k) {
        vb_params p = vb_params_default();
        vb_result r, rb;
        vb_profile prof;
        double eta, T, total, above;
        p.V = Vs[k];
        vb_profile_init(&prof, nodes, VB_MAX_STEPS);
        assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
        VB_ASSERT_CLOSE(r.kn_v_base, sqrt(PI) / (24.0 * r.eta0 * r.T0), 1e-14, 0, "Kn_v at the base (5.1)");
        VB_ASSERT_CLOSE(r.kn_r_base, sqrt(PI) / (24.0 * r.eta0 * p.R), 1e-14, 0, "Kn_r at the base (5.2)");
        VB_ASSERT_CLOSE(r.mfp_base, 1.0 / (6.0 * sqrt(2.0) * r.eta0 * g0_cs(r.eta0)), 1e-14, 0, "Enskog's mean free path");
        assert_int_equal(vb_profile_eval(&prof, r.zm, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(r.kn_v_zm, sqrt(PI) / (24.0 * eta * T), 1e-12, 0, "Kn_v at z_m*, from the profile");
        VB_ASSERT_CLOSE(r.kn_r_zm, sqrt(PI) / (24.0 * eta * p.R), 1e-12, 0, "Kn_r at z_m*, from the profile");
        assert_true(r.z_kn > 0.0 && r.z_kn < r.z_tail);
        assert_int_equal(vb_profile_eval(&prof, r.z_kn, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(eta * T, KN_ETA_T, 1e-8, 0, "Kn_v = 1 at z_kn");
        assert_int_equal(vb_profile_eval(&prof, 0.99 * r.z_kn, &eta, &T), VB_OK);
        assert_true(eta * T > KN_ETA_T); /* below it the bed is collisional */
        total = mass_above(&prof, 0.0);
        above = mass_above(&prof, r.z_kn);
        VB_ASSERT_CLOSE(r.collisionless_share, above / total, 1e-6, 0, "the share above z_kn by quadrature");
        /* the paper's beds: about one grain in seven above Kn_v = 1, the base collisional */
        assert_true(r.collisionless_share > 0.12 && r.collisionless_share < 0.16 && r.kn_v_base < 0.25);
        assert_int_equal(r.warnings, 0);
        p.guess_eta0 = 0.0;
        assert_int_equal(vb_solve(&p, &rb, NULL), VB_OK); /* bulk only: the watched state near z_m* */
        VB_ASSERT_CLOSE(rb.kn_v_zm, r.kn_v_zm, 1e-4, 0, "bulk solve: the state at z_m* by one Taylor step");
        VB_ASSERT_CLOSE(rb.kn_r_zm, r.kn_r_zm, 1e-4, 0, "bulk solve: the state at z_m* by one Taylor step");
        assert_true(rb.work.n_shots == r.work.n_shots); /* no shot of its own */
        VB_ASSERT_CLOSE(rb.collisionless_share, r.collisionless_share, 1e-12, 0, "the same shot's crossing");
    }
}

/* A Knudsen top: with the vertical criterion the transition z_c is the Knudsen height itself and the share
   above it the isothermal tail's eta_c T_c (ideal gas) over the bed; with the radial one the crossing lies in
   the tail, where eta T* = eta_c T_c exp(-u): z_kn = z_c + T_c ln(eta_c T_c / K), and K grains per area
   above it. The tail's numbers come from the profile. */
static void test_diagnostics_knudsen_tops(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    vb_profile prof;
    double total;
    (void)state;
    p.top = VB_TOP_KNUDSEN_V;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(r.has_zc && prof.has_tail);
    VB_ASSERT_CLOSE(r.z_kn, r.zc, 1e-9, 0, "knudsen-v: the transition is where Kn_v = 1");
    total = r.N / (6.0 * p.R * p.R);
    VB_ASSERT_CLOSE(r.collisionless_share, prof.eta_c * prof.T_c / total, 1e-12, 0, "the tail's share");
    assert_int_equal(r.warnings & VB_WARN_KNUDSEN, 0); /* a Knudsen top treats it already */
    p.top = VB_TOP_KNUDSEN_R;
    p.R = 4.0; /* a narrow cell and a hot bed: the radial transition first, where T_c > R* (eta_r T_c > K) */
    p.V = 3.0;
    p.N = 50.0;
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(r.has_zc && prof.eta_c * prof.T_c > KN_ETA_T);
    total = r.N / (6.0 * p.R * p.R);
    VB_ASSERT_CLOSE(r.z_kn, prof.z_c + prof.T_c * log(prof.eta_c * prof.T_c / KN_ETA_T), 1e-12, 0,
                    "knudsen-r: the crossing in the isothermal tail");
    VB_ASSERT_CLOSE(r.collisionless_share, KN_ETA_T / total, 1e-12, 0, "K grains per area above it");
}

/* The warning knudsen: the small glass beads are collisionless from the base up (the mean free path at
   the base is twelve cell radii), the paper's beds and ordinary dense ones are not; nor is the same bed
   with a Knudsen top unless its base is collisionless. dense_layer: the bed at its capacity (eta_max
   0.242 > VB_DENSE_ETA), not the looser bed of 1400 grains (0.2018). */
static void test_knudsen_and_dense_warnings(void **state)
{
    static const double Vs[] = {0.74, 1.142, 1.544};
    vb_physical ph = small_glass_beads();
    vb_params p = vb_params_default();
    vb_result r;
    int k;
    (void)state;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.warnings & VB_WARN_KNUDSEN);
    assert_true(r.kn_v_base > 50.0 && r.mfp_base / p.R > 10.0); /* 72 and 12.1 (hand: eta0 2.4e-5, T0 42.9) */
    VB_ASSERT_CLOSE(r.collisionless_share, 1.0, 0, 0, "collisionless from the base up");
    VB_ASSERT_CLOSE(r.z_kn, 0.0, 0, 0, "collisionless from the base up");
    assert_non_null(strstr(vb_warning_string(VB_WARN_KNUDSEN), "knudsen-v"));
    assert_string_equal(vb_warning_name(VB_WARN_KNUDSEN), "knudsen");
    p.top = VB_TOP_KNUDSEN_V; /* a Knudsen top cannot help a collisionless base */
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.warnings & VB_WARN_KNUDSEN);
    for (k = 0; k < 3; ++k) {
        p = vb_params_default();
        p.V = Vs[k];
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        assert_int_equal(r.warnings & (VB_WARN_KNUDSEN | VB_WARN_DENSE_LAYER), 0);
        p.z_top = VB_ZTOP_PAPER;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        assert_int_equal(r.warnings & (VB_WARN_KNUDSEN | VB_WARN_DENSE_LAYER), 0);
    }
    p = vb_params_default();
    p.N = 1400.0;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_int_equal(r.warnings, 0);
    p.N = 1531.0;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.eta_max >= VB_DENSE_ETA && (r.warnings & VB_WARN_DENSE_LAYER) && !(r.warnings & VB_WARN_KNUDSEN));
    /* the threshold is where chi (2.23) is twice the Carnahan-Starling contact value Z */
    VB_ASSERT_CLOSE(vb_chi(VB_DENSE_ETA), 2.0 * (1.0 + VB_DENSE_ETA + VB_DENSE_ETA * VB_DENSE_ETA - pow(VB_DENSE_ETA, 3)) /
                                              pow(1.0 - VB_DENSE_ETA, 3), 1e-4, 0, "chi = 2 Z at VB_DENSE_ETA (4 digits)");
}

/* The radial criterion: 1 mm beads in a 20 mm cell at 50 Hz, 4 mm, 1000 grains. The vertical share stays below
   a half, but even the densest layer's grains cross the cell between collisions: Kn_r(eta_max) >= 1 (hand:
   sqrt(pi)/(24 eta_max R*) from the result's own eta_max). The same bed under the Knudsen-r top has its
   transition at the base (no hydrodynamic layer at all): warned too. */
static void test_radial_knudsen_warning(void **state)
{
    vb_physical ph = vb_physical_default();
    vb_params p = vb_params_default();
    vb_result r;
    (void)state;
    ph.d = 0.001;
    ph.R = 0.02;
    ph.N = 1000.0;
    ph.freq = 50.0;
    ph.amp = 0.004;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.collisionless_share < VB_KNUDSEN_SHARE); /* not the vertical rule */
    assert_true(sqrt(PI) / (24.0 * r.eta_max * p.R) >= 1.0);
    assert_true(r.warnings & VB_WARN_KNUDSEN);
    assert_non_null(strstr(vb_warning_string(VB_WARN_KNUDSEN), "radially"));
    /* 1 mm beads in a 7 cm cell at 50 Hz, 1.5 mm, 700 grains, under the Knudsen-r top: z_c = 0 */
    ph.R = 0.035;
    ph.N = 700.0;
    ph.amp = 0.0015;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    p.top = VB_TOP_KNUDSEN_R;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.has_zc && r.zc == 0.0);
    assert_true(r.warnings & VB_WARN_KNUDSEN);
    /* the paper's beds stay far from the radial criterion (below 0.09) */
    p = vb_params_default();
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(sqrt(PI) / (24.0 * r.eta_max * p.R) < 0.1 && !(r.warnings & VB_WARN_KNUDSEN));
}

/* An elastic lid (e_lid = 1) adds nothing: its loss is exactly 0 for every state, and the solves give 0.4.0's
   numbers (from before the lid could dissipate) for four lidded beds (Brey, Jenkins, Fourier; lids at 15-60),
   printed with %a from 0.4.0 built with this file's flags (-O1 -ffp-contract=off, glibc's libm). Bit for bit
   up to 0.8.0; since 0.9.0's Newton aims its shots at the answer sooner, two of the beds end on another shot
   of the same root: within the solve's own error estimate (err_zm, err_Tm; measured 0.03-0.35 of it). */
static void test_elastic_lid_is_0_4_0(void **state)
{
    static const struct {
        double N, V, z_top;
        int flux;
        double eta0, T0, zm, Tm;
    } beds[] = {
        {700, 1.142, 60, 0, 0x1.7472b8afffd8dp-4, 0x1.1e8a763fb5b5bp+2, 0x1.30646243cc0eap+2, 0x1.d8d93038544eap+1},
        {700, 1.544, 20, 0, 0x1.0486b0e212ff3p-4, 0x1.e56451773de6p+2, 0x1.91a1a4db5ecc5p+2, 0x1.883307ecb8941p+2},
        {1400, 0.74, 15, 1, 0x1.b2874923ce96fp-3, 0x1.197b8daf801b8p+1, 0x1.85b4e3fcbe2f1p+1, 0x1.501f07b62e61fp+0},
        {300, 3, 30, 2, 0x1.343b5bbf5cce5p-7, 0x1.2a2d02fc1ab49p+5, 0x1.b65b47dab273dp+3, 0x1.995871a739f87p+4},
    };
    int i;
    (void)state;
    for (i = 0; i < (int)(sizeof beds / sizeof beds[0]); ++i) {
        vb_params p = vb_params_default();
        vb_result r;
        p.N = beds[i].N;
        p.V = beds[i].V;
        p.z_top = beds[i].z_top;
        p.lid = 1;
        p.flux = (vb_flux_law)beds[i].flux;
        p.e_lid = 1.0;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        VB_ASSERT_CLOSE(r.zm, beds[i].zm, 0, r.err_zm, "0.4.0's z_m* within the solve's error");
        VB_ASSERT_CLOSE(r.Tm, beds[i].Tm, 0, r.err_Tm, "0.4.0's T_m* within the solve's error");
    }
    for (i = 0; i < 20; ++i) { /* eta 0 .. 0.2375 (chi has its pole at 1/4), T* 1e-3 .. 1e3 */
        int j;
        for (j = 0; j <= 12; ++j) assert_true(vb_lid_loss(0.0125 * i, pow(10.0, -3.0 + 0.5 * j), 1.0) == 0.0);
    }
}

/* The lid's loss against a direct quadrature of a Maxwellian's impacts: arrivals at speed c come at the rate
   chi n c f(c) dc and lose (1 - e^2) c^2 / 2 each; Simpson over c in [0, 12 sqrt(T*)] with 6000 intervals
   (the Gaussian beyond is below 1e-30; Simpson's error ~1e-14). */
static void test_lid_loss_quadrature(void **state)
{
    static const double cases[][3] = {{0.1, 2.0, 0.68}, {0.01, 50.0, 0.9}, {0.2, 0.3, 0.3}, {1e-5, 1e3, 0.999}};
    int k, i;
    (void)state;
    for (k = 0; k < 4; ++k) {
        double eta = cases[k][0], T = cases[k][1], e = cases[k][2], cmax = 12.0 * sqrt(T), h = cmax / 6000.0, s = 0.0;
        double n = 6.0 * eta / PI, chi = (1.0 - 2.0 * eta) / (1.0 - 4.0 * eta);
        for (i = 0; i <= 6000; ++i) {
            double c = i * h, w = (i == 0 || i == 6000) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            s += w * c * exp(-c * c / (2.0 * T)) / sqrt(2.0 * PI * T) * 0.5 * (1.0 - e * e) * c * c;
        }
        VB_ASSERT_CLOSE(vb_lid_loss(eta, T, e), chi * n * s * h / 3.0, 1e-12, 0, "kinetic count of the lid's impacts");
        VB_ASSERT_CLOSE(vb_lid_loss(eta, T, 1.0), 0.0, 0, 0, "an elastic lid takes nothing");
        {
            double ie; /* the same as the base's input at zero base velocity, with the sign of a loss */
            assert_int_equal(vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, T, 0.0, e, &ie), VB_OK);
            VB_ASSERT_CLOSE(vb_lid_loss(eta, T, e), -vb_base_flux(eta, T, ie), 1e-12, 0, "(3.1) at V = 0");
        }
    }
}

/* A lid that dissipates. The solution meets its top condition: the flux reaching the lid (read on a shot
   of the solution) is what the lid takes at the state there, and lid_loss is its share of J0*. The elastic
   lid (e_lid = 1) imposes J = 0 at z_top, as a truncation there does: the same shots, the same numbers to
   the last bit (a bed too hot for the truncation's empty-top hand-over: the 1 mm beads at 50). */
static void test_lid_dissipates(void **state)
{
    vb_physical ph = vb_physical_default();
    vb_params p = vb_params_default();
    vb_result r, re, rt;
    vb_profile prof;
    vb_model m;
    vb_shot sh;
    double eta, T;
    (void)state;
    ph.d = 0.001;
    ph.R = 0.07;
    ph.amp = 0.0015;
    ph.H = 0.10;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_true(p.lid == 1 && p.e_lid == 0.0); /* default: the wall's restitution */
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_int_equal(vb_model_init(&m, &p), VB_OK);
    assert_int_equal(vb_shoot(&m, r.eta0, r.T0, &sh, NULL), VB_OK);
    assert_int_equal(vb_profile_eval(&prof, p.z_top, &eta, &T), VB_OK);
    VB_ASSERT_CLOSE(sh.lid_loss, vb_lid_loss(eta, T, p.e_w), 1e-6, 0, "the lid's loss at the state there");
    VB_ASSERT_CLOSE(r.lid_loss, sh.lid_loss / sh.J0, 1e-6, 0, "lid_loss: its share of J0*");
    assert_true(fabs(r.flux_residual) <= 1e-8);
    p.e_lid = 1.0;
    assert_int_equal(vb_solve(&p, &re, NULL), VB_OK);
    VB_ASSERT_CLOSE(re.lid_loss, 0.0, 0, 0, "an elastic lid");
    /* the hot bed pressing on its lid (35 % of its weight there) loses 37 % of its input to it: lower and
       colder (measured -5.6 % in z_m*, -21 % in T_m*) */
    assert_true(re.top_weight > 0.3 && r.lid_loss > 0.3);
    assert_true(r.zm < 0.97 * re.zm && r.Tm < 0.85 * re.Tm);
    p.lid = 0; /* a truncation at the same height: J = 0 there too */
    assert_int_equal(vb_solve(&p, &rt, NULL), VB_OK);
    assert_true(rt.zm == re.zm && rt.Tm == re.Tm && rt.eta0 == re.eta0 && rt.T0 == re.T0);
    /* the paper's beds under a lid 60 diameters up: the lid changes z_m* by less than 1e-3 */
    {
        static const double amps[] = {0.738e-3, 1.13855e-3, 1.539e-3};
        int k;
        for (k = 0; k < 3; ++k) {
            vb_result a, b;
            ph = vb_physical_default();
            ph.amp = amps[k];
            ph.H = 0.305;
            p = vb_params_default();
            assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
            assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
            p.e_lid = 1.0;
            assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
            assert_true(fabs(a.zm - b.zm) < 1e-3 * b.zm && fabs(a.Tm - b.Tm) < 1e-3 * b.Tm);
        }
    }
    p = vb_params_default();
    p.e_lid = 1.5;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_non_null(strstr(vb_params_problem(&p), "e_lid"));
}

/* Physical inputs that look mistyped, each with its message; a plausible bed gets none. */
static void test_implausible_inputs(void **state)
{
    vb_physical ph = vb_physical_default();
    vb_params p = vb_params_default();
    vb_result r;
    char msg[512];
    int bits;
    (void)state;
    assert_int_equal(vb_physical_assess(&ph, NULL, msg, (int)sizeof msg), 0);
    assert_string_equal(msg, "");
    /* millimetres typed as metres: d 2, R 40, A0 1 at 60 Hz */
    ph.d = 2.0;
    ph.R = 40.0;
    ph.freq = 60.0;
    ph.amp = 1.0;
    bits = vb_physical_assess(&ph, NULL, msg, (int)sizeof msg);
    assert_true((bits & VB_IMPLAUSIBLE_BEAD) && (bits & VB_IMPLAUSIBLE_CELL) && (bits & VB_IMPLAUSIBLE_SHAKING));
    assert_non_null(strstr(msg, "d = 2 m"));
    assert_non_null(strstr(msg, "did you mean d = 0.002"));
    assert_non_null(strstr(msg, "1.449e+04 g")); /* A0 omega^2 / g = 1 (120 pi)^2 / 9.81 */
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK); /* a bed of the model all the same: 1.4 km tall */
    bits = vb_physical_assess(&ph, &r, msg, (int)sizeof msg);
    assert_true((bits & VB_IMPLAUSIBLE_HEIGHT) && (r.warnings & VB_WARN_IMPLAUSIBLE_INPUT));
    assert_non_null(strstr(msg, "centre of mass"));
    /* a bead that does not fit its cell: the model cannot mean it */
    ph = vb_physical_default();
    ph.d = 0.05;
    ph.R = 0.02;
    bits = vb_physical_assess(&ph, NULL, msg, (int)sizeof msg);
    assert_true(bits & VB_IMPLAUSIBLE_NO_FIT);
    assert_non_null(strstr(msg, "does not fit"));
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_ERR_INVALID_ARGUMENT);
    /* a short message buffer is cut, never overrun */
    ph.d = 2.0;
    ph.R = 40.0;
    ph.amp = 1.0;
    bits = vb_physical_assess(&ph, NULL, msg, 16);
    assert_true(bits != 0 && strlen(msg) < 16);
    /* another unit system (lengths in mm, g in mm/s^2): the checks in metres are skipped */
    ph = vb_physical_default();
    ph.d = 5.0;
    ph.R = 70.0;
    ph.amp = 1.13855;
    ph.g = 9810.0;
    assert_int_equal(vb_physical_assess(&ph, NULL, msg, (int)sizeof msg), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diagnostics_by_hand),
        cmocka_unit_test(test_diagnostics_knudsen_tops),
        cmocka_unit_test(test_knudsen_and_dense_warnings),
        cmocka_unit_test(test_radial_knudsen_warning),
        cmocka_unit_test(test_elastic_lid_is_0_4_0),
        cmocka_unit_test(test_lid_loss_quadrature),
        cmocka_unit_test(test_lid_dissipates),
        cmocka_unit_test(test_implausible_inputs),
    };
    return cmocka_run_group_tests_name("where the model applies", tests, NULL, NULL);
}
