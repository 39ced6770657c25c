/* The GSL peer: the same model as vibrobed (its vb_rhs, vb_base_flux, vb_base_gradient and
   vb_ie_warr_huntley), integrated with gsl_odeiv2 (rkf45 or rk8pd) and shot with gsl_root_fsolver_brent in
   the paper's nested scheme: inner on ln T0* at fixed eta0 for J*(z_top) = 0, outer on eta0 for
   6 R*^2 integral(eta) = N. This is what a careful user of GSL would write; it is not tuned against vibrobed.

   Choices, all mirroring vb_shoot so that only the integrator and root finder differ:
   - state y = [eta, T*, T*', M0, M1, M2]; error control with gsl_odeiv2_control_scaled (max norm), relative
     tolerance tol on every component and vb_shoot's absolute floors (eta: 1e-280, i.e. purely relative);
   - a shot stops when T* < 1e-3 T0*, eta > 0.25 (1 - 1e-6) (checked at step ends, location interpolated
     linearly) or the step fails; such collapsed shots get residual 1 + (z_top - z_end)/z_top > 0; a shot that
     reaches z_top gets J_top/(2 J0 - J_top) in (-1, 1), J from vb_model_flux;
   - a RHS call outside the model's domain returns GSL_EDOM, which makes gsl_odeiv2_evolve_apply halve the step;
   - inner bracket: ln T0* in [ln T_hi - ln 1e9, ln T_hi], T_hi just below the temperature where the
     Warr-Huntley input changes sign, expanded from a guess (previous inner root, else the dilute isothermal
     estimate), step 0.05 doubling; the bracket ends' shots are cached so gsl_root_fsolver_set does not
     repeat them;
   - inner stop: |ln T0 interval| < 1e-2 tol, or |residual| <= 1e-3 tol at the current iterate; the root's
     shot must have reached z_top with |residual| <= 1e-2 (a collapse jump is not a root);
   - outer bracket [0.01, 0.2] in eta0 (Table 1 answers 0.147, 0.091, 0.060; N = 1400: 0.155), its upper end
     bisected down when the inner problem has no root there (see peer_outer_bracket); stop when the eta0
     interval is below tol relative or |ln(N(eta0)/N)| <= 1e-2 tol;
   - the GSL objects are allocated once per bed (peer_new) and reused: only the per-shot control (its
     absolute scales depend on T0*) is allocated inside a solve. */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PEER_ETA_COLLAPSE (0.25 * (1.0 - 1e-6))
#define PEER_T_COLLAPSE 1e-3
#define PEER_MAX_STEPS 200000L
#define PEER_H0 1e-3 /* first trial step; the controller grows it by up to 5x per step */

typedef struct peer_shot {
    int reached;    /* 1: integrated to z_top */
    int status;     /* GSL status of the last evolve call (GSL_SUCCESS if it reached the top or collapsed) */
    double eta0, T0, J0, z_end, J_end, residual;
    double y[VB_NSTATE];
    long n_rhs, n_steps;
} peer_shot;

struct peer {
    vb_model m;
    int stepper;
    gsl_odeiv2_step *step;
    gsl_odeiv2_evolve *evolve;
    gsl_root_fsolver *inner, *outer;
    double T_hi, x_min, x_max; /* inner bracket bounds in x = ln T0* */
    double tol;
    double eta0;               /* current outer iterate */
    double x_guess;            /* previous inner root, or NAN */
    peer_shot last, root;      /* last shot; shot at the last accepted inner root */
    int n_cache;
    double cache_x[2], cache_f[2];
    peer_shot cache_shot[2];
    int n_ocache;              /* the same for the outer bracket ends (eta0 -> residual, root shot) */
    double ocache_x[2], ocache_f[2];
    peer_shot ocache_root[2];
    long rhs_calls;            /* incremented by the RHS wrapper */
    long n_rhs, n_shots;
    int n_outer;
};

const char *peer_name(int stepper) { return stepper == PEER_RKF45 ? "gsl-rkf45" : "gsl-rk8pd"; }

static int peer_rhs(double z, const double y[], double f[], void *params)
{
    peer *P = (peer *)params;
    ++P->rhs_calls;
    return vb_rhs(&P->m, z, y, f) == 0 ? GSL_SUCCESS : GSL_EDOM;
}

