/* Sensitivities (vb_params.sensitivity): dz_m* / dp and dT_m* / dp for p = V*, N, R*, e, e_w, e_b against
   central differences of full solves, on the paper's bed and on two beds that curve sharply (a Jenkins bed near
   its capacity, the Fourier law's dense bed at V* 1.142). The reference: solves at rtol 1e-11, step 1e-4 of the
   parameter's scale (V*, N, R*, or 1 - e): its own error is about 1e-8 of the derivative (truncation h^2, noise
   rtol/h = 1e-7 at most). Checked: the stated error bounds the difference to the reference (the error is an
   estimate the caller relies on), and the derivative is good to 5e-4 relative at rtol 1e-8 (measured: at most
   2.9e-4 over these beds and every flux law, input and top; the stated errors are 8 to 1e5 times the true). */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

static void check_bed(const vb_params *bed, const char *what)
{
    vb_params p = *bed;
    vb_result r;
    int k;
    p.sensitivity = VB_SENS_ALL;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_int_equal(r.sens_mask, VB_SENS_ALL);
    for (k = 0; k < VB_PARAM_COUNT; ++k) {
        vb_params q = *bed;
        vb_result a, b;
        double *v = vb_param_field(&q, k), x = *v, h = 1e-4 * (k <= VB_PARAM_R ? x : 1.0 - x), dz, dT;
        q.rtol = 1e-11;
        *v = x + h;
        assert_int_equal(vb_solve(&q, &a, NULL), VB_OK);
        *v = x - h;
        assert_int_equal(vb_solve(&q, &b, NULL), VB_OK);
        dz = (a.zm - b.zm) / (2.0 * h);
        dT = (a.Tm - b.Tm) / (2.0 * h);
        if (!(fabs(r.sens_zm[k] - dz) <= r.err_sens_zm[k] && fabs(r.sens_Tm[k] - dT) <= r.err_sens_Tm[k]))
            fail_msg("%s, d/d %s: zm %.10g vs %.10g (err %.3g), Tm %.10g vs %.10g (err %.3g)", what,
                     vb_choice_name(VB_CHOICE_PARAM, k), r.sens_zm[k], dz, r.err_sens_zm[k], r.sens_Tm[k], dT,
                     r.err_sens_Tm[k]);
        VB_ASSERT_CLOSE(r.sens_zm[k], dz, 5e-4, 0, what);
        VB_ASSERT_CLOSE(r.sens_Tm[k], dT, 5e-4, 0, what);
        /* the base state's derivatives, by the same differences */
        VB_ASSERT_CLOSE(r.sens_eta0[k], (a.eta0 - b.eta0) / (2.0 * h), 1e-3, 1e-9, what);
        VB_ASSERT_CLOSE(r.sens_T0[k], (a.T0 - b.T0) / (2.0 * h), 1e-3, 1e-9, what);
    }
}

static void test_paper_bed(void **state)
{
    vb_params p = vb_params_default();
    (void)state;
    check_bed(&p, "the paper's bed, open cell");
    p.z_top = VB_ZTOP_PAPER;
    p.V = 1.544;
    check_bed(&p, "V* 1.544 at z_top 50");
}

static void test_sharp_beds(void **state)
{
    vb_params p = vb_params_default();
    (void)state;
    p.flux = VB_FLUX_JENKINS;
    p.N = 1400.0;
    p.V = 0.74;
    check_bed(&p, "Jenkins, N 1400, V* 0.74");
    p = vb_params_default();
    p.flux = VB_FLUX_FOURIER;
    check_bed(&p, "Fourier, V* 1.142 (eta_max 0.2)");
}

/* Nothing asked, nothing done: the result is the plain solve's, field for field. A tabulated input has no
   e_b sensitivity (its table is for one e_b) but every other one. Bits outside the list are refused. */
