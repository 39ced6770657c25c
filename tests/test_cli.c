/* The CLI contract: JSON keys, exit codes, error lines on stderr, help, units, data formats and agreement with
   the library. VB_CLI names the binary (the Makefile passes ./build/vibrobed). Every output the tests see is
   checked to hold no inf or NaN, and every JSON line is parsed by a strict checker (json_valid below). The
   file-system behaviour of init --out and the tty progress line are tested in tests/cli-test.sh. */
#define _POSIX_C_SOURCE 200809L
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/wait.h>
#include <unistd.h>

static char out[1 << 20]; /* the last run's stdout */
static char err[1 << 16]; /* and its stderr */
static char err_path[] = "/tmp/vb_test_cli_err_XXXXXX";

/* ---- a strict JSON checker (RFC 8259: no inf/NaN, no trailing commas, valid UTF-8) ------------------ */
static int utf8_seq(const unsigned char *s)
{
    int n, k;
    if (s[0] < 0x80) return 1;
    n = s[0] >= 0xC2 && s[0] <= 0xDF ? 2 : s[0] >= 0xE0 && s[0] <= 0xEF ? 3 : s[0] >= 0xF0 && s[0] <= 0xF4 ? 4 : 0;
    for (k = 1; k < n; ++k)
        if ((s[k] & 0xC0) != 0x80) return 0;
    if ((n == 3 && s[0] == 0xE0 && s[1] < 0xA0) || (n == 3 && s[0] == 0xED && s[1] >= 0xA0) ||
        (n == 4 && s[0] == 0xF0 && s[1] < 0x90) || (n == 4 && s[0] == 0xF4 && s[1] >= 0x90))
        return 0;
    return n;
}

static int utf8_valid(const char *s)
{
    while (*s) {
        int n = utf8_seq((const unsigned char *)s);
        if (!n) return 0;
        s += n;
    }
    return 1;
}

static const char *jv_value(const char *s, int depth);
static const char *jv_ws(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') ++s;
    return s;
}

static const char *jv_string(const char *s)
{
    int k;
    if (*s++ != '"') return NULL;
    while (*s != '"') {
        unsigned char c = (unsigned char)*s;
        if (c < 0x20) return NULL; /* raw control characters are not allowed */
        if (c == '\\') {
            ++s;
            if (*s && strchr("\"\\/bfnrt", *s)) {
                ++s;
            } else if (*s == 'u') {
                for (k = 1; k <= 4; ++k)
                    if (!isxdigit((unsigned char)s[k])) return NULL;
                s += 5;
            } else {
                return NULL;
            }
        } else {
            int n = utf8_seq((const unsigned char *)s);
            if (!n) return NULL;
            s += n;
        }
    }
    return s + 1;
}

static const char *jv_number(const char *s)
{
    if (*s == '-') ++s;
    if (*s == '0') ++s;
    else if (*s >= '1' && *s <= '9') while (isdigit((unsigned char)*s)) ++s;
    else return NULL;
    if (*s == '.') {
        if (!isdigit((unsigned char)*++s)) return NULL;
        while (isdigit((unsigned char)*s)) ++s;
    }
    if (*s == 'e' || *s == 'E') {
        ++s;
        if (*s == '+' || *s == '-') ++s;
        if (!isdigit((unsigned char)*s)) return NULL;
        while (isdigit((unsigned char)*s)) ++s;
    }
    return s;
}

static const char *jv_list(const char *s, int depth, char close, int object)
{
    s = jv_ws(s + 1);
    if (*s == close) return s + 1;
    for (;;) {
        if (object) {
            if (!(s = jv_string(s))) return NULL;
            s = jv_ws(s);
            if (*s++ != ':') return NULL;
        }
        if (!(s = jv_value(jv_ws(s), depth + 1))) return NULL;
        s = jv_ws(s);
        if (*s == close) return s + 1;
        if (*s++ != ',') return NULL;
        s = jv_ws(s);
    }
}

static const char *jv_value(const char *s, int depth)
{
    if (depth > 64) return NULL;
    if (*s == '{') return jv_list(s, depth, '}', 1);
    if (*s == '[') return jv_list(s, depth, ']', 0);
    if (*s == '"') return jv_string(s);
    if (strncmp(s, "true", 4) == 0) return s + 4;
    if (strncmp(s, "false", 5) == 0) return s + 5;
    if (strncmp(s, "null", 4) == 0) return s + 4;
    return jv_number(s);
}

/* one JSON value, then only white space */
static int json_valid(const char *s)
{
    s = jv_value(jv_ws(s), 0);
    return s && *jv_ws(s) == '\0';
}

/* any token "nan" or "inf" (signed, any case) between the separators of JSON and CSV */
static int has_nonfinite(const char *s)
{
    while (*s) {
        const char *t;
        size_t n;
        while (*s && strchr(",:[]{}\n\" ", *s)) ++s;
        t = s;
        while (*s && !strchr(",:[]{}\n\" ", *s)) ++s;
        n = (size_t)(s - t);
        if (n > 0 && (*t == '-' || *t == '+')) ++t, --n;
        if ((n == 3 && (strncasecmp(t, "nan", 3) == 0 || strncasecmp(t, "inf", 3) == 0)) ||
            (n == 8 && strncasecmp(t, "infinity", 8) == 0))
            return 1;
    }
    return 0;
}

/* ---- running the CLI ----------------------------------------------------------------------------- */
static void read_file(const char *path, char *buf, size_t size)
{
    FILE *f = fopen(path, "rb");
    size_t n = 0;
    if (f) {
        n = fread(buf, 1, size - 1, f);
        fclose(f);
    }
    buf[n] = '\0';
}

/* Run the CLI with args and a shell redirection of its stdout (or ""); stdout goes to out, stderr to err.
   Returns the exit status. Every output is checked for inf and NaN. */
