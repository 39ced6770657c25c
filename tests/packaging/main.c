/* Packaging check: this unit sees only declarations and links with the two static copies. */
#include <stdio.h>
#include "vibrobed.h"
double unit_a_chi(double eta);
double unit_b_zm(void);
int main(void)
{
    double chi = unit_a_chi(0.1), zm = unit_b_zm();
    /* chi(0.1) = 0.8/0.6 exactly up to round-off; z_m* of Table 1's middle bed is 4.75 (README) */
    if (!(chi > 1.3333333333333 && chi < 1.3333333333334) || !(zm > 4.7 && zm < 4.8)) {
        printf("packaging: FAILED (chi %.17g, zm %.17g)\n", chi, zm);
        return 1;
    }
    printf("packaging: 1 passed, 0 failed (two VIBROBED_STATIC units, double include)\n");
    return 0;
}
