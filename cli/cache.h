/* The energy-input table's cache (cli/cache.c). */
#ifndef VIBROBED_CLI_CACHE_H
#define VIBROBED_CLI_CACHE_H

#include "vibrobed.h"

/* vb_ie_table_init(t, kind, e_b), through the cache file when one can be used safely: the same table
   either way. A refused cache prints one note on stderr. The library's status. */
int ie_table_cached(vb_ie_table *t, vb_ie_kind kind, double e_b);

#endif
