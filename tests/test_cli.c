/* The CLI contract: JSON keys, exit codes, error lines, and agreement with the library. VB_CLI names the
   binary (the Makefile passes ./build/vibrobed). */
#define _POSIX_C_SOURCE 200809L
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static char out[1 << 16];

/* Run the CLI with args; capture stdout into out; return the exit status. */
static int run(const char *args)
{
    char cmd[1024];
    const char *cli = getenv("VB_CLI");
    FILE *f;
    size_t n;
    int rc;
    snprintf(cmd, sizeof cmd, "%s %s 2>/dev/null", cli ? cli : "./build/vibrobed", args);
    f = popen(cmd, "r");
    assert_non_null(f);
    n = fread(out, 1, sizeof out - 1, f);
    out[n] = '\0';
    rc = pclose(f);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static double json_number(const char *key)
{
    char pat[64];
    const char *p;
    snprintf(pat, sizeof pat, "\"%s\":", key);
    p = strstr(out, pat);
    if (!p) fail_msg("key %s missing in %s", key, out);
    return strtod(p + strlen(pat), NULL);
}

static void expect_error(const char *args, const char *status)
{
    char pat[96];
    int rc = run(args);
    assert_true(rc != 0);
    snprintf(pat, sizeof pat, "{\"status\":\"%s\",\"error\":\"", status);
    if (strncmp(out, pat, strlen(pat)) != 0) fail_msg("'%s' printed %s, expected status %s", args, out, status);
}

static void test_solve_json(void **state)
{
    static const char *keys[] = {"eta0", "T0", "dT0", "zm", "Tm", "N", "n_rhs", "n_rhs_last", "n_shots", "time_us"};
    vb_params p = vb_params_default();
    vb_result r;
    int i;
    (void)state;
    assert_int_equal(run("solve"), 0);
    assert_true(strncmp(out, "{\"status\":\"ok\"", 14) == 0);
    for (i = 0; i < 10; ++i) VB_ASSERT_FINITE(json_number(keys[i]));
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "CLI prints the library's z_m* with 15 digits");
    VB_ASSERT_CLOSE(json_number("Tm"), r.Tm, 1e-14, 0, "CLI prints the library's T_m* with 15 digits");
    VB_ASSERT_CLOSE(json_number("n_rhs"), (double)r.work.n_rhs, 0, 0, "same counters");
}

static void test_solve_options(void **state)
{
    vb_params p = vb_params_default();
    vb_result r;
    (void)state;
    assert_int_equal(run("solve --N 500 --R 12 --V 1.3 --e 0.95 --ew 0.8 --eb 0.9 --flux jenkins --input richman "
                         "--eos ideal --ztop 60 --rtol 1e-9 --repeat 3"), 0);
    p.N = 500; p.R = 12; p.V = 1.3; p.e = 0.95; p.e_w = 0.8; p.e_b = 0.9;
    p.flux = VB_FLUX_JENKINS; p.input = VB_INPUT_RICHMAN; p.eos = VB_EOS_IDEAL; p.z_top = 60; p.rtol = 1e-9;
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "every option reaches the library");
    VB_ASSERT_CLOSE(json_number("Tm"), r.Tm, 1e-14, 0, "every option reaches the library");
}

/* --d --Rdim --freq --amp: the experiment at A0 = 1.54 mm, 50 Hz is V* = 1.5447, R* = 14. */
static void test_physical_inputs(void **state)
{
    vb_params p = vb_params_default();
    vb_physical ph;
    vb_result r;
    (void)state;
    assert_int_equal(run("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00154"), 0);
    memset(&ph, 0, sizeof ph);
    ph.d = 0.005; ph.N = 700; ph.R = 0.07; ph.freq = 50; ph.amp = 0.00154; ph.e = 0.91; ph.e_w = 0.68; ph.e_b = 0.91;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    assert_int_equal(vb_solve(&p, &r, NULL), VB_OK);
    VB_ASSERT_CLOSE(json_number("zm"), r.zm, 1e-14, 0, "physical front end");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00005", "not_fluidized");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50", "invalid_argument");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.00154 --V 1", "invalid_argument");
}