static void test_asked_for(void **state)
{
    static vb_ie_table tab;
    vb_params p = vb_params_default();
    vb_result a, b;
    double dzdV;
    (void)state;
    assert_int_equal(vb_solve(&p, &a, NULL), VB_OK);
    p.sensitivity = 0;
    assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
    assert_int_equal(b.sens_mask, 0);
    a.work.n_rhs = b.work.n_rhs; /* the time is not a result */
    assert_true(a.zm == b.zm && a.Tm == b.Tm && a.err_zm == b.err_zm && a.work.n_shots == b.work.n_shots);
    p.sensitivity = 1 << VB_PARAM_V;
    assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
    assert_int_equal(b.sens_mask, 1 << VB_PARAM_V);
    assert_true(a.zm == b.zm && a.Tm == b.Tm && a.eta0 == b.eta0); /* the solution itself is untouched */
    dzdV = b.sens_zm[VB_PARAM_V];
    assert_int_equal(vb_ie_table_init(&tab, VB_IE_WARR_HUNTLEY, p.e_b), VB_OK);
    p.input = VB_INPUT_WH_TABLE;
    p.ie_table = &tab;
    p.sensitivity = VB_SENS_ALL;
    assert_int_equal(vb_solve(&p, &b, NULL), VB_OK);
    assert_int_equal(b.sens_mask, VB_SENS_ALL & ~(1 << VB_PARAM_EB));
    /* the table's Warr-Huntley is the closed form to ~1e-10: the same derivative within the stated error */
    VB_ASSERT_CLOSE(b.sens_zm[VB_PARAM_V], dzdV, 0, b.err_sens_zm[VB_PARAM_V], "tabulated Warr-Huntley");
    p.sensitivity = VB_SENS_ALL + 1;
    assert_non_null(vb_params_problem(&p));
    assert_int_equal(vb_solve(&p, &b, NULL), VB_ERR_INVALID_ARGUMENT);
}

/* vb_fit on synthetic measurements, the model's own z_m*, T_m* at known inputs (rtol 1e-11): each fit recovers
   its inputs to 1e-6 (the fit's solves run at 1e-10 and its sensitivities are good to ~1e-6, so the steps
   converge to ~1e-9; measured 2e-9). One input from one measurement has sigma = err / |dz_m* / dp| exactly (the
   covariance of a 1 x 1 problem); V* and e_w from z_m* and T_m* move both almost alike: flagged. */
static void synth(double V, double e_w, double *zm, double *Tm)
{
    vb_params p = vb_params_default();
    vb_result r;
    p.V = V;
    p.e_w = e_w;
    p.rtol = 1e-11;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    *zm = r.zm;
    *Tm = r.Tm;
}

static void test_fit(void **state)
{
    vb_params p = vb_params_default(), f;
    vb_fit_result fr;
    double zm, Tm;
    (void)state;
    synth(1.142, 0.75, &zm, &Tm);
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_EW, zm, 0.05, 0.0, 0.0, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 0.75, 1e-6, 0, "e_w from z_m*");
    VB_ASSERT_CLOSE(f.e_w, 0.75, 1e-6, 0, "the fitted bed");
    VB_ASSERT_CLOSE(fr.sigma[VB_PARAM_EW], 0.05 / fabs(fr.solve.sens_zm[VB_PARAM_EW]), 1e-9, 0, "sigma = err / slope");
    assert_int_equal(fr.warnings, 0);
    /* V from both numbers (least squares, one input and two measurements) */
    synth(1.3, 0.68, &zm, &Tm);
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_V, zm, 0.01, Tm, 0.01, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_V], 1.3, 1e-6, 0, "V* from z_m*, T_m*");
    /* V and e_w from both: an ill-conditioned pair, found all the same from exact data, and flagged */
    assert_int_equal(vb_fit(&p, (1 << VB_PARAM_V) | (1 << VB_PARAM_EW), zm, 0.01, Tm, 0.01, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_V], 1.3, 1e-6, 0, "V*");
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 0.68, 1e-6, 0, "e_w");
    assert_true(fr.condition > VB_FIT_ILL_CONDITIONED && (fr.warnings & VB_FIT_WARN_ILL_CONDITIONED));
    assert_true(fabs(fr.correlation) > 0.99);
    /* both inputs away from the start: e 0.95, e_w 0.8 from the default 0.91, 0.68 (the descent first runs e_w
       into its bound at 1, which holds it there until the descent turns back) */
    {
        vb_params t = vb_params_default();
        vb_result rt;
        t.e = 0.95;
        t.e_w = 0.8;
        t.rtol = 1e-12;
        assert_int_equal(vb_solve(&t, &rt, NULL), VB_OK);
        assert_int_equal(vb_fit(&p, (1 << VB_PARAM_E) | (1 << VB_PARAM_EW), rt.zm, 0.01, rt.Tm, 0.01, &f, &fr), VB_OK);
        VB_ASSERT_CLOSE(fr.value[VB_PARAM_E], 0.95, 1e-6, 0, "e, from afar");
        VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 0.8, 1e-5, 0, "e_w, from afar (ill-conditioned: 1e-5)");
        assert_int_equal(fr.dof, 0);
    }
    /* heights no V*, N or R* reaches (the bed too dense below, or as tall as it gets): out of reach with the
       nearest bed, never ok with a large chi^2 */
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_V, 0.5, 0.01, 0.0, 0.0, &f, &fr), VB_ERR_TARGET_OUT_OF_REACH);
    assert_true(fr.chi2 > 1.0 && fr.value[VB_PARAM_V] > 0.0);
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_N, 50.0, 0.01, 0.0, 0.0, &f, &fr), VB_ERR_TARGET_OUT_OF_REACH);
    /* a height no e_w reaches: out of reach, at the bound */
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_EW, 9.0, 0.05, 0.0, 0.0, &f, &fr), VB_ERR_TARGET_OUT_OF_REACH);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 1.0, 0, 0, "stopped at e_w = 1");
    /* with a second measurement (a least-squares fit, not an exact one) the same height is an answer at the
       bound, flagged: at_bound, and poor_fit (chi^2 far beyond its one degree of freedom) */
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_EW, 9.0, 0.05, Tm, 0.05, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 1.0, 0, 0, "held at e_w = 1");
    assert_int_equal(fr.warnings & (VB_FIT_WARN_AT_BOUND | VB_FIT_WARN_POOR_FIT), VB_FIT_WARN_AT_BOUND | VB_FIT_WARN_POOR_FIT);
    assert_int_equal(fr.measurements, 2);
    /* more inputs than measurements, none at all, or no measurement: refused */
    assert_int_equal(vb_fit(&p, (1 << VB_PARAM_E) | (1 << VB_PARAM_EW), zm, 0.05, 0.0, 0.0, &f, &fr), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_fit(&p, 0, zm, 0.05, 0.0, 0.0, &f, &fr), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_fit(&p, VB_SENS_ALL, zm, 0.05, Tm, 0.05, &f, &fr), VB_ERR_INVALID_ARGUMENT); /* six inputs */
    assert_int_equal(vb_fit(&p, 1 << VB_PARAM_EW, zm, 0.0, 0.0, 0.0, &f, &fr), VB_ERR_INVALID_ARGUMENT);
}

