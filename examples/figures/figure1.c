/* The data of the paper's Figure 1: I_e* against T* for several V*, e_b = 0.91 (glass on glass), for the
   Warr-Huntley triangle (exact closed form), Richman's Gaussian boundary and the exact sinusoidal base
   (rms velocity V*, from a vb_ie_table; the table reproduces vb_ie_sine to ~1e-14).
   Writes CSV to stdout: T,V,wh,richman,sine,kumaran. Usage: figure1 > figure1.csv; gnuplot figure1.gp
   Built and run by `make figures`. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include <stdio.h>

int main(void)
{
    static vb_ie_table sine; /* 7.4 KiB: static storage, built once, read-only afterwards */
    const double e_b = 0.91;
    int i, j;
    if (vb_ie_table_init(&sine, VB_IE_SINE, e_b) != VB_OK) {
        fprintf(stderr, "figure1: table build failed\n");
        return 1;
    }
    printf("T,V,wh,richman,sine,kumaran\n");
    for (j = 1; j <= 8; ++j) {
        double V = 0.2 * j;
        for (i = 0; i <= 240; ++i) {
            double T = 0.01 * pow(2000.0, i / 240.0); /* 0.01 .. 20, log-spaced */
            printf("%.6g,%.2f,%.10g,%.10g,%.10g,%.10g\n", T, V, vb_ie_warr_huntley(T, V, e_b), vb_ie_richman(T, V, e_b),
                   vb_ie_table_eval(&sine, T, V), vb_ie_kumaran(T, V));
        }
    }
    return 0;
}
