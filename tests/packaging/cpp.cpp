// The header compiled and run as C++.
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include <cstdio>
int main()
{
    vb_params p = vb_params_default();
    vb_result r;
    int st = vb_solve(&p, &r, NULL);
    if (st != VB_OK || !(r.zm > 4.7 && r.zm < 4.8)) {
        std::printf("packaging (C++): FAILED %s\n", vb_status_string(st));
        return 1;
    }
    std::printf("packaging (C++): 1 passed, 0 failed\n");
    return 0;
}
