/* The fair peer: GSL on vibrobed's own problem, timed beside vb_solve at equal error (bench/README.md).

   gsl_peer.c's nested scheme (the paper's: 46-100 shots, every one at full tolerance) measures Newton
   against nested bisection. This file keeps everything but the integrator and the root finder the same as
   vibrobed's:
   - the shot: gsl_peer.c's (vb_rhs, vb_base_flux, vb_base_gradient, vb_model_flux, vb_shoot's state, floors
     and collapse events) integrated by gsl_odeiv2 rk8pd or rkf45 at the shot's tolerance;
   - the unknowns x = (ln eta0, ln T0*) and the residuals F = (J_top/(2 J0 - J_top), ln(N_model/N));
   - the start: vibrobed's cold start, the isothermal atmosphere (docs/solving.md section 2), mirrored below
     from the public API (same integral, 16 Simpson panels, same Brent bracket in ln eta0 to 1e-3);
   - the top: J = 0 at z_top = 50 (an elastic lid). The open cell's analytic tail is not mirrored: the fair
     comparison is at the lid only.
   Two drivers on that system:
   - fair_newton: a textbook Newton with a forward-difference Jacobian (h = 1e-3 in x, cheap shots at tol
     1e-3, the first iterate's own cheap shot as the base), Broyden updates when the change in F is above
     twenty times the shots' tolerance, steps capped at 0.2 in x and halved after a collapsed shot, and this
     tolerance ladder (ours, written from the textbook argument, not copied from vibrobed):
         pred = max(|F|^2, 1e-3 |F|)        the next residual: quadratic term, or the FD Jacobian's 1e-3
         tol  = min(1e-3, max(rtol, 0.1 pred)), and tol = rtol when tol < 3 rtol
     accepted when a shot at rtol has |F_0| <= rtol and |F_1| <= rtol (vibrobed's acceptance test);
   - fair_hybrid: gsl_multiroot_fdfsolver_hybridsj (Powell's hybrid, scaled) on the same F, its Jacobian the
     same forward differences (three cheap shots at tol 1e-3), the same ladder driving the tolerance of its
     function evaluations, the same acceptance test (a last shot at rtol at the solver's point if the
     accepted one was looser). A shot that collapses gets F = (its residual, 1): a large residual the trust
     region rejects. */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_version.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define FAIR_FD_TOL 1e-3
#define FAIR_FD_H 1e-3
#define FAIR_MAX_SHOTS 60

static double fmax2(const double F[2]) { return fabs(F[0]) > fabs(F[1]) ? fabs(F[0]) : fabs(F[1]); }

/* ---- the atmosphere's guess, from the public API (the isothermal-atmosphere start of docs/solving.md, rebuilt) ---- */
static double fair_Z(vb_eos eos, double eta)
{
    double om = 1.0 - eta;
    if (eos == VB_EOS_IDEAL) return 1.0;
    return (1.0 + eta * (1.0 + eta * (1.0 - eta))) / (om * om * om); /* Carnahan-Starling */
}

static double fair_loss_bracket(const vb_model *m, double eta) /* 24 eta g0 (1-e^2) + chi (1-e_w^2)/(sqrt2 R*) */
{
    return m->gg_coeff * eta * vb_g0(eta) + vb_chi(eta) * m->gw_coeff;
}

typedef struct fair_atm {
    const vb_model *m;
    double mass;
} fair_atm;

static double fair_atm_residual(double x, void *user)
{
    const fair_atm *a = (const fair_atm *)user;
    const vb_model *m = a->m;
    double eta0 = exp(x), T = a->mass / (eta0 * fair_Z(m->p.eos, eta0)), h = eta0 / 16.0, s = 0.0, ie = 0.0;
    int i;
    for (i = 0; i <= 16; ++i) {
        double eta = i * h, w = (i == 0 || i == 16) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += w * fair_loss_bracket(m, eta) / vb_eos_force_balance(m->p.eos, eta).psi;
    }
    s *= h / 3.0;
    if (vb_energy_input_eval(m->p.input, T, m->p.V, m->p.e_b, &ie) != VB_OK || !(ie > 0.0)) return -1e300;
    return log(ie) - 3.0 * log(T) - log(2.0 * sqrt(2.0) * s / (eta0 * vb_chi(eta0)));
}

