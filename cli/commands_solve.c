/* The commands that print one bed's results (cli/commands.h): solve, profile, ie and target. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "commands.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bed.h"
#include "options.h"
#include "fitnote.h"
#include "measured.h"
#include "output.h"
#include "results.h"

int cmd_solve(int argc, char **argv)
{
    cli_args a;
    cli_bed b;
    vb_result r;
    vb_profile prof;
    double t_us = 0.0;
    int st;
    if ((st = parse_args(argc, argv, &a)) != 0 || (st = build_bed(&a, &b, 0)) != 0) return st;
    cli_profile_init(&prof);
    if (solve_repeated(&b, &r, a.given[S_BULK] ? NULL : &prof, &t_us) != VB_OK) return fail_result(&r);
    phys_assess(&b, &r);
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_solution(&b.p, &r, t_us, a.given[S_BULK] ? 0 : prof.count);
    j_inputs(&b.p, 1);
    j_physical(&b.ph, &b.p, &r);
    j_sensitivity(&b.ph, &b.p, &r);
    return emit_result();
}

/* profile: the rows run every dz from 0 to the profile's end: z_top; for an open cell where its analytic
   tail starts; for a Knudsen tail up to z_top as well (it is defined above z_c without limit). */
static double profile_end(const vb_params *p, const vb_profile *prof)
{
    if (!prof->has_tail) return prof->z_top;
    return p->z_top == VB_ZTOP_OPEN ? prof->z_c : fmax(p->z_top, prof->z_c);
}

/* The '# ' lines before profile's CSV: the bed, the units and the bulk results. */
static void profile_header(const cli_bed *b, const vb_result *r, double dz, double zend)
{
    const vb_params *p = &b->p;
    char top[40];
    int k, any = 0;
    if (p->z_top == VB_ZTOP_OPEN) strcpy(top, "open");
    else snprintf(top, sizeof top, "%.15g%s", p->z_top, p->lid ? " (lid)" : " (truncation)");
    printf("# vibrobed %s profile: packing fraction eta and granular temperature T* against height z*\n", vb_version());
    printf("# units: z* = z/d (z* = 0 is the centre of a grain resting on the base: (z* + 1/2) d above the base "
           "plane), T* = T/(g d), eta dimensionless; kn_v = sqrt(pi)/(24 eta T*) and kn_r = sqrt(pi)/(24 eta R*) are "
           "the local Knudsen numbers of the paper's section 5 (above 1: collisionless), mfp the mean free path "
           "1/(6 sqrt(2) eta g0) in grain diameters\n");
    printf("# bed: N %.15g, R* %.15g, V* %.15g, e %.15g, e_w %.15g, e_b %.15g\n", p->N, p->R, p->V, p->e, p->e_w, p->e_b);
    printf("# model: flux %s, input %s, eos %s, top %s, ztop %s, rtol %.3g, wall-loss %s\n", FLUX_NAMES[p->flux],
           INPUT_NAMES[p->input], EOS_NAMES[p->eos], TOP_NAMES[p->top], top, params_in_force(p).rtol, WALL_NAMES[p->wall_loss]);
    if (b->ph.have) {
        printf("# physical: d %.15g m, R %.15g m, g %.15g m/s^2", b->ph.d, b->ph.R, b->ph.g);
        if (b->ph.have_base) printf(", freq %.15g Hz, amp %.15g m", b->ph.freq, b->ph.amp);
        printf(", centre of mass %.15g m (from a resting grain's centre, z* = 0, as solve's zm_m; %.15g m above the base plane), "
               "T_m %.15g m^2/s^2\n", r->zm * b->ph.d, (r->zm + 0.5) * b->ph.d, r->Tm * b->ph.g * b->ph.d);
        printf("# SI columns: height_m = z* d (the same origin), T_m2_s2 = T* g d, mfp_m = mfp d\n");
    }
    printf("# result: eta0 %.15g, T0* %.15g, z_m* %.15g (+- %.3e), T_m* %.15g (+- %.3e), N %.15g, eta_max %.15g, "
           "top_weight %.3e, warnings ", r->eta0, r->T0, r->zm, r->err_zm, r->Tm, r->err_Tm, r->N, r->eta_max, r->top_weight);
    for (k = 0; k < 30; ++k)
        if ((r->warnings & (1 << k)) && vb_warning_name(1 << k)) printf("%s%s", any++ ? "," : "", vb_warning_name(1 << k));
    printf("%s\n", any ? "" : "none");
    for (k = 0; k < 30; ++k)
        if ((r->warnings & (1 << k)) && vb_warning_name(1 << k))
            printf("# warning %s: %s\n", vb_warning_name(1 << k), vb_warning_string(1 << k));
    printf("# regime: kn_v %.4g at the base, %.4g at z_m*; mean free path at the base %.4g d (%.4g R); ", r->kn_v_base,
           r->kn_v_zm, r->mfp_base, r->mfp_base / p->R);
    if (r->z_kn >= 0.0) printf("collisionless (kn_v > 1) above z* = %.4g: %.4g of the grains\n", r->z_kn, r->collisionless_share);
    else printf("kn_v stays below 1 up to the top\n");
    if (cli_implausible()[0]) printf("# implausible: %s\n", cli_implausible());
    printf("# rows: z* from 0 to %.15g every %.15g\n", zend, dz);
}

