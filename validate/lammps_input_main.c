/* A tiny driver for the CLI's LAMMPS input writer (cli/lammps.c) (until the CLI has `vibrobed lammps`): writes the LAMMPS input of
   a bed given on the command line and prints the derived contact settings as one JSON line.

     build/lammps_input --out in.lmp --data bed.data [--dump bed.dump] [--d 0.005] [--rho 2500] [--N 700]
                        [--R 0.07] [--freq 50] [--amp A0] [--g 9.81] [--e 0.91] [--ew 0.68] [--eb 0.91] [--H 0]
                        [--settle 2] [--sample 20] [--sample-dt S] [--seed 1] [--kn 0] [--overlap 0.01]
                        [--Tref 0] [--sigmas 4] [--steps-per-contact 50] [--mu 0] [--check-every 5]

   All lengths in m, times in s. Without --out the input goes to stdout and the JSON line to stderr.
   Exit status 0, 1 for a bad bed, 2 for a usage or write error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/lammps.h"

static int num(const char *opt, const char *text, double *out)
{
    char *end;
    if (!text) {
        fprintf(stderr, "{\"status\":\"invalid_argument\",\"error\":\"option %s needs a value\"}\n", opt);
        return 0;
    }
    *out = strtod(text, &end);
    if (end == text || *end) {
        fprintf(stderr, "{\"status\":\"invalid_argument\",\"error\":\"option %s: not a number\"}\n", opt);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    struct cli_lammps_bed b;
    struct cli_lammps_derived v;
    const char *out = NULL, *why;
    FILE *f, *js;
    int i, st;
    cli_lammps_bed_default(&b);
    b.amp = 0.0011385464012546656; /* V* = 1.142 at 50 Hz, d = 5 mm (vb_amplitude_from_V) */
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        double x = 0.0;
#define D(name, field)                                                                                           \
    if (strcmp(a, name) == 0) {                                                                                  \
        if (!num(a, val, &x)) return 2;                                                                          \
        field;                                                                                                   \
        ++i;                                                                                                     \
        continue;                                                                                                \
    }
        D("--d", b.d = x)
        D("--rho", b.rho = x)
        D("--N", b.N = (int)x)
        D("--R", b.R = x)
        D("--freq", b.freq = x)
        D("--amp", b.amp = x)
        D("--g", b.g = x)
        D("--e", b.e = x)
        D("--ew", b.e_w = x)
        D("--eb", b.e_b = x)
        D("--H", b.H = x)
        D("--settle", b.t_settle = x)
        D("--sample", b.t_sample = x)
        D("--sample-dt", b.sample_dt = x)
        D("--seed", b.seed = (unsigned long)x)
        D("--kn", b.kn = x)
        D("--overlap", b.overlap_max = x)
        D("--Tref", b.T_ref = x)
        D("--sigmas", b.speed_sigmas = x)
        D("--steps-per-contact", b.steps_per_contact = x)
        D("--mu", b.mu = x)
        D("--check-every", b.check_every = x)
#undef D
        if (strcmp(a, "--out") == 0 && val) { out = val; ++i; continue; }
        if (strcmp(a, "--data") == 0 && val) { b.data_file = val; ++i; continue; }
        if (strcmp(a, "--dump") == 0 && val) { b.dump_file = val; ++i; continue; }
        fprintf(stderr, "{\"status\":\"unknown_option\",\"error\":\"unknown option or missing value: %s\"}\n", a);
        return 2;
    }
    why = cli_lammps_problem(&b);
    if (why) {
        printf("{\"status\":\"invalid_argument\",\"error\":\"%s\"}\n", why);
        return 1;
    }
    f = out ? fopen(out, "w") : stdout;
    if (!f) {
        printf("{\"status\":\"io_error\",\"error\":\"cannot open the output file\"}\n");
        return 2;
    }
    st = cli_write_lammps_input(f, &b);
    if (out && fclose(f) != 0) st = 2;
    if (st) {
        printf("{\"status\":\"io_error\",\"error\":\"error writing the input\"}\n");
        return st;
    }
    cli_lammps_derive(&b, &v);
    js = out ? stdout : stderr;
    fprintf(js,
            "{\"status\":\"ok\",\"V\":%.10g,\"mass\":%.10g,\"T_ref\":%.10g,\"v_pp\":%.6g,\"v_base\":%.6g,\"v_wall\":%.6g,"
            "\"kn\":%.10g,\"gamma_pp\":%.10g,\"gamma_w\":%.10g,\"gamma_b\":%.10g,\"tc_pp\":%.6g,\"tc_w\":%.6g,"
            "\"tc_b\":%.6g,\"ov_pp\":%.5g,\"ov_w\":%.5g,\"ov_b\":%.5g,\"dt\":%.10g,\"skin\":%.6g,\"settle_steps\":%ld,"
            "\"sample_steps\":%ld,\"dump_every\":%ld,\"sample_interval\":%.10g}\n",
            v.V, v.mass, v.T_ref, v.v_pp, v.v_base, v.v_wall, v.kn, v.gamma_pp, v.gamma_w, v.gamma_b, v.tc_pp, v.tc_w,
            v.tc_b, v.ov_pp, v.ov_w, v.ov_b, v.dt, v.skin, v.settle_steps, v.sample_steps, v.dump_every,
            v.sample_interval);
    return 0;
}
