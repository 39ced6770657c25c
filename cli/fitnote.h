/* What a fit's warnings say (cli/fitnote.c): the words and the message, shared by the CLI and the Python
   module. */
#ifndef VIBROBED_CLI_FITNOTE_H
#define VIBROBED_CLI_FITNOTE_H

#include <stddef.h>

#include "vibrobed.h"

#define FIT_WARNING_BITS 3 /* VB_FIT_WARN_ILL_CONDITIONED, VB_FIT_WARN_POOR_FIT, VB_FIT_WARN_COLLISIONLESS */

/* The word of warning bit k (0 .. FIT_WARNING_BITS - 1): "ill_conditioned", "poor_fit", "collisionless_data". */
const char *fit_warning_word(int k);
/* The message of fr's warnings ('; '-joined; empty without), what naming the measurements ("z_m* and T_m*",
   "the profile"). */
void fit_warning_message(const vb_fit_result *fr, const char *what, char *msg, size_t size);

#endif