/* One pass over the rows: checks (print = 0) that every value is finite, or prints one column of the JSON
   arrays (col 0 z, 1 eta, 2 T, 3 kn_v, 4 kn_r, 5 mfp; with physical inputs (d > 0) 6 height_m, 7 T_m2_s2, 8 mfp_m) or
   (col < 0) the CSV rows. The local Knudsen numbers and mean free path are section 5's (vb_knudsen_v,
   vb_knudsen_r, vb_mean_free_path). Returns 0, or 1 for a non-finite value. */
static int profile_rows(const vb_profile *prof, double R, double d, double gd, double dz, double zend, long n, int col,
                        int print)
{
    long i;
    for (i = 0; i <= n; ++i) {
        double z = i * dz, v[9];
        if (z > zend) z = zend;
        v[0] = z;
        if (vb_profile_eval(prof, z, &v[1], &v[2]) != VB_OK || !isfinite(v[1]) || !isfinite(v[2])) return 1;
        v[3] = vb_knudsen_v(v[1], v[2]);
        v[4] = vb_knudsen_r(v[1], R);
        v[5] = vb_mean_free_path(v[1]);
        v[6] = z * d;
        v[7] = v[2] * gd;
        v[8] = v[5] * d;
        if (!isfinite(v[3]) || !isfinite(v[4]) || !isfinite(v[5])) return 1;
        if (!isfinite(v[6]) || !isfinite(v[7]) || !isfinite(v[8])) return 2; /* the SI columns overflow: the inputs */
        if (!print) continue;
        if (col < 0 && d > 0.0)
            printf("%.6g,%.10g,%.10g,%.6g,%.6g,%.6g,%.6g,%.10g,%.6g\n", v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]);
        else if (col < 0) printf("%.6g,%.10g,%.10g,%.6g,%.6g,%.6g\n", v[0], v[1], v[2], v[3], v[4], v[5]);
        else j_num(NULL, v[col], col < 3 || col == 7 ? "%.10g" : "%.6g");
    }
    return 0;
}

