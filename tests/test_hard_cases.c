/* Hard cases: dense beds at and beyond the most grains the cell holds, nearly and exactly elastic
   grains, the isothermal e = e_w = 1 bed against its analytic solution, very dilute and very hot beds, a base
   too weak for the bed, very wide and narrow cells, short and tall z_top, extreme tolerances.

   Every solution is checked the same way (check_solution): both residuals within max(rtol, 1e-10), N
   recovered, every returned double finite, and, on the recorded profile, an independent composite-Simpson
   quadrature of N, z_m*, T_m* and of the energy balance J0* = J*(z_top) + integral of the dissipation
   (vb_model_dissipation depends on eta and T* only, so the profile's eta and T* suffice). Every error is
   checked too (check_error): the documented status, zeroed physical fields, finite everything.

   Bounded work: the documented caps. A shot takes at most VB_MAX_STEPS steps (accepted and rejected, its
   restart below T*'s first floor included); a solve asks for work before every residual evaluation and stops at
   VB_MAX_SHOTS shots or VB_MAX_RHS right-hand sides (work_limit), and its final recorded shot may add one more.
   A shot's right-hand sides, from the integrators' code: 2 per integration (f at the start, the first step's
   Euler probe), at most two integrations (the restart), and per attempted step DOPRI5 6 (stages 2..7, FSAL),
   DOP853 15 (stages 2..12, f at the step's end once accepted, and the 3 dense-output stages a shot always
   needs: its events and profile read the dense output). So on every solve, success or not:
       n_shots <= CAP_SHOTS = VB_MAX_SHOTS + 2,  n_rhs <= cap_rhs(integrator) = VB_MAX_RHS + 2 shot_rhs,
       shot_rhs = 6 VB_MAX_STEPS + 4 (DOPRI5) or 15 VB_MAX_STEPS + 4 (DOP853, and auto, whose tighter shots
       run DOP853), n_steps_last <= VB_MAX_STEPS.

   Where the library's answer is checked against the model rather than against itself (the capacity, the
   two solutions near the peak of N, the narrow cell), the reference is computed here from vb_shoot alone:
   scans and bisections on the top-flux residual of single shots at rtol 1e-10. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#include <string.h>

#define CAP_SHOTS (VB_MAX_SHOTS + 2L)
#define SHOT_RHS_DOPRI5 (6L * VB_MAX_STEPS + 4L)
#define SHOT_RHS_DOP853 (15L * VB_MAX_STEPS + 4L)

/* one shot's cap on n_rhs for p's integrator (p NULL: the default, auto), and the solve's */
static long shot_rhs(const vb_params *p)
{
    return p && p->integrator == VB_INTEGRATOR_DOPRI5 ? SHOT_RHS_DOPRI5 : SHOT_RHS_DOP853;
}
static long cap_rhs(const vb_params *p) { return VB_MAX_RHS + 2L * shot_rhs(p); }

static vb_profile_node nodes[VB_MAX_STEPS];

/* ------------------------------------------------------------------------------------------------
   Checks shared by every case
   ------------------------------------------------------------------------------------------------ */
static double tol_of(const vb_params *p) { return fmax(p->rtol == 0.0 ? 1e-8 : p->rtol, 1e-10); }

/* every double of vb_result, so "never NaN or Inf in a returned value" covers them all */
static void check_all_finite(const vb_result *r, const char *what)
{
    const double v[] = {r->eta0, r->T0, r->dT0, r->zm, r->Tm, r->N, r->J0, r->ie, r->flux_residual,
                        r->number_residual, r->zc, r->fail_z, r->err_zm, r->err_Tm, r->jac[0][0], r->jac[0][1],
                        r->jac[1][0], r->jac[1][1], r->eta_max, r->second_eta0, r->second_T0, r->second_zm,
                        r->second_Tm, r->second_eta_max};
    static const char *const names[] = {"eta0", "T0", "dT0", "zm", "Tm", "N", "J0", "ie", "flux_residual",
                                        "number_residual", "zc", "fail_z", "err_zm", "err_Tm", "jac[0][0]", "jac[0][1]",
                                        "jac[1][0]", "jac[1][1]", "eta_max", "second_eta0", "second_T0", "second_zm",
                                        "second_Tm", "second_eta_max"};
    size_t i;
    for (i = 0; i < sizeof v / sizeof v[0]; ++i)
        if (!isfinite(v[i])) fail_msg("%s: vb_result.%s = %g (status %s)", what, names[i], v[i], vb_status_name(r->status));
}

static void check_work(const vb_params *p, const vb_result *r, const char *what)
{
    if (!(r->work.n_shots >= 0 && r->work.n_shots <= CAP_SHOTS))
        fail_msg("%s: n_shots = %ld exceeds the cap %ld (status %s)", what, r->work.n_shots, CAP_SHOTS,
                 vb_status_name(r->status));
    if (!(r->work.n_rhs >= 0 && r->work.n_rhs <= cap_rhs(p)))
        fail_msg("%s: n_rhs = %ld exceeds the cap %ld (status %s)", what, r->work.n_rhs, cap_rhs(p),
                 vb_status_name(r->status));
    if (!(r->n_rhs_last >= 0 && r->n_rhs_last <= shot_rhs(p)))
        fail_msg("%s: the final shot's n_rhs = %ld exceeds one shot's cap %ld", what, r->n_rhs_last, shot_rhs(p));
    if (!(r->n_steps_last >= 0 && r->n_steps_last <= VB_MAX_STEPS))
        fail_msg("%s: n_steps_last = %ld exceeds VB_MAX_STEPS", what, r->n_steps_last);
}

static void check_error(const vb_params *p, const vb_result *r, int st, int expected, const char *what)
{
    if (st != expected)
        fail_msg("%s: status %s (%d), expected %s (%d)", what, vb_status_name(st), st, vb_status_name(expected),
                 expected);
    assert_int_equal(r->status, expected);
    check_all_finite(r, what);
    check_work(p, r, what);
    /* never a half-written answer */
    VB_ASSERT_CLOSE(r->eta0, 0.0, 0, 0, "error: physical fields zero");
    VB_ASSERT_CLOSE(r->T0, 0.0, 0, 0, "error: physical fields zero");
    VB_ASSERT_CLOSE(r->zm, 0.0, 0, 0, "error: physical fields zero");
    VB_ASSERT_CLOSE(r->N, 0.0, 0, 0, "error: physical fields zero");
}

/* Simpson sums over the recorded profile */
typedef struct quad {
    double M0, M1, M2, G; /* integrals of eta, z eta, T eta and of the dissipation (-dJ / dz) */
    double eta_min, T_min;
} quad;