static int run_redirect(const char *args, const char *redirect)
{
    static char cmd[1 << 15];
    const char *cli = getenv("VB_CLI");
    FILE *f;
    size_t n;
    int rc;
    snprintf(cmd, sizeof cmd, "%s %s %s 2>%s", cli ? cli : "./build/vibrobed", args, redirect, err_path);
    f = popen(cmd, "r");
    assert_non_null(f);
    n = fread(out, 1, sizeof out - 1, f);
    out[n] = '\0';
    rc = pclose(f);
    read_file(err_path, err, sizeof err);
    if (has_nonfinite(out) || has_nonfinite(err)) fail_msg("inf or NaN in the output of '%s':\n%s\n%s", args, out, err);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static int run(const char *args)
{
    return run_redirect(args, "");
}

/* the number after the first "key": in s */
static double number_in(const char *s, const char *key)
{
    char pat[64];
    const char *p;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    p = strstr(s, pat);
    if (!p) fail_msg("key %s missing in %s", key, s);
    return strtod(p + strlen(pat), NULL);
}

static double json_number(const char *key)
{
    return number_in(out, key);
}

/* A successful JSON command: exit 0, one valid JSON line on stdout, nothing on stderr. */
static void expect_json(const char *args)
{
    int rc = run(args);
    if (rc != 0) fail_msg("'%s' exited %d: %s", args, rc, err);
    if (!json_valid(out) || strchr(out, '\n') != out + strlen(out) - 1) fail_msg("'%s': not one JSON line: %s", args, out);
    if (strncmp(out, "{\"status\":\"ok\"", 14) != 0) fail_msg("'%s': %s", args, out);
    if (err[0]) fail_msg("'%s' wrote to stderr: %s", args, err);
}

/* An error: exit code `code`, nothing on stdout, one valid JSON line on stderr with this status. */
static void expect_error_code(const char *args, const char *status, int code)
{
    char pat[96];
    int rc = run(args);
    snprintf(pat, sizeof pat, "{\"status\":\"%s\",\"error\":\"", status);
    if (rc != code) fail_msg("'%s' exited %d, expected %d (%s)", args, rc, code, err);
    if (out[0]) fail_msg("'%s' printed on stdout: %s", args, out);
    if (strncmp(err, pat, strlen(pat)) != 0) fail_msg("'%s' printed %s on stderr, expected status %s", args, err, status);
    if (!json_valid(err) || strchr(err, '\n') != err + strlen(err) - 1) fail_msg("'%s': stderr is not one JSON line: %s", args, err);
}

/* the exit code follows the status: invalid input 2, I/O 3, a bed without a solution 1 */
static void expect_error(const char *args, const char *status)
{
    int code = 1;
    if (!strcmp(status, "invalid_argument") || !strcmp(status, "unknown_option") || !strcmp(status, "usage")) code = 2;
    if (!strcmp(status, "io_error")) code = 3;
    expect_error_code(args, status, code);
}

/* ---- the results ---------------------------------------------------------------------------------- */
static void test_solve_json(void **state)
{
    static const char *keys[] = {"eta0", "T0", "dT0", "zm", "Tm", "N", "n_rhs", "n_rhs_last", "n_shots", "time_us"};
    vb_params p = vb_params_default();
    vb_result r;
    int i;
    (void)state;
    static vb_profile_node nodes[VB_MAX_STEPS];
    vb_profile prof;
    expect_json("solve");
    for (i = 0; i < 10; ++i) VB_ASSERT_FINITE(json_number(keys[i]));
    /* the CLI's solve keeps the profile (its final shot computes the full dense output at every step, which a
       bulk solve saves where no event needs it): the same call, the same counters */
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "CLI prints the library's z_m* with 15 digits");
    VB_ASSERT_CLOSE(json_number("Tm"), r.Tm, 1e-14, 0, "CLI prints the library's T_m* with 15 digits");
    VB_ASSERT_CLOSE(json_number("n_rhs"), (double)r.work.n_rhs, 0, 0, "same counters");
    VB_ASSERT_CLOSE(json_number("V"), p.V, 0, 0, "the inputs are echoed");
    VB_ASSERT_CLOSE(json_number("R"), p.R, 0, 0, "the inputs are echoed");
    assert_null(strstr(out, "\"physical\"")); /* only with physical inputs */
}

static void test_solve_options(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    double zm;
    (void)state;
    expect_json("solve --N 500 --R 12 --V 1.3 --e 0.95 --ew 0.8 --eb 0.9 --flux jenkins --input richman "
                "--eos ideal --ztop 60 --rtol 1e-9 --repeat 3");
    p.N = 500; p.R = 12; p.V = 1.3; p.e = 0.95; p.e_w = 0.8; p.e_b = 0.9;
    p.flux = VB_FLUX_JENKINS; p.input = VB_INPUT_RICHMAN; p.eos = VB_EOS_IDEAL; p.z_top = 60; p.rtol = 1e-9;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "every option reaches the library");
    VB_ASSERT_CLOSE(json_number("Tm"), r.Tm, 1e-14, 0, "every option reaches the library");
    zm = json_number("zm");
    /* --opt=value is the same as --opt value, in any mix */
    expect_json("solve --N=500 --R=12 --V 1.3 --e=0.95 --ew=0.8 --eb 0.9 --flux=jenkins --input=richman "
                "--eos=ideal --ztop=60 --rtol=1e-9 --repeat=3");
    VB_ASSERT_CLOSE(json_number("zm"), zm, 0, 0, "--opt=value");
    expect_error("solve --bulk=1", "invalid_argument");
    expect_error("solve --N=", "invalid_argument");
    expect_error("solve --flux=", "invalid_argument");
    expect_error("solve --N=700=1", "invalid_argument");
}

/* --d --Rdim --freq --amp: the experiment at A0 = 1.54 mm, 50 Hz is V* = 1.5447, R* = 14. */
static void test_physical_inputs(void **state)
{
    vb_params p = vb_params_default();
    vb_physical ph = vb_physical_default();
    vb_result r;
    (void)state;
    expect_json("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00154");
    ph.amp = 0.00154;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "physical front end");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00005", "not_fluidized");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50", "invalid_argument");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00154 --V 1", "invalid_argument");
    expect_error("solve --Rdim 0.07", "invalid_argument");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00154 --g -9.81", "invalid_argument");
}

/* The "physical" object against the library, to 1e-12 (the JSON has 15 digits): z_m* = 0 is the centre of a
   grain resting on the base, so zm_m = z_m* d above it and zm_base_m = (z_m* + 1/2) d above the base plane. */
