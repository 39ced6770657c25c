/* vibrobed command-line front end: `vibrobed --help` lists the commands, `vibrobed CMD --help` their options,
   and `vibrobed help --man` prints the same text as the manual page (man/vibrobed.1).

   The file is laid out as: text and JSON output (UTF-8 safe, finite numbers only), errors and exit codes,
   the option table, the parser, the bed built from the options, the commands, the command table, help.
   Every command writes its results to stdout and nothing else; an error is one JSON line on stderr.
   Option names and JSON keys are a stable contract: later versions only add. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI: realpath, S_ISVTX (the output and cache checks) */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "lammps.h" /* cli_write_lammps_input: the LAMMPS input of `init --lammps-in` */

#define CLI_MAX_REPEAT 100000 /* --repeat: the median of the times is taken from a fixed array */
#define CLI_MAX_GRID 64       /* scaling: values per axis */
#define CLI_MAX_M 10000000    /* init --M: 10 million grains, ~560 MB of coordinates, velocities and grid */
#define CLI_MAX_ROWS 1e7      /* profile: rows */
#define CLI_PI 3.14159265358979323846

/* the profile buffer: a shot never takes more than VB_MAX_STEPS steps, so this always suffices */
static vb_profile_node g_nodes[VB_MAX_STEPS];

/* What vb_physical_assess says about the physical inputs (and, after a solve, its result): printed as
   "implausible" beside the warnings (and in an error line), or empty. */
static char g_implausible[1024];

/* ================================================================================================
   TEXT: messages are cut on UTF-8 boundaries; JSON strings are valid UTF-8 with control bytes escaped.
   ================================================================================================ */

/* Length of the valid UTF-8 sequence at s (1-4), or 0 when s does not start one (overlong forms,
   surrogates and code points above U+10FFFF are invalid too). */
static int utf8_len(const unsigned char *s)
{
    int n, k;
    if (s[0] < 0x80) return 1;
    if (s[0] >= 0xC2 && s[0] <= 0xDF) n = 2;
    else if (s[0] >= 0xE0 && s[0] <= 0xEF) n = 3;
    else if (s[0] >= 0xF0 && s[0] <= 0xF4) n = 4;
    else return 0;
    for (k = 1; k < n; ++k)
        if ((s[k] & 0xC0) != 0x80) return 0; /* also stops at the terminating NUL */
    if (n == 3 && s[0] == 0xE0 && s[1] < 0xA0) return 0; /* overlong */
    if (n == 3 && s[0] == 0xED && s[1] >= 0xA0) return 0; /* UTF-16 surrogates */
    if (n == 4 && s[0] == 0xF0 && s[1] < 0x90) return 0; /* overlong */
    if (n == 4 && s[0] == 0xF4 && s[1] >= 0x90) return 0; /* above U+10FFFF */
    return n;
}

/* The largest length <= n at which s can be cut without splitting a multi-byte character. */
static size_t utf8_cut(const char *s, size_t n)
{
    size_t k = n;
    while (k > 0 && ((unsigned char)s[k - 1] & 0xC0) == 0x80 && n - k < 3) --k; /* back to a lead byte */
    if (k > 0 && ((unsigned char)s[k - 1] & 0xC0) == 0xC0) {
        unsigned char lead = (unsigned char)s[k - 1];
        size_t len = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : 2;
        if (k - 1 + len > n) return k - 1; /* the last character is incomplete: drop it */
    }
    return n;
}

/* printf into buf; a message too long for it is cut on a character boundary and ends in "...". */
static void msgf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n >= size && size > 4) strcpy(buf + utf8_cut(buf, size - 4), "...");
}

/* A user's text as quoted in a message: at most 60 bytes (cut on a character boundary, then "..."), so that
   the message's own words survive. Four rotating buffers: one message can quote up to four texts. */
static const char *shown(const char *s)
{
    static char buf[4][72];
    static int next;
    char *b = buf[next++ % 4];
    size_t n = strlen(s);
    if (n <= 60) return s;
    n = utf8_cut(s, 60);
    memcpy(b, s, n);
    strcpy(b + n, "...");
    return b;
}

/* ================================================================================================
   JSON OUTPUT. A line is built in a buffer and written only when complete, so a command that fails
   half-way prints nothing on stdout; a number that is not finite is printed as null and makes the line
   unprintable for a result (cli_emit refuses it). A long output (profile --format json) streams instead.
   ================================================================================================ */
#define CLI_JSON_CAP (1 << 16)
static struct {
    char buf[CLI_JSON_CAP];
    size_t n;
    FILE *stream;          /* non-NULL: flush there whenever the buffer fills */
    int overflow;          /* the buffer filled without a stream (a bug: reported, never printed cut) */
    int depth;
    int used[16];          /* an element was written at this depth: the next needs a comma */
    const char *nonfinite; /* the first key whose value was not finite */
} J;

static void j_reset(void)
{
    J.n = 0;
    J.stream = NULL;
    J.overflow = 0;
    J.depth = 0;
    memset(J.used, 0, sizeof J.used);
    J.nonfinite = NULL;
}

static void j_flush(void)
{
    if (J.stream && J.n) fwrite(J.buf, 1, J.n, J.stream);
    J.n = 0;
}

static void j_put(const char *s, size_t len)
{
    if (J.n + len > sizeof J.buf && J.stream) j_flush();
    if (J.n + len > sizeof J.buf) {
        J.overflow = 1;
        return;
    }
    memcpy(J.buf + J.n, s, len);
    J.n += len;
}

static void j_fmt(const char *fmt, ...)
{
    char tmp[512];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    j_put(tmp, (size_t)n < sizeof tmp ? (size_t)n : sizeof tmp - 1);
}

/* A JSON string: valid UTF-8 copied, invalid bytes replaced by U+FFFD, control characters (C0, DEL, C1)
   escaped, so that an argument holding a newline or a terminal escape stays one harmless line. */
static void j_string(const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    j_put("\"", 1);
    while (*u) {
        int n = utf8_len(u);
        unsigned cp = n == 2 ? ((u[0] & 0x1Fu) << 6) | (u[1] & 0x3Fu) : *u;
        if (n == 0) {
            j_put("\\ufffd", 6);
            n = 1;
        } else if (*u == '"' || *u == '\\') {
            j_put("\\", 1);
            j_put((const char *)u, 1);
        } else if (*u < 0x20 || *u == 0x7F || (n == 2 && cp >= 0x80 && cp < 0xA0)) {
            j_fmt("\\u%04x", cp);
        } else {
            j_put((const char *)u, (size_t)n);
        }
        u += n;
    }
    j_put("\"", 1);
}

/* The separator and key of the next element (key NULL inside an array). */
static void j_key(const char *key)
{
    if (J.used[J.depth]) j_put(",", 1);
    J.used[J.depth] = 1;
    if (key) {
        j_string(key);
        j_put(":", 1);
    }
}

static void j_open(const char *key, char bracket)
{
    if (J.depth > 0) j_key(key);
    j_put(&bracket, 1);
    if (J.depth < 15) ++J.depth;
    J.used[J.depth] = 0;
}

static void j_close(char bracket)
{
    j_put(&bracket, 1);
    if (J.depth > 0) --J.depth;
}

static void j_num(const char *key, double v, const char *fmt)
{
    j_key(key);
    if (isfinite(v)) {
        j_fmt(fmt, v);
    } else {
        j_put("null", 4);
        if (!J.nonfinite) J.nonfinite = key ? key : "an array element";
    }
}

static void j_long(const char *key, long v)
{
    j_key(key);
    j_fmt("%ld", v);
}

static void j_bool(const char *key, int v)
{
    j_key(key);
    j_fmt("%s", v ? "true" : "false");
}

static void j_null(const char *key)
{
    j_key(key);
    j_put("null", 4);
}

static void j_str(const char *key, const char *s)
{
    j_key(key);
    j_string(s);
}

/* ================================================================================================
   ERRORS AND EXIT CODES. The exit code follows from the status, whichever check caught the problem:
   0 ok, 1 a valid bed without a solution (the model's outcome), 2 invalid input, 3 an I/O error.
   ================================================================================================ */
static int exit_code(const char *status)
{
    if (strcmp(status, "ok") == 0) return 0;
    if (strcmp(status, "usage") == 0 || strcmp(status, "unknown_option") == 0 ||
        strcmp(status, "invalid_argument") == 0)
        return 2;
    if (strcmp(status, "io_error") == 0 || strcmp(status, "out_of_memory") == 0) return 3;
    return 1;
}

/* Write the finished error object to stderr; returns the exit code. */
static int emit_error(const char *status)
{
    j_close('}');
    j_put("\n", 1);
    J.stream = NULL;
    fwrite(J.buf, 1, J.n, stderr);
    j_reset();
    return exit_code(status);
}

static int fail(const char *status, const char *message)
{
    j_reset();
    j_open(NULL, '{');
    j_str("status", status);
    j_str("error", message);
    return emit_error(status);
}

/* fail() with a formatted message */
static int failf(const char *status, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (n >= 0 && (size_t)n >= sizeof msg) strcpy(msg + utf8_cut(msg, sizeof msg - 4), "...");
    return fail(status, msg);
}

static int fail_status(int st)
{
    return fail(vb_status_name(st), vb_status_string(st));
}

/* A failed solve: its status line, with the capacity and the fold when the solve found them (too_dense). */
static int fail_result(const vb_result *r)
{
    const char *status = vb_status_name(r->status);
    char msg[320];
    msgf(msg, sizeof msg, "%s", vb_status_string(r->status));
    if (r->N_max > 0.0 && r->status == VB_ERR_TOO_DENSE && r->N_max_kind == VB_CAPACITY_BOUND)
        msgf(msg, sizeof msg, "no solution: the cell holds at most %.6g grains in this model (an upper bound on its "
             "capacity, from the densest base it allows), fewer than N", r->N_max);
    else if (r->N_max > 0.0 && r->status == VB_ERR_TOO_DENSE)
        msgf(msg, sizeof msg, "no solution: the cell holds at most %.10g +- %.2g grains in this model (its capacity, "
             "where the curve of solutions folds), fewer than N", r->N_max, r->err_N_max);
    else if (r->N_max > 0.0 && r->N_max_kind == VB_CAPACITY_FOLD)
        msgf(msg, sizeof msg, "%s; the bed's capacity is %.10g +- %.2g grains, and within about 1e-4 of it a solve "
             "can fail", vb_status_string(r->status), r->N_max, r->err_N_max);
    j_reset();
    j_open(NULL, '{');
    j_str("status", status);
    j_str("error", msg);
    if (r->N_max > 0.0) {
        j_num("N_max", r->N_max, "%.15g");
        j_num("err_N_max", r->err_N_max, "%.3e");
        j_str("N_max_kind", r->N_max_kind == VB_CAPACITY_BOUND ? "bound" : "fold");
        if (r->fold_eta0 > 0.0) {
            j_open("fold", '{');
            j_num("eta0", r->fold_eta0, "%.15g");
            j_num("T0", r->fold_T0, "%.15g");
            j_close('}');
        }
    }
    if (g_implausible[0]) j_str("implausible", g_implausible);
    return emit_error(status);
}

/* 0 if what J holds may be printed; else the error (exit 2): a number that is not finite means the inputs
   were beyond what the output can state. */
static int j_check(void)
{
    char key[64];
    if (J.overflow) return fail("io_error", "internal error: the output line is too long");
    if (!J.nonfinite) return 0;
    msgf(key, sizeof key, "%s", J.nonfinite);
    return failf("invalid_argument", "the inputs give a non-finite result (%s overflows): they are out of range", key);
}

/* Close the result object and check it; 0 when J holds a printable line. */
static int j_end(void)
{
    j_close('}');
    j_put("\n", 1);
    return j_check();
}

/* Print the finished result line on stdout (or refuse it, see j_check). */
static int emit_result(void)
{
    int st = j_end();
    if (st) return st;
    fwrite(J.buf, 1, J.n, stdout);
    j_reset();
    return 0;
}

/* ================================================================================================
   THE OPTIONS. One table drives the parser, `CMD --help` and the manual page. An option belongs to the
   commands named in its cmds; the same name may mean different things for different commands (scaling's
   --N is a list), so the first entry for the command wins. Entries without help are accepted for
   compatibility (earlier versions took them there) and have no effect.
   ================================================================================================ */
typedef enum { K_NUM, K_FLAG, K_CHOICE, K_TEXT } opt_kind;

enum { /* where a parsed value goes in cli_args */
    S_N, S_R, S_V, S_E, S_EW, S_EB, S_ELID, S_FLUX, S_INPUT, S_EOS, S_TOP, S_ZTOP, S_LID, S_RTOL, S_PRESET, S_SECOND,
    S_BRANCH, S_INTEGRATOR, S_GUESS, S_REPEAT, S_BULK, S_D, S_RDIM, S_FREQ, S_AMP, S_G, S_HDIM, S_DZ, S_FORMAT, S_NOHEADER,
    S_T, S_ZM, S_TM, S_OUT, S_FORCE, S_RHO, S_M, S_SEED, S_NLIST, S_VLIST, S_CSV, S_FIT, S_LAMMPS_IN, S_IGNORED, S_COUNT
};

#define F_POS 1  /* the number must be > 0 */
#define F_INT 2  /* an integer in [lo, hi] */
#define F_AUTO 4 /* "auto" (or "open") is accepted too, as VB_ZTOP_OPEN */

typedef struct cli_option {
    const char *name;
    const char *cmds; /* the commands that take it, space-separated */
    opt_kind kind;
    int slot, flags;
    double lo, hi;                 /* F_INT */
    const char *metavar, *deflt;   /* deflt NULL: no default (see help) */
    const char *help;              /* NULL: accepted, not listed, no effect */
    const char *const *choices;    /* K_CHOICE: NULL-terminated; the index is the value */
} cli_option;

