/* Embedding: the inverse solve, the amplitude, the height sampler and the DEM initializer. */
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"
#include "vb_test.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

static vb_profile_node nodes[VB_MAX_STEPS];

/* splitmix64 (Steele, Lea & Flood 2014): a small, well-mixed generator; 53-bit uniforms in [0, 1). */
typedef struct rng64 {
    uint64_t s;
} rng64;
static double rng_uniform(void *user)
{
    rng64 *r = (rng64 *)user;
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}
static double rng_bad(void *user) /* returns 1.0, outside [0, 1) */
{
    (void)user;
    return 1.0;
}


/* ------------------------------------------------------------------------------------------------
   Inverse problem
   ------------------------------------------------------------------------------------------------ */

/* The criterion: V* = 1.142 recovered from the z_m* it produces, to 1e-6 (relative), cold and from
   guesses on either side. The forward z_m* is good to ~5e-10 relative (README), d ln z_m* / d ln V* ~ 1.3,
   and Brent stops within rtol = 1e-8 in ln V*: the error budget is ~1e-8, so 1e-6 has a wide margin. */
static void test_target_recovers_V_from_zm(void **state)
{
    const double guesses[4] = {0.0, 1.0, 2.5, 0.4};
    vb_params p = vb_paper_params(), op;
    vb_result r0, r;
    int i;
    (void)state;
    p.V = 1.142;
    assert_int_equal(vb_solve(&p, &r0, NULL), VB_OK);
    for (i = 0; i < 4; ++i) {
        vb_params q = p;
        q.V = 7.0; /* ignored: the unknown */
        assert_int_equal(vb_solve_target(&q, VB_TARGET_ZM, r0.zm, guesses[i], &op, &r), VB_OK);
        VB_ASSERT_CLOSE(op.V, 1.142, 1e-6, 0, "V* recovered to 1e-6");
        VB_ASSERT_CLOSE(r.zm, r0.zm, 1e-8, 0, "the answer's z_m* is the target to the solve tolerance");
        assert_int_equal(r.status, VB_OK);
        assert_true(op.guess_eta0 == r.eta0 && op.guess_T0 == r.T0);
        assert_true(r.work.n_shots > r0.work.n_shots); /* counters add up over the several solves */
        assert_true(op.N == p.N && op.R == p.R && op.e == p.e);
    }
}

/* T_m* as the target: same criterion (T_m* ~ V*^2, an even better-conditioned inverse). */
static void test_target_recovers_V_from_Tm(void **state)
{
    vb_params p = vb_paper_params(), op;
    vb_result r0, r;
    (void)state;
    p.V = 1.142;
    assert_int_equal(vb_solve(&p, &r0, NULL), VB_OK);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_TM, r0.Tm, 0.0, &op, &r), VB_OK);
    VB_ASSERT_CLOSE(op.V, 1.142, 1e-6, 0, "V* recovered from T_m* to 1e-6");
    VB_ASSERT_CLOSE(r.Tm, r0.Tm, 1e-8, 0, "T_m* is the target");
}

/* A control loop: hold z_m* = 4.75 while N changes, each inverse solve warm-started (guess V* and the
   previous solution's eta0, T0*). Each answer, solved forward cold, gives the target to 1e-8. */
static void test_target_controller_loop(void **state)
{
    const double Ns[5] = {700, 650, 600, 800, 1000};
    vb_params p = vb_paper_params(), op;
    vb_result r, f;
    double V = 0.0, V_prev = 0.0;
    int i;
    (void)state;
    for (i = 0; i < 5; ++i) {
        p.N = Ns[i];
        assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.75, V, &op, &r), VB_OK);
        V = op.V;
        p.guess_eta0 = op.guess_eta0; /* carry the warm start */
        p.guess_T0 = op.guess_T0;
        {
            vb_params cold = op;
            cold.guess_eta0 = cold.guess_T0 = 0.0;
            assert_int_equal(vb_solve(&cold, &f, NULL), VB_OK);
            VB_ASSERT_CLOSE(f.zm, 4.75, 1e-8, 0, "forward solve at the answer meets the target");
        }
        /* more grains dissipate more: holding the height needs a larger V* (paper's figure 5) */
        if (i > 0) assert_true((Ns[i] > Ns[i - 1]) == (V > V_prev));
        V_prev = V;
    }
}