static void profile_quadrature(const vb_model *m, const vb_profile *prof, quad *q)
{
    /* composite Simpson on each recorded step (8 panels a step, so the rule follows the integrator's own
       resolution: steps are short where the bed is dense or cold) */
    double y[VB_NSTATE];
    int i, k;
    memset(q, 0, sizeof *q);
    memset(y, 0, sizeof y);
    q->eta_min = q->T_min = HUGE_VAL;
    VB_ASSERT_CLOSE(prof->nodes[0].z, 0.0, 0, 0, "the profile starts at the base");
    /* the nodes reach z_top; a shot that ended at an event (the open cell's tail) records its last whole step */
    if (!(prof->nodes[prof->count - 1].z < prof->z_top &&
          prof->nodes[prof->count - 1].z + prof->nodes[prof->count - 1].h >= prof->z_top * (1.0 - 1e-12)))
        fail_msg("the profile's last node [%.17g, %.17g] does not reach z_top %.17g", prof->nodes[prof->count - 1].z,
                 prof->nodes[prof->count - 1].z + prof->nodes[prof->count - 1].h, prof->z_top);
    for (i = 0; i < prof->count; ++i) {
        /* 32 Simpson panels per node: DOP853's nodes (rtol <= 3e-7) are several times longer than DOPRI5's */
        double z0 = prof->nodes[i].z, z1 = fmin(z0 + prof->nodes[i].h, prof->z_top), dz = (z1 - z0) / 32.0;
        double s[4] = {0, 0, 0, 0};
        for (k = 0; k <= 32; ++k) {
            double z = k == 32 ? z1 : z0 + k * dz, w = (k == 0 || k == 32) ? 1.0 : (k % 2 ? 4.0 : 2.0), eta, T;
            int st = vb_profile_eval(prof, z, &eta, &T);
            if (st != VB_OK) fail_msg("vb_profile_eval(%g) = %s on [0, %g]", z, vb_status_name(st), prof->z_top);
            if (!isfinite(eta) || !isfinite(T) || !(eta >= 0.0) || !(eta < 0.25) || !(T > 0.0))
                fail_msg("profile at z* = %g: eta = %g, T* = %g (need 0 <= eta < 1/4, T* > 0, finite)", z, eta, T);
            y[VB_ETA] = eta;
            y[VB_T] = T;
            s[0] += w * eta;
            s[1] += w * z * eta;
            s[2] += w * T * eta;
            s[3] += w * vb_model_dissipation(m, y);
            q->eta_min = fmin(q->eta_min, eta);
            q->T_min = fmin(q->T_min, T);
        }
        q->M0 += s[0] * dz / 3.0;
        q->M1 += s[1] * dz / 3.0;
        q->M2 += s[2] * dz / 3.0;
        q->G += s[3] * dz / 3.0;
        if (i + 1 < prof->count)
            VB_ASSERT_CLOSE(prof->nodes[i + 1].z, z0 + prof->nodes[i].h, 1e-12, 0, "profile steps are contiguous");
    }
    if (m->p.z_top == VB_ZTOP_OPEN && m->p.top == VB_TOP_HYDRO) {
        /* an open cell's analytic tail above z_c, from the profile itself: z = z_c + T_c (e^v - 1), Simpson
           in v on [0, ln(1e6)] (its remaining mass there is below 1e-20 of the tail's) */
        const int n = 4000;
        double vmax = log(1e6), hv = vmax / n, s[4] = {0, 0, 0, 0};
        for (k = 0; k <= n; ++k) {
            double v = k * hv, z = prof->z_c + prof->T_c * expm1(v), jac = prof->T_c * exp(v);
            double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0), eta, T;
            assert_int_equal(vb_profile_eval(prof, z, &eta, &T), VB_OK);
            y[VB_ETA] = eta;
            y[VB_T] = T;
            s[0] += w * jac * eta;
            s[1] += w * jac * z * eta;
            s[2] += w * jac * T * eta;
            s[3] += w * jac * vb_model_dissipation(m, y);
        }
        q->M0 += s[0] * hv / 3.0;
        q->M1 += s[1] * hv / 3.0;
        q->M2 += s[2] * hv / 3.0;
        q->G += s[3] * hv / 3.0;
    }
}

/* A solution: residuals, N, finiteness, work, and (with a profile) the independent quadratures. The
   quadrature tolerance qtol = max(10 rtol, 1e-7): the profile is the final shot's dense output (degree 4 or
   7), accurate to about rtol; Simpson with 32 panels per node adds < 1e-9 here. */