/* A profile as the measurement (vb_fit_profile): 30 heights z* 0-14.5 of eta (error 0.002) and T* (0.05), from
   a solve at rtol 1e-12. Exact data give back the inputs to 1e-6 (as the bulk fit: the fit's solves run at
   1e-10); the profile tells e from e_w where z_m* and T_m* cannot (its condition far below the bulk pair's).
   sigma of one input is 1 / sqrt(sum of its squared weighted slopes): against central differences of solves
   at rtol 1e-11 (the fit's own one-sided slopes carry 1e-4 of truncation: 2e-3). Noisy data (a fixed
   pseudo-random draw of the stated errors) give chi^2 near its degrees of freedom, and errors stated ten times
   too small a poor_fit warning; measurements above the fitted bed's z_kn are counted and flagged. */
static vb_profile_node g_fit_nodes[4 * 2000];

typedef struct synth_profile {
    double z[30], eta[30], T[30], err_eta[30], err_T[30];
    vb_profile_data d;
} synth_profile;

static void synth_profile_of(const vb_params *truth, synth_profile *s)
{
    vb_params t = *truth;
    vb_profile prof;
    vb_result r;
    int i;
    t.rtol = 1e-12;
    vb_profile_init(&prof, g_fit_nodes, 2000);
    assert_int_equal(vb_solve(&t, &r, &prof), VB_OK);
    for (i = 0; i < 30; ++i) {
        s->z[i] = 0.5 * i;
        assert_int_equal(vb_profile_eval(&prof, s->z[i], &s->eta[i], &s->T[i]), VB_OK);
        s->err_eta[i] = 0.002;
        s->err_T[i] = 0.05;
    }
    memset(&s->d, 0, sizeof s->d);
    s->d.n = 30;
    s->d.z = s->z;
    s->d.eta = s->eta;
    s->d.err_eta = s->err_eta;
    s->d.T = s->T;
    s->d.err_T = s->err_T;
}

/* the sum over the data of (d value / d e_w / err)^2 by central differences of solves at rtol 1e-11 */
static double profile_information_ew(const vb_params *bed, const synth_profile *s)
{
    vb_params q = *bed;
    vb_profile pa, pb;
    vb_result ra, rb;
    double h = 1e-4 * (1.0 - bed->e_w), sum = 0.0;
    int i;
    q.rtol = 1e-11;
    vb_profile_init(&pa, g_fit_nodes, 2000);
    vb_profile_init(&pb, g_fit_nodes + 2000, 2000);
    q.e_w = bed->e_w + h;
    assert_int_equal(vb_solve(&q, &ra, &pa), VB_OK);
    q.e_w = bed->e_w - h;
    assert_int_equal(vb_solve(&q, &rb, &pb), VB_OK);
    for (i = 0; i < s->d.n; ++i) {
        double ea, Ta, eb, Tb, de, dT;
        assert_int_equal(vb_profile_eval(&pa, s->z[i], &ea, &Ta), VB_OK);
        assert_int_equal(vb_profile_eval(&pb, s->z[i], &eb, &Tb), VB_OK);
        de = (ea - eb) / (2.0 * h * s->err_eta[i]);
        dT = (Ta - Tb) / (2.0 * h * s->err_T[i]);
        sum += de * de + dT * dT;
    }
    return sum;
}

