/* DOPRI5 against DOP853 in vibrobed's shots and solves (bench_dop853, called from main.c).
   1. Single shots at a converged solution (eta0*, T0* of a solve at 1e-12): DOPRI5 at rtol, DOP853 at the
      shot tolerance rtol and at the library's mapped one (a quarter of rtol), against a DOP853 shot at 1e-14 with
      the same rtol for the model's own choices (the open cell's hand-over): the largest relative error of J_end
      (per J0) and of M0, M1, M2, and the RHS of each. The mapping holds where "853 map / 5" stays <= 1. Every
      shot is vb_shoot_at's, the library's shot with the integrator and its tolerance chosen here.
   2. Whole solves at rtol 1e-6 ... 1e-10, DOPRI5 only ("before": vb_params.integrator = VB_INTEGRATOR_DOPRI5)
      and as shipped ("after", auto): RHS and median ms per solve, the true errors of z_m*, T_m* against a
      solve at 1e-12, the estimates err_zm, err_Tm and whether they bound the true error. */
#include "bench.h"

#include <math.h>
#include <string.h>

/* vb_integrator's documented switch (vibrobed.h): auto runs DOP853 for shots at rtol <= 3e-7, at a quarter
   of rtol. The tables' headings state it; d853_switch_holds checks that the library still does so. */
#define D853_BELOW 3e-7
#define D853_FACTOR 0.25

typedef struct d853_bed {
    const char *name;
    vb_params p;
} d853_bed;

static int d853_beds(d853_bed *b)
{
    vb_params p0 = vb_params_default();
    int n = 0;
#define D853_BED(nm, set)                                                                                       \
    do {                                                                                                        \
        vb_params *q = &b[n].p;                                                                                 \
        b[n].name = nm;                                                                                         \
        *q = p0;                                                                                                \
        set;                                                                                                    \
        ++n;                                                                                                    \
    } while (0)
    D853_BED("T1 V0.740", q->V = 0.74);
    D853_BED("T1 V1.142", q->V = 1.142);
    D853_BED("T1 V1.544", q->V = 1.544);
    D853_BED("dense N1400", q->N = 1400);
    D853_BED("R70 N2000 V3.4", (q->R = 70, q->N = 2000, q->V = 3.4));
    D853_BED("Jenkins", q->flux = VB_FLUX_JENKINS);
    D853_BED("Fourier", q->flux = VB_FLUX_FOURIER);
    D853_BED("lid z50", (q->z_top = 50, q->lid = 1, q->e_lid = 1.0));
#undef D853_BED
    return n;
}

static double shot_err(const vb_shot *a, const vb_shot *ref)
{
    double e = fabs(a->J_end - ref->J_end) / fabs(ref->J0);
    int i;
    for (i = VB_M0; i <= VB_M2; ++i) {
        double d = fabs(a->y_end[i] - ref->y_end[i]) / fabs(ref->y_end[i]);
        if (d > e) e = d;
    }
    return e;
}

/* one shot at model rtol rtol, by DOP853 (use853) or DOPRI5, at tolerance itol (0: the library's own) */
static void d853_shot(vb_model *m, double rtol, int use853, double itol, double eta0, double T0, vb_shot *sh)
{
    m->p.rtol = rtol;
    vb_shoot_at(m, use853 ? VB_INTEGRATOR_DOP853 : VB_INTEGRATOR_DOPRI5, itol, eta0, T0, sh, NULL);
}

static int d853_same(const vb_shot *a, const vb_shot *b)
{
    return a->status == b->status && a->n_rhs == b->n_rhs && a->J_end == b->J_end;
}

/* Does m's auto integrator follow the documented switch? At D853_BELOW its shot is DOP853's at D853_FACTOR
   of rtol, just above DOPRI5's at rtol. */
static int d853_switch_holds(vb_model *m, double eta0, double T0)
{
    vb_shot a, b;
    int ok;
    m->p.rtol = D853_BELOW;
    vb_shoot_at(m, VB_INTEGRATOR_AUTO, 0.0, eta0, T0, &a, NULL);
    d853_shot(m, D853_BELOW, 1, D853_FACTOR * D853_BELOW, eta0, T0, &b);
    ok = d853_same(&a, &b);
    m->p.rtol = 1.01 * D853_BELOW;
    vb_shoot_at(m, VB_INTEGRATOR_AUTO, 0.0, eta0, T0, &a, NULL);
    d853_shot(m, 1.01 * D853_BELOW, 0, 1.01 * D853_BELOW, eta0, T0, &b);
    return ok && d853_same(&a, &b);
}

typedef struct d853_ctx {
    vb_params p;
    vb_integrator integrator;
} d853_ctx;

static void d853_solve_fn(void *ctx, bench_solve *out)
{
    d853_ctx *c = (d853_ctx *)ctx;
    vb_result r;
    vb_params p = c->p;
    p.integrator = c->integrator;
    memset(out, 0, sizeof *out);
    out->status = vb_solve(&p, &r, NULL);
    out->zm = r.zm;
    out->Tm = r.Tm;
    out->err_zm = r.err_zm;
    out->err_Tm = r.err_Tm;
    out->n_rhs = r.work.n_rhs;
    out->n_shots = r.work.n_shots;
}