/* Below the densest fluidized bed: a distinct status, and *out_params is the reachable bed nearest the
   target (at the fluidization edge, with its warm start: vb_solve succeeds there). A target just above
   that bed's z_m* is reachable. A guess below the edge climbs out of it. Above: z_m* saturates. */
static void test_target_out_of_reach(void **state)
{
    vb_params p = vb_paper_params(), op, op2;
    vb_result r, e, r2;
    (void)state;
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 1.0, 0.0, &op, &r), VB_ERR_TARGET_OUT_OF_REACH);
    assert_int_equal(r.status, VB_ERR_TARGET_OUT_OF_REACH);
    assert_true(r.zm == 0.0 && r.work.n_shots > 0); /* no half-written result; the work is counted */
    assert_true(op.V > 0.2 && op.V < 0.3);     /* measured: too_dense at V* = 0.2, fluidized at 0.3 */
    assert_int_equal(vb_solve(&op, &e, NULL), VB_OK);
    assert_true(e.zm > 1.0 && e.zm < 1.5);
    /* at the edge the bed has two branches (eta0 0.2445 at z_m* 1.388, and a looser one 2 % higher, which
       the cold solver finds just above the edge): a target 3 % above the edge bed is on the looser branch */
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, e.zm * 1.03, 0.0, &op2, &r2), VB_OK);
    VB_ASSERT_CLOSE(r2.zm, e.zm * 1.03, 1e-8, 0, "a target 3 % above the edge bed is reached");
    /* a guess far below the edge (too_dense there): climb, then solve */
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.75, 0.01, &op2, &r2), VB_OK);
    VB_ASSERT_CLOSE(r2.zm, 4.75, 1e-8, 0, "from a guess below the edge");
    /* above: z_m* saturates near 28.4 (J = 0 imposed at z_top = 50) */
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 40.0, 0.0, &op, &r), VB_ERR_TARGET_OUT_OF_REACH);
    VB_ASSERT_CLOSE(op.V, VB_TARGET_V_MAX, 1e-12, 0, "nearest reachable: the top of the range");
    assert_int_equal(vb_solve(&op, &e, NULL), VB_OK);
    assert_true(e.zm > 28.0 && e.zm < 40.0);
}

static void test_target_invalid(void **state)
{
    vb_params p = vb_paper_params(), op;
    vb_result r;
    (void)state;
    assert_int_equal(vb_solve_target(NULL, VB_TARGET_ZM, 4.0, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(r.status, VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.0, 0, NULL, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.0, 0, &op, NULL), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, (vb_target_kind)7, 4.0, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 0.0, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, -1.0, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, NAN, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, INFINITY, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.0, -1.0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.0, NAN, &op, &r), VB_ERR_INVALID_ARGUMENT);
    p.N = -1.0;
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.0, 0, &op, &r), VB_ERR_INVALID_ARGUMENT);
    p = vb_paper_params();
    p.V = -3.0; /* V is the unknown: its value is not checked */
    assert_int_equal(vb_solve_target(&p, VB_TARGET_ZM, 4.0, 0, &op, &r), VB_OK);
}

