/* libFuzzer target over the CLI's argument parser. The units of cli/ are compiled separately
   with -Dmain=vibrobed_cli_main and linked in (see mk/fuzz.mk); this file builds an argv from the input:
   a subcommand (solve, profile, ie, scaling, --version, junk) and up to 14 option tokens, each an option
   name (known, misspelt or junk) followed by a value from a per-option dictionary (numbers, NaN, inf,
   1e-300, junk, empty, missing) or, for the cheap numeric options, a raw string from the input.

   Invariants (a violation aborts):
     - no crash, no sanitizer report;
     - the exit code is 0, 1 or 2; a non-zero exit prints nothing on stdout and one {"status":...,"error":...}
       line on stderr;
     - help, as the CLI's dispatcher decides it (expected_help): -h or --help as the first argument prints the
       summary whatever follows (more -h, --help, anything); help alone the summary, help --man the manual, help
       COMMAND that command's usage, help with anything else an error; --version the version line whatever
       follows; a known command with -h or --help anywhere after it (even as an option's value) its own usage,
       before its options are parsed; an unknown command an error, -h or not. Help exits 0;
     - exit 0 prints what the command promises (a JSON line with "status":"ok", the profile's "z,eta,T" CSV
       header after its "# " comment lines, the scaling grid's CSV) and no NaN or infinity anywhere; for
       solve, both residuals are within
       max(rtol, 1e-10), rtol as the JSON reports it (the flux residual is exempt for e = e_w = 1, where
       J0* = 0 and J_top/J0* is 0/0).

   Cost: every solve gets --rtol 1e-3 first (later tokens may override it with values from the --rtol
   dictionary), scaling a 2 x 2 grid; --ztop takes dictionary values only (z_top < 2 or 1e300 makes a
   0.1-0.2 s solve, 30 times that instrumented); --repeat only takes values <= 3 or invalid ones; --dz and scaling's
   --N/--V lists come from small dictionaries (lists of at most 3 values; the --dz dictionary includes
   1e-300, whose floor(z_top/dz) does not fit a long). FUZZ_VERBOSE=1 prints each command line. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "vibrobed.h" /* declarations only: the laws' words */

int vibrobed_cli_main(int argc, char **argv);
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_ARGS 40
#define OUT_CAP (1 << 20)

static char g_out[OUT_CAP + 1], g_errout[OUT_CAP + 1];
static char g_cmdline[4096];
static int g_stderr_fd = -1; /* the real stderr, saved before the CLI's is redirected */

#define CHECK(cond, ...)                                                                                        \
    do {                                                                                                        \
        if (!(cond)) {                                                                                          \
            int fd_ = g_stderr_fd >= 0 ? g_stderr_fd : 2;                                                      \
            dprintf(fd_, "fuzz_cli invariant failed (%s:%d): %s\n  ", __FILE__, __LINE__, #cond);               \
            dprintf(fd_, __VA_ARGS__);                                                                          \
            dprintf(fd_, "\n  command: vibrobed%s\n  stdout: %.400s\n  stderr: %.400s\n", g_cmdline, g_out,      \
                    g_errout);                                                                                  \
            abort();                                                                                            \
        }                                                                                                       \
    } while (0)

/* stdout goes to an unlinked temporary file, read back after each run. stderr goes to another one only
   while the CLI runs (fd 2 swapped back after it), so libFuzzer's statistics and the sanitizers' reports
   outside the CLI reach the log; FUZZ_KEEP_STDERR=1 leaves stderr alone (to reproduce a finding with its
   report; the error-line check is then skipped). */
static int g_err_fd = -1;

static int temp_fd(void)
{
    char path[] = "/tmp/fuzz_cli_out_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) {
        perror("fuzz_cli: a temporary file");
        abort();
    }
    unlink(path);
    return fd;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    int fd = temp_fd();
    (void)argc;
    (void)argv;
    if (dup2(fd, fileno(stdout)) < 0) abort();
    close(fd);
    g_stderr_fd = dup(2);
    if (!getenv("FUZZ_KEEP_STDERR")) g_err_fd = temp_fd();
    return 0;
}

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static unsigned rd_u8(reader *r)
{
    if (r->n == 0) return 0;
    --r->n;
    return *r->p++;
}

