/* No false refusals: beds whose solutions cool far below T0* are solved (checked by a shot of the other
   formulation of the energy balance), a bed's capacity is one number whatever N is asked and never above a
   refused N, a bound is labelled a bound, and the error estimates are as tight as they are safe. The beds
   come from the random campaigns of docs/robustness.md section 7. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"
#include <string.h>

static vb_profile_node nodes[VB_MAX_STEPS];

typedef struct bed {
    vb_flux_law flux;
    vb_energy_input input;
    double R, V, e, e_w, e_b, z_top, N;
} bed;

static vb_params params_of(const bed *b)
{
    vb_params p = vb_params_default();
    p.flux = b->flux;
    p.input = b->input;
    p.R = b->R;
    p.V = b->V;
    p.e = b->e;
    p.e_w = b->e_w;
    p.e_b = b->e_b;
    p.z_top = b->z_top;
    p.N = b->N;
    p.second_check = VB_SECOND_NEVER;
    return p;
}

/* The other formulation: the state (eta, T*, T*') with T*'' from the conservative balance (vb_rhs), not the
   shots' flux bracket, integrated by DOPRI5 at 1e-11 to z_top from the solution's base state. Its top flux
   (vb_model_flux) must vanish against J0* and its integral of eta hold N: both to 1e-6, the solve's own
   rtol 1e-8 and the wall of the second formulation near a cold top (T*' is steep where T* is small). An
   open cell is checked up to the height where its analytic tail starts (the tail's loss is what the flux
   there must still carry, a few 1e-5 of J0*). */
static int other_rhs(void *user, double z, const double *y, double *f) { return vb_rhs((const vb_model *)user, z, y, f); }

static void check_other_formulation(const vb_params *p, const vb_result *r, const char *what)
{
    vb_model m;
    vb_ode_problem prob;
    vb_ode_options opt;
    vb_ode_report rep;
    double y[VB_NSTATE] = {0.0}, z1 = p->z_top > 0.0 ? p->z_top : r->z_tail, J;
    int i;
    assert_int_equal(vb_model_init(&m, p), VB_OK);
    memset(&prob, 0, sizeof prob);
    memset(&opt, 0, sizeof opt);
    prob.dim = VB_NSTATE;
    prob.rhs = other_rhs;
    prob.user = &m;
    opt.rtol = 1e-11;
    for (i = 0; i < VB_NSTATE; ++i) opt.atol[i] = 1e-14 * r->eta0 * r->T0 * r->T0; /* the moments start at 0 */
    opt.atol[VB_ETA] = 1e-300;                                       /* eta: relative, over many decades */
    opt.atol[VB_T] = 1e-14 * r->T0;
    opt.atol[VB_DT] = 1e-14 * fabs(r->dT0);
    y[VB_ETA] = r->eta0;
    y[VB_T] = r->T0;
    y[VB_DT] = r->dT0;
    if (vb_dopri5(&prob, 0.0, z1, y, &opt, &rep) != VB_OK) fail_msg("%s: the other formulation failed at z %g", what, rep.t);
    J = vb_model_flux(&m, y);
    if (p->z_top > 0.0 && !(fabs(J) <= 1e-6 * r->J0)) fail_msg("%s: J(z_top)/J0 = %.3g", what, J / r->J0);
    if (p->z_top == VB_ZTOP_OPEN && !(J >= -1e-6 * r->J0 && J <= 1e-3 * r->J0)) fail_msg("%s: J(z_tail)/J0 = %.3g", what, J / r->J0);
    if (p->z_top > 0.0) VB_ASSERT_CLOSE(6.0 * p->R * p->R * y[VB_M0], p->N, 1e-6, 0, "the other formulation holds N");
}

/* min T* / T0* over a solved profile's nodes */
static double min_T_ratio(const vb_profile *prof, double T0)
{
    double m = 1e300;
    int k;
    for (k = 0; k < prof->count; ++k) m = vb__min(m, prof->nodes[k].c[0][VB_T]);
    return m / T0;
}

/* Beds whose solutions cool below 1 % of T0* high up, which a collapse floor at 1 % of T0* refuses as too_dense:
   Fourier's law without g0 and Kumaran's input in a small cell (the bed a user reported; an independent
   implementation puts z_m* at 6.0935 at z_top = 50), and cold-topped beds of the campaign, open and cut. */
