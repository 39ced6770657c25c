/* Microbenchmarks: ns per vb_rhs evaluation (each heat-flux law), per Dormand-Prince step (vb_dopri5 on the
   model through a small wrapper, and inside vb_shoot with its events), per dense-output evaluation
   (vb_dense_eval, vb_profile_eval), per I_e* evaluation (each input), and per GSL step for comparison.
   Inputs cycle through states taken from a real solution, so nothing is loop-invariant; every result is
   folded into a local sum that ends in the volatile bench_sink. Each figure is the median of batches of
   at least ~2 ms. */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"

#include <math.h>
#include <string.h>

#define MICRO_NSTATE 64   /* states sampled from the default bed's profile */
#define MICRO_MAXSTEP 8192
#define MICRO_BATCH_S 2e-3
#define MICRO_PROFILE_NODES 20000 /* VB_MAX_STEPS, which the header defines only in its implementation part */

typedef struct micro_data {
    vb_model model[VB_FLUX_COUNT];           /* one per heat-flux law, default bed otherwise */
    double y[MICRO_NSTATE][VB_NSTATE];       /* states along the solution */
    double z[MICRO_NSTATE];
    vb_dense_step steps[MICRO_NSTATE];       /* dense-output steps along the solution */
    double T[MICRO_NSTATE];                  /* temperatures for I_e* */
    vb_profile prof;
    double eta0, T0, dT0;
    vb_params p;
} micro_data;

static vb_dense_step rec_steps[MICRO_MAXSTEP];
static int rec_n;

static int micro_record(void *user, const vb_dense_step *s, int dim)
{
    (void)user;
    (void)dim;
    if (rec_n < MICRO_MAXSTEP) rec_steps[rec_n] = *s;
    ++rec_n;
    return 0;
}

static int micro_rhs_fn(void *user, double z, const double *y, double *f)
{
    return vb_rhs((const vb_model *)user, z, y, f);
}

/* The small vb_dopri5 wrapper: one integration of the bed from its base state, no events, vb_shoot's
   tolerances. Returns the number of accepted steps (and RHS evaluations in *n_rhs). */
static long micro_integrate(const vb_model *m, double eta0, double T0, double dT0, int record, long *n_rhs)
{
    vb_ode_problem prob;
    vb_ode_options opt;
    vb_ode_report rep;
    double y[VB_NSTATE], rtol = m->p.rtol;
    memset(&prob, 0, sizeof prob);
    memset(&opt, 0, sizeof opt);
    prob.dim = VB_NSTATE;
    prob.rhs = micro_rhs_fn;
    prob.user = (void *)m;
    prob.on_step = record ? micro_record : NULL;
    opt.rtol = rtol;
    opt.atol[VB_ETA] = 1e-280;
    opt.atol[VB_T] = 1e-3 * rtol * T0;
    opt.atol[VB_DT] = 1e-3 * rtol * (fabs(dT0) + m->mu_star + 1e-3);
    opt.atol[VB_M0] = 1e-3 * rtol * eta0 * T0;
    opt.atol[VB_M1] = opt.atol[VB_M2] = 1e-3 * rtol * eta0 * T0 * T0;
    y[VB_ETA] = eta0;
    y[VB_T] = T0;
    y[VB_DT] = dT0;
    y[VB_M0] = y[VB_M1] = y[VB_M2] = 0.0;
    if (vb_dopri5(&prob, 0.0, m->p.z_top, y, &opt, &rep) != VB_OK) return -1;
    bench_sink = y[VB_M1];
    if (n_rhs) *n_rhs = rep.n_rhs;
    return rep.n_steps;
}

/* ---- the timed kernels: each does n operations and returns a sum for the sink ---- */
typedef double (*micro_kernel)(const micro_data *d, int arg, long n);

static double k_rhs(const micro_data *d, int law, long n)
{
    double f[VB_NSTATE], acc = 0.0;
    long i;
    for (i = 0; i < n; ++i) {
        int j = (int)(i & (MICRO_NSTATE - 1));
        vb_rhs(&d->model[law], d->z[j], d->y[j], f);
        acc += f[VB_DT];
    }
    return acc;
}

