/* The options (cli/options.h): one table drives the parser, `CMD --help` and the manual page; the parser
   fills a cli_args from argv. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "options.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "output.h"

/* ================================================================================================
   THE OPTION TABLE (cli/options.h says how it is read)
   ================================================================================================ */
/* the laws' words come from the header's lists (a new law's row there is its CLI word too) */
#define CLI_WORD(name, value, word, what) word,
const char *const FLUX_NAMES[] = {VB_FLUX_LAW_LIST(CLI_WORD) NULL};
const char *const INPUT_NAMES[] = {VB_ENERGY_INPUT_LIST(CLI_WORD) NULL};
const char *const EOS_NAMES[] = {VB_EOS_LIST(CLI_WORD) NULL};
const char *const WALL_NAMES[] = {VB_WALL_LOSS_LIST(CLI_WORD) NULL};
const char *const TOP_NAMES[] = {VB_TOP_LIST(CLI_WORD) NULL};
const char *const PRESET_NAMES[] = {"default", "fast", "precise", "paper", NULL};
const char *const SECOND_NAMES[] = {"auto", "always", "never", NULL}; /* vb_second_check 0, 1, -1 */
const char *const BRANCH_NAMES[] = {VB_BRANCH_LIST(CLI_WORD) NULL};
const char *const INTEGRATOR_NAMES[] = {VB_INTEGRATOR_LIST(CLI_WORD) NULL};
#undef CLI_WORD
const char *const FORMAT_NAMES[] = {"csv", "json", NULL};

#define O_NUM(n, c, s, f, m, d, h) {n, c, K_NUM, s, f, 0, 0, m, d, h, NULL}
#define O_INT(n, c, s, lo, hi, m, d, h) {n, c, K_NUM, s, F_INT, lo, hi, m, d, h, NULL}
#define O_FLAG(n, c, s, h) {n, c, K_FLAG, s, 0, 0, 0, NULL, NULL, h, NULL}
#define O_CHOICE(n, c, s, names, m, d, h) {n, c, K_CHOICE, s, 0, 0, 0, m, d, h, names}
#define O_TEXT(n, c, s, m, d, h) {n, c, K_TEXT, s, 0, 0, 0, m, d, h, NULL}

#define MODEL "solve profile target init scaling fit" /* the commands that solve a bed */