/* 0 with (*eta0, *T0), -1 if the atmosphere has no root below eta = 0.24 */
static int fair_guess(const peer *P, double *eta0, double *T0)
{
    const vb_model *m = peer_model(P);
    fair_atm a;
    gsl_function f;
    gsl_root_fsolver *s;
    double lo, hi, T_hi = peer_T_hi(P);
    int i, st = -1;
    a.m = m;
    a.mass = m->p.N / (6.0 * m->p.R * m->p.R);
    lo = log(a.mass / T_hi);
    hi = log(0.24);
    if (!(lo < hi)) return -1;
    f.function = fair_atm_residual;
    f.params = &a;
    s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s) return -1;
    if (gsl_root_fsolver_set(s, &f, lo, hi) == GSL_SUCCESS) {
        for (i = 0; i < 60; ++i) {
            if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
            if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-3, 0.0) ==
                GSL_SUCCESS) {
                st = 0;
                break;
            }
        }
        *eta0 = exp(gsl_root_fsolver_root(s));
        *T0 = a.mass / (*eta0 * fair_Z(m->p.eos, *eta0));
    }
    gsl_root_fsolver_free(s);
    return st == 0 && *T0 > 0.0 && *T0 < T_hi ? 0 : -1;
}

/* the ladder (see the top of the file) */
static double fair_ladder(double f, double rtol)
{
    double pred = f * f > 1e-3 * f ? f * f : 1e-3 * f, tol = 0.1 * pred;
    if (tol < rtol) tol = rtol;
    if (tol > FAIR_FD_TOL) tol = FAIR_FD_TOL;
    return tol < 3.0 * rtol ? rtol : tol;
}

typedef struct fair_run {
    peer *P;
    double rtol, tol;        /* the whole solve's tolerance; the current shots' */
    long n_rhs, n_shots;
    double zm, Tm, eta0, T0; /* the last shot's */
    long last_rhs;
    double last_x[2], last_tol, last_F[2];
    int last_ok;
} fair_run;

static int fair_shot(fair_run *R, const double x[2], double tol, double F[2])
{
    long r0 = R->n_rhs;
    int ok = peer_shot_F(R->P, tol, exp(x[0]), exp(x[1]), F, &R->zm, &R->Tm, &R->n_rhs);
    ++R->n_shots;
    R->last_rhs = R->n_rhs - r0;
    R->last_x[0] = x[0];
    R->last_x[1] = x[1];
    R->last_tol = tol;
    R->last_F[0] = F[0];
    R->last_F[1] = F[1];
    R->last_ok = ok;
    R->eta0 = exp(x[0]);
    R->T0 = exp(x[1]);
    return ok;
}

/* forward differences of cheap shots around x, whose own cheap shot is F0 */
static int fair_fd(fair_run *R, const double x[2], const double F0[2], double J[2][2])
{
    int j;
    for (j = 0; j < 2; ++j) {
        double xp[2], Fp[2];
        xp[0] = x[0];
        xp[1] = x[1];
        xp[j] += FAIR_FD_H;
        if (!fair_shot(R, xp, FAIR_FD_TOL, Fp)) return -1;
        J[0][j] = (Fp[0] - F0[0]) / FAIR_FD_H;
        J[1][j] = (Fp[1] - F0[1]) / FAIR_FD_H;
    }
    return 0;
}

/* The start's cheap shot; a start that collapses (too cold) is warmed up in ln T0* by 0.05, 0.1, 0.2 (the
   remedy vibrobed applies to its own start, docs/solving.md section 2). */