static void test_fit_profile(void **state)
{
    vb_params p = vb_params_default(), t = vb_params_default(), f;
    vb_fit_result fr, bulk;
    static synth_profile s;
    unsigned long seed = 12345;
    double info;
    int i;
    (void)state;
    /* e_w from exact data */
    t.e_w = 0.75;
    synth_profile_of(&t, &s);
    assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 0.75, 1e-6, 0, "e_w from the profile");
    VB_ASSERT_CLOSE(f.e_w, 0.75, 1e-6, 0, "the fitted bed");
    assert_int_equal(fr.dof, 59);
    /* the fitted bed is collisionless above z_kn 9.09: the 11 heights 9.5-14.5, both values at each */
    assert_true(fr.solve.z_kn > 9.0 && fr.solve.z_kn < 9.5);
    assert_int_equal(fr.warnings, VB_FIT_WARN_COLLISIONLESS);
    assert_int_equal(fr.collisionless, 22);
    info = profile_information_ew(&f, &s);
    VB_ASSERT_CLOSE(fr.sigma[VB_PARAM_EW], 1.0 / sqrt(info), 2e-3, 0, "sigma from the profile's slopes");
    /* e and e_w: the pair z_m*, T_m* flag as ill-conditioned is sharp from the profile */
    t.e = 0.95;
    t.e_w = 0.8;
    synth_profile_of(&t, &s);
    assert_int_equal(vb_fit_profile(&p, (1 << VB_PARAM_E) | (1 << VB_PARAM_EW), &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_E], 0.95, 1e-6, 0, "e from the profile");
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 0.8, 1e-6, 0, "e_w beside it");
    {
        vb_result rt;
        t.rtol = 1e-12;
        assert_int_equal(vb_solve(&t, &rt, NULL), VB_OK);
        assert_int_equal(vb_fit(&p, (1 << VB_PARAM_E) | (1 << VB_PARAM_EW), rt.zm, 0.01, rt.Tm, 0.01, &f, &bulk), VB_OK);
        assert_true(bulk.condition > VB_FIT_ILL_CONDITIONED && fr.condition < VB_FIT_ILL_CONDITIONED);
    }
    /* three at once (V*, e, e_w) */
    t.V = 1.25;
    t.e = 0.93;
    t.e_w = 0.72;
    synth_profile_of(&t, &s);
    assert_int_equal(vb_fit_profile(&p, (1 << VB_PARAM_V) | (1 << VB_PARAM_E) | (1 << VB_PARAM_EW), &s.d, g_fit_nodes,
                                    4 * 2000, &f, &fr), VB_OK);
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_V], 1.25, 1e-6, 0, "V* of three");
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_E], 0.93, 1e-6, 0, "e of three");
    VB_ASSERT_CLOSE(fr.value[VB_PARAM_EW], 0.72, 1e-6, 0, "e_w of three");
    /* noisy data: chi^2 within 4 standard deviations (sqrt(2 dof) = 10.9) of dof 59, no warning; errors stated
       ten times too small: a poor fit */
    t = vb_params_default();
    t.e_w = 0.75;
    synth_profile_of(&t, &s);
    for (i = 0; i < 30; ++i) {
        double u[4];
        int k;
        for (k = 0; k < 4; ++k) { /* a 64-bit LCG's top bits, uniform in (0, 1) */
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            u[k] = ((seed >> 11) & ((1UL << 40) - 1)) / 1099511627776.0 + 1e-13;
        }
        s.eta[i] += s.err_eta[i] * sqrt(-2.0 * log(u[0])) * cos(2.0 * 3.14159265358979 * u[1]);
        s.T[i] += s.err_T[i] * sqrt(-2.0 * log(u[2])) * cos(2.0 * 3.14159265358979 * u[3]);
    }
    assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_OK);
    assert_true(fabs(fr.chi2 - 59.0) < 4.0 * sqrt(2.0 * 59.0));
    assert_int_equal(fr.warnings & VB_FIT_WARN_POOR_FIT, 0);
    assert_true(fabs(fr.value[VB_PARAM_EW] - 0.75) < 4.0 * fr.sigma[VB_PARAM_EW]);
    for (i = 0; i < 30; ++i) {
        s.err_eta[i] *= 0.1;
        s.err_T[i] *= 0.1;
    }
    assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_OK);
    assert_true(fr.warnings & VB_FIT_WARN_POOR_FIT);
    /* a noisy eta below 0 is a measurement (60 of them), and a height where the model holds no grains moves
       nothing: no direction to fit, refused as no_convergence */
    {
        double keep = s.eta[29];
        s.eta[29] = -0.001;
        assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_OK);
        assert_int_equal(fr.measurements, 60);
        s.eta[29] = keep;
    }
    {
        vb_profile_data far = s.d;
        double z = 1e300, eta = 0.0, err = 0.01;
        far.n = 1;
        far.z = &z;
        far.eta = &eta;
        far.err_eta = &err;
        far.T = NULL;
        assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &far, g_fit_nodes, 4 * 2000, &f, &fr), VB_ERR_NO_CONVERGENCE);
    }
    /* refused: a height below the resting grain's centre or above a lid, no measurement, four inputs, too few
       nodes for the profiles */
    s.z[3] = -1.0;
    assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_ERR_INVALID_ARGUMENT);
    s.z[3] = 1.5;
    {
        vb_params lid = p;
        lid.z_top = 10.0;
        lid.lid = 1;
        assert_int_equal(vb_fit_profile(&lid, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_ERR_INVALID_ARGUMENT);
    }
    s.d.err_T = NULL;
    s.d.eta = NULL;
    assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_ERR_INVALID_ARGUMENT);
    s.d.err_T = s.err_T;
    assert_int_equal(vb_fit_profile(&p, (1 << VB_PARAM_V) | (1 << VB_PARAM_N) | (1 << VB_PARAM_E) | (1 << VB_PARAM_EW),
                                    &s.d, g_fit_nodes, 4 * 2000, &f, &fr), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_fit_profile(&p, 1 << VB_PARAM_EW, &s.d, g_fit_nodes, 20, &f, &fr), VB_ERR_PROFILE_CAPACITY);
}