int cmd_profile(int argc, char **argv)
{
    static const char *const cols[] = {"z", "eta", "T", "kn_v", "kn_r", "mfp", "height_m", "T_m2_s2", "mfp_m"};
    cli_args a;
    cli_bed b;
    vb_result r;
    vb_profile prof;
    double t_us = 0.0, dz, zend, d, gd;
    long n;
    int st, c;
    if ((st = parse_args(argc, argv, &a)) != 0 || (st = build_bed(&a, &b, 0)) != 0) return st;
    if (a.given[S_DZ] && a.given[S_DZ_M]) return fail("invalid_argument", "give the step once: --dz (in d) or --dz-m (in m)");
    if (a.given[S_DZ_M] && !b.ph.have) return fail("invalid_argument", "--dz-m (a step in metres) needs --d");
    if (a.given[S_DZ] && b.ph.have && a.num[S_DZ] < 0.01)
        return failf("invalid_argument", "--dz %g is in grain diameters (%g m here): for a step in metres give --dz-m %g",
                     a.num[S_DZ], a.num[S_DZ] * b.ph.d, a.num[S_DZ]);
    if (a.given[S_DZ_M] && a.num[S_DZ_M] < 0.01 * b.ph.d)
        return failf("invalid_argument", "--dz-m %g is below a hundredth of a grain (d = %g m): a step that fine resolves "
                     "nothing the model has", a.num[S_DZ_M], b.ph.d);
    dz = a.given[S_DZ_M] ? a.num[S_DZ_M] / b.ph.d : a.given[S_DZ] ? a.num[S_DZ] : 0.25;
    d = b.ph.have ? b.ph.d : 0.0;
    gd = b.ph.have ? b.ph.g * b.ph.d : 0.0;
    if (a.given[S_NOHEADER] && a.choice[S_FORMAT] == 1) return fail("invalid_argument", "--no-header is for --format csv");
    cli_profile_init(&prof);
    if (solve_repeated(&b, &r, &prof, &t_us) != VB_OK) return fail_result(&r);
    phys_assess(&b, &r);
    zend = profile_end(&b.p, &prof);
    if (!(zend / dz <= CLI_MAX_ROWS)) return fail("invalid_argument", "--dz is too small for this z_top (over 10^7 rows)");
    n = (long)floor(zend / dz + 1e-9);
    if ((st = profile_rows(&prof, b.p.R, d, gd, dz, zend, n, 0, 0)) != 0)
        return st == 2 ? fail("invalid_argument", "the SI columns overflow (T* g d or z* d is not finite): --g, --d are out of range")
                       : fail("nonfinite", "the profile holds a non-finite value");
    if (a.choice[S_FORMAT] == 0) {
        if (!a.given[S_NOHEADER]) profile_header(&b, &r, dz, zend);
        printf(d > 0.0 ? "z,eta,T,kn_v,kn_r,mfp,height_m,T_m2_s2,mfp_m\n" : "z,eta,T,kn_v,kn_r,mfp\n");
        profile_rows(&prof, b.p.R, d, gd, dz, zend, n, -1, 1);
        return 0;
    }
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_solution(&b.p, &r, t_us, prof.count);
    j_inputs(&b.p, 1);
    j_physical(&b.ph, &b.p, &r);
    j_num("dz", dz, "%.15g");
    j_long("n_rows", n + 1);
    if ((st = j_check()) != 0) return st;
    j_stream(stdout);                                    /* the arrays can be long: stream them */
    for (c = 0; c < (d > 0.0 ? 9 : 6); ++c) {
        j_open(cols[c], '[');
        profile_rows(&prof, b.p.R, d, gd, dz, zend, n, c, 1);
        j_close(']');
    }
    j_close('}');
    j_put("\n", 1);
    j_flush();
    j_reset();
    return 0;
}

/* The energy input refused: its domain, or a value that overflows (invalid_argument too, as for every command
   whose result cannot be stated). */
static int ie_refused(int st, double T, double V, double e_b)
{
    if (st != VB_ERR_INVALID_ARGUMENT) return fail_status(st);
    if (T > 0.0 && V >= 0.0 && e_b > 0.0 && e_b <= 1.0)
        return fail("invalid_argument", "the inputs give a non-finite result (ie overflows): they are out of range");
    return fail("invalid_argument", "ie needs --T > 0, --V >= 0 and --eb in (0, 1]");
}

