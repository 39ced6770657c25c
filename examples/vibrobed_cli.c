/* vibrobed command-line front end: solve, profile and ie, for scripts.

     build/vibrobed solve   [--N 700] [--R 14] [--V 1.142] [--e 0.91] [--ew 0.68] [--eb 0.91]
                            [--flux brey|jenkins|fourier|fourier-nog0] [--input wh|richman|kumaran]
                            [--eos cs|ideal] [--ztop 50] [--rtol 1e-8] [--repeat K]
                            [--preset fast|default|precise] [--guess ETA0,T0[,J00,J01,J10,J11]] [--bulk]
                            [--top hydro|knudsen-v|knudsen-r] [--second auto|always|never]
                            [--d D --Rdim R --freq F --amp A0 [--g 9.81]]   (physical inputs instead of --R --V)
     build/vibrobed profile [same options] [--dz 0.25]          CSV: z,eta,T
     build/vibrobed ie --T 2 --V 1.1 [--eb 0.91] [--input wh|richman|kumaran]
     build/vibrobed target --zm Z | --Tm T [model options] [--V guess] [--Rdim R --d D] [--freq F --d D [--g G]]
     build/vibrobed init --out FILE --d D --rho RHO [model options] [--M count] [--seed S]   (LAMMPS data file)
     build/vibrobed scaling [--N 350,500,700,1000] [--V 0.74:1.544:6] [model options]   CSV grid + JSON exponents

   solve's "second" is null, or the model's other solution for the same bed ({"eta0","T0","zm","Tm","eta_max"}):
   near its capacity a bed can have two (--second: when to look; auto = when eta_max >= 0.12).
   Output is one JSON line (solve, ie) or CSV (profile). Any failure: a non-zero exit status and
   {"status":"<code name>","error":"<message>"} on stdout. Option names and JSON keys are a stable contract. */
#define _POSIX_C_SOURCE 199309L
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <float.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* the profile buffer: a shot never takes more than VB_MAX_STEPS steps, so this always suffices */
static vb_profile_node g_nodes[VB_MAX_STEPS];

#define CLI_MAX_REPEAT 100000

typedef struct cli_options {
    vb_params p;
    int have_R, have_V;
    double d, Rdim, freq, amp, g, Hdim;
    int have_phys, have_ztop;
    double ztop;
    long repeat;
    double dz;
    double T;     /* ie */
    int have_T;
    int bulk;     /* solve: do not record the profile */
    int have_rtol, preset;
    double zm_target, Tm_target; /* target: --zm / --Tm */
    int have_zm, have_Tm;
    const char *out;              /* init: --out, --rho, --M, --seed */
    double rho, M, seed;
    int have_M, have_seed;
} cli_options;

/* what parse() accepts: solve/profile options, ie's, and target's and init's on top of solve's */
enum { CLI_SOLVE = 0, CLI_IE = 1, CLI_TARGET = 2, CLI_INIT = 3 };

static void json_string(const char *s)
{
    putchar('"');
    for (; *s; ++s) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\') {
            putchar('\\');
            putchar(ch);
        } else if (ch < 0x20) {
            printf("\\u%04x", ch); /* control characters (an argument may hold a newline) */
        } else {
            putchar(ch);
        }
    }
    putchar('"');
}

static int fail(const char *status, const char *message, int code)
{
    printf("{\"status\":");
    json_string(status);
    printf(",\"error\":");
    json_string(message);
    printf("}\n");
    return code;
}

/* The JSON array of a result's warning names, e.g. ["top_truncation"] or []. */
static void json_warnings(int bits, char *out, size_t size)
{
    size_t n = 0;
    int k;
    n += (size_t)snprintf(out + n, size - n, "[");
    for (k = 0; k < 30 && n < size; ++k) {
        int b = 1 << k;
        if ((bits & b) && vb_warning_name(b))
            n += (size_t)snprintf(out + n, size - n, "%s\"%s\"", n > 1 ? "," : "", vb_warning_name(b));
    }
    if (n < size) snprintf(out + n, size - n, "]");
}

static int fail_status(int st)
{
    return fail(vb_status_name(st), vb_status_string(st), 1);
}

/* A failed solve: its status line, with the capacity when the solve found one (too_dense). */
static int fail_result(const vb_result *r)
{
    if (r->N_max > 0.0) {
        printf("{\"status\":");
        json_string(vb_status_name(r->status));
        printf(",\"error\":");
        json_string(vb_status_string(r->status));
        printf(",\"N_max\":%.15g,\"err_N_max\":%.3e", r->N_max, r->err_N_max);
        if (r->fold_eta0 > 0.0) printf(",\"fold\":{\"eta0\":%.15g,\"T0\":%.15g}", r->fold_eta0, r->fold_T0);
        printf("}\n");
        return 1;
    }
    return fail_status(r->status);
}

static int parse_double(const char *opt, const char *text, double *out)
{
    char *end;
    char msg[256];
    double v;
    if (!text) {
        snprintf(msg, sizeof msg, "option %s needs a value", opt);
        fail("invalid_argument", msg, 2);
        return 0;
    }
    v = strtod(text, &end);
    if (end == text || *end != '\0') {
        snprintf(msg, sizeof msg, "option %s: '%s' is not a number", opt, text);
        fail("invalid_argument", msg, 2);
        return 0;
    }
    *out = v;
    return 1;
}

