/* build/bench/bench [OUTDIR] [--quick] [--dop853 (that section alone)]: vibrobed's speed against its error, and the GSL peer, in one run.

   1. microbenchmarks (bench/micro.c)                                      -> OUTDIR/micro.csv
   2. work-precision of vb_solve for the Table 1 beds and a dense bed, rtol 1e-3 .. 1e-12, errors against a
      solve at the tightest rtol that succeeds (1e-13 if it does), cold and warm-started,
      with the solver's own error estimate checked against the true error  -> OUTDIR/workprecision.csv
   3. the GSL peer (bench/gsl_peer.c), rkf45 and rk8pd, tol 1e-2 .. 1e-10, same reference (same CSV)
   4. time at equal error 1e-6, 1e-8, 1e-10, GSL / vibrobed                -> OUTDIR/speedratio.csv
   5. DOPRI5 against DOP853 in shots and solves (bench/dop853.c)
   6. data and gnuplot script of the work-precision picture -> OUTDIR/workprecision.dat, workprecision.gp
      (mk/bench.mk renders OUTDIR/workprecision.png when gnuplot is available)
   Times are medians of repeated solves (>= 50 ms per point, >= 5 solves unless one solve takes >= 150 ms). */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_version.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ---------------------------------------------------------------------------------------------- */
typedef struct bench_case {
    const char *name;
    double N, R, V;
} bench_case;

static const bench_case cases[] = {
    {"V0.740", 700, 14, 0.740},
    {"V1.142", 700, 14, 1.142},
    {"V1.544", 700, 14, 1.544},
    {"dense-N1400", 1400, 14, 1.142},
};
#define N_CASES ((int)(sizeof cases / sizeof cases[0]))
#define PLOT_CASE 1 /* the V* = 1.142 bed */

enum { M_VB = 0, M_RKF45 = 1, M_RK8PD = 2, N_METHODS = 3 };
static const char *const method_name[N_METHODS] = {"vibrobed", "gsl-rkf45", "gsl-rk8pd"};

typedef struct wp_row {
    int method, icase;
    double rtol;
    bench_solve s;
    double t, rel_zm, rel_Tm, err; /* err = max of the two relative errors */
    int reps;
    int bzm, bTm;                  /* the estimate bounds the true error (vibrobed only; -1 n/a) */
    int has_warm;
    bench_solve w;
    double tw, werr;
    int wreps, wb;
    bench_solve g;                 /* warm from eta0, T0* alone (no Jacobian): the CLI's --guess ETA0,T0 */
    double tg, gerr;
    int greps;
} wp_row;

#define MAX_ROWS 256
static wp_row rows[MAX_ROWS];
static int n_rows;
static bench_solve ref[N_CASES];
static double ref_rtol[N_CASES];

static vb_params case_params(int c)
{
    vb_params p = vb_params_default();
    p.N = cases[c].N;
    p.R = cases[c].R;
    p.V = cases[c].V;
    /* like for like with the GSL peer, which solves the paper's model (J = 0 at z_top = 50, as a lid: no
       truncation estimate) and finds one solution: the search for a second one (the dense bed would run
       it) is measured on its own, in print_second, and the open cell in print_top */
    p.z_top = VB_ZTOP_PAPER;
    p.lid = 1;
    p.e_lid = 1.0; /* elastic: J = 0 there, as the peer imposes */
    p.second_check = VB_SECOND_NEVER;
    return p;
}

static void from_result(const vb_result *r, int st, bench_solve *out)
{
    memset(out, 0, sizeof *out);
    out->status = st;
    out->zm = r->zm;
    out->Tm = r->Tm;
    out->eta0 = r->eta0;
    out->T0 = r->T0;
    out->err_zm = r->err_zm;
    out->err_Tm = r->err_Tm;
    out->n_rhs = r->work.n_rhs;
    out->n_rhs_last = r->n_rhs_last;
    out->n_shots = r->work.n_shots;
    out->n_outer = r->n_outer;
    memcpy(out->jac, r->jac, sizeof out->jac);
}

static void vb_solve_fn(void *ctx, bench_solve *out)
{
    vb_result r;
    int st = vb_solve((const vb_params *)ctx, &r, NULL);
    from_result(&r, st, out);
}

typedef struct peer_ctx {
    peer *P;
    double tol;
} peer_ctx;

static void peer_solve_fn(void *ctx, bench_solve *out)
{
    peer_ctx *pc = (peer_ctx *)ctx;
    peer_solve(pc->P, pc->tol, out);
}

static double rel(double x, double r) { return fabs(x - r) / fabs(r); }

static void measure_errors(wp_row *w)
{
    const bench_solve *R = &ref[w->icase];
    w->bzm = w->bTm = -1;
    if (w->s.status != VB_OK) {
        w->rel_zm = w->rel_Tm = w->err = NAN;
        return;
    }
    w->rel_zm = rel(w->s.zm, R->zm);
    w->rel_Tm = rel(w->s.Tm, R->Tm);
    w->err = w->rel_zm > w->rel_Tm ? w->rel_zm : w->rel_Tm;
    if (w->method == M_VB) {
        w->bzm = fabs(w->s.zm - R->zm) <= w->s.err_zm;
        w->bTm = fabs(w->s.Tm - R->Tm) <= w->s.err_Tm;
    }
}