/* A0 = sqrt(2) V* sqrt(g d) / (2 pi f) is the inverse of vb_params_from_physical's map (to round-off). */
static void test_amplitude(void **state)
{
    vb_physical ph;
    vb_params p = vb_paper_params();
    double A;
    (void)state;
    A = vb_amplitude_from_V(1.142, 50.0, 0.005, 9.81);
    VB_ASSERT_CLOSE(A, sqrt(2.0) * 1.142 * sqrt(9.81 * 0.005) / (2.0 * 3.14159265358979323846 * 50.0), 1e-15, 0, "formula");
    memset(&ph, 0, sizeof ph);
    ph.d = 0.005;
    ph.N = 700;
    ph.R = 0.07;
    ph.freq = 50.0;
    ph.amp = A;
    ph.g = 9.81;
    ph.e = ph.e_b = 0.91;
    ph.e_w = 0.68;
    assert_int_equal(vb_params_from_physical(&ph, &p), VB_OK);
    VB_ASSERT_CLOSE(p.V, 1.142, 1e-14, 0, "round trip through vb_params_from_physical");
    assert_true(vb_amplitude_from_V(1.142, 50.0, 0.005, 0.0) == A); /* g = 0 means 9.81 */
    assert_true(isnan(vb_amplitude_from_V(0.0, 50.0, 0.005, 9.81)));
    assert_true(isnan(vb_amplitude_from_V(1.0, -1.0, 0.005, 9.81)));
    assert_true(isnan(vb_amplitude_from_V(1.0, 50.0, 0.0, 9.81)));
    assert_true(isnan(vb_amplitude_from_V(1.0, 50.0, 0.005, -9.81)));
    assert_true(isnan(vb_amplitude_from_V(NAN, 50.0, 0.005, 9.81)));
    assert_true(isnan(vb_amplitude_from_V(1.0, INFINITY, 0.005, 9.81)));
}

/* ------------------------------------------------------------------------------------------------
   Heights and the DEM initializer
   ------------------------------------------------------------------------------------------------ */

/* integral of eta times 1 (w_kind 0), T (1), T^2 (2), z (3) or z^2 (4) over [a, b] by composite Simpson
   with step <= 0.01: an independent quadrature of the dense output (error ~ h^4 eta'''' ~ 1e-10 relative). */
static double simpson(const vb_profile *prof, double a, double b, int w_kind)
{
    int n = 2 * (int)ceil((b - a) / 0.02), i;
    double h = (b - a) / n, s = 0.0;
    if (n < 2) n = 2, h = (b - a) / n;
    for (i = 0; i <= n; ++i) {
        double z = a + i * h, eta = 0.0, T = 0.0, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        assert_int_equal(vb_profile_eval(prof, z, &eta, &T), VB_OK);
        double wf[5];
        wf[0] = 1.0, wf[1] = T, wf[2] = T * T, wf[3] = z, wf[4] = z * z;
        s += w * eta * wf[w_kind];
    }
    return s * h / 3.0;
}

/* The sampler inverts the CDF: F(z(u)) = u, checked with the independent Simpson quadrature (1e-8 is
   its error plus the Newton tolerance, with margin); the ends and bad input. */
static void test_sample_height_inverts_cdf(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    double total, z, zprev = -1.0;
    int i;
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    total = simpson(&prof, 0.0, prof.z_top, 0);
    for (i = 0; i <= 20; ++i) {
        double u = i / 20.0;
        if (i == 20) u = 1.0 - 1e-9;
        assert_int_equal(vb_profile_sample_height(&prof, u, &z), VB_OK);
        assert_true(z > zprev);
        zprev = z;
        if (i > 0) VB_ASSERT_CLOSE(simpson(&prof, 0.0, z, 0) / total, u, 1e-8, 1e-10, "F(z(u)) = u");
    }
    assert_int_equal(vb_profile_sample_height(&prof, 0.0, &z), VB_OK);
    VB_ASSERT_CLOSE(z, 0.0, 0, 1e-12, "u = 0: the base");
    assert_int_equal(vb_profile_sample_height(&prof, 1.0, &z), VB_OK);
    assert_true(z <= prof.z_top && z > 40.0);
    assert_int_equal(vb_profile_sample_height(&prof, 1.5, &z), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_profile_sample_height(&prof, NAN, &z), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_profile_sample_height(NULL, 0.5, &z), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_profile_sample_height(&prof, 0.5, NULL), VB_ERR_INVALID_ARGUMENT);
    prof.needed = prof.count + 1; /* a truncated recording */
    assert_int_equal(vb_profile_sample_height(&prof, 0.5, &z), VB_ERR_PROFILE_CAPACITY);
}

static int cmp_z(const void *a, const void *b, const double *xyz)
{
    double za = xyz[3 * *(const int *)a + 2], zb = xyz[3 * *(const int *)b + 2];
    return (za > zb) - (za < zb);
}
static const double *g_sort_xyz; /* qsort has no user pointer (test code only) */
static int cmp_z_global(const void *a, const void *b) { return cmp_z(a, b, g_sort_xyz); }