static int parse_choice(const char *opt, const char *text, const char *const *names, int n, int *out)
{
    char msg[256];
    int i;
    if (text)
        for (i = 0; i < n; ++i)
            if (strcmp(text, names[i]) == 0) {
                *out = i;
                return 1;
            }
    snprintf(msg, sizeof msg, "option %s: '%s' is not one of the accepted values", opt, text ? text : "(missing)");
    fail("invalid_argument", msg, 2);
    return 0;
}

static const char *const FLUX_NAMES[] = {"brey", "jenkins", "fourier", "fourier-nog0"};
static const char *const INPUT_NAMES[] = {"wh", "richman", "kumaran", "wh-table", "sine"};

/* --input wh-table | sine: the tabulated inputs need a table for the run's e_b, built once (the sine's takes
   a second or two: it is the exact sinusoidal base, evaluated ~1500 times) and shared read-only. */
static vb_ie_table g_table;
static int attach_table(vb_params *p)
{
    if (p->input != VB_INPUT_WH_TABLE && p->input != VB_INPUT_SINE) return 0;
    if (!(p->e_b > 0.0 && p->e_b <= 1.0)) return 0; /* reported by the parameter check */
    if (vb_ie_table_init(&g_table, p->input == VB_INPUT_SINE ? VB_IE_SINE : VB_IE_WARR_HUNTLEY, p->e_b) != VB_OK)
        return fail("invalid_argument", "cannot build the energy-input table for this e_b", 1);
    p->ie_table = &g_table;
    return 0;
}
static const char *const EOS_NAMES[] = {"cs", "ideal"};
static const char *const PRESET_NAMES[] = {"default", "fast", "precise", "paper"};
static const char *const TOP_NAMES[] = {"hydro", "knudsen-v", "knudsen-r"};
static const char *const SECOND_NAMES[] = {"auto", "always", "never"}; /* vb_second_check 0, 1, -1 */
static const char *const BRANCH_NAMES[] = {"loose", "dense"};

/* --guess ETA0,T0 or ETA0,T0,J00,J01,J10,J11 (the "jac" of a previous solve's JSON) */
static int parse_guess(const char *text, vb_params *p)
{
    double v[6];
    int n = 0;
    const char *s = text;
    char *end;
    if (!text) return 0;
    while (n < 6) {
        v[n] = strtod(s, &end);
        if (end == s) return 0;
        ++n;
        if (*end == '\0') break;
        if (*end != ',') return 0;
        s = end + 1;
    }
    if (*end != '\0' || (n != 2 && n != 6) || !(v[0] > 0.0 && v[0] < 0.25) || !(v[1] > 0.0) || v[1] != v[1]) return 0;
    p->guess_eta0 = v[0];
    p->guess_T0 = v[1];
    if (n == 6) {
        p->guess_jac[0][0] = v[2];
        p->guess_jac[0][1] = v[3];
        p->guess_jac[1][0] = v[4];
        p->guess_jac[1][1] = v[5];
    }
    return 1;
}

/* An integer option in [lo, hi] (given as a number). */
static int parse_count(const char *opt, const char *text, double lo, double hi, double *out)
{
    char msg[256];
    double x;
    if (!parse_double(opt, text, &x)) return 0;
    if (!(x >= lo && x <= hi) || x != floor(x)) {
        snprintf(msg, sizeof msg, "option %s needs an integer from %.0f to %.0f", opt, lo, hi);
        fail("invalid_argument", msg, 2);
        return 0;
    }
    *out = x;
    return 1;
}

/* Parse argv[2..] for a mode (CLI_*); returns 0 on success, else the exit code (the error line is already
   printed). target and init get the raw physical options (--d --Rdim --freq --amp --g) and check them. */