const cli_option OPTIONS[] = {
    O_NUM("--N", "solve profile target init fit", S_N, 0, "N", "700", "number of grains in the cell"),
    O_TEXT("--N", "scaling", S_NLIST, "LIST", "350,500,700,1000",
           "the grid's numbers of grains: a list a,b,c or a range start:stop:count (at most 64 values)"),
    O_NUM("--R", MODEL, S_R, 0, "R*", "14", "cell radius in grain diameters, R* = R/d, in (0.5, 1e9]"),
    O_NUM("--V", "solve profile init fit", S_V, 0, "V*", "1.142",
          "base velocity V* = V/sqrt(g d), V the base's rms velocity (a sinusoid A0 sin(2 pi f t) has "
          "V = A0 omega/sqrt 2), in (0, 1e4]"),
    O_NUM("--V", "target", S_V, F_POS, "V*", "1", "where the search for V* starts (e.g. the previous answer)"),
    O_NUM("--V", "ie", S_V, 0, "V*", NULL, "base velocity V* = V/sqrt(g d), >= 0 (required)"),
    O_TEXT("--freq", "scaling", S_FREQLIST, "F|LIST", NULL,
           "with --d and --amp: the base frequency [Hz], or a list of them (a,b,c or start:stop:count): the grid's V* "
           "from the sinusoid's A0 omega/sqrt 2 (not with --V)"),
    O_TEXT("--amp", "scaling", S_AMPLIST, "A0|LIST", NULL,
           "with --d and --freq: the base amplitude [m], or a list of them; one of --freq and --amp may be a list"),
    O_TEXT("--V", "scaling", S_VLIST, "LIST", "0.74:1.544:6",
           "the grid's base velocities V*: a list a,b,c or a range start:stop:count (at most 64 values)"),
    O_NUM("--T", "ie", S_T, 0, "T*", NULL, "base temperature T* = T/(g d), > 0 (required)"),
    O_NUM("--zm", "target", S_ZM, F_POS, "Z", NULL, "the target centre-of-mass height z_m* (one of --zm, --Tm)"),
    O_NUM("--Tm", "target", S_TM, F_POS, "T", NULL, "the target mean temperature T_m* (one of --zm, --Tm)"),
    O_NUM("--zm-m", "target", S_ZM_M, F_POS, "H", NULL,
          "the target height in metres, from the same origin as solve's zm_m (z_m* d: a resting grain's centre; needs --d)"),
    O_NUM("--zm", "fit", S_ZM, F_POS, "Z", NULL, "a measured centre-of-mass height z_m* (with --zm-err; or --zm-m in metres)"),
    O_NUM("--zm-err", "fit", S_ZM_ERR, F_POS, "E", NULL, "its standard error, in grain diameters"),
    O_NUM("--zm-m", "fit", S_ZM_M, F_POS, "H", NULL,
          "a measured centre-of-mass height in metres, from the same origin as solve's zm_m (z_m* d; needs --d)"),
    O_NUM("--zm-m-err", "fit", S_ZM_M_ERR, F_POS, "E", NULL, "its standard error [m]"),
    O_NUM("--Tm", "fit", S_TM, F_POS, "T", NULL, "a measured mean temperature T_m* (with --Tm-err)"),
    O_NUM("--Tm-err", "fit", S_TM_ERR, F_POS, "E", NULL, "its standard error"),
    O_TEXT("--profile-data", "fit", S_PROFILE_DATA, "FILE", NULL,
           "a measured profile instead of --zm, --Tm: a CSV in profile's format (- for stdin; '#' lines skipped), "
           "its header naming z (or height_m), eta and/or T (or T_m2_s2), and optionally eta_err, T_err (or "
           "T_m2_s2_err); every value with an error is a measurement"),
    O_NUM("--eta-err", "fit", S_ETA_ERR, F_POS, "E", NULL,
          "the standard error of every eta in --profile-data without an eta_err column"),
    O_NUM("--T-err", "fit", S_T_ERR, F_POS, "E", NULL,
          "the standard error of every T* in --profile-data without a T_err column (in T* = T/(g d))"),
    O_TEXT("--fit", "fit", S_FITP, "LIST", NULL,
           "the inputs to fit, a comma list of V, N, R, e, ew, eb (required; at most as many as measurements, "
           "and at most three from a profile); their given values (or defaults) are the start"),
    O_NUM("--e", MODEL, S_E, 0, "E", "0.91", "grain-grain restitution coefficient, in (0, 1]"),
    O_NUM("--ew", MODEL, S_EW, 0, "E", "0.68", "grain-wall restitution coefficient, in (0, 1]"),
    O_NUM("--eb", MODEL " ie", S_EB, 0, "E", "0.91", "grain-base restitution coefficient, in (0, 1]"),
    O_NUM("--elid", MODEL, S_ELID, 0, "E", "--ew",
          "grain-lid restitution coefficient of a lid (--lid or --Hdim), in (0, 1]: the lid takes the energy its "
          "impacts lose (lid_loss); 1 is an elastic lid, J = 0 there"),
    O_CHOICE("--flux", MODEL, S_FLUX, FLUX_NAMES, "LAW", "brey",
             "heat-flux law: Brey's (the paper's), Jenkins', Fourier with the Enskog collision rate, "
             "Fourier with the dilute rate, or Garzo-Dufty's dense (Enskog) transport, Brey's when dilute"),
    O_CHOICE("--input", MODEL " ie", S_INPUT, INPUT_NAMES, "LAW", "wh",
             "energy input at the base: Warr-Huntley's triangular base (exact), Richman's, Kumaran's, "
             "Warr-Huntley tabulated, or the exact sinusoidal base, tabulated (seconds to build, with a line on stderr "
             "while it builds when stderr is a terminal, then cached: "
             "see Environment)"),
    O_CHOICE("--eos", MODEL, S_EOS, EOS_NAMES, "EOS", "cs", "equation of state: Carnahan-Starling or ideal gas"),
    O_CHOICE("--wall-loss", MODEL, S_WALL, WALL_NAMES, "LAW", "paper",
             "the side wall's loss: the paper's (2.22) as printed, the kinetic count of impacts on a flat wall "
             "(4 times (2.22)), Jenkins and Louge's flat frictionless wall (1997), or Johnson and Jackson's (1987, "
             "maximum packing 0.64, no slip)"),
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
    O_TEXT("--sensitivity", "solve", S_SENS, "LIST", NULL,
           "derivatives of z_m*, T_m* (and eta0, T0*) by these inputs: all, or a comma list of V, N, R, e, ew, eb "
           "(JSON key sensitivity, each with its error; with --d also physical_sensitivity in SI: per m of --amp, "
           "per Hz of --freq, per m of --Rdim). By the implicit-function theorem on the solution, from central "
           "differences of full-tolerance shots: 4 shots plus 2 per input (none for N)"),
    O_NUM("--d", "solve profile fit", S_D, F_POS, "D", NULL,
          "grain diameter [m]: physical inputs, with --Rdim, --freq and --amp, instead of --R and --V"),
    O_NUM("--d", "target scaling", S_D, F_POS, "D", NULL,
          "grain diameter [m], for --Rdim, --Hdim, --zm-m and (target) --freq, (scaling) --freq and --amp"),
    O_NUM("--d", "init", S_D, F_POS, "D", NULL, "grain diameter [m] (required)"),
    O_NUM("--Rdim", MODEL, S_RDIM, F_POS, "R", NULL, "cell radius [m] (R* = R/d)"),
    O_NUM("--freq", "solve profile init fit", S_FREQ, F_POS, "F", NULL, "base frequency [Hz]"),
    O_NUM("--freq", "target", S_FREQ, F_POS, "F", NULL,
          "base frequency [Hz]: report the amplitude A0 of the answer (amp, with --d)"),
    O_NUM("--amp", "solve profile init fit", S_AMP, F_POS, "A0", NULL, "base amplitude [m]: the base moves as A0 sin(2 pi f t)"),
    O_NUM("--amp", "target", S_AMP, F_POS, NULL, NULL, NULL), /* refused with a message: target finds it */
    O_NUM("--g", "solve profile target init fit", S_G, F_POS, "G", "9.81", "gravity [m/s^2] (physical inputs)"),
    O_NUM("--Hdim", MODEL, S_HDIM, F_POS, "H", NULL,
          "height of a lid above the base [m], > d: the same as --ztop H/d-1 --lid (not with --ztop)"),
    O_NUM("--dz", "profile", S_DZ, F_POS, "DZ", "0.25", "height step of the rows, in grain diameters (with --d, at least 0.01)"),
    O_NUM("--dz-m", "profile", S_DZ_M, F_POS, "DZ", NULL, "height step of the rows in metres (needs --d)"),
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
           "also write a LAMMPS input that simulates the data file (its comments document every choice, the run's "
           "cost and dump size); it reads the data file by name, so --out must be a file; - is stdout, which then "
           "carries the input alone (no JSON line). The data file's z is from the mean base plane with the cell "
           "at its lowest point (-A0), as the input starts it, and its floor at -(A0 + d). Runs as written on one "
           "core (lmp -in FILE) or many (mpirun -np K lmp -in FILE)"),
    O_NUM("--settle", "init", S_SETTLE, F_POS, "S", "2",
          "with --lammps-in: seconds of simulated time to settle (discarded) before sampling"),
    O_NUM("--sample", "init", S_SAMPLE, F_POS, "S", "20", "with --lammps-in: seconds of simulated time sampled"),
    O_NUM("--dump-every", "init", S_DUMP_EVERY, F_POS, "S", "0.381966/f",
          "with --lammps-in: the sampling dump's interval in seconds of simulated time (the default, a golden "
          "fraction of the base period, spreads the frames over its phases)"),
    O_NUM("--overlap", "init", S_OVERLAP, F_POS, "F", "0.01",
          "with --lammps-in: the largest grain overlap allowed at the design speeds (4 thermal speeds, plus the "
          "base's peak speed at the base and the lid), as a fraction of d, below 0.2: sets the spring, and so the "
          "time step (a stiffer spring: a smaller overlap, more steps)"),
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
const int N_OPTIONS = (int)(sizeof OPTIONS / sizeof OPTIONS[0]);

