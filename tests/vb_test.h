/* Shared test helpers. cmocka 1.1.5's assert_float_equal casts to float, so doubles are compared here. */
#ifndef VB_TEST_H
#define VB_TEST_H
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>

/* A small deterministic RNG (splitmix64, Steele, Lea & Flood 2014): uniform on [0, 1) from the caller's state
   *s; vb_test_uniform01 is the same with the void * of vb_dem_init's callback. */
static inline double vb_test_splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}
static inline double vb_test_uniform01(void *s) { return vb_test_splitmix((uint64_t *)s); }

/* |actual - expected| <= atol + rtol |expected|, actual finite; `why` states where the tolerance comes from. */
#define VB_ASSERT_CLOSE(actual, expected, rtol, atol, why)                                                     \
    do {                                                                                                        \
        double vb_a_ = (double)(actual), vb_e_ = (double)(expected);                                            \
        double vb_tol_ = (double)(atol) + (double)(rtol) * fabs(vb_e_);                                         \
        if (!isfinite(vb_a_) || !(fabs(vb_a_ - vb_e_) <= vb_tol_))                                              \
            fail_msg("%s = %.17g, expected %.17g, |diff| = %.3g > tol %.3g (%s)", #actual, vb_a_, vb_e_,         \
                     fabs(vb_a_ - vb_e_), vb_tol_, why);                                                        \
    } while (0)

/* The paper's bed with its truncation at z_top = 50 (VB_PRESET_PAPER): most tests check numbers derived
   there (Table 1, the capacities of the hard cases); tests of the open cell start from vb_params_default(). */
static inline vb_params vb_paper_params(void)
{
    vb_params p = vb_params_default();
    vb_params_preset(&p, VB_PRESET_PAPER);
    return p;
}

#define VB_ASSERT_FINITE(x)                                                                                     \
    do {                                                                                                        \
        double vb_x_ = (double)(x);                                                                             \
        if (!isfinite(vb_x_)) fail_msg("%s = %.17g is not finite", #x, vb_x_);                                  \
    } while (0)

#endif