static double k_dense(const micro_data *d, int arg, long n)
{
    double acc = 0.0;
    long i;
    (void)arg;
    for (i = 0; i < n; ++i) {
        int j = (int)(i & (MICRO_NSTATE - 1));
        const vb_dense_step *s = &d->steps[j];
        double th = (double)((i >> 6) & 15) / 15.0;
        acc += vb_dense_eval(s, (int)(i % 3), s->t + th * s->h);
    }
    return acc;
}

static double k_profile(const micro_data *d, int arg, long n)
{
    double acc = 0.0, eta, T, ztop = d->prof.z_top;
    long i;
    (void)arg;
    for (i = 0; i < n; ++i) {
        double z = ztop * (double)((i * 7919) % 1024) / 1024.0;
        vb_profile_eval(&d->prof, z, &eta, &T);
        acc += eta + T;
    }
    return acc;
}

static double k_ie(const micro_data *d, int input, long n)
{
    double acc = 0.0, V = d->p.V, eb = d->p.e_b;
    long i;
    for (i = 0; i < n; ++i) {
        double T = d->T[i & (MICRO_NSTATE - 1)];
        acc += input == 0 ? vb_ie_warr_huntley(T, V, eb) : input == 1 ? vb_ie_richman(T, V, eb) : vb_ie_kumaran(T, V);
    }
    return acc;
}

/* median ns per operation over `batches` batches of n operations, n calibrated to ~MICRO_BATCH_S */
static double micro_time(micro_kernel k, const micro_data *d, int arg, int batches, long *n_out)
{
    double t[64], t0, dt;
    long n = 256;
    int b;
    for (;;) {
        t0 = bench_now();
        bench_sink = k(d, arg, n);
        dt = bench_now() - t0;
        if (dt >= MICRO_BATCH_S || n > (1L << 30)) break;
        n *= 2;
    }
    if (batches > 64) batches = 64;
    for (b = 0; b < batches; ++b) {
        t0 = bench_now();
        bench_sink = k(d, arg, n);
        t[b] = (bench_now() - t0) / (double)n * 1e9;
    }
    *n_out = n;
    return bench_median(t, batches);
}

static void micro_row(FILE *csv, const char *name, const char *unit, double value, long ops, int batches,
                      const char *note)
{
    printf("  %-28s %10.1f %-14s %s\n", name, value, unit, note);
    fprintf(csv, "%s,%s,%.6g,%ld,%d\n", name, unit, value, ops, batches);
}