/* Every pair at least d apart (relative 1e-12 for the scaling by d), inside the disc R - d/2, above d/2.
   A sweep over z-sorted centres: only pairs closer than d in z need the full distance. */
static void check_no_overlap(const double *xyz, int M, double d, double R)
{
    int *idx = (int *)malloc(sizeof(int) * (size_t)M), i, j;
    assert_non_null(idx);
    for (i = 0; i < M; ++i) {
        double x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
        idx[i] = i;
        if (!(sqrt(x * x + y * y) <= (R - 0.5 * d) * (1 + 1e-12))) fail_msg("particle %d outside the disc", i);
        if (!(z >= 0.5 * d * (1 - 1e-12))) fail_msg("particle %d cuts the base: z = %g", i, z);
    }
    g_sort_xyz = xyz;
    qsort(idx, (size_t)M, sizeof(int), cmp_z_global);
    for (i = 0; i < M; ++i) {
        const double *a = xyz + 3 * idx[i];
        for (j = i + 1; j < M; ++j) {
            const double *b = xyz + 3 * idx[j];
            double dx = a[0] - b[0], dy = a[1] - b[1], dz = b[2] - a[2];
            if (dz >= d) break;
            if (dx * dx + dy * dy + dz * dz < d * d * (1 - 1e-12))
                fail_msg("particles %d and %d overlap: distance %g < d = %g", idx[i], idx[j],
                         sqrt(dx * dx + dy * dy + dz * dz), d);
        }
    }
    free(idx);
}

/* With a Knudsen top the sampler covers the nodes below z_c and the tail above it (explicit inverse). */
static void test_sample_height_knudsen(void **state)
{
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    double below, total, z;
    int i, n_tail = 0;
    (void)state;
    p.top = VB_TOP_KNUDSEN_V;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(prof.has_tail && prof.z_c > 0.0);
    below = simpson(&prof, 0.0, prof.z_c, 0);
    total = below + prof.eta_c * prof.T_c;
    for (i = 1; i < 20; ++i) {
        double u = i / 20.0, F;
        assert_int_equal(vb_profile_sample_height(&prof, u, &z), VB_OK);
        if (z <= prof.z_c) {
            F = simpson(&prof, 0.0, z, 0) / total;
        } else {
            F = (below + prof.eta_c * prof.T_c * (1.0 - exp(-(z - prof.z_c) / prof.T_c))) / total;
            ++n_tail;
        }
        VB_ASSERT_CLOSE(F, u, 1e-8, 1e-10, "F(z(u)) = u with a Knudsen tail");
    }
    assert_true(n_tail > 0);
    assert_int_equal(vb_profile_sample_height(&prof, 1.0, &z), VB_OK);
    VB_ASSERT_CLOSE(z, prof.z_c - prof.T_c * log(DBL_EPSILON), 1e-12, 0, "u = 1: capped, not infinite");
}

/* A scripted generator: returns seq[0], seq[1], ... (then 0.5). */
typedef struct scripted {
    const double *seq;
    int n, i;
} scripted;
static double rng_scripted(void *user)
{
    scripted *s = (scripted *)user;
    return s->i < s->n ? s->seq[s->i++] : 0.5;
}

/* The mapping from random numbers to a particle, exactly: the height is the sampler's z*(u) plus d/2, the
   disc radius sqrt(u1) (R - d/2) at angle 2 pi u2, and Box-Muller normals times sqrt(T*(z*) g d). */
