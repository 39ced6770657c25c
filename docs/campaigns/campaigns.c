/* The random campaigns of docs/robustness.md section 7, one program: `campaigns MODE COUNT SEED`.

   cold      small cells with Fourier's laws and the Kumaran or Richman input, where genuine solutions cool
             far below T0*: each bed at a random share of its capacity; prints the bed, the status, the
             solution's base state, z_m* and min T* / T0* on its profile (cold tops go to the independent check)
   capacity  dense beds of every law and input: the capacity from a refusal, then solves at 0.95 ... 1.05 of
             it (statuses, N_max, its kind and error, shots and milliseconds)
   sides     capacity's test on dense Fourier beds (with and without g0) at low V*, high e and wide cells,
             where colder solutions hugging eta = 1/4 fold on side branches below the main branch's capacity
   errors    open cells of every law: rtol 1e-6, 1e-8 and 1e-10 against a 1e-12 reference (true errors, estimates)
   time      the worst case in time: beds drawn over the whole accepted domain (every law, input, equation of
             state, top, lid, integrator, second-solution setting; N 1e-3..1e6, R* 0.51..1e6, V* 1e-4..1e4,
             restitutions anywhere in (0, 1], rtol 1e-13..0.1), each solved once and, one in four, as a target
             (vb_solve_target on z_m* or T_m*); prints the thread CPU time, status, shots and RHS of each
   gate      the bit-for-bit gate of a restructuring: COUNT beds of every law, input, top and lid (a milder box
             than time's, so most solve), each solved with a profile and, one in four, as a target; prints
             every field of the result in %a and a checksum of the profile's nodes: two builds that agree
             on this output compute the same numbers

   Beds are drawn by a fixed generator from SEED, so a run is reproducible. The side wall's loss law is drawn
   (in capacity, errors, time and gate) from a second generator of its own, so every other draw is the one of
   builds from before the choice existed, and a bed drawn with the paper's (2.22) prints the line it printed
   then; other laws add "wall WORD" to the bed's line. A fifth argument paper-walls keeps every bed on (2.22):
   `campaigns gate COUNT SEED paper-walls` is then byte for byte the gate of such an older build. (In errors, a
   law that changes whether a bed has a capacity changes whether that bed draws its N, and so the draws of the
   beds after it.) cold keeps (2.22): its tops go to validate/independent_shot.py, which has only (2.22).
   Build with cc -std=c99 -O2 -I. docs/campaigns/campaigns.c -lm (docs/campaigns/run.sh does it all). */
#define _POSIX_C_SOURCE 199309L
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <time.h>

static vb_profile_node nodes[VB_MAX_STEPS];
static unsigned long long rng = 1;
static unsigned long long rng_wall = 1; /* the wall laws' own stream (see the top) */
static int paper_walls = 0;             /* 1: every bed on the paper's (2.22) */
/* the laws' words, from the header's lists */
#define VB_WORD(name, value, word, what) word,
static const char *const FLUX[] = {VB_FLUX_LAW_LIST(VB_WORD)};
static const char *const INPUT[] = {VB_ENERGY_INPUT_LIST(VB_WORD)};
static const char *const TOP[] = {VB_TOP_LIST(VB_WORD)};
static const char *const WALL[] = {VB_WALL_LOSS_LIST(VB_WORD)};
#undef VB_WORD

static double urand(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0;
}
static double log_uniform(double a, double b) { return exp(log(a) + urand() * (log(b) - log(a))); }
/* A wall law for the next bed, uniform over the list, from its own stream. */
static vb_wall_loss draw_wall(void)
{
    rng_wall = rng_wall * 6364136223846793005ULL + 1442695040888963407ULL;
    if (paper_walls) return VB_WALL_PAPER;
    return (vb_wall_loss)(int)((double)(rng_wall >> 11) / 9007199254740992.0 * VB_WALL_LOSS_COUNT);
}
/* " wall WORD" for a bed off the paper's law, nothing for (2.22): its lines are those of older builds */
static void print_wall(const vb_params *p)
{
    if (p->wall_loss != VB_WALL_PAPER) printf(" wall %s", WALL[p->wall_loss]);
}
static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
}

static void print_bed(const vb_params *p)
{
    printf("%s %s eos %d R %.9g V %.9g e %.9g ew %.9g eb %.9g ztop %g", FLUX[p->flux], INPUT[p->input], (int)p->eos, p->R, p->V,
           p->e, p->e_w, p->e_b, p->z_top);
    print_wall(p);
}

