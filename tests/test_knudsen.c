/* The Knudsen tops of section 5: z_c is where eta meets the criterion (and not earlier); the tail's
   analytic integrals agree with a numerical integration of the tail; N, z_m* and T_m* include the tail; the
   flux at z_c equals the tail's wall loss (and the energy balance closes over the whole bed); the profile is
   continuous at z_c and defined above z_top; the radial criterion changes z_m* and T_m* by < 3 % for
   N >= 700 (the paper's statement); hydrodynamic tops have no z_c. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

static const double KV[3] = {0.740, 1.142, 1.544};
static const vb_top KTOPS[2] = {VB_TOP_KNUDSEN_V, VB_TOP_KNUDSEN_R};
static const char *const KNAME[3] = {"hydro", "knudsen-v", "knudsen-r"};

static vb_profile_node nodes[VB_MAX_STEPS];

#define SQRTPI 1.77245385090551602730

/* A solved bed with its profile (the profile lives in the static node buffer: one case at a time). */
typedef struct kcase {
    vb_params p;
    vb_result r;
    vb_profile prof;
} kcase;

static void solve_case(kcase *c, vb_top top, double V, double N)
{
    int st;
    c->p = vb_paper_params();
    c->p.top = top;
    c->p.V = V;
    c->p.N = N;
    vb_profile_init(&c->prof, nodes, VB_MAX_STEPS);
    st = vb_solve(&c->p, &c->r, &c->prof);
    if (st != VB_OK) fail_msg("%s V* = %g N = %g: %s", KNAME[top], V, N, vb_status_name(st));
}

static double criterion(const vb_params *p, double T)
{
    return SQRTPI / (24.0 * (p->top == VB_TOP_KNUDSEN_V ? T : p->R));
}

/* eta(z) meets the criterion at z_c (to the event location: Brent on the dense output to 1e-2 rtol of a step in
   z, so |eta - eta_crit| ~ |d(eta - eta_crit)/dz| 1e-10 h, far below 1e-9 relative), and eta exceeds it
   everywhere below z_c (the first crossing): checked on 400 points of [0, z_c) and just below z_c. */
static void test_zc_meets_criterion(void **state)
{
    int t, i, k;
    (void)state;
    for (t = 0; t < 2; ++t)
        for (i = 0; i < 3; ++i) {
            kcase c;
            double eta, T;
            solve_case(&c, KTOPS[t], KV[i], 700.0);
            assert_int_equal(c.r.has_zc, 1);
            assert_int_equal(c.prof.has_tail, 1);
            assert_true(c.r.zc > 1.0 && c.r.zc < 50.0);
            VB_ASSERT_CLOSE(c.prof.z_c, c.r.zc, 0, 0, "profile and result carry the same z_c");
            /* the tail's eta_c, T_c are the hydrodynamic solution at z_c */
            VB_ASSERT_CLOSE(c.prof.eta_c, criterion(&c.p, c.prof.T_c), 1e-9, 0, "eta_c = criterion(T_c), event location");
            assert_int_equal(vb_profile_eval(&c.prof, c.r.zc * (1.0 - 1e-12), &eta, &T), VB_OK);
            VB_ASSERT_CLOSE(eta, criterion(&c.p, T), 1e-9, 0, "eta(z_c-) = criterion(T(z_c-)), event location");
            for (k = 0; k < 400; ++k) {
                double z = c.r.zc * k / 400.0;
                assert_int_equal(vb_profile_eval(&c.prof, z, &eta, &T), VB_OK);
                if (!(eta > criterion(&c.p, T)))
                    fail_msg("%s V* = %g: eta(%g) = %g <= criterion %g below z_c = %g", KNAME[KTOPS[t]], KV[i], z, eta,
                             criterion(&c.p, T), c.r.zc);
            }
            for (k = 1; k <= 4; ++k) { /* a few points just below z_c: eta still above, by a margin ~ dz eta/T */
                double dz = pow(10.0, -k), z = c.r.zc - dz;
                assert_int_equal(vb_profile_eval(&c.prof, z, &eta, &T), VB_OK);
                assert_true(eta > criterion(&c.p, T));
            }
        }
}

/* Composite Simpson of f over [a, b] with n (even) intervals, f(z) from the profile. which: 0 eta, 1 z eta,
   2 T eta, 3 gamma_gw (per unit wall area, e_w = ew). */