int cmd_ie(int argc, char **argv)
{
    cli_args a;
    vb_params p = vb_params_default();
    double ie, T, V;
    int st;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    if (!a.given[S_T] || !a.given[S_V])
        return failf("invalid_argument", "ie needs --T and --V: %s missing",
                     a.given[S_V] ? "--T (the base temperature T*) is" : a.given[S_T] ? "--V (the base velocity V*) is"
                                                                          : "both are");
    T = a.num[S_T];
    V = a.num[S_V];
    if (a.given[S_EB]) p.e_b = a.num[S_EB];
    p.input = (vb_energy_input)a.choice[S_INPUT];
    if (p.input == VB_INPUT_WH_TABLE || p.input == VB_INPUT_SINE) {
        /* the tables: the same domain checks as vb_energy_input_eval, then a lookup */
        st = vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, T, V, p.e_b, &ie);
        if (st != VB_OK) return ie_refused(st, T, V, p.e_b);
        if ((st = attach_table(&p)) != 0) return st;
        ie = vb_ie_table_eval(p.ie_table, T, V);
    } else {
        st = vb_energy_input_eval(p.input, T, V, p.e_b, &ie);
        if (st != VB_OK) return ie_refused(st, T, V, p.e_b);
    }
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_str("input", INPUT_NAMES[p.input]);
    j_num("T", T, "%.15g");
    j_num("V", V, "%.15g");
    j_num("eb", p.e_b, "%.15g");
    j_num("ie", ie, "%.17g");
    return emit_result();
}

/* target: the V* (and, with --freq and --d, the amplitude) that gives --zm or --Tm. --V is the start guess.
   Counters (n_rhs, n_shots, n_steps) add up all solves made; time_us is the median over --repeat. */