static const char *const COMMANDS[] = {"solve", "profile", "ie", "scaling", "--version", "", "Solve", "help", "-h"};

typedef enum { V_NUM, V_ZTOP, V_RTOL, V_REPEAT, V_DZ, V_LIST, V_FLUX, V_INPUT, V_EOS, V_PRESET, V_TOP, V_GUESS, V_FLAG, V_SECOND, V_WALL } vkind;
typedef struct opt {
    const char *name;
    vkind kind;
} opt;
static const opt OPTIONS[] = {
    {"--N", V_NUM},       {"--R", V_NUM},       {"--V", V_NUM},         {"--e", V_NUM},       {"--ew", V_NUM},
    {"--eb", V_NUM},      {"--ztop", V_ZTOP},    {"--rtol", V_RTOL},     {"--repeat", V_REPEAT}, {"--dz", V_DZ},
    {"--d", V_NUM},       {"--Rdim", V_NUM},    {"--freq", V_NUM},      {"--amp", V_NUM},     {"--g", V_NUM},
    {"--T", V_NUM},       {"--flux", V_FLUX},   {"--input", V_INPUT},   {"--eos", V_EOS},     {"--preset", V_PRESET},
    {"--top", V_TOP},     {"--guess", V_GUESS}, {"--bulk", V_FLAG},     {"--N", V_LIST},      {"--V", V_LIST},
    {"--n", V_NUM},       {"-N", V_NUM},        {"--", V_FLAG},         {"--N=700", V_FLAG},  {"--unknown", V_NUM},
    {"", V_FLAG},         {"--e", V_FLAG},      {"--rtol", V_FLAG},     {"--second", V_SECOND}, {"--lid", V_FLAG},
    {"--Hdim", V_NUM},    {"--wall-loss", V_WALL}, /* appended: the indices before it decode as they did */
};

static const char *const NUMS[] = {"0",     "-0",   "1",     "-1",    "0.5",   "700",    "14",     "1.142", "0.91",
                                   "0.68",  "1e-300", "1e300", "inf", "-inf", "nan",    "NaN",    "1e-13", "0.1",
                                   "abc",   "",     " 1",    "1 ",    "0x10",  "1e",     "2.5e-1", "1e308", "4.9e-324",
                                   "1.0",   "50",   "200",   "0.01",  "5e-3",  "0.07",   "50",     "3e-3",  "0.999"};
/* z_top below ~2 or huge is a 0.1-0.2 s too_dense / not_fluidized solve (5 s instrumented): kept out */
static const char *const ZTOPS[] = {"5", "20", "50", "200", "auto", "open", "0", "-1", "nan", "inf", "-inf", "abc", "", "1e-300", "2e1"};
static const char *const RTOLS[] = {"1e-3", "1e-2", "1e-4", "0.1", "1e-14", "1e-13", "0", "nan", "-1", "abc", "0.05"};
static const char *const REPEATS[] = {"1", "2", "3", "0", "-1", "1.5", "100001", "1e9", "nan", "abc", ""};
static const char *const DZS[] = {"0.25", "1", "0.05", "0", "-1", "inf", "nan", "1e-300", "1e300", "abc", "5"};
static const char *const LISTS[] = {"350,700", "0.74:1.544:2", "1,2,3", "1:2:65", "a,b", "", ",", "1:2", "700",
                                    "-1,2", "nan,1", "0.74,1.142", "500,700,1000", "1:2:0", "1:2:1.5", "1:inf:2"};