void bench_dop853(int quick)
{
    static const double shot_tols[] = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11};
    static const double solve_tols[] = {1e-6, 3e-7, 1e-7, 1e-8, 1e-10};
    const double shipped = D853_BELOW, factor = D853_FACTOR;
    d853_bed beds[8];
    int nb = d853_beds(beds), b, k, w, switch_holds = 1;
    double worst_map = 0.0, lr = 0.0, lt = 0.0;
    int n_log = 0, bounded = 0, points = 0;
    printf("\nDOPRI5 / DOP853 (bench/dop853.c): shots at the solution, DOP853 from rtol <= %.0e at tol %.2g rtol\n",
           shipped, factor);
    for (b = 0; b < nb; ++b) {
        vb_model m;
        vb_result ref;
        vb_params p = beds[b].p;
        p.rtol = 1e-12;
        if (vb_solve(&p, &ref, NULL) != VB_OK || vb_model_init(&m, &p) != VB_OK) {
            printf("  %s: reference solve failed\n", beds[b].name);
            continue;
        }
        switch_holds &= d853_switch_holds(&m, ref.eta0, ref.T0);
        printf("  %-15s eta0* %.6g T0* %.6g\n", beds[b].name, ref.eta0, ref.T0);
        printf("    rtol  | DOPRI5 err  RHS | DOP853 at rtol  RHS | DOP853 mapped  RHS | 853 map / 5\n");
        for (k = 0; k < (int)(sizeof shot_tols / sizeof shot_tols[0]); ++k) {
            double r = shot_tols[k], e5, e1, em;
            vb_shot sr, s5, s1, sm;
            d853_shot(&m, r, 1, 1e-14, ref.eta0, ref.T0, &sr);
            d853_shot(&m, r, 0, r, ref.eta0, ref.T0, &s5);
            d853_shot(&m, r, 1, r, ref.eta0, ref.T0, &s1);
            d853_shot(&m, r, 1, 0.0, ref.eta0, ref.T0, &sm); /* the library's own mapping */
            e5 = shot_err(&s5, &sr);
            e1 = shot_err(&s1, &sr);
            em = shot_err(&sm, &sr);
            if (r <= 1e-6 && em / e5 > worst_map) worst_map = em / e5;
            printf("    %.0e | %.2e %5ld | %.2e   %5ld | %.2e  %5ld | %5.2f\n", r, e5, s5.n_rhs, e1, s1.n_rhs, em,
                   sm.n_rhs, em / e5);
        }
    }
    printf("  worst (DOP853 mapped)/(DOPRI5) shot error for rtol <= 1e-6: %.2f\n", worst_map);
    if (!switch_holds)
        printf("  NOTE: the library's auto switch is no longer DOP853 from rtol <= %.0e at %.2g rtol: the headings "
               "above are stale (bench/dop853.c, D853_BELOW and D853_FACTOR)\n", shipped, factor);

    printf("\n  solves: before = DOPRI5 only, after = as shipped; errors against a solve at 1e-12 (as shipped;"
           " |shipped - DOPRI5-only| at 1e-12 shown as ref diff)\n");
    for (b = 0; b < nb; ++b) {
        d853_ctx c;
        bench_solve ref, ref5;
        c.p = beds[b].p;
        c.p.rtol = 1e-12;
        c.integrator = VB_INTEGRATOR_AUTO;
        d853_solve_fn(&c, &ref);
        c.integrator = VB_INTEGRATOR_DOPRI5;
        d853_solve_fn(&c, &ref5);
        if (ref.status != VB_OK || ref5.status != VB_OK) {
            printf("  %s: reference solve failed\n", beds[b].name);
            continue;
        }
        printf("  %-15s ref z_m* %.12f T_m* %.12f (ref diff %.1e %.1e)\n", beds[b].name, ref.zm, ref.Tm,
               fabs(ref.zm - ref5.zm) / ref.zm, fabs(ref.Tm - ref5.Tm) / ref.Tm);
        printf("    rtol  |        | RHS    shots  ms      | err z_m*  err T_m* | err_zm   err_Tm   bound\n");
        for (k = 0; k < (int)(sizeof solve_tols / sizeof solve_tols[0]); ++k) {
            double ms[2];
            long rhs[2];
            c.p.rtol = solve_tols[k];
            for (w = 0; w < 2; ++w) {
                bench_solve out;
                int reps, ok;
                double ez, eT;
                c.integrator = w == 0 ? VB_INTEGRATOR_DOPRI5 : VB_INTEGRATOR_AUTO;
                ms[w] = 1e3 * bench_time_solve(d853_solve_fn, &c, &out, quick ? 0.01 : 0.05, 3, 200, &reps);
                rhs[w] = out.n_rhs;
                ez = fabs(out.zm - ref.zm);
                eT = fabs(out.Tm - ref.Tm);
                ok = out.status == VB_OK && ez <= out.err_zm && eT <= out.err_Tm;
                if (w == 1) {
                    bounded += ok;
                    ++points;
                }
                printf("    %.0e | %-6s | %6ld %4ld %8.3f | %.2e  %.2e | %.2e %.2e %s%s\n", solve_tols[k],
                       w == 0 ? "before" : "after", out.n_rhs, out.n_shots, ms[w], ez / ref.zm, eT / ref.Tm,
                       out.err_zm, out.err_Tm, ok ? "yes" : "NO", out.status == VB_OK ? "" : " (failed)");
            }
            printf("    %.0e | ratio  | %6.2f      %8.2f |\n", solve_tols[k], (double)rhs[1] / (double)rhs[0],
                   ms[1] / ms[0]);
            if (solve_tols[k] <= 1e-8) {
                lr += log((double)rhs[1] / (double)rhs[0]);
                lt += log(ms[1] / ms[0]);
                ++n_log;
            }
        }
    }
    printf("  ==> DOP853: after/before at rtol 1e-8 and 1e-10, geometric mean over the beds: %.2fx RHS, %.2fx time;"
           " estimates bound the true error at %d of %d points\n",
           n_log ? exp(lr / n_log) : 0.0, n_log ? exp(lt / n_log) : 0.0, bounded, points);
}