static const char *const FLUX_NAMES[] = {"brey", "jenkins", "fourier", "fourier-nog0", NULL};
static const char *const INPUT_NAMES[] = {"wh", "richman", "kumaran", "wh-table", "sine", NULL};
static const char *const EOS_NAMES[] = {"cs", "ideal", NULL};
static const char *const TOP_NAMES[] = {"hydro", "knudsen-v", "knudsen-r", NULL};
static const char *const PRESET_NAMES[] = {"default", "fast", "precise", "paper", NULL};
static const char *const SECOND_NAMES[] = {"auto", "always", "never", NULL}; /* vb_second_check 0, 1, -1 */
static const char *const BRANCH_NAMES[] = {"loose", "dense", NULL};
static const char *const INTEGRATOR_NAMES[] = {"auto", "dopri5", "dop853", NULL};
static const char *const FORMAT_NAMES[] = {"csv", "json", NULL};

#define O_NUM(n, c, s, f, m, d, h) {n, c, K_NUM, s, f, 0, 0, m, d, h, NULL}
#define O_INT(n, c, s, lo, hi, m, d, h) {n, c, K_NUM, s, F_INT, lo, hi, m, d, h, NULL}
#define O_FLAG(n, c, s, h) {n, c, K_FLAG, s, 0, 0, 0, NULL, NULL, h, NULL}
#define O_CHOICE(n, c, s, names, m, d, h) {n, c, K_CHOICE, s, 0, 0, 0, m, d, h, names}
#define O_TEXT(n, c, s, m, d, h) {n, c, K_TEXT, s, 0, 0, 0, m, d, h, NULL}

#define MODEL "solve profile target init scaling" /* the commands that solve a bed */

static const cli_option OPTIONS[] = {
    O_NUM("--N", "solve profile target init", S_N, 0, "N", "700", "number of grains in the cell"),
    O_TEXT("--N", "scaling", S_NLIST, "LIST", "350,500,700,1000",
           "the grid's numbers of grains: a list a,b,c or a range start:stop:count (at most 64 values)"),
    O_NUM("--R", MODEL, S_R, 0, "R*", "14", "cell radius in grain diameters, R* = R/d, in (0.5, 1e9]"),
    O_NUM("--V", "solve profile init", S_V, 0, "V*", "1.142",
          "base velocity V* = V/sqrt(g d), V the base's rms velocity (a sinusoid A0 sin(2 pi f t) has "
          "V = A0 omega/sqrt 2), in (0, 1e4]"),
    O_NUM("--V", "target", S_V, F_POS, "V*", "1", "where the search for V* starts (e.g. the previous answer)"),
    O_NUM("--V", "ie", S_V, 0, "V*", NULL, "base velocity V* = V/sqrt(g d), >= 0 (required)"),
    O_TEXT("--V", "scaling", S_VLIST, "LIST", "0.74:1.544:6",
           "the grid's base velocities V*: a list a,b,c or a range start:stop:count (at most 64 values)"),
    O_NUM("--T", "ie", S_T, 0, "T*", NULL, "base temperature T* = T/(g d), > 0 (required)"),
    O_NUM("--zm", "target", S_ZM, F_POS, "Z", NULL, "the target centre-of-mass height z_m* (one of --zm, --Tm)"),
    O_NUM("--Tm", "target", S_TM, F_POS, "T", NULL, "the target mean temperature T_m* (one of --zm, --Tm)"),
    O_NUM("--e", MODEL, S_E, 0, "E", "0.91", "grain-grain restitution coefficient, in (0, 1]"),
    O_NUM("--ew", MODEL, S_EW, 0, "E", "0.68", "grain-wall restitution coefficient, in (0, 1]"),
    O_NUM("--eb", MODEL " ie", S_EB, 0, "E", "0.91", "grain-base restitution coefficient, in (0, 1]"),
    O_NUM("--elid", MODEL, S_ELID, 0, "E", "--ew",
          "grain-lid restitution coefficient of a lid (--lid or --Hdim), in (0, 1]: the lid takes the energy its "
          "impacts lose (lid_loss); 1 is an elastic lid, J = 0 there"),
    O_CHOICE("--flux", MODEL, S_FLUX, FLUX_NAMES, "LAW", "brey",
             "heat-flux law: Brey's (the paper's), Jenkins', Fourier with the Enskog collision rate, or "
             "Fourier with the dilute rate"),
    O_CHOICE("--input", MODEL " ie", S_INPUT, INPUT_NAMES, "LAW", "wh",
             "energy input at the base: Warr-Huntley's triangular base (exact), Richman's, Kumaran's, "
             "Warr-Huntley tabulated, or the exact sinusoidal base, tabulated (seconds to build, then cached: "
             "see Environment)"),
    O_CHOICE("--eos", MODEL, S_EOS, EOS_NAMES, "EOS", "cs", "equation of state: Carnahan-Starling or ideal gas"),
    O_CHOICE("--top", MODEL, S_TOP, TOP_NAMES, "TOP", "hydro",
             "upper boundary: hydrodynamic, or a Knudsen layer above eta_v = sqrt(pi)/(24 T*) or "
             "eta_r = sqrt(pi)/(24 R*)"),
    O_NUM("--ztop", MODEL, S_ZTOP, F_POS | F_AUTO, "Z", "auto",
          "the top: auto (or open) for an open cell, or the height z* where J = 0 is imposed, in grain "
          "diameters (a truncation of the open cell unless --lid)"),
    O_FLAG("--lid", MODEL, S_LID, "the top at --ztop is a real lid: the weight resting on it is physics"),
    O_NUM("--rtol", MODEL, S_RTOL, 0, "TOL", "1e-8", "relative tolerance of the solve, in [1e-13, 0.1)"),
    O_CHOICE("--preset", MODEL, S_PRESET, PRESET_NAMES, "NAME", "default",
             "accuracy: rtol 1e-8, 1e-5 or 1e-11; paper: rtol 1e-8 and J = 0 at z* = 50 (an explicit --rtol "
             "or --ztop wins)"),
    O_CHOICE("--second", MODEL, S_SECOND, SECOND_NAMES, "WHEN", "auto",
             "when to look for a second, denser solution: auto (report one met on the way; second_possible "
             "says when a search could find one), always, or never (the cheapest solve)"),
    O_CHOICE("--branch", MODEL, S_BRANCH, BRANCH_NAMES, "WHICH", "loose",
             "which of two solutions to return near the bed's capacity"),
    O_CHOICE("--integrator", MODEL, S_INTEGRATOR, INTEGRATOR_NAMES, "ODE", "auto",
             "the shots' integrator: auto (Dormand-Prince 8(5,3) for shots at rtol <= 3e-7, 5(4) above), "
             "dopri5 or dop853 for every shot"),
    O_TEXT("--guess", MODEL, S_GUESS, "ETA0,T0[,J00,J01,J10,J11]", NULL,
           "warm start from a previous solve's eta0 and T0 (0 < ETA0 < 1/4, T0 > 0), optionally with its "
           "four jac numbers"),
    O_INT("--repeat", "solve profile target", S_REPEAT, 1, CLI_MAX_REPEAT, "K", "1",
          "solve K times (1 to 100000); time_us is the median wall time"),
    O_FLAG("--bulk", "solve", S_BULK, "bulk numbers only: do not record the profile (profile_nodes 0)"),
    O_NUM("--d", "solve profile", S_D, F_POS, "D", NULL,
          "grain diameter [m]: physical inputs, with --Rdim, --freq and --amp, instead of --R and --V"),
    O_NUM("--d", "target scaling", S_D, F_POS, "D", NULL,
          "grain diameter [m], for --Rdim, --Hdim and (target) --freq"),
    O_NUM("--d", "init", S_D, F_POS, "D", NULL, "grain diameter [m] (required)"),
    O_NUM("--Rdim", MODEL, S_RDIM, F_POS, "R", NULL, "cell radius [m] (R* = R/d)"),
    O_NUM("--freq", "solve profile init", S_FREQ, F_POS, "F", NULL, "base frequency [Hz]"),
    O_NUM("--freq", "target", S_FREQ, F_POS, "F", NULL,
          "base frequency [Hz]: report the amplitude A0 of the answer (amp, with --d)"),
    O_NUM("--amp", "solve profile init", S_AMP, F_POS, "A0", NULL, "base amplitude [m]: the base moves as A0 sin(2 pi f t)"),
    O_NUM("--amp", "target", S_AMP, F_POS, NULL, NULL, NULL), /* refused with a message: target finds it */
    O_NUM("--g", "solve profile target init", S_G, F_POS, "G", "9.81", "gravity [m/s^2] (physical inputs)"),
    O_NUM("--Hdim", MODEL, S_HDIM, F_POS, "H", NULL,
          "height of a lid above the base [m], > d: the same as --ztop H/d-1 --lid (not with --ztop)"),
    O_NUM("--dz", "profile", S_DZ, F_POS, "DZ", "0.25", "height step of the rows, in grain diameters"),
    O_CHOICE("--format", "profile", S_FORMAT, FORMAT_NAMES, "FMT", "csv",
             "csv: '# ' comment lines (the bed, units, bulk results), then z,eta,T rows; json: one JSON object "
             "with solve's keys and arrays z, eta, T"),
    O_FLAG("--no-header", "profile", S_NOHEADER, "csv without the comment lines: the z,eta,T header and rows"),
    O_TEXT("--out", "init", S_OUT, "FILE", NULL,
           "the LAMMPS data file to write (required); - is stdout, which then carries the file alone (no JSON line)"),
    O_NUM("--rho", "init", S_RHO, F_POS, "RHO", NULL, "grain density [kg/m^3] (required)"),
    O_INT("--M", "init", S_M, 1, CLI_MAX_M, "M", "N", "grains to place (1 to 10^7; default: N rounded)"),
    O_INT("--seed", "init", S_SEED, 0, 9007199254740992.0, "S", "1", "random seed (0 to 2^53)"),
    O_TEXT("--lammps-in", "init", S_LAMMPS_IN, "FILE", NULL,
           "also write a LAMMPS input that simulates the data file (validate/README.md); it reads the data file by "
           "name, so --out must be a file; - is stdout, which then carries the input alone (no JSON line)"),
    O_TEXT("--csv", "scaling", S_CSV, "FILE", NULL,
           "write the grid CSV to FILE instead of stdout (- is stdout, the default); not the same file as --fit-json"),
    O_TEXT("--fit-json", "scaling", S_FIT, "FILE", NULL,
           "write the fit's JSON line to FILE (- is stdout); default: stdout when --csv names a file, "
           "else not written"),
    O_FLAG("--force", "init scaling", S_FORCE,
           "replace an existing output: a regular file, or a symbolic link to one (the link itself is replaced, "
           "never followed). Directories, devices, FIFOs, sockets and links to open descriptors (/dev/stdout, "
           "/dev/fd/N, /proc/self/fd/N) are never replaced, with or without --force: give - for stdout"),
    /* accepted where earlier versions took them, without effect */
    O_NUM("--dz", "solve target init scaling", S_IGNORED, 0, NULL, NULL, NULL),
    O_NUM("--repeat", "init scaling", S_IGNORED, 0, NULL, NULL, NULL),
    O_FLAG("--bulk", "profile target init scaling", S_IGNORED, NULL),
};
#define N_OPTIONS ((int)(sizeof OPTIONS / sizeof OPTIONS[0]))

typedef struct cli_args {
    const char *cmd;
    int given[S_COUNT];
    double num[S_COUNT];
    int choice[S_COUNT];
    const char *text[S_COUNT];
} cli_args;

/* Is word one of the space-separated words of list? */
static int has_word(const char *list, const char *word)
{
    size_t n = strlen(word);
    const char *s = list;
    while ((s = strstr(s, word)) != NULL) {
        if ((s == list || s[-1] == ' ') && (s[n] == ' ' || s[n] == '\0')) return 1;
        s += n;
    }
    return 0;
}

static const cli_option *find_option(const char *cmd, const char *name, size_t len)
{
    int i;
    for (i = 0; i < N_OPTIONS; ++i)
        if (strlen(OPTIONS[i].name) == len && strncmp(OPTIONS[i].name, name, len) == 0 && has_word(OPTIONS[i].cmds, cmd))
            return &OPTIONS[i];
    return NULL;
}

/* "a, b, c" from a NULL-terminated list */
static void join_names(const char *const *names, char *out, size_t size)
{
    size_t n = 0;
    int i;
    out[0] = '\0';
    for (i = 0; names[i] && n < size; ++i) n += (size_t)snprintf(out + n, size - n, "%s%s", i ? ", " : "", names[i]);
}

/* ================================================================================================
   THE PARSER: --opt value or --opt=value; every number finite and fully used; choices by name.
   ================================================================================================ */
static int parse_number(const cli_option *o, const char *text, double *out)
{
    char *end;
    double x;
    if (o->flags & F_AUTO && (strcmp(text, "auto") == 0 || strcmp(text, "open") == 0)) {
        *out = VB_ZTOP_OPEN;
        return 0;
    }
    errno = 0;
    x = strtod(text, &end);
    if (end == text || *end != '\0')
        return failf("invalid_argument", "option %s: '%s' is not a number", o->name, shown(text));
    if (!isfinite(x) || (errno == ERANGE && fabs(x) > 1.0))
        return failf("invalid_argument", "option %s: '%s' is not a finite number", o->name, shown(text));
    if ((o->flags & F_POS) && !(x > 0.0)) {
        if (o->flags & F_AUTO)
            return failf("invalid_argument", "option %s needs auto (the open cell) or a height > 0", o->name);
        return failf("invalid_argument", "option %s: '%s' must be > 0", o->name, shown(text));
    }
    if ((o->flags & F_INT) && !(x >= o->lo && x <= o->hi && x == floor(x)))
        return failf("invalid_argument", "option %s needs an integer from %.0f to %.0f", o->name, o->lo, o->hi);
    *out = x;
    return 0;
}

