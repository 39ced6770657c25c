/* vibrobed command-line front end: `vibrobed --help` lists the commands, `vibrobed CMD --help` their options,
   and `vibrobed help --man` prints the same text as the manual page (man/vibrobed.1).

   This unit holds the command table and the dispatch; the rest of cli/ is, one job a unit:
     output.c             text and JSON output (UTF-8 safe, finite numbers only), error lines, exit codes
     options.c            the option table and the parser
     bed.c                the bed built from the options (vb_params, the SI inputs, their assessment)
     cache.c              the sine table's cache file
     results.c            a solve repeated and timed, and its keys in JSON
     commands_solve.c     solve, profile, ie, target
     commands_init.c      init (a LAMMPS data file, and its input from lammps.c)
     commands_scaling.c   scaling
     files.c              output files, written all or none
     help.c               --help and the manual page
     lammps.c             the LAMMPS input writer (init --lammps-in; the validation uses it through init)
     library.c            the library's implementation (VIBROBED_IMPLEMENTATION), compiled once
   Every command writes its results to stdout and nothing else; an error is one JSON line on stderr.
   Option names and JSON keys are a stable contract: later versions only add. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "commands.h"
#include "help.h"
#include "options.h"
#include "output.h"
#include "vibrobed.h"

/* ================================================================================================
   THE COMMAND TABLE (cli/commands.h)
   ================================================================================================ */
const cli_command COMMANDS[] = {
    {"solve", cmd_solve, "[options]", "solve one bed: one JSON line",
     "Solve the steady state of one bed and print one JSON line: status; the base state eta0, T0, dT0; the "
     "centre-of-mass height zm (z_m*) and mean temperature Tm (T_m*) with their error estimates err_zm, err_Tm; N "
     "recomputed; the work n_rhs, n_rhs_last, n_shots, n_steps, n_outer and time_us (the median wall time over "
     "--repeat); flux_residual, number_residual; rtol in force; profile_nodes; jac (for --guess); tangent_V (d ln eta0 and d ln T0 "
     "per d ln V*, from a warm or sensitivity solve, 0 when unknown), curvature_V, cubic_V and V_before (the "
     "higher divided differences of a controller's path in ln V* and its two V* before this one, 0 when unknown); zc (Knudsen "
     "transition height, or null); eta_max (the densest layer); second (the bed's other solution "
     "{eta0,T0,zm,Tm,eta_max}, or null) and second_solution, second_possible; the top: ztop (\"open\" or the "
     "height), lid, top_weight, z_tail, trunc_zm, trunc_Tm, warnings (an array of short codes: top_truncation, "
     "top_unconverged, knudsen, dense_layer, implausible_input: what the result should not be trusted for) and "
     "warning_messages (each code's meaning and what to try, in words); "
     "branch; N_max (the bed's capacity where known, else null) with err_N_max and N_max_kind (fold: the "
     "capacity; bound: an upper bound, the cell holds at most N_max; a refusal's error line adds N_max_layers, the "
     "capacity in close-packed layers on the base, 2 pi R*^2/sqrt(3) grains each, its warnings, and the fold's eta0, "
     "T0); where the model applies: kn_v_base, "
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
     "Knudsen numbers and the mean free path in grain diameters; with physical inputs (--d) also height_m, "
     "T_m2_s2, mfp_m: the height in metres from the same origin as solve's zm_m (z* d, z* = 0 a resting grain's "
     "centre), T* g d and the mean free path in metres. --format json prints one JSON object instead: solve's "
     "keys, dz, n_rows and the arrays z, eta, T, kn_v, kn_r, mfp (and height_m, T_m2_s2, mfp_m)."},
    {"ie", cmd_ie, "--T T* --V V* [options]", "the base's energy input I_e* at one (T*, V*)",
     "Print the energy input I_e* of the base at base temperature T* and base velocity V* as one JSON line: "
     "status, input, T, V, eb, ie."},
    {"target", cmd_target, "--zm Z | --Tm T [options]", "the base velocity V* (and amplitude) for a target z_m* or T_m*",
     "Find the base velocity V* that gives a target z_m* (--zm) or T_m* (--Tm), the other inputs fixed, and "
     "print one JSON line: status, target (zm or Tm), value, V (the answer), amp (with --freq and --d: the base "
     "amplitude A0 in m), then solve's keys at that V* (the counters add up all the solves made) and, with --d, "
     "the physical object. A target out of reach exits 1 with target_out_of_reach and, as keys, the nearest "
     "reachable bed (V_nearest, zm_nearest, Tm_nearest, side: below or above what the bed reaches; amp_nearest "
     "with --freq) and the whole reachable range (zm_min, zm_max or Tm_min, Tm_max, at V_min, V_max; amp_min, "
     "amp_max with --freq; zm_min_m, zm_max_m with --d): the least at the fluidization edge, the most at V* 1e3 "
     "or at the hottest bed the model solves."},
    {"fit", cmd_fit, "--fit LIST (--zm Z --zm-err E | --Tm T --Tm-err E | both | --profile-data FILE) [options]",
     "the inputs (e_w, e, V*, ...) that reproduce measured z_m*, T_m* or a profile, with their uncertainty",
     "Fit the bed's inputs (--fit, e.g. ew, or e,ew, or V) to a measured z_m* and/or T_m* (each with its "
     "standard error; with --d the height may be given in metres, --zm-m; one or two inputs), or to a measured "
     "profile (--profile-data: eta and/or T* at heights z*, each value with its error; up to three inputs), the "
     "other inputs fixed, by least squares on the model's sensitivities (Levenberg-Marquardt; a profile's "
     "slopes by differences of warm-started solves), and print one JSON line: status, fit (the names), value "
     "and sigma per fitted input (one standard deviation from the measurements' errors; with SI inputs "
     "value_physical and sigma_physical: amp_m for V*, R_m for R*), correlation, condition (of the "
     "error-weighted sensitivities, each input in its own scale), chi2, measurements, dof, iterations, "
     "fit_warnings (ill_conditioned: condition above 100, the inputs move the measurements almost alike, so "
     "the fit is not sharp; poor_fit: chi2 beyond its 0.1 % tail, the model does not describe the "
     "measurements within their errors; collisionless_data: measurements above the fitted bed's z_kn; "
     "at_bound: a restitution held at 0.001 or 1) with fit_warning_message, then solve's keys at the fit (the "
     "physical block at the fitted bed). Measurements no input value can reach exit 1 with target_out_of_reach "
     "and the nearest bed's values."},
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
     "b ln N + c ln V* to z_m* and T_m*. The grid goes to stdout as CSV (N,V,status,zm,Tm,eta0,T0,zc; with "
     "--freq, --amp and --d also freq_Hz, amp_m and zm_m, z_m* in m from a resting grain's centre as solve's; a bed "
     "without a solution has its status and empty fields), or to --csv FILE. The fit is one JSON line (status, "
     "zm_N, zm_V, Tm_N, Tm_V, their standard errors err_zm_N ..., the ranges [lo, hi] of local slopes between "
     "neighbours in the order given, zm_N_range ... (null where no two neighbours along that axis solved), and "
     "n_points) written to --fit-json FILE, or to stdout when the grid goes to a file: the two never share a "
     "stream. Files are written all or none, as init's. While it runs, a progress line goes to stderr when stderr is a terminal."},
};
const int N_COMMANDS = (int)(sizeof COMMANDS / sizeof COMMANDS[0]);