static void check_physical(const vb_physical *ph, const vb_params *p, const vb_result *r)
{
    const char *o = strstr(out, "\"physical\":{");
    double omega = 2.0 * 3.14159265358979323846 * ph->freq, g = ph->g;
    if (!o) fail_msg("no physical object in %s", out);
    VB_ASSERT_CLOSE(number_in(o, "d_m"), ph->d, 1e-12, 0, "d echoed");
    VB_ASSERT_CLOSE(number_in(o, "R_m"), ph->R, 1e-12, 0, "R echoed");
    VB_ASSERT_CLOSE(number_in(o, "g_m_s2"), g, 1e-12, 0, "g echoed");
    VB_ASSERT_CLOSE(number_in(o, "zm_m"), r->zm * ph->d, 1e-12, 0, "z_m = z_m* d");
    VB_ASSERT_CLOSE(number_in(o, "zm_base_m"), (r->zm + 0.5) * ph->d, 1e-12, 0, "above the base plane");
    VB_ASSERT_CLOSE(number_in(o, "err_zm_m"), r->err_zm * ph->d, 1e-3, 0, "4 digits");
    VB_ASSERT_CLOSE(number_in(o, "Tm_m2_s2"), r->Tm * g * ph->d, 1e-12, 0, "T_m = T_m* g d");
    VB_ASSERT_CLOSE(number_in(o, "T0_m2_s2"), r->T0 * g * ph->d, 1e-12, 0, "T0 = T0* g d");
    VB_ASSERT_CLOSE(number_in(o, "V_m_s"), p->V * sqrt(g * ph->d), 1e-12, 0, "the rms velocity is V* sqrt(g d)");
    VB_ASSERT_CLOSE(number_in(o, "v_peak_m_s"), ph->amp * omega, 1e-12, 0, "A0 omega");
    VB_ASSERT_CLOSE(number_in(o, "Gamma"), ph->amp * omega * omega / g, 1e-12, 0, "A0 omega^2 / g");
    VB_ASSERT_CLOSE(number_in(o, "amp_m"), ph->amp, 1e-12, 0, "A0");
    VB_ASSERT_CLOSE(json_number("V"), p->V, 1e-12, 0, "V* derived");
    VB_ASSERT_CLOSE(json_number("R"), p->R, 1e-12, 0, "R* derived");
}

static void test_physical_object(void **state)
{
    vb_params p = vb_params_default();
    vb_physical ph = vb_physical_default();
    vb_result r;
    char args[256];
    (void)state;
    /* the experiment with another gravity and a lid 0.2 m above the base */
    ph.g = 9.5;
    ph.H = 0.2;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    snprintf(args, sizeof args, "solve --bulk --d %.17g --Rdim %.17g --freq %.17g --amp %.17g --g %.17g --Hdim %.17g", ph.d,
             ph.R, ph.freq, ph.amp, ph.g, ph.H);
    expect_json(args);
    check_physical(&ph, &p, &r);
    VB_ASSERT_CLOSE(json_number("ztop"), p.z_top, 1e-12, 0, "a lid's z_top = H/d - 1 is echoed");
    VB_ASSERT_CLOSE(number_in(strstr(out, "\"physical\""), "H_m"), ph.H, 1e-12, 0, "H echoed");
    assert_non_null(strstr(out, "\"lid\":true"));
    /* target: the amplitude of the answer, with the library's conversion */
    expect_json("target --zm 4.75 --freq 50 --d 0.005 --Rdim 0.07 --rtol 1e-6");
    VB_ASSERT_CLOSE(json_number("amp"), vb_amplitude_from_V(json_number("V"), 50, 0.005, 0), 1e-12, 0, "amp");
    VB_ASSERT_CLOSE(number_in(strstr(out, "\"physical\""), "zm_m"), json_number("zm") * 0.005, 1e-12, 0, "target's zm_m");
    VB_ASSERT_CLOSE(number_in(strstr(out, "\"physical\""), "amp_m"), json_number("amp"), 1e-12, 0, "target's amp_m");
}

static void test_profile_csv(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    double z, eta, T;
    int n = 0;
    char *line, *h;
    (void)state;
    assert_int_equal(run("profile --dz 0.5 --ztop 50"), 0);
    assert_true(err[0] == '\0');
    /* the commented header: the bed, the units, the bulk results; then the CSV as before */
    for (line = out; strncmp(line, "# ", 2) == 0; line = strchr(line, '\n') + 1) ++n;
    assert_true(n >= 5);
    assert_non_null(strstr(out, "# units: z* = z/d"));
    assert_non_null(strstr(out, "# bed: N 700, R* 14, V* 1.142"));
    p.z_top = 50;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    h = strstr(out, "z_m* ");
    assert_non_null(h);
    VB_ASSERT_CLOSE(strtod(h + 5, NULL), r.zm, 1e-14, 0, "the header's z_m*");
    assert_non_null(strstr(out, "# regime: kn_v "));
    assert_true(strncmp(line, "z,eta,T,kn_v,kn_r,mfp\n", 22) == 0);
    n = 0;
    for (line = strchr(line, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
        double kv, kr, mfp;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf", &z, &eta, &T, &kv, &kr, &mfp), 6);
        VB_ASSERT_CLOSE(z, 0.5 * n, 1e-12, 0, "rows every dz");
        assert_true(eta > 0.0 && eta < 0.25 && T > 0.0);
        /* the local Knudsen numbers and mean free path by hand from the row's own eta, T* (printed to 10
           digits, the derived columns to 6: 1e-5) */
        VB_ASSERT_CLOSE(kv, sqrt(3.14159265358979) / (24.0 * eta * T), 1e-5, 0, "kn_v = sqrt(pi)/(24 eta T*)");
        VB_ASSERT_CLOSE(kr, sqrt(3.14159265358979) / (24.0 * eta * 14.0), 1e-5, 0, "kn_r = sqrt(pi)/(24 eta R*)");
        VB_ASSERT_CLOSE(mfp, 1.0 / (6.0 * sqrt(2.0) * eta * (2.0 - eta) / (2.0 * pow(1.0 - eta, 3))), 1e-5, 0,
                        "mfp = 1/(6 sqrt(2) eta g0)");
        ++n;
    }
    assert_int_equal(n, 101); /* 0, 0.5, ..., 50 */
    assert_int_equal(run("profile --dz 0.5 --ztop 50 --no-header"), 0);
    assert_true(strncmp(out, "z,eta,T,kn_v,kn_r,mfp\n0,", 24) == 0);
}

/* --format json: one object with solve's keys and the arrays, the same numbers as the CSV */
static void test_profile_json(void **state)
{
    static char csv[1 << 16];
    const char *zs, *etas, *line;
    long rows;
    int i;
    (void)state;
    assert_int_equal(run("profile --dz 2 --no-header"), 0);
    strcpy(csv, out);
    expect_json("profile --dz 2 --format json");
    rows = (long)json_number("n_rows");
    assert_true(rows > 10);
    VB_ASSERT_CLOSE(json_number("dz"), 2, 0, 0, "dz");
    VB_ASSERT_FINITE(json_number("zm"));
    zs = strstr(out, "\"z\":[");
    etas = strstr(out, "\"eta\":[");
    assert_non_null(zs);
    assert_non_null(etas);
    assert_non_null(strstr(out, "\"T\":["));
    zs += 5;
    etas += 7;
    line = strchr(csv, '\n') + 1;
    for (i = 0; i < rows; ++i) {
        double z, eta, T;
        char *end;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf", &z, &eta, &T), 3);
        VB_ASSERT_CLOSE(strtod(zs, &end), z, 1e-6, 0, "z as in the CSV");
        zs = end + 1;
        VB_ASSERT_CLOSE(strtod(etas, &end), eta, 1e-9, 0, "eta as in the CSV (10 digits)");
        etas = end + 1;
        line = strchr(line, '\n') + 1;
    }
    assert_true(*line == '\0'); /* as many rows */
    expect_error("profile --format yaml", "invalid_argument");
    assert_non_null(strstr(err, "accepted values are csv, json"));
    expect_error("profile --format json --no-header", "invalid_argument");
}

static void test_ie(void **state)
{
    (void)state;
    expect_json("ie --T 2 --V 1.1 --eb 0.91");
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_warr_huntley(2, 1.1, 0.91), 1e-16, 0, "17 digits");
    expect_json("ie --T 2 --V 1.1 --eb 0.91 --input richman");
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_richman(2, 1.1, 0.91), 1e-16, 0, "17 digits");
    expect_json("ie --T 2 --V 1.1 --input kumaran");
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_kumaran(2, 1.1), 1e-16, 0, "17 digits");
    expect_json("ie --T 2 --V 1.1 --eb 0.91 --input wh-table");
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_warr_huntley(2, 1.1, 0.91), 1e-12, 0, "the table's error is ~1e-14");
    expect_json("solve --input wh-table --bulk");
    VB_ASSERT_FINITE(json_number("zm"));
    expect_error("ie --T -1 --V 1.1", "invalid_argument");
    expect_error("ie --V 1.1", "invalid_argument");
    expect_error("ie --T 2 --V 1.1 --N 3", "unknown_option");
}