static int parse(int argc, char **argv, int mode, cli_options *o)
{
    int i;
    memset(o, 0, sizeof *o);
    o->p = vb_params_default();
    o->repeat = 1;
    o->dz = 0.25;
    for (i = 2; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x = 0.0;
        int c = 0;
        char msg[256];
#define NUM(name, field) \
    if (strcmp(a, name) == 0) { if (!parse_double(a, v, &x)) return 2; field = x; ++i; continue; }
        if (mode != CLI_IE) {
            NUM("--N", o->p.N)
            if (strcmp(a, "--R") == 0) { if (!parse_double(a, v, &x)) return 2; o->p.R = x; o->have_R = 1; ++i; continue; }
            NUM("--e", o->p.e)
            NUM("--ew", o->p.e_w)
            if (strcmp(a, "--ztop") == 0) {
                /* auto (or open): the open cell; else a height > 0 */
                if (v && (strcmp(v, "auto") == 0 || strcmp(v, "open") == 0)) x = VB_ZTOP_OPEN;
                else if (!parse_double(a, v, &x)) return 2;
                else if (!(x > 0.0)) return fail("invalid_argument", "option --ztop needs auto (the open cell) or a height > 0", 2);
                o->ztop = x;
                o->have_ztop = 1;
                ++i;
                continue;
            }
            if (strcmp(a, "--lid") == 0) { o->p.lid = 1; continue; }
            if (strcmp(a, "--rtol") == 0) { if (!parse_double(a, v, &x)) return 2; o->p.rtol = x; o->have_rtol = 1; ++i; continue; }
            if (strcmp(a, "--preset") == 0) { if (!parse_choice(a, v, PRESET_NAMES, 4, &c)) return 2; o->preset = c; ++i; continue; }
            if (strcmp(a, "--bulk") == 0) { o->bulk = 1; continue; }
            if (strcmp(a, "--top") == 0) { if (!parse_choice(a, v, TOP_NAMES, 3, &c)) return 2; o->p.top = (vb_top)c; ++i; continue; }
            if (strcmp(a, "--second") == 0) {
                if (!parse_choice(a, v, SECOND_NAMES, 3, &c)) return 2;
                o->p.second_check = c == 2 ? VB_SECOND_NEVER : (vb_second_check)c;
                ++i;
                continue;
            }
            if (strcmp(a, "--branch") == 0) { if (!parse_choice(a, v, BRANCH_NAMES, 2, &c)) return 2; o->p.branch = (vb_branch)c; ++i; continue; }
            if (strcmp(a, "--guess") == 0) {
                if (!parse_guess(v, &o->p))
                    return fail("invalid_argument", "option --guess needs ETA0,T0 (0 < ETA0 < 1/4, T0 > 0) or ETA0,T0,J00,J01,J10,J11", 2);
                ++i;
                continue;
            }
            NUM("--dz", o->dz)
            NUM("--d", o->d)
            NUM("--Rdim", o->Rdim)
            NUM("--freq", o->freq)
            NUM("--amp", o->amp)
            NUM("--g", o->g)
            NUM("--Hdim", o->Hdim)
            if (strcmp(a, "--repeat") == 0) {
                if (!parse_double(a, v, &x)) return 2;
                if (!(x >= 1 && x <= CLI_MAX_REPEAT) || x != (double)(long)x)
                    return fail("invalid_argument", "option --repeat needs an integer from 1 to 100000", 2);
                o->repeat = (long)x;
                ++i;
                continue;
            }
            if (strcmp(a, "--flux") == 0) { if (!parse_choice(a, v, FLUX_NAMES, 4, &c)) return 2; o->p.flux = (vb_flux_law)c; ++i; continue; }
            if (strcmp(a, "--eos") == 0) { if (!parse_choice(a, v, EOS_NAMES, 2, &c)) return 2; o->p.eos = (vb_eos)c; ++i; continue; }
            if (mode == CLI_TARGET) {
                if (strcmp(a, "--zm") == 0) { if (!parse_double(a, v, &x)) return 2; o->zm_target = x; o->have_zm = 1; ++i; continue; }
                if (strcmp(a, "--Tm") == 0) { if (!parse_double(a, v, &x)) return 2; o->Tm_target = x; o->have_Tm = 1; ++i; continue; }
            }
            if (mode == CLI_INIT) {
                if (strcmp(a, "--out") == 0) {
                    if (!v) return fail("invalid_argument", "option --out needs a value", 2);
                    o->out = v;
                    ++i;
                    continue;
                }
                NUM("--rho", o->rho)
                if (strcmp(a, "--M") == 0) { if (!parse_count(a, v, 1, 1e7, &o->M)) return 2; o->have_M = 1; ++i; continue; }
                if (strcmp(a, "--seed") == 0) { if (!parse_count(a, v, 0, 9007199254740992.0, &o->seed)) return 2; o->have_seed = 1; ++i; continue; }
            }
        } else {
            if (strcmp(a, "--T") == 0) { if (!parse_double(a, v, &x)) return 2; o->T = x; o->have_T = 1; ++i; continue; }
        }
        if (strcmp(a, "--V") == 0) { if (!parse_double(a, v, &x)) return 2; o->p.V = x; o->have_V = 1; ++i; continue; }
        NUM("--eb", o->p.e_b)
        if (strcmp(a, "--input") == 0) { if (!parse_choice(a, v, INPUT_NAMES, 5, &c)) return 2; o->p.input = (vb_energy_input)c; ++i; continue; }
#undef NUM
        snprintf(msg, sizeof msg, "unknown option '%s' for %s", a, argv[1]);
        return fail("unknown_option", msg, 2);
    }
    {
        double rtol = o->p.rtol; /* explicit --rtol and --ztop win over the preset */
        vb_params_preset(&o->p, (vb_preset)o->preset);
        if (o->have_rtol) o->p.rtol = rtol;
        if (o->have_ztop) o->p.z_top = o->ztop;
    }
    if (o->p.lid && o->p.z_top == VB_ZTOP_OPEN)
        return fail("invalid_argument", "--lid needs a lid height: --ztop Z (or --Hdim H with physical inputs)", 2);
    if (mode != CLI_IE) {
        int st = attach_table(&o->p);
        if (st) return st;
    }
    if (mode == CLI_TARGET || mode == CLI_INIT) return 0; /* they interpret the physical options themselves */
    o->have_phys = o->d != 0.0 || o->Rdim != 0.0 || o->freq != 0.0 || o->amp != 0.0 || o->g != 0.0 || o->Hdim != 0.0;
    if (o->have_phys) {
        vb_physical ph;
        int st;
        if (o->have_R || o->have_V)
            return fail("invalid_argument", "give either --R/--V or the physical --d --Rdim --freq --amp [--g], not both", 2);
        if (o->d == 0.0 || o->Rdim == 0.0 || o->freq == 0.0 || o->amp == 0.0)
            return fail("invalid_argument", "physical inputs need all of --d --Rdim --freq --amp (and optionally --g)", 2);
        if (o->g != 0.0 && !(o->g > 0.0)) return fail("invalid_argument", "--g must be positive", 2);
        if (o->Hdim != 0.0 && o->have_ztop)
            return fail("invalid_argument", "give either --Hdim (the lid's height) or --ztop, not both", 2);
        if (o->Hdim != 0.0 && !(o->Hdim > o->d && o->Hdim <= DBL_MAX))
            return fail("invalid_argument", "--Hdim (the lid's height above the base) must exceed the grain diameter --d", 2);
        memset(&ph, 0, sizeof ph);
        ph.d = o->d;
        ph.N = o->p.N;
        ph.R = o->Rdim;
        ph.freq = o->freq;
        ph.amp = o->amp;
        ph.g = o->g;
        ph.e = o->p.e;
        ph.e_w = o->p.e_w;
        ph.e_b = o->p.e_b;
        ph.H = o->Hdim;
        st = vb_params_from_physical(&ph, &o->p);
        if (st != VB_OK) return fail_status(st);
    }
    if (!(o->dz > 0.0) || !(o->dz <= DBL_MAX)) /* NaN and inf fail one of the two */
        return fail("invalid_argument", "--dz must be a positive, finite number", 2);
    return 0;
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Solve K times; the median wall time per solve goes to *time_us. Times live in a fixed array. */
static int solve_repeated(const cli_options *o, vb_result *r, vb_profile *prof, double *time_us)
{
    static double times[CLI_MAX_REPEAT];
    long k;
    int st = VB_OK;
    for (k = 0; k < o->repeat; ++k) {
        double t0 = now_us();
        st = vb_solve(&o->p, r, prof);
        times[k] = now_us() - t0;
        if (st != VB_OK) break;
    }
    if (st == VB_OK) {
        qsort(times, (size_t)o->repeat, sizeof times[0], cmp_double);
        *time_us = (o->repeat % 2) ? times[o->repeat / 2] : 0.5 * (times[o->repeat / 2 - 1] + times[o->repeat / 2]);
    }
    return st;
}

static int cmd_solve(int argc, char **argv)
{
    cli_options o;
    vb_result r;
    vb_profile prof;
    double t_us = 0.0;
    char zc[40], second[256], warn[256], ztop[40], nmax[80];
    int st = parse(argc, argv, 0, &o);
    if (st) return st;
    if (vb_params_problem(&o.p)) return fail("invalid_argument", vb_params_problem(&o.p), 1);
    vb_profile_init(&prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
    st = solve_repeated(&o, &r, o.bulk ? NULL : &prof, &t_us);
    if (st != VB_OK) return fail_result(&r);
    if (r.has_zc) snprintf(zc, sizeof zc, "%.15g", r.zc);
    else strcpy(zc, "null");
    if (r.second_solution && r.second_eta0 > 0.0)
        snprintf(second, sizeof second, "{\"eta0\":%.15g,\"T0\":%.15g,\"zm\":%.15g,\"Tm\":%.15g,\"eta_max\":%.15g}",
                 r.second_eta0, r.second_T0, r.second_zm, r.second_Tm, r.second_eta_max);
    else
        strcpy(second, "null");
    json_warnings(r.warnings, warn, sizeof warn);
    if (r.N_max > 0.0) snprintf(nmax, sizeof nmax, "%.15g,\"err_N_max\":%.3e", r.N_max, r.err_N_max);
    else strcpy(nmax, "null");
    if (o.p.z_top == VB_ZTOP_OPEN) strcpy(ztop, "\"open\"");
    else snprintf(ztop, sizeof ztop, "%.15g", o.p.z_top);
    printf("{\"status\":\"ok\",\"eta0\":%.15g,\"T0\":%.15g,\"dT0\":%.15g,\"zm\":%.15g,\"Tm\":%.15g,\"N\":%.15g,"
           "\"n_rhs\":%ld,\"n_rhs_last\":%ld,\"n_shots\":%ld,\"time_us\":%.1f,\"err_zm\":%.3e,\"err_Tm\":%.3e,"
           "\"flux_residual\":%.3e,\"number_residual\":%.3e,\"n_steps\":%ld,\"n_outer\":%d,\"second_solution\":%s,"
           "\"rtol\":%.3g,\"profile_nodes\":%d,\"jac\":[%.10g,%.10g,%.10g,%.10g],\"zc\":%s,\"eta_max\":%.15g,"
           "\"second\":%s,\"ztop\":%s,\"lid\":%s,\"top_weight\":%.3e,\"z_tail\":%.6g,\"trunc_zm\":%.3e,"
           "\"trunc_Tm\":%.3e,\"warnings\":%s,\"branch\":\"%s\",\"N_max\":%s,\"second_possible\":%s}\n",
           r.eta0, r.T0, r.dT0, r.zm, r.Tm, r.N, r.work.n_rhs, r.n_rhs_last, r.work.n_shots, t_us, r.err_zm, r.err_Tm,
           r.flux_residual, r.number_residual, r.work.n_steps, r.n_outer, r.second_solution ? "true" : "false",
           o.p.rtol == 0.0 ? 1e-8 : o.p.rtol, /* the tolerance in force: 0 means the default */
           o.bulk ? 0 : prof.count, r.jac[0][0], r.jac[0][1], r.jac[1][0], r.jac[1][1], zc, r.eta_max, second,
           ztop, o.p.lid ? "true" : "false", r.top_weight, r.z_tail, r.trunc_zm, r.trunc_Tm, warn,
           r.branch == VB_BRANCH_DENSE ? "dense" : "loose", nmax, r.second_possible ? "true" : "false");
    return 0;
}

static int cmd_profile(int argc, char **argv)
{
    cli_options o;
    vb_result r;
    vb_profile prof;
    double t_us = 0.0, z, zend;
    long i, n;
    int st = parse(argc, argv, 0, &o);
    if (st) return st;
    if (vb_params_problem(&o.p)) return fail("invalid_argument", vb_params_problem(&o.p), 1);
    vb_profile_init(&prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
    st = solve_repeated(&o, &r, &prof, &t_us);
    if (st != VB_OK) return fail_status(st);
    /* to z_top; a Knudsen tail is printed up to z_top as well (it is defined above z_c without limit) */
    zend = prof.has_tail ? (o.p.z_top == VB_ZTOP_OPEN ? prof.z_c : vb__max(o.p.z_top, prof.z_c)) : prof.z_top;
    if (!(zend / o.dz <= 1e7)) return fail("invalid_argument", "--dz is too small for this z_top (over 10^7 rows)", 2);
    n = (long)floor(zend / o.dz + 1e-9);
    printf("z,eta,T\n");
    for (i = 0; i <= n; ++i) {
        double eta, T;
        z = i * o.dz;
        if (z > zend) z = zend;
        if (vb_profile_eval(&prof, z, &eta, &T) != VB_OK) break;
        printf("%.6g,%.10g,%.10g\n", z, eta, T);
    }
    return 0;
}

static int cmd_ie(int argc, char **argv)
{
    cli_options o;
    double ie;
    int st = parse(argc, argv, 1, &o);
    if (st) return st;
    if (!o.have_T || !o.have_V) return fail("invalid_argument", "ie needs --T and --V", 2);
    if (o.p.input == VB_INPUT_WH_TABLE || o.p.input == VB_INPUT_SINE) {
        /* the tables: the same domain checks as vb_energy_input_eval, then a lookup */
        st = vb_energy_input_eval(VB_INPUT_WARR_HUNTLEY, o.T, o.p.V, o.p.e_b, &ie);
        if (st != VB_OK) return fail_status(st);
        if ((st = attach_table(&o.p)) != 0) return st;
        ie = vb_ie_table_eval(o.p.ie_table, o.T, o.p.V);
    } else {
        st = vb_energy_input_eval(o.p.input, o.T, o.p.V, o.p.e_b, &ie);
        if (st != VB_OK) return fail_status(st);
    }
    printf("{\"status\":\"ok\",\"input\":\"%s\",\"T\":%.15g,\"V\":%.15g,\"eb\":%.15g,\"ie\":%.17g}\n",
           INPUT_NAMES[o.p.input], o.T, o.p.V, o.p.e_b, ie);
    return 0;
}

/* A list "a,b,c" or a range "start:stop:count" (evenly spaced). Returns the count, 0 on a bad list. */
#define CLI_MAX_GRID 64
static int parse_list(const char *text, double *out)
{
    char *end;
    int n = 0;
    if (!text) return 0;
    if (strchr(text, ':')) {
        double a, b, k;
        a = strtod(text, &end);
        if (*end != ':') return 0;
        b = strtod(end + 1, &end);
        if (*end != ':') return 0;
        k = strtod(end + 1, &end);
        if (*end != '\0' || !(k >= 1 && k <= CLI_MAX_GRID) || k != (double)(int)k || !(a == a) || !(b == b)) return 0;
        for (n = 0; n < (int)k; ++n) out[n] = k == 1 ? a : a + (b - a) * n / (k - 1);
        return n;
    }
    for (;;) {
        if (n >= CLI_MAX_GRID) return 0;
        out[n++] = strtod(text, &end);
        if (end == text) return 0;
        if (*end == '\0') return n;
        if (*end != ',') return 0;
        text = end + 1;
    }
}

/* scaling: a grid of (N, V*) solved with warm starts, printed as CSV, then the log-log exponents as JSON. */
static int cmd_scaling(int argc, char **argv)
{
    static vb_result grid[CLI_MAX_GRID * CLI_MAX_GRID];
    static char *rest[256];
    double Ns[CLI_MAX_GRID] = {350, 500, 700, 1000}, Vs[CLI_MAX_GRID];
    int nN = 4, nV, i, j, k = 0, st;
    cli_options o;
    vb_scaling sc;
    nV = parse_list("0.74:1.544:6", Vs);
    if (argc > 250) return fail("invalid_argument", "too many arguments", 2);
    for (i = 0; i < argc; ++i) { /* take out --N and --V lists, hand the rest to the common parser */
        if ((strcmp(argv[i], "--N") == 0 || strcmp(argv[i], "--V") == 0) && i >= 2) {
            int isN = argv[i][2] == 'N', n = parse_list(i + 1 < argc ? argv[i + 1] : NULL, isN ? Ns : Vs);
            if (n < 1) return fail("invalid_argument", "--N and --V take a list a,b,c or a range start:stop:count (at most 64 values)", 2);
            if (isN) nN = n; else nV = n;
            ++i;
            continue;
        }
        rest[k++] = argv[i];
    }
    st = parse(k, rest, 0, &o);
    if (st) return st;
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j)
            if (!(Ns[i] > 0.0) || !(Vs[j] > 0.0)) return fail("invalid_argument", "grid values must be positive", 2);
    o.p.N = Ns[0];
    o.p.V = Vs[0];
    if (vb_params_problem(&o.p)) return fail("invalid_argument", vb_params_problem(&o.p), 1);
    vb_sweep(&o.p, Ns, nN, Vs, nV, grid);
    printf("N,V,status,zm,Tm,eta0,T0,zc\n");
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            if (r->status == VB_OK)
            {
                char zc[40] = "";
                if (r->has_zc) snprintf(zc, sizeof zc, "%.10g", r->zc);
                printf("%.10g,%.10g,ok,%.10g,%.10g,%.10g,%.10g,%s\n", Ns[i], Vs[j], r->zm, r->Tm, r->eta0, r->T0, zc);
            }
            else
                printf("%.10g,%.10g,%s,,,,,\n", Ns[i], Vs[j], vb_status_name(r->status));
        }
    st = vb_scaling_fit(Ns, nN, Vs, nV, grid, &sc);
    if (st != VB_OK) return fail("invalid_argument", "the grid needs at least two N and two V* values that solve", 1);
    printf("{\"status\":\"ok\",\"zm_N\":%.6g,\"zm_V\":%.6g,\"Tm_N\":%.6g,\"Tm_V\":%.6g,"
           "\"err_zm_N\":%.3g,\"err_zm_V\":%.3g,\"err_Tm_N\":%.3g,\"err_Tm_V\":%.3g,"
           "\"zm_N_range\":[%.4g,%.4g],\"zm_V_range\":[%.4g,%.4g],\"Tm_N_range\":[%.4g,%.4g],\"Tm_V_range\":[%.4g,%.4g],"
           "\"n_points\":%d}\n",
           sc.zm_N, sc.zm_V, sc.Tm_N, sc.Tm_V, sc.err_zm_N, sc.err_zm_V, sc.err_Tm_N, sc.err_Tm_V, sc.zm_N_lo, sc.zm_N_hi,
           sc.zm_V_lo, sc.zm_V_hi, sc.Tm_N_lo, sc.Tm_N_hi, sc.Tm_V_lo, sc.Tm_V_hi, sc.n_points);
    return 0;
}

/* The embedding commands: `target` (the inverse problem) and `init` (a LAMMPS data file in the steady state).

     build/vibrobed target --zm Z | --Tm T  [model options] [--V guess] [--Rdim R --d D] [--freq F --d D [--g G]]
         one JSON line: "target", "value", "V", "amp" (with --freq and --d), then the solve's keys
     build/vibrobed init --out FILE --d D --rho RHO [model options] [--Rdim R --freq F --amp A0] [--g G]
                         [--M count (default N)] [--seed S (default 1)]
         writes a LAMMPS data file (atom_style sphere; z from the base), prints one JSON line */

/* splitmix64 (Steele, Lea & Flood 2014) for --seed: small, well mixed, and reproducible everywhere. */
typedef struct cli_rng {
    uint64_t s;
} cli_rng;

static double cli_uniform(void *user)
{
    cli_rng *r = (cli_rng *)user;
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0); /* 53 bits: [0, 1) */
}