static void check_solution(const vb_params *p, const vb_result *r, int st, const vb_profile *prof, const char *what)
{
    double tol = tol_of(p), rtol = p->rtol == 0.0 ? 1e-8 : p->rtol, qtol = fmax(10.0 * rtol, 1e-7);
    if (st != VB_OK) fail_msg("%s: status %s (%d), expected ok", what, vb_status_name(st), st);
    assert_int_equal(r->status, VB_OK);
    check_all_finite(r, what);
    check_work(p, r, what);
    if (!(r->eta0 > 0.0 && r->eta0 < 0.25 && r->T0 > 0.0 && r->J0 > 0.0))
        fail_msg("%s: eta0 = %g, T0 = %g, J0 = %g out of range", what, r->eta0, r->T0, r->J0);
    if (!(fabs(r->flux_residual) <= tol))
        fail_msg("%s: |flux_residual| = %.3g > %.3g", what, fabs(r->flux_residual), tol);
    if (!(fabs(r->number_residual) <= tol))
        fail_msg("%s: |number_residual| = %.3g > %.3g", what, fabs(r->number_residual), tol);
    VB_ASSERT_CLOSE(r->N, p->N, tol, 0, "N recovered to max(rtol, 1e-10)");
    if (prof) {
        vb_model m;
        quad q;
        double eta, T, R2 = 6.0 * p->R * p->R, Jtop = r->flux_residual * r->J0;
        int est;
        assert_int_equal(vb_model_init(&m, p), VB_OK);
        assert_true(prof->count > 0 && prof->count <= prof->capacity);
        if (m.p.z_top == VB_ZTOP_OPEN || (!m.p.lid && m.p.top == VB_TOP_HYDRO && r->z_tail > 0.0)) {
            /* an open cell, or a truncating top above a bed that empties below it: nodes to where the tail
               takes over, the tail above */
            assert_true(prof->has_tail && prof->tail_slope >= 0.0);
            VB_ASSERT_CLOSE(prof->z_top, r->z_tail, 0, 0, "the profile's nodes span [0, z_tail]");
            if (m.p.z_top != VB_ZTOP_OPEN) assert_true(r->z_tail < m.p.z_top && r->top_weight == 0.0);
        } else
            VB_ASSERT_CLOSE(prof->z_top, m.p.z_top, 0, 0, "a solution's profile spans [0, z_top]");
        assert_int_equal(vb_profile_eval(prof, 0.0, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(eta, r->eta0, 1e-15, 0, "profile starts at eta0");
        VB_ASSERT_CLOSE(T, r->T0, 1e-15, 0, "profile starts at T0");
        est = vb_profile_eval(prof, m.p.z_top, &eta, &T); /* README: evaluable anywhere on [0, z_top] */
        if (est != VB_OK)
            fail_msg("%s: vb_profile_eval(z_top = %.17g) = %s (last node ends at %.17g)", what, m.p.z_top,
                     vb_status_name(est), prof->nodes[prof->count - 1].z + prof->nodes[prof->count - 1].h);
        profile_quadrature(&m, prof, &q);
        VB_ASSERT_CLOSE(R2 * q.M0, p->N, qtol, 0, "N = 6 R*^2 (Simpson of the profile's eta)");
        VB_ASSERT_CLOSE(q.M1 / q.M0, r->zm, qtol, 0, "z_m* from Simpson of the profile");
        VB_ASSERT_CLOSE(q.M2 / q.M0, r->Tm, qtol, 0, "T_m* from Simpson of the profile");
        /* The energy balance of the whole bed: what the base puts in leaves through the top or is dissipated.
           J* is a difference of conduction and (Brey) the mu-term, each integrated to about rtol; where they
           nearly cancel (a cold bed on a weak base: J0* is 0.2 % of either at V* = 0.05) J0*'s own error is
           rtol times the terms, not times J0*. So the tolerance is qtol times the larger of J0* and the terms. */
        {
            double mu_term = vb_energy_flux(p->flux, p->eos, p->e, r->eta0, r->T0, 0.0);
            double cond = vb_energy_flux(p->flux, p->eos, p->e, r->eta0, r->T0, r->dT0) - mu_term;
            double Jscale = fmax(fabs(r->J0), fabs(cond) + fabs(mu_term));
            VB_ASSERT_CLOSE(Jtop + q.G, r->J0, 0, qtol * Jscale, "flux balance J0* = J*(z_top) + integral of dissipation");
        }
    }
}

static int solve(const vb_params *p, vb_result *r, vb_profile *prof)
{
    if (prof) vb_profile_init(prof, nodes, VB_MAX_STEPS);
    return vb_solve(p, r, prof);
}

static void expect_solution(const vb_params *p, vb_result *r, const char *what)
{
    vb_profile prof;
    int st = solve(p, r, &prof);
    check_solution(p, r, st, &prof, what);
}

static void expect_error(const vb_params *p, int expected, const char *what)
{
    vb_result r;
    int st = solve(p, &r, NULL);
    check_error(p, &r, st, expected, what);
}

/* ------------------------------------------------------------------------------------------------
   Independent reference from single shots (vb_shoot at rtol 1e-10)
   ------------------------------------------------------------------------------------------------ */
typedef struct ref {
    double eta0, T0, N, res, zm;
} ref;

/* One shot; 1 if it reached z_top (then *res = J*(z_top)/J0* and *N = 6 R*^2 integral eta). */
static int ref_shot(const vb_model *m, double eta0, double T0, double *res, double *N, double *zm)
{
    vb_shot s;
    if (vb_shoot(m, eta0, T0, &s, NULL) != VB_OK || s.outcome != VB_SHOT_REACHED_TOP) return 0;
    *res = s.J_end / s.J0;
    *N = 6.0 * m->p.R * m->p.R * s.y_end[VB_M0];
    if (zm) *zm = s.y_end[VB_M1] / s.y_end[VB_M0];
    return 1;
}

/* A root T0* of the top flux at eta0 on one branch: scan [Tlo, Thi] in n intervals for a sign change
   between two shots that both reached z_top (upper branch: the last crossing from + to -; lower: the first
   from - to +), then bisect it. Returns 1 and the root's N if found. */
static int ref_branch_root(const vb_model *m, double eta0, int upper, double Tlo, double Thi, int n, ref *out)
{
    double Tp = Tlo, rp = 0, Np, a = 0, b = 0, ra = 0;
    int okp = ref_shot(m, eta0, Tp, &rp, &Np, NULL), i, found = 0;
    for (i = 1; i <= n; ++i) {
        double T = Tlo + (Thi - Tlo) * i / n, r, N;
        int ok = ref_shot(m, eta0, T, &r, &N, NULL);
        if (ok && okp && ((upper && rp > 0.0 && r <= 0.0) || (!upper && rp < 0.0 && r >= 0.0))) {
            a = Tp;
            b = T;
            ra = rp;
            found = 1;
            if (!upper) break;
        }
        Tp = T;
        rp = r;
        okp = ok;
    }
    if (!found) return 0;
    for (i = 0; i < 60 && b - a > 1e-14 * b; ++i) {
        double c = 0.5 * (a + b), rc, Nc;
        if (!ref_shot(m, eta0, c, &rc, &Nc, NULL)) return 0; /* the root must lie inside a reached-top stretch */
        if ((rc > 0.0) == (ra > 0.0)) {
            a = c;
            ra = rc;
        } else {
            b = c;
        }
    }
    out->eta0 = eta0;
    out->T0 = 0.5 * (a + b);
    return ref_shot(m, eta0, out->T0, &out->res, &out->N, &out->zm);
}

/* A solution on one branch with N(eta0) = N: bisection on eta0 in [ea, eb] (N rising with eta0 along the
   branch), the T0* root re-scanned at each eta0 in [Tlo, Thi]. */
static int ref_branch_solution(const vb_params *p, double N, int upper, double ea, double eb, double Tlo, double Thi,
                               ref *out)
{
    vb_model m;
    vb_params q = *p;
    ref ra, rb, rc;
    int i;
    q.N = N;
    q.rtol = 1e-10;
    assert_int_equal(vb_model_init(&m, &q), VB_OK);
    if (!ref_branch_root(&m, ea, upper, Tlo, Thi, 200, &ra) || !ref_branch_root(&m, eb, upper, Tlo, Thi, 200, &rb))
        return 0;
    if (!(ra.N < N && rb.N > N)) return 0;
    for (i = 0; i < 45; ++i) {
        double c = 0.5 * (ra.eta0 + rb.eta0);
        double Tc = upper ? rb.T0 : ra.T0;
        if (!ref_branch_root(&m, c, upper, fmax(Tlo, Tc - 0.02), fmin(Thi, Tc + 0.02), 40, &rc)) return 0;
        if (rc.N < N) ra = rc; else rb = rc;
        if (fabs(rc.N / N - 1.0) < 1e-12) break;
    }
    *out = rc;
    return 1;
}

/* ------------------------------------------------------------------------------------------------
   Dense beds
   ------------------------------------------------------------------------------------------------ */
/* The library's capacity at V* = 1.142 (R* = 14, default bed) by bisection on N: every solve on the way is
   ok, too_dense, or (within the capacity's own error of it, where neither verdict is certain) no_convergence
   naming that capacity; N just below the edge solves, N beyond the capacity's error and far above give
   too_dense. */
static void test_dense_capacity_bisection(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    double lo = 1000.0, hi = 2000.0;
    int i, st;
    (void)state;
    p.N = lo;
    assert_int_equal(solve(&p, &r, NULL), VB_OK);
    p.N = hi;
    assert_int_equal(solve(&p, &r, NULL), VB_ERR_TOO_DENSE);
    for (i = 0; i < 40 && hi - lo > 1e-6 * hi; ++i) {
        p.N = 0.5 * (lo + hi);
        st = solve(&p, &r, NULL);
        check_work(&p, &r, "capacity bisection");
        if (st == VB_OK) lo = p.N;
        else if (st == VB_ERR_TOO_DENSE) hi = p.N;
        else if (st == VB_ERR_NO_CONVERGENCE && r.N_max_kind == VB_CAPACITY_FOLD && fabs(p.N - r.N_max) <= r.err_N_max)
            break; /* inside the capacity's error band: the edge is resolved to that error */
        else fail_msg("N = %.10g (V* 1.142): status %s, expected ok or too_dense", p.N, vb_status_name(st));
    }
    if (i < 40 && !(hi - lo <= 1e-6 * hi)) {
        double band = r.N_max + r.err_N_max;
        assert_true(r.err_N_max < 2e-6 * r.N_max); /* a tight band: 2.2e-3 of 1531 grains */
        hi = band * (1.0 + 1e-6); /* beyond the band, and beyond the spread of the bands other refusals name */
        lo = fmin(lo, r.N_max - r.err_N_max);
    }
    print_message("  library capacity at V* = 1.142, R* = 14: N in [%.7f, %.7f]\n", lo, hi);
    p.N = lo;
    expect_solution(&p, &r, "N just below the capacity");
    print_message("  N = %.7f: eta0 %.6f T0 %.6f z_m %.6f second_solution %d, %ld shots\n", lo, r.eta0, r.T0, r.zm,
                  r.second_solution, r.work.n_shots);
    p.N = hi;
    expect_error(&p, VB_ERR_TOO_DENSE, "N just above the capacity");
    p.N = 1.001 * hi;
    expect_error(&p, VB_ERR_TOO_DENSE, "N 0.1 % above the capacity");
    p.N = 2.0 * hi;
    expect_error(&p, VB_ERR_TOO_DENSE, "N twice the capacity");
    p.N = 1e6;
    expect_error(&p, VB_ERR_TOO_DENSE, "N = 1e6");
}

/* The capacity must be the model's: at N = 1530 a solution exists (found here from shots alone: eta0 ~
   0.16207, T0* ~ 3.9902, the hotter T0* root of the top flux), so vb_solve must return it; and
   none exists above N ~ 1531.1 (the two T0* roots merge at eta0 ~ 0.16211; scans of eta0 up to 0.2499 find
   no other root), so N = 1540 is too_dense. */
static void test_dense_capacity_is_the_models(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    ref s;
    int st;
    (void)state;
    p.N = 1530.0;
    assert_true(ref_branch_solution(&p, p.N, 1, 0.1605, 0.1621, 3.9, 4.1, &s));
    assert_true(fabs(s.res) <= 1e-9);
    VB_ASSERT_CLOSE(s.N, 1530.0, 1e-9, 0, "reference solution holds N = 1530");
    print_message("  reference solution N = 1530: eta0 %.9f T0 %.9f z_m %.7f (|J_top/J0| %.1e)\n", s.eta0, s.T0, s.zm,
                  fabs(s.res));
    p.N = 1540.0;
    expect_error(&p, VB_ERR_TOO_DENSE, "N = 1540, above the model's capacity");
    p.N = 1530.0;
    st = solve(&p, &r, &prof);
    if (st != VB_OK)
        fail_msg("N = 1530, V* = 1.142, R* = 14: vb_solve says %s, but the model has a solution there (eta0 %.7f, "
                 "T0* %.7f, z_m* %.6f)",
                 vb_status_name(st), s.eta0, s.T0, s.zm);
    check_solution(&p, &r, st, &prof, "N = 1530");
}

/* Near the peak of N there are two solutions. At N = 1520 (default bed) the top flux has two T0* roots for
   each eta0 near 0.161, and each branch meets N = 1520: the hotter at eta0 ~ 0.16143, the cooler and denser
   at eta0 ~ 0.16182 (both found here from shots alone). The library must return one of them and report the
   other (second_solution and second_*), both to 1e-6 relative: 100 x rtol, the reference being good to
   ~1e-10. */
static void test_dense_two_solutions_near_peak(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    ref up, low;
    int st;
    (void)state;
    p.N = 1520.0;
    p.second_check = VB_SECOND_ALWAYS;
    assert_true(ref_branch_solution(&p, p.N, 1, 0.1605, 0.1621, 3.9, 4.1, &up));
    assert_true(ref_branch_solution(&p, p.N, 0, 0.1605, 0.1621, 3.9, 4.1, &low));
    assert_true(fabs(up.res) <= 1e-9 && fabs(low.res) <= 1e-9);
    VB_ASSERT_CLOSE(up.N, 1520.0, 1e-9, 0, "reference solution 1 holds N");
    VB_ASSERT_CLOSE(low.N, 1520.0, 1e-9, 0, "reference solution 2 holds N");
    assert_true(low.eta0 > up.eta0 * (1.0 + 1e-3)); /* two distinct beds */
    print_message("  N = 1520: solution 1 eta0 %.9f T0 %.9f z_m %.7f; solution 2 eta0 %.9f T0 %.9f z_m %.7f\n",
                  up.eta0, up.T0, up.zm, low.eta0, low.T0, low.zm);
    st = solve(&p, &r, &prof);
    if (st != VB_OK)
        fail_msg("N = 1520, V* = 1.142, R* = 14: vb_solve says %s; the model has two solutions (eta0 %.7f and %.7f)",
                 vb_status_name(st), up.eta0, low.eta0);
    check_solution(&p, &r, st, &prof, "N = 1520");
    if (!(fabs(r.eta0 / up.eta0 - 1.0) <= 1e-6 || fabs(r.eta0 / low.eta0 - 1.0) <= 1e-6))
        fail_msg("N = 1520: vb_solve's eta0 = %.9f is neither solution (%.9f, %.9f)", r.eta0, up.eta0, low.eta0);
    VB_ASSERT_CLOSE(r.eta0, up.eta0, 1e-6, 0, "vb_solve returns the looser of the two beds");
    assert_int_equal(r.second_solution, 1);
    VB_ASSERT_CLOSE(r.second_eta0, low.eta0, 1e-6, 0, "second_eta0: the denser reference bed");
    VB_ASSERT_CLOSE(r.second_T0, low.T0, 1e-6, 0, "second_T0: the denser reference bed");
    VB_ASSERT_CLOSE(r.second_zm, low.zm, 1e-6, 0, "second_zm: the denser reference bed");
    print_message("  N = 1520: vb_solve reports both, %ld shots\n", r.work.n_shots);
}

/* Far from the fold. Past the capacity the curve of inner roots comes back as a colder branch whose dense
   layer approaches eta = 1/4, where it ends (at N ~ 1393, eta0 ~ 0.15632). It reaches N = 1400 at eta0
   0.156645 (T0* 3.872008, z_m* 3.0826, a layer at eta = 0.24999), in a window of T0* only ~0.25 % wide between
   two collapse regions. The reference is found here from shots alone (the lower T0* root, scanned). Cold,
   vb_solve returns the looser bed (eta0 0.155017, z_m* 3.3889, measured at rtol 1e-12) and reports the denser
   one; a warm start from the reported one converges to it (check_solution: residuals, N, energy balance).
   Tolerances: 1e-6 relative (100 x rtol). */
static void test_dense_second_solution_past_the_fold(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r, w;
    vb_profile prof;
    ref low;
    int st;
    (void)state;
    p.N = 1400.0;
    p.second_check = VB_SECOND_ALWAYS;
    assert_true(ref_branch_solution(&p, p.N, 0, 0.15640, 0.1580, 3.855, 3.90, &low));
    VB_ASSERT_CLOSE(low.N, 1400.0, 1e-9, 0, "reference denser bed holds N = 1400");
    st = solve(&p, &r, &prof);
    check_solution(&p, &r, st, &prof, "N = 1400, cold");
    VB_ASSERT_CLOSE(r.eta0, 0.155016866, 1e-6, 0, "cold: the looser bed");
    VB_ASSERT_CLOSE(r.zm, 3.388914, 1e-6, 0, "cold: its z_m*");
    assert_int_equal(r.second_solution, 1);
    VB_ASSERT_CLOSE(r.second_eta0, low.eta0, 1e-6, 0, "second_eta0 = the reference denser bed");
    VB_ASSERT_CLOSE(r.second_T0, low.T0, 1e-6, 0, "second_T0 = the reference denser bed");
    VB_ASSERT_CLOSE(r.second_zm, low.zm, 1e-6, 0, "second_zm = the reference, 9 % below the looser bed's");
    if (!(r.second_eta_max > 0.2499 && r.second_eta_max < 0.25))
        fail_msg("second_eta_max = %.6f: the denser bed's layer should be within 1e-4 of 1/4", r.second_eta_max);
    if (!(r.eta_max > r.eta0 * 1.2))
        fail_msg("eta_max = %.4f: the looser bed is inverted too (eta_max > 1.2 eta0 = %.4f)", r.eta_max, 1.2 * r.eta0);
    print_message("  N = 1400: second eta0 %.9f T0 %.9f z_m %.7f (reference %.9f %.9f %.7f), %ld shots\n",
                  r.second_eta0, r.second_T0, r.second_zm, low.eta0, low.T0, low.zm, r.work.n_shots);
    p.guess_eta0 = r.second_eta0;
    p.guess_T0 = r.second_T0;
    p.second_check = VB_SECOND_NEVER;
    st = solve(&p, &w, &prof); /* the looser bed is the answer, whatever the start */
    check_solution(&p, &w, st, &prof, "N = 1400, warm from the reported denser bed");
    VB_ASSERT_CLOSE(w.eta0, r.eta0, 1e-6, 0, "warm from the denser bed: the looser one is returned");
    assert_int_equal(w.branch, VB_BRANCH_LOOSE);
    p.branch = VB_BRANCH_DENSE; /* asked for: the denser one, with its profile, and the other looked for */
    p.second_check = VB_SECOND_ALWAYS;
    st = solve(&p, &w, &prof);
    check_solution(&p, &w, st, &prof, "N = 1400, the denser bed asked for");
    VB_ASSERT_CLOSE(w.eta0, r.second_eta0, 1e-6, 0, "branch dense: the denser bed");
    VB_ASSERT_CLOSE(w.zm, r.second_zm, 1e-6, 0, "branch dense: its z_m*");
    assert_int_equal(w.branch, VB_BRANCH_DENSE);
    VB_ASSERT_CLOSE(w.second_eta0, r.eta0, 1e-6, 0, "branch dense: the looser bed is the second");
}

/* Where there is one solution. The colder branch starts (at its eta = 1/4 end) at N ~ 1393.07 and N rises
   along it: at eta0 = 0.15634 its root holds more than 1393 grains (checked here from shots), so N = 1390
   has only the looser bed, and the search must say so; so must N = 1200, whose search follows the whole
   curve round the fold (eta_max 0.16 > VB_SECOND_CHECK_ETA). Asked never to look, a solve costs its usual
   ~26 shots; the search adds 80-130 (printed). */
static void test_dense_single_solution(void **state)
{
    vb_params p = vb_paper_params();
    vb_model m;
    vb_result r, q;
    ref end;
    int st;
    (void)state;
    p.rtol = 1e-10;
    assert_int_equal(vb_model_init(&m, &p), VB_OK);
    assert_true(ref_branch_root(&m, 0.15634, 0, 3.860, 3.875, 300, &end));
    if (!(end.N > 1393.0)) fail_msg("colder branch at eta0 0.15634 holds N = %.3f, expected > 1393", end.N);
    p = vb_paper_params();
    p.N = 1390.0;
    p.second_check = VB_SECOND_ALWAYS;
    st = solve(&p, &r, NULL);
    check_solution(&p, &r, st, NULL, "N = 1390");
    assert_true(r.eta_max >= VB_SECOND_CHECK_ETA); /* dense enough to have one */
    assert_int_equal(r.second_solution, 0);
    VB_ASSERT_CLOSE(r.second_eta0, 0.0, 0, 0, "no second solution: second_* zero");
    p.second_check = VB_SECOND_NEVER;
    st = solve(&p, &q, NULL);
    check_solution(&p, &q, st, NULL, "N = 1390, never look");
    VB_ASSERT_CLOSE(q.eta0, r.eta0, 0, 0, "the search does not change the answer");
    print_message("  N = 1390: %ld shots with the search, %ld without\n", r.work.n_shots, q.work.n_shots);
    assert_true(q.work.n_shots < r.work.n_shots);
    p = vb_paper_params();
    p.N = 1200.0;
    p.second_check = VB_SECOND_ALWAYS;
    st = solve(&p, &r, NULL);
    check_solution(&p, &r, st, NULL, "N = 1200");
    assert_int_equal(r.second_solution, 0);
    /* the default looks for none: the same shots as never, and second_possible says the bed is dense */
    p.second_check = VB_SECOND_AUTO;
    st = solve(&p, &r, NULL);
    p.second_check = VB_SECOND_NEVER;
    assert_int_equal(solve(&p, &q, NULL), VB_OK);
    assert_int_equal(r.work.n_shots, q.work.n_shots);
    assert_int_equal(r.second_possible, 1);
    assert_int_equal(q.second_possible, 0);
    /* a dilute bed: nothing possible */
    p.second_check = VB_SECOND_AUTO;
    p.N = 700.0;
    st = solve(&p, &r, NULL);
    p.second_check = VB_SECOND_NEVER;
    assert_int_equal(solve(&p, &q, NULL), VB_OK);
    check_solution(&p, &r, st, NULL, "N = 700");
    assert_true(r.eta_max < VB_SECOND_CHECK_ETA);
    assert_int_equal(r.work.n_shots, q.work.n_shots);
}

/* Two harder second solutions, each checked by a warm start from the reported one (an independent Newton
   solve that must land on it, to 1e-6) and by its residuals: V* = 2, N = 1925 (the fold is ten times
   tighter than at V* = 1.142: the continuation's steps fall to ~3e-5 round it), and a Jenkins-law,
   ideal-gas bed whose two solutions are far apart (eta0 0.092 and 0.123) and whose looser bed has
   eta_max 0.127, near the search's gate. The profile quadratures check the first; the second's layer comes
   within 1e-5 of eta = 1/4, where chi(eta) ~ 1/(1 - 4 eta) turns the dense output's ~1e-9 error in eta into
   ~1e-4 in the dissipation, too much for the energy balance's 1e-7: there residuals and N are checked. */
static void check_reported_second(vb_params p, int with_profile, const char *what)
{
    vb_result r, w;
    vb_profile prof;
    int st;
    p.second_check = VB_SECOND_ALWAYS;
    st = solve(&p, &r, NULL);
    check_solution(&p, &r, st, NULL, what);
    if (r.second_solution != 1) fail_msg("%s: second_solution %d, expected 1", what, r.second_solution);
    p.guess_eta0 = r.second_eta0;
    p.guess_T0 = r.second_T0;
    p.second_check = VB_SECOND_NEVER;
    p.branch = VB_BRANCH_DENSE;
    st = solve(&p, &w, with_profile ? &prof : NULL);
    check_solution(&p, &w, st, with_profile ? &prof : NULL, what);
    VB_ASSERT_CLOSE(w.eta0, r.second_eta0, 1e-6, 0, "warm from second_*: the same bed");
    VB_ASSERT_CLOSE(w.zm, r.second_zm, 1e-6, 0, "warm from second_*: its z_m*");
    VB_ASSERT_CLOSE(w.Tm, r.second_Tm, 1e-6, 0, "warm from second_*: its T_m*");
    if (!(fabs(w.eta0 / r.eta0 - 1.0) > 1e-3)) fail_msg("%s: the second bed is the first one", what);
    print_message("  %s: eta0 %.6f and %.6f, z_m %.4f and %.4f, %ld shots\n", what, r.eta0, r.second_eta0, r.zm,
                  r.second_zm, r.work.n_shots);
}

static void test_dense_second_solution_hard(void **state)
{
    vb_params p = vb_paper_params();
    (void)state;
    p.V = 2.0;
    p.N = 1925.0;
    check_reported_second(p, 1, "V* = 2, N = 1925");
    p = vb_paper_params();
    p.N = 148.3;
    p.V = 2.78;
    p.R = 4.44;
    p.e = 0.889;
    p.e_w = 0.797;
    p.flux = VB_FLUX_JENKINS;
    p.eos = VB_EOS_IDEAL;
    check_reported_second(p, 0, "Jenkins, ideal gas, R* = 4.44, N = 148.3");
    /* a second at its branch's very end (eta_max 0.2499994): the coarse shots of a warm start collapse 1e-5
       away from it, so that warm start must switch to finer shots (it once fell back to the
       cold search and returned the first solution) */
    p = vb_paper_params();
    p.N = 1529.92;
    p.R = 14.759;
    p.V = 0.853198;
    p.e = 0.8914;
    p.e_w = 0.616;
    p.e_b = 0.6678;
    p.input = VB_INPUT_KUMARAN;
    p.flux = VB_FLUX_JENKINS;
    check_reported_second(p, 0, "Kumaran, Jenkins, N = 1529.92");
}

/* No false second. At loose tolerances the search once came back along its own path where the curve ends
   (V* = 3, N = 2000: eta_max 0.14, a single solution, checked by a scan of T0* that found
   it) and reported the first solution as a second one, 5e-5 away; and a Knudsen top with "always". */
static void test_dense_no_false_second(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    int st;
    (void)state;
    p.V = 3.0;
    p.N = 2000.0;
    p.rtol = 1e-4;
    st = solve(&p, &r, NULL);
    check_solution(&p, &r, st, NULL, "V* = 3, N = 2000, rtol 1e-4");
    assert_true(r.eta_max >= VB_SECOND_CHECK_ETA); /* the search ran */
    assert_int_equal(r.second_solution, 0);
    p = vb_paper_params();
    p.N = 157.68;
    p.R = 5.1916;
    p.V = 1.47729;
    p.e = 0.9775;
    p.e_w = 0.7882;
    p.e_b = 0.7626;
    p.flux = VB_FLUX_FOURIER;
    p.top = VB_TOP_KNUDSEN_V;
    p.second_check = VB_SECOND_ALWAYS;
    p.rtol = 1e-3;
    st = solve(&p, &r, NULL);
    check_solution(&p, &r, st, NULL, "Knudsen-v, always, rtol 1e-3");
    if (r.second_solution && fabs(r.second_eta0 / r.eta0 - 1.0) < 1e-2)
        fail_msg("Knudsen-v: second eta0 %.8f is the first solution (%.8f) again", r.second_eta0, r.eta0);
}

/* A narrow cell near its capacity. R* = 2 holds at most about 26.3 grains in this model (the T0* roots merge
   at eta0 ~ 0.1586); at N = 24.5 a solution exists at eta0 ~ 0.15193, T0* ~ 3.49824 (found here from shots
   alone). N = 700 is far beyond and too_dense; N = 10 solves easily. */
static void test_narrow_cell(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    ref s;
    int st;
    (void)state;
    p.R = 2.0;
    p.N = 700.0;
    expect_error(&p, VB_ERR_TOO_DENSE, "R* = 2, N = 700");
    p.N = 30.0;
    expect_error(&p, VB_ERR_TOO_DENSE, "R* = 2, N = 30 (above the model's ~26.3)");
    p.N = 10.0;
    expect_solution(&p, &r, "R* = 2, N = 10");
    p.N = 24.5;
    assert_true(ref_branch_solution(&p, p.N, 1, 0.148, 0.156, 3.3, 3.7, &s));
    assert_true(fabs(s.res) <= 1e-9);
    VB_ASSERT_CLOSE(s.N, 24.5, 1e-9, 0, "reference solution holds N = 24.5");
    print_message("  R* = 2, N = 24.5 reference: eta0 %.9f T0 %.9f z_m %.7f\n", s.eta0, s.T0, s.zm);
    st = solve(&p, &r, &prof);
    if (st != VB_OK)
        fail_msg("R* = 2, N = 24.5: vb_solve says %s, but the model has a solution (eta0 %.7f, T0* %.7f, z_m* %.6f)",
                 vb_status_name(st), s.eta0, s.T0, s.zm);
    check_solution(&p, &r, st, &prof, "R* = 2, N = 24.5");
}

/* ------------------------------------------------------------------------------------------------
   Nearly and exactly elastic
   ------------------------------------------------------------------------------------------------ */
static void test_nearly_elastic(void **state)
{
    vb_params p = vb_paper_params();
    vb_result a, b;
    (void)state;
    p.e = 0.999;
    expect_solution(&p, &a, "e = 0.999");
    p.e = 1.0; /* lossy walls (e_w 0.68) and base still dissipate */
    expect_solution(&p, &b, "e = 1, e_w = 0.68");
    /* continuous in e: the grain-grain loss at e = 0.999 is 0.2 % of that at e = 0.91 */
    VB_ASSERT_CLOSE(a.zm, b.zm, 0.02, 0, "z_m* at e = 0.999 within 2 % of e = 1");
    p = vb_paper_params();
    p.e_w = 1.0; /* no wall loss */
    expect_solution(&p, &a, "e_w = 1");
}

/* e = e_w = 1: the bed loses energy only at the base, so J* is constant; J*(z_top) = 0 makes it zero
   everywhere. Then T*' = 0 (Brey's mu* vanishes at e = 1): the bed is isothermal at T_c, the root of
   I_e*(T_c) = 0, and the Carnahan-Starling force balance d/dz [eta Z(eta)] T_c = -eta integrates to
       ln eta + (8 eta - 9 eta^2 + 3 eta^3)/(1 - eta)^3 = F(eta0) - z* / T_c
   (d/d eta of the left side is D(eta)/(eta (1-eta)^4), D = 1 + 4 eta + 4 eta^2 - 4 eta^3 + eta^4), while
   integral eta dz* = T_c [P(eta0) - P(eta(z_top))], P = eta Z = eta (1 + eta + eta^2 - eta^3)/(1-eta)^3. */
static double cs_F(double x)
{
    double om = 1.0 - x;
    return log(x) + (8.0 * x - 9.0 * x * x + 3.0 * x * x * x) / (om * om * om);
}

static double cs_P(double x)
{
    double om = 1.0 - x;
    return x * (1.0 + x + x * x - x * x * x) / (om * om * om);
}

static double cs_eta_at(double eta0, double z, double T)
{
    double target = cs_F(eta0) - z / T, lo = log(1e-300), hi = log(eta0);
    int i;
    for (i = 0; i < 200; ++i) {
        double mid = 0.5 * (lo + hi);
        if (cs_F(exp(mid)) > target) hi = mid; else lo = mid;
    }
    return exp(0.5 * (lo + hi));
}

static double ie_of(vb_energy_input in, double T, double V, double e_b)
{
    double ie = 0.0;
    assert_int_equal(vb_energy_input_eval(in, T, V, e_b, &ie), VB_OK);
    return ie;
}

static void isothermal_case(vb_energy_input in, const char *name)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    double Tc, a = 1e-3, b = 1e4, lo, hi, eta0, zt = 50.0, R2, Jscale, s0 = 0, s1 = 0;
    int i, st, n = 20000;
    p.e = 1.0;
    p.e_w = 1.0;
    p.input = in;
    R2 = 6.0 * p.R * p.R;
    /* the analytic bed */
    assert_true(ie_of(in, a, p.V, p.e_b) > 0.0 && ie_of(in, b, p.V, p.e_b) < 0.0);
    for (i = 0; i < 200; ++i) {
        double c = 0.5 * (a + b);
        if (ie_of(in, c, p.V, p.e_b) > 0.0) a = c; else b = c;
    }
    Tc = 0.5 * (a + b);
    lo = 1e-12;
    hi = 0.25 * (1.0 - 1e-9);
    for (i = 0; i < 200; ++i) {
        double e0 = 0.5 * (lo + hi);
        if (R2 * Tc * (cs_P(e0) - cs_P(cs_eta_at(e0, zt, Tc))) < p.N) lo = e0; else hi = e0;
    }
    eta0 = 0.5 * (lo + hi);
    for (i = 0; i <= n; ++i) {
        double z = zt * i / n, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0), e = cs_eta_at(eta0, z, Tc);
        s0 += w * e;
        s1 += w * z * e;
    }
    print_message("  %s analytic: T_c %.12f, eta0 %.12f, z_m %.9f\n", name, Tc, eta0, s1 / s0);
    st = solve(&p, &r, &prof);
    if (st != VB_OK)
        fail_msg("e = e_w = 1, %s (N 700, R* 14, V* 1.142, e_b 0.91): vb_solve says %s (%ld shots); the model's answer "
                 "is the isothermal bed T* = %.9f, eta0 = %.9f, z_m* = %.7f",
                 name, vb_status_name(st), r.work.n_shots, Tc, eta0, s1 / s0);
    check_all_finite(&r, name);
    check_work(&p, &r, name);
    VB_ASSERT_CLOSE(r.T0, Tc, 1e-7, 0, "T0* = T_c where I_e* = 0 (10 rtol)");
    VB_ASSERT_CLOSE(r.eta0, eta0, 1e-7, 0, "eta0 of the analytic isothermal bed holding N");
    VB_ASSERT_CLOSE(r.Tm, Tc, 1e-7, 0, "T_m* = T_c");
    VB_ASSERT_CLOSE(r.zm, s1 / s0, 1e-6, 0, "z_m* of the analytic bed (Simpson, n = 20000)");
    VB_ASSERT_CLOSE(r.N, p.N, 1e-8, 0, "N recovered");
    /* J0* vanishes at T_c; the flux residual J_top/J0 is then 0/0: require it finite, and require the top
       flux to be negligible against the base flux the bed would get at half the critical temperature */
    Jscale = vb_base_flux(eta0, Tc, ie_of(in, 0.5 * Tc, p.V, p.e_b));
    assert_true(fabs(r.flux_residual * r.J0) <= 1e-8 * Jscale);
    assert_true(fabs(r.J0) <= 1e-6 * Jscale);
    for (i = 0; i <= 100; ++i) {
        double z = 0.5 * i, eta, T;
        assert_int_equal(vb_profile_eval(&prof, z, &eta, &T), VB_OK);
        VB_ASSERT_CLOSE(T, Tc, 1e-7, 0, "isothermal: T*(z) = T_c");
        VB_ASSERT_CLOSE(eta, cs_eta_at(eta0, z, Tc), 1e-6, 0, "eta(z): Carnahan-Starling barometric law");
    }
}