/* The bed's capacity: a refusal above the a-priori bound names the bound; below it, the fold. 0: none. */
static double capacity(vb_params p, int *kind)
{
    vb_result r;
    int st;
    p.N = 1e12;
    st = vb_solve(&p, &r, NULL);
    *kind = r.N_max_kind;
    if (st == VB_ERR_TOO_DENSE && r.N_max_kind == VB_CAPACITY_FOLD) return r.N_max;
    if (!(r.N_max > 0.0)) return 0.0;
    p.N = fmin(0.99 * r.N_max, 1e7);
    st = vb_solve(&p, &r, NULL);
    *kind = r.N_max_kind;
    return st == VB_ERR_TOO_DENSE && r.N_max_kind == VB_CAPACITY_FOLD ? r.N_max : 0.0;
}

static void cold(int n)
{
    int b, k;
    for (b = 0; b < n; ++b) {
        vb_params p = vb_params_default();
        vb_result r;
        vb_profile prof;
        double cap, minT = 1e300;
        int kind, st;
        p.flux = urand() < 0.5 ? VB_FLUX_FOURIER : VB_FLUX_FOURIER_NOG0;
        p.input = urand() < 0.5 ? VB_INPUT_KUMARAN : (urand() < 0.6 ? VB_INPUT_RICHMAN : VB_INPUT_WARR_HUNTLEY);
        p.R = log_uniform(2, 12);
        p.V = log_uniform(0.5, 5);
        p.e = 0.6 + 0.4 * urand();
        p.e_w = 0.4 + 0.6 * urand();
        p.e_b = 0.6 + 0.4 * urand();
        p.z_top = urand() < 0.5 ? VB_ZTOP_PAPER : VB_ZTOP_OPEN;
        p.second_check = VB_SECOND_NEVER;
        cap = capacity(p, &kind);
        if (!(cap > 0.0)) continue;
        p.N = cap * (urand() < 0.3 ? 0.95 + 0.05 * urand() : 0.3 + 0.7 * urand());
        vb_profile_init(&prof, nodes, VB_MAX_STEPS);
        st = vb_solve(&p, &r, &prof);
        if (st == VB_OK)
            for (k = 0; k < prof.count; ++k) minT = fmin(minT, prof.nodes[k].c[0][VB_T] / r.T0);
        print_bed(&p);
        printf(" N %.12g cap %.9g status %s eta0 %.17g T0 %.17g zm %.12g minT %.4e\n", p.N, cap, vb_status_name(st), r.eta0, r.T0,
               r.zm, st == VB_OK ? minT : 0.0);
        fflush(stdout);
    }
}

/* capacity, or (sides) the dense Fourier beds whose colder side branches fold below the main branch's
   capacity: V* 0.2-0.6, e 0.9-1, R* 4-20, e_b 0.4-1, solved from 0.9 to 1.2 of the capacity */
static void capacity_campaign(int n, int sides)
{
    static const double f_all[] = {0.95, 0.98, 0.99, 0.995, 0.999, 0.9999, 1.0001, 1.001, 1.005, 1.01, 1.02, 1.05};
    static const double f_sides[] = {0.9, 0.97, 0.99, 0.999, 1.001, 1.01, 1.05, 1.1, 1.2};
    const double *f = sides ? f_sides : f_all;
    const int nf = sides ? 9 : 12;
    int b, k;
    for (b = 0; b < n; ++b) {
        vb_params p = vb_params_default();
        double cap;
        int kind;
        p.flux = sides ? (urand() < 0.5 ? VB_FLUX_FOURIER : VB_FLUX_FOURIER_NOG0) : (vb_flux_law)(int)(urand() * VB_FLUX_COUNT);
        p.input = (vb_energy_input)(int)(urand() * VB_INPUT_WH_TABLE); /* the closed forms */
        p.eos = urand() < 0.8 ? VB_EOS_CARNAHAN_STARLING : VB_EOS_IDEAL;
        p.R = sides ? log_uniform(4, 20) : log_uniform(2, 30);
        p.V = sides ? log_uniform(0.2, 0.6) : log_uniform(0.5, 4);
        p.e = sides ? 0.9 + 0.0999 * urand() : 0.6 + 0.39 * urand();
        p.e_w = 0.4 + 0.6 * urand();
        p.e_b = sides ? 0.4 + 0.6 * urand() : 0.6 + 0.4 * urand();
        p.z_top = urand() < 0.5 ? VB_ZTOP_PAPER : VB_ZTOP_OPEN;
        p.second_check = VB_SECOND_NEVER;
        if ((p.flux == VB_FLUX_BREY || p.flux == VB_FLUX_GARZO_DUFTY) && p.e < 0.7) /* Brey's dilute tail: */
            p.e = 0.7 + 0.29 * urand();                                                /* an open cell's limit exists */
        p.wall_loss = draw_wall();
        cap = capacity(p, &kind);
        printf("BED %d ", b);
        print_bed(&p);
        printf(" cap %.12g\n", cap);
        if (!(cap > 0.0)) continue;
        for (k = 0; k < nf; ++k) {
            vb_result r;
            double t0 = cpu_ms(); /* thread CPU time: the campaigns run side by side on the cores */
            int st;
            p.N = cap * f[k];
            st = vb_solve(&p, &r, NULL);
            printf("  f %.4f N %.12g status %s N_max %.12g err %.4g kind %d shots %ld ms %.3f\n", f[k], p.N, vb_status_name(st),
                   r.N_max, r.err_N_max, r.N_max_kind, r.work.n_shots, cpu_ms() - t0);
        }
        fflush(stdout);
    }
}

