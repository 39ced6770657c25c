/* Smallest program against an installed vibrobed: solve the paper's default bed, print z_m*.
   Built by tests/install-test.sh through pkg-config and through CMake's find_package(vibrobed):
     cc -std=c99 installed_example.c $(pkg-config --cflags --libs vibrobed)
   Prints one line, "vibrobed <version>: z_m* = <zm>", or the status and exits 1. */
#define VIBROBED_IMPLEMENTATION
#include <vibrobed.h>
#include <stdio.h>

int main(void)
{
    vb_params p = vb_params_default(); /* N 700, R* 14, V* 1.142, e = e_b 0.91, e_w 0.68 */
    vb_result r;
    int st = vb_solve(&p, &r, NULL);
    if (st != VB_OK) {
        printf("%s: %s\n", vb_status_name(st), vb_status_string(st));
        return 1;
    }
    printf("vibrobed %s: z_m* = %.15g\n", vb_version(), r.zm);
    return 0;
}