/* The solve's keys, as cmd_solve prints them (after "status" and the command's own keys). */
static void print_solution_keys(const vb_result *r, double t_us)
{
    printf("\"eta0\":%.15g,\"T0\":%.15g,\"dT0\":%.15g,\"zm\":%.15g,\"Tm\":%.15g,\"N\":%.15g,"
           "\"n_rhs\":%ld,\"n_rhs_last\":%ld,\"n_shots\":%ld,\"time_us\":%.1f,"
           "\"flux_residual\":%.3e,\"number_residual\":%.3e,\"n_steps\":%ld,\"n_outer\":%d,\"second_solution\":%s}\n",
           r->eta0, r->T0, r->dT0, r->zm, r->Tm, r->N, r->work.n_rhs, r->n_rhs_last, r->work.n_shots, t_us, r->flux_residual,
           r->number_residual, r->work.n_steps, r->n_outer, r->second_solution ? "true" : "false");
}

/* target: the V* (and, with --freq and --d, the amplitude) that gives --zm or --Tm. --V is the start guess.
   Counters (n_rhs, n_shots, n_steps) add up all solves made; time_us is the median over --repeat. */
static int cmd_target(int argc, char **argv)
{
    static double times[CLI_MAX_REPEAT];
    cli_options o;
    vb_params op, chk;
    vb_result r;
    vb_target_kind what;
    double value, amp = 0.0, t_us = 0.0, g;
    long k;
    int st = parse(argc, argv, CLI_TARGET, &o);
    if (st) return st;
    if (o.have_zm == o.have_Tm) return fail("invalid_argument", "target needs exactly one of --zm and --Tm", 2);
    if (o.amp != 0.0) return fail("invalid_argument", "target finds the amplitude: give --freq and --d, not --amp", 2);
    if (o.Rdim != 0.0) { /* the physical cell radius, with --d */
        if (o.have_R) return fail("invalid_argument", "give either --R or --Rdim with --d, not both", 2);
        if (!(o.d > 0.0) || !(o.Rdim > 0.0)) return fail("invalid_argument", "--Rdim needs --d, both positive", 2);
        o.p.R = o.Rdim / o.d;
    }
    if (o.freq != 0.0 && !(o.d > 0.0 && o.freq > 0.0))
        return fail("invalid_argument", "the amplitude needs --freq and --d, both positive", 2);
    if (o.g != 0.0 && !(o.g > 0.0)) return fail("invalid_argument", "--g must be positive", 2);
    g = o.g != 0.0 ? o.g : 9.81;
    what = o.have_zm ? VB_TARGET_ZM : VB_TARGET_TM;
    value = o.have_zm ? o.zm_target : o.Tm_target;
    if (!(value > 0.0) || value != value || value > 1e300)
        return fail("invalid_argument", o.have_zm ? "--zm must be positive" : "--Tm must be positive", 2);
    if (o.have_V && !(o.p.V > 0.0)) return fail("invalid_argument", "--V (the start guess) must be positive", 2);
    chk = o.p;
    chk.V = 1.0; /* V* is the unknown */
    if (vb_params_problem(&chk)) return fail("invalid_argument", vb_params_problem(&chk), 1);
    for (k = 0; k < o.repeat; ++k) {
        double t0 = now_us();
        st = vb_solve_target(&o.p, what, value, o.have_V ? o.p.V : 0.0, &op, &r);
        times[k] = now_us() - t0;
        if (st != VB_OK) break;
    }
    if (st == VB_ERR_TARGET_OUT_OF_REACH) {
        char msg[512];
        snprintf(msg, sizeof msg, "%s (nearest reachable: V* = %.6g)", vb_status_string(st), op.V);
        return fail(vb_status_name(st), msg, 1);
    }
    if (st != VB_OK) return fail_status(st);
    qsort(times, (size_t)o.repeat, sizeof times[0], cmp_double);
    t_us = (o.repeat % 2) ? times[o.repeat / 2] : 0.5 * (times[o.repeat / 2 - 1] + times[o.repeat / 2]);
    if (o.freq != 0.0) {
        double omega = 2.0 * 3.14159265358979323846 * o.freq;
        amp = vb_amplitude_from_V(op.V, o.freq, o.d, g);
        /* as solve's physical inputs: a sinusoid whose peak acceleration is below g never lifts a grain */
        if (!(amp * omega * omega > g)) {
            char msg[512];
            snprintf(msg, sizeof msg,
                     "V* = %.6g needs amplitude %.6g at %g Hz, whose peak acceleration A0 omega^2 = %.4g g does not "
                     "exceed g: a sinusoidal base cannot fluidize the bed there",
                     op.V, amp, o.freq, amp * omega * omega / g);
            return fail("not_fluidized", msg, 1);
        }
    }
    printf("{\"status\":\"ok\",\"target\":\"%s\",\"value\":%.15g,\"V\":%.15g,", o.have_zm ? "zm" : "Tm", value, op.V);
    if (o.freq != 0.0) printf("\"amp\":%.15g,", amp);
    print_solution_keys(&r, t_us);
    return 0;
}