static double peer_ie(double T, void *params)
{
    const vb_model *m = (const vb_model *)params;
    return vb_ie_warr_huntley(T, m->p.V, m->p.e_b);
}

/* Temperature below which the Warr-Huntley input is positive (GSL Brent on I_e*(T)); HUGE_VAL if none. */
static double peer_critical_temperature(const vb_model *m, gsl_root_fsolver *s)
{
    double V = m->p.V, e = m->p.e_b, lo = 1e-6 * V * V, hi;
    gsl_function F;
    int i;
    if (e >= 1.0) return HUGE_VAL;
    hi = (1.0 + e) * V * V / (1.0 - e);
    F.function = peer_ie;
    F.params = (void *)m;
    for (i = 0; i < 200 && !(peer_ie(hi, F.params) < 0.0); ++i) { lo = hi; hi *= 2.0; }
    if (!(peer_ie(hi, F.params) < 0.0) || !(peer_ie(lo, F.params) > 0.0)) return HUGE_VAL;
    if (gsl_root_fsolver_set(s, &F, lo, hi) != GSL_SUCCESS) return HUGE_VAL;
    for (i = 0; i < 200; ++i) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0.0, 1e-15) == GSL_SUCCESS) break;
    }
    lo = gsl_root_fsolver_x_lower(s);
    return peer_ie(lo, F.params) > 0.0 ? lo : HUGE_VAL;
}

peer *peer_new(const vb_params *p, int stepper)
{
    peer *P = (peer *)calloc(1, sizeof *P);
    if (!P) return NULL;
    if (vb_model_init(&P->m, p) != VB_OK || P->m.p.input != VB_INPUT_WARR_HUNTLEY) {
        free(P);
        return NULL;
    }
    P->stepper = stepper;
    P->step = gsl_odeiv2_step_alloc(stepper == PEER_RKF45 ? gsl_odeiv2_step_rkf45 : gsl_odeiv2_step_rk8pd,
                                    VB_NSTATE);
    P->evolve = gsl_odeiv2_evolve_alloc(VB_NSTATE);
    P->inner = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    P->outer = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!P->step || !P->evolve || !P->inner || !P->outer) {
        peer_free(P);
        return NULL;
    }
    P->T_hi = peer_critical_temperature(&P->m, P->inner);
    if (P->T_hi < HUGE_VAL) P->T_hi *= 1.0 - 1e-9;
    else P->T_hi = 1e6 * (P->m.p.V * P->m.p.V > 1.0 ? P->m.p.V * P->m.p.V : 1.0);
    P->x_max = log(P->T_hi);
    P->x_min = P->x_max - log(1e9);
    return P;
}

void peer_free(peer *P)
{
    if (!P) return;
    if (P->step) gsl_odeiv2_step_free(P->step);
    if (P->evolve) gsl_odeiv2_evolve_free(P->evolve);
    if (P->inner) gsl_root_fsolver_free(P->inner);
    if (P->outer) gsl_root_fsolver_free(P->outer);
    free(P);
}