/* every law's word from the header's lists, then near misses */
#define VB_WORD(name, value, word, what) word,
static const char *const FLUXES[] = {VB_FLUX_LAW_LIST(VB_WORD) "Brey", "", "fourier-"};
/* the closed-form inputs only: wh-table is cheap but sine builds a table (seconds) for every new e_b */
static const char *const INPUTS[] = {"wh", "richman", "kumaran", "wh-table", "WH", "", "x"};
static const char *const EOSES[] = {VB_EOS_LIST(VB_WORD) "vdw", ""};
static const char *const PRESETS[] = {"fast", "default", "precise", "paper", "slow", ""};
static const char *const TOPS[] = {VB_TOP_LIST(VB_WORD) "knudsen", ""};
static const char *const WALLS[] = {VB_WALL_LOSS_LIST(VB_WORD) "Paper", "jenkins", ""};
#undef VB_WORD
static const char *const SECONDS[] = {"auto", "always", "never", "Never", "1", ""};
static const char *const GUESSES[] = {"0.09,4.5",  "0.09,4.5,1,0,0,1", "0.3,4",   "0,1",        "nan,nan",
                                      "0.09",      "0.09,4.5,",        "abc",     "0.09,4.5,1,2,3", "1e-300,1e300",
                                      "0.2,1e-300", "0.09,4.5,nan,0,0,1", "0.01,50", ""};

#define PICK(tab, b) (tab[(b) % (sizeof tab / sizeof tab[0])])

/* a raw string of up to 12 bytes from the input (stops at NUL) */
static char *raw_string(reader *r, char *buf)
{
    unsigned len = rd_u8(r) % 13, i;
    for (i = 0; i < len && r->n > 0; ++i) {
        char c = (char)rd_u8(r);
        if (c == '\0') break;
        buf[i] = c;
    }
    buf[i] = '\0';
    return buf;
}

static const char *const CLI_COMMANDS[] = {"solve", "profile", "target", "init", "scaling", "ie"};

static int is_cli_command(const char *s)
{
    size_t i;
    for (i = 0; i < sizeof CLI_COMMANDS / sizeof CLI_COMMANDS[0]; ++i)
        if (strcmp(s, CLI_COMMANDS[i]) == 0) return 1;
    return 0;
}

static int is_help_flag(const char *s) { return strcmp(s, "-h") == 0 || strcmp(s, "--help") == 0; }

/* What the CLI's dispatcher prints for argv before any command runs (cli/main.c, dispatch). */
enum { H_NONE, H_SUMMARY, H_COMMAND, H_MAN, H_VERSION, H_ERROR };
static int expected_help(int argc, char **argv)
{
    int i;
    if (argc < 2) return H_ERROR;
    if (is_help_flag(argv[1])) return H_SUMMARY; /* whatever follows, more -h included */
    if (strcmp(argv[1], "help") == 0) {
        if (argc == 2) return H_SUMMARY;
        if (strcmp(argv[2], "--man") == 0) return H_MAN;
        return is_cli_command(argv[2]) ? H_COMMAND : H_ERROR;
    }
    if (strcmp(argv[1], "--version") == 0) return H_VERSION; /* a later -h is not looked at */
    if (!is_cli_command(argv[1])) return H_ERROR;            /* nor after an unknown command */
    for (i = 2; i < argc; ++i)
        if (is_help_flag(argv[i])) return H_COMMAND;
    return H_NONE;
}

/* the JSON number after "key": in the output, or NAN */
static double json_number(const char *key)
{
    char pat[64];
    const char *s;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    s = strstr(g_out, pat);
    return s ? strtod(s + strlen(pat), NULL) : NAN;
}