static double simpson(const vb_profile *prof, double a, double b, int n, int which, double ew)
{
    double h = (b - a) / n, s = 0.0;
    int i;
    for (i = 0; i <= n; ++i) {
        double z = i == n ? b : a + i * h, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0), eta, T, f;
        if (vb_profile_eval(prof, z, &eta, &T) != VB_OK) fail_msg("profile_eval failed at z = %g", z);
        switch (which) {
        case 0: f = eta; break;
        case 1: f = z * eta; break;
        case 2: f = T * eta; break;
        default: f = vb_gamma_gw(eta, T, ew); break;
        }
        s += w * f;
    }
    return s * h / 3.0;
}

/* The tail's integrals: Simpson of the profile's own tail, eta_c exp(-(z - z_c)/T_c) evaluated by
   vb_profile_eval (far above z_top), over [z_c, z_c + 60 T_c] with 6000 intervals (h = 0.01 T_c: Simpson's
   error ~ h^4/180 ~ 1e-10 relative; exp(-60) ~ 1e-26 left out) against the analytic eta_c T_c,
   eta_c T_c (z_c + T_c) and eta_c T_c^2. Then N, z_m* and T_m*: Simpson of the profile on [0, z_c] (4000
   intervals on the dense output) plus the analytic tail recovers N = 700 and the solver's z_m*, T_m* (the
   dense output and the integrated moments agree to ~rtol; 1e-7 allows for it). */
static void test_mass_and_tail_integrals(void **state)
{
    int t, i;
    (void)state;
    for (t = 0; t < 2; ++t)
        for (i = 0; i < 3; ++i) {
            kcase c;
            double zc, ec, Tc, top, a0, a1, a2, s0, s1, s2, R2 = 6.0 * 14.0 * 14.0;
            solve_case(&c, KTOPS[t], KV[i], 700.0);
            zc = c.prof.z_c;
            ec = c.prof.eta_c;
            Tc = c.prof.T_c;
            top = zc + 60.0 * Tc;
            a0 = ec * Tc;
            a1 = ec * Tc * (zc + Tc);
            a2 = ec * Tc * Tc;
            VB_ASSERT_CLOSE(simpson(&c.prof, zc, top, 6000, 0, 0.0), a0, 1e-9, 0, "tail integral eta = eta_c T_c");
            VB_ASSERT_CLOSE(simpson(&c.prof, zc, top, 6000, 1, 0.0), a1, 1e-9, 0, "tail z eta = eta_c T_c (z_c + T_c)");
            VB_ASSERT_CLOSE(simpson(&c.prof, zc, top, 6000, 2, 0.0), a2, 1e-9, 0, "tail T eta = eta_c T_c^2");
            s0 = simpson(&c.prof, 0.0, zc, 4000, 0, 0.0) + a0;
            s1 = simpson(&c.prof, 0.0, zc, 4000, 1, 0.0) + a1;
            s2 = simpson(&c.prof, 0.0, zc, 4000, 2, 0.0) + a2;
            VB_ASSERT_CLOSE(R2 * s0, 700.0, 1e-7, 0, "N = 6 R*^2 (Simpson below z_c + analytic tail)");
            VB_ASSERT_CLOSE(c.r.N, 700.0, c.p.rtol, 0, "solver's N includes the tail, to rtol");
            VB_ASSERT_CLOSE(s1 / s0, c.r.zm, 1e-7, 0, "z_m* includes the tail");
            VB_ASSERT_CLOSE(s2 / s0, c.r.Tm, 1e-7, 0, "T_m* includes the tail");
            /* the tail is a real share of the bed (so the checks above see it): > 0.1 % of N */
            assert_true(R2 * a0 > 0.7);
        }
}

/* The flux condition at z_c. vb_shoot at the solution's (eta0, T0*) reproduces the final shot: J_end =
   J(z_c) - tail loss ~ 0 against J0 (a few rtol). J(z_c) = vb_model_flux at the shot's state at z_c (eta, T*,
   T*' there) equals the tail's wall loss (2/R*) integral gamma_gw dz, integrated numerically on the profile's
   tail (Simpson as above, 1e-9) to 1e-7 J0 (the root's residual, rtol, plus the shot's J error). And the energy
   balance over the bed: J0 = integral_0^z_c Gamma dz + tail loss, Gamma = vb_model_dissipation of the
   profile's (eta, T*) by Simpson (4000 intervals on the dense output): 1e-7 of J0 (the dense output carries
   ~rtol relative errors into Gamma ~ eta T^1.5; integrated over the bed). */