static void test_isothermal_elastic(void **state)
{
    (void)state;
    isothermal_case(VB_INPUT_WARR_HUNTLEY, "Warr-Huntley");
}

/* the same with Richman's input, whose I_e* vanishes at T_c = (1 + e_b) V*^2/(1 - e_b) */
static void test_isothermal_elastic_richman(void **state)
{
    (void)state;
    isothermal_case(VB_INPUT_RICHMAN, "Richman");
}

/* Kumaran's input never extracts energy: with nothing dissipating there is no steady state (README's
   no_steady_state); e = e_w = e_b = 1 under Warr-Huntley likewise (I_e* > 0 at every T*) */
static void test_no_loss_anywhere(void **state)
{
    vb_params p = vb_paper_params();
    (void)state;
    p.e = p.e_w = 1.0;
    p.input = VB_INPUT_KUMARAN;
    expect_error(&p, VB_ERR_NO_STEADY_STATE, "e = e_w = 1, Kumaran");
    p.input = VB_INPUT_WARR_HUNTLEY;
    p.e_b = 1.0;
    expect_error(&p, VB_ERR_NO_STEADY_STATE, "e = e_w = e_b = 1, Warr-Huntley");
}

/* ------------------------------------------------------------------------------------------------
   Dilute, hot, weak base, wide and narrow, z_top, tolerances
   ------------------------------------------------------------------------------------------------ */