/* Invalid input exits 2 whichever check catches it (the parser, vb_params_problem, the physical inputs,
   the library); a valid bed without a solution exits 1; the error is on stderr, stdout stays empty. */
static void test_errors(void **state)
{
    (void)state;
    expect_error("solve --N 0", "invalid_argument");
    expect_error("solve --N -3", "invalid_argument");
    expect_error("solve --R 0.5", "invalid_argument");
    expect_error("solve --e 1.5", "invalid_argument");
    expect_error("solve --ew 0", "invalid_argument");
    expect_error("solve --eb -0.1", "invalid_argument");
    expect_error("solve --V 0", "invalid_argument");
    expect_error("solve --V 2e4", "invalid_argument");
    expect_error("solve --rtol 1e-14", "invalid_argument");
    expect_error("solve --V nan", "invalid_argument");
    expect_error("solve --N abc", "invalid_argument");
    expect_error("solve --N", "invalid_argument");
    expect_error("solve --flux magic", "invalid_argument");
    assert_non_null(strstr(err, "--flux magic: accepted values are brey, jenkins, fourier, fourier-nog0, garzo-dufty"));
    expect_error("solve --flux", "invalid_argument");
    assert_non_null(strstr(err, "brey, jenkins, fourier, fourier-nog0, garzo-dufty"));
    expect_error("solve --input x", "invalid_argument");
    assert_non_null(strstr(err, "accepted values are wh, richman, kumaran, wh-table, sine"));
    expect_error("solve --repeat 0", "invalid_argument");
    expect_error("solve --repeat 100001", "invalid_argument");
    assert_non_null(strstr(err, "100000"));
    expect_error("solve --repeat 1.5", "invalid_argument");
    expect_error("solve --frobnicate 2", "unknown_option");
    expect_error("solve stray", "unknown_option");
    expect_error("solve --rho 2500", "unknown_option");
    expect_error("dance", "unknown_option");
    expect_error("help dance", "unknown_option");
    expect_error("", "usage");
    expect_error("solve --N 5000", "too_dense");
    VB_ASSERT_CLOSE(number_in(err, "N_max"), 1531.13, 1e-4, 0, "too_dense carries the capacity");
    expect_error("profile --dz 0", "invalid_argument");
    expect_error("profile --dz inf", "invalid_argument"); /* used to print the header only, exit 0 */
    expect_error("profile --dz nan", "invalid_argument");
    expect_error("profile --dz 1e-7", "invalid_argument");
    expect_error("solve --e 0.1", "ill_posed");
    expect_error("target --zm 40 --preset paper --rtol 1e-5", "target_out_of_reach");
    expect_error("target --zm 4.75 --amp 0.001", "invalid_argument");
    expect_error("target --zm 4.75 --Tm 3", "invalid_argument");
    expect_error("target --zm 4.75 --freq 50", "invalid_argument");
    expect_error("init --d 0.005 --rho 2500", "invalid_argument");
    expect_error("init --out /tmp/x --rho 2500", "invalid_argument");
    expect_error("scaling --N 350,abc", "invalid_argument");
    expect_error("scaling --V 1:inf:2", "invalid_argument");
    expect_error("scaling --N 700 --V 1,2 --fit-json /tmp/vb_never_written.json", "invalid_argument");
    expect_error("scaling --N 350,700 --V 1,2 --freq 50", "invalid_argument"); /* the base given twice */
    expect_error("scaling --N 350,700 --freq 50 --amp 0.001", "invalid_argument"); /* no --d for V* */
    expect_error("scaling --N 350,700 --freq 50,60 --amp 0.001,0.002 --d 0.005", "invalid_argument"); /* two lists */
    expect_error("scaling --N 350,700 --sensitivity V", "unknown_option");
    /* an argument with a newline or an escape is escaped: the error stays one valid JSON line */
    expect_error("solve --eb \"$(printf 'a\\nb')\"", "invalid_argument");
    assert_non_null(strstr(err, "a\\u000ab"));
    expect_error("solve --eb \"$(printf 'a\\033[2Jb')\"", "invalid_argument");
    assert_non_null(strstr(err, "a\\u001b[2Jb"));
}

/* No inf or NaN ever: non-finite numbers are refused as inputs, and so are inputs whose results would
   overflow (run() checks every output for inf/nan tokens). */