static void test_cold_tops_solved(void **state)
{
    static const bed beds[] = {
        {VB_FLUX_FOURIER_NOG0, VB_INPUT_KUMARAN, 4.23788, 2.601924, 0.883133, 0.625276, 0.887468, 50.0, 104.5},
        {VB_FLUX_FOURIER_NOG0, VB_INPUT_KUMARAN, 4.23788, 2.601924, 0.883133, 0.625276, 0.887468, 0.0, 104.5},
        {VB_FLUX_FOURIER, VB_INPUT_KUMARAN, 3.72719843, 2.13211609, 0.671367152, 0.856677921, 0.85802903, 50.0, 46.5432656},
        {VB_FLUX_FOURIER, VB_INPUT_WARR_HUNTLEY, 5.63709272, 4.2697832, 0.723185199, 0.688589603, 0.695459245, 0.0, 125.991445},
        {VB_FLUX_FOURIER_NOG0, VB_INPUT_RICHMAN, 6.16851803, 3.52655256, 0.746747921, 0.578823668, 0.923711688, 0.0, 179.661573},
    };
    int k;
    (void)state;
    for (k = 0; k < (int)(sizeof beds / sizeof beds[0]); ++k) {
        vb_params p = params_of(&beds[k]);
        vb_result r;
        vb_profile prof;
        char what[64];
        vb_profile_init(&prof, nodes, VB_MAX_STEPS);
        snprintf(what, sizeof what, "cold bed %d", k);
        if (vb_solve(&p, &r, &prof) != VB_OK) fail_msg("%s: %s", what, vb_status_name(r.status));
        if (!(min_T_ratio(&prof, r.T0) < 1e-2)) fail_msg("%s: min T*/T0* %.3g, not a cold top", what, min_T_ratio(&prof, r.T0));
        check_other_formulation(&p, &r, what);
        if (k == 0) VB_ASSERT_CLOSE(r.zm, 6.0934793, 1e-7, 0, "the reported bed (independent: 6.0934793)");
        if (k == 1) VB_ASSERT_CLOSE(r.zm, 6.0934793, 1e-6, 0, "open: the same bed, its top nearly empty");
    }
}

/* One capacity whatever N is asked, below every refused N and above every solved one. Beds where a curve
   follower can name different capacities for different N (tens of grains apart) or a capacity above the N
   it refused: Jenkins beds whose fold is a hairpin sharper than the path's steps, or whose path leaves the
   start the wrong way. Asked at 0.999 and 1.001 to 1.05 of the capacity: consistent to the capacity's own error. */
static void test_coherent_refusals(void **state)
{
    static const bed beds[] = {
        {VB_FLUX_JENKINS, VB_INPUT_RICHMAN, 2.07788271, 1.37143803, 0.911145205, 0.619296011, 0.616824265, 50.0, 0.0},
        {VB_FLUX_JENKINS, VB_INPUT_RICHMAN, 2.31562938, 0.849300264, 0.735554188, 0.622602463, 0.735005355, 0.0, 0.0},
        {VB_FLUX_JENKINS, VB_INPUT_RICHMAN, 21.1200987, 0.825995487, 0.652306521, 0.708688353, 0.819608305, 50.0, 0.0},
    };
    static const double above[] = {1.001, 1.01, 1.05};
    int k, i;
    (void)state;
    for (k = 0; k < (int)(sizeof beds / sizeof beds[0]); ++k) {
        vb_params p = params_of(&beds[k]);
        vb_result r;
        double cap, err;
        p.N = 1e6; /* above the a-priori bound: refused at once, the bound labelled */
        assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
        assert_int_equal(r.N_max_kind, VB_CAPACITY_BOUND);
        VB_ASSERT_CLOSE(r.err_N_max, r.N_max, 0, 0, "a bound: the capacity lies in (0, N_max]");
        p.N = 0.99 * r.N_max; /* below the bound: the fold */
        assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
        assert_int_equal(r.N_max_kind, VB_CAPACITY_FOLD);
        cap = r.N_max;
        err = r.err_N_max;
        assert_true(err < 1e-3 * cap);
        for (i = 0; i < 3; ++i) {
            p.N = above[i] * cap;
            if (vb_solve(&p, &r, NULL) != VB_ERR_TOO_DENSE) fail_msg("bed %d at %g N_max: %s", k, above[i], vb_status_name(r.status));
            assert_int_equal(r.N_max_kind, VB_CAPACITY_FOLD);
            if (!(r.N_max < p.N)) fail_msg("bed %d: refused N %.9g names N_max %.9g", k, p.N, r.N_max);
            VB_ASSERT_CLOSE(r.N_max, cap, 0, err + r.err_N_max, "one capacity whatever N is asked");
        }
        p.N = 0.999 * cap;
        if (vb_solve(&p, &r, NULL) != VB_OK) fail_msg("bed %d at 0.999 N_max: %s", k, vb_status_name(r.status));
        assert_int_equal(r.N_max_kind, r.N_max > 0.0 ? VB_CAPACITY_FOLD : VB_CAPACITY_NONE);
    }
}