/* Is word one of the space-separated words of list? */
int has_word(const char *list, const char *word)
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

/* ================================================================================================
   SUGGESTIONS for a mistyped command or option: cli/suggest.c (the Python module shares it)
   ================================================================================================ */
static const char *undashed(const char *s)
{
    while (*s == '-') ++s;
    return s;
}

/* The names of cmd's listed options, once each (cands holds N_OPTIONS): their count. */
static int option_names(const char *cmd, const char **cands)
{
    int i, j, n = 0;
    for (i = 0; i < N_OPTIONS; ++i) {
        if (!OPTIONS[i].help || !has_word(OPTIONS[i].cmds, cmd)) continue;
        for (j = 0; j < n && strcmp(cands[j], OPTIONS[i].name) != 0; ++j) {
        }
        if (j == n) cands[n++] = OPTIONS[i].name;
    }
    return n;
}

/* Why an option of other commands means nothing to these (NULL: nothing to add). */
static const char *elsewhere_why(const char *cmd, const char *name)
{
    if (strcmp(name, "--rho") == 0)
        return "the grains' density matters only for the LAMMPS files; the model does not depend on it";
    if (strcmp(cmd, "ie") == 0) return "ie gives the base's energy input at one (T*, V*) and solves no bed";
    return NULL;
}