static void test_dem_mapping(void **state)
{
    const double seq[7] = {0.3, 0.25, 0.125, 0.5, 0.0, 0.5, 0.25};
    const double d = 0.004, g = 9.7;
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    scripted sc;
    double xyz[3], vel[3], zs, T, rad = sqrt(2.0 * log(2.0)), rr, sT;
    int work[2];
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    sc.seq = seq;
    sc.n = 7;
    sc.i = 0;
    assert_int_equal(vb_dem_init(&prof, &p, d, g, 1, rng_scripted, &sc, xyz, vel, work), VB_OK);
    assert_int_equal(sc.i, 7); /* 1 + 2 + 4 numbers for one particle placed at the first try */
    assert_int_equal(vb_profile_sample_height(&prof, 0.3, &zs), VB_OK);
    assert_int_equal(vb_profile_eval(&prof, zs, NULL, &T), VB_OK);
    rr = (p.R - 0.5) * 0.5 * d;
    sT = sqrt(T * g * d);
    VB_ASSERT_CLOSE(xyz[2], (zs + 0.5) * d, 1e-14, 0, "centre height (z* + 1/2) d");
    VB_ASSERT_CLOSE(xyz[0], rr * cos(0.25 * 3.14159265358979323846), 1e-14, 0, "x");
    VB_ASSERT_CLOSE(xyz[1], rr * sin(0.25 * 3.14159265358979323846), 1e-14, 0, "y");
    VB_ASSERT_CLOSE(vel[0], rad * sT, 1e-14, 0, "vx: Box-Muller cos branch");
    VB_ASSERT_CLOSE(vel[1], 0.0, 0, 1e-15 * sT, "vy: sin(0)");
    VB_ASSERT_CLOSE(vel[2], 0.0, 0, 1e-15 * sT, "vz: cos(pi/2)");
}

/* M = N = 700 in the paper's bed: no overlaps, inside the cell; the O(M^2) path and the hashed grid make
   the same accept/reject decisions, so the same seed gives bitwise the same bed. */
static void test_dem_700_no_overlap(void **state)
{
    enum { M = 700 };
    static double xyz[3 * M], vel[3 * M], xyz2[3 * M], vel2[3 * M];
    static int work[2 * M];
    const double d = 0.005, g = 9.81;
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    rng64 rng;
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    rng.s = 12345;
    assert_int_equal(vb_dem_init(&prof, &p, d, g, M, rng_uniform, &rng, xyz, vel, NULL), VB_OK);
    check_no_overlap(xyz, M, d, p.R * d);
    rng.s = 12345;
    assert_int_equal(vb_dem_init(&prof, &p, d, g, M, rng_uniform, &rng, xyz2, vel2, work), VB_OK);
    assert_memory_equal(xyz, xyz2, sizeof xyz);
    assert_memory_equal(vel, vel2, sizeof vel);
}

/* The densest fluidized bed of the default cell (V* = 0.3, eta0 ~ 0.235, near the edge): still placed. */
static void test_dem_dense_bed(void **state)
{
    enum { M = 700 };
    static double xyz[3 * M], vel[3 * M];
    static int work[2 * M];
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    rng64 rng;
    (void)state;
    p.V = 0.3;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    assert_true(r.eta0 > 0.23);
    rng.s = 7;
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, M, rng_uniform, &rng, xyz, vel, work), VB_OK);
    check_no_overlap(xyz, M, 1.0, p.R);
}

/* The statistical criterion on 1e5 sampled particles (a bed of N = 1e5 in R* = 14 sqrt(1e5/700),
   the paper's grains per area, hashed-grid placement): binned heights against the profile's shares by a
   per-bin 5-sigma binomial test and a chi-square 5-sigma test, and in each bin the velocities' mean square
   against the eta-weighted T*: E[|v|^2/(g d)] = 3 <T*>, Var = 15 <T*^2> - 9 <T*>^2 (|v|^2 = T* chi^2_3). */