/* p solved at rtol; the estimates must bound the true errors against ref (a solve at 1e-12). The true
   errors in *tz, *tT. */
static vb_result solve_bounded(vb_params p, double rtol, const vb_result *ref, const char *what, double *tz,
                               double *tT)
{
    vb_result r;
    p.rtol = rtol;
    if (vb_solve(&p, &r, NULL) != VB_OK) fail_msg("%s rtol %g: %s", what, rtol, vb_status_name(r.status));
    *tz = fabs(r.zm - ref->zm);
    *tT = fabs(r.Tm - ref->Tm);
    if (!(*tz <= r.err_zm && *tT <= r.err_Tm))
        fail_msg("%s rtol %g: errors %.3g %.3g rtol, estimates %.3g %.3g rtol", what, rtol, *tz / ref->zm / rtol,
                 *tT / ref->Tm / rtol, r.err_zm / r.zm / rtol, r.err_Tm / r.Tm / rtol);
    return r;
}

/* A ripple is not a fold. Round a flat top the follower's steps can fall to 1e-5, where N along the path
   wobbles by a few 1e-6 (the path's shots are good to 1e-5): a local maximum of that size is no fold. On
   this Jenkins bed (from the capacity campaign) N = 414.209 once named a "capacity" of 411.298 found on such
   a ripple, while every other N named 412.148; the loose branch holds 411.5 grains, so 411.298 was no limit. */
/* No refusal where a solution exists, next to folds in the dense range, where the curve of roots turns sharply
   by the wall factor's pole and a second branch runs close by:
   - a Jenkins bed in a cell 1.7 grains in radius (fold at eta0 0.2487): asked N 12.36976, a refinement once
     settled past the top and refused it with 12.3461 +- 5e-6, while N 12.3698 solves and the capacity found
     from above is 12.36989;
   - a Jenkins bed with the ideal-gas equation of state (fold at eta0 0.229, N_max 437.0327 from above): N 437.031
     was refused with 437.029 +- 0.27, N inside the error bar, though a solution exists there (found from a
     guess at the fold).
   Either a solution or no_convergence naming a capacity whose error bar reaches the true one. */
static void test_no_refusal_next_to_dense_folds(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    int st;
    (void)state;
    p.flux = VB_FLUX_JENKINS;
    p.input = VB_INPUT_RICHMAN;
    p.R = 1.7447074407518386;
    p.V = 0.31730661212186562;
    p.e = 0.95678179359580606;
    p.e_w = 0.73436905407775876;
    p.e_b = 0.8166018299219977;
    p.second_check = VB_SECOND_NEVER;
    p.N = 12.3698;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    p.N = 13.9;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    VB_ASSERT_CLOSE(r.N_max, 12.3698892, 0, r.err_N_max + 1e-6, "the capacity from above");
    p.N = 12.36976;
    st = vb_solve(&p, &r, NULL);
    if (st != VB_OK) {
        assert_int_equal(st, VB_ERR_NO_CONVERGENCE);
        assert_true(r.N_max + r.err_N_max >= 12.3698); /* the capacity named reaches the N that solves */
    }
    p = vb_params_default();
    p.flux = VB_FLUX_JENKINS;
    p.input = VB_INPUT_RICHMAN;
    p.eos = VB_EOS_IDEAL;
    p.R = 10.355831111741065;
    p.V = 1.1976483304771182;
    p.e = 0.51908388282667906;
    p.e_w = 0.9961369259253432;
    p.e_b = 0.68056268097381656;
    p.z_top = VB_ZTOP_PAPER;
    p.rtol = 1e-10;
    p.second_check = VB_SECOND_NEVER;
    p.N = 437.031;
    st = vb_solve(&p, &r, NULL);
    assert_int_not_equal(st, VB_ERR_TOO_DENSE);
    if (st != VB_OK) assert_true(st == VB_ERR_NO_CONVERGENCE && r.N_max_kind == VB_CAPACITY_FOLD && r.N_max + r.err_N_max >= p.N);
}