int cmd_target(int argc, char **argv)
{
    static double times[CLI_MAX_REPEAT];
    cli_args a;
    cli_bed b;
    vb_params op;
    vb_result r;
    double value, omega;
    long k;
    int st, zm;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    zm = a.given[S_ZM] || a.given[S_ZM_M];
    if (a.given[S_ZM] && a.given[S_ZM_M]) return fail("invalid_argument", "give the height once: --zm (in d) or --zm-m (in m)");
    if (zm == a.given[S_TM])
        return fail("invalid_argument", zm ? "target needs exactly one of --zm (or --zm-m) and --Tm: both are given"
                                           : "target needs exactly one of --zm (or --zm-m, in metres) and --Tm (the target "
                                             "z_m* or T_m*): neither is given");
    if (a.given[S_ZM_M] && !a.given[S_D]) return fail("invalid_argument", "--zm-m (a height in metres) needs --d");
    if (a.given[S_AMP]) return fail("invalid_argument", "target finds the amplitude: give --freq and --d, not --amp");
    if (a.given[S_FREQ] && !a.given[S_D])
        return fail("invalid_argument", "the amplitude needs --freq and --d, both positive: --d (the grain diameter) is missing");
    if ((st = build_bed(&a, &b, 1)) != 0) return st;
    value = a.given[S_ZM_M] ? a.num[S_ZM_M] / b.ph.d : zm ? a.num[S_ZM] : a.num[S_TM];
    omega = 2.0 * CLI_PI * a.num[S_FREQ];
    if (zm && b.p.lid && !(value < b.p.z_top))
        return failf("invalid_argument", "--zm %g is at or above the lid (z_top %g): a bed's centre of mass lies below "
                     "its lid", value, b.p.z_top);
    if (a.given[S_FREQ]) {
        /* the answer lies in [VB_TARGET_V_MIN, VB_TARGET_V_MAX]: its amplitude and acceleration must be
           printable for every V* there, so inputs that overflow are refused before the search */
        double lo = vb_amplitude_from_V(VB_TARGET_V_MIN, a.num[S_FREQ], b.ph.d, b.ph.g);
        double hi = vb_amplitude_from_V(VB_TARGET_V_MAX, a.num[S_FREQ], b.ph.d, b.ph.g);
        if (!(lo > 0.0) || !isfinite(hi * omega * omega) || !isfinite(omega * hi))
            return failf("invalid_argument", "--freq %g and --d %g: the base amplitude A0 (or A0 omega^2) for V* in "
                         "[%g, %g] overflows or vanishes", a.num[S_FREQ], b.ph.d, VB_TARGET_V_MIN, VB_TARGET_V_MAX);
    }
    op = b.p;
    for (k = 0; k < b.repeat; ++k) {
        double t0 = now_us();
        st = vb_solve_target(&b.p, zm ? VB_TARGET_ZM : VB_TARGET_TM, value, a.given[S_V] ? b.p.V : 0.0, &op, &r);
        times[k] = now_us() - t0;
        if (st != VB_OK) break;
    }
    if (st == VB_ERR_TARGET_OUT_OF_REACH) { /* the nearest reachable bed, as keys: its V*, amplitude, z_m*, T_m* */
        vb_result rn;
        char msg[480];
        double V_lo = 0.0, lo = 0.0, V_hi = 0.0, hi = 0.0;
        int have_near = vb_solve(&op, &rn, NULL) == VB_OK;
        /* and the whole range reachable, both ends (two more searches) */
        int have_range = vb_target_range(&b.p, zm ? VB_TARGET_ZM : VB_TARGET_TM, &V_lo, &lo, &V_hi, &hi) == VB_OK;
        if (have_near) {
            double got = zm ? rn.zm : rn.Tm;
            int n = snprintf(msg, sizeof msg, "the target %s %.6g is %s than any this bed reaches for V* in [1e-3, 1e3]: "
                             "the nearest reachable is %.6g, at V* = %.6g (z_m* = %.6g, T_m* = %.6g)", zm ? "z_m*" : "T_m*",
                             value, value < got ? "lower" : "higher", got, op.V, rn.zm, rn.Tm);
            if (have_range && n > 0 && (size_t)n < sizeof msg)
                n += snprintf(msg + n, sizeof msg - (size_t)n, "; reachable: %.6g (V* %.6g) to %.6g (V* %.6g)", lo, V_lo, hi, V_hi);
            /* --zm is in grain diameters: below one, with --d given, a height in metres is the likely slip */
            if (zm && value < 1.0 && a.given[S_D] && !a.given[S_ZM_M] && n > 0 && (size_t)n < sizeof msg)
                snprintf(msg + n, sizeof msg - (size_t)n, " (--zm is in grain diameters: for a height in metres, --zm-m)");
        }
        else
            snprintf(msg, sizeof msg, "%s (nearest reachable: V* = %.6g)", vb_status_string(st), op.V);
        j_reset();
        j_open(NULL, '{');
        j_str("status", vb_status_name(st));
        j_str("error", msg);
        j_num("V_nearest", op.V, "%.10g");
        if (have_near) j_str("side", value < (zm ? rn.zm : rn.Tm) ? "below" : "above"); /* the target against the reachable */
        if (a.given[S_FREQ]) j_num("amp_nearest", vb_amplitude_from_V(op.V, a.num[S_FREQ], b.ph.d, b.ph.g), "%.10g");
        if (have_near) {
            j_num("zm_nearest", rn.zm, "%.10g");
            j_num("Tm_nearest", rn.Tm, "%.10g");
            if (b.ph.have) j_num("zm_nearest_m", rn.zm * b.ph.d, "%.10g");
        }
        if (have_range) { /* the reachable range: the quantity's least and most, and the V* of each */
            j_num(zm ? "zm_min" : "Tm_min", lo, "%.10g");
            j_num(zm ? "zm_max" : "Tm_max", hi, "%.10g");
            j_num("V_min", V_lo, "%.10g");
            j_num("V_max", V_hi, "%.10g");
            if (a.given[S_FREQ]) {
                j_num("amp_min", vb_amplitude_from_V(V_lo, a.num[S_FREQ], b.ph.d, b.ph.g), "%.10g");
                j_num("amp_max", vb_amplitude_from_V(V_hi, a.num[S_FREQ], b.ph.d, b.ph.g), "%.10g");
            }
            if (zm && b.ph.have) {
                j_num("zm_min_m", lo * b.ph.d, "%.10g");
                j_num("zm_max_m", hi * b.ph.d, "%.10g");
            }
        }
        return emit_error(vb_status_name(st));
    }
    if (st != VB_OK) return fail_result(&r);
    b.p = op; /* the bed at the answer, for the physical inputs' assessment */
    if (a.given[S_FREQ]) {
        b.ph.freq = a.num[S_FREQ];
        b.ph.amp = vb_amplitude_from_V(op.V, b.ph.freq, b.ph.d, b.ph.g);
        b.ph.have_base = 1;
        /* as solve's physical inputs: a sinusoid whose peak acceleration is below g never lifts a grain */
        if (!(b.ph.amp * omega * omega > b.ph.g))
            return failf("not_fluidized", "V* = %.6g needs amplitude %.6g at %g Hz, whose peak acceleration A0 omega^2 "
                         "= %.4g g does not exceed g: a sinusoidal base cannot fluidize the bed there",
                         op.V, b.ph.amp, b.ph.freq, b.ph.amp * omega * omega / b.ph.g);
    }
    phys_assess(&b, &r); /* the shaking the answer needs, and the bed's height */
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_str("target", zm ? "zm" : "Tm");
    j_num("value", value, "%.15g");
    j_num("V", op.V, "%.15g");
    if (a.given[S_FREQ]) j_num("amp", b.ph.amp, "%.15g");
    j_solution(&op, &r, median(times, b.repeat), 0);
    j_inputs(&op, 0);
    j_physical(&b.ph, &op, &r);
    return emit_result();
}