static void test_profile_csv(void **state)
{
    double z, eta, T;
    int n = 0;
    char *line;
    (void)state;
    assert_int_equal(run("profile --dz 0.5 --ztop 50"), 0);
    assert_true(strncmp(out, "z,eta,T\n", 8) == 0);
    for (line = strchr(out, '\n') + 1; *line; line = strchr(line, '\n') + 1) {
        assert_int_equal(sscanf(line, "%lf,%lf,%lf", &z, &eta, &T), 3);
        VB_ASSERT_CLOSE(z, 0.5 * n, 1e-12, 0, "rows every dz");
        assert_true(eta > 0.0 && eta < 0.25 && T > 0.0);
        ++n;
    }
    assert_int_equal(n, 101); /* 0, 0.5, ..., 50 */
}

static void test_ie(void **state)
{
    (void)state;
    assert_int_equal(run("ie --T 2 --V 1.1 --eb 0.91"), 0);
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_warr_huntley(2, 1.1, 0.91), 1e-16, 0, "17 digits");
    assert_int_equal(run("ie --T 2 --V 1.1 --eb 0.91 --input richman"), 0);
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_richman(2, 1.1, 0.91), 1e-16, 0, "17 digits");
    assert_int_equal(run("ie --T 2 --V 1.1 --input kumaran"), 0);
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_kumaran(2, 1.1), 1e-16, 0, "17 digits");
    assert_int_equal(run("ie --T 2 --V 1.1 --eb 0.91 --input wh-table"), 0);
    VB_ASSERT_CLOSE(json_number("ie"), vb_ie_warr_huntley(2, 1.1, 0.91), 1e-12, 0, "the table's error is ~1e-14");
    assert_int_equal(run("solve --input wh-table --bulk"), 0);
    VB_ASSERT_FINITE(json_number("zm"));
    expect_error("ie --T -1 --V 1.1", "invalid_argument");
    expect_error("ie --V 1.1", "invalid_argument");
    expect_error("ie --T 2 --V 1.1 --N 3", "unknown_option");
}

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
    expect_error("solve --V nan", "invalid_argument");
    expect_error("solve --N abc", "invalid_argument");
    expect_error("solve --N", "invalid_argument");
    expect_error("solve --flux magic", "invalid_argument");
    expect_error("solve --repeat 0", "invalid_argument");
    expect_error("solve --frobnicate 2", "unknown_option");
    expect_error("dance", "unknown_option");
    expect_error("", "usage");
    expect_error("solve --N 5000", "too_dense");
    expect_error("profile --dz 0", "invalid_argument");
    expect_error("profile --dz inf", "invalid_argument"); /* used to print the header only, exit 0 */
    expect_error("profile --dz nan", "invalid_argument");
    expect_error("solve --e 0.1", "ill_posed");
    /* an argument with a newline is escaped: the error stays one valid JSON line */
    expect_error("solve --eb \"$(printf 'a\\nb')\"", "invalid_argument");
    assert_non_null(strstr(out, "a\\u000ab"));
    assert_int_equal((int)(strchr(out, '\n') - out), (int)strlen(out) - 1);
}