static int fair_start(fair_run *R, double x[2], double F[2])
{
    int k;
    if (fair_shot(R, x, FAIR_FD_TOL, F)) return 1;
    for (k = 0; k < 3; ++k) {
        x[1] += 0.05 * (1 << k);
        if (fair_shot(R, x, FAIR_FD_TOL, F)) return 1;
    }
    return 0;
}

static void fair_finish(fair_run *R, int ok, bench_solve *out)
{
    memset(out, 0, sizeof *out);
    out->err_zm = out->err_Tm = -1.0;
    out->status = ok ? VB_OK : VB_ERR_NO_CONVERGENCE;
    out->zm = R->zm;
    out->Tm = R->Tm;
    out->eta0 = R->eta0;
    out->T0 = R->T0;
    out->n_rhs = R->n_rhs;
    out->n_rhs_last = R->last_rhs;
    out->n_shots = R->n_shots;
}

static int fair_accepted(const fair_run *R, const double F[2])
{
    return R->last_ok && R->last_tol == R->rtol && fabs(F[0]) <= R->rtol && fabs(F[1]) <= R->rtol;
}

static void fair_newton(peer *P, double eta0, double T0, double rtol, bench_solve *out)
{
    fair_run R;
    double x[2], F[2], J[2][2], tol_prev = FAIR_FD_TOL;
    memset(&R, 0, sizeof R);
    R.P = P;
    R.rtol = rtol;
    x[0] = log(eta0);
    x[1] = log(T0);
    if (!fair_start(&R, x, F) || fair_fd(&R, x, F, J) != 0) {
        fair_finish(&R, 0, out);
        return;
    }
    while (R.n_shots < FAIR_MAX_SHOTS) {
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0], dx[2], xn[2], Fn[2], step, tol, d;
        int tries, ok = 0;
        if (!(fabs(det) > 0.0)) break;
        dx[0] = (-F[0] * J[1][1] + F[1] * J[0][1]) / det;
        dx[1] = (-F[1] * J[0][0] + F[0] * J[1][0]) / det;
        step = fabs(dx[0]) > fabs(dx[1]) ? fabs(dx[0]) : fabs(dx[1]);
        if (step > 0.2) { dx[0] *= 0.2 / step; dx[1] *= 0.2 / step; }
        tol = fair_ladder(fmax2(F), rtol);
        for (tries = 0; tries < 6 && !ok; ++tries) {
            xn[0] = x[0] + dx[0];
            xn[1] = x[1] + dx[1];
            ok = fair_shot(&R, xn, tol, Fn);
            if (!ok) { dx[0] *= 0.5; dx[1] *= 0.5; }
        }
        if (!ok) break;
        if (fair_accepted(&R, Fn)) {
            fair_finish(&R, 1, out);
            return;
        }
        d = dx[0] * dx[0] + dx[1] * dx[1]; /* Broyden, above the noise */
        if (d > 0.0 && fabs(Fn[0] - F[0]) + fabs(Fn[1] - F[1]) > 20.0 * (tol > tol_prev ? tol : tol_prev)) {
            double r0 = Fn[0] - F[0] - (J[0][0] * dx[0] + J[0][1] * dx[1]);
            double r1 = Fn[1] - F[1] - (J[1][0] * dx[0] + J[1][1] * dx[1]);
            J[0][0] += r0 * dx[0] / d; J[0][1] += r0 * dx[1] / d;
            J[1][0] += r1 * dx[0] / d; J[1][1] += r1 * dx[1] / d;
        }
        x[0] = xn[0]; x[1] = xn[1];
        F[0] = Fn[0]; F[1] = Fn[1];
        tol_prev = tol;
    }
    fair_finish(&R, 0, out);
}

/* ---- hybridsj ---- */
typedef struct fair_hyb_ctx {
    fair_run *R;
    double tol;
} fair_hyb_ctx;