static void test_flux_at_zc(void **state)
{
    int t, i, k;
    (void)state;
    for (t = 0; t < 2; ++t)
        for (i = 0; i < 3; ++i) {
            kcase c;
            vb_model m;
            vb_shot sh;
            double Jzc, loss, diss = 0.0, h;
            const int n = 4000;
            solve_case(&c, KTOPS[t], KV[i], 700.0);
            assert_int_equal(vb_model_init(&m, &c.p), VB_OK);
            assert_int_equal(vb_shoot(&m, c.r.eta0, c.r.T0, &sh, NULL), VB_OK);
            assert_int_equal(sh.outcome, VB_SHOT_REACHED_TOP);
            assert_int_equal(sh.has_zc, 1);
            VB_ASSERT_CLOSE(sh.zc, c.r.zc, 1e-12, 0, "vb_shoot at the solution reproduces the final shot's z_c");
            VB_ASSERT_CLOSE(sh.z_end, sh.zc, 0, 0, "a Knudsen shot ends at z_c");
            VB_ASSERT_CLOSE(sh.eta_c, c.prof.eta_c, 1e-12, 0, "same eta_c");
            VB_ASSERT_CLOSE(sh.T_c, c.prof.T_c, 1e-12, 0, "same T_c");
            VB_ASSERT_CLOSE(sh.J0, c.r.J0, 1e-14, 0, "same base flux");
            VB_ASSERT_CLOSE(sh.J_end / sh.J0, 0.0, 0, 3.0 * c.p.rtol, "J(z_c) - tail loss ~ 0: the solved flux condition");
            Jzc = vb_model_flux(&m, sh.y_end);
            loss = 2.0 / c.p.R * simpson(&c.prof, sh.zc, sh.zc + 60.0 * sh.T_c, 6000, 3, c.p.e_w);
            assert_true(loss > 1e-4 * sh.J0); /* the condition is not trivially 0 = 0 */
            VB_ASSERT_CLOSE(Jzc, loss, 0, 1e-7 * sh.J0, "J(z_c) = (2/R*) integral of gamma_gw over the tail");
            /* energy balance: the base flux is dissipated below z_c or lost to the walls of the tail */
            h = sh.zc / n;
            for (k = 0; k <= n; ++k) {
                double z = k == n ? sh.zc * (1.0 - 1e-15) : k * h, w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
                double y[VB_NSTATE] = {0};
                assert_int_equal(vb_profile_eval(&c.prof, z, &y[VB_ETA], &y[VB_T]), VB_OK);
                diss += w * vb_model_dissipation(&m, y);
            }
            diss *= h / 3.0;
            VB_ASSERT_CLOSE(diss + loss, sh.J0, 1e-7, 0, "J0 = dissipation below z_c + tail wall loss");
        }
}

/* Continuity at z_c: just below (hydrodynamic dense output) and at/above (the tail) agree. 1e-8 relative: the
   gap is |eta'| 2e-10 z_c ~ 1e-9 eta (eta' ~ -eta/T) and |T'| 2e-10 z_c ~ 1e-10 T. Above z_top the tail goes
   on: z = 80 gives eta_c exp(-(80 - z_c)/T_c), z = 1000 a tiny positive eta; T* = T_c throughout. */
