/* Built twice by `make test`: with the cut-outs VB_NO_SINE, VB_NO_DEM and VB_NO_STATS, and without. A
   cut-out removes code and never changes a result, so the two builds must print the same numbers, bit for
   bit (%a); and the cut build must refuse a sinusoidal table with VB_ERR_COMPILED_OUT. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include <stdio.h>

static int solve_and_print(const char *what, const vb_params *p)
{
    vb_result r;
    int st = vb_solve(p, &r, NULL);
    printf("%-12s %-10s zm %a Tm %a err_zm %a\n", what, vb_status_name(st), r.zm, r.Tm, r.err_zm);
    return st == VB_OK ? 0 : 1;
}

int main(void)
{
    static vb_ie_table wh; /* 7 KiB: static, not on the stack */
    vb_params p = vb_params_default();
    int fail = 0;
    fail |= solve_and_print("default", &p);
    p.input = VB_INPUT_RICHMAN;
    fail |= solve_and_print("richman", &p);
    p = vb_params_default();
    p.top = VB_TOP_KNUDSEN_V;
    fail |= solve_and_print("knudsen-v", &p);
    p = vb_params_default();
    if (vb_ie_table_init(&wh, VB_IE_WARR_HUNTLEY, p.e_b) != VB_OK) return 1;
    p.input = VB_INPUT_WH_TABLE;
    p.ie_table = &wh;
    fail |= solve_and_print("wh-table", &p);
#ifdef VB_NO_SINE
    { /* only the status: the full build's sine table takes seconds, and its contents are not compared */
        static vb_ie_table sine;
        int st = vb_ie_table_init(&sine, VB_IE_SINE, 0.91);
        if (st != VB_ERR_COMPILED_OUT) {
            printf("cutout: sine table: %s, expected compiled_out\n", vb_status_name(st));
            fail = 1;
        }
    }
#endif
    return fail;
}