/* One shot from the base at tolerance P->tol. */
static void peer_shoot(peer *P, double eta0, double T0, peer_shot *sh)
{
    const vb_model *m = &P->m;
    double ztop = m->p.z_top, tol = P->tol, T_floor = PEER_T_COLLAPSE * T0;
    double ie = vb_ie_warr_huntley(T0, m->p.V, m->p.e_b);
    double J0 = vb_base_flux(eta0, T0, ie), p0 = vb_base_gradient(m, eta0, T0, J0);
    double scale[VB_NSTATE], z = 0.0, h = PEER_H0, gT, gE;
    gsl_odeiv2_system sys;
    gsl_odeiv2_control *c;
    long rhs0 = P->rhs_calls;
    int status = GSL_SUCCESS;

    memset(sh, 0, sizeof *sh);
    sh->eta0 = eta0;
    sh->T0 = T0;
    sh->J0 = J0;
    sh->residual = 1.0 + 1.0; /* collapsed at the base, unless the integration below says otherwise */
    sh->y[VB_ETA] = eta0;
    sh->y[VB_T] = T0;
    sh->y[VB_DT] = p0;
    if (!(J0 - J0 == 0.0) || !(p0 - p0 == 0.0)) {
        sh->status = GSL_EDOM;
        return;
    }
    /* the absolute floors of vb_shoot; eps_abs = 1 so scale[i] is the absolute tolerance itself */
    scale[VB_ETA] = 1e-280;
    scale[VB_T] = 1e-3 * tol * T0;
    scale[VB_DT] = 1e-3 * tol * (fabs(p0) + m->mu_star + 1e-3);
    scale[VB_M0] = 1e-3 * tol * eta0 * T0;
    scale[VB_M1] = 1e-3 * tol * eta0 * T0 * T0;
    scale[VB_M2] = 1e-3 * tol * eta0 * T0 * T0;
    c = gsl_odeiv2_control_scaled_new(1.0, tol, 1.0, 0.0, scale, VB_NSTATE);
    if (!c) {
        sh->status = GSL_ENOMEM;
        return;
    }
    sys.function = peer_rhs;
    sys.jacobian = NULL;
    sys.dimension = VB_NSTATE;
    sys.params = P;
    gsl_odeiv2_step_reset(P->step);
    gsl_odeiv2_evolve_reset(P->evolve);

    gT = sh->y[VB_T] - T_floor;
    gE = PEER_ETA_COLLAPSE - sh->y[VB_ETA];
    sh->z_end = 0.0;
    while (z < ztop) {
        double zp = z, gTp = gT, gEp = gE;
        if (sh->n_steps >= PEER_MAX_STEPS) {
            status = GSL_EMAXITER;
            break;
        }
        status = gsl_odeiv2_evolve_apply(P->evolve, c, P->step, &sys, &z, ztop, &h, sh->y);
        if (status != GSL_SUCCESS) break;
        ++sh->n_steps;
        gT = sh->y[VB_T] - T_floor;
        gE = PEER_ETA_COLLAPSE - sh->y[VB_ETA];
        if (gT < 0.0 || gE < 0.0) { /* collapsed: locate the crossing linearly within the step */
            double zT = gT < 0.0 ? zp + (z - zp) * gTp / (gTp - gT) : HUGE_VAL;
            double zE = gE < 0.0 ? zp + (z - zp) * gEp / (gEp - gE) : HUGE_VAL;
            sh->z_end = zT < zE ? zT : zE;
            break;
        }
        sh->z_end = z;
    }
    gsl_odeiv2_control_free(c);
    sh->status = status;
    sh->n_rhs = P->rhs_calls - rhs0;
    if (status == GSL_SUCCESS && z >= ztop && gT >= 0.0 && gE >= 0.0) {
        sh->reached = 1;
        sh->z_end = ztop;
        sh->J_end = vb_model_flux(m, sh->y);
        sh->residual = sh->J_end / (2.0 * J0 - sh->J_end);
    } else {
        sh->residual = 1.0 + (ztop - sh->z_end) / ztop; /* collapsed or failed: positive, like low T0 */
    }
}

int peer_shoot_once(peer *P, double tol, double eta0, double T0, long *n_steps, long *n_rhs)
{
    peer_shot sh;
    P->tol = tol;
    peer_shoot(P, eta0, T0, &sh);
    *n_steps += sh.n_steps;
    *n_rhs += sh.n_rhs;
    return sh.reached;
}

static double peer_inner_f(double x, void *params)
{
    peer *P = (peer *)params;
    int i;
    for (i = 0; i < P->n_cache; ++i)
        if (P->cache_x[i] == x) {
            P->last = P->cache_shot[i];
            return P->cache_f[i];
        }
    peer_shoot(P, P->eta0, exp(x), &P->last);
    P->n_rhs += P->last.n_rhs;
    ++P->n_shots;
    return P->last.residual;
}

/* Dilute isothermal estimate of T0* (input 16 T V^2 against grain-grain and wall loss), as a first guess. */
static double peer_isothermal_T0(const peer *P, double eta0)
{
    double loss = 12.0 * (1.0 - P->m.p.e * P->m.p.e) * eta0 + P->m.gw_coeff;
    double T = 2.0 * P->m.p.V / (pow(2.0, 0.75) * sqrt(loss > 1e-12 ? loss : 1e-12));
    return T < 0.5 * P->T_hi ? T : 0.5 * P->T_hi;
}