static void test_continuity_and_above_ztop(void **state)
{
    int t, i;
    (void)state;
    for (t = 0; t < 2; ++t)
        for (i = 0; i < 3; ++i) {
            kcase c;
            double zc, e1, T1, e2, T2, e3, T3;
            solve_case(&c, KTOPS[t], KV[i], 700.0);
            zc = c.prof.z_c;
            assert_int_equal(vb_profile_eval(&c.prof, zc * (1.0 - 1e-10), &e1, &T1), VB_OK);
            assert_int_equal(vb_profile_eval(&c.prof, zc, &e2, &T2), VB_OK);
            assert_int_equal(vb_profile_eval(&c.prof, zc * (1.0 + 1e-10), &e3, &T3), VB_OK);
            VB_ASSERT_CLOSE(e1, e2, 1e-8, 0, "eta continuous at z_c (below vs at)");
            VB_ASSERT_CLOSE(e3, e2, 1e-8, 0, "eta continuous at z_c (above vs at)");
            VB_ASSERT_CLOSE(T1, T2, 1e-8, 0, "T* continuous at z_c (below vs at)");
            VB_ASSERT_CLOSE(T3, c.prof.T_c, 0, 0, "T* = T_c in the tail");
            VB_ASSERT_CLOSE(e2, c.prof.eta_c, 0, 0, "eta = eta_c at z_c");
            assert_int_equal(vb_profile_eval(&c.prof, 50.0, &e1, &T1), VB_OK);
            assert_int_equal(vb_profile_eval(&c.prof, 80.0, &e1, &T1), VB_OK);
            VB_ASSERT_CLOSE(e1, c.prof.eta_c * exp(-(80.0 - zc) / c.prof.T_c), 1e-14, 0, "tail at z = 80 > z_top");
            VB_ASSERT_CLOSE(T1, c.prof.T_c, 0, 0, "isothermal at z = 80");
            assert_int_equal(vb_profile_eval(&c.prof, 1000.0, &e1, &T1), VB_OK);
            assert_true(e1 > 0.0 && e1 < 1e-50);
            VB_ASSERT_CLOSE(e1, c.prof.eta_c * exp(-(1000.0 - zc) / c.prof.T_c), 1e-12, 0, "tail at z = 1000");
            VB_ASSERT_CLOSE(T1, c.prof.T_c, 0, 0, "isothermal at z = 1000");
            assert_int_equal(vb_profile_eval(&c.prof, -0.01, &e1, &T1), VB_ERR_OUT_OF_DOMAIN);
            assert_int_equal(vb_profile_eval(&c.prof, NAN, &e1, &T1), VB_ERR_OUT_OF_DOMAIN);
            assert_int_equal(vb_profile_eval(&c.prof, HUGE_VAL, &e1, &T1), VB_ERR_OUT_OF_DOMAIN);
            /* the bulk numbers do not depend on whether a profile was recorded */
            {
                vb_result rb;
                assert_int_equal(vb_solve(&c.p, &rb, NULL), VB_OK);
                VB_ASSERT_CLOSE(rb.zm, c.r.zm, 1e-12, 0, "bulk solve = profile solve");
                VB_ASSERT_CLOSE(rb.zc, c.r.zc, 1e-12, 0, "bulk solve = profile solve (z_c)");
            }
        }
}

/* Section 6: "The radial limit changes these properties only slightly (less than 3 %)" - for N >= 700, the
   paper's reading - at the three V* of Table 1 and N = 700, 1000. The vertical criterion, for contrast, changes
   z_m* most at the lowest V* (its z_c is lowest there). */
static void test_radial_under_3_percent(void **state)
{
    static const double Ns[2] = {700.0, 1000.0};
    int i, j;
    (void)state;
    for (i = 0; i < 2; ++i)
        for (j = 0; j < 3; ++j) {
            vb_params p = vb_paper_params();
            vb_result h, r;
            p.N = Ns[i];
            p.V = KV[j];
            assert_int_equal(vb_solve(&p, &h, NULL), VB_OK);
            p.top = VB_TOP_KNUDSEN_R;
            assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
            assert_int_equal(r.has_zc, 1);
            if (!(fabs(r.zm / h.zm - 1.0) < 0.03) || !(fabs(r.Tm / h.Tm - 1.0) < 0.03))
                fail_msg("radial criterion at N = %g, V* = %g changes z_m* by %+.2f %%, T_m* by %+.2f %% (paper: < 3 %%)",
                         Ns[i], KV[j], 100.0 * (r.zm / h.zm - 1.0), 100.0 * (r.Tm / h.Tm - 1.0));
        }
}