/* ---------------------------------------------------------------------------------------------- */
/* lscpu's model name and core count (falls back to /proc/cpuinfo) */
static void machine_header(void)
{
    char line[512], model[256] = "unknown", cores[64] = "", sockets[64] = "", threads[64] = "", cpus[64] = "";
    time_t now = time(NULL);
    char date[64];
    FILE *f = popen("lscpu 2>/dev/null", "r");
    if (f) {
        while (fgets(line, sizeof line, f)) {
            char *c = strchr(line, ':'), *v;
            size_t k;
            if (!c) continue;
            *c = 0;
            for (v = c + 1; *v == ' ' || *v == '\t'; ++v) {}
            k = strlen(v);
            while (k && (v[k - 1] == '\n' || v[k - 1] == ' ')) v[--k] = 0;
            if (strcmp(line, "Model name") == 0 && strcmp(model, "unknown") == 0) snprintf(model, sizeof model, "%s", v);
            else if (strcmp(line, "Core(s) per socket") == 0) snprintf(cores, sizeof cores, "%s", v);
            else if (strcmp(line, "Socket(s)") == 0) snprintf(sockets, sizeof sockets, "%s", v);
            else if (strcmp(line, "Thread(s) per core") == 0) snprintf(threads, sizeof threads, "%s", v);
            else if (strcmp(line, "CPU(s)") == 0) snprintf(cpus, sizeof cpus, "%s", v);
        }
        pclose(f);
    }
    if (strcmp(model, "unknown") == 0 && (f = fopen("/proc/cpuinfo", "r")) != NULL) {
        int n = 0;
        while (fgets(line, sizeof line, f)) {
            char *c = strchr(line, ':');
            if (strncmp(line, "processor", 9) == 0) ++n;
            if (c && strncmp(line, "model name", 10) == 0 && strcmp(model, "unknown") == 0) {
                size_t k;
                snprintf(model, sizeof model, "%s", c + 1 + (c[1] == ' '));
                k = strlen(model);
                while (k && (model[k - 1] == '\n' || model[k - 1] == ' ')) model[--k] = 0;
            }
        }
        fclose(f);
        snprintf(cpus, sizeof cpus, "%d", n);
    }
    strftime(date, sizeof date, "%Y-%m-%d %H:%M", localtime(&now));
    printf("vibrobed %s benchmark, %s\n", vb_version(), date);
    printf("machine: %s; %s CPU(s)", model, cpus[0] ? cpus : "?");
    if (cores[0]) printf(" = %s socket(s) x %s core(s) x %s thread(s)", sockets[0] ? sockets : "?", cores,
                         threads[0] ? threads : "?");
    printf(" (lscpu); every run is single-threaded\n");
#if defined(__clang__)
    printf("compiler: clang %s", __clang_version__);
#elif defined(__GNUC__)
    printf("compiler: gcc %s", __VERSION__);
#else
    printf("compiler: cc");
#endif
    printf(", -O2; peer: GSL %s (gsl_odeiv2 rkf45 and rk8pd, gsl_root_fsolver_brent)\n", GSL_VERSION);
}

static void run_reference(void)
{
    int c, k;
    printf("\nReferences (vb_solve at the tightest rtol that returns ok, trying 1e-13 first):\n");
    for (c = 0; c < N_CASES; ++c) {
        vb_params p = case_params(c);
        ref[c].status = -1;
        for (k = 13; k >= 8; --k) {
            p.rtol = pow(10.0, -k);
            vb_solve_fn(&p, &ref[c]);
            if (ref[c].status == VB_OK) break;
        }
        ref_rtol[c] = p.rtol;
        if (ref[c].status != VB_OK) {
            printf("  %-12s no reference: %s\n", cases[c].name, vb_status_name(ref[c].status));
            continue;
        }
        printf("  %-12s N %4.0f R* %2.0f V* %.3f  rtol %.0e: z_m* %.13f  T_m* %.13f  eta0 %.10f  T0* %.10f\n",
               cases[c].name, cases[c].N, cases[c].R, cases[c].V, p.rtol, ref[c].zm, ref[c].Tm, ref[c].eta0,
               ref[c].T0);
    }
}

static void run_vibrobed(double min_total)
{
    int c, k;
    for (c = 0; c < N_CASES; ++c) {
        if (ref[c].status != VB_OK) continue;
        for (k = 3; k <= 12 && n_rows < MAX_ROWS; ++k) {
            wp_row *w = &rows[n_rows++];
            vb_params p = case_params(c), pb;
            bench_solve base;
            memset(w, 0, sizeof *w);
            w->method = M_VB;
            w->icase = c;
            w->rtol = pow(10.0, -k);
            p.rtol = w->rtol;
            w->t = bench_time_solve(vb_solve_fn, &p, &w->s, min_total, 5, BENCH_MAX_REPS, &w->reps);
            measure_errors(w);
            /* warm start from the same bed with V* 1 % lower, solved at the same rtol */
            pb = p;
            pb.V = 0.99 * p.V;
            vb_solve_fn(&pb, &base);
            if (base.status == VB_OK) {
                wp_row tmp;
                vb_params pg;
                /* from the solution: eta0, T0* and its Jacobian, as vb_params_warm_start copies them */
                p.guess_eta0 = base.eta0;
                p.guess_T0 = base.T0;
                memcpy(p.guess_jac, base.jac, sizeof p.guess_jac);
                w->has_warm = 1;
                w->tw = bench_time_solve(vb_solve_fn, &p, &w->w, min_total, 5, BENCH_MAX_REPS, &w->wreps);
                tmp = *w;
                tmp.s = w->w;
                measure_errors(&tmp);
                w->werr = tmp.err;
                w->wb = tmp.bzm == 1 && tmp.bTm == 1;
                /* from eta0, T0* alone */
                pg = p;
                memset(pg.guess_jac, 0, sizeof pg.guess_jac);
                w->tg = bench_time_solve(vb_solve_fn, &pg, &w->g, min_total, 5, BENCH_MAX_REPS, &w->greps);
                tmp = *w;
                tmp.s = w->g;
                measure_errors(&tmp);
                w->gerr = tmp.err;
            }
        }
    }
}