static int fair_hyb_f(const gsl_vector *x, void *params, gsl_vector *f)
{
    fair_hyb_ctx *c = (fair_hyb_ctx *)params;
    double xx[2], F[2];
    xx[0] = gsl_vector_get(x, 0);
    xx[1] = gsl_vector_get(x, 1);
    if (c->R->last_ok && c->R->last_x[0] == xx[0] && c->R->last_x[1] == xx[1] && c->R->last_tol == c->tol) {
        F[0] = c->R->last_F[0]; /* the start's shot, already made */
        F[1] = c->R->last_F[1];
    } else if (!fair_shot(c->R, xx, c->tol, F)) F[1] = 1.0; /* collapsed: a large residual, rejected */
    if (!(F[0] == F[0])) F[0] = 2.0;
    gsl_vector_set(f, 0, F[0]);
    gsl_vector_set(f, 1, F[1]);
    return GSL_SUCCESS;
}

static int fair_hyb_df(const gsl_vector *x, void *params, gsl_matrix *Jm)
{
    fair_hyb_ctx *c = (fair_hyb_ctx *)params;
    double xx[2], F0[2], J[2][2];
    fair_run keep = *c->R; /* the Jacobian's cheap shots are not the solver's last function value */
    xx[0] = gsl_vector_get(x, 0);
    xx[1] = gsl_vector_get(x, 1);
    if (c->R->last_ok && c->R->last_x[0] == xx[0] && c->R->last_x[1] == xx[1] && c->R->last_tol == FAIR_FD_TOL) {
        F0[0] = c->R->last_F[0];
        F0[1] = c->R->last_F[1];
    } else if (!fair_shot(c->R, xx, FAIR_FD_TOL, F0)) return GSL_EBADFUNC;
    if (fair_fd(c->R, xx, F0, J) != 0) return GSL_EBADFUNC;
    keep.n_rhs = c->R->n_rhs;
    keep.n_shots = c->R->n_shots;
    *c->R = keep;
    gsl_matrix_set(Jm, 0, 0, J[0][0]); gsl_matrix_set(Jm, 0, 1, J[0][1]);
    gsl_matrix_set(Jm, 1, 0, J[1][0]); gsl_matrix_set(Jm, 1, 1, J[1][1]);
    return GSL_SUCCESS;
}

static int fair_hyb_fdf(const gsl_vector *x, void *params, gsl_vector *f, gsl_matrix *J)
{
    int st = fair_hyb_f(x, params, f);
    return st == GSL_SUCCESS ? fair_hyb_df(x, params, J) : st;
}

static void fair_hybrid(peer *P, gsl_multiroot_fdfsolver *s, double eta0, double T0, double rtol, bench_solve *out)
{
    fair_run R;
    fair_hyb_ctx c;
    gsl_multiroot_function_fdf fdf;
    double xv[2];
    gsl_vector_view x0 = gsl_vector_view_array(xv, 2);
    memset(&R, 0, sizeof R);
    R.P = P;
    R.rtol = rtol;
    c.R = &R;
    c.tol = FAIR_FD_TOL; /* the start: a cheap shot, the Jacobian's base */
    fdf.f = fair_hyb_f;
    fdf.df = fair_hyb_df;
    fdf.fdf = fair_hyb_fdf;
    fdf.n = 2;
    fdf.params = &c;
    xv[0] = log(eta0);
    xv[1] = log(T0);
    {
        double F0[2];
        if (!fair_start(&R, xv, F0)) {
            fair_finish(&R, 0, out);
            return;
        }
    }
    if (gsl_multiroot_fdfsolver_set(s, &fdf, &x0.vector) != GSL_SUCCESS) {
        fair_finish(&R, 0, out);
        return;
    }
    while (R.n_shots < FAIR_MAX_SHOTS) {
        double F[2];
        F[0] = gsl_vector_get(s->f, 0);
        F[1] = gsl_vector_get(s->f, 1);
        c.tol = fair_ladder(fmax2(F), rtol);
        if (gsl_multiroot_fdfsolver_iterate(s) != GSL_SUCCESS) break;
        F[0] = gsl_vector_get(s->f, 0);
        F[1] = gsl_vector_get(s->f, 1);
        if (fabs(F[0]) <= rtol && fabs(F[1]) <= rtol) {
            double xs[2];
            xs[0] = gsl_vector_get(s->x, 0);
            xs[1] = gsl_vector_get(s->x, 1);
            if (!(R.last_x[0] == xs[0] && R.last_x[1] == xs[1] && R.last_tol == rtol)) {
                if (!fair_shot(&R, xs, rtol, F)) break; /* the accepted point at full tolerance */
            }
            if (fair_accepted(&R, F)) {
                fair_finish(&R, 1, out);
                return;
            }
        }
    }
    fair_finish(&R, 0, out);
}