/* the fit's report beside the solve: values and sigmas (in SI too when the bed was: the amplitude at the given
   frequency for V*, the radius in metres for R*), correlation, condition, chi^2 and why it is not sharp */
static void j_fit(const cli_bed *b, int mask, const vb_fit_result *fr, const char *what)
{
    int k;
    j_open("fit", '[');
    for (k = 0; k < VB_PARAM_COUNT; ++k)
        if (mask & (1 << k)) j_str(NULL, vb_choice_name(VB_CHOICE_PARAM, k));
    j_close(']');
    j_open("value", '{');
    for (k = 0; k < VB_PARAM_COUNT; ++k)
        if (mask & (1 << k)) j_num(vb_choice_name(VB_CHOICE_PARAM, k), fr->value[k], "%.10g");
    j_close('}');
    j_open("sigma", '{');
    for (k = 0; k < VB_PARAM_COUNT; ++k)
        if (mask & (1 << k)) j_num(vb_choice_name(VB_CHOICE_PARAM, k), fr->sigma[k], "%.3e");
    j_close('}');
    if (b->ph.have && (((mask & (1 << VB_PARAM_V)) && b->ph.have_base) || (mask & (1 << VB_PARAM_R)))) {
        /* A0 = sqrt(2) V* sqrt(g d)/omega and R = R* d are linear in the fitted ones: sigma scales alike */
        double amp = vb_amplitude_from_V(fr->value[VB_PARAM_V], b->ph.freq, b->ph.d, b->ph.g);
        j_open("value_physical", '{');
        if ((mask & (1 << VB_PARAM_V)) && b->ph.have_base) j_num("amp_m", amp, "%.10g");
        if (mask & (1 << VB_PARAM_R)) j_num("R_m", fr->value[VB_PARAM_R] * b->ph.d, "%.10g");
        j_close('}');
        j_open("sigma_physical", '{');
        if ((mask & (1 << VB_PARAM_V)) && b->ph.have_base) j_num("amp_m", amp * fr->sigma[VB_PARAM_V] / fr->value[VB_PARAM_V], "%.3e");
        if (mask & (1 << VB_PARAM_R)) j_num("R_m", fr->sigma[VB_PARAM_R] * b->ph.d, "%.3e");
        j_close('}');
    }
    j_num("correlation", fr->correlation, "%.6f");
    j_num("condition", fr->condition, "%.4g");
    j_num("chi2", fr->chi2, "%.3e");
    j_long("measurements", fr->measurements);
    j_long("dof", fr->dof);
    j_long("iterations", fr->iterations);
    j_open("fit_warnings", '[');
    for (k = 0; k < FIT_WARNING_BITS; ++k)
        if (fr->warnings & (1 << k)) j_str(NULL, fit_warning_word(k));
    j_close(']');
    if (fr->warnings & VB_FIT_WARN_COLLISIONLESS) j_long("collisionless_measurements", fr->collisionless);
    if (fr->warnings) {
        char msg[1024];
        fit_warning_message(fr, what, msg, sizeof msg);
        j_str("fit_warning_message", msg);
    }
}

