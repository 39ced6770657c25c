/* The library's implementation, compiled once for the whole program: every other unit of cli/ includes
   vibrobed.h for its declarations only. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
