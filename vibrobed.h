/* vibrobed.h - v0.8.0 - steady state of a vibrofluidized granular bed - MIT licence (full text at the end)

   WHAT IT DOES
   ------------
   A cylinder of radius R holds N spheres of diameter d on a base vibrating vertically. vibrobed solves the
   one-dimensional hydrodynamic model of Martin, Huntley & Wildman, "Hydrodynamic model for a vibrofluidized
   granular bed", J. Fluid Mech. 535, 325-345 (2005): Carnahan-Starling force balance (2.4), energy balance
   (2.25) with the Brey (2.9), Jenkins (2.18) or Fourier (2.8) heat flux (or, beyond the paper, Garzo &
   Dufty's Enskog heat flux for denser beds), grain-grain (2.21) and grain-wall (2.22) dissipation (or, for
   the side wall, the kinetic count, Jenkins-Louge's or Johnson-Jackson's loss), Warr-Huntley, Richman or
   Kumaran energy input at the base (3.1) (or the exact sinusoidal base, tabulated), and shooting on
   (eta0, T0*) to meet J* -> 0 at the top and
   6 R*^2 integral(eta) = N (3.6); optionally a Knudsen cap (section 5). The top is an open cell by default
   (J* -> 0 as z* -> infinity, with an analytic dilute tail); a lid or the paper's cut at z_top = 50 on
   request. Inputs are measurable: N, R* = R/d, V* = V/sqrt(g d), restitutions e (grain-grain), e_w
   (grain-wall), e_b (grain-base). Outputs: eta0, T0*, the profiles eta(z*) and T*(z*), the centre-of-mass
   height z_m* and the eta-weighted mean temperature T_m*, each with an error estimate; a bed beyond its
   capacity is refused (too_dense) with the most grains its cell holds (N_max). Equation numbers in the
   comments are the paper's; docs/model.md derives what the code uses.

   API GUIDE: the declarations below, and the implementation sections after them, come in this order
   ---------
       status codes, warnings   vb_status_string, vb_status_name, vb_warning_name, vb_warning_string
       model choices            vb_flux_law, vb_energy_input, vb_top, vb_eos, vb_wall_loss (one X-macro list each),
                                vb_choice_name, vb_choice_parse, vb_choice_what, vb_choice_count
       closures (section 2)     vb_eos_force_balance, vb_g0, vb_chi, vb_brey_*, vb_gd_*, vb_jenkins_bracket,
                                vb_gamma_*, vb_wall_loss_eval
       energy input (3)         vb_ie_warr_huntley, vb_ie_richman, vb_ie_kumaran, vb_energy_input_eval
         sinusoidal base        vb_sine_exit_speed, vb_sine_delta_v2, vb_ie_sine             (VB_NO_SINE)
         tables                 vb_ie_table_init, vb_ie_table_eval, vb_ie_table_G, vb_ie_table_critical_T,
                                vb_ie_table_check
       root finding             vb_brent
       integrator               vb_dopri5, vb_dop853, vb_dense_eval
       the bed model            vb_params (_default, _preset, _from_physical, _warm_start, _problem),
                                vb_param_field, vb_param_mask_parse, vb_model_init, vb_rhs, vb_model_flux,
                                vb_base_gradient
       profiles                 vb_profile_init, vb_profile_eval
       shooting and solving     vb_shoot (vb_shoot_at: a test hook), vb_solve (strategies: warm, coarse, climb,
                                nested, branch), vb_sweep(_point); sensitivities (vb_params.sensitivity)
       inverse problems         vb_solve_target, vb_target_range, vb_fit (inputs from measured z_m*, T_m*),
                                vb_fit_profile (from a measured profile)
       statistics (section 6)   vb_scaling_fit                                               (VB_NO_STATS)
       DEM initializer          vb_profile_sample_height, vb_dem_init                         (VB_NO_DEM)

   IMPLEMENTATION GUIDE: the sections after the declarations, bottom-up (each uses only those above it)
   --------------------
       utilities, choices' words      vb__choice_of, vb__finite, vb__max
       closures (section 2)           vb__eos_terms (VB__EOS_IMPL), vb__flux_terms_of (VB__FLUX_IMPL), chi, g0,
                                      the side-wall laws (VB__WALL_IMPL, vb_wall_loss_eval)
       energy input (section 3)       closed forms; the sinusoidal base (one grain, the phase quadrature, the
                                      c-rule); tables and their closed forms outside; vb__energy_input
                                      (VB__INPUT_IMPL)
       Brent, the integrators         vb_brent; vb_dopri5, vb_dop853 with dense output and events
       the model, profiles            the wall laws' coefficients and loss brackets (vb__loss_bracket), vb__rhs_flux,
                                      vb_base_gradient, vb__dissipation; vb_profile_*
       the top                        what lies above a shot: the open cell's dilute tail (vb__open_tail),
                                      the Knudsen tail (vb__knudsen_tail, under a lid too; its wall loss per
                                      wall law, vb__tail_wall_loss), the atmosphere
       shooting                       vb_shoot: events (collapse, Knudsen, the open cell's hand-over), a lid
       the solver                     nested shooting (inner T0*, outer eta0), vb__polish (Newton with
                                      Broyden), curve following and the capacity tracer (vb__follow, the fold),
                                      the strategies (warm, guess with the open cell's mass curve, coarse, climb,
                                      nested, branch, isothermal),
                                      the top's assessment and truncation (vb__assess_top), the error
                                      estimate, the regime, vb_solve
       sweeps, target, statistics     vb_sweep, vb_solve_target (one work budget), vb_scaling_fit
       DEM initializer                the height CDF, placement on a hashed grid

   ADDING A LAW (a heat flux, an energy input, an equation of state, a side-wall loss)
   ------------
   1. a row in its public list (VB_FLUX_LAW_LIST, VB_ENERGY_INPUT_LIST, VB_EOS_LIST, VB_WALL_LOSS_LIST): enum,
      value, the CLI's word, one line on what it is; the enum, the count and the words follow, and so do the
      CLI's option values and outputs, the fuzzers, the campaigns, the tests that loop over laws and
      examples/table1.c, which take them from the list (an energy input placed before VB_INPUT_WH_TABLE is a
      closed form, which fuzz_solve and two campaign modes draw; one after it needs a table);
   2. a row in its implementation list (VB__FLUX_IMPL, VB__INPUT_IMPL, VB__EOS_IMPL, VB__WALL_IMPL): the
      functions that are the law (a flux's c, its terms k(eta), s(eta) with their eta-derivatives, and an init
      that resolves its constants of e into vb_model and says whether k > 0 on 0 <= eta < 1/4; an input's
      I_e* and T_crit; an equation of state's terms and Z; a wall law's loss per unit wall area, its
      coefficients in the model, gw_coeff and gw_eta, both 0 at e_w = 1 (the lossless beds' shortcuts test
      them: vb__wall_lossless), its loss bracket of (2.25) and its Knudsen tail's integral);
   3. those functions, in the closures or energy-input section (a wall law's bracket and tail: the model's and
      the top's), with the paper's or the source's equations, and the law's public coefficients declared
      beside the others, one line of docs each; a flux law keeps its constants of e in vb_model (kappa_star,
      mu_star, flux_e: widen flux_e if they do not fit) and states its grain-grain sink there (sink_factor, 1
      for Haff's (2.21)); the ill_posed status text names the laws it refuses;
   4. tests and words: the law against an independent evaluation (tests/test_closures.c,
      tests/test_energy_input.c, tests/test_wall.c) and solves with it; tests/test_cli.c spells the CLI's
      accepted words out; fuzz seeds (fuzz/corpus/make_seeds.py); a line in docs/model.md, the option's prose
      (cli/options.c), then make man (man/vibrobed.1 is checked against the help);
      validate/independent_shot.py if the law should have an independent shot.
   The dispatchers have no default: a value that is not in the list gives NaN, and vb_params_problem refuses it.
   A new family of laws needs, besides: its list and enum with a _COUNT; a vb_choice family (VB_CHOICE_*, its
   words in vb__choice_of); a vb_params field whose 0 is the old behaviour, checked in vb_params_problem; its
   implementation list's dispatchers at every place the family's quantity enters; the CLI's option (the names
   from the list and the option row in cli/options.c, a slot in cli/options.h, cli/bed.c into vb_params, make
   man); check_family in tests/test_solver.c; draws in the fuzzers and the campaigns that leave the existing
   beds' draws alone (read after every other field, or from a stream of its own).

   HOW TO INCLUDE
   --------------
   In exactly one C or C++ file:        #define VIBROBED_IMPLEMENTATION
                                        #include "vibrobed.h"
   everywhere else just #include "vibrobed.h". Link with -lm. C99 or C++98 and later.

   EXAMPLE
   -------
       vb_params p = vb_params_default();          // the paper's experiment, V* = 1.142, open cell
       vb_result r;
       p.V = 1.544;
       int st = vb_solve(&p, &r, NULL);            // NULL: bulk numbers only, no profile storage
       if (st != VB_OK) { fprintf(stderr, "%s\n", vb_status_string(st)); return 1; }
       printf("z_m* = %.4f +- %.1e  T_m* = %.4f\n", r.zm, r.err_zm, r.Tm);
       // profiles: static vb_profile_node buf[VB_MAX_STEPS]; vb_profile prof; vb_profile_init(&prof, buf, VB_MAX_STEPS);
       // vb_solve(&p, &r, &prof); vb_profile_eval(&prof, 3.0, &eta, &T);

   MEMORY AND THREADS
   ------------------
   The library never allocates: every solve runs on the stack (about 10 KiB) plus, if asked for profiles, a
   caller-owned array of vb_profile_node. There is no global or static mutable state, so concurrent solves on
   different result/profile objects are safe.

   CONFIGURATION MACROS (define before the first include; the configuration block checks their ranges)
       VIBROBED_STATIC        make every function static (a private copy per translation unit)
       VB_ASSERT(x)           internal consistency checks (default: assert from <assert.h>)
       VB_MAX_STEPS           integrator step cap per shot, and a profile capacity that always suffices (20000)
       VB_MAX_SHOTS           shots per solve before VB_ERR_WORK_LIMIT (1500)
       VB_MAX_RHS             right-hand-side evaluations per solve before VB_ERR_WORK_LIMIT (5000000)
                              (vb_solve_target: twice each cap for all its solves together)
       VB_DEM_MAX_TRIES       placement attempts per particle in vb_dem_init (100000)
       VB_NO_SINE, VB_NO_STATS, VB_NO_DEM   leave out the sinusoidal base, the statistics, the DEM initializer

   DIMENSIONLESS UNITS
   -------------------
   z* = z/d, T* = k_B T/(m g d) (k_B T = m <v_z^2>), V* = V/sqrt(g d), R* = R/d, velocities in sqrt(g d),
   energy fluxes J* in m (g d)^(3/2) / d^3, I_e* = I_e/(g d)^2.

   VERSION HISTORY
   ---------------
   0.9.0 (2026-12-24)  a fit to a measured profile (vb_fit_profile, vb_profile_data: eta and T* at their
                       heights, up to three inputs) with the bulk fit's Levenberg-Marquardt; fit warnings poor_fit,
                       collisionless_data and at_bound (VB_FIT_WARN_*), vb_fit_result.measurements; warm starts to
                       third order along a controller's path (vb_result.curvature_V, cubic_V, V_before;
                       vb_params.guess_curvature, guess_cubic, guess_V_before); Newton aims its shot at the answer from a
                       predicted residual of 2 rtol
   0.8.0 (2026-12-24)  capacities that are the bed's: a fold that tops a side branch, or that a refinement only
                       bounded, is not named; a refusal whose open tail has no limit says top_unconverged; hot open
                       cells along the mass curve; warm starts along the solutions' tangent (vb_result.V,
                       tangent_V; vb_params.guess_V, guess_tangent, guess_zm); vb_target_range; DOP853's full
                       dense output only where a step needs it (vb_ode_problem.on_step_needs,
                       vb_ode_report.n_dense); one suggestion rule for the CLI and the Python module
   0.7.0 (2026-12-23)  closures beyond the paper: Garzo & Dufty's dense heat flux (VB_FLUX_GARZO_DUFTY) and a
                       choice of side-wall loss (vb_params.wall_loss: paper, kinetic, Jenkins-Louge,
                       Johnson-Jackson); sensitivities (vb_params.sensitivity, vb_result.sens_*, VB_PARAM_LIST,
                       vb_param_field) and a fit to measurements (vb_fit); the knudsen warning by the radial
                       criterion too; a refusal needs N beyond its capacity's error, and one next to a dense fold
                       probes the roots beside it
   0.6.0 (2026-12-23)  bounded time: a shot at the collapse threshold collapses at once, vb_solve_target's solves
                       share one budget, the sine table evaluates anywhere in closed form, vb_ie_table_check; a
                       Knudsen top under a lid; a lossless collisionless atmosphere; the laws from one list each
                       (vb_choice_name, _parse, _what, _count); vb_shoot_at; bit-level input checks everywhere
                       (an infinite hmax, h0, xtol or ftol is now invalid_argument); the CLI in cli/
   0.5.0 (2026-12-23)  where the model applies: Knudsen numbers, mean free path and the collisionless share on
                       every result, warnings knudsen, dense_layer, implausible_input (vb_physical_assess); a lid
                       that dissipates (e_lid); collapse only at the model's singular limits; one capacity
                       whatever N is asked, never above a refused N, and a bound labelled (N_max_kind); the
                       root's error from the final residual; also vb_params.integrator and vb_sweep_point
   0.4.0 (2026-12-17)  open cell by default with its error; certified refusals with N_max; vb_counts; cut-outs
   0.3.0 (2026-12-12)  second solutions: curve following round the fold of the solution curve
   0.2.0 (2026-12-12)  faster shots; status knudsen_gap
   0.1.0 (2026-12-12)  first release: the paper's model, energy inputs and tables, DOPRI5 shooting, CLI
*/
#ifndef VIBROBED_H_INCLUDED
#define VIBROBED_H_INCLUDED

#define VB_VERSION_MAJOR 0
#define VB_VERSION_MINOR 9
#define VB_VERSION_PATCH 0
#define VB_VERSION_STRING "0.9.0"

/* ================================================================================================
   CONFIGURATION: each may be defined before the first include; the ranges are checked here.
   ================================================================================================ */
#ifndef VB_MAX_STEPS
#define VB_MAX_STEPS 20000L /* integrator step cap per shot; also the profile capacity that always suffices */
#endif
#ifndef VB_MAX_SHOTS
#define VB_MAX_SHOTS 1500L /* shots per solve before VB_ERR_WORK_LIMIT (ordinary beds take 5-30) */
#endif
#ifndef VB_MAX_RHS
#define VB_MAX_RHS 5000000L /* right-hand-side evaluations per solve before VB_ERR_WORK_LIMIT */
#endif
#ifndef VB_DEM_MAX_TRIES
#define VB_DEM_MAX_TRIES 100000L /* horizontal positions tried per particle before VB_ERR_PLACEMENT_FAILED */
#endif
#if VB_MAX_STEPS < 100 || VB_MAX_STEPS > 100000000
#error "VB_MAX_STEPS must lie in [100, 1e8] (a profile holds up to VB_MAX_STEPS nodes, counted in an int)"
#endif
#if VB_MAX_SHOTS < 1 || VB_MAX_SHOTS > 2000000000
#error "VB_MAX_SHOTS must lie in [1, 2e9]"
#endif
#if VB_MAX_RHS < 1 || VB_MAX_RHS > 2000000000
#error "VB_MAX_RHS must lie in [1, 2e9] (counted in a long, 32 bits on some platforms)"
#endif
#if VB_DEM_MAX_TRIES < 1 || VB_DEM_MAX_TRIES > 2000000000
#error "VB_DEM_MAX_TRIES must lie in [1, 2e9]"
#endif

#ifdef VIBROBED_STATIC
#if defined(__GNUC__) || defined(__clang__)
#define VB_API static __attribute__((unused)) /* a private copy need not use every function */
#else
#define VB_API static
#endif
#else
#define VB_API extern
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ================================================================================================
   STATUS CODES
   One list yields the enum, the short name (used as "status" in the CLI's JSON) and the message.
   Numbers are frozen: new codes are appended.
   ================================================================================================ */
#define VB_STATUS_LIST(X)                                                                                   \
    X(VB_OK, 0, "ok", "success")                                                                            \
    X(VB_ERR_INVALID_ARGUMENT, -1, "invalid_argument",                                                      \
      "an input is out of range or not finite, or so large that a result overflows (vb_params_problem names " \
      "the field and its range)")                                                                           \
    X(VB_ERR_NOT_FLUIDIZED, -2, "not_fluidized",                                                            \
      "the base cannot fluidize this bed: its energy input is not positive where the bed needs it (or its "  \
      "peak acceleration does not exceed g)")                                                               \
    X(VB_ERR_TOO_DENSE, -3, "too_dense",                                                                    \
      "no solution with eta0 < 1/4: the cell holds fewer grains than N in this model")                     \
    X(VB_ERR_NO_CONVERGENCE, -4, "no_convergence", "the shooting iteration did not converge")             \
    X(VB_ERR_PROFILE_CAPACITY, -5, "profile_capacity",                                                      \
      "the caller's profile buffer has too few nodes for the final shot")                                   \
    X(VB_ERR_STEP_TOO_SMALL, -6, "step_too_small", "the integrator's step size fell below round-off")       \
    X(VB_ERR_TOO_MANY_STEPS, -7, "too_many_steps", "the integrator exceeded its step limit")               \
    X(VB_ERR_NONFINITE, -8, "nonfinite", "a non-finite value (NaN or infinity) appeared")                  \
    X(VB_ERR_NO_SIGN_CHANGE, -9, "no_sign_change", "the root bracket has no sign change")                  \
    X(VB_ERR_MAX_ITERATIONS, -10, "max_iterations", "the root finder hit its iteration limit")             \
    X(VB_ERR_ILL_POSED, -11, "ill_posed",                                                                   \
      "the chosen heat-flux law is ill-posed here: its conductivity k(eta) is not positive for some "       \
      "0 <= eta < 1/4 (Brey, and Garzo-Dufty with Carnahan-Starling: e < ~0.19; Garzo-Dufty with the "     \
      "ideal gas: e < ~0.41)")                                                                              \
    X(VB_ERR_OUT_OF_DOMAIN, -12, "out_of_domain", "a point outside the profile's range [0, z_top]")           \
    X(VB_ERR_NO_STEADY_STATE, -13, "no_steady_state",                                                       \
      "no steady state: the base feeds more energy than the bed dissipates at any temperature (nothing "      \
      "dissipates, e = e_w = 1, or the hot bed is collisionless under a Knudsen top with elastic walls)")       \
    X(VB_ERR_TARGET_OUT_OF_REACH, -14, "target_out_of_reach",                                                 \
      "the target z_m* or T_m* is not reached for V* in [1e-3, 1e3]: below the densest fluidized bed, or "    \
      "above the largest value in that range")                                                                \
    X(VB_ERR_PLACEMENT_FAILED, -15, "placement_failed",                                                       \
      "no overlap-free position found for a particle (the bed is too dense for random placement)")           \
    X(VB_ERR_WORK_LIMIT, -16, "work_limit",                                                                 \
      "the solve reached its work limit (VB_MAX_SHOTS shots or VB_MAX_RHS right-hand sides) unconverged")  \
    X(VB_ERR_KNUDSEN_GAP, -17, "knudsen_gap",                                                               \
      "no solution found: with a Knudsen top, N(eta0) jumps where the Knudsen transition enters the bed (at " \
      "the base, or at z_top); the search ended at such a jump with N inside it, and found no other branch")  \
    X(VB_ERR_NO_PROFILE, -18, "no_profile",                                                                  \
      "the profile holds no solution: it was never filled, or the solve that used it failed")                 \
    X(VB_ERR_COMPILED_OUT, -19, "compiled_out",                                                                \
      "the feature was compiled out of this build (VB_NO_SINE: the sinusoidal base)")

typedef enum vb_status {
#define VB__STATUS_ENUM(name, value, shortname, message) name = value,
    VB_STATUS_LIST(VB__STATUS_ENUM)
#undef VB__STATUS_ENUM
#define VB__STATUS_ONE(name, value, shortname, message) -1
    VB_STATUS_END_ = 0 VB_STATUS_LIST(VB__STATUS_ONE) /* one below the last code: codes run 0, -1, ... */
#undef VB__STATUS_ONE
} vb_status;

VB_API const char *vb_status_string(int status); /* readable message; never NULL */
VB_API const char *vb_status_name(int status);   /* short name such as "too_dense"; never NULL */

/* ================================================================================================
   WARNINGS: bits of vb_result.warnings. A result with a warning is a solution of the model, but one that
   depends on something more than its stated error says (each message says what). Bits are frozen.
   ================================================================================================ */
#define VB_WARNING_LIST(X)                                                                                  \
    X(VB_WARN_TOP_TRUNCATION, 1, "top_truncation",                                                          \
      "the top at z_top holds a share of the bed's weight that changes z_m*, T_m* by more than the rest "     \
      "of the error budget: the open cell (z_top = VB_ZTOP_OPEN) or the real lid height gives the "          \
      "physical answer; trunc_zm, trunc_Tm estimate the change and err_zm, err_Tm include it")               \
    X(VB_WARN_TOP_UNCONVERGED, 2, "top_unconverged",                                                        \
      "the open cell has no limit here: with Brey's heat flux and e below about 0.67 the temperature rises "  \
      "so fast high up that the dilute tail's dissipation (or z_m*) does not converge, and the answer "       \
      "depends on where the bed is cut off; a Knudsen top (section 5 of the paper) or a lid is the "         \
      "physical cure; err_zm, err_Tm count only what the tail estimate adds")                                \
    X(VB_WARN_KNUDSEN, 4, "knudsen",                                                                        \
      "most of the bed is collisionless: half or more of its grains lie above the height where the vertical " \
      "Knudsen number Kn_v = sqrt(pi)/(24 eta T*) of the paper's section 5 reaches 1, where a grain turns "   \
      "under gravity before it meets another, which no hydrodynamic closure describes; a Knudsen top "      \
      "(--top knudsen-v or knudsen-r) treats that part as ballistic, and where the base itself is "          \
      "collisionless (kn_v_base >= 1, or a Knudsen top from the base up) no continuum model is right; or "  \
      "radially: even the densest layer's grains cross the cell between collisions (Kn_r = sqrt(pi)/(24 eta " \
      "R*) >= 1 at eta_max), which no top of the model describes")                                           \
    X(VB_WARN_DENSE_LAYER, 8, "dense_layer",                                                                \
      "the densest layer is beyond the closures' range: at eta_max >= VB_DENSE_ETA (0.2245) the wall factor " \
      "chi (2.23) exceeds twice the contact density of hard spheres at a wall (the Carnahan-Starling "        \
      "factor Z), so the wall loss there, and the bed's capacity, follow chi's pole at eta = 1/4 rather than " \
      "the physics")                                                                                         \
    X(VB_WARN_IMPLAUSIBLE_INPUT, 16, "implausible_input",                                                   \
      "the physical inputs look mistyped or beyond any real vibrated bed (vb_physical_assess says which and " \
      "why: a bead size, a cell, a shaking no vibrator reaches, or a bed taller than any container)")

enum {
#define VB__WARN_ENUM(name, bit, shortname, message) name = bit,
    VB_WARNING_LIST(VB__WARN_ENUM)
#undef VB__WARN_ENUM
#define VB__WARN_ONE(name, bit, shortname, message) +1
    VB_WARN_COUNT_ = 0 VB_WARNING_LIST(VB__WARN_ONE) /* number of warning bits */
#undef VB__WARN_ONE
};
VB_API const char *vb_warning_name(int bit);   /* short name of one warning bit ("top_truncation"); NULL if unknown */
VB_API const char *vb_warning_string(int bit); /* its readable message; NULL if unknown */
VB_API const char *vb_version(void);             /* VB_VERSION_STRING of the implementation */

/* ================================================================================================
   MODEL CHOICES
   ================================================================================================ */
/* Each family of laws is one list, X(ENUM, value, "name", "what it is"), in the style of the status list:
   the enum, its count and the names (vb_choice_name, vb_choice_parse: the CLI's words) all come from it,
   and the implementation's dispatch from a second list of the same rows (VB__FLUX_IMPL, VB__INPUT_IMPL,
   VB__EOS_IMPL, VB__WALL_IMPL).
   An unknown value is an error (vb_params_problem), never a fallback to another law. */
#define VB_FLUX_LAW_LIST(X)                                                                                      \
    X(VB_FLUX_BREY, 0, "brey", "(2.9)-(2.17): J = -kappa dT/dz - mu d eta/dz (the paper's choice)")               \
    X(VB_FLUX_JENKINS, 1, "jenkins", "(2.18): Fourier with excluded-volume conductivity")                         \
    X(VB_FLUX_FOURIER, 2, "fourier", "(2.8) Kay-Nedderman with the Enskog collision rate including g0")           \
    X(VB_FLUX_FOURIER_NOG0, 3, "fourier-nog0", "(2.8) with the dilute collision rate (g0 = 1)")                   \
    X(VB_FLUX_GARZO_DUFTY, 4, "garzo-dufty", "Garzo-Dufty: Enskog transport of denser grains, Brey's when dilute")

#define VB_ENERGY_INPUT_LIST(X)                                                                                  \
    X(VB_INPUT_WARR_HUNTLEY, 0, "wh", "triangular base velocity +-V, exact (the paper's choice)")                 \
    X(VB_INPUT_RICHMAN, 1, "richman", "flat frictionless Gaussian-velocity boundary")                             \
    X(VB_INPUT_KUMARAN, 2, "kumaran", "16 T* V*^2: no base restitution, never extracts energy")                   \
    X(VB_INPUT_WH_TABLE, 3, "wh-table", "Warr-Huntley from vb_params.ie_table (kind VB_IE_WARR_HUNTLEY, same e_b)") \
    X(VB_INPUT_SINE, 4, "sine", "the sinusoidal base from vb_params.ie_table (kind VB_IE_SINE, same e_b)")

#define VB_TOP_LIST(X)                                                                                           \
    X(VB_TOP_HYDRO, 0, "hydro", "J = 0 imposed at z_top (the paper's basic model)")                               \
    X(VB_TOP_KNUDSEN_V, 1, "knudsen-v", "section 5: Knudsen above eta < eta_v = sqrt(pi)/(24 T*) (5.1)")          \
    X(VB_TOP_KNUDSEN_R, 2, "knudsen-r", "section 5: Knudsen above eta < eta_r = sqrt(pi)/(24 R*) (5.2)")

#define VB_EOS_LIST(X)                                                                                           \
    X(VB_EOS_CARNAHAN_STARLING, 0, "cs", "Carnahan-Starling (2.3)")                                               \
    X(VB_EOS_IDEAL, 1, "ideal", "ideal gas (2.2)")

/* The side wall's loss law, per unit wall area a coefficient times eta T*^(3/2) times a pair-correlation factor
   (docs/model.md section 3.5 derives each in the model's units); the 1-D model takes 2/R* of it per unit volume. */
#define VB_WALL_LOSS_LIST(X)                                                                                     \
    X(VB_WALL_PAPER, 0, "paper", "(2.22) as printed: 3 chi (1 - e_w^2)/(2 pi)^(3/2) (the paper's choice)")        \
    X(VB_WALL_KINETIC, 1, "kinetic", "the kinetic count of a Maxwellian's impacts on a flat wall at rest: 4 x (2.22)") \
    X(VB_WALL_JENKINS_LOUGE, 2, "jenkins-louge",                                                                 \
      "Jenkins & Louge (1997), flat frictionless wall: (9 sqrt(3)/(4 pi)) p* (1 - e_w), p* = 1 + 2 (1 + e) eta g0")  \
    X(VB_WALL_JOHNSON_JACKSON, 3, "johnson-jackson",                                                             \
      "Johnson & Jackson (1987): (3 sqrt(3)/(2 phi_max)) g0 (1 - e_w^2), phi_max = VB_JJ_PHI_MAX, no slip")

#define VB__CHOICE_ENUM(name, value, word, what) name = value,
#define VB__CHOICE_ONE(name, value, word, what) +1
typedef enum vb_flux_law {
    VB_FLUX_LAW_LIST(VB__CHOICE_ENUM)
    VB_FLUX_COUNT = 0 VB_FLUX_LAW_LIST(VB__CHOICE_ONE) /* the number of laws (not a law) */
} vb_flux_law;
typedef enum vb_energy_input {
    VB_ENERGY_INPUT_LIST(VB__CHOICE_ENUM)
    VB_INPUT_COUNT = 0 VB_ENERGY_INPUT_LIST(VB__CHOICE_ONE) /* the number of inputs (not an input) */
} vb_energy_input;
typedef enum vb_top {
    VB_TOP_LIST(VB__CHOICE_ENUM)
    VB_TOP_COUNT = 0 VB_TOP_LIST(VB__CHOICE_ONE) /* the number of boundaries (not a boundary) */
} vb_top;
typedef enum vb_eos {
    VB_EOS_LIST(VB__CHOICE_ENUM)
    VB_EOS_COUNT = 0 VB_EOS_LIST(VB__CHOICE_ONE) /* the number of equations of state (not one) */
} vb_eos;
typedef enum vb_wall_loss {
    VB_WALL_LOSS_LIST(VB__CHOICE_ENUM)
    VB_WALL_LOSS_COUNT = 0 VB_WALL_LOSS_LIST(VB__CHOICE_ONE) /* the number of wall laws (not a law) */
} vb_wall_loss;

/* ================================================================================================
   CLOSURES (section 2 of the paper). All in the dimensionless units above. Pure functions, no checks:
   callers keep 0 <= eta < 1/4, T* > 0.
   ================================================================================================ */
/* The force balance (2.4) written as eta' = -(eta/T*) [psi(eta) + phi(eta) T*']. dpsi, dphi: d/d eta. */
typedef struct vb_eos_terms {
    double psi, phi, dpsi, dphi;
} vb_eos_terms;
VB_API vb_eos_terms vb_eos_force_balance(vb_eos eos, double eta);
VB_API double vb_deta_dz(vb_eos eos, double eta, double T, double dTdz); /* (2.4) */

VB_API double vb_g0(double eta);  /* pair distribution at contact (2.20), Jenkins & Savage */
VB_API double vb_chi(double eta); /* wall-collision enhancement (2.23), Pasquarell & Ackermann */

/* Brey's coefficients (2.13)-(2.17) as functions of the grain-grain restitution e. */
VB_API double vb_brey_c(double e);          /* (2.15) */
VB_API double vb_brey_zeta(double e);       /* (2.16) */
VB_API double vb_brey_nu(double e);         /* (2.17) */
VB_API double vb_brey_kappa_star(double e); /* (2.13), -> 1 as e -> 1 */
VB_API double vb_brey_mu_star(double e);    /* (2.14), -> 0 as e -> 1 */

/* Garzo & Dufty's Enskog transport for moderately dense inelastic spheres, Phys. Rev. E 59, 5895 (1999), first
   Sonine approximation, with the contact value chi = vb_g0(eta): J* = -c sqrt(T*) [kappa* T*' + mu* T* eta'/eta]
   with Brey's c = 75/(64 sqrt(pi)). At eta = 0 they are Brey's (2.13)-(2.16); docs/model.md section 3.6. */
VB_API double vb_gd_zeta_star(double eta, double e);  /* cooling rate zeta0* = g0 vb_brey_zeta(e), with (1 + 3c/32) */
VB_API double vb_gd_kappa_star(double eta, double e); /* conductivity kappa*(eta, e) */
VB_API double vb_gd_mu_star(double eta, double e);    /* density-gradient coefficient mu*(eta, e), 0 at e = 1 */

/* Jenkins' conductivity bracket [5/(24 G) + 1 + (6/5)(1 + 32/(9 pi)) G], G = eta g0(eta) (2.18)-(2.19). */
VB_API double vb_jenkins_bracket(double eta);

/* Enskog single-particle collision rate zeta* = 24 eta g0 sqrt(T* /pi), in sqrt(g/d); with_g0 = 0 drops g0. */
VB_API double vb_enskog_collision_rate(double eta, double T, int with_g0);

/* Conductivities: -J* = kappa* T*' (+ mu-term for Brey), in units m (g d)^(3/2)/d^3 per unit T*' . */
VB_API double vb_fourier_conductivity(double eta, double T, int with_g0); /* (2.8) with zeta above */
VB_API double vb_brey_conductivity0(double T);                          /* kappa0 of (2.12) */

/* Dissipation rates per unit volume (2.21), units m (g d)^(3/2)/d^4, and per unit wall area (2.22), units
   m (g d)^(3/2)/d^3. */
VB_API double vb_gamma_gg(double eta, double T, double e);
VB_API double vb_gamma_gw(double eta, double T, double e_w); /* (2.22) as printed: the wall law VB_WALL_PAPER */
/* A wall law's loss per unit volume: 2/R* times its loss per unit wall area (paper: (2/R*) vb_gamma_gw; e: p*). */
VB_API double vb_wall_loss_eval(vb_wall_loss law, double eta, double T, double e, double e_w, double R);
#define VB_JJ_PHI_MAX 0.64 /* Johnson-Jackson's maximum packing (random close packing); its specularity multiplies
                              the square of a mean slip velocity, which this model does not have */

/* Dimensionless upward energy flux J* for a law and EOS at (eta, T*, T*'); e enters through Brey's and
   Garzo-Dufty's coefficients only. */
VB_API double vb_energy_flux(vb_flux_law law, vb_eos eos, double e, double eta, double T, double dTdz);

/* Where the model applies (docs/model.md section 11). Section 5's criteria as Knudsen numbers: the mean free
   time with the dilute collision rate, sqrt(pi)/(24 eta sqrt(T*)), against the time gravity takes to turn a
   grain, sqrt(T*) (vertical, (5.1)), or to cross the cell, R* / sqrt(T*) (radial, (5.2)). Above 1 a grain flies
   on its ballistic arc (or across the cell) before it meets another. */
VB_API double vb_knudsen_v(double eta, double T); /* sqrt(pi)/(24 eta T*) = eta_v/eta of (5.1) */
VB_API double vb_knudsen_r(double eta, double R); /* sqrt(pi)/(24 eta R*) = eta_r/eta of (5.2) */
VB_API double vb_mean_free_path(double eta);      /* Enskog's 1/(6 sqrt(2) eta g0(eta)), in grain diameters */
/* The energy flux J* into a flat wall at rest (a lid) from a Maxwellian layer (eta, T*) below it, restitution
   e_lid: 12 eta chi(eta) (1 - e_lid^2) T*^(3/2) / (2 pi)^(3/2), the base's input (3.1) at zero base velocity
   (I_e* = -4 (1 - e_lid^2) T*^2). */
VB_API double vb_lid_loss(double eta, double T, double e_lid);

#define VB_KNUDSEN_SHARE 0.5 /* VB_WARN_KNUDSEN: at least this share of the grains above the height where Kn_v = 1 */
#define VB_DENSE_ETA 0.2246  /* VB_WARN_DENSE_LAYER: chi(eta) = 2 Z(eta) here (chi twice the contact value) */

/* ================================================================================================
   ENERGY INPUT AT THE BASE (section 3)
   I_e* = 2 integral_0^inf c exp(-c^2/(2 T*)) <Delta v^2>(c) dc (the normalisation of docs/model.md), so that the
   base flux is J0* = 3 eta0 chi(eta0) I_e* / ((2 pi)^(3/2) sqrt(T0*))  (3.1).
   ================================================================================================ */
/* Mean change of v^2 for a grain arriving at speed c on the triangular (+-V) base, restitution e_b. */
VB_API double vb_wh_delta_v2(double c, double V, double e_b);
VB_API double vb_ie_warr_huntley(double T, double V, double e_b); /* exact closed form (erf, exp) */
VB_API double vb_ie_richman(double T, double V, double e_b);
VB_API double vb_ie_kumaran(double T, double V);
/* Checked dispatcher: T > 0, V >= 0, e_b in (0, 1], all finite, else VB_ERR_INVALID_ARGUMENT; so too when
   I_e* overflows (T*, V* beyond ~1e150: out of range like any input the result cannot hold). *ie = 0 then. */
VB_API int vb_energy_input_eval(vb_energy_input input, double T, double V, double e_b, double *ie);
VB_API double vb_base_flux(double eta0, double T0, double ie); /* J0* of (3.1) */

/* ------------------------------------------------------------------------------------------------
   THE SINUSOIDAL BASE, position A0 sin(omega t), in Warr-Huntley's high-frequency limit (random impact
   phase weighted by the approach speed, no gravity during the encounter, every repeated impact followed;
   a chain that collapses onto the accelerating base rides it and leaves where the base starts to
   decelerate, with the base's peak velocity A0 omega). V is the rms velocity A0 omega/sqrt(2), as for
   --V everywhere. Derivation: docs/sine_base.md. Cut out by VB_NO_SINE (tables of kind VB_IE_SINE are then
   refused with VB_ERR_COMPILED_OUT).
   ------------------------------------------------------------------------------------------------ */
#ifndef VB_NO_SINE
/* Final upward speed of a grain that arrives at speed c and first meets the base at base phase `phase`
   (base position A0 sin(phase)); *n_impacts (may be NULL) gets the number of impacts, -1 for a collapse. */
VB_API double vb_sine_exit_speed(double c, double V, double e_b, double phase, int *n_impacts);
/* <Delta v^2>(c) on the sinusoidal base: deterministic quadrature over the first-contact phase
   (relative accuracy ~1e-10 typically; 0.1-60 ms per call; closed form for c >= (2+e_b) sqrt(2) V/e_b). */
VB_API double vb_sine_delta_v2(double c, double V, double e_b);
/* I_e* of the sinusoidal base by the fixed rule of VB_SINE_RULE (D below c = U/4 from a checked interpolant
   through 24 phase quadratures, one quadrature per node above: ~600 calls of vb_sine_delta_v2's core for
   e_b = 0.91, more for small e_b). Use a vb_ie_table of kind VB_IE_SINE for anything repeated. */
VB_API double vb_ie_sine(double T, double V, double e_b);
/* Costs, measured (AMD EPYC, gcc -O2): vb_ie_sine and a sine table's build 0.5 s (e_b 1), 1.3 s (0.91),
   up to 4.3 s (e_b 0.3-0.6: the most impact chains); NaN at once outside T > 0, V >= 0, e_b in (0, 1]. */
#endif /* VB_NO_SINE */

/* ------------------------------------------------------------------------------------------------
   TABULATED ENERGY INPUT. G(theta) = I_e*(theta V^2, V) / V^4 for one e_b, as piecewise Chebyshev series
   in ln theta over theta in [VB_IE_TABLE_THETA_LO, VB_IE_TABLE_THETA_HI] = [1e-12, 1e9]. That domain holds
   every base temperature the solver tries: T0* in [1e-9 T_crit, T_crit] with T_crit/V*^2 between ~1
   (e_b -> 0) and 1e9 (e_b = 1 - 2e-9); for e_b = 1 (no T_crit) the solver's [1e-3, 1e6] max(V*^2, 1)
   is inside for V* >= 0.032. Outside the domain a lookup is never extrapolated: WH uses its closed form; the
   sine its rule in closed form (above: eight moments of the rule, the integrand's Gaussian expanded; below:
   its interpolant of D at slow arrivals, a 32-point quadrature), equal to vb_ie_sine to ~1e-15 and ~1e-5 s
   each, so a lookup anywhere costs microseconds (for e_b < 2.8e-4 the moments reach only from 20 x_tail^2
   on, x_tail = (2 + e_b)/e_b, and the rule itself is evaluated between: no solve looks there).
   What is interpolated is G/sigma with sigma(theta) a smooth positive scale with G's asymptotes
   (WH: 2(1+e)^2 theta + 4(1-e^2) theta^2; sine: 4 pi^(3/2)(1+e)^2 theta^(3/2)/(1+sqrt theta) + 4(1-e^2) theta^2),
   so the error is relative: err = |table - exact| / max(|exact|, sigma/10), i.e. relative to I_e* itself
   except within the zero crossing near T_crit, where |I_e*| < sigma/10 and the error is bounded relative to
   sigma/10 instead. Measured at build (max_err) and in the test: WH <= 3e-12; sine 2e-12 against its rule
   (the sine's max_err also holds the measured deviation of the rule's interpolated D below x = 1/4, ~1e-12).
   Fixed-size struct (VB_IE_TABLE_PIECES x VB_IE_TABLE_NCOEF doubles and 28 more, 7.6 KiB); built once, then read-only:
   any number of threads may share one table.
   ------------------------------------------------------------------------------------------------ */
typedef enum vb_ie_kind {
    VB_IE_WARR_HUNTLEY = 0, /* triangular base +-V (vb_ie_warr_huntley) */
    VB_IE_SINE = 1          /* sinusoidal base of rms velocity V (vb_ie_sine) */
} vb_ie_kind;

#define VB_IE_TABLE_THETA_LO 1e-12
#define VB_IE_TABLE_THETA_HI 1e9
#define VB_IE_TABLE_PIECES 48 /* equal pieces in ln theta, width ~1.01 */
#define VB_IE_TABLE_NCOEF 19  /* Chebyshev coefficients per piece (degree 18) */
#define VB_IE_TABLE_NEAR 20   /* the sine's interpolant of D(x)/x below x = 1/4 (for theta below the domain) */
#define VB_IE_TABLE_FAR 8     /* the sine's moments of D (for theta above the domain) */

typedef struct vb_ie_table {
    int kind;          /* vb_ie_kind */
    double e_b;        /* base restitution it was built for */
    double u_lo, inv_du; /* ln theta of the domain's start, pieces per unit ln theta */
    double theta_crit; /* G(theta) > 0 below it, < 0 above (HUGE_VAL for e_b = 1: never changes sign) */
    double max_err;    /* worst err (see above) over 8 off-node points per piece, measured at build */
    double build_s;    /* not set by the library (no clock): callers may store a build time here */
    double coef[VB_IE_TABLE_PIECES][VB_IE_TABLE_NCOEF];
    /* the sine beyond the domain, in closed form from its rule (zero for WH, whose exact form is cheap) */
    double far_m[VB_IE_TABLE_FAR];    /* moments sum wx x^(2k+1) D(x) of the rule below x_tail, k = 0..7 */
    double near_c[VB_IE_TABLE_NEAR];  /* Chebyshev coefficients of the rule's D(x)/x in sqrt(x) below x = 1/4 */
    int near_ok;                      /* 1: near_c passed its check against the phase quadrature */
} vb_ie_table;

/* Build the table for kind and e_b in (0, 1]. VB_OK, or VB_ERR_INVALID_ARGUMENT (NULL, bad kind, e_b).
   WH is a closed form; the sine runs the phase quadrature of vb_sine_delta_v2 at the rule's nodes above
   x = 1/4 (~600 for e_b = 0.91) and 24 times below: its cost is set by the collapse band. */
VB_API int vb_ie_table_init(vb_ie_table *t, vb_ie_kind kind, double e_b);
/* I_e*(T, V) from the table; T > 0, V >= 0. Outside the domain: the closed forms above (never the table
   extrapolated). */
VB_API double vb_ie_table_eval(const vb_ie_table *t, double T, double V);
/* G(theta) = I_e*(theta, 1) from the table (the closed forms outside the domain). */
VB_API double vb_ie_table_G(const vb_ie_table *t, double theta);
/* T* where the tabulated input changes sign at base velocity V: theta_crit V^2 (HUGE_VAL if none). */
VB_API double vb_ie_table_critical_T(const vb_ie_table *t, double V);
/* VB_OK when t passes every check a table read from a file can get cheaply: kind, e_b, grid, finite bounded
   coefficients and moments, max_err, the sign change, the pieces continuous with each other and with the
   closed forms at the domain's ends, and WH against its closed form at every piece's ends and middle; else
   VB_ERR_INVALID_ARGUMENT. A table that passes cannot make a lookup undefined or infinite, and damage is
   caught; a sine table altered on purpose inside a piece can pass (only a rebuild would tell): trust a
   file by who can write it. ~20 us. */
VB_API int vb_ie_table_check(const vb_ie_table *t);

/* ================================================================================================
   BRENT'S METHOD (own implementation of Brent's zeroin idea)
   ================================================================================================ */
/* Scalar function: return its value; set *fail to a vb_status (non-zero) if it cannot be evaluated. */
typedef double (*vb_scalar_fn)(void *user, double x, int *fail);
typedef struct vb_root {
    int status;         /* VB_OK, VB_ERR_NO_SIGN_CHANGE, VB_ERR_NONFINITE, VB_ERR_MAX_ITERATIONS, or f's */
    double x, fx;       /* best estimate and its value */
    double a, fa, b, fb; /* final bracket (for no-sign-change: the endpoints given) */
    int iterations;     /* function evaluations made by the root finder */
} vb_root;
/* Find x in [a, b] with f(x) = 0. fa, fb: known end values, or NULL to evaluate them. Stops when the
   bracket is below 4 eps |x| + xtol, when |f| <= ftol, or once max_iter evaluations (counting those of the
   end points) have been made. a, b, xtol, ftol must be finite (else VB_ERR_INVALID_ARGUMENT). */
VB_API int vb_brent(vb_scalar_fn f, void *user, double a, double b, const double *fa, const double *fb,
                    double xtol, double ftol, int max_iter, vb_root *out);

/* ================================================================================================
   DORMAND-PRINCE INTEGRATORS: the 5(4) pair (Hairer's DOPRI5 scheme) and the 8(5,3) pair (Hairer's DOP853
   scheme), own code. One problem, options, report and dense-output type for both. Fixed-size state, no
   allocation.
   ================================================================================================ */
#define VB_ODE_MAX_DIM 8
#define VB_ODE_MAX_EVENTS 4

/* Right-hand side: return 0, or non-zero to reject the step (e.g. a stage left the domain). */
typedef int (*vb_ode_rhs_fn)(void *user, double t, const double *y, double *dydt);
/* Event functions: fill g[0..n_events-1]. An event fires when g[i] crosses zero in direction dir[i]
   (+1 upward, -1 downward, 0 either). Values exactly zero at the initial time do not fire. */
typedef void (*vb_ode_event_fn)(void *user, double t, const double *y, double *g);

/* One accepted step's dense output, with s = theta = (t - step.t)/step.h and s' = 1 - s:
     y = c0 + s (c1 + s'(c2 + s (c3 + s'(c4 + s (c5 + s'(c6 + s c7))))))
   degree 4 (vb_dopri5: c5 = c6 = c7 = 0, Hairer's quartic) or 7 (vb_dop853). c0..c3 are the cubic Hermite
   interpolant of the step's end values and slopes in either case. */
typedef struct vb_dense_step {
    double t, h;
    int degree;
    double c[8][VB_ODE_MAX_DIM];
} vb_dense_step;
/* Called after each accepted step; return 0 to go on, a vb_status to stop with it. */
typedef int (*vb_ode_step_fn)(void *user, const vb_dense_step *step, int dim);

typedef struct vb_ode_problem {
    int dim;
    vb_ode_rhs_fn rhs;
    void *user;
    int n_events;                       /* 0..VB_ODE_MAX_EVENTS; all events are terminal */
    vb_ode_event_fn events;
    int event_dir[VB_ODE_MAX_EVENTS];
    vb_ode_step_fn on_step;             /* may be NULL */
    /* may be NULL (then on_step always gets the full dense output): asked before on_step with the step's
       cubic Hermite part only (c[0..3]; c[4..7] zero), nonzero when on_step needs the full output this step;
       where it and the events do not, vb_dop853 saves the three stages that output costs */
    int (*on_step_needs)(void *user, const vb_dense_step *step);
} vb_ode_problem;

typedef struct vb_ode_options {
    double rtol;                    /* relative tolerance (> 0) */
    double atol[VB_ODE_MAX_DIM];    /* absolute tolerance per component (>= 0) */
    double h0;                      /* initial step, 0 = automatic (HINIT-style estimate); finite */
    double hmax;                    /* 0 = t1 - t0; finite (a NaN or infinite rtol, atol, h0, hmax, t0 or t1:
                                       VB_ERR_INVALID_ARGUMENT) */
    long max_steps;                 /* 0 = VB_MAX_STEPS */
} vb_ode_options;

typedef struct vb_ode_report {
    int status;        /* VB_OK, or VB_ERR_STEP_TOO_SMALL / TOO_MANY_STEPS / NONFINITE / a callback status */
    int event;         /* index of the event that stopped integration, -1 if none */
    double t;          /* where integration stopped (t1, the event, or the failure point) */
    double h;          /* last step size tried */
    double err;        /* last error estimate (scaled RMS) */
    long n_rhs, n_steps, n_rejected;
    long n_dense;      /* accepted steps whose dense output took stages of its own (vb_dop853's degree 7) */
} vb_ode_report;

/* Integrate y' = f(t, y) from t0 to t1 (> t0); y holds y(t0) on entry and y(t) on exit. */
VB_API int vb_dopri5(const vb_ode_problem *prob, double t0, double t1, double *y, const vb_ode_options *opt,
                     vb_ode_report *rep);
/* The same with the 8th-order pair: vb_dopri5's contract (statuses, events, on_step, report). 12 RHS per
   accepted step, 11 per rejected one, and 3 more per step whose degree-7 dense output is computed (n_dense):
   every accepted step with an on_step callback and no on_step_needs; with events only, or on_step_needs, the
   steps the events or the callback need it on (the others get its cubic Hermite part, results unchanged).
   Cheaper than vb_dopri5 at tight tolerances. */
VB_API int vb_dop853(const vb_ode_problem *prob, double t0, double t1, double *y, const vb_ode_options *opt,
                     vb_ode_report *rep);
/* Evaluate a dense-output step at t (any t, meaningful within [step->t, step->t + step->h]). */
VB_API double vb_dense_eval(const vb_dense_step *step, int component, double t);

/* ================================================================================================
   THE BED MODEL
   ================================================================================================ */
/* Near its capacity a bed can have two solutions: the looser one vb_solve returns (see vb_branch) and a
   denser one whose inverted layer nears eta = 1/4. Looking for the other one means following the curve of
   solutions past the fold (typically 100-200 shots, mostly at rtol 1e-5: ten solves), so it is asked for.
   Only dense beds can have one: of 279 second solutions found on 1173 random dense beds (two samples), the
   smallest eta_max of the solution returned was 0.1136, and none was found below VB_SECOND_CHECK_ETA. */
#define VB_SECOND_CHECK_ETA 0.11 /* below this densest layer no second solution has been seen */
typedef enum vb_second_check {
    VB_SECOND_AUTO = 0,   /* no search; one met on the way is reported (a cold start past the fold, climbed
                             back from), and vb_result.second_possible says eta_max >= VB_SECOND_CHECK_ETA */
    VB_SECOND_ALWAYS = 1, /* follow the curve past the fold from every solution (dilute beds: a long way) */
    VB_SECOND_NEVER = -1  /* neither: the cheapest solve */
} vb_second_check;

/* Which of two solutions vb_solve returns (near its capacity a bed can have two, on either side of the fold
   of the curve of solutions; docs/model.md section 7). */
#define VB_BRANCH_LIST(X)                                                                                        \
    X(VB_BRANCH_LOOSE, 0, "loose", "the looser one (default): the state met first when grains are added to a dilute bed") \
    X(VB_BRANCH_DENSE, 1, "dense", "the denser one past the fold, whose inverted layer nears eta = 1/4, where it exists")
typedef enum vb_branch {
    VB_BRANCH_LIST(VB__CHOICE_ENUM)
    VB_BRANCH_COUNT = 0 VB_BRANCH_LIST(VB__CHOICE_ONE) /* the number of branches (not a branch) */
} vb_branch;

/* The integrator of the shots. Both are Dormand-Prince pairs: 5(4) is the cheaper at coarse tolerances,
   8(5,3) at tight ones, held to the same accuracy (DOP853 runs at a quarter of rtol). */
#define VB_INTEGRATOR_LIST(X)                                                                                    \
    X(VB_INTEGRATOR_AUTO, 0, "auto", "DOP853 for shots at rtol <= 3e-7, DOPRI5 above (the default)")              \
    X(VB_INTEGRATOR_DOPRI5, 1, "dopri5", "DOPRI5 for every shot")                                                 \
    X(VB_INTEGRATOR_DOP853, 2, "dop853", "DOP853 for every shot")
typedef enum vb_integrator {
    VB_INTEGRATOR_LIST(VB__CHOICE_ENUM)
    VB_INTEGRATOR_COUNT = 0 VB_INTEGRATOR_LIST(VB__CHOICE_ONE) /* the number of choices (not one) */
} vb_integrator;

/* The bed's measurable inputs that a result can be differentiated by (vb_params.sensitivity, bit 1 << value)
   and a fit can adjust; the words are the CLI's option names. */
#define VB_PARAM_LIST(X)                                                                                         \
    X(VB_PARAM_V, 0, "V", "base velocity V* = V/sqrt(g d)")                                                        \
    X(VB_PARAM_N, 1, "N", "number of grains")                                                                     \
    X(VB_PARAM_R, 2, "R", "cell radius R* = R/d")                                                                 \
    X(VB_PARAM_E, 3, "e", "grain-grain restitution")                                                              \
    X(VB_PARAM_EW, 4, "ew", "grain-wall restitution")                                                             \
    X(VB_PARAM_EB, 5, "eb", "grain-base restitution")
typedef enum vb_param {
    VB_PARAM_LIST(VB__CHOICE_ENUM)
    VB_PARAM_COUNT = 0 VB_PARAM_LIST(VB__CHOICE_ONE) /* the number of parameters (not one) */
} vb_param;
#define VB_SENS_ALL ((1 << VB_PARAM_COUNT) - 1) /* vb_params.sensitivity: every parameter */

/* The families of choices above, for their names: vb_choice_name(VB_CHOICE_FLUX, VB_FLUX_BREY) is "brey". */
typedef enum vb_choice {
    VB_CHOICE_FLUX = 0,   /* vb_flux_law */
    VB_CHOICE_INPUT,      /* vb_energy_input */
    VB_CHOICE_EOS,        /* vb_eos */
    VB_CHOICE_TOP,        /* vb_top */
    VB_CHOICE_BRANCH,     /* vb_branch */
    VB_CHOICE_INTEGRATOR, /* vb_integrator */
    VB_CHOICE_WALL_LOSS,  /* vb_wall_loss */
    VB_CHOICE_PARAM,      /* vb_param */
    VB_CHOICE_COUNT       /* the number of families (not one) */
} vb_choice;
VB_API int vb_choice_count(vb_choice family);                   /* values in the family (0 if unknown) */
VB_API const char *vb_choice_name(vb_choice family, int value); /* its word ("fourier-nog0"); NULL if unknown */
VB_API const char *vb_choice_what(vb_choice family, int value); /* one line on what it is; NULL if unknown */
VB_API int vb_choice_parse(vb_choice family, const char *word); /* the value of a word (exact match), -1 if none */

typedef struct vb_params {
    double N;      /* number of grains (> 0) */
    double R;      /* cell radius R* = R/d (> 0.5) */
    double V;      /* base velocity V* = V/sqrt(g d) (> 0); sinusoidal bases: A0 omega/(sqrt(2) sqrt(g d)) */
    double e;      /* grain-grain restitution (0, 1] */
    double e_w;    /* grain-wall restitution (0, 1] */
    double e_b;    /* grain-base restitution (0, 1] */
    vb_flux_law flux;
    vb_energy_input input;
    const vb_ie_table *ie_table; /* VB_INPUT_WH_TABLE / VB_INPUT_SINE: a built table, shared read-only */
    vb_eos eos;
    double z_top;  /* the top: VB_ZTOP_OPEN (0, the default) for an open cell (J -> 0 as z* -> infinity,
                      solved to rtol), else the height where J = 0 is imposed: a lid (see lid), or the
                      paper's truncation of the open cell at VB_ZTOP_PAPER = 50 */
    double rtol;   /* relative tolerance of the whole solve; 0 = default 1e-8 */
    double guess_eta0, guess_T0; /* warm start: a previous solution's eta0 and T0* (both > 0), or 0 = cold */
    double guess_jac[2][2];      /* optional: that solution's jac (vb_result.jac); all 0 = unknown */
    double guess_V;              /* optional: the V* that solution was for (vb_result.V), 0 = unknown, and the */
    double guess_tangent[2];     /* solutions' tangent d ln eta0 / d ln V*, d ln T0 / d ln V* there (vb_result
                                    .tangent_V; 0, 0 = unknown): the start moves along it to this V* */
    double guess_curvature[2];   /* optional: that solution's curvature_V and cubic_V (0, 0 = unknown) and */
    double guess_cubic[2];       /* V_before (0 = none): the start moves along the polynomial through it and the */
    double guess_V_before[2];    /* solutions before it */
    double guess_zm;             /* optional: that solution's z_m*, where the shots note the state the regime
                                    diagnostics need (0: the solve finds it, a shot more when only one is made) */
    vb_top top;                  /* upper boundary: hydrodynamic (default) or a Knudsen cap (section 5) */
    vb_second_check second_check; /* look for a second, denser solution: auto (default), always or never */
    int lid;       /* 1: z_top is a real lid (the weight on it is physics); 0: z_top truncates an open cell,
                      and what that costs is part of err_zm, err_Tm (see vb_result.trunc_zm) */
    vb_branch branch; /* which of two solutions to return: the looser (default) or the denser */
    vb_integrator integrator; /* the shots' integrator: auto (default), DOPRI5 or DOP853 */
    double e_lid;  /* grain-lid restitution in (0, 1] (lid = 1): the lid takes vb_lid_loss of the flux reaching
                      it; 1 is an elastic lid (J = 0 there); 0 = the default, e_w (a lid is usually the side
                      wall's material) */
    vb_wall_loss wall_loss; /* the side wall's loss law: VB_WALL_PAPER (0, the default: (2.22) as printed), or
                               the kinetic count, Jenkins-Louge's or Johnson-Jackson's (VB_WALL_LOSS_LIST) */
    int sensitivity;  /* bits 1 << vb_param (VB_SENS_ALL: every one): the result's derivatives by those inputs
                         (vb_result.sens_*): four shots, then two per input (none for N); 0 = none (the default) */
} vb_params;

#define VB_ZTOP_OPEN 0.0   /* vb_params.z_top of an open cell */
#define VB_ZTOP_PAPER 50.0 /* the paper's "height sufficient to contain all important events" */

/* Named accuracy presets (they set rtol; the work-precision table in README states their errors). */
typedef enum vb_preset {
    VB_PRESET_DEFAULT = 0, /* rtol 1e-8 */
    VB_PRESET_FAST = 1,    /* rtol 1e-5 */
    VB_PRESET_PRECISE = 2, /* rtol 1e-11 */
    VB_PRESET_PAPER = 3    /* the paper's model: rtol 1e-8, J = 0 at z_top = 50 (truncation, not a lid) */
} vb_preset;
VB_API int vb_params_preset(vb_params *p, vb_preset preset);

/* The paper's experiment: N = 700, R* = 14, V* = 1.142, e = e_b = 0.91, e_w = 0.68, Brey, Warr-Huntley, CS,
   in an open cell (the paper cut it at z_top = 50: VB_PRESET_PAPER). */
VB_API vb_params vb_params_default(void);

/* Physical inputs (SI or any consistent units): sinusoidal base A0 sin(2 pi f t), mapped to the triangle
   by equal mean-square velocity V^2 = A0^2 omega^2 / 2 as in the paper. g = 0 means 9.81. */
typedef struct vb_physical {
    double d, N, R, freq, amp, g; /* grain diameter, grains, cell radius, base frequency and amplitude, gravity */
    double e, e_w, e_b;           /* restitutions: grain-grain, grain-wall, grain-base */
    double H;                     /* height of the cell's lid above the base; 0 = no lid (open cell) */
    double e_lid;                 /* grain-lid restitution with a lid (0 = e_w; vb_params.e_lid) */
} vb_physical;
/* The paper's experiment: d = 5 mm, N = 700, R = 70 mm, 50 Hz, A0 = 1.1385 mm (V* = 1.142), g = 9.81,
   e = e_b = 0.91, e_w = 0.68, no lid. */
VB_API vb_physical vb_physical_default(void);
/* Fill p->N, R, V, e, e_w, e_b from ph, and with a lid (H > 0) p->z_top = H/d - 1, p->lid = 1 and p->e_lid:
   z* = 0 is the centre of a grain resting on the base, so a grain touching the lid has its centre at
   z* = H/d - 1 (other fields of p untouched). VB_ERR_NOT_FLUIDIZED when the peak base acceleration A0 omega^2
   does not exceed g: a resting grain then never leaves the base. VB_ERR_INVALID_ARGUMENT for a lid at H <= d
   or a bead that does not fit the cell (R <= d/2). */
VB_API int vb_params_from_physical(const vb_physical *ph, vb_params *p);
/* The amplitude A0 of a sinusoidal base A0 sin(2 pi f t) with the same mean-square velocity as the
   triangle of V*: A0 = sqrt(2) V* sqrt(g d) / (2 pi f) (the inverse of vb_params_from_physical's map).
   g = 0 means 9.81. NaN unless V > 0, freq > 0, d > 0, g >= 0 (all finite), and where A0 overflows. Whether
   that base can fluidize the bed at all is A0 (2 pi f)^2 > g, as vb_params_from_physical checks. */
VB_API double vb_amplitude_from_V(double V, double freq, double d, double g);

/* Whether physical inputs describe a vibrated bed anyone builds (docs/model.md section 11). SI only: with g
   far from the Earth's (outside [0.1, 1000] m/s^2) the checks in metres are skipped. Returns vb_implausible
   bits (0: plausible); msg (may be NULL; cap bytes) gets a sentence naming the input that looks wrong, why,
   and the likely fix ("d = 2 m: ... did you mean d = 0.002?"). r (may be NULL) is the bed's solution: its
   height is checked too, and its warnings get VB_WARN_IMPLAUSIBLE_INPUT when a bit is set. A bead that does
   not fit its cell (VB_IMPLAUSIBLE_NO_FIT) is one the model cannot mean: vb_params_from_physical refuses it. */
struct vb_result; /* below, with vb_solve */
typedef enum vb_implausible {
    VB_IMPLAUSIBLE_NO_FIT = 1,  /* the bead does not fit: d >= 2 R, or a lid H at or below d */
    VB_IMPLAUSIBLE_BEAD = 2,    /* d outside [1e-5, 0.05] m: powders below, no bead above (mm typed as m?) */
    VB_IMPLAUSIBLE_CELL = 4,    /* R above 10 m, or a lid H above 100 m */
    VB_IMPLAUSIBLE_SHAKING = 8, /* a peak acceleration A0 omega^2 above 100 g, or A0 above 0.1 m */
    VB_IMPLAUSIBLE_HEIGHT = 16  /* the bed's centre of mass above 1 m, or above 100 cell radii */
} vb_implausible;
VB_API int vb_physical_assess(const vb_physical *ph, struct vb_result *r, char *msg, int cap);

/* Warm-start p from a previous solution of a nearby bed: copies its eta0, T0*, Jacobian, V* and tangent. A
   solve from such a start costs about 2-3 shots (see README); with a tangent (a solve that was itself warm, or
   had V* among its sensitivities) a small change of V* costs little more than the verifying shot.
   guess_eta0/guess_T0 alone work too, a little dearer. */
VB_API void vb_params_warm_start(vb_params *p, const struct vb_result *prev);
/* The field of p that parameter k is (&p->V for VB_PARAM_V, ...); NULL if k is not a vb_param. */
VB_API double *vb_param_field(vb_params *p, int k);
/* "all" or a comma list of the parameters' words ("V,ew", spaces allowed) as bits 1 << vb_param (for
   vb_params.sensitivity and vb_fit's fit_mask); -1 if it is not such a list. */
VB_API int vb_param_mask_parse(const char *text);

/* Everything a right-hand side needs, resolved once from vb_params. */
typedef struct vb_model {
    vb_params p;            /* resolved copy (defaults filled in) */
    double kappa_star;      /* Brey kappa* (also Garzo-Dufty's dilute limit, the same number), else 0 */
    double mu_star;         /* Brey mu* (likewise), else 0 */
    double flux_e[9];       /* the flux law's other constants of e alone (Garzo-Dufty's), else 0 */
    double flux_coeff;      /* c in J* = -c T*^(1/2) [k(eta) T*' - s(eta)], s = mu psi (Brey: mu = mu*) */
    double sink_factor;     /* the grain-grain sink over Haff's (2.21): 1; Garzo-Dufty's zeta0 has 1 + 3c/32 */
    double gg_coeff;        /* 24 (1 - e^2) sink_factor */
    double gw_coeff;        /* the side wall's term of the loss bracket of (2.25) at eta -> 0 (its pair-correlation
                               factor 1): (1 - e_w^2)/(sqrt(2) R*) for (2.22); 0 when the walls are lossless */
    double gw_eta;          /* jenkins-louge: the wall's share of the bracket's eta g0 term, 2 (1 + e) gw_coeff */
    vb_wall_loss wall;      /* the wall law the model evaluates: p.wall_loss, or the paper's when the walls lose
                               nothing (e_w = 1: every law is then the same bed, bit for bit) */
    int lid_dissipates;     /* a lid (p.lid) with e_lid < 1: the top condition is J* = vb_lid_loss there */
} vb_model;
VB_API int vb_model_init(vb_model *m, const vb_params *p); /* validates p */
/* NULL if p is valid, else a sentence naming the offending field (for error messages). */
VB_API const char *vb_params_problem(const vb_params *p);

/* The state: eta, T*, dT* /dz*, and the running moments integral eta, integral z eta, integral T eta. */
enum { VB_ETA = 0, VB_T = 1, VB_DT = 2, VB_M0 = 3, VB_M1 = 4, VB_M2 = 5, VB_NSTATE = 6 };
/* dy/dz* at (z, y): (2.4) for eta, the conservative energy balance (2.25) solved for T*''. Returns 0, or
   VB_ERR_NONFINITE when y is outside the domain (T* <= 0, eta outside [0, 1/4)). */
VB_API int vb_rhs(const vb_model *m, double z, const double *y, double *dydz);
/* The energy flux J* of a state (any law), and the dimensionless dissipation -dJ* /dz*. */
VB_API double vb_model_flux(const vb_model *m, const double *y);
VB_API double vb_model_dissipation(const vb_model *m, const double *y);
/* T*'(0) from the base condition (3.3)/(3.4) for J0* (corrected sign, see docs/model.md). */
VB_API double vb_base_gradient(const vb_model *m, double eta0, double T0, double J0);

/* ================================================================================================
   PROFILES: the final shot's dense output, in caller-owned memory.
   ================================================================================================ */
typedef struct vb_profile_node {
    double z, h;
    double c[8][3]; /* dense-output coefficients of eta, T*, T*' in vb_dense_step's form: degree 7 from a
                       DOP853 shot (a quartic fit would be far less accurate than the solve), c5..c7 = 0
                       from a DOPRI5 one */
} vb_profile_node;
typedef struct vb_profile {
    vb_profile_node *nodes;
    int capacity;   /* nodes available */
    int count;      /* nodes used by the last solve */
    double z_top;   /* the nodes cover [0, z_top] */
    int needed;     /* after VB_ERR_PROFILE_CAPACITY: nodes the final shot needed */
    int has_tail;   /* an analytic tail above z_c (Knudsen top, the dilute top of an open cell, or the all but
                       empty top of a truncated cell): T* = T_c (1 + s u), eta = eta_c (1 + s u)^(-(1+s)/s),
                       u = (z - z_c)/T_c, s = tail_slope; s = 0 (Knudsen): isothermal, eta = eta_c exp(-u) */
    double z_c, eta_c, T_c, tail_slope;
    double tail_end; /* the tail's top: a truncating top's z_top, else HUGE_VAL (it runs to infinity) */
    int valid;      /* 1: holds the last successful solve's (or shot's) profile; 0 after init or a failure */
} vb_profile;
VB_API void vb_profile_init(vb_profile *prof, vb_profile_node *nodes, int capacity);
/* eta and T* at z in [0, z_top] (up to tail_end with a tail; either pointer may be NULL). VB_ERR_OUT_OF_DOMAIN
   outside; VB_ERR_NO_PROFILE when the profile holds no solution (before a solve, or after a failed one). */
VB_API int vb_profile_eval(const vb_profile *prof, double z, double *eta, double *T);

/* ================================================================================================
   SHOOTING AND SOLVING
   ================================================================================================ */
typedef enum vb_shot_outcome {
    VB_SHOT_REACHED_TOP = 0,   /* integrated to z_top */
    VB_SHOT_COLLAPSED_T = 1,   /* T* fell to zero (to its tolerance) before z_top, where the bed is nearly empty */
    VB_SHOT_COLLAPSED_ETA = 2, /* eta rose to 1/4 before z_top: the usual collapse (base temperature too low) */
    VB_SHOT_FAILED = 3         /* integrator failure (see status) */
} vb_shot_outcome;

typedef struct vb_shot {
    int status, outcome;
    double eta0, T0, dT0, ie, J0;
    double z_end;               /* z_top, or where the shot stopped */
    double y_end[VB_NSTATE];
    double J_end;               /* J* at z_end */
    double residual;            /* J*(z_top)/J0* if it reached z_top; 1 + (z_top - z_end)/z_top if it collapsed */
    long n_rhs, n_steps, n_rejected;
    long n_dense;               /* DOP853 steps with the full dense output (3 RHS each; vb_ode_report.n_dense) */
    int has_zc;                 /* Knudsen top: the transition was found (z_end = z_c; J_end = J(z_c) - tail loss) */
    double zc, eta_c, T_c;      /* transition height and the isothermal tail's eta, T* there */
    double eta_max;             /* the largest eta met (at step ends and event probes) */
    double top_weight;          /* reached a top at z_top: p*(z_top)/p*(0), the share of the weight resting on it */
    int open_tail;              /* open cell: stopped at z_end where the weight above fell to a tolerance-sized
                                   share; the dilute tail above is in y_end's moments and J_end (docs/model.md) */
    double lid_loss;            /* a lid that dissipates: the flux J* into it (vb_lid_loss), already taken off J_end */
    /* what the shot passed on its way (for vb_result's regime diagnostics): the lowest height where Kn_v
       reached 1 and integral eta below it (kn_z = -1: not below z_end); the state (eta, T*, T*') at
       watch_z, a height the solver asked to watch (watch_z = -1: none, or not reached) */
    double kn_z, kn_M0, watch_z, watch_y[3];
} vb_shot;
/* One integration from the base with eta(0) = eta0, T*(0) = T0 and T*'(0) from the base condition, to
   z_top (or an event). prof may be NULL. Too low a T0 collapses (T* -> 0 or eta -> 1/4); above that the top
   flux J*(z_top) falls through zero as T0 rises, towards -infinity where I_e* vanishes. */
VB_API int vb_shoot(const vb_model *m, double eta0, double T0, vb_shot *out, vb_profile *prof);
/* A test hook (benchmarks of the integrators): vb_shoot's shot, integrated by which (VB_INTEGRATOR_AUTO: as
   vb_shoot chooses) at tolerance itol (0: vb_shoot's, m->p.rtol for DOPRI5 and a quarter of it for DOP853),
   the model's own choices (an open cell's hand-over to its tail) still at m->p.rtol. */
VB_API int vb_shoot_at(const vb_model *m, vb_integrator which, double itol, double eta0, double T0, vb_shot *out,
                       vb_profile *prof);

/* The work a solve (or a search of solves) did: right-hand-side evaluations, shots, accepted and rejected
   integrator steps. */
typedef struct vb_counts {
    long n_rhs, n_shots, n_steps, n_rejected;
} vb_counts;

/* What vb_result.N_max is. A fold is the capacity itself, found where the curve of solutions turns back
   (+- err_N_max). A bound is an upper bound proved without a shot: every solution has T0* below the input's
   critical temperature and eta0 below 1/4, so the base's pressure, which carries all N grains, is at most
   p*(1/4, T_crit): the capacity lies somewhere in (0, N_max]. */
typedef enum vb_capacity_kind {
    VB_CAPACITY_NONE = 0,  /* no capacity known (N_max = 0) */
    VB_CAPACITY_FOLD = 1,  /* N_max is the fold: the most grains the cell holds */
    VB_CAPACITY_BOUND = 2  /* N_max is an upper bound: the cell holds at most that many */
} vb_capacity_kind;

typedef struct vb_result {
    double eta0, T0, dT0;     /* base packing fraction, temperature, temperature gradient */
    double zm, Tm;            /* centre-of-mass height z_m* and eta-weighted mean temperature T_m* */
    double N;                 /* 6 R*^2 integral eta, recomputed from the final shot */
    double J0;                /* base energy flux J0* */
    double ie;                /* I_e* at T0 */
    double flux_residual;     /* J*(z_top)/J0* of the final shot */
    double number_residual;   /* N_model/N - 1 */
    vb_counts work;           /* all the solve's work (its searches for a second solution included) */
    long n_rhs_last, n_steps_last; /* the final shot's RHS evaluations and steps */
    int n_outer;              /* outer (eta0) iterations of the nested searches */
    int second_solution;      /* 1 if the model has a second solution for this bed (see second_*) */
    int has_zc;               /* Knudsen top: 1 if the transition height zc was found */
    double zc;                /* transition height z_c* (Knudsen tops), else 0 */
    int status;
    double fail_z;            /* on integrator failure: where the failing shot stopped */
    double err_zm, err_Tm;    /* estimated absolute errors of zm and Tm (integration, root, top) */
    double jac[2][2];         /* d(flux residual, ln N)/d(ln eta0, ln T0*) at the solution (0 if unknown) */
    double V;                 /* the V* solved for */
    double tangent_V[2];      /* d ln eta0 / d ln V*, d ln T0 / d ln V* along the solutions (0, 0: unknown): the
                                 sensitivities' when V* is among them, else from a warm start at a nearby V*: the
                                 slope at V* of the polynomial in ln V* through this solution and up to three
                                 before it on a controller's path, or the secant from the one before
                                 (vb_params_warm_start copies it: a controller's next start) */
    double curvature_V[2];    /* that polynomial's second and third divided differences in ln V* (Newton's form on */
    double cubic_V[2];        /* the nodes V*, V_before[0], V_before[1]; x = eta0, T0*; the second about half of */
    double V_before[2];       /* d^2 ln x / d ln V*^2), 0 if unknown; V_before: the path's two previous V* (0: none) */
    double eta_max;           /* the densest layer's packing fraction (> eta0: a density inversion) */
    /* if second_solution: the other solution (to the tolerance, else to ~1e-6), e.g. for a warm start;
       second_eta_max near 1/4 marks the denser one. All 0 otherwise. */
    double second_eta0, second_T0, second_zm, second_Tm, second_eta_max;
    /* the top of the bed */
    double top_weight;        /* share of the bed's weight resting on the top at z_top: p*(z_top)/p*(0) (0 for an
                                 open cell, and for a Knudsen top whose transition is below z_top) */
    double z_tail;            /* the height above which the dilute tail is analytic: an open cell's, or a cut's
                                 or a lid's where the bed empties below it (0 otherwise) */
    double trunc_zm, trunc_Tm; /* a truncating top (z_top > 0, lid = 0): estimated change of zm, Tm if the top
                                  moved to infinity (included in err_zm, err_Tm); 0 for a lid or an open cell */
    int warnings;             /* VB_WARN_* bits (0: none); on a refusal top_unconverged where its capacity moves with rtol */
    /* the bed's capacity: the most grains any solution of this cell holds, at the fold of the curve of
       solutions, where a search passed it (always on too_dense, which keeps these; 0 when unknown) */
    int branch;               /* vb_branch of the solution returned */
    double N_max, err_N_max, fold_eta0, fold_T0;
    int second_possible;      /* 1: the bed is dense enough for a second solution (eta_max >= VB_SECOND_CHECK_ETA,
                                 hydrodynamic top) but none was looked for (second_check = VB_SECOND_AUTO) */
    int N_max_kind;           /* what N_max is: vb_capacity_kind (VB_CAPACITY_NONE when N_max is 0) */
    /* where the model applies (docs/model.md section 11): the Knudsen numbers of section 5 (vb_knudsen_v,
       vb_knudsen_r) at the base and at z_m*, the mean free path at the base (vb_mean_free_path, in grain
       diameters; / R* for cell radii), the lowest height z_kn where Kn_v reaches 1 (0: at the base; -1: Kn_v
       stays below 1 up to the top), and the share of the grains above it (VB_WARN_KNUDSEN at VB_KNUDSEN_SHARE) */
    double kn_v_base, kn_r_base, kn_v_zm, kn_r_zm, mfp_base, z_kn, collisionless_share;
    double lid_loss;          /* a lid that dissipates (e_lid < 1): its loss as a share of the base's input J0* */
    /* sensitivities (vb_params.sensitivity): d/dp of the base state and the bulk numbers at the solution, for
       p = V*, N, R*, e, e_w, e_b in that order (vb_param), by the implicit-function theorem on the solution's
       Jacobian; err_sens_* their estimated absolute errors. sens_mask holds the bits computed: a parameter
       asked for is missing where it cannot be varied (e_b of a tabulated input, whose table is for one e_b)
       or the solution has no Jacobian (beds that dissipate nothing, which are solved outright). */
    int sens_mask;
    double sens_eta0[VB_PARAM_COUNT], sens_T0[VB_PARAM_COUNT], sens_zm[VB_PARAM_COUNT], sens_Tm[VB_PARAM_COUNT];
    double err_sens_zm[VB_PARAM_COUNT], err_sens_Tm[VB_PARAM_COUNT];
} vb_result;

/* Solve the bed. prof may be NULL (bulk numbers only). On error *r holds the counters and status only; the
   physical fields are zero, and prof->count is 0. A second solution of the same bed, if looked for
   (p->second_check) and found, is in r->second_* (a warm start from it returns it, with its profile). */
VB_API int vb_solve(const vb_params *p, vb_result *r, vb_profile *prof);
/* Sweep a grid of beds: out[i*nV + j] is the solve at N[i], V[j] (other fields from base), each warm-started
   from its solved neighbours (vb_sweep_point); base.second_check applies to every point. Returns VB_OK, or the
   first failing point's status (every point's own status is in its result). */
VB_API int vb_sweep(const vb_params *base, const double *N, int nN, const double *V, int nV, vb_result *out);
/* One point of such a grid: solves grid[i*nV + j] warm-started from the points before it in row order (the
   parallelogram of three solved neighbours, else the row's secant, the left neighbour, the one above), as
   vb_sweep does; for a caller that wants to do something between points (show progress, stop early). */
VB_API int vb_sweep_point(const vb_params *base, const double *N, const double *V, int nV, int i, int j,
                          vb_result *grid);

/* ================================================================================================
   THE INVERSE PROBLEM: the base velocity V* that gives a target z_m* (or T_m*), other parameters fixed.
   Both increase with V* (the paper's figure 5), so the answer is unique where it exists (on the branch
   vb_solve finds cold; near the dense end a second, denser solution exists too). z_m* saturates (near
   28.4 for the default bed with the hydrodynamic top: J = 0 at z_top = 50), T_m* grows like V*^2, and
   below some V* the base no longer fluidizes the bed (too_dense / not_fluidized): a target outside the
   range reached for V* in [VB_TARGET_V_MIN, VB_TARGET_V_MAX] is VB_ERR_TARGET_OUT_OF_REACH.
   ------------------------------------------------------------------------------------------------ */
typedef enum vb_target_kind {
    VB_TARGET_ZM = 0, /* centre-of-mass height z_m* */
    VB_TARGET_TM = 1  /* eta-weighted mean temperature T_m* */
} vb_target_kind;

#define VB_TARGET_V_MIN 1e-3 /* the V* range searched */
#define VB_TARGET_V_MAX 1e3

/* Find V* with zm (or Tm) = target for p's other fields (p->V is ignored). V_guess: a start (e.g. the
   previous answer of a control loop; clamped into the range), 0 = none (start at V* = 1). Each solve is
   warm-started (vb_params_warm_start, carried along T0 ~ V^1.75, eta0 ~ V^-1.3) from the previous one, the
   first from p's guess, except where that eta0 is 0.2 or more: there solves are cold (dense beds can have a
   second, denser solution a warm start may fall into). On VB_OK: *out is the solution at that V*, except that
   n_rhs, n_shots, n_steps, n_rejected count all solves made; *out_params = *p with V the answer and
   guess_eta0/guess_T0 its eta0/T0* (pass it back as p next time for a warm start). On error *out holds
   the status and the counters only; on VB_ERR_TARGET_OUT_OF_REACH, *out_params is the reachable bed
   nearest the target (V* at the fluidization edge, to 1e-3 in ln V*, or at a range end),
   with its warm start (a cold vb_solve may fail that close to the edge); else *out_params = *p. Other
   errors are vb_solve's, passed on. Cost: 5-10 solves (about 1 ms each for the default bed, warm); a
   target near or below the edge takes 10-15 solves there, of which too_dense / no_convergence ones cost
   more. Bounded: all the search's solves share twice one solve's caps (2 VB_MAX_SHOTS shots, 2 VB_MAX_RHS
   right-hand sides); when they are spent the search stops with VB_ERR_WORK_LIMIT (about 0.5 s here). */
VB_API int vb_solve_target(const vb_params *p, vb_target_kind what, double target, double V_guess,
                           vb_params *out_params, vb_result *out);
/* The values of z_m* (or T_m*) the bed reaches for V* in [VB_TARGET_V_MIN, VB_TARGET_V_MAX]: the lowest
   (*lo, at *V_lo: the fluidization edge or the range's end) and the highest (*hi at *V_hi: the range's end,
   or the hottest bed the model solves). Two target searches towards the extremes; VB_OK, or the status of
   the search that found no bed. */
VB_API int vb_target_range(const vb_params *p, vb_target_kind what, double *V_lo, double *lo, double *V_hi, double *hi);

/* Fit the bed's inputs to measurements: the least-squares values of the parameters in fit_mask (bits 1 <<
   vb_param; at most as many as measurements, so one or two) that bring z_m* and T_m* to the measured ones,
   weighted by their errors. A measurement with err <= 0 (or not finite) is not used. p holds the other
   inputs and the start (its values of the fitted ones). Levenberg-Marquardt on vb_solve's sensitivities (one
   solve with them per step, at rtol min(p->rtol, 1e-10)), a restitution held at a bound of [1e-3, 1] while
   the descent pushes it outward; the uncertainties from the measurements' errors through the same
   sensitivities (the covariance (A^T A)^-1, A the error-weighted sensitivities). */
typedef struct vb_fit_result {
    int status;                      /* VB_OK or the error (also returned) */
    int fit_mask;                    /* the parameters fitted */
    int iterations;                  /* trial beds (vb_fit: one solve with sensitivities each; vb_fit_profile:
                                        one solve, and one per fitted parameter where the step was taken) */
    double value[VB_PARAM_COUNT];    /* every parameter's value at the fit (the fitted ones fitted) */
    double sigma[VB_PARAM_COUNT];    /* one standard deviation of each fitted one, from the measurements' errors */
    double cov[VB_PARAM_COUNT][VB_PARAM_COUNT]; /* their covariance (0 outside fit_mask) */
    double correlation;              /* of two fitted parameters (0 with one) */
    double condition;                /* condition number of the error-weighted sensitivities, each parameter in
                                        its own scale (V*, N, R*, 1 - e): above VB_FIT_ILL_CONDITIONED the two
                                        move z_m*, T_m* almost alike and the fit is not sharp */
    double chi2;                     /* the weighted residual sum of squares at the fit */
    int measurements;                /* the measurements used (vb_fit: 1 or 2; vb_fit_profile: the values with
                                        a positive error) */
    int dof;                         /* its degrees of freedom: measurements - fitted inputs (0: an exact fit) */
    double zm, Tm;                   /* the model's at the fit */
    int warnings;                    /* VB_FIT_WARN_* */
    int collisionless;               /* vb_fit_profile: measurements above the fitted bed's z_kn */
    vb_result solve;                 /* the solve at the fit (with its sensitivities; vb_fit_profile: without) */
} vb_fit_result;
#define VB_FIT_ILL_CONDITIONED 100.0
#define VB_FIT_WARN_ILL_CONDITIONED 1 /* condition above VB_FIT_ILL_CONDITIONED: see sigma and correlation */
#define VB_FIT_WARN_POOR_FIT 2        /* more measurements than inputs and chi2 beyond its 0.1 % tail for dof: the
                                         model does not describe them within their errors (sigma understates) */
#define VB_FIT_WARN_COLLISIONLESS 4   /* vb_fit_profile: measured heights above the fitted bed's z_kn, where Kn_v > 1
                                         and the hydrodynamic profile is not physics (the fit leans on them) */
#define VB_FIT_WARN_AT_BOUND 8        /* a fitted restitution ended at a bound of [0.001, 1] that the descent pushes
                                         against: the measurements ask for more, and sigma is that of a free fit */
/* VB_OK with *fitted = *p at the fitted values (warm-start fields set); VB_ERR_INVALID_ARGUMENT for no
   measurement, no parameter, more parameters than measurements, e_b of a tabulated input, or a bad bed;
   VB_ERR_TARGET_OUT_OF_REACH when as many inputs as measurements miss them by more than one standard error
   at the best they reach (a restitution at its bound, V* or N too small or large for the height asked):
   *fitted and *out hold that nearest bed, value and sigma too; VB_ERR_NO_CONVERGENCE after 100 steps; the
   start's own solve error passed on (out->solve holds it, with its capacity). */
VB_API int vb_fit(const vb_params *p, int fit_mask, double zm, double err_zm, double Tm, double err_Tm,
                  vb_params *fitted, vb_fit_result *out);

/* A measured profile: n points at heights z* (the profile's origin: a resting grain's centre), with eta and/or
   T* there and their standard errors. A value whose array or error array is NULL, or whose error is <= 0 or not
   finite, is not used; each used value is one measurement. */
typedef struct vb_profile_data {
    int n;
    const double *z;
    const double *eta, *err_eta; /* packing fractions (>= 0) and their errors, or NULL */
    const double *T, *err_T;     /* granular temperatures T* (> 0) and their errors, or NULL */
} vb_profile_data;
/* Fit the bed's inputs to a measured profile: as vb_fit, with the error-weighted residuals of eta and T* at
   every measured height against the solved profile, up to three parameters (as many as measurements at most).
   The slopes are one-sided differences of warm-started solves (1e-4 of each parameter's scale), so a step
   costs 1 + fitted solves. nodes (capacity of them) hold 1 + fitted profiles: (1 + fitted) * VB_MAX_STEPS
   always suffice, a few hundred per profile usually. VB_ERR_INVALID_ARGUMENT also for a used height below 0 or
   above a lid or cut (z_top); VB_ERR_PROFILE_CAPACITY when a profile needs more nodes than its share. */
VB_API int vb_fit_profile(const vb_params *p, int fit_mask, const vb_profile_data *data, vb_profile_node *nodes,
                          int capacity, vb_params *fitted, vb_fit_result *out);

/* ================================================================================================
   STATISTICS OVER SOLVED GRIDS (section 6). Cut out by VB_NO_STATS.
   ================================================================================================ */
#ifndef VB_NO_STATS
/* Log-log least-squares fit of z_m* and T_m* against N and V* over a solved grid: ln y = a + b ln N + c ln V.
   Exponents with their standard errors, and the range of local slopes between grid neighbours (N[i], N[i+1]
   at the same V*, and V[j], V[j+1] at the same N, in the order given; both of a pair solved). A range can be
   absent while the fit exists: no pair of neighbours along that axis solved (a failed row between two solved
   ones, e.g. N = 350,3000,700 with 3000 too dense); n_N_pairs or n_V_pairs is then 0 and its lo, hi are 0. */
typedef struct vb_scaling {
    double zm_N, zm_V, Tm_N, Tm_V;                 /* exponents */
    double err_zm_N, err_zm_V, err_Tm_N, err_Tm_V; /* standard errors of the fit */
    double zm_N_lo, zm_N_hi, zm_V_lo, zm_V_hi;     /* local slopes: smallest and largest */
    double Tm_N_lo, Tm_N_hi, Tm_V_lo, Tm_V_hi;
    int n_points;                                  /* grid points used (status ok) */
    int n_N_pairs, n_V_pairs;                      /* neighbour pairs behind the *_N_* and *_V_* slope ranges
                                                      (0: that range is absent, lo = hi = 0) */
} vb_scaling;
VB_API int vb_scaling_fit(const double *N, int nN, const double *V, int nV, const vb_result *grid, vb_scaling *out);
#endif /* VB_NO_STATS */

/* ================================================================================================
   DEM INITIALIZER: M spheres of diameter d placed in the solved bed's steady state. Cut out by VB_NO_DEM.
   ================================================================================================ */
#ifndef VB_NO_DEM
/* A uniform random number generator supplied by the caller: return a value in [0, 1). */
typedef double (*vb_uniform01_fn)(void *rng);

/* The height z* whose share of the profile's grains below it is u in [0, 1]: the inverse of
   F(z) = integral_0^z eta / integral eta, exact for the stored dense output (per-node 4-point Gauss is
   exact for its eta of degree 4 or 7; Newton with bisection inside a node) and for an analytic tail (explicit; u = 1
   gives the height of the share 1 - DBL_EPSILON there, z_c + 36 T_c for an isothermal tail, rather than
   infinity). O(profile nodes) per call. */
VB_API int vb_profile_sample_height(const vb_profile *prof, double u, double *z);

/* Fill xyz[3M] (x, y, z) and vel[3M] (vx, vy, vz) in the caller's units of d and g (g = 0: 9.81).
   prof: a profile solved for p (vb_solve with a profile); p->R gives the cell radius R = R* d.
   Heights: z*, drawn from eta(z*) by vb_profile_sample_height, becomes a centre height z = (z* + 1/2) d
   above the base: the model's base plane z* = 0 is where a centre touching the base sits, so no sphere
   cuts the base. Horizontal: uniform over the disc of radius R - d/2 (no sphere cuts the wall).
   No overlaps: a candidate within d of an accepted centre is rejected and a new horizontal position is
   drawn at the same height (the height is never redrawn, which would bias it towards sparse layers); after
   VB_DEM_MAX_TRIES rejections of one particle: VB_ERR_PLACEMENT_FAILED (xyz/vel then hold the particles
   placed so far, the rest is unspecified). Overlap checks: work = NULL checks all accepted centres (O(M^2)
   in all, fine for M of a few thousand); else work must hold 2 M ints, used as a hashed grid of cells of
   side d (27 cells' short lists per candidate: O(M) in all; 1e5 particles in ~0.2 s). Velocities: each component from a Maxwellian of
   variance T*(z*) g d (k_B T = m <v_z^2>, isotropic), by Box-Muller on the callback's numbers.
   Random numbers per particle, in order: 1 (height), 2 per horizontal try, 4 (velocities). M = N is the
   model's own bed; any M >= 1 samples the same distribution (it is the caller's business whether it fits).
   With a Knudsen top and no lid the tail has no upper end: size a simulation box from the heights
   returned (under a lid the tail, and every height, ends at the lid).
   VB_ERR_INVALID_ARGUMENT also when d or g is so large (near DBL_MAX) that a position or a velocity overflows:
   every value of an ok result is finite.
   Writing a file (e.g. LAMMPS data) is left to the caller: the library does no I/O. */
VB_API int vb_dem_init(const vb_profile *prof, const vb_params *p, double d, double g, int M,
                       vb_uniform01_fn uniform01, void *rng, double *xyz, double *vel, int *work);
#endif /* VB_NO_DEM */

#ifdef __cplusplus
}
#endif
#endif /* VIBROBED_H_INCLUDED */

/* ================================================================================================
   ================================================================================================
   IMPLEMENTATION
   ================================================================================================
   ================================================================================================ */
#if defined(VIBROBED_IMPLEMENTATION) && !defined(VIBROBED_IMPLEMENTATION_INCLUDED)
#define VIBROBED_IMPLEMENTATION_INCLUDED

#include <math.h>
#include <stdint.h>
#include <stdio.h> /* snprintf into the caller's buffer (vb_physical_assess); the library does no I/O */
#include <string.h>
#include <float.h>

#ifndef VB_ASSERT
#include <assert.h>
#define VB_ASSERT(x) assert(x)
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define VB__PI 3.14159265358979323846
#define VB__SQRT2 1.41421356237309504880
#define VB__SQRTPI 1.77245385090551602730
#define VB__NAN ((double)NAN) /* NAN is a float constant: converted explicitly, not promoted */

/* Small helpers on the integrator's per-stage path: inlined, since a call per closure costs as much as
   the closure. */
#if defined(__GNUC__) || defined(__clang__)
#define VB__INLINE static __inline__ __attribute__((always_inline))
#elif defined(_MSC_VER)
#define VB__INLINE static __forceinline
#else
#define VB__INLINE static inline
#endif

/* ------------------------------------------------------------------------------------------------
   Utilities
   ------------------------------------------------------------------------------------------------ */
VB_API const char *vb_status_string(int status)
{
    switch (status) {
#define VB__STATUS_MSG(name, value, shortname, message) \
    case value:                                          \
        return message;
        VB_STATUS_LIST(VB__STATUS_MSG)
#undef VB__STATUS_MSG
    default:
        return "unknown status code";
    }
}

VB_API const char *vb_status_name(int status)
{
    switch (status) {
#define VB__STATUS_NAME(name, value, shortname, message) \
    case value:                                           \
        return shortname;
        VB_STATUS_LIST(VB__STATUS_NAME)
#undef VB__STATUS_NAME
    default:
        return "unknown";
    }
}

VB_API const char *vb_version(void) { return VB_VERSION_STRING; }

VB_API const char *vb_warning_name(int bit)
{
    switch (bit) {
#define VB__WARN_NAME(name, value, shortname, message) \
    case value:                                         \
        return shortname;
        VB_WARNING_LIST(VB__WARN_NAME)
#undef VB__WARN_NAME
    default:
        return NULL;
    }
}

VB_API const char *vb_warning_string(int bit)
{
    switch (bit) {
#define VB__WARN_MSG(name, value, shortname, message) \
    case value:                                        \
        return message;
        VB_WARNING_LIST(VB__WARN_MSG)
#undef VB__WARN_MSG
    default:
        return NULL;
    }
}

/* The words and descriptions of every choice, from the lists of the API (values are 0..count-1 in order). */
#define VB__CHOICE_WORD(name, value, word, what) word,
#define VB__CHOICE_WHAT(name, value, word, what) what,
typedef struct vb__choice_family {
    const char *const *word, *const *what;
    int count;
} vb__choice_family;
static const char *const vb__flux_words[] = {VB_FLUX_LAW_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__flux_whats[] = {VB_FLUX_LAW_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__input_words[] = {VB_ENERGY_INPUT_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__input_whats[] = {VB_ENERGY_INPUT_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__eos_words[] = {VB_EOS_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__eos_whats[] = {VB_EOS_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__top_words[] = {VB_TOP_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__top_whats[] = {VB_TOP_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__branch_words[] = {VB_BRANCH_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__branch_whats[] = {VB_BRANCH_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__integrator_words[] = {VB_INTEGRATOR_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__integrator_whats[] = {VB_INTEGRATOR_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__wall_words[] = {VB_WALL_LOSS_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__wall_whats[] = {VB_WALL_LOSS_LIST(VB__CHOICE_WHAT) NULL};
static const char *const vb__param_words[] = {VB_PARAM_LIST(VB__CHOICE_WORD) NULL};
static const char *const vb__param_whats[] = {VB_PARAM_LIST(VB__CHOICE_WHAT) NULL};
#undef VB__CHOICE_WORD
#undef VB__CHOICE_WHAT

static vb__choice_family vb__choice_of(vb_choice family)
{
    vb__choice_family f = {NULL, NULL, 0};
    switch (family) {
    case VB_CHOICE_FLUX: f.word = vb__flux_words, f.what = vb__flux_whats, f.count = VB_FLUX_COUNT; break;
    case VB_CHOICE_INPUT: f.word = vb__input_words, f.what = vb__input_whats, f.count = VB_INPUT_COUNT; break;
    case VB_CHOICE_EOS: f.word = vb__eos_words, f.what = vb__eos_whats, f.count = VB_EOS_COUNT; break;
    case VB_CHOICE_TOP: f.word = vb__top_words, f.what = vb__top_whats, f.count = VB_TOP_COUNT; break;
    case VB_CHOICE_BRANCH: f.word = vb__branch_words, f.what = vb__branch_whats, f.count = VB_BRANCH_COUNT; break;
    case VB_CHOICE_INTEGRATOR:
        f.word = vb__integrator_words, f.what = vb__integrator_whats, f.count = VB_INTEGRATOR_COUNT;
        break;
    case VB_CHOICE_WALL_LOSS: f.word = vb__wall_words, f.what = vb__wall_whats, f.count = VB_WALL_LOSS_COUNT; break;
    case VB_CHOICE_PARAM: f.word = vb__param_words, f.what = vb__param_whats, f.count = VB_PARAM_COUNT; break;
    case VB_CHOICE_COUNT: break; /* not a family */
    }
    return f;
}

VB_API int vb_choice_count(vb_choice family) { return vb__choice_of(family).count; }

VB_API const char *vb_choice_name(vb_choice family, int value)
{
    vb__choice_family f = vb__choice_of(family);
    return value >= 0 && value < f.count ? f.word[value] : NULL;
}

VB_API const char *vb_choice_what(vb_choice family, int value)
{
    vb__choice_family f = vb__choice_of(family);
    return value >= 0 && value < f.count ? f.what[value] : NULL;
}

VB_API int vb_choice_parse(vb_choice family, const char *word)
{
    vb__choice_family f = vb__choice_of(family);
    int i;
    if (!word) return -1;
    for (i = 0; i < f.count; ++i)
        if (strcmp(f.word[i], word) == 0) return i;
    return -1;
}

static double vb__max(double a, double b) { return a > b ? a : b; }
static double vb__min(double a, double b) { return a < b ? a : b; }
/* False for NaN and +-inf, from the exponent bits: no floating-point exception (x - x would raise one for
   infinity), and no help from the compiler, which under -ffast-math (-ffinite-math-only) may assume every
   double finite and fold isfinite() to 1. */
static int vb__finite(double x)
{
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    return ((bits >> 52) & 0x7ff) != 0x7ff;
}

/* ------------------------------------------------------------------------------------------------
   Closures (section 2)
   ------------------------------------------------------------------------------------------------ */
/* The force-balance terms, with one division (1/D) instead of four: they sit on the integrator's serial
   path, where each division's latency counts. */
VB__INLINE vb_eos_terms vb__eos_terms_cs(double eta)
{
    /* d(eta Z(eta) T)/dz = -eta with Z the CS compressibility; d(eta Z)/d eta = D/(1-eta)^4 */
    vb_eos_terms t;
    double x = eta, om = 1.0 - x;
    double D = 1.0 + x * (4.0 + x * (4.0 + x * (-4.0 + x)));
    double dD = 4.0 + x * (8.0 + x * (-12.0 + 4.0 * x));
    double iD = 1.0 / D, om3 = om * om * om, om4 = om3 * om;
    double q = 1.0 + x * (1.0 + x * (1.0 - x)); /* 1 + eta + eta^2 - eta^3 */
    double dq = 1.0 + x * (2.0 - 3.0 * x);
    t.psi = om4 * iD;
    t.phi = om * q * iD;
    t.dpsi = (-4.0 * om3 - om4 * dD * iD) * iD;
    t.dphi = ((-q + om * dq) - om * q * dD * iD) * iD;
    return t;
}

VB__INLINE vb_eos_terms vb__eos_terms_ideal(double eta)
{
    /* d(eta T)/dz = -eta  =>  psi = phi = 1 */
    vb_eos_terms t;
    (void)eta;
    t.psi = 1.0;
    t.phi = 1.0;
    t.dpsi = 0.0;
    t.dphi = 0.0;
    return t;
}

/* The compressibility Z = p* / (eta T*) of each equation of state. */
static double vb__Z_cs(double eta)
{
    double om = 1.0 - eta;
    return (1.0 + eta * (1.0 + eta * (1.0 - eta))) / (om * om * om);
}
static double vb__Z_ideal(double eta) { (void)eta; return 1.0; }

/* The equations of state's implementation, one row per row of VB_EOS_LIST: force-balance terms, Z. */
#define VB__EOS_IMPL(X)                                                \
    X(VB_EOS_CARNAHAN_STARLING, vb__eos_terms_cs, vb__Z_cs)            \
    X(VB_EOS_IDEAL, vb__eos_terms_ideal, vb__Z_ideal)

VB__INLINE vb_eos_terms vb__eos_terms(vb_eos eos, double eta)
{
    vb_eos_terms t;
    switch (eos) {
#define VB__EOS_TERMS(name, terms, Z) \
    case name: return terms(eta);
        VB__EOS_IMPL(VB__EOS_TERMS)
#undef VB__EOS_TERMS
    case VB_EOS_COUNT: break; /* not an equation of state */
    }
    t.psi = t.phi = t.dpsi = t.dphi = VB__NAN;
    return t;
}

VB_API vb_eos_terms vb_eos_force_balance(vb_eos eos, double eta) { return vb__eos_terms(eos, eta); }

VB_API double vb_deta_dz(vb_eos eos, double eta, double T, double dTdz)
{
    vb_eos_terms t = vb__eos_terms(eos, eta);
    return -eta / T * (t.psi + t.phi * dTdz);
}

VB_API double vb_g0(double eta)
{
    double om = 1.0 - eta;
    return (2.0 - eta) / (2.0 * om * om * om);
}

VB_API double vb_chi(double eta) { return (1.0 - 2.0 * eta) / (1.0 - 4.0 * eta); }

VB_API double vb_brey_c(double e)
{
    return 32.0 * (1.0 - e) * (1.0 - 2.0 * e * e) / (81.0 - 17.0 * e + 30.0 * e * e * (1.0 - e));
}

VB_API double vb_brey_zeta(double e) { return 5.0 / 12.0 * (1.0 - e * e) * (1.0 + 3.0 * vb_brey_c(e) / 32.0); }

VB_API double vb_brey_nu(double e)
{
    return (1.0 + e) / 3.0 * (1.0 + 33.0 * (1.0 - e) / 16.0 + (19.0 - 3.0 * e) * vb_brey_c(e) / 1024.0);
}

VB_API double vb_brey_kappa_star(double e)
{
    return 2.0 / 3.0 * (1.0 + vb_brey_c(e)) / (vb_brey_nu(e) - 2.0 * vb_brey_zeta(e));
}

VB_API double vb_brey_mu_star(double e)
{
    /* (2.14) multiplied out: 2 zeta (kappa* + c/(3 zeta)) = 2 zeta kappa* + 2c/3, finite at e = 1 */
    double c = vb_brey_c(e), z = vb_brey_zeta(e);
    return (2.0 * z * vb_brey_kappa_star(e) + 2.0 * c / 3.0) / (2.0 * vb_brey_nu(e) - 3.0 * z);
}

#define VB__JENKINS_BETA (1.2 * (1.0 + 32.0 / (9.0 * VB__PI))) /* (6/5)(1 + 32/(9 pi)) of (2.18) */

VB_API double vb_jenkins_bracket(double eta)
{
    double G = eta * vb_g0(eta);
    return 5.0 / (24.0 * G) + 1.0 + VB__JENKINS_BETA * G;
}

/* eta * bracket, regular at eta = 0 because eta/G = 2(1-eta)^3/(2-eta); and its eta-derivative. */
VB__INLINE void vb__jenkins_eta_bracket(double eta, double *L, double *dL)
{
    double om = 1.0 - eta, tm = 2.0 - eta;
    double G = eta * (2.0 - eta) / (2.0 * om * om * om);
    double dG = (2.0 + 2.0 * eta - eta * eta) / (2.0 * om * om * om * om);
    *L = 5.0 / 12.0 * om * om * om / tm + eta + VB__JENKINS_BETA * eta * G;
    *dL = 5.0 / 12.0 * om * om * (2.0 * eta - 5.0) / (tm * tm) + 1.0 + VB__JENKINS_BETA * (G + eta * dG);
}

VB_API double vb_enskog_collision_rate(double eta, double T, int with_g0)
{
    return 24.0 * eta * (with_g0 ? vb_g0(eta) : 1.0) * sqrt(T / VB__PI);
}

/* (2.8): kappa = 6 eta k^2 T/(pi d^3 m zeta) with the Enskog zeta gives 1/(4 sqrt(pi) g0) sqrt(T*). */
VB_API double vb_fourier_conductivity(double eta, double T, int with_g0)
{
    return sqrt(T) / (4.0 * VB__SQRTPI * (with_g0 ? vb_g0(eta) : 1.0));
}

VB_API double vb_brey_conductivity0(double T) { return 75.0 / (64.0 * VB__SQRTPI) * sqrt(T); }

VB_API double vb_gamma_gg(double eta, double T, double e)
{
    return 72.0 * eta * eta * vb_g0(eta) * (1.0 - e * e) * T * sqrt(T) / (VB__PI * VB__SQRTPI);
}

VB_API double vb_gamma_gw(double eta, double T, double e_w)
{
    return 3.0 * eta * vb_chi(eta) * (1.0 - e_w * e_w) * T * sqrt(T) / (2.0 * VB__SQRT2 * VB__PI * VB__SQRTPI);
}

/* Garzo & Dufty's first-Sonine Enskog coefficients (docs/model.md section 3.6), with x = eta chi, chi = g0:
     kappa_k* = (2/3) [1 + c + K2 x] / (chi (nu - 2 zeta)),       K2 = (3/5) a^2 (2e - 1) + (3/10) a^3 c,
     kappa*   = kappa_k* (1 + (6/5) a x) + (256/(25 pi)) a (1 + 7c/32) eta x,
     mu_k*    = 2 [g zeta kappa_k* + c/(3 chi) + M2 eta h] / (2 nu - 3 zeta),
                M2 = a [(16/15) c - (4/5) e (1-e) - (1/5) e (1-e) c],
     mu*      = mu_k* (1 + (6/5) a x),
   a = 1 + e, c, zeta, nu Brey's (2.15)-(2.17) (GD's zeta0* / chi and nu_kappa* / chi), and the two density
   factors of the Chapman-Enskog equation for the density-gradient part of the first-order distribution:
     g = eta d ln(eta chi)/d eta = 1 + eta L       (the density derivative of the cooling rate zeta0 ~ n chi),
     h = (1/2) eta d ln(eta^2 chi)/d eta = 1 + eta L/2   (collisional transfer ~ n^2 chi, chi at the contact midpoint),
   L = d ln chi/d eta = (5 - 2 eta)/((1 - eta)(2 - eta)). The constants of e alone, once: */
enum { VB__GD_KK = 0, VB__GD_K1, VB__GD_K2, VB__GD_MK, VB__GD_ZETA, VB__GD_C3, VB__GD_M2, VB__GD_B, VB__GD_C, VB__GD_N };
typedef char vb__gd_constants_fit[VB__GD_N <= (int)(sizeof ((vb_model *)0)->flux_e / sizeof(double)) ? 1 : -1];

static void vb__gd_constants(double e, double *ce)
{
    double a = 1.0 + e, c = vb_brey_c(e), z = vb_brey_zeta(e), nu = vb_brey_nu(e), ee = e * (1.0 - e);
    ce[VB__GD_KK] = 2.0 / 3.0 / (nu - 2.0 * z);
    ce[VB__GD_K1] = 1.0 + c;
    ce[VB__GD_K2] = 0.6 * a * a * (2.0 * e - 1.0) + 0.3 * a * a * a * c;
    ce[VB__GD_MK] = 2.0 / (2.0 * nu - 3.0 * z);
    ce[VB__GD_ZETA] = z;
    ce[VB__GD_C3] = c / 3.0;
    ce[VB__GD_M2] = a * (16.0 / 15.0 * c - 0.8 * ee - 0.2 * ee * c);
    ce[VB__GD_B] = 1.2 * a;
    ce[VB__GD_C] = 256.0 / (25.0 * VB__PI) * a * (1.0 + 7.0 * c / 32.0);
}

/* kappa*, mu* and their eta-derivatives at eta from the constants above; one division. */
VB__INLINE void vb__gd_transport(const double *ce, double eta, double *kap, double *dkap, double *mu, double *dmu)
{
    double om = 1.0 - eta, tm = 2.0 - eta, om3 = om * om * om;
    double d = 1.0 / (2.0 * om3 * tm);
    double chi = tm * tm * d, ichi = 4.0 * om3 * om3 * d, iq = 2.0 * om * om * d; /* g0, 1/g0, 1/((1-eta)(2-eta)) */
    double L = (5.0 - 2.0 * eta) * iq, dL = (11.0 - 10.0 * eta + 2.0 * eta * eta) * iq * iq;
    double x = eta * chi, dx = chi * (1.0 + eta * L); /* d(eta chi)/d eta = chi g */
    double g = 1.0 + eta * L, dg = L + eta * dL, h = 1.0 + 0.5 * eta * L, dh = 0.5 * dg;
    double kk = ce[VB__GD_KK] * (ce[VB__GD_K1] * ichi + ce[VB__GD_K2] * eta);
    double dkk = ce[VB__GD_KK] * (ce[VB__GD_K2] - ce[VB__GD_K1] * L * ichi);
    double f = 1.0 + ce[VB__GD_B] * x, df = ce[VB__GD_B] * dx;
    double mk = ce[VB__GD_MK] * (g * ce[VB__GD_ZETA] * kk + ce[VB__GD_C3] * ichi + ce[VB__GD_M2] * eta * h);
    double dmk = ce[VB__GD_MK] * (ce[VB__GD_ZETA] * (dg * kk + g * dkk) - ce[VB__GD_C3] * L * ichi +
                                  ce[VB__GD_M2] * (h + eta * dh));
    *kap = kk * f + ce[VB__GD_C] * eta * x;
    *dkap = dkk * f + kk * df + ce[VB__GD_C] * (x + eta * dx);
    *mu = mk * f;
    *dmu = dmk * f + mk * df;
}

VB_API double vb_gd_zeta_star(double eta, double e) { return vb_g0(eta) * vb_brey_zeta(e); }

VB_API double vb_gd_kappa_star(double eta, double e)
{
    double ce[VB__GD_N], kap, dkap, mu, dmu;
    vb__gd_constants(e, ce);
    vb__gd_transport(ce, eta, &kap, &dkap, &mu, &dmu);
    return kap;
}

VB_API double vb_gd_mu_star(double eta, double e)
{
    double ce[VB__GD_N], kap, dkap, mu, dmu;
    vb__gd_constants(e, ce);
    vb__gd_transport(ce, eta, &kap, &dkap, &mu, &dmu);
    return mu;
}

/* Every law is written J* = -c sqrt(T*) [k(eta) T*' - s(eta)]:
     Brey         c = 75/(64 sqrt(pi)), k = kappa* - mu* phi(eta), s = mu* psi(eta)   ((2.9)-(2.12), (2.4) for eta')
     Jenkins      c = 45/(8 sqrt(pi)),  k = eta [bracket of (2.18)],  s = 0
     Fourier      c = 1/(4 sqrt(pi)),   k = 1/g0 (or 1),              s = 0
     Garzo-Dufty  c = 75/(64 sqrt(pi)), k = kappa*(eta) - mu*(eta) phi, s = mu*(eta) psi  (the same (2.4))
   A law's terms: k, s and their eta-derivatives dk, ds. */
typedef struct vb__flux_terms {
    double k, dk, s, ds;
} vb__flux_terms;

/* The density-gradient term of a law of Brey's form with a constant mu: Brey's mu*, or 0 for the laws without
   one (0 * psi, 0 * dpsi: the products the unified form has always computed, signs of zeros included). */
VB__INLINE void vb__constant_mu_term(double mu, const vb_eos_terms *et, vb__flux_terms *ft)
{
    ft->s = mu * et->psi;
    ft->ds = mu * et->dpsi;
}

VB__INLINE void vb__flux_brey(const vb_model *m, const vb_eos_terms *et, double eta, vb__flux_terms *ft)
{
    (void)eta;
    ft->k = m->kappa_star - m->mu_star * et->phi;
    ft->dk = -m->mu_star * et->dphi;
    vb__constant_mu_term(m->mu_star, et, ft);
}

VB__INLINE void vb__flux_jenkins(const vb_model *m, const vb_eos_terms *et, double eta, vb__flux_terms *ft)
{
    (void)m;
    vb__jenkins_eta_bracket(eta, &ft->k, &ft->dk);
    vb__constant_mu_term(0.0, et, ft);
}

VB__INLINE void vb__flux_fourier(const vb_model *m, const vb_eos_terms *et, double eta, vb__flux_terms *ft)
{
    double om = 1.0 - eta, tm = 2.0 - eta; /* 1/g0 = 2(1-eta)^3/(2-eta) */
    (void)m;
    ft->k = 2.0 * om * om * om / tm;
    ft->dk = 2.0 * om * om * (2.0 * eta - 5.0) / (tm * tm);
    vb__constant_mu_term(0.0, et, ft);
}

VB__INLINE void vb__flux_dilute(const vb_model *m, const vb_eos_terms *et, double eta, vb__flux_terms *ft)
{
    (void)m, (void)eta;
    ft->k = 1.0;
    ft->dk = 0.0;
    vb__constant_mu_term(0.0, et, ft);
}

VB__INLINE void vb__flux_garzo_dufty(const vb_model *m, const vb_eos_terms *et, double eta, vb__flux_terms *ft)
{
    double kap, dkap, mu, dmu;
    vb__gd_transport(m->flux_e, eta, &kap, &dkap, &mu, &dmu);
    ft->k = kap - mu * et->phi;
    ft->dk = dkap - dmu * et->phi - mu * et->dphi;
    ft->s = mu * et->psi;
    ft->ds = dmu * et->psi + mu * et->dpsi;
}

/* Each law's constants of e, once (vb_model_init, vb_energy_flux), and whether it is well posed: k > 0 on
   0 <= eta < 1/4. Brey: k = kappa* - mu* phi is smallest at eta = 0 (phi <= 1 for both EOS). */
static int vb__flux_init_brey(vb_model *m, double e)
{
    m->kappa_star = vb_brey_kappa_star(e);
    m->mu_star = vb_brey_mu_star(e);
    return m->kappa_star - m->mu_star > 0.0 ? VB_OK : VB_ERR_ILL_POSED;
}

static int vb__flux_init_none(vb_model *m, double e)
{
    (void)m, (void)e;
    return VB_OK;
}

/* Garzo-Dufty's k(eta) = kappa*(eta) - mu*(eta) phi(eta) at eta. */
static double vb__gd_k(const vb_model *m, double eta)
{
    vb_eos_terms et = vb__eos_terms(m->p.eos, eta);
    vb__flux_terms ft;
    vb__flux_garzo_dufty(m, &et, eta, &ft);
    return ft.k;
}

/* Garzo-Dufty: k(eta) must stay positive on 0 <= eta <= 1/4. With Carnahan-Starling it grows with eta for
   every e, so k(0) = kappa*(e) - mu*(e) (Brey's) binds: e > 0.1878; with the ideal gas (phi = 1) it is
   convex and dips in dense layers: e > 0.4066 (docs/model.md section 3.6; tests/test_closures.c checks both
   shapes on a grid). The smallest k over a grid of 32 cells, refined by golden section inside the cells on
   either side (one minimum per cell suffices). Its sink is the cooling rate of the same theory, Haff's times
   1 + 3c/32. */
static int vb__flux_init_garzo_dufty(vb_model *m, double e)
{
    const double top = 0.25, h = top / 32.0, r = 0.38196601125010515; /* the golden section's 2 - phi */
    double lo, hi, x1, x2, k1, k2, kmin = HUGE_VAL;
    int i, imin = 0;
    vb__gd_constants(e, m->flux_e);
    m->kappa_star = vb_brey_kappa_star(e);
    m->mu_star = vb_brey_mu_star(e);
    m->sink_factor = 1.0 + 3.0 * vb_brey_c(e) / 32.0;
    for (i = 0; i <= 32; ++i) {
        double k = vb__gd_k(m, i * h);
        if (!(k > 0.0)) return VB_ERR_ILL_POSED; /* NaN too */
        if (k < kmin) kmin = k, imin = i;
    }
    lo = vb__max(0.0, (imin - 1) * h);
    hi = vb__min(top, (imin + 1) * h);
    x1 = lo + r * (hi - lo);
    x2 = hi - r * (hi - lo);
    k1 = vb__gd_k(m, x1);
    k2 = vb__gd_k(m, x2);
    for (i = 0; i < 40; ++i) { /* (1 - r)^40 of h: below 1e-9 in eta */
        if (k1 < k2) {
            hi = x2, x2 = x1, k2 = k1;
            x1 = lo + r * (hi - lo);
            k1 = vb__gd_k(m, x1);
        } else {
            lo = x1, x1 = x2, k1 = k2;
            x2 = hi - r * (hi - lo);
            k2 = vb__gd_k(m, x2);
        }
    }
    return k1 > 0.0 && k2 > 0.0 ? VB_OK : VB_ERR_ILL_POSED;
}

/* The heat-flux laws' implementation, one row per row of VB_FLUX_LAW_LIST: c, the terms k, s (above), and the
   constants of e with the law's well-posedness. */
#define VB__FLUX_IMPL(X)                                                                    \
    X(VB_FLUX_BREY, 75.0 / (64.0 * VB__SQRTPI), vb__flux_brey, vb__flux_init_brey)           \
    X(VB_FLUX_JENKINS, 45.0 / (8.0 * VB__SQRTPI), vb__flux_jenkins, vb__flux_init_none)      \
    X(VB_FLUX_FOURIER, 1.0 / (4.0 * VB__SQRTPI), vb__flux_fourier, vb__flux_init_none)       \
    X(VB_FLUX_FOURIER_NOG0, 1.0 / (4.0 * VB__SQRTPI), vb__flux_dilute, vb__flux_init_none)   \
    X(VB_FLUX_GARZO_DUFTY, 75.0 / (64.0 * VB__SQRTPI), vb__flux_garzo_dufty, vb__flux_init_garzo_dufty)

static double vb__flux_coeff(vb_flux_law law)
{
    switch (law) {
#define VB__FLUX_COEFF(name, c, terms, init) \
    case name: return c;
        VB__FLUX_IMPL(VB__FLUX_COEFF)
#undef VB__FLUX_COEFF
    case VB_FLUX_COUNT: break; /* not a law */
    }
    return VB__NAN;
}

/* The law's constants of e into m (m->p.flux and m->p.eos set; every constant 0 before, the sink factor 1
   after): VB_OK, or VB_ERR_ILL_POSED where k(eta) is not positive on the model's domain. */
static int vb__flux_init(vb_model *m, double e)
{
    m->sink_factor = 1.0;
    switch (m->p.flux) {
#define VB__FLUX_INIT(name, c, terms, init) \
    case name: return init(m, e);
        VB__FLUX_IMPL(VB__FLUX_INIT)
#undef VB__FLUX_INIT
    case VB_FLUX_COUNT: break;
    }
    return VB_OK; /* not a law: vb_params_problem refuses it before any shot, the terms below are NaN */
}

/* k, s and their eta-derivatives of the unified flux form above. */
VB__INLINE void vb__flux_terms_of(const vb_model *m, const vb_eos_terms *et, double eta, vb__flux_terms *ft)
{
    switch (m->p.flux) {
#define VB__FLUX_TERMS(name, c, terms, init) \
    case name: terms(m, et, eta, ft);        \
        return;
        VB__FLUX_IMPL(VB__FLUX_TERMS)
#undef VB__FLUX_TERMS
    case VB_FLUX_COUNT: break;
    }
    ft->k = ft->dk = ft->s = ft->ds = VB__NAN; /* not a law: vb_params_problem refuses it before any shot */
}

VB_API double vb_energy_flux(vb_flux_law law, vb_eos eos, double e, double eta, double T, double dTdz)
{
    vb_model m;
    vb__flux_terms ft;
    vb_eos_terms et = vb__eos_terms(eos, eta);
    memset(&m, 0, sizeof m);
    m.p.flux = law;
    m.p.eos = eos;
    (void)vb__flux_init(&m, e); /* an ill-posed law still has a flux */
    vb__flux_terms_of(&m, &et, eta, &ft);
    return -vb__flux_coeff(law) * sqrt(T) * (ft.k * dTdz - ft.s);
}

/* Section 5's criteria as ratios: the mean free time sqrt(pi)/(24 eta sqrt(T*)) (dilute collision rate, as
   (5.1) and (5.2)) over sqrt(T*) (gravity turns a grain) or R* / sqrt(T*) (a grain crosses the cell). */
VB_API double vb_knudsen_v(double eta, double T) { return VB__SQRTPI / (24.0 * eta * T); }
VB_API double vb_knudsen_r(double eta, double R) { return VB__SQRTPI / (24.0 * eta * R); }

/* Enskog's mean free path lambda = 1 / (sqrt(2) pi n d^2 g0) (the sqrt(2) from the relative speed of two
   Maxwellian grains), with n = 6 eta / (pi d^3): 1 / (6 sqrt(2) eta g0) in grain diameters. */
VB_API double vb_mean_free_path(double eta) { return 1.0 / (6.0 * VB__SQRT2 * eta * vb_g0(eta)); }

/* The kinetic count at a wall at rest: arrivals at speed c at the rate chi n c f(c) dc, each losing
   (1 - e_lid^2) m c^2 / 2; integral_0^inf c^3 f dc = 2 T*^2 / sqrt(2 pi T*) and n = 6 eta/pi give
   12 eta chi (1 - e_lid^2) T*^(3/2) / (2 pi)^(3/2), which is -J0* of (3.1) with I_e* = -4 (1 - e_lid^2) T*^2. */
VB_API double vb_lid_loss(double eta, double T, double e_lid)
{
    return 12.0 * eta * vb_chi(eta) * (1.0 - e_lid * e_lid) * T * sqrt(T) / (2.0 * VB__PI * sqrt(2.0 * VB__PI));
}

/* ------------------------------------------------------------------------------------------------
   The side wall's loss laws (VB_WALL_LOSS_LIST; derived in docs/model.md section 3.5). Per unit wall area
   each is c r(e_w) eta f(eta) T*^(3/2), with f the law's pair-correlation factor:
     paper            c = 3/(2 pi)^(3/2),        r = 1 - e_w^2,  f = chi = (1 - 2 eta)/(1 - 4 eta)   (2.22)
     kinetic          c = 12/(2 pi)^(3/2),       r = 1 - e_w^2,  f = chi                 (vb_lid_loss's count)
     jenkins-louge    c = 9 sqrt(3)/(4 pi),      r = 1 - e_w,    f = p* = 1 + 2 (1 + e) eta g0
     johnson-jackson  c = 3 sqrt(3)/(2 phi_max), r = 1 - e_w^2,  f = g0 (Carnahan-Starling's contact value)
   and the 1-D model takes 2/R* of it per unit volume. In the loss bracket of (2.25), Gamma = (3/pi^(3/2)) eta
   T*^(3/2) [24 eta g0 (1 - e^2) + gw_coeff f(eta)], so gw_coeff = (2/R*) c r pi^(3/2)/3 (vb_model).
   ------------------------------------------------------------------------------------------------ */
#define VB__SQRT3 1.73205080756887729353
#define VB__JL_COEFF (9.0 * VB__SQRT3 / (4.0 * VB__PI))         /* Jenkins & Louge (1997) in the model's units */
#define VB__JJ_COEFF (3.0 * VB__SQRT3 / (2.0 * VB_JJ_PHI_MAX))  /* Johnson & Jackson (1987), likewise */
#define VB__BRACKET_PER_AREA (2.0 * VB__PI * VB__SQRTPI / 3.0)  /* gw_coeff R* / (c r) */

/* Each law's loss per unit wall area (units of vb_gamma_gw). */
static double vb__wall_area_paper(double eta, double T, double e, double e_w) { (void)e; return vb_gamma_gw(eta, T, e_w); }
static double vb__wall_area_kinetic(double eta, double T, double e, double e_w)
{
    (void)e;
    return 4.0 * vb_gamma_gw(eta, T, e_w); /* exactly 4 times (2.22): the same chi, the kinetic count's 12 for its 3 */
}
static double vb__wall_area_jl(double eta, double T, double e, double e_w)
{
    return VB__JL_COEFF * (1.0 - e_w) * eta * (1.0 + 2.0 * (1.0 + e) * eta * vb_g0(eta)) * T * sqrt(T);
}
static double vb__wall_area_jj(double eta, double T, double e, double e_w)
{
    (void)e;
    return VB__JJ_COEFF * (1.0 - e_w * e_w) * eta * vb_g0(eta) * T * sqrt(T);
}

/* The wall laws' implementation, one row per row of VB_WALL_LOSS_LIST: the loss per unit wall area (above), the
   model's coefficients (vb_model_init), the loss bracket of (2.25) (vb__rhs and every integral of the loss),
   and the Knudsen tail's analytic wall loss (vb__tail_wall_loss); the last three are in the model's sections.
   A law's coefficients must vanish at e_w = 1: vb__wall_lossless reads them for the lossless beds' shortcuts. */
#define VB__WALL_IMPL(X)                                                                                         \
    X(VB_WALL_PAPER, vb__wall_area_paper, vb__wall_init_paper, vb__loss_bracket_chi, vb__tail_wall_paper)         \
    X(VB_WALL_KINETIC, vb__wall_area_kinetic, vb__wall_init_kinetic, vb__loss_bracket_chi, vb__tail_wall_kinetic) \
    X(VB_WALL_JENKINS_LOUGE, vb__wall_area_jl, vb__wall_init_jl, vb__loss_bracket_pstar, vb__tail_wall_jl)       \
    X(VB_WALL_JOHNSON_JACKSON, vb__wall_area_jj, vb__wall_init_jj, vb__loss_bracket_g0, vb__tail_wall_jj)

VB_API double vb_wall_loss_eval(vb_wall_loss law, double eta, double T, double e, double e_w, double R)
{
    switch (law) {
#define VB__WALL_AREA(name, area, init, bracket, tail) \
    case name: return 2.0 / R * area(eta, T, e, e_w);
        VB__WALL_IMPL(VB__WALL_AREA)
#undef VB__WALL_AREA
    case VB_WALL_LOSS_COUNT: break; /* not a law */
    }
    return VB__NAN;
}

/* ------------------------------------------------------------------------------------------------
   Energy input (section 3)
   ------------------------------------------------------------------------------------------------ */
VB_API double vb_wh_delta_v2(double c, double V, double e_b)
{
    double e = e_b, a = (1.0 + e) * V;
    double rise = (e * c + a) * (e * c + a) - c * c;
    double v1, p2, v2;
    if (c <= V) return rise; /* always meets a rising segment */
    v1 = e * c - a;          /* after a falling segment */
    if (v1 >= V) {
        p2 = 0.0;
    } else if (v1 <= 0.0) {
        p2 = 1.0;
    } else {
        p2 = (V - v1) / (V + v1);
    }
    v2 = a - e * v1; /* after the double bounce on the next rising segment */
    return (c + V) / (2.0 * c) * rise +
           (c - V) / (2.0 * c) * (p2 * (v2 * v2 - c * c) + (1.0 - p2) * (v1 * v1 - c * c));
}

/* Gaussian moments m_k = integral_lo^hi c^k exp(-c^2/(2T)) dc, k = 0..3, 0 <= lo < hi (hi may be inf). */
static void vb__gauss_moments(double lo, double hi, double T, double m[4])
{
    double s = sqrt(2.0 * T);
    double xl = lo / s, xh = hi / s;
    double el = exp(-xl * xl), eh = vb__finite(hi) ? exp(-xh * xh) : 0.0;
    double hl = vb__finite(hi) ? hi : 0.0;
    double d;
    /* difference of erf or of erfc, whichever does not cancel */
    if (xl > 0.5)
        d = erfc(xl) - (vb__finite(hi) ? erfc(xh) : 0.0);
    else
        d = (vb__finite(hi) ? erf(xh) : 1.0) - erf(xl);
    m[0] = s * (VB__SQRTPI / 2.0) * d;
    m[1] = T * (el - eh);
    m[2] = T * (lo * el - hl * eh) + T * m[0];
    m[3] = T * (lo * lo * el - hl * hl * eh) + 2.0 * T * m[1];
}

static double vb__poly_moment(const double p[4], double lo, double hi, double T)
{
    double m[4];
    if (!(hi > lo)) return 0.0;
    vb__gauss_moments(lo, hi, T, m);
    return p[0] * m[0] + p[1] * m[1] + p[2] * m[2] + p[3] * m[3];
}

/* Warr-Huntley I_e*: I = 2 integral_0^inf c <dv^2>(c) exp(-c^2/(2T)) dc in closed form. Between the kinks
   V, c1 = (1+e)V/e and c2 = (2+e)V/e the integrand c <dv^2> is a cubic in c; even the double-bounce term is,
   because its probability (V - v1)/(V + v1) has V + v1 = e (c - V), which cancels the (c - V)/(2c) weight of
   the falling segment. So I_e* is a sum of Gaussian moments (erf and exp): exact to round-off. */
VB_API double vb_ie_warr_huntley(double T, double V, double e_b)
{
    double e = e_b, a = (1.0 + e) * V, E2 = e * e - 1.0;
    double c1 = a / e, c2 = (2.0 + e) * V / e, cut = V + 40.0 * sqrt(T);
    double pr[4], pf[4], p[4], sum = 0.0;
    int i;
    if (V <= 0.0) return -4.0 * (1.0 - e * e) * T * T;
    /* Beyond V + 40 sqrt(T*) the Maxwellian weight is below e^-800 of its peak: nothing there counts. Kinks
       past it (c1, c2 ~ V/e_b for a nearly plastic base, e_b < ~1e-200) move to it, so their segments are
       empty instead of inf * 0. */
    if (c1 > cut) c1 = cut;
    if (c2 > cut) c2 = cut;
    /* [0, V]: always the rising segment, c [(e c + a)^2 - c^2] */
    p[0] = 0.0; p[1] = a * a; p[2] = 2.0 * e * a; p[3] = E2;
    sum += vb__poly_moment(p, 0.0, V, T);
    /* (c+V)/2 * rise = (c+V)/2 [E2 c^2 + 2 e a c + a^2] */
    pr[0] = 0.5 * V * a * a;
    pr[1] = 0.5 * (a * a + 2.0 * e * a * V);
    pr[2] = 0.5 * (2.0 * e * a + E2 * V);
    pr[3] = 0.5 * E2;
    /* [V, c1]: the falling branch always bounces twice: (c-V)/2 [v2^2 - c^2], v2 = a(1+e) - e^2 c */
    {
        double A = a * (1.0 + e), B = e * e; /* v2 = A - B c; v2^2 - c^2 = A^2 - 2AB c + (B^2 - 1) c^2 */
        double q0 = A * A, q1 = -2.0 * A * B, q2 = B * B - 1.0;
        pf[0] = -0.5 * V * q0;
        pf[1] = 0.5 * (q0 - V * q1);
        pf[2] = 0.5 * (q1 - V * q2);
        pf[3] = 0.5 * q2;
        for (i = 0; i < 4; ++i) p[i] = pr[i] + pf[i];
        sum += vb__poly_moment(p, V, c1, T);
    }
    /* [c1, inf): rise + single falling bounce combine to E2 c^3 + (a^2 + 2 e a V) c (no cancellation) */
    p[0] = 0.0; p[1] = a * a + 2.0 * e * a * V; p[2] = 0.0; p[3] = E2;
    sum += vb__poly_moment(p, c1, HUGE_VAL, T);
    /* plus the double-bounce correction on [c1, c2]: (c-V)/2 P2 (v2^2 - v1^2) = (V - v1)(v2 - v1)(v2 + v1)/(2e),
       with V - v1 = (V + a) - e c, v2 - v1 = a(2+e) - e(1+e) c, v2 + v1 = a e + e(1-e) c */
    {
        double al0 = V + a, al1 = -e, be0 = a * (2.0 + e), be1 = -e * (1.0 + e), ga0 = a * e, ga1 = e * (1.0 - e);
        double q0 = al0 * be0, q1 = al0 * be1 + al1 * be0, q2 = al1 * be1, s2e = 0.5 / e;
        p[0] = s2e * q0 * ga0;
        p[1] = s2e * (q0 * ga1 + q1 * ga0);
        p[2] = s2e * (q1 * ga1 + q2 * ga0);
        p[3] = s2e * q2 * ga1;
        sum += vb__poly_moment(p, c1, c2, T);
    }
    return 2.0 * sum;
}

VB_API double vb_ie_richman(double T, double V, double e_b)
{
    return 4.0 * sqrt(T) * sqrt(T + V * V) * (1.0 + e_b) * ((1.0 + e_b) * V * V - (1.0 - e_b) * T);
}

VB_API double vb_ie_kumaran(double T, double V) { return 16.0 * T * V * V; }

/* ------------------------------------------------------------------------------------------------
   Energy input: the sinusoidal base (cut out by VB_NO_SINE)
   ------------------------------------------------------------------------------------------------ */
#ifndef VB_NO_SINE
#define VB__TWOPI (2.0 * VB__PI)
#define VB__HALFPI (0.5 * VB__PI)

/* ------------------------------------------------------------------------------------------------
   One grain on the sinusoidal base. Units inside: peak base velocity U = A0 omega = 1, omega = 1, so the
   base is at sin s with velocity cos s and acceleration -sin s; a grain in free flight (no gravity) keeps
   its velocity v. After an impact at phase s the gap is g(d) = v d - (sin(s+d) - sin s); with w = v - cos s
   the post-impact relative velocity, g(d) = w d + C (d - sin d) + S (1 - cos d), C = cos s, S = sin s,
   written so that short flights (d -> 0, the near-collapse chains) do not cancel.
   ------------------------------------------------------------------------------------------------ */
static double vb__omsin(double d) /* d - sin d without cancellation */
{
    if (fabs(d) < 0.25) {
        double d2 = d * d;
        return d * d2 *
               (1.0 / 6.0 -
                d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0 - d2 * (1.0 / 362880.0 - d2 * (1.0 / 39916800.0 -
                                                                                    d2 / 6227020800.0)))));
    }
    return d - sin(d);
}

static double vb__omcos(double d) /* 1 - cos d without cancellation */
{
    double h = sin(0.5 * d);
    return 2.0 * h * h;
}

/* Collapse test, at an impact in the accelerating half (S < 0) with relative velocity w. In the base frame
   the grain feels an effective gravity alpha(t) = -sin t, concave on (pi, 2 pi), so on [s, s + L] it is at
   least am = min(alpha(s), alpha(s + L)). A flight launched at w then lasts at most 2w/am and (energy
   bound, |alpha'| <= 1) returns at no more than w sqrt(1 + 2w/am^2); so if e_eff = e sqrt(1 + 2w/am^2) < 1
   the remaining flights sum to at most 2w/(am (1 - e_eff)). If that fits in L, the chain is certain to
   end in contact before the base stops accelerating: a collapse, no matter how its tail is resolved. */
static int vb__sine_collapses(double s, double S, double w, double e)
{
    double r = VB__TWOPI - s, a0 = -S, L;
    int k;
    if (w <= 0.0) return 1;
    if (e >= 1.0) return 0;
    L = 4.0 * w / (a0 * (1.0 - e));
    for (k = 0; k < 8; ++k, L *= 2.0) {
        double aL, am, ee;
        if (L > r) L = r;
        aL = -sin(s + L);
        am = aL < a0 ? aL : a0;
        if (am > 0.0) {
            ee = e * sqrt(1.0 + 2.0 * w / (am * am));
            if (ee < 1.0 && 2.0 * w / (am * (1.0 - ee)) <= L) return 1;
        }
        if (L >= r) break;
    }
    return 0;
}

#define VB__SINE_MAX_IMPACTS 20000

/* The impact chain of a grain of velocity -kappa (kappa = c/U) meeting the base at phase s (C = cos s and
   S = sin s passed in, so callers near s = pi/2 keep their precision). Returns the final velocity; *n gets
   the number of impacts, or -1 for a collapse (the grain then leaves at phase 2 pi with velocity 1). */
static double vb__sine_chain(double kappa, double e, double s, double C, double S, int *n_out)
{
    double w = e * (kappa + C), v = C + w; /* v' = u - e (v - u) with v = -kappa, u = C */
    int n = 1;
    s = fmod(s, VB__TWOPI);
    if (s < 0.0) s += VB__TWOPI;
    for (;;) {
        double a, d1, d2, g2, lo, hi, x, prev = HUGE_VAL;
        int it;
        if (v >= 1.0) break; /* faster than the base can ever move: gone */
        if (n > 1) {
            C = cos(s);
            S = sin(s);
        }
        if (S < 0.0 && vb__sine_collapses(s, S, w, e)) {
            *n_out = -1;
            return 1.0;
        }
        if (n >= VB__SINE_MAX_IMPACTS) { /* only e_b = 1 grazing chains get here: it rides out the half-period */
            *n_out = n;
            return 1.0 + w;
        }
        /* The gap has its next maximum where the accelerating base passes v (phase 2 pi - a) and its next
           minimum where the decelerating base falls back to v (phase 2 pi + a), a = arccos v; it is
           monotone between, so the next impact, if any, is bracketed there. */
        a = acos(v);
        d1 = (VB__TWOPI - a) - s;
        if (d1 < 0.0) d1 = 0.0; /* round-off: cos s < v is guaranteed by w > 0 */
        if (d1 > VB__TWOPI - 2.0 * a) d1 = VB__TWOPI - 2.0 * a;
        d2 = d1 + 2.0 * a;
        g2 = w * d2 + C * vb__omsin(d2) + S * vb__omcos(d2);
        if (g2 > 0.0) {
            double k;
            /* missed at the first minimum: a rising grain is never caught (later minima are higher); a
               falling one is, in the first period whose minimum is <= 0 (minima fall by 2 pi |v| each) */
            if (v >= 0.0) break;
            k = ceil(g2 / (-VB__TWOPI * v));
            for (it = 0; it < 4; ++it) {
                d1 += VB__TWOPI * k;
                d2 += VB__TWOPI * k;
                g2 = w * d2 + C * vb__omsin(d2) + S * vb__omcos(d2);
                if (g2 <= 0.0) break;
                k = 1.0;
            }
        }
        /* safeguarded Newton for the root of g on [d1, d2]; the short-flight guess 2w/alpha first */
        lo = d1;
        hi = d2;
        x = 0.5 * (lo + hi);
        if (lo == 0.0 && S < 0.0) {
            double gs = 2.0 * w / (-S);
            if (gs > 0.0 && gs < hi) x = gs;
        }
        for (it = 0; it < 100; ++it) {
            /* sin x once for both g and g' (the same values vb__omsin and vb__omcos would give) */
            double sx = sin(x), oc = vb__omcos(x), os = fabs(x) < 0.25 ? vb__omsin(x) : x - sx;
            double g = w * x + C * os + S * oc;
            double gp = w + C * oc + S * sx;
            double xn, st;
            if (g > 0.0) lo = x;
            else if (g < 0.0) hi = x;
            else break;
            xn = gp < 0.0 ? x - g / gp : 0.5 * (lo + hi);
            if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
            st = fabs(xn - x);
            x = xn;
            if (st <= 1e-15 * x || hi - lo <= 1e-15 * hi) break;
            if (st < 1e-9 * x && st > 0.5 * prev) break; /* round-off floor: Newton no longer halves the step */
            prev = st;
        }
        {
            /* approach speed u - v = -g'(x), without cancellation; the impact adds (1+e) of it */
            double ap = -(w + C * vb__omcos(x) + S * sin(x));
            if (ap < 0.0) ap = 0.0;
            s = fmod(s + x, VB__TWOPI);
            w = e * ap;
            v += (1.0 + e) * ap;
        }
        ++n;
    }
    *n_out = n;
    return v;
}

VB_API double vb_sine_exit_speed(double c, double V, double e_b, double phase, int *n_impacts)
{
    double U = VB__SQRT2 * V, v;
    int n = 0;
    if (!(V > 0.0)) { /* motionless base: one bounce */
        if (n_impacts) *n_impacts = 1;
        return e_b * c;
    }
    v = vb__sine_chain(c / U, e_b, phase, cos(phase), sin(phase), &n);
    if (n_impacts) *n_impacts = n;
    return U * v;
}

/* ------------------------------------------------------------------------------------------------
   <Delta v^2> as an integral over the first-contact phase. A grain at -kappa meets the base first at the
   phases where h(s) = kappa s + sin s reaches a new running maximum (uniform arrival times = uniform levels
   of h), with density h'(s)/(2 pi kappa) = (kappa + cos s)/(2 pi kappa): the approach-speed weighting. For
   kappa >= 1 that is the whole period; for kappa < 1 the phases behind the crest are shadowed and the set
   is [s_r - 2 pi, s_m], s_m = arccos(-kappa) (the grazing contact) and h(s_r) = h(s_m). It is integrated in
   y = s - pi/2, where the weight kappa - sin y stays accurate for tiny kappa.
   The exit speed is continuous in the phase but has square-root kinks where one impact of the chain
   becomes a grazing one, i.e. where the number of impacts changes, and those accumulate at the edges of
   the collapse region. So: classify phases by their impact count (collapse = one class), locate every
   change on a 64-cell grid by bisection to 1e-12 of the range, and integrate each piece by tanh-sinh, which
   is insensitive to the endpoint square roots; a piece that does not converge is split (a change hidden
   between grid points) unless its levels already agree to the chains' noise floor. Counts above VB__SINE_NSIG (the accumulating tail next to a
   collapse region, where the exit speed is within a few % of the collapse value) are one class,
   integrated by a level-5 rule without refinement: its kinks are small, the tail contributes <~1e-6.
   ------------------------------------------------------------------------------------------------ */
#define VB__SINE_NSIG 40
#define VB__SINE_GRID 64
#define VB__SINE_MAX_BREAKS 512
#define VB__SINE_LOC 1e-12   /* class changes located to this fraction of the phase range */
#define VB__SINE_NOISE 5e-10 /* relative level-to-level change of a piece taken as the chains' noise floor */

typedef struct vb__sine_ctx {
    double kappa, e;
    int small; /* 1: variable y = s - pi/2 (kappa < 1), 0: variable s */
    double brk[VB__SINE_MAX_BREAKS];
    int n_brk;
    double loc_tol; /* width to which class changes are located */
    double last_diff, last_abs; /* the last tanh-sinh: its last level-to-level change, its integral of |f| */
    long evals;  /* chains followed */
    long budget; /* refinement stops when evals exceed it (bounded cost at structural points) */
} vb__sine_ctx;

static int vb__sine_class(int n) { return n < 0 ? -1 : (n > VB__SINE_NSIG ? VB__SINE_NSIG + 1 : n); }

static double vb__sine_integrand(vb__sine_ctx *P, double x, int *cls)
{
    double s, C, S, wt, v;
    int n;
    if (P->small) {
        s = VB__HALFPI + x;
        C = -sin(x);
        S = cos(x);
        wt = P->kappa - sin(x);
    } else {
        s = x;
        C = cos(x);
        S = sin(x);
        wt = P->kappa + C;
    }
    v = vb__sine_chain(P->kappa, P->e, s, C, S, &n);
    ++P->evals;
    if (cls) *cls = vb__sine_class(n);
    return wt * (v * v - P->kappa * P->kappa);
}

/* Record the class changes in [a, b] (classes sa at a, sb at b), left to right. */
static void vb__sine_locate(vb__sine_ctx *P, double a, int sa, double b, int sb, int depth)
{
    while (b - a > P->loc_tol) {
        double m = 0.5 * (a + b);
        int sm;
        if (!(m > a && m < b)) break;
        vb__sine_integrand(P, m, &sm);
        if (sm == sa) {
            a = m;
        } else if (sm == sb || depth > 40) {
            b = m;
        } else { /* a third class: the left half holds a change of its own */
            vb__sine_locate(P, a, sa, m, sm, depth + 1);
            a = m;
            sa = sm;
        }
    }
    if (P->n_brk < VB__SINE_MAX_BREAKS) P->brk[P->n_brk++] = 0.5 * (a + b);
}

/* tanh-sinh on [a, b] up to level maxlvl (step 2^-level); *ok when two levels agree to tol (absolute).
   Nodes are placed by their distance from the nearer end, so none lands on a located break. */
static double vb__sine_tanhsinh(vb__sine_ctx *P, double a, double b, double tol, int maxlvl, int *ok)
{
    double hw = 0.5 * (b - a), h = 1.0, sum, asum, prev = 0.0, I = 0.0;
    int lvl, k;
    sum = VB__HALFPI * vb__sine_integrand(P, 0.5 * (a + b), NULL);
    asum = fabs(sum);
    *ok = 0;
    for (lvl = 0; lvl <= maxlvl; ++lvl) {
        int step = lvl == 0 ? 1 : 2;
        for (k = 1;; k += step) {
            double t = k * h, u = VB__HALFPI * sinh(t), ch = cosh(u), wgt = VB__HALFPI * cosh(t) / (ch * ch);
            double dist = hw * 2.0 / (1.0 + exp(2.0 * u)); /* hw (1 - tanh u) */
            if (t > 3.2 || wgt < 1e-20) break;
            double fa = vb__sine_integrand(P, a + dist, NULL), fb = vb__sine_integrand(P, b - dist, NULL);
            sum += wgt * (fa + fb);
            asum += wgt * (fabs(fa) + fabs(fb));
        }
        I = hw * h * sum;
        if (lvl >= 2 && fabs(I - prev) <= tol) {
            *ok = 1;
            return I;
        }
        P->last_diff = I - prev;
        P->last_abs = hw * h * asum;
        prev = I;
        h *= 0.5;
    }
    return I;
}

static double vb__sine_piece(vb__sine_ctx *P, double a, double b, double tol, int depth)
{
    int ok, cls;
    double I, m = 0.5 * (a + b);
    vb__sine_integrand(P, m, &cls);
    if (cls > VB__SINE_NSIG) return vb__sine_tanhsinh(P, a, b, tol, 5, &ok);
    I = vb__sine_tanhsinh(P, a, b, tol, 6, &ok);
    if (ok || depth >= 14 || P->evals > P->budget) return I;
    /* levels that agree to VB__SINE_NOISE of the piece are at the chains' own noise floor (near-grazing
       impacts are found only to ~1e-9 in time): splitting would not reduce that, only multiply the cost */
    if (fabs(P->last_diff) <= VB__SINE_NOISE * P->last_abs) return I;
    /* a change hidden between two grid points of one class: split */
    return vb__sine_piece(P, a, m, 0.5 * tol, depth + 1) + vb__sine_piece(P, m, b, 0.5 * tol, depth + 1);
}

/* D(kappa) = <Delta v^2>/U^2 for a grain arriving at kappa = c/U. */
static double vb__sine_D(double kappa, double e)
{
    vb__sine_ctx P;
    double ta, tb, x[VB__SINE_GRID + 1], mass = 0.0, tol, sum = 0.0;
    int cls[VB__SINE_GRID + 1], i;
    if (kappa >= (2.0 + e) / e) /* one impact at every phase: (e^2-1) kappa^2 + (1+e)(1+3e) <u^2>, <u^2> = 1/2 */
        return (e * e - 1.0) * kappa * kappa + 0.5 * (1.0 + e) * (1.0 + 3.0 * e);
    if (!(kappa > 0.0)) return 0.0;
    P.kappa = kappa;
    P.e = e;
    P.n_brk = 0;
    P.evals = 0;
    P.budget = 400000;
    if (kappa < 1.0) {
        /* y_r: kappa (y - y_m + 2 pi) = cos y_m - cos y, the first point of the next rising flank that
           regains the crest's level; bisection on the monotone difference */
        double ym = asin(kappa), lo = -VB__PI - ym, hi = ym;
        for (i = 0; i < 200 && hi - lo > 1e-16 * (fabs(hi) + fabs(lo)); ++i) {
            double m = 0.5 * (lo + hi);
            double F = kappa * (m - ym + VB__TWOPI) + 2.0 * sin(0.5 * (ym + m)) * sin(0.5 * (ym - m));
            if (F > 0.0) hi = m;
            else lo = m;
        }
        P.small = 1;
        ta = 0.5 * (lo + hi);
        tb = ym;
    } else {
        P.small = 0;
        ta = 0.0;
        tb = VB__TWOPI;
    }
    for (i = 0; i <= VB__SINE_GRID; ++i) {
        x[i] = ta + (tb - ta) * i / VB__SINE_GRID;
        mass += fabs(vb__sine_integrand(&P, x[i], &cls[i]));
    }
    tol = 1e-11 * mass * (tb - ta) / (VB__SINE_GRID + 1); /* absolute, against the integral of |integrand|; round-off in the chains floors the level-to-level difference near 1e-13 of it, so do not ask for less */
    /* a square-root kink misplaced by d moves the integral by ~d^(3/2) of the integrand's scale: 1e-18 here */
    P.loc_tol = VB__SINE_LOC * (tb - ta);
    P.brk[P.n_brk++] = ta;
    for (i = 0; i < VB__SINE_GRID; ++i)
        if (cls[i] != cls[i + 1]) vb__sine_locate(&P, x[i], cls[i], x[i + 1], cls[i + 1], 0);
    P.brk[P.n_brk++] = tb;
    for (i = 0; i + 1 < P.n_brk; ++i)
        if (P.brk[i + 1] > P.brk[i]) sum += vb__sine_piece(&P, P.brk[i], P.brk[i + 1], tol * (P.brk[i + 1] - P.brk[i]) / (tb - ta), 0);
    return sum / (VB__TWOPI * kappa);
}

VB_API double vb_sine_delta_v2(double c, double V, double e_b)
{
    double U2 = 2.0 * V * V;
    if (!(V > 0.0)) return (e_b * e_b - 1.0) * c * c;
    if (!(c > 0.0)) return 0.0;
    return U2 * vb__sine_D(c / (VB__SQRT2 * V), e_b);
}

/* ------------------------------------------------------------------------------------------------
   The fixed rule for Ghat(th) = 2 int_0^inf x e^{-x^2/2th} D(x) dx (x = c/U, th = T/U^2), shared by
   vb_ie_sine and the table, so that the table interpolates exactly what vb_ie_sine computes:
   - x < 1/4 in t = sqrt x (D ~ 2 pi (1+e)^2 x (1 + O(sqrt x)) is smooth in t): geometric panels of ratio
     2^(1/4) from t = 2^-22 (th down to 5e-13 has its mass well above) to 1/2, Gauss-Legendre 10 each. D/x is
     analytic in t there (slow grains land on the crest, whose parabola makes the chain self-similar in t), so
     D at these nodes comes from a Chebyshev interpolant of D/x in t on [0, 1/2] through VB__SINE_T_CHEB
     phase quadratures instead of 840; it is accepted only if it matches the phase quadrature at
     VB__SINE_T_CHECK nodes spread over the range to VB__SINE_T_TOL (else every node is computed);
   - 1/4 <= x < x_tail = (2+e)/e: panels of width <= 0.02, Gauss-Legendre 4 each (D has slope kinks at
     structural changes near x ~ 0.7-2.3 that are not located: this sets the rule's accuracy, ~1e-7);
   - x >= x_tail: D is the one-impact quadratic, integrated in closed form.
   ------------------------------------------------------------------------------------------------ */
#define VB__SINE_A_PANELS 84 /* 21 octaves in t, 4 panels each */
#define VB__SINE_A_GL 10
#define VB__SINE_B_GL 4
#define VB__SINE_B_H 0.02
#define VB__SINE_B_MAX 300 /* panels above x = 1/4 (wider than 0.02 only for e_b < 0.38) */
#define VB__SINE_MAX_NODES (VB__SINE_A_PANELS * VB__SINE_A_GL + VB__SINE_B_MAX * VB__SINE_B_GL)
#define VB__SINE_T_CHEB VB_IE_TABLE_NEAR /* 20 Chebyshev points for D/x in t on [0, 1/2]: its coefficients reach the phase
                              quadrature's noise (~1e-12 relative) by degree ~14 for every e_b */
#define VB__SINE_T_CHECK 4 /* rule nodes where the interpolant is checked against the phase quadrature */
#define VB__SINE_T_TOL 1e-10 /* accepted relative deviation there (10x above that noise) */

static void vb__gauss_legendre(int n, double *x, double *w)
{
    int i, j, it;
    for (i = 0; i < (n + 1) / 2; ++i) {
        double z = cos(VB__PI * (i + 0.75) / (n + 0.5)), pp = 1.0;
        for (it = 0; it < 100; ++it) {
            double p1 = 1.0, p2 = 0.0, z1;
            for (j = 0; j < n; ++j) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j + 1.0) * z * p2 - j * p3) / (j + 1.0);
            }
            pp = n * (z * p1 - p2) / (z * z - 1.0);
            z1 = z;
            z = z1 - p1 / pp;
            if (fabs(z - z1) <= 1e-16) break;
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = w[n - 1 - i] = 2.0 / ((1.0 - z * z) * pp * pp);
    }
}

typedef struct vb__sine_rule {
    double ga[VB__SINE_A_GL], wa[VB__SINE_A_GL], gb[VB__SINE_B_GL], wb[VB__SINE_B_GL];
    double e, xt, hb; /* x_tail, panel width above x = 1/4 */
    int nb, n;        /* panels above 1/4, nodes in all */
    double tc[VB__SINE_T_CHEB]; /* Chebyshev coefficients of D(t^2)/t^2 on t in [0, 1/2] */
    double t_err;     /* worst relative deviation of that interpolant at the check nodes */
    int t_ok;         /* 1: D below x = 1/4 from the interpolant; 0: from the phase quadrature */
} vb__sine_rule;

/* Node i: x and weight wx with sum wx f(x) ~ int_0^x_tail f(x) dx. */
static void vb__sine_rule_node(const vb__sine_rule *R, int i, double *x, double *wx)
{
    if (i < VB__SINE_A_PANELS * VB__SINE_A_GL) { /* t = sqrt x in [2^-(k/4), 2^-((k-1)/4)] / 2: dx = 2 t dt */
        int k = VB__SINE_A_PANELS - i / VB__SINE_A_GL, j = i % VB__SINE_A_GL;
        double ta = 0.5 * pow(2.0, -0.25 * k), tb = 0.5 * pow(2.0, -0.25 * (k - 1));
        double t = 0.5 * (ta + tb) + 0.5 * (tb - ta) * R->ga[j];
        *x = t * t;
        *wx = 0.5 * (tb - ta) * R->wa[j] * 2.0 * t;
    } else {
        int q = i - VB__SINE_A_PANELS * VB__SINE_A_GL, k = q / VB__SINE_B_GL, j = q % VB__SINE_B_GL;
        *x = 0.25 + R->hb * (k + 0.5 + 0.5 * R->gb[j]);
        *wx = 0.5 * R->hb * R->wb[j];
    }
}

/* D(x)/x below x = 1/4 from the interpolant's coefficients tc, at s = 4 sqrt(x) - 1 */
static double vb__sine_small_P(const double *tc, double s)
{
    double b1 = 0.0, b2 = 0.0;
    int k;
    for (k = VB__SINE_T_CHEB - 1; k >= 1; --k) {
        double b0 = 2.0 * s * b1 - b2 + tc[k];
        b2 = b1;
        b1 = b0;
    }
    return s * b1 - b2 + 0.5 * tc[0];
}

static double vb__sine_small_D(const vb__sine_rule *R, double x) /* D below x = 1/4 from the interpolant */
{
    return x * vb__sine_small_P(R->tc, 4.0 * sqrt(x) - 1.0);
}

/* The interpolant of D/x in t and its check (VB__SINE_T_CHEB + VB__SINE_T_CHECK phase quadratures). */
static void vb__sine_rule_small(vb__sine_rule *R)
{
    double f[VB__SINE_T_CHEB];
    int k, m, N = VB__SINE_T_CHEB, nA = VB__SINE_A_PANELS * VB__SINE_A_GL;
    for (k = 0; k < N; ++k) { /* Chebyshev points of the first kind in t */
        double t = 0.25 * (cos(VB__PI * (k + 0.5) / N) + 1.0);
        f[k] = vb__sine_D(t * t, R->e) / (t * t);
    }
    for (m = 0; m < N; ++m) {
        double acc = 0.0;
        for (k = 0; k < N; ++k) acc += f[k] * cos(VB__PI * m * (k + 0.5) / N);
        R->tc[m] = 2.0 * acc / N;
    }
    /* check nodes: the top node, then every (nA / VB__SINE_T_CHECK)-th below it, i.e. t from 1/2 down by
       factors of ~2^5: where D/x varies most, and deep in the asymptotic range */
    R->t_err = 0.0;
    for (k = 0; k < VB__SINE_T_CHECK; ++k) {
        double x, wx, d, r;
        vb__sine_rule_node(R, nA - 1 - k * (nA / VB__SINE_T_CHECK), &x, &wx);
        d = vb__sine_D(x, R->e);
        r = fabs(vb__sine_small_D(R, x) - d) / fabs(d);
        if (!(r <= R->t_err)) R->t_err = r; /* NaN-safe */
    }
    R->t_ok = R->t_err <= VB__SINE_T_TOL;
}

static void vb__sine_rule_init(vb__sine_rule *R, double e)
{
    vb__gauss_legendre(VB__SINE_A_GL, R->ga, R->wa);
    vb__gauss_legendre(VB__SINE_B_GL, R->gb, R->wb);
    R->e = e;
    R->xt = (2.0 + e) / e;
    R->nb = (int)ceil((R->xt - 0.25) / VB__SINE_B_H);
    if (R->nb > VB__SINE_B_MAX) R->nb = VB__SINE_B_MAX;
    R->hb = (R->xt - 0.25) / R->nb;
    R->n = VB__SINE_A_PANELS * VB__SINE_A_GL + R->nb * VB__SINE_B_GL;
    vb__sine_rule_small(R);
}

/* D at node i (abscissa x): the interpolant below x = 1/4 when it passed its check, else the phase quadrature. */
static double vb__sine_node_D(const vb__sine_rule *R, int i, double x)
{
    if (i < VB__SINE_A_PANELS * VB__SINE_A_GL && R->t_ok) return vb__sine_small_D(R, x);
    return vb__sine_D(x, R->e);
}

/* Ghat(th) = 2 int x e^{-x^2/2th} D(x) dx by the rule, D at its nodes given (NULL: compute them), plus the
   one-impact tail beyond x_tail in closed form. */
static double vb__sine_Ghat(const vb__sine_rule *R, double th, const double *D)
{
    double e = R->e, xt = R->xt, A = e * e - 1.0, B = 0.5 * (1.0 + e) * (1.0 + 3.0 * e), s = 0.0;
    int i;
    for (i = 0; i < R->n; ++i) {
        double x, wx, q;
        vb__sine_rule_node(R, i, &x, &wx);
        q = x * x / (2.0 * th);
        if (q < 745.0) s += wx * x * exp(-q) * (D ? D[i] : vb__sine_node_D(R, i, x));
    }
    /* 2 int_xt^inf x e^{-x^2/2th} (A x^2 + B) dx = 2 th e^{-xt^2/2th} [A (xt^2 + 2 th) + B] */
    return 2.0 * s + 2.0 * th * exp(-xt * xt / (2.0 * th)) * (A * (xt * xt + 2.0 * th) + B);
}

/* I_e*(T, V) = V^4 4 Ghat(T/2V^2) far above the rule's scale: with a = V^2/T = 1/(2 th), e^{-a x^2} expanded
   under the sum, sum_k (-a)^k/k! m[k] with the moments m[k] = sum wx x^(2k+1) D(x), k < VB_IE_TABLE_FAR, plus
   the tail as in vb__sine_Ghat; the rule's value in closed form where a x_tail^2 <= VB__SINE_FAR_AX2 (the
   dropped terms are then below (a x_tail^2)^8/8! ~ 1e-15 of the sum). Written in T and V^2 so that theta^2
   does not overflow where V^4 G is finite; where V^4 itself overflows, the sign of G decides. */
#define VB__SINE_FAR_AX2 0.05
static double vb__sine_far_ie(double e, const double *m, double T, double V2)
{
    double xt = (2.0 + e) / e, A = e * e - 1.0, B = 0.5 * (1.0 + e) * (1.0 + 3.0 * e), a = V2 / T, S;
    double loss = A != 0.0 ? A * (xt * xt * T * V2 + T * T) : 0.0; /* e_b = 1: none, even where T^2 overflows */
    int k;
    if (!(V2 * V2 <= DBL_MAX)) { /* V^4 overflows: +-infinity, as the exact evaluation gives */
        double g = vb__sine_far_ie(e, m, T / V2, 1.0);
        return g > 0.0 ? HUGE_VAL : g < 0.0 ? -HUGE_VAL : 0.0;
    }
    for (S = m[VB_IE_TABLE_FAR - 1], k = VB_IE_TABLE_FAR - 1; k >= 1; --k) S = m[k - 1] - a / k * S; /* Horner in -a */
    return 8.0 * (V2 * V2) * S + 4.0 * exp(-xt * xt * a) * (loss + B * T * V2);
}

/* Above this theta the moments give the rule in closed form (vb__sine_far_ie): the domain's end, or later for
   e_b below ~3e-4, whose one-impact threshold x_tail = (2 + e_b)/e_b lies beyond 7000. */
static double vb__sine_far_theta(double e)
{
    double xt = (2.0 + e) / e;
    return vb__max(VB_IE_TABLE_THETA_HI, xt * xt / VB__SINE_FAR_AX2);
}

/* I_e*(T, V) far below the rule's scale (T/V^2 <= 1e-12: only x below ~1e-5 counts), from the interpolant
   of D(x)/x = P(4 sqrt(x) - 1): with x = sqrt(2 th) w^2, Ghat = 8 th sqrt(2 th) int_0^inf w^5 e^{-w^4} P dw,
   an entire integrand, by 32-point Gauss-Legendre on [0, 2.6] (e^{-2.6^4} < 1e-19); I_e* = 16 V T^(3/2)
   times that integral. */
static double vb__sine_near_ie(const double *tc, double T, double V)
{
    double gx[32], gw[32], q = sqrt(sqrt(T) / V), W = 2.6, s = 0.0;
    int i;
    vb__gauss_legendre(32, gx, gw);
    for (i = 0; i < 32; ++i) {
        double w = 0.5 * W * (gx[i] + 1.0), w4 = w * w * w * w;
        s += gw[i] * w4 * w * exp(-w4) * vb__sine_small_P(tc, 4.0 * q * w - 1.0);
    }
    return 16.0 * V * T * sqrt(T) * 0.5 * W * s;
}

VB_API double vb_ie_sine(double T, double V, double e_b)
{
    vb__sine_rule R;
    double U2 = 2.0 * V * V;
    /* outside its domain NaN at once (the rule would spend seconds to reach it) */
    if (!vb__finite(T) || !vb__finite(V) || !vb__finite(e_b) || !(T > 0.0) || !(V >= 0.0) || !(e_b > 0.0) || !(e_b <= 1.0))
        return VB__NAN;
    if (!(V > 0.0)) return -4.0 * (1.0 - e_b * e_b) * T * T;
    vb__sine_rule_init(&R, e_b);
    return U2 * U2 * vb__sine_Ghat(&R, T / U2, NULL);
}
#endif /* VB_NO_SINE */

/* ------------------------------------------------------------------------------------------------
   Energy input: tables of I_e*
   ------------------------------------------------------------------------------------------------ */
/* The smooth scale sigma(theta) > 0 carrying G's asymptotes (see the declarations). */
static double vb__ie_sigma(int kind, double e, double th)
{
    double loss = 4.0 * (1.0 - e * e) * th * th;
    if (kind == VB_IE_SINE) {
        double r = sqrt(th);
        return 4.0 * VB__PI * sqrt(VB__PI) * (1.0 + e) * (1.0 + e) * th * r / (1.0 + r) + loss;
    }
    return 2.0 * (1.0 + e) * (1.0 + e) * th + loss;
}

static double vb__ie_cheb(const double *c, double s) /* Clenshaw for sum' c_k T_k(s) */
{
    double b1 = 0.0, b2 = 0.0, s2 = 2.0 * s;
    int k;
    for (k = VB_IE_TABLE_NCOEF - 1; k >= 1; --k) {
        double b0 = s2 * b1 - b2 + c[k];
        b2 = b1;
        b1 = b0;
    }
    return s * b1 - b2 + 0.5 * c[0];
}

/* G from the table for theta inside the domain (no checks). */
static double vb__ie_table_inside(const vb_ie_table *t, double th)
{
    double p = (log(th) - t->u_lo) * t->inv_du;
    int j = (int)p;
    if (j < 0) j = 0;
    if (j > VB_IE_TABLE_PIECES - 1) j = VB_IE_TABLE_PIECES - 1;
    return vb__ie_cheb(t->coef[j], 2.0 * (p - j) - 1.0) * vb__ie_sigma(t->kind, t->e_b, th);
}

/* The exact G behind a table: WH in closed form; the sine from its rule (D at the rule's nodes given). */
typedef struct vb__ie_exact {
    int kind;
    double e;
#ifndef VB_NO_SINE
    const vb__sine_rule *R;
    const double *D;
#endif
} vb__ie_exact;

static double vb__ie_exact_G(const vb__ie_exact *X, double th)
{
#ifndef VB_NO_SINE
    if (X->kind == VB_IE_SINE) return 4.0 * vb__sine_Ghat(X->R, 0.5 * th, X->D); /* G(th) = 4 Ghat(th/2) */
#endif
    return vb_ie_warr_huntley(th, 1.0, X->e);
}

/* I_e*(T, V) outside a table's domain (theta = T/V^2): WH's closed form; the sine's rule in closed form
   above the domain, from its interpolant below it. Where that interpolant failed its check (seen only for
   e_b <= 0.001) the rule's own quadrature would cost seconds a call, so below the domain the table's end
   is carried by sigma's theta^(3/2) asymptote instead (relative error O(theta_lo^(1/4)) ~ 1e-3, on an input
   ~1e-17 V^4 that only a guess ever asks for). */
static double vb__ie_table_outside(const vb_ie_table *t, double T, double V)
{
#ifndef VB_NO_SINE
    if (t->kind == VB_IE_SINE) {
        double V2 = V * V, lo = VB_IE_TABLE_THETA_LO;
        if (!(V > 0.0)) return vb_ie_sine(T, V, t->e_b); /* a motionless base: closed form */
        if (T / V2 > VB_IE_TABLE_THETA_HI) /* the rule itself between the domain and the moments' reach */
            return T / V2 >= vb__sine_far_theta(t->e_b) ? vb__sine_far_ie(t->e_b, t->far_m, T, V2) : vb_ie_sine(T, V, t->e_b);
        if (t->near_ok) return vb__sine_near_ie(t->near_c, T, V);
        return V2 * V2 * vb__ie_table_inside(t, lo) * (vb__ie_sigma(t->kind, t->e_b, T / V2) / vb__ie_sigma(t->kind, t->e_b, lo));
    }
#endif
    return vb_ie_warr_huntley(T, V, t->e_b);
}

/* G(theta) of a built table anywhere: inside the domain from the pieces, outside as vb__ie_table_outside. */
static double vb__ie_table_G_any(const vb_ie_table *t, double th)
{
    if (th >= VB_IE_TABLE_THETA_LO && th <= VB_IE_TABLE_THETA_HI) return vb__ie_table_inside(t, th);
    return vb__ie_table_outside(t, th, 1.0);
}

/* The sign change of G (positive at small theta) for e_b < 1: bisection in ln theta on what the table
   evaluates, inside the domain or (e_b within ~2e-9 of 1) above it; HUGE_VAL for e_b = 1. */
static double vb__ie_table_sign_change(const vb_ie_table *t)
{
    double lo = log(VB_IE_TABLE_THETA_LO), hi = log(VB_IE_TABLE_THETA_HI);
    int it;
    if (!(t->e_b < 1.0)) return HUGE_VAL;
    while (!(vb__ie_table_G_any(t, exp(hi)) < 0.0)) { /* G ~ -4 (1 - e_b^2) theta^2 eventually: one exists */
        lo = hi;
        hi += log(10.0);
        if (hi > 690.0) return HUGE_VAL; /* not below 1e300: never met for a double e_b < 1 */
    }
    for (it = 0; it < 200 && hi - lo > 1e-15 * fabs(hi) + 1e-300; ++it) {
        double mid = 0.5 * (lo + hi);
        if (vb__ie_table_G_any(t, exp(mid)) > 0.0) lo = mid;
        else hi = mid;
    }
    return exp(lo);
}

static int vb__ie_table_fill(vb_ie_table *t, const vb__ie_exact *X)
{
    double ulo = log(VB_IE_TABLE_THETA_LO), uhi = log(VB_IE_TABLE_THETA_HI), du = (uhi - ulo) / VB_IE_TABLE_PIECES;
    double f[VB_IE_TABLE_NCOEF], worst = 0.0;
    int j, k, m, N = VB_IE_TABLE_NCOEF;
    t->u_lo = ulo;
    t->inv_du = 1.0 / du;
    for (j = 0; j < VB_IE_TABLE_PIECES; ++j) {
        for (k = 0; k < N; ++k) { /* Chebyshev points of the first kind */
            double s = cos(VB__PI * (k + 0.5) / N), th = exp(ulo + du * (j + 0.5 * (s + 1.0)));
            f[k] = vb__ie_exact_G(X, th) / vb__ie_sigma(t->kind, t->e_b, th);
        }
        for (m = 0; m < N; ++m) {
            double acc = 0.0;
            for (k = 0; k < N; ++k) acc += f[k] * cos(VB__PI * m * (k + 0.5) / N);
            t->coef[j][m] = 2.0 * acc / N;
        }
    }
    /* measured error at 8 off-node points per piece */
    for (j = 0; j < VB_IE_TABLE_PIECES; ++j)
        for (k = 0; k < 8; ++k) {
            double th = exp(ulo + du * (j + (k + 0.37) / 8.0)), g = vb__ie_exact_G(X, th);
            double err = fabs(vb__ie_table_inside(t, th) - g) / vb__max(fabs(g), 0.1 * vb__ie_sigma(t->kind, t->e_b, th));
            if (!(err <= worst)) worst = err; /* NaN-safe */
        }
    t->max_err = worst;
    t->theta_crit = vb__ie_table_sign_change(t);
    return vb__finite(worst) ? VB_OK : VB_ERR_NONFINITE;
}

VB_API int vb_ie_table_init(vb_ie_table *t, vb_ie_kind kind, double e_b)
{
    vb__ie_exact X;
    if (!t || !vb__finite(e_b) || !(e_b > 0.0) || !(e_b <= 1.0) || (kind != VB_IE_WARR_HUNTLEY && kind != VB_IE_SINE))
        return VB_ERR_INVALID_ARGUMENT;
#ifdef VB_NO_SINE
    if (kind == VB_IE_SINE) return VB_ERR_COMPILED_OUT;
#endif
    memset(t, 0, sizeof *t);
    t->kind = (int)kind;
    t->e_b = e_b;
    X.kind = (int)kind;
    X.e = e_b;
#ifndef VB_NO_SINE
    X.R = NULL;
    X.D = NULL;
    if (kind == VB_IE_SINE) {
        /* D at the rule's nodes once (the costly part: ~1500 phase quadratures), then every theta is a sum */
        vb__sine_rule R;
        double D[VB__SINE_MAX_NODES]; /* 17 KiB of stack, only while building */
        int i, st;
        vb__sine_rule_init(&R, e_b);
        for (i = 0; i < R.n; ++i) {
            double x, wx;
            vb__sine_rule_node(&R, i, &x, &wx);
            D[i] = vb__sine_node_D(&R, i, x);
        }
        /* what the table needs outside its domain: the rule's moments above, its interpolant below */
        for (i = 0; i < R.n; ++i) {
            double x, wx, w;
            int k;
            vb__sine_rule_node(&R, i, &x, &wx);
            for (w = wx * x * D[i], k = 0; k < VB_IE_TABLE_FAR; ++k, w *= x * x) t->far_m[k] += w;
        }
        memcpy(t->near_c, R.tc, sizeof t->near_c);
        t->near_ok = R.t_ok;
        X.R = &R;
        X.D = D;
        st = vb__ie_table_fill(t, &X);
        /* the interpolated D below x = 1/4 is part of what the table stands for: its measured deviation too */
        if (R.t_ok && !(R.t_err <= t->max_err)) t->max_err = R.t_err;
        return st;
    }
#endif
    return vb__ie_table_fill(t, &X);
}

VB_API double vb_ie_table_G(const vb_ie_table *t, double theta)
{
    return vb__ie_table_G_any(t, theta);
}

VB_API double vb_ie_table_eval(const vb_ie_table *t, double T, double V)
{
    double V2 = V * V, th;
    if (V2 > 0.0) {
        th = T / V2;
        if (th >= VB_IE_TABLE_THETA_LO && th <= VB_IE_TABLE_THETA_HI) return V2 * V2 * vb__ie_table_inside(t, th);
    }
    return vb__ie_table_outside(t, T, V);
}

VB_API double vb_ie_table_critical_T(const vb_ie_table *t, double V)
{
    return vb__finite(t->theta_crit) ? t->theta_crit * V * V : HUGE_VAL;
}

/* The fields a lookup's arithmetic rests on (kind, e_b, the grid): with these right no lookup is undefined;
   a wrong coefficient can only give a wrong (possibly non-finite) number. Cheap: the solver checks it. */
static int vb__ie_table_grid_ok(const vb_ie_table *t)
{
    double ulo = log(VB_IE_TABLE_THETA_LO), idu = VB_IE_TABLE_PIECES / (log(VB_IE_TABLE_THETA_HI) - ulo);
    if (t->kind != VB_IE_WARR_HUNTLEY && t->kind != VB_IE_SINE) return 0;
#ifdef VB_NO_SINE
    if (t->kind == VB_IE_SINE) return 0;
#endif
    return vb__finite(t->e_b) && t->e_b > 0.0 && t->e_b <= 1.0 && vb__finite(t->u_lo) && vb__finite(t->inv_du) &&
           fabs(t->u_lo - ulo) <= 1e-13 * fabs(ulo) && fabs(t->inv_du - idu) <= 1e-13 * idu;
}

VB_API int vb_ie_table_check(const vb_ie_table *t)
{
    const double *c;
    int i, n = VB_IE_TABLE_PIECES * VB_IE_TABLE_NCOEF;
    if (!t || !vb__ie_table_grid_ok(t)) return VB_ERR_INVALID_ARGUMENT;
    /* G/sigma lies within [-2, 2] for both kinds, so no Chebyshev coefficient of a build exceeds 4 in size */
    for (c = &t->coef[0][0], i = 0; i < n; ++i)
        if (!vb__finite(c[i]) || !(fabs(c[i]) <= 1e3)) return VB_ERR_INVALID_ARGUMENT;
    for (i = 0; i < VB_IE_TABLE_FAR; ++i) { /* D ~ x^2 up to x_tail = (2 + e_b)/e_b: |m_k| stays below ~x_tail^(2k+4) */
        double xt = (2.0 + t->e_b) / t->e_b;
        if (!vb__finite(t->far_m[i]) || !(fabs(t->far_m[i]) <= 100.0 * pow(xt, 2.0 * i + 4.0))) return VB_ERR_INVALID_ARGUMENT;
    }
    for (i = 0; i + 1 < VB_IE_TABLE_PIECES; ++i) { /* the pieces of a smooth G/sigma meet (to ~1e-12) */
        double a = vb__ie_cheb(t->coef[i], 1.0), b = vb__ie_cheb(t->coef[i + 1], -1.0);
        if (!(fabs(a - b) <= 1e-9 * vb__max(fabs(a), 0.1))) return VB_ERR_INVALID_ARGUMENT;
    }
    for (i = 0; i < VB_IE_TABLE_NEAR; ++i)
        if (!vb__finite(t->near_c[i]) || !(fabs(t->near_c[i]) <= 1e6)) return VB_ERR_INVALID_ARGUMENT;
    if ((t->near_ok != 0 && t->near_ok != 1) || !vb__finite(t->max_err) || !(t->max_err >= 0.0) ||
        !(t->max_err < 1e-6) || !vb__finite(t->build_s))
        return VB_ERR_INVALID_ARGUMENT;
    if (t->e_b < 1.0) { /* the sign change, where a build puts it */
        double th = t->theta_crit;
        if (!vb__finite(th) || !(th > 0.0) || !(vb__ie_table_G_any(t, th * (1.0 - 1e-9)) > 0.0) ||
            !(vb__ie_table_G_any(t, th * (1.0 + 1e-9)) < 0.0))
            return VB_ERR_INVALID_ARGUMENT;
    } else if (vb__finite(t->theta_crit) || !(t->theta_crit > 0.0)) {
        return VB_ERR_INVALID_ARGUMENT;
    }
    if (t->kind == VB_IE_WARR_HUNTLEY) {
        for (i = 0; i < VB_IE_TABLE_FAR; ++i)
            if (t->far_m[i] != 0.0) return VB_ERR_INVALID_ARGUMENT;
        if (t->near_ok) return VB_ERR_INVALID_ARGUMENT;
        for (i = 0; i <= 2 * VB_IE_TABLE_PIECES; ++i) { /* every piece's ends and middle against the closed form */
            double th = exp(t->u_lo + 0.5 * i / t->inv_du), g;
            if (i == 2 * VB_IE_TABLE_PIECES) th = VB_IE_TABLE_THETA_HI;
            g = vb_ie_warr_huntley(th, 1.0, t->e_b);
            if (!(fabs(vb__ie_table_inside(t, th) - g) <= 1e-9 * vb__max(fabs(g), 0.1 * vb__ie_sigma(t->kind, t->e_b, th))))
                return VB_ERR_INVALID_ARGUMENT;
        }
    }
#ifndef VB_NO_SINE
    if (t->kind == VB_IE_SINE) { /* the pieces meet the closed forms outside at both ends of the domain */
        double hi = VB_IE_TABLE_THETA_HI, lo = VB_IE_TABLE_THETA_LO, ghi = vb__sine_far_ie(t->e_b, t->far_m, hi, 1.0);
        if (vb__sine_far_theta(t->e_b) == hi && !(fabs(vb__ie_table_inside(t, hi) - ghi) <= 1e-9 * fabs(ghi)))
            return VB_ERR_INVALID_ARGUMENT; /* (beyond e_b ~3e-4 the moments reach only further out: not compared) */
        if (t->near_ok) {
            double glo = vb__sine_near_ie(t->near_c, lo, 1.0);
            if (!(fabs(vb__ie_table_inside(t, lo) - glo) <= 1e-9 * fabs(glo))) return VB_ERR_INVALID_ARGUMENT;
        }
    }
#endif
    return VB_OK;
}


/* ------------------------------------------------------------------------------------------------
   Energy input: one dispatcher over the closed forms and the tables
   ------------------------------------------------------------------------------------------------ */
/* Each input's I_e*(T*, V*) (tab: its table, for the tabulated ones). */
static double vb__ie_eval_wh(const vb_ie_table *tab, double T, double V, double e_b) { (void)tab; return vb_ie_warr_huntley(T, V, e_b); }
static double vb__ie_eval_richman(const vb_ie_table *tab, double T, double V, double e_b) { (void)tab; return vb_ie_richman(T, V, e_b); }
static double vb__ie_eval_kumaran(const vb_ie_table *tab, double T, double V, double e_b) { (void)tab, (void)e_b; return vb_ie_kumaran(T, V); }
static double vb__ie_eval_table(const vb_ie_table *tab, double T, double V, double e_b) { (void)e_b; return vb_ie_table_eval(tab, T, V); }

/* The energy inputs' implementation, one row per row of VB_ENERGY_INPUT_LIST: I_e*, its critical temperature
   T_crit (vb__tcrit_*, in the model section), and the table kind it reads (-1: a closed form, no table). */
#define VB__INPUT_IMPL(X)                                                      \
    X(VB_INPUT_WARR_HUNTLEY, vb__ie_eval_wh, vb__tcrit_wh, -1)                  \
    X(VB_INPUT_RICHMAN, vb__ie_eval_richman, vb__tcrit_richman, -1)             \
    X(VB_INPUT_KUMARAN, vb__ie_eval_kumaran, vb__tcrit_none, -1)                \
    X(VB_INPUT_WH_TABLE, vb__ie_eval_table, vb__tcrit_table, VB_IE_WARR_HUNTLEY) \
    X(VB_INPUT_SINE, vb__ie_eval_table, vb__tcrit_table, VB_IE_SINE)

static double vb__energy_input(vb_energy_input input, const vb_ie_table *tab, double T, double V, double e_b)
{
    switch (input) {
#define VB__INPUT_EVAL(name, eval, tcrit, kind) \
    case name: return eval(tab, T, V, e_b);
        VB__INPUT_IMPL(VB__INPUT_EVAL)
#undef VB__INPUT_EVAL
    case VB_INPUT_COUNT: break; /* not an input: vb_params_problem refuses it before any shot */
    }
    return VB__NAN;
}

/* The table kind an input reads, -1 for a closed form (and for a value that is not an input). */
static int vb__input_table_kind(vb_energy_input input)
{
    switch (input) {
#define VB__INPUT_KIND(name, eval, tcrit, kind) \
    case name: return kind;
        VB__INPUT_IMPL(VB__INPUT_KIND)
#undef VB__INPUT_KIND
    case VB_INPUT_COUNT: break;
    }
    return -1;
}

VB_API int vb_energy_input_eval(vb_energy_input input, double T, double V, double e_b, double *ie)
{
    if (ie) *ie = 0.0;
    if (!ie || !vb__finite(T) || !vb__finite(V) || !vb__finite(e_b) || !(T > 0.0) || !(V >= 0.0) ||
        !(e_b > 0.0) || !(e_b <= 1.0) || (int)input < 0 || (int)input >= VB_INPUT_COUNT ||
        vb__input_table_kind(input) >= 0) /* the closed forms (a table comes with its own vb_ie_table_eval) */
        return VB_ERR_INVALID_ARGUMENT;
    *ie = vb__energy_input(input, NULL, T, V, e_b);
    if (vb__finite(*ie)) return VB_OK;
    *ie = 0.0;
    return VB_ERR_INVALID_ARGUMENT;
}

VB_API double vb_base_flux(double eta0, double T0, double ie)
{
    return 3.0 * eta0 * vb_chi(eta0) * ie / (2.0 * VB__PI * sqrt(2.0 * VB__PI) * sqrt(T0));
}

/* ------------------------------------------------------------------------------------------------
   Root finding: Brent's method (inverse quadratic interpolation, secant, bisection safeguard)
   ------------------------------------------------------------------------------------------------ */
static int vb__same_sign(double x, double y) { return (signbit(x) != 0) == (signbit(y) != 0); }

VB_API int vb_brent(vb_scalar_fn f, void *user, double a, double b, const double *fa_in, const double *fb_in,
                    double xtol, double ftol, int max_iter, vb_root *out)
{
    double fa, fb, fc, c, d, e;
    int fail = 0, it = 0;
    vb_root local;
    if (!out) out = &local;
    memset(out, 0, sizeof *out);
    out->a = a;
    out->b = b;
    if (!f || !vb__finite(a) || !vb__finite(b) || !vb__finite(xtol) || !vb__finite(ftol) || max_iter < 1) {
        out->status = VB_ERR_INVALID_ARGUMENT;
        return out->status;
    }
    fa = fa_in ? *fa_in : f(user, a, &fail);
    if (!fa_in) ++it;
    if (!fail) {
        fb = fb_in ? *fb_in : f(user, b, &fail);
        if (!fb_in) ++it;
    } else {
        fb = 0.0;
    }
    out->fa = fa;
    out->fb = fb;
    out->iterations = it;
    if (fail) {
        out->status = fail;
        return fail;
    }
    if (!vb__finite(fa) || !vb__finite(fb)) {
        out->status = VB_ERR_NONFINITE;
        return out->status;
    }
    if (fa == 0.0 || fb == 0.0) {
        out->x = fa == 0.0 ? a : b;
        out->fx = 0.0;
        out->status = VB_OK;
        return VB_OK;
    }
    if (vb__same_sign(fa, fb)) {
        out->x = fabs(fa) < fabs(fb) ? a : b;
        out->fx = fabs(fa) < fabs(fb) ? fa : fb;
        out->status = VB_ERR_NO_SIGN_CHANGE;
        return out->status;
    }
    c = a;
    fc = fa;
    d = e = b - a;
    for (;;) {
        double tol, m;
        if (vb__same_sign(fb, fc)) { /* keep the root between b and c */
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) { /* b is the best estimate so far */
            a = b; b = c; c = a;
            fa = fb; fb = fc; fc = fa;
        }
        tol = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * xtol;
        m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0 || fabs(fb) <= ftol) {
            out->status = VB_OK;
            break;
        }
        if (it >= max_iter) {
            out->status = VB_ERR_MAX_ITERATIONS;
            break;
        }
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double p, q, r, s = fb / fa;
            if (a == c) { /* secant */
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {      /* inverse quadratic interpolation */
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0) q = -q; else p = -p;
            if (2.0 * p < vb__min(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else { /* interpolation would leave the bracket or converge too slowly */
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        fb = f(user, b, &fail);
        ++it;
        if (fail) {
            out->status = fail;
            break;
        }
        if (!vb__finite(fb)) {
            out->status = VB_ERR_NONFINITE;
            break;
        }
    }
    out->x = b;
    out->fx = fb;
    out->a = vb__min(b, c);
    out->b = vb__max(b, c);
    out->fa = b < c ? fb : fc;
    out->fb = b < c ? fc : fb;
    out->iterations = it;
    return out->status;
}

/* ------------------------------------------------------------------------------------------------
   Integrators: the helpers of both pairs (error norm, the controller's power, dense output, events,
   first step, argument checks), one driver, then Dormand-Prince 5(4) (PI step control, FSAL, 4th-order
   dense output) and Dormand-Prince 8(5,3) as the methods it runs
   ------------------------------------------------------------------------------------------------ */
static double vb__rms_norm(int n, const double *v, const double *sk)
{
    double s = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        double q = v[i] / vb__max(sk[i], DBL_MIN); /* atol = 0 on a component that is exactly 0 */
        s += q * q;
    }
    return sqrt(s / n);
}

/* x^a (x > 0, |a| < 1) to about 0.1 % relative, for the step-size controller only: 2^(a log2 x) with
   log2 and 2^f from the exponent bits and quadratic fits on the mantissa. libm's pow (or an exp and a log)
   costs a sixth of a step on the 6-component shot, while the controller's factor, clamped to [0.1, 5]
   and multiplied by a safety factor 0.9, needs two digits. Deterministic: repeated solves stay
   bit-identical. */
VB__INLINE double vb__pow_rough(double x, double a)
{
    uint64_t bits;
    double f, l2, y, r, scale;
    int e, n;
    memcpy(&bits, &x, sizeof bits);
    e = (int)((bits >> 52) & 0x7ff) - 1023;
    if (e == -1023) return a > 0.0 ? 0.0 : 1e300; /* zero or subnormal: not reached (callers clamp) */
    bits = (bits & ((((uint64_t)1) << 52) - 1)) | (((uint64_t)0x3ff) << 52); /* mantissa, exponent 0 */
    memcpy(&f, &bits, sizeof f);
    f -= 1.0;                                              /* x = 2^e (1 + f), f in [0, 1) */
    l2 = (double)e + f * (1.4426950408889634 - f * (0.6397 - f * 0.1970)); /* log2(1+f), |err| < 1e-3 */
    y = a * l2;
    n = (int)floor(y);
    f = y - (double)n;                                    /* 2^f, f in [0, 1) */
    r = 1.0 + f * (0.6931471805599453 + f * (0.2274 + f * 0.0794));
    bits = (uint64_t)(n + 1023) << 52;
    memcpy(&scale, &bits, sizeof scale);
    return r * scale;
}

/* The dense output in Hairer's nested form at theta in [0, 1] of the step: the one evaluator of steps and
   profile nodes, of either degree (with c5 = c6 = c7 = 0 it gives the quartic's value exactly, so DOPRI5
   steps evaluate as they did with a quartic evaluator). */
VB__INLINE double vb__dense_poly(double c0, double c1, double c2, double c3, double c4, double c5, double c6,
                                 double c7, double th)
{
    double th1 = 1.0 - th;
    return c0 + th * (c1 + th1 * (c2 + th * (c3 + th1 * (c4 + th * (c5 + th1 * (c6 + th * c7))))));
}
/* component i of coefficients stored as cc[8][...] (a step's or a profile node's) */
#define VB__DENSE_AT(cc, i, th)                                                                            \
    vb__dense_poly((cc)[0][i], (cc)[1][i], (cc)[2][i], (cc)[3][i], (cc)[4][i], (cc)[5][i], (cc)[6][i], (cc)[7][i], th)

/* All components of a step's dense output at t (theta computed once). */
VB__INLINE void vb__dense_all(const vb_dense_step *s, int n, double t, double *y)
{
    double th = (t - s->t) / s->h;
    int i;
    for (i = 0; i < n; ++i) y[i] = VB__DENSE_AT(s->c, i, th);
}

VB_API double vb_dense_eval(const vb_dense_step *s, int i, double t)
{
    return VB__DENSE_AT(s->c, i, (t - s->t) / s->h);
}

/* Brent on an event function along the dense output of one step. */
typedef struct vb__event_ctx {
    const vb_ode_problem *prob;
    const vb_dense_step *step;
    int which;
} vb__event_ctx;

static double vb__event_on_dense(void *user, double t, int *fail)
{
    const vb__event_ctx *ctx = (const vb__event_ctx *)user;
    double y[VB_ODE_MAX_DIM], g[VB_ODE_MAX_EVENTS];
    (void)fail;
    vb__dense_all(ctx->step, ctx->prob->dim, t, y);
    ctx->prob->events(ctx->prob->user, t, y, g);
    return g[ctx->which];
}

static int vb__event_fires(int dir, double g0, double g1)
{
    if (!vb__finite(g0) || !vb__finite(g1)) return 0;
    if (dir >= 0 && g0 < 0.0 && g1 >= 0.0) return 1;
    if (dir <= 0 && g0 > 0.0 && g1 <= 0.0) return 1;
    return 0;
}

/* The cubic through (0, g0), (1/3, ga), (2/3, gb), (1, g1): 1 if it keeps the sign of g0 on [0, 1] with a
   margin of a quarter of the spread of the four values (its extremes are where its derivative vanishes). */
static int vb__cubic_keeps_sign(double g0, double ga, double gb, double g1)
{
    /* Newton form on theta: c0 + c1 t + c2 t (t - 1/3) + c3 t (t - 1/3)(t - 2/3) */
    double d1 = 3.0 * (ga - g0), d2 = 3.0 * (gb - ga), d3 = 3.0 * (g1 - gb);
    double e1 = 1.5 * (d2 - d1), e2 = 1.5 * (d3 - d2), f3 = e2 - e1;
    double lo = vb__min(vb__min(g0, ga), vb__min(gb, g1)), hi = vb__max(vb__max(g0, ga), vb__max(gb, g1));
    double margin = 0.25 * (hi - lo), A, B, C, t[2];
    int n = 0, i;
    if (!(lo > 0.0 || hi < 0.0)) return 0;
    /* the cubic is mid + sum r_i l_i(t) with |r_i| <= (hi - lo)/2 and sum |l_i| <= 1.632 (the Lebesgue
       constant of four equispaced nodes), so it stays within 0.32 (hi - lo) of [lo, hi]: far from zero,
       nothing to compute */
    if (lo > 0.0 ? lo > 0.9 * (hi - lo) : hi < -0.9 * (hi - lo)) return 1;
    /* derivative of c1 t + e1 t(t - 1/3) + f3 t(t - 1/3)(t - 2/3): 3 f3 t^2 + (2 e1 - 2 f3) t + (d1 - e1/3 + 2 f3/9) */
    A = 3.0 * f3;
    B = 2.0 * e1 - 2.0 * f3;
    C = d1 - e1 / 3.0 + 2.0 * f3 / 9.0;
    if (fabs(A) > 1e-300) {
        double disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
            double q = -0.5 * (B + (B >= 0.0 ? sqrt(disc) : -sqrt(disc)));
            t[n++] = q / A;
            if (q != 0.0) t[n++] = C / q;
        }
    } else if (fabs(B) > 1e-300) {
        t[n++] = -C / B;
    }
    for (i = 0; i < n; ++i) {
        double x = t[i], v;
        if (!(x > 0.0 && x < 1.0)) continue;
        v = g0 + x * (d1 + (x - 1.0 / 3.0) * (e1 + (x - 2.0 / 3.0) * f3));
        if (lo > 0.0 ? !(v > margin) : !(v < -margin)) return 0;
    }
    return lo > 0.0 ? lo > margin : hi < -margin;
}

/* Look for the earliest event inside an accepted step: sign checks at 1/3, 2/3 and the end; where none fires,
   the cubic through the four values screens for a quick dip and back (seen at loose tolerances with eta
   touching 1/4), and only an event whose cubic comes near zero gets a scan at twelfths of the step. Then
   Brent on the dense output of the first bracketing piece. Two dense evaluations per step, as with probes
   alone, but a dip between them is not missed. */
static int vb__locate_event(const vb_ode_problem *prob, const vb_dense_step *st, const double *g_start,
                            const double *g_end, double rtol, double *t_event)
{
    double ga[VB_ODE_MAX_EVENTS], gb[VB_ODE_MAX_EVENTS], gprev[VB_ODE_MAX_EVENTS], gcur[VB_ODE_MAX_EVENTS];
    double y[VB_ODE_MAX_DIM], tprev;
    int j, k, pieces = 3, fine = 0;
    VB_ASSERT(prob->n_events > 0 && prob->n_events <= VB_ODE_MAX_EVENTS);
    vb__dense_all(st, prob->dim, st->t + st->h / 3.0, y);
    prob->events(prob->user, st->t + st->h / 3.0, y, ga);
    vb__dense_all(st, prob->dim, st->t + 2.0 * st->h / 3.0, y);
    prob->events(prob->user, st->t + 2.0 * st->h / 3.0, y, gb);
    for (k = 0; k < prob->n_events; ++k) {
        int dir = prob->event_dir[k];
        if (vb__event_fires(dir, g_start[k], ga[k]) || vb__event_fires(dir, ga[k], gb[k]) ||
            vb__event_fires(dir, gb[k], g_end[k]))
            break; /* a sign change at the probes: the thirds locate it */
        if (vb__finite(g_start[k]) && vb__finite(ga[k]) && vb__finite(gb[k]) && vb__finite(g_end[k]) &&
            !vb__cubic_keeps_sign(g_start[k], ga[k], gb[k], g_end[k]))
            fine = 1;
    }
    if (k == prob->n_events && !fine) return -1;
    if (k == prob->n_events) pieces = 12; /* no sign change at the probes, but a cubic near zero */
    tprev = st->t;
    for (k = 0; k < prob->n_events; ++k) gprev[k] = g_start[k];
    for (j = 1; j <= pieces; ++j) {
        double t = j == pieces ? st->t + st->h : st->t + st->h * j / pieces;
        int best = -1;
        double tbest = t;
        if (j == pieces) {
            for (k = 0; k < prob->n_events; ++k) gcur[k] = g_end[k];
        } else if (pieces == 3) {
            for (k = 0; k < prob->n_events; ++k) gcur[k] = j == 1 ? ga[k] : gb[k];
        } else {
            vb__dense_all(st, prob->dim, t, y);
            prob->events(prob->user, t, y, gcur);
        }
        for (k = 0; k < prob->n_events; ++k) {
            if (vb__event_fires(prob->event_dir[k], gprev[k], gcur[k])) {
                vb__event_ctx ctx;
                vb_root rt;
                double tk;
                ctx.prob = prob;
                ctx.step = st;
                ctx.which = k;
                vb_brent(vb__event_on_dense, &ctx, tprev, t, &gprev[k], &gcur[k], rtol * fabs(st->h) + 1e-300,
                         0.0, 100, &rt);
                tk = (rt.status == VB_OK) ? rt.x : t;
                if (best < 0 || tk < tbest) {
                    best = k;
                    tbest = tk;
                }
            }
        }
        if (best >= 0) {
            *t_event = tbest;
            return best;
        }
        for (k = 0; k < prob->n_events; ++k) gprev[k] = gcur[k];
        tprev = t;
    }
    return -1;
}

/* The end of an accepted step with dense output st: its events (the first to fire ends the integration at
   its root) and the caller's on_step (non-zero stops it). 1 when the integration ends here (y, rep and *ret
   filled), 0 to go on. */
/* A method's completion of a dense output left at its cubic Hermite part (vb__rk_method.complete). */
typedef int (*vb__dense_complete_fn)(const vb_ode_problem *prob, double t, double h, const double *y,
                                     double k[][VB_ODE_MAX_DIM], double *ys, vb_dense_step *st, long *n_rhs);

/* Can a step's events be passed over on its cubic Hermite output alone? Each event's values at the start, at
   the Hermite probes at 1/3 and 2/3, and at the end keep one sign and lie further from zero than 0.6 times
   their spread. The degree-7 probes differ from the Hermite ones by the cubic's interpolation error, a small
   share of the spread on a step the controller accepted; within 1.5 % of it, they too keep the sign, and
   the cubic through them (within 0.32 of the spread of its values, the Lebesgue constant of four equispaced
   nodes) stays beyond vb__locate_event's margin of a quarter of the spread: it would find nothing there.
   The three stages the full output costs are then saved, and the results are the full output's. */

static int vb__events_clear(const vb_ode_problem *prob, const vb_dense_step *st, const double *g_start,
                            const double *g_end)
{
    double ga[VB_ODE_MAX_EVENTS], gb[VB_ODE_MAX_EVENTS], y[VB_ODE_MAX_DIM];
    int k;
    vb__dense_all(st, prob->dim, st->t + st->h / 3.0, y);
    prob->events(prob->user, st->t + st->h / 3.0, y, ga);
    vb__dense_all(st, prob->dim, st->t + 2.0 * st->h / 3.0, y);
    prob->events(prob->user, st->t + 2.0 * st->h / 3.0, y, gb);
    for (k = 0; k < prob->n_events; ++k) {
        double lo = vb__min(vb__min(g_start[k], ga[k]), vb__min(gb[k], g_end[k]));
        double hi = vb__max(vb__max(g_start[k], ga[k]), vb__max(gb[k], g_end[k]));
        if (!vb__finite(lo) || !vb__finite(hi)) return 0;
        if (!(lo > 0.0 ? lo > 0.6 * (hi - lo) : hi < -0.6 * (hi - lo))) return 0;
    }
    return 1;
}

static int vb__step_end(const vb_ode_problem *prob, const vb_ode_options *opt, int cleared, const vb_dense_step *st,
                        int n, double t, double h, const double *y1, const double *gstart, double *gend, double *y,
                        vb_ode_report *rep, int *ret)
{
    int ev = -1;
    double te = t + h;
    if (prob->n_events > 0) {
        prob->events(prob->user, t + h, y1, gend);
        /* cleared: the step's events were passed over on its cubic part (vb__events_clear) */
        if (!cleared) ev = vb__locate_event(prob, st, gstart, gend, opt->rtol * 1e-2, &te);
    }
    if (prob->on_step) {
        int cb = prob->on_step(prob->user, st, n);
        if (cb != 0) {
            rep->status = cb;
            rep->t = t + h;
            memcpy(y, y1, (size_t)n * sizeof *y);
            *ret = cb;
            return 1;
        }
    }
    if (ev >= 0) {
        vb__dense_all(st, n, te, y);
        rep->t = te;
        rep->event = ev;
        rep->status = VB_OK;
        *ret = VB_OK;
        return 1;
    }
    return 0;
}

static int vb__eval_rhs(const vb_ode_problem *prob, double t, const double *y, double *f, long *n_rhs)
{
    int i, bad;
    ++*n_rhs;
    bad = prob->rhs(prob->user, t, y, f);
    if (bad) return 1;
    for (i = 0; i < prob->dim; ++i)
        if (!vb__finite(f[i])) return 1;
    return 0;
}

/* The first step: an explicit Euler probe of the second derivative (the idea of Hairer's HINIT) sizes a step
   whose local error is about the tolerance, for a method whose local error goes as h^(1/expo) (1/5 for
   DOPRI5, 1/8 for DOP853). k0 = f(t, y); k1 is scratch. */
static double vb__first_step(const vb_ode_problem *prob, const vb_ode_options *opt, double t, const double *y,
                             const double *k0, double *k1, double hmax, double expo, long *n_rhs)
{
    double sk[VB_ODE_MAX_DIM], ys[VB_ODE_MAX_DIM], d[VB_ODE_MAX_DIM], dny, dnf, d2, h, h1;
    int n = prob->dim, i;
    memset(ys, 0, sizeof ys); /* the right-hand side sees a padded vector, as from the steps */
    for (i = 0; i < n; ++i) sk[i] = opt->atol[i] + opt->rtol * fabs(y[i]);
    dny = vb__rms_norm(n, y, sk);
    dnf = vb__rms_norm(n, k0, sk);
    h = (dny <= 1e-5 || dnf <= 1e-5) ? 1e-6 : 0.01 * dny / dnf;
    h = vb__min(h, hmax);
    for (i = 0; i < n; ++i) ys[i] = y[i] + h * k0[i];
    if (vb__eval_rhs(prob, t + h, ys, k1, n_rhs)) return h * 0.01;
    for (i = 0; i < n; ++i) d[i] = (k1[i] - k0[i]) / h;
    d2 = vb__max(vb__rms_norm(n, d, sk), dnf);
    h1 = d2 <= 1e-15 ? vb__max(1e-6, h * 1e-3) : pow(0.01 / d2, expo);
    return vb__min(vb__min(100.0 * h, h1), hmax);
}

/* Arguments and the starting state: VB_OK, or the status to return (rep filled). */
static int vb__ode_check(const vb_ode_problem *prob, double t0, double t1, const double *y, const vb_ode_options *opt,
                         vb_ode_report *rep)
{
    int i;
    memset(rep, 0, sizeof *rep);
    rep->event = -1;
    rep->t = t0;
    rep->status = VB_ERR_INVALID_ARGUMENT;
    if (!prob || !opt || !y || prob->dim < 1 || prob->dim > VB_ODE_MAX_DIM || prob->n_events < 0 ||
        prob->n_events > VB_ODE_MAX_EVENTS || (prob->n_events > 0 && !prob->events) || !prob->rhs ||
        !vb__finite(t0) || !vb__finite(t1) || !(t1 > t0) || !vb__finite(opt->rtol) || !(opt->rtol > 0.0) ||
        !vb__finite(opt->h0) || !vb__finite(opt->hmax))
        return rep->status; /* bit-level tests first: under -ffast-math a NaN may pass a comparison */
    for (i = 0; i < prob->dim; ++i) {
        if (!vb__finite(opt->atol[i]) || !(opt->atol[i] >= 0.0)) return rep->status;
        if (!vb__finite(y[i])) return rep->status = VB_ERR_NONFINITE;
    }
    return rep->status = VB_OK;
}

/* ------------------------------------------------------------------------------------------------
   The driver, shared by both pairs: a method (its stages, error estimate and end-of-step work, its
   controller's constants) run under one step-size control, accept/reject, event and on_step handling
   and report
   ------------------------------------------------------------------------------------------------ */
/* An embedded Runge-Kutta pair, as the driver sees it. k has n_stages rows; k[0] = f(t, y) on entry to
   stages, and k[fsal] = f(t + h, y1) once finish has run: the next step's k[0]. */
typedef struct vb__rk_method {
    int n_stages, fsal;
    /* the stages after the first and the solution y1; nonzero when a stage leaves the domain */
    int (*stages)(const vb_ode_problem *prob, double t, double h, const double *y, double k[][VB_ODE_MAX_DIM],
                  double *ys, double *y1, long *n_rhs);
    /* the scaled error of the step (<= 1 passes), HUGE_VAL when anything is not finite */
    double (*error)(int n, double h, const double *y, const double *y1, double k[][VB_ODE_MAX_DIM],
                    const vb_ode_options *opt);
    /* what a step that passes its error test still needs: f(t + h, y1) where the stages did not give it,
       and the dense output into st when dense; nonzero fails the step as a failed stage would */
    int (*finish)(const vb_ode_problem *prob, double t, double h, const double *y, const double *y1,
                  double k[][VB_ODE_MAX_DIM], double *ys, int dense, vb_dense_step *st, long *n_rhs);
    /* a dense output that finish left at its cubic Hermite part (dense == 1, only events to serve) completed,
       when a step's events need it; NULL for a method whose full dense output costs no stage */
    vb__dense_complete_fn complete;
    double first_step_expo; /* vb__first_step's expo: 1/(order of the local error) */
    /* Hairer's controller: h_new = h / (err^expo1 / facold^beta / safe), the divisor clamped to
       [facc2, facc1]; beta = 0 leaves out the PI term */
    double safe, expo1, beta, facc1, facc2;
} vb__rk_method;

/* Integrate with method m (k: its n_stages rows of stage storage): vb_dopri5's contract. */
static int vb__rk_integrate(const vb__rk_method *m, double k[][VB_ODE_MAX_DIM], const vb_ode_problem *prob,
                            double t0, double t1, double *y, const vb_ode_options *opt, vb_ode_report *rep)
{
    /* the state lives in yc, padded with zeros to VB_ODE_MAX_DIM, and goes back to y at the end: copies of
       a fixed size compile to a few vector moves, where copies of n elements became memcpy calls */
    double ys[VB_ODE_MAX_DIM], y1[VB_ODE_MAX_DIM], yc[VB_ODE_MAX_DIM];
    double gstart[VB_ODE_MAX_EVENTS], gend[VB_ODE_MAX_EVENTS], t = t0, h, hmax, facold = 1e-4;
    long max_steps;
    int n, reject = 0, n_shrink = 0, last = 0, dense, cleared;
    vb_dense_step st;
    vb_ode_report local;
    if (!rep) rep = &local;
    if (vb__ode_check(prob, t0, t1, y, opt, rep) != VB_OK) return rep->status;
    n = prob->dim;
    /* 2: the full dense output every step (a profile's nodes need it); 1: events only, and a method whose dense
       output costs stages leaves it at its cubic part until a step's events need more (vb__step_end) */
    dense = !m->complete ? (prob->on_step || prob->n_events > 0 ? 2 : 0)
            : prob->on_step && !prob->on_step_needs ? 2 : prob->on_step || prob->n_events > 0 ? 1 : 0;
    memset(k, 0, (size_t)m->n_stages * sizeof k[0]); /* the padding beyond dim stays zero */
    memset(ys, 0, sizeof ys);
    memset(y1, 0, sizeof y1);
    memset(yc, 0, sizeof yc);
    memset(gstart, 0, sizeof gstart);
    memset(gend, 0, sizeof gend);
    memset(&st, 0, sizeof st);
    memcpy(yc, y, (size_t)n * sizeof *y);
    hmax = opt->hmax > 0.0 ? opt->hmax : t1 - t0;
    max_steps = opt->max_steps > 0 ? opt->max_steps : VB_MAX_STEPS;
    if (vb__eval_rhs(prob, t, yc, k[0], &rep->n_rhs)) return rep->status = VB_ERR_NONFINITE;
    if (prob->n_events > 0) prob->events(prob->user, t, yc, gstart);
    h = opt->h0 > 0.0 ? opt->h0
                      : vb__first_step(prob, opt, t, yc, k[0], k[1], hmax, m->first_step_expo, &rep->n_rhs);

    for (;;) {
        double err = HUGE_VAL, fac11, fac, hnew;
        if (rep->n_steps + rep->n_rejected >= max_steps) {
            rep->status = VB_ERR_TOO_MANY_STEPS;
            break;
        }
        if (0.1 * h <= fabs(t) * DBL_EPSILON || h < 1e-300 || n_shrink > 50) {
            rep->status = VB_ERR_STEP_TOO_SMALL;
            break;
        }
        if (t + 1.01 * h >= t1) {
            h = t1 - t;
            last = 1;
        }
        if (!m->stages(prob, t, h, yc, k, ys, y1, &rep->n_rhs)) err = m->error(n, h, yc, y1, k, opt);
        if (err <= 1.0 && m->finish(prob, t, h, yc, y1, k, ys, dense, &st, &rep->n_rhs)) err = HUGE_VAL;
        if (err <= 1.0 && dense == 2 && m->complete) ++rep->n_dense;
        cleared = 0;
        if (err <= 1.0 && dense == 1) {
            /* the full dense output only where on_step asks for it or the cubic part cannot clear the step's
               events; an extra stage that fails rejects the step, as it does when the output is always full */
            if (prob->n_events > 0) prob->events(prob->user, t + h, y1, gend);
            if ((prob->on_step && prob->on_step_needs(prob->user, &st)) ||
                (prob->n_events > 0 && !vb__events_clear(prob, &st, gstart, gend))) {
                if (m->complete(prob, t, h, yc, k, ys, &st, &rep->n_rhs)) err = HUGE_VAL;
                else ++rep->n_dense;
            } else {
                cleared = 1;
            }
        }
        rep->h = h;
        rep->err = err;
        if (!vb__finite(err)) {
            /* NaN-safe: a stage left the domain; shrink hard, and give up after repeated shrinks */
            ++rep->n_rejected;
            ++n_shrink;
            h *= 0.2;
            reject = 1;
            last = 0;
            continue;
        }
        fac11 = vb__pow_rough(vb__max(err, 1e-300), m->expo1);
        if (err > 1.0) { /* rejected: shorter, from the error alone */
            ++rep->n_rejected;
            reject = 1;
            last = 0;
            h = h / vb__min(m->facc1, fac11 / m->safe);
            continue;
        }
        /* accepted: the next step from this error and, with the PI term, the last accepted one's */
        fac = m->beta > 0.0 ? fac11 / vb__pow_rough(facold, m->beta) / m->safe : fac11 / m->safe;
        hnew = h / vb__max(m->facc2, vb__min(m->facc1, fac));
        facold = vb__max(err, 1e-4);
        ++rep->n_steps;
        n_shrink = 0;
        if (dense) {
            int ret;
            if (vb__step_end(prob, opt, cleared, &st, n, t, h, y1, gstart, gend, y, rep, &ret)) return ret;
        }
        memcpy(yc, y1, sizeof yc);
        memcpy(k[0], k[m->fsal], sizeof k[0]);
        t = last ? t1 : t + h;
        rep->t = t;
        memcpy(gstart, gend, sizeof gstart);
        if (last) {
            memcpy(y, yc, (size_t)n * sizeof *y);
            rep->status = VB_OK;
            return VB_OK;
        }
        if (reject) hnew = vb__min(hnew, h); /* no growth right after a rejection */
        reject = 0;
        h = vb__min(hnew, hmax);
    }
    rep->t = t;
    memcpy(y, yc, (size_t)n * sizeof *y); /* the last accepted state */
    return rep->status;
}

/* ------------------------------------------------------------------------------------------------
   Dormand-Prince 5(4): the stages, the error estimate, the dense output
   ------------------------------------------------------------------------------------------------ */
/* Butcher tableau of Dormand & Prince (1980); b = last row of a (FSAL). */
static const double vb__dp_c[7] = {0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0};
static const double vb__dp_a[7][6] = {
    {0, 0, 0, 0, 0, 0},
    {0.2, 0, 0, 0, 0, 0},
    {3.0 / 40.0, 9.0 / 40.0, 0, 0, 0, 0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0, 0, 0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0, 0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}};
/* difference between the 5th- and embedded 4th-order weights */
static const double vb__dp_e[7] = {71.0 / 57600.0,      0.0, -71.0 / 16695.0, 71.0 / 1920.0,
                                   -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};
/* Shampine's 4th-order continuous extension in Hairer's five-coefficient form */
static const double vb__dp_d[7] = {-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
                                   -10690763975.0 / 1880347072.0,  701980252875.0 / 199316789632.0,
                                   -1453857185.0 / 822651844.0,    69997945.0 / 29380423.0};

/* The six stages after the first, written out so the compiler sees constant coefficients (a loop over a
   table costs about as much as the right-hand side itself here). Stage 7 at (t + h, y1) is the next step's
   stage 1 (FSAL). Returns nonzero when a stage leaves the right-hand side's domain.
   Non-finite values are not checked per stage: every stage but the second enters the error norm, which then
   rejects the step; the second (weight zero there and in y1) is checked with y1 after the stages. */
static int vb__dp_stages(const vb_ode_problem *prob, double t, double h, const double *y,
                         double k[7][VB_ODE_MAX_DIM], double *ys, double *y1, long *n_rhs)
{
    const int n = prob->dim;
    int i;
#define VB__A(s, j) vb__dp_a[s][j]
    /* each sum adds the newest stage last, as one multiply-add by a precomputed h a: the part from older
       stages is ready while the newest right-hand side is still being evaluated */
    double w;
    w = h * VB__A(1, 0);
    for (i = 0; i < n; ++i) ys[i] = y[i] + w * k[0][i];
    if (prob->rhs(prob->user, t + vb__dp_c[1] * h, ys, k[1])) return *n_rhs += 1, 1;
    w = h * VB__A(2, 1);
    for (i = 0; i < n; ++i) ys[i] = (y[i] + h * VB__A(2, 0) * k[0][i]) + w * k[1][i];
    if (prob->rhs(prob->user, t + vb__dp_c[2] * h, ys, k[2])) return *n_rhs += 2, 1;
    w = h * VB__A(3, 2);
    for (i = 0; i < n; ++i)
        ys[i] = (y[i] + h * (VB__A(3, 0) * k[0][i] + VB__A(3, 1) * k[1][i])) + w * k[2][i];
    if (prob->rhs(prob->user, t + vb__dp_c[3] * h, ys, k[3])) return *n_rhs += 3, 1;
    w = h * VB__A(4, 3);
    for (i = 0; i < n; ++i)
        ys[i] = (y[i] + h * (VB__A(4, 0) * k[0][i] + VB__A(4, 1) * k[1][i] + VB__A(4, 2) * k[2][i])) + w * k[3][i];
    if (prob->rhs(prob->user, t + vb__dp_c[4] * h, ys, k[4])) return *n_rhs += 4, 1;
    w = h * VB__A(5, 4);
    for (i = 0; i < n; ++i)
        ys[i] = (y[i] + h * (VB__A(5, 0) * k[0][i] + VB__A(5, 1) * k[1][i] + VB__A(5, 2) * k[2][i] +
                             VB__A(5, 3) * k[3][i])) + w * k[4][i];
    if (prob->rhs(prob->user, t + h, ys, k[5])) return *n_rhs += 5, 1;
    w = h * VB__A(6, 5);
    for (i = 0; i < n; ++i) /* the 5th-order solution; its second weight is zero */
        y1[i] = (y[i] + h * (VB__A(6, 0) * k[0][i] + VB__A(6, 2) * k[2][i] + VB__A(6, 3) * k[3][i] +
                             VB__A(6, 4) * k[4][i])) + w * k[5][i];
    *n_rhs += 6;
    return prob->rhs(prob->user, t + h, y1, k[6]) != 0;
#undef VB__A
}

/* The scaled RMS error of a step from its stages (vb__dp_e written out: its second weight is zero), or
   HUGE_VAL when y1 or the second stage (weight 0 in both y1 and the error) is not finite. */
static double vb__dopri5_error(int n, double h, const double *yc, const double *y1, double k[7][VB_ODE_MAX_DIM],
                               const vb_ode_options *opt)
{
    /* zeroed, as gcc -O1 cannot see that n >= 1 fills what vb__rms_norm reads */
    double errv[VB_ODE_MAX_DIM] = {0.0}, sk[VB_ODE_MAX_DIM] = {0.0}, err;
    int i;
    for (i = 0; i < n; ++i) {
        double acc = vb__dp_e[0] * k[0][i] + vb__dp_e[2] * k[2][i] + vb__dp_e[3] * k[3][i] + vb__dp_e[4] * k[4][i] +
                     vb__dp_e[5] * k[5][i] + vb__dp_e[6] * k[6][i];
        errv[i] = h * acc;
        sk[i] = opt->atol[i] + opt->rtol * vb__max(fabs(yc[i]), fabs(y1[i]));
    }
    err = vb__rms_norm(n, errv, sk);
    for (i = 0; i < n && vb__finite(err); ++i)
        if (!vb__finite(y1[i]) || !vb__finite(k[1][i])) err = HUGE_VAL;
    return err;
}

/* The end of a step that passes its error test: k[6] = f(t + h, y1) came with the stages (FSAL), so only
   the dense output is left, when events or on_step read it: Hairer's five coefficients (c5..c7 stay zero
   from the driver's start). Never fails. */
static int vb__dopri5_finish(const vb_ode_problem *prob, double t, double h, const double *yc, const double *y1,
                             double k[7][VB_ODE_MAX_DIM], double *ys, int dense, vb_dense_step *st, long *n_rhs)
{
    int i, j;
    (void)ys;
    (void)n_rhs;
    if (!dense) return 0;
    st->t = t;
    st->h = h;
    st->degree = 4;
    memcpy(st->c[0], yc, sizeof st->c[0]);
    for (i = 0; i < prob->dim; ++i) {
        double dy = y1[i] - yc[i], bspl = h * k[0][i] - dy, acc = 0.0;
        st->c[1][i] = dy;
        st->c[2][i] = bspl;
        st->c[3][i] = dy - h * k[6][i] - bspl;
        for (j = 0; j < 7; ++j) acc += vb__dp_d[j] * k[j][i];
        st->c[4][i] = h * acc;
    }
    return 0;
}

/* 7 stages, the last f(t + h, y1); the local error goes as h^5; Hairer's DOPRI5 controller: safety 0.9,
   the PI term beta = 0.04, h_new/h in [1/5, 10] */
static const vb__rk_method vb__dopri5_method = {
    7, 6, vb__dp_stages, vb__dopri5_error, vb__dopri5_finish, NULL, /* n_stages, fsal, stages, error, finish,
                                                                       complete (its dense output is free) */
    0.2,                                                      /* first_step_expo */
    0.9, 0.2 - 0.04 * 0.75, 0.04, 5.0, 0.1};                  /* safe, expo1, beta, facc1, facc2 */

VB_API int vb_dopri5(const vb_ode_problem *prob, double t0, double t1, double *y, const vb_ode_options *opt,
                     vb_ode_report *rep)
{
    double k[7][VB_ODE_MAX_DIM];
    return vb__rk_integrate(&vb__dopri5_method, k, prob, t0, t1, y, opt, rep);
}

/* ------------------------------------------------------------------------------------------------
   Dormand-Prince 8(5,3): the stages, the error estimate, the dense output
   ------------------------------------------------------------------------------------------------ */
/* Dormand-Prince 8(5,3) (Hairer's DOP853): the tableau of Hairer, Norsett & Wanner's code. Stages 0..11,
   stage 12 = f(t + h, y1) (the next step's stage 0) and stages 13..15 of the dense output; c of each. */
static const double vb__d8_c[16] = {
    0.0, 0.526001519587677318785587544488e-1, 0.789002279381515978178381316732e-1,
    0.118350341907227396726757197510, 0.281649658092772603273242802490, 1.0 / 3.0, 0.25, 4.0 / 13.0,
    127.0 / 195.0, 0.6, 6.0 / 7.0, 1.0, 1.0, 0.1, 0.2, 7.0 / 9.0};
/* Stage matrix: row s gives stage s from stages 0..s-1; row 12 holds the 8th-order weights b. */
static const double vb__d8_a[16][15] = {
    {0.0},
    {5.26001519587677318785587544488e-2},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
    {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2},
    {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1},
    {3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1},
    {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2,
     -1.7578125e-2},
    {3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
     8.27378916381402288758473766002e-3},
    {6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
     2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
    {4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
     1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2},
    {-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209,
     1.09143734899672957818500254654, -8.14978701074692612513997267357,
     -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762, -3.0467644718982195003823669022},
    {2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1,
     -2.00087205822486249909675718444, -1.79589318631187989172765950534e1,
     2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
     -8.87285693353062954433549289258, 1.23605671757943030647266201528e1,
     6.43392746015763530355970484046e-1},
    {5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0, 4.45031289275240888144113950566,
     1.89151789931450038304281599044, -5.8012039600105847814672114227,
     3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
     2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2},
    {5.61675022830479523392909219681e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 2.53500210216624811088794765333e-1,
     -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1,
     1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3,
     7.56789766054569976138603589584e-3, -8.298e-3},
    {3.18346481635021405060768473261e-2, 0.0, 0.0, 0.0, 0.0, 2.83009096723667755288322961402e-2,
     5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0.0, 0.0,
     -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4,
     -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1},
    {-4.28896301583791923408573538692e-1, 0.0, 0.0, 0.0, 0.0, -4.69762141536116384314449447206,
     7.68342119606259904184240953878, 4.06898981839711007970213554331,
     3.56727187455281109270669543021e-1, 0.0, 0.0, 0.0, -1.39902416515901462129418009734e-3,
     2.9475147891527723389556272149, -9.15095847217987001081870187138}};
/* b minus the embedded 5th-order weights (nonzero on stages 0 and 5..11) */
static const double vb__d8_e5[12] = {
    0.1312004499419488073250102996e-1, 0.0, 0.0, 0.0, 0.0, -0.1225156446376204440720569753e1,
    -0.4957589496572501915214079952, 0.1664377182454986536961530415e1, -0.3503288487499736816886487290,
    0.3341791187130174790297318841, 0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1};
/* the embedded 3rd-order weights, on stages 0, 8 and 11 */
static const double vb__d8_b3[3] = {0.244094488188976377952755905512, 0.733846688281611857341361741547,
                                    0.220588235294117647058823529412e-1};
/* dense output: c4..c7 = h sum_j d[r][j] k_j (r = 0..3), nonzero on stages 0 and 5..15 */
static const double vb__d8_d[4][16] = {
    {-0.84289382761090128651353491142e1, 0.0, 0.0, 0.0, 0.0, 0.56671495351937776962531783590,
     -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1,
     0.21170345824450282767155149946e1, -0.87139158377797299206789907490,
     0.22404374302607882758541771650e1, 0.63157877876946881815570249290,
     -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2,
     -0.91946323924783554000451984436e1, -0.44360363875948939664310572000e1},
    {0.10427508642579134603413151009e2, 0.0, 0.0, 0.0, 0.0, 0.24228349177525818288430175319e3,
     0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3,
     -0.22113666853125306036270938578e2, 0.77334326684722638389603898808e1,
     -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1,
     0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2,
     -0.93529243588444783865713862664e1, 0.35816841486394083752465898540e2},
    {0.19985053242002433820987653617e2, 0.0, 0.0, 0.0, 0.0, -0.38703730874935176555105901742e3,
     -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3,
     -0.11573902539959630126141871134e2, 0.68812326946963000169666922661e1,
     -0.10006050966910838403183860980e1, 0.77771377980534432092869265740,
     -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2,
     0.84320405506677161018159903784e2, 0.11992291136182789328035130030e2},
    {-0.25693933462703749003312586129e2, 0.0, 0.0, 0.0, 0.0, -0.15418974869023643374053993627e3,
     -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3,
     0.93405324183624310003907691704e2, -0.37458323136451633156875139351e2,
     0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2,
     -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2,
     -0.39177261675615439165231486172e2, -0.14972683625798562581422125276e3}};

/* Vectors are padded to VB_ODE_MAX_DIM with zeros (the right-hand side writes dim entries), so the loops
   below have a constant trip count and the sums constant coefficients, as in vb__dp_stages: the compiler
   unrolls and vectorizes them, where a loop over the tableau's zeros would cost several RHS calls. */
#define VB__D8_FOR for (i = 0; i < VB_ODE_MAX_DIM; ++i)
#define VB__A8(s, j) (vb__d8_a[s][j] * k[j][i])

/* Stages 1..11 and the 8th-order solution y1. Nonzero when a stage leaves the right-hand side's domain, or
   when one of stages 1..4 is not finite (they enter neither y1 nor the error estimates, which catch the
   others). */
static int vb__d8_stages(const vb_ode_problem *prob, double t, double h, const double *y,
                         double k[16][VB_ODE_MAX_DIM], double *ys, double *y1, long *n_rhs)
{
    int i, s;
#define VB__D8_STAGE(s, sum)                                                                               \
    do {                                                                                                   \
        VB__D8_FOR ys[i] = y[i] + h * (sum);                                                               \
        ++*n_rhs;                                                                                          \
        if (prob->rhs(prob->user, t + vb__d8_c[s] * h, ys, k[s])) return 1;                                \
    } while (0)
    VB__D8_STAGE(1, VB__A8(1, 0));
    VB__D8_STAGE(2, VB__A8(2, 0) + VB__A8(2, 1));
    VB__D8_STAGE(3, VB__A8(3, 0) + VB__A8(3, 2));
    VB__D8_STAGE(4, VB__A8(4, 0) + VB__A8(4, 2) + VB__A8(4, 3));
    VB__D8_STAGE(5, VB__A8(5, 0) + VB__A8(5, 3) + VB__A8(5, 4));
    VB__D8_STAGE(6, VB__A8(6, 0) + VB__A8(6, 3) + VB__A8(6, 4) + VB__A8(6, 5));
    VB__D8_STAGE(7, VB__A8(7, 0) + VB__A8(7, 3) + VB__A8(7, 4) + VB__A8(7, 5) + VB__A8(7, 6));
    VB__D8_STAGE(8, VB__A8(8, 0) + VB__A8(8, 3) + VB__A8(8, 4) + VB__A8(8, 5) + VB__A8(8, 6) + VB__A8(8, 7));
    VB__D8_STAGE(9, VB__A8(9, 0) + VB__A8(9, 3) + VB__A8(9, 4) + VB__A8(9, 5) + VB__A8(9, 6) + VB__A8(9, 7) +
                        VB__A8(9, 8));
    VB__D8_STAGE(10, VB__A8(10, 0) + VB__A8(10, 3) + VB__A8(10, 4) + VB__A8(10, 5) + VB__A8(10, 6) +
                         VB__A8(10, 7) + VB__A8(10, 8) + VB__A8(10, 9));
    VB__D8_STAGE(11, VB__A8(11, 0) + VB__A8(11, 3) + VB__A8(11, 4) + VB__A8(11, 5) + VB__A8(11, 6) +
                         VB__A8(11, 7) + VB__A8(11, 8) + VB__A8(11, 9) + VB__A8(11, 10));
#undef VB__D8_STAGE
    VB__D8_FOR y1[i] = y[i] + h * (VB__A8(12, 0) + VB__A8(12, 5) + VB__A8(12, 6) + VB__A8(12, 7) + VB__A8(12, 8) +
                                   VB__A8(12, 9) + VB__A8(12, 10) + VB__A8(12, 11));
    for (s = 1; s <= 4; ++s)
        VB__D8_FOR if (!vb__finite(k[s][i])) return 1;
    return 0;
}

/* Hairer's DOP853 estimate: the 5th-order difference err5, damped where the 3rd-order difference err3 is
   much smaller (the 5th-order one then overstates the error of an 8th-order step):
   err = |h| E5 / sqrt(n (E5 + 0.01 E3)), E = sum of squares scaled by atol + rtol max(|y0|, |y1|); the RMS
   norm of h err5 (vb_dopri5's convention) when err3 dominates no more. HUGE_VAL when anything is not finite. */
static double vb__d8_error(int n, double h, const double *y, const double *y1, double k[16][VB_ODE_MAX_DIM],
                           const vb_ode_options *opt)
{
    double e5 = 0.0, e3 = 0.0, den;
    int i;
    for (i = 0; i < n; ++i) {
        double sk = vb__max(opt->atol[i] + opt->rtol * vb__max(fabs(y[i]), fabs(y1[i])), DBL_MIN);
        double bk = VB__A8(12, 0) + VB__A8(12, 5) + VB__A8(12, 6) + VB__A8(12, 7) + VB__A8(12, 8) + VB__A8(12, 9) +
                    VB__A8(12, 10) + VB__A8(12, 11);
        double d5 = vb__d8_e5[0] * k[0][i] + vb__d8_e5[5] * k[5][i] + vb__d8_e5[6] * k[6][i] + vb__d8_e5[7] * k[7][i] +
                    vb__d8_e5[8] * k[8][i] + vb__d8_e5[9] * k[9][i] + vb__d8_e5[10] * k[10][i] +
                    vb__d8_e5[11] * k[11][i];
        double d3 = bk - vb__d8_b3[0] * k[0][i] - vb__d8_b3[1] * k[8][i] - vb__d8_b3[2] * k[11][i];
        d5 /= sk;
        d3 /= sk;
        e5 += d5 * d5;
        e3 += d3 * d3;
        if (!vb__finite(y1[i])) return HUGE_VAL;
    }
    if (!vb__finite(e5) || !vb__finite(e3)) return HUGE_VAL;
    den = e5 + 0.01 * e3;
    if (!(den > 0.0)) return 0.0; /* both differences vanish: y1 is exact (a low-degree polynomial) */
    return fabs(h) * e5 / sqrt(den * n);
}

/* The end of a step that passes its error test: f(t + h, y1) into k[12] and, when dense, the degree-7
   dense output into st: the three extra stages, then c0..c3 (the cubic Hermite part, as vb_dopri5's) and
   c4..c7. Nonzero when one of these stages leaves the domain or is not finite. */
static int vb__d8_complete(const vb_ode_problem *prob, double t, double h, const double *y, double k[16][VB_ODE_MAX_DIM],
                           double *ys, vb_dense_step *st, long *n_rhs);
static int vb__d8_finish(const vb_ode_problem *prob, double t, double h, const double *y, const double *y1,
                         double k[16][VB_ODE_MAX_DIM], double *ys, int dense, vb_dense_step *st, long *n_rhs)
{
    int i;
    if (vb__eval_rhs(prob, t + h, y1, k[12], n_rhs)) return 1;
    if (!dense) return 0;
    st->t = t;
    st->h = h;
    st->degree = 7;
    VB__D8_FOR {
        double dy = y1[i] - y[i], bspl = h * k[0][i] - dy;
        st->c[0][i] = y[i];
        st->c[1][i] = dy;
        st->c[2][i] = bspl;
        st->c[3][i] = dy - h * k[12][i] - bspl;
        st->c[4][i] = st->c[5][i] = st->c[6][i] = st->c[7][i] = 0.0; /* the cubic Hermite part alone, so far */
    }
    return dense == 1 ? 0 : vb__d8_complete(prob, t, h, y, k, ys, st, n_rhs);
}

/* The three extra stages and c4..c7 of the degree-7 dense output (Hairer's contd8), onto st's cubic part. */
static int vb__d8_complete(const vb_ode_problem *prob, double t, double h, const double *y, double k[16][VB_ODE_MAX_DIM],
                           double *ys, vb_dense_step *st, long *n_rhs)
{
    int i, r;
    VB__D8_FOR ys[i] = y[i] + h * (VB__A8(13, 0) + VB__A8(13, 6) + VB__A8(13, 7) + VB__A8(13, 8) + VB__A8(13, 9) +
                                   VB__A8(13, 10) + VB__A8(13, 11) + VB__A8(13, 12));
    if (vb__eval_rhs(prob, t + vb__d8_c[13] * h, ys, k[13], n_rhs)) return 1;
    VB__D8_FOR ys[i] = y[i] + h * (VB__A8(14, 0) + VB__A8(14, 5) + VB__A8(14, 6) + VB__A8(14, 7) + VB__A8(14, 10) +
                                   VB__A8(14, 11) + VB__A8(14, 12) + VB__A8(14, 13));
    if (vb__eval_rhs(prob, t + vb__d8_c[14] * h, ys, k[14], n_rhs)) return 1;
    VB__D8_FOR ys[i] = y[i] + h * (VB__A8(15, 0) + VB__A8(15, 5) + VB__A8(15, 6) + VB__A8(15, 7) + VB__A8(15, 8) +
                                   VB__A8(15, 12) + VB__A8(15, 13) + VB__A8(15, 14));
    if (vb__eval_rhs(prob, t + vb__d8_c[15] * h, ys, k[15], n_rhs)) return 1;
    for (r = 0; r < 4; ++r) {
        const double *d = vb__d8_d[r];
        VB__D8_FOR st->c[4 + r][i] =
            h * (d[0] * k[0][i] + d[5] * k[5][i] + d[6] * k[6][i] + d[7] * k[7][i] + d[8] * k[8][i] +
                 d[9] * k[9][i] + d[10] * k[10][i] + d[11] * k[11][i] + d[12] * k[12][i] + d[13] * k[13][i] +
                 d[14] * k[14][i] + d[15] * k[15][i]);
    }
    return 0;
}
#undef VB__D8_FOR
#undef VB__A8

/* 16 stages, f(t + h, y1) the 13th; the local error goes as h^8; Hairer's DOP853 controller: safety 0.9,
   no PI term (his default for this pair), h_new/h in [1/3, 6] */
static const vb__rk_method vb__dop853_method = {
    16, 12, vb__d8_stages, vb__d8_error, vb__d8_finish, vb__d8_complete, /* n_stages, fsal, stages, error,
                                                                             finish, complete */
    1.0 / 8.0,                                          /* first_step_expo */
    0.9, 1.0 / 8.0, 0.0, 1.0 / 0.333, 1.0 / 6.0};       /* safe, expo1, beta, facc1, facc2 */

VB_API int vb_dop853(const vb_ode_problem *prob, double t0, double t1, double *y, const vb_ode_options *opt,
                     vb_ode_report *rep)
{
    double k[16][VB_ODE_MAX_DIM];
    return vb__rk_integrate(&vb__dop853_method, k, prob, t0, t1, y, opt, rep);
}

/* ------------------------------------------------------------------------------------------------
   The model: parameters, right-hand side, base condition
   ------------------------------------------------------------------------------------------------ */
#define VB__ETA_MAX 0.25      /* chi(eta) (2.23) is singular here: every solution keeps eta below it */
#define VB__ETA_COLLAPSE (VB__ETA_MAX * (1.0 - 1e-6))

#define VB__DEFAULT_RTOL 1e-8
#define VB__V_MAX 1e4 /* V* above this is a base faster than sound in glass for any bead; T* ~ V*^2 would
                         reach 1e8 and its powers the top of the double range in the tails */
#define VB__R_MAX 1e9 /* R*: the wall loss ~ 1/R* is gone long before */

VB_API vb_params vb_params_default(void)
{
    vb_params p;
    memset(&p, 0, sizeof p);
    p.N = 700.0;
    p.R = 14.0;
    p.V = 1.142;
    p.e = 0.91;
    p.e_w = 0.68;
    p.e_b = 0.91;
    p.flux = VB_FLUX_BREY;
    p.input = VB_INPUT_WARR_HUNTLEY;
    p.eos = VB_EOS_CARNAHAN_STARLING;
    p.z_top = VB_ZTOP_OPEN;
    p.rtol = VB__DEFAULT_RTOL;
    return p;
}

VB_API vb_physical vb_physical_default(void)
{
    vb_physical ph;
    memset(&ph, 0, sizeof ph);
    ph.d = 0.005;
    ph.N = 700.0;
    ph.R = 0.07;
    ph.freq = 50.0;
    ph.amp = 1.13855e-3; /* V* = A0 omega / sqrt(2 g d) = 1.142 */
    ph.g = 9.81;
    ph.e = 0.91;
    ph.e_w = 0.68;
    ph.e_b = 0.91;
    return ph;
}

/* A solution's own remaining Newton step d (in ln eta0, ln T0*): it met the tolerance with |F| up to rtol, and a
   start (or a secant) that keeps that residual passes it on (seen growing by rtol per step along a
   controller's path). 0, 0 without a Jacobian, or where the step is not of a residual's size. */
static void vb__remaining_step(const vb_result *r, double d[2])
{
    double det = r->jac[0][0] * r->jac[1][1] - r->jac[0][1] * r->jac[1][0];
    d[0] = d[1] = 0.0;
    if (det != 0.0 && vb__finite(det) && vb__finite(r->flux_residual) && vb__finite(r->number_residual) &&
        r->flux_residual < 1.0 && r->number_residual > -1.0) {
        double F0 = r->flux_residual / (2.0 - r->flux_residual), F1 = log1p(r->number_residual);
        double d0 = (-F0 * r->jac[1][1] + F1 * r->jac[0][1]) / det;
        double d1 = (-F1 * r->jac[0][0] + F0 * r->jac[1][0]) / det;
        if (fabs(d0) <= 1e-3 && fabs(d1) <= 1e-3) { /* a step of its residual's size, as it must be */
            d[0] = d0;
            d[1] = d1;
        }
    }
}

VB_API void vb_params_warm_start(vb_params *p, const vb_result *prev)
{
    double d[2];
    if (!p || !prev || prev->status != VB_OK) return;
    vb__remaining_step(prev, d);
    p->guess_eta0 = prev->eta0 * exp(d[0]);
    p->guess_T0 = prev->T0 * exp(d[1]);
    memcpy(p->guess_jac, prev->jac, sizeof p->guess_jac);
    p->guess_V = prev->V;
    memcpy(p->guess_tangent, prev->tangent_V, sizeof p->guess_tangent);
    memcpy(p->guess_curvature, prev->curvature_V, sizeof p->guess_curvature);
    memcpy(p->guess_cubic, prev->cubic_V, sizeof p->guess_cubic);
    memcpy(p->guess_V_before, prev->V_before, sizeof p->guess_V_before);
    p->guess_zm = prev->zm;
}

VB_API int vb_params_preset(vb_params *p, vb_preset preset)
{
    if (!p) return VB_ERR_INVALID_ARGUMENT;
    switch (preset) {
    case VB_PRESET_DEFAULT: p->rtol = 1e-8; return VB_OK;
    case VB_PRESET_FAST: p->rtol = 1e-5; return VB_OK;
    case VB_PRESET_PRECISE: p->rtol = 1e-11; return VB_OK;
    case VB_PRESET_PAPER:
        p->rtol = 1e-8;
        p->z_top = VB_ZTOP_PAPER;
        p->lid = 0;
        return VB_OK;
    default: return VB_ERR_INVALID_ARGUMENT;
    }
}

VB_API int vb_params_from_physical(const vb_physical *ph, vb_params *p)
{
    double g, omega;
    if (!ph || !p || !vb__finite(ph->g)) return VB_ERR_INVALID_ARGUMENT; /* finite first: under -ffast-math a
                                                                          NaN can compare equal to 0 */
    g = ph->g == 0.0 ? 9.81 : ph->g;
    if (!vb__finite(ph->d) || !vb__finite(ph->R) || !vb__finite(ph->freq) || !vb__finite(ph->amp) ||
        !vb__finite(g) || !(ph->d > 0.0) || !(ph->R > 0.0) || !(ph->freq > 0.0) || !(ph->amp > 0.0) ||
        !(g > 0.0) || !vb__finite(ph->H) || !(ph->H == 0.0 || ph->H > ph->d) || !(ph->R > 0.5 * ph->d) ||
        !vb__finite(ph->e_lid))
        return VB_ERR_INVALID_ARGUMENT; /* R > d/2: the bead must fit the cell */
    omega = 2.0 * VB__PI * ph->freq;
    if (!(ph->amp * omega * omega > g)) return VB_ERR_NOT_FLUIDIZED; /* peak acceleration <= g: grains never leave the base */
    p->N = ph->N;
    p->R = ph->R / ph->d;
    p->V = ph->amp * omega / VB__SQRT2 / sqrt(g * ph->d); /* equal mean-square velocity (section 3) */
    p->e = ph->e;
    p->e_w = ph->e_w;
    p->e_b = ph->e_b;
    if (ph->H > 0.0) { /* the highest centre sits d/2 below the lid: z* = (H - d/2)/d - 1/2 */
        p->z_top = ph->H / ph->d - 1.0;
        p->lid = 1;
        p->e_lid = ph->e_lid;
    }
    return VB_OK;
}

VB_API double vb_amplitude_from_V(double V, double freq, double d, double g)
{
    double A;
    if (!vb__finite(g)) return VB__NAN; /* before the test for 0 (see vb_params_from_physical) */
    if (g == 0.0) g = 9.81; /* as vb_physical */
    if (!vb__finite(V) || !vb__finite(freq) || !vb__finite(d) || !(V > 0.0) || !(freq > 0.0) || !(d > 0.0) ||
        !(g > 0.0))
        return VB__NAN;
    /* V^2 = A0^2 omega^2 / 2 (vb_params_from_physical), V = V* sqrt(g d), omega = 2 pi f */
    A = sqrt(2.0) * V * sqrt(g * d) / (2.0 * 3.14159265358979323846 * freq);
    return vb__finite(A) ? A : VB__NAN; /* an amplitude beyond the doubles is no answer either */
}

/* vb_physical_assess's limits (SI). Each is far outside what laboratory vibrated beds use, so a value beyond
   it is most likely a unit slip (millimetres typed as metres) or a bed no experiment could hold. */
#define VB__BEAD_MIN 1e-5   /* m: below 10 um dry grains are cohesive and carried by the air */
#define VB__BEAD_MAX 0.05   /* m: beads of vibrated beds are 0.1-10 mm */
#define VB__CELL_MAX 10.0   /* m: cell radius */
#define VB__LID_MAX 100.0   /* m: lid height */
#define VB__AMP_MAX 0.1     /* m: base amplitude */
#define VB__GAMMA_MAX 100.0 /* peak acceleration in g: shakers reach tens of g with a payload */
#define VB__FREQ_MAX 1e4    /* Hz: electrodynamic shakers reach about 10 kHz */
#define VB__HEIGHT_MAX 1.0  /* m: the centre of mass; the bed's top reaches several times higher */
#define VB__HEIGHT_MAX_R 100.0 /* the centre of mass in cell radii */

/* Append one reason to msg (separated by "; "), cut to cap bytes. */
static void vb__reason(char *msg, int cap, const char *text)
{
    size_t n;
    if (!msg || cap <= 0) return;
    n = strlen(msg);
    if ((int)n + 3 >= cap) return;
    snprintf(msg + n, (size_t)cap - n, "%s%s", n ? "; " : "", text);
}

VB_API int vb_physical_assess(const vb_physical *ph, vb_result *r, char *msg, int cap)
{
    char t[320];
    double g, omega, Gamma;
    int bits = 0, si;
    if (msg && cap > 0) msg[0] = '\0';
    if (!ph || !vb__finite(ph->g)) return 0;
    g = ph->g == 0.0 ? 9.81 : ph->g;
    si = g >= 0.1 && g <= 1000.0; /* lengths in metres: checks in metres */
    if (ph->d > 0.0 && ph->R > 0.0 && !(ph->R > 0.5 * ph->d)) {
        bits |= VB_IMPLAUSIBLE_NO_FIT;
        snprintf(t, sizeof t, "a bead of d = %g m does not fit a cell of radius R = %g m (d must be below 2 R)", ph->d, ph->R);
        vb__reason(msg, cap, t);
    }
    if (ph->H > 0.0 && ph->d > 0.0 && !(ph->H > ph->d)) {
        bits |= VB_IMPLAUSIBLE_NO_FIT;
        snprintf(t, sizeof t, "the lid at H = %g m is not above a resting bead (d = %g m)", ph->H, ph->d);
        vb__reason(msg, cap, t);
    }
    if (si && ph->d > VB__BEAD_MAX) {
        bits |= VB_IMPLAUSIBLE_BEAD;
        snprintf(t, sizeof t, "d = %g m: bead diameters are given in metres; did you mean d = %g (millimetres typed as "
                 "metres)?", ph->d, 1e-3 * ph->d);
        vb__reason(msg, cap, t);
    } else if (si && ph->d > 0.0 && ph->d < VB__BEAD_MIN) {
        bits |= VB_IMPLAUSIBLE_BEAD;
        snprintf(t, sizeof t, "d = %g m: grains below 10 um are cohesive and carried by the air, which this model of "
                 "dry, freely colliding grains does not describe", ph->d);
        vb__reason(msg, cap, t);
    }
    if (si && (ph->R > VB__CELL_MAX || ph->H > VB__LID_MAX)) {
        int lid = !(ph->R > VB__CELL_MAX);
        bits |= VB_IMPLAUSIBLE_CELL;
        snprintf(t, sizeof t, "%s = %g m: cell dimensions are given in metres; did you mean %g?", lid ? "the lid's H" : "R",
                 lid ? ph->H : ph->R, 1e-3 * (lid ? ph->H : ph->R));
        vb__reason(msg, cap, t);
    }
    omega = 2.0 * VB__PI * ph->freq;
    Gamma = ph->amp * omega * omega / g;
    if (vb__finite(Gamma) && Gamma > VB__GAMMA_MAX) {
        bits |= VB_IMPLAUSIBLE_SHAKING;
        if (ph->freq > VB__FREQ_MAX) /* the frequency is the odd one out */
            snprintf(t, sizeof t, "the peak acceleration A0 omega^2 = %.4g g (A0 = %g m at %g Hz) is beyond any vibrator "
                     "(tens of g); a frequency above %g Hz: was it given in Hz?", Gamma, ph->amp, ph->freq, VB__FREQ_MAX);
        else if (Gamma > 1e3 * VB__GAMMA_MAX || Gamma < 1e3 || ph->amp < 1e-2)
            /* read as millimetres it would not be plausible either, or the amplitude is no millimetre figure */
            snprintf(t, sizeof t, "the peak acceleration A0 omega^2 = %.4g g (A0 = %g m at %g Hz) is beyond any vibrator "
                     "(tens of g)", Gamma, ph->amp, ph->freq);
        else
            snprintf(t, sizeof t, "the peak acceleration A0 omega^2 = %.4g g (A0 = %g m at %g Hz) is beyond any vibrator "
                     "(tens of g); was the amplitude given in millimetres (A0 = %g m)?", Gamma, ph->amp, ph->freq,
                     1e-3 * ph->amp);
        vb__reason(msg, cap, t);
    } else if (si && ph->amp > VB__AMP_MAX) {
        bits |= VB_IMPLAUSIBLE_SHAKING;
        snprintf(t, sizeof t, "A0 = %g m: an amplitude above 10 cm; was it given in millimetres (A0 = %g m)?", ph->amp,
                 1e-3 * ph->amp);
        vb__reason(msg, cap, t);
    }
    if (r && r->status == VB_OK && ph->d > 0.0 && ph->R > 0.0) {
        double zb = (r->zm + 0.5) * ph->d; /* above the base plane */
        if ((si && zb > VB__HEIGHT_MAX) || zb > VB__HEIGHT_MAX_R * ph->R) {
            bits |= VB_IMPLAUSIBLE_HEIGHT;
            snprintf(t, sizeof t, "the bed's centre of mass comes out %.4g m above the base (%.4g cell radii): its grains "
                     "would fill a container several times taller than any", zb, zb / ph->R);
            vb__reason(msg, cap, t);
        }
    }
    if (r && bits) r->warnings |= VB_WARN_IMPLAUSIBLE_INPUT;
    return bits;
}

static int vb__restitution_ok(double e) { return vb__finite(e) && e > 0.0 && e <= 1.0; }

VB_API const char *vb_params_problem(const vb_params *p)
{
    double rt;
    if (!p) return "no parameters given";
    if (!vb__finite(p->rtol)) return "rtol must be 0 (the default, 1e-8) or lie in [1e-13, 0.1)"; /* before the
                                                                   test for 0: a NaN can compare equal to 0 under -ffast-math */
    rt = p->rtol == 0.0 ? VB__DEFAULT_RTOL : p->rtol;
    if (!vb__finite(p->N) || !(p->N > 0.0)) return "N must be a finite number > 0";
    if (!vb__finite(p->R) || !(p->R > 0.5) || !(p->R <= VB__R_MAX))
        return "R* must be a finite number in (0.5, 1e9] (the cell must be wider than a grain)";
    if (!vb__finite(p->V) || !(p->V > 0.0) || !(p->V <= VB__V_MAX)) return "V* must be a finite number in (0, 1e4]";
    if (!vb__restitution_ok(p->e)) return "e (grain-grain restitution) must lie in (0, 1]";
    if (!vb__restitution_ok(p->e_w)) return "e_w (grain-wall restitution) must lie in (0, 1]";
    if (!vb__restitution_ok(p->e_b)) return "e_b (grain-base restitution) must lie in (0, 1]";
    if (!vb__finite(p->z_top) || !(p->z_top >= 0.0)) return "z_top must be 0 (VB_ZTOP_OPEN: an open cell) or a finite height > 0";
    if (p->lid != 0 && p->lid != 1) return "lid must be 0 (z_top truncates an open cell) or 1 (a real lid)";
    if (p->lid == 1 && p->z_top == VB_ZTOP_OPEN) return "a lid (lid = 1) needs a height z_top > 0";
    if (!vb__finite(p->e_lid) || !(p->e_lid == 0.0 || vb__restitution_ok(p->e_lid)))
        return "e_lid (grain-lid restitution) must be 0 (the default: e_w) or lie in (0, 1]";
    if (!vb__finite(rt) || !(rt >= 1e-13) || !(rt < 0.1)) return "rtol must lie in [1e-13, 0.1)";
    if ((int)p->flux < 0 || (int)p->flux >= VB_FLUX_COUNT) return "unknown heat-flux law";
    if ((int)p->input < 0 || (int)p->input >= VB_INPUT_COUNT) return "unknown energy input";
    if (vb__input_table_kind(p->input) >= 0 &&
        (!p->ie_table || !vb__ie_table_grid_ok(p->ie_table) || p->ie_table->kind != vb__input_table_kind(p->input) ||
         p->ie_table->e_b != p->e_b))
        return "input wh-table/sine needs ie_table built for that kind and the same e_b";
    if ((int)p->eos < 0 || (int)p->eos >= VB_EOS_COUNT) return "unknown equation of state";
    if ((int)p->top < 0 || (int)p->top >= VB_TOP_COUNT) return "unknown upper boundary (top)";
    if ((int)p->second_check < VB_SECOND_NEVER || (int)p->second_check > VB_SECOND_ALWAYS)
        return "second_check must be auto (0), always (1) or never (-1)";
    if ((int)p->branch < 0 || (int)p->branch >= VB_BRANCH_COUNT) return "branch must be loose (0) or dense (1)";
    if ((int)p->integrator < 0 || (int)p->integrator >= VB_INTEGRATOR_COUNT)
        return "integrator must be auto (0), dopri5 (1) or dop853 (2)";
    if ((int)p->wall_loss < 0 || (int)p->wall_loss >= VB_WALL_LOSS_COUNT)
        return "unknown side-wall loss law (wall_loss: one of VB_WALL_LOSS_LIST, 0 = paper)";
    if (p->sensitivity & ~VB_SENS_ALL) return "sensitivity must be a set of bits 1 << vb_param (VB_SENS_ALL at most)";
    return NULL;
}

/* Each wall law's coefficients in the loss bracket (see VB__WALL_IMPL): gw_coeff = (2/R*) c r pi^(3/2)/3, and
   jenkins-louge's gw_eta, the part of p* = 1 + 2 (1 + e) eta g0 that grows with eta g0. */
static void vb__wall_init_paper(vb_model *m)
{
    m->gw_coeff = (1.0 - m->p.e_w * m->p.e_w) / (VB__SQRT2 * m->p.R); /* (2.22): 2/R* 3/(2 pi)^(3/2) pi^(3/2)/3 */
    m->gw_eta = 0.0;
}
static void vb__wall_init_kinetic(vb_model *m)
{
    vb__wall_init_paper(m);
    m->gw_coeff *= 4.0;
}
static void vb__wall_init_jl(vb_model *m)
{
    m->gw_coeff = VB__BRACKET_PER_AREA / m->p.R * VB__JL_COEFF * (1.0 - m->p.e_w);
    m->gw_eta = 2.0 * (1.0 + m->p.e) * m->gw_coeff;
}
static void vb__wall_init_jj(vb_model *m)
{
    m->gw_coeff = VB__BRACKET_PER_AREA / m->p.R * VB__JJ_COEFF * (1.0 - m->p.e_w * m->p.e_w);
    m->gw_eta = 0.0;
}

/* No wall law loses anything from a wall of e_w = 1 (gw_coeff = gw_eta = 0): the lossless beds' shortcuts. */
static int vb__wall_lossless(const vb_model *m) { return m->gw_coeff == 0.0 && m->gw_eta == 0.0; }

VB_API int vb_model_init(vb_model *m, const vb_params *p)
{
    vb_params q;
    if (!m || !p) return VB_ERR_INVALID_ARGUMENT;
    memset(m, 0, sizeof *m);
    if (vb_params_problem(p)) return VB_ERR_INVALID_ARGUMENT;
    q = *p;
    if (q.rtol == 0.0) q.rtol = VB__DEFAULT_RTOL;
    if (q.e_lid == 0.0) q.e_lid = q.e_w; /* a lid is usually of the side wall's material */
    m->p = q;
    m->lid_dissipates = q.lid && q.e_lid < 1.0;
    {
        int st = vb__flux_init(m, q.e); /* the law's constants of e; k(eta) must stay positive */
        if (st != VB_OK) return st;
    }
    m->flux_coeff = vb__flux_coeff(q.flux);
    m->gg_coeff = 24.0 * (1.0 - q.e * q.e) * m->sink_factor;
    switch (q.wall_loss) { /* gw_coeff, gw_eta */
#define VB__WALL_INIT(name, area, init, bracket, tail) \
    case name: init(m); break;
        VB__WALL_IMPL(VB__WALL_INIT)
#undef VB__WALL_INIT
    case VB_WALL_LOSS_COUNT: break; /* refused by vb_params_problem above */
    }
    m->wall = vb__wall_lossless(m) ? VB_WALL_PAPER : q.wall_loss;
    return VB_OK;
}

/* The bracket of (2.25)'s loss, 24 eta g0 (1-e^2) + gw_coeff f(eta) with the wall law's factor f, over one common
   denominator: one division where g0 and chi would take two. chi (paper, kinetic): 2(1-eta)^3 (1-4 eta). */
VB__INLINE double vb__loss_bracket_chi(const vb_model *m, double eta)
{
    double om = 1.0 - eta, om3 = om * om * om, w = 1.0 - 4.0 * eta;
    return (m->gg_coeff * eta * (2.0 - eta) * w + 2.0 * m->gw_coeff * om3 * (1.0 - 2.0 * eta)) / (2.0 * om3 * w);
}

/* g0 (johnson-jackson): (24 eta (1-e^2) + gw_coeff) g0, g0 = (2 - eta)/(2(1-eta)^3). */
VB__INLINE double vb__loss_bracket_g0(const vb_model *m, double eta)
{
    double om = 1.0 - eta;
    return (m->gg_coeff * eta + m->gw_coeff) * (2.0 - eta) / (2.0 * om * om * om);
}

/* p* = 1 + 2 (1 + e) eta g0 (jenkins-louge): gw_coeff + (24 (1-e^2) + gw_eta) eta g0. */
VB__INLINE double vb__loss_bracket_pstar(const vb_model *m, double eta)
{
    double om = 1.0 - eta;
    return m->gw_coeff + (m->gg_coeff + m->gw_eta) * eta * (2.0 - eta) / (2.0 * om * om * om);
}

VB__INLINE double vb__loss_bracket(const vb_model *m, double eta)
{
    switch (m->wall) {
#define VB__WALL_BRACKET(name, area, init, bracket, tail) \
    case name: return bracket(m, eta);
        VB__WALL_IMPL(VB__WALL_BRACKET)
#undef VB__WALL_BRACKET
    case VB_WALL_LOSS_COUNT: break;
    }
    return VB__NAN;
}

/* -dJ* /dz* of (2.25): (3/pi^(3/2)) eta T*^(3/2) [24 eta g0 (1-e^2) + chi (1-e_w^2)/(sqrt(2) R*)],
   the sum of (2.21) and 2/R* times (2.22) in units m (g d)^(3/2)/d^4. */
static double vb__dissipation(const vb_model *m, double eta, double T)
{
    return 3.0 / (VB__PI * VB__SQRTPI) * eta * T * sqrt(T) * vb__loss_bracket(m, eta);
}

VB_API double vb_model_dissipation(const vb_model *m, const double *y) { return vb__dissipation(m, y[VB_ETA], y[VB_T]); }

VB_API double vb_model_flux(const vb_model *m, const double *y)
{
    vb__flux_terms ft;
    vb_eos_terms et = vb__eos_terms(m->p.eos, y[VB_ETA]);
    vb__flux_terms_of(m, &et, y[VB_ETA], &ft);
    return -m->flux_coeff * sqrt(y[VB_T]) * (ft.k * y[VB_DT] - ft.s);
}

/* Derivation (every law): J* = -c B with B = sqrt(T) A, A = k(eta) T' - s(eta), and dJ* /dz = -Gamma,
   so dB/dz = Gamma/c. Differentiating B:
       dB/dz = (T'/(2T)) B + sqrt(T) [k T'' + eta' (dk T' - ds)]
   hence
       T'' = [Gamma/(c sqrt(T)) - T' A/(2T) - eta' (dk T' - ds)] / k,
   with eta' from (2.4). For Brey (dk = -mu* dphi, ds = mu* dpsi) this is (2.28) with its sign erratum
   corrected; for Jenkins (k = eta K) it is (2.30); for Garzo-Dufty, dk and ds carry the eta-derivatives of
   kappa* and mu* too. Tests compare it with a finite difference of B.
   Gamma/(c sqrt(T)) = (3/pi^(3/2)) eta T [bracket]/c needs no square root, and 1/T, 1/k and the bracket's
   division do not depend on one another: this function is on the integrator's serial path (each stage
   waits for the previous one), so its latency, not its operation count, sets the cost of a shot. */
VB__INLINE int vb__rhs(const vb_model *m, double z, const double *y, double *dydz)
{
    double eta = y[VB_ETA], T = y[VB_T], p = y[VB_DT];
    double inv_T, inv_k, A, deta, gam_c;
    vb_eos_terms et;
    vb__flux_terms ft;
    if (!(T > 0.0) || !(eta >= 0.0) || !(eta < VB__ETA_MAX) || !vb__finite(p) || !vb__finite(T)) return VB_ERR_NONFINITE;
    et = vb__eos_terms(m->p.eos, eta);
    vb__flux_terms_of(m, &et, eta, &ft);
    inv_T = 1.0 / T;
    inv_k = 1.0 / ft.k;
    A = ft.k * p - ft.s;
    deta = -eta * inv_T * (et.psi + et.phi * p);
    gam_c = 3.0 / (VB__PI * VB__SQRTPI) / m->flux_coeff * eta * T * vb__loss_bracket(m, eta);
    dydz[VB_ETA] = deta;
    dydz[VB_T] = p;
    dydz[VB_DT] = (gam_c - 0.5 * p * A * inv_T - deta * (ft.dk * p - ft.ds)) * inv_k;
    dydz[VB_M0] = eta;
    dydz[VB_M1] = z * eta;
    dydz[VB_M2] = T * eta;
    return 0;
}

VB_API int vb_rhs(const vb_model *m, double z, const double *y, double *dydz) { return vb__rhs(m, z, y, dydz); }

/* The same system with the flux bracket A = k T' - s = -J* / (c sqrt(T*)) in place of T' (state slot
   VB_DT): the shots integrate this form. From dB/dz = Gamma/c with B = sqrt(T) A,
       A' = Gamma/(c sqrt(T)) - A T'/(2T),   T' = (A + s)/k.
   A carries the flux itself, so the top condition J = 0 is read with the integrator's relative accuracy
   even where J is a tiny difference of k T' and s (Brey's dilute tail: T' -> mu* / (kappa* - mu*) while
   J -> 0), and it needs neither dk nor ds (the inlined law's derivatives are dead code here). */
VB__INLINE int vb__rhs_flux(const vb_model *m, double z, const double *y, double *dydz)
{
    double eta = y[VB_ETA], T = y[VB_T], A = y[VB_DT];
    double inv_T, p, deta, gam_c;
    vb_eos_terms et;
    vb__flux_terms ft;
    if (!(T > 0.0) || !(eta >= 0.0) || !(eta < VB__ETA_MAX) || !vb__finite(A) || !vb__finite(T)) return VB_ERR_NONFINITE;
    et = vb__eos_terms(m->p.eos, eta);
    vb__flux_terms_of(m, &et, eta, &ft);
    inv_T = 1.0 / T;
    p = (A + ft.s) / ft.k;
    deta = -eta * inv_T * (et.psi + et.phi * p);
    gam_c = 3.0 / (VB__PI * VB__SQRTPI) / m->flux_coeff * eta * T * vb__loss_bracket(m, eta);
    dydz[VB_ETA] = deta;
    dydz[VB_T] = p;
    dydz[VB_DT] = gam_c - 0.5 * A * p * inv_T;
    dydz[VB_M0] = eta;
    dydz[VB_M1] = z * eta;
    dydz[VB_M2] = T * eta;
    return 0;
}

/* T*' of a state in the flux form (A in slot VB_DT). */
static double vb__slope_of(const vb_model *m, const double *y)
{
    vb__flux_terms ft;
    vb_eos_terms et = vb__eos_terms(m->p.eos, y[VB_ETA]);
    vb__flux_terms_of(m, &et, y[VB_ETA], &ft);
    return (y[VB_DT] + ft.s) / ft.k;
}

/* (3.3)/(3.4): -c sqrt(T0) [k T0' - s] = J0 (the printed (3.4) has lost this minus sign). */
VB_API double vb_base_gradient(const vb_model *m, double eta0, double T0, double J0)
{
    vb__flux_terms ft;
    vb_eos_terms et = vb__eos_terms(m->p.eos, eta0);
    vb__flux_terms_of(m, &et, eta0, &ft);
    return (ft.s - J0 / (m->flux_coeff * sqrt(T0))) / ft.k;
}

/* ------------------------------------------------------------------------------------------------
   Profiles
   ------------------------------------------------------------------------------------------------ */
VB_API void vb_profile_init(vb_profile *prof, vb_profile_node *nodes, int capacity)
{
    if (!prof) return;
    prof->nodes = nodes;
    prof->capacity = nodes ? capacity : 0;
    prof->count = 0;
    prof->needed = 0;
    prof->z_top = 0.0;
    prof->has_tail = 0;
    prof->z_c = prof->eta_c = prof->T_c = prof->tail_slope = 0.0;
    prof->tail_end = HUGE_VAL;
    prof->valid = 0;
}

/* Forget what a profile holds (a failed solve must not leave the previous bed readable). */
static void vb__profile_clear(vb_profile *prof)
{
    if (!prof) return;
    prof->count = 0;
    prof->has_tail = 0;
    prof->valid = 0;
}

/* An analytic tail from (eta_c, T_c) with slope s at u = (z - z_c)/T_c (see vb_profile.has_tail). */
static void vb__tail_at(double eta_c, double T_c, double s, double u, double *eta, double *T)
{
    if (s > 0.0) {
        double l = log1p(s * u);
        if (eta) *eta = eta_c * exp(-(1.0 + s) / s * l);
        if (T) *T = T_c * (1.0 + s * u);
    } else {
        if (eta) *eta = eta_c * exp(-u);
        if (T) *T = T_c;
    }
}

static void vb__tail_eval(const vb_profile *prof, double u, double *eta, double *T)
{
    vb__tail_at(prof->eta_c, prof->T_c, prof->tail_slope, u, eta, T);
}

VB_API int vb_profile_eval(const vb_profile *prof, double z, double *eta, double *T)
{
    int lo, hi, i;
    const vb_profile_node *nd;
    double out[2];
    if (!prof) return VB_ERR_INVALID_ARGUMENT;
    if (!prof->valid) return VB_ERR_NO_PROFILE;
    if ((prof->count < 1 && !prof->has_tail) || (prof->count > 0 && !prof->nodes)) return VB_ERR_INVALID_ARGUMENT;
    if (prof->needed > prof->count) return VB_ERR_PROFILE_CAPACITY; /* a truncated recording is no profile */
    if (prof->has_tail && vb__finite(z) && z >= prof->z_c) { /* the analytic tail */
        if (z > prof->tail_end) return VB_ERR_OUT_OF_DOMAIN;
        vb__tail_eval(prof, (z - prof->z_c) / prof->T_c, eta, T);
        return VB_OK;
    }
    if (prof->count < 1) return VB_ERR_OUT_OF_DOMAIN; /* all tail: nothing below z_c */
    {
        /* the last node ends at z_top up to the rounding of its z + h */
        double last_end = prof->nodes[prof->count - 1].z + prof->nodes[prof->count - 1].h;
        if (!vb__finite(z) || z < 0.0 || z > prof->z_top || (z > last_end && last_end < prof->z_top * (1.0 - 1e-12)))
            return VB_ERR_OUT_OF_DOMAIN;
    }
    lo = 0;
    hi = prof->count - 1;
    while (lo < hi) { /* last node with nd->z <= z */
        int mid = (lo + hi + 1) / 2;
        if (prof->nodes[mid].z <= z) lo = mid; else hi = mid - 1;
    }
    nd = &prof->nodes[lo];
    for (i = 0; i < 2; ++i)
        out[i] = VB__DENSE_AT(nd->c, i, (z - nd->z) / nd->h);
    /* the interpolant can overshoot between nodes by about the tolerance; keep it in the model's
       domain (0 <= eta < 1/4, T* > 0) so that a loose solve never reports an unphysical point */
    if (eta) *eta = vb__max(0.0, vb__min(out[0], VB__ETA_COLLAPSE));
    if (T) *T = vb__max(out[1], DBL_MIN);
    return VB_OK;
}

/* ------------------------------------------------------------------------------------------------
   Shooting: one integration from the base
   ------------------------------------------------------------------------------------------------ */
/* A shot collapses where the model reaches one of its singular limits before the top: eta -> 1/4 (chi's pole,
   event at VB__ETA_COLLAPSE) or T* -> 0. Where the bed still has weight above, T* -> 0 at finite pressure
   p* = eta T* Z drives eta up as 1/T* and eta reaches 1/4 first (at T* = 4 p* / Z(1/4) = 1.30 p*), so the
   eta event catches every such collapse. Only where the bed is practically empty can T* fall to zero first;
   "zero" is then T*'s absolute tolerance in the shot, VB__T_ZERO itol T0*, below which T* is not resolved.
   Genuine solutions can cool far below T0* high up (0.5 % of T0* seen with Fourier's law and the Kumaran input
   in small cells): no fraction of T0* is a collapse in itself (docs/model.md section 6). What tells a shot
   that falls through VB__T_COLD T0* where the bed is empty is its flux: a genuine bed has spent it there
   (nothing above can dissipate it, and the top needs J* = 0), a collapsing one still carries a share
   VB__COLLAPSE_FLUX of J0*, which drives T*^(3/2) down linearly to zero within a short height. A cold shot
   with its flux spent goes on, down to T*'s true zero. */
#define VB__T_ZERO 1e-3
#define VB__T_COLD 1e-6        /* T* / T0* where a shot is asked whether it still carries a flux */
#define VB__COLLAPSE_FLUX 1e-3 /* ... a share of J0* that a spent bed no longer carries */
#define VB__STALL_NEAR 1e-3 /* a shot whose steps stall within this of eta = 1/4 (relative), or with T* below
                               this times 1e-3 T0*, has run into the singular limit: a collapse */
#define VB__OPEN_ZMAX 1e6    /* an open cell's shot ends at its tail long before z = this times T0* (a scale
                                height is ~T*; VB_MAX_STEPS bounds the work too) */
#define VB__OPEN_ZREF 50.0   /* length scale of a collapsed open-cell shot's residual */
#define VB__TAIL_SLOPE_MAX 0.5 /* a dilute tail steeper than this (Brey, e below ~0.7) converges too slowly */
#define VB__EMPTY_WEIGHT 1e-3  /* a truncating top's shot hands over to the tail at this times rtol of the weight */

/* The compressibility factor Z = p/(eta T) of (2.3) (Carnahan-Starling), 1 for the ideal gas (2.2). */
static double vb__compressibility(vb_eos eos, double eta)
{
    switch (eos) {
#define VB__EOS_Z(name, terms, Z) \
    case name: return Z(eta);
        VB__EOS_IMPL(VB__EOS_Z)
#undef VB__EOS_Z
    case VB_EOS_COUNT: break;
    }
    return VB__NAN;
}

/* p* = eta T* Z(eta). (2.4) is d(p*)/dz = -eta, so p*(z) is the grains per unit area above z: the share of
   the weight resting on a top at z_top is p*(z_top)/p*(0), and in an open cell the mass above z is p*(z). */
static double vb__pressure(const vb_model *m, double eta, double T)
{
    return eta * T * vb__compressibility(m->p.eos, eta);
}

/* ------------------------------------------------------------------------------------------------
   The top: what lies above a shot's integration. An open cell's dilute tail (vb__open_tail: the share of
   the weight where it takes over, its slope, mass, moments and loss), a Knudsen top's collisionless tail
   (vb__knudsen_tail, also under a lid), the whole bed as an atmosphere. A lid's own loss is vb_lid_loss;
   what the solver makes of the top (the truncation estimate, the open cell's limit) is vb__assess_top,
   after the solver's core, since it shoots.
   ------------------------------------------------------------------------------------------------ */
/* The share of the weight above an open cell's shot where the analytic tail takes over. The tail's own
   error in z_m*, T_m* is about w^2/2 relative (measured on Brey and Jenkins beds), so this keeps it below
   a tenth of the tolerance; 1e-3 at most, since a coarse shot must still see the bed's shape. */
static double vb__tail_weight(double rtol) { return vb__min(1e-3, sqrt(0.2 * rtol)); }

/* The slope T*' that the dilute, zero-flux top of an open cell tends to: J* = 0 with eta -> 0 in the
   unified flux form gives k(0) T*' = s(0), i.e. (kappa* - mu*) T*' = mu* for Brey (3.5) and Garzo-Dufty (its
   dilute limit is Brey's); 0 for a law without a density-gradient term (s = 0; its k(0) may vanish too:
   Jenkins'). */
static double vb__tail_slope_limit(const vb_model *m)
{
    vb_eos_terms et = vb__eos_terms(m->p.eos, 0.0);
    vb__flux_terms ft;
    vb__flux_terms_of(m, &et, 0.0, &ft);
    if (!(ft.s > 0.0)) return 0.0;
    return ft.s / ft.k;
}

typedef struct vb__dilute_tail {
    double mass;      /* grains per unit area above z: p* exactly */
    double z_mean;    /* their mean height */
    double T_mean;    /* their mean temperature */
    double loss;      /* the energy they dissipate per unit area and time */
    int converged;    /* sigma <= VB__TAIL_SLOPE_MAX (else the limit is not an answer) */
} vb__dilute_tail;

/* The dilute tail above the state y at height z of an open cell (docs/model.md). Above z the bed is dilute
   and carries almost no flux, so d ln(T*) / d ln(p*) = -sigma is nearly constant: sigma = Z T*' there (Brey:
   mu* / (kappa* - mu*); otherwise 0). With T* = T*(z) (p/p(z))^(-sigma) and eta dz = -dp:
     integral T* eta dz = T* p/(1 - sigma),  integral p dz = T* p/(1 - sigma)  (so z_mean = z + that/p),
     integral Gamma dz = (3/pi^(3/2)) T*^(3/2) p [L(0)/(1 - 3 sigma/2) + (L(eta) - L(0))/(2 - sigma/2)],
   L the loss bracket of (2.25), whose part above L(0) is proportional to eta ~ p^(1 + sigma). */
static vb__dilute_tail vb__open_tail(const vb_model *m, double z, const double *y, double sigma)
{
    vb__dilute_tail t;
    double eta = y[VB_ETA], T = y[VB_T], s, L0, L;
    t.converged = sigma <= VB__TAIL_SLOPE_MAX;
    s = vb__max(0.0, vb__min(sigma, VB__TAIL_SLOPE_MAX));
    t.mass = vb__pressure(m, eta, T);
    t.T_mean = T / (1.0 - s);
    t.z_mean = z + t.T_mean;
    L0 = vb__loss_bracket(m, 0.0);
    L = vb__loss_bracket(m, eta);
    t.loss = 3.0 / (VB__PI * VB__SQRTPI) * T * sqrt(T) * t.mass * (L0 / (1.0 - 1.5 * s) + (L - L0) / (2.0 - 0.5 * s));
    return t;
}

/* sigma = -d ln(T*) / d ln(p*) = Z T*' of a state (see vb__open_tail). */
static double vb__tail_sigma(const vb_model *m, const double *y)
{
    return vb__compressibility(m->p.eos, y[VB_ETA]) * y[VB_DT];
}

/* The Knudsen criterion of section 5: eta_v = sqrt(pi)/(24 T*) (5.1) or eta_r = sqrt(pi)/(24 R*) (5.2). */
static double vb__knudsen_eta(const vb_model *m, double T)
{
    return VB__SQRTPI / (24.0 * (m->p.top == VB_TOP_KNUDSEN_V ? T : m->p.R));
}

/* Wall loss of the isothermal tail between z_c and the height where it has thinned to eta_end (0: no lid,
   it runs to infinity): (2/R*) integral of the wall law's loss dz with eta = eta_c exp(-(z-z_c)/T_c), so
   dz = -T_c deta/eta and integral eta f(eta) dz = T_c [F(eta_c) - F(eta_end)] with F' = f, the law's factor
   (docs/model.md section 8): for chi F(eta) = eta/2 - ln(1 - 4 eta)/8. Grain-grain loss above z_c is neglected:
   the tail is collisionless by definition. */
static double vb__tail_wall_paper(const vb_model *m, double eta_c, double T_c, double eta_end)
{
    double chi_int = T_c * (0.5 * (eta_c - eta_end) - 0.125 * (log1p(-4.0 * eta_c) - log1p(-4.0 * eta_end)));
    return 2.0 / m->p.R * 3.0 * (1.0 - m->p.e_w * m->p.e_w) * T_c * sqrt(T_c) / (2.0 * VB__PI * sqrt(2.0 * VB__PI)) * chi_int;
}

static double vb__tail_wall_kinetic(const vb_model *m, double eta_c, double T_c, double eta_end)
{
    return 4.0 * vb__tail_wall_paper(m, eta_c, T_c, eta_end);
}

/* The integrals of g0 and of eta g0 from 0 (g0 = 1/(2(1-eta)^2) + 1/(2(1-eta)^3), and with u = 1 - eta,
   eta g0 = (1 - u^2)/(2u^3)), written without the cancellation of 1/(1-eta) - 1 at small eta. */
static double vb__int_g0(double eta)
{
    double om = 1.0 - eta;
    return 0.5 * eta / om + 0.25 * eta * (2.0 - eta) / (om * om);
}
static double vb__int_eta_g0(double eta)
{
    double om = 1.0 - eta;
    return 0.25 * eta * (2.0 - eta) / (om * om) + 0.5 * log1p(-eta);
}

/* jenkins-louge, f = p*: F = eta + 2 (1 + e) integral eta g0; in the bracket's coefficients gw_coeff, gw_eta. */
static double vb__tail_wall_jl(const vb_model *m, double eta_c, double T_c, double eta_end)
{
    double f_int = m->gw_coeff * (eta_c - eta_end) + m->gw_eta * (vb__int_eta_g0(eta_c) - vb__int_eta_g0(eta_end));
    return 3.0 / (VB__PI * VB__SQRTPI) * T_c * sqrt(T_c) * T_c * f_int;
}

/* johnson-jackson, f = g0. */
static double vb__tail_wall_jj(const vb_model *m, double eta_c, double T_c, double eta_end)
{
    return 3.0 / (VB__PI * VB__SQRTPI) * T_c * sqrt(T_c) * T_c * m->gw_coeff * (vb__int_g0(eta_c) - vb__int_g0(eta_end));
}

static double vb__tail_wall_loss(const vb_model *m, double eta_c, double T_c, double eta_end)
{
    switch (m->wall) {
#define VB__WALL_TAIL(name, area, init, bracket, tail) \
    case name: return tail(m, eta_c, T_c, eta_end);
        VB__WALL_IMPL(VB__WALL_TAIL)
#undef VB__WALL_TAIL
    case VB_WALL_LOSS_COUNT: break;
    }
    return VB__NAN;
}

/* Record an analytic tail above z_c, up to tail_end, in the profile. */
static void vb__profile_set_tail(vb_profile *prof, double z_c, double eta_c, double T_c, double slope, double tail_end)
{
    if (!prof) return;
    prof->has_tail = 1;
    prof->z_c = z_c;
    prof->eta_c = eta_c;
    prof->T_c = T_c;
    prof->tail_slope = slope;
    prof->tail_end = tail_end;
}

/* The Knudsen top's isothermal tail from (z_c, eta_c, T_c): its moments added to y_end, its wall loss taken
   from J_end, recorded in the profile. Under a lid at z_top the collisionless gas stops there (a Maxwellian
   atmosphere truncated: specular reflection leaves it unchanged, and a dissipating lid takes vb_lid_loss of
   the gas at the lid, as the hydrodynamic top does); without one it runs to infinity. With L = (H - z_c)/T_c:
   integral eta dz = eta_c T_c (1 - e^-L), integral eta z dz = eta_c T_c [z_c (1 - e^-L) + T_c (1 - (1 + L) e^-L)]. */
static void vb__knudsen_tail(const vb_model *m, double z_c, double eta_c, double T_c, vb_shot *out, vb_profile *prof)
{
    int lid = m->p.lid && m->p.z_top > 0.0;
    double L = lid ? vb__max(0.0, (m->p.z_top - z_c) / T_c) : HUGE_VAL, eL = lid ? exp(-L) : 0.0;
    double in = lid ? -expm1(-L) : 1.0, first = lid ? 1.0 - (1.0 + L) * eL : 1.0, mass = eta_c * T_c * in;
    double eta_end = eta_c * eL;
    out->has_zc = 1;
    out->zc = z_c;
    out->eta_c = eta_c;
    out->T_c = T_c;
    out->y_end[VB_M0] += mass;
    out->y_end[VB_M1] += eta_c * T_c * (z_c * in + T_c * first);
    out->y_end[VB_M2] += mass * T_c;
    out->J_end -= vb__tail_wall_loss(m, eta_c, T_c, eta_end);
    if (lid) {
        out->top_weight = vb__pressure(m, eta_end, T_c) / vb__pressure(m, out->eta0, out->T0);
        if (m->lid_dissipates) {
            out->lid_loss = vb_lid_loss(eta_end, T_c, m->p.e_lid);
            out->J_end -= out->lid_loss;
        }
    }
    vb__profile_set_tail(prof, z_c, eta_c, T_c, 0.0, lid ? m->p.z_top : HUGE_VAL);
}

/* The whole bed in the Knudsen regime (eta0 below the criterion): an isothermal atmosphere fed by the base. */
static int vb__shoot_all_knudsen(const vb_model *m, const double *y, vb_shot *out, vb_profile *prof)
{
    double eta0 = y[VB_ETA], T0 = y[VB_T];
    out->eta_max = eta0;
    out->z_end = 0.0;
    out->dT0 = 0.0; /* isothermal from the base up */
    memcpy(out->y_end, y, sizeof out->y_end);
    out->y_end[VB_M0] = out->y_end[VB_M1] = out->y_end[VB_M2] = 0.0;
    out->J_end = out->J0;
    if (prof) {
        prof->count = prof->needed = 0;
        prof->z_top = 0.0;
    }
    vb__knudsen_tail(m, 0.0, eta0, T0, out, prof);
    if (prof) prof->valid = 1;
    out->outcome = VB_SHOT_REACHED_TOP;
    out->residual = out->J0 != 0.0 ? out->J_end / out->J0 : out->J_end; /* J0 = 0 only for the isothermal bed */
    out->status = VB_OK;
    return VB_OK;
}

/* ------------------------------------------------------------------------------------------------
   Shooting, continued: the integration itself
   ------------------------------------------------------------------------------------------------ */
typedef struct vb__shot_ctx {
    const vb_model *m;
    double T_floor;
    double p_floor;   /* open cell: p* where the analytic tail takes over */
    int ev_knudsen;   /* index of the Knudsen event, -1 without */
    int ev_tail;      /* index of the open cell's tail event, -1 without */
    vb_profile *prof;
    double eta_max;   /* the events see every accepted step: they keep the densest eta met */
    vb_shot *out;     /* where the step callback notes what the shot passes (kn_z, watch_z) */
} vb__shot_ctx;

static int vb__shot_rhs(void *user, double z, const double *y, double *f)
{
    return vb__rhs_flux(((const vb__shot_ctx *)user)->m, z, y, f);
}

static void vb__shot_events(void *user, double z, const double *y, double *g)
{
    vb__shot_ctx *ctx = (vb__shot_ctx *)user;
    (void)z;
    if (y[VB_ETA] > ctx->eta_max) ctx->eta_max = y[VB_ETA];
    g[0] = y[VB_T] - ctx->T_floor;       /* temperature collapse */
    g[1] = VB__ETA_COLLAPSE - y[VB_ETA]; /* packing fraction reaching 1/4 */
    if (ctx->ev_knudsen >= 0) g[ctx->ev_knudsen] = vb__knudsen_eta(ctx->m, y[VB_T]) - y[VB_ETA]; /* eta falls below it */
    if (ctx->ev_tail >= 0) g[ctx->ev_tail] = vb__pressure(ctx->m, y[VB_ETA], y[VB_T]) - ctx->p_floor;
}

/* eta T* at a point of a step's dense output (the Knudsen height is where it falls through sqrt(pi)/24) */
static double vb__step_etaT(void *user, double t, int *fail)
{
    const vb_dense_step *s = (const vb_dense_step *)user;
    (void)fail;
    return vb_dense_eval(s, VB_ETA, t) * vb_dense_eval(s, VB_T, t) - VB__SQRTPI / 24.0;
}

/* Every accepted step: the profile's node, the lowest height where Kn_v = sqrt(pi)/(24 eta T*) reaches 1,
   and the state at the height the solver asked to watch, both from the step's dense output (a step that an
   event cuts short may pass them beyond the event: vb__shoot_with discards those). eta T* = p* / Z falls with
   height: by (2.4), d ln(eta T*)/dz = [-1/Z + (d ln Z/d ln eta)(psi + phi T*')] / T*, and d ln Z/d ln eta is
   about 4 eta, so it stays negative unless T*' exceeds about 1/(4 eta): the first crossing is the only one. */
/* Does this step need the full dense output (vb_ode_problem.on_step_needs)? A profile records every step;
   the watched height and the Knudsen crossing are read off the output only in the step that holds them
   (the crossing is seen from the step's ends, c[0] and c[0] + c[1], which the cubic part has exactly). */
static int vb__shot_step_needs(void *user, const vb_dense_step *s)
{
    const vb__shot_ctx *ctx = (const vb__shot_ctx *)user;
    const vb_shot *out = ctx->out;
    if (ctx->prof) return 1;
    if (out->watch_z > s->t && out->watch_z <= s->t + s->h && out->watch_y[1] == 0.0) return 1;
    if (out->kn_z < 0.0) {
        double g0 = s->c[0][VB_ETA] * s->c[0][VB_T] - VB__SQRTPI / 24.0;
        double g1 = (s->c[0][VB_ETA] + s->c[1][VB_ETA]) * (s->c[0][VB_T] + s->c[1][VB_T]) - VB__SQRTPI / 24.0;
        if (g0 > 0.0 && g1 <= 0.0) return 1;
    }
    {
        /* eta_max is also taken at the event probes: where eta may peak inside the step (a probe of the cubic
           within a quarter of the step's change of the larger end), the probes must be the full output's */
        double e0 = s->c[0][VB_ETA], e1 = e0 + s->c[1][VB_ETA], top = vb__max(e0, e1) - 0.25 * fabs(e1 - e0);
        if (vb_dense_eval(s, VB_ETA, s->t + s->h / 3.0) > top || vb_dense_eval(s, VB_ETA, s->t + 2.0 * s->h / 3.0) > top)
            return 1;
    }
    return 0;
}

static int vb__shot_step(void *user, const vb_dense_step *s, int dim)
{
    vb__shot_ctx *ctx = (vb__shot_ctx *)user;
    vb_profile *prof = ctx->prof;
    vb_shot *out = ctx->out;
    int j, i;
    (void)dim;
    if (out->kn_z < 0.0) {
        double g0 = s->c[0][VB_ETA] * s->c[0][VB_T] - VB__SQRTPI / 24.0;
        double g1 = (s->c[0][VB_ETA] + s->c[1][VB_ETA]) * (s->c[0][VB_T] + s->c[1][VB_T]) - VB__SQRTPI / 24.0;
        if (g0 > 0.0 && g1 <= 0.0) {
            vb_root rt;
            double z = s->t + s->h;
            if (vb_brent(vb__step_etaT, (void *)s, s->t, s->t + s->h, &g0, &g1, 1e-12 * (fabs(s->t) + fabs(s->h)), 0.0,
                         100, &rt) == VB_OK)
                z = rt.x;
            out->kn_z = z;
            out->kn_M0 = vb_dense_eval(s, VB_M0, z);
        }
    }
    if (out->watch_z > s->t && out->watch_z <= s->t + s->h && out->watch_y[1] == 0.0) {
        out->watch_y[0] = vb_dense_eval(s, VB_ETA, out->watch_z);
        out->watch_y[1] = vb_dense_eval(s, VB_T, out->watch_z);
        out->watch_y[2] = vb_dense_eval(s, VB_DT, out->watch_z); /* A, the flux bracket: T*' after the shot */
    }
    if (!prof) return 0;
    if (prof->count < prof->capacity) {
        vb_profile_node *nd = &prof->nodes[prof->count];
        nd->z = s->t;
        nd->h = s->h;
        for (j = 0; j < 8; ++j)
            for (i = 0; i < 3; ++i) nd->c[j][i] = s->c[j][i];
        ++prof->count;
    }
    ++prof->needed; /* keep counting past capacity so the caller learns the size needed */
    return 0;
}


/* What a completed integration's end means: a collapse, a Knudsen transition, an open cell's tail or the top. */
static void vb__shot_finish(const vb_model *m, const vb__shot_ctx *ctx, int event, vb_shot *out, vb_profile *prof)
{
    const double *y = out->y_end;
    double p0 = vb__pressure(m, out->eta0, out->T0);
    if (event == 0 || event == 1) {
        /* collapsed: T0 was too low for the base flux. Such shots lie on the side where J(z_top) > 0, so
           they get a positive residual, larger the earlier they collapsed (see vb__inner_residual). */
        double zt = m->p.z_top;
        out->outcome = event == 0 ? VB_SHOT_COLLAPSED_T : VB_SHOT_COLLAPSED_ETA;
        out->residual = zt > 0.0 ? 1.0 + (zt - out->z_end) / zt : 1.0 + VB__OPEN_ZREF / (VB__OPEN_ZREF + out->z_end);
        return;
    }
    if (event >= 0 && event == ctx->ev_knudsen) {
        /* Knudsen transition: add the isothermal tail analytically and impose that the flux at z_c feeds
           exactly the tail's wall loss (section 5) */
        vb__knudsen_tail(m, out->z_end, y[VB_ETA], y[VB_T], out, prof);
    } else if (event >= 0 && event == ctx->ev_tail) {
        /* an open cell: the dilute tail above, whose loss the flux at z_end must feed */
        vb__dilute_tail t = vb__open_tail(m, out->z_end, y, vb__tail_sigma(m, y));
        out->open_tail = 1;
        out->y_end[VB_M0] += t.mass;
        out->y_end[VB_M1] += t.mass * t.z_mean;
        out->y_end[VB_M2] += t.mass * t.T_mean;
        out->J_end -= t.loss;
        if (m->p.lid && m->p.z_top > 0.0) { /* the all but empty gas at the lid: its weight and its loss there */
            double s = vb__max(0.0, vb__min(y[VB_DT], VB__TAIL_SLOPE_MAX)), eta_l, T_l;
            vb__tail_at(y[VB_ETA], y[VB_T], s, (m->p.z_top - out->z_end) / y[VB_T], &eta_l, &T_l);
            out->top_weight = vb__pressure(m, eta_l, T_l) / p0;
            if (m->lid_dissipates) {
                out->lid_loss = vb_lid_loss(eta_l, T_l, m->p.e_lid);
                out->J_end -= out->lid_loss;
            }
        }
        vb__profile_set_tail(prof, out->z_end, y[VB_ETA], y[VB_T], vb__max(0.0, vb__min(y[VB_DT], VB__TAIL_SLOPE_MAX)),
                             m->p.z_top > 0.0 ? m->p.z_top : HUGE_VAL);
    } else {
        out->top_weight = vb__pressure(m, y[VB_ETA], y[VB_T]) / p0; /* the share resting on the top */
        if (m->lid_dissipates) { /* a lid at rest takes the flux the impacts on it lose: J(z_top) = that */
            out->lid_loss = vb_lid_loss(y[VB_ETA], y[VB_T], m->p.e_lid);
            out->J_end -= out->lid_loss;
        }
    }
    out->outcome = VB_SHOT_REACHED_TOP;
    out->residual = out->J0 != 0.0 ? out->J_end / out->J0 : out->J_end; /* J0 = 0 only for the isothermal bed */
}

/* Which integrator a shot at rtol runs, and at what tolerance. DOP853 costs more per step but its steps
   grow faster as rtol falls: it wins at tight tolerances and loses at coarse ones. The two are not held to
   one tolerance but to one accuracy: DOP853 runs at a quarter of rtol, where its error in the shot's
   outputs (J_end, M0, M1, M2) is no larger than DOPRI5's at rtol on every bed measured (at equal tolerance
   DOP853's error is the smaller at coarse rtol, but up to about four times DOPRI5's at the tightest and on
   the Fourier law's beds; bench/dop853.c measures both). */
#define VB__DOP853_BELOW 3e-7 /* auto: shots at rtol <= this run DOP853 (at 1e-6 DOPRI5 is still cheaper) */
#define VB__DOP853_TOL_FACTOR 0.25

static int vb__uses_dop853(const vb_model *m, double rtol)
{
    return m->p.integrator == VB_INTEGRATOR_DOP853 || (m->p.integrator == VB_INTEGRATOR_AUTO && rtol <= VB__DOP853_BELOW);
}

/* One shot: the model's own choices (the tail's hand-over) follow rtol, the integrator (DOP853 if use853)
   runs at itol; z_watch > 0: note the state there (vb_shot.watch_y). */
static int vb__shoot_with(const vb_model *m, double rtol, int use853, double itol, double z_watch, double eta0,
                          double T0, vb_shot *out, vb_profile *prof)
{
    vb_ode_problem prob;
    vb_ode_options opt;
    vb_ode_report rep;
    vb__shot_ctx ctx;
    double y[VB_NSTATE], zend, ie, J0, p0, A0, T_zero, z0;
    int st, open, trunc;
    if (!m || !out) return VB_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    out->eta0 = eta0;
    out->T0 = T0;
    out->kn_z = -1.0;
    out->watch_z = z_watch > 0.0 ? z_watch : -1.0;
    out->outcome = VB_SHOT_FAILED;
    out->residual = VB__NAN; /* until a shot has been made: never mistaken for a root */
    if (prof) {
        vb__profile_clear(prof);
        prof->needed = 0;
        prof->z_top = 0.0;
    }
    if (!vb__finite(eta0) || !vb__finite(T0) || !(eta0 > 0.0) || !(eta0 < VB__ETA_MAX) || !(T0 > 0.0)) {
        out->status = VB_ERR_INVALID_ARGUMENT;
        return out->status;
    }
    open = m->p.z_top == VB_ZTOP_OPEN;
    zend = open ? VB__OPEN_ZMAX * vb__min(vb__max(T0, 1.0), 1e300) : m->p.z_top;
    ie = vb__energy_input(m->p.input, m->p.ie_table, T0, m->p.V, m->p.e_b);
    J0 = vb_base_flux(eta0, T0, ie);
    p0 = vb_base_gradient(m, eta0, T0, J0);
    out->ie = ie;
    out->J0 = J0;
    out->dT0 = p0;
    if (!vb__finite(J0) || !vb__finite(p0)) {
        out->status = VB_ERR_NONFINITE;
        return out->status;
    }
    y[VB_ETA] = eta0;
    y[VB_T] = T0;
    y[VB_DT] = p0;
    y[VB_M0] = y[VB_M1] = y[VB_M2] = 0.0;
    if (m->p.top != VB_TOP_HYDRO && eta0 <= vb__knudsen_eta(m, T0)) return vb__shoot_all_knudsen(m, y, out, prof);
    A0 = -J0 / (m->flux_coeff * sqrt(T0)); /* the shot integrates the flux form (vb__rhs_flux) */
    y[VB_DT] = A0;

    ctx.m = m;
    T_zero = VB__T_ZERO * itol * T0; /* T* resolved from zero to its absolute tolerance (below) */
    ctx.T_floor = vb__max(VB__T_COLD * T0, T_zero);
    ctx.eta_max = eta0;
    ctx.prof = prof;
    ctx.out = out;
    if (eta0 * T0 <= VB__SQRTPI / 24.0) { /* collisionless from the base up */
        out->kn_z = 0.0;
        out->kn_M0 = 0.0;
    }
    /* an open cell hands over to its analytic tail where the weight above is a tolerance-sized share; a
       truncating top (the paper's z_top = 50) and a lid do where it is a thousandth of rtol: above, the bed is
       all but empty (a cold bed's eta can fall by 1e-100 below z_top, at two steps per scale height: a dense
       Fourier bed under a lid at 50 spent 300 of its 316 steps there), and the tail changes nothing the
       tolerance can see; the lid's weight and loss come from the tail's state at the lid. */
    trunc = !open && m->p.top == VB_TOP_HYDRO;
    ctx.p_floor = open ? vb__tail_weight(rtol) * vb__pressure(m, eta0, T0)
                       : trunc ? VB__EMPTY_WEIGHT * rtol * vb__pressure(m, eta0, T0) : 0.0;
    memset(&prob, 0, sizeof prob);
    prob.n_events = 2;
    ctx.ev_knudsen = m->p.top != VB_TOP_HYDRO ? prob.n_events++ : -1;
    ctx.ev_tail = open || trunc ? prob.n_events++ : -1;
    if (prof) prof->z_top = zend;
    prob.dim = VB_NSTATE;
    prob.rhs = vb__shot_rhs;
    prob.user = &ctx;
    prob.events = vb__shot_events;
    prob.event_dir[0] = -1;
    prob.event_dir[1] = -1;
    if (ctx.ev_knudsen >= 0) prob.event_dir[ctx.ev_knudsen] = +1;
    if (ctx.ev_tail >= 0) prob.event_dir[ctx.ev_tail] = -1;
    prob.on_step = vb__shot_step;
    prob.on_step_needs = vb__shot_step_needs;

    /* eta falls by many decades: relative control only (tiny atol). The other scales come from the base.
       The model's own choices above (the tail's hand-over) follow rtol; the integrator's tolerance itol. */
    memset(&opt, 0, sizeof opt);
    opt.rtol = itol;
    opt.atol[VB_ETA] = 1e-280;
    opt.atol[VB_T] = VB__T_ZERO * itol * T0;
    opt.atol[VB_DT] = 1e-3 * itol * vb__max(fabs(A0), DBL_MIN); /* J to 1e-3 rtol of the base's flux */
    opt.atol[VB_M0] = 1e-3 * itol * eta0 * T0;
    opt.atol[VB_M1] = 1e-3 * itol * eta0 * T0 * T0;
    opt.atol[VB_M2] = 1e-3 * itol * eta0 * T0 * T0;

    memset(&rep, 0, sizeof rep);
    st = VB_OK;
    rep.event = 1; /* a base within 1e-6 of eta = 1/4 has collapsed there: its event cannot fire from the
                      threshold itself, and such a shot would creep towards the pole to the step cap */
    for (z0 = 0.0; eta0 < VB__ETA_COLLAPSE;) {
        st = use853 ? vb_dop853(&prob, z0, zend, y, &opt, &rep) : vb_dopri5(&prob, z0, zend, y, &opt, &rep);
        out->n_rhs += rep.n_rhs;
        out->n_steps += rep.n_steps;
        out->n_rejected += rep.n_rejected;
        out->n_dense += rep.n_dense;
        /* cold, and the flux spent: not a collapse (a genuine bed that cools that far high up); on, with
           T*'s true zero as the floor */
        if (st == VB_OK && rep.event == 0 && ctx.T_floor > T_zero &&
            !(-m->flux_coeff * sqrt(y[VB_T]) * y[VB_DT] > VB__COLLAPSE_FLUX * J0)) {
            /* the shot goes on with what is left of its VB_MAX_STEPS: one cap per shot, so its work (and its
               profile's nodes) stays within the documented bounds */
            opt.max_steps = VB_MAX_STEPS - (out->n_steps + out->n_rejected);
            if (opt.max_steps < 1) {
                st = VB_ERR_TOO_MANY_STEPS;
                break;
            }
            ctx.T_floor = T_zero;
            z0 = rep.t;
            continue;
        }
        break;
    }
    out->z_end = rep.t;
    memcpy(out->y_end, y, sizeof y);
    out->y_end[VB_DT] = vb__slope_of(m, y); /* y_end holds T*' (see vb_shot) */
    out->eta_max = ctx.eta_max;
    if ((st == VB_ERR_STEP_TOO_SMALL || st == VB_ERR_TOO_MANY_STEPS) &&
        (y[VB_ETA] >= VB__ETA_MAX * (1.0 - VB__STALL_NEAR) || y[VB_T] <= VB__STALL_NEAR * 1e-3 * T0)) {
        /* the steps fell to round-off (or crept to the step cap) next to a singular limit: the collapse
           itself, which the event's threshold lies too close to the pole to catch (eta' grows without bound) */
        st = VB_OK;
        rep.event = y[VB_ETA] >= VB__ETA_MAX * (1.0 - VB__STALL_NEAR) ? 1 : 0;
    }
    out->status = st;
    if (st != VB_OK) {
        vb__profile_clear(prof);
        out->outcome = VB_SHOT_FAILED;
        out->residual = 1.0 + (zend - out->z_end) / zend;
        return st;
    }
    out->J_end = -m->flux_coeff * sqrt(y[VB_T]) * y[VB_DT]; /* from A itself: no cancellation */
    if (prof && rep.event >= 0) prof->z_top = out->z_end; /* the nodes end where the shot stopped */
    if (out->kn_z > out->z_end) out->kn_z = -1.0; /* noted in a step beyond the event that ended the shot */
    if (out->watch_y[1] > 0.0 && out->watch_z <= out->z_end) {
        double yw[VB_NSTATE] = {0.0};
        yw[VB_ETA] = out->watch_y[0];
        yw[VB_T] = out->watch_y[1];
        yw[VB_DT] = out->watch_y[2];
        out->watch_y[2] = vb__slope_of(m, yw);
    } else {
        out->watch_z = -1.0;
        out->watch_y[0] = out->watch_y[1] = out->watch_y[2] = 0.0;
    }
    vb__shot_finish(m, &ctx, rep.event, out, prof);
    if (prof) prof->valid = 1;
    return VB_OK;
}

/* One shot at an explicit tolerance (the solver climbs a ladder of tolerances), with its integrator. */
static int vb__shoot_watch(const vb_model *m, double rtol, double z_watch, double eta0, double T0, vb_shot *out,
                           vb_profile *prof)
{
    int use853 = m && vb__uses_dop853(m, rtol);
    return vb__shoot_with(m, rtol, use853, use853 ? VB__DOP853_TOL_FACTOR * rtol : rtol, z_watch, eta0, T0, out, prof);
}

static int vb__shoot(const vb_model *m, double rtol, double eta0, double T0, vb_shot *out, vb_profile *prof)
{
    return vb__shoot_watch(m, rtol, 0.0, eta0, T0, out, prof);
}

VB_API int vb_shoot(const vb_model *m, double eta0, double T0, vb_shot *out, vb_profile *prof)
{
    if (!m || !out) return VB_ERR_INVALID_ARGUMENT;
    return vb__shoot(m, m->p.rtol, eta0, T0, out, prof);
}

VB_API int vb_shoot_at(const vb_model *m, vb_integrator which, double itol, double eta0, double T0, vb_shot *out,
                       vb_profile *prof)
{
    int use853;
    if (!m || !out) return VB_ERR_INVALID_ARGUMENT;
    if (!vb__finite(itol) || !(itol >= 0.0) ||
        (which != VB_INTEGRATOR_AUTO && which != VB_INTEGRATOR_DOPRI5 && which != VB_INTEGRATOR_DOP853)) {
        memset(out, 0, sizeof *out);
        out->status = VB_ERR_INVALID_ARGUMENT;
        return out->status;
    }
    use853 = which == VB_INTEGRATOR_AUTO ? vb__uses_dop853(m, m->p.rtol) : which == VB_INTEGRATOR_DOP853;
    if (itol == 0.0) itol = use853 ? VB__DOP853_TOL_FACTOR * m->p.rtol : m->p.rtol;
    return vb__shoot_with(m, m->p.rtol, use853, itol, 0.0, eta0, T0, out, prof);
}

/* ------------------------------------------------------------------------------------------------
   Solver: nested shooting (section 3). Inner: T0* so that J*(z_top) = 0 at fixed eta0. Outer: eta0 so
   that 6 R*^2 integral eta = N. Both by Brent after a monotone bracket search.
   ------------------------------------------------------------------------------------------------ */
typedef struct vb__solver {
    const vb_model *m;
    double T_crit;      /* I_e*(T) > 0 below this (HUGE_VAL if it never vanishes) */
    double eta0;        /* current outer iterate */
    double T_guess;     /* warm start for the inner bracket (previous inner root), 0 if none */
    double eta_guess_T; /* eta0 at which T_guess was found */
    vb_shot shot;       /* last shot */
    vb_shot root_shot;  /* shot at the last accepted inner root */
    vb_counts work;
    int n_outer;
    int inner_status;
    int inner_overheats; /* the last inner failure: no sign change, the hottest shot still over-supplied */
    double fail_z;
    const struct vb__phase *ph; /* the running phase's settings (vb__phase_enter), NULL between phases */
    double N_max_seen;  /* the most grains of any bed the outer loop solved (to classify too_dense) */
    double outer_a, outer_b; /* the outer root's final bracket in eta0 (a jump in N shows as a tight one) */
    /* the latest outer evaluation with N below the target [0] and above it [1] (Brent's final bracket ends
       are such points): eta0, N and the Knudsen regime of the inner root found there */
    double orec_eta[2], orec_N[2];
    int orec_regime[2];
    /* the inner root with the most grains below the target: where curve following starts when the nested
       search fails (eta0 = 0: none yet) */
    double best_eta0, best_T0, best_N;
    double first_eta0, first_T0, first_N; /* and the one with the fewest grains */
    long shot_budget;   /* the running phase's cap on n_shots (0: none), from its allowance */
    long max_shots, max_rhs; /* this solve's caps: VB_MAX_SHOTS and VB_MAX_RHS, or what a target search has left */
    double z_watch;     /* z_m* of the last shot that reached the top: the next shot notes its state there */
} vb__solver;

/* What a phase of the solver may set, as one value: the nested searches' tolerances and the polish's
   temper. A strategy describes its phase and runs it (vb__phase_enter / _leave); nothing else changes the
   solver's settings, and the model is never copied to change a tolerance. */
typedef struct vb__phase {
    double rtol;        /* the inner search's shots' tolerance (the bed's rtol, or a coarse 1e-3) */
    double inner_ftol;  /* Brent's |residual| target, inner loop */
    double inner_xtol;  /* Brent's bracket width in ln T0, inner loop (a jump shows as |residual| > ftol there) */
    double outer_ftol;  /* Brent's |ln(N/N_target)| target, outer loop */
    double accept_flux; /* an inner root needs |J_top/J0| below this (else it is a collapse jump) */
    int retry_cold;     /* retry a failed warm inner solve from cold */
    int strict;         /* the polish gives up at the first sign of a poor start (a guess with a fallback) */
    long shots;         /* shots the phase may take (0: no cap of its own) */
} vb__phase;

/* The nested search at the bed's own tolerance (the safety net's settings). */
static vb__phase vb__phase_full(double rtol)
{
    vb__phase ph;
    ph.rtol = rtol;
    ph.inner_ftol = 1e-3 * rtol;
    ph.inner_xtol = 1e-14 > 1e-2 * rtol ? 1e-14 : 1e-2 * rtol; /* ends a jump sooner; a continuous root stops on ftol */
    ph.outer_ftol = 1e-2 * rtol;
    ph.accept_flux = rtol > 1e-10 ? rtol : 1e-10;
    ph.retry_cold = 0;
    ph.strict = 0;
    ph.shots = 0;
    return ph;
}

/* The cheap nested search that puts Newton in its basin: shots at 1e-3 (or the bed's looser rtol), loose
   root tolerances, a failed warm inner bracket retried cold; `shots` its allowance. */
static vb__phase vb__phase_coarse(double rtol, long shots)
{
    vb__phase ph;
    ph.rtol = rtol > 1e-3 ? rtol : 1e-3;
    ph.inner_ftol = 1e-2;
    ph.inner_xtol = 1e-4;
    ph.outer_ftol = 3e-3;
    ph.accept_flux = 5e-2;
    ph.retry_cold = 1;
    ph.strict = 0;
    ph.shots = shots;
    return ph;
}

/* Run phase ph from here on (its allowance counted from now); returns the phase it replaces. */
static const vb__phase *vb__phase_enter(vb__solver *S, const vb__phase *ph)
{
    const vb__phase *prev = S->ph;
    S->ph = ph;
    S->shot_budget = ph->shots > 0 ? S->work.n_shots + ph->shots : 0;
    return prev;
}

static void vb__phase_leave(vb__solver *S, const vb__phase *prev)
{
    S->ph = prev;
    S->shot_budget = 0;
}

/* G(theta) = I_e*(theta, 1) of Warr-Huntley, in ln theta, for Brent. */
static double vb__wh_G_ln(void *user, double lt, int *fail)
{
    (void)fail;
    return vb_ie_warr_huntley(exp(lt), 1.0, *(const double *)user);
}

/* The critical temperature T_crit, where the energy input changes sign (HUGE_VAL if it never does), of each
   input with e_b < 1. Warr-Huntley: I_e*(T, V) = V^4 G(T/V^2) (docs/model.md), so T_crit = theta_crit V^2
   with theta_crit the root of G at V = 1 (no underflow for a weak base): Brent in ln theta between 1e-6
   (slow arrivals always meet the rising base: G > 0) and the first doubling of Richman's (1 + e_b)/(1 - e_b)
   where G < 0, to 1e-13. */
static double vb__tcrit_wh(const vb_model *m)
{
    double V2 = m->p.V * m->p.V, e = m->p.e_b, lo = log(1e-6), hi, flo, fhi;
    vb_root rt;
    int i;
    hi = log((1.0 + e) / (1.0 - e));
    flo = vb_ie_warr_huntley(exp(lo), 1.0, e);
    fhi = vb_ie_warr_huntley(exp(hi), 1.0, e);
    for (i = 0; i < 200 && !(fhi < 0.0); ++i) {
        lo = hi;
        flo = fhi;
        hi += log(2.0);
        fhi = vb_ie_warr_huntley(exp(hi), 1.0, e);
    }
    if (!(fhi < 0.0) || !(flo > 0.0)) return HUGE_VAL;
    if (vb_brent(vb__wh_G_ln, &e, lo, hi, &flo, &fhi, 1e-13, 0.0, 100, &rt) != VB_OK) return HUGE_VAL;
    /* the side where I_e* is still positive */
    return exp(rt.fa > 0.0 ? rt.a : (rt.fb > 0.0 ? rt.b : rt.x)) * V2;
}

static double vb__tcrit_richman(const vb_model *m)
{
    double V2 = m->p.V * m->p.V;
    return (1.0 + m->p.e_b) * V2 / (1.0 - m->p.e_b);
}
static double vb__tcrit_none(const vb_model *m) { (void)m; return HUGE_VAL; } /* Kumaran's never extracts energy */
static double vb__tcrit_table(const vb_model *m) { return vb_ie_table_critical_T(m->p.ie_table, m->p.V); }

static double vb__critical_temperature(const vb_model *m)
{
    if (m->p.e_b >= 1.0) return HUGE_VAL; /* an elastic base never extracts energy */
    switch (m->p.input) {
#define VB__INPUT_TCRIT(name, eval, tcrit, kind) \
    case name: return tcrit(m);
        VB__INPUT_IMPL(VB__INPUT_TCRIT)
#undef VB__INPUT_TCRIT
    case VB_INPUT_COUNT: break;
    }
    return VB__NAN;
}

/* Bounded work: every residual evaluation asks first (the final recorded shot may add one more). */
static int vb__out_of_work(const vb__solver *S)
{
    return S->work.n_shots >= S->max_shots || S->work.n_rhs >= S->max_rhs || (S->shot_budget > 0 && S->work.n_shots >= S->shot_budget);
}

/* The grains a shot's bed holds: N = 6 R*^2 integral eta dz (the number condition of section 3). */
static double vb__shot_N(const vb_model *m, const vb_shot *sh) { return 6.0 * m->p.R * m->p.R * sh->y_end[VB_M0]; }

static void vb__counts_add(vb_counts *a, const vb_counts *b)
{
    a->n_rhs += b->n_rhs;
    a->n_shots += b->n_shots;
    a->n_steps += b->n_steps;
    a->n_rejected += b->n_rejected;
}

static void vb__count_shot(vb__solver *S, const vb_shot *sh)
{
    S->work.n_rhs += sh->n_rhs;
    S->work.n_steps += sh->n_steps;
    S->work.n_rejected += sh->n_rejected;
    ++S->work.n_shots;
}

/* Every shot of a solve: counted, and watching the last shot's z_m*, so that the final shot (which follows
   a shot of nearly the same bed) notes its state close to its own z_m*: the regime diagnostics there cost
   no shot of their own (vb__regime). */
static int vb__solver_shot(vb__solver *S, double rtol, double eta0, double T0, vb_shot *sh, vb_profile *prof)
{
    int st = vb__shoot_watch(S->m, rtol, S->z_watch, eta0, T0, sh, prof);
    vb__count_shot(S, sh);
    if (sh->outcome == VB_SHOT_REACHED_TOP && sh->y_end[VB_M0] > 0.0) S->z_watch = sh->y_end[VB_M1] / sh->y_end[VB_M0];
    return st;
}

/* Inner residual in x = ln T0. For a shot that reaches z_top, J_top = J0 - D with D > 0 the dissipation,
   and r = J_top/(2 J0 - J_top) = (J0 - D)/(J0 + D) lies in (-1, 1) with the sign of J_top: bounded even
   where J0 -> 0 at the critical temperature. Collapsed shots (T0 too low) return 1 + (distance not
   reached)/z_top > 1: same sign as the small-T0 side, so the collapse boundary never looks like a root. */
static double vb__inner_residual(void *user, double x, int *fail)
{
    vb__solver *S = (vb__solver *)user;
    if (vb__out_of_work(S)) {
        *fail = VB_ERR_WORK_LIMIT;
        return 0.0;
    }
    vb__solver_shot(S, S->ph->rtol, S->eta0, exp(x), &S->shot, NULL);
    if (S->shot.outcome == VB_SHOT_REACHED_TOP) return S->shot.J_end / (2.0 * S->shot.J0 - S->shot.J_end);
    if (!vb__finite(S->shot.residual)) *fail = S->shot.status != VB_OK ? S->shot.status : VB_ERR_NONFINITE;
    return S->shot.residual;
}

/* Expand [x, x + dx k] until f changes sign. f is decreasing if sign_above < 0 (root above x where f > 0).
   Returns VB_OK with a bracket, VB_ERR_NO_SIGN_CHANGE if the bounds are reached, or f's failure. */
static int vb__bracket(vb_scalar_fn f, void *user, double x0, double dx, double xmin, double xmax, int increasing,
                       double ftol, double *a, double *fa, double *b, double *fb)
{
    int fail = 0, i;
    double x = x0, fx = f(user, x, &fail), xn, fn;
    if (fail) return fail;
    if (!vb__finite(fx)) return VB_ERR_NONFINITE;
    for (i = 0; i < 60; ++i) {
        int up = increasing ? (fx < 0.0) : (fx > 0.0); /* direction of the root */
        if (fabs(fx) <= ftol) { /* already a root to the tolerance: a degenerate bracket [x, x] */
            *a = *b = x;
            *fa = *fb = fx;
            return VB_OK;
        }
        xn = up ? vb__min(x + dx, xmax) : vb__max(x - dx, xmin);
        if (xn == x) return VB_ERR_NO_SIGN_CHANGE;
        fn = f(user, xn, &fail);
        if (fail) return fail;
        if (!vb__finite(fn)) return VB_ERR_NONFINITE;
        if (!vb__same_sign(fx, fn) || fn == 0.0) {
            if (xn > x) { *a = x; *fa = fx; *b = xn; *fb = fn; }
            else { *a = xn; *fa = fn; *b = x; *fb = fx; }
            return VB_OK;
        }
        x = xn;
        fx = fn;
        dx *= 2.0;
    }
    return VB_ERR_NO_SIGN_CHANGE;
}

/* Base temperature estimate of a dilute isothermal bed: Kumaran-like input 16 T V^2 against grain-grain
   and wall loss of eta = eta0 exp(-z/T) (the wall law's dilute term gw_coeff: its factor f -> 1). Only a
   starting point for the bracket search. */
static double vb__isothermal_T0(const vb_model *m, double eta0)
{
    double loss = 12.0 * (1.0 - m->p.e * m->p.e) * eta0 + m->gw_coeff;
    return 2.0 * m->p.V / (pow(2.0, 0.75) * sqrt(vb__max(loss, 1e-12)));
}


static int vb__solve_inner_from(vb__solver *S)
{
    const vb_model *m = S->m;
    double xmax, xmin, x0, a, b, fa, fb;
    vb_root rt;
    int st;
    /* ln T0 in [ln T_hi - ln 1e9, ln T_hi]: T_hi just below T_crit, where J0 > 0 still; far below it
       every shot collapses. Without a T_crit the input grows without bound: T_hi = 1e6 max(V*^2, 1). */
    xmax = vb__finite(S->T_crit) ? log(S->T_crit) + log1p(-1e-9) : log(1e6 * vb__max(m->p.V * m->p.V, 1.0));
    xmin = xmax - log(1e9);
    if (S->T_guess > 0.0) {
        /* the previous inner root, carried to this eta0 by the isothermal estimate's trend */
        x0 = log(S->T_guess) + log(vb__isothermal_T0(m, S->eta0) / vb__isothermal_T0(m, S->eta_guess_T));
    } else {
        double T = vb__isothermal_T0(m, S->eta0);
        if (vb__finite(S->T_crit)) T = vb__min(T, 0.5 * S->T_crit);
        x0 = log(T);
    }
    x0 = vb__max(vb__min(x0, xmax), xmin);
    st = vb__bracket(vb__inner_residual, S, x0, S->T_guess > 0.0 ? 0.05 : 0.2, xmin, xmax, 0, S->ph->inner_ftol, &a, &fa,
                     &b, &fb);
    /* no sign change up to the hottest T0* the input allows (no T_crit): the base gives more than the bed
       can lose at any temperature */
    S->inner_overheats = st == VB_ERR_NO_SIGN_CHANGE && !vb__finite(S->T_crit) && S->shot.T0 >= exp(xmax) * (1.0 - 1e-9) &&
                         S->shot.outcome == VB_SHOT_REACHED_TOP && S->shot.J_end > 0.0;
    if (st != VB_OK) return st;
    if (a == b) {
        rt.x = a;
    } else {
        st = vb_brent(vb__inner_residual, S, a, b, &fa, &fb, S->ph->inner_xtol, S->ph->inner_ftol, 200, &rt);
        if (st != VB_OK) return st;
    }
    if (S->shot.T0 != exp(rt.x)) {
        vb__solver_shot(S, S->ph->rtol, S->eta0, exp(rt.x), &S->shot, NULL);
    }
    /* accept only a continuous root: the shot reached the top and its flux residual is small */
    if (S->shot.outcome != VB_SHOT_REACHED_TOP || !(fabs(S->shot.J_end / S->shot.J0) <= S->ph->accept_flux)) {
        S->fail_z = S->shot.z_end;
        return VB_ERR_NO_CONVERGENCE;
    }
    S->root_shot = S->shot;
    S->T_guess = S->shot.T0;
    S->eta_guess_T = S->eta0;
    return VB_OK;
}

/* Solve the inner problem at S->eta0. On success S->root_shot reached z_top with |J_top/J0| small. A warm
   bracket that fails (beds with several inner branches, e.g. narrow cells) is retried from cold. */
static int vb__solve_inner(vb__solver *S)
{
    int st = vb__solve_inner_from(S);
    if (st != VB_OK && S->T_guess > 0.0 && S->ph->retry_cold) {
        double keep = S->T_guess;
        S->T_guess = 0.0;
        st = vb__solve_inner_from(S);
        if (st != VB_OK) S->T_guess = keep;
    }
    return st;
}

/* The Knudsen regime of a shot: 0 all tail (z_c = 0), 1 a layer and a tail, 2 no transition below z_top. */
static int vb__knudsen_regime(const vb_shot *sh) { return !sh->has_zc ? 2 : sh->zc == 0.0 ? 0 : 1; }

/* Outer residual in eta0: ln(N(eta0)/N). */
static double vb__outer_residual(void *user, double eta0, int *fail)
{
    vb__solver *S = (vb__solver *)user;
    const vb_model *m = S->m;
    int st;
    S->eta0 = eta0;
    ++S->n_outer;
    st = vb__solve_inner(S);
    S->inner_status = st;
    if (st != VB_OK) {
        *fail = st;
        return 0.0;
    }
    S->N_max_seen = vb__max(S->N_max_seen, vb__shot_N(m, &S->root_shot));
    {
        double Nm = vb__shot_N(m, &S->root_shot);
        int k = Nm > m->p.N;
        S->orec_eta[k] = eta0;
        S->orec_N[k] = Nm;
        S->orec_regime[k] = vb__knudsen_regime(&S->root_shot);
        if (!k && Nm > S->best_N) {
            S->best_eta0 = eta0;
            S->best_T0 = S->root_shot.T0;
            S->best_N = Nm;
        }
        if (!(S->first_eta0 > 0.0) || Nm < S->first_N) {
            S->first_eta0 = eta0;
            S->first_T0 = S->root_shot.T0;
            S->first_N = Nm;
        }
    }
    return log(vb__shot_N(m, &S->root_shot) / m->p.N);
}

/* Bracket the outer root, walking up or down in eta0 from a guess. Two ways a bed is too dense: the inner
   problem loses its root above some eta* (the base layer collapses onto eta = 1/4; found by bisection) with
   N(eta*) still short of the target, or N(eta0) peaks below 1/4 short of it (found by golden section). A
   peak above the target means a second, denser solution exists: flagged, and the looser one returned. */
static int vb__outer_bracket(vb__solver *S, double x, double xmax, double *a, double *fa, double *b, double *fb,
                             int *second)
{
    double fx, xprev = 0.0, fprev = -HUGE_VAL, slope = 1.0; /* d ln N / d ln eta0, about 1 for dilute beds */
    int fail = 0, i, k;
    /* a guess without an inner root: come down until one exists */
    for (k = 0;; ++k) {
        fail = 0;
        fx = vb__outer_residual(S, x, &fail);
        if (!fail) break;
        if (fail != VB_ERR_NO_CONVERGENCE && fail != VB_ERR_NO_SIGN_CHANGE) return fail;
        if (k >= 40) { /* over-supplied up to the hottest T0* searched: no steady state if only walls could
                          take energy out of a collisionless top and they are elastic; else unsettled */
            if (fail != VB_ERR_NO_SIGN_CHANGE) return fail;
            if (!S->inner_overheats) return VB_ERR_NOT_FLUIDIZED;
            return vb__wall_lossless(S->m) && S->m->p.top != VB_TOP_HYDRO ? VB_ERR_NO_STEADY_STATE : VB_ERR_NO_CONVERGENCE;
        }
        x *= 0.5;
    }
    if (fabs(fx) <= S->ph->outer_ftol) {
        *a = *b = x;
        *fa = *fb = fx;
        return VB_OK;
    }
    if (fx > 0.0) { /* too many grains at the guess: walk down, secant steps in ln eta0 */
        for (i = 0; i < 60; ++i) {
            double st_ln = vb__max(-3.0, vb__min(-0.05, -1.25 * fx / slope)), xn = x * exp(st_ln), fn;
            fail = 0;
            fn = vb__outer_residual(S, xn, &fail);
            if (fail) return fail;
            if (fabs(fn) <= S->ph->outer_ftol) {
                *a = *b = xn;
                *fa = *fb = fn;
                return VB_OK;
            }
            if (fn <= 0.0) {
                *a = xn; *fa = fn; *b = x; *fb = fx;
                return VB_OK;
            }
            if ((fx - fn) / (-st_ln) > 0.1) slope = (fx - fn) / (-st_ln);
            x = xn;
            fx = fn;
        }
        return VB_ERR_NO_CONVERGENCE;
    }
    for (i = 0; i < 60; ++i) { /* too few grains: walk up, secant steps with a 10 % overshoot; short steps,
                                     since dense beds lose their inner root not far above the answer */
        double st_ln = vb__max(0.02, vb__min(0.4, -1.1 * fx / slope)), xn = vb__min(x * exp(st_ln), xmax), fn;
        if (xn <= x) return VB_ERR_TOO_DENSE;
        fail = 0;
        fn = vb__outer_residual(S, xn, &fail);
        if (fail == VB_ERR_NO_CONVERGENCE || fail == VB_ERR_NO_SIGN_CHANGE) {
            /* no inner root at xn: bisect for the edge of the region that has one */
            double good = x, fgood = fx, bad = xn;
            /* to a tenth of the outer tolerance: the coarse phase only needs to know the edge is there */
            for (k = 0; k < 60 && bad - good > vb__max(1e-9, 0.1 * S->ph->outer_ftol) * bad; ++k) {
                double mid = 0.5 * (good + bad), fm;
                fail = 0;
                fm = vb__outer_residual(S, mid, &fail);
                if (fail == VB_ERR_NO_CONVERGENCE || fail == VB_ERR_NO_SIGN_CHANGE) {
                    bad = mid;
                } else if (fail) {
                    return fail;
                } else if (fm >= 0.0) {
                    *a = good; *fa = fgood; *b = mid; *fb = fm;
                    return VB_OK;
                } else {
                    good = mid;
                    fgood = fm;
                }
            }
            return VB_ERR_TOO_DENSE;
        }
        if (fail) return fail;
        if (fabs(fn) <= S->ph->outer_ftol) {
            *a = *b = xn;
            *fa = *fb = fn;
            return VB_OK;
        }
        if (fn >= 0.0) {
            *a = x; *fa = fx; *b = xn; *fb = fn;
            return VB_OK;
        }
        if (fn < fx && xprev > 0.0) {
            /* N fell: its peak lies in [xprev, xn]. Golden section for the maximum. */
            const double gr = 0.6180339887498949;
            double lo = xprev, hi = xn, c1 = hi - gr * (hi - lo), c2 = lo + gr * (hi - lo), f1, f2;
            fail = 0;
            f1 = vb__outer_residual(S, c1, &fail);
            if (!fail) f2 = vb__outer_residual(S, c2, &fail); else f2 = 0.0;
            for (k = 0; k < 60 && !fail && hi - lo > vb__max(1e-7, 0.1 * S->ph->outer_ftol) * hi; ++k) {
                if (f1 >= 0.0 || f2 >= 0.0) break;
                if (f1 > f2) { hi = c2; c2 = c1; f2 = f1; c1 = hi - gr * (hi - lo); f1 = vb__outer_residual(S, c1, &fail); }
                else { lo = c1; c1 = c2; f1 = f2; c2 = lo + gr * (hi - lo); f2 = vb__outer_residual(S, c2, &fail); }
            }
            if (fail) return fail;
            if (f1 >= 0.0 || f2 >= 0.0) {
                *second = 1;
                *a = xprev; *fa = fprev;
                if (f1 >= 0.0) { *b = c1; *fb = f1; } else { *b = c2; *fb = f2; }
                return VB_OK;
            }
            return VB_ERR_TOO_DENSE;
        }
        if ((fn - fx) / log(xn / x) > 0.1) slope = (fn - fx) / log(xn / x);
        xprev = x;
        fprev = fx;
        x = xn;
        fx = fn;
    }
    return VB_ERR_TOO_DENSE;
}

/* The nested solve (the paper's scheme) with the solver's current model and tolerances: on success
   S->root_shot is the inner root at the outer root. */
static int vb__nested(vb__solver *S, int *second)
{
    const vb_model *m = S->m;
    double eta_hi = VB__ETA_COLLAPSE, eta_guess = 0.05, a = 0, b = 0, fa = 0, fb = 0;
    vb_root rt;
    int st, i;
    memset(&rt, 0, sizeof rt);
    /* first guess: isothermal dilute bed, N = 6 R*^2 eta0 T0(eta0), a few fixed-point passes */
    for (i = 0; i < 20; ++i) {
        double T = vb__isothermal_T0(m, eta_guess);
        if (vb__finite(S->T_crit)) T = vb__min(T, 0.5 * S->T_crit);
        eta_guess = vb__min(0.1, m->p.N / (6.0 * m->p.R * m->p.R * T));
    }
    eta_guess = vb__max(eta_guess, 1e-9);
    S->T_guess = 0.0;
    st = vb__outer_bracket(S, eta_guess, eta_hi, &a, &fa, &b, &fb, second);
    if (st == VB_OK && a == b) rt.x = rt.a = rt.b = a;
    else if (st == VB_OK) st = vb_brent(vb__outer_residual, S, a, b, &fa, &fb, 1e-15, S->ph->outer_ftol, 200, &rt);
    if (st == VB_OK) {
        S->outer_a = vb__min(rt.a, rt.b);
        S->outer_b = vb__max(rt.a, rt.b);
    }
    if (st == VB_OK && S->root_shot.eta0 != rt.x) {
        S->eta0 = rt.x;
        st = vb__solve_inner(S);
    }
    return st;
}

/* Newton polish on both unknowns at once. x = (ln eta0, ln T0*); F = (J_top/(2 J0 - J_top), ln(N_model/N)),
   one shot per evaluation. The Jacobian starts as a finite difference of cheap shots and is kept up to date
   by Broyden's rank-one updates. Each shot's tolerance follows the residual it is expected to resolve
   (about |F|^2 after a Newton step), so only the last one or two shots run at the full rtol; the last shot,
   when converged, is the answer (and the recorded profile). prev_* receive the previous iterate's bulk
   numbers, for the error estimate. Returns VB_ERR_NO_CONVERGENCE when Newton leaves the basin. */
typedef struct vb__polish_out {
    vb_shot fin;
    double prev_zm, prev_Tm; /* bulk numbers of the shot before the final one */
    double root_scale;       /* |remaining Newton step| / |last step|: how much of the last change is left */
    double jac[2][2];
    double bulk_jac[2][2];   /* d(z_m*, T_m*)/d(ln eta0, ln T0*) from the starting differences, if have_bulk_jac */
    int have_bulk_jac;
    int iterations;
    int verified;            /* the guess itself met the tolerance: jac is the one given with it, or all 0 */
    double err_base;         /* > 0: the integration error in rtol without a lever, when the default's is short */
} vb__polish_out;

/* F of a shot that reached the top. */
static int vb__polish_F(const vb_model *m, const vb_shot *sh, double F[2])
{
    F[0] = sh->J_end / (2.0 * sh->J0 - sh->J_end);
    F[1] = log(vb__shot_N(m, sh) / m->p.N);
    return vb__finite(F[0]) && vb__finite(F[1]) ? VB_OK : VB_ERR_NONFINITE;
}

static int vb__polish_eval(vb__solver *S, const double x[2], double tol, double F[2], vb_shot *sh, vb_profile *prof)
{
    const vb_model *m = S->m;
    double eta0 = exp(x[0]), T0 = exp(x[1]);
    sh->outcome = VB_SHOT_FAILED; /* until a shot is made: callers read it */
    if (vb__out_of_work(S)) return VB_ERR_WORK_LIMIT;
    if (!(eta0 < VB__ETA_COLLAPSE) || !(T0 < S->T_crit) || !(eta0 > 0.0) || !(T0 > 0.0))
        return VB_ERR_NO_CONVERGENCE;
    vb__solver_shot(S, tol, eta0, T0, sh, prof);
    if (sh->outcome != VB_SHOT_REACHED_TOP) return VB_ERR_NO_CONVERGENCE;
    return vb__polish_F(m, sh, F);
}

static double vb__maxabs2(const double v[2]) { return vb__max(fabs(v[0]), fabs(v[1])); }

/* Column j of the Jacobian by a forward difference of length h at tolerance tol. */
static int vb__polish_column(vb__solver *S, const double x[2], const double F[2], int j, double h, double tol,
                             double Jm[2][2], vb_shot *sh)
{
    double xs[2], Fs[2];
    int st;
    xs[0] = x[0];
    xs[1] = x[1];
    xs[j] += h;
    st = vb__polish_eval(S, xs, tol, Fs, sh, NULL);
    if (st != VB_OK) return st;
    Jm[0][j] = (Fs[0] - F[0]) / h;
    Jm[1][j] = (Fs[1] - F[1]) / h;
    return VB_OK;
}

/* The first shot: the coarse phase's root shot if given, else one at *tol0; a guess that collapses is
   retried finer (a narrow band of T0*) or warmed up (too cold). */
static int vb__polish_start(vb__solver *S, double eta0, double T0, const vb_shot *first, double x[2], double *tol0,
                            double F[2], vb_shot *sh)
{
    int k, st;
    if (first && first->outcome == VB_SHOT_REACHED_TOP && first->eta0 == eta0 && first->T0 == T0) {
        *sh = *first; /* at tol0 already: not shot again */
        return vb__polish_F(S->m, sh, F);
    }
    st = vb__polish_eval(S, x, *tol0, F, sh, NULL);
    /* a guess in a narrow band of T0* (a dense solution near eta = 1/4) can collapse at a coarse tolerance
       and reach the top at a finer one: then the whole polish runs finer */
    if (st != VB_OK && sh->outcome != VB_SHOT_REACHED_TOP && sh->outcome != VB_SHOT_FAILED && *tol0 > 1e-6 &&
        !(S->ph && S->ph->strict)) {
        double keep = *tol0;
        *tol0 = vb__max(S->m->p.rtol, 1e-6);
        st = vb__polish_eval(S, x, *tol0, F, sh, NULL);
        if (st != VB_OK) *tol0 = keep; /* just too cold: warmed up below at the cheap tolerance */
    }
    for (k = 0; st != VB_OK && sh->outcome != VB_SHOT_REACHED_TOP && sh->outcome != VB_SHOT_FAILED &&
                k < (S->ph && S->ph->strict ? 3 : 6);
         ++k) {
        /* a guess from a weaker-driven neighbour is too cold and collapses: warm it up (growing steps) */
        x[1] += 0.05 * (1 << k);
        st = vb__polish_eval(S, x, *tol0, F, sh, NULL);
    }
    return st;
}

/* The starting Jacobian by forward differences of cheap shots (h = 1e-3 in ln eta0*, ln T0*); backward
   if forward leaves the basin, then both a hundred times shorter (a narrow band). A band too narrow for
   the coarse shots (a dense solution at its branch's end, where a 1e-3 shot collapses a step of 1e-5 away)
   moves the whole polish to 1e-6 (*tol0) and recomputes F there. */
static int vb__polish_jacobian(vb__solver *S, const double x[2], double F[2], double *tol0, double Jm[2][2],
                               vb_shot *sh, double G[2][2])
{
    const double h = 1e-3;
    double zm = sh->y_end[VB_M1] / sh->y_end[VB_M0], Tm = sh->y_end[VB_M2] / sh->y_end[VB_M0];
    int j, tries, st;
    for (j = 0; j < 2; ++j) {
        for (tries = 0;; ++tries) {
            double hj = (tries & 1 ? -h : h) * (tries >= 2 ? 1e-2 : 1.0);
            st = vb__polish_column(S, x, F, j, hj, *tol0, Jm, sh);
            if (st == VB_OK) {
                /* the bulk numbers' differences from the same shots: the root error's lever (vb__finish) */
                G[0][j] = (sh->y_end[VB_M1] / sh->y_end[VB_M0] - zm) / hj;
                G[1][j] = (sh->y_end[VB_M2] / sh->y_end[VB_M0] - Tm) / hj;
                break;
            }
            if (tries >= 3 && *tol0 > 1e-6 && sh->outcome != VB_SHOT_FAILED && st == VB_ERR_NO_CONVERGENCE) {
                *tol0 = vb__max(S->m->p.rtol, 1e-6);
                st = vb__polish_eval(S, x, *tol0, F, sh, NULL);
                if (st != VB_OK) return st;
                zm = sh->y_end[VB_M1] / sh->y_end[VB_M0];
                Tm = sh->y_end[VB_M2] / sh->y_end[VB_M0];
                j = -1; /* both differences again, at the new tolerance */
                break;
            }
            if (tries >= 3) return st;
        }
    }
    return VB_OK;
}

/* The tolerance the next Newton shot needs, from the residual f = |F|, the Jacobian's relative error lin
   and the last shot's tolerance. Its residual will be about pred = max(f^2, lin f) (Newton's quadratic
   term, and the linear one of an approximate Jacobian), and no better than the last shot's noise (a
   shot's F is good to 0.03-0.1 of its tolerance). If pred is within 2 rtol, this shot may be the answer and
   runs at rtol: the answer needs |J_top/J0| ~ 2 F[0] within rtol, and lin is an upper bound (a warm
   start's Jacobian is often ten times better), but a miss costs only the difference between a shot at rtol
   and one at 3 rtol (an eighth of a shot) where a hit saves a whole one, so aiming pays from a one-in-seven
   chance (a controller's steps of 1e-3 and 1 % in V*: 1.25 and 2.5 final-shot units, not 2.9 and 3.7; cold
   solves alike). If only the next step should land within rtol, this shot need only resolve F to about
   rtol: 3 rtol does, and is cheaper. Otherwise a shot ten times finer than the residual it must resolve. */
static double vb__polish_tol(double f, double lin, double tol_prev, double tol0, double rtol)
{
    double pred = vb__max(vb__max(f * f, lin * f), 0.1 * tol_prev); /* F itself is only this good */
    double pred2 = vb__max(pred * pred, lin * pred), tol;
    if (pred <= 2.0 * rtol) tol = rtol;                      /* this shot may be the answer */
    else if (pred2 <= rtol) tol = vb__min(tol0, 3.0 * rtol); /* the next one should be */
    else tol = vb__min(tol0, vb__max(rtol, 0.1 * pred));
    return tol < 2.0 * rtol ? rtol : tol;
}

/* Broyden's update J += ((Fn - F) - J dx) dx^T / |dx|^2, only when the change in F stands above the shots'
   noise: twenty times their tolerances (a shot's F is good to 0.03-0.1 of its tolerance, so the change is
   known to about 0.5 %); a small step between noisy shots would corrupt J. */
static void vb__broyden(double Jm[2][2], const double dx[2], const double F[2], const double Fn[2], double noise)
{
    double dd = dx[0] * dx[0] + dx[1] * dx[1];
    if (dd > 0.0 && vb__max(fabs(Fn[0] - F[0]), fabs(Fn[1] - F[1])) > 20.0 * noise) {
        double r0 = Fn[0] - F[0] - (Jm[0][0] * dx[0] + Jm[0][1] * dx[1]);
        double r1 = Fn[1] - F[1] - (Jm[1][0] * dx[0] + Jm[1][1] * dx[1]);
        Jm[0][0] += r0 * dx[0] / dd; Jm[0][1] += r0 * dx[1] / dd;
        Jm[1][0] += r1 * dx[0] / dd; Jm[1][1] += r1 * dx[1] / dd;
    }
}

/* The same rank-one update for G = d(z_m*, T_m*)/dx along the Newton step dx, from the previous iterate's
   bulk numbers (out->prev_*) to this shot's: G follows the iterates from the start to the solution, where
   vb__error_estimate uses it. The shots' noise in z_m*, T_m* is their tolerance of the values. */
static void vb__broyden_bulk(vb__polish_out *out, const double dx[2], const vb_shot *sh, double tol)
{
    double q0[2], q[2];
    q0[0] = out->prev_zm;
    q0[1] = out->prev_Tm;
    q[0] = sh->y_end[VB_M1] / sh->y_end[VB_M0];
    q[1] = sh->y_end[VB_M2] / sh->y_end[VB_M0];
    vb__broyden(out->bulk_jac, dx, q0, q, tol * vb__max(fabs(q[0]), fabs(q[1])));
}

static void vb__polish_prev(const vb_shot *sh, vb__polish_out *out)
{
    out->prev_zm = sh->y_end[VB_M1] / sh->y_end[VB_M0];
    out->prev_Tm = sh->y_end[VB_M2] / sh->y_end[VB_M0];
}

/* A guess whose cheap shot lands within that shot's noise (0.03-0.1 of its tolerance) may be a solution
   already (a re-solve, a controller holding still): one shot at full tolerance verifies it. If it meets the
   tolerance it is the answer; if not, its residual is the first Newton step's, so it is not wasted. */
#define VB__VERIFY_NOISE 0.3 /* |F| of the cheap shot, in units of its tolerance, below which a guess is verified */

static int vb__polish_verify(vb__solver *S, const double x[2], const double (*jac)[2], vb_profile *prof,
                             double Fv[2], vb_shot *v, vb__polish_out *out)
{
    const double rtol = S->m->p.rtol;
    int st = vb__polish_eval(S, x, rtol, Fv, v, prof);
    if (st != VB_OK) return st;
    if (!(fabs(v->J_end / v->J0) <= rtol && fabs(Fv[1]) <= rtol)) return VB_ERR_NO_CONVERGENCE;
    out->fin = *v;
    vb__polish_prev(v, out); /* no Newton change left to estimate: the error is the tolerance's */
    out->root_scale = 0.0;
    if (jac) memcpy(out->jac, jac, sizeof out->jac);
    else memset(out->jac, 0, sizeof out->jac);
    out->iterations = 0;
    out->verified = 1;
    out->err_base = 0.0;
    return VB_OK;
}

static int vb__polish(vb__solver *S, double eta0, double T0, const double (*jac)[2], const vb_shot *first,
                      double tol_start, int verify, vb_profile *prof, vb__polish_out *out)
{
    /* cheap shots at rtol 1e-3 cost a fifth of a 1e-8 shot, and their finite differences are accurate to a
       few 1e-4 (their errors are correlated: same step sequence), which is all Newton needs. tol_start > 0
       replaces the 1e-3 (a solution in a narrow band of T0*, like the denser one near a bed's capacity,
       needs finer shots to stay in it). */
    const double rtol = S->m->p.rtol;
    double tol0 = vb__max(rtol, tol_start > 0.0 ? tol_start : 1e-3), tol_prev;
    double x[2], F[2], Jm[2][2], xn[2], Fn[2];
    vb_shot sh;
    double lin = 1e-3; /* linear contraction per step: the Jacobian's relative error (finite differences) */
    double Fv[2];
    vb_shot v;
    int k, j, st, stalls = 0, refreshed = 0, have_full = 0, grew = 0;
    x[0] = log(eta0);
    x[1] = log(T0);
    out->err_base = 0.0;
    out->verified = 0;
    out->have_bulk_jac = 0;
    if (verify == 2 && jac && vb__finite(jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0]) &&
        jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0] != 0.0) {
        /* a start predicted along the solutions' tangent, with their Jacobian: likely within rtol already, so
           the verifying shot comes first, no cheap one before it; if it misses, its F starts Newton */
        st = vb__polish_verify(S, x, jac, prof, Fv, &v, out);
        if (st == VB_OK) return VB_OK;
        if (vb__out_of_work(S)) return VB_ERR_WORK_LIMIT;
        have_full = v.outcome == VB_SHOT_REACHED_TOP && vb__finite(Fv[0]) && vb__finite(Fv[1]);
        out->verified = 0;
    }
    if (have_full) {
        F[0] = Fv[0];
        F[1] = Fv[1];
        tol0 = vb__max(rtol, 1e-3);
    } else {
        st = vb__polish_start(S, eta0, T0, first, x, &tol0, F, &sh);
        if (st != VB_OK) return st;
        vb__polish_prev(&sh, out);
    }
    if (verify == 1 && tol0 > rtol && vb__maxabs2(F) <= VB__VERIFY_NOISE * tol0) {
        st = vb__polish_verify(S, x, jac, prof, Fv, &v, out);
        if (st == VB_OK) return VB_OK;
        if (vb__out_of_work(S)) return VB_ERR_WORK_LIMIT;
        have_full = v.outcome == VB_SHOT_REACHED_TOP && vb__finite(Fv[0]) && vb__finite(Fv[1]);
    }
    if (jac && vb__finite(jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0]) &&
        jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0] != 0.0) {
        memcpy(Jm, jac, sizeof Jm); /* a nearby solution's Jacobian: no finite differences needed */
        lin = 1e-2;                 /* off by about the change in the bed */
    } else if ((st = vb__polish_jacobian(S, x, F, &tol0, Jm, &sh, out->bulk_jac)) != VB_OK) {
        return st;
    } else {
        out->have_bulk_jac = 1;
    }
    tol_prev = tol0;
    if (have_full) { /* the verifying shot's residual: Newton starts from the full-tolerance F */
        F[0] = Fv[0];
        F[1] = Fv[1];
        tol_prev = rtol;
        vb__polish_prev(&v, out);
    }
    for (k = 0; k < 40; ++k) {
        double det = Jm[0][0] * Jm[1][1] - Jm[0][1] * Jm[1][0], dx[2], step, f = vb__maxabs2(F), tol;
        int tries;
        if (!(fabs(det) > 0.0) || !vb__finite(det)) return VB_ERR_NO_CONVERGENCE;
        dx[0] = (-F[0] * Jm[1][1] + F[1] * Jm[0][1]) / det;
        dx[1] = (-F[1] * Jm[0][0] + F[0] * Jm[1][0]) / det;
        step = vb__maxabs2(dx);
        if (step > 0.2) { dx[0] *= 0.2 / step; dx[1] *= 0.2 / step; } /* stay near the basin */
        tol = vb__polish_tol(f, lin, tol_prev, tol0, rtol);
        for (tries = 0;; ++tries) {
            xn[0] = x[0] + dx[0];
            xn[1] = x[1] + dx[1];
            st = vb__polish_eval(S, xn, tol, Fn, &sh, tol == rtol ? prof : NULL);
            if (st == VB_OK) break;
            if (tries >= (S->ph && S->ph->strict ? 1 : 6)) return st;
            dx[0] *= 0.5; /* collapsed or out of range: a shorter step */
            dx[1] *= 0.5;
        }
        out->iterations = k + 1;
        grew = vb__maxabs2(Fn) < f ? 0 : grew + 1;
        if (S->ph && S->ph->strict && grew >= 2) return VB_ERR_NO_CONVERGENCE; /* twice no progress: a poor start */
        if (tol == rtol && fabs(sh.J_end / sh.J0) <= rtol && fabs(Fn[1]) <= rtol) {
            double rem[2], last = vb__maxabs2(dx);
            rem[0] = (-Fn[0] * Jm[1][1] + Fn[1] * Jm[0][1]) / det;
            rem[1] = (-Fn[1] * Jm[0][0] + Fn[0] * Jm[1][0]) / det;
            out->fin = sh;
            out->root_scale = last > 0.0 ? vb__maxabs2(rem) / last : 0.0;
            memcpy(out->jac, Jm, sizeof Jm);
            return VB_OK;
        }
        /* stalled at full tolerance: two full-tolerance steps in a row that did not halve |F| (one alone is
           only slow progress, e.g. a poor Jacobian that Broyden is still correcting) */
        stalls = k > 3 && tol == rtol && tol_prev == rtol && vb__maxabs2(Fn) > 0.5 * f ? stalls + 1 : 0;
        if (stalls >= 2) {
            /* a Jacobian Broyden cannot mend (steps too small to see above the noise, as in a narrow band of
               T0*): once, fresh forward differences at the new point, short (1e-6) and at full tolerance */
            if (refreshed) return VB_ERR_NO_CONVERGENCE;
            refreshed = 1;
            for (j = 0; j < 2; ++j)
                if (vb__polish_column(S, xn, Fn, j, 1e-6, rtol, Jm, &sh) != VB_OK) return VB_ERR_NO_CONVERGENCE;
            stalls = 0;
        } else {
            vb__broyden(Jm, dx, F, Fn, vb__max(tol, tol_prev));
            if (out->have_bulk_jac) vb__broyden_bulk(out, dx, &sh, vb__max(tol, tol_prev));
            vb__polish_prev(&sh, out);
        }
        x[0] = xn[0]; x[1] = xn[1];
        F[0] = Fn[0]; F[1] = Fn[1];
        tol_prev = tol;
    }
    return VB_ERR_NO_CONVERGENCE;
}

/* Fill r from a converged final shot. */
static void vb__fill_result(const vb_model *m, const vb_shot *fin, vb_result *r)
{
    double M0 = fin->y_end[VB_M0];
    r->eta0 = fin->eta0;
    r->T0 = fin->T0;
    r->dT0 = fin->dT0;
    r->zm = fin->y_end[VB_M1] / M0;
    r->Tm = fin->y_end[VB_M2] / M0;
    r->N = 6.0 * m->p.R * m->p.R * M0;
    r->J0 = fin->J0;
    r->ie = fin->ie;
    /* relative to the base flux; the isothermal bed of e = e_w = 1 has J0 = 0, and then J_end itself */
    r->flux_residual = fin->J0 != 0.0 ? fin->J_end / fin->J0 : fin->J_end;
    r->number_residual = r->N / m->p.N - 1.0;
    r->n_rhs_last = fin->n_rhs;
    r->n_steps_last = fin->n_steps;
    r->has_zc = fin->has_zc;
    r->zc = fin->has_zc ? fin->zc : 0.0;
    r->eta_max = fin->eta_max;
    r->top_weight = fin->top_weight;
    r->z_tail = fin->open_tail ? fin->z_end : 0.0;
    r->lid_loss = fin->J0 != 0.0 ? fin->lid_loss / fin->J0 : 0.0;
}

/* A shot through z_top seen as the bottom of an open cell: the dilute tail above z_top added (vb__open_tail
   at the state there) to its moments, its loss to the flux that z_top must pass, its mass to N. */
typedef struct vb__open_view {
    double zm, Tm; /* with the tail */
    double F[2];   /* the open cell's residuals at this shot's (eta0, T0*) */
} vb__open_view;

static vb__open_view vb__open_view_of(const vb_model *m, const vb_shot *sh)
{
    vb__open_view v;
    vb__dilute_tail t = vb__open_tail(m, sh->z_end, sh->y_end, vb__tail_sigma(m, sh->y_end));
    double M0 = sh->y_end[VB_M0] + t.mass, J = sh->J_end - t.loss;
    v.zm = (sh->y_end[VB_M1] + t.mass * t.z_mean) / M0;
    v.Tm = (sh->y_end[VB_M2] + t.mass * t.T_mean) / M0;
    v.F[0] = J / (2.0 * sh->J0 - J);
    v.F[1] = log(6.0 * m->p.R * m->p.R * M0 / m->p.N);
    return v;
}

/* The change of z_m*, T_m* if a truncating top moved to infinity, to first order: the open cell's residuals
   at the truncated solution x (its tail's loss to feed, its mass to hold) give the Newton step dx to the
   open cell's solution, and zm(x + dx) = zm(x) + grad zm . dx with the tail included. The gradients come
   from two shots at x + h e_j (1e-6, h = 1e-3: good to ~1e-4). First order in the weight on the top
   (docs/model.md gives its accuracy against open-cell solves). 0 when the shots fail. */
static int vb__truncation(vb__solver *S, const vb_shot *fin, double *dzm, double *dTm)
{
    const vb_model *m = S->m;
    const double h = 1e-3;
    vb__open_view v = vb__open_view_of(m, fin), vs[2];
    double J[3][2], det, dx[2];
    int j, i;
    *dzm = *dTm = 0.0;
    for (j = 0; j < 2; ++j) {
        vb_shot sh;
        double eta0 = fin->eta0 * (j == 0 ? exp(h) : 1.0), T0 = fin->T0 * (j == 1 ? exp(h) : 1.0);
        if (vb__out_of_work(S) || !(eta0 < VB__ETA_COLLAPSE)) return 0;
        vb__solver_shot(S, vb__max(m->p.rtol, 1e-6), eta0, T0, &sh, NULL);
        if (sh.outcome != VB_SHOT_REACHED_TOP || sh.has_zc) return 0;
        vs[j] = vb__open_view_of(m, &sh);
        for (i = 0; i < 2; ++i) J[i][j] = (vs[j].F[i] - v.F[i]) / h;
    }
    det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(fabs(det) > 0.0) || !vb__finite(det)) return 0;
    dx[0] = (-v.F[0] * J[1][1] + v.F[1] * J[0][1]) / det;
    dx[1] = (-v.F[1] * J[0][0] + v.F[0] * J[1][0]) / det;
    *dzm = v.zm - fin->y_end[VB_M1] / fin->y_end[VB_M0] + ((vs[0].zm - v.zm) * dx[0] + (vs[1].zm - v.zm) * dx[1]) / h;
    *dTm = v.Tm - fin->y_end[VB_M2] / fin->y_end[VB_M0] + ((vs[0].Tm - v.Tm) * dx[0] + (vs[1].Tm - v.Tm) * dx[1]) / h;
    return vb__finite(*dzm) && vb__finite(*dTm);
}

/* e = e_w = 1: nothing dissipates inside the bed, so the flux is the same at every height, and the top
   condition makes it zero: the base must neither feed nor extract energy, I_e*(T0*) = 0, and the bed is an
   isothermal Carnahan-Starling (or ideal) atmosphere at that T0*. Only eta0 is left: Brent on N. */
typedef struct vb__iso_ctx {
    vb__solver *S;
    double T0;
    vb_shot shot;
} vb__iso_ctx;

static double vb__iso_residual(void *user, double x, int *fail)
{
    vb__iso_ctx *c = (vb__iso_ctx *)user;
    const vb_model *m = c->S->m;
    if (vb__out_of_work(c->S)) {
        *fail = VB_ERR_WORK_LIMIT;
        return 0.0;
    }
    vb__solver_shot(c->S, m->p.rtol, exp(x), c->T0, &c->shot, NULL);
    if (c->shot.outcome != VB_SHOT_REACHED_TOP) {
        *fail = VB_ERR_NO_CONVERGENCE;
        return 0.0;
    }
    return log(vb__shot_N(m, &c->shot) / m->p.N);
}

static int vb__solve_isothermal(vb__solver *S, vb_profile *prof, vb_shot *fin)
{
    const vb_model *m = S->m;
    vb__iso_ctx c;
    vb_root rt;
    int st;
    if (!vb__finite(S->T_crit)) return VB_ERR_NO_STEADY_STATE; /* the base only ever feeds: it heats forever */
    memset(&c, 0, sizeof c);
    c.S = S;
    c.T0 = S->T_crit;
    st = vb_brent(vb__iso_residual, &c, log(1e-12), log(VB__ETA_COLLAPSE), NULL, NULL, 1e-15,
                  1e-2 * m->p.rtol, 200, &rt);
    if (st == VB_ERR_NO_SIGN_CHANGE) return rt.fb < 0.0 ? VB_ERR_TOO_DENSE : VB_ERR_NO_CONVERGENCE;
    if (st != VB_OK) return st;
    vb__solver_shot(S, m->p.rtol, exp(rt.x), c.T0, fin, prof);
    return fin->outcome == VB_SHOT_REACHED_TOP ? VB_OK : VB_ERR_NO_CONVERGENCE;
}

/* What the top does to r (after its numerical errors are set). An open cell's tail adds the uncertainty of
   its slope (sigma at the hand-over against its dilute limit, in the moments and in the loss the flux must
   feed) and the measured w^2/2 of its truncation. A truncating top (z_top > 0, not a lid) adds its
   estimated change towards the open cell (vb__truncation), with a margin that grows with the share of the
   weight on the top (the estimate is first order in it). Warnings where these exceed the numerical error. */
static void vb__assess_top(vb__solver *S, const vb_shot *fin, int iso, vb_result *r)
{
    const vb_model *m = S->m;
    const double *y = fin->y_end;
    double M0 = fin->y_end[VB_M0], num_zm = r->err_zm, num_Tm = r->err_Tm;
    if (fin->open_tail) {
        vb__dilute_tail t = vb__open_tail(m, fin->z_end, y, vb__tail_sigma(m, y));
        vb__dilute_tail t8 = vb__open_tail(m, fin->z_end, y, vb__tail_slope_limit(m));
        double w = vb__tail_weight(m->p.rtol), dloss = fabs(t.loss - t8.loss) / vb__max(fabs(fin->J0), DBL_MIN);
        /* the slope's uncertainty, three times its first-order effect: Brey's tails near e = 0.7 (slope near
           1/2) converge so slowly that the first-order change falls short by up to 1.5 times (measured) */
        r->err_zm += 3.0 * (t.mass * fabs(t.z_mean - t8.z_mean) / M0 + dloss * fabs(r->zm)) + 0.5 * w * w * fabs(r->zm);
        r->err_Tm += 3.0 * (t.mass * fabs(t.T_mean - t8.T_mean) / M0 + dloss * fabs(r->Tm)) + 0.5 * w * w * fabs(r->Tm);
        if (!t.converged && !m->p.lid) { /* a lid closes the tail: it has a limit there */
            r->warnings |= VB_WARN_TOP_UNCONVERGED;
            r->err_zm += t.mass * fabs(t.z_mean - r->zm) / M0;
            r->err_Tm += t.mass * fabs(t.T_mean - r->Tm) / M0;
        }
    } else if (!m->p.lid && fin->top_weight > 0.0) {
        /* a truncating top, or an open cell whose shot ended at its range (VB__OPEN_ZMAX) before the tail */
        double margin = 1.1 + 10.0 * fin->top_weight;
        if (m->p.z_top == VB_ZTOP_OPEN) r->warnings |= VB_WARN_TOP_UNCONVERGED;
        if (iso && m->p.z_top != VB_ZTOP_OPEN) {
            /* an isothermal bed (e = e_w = 1) has no flux to linearize: its open cell is solved outright */
            vb_model mo = *m;
            vb__solver So = *S;
            vb_shot fo;
            mo.p.z_top = VB_ZTOP_OPEN;
            So.m = &mo;
            if (vb__solve_isothermal(&So, NULL, &fo) == VB_OK) {
                r->trunc_zm = fo.y_end[VB_M1] / fo.y_end[VB_M0] - r->zm;
                r->trunc_Tm = fo.y_end[VB_M2] / fo.y_end[VB_M0] - r->Tm;
                margin = 1.1;
            } else {
                vb__open_view v = vb__open_view_of(m, fin);
                r->trunc_zm = v.zm - r->zm;
                r->trunc_Tm = v.Tm - r->Tm;
                margin *= 3.0;
            }
            S->work = So.work;
        } else if (!vb__truncation(S, fin, &r->trunc_zm, &r->trunc_Tm)) {
            /* no gradients: the tail's own share, at least */
            vb__open_view v = vb__open_view_of(m, fin);
            r->trunc_zm = v.zm - r->zm;
            r->trunc_Tm = v.Tm - r->Tm;
            margin *= 3.0;
        }
        r->err_zm += margin * fabs(r->trunc_zm);
        r->err_Tm += margin * fabs(r->trunc_Tm);
        if (fabs(r->trunc_zm) > num_zm || fabs(r->trunc_Tm) > num_Tm) r->warnings |= VB_WARN_TOP_TRUNCATION;
    }
}


/* With a Knudsen top, N(eta0) is discontinuous where the Knudsen transition enters or leaves the bed. At
   the base: below the threshold the whole bed is an isothermal tail (z_c = 0), just above it a hot dilute
   layer can carry a dense one and z_c jumps to a finite height. At the top: while z_c < z_top the tail's
   mass eta_c T_c is added, and when z_c reaches z_top the hydrodynamic top takes over without it. Either
   way N jumps, and an outer root found at the jump is no root. 1 if the inner solutions just below and
   just above the jump (the outer root's final bracket, widened by 1e-6) are in different regimes (all tail /
   layer and tail / no transition) and N_target lies between their N, a relative margin inside. N(eta0) need
   not be monotone with a Knudsen top (it can also drop where z_c reaches z_top), so this classifies a
   failed solve; it is asked only after the full-tolerance search has failed, never to cut a search short. */
static int vb__knudsen_gap(vb__solver *S, double lo, double hi, double margin)
{
    const vb_model *m = S->m;
    double Nside[2];
    int regime[2];
    vb__phase retry = *S->ph; /* the search's phase, a failed warm inner solve retried cold */
    const vb__phase *prev;
    int side, k, found = 0;
    if (m->p.top == VB_TOP_HYDRO || !(lo > 0.0) || !(hi >= lo) || hi > 1.01 * lo) return 0; /* not a jump */
    /* first what the outer search itself saw at the bracket's ends (two inner branches can overlap in eta0,
       and a new inner solve there may pick either); then, failing that, fresh inner solves beside them */
    for (side = 0; side < 2; ++side)
        for (k = 0; k < 2; ++k)
            if (S->orec_eta[k] == (side == 0 ? lo : hi)) {
                Nside[side] = S->orec_N[k];
                regime[side] = S->orec_regime[k];
                found |= 1 << side;
            }
    if (found == 3 && regime[0] != regime[1])
        return vb__min(Nside[0], Nside[1]) * (1.0 + margin) < m->p.N &&
               m->p.N * (1.0 + margin) < vb__max(Nside[0], Nside[1]);
    retry.retry_cold = 1;
    retry.shots = 0;
    prev = S->ph;
    S->ph = &retry; /* (within the running phase: its shot allowance stands) */
    for (side = 0; side < 2; ++side) {
        S->eta0 = side == 0 ? lo * (1.0 - 1e-6) : hi * (1.0 + 1e-6);
        if (vb__solve_inner(S) != VB_OK) {
            S->ph = prev;
            return 0;
        }
        Nside[side] = vb__shot_N(m, &S->root_shot);
        regime[side] = vb__knudsen_regime(&S->root_shot);
    }
    S->ph = prev;
    if (regime[0] == regime[1]) return 0; /* a jump of another kind (a collapse) */
    return vb__min(Nside[0], Nside[1]) * (1.0 + margin) < m->p.N && m->p.N * (1.0 + margin) < vb__max(Nside[0], Nside[1]);
}

/* ------------------------------------------------------------------------------------------------
   Curve following. The inner roots form a curve F(x) = 0 in the plane x = (ln eta0, ln T0*) (F: the flux
   residual), which does not depend on N; g(x) = ln(N(x)/N_target) along it. From a dilute bed N rises along
   the curve to the cell's capacity N_max, where the curve folds; past the fold it comes back as a colder,
   denser branch whose inverted layer approaches eta = 1/4, where it ends. A target between that end and the
   capacity is met twice; above the capacity never. The denser branch lives in a band of T0* only 0.1-0.8 %
   wide between two collapse regions of the inner problem, invisible to a bracket search at fixed eta0, so it
   takes following the curve itself: pseudo-arclength continuation (Keller) with a parabolic predictor
   through the last three points and a secant corrector along the normal, towards larger N, to where g
   changes sign (a solution), N passes its maximum (the fold: the capacity), the curve ends, or the
   search's work cap. The sign of det d(F, g)/dx changes at every fold of N along the curve, so it tells a
   solution's branch locally: positive before the first fold (docs/model.md section 7).
   ------------------------------------------------------------------------------------------------ */
#define VB__CURVE_RTOL 1e-6        /* shots at a crossing (coarser ones let the corrector leave a narrow band) */
#define VB__CURVE_FTOL 2e-7        /* the crossing's |F| target: a 1e-6 shot's F is good to about 1e-7 */
#define VB__CURVE_PATH_RTOL 1e-5   /* shots on the way */
#define VB__CURVE_PATH_FTOL 1e-5   /* |F| on the way: ~4e-6 off the curve in ln T0*, inside every band seen */
#define VB__CURVE_MAX_SHOTS 400    /* one search's work cap (573 random dense beds: median 109, at most 209) */
#define VB__CURVE_HMIN 1e-4        /* a step this short failing near eta = 1/4: the curve ends */
#define VB__CURVE_TURN 0.6         /* the angle (radians) a step may turn the tangent by */
#define VB__CURVE_HMAX 0.02        /* the largest arclength step in (ln eta0, ln T0*) */

typedef struct vb__curve {
    vb__solver *S;
    long shots0; /* S->n_shots when the search began */
    vb_shot sh;  /* the last shot */
    double gn;   /* dF/ds along the normal: from the Jacobian, then the correctors' secants */
    double rtol; /* the shots' tolerance */
    int fine;    /* follow with finer shots and shorter steps (a retry where the path got stuck) */
    double hmax; /* > 0: the longest step (a zoom into a fold sharper than the path's steps), else the default */
} vb__curve;

/* F and g = ln(N/N_target) at x: VB_OK only for a shot that reached the top. */
static int vb__curve_eval(vb__curve *c, const double x[2], double *F, double *g)
{
    double Fg[2] = {0.0, 0.0};
    int st;
    if (c->S->work.n_shots - c->shots0 >= VB__CURVE_MAX_SHOTS) return VB_ERR_WORK_LIMIT;
    st = vb__polish_eval(c->S, x, c->rtol, Fg, &c->sh, NULL);
    *F = Fg[0];
    *g = Fg[1];
    return st;
}

/* d(F, g)/d(x) at x (where F, g are known) by one-sided differences of 1e-4, else the other side, else
   both a hundred times shorter: near its end the denser branch's band is narrower than 1e-4. */
static int vb__curve_jacobian(vb__curve *c, const double x[2], double F, double g, double J[2][2], double (*G)[2])
{
    /* G (if asked): the bulk numbers' differences from the same shots, c->sh being the shot at x */
    const double zm = c->sh.y_end[VB_M1] / c->sh.y_end[VB_M0], Tm = c->sh.y_end[VB_M2] / c->sh.y_end[VB_M0];
    int j, tries;
    for (j = 0; j < 2; ++j) {
        double xs[2], Fs = 0.0, gs = 0.0, h = 0.0;
        for (tries = 0; tries < 4; ++tries) {
            h = (tries & 1 ? -1e-4 : 1e-4) * (tries >= 2 ? 1e-2 : 1.0);
            xs[0] = x[0];
            xs[1] = x[1];
            xs[j] += h;
            if (vb__curve_eval(c, xs, &Fs, &gs) == VB_OK) break;
        }
        if (tries == 4) return 0;
        J[0][j] = (Fs - F) / h;
        J[1][j] = (gs - g) / h;
        if (G) {
            G[0][j] = (c->sh.y_end[VB_M1] / c->sh.y_end[VB_M0] - zm) / h;
            G[1][j] = (c->sh.y_end[VB_M2] / c->sh.y_end[VB_M0] - Tm) / h;
        }
    }
    return 1;
}

/* Corrector: move x along the unit normal n to F = 0: Newton with c->gn, then secants (which update c->gn),
   kept inside the bracket the points found so far make. A shot that collapses is too cold for the base
   flux, the side where F > 0 (vb__inner_residual): it brackets too, so a band narrower than a secant's
   overshoot is still entered. Not converged in 10 shots, or more than 0.05 off the predictor: off the curve
   (the step is retried shorter). */
static int vb__curve_correct(vb__curve *c, double x[2], const double n[2], double ftol, double *F, double *g)
{
    double s = 0.0, sp = 0.0, sn = 0.0, s_last = 0.0, F_last = 0.0, xs[2], Fs;
    int it, st, have_p = 0, have_n = 0, have_last = 0;
    for (it = 0; it < 10; ++it) {
        int collapsed;
        double s_next;
        xs[0] = x[0] + s * n[0];
        xs[1] = x[1] + s * n[1];
        st = vb__curve_eval(c, xs, &Fs, g);
        collapsed = st == VB_ERR_NO_CONVERGENCE &&
                    (c->sh.outcome == VB_SHOT_COLLAPSED_T || c->sh.outcome == VB_SHOT_COLLAPSED_ETA);
        if (st != VB_OK && !collapsed) return st;
        if (!collapsed && fabs(Fs) <= ftol) {
            x[0] = xs[0];
            x[1] = xs[1];
            *F = Fs;
            return VB_OK;
        }
        if (collapsed || Fs > 0.0) { sp = s; have_p = 1; } else { sn = s; have_n = 1; }
        if (collapsed) {
            /* towards decreasing F, half the way back to the last point that reached the top, or a first
               guess of 1e-4 */
            double back = have_last ? 0.5 * (s_last - s) : (c->gn > 0.0 ? -1e-4 : 1e-4);
            s_next = s + back;
        } else {
            if (have_last && Fs != F_last) c->gn = (Fs - F_last) / (s - s_last);
            s_next = s - Fs / c->gn;
            s_last = s;
            F_last = Fs;
            have_last = 1;
        }
        if (have_p && have_n) { /* inside the bracket, else its midpoint */
            double lo = vb__min(sp, sn), hi = vb__max(sp, sn);
            if (!(s_next > lo && s_next < hi)) s_next = 0.5 * (lo + hi);
        }
        if (!(fabs(s_next) <= 0.05) || s_next == s) return VB_ERR_NO_CONVERGENCE; /* not this curve */
        s = s_next;
    }
    return VB_ERR_NO_CONVERGENCE;
}

/* The point between curve points a and b (g of opposite signs) where g = 0: Illinois on the chord's
   parameter, each chord point corrected onto the curve at VB__CURVE_RTOL. Leaves c->sh at the best point
   found; 1 if |g| <= 1e-7. */
static int vb__curve_crossing(vb__curve *c, const double a[2], double ga, const double b[2], double gb)
{
    double d[2], n[2], len, la = 0.0, lb = 1.0, best = HUGE_VAL, sgn = ga > 0.0 ? 1.0 : -1.0;
    vb_shot keep;
    int k, side = 0;
    d[0] = b[0] - a[0];
    d[1] = b[1] - a[1];
    len = sqrt(d[0] * d[0] + d[1] * d[1]);
    n[0] = -d[1] / len;
    n[1] = d[0] / len;
    memset(&keep, 0, sizeof keep);
    c->rtol = VB__CURVE_RTOL;
    ga *= sgn; /* now ga > 0 >= gb */
    gb *= sgn;
    for (k = 0; k < 16; ++k) {
        double lam = (la * gb - lb * ga) / (gb - ga), x[2], F, g;
        if (!(lam > la && lam < lb)) lam = 0.5 * (la + lb);
        x[0] = a[0] + lam * d[0];
        x[1] = a[1] + lam * d[1];
        if (vb__curve_correct(c, x, n, VB__CURVE_FTOL, &F, &g) != VB_OK) break;
        if (fabs(g) < best) {
            best = fabs(g);
            keep = c->sh;
        }
        if (fabs(g) <= 1e-7) break;
        g *= sgn;
        if (g > 0.0) {
            la = lam;
            ga = g;
            if (side == 1) gb *= 0.5; /* Illinois: the same end twice running halves the other's weight */
            side = 1;
        } else {
            lb = lam;
            gb = g;
            if (side == -1) ga *= 0.5;
            side = -1;
        }
    }
    if (best == HUGE_VAL) return 0;
    c->sh = keep;
    return best <= 1e-7;
}

typedef struct vb__follow_out {
    int crossed;                 /* c->sh is a shot at a crossing of g = 0 */
    int folded;                  /* N passed a maximum along the way: */
    double fold_pts[3][2];       /* the three curve points around it (the middle one the highest) */
    double fold_g[3];
    double g_end;                /* g at the last point reached */
    double det0;                 /* det d(F, g)/dx at the start: > 0 on the looser branch */
    int ended;                   /* the curve ended: its densest layer at the collapse threshold near 1/4 */
    int crossing_failed;         /* the path passed g = 0 but the crossing could not be resolved there */
    int stuck;                   /* the steps fell to their floor (ended, or a turn too sharp to follow) */
    int started;                 /* the start was put on the curve (g_max, x_max hold a point; g_start its g) */
    double g_start;
    double g_max, x_max[2];      /* the highest point reached */
} vb__follow_out;

/* Follow the curve from x0 (a point on it: F ~ 0; jac: d(F, g)/dx there, or NULL) towards larger N, to the
   first crossing of g = 0 (not counting x0 itself when from_solution), or to the first fold when
   stop_at_fold. VB_OK when it stopped there; VB_ERR_NO_CONVERGENCE when the curve ended (its layer at
   eta = 1/4), the follower lost it, or (loose_start) x0 is past a fold; VB_ERR_WORK_LIMIT at the cap. */
static int vb__follow(vb__curve *c, const double x0[2], const double (*jac)[2], int from_solution, int stop_at_fold,
                      int loose_start, vb__follow_out *out)
{
    /* a fine retry: shots and |F| a hundred times tighter, steps a quarter as long */
    const double path_rtol = c->fine ? 1e-2 * VB__CURVE_PATH_RTOL : VB__CURVE_PATH_RTOL;
    const double path_ftol = c->fine ? 1e-2 * VB__CURVE_PATH_FTOL : VB__CURVE_PATH_FTOL;
    const double hmax = c->hmax > 0.0 ? c->hmax : c->fine ? 0.25 * VB__CURVE_HMAX : VB__CURVE_HMAX;
    const double hscale = hmax / VB__CURVE_HMAX; /* the step floors shrink with a zoom's steps */
    double z[2], t[2], n[2], J[2][2], F, g, gz, h = c->hmax > 0.0 ? 0.5 * hmax : c->fine ? 1e-3 : 5e-3, len, hist[2][2], lh[2], ghist[2];
    double zeta_max, zn_eta_max, h_first = h, z_other[2] = {0.0, 0.0}, g_other = 0.0;
    double peak_pts[3][2], peak_g[3], fold_drop = 2.0 * path_rtol; /* a fold: N falls this far past its top */
    int k, st, rejected = 0, nhist = 0, armed, first = 1, flipped = 0, peak = 0;
    memset(out, 0, sizeof *out);
    c->shots0 = c->S->work.n_shots;
    c->rtol = path_rtol;
    z[0] = x0[0];
    z[1] = x0[1];
    if (vb__curve_eval(c, z, &F, &gz) != VB_OK) {
        /* a start from a coarser search that collapses at this tolerance: too cold by a little (a narrow
           band); onto the curve along ln T0* first (F falls as T0* rises) */
        double nT[2] = {0.0, 1.0};
        c->gn = -1.0;
        if (vb__curve_correct(c, z, nT, path_ftol, &F, &gz) != VB_OK) return VB_ERR_NO_CONVERGENCE;
    }
    zeta_max = c->sh.eta_max;
    armed = !from_solution; /* from a solution, the first step leaves it: no crossing there */
    if (jac && jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0] != 0.0) memcpy(J, jac, sizeof J);
    else if (!vb__curve_jacobian(c, z, F, gz, J, NULL)) return VB_ERR_NO_CONVERGENCE;
    out->det0 = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (loose_start && !(out->det0 > 0.0)) return VB_ERR_NO_CONVERGENCE;
    c->gn = sqrt(J[0][0] * J[0][0] + J[0][1] * J[0][1]);
    if (!(c->gn > 0.0) || !vb__finite(c->gn)) return VB_ERR_NO_CONVERGENCE;
    if (!(fabs(F) <= path_ftol)) { /* a point from a coarser search: onto the curve first */
        double nn[2];
        nn[0] = J[0][0] / c->gn;
        nn[1] = J[0][1] / c->gn;
        st = vb__curve_correct(c, z, nn, path_ftol, &F, &gz);
        if (st != VB_OK) return st;
        zeta_max = c->sh.eta_max;
    }
    out->started = 1; /* on the curve, to the path's tolerance */
    out->g_start = gz;
    out->g_max = gz;
    memcpy(out->x_max, z, sizeof z);
    n[0] = J[0][0] / c->gn;
    n[1] = J[0][1] / c->gn;
    t[0] = -n[1]; /* the tangent: orthogonal to grad F, oriented so that N grows */
    t[1] = n[0];
    if (J[1][0] * t[0] + J[1][1] * t[1] < 0.0) {
        t[0] = -t[0];
        t[1] = -t[1];
    }
    for (k = 0; k < VB__CURVE_MAX_SHOTS; ++k) {
        double zn[2], tn0 = 0.0, tn1 = 0.0, turn = 0.0;
        if (nhist == 2) {
            /* the parabola through the last three points (chord-length parameter s, z at s = 0) at s = h:
               it follows a fold's curvature, where the tangent alone steps off the band */
            double s0 = -(lh[0] + lh[1]), s1 = -lh[1];
            double L0 = (h - s1) * h / ((s0 - s1) * s0), L1 = (h - s0) * h / ((s1 - s0) * s1);
            double L2 = (h - s0) * (h - s1) / (s0 * s1), d0, d1, dl;
            zn[0] = L0 * hist[0][0] + L1 * hist[1][0] + L2 * z[0];
            zn[1] = L0 * hist[0][1] + L1 * hist[1][1] + L2 * z[1];
            d0 = zn[0] - z[0];
            d1 = zn[1] - z[1];
            dl = sqrt(d0 * d0 + d1 * d1);
            if (dl > 0.0) { /* correct across the predicted direction */
                n[0] = -d1 / dl;
                n[1] = d0 / dl;
            }
        } else {
            zn[0] = z[0] + h * t[0];
            zn[1] = z[1] + h * t[1];
        }
        st = vb__curve_correct(c, zn, n, path_ftol, &F, &g);
        if (st == VB_ERR_WORK_LIMIT) return st;
        if (st == VB_OK) {
            zn_eta_max = c->sh.eta_max; /* the corrector's last shot is the accepted point */
            tn0 = zn[0] - z[0];
            tn1 = zn[1] - z[1];
            len = sqrt(tn0 * tn0 + tn1 * tn1);
            if (!(len > 0.0)) return VB_ERR_NO_CONVERGENCE;
            tn0 /= len;
            tn1 /= len;
            turn = acos(vb__max(-1.0, vb__min(1.0, tn0 * t[0] + tn1 * t[1]))); /* the angle turned over this step */
            /* more than a right angle in one step: either a fold taken too fast, or, where the curve ends,
               the corrector falling back onto the path already followed: a failed step */
            if (k > 0 && turn > 0.5 * VB__PI) st = VB_ERR_NO_CONVERGENCE;
        }
        if (st != VB_OK) {
            h *= 0.5; /* a step off the band (or round a tight fold): shorter */
            /* the curve ends where its layer reaches eta = 1/4; elsewhere a fold can be tighter still */
            if (h < hscale * (zeta_max > 0.996 * VB__ETA_MAX ? VB__CURVE_HMIN : 1e-2 * VB__CURVE_HMIN)) {
                out->g_end = gz;
                out->ended = zeta_max > 0.996 * VB__ETA_MAX;
                out->stuck = 1;
                return VB_ERR_NO_CONVERGENCE;
            }
            rejected = 1;
            continue;
        }
        if (first && g < gz) {
            /* N fell on the very first step: the tangent's orientation, from a Jacobian that near a fold hardly
               tells, is wrong, or a fold lies closer than the step. A shorter step first, then the other way;
               a start from which N falls both ways is the top of the fold itself. */
            if (h > 0.05 * h_first) {
                h *= 0.25;
                continue;
            }
            if (!flipped) {
                flipped = 1;
                memcpy(z_other, zn, sizeof zn);
                g_other = g;
                t[0] = -t[0];
                t[1] = -t[1];
                h = h_first;
                continue;
            }
            out->folded = 1;
            memcpy(out->fold_pts[0], z_other, sizeof z_other);
            memcpy(out->fold_pts[1], z, sizeof z);
            memcpy(out->fold_pts[2], zn, sizeof zn);
            out->fold_g[0] = g_other;
            out->fold_g[1] = gz;
            out->fold_g[2] = g;
            if (stop_at_fold) {
                out->g_end = g;
                return VB_OK;
            }
        }
        first = 0;
        /* steps that keep the turn near VB__CURVE_TURN follow a tight fold without leaving the band */
        if (k > 0 && turn > 0.0) h = vb__min(h, len * VB__CURVE_TURN / turn / 1.5);
        t[0] = tn0;
        t[1] = tn1;
        n[0] = -t[1];
        n[1] = t[0];
        if (g > out->g_max) {
            out->g_max = g;
            memcpy(out->x_max, zn, sizeof zn);
        }
        if (armed && (gz > 0.0) != (g > 0.0) && !out->crossing_failed) {
            out->crossed = vb__curve_crossing(c, z, gz, zn, g);
            if (out->crossed) return VB_OK;
            /* the path passed the target where the correctors cannot pin it down (next to a fold whose band
               is narrower than the path's tolerance resolves): on to the fold, whose refinement tells */
            if (!stop_at_fold) return VB_ERR_NO_CONVERGENCE;
            out->crossing_failed = 1;
        }
        armed = 1;
        if (nhist >= 1 && !out->folded && ghist[nhist - 1] <= gz && g < gz && (!peak || gz > peak_g[1])) {
            /* N has passed a maximum, at z or between its neighbours (a fold one step after the start too):
               a candidate, the highest one so far (a ripple before it does not hide it) */
            peak = 1;
            memcpy(peak_pts[0], hist[nhist - 1], sizeof hist[0]);
            memcpy(peak_pts[1], z, sizeof z);
            memcpy(peak_pts[2], zn, sizeof zn);
            peak_g[0] = ghist[nhist - 1];
            peak_g[1] = gz;
            peak_g[2] = g;
        }
        if (peak && g > peak_g[1]) peak = 0; /* N rose past it: the path's noise, not a fold */
        if (peak && !out->folded && peak_g[1] - g >= fold_drop) {
            /* N has fallen below the candidate by more than the path's noise (short steps round a flat top
               see ripples of a few 1e-6 in N that are no fold) */
            out->folded = 1;
            memcpy(out->fold_pts, peak_pts, sizeof peak_pts);
            memcpy(out->fold_g, peak_g, sizeof peak_g);
            if (stop_at_fold) {
                out->g_end = g;
                return VB_OK;
            }
        }
        if (nhist == 2) { /* keep the last two points before z, and the chords between them */
            memcpy(hist[0], hist[1], sizeof hist[1]);
            lh[0] = lh[1];
            ghist[0] = ghist[1];
        } else {
            ++nhist;
        }
        memcpy(hist[nhist - 1], z, sizeof z);
        lh[nhist - 1] = len;
        ghist[nhist - 1] = gz;
        memcpy(z, zn, sizeof z);
        gz = g;
        zeta_max = zn_eta_max;
        if (!rejected) h = vb__min(1.5 * h, hmax); /* no growth right after a failed step */
        rejected = 0;
    }
    return VB_ERR_WORK_LIMIT;
}

/* The fold from the follower's three points around it: the parabola in the chord coordinate through them
   (points at the path's tolerance, ~1e-6 in g; spacing <= VB__CURVE_HMAX), its vertex's N and the
   middle point's (eta0, T0*); *err the vertex's rise over the highest point, an upper bound of its error. */
static void vb__fold_estimate(const vb__curve *c, const vb__follow_out *fo, double *N_max, double *err, double *eta0,
                              double *T0)
{
    double d[2], len, s1, g0 = fo->fold_g[0], g1 = fo->fold_g[1], g2 = fo->fold_g[2], a, b, smax, gmax;
    d[0] = fo->fold_pts[2][0] - fo->fold_pts[0][0];
    d[1] = fo->fold_pts[2][1] - fo->fold_pts[0][1];
    len = sqrt(d[0] * d[0] + d[1] * d[1]);
    s1 = len > 0.0 ? ((fo->fold_pts[1][0] - fo->fold_pts[0][0]) * d[0] + (fo->fold_pts[1][1] - fo->fold_pts[0][1]) * d[1]) / len : 0.0;
    gmax = g1;
    if (len > 0.0 && s1 > 0.0 && s1 < len) { /* g = g0 + a s + b s (s - s1) through (0, g0), (s1, g1), (len, g2) */
        a = (g1 - g0) / s1;
        b = ((g2 - g0) / len - a) / (len - s1);
        if (b < 0.0) {
            smax = 0.5 * (s1 - a / b);
            if (smax > 0.0 && smax < len) gmax = vb__max(g1, g0 + a * smax + b * smax * (smax - s1));
        }
    }
    *N_max = c->S->m->p.N * exp(gmax);
    /* a fold sharper than the points' spacing hides its top between them: as much as the middle point
       rises over the lower of its neighbours, the shots' own error, and (a fold that finer paths could not
       resolve, next to eta = 1/4) what an unrefined top was measured to hide: 3e-4 of it, as for a curve that
       ends (on random dense beds a solution was found 1.5e-5 of N above such an estimate) */
    *err = c->S->m->p.N * (exp(gmax) - exp(vb__min(g0, g2))) + 1e-5 * *N_max + 3e-4 * *N_max;
    *eta0 = exp(fo->fold_pts[1][0]);
    *T0 = exp(fo->fold_pts[1][1]);
}

/* The fold's maximum of g along the curve, to the shots' tolerance tol: a parabolic and golden-section
   search over sigma on the chord through the outer fold points, each point corrected onto the curve along
   the chord's normal. Fills N_max, its error and the fold's (eta0, T0*); 1 on success. The error: a point
   corrected to |F| <= tol lies off the curve by up to tol / |dF/dn|, and at a fold g changes across the curve
   (grad g is parallel to grad F there), by |dg/dn| / |dF/dn| times that; one shot along the normal measures
   the ratio. Plus the shots' own error in g, and the spread of tight folds next to the top. */
#define VB__FOLD_PASSES 5 /* the chord searched, then beyond an end where the top lies: 1, 2, 4, 8 chords more */
static int vb__fold_refine(vb__curve *c, const vb__follow_out *fo, double tol, double *N_max, double *err,
                           double *eta0, double *T0)
{
    const double gr = 0.3819660112501051;
    double d[2], n[2], len, a, b, xv, wv, vv, fx, fw, fv, e = 0.0, step = 0.0, xbest[2], gbest, lo, hi, slo, shi;
    int it, pass = 0;
    d[0] = fo->fold_pts[2][0] - fo->fold_pts[0][0];
    d[1] = fo->fold_pts[2][1] - fo->fold_pts[0][1];
    len = sqrt(d[0] * d[0] + d[1] * d[1]);
    if (!(len > 0.0)) return 0;
    d[0] /= len;
    d[1] /= len;
    n[0] = -d[1];
    n[1] = d[0];
    c->rtol = 0.1 * tol; /* shots ten times finer than |F| must be: their own noise stays below it */
    c->shots0 = c->S->work.n_shots;
    /* -g on [0, len] (Brent's minimizer in his own words: parabolic steps where they behave, golden ones
       where they do not), starting from the middle point's projection */
#define VB__FOLD_AT(sig, out_g, out_x)                                                                   \
    do {                                                                                                  \
        double F_, xq_[2];                                                                                \
        xq_[0] = fo->fold_pts[0][0] + (sig)*d[0];                                                          \
        xq_[1] = fo->fold_pts[0][1] + (sig)*d[1];                                                          \
        if (vb__curve_correct(c, xq_, n, tol, &F_, &(out_g)) != VB_OK) goto failed;                     \
        (out_g) = -(out_g);                                                                               \
        (out_x)[0] = xq_[0];                                                                              \
        (out_x)[1] = xq_[1];                                                                              \
    } while (0)
    a = lo = slo = 0.0; /* [lo, hi] this pass's interval, [slo, shi] all that the passes searched */
    b = hi = shi = len;
    xv = wv = vv = (fo->fold_pts[1][0] - fo->fold_pts[0][0]) * d[0] + (fo->fold_pts[1][1] - fo->fold_pts[0][1]) * d[1];
    VB__FOLD_AT(xv, fx, xbest);
    gbest = fx;
    fw = fv = fx;
    for (it = 0; it < 30 * VB__FOLD_PASSES; ++it) {
        double m = 0.5 * (a + b), tl = 1e-6 * len + 1e-9, u, fu, xu[2];
        if (fabs(xv - m) <= 2.0 * tl - 0.5 * (b - a)) {
            /* the top at an end of the chord: the fold lies beyond the three points that bracketed it (a
               sharp turn, next to eta = 1/4); the search goes on over the next chord's length that way */
            if (xv - slo > 1e-3 * len && shi - xv > 1e-3 * len) break; /* inside all searched: bracketed */
            /* still at an end after the last pass: not bracketed, a lower bound only (the top lies further
               on; seen on a Fourier bed at 2.5 chords: 1.6e-5 of N below the fold other N found) */
            if (++pass >= VB__FOLD_PASSES) return 0;
            if (xv - slo <= 1e-3 * len) slo -= len * (double)(1 << (pass - 1)), lo = slo, hi = xv + tl;
            else shi += len * (double)(1 << (pass - 1)), hi = shi, lo = xv - tl;
            a = lo;
            b = hi;
            wv = vv = xv;
            fw = fv = fx;
            e = step = 0.0;
            continue;
        }
        if (fabs(e) > tl) {
            double r = (xv - wv) * (fx - fv), q = (xv - vv) * (fx - fw), p = (xv - vv) * q - (xv - wv) * r;
            q = 2.0 * (q - r);
            if (q > 0.0) p = -p; else q = -q;
            if (fabs(p) < fabs(0.5 * q * e) && p > q * (a - xv) && p < q * (b - xv)) {
                e = step;
                step = p / q;
            } else {
                e = (xv < m ? b : a) - xv;
                step = gr * e;
            }
        } else {
            e = (xv < m ? b : a) - xv;
            step = gr * e;
        }
        u = xv + (fabs(step) >= tl ? step : (step > 0.0 ? tl : -tl));
        VB__FOLD_AT(u, fu, xu);
        if (fu <= fx) {
            if (u < xv) b = xv; else a = xv;
            vv = wv; fv = fw; wv = xv; fw = fx; xv = u; fx = fu;
            xbest[0] = xu[0];
            xbest[1] = xu[1];
            gbest = fu;
        } else {
            if (u < xv) a = u; else b = u;
            if (fu <= fw || wv == xv) { vv = wv; fv = fw; wv = u; fw = fu; }
            else if (fu <= fv || vv == xv || vv == wv) { vv = u; fv = fu; }
        }
    }
    if (0) {
    failed: /* a correction off the curve: on the chord itself the refinement fails; beyond its end (a pass
               past the three points) the top found so far stands if it lies inside what was searched, not
               at the end being extended (there the top may lie further on) */
        if (pass == 0 || xv - slo <= 1e-3 * len || shi - xv <= 1e-3 * len) return 0;
    }
#undef VB__FOLD_AT
    *N_max = c->S->m->p.N * exp(-gbest);
    *eta0 = exp(xbest[0]);
    *T0 = exp(xbest[1]);
    {
        const double h = 1e-5;
        double xq[2], F0, g0, F1, g1, ratio = 1e3; /* a normal shot that fails: a generous ratio */
        xq[0] = xbest[0];
        xq[1] = xbest[1];
        if (vb__curve_eval(c, xq, &F0, &g0) == VB_OK) {
            xq[0] += h * n[0];
            xq[1] += h * n[1];
            if (vb__curve_eval(c, xq, &F1, &g1) == VB_OK && F1 != F0) ratio = fabs((g1 - g0) / (F1 - F0));
        }
        /* 4: the corrector's |F| and the shots' noise, both sides; 1e-6: the tight folds a curve can make
           within that of its top, of which the path meets the first (on random dense beds two refusals of one
           bed named folds up to 1.2e-6 apart; docs/robustness.md) */
        *err = *N_max * (4.0 * ratio * tol + 10.0 * tol + 1e-6);
    }
    return vb__finite(*N_max) && vb__finite(*err);
}

/* ------------------------------------------------------------------------------------------------
   Solver strategies. vb_solve tries them in order (warm, coarse + polish, the branch, curve following,
   the full nested search); each fills the drive's solution or says why not; vb__finish validates and
   writes the result.
   ------------------------------------------------------------------------------------------------ */
typedef struct vb__drive {
    vb_model m;
    vb__solver S;
    vb_profile *prof;
    vb__polish_out sol;   /* the solution: its final shot, the previous iterate's bulk numbers, its Jacobian */
    int polished;         /* sol.jac is the solution's Jacobian */
    int branch_settled;   /* branch was read off sol (vb__settle_branch): not again */
    int iso;              /* e = e_w = 1: nothing dissipates inside the bed */
    int have_second, searched_other;
    vb_shot second;       /* the other solution's shot */
    int have_fold;
    double N_max, err_N_max, fold_eta0, fold_T0;
    int N_max_kind;       /* vb_capacity_kind of N_max (set with have_fold) */
    int target_passed;    /* curve following reached N on the looser branch but could not resolve it there */
    int elid_follows_ew;  /* the caller left e_lid at 0: the lid is of the side wall's material, and moves with e_w
                             (the sensitivity to e_w varies both) */
    int probe_folds;      /* a refusal next to a dense fold probes the roots beside it (vb__fold_probe): vb_solve's
                             own refusals; a target search's solves, which only steer V*, do without */
    int branch;           /* vb_branch of sol */
} vb__drive;

/* 1 if a final shot reached the top and holds N to the tolerance. */
static int vb__holds_N(const vb_model *m, const vb_shot *fin)
{
    return fin->outcome == VB_SHOT_REACHED_TOP &&
           fabs(vb__shot_N(m, fin) / m->p.N - 1.0) <= vb__max(m->p.rtol, 1e-10);
}

/* The branch of a solution from its Jacobian: det > 0 before the first fold (the looser branch). */
static int vb__branch_of(const double (*J)[2])
{
    return J[0][0] * J[1][1] - J[0][1] * J[1][0] < 0.0 ? VB_BRANCH_DENSE : VB_BRANCH_LOOSE;
}

#define VB__BRANCH_CHECK_ETA 0.15 /* a layer this dense: the branch is checked with a fresh Jacobian */

/* The polish's own Jacobian settles the branch when its determinant is far from zero against its terms:
   at a fold det J -> 0 (docs/model.md section 7), and the Jacobian's relative error (about 1e-2 after
   Broyden's updates) can flip its sign only within a few per cent of that. */
static int vb__clear_branch(const vb__drive *D)
{
    const double (*J)[2] = (const double(*)[2])D->sol.jac;
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0], scale = fabs(J[0][0] * J[1][1]) + fabs(J[0][1] * J[1][0]);
    return D->polished && vb__finite(det) && fabs(det) >= 0.25 * scale;
}

/* The solution's Jacobian by central differences (h = 1e-5 in ln eta0 and ln T0*, shots at 1e-8 or finer):
   near a fold the curve also turns back in eta0, F changes fast with T0* across a narrow band, and the
   polish's Broyden-updated Jacobian can have the wrong sign of det there (seen: -21 against +4 to -23 from
   one-sided differences of 1e-3 to 1e-5). 1 on success, with J. */
static int vb__central_jacobian(vb__drive *D, double J[2][2])
{
    const double h = 1e-5;
    double x[2], xs[2], Fp[2], Fm[2];
    vb_shot sh;
    int j, i;
    x[0] = log(D->sol.fin.eta0);
    x[1] = log(D->sol.fin.T0);
    for (j = 0; j < 2; ++j) {
        memcpy(xs, x, sizeof xs);
        xs[j] = x[j] + h;
        if (vb__polish_eval(&D->S, xs, vb__min(D->m.p.rtol, 1e-8), Fp, &sh, NULL) != VB_OK) return 0;
        xs[j] = x[j] - h;
        if (vb__polish_eval(&D->S, xs, vb__min(D->m.p.rtol, 1e-8), Fm, &sh, NULL) != VB_OK) return 0;
        for (i = 0; i < 2; ++i) J[i][j] = (Fp[i] - Fm[i]) / (2.0 * h);
    }
    return 1;
}

/* The branch of the polished solution into D->branch: from the polish's Jacobian where its determinant settles
   it, else from a central one (kept as the solution's, with D->polished), as a layer of VB__BRANCH_CHECK_ETA or
   an unpolished solution asks; read once per solution (D->branch_settled). */
static void vb__settle_branch(vb__drive *D)
{
    D->branch = D->polished ? vb__branch_of((const double(*)[2])D->sol.jac) : VB_BRANCH_LOOSE;
    if ((D->sol.fin.eta_max >= VB__BRANCH_CHECK_ETA && !vb__clear_branch(D)) || (!D->polished && !D->sol.verified)) {
        double J[2][2];
        if (vb__central_jacobian(D, J)) {
            memcpy(D->sol.jac, J, sizeof J);
            D->polished = 1;
            D->branch = vb__branch_of((const double(*)[2])J);
        }
    }
    D->branch_settled = 1;
}

/* Polish a crossing shot (c->sh, at VB__CURVE_RTOL) at full tolerance, with its own Jacobian (the usual
   1e-3 differences would leave a narrow band): into *out; VB_OK when it holds N. A solve at a tolerance
   no finer than the crossing's keeps the crossing itself. */
static int vb__polish_crossing(vb__drive *D, vb__curve *c, vb_profile *prof, vb__polish_out *out)
{
    vb__solver *S = &D->S;
    vb_shot at = c->sh;
    double x[2], J[2][2], F0[2], G[2][2];
    memset(out, 0, sizeof *out);
    x[0] = log(at.eta0);
    x[1] = log(at.T0);
    c->rtol = VB__CURVE_RTOL;
    if (vb__polish_F(&D->m, &at, F0) != VB_OK || !vb__curve_jacobian(c, x, F0[0], F0[1], J, G))
        return VB_ERR_NO_CONVERGENCE;
    if (D->m.p.rtol < VB__CURVE_RTOL) {
        int st = vb__polish(S, at.eta0, at.T0, (const double(*)[2])J, &at, VB__CURVE_RTOL, 0, prof, out);
        if (st != VB_OK) return st;
        memcpy(out->bulk_jac, G, sizeof G); /* the crossing's: next to the solution, whose root error it measures */
        out->have_bulk_jac = 1;
        return vb__holds_N(&D->m, &out->fin) ? VB_OK : VB_ERR_NO_CONVERGENCE;
    }
    /* the crossing is the answer: shot again with the profile when one is wanted, at the crossing's own
       tolerance (a shot at a looser rtol would not be the shot that met the residuals) */
    if (prof) vb__solver_shot(S, VB__CURVE_RTOL, at.eta0, at.T0, &at, prof);
    out->fin = at;
    out->prev_zm = at.y_end[VB_M1] / at.y_end[VB_M0];
    out->prev_Tm = at.y_end[VB_M2] / at.y_end[VB_M0];
    memcpy(out->jac, J, sizeof J);
    out->root_scale = 0.0;
    memcpy(out->bulk_jac, G, sizeof G); /* the crossing's residual is its root error: vb__error_estimate */
    out->have_bulk_jac = 1;
    return vb__holds_N(&D->m, &at) ? VB_OK : VB_ERR_NO_CONVERGENCE;
}

/* Warm start: Newton from the caller's guess (with its Jacobian if given). */
#define VB__TANGENT_SPAN 0.2 /* in ln V*: the tangent is followed this far at most (beyond, the guess alone) */
#define VB__TANGENT_MAX 20.0 /* |d ln x / d ln V*| above this is no tangent (seen: -1.3 to 1.8 on ordinary beds) */
#define VB__SECANT_MIN 1e-7  /* in ln V*: a warm start's change below this gives no secant (the shots' noise) */

/* a pair of slopes (or curvatures) that can be followed: finite, not both 0, none steeper than
   VB__TANGENT_MAX (beyond it a change is a jump to another solution, not a slope) */
static int vb__slope_pair(const double v[2])
{
    return vb__finite(v[0]) && vb__finite(v[1]) && fabs(v[0]) <= VB__TANGENT_MAX && fabs(v[1]) <= VB__TANGENT_MAX &&
           (v[0] != 0.0 || v[1] != 0.0);
}

/* ln of a path node's V*, or 0 when it is unknown */
static int vb__path_node(double V, double *l)
{
    *l = V > 0.0 && vb__finite(V) ? log(V) : 0.0;
    return V > 0.0 && vb__finite(V);
}

/* The path polynomial's terms beyond the tangent at a step h in ln V* from its first node l (Newton's form on
   the nodes l, l1, l2: c2 h^2 + c3 h^2 (h + (l - l1) + (l - l2))), where they may be used: known, and h
   within three times the nodes' spread (beyond, a polynomial extrapolates too far to be trusted). */
static void vb__path_terms(const double c2[2], const double c3[2], const double Vb[2], double l, double h, double out[2])
{
    double l1, l2, spread = 0.0;
    int have1 = vb__path_node(Vb[0], &l1), have2 = vb__path_node(Vb[1], &l2), k;
    out[0] = out[1] = 0.0;
    if (!have1 || !vb__slope_pair(c2)) return;
    spread = fabs(l - l1);
    if (have2) spread = vb__max(spread, fabs(l - l2));
    if (!(fabs(h) <= 3.0 * spread)) return;
    for (k = 0; k < 2; ++k) {
        out[k] = c2[k] * h * h;
        if (have2 && vb__slope_pair(c3)) out[k] += c3[k] * h * h * (h + (l - l1) + (l - l2));
    }
}

/* The warm start's base state: the guess, moved to this V* along the polynomial in ln V* through the last
   solutions of the path (ln x + t h and its terms beyond). First order misses by the curvature times the
   change squared (1e-8 for a change of 1e-4 on the paper's beds), the cubic by the fourth derivative times
   the fourth power (1e-8 at 1 %). */
static int vb__warm_predict(const vb_params *p, double *eta0, double *T0)
{
    double dl = p->guess_V > 0.0 && vb__finite(p->guess_V) ? log(p->V / p->guess_V) : 0.0;
    *eta0 = p->guess_eta0;
    *T0 = p->guess_T0;
    if (dl != 0.0 && fabs(dl) <= VB__TANGENT_SPAN && vb__slope_pair(p->guess_tangent)) {
        double more[2], e;
        vb__path_terms(p->guess_curvature, p->guess_cubic, p->guess_V_before, log(p->guess_V), dl, more);
        e = *eta0 * exp(p->guess_tangent[0] * dl + more[0]);
        if (!(e < VB__ETA_MAX)) return 0;
        *eta0 = e;
        *T0 *= exp(p->guess_tangent[1] * dl + more[1]);
        return 1;
    }
    return 0;
}

static int vb__strategy_warm(vb__drive *D)
{
    const vb_params *p = &D->m.p;
    double eta0, T0;
    int st;
    if (!(p->guess_eta0 > 0.0 && p->guess_T0 > 0.0 && vb__finite(p->guess_eta0) && vb__finite(p->guess_T0)))
        return VB_ERR_NO_CONVERGENCE;
    {
        const double(*jac)[2] = (const double(*)[2])p->guess_jac;
        int have_jac = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0] != 0.0 && vb__finite(jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0]);
        int predicted = vb__warm_predict(p, &eta0, &T0);
        st = vb__polish(&D->S, eta0, T0, have_jac ? jac : NULL, NULL, 0.0, predicted && have_jac ? 2 : 1, D->prof, &D->sol);
        /* a verified guess has the Jacobian given with it, if any */
        D->polished = st == VB_OK && (!D->sol.verified || have_jac);
        if (st == VB_OK && D->polished && D->sol.fin.eta_max >= VB__BRANCH_CHECK_ETA && p->top == VB_TOP_HYDRO) {
            /* next to a fold a warm start can cross to the other branch than asked (the paper's bed from V* 0.25
               to 0.2625 under a lid: the dense one, then 370 shots of curve following back): the cold start
               finds the branch asked for directly */
            vb__settle_branch(D);
            if (D->branch != (int)p->branch) {
                D->polished = D->branch_settled = 0;
                st = VB_ERR_NO_CONVERGENCE;
            }
        }
    }
    return st;
}

/* A cold start from an isothermal atmosphere. At temperature T an isothermal bed obeys d(eta Z T)/dz = -eta,
   so dz = -T d(eta Z)/eta and its dissipation (2.25) per unit area is
       D = (3/pi^(3/2)) T^(5/2) I(eta0),   I(eta0) = integral_0^eta0 bracket(eta) d(eta Z)/d eta  d eta,
   with bracket the loss bracket of (2.25) (vb__loss_bracket; d(eta Z)/d eta = 1/psi). The base must feed
   it: J0*(eta0, T) = D gives I_e*(T)/T^3 = 2 sqrt(2) I(eta0)/(eta0 chi(eta0)), one root in T. The mass above
   the base is p*(0) = eta0 T Z(eta0) exactly (any profile, open cell), so N = 6 R*^2 eta0 T Z(eta0) fixes
   eta0. On the Table 1 beds this lands 5-7 % denser and 8 % colder than the solution (docs/solving.md). */
static double vb__atmosphere_integral(const vb_model *m, double eta0)
{
    /* Simpson on 16 panels: the guess needs a few per cent */
    double h = eta0 / 16.0, s = 0.0;
    int i;
    for (i = 0; i <= 16; ++i) {
        double eta = i * h, w = (i == 0 || i == 16) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        s += w * vb__loss_bracket(m, eta) / vb__eos_terms(m->p.eos, eta).psi;
    }
    return s * h / 3.0;
}

typedef struct vb__atmosphere {
    const vb_model *m;
    double mass; /* N/(6 R*^2): the grains per unit area, = eta0 T Z(eta0) */
} vb__atmosphere;

/* At eta0 the mass fixes T = mass/(eta0 Z(eta0)); the residual of the energy balance there, in logs:
   ln I_e*(T) - 3 ln T - ln(2 sqrt(2) I(eta0)/(eta0 chi(eta0))). It rises with eta0 (a colder, denser bed
   needs less input than the base gives); above the critical temperature the base takes energy out. */
static double vb__atmosphere_residual(void *user, double x, int *fail)
{
    const vb__atmosphere *a = (const vb__atmosphere *)user;
    const vb_model *m = a->m;
    double eta0 = exp(x), T = a->mass / (eta0 * vb__compressibility(m->p.eos, eta0)), I, ie;
    I = vb__atmosphere_integral(m, eta0);
    ie = vb__energy_input(m->p.input, m->p.ie_table, T, m->p.V, m->p.e_b);
    if (!(I > 0.0) || !vb__finite(T)) {
        *fail = VB_ERR_NO_CONVERGENCE;
        return 0.0;
    }
    if (!(ie > 0.0)) return -1e300;
    return log(ie) - 3.0 * log(T) - log(2.0 * VB__SQRT2 * I / (eta0 * vb_chi(eta0)));
}

/* The guess (eta0, T0) of the atmosphere for the bed; 0 when it has none (no root below eta = 1/4). One
   Brent in ln eta0, to the per cent a guess needs. */
static int vb__atmosphere_guess(const vb__solver *S, double *eta0, double *T0)
{
    vb__atmosphere a;
    vb_root rt;
    double T_hi = vb__finite(S->T_crit) ? S->T_crit : 1e6 * vb__max(S->m->p.V * S->m->p.V, 1.0), lo;
    a.m = S->m;
    a.mass = S->m->p.N / (6.0 * S->m->p.R * S->m->p.R);
    lo = a.mass / T_hi; /* T(lo) = T_hi / Z(lo) is just below T_hi */
    if (!(lo > 0.0) || !(lo < 0.24)) return 0;
    if (vb_brent(vb__atmosphere_residual, &a, log(lo), log(0.24), NULL, NULL, 1e-3, 0.0, 60, &rt) != VB_OK) return 0;
    *eta0 = exp(rt.x);
    *T0 = a.mass / (*eta0 * vb__compressibility(S->m->p.eos, *eta0));
    return vb__finite(*T0) && *T0 > 0.0 && *T0 < T_hi;
}

#define VB__GUESS_SHOTS 12 /* the atmosphere start's budget: beyond, the coarse search is surer */

/* The open cell's number condition is algebraic: the force balance d(eta Z T*)/dz = -eta integrated from the
   base up gives p*(0) = eta0 T0* Z(eta0) = integral eta dz = N/(6 R*^2), whatever the profile. On that curve
   only the top flux is left to meet: one unknown. eta0 from T0* there (Newton on eta Z(eta), whose slope is
   1/psi); 0 where the curve leaves eta < 1/4. */
static double vb__mass_curve_eta0(vb_eos eos, double mass, double T0)
{
    double target = mass / T0, eta = target, f = 0.0;
    int k;
    if (!(target > 0.0) || !(target < VB__ETA_MAX * vb__compressibility(eos, VB__ETA_MAX))) return 0.0;
    for (k = 0; k < 60; ++k) {
        f = eta * vb__compressibility(eos, eta) - target;
        eta -= f * vb__eos_terms(eos, eta).psi;
        if (!(eta > 0.0)) eta = 0.5 * target / vb__compressibility(eos, VB__ETA_MAX);
        if (!(eta < VB__ETA_MAX)) eta = 0.5 * (VB__ETA_MAX + target / vb__compressibility(eos, VB__ETA_MAX));
        if (fabs(f) <= 1e-14 * target) break;
    }
    return eta;
}

typedef struct vb__mass_curve {
    vb__solver *S;
    double mass; /* N/(6 R*^2) */
} vb__mass_curve;

/* The inner residual (vb__inner_residual) along the open cell's mass curve, in x = ln T0*. */
static double vb__mass_curve_residual(void *user, double x, int *fail)
{
    const vb__mass_curve *mc = (const vb__mass_curve *)user;
    double eta0 = vb__mass_curve_eta0(mc->S->m->p.eos, mc->mass, exp(x));
    if (!(eta0 > 0.0)) return 2.0; /* denser than the model allows: as a collapse, the cold side's sign */
    mc->S->eta0 = eta0;
    return vb__inner_residual(mc->S, x, fail);
}

/* Hot, dilute open cells are far from isothermal (T* rises towards the collisionless top): the atmosphere
   lands too cold, by 25 % at V* 8 and 2-5 times at V* 30-500, beyond Newton's reach; dense beds near a
   capacity and the Fourier laws' beds are not isothermal either. Along the mass curve from it, a bracket and
   Brent with cheap shots find the top-flux root, where the number condition holds already: Newton's start.
   1 with (eta0, T0*). */
static int vb__mass_curve_start(vb__drive *D, double T_guess, double *eta0, double *T0)
{
    vb__solver *S = &D->S;
    const vb__phase ph = vb__phase_coarse(D->m.p.rtol, 3 * VB__GUESS_SHOTS);
    const vb__phase *prev = vb__phase_enter(S, &ph);
    vb__mass_curve mc;
    double xmax, a, b, fa, fb;
    vb_root rt;
    int st;
    mc.S = S;
    mc.mass = D->m.p.N / (6.0 * D->m.p.R * D->m.p.R);
    xmax = vb__finite(S->T_crit) ? log(S->T_crit) + log1p(-1e-9) : log(1e6 * vb__max(D->m.p.V * D->m.p.V, 1.0));
    st = vb__bracket(vb__mass_curve_residual, &mc, vb__min(log(T_guess), xmax), 0.2, xmax - log(1e9), xmax, 0, ph.inner_ftol,
                     &a, &fa, &b, &fb);
    if (st == VB_OK && a != b) st = vb_brent(vb__mass_curve_residual, &mc, a, b, &fa, &fb, ph.inner_xtol, ph.inner_ftol, 60, &rt);
    else rt.x = a;
    vb__phase_leave(S, prev);
    if (st != VB_OK) return 0;
    *T0 = exp(rt.x);
    *eta0 = vb__mass_curve_eta0(D->m.p.eos, mc.mass, *T0);
    return *eta0 > 0.0;
}


/* The hottest open cells (V* 100 and more for the paper's bed: far into the Knudsen regime) have their root
   within 1e-4 of T0* from a collapse, closer than Newton's cheap differences can step: there the open cell's
   one unknown is solved outright, Brent along the mass curve with shots at the bed's tolerance, from the
   cheap root T0. The answer has no Jacobian (D->polished 0): its error estimate takes the last bracket's
   change, as the nested search's does. */
#define VB__MASS_CURVE_ETA 0.05 /* the atmosphere's eta0 below which a start that fails from the mass curve too is
                                    solved along it outright: the hot, dilute beds; a dense bed near or past its
                                    capacity fails there for other reasons, which the coarse search and the climb
                                    tell apart (a Brent along the curve at full tolerance cost a bed at 0.99 of
                                    its capacity 60 shots before the climb solved it) */
#define VB__ERR_MASS_CURVE 12.0 /* its integration error in rtol: T_m* was seen 7 rtol off at rtol 1e-6 (V* 1e4),
                                     a shot integrating over ten thousand diameters */
static int vb__mass_curve_solve(vb__drive *D, double T0)
{
    vb__solver *S = &D->S;
    const vb__phase ph = vb__phase_full(D->m.p.rtol);
    const vb__phase *prev;
    vb__mass_curve mc;
    double a, b, fa, fb, eta0, x = log(T0);
    vb_root rt;
    vb_shot other;
    int st = VB_ERR_NO_CONVERGENCE, pass;
    mc.S = S;
    mc.mass = D->m.p.N / (6.0 * D->m.p.R * D->m.p.R);
    /* the mass condition holds to the moments' integration error (a few rtol over thousands of diameters):
       a pass that misses N by more than rtol moves the mass by the miss, and solves again from its root */
    for (pass = 0; pass < 3; ++pass) {
        prev = vb__phase_enter(S, &ph);
        st = vb__bracket(vb__mass_curve_residual, &mc, x, pass ? 1e-6 : 1e-4, x - log(1e3), x + log(1e3), 0,
                         ph.inner_ftol, &a, &fa, &b, &fb);
        /* the root can lie within 1e-9 of T0* from a collapse: x converged, then only |F| ends Brent */
        if (st == VB_OK && a != b) st = vb_brent(vb__mass_curve_residual, &mc, a, b, &fa, &fb, 1e-15, 0.1 * ph.accept_flux, 100, &rt);
        else rt.x = a;
        vb__phase_leave(S, prev);
        if (st != VB_OK) return st == VB_ERR_WORK_LIMIT ? st : VB_ERR_NO_CONVERGENCE;
        other = S->shot; /* the last iterate: the change to the answer is the root's error bar */
        x = rt.x;
        eta0 = vb__mass_curve_eta0(D->m.p.eos, mc.mass, exp(x));
        vb__solver_shot(S, D->m.p.rtol, eta0, exp(x), &D->sol.fin, D->prof);
        if (D->sol.fin.outcome != VB_SHOT_REACHED_TOP || !(fabs(D->sol.fin.J_end / D->sol.fin.J0) <= ph.accept_flux))
            return VB_ERR_NO_CONVERGENCE;
        if (vb__holds_N(&D->m, &D->sol.fin)) break;
        mc.mass *= D->m.p.N / vb__shot_N(&D->m, &D->sol.fin);
    }
    if (pass == 3) return VB_ERR_NO_CONVERGENCE;
    if (other.outcome == VB_SHOT_REACHED_TOP && other.y_end[VB_M0] > 0.0) {
        D->sol.prev_zm = other.y_end[VB_M1] / other.y_end[VB_M0];
        D->sol.prev_Tm = other.y_end[VB_M2] / other.y_end[VB_M0];
    } else {
        D->sol.prev_zm = D->sol.fin.y_end[VB_M1] / D->sol.fin.y_end[VB_M0];
        D->sol.prev_Tm = D->sol.fin.y_end[VB_M2] / D->sol.fin.y_end[VB_M0];
    }
    D->sol.root_scale = 1.0;
    D->sol.have_bulk_jac = 0;
    D->sol.verified = 0;
    D->sol.err_base = VB__ERR_MASS_CURVE;
    D->polished = 0;
    return VB_OK;
}

/* Cold start, first try: Newton from the atmosphere's guess (ordinary beds: 5-9 shots, no collapsed ones).
   Hydrodynamic tops only (a Knudsen cap changes the mass above the base). */
static int vb__strategy_guess(vb__drive *D)
{
    vb__solver *S = &D->S;
    double eta0, T0;
    int st;
    vb__phase ph = vb__phase_full(D->m.p.rtol);
    const vb__phase *prev;
    if (D->m.p.top != VB_TOP_HYDRO) return VB_ERR_NO_CONVERGENCE;
    ph.strict = 1;
    ph.shots = VB__GUESS_SHOTS;
    if (!vb__atmosphere_guess(S, &eta0, &T0)) {
        /* no atmosphere below eta = 0.24 (the dense end, V* 0.25 for the paper's bed): the start is the mass
           curve where its eta0 is 0.24, and the curve's root takes it from there (a nested search used to: 243
           shots against 15 at V* 0.25) */
        double mass = D->m.p.N / (6.0 * D->m.p.R * D->m.p.R);
        eta0 = 0.24;
        T0 = mass / (eta0 * vb__compressibility(D->m.p.eos, eta0));
        if (!(vb__finite(T0) && T0 > 0.0 && T0 < S->T_crit)) return VB_ERR_NO_CONVERGENCE;
        st = VB_ERR_NO_CONVERGENCE;
    } else {
        prev = vb__phase_enter(S, &ph);
        st = vb__polish(S, eta0, T0, NULL, NULL, 0.0, 0, D->prof, &D->sol);
        vb__phase_leave(S, prev);
    }
    if (st == VB_ERR_WORK_LIMIT && !vb__out_of_work(S)) st = VB_ERR_NO_CONVERGENCE; /* its own budget */
    if (st == VB_OK && !vb__holds_N(&D->m, &D->sol.fin)) st = VB_ERR_NO_CONVERGENCE;
    /* a start that failed: Newton again from the mass curve's top-flux root (dense beds too: near a capacity or
       on Fourier's laws the isothermal start lands off by tens of per cent, and the mass curve puts Newton in
       its basin for a few cheap shots where the coarse search takes some eighty). The curve is the open
       cell's number condition; under a lid or a cut it leaves out the weight on the top, which a dense bed
       hardly puts there, so it is still a start. The hottest, dilute open cells then go along it outright */
    if (st == VB_ERR_NO_CONVERGENCE) {
        int dilute = eta0 < VB__MASS_CURVE_ETA && D->m.p.z_top == VB_ZTOP_OPEN && !D->m.p.lid;
        if (vb__mass_curve_start(D, T0, &eta0, &T0)) {
            prev = vb__phase_enter(S, &ph);
            st = vb__polish(S, eta0, T0, NULL, NULL, 0.0, 0, D->prof, &D->sol);
            vb__phase_leave(S, prev);
            if (st == VB_ERR_WORK_LIMIT && !vb__out_of_work(S)) st = VB_ERR_NO_CONVERGENCE;
            if (st == VB_OK && !vb__holds_N(&D->m, &D->sol.fin)) st = VB_ERR_NO_CONVERGENCE;
            D->polished = st == VB_OK; /* the polish's Jacobian came with it */
            if (st == VB_OK && !dilute && D->m.p.top == VB_TOP_HYDRO) {
                /* next to a fold the curve holds both branches' roots close together: a root of the other
                   branch than asked is left to the searches that tell them apart (the coarse search, the
                   climb), as before the curve was tried here (seen: 33 of 1106 beds at 0.99-0.9999 of their
                   capacity returned the denser one) */
                vb__settle_branch(D);
                if (D->branch != (int)D->m.p.branch) {
                    D->polished = D->branch_settled = 0;
                    st = VB_ERR_NO_CONVERGENCE;
                }
            }
            if (st == VB_ERR_NO_CONVERGENCE && dilute) st = vb__mass_curve_solve(D, T0);
            if (st == VB_OK) return st; /* D->polished says whether a Jacobian came with it */
        }
    }
    D->polished = st == VB_OK;
    return st;
}

#define VB__COARSE_SHOTS 80 /* the coarse nested search's budget */

/* Cold start: the paper's nested scheme with cheap shots (rtol 1e-3) and loose root tolerances puts Newton
   in its basin; then the polish at full tolerance. An outer "root" whose N is far off is a jump in N(eta0)
   (a Knudsen transition entering the bed): *jump gets it, and the caller searches fully first. */
static int vb__strategy_coarse(vb__drive *D, double *jump_eta0, double *jump_T0)
{
    vb__solver *S = &D->S;
    const vb__phase ph = vb__phase_coarse(D->m.p.rtol, VB__COARSE_SHOTS); /* ordinary beds take 10-50 shots:
                                                                           beyond, following is cheaper */
    const vb__phase *prev;
    int st, second = 0;
    *jump_eta0 = *jump_T0 = 0.0;
    if (!(D->m.p.rtol < 1e-3)) return VB_ERR_NO_CONVERGENCE; /* already that coarse: the full search does it */
    prev = vb__phase_enter(S, &ph);
    st = vb__nested(S, &second);
    vb__phase_leave(S, prev);
    if (st == VB_ERR_WORK_LIMIT && !vb__out_of_work(S)) st = VB_ERR_NO_CONVERGENCE; /* its own budget */
    if (st == VB_OK && fabs(log(vb__shot_N(&D->m, &S->root_shot) / D->m.p.N)) > 1e-2) {
        *jump_eta0 = S->root_shot.eta0;
        *jump_T0 = S->root_shot.T0;
        return VB_ERR_NO_CONVERGENCE;
    }
    if (st != VB_OK) return st;
    st = vb__polish(S, S->root_shot.eta0, S->root_shot.T0, NULL, &S->root_shot, 0.0, 0, D->prof, &D->sol);
    D->polished = st == VB_OK;
    return st;
}

/* The other solution of a solved bed, by following the curve from it towards larger N, past the fold (whose
   capacity is kept) to where N comes back down to the target: polished into *out (its profile into prof). */
static int vb__strategy_other(vb__drive *D, vb_profile *prof, vb__polish_out *out)
{
    vb__curve c;
    vb__follow_out fo;
    double x[2];
    int st;
    memset(&c, 0, sizeof c);
    c.S = &D->S;
    D->searched_other = 1;
    x[0] = log(D->sol.fin.eta0);
    x[1] = log(D->sol.fin.T0);
    st = vb__follow(&c, x, D->polished ? (const double(*)[2])D->sol.jac : NULL, 1, 0, 0, &fo);
    if (fo.folded && !D->have_fold) { /* passed on the way: its estimate, not refined */
        vb__fold_estimate(&c, &fo, &D->N_max, &D->err_N_max, &D->fold_eta0, &D->fold_T0);
        D->have_fold = 1;
        D->N_max_kind = VB_CAPACITY_FOLD;
    }
    if (st != VB_OK || !fo.crossed) return st == VB_OK ? VB_ERR_NO_CONVERGENCE : st;
    st = vb__polish_crossing(D, &c, prof, out);
    if (st != VB_OK) return st;
    /* the search started on the solution's own curve point: a crossing within its accuracy is itself again */
    if (vb__max(fabs(log(out->fin.eta0 / D->sol.fin.eta0)), fabs(log(out->fin.T0 / D->sol.fin.T0))) <=
        vb__max(1e-5, 10.0 * D->m.p.rtol))
        return VB_ERR_NO_CONVERGENCE;
    return VB_OK;
}

/* An inner root at eta0 with the coarse phase's settings (a start for curve following): VB_OK with *T0. */
static int vb__inner_point(vb__drive *D, double eta0, double *T0)
{
    vb__solver *S = &D->S;
    const vb__phase ph = vb__phase_coarse(D->m.p.rtol, 0);
    const vb__phase *prev = vb__phase_enter(S, &ph);
    int st;
    S->eta0 = eta0;
    S->T_guess = 0.0;
    st = vb__solve_inner(S);
    vb__phase_leave(S, prev);
    *T0 = S->root_shot.T0;
    return st;
}

#define VB__FOLD_ZOOMS 5 /* zooms into a fold sharper than the path's steps, each an eighth of the last spacing */
#define VB__FOLD_SPACING_MIN 1e-6 /* fold points closer than this in (ln eta0, ln T0*) are only the fine path's
                                     noise apart (its shots place a point to ~1e-7): no zoom below */

/* The fold the follower passed (fo: three points around it), refined by vb__fold_refine where the curve turns
   gently across them. Where it turns sharply (a hairpin at the fold: the chords between the three points turn
   by more than VB__CURVE_TURN, or the refinement fails, or finds less than the highest point passed), the
   curve is followed again from the point before the fold, with finer shots and steps an eighth of the three
   points' spacing, and the new fold taken in turn (VB__FOLD_ZOOMS at most). A fold is a property of the bed:
   wherever a path starts on the looser branch, its zooms close in on the same first fold. Returns 1 with
   D->N_max, err_N_max and the fold's (eta0, T0*) refined, *c the curve to use next; 2 when a zoom crossed
   the target on its way up (c->sh the crossing); 0 with the path's estimate only. */
static int vb__fold_resolve(vb__drive *D, vb__curve *c, vb__follow_out *fo)
{
    const double tol = vb__max(D->m.p.rtol, 1e-10);
    int z;
    for (z = 0;; ++z) {
        double d0[2], d1[2], l0, l1, turn;
        vb__curve cz;
        vb__follow_out fz;
        int st;
        d0[0] = fo->fold_pts[1][0] - fo->fold_pts[0][0];
        d0[1] = fo->fold_pts[1][1] - fo->fold_pts[0][1];
        d1[0] = fo->fold_pts[2][0] - fo->fold_pts[1][0];
        d1[1] = fo->fold_pts[2][1] - fo->fold_pts[1][1];
        l0 = sqrt(d0[0] * d0[0] + d0[1] * d0[1]);
        l1 = sqrt(d1[0] * d1[0] + d1[1] * d1[1]);
        if (!(l0 > 0.0 && l1 > 0.0)) break;
        if (l0 + l1 < VB__FOLD_SPACING_MIN) break; /* below what the fine path's shots resolve */
        turn = acos(vb__max(-1.0, vb__min(1.0, (d0[0] * d1[0] + d0[1] * d1[1]) / (l0 * l1))));
        if (turn <= VB__CURVE_TURN || z == VB__FOLD_ZOOMS) {
            vb__curve cf = *c;
            double N_path = D->m.p.N * exp(fo->fold_g[1]); /* the highest point passed */
            if (vb__fold_refine(&cf, fo, tol, &D->N_max, &D->err_N_max, &D->fold_eta0, &D->fold_T0) &&
                D->N_max >= N_path * (1.0 - 10.0 * tol)) {
                *c = cf;
                return 1;
            }
            if (z == VB__FOLD_ZOOMS) break;
        }
        memset(&cz, 0, sizeof cz);
        cz.S = &D->S;
        cz.fine = 1;
        cz.hmax = 0.125 * (l0 + l1);
        st = vb__follow(&cz, fo->fold_pts[0], NULL, 0, 1, 0, &fz);
        if (st == VB_OK && fz.crossed) {
            *c = cz;
            return 2;
        }
        if (st != VB_OK || !fz.folded) break;
        *fo = fz;
        *c = cz;
    }
    vb__fold_estimate(c, fo, &D->N_max, &D->err_N_max, &D->fold_eta0, &D->fold_T0);
    return 0;
}

/* A fold can top a side branch rather than the bed's own: solutions whose densest layer hugs the singular
   eta = 1/4 of chi (2.23), colder than the main branch at the same eta0 and reached from a start on them
   (seen on a dense Fourier bed in a wide cell: a side branch folding at N 515.7 beside a main branch that
   holds 563.3 grains). The inner root warmer than the fold's T0* at its eta0, if any: 1 when it holds more
   grains than the fold (*T_other its T0*), so that the climb goes on from there. */
static int vb__warmer_root(vb__drive *D, double eta0, double T0, double N_fold, double *T_other)
{
    vb__solver *S = &D->S;
    /* shots at the bed's tolerance, and steps from 1e-4 of T0* up: next to eta = 1/4 the other root can lie
       within 0.1 % of the fold's (a Garzo-Dufty bed whose base layer nears 1/4: roots at T0* 0.34681 and
       0.34710, N 176.85 and 177.0) */
    const vb__phase ph = vb__phase_full(D->m.p.rtol);
    const vb__phase *prev = vb__phase_enter(S, &ph);
    double x0 = log(T0), a, b, fa, fb, N_other;
    vb_root rt;
    int st;
    S->eta0 = eta0;
    /* the residual falls through zero at a main-branch root: just above the fold's own it is then negative
       and the search, kept above it, finds no sign change; above a side branch's it is positive (or
       collapsed) up to the warmer root */
    st = vb__bracket(vb__inner_residual, S, x0 + 1e-4, 2e-4, x0 + 1e-5, x0 + log(1.5), 0, ph.inner_ftol, &a, &fa, &b, &fb);
    if (st == VB_OK && a != b) st = vb_brent(vb__inner_residual, S, a, b, &fa, &fb, ph.inner_xtol, ph.inner_ftol, 100, &rt);
    else rt.x = a;
    if (st == VB_OK && S->shot.T0 != exp(rt.x)) vb__solver_shot(S, ph.rtol, eta0, exp(rt.x), &S->shot, NULL);
    vb__phase_leave(S, prev);
    if (st != VB_OK || S->shot.outcome != VB_SHOT_REACHED_TOP || !(fabs(S->shot.J_end / S->shot.J0) <= ph.accept_flux))
        return 0;
    *T_other = S->shot.T0;
    N_other = vb__shot_N(&D->m, &S->shot);
    /* another root that holds more grains than the fold (beyond its shots' own error; the fold's error bar
       is no measure here: the other branch may go further): the fold is not the capacity */
    return *T_other > (1.0 + 1e-5) * T0 && N_other > N_fold * (1.0 + 10.0 * vb__max(D->m.p.rtol, 1e-10));
}

/* The looser solution by construction: follow the curve from a point on its looser branch (det > 0) with
   fewer grains than the target up to the first crossing; or, if N turns first, the fold: too_dense, with
   the capacity. Starts tried in turn: the nested search's inner root nearest the target from below, its
   one with the fewest grains, then ever more dilute inner roots (eta0 / 8 each). A fold with a warmer inner
   root holding more grains beside it (vb__warmer_root) tops a side branch: the climb goes on from that root,
   and the refusal, if it comes, names the most any fold held. */
static int vb__strategy_climb(vb__drive *D)
{
    vb__solver *S = &D->S;
    double starts[8][2], side_N_max = 0.0, side_err = 0.0, side_eta0 = 0.0, side_T0 = 0.0;
    int n = 0, k, st = VB_ERR_NO_CONVERGENCE, side = 0;
    if (D->m.p.top != VB_TOP_HYDRO || D->iso) return VB_ERR_NO_CONVERGENCE;
    if (S->best_eta0 > 0.0) { starts[n][0] = S->best_eta0; starts[n++][1] = S->best_T0; }
    if (S->first_eta0 > 0.0 && S->first_N < D->m.p.N && S->first_eta0 != S->best_eta0) {
        starts[n][0] = S->first_eta0;
        starts[n++][1] = S->first_T0;
    }
    for (k = 0; k < 8; ++k) {
        vb__curve c;
        vb__follow_out fo;
        double x[2];
        if (k >= n) { /* a more dilute start */
            double eta0 = (n > 0 ? starts[n - 1][0] : 0.05) / 8.0, T0;
            if (!(eta0 > 1e-12) || vb__inner_point(D, eta0, &T0) != VB_OK) break;
            starts[n][0] = eta0;
            starts[n++][1] = T0;
        }
        memset(&c, 0, sizeof c);
        c.S = S;
        x[0] = log(starts[k][0]);
        x[1] = log(starts[k][1]);
        st = vb__follow(&c, x, NULL, 0, 1, 1, &fo);
        if (st == VB_ERR_WORK_LIMIT || vb__out_of_work(S)) return VB_ERR_WORK_LIMIT;
        if (st != VB_OK && fo.stuck && fo.det0 > 0.0 && fo.g_max < 0.0) {
            /* stuck below the target: again from the highest point, finer. The curve turns (or ends, its
               densest layer at the collapse threshold) there if a second, finer path stops within 1e-5 of the
               first; a band too narrow for the path's shots lets the finer one through, and a path that
               jumped onto a neighbouring branch ending at eta = 1/4 is not taken for the curve's end */
            double g_first = fo.g_max, g_end_first = fo.g_end, x_first[2];
            memcpy(x_first, fo.x_max, sizeof x_first);
            c.fine = 1;
            memcpy(x, fo.x_max, sizeof x);
            st = vb__follow(&c, x, NULL, 0, 1, 0, &fo);
            if (st == VB_ERR_WORK_LIMIT || vb__out_of_work(S)) return VB_ERR_WORK_LIMIT;
            if (st != VB_OK && (fo.ended || !(fo.started && fo.g_max > g_first + 1e-5))) {
                /* the finer path stops where the first did, or it too ends at eta = 1/4 (where N still rises
                   as the end nears: each finer path creeps a little closer; the creep is in the error) */
                double creep = fo.started ? fabs(fo.g_max - g_first) : 0.0;
                if (!fo.started || fo.g_max <= g_first) { /* the most either path reached */
                    fo.g_max = g_first;
                    memcpy(fo.x_max, x_first, sizeof x_first);
                }
                fo.g_end = fo.started ? vb__min(fo.g_end, g_end_first) : g_end_first - creep;
                /* the looser branch ends (its layer at eta = 1/4), or turns more sharply than the steps can
                   follow (a fold at that end), before it holds N grains: the most it holds. Its error: the
                   last steps' fall, and 3e-4 (on 600 random dense beds the true capacity, from solutions
                   found beyond, was up to 1.5e-4 higher) */
                D->N_max = D->m.p.N * exp(fo.g_max);
                D->err_N_max = 3e-4 * D->N_max + D->N_max * (exp(fo.g_max - fo.g_end) - 1.0) + D->N_max * expm1(creep);
                D->fold_eta0 = exp(fo.x_max[0]);
                D->fold_T0 = exp(fo.x_max[1]);
                D->have_fold = 1;
                D->N_max_kind = VB_CAPACITY_FOLD;
                goto refuse;
            }
            c.fine = 0;
        }
        if (st != VB_OK && fo.started && (fo.crossing_failed || fo.g_max >= 0.0)) {
            /* the path passed the target (g >= 0 on the looser branch) and lost the curve there: another
               start on the same branch would only repeat it; the bed holds N, so no refusal either */
            D->target_passed = 1;
            break;
        }
        if (st != VB_OK) continue; /* a start past a fold, or one that lost the curve: the next one */
        if (fo.crossed) {
            st = vb__polish_crossing(D, &c, D->prof, &D->sol);
            D->polished = st == VB_OK;
            D->branch = VB_BRANCH_LOOSE;
            return st;
        }
        {
            int how = vb__fold_resolve(D, &c, &fo);
            if (how == 2) { /* a zoom met the target on its way up to the fold: the bed holds N (no capacity
                               found, and no refusal whatever comes next) */
                D->target_passed = 1;
                st = vb__polish_crossing(D, &c, D->prof, &D->sol);
                D->polished = st == VB_OK;
                D->branch = VB_BRANCH_LOOSE;
                return st;
            }
            D->have_fold = D->N_max > 0.0;
            D->N_max_kind = VB_CAPACITY_FOLD;
            if (D->N_max + (how ? 0.0 : D->err_N_max) < D->m.p.N) goto refuse;
            /* the fold holds N grains (or, only estimated, may): the target lies on the looser branch below it,
               between the path's last point under the target and the fold (within the path's 1e-5 of the top) */
            if (how && fo.fold_g[0] < 0.0) {
                double xf[2], gf = log(D->N_max / D->m.p.N);
                xf[0] = log(D->fold_eta0);
                xf[1] = log(D->fold_T0);
                if (vb__curve_crossing(&c, fo.fold_pts[0], fo.fold_g[0], xf, gf)) {
                    st = vb__polish_crossing(D, &c, D->prof, &D->sol);
                    D->polished = st == VB_OK;
                    D->branch = VB_BRANCH_LOOSE;
                    if (st == VB_OK || st == VB_ERR_WORK_LIMIT) return st;
                }
            }
            /* no bracket from this start (it held N already, at the path's tolerance, or the crossing failed):
               a more dilute start climbs to the target from below; the capacity stays known. A path that
               passed the target and could not resolve it there would only be repeated from further down. */
            st = VB_ERR_NO_CONVERGENCE;
            if (fo.crossing_failed) {
                D->target_passed = 1;
                break;
            }
        }
        continue;
    refuse:
        if (side && side_N_max > D->N_max) { /* the side branch's fold held more: it is the most found */
            D->N_max = side_N_max;
            D->err_N_max = side_err;
            D->fold_eta0 = side_eta0;
            D->fold_T0 = side_T0;
        }
        {
            double T_other;
            if (k + 1 < 8 && vb__warmer_root(D, D->fold_eta0, D->fold_T0, D->N_max, &T_other)) {
                side = 1;
                side_N_max = D->N_max;
                side_err = D->err_N_max;
                side_eta0 = D->fold_eta0;
                side_T0 = D->fold_T0;
                D->have_fold = 0; /* the bed holds more than this fold: its capacity is not known yet */
                starts[k + 1][0] = side_eta0;
                starts[k + 1][1] = T_other;
                n = k + 2;
                st = VB_ERR_NO_CONVERGENCE;
                continue;
            }
        }
        if (vb__out_of_work(S)) return VB_ERR_WORK_LIMIT;
        return VB_ERR_TOO_DENSE;
    }
    return st == VB_OK ? VB_ERR_NO_CONVERGENCE : st;
}

/* The branch asked for: a solution on the other one (det of its Jacobian) is exchanged for its partner
   across the fold, and kept as the second solution. No partner: the solution stays, with its branch. */
static int vb__strategy_branch(vb__drive *D)
{
    vb__polish_out other;
    int have;
    if (D->iso || D->m.p.top != VB_TOP_HYDRO) {
        D->branch = D->polished ? vb__branch_of((const double(*)[2])D->sol.jac) : VB_BRANCH_LOOSE;
        return VB_OK;
    }
    if (!D->branch_settled) vb__settle_branch(D);
    if (D->branch == (int)D->m.p.branch) return VB_OK;
    if (D->branch == VB_BRANCH_DENSE) { /* the looser one: climbed to from a dilute bed, not round the fold */
        vb__drive keep = *D;
        if (vb__strategy_climb(D) == VB_OK && vb__holds_N(&D->m, &D->sol.fin) &&
            vb__max(fabs(log(D->sol.fin.eta0 / keep.sol.fin.eta0)), fabs(log(D->sol.fin.T0 / keep.sol.fin.T0))) >
                vb__max(1e-5, 10.0 * D->m.p.rtol)) {
            D->second = keep.sol.fin;
            D->have_second = 1;
            return VB_OK;
        }
        keep.S = D->S; /* the work is counted; the solution stays the denser one */
        keep.have_fold = D->have_fold;
        keep.N_max = D->N_max;
        keep.err_N_max = D->err_N_max;
        keep.fold_eta0 = D->fold_eta0;
        keep.fold_T0 = D->fold_T0;
        keep.N_max_kind = D->N_max_kind;
        *D = keep;
        have = 0;
    } else {
        have = vb__strategy_other(D, D->prof, &other) == VB_OK && vb__holds_N(&D->m, &other.fin);
    }
    if (!have) {
        /* the profile the failed search may have overwritten is the solution's: shot again */
        if (D->prof) {
            vb_shot fin;
            vb__solver_shot(&D->S, D->m.p.rtol, D->sol.fin.eta0, D->sol.fin.T0, &fin, D->prof);
        }
        return VB_OK;
    }
    D->second = D->sol.fin;
    D->have_second = 1;
    D->sol = other;
    D->polished = 1;
    D->branch = vb__branch_of((const double(*)[2])other.jac);
    return VB_OK;
}

/* The safety net: the paper's nested scheme at full tolerance (it also tells too_dense and not_fluidized
   apart); with a Knudsen top, Newton from the coarse search's jump if that fails too. */
static int vb__strategy_nested(vb__drive *D, double jump_eta0, double jump_T0)
{
    vb__solver *S = &D->S;
    const vb_model *m = &D->m;
    const vb__phase ph = vb__phase_full(m->p.rtol);
    const vb__phase *prev = vb__phase_enter(S, &ph);
    int st, second = 0;
    st = vb__nested(S, &second);
    D->polished = 0;
    if (st == VB_OK) {
        vb__solver_shot(S, m->p.rtol, S->root_shot.eta0, S->root_shot.T0, &D->sol.fin, D->prof);
        D->sol.prev_zm = S->root_shot.y_end[VB_M1] / S->root_shot.y_end[VB_M0];
        D->sol.prev_Tm = S->root_shot.y_end[VB_M2] / S->root_shot.y_end[VB_M0];
        D->sol.root_scale = 1.0;
        D->sol.have_bulk_jac = 0;
    }
    if (jump_eta0 > 0.0 && !(st == VB_OK && vb__holds_N(m, &D->sol.fin))) {
        vb__polish_out pj;
        memset(&pj, 0, sizeof pj);
        if (vb__polish(S, jump_eta0, jump_T0, NULL, NULL, 0.0, 0, D->prof, &pj) == VB_OK) {
            D->sol = pj;
            D->polished = 1;
            vb__phase_leave(S, prev);
            return VB_OK;
        }
    }
    if (st == VB_OK && !vb__holds_N(m, &D->sol.fin)) {
        st = VB_ERR_NO_CONVERGENCE; /* the outer root must be a root, not a jump in N(eta0) */
        if (vb__knudsen_gap(S, S->outer_a, S->outer_b, 0.0)) st = VB_ERR_KNUDSEN_GAP;
    }
    vb__phase_leave(S, prev);
    return st;
}

/* e = e_w = 1: nothing dissipates inside the bed (vb__solve_isothermal). */
static int vb__strategy_isothermal(vb__drive *D)
{
    int st = vb__solve_isothermal(&D->S, D->prof, &D->sol.fin);
    D->sol.have_bulk_jac = 0;
    if (st == VB_OK) {
        D->sol.prev_zm = D->sol.fin.y_end[VB_M1] / D->sol.fin.y_end[VB_M0];
        D->sol.prev_Tm = D->sol.fin.y_end[VB_M2] / D->sol.fin.y_end[VB_M0];
    }
    return st;
}

/* A certificate without shots: every inner root has T0* < T_crit (J0 > 0) and eta0 < 1/4, so the pressure at
   the base, which holds the bed's whole weight (lid or not), is below (1/4) Z(1/4) T_crit, and a bed of N
   grains needs N <= 6 R*^2 p*(0). */
static double vb__content_bound(const vb__drive *D)
{
    const vb_model *m = &D->m;
    return 6.0 * m->p.R * m->p.R * vb__pressure(m, VB__ETA_MAX, D->S.T_crit);
}

static int vb__exceeds_bound(const vb__drive *D) { return vb__finite(D->S.T_crit) && D->m.p.N > vb__content_bound(D); }

/* Whether a bed can have a second solution: dense enough (VB_SECOND_CHECK_ETA), and a hydrodynamic top (a
   Knudsen top's curve has jumps). */
static int vb__second_possible(const vb__drive *D)
{
    return !D->iso && D->m.p.top == VB_TOP_HYDRO && D->sol.fin.eta_max >= VB_SECOND_CHECK_ETA;
}

/* The statuses vb_solve returns (see vb_status and README); the integrator's and the root finders' own
   are what a strategy failed with, not what the bed is. */
static int vb__public_status(int st)
{
    switch (st) {
    case VB_OK: case VB_ERR_INVALID_ARGUMENT: case VB_ERR_NOT_FLUIDIZED: case VB_ERR_TOO_DENSE:
    case VB_ERR_NO_CONVERGENCE: case VB_ERR_PROFILE_CAPACITY: case VB_ERR_ILL_POSED: case VB_ERR_NO_STEADY_STATE:
    case VB_ERR_WORK_LIMIT: case VB_ERR_KNUDSEN_GAP:
        return st;
    default:
        return VB_ERR_NO_CONVERGENCE;
    }
}

/* The analytic tail above a final shot's end (an open cell's dilute tail or a Knudsen tail): where it starts,
   its eta, T*, slope s and compressibility (the open tail's mass is p*(z_end) = eta T* Z; a Knudsen tail is an
   ideal gas), and the weight p_end that lies above its end (a Knudsen tail under a lid stops there: the gas's
   p* at the lid; else 0). 0 when the shot has none. */
static int vb__shot_tail(const vb_model *m, const vb_shot *fin, double *z_c, double *eta_c, double *T_c, double *s,
                         double *Z, double *p_end)
{
    *p_end = 0.0;
    if (fin->has_zc) {
        *z_c = fin->zc;
        *eta_c = fin->eta_c;
        *T_c = fin->T_c;
        *s = 0.0;
        *Z = 1.0;
        if (m->p.lid && m->p.z_top > 0.0) *p_end = fin->eta_c * fin->T_c * exp(-vb__max(0.0, m->p.z_top - fin->zc) / fin->T_c);
        return 1;
    }
    if (!fin->open_tail) return 0;
    *z_c = fin->z_end;
    *eta_c = fin->y_end[VB_ETA];
    *T_c = fin->y_end[VB_T];
    *s = vb__max(0.0, vb__min(fin->y_end[VB_DT], VB__TAIL_SLOPE_MAX)); /* as the profile's tail */
    *Z = vb__compressibility(m->p.eos, *eta_c);
    return 1;
}

/* Where the model applies (docs/model.md section 11): the Knudsen numbers of section 5 at the base and at
   z_m*, the mean free path at the base, the height z_kn where Kn_v reaches 1 and the share of the grains
   above it, and the warnings they call for. Above z_kn the share comes from integral eta below it (noted by
   the shot); in an analytic tail (eta T* = eta_c T_c (1 + s u)^(-1/s), or exp(-u)) the grains above the
   crossing are exactly K Z with K = sqrt(pi)/24, since the mass above a height is p*. The state at z_m* comes
   from the profile, the tail, or the state the final shot noted at the previous shot's z_m* carried to z_m*
   by one Taylor step (both logarithms moved by at most 1e-2: good to ~1e-4); else one more shot notes it. */
static void vb__regime(vb__drive *D, vb_result *r)
{
    const vb_model *m = &D->m;
    const vb_shot *fin = &D->sol.fin;
    const double K = VB__SQRTPI / 24.0, M0 = fin->y_end[VB_M0];
    double z_c = 0.0, eta_c = 0.0, T_c = 1.0, s = 0.0, Z = 1.0, eta = 0.0, T = 0.0, above = 0.0, p_end = 0.0;
    vb_shot again;
    int tail = vb__shot_tail(m, fin, &z_c, &eta_c, &T_c, &s, &Z, &p_end);
    r->kn_v_base = vb_knudsen_v(r->eta0, r->T0);
    r->kn_r_base = vb_knudsen_r(r->eta0, m->p.R);
    r->mfp_base = vb_mean_free_path(r->eta0);
    r->z_kn = -1.0;
    if (r->eta0 * r->T0 <= K) {
        r->z_kn = 0.0;
        above = M0;
    } else if (fin->kn_z >= 0.0) {
        r->z_kn = fin->kn_z;
        above = M0 - fin->kn_M0;
    } else if (tail) {
        double q = eta_c * T_c / K; /* eta T* / K at the tail's start */
        if (q <= 1.0) {
            r->z_kn = z_c;
            above = (eta_c * T_c - p_end) * Z;
        } else if (K > p_end) { /* (a tail under a lid may end before Kn_v reaches 1: then none above) */
            r->z_kn = z_c + T_c * (s > 0.0 ? expm1(s * log(q)) / s : log(q));
            above = (K - p_end) * Z;
        }
    }
    r->collisionless_share = vb__max(0.0, vb__min(1.0, above / M0));
    /* the state at z_m* */
    if (D->prof && D->prof->valid && vb_profile_eval(D->prof, r->zm, &eta, &T) == VB_OK) {
    } else if (tail && r->zm >= z_c) {
        vb__tail_at(eta_c, T_c, s, (r->zm - z_c) / T_c, &eta, &T);
    } else {
        int k;
        for (k = 0; k < 2 && !(T > 0.0); ++k) {
            if (fin->watch_z > 0.0) {
                vb_eos_terms et = vb__eos_terms(m->p.eos, fin->watch_y[0]);
                double dz = r->zm - fin->watch_z, Tw = fin->watch_y[1], dTw = fin->watch_y[2];
                double dlneta = -(et.psi + et.phi * dTw) / Tw * dz, dlnT = dTw / Tw * dz;
                if (fabs(dlneta) <= 1e-2 && fabs(dlnT) <= 1e-2) {
                    eta = fin->watch_y[0] * exp(dlneta);
                    T = Tw * exp(dlnT);
                    break;
                }
            }
            if (k == 0) { /* no watched state near z_m*: a shot of the solution that watches z_m* itself */
                D->S.z_watch = r->zm;
                vb__solver_shot(&D->S, m->p.rtol, fin->eta0, fin->T0, &again, NULL);
                fin = &again;
            }
        }
    }
    if (T > 0.0 && eta > 0.0) {
        r->kn_v_zm = vb_knudsen_v(eta, T);
        r->kn_r_zm = vb_knudsen_r(eta, m->p.R);
    }
    /* vertically: half the grains above z_kn (a Knudsen top already treats that part as ballistic, so there
       only a base that is collisionless itself, or a top that leaves no hydrodynamic layer at all);
       radially: even the densest layer's grains cross the cell between collisions (Kn_r(eta_max) >= 1),
       which no top of the model describes (docs/model.md section 11.3) */
    if ((m->p.top == VB_TOP_HYDRO ? r->collisionless_share >= VB_KNUDSEN_SHARE
                                  : r->kn_v_base >= 1.0 || (fin->has_zc && fin->zc <= 0.0)) ||
        vb_knudsen_r(r->eta_max, m->p.R) >= 1.0)
        r->warnings |= VB_WARN_KNUDSEN;
    if (r->eta_max >= VB_DENSE_ETA) r->warnings |= VB_WARN_DENSE_LAYER;
}

/* err_zm, err_Tm in rtol of the value (docs/solving.md section 5). With the root's lever known: the
   integration error alone, and the root error from the final residual. Without it: both, the root's part
   as the last Newton change scaled by the step still remaining, and a base no lower than the largest
   error measured that way. */
#define VB__ERR_BASE 1.5            /* the integration error at rtol <= 1e-6, either integrator */
#define VB__ERR_BASE_DOP853 1.2     /* ... DOP853's shots (rtol <= 3e-7, run at rtol / 4) */
#define VB__ERR_F_NOISE 0.3         /* ... and the residuals' own, carried by |G J^-1| to the bulk numbers */
#define VB__ERR_LEVER_SAFETY 1.5    /* the lever G J^-1 F from a cheap difference and a Broyden Jacobian */
#define VB__ERR_NO_LEVER_DOPRI5 4.0 /* no lever: integration and root error, DOPRI5 shots at rtol */
#define VB__ERR_NO_LEVER_DOP853 3.0 /* no lever: DOP853 shots at rtol/4 */

#define VB__ERR_NO_LEVER_GROWN 2.5 /* no lever, above rtol 1e-6: the lever's base, grown, at least 2.5 rtol */

/* How the integration error grows, in units of rtol: 1 where the shots are tolerance proportional, more
   above rtol 1e-6 as the step control leaves that regime, to a cap reached at 1e-4 (the share a random
   campaign needs, by tolerance: docs/solving.md section 5). */
static double vb__err_growth(double rtol)
{
    return rtol <= 1e-6 ? 1.0 : vb__min(pow(rtol / 1e-6, 0.4), 6.4);
}

/* The numerical error of z_m* and T_m* before the top's assessment. The root error is the final shot's
   residual F carried to the bulk numbers: the remaining Newton step -J^-1 F moves them by G times it, G =
   d(z_m*, T_m*)/d(ln eta0, ln T0*) from the polish's starting differences. It is exact to first order, so
   it also serves beds whose root is sensitive (|G J^-1| of 5 to 100 near a capacity), where a fixed
   multiple of rtol falls short or overshoots by as much. */
static void vb__error_estimate(const vb__drive *D, vb_result *r)
{
    const vb_model *m = &D->m;
    const vb__polish_out *sol = &D->sol;
    const double (*J)[2] = (const double(*)[2])sol->jac;
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0], F[2], base = vb__err_growth(m->p.rtol) * m->p.rtol;
    if (D->polished && sol->have_bulk_jac && fabs(det) > 0.0 && vb__finite(det) &&
        vb__polish_F(m, &sol->fin, F) == VB_OK) {
        const double (*G)[2] = (const double(*)[2])sol->bulk_jac;
        double step[2], lever[2][2], eb = vb__uses_dop853(m, m->p.rtol) ? VB__ERR_BASE_DOP853 : VB__ERR_BASE;
        int i;
        step[0] = (-F[0] * J[1][1] + F[1] * J[0][1]) / det; /* the remaining Newton step, -J^-1 F */
        step[1] = (-F[1] * J[0][0] + F[0] * J[1][0]) / det;
        for (i = 0; i < 2; ++i) { /* G J^-1: the bulk numbers' change per unit residual */
            lever[i][0] = (G[i][0] * J[1][1] - G[i][1] * J[1][0]) / det;
            lever[i][1] = (G[i][1] * J[0][0] - G[i][0] * J[0][1]) / det;
        }
        /* the shots' own error in F moves the root as a residual does: near a capacity (|G J^-1| of 50 and
           more) it is the largest term */
        r->err_zm = base * (eb * fabs(r->zm) + VB__ERR_F_NOISE * (fabs(lever[0][0]) + fabs(lever[0][1]))) +
                    VB__ERR_LEVER_SAFETY * fabs(G[0][0] * step[0] + G[0][1] * step[1]);
        r->err_Tm = base * (eb * fabs(r->Tm) + VB__ERR_F_NOISE * (fabs(lever[1][0]) + fabs(lever[1][1]))) +
                    VB__ERR_LEVER_SAFETY * fabs(G[1][0] * step[0] + G[1][1] * step[1]);
    } else {
        base = vb__max(base * VB__ERR_NO_LEVER_GROWN,
                       (sol->err_base > 0.0 ? sol->err_base
                                            : vb__uses_dop853(m, m->p.rtol) ? VB__ERR_NO_LEVER_DOP853 : VB__ERR_NO_LEVER_DOPRI5) *
                           m->p.rtol);
        r->err_zm = base * fabs(r->zm) + sol->root_scale * fabs(r->zm - sol->prev_zm);
        r->err_Tm = base * fabs(r->Tm) + sol->root_scale * fabs(r->Tm - sol->prev_Tm);
    }
}

/* A bed that is collisionless from the base up under the vertical Knudsen top whatever its temperature:
   a hydrodynamic base layer would carry p0 = eta0 T0* Z > sqrt(pi)/24, more than the whole weight
   N/(6 R*^2) of an open cell. With elastic walls nothing dissipates in that atmosphere, so, as when
   e = e_w = 1, it is isothermal at T_crit, or (no T_crit) has no steady state (model.md section 4.5). */
static int vb__atmosphere_without_loss(const vb__drive *D)
{
    const vb_model *m = &D->m;
    return m->p.top == VB_TOP_KNUDSEN_V && !m->p.lid && vb__wall_lossless(m) &&
           m->p.N / (6.0 * m->p.R * m->p.R) < VB__SQRTPI / 24.0;
}

/* Sensitivities by the implicit-function theorem. At the solution F(x, p) = 0 with x = (ln eta0, ln T0*), so
   dx/dp = -J^-1 dF/dp, and the bulk numbers y = (z_m*, T_m*) move by dy/dp = G dx/dp + dy/dp|x, with J the
   Jacobian of F and G = dy/dx. Every derivative is a central difference of full-tolerance shots (two per
   column of J and G, two per parameter; N enters only F's number condition, dF/d N = (0, -1/N), no shot):
   the polish's own J and G are Broyden's, good for Newton but off by several per cent, and one-sided
   differences leave errors of sqrt(rtol) times the curvature, several times more than that on dense beds.
   The step h = rtol^(1/3) of the parameter's scale (V*, R*, 1 - e for a restitution, which acts through
   1 - e^2; 1 for ln eta0, ln T0*) balances the shots' noise (rtol/h) against the difference's own error
   (h^2): both are rtol^(2/3) of the derivative. The error stated is that noise plus the truncation seen in
   the one-sided differences: their spread is h f'' and the central one's error h^2 f'''/6, about
   spread^2 / |f'| where the curvature keeps its scale. A restitution next to 1 is differenced below it
   (one-sided, second order: from f(-h) and f(-2h)). */
VB_API int vb_param_mask_parse(const char *text)
{
    int bits = 0;
    if (!text) return -1;
    if (strcmp(text, "all") == 0) return VB_SENS_ALL;
    for (;;) {
        char word[16];
        size_t n;
        int k;
        while (*text == ' ') ++text;
        n = strcspn(text, ",");
        while (n > 0 && text[n - 1] == ' ') --n;
        if (n == 0 || n >= sizeof word) return -1; /* an empty word: ",", "V,", "" */
        memcpy(word, text, n);
        word[n] = 0;
        if ((k = vb_choice_parse(VB_CHOICE_PARAM, word)) < 0) return -1;
        bits |= 1 << k;
        text += strcspn(text, ",");
        if (!*text) return bits;
        ++text; /* past the comma */
    }
}

VB_API double *vb_param_field(vb_params *p, int k)
{
    if (!p) return NULL;
    switch (k) {
    case VB_PARAM_V: return &p->V;
    case VB_PARAM_N: return &p->N;
    case VB_PARAM_R: return &p->R;
    case VB_PARAM_E: return &p->e;
    case VB_PARAM_EW: return &p->e_w;
    case VB_PARAM_EB: return &p->e_b;
    default: return NULL;
    }
}

/* F and y of one shot of the bed q at (eta0, T0): v[0..1] = F, v[2..3] = (z_m*, T_m*). */
static int vb__sens_shot(vb__drive *D, const vb_params *q, double eta0, double T0, double v[4])
{
    vb_model mq;
    vb_shot sh;
    if (vb__out_of_work(&D->S) || vb_model_init(&mq, q) != VB_OK) return 0; /* the solve's caps hold here too */
    vb__shoot_watch(&mq, mq.p.rtol, 0.0, eta0, T0, &sh, NULL);
    vb__count_shot(&D->S, &sh);
    if (sh.outcome != VB_SHOT_REACHED_TOP || vb__polish_F(&mq, &sh, v) != VB_OK) return 0;
    v[2] = sh.y_end[VB_M1] / sh.y_end[VB_M0];
    v[3] = sh.y_end[VB_M2] / sh.y_end[VB_M0];
    return vb__finite(v[2]) && vb__finite(v[3]);
}

/* The derivative d[4] of v along one direction, k = -1, -2: ln eta0, ln T0*; k >= 0: the parameter k, at
   the step h; and err[4], each difference's error: the noise rtol/h of its value's scale plus gap^2/|d|
   (the one-sided differences' gap is h |f''|, the central difference's error h^2 |f'''|/6, about gap^2/|f'|
   while the curvature keeps its scale). Central, or below a restitution next to 1 the second-order
   difference from f(-h), f(-2h). A step whose shots fail is quartered; one whose truncation outweighs its
   noise is shrunk to balance them (dense beds curve sharply), while that lowers the error. */
static int vb__sens_column(vb__drive *D, int k, const double v0[4], double h, double d[4], double err[4])
{
    const vb_params *p = &D->m.p;
    int attempt, ok = 0, failed = 0;
    for (attempt = 0; attempt < 2 + failed && failed < 3; ++attempt) {
        double vp[4] = {0.0, 0.0, 0.0, 0.0}, vm[4] = {0.0, 0.0, 0.0, 0.0}, s[2], dd[4], ee[4], worst = 0.0;
        int i, j, below = k >= VB_PARAM_E && *vb_param_field((vb_params *)p, k) + h > 1.0, shot_ok = 1;
        for (j = 0; j < 2 && shot_ok; ++j) {
            vb_params q = *p;
            double eta0 = D->sol.fin.eta0, T0 = D->sol.fin.T0;
            s[j] = below ? -(j + 1) * h : (j ? -h : h);
            q.sensitivity = 0;
            if (k == -1) eta0 *= exp(s[j]);
            else if (k == -2) T0 *= exp(s[j]);
            else {
                *vb_param_field(&q, k) += s[j];
                s[j] = *vb_param_field(&q, k) - *vb_param_field((vb_params *)p, k); /* the step as represented */
                if (k == VB_PARAM_EW && D->elid_follows_ew) q.e_lid = q.e_w; /* the lid is the wall's material */
            }
            shot_ok = vb__sens_shot(D, &q, eta0, T0, j ? vm : vp);
        }
        if (!shot_ok) {
            if (ok) break; /* keep the step that worked */
            h *= 0.25;
            ++failed;
            continue;
        }
        for (i = 0; i < 4; ++i) {
            double fp = (vp[i] - v0[i]) / s[0], fm = (vm[i] - v0[i]) / s[1], gap = fabs(fp - fm);
            double noise = p->rtol * (i < 2 ? 1.0 : 1.0 + fabs(v0[i])) / h, trunc;
            dd[i] = below ? 2.0 * fp - fm : (vp[i] - vm[i]) / (s[0] - s[1]);
            trunc = fabs(dd[i]) > 0.0 ? gap * gap / fabs(dd[i]) : gap;
            ee[i] = noise + trunc;
            if (!vb__finite(dd[i]) || !vb__finite(ee[i])) return ok;
            if (trunc > noise && trunc / noise > worst) worst = trunc / noise;
        }
        if (ok && ee[0] + ee[1] + ee[2] + ee[3] > err[0] + err[1] + err[2] + err[3]) break; /* no better */
        memcpy(d, dd, sizeof dd);
        memcpy(err, ee, sizeof ee);
        ok = 1;
        if (worst <= 2.0) break;
        h *= vb__max(pow(worst, -1.0 / 3.0), 0.1); /* noise ~ 1/h, truncation ~ h^2: balanced */
    }
    return ok;
}

#define VB__SENS_SAFETY 1.5 /* on the error: docs/solving.md measures the stated against the true error */

static void vb__sensitivities(vb__drive *D, vb_result *r)
{
    const vb_model *m = &D->m;
    double v0[4], cx[2][4], ex[2][4], J[2][2], G[2][2], lev[2][2], det;
    double h = cbrt(vb__max(m->p.rtol, 1e-14));
    int k, i, j;
    if (!m->p.sensitivity || !D->polished || vb__polish_F(m, &D->sol.fin, v0) != VB_OK) return;
    v0[2] = r->zm;
    v0[3] = r->Tm;
    for (j = 0; j < 2; ++j)
        if (!vb__sens_column(D, -1 - j, v0, h, cx[j], ex[j])) return;
    for (j = 0; j < 2; ++j)
        for (i = 0; i < 2; ++i) {
            J[i][j] = cx[j][i];
            G[i][j] = cx[j][2 + i];
        }
    det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(fabs(det) > 0.0) || !vb__finite(det)) return;
    for (i = 0; i < 2; ++i) { /* G J^-1: how an error in F's derivatives reaches y's */
        lev[i][0] = (G[i][0] * J[1][1] - G[i][1] * J[1][0]) / det;
        lev[i][1] = (G[i][1] * J[0][0] - G[i][0] * J[0][1]) / det;
    }
    for (k = 0; k < VB_PARAM_COUNT; ++k) {
        double c[4] = {0.0, 0.0, 0.0, 0.0}, ec[4] = {0.0, 0.0, 0.0, 0.0}, dx[2], tot[2], err[2];
        if (!(m->p.sensitivity & (1 << k))) continue;
        if (k == VB_PARAM_N) {
            c[1] = -1.0 / m->p.N; /* exact */
        } else {
            double v = *vb_param_field((vb_params *)&m->p, k);
            double scale = k == VB_PARAM_V || k == VB_PARAM_R ? v : vb__max(1.0 - v, 0.01);
            if (k == VB_PARAM_EB && vb__input_table_kind(m->p.input) >= 0) continue; /* its table is for one e_b */
            if (!vb__sens_column(D, k, v0, h * scale, c, ec)) continue;
        }
        dx[0] = -(c[0] * J[1][1] - c[1] * J[0][1]) / det;
        dx[1] = -(c[1] * J[0][0] - c[0] * J[1][0]) / det;
        for (i = 0; i < 2; ++i) {
            /* each difference's error carried through the theorem: dF/dp's by G J^-1, J's columns' by
               G J^-1 times dx, G's columns' by dx, dy/dp|x's as it is */
            double e = ec[2 + i];
            int a;
            tot[i] = G[i][0] * dx[0] + G[i][1] * dx[1] + c[2 + i];
            for (a = 0; a < 2; ++a)
                e += fabs(lev[i][a]) * ec[a] + (fabs(lev[i][0]) + fabs(lev[i][1])) * (ex[a][0] + ex[a][1]) * fabs(dx[a]) +
                     ex[a][2 + i] * fabs(dx[a]);
            err[i] = VB__SENS_SAFETY * e;
        }
        if (!vb__finite(tot[0]) || !vb__finite(tot[1]) || !vb__finite(err[0]) || !vb__finite(err[1])) continue;
        r->sens_eta0[k] = r->eta0 * dx[0];
        r->sens_T0[k] = r->T0 * dx[1];
        r->sens_zm[k] = tot[0];
        r->sens_Tm[k] = tot[1];
        r->err_sens_zm[k] = err[0];
        r->err_sens_Tm[k] = err[1];
        r->sens_mask |= 1 << k;
    }
}

/* A fold whose base layer is in the dense range (eta0 >= VB_DENSE_ETA) lies where the wall factor's pole bends
   the curve of solutions sharply, and a second branch of roots runs close by: its refinement can settle just
   past the top. Before a refusal of an N within a per cent of it, the flux roots at base packings a few 1e-4
   either side of the fold are
   solved at full tolerance; where one holds more grains, that is the capacity seen, and the gap is added to
   its error (a capacity is the bed's, not the question's). */
static void vb__fold_probe(vb__drive *D)
{
    static const double offsets[] = {-1e-3, -3e-4, -1e-4, 1e-4, 3e-4, 1e-3};
    vb__solver *S = &D->S;
    const vb__phase ph = vb__phase_full(D->m.p.rtol);
    const vb__phase *prev;
    double best = D->N_max, at_eta0 = D->fold_eta0, at_T0 = D->fold_T0;
    int i;
    /* a bed a per cent beyond the fold is refused whatever the probes find (such folds were found off by up to
       0.2 %): they are for the N next to it */
    if (!(D->fold_eta0 >= VB_DENSE_ETA) || D->N_max_kind != VB_CAPACITY_FOLD || !(D->m.p.N < 1.01 * D->N_max)) return;
    prev = vb__phase_enter(S, &ph);
    for (i = 0; i < (int)(sizeof offsets / sizeof offsets[0]); ++i) {
        double eta0 = D->fold_eta0 * (1.0 + offsets[i]), N;
        if (!(eta0 < VB__ETA_COLLAPSE) || vb__out_of_work(S)) continue;
        S->eta0 = eta0;
        S->T_guess = D->fold_T0;
        if (vb__solve_inner(S) != VB_OK) continue;
        N = vb__shot_N(&D->m, &S->root_shot);
        if (N > best) {
            best = N;
            at_eta0 = eta0;
            at_T0 = S->root_shot.T0;
        }
    }
    vb__phase_leave(S, prev);
    if (best > D->N_max) {
        D->err_N_max += best - D->N_max;
        D->N_max = best;
        D->fold_eta0 = at_eta0;
        D->fold_T0 = at_T0;
    }
}

/* The one place that writes the result: the solution validated (N held, the profile complete), its error
   estimate, the top's assessment, the other solution if asked for; on failure the status, the counters and
   a capacity if one was found, nothing else, and a profile that does not evaluate. */
/* A capacity is the fold's N in the model with its top: where an open cell's dilute tail has no limit at the
   fold (Brey's and Garzo-Dufty's tails at e below about 0.7), the capacity moves with the tolerance by more than
   its error (seen: 6063, 6050 and 6034 grains at rtol 1e-8, 1e-10, 1e-12); one shot at the fold says so, as
   top_unconverged, on the refusal too. */
static void vb__fold_top(vb__drive *D, vb_result *r)
{
    const vb_model *m = &D->m;
    vb_shot sh;
    if (m->p.z_top != VB_ZTOP_OPEN || m->p.lid || m->p.top != VB_TOP_HYDRO || !(D->fold_eta0 > 0.0)) return;
    vb__solver_shot(&D->S, m->p.rtol, D->fold_eta0, D->fold_T0, &sh, NULL);
    if (sh.outcome == VB_SHOT_REACHED_TOP && sh.open_tail &&
        !vb__open_tail(m, sh.z_end, sh.y_end, vb__tail_sigma(m, sh.y_end)).converged)
        r->warnings |= VB_WARN_TOP_UNCONVERGED;
}

/* The solutions' tangent in V* at r (vb_result.tangent_V, curvature_V, cubic_V, V_before): the polynomial in
   ln V* through this solution (at l) and the path's nodes before it, in Newton's divided differences. The
   guess carries its own: nodes l0 = ln guess_V, l1, l2 (guess_V_before), slope t0 and differences c2, c3,
   from which its first divided difference s0 = f[l0, l1] = t0 - c2 (l0 - l1) - c3 (l0 - l1)(l0 - l2). With s =
   f[l, l0] the secant from the guess to this solution (both ends moved by their remaining Newton steps, so
   that the solutions' residuals do not enter it): f[l, l0, l1] = (s - s0)/(l - l1), f[l, l0, l1, l2] =
   (f[l, l0, l1] - c2)/(l - l2), and the slope at l = s + f[l, l0, l1] (l - l0) + f[l, l0, l1, l2] (l - l0)
   (l - l1); the nodes move on to l0, l1. With V* among the sensitivities the slope at l is exact (a double
   node: f[l, l] = t, f[l, l, l0] = (t - s)/(l - l0)). Without a guess's tangent: the secant alone (good to its
   change times the curvature); a change below VB__SECANT_MIN (the shots' noise): the guess's own. */
static void vb__tangent(const vb__drive *D, vb_result *r)
{
    const vb_params *p = &D->m.p;
    double t[2] = {0.0, 0.0}, c2[2] = {0.0, 0.0}, c3[2] = {0.0, 0.0}, Vb[2] = {0.0, 0.0}, dl = 0.0, s[2], l = log(p->V);
    int k, warm = p->guess_eta0 > 0.0 && p->guess_T0 > 0.0 && p->guess_V > 0.0 && vb__finite(p->guess_V);
    if (warm) {
        double d[2]; /* both ends with their remaining Newton steps, as vb_params_warm_start moved the guess */
        vb__remaining_step(r, d);
        dl = log(p->V / p->guess_V);
        s[0] = (log(r->eta0 / p->guess_eta0) + d[0]) / dl;
        s[1] = (log(r->T0 / p->guess_T0) + d[1]) / dl;
    }
    if (r->sens_mask & (1 << VB_PARAM_V)) {
        t[0] = r->sens_eta0[VB_PARAM_V] * p->V / r->eta0;
        t[1] = r->sens_T0[VB_PARAM_V] * p->V / r->T0;
        Vb[0] = p->V; /* a double node at V*: the slope there is exact */
        if (warm && fabs(dl) >= VB__SECANT_MIN && fabs(dl) <= VB__TANGENT_SPAN) {
            for (k = 0; k < 2; ++k) c2[k] = (t[k] - s[k]) / dl;
            Vb[1] = p->guess_V;
        }
    } else if (warm && fabs(dl) >= VB__SECANT_MIN && fabs(dl) <= VB__TANGENT_SPAN) {
        double l0 = log(p->guess_V), l1 = 0.0, l2 = 0.0;
        int have1 = vb__slope_pair(p->guess_tangent) && vb__path_node(p->guess_V_before[0], &l1);
        int have2 = have1 && vb__slope_pair(p->guess_curvature) && vb__path_node(p->guess_V_before[1], &l2);
        int cubic0 = have2 && vb__slope_pair(p->guess_cubic);
        Vb[0] = p->guess_V;
        for (k = 0; k < 2; ++k) t[k] = s[k];
        if (have1 && fabs(l - l1) >= VB__SECANT_MIN && fabs(l - l1) <= 2.0 * VB__TANGENT_SPAN) {
            Vb[1] = p->guess_V_before[0];
            for (k = 0; k < 2; ++k) {
                double s0 = p->guess_tangent[k] - (have2 ? p->guess_curvature[k] * (l0 - l1) : 0.0) -
                            (cubic0 ? p->guess_cubic[k] * (l0 - l1) * (l0 - l2) : 0.0);
                c2[k] = (s[k] - s0) / (l - l1);
                if (have2 && fabs(l - l2) >= VB__SECANT_MIN && fabs(l - l2) <= 3.0 * VB__TANGENT_SPAN)
                    c3[k] = (c2[k] - p->guess_curvature[k]) / (l - l2);
                t[k] = s[k] + c2[k] * dl + c3[k] * dl * (l - l1);
            }
        }
    } else if (warm && fabs(dl) < VB__SECANT_MIN) {
        memcpy(t, p->guess_tangent, sizeof t);
        memcpy(c2, p->guess_curvature, sizeof c2);
        memcpy(c3, p->guess_cubic, sizeof c3);
        memcpy(Vb, p->guess_V_before, sizeof Vb);
    }
    if (!(vb__finite(t[0]) && vb__finite(t[1]) && fabs(t[0]) <= VB__TANGENT_MAX && fabs(t[1]) <= VB__TANGENT_MAX)) {
        memset(t, 0, sizeof t);
        memset(c2, 0, sizeof c2);
        memset(Vb, 0, sizeof Vb);
    }
    if (!(vb__finite(c2[0]) && vb__finite(c2[1]) && fabs(c2[0]) <= VB__TANGENT_MAX && fabs(c2[1]) <= VB__TANGENT_MAX)) {
        memset(c2, 0, sizeof c2);
        Vb[1] = 0.0;
    }
    if (!(c2[0] != 0.0 || c2[1] != 0.0) ||
        !(vb__finite(c3[0]) && vb__finite(c3[1]) && fabs(c3[0]) <= VB__TANGENT_MAX && fabs(c3[1]) <= VB__TANGENT_MAX))
        memset(c3, 0, sizeof c3);
    memcpy(r->tangent_V, t, sizeof t);
    memcpy(r->curvature_V, c2, sizeof c2);
    memcpy(r->cubic_V, c3, sizeof c3);
    memcpy(r->V_before, Vb, sizeof Vb);
}

static int vb__finish(vb__drive *D, int st, vb_result *r)
{
    const vb_model *m = &D->m;
    vb__solver *S = &D->S;
    vb_profile *prof = D->prof;
    memset(r, 0, sizeof *r);
    if (st == VB_OK && !vb__holds_N(m, &D->sol.fin)) st = VB_ERR_NO_CONVERGENCE;
    if (st == VB_OK && prof && prof->needed > prof->capacity) st = VB_ERR_PROFILE_CAPACITY;
    if (st == VB_OK) {
        const vb_shot *fin = &D->sol.fin;
        vb__fill_result(m, fin, r);
        /* a bed that dissipates nothing passes its base's flux to the top unchanged: J_top/J0 is 1 however well
           T_crit is met; its residual is the flux itself, as where J0 is exactly 0 */
        if (D->iso || vb__atmosphere_without_loss(D)) r->flux_residual = fin->J_end;
        if (D->polished) memcpy(r->jac, D->sol.jac, sizeof r->jac);
        r->branch = D->branch;
        vb__error_estimate(D, r);
        vb__assess_top(S, fin, D->iso, r);
        vb__regime(D, r);
        vb__sensitivities(D, r);
        r->V = m->p.V;
        vb__tangent(D, r);
        if (!D->have_second && !D->searched_other && !D->iso &&
            (m->p.second_check == VB_SECOND_ALWAYS || m->p.branch == VB_BRANCH_DENSE)) {
            vb__polish_out other;
            if (vb__strategy_other(D, NULL, &other) == VB_OK && vb__holds_N(m, &other.fin)) {
                D->second = other.fin;
                D->have_second = 1;
            }
        }
        r->second_possible = !D->searched_other && m->p.second_check == VB_SECOND_AUTO && vb__second_possible(D);
        if (D->have_second && m->p.second_check != VB_SECOND_NEVER) {
            const vb_shot *s2 = &D->second;
            r->second_solution = 1;
            r->second_eta0 = s2->eta0;
            r->second_T0 = s2->T0;
            r->second_zm = s2->y_end[VB_M1] / s2->y_end[VB_M0];
            r->second_Tm = s2->y_end[VB_M2] / s2->y_end[VB_M0];
            r->second_eta_max = s2->eta_max;
        }
    }
    st = vb__public_status(st);
    if (st == VB_ERR_TOO_DENSE && D->have_fold && D->probe_folds) vb__fold_probe(D);
    /* a refusal names a capacity below the N it refuses, by more than its error: a search that found the fold
       above N, or within its error of N, and still no solution has not shown the bed too dense (docs/solving.md
       section 4) */
    if (st == VB_ERR_TOO_DENSE && D->have_fold && D->N_max_kind == VB_CAPACITY_FOLD &&
        !(D->N_max + D->err_N_max < m->p.N))
        st = VB_ERR_NO_CONVERGENCE;
    /* nor is a bed too dense without a capacity to show for it (a fold or the content bound): a search that
       only lost its inner roots has failed, and says so */
    if (st == VB_ERR_TOO_DENSE && !(D->have_fold && D->N_max > 0.0)) st = VB_ERR_NO_CONVERGENCE;
    /* a search that spent its work within a capacity's error of it has met the edge, not a slow bed: the
       capacity is named (the message says a solve can fail there) */
    if (st == VB_ERR_WORK_LIMIT && D->have_fold && D->N_max > 0.0 && D->N_max_kind == VB_CAPACITY_FOLD &&
        fabs(m->p.N - D->N_max) <= D->err_N_max)
        st = VB_ERR_NO_CONVERGENCE;
    /* nor one whose curve of solutions was seen to hold N */
    if (st == VB_ERR_TOO_DENSE && D->target_passed) st = VB_ERR_NO_CONVERGENCE;
    if (D->have_fold && D->N_max > 0.0 && (st == VB_OK || st == VB_ERR_TOO_DENSE || st == VB_ERR_NO_CONVERGENCE)) {
        r->N_max = D->N_max;
        r->err_N_max = D->err_N_max;
        r->fold_eta0 = D->fold_eta0;
        r->fold_T0 = D->fold_T0;
        r->N_max_kind = D->N_max_kind;
        if (st != VB_OK && D->N_max_kind == VB_CAPACITY_FOLD) vb__fold_top(D, r);
    }
    r->work = S->work;
    r->n_outer = S->n_outer;
    r->fail_z = st == VB_OK ? 0.0 : S->fail_z;
    r->status = st;
    if (st != VB_OK) vb__profile_clear(prof);
    return st;
}

/* Solve the bed: the strategies in order, then vb__finish. */

/* vb_solve with its work held to max_shots shots and max_rhs right-hand sides (vb_solve_target's solves
   share one budget). */
static int vb__solve_capped(const vb_params *p, vb_result *r, vb_profile *prof, long max_shots, long max_rhs,
                            int probe_folds)
{
    vb__drive D;
    vb_result local;
    double jump_eta0 = 0.0, jump_T0 = 0.0;
    int st;
    if (!r) r = &local;
    memset(&D, 0, sizeof D);
    vb__profile_clear(prof);
    D.prof = prof;
    D.probe_folds = probe_folds;
    D.elid_follows_ew = p && p->e_lid == 0.0;
    st = vb_model_init(&D.m, p);
    if (st != VB_OK) {
        memset(r, 0, sizeof *r);
        r->status = st;
        return st;
    }
    D.S.m = &D.m;
    D.S.max_shots = max_shots;
    D.S.max_rhs = max_rhs;
    /* a warm start's z_m*: its first shot notes the state there for the regime diagnostics */
    if (D.m.p.guess_zm > 0.0 && vb__finite(D.m.p.guess_zm) && D.m.p.guess_eta0 > 0.0) D.S.z_watch = D.m.p.guess_zm;
    D.S.T_crit = vb__critical_temperature(&D.m);
    D.iso = D.m.gg_coeff == 0.0 && vb__wall_lossless(&D.m) && !D.m.lid_dissipates; /* nothing dissipates anywhere */
    if (D.iso || vb__atmosphere_without_loss(&D)) {
        st = vb__strategy_isothermal(&D);
    } else if (vb__exceeds_bound(&D)) {
        st = VB_ERR_TOO_DENSE; /* the capacity is at most the bound: reported as N_max with that as its error */
        D.N_max = D.err_N_max = vb__content_bound(&D);
        D.have_fold = D.N_max > 0.0;
        D.N_max_kind = VB_CAPACITY_BOUND;
    } else {
        st = vb__strategy_warm(&D);
        if (st != VB_OK && st != VB_ERR_WORK_LIMIT) st = vb__strategy_guess(&D);
        if (st != VB_OK && st != VB_ERR_WORK_LIMIT) st = vb__strategy_coarse(&D, &jump_eta0, &jump_T0);
        if (st != VB_OK && st != VB_ERR_WORK_LIMIT) st = vb__strategy_climb(&D);
        /* the nested search is the net for what curve following does not reach; where following reached N and
           lost it next to the fold, a nested search at fixed eta0 is lost there too (docs/solving.md) */
        if (st != VB_OK && st != VB_ERR_WORK_LIMIT && st != VB_ERR_TOO_DENSE && !D.target_passed)
            st = vb__strategy_nested(&D, jump_eta0, jump_T0);
        if (st == VB_OK) st = vb__strategy_branch(&D);
    }
    return vb__finish(&D, st, r);
}

VB_API int vb_solve(const vb_params *p, vb_result *r, vb_profile *prof)
{
    return vb__solve_capped(p, r, prof, VB_MAX_SHOTS, VB_MAX_RHS, 1);
}

/* ------------------------------------------------------------------------------------------------
   Sweeps and scaling laws (section 6)
   ------------------------------------------------------------------------------------------------ */
/* The factors that carry a solution from V* to ratio V*: T0* ~ V*^1.75, eta0* ~ V*^-1.3, the typical scaling
   of the paper's table 2, so a warm start begins near the new bed. */
static void vb__warm_scale_V(double ratio, double *sc_eta, double *sc_T)
{
    *sc_T = pow(ratio, 1.75);
    *sc_eta = pow(ratio, -1.3);
}

/* p warm-started from the neighbour nb, scaled towards the new bed; eta0* kept below 0.24 (a guess beyond
   the dense end's solutions collapses before the shooting can move it). */
static void vb__warm_from(vb_params *p, const vb_result *nb, double sc_eta, double sc_T)
{
    vb_params_warm_start(p, nb);
    p->guess_T0 *= sc_T;
    p->guess_eta0 = vb__min(p->guess_eta0 * sc_eta, 0.24);
    p->guess_V = 0.0; /* already carried to the new bed: its tangent is not followed a second time */
}

VB_API int vb_sweep_point(const vb_params *base, const double *N, const double *V, int nV, int i, int j,
                          vb_result *grid)
{
    vb_params p;
    const vb_result *left, *left2, *up, *diag, *nb = NULL;
    double sc_eta = 1.0, sc_T = 1.0;
    if (!base || !N || !V || !grid || nV < 1 || i < 0 || j < 0 || j >= nV) return VB_ERR_INVALID_ARGUMENT;
    p = *base;
    p.N = N[i];
    p.V = V[j];
    left = j > 0 && grid[i * nV + j - 1].status == VB_OK ? &grid[i * nV + j - 1] : NULL;
    left2 = j > 1 && grid[i * nV + j - 2].status == VB_OK ? &grid[i * nV + j - 2] : NULL;
    up = i > 0 && grid[(i - 1) * nV + j].status == VB_OK ? &grid[(i - 1) * nV + j] : NULL;
    diag = i > 0 && j > 0 && grid[(i - 1) * nV + j - 1].status == VB_OK ? &grid[(i - 1) * nV + j - 1] : NULL;
    if (left && up && diag) {
        /* the parallelogram rule in ln eta0, ln T0: left + up - diagonal, exact for a surface that is linear
           in each direction; the left neighbour's Jacobian */
        nb = left;
        sc_eta = up->eta0 / diag->eta0;
        sc_T = up->T0 / diag->T0;
    } else if (left && left2 && V[j - 1] != V[j - 2]) {
        /* the secant through the two previous beds of the row, in ln V* */
        double s = log(V[j] / V[j - 1]) / log(V[j - 1] / V[j - 2]);
        nb = left;
        sc_eta = pow(left->eta0 / left2->eta0, s);
        sc_T = pow(left->T0 / left2->T0, s);
    } else if (left) {
        nb = left;
        vb__warm_scale_V(V[j] / V[j - 1], &sc_eta, &sc_T);
    } else if (up) {
        nb = up;
        sc_eta = N[i] / N[i - 1]; /* more grains: a denser, cooler base, eta0 ~ N, T0 ~ N^-1/2 */
        sc_T = pow(N[i] / N[i - 1], -0.5);
    }
    if (nb) vb__warm_from(&p, nb, sc_eta, sc_T);
    return vb_solve(&p, &grid[i * nV + j], NULL);
}

VB_API int vb_sweep(const vb_params *base, const double *N, int nN, const double *V, int nV, vb_result *out)
{
    int i, j, first = VB_OK;
    if (!base || !N || !V || !out || nN < 1 || nV < 1) return VB_ERR_INVALID_ARGUMENT;
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            int st = vb_sweep_point(base, N, V, nV, i, j, out);
            if (st != VB_OK && first == VB_OK) first = st;
        }
    return first;
}

/* ------------------------------------------------------------------------------------------------
   Embedding. Inverse problem: Brent on x = ln V* with residual ln(value(V*)/target). In ln V* both z_m* and T_m* are
   close to power laws (the paper's table 2: z_m* ~ V*^1.3, T_m* ~ V*^2), so the residual is nearly linear
   there and Brent converges in a few solves; it is also bounded away from the singular V* -> 0.
   ------------------------------------------------------------------------------------------------ */
#define VB__TARGET_MAX_ITER 200  /* Brent evaluations */
#define VB__TARGET_EDGE_TOL 1e-3 /* how closely (in ln V*) the fluidization edge is resolved before a target
                                    below it is out of reach (z_m* there varies by ~0.05 %) */
/* Warm starts only from beds with eta0 below this. Near the dense end (eta0 -> 1/4, V* ~ 0.24-0.3 for the
   default bed) the model has a second, denser solution close to the first, and a warm start from a
   neighbour can land on it; the inverse problem needs the branch on which z_m* rises with V*, which is the
   one vb_solve finds cold. Below 0.2 the two are far apart. */
#define VB__TARGET_WARM_ETA_MAX 0.2

typedef struct vb__target_ctx {
    vb_params q;          /* working copy: V and the warm start change with every solve */
    vb_target_kind what;
    double ln_target;
    vb_result last;       /* the last successful solve (warm start, and the answer if Brent ends on it) */
    double last_x;
    int have_last;
    vb_counts work; /* totals over all solves */
    int exhausted;  /* the search's budget is spent: a failure then says nothing about the bed */
    vb_second_check second_check;             /* the caller's: applied to the answer alone */
} vb__target_ctx;

/* A target search's solves share one budget of VB__TARGET_WORK times a solve's caps (the slowest searches
   measured, near a fluidization edge, took 6x one solve's budget before it was bounded: ~1 s). */
#define VB__TARGET_WORK 2.0

/* What the search has left for one more solve (0: nothing), in shots or right-hand sides. */
static long vb__target_left(double cap, long used)
{
    double left = VB__TARGET_WORK * cap - (double)used;
    return left <= 0.0 ? 0 : (long)vb__min(left, cap);
}

/* One solve at V* = exp(x), warm-started from the previous success; *f = ln(value/target). */
static int vb__target_eval(vb__target_ctx *c, double x, double *f)
{
    vb_result r;
    double val;
    long shots, rhs;
    int st;
    memset(&r, 0, sizeof r);
    if (c->have_last) { /* the previous solution is the nearest known one: start the shooting there */
        double sc_eta, sc_T;
        vb__warm_scale_V(exp(x) / c->q.V, &sc_eta, &sc_T);
        vb__warm_from(&c->q, &c->last, sc_eta, sc_T);
    }
    c->q.V = exp(x);
    if (c->q.guess_eta0 >= VB__TARGET_WARM_ETA_MAX) c->q.guess_eta0 = c->q.guess_T0 = 0.0; /* cold */
    shots = vb__target_left((double)VB_MAX_SHOTS, c->work.n_shots);
    rhs = vb__target_left((double)VB_MAX_RHS, c->work.n_rhs);
    if (shots == 0 || rhs == 0) {
        c->exhausted = 1;
        return VB_ERR_WORK_LIMIT;
    }
    st = vb__solve_capped(&c->q, &r, NULL, shots, rhs, 0);
    vb__counts_add(&c->work, &r.work);
    if (st == VB_ERR_WORK_LIMIT && (shots < VB_MAX_SHOTS || rhs < VB_MAX_RHS)) c->exhausted = 1; /* the search's cap */
    if (st != VB_OK) return st;
    val = c->what == VB_TARGET_TM ? r.Tm : r.zm;
    if (!(val > 0.0) || val != val || val > DBL_MAX) return VB_ERR_NONFINITE;
    *f = log(val) - c->ln_target;
    c->last = r;
    c->last_x = x;
    c->have_last = 1;
    return VB_OK;
}

/* The second-solution search for the answer (c->last), as the caller's second_check asks: a warm solve
   there (it lands on the answer itself: same bed, same start) with the search on. */
static void vb__target_second(vb__target_ctx *c)
{
    vb_params q = c->q;
    vb_result r;
    long shots, rhs;
    if (c->second_check == VB_SECOND_NEVER || !c->have_last) return;
    q.V = exp(c->last_x);
    vb_params_warm_start(&q, &c->last);
    q.second_check = c->second_check;
    memset(&r, 0, sizeof r);
    shots = vb__target_left((double)VB_MAX_SHOTS, c->work.n_shots);
    rhs = vb__target_left((double)VB_MAX_RHS, c->work.n_rhs);
    if (shots == 0 || rhs == 0) return; /* no budget left: the answer stands without the search */
    if (vb__solve_capped(&q, &r, NULL, shots, rhs, 0) == VB_OK && fabs(r.eta0 / c->last.eta0 - 1.0) <= 1e-6) {
        c->last.second_solution = r.second_solution;
        c->last.second_eta0 = r.second_eta0;
        c->last.second_T0 = r.second_T0;
        c->last.second_zm = r.second_zm;
        c->last.second_Tm = r.second_Tm;
        c->last.second_eta_max = r.second_eta_max;
        c->last.second_possible = r.second_possible; /* the search's own solves ran without the check */
    }
    vb__counts_add(&c->work, &r.work);
}

static double vb__target_fn(void *user, double x, int *fail)
{
    double f = 0.0;
    int st = vb__target_eval((vb__target_ctx *)user, x, &f);
    if (st != VB_OK) {
        *fail = st;
        return 0.0;
    }
    return f;
}

/* The statuses by which vb_solve says that V* is below the fluidization edge (a solve that runs out of work
   there is one of the near-edge beds the model cannot settle: counted as below). */
static int vb__target_below_edge(const vb__target_ctx *c, int st)
{
    if (c->exhausted) return 0; /* the search's own budget ran out: no verdict on the bed */
    return st == VB_ERR_TOO_DENSE || st == VB_ERR_NOT_FLUIDIZED || st == VB_ERR_WORK_LIMIT;
}

/* The next step of the bracket search, |dx|: at most double the last one (a geometric expansion), and
   less when the secant through the last two points predicts the crossing nearer: 1.5 times the predicted
   distance plus 0.01, to land just beyond it: blind doubling towards a target near the fluidization edge
   would overshoot into beds that are too dense, the dearest solves there are. */
static double vb__target_step(double step, int have_prev, double x_prev, double f_prev, double x, double f)
{
    double s = 2.0 * step;
    if (have_prev && x != x_prev) {
        double slope = (f - f_prev) / (x - x_prev), pred;
        if (slope > 0.0 && slope <= DBL_MAX) {
            pred = 1.5 * fabs(f) / slope + 0.01;
            if (pred < s) s = pred;
        }
    }
    return s;
}

/* The bracket search's state: a below the target (or no fluidized bed there: EDGE), b above it. */
enum { VB__WALK_UP, VB__WALK_DOWN, VB__WALK_EDGE, VB__WALK_BRACKETED, VB__WALK_EXACT, VB__WALK_OUT_OF_REACH };
typedef struct vb__target_walk {
    double a, b, fa, fb; /* ln V* and value - target at the bracket's ends */
    double step;         /* the last step in ln V* */
    int phase;           /* VB__WALK_* */
} vb__target_walk;

/* The first solve, at x0, decides which way to walk. Below the edge already: climb until the bed
   fluidizes (none in the whole range: vb_solve's status says why). */
static int vb__target_first(vb__target_ctx *c, double x0, double x_max, vb__target_walk *w)
{
    double x = x0, f = 0.0;
    int st = vb__target_eval(c, x0, &f);
    if (vb__target_below_edge(c, st)) {
        while (vb__target_below_edge(c, st)) {
            w->a = x; /* the last V* without a fluidized bed */
            if (x >= x_max) return st;
            x = x + w->step > x_max ? x_max : x + w->step;
            w->step *= 2.0;
            st = vb__target_eval(c, x, &f);
        }
        if (st != VB_OK) return st;
        if (f > 0.0) { /* fluidized at x but already above the target: the edge decides */
            w->b = x;
            w->fb = f;
            w->phase = VB__WALK_EDGE;
            return VB_OK;
        }
    } else if (st != VB_OK) {
        return st;
    }
    if (f < 0.0) {
        w->a = x;
        w->fa = f;
        w->phase = VB__WALK_UP;
    } else if (f > 0.0) {
        w->b = x;
        w->fb = f;
        w->phase = VB__WALK_DOWN;
    } else {
        w->phase = VB__WALK_EXACT;
    }
    return VB_OK;
}

#define VB__TARGET_FAIL_STEP 1e-2 /* in ln V*: the reach ends where a step this short up from a solved bed fails */

/* Walk from the bracket's known end towards the target, each step vb__target_step: up from a (value below
   the target) towards x_end = x_max until the value exceeds it; down from b towards x_end = x_min until it
   falls below, or the bed stops fluidizing there (EDGE). */
static int vb__target_walk_to(vb__target_ctx *c, int up, double x_end, vb__target_walk *w)
{
    const int phase = up ? VB__WALK_UP : VB__WALK_DOWN;
    while (w->phase == phase) {
        double *x0 = up ? &w->a : &w->b, *f0 = up ? &w->fa : &w->fb, x, f = 0.0;
        int st;
        if (up ? *x0 >= x_end : *x0 <= x_end) {
            w->phase = VB__WALK_OUT_OF_REACH;
            break;
        }
        if (up) x = *x0 + w->step > x_end ? x_end : *x0 + w->step;
        else x = *x0 - w->step < x_end ? x_end : *x0 - w->step;
        st = vb__target_eval(c, x, &f);
        if (!up && vb__target_below_edge(c, st)) {
            w->a = x;
            w->phase = VB__WALK_EDGE;
        } else if (up && !c->exhausted && (st == VB_ERR_NO_CONVERGENCE || st == VB_ERR_WORK_LIMIT || st == VB_ERR_NONFINITE)) {
            /* a hot bed the model cannot settle (far into the Knudsen regime, e.g. V* 1e3 for the default
               bed): shorter steps towards it; where even a 1 % step fails, the reach ends at the last bed
               solved, which is the nearest reachable one */
            w->step *= 0.25;
            if (w->step < VB__TARGET_FAIL_STEP) w->phase = VB__WALK_OUT_OF_REACH;
        } else if (st != VB_OK) {
            return st;
        } else if (up ? f >= 0.0 : f <= 0.0) { /* past the target: the bracket's other end */
            *(up ? &w->b : &w->a) = x;
            *(up ? &w->fb : &w->fa) = f;
            w->phase = f != 0.0 ? VB__WALK_BRACKETED : VB__WALK_EXACT;
        } else {
            w->step = vb__target_step(w->step, 1, *x0, *f0, x, f);
            *x0 = x;
            *f0 = f;
        }
    }
    return VB_OK;
}

/* a: no fluidized bed, b: fluidized with value > target. The smallest value a fluidized bed has is at the
   edge (values increase with V*), so bisect towards it until a fluidized V* undershoots the target (a
   bracket), or the edge is resolved and the target is below every fluidized bed. Here a no_convergence
   also counts as beyond the edge: vb_solve gives it in thin bands at the edge (default bed: near
   V* = 0.2386-0.2389, where solves interleave ok / too_dense / no_convergence on a 1e-5 scale), which is
   also why the edge is resolved only to VB__TARGET_EDGE_TOL. */
static int vb__target_walk_edge(vb__target_ctx *c, vb__target_walk *w)
{
    while (w->phase == VB__WALK_EDGE) {
        double x, f = 0.0;
        int st;
        if (w->b - w->a <= VB__TARGET_EDGE_TOL) {
            w->phase = VB__WALK_OUT_OF_REACH;
            break;
        }
        x = 0.5 * (w->a + w->b);
        st = vb__target_eval(c, x, &f);
        if (vb__target_below_edge(c, st) || st == VB_ERR_NO_CONVERGENCE) {
            w->a = x;
        } else if (st != VB_OK) {
            return st;
        } else if (f > 0.0) {
            w->b = x;
            w->fb = f;
        } else {
            w->a = x;
            w->fa = f;
            w->phase = f < 0.0 ? VB__WALK_BRACKETED : VB__WALK_EXACT;
        }
    }
    return VB_OK;
}

/* The answer's parameters: p with the V* found and the solution as the next call's guess. */
static void vb__target_params(const vb_params *p, const vb__target_ctx *c, vb_params *out_params)
{
    *out_params = *p;
    out_params->V = exp(c->last_x);
    out_params->guess_eta0 = c->last.eta0;
    out_params->guess_T0 = c->last.T0;
}

VB_API int vb_solve_target(const vb_params *p, vb_target_kind what, double target, double V_guess,
                           vb_params *out_params, vb_result *out)
{
    vb__target_ctx c;
    vb__target_walk w;
    vb_root root;
    double x_min = log(VB_TARGET_V_MIN), x_max = log(VB_TARGET_V_MAX), x0, f = 0.0, xtol;
    int st;
    if (!out) return VB_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    memset(&c, 0, sizeof c);
    memset(&w, 0, sizeof w);
    if (!p || !out_params || (what != VB_TARGET_ZM && what != VB_TARGET_TM) || !vb__finite(target) ||
        !(target > 0.0) || !vb__finite(V_guess) || !(V_guess >= 0.0)) { /* bit-level first: see vb_params_problem */
        st = VB_ERR_INVALID_ARGUMENT;
        goto fail;
    }
    *out_params = *p;
    c.q = *p;
    c.q.V = 1.0; /* p->V is not an input: validate the rest */
    c.second_check = p->second_check;
    if (vb_params_problem(&c.q)) {
        st = VB_ERR_INVALID_ARGUMENT;
        goto fail;
    }
    c.what = what;
    c.ln_target = log(target);
    c.q.second_check = VB_SECOND_NEVER; /* the search's solves: only the answer is checked (at the end) */
    /* Brent's tolerance in ln V*: the solve's own relative accuracy (z_m*, T_m* are good to about rtol,
       and d ln z_m* / d ln V* is of order 1), so a tighter one would only chase the solver's noise. */
    xtol = p->rtol > 0.0 ? p->rtol : 1e-8;

    /* A guess is probably close (a control loop's previous answer): small first steps; cold: factor 2. */
    if (V_guess > 0.0) {
        x0 = log(V_guess);
        x0 = x0 < x_min ? x_min : (x0 > x_max ? x_max : x0);
        w.step = 0.05;
    } else {
        x0 = 0.0;
        w.step = log(2.0);
    }
    st = vb__target_first(&c, x0, x_max, &w);
    if (st == VB_OK) st = vb__target_walk_to(&c, 1, x_max, &w);
    if (st == VB_OK) st = vb__target_walk_to(&c, 0, x_min, &w);
    if (st == VB_OK) st = vb__target_walk_edge(&c, &w);
    if (st != VB_OK) goto fail;
    if (w.phase == VB__WALK_OUT_OF_REACH) {
        /* the last success is the reachable end nearest the target: b (edge), or a range end */
        st = VB_ERR_TARGET_OUT_OF_REACH;
        vb__target_params(p, &c, out_params);
        goto fail;
    }
    if (w.phase == VB__WALK_BRACKETED) {
        st = vb_brent(vb__target_fn, &c, w.a, w.b, &w.fa, &w.fb, xtol, 0.0, VB__TARGET_MAX_ITER, &root);
        if (st != VB_OK) goto fail;
        if (!(c.have_last && c.last_x == root.x)) { /* Brent's best point was not its last evaluation */
            st = vb__target_eval(&c, root.x, &f);
            if (st != VB_OK) goto fail;
        }
    }
    vb__target_second(&c);
    /* the answer is the last successful solve */
    *out = c.last;
    out->work = c.work;
    vb__target_params(p, &c, out_params);
    return VB_OK;

fail:
    memset(out, 0, sizeof *out);
    out->work = c.work;
    out->status = st;
    return st;
}

VB_API int vb_target_range(const vb_params *p, vb_target_kind what, double *V_lo, double *lo, double *V_hi, double *hi)
{
    double *V_end[2], *val_end[2];
    int k;
    V_end[0] = V_lo;
    V_end[1] = V_hi;
    val_end[0] = lo;
    val_end[1] = hi;
    if (!p || !V_lo || !lo || !V_hi || !hi) return VB_ERR_INVALID_ARGUMENT;
    for (k = 0; k < 2; ++k) {
        vb_params q;
        vb_result r;
        /* a target no bed reaches: the search ends at the reachable bed nearest it */
        int st = vb_solve_target(p, what, k ? 1e300 : 1e-300, 0.0, &q, &r);
        if (st == VB_ERR_TARGET_OUT_OF_REACH) st = vb_solve(&q, &r, NULL);
        if (st != VB_OK) return st;
        *V_end[k] = q.V;
        *val_end[k] = what == VB_TARGET_TM ? r.Tm : r.zm;
    }
    return VB_OK;
}

/* ------------------------------------------------------------------------------------------------
   Fitting the bed to measurements
   ------------------------------------------------------------------------------------------------ */
/* The scale a parameter moves on (the sensitivities' steps use it too): V*, N, R* themselves, 1 - e for a
   restitution (a per cent of it at least). */
static double vb__param_scale(const vb_params *p, int k)
{
    double v = *vb_param_field((vb_params *)p, k);
    return k <= VB_PARAM_R ? v : vb__max(1.0 - v, 0.01);
}

#define VB__FIT_MAX 3      /* parameters one fit adjusts at most */
#define VB__FIT_E_MIN 1e-3 /* the least restitution a fit tries */
#define VB__FIT_STEPS 100  /* Levenberg-Marquardt steps (solves) at most */

/* The inverse of a small matrix (n <= 3) by Gauss-Jordan elimination with partial pivoting; refused as
   singular where a pivot falls below 1e-12 of the trace's scale. */
static int vb__invert_small(int n, const double A[VB__FIT_MAX][VB__FIT_MAX], double inv[VB__FIT_MAX][VB__FIT_MAX])
{
    double M[VB__FIT_MAX][2 * VB__FIT_MAX], scale = 0.0;
    int i, j, k;
    for (i = 0; i < n; ++i) {
        scale += fabs(A[i][i]);
        for (j = 0; j < n; ++j) {
            M[i][j] = A[i][j];
            M[i][n + j] = i == j;
        }
    }
    for (k = 0; k < n; ++k) {
        int piv = k;
        for (i = k + 1; i < n; ++i)
            if (fabs(M[i][k]) > fabs(M[piv][k])) piv = i;
        if (!(fabs(M[piv][k]) > 1e-12 * scale)) return VB_ERR_INVALID_ARGUMENT;
        if (piv != k)
            for (j = 0; j < 2 * n; ++j) { double t = M[k][j]; M[k][j] = M[piv][j]; M[piv][j] = t; }
        for (i = 0; i < n; ++i) {
            double f;
            if (i == k) continue;
            f = M[i][k] / M[k][k];
            for (j = 0; j < 2 * n; ++j) M[i][j] -= f * M[k][j];
        }
    }
    for (i = 0; i < n; ++i)
        for (j = 0; j < n; ++j) inv[i][j] = M[i][n + j] / M[i][i];
    return VB_OK;
}

/* The least and largest eigenvalues of a symmetric matrix (n <= 3) by cyclic Jacobi rotations: the squared
   singular values of the weighted sensitivities whose normal matrix it is. */
static void vb__sym_eigen_range(int n, const double A[VB__FIT_MAX][VB__FIT_MAX], double *lmin, double *lmax)
{
    double M[VB__FIT_MAX][VB__FIT_MAX];
    int i, j, k, sweep;
    memcpy(M, A, sizeof M);
    for (sweep = 0; sweep < 50; ++sweep) {
        double off = 0.0, diag = 0.0;
        for (i = 0; i < n; ++i) {
            diag += M[i][i] * M[i][i];
            for (j = i + 1; j < n; ++j) off += M[i][j] * M[i][j];
        }
        if (!(off > 1e-30 * diag)) break;
        for (i = 0; i < n; ++i)
            for (j = i + 1; j < n; ++j) {
                double theta, t, c, s;
                if (M[i][j] == 0.0) continue;
                /* the rotation that zeroes M[i][j]: t = tan of its angle, the smaller root */
                theta = (M[j][j] - M[i][i]) / (2.0 * M[i][j]);
                t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                for (k = 0; k < n; ++k) { /* columns i, j */
                    double a = M[k][i], b = M[k][j];
                    M[k][i] = c * a - s * b;
                    M[k][j] = s * a + c * b;
                }
                for (k = 0; k < n; ++k) { /* rows i, j */
                    double a = M[i][k], b = M[j][k];
                    M[i][k] = c * a - s * b;
                    M[j][k] = s * a + c * b;
                }
            }
    }
    *lmin = *lmax = M[0][0];
    for (i = 1; i < n; ++i) {
        *lmin = vb__min(*lmin, M[i][i]);
        *lmax = vb__max(*lmax, M[i][i]);
    }
}

/* One trial bed of a fit, as the measurements see it: chi^2 of the error-weighted residuals (model -
   measured)/err; where chi^2 does not exceed chi2_limit (the step is taken), the normal equations M = A^T A,
   g = A^T r of their sensitivities A (each parameter in its own scale: per vb__param_scale) and noise, the
   chi^2 the solves' own errors make (three times their estimates). res: the trial's solve. */
typedef struct vb__fit_trial {
    double chi2, noise, M[VB__FIT_MAX][VB__FIT_MAX], g[VB__FIT_MAX];
    int has_normal; /* M, g, noise filled */
    vb_result res;
} vb__fit_trial;
typedef int (*vb__fit_measure)(void *ctx, const vb_params *q, int n, const int *idx, const double *sc,
                               double chi2_limit, vb__fit_trial *tr);

/* Levenberg-Marquardt in each parameter's scale, shared by the fits to bulk numbers and to profiles: a
   Gauss-Newton step where it lowers chi^2, a shorter one along the gradient (lambda up tenfold) where it does
   not or where the step leaves the beds that have a solution (too dense, not fluidized); ill-conditioned pairs
   need that. A restitution at a bound of [VB__FIT_E_MIN, 1] whose descent points outward is held there and
   the others fitted alone (projected steps), and let go when the descent turns back inward. m: the
   measurements, for the degrees of freedom. The caller has checked the request. */
static int vb__fit_lm(const vb_params *p, int fit_mask, int m, vb__fit_measure measure, void *ctx,
                      vb_params *fitted, vb_fit_result *out)
{
    vb_params q, good;
    double M[VB__FIT_MAX][VB__FIT_MAX], g[VB__FIT_MAX], sc[VB__FIT_MAX], chi2_good = 1e300, lambda = 1e-3, noise = 0.0;
    int idx[VB__FIT_MAX], n = 0, j, k, it, st = VB_OK, have_good = 0, slow = 0;
    static vb__fit_trial blank; /* zero: the trial's fields before each measurement */
    for (k = 0; k < VB_PARAM_COUNT && n < VB__FIT_MAX; ++k)
        if (fit_mask & (1 << k)) idx[n++] = k;
    q = *p;
    q.rtol = vb__min(q.rtol > 0.0 ? q.rtol : VB__DEFAULT_RTOL, 1e-10); /* sensitivities good to ~1e-6 */
    q.sensitivity = fit_mask;
    good = q;
    memset(M, 0, sizeof M);
    memset(g, 0, sizeof g);
    memset(sc, 0, sizeof sc);
    out->measurements = m;
    for (it = 0; it < VB__FIT_STEPS; ++it) {
        vb__fit_trial tr = blank;
        double sci[VB__FIT_MAX];
        int accept;
        for (j = 0; j < n; ++j) sci[j] = vb__param_scale(&q, idx[j]);
        st = measure(ctx, &q, n, idx, sci, have_good ? chi2_good : 1e300, &tr);
        out->iterations = it + 1;
        if (st == VB_ERR_PROFILE_CAPACITY) { /* no shorter step needs fewer nodes */
            out->solve = tr.res;
            break;
        }
        accept = st == VB_OK && tr.has_normal && (!have_good || tr.chi2 <= chi2_good);
        if (!accept && !have_good) { /* the start itself has no solution: its error, with its capacity */
            out->solve = tr.res;
            if (st == VB_OK) st = VB_ERR_NO_CONVERGENCE;
            break;
        }
        if (accept) {
            /* five accepted steps in a row that gain less than 1e-3 of chi^2, or less than 1e-10 of it outright
               (a ten-thousandth of a standard error on each measurement): a flat valley (an ill-conditioned pair,
               whose valley the slopes' own noise keeps the steps from following to the end); the fit stops
               there, its condition says why */
            slow = have_good && chi2_good - tr.chi2 < vb__max(1e-3 * tr.chi2, 1e-10) ? slow + 1 : 0;
            good = q;
            out->solve = tr.res;
            memcpy(M, tr.M, sizeof M);
            memcpy(g, tr.g, sizeof g);
            memcpy(sc, sci, sizeof sc);
            chi2_good = tr.chi2;
            noise = tr.noise;
            have_good = 1;
            lambda = vb__max(lambda * 0.1, 1e-12);
        } else {
            /* no step, however short, lowers chi^2 any more: the minimum, to the solves' own noise (a fit
               whose measurements no inputs reach exactly ends here, at its least squares) */
            lambda *= 10.0;
            if (lambda > 1e8) {
                q = good;
                st = VB_OK;
                break;
            }
        }
        st = VB_OK;
        {
            double L[VB__FIT_MAX][VB__FIT_MAX], Linv[VB__FIT_MAX][VB__FIT_MAX], step[VB__FIT_MAX], worst = 0.0, big = 0.0;
            int act[VB__FIT_MAX], na = 0, a, b;
            for (j = 0; j < n; ++j)
                if (!(M[j][j] > 0.0)) st = VB_ERR_NO_CONVERGENCE; /* a parameter that moves nothing measured */
            if (st != VB_OK) {
                out->chi2 = chi2_good;
                out->condition = HUGE_VAL; /* singular: what the caller's message says */
                break;
            }
            if (accept) { /* the answer's statistics: at the last good point, undamped, every fitted parameter */
                double inv[VB__FIT_MAX][VB__FIT_MAX], lmin, lmax;
                out->chi2 = chi2_good;
                memset(out->cov, 0, sizeof out->cov);
                out->correlation = 0.0;
                if (vb__invert_small(n, (const double(*)[VB__FIT_MAX])M, inv) == VB_OK) {
                    for (j = 0; j < n; ++j)
                        for (k = 0; k < n; ++k) out->cov[idx[j]][idx[k]] = inv[j][k] * sc[j] * sc[k];
                    /* with three, the pair most alike */
                    for (j = 0; j < n; ++j)
                        for (k = j + 1; k < n; ++k) {
                            double c = inv[j][k] / sqrt(inv[j][j] * inv[k][k]);
                            if (fabs(c) > fabs(out->correlation)) out->correlation = c;
                        }
                } else {
                    out->correlation = 1.0; /* singular: the parameters move the measurements exactly alike */
                }
                vb__sym_eigen_range(n, (const double(*)[VB__FIT_MAX])M, &lmin, &lmax);
                out->condition = lmin > 0.0 ? sqrt(lmax / lmin) : 1e300;
            }
            /* which parameters move: a restitution at a bound stays while the descent -g points outward */
            for (j = 0; j < n; ++j) {
                double v = *vb_param_field(&good, idx[j]);
                int frozen = idx[j] >= VB_PARAM_E && ((v >= 1.0 && g[j] < 0.0) || (v <= VB__FIT_E_MIN && g[j] > 0.0));
                step[j] = 0.0;
                if (!frozen) act[na++] = j;
            }
            if (na == 0) break; /* every parameter at a bound it is pushed against: the nearest bed */
            /* (M + lambda diag M) step = -g over the free parameters */
            for (a = 0; a < na; ++a)
                for (b = 0; b < na; ++b) L[a][b] = M[act[a]][act[b]] * (a == b ? 1.0 + lambda : 1.0);
            if (vb__invert_small(na, (const double(*)[VB__FIT_MAX])L, Linv) != VB_OK) { st = VB_ERR_NO_CONVERGENCE; break; }
            for (a = 0; a < na; ++a)
                for (b = 0; b < na; ++b) step[act[a]] -= Linv[a][b] * g[act[b]];
            /* held to half a scale as a whole (its direction kept: an ill-conditioned pair's valley is narrow),
               restitutions to [VB__FIT_E_MIN, 1], V*, N, R* to halving at most */
            for (j = 0; j < n; ++j) big = vb__max(big, fabs(step[j]));
            if (!vb__finite(big)) { st = VB_ERR_NO_CONVERGENCE; break; }
            if (big > 0.5)
                for (j = 0; j < n; ++j) step[j] *= 0.5 / big;
            q = good;
            for (j = 0; j < n; ++j) {
                double *v = vb_param_field(&q, idx[j]), nv = *v + step[j] * sc[j];
                if (idx[j] >= VB_PARAM_E) nv = vb__max(VB__FIT_E_MIN, vb__min(1.0, nv));
                if (idx[j] <= VB_PARAM_R) nv = vb__max(nv, 0.5 * *v);
                if (idx[j] == VB_PARAM_R) nv = vb__max(nv, 0.5 + 1e-9);
                worst = vb__max(worst, fabs(nv - *v) / sc[j]);
                *v = nv;
            }
            if (worst <= 1e-9 && accept) break; /* converged: the step is below the solves' own resolution */
            if (accept && chi2_good <= noise) break; /* chi^2 down to the solves' own noise */
            if (slow >= 5) {
                q = good;
                break;
            }
            vb_params_warm_start(&q, &out->solve);
        }
    }
    if (st == VB_OK && it == VB__FIT_STEPS) st = VB_ERR_NO_CONVERGENCE;
    if (have_good && st == VB_OK) {
        for (k = 0; k < VB_PARAM_COUNT; ++k) out->value[k] = *vb_param_field(&good, k);
        for (j = 0; j < n; ++j) out->sigma[idx[j]] = sqrt(vb__max(0.0, out->cov[idx[j]][idx[j]]));
        out->zm = out->solve.zm;
        out->Tm = out->solve.Tm;
        out->dof = m - n;
        if (!(out->condition <= VB_FIT_ILL_CONDITIONED)) out->warnings |= VB_FIT_WARN_ILL_CONDITIONED;
        for (j = 0; j < n; ++j) {
            double v = out->value[idx[j]];
            if (idx[j] >= VB_PARAM_E && ((v >= 1.0 && g[j] < 0.0) || (v <= VB__FIT_E_MIN && g[j] > 0.0)))
                out->warnings |= VB_FIT_WARN_AT_BOUND;
        }
        /* more measurements than inputs: chi^2 above its 0.1 % tail (Wilson-Hilferty's cube-root normal
           approximation at 3.09 standard deviations) says the model does not describe them within their errors */
        if (out->dof > 0) {
            double k9 = 2.0 / (9.0 * out->dof), tail = out->dof * pow(1.0 - k9 + 3.09 * sqrt(k9), 3.0);
            if (out->chi2 > vb__max(tail, noise)) out->warnings |= VB_FIT_WARN_POOR_FIT;
        }
        /* as many inputs as measurements meet them exactly if any can: a miss by more than one standard
           error (and the solves' noise) is a measurement the inputs cannot reach (a restitution at its
           bound, V* or N too small for the height asked) */
        if (out->dof == 0 && out->chi2 > vb__max(1.0, noise)) st = VB_ERR_TARGET_OUT_OF_REACH;
        *fitted = good;
        fitted->rtol = p->rtol;
        fitted->sensitivity = p->sensitivity;
        vb_params_warm_start(fitted, &out->solve);
    } else if (st == VB_OK) {
        st = VB_ERR_NO_CONVERGENCE;
    }
    if (st != VB_OK && st != VB_ERR_TARGET_OUT_OF_REACH) memset(out->value, 0, sizeof out->value);
    out->status = st;
    return st;
}

/* the parameters in fit_mask, or -1 when it names one outside the list */
static int vb__fit_count(int fit_mask)
{
    int k, n = 0;
    if (fit_mask & ~VB_SENS_ALL) return -1;
    for (k = 0; k < VB_PARAM_COUNT; ++k) n += (fit_mask >> k) & 1;
    return n;
}

/* a fit's request the bed's model refuses: a bad bed, or e_b of a tabulated input (its table is for one e_b) */
static int vb__fit_bed_refused(const vb_params *p, int fit_mask)
{
    return vb_params_problem(p) != NULL || ((fit_mask & (1 << VB_PARAM_EB)) && vb__input_table_kind(p->input) >= 0);
}

/* the bulk numbers as the measurements: z_m*, T_m* and their sensitivities from the solve itself */
typedef struct vb__bulk_fit {
    double meas[2], err[2];
    int use[2];
} vb__bulk_fit;

static int vb__fit_bulk_measure(void *ctx, const vb_params *q, int n, const int *idx, const double *sc,
                                double chi2_limit, vb__fit_trial *tr)
{
    const vb__bulk_fit *bf = (const vb__bulk_fit *)ctx;
    double r[2], A[2][VB__FIT_MAX];
    int i, j, k, rows = 0, st = vb_solve(q, &tr->res, NULL);
    (void)chi2_limit; /* the sensitivities come with the solve */
    for (j = 0; j < n && st == VB_OK; ++j)
        if (!(tr->res.sens_mask & (1 << idx[j]))) st = VB_ERR_NO_CONVERGENCE; /* no direction to go */
    if (st != VB_OK) return st;
    for (i = 0; i < 2; ++i) {
        double e;
        if (!bf->use[i]) continue;
        r[rows] = ((i ? tr->res.Tm : tr->res.zm) - bf->meas[i]) / bf->err[i];
        for (j = 0; j < n; ++j) A[rows][j] = (i ? tr->res.sens_Tm : tr->res.sens_zm)[idx[j]] * sc[j] / bf->err[i];
        tr->chi2 += r[rows] * r[rows];
        e = 3.0 * (i ? tr->res.err_Tm : tr->res.err_zm) / bf->err[i];
        tr->noise += e * e;
        ++rows;
    }
    for (j = 0; j < n; ++j)
        for (i = 0; i < rows; ++i) {
            tr->g[j] += A[i][j] * r[i];
            for (k = 0; k < n; ++k) tr->M[j][k] += A[i][j] * A[i][k];
        }
    tr->has_normal = 1;
    return VB_OK;
}

VB_API int vb_fit(const vb_params *p, int fit_mask, double zm, double err_zm, double Tm, double err_Tm,
                  vb_params *fitted, vb_fit_result *out)
{
    vb__bulk_fit bf;
    int i, m = 0, n;
    if (!p || !fitted || !out) return VB_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    *fitted = *p;
    bf.meas[0] = zm;
    bf.meas[1] = Tm;
    bf.err[0] = err_zm;
    bf.err[1] = err_Tm;
    for (i = 0; i < 2; ++i) {
        bf.use[i] = vb__finite(bf.meas[i]) && vb__finite(bf.err[i]) && bf.err[i] > 0.0 && bf.meas[i] > 0.0;
        m += bf.use[i];
    }
    n = vb__fit_count(fit_mask);
    out->fit_mask = fit_mask;
    if (m == 0 || n <= 0 || n > m || vb__fit_bed_refused(p, fit_mask)) {
        out->status = VB_ERR_INVALID_ARGUMENT;
        return VB_ERR_INVALID_ARGUMENT;
    }
    return vb__fit_lm(p, fit_mask, m, vb__fit_bulk_measure, &bf, fitted, out);
}

/* A profile as the measurements: eta and T* at the data's heights, each against the solved profile; their
   sensitivities by one-sided differences of warm-started solves (the solve's own sensitivities are of the bulk
   numbers), a step of VB__FIT_PROFILE_STEP of each parameter's scale, restitutions stepped down (so that
   e = 1 can be fitted). */
#define VB__FIT_PROFILE_STEP 1e-4 /* differences' truncation ~1e-4 of the slope, their noise rtol/1e-4 = 1e-6 */
typedef struct vb__profile_fit {
    const vb_profile_data *data;
    vb_profile prof[VB__FIT_MAX + 1]; /* the trial's and one per fitted parameter's stepped solve */
} vb__profile_fit;

/* the model's value at data point i: eta (what 0) or T* (what 1); 0 when the point is not used */
static int vb__profile_point(const vb_profile *prof, const vb_profile_data *d, int i, int what, double *value)
{
    double eta, T;
    int st = vb_profile_eval(prof, d->z[i], &eta, &T);
    *value = what ? T : eta;
    return st == VB_OK ? VB_OK : VB_ERR_INVALID_ARGUMENT; /* a height the model's cell does not reach */
}

/* a point's measurement of eta (what 0) or T* (what 1) enters the fit: given, finite (of either sign: noise),
   with a positive finite error */
static int vb__profile_used(const vb_profile_data *d, int i, int what, double *meas, double *err)
{
    const double *v = what ? d->T : d->eta, *e = what ? d->err_T : d->err_eta;
    if (!v || !e) return 0;
    *meas = v[i];
    *err = e[i];
    return vb__finite(*meas) && vb__finite(*err) && *err > 0.0; /* a noisy eta below 0 is a measurement too */
}

static int vb__fit_profile_measure(void *ctx, const vb_params *q, int n, const int *idx, const double *sc,
                                   double chi2_limit, vb__fit_trial *tr)
{
    vb__profile_fit *pf = (vb__profile_fit *)ctx;
    const vb_profile_data *d = pf->data;
    vb_params base = *q;
    double rel, dir[VB__FIT_MAX];
    int i, j, k, what, st;
    base.sensitivity = 0;
    if ((st = vb_solve(&base, &tr->res, &pf->prof[0])) != VB_OK) return st;
    rel = vb__max(tr->res.err_zm / vb__max(tr->res.zm, 1e-300), 1e-15); /* the profile's relative error */
    for (i = 0; i < d->n; ++i)
        for (what = 0; what < 2; ++what) {
            double meas, err, v, r, e;
            if (!vb__profile_used(d, i, what, &meas, &err)) continue;
            if ((st = vb__profile_point(&pf->prof[0], d, i, what, &v)) != VB_OK) return st;
            r = (v - meas) / err;
            e = 3.0 * rel * fabs(v) / err;
            tr->chi2 += r * r;
            tr->noise += e * e;
        }
    if (!vb__finite(tr->chi2)) return VB_ERR_NONFINITE; /* a measurement far beyond the model's values */
    if (tr->chi2 > chi2_limit) return VB_OK; /* a step not taken needs no slopes */
    for (j = 0; j < n; ++j) {
        int attempt;
        st = VB_ERR_NO_CONVERGENCE;
        for (attempt = 0; attempt < 2 && st != VB_OK; ++attempt) { /* the other side where one has no solution */
            vb_params qj = base;
            vb_result rj;
            double *v = vb_param_field(&qj, idx[j]);
            dir[j] = (idx[j] >= VB_PARAM_E) == (attempt == 0) ? -1.0 : 1.0;
            vb_params_warm_start(&qj, &tr->res);
            *v += dir[j] * VB__FIT_PROFILE_STEP * sc[j];
            if (idx[j] >= VB_PARAM_E && *v > 1.0) continue;
            st = vb_solve(&qj, &rj, &pf->prof[1 + j]);
        }
        if (st != VB_OK) return st;
    }
    for (i = 0; i < d->n; ++i)
        for (what = 0; what < 2; ++what) {
            double meas, err, v, vj, r, A[VB__FIT_MAX];
            if (!vb__profile_used(d, i, what, &meas, &err)) continue;
            vb__profile_point(&pf->prof[0], d, i, what, &v);
            r = (v - meas) / err;
            for (j = 0; j < n; ++j) {
                if ((st = vb__profile_point(&pf->prof[1 + j], d, i, what, &vj)) != VB_OK) return st;
                A[j] = dir[j] * (vj - v) / (VB__FIT_PROFILE_STEP * err);
            }
            for (j = 0; j < n; ++j) {
                tr->g[j] += A[j] * r;
                for (k = 0; k < n; ++k) tr->M[j][k] += A[j] * A[k];
            }
        }
    tr->has_normal = 1;
    return VB_OK;
}

VB_API int vb_fit_profile(const vb_params *p, int fit_mask, const vb_profile_data *data, vb_profile_node *nodes,
                          int capacity, vb_params *fitted, vb_fit_result *out)
{
    vb__profile_fit pf;
    int i, j, what, m = 0, n, per, st;
    if (!p || !fitted || !out) return VB_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    *fitted = *p;
    n = vb__fit_count(fit_mask);
    out->fit_mask = fit_mask;
    out->status = VB_ERR_INVALID_ARGUMENT;
    if (!data || !data->z || data->n <= 0 || !nodes || n <= 0 || n > VB__FIT_MAX || vb__fit_bed_refused(p, fit_mask))
        return VB_ERR_INVALID_ARGUMENT;
    for (i = 0; i < data->n; ++i) {
        int any = 0;
        double meas, err;
        for (what = 0; what < 2; ++what) any += vb__profile_used(data, i, what, &meas, &err);
        if (!any) continue;
        /* a height below the base's grain or above a lid or cut the cell does not have */
        if (!vb__finite(data->z[i]) || data->z[i] < 0.0 || (p->z_top > 0.0 && data->z[i] > p->z_top)) return VB_ERR_INVALID_ARGUMENT;
        m += any;
    }
    if (n > m) return VB_ERR_INVALID_ARGUMENT;
    per = capacity / (n + 1);
    if (per < 1) {
        out->status = VB_ERR_PROFILE_CAPACITY;
        return VB_ERR_PROFILE_CAPACITY;
    }
    pf.data = data;
    for (j = 0; j <= n; ++j) vb_profile_init(&pf.prof[j], nodes + (long)j * per, per);
    st = vb__fit_lm(p, fit_mask, m, vb__fit_profile_measure, &pf, fitted, out);
    if (st == VB_OK && out->solve.z_kn >= 0.0) {
        for (i = 0; i < data->n; ++i)
            if (data->z[i] > out->solve.z_kn)
                for (what = 0; what < 2; ++what) {
                    double meas, err;
                    out->collisionless += vb__profile_used(data, i, what, &meas, &err);
                }
        if (out->collisionless) out->warnings |= VB_FIT_WARN_COLLISIONLESS;
    }
    return st;
}

/* ------------------------------------------------------------------------------------------------
   Statistics over solved grids: the scaling laws of section 6 (log-log fits of z_m*, T_m* against N, V*)
   ------------------------------------------------------------------------------------------------ */
#ifndef VB_NO_STATS
/* Solve the 3x3 normal equations A x = b (the fit's small inverse); the inverse's diagonal too. */
static int vb__solve3(double A[3][3], double b[3], double x[3], double inv_diag[3])
{
    double inv[3][3];
    int i;
    if (vb__invert_small(3, (const double(*)[VB__FIT_MAX])A, inv) != VB_OK) return VB_ERR_INVALID_ARGUMENT;
    for (i = 0; i < 3; ++i) {
        x[i] = inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2];
        inv_diag[i] = inv[i][i];
    }
    return VB_OK;
}

/* a grid point the fit uses: solved, with positive finite z_m*, T_m* (their logarithms enter) */
static int vb__fit_point(const vb_result *r)
{
    return r->status == VB_OK && r->zm > 0.0 && r->Tm > 0.0 && vb__finite(r->zm) && vb__finite(r->Tm);
}

/* the first slope of a range sets both ends (n: slopes so far), so an empty range stays 0, never infinite */
static void vb__slope_range(double s, int n, double *lo, double *hi)
{
    if (n == 0 || s < *lo) *lo = s;
    if (n == 0 || s > *hi) *hi = s;
}

VB_API int vb_scaling_fit(const double *N, int nN, const double *V, int nV, const vb_result *grid, vb_scaling *out)
{
    double A[3][3], bz[3], bt[3], xz[3], xt[3], inv[3], ssz = 0.0, sst = 0.0, nmin = 0, nmax = 0, vmin = 0, vmax = 0;
    int i, j, n = 0, q;
    if (!N || !V || !grid || !out || nN < 1 || nV < 1) return VB_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    for (i = 0; i < nN; ++i)
        if (!vb__finite(N[i]) || !(N[i] > 0.0)) return VB_ERR_INVALID_ARGUMENT;
    for (j = 0; j < nV; ++j)
        if (!vb__finite(V[j]) || !(V[j] > 0.0)) return VB_ERR_INVALID_ARGUMENT;
    memset(A, 0, sizeof A);
    memset(bz, 0, sizeof bz);
    memset(bt, 0, sizeof bt);
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            double row[3], lz, lt;
            int a, b;
            if (!vb__fit_point(r)) continue;
            if (n == 0) { nmin = nmax = N[i]; vmin = vmax = V[j]; }
            nmin = vb__min(nmin, N[i]); nmax = vb__max(nmax, N[i]);
            vmin = vb__min(vmin, V[j]); vmax = vb__max(vmax, V[j]);
            row[0] = 1.0;
            row[1] = log(N[i]);
            row[2] = log(V[j]);
            lz = log(r->zm);
            lt = log(r->Tm);
            for (a = 0; a < 3; ++a) {
                for (b = 0; b < 3; ++b) A[a][b] += row[a] * row[b];
                bz[a] += row[a] * lz;
                bt[a] += row[a] * lt;
            }
            ++n;
        }
    out->n_points = n;
    /* both exponents need at least two distinct N and two distinct V* among the solved points */
    if (n < 4 || !(nmax > nmin * (1.0 + 1e-9)) || !(vmax > vmin * (1.0 + 1e-9)) || vb__solve3(A, bz, xz, inv) != VB_OK || vb__solve3(A, bt, xt, inv) != VB_OK)
        return VB_ERR_INVALID_ARGUMENT; /* needs at least two N and two V values */
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            double dz, dt;
            if (!vb__fit_point(r)) continue;
            dz = log(r->zm) - (xz[0] + xz[1] * log(N[i]) + xz[2] * log(V[j]));
            dt = log(r->Tm) - (xt[0] + xt[1] * log(N[i]) + xt[2] * log(V[j]));
            ssz += dz * dz;
            sst += dt * dt;
        }
    out->zm_N = xz[1];
    out->zm_V = xz[2];
    out->Tm_N = xt[1];
    out->Tm_V = xt[2];
    /* standard errors: residual variance times the diagonal of (X^T X)^-1 */
    out->err_zm_N = sqrt(ssz / (n - 3) * inv[1]);
    out->err_zm_V = sqrt(ssz / (n - 3) * inv[2]);
    out->err_Tm_N = sqrt(sst / (n - 3) * inv[1]);
    out->err_Tm_V = sqrt(sst / (n - 3) * inv[2]);
    for (i = 0; i < nN; ++i)
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            if (!vb__fit_point(r)) continue;
            for (q = 0; q < 2; ++q) {
                const vb_result *s2 = q == 0 ? (i + 1 < nN ? &grid[(i + 1) * nV + j] : NULL)
                                             : (j + 1 < nV ? &grid[i * nV + j + 1] : NULL);
                double dl;
                if (!s2 || !vb__fit_point(s2)) continue;
                dl = q == 0 ? log(N[i + 1] / N[i]) : log(V[j + 1] / V[j]);
                if (dl == 0.0) continue;
                if (q == 0) {
                    vb__slope_range(log(s2->zm / r->zm) / dl, out->n_N_pairs, &out->zm_N_lo, &out->zm_N_hi);
                    vb__slope_range(log(s2->Tm / r->Tm) / dl, out->n_N_pairs++, &out->Tm_N_lo, &out->Tm_N_hi);
                } else {
                    vb__slope_range(log(s2->zm / r->zm) / dl, out->n_V_pairs, &out->zm_V_lo, &out->zm_V_hi);
                    vb__slope_range(log(s2->Tm / r->Tm) / dl, out->n_V_pairs++, &out->Tm_V_lo, &out->Tm_V_hi);
                }
            }
        }
    return VB_OK;
}
#endif /* VB_NO_STATS */

/* ------------------------------------------------------------------------------------------------
   DEM initializer (cut out by VB_NO_DEM). Heights: the inverse CDF of eta over the profile. Each dense-output
   node holds a polynomial in z of degree 4 (DOPRI5) or 7 (DOP853) for eta, so 4-point Gauss-Legendre (exact to
   degree 7) integrates a node, or part of one, exactly. A Knudsen
   tail (has_tail: eta = eta_c exp(-(z - z_c)/T_c) above z_c, section 5) has mass eta_c T_c and an
   explicit inverse.
   ------------------------------------------------------------------------------------------------ */
#ifndef VB_NO_DEM
#define VB__DEM_BLOCKS 64 /* cumulative sums kept for this many blocks of nodes (stack: 65 doubles) */

typedef struct vb__dem_cdf {
    double cum[VB__DEM_BLOCKS + 1]; /* cum[k]: mass of nodes [0, k bs); cum[nb]: all nodes */
    int bs, nb;
    double tail;                    /* mass of the analytic tail up to its end, 0 without */
    double tail_share;              /* the share of the untruncated tail's mass eta_c T_c below its end */
} vb__dem_cdf;

/* The share of an analytic tail's mass eta_c T_c below u = (z - z_c)/T_c: 1 - e^-u (isothermal), or
   1 - (1 + s u)^(-1/s) with the slope s. */
static double vb__dem_tail_share(double s, double u)
{
    return s > 0.0 ? -expm1(-log1p(s * u) / s) : -expm1(-u);
}

/* eta at z, clipped at 0 (a dense-output interpolant may dip below zero where eta ~ 1e-20) */
static double vb__dem_eta(const vb_profile *prof, double z)
{
    double eta = 0.0;
    if (vb_profile_eval(prof, z, &eta, NULL) != VB_OK || !(eta > 0.0)) return 0.0;
    return eta;
}

/* integral of eta over [z0, z0 + s], inside one node */
static double vb__dem_mass(const vb_profile *prof, double z0, double s)
{
    /* 4-point Gauss-Legendre nodes and weights */
    const double x1 = 0.33998104358485626480, x2 = 0.86113631159405257522;
    const double w1 = 0.65214515486254614263, w2 = 0.34785484513745385737;
    double hm = 0.5 * s, zc = z0 + hm;
    if (!(s > 0.0)) return 0.0;
    return hm * (w1 * (vb__dem_eta(prof, zc - x1 * hm) + vb__dem_eta(prof, zc + x1 * hm)) +
                 w2 * (vb__dem_eta(prof, zc - x2 * hm) + vb__dem_eta(prof, zc + x2 * hm)));
}

/* the part of node i in use: [z, z + h] below z_top, or below z_c where a Knudsen tail takes over */
static double vb__dem_node_h(const vb_profile *prof, int i)
{
    double z = prof->nodes[i].z, h = prof->nodes[i].h, zlim = prof->has_tail ? prof->z_c : prof->z_top;
    if (z + h > zlim) h = zlim - z;
    return h > 0.0 ? h : 0.0;
}

static double vb__dem_node_mass(const vb_profile *prof, int i)
{
    return vb__dem_mass(prof, prof->nodes[i].z, vb__dem_node_h(prof, i));
}

/* Inside node i, the s in [0, h] with mass(z_i, s) = rem (0 <= rem <= m = the node's mass): Newton on a
   monotone function, falling back to bisection whenever a step leaves the bracket. */
static double vb__dem_invert_node(const vb_profile *prof, int i, double rem, double m)
{
    double z0 = prof->nodes[i].z, h = vb__dem_node_h(prof, i), lo = 0.0, hi = h, s;
    int it;
    if (!(m > 0.0) || !(rem > 0.0)) return z0;
    if (rem >= m) return z0 + h;
    s = h * rem / m;
    for (it = 0; it < 100; ++it) {
        double F = vb__dem_mass(prof, z0, s) - rem, dF = vb__dem_eta(prof, z0 + s), s_new;
        if (F == 0.0) break;
        if (F < 0.0) lo = s; else hi = s;
        s_new = dF > 0.0 ? s - F / dF : 0.5 * (lo + hi);
        if (!(s_new > lo && s_new < hi)) s_new = 0.5 * (lo + hi);
        if (fabs(s_new - s) <= 4.0 * DBL_EPSILON * (z0 + h)) {
            s = s_new;
            break;
        }
        s = s_new;
    }
    return z0 + s;
}

/* Check the profile (as vb_profile_eval does) and build the block sums; VB_ERR_INVALID_ARGUMENT if it
   holds no grains. */
static int vb__dem_cdf_init(const vb_profile *prof, vb__dem_cdf *cdf)
{
    int k, i;
    double total = 0.0;
    if (!prof) return VB_ERR_INVALID_ARGUMENT;
    if (!prof->valid) return VB_ERR_NO_PROFILE;
    if ((prof->count < 1 && !prof->has_tail) || (prof->count > 0 && !prof->nodes)) return VB_ERR_INVALID_ARGUMENT;
    if (prof->needed > prof->count) return VB_ERR_PROFILE_CAPACITY; /* as vb_profile_eval: no truncated profile */
    cdf->bs = prof->count > 0 ? (prof->count + VB__DEM_BLOCKS - 1) / VB__DEM_BLOCKS : 1;
    cdf->nb = prof->count > 0 ? (prof->count + cdf->bs - 1) / cdf->bs : 0;
    for (k = 0; k < cdf->nb; ++k) {
        cdf->cum[k] = total;
        for (i = k * cdf->bs; i < (k + 1) * cdf->bs && i < prof->count; ++i) total += vb__dem_node_mass(prof, i);
    }
    cdf->cum[cdf->nb] = total;
    cdf->tail_share = prof->has_tail && prof->tail_end < HUGE_VAL /* a tail under a lid ends there */
                          ? vb__dem_tail_share(prof->tail_slope, (prof->tail_end - prof->z_c) / prof->T_c) : 1.0;
    cdf->tail = prof->has_tail ? prof->eta_c * prof->T_c * cdf->tail_share : 0.0;
    if (!(cdf->tail >= 0.0) || !(total + cdf->tail > 0.0) || total + cdf->tail > DBL_MAX) return VB_ERR_INVALID_ARGUMENT;
    return VB_OK;
}

/* The height at cumulative share u in [0, 1]. */
static double vb__dem_height(const vb_profile *prof, const vb__dem_cdf *cdf, double u)
{
    double nodes = cdf->cum[cdf->nb], t = u * (nodes + cdf->tail), acc;
    int lo = 0, hi = cdf->nb - 1, i, last = -1;
    if (cdf->nb == 0 || (cdf->tail > 0.0 && t > nodes)) {
        /* in the tail: the share q of its mass eta_c T_c lies below u = (z - z_c)/T_c = -ln(1 - q) (isothermal),
           or ((1 - q)^(-s) - 1)/s with the slope s (the mass above u is eta_c T_c (1 + s u)^(-1/s));
           q = 1 would be infinitely high */
        double q = cdf->tail > 0.0 ? (u >= 1.0 ? 1.0 : (t - nodes) / cdf->tail) : 0.0; /* u = 1 exactly: the cap,
                                                                      whatever the rounding of nodes + tail */
        double s = prof->tail_slope, l;
        if (q > 1.0 - DBL_EPSILON) q = 1.0 - DBL_EPSILON;
        if (q < 0.0) q = 0.0;
        l = -log1p(-q * cdf->tail_share); /* the share of the untruncated tail */
        return vb__min(prof->tail_end, prof->z_c + prof->T_c * (s > 0.0 ? expm1(s * l) / s : l));
    }
    while (lo < hi) { /* last block whose start is <= t */
        int mid = (lo + hi + 1) / 2;
        if (cdf->cum[mid] <= t) lo = mid; else hi = mid - 1;
    }
    acc = cdf->cum[lo];
    for (i = lo * cdf->bs; i < (lo + 1) * cdf->bs && i < prof->count; ++i) {
        double m = vb__dem_node_mass(prof, i);
        if (m > 0.0) last = i;
        if (m > 0.0 && acc + m >= t) return vb__dem_invert_node(prof, i, t - acc, m);
        acc += m;
    }
    /* rounding left t above the block's sum: the top of the last node with grains */
    if (last < 0) last = lo * cdf->bs;
    return prof->nodes[last].z + vb__dem_node_h(prof, last);
}

VB_API int vb_profile_sample_height(const vb_profile *prof, double u, double *z)
{
    vb__dem_cdf cdf;
    int st;
    if (!z) return VB_ERR_INVALID_ARGUMENT;
    *z = 0.0;
    st = vb__dem_cdf_init(prof, &cdf);
    if (st != VB_OK) return st;
    if (!vb__finite(u) || !(u >= 0.0 && u <= 1.0)) return VB_ERR_INVALID_ARGUMENT;
    *z = vb__dem_height(prof, &cdf, u);
    return VB_OK;
}

/* ------------------------------------------------------------------------------------------------
   Placement. Internally in units of d, centres at (x, y, z* + 1/2); the hashed grid has cells of side 1,
   so any centre closer than 1 to a candidate lies in one of the 27 cells around the candidate's.
   ------------------------------------------------------------------------------------------------ */
/* The cell of a coordinate (units of d), folded into [0, VB__DEM_FOLD) in double before the conversion, so that
   a height of any size (a Knudsen tail reaches beyond 1e9 d) converts without overflow, even to a 32-bit long.
   Folding only merges far-apart cells into one bucket (the distance test decides); cells adjacent before the fold
   stay adjacent modulo it (vb__dem_wrap). v must be finite. */
#define VB__DEM_FOLD 1073741824L /* 2^30 */
static long vb__dem_cell(double v)
{
    double c = fmod(floor(v), (double)VB__DEM_FOLD); /* exact: an integer-valued double modulo a power of 2 */
    return (long)(c < 0.0 ? c + (double)VB__DEM_FOLD : c);
}

static long vb__dem_wrap(long c) { return c < 0 ? c + VB__DEM_FOLD : (c >= VB__DEM_FOLD ? c - VB__DEM_FOLD : c); }

static int vb__dem_bucket(long ix, long iy, long iz, int M)
{
    /* the spatial hash of Teschner et al. (2003): primes, xor, modulo the table size */
    unsigned long h = ((unsigned long)ix * 73856093UL) ^ ((unsigned long)iy * 19349663UL) ^
                      ((unsigned long)iz * 83492791UL);
    return (int)(h % (unsigned long)M);
}

/* 1 if (x, y, z) (units of d) is at distance < 1 from an accepted centre 0..k-1 */
static int vb__dem_overlaps(const double *c, int k, const int *head, const int *next, int M, double x, double y,
                            double z)
{
    int j;
    if (!head) {
        for (j = 0; j < k; ++j) {
            double dx = c[3 * j] - x, dy = c[3 * j + 1] - y, dz = c[3 * j + 2] - z;
            if (dx * dx + dy * dy + dz * dz < 1.0) return 1;
        }
        return 0;
    } else {
        long ix = vb__dem_cell(x), iy = vb__dem_cell(y), iz = vb__dem_cell(z), a, b2, e;
        for (a = ix - 1; a <= ix + 1; ++a)
            for (b2 = iy - 1; b2 <= iy + 1; ++b2)
                for (e = iz - 1; e <= iz + 1; ++e)
                    for (j = head[vb__dem_bucket(vb__dem_wrap(a), vb__dem_wrap(b2), vb__dem_wrap(e), M)]; j >= 0;
                         j = next[j]) {
                        double dx = c[3 * j] - x, dy = c[3 * j + 1] - y, dz = c[3 * j + 2] - z;
                        if (dx * dx + dy * dy + dz * dz < 1.0) return 1;
                    }
        return 0;
    }
}

/* one number from the callback, checked to lie in [0, 1) */
static int vb__dem_uniform(vb_uniform01_fn f, void *rng, double *u)
{
    *u = f(rng);
    return (vb__finite(*u) && *u >= 0.0 && *u < 1.0) ? VB_OK : VB_ERR_INVALID_ARGUMENT;
}

/* Place particle k (units of d): height, horizontal position without overlap, velocities. */
static int vb__dem_place(const vb_profile *prof, const vb__dem_cdf *cdf, double Rc, double d, double g, int k, int M,
                         vb_uniform01_fn uniform01, void *rng, double *xyz, double *vel, int *head, int *next)
{
    const double two_pi = 6.28318530717958647692;
    double u, zs, T = 0.0, x = 0.0, y = 0.0, zc, n[4], sT;
    int tries, placed = 0, i, st;
    /* height from the profile, and the local temperature there */
    if ((st = vb__dem_uniform(uniform01, rng, &u)) != VB_OK) return st;
    zs = vb__dem_height(prof, cdf, u);
    if (vb_profile_eval(prof, zs, NULL, &T) != VB_OK || !vb__finite(T) || !(T > 0.0)) return VB_ERR_NONFINITE;
    zc = zs + 0.5;
    /* horizontal: uniform in the disc (r = Rc sqrt(u) has density proportional to r), until no overlap */
    for (tries = 0; tries < VB_DEM_MAX_TRIES && !placed; ++tries) {
        double u1, u2, r;
        if ((st = vb__dem_uniform(uniform01, rng, &u1)) != VB_OK) return st;
        if ((st = vb__dem_uniform(uniform01, rng, &u2)) != VB_OK) return st;
        r = Rc * sqrt(u1);
        x = r * cos(two_pi * u2);
        y = r * sin(two_pi * u2);
        placed = !vb__dem_overlaps(xyz, k, head, next, M, x, y, zc);
    }
    if (!placed) return VB_ERR_PLACEMENT_FAILED;
    /* velocities: Box-Muller; 1 - u in (0, 1] keeps the logarithm finite */
    for (i = 0; i < 4; i += 2) {
        double u1, u2, rad;
        if ((st = vb__dem_uniform(uniform01, rng, &u1)) != VB_OK) return st;
        if ((st = vb__dem_uniform(uniform01, rng, &u2)) != VB_OK) return st;
        rad = sqrt(-2.0 * log(1.0 - u1));
        n[i] = rad * cos(two_pi * u2);
        n[i + 1] = rad * sin(two_pi * u2);
    }
    xyz[3 * k] = x;
    xyz[3 * k + 1] = y;
    xyz[3 * k + 2] = zc;
    sT = sqrt(T) * sqrt(g) * sqrt(d); /* not sqrt(T g d): that product can overflow where the speed does not */
    for (i = 0; i < 3; ++i) vel[3 * k + i] = n[i] * sT;
    if (head) {
        int bkt = vb__dem_bucket(vb__dem_cell(x), vb__dem_cell(y), vb__dem_cell(zc), M);
        next[k] = head[bkt];
        head[bkt] = k;
    }
    return VB_OK;
}

VB_API int vb_dem_init(const vb_profile *prof, const vb_params *p, double d, double g, int M,
                       vb_uniform01_fn uniform01, void *rng, double *xyz, double *vel, int *work)
{
    vb__dem_cdf cdf;
    double Rc;
    int st, k, *head = NULL, *next = NULL;
    long i;
    if (!vb__finite(g) || !vb__finite(d)) return VB_ERR_INVALID_ARGUMENT; /* bit-level, before the test for 0 (see
                                                                             vb_params_from_physical) */
    if (g == 0.0) g = 9.81; /* as vb_physical */
    if (!p || !uniform01 || !xyz || !vel || M < 1 || !(d > 0.0) || !(g > 0.0) || vb_params_problem(p))
        return VB_ERR_INVALID_ARGUMENT;
    st = vb__dem_cdf_init(prof, &cdf);
    if (st != VB_OK) return st;
    Rc = p->R - 0.5; /* centres within R - d/2 of the axis; vb_params_problem has checked R* > 0.5 */
    if (work) {
        head = work;
        next = work + M;
        for (k = 0; k < M; ++k) head[k] = -1;
    }
    for (k = 0; k < M; ++k) {
        st = vb__dem_place(prof, &cdf, Rc, d, g, k, M, uniform01, rng, xyz, vel, head, next);
        if (st != VB_OK) break;
    }
    /* the k placed centres to the caller's units (placement ran in units of d: scale-free checks) */
    for (i = 0; i < 3L * k; ++i) xyz[i] *= d;
    /* d or g so large that a position or a speed overflows: out of range, never ok with infinities */
    for (i = 0; i < 3L * k && st == VB_OK; ++i)
        if (!vb__finite(xyz[i]) || !vb__finite(vel[i])) st = VB_ERR_INVALID_ARGUMENT;
    return st;
}
#endif /* VB_NO_DEM */

#ifdef __cplusplus
}
#endif
#endif /* VIBROBED_IMPLEMENTATION */

/* ------------------------------------------------------------------------------------------------
   LICENCE
   ------------------------------------------------------------------------------------------------
   MIT License

   Copyright (c) 2026 the vibrobed authors

   Permission is hereby granted, free of charge, to any person obtaining a copy of this software and associated
   documentation files (the "Software"), to deal in the Software without restriction, including without limitation the
   rights to use, copy, modify, merge, publish, distribute, sublicense, and/or sell copies of the Software, and to permit
   persons to whom the Software is furnished to do so, subject to the following conditions:

   The above copyright notice and this permission notice shall be included in all copies or substantial portions of the
   Software.

   THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING BUT NOT LIMITED TO THE
   WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR
   COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR
   OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.
*/