static void test_nonfinite_refused(void **state)
{
    (void)state;
    expect_error("init --out /tmp/vb_never_written.data --d 0.005 --rho inf", "invalid_argument");
    expect_error("init --out /tmp/vb_never_written.data --d 0.005 --rho 1e999", "invalid_argument");
    expect_error("solve --N inf", "invalid_argument");
    expect_error("solve --N -inf", "invalid_argument");
    expect_error("solve --V 1e400", "invalid_argument");
    expect_error("solve --ztop inf", "invalid_argument");
    expect_error("solve --guess nan,4", "invalid_argument");
    expect_error("ie --T 2 --V inf", "invalid_argument");
    expect_error("target --zm inf", "invalid_argument");
    expect_error("target --zm 4.75 --freq 1e-300 --d 1e300", "invalid_argument");
    expect_error("target --zm 4.75 --freq 1e300 --d 1e300", "invalid_argument");
    /* dimensionless inputs in range, SI results out of it: z_m* d and A0 omega^2 / g overflow */
    expect_error("solve --bulk --d 1 --Rdim 14 --freq 1.5e153 --amp 1.7 --g 1e308", "invalid_argument"); /* T_m* g d */
    assert_non_null(strstr(err, "Tm_m2_s2"));
    expect_error("solve --bulk --d 1e300 --Rdim 1.4e301 --freq 1.5915e9 --amp 1.6e-10 --g 1e-300", "invalid_argument");
    assert_non_null(strstr(err, "Gamma")); /* A0 omega^2 / g */
    expect_error("profile --format json --d 1 --Rdim 14 --freq 1.5e153 --amp 1.7 --g 1e308", "invalid_argument");
    expect_error("solve --bulk --d 1e-300 --Rdim 0.07 --freq 50 --amp 0.001", "invalid_argument"); /* R* */
    expect_error("solve --bulk --d 1e300 --Rdim 1.4e301 --freq 50 --amp 0.001 --g 1e300", "invalid_argument"); /* g d */
    expect_error("solve --bulk --d 1e300 --Rdim 1.4e301 --freq 1e300 --amp 1e300", "invalid_argument"); /* A0 omega^2 */
    expect_error("init --out /tmp/vb_never_written.data --rho 2500 --d 1e307 --g 1e-307", "invalid_argument");
    assert_int_equal(access("/tmp/vb_never_written.data", F_OK), -1);
}

/* Messages are cut on UTF-8 boundaries whatever the alignment of a long argument of multi-byte characters;
   invalid bytes become U+FFFD; the checker (json_valid) rejects any split character. */
static void test_utf8_messages(void **state)
{
    static const char *const chars[] = {"\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x98\x80"}; /* e-acute, euro, emoji */
    static const char *const forms[] = {"solve --N '%s'", "solve --flux '%s'", "solve '--%s'", "init --d 0.005 --rho 1 --out '/nonexistent/%s'"};
    static char arg[4096], args[4200];
    int c, pre, f, k;
    (void)state;
    for (c = 0; c < 3; ++c)
        for (pre = 0; pre < 4; ++pre)
            for (f = 0; f < 4; ++f) {
                size_t n = 0;
                for (k = 0; k < pre; ++k) arg[n++] = 'a';
                for (k = 0; k < 300; ++k) n += (size_t)sprintf(arg + n, "%s", chars[c]);
                arg[n] = '\0';
                snprintf(args, sizeof args, forms[f], arg);
                assert_true(run(args) != 0);
                if (!utf8_valid(err) || !json_valid(err)) fail_msg("'%.80s...': invalid UTF-8 or JSON: %s", args, err);
                if (!strstr(err, "...")) fail_msg("a long argument is shortened: %s", err);
            }
    expect_error("solve --N \"$(printf 'x\\377\\376y')\"", "invalid_argument");
    assert_non_null(strstr(err, "x\\ufffd\\ufffdy"));
    expect_error("solve --N \"$(printf '\\302\\205')\"", "invalid_argument"); /* U+0085, a C1 control */
    assert_non_null(strstr(err, "\\u0085"));
}

/* Output that cannot be written is an error: exit 3, io_error on stderr. */
static void test_write_errors(void **state)
{
    static const char *const cmds[] = {"solve --bulk", "profile", "profile --format json", "ie --T 2 --V 1",
                                       "scaling --N 350,700 --V 1,2", "--help", "solve --help", "--version"};
    int i;
    (void)state;
    if (access("/dev/full", W_OK) != 0) {
        print_message("skipped: no /dev/full\n");
        return;
    }
    for (i = 0; i < (int)(sizeof cmds / sizeof cmds[0]); ++i) {
        int rc = run_redirect(cmds[i], ">/dev/full");
        if (rc != 3 || strncmp(err, "{\"status\":\"io_error\"", 20) != 0 || !json_valid(err))
            fail_msg("'%s > /dev/full' exited %d with %s", cmds[i], rc, err);
    }
}

/* --guess, --preset, --bulk and the keys err_zm, err_Tm, jac. */
static void test_warm_cli(void **state)
{
    char args[512];
    double eta0, T0, zm_cold, j[4];
    const char *p;
    (void)state;
    expect_json("solve --V 1.13");
    eta0 = json_number("eta0");
    T0 = json_number("T0");
    p = strstr(out, "\"jac\":[");
    assert_non_null(p);
    assert_int_equal(sscanf(p + 7, "%lf,%lf,%lf,%lf", &j[0], &j[1], &j[2], &j[3]), 4);
    expect_json("solve --V 1.142");
    zm_cold = json_number("zm");
    VB_ASSERT_FINITE(json_number("err_zm"));
    VB_ASSERT_FINITE(json_number("err_Tm"));
    snprintf(args, sizeof args, "solve --V 1.142 --bulk --guess %.17g,%.17g,%.17g,%.17g,%.17g,%.17g", eta0, T0, j[0], j[1],
             j[2], j[3]);
    expect_json(args);
    VB_ASSERT_CLOSE(json_number("zm"), zm_cold, 2e-7, 0, "warm start from V* 1 % away: same bed");
    VB_ASSERT_CLOSE(json_number("profile_nodes"), 0, 0, 0, "--bulk records no profile");
    snprintf(args, sizeof args, "solve --V 1.142 --guess=%.17g,%.17g", eta0, T0);
    expect_json(args);
    VB_ASSERT_CLOSE(json_number("zm"), zm_cold, 2e-7, 0, "warm start from eta0, T0 alone");
    expect_json("solve --preset fast");
    VB_ASSERT_CLOSE(json_number("rtol"), 1e-5, 0, 0, "preset fast");
    expect_json("solve --preset precise --rtol 1e-6");
    VB_ASSERT_CLOSE(json_number("rtol"), 1e-6, 0, 0, "an explicit --rtol wins over the preset");
    expect_error("solve --guess 0.3,1", "invalid_argument");
    expect_error("solve --guess 0.1", "invalid_argument");
    expect_error("solve --preset turbo", "invalid_argument");
}

