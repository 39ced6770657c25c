/* What a fit's warnings say (cli/fitnote.c): the words and the message, shared by the CLI and the Python
   module. */
#ifndef VIBROBED_CLI_FITNOTE_H
#define VIBROBED_CLI_FITNOTE_H

#include <stddef.h>

#include "vibrobed.h"

#define FIT_WARNING_BITS 4 /* VB_FIT_WARN_ILL_CONDITIONED, _POOR_FIT, _COLLISIONLESS, _AT_BOUND */

/* The word of warning bit k (0 .. FIT_WARNING_BITS - 1): "ill_conditioned", "poor_fit", "collisionless_data",
   "at_bound". */
const char *fit_warning_word(int k);
/* The message of fr's warnings ('; '-joined; empty without), what naming the measurements ("z_m* and T_m*",
   "the profile"). */
void fit_warning_message(const vb_fit_result *fr, const char *what, char *msg, size_t size);
/* The message of a fit that ended without an answer while its last solve succeeded (fr->solve's own failure
   has the solve's message): the steps ran out, or a residual overflowed. */
void fit_failure_message(int status, const vb_fit_result *fr, char *msg, size_t size);
/* The message of a fit whose inputs cannot reach the measurements (VB_ERR_TARGET_OUT_OF_REACH): the nearest
   bed's values of the fitted inputs, and what it gives (z_m*, T_m* or, for a profile, chi2 over its
   measurements). */
void fit_out_of_reach_message(const vb_fit_result *fr, int profile, char *msg, size_t size);

#endif
