#define VIBROBED_STATIC
#include "vibrobed.h"
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h" /* the implementation after a declarations-only include */
double unit_b_zm(void)
{
    vb_params p = vb_params_default();
    vb_result r;
    return vb_solve(&p, &r, NULL) == VB_OK ? r.zm : -1.0;
}