/* eta_max, second and --second: a bed near its capacity (N = 1400) reports its other solution as the
   library does, bit for bit (15 digits); --second never leaves "second" null and costs fewer shots; a
   dilute bed's "second" is null. */
static void test_second_cli(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    const char *s;
    double shots;
    (void)state;
    p.N = 1400.0;
    p.second_check = VB_SECOND_ALWAYS;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    assert_int_equal(r.second_solution, 1);
    expect_json("solve --N 1400 --bulk --second always");
    VB_ASSERT_CLOSE(json_number("eta_max"), r.eta_max, 1e-14, 0, "eta_max as the library's");
    s = strstr(out, "\"second\":{");
    if (!s) fail_msg("no second solution object in %s", out);
    VB_ASSERT_CLOSE(number_in(s, "eta0"), r.second_eta0, 1e-14, 0, "second.eta0");
    VB_ASSERT_CLOSE(number_in(s, "zm"), r.second_zm, 1e-14, 0, "second.zm");
    assert_non_null(strstr(out, "\"second_solution\":true"));
    shots = json_number("n_shots");
    expect_json("solve --N 1400 --bulk"); /* the default does not look */
    assert_non_null(strstr(out, "\"second\":null"));
    assert_non_null(strstr(out, "\"second_possible\":true"));
    expect_json("solve --N 1400 --bulk --second never");
    assert_non_null(strstr(out, "\"second\":null"));
    assert_true(json_number("n_shots") < shots);
    expect_json("solve --N 700 --bulk");
    assert_non_null(strstr(out, "\"second\":null"));
    expect_error("solve --second sometimes", "invalid_argument");
    expect_error("solve --second", "invalid_argument");
}

/* The top: the open cell by default and as --ztop auto; --ztop 50 truncates (warning, estimate); a lid from
   --Hdim is --ztop H/d - 1 --lid; the warnings array is always printed. */
/* Where the model stops, on the command line: the regime keys, the warnings with their reasons, the lid's
   restitution, and physical inputs that look mistyped (a warning and its message, or a refusal). */
static void test_regime_cli(void **state)
{
    double zm_elastic;
    (void)state;
    expect_json("solve --bulk");
    VB_ASSERT_CLOSE(json_number("kn_v_base"), sqrt(3.14159265358979) / (24.0 * json_number("eta0") * json_number("T0")), 1e-5, 0,
                    "kn_v_base = sqrt(pi)/(24 eta0 T0*) (printed to 6 digits)");
    VB_ASSERT_CLOSE(json_number("mfp_base_R"), json_number("mfp_base") / 14.0, 1e-5, 0, "mfp_base_R = mfp_base / R*");
    assert_true(json_number("collisionless_share") > 0.1 && json_number("collisionless_share") < 0.2);
    assert_non_null(strstr(out, "\"N_max_kind\":null"));
    /* the small glass beads: collisionless, and the warning says what to do */
    expect_json("solve --bulk --d 0.0001219 --Rdim 0.04985 --freq 33.6 --amp 0.0003611 --N 1026 --e 0.9121 --ew 0.8617 --eb 0.9029");
    assert_non_null(strstr(out, "\"warnings\":[\"knudsen\"]"));
    assert_true(json_number("kn_v_base") > 50.0 && json_number("mfp_base_R") > 10.0);
    VB_ASSERT_CLOSE(number_in(strstr(out, "\"physical\""), "mfp_base_m"), json_number("mfp_base") * 0.0001219, 1e-5, 0, "in metres");
    /* the lid: its restitution defaults to the wall's; --elid 1 is the elastic lid, J = 0 there, as a cut */
    expect_json("solve --bulk --d 0.001 --Rdim 0.07 --freq 50 --amp 0.0015 --Hdim 0.1");
    VB_ASSERT_CLOSE(json_number("e_lid"), 0.68, 0, 0, "the default lid: e_w");
    assert_true(json_number("lid_loss") > 0.3);
    expect_json("solve --bulk --d 0.001 --Rdim 0.07 --freq 50 --amp 0.0015 --Hdim 0.1 --elid 1");
    VB_ASSERT_CLOSE(json_number("lid_loss"), 0.0, 0, 0, "an elastic lid");
    zm_elastic = json_number("zm");
    expect_json("solve --bulk --d 0.001 --Rdim 0.07 --freq 50 --amp 0.0015 --ztop 99");
    VB_ASSERT_CLOSE(json_number("zm"), zm_elastic, 0, 0, "--elid 1: J = 0 at the lid, the same shots as a cut there");
    expect_error("solve --elid 0.5", "invalid_argument");
    assert_non_null(strstr(err, "--elid is the restitution of a lid"));
    expect_error("solve --ztop 50 --lid --elid 0", "invalid_argument");
    /* millimetres typed as metres: solved (a bed of the model), flagged, and each reason named */
    expect_json("solve --bulk --d 2 --Rdim 40 --freq 60 --amp 1");
    assert_non_null(strstr(out, "\"implausible_input\""));
    assert_non_null(strstr(out, "did you mean d = 0.002"));
    assert_non_null(strstr(out, "beyond any vibrator"));
    assert_non_null(strstr(out, "centre of mass"));
    /* a target far taller than the cell: the shaking it needs and the height are flagged */
    expect_json("target --zm 500 --N 2000 --d 0.002 --Rdim 0.04 --freq 60 --rtol 1e-6");
    assert_non_null(strstr(out, "\"implausible_input\""));
    assert_non_null(strstr(out, "centre of mass"));
    /* a target at or above the lid, a bead wider than its cell: refused */
    expect_error("target --zm 40 --ztop 30 --lid", "invalid_argument");
    assert_non_null(strstr(err, "above the lid"));
    expect_error("solve --d 0.1 --Rdim 0.04 --freq 60 --amp 0.001", "invalid_argument");
    assert_non_null(strstr(err, "does not fit"));
    /* a refusal by the a-priori bound says it is a bound */
    expect_error("solve --N 1e6", "too_dense");
    assert_non_null(strstr(err, "\"N_max_kind\":\"bound\""));
    assert_non_null(strstr(err, "at most 24657.3 grains in this model (an upper bound"));
    expect_error("solve --N 1600", "too_dense");
    assert_non_null(strstr(err, "\"N_max_kind\":\"fold\""));
    assert_non_null(strstr(err, "at most 1531.13"));
    assert_non_null(strstr(err, "(its capacity"));
}