static void test_very_dilute(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    (void)state;
    p.N = 10.0;
    expect_solution(&p, &r, "N = 10");
    p.N = 1.0;
    expect_solution(&p, &r, "N = 1");
}

static void test_very_hot(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r5, r10;
    (void)state;
    p.V = 5.0;
    expect_solution(&p, &r5, "V* = 5");
    p.V = 10.0;
    expect_solution(&p, &r10, "V* = 10");
    assert_true(r10.Tm > r5.Tm && r10.zm > r5.zm);
}

/* Far hotter: the paper's bed in the open cell at V* 128, 1000 and 3000, deep in the Knudsen regime (warned),
   with atmospheres thousands of diameters tall whose root lies within 1e-9 of T0* from a collapse. Each once
   cost 150-390 shots or did not converge. The reference z_m* are validate/independent_shot.py's shots from the
   library's base states at rtol 1e-10 (its own formulation, N held to 1e-10, |J_top/J0| <= 2.3e-9): the
   library's z_m* must lie within its own err_zm of them (plus the reference's 1e-9 relative). The work stays
   within 100 shots (a bound on the count, not a time: 40-50 shots are measured). */
static void test_hotter_open_cells(void **state)
{
    static const double V[] = {128.0, 1000.0, 3000.0}, zm_ref[] = {878.30451008, 3777.5555921, 7976.6851121};
    vb_params p = vb_paper_params();
    vb_result r;
    int k;
    (void)state;
    p.z_top = VB_ZTOP_OPEN;
    for (k = 0; k < 3; ++k) {
        p.V = V[k];
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        VB_ASSERT_CLOSE(r.zm, zm_ref[k], 1e-9, r.err_zm, "z_m* against the independent shot");
        assert_true(r.work.n_shots <= 100);
        assert_true(r.warnings & VB_WARN_KNUDSEN);
    }
}