static void errors(int n)
{
    static const double rtols[] = {1e-6, 1e-8, 1e-10};
    int b, k;
    for (b = 0; b < n; ++b) {
        vb_params p = vb_params_default();
        vb_result r[3], ref;
        double cap;
        int kind, ok = 1;
        p.flux = (vb_flux_law)(int)(urand() * VB_FLUX_COUNT);
        p.input = (vb_energy_input)(int)(urand() * VB_INPUT_WH_TABLE); /* the closed forms */
        p.R = log_uniform(2, 30);
        p.V = log_uniform(0.5, 5);
        p.e = 0.6 + 0.4 * urand();
        p.e_w = 0.4 + 0.6 * urand();
        p.e_b = 0.6 + 0.4 * urand();
        p.second_check = VB_SECOND_NEVER;
        p.wall_loss = draw_wall();
        cap = capacity(p, &kind);
        if (!(cap > 0.0)) continue;
        p.N = cap * (0.1 + 0.89 * urand());
        p.rtol = 1e-12;
        if (vb_solve(&p, &ref, NULL) != VB_OK) continue;
        for (k = 0; k < 3 && ok; ++k) {
            p.rtol = rtols[k];
            ok = vb_solve(&p, &r[k], NULL) == VB_OK;
        }
        if (!ok) continue;
        print_bed(&p);
        printf(" N %.9g zm %.12g Tm %.12g refwarn %d referr %.4e %.4e warn %d %d %d branch %d %d %d %d", p.N, ref.zm, ref.Tm,
               ref.warnings, ref.err_zm, ref.err_Tm, r[0].warnings, r[1].warnings, r[2].warnings, r[0].branch, r[1].branch,
               r[2].branch, ref.branch);
        for (k = 0; k < 3; ++k)
            printf(" | %g %.4e %.4e %.4e %.4e", rtols[k], fabs(r[k].zm - ref.zm), r[k].err_zm, fabs(r[k].Tm - ref.Tm), r[k].err_Tm);
        printf("\n");
        fflush(stdout);
    }
}

/* A restitution anywhere in (0, 1], half of them within 1e-6..0.3 of 1, some exactly 1 */
static double restitution(void)
{
    double u = urand();
    if (u < 0.1) return 1.0;
    if (u < 0.55) return 1.0 - log_uniform(1e-6, 0.3);
    return fmax(1e-3, urand());
}