static void run_peer(double min_total)
{
    int c, m, k;
    for (c = 0; c < N_CASES; ++c) {
        vb_params p = case_params(c);
        if (ref[c].status != VB_OK) continue;
        for (m = 0; m < PEER_N; ++m) {
            peer_ctx pc;
            pc.P = peer_new(&p, m);
            if (!pc.P) {
                printf("  (%s: could not set up the peer for %s)\n", peer_name(m), cases[c].name);
                continue;
            }
            for (k = 2; k <= 10 && n_rows < MAX_ROWS; ++k) { /* 1e-2 too: the peer's loosest point is often below 1e-6 */
                wp_row *w = &rows[n_rows++];
                memset(w, 0, sizeof *w);
                w->method = m == PEER_RKF45 ? M_RKF45 : M_RK8PD;
                w->icase = c;
                w->rtol = pow(10.0, -k);
                pc.tol = w->rtol;
                w->t = bench_time_solve(peer_solve_fn, &pc, &w->s, min_total, 5, BENCH_MAX_REPS, &w->reps);
                measure_errors(w);
            }
            peer_free(pc.P);
        }
    }
}

/* ---------------------------------------------------------------------------------------------- */
static void print_tables(void)
{
    int c, i, m;
    printf("\nWork-precision. err = |x - x_ref|/|x_ref| against the reference above; err/tol = max(err)/rtol\n"
           "(tolerance proportionality); ms = median wall time of one solve over `reps` solves; rhs/last =\n"
           "n_rhs/n_rhs_last; est = the solve's own error estimates (err_zm, err_Tm) bound the true errors\n"
           "(Y both, z or T only one, n neither); est zm, est Tm = err_zm/|zm|, err_Tm/|Tm| (relative, like err);\n"
           "warm = from the solution of the same bed at 0.99 V* (its eta0, T0* and Jacobian, vb_params_warm_start;\n"
           "w.ratio = n_rhs/n_rhs_last, west = est).\n");
    for (c = 0; c < N_CASES; ++c) {
        printf("\n%s: N %.0f, R* %.0f, V* %.3f (reference rtol %.0e)\n", cases[c].name, cases[c].N, cases[c].R,
               cases[c].V, ref_rtol[c]);
        printf("  %-9s %5s %-5s %8s %8s %8s %8s %5s %8s %6s %5s %7s %4s %8s %8s | %8s %7s %8s %4s\n", "method",
               "tol", "st", "err zm", "err Tm", "err/tol", "ms", "reps", "n_rhs", "n_last", "shots", "rhs/last",
               "est", "est zm", "est Tm", "warm ms", "w.ratio", "warm err", "west");
        for (m = 0; m < N_METHODS; ++m) {
            for (i = 0; i < n_rows; ++i) {
                const wp_row *w = &rows[i];
                if (w->icase != c || w->method != m) continue;
                if (w->s.status != VB_OK) {
                    printf("  %-9s %5.0e %-5s (%s) after %ld RHS, %.3g ms\n", method_name[m], w->rtol, "FAIL",
                           vb_status_name(w->s.status), w->s.n_rhs, 1e3 * w->t);
                    continue;
                }
                printf("  %-9s %5.0e %-5s %8.1e %8.1e %8.2g %8.3f %5d %8ld %6ld %5ld %7.1f", method_name[m], w->rtol,
                       "ok", w->rel_zm, w->rel_Tm, w->err / w->rtol, 1e3 * w->t, w->reps, w->s.n_rhs,
                       w->s.n_rhs_last, w->s.n_shots, (double)w->s.n_rhs / (double)w->s.n_rhs_last);
                if (m == M_VB) {
                    printf(" %4s %8.1e %8.1e", w->bzm && w->bTm ? "Y" : w->bzm ? "z" : w->bTm ? "T" : "n",
                           w->s.err_zm / fabs(w->s.zm), w->s.err_Tm / fabs(w->s.Tm));
                    if (w->has_warm && w->w.status == VB_OK)
                        printf(" | %8.3f %7.1f %8.1e %4s", 1e3 * w->tw, (double)w->w.n_rhs / (double)w->w.n_rhs_last,
                               w->werr, w->wb ? "Y" : "n");
                    else if (w->has_warm)
                        printf(" | warm: %s", vb_status_name(w->w.status));
                }
                printf("\n");
            }
        }
    }
}

/* does the error follow the tolerance? the spread of err/tol per method */
static void print_proportionality(void)
{
    int m, i;
    printf("\nTolerance proportionality (max rel. error / requested tolerance over all beds and tolerances):\n");
    for (m = 0; m < N_METHODS; ++m) {
        double lo = HUGE_VAL, hi = 0.0, ls = 0.0;
        int n = 0;
        for (i = 0; i < n_rows; ++i) {
            const wp_row *w = &rows[i];
            double q;
            if (w->method != m || w->s.status != VB_OK || !(w->err > 0.0)) continue;
            q = w->err / w->rtol;
            lo = q < lo ? q : lo;
            hi = q > hi ? q : hi;
            ls += log(q);
            ++n;
        }
        if (n) printf("  %-9s err/tol from %.2g to %.2g, geometric mean %.2g (%d points)\n", method_name[m], lo, hi,
                      exp(ls / n), n);
    }
}