static void test_top_cli(void **state)
{
    double zm_open, zm_lid;
    (void)state;
    expect_json("solve --bulk");
    assert_non_null(strstr(out, "\"ztop\":\"open\""));
    assert_non_null(strstr(out, "\"warnings\":[]"));
    zm_open = json_number("zm");
    expect_json("solve --bulk --ztop auto");
    VB_ASSERT_CLOSE(json_number("zm"), zm_open, 0, 0, "auto is the default");
    expect_json("solve --bulk --ztop 50");
    assert_non_null(strstr(out, "\"warnings\":[\"top_truncation\"]"));
    VB_ASSERT_CLOSE(json_number("zm") + json_number("trunc_zm"), zm_open, 1e-4, 0, "the estimate reaches the open cell");
    expect_json("solve --bulk --preset paper");
    VB_ASSERT_CLOSE(json_number("zm"), 4.75391438, 1e-8, 0, "the paper preset: Table 1's z_top = 50");
    expect_json("solve --bulk --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --Hdim 0.2");
    assert_non_null(strstr(out, "\"lid\":true"));
    zm_lid = json_number("zm");
    expect_json("solve --bulk --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --ztop 39 --lid");
    VB_ASSERT_CLOSE(json_number("zm"), zm_lid, 0, 0, "--Hdim H is --ztop H/d - 1 --lid");
    assert_true(json_number("top_weight") > 0.0);
    expect_error("solve --ztop 0", "invalid_argument");
    expect_error("solve --lid", "invalid_argument");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --Hdim 0.004", "invalid_argument");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --Hdim 0.2 --ztop 30", "invalid_argument");
}

/* --wall-loss reaches the library on every command that solves: each word gives the library's z_m* (15 digits),
   paper is the default to the last printed digit, an unknown word is refused with the accepted ones, and the
   profile's header names the law. */
static void test_wall_cli(void **state)
{
    int law;
    double zm_default;
    (void)state;
    expect_json("solve --bulk");
    zm_default = json_number("zm");
    for (law = 0; law < VB_WALL_LOSS_COUNT; ++law) {
        vb_params p = vb_params_default();
        vb_result r;
        char cmd[128];
        p.wall_loss = (vb_wall_loss)law;
        assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
        snprintf(cmd, sizeof cmd, "solve --bulk --wall-loss %s", vb_choice_name(VB_CHOICE_WALL_LOSS, law));
        expect_json(cmd);
        VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "--wall-loss reaches the library");
        VB_ASSERT_CLOSE(json_number("Tm"), r.Tm, 1e-14, 0, "--wall-loss reaches the library");
        if (law == VB_WALL_PAPER) VB_ASSERT_CLOSE(json_number("zm"), zm_default, 0, 0, "paper is the default");
    }
    expect_json("target --zm 3 --wall-loss kinetic");
    VB_ASSERT_CLOSE(json_number("zm"), 3.0, 1e-6, 0, "target takes it");
    assert_int_equal(run("scaling --N 350,700 --V 1.142,1.544 --wall-loss johnson-jackson"), 0);
    assert_non_null(strstr(out, ",ok,"));
    assert_int_equal(run("init --out - --d 0.005 --rho 2500 --M 5 --wall-loss jenkins-louge"), 0);
    expect_error("solve --wall-loss kinetik", "invalid_argument");
    assert_non_null(strstr(err, "paper, kinetic, jenkins-louge, johnson-jackson"));
    expect_error("ie --T 4 --V 1 --wall-loss paper", "unknown_option"); /* ie solves no bed */
    run("profile --wall-loss jenkins-louge --dz 10");
    assert_non_null(strstr(out, ", wall-loss jenkins-louge\n"));
}

/* ---- help and conventions --------------------------------------------------------------------------- */

/* out with every run of white space made one space (help text is wrapped) */
static char flat[1 << 16];
static void flatten(void)
{
    const char *s = out;
    size_t n = 0;
    for (; *s && n + 1 < sizeof flat; ++s)
        if (!isspace((unsigned char)*s)) flat[n++] = *s;
        else if (n > 0 && flat[n - 1] != ' ') flat[n++] = ' ';
    flat[n] = '\0';
}

/* The default printed after an option in CMD --help, e.g. "(default 700)" in the text after "--N N". */
static double help_default(const char *option)
{
    const char *p = strstr(flat, option), *d;
    if (!p) fail_msg("%s is not in the help", option);
    d = strstr(p, "(default ");
    if (!d) fail_msg("%s has no default in the help", option);
    return strtod(d + 9, NULL);
}

static void test_help(void **state)
{
    static const char *const cmds[] = {"solve", "profile", "ie", "target", "init", "scaling"};
    static const char *const top[] = {"--help", "-h", "help"};
    vb_params p = vb_params_default();
    char args[128], pat[64];
    int i, k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        assert_int_equal(run(top[k]), 0);
        assert_true(err[0] == '\0');
        assert_non_null(strstr(out, "Usage: vibrobed COMMAND [options]"));
        for (i = 0; i < 6; ++i) {
            snprintf(pat, sizeof pat, "\n  %s ", cmds[i]);
            if (!strstr(out, pat)) fail_msg("%s does not list %s", top[k], cmds[i]);
        }
        assert_non_null(strstr(out, "Exit status"));
    }
    for (i = 0; i < 6; ++i)
        for (k = 0; k < 3; ++k) {
            if (k < 2) snprintf(args, sizeof args, "%s %s", cmds[i], top[k]);
            else snprintf(args, sizeof args, "help %s", cmds[i]);
            if (run(args) != 0 || err[0]) fail_msg("'%s' failed: %s", args, err);
            snprintf(pat, sizeof pat, "Usage: vibrobed %s ", cmds[i]);
            if (strncmp(out, pat, strlen(pat)) != 0) fail_msg("'%s' printed %.200s", args, out);
            if (!strstr(out, "--help")) fail_msg("'%s' does not list --help", args);
        }
    /* help wins over other options, even invalid ones */
    assert_int_equal(run("solve --N abc --help"), 0);
    assert_true(strncmp(out, "Usage: vibrobed solve", 21) == 0);
    /* the defaults in the help are the library's */
    assert_int_equal(run("solve --help"), 0);
    flatten();
    VB_ASSERT_CLOSE(help_default(" --N N "), p.N, 0, 0, "--N default");
    VB_ASSERT_CLOSE(help_default(" --R R* "), p.R, 0, 0, "--R default");
    VB_ASSERT_CLOSE(help_default(" --V V* "), p.V, 0, 0, "--V default");
    VB_ASSERT_CLOSE(help_default(" --e E "), p.e, 0, 0, "--e default");
    VB_ASSERT_CLOSE(help_default(" --ew E "), p.e_w, 0, 0, "--ew default");
    VB_ASSERT_CLOSE(help_default(" --eb E "), p.e_b, 0, 0, "--eb default");
    VB_ASSERT_CLOSE(help_default(" --rtol TOL "), p.rtol, 0, 0, "--rtol default");
    VB_ASSERT_CLOSE(help_default(" --g G "), vb_physical_default().g, 0, 0, "--g default");
    /* every choice lists its values, units are stated, the cap of --repeat too */
    assert_non_null(strstr(flat, "accepted values: brey, jenkins, fourier, fourier-nog0, garzo-dufty; default brey"));
    assert_non_null(strstr(flat, "accepted values: auto, always, never; default auto"));
    assert_non_null(strstr(flat, "accepted values: wh, richman, kumaran, wh-table, sine; default wh"));
    assert_non_null(strstr(flat, "[m]"));
    assert_non_null(strstr(flat, "[Hz]"));
    assert_non_null(strstr(flat, "1 to 100000"));
    assert_null(strstr(flat, "--dz")); /* accepted by solve for compatibility, not listed */
    assert_int_equal(run("profile --help"), 0);
    flatten();
    VB_ASSERT_CLOSE(help_default(" --dz DZ "), 0.25, 0, 0, "--dz default");
    assert_non_null(strstr(flat, "accepted values: csv, json"));
    /* --version */
    expect_json("--version");
    snprintf(pat, sizeof pat, "\"version\":\"%s\"", VB_VERSION_STRING);
    assert_non_null(strstr(out, pat));
    /* the manual page is the same text, as roff */
    assert_int_equal(run("help --man"), 0);
    assert_true(strncmp(out, ".\\\"", 3) == 0);
    assert_non_null(strstr(out, ".TH VIBROBED 1"));
    assert_non_null(strstr(out, ".SS scaling"));
    assert_non_null(strstr(out, "\\-\\-fit\\-json"));
}

