/* Two units each with a private (VIBROBED_STATIC) copy of the implementation, linked into one program. */
#define VIBROBED_STATIC
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vibrobed.h" /* included twice: the guards must make this harmless */
double unit_a_chi(double eta) { return vb_chi(eta); }