/* A fold that tops a side branch is not the bed's capacity: a dense Fourier bed (Kumaran's input, a wide cell)
   has, beside the main branch, colder solutions whose densest layer hugs eta = 1/4; they fold at N 515.73,
   while the main branch holds up to 563.3065 (traced along it: solutions at 540, 560 and 563.2, checked by
   the other formulation). A refusal from a start on the side branch used to name 515.73. The capacity's
   tolerance: its own error bar (2.5e-4 here) and the 1e-6 of the traced value's last digit. */
static void test_side_branch_fold_is_no_capacity(void **state)
{
    const bed b = {VB_FLUX_FOURIER, VB_INPUT_KUMARAN, 9.6152531048263299, 0.31357345148296034, 0.99333970816636585,
                   0.64091539657435836, 0.43086791352805098, VB_ZTOP_OPEN, 563.2};
    vb_params p = params_of(&b);
    vb_result r;
    (void)state;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_true(r.eta_max < 0.2499); /* the main branch, not the side one that hugs 1/4 */
    check_other_formulation(&p, &r, "the main branch at N 563.2");
    p.N = 563.36;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    assert_int_equal(r.N_max_kind, VB_CAPACITY_FOLD);
    VB_ASSERT_CLOSE(r.N_max, 563.3065, 0, r.err_N_max + 1e-4, "the main branch's capacity");
    assert_true(r.err_N_max < 0.01);
}

/* The same next to eta = 1/4 at the base itself: a Garzo-Dufty bed (Richman's input, the kinetic wall loss,
   z_top 50) whose base layer nears 1/4 has two roots 0.08 % apart in T0* at one eta0 (0.34681 and 0.34710,
   holding 176.85 and 177.0 grains); a climb that followed the colder one named 176.85 +- 0.16 while N 177.16
   solves (an independent shot holds the top flux to 1.9e-9 of J0 and N to 2e-10 there). No refusal may name
   a capacity whose error bar ends below a solved N. */
static void test_fold_beside_a_warmer_root(void **state)
{
    const bed b = {VB_FLUX_GARZO_DUFTY, VB_INPUT_RICHMAN, 10.518572915210409, 0.41516589795042103, 0.66092073313794319,
                   0.35607031547762624, 0.33680558865443511, VB_ZTOP_PAPER, 177.16};
    vb_params p = params_of(&b);
    vb_result r;
    int st;
    (void)state;
    p.wall_loss = VB_WALL_KINETIC;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    p.N = 177.2;
    st = vb_solve(&p, &r, NULL);
    if (st == VB_ERR_TOO_DENSE || st == VB_ERR_NO_CONVERGENCE) {
        if (r.N_max_kind == VB_CAPACITY_FOLD) assert_true(r.N_max + r.err_N_max >= 177.16);
    } else {
        assert_int_equal(st, VB_OK);
    }
}

/* A fold whose top lies beyond the chord its refinement searches (2.5 chords past an end, on this Fourier bed
   with the ideal-gas equation of state and the kinetic wall loss): a refinement that stops with the top
   still at the end of what it searched has found a lower bound, not the fold. Refused at 1.01 of the
   capacity it used to name 182.95630 +- 8e-5, 1.6e-5 of N below the 182.95927 that refusals at 1.001, 1.05
   and 1.2 name. Both refusals must agree within their error bars. */