static void write_wp_csv(FILE *f)
{
    int i;
    fprintf(f, "method,case,N,R,V,rtol,status,zm,Tm,rel_err_zm,rel_err_Tm,rel_err_max,err_over_rtol,time_ms,reps,"
               "n_rhs,n_rhs_last,n_shots,n_outer,rhs_ratio,est_err_zm,est_err_Tm,est_bounds_zm,est_bounds_Tm,"
               "warm_status,warm_time_ms,warm_reps,warm_n_rhs,warm_n_rhs_last,warm_rhs_ratio,warm_rel_err_max,"
               "warm_est_bounds,ref_rtol\n");
    for (i = 0; i < n_rows; ++i) {
        const wp_row *w = &rows[i];
        const bench_case *c = &cases[w->icase];
        fprintf(f, "%s,%s,%.0f,%.0f,%.3f,%.0e,%s,%.15g,%.15g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%ld,%ld,%ld,%d,%.6g,",
                method_name[w->method], c->name, c->N, c->R, c->V, w->rtol, vb_status_name(w->s.status), w->s.zm,
                w->s.Tm, w->rel_zm, w->rel_Tm, w->err, w->err / w->rtol, 1e3 * w->t, w->reps, w->s.n_rhs,
                w->s.n_rhs_last, w->s.n_shots, w->s.n_outer,
                w->s.n_rhs_last > 0 ? (double)w->s.n_rhs / (double)w->s.n_rhs_last : NAN);
        if (w->method == M_VB)
            fprintf(f, "%.6g,%.6g,%d,%d,", w->s.err_zm, w->s.err_Tm, w->bzm, w->bTm);
        else
            fprintf(f, ",,,,");
        if (w->has_warm)
            fprintf(f, "%s,%.6g,%d,%ld,%ld,%.6g,%.6g,%d,", vb_status_name(w->w.status), 1e3 * w->tw, w->wreps,
                    w->w.n_rhs, w->w.n_rhs_last,
                    w->w.n_rhs_last > 0 ? (double)w->w.n_rhs / (double)w->w.n_rhs_last : NAN, w->werr, w->wb);
        else
            fprintf(f, ",,,,,,,,");
        fprintf(f, "%.0e\n", ref_rtol[w->icase]);
    }
}

/* Time to reach err <= target for one (case, method): along the Pareto front of (time, err) points,
   interpolated log-log between the last point above the target and the first at or below it.
   *cheap: time of the cheapest setting that reaches the target; *tol: its tolerance. NAN if none does;
   *bound = 1 if even the cheapest point is already below the target (the interpolated time is then an
   upper bound). */
static double time_at_error(int c, int m, double target, double *cheap, double *tol, int *bound)
{
    int idx[64], n = 0, i, j, front[64], nf = 0;
    double best = HUGE_VAL;
    *cheap = NAN;
    *tol = NAN;
    *bound = 0;
    for (i = 0; i < n_rows && n < 64; ++i)
        if (rows[i].icase == c && rows[i].method == m && rows[i].s.status == VB_OK) idx[n++] = i;
    for (i = 1; i < n; ++i) /* sort by time */
        for (j = i; j > 0 && rows[idx[j]].t < rows[idx[j - 1]].t; --j) {
            int t = idx[j];
            idx[j] = idx[j - 1];
            idx[j - 1] = t;
        }
    for (i = 0; i < n; ++i) {
        double e = rows[idx[i]].err > 1e-16 ? rows[idx[i]].err : 1e-16;
        if (e < best) {
            best = e;
            front[nf++] = idx[i];
        }
    }
    for (i = 0; i < nf; ++i) {
        const wp_row *b = &rows[front[i]];
        if (b->err <= target) {
            const wp_row *a;
            double la, lb;
            *cheap = b->t;
            *tol = b->rtol;
            if (i == 0) {
                *bound = 1;
                return b->t;
            }
            a = &rows[front[i - 1]];
            la = log(a->err);
            lb = log(b->err > 1e-16 ? b->err : 1e-16);
            return exp(log(a->t) + (log(target) - la) * (log(b->t) - log(a->t)) / (lb - la));
        }
    }
    return NAN;
}

static void print_ratio_at(FILE *csv, double target)
{
    double t[N_CASES][N_METHODS], tc[N_CASES][N_METHODS], tl[N_CASES][N_METHODS];
    int bd[N_CASES][N_METHODS], c, m, n_ok = 0;
    double logsum = 0.0, rmin = HUGE_VAL, rmax = 0.0, key = NAN, keyc = NAN;
    printf("\nTime at equal error %.0e (max of the z_m* and T_m* relative errors): log-log interpolation on the\n"
           "work-precision front; in brackets the cheapest setting that reaches it (its tolerance).\n",
           target);
    printf("  %-12s %26s %26s %26s %10s %10s %12s\n", "case", "vibrobed ms", "gsl-rkf45 ms", "gsl-rk8pd ms",
           "rkf45/vb", "rk8pd/vb", "bestGSL/vb");
    for (c = 0; c < N_CASES; ++c) {
        double best, r;
        char cell[N_METHODS][64];
        for (m = 0; m < N_METHODS; ++m) {
            t[c][m] = time_at_error(c, m, target, &tc[c][m], &tl[c][m], &bd[c][m]);
            snprintf(cell[m], sizeof cell[m], "%s%.3f (%.3f @%.0e)", bd[c][m] ? "<=" : "", 1e3 * t[c][m],
                     1e3 * tc[c][m], tl[c][m]);
            fprintf(csv, "%.0e,%s,%s,%.6g,%.6g,%.0e,%d\n", target, cases[c].name, method_name[m], 1e3 * t[c][m],
                    1e3 * tc[c][m], tl[c][m], bd[c][m]);
        }
        best = t[c][M_RKF45] < t[c][M_RK8PD] || !(t[c][M_RK8PD] == t[c][M_RK8PD]) ? t[c][M_RKF45] : t[c][M_RK8PD];
        r = best / t[c][M_VB];
        printf("  %-12s %26s %26s %26s %10.1f %10.1f %12.1f\n", cases[c].name, cell[0], cell[1], cell[2],
               t[c][M_RKF45] / t[c][M_VB], t[c][M_RK8PD] / t[c][M_VB], r);
        if (r == r) {
            ++n_ok;
            logsum += log(r);
            if (r < rmin) rmin = r;
            if (r > rmax) rmax = r;
            if (c == PLOT_CASE) key = r;
        }
        {
            double bc = tc[c][M_RKF45] < tc[c][M_RK8PD] || !(tc[c][M_RK8PD] == tc[c][M_RK8PD]) ? tc[c][M_RKF45]
                                                                                               : tc[c][M_RK8PD];
            if (c == PLOT_CASE) keyc = bc / tc[c][M_VB];
        }
    }
    printf("\n  ==> KEY: at equal error %.0e, GSL peer (faster stepper) / vibrobed time = %.1fx for the V* = 1.142 bed"
           " (cheapest-setting ratio %.1fx);\n      over the %d beds: geometric mean %.1fx, range %.1fx - %.1fx"
           ".\n",
           target, key, keyc, n_ok, n_ok ? exp(logsum / n_ok) : NAN, rmin, rmax);
}

