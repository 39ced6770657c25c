/* What a fit's warnings say (cli/fitnote.h). */
#include "fitnote.h"

#include <stdio.h>

const char *fit_warning_word(int k)
{
    static const char *const words[FIT_WARNING_BITS] = {"ill_conditioned", "poor_fit", "collisionless_data"};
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
    if ((fr->warnings & VB_FIT_WARN_COLLISIONLESS) && len + 1 < size)
        snprintf(msg + len, size - len, "%s%d measurements lie above z* = %.4g, where the fitted bed is collisionless "
                 "(kn_v > 1): the hydrodynamic profile is not physics there, so leave them out or read the fit as "
                 "leaning on them", len ? "; " : "", fr->collisionless, fr->solve.z_kn);
}