/* --guess, --preset, --bulk and the new keys err_zm, err_Tm, jac. */
static void test_warm_cli(void **state)
{
    char args[512];
    double eta0, T0, zm_cold, j[4];
    const char *p;
    (void)state;
    assert_int_equal(run("solve --V 1.13"), 0);
    eta0 = json_number("eta0");
    T0 = json_number("T0");
    p = strstr(out, "\"jac\":[");
    assert_non_null(p);
    assert_int_equal(sscanf(p + 7, "%lf,%lf,%lf,%lf", &j[0], &j[1], &j[2], &j[3]), 4);
    assert_int_equal(run("solve --V 1.142"), 0);
    zm_cold = json_number("zm");
    VB_ASSERT_FINITE(json_number("err_zm"));
    VB_ASSERT_FINITE(json_number("err_Tm"));
    snprintf(args, sizeof args, "solve --V 1.142 --bulk --guess %.17g,%.17g,%.17g,%.17g,%.17g,%.17g", eta0, T0, j[0], j[1],
             j[2], j[3]);
    assert_int_equal(run(args), 0);
    VB_ASSERT_CLOSE(json_number("zm"), zm_cold, 2e-7, 0, "warm start from V* 1 % away: same bed");
    VB_ASSERT_CLOSE(json_number("profile_nodes"), 0, 0, 0, "--bulk records no profile");
    snprintf(args, sizeof args, "solve --V 1.142 --guess %.17g,%.17g", eta0, T0);
    assert_int_equal(run(args), 0);
    VB_ASSERT_CLOSE(json_number("zm"), zm_cold, 2e-7, 0, "warm start from eta0, T0 alone");
    assert_int_equal(run("solve --preset fast"), 0);
    VB_ASSERT_CLOSE(json_number("rtol"), 1e-5, 0, 0, "preset fast");
    assert_int_equal(run("solve --preset precise --rtol 1e-6"), 0);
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
    assert_int_equal(run("solve --N 1400 --bulk --second always"), 0);
    VB_ASSERT_CLOSE(json_number("eta_max"), r.eta_max, 1e-14, 0, "eta_max as the library's");
    s = strstr(out, "\"second\":{");
    if (!s) fail_msg("no second solution object in %s", out);
    {
        const char *k_eta0 = strstr(s, "\"eta0\":"), *k_zm = strstr(s, "\"zm\":");
        if (!k_eta0 || !k_zm) fail_msg("second: eta0 or zm missing in %s", s);
        VB_ASSERT_CLOSE(strtod(k_eta0 + 7, NULL), r.second_eta0, 1e-14, 0, "second.eta0");
        VB_ASSERT_CLOSE(strtod(k_zm + 5, NULL), r.second_zm, 1e-14, 0, "second.zm");
    }
    assert_non_null(strstr(out, "\"second_solution\":true"));
    shots = json_number("n_shots");
    assert_int_equal(run("solve --N 1400 --bulk"), 0); /* the default does not look */
    assert_non_null(strstr(out, "\"second\":null"));
    assert_non_null(strstr(out, "\"second_possible\":true"));
    assert_int_equal(run("solve --N 1400 --bulk --second never"), 0);
    assert_non_null(strstr(out, "\"second\":null"));
    assert_true(json_number("n_shots") < shots);
    assert_int_equal(run("solve --N 700 --bulk"), 0);
    assert_non_null(strstr(out, "\"second\":null"));
    expect_error("solve --second sometimes", "invalid_argument");
    expect_error("solve --second", "invalid_argument");
}

/* The top: the open cell by default and as --ztop auto; --ztop 50 truncates (warning, estimate); a lid from
   --Hdim is --ztop H/d - 1 --lid; the warnings array is always printed. */
static void test_top_cli(void **state)
{
    double zm_open, zm_lid;
    (void)state;
    assert_int_equal(run("solve --bulk"), 0);
    assert_non_null(strstr(out, "\"ztop\":\"open\""));
    assert_non_null(strstr(out, "\"warnings\":[]"));
    zm_open = json_number("zm");
    assert_int_equal(run("solve --bulk --ztop auto"), 0);
    VB_ASSERT_CLOSE(json_number("zm"), zm_open, 0, 0, "auto is the default");
    assert_int_equal(run("solve --bulk --ztop 50"), 0);
    assert_non_null(strstr(out, "\"warnings\":[\"top_truncation\"]"));
    VB_ASSERT_CLOSE(json_number("zm") + json_number("trunc_zm"), zm_open, 1e-4, 0, "the estimate reaches the open cell");
    assert_int_equal(run("solve --bulk --preset paper"), 0);
    VB_ASSERT_CLOSE(json_number("zm"), 4.75391438, 1e-8, 0, "the paper preset: Table 1's z_top = 50");
    assert_int_equal(run("solve --bulk --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --Hdim 0.2"), 0);
    assert_non_null(strstr(out, "\"lid\":true"));
    zm_lid = json_number("zm");
    assert_int_equal(run("solve --bulk --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --ztop 39 --lid"), 0);
    VB_ASSERT_CLOSE(json_number("zm"), zm_lid, 0, 0, "--Hdim H is --ztop H/d - 1 --lid");
    assert_true(json_number("top_weight") > 0.0);
    expect_error("solve --ztop 0", "invalid_argument");
    expect_error("solve --lid", "invalid_argument");
    expect_error("solve --d 0.005 --Rdim 0.07 --freq 50 --amp 0.0011385 --Hdim 0.004", "invalid_argument");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solve_json),   cmocka_unit_test(test_solve_options), cmocka_unit_test(test_physical_inputs),
        cmocka_unit_test(test_profile_csv),  cmocka_unit_test(test_ie),            cmocka_unit_test(test_errors),
        cmocka_unit_test(test_warm_cli),     cmocka_unit_test(test_second_cli),    cmocka_unit_test(test_top_cli),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
