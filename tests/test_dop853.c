#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#include <string.h>

/* Unit tests of vb_dop853 (DOP853), its degree-7 dense output and its terminal events: the tests both
   integrators share (tests/vb_ode_test.h) run with DOP853's expectations, then DOP853's own; the quartic a
   profile node could hold instead (the one through the ends and the midpoint) is measured beside it.
   Expected values come from exact solutions; measured values are printed ("measured: ...") and the
   tolerances state where they come from. */

#include "vb_ode_test.h"

#define DOP853 (&ode_methods[ODE_DOP853])

/* y' = (q + 1) t^q, y = t^(q+1); its user data, a collector followed by q */
typedef struct power_collector {
    collector coll; /* first, so that collect_step reads it through the same pointer */
    int q;
} power_collector;
static power_collector g_power;

static int rhs_power(void *u, double t, const double *y, double *d)
{
    int q = ((const power_collector *)u)->q;
    (void)y;
    d[0] = (q + 1) * pow(t, q);
    return 0;
}

/* The quartic through the step's ends (value and slope) and its midpoint: what a degree-4 profile node
   could hold of a DOP853 step (the tail c4 + s (c5 + s'(c6 + s c7)) frozen at s = 1/2). */
static vb_dense_step quartic_of(const vb_dense_step *st)
{
    vb_dense_step q = *st;
    int i;
    for (i = 0; i < VB_ODE_MAX_DIM; ++i) {
        q.c[4][i] = st->c[4][i] + 0.5 * st->c[5][i] + 0.25 * st->c[6][i] + 0.125 * st->c[7][i];
        q.c[5][i] = q.c[6][i] = q.c[7][i] = 0.0;
    }
    q.degree = 4;
    return q;
}

/* ------------------------------------------------------------------------------------------------
   The tableau as transcribed: quadrature conditions of the three weight vectors, row sums = nodes
   ------------------------------------------------------------------------------------------------ */
static void test_coefficients(void **state)
{
    int s, j, q;
    (void)state;
    for (s = 1; s < 16; ++s) {
        double r = 0.0, r2 = 0.0;
        if (s == 12) continue; /* row 12 holds b (weights, not a stage) */
        for (j = 0; j < s && j < 15; ++j) {
            r += vb__d8_a[s][j];
            r2 += vb__d8_a[s][j] * vb__d8_c[j];
        }
        VB_ASSERT_CLOSE(r, vb__d8_c[s], 0.0, 1e-14, "row sum of a = node c (largest rows: ~6e-15)");
        if (s >= 2) VB_ASSERT_CLOSE(r2, 0.5 * vb__d8_c[s] * vb__d8_c[s], 0.0, 1e-14, "stage order 2 from stage 3 on");
    }
    for (q = 0; q <= 8; ++q) {
        double sb = 0.0, s5 = 0.0, s3;
        for (j = 0; j < 12; ++j) {
            sb += vb__d8_a[12][j] * pow(vb__d8_c[j], q);
            s5 += (vb__d8_a[12][j] - vb__d8_e5[j]) * pow(vb__d8_c[j], q);
        }
        s3 = vb__d8_b3[0] * (q == 0) + vb__d8_b3[1] * pow(vb__d8_c[8], q) + vb__d8_b3[2];
        /* b: exact through t^7 (order 8), not t^8; the 5th-order weights through t^4; the 3rd through t^2 */
        if (q <= 7) VB_ASSERT_CLOSE(sb, 1.0 / (q + 1), 0.0, 1e-15, "b integrates t^q exactly, q <= 7");
        else assert_true(fabs(sb - 1.0 / (q + 1)) > 1e-6);
        if (q <= 4) VB_ASSERT_CLOSE(s5, 1.0 / (q + 1), 0.0, 1e-15, "embedded 5th order: t^q, q <= 4");
        else assert_true(fabs(s5 - 1.0 / (q + 1)) > 1e-5);
        if (q <= 2) VB_ASSERT_CLOSE(s3, 1.0 / (q + 1), 0.0, 1e-15, "embedded 3rd order: t^q, q <= 2");
        else assert_true(fabs(s3 - 1.0 / (q + 1)) > 1e-3);
    }
}

/* ------------------------------------------------------------------------------------------------
   (a) Order of convergence, fixed steps: shared (test_order_fixed_step in tests/vb_ode_test.h)
   (b) Tolerance proportionality over rtol = atol = 1e-4 .. 1e-12: the largest error at step ends
   ------------------------------------------------------------------------------------------------ */
/* Tracks, over an adaptive run, the largest error at step ends, of the 7th-order output at 19 interior
   points per step, and of the quartic fit of each step (quartic_of) there. */