/* The same at errors 1e-6, 1e-8 and 1e-10 (the peer's tightest tolerance, 1e-10, reaches about 1e-11). */
static void print_ratio(FILE *csv)
{
    fprintf(csv, "target_error,case,method,time_ms_interp,time_ms_cheapest,cheapest_tol,upper_bound\n");
    print_ratio_at(csv, 1e-6);
    print_ratio_at(csv, 1e-8);
    print_ratio_at(csv, 1e-10);
}

/* How often the error estimate bounds the true error, and the cheapest setting at 1e-6 per bed. */
static void print_checks(void)
{
    int i, c, n = 0, nb = 0, nw = 0, nwb = 0, nz = 0, nT = 0;
    for (i = 0; i < n_rows; ++i) {
        const wp_row *w = &rows[i];
        if (w->method != M_VB || w->s.status != VB_OK) continue;
        ++n;
        nz += w->bzm == 1;
        nT += w->bTm == 1;
        nb += w->bzm == 1 && w->bTm == 1;
        if (w->has_warm && w->w.status == VB_OK) {
            ++nw;
            nwb += w->wb;
        }
    }
    printf("\n  ==> ERROR ESTIMATE: bounds the true error for both z_m* and T_m* in %d of %d (case, rtol) points"
           " = %.1f %% (z_m* alone %d, T_m* alone %d; warm solves %d of %d).\n",
           nb, n, n ? 100.0 * nb / n : 0.0, nz, nT, nwb, nw);
    printf("      (the reference is itself a solve: at rtol near it the 'true error' is partly the reference's.)\n");
    printf("\nAt 1e-6 error, cheapest vibrobed setting per Table 1 bed (n_rhs in units of the final shot's"
           " n_rhs_last;\n  goals: cold <= 6, warm from a neighbour 1 %% away <= 2.5, a re-solve from the solution <= 1.5):\n");
    for (c = 0; c < 3 && c < N_CASES; ++c) {
        const wp_row *b = NULL;
        for (i = 0; i < n_rows; ++i) {
            const wp_row *w = &rows[i];
            if (w->icase == c && w->method == M_VB && w->s.status == VB_OK && w->err <= 1e-6 &&
                (!b || w->t < b->t))
                b = w;
        }
        if (!b) {
            printf("  %-12s no setting reaches 1e-6\n", cases[c].name);
            continue;
        }
        printf("  %-12s rtol %.0e: err %.1e, %.3f ms, cold n_rhs/n_rhs_last = %ld/%ld = %.1f %s", cases[c].name,
               b->rtol, b->err, 1e3 * b->t, b->s.n_rhs, b->s.n_rhs_last, (double)b->s.n_rhs / b->s.n_rhs_last,
               (double)b->s.n_rhs <= 6.0 * b->s.n_rhs_last ? "(<= 6)" : "(> 6)");
        if (b->has_warm && b->w.status == VB_OK)
            printf("\n      warm from the solution at 0.99 V*: %ld/%ld = %.2f %s, %.3f ms, err %.1e", b->w.n_rhs,
                   b->w.n_rhs_last, (double)b->w.n_rhs / b->w.n_rhs_last,
                   (double)b->w.n_rhs <= 2.5 * b->w.n_rhs_last ? "(<= 2.5)" : "(> 2.5)", 1e3 * b->tw, b->werr);
        else
            printf("\n      warm: failed");
        if (b->has_warm && b->g.status == VB_OK)
            printf("\n      warm from its eta0, T0* alone (--guess ETA0,T0): %ld/%ld = %.2f %s, %.3f ms, err %.1e",
                   b->g.n_rhs, b->g.n_rhs_last, (double)b->g.n_rhs / b->g.n_rhs_last,
                   (double)b->g.n_rhs <= 2.5 * b->g.n_rhs_last ? "(<= 2.5)" : "(> 2.5)", 1e3 * b->tg, b->gerr);
        {
            /* a controller holding still: the same bed again, from its own solution's eta0, T0* */
            vb_params p = case_params(c);
            vb_result r;
            p.rtol = b->rtol;
            p.guess_eta0 = b->s.eta0;
            p.guess_T0 = b->s.T0;
            if (vb_solve(&p, &r, NULL) == VB_OK)
                printf("\n      re-solve from the solution itself: %ld shots, %ld/%ld = %.2f %s, err %.1e\n",
                       r.work.n_shots, r.work.n_rhs, r.n_rhs_last, (double)r.work.n_rhs / r.n_rhs_last,
                       (double)r.work.n_rhs <= 1.5 * r.n_rhs_last ? "(<= 1.5)" : "(> 1.5)",
                       fmax(fabs(r.zm - ref[c].zm) / ref[c].zm, fabs(r.Tm - ref[c].Tm) / ref[c].Tm));
            else
                printf("\n      re-solve: failed\n");
        }
    }
}

