// vibrobed from C++: two beds (the paper's V* = 0.74 and 1.544) solved with profiles held in std::vector.
// The header is C99 with extern "C" declarations; one translation unit defines VIBROBED_IMPLEMENTATION.
//   c++ -std=c++11 -I. examples/cpp_example.cpp -lm      (or: make examples)
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <cstdio>
#include <string>
#include <vector>

namespace {

// One bed: its parameters, its own profile storage, and its result.
struct Bed {
    std::string name;
    vb_params params;
    std::vector<vb_profile_node> nodes;
    vb_profile profile;
    vb_result result;

    Bed(const std::string &n, double V) : name(n), params(vb_params_default()), nodes(VB_MAX_STEPS), result()
    {
        params.V = V;
        vb_profile_init(&profile, nodes.data(), static_cast<int>(nodes.size()));
    }
    // The profile points into nodes: a copied Bed would point into the original, so copying is disabled.
    Bed(const Bed &) = delete;
    Bed &operator=(const Bed &) = delete;

    int solve() { return vb_solve(&params, &result, &profile); }
};

} // namespace

int main()
{
    Bed cool("V*=0.740", 0.740), hot("V*=1.544", 1.544);
    Bed *beds[] = {&cool, &hot};
    int failures = 0;
    for (Bed *bp : beds) {
        Bed &b = *bp;
        int st = b.solve();
        if (st != VB_OK) {
            std::printf("%s: %s (%s)\n", b.name.c_str(), vb_status_name(st), vb_status_string(st));
            ++failures;
            continue;
        }
        std::printf("%s: z_m* = %.4f  T_m* = %.4f  eta0 = %.5f  T0* = %.4f  (%d profile nodes)\n", b.name.c_str(),
                    b.result.zm, b.result.Tm, b.result.eta0, b.result.T0, b.profile.count);
        std::printf("   z*     eta        T*\n");
        for (double z = 0.0; z <= 10.0; z += 2.5) {
            double eta = 0.0, T = 0.0;
            if (vb_profile_eval(&b.profile, z, &eta, &T) == VB_OK) std::printf("  %4.1f  %.6f  %8.4f\n", z, eta, T);
        }
    }
    // The hotter bed is taller: z_m* increases with V* (the paper's figure 5).
    if (failures == 0 && !(hot.result.zm > cool.result.zm)) {
        std::printf("unexpected: z_m* did not increase with V*\n");
        return 1;
    }
    return failures ? 1 : 0;
}