typedef struct tracker {
    void (*exact)(double t, double *y);
    double end_err, dense_err, quartic_err;
} tracker;

static int track_step(void *user, const vb_dense_step *step, int dim)
{
    tracker *tr = (tracker *)user;
    const vb_dense_step *s8 = step;
    vb_dense_step q = quartic_of(step);
    double ex[VB_ODE_MAX_DIM], y[VB_ODE_MAX_DIM];
    int i, j;
    tr->exact(s8->t + s8->h, ex);
    for (i = 0; i < dim; ++i) y[i] = s8->c[0][i] + s8->c[1][i];
    tr->end_err = vb__max(tr->end_err, max_abs_err(dim, y, ex));
    for (j = 1; j < 20; ++j) {
        double t = s8->t + s8->h * j / 20.0;
        tr->exact(t, ex);
        for (i = 0; i < dim; ++i) {
            tr->dense_err = vb__max(tr->dense_err, fabs(vb_dense_eval(s8, i, t) - ex[i]));
            tr->quartic_err = vb__max(tr->quartic_err, fabs(vb_dense_eval(&q, i, t) - ex[i]));
        }
    }
    return 0;
}

static const struct {
    const char *name;
    vb_ode_rhs_fn rhs;
    void (*exact)(double, double *);
    int dim;
    double t1, max_ratio, slope;
} g_adaptive[3] = {{"y' = -y on [0, 5]", rhs_decay, exact_decay, 1, 5.0, 1.0, 0.91},
                   {"y' = y cos t on [0, 10]", rhs_ycos, exact_ycos, 1, 10.0, 50.0, 0.80},
                   {"oscillator on [0, 20]", rhs_osc, exact_osc, 2, 20.0, 5.0, 1.0}};

static void run_adaptive(int k, double tol, tracker *tr, vb_ode_report *rep)
{
    vb_ode_problem p = make_problem(g_adaptive[k].dim, g_adaptive[k].rhs, tr);
    vb_ode_options o = make_options(tol, tol);
    double y[2];
    memset(tr, 0, sizeof *tr);
    tr->exact = g_adaptive[k].exact;
    p.on_step = track_step;
    tr->exact(0.0, y);
    assert_int_equal(vb_dop853(&p, 0.0, g_adaptive[k].t1, y, &o, rep), VB_OK);
    VB_ASSERT_CLOSE(rep->t, g_adaptive[k].t1, 0.0, 0.0, "ends at t1");
}

static void test_tolerance_proportionality(void **state)
{
    int k, i;
    (void)state;
    for (k = 0; k < 3; ++k) {
        double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, slope, worst = 0.0;
        long prev_steps = 0;
        for (i = 0; i <= 8; ++i) {
            double tol = pow(10.0, -4.0 - i), lx, ly;
            tracker tr;
            vb_ode_report rep;
            run_adaptive(k, tol, &tr, &rep);
            if (tr.end_err / tol > worst) worst = tr.end_err / tol;
            /* measured worst err/tol: 0.05 (decay), 21 (y cos t), 3.2 (oscillator) */
            VB_ASSERT_CLOSE(tr.end_err, 0.0, 0.0, g_adaptive[k].max_ratio * tol, "global error within a few x tol");
            assert_true(rep.n_steps >= prev_steps); /* more steps for a tighter tolerance */
            prev_steps = rep.n_steps;
            lx = log10(tol);
            ly = log10(vb__max(tr.end_err, 1e-300));
            sx += lx;
            sy += ly;
            sxx += lx * lx;
            sxy += lx * ly;
        }
        slope = (9.0 * sxy - sx * sy) / (9.0 * sxx - sx * sx);
        printf("measured: %-24s log-log slope of max error vs tol %.3f, worst err/tol %.3f\n", g_adaptive[k].name,
               slope, worst);
        /* proportional: measured slopes 0.91, 0.80, 1.00. The scalar y cos t is the rough one: Hairer's
           estimate (5th-order difference damped by the 3rd-order one) can pass a step whose true local error
           is a few tol (measured 4.6 tol at t = 4.53, rtol 1e-11), which the growth of exp(sin t) then
           amplifies 7x; with one component nothing averages that out */
        VB_ASSERT_CLOSE(slope, g_adaptive[k].slope, 0.0, 0.1, "error proportional to the tolerance: slope +- 0.1");
    }
}

/* ------------------------------------------------------------------------------------------------
   (c) Dense output; its order is shared (test_dense_output_order in tests/vb_ode_test.h)
   ------------------------------------------------------------------------------------------------ */
/* The quartic fit of each fixed step (quartic_of) is 4th order (local O(h^5)): ratio ~2^5, far above the
   degree-7 output's (test_dense_output_order). */