/* ---- scaling: the grid and the fit never share a stream ------------------------------------------ */
static void check_grid_csv(const char *csv, int rows)
{
    const char *line = csv;
    int n = 0;
    if (strncmp(csv, "N,V,status,zm,Tm,eta0,T0,zc\n", 28) != 0) fail_msg("not the grid CSV: %s", csv);
    for (line = strchr(csv, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
        double N, V;
        if (sscanf(line, "%lf,%lf,", &N, &V) != 2 || strchr(line, '{')) fail_msg("not a grid row: %s", line);
        ++n;
    }
    assert_int_equal(n, rows);
}

static void test_scaling_streams(void **state)
{
    static char csv[1 << 16], fit[4096];
    static const double Ns[2] = {350, 700}, Vs[3] = {1, 1.25, 1.5};
    vb_result grid[6];
    vb_params p = vb_params_default();
    const char *line;
    int i;
    char path_csv[] = "/tmp/vb_test_grid_XXXXXX", path_fit[] = "/tmp/vb_test_fit_XXXXXX";
    (void)state;
    close(mkstemp(path_csv));
    close(mkstemp(path_fit));
    unlink(path_csv);
    unlink(path_fit);
    /* by default the grid alone, on stdout (and no progress line: stderr is not a terminal) */
    assert_int_equal(run("scaling --N 350,700 --V 1:1.5:3"), 0);
    assert_true(err[0] == '\0');
    check_grid_csv(out, 6);
    strcpy(csv, out);
    /* the grid to a file: the fit on stdout, one JSON line */
    snprintf(fit, sizeof fit, "scaling --N 350,700 --V 1:1.5:3 --csv %s", path_csv);
    expect_json(fit);
    VB_ASSERT_CLOSE(json_number("n_points"), 6, 0, 0, "all six beds solve");
    VB_ASSERT_FINITE(json_number("zm_N"));
    read_file(path_csv, fit, sizeof fit);
    assert_string_equal(fit, csv);
    /* the fit to a file: the grid on stdout */
    snprintf(fit, sizeof fit, "scaling --N 350,700 --V 1:1.5:3 --fit-json=%s", path_fit);
    assert_int_equal(run(fit), 0);
    assert_string_equal(out, csv);
    read_file(path_fit, fit, sizeof fit);
    assert_true(json_valid(fit) && strncmp(fit, "{\"status\":\"ok\",\"zm_N\":", 22) == 0);
    /* existing files are kept without --force */
    snprintf(fit, sizeof fit, "scaling --N 350,700 --V 1:1.5:3 --csv %s", path_csv);
    expect_error(fit, "invalid_argument");
    assert_non_null(strstr(err, "--force"));
    expect_error("scaling --N 350,700 --V 1,2 --fit-json -", "invalid_argument");
    unlink(path_csv);
    unlink(path_fit);
    /* the grid agrees with vb_sweep to the solve's tolerance */
    vb_sweep(&p, Ns, 2, Vs, 3, grid);
    line = strchr(csv, '\n') + 1;
    for (i = 0; i < 6; ++i) {
        double N, V, zm, Tm;
        assert_int_equal(sscanf(line, "%lf,%lf,ok,%lf,%lf", &N, &V, &zm, &Tm), 4);
        VB_ASSERT_CLOSE(zm, grid[i].zm, 1e-6, 0, "z_m* as vb_sweep's (warm starts differ only within rtol)");
        VB_ASSERT_CLOSE(Tm, grid[i].Tm, 1e-6, 0, "T_m* as vb_sweep's");
        line = strchr(line, '\n') + 1;
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solve_json),     cmocka_unit_test(test_solve_options),   cmocka_unit_test(test_physical_inputs),
        cmocka_unit_test(test_physical_object), cmocka_unit_test(test_profile_csv),    cmocka_unit_test(test_profile_json),
        cmocka_unit_test(test_ie),             cmocka_unit_test(test_errors),          cmocka_unit_test(test_nonfinite_refused),
        cmocka_unit_test(test_utf8_messages),  cmocka_unit_test(test_write_errors),    cmocka_unit_test(test_warm_cli),
        cmocka_unit_test(test_second_cli),     cmocka_unit_test(test_top_cli),         cmocka_unit_test(test_help),
        cmocka_unit_test(test_scaling_streams), cmocka_unit_test(test_regime_cli),  cmocka_unit_test(test_wall_cli),
    };
    int fd = mkstemp(err_path), rc;
    if (fd < 0) return 1;
    close(fd);
    rc = cmocka_run_group_tests_name("cli", tests, NULL, NULL);
    unlink(err_path);
    return rc;
}