/* fit: the inputs named by --fit that bring the model's z_m*, T_m* (vb_fit) or profile (vb_fit_profile,
   --profile-data) to the measured ones. */
int cmd_fit(int argc, char **argv)
{
    cli_args a;
    cli_bed b;
    cli_measured data;
    vb_params fitted;
    vb_fit_result fr;
    double zm = 0.0, ezm = 0.0, Tm = 0.0, eTm = 0.0, t0, t_us = 0.0;
    int st, mask, k, nfit = 0, nmeas, profile;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    if (!a.given[S_FITP]) return fail("invalid_argument", "fit needs --fit with a comma list of V, N, R, e, ew, eb (the inputs to fit)");
    if ((mask = vb_param_mask_parse(a.text[S_FITP])) < 0 || strcmp(a.text[S_FITP], "all") == 0)
        return failf("invalid_argument", "--fit '%s': give one to three of V, N, R, e, ew, eb, comma separated", a.text[S_FITP]);
    {
        int words = 1;
        const char *c;
        for (c = a.text[S_FITP]; *c; ++c) words += *c == ',';
        for (k = 0; k < VB_PARAM_COUNT; ++k) words -= (mask >> k) & 1;
        if (words != 0) return failf("invalid_argument", "--fit '%s' names an input twice", a.text[S_FITP]);
    }
    for (k = 0; k < VB_PARAM_COUNT; ++k) nfit += (mask >> k) & 1;
    profile = a.given[S_PROFILE_DATA];
    if (profile && (a.given[S_ZM] || a.given[S_ZM_M] || a.given[S_TM] || a.given[S_ZM_ERR] || a.given[S_ZM_M_ERR] || a.given[S_TM_ERR]))
        return fail("invalid_argument", "give the measurements once: a profile (--profile-data) or the bulk numbers (--zm, --Tm)");
    if (!profile && (a.given[S_ETA_ERR] || a.given[S_T_ERR]))
        return failf("invalid_argument", "--%s is the error of a measured profile's values: it needs --profile-data",
                     a.given[S_ETA_ERR] ? "eta-err" : "T-err");
    if ((st = build_bed(&a, &b, 0)) != 0) return st;
    if ((mask & (1 << VB_PARAM_EB)) && (b.p.input == VB_INPUT_WH_TABLE || b.p.input == VB_INPUT_SINE))
        return fail("invalid_argument", "--fit eb needs a closed-form input (--input wh, richman or kumaran): a "
                    "tabulated input's table is for one e_b");
    if (profile) {
        vb_profile_node *nodes;
        if (nfit > 3) return failf("invalid_argument", "--fit %s names %d inputs: a profile fits at most three", a.text[S_FITP], nfit);
        if ((st = measured_read(a.text[S_PROFILE_DATA], &b.ph, a.given[S_ETA_ERR] ? a.num[S_ETA_ERR] : 0.0,
                                a.given[S_T_ERR] ? a.num[S_T_ERR] : 0.0, &data)) != 0)
            return st;
        nmeas = data.n_eta + data.n_T;
        for (k = 0; k < data.rows; ++k) {
            int used = (isfinite(data.eta[k]) && data.err_eta[k] > 0.0) || (isfinite(data.T[k]) && data.err_T[k] > 0.0);
            if (used && (data.z[k] < 0.0 || (b.p.z_top > 0.0 && data.z[k] > b.p.z_top))) {
                double zk = data.z[k], top = b.p.z_top;
                measured_free(&data);
                return failf("invalid_argument", "--profile-data: data row %d is at z* = %.6g, outside the cell's [0, "
                             "%.6g] (z* = 0 is a resting grain's centre)", k + 1, zk, top > 0.0 ? top : HUGE_VAL);
            }
        }
        if (nfit > nmeas) {
            measured_free(&data);
            return failf("invalid_argument", "--fit %s names %d inputs but the profile holds %d measurement%s",
                         a.text[S_FITP], nfit, nmeas, nmeas == 1 ? "" : "s");
        }
        /* 1 + fitted profiles, each of a shot's steps at most: always enough (calloc: pages touched as used) */
        if (!(nodes = (vb_profile_node *)calloc((size_t)(nfit + 1) * VB_MAX_STEPS, sizeof *nodes))) {
            measured_free(&data);
            return fail("out_of_memory", "no memory for the fit's profiles");
        }
        t0 = now_us();
        st = vb_fit_profile(&b.p, mask, &data.d, nodes, (int)((nfit + 1) * VB_MAX_STEPS), &fitted, &fr);
        t_us = now_us() - t0;
        free(nodes);
        measured_free(&data);
    } else {
        if (a.given[S_ZM] && a.given[S_ZM_M]) return fail("invalid_argument", "give the height once: --zm (in d) or --zm-m (in m)");
        if (a.given[S_ZM_M] && !b.ph.have) return fail("invalid_argument", "--zm-m (a height in metres) needs --d");
        if (a.given[S_ZM] != a.given[S_ZM_ERR] && !a.given[S_ZM_M])
            return fail("invalid_argument", "--zm needs its standard error --zm-err (and --zm-err a --zm)");
        if (a.given[S_ZM_M] != a.given[S_ZM_M_ERR]) return fail("invalid_argument", "--zm-m needs its standard error --zm-m-err");
        if (a.given[S_TM] != a.given[S_TM_ERR]) return fail("invalid_argument", "--Tm needs its standard error --Tm-err");
        if (a.given[S_ZM]) zm = a.num[S_ZM], ezm = a.num[S_ZM_ERR];
        if (a.given[S_ZM_M]) zm = a.num[S_ZM_M] / b.ph.d, ezm = a.num[S_ZM_M_ERR] / b.ph.d;
        if (a.given[S_TM]) Tm = a.num[S_TM], eTm = a.num[S_TM_ERR];
        if (!(ezm > 0.0) && !(eTm > 0.0))
            return fail("invalid_argument", "fit needs a measurement: --zm (or --zm-m) and/or --Tm, each with its error, "
                        "or a profile (--profile-data)");
        nmeas = (ezm > 0.0) + (eTm > 0.0);
        if (nfit > nmeas)
            return failf("invalid_argument", "--fit %s names %d inputs but there %s %d measurement%s: at most as many "
                         "inputs as measurements can be fitted", a.text[S_FITP], nfit, nmeas == 1 ? "is" : "are", nmeas,
                         nmeas == 1 ? "" : "s");
        t0 = now_us();
        st = vb_fit(&b.p, mask, zm, ezm, Tm, eTm, &fitted, &fr);
        t_us = now_us() - t0;
    }
    if (st == VB_ERR_TARGET_OUT_OF_REACH || (st != VB_OK && fr.solve.status == VB_OK && st != VB_ERR_INVALID_ARGUMENT)) {
        char msg[1024];
        if (st == VB_ERR_TARGET_OUT_OF_REACH) fit_out_of_reach_message(&fr, profile, msg, sizeof msg);
        else fit_failure_message(st, &fr, msg, sizeof msg);
        return fail(vb_status_name(st), msg);
    }
    if (st != VB_OK) return fr.solve.status != VB_OK ? fail_result(&fr.solve) : fail_status(st);
    b.p = fitted;
    /* the fitted bed in SI: the amplitude that gives the fitted V* at the given frequency, the fitted radius */
    if (b.ph.have && b.ph.have_base && (mask & (1 << VB_PARAM_V)))
        b.ph.amp = vb_amplitude_from_V(fitted.V, b.ph.freq, b.ph.d, b.ph.g);
    if (b.ph.have && (mask & (1 << VB_PARAM_R))) b.ph.R = fitted.R * b.ph.d;
    phys_assess(&b, &fr.solve);
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_fit(&b, mask, &fr, profile ? "the profile" : "z_m* and T_m*");
    {
        vb_params solved = fitted; /* the fit's solves ran at rtol min(rtol, 1e-10): the solution's rtol */
        solved.rtol = fmin(fitted.rtol > 0.0 ? fitted.rtol : 1e-8, 1e-10);
        j_solution(&solved, &fr.solve, t_us, 0);
    }
    j_inputs(&fitted, 1);
    j_physical(&b.ph, &fitted, &fr.solve);
    return emit_result();
}