/* any token "nan" or "inf" (signed, any case) among the separators of JSON and CSV */
static int has_nonfinite_token(const char *s)
{
    while (*s) {
        const char *t;
        size_t n;
        while (*s && strchr(",:[]{}\n\" ", *s)) ++s;
        t = s;
        while (*s && !strchr(",:[]{}\n\" ", *s)) ++s;
        n = (size_t)(s - t);
        if (n > 0 && (*t == '-' || *t == '+')) { ++t; --n; }
        if ((n == 3 && (strncasecmp(t, "nan", 3) == 0 || strncasecmp(t, "inf", 3) == 0)) ||
            (n == 8 && strncasecmp(t, "infinity", 8) == 0))
            return 1;
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char raw[MAX_ARGS][16];
    char *argv[MAX_ARGS + 1];
    reader rd;
    int argc = 0, n_tok, k, rc, cmd;
    double e_last = 0.91, ew_last = 0.68; /* the CLI's defaults; the last valid --e / --ew win */
    ssize_t got;
    rd.p = data;
    rd.n = size;
    argv[argc++] = (char *)"vibrobed";
    cmd = (int)(rd_u8(&rd) % (sizeof COMMANDS / sizeof COMMANDS[0]));
    if (!(cmd == 4 && (rd.n & 1))) argv[argc++] = (char *)COMMANDS[cmd]; /* sometimes no command at all */
    if (cmd == 0 || cmd == 1 || cmd == 3) { /* cheap solves unless a later token says otherwise */
        argv[argc++] = (char *)"--rtol";
        argv[argc++] = (char *)"1e-3";
    }
    if (cmd == 3) { /* scaling: a 2 x 2 grid; later --N/--V tokens replace it by at most 3 values each */
        argv[argc++] = (char *)"--N";
        argv[argc++] = (char *)"350,700";
        argv[argc++] = (char *)"--V";
        argv[argc++] = (char *)"1.142,1.544";
    }
    n_tok = (int)(rd_u8(&rd) % 15);
    for (k = 0; k < n_tok && argc < MAX_ARGS - 1; ++k) {
        const opt *o = &PICK(OPTIONS, rd_u8(&rd));
        unsigned b = rd_u8(&rd);
        const char *v = NULL;
        argv[argc++] = (char *)o->name;
        if (o->kind == V_FLAG) continue;
        if (b == 255) continue; /* the value is missing */
        switch (o->kind) {
        case V_NUM: v = (b >= 200) ? raw_string(&rd, raw[argc]) : PICK(NUMS, b); break;
        case V_ZTOP: v = PICK(ZTOPS, b); break;
        case V_RTOL: v = PICK(RTOLS, b); break;
        case V_REPEAT: v = PICK(REPEATS, b); break;
        case V_DZ: v = PICK(DZS, b); break;
        case V_LIST: v = PICK(LISTS, b); break;
        case V_FLUX: v = PICK(FLUXES, b); break;
        case V_INPUT: v = PICK(INPUTS, b); break;
        case V_EOS: v = PICK(EOSES, b); break;
        case V_PRESET: v = PICK(PRESETS, b); break;
        case V_TOP: v = PICK(TOPS, b); break;
        case V_GUESS: v = PICK(GUESSES, b); break;
        case V_SECOND: v = PICK(SECONDS, b); break;
        case V_WALL: v = PICK(WALLS, b); break;
        default: break;
        }
        if (o->kind == V_NUM && v) {
            char *end;
            double x = strtod(v, &end);
            if (end != v && *end == '\0') {
                if (strcmp(o->name, "--e") == 0) e_last = x;
                if (strcmp(o->name, "--ew") == 0) ew_last = x;
            }
        }
        argv[argc++] = (char *)v;
    }
    argv[argc] = NULL;
    {
        size_t off = 0;
        int i;
        g_cmdline[0] = '\0';
        for (i = 1; i < argc && off + 4 < sizeof g_cmdline; ++i)
            off += (size_t)snprintf(g_cmdline + off, sizeof g_cmdline - off, " '%s'", argv[i]);
    }

    if (getenv("FUZZ_VERBOSE")) fprintf(stderr, "fuzz_cli: vibrobed%s\n", g_cmdline); /* to reproduce a slow input */
    fflush(stdout);
    fflush(stderr);
    if (ftruncate(fileno(stdout), 0) != 0) abort();
    rewind(stdout);
    if (g_err_fd >= 0 && (ftruncate(g_err_fd, 0) != 0 || lseek(g_err_fd, 0, SEEK_SET) != 0 || dup2(g_err_fd, 2) < 0))
        abort();
    g_out[0] = g_errout[0] = '\0';
    rc = vibrobed_cli_main(argc, argv);
    fflush(stdout);
    fflush(stderr);
    if (g_err_fd >= 0) {
        if (dup2(g_stderr_fd, 2) < 0) abort();
        got = pread(g_err_fd, g_errout, OUT_CAP, 0);
        g_errout[got > 0 ? got : 0] = '\0';
    }
    got = pread(fileno(stdout), g_out, OUT_CAP, 0);
    g_out[got > 0 ? got : 0] = '\0';

    CHECK(rc == 0 || rc == 1 || rc == 2, "exit code %d", rc);
    {
        int h = expected_help(argc, argv);
        char usage[64];
        const char *name = argc > 2 && strcmp(argv[1], "help") == 0 ? argv[2] : argc > 1 ? argv[1] : "";
        snprintf(usage, sizeof usage, "Usage: vibrobed %s ", name);
        CHECK(h == H_NONE || (h == H_ERROR) == (rc != 0), "dispatcher: expected %s, exit %d",
              h == H_ERROR ? "an error" : "help or the version (exit 0)", rc);
        if (h == H_SUMMARY)
            CHECK(strncmp(g_out, "vibrobed ", 9) == 0 && strstr(g_out, "\nUsage: vibrobed COMMAND [options]\n") != NULL &&
                      strstr(g_out, "Usage: vibrobed solve ") == NULL,
                  "the summary (a title, then Usage: vibrobed COMMAND), not a command's usage");
        if (h == H_COMMAND) CHECK(strncmp(g_out, usage, strlen(usage)) == 0, "the usage of %s", name);
        if (h == H_MAN) CHECK(strncmp(g_out, ".\\\" ", 4) == 0, "the manual page (roff)");
        if (h == H_VERSION) {
            static const char version[] = "{\"status\":\"ok\",\"version\":\"";
            CHECK(strncmp(g_out, version, sizeof version - 1) == 0, "the version line");
        }
        if (h == H_SUMMARY || h == H_COMMAND || h == H_MAN) return 0;
    }
    if (rc != 0) { /* nothing on stdout; the error is one JSON line on stderr */
        size_t len = strlen(g_errout);
        while (len > 0 && g_errout[len - 1] == '\n') g_errout[--len] = '\0';
        CHECK(g_out[0] == '\0', "stdout of a failed command is not empty");
        CHECK(g_err_fd < 0 || strncmp(g_errout, "{\"status\":\"", 11) == 0 && strstr(g_errout, "\"error\":") != NULL &&
                  strchr(g_errout, '\n') == NULL,
              "error line on stderr: %.300s", g_errout);
        return 0;
    }
    CHECK(!has_nonfinite_token(g_out), "NaN or infinity in the output of a successful command");
    if (argc >= 2 && strcmp(argv[1], "solve") == 0) {
        double rtol = json_number("rtol"), fr = json_number("flux_residual"), nr = json_number("number_residual");
        double tol = fmax(1.01 * rtol, 1e-10); /* rtol is printed with 3 digits */
        CHECK(strstr(g_out, "\"status\":\"ok\"") != NULL, "solve: status ok");
        CHECK(isfinite(rtol) && isfinite(fr) && isfinite(nr), "solve: rtol %g fr %g nr %g", rtol, fr, nr);
        if (!(e_last == 1.0 && ew_last == 1.0)) CHECK(fabs(fr) <= tol, "solve: flux residual %g > %g", fr, tol);
        CHECK(fabs(nr) <= tol, "solve: number residual %g > %g", nr, tol);
    } else if (argc >= 2 && strcmp(argv[1], "profile") == 0) {
        const char *line = g_out;
        while (line[0] == '#' && strchr(line, '\n')) line = strchr(line, '\n') + 1; /* the "# " comment lines */
        /* with physical inputs the SI columns follow the dimensionless ones */
        CHECK(strncmp(line, "z,eta,T,kn_v,kn_r,mfp\n", 22) == 0 ||
                  strncmp(line, "z,eta,T,kn_v,kn_r,mfp,height_m,T_m2_s2,mfp_m\n", 45) == 0 ||
                  strncmp(g_out, "{\"status\":\"ok\"", 14) == 0,
              "profile: CSV header (or --format json)");
    } else if (argc >= 2 && strcmp(argv[1], "ie") == 0) {
        CHECK(strstr(g_out, "\"status\":\"ok\"") != NULL && isfinite(json_number("ie")), "ie: status ok and finite");
    } else if (argc >= 2 && strcmp(argv[1], "scaling") == 0) {
        CHECK(strncmp(g_out, "N,V,status,", 11) == 0, "scaling output: the grid's CSV");
    }
    return 0;
}