static void write_plot(const char *dir)
{
    char path[1024];
    FILE *f;
    int c, m, i;
    snprintf(path, sizeof path, "%s/workprecision.dat", dir);
    f = fopen(path, "w");
    if (!f) return;
    fprintf(f, "# blocks (gnuplot index) = case * %d + method; columns: time_ms max_rel_err tol\n", N_METHODS);
    for (c = 0; c < N_CASES; ++c)
        for (m = 0; m < N_METHODS; ++m) {
            fprintf(f, "# %s %s\n", cases[c].name, method_name[m]);
            for (i = 0; i < n_rows; ++i) {
                const wp_row *w = &rows[i];
                if (w->icase == c && w->method == m && w->s.status == VB_OK)
                    fprintf(f, "%.6g %.6g %.0e\n", 1e3 * w->t, w->err > 1e-16 ? w->err : 1e-16, w->rtol);
            }
            fprintf(f, "\n\n");
        }
    fclose(f);
    snprintf(path, sizeof path, "%s/workprecision.gp", dir);
    f = fopen(path, "w");
    if (!f) return;
    fprintf(f, "# generated by build/bench/bench: gnuplot %s/workprecision.gp\n", dir);
    fprintf(f, "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 1400,1000 font ',10' }"
               " else { set terminal png size 1400,1000 }\n");
    fprintf(f, "set output '%s/workprecision.png'\n", dir);
    fprintf(f, "set multiplot layout 2,2 title 'vibrobed vs GSL peer: error against median time per solve'\n");
    fprintf(f, "set logscale xy\nset format x '10^{%%L}'\nset format y '10^{%%L}'\nset grid\n");
    fprintf(f, "set xlabel 'median time per solve (ms)'\nset ylabel 'max relative error of z_m*, T_m*'\n");
    fprintf(f, "set key bottom left\n");
    for (c = 0; c < N_CASES; ++c) {
        fprintf(f, "set title '%s: N %.0f, R* %.0f, V* %.3f'\n", cases[c].name, cases[c].N, cases[c].R, cases[c].V);
        fprintf(f, "plot '%s/workprecision.dat' index %d using 1:2 with linespoints pt 7 lw 2 title 'vibrobed', \\\n",
                dir, c * N_METHODS + M_VB);
        fprintf(f, "     '' index %d using 1:2 with linespoints pt 5 lw 2 title 'GSL rkf45', \\\n", c * N_METHODS + M_RKF45);
        fprintf(f, "     '' index %d using 1:2 with linespoints pt 9 lw 2 title 'GSL rk8pd', \\\n", c * N_METHODS + M_RK8PD);
        fprintf(f, "     1e-6 with lines dt 2 lc 'gray' title 'error 1e-6'\n");
    }
    fprintf(f, "unset multiplot\n");
    fclose(f);
}

static FILE *open_csv(const char *dir, const char *name)
{
    char path[1024];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "bench: cannot write %s\n", path);
        exit(2);
    }
    return f;
}

/* A warm-started sweep (vb_sweep) against independent cold solves of the same grid, per solve. */
static void print_sweep(int quick)
{
    static const double N[4] = {350, 500, 700, 1000}, V[6] = {0.74, 0.9008, 1.0616, 1.2224, 1.3832, 1.544};
    static vb_result grid[24];
    double tw[9], tc[9], t0;
    long rw = 0, rc = 0;
    int k, i, j, reps = quick ? 3 : 9;
    vb_params base = vb_params_default();
    base.second_check = VB_SECOND_NEVER; /* the same work warm or cold: it would only dilute the ratio */
    for (k = 0; k < reps; ++k) {
        t0 = bench_now();
        vb_sweep(&base, N, 4, V, 6, grid);
        tw[k] = bench_now() - t0;
        if (k == 0)
            for (i = 0; i < 24; ++i) rw += grid[i].work.n_rhs;
        t0 = bench_now();
        for (i = 0; i < 4; ++i)
            for (j = 0; j < 6; ++j) {
                vb_params p = base;
                vb_result r;
                p.N = N[i];
                p.V = V[j];
                vb_solve(&p, &r, NULL);
                if (k == 0) rc += r.work.n_rhs;
            }
        tc[k] = bench_now() - t0;
    }
    printf("\nSweep: N = 350,500,700,1000 x V* = 0.74:1.544:6 (24 beds), median of %d runs\n", reps);
    printf("  warm-started vb_sweep : %8.1f us per solve, %6.0f RHS per solve\n", bench_median(tw, reps) / 24 * 1e6,
           rw / 24.0);
    printf("  independent cold      : %8.1f us per solve, %6.0f RHS per solve\n", bench_median(tc, reps) / 24 * 1e6,
           rc / 24.0);
    printf("  ==> SWEEP: warm / cold = %.2f in time, %.2f in RHS evaluations\n", bench_median(tw, reps) / bench_median(tc, reps),
           (double)rw / rc);
}

/* A controller's path: V* drifting by a fixed share per step, each solve warm-started from the last one
   (vb_params_warm_start: its base state, Jacobian, V* and tangent), on the Table 1 beds in the open cell at
   rtol 1e-8. Per drift: the mean cost of steps 3-10 in final-shot units (n_rhs / n_rhs_last) and shots, the
   median time per solve, and the largest deviation of z_m* from a cold solve of the same bed (the solve error,
   to set beside err_zm). */
static void print_warm_path(void)
{
    static const double Vs[] = {0.740, 1.142, 1.544}, drift[] = {1e-6, 1e-4, 1e-3, 1e-2};
    int b, k, s;
    printf("\nWarm path (a controller): V* grows by a share per step, each solve warm from the last; open cell, rtol 1e-8\n");
    printf("  %6s %8s %12s %8s %10s %12s %10s\n", "V*", "drift", "units", "shots", "t us", "max |dz_m*|", "err_zm");
    for (b = 0; b < 3; ++b)
        for (k = 0; k < 4; ++k) {
            vb_params p = vb_params_default();
            vb_result r;
            double units = 0.0, shots = 0.0, t[8], dev = 0.0, err = 0.0;
            int n = 0;
            p.V = Vs[b];
            vb_solve(&p, &r, NULL);
            for (s = 0; s < 10; ++s) {
                vb_params q = p, c;
                vb_result cold;
                double t0;
                q.V = p.V * (1.0 + drift[k]);
                vb_params_warm_start(&q, &r);
                t0 = bench_now();
                if (vb_solve(&q, &r, NULL) != VB_OK) break;
                if (s >= 2) {
                    t[n] = bench_now() - t0;
                    units += (double)r.work.n_rhs / (double)r.n_rhs_last;
                    shots += (double)r.work.n_shots;
                    ++n;
                }
                c = q;
                c.guess_eta0 = c.guess_T0 = 0.0;
                vb_solve(&c, &cold, NULL);
                if (fabs(r.zm - cold.zm) > dev) dev = fabs(r.zm - cold.zm);
                if (r.err_zm > err) err = r.err_zm;
                p = q;
            }
            if (n == 0) {
                printf("  %6.3f %8.0e   (a solve failed)\n", Vs[b], drift[k]);
                continue;
            }
            printf("  %6.3f %8.0e %12.2f %8.1f %10.1f %12.2e %10.2e\n", Vs[b], drift[k], units / n, shots / n,
                   bench_median(t, n) * 1e6, dev, err);
        }
}