/* ================================================================================================ */
/* The comparison: Table 1 beds at the lid, equal error in z_m*, interleaved rounds of thread CPU time. */

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { S_VB = 0, S_NEWTON_RK8, S_NEWTON_RKF, S_HYB_RK8, S_HYB_RKF, S_NEST_RK8, S_NEST_RKF, N_SOLVERS };
static const char *const solver_name[N_SOLVERS] = {"vibrobed", "newton+rk8pd", "newton+rkf45", "hybridsj+rk8pd",
                                                   "hybridsj+rkf45", "paper+rk8pd", "paper+rkf45"};

typedef struct fair_bed {
    double V;
    vb_params p;
    peer *P[PEER_N];
    gsl_multiroot_fdfsolver *hyb;
    int have_guess;
    double g_eta0, g_T0; /* the atmosphere's guess */
    double ref_zm, ref_Tm;
} fair_bed;

static void fair_solve(fair_bed *b, int solver, double tol, bench_solve *out)
{
    vb_params p;
    vb_result r;
    int st;
    switch (solver) {
    case S_VB:
        p = b->p;
        p.rtol = tol;
        st = vb_solve(&p, &r, NULL);
        memset(out, 0, sizeof *out);
        out->status = st;
        out->zm = r.zm;
        out->Tm = r.Tm;
        out->n_rhs = r.work.n_rhs;
        out->n_rhs_last = r.n_rhs_last;
        out->n_shots = r.work.n_shots;
        break;
    case S_NEWTON_RK8: fair_newton(b->P[PEER_RK8PD], b->g_eta0, b->g_T0, tol, out); break;
    case S_NEWTON_RKF: fair_newton(b->P[PEER_RKF45], b->g_eta0, b->g_T0, tol, out); break;
    case S_HYB_RK8: fair_hybrid(b->P[PEER_RK8PD], b->hyb, b->g_eta0, b->g_T0, tol, out); break;
    case S_HYB_RKF: fair_hybrid(b->P[PEER_RKF45], b->hyb, b->g_eta0, b->g_T0, tol, out); break;
    case S_NEST_RK8: peer_solve(b->P[PEER_RK8PD], tol, out); break;
    default: peer_solve(b->P[PEER_RKF45], tol, out); break;
    }
}

#define N_TOLS 41 /* 1e-2 ... 1e-12, four a decade */
static double tol_of(int k) { return pow(10.0, -2.0 - 0.25 * k); }

typedef struct scan_pt {
    bench_solve s;
    double err; /* |zm - zm_ref| / zm_ref; NAN on failure */
} scan_pt;

static const double targets[3] = {1e-6, 1e-8, 1e-10};

/* the loosest tolerance whose error, and that of every tighter one in the scan, is within target; -1 if none */
static int pick(const scan_pt *sc, double target)
{
    int k, best = -1;
    for (k = N_TOLS - 1; k >= 0; --k) {
        if (!(sc[k].err <= target)) break;
        best = k;
    }
    return best;
}