void bench_micro(FILE *csv, int quick)
{
    static micro_data d;
    static vb_profile_node nodes[MICRO_PROFILE_NODES];
    static const char *const ie_name[3] = {"ie_warr_huntley", "ie_richman", "ie_kumaran"};
    int batches = quick ? 7 : 21, law, i, k;
    long ops, n_rhs = 0, n_steps;
    double ns;
    vb_result r;
    char note[160];

    memset(&d, 0, sizeof d);
    d.p = vb_params_default(); /* N 700, R* 14, V* 1.142, rtol 1e-8; the paper's z_top = 50 (a fixed range) */
    d.p.z_top = VB_ZTOP_PAPER;
    d.p.lid = 1;
    d.p.e_lid = 1.0; /* elastic: J = 0 at z_top */
    vb_profile_init(&d.prof, nodes, MICRO_PROFILE_NODES);
    if (vb_solve(&d.p, &r, &d.prof) != VB_OK) {
        printf("  (micro: the default bed did not solve; skipped)\n");
        return;
    }
    d.eta0 = r.eta0;
    d.T0 = r.T0;
    d.dT0 = r.dT0;
    for (law = 0; law < VB_FLUX_COUNT; ++law) {
        vb_params q = d.p;
        q.flux = (vb_flux_law)law;
        vb_model_init(&d.model[law], &q);
    }
    rec_n = 0;
    n_steps = micro_integrate(&d.model[0], d.eta0, d.T0, d.dT0, 1, NULL);
    if (n_steps < MICRO_NSTATE) {
        printf("  (micro: too few steps recorded; skipped)\n");
        return;
    }
    for (i = 0; i < MICRO_NSTATE; ++i) {
        const vb_dense_step *s = &rec_steps[(long)i * (rec_n < MICRO_MAXSTEP ? rec_n : MICRO_MAXSTEP) / MICRO_NSTATE];
        d.steps[i] = *s;
        d.z[i] = s->t;
        for (k = 0; k < VB_NSTATE; ++k) d.y[i][k] = s->c[0][k];
        d.T[i] = 0.5 + 7.5 * i / (MICRO_NSTATE - 1.0);
    }

    printf("\nMicrobenchmarks (default bed V* = 1.142, rtol 1e-8; median of %d batches of >= %.0f ms)\n", batches,
           MICRO_BATCH_S * 1e3);
    fprintf(csv, "name,unit,value,ops_per_batch,batches\n");
    for (law = 0; law < VB_FLUX_COUNT; ++law) { /* rows rhs_<law>, the header's word with '-' as '_' */
        char name[64], *c;
        snprintf(name, sizeof name, "rhs_%s", vb_choice_name(VB_CHOICE_FLUX, law));
        for (c = name; *c; ++c)
            if (*c == '-') *c = '_';
        ns = micro_time(k_rhs, &d, law, batches, &ops);
        micro_row(csv, name, "ns/eval", ns, ops, batches, "vb_rhs, 64 states along the profile");
    }

    /* Dormand-Prince steps: whole integrations, ns per accepted step */
    {
        double t[64], t0;
        int b, nb = batches;
        long steps = 0, rhs = 0;
        vb_shot sh;
        for (b = 0; b < nb; ++b) {
            int rep, nrep = 4;
            t0 = bench_now();
            for (rep = 0; rep < nrep; ++rep) steps = micro_integrate(&d.model[0], d.eta0, d.T0, d.dT0, 0, &rhs);
            t[b] = (bench_now() - t0) / (double)(nrep * steps) * 1e9;
        }
        ns = bench_median(t, nb);
        snprintf(note, sizeof note, "vb_dopri5 wrapper, no events: %ld steps, %.2f RHS/step, %.0f ns/RHS incl.",
                 steps, (double)rhs / steps, ns * steps / rhs);
        micro_row(csv, "dopri5_step", "ns/step", ns, steps, nb, note);
        for (b = 0; b < nb; ++b) {
            int rep, nrep = 4;
            t0 = bench_now();
            for (rep = 0; rep < nrep; ++rep) vb_shoot(&d.model[0], d.eta0, d.T0, &sh, NULL);
            t[b] = (bench_now() - t0) / (double)(nrep * sh.n_steps) * 1e9;
        }
        ns = bench_median(t, nb);
        snprintf(note, sizeof note, "vb_shoot (2 terminal events): %ld steps, %ld RHS", sh.n_steps, sh.n_rhs);
        micro_row(csv, "shoot_step", "ns/step", ns, sh.n_steps, nb, note);
        bench_sink = sh.J_end;
        n_rhs = rhs;
    }
    ns = micro_time(k_dense, &d, 0, batches, &ops);
    micro_row(csv, "dense_eval", "ns/eval", ns, ops, batches, "vb_dense_eval, one component");
    ns = micro_time(k_profile, &d, 0, batches, &ops);
    snprintf(note, sizeof note, "vb_profile_eval, eta and T, %d nodes (binary search)", d.prof.count);
    micro_row(csv, "profile_eval", "ns/eval", ns, ops, batches, note);
    for (i = 0; i < 3; ++i) {
        ns = micro_time(k_ie, &d, i, batches, &ops);
        micro_row(csv, ie_name[i], "ns/eval", ns, ops, batches, "T* in [0.5, 8], V* 1.142, e_b 0.91");
    }

    /* the GSL steppers on the same shot, for scale */
    for (k = 0; k < PEER_N; ++k) {
        peer *P = peer_new(&d.p, k);
        double t[64], t0;
        int b, nb = quick ? 3 : 7;
        long steps = 0, rhs = 0;
        if (!P) continue;
        for (b = 0; b < nb; ++b) {
            steps = rhs = 0;
            t0 = bench_now();
            peer_shoot_once(P, d.p.rtol, d.eta0, d.T0, &steps, &rhs);
            t[b] = (bench_now() - t0) / (double)steps * 1e9;
        }
        ns = bench_median(t, nb);
        snprintf(note, sizeof note, "same shot, tol 1e-8: %ld steps, %.2f RHS/step", steps, (double)rhs / steps);
        micro_row(csv, k == PEER_RKF45 ? "gsl_rkf45_step" : "gsl_rk8pd_step", "ns/step", ns, steps, nb, note);
        peer_free(P);
    }
    (void)n_rhs;
}