static int parse_choice(const cli_option *o, const char *text, int *out)
{
    char names[160];
    int i;
    for (i = 0; o->choices[i]; ++i)
        if (strcmp(text, o->choices[i]) == 0) {
            *out = i;
            return 0;
        }
    join_names(o->choices, names, sizeof names);
    return failf("invalid_argument", "%s %s: accepted values are %s", o->name, shown(text), names);
}

/* Parse argv[1..] of the command argv[0] into a; 0, or the exit code (the error line is printed). */
static int parse_args(int argc, char **argv, cli_args *a)
{
    int i;
    memset(a, 0, sizeof *a);
    a->cmd = argv[0];
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i], *eq = strchr(arg, '='), *val;
        size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
        const cli_option *o = strncmp(arg, "--", 2) == 0 ? find_option(a->cmd, arg, len) : NULL;
        int st = 0;
        if (!o) {
            if (strncmp(arg, "--", 2) != 0)
                return failf("unknown_option", "unexpected argument '%s' for %s (options start with --; see vibrobed %s --help)",
                             shown(arg), a->cmd, a->cmd);
            return failf("unknown_option", "unknown option '%s' for %s (see vibrobed %s --help)", shown(arg), a->cmd, a->cmd);
        }
        if (o->kind == K_FLAG) {
            if (eq) return failf("invalid_argument", "option %s takes no value", o->name);
            a->given[o->slot] = 1;
            continue;
        }
        if (eq) {
            val = eq + 1;
        } else if (i + 1 < argc && !(o->kind == K_TEXT && strncmp(argv[i + 1], "--", 2) == 0 && argv[i + 1][2])) {
            val = argv[++i]; /* a file name or list that looks like an option is taken only after '=' */
        } else if (o->kind == K_CHOICE) {
            char names[160];
            join_names(o->choices, names, sizeof names);
            return failf("invalid_argument", "option %s needs a value: one of %s", o->name, names);
        } else {
            return failf("invalid_argument", "option %s needs a value", o->name);
        }
        if (o->kind == K_NUM) st = parse_number(o, val, &a->num[o->slot]);
        else if (o->kind == K_CHOICE) st = parse_choice(o, val, &a->choice[o->slot]);
        else a->text[o->slot] = val;
        if (st) return st;
        a->given[o->slot] = 1;
    }
    return 0;
}

/* --guess ETA0,T0 or ETA0,T0,J00,J01,J10,J11 (the "jac" of a previous solve's JSON) */
static int parse_guess(const char *text, vb_params *p)
{
    double v[6];
    int n = 0, k;
    const char *s = text;
    char *end = NULL;
    while (n < 6) {
        v[n] = strtod(s, &end);
        if (end == s || !isfinite(v[n])) return 0;
        ++n;
        if (*end == '\0') break;
        if (*end != ',') return 0;
        s = end + 1;
    }
    if (*end != '\0' || (n != 2 && n != 6) || !(v[0] > 0.0 && v[0] < 0.25) || !(v[1] > 0.0)) return 0;
    p->guess_eta0 = v[0];
    p->guess_T0 = v[1];
    for (k = 0; n == 6 && k < 4; ++k) p->guess_jac[k / 2][k % 2] = v[2 + k];
    return 1;
}

/* A list "a,b,c" or a range "start:stop:count" (evenly spaced) of positive finite numbers: the count, or 0. */
static int parse_list(const char *text, double *out)
{
    char *end;
    int n = 0, i;
    if (strchr(text, ':')) {
        double a, b, k;
        a = strtod(text, &end);
        if (end == text || *end != ':') return 0;
        b = strtod(end + 1, &end);
        if (*end != ':') return 0;
        k = strtod(end + 1, &end);
        if (*end != '\0' || !(k >= 1 && k <= CLI_MAX_GRID) || k != floor(k)) return 0;
        for (n = 0; n < (int)k; ++n) out[n] = k == 1 ? a : a + (b - a) * n / (k - 1);
    } else {
        for (;;) {
            if (n >= CLI_MAX_GRID) return 0;
            out[n++] = strtod(text, &end);
            if (end == text) return 0;
            if (*end == '\0') break;
            if (*end != ',') return 0;
            text = end + 1;
        }
    }
    for (i = 0; i < n; ++i)
        if (!isfinite(out[i]) || !(out[i] > 0.0)) return 0;
    return n;
}

/* ================================================================================================
   THE BED: vb_params from the options, with the SI inputs kept for the "physical" object.
   ================================================================================================ */
typedef struct cli_phys {
    int have;      /* --d given: lengths can be stated in metres */
    int have_base; /* the base's frequency and amplitude are known */
    double d, R, freq, amp, g, H; /* H: a lid's height above the base (0: none) */
} cli_phys;

typedef struct cli_bed {
    vb_params p;
    cli_phys ph;
    long repeat;
} cli_bed;

/* The bed's physical inputs as the library's vb_physical (a base not given: no frequency, no amplitude). */
static vb_physical phys_of(const cli_bed *b)
{
    vb_physical ph = vb_physical_default();
    ph.d = b->ph.d;
    ph.R = b->ph.R > 0.0 ? b->ph.R : b->p.R * b->ph.d;
    ph.g = b->ph.g;
    ph.H = b->ph.H;
    ph.freq = b->ph.have_base ? b->ph.freq : 0.0;
    ph.amp = b->ph.have_base ? b->ph.amp : 0.0;
    ph.N = b->p.N;
    return ph;
}

/* Assess the physical inputs (r: a solved bed, whose height is judged too and whose warnings get
   implausible_input; or NULL): the bits, and the message in g_implausible. Nothing without --d. */
static int phys_assess(const cli_bed *b, vb_result *r)
{
    vb_physical ph;
    g_implausible[0] = '\0';
    if (!b->ph.have) return 0;
    ph = phys_of(b);
    return vb_physical_assess(&ph, r, g_implausible, (int)sizeof g_implausible);
}

/* The sinusoidal base's table takes seconds to build (the exact base, evaluated at ~1500 grain speeds), so
   the CLI keeps it in a cache file: $VIBROBED_CACHE (a directory; empty: no cache), else $XDG_CACHE_HOME,
   else $HOME/.cache; file vibrobed-ie-<kind>-<e_b as %a>-<version>.bin. The file is raw doubles of this
   build, read back by this build only, and anything in it is untrusted until checked (docs/robustness.md,
   "The table cache: threat model"):
     - the directory must be the user's (or root's) and writable by no one else, unless it is sticky (a
       /tmp-style directory, where no one can replace another's file);
     - the file must be a regular file (never opened otherwise: a FIFO would block, a device have effects),
       the user's own, writable by no one else, of exactly the expected size;
     - its header must name this build (version, struct size, floating-point model, compiler), its
       checksum match, its kind and e_b be the run's (bit for bit), and vb_ie_table_check pass.
   Anything else: the table is built (in memory, the result is the same) and, where the directory allows,
   written to a fresh mkstemp name beside the target, fsync'ed and renamed into place, so a reader never
   sees half a file and no planted name is ever opened for writing. A refusal that is not plain damage
   prints one note on stderr. */
#if defined(__FAST_MATH__)
#define IE_CACHE_FAST_MATH 1
#else
#define IE_CACHE_FAST_MATH 0
#endif
#if defined(__FP_FAST_FMA)
#define IE_CACHE_FMA 1
#else
#define IE_CACHE_FMA 0
#endif
#if defined(__VERSION__)
#define IE_CACHE_CC __VERSION__
#else
#define IE_CACHE_CC "unknown"
#endif
#ifndef O_CLOEXEC
#define O_CLOEXEC 0
#endif

#define IE_CACHE_TAG 16    /* "vibrobed-ietab2" and its NUL */
#define IE_CACHE_IDENT 160 /* the build's identity, NUL-padded */
#define IE_CACHE_TABLE (IE_CACHE_TAG + IE_CACHE_IDENT + 4)
#define IE_CACHE_SIZE (IE_CACHE_TABLE + sizeof(vb_ie_table) + 8)

static uint64_t ie_cache_fnv(const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    uint64_t h = 14695981039346656037u;
    size_t i;
    for (i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211u;
    return h;
}

/* The build's identity: what makes two builds' tables differ in their bits (a -ffast-math build's table
   is not this build's, even where both would pass the checks). */
static void ie_cache_ident(char *out)
{
    memset(out, 0, IE_CACHE_IDENT);
    snprintf(out, IE_CACHE_IDENT, "vibrobed %s; table %lu bytes; fast-math %d; FLT_EVAL_METHOD %d; FP_FAST_FMA %d; cc %s",
             VB_VERSION_STRING, (unsigned long)sizeof(vb_ie_table), IE_CACHE_FAST_MATH, (int)FLT_EVAL_METHOD,
             IE_CACHE_FMA, IE_CACHE_CC);
}

/* The header: tag, identity, the struct's size (IE_CACHE_TABLE bytes). */
static void ie_cache_header(unsigned char *buf)
{
    static const char tag[IE_CACHE_TAG] = "vibrobed-ietab2";
    uint32_t sz = (uint32_t)sizeof(vb_ie_table);
    memcpy(buf, tag, IE_CACHE_TAG);
    ie_cache_ident((char *)buf + IE_CACHE_TAG);
    memcpy(buf + IE_CACHE_TAG + IE_CACHE_IDENT, &sz, 4);
}

static void ie_cache_encode(unsigned char *buf, const vb_ie_table *t)
{
    uint64_t sum;
    ie_cache_header(buf);
    memcpy(buf + IE_CACHE_TABLE, t, sizeof *t);
    sum = ie_cache_fnv(buf, IE_CACHE_SIZE - 8);
    memcpy(buf + IE_CACHE_SIZE - 8, &sum, 8);
}

/* 1 and the table in *t when buf holds this build's table for kind and e_b; 0 otherwise, *why set when the
   file was not merely damaged or another build's (a table that passes its checksum but not its check). */
static int ie_cache_decode(const unsigned char *buf, vb_ie_table *t, vb_ie_kind kind, double e_b, const char **why)
{
    unsigned char want[IE_CACHE_TABLE];
    uint64_t sum;
    ie_cache_header(want);
    memcpy(&sum, buf + IE_CACHE_SIZE - 8, 8);
    if (memcmp(buf, want, IE_CACHE_TABLE) != 0 || sum != ie_cache_fnv(buf, IE_CACHE_SIZE - 8)) return 0;
    memcpy(t, buf + IE_CACHE_TABLE, sizeof *t);
    if (t->kind != (int)kind || memcmp(&t->e_b, &e_b, sizeof e_b) != 0) return 0;
    if (vb_ie_table_check(t) != VB_OK) {
        *why = "holds a table that fails its check (vb_ie_table_check)";
        return 0;
    }
    return 1;
}

/* The cache directory (0: no cache). */
static int ie_cache_dir(char *dir, size_t size)
{
    const char *own = getenv("VIBROBED_CACHE"), *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    int n = -1;
    if (own) {
        if (!own[0]) return 0;
        n = snprintf(dir, size, "%s", own);
    } else if (xdg && xdg[0]) {
        n = snprintf(dir, size, "%s", xdg);
    } else if (home && home[0]) {
        n = snprintf(dir, size, "%s/.cache", home);
    }
    return n > 0 && (size_t)n < size;
}

/* One line on stderr, {"note":"..."}: not an error (the result on stdout is complete and right). */
static void note(const char *msg)
{
    j_reset();
    j_open(NULL, '{');
    j_str("note", msg);
    j_close('}');
    j_put("\n", 1);
    fwrite(J.buf, 1, J.n, stderr);
    j_reset();
}

static int write_full(int fd, const unsigned char *p, size_t n)
{
    while (n > 0) {
        ssize_t k = write(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return 0;
        p += k;
        n -= (size_t)k;
    }
    return 1;
}

static int read_full(int fd, unsigned char *p, size_t n)
{
    while (n > 0) {
        ssize_t k = read(fd, p, n);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) return 0;
        p += k;
        n -= (size_t)k;
    }
    return 1;
}

/* Write t to path through a fresh temporary in dir; 0 if it is not in place (nothing is left behind). A
   rename over another user's file in a sticky directory fails: then the cache is simply not written. */
static int ie_cache_write(const char *dir, const char *path, const vb_ie_table *t, unsigned char *buf)
{
    char tmp[4112];
    int fd, ok;
    if ((size_t)snprintf(tmp, sizeof tmp, "%s/.vbXXXXXX", dir) >= sizeof tmp || (fd = mkstemp(tmp)) < 0) return 0;
    ie_cache_encode(buf, t);
    ok = write_full(fd, buf, IE_CACHE_SIZE) && fsync(fd) == 0;
    if (close(fd) != 0) ok = 0;
    if (ok && rename(tmp, path) == 0) return 1;
    unlink(tmp);
    return 0;
}

static int ie_table_cached(vb_ie_table *t, vb_ie_kind kind, double e_b)
{
    static unsigned char buf[IE_CACHE_SIZE];
    char dir[4096], name[96], path[4200], msg[512];
    const char *why = NULL;
    struct stat ds, ls, fs;
    uid_t me = geteuid();
    int dfd, fd, st, shared, exists, foreign = 0;
    if (!ie_cache_dir(dir, sizeof dir)) return vb_ie_table_init(t, kind, e_b);
    snprintf(name, sizeof name, "vibrobed-ie-%d-%a-%s.bin", (int)kind, e_b, VB_VERSION_STRING);
    if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, name) >= sizeof path) return vb_ie_table_init(t, kind, e_b);
    (void)mkdir(dir, 0700); /* one level, if missing; an existing one is left as it is */
    if ((dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) < 0 || fstat(dfd, &ds) != 0) {
        if (dfd >= 0) close(dfd);
        return vb_ie_table_init(t, kind, e_b); /* no usable directory: no cache, as before */
    }
    /* whoever can write the directory can replace the file: only the user, root, or no one else's file */
    if (ds.st_uid != me && ds.st_uid != 0) why = "belongs to another user";
    else if ((ds.st_mode & (S_IWGRP | S_IWOTH)) && !(ds.st_mode & S_ISVTX)) why = "is writable by other users and not sticky";
    if (why) {
        close(dfd);
        msgf(msg, sizeof msg, "the table cache was not used: the directory '%s' %s; the table was built in memory",
             shown(dir), why);
        note(msg);
        return vb_ie_table_init(t, kind, e_b);
    }
    shared = (ds.st_mode & (S_IWGRP | S_IWOTH)) != 0;
    /* lstat first: anything but a regular file is never opened (a FIFO blocks, a device may act on open) */
    exists = fstatat(dfd, name, &ls, AT_SYMLINK_NOFOLLOW) == 0;
    if (exists) {
        foreign = ls.st_uid != me;
        if (S_ISLNK(ls.st_mode)) why = "is a symbolic link";
        else if (!S_ISREG(ls.st_mode)) why = "is not a regular file";
        else if (foreign) why = "belongs to another user";
        else if (ls.st_mode & (S_IWGRP | S_IWOTH)) why = "is writable by other users";
    }
    if (exists && !why && (fd = openat(dfd, name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC)) >= 0) {
        int ok = 0;
        /* the same checks on what was opened: the name may have been swapped since */
        if (fstat(fd, &fs) != 0 || !S_ISREG(fs.st_mode) || fs.st_uid != me || (fs.st_mode & (S_IWGRP | S_IWOTH)))
            why = "changed while it was opened";
        else if (fs.st_size == (off_t)IE_CACHE_SIZE && read_full(fd, buf, IE_CACHE_SIZE))
            ok = ie_cache_decode(buf, t, kind, e_b, &why);
        close(fd);
        if (ok) {
            close(dfd);
            return VB_OK;
        }
    }
    close(dfd);
    st = vb_ie_table_init(t, kind, e_b);
    if (st != VB_OK) return st;
    /* in a shared directory another user's entry is left alone (a rename over it fails for everyone but root) */
    if (!(shared && foreign) && ie_cache_write(dir, path, t, buf)) {
        if (why) {
            msgf(msg, sizeof msg, "the table cache file '%s' %s: not used; the table was rebuilt and the file replaced",
                 shown(path), why);
            note(msg);
        }
    } else if (why) {
        msgf(msg, sizeof msg, "the table cache file '%s' %s: not used; the table was built in memory", shown(path), why);
        note(msg);
    }
    return st;
}