#define CLI_MAX_M 10000000 /* --M: 10 million particles, ~500 MB of coordinates, velocities and grid */

/* Write the LAMMPS data file (read_data with atom_style sphere): Atoms "id type diameter density x y z",
   Velocities "id vx vy vz wx wy wz" (no spin). Box: the cell's square [-R, R]^2, z from the base (0) to
   (z_top + 1) d or higher, above every sphere (a Knudsen tail has no top). Returns 0, or 1 on a write error. */
static int write_lammps(FILE *f, const cli_options *o, const vb_result *r, const vb_profile *prof, double g, int M,
                        uint64_t seed, const double *xyz, const double *vel)
{
    double R = o->p.R * o->d, zhi = (prof->z_top + 1.0) * o->d;
    int i;
    for (i = 0; i < M; ++i)
        if (xyz[3 * i + 2] + o->d > zhi) zhi = xyz[3 * i + 2] + o->d;
    fprintf(f,
            "LAMMPS data file: vibrobed %s init, N %.15g R* %.15g V* %.15g e %g e_w %g e_b %g (z_m* %.6g T_m* %.6g); "
            "d %.15g rho %.15g g %.15g seed %llu\n\n",
            vb_version(), o->p.N, o->p.R, o->p.V, o->p.e, o->p.e_w, o->p.e_b, r->zm, r->Tm, o->d, o->rho, g,
            (unsigned long long)seed);
    fprintf(f, "%d atoms\n1 atom types\n\n", M);
    fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n0 %.17g zlo zhi\n\n", -R, R, -R, R, zhi);
    fprintf(f, "Atoms # sphere\n\n");
    for (i = 0; i < M; ++i)
        fprintf(f, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, o->d, o->rho, xyz[3 * i], xyz[3 * i + 1],
                xyz[3 * i + 2]);
    fprintf(f, "\nVelocities\n\n");
    for (i = 0; i < M; ++i)
        fprintf(f, "%d %.17g %.17g %.17g 0 0 0\n", i + 1, vel[3 * i], vel[3 * i + 1], vel[3 * i + 2]);
    return ferror(f) ? 1 : 0;
}