/* Inner problem at P->eta0; on success P->root is the root's shot. */
static int peer_inner(peer *P)
{
    gsl_function F;
    double x, fx, xn, fn, dx = 0.05, a = 0, b = 0, fa = 0, fb = 0;
    peer_shot sx, sn;
    int i, found = 0;
    F.function = peer_inner_f;
    F.params = P;
    P->n_cache = 0;
    x = P->x_guess == P->x_guess ? P->x_guess : log(peer_isothermal_T0(P, P->eta0));
    if (x > P->x_max) x = P->x_max;
    if (x < P->x_min) x = P->x_min;
    fx = peer_inner_f(x, P);
    sx = P->last;
    for (i = 0; i < 60; ++i) { /* residual decreases with T0: go up while positive */
        xn = fx > 0.0 ? x + dx : x - dx;
        if (xn > P->x_max) xn = P->x_max;
        if (xn < P->x_min) xn = P->x_min;
        if (xn == x) break;
        fn = peer_inner_f(xn, P);
        sn = P->last;
        if ((fn > 0.0) != (fx > 0.0)) {
            if (xn > x) { a = x; fa = fx; P->cache_shot[0] = sx; b = xn; fb = fn; P->cache_shot[1] = sn; }
            else { a = xn; fa = fn; P->cache_shot[0] = sn; b = x; fb = fx; P->cache_shot[1] = sx; }
            found = 1;
            break;
        }
        x = xn;
        fx = fn;
        sx = sn;
        dx *= 2.0;
    }
    if (!found) return GSL_EINVAL;
    P->cache_x[0] = a; P->cache_f[0] = fa;
    P->cache_x[1] = b; P->cache_f[1] = fb;
    P->n_cache = 2;
    if (gsl_root_fsolver_set(P->inner, &F, a, b) != GSL_SUCCESS) return GSL_EINVAL;
    P->n_cache = 0;
    for (i = 0; i < 200; ++i) {
        double lo, hi;
        if (gsl_root_fsolver_iterate(P->inner) != GSL_SUCCESS) return GSL_EFAILED;
        x = gsl_root_fsolver_root(P->inner);
        lo = gsl_root_fsolver_x_lower(P->inner);
        hi = gsl_root_fsolver_x_upper(P->inner);
        if (P->last.T0 == exp(x) && P->last.reached && fabs(P->last.residual) <= 1e-3 * P->tol) break;
        if (gsl_root_test_interval(lo, hi, 1e-2 * P->tol, 0.0) == GSL_SUCCESS) break;
    }
    if (P->last.T0 != exp(x)) peer_inner_f(x, P);
    if (!P->last.reached || !(fabs(P->last.residual) <= 1e-2)) return GSL_EFAILED; /* a jump, not a root */
    P->root = P->last;
    P->x_guess = x;
    return GSL_SUCCESS;
}

static double peer_outer_f(double eta0, void *params)
{
    peer *P = (peer *)params;
    int i;
    for (i = 0; i < P->n_ocache; ++i)
        if (P->ocache_x[i] == eta0) {
            P->root = P->ocache_root[i];
            return P->ocache_f[i];
        }
    P->eta0 = eta0;
    ++P->n_outer;
    if (peer_inner(P) != GSL_SUCCESS) return NAN;
    return log(6.0 * P->m.p.R * P->m.p.R * P->root.y[VB_M0] / P->m.p.N);
}

/* Outer bracket [0.01, 0.2]. Above some eta0 the inner problem has no root (the base layer collapses onto
   eta = 1/4; for the Table 1 beds already at 0.2): then bisect down for an upper end that has one and holds
   more than N grains. Returns 0 with [*a, *b] and the end values cached, or -1. */