/* --input wh-table | sine need a table for the run's e_b, built once (Warr-Huntley's in a fraction of a
   millisecond; the sine's cached, above) and shared read-only. */
static vb_ie_table g_table;
static int attach_table(vb_params *p)
{
    int st;
    if (p->input != VB_INPUT_WH_TABLE && p->input != VB_INPUT_SINE) return 0;
    if (!(p->e_b > 0.0 && p->e_b <= 1.0)) return 0; /* reported by the parameter check */
    st = p->input == VB_INPUT_SINE ? ie_table_cached(&g_table, VB_IE_SINE, p->e_b)
                                   : vb_ie_table_init(&g_table, VB_IE_WARR_HUNTLEY, p->e_b);
    if (st != VB_OK) return fail("invalid_argument", "cannot build the energy-input table for this e_b");
    p->ie_table = &g_table;
    return 0;
}

/* The options that set vb_params fields directly (the defaults are vb_params_default()'s). */
static int model_params(const cli_args *a, vb_params *p)
{
    static const vb_second_check second[] = {VB_SECOND_AUTO, VB_SECOND_ALWAYS, VB_SECOND_NEVER};
    *p = vb_params_default();
    if (a->given[S_N]) p->N = a->num[S_N];
    if (a->given[S_R]) p->R = a->num[S_R];
    if (a->given[S_V]) p->V = a->num[S_V];
    if (a->given[S_E]) p->e = a->num[S_E];
    if (a->given[S_EW]) p->e_w = a->num[S_EW];
    if (a->given[S_EB]) p->e_b = a->num[S_EB];
    if (a->given[S_ELID]) p->e_lid = a->num[S_ELID];
    p->flux = (vb_flux_law)a->choice[S_FLUX];
    p->input = (vb_energy_input)a->choice[S_INPUT];
    p->eos = (vb_eos)a->choice[S_EOS];
    p->top = (vb_top)a->choice[S_TOP];
    p->second_check = second[a->choice[S_SECOND]];
    p->branch = (vb_branch)a->choice[S_BRANCH];
    p->integrator = (vb_integrator)a->choice[S_INTEGRATOR];
    p->lid = a->given[S_LID];
    if (a->given[S_GUESS] && !parse_guess(a->text[S_GUESS], p))
        return fail("invalid_argument", "option --guess needs ETA0,T0 (0 < ETA0 < 1/4, T0 > 0) or ETA0,T0,J00,J01,J10,J11");
    vb_params_preset(p, (vb_preset)a->choice[S_PRESET]); /* explicit --rtol and --ztop win over the preset */
    if (a->given[S_RTOL]) p->rtol = a->num[S_RTOL];
    if (a->given[S_ZTOP]) p->z_top = a->num[S_ZTOP];
    return 0;
}

/* Numbers derived from the SI inputs that would overflow or vanish are refused here, before any solve:
   g d, omega and A0 omega^2 must be finite and positive. */
static int phys_check(const cli_phys *ph)
{
    double omega = 2.0 * CLI_PI * ph->freq;
    if (!(ph->g * ph->d > 0.0 && isfinite(ph->g * ph->d)))
        return failf("invalid_argument", "--g %g and --d %g: g d is not a finite positive number", ph->g, ph->d);
    if (ph->have_base && !(isfinite(omega * omega * ph->amp) && omega * ph->amp > 0.0))
        return failf("invalid_argument", "--freq %g and --amp %g: the base's peak acceleration A0 omega^2 overflows or vanishes",
                     ph->freq, ph->amp);
    return 0;
}

/* solve, profile, init: --d --Rdim --freq --amp [--g] [--Hdim] give R*, V* (and a lid) through
   vb_params_from_physical, with vb_physical_default()'s gravity. */
static int phys_base(const cli_args *a, cli_bed *b)
{
    vb_physical ph = vb_physical_default();
    int st;
    if (a->given[S_R] || a->given[S_V])
        return fail("invalid_argument", "give either --R/--V or the physical --d --Rdim --freq --amp [--g], not both");
    if (!a->given[S_D] || !a->given[S_RDIM] || !a->given[S_FREQ] || !a->given[S_AMP])
        return fail("invalid_argument", "physical inputs need all of --d --Rdim --freq --amp (and optionally --g, --Hdim)");
    ph.d = b->ph.d;
    ph.R = b->ph.R = a->num[S_RDIM];
    ph.freq = b->ph.freq = a->num[S_FREQ];
    ph.amp = b->ph.amp = a->num[S_AMP];
    ph.g = b->ph.g;
    ph.H = b->ph.H;
    ph.N = b->p.N;
    ph.e = b->p.e;
    ph.e_w = b->p.e_w;
    ph.e_b = b->p.e_b;
    ph.e_lid = b->p.e_lid;
    b->ph.have_base = 1;
    if ((st = phys_check(&b->ph)) != 0) return st;
    if (vb_physical_assess(&ph, NULL, g_implausible, (int)sizeof g_implausible) & VB_IMPLAUSIBLE_NO_FIT)
        return fail("invalid_argument", g_implausible);
    st = vb_params_from_physical(&ph, &b->p);
    if (st == VB_ERR_NOT_FLUIDIZED) {
        double omega = 2.0 * CLI_PI * ph.freq;
        return failf("not_fluidized", "the base's peak acceleration A0 omega^2 = %.4g g does not exceed g: a resting "
                     "grain never leaves it", ph.amp * omega * omega / ph.g);
    }
    return st == VB_OK ? 0 : fail_status(st);
}

/* The SI options of every command: the grain diameter, gravity, a lid (--Hdim), the cell (--Rdim), the base
   (solve, profile, init). Target's base amplitude is its answer (see cmd_target). */
static int phys_inputs(const cli_args *a, cli_bed *b)
{
    int full = has_word("solve profile init", a->cmd), init = strcmp(a->cmd, "init") == 0;
    cli_phys *ph = &b->ph;
    ph->have = a->given[S_D];
    ph->d = a->num[S_D];
    ph->g = a->given[S_G] ? a->num[S_G] : vb_physical_default().g;
    if (!ph->have) {
        if (init) return fail("invalid_argument", "init needs --d (the grain diameter), positive");
        if (!(a->given[S_RDIM] || a->given[S_FREQ] || a->given[S_AMP] || a->given[S_G] || a->given[S_HDIM])) return 0;
        if (full) return fail("invalid_argument", "physical inputs need all of --d --Rdim --freq --amp (and optionally --g, --Hdim)");
        return fail("invalid_argument", "--Rdim, --freq, --g and --Hdim need --d (the grain diameter)");
    }
    if (a->given[S_HDIM]) {
        if (a->given[S_ZTOP]) return fail("invalid_argument", "give either --Hdim (the lid's height) or --ztop, not both");
        if (!(a->num[S_HDIM] > ph->d))
            return fail("invalid_argument", "--Hdim (the lid's height above the base) must exceed the grain diameter --d");
        ph->H = a->num[S_HDIM];
        b->p.z_top = ph->H / ph->d - 1.0; /* as vb_params_from_physical: a centre touching the lid */
        b->p.lid = 1;
    }
    /* solve and profile take the base in SI units or not at all (--d alone is a mistake); init may */
    if (full && (!init || a->given[S_RDIM] || a->given[S_FREQ] || a->given[S_AMP])) return phys_base(a, b);
    if (a->given[S_RDIM]) {
        if (a->given[S_R]) return fail("invalid_argument", "give either --R or --Rdim with --d, not both");
        ph->R = a->num[S_RDIM];
        b->p.R = ph->R / ph->d;
    }
    return phys_check(ph);
}

/* Everything a solving command needs; V_free: V* is not an input (target's answer, scaling's grid). */
static int build_bed(const cli_args *a, cli_bed *b, int V_free)
{
    vb_params chk;
    const char *why;
    int st;
    memset(b, 0, sizeof *b);
    b->repeat = a->given[S_REPEAT] ? (long)a->num[S_REPEAT] : 1;
    if ((st = model_params(a, &b->p)) != 0) return st;
    if ((st = phys_inputs(a, b)) != 0) return st;
    if (!b->ph.R && b->ph.have) b->ph.R = b->p.R * b->ph.d;
    if (phys_assess(b, NULL) & VB_IMPLAUSIBLE_NO_FIT) return fail("invalid_argument", g_implausible);
    if (b->p.lid && b->p.z_top == VB_ZTOP_OPEN)
        return fail("invalid_argument", "--lid needs a lid height: --ztop Z (or --Hdim H with --d)");
    if (a->given[S_ELID] && !b->p.lid)
        return fail("invalid_argument", "--elid is the restitution of a lid: give --lid with --ztop, or --Hdim");
    if (a->given[S_ELID] && !(a->num[S_ELID] > 0.0 && a->num[S_ELID] <= 1.0))
        return fail("invalid_argument", "--elid (grain-lid restitution) must lie in (0, 1]");
    if ((st = attach_table(&b->p)) != 0) return st;
    chk = b->p;
    if (V_free) chk.V = 1.0;
    if ((why = vb_params_problem(&chk)) != NULL) {
        if (b->ph.have && chk.z_top == VB_ZTOP_OPEN)
            return failf("invalid_argument", "%s (the physical inputs give R* = %g, V* = %g, an open cell)", why, chk.R,
                         chk.V);
        if (b->ph.have)
            return failf("invalid_argument", "%s (the physical inputs give R* = %g, V* = %g, z_top = %g)", why, chk.R,
                         chk.V, chk.z_top);
        return fail("invalid_argument", why);
    }
    return 0;
}

/* ================================================================================================
   RESULTS
   ================================================================================================ */
static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

static int cmp_double(const void *x, const void *y)
{
    double u = *(const double *)x, v = *(const double *)y;
    return (u > v) - (u < v);
}