/* README: too_dense is "no solution with eta0 < 1/4: the cell holds fewer grains than N"; not_fluidized is
   a base whose energy input is not positive where the bed needs it, or a sinusoidal base whose peak
   acceleration does not exceed g (vb_params_from_physical). A weak triangular base (V* = 0.05, 0.2) still
   feeds a cold bed (I_e* > 0 below T_c ~ 0.05 at V* 0.05), which holds ~47 grains at most: 700 grains
   are too_dense, 10 grains solve. */
static void test_weak_base(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_physical ph;
    (void)state;
    p.V = 0.05;
    expect_error(&p, VB_ERR_TOO_DENSE, "V* = 0.05, N = 700");
    p.V = 0.2;
    expect_error(&p, VB_ERR_TOO_DENSE, "V* = 0.2, N = 700");
    p.V = 0.05;
    p.N = 10.0;
    expect_solution(&p, &r, "V* = 0.05, N = 10");
    memset(&ph, 0, sizeof ph);
    ph.d = 5e-3;
    ph.N = 700;
    ph.R = 70e-3;
    ph.freq = 50.0;
    ph.amp = 0.05e-3; /* A0 omega^2 = 4.9 m/s^2 < g */
    ph.e = ph.e_b = 0.91;
    ph.e_w = 0.68;
    p = vb_paper_params();
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_ERR_NOT_FLUIDIZED);
}