static void time_campaign(int n)
{
    static vb_ie_table tabs[2][4];
    static const double tab_eb[4] = {0.91, 0.5, 1.0, 0.999999};
    int b, k, j;
    for (k = 0; k < 2; ++k)
        for (j = 0; j < 4; ++j)
            if (vb_ie_table_init(&tabs[k][j], k ? VB_IE_SINE : VB_IE_WARR_HUNTLEY, tab_eb[j]) != VB_OK) return;
    for (b = 0; b < n; ++b) {
        vb_params p = vb_params_default(), q;
        vb_result r;
        double t0, ms, u;
        int st;
        p.flux = (vb_flux_law)(int)(urand() * VB_FLUX_COUNT);
        p.input = (vb_energy_input)(int)(urand() * VB_INPUT_COUNT);
        p.eos = urand() < 0.8 ? VB_EOS_CARNAHAN_STARLING : VB_EOS_IDEAL;
        p.top = (vb_top)(int)(urand() * VB_TOP_COUNT);
        p.N = log_uniform(1e-3, 1e6);
        p.R = urand() < 0.9 ? log_uniform(0.51, 1e3) : log_uniform(1e3, 1e6);
        p.V = urand() < 0.8 ? log_uniform(0.05, 50) : log_uniform(1e-4, 1e4);
        p.e = restitution();
        p.e_w = restitution();
        p.e_b = restitution();
        if (p.input == VB_INPUT_WH_TABLE || p.input == VB_INPUT_SINE) {
            j = (int)(urand() * 4);
            p.e_b = tab_eb[j];
            p.ie_table = &tabs[p.input == VB_INPUT_SINE][j];
        }
        u = urand();
        if (u < 0.35) p.z_top = VB_ZTOP_OPEN;
        else if (u < 0.55) p.z_top = VB_ZTOP_PAPER;
        else {
            p.z_top = log_uniform(1.0, 1e3);
            p.lid = 1;
            if (urand() < 0.7) p.e_lid = restitution();
        }
        p.rtol = urand() < 0.5 ? 1e-8 : log_uniform(1e-13, 0.099);
        p.integrator = (vb_integrator)(int)(urand() * VB_INTEGRATOR_COUNT);
        p.second_check = (vb_second_check)((int)(urand() * 3) - 1);
        p.branch = urand() < 0.8 ? VB_BRANCH_LOOSE : VB_BRANCH_DENSE;
        p.wall_loss = draw_wall();
        t0 = cpu_ms();
        st = vb_solve(&p, &r, NULL);
        ms = cpu_ms() - t0;
        printf("SOLVE %d", b);
        print_wall(&p);
        printf(" %s %s eos %d top %s N %.9g R %.9g V %.9g e %.9g ew %.9g eb %.9g ztop %.6g lid %d elid %.6g rtol %.3g "
               "integ %d second %d branch %d status %s shots %ld rhs %ld ms %.3f\n",
               FLUX[p.flux], INPUT[p.input], (int)p.eos, TOP[p.top], p.N, p.R, p.V, p.e, p.e_w, p.e_b, p.z_top, p.lid,
               p.e_lid, p.rtol, (int)p.integrator, (int)p.second_check, (int)p.branch, vb_status_name(st), r.work.n_shots,
               r.work.n_rhs, ms);
        if (urand() < 0.25) { /* the same bed as a target: a height or temperature within or beyond reach */
            vb_target_kind what = urand() < 0.7 ? VB_TARGET_ZM : VB_TARGET_TM;
            double target = st == VB_OK ? (what == VB_TARGET_ZM ? r.zm : r.Tm) * log_uniform(0.3, 3.0) : log_uniform(0.5, 1e3);
            t0 = cpu_ms();
            st = vb_solve_target(&p, what, target, 0.0, &q, &r);
            ms = cpu_ms() - t0;
            printf("TARGET %d", b);
            print_wall(&p);
            printf(" %s %.9g status %s shots %ld rhs %ld ms %.3f\n", what == VB_TARGET_ZM ? "zm" : "Tm", target,
                   vb_status_name(st), r.work.n_shots, r.work.n_rhs, ms);
        }
        fflush(stdout);
    }
}

static unsigned long long fnv(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
    return h;
}

static void print_result_bits(const vb_result *r)
{
    const double v[] = {r->eta0, r->T0, r->dT0, r->zm, r->Tm, r->N, r->J0, r->ie, r->flux_residual, r->number_residual,
                        r->zc, r->fail_z, r->err_zm, r->err_Tm, r->jac[0][0], r->jac[0][1], r->jac[1][0], r->jac[1][1],
                        r->eta_max, r->second_eta0, r->second_T0, r->second_zm, r->second_Tm, r->second_eta_max,
                        r->top_weight, r->z_tail, r->trunc_zm, r->trunc_Tm, r->N_max, r->err_N_max, r->fold_eta0,
                        r->fold_T0, r->kn_v_base, r->kn_r_base, r->kn_v_zm, r->kn_r_zm, r->mfp_base, r->z_kn,
                        r->collisionless_share, r->lid_loss};
    size_t i;
    printf(" st %d w %d br %d sec %d pos %d hz %d kind %d outer %d shots %ld rhs %ld steps %ld rej %ld last %ld %ld |",
           r->status, r->warnings, r->branch, r->second_solution, r->second_possible, r->has_zc, r->N_max_kind, r->n_outer,
           r->work.n_shots, r->work.n_rhs, r->work.n_steps, r->work.n_rejected, r->n_rhs_last, r->n_steps_last);
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) printf(" %a", v[i]);
}