static void check_1e5(vb_top top)
{
    const int M = 100000;
    const double d = 0.005, g = 9.81, bw = 0.5;
    double *xyz = (double *)malloc(sizeof(double) * 3 * (size_t)M), *vel = (double *)malloc(sizeof(double) * 3 * (size_t)M);
    int *work = (int *)malloc(sizeof(int) * 2 * (size_t)M);
    enum { NB = 100 };
    double count[NB], s2[NB], total, chi2 = 0.0, chi2T = 0.0, zlast;
    int nb = 0, i, b, dof = 0, dofT = 0;
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    rng64 rng;
    double zmax;
    assert_true(xyz && vel && work);
    p.top = top;
    p.N = M;
    p.R = 14.0 * sqrt(M / 700.0);
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    rng.s = 2026;
    assert_int_equal(vb_dem_init(&prof, &p, d, g, M, rng_uniform, &rng, xyz, vel, work), VB_OK);
    check_no_overlap(xyz, M, d, p.R * d);
    /* the profile's extent: z_top, or far up a Knudsen tail (40 decay lengths: e^-40 of its grains above) */
    zmax = prof.has_tail ? prof.z_c + 40.0 * prof.T_c : prof.z_top;
    total = simpson(&prof, 0.0, zmax, 0);
    /* bins of width 0.5 until fewer than ~50 expected, then one tail bin to z_top */
    while (nb < NB - 1 && simpson(&prof, nb * bw, (nb + 1) * bw, 0) / total * M >= 50.0) ++nb;
    zlast = nb * bw;
    ++nb;
    for (b = 0; b < nb; ++b) count[b] = s2[b] = 0.0;
    for (i = 0; i < M; ++i) {
        double zs = xyz[3 * i + 2] / d - 0.5; /* back to the model's z* */
        double v2 = (vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]) / (g * d);
        b = zs >= zlast ? nb - 1 : (int)(zs / bw);
        assert_true(b >= 0 && b < nb);
        count[b] += 1.0;
        s2[b] += v2;
    }
    for (b = 0; b < nb; ++b) {
        double a = b * bw, e = b == nb - 1 ? zmax : (b + 1) * bw;
        double m0 = simpson(&prof, a, e, 0), q = m0 / total, expct = q * M, sig = sqrt(M * q * (1 - q));
        double T1 = simpson(&prof, a, e, 1) / m0, T2 = simpson(&prof, a, e, 2) / m0;
        if (fabs(count[b] - expct) > 5.0 * sig)
            fail_msg("height bin [%g, %g): %g particles, expected %g +- %g", a, e, count[b], expct, sig);
        chi2 += (count[b] - expct) * (count[b] - expct) / expct;
        ++dof;
        if (count[b] >= 100) {
            double mean = s2[b] / count[b] / 3.0, sT = sqrt((15 * T2 - 9 * T1 * T1) / (9 * count[b]));
            if (fabs(mean - T1) > 5.0 * sT)
                fail_msg("bin [%g, %g): <v^2>/3gd = %g, expected <T*> = %g +- %g", a, e, mean, T1, sT);
            chi2T += (mean - T1) * (mean - T1) / (sT * sT);
            ++dofT;
        }
    }
    --dof; /* the counts sum to M */
    /* the sharper aggregate tests: the sample's mean height is z_m*, its mean temperature T_m*, within 5
       standard errors (sd of z from the profile's second moment; of |v|^2/3 as in the bins) */
    {
        double zsum = 0.0, v2sum = 0.0, sz, sv, T1 = r.Tm, T2 = simpson(&prof, 0.0, zmax, 2) / total;
        for (i = 0; i < M; ++i) {
            zsum += xyz[3 * i + 2] / d - 0.5;
            v2sum += (vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]) / (g * d);
        }
        sz = sqrt((simpson(&prof, 0.0, zmax, 4) / total - r.zm * r.zm) / M);
        sv = sqrt((15 * T2 - 9 * T1 * T1) / (9.0 * M));
        printf("    mean z* = %.5f (z_m* %.5f +- %.5f), mean |v|^2/3gd = %.5f (T_m* %.5f +- %.5f)\n", zsum / M, r.zm, sz,
               v2sum / (3.0 * M), r.Tm, sv);
        VB_ASSERT_CLOSE(zsum / M, r.zm, 0, 5 * sz, "sampled mean height = z_m*, 5 standard errors");
        VB_ASSERT_CLOSE(v2sum / (3.0 * M), r.Tm, 0, 5 * sv, "sampled mean temperature = T_m*, 5 standard errors");
    }
    printf("    %s: heights: %d bins, chi2 = %.1f (dof %d); temperatures: %d bins, chi2 = %.1f\n", top == VB_TOP_HYDRO ? "hydrodynamic top" : "Knudsen top", nb, chi2, dof, dofT,
           chi2T);
    assert_true(chi2 < dof + 5.0 * sqrt(2.0 * dof));
    assert_true(chi2T < dofT + 5.0 * sqrt(2.0 * dofT));
    free(xyz);
    free(vel);
    free(work);
}