/* Hydrodynamic tops: no z_c anywhere (result, profile, shot), and the profile ends at z_top. */
static void test_hydro_has_no_zc(void **state)
{
    int i;
    (void)state;
    for (i = 0; i < 3; ++i) {
        kcase c;
        vb_model m;
        vb_shot sh;
        double eta, T;
        solve_case(&c, VB_TOP_HYDRO, KV[i], 700.0);
        assert_int_equal(c.r.has_zc, 0);
        VB_ASSERT_CLOSE(c.r.zc, 0.0, 0, 0, "hydro: zc = 0");
        assert_int_equal(c.prof.has_tail, 0);
        assert_int_equal(vb_profile_eval(&c.prof, 50.0, &eta, &T), VB_OK);
        assert_int_equal(vb_profile_eval(&c.prof, 80.0, &eta, &T), VB_ERR_OUT_OF_DOMAIN);
        assert_int_equal(vb_model_init(&m, &c.p), VB_OK);
        assert_int_equal(vb_shoot(&m, c.r.eta0, c.r.T0, &sh, NULL), VB_OK);
        assert_int_equal(sh.has_zc, 0);
        VB_ASSERT_CLOSE(sh.z_end, 50.0, 0, 0, "hydro shot ends at z_top");
    }
}

/* A bed so dilute that its base is already below the criterion: the whole bed is the isothermal atmosphere
   (z_c = 0), so N = 6 R*^2 eta0 T0*, z_m* = T_m* = T0*, and the base flux equals the wall loss of the whole
   atmosphere, (2/R*) integral gamma_gw dz (Simpson over [0, 60 T0*], 1e-9 of it; the solver's residual is
   rtol of J0). */