typedef struct cell {
    int k;              /* index into the scan */
    double t;           /* median thread CPU seconds per solve */
} cell;

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* Interleaved rounds: in each round every configuration runs one batch (reps solves), in turn. */
static void time_interleaved(fair_bed *b, const int *solver, const double *tol, int n, int rounds, double batch,
                             double *t_med)
{
    static double t[N_SOLVERS][64];
    int reps[N_SOLVERS], i, r, k;
    bench_solve out;
    for (i = 0; i < n; ++i) { /* calibrate: solves per batch */
        double t0 = cpu_now(), dt;
        fair_solve(b, solver[i], tol[i], &out);
        dt = cpu_now() - t0;
        reps[i] = dt > 0.0 ? (int)(batch / dt) + 1 : 1000;
        if (reps[i] > 1000) reps[i] = 1000;
    }
    if (rounds > 64) rounds = 64;
    for (r = 0; r < rounds; ++r)
        for (i = 0; i < n; ++i) {
            double t0 = cpu_now();
            for (k = 0; k < reps[i]; ++k) {
                fair_solve(b, solver[i], tol[i], &out);
                bench_sink += out.zm;
            }
            t[i][r] = (cpu_now() - t0) / reps[i];
        }
    for (i = 0; i < n; ++i) {
        qsort(t[i], (size_t)rounds, sizeof(double), cmp_d);
        t_med[i] = rounds % 2 ? t[i][rounds / 2] : 0.5 * (t[i][rounds / 2 - 1] + t[i][rounds / 2]);
    }
}

static int setup_bed(fair_bed *b, double N, double V)
{
    vb_params q;
    vb_result r;
    int m;
    memset(b, 0, sizeof *b);
    b->V = V;
    b->p = vb_params_default();
    b->p.N = N;
    b->p.R = 14;
    b->p.V = V;
    b->p.z_top = VB_ZTOP_PAPER;
    b->p.lid = 1;
    b->p.e_lid = 1.0;
    b->p.second_check = VB_SECOND_NEVER;
    for (m = 0; m < PEER_N; ++m)
        if (!(b->P[m] = peer_new(&b->p, m))) return -1;
    b->hyb = gsl_multiroot_fdfsolver_alloc(gsl_multiroot_fdfsolver_hybridsj, 2);
    if (!b->hyb) return -1;
    b->have_guess = fair_guess(b->P[0], &b->g_eta0, &b->g_T0) == 0;
    q = b->p;
    q.rtol = 1e-12;
    if (vb_solve(&q, &r, NULL) != VB_OK) return -1;
    b->ref_zm = r.zm;
    b->ref_Tm = r.Tm;
    return 0;
}

static void free_bed(fair_bed *b)
{
    int m;
    for (m = 0; m < PEER_N; ++m) peer_free(b->P[m]);
    if (b->hyb) gsl_multiroot_fdfsolver_free(b->hyb);
}

/* the beds around V* 0.27 (cost used to be 2.1e6 RHS there) */
static void print_low_V(int quick)
{
    static const double Vs[3] = {0.25, 0.27, 0.30};
    int i;
    printf("\nLow V*: N 700, R* 14, J = 0 at z_top = 50 (lid), vb_solve cold at rtol 1e-8 (median thread CPU time of"
           " %d solves),\n  and the fair Newton + rk8pd from the same atmosphere guess\n", quick ? 5 : 21);
    printf("  %5s %9s %9s %6s %8s %8s %10s | %-26s\n", "V*", "status", "n_rhs", "shots", "rhs/last", "ms", "z_m*",
           "newton+rk8pd: rhs, ms, z_m*");
    for (i = 0; i < 3; ++i) {
        fair_bed b;
        bench_solve s, g;
        double t[64], tg[64];
        int r, n = quick ? 5 : 21;
        if (setup_bed(&b, 700, Vs[i]) != 0) {
            printf("  %5.2f (setup failed)\n", Vs[i]);
            free_bed(&b);
            continue;
        }
        for (r = 0; r < n; ++r) {
            double t0 = cpu_now();
            fair_solve(&b, S_VB, 1e-8, &s);
            t[r] = cpu_now() - t0;
            t0 = cpu_now();
            if (b.have_guess) fair_solve(&b, S_NEWTON_RK8, 1e-8, &g);
            else g.status = VB_ERR_NO_CONVERGENCE, g.n_rhs = 0;
            tg[r] = cpu_now() - t0;
        }
        qsort(t, (size_t)n, sizeof(double), cmp_d);
        qsort(tg, (size_t)n, sizeof(double), cmp_d);
        printf("  %5.2f %9s %9ld %6ld %8.1f %8.3f %10.6f | ", Vs[i], vb_status_name(s.status), s.n_rhs, s.n_shots,
               s.n_rhs_last > 0 ? (double)s.n_rhs / s.n_rhs_last : NAN, 1e3 * t[n / 2], s.zm);
        if (g.status == VB_OK)
            printf("%ld, %.3f ms, %.6f (rel. diff %.1e)\n", g.n_rhs, 1e3 * tg[n / 2], g.zm, fabs(g.zm / s.zm - 1.0));
        else if (!b.have_guess)
            printf("no atmosphere guess (vibrobed: the mass curve from eta0 0.24)\n");
        else
            printf("failed after %ld RHS\n", g.n_rhs);
        free_bed(&b);
    }
}