static void gate(int n)
{
    static vb_ie_table tabs[2];
    int b;
    if (vb_ie_table_init(&tabs[0], VB_IE_WARR_HUNTLEY, 0.91) != VB_OK || vb_ie_table_init(&tabs[1], VB_IE_SINE, 0.91) != VB_OK)
        return;
    for (b = 0; b < n; ++b) {
        vb_params p = vb_params_default(), q;
        vb_result r;
        vb_profile prof;
        unsigned long long h = 14695981039346656037ULL;
        double u = urand();
        int k, st;
        p.flux = (vb_flux_law)(int)(urand() * VB_FLUX_COUNT);
        p.input = (vb_energy_input)(int)(urand() * VB_INPUT_COUNT);
        p.eos = urand() < 0.8 ? VB_EOS_CARNAHAN_STARLING : VB_EOS_IDEAL;
        p.top = urand() < 0.7 ? VB_TOP_HYDRO : (vb_top)(1 + (int)(urand() * 2));
        p.R = log_uniform(2, 100);
        p.N = p.R * p.R * log_uniform(0.05, 6);
        p.V = log_uniform(0.4, 10);
        p.e = 0.6 + 0.4 * urand();
        p.e_w = 0.4 + 0.6 * urand();
        p.e_b = 0.6 + 0.4 * urand();
        if (p.input == VB_INPUT_WH_TABLE || p.input == VB_INPUT_SINE) {
            p.e_b = 0.91;
            p.ie_table = &tabs[p.input == VB_INPUT_SINE];
        }
        if (u < 0.4) p.z_top = VB_ZTOP_OPEN;
        else if (u < 0.7) p.z_top = VB_ZTOP_PAPER;
        else {
            p.z_top = log_uniform(5, 200);
            p.lid = 1;
            if (urand() < 0.5) p.e_lid = 0.5 + 0.5 * urand();
        }
        p.rtol = log_uniform(1e-11, 1e-4);
        p.integrator = (vb_integrator)(int)(urand() * VB_INTEGRATOR_COUNT);
        p.second_check = (vb_second_check)((int)(urand() * 3) - 1);
        p.wall_loss = draw_wall();
        vb_profile_init(&prof, nodes, VB_MAX_STEPS);
        st = vb_solve(&p, &r, &prof);
        printf("GATE %d", b);
        print_wall(&p);
        print_result_bits(&r);
        if (st == VB_OK) {
            for (k = 0; k < prof.count; ++k) h = fnv(h, &prof.nodes[k], sizeof prof.nodes[k]);
            printf(" prof %d %llx", prof.count, h);
        }
        printf("\n");
        if (urand() < 0.25) {
            double target = st == VB_OK ? r.zm * log_uniform(0.7, 1.4) : log_uniform(2, 20);
            st = vb_solve_target(&p, VB_TARGET_ZM, target, 0.0, &q, &r);
            printf("GATE-TARGET %d", b);
            print_wall(&p);
            printf(" V %a", q.V);
            print_result_bits(&r);
            printf("\n");
        }
        fflush(stdout);
    }
}

int main(int argc, char **argv)
{
    int n;
    if (argc != 4 && !(argc == 5 && !strcmp(argv[4], "paper-walls"))) {
        fprintf(stderr, "usage: campaigns cold|capacity|sides|errors|time|gate COUNT SEED [paper-walls]\n");
        return 2;
    }
    n = atoi(argv[2]);
    rng = strtoull(argv[3], NULL, 10);
    rng_wall = rng ^ 0x9E3779B97F4A7C15ULL;
    paper_walls = argc == 5;
    if (!strcmp(argv[1], "cold")) cold(n);
    else if (!strcmp(argv[1], "capacity")) capacity_campaign(n, 0);
    else if (!strcmp(argv[1], "sides")) capacity_campaign(n, 1);
    else if (!strcmp(argv[1], "errors")) errors(n);
    else if (!strcmp(argv[1], "time")) time_campaign(n);
    else if (!strcmp(argv[1], "gate")) gate(n);
    else return 2;
    return 0;
}