static void test_dem_1e5_profile_and_temperature(void **state)
{
    (void)state;
    check_1e5(VB_TOP_HYDRO);
}

/* The same with the paper's section-5 Knudsen top (eta_v): part of the sample comes from the analytic
   isothermal tail above z_c. */
static void test_dem_1e5_knudsen_tail(void **state)
{
    (void)state;
    check_1e5(VB_TOP_KNUDSEN_V);
}

/* M far beyond what a thin column holds: the placement status, not an endless loop; bad inputs. */
static void test_dem_failures(void **state)
{
    enum { M = 700 };
    static double xyz[3 * M], vel[3 * M];
    static int work[2 * M];
    vb_params p = vb_paper_params(), thin;
    vb_result r;
    vb_profile prof;
    rng64 rng;
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    thin = p;
    thin.R = 0.6; /* centres within 0.1 d of the axis: a single file, at most ~50 grains below z_top */
    rng.s = 1;
    assert_int_equal(vb_dem_init(&prof, &thin, 1.0, 1.0, M, rng_uniform, &rng, xyz, vel, work),
                     VB_ERR_PLACEMENT_FAILED);
    rng.s = 1;
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, M, rng_bad, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, 0, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, 0.0, 1.0, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, -1.0, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, M, NULL, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, M, rng_uniform, &rng, NULL, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(NULL, &p, 1.0, 1.0, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, NULL, 1.0, 1.0, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    {
        vb_profile empty;
        vb_profile_init(&empty, nodes, VB_MAX_STEPS); /* not solved: no profile */
        assert_int_equal(vb_dem_init(&empty, &p, 1.0, 1.0, M, rng_uniform, &rng, xyz, vel, work),
                         VB_ERR_NO_PROFILE);
    }
}

/* An all-tail profile by hand: the isothermal atmosphere eta = eta_c exp(-(z - z_c)/T_c) above z_c, as a
   Knudsen top records for a bed collisionless from its base, here lifted to any height. */
static void tail_profile(vb_profile *prof, double z_c, double T_c)
{
    vb_profile_init(prof, nodes, VB_MAX_STEPS);
    prof->has_tail = 1;
    prof->z_c = z_c;
    prof->eta_c = 1e-3;
    prof->T_c = T_c;
    prof->tail_slope = 0.0;
    prof->tail_end = HUGE_VAL;
    prof->z_top = z_c;
    prof->valid = 1;
}

/* The hashed grid at any height: placements there are those of the O(M^2) path, bit for bit (the same accept/
   reject decisions), all finite and without overlaps. Heights around 2^30 d straddle the fold of the cell
   index (a missed neighbour across it would let the hashed path accept an overlap the other rejects); heights
   of 1e19 d are beyond any long (the unfolded index, (long)floor(z), is undefined there; a 32-bit long already
   fails at 2.1e9 d, the height of a bed collisionless from a base at V* ~ 1e4, T* ~ 1e8). A narrow cell
   (centres within 2.5 d of the axis) and a thin tail (T_c = 20) crowd the grains: rejections are frequent. At
   1e19 the doubles are 2048 d apart, so the grains share one or two planes: a wider cell (R* = 30) holds them. */
static void test_dem_any_height(void **state)
{
    enum { M = 300 };
    static double xyz[3 * M], vel[3 * M], xyz2[3 * M], vel2[3 * M];
    static int work[2 * M];
    static const double z_c[3] = {1073741824.0 - 3.0, 4294967296.0, 1e19};
    vb_params p = vb_paper_params();
    vb_profile prof;
    rng64 rng;
    int c, i, j;
    (void)state;
    for (c = 0; c < 3; ++c) {
        p.R = c < 2 ? 3.0 : 30.0;
        tail_profile(&prof, z_c[c], 20.0);
        rng.s = 11;
        assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, M, rng_uniform, &rng, xyz, vel, NULL), VB_OK);
        rng.s = 11;
        assert_int_equal(vb_dem_init(&prof, &p, 1.0, 1.0, M, rng_uniform, &rng, xyz2, vel2, work), VB_OK);
        assert_memory_equal(xyz, xyz2, sizeof xyz);
        assert_memory_equal(vel, vel2, sizeof vel);
        for (i = 0; i < M; ++i) {
            VB_ASSERT_FINITE(xyz[3 * i + 2]);
            VB_ASSERT_FINITE(vel[3 * i]);
            assert_true(xyz[3 * i + 2] >= z_c[c]);
            for (j = 0; j < i; ++j) {
                double dx = xyz[3 * i] - xyz[3 * j], dy = xyz[3 * i + 1] - xyz[3 * j + 1], dz = xyz[3 * i + 2] - xyz[3 * j + 2];
                if (dx * dx + dy * dy + dz * dz < 1.0) fail_msg("z_c = %g: grains %d and %d overlap", z_c[c], i, j);
            }
        }
    }
}