static int peer_outer_bracket(peer *P, double *a, double *b)
{
    double lo = 0.01, hi = 0.2, bad = NAN, flo, fhi = NAN;
    peer_shot rlo, rhi;
    int k;
    P->n_ocache = 0;
    flo = peer_outer_f(lo, P);
    rlo = P->root;
    if (!(flo < 0.0)) return -1; /* too few grains needs eta0 < 0.01: outside this peer's bracket */
    for (k = 0; k < 60; ++k) {
        fhi = peer_outer_f(hi, P);
        rhi = P->root;
        if (fhi == fhi && fhi >= 0.0) break; /* a bracket */
        if (fhi == fhi) {                     /* an inner root, but too few grains: go up towards the failure */
            if (!(bad == bad)) return -1;     /* even eta0 = 0.2 holds fewer than N */
            lo = hi;
            flo = fhi;
            rlo = rhi;
            hi = 0.5 * (hi + bad);
        } else {                              /* no inner root at hi: come down */
            bad = hi;
            hi = 0.5 * (lo + hi);
        }
    }
    if (!(fhi >= 0.0)) return -1;
    *a = lo;
    *b = hi;
    P->ocache_x[0] = lo; P->ocache_f[0] = flo; P->ocache_root[0] = rlo;
    P->ocache_x[1] = hi; P->ocache_f[1] = fhi; P->ocache_root[1] = rhi;
    P->n_ocache = 2;
    return 0;
}

void peer_solve(peer *P, double tol, bench_solve *out)
{
    gsl_function F;
    double x = 0.0, fx = NAN, a = 0.0, b = 0.0;
    int i, st;
    memset(out, 0, sizeof *out);
    out->err_zm = out->err_Tm = -1.0;
    P->tol = tol;
    P->x_guess = NAN;
    P->n_rhs = P->n_shots = 0;
    P->n_outer = 0;
    P->root.eta0 = -1.0;
    F.function = peer_outer_f;
    F.params = P;
    if (peer_outer_bracket(P, &a, &b) != 0) st = GSL_EINVAL;
    else st = gsl_root_fsolver_set(P->outer, &F, a, b);
    P->n_ocache = 0;
    for (i = 0; st == GSL_SUCCESS && i < 200; ++i) {
        double lo, hi;
        st = gsl_root_fsolver_iterate(P->outer);
        if (st != GSL_SUCCESS) break;
        x = gsl_root_fsolver_root(P->outer);
        lo = gsl_root_fsolver_x_lower(P->outer);
        hi = gsl_root_fsolver_x_upper(P->outer);
        if (P->root.eta0 == x) {
            fx = log(6.0 * P->m.p.R * P->m.p.R * P->root.y[VB_M0] / P->m.p.N);
            if (fabs(fx) <= 1e-2 * tol) break;
        }
        if (gsl_root_test_interval(lo, hi, 0.0, tol) == GSL_SUCCESS) break;
    }
    if (st == GSL_SUCCESS && P->root.eta0 != x) fx = peer_outer_f(x, P);
    if (st != GSL_SUCCESS || !(fx == fx)) {
        out->status = VB_ERR_NO_CONVERGENCE;
    } else {
        out->status = VB_OK;
        out->eta0 = P->root.eta0;
        out->T0 = P->root.T0;
        out->zm = P->root.y[VB_M1] / P->root.y[VB_M0];
        out->Tm = P->root.y[VB_M2] / P->root.y[VB_M0];
        out->n_rhs_last = P->root.n_rhs;
    }
    out->n_rhs = P->n_rhs;
    out->n_shots = P->n_shots;
    out->n_outer = P->n_outer;
}

/* ---- for the fair peer (bench/fair_peer.c): the same shot, as residuals of the two-unknown system ---- */
int peer_shot_F(peer *P, double tol, double eta0, double T0, double F[2], double *zm, double *Tm, long *n_rhs)
{
    peer_shot sh;
    P->tol = tol;
    peer_shoot(P, eta0, T0, &sh);
    *n_rhs += sh.n_rhs;
    F[0] = sh.residual;
    F[1] = sh.reached ? log(6.0 * P->m.p.R * P->m.p.R * sh.y[VB_M0] / P->m.p.N) : NAN;
    *zm = sh.reached ? sh.y[VB_M1] / sh.y[VB_M0] : NAN;
    *Tm = sh.reached ? sh.y[VB_M2] / sh.y[VB_M0] : NAN;
    return sh.reached && sh.residual == sh.residual && F[1] == F[1];
}

const vb_model *peer_model(const peer *P) { return &P->m; }
double peer_T_hi(const peer *P) { return P->T_hi; }