/* Under a lid of the wall's material (e_lid left 0), d/d e_w moves the lid's restitution with the wall's, as a
   solve at e_w + h does: against central differences of full solves, within the stated error. */
static void test_lid_follows_wall(void **state)
{
    vb_params p = vb_params_default(), q;
    vb_result r, a, b;
    const double h = 1e-4;
    (void)state;
    p.z_top = 20.0;
    p.lid = 1;
    p.sensitivity = 1 << VB_PARAM_EW;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    q = p;
    q.sensitivity = 0;
    q.rtol = 1e-11;
    q.e_w = p.e_w + h;
    assert_int_equal(vb_solve(&q, &a, NULL), VB_OK);
    q.e_w = p.e_w - h;
    assert_int_equal(vb_solve(&q, &b, NULL), VB_OK);
    VB_ASSERT_CLOSE(r.sens_zm[VB_PARAM_EW], (a.zm - b.zm) / (2.0 * h), 0, r.err_sens_zm[VB_PARAM_EW], "lid with the wall");
}

/* The parameter words into bits: the list's own words, "all", spaces around a word; anything else -1. */
static void test_param_mask_parse(void **state)
{
    (void)state;
    assert_int_equal(vb_param_mask_parse("V"), 1 << VB_PARAM_V);
    assert_int_equal(vb_param_mask_parse("V,ew"), (1 << VB_PARAM_V) | (1 << VB_PARAM_EW));
    assert_int_equal(vb_param_mask_parse(" e , eb "), (1 << VB_PARAM_E) | (1 << VB_PARAM_EB));
    assert_int_equal(vb_param_mask_parse("all"), VB_SENS_ALL);
    assert_int_equal(vb_param_mask_parse("N,R,e,ew,eb,V"), VB_SENS_ALL);
    assert_int_equal(vb_param_mask_parse(""), -1);
    assert_int_equal(vb_param_mask_parse("V,"), -1);
    assert_int_equal(vb_param_mask_parse(",V"), -1);
    assert_int_equal(vb_param_mask_parse("v"), -1); /* the words are exact */
    assert_int_equal(vb_param_mask_parse("e_w"), -1);
    assert_int_equal(vb_param_mask_parse(NULL), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_bed),
        cmocka_unit_test(test_sharp_beds),
        cmocka_unit_test(test_asked_for),
        cmocka_unit_test(test_fit),
        cmocka_unit_test(test_fit_profile),
        cmocka_unit_test(test_lid_follows_wall),
        cmocka_unit_test(test_param_mask_parse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