static void test_fold_beyond_the_chord(void **state)
{
    static const double N[] = {183.142234597, 184.788868075, 219.551130386};
    const bed b = {VB_FLUX_FOURIER, VB_INPUT_KUMARAN, 8.13681993, 0.390735906, 0.959534395, 0.939745453, 0.564189718,
                   VB_ZTOP_OPEN, 183.142234597};
    vb_params p = params_of(&b);
    vb_result r[3];
    int k;
    (void)state;
    p.wall_loss = VB_WALL_KINETIC;
    p.eos = VB_EOS_IDEAL;
    for (k = 0; k < 3; ++k) {
        p.N = N[k];
        assert_int_equal(vb_solve(&p, &r[k], NULL), VB_ERR_TOO_DENSE);
        assert_int_equal(r[k].N_max_kind, VB_CAPACITY_FOLD);
    }
    for (k = 1; k < 3; ++k)
        VB_ASSERT_CLOSE(r[k].N_max, r[0].N_max, 0, r[k].err_N_max + r[0].err_N_max, "one capacity whatever N is refused");
    p.N = 0.999 * r[0].N_max; /* and below it the bed solves */
    assert_int_equal(vb_solve(&p, &r[1], NULL), VB_OK);
}

/* A capacity the open cell's tail cannot settle says so: a Garzo-Dufty bed at e 0.64 (Richman's input, the
   kinetic wall loss, R* 40.9) whose tail has no limit at its fold names capacities that move with the
   tolerance (6063, 6050, 6034 grains along the curve at rtol 1e-8, 1e-10, 1e-12), by more than their error:
   its refusal carries top_unconverged. The default bed's refusal, whose tail converges, does not. */
static void test_refusal_with_an_unsettled_top(void **state)
{
    const bed b = {VB_FLUX_GARZO_DUFTY, VB_INPUT_RICHMAN, 40.908474103677662, 0.68653479229466574, 0.64295404126474576,
                   0.383478776831296, 0.57491877628051435, VB_ZTOP_OPEN, 7000.0};
    vb_params p = params_of(&b);
    vb_result r;
    (void)state;
    p.wall_loss = VB_WALL_KINETIC;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    assert_true(r.warnings & VB_WARN_TOP_UNCONVERGED);
    p = vb_params_default();
    p.N = 2000.0;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    assert_int_equal(r.warnings & VB_WARN_TOP_UNCONVERGED, 0);
}

static void test_ripple_is_no_fold(void **state)
{
    static const double asked[] = {412.19, 414.208962943, 420.0};
    static const bed b = {VB_FLUX_JENKINS, VB_INPUT_KUMARAN, 7.3786368325644558, 2.1339970661312759,
                          0.65134077599067464, 0.50535146749608217, 0.66305897909267875, 0.0, 411.5};
    vb_params p = params_of(&b);
    vb_result r;
    double cap = 0.0, err = 0.0;
    int k;
    (void)state;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK); /* held by the loose branch, above the ripple */
    for (k = 0; k < 3; ++k) {
        p.N = asked[k];
        assert_int_equal(vb_solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
        assert_int_equal(r.N_max_kind, VB_CAPACITY_FOLD);
        assert_true(r.N_max > 411.5 && r.N_max < p.N);
        if (k == 0) {
            cap = r.N_max;
            err = r.err_N_max;
        } else {
            VB_ASSERT_CLOSE(r.N_max, cap, 0, err + r.err_N_max, "one capacity whatever N is asked");
        }
    }
}

/* A bed whose root is sensitive (|G J^-1| of 5 to 8: the bulk numbers move 5 to 8 times the residual the
   Newton polish stops at): a residual within rtol leaves an error of up to 3.3 rtol in T_m*, beyond a
   fixed multiple of rtol (the estimate was 3.1 rtol). The final residual's lever covers it, at the fast
   preset's tolerance too. Bounds against rtol 1e-12; the campaign's true errors here: 2.7, 3.5, 3.3 rtol. */
static void test_error_estimate_sensitive_root(void **state)
{
    static const double tols[] = {1e-5, 1e-6, 1e-8};
    static const bed b = {VB_FLUX_JENKINS, VB_INPUT_RICHMAN, 20.1275879, 4.5257546, 0.709990591, 0.612472231,
                          0.86444325, 0.0, 3048.61479};
    vb_params p = params_of(&b);
    vb_result ref, r;
    int k;
    (void)state;
    p.rtol = 1e-12;
    assert_int_equal(vb_solve(&p, &ref, NULL), VB_OK);
    for (k = 0; k < 3; ++k) {
        double tz, tT;
        r = solve_bounded(p, tols[k], &ref, "sensitive root", &tz, &tT);
        assert_true(r.err_Tm <= 20.0 * tols[k] * r.Tm); /* the lever is a few rtol here, not a blanket */
    }
}