static void test_wide_cell(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r, nowall;
    (void)state;
    p.R = 1000.0;
    expect_solution(&p, &r, "R* = 1000");
    /* At N = 700 the bed is so dilute (eta0 ~ 5e-6) that grain-grain loss, ~ eta, is below the wall loss,
       ~ 1/R*. With the default bed's areal density (N = 700 (1000/14)^2) the walls are negligible: e_w = 1
       instead of 0.68 changes z_m* by the wall/grain loss ratio, ~ 4e-4 / 0.4. */
    p.N = 700.0 * (1000.0 / 14.0) * (1000.0 / 14.0);
    expect_solution(&p, &r, "R* = 1000, N = 3.57e6");
    p.e_w = 1.0;
    expect_solution(&p, &nowall, "R* = 1000, N = 3.57e6, e_w = 1");
    VB_ASSERT_CLOSE(r.zm, nowall.zm, 5e-3, 0, "R* = 1000 at the default areal density: walls change z_m* < 0.5 %");
}

static void test_z_top(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r20, r200;
    (void)state;
    p.z_top = 20.0;
    expect_solution(&p, &r20, "z_top = 20");
    p.z_top = 200.0;
    expect_solution(&p, &r200, "z_top = 200");
    /* the default bed is cold (T* ~ 4): the tail above 20 holds little */
    VB_ASSERT_CLOSE(r20.zm, r200.zm, 0.05, 0, "z_top 20 vs 200 within 5 %");
}

static void test_tolerances(void **state)
{
    vb_params p = vb_paper_params();
    vb_result loose, tight;
    (void)state;
    p.rtol = 1e-2;
    expect_solution(&p, &loose, "rtol = 1e-2");
    p.rtol = 1e-13;
    expect_solution(&p, &tight, "rtol = 1e-13 (the smallest valid)");
    VB_ASSERT_CLOSE(loose.zm, tight.zm, 1e-2, 0, "a loose tolerance costs accuracy, never the root");
    VB_ASSERT_CLOSE(loose.Tm, tight.Tm, 1e-2, 0, "a loose tolerance costs accuracy, never the root");
    p.rtol = 1e-14; /* documented: 1e-13 <= rtol < 0.1 */
    expect_error(&p, VB_ERR_INVALID_ARGUMENT, "rtol = 1e-14");
    p.rtol = 0.1;
    expect_error(&p, VB_ERR_INVALID_ARGUMENT, "rtol = 0.1");
}

/* Slow Newton at full tolerance (found by a random search): Jenkins + Richman, ideal gas, a wide nearly elastic
   cell. Newton shrinks |F| only ~4x per step here, so one full-tolerance step that does not halve |F| is no
   stall; the polish must go on (it used to give up at rtol 2.07e-8 and 2.28e-8, and the nested fallback failed
   too). Every rtol in the band must solve, to the same bed: z_m* within 1e-7 relative of the 1.56e-8 one
   (about 5 rtol). */
static void test_slow_newton_band(void **state)
{
    static const double rtols[4] = {1.56e-8, 2.07e-8, 2.28e-8, 2.76e-8};
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    double zm0 = 0.0;
    int i, st;
    (void)state;
    p.N = 26.83878263195621; p.R = 99.345851187585211; p.V = 1.5532446384672458;
    p.e = 0.93794858444191109; p.e_w = 0.99135143323604047; p.e_b = 0.62839670773555067;
    p.flux = VB_FLUX_JENKINS;
    p.input = VB_INPUT_RICHMAN;
    p.eos = VB_EOS_IDEAL;
    p.z_top = 26.34832453050744;
    for (i = 0; i < 4; ++i) {
        p.rtol = rtols[i];
        st = solve(&p, &r, &prof);
        check_solution(&p, &r, st, &prof, "slow Newton band");
        if (i == 0) zm0 = r.zm;
        VB_ASSERT_CLOSE(r.zm, zm0, 1e-7, 0, "the same bed at every rtol");
    }
}

/* ------------------------------------------------------------------------------------------------
   The edges of the domain: beds where 0.3.0 missed a solution, returned the denser one, or took long to
   refuse; capacities against bisection; extreme inputs get documented statuses.
   ------------------------------------------------------------------------------------------------ */
/* The small Fourier cell: R* 10, e 0.9, e_w 0.7, e_b 0.95, V* 1.2 (capacity ~437.3). */
static vb_params fourier_cell(double N)
{
    vb_params p = vb_params_default();
    p.flux = VB_FLUX_FOURIER;
    p.R = 10.0;
    p.e = 0.9;
    p.e_w = 0.7;
    p.e_b = 0.95;
    p.V = 1.2;
    p.N = N;
    return p;
}

/* det d(F, ln N)/d(ln eta0, ln T0*) at a solution by central differences of shots at rtol 1e-12 (h 1e-6),
   independently of the solver's own Jacobian: > 0 on the looser branch. */
static double branch_det(const vb_params *p, const vb_result *r)
{
    vb_params q = *p;
    vb_model m;
    double x[2], Fp[2][2], Fm[2][2];
    int j, k;
    q.rtol = 1e-12;
    assert_int_equal(vb_model_init(&m, &q), VB_OK);
    x[0] = log(r->eta0);
    x[1] = log(r->T0);
    for (j = 0; j < 2; ++j)
        for (k = 0; k < 2; ++k) {
            vb_shot sh;
            double xs[2], h = k ? -1e-6 : 1e-6;
            xs[0] = x[0];
            xs[1] = x[1];
            xs[j] += h;
            assert_int_equal(vb_shoot(&m, exp(xs[0]), exp(xs[1]), &sh, NULL), VB_OK);
            if (sh.outcome != VB_SHOT_REACHED_TOP) fail_msg("branch_det: a shot 1e-6 from the solution collapsed");
            (k ? Fm : Fp)[j][0] = sh.J_end / (2.0 * sh.J0 - sh.J_end);
            (k ? Fm : Fp)[j][1] = log(6.0 * q.R * q.R * sh.y_end[VB_M0] / q.N);
        }
    return (Fp[0][0] - Fm[0][0]) * (Fp[1][1] - Fm[1][1]) - (Fp[1][0] - Fm[1][0]) * (Fp[0][1] - Fm[0][1]);
}

/* Fourier's law on the default bed at N = 840.81: 0.3.0 said no_convergence at z_top = 50, though a solution
   exists below the capacity (693 grains at V* 0.74; here V* 1.142). Now found, on the looser branch. */
static void test_edge_fourier_found(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < 2; ++k) {
        vb_params p = k ? vb_paper_params() : vb_params_default();
        vb_result r;
        p.flux = VB_FLUX_FOURIER;
        p.N = 840.81;
        expect_solution(&p, &r, k ? "Fourier N = 840.81, z_top = 50" : "Fourier N = 840.81, open cell");
        assert_int_equal(r.branch, VB_BRANCH_LOOSE);
        assert_true(branch_det(&p, &r) > 0.0);
    }
}

/* The small Fourier cell at N = 437, just below its capacity: two solutions. 0.3.0 returned the denser one
   (eta0 0.0740366, det < 0) and said nothing of the looser. Now the looser is returned (its determinant is
   positive: checked here independently); a second solution, if the search gets round the fold to it, is the
   denser one. */