/* Does a listed option of this name belong to command c? */
static int listed_for(const char *name, const char *c)
{
    int i;
    for (i = 0; i < N_OPTIONS; ++i)
        if (OPTIONS[i].help && strcmp(OPTIONS[i].name, name) == 0 && has_word(OPTIONS[i].cmds, c)) return 1;
    return 0;
}

/* An option cmd does not take: the commands that take it, or the name meant. The exit code. */
static int unknown_option(const char *cmd, const char *arg, size_t len)
{
    const char *cands[sizeof OPTIONS / sizeof OPTIONS[0] + 1], *near, *why, *first = NULL;
    char name[64], list[160];
    size_t n = 0;
    int i;
    msgf(name, sizeof name, "%.*s", (int)(len < 60 ? len : 60), arg);
    list[0] = '\0';
    for (i = 0; i < N_COMMANDS; ++i) /* the commands that list it, in the order help lists them */
        if (strcmp(COMMANDS[i].name, cmd) != 0 && listed_for(name, COMMANDS[i].name) && n < sizeof list) {
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", COMMANDS[i].name);
            if (!first) first = COMMANDS[i].name;
        }
    if (first) {
        why = elsewhere_why(cmd, name);
        return failf("unknown_option", "%s is an option of %s, not of %s%s%s (see vibrobed %s --help)", name, list, cmd,
                     why ? ": " : "", why ? why : "", first);
    }
    i = option_names(cmd, cands);
    cands[i++] = "--help"; /* every command takes it */
    near = closest_word(name, cands, i);
    if (near) return failf("unknown_option", "unknown option '%s' for %s: did you mean %s? (see vibrobed %s --help)", name, cmd, near, cmd);
    return failf("unknown_option", "unknown option '%s' for %s (see vibrobed %s --help)", shown(arg), cmd, cmd);
}

/* An argument that is not an option: a name of one without its dashes, or a stray word. The exit code. */
static int stray_argument(const char *cmd, const char *arg)
{
    const char *cands[sizeof OPTIONS / sizeof OPTIONS[0]];
    int k = option_names(cmd, cands), i;
    for (i = 0; i < k; ++i)
        if (strcmp(undashed(arg), undashed(cands[i])) == 0)
            return failf("unknown_option", "unexpected argument '%s' for %s: options start with --, did you mean %s? (see "
                         "vibrobed %s --help)", shown(arg), cmd, cands[i], cmd);
    return failf("unknown_option", "unexpected argument '%s' for %s (options start with --; see vibrobed %s --help)",
                 shown(arg), cmd, cmd);
}

/* "a, b, c" from a NULL-terminated list */
void join_names(const char *const *names, char *out, size_t size)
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
int parse_args(int argc, char **argv, cli_args *a)
{
    int i;
    memset(a, 0, sizeof *a);
    a->cmd = argv[0];
    for (i = 1; i < argc; ++i) {
        const char *arg = argv[i], *eq = strchr(arg, '='), *val;
        size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
        const cli_option *o = strncmp(arg, "--", 2) == 0 ? find_option(a->cmd, arg, len) : NULL;
        int st = 0;
        if (!o) return strncmp(arg, "--", 2) != 0 ? stray_argument(a->cmd, arg) : unknown_option(a->cmd, arg, len);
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
int parse_guess(const char *text, vb_params *p)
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
int parse_list(const char *text, double *out)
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

