/* The command scaling (cli/commands.h): a grid of (N, V*) solved with warm starts; the grid as CSV, the
   log-log fit as JSON, each in a stream of its own. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "commands.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "bed.h"
#include "files.h"
#include "options.h"
#include "output.h"
#include "results.h"

/* The grid; with a sinusoidal base (--freq, --amp, --d) each row's frequency and amplitude and z_m* in metres
   (zm_m: from a resting grain's centre, as solve's) follow. */
static void scaling_csv(FILE *f, const double *Ns, int nN, const double *Vs, int nV, const vb_result *grid,
                        const double *freqs, const double *amps, double d)
{
    int i, j;
    fprintf(f, "N,V,status,zm,Tm,eta0,T0,zc%s\n", freqs ? ",freq_Hz,amp_m,zm_m" : "");
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            if (r->status != VB_OK) {
                fprintf(f, "%.10g,%.10g,%s,,,,,", Ns[i], Vs[j], vb_status_name(r->status));
                if (freqs) fprintf(f, ",%.10g,%.10g,", freqs[j], amps[j]);
                fprintf(f, "\n");
                continue;
            }
            fprintf(f, "%.10g,%.10g,ok,%.10g,%.10g,%.10g,%.10g,", Ns[i], Vs[j], r->zm, r->Tm, r->eta0, r->T0);
            if (r->has_zc) fprintf(f, "%.10g", r->zc);
            if (freqs) fprintf(f, ",%.10g,%.10g,%.10g", freqs[j], amps[j], r->zm * d);
            fprintf(f, "\n");
        }
}

static void scaling_fit_json(const vb_scaling *sc)
{
    const double ranges[4][2] = {{sc->zm_N_lo, sc->zm_N_hi}, {sc->zm_V_lo, sc->zm_V_hi}, {sc->Tm_N_lo, sc->Tm_N_hi},
                                 {sc->Tm_V_lo, sc->Tm_V_hi}};
    static const char *const names[4] = {"zm_N_range", "zm_V_range", "Tm_N_range", "Tm_V_range"};
    const int pairs[4] = {sc->n_N_pairs, sc->n_V_pairs, sc->n_N_pairs, sc->n_V_pairs};
    int k;
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_num("zm_N", sc->zm_N, "%.6g");
    j_num("zm_V", sc->zm_V, "%.6g");
    j_num("Tm_N", sc->Tm_N, "%.6g");
    j_num("Tm_V", sc->Tm_V, "%.6g");
    j_num("err_zm_N", sc->err_zm_N, "%.3g");
    j_num("err_zm_V", sc->err_zm_V, "%.3g");
    j_num("err_Tm_N", sc->err_Tm_N, "%.3g");
    j_num("err_Tm_V", sc->err_Tm_V, "%.3g");
    for (k = 0; k < 4; ++k) {
        if (pairs[k] == 0) { /* no neighbours solved along that axis: no range, though the fit exists */
            j_null(names[k]);
            continue;
        }
        j_open(names[k], '[');
        j_num(NULL, ranges[k][0], "%.4g");
        j_num(NULL, ranges[k][1], "%.4g");
        j_close(']');
    }
    j_long("n_points", sc->n_points);
}

/* scaling's outputs, for outputs_write */
typedef struct scaling_out {
    const double *Ns, *Vs;
    int nN, nV;
    const vb_result *grid;
    const char *fitline;
    const double *freqs, *amps; /* a sinusoidal base's, per V* (NULL: the grid was given in V*) */
    double d;
} scaling_out;

static void scaling_csv_writer(FILE *f, const void *ctx)
{
    const scaling_out *so = (const scaling_out *)ctx;
    scaling_csv(f, so->Ns, so->nN, so->Vs, so->nV, so->grid, so->freqs, so->amps, so->d);
}

static void text_writer(FILE *f, const void *ctx)
{
    fputs(((const scaling_out *)ctx)->fitline, f);
}