static void test_edge_looser_of_two(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < 2; ++k) {
        vb_params p = fourier_cell(437.0);
        vb_result r;
        if (k) p.z_top = VB_ZTOP_PAPER;
        p.second_check = VB_SECOND_ALWAYS;
        expect_solution(&p, &r, k ? "Fourier cell N = 437, z_top = 50" : "Fourier cell N = 437, open");
        assert_int_equal(r.branch, VB_BRANCH_LOOSE);
        if (!(branch_det(&p, &r) > 0.0)) fail_msg("N = 437 (%s): the returned bed is past the fold", k ? "50" : "open");
        if (r.second_solution) {
            if (!(r.second_eta_max > r.eta_max)) fail_msg("the second solution should be the denser one");
            print_message("  Fourier cell N = 437 (%s): eta0 %.7f (eta_max %.4f), second %.7f (%.4f), %ld shots\n",
                          k ? "z_top 50" : "open", r.eta0, r.eta_max, r.second_eta0, r.second_eta_max, r.work.n_shots);
        }
        /* the search may not get round this fold: the curve turns there within 1e-6 (see the refusals below) */
    }
}

/* Just above that cell's capacity (437.43: the curve turns there more sharply than a step of 1e-6 can follow,
   next to its layer's collapse) 0.3.0 ended in work_limit (N 437.4-462) or took up to 1235 shots to say
   too_dense. Now each refusal finds the capacity (N_max, the same for all, to its error) in a few solves'
   worth of shots, and N = 437.4 solves. */
static void test_edge_quick_certified_refusals(void **state)
{
    static const double Ns[] = {437.6, 440.0, 450.0, 462.0, 600.0};
    double cap = 0.0;
    int i;
    (void)state;
    { /* within the capacity's error (437.433 +- 0.13): no verdict, but the capacity named */
        vb_params p = fourier_cell(437.5);
        vb_result r;
        int st = solve(&p, &r, NULL);
        check_error(&p, &r, st, VB_ERR_NO_CONVERGENCE, "Fourier cell within its capacity's error");
        assert_true(r.N_max_kind == VB_CAPACITY_FOLD && fabs(437.5 - r.N_max) <= r.err_N_max);
    }
    for (i = 0; i < 5; ++i) {
        vb_params p = fourier_cell(Ns[i]);
        vb_result r;
        int st = solve(&p, &r, NULL);
        check_error(&p, &r, st, VB_ERR_TOO_DENSE, "Fourier cell above its capacity");
        if (!(r.N_max > 400.0 && r.N_max < Ns[i])) fail_msg("N = %g: N_max %g", Ns[i], r.N_max);
        if (!(r.fold_eta0 > 0.0 && r.fold_eta0 < 0.25 && r.fold_T0 > 0.0)) fail_msg("N = %g: no fold state", Ns[i]);
        if (i == 0) cap = r.N_max;
        VB_ASSERT_CLOSE(r.N_max, cap, 0, r.err_N_max + 1e-6 * cap, "one capacity, whatever N above it");
        if (!(r.work.n_shots <= 500)) fail_msg("N = %g: %ld shots for a refusal", Ns[i], r.work.n_shots); /* ~15 solves' shots,
                                                             mostly at 1e-5: a few solves' time */
        print_message("  Fourier cell N = %g: too_dense, N_max %.6f +- %.1e, %ld shots\n", Ns[i], r.N_max, r.err_N_max, r.work.n_shots);
    }
    {
        vb_params p = fourier_cell(437.4);
        vb_result r;
        expect_solution(&p, &r, "Fourier cell 7e-5 below its capacity");
        assert_true(r.N < cap);
    }
}

/* The default bed's capacity: too_dense carries N_max, which bisection on N (solve / too_dense) brackets. */
static void test_edge_capacity_against_bisection(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    double lo = 1500.0, hi = 1600.0, cap;
    int i, st;
    (void)state;
    p.N = hi;
    st = solve(&p, &r, NULL);
    check_error(&p, &r, st, VB_ERR_TOO_DENSE, "N = 1600");
    cap = r.N_max;
    for (i = 0; i < 20; ++i) {
        p.N = 0.5 * (lo + hi);
        st = solve(&p, &r, NULL);
        if (st == VB_OK) lo = p.N;
        else if (st == VB_ERR_TOO_DENSE) hi = p.N;
        else if (st == VB_ERR_NO_CONVERGENCE) {
            /* within the fold's error neither verdict is certain (the crossing can be too close to the top of
               the curve to resolve, and a refusal needs N beyond the capacity's error): no answer, the capacity
               named; that happens only there */
            if (!(r.N_max_kind == VB_CAPACITY_FOLD && fabs(p.N - r.N_max) <= r.err_N_max &&
                  fabs(p.N - cap) <= r.err_N_max + 1e-6 * cap))
                fail_msg("N = %.10g: no_convergence with N_max %.10g +- %.2g, the capacity %.10g", p.N, r.N_max,
                         r.err_N_max, cap);
            print_message("  N = %.10g: no_convergence within the capacity's error (N_max %.10g)\n", p.N, r.N_max);
            lo = hi = p.N;
            break;
        } else
            fail_msg("N = %.10g: status %s, expected ok or too_dense", p.N, vb_status_name(st));
    }
    print_message("  capacity: N_max %.7f, bisection [%.7f, %.7f]\n", cap, lo, hi);
    /* within 1e-6 of the fold a target's crossing is too close to the top of the curve to refine: there the
       verdict may say too_dense just below N_max (measured: 1e-7 below) */
    if (!(cap >= lo * (1.0 - 1e-6) && cap <= hi * (1.0 + 1e-6))) fail_msg("N_max %.9g outside [%.9g, %.9g]", cap, lo, hi);
}

/* Extreme but valid inputs end in a documented status (an answer or a verdict), never an internal one, and
   the range check and the solver agree: what vb_params_problem passes is solved or refused for a reason. */
static void test_edge_extreme_inputs(void **state)
{
    static const double V[] = {1e-100, 1e-170, 1e-3, 0.05, 300.0, 1e4};
    static const double N[] = {1e-10, 1e-6, 1e6};
    static const double R[] = {0.6, 1e5, 1e9};
    int i;
    (void)state;
    for (i = 0; i < 12; ++i) {
        vb_params p = vb_params_default();
        vb_result r;
        int st;
        if (i < 6) p.V = V[i];
        else if (i < 9) p.N = N[i - 6];
        else p.R = R[i - 9];
        assert_null(vb_params_problem(&p));
        st = solve(&p, &r, NULL);
        if (!(st == VB_OK || st == VB_ERR_TOO_DENSE || st == VB_ERR_NOT_FLUIDIZED || st == VB_ERR_NO_CONVERGENCE ||
              st == VB_ERR_WORK_LIMIT))
            fail_msg("V* %g N %g R* %g: status %s", p.V, p.N, p.R, vb_status_name(st));
        if (st == VB_OK) check_solution(&p, &r, st, NULL, "an extreme bed");
        else check_error(&p, &r, st, st, "an extreme bed");
        print_message("  V* %g N %g R* %g: %s, %ld shots\n", p.V, p.N, p.R, vb_status_name(st), r.work.n_shots);
    }
    {
        vb_params p = vb_params_default();
        const char *why;
        p.V = 1e154; /* beyond the range: named, with a range the input does not meet */
        why = vb_params_problem(&p);
        assert_non_null(why);
        assert_non_null(strstr(why, "V*"));
        assert_non_null(strstr(why, "1e4"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dense_capacity_bisection),
        cmocka_unit_test(test_edge_fourier_found),
        cmocka_unit_test(test_edge_looser_of_two),
        cmocka_unit_test(test_edge_quick_certified_refusals),
        cmocka_unit_test(test_edge_capacity_against_bisection),
        cmocka_unit_test(test_edge_extreme_inputs),
        cmocka_unit_test(test_dense_capacity_is_the_models),
        cmocka_unit_test(test_dense_two_solutions_near_peak),
        cmocka_unit_test(test_dense_second_solution_past_the_fold),
        cmocka_unit_test(test_dense_single_solution),
        cmocka_unit_test(test_dense_second_solution_hard),
        cmocka_unit_test(test_dense_no_false_second),
        cmocka_unit_test(test_slow_newton_band),
        cmocka_unit_test(test_narrow_cell),
        cmocka_unit_test(test_hotter_open_cells),
        cmocka_unit_test(test_nearly_elastic),
        cmocka_unit_test(test_isothermal_elastic),
        cmocka_unit_test(test_isothermal_elastic_richman),
        cmocka_unit_test(test_no_loss_anywhere),
        cmocka_unit_test(test_very_dilute),
        cmocka_unit_test(test_very_hot),
        cmocka_unit_test(test_weak_base),
        cmocka_unit_test(test_wide_cell),
        cmocka_unit_test(test_z_top),
        cmocka_unit_test(test_tolerances),
    };
    return cmocka_run_group_tests_name("hard cases", tests, NULL, NULL);
}