static void test_all_knudsen_bed(void **state)
{
    int t;
    (void)state;
    for (t = 0; t < 2; ++t) {
        kcase c;
        vb_model m;
        vb_shot sh;
        double loss, eta, T;
        solve_case(&c, KTOPS[t], 1.142, 20.0);
        assert_int_equal(c.r.has_zc, 1);
        VB_ASSERT_CLOSE(c.r.zc, 0.0, 0, 0, "whole bed in the Knudsen regime: z_c = 0");
        assert_true(c.r.eta0 <= criterion(&c.p, c.r.T0));
        VB_ASSERT_CLOSE(6.0 * 14.0 * 14.0 * c.r.eta0 * c.r.T0, 20.0, c.p.rtol, 0, "N of an isothermal atmosphere");
        VB_ASSERT_CLOSE(c.r.zm, c.r.T0, 1e-14, 0, "z_m* = T0* for an isothermal atmosphere");
        VB_ASSERT_CLOSE(c.r.Tm, c.r.T0, 1e-14, 0, "T_m* = T0*");
        assert_int_equal(vb_profile_eval(&c.prof, 0.0, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(eta, c.r.eta0, 1e-15, 0, "profile starts at eta0");
        assert_int_equal(vb_profile_eval(&c.prof, 80.0, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(eta, c.r.eta0 * exp(-80.0 / c.r.T0), 1e-14, 0, "atmosphere at z = 80");
        assert_int_equal(vb_model_init(&m, &c.p), VB_OK);
        assert_int_equal(vb_shoot(&m, c.r.eta0, c.r.T0, &sh, NULL), VB_OK);
        loss = 2.0 / c.p.R * simpson(&c.prof, 0.0, 60.0 * c.r.T0, 6000, 3, c.p.e_w);
        VB_ASSERT_CLOSE(loss, sh.J0, 2.0 * c.p.rtol + 1e-9, 0, "base flux = the atmosphere's wall loss");
    }
}

/* A Knudsen top under a lid: the collisionless tail stops at the lid. All-Knudsen beds (the paper's cell,
   N 1, V* 3, lid at z* 5: T0* ~ 120 >> 5, so the gas fills the cell almost uniformly) with an elastic and a
   dissipating lid, against the truncated atmosphere eta0 exp(-z/T0*) on [0, 5] computed here:
   N = 6 R*^2 eta0 T0 (1 - e^-L), z_m* = T0 (1 - (1 + L) e^-L)/(1 - e^-L), L = 5/T0* (to rtol: the solve's
   number residual; z_m* to 1e-13, a closed form of the solved eta0, T0*); the base flux = the side wall's loss
   over [0, 5] (Simpson, 2000 intervals: ~1e-12) + the lid's loss vb_lid_loss(eta(5), T0*, e_lid) (to 2 rtol:
   the flux residual). The profile ends at the lid, and so do the sampled heights and the DEM grains (the
   distribution's median is the atmosphere's). A bed whose hydrodynamic part reaches z_c below the lid
   (N 10) keeps z_m* below the lid too. */
static void test_knudsen_under_lid(void **state)
{
    static const double elid[2] = {1.0, 0.7};
    static double xyz[3 * 400], vel[3 * 400];
    int k, i;
    (void)state;
    for (k = 0; k < 2; ++k) {
        kcase c;
        double H = 5.0, L, eL, eta, T, z, loss, med;
        vb_model m;
        vb_shot sh;
        c.p = vb_paper_params();
        c.p.top = VB_TOP_KNUDSEN_V;
        c.p.z_top = H;
        c.p.lid = 1;
        c.p.e_lid = elid[k];
        c.p.V = 3.0;
        c.p.N = 1.0;
        vb_profile_init(&c.prof, nodes, VB_MAX_STEPS);
        assert_int_equal(vb_solve(&c.p, &c.r, &c.prof), VB_OK);
        assert_true(c.r.has_zc && c.r.zc == 0.0);
        L = H / c.r.T0;
        eL = exp(-L);
        VB_ASSERT_CLOSE(6.0 * c.p.R * c.p.R * c.r.eta0 * c.r.T0 * -expm1(-L), 1.0, 2.0 * c.p.rtol, 0,
                        "N of the atmosphere truncated at the lid");
        VB_ASSERT_CLOSE(c.r.zm, c.r.T0 * (1.0 - (1.0 + L) * eL) / -expm1(-L), 1e-13, 0, "z_m* of the truncated atmosphere");
        assert_true(c.r.zm < H && c.r.zm > 0.45 * H); /* nearly uniform: ~H/2 */
        /* the share of the weight on the lid, p(H)/p(0) = e^-L Z(eta(H))/Z(eta0): Z differs from 1 by ~4 eta ~ 1e-3
           here, and between the two heights by < 1e-4 */
        VB_ASSERT_CLOSE(c.r.top_weight, eL, 1e-4, 0, "weight on the lid");
        assert_int_equal(vb_profile_eval(&c.prof, H, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(eta, c.r.eta0 * eL, 1e-14, 0, "eta at the lid");
        assert_int_equal(vb_profile_eval(&c.prof, H * 1.001, &eta, &T), VB_ERR_OUT_OF_DOMAIN);
        assert_int_equal(vb_model_init(&m, &c.p), VB_OK);
        assert_int_equal(vb_shoot(&m, c.r.eta0, c.r.T0, &sh, NULL), VB_OK);
        loss = 2.0 / c.p.R * simpson(&c.prof, 0.0, H, 2000, 3, c.p.e_w) + (elid[k] < 1.0 ? vb_lid_loss(c.r.eta0 * eL, c.r.T0, elid[k]) : 0.0);
        VB_ASSERT_CLOSE(loss, sh.J0, 2.0 * c.p.rtol + 1e-11, 0, "base flux = wall loss + lid loss");
        for (i = 0; i <= 100; ++i) {
            assert_int_equal(vb_profile_sample_height(&c.prof, i / 100.0, &z), VB_OK);
            assert_true(z <= H);
        }
        /* the median of the truncated atmosphere: 1 - e^-u = (1 - e^-L)/2 */
        assert_int_equal(vb_profile_sample_height(&c.prof, 0.5, &med), VB_OK);
        VB_ASSERT_CLOSE(med, -c.r.T0 * log1p(0.5 * expm1(-L)), 1e-12, 0, "median height of the truncated tail");
#ifndef VB_NO_DEM
        {
            uint64_t seed = 7;
            assert_int_equal(vb_dem_init(&c.prof, &c.p, 0.002, 9.81, 400, vb_test_uniform01, &seed, xyz, vel, NULL), VB_OK);
            for (i = 0; i < 400; ++i) assert_true(xyz[3 * i + 2] <= (H + 0.5) * 0.002 + 1e-12); /* centres below the lid */
        }
#endif
    }
    {
        kcase c;
        c.p = vb_paper_params();
        c.p.top = VB_TOP_KNUDSEN_V;
        c.p.z_top = 5.0;
        c.p.lid = 1;
        c.p.V = 3.0;
        c.p.N = 10.0;
        vb_profile_init(&c.prof, nodes, VB_MAX_STEPS);
        assert_int_equal(vb_solve(&c.p, &c.r, &c.prof), VB_OK);
        assert_true(c.r.zm < 5.0);
        /* the grains above z_c are the truncated tail's, eta_c T_c (1 - e^-L) of the N (to rtol: N's residual) */
        {
            double eta_c, T_c, L;
            assert_true(c.r.has_zc && c.r.zc > 0.0 && c.r.zc < 5.0);
            assert_int_equal(vb_profile_eval(&c.prof, c.r.zc, &eta_c, &T_c), VB_OK);
            L = (5.0 - c.r.zc) / T_c;
            VB_ASSERT_CLOSE(c.r.collisionless_share, 6.0 * c.p.R * c.p.R * eta_c * T_c * -expm1(-L) / c.p.N, 2.0 * c.p.rtol, 0,
                            "collisionless share: the tail below the lid");
            VB_ASSERT_CLOSE(c.r.z_kn, c.r.zc, 0, 1e-9, "the tail starts collisionless (the event to ~1e-10)");
        }
    }
}

/* A bed so light (N 0.863 in R* 21.24: eta0 T0* ~ N/(6 R*^2) = 3e-4, far below sqrt(pi)/24) that it is
   collisionless from the base up, with elastic walls: nothing dissipates in the atmosphere. With an elastic
   base, which feeds it at every T0*, there is no steady state (it was called not_fluidized); with e_b 0.9
   it is the atmosphere at T_crit, where the base neither feeds nor takes (found with the Brent of the
   e = e_w = 1 bed: T0* = T_crit to its bisection, 1e-13; z_m* = T0* for an isothermal atmosphere). A wall
   that dissipates gives an ordinary steady state below T_crit. */
static void test_knudsen_lossless_atmosphere(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    (void)state;
    p.N = 0.863;
    p.R = 21.24;
    p.V = 1.0;
    p.e = 0.514;
    p.e_w = p.e_b = 1.0;
    p.flux = VB_FLUX_FOURIER_NOG0;
    p.top = VB_TOP_KNUDSEN_V;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_NO_STEADY_STATE);
    p.e_b = 0.9;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    {
        vb_model m;
        assert_int_equal(vb_model_init(&m, &p), VB_OK);
        VB_ASSERT_CLOSE(r.T0, vb__critical_temperature(&m), 1e-12, 0, "the lossless atmosphere sits at T_crit");
    }
    VB_ASSERT_CLOSE(r.zm, r.T0, 1e-13, 0, "isothermal atmosphere");
    VB_ASSERT_CLOSE(6.0 * p.R * p.R * r.eta0 * r.T0, p.N, 1e-8, 0, "its mass");
    p.e_w = 0.9; /* a wall that dissipates: below T_crit */
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.has_zc && r.zc == 0.0);
    {
        vb_model m;
        assert_int_equal(vb_model_init(&m, &p), VB_OK);
        assert_true(r.T0 < vb__critical_temperature(&m));
    }
}

/* Knudsen gaps. With a Knudsen top N(eta0) jumps where the transition enters the bed; an N inside the jump has
   no solution in the model and gets its own status, not no_convergence (random beds found this: 11 of 3000
   Knudsen-top beds in the fuzz box). Two mechanisms, each with an N inside the gap and one on each side:
   - at the base (eta_r, Fourier law, a dense layer floating on a hot base): below eta_r the bed is all tail
     (z_c = 0, N <= 83.98 measured), just above it z_c jumps to 12.4 (N >= 95.59);
   - at the top (eta_v): while z_c < z_top = 33.56 the tail's mass counts (N >= 6786 measured), when z_c passes
     z_top it does not (N <= 5154 at the jump).
   The N on each side are 0.5-6 % away from the measured edges, far beyond rtol. */
static void check_gap_bed(vb_params p, double N_below, double N_gap, double N_above, int below_all_tail)
{
    vb_result r;
    p.N = N_below;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    if (below_all_tail) {
        assert_true(r.has_zc && r.zc == 0.0);
    } else {
        assert_false(r.has_zc);
    }
    p.N = N_gap;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_KNUDSEN_GAP);
    assert_true(r.zm == 0.0 && r.eta0 == 0.0); /* no half-written result */
    assert_string_equal(vb_status_name(VB_ERR_KNUDSEN_GAP), "knudsen_gap");
    p.N = N_above;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.has_zc && r.zc > 1.0);
}

static void test_knudsen_gap(void **state)
{
    vb_params p = vb_paper_params();
    (void)state;
    p.R = 7.559; p.V = 4.738; p.z_top = 172.3; p.e = 0.9; p.e_w = 0.563; p.e_b = 0.533;
    p.top = VB_TOP_KNUDSEN_R;
    p.flux = VB_FLUX_FOURIER;
    check_gap_bed(p, 80.0, 90.0, 100.0, 1);
    p = vb_paper_params();
    p.R = 60.69; p.V = 6.27; p.z_top = 33.56; p.e = 0.518; p.e_w = 0.611; p.e_b = 0.672;
    p.top = VB_TOP_KNUDSEN_V;
    p.flux = VB_FLUX_FOURIER;
    check_gap_bed(p, 5000.0, 5853.0, 7000.0, 0);
}

/* N(eta0) need not be monotone with a Knudsen top: for this bed (found by a random search) it crosses
   N smoothly at eta0 0.0072573 (z_c 5.7075), drops where z_c reaches z_top and jumps again near eta0 0.0195,
   where the coarse search lands. The jump must not cut the search short (knudsen_gap is only a verdict on a
   search that failed), and Newton does not start from the jump before the full search has had its turn (from
   the jump it lands on a denser solution at eta0 0.0201): the full search finds the looser one, as before the
   knudsen_gap status existed. Tolerances: 1e-4 relative on eta0 and z_c (rtol 1.27e-4). */
static void test_knudsen_nonmonotone_N(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    (void)state;
    p.N = 183.78496875062348; p.R = 16.742275725704513; p.V = 1.5746218152554674;
    p.e = 0.58248343764941124; p.e_w = 0.87680750342459668; p.e_b = 0.90841551908160145;
    p.flux = VB_FLUX_FOURIER_NOG0;
    p.eos = VB_EOS_IDEAL;
    p.z_top = 6.7544252063086327;
    p.rtol = 1.2658386144100972e-4;
    p.top = VB_TOP_KNUDSEN_V;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(r.eta0, 0.0072573, 1e-4, 0, "the looser solution");
    VB_ASSERT_CLOSE(r.zc, 5.7075, 1e-4, 0, "its Knudsen height");
}

/* The other side of that rule (random search, 3000 Knudsen-top beds against version 0.1.0): here the full
   search at full tolerance also ends at a jump, and only Newton from the coarse jump reaches the solution
   (eta0 0.00146209, z_c 164.57, z_m* 127.958, as 0.1.0 found). Without the fallback this bed was knudsen_gap.
   Tolerances: 1e-4 relative (rtol 5.2e-5). */
static void test_knudsen_newton_from_jump(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    (void)state;
    p.N = 2535.5088362097226; p.R = 39.952995380878008; p.V = 8.2923623080662114;
    p.z_top = 172.45444095986031; p.e = 0.87693846599928049; p.e_w = 0.89719103353859664;
    p.e_b = 0.74652647788973647; p.rtol = 5.1663772318109805e-05;
    p.top = VB_TOP_KNUDSEN_V;
    p.flux = VB_FLUX_FOURIER;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(r.eta0, 0.00146209, 1e-4, 0, "the solution beside the jump");
    VB_ASSERT_CLOSE(r.zc, 164.57, 1e-4, 0, "its Knudsen height");
    VB_ASSERT_CLOSE(r.zm, 127.958, 1e-4, 0, "its z_m*");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_knudsen_gap),
        cmocka_unit_test(test_knudsen_nonmonotone_N),
        cmocka_unit_test(test_knudsen_newton_from_jump),
        cmocka_unit_test(test_zc_meets_criterion),
        cmocka_unit_test(test_mass_and_tail_integrals),
        cmocka_unit_test(test_flux_at_zc),
        cmocka_unit_test(test_continuity_and_above_ztop),
        cmocka_unit_test(test_radial_under_3_percent),
        cmocka_unit_test(test_hydro_has_no_zc),
        cmocka_unit_test(test_all_knudsen_bed),
        cmocka_unit_test(test_knudsen_under_lid),
        cmocka_unit_test(test_knudsen_lossless_atmosphere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