/* init: solve the bed, place --M particles in its steady state (vb_dem_init), write them for LAMMPS. */
static int cmd_init(int argc, char **argv)
{
    cli_options o;
    vb_result r;
    vb_profile prof;
    cli_rng rng;
    double *xyz = NULL, *vel = NULL, g, zsum = 0.0, v2sum = 0.0;
    int *work = NULL, M, st, i, werr;
    FILE *f;
    char msg[512];
    st = parse(argc, argv, CLI_INIT, &o);
    if (st) return st;
    if (!o.have_seed) o.seed = 1.0;
    if (!o.out || !o.out[0]) return fail("invalid_argument", "init needs --out FILE", 2);
    if (!(o.d > 0.0)) return fail("invalid_argument", "init needs --d (the grain diameter), positive", 2);
    if (!(o.rho > 0.0)) return fail("invalid_argument", "init needs --rho (the grain density), positive", 2);
    if (o.g != 0.0 && !(o.g > 0.0)) return fail("invalid_argument", "--g must be positive", 2);
    g = o.g != 0.0 ? o.g : 9.81;
    if (o.Rdim != 0.0 || o.freq != 0.0 || o.amp != 0.0) { /* physical inputs, as solve's */
        vb_physical ph;
        if (o.have_R || o.have_V)
            return fail("invalid_argument", "give either --R/--V or the physical --Rdim --freq --amp, not both", 2);
        if (o.Rdim == 0.0 || o.freq == 0.0 || o.amp == 0.0)
            return fail("invalid_argument", "physical inputs need all of --Rdim --freq --amp (with --d)", 2);
        memset(&ph, 0, sizeof ph);
        ph.d = o.d;
        ph.N = o.p.N;
        ph.R = o.Rdim;
        ph.freq = o.freq;
        ph.amp = o.amp;
        ph.g = o.g;
        ph.e = o.p.e;
        ph.e_w = o.p.e_w;
        ph.e_b = o.p.e_b;
        st = vb_params_from_physical(&ph, &o.p);
        if (st != VB_OK) return fail_status(st);
    }
    if (vb_params_problem(&o.p)) return fail("invalid_argument", vb_params_problem(&o.p), 1);
    if (o.have_M) {
        M = (int)o.M;
    } else {
        if (!(o.p.N >= 1.0 && o.p.N <= CLI_MAX_M)) return fail("invalid_argument", "N is not a usable --M: give --M", 2);
        M = (int)floor(o.p.N + 0.5);
    }
    vb_profile_init(&prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
    st = vb_solve(&o.p, &r, &prof);
    if (st != VB_OK) return fail_status(st);
    xyz = (double *)malloc(sizeof(double) * 3 * (size_t)M);
    vel = (double *)malloc(sizeof(double) * 3 * (size_t)M);
    work = (int *)malloc(sizeof(int) * 2 * (size_t)M);
    if (!xyz || !vel || !work) {
        free(xyz);
        free(vel);
        free(work);
        snprintf(msg, sizeof msg, "not enough memory for --M %d particles", M);
        return fail("invalid_argument", msg, 1);
    }
    rng.s = (uint64_t)o.seed;
    st = vb_dem_init(&prof, &o.p, o.d, g, M, cli_uniform, &rng, xyz, vel, work);
    free(work);
    if (st != VB_OK) {
        free(xyz);
        free(vel);
        return fail_status(st);
    }
    f = fopen(o.out, "w");
    if (!f) {
        free(xyz);
        free(vel);
        snprintf(msg, sizeof msg, "cannot open '%s' for writing", o.out);
        return fail("io_error", msg, 1);
    }
    werr = write_lammps(f, &o, &r, &prof, g, M, (uint64_t)o.seed, xyz, vel);
    if (fclose(f) != 0) werr = 1;
    if (werr) {
        free(xyz);
        free(vel);
        snprintf(msg, sizeof msg, "error writing '%s'", o.out);
        return fail("io_error", msg, 1);
    }
    /* the sample's own z_m* and T_m* beside the model's: a quick check that the file is the steady state */
    for (i = 0; i < M; ++i) {
        zsum += xyz[3 * i + 2] / o.d - 0.5;
        v2sum += (vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]) / (g * o.d);
    }
    printf("{\"status\":\"ok\",\"out\":");
    json_string(o.out);
    printf(",\"M\":%d,\"seed\":%.0f,\"d\":%.15g,\"rho\":%.15g,\"g\":%.15g,\"V\":%.15g,\"zm\":%.15g,\"Tm\":%.15g,"
           "\"zm_sample\":%.6g,\"Tm_sample\":%.6g}\n",
           M, o.seed, o.d, o.rho, g, o.p.V, r.zm, r.Tm, zsum / M, v2sum / (3.0 * M));
    free(xyz);
    free(vel);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) return fail("usage", "usage: vibrobed solve|profile|ie|target|init [options] (see README.md)", 2);
    if (strcmp(argv[1], "solve") == 0) return cmd_solve(argc, argv);
    if (strcmp(argv[1], "profile") == 0) return cmd_profile(argc, argv);
    if (strcmp(argv[1], "ie") == 0) return cmd_ie(argc, argv);
    if (strcmp(argv[1], "target") == 0) return cmd_target(argc, argv);
    if (strcmp(argv[1], "init") == 0) return cmd_init(argc, argv);
    if (strcmp(argv[1], "scaling") == 0) return cmd_scaling(argc, argv);
    if (strcmp(argv[1], "--version") == 0) {
        printf("{\"status\":\"ok\",\"version\":\"%s\"}\n", vb_version());
        return 0;
    }
    {
        char msg[256];
        snprintf(msg, sizeof msg, "unknown command '%s': use solve, profile, ie, target or init", argv[1]);
        return fail("unknown_option", msg, 2);
    }
}