int cmd_scaling(int argc, char **argv)
{
    static vb_result grid[CLI_MAX_GRID * CLI_MAX_GRID];
    static char fitline[CLI_JSON_CAP + 1];
    double Ns[CLI_MAX_GRID], Vs[CLI_MAX_GRID], grid_f[CLI_MAX_GRID], grid_A[CLI_MAX_GRID], t0 = now_us();
    int nN, nV, i, j, st, tty, ok = 0, force, sine = 0;
    const char *csv, *fit, *line;
    size_t n;
    cli_args a;
    cli_bed b;
    vb_scaling sc;
    cli_out o[2];
    scaling_out so;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    nN = parse_list(a.given[S_NLIST] ? a.text[S_NLIST] : "350,500,700,1000", Ns);
    if (a.given[S_FREQLIST] || a.given[S_AMPLIST]) {
        /* the grid's V* from a sinusoidal base: A0 omega / sqrt(2 g d), a list of frequencies or of amplitudes */
        double fs[CLI_MAX_GRID], as[CLI_MAX_GRID], g = a.given[S_G] ? a.num[S_G] : 9.81;
        int nf, na;
        if (a.given[S_VLIST]) return fail("invalid_argument", "give the base as --V, or as --freq and --amp (with --d), not both");
        if (!(a.given[S_FREQLIST] && a.given[S_AMPLIST]))
            return fail("invalid_argument", a.given[S_FREQLIST] ? "--freq needs --amp (and --d): the amplitude is missing"
                                                                : "--amp needs --freq (and --d): the frequency is missing");
        if (!a.given[S_D]) return fail("invalid_argument", "--freq and --amp need --d (the grain diameter) for V*");
        nf = parse_list(a.text[S_FREQLIST], fs);
        na = parse_list(a.text[S_AMPLIST], as);
        if (nf < 1 || na < 1) return fail("invalid_argument", "--freq and --amp take a value, a list a,b,c or a range start:stop:count");
        if (nf > 1 && na > 1) return fail("invalid_argument", "one of --freq and --amp may be a list, not both (the grid is N by V*)");
        nV = nf > na ? nf : na;
        for (j = 0; j < nV; ++j) {
            double f = fs[nf > 1 ? j : 0], A0 = as[na > 1 ? j : 0], w = 2.0 * CLI_PI * f;
            Vs[j] = A0 * w / sqrt(2.0 * g * a.num[S_D]);
            grid_f[j] = f;
            grid_A[j] = A0;
            sine = 1;
            if (!(A0 * w * w > g))
                return failf("not_fluidized", "--freq %g --amp %g: the peak acceleration A0 omega^2 = %.3g g does not exceed "
                             "g, so the base never lifts a grain", f, A0, A0 * w * w / g);
        }
    } else {
        nV = parse_list(a.given[S_VLIST] ? a.text[S_VLIST] : "0.74:1.544:6", Vs);
    }
    if (nN < 1 || nV < 1)
        return fail("invalid_argument", "--N and --V take a list a,b,c or a range start:stop:count of positive numbers (at most 64 values)");
    csv = a.given[S_CSV] ? a.text[S_CSV] : "-";
    fit = a.given[S_FIT] ? a.text[S_FIT] : strcmp(csv, "-") != 0 ? "-" : NULL;
    force = a.given[S_FORCE];
    if (fit && strcmp(fit, "-") == 0 && strcmp(csv, "-") == 0)
        return fail("invalid_argument", "the grid and the fit cannot both go to stdout: give --csv FILE or --fit-json FILE");
    if (fit && (nN < 2 || nV < 2)) return fail("invalid_argument", "the fit needs at least two N and two V* values");
    memset(o, 0, sizeof o);
    o[0].opt = "--csv";
    o[0].path = csv;
    o[0].write = scaling_csv_writer;
    o[1].opt = "--fit-json";
    o[1].path = fit;
    o[1].write = text_writer;
    o[0].ctx = o[1].ctx = &so;
    if ((st = outputs_plan(o, 2, force)) != 0) return st; /* before the grid; checked again before the renames */
    if ((st = build_bed(&a, &b, 1)) != 0) return st;
    tty = isatty(STDERR_FILENO);
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            if (tty) fprintf(stderr, "\rscaling: bed %d of %d (N %.6g, V* %.6g)\033[K", i * nV + j + 1, nN * nV, Ns[i], Vs[j]);
            vb_sweep_point(&b.p, Ns, Vs, nV, i, j, grid);
            ok += grid[i * nV + j].status == VB_OK;
        }
    if (tty) fprintf(stderr, "\rscaling: %d of %d beds solved in %.1f s\033[K\n", ok, nN * nV, (now_us() - t0) * 1e-6);
    if (fit) {
        if (vb_scaling_fit(Ns, nN, Vs, nV, grid, &sc) != VB_OK)
            return failf("no_fit", "the fit needs at least two N and two V* values that solve (%d of %d beds solved)", ok, nN * nV);
        scaling_fit_json(&sc);
        if ((st = j_end()) != 0) return st;
        line = j_text(&n);
        memcpy(fitline, line, n);
        fitline[n] = '\0';
        j_reset();
    }
    so.Ns = Ns;
    so.nN = nN;
    so.Vs = Vs;
    so.nV = nV;
    so.grid = grid;
    so.fitline = fitline;
    so.freqs = sine ? grid_f : NULL;
    so.amps = sine ? grid_A : NULL;
    so.d = a.num[S_D];
    return outputs_write(o, 2, force); /* files first, stdout last: when a file cannot be written, stdout stays empty */
}