static void test_dense_output_quartic(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < DOP853->n_cases; ++k) {
        const ode_case *c = &DOP853->cases[k];
        const double h = DOP853->h;
        double e4 = dense_error(DOP853, c, h / 4, NULL);
        double q2 = dense_error(DOP853, c, h / 2, quartic_of), q4 = dense_error(DOP853, c, h / 4, quartic_of);
        printf("measured: %-20s quartic (h = 1/2, 1/4) %.2e %.2e (log2 %.2f)\n", c->name, q2, q4, log2(q2 / q4));
        VB_ASSERT_CLOSE(log2(q2 / q4), 5.0, 0.0, 0.8, "quartic: log2 ratio in [4.2, 5.8] (h/2 -> h/4)");
        assert_true(q4 > 10.0 * e4);
    }
}

/* Adaptive runs: the 7th-order output between the step ends is about as accurate as the ends themselves
   (and the tolerance), where the quartic falls far behind at tight tolerances. */
static void test_dense_output_adaptive(void **state)
{
    int k, i;
    (void)state;
    for (k = 0; k < 3; ++k)
        for (i = 0; i <= 4; ++i) {
            double tol = pow(10.0, -4.0 - 2 * i), ref;
            tracker tr;
            vb_ode_report rep;
            run_adaptive(k, tol, &tr, &rep);
            ref = vb__max(tr.end_err, tol);
            printf("measured: %-24s rtol %.0e: end err %.2e, interior 7th-order %.2e (%.1f x max(end, tol)), "
                   "quartic %.2e (%.0f x)\n",
                   g_adaptive[k].name, tol, tr.end_err, tr.dense_err, tr.dense_err / ref, tr.quartic_err,
                   tr.quartic_err / ref);
            /* measured worst 16x (y cos t at 1e-10, where the end errors happen to cancel) */
            VB_ASSERT_CLOSE(tr.dense_err, 0.0, 0.0, 30.0 * ref, "interior dense error <= 30 x max(end error, tol)");
        }
}

/* The 7th-order output integrates polynomial quadratures exactly up to t^7 (y' = 8 t^7 would need the
   8th-order weights); the quartic reproduces the 7th-order output at s = 0, 1/2 and 1. One step of h = 1. */
