/* What a fit's warnings say (cli/fitnote.h). */
#include "fitnote.h"

#include <math.h>
#include <stdio.h>

const char *fit_warning_word(int k)
{
    static const char *const words[FIT_WARNING_BITS] = {"ill_conditioned", "poor_fit", "collisionless_data", "at_bound"};
    return k >= 0 && k < FIT_WARNING_BITS ? words[k] : "";
}

void fit_warning_message(const vb_fit_result *fr, const char *what, char *msg, size_t size)
{
    size_t len = 0;
    int n;
    msg[0] = 0;
    if (fr->warnings & VB_FIT_WARN_ILL_CONDITIONED) {
        n = snprintf(msg, size, "condition number %.3g (above %g): the fitted inputs move %s almost alike (correlation "
                     "%.6f), so the measurements fix a combination of them, not each; sigma says how loosely each is "
                     "known", fr->condition, VB_FIT_ILL_CONDITIONED, what, fr->correlation);
        len = n > 0 ? (size_t)n : 0;
    }
    if ((fr->warnings & VB_FIT_WARN_POOR_FIT) && len + 1 < size) {
        n = snprintf(msg + len, size - len, "%schi2 %.4g for %d degrees of freedom (beyond its 0.1 %% tail): the model "
                     "does not describe the measurements within their errors, so sigma understates the uncertainty",
                     len ? "; " : "", fr->chi2, fr->dof);
        len += n > 0 ? (size_t)n : 0;
    }
    if ((fr->warnings & VB_FIT_WARN_COLLISIONLESS) && len + 1 < size) {
        n = snprintf(msg + len, size - len, "%s%d measurement%s above z* = %.4g, where the fitted bed is "
                     "collisionless (kn_v > 1): the hydrodynamic profile is not physics there, so leave them out or "
                     "read the fit as leaning on them", len ? "; " : "", fr->collisionless,
                     fr->collisionless == 1 ? " lies" : "s lie", fr->solve.z_kn);
        len += n > 0 ? (size_t)n : 0;
    }
    if ((fr->warnings & VB_FIT_WARN_AT_BOUND) && len + 1 < size)
        snprintf(msg + len, size - len, "%sa fitted restitution ended at a bound of [0.001, 1] that the measurements "
                 "push against: they ask for a value beyond it, and its sigma is that of a fit without the bound",
                 len ? "; " : "");
}

/* the parameters' words from the header's list (this unit calls no library function: the Python module links
   it beside a private copy of the library) */
#define FITNOTE_WORD(name, value, word, what) word,
static const char *const PARAM_WORDS[] = {VB_PARAM_LIST(FITNOTE_WORD) NULL};
#undef FITNOTE_WORD

/* the fitted inputs and their values, "e = 0.92, ew = 0.19" */
static void fitted_values(const vb_fit_result *fr, char *out, size_t size)
{
    size_t len = 0;
    int k, n;
    out[0] = 0;
    for (k = 0; k < VB_PARAM_COUNT && len + 1 < size; ++k)
        if (fr->fit_mask & (1 << k)) {
            n = snprintf(out + len, size - len, "%s%s = %.6g", len ? ", " : "", PARAM_WORDS[k], fr->value[k]);
            len += n > 0 ? (size_t)n : 0;
        }
}

void fit_failure_message(int status, const vb_fit_result *fr, char *msg, size_t size)
{
    if (status == VB_ERR_NONFINITE)
        snprintf(msg, size, "the fit's residuals overflow at its start: a measurement lies far beyond any value the "
                 "model gives (check its height and units)");
    else if (!(fr->condition < HUGE_VAL))
        snprintf(msg, size, "a fitted input moves none of the measurements (their slopes are zero): nothing measured "
                 "depends on it, as at heights where the model holds no grains; fit another input or measure lower");
    else
        snprintf(msg, size, "the fit did not converge in %d trial beds (chi2 %.4g at its best, condition %.4g): the "
                 "inputs fitted are too alike for these measurements, or the start too far from them; fit fewer, or "
                 "start nearer", fr->iterations, fr->chi2, fr->condition);
}

void fit_out_of_reach_message(const vb_fit_result *fr, int profile, char *msg, size_t size)
{
    char near[256];
    int restitution = (fr->fit_mask & ((1 << VB_PARAM_E) | (1 << VB_PARAM_EW) | (1 << VB_PARAM_EB))) != 0;
    fitted_values(fr, near, sizeof near);
    if (profile)
        snprintf(msg, size, "no value of the fitted inputs reproduces the measurements%s: the nearest bed, %s, misses "
                 "the profile by chi2 = %.4g over its %d measurement%s (z_m* = %.6g, T_m* = %.6g there)",
                 restitution ? " (restitutions in [0.001, 1])" : "", near, fr->chi2, fr->measurements,
                 fr->measurements == 1 ? "" : "s", fr->zm, fr->Tm);
    else
        snprintf(msg, size, "no value of the fitted inputs reproduces the measurements%s: the nearest bed, %s, gives "
                 "z_m* = %.6g, T_m* = %.6g, chi2 = %.4g", restitution ? " (restitutions in [0.001, 1])" : "", near,
                 fr->zm, fr->Tm, fr->chi2);
}