/* ================================================================================================
   DISPATCH: help, the version, or a command
   ================================================================================================ */
static const cli_command *find_command(const char *name)
{
    int i;
    for (i = 0; i < N_COMMANDS; ++i)
        if (strcmp(COMMANDS[i].name, name) == 0) return &COMMANDS[i];
    return NULL;
}

/* A word that is no command: the command meant (edit distance), or, for an option given first, where it
   goes; the exit code. */
static int unknown_command(const char *prefix, const char *word)
{
    const char *names[sizeof COMMANDS / sizeof COMMANDS[0] + 1], *near;
    char list[256];
    size_t n = 0;
    int i, k;
    for (i = 0; i < N_COMMANDS; ++i) {
        names[i] = COMMANDS[i].name;
        n += (size_t)snprintf(list + n, sizeof list - n, "%s, ", COMMANDS[i].name);
    }
    names[i] = "help";
    near = closest_word(word, names, i + 1);
    if (strncmp(word, "--", 2) == 0 && !*prefix) {
        static const char *const global[] = {"--help", "--version"};
        const char *g = closest_word(word, global, 2);
        if (g) return failf("unknown_option", "unknown option '%s': did you mean %s? (or a command first: %shelp)", shown(word),
                            g, list);
        for (k = 0; k < N_OPTIONS; ++k)
            if (strcmp(OPTIONS[k].name, word) == 0 && OPTIONS[k].help)
                return failf("unknown_option", "'%s' is an option: the command comes first, as in vibrobed %.*s %s ... "
                             "(the commands are %shelp)", shown(word), (int)strcspn(OPTIONS[k].cmds, " "), OPTIONS[k].cmds,
                             OPTIONS[k].name, list);
        near = NULL; /* an option of no command is no command misspelt */
    }
    if (near)
        return failf("unknown_option", "%sunknown command '%s': did you mean %s? (the commands are %shelp)", prefix,
                     shown(word), near, list);
    return failf("unknown_option", "%sunknown command '%s': the commands are %shelp", prefix, shown(word), list);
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
    if (argc < 2) { /* on a terminal the usage and the commands first: a person typed it; a script gets the line alone */
        if (isatty(STDERR_FILENO)) help_usage(stderr);
        return fail("usage", "usage: vibrobed COMMAND [options]; vibrobed --help lists the commands");
    }
    if (is_help(argv[1]) || strcmp(argv[1], "help") == 0) {
        if (argc > 2 && strcmp(argv[1], "help") == 0 && strcmp(argv[2], "--man") == 0) man_page();
        else if (argc > 2 && strcmp(argv[1], "help") == 0 && (c = find_command(argv[2])) != NULL) help_command(c);
        else if (argc > 2 && strcmp(argv[1], "help") == 0) return unknown_command("help: ", argv[2]);
        else help_main();
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("{\"status\":\"ok\",\"version\":\"%s\"}\n", vb_version());
        return 0;
    }
    if ((c = find_command(argv[1])) == NULL) return unknown_command("", argv[1]);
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