/* The hot open cells, the worst case of the accepted domain that the atmosphere's start once met: the paper's
   bed at V* 8 ... 3000, cold, rtol 1e-8; work against the default bed's. */
static void print_hot(void)
{
    static const double Vs[] = {1.142, 8.0, 30.0, 128.0, 500.0, 1000.0, 3000.0};
    double rhs0 = 0.0;
    int i;
    printf("\nHot open cells: the paper's bed (N 700, R* 14) at high V*, cold, rtol 1e-8 (knudsen-warned above V* ~ 5)\n");
    printf("  %8s %8s %8s %10s %10s %12s\n", "V*", "status", "shots", "RHS", "x default", "t us");
    for (i = 0; i < (int)(sizeof Vs / sizeof Vs[0]); ++i) {
        vb_params p = vb_params_default();
        vb_result r;
        double t0, t;
        int st;
        p.V = Vs[i];
        t0 = bench_now();
        st = vb_solve(&p, &r, NULL);
        t = bench_now() - t0;
        if (i == 0) rhs0 = (double)r.work.n_rhs;
        printf("  %8g %8s %8ld %10ld %10.1f %12.1f\n", Vs[i], vb_status_name(st), r.work.n_shots, r.work.n_rhs,
               r.work.n_rhs / rhs0, t * 1e6);
    }
}

/* The second-solution search on the default bed near its capacity: time and shots of a cold solve with
   the search (second_check always) and without (never), and the reported second solution's error against
   a solve at rtol 1e-12 warm-started from it. */
static void print_second(double min_total)
{
    static const double Ns[] = {1000, 1200, 1390, 1400, 1450, 1500, 1530};
    int i;
    printf("\nSecond solutions: default bed (V* 1.142, R* 14), rtol 1e-8, cold solves\n");
    printf("  %6s %8s %10s %10s %7s %7s %6s %12s %10s\n", "N", "eta_max", "t always us", "t never us", "shots",
           "shots0", "found", "2nd z_m*", "2nd err");
    for (i = 0; i < (int)(sizeof Ns / sizeof Ns[0]); ++i) {
        vb_params p = vb_params_default();
        vb_result r, ref2;
        bench_solve a, b;
        int ra, rb;
        double ta, tb, err = NAN;
        p.N = Ns[i];
        p.second_check = VB_SECOND_ALWAYS;
        ta = bench_time_solve(vb_solve_fn, &p, &a, min_total, 3, 200, &ra);
        vb_solve(&p, &r, NULL);
        p.second_check = VB_SECOND_NEVER;
        tb = bench_time_solve(vb_solve_fn, &p, &b, min_total, 3, 200, &rb);
        if (r.second_solution && r.second_eta0 > 0.0) {
            vb_params q = p;
            q.rtol = 1e-12;
            q.guess_eta0 = r.second_eta0;
            q.guess_T0 = r.second_T0;
            if (vb_solve(&q, &ref2, NULL) == VB_OK) err = fmax(fabs(r.second_zm / ref2.zm - 1.0), fabs(r.second_Tm / ref2.Tm - 1.0));
        }
        printf("  %6.0f %8.4f %10.1f %10.1f %7ld %7ld %6s %12.7f %10.1e\n", p.N, r.eta_max, 1e6 * ta, 1e6 * tb, a.n_shots,
               b.n_shots, r.second_solution ? "yes" : "no", r.second_solution ? r.second_zm : 0.0, err);
    }
    printf("  (2nd err: max relative error of the second bed's z_m*, T_m* against rtol 1e-12; shots0: without the search)\n");
}

/* The open cell (the default) against the paper's z_top = 50 on the Table 1 beds: cold solves, time and
   right-hand sides, and the open cell's error against an open-cell solve at rtol 1e-12. "50 (lid)" is the
   bare solve; "50 (trunc.)" adds the estimate of what the truncation costs (two shots). */
