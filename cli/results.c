/* A solve's results (cli/results.h): the repeated, timed solve and its keys in JSON. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "results.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "output.h"

/* the profile buffer: a shot never takes more than VB_MAX_STEPS steps, so this always suffices */
static vb_profile_node g_nodes[VB_MAX_STEPS];

void cli_profile_init(vb_profile *prof)
{
    vb_profile_init(prof, g_nodes, (int)(sizeof g_nodes / sizeof g_nodes[0]));
}

vb_params params_in_force(const vb_params *p)
{
    vb_model m;
    if (vb_model_init(&m, p) == VB_ERR_INVALID_ARGUMENT) return *p; /* not a bed that was solved */
    return m.p;
}

double now_us(void)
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

double median(double *t, long n)
{
    qsort(t, (size_t)n, sizeof t[0], cmp_double);
    return (n % 2) ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* Solve K times; the median wall time per solve goes to *time_us. Times live in a fixed array. */
static double g_layer_R; /* R* of the bed fail_result reports on (0: unknown): its capacity in layers */

void results_set_bed(const vb_params *p) { g_layer_R = p ? p->R : 0.0; }

int solve_repeated(const cli_bed *b, vb_result *r, vb_profile *prof, double *time_us)
{
    results_set_bed(&b->p);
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

void j_warnings(int bits)
{
    int k;
    j_open("warnings", '[');
    for (k = 0; k < 30; ++k)
        if ((bits & (1 << k)) && vb_warning_name(1 << k)) j_str(NULL, vb_warning_name(1 << k));
    j_close(']');
    /* what each one means and what to do, in the library's words: a reader of the JSON need not look it up */
    j_open("warning_messages", '{');
    for (k = 0; k < 30; ++k)
        if ((bits & (1 << k)) && vb_warning_name(1 << k)) j_str(vb_warning_name(1 << k), vb_warning_string(1 << k));
    j_close('}');
}

/* The solve's keys, in their historical order, after "status" (and a command's own keys). */
void j_solution(const vb_params *p, const vb_result *r, double t_us, int profile_nodes)
{
    const vb_params use = params_in_force(p);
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
    j_num("rtol", use.rtol, "%.3g"); /* the tolerance in force */
    j_long("profile_nodes", profile_nodes);
    j_open("jac", '[');
    j_num(NULL, r->jac[0][0], "%.10g");
    j_num(NULL, r->jac[0][1], "%.10g");
    j_num(NULL, r->jac[1][0], "%.10g");
    j_num(NULL, r->jac[1][1], "%.10g");
    j_close(']');
    j_open("tangent_V", '['); /* d ln eta0 / d ln V*, d ln T0 / d ln V* (0, 0: unknown): a warm start's predictor */
    j_num(NULL, r->tangent_V[0], "%.15g");
    j_num(NULL, r->tangent_V[1], "%.15g");
    j_close(']');
    j_open("curvature_V", '['); /* the path polynomial's higher divided differences (0, 0: unknown) */
    j_num(NULL, r->curvature_V[0], "%.15g");
    j_num(NULL, r->curvature_V[1], "%.15g");
    j_close(']');
    j_open("cubic_V", '[');
    j_num(NULL, r->cubic_V[0], "%.15g");
    j_num(NULL, r->cubic_V[1], "%.15g");
    j_close(']');
    j_open("V_before", '['); /* its nodes before V* (0: none) */
    j_num(NULL, r->V_before[0], "%.15g");
    j_num(NULL, r->V_before[1], "%.15g");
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
        j_num("e_lid", use.e_lid, "%.15g");
        j_num("lid_loss", r->lid_loss, "%.6g");
    }
    if (cli_implausible()[0]) j_str("implausible", cli_implausible());
}

/* The results in SI units (after the dimensionless keys; the key names carry their units, and none repeats
   a top-level key, so a line can be searched for "zm": safely). z* = 0 is the centre of a grain resting on
   the base: zm_m = z_m* d is measured from there, zm_base_m = (z_m* + 1/2) d from the base plane. */
void j_physical(const cli_phys *ph, const vb_params *p, const vb_result *r)
{
    double omega = 2.0 * CLI_PI * ph->freq, gd = ph->g * ph->d;
    if (!ph->have) return;
    j_open("physical", '{');
    j_num("d_m", ph->d, "%.15g");
    j_num("R_m", ph->R, "%.15g");
    j_num("g_m_s2", ph->g, "%.15g");
    if (p->lid) j_num("H_m", lid_height(ph, p), "%.15g");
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

/* The sensitivities asked for (vb_result.sens_*): "sensitivity": {"V": {"zm", "err_zm", "Tm", "err_Tm", "eta0",
   "T0"}, ...}, an input that could not be varied absent; with SI inputs "physical_sensitivity" carries them
   to metres (z_m from the same origin as zm_m) and m^2/s^2 per m of amplitude, per Hz, per m of cell radius
   (V* = A0 omega/(sqrt(2) sqrt(g d)), R* = R/d) and per unit of the dimensionless ones. */
void j_sensitivity(const cli_phys *ph, const vb_params *p, const vb_result *r)
{
    int k;
    if (!p->sensitivity) return;
    j_open("sensitivity", '{');
    for (k = 0; k < VB_PARAM_COUNT; ++k) {
        if (!(r->sens_mask & (1 << k))) continue;
        j_open(vb_choice_name(VB_CHOICE_PARAM, k), '{');
        j_num("zm", r->sens_zm[k], "%.10g");
        j_num("err_zm", r->err_sens_zm[k], "%.3e");
        j_num("Tm", r->sens_Tm[k], "%.10g");
        j_num("err_Tm", r->err_sens_Tm[k], "%.3e");
        j_num("eta0", r->sens_eta0[k], "%.10g");
        j_num("T0", r->sens_T0[k], "%.10g");
        j_close('}');
    }
    j_close('}');
    if (ph->have) {
        double gd = ph->g * ph->d, omega = 2.0 * CLI_PI * ph->freq, dV_dA = omega / sqrt(2.0 * gd);
        static const char *const names[] = {"amp", "freq", "Rdim", "N", "e", "ew", "eb"};
        static const int from[] = {VB_PARAM_V, VB_PARAM_V, VB_PARAM_R, VB_PARAM_N, VB_PARAM_E, VB_PARAM_EW, VB_PARAM_EB};
        j_open("physical_sensitivity", '{');
        for (k = 0; k < 7; ++k) {
            int src = from[k];
            double f; /* d(parameter*)/d(physical input) */
            if (!(r->sens_mask & (1 << src)) || (k <= 1 && !ph->have_base)) continue;
            f = k == 0 ? dV_dA : k == 1 ? 2.0 * CLI_PI * ph->amp / sqrt(2.0 * gd) : k == 2 ? 1.0 / ph->d : 1.0;
            j_open(names[k], '{');
            j_num("zm_m", r->sens_zm[src] * f * ph->d, "%.10g");
            j_num("err_zm_m", r->err_sens_zm[src] * f * ph->d, "%.3e");
            j_num("Tm_m2_s2", r->sens_Tm[src] * f * gd, "%.10g");
            j_num("err_Tm_m2_s2", r->err_sens_Tm[src] * f * gd, "%.3e");
            j_close('}');
        }
        j_close('}');
    }
}

/* The derived dimensionless inputs: V* and R* (the top is "ztop" among the solution's keys). */
void j_inputs(const vb_params *p, int with_V)
{
    if (with_V) j_num("V", p->V, "%.15g");
    j_num("R", p->R, "%.15g");
}

int fail_result(const vb_result *r)
{
    const char *status = vb_status_name(r->status);
    char msg[320];
    msgf(msg, sizeof msg, "%s", vb_status_string(r->status));
    if (r->N_max > 0.0 && r->status == VB_ERR_TOO_DENSE && r->N_max_kind == VB_CAPACITY_BOUND)
        msgf(msg, sizeof msg, "no solution: the cell holds at most %.6g grains in this model (an upper bound on its "
             "capacity, from the densest base it allows), fewer than N", r->N_max);
    else if (r->N_max > 0.0 && r->status == VB_ERR_TOO_DENSE && g_layer_R > 0.0)
        msgf(msg, sizeof msg, "no solution: the cell holds at most %.10g +- %.2g grains in this model (its capacity, "
             "where the curve of solutions folds: %.3g close-packed layers), fewer than N", r->N_max, r->err_N_max,
             r->N_max / (2.0 * CLI_PI / sqrt(3.0) * g_layer_R * g_layer_R));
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
        /* the capacity in close-packed layers on the base: a hexagonal monolayer covers pi/(2 sqrt 3) of it, so a
           layer holds 2 pi/sqrt(3) R*^2 = 3.628 R*^2 grains */
        if (g_layer_R > 0.0) j_num("N_max_layers", r->N_max / (2.0 * CLI_PI / sqrt(3.0) * g_layer_R * g_layer_R), "%.4g");
        if (r->fold_eta0 > 0.0) {
            j_open("fold", '{');
            j_num("eta0", r->fold_eta0, "%.15g");
            j_num("T0", r->fold_T0, "%.15g");
            j_close('}');
        }
    }
    if (r->warnings) j_warnings(r->warnings); /* a refusal's capacity that a numerical choice moves says so */
    if (cli_implausible()[0]) j_str("implausible", cli_implausible());
    return emit_error(status);
}