/* Next to a capacity the root is ill-conditioned (|G J^-1| of about 60 relative on the default bed at
   N 1531.13, 1.5e-6 below its fold): the shots' own error in the residuals, well within rtol, moves z_m* by
   20 rtol and more. The estimate carries it; the lever of the final residual alone fell 2 to 9 times short.
   At rtol 1e-6 the answer is the crossing shot of curve following, at 3e-7 and 1e-8 a polish from it. */
static void test_error_estimate_near_capacity(void **state)
{
    static const double tols[] = {1e-6, 3e-7, 1e-8};
    static const double Ns[] = {1531.13, 1531.0};
    vb_params p = vb_params_default();
    vb_result ref, r;
    int i, k;
    (void)state;
    p.second_check = VB_SECOND_NEVER;
    for (i = 0; i < 2; ++i) {
        p.N = Ns[i];
        p.rtol = 1e-12;
        assert_int_equal(vb_solve(&p, &ref, NULL), VB_OK);
        for (k = 0; k < 3; ++k) {
            double tz, tT;
            r = solve_bounded(p, tols[k], &ref, i == 0 ? "N 1531.13" : "N 1531", &tz, &tT);
            /* and not a blanket: within 100 times the error, or within 10 rtol where the error is small */
            assert_true(r.err_zm <= vb__max(100.0 * tz, 10.0 * tols[k] * r.zm));
        }
    }
}

/* too_dense is a claim about the bed: it comes with the capacity it found (a fold, or the content bound).
   A very hot dilute bed (V* 2000, N 700 in R* 14: N 100 solves, and the content bound is far above) whose
   search loses its inner roots once came back too_dense with no N_max at all; a failed search is
   no_convergence. */
static void test_too_dense_has_a_capacity(void **state)
{
    static const double Vs[] = {2000.0, 5000.0, 1e4};
    vb_params p = vb_params_default();
    vb_result r;
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        int st;
        p.V = Vs[k];
        p.N = 700;
        st = vb_solve(&p, &r, NULL);
        if (st == VB_ERR_TOO_DENSE) {
            assert_true(r.N_max_kind == VB_CAPACITY_FOLD || r.N_max_kind == VB_CAPACITY_BOUND);
            assert_true(r.N_max > 0.0 && r.N_max < p.N);
        }
        assert_true(st == VB_OK || st == VB_ERR_TOO_DENSE || st == VB_ERR_NO_CONVERGENCE || st == VB_ERR_WORK_LIMIT);
    }
}

/* Asking for the profile does not change the answer. A solution found as a crossing of curve following
   (here from a wild warm start, at a loose rtol 0.0152: a fuzzer's bed) is the crossing's shot at 1e-6; the
   profile's shot was once made at rtol instead, a different shot with a flux residual of 0.036 > rtol. */
static void test_profile_keeps_the_crossing(void **state)
{
    static const bed b = {VB_FLUX_BREY, VB_INPUT_RICHMAN, 12.468333433646443, 0.71498523931527103,
                          0.60295262073701072, 0.57030594338902874, 0.51960784313725494, 0.0, 303.18664831892448};
    vb_params p = params_of(&b);
    vb_result bulk, with;
    vb_profile prof;
    (void)state;
    p.rtol = 0.015210954803954365;
    p.guess_eta0 = 7.1715403234039895e-06;
    p.guess_T0 = 0.079695922520979984;
    p.second_check = VB_SECOND_AUTO;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &bulk, NULL), VB_OK);
    assert_int_equal(vb_solve(&p, &with, &prof), VB_OK);
    assert_true(fabs(with.flux_residual) <= p.rtol && fabs(with.number_residual) <= p.rtol);
    VB_ASSERT_CLOSE(with.zm, bulk.zm, 0, 0, "the same shot, bit for bit");
    VB_ASSERT_CLOSE(with.Tm, bulk.Tm, 0, 0, "the same shot, bit for bit");
}