/* d or g near DBL_MAX: an ok result holds only finite numbers. Where positions (z ~ 5 d, x up to 13.5 d)
   overflow, invalid_argument (speeds, sqrt(T* g d) <= sqrt(T*) DBL_MAX, overflow only with them); where only an
   intermediate product would (T* g with g = DBL_MAX: the speed itself is ~1e154), the result stands. */
static void test_dem_overflow(void **state)
{
    enum { M = 50 };
    static double xyz[3 * M], vel[3 * M];
    static int work[2 * M];
    vb_params p = vb_paper_params();
    vb_result r;
    vb_profile prof;
    rng64 rng;
    int i;
    (void)state;
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    assert_int_equal(vb_solve(&p, &r, &prof), VB_OK);
    rng.s = 3;
    assert_int_equal(vb_dem_init(&prof, &p, DBL_MAX / 4.0, 1.0, M, rng_uniform, &rng, xyz, vel, work),
                     VB_ERR_INVALID_ARGUMENT);
    rng.s = 3;
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, DBL_MAX, M, rng_uniform, &rng, xyz, vel, work), VB_OK);
    for (i = 0; i < 3 * M; ++i) {
        VB_ASSERT_FINITE(xyz[i]);
        VB_ASSERT_FINITE(vel[i]);
    }
    rng.s = 3;
    assert_int_equal(vb_dem_init(&prof, &p, DBL_MAX / 4.0, DBL_MAX, M, rng_uniform, &rng, xyz, vel, work),
                     VB_ERR_INVALID_ARGUMENT);
    rng.s = 3;
    assert_int_equal(vb_dem_init(&prof, &p, 1e300, DBL_MAX, M, rng_uniform, &rng, xyz, vel, work), VB_OK); /* z ~ 1e301,
                                                                                          speeds ~ 1e304 */
    for (i = 0; i < 3 * M; ++i) {
        VB_ASSERT_FINITE(xyz[i]);
        VB_ASSERT_FINITE(vel[i]);
    }
    assert_int_equal(vb_dem_init(&prof, &p, HUGE_VAL, 1.0, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, NAN, 1.0, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
    assert_int_equal(vb_dem_init(&prof, &p, 1.0, NAN, M, rng_uniform, &rng, xyz, vel, work), VB_ERR_INVALID_ARGUMENT);
}

/* The new codes have names and messages (in the integrated header; the staged file has numbers only). */
int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_target_recovers_V_from_zm),
        cmocka_unit_test(test_target_recovers_V_from_Tm),
        cmocka_unit_test(test_target_controller_loop),
        cmocka_unit_test(test_target_out_of_reach),
        cmocka_unit_test(test_target_invalid),
        cmocka_unit_test(test_amplitude),
        cmocka_unit_test(test_sample_height_inverts_cdf),
        cmocka_unit_test(test_sample_height_knudsen),
        cmocka_unit_test(test_dem_mapping),
        cmocka_unit_test(test_dem_700_no_overlap),
        cmocka_unit_test(test_dem_dense_bed),
        cmocka_unit_test(test_dem_1e5_profile_and_temperature),
        cmocka_unit_test(test_dem_1e5_knudsen_tail),
        cmocka_unit_test(test_dem_failures),
        cmocka_unit_test(test_dem_any_height),
        cmocka_unit_test(test_dem_overflow),
    };
    return cmocka_run_group_tests_name("embed", tests, NULL, NULL);
}