static double median(double *t, long n)
{
    qsort(t, (size_t)n, sizeof t[0], cmp_double);
    return (n % 2) ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* Solve K times; the median wall time per solve goes to *time_us. Times live in a fixed array. */
static int solve_repeated(const cli_bed *b, vb_result *r, vb_profile *prof, double *time_us)
{
    static double times[CLI_MAX_REPEAT];
    long k;
    int st = VB_OK;
    for (k = 0; k < b->repeat; ++k) {
        double t0 = now_us();
        st = vb_solve(&b->p, r, prof);
        times[k] = now_us() - t0;
        if (st != VB_OK) break;
    }
    if (st == VB_OK) *time_us = median(times, b->repeat);
    return st;
}

static void j_warnings(int bits)
{
    int k;
    j_open("warnings", '[');
    for (k = 0; k < 30; ++k)
        if ((bits & (1 << k)) && vb_warning_name(1 << k)) j_str(NULL, vb_warning_name(1 << k));
    j_close(']');
}

/* The solve's keys, in their historical order, after "status" (and a command's own keys). */
static void j_solution(const vb_params *p, const vb_result *r, double t_us, int profile_nodes)
{
    j_num("eta0", r->eta0, "%.15g");
    j_num("T0", r->T0, "%.15g");
    j_num("dT0", r->dT0, "%.15g");
    j_num("zm", r->zm, "%.15g");
    j_num("Tm", r->Tm, "%.15g");
    j_num("N", r->N, "%.15g");
    j_long("n_rhs", r->work.n_rhs);
    j_long("n_rhs_last", r->n_rhs_last);
    j_long("n_shots", r->work.n_shots);
    j_num("time_us", t_us, "%.1f");
    j_num("err_zm", r->err_zm, "%.3e");
    j_num("err_Tm", r->err_Tm, "%.3e");
    j_num("flux_residual", r->flux_residual, "%.3e");
    j_num("number_residual", r->number_residual, "%.3e");
    j_long("n_steps", r->work.n_steps);
    j_long("n_outer", r->n_outer);
    j_bool("second_solution", r->second_solution);
    j_num("rtol", p->rtol == 0.0 ? 1e-8 : p->rtol, "%.3g"); /* the tolerance in force: 0 means the default */
    j_long("profile_nodes", profile_nodes);
    j_open("jac", '[');
    j_num(NULL, r->jac[0][0], "%.10g");
    j_num(NULL, r->jac[0][1], "%.10g");
    j_num(NULL, r->jac[1][0], "%.10g");
    j_num(NULL, r->jac[1][1], "%.10g");
    j_close(']');
    if (r->has_zc) j_num("zc", r->zc, "%.15g");
    else j_null("zc");
    j_num("eta_max", r->eta_max, "%.15g");
    if (r->second_solution && r->second_eta0 > 0.0) {
        j_open("second", '{');
        j_num("eta0", r->second_eta0, "%.15g");
        j_num("T0", r->second_T0, "%.15g");
        j_num("zm", r->second_zm, "%.15g");
        j_num("Tm", r->second_Tm, "%.15g");
        j_num("eta_max", r->second_eta_max, "%.15g");
        j_close('}');
    } else {
        j_null("second");
    }
    if (p->z_top == VB_ZTOP_OPEN) j_str("ztop", "open");
    else j_num("ztop", p->z_top, "%.15g");
    j_bool("lid", p->lid);
    j_num("top_weight", r->top_weight, "%.3e");
    j_num("z_tail", r->z_tail, "%.6g");
    j_num("trunc_zm", r->trunc_zm, "%.3e");
    j_num("trunc_Tm", r->trunc_Tm, "%.3e");
    j_warnings(r->warnings);
    j_str("branch", r->branch == VB_BRANCH_DENSE ? "dense" : "loose");
    if (r->N_max > 0.0) {
        j_num("N_max", r->N_max, "%.15g");
        j_num("err_N_max", r->err_N_max, "%.3e");
    } else {
        j_null("N_max");
    }
    j_bool("second_possible", r->second_possible);
    if (r->N_max > 0.0) j_str("N_max_kind", r->N_max_kind == VB_CAPACITY_BOUND ? "bound" : "fold");
    else j_null("N_max_kind");
    /* where the model applies: section 5's Knudsen numbers, the mean free path, the collisionless share */
    j_num("kn_v_base", r->kn_v_base, "%.6g");
    j_num("kn_r_base", r->kn_r_base, "%.6g");
    j_num("kn_v_zm", r->kn_v_zm, "%.6g");
    j_num("kn_r_zm", r->kn_r_zm, "%.6g");
    j_num("mfp_base", r->mfp_base, "%.6g");
    j_num("mfp_base_R", r->mfp_base / p->R, "%.6g");
    if (r->z_kn >= 0.0) j_num("z_kn", r->z_kn, "%.6g");
    else j_null("z_kn");
    j_num("collisionless_share", r->collisionless_share, "%.6g");
    if (p->lid) {
        j_num("e_lid", p->e_lid == 0.0 ? p->e_w : p->e_lid, "%.15g");
        j_num("lid_loss", r->lid_loss, "%.6g");
    }
    if (g_implausible[0]) j_str("implausible", g_implausible);
}

/* The results in SI units (after the dimensionless keys; the key names carry their units, and none repeats
   a top-level key, so a line can be searched for "zm": safely). z* = 0 is the centre of a grain resting on
   the base: zm_m = z_m* d is measured from there, zm_base_m = (z_m* + 1/2) d from the base plane. */
static void j_physical(const cli_phys *ph, const vb_params *p, const vb_result *r)
{
    double omega = 2.0 * CLI_PI * ph->freq, gd = ph->g * ph->d;
    if (!ph->have) return;
    j_open("physical", '{');
    j_num("d_m", ph->d, "%.15g");
    j_num("R_m", ph->R, "%.15g");
    j_num("g_m_s2", ph->g, "%.15g");
    if (p->lid) j_num("H_m", ph->H > 0.0 ? ph->H : (p->z_top + 1.0) * ph->d, "%.15g");
    if (ph->have_base) {
        j_num("freq_Hz", ph->freq, "%.15g");
        j_num("amp_m", ph->amp, "%.15g");
        j_num("omega_rad_s", omega, "%.15g");
        j_num("V_m_s", ph->amp * omega / sqrt(2.0), "%.15g");
        j_num("v_peak_m_s", ph->amp * omega, "%.15g");
        j_num("Gamma", ph->amp * omega * omega / ph->g, "%.15g");
    }
    if (r) {
        j_num("zm_m", r->zm * ph->d, "%.15g");
        j_num("zm_base_m", (r->zm + 0.5) * ph->d, "%.15g");
        j_num("err_zm_m", r->err_zm * ph->d, "%.3e");
        j_num("Tm_m2_s2", r->Tm * gd, "%.15g");
        j_num("err_Tm_m2_s2", r->err_Tm * gd, "%.3e");
        j_num("T0_m2_s2", r->T0 * gd, "%.15g");
        j_num("mfp_base_m", r->mfp_base * ph->d, "%.15g");
    }
    j_close('}');
}

/* The derived dimensionless inputs: V* and R* (the top is "ztop" among the solution's keys). */
static void j_inputs(const vb_params *p, int with_V)
{
    if (with_V) j_num("V", p->V, "%.15g");
    j_num("R", p->R, "%.15g");
}

/* ================================================================================================
   THE COMMANDS. Each gets argv[0] = its name and the options after it, and returns the exit code.
   ================================================================================================ */
static int cmd_solve(int argc, char **argv)
{
    cli_args a;
    cli_bed b;
    vb_result r;
    vb_profile prof;
    double t_us = 0.0;
    int st;
    if ((st = parse_args(argc, argv, &a)) != 0 || (st = build_bed(&a, &b, 0)) != 0) return st;
    vb_profile_init(&prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
    if (solve_repeated(&b, &r, a.given[S_BULK] ? NULL : &prof, &t_us) != VB_OK) return fail_result(&r);
    phys_assess(&b, &r);
    j_reset();
    j_open(NULL, '{');
    j_str("status", "ok");
    j_solution(&b.p, &r, t_us, a.given[S_BULK] ? 0 : prof.count);
    j_inputs(&b.p, 1);
    j_physical(&b.ph, &b.p, &r);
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
    printf("# model: flux %s, input %s, eos %s, top %s, ztop %s, rtol %.3g\n", FLUX_NAMES[p->flux], INPUT_NAMES[p->input],
           EOS_NAMES[p->eos], TOP_NAMES[p->top], top, p->rtol == 0.0 ? 1e-8 : p->rtol);
    if (b->ph.have) {
        printf("# physical: d %.15g m, R %.15g m, g %.15g m/s^2", b->ph.d, b->ph.R, b->ph.g);
        if (b->ph.have_base) printf(", freq %.15g Hz, amp %.15g m", b->ph.freq, b->ph.amp);
        printf(", z_m %.15g m above the base plane, T_m %.15g m^2/s^2\n", (r->zm + 0.5) * b->ph.d, r->Tm * b->ph.g * b->ph.d);
    }
    printf("# result: eta0 %.15g, T0* %.15g, z_m* %.15g (+- %.3e), T_m* %.15g (+- %.3e), N %.15g, eta_max %.15g, "
           "top_weight %.3e, warnings ", r->eta0, r->T0, r->zm, r->err_zm, r->Tm, r->err_Tm, r->N, r->eta_max, r->top_weight);
    for (k = 0; k < 30; ++k)
        if ((r->warnings & (1 << k)) && vb_warning_name(1 << k)) printf("%s%s", any++ ? "," : "", vb_warning_name(1 << k));
    printf("%s\n", any ? "" : "none");
    printf("# regime: kn_v %.4g at the base, %.4g at z_m*; mean free path at the base %.4g d (%.4g R); ", r->kn_v_base,
           r->kn_v_zm, r->mfp_base, r->mfp_base / p->R);
    if (r->z_kn >= 0.0) printf("collisionless (kn_v > 1) above z* = %.4g: %.4g of the grains\n", r->z_kn, r->collisionless_share);
    else printf("kn_v stays below 1 up to the top\n");
    if (g_implausible[0]) printf("# implausible: %s\n", g_implausible);
    printf("# rows: z* from 0 to %.15g every %.15g\n", zend, dz);
}

/* One pass over the rows: checks (print = 0) that every value is finite, or prints one column of the JSON
   arrays (col 0 z, 1 eta, 2 T, 3 kn_v, 4 kn_r, 5 mfp) or (col < 0) the CSV rows. The local Knudsen numbers
   and mean free path are section 5's (vb_knudsen_v, vb_knudsen_r, vb_mean_free_path). Returns 0, or 1 for a
   non-finite value. */
static int profile_rows(const vb_profile *prof, double R, double dz, double zend, long n, int col, int print)
{
    long i;
    for (i = 0; i <= n; ++i) {
        double z = i * dz, v[6];
        if (z > zend) z = zend;
        v[0] = z;
        if (vb_profile_eval(prof, z, &v[1], &v[2]) != VB_OK || !isfinite(v[1]) || !isfinite(v[2])) return 1;
        v[3] = vb_knudsen_v(v[1], v[2]);
        v[4] = vb_knudsen_r(v[1], R);
        v[5] = vb_mean_free_path(v[1]);
        if (!isfinite(v[3]) || !isfinite(v[4]) || !isfinite(v[5])) return 1;
        if (!print) continue;
        if (col < 0) printf("%.6g,%.10g,%.10g,%.6g,%.6g,%.6g\n", v[0], v[1], v[2], v[3], v[4], v[5]);
        else j_num(NULL, v[col], col < 3 ? "%.10g" : "%.6g");
    }
    return 0;
}

static int cmd_profile(int argc, char **argv)
{
    static const char *const cols[] = {"z", "eta", "T", "kn_v", "kn_r", "mfp"};
    cli_args a;
    cli_bed b;
    vb_result r;
    vb_profile prof;
    double t_us = 0.0, dz, zend;
    long n;
    int st, c;
    if ((st = parse_args(argc, argv, &a)) != 0 || (st = build_bed(&a, &b, 0)) != 0) return st;
    dz = a.given[S_DZ] ? a.num[S_DZ] : 0.25;
    if (a.given[S_NOHEADER] && a.choice[S_FORMAT] == 1) return fail("invalid_argument", "--no-header is for --format csv");
    vb_profile_init(&prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
    if (solve_repeated(&b, &r, &prof, &t_us) != VB_OK) return fail_result(&r);
    phys_assess(&b, &r);
    zend = profile_end(&b.p, &prof);
    if (!(zend / dz <= CLI_MAX_ROWS)) return fail("invalid_argument", "--dz is too small for this z_top (over 10^7 rows)");
    n = (long)floor(zend / dz + 1e-9);
    if (profile_rows(&prof, b.p.R, dz, zend, n, 0, 0)) return fail("nonfinite", "the profile holds a non-finite value");
    if (a.choice[S_FORMAT] == 0) {
        if (!a.given[S_NOHEADER]) profile_header(&b, &r, dz, zend);
        printf("z,eta,T,kn_v,kn_r,mfp\n");
        profile_rows(&prof, b.p.R, dz, zend, n, -1, 1);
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
    J.stream = stdout;                                   /* the arrays can be long: stream them */
    for (c = 0; c < 6; ++c) {
        j_open(cols[c], '[');
        profile_rows(&prof, b.p.R, dz, zend, n, c, 1);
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

static int cmd_ie(int argc, char **argv)
{
    cli_args a;
    vb_params p = vb_params_default();
    double ie, T, V;
    int st;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    if (!a.given[S_T] || !a.given[S_V]) return fail("invalid_argument", "ie needs --T and --V");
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
static int cmd_target(int argc, char **argv)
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
    zm = a.given[S_ZM];
    if (zm == a.given[S_TM]) return fail("invalid_argument", "target needs exactly one of --zm and --Tm");
    if (a.given[S_AMP]) return fail("invalid_argument", "target finds the amplitude: give --freq and --d, not --amp");
    if (a.given[S_FREQ] && !a.given[S_D]) return fail("invalid_argument", "the amplitude needs --freq and --d, both positive");
    if ((st = build_bed(&a, &b, 1)) != 0) return st;
    value = zm ? a.num[S_ZM] : a.num[S_TM];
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
    if (st == VB_ERR_TARGET_OUT_OF_REACH)
        return failf(vb_status_name(st), "%s (nearest reachable: V* = %.6g)", vb_status_string(st), op.V);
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

/* ------------------------------------------------------------------------------------------------
   Output files (init --out/--lammps-in, scaling --csv/--fit-json). A command's outputs are written all or
   none: every destination is checked before the work (and again before the first rename), every file is
   written and fsync'ed under a temporary name in its destination's directory (.vbXXXXXX: mkstemp, so it
   never follows a planted name, and short, so any legal name fits beside it), and only then are they
   renamed into place; stdout ("-", at most one output) is written last. Two outputs may not name the same
   file. --force replaces a regular file or a symbolic link to one (the link itself, never what it points
   to); nothing else is ever replaced: not a directory, device, FIFO or socket, and not a link to an open
   descriptor (/dev/stdout, /dev/fd/N, /proc/self/fd/N), whose replacement would replace a system file.
   ------------------------------------------------------------------------------------------------ */
#define CLI_MAX_OUT 2
#define CLI_PATH 4096

typedef struct cli_out {
    const char *opt;  /* the option that named it, for messages */
    const char *path; /* NULL: not written; "-": stdout */
    void (*write)(FILE *f, const void *ctx);
    const void *ctx;
    char tmp[CLI_PATH + 16];
    int made;    /* tmp exists */
    int existed; /* the destination existed at the last check (it is replaced) */
    int placed;
} cli_out;

static int out_is_stdout(const cli_out *o)
{
    return o->path && strcmp(o->path, "-") == 0;
}

/* The directory part of path ("." without a slash), in dir; 0, or 1 when it does not fit. */
static int out_dirname(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 0;
    if (!slash) return snprintf(dir, size, ".") >= (int)size;
    if (n == 0) n = 1; /* "/name" */
    if (n >= size) return 1;
    memcpy(dir, path, n);
    dir[n] = '\0';
    return 0;
}

static const char *file_kind(mode_t m)
{
    if (S_ISDIR(m)) return "a directory";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

/* Does path, or any link on its way, live in /proc (Linux's /proc/self/fd/N, reached from /dev/stdout or
   /dev/fd/N)? Such a link names an open descriptor of this process, not a file of the user's. */
static int out_fd_link(const char *path)
{
    char cur[CLI_PATH], dir[CLI_PATH], link[CLI_PATH];
    struct stat st;
    int hop;
    if (strlen(path) >= sizeof cur) return 0;
    strcpy(cur, path);
    for (hop = 0; hop < 40 && lstat(cur, &st) == 0 && S_ISLNK(st.st_mode); ++hop) {
        char *real;
        ssize_t n;
        int in_proc;
        if (out_dirname(cur, dir, sizeof dir) || (real = realpath(dir, NULL)) == NULL) return 0;
        in_proc = strcmp(real, "/proc") == 0 || strncmp(real, "/proc/", 6) == 0;
        free(real);
        if (in_proc) return 1;
        if ((n = readlink(cur, link, sizeof link - 1)) < 0) return 0;
        link[n] = '\0';
        if (link[0] == '/') strcpy(cur, link);
        else if ((size_t)snprintf(cur, sizeof cur, "%s/%s", dir, link) >= sizeof cur) return 0;
    }
    return 0;
}

/* May o's destination be written (force: replaced)? 0 and *existed, or the exit code. */
static int out_check(const cli_out *o, int force, int *existed)
{
    struct stat ls, ts;
    const char *p = o->path;
    size_t len = strlen(p);
    *existed = 0;
    if (!len) return failf("invalid_argument", "%s needs a file name (or - for stdout)", o->opt);
    if (p[len - 1] == '/') return failf("invalid_argument", "%s '%s' names a directory", o->opt, shown(p));
    if (len >= CLI_PATH) return failf("invalid_argument", "%s: the file name '%s' is too long", o->opt, shown(p));
    if (lstat(p, &ls) != 0) {
        if (errno == ENOENT) return 0; /* a new file (a missing directory is found by out_canon) */
        return failf("io_error", "%s: cannot use '%s': %s", o->opt, shown(p), strerror(errno));
    }
    if (S_ISLNK(ls.st_mode)) {
        if (out_fd_link(p))
            return failf("invalid_argument", "%s '%s' is a link to an open file descriptor, not a file: it is never "
                         "replaced (give - for stdout)", o->opt, shown(p));
        if (stat(p, &ts) != 0)
            return failf("invalid_argument", "%s '%s' is a symbolic link to nothing: --force replaces only a file or a "
                         "link to one; remove it first", o->opt, shown(p));
        if (!S_ISREG(ts.st_mode))
            return failf("invalid_argument", "%s '%s' is a symbolic link to %s: it is never replaced, even with --force",
                         o->opt, shown(p), file_kind(ts.st_mode));
    } else if (!S_ISREG(ls.st_mode)) {
        return failf("invalid_argument", "%s '%s' is %s: it is never replaced, even with --force%s", o->opt, shown(p),
                     file_kind(ls.st_mode), S_ISDIR(ls.st_mode) ? "" : " (give - for stdout)");
    }
    if (!force) return failf("invalid_argument", "'%s' exists: give --force to replace it", shown(p));
    *existed = 1;
    return 0;
}

/* The destination's canonical name: realpath of its directory, then its own name (malloc'ed; NULL and
   errno when the directory cannot be resolved). */
static char *out_canon(const char *path)
{
    char dir[CLI_PATH], *real, *out;
    const char *slash = strrchr(path, '/'), *base = slash ? slash + 1 : path;
    size_t n;
    if (out_dirname(path, dir, sizeof dir)) {
        errno = ENAMETOOLONG;
        return NULL;
    }
    if ((real = realpath(dir, NULL)) == NULL) return NULL;
    n = strlen(real) + strlen(base) + 2;
    if ((out = (char *)malloc(n)) != NULL) snprintf(out, n, "%s/%s", real, base);
    free(real);
    if (!out) errno = ENOMEM;
    return out;
}

/* Before any work: at most one output on stdout, every destination writable, no two the same file (the
   same directory and name, or the same existing file by any name: a hard link, a symbolic link). */
static int outputs_plan(const cli_out *o, int n, int force)
{
    char *canon[CLI_MAX_OUT] = {NULL};
    struct stat s[CLI_MAX_OUT][2];
    int have[CLI_MAX_OUT][2], i, j, k, st = 0, ex, nstd = 0;
    for (i = 0; i < n; ++i) nstd += out_is_stdout(&o[i]);
    if (nstd > 1) return fail("invalid_argument", "at most one output can go to stdout (-)");
    for (i = 0; i < n && !st; ++i) {
        have[i][0] = have[i][1] = 0;
        if (!o[i].path || out_is_stdout(&o[i])) continue;
        if ((st = out_check(&o[i], force, &ex)) != 0) break;
        if ((canon[i] = out_canon(o[i].path)) == NULL) {
            st = failf("io_error", "%s: cannot write '%s': its directory: %s", o[i].opt, shown(o[i].path), strerror(errno));
            break;
        }
        have[i][0] = lstat(o[i].path, &s[i][0]) == 0;
        have[i][1] = stat(o[i].path, &s[i][1]) == 0;
        for (j = 0; j < i && !st; ++j) {
            int same = canon[j] && strcmp(canon[i], canon[j]) == 0;
            for (k = 0; k < 4 && !same; ++k) /* each name's entry and its target against the other's */
                same = have[i][k / 2] && have[j][k % 2] && s[i][k / 2].st_dev == s[j][k % 2].st_dev &&
                       s[i][k / 2].st_ino == s[j][k % 2].st_ino;
            if (same)
                st = failf("invalid_argument", "%s '%s' and %s '%s' are the same file: each output needs its own",
                           o[j].opt, shown(o[j].path), o[i].opt, shown(o[i].path));
        }
    }
    for (i = 0; i < n; ++i) free(canon[i]);
    return st;
}

/* o's content under a fresh temporary name beside its destination, flushed to the disk; 0 or the exit code
   (nothing left behind). */
static int out_temp(cli_out *o)
{
    char dir[CLI_PATH];
    mode_t mask;
    FILE *f;
    int fd, werr, e;
    if (out_dirname(o->path, dir, sizeof dir))
        return failf("invalid_argument", "%s: the file name '%s' is too long", o->opt, shown(o->path));
    snprintf(o->tmp, sizeof o->tmp, "%s/.vbXXXXXX", dir);
    if ((fd = mkstemp(o->tmp)) < 0)
        return failf("io_error", "cannot create a file beside '%s': %s", shown(o->path), strerror(errno));
    o->made = 1;
    mask = umask(0); /* mkstemp makes the file 0600; give it the permissions fopen would */
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0 || (f = fdopen(fd, "w")) == NULL) {
        e = errno;
        close(fd);
        return failf("io_error", "cannot write beside '%s': %s", shown(o->path), strerror(e));
    }
    o->write(f, o->ctx);
    werr = fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0;
    e = errno;
    if (fclose(f) != 0 && !werr) werr = 1, e = errno;
    if (werr)
        return failf("io_error", "error writing '%s': %s (the old file, if any, is untouched)", shown(o->path),
                     strerror(e ? e : EIO));
    return 0;
}

/* Put o in place: link() where nothing may be replaced (it fails if a file appeared meanwhile), rename()
   over a checked file with --force (it replaces a file or a link, not what a link points to). 0 or errno. */
static int out_place(cli_out *o, int force)
{
    if (!(force && o->existed)) {
        if (link(o->tmp, o->path) == 0) {
            unlink(o->tmp);
            o->made = 0;
            o->placed = 1;
            return 0;
        }
        if (errno == EEXIST) return EEXIST;
        /* a file system without hard links: rename, which may replace only what appeared since the check */
    }
    if (rename(o->tmp, o->path) != 0) return errno;
    o->made = 0;
    o->placed = 1;
    return 0;
}

static void outputs_drop(cli_out *o, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (o[i].made) {
            unlink(o[i].tmp);
            o[i].made = 0;
        }
}

/* Write the outputs planned by outputs_plan: all files or none, then stdout. 0 or the exit code. */
static int outputs_write(cli_out *o, int n, int force)
{
    char done[512];
    int i, j, st = 0, e;
    size_t k;
    for (i = 0; i < n; ++i) o[i].made = o[i].placed = o[i].existed = 0;
    for (i = 0; i < n && !st; ++i)
        if (o[i].path && !out_is_stdout(&o[i])) st = out_temp(&o[i]);
    for (i = 0; i < n && !st; ++i) /* again: the work took time, and a destination may have changed */
        if (o[i].path && !out_is_stdout(&o[i])) st = out_check(&o[i], force, &o[i].existed);
    if (st) {
        outputs_drop(o, n);
        return st;
    }
    for (i = 0; i < n; ++i) {
        if (!o[i].path || out_is_stdout(&o[i]) || (e = out_place(&o[i], force)) == 0) continue;
        /* undo what can be undone: a new file is removed again; a replaced one cannot be brought back */
        outputs_drop(o, n);
        done[0] = '\0';
        for (j = 0, k = 0; j < i && k < sizeof done; ++j)
            if (o[j].placed) {
                int removed = !o[j].existed && unlink(o[j].path) == 0;
                k += (size_t)snprintf(done + k, sizeof done - k, "; '%s' %s", shown(o[j].path),
                                      removed ? "was removed again" : "was already replaced");
            }
        if (e == EEXIST && !force)
            return failf("invalid_argument", "'%s' exists: give --force to replace it%s", shown(o[i].path), done);
        return failf("io_error", "cannot move the new file to '%s': %s%s", shown(o[i].path), strerror(e), done);
    }
    for (i = 0; i < n; ++i)
        if (out_is_stdout(&o[i])) o[i].write(stdout, o[i].ctx);
    return 0;
}

/* The embedding command init (a LAMMPS data file in the steady state) and its random numbers. */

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

/* Write the LAMMPS data file (read_data with atom_style sphere): Atoms "id type diameter density x y z",
   Velocities "id vx vy vz wx wy wz" (no spin). Box: the cell's square [-R, R]^2, z from the base (0) to
   (z_top + 1) d or higher, above every sphere (a Knudsen tail has no top). */
static void write_lammps(FILE *f, const cli_bed *b, double rho, const vb_result *r, const vb_profile *prof, int M,
                         uint64_t seed, const double *xyz, const double *vel)
{
    const vb_params *p = &b->p;
    double d = b->ph.d, R = p->R * d, zhi = (prof->z_top + 1.0) * d;
    int i;
    for (i = 0; i < M; ++i)
        if (xyz[3 * i + 2] + d > zhi) zhi = xyz[3 * i + 2] + d;
    fprintf(f,
            "LAMMPS data file: vibrobed %s init, N %.15g R* %.15g V* %.15g e %g e_w %g e_b %g (z_m* %.6g T_m* %.6g); "
            "d %.15g rho %.15g g %.15g seed %llu\n\n",
            vb_version(), p->N, p->R, p->V, p->e, p->e_w, p->e_b, r->zm, r->Tm, d, rho, b->ph.g, (unsigned long long)seed);
    fprintf(f, "%d atoms\n1 atom types\n\n", M);
    fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n0 %.17g zlo zhi\n\n", -R, R, -R, R, zhi);
    fprintf(f, "Atoms # sphere\n\n");
    for (i = 0; i < M; ++i)
        fprintf(f, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, d, rho, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    fprintf(f, "\nVelocities\n\n");
    for (i = 0; i < M; ++i) fprintf(f, "%d %.17g %.17g %.17g 0 0 0\n", i + 1, vel[3 * i], vel[3 * i + 1], vel[3 * i + 2]);
}

/* Place the grains; 0 and the arrays (the caller frees them), or the exit code. */
static int init_place(const cli_bed *b, const vb_profile *prof, int M, uint64_t seed, double **xyz, double **vel)
{
    cli_rng rng;
    int *work, st, i;
    *xyz = (double *)malloc(sizeof(double) * 3 * (size_t)M);
    *vel = (double *)malloc(sizeof(double) * 3 * (size_t)M);
    work = (int *)malloc(sizeof(int) * 2 * (size_t)M);
    if (!*xyz || !*vel || !work) {
        free(work);
        return failf("out_of_memory", "not enough memory for --M %d particles", M);
    }
    rng.s = seed;
    st = vb_dem_init(prof, &b->p, b->ph.d, b->ph.g, M, cli_uniform, &rng, *xyz, *vel, work);
    free(work);
    if (st != VB_OK) return fail_status(st);
    /* huge SI inputs: a coordinate, velocity or box size that overflows is not written */
    for (i = 0; i < 3 * M; ++i)
        if (!isfinite((*xyz)[i] + b->ph.d) || !isfinite((*vel)[i])) break; /* + d: the box's top */
    if (i < 3 * M || !isfinite((prof->z_top + 1.0) * b->ph.d) || !isfinite(b->p.R * b->ph.d))
        return fail("invalid_argument", "the bed's coordinates or velocities overflow in these units (--d, --g)");
    return 0;
}

/* init --lammps-in: the LAMMPS input for the data file (cli/lammps.h); r NULL before the solve
   (T_ref 0: the checks that do not need it). NULL, or what is wrong. */
static const char *lammps_bed(struct cli_lammps_bed *lb, const cli_bed *b, double rho, int M, const vb_result *r,
                              const char *data, uint64_t seed)
{
    cli_lammps_bed_default(lb);
    lb->d = b->ph.d;
    lb->rho = rho;
    lb->N = M;
    lb->R = b->p.R * b->ph.d;
    lb->g = b->ph.g;
    lb->freq = b->ph.have_base ? b->ph.freq : 50.0;
    lb->amp = b->ph.have_base ? b->ph.amp : vb_amplitude_from_V(b->p.V, lb->freq, b->ph.d, b->ph.g);
    lb->e = b->p.e;
    lb->e_w = b->p.e_w;
    lb->e_b = b->p.e_b;
    lb->H = b->ph.H > 0.0 ? b->ph.H : (b->p.lid ? (b->p.z_top + 1.0) * b->ph.d : 0.0);
    lb->data_file = data;
    lb->T_ref = r ? r->T0 : 0.0; /* the model's base temperature sets the design speeds of the stiffness */
    lb->seed = (unsigned long)seed;
    return cli_lammps_problem(lb);
}

static void lammps_in_writer(FILE *f, const void *ctx)
{
    cli_write_lammps_input(f, (const struct cli_lammps_bed *)ctx);
}

/* init --out's content, for outputs_write */
typedef struct init_data {
    const cli_bed *b;
    double rho;
    const vb_result *r;
    const vb_profile *prof;
    int M;
    uint64_t seed;
    const double *xyz, *vel;
} init_data;

static void init_data_writer(FILE *f, const void *ctx)
{
    const init_data *d = (const init_data *)ctx;
    write_lammps(f, d->b, d->rho, d->r, d->prof, d->M, d->seed, d->xyz, d->vel);
}

/* init: solve the bed, place --M particles in its steady state (vb_dem_init), write them for LAMMPS. */
static int cmd_init(int argc, char **argv)
{
    cli_args a;
    cli_bed b;
    vb_result r;
    vb_profile prof;
    struct cli_lammps_bed lb;
    init_data data;
    cli_out o[2];
    double *xyz = NULL, *vel = NULL, zsum = 0.0, v2sum = 0.0, seed;
    int M, st, i, force;
    const char *why;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    if (!a.given[S_OUT]) return fail("invalid_argument", "init needs --out FILE");
    if (!a.given[S_RHO]) return fail("invalid_argument", "init needs --rho (the grain density), positive");
    if (a.given[S_LAMMPS_IN] && strcmp(a.text[S_OUT], "-") == 0)
        return fail("invalid_argument", "--lammps-in reads the data file by name: give --out FILE, not -");
    force = a.given[S_FORCE];
    memset(o, 0, sizeof o);
    o[0].opt = "--out";
    o[0].path = a.text[S_OUT];
    o[0].write = init_data_writer;
    o[0].ctx = &data;
    o[1].opt = "--lammps-in";
    o[1].path = a.given[S_LAMMPS_IN] ? a.text[S_LAMMPS_IN] : NULL;
    o[1].write = lammps_in_writer;
    o[1].ctx = &lb;
    if ((st = outputs_plan(o, 2, force)) != 0) return st; /* before any work; checked again before the renames */
    if ((st = build_bed(&a, &b, 0)) != 0) return st;
    seed = a.given[S_SEED] ? a.num[S_SEED] : 1.0;
    if (a.given[S_M]) M = (int)a.num[S_M];
    else if (b.p.N >= 1.0 && b.p.N <= CLI_MAX_M) M = (int)floor(b.p.N + 0.5);
    else return fail("invalid_argument", "N is not a usable --M: give --M");
    if (a.given[S_LAMMPS_IN] && (why = lammps_bed(&lb, &b, a.num[S_RHO], M, NULL, a.text[S_OUT], (uint64_t)seed)) != NULL)
        return fail("invalid_argument", why); /* what can be checked before the solve */
    vb_profile_init(&prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
    if (vb_solve(&b.p, &r, &prof) != VB_OK) return fail_result(&r);
    phys_assess(&b, &r);
    st = init_place(&b, &prof, M, (uint64_t)seed, &xyz, &vel);
    if (st == 0 && a.given[S_LAMMPS_IN] &&
        (why = lammps_bed(&lb, &b, a.num[S_RHO], M, &r, a.text[S_OUT], (uint64_t)seed)) != NULL)
        st = fail("invalid_argument", why);
    if (st == 0) {
        data.b = &b;
        data.rho = a.num[S_RHO];
        data.r = &r;
        data.prof = &prof;
        data.M = M;
        data.seed = (uint64_t)seed;
        data.xyz = xyz;
        data.vel = vel;
        st = outputs_write(o, 2, force);
    }
    /* a file on stdout is all stdout carries: the JSON line is left out */
    if (st == 0 && !out_is_stdout(&o[0]) && !out_is_stdout(&o[1])) { /* the sample's own z_m* and T_m* beside the model's: a quick check that the file is the steady state */
        for (i = 0; i < M; ++i) {
            zsum += xyz[3 * i + 2] / b.ph.d - 0.5;
            v2sum += (vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]) /
                     (b.ph.g * b.ph.d);
        }
        j_reset();
        j_open(NULL, '{');
        j_str("status", "ok");
        j_str("out", a.text[S_OUT]);
        j_long("M", M);
        j_num("seed", seed, "%.0f");
        j_num("d", b.ph.d, "%.15g");
        j_num("rho", a.num[S_RHO], "%.15g");
        j_num("g", b.ph.g, "%.15g");
        j_num("V", b.p.V, "%.15g");
        j_num("zm", r.zm, "%.15g");
        j_num("Tm", r.Tm, "%.15g");
        j_num("zm_sample", zsum / M, "%.6g");
        j_num("Tm_sample", v2sum / (3.0 * M), "%.6g");
        j_inputs(&b.p, 0);
        if (b.p.z_top == VB_ZTOP_OPEN) j_str("ztop", "open");
        else j_num("ztop", b.p.z_top, "%.15g");
        j_warnings(r.warnings);
        if (g_implausible[0]) j_str("implausible", g_implausible);
        j_physical(&b.ph, &b.p, &r);
        st = emit_result();
    }
    free(xyz);
    free(vel);
    return st;
}

/* ------------------------------------------------------------------------------------------------
   scaling: a grid of (N, V*) solved with warm starts; the grid as CSV, the log-log fit as JSON, each in a
   stream of its own.
   ------------------------------------------------------------------------------------------------ */
static void scaling_csv(FILE *f, const double *Ns, int nN, const double *Vs, int nV, const vb_result *grid)
{
    int i, j;
    fprintf(f, "N,V,status,zm,Tm,eta0,T0,zc\n");
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            if (r->status != VB_OK) {
                fprintf(f, "%.10g,%.10g,%s,,,,,\n", Ns[i], Vs[j], vb_status_name(r->status));
                continue;
            }
            fprintf(f, "%.10g,%.10g,ok,%.10g,%.10g,%.10g,%.10g,", Ns[i], Vs[j], r->zm, r->Tm, r->eta0, r->T0);
            if (r->has_zc) fprintf(f, "%.10g", r->zc);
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
} scaling_out;

static void scaling_csv_writer(FILE *f, const void *ctx)
{
    const scaling_out *so = (const scaling_out *)ctx;
    scaling_csv(f, so->Ns, so->nN, so->Vs, so->nV, so->grid);
}

static void text_writer(FILE *f, const void *ctx)
{
    fputs(((const scaling_out *)ctx)->fitline, f);
}

static int cmd_scaling(int argc, char **argv)
{
    static vb_result grid[CLI_MAX_GRID * CLI_MAX_GRID];
    static char fitline[CLI_JSON_CAP];
    double Ns[CLI_MAX_GRID], Vs[CLI_MAX_GRID], t0 = now_us();
    int nN, nV, i, j, st, tty, ok = 0, force;
    const char *csv, *fit;
    cli_args a;
    cli_bed b;
    vb_scaling sc;
    cli_out o[2];
    scaling_out so;
    if ((st = parse_args(argc, argv, &a)) != 0) return st;
    nN = parse_list(a.given[S_NLIST] ? a.text[S_NLIST] : "350,500,700,1000", Ns);
    nV = parse_list(a.given[S_VLIST] ? a.text[S_VLIST] : "0.74:1.544:6", Vs);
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
        memcpy(fitline, J.buf, J.n);
        fitline[J.n] = '\0';
        j_reset();
    }
    so.Ns = Ns;
    so.nN = nN;
    so.Vs = Vs;
    so.nV = nV;
    so.grid = grid;
    so.fitline = fitline;
    return outputs_write(o, 2, force); /* files first, stdout last: when a file cannot be written, stdout stays empty */
}

/* ================================================================================================
   THE COMMAND TABLE. A command is one line here: its name, its function, its synopsis, a one-line summary
   and a description; options name their commands in the option table.
   ================================================================================================ */
typedef struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *synopsis, *summary, *description;
} cli_command;

static const cli_command COMMANDS[] = {
    {"solve", cmd_solve, "[options]", "solve one bed: one JSON line",
     "Solve the steady state of one bed and print one JSON line: status; the base state eta0, T0, dT0; the "
     "centre-of-mass height zm (z_m*) and mean temperature Tm (T_m*) with their error estimates err_zm, err_Tm; N "
     "recomputed; the work n_rhs, n_rhs_last, n_shots, n_steps, n_outer and time_us (the median wall time over "
     "--repeat); flux_residual, number_residual; rtol in force; profile_nodes; jac (for --guess); zc (Knudsen "
     "transition height, or null); eta_max (the densest layer); second (the bed's other solution "
     "{eta0,T0,zm,Tm,eta_max}, or null) and second_solution, second_possible; the top: ztop (\"open\" or the "
     "height), lid, top_weight, z_tail, trunc_zm, trunc_Tm, warnings (an array of short codes: top_truncation, "
     "top_unconverged, knudsen, dense_layer, implausible_input: what the result should not be trusted for); "
     "branch; N_max (the bed's capacity where known, else null) with err_N_max and N_max_kind (fold: the "
     "capacity; bound: an upper bound, the cell holds at most N_max); where the model applies: kn_v_base, "
     "kn_r_base, kn_v_zm, kn_r_zm (the vertical and radial Knudsen numbers of the paper's section 5, "
     "sqrt(pi)/(24 eta T*) and sqrt(pi)/(24 eta R*), at the base and at z_m*; above 1 a grain flies without "
     "meeting another), mfp_base (the mean free path at the base in grain diameters) and mfp_base_R (in cell "
     "radii), z_kn (the lowest height where kn_v reaches 1, or null) and collisionless_share (the share of the "
     "grains above it; knudsen from 0.5); with a lid, e_lid and lid_loss (the share of the base's input the "
     "lid takes); implausible (with physical inputs that look wrong: which and why); the inputs V (V*) and "
     "R (R*). With physical inputs, a \"physical\" object gives the results in SI units: d_m, R_m, "
     "g_m_s2, H_m (a lid), freq_Hz, amp_m, omega_rad_s, V_m_s (the base's rms velocity A0 omega/sqrt 2), "
     "v_peak_m_s (A0 omega), Gamma (the peak acceleration A0 omega^2/g), zm_m (z_m* d: above the centre of a "
     "grain resting on the base), zm_base_m ((z_m* + 1/2) d: above the base plane), err_zm_m, Tm_m2_s2 "
     "(T_m* g d), err_Tm_m2_s2, T0_m2_s2, mfp_base_m."},
    {"profile", cmd_profile, "[options]", "solve one bed: eta and T* against height (CSV or JSON)",
     "Solve one bed and print its packing fraction eta and granular temperature T* every --dz from z* = 0 to "
     "the top (for an open cell: to where the analytic dilute tail takes over, z_tail). The CSV starts with "
     "'# ' comment lines (the bed's parameters, the units, the bulk results, the regime), then the header "
     "z,eta,T,kn_v,kn_r,mfp and the rows: height, packing fraction, temperature, the local vertical and radial "
     "Knudsen numbers and the mean free path in grain diameters. --format json prints one JSON object instead: "
     "solve's keys, dz, n_rows and the arrays z, eta, T, kn_v, kn_r, mfp."},
    {"ie", cmd_ie, "--T T* --V V* [options]", "the base's energy input I_e* at one (T*, V*)",
     "Print the energy input I_e* of the base at base temperature T* and base velocity V* as one JSON line: "
     "status, input, T, V, eb, ie."},
    {"target", cmd_target, "--zm Z | --Tm T [options]", "the base velocity V* (and amplitude) for a target z_m* or T_m*",
     "Find the base velocity V* that gives a target z_m* (--zm) or T_m* (--Tm), the other inputs fixed, and "
     "print one JSON line: status, target (zm or Tm), value, V (the answer), amp (with --freq and --d: the base "
     "amplitude A0 in m), then solve's keys at that V* (the counters add up all the solves made) and, with --d, "
     "the physical object. A target out of reach exits 1 with target_out_of_reach and the nearest reachable V*."},
    {"init", cmd_init, "--out FILE --d D --rho RHO [options]", "a LAMMPS data file of grains in the bed's steady state",
     "Solve one bed, place --M grains in its steady state (heights drawn from eta(z*), horizontal positions "
     "uniform, no overlaps, Maxwellian velocities at the local T*) and write a LAMMPS data file (atom_style "
     "sphere, SI units, z from the base plane) to --out, and with --lammps-in a LAMMPS input. The outputs are "
     "written all or none: each under a temporary name in its directory, every destination checked again, then "
     "renamed into place, so a failed write or refusal leaves every old file untouched and no new one. The "
     "destinations are checked before the solve; two options naming the same file are refused. An existing "
     "FILE is replaced only with --force (see there). Prints one JSON line: "
     "status, out, M, seed, d, rho, g, V, zm, Tm, the sample's own zm_sample and Tm_sample, R, ztop and the "
     "physical object. Physical base inputs (--Rdim --freq --amp) may replace --R and --V."},
    {"scaling", cmd_scaling, "[--N LIST] [--V LIST] [options]", "a grid of (N, V*) as CSV and its scaling exponents as JSON",
     "Solve every bed of the grid --N x --V (each warm-started from solved neighbours) and fit ln y = a + "
     "b ln N + c ln V* to z_m* and T_m*. The grid goes to stdout as CSV (N,V,status,zm,Tm,eta0,T0,zc; a bed "
     "without a solution has its status and empty fields), or to --csv FILE. The fit is one JSON line (status, "
     "zm_N, zm_V, Tm_N, Tm_V, their standard errors err_zm_N ..., the ranges [lo, hi] of local slopes between "
     "neighbours in the order given, zm_N_range ... (null where no two neighbours along that axis solved), and "
     "n_points) written to --fit-json FILE, or to stdout when the grid goes to a file: the two never share a "
     "stream. Files are written all or none, as init's. While it runs, a progress line goes to stderr when stderr is a terminal."},
};
#define N_COMMANDS ((int)(sizeof COMMANDS / sizeof COMMANDS[0]))

/* ================================================================================================
   HELP: the same text as --help (plain, wrapped) and as the manual page (help --man, roff).
   ================================================================================================ */
static const char HELP_INTRO[] =
    "vibrobed predicts the steady state of a vibrofluidized granular bed - N spheres in a cylinder on a vibrating "
    "base - with the hydrodynamic model of Martin, Huntley and Wildman (J. Fluid Mech. 535, 2005): profiles of "
    "packing fraction eta and granular temperature T*, the centre-of-mass height z_m* and the mean temperature T_m*.";
static const char HELP_UNITS[] =
    "Units: inputs and outputs are dimensionless unless a name says otherwise: lengths in grain diameters d (z* = 0 "
    "is the centre of a grain resting on the base, so a height z* is (z* + 1/2) d above the base plane), "
    "temperatures T* = T/(g d), velocities V* = V/sqrt(g d). Physical inputs (--d, --Rdim, --freq, --amp, --g, "
    "--Hdim) are in SI units (m, Hz, m/s^2); with them the JSON also holds the derived dimensionless inputs (V, R, "
    "ztop) and a \"physical\" object with results in SI units, each key ending in its unit (zm_m, Tm_m2_s2, ...).";
static const char HELP_CONVENTIONS[] =
    "Options: --opt value or --opt=value; the last of a repeated option wins; numbers must be finite. Results go "
    "to stdout and only there, and every number in them is finite (inputs whose results would overflow are "
    "refused). "
    "An error prints one JSON line on stderr, {\"status\":\"<name>\",\"error\":\"<message>\"} (with N_max, "
    "err_N_max, N_max_kind and fold when a solve found the bed's capacity or a bound of it, and implausible when "
    "physical inputs look wrong), and nothing on stdout.";
static const char HELP_ENVIRONMENT[] =
    "VIBROBED_CACHE: the directory where --input sine keeps its table (one file per e_b, built once in "
    "seconds, read back in a millisecond); empty: no cache. Unset: $XDG_CACHE_HOME, else $HOME/.cache. The "
    "directory must belong to the user (or root) and be writable by no one else unless it is sticky; a file is "
    "read only if it is a regular file of the user's that no one else can write, written by this build, intact "
    "and valid. Anything else is never trusted: the table is built again (the results are the same), the file "
    "replaced where the directory allows, and a note on stderr says why when the cache was refused.";
static const char *const HELP_EXIT[][2] = {
    {"0", "success"},
    {"1", "a valid bed without a solution: too_dense, not_fluidized, no_convergence, target_out_of_reach, ..."},
    {"2", "invalid input: usage, unknown_option, invalid_argument"},
    {"3", "an output could not be written: io_error (or out_of_memory)"},
};
static const char *const HELP_EXAMPLES[] = {
    "vibrobed solve --N 700 --V 1.142",
    "vibrobed solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385",
    "vibrobed profile --V 1.544 --dz 0.5 > profile.csv",
    "vibrobed target --zm 4.75 --freq 50 --d 0.005",
    "vibrobed init --out bed.data --d 0.005 --rho 2500",
    "vibrobed scaling --N 350,700 --V 0.74:1.544:4 --csv grid.csv > fit.json",
};

/* Print text wrapped to 79 columns; the first line continues at column col, the others start at indent. */
static void wrap(const char *text, int indent, int col)
{
    const char *s = text;
    while (*s) {
        const char *w = s;
        int len;
        while (*w && *w != ' ') ++w;
        len = (int)(w - s);
        if (col > indent && col + 1 + len > 79) {
            printf("\n%*s", indent, "");
            col = indent;
        } else if (col > indent) {
            putchar(' ');
            ++col;
        }
        printf("%.*s", len, s);
        col += len;
        s = *w ? w + 1 : w;
    }
    putchar('\n');
}

/* The option's value in help: its metavar (a choice's values are listed in its text). */
static void option_value(const cli_option *o, char *out, size_t size)
{
    snprintf(out, size, "%s", o->kind == K_FLAG ? "" : o->metavar);
}

/* The option's help with its default (and accepted values) appended. */
static void option_text(const cli_option *o, char *out, size_t size)
{
    char names[160];
    if (o->kind == K_CHOICE) {
        join_names(o->choices, names, sizeof names);
        snprintf(out, size, "%s (accepted values: %s; default %s)", o->help, names, o->deflt);
    } else if (o->deflt) {
        snprintf(out, size, "%s (default %s)", o->help, o->deflt);
    } else {
        snprintf(out, size, "%s", o->help);
    }
}

static void help_command(const cli_command *c)
{
    int i;
    printf("Usage: vibrobed %s %s\n\n", c->name, c->synopsis);
    wrap(c->description, 0, 0);
    printf("\nOptions:\n");
    for (i = 0; i < N_OPTIONS; ++i) {
        const cli_option *o = &OPTIONS[i];
        char val[160], text[1024];
        int col;
        if (!o->help || !has_word(o->cmds, c->name)) continue;
        option_value(o, val, sizeof val);
        option_text(o, text, sizeof text);
        col = printf("  %s%s%s", o->name, val[0] ? " " : "", val);
        if (col > 24) {
            printf("\n%*s", 26, "");
            col = 26;
        } else {
            printf("%*s", 26 - col, "");
            col = 26;
        }
        wrap(text, 26, col);
    }
    printf("  --help, -h%*sprint this help and exit\n\n", 14, "");
    wrap("Exit status: 0 on success, 1 for a bed without a solution, 2 for invalid input, 3 for an output error "
         "(see vibrobed --help).", 0, 0);
}

static void help_main(void)
{
    int i;
    printf("vibrobed %s: the steady state of a vibrofluidized granular bed\n\n", vb_version());
    printf("Usage: vibrobed COMMAND [options]\n");
    printf("       vibrobed COMMAND --help       the options of one command\n");
    printf("       vibrobed --help | -h | help   this summary (help --man: the manual page, as roff)\n");
    printf("       vibrobed --version            the version, as JSON\n\n");
    wrap(HELP_INTRO, 0, 0);
    printf("\nCommands:\n");
    for (i = 0; i < N_COMMANDS; ++i) printf("  %-10s%s\n", COMMANDS[i].name, COMMANDS[i].summary);
    printf("\n");
    wrap(HELP_UNITS, 0, 0);
    printf("\n");
    wrap(HELP_CONVENTIONS, 0, 0);
    printf("\nEnvironment:\n");
    wrap(HELP_ENVIRONMENT, 2, printf("  "));
    printf("\nExit status:\n");
    for (i = 0; i < (int)(sizeof HELP_EXIT / sizeof HELP_EXIT[0]); ++i) wrap(HELP_EXIT[i][1], 5, printf("  %s  ", HELP_EXIT[i][0]));
    printf("\nExamples:\n");
    for (i = 0; i < (int)(sizeof HELP_EXAMPLES / sizeof HELP_EXAMPLES[0]); ++i) printf("  %s\n", HELP_EXAMPLES[i]);
}

/* Text for roff: backslashes and hyphens escaped (a "-" in roff may become a typographic hyphen, which
   breaks copying options), a leading '.' or '\'' protected. */
static void roff(const char *s)
{
    if (*s == '.' || *s == '\'') printf("\\&");
    for (; *s; ++s) {
        if (*s == '\\') printf("\\e");
        else if (*s == '-') printf("\\-");
        else putchar(*s);
    }
}

static void man_command(const cli_command *c)
{
    int i;
    printf(".SS ");
    roff(c->name);
    printf("\n.B vibrobed ");
    roff(c->name);
    printf("\n");
    roff(c->synopsis);
    printf("\n.PP\n");
    roff(c->description);
    printf("\n");
    for (i = 0; i < N_OPTIONS; ++i) {
        const cli_option *o = &OPTIONS[i];
        char val[160], text[1024];
        if (!o->help || !has_word(o->cmds, c->name)) continue;
        option_value(o, val, sizeof val);
        option_text(o, text, sizeof text);
        printf(".TP\n\\fB");
        roff(o->name);
        printf("\\fR");
        if (val[0]) {
            printf(" \\fI");
            roff(val);
            printf("\\fR");
        }
        printf("\n");
        roff(text);
        printf("\n");
    }
}

static void man_page(void)
{
    int i;
    printf(".\\\" The manual of vibrobed, generated by `vibrobed help --man` from the text of --help (make man).\n");
    printf(".TH VIBROBED 1 \"\" \"vibrobed %s\" \"User Commands\"\n", vb_version());
    printf(".\\\" no hyphenation or justification: the text is full of option names and JSON keys\n.nh\n.ad l\n");
    printf(".SH NAME\nvibrobed \\- the steady state of a vibrofluidized granular bed\n.SH SYNOPSIS\n");
    for (i = 0; i < N_COMMANDS; ++i) {
        printf(".B vibrobed %s\n", COMMANDS[i].name);
        roff(COMMANDS[i].synopsis);
        printf("\n.br\n");
    }
    printf(".B vibrobed\n\\fICOMMAND\\fR \\fB\\-\\-help\\fR\n.br\n.B vibrobed \\-\\-help\n.br\n.B vibrobed \\-\\-version\n");
    printf(".SH DESCRIPTION\n");
    roff(HELP_INTRO);
    printf("\n.PP\n");
    roff(HELP_UNITS);
    printf("\n.PP\n");
    roff(HELP_CONVENTIONS);
    printf("\n.SH COMMANDS\n");
    for (i = 0; i < N_COMMANDS; ++i) man_command(&COMMANDS[i]);
    printf(".SH ENVIRONMENT\n");
    roff(HELP_ENVIRONMENT);
    printf("\n.SH EXIT STATUS\n");
    for (i = 0; i < (int)(sizeof HELP_EXIT / sizeof HELP_EXIT[0]); ++i) {
        printf(".TP\n%s\n", HELP_EXIT[i][0]);
        roff(HELP_EXIT[i][1]);
        printf("\n");
    }
    printf(".SH EXAMPLES\n");
    for (i = 0; i < (int)(sizeof HELP_EXAMPLES / sizeof HELP_EXAMPLES[0]); ++i) {
        printf(".PP\n");
        roff(HELP_EXAMPLES[i]);
        printf("\n");
    }
    printf(".SH SEE ALSO\nThe library's header vibrobed.h and its README.md.\n");
}

static const cli_command *find_command(const char *name)
{
    int i;
    for (i = 0; i < N_COMMANDS; ++i)
        if (strcmp(COMMANDS[i].name, name) == 0) return &COMMANDS[i];
    return NULL;
}

static int is_help(const char *s)
{
    return strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0;
}

/* Help, the version, or a command. */
static int dispatch(int argc, char **argv)
{
    const cli_command *c;
    int i;
    if (argc < 2) return fail("usage", "usage: vibrobed COMMAND [options]; vibrobed --help lists the commands");
    if (is_help(argv[1]) || strcmp(argv[1], "help") == 0) {
        if (argc > 2 && strcmp(argv[1], "help") == 0 && strcmp(argv[2], "--man") == 0) man_page();
        else if (argc > 2 && strcmp(argv[1], "help") == 0 && (c = find_command(argv[2])) != NULL) help_command(c);
        else if (argc > 2 && strcmp(argv[1], "help") == 0)
            return failf("unknown_option", "help: unknown command '%s'", shown(argv[2]));
        else help_main();
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("{\"status\":\"ok\",\"version\":\"%s\"}\n", vb_version());
        return 0;
    }
    if ((c = find_command(argv[1])) == NULL) {
        char names[256];
        size_t n = 0;
        for (i = 0; i < N_COMMANDS; ++i) n += (size_t)snprintf(names + n, sizeof names - n, "%s, ", COMMANDS[i].name);
        return failf("unknown_option", "unknown command '%s': the commands are %shelp", shown(argv[1]), names);
    }
    for (i = 2; i < argc; ++i)
        if (is_help(argv[i])) {
            help_command(c);
            return 0;
        }
    return c->run(argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
    int rc;
    clearerr(stdout); /* main may run more than once in a process (the fuzz target) */
    j_reset();
    rc = dispatch(argc, argv);
    /* an output that could not be written (a full disk, /dev/full, a closed pipe) is an error too */
    if (fflush(stdout) != 0 || ferror(stdout)) {
        int e = errno;
        clearerr(stdout);
        if (rc == 0) rc = failf("io_error", "error writing the output: %s", strerror(e ? e : EIO));
    }
    return rc;
}