/* The error estimates against rtol 1e-12 solves, every law, open cell: they bound the true error of z_m*
   and T_m*, and stay within 100 times the solve's relative error (the larger of the two; the campaign's
   per-solve median is 5.5 at 1e-6, 17 at 1e-8). The open cell's tail term shrinks with rtol like the rest (a
   tail slope limit read as 1/2 for the laws without a density-gradient term made it 7e-6 of z_m* at rtol
   1e-10 for Jenkins and both Fourier laws). */
static void test_error_estimates_tight(void **state)
{
    static const double tols[] = {1e-6, 1e-8, 1e-10};
    int law, k;
    (void)state;
    for (law = 0; law < VB_FLUX_COUNT; ++law) {
        vb_params p = vb_params_default();
        vb_result ref, r;
        p.flux = (vb_flux_law)law;
        p.rtol = 1e-12;
        assert_int_equal(vb_solve(&p, &ref, NULL), VB_OK);
        for (k = 0; k < 3; ++k) {
            double tz, tT, rel;
            r = solve_bounded(p, tols[k], &ref, vb_choice_name(VB_CHOICE_FLUX, law), &tz, &tT);
            rel = vb__max(tz / ref.zm, tT / ref.Tm);
            if (k < 2 && !(vb__max(r.err_zm / r.zm, r.err_Tm / r.Tm) <= 100.0 * rel))
                fail_msg("law %d rtol %g: estimate %.3g against the error %.3g", law, tols[k],
                         vb__max(r.err_zm / r.zm, r.err_Tm / r.Tm), rel);
            assert_true(r.err_zm <= 6.0 * tols[k] * r.zm); /* the tail's share is of the tolerance's order */
        }
    }
}

/* Next to a fold the mass curve's start can hold both branches' roots close together: the branch asked for is
   the one returned. Two beds an independent campaign found returning the denser solution when a failed
   start went to the curve (an open cell at 0.998 of its capacity, a lidded one at 0.996): the looser one by
   default (branch loose, the taller bed), the denser one when asked, each on its own branch. */
static void test_mass_curve_keeps_the_branch(void **state)
{
    static const struct {
        double R, V, e, e_w, e_b, z_top;
        int lid;
        double N;
    } beds[] = {
        {18.6216, 0.361036, 0.928937, 0.586771, 0.894054, 0.0, 0, 1631.864238},
        {16.0999, 0.240265, 0.879977, 0.845498, 0.90657, 62.0909, 1, 884.2838934},
    };
    int i;
    (void)state;
    for (i = 0; i < 2; ++i) {
        vb_params p = vb_params_default();
        vb_result loose, dense;
        p.R = beds[i].R;
        p.V = beds[i].V;
        p.e = beds[i].e;
        p.e_w = beds[i].e_w;
        p.e_b = beds[i].e_b;
        p.z_top = beds[i].z_top;
        p.lid = beds[i].lid;
        p.e_lid = beds[i].lid ? 1.0 : 0.0;
        p.N = beds[i].N;
        assert_int_equal(vb_solve(&p, &loose, NULL), VB_OK);
        assert_int_equal(loose.branch, VB_BRANCH_LOOSE);
        p.branch = VB_BRANCH_DENSE;
        assert_int_equal(vb_solve(&p, &dense, NULL), VB_OK);
        assert_int_equal(dense.branch, VB_BRANCH_DENSE);
        assert_true(loose.zm > dense.zm + 100.0 * (loose.err_zm + dense.err_zm)); /* two solutions, apart */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cold_tops_solved),
        cmocka_unit_test(test_coherent_refusals),
        cmocka_unit_test(test_no_refusal_next_to_dense_folds),
        cmocka_unit_test(test_side_branch_fold_is_no_capacity),
        cmocka_unit_test(test_fold_beyond_the_chord),
        cmocka_unit_test(test_fold_beside_a_warmer_root),
        cmocka_unit_test(test_refusal_with_an_unsettled_top),
        cmocka_unit_test(test_ripple_is_no_fold),
        cmocka_unit_test(test_error_estimate_sensitive_root),
        cmocka_unit_test(test_error_estimate_near_capacity),
        cmocka_unit_test(test_too_dense_has_a_capacity),
        cmocka_unit_test(test_profile_keeps_the_crossing),
        cmocka_unit_test(test_error_estimates_tight),
        cmocka_unit_test(test_mass_curve_keeps_the_branch),
    };
    return cmocka_run_group_tests_name("capacity, collapse and error estimates", tests, NULL, NULL);
}