void bench_fair(int quick)
{
    static const double Vs[3] = {0.740, 1.142, 1.544};
    static scan_pt scan[3][N_SOLVERS][N_TOLS];
    double ratio_log[N_SOLVERS][3], tsel[3][3][N_SOLVERS];
    int ratio_n[N_SOLVERS][3], ksel[3][3][N_SOLVERS];
    int c, s, k, j, rounds = quick ? 7 : 21;
    double batch = quick ? 5e-4 : 2e-3, t_start = bench_now();
    fair_bed beds[3];
    memset(ratio_log, 0, sizeof ratio_log);
    memset(ratio_n, 0, sizeof ratio_n);
    printf("\nThe fair peer (bench/fair_peer.c): GSL gsl_odeiv2 on vibrobed's own shot system and residuals, from the\n"
           "same start (the isothermal atmosphere, vibrobed's cold-start guess), driven by a textbook Newton\n"
           "(finite-difference Jacobian, Broyden, a tolerance ladder) or GSL's hybridsj; beside the paper's nested\n"
           "scheme (gsl_peer.c). Table 1 beds (N 700, R* 14), J = 0 at z_top = 50 (elastic lid). Error = |z_m* -\n"
           "ref|/ref, ref = vb_solve at rtol 1e-12. Each solver at the loosest tolerance of a scan 1e-2 ... 1e-12\n"
           "(four a decade) whose error, and that of every tighter one, is within the target. Time: thread CPU\n"
           "(CLOCK_THREAD_CPUTIME_ID), median of %d interleaved rounds (every configuration of a bed and target\n"
           "one batch of >= %.1f ms in turn, per round).\n",
           rounds, 1e3 * batch);
    for (c = 0; c < 3; ++c) {
        fair_bed *b = &beds[c];
        if (setup_bed(b, 700, Vs[c]) != 0 || !b->have_guess) {
            printf("  V* %.3f: setup failed\n", Vs[c]);
            return;
        }
        for (s = 0; s < N_SOLVERS; ++s)
            for (k = 0; k < N_TOLS; ++k) {
                scan_pt *q = &scan[c][s][k];
                fair_solve(b, s, tol_of(k), &q->s);
                q->err = q->s.status == VB_OK ? fabs(q->s.zm - b->ref_zm) / fabs(b->ref_zm) : NAN;
            }
        {
            vb_params q = b->p;
            vb_result r;
            q.rtol = 1e-3;
            vb_solve(&q, &r, NULL);
            printf("  V* %.3f: reference z_m* %.12f T_m* %.12f; atmosphere guess eta0 %.5f T0* %.4f (solution %.5f,"
                   " %.4f);\n           GSL rk8pd Newton at 1e-12: rel. diff in z_m* %.1e (model agreement)\n",
                   Vs[c], b->ref_zm, b->ref_Tm, b->g_eta0, b->g_T0, r.eta0, r.T0, scan[c][S_NEWTON_RK8][N_TOLS - 1].err);
        }
    }
    /* pick, then time each (bed, target) in interleaved rounds */
    for (c = 0; c < 3; ++c)
        for (j = 0; j < 3; ++j) {
            int sol[N_SOLVERS], n = 0, idx[N_SOLVERS];
            double tl[N_SOLVERS], tm[N_SOLVERS];
            for (s = 0; s < N_SOLVERS; ++s) {
                ksel[c][j][s] = pick(scan[c][s], targets[j]);
                tsel[c][j][s] = NAN;
                if (ksel[c][j][s] < 0) continue;
                idx[n] = s;
                sol[n] = s;
                tl[n] = tol_of(ksel[c][j][s]);
                ++n;
            }
            time_interleaved(&beds[c], sol, tl, n, rounds, batch, tm);
            for (k = 0; k < n; ++k) tsel[c][j][idx[k]] = tm[k];
        }
    for (j = 0; j < 3; ++j) {
        printf("\nAt equal error %.0e in z_m*: per solver, ms per solve [error reached, tolerance used, n_rhs,\n"
               "n_rhs/n_rhs_last = cost in final shots, shots, time per RHS]; ratio = time / vibrobed's time\n", targets[j]);
        for (c = 0; c < 3; ++c) {
            printf("  V* %.3f\n", Vs[c]);
            for (s = 0; s < N_SOLVERS; ++s) {
                int kk = ksel[c][j][s];
                const scan_pt *q;
                double r;
                if (kk < 0) {
                    printf("    %-15s   no tolerance in the scan reaches it\n", solver_name[s]);
                    continue;
                }
                q = &scan[c][s][kk];
                r = tsel[c][j][s] / tsel[c][j][S_VB];
                printf("    %-15s %8.3f ms [err %.1e, tol %.1e, %6ld RHS, %4.1f final shots, %3ld shots, %3.0f ns/RHS]",
                       solver_name[s], 1e3 * tsel[c][j][s], q->err, tol_of(kk), q->s.n_rhs,
                       (double)q->s.n_rhs / (double)q->s.n_rhs_last, q->s.n_shots, 1e9 * tsel[c][j][s] / q->s.n_rhs);
                if (s != S_VB) {
                    printf("  ratio %5.2f", r);
                    if (r == r) {
                        ratio_log[s][j] += log(r);
                        ++ratio_n[s][j];
                    }
                }
                printf("\n");
            }
        }
    }
    printf("\n  ==> FAIR: time / vibrobed's time at equal error in z_m*, geometric mean over the three Table 1 beds"
           " (z_top = 50 lid):\n");
    printf("      %-15s %9s %9s %9s\n", "solver", "1e-6", "1e-8", "1e-10");
    for (s = 1; s < N_SOLVERS; ++s) {
        printf("      %-15s", solver_name[s]);
        for (j = 0; j < 3; ++j) {
            if (ratio_n[s][j] == 3) printf(" %8.2fx", exp(ratio_log[s][j] / 3.0));
            else if (ratio_n[s][j] > 0) printf(" %5.2fx(%d)", exp(ratio_log[s][j] / ratio_n[s][j]), ratio_n[s][j]);
            else printf(" %9s", "n/a");
        }
        printf("\n");
    }
    printf("      per bed (V* 0.740, 1.142, 1.544) for newton+rk8pd:");
    for (j = 0; j < 3; ++j) {
        printf(" %.0e:", targets[j]);
        for (c = 0; c < 3; ++c) printf(" %.2f", tsel[c][j][S_NEWTON_RK8] / tsel[c][j][S_VB]);
        printf(";");
    }
    printf("\n");
    for (c = 0; c < 3; ++c) free_bed(&beds[c]);
    print_low_V(quick);
    printf("  (fair section: %.1f s)\n", bench_now() - t_start);
}