static void print_top(double min_total)
{
    static const double Vs[] = {0.740, 1.142, 1.544};
    double lr = 0.0, lt = 0.0;
    int i;
    printf("\nThe top of the bed: the open cell against J = 0 at z_top = 50, Table 1 beds, rtol 1e-8, cold solves\n");
    printf("  %6s %12s %12s %12s %9s %9s %9s %10s %10s %9s\n", "V*", "t open us", "t 50 lid us", "t 50 trunc", "RHS open",
           "RHS 50", "RHS trunc", "open z_m*", "50 z_m*", "open err");
    for (i = 0; i < 3; ++i) {
        vb_params p = vb_params_default(), q;
        vb_result ref_o;
        bench_solve o, l, t;
        int ro, rl, rt;
        double to, tl, tt;
        p.V = Vs[i];
        p.second_check = VB_SECOND_NEVER;
        q = p;
        q.rtol = 1e-12;
        vb_solve(&q, &ref_o, NULL);
        to = bench_time_solve(vb_solve_fn, &p, &o, min_total, 3, 2000, &ro);
        q = p;
        q.z_top = VB_ZTOP_PAPER;
        q.lid = 1;
        q.e_lid = 1.0;
        tl = bench_time_solve(vb_solve_fn, &q, &l, min_total, 3, 2000, &rl);
        q.lid = 0;
        tt = bench_time_solve(vb_solve_fn, &q, &t, min_total, 3, 2000, &rt);
        lr += log((double)o.n_rhs / l.n_rhs);
        lt += log(to / tl);
        printf("  %6.3f %12.1f %12.1f %12.1f %9ld %9ld %9ld %10.6f %10.6f %9.1e\n", Vs[i], 1e6 * to, 1e6 * tl, 1e6 * tt,
               o.n_rhs, l.n_rhs, t.n_rhs, o.zm, l.zm, fmax(fabs(o.zm / ref_o.zm - 1.0), fabs(o.Tm / ref_o.Tm - 1.0)));
    }
    printf("  ==> TOP: open cell / z_top = 50, geometric mean over the three beds: %.2fx in time, %.2fx in RHS\n",
           exp(lt / 3.0), exp(lr / 3.0));
}

/* Refusals: what a too_dense verdict costs beside the solve of the same cell just below its capacity (the
   small Fourier cell under the paper's top, the default bed), cold, rtol 1e-8. */
static void print_refusals(double min_total)
{
    static const struct {
        const char *name;
        int fourier_cell;
        double N_ok, N_refused;
    } beds[] = {{"Fourier cell R* 10, V* 1.2, z_top 50", 1, 437.0, 440.0},
                {"Fourier cell R* 10, V* 1.2, z_top 50", 1, 437.0, 462.0},
                {"default bed (Brey, V* 1.142, open)", 0, 1500.0, 1600.0},
                {"default bed (Brey, V* 1.142, open)", 0, 1500.0, 2000.0}};
    int i;
    printf("\nRefusals: a too_dense verdict beside the solve just below the capacity (cold, rtol 1e-8, median wall time)\n");
    printf("  %-38s %8s %10s %6s %10s %8s %22s\n", "bed", "N", "status", "shots", "t ms", "x solve", "N_max +- err");
    for (i = 0; i < (int)(sizeof beds / sizeof beds[0]); ++i) {
        vb_params p = vb_params_default();
        vb_result r;
        bench_solve ok, no;
        int reps;
        double t_ok, t_no;
        if (beds[i].fourier_cell) {
            p.R = 10.0;
            p.e = 0.9;
            p.e_w = 0.7;
            p.e_b = 0.95;
            p.V = 1.2;
            p.flux = VB_FLUX_FOURIER;
            p.z_top = VB_ZTOP_PAPER;
        }
        p.N = beds[i].N_ok;
        t_ok = bench_time_solve(vb_solve_fn, &p, &ok, min_total, 3, 500, &reps);
        p.N = beds[i].N_refused;
        t_no = bench_time_solve(vb_solve_fn, &p, &no, min_total, 3, 500, &reps);
        vb_solve(&p, &r, NULL);
        printf("  %-38s %8.1f %10s %6ld %10.2f %8s\n", beds[i].name, beds[i].N_ok, vb_status_name(ok.status), ok.n_shots,
               1e3 * t_ok, "1.00");
        printf("  %-38s %8.1f %10s %6ld %10.2f %7.2fx %12.4f +- %.1e\n", "", beds[i].N_refused, vb_status_name(no.status),
               no.n_shots, 1e3 * t_no, t_no / t_ok, r.N_max, r.err_N_max);
    }
}

int main(int argc, char **argv)
{
    const char *dir = "build/bench";
    int quick = 0, only_dop853 = 0, only_fair = 0, i;
    double t_start = bench_now(), min_total;
    FILE *f;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--quick") == 0) quick = 1;
        else if (strcmp(argv[i], "--dop853") == 0) only_dop853 = 1; /* that section alone */
        else if (strcmp(argv[i], "--fair") == 0) only_fair = 1;     /* the fair peer alone */
        else if (strcmp(argv[i], "--refusals") == 0) only_fair = 2; /* the refusals alone */
        else if (strcmp(argv[i], "--warm") == 0) only_fair = 3;     /* the warm path and the hot beds alone */
        else dir = argv[i];
    }
    min_total = quick ? 0.01 : 0.05;
    gsl_set_error_handler_off();
    setvbuf(stdout, NULL, _IOLBF, 0);
    machine_header();
    if (only_dop853) {
        bench_dop853(quick);
        return 0;
    }
    if (only_fair == 2) {
        print_refusals(min_total);
        return 0;
    }
    if (only_fair == 3) {
        print_warm_path();
        print_hot();
        return 0;
    }
    if (only_fair) {
        bench_fair(quick);
        return 0;
    }

    f = open_csv(dir, "micro.csv");
    bench_micro(f, quick);
    fclose(f);

    run_reference();
    printf("\nRunning the work-precision sweep (vibrobed cold + warm, then GSL rkf45 and rk8pd)...\n");
    run_vibrobed(min_total);
    run_peer(min_total);
    print_tables();
    print_proportionality();
    f = open_csv(dir, "workprecision.csv");
    write_wp_csv(f);
    fclose(f);
    f = open_csv(dir, "speedratio.csv");
    print_ratio(f);
    fclose(f);
    bench_fair(quick);
    print_checks();
    print_sweep(quick);
    print_warm_path();
    print_hot();
    print_second(min_total);
    print_top(min_total);
    print_refusals(min_total);
    bench_dop853(quick);
    printf("\n");
    bench_energy();
    write_plot(dir);
    printf("\nCSV: %s/micro.csv, %s/workprecision.csv, %s/speedratio.csv; plot data %s/workprecision.dat\n", dir, dir,
           dir, dir);
    printf("bench: total %.1f s\n", bench_now() - t_start);
    return 0;
}