static void test_dense_output_exactness(void **state)
{
    int q;
    (void)state;
    for (q = 0; q <= 7; ++q) {
        vb_ode_problem p = make_problem(1, rhs_power, &g_power);
        vb_ode_options o = fixed_options(1.0); /* one step: the embedded estimates are not exact for q > 4 */
        vb_ode_report rep;
        double y[1] = {0.0}, emax = 0.0, qmid;
        const vb_dense_step *st = &g_power.coll.steps[0];
        vb_dense_step qd;
        int j;
        g_power.coll.n = 0;
        g_power.coll.degree = 7;
        g_power.q = q;
        p.on_step = collect_step;
        assert_int_equal(vb_dop853(&p, 0.0, 1.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.n_steps, 1);
        for (j = 0; j <= 20; ++j) {
            double t = j / 20.0, e = fabs(vb_dense_eval(st, 0, t) - pow(t, q + 1));
            if (e > emax) emax = e;
        }
        if (q <= 6)
            VB_ASSERT_CLOSE(emax, 0.0, 0.0, 1e-14, "7th-order output exact for y = t^(q+1), q <= 6");
        else
            assert_true(emax > 1e-6); /* t^8: not exact (measured 2.2e-5) */
        qd = quartic_of(st);
        VB_ASSERT_CLOSE(vb_dense_eval(&qd, 0, 0.0), vb_dense_eval(st, 0, 0.0), 0.0, 0.0, "quartic at s = 0");
        VB_ASSERT_CLOSE(vb_dense_eval(&qd, 0, 1.0), vb_dense_eval(st, 0, 1.0), 0.0, 4e-16, "quartic at s = 1");
        qmid = vb_dense_eval(&qd, 0, 0.5);
        VB_ASSERT_CLOSE(qmid, vb_dense_eval(st, 0, 0.5), 0.0, 4e-16, "quartic meets the degree-7 output at s = 1/2");
        if (q <= 3) VB_ASSERT_CLOSE(vb_dense_eval(&qd, 0, 0.3), pow(0.3, q + 1), 0.0, 1e-15, "quartic exact for a quartic");
    }
}

/* ------------------------------------------------------------------------------------------------
   (d) Events, beyond the shared ones in tests/vb_ode_test.h
   ------------------------------------------------------------------------------------------------ */
/* A smooth solution, y = exp(sin t), crossing y = 2.5 downwards at t = pi - asin(ln 2.5): the location
   carries the dense-output error over |y'| = 1.0 there, plus Brent's tolerance. */
static void test_event_smooth(void **state)
{
    static const double tols[3] = {1e-6, 1e-9, 1e-12};
    const double t_ex = PI - asin(log(2.5));
    levels L;
    int i;
    (void)state;
    L.level[0] = 2.5;
    L.level[1] = L.level[2] = L.level[3] = 100.0;
    for (i = 0; i < 3; ++i) {
        vb_ode_problem p = make_problem(1, rhs_ycos, &L);
        vb_ode_options o = make_options(tols[i], tols[i]);
        vb_ode_report rep;
        double y[1] = {1.0};
        p.n_events = 1;
        p.events = ev_levels;
        p.event_dir[0] = -1;
        assert_int_equal(vb_dop853(&p, 0.0, 10.0, y, &o, &rep), VB_OK);
        assert_int_equal(rep.event, 0);
        printf("measured: event at rtol %.0e: |t - t_exact| = %.2e (%.2f rtol), step h = %.3f, |y - 2.5| = %.1e\n",
               tols[i], fabs(rep.t - t_ex), fabs(rep.t - t_ex) / tols[i], rep.h, fabs(y[0] - 2.5));
        /* measured 0.1 .. 3 rtol; allowed 20 rtol (dense error ~ 1-20 tol on this problem, see above) */
        VB_ASSERT_CLOSE(rep.t, t_ex, 0.0, 20.0 * tols[i], "falling crossing of y = 2.5, to the dense-output error");
        VB_ASSERT_CLOSE(y[0], 2.5, 0.0, brent_tol(tols[i], rep.h, 2.0) * 1.1 + 1e-15,
                        "g = y - 2.5 is zeroed on the dense output to Brent's tolerance x |g'|");
    }
}

/* ------------------------------------------------------------------------------------------------
   (e) Failures, beyond the shared ones in tests/vb_ode_test.h (NaN safety, invalid arguments, step
   limits, callback status, counters)
   ------------------------------------------------------------------------------------------------ */
/* A one-off non-finite value on the n-th RHS call (counted from 1), y' = -y otherwise. With h0 = 1/8 and
   events on, the calls run: 1 at t0, then per step 11 stages, f at the end (13th call in all for the first
   step) and 3 dense-output stages (14th..16th). */
typedef struct glitch {
    long calls, fail_at, on_step_calls;
} glitch;

static int rhs_glitch(void *u, double t, const double *y, double *d)
{
    glitch *g = (glitch *)u;
    (void)t;
    d[0] = ++g->calls == g->fail_at ? NAN : -y[0];
    return 0;
}

static int glitch_step(void *user, const vb_dense_step *step, int dim)
{
    (void)step;
    (void)dim;
    ++((glitch *)user)->on_step_calls;
    return 0;
}

static void test_nan_in_end_and_dense_stages(void **state)
{
    static const long fail_at[4] = {5, 13, 14, 16}; /* a stage, f(t + h, y1), first and last dense stage */
    int k;
    (void)state;
    for (k = 0; k < 4; ++k) {
        glitch g;
        vb_ode_problem p = make_problem(1, rhs_glitch, &g);
        vb_ode_options o = make_options(1e-10, 1e-10);
        vb_ode_report rep;
        double y[1] = {1.0};
        g.calls = g.on_step_calls = 0;
        g.fail_at = fail_at[k];
        o.h0 = 0.125;
        p.n_events = 1;
        p.events = ev_never;
        p.on_step = glitch_step;
        assert_int_equal(vb_dop853(&p, 0.0, 2.0, y, &o, &rep), VB_OK);
        /* the step that met the NaN is redone 5x smaller; nothing of it reaches on_step */
        VB_ASSERT_CLOSE((double)rep.n_rejected, 1.0, 0.0, 0.0, "exactly the glitched attempt is rejected");
        VB_ASSERT_CLOSE((double)g.on_step_calls, (double)rep.n_steps, 0.0, 0.0, "on_step only for accepted steps");
        VB_ASSERT_CLOSE(y[0], exp(-2.0), 0.0, 1e-10, "the run recovers: y(2) to the tolerance");
    }
}

/* ------------------------------------------------------------------------------------------------
   (f) DOP853 in the shots and the solver
   ------------------------------------------------------------------------------------------------ */
static vb_profile_node g_nodes[2][VB_MAX_STEPS];

/* Auto runs DOPRI5 for shots above 3e-7: at rtol 1e-6 a solve is the DOPRI5-only solve bit for bit, profile
   included, and its nodes are quartics (c5..c7 = 0); at 1e-8 the final shot's nodes are DOP853's. */
static void test_dopri5_shots_unchanged(void **state)
{
    vb_params p = vb_params_default();
    vb_result ra, r5;
    vb_profile pa, p5;
    double ea, Ta, e5, T5;
    int j, high = 0;
    (void)state;
    vb_profile_init(&pa, g_nodes[0], VB_MAX_STEPS);
    vb_profile_init(&p5, g_nodes[1], VB_MAX_STEPS);
    p.rtol = 1e-6;
    assert_int_equal(vb_solve(&p, &ra, &pa), VB_OK);
    p.integrator = VB_INTEGRATOR_DOPRI5;
    assert_int_equal(vb_solve(&p, &r5, &p5), VB_OK);
    assert_true(ra.zm == r5.zm && ra.Tm == r5.Tm && ra.work.n_rhs == r5.work.n_rhs);
    assert_int_equal(vb_profile_eval(&pa, 3.0, &ea, &Ta), VB_OK);
    assert_int_equal(vb_profile_eval(&p5, 3.0, &e5, &T5), VB_OK);
    assert_true(ea == e5 && Ta == T5);
    for (j = 0; j < pa.count; ++j)
        if (pa.nodes[j].c[5][0] != 0.0 || pa.nodes[j].c[6][0] != 0.0 || pa.nodes[j].c[7][0] != 0.0) ++high;
    assert_int_equal(high, 0);
    p.integrator = VB_INTEGRATOR_AUTO;
    p.rtol = 1e-8;
    assert_int_equal(vb_solve(&p, &ra, &pa), VB_OK);
    for (j = 0; j < pa.count; ++j)
        if (pa.nodes[j].c[5][0] != 0.0 || pa.nodes[j].c[6][0] != 0.0 || pa.nodes[j].c[7][0] != 0.0) ++high;
    assert_true(high > pa.count / 2);
}

/* Which integrator a shot ran shows in its RHS count: DOPRI5 6 per attempt, DOP853 (with the shot's events)
   12 per accepted step, 3 more per step with the full dense output (n_dense: where the shot's events or its
   watch need it) and 11 per rejected one, each after 2 at the start (f at z = 0, the first-step probe). */
static void test_shot_switch(void **state)
{
    vb_params p = vb_params_default();
    vb_model m;
    vb_shot sh;
    (void)state;
    p.rtol = 1e-8;
    assert_int_equal(vb_model_init(&m, &p), VB_OK);
    assert_int_equal(vb_shoot(&m, 0.09, 4.4, &sh, NULL), VB_OK);
    VB_ASSERT_CLOSE((double)sh.n_rhs, 2.0 + 12.0 * sh.n_steps + 3.0 * sh.n_dense + 11.0 * sh.n_rejected, 0.0, 0.0,
                    "DOP853 at 1e-8");
    assert_true(sh.n_dense > 0 && sh.n_dense < sh.n_steps); /* the events need it on few steps */
    m.p.rtol = 1e-6;
    assert_int_equal(vb_shoot(&m, 0.09, 4.4, &sh, NULL), VB_OK);
    VB_ASSERT_CLOSE((double)sh.n_rhs, 2.0 + 6.0 * (sh.n_steps + sh.n_rejected), 0.0, 0.0, "DOPRI5 at 1e-6");
    m.p.integrator = VB_INTEGRATOR_DOP853; /* forced either way */
    assert_int_equal(vb_shoot(&m, 0.09, 4.4, &sh, NULL), VB_OK);
    VB_ASSERT_CLOSE((double)sh.n_rhs, 2.0 + 12.0 * sh.n_steps + 3.0 * sh.n_dense + 11.0 * sh.n_rejected, 0.0, 0.0,
                    "DOP853 forced");
    m.p.integrator = VB_INTEGRATOR_DOPRI5;
    m.p.rtol = 1e-8;
    assert_int_equal(vb_shoot(&m, 0.09, 4.4, &sh, NULL), VB_OK);
    VB_ASSERT_CLOSE((double)sh.n_rhs, 2.0 + 6.0 * (sh.n_steps + sh.n_rejected), 0.0, 0.0, "DOPRI5 forced");
    p.integrator = (vb_integrator)3;
    assert_int_equal(vb_model_init(&m, &p), VB_ERR_INVALID_ARGUMENT);
}

static int same_shot(const vb_shot *a, const vb_shot *b)
{
    return a->status == b->status && a->outcome == b->outcome && a->n_rhs == b->n_rhs &&
           a->n_steps == b->n_steps && a->J_end == b->J_end && a->z_end == b->z_end &&
           memcmp(a->y_end, b->y_end, sizeof a->y_end) == 0;
}

/* vb_shoot_at, the test hook: with (auto, 0) it is vb_shoot bit for bit, whatever m->p.integrator; with an
   integrator and 0 that integrator at vb_shoot's tolerance (a quarter of rtol for DOP853); an explicit
   tolerance is that integrator's at it; a bad integrator or tolerance is refused. */
static void test_shoot_at(void **state)
{
    static const vb_integrator each[] = {VB_INTEGRATOR_AUTO, VB_INTEGRATOR_DOPRI5, VB_INTEGRATOR_DOP853};
    static const double rtols[] = {1e-6, 1e-8};
    vb_params p = vb_params_default();
    vb_model m;
    vb_shot a, b;
    int i, k;
    (void)state;
    assert_int_equal(vb_model_init(&m, &p), VB_OK);
    for (k = 0; k < 2; ++k)
        for (i = 0; i < 3; ++i) {
            m.p.rtol = rtols[k];
            m.p.integrator = each[i];
            assert_int_equal(vb_shoot(&m, 0.09, 4.4, &a, NULL), VB_OK);
            assert_int_equal(vb_shoot_at(&m, VB_INTEGRATOR_AUTO, 0.0, 0.09, 4.4, &b, NULL), VB_OK);
            assert_true(same_shot(&a, &b));
            if (each[i] == VB_INTEGRATOR_AUTO) continue;
            m.p.integrator = VB_INTEGRATOR_AUTO;
            assert_int_equal(vb_shoot_at(&m, each[i], 0.0, 0.09, 4.4, &b, NULL), VB_OK);
            assert_true(same_shot(&a, &b));
        }
    m.p.rtol = 1e-8;
    m.p.integrator = VB_INTEGRATOR_DOP853;
    assert_int_equal(vb_shoot(&m, 0.09, 4.4, &a, NULL), VB_OK);
    m.p.integrator = VB_INTEGRATOR_AUTO;
    assert_int_equal(vb_shoot_at(&m, VB_INTEGRATOR_DOP853, 0.25e-8, 0.09, 4.4, &b, NULL), VB_OK);
    assert_true(same_shot(&a, &b));
    assert_int_equal(vb_shoot_at(&m, VB_INTEGRATOR_DOP853, 1e-8, 0.09, 4.4, &b, NULL), VB_OK);
    assert_true(b.n_rhs < a.n_rhs); /* a looser tolerance: fewer steps */
    VB_ASSERT_CLOSE((double)b.n_rhs, 2.0 + 12.0 * b.n_steps + 3.0 * b.n_dense + 11.0 * b.n_rejected, 0.0, 0.0,
                    "DOP853 at rtol");
    assert_int_equal(vb_shoot_at(&m, VB_INTEGRATOR_DOPRI5, 1e-8, 0.09, 4.4, &b, NULL), VB_OK);
    VB_ASSERT_CLOSE((double)b.n_rhs, 2.0 + 6.0 * (b.n_steps + b.n_rejected), 0.0, 0.0, "DOPRI5 at 1e-8");
    assert_int_equal(vb_shoot_at(&m, (vb_integrator)3, 0.0, 0.09, 4.4, &b, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(b.status, VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_shoot_at(&m, VB_INTEGRATOR_DOP853, -1e-8, 0.09, 4.4, &b, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_shoot_at(&m, VB_INTEGRATOR_DOP853, NAN, 0.09, 4.4, &b, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_shoot_at(NULL, VB_INTEGRATOR_AUTO, 0.0, 0.09, 4.4, &b, NULL), VB_ERR_INVALID_ARGUMENT);
}

typedef struct solver_bed {
    const char *name;
    double N, R, V;
    vb_flux_law flux;
    double z_top;
    int lid;
} solver_bed;
static const solver_bed g_beds[] = {
    {"Table 1 V* 0.740", 700, 14, 0.740, VB_FLUX_BREY, VB_ZTOP_OPEN, 0},
    {"Table 1 V* 1.142", 700, 14, 1.142, VB_FLUX_BREY, VB_ZTOP_OPEN, 0},
    {"Table 1 V* 1.544", 700, 14, 1.544, VB_FLUX_BREY, VB_ZTOP_OPEN, 0},
    {"dense N 1400", 1400, 14, 1.142, VB_FLUX_BREY, VB_ZTOP_OPEN, 0},
    {"R* 70 N 2000 V* 3.4", 2000, 70, 3.4, VB_FLUX_BREY, VB_ZTOP_OPEN, 0},
    {"Jenkins", 700, 14, 1.142, VB_FLUX_JENKINS, VB_ZTOP_OPEN, 0},
    {"Fourier", 700, 14, 1.142, VB_FLUX_FOURIER, VB_ZTOP_OPEN, 0},
    {"lid at 50", 700, 14, 1.142, VB_FLUX_BREY, 50.0, 1},
};

static vb_params bed_params(const solver_bed *b, double rtol)
{
    vb_params p = vb_params_default();
    p.N = b->N;
    p.R = b->R;
    p.V = b->V;
    p.flux = b->flux;
    p.z_top = b->z_top;
    p.lid = b->lid;
    p.rtol = rtol;
    return p;
}

/* vb_solve with DOP853 (as shipped) and without (DOPRI5 only): both within their error estimates of a solve
   at 1e-12, within their estimates of each other, and DOP853 the cheaper at 1e-8 and 1e-10. */
static void test_solve_with_and_without(void **state)
{
    static const double tols[2] = {1e-8, 1e-10};
    int b, k;
    (void)state;
    for (b = 0; b < (int)(sizeof g_beds / sizeof g_beds[0]); ++b) {
        vb_params p = bed_params(&g_beds[b], 1e-12);
        vb_result ref, r8, r5;
        assert_int_equal(vb_solve(&p, &ref, NULL), VB_OK);
        for (k = 0; k < 2; ++k) {
            p.rtol = tols[k];
            p.integrator = VB_INTEGRATOR_AUTO;
            assert_int_equal(vb_solve(&p, &r8, NULL), VB_OK);
            p.integrator = VB_INTEGRATOR_DOPRI5;
            assert_int_equal(vb_solve(&p, &r5, NULL), VB_OK);
            p.integrator = VB_INTEGRATOR_AUTO;
            printf("measured: %-20s rtol %.0e: RHS %ld -> %ld (%.2f); z_m* err %.1e (est %.1e), T_m* err %.1e "
                   "(est %.1e); DOPRI5 only: %.1e, %.1e\n",
                   g_beds[b].name, tols[k], r5.work.n_rhs, r8.work.n_rhs, (double)r8.work.n_rhs / r5.work.n_rhs,
                   fabs(r8.zm - ref.zm), r8.err_zm, fabs(r8.Tm - ref.Tm), r8.err_Tm, fabs(r5.zm - ref.zm),
                   fabs(r5.Tm - ref.Tm));
            VB_ASSERT_CLOSE(r8.zm, ref.zm, 0.0, r8.err_zm, "DOP853: z_m* within err_zm of the 1e-12 solve");
            VB_ASSERT_CLOSE(r8.Tm, ref.Tm, 0.0, r8.err_Tm, "DOP853: T_m* within err_Tm of the 1e-12 solve");
            VB_ASSERT_CLOSE(r5.zm, ref.zm, 0.0, r5.err_zm, "DOPRI5: z_m* within err_zm of the 1e-12 solve");
            VB_ASSERT_CLOSE(r5.Tm, ref.Tm, 0.0, r5.err_Tm, "DOPRI5: T_m* within err_Tm of the 1e-12 solve");
            VB_ASSERT_CLOSE(r8.zm, r5.zm, 0.0, r8.err_zm + r5.err_zm, "the two agree within their estimates");
            VB_ASSERT_CLOSE(r8.Tm, r5.Tm, 0.0, r8.err_Tm + r5.err_Tm, "the two agree within their estimates");
            assert_true(r8.work.n_rhs < r5.work.n_rhs); /* measured 0.82-0.96 at 1e-8, 0.45-0.69 at 1e-10 */
        }
    }
}

/* The final shot's profile at 1e-10 (DOP853 nodes of degree 7) against a 1e-12 solve's; continuous at the
   nodes; the DEM sampler's node masses exact for degree 7 (against composite Simpson); bit-identical
   when solved again. */
static void test_profile_dop853(void **state)
{
    vb_params p = vb_params_default();
    vb_result r, rr, r2;
    vb_profile pr, pref;
    double worst = 0.0, zw = 0.0, worst_mass = 0.0;
    int j, q, high = 0;
    (void)state;
    vb_profile_init(&pr, g_nodes[0], VB_MAX_STEPS);
    vb_profile_init(&pref, g_nodes[1], VB_MAX_STEPS);
    p.rtol = 1e-12;
    assert_int_equal(vb_solve(&p, &rr, &pref), VB_OK);
    p.rtol = 1e-10;
    assert_int_equal(vb_solve(&p, &r, &pr), VB_OK);
    assert_true(pr.count > 2);
    for (j = 0; j < pr.count; ++j) {
        const vb_profile_node *nd = &pr.nodes[j];
        if (nd->c[5][0] != 0.0 || nd->c[6][0] != 0.0 || nd->c[7][0] != 0.0) ++high;
        for (q = 0; q <= 10; ++q) {
            double z = nd->z + nd->h * q / 10.0, e1, e2;
            if (z > pr.z_c || z > pref.z_c) break;
            assert_int_equal(vb_profile_eval(&pr, z, &e1, NULL), VB_OK);
            assert_int_equal(vb_profile_eval(&pref, z, &e2, NULL), VB_OK);
            if (fabs(e1 / e2 - 1.0) > worst) {
                worst = fabs(e1 / e2 - 1.0);
                zw = z;
            }
        }
        if (j + 1 < pr.count) {
            const vb_profile_node *nx = &pr.nodes[j + 1];
            for (q = 0; q < 3; ++q)
                VB_ASSERT_CLOSE(VB__DENSE_AT(nd->c, q, 1.0), nx->c[0][q], 4e-16, 1e-300,
                                "a node's end is the next node's start");
        }
        if (j < pr.count - 1 && nd->z + nd->h < pr.z_c) {
            /* composite Simpson, 2000 panels: its own error ~1e-14 relative on these smooth nodes */
            double sum = 0.0, hs = nd->h / 2000.0, g = vb__dem_mass(&pr, nd->z, nd->h);
            for (q = 0; q <= 2000; ++q) {
                double e;
                vb_profile_eval(&pr, nd->z + hs * q, &e, NULL);
                sum += (q == 0 || q == 2000 ? 1.0 : q % 2 ? 4.0 : 2.0) * e;
            }
            sum *= hs / 3.0;
            if (fabs(g / sum - 1.0) > worst_mass) worst_mass = fabs(g / sum - 1.0);
        }
    }
    printf("measured: %d nodes (%d of degree 7), eta against the 1e-12 profile: worst relative error %.2e at z* "
           "%.3g; node masses against Simpson %.1e\n",
           pr.count, high, worst, zw, worst_mass);
    assert_int_equal(high, pr.count);
    VB_ASSERT_CLOSE(worst, 0.0, 0.0, 1e-8, "profile within 100 rtol of the reference (measured ~1e-9)");
    VB_ASSERT_CLOSE(worst_mass, 0.0, 0.0, 1e-12, "4-point Gauss integrates a degree-7 node exactly");
    /* determinism: the same solve again gives the same bits, nodes included */
    vb_profile_init(&pref, g_nodes[1], VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r2, &pref), VB_OK);
    assert_true(r2.zm == r.zm && r2.Tm == r.Tm && r2.err_zm == r.err_zm && r2.work.n_rhs == r.work.n_rhs);
    assert_int_equal(pref.count, pr.count);
    assert_int_equal(memcmp(pref.nodes, pr.nodes, (size_t)pr.count * sizeof *pr.nodes), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coefficients),
        ODE_SHARED_TEST(test_order_fixed_step, DOP853),
        cmocka_unit_test(test_tolerance_proportionality),
        ODE_SHARED_TEST(test_dense_output_order, DOP853),
        cmocka_unit_test(test_dense_output_quartic),
        cmocka_unit_test(test_dense_output_adaptive),
        cmocka_unit_test(test_dense_output_exactness),
        ODE_SHARED_TEST(test_event_rising, DOP853),
        cmocka_unit_test(test_event_smooth),
        ODE_SHARED_TEST(test_event_falling, DOP853),
        ODE_SHARED_TEST(test_event_zero_at_t0, DOP853),
        ODE_SHARED_TEST(test_event_direction_filter, DOP853),
        ODE_SHARED_TEST(test_event_earliest_wins, DOP853),
        ODE_SHARED_TEST(test_event_narrow_dip, DOP853),
        ODE_SHARED_TEST(test_event_cubic_in_one_step, DOP853),
        ODE_SHARED_TEST(test_nan_safety, DOP853),
        cmocka_unit_test(test_nan_in_end_and_dense_stages),
        ODE_SHARED_TEST(test_invalid_arguments, DOP853),
        ODE_SHARED_TEST(test_max_steps, DOP853),
        ODE_SHARED_TEST(test_on_step_stop, DOP853),
        ODE_SHARED_TEST(test_counters, DOP853),
        ODE_SHARED_TEST(test_zero_atol, DOP853),
        cmocka_unit_test(test_dopri5_shots_unchanged),
        cmocka_unit_test(test_shot_switch),
        cmocka_unit_test(test_shoot_at),
        cmocka_unit_test(test_solve_with_and_without),
        cmocka_unit_test(test_profile_dop853),
    };
    return cmocka_run_group_tests_name("dop853", tests, NULL, NULL);
}
