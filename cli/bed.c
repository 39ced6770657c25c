/* The bed (cli/bed.h): vb_params from the options, with the SI inputs kept for the "physical" object, and
   what vb_physical_assess says about them. */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "bed.h"

#include <math.h>
#include <string.h>

#include "cache.h"
#include "output.h"

/* What vb_physical_assess says about the physical inputs (and, after a solve, its result): printed as
   "implausible" beside the warnings (and in an error line), or empty. */
static char g_implausible[1024];

const char *cli_implausible(void)
{
    return g_implausible;
}

/* The bed's physical inputs as the library's vb_physical (a base not given: no frequency, no amplitude). */
static vb_physical phys_of(const cli_bed *b)
{
    vb_physical ph = vb_physical_default();
    ph.d = b->ph.d;
    ph.R = b->ph.R > 0.0 ? b->ph.R : b->p.R * b->ph.d;
    ph.g = b->ph.g;
    ph.H = b->ph.H;
    ph.freq = b->ph.have_base ? b->ph.freq : 0.0;
    ph.amp = b->ph.have_base ? b->ph.amp : 0.0;
    ph.N = b->p.N;
    return ph;
}

/* Assess the physical inputs (r: a solved bed, whose height is judged too and whose warnings get
   implausible_input; or NULL): the bits, and the message in g_implausible. Nothing without --d. */
int phys_assess(const cli_bed *b, vb_result *r)
{
    vb_physical ph;
    g_implausible[0] = '\0';
    if (!b->ph.have) return 0;
    ph = phys_of(b);
    return vb_physical_assess(&ph, r, g_implausible, (int)sizeof g_implausible);
}

/* --input wh-table | sine need a table for the run's e_b, built once (Warr-Huntley's in a fraction of a
   millisecond; the sine's cached, above) and shared read-only. */
static vb_ie_table g_table;
int attach_table(vb_params *p)
{
    int st;
    if (p->input != VB_INPUT_WH_TABLE && p->input != VB_INPUT_SINE) return 0;
    if (!(p->e_b > 0.0 && p->e_b <= 1.0)) return 0; /* reported by the parameter check */
    st = p->input == VB_INPUT_SINE ? ie_table_cached(&g_table, VB_IE_SINE, p->e_b)
                                   : vb_ie_table_init(&g_table, VB_IE_WARR_HUNTLEY, p->e_b);
    if (st != VB_OK) return fail("invalid_argument", "cannot build the energy-input table for this e_b");
    p->ie_table = &g_table;
    return 0;
}


/* The options that set vb_params fields directly (the defaults are vb_params_default()'s). */
static int model_params(const cli_args *a, vb_params *p)
{
    static const vb_second_check second[] = {VB_SECOND_AUTO, VB_SECOND_ALWAYS, VB_SECOND_NEVER};
    *p = vb_params_default();
    if (a->given[S_N]) p->N = a->num[S_N];
    if (a->given[S_R]) p->R = a->num[S_R];
    if (a->given[S_V]) p->V = a->num[S_V];
    if (a->given[S_E]) p->e = a->num[S_E];
    if (a->given[S_EW]) p->e_w = a->num[S_EW];
    if (a->given[S_EB]) p->e_b = a->num[S_EB];
    if (a->given[S_ELID]) p->e_lid = a->num[S_ELID];
    p->flux = (vb_flux_law)a->choice[S_FLUX];
    p->input = (vb_energy_input)a->choice[S_INPUT];
    p->eos = (vb_eos)a->choice[S_EOS];
    p->wall_loss = (vb_wall_loss)a->choice[S_WALL];
    p->top = (vb_top)a->choice[S_TOP];
    p->second_check = second[a->choice[S_SECOND]];
    p->branch = (vb_branch)a->choice[S_BRANCH];
    p->integrator = (vb_integrator)a->choice[S_INTEGRATOR];
    p->lid = a->given[S_LID];
    if (a->given[S_GUESS] && !parse_guess(a->text[S_GUESS], p))
        return fail("invalid_argument", "option --guess needs ETA0,T0 (0 < ETA0 < 1/4, T0 > 0) or ETA0,T0,J00,J01,J10,J11");
    if (a->given[S_SENS] && (p->sensitivity = vb_param_mask_parse(a->text[S_SENS])) < 0)
        return failf("invalid_argument", "option --sensitivity needs all, or a comma list of V, N, R, e, ew, eb (got '%s')",
                     a->text[S_SENS]);
    vb_params_preset(p, (vb_preset)a->choice[S_PRESET]); /* explicit --rtol and --ztop win over the preset */
    if (a->given[S_RTOL]) p->rtol = a->num[S_RTOL];
    if (a->given[S_ZTOP]) p->z_top = a->num[S_ZTOP];
    return 0;
}

/* Numbers derived from the SI inputs that would overflow or vanish are refused here, before any solve:
   g d, omega and A0 omega^2 must be finite and positive. */
static int phys_check(const cli_phys *ph)
{
    double omega = 2.0 * CLI_PI * ph->freq;
    if (!(ph->g * ph->d > 0.0 && isfinite(ph->g * ph->d)))
        return failf("invalid_argument", "--g %g and --d %g: g d is not a finite positive number", ph->g, ph->d);
    if (ph->have_base && !(isfinite(omega * omega * ph->amp) && omega * ph->amp > 0.0))
        return failf("invalid_argument", "--freq %g and --amp %g: the base's peak acceleration A0 omega^2 overflows or vanishes",
                     ph->freq, ph->amp);
    return 0;
}

/* Physical inputs given in part: the error naming the ones missing (and the ones given). The exit code. */
static int phys_missing(const cli_args *a)
{
    static const struct {
        int slot;
        const char *name, *what;
    } need[] = {{S_D, "--d", "the grain diameter"},
                {S_RDIM, "--Rdim", "the cell radius"},
                {S_FREQ, "--freq", "the base frequency"},
                {S_AMP, "--amp", "the base amplitude"}};
    char missing[192], given[64];
    size_t m = 0, g = 0;
    int i, k = 0;
    missing[0] = given[0] = '\0';
    for (i = 0; i < 4; ++i) {
        if (a->given[need[i].slot]) {
            g += (size_t)snprintf(given + g, sizeof given - g, "%s%s", g ? " " : "", need[i].name);
        } else {
            m += (size_t)snprintf(missing + m, sizeof missing - m, "%s%s (%s)", m ? ", " : "", need[i].name, need[i].what);
            ++k;
        }
    }
    if (a->given[S_G]) g += (size_t)snprintf(given + g, sizeof given - g, "%s--g", g ? " " : "");
    if (a->given[S_HDIM]) snprintf(given + g, sizeof given - g, "%s--Hdim", g ? " " : "");
    return failf("invalid_argument", "physical inputs need all of --d --Rdim --freq --amp (and optionally --g, --Hdim): "
                 "%s %s missing (given: %s)", missing, k > 1 ? "are" : "is", given);
}

/* solve, profile, init: --d --Rdim --freq --amp [--g] [--Hdim] give R*, V* (and a lid) through
   vb_params_from_physical, with vb_physical_default()'s gravity. */
static int phys_base(const cli_args *a, cli_bed *b)
{
    vb_physical ph = vb_physical_default();
    int st;
    if (a->given[S_R] && !a->given[S_RDIM] && !a->given[S_V])
        return failf("invalid_argument", "--R is the cell radius in grain diameters (R* = R/d); with --d the radius in metres "
                     "is --Rdim (did you mean --Rdim %g?)", a->num[S_R]);
    if (a->given[S_R] || a->given[S_V])
        return fail("invalid_argument", "give either --R/--V or the physical --d --Rdim --freq --amp [--g], not both");
    if (!a->given[S_D] || !a->given[S_RDIM] || !a->given[S_FREQ] || !a->given[S_AMP]) return phys_missing(a);
    ph.d = b->ph.d;
    ph.R = b->ph.R = a->num[S_RDIM];
    ph.freq = b->ph.freq = a->num[S_FREQ];
    ph.amp = b->ph.amp = a->num[S_AMP];
    ph.g = b->ph.g;
    ph.H = b->ph.H;
    ph.N = b->p.N;
    ph.e = b->p.e;
    ph.e_w = b->p.e_w;
    ph.e_b = b->p.e_b;
    ph.e_lid = b->p.e_lid;
    b->ph.have_base = 1;
    if ((st = phys_check(&b->ph)) != 0) return st;
    if (vb_physical_assess(&ph, NULL, g_implausible, (int)sizeof g_implausible) & VB_IMPLAUSIBLE_NO_FIT)
        return fail("invalid_argument", g_implausible);
    st = vb_params_from_physical(&ph, &b->p);
    if (st == VB_ERR_NOT_FLUIDIZED) {
        double omega = 2.0 * CLI_PI * ph.freq;
        return failf("not_fluidized", "the base's peak acceleration A0 omega^2 = %.4g g does not exceed g: a resting "
                     "grain never leaves it", ph.amp * omega * omega / ph.g);
    }
    return st == VB_OK ? 0 : fail_status(st);
}

/* A lid at H above the base (H > d), where vb_params_from_physical puts it: p->z_top (the highest centre
   touches the lid) and p->lid. Not every command has the base as an input (target finds it, scaling grids
   it), so a stand-in base that lifts the grains is passed, and only the top is taken. The library's status. */
static int lid_top(double H, double d, vb_params *p)
{
    vb_physical ph = vb_physical_default();
    vb_params q = *p;
    int st;
    ph.d = d;
    ph.R = d; /* a cell the bead fits */
    ph.H = H;
    ph.g = 0.0; /* 9.81 */
    ph.freq = 1.0;
    ph.amp = 1.0; /* A0 omega^2 = 39.5 m/s^2 > g */
    if ((st = vb_params_from_physical(&ph, &q)) != VB_OK) return st;
    p->z_top = q.z_top;
    p->lid = q.lid;
    return VB_OK;
}

double lid_height(const cli_phys *ph, const vb_params *p)
{
    if (ph->H > 0.0) return ph->H;
    return p->lid ? (p->z_top + 1.0) * ph->d : 0.0; /* z_top = H/d - 1, vb_params_from_physical's rule, inverted */
}

/* The SI options of every command: the grain diameter, gravity, a lid (--Hdim), the cell (--Rdim), the base
   (solve, profile, init). Target's base amplitude is its answer (see cmd_target). */
static int phys_inputs(const cli_args *a, cli_bed *b)
{
    /* fit takes the base in SI as solve does when it is given (a start for a fitted V*, else the bed's) */
    int full = has_word("solve profile init", a->cmd) || (strcmp(a->cmd, "fit") == 0 && (a->given[S_FREQ] || a->given[S_AMP]));
    int init = strcmp(a->cmd, "init") == 0, st;
    cli_phys *ph = &b->ph;
    ph->have = a->given[S_D];
    ph->d = a->num[S_D];
    ph->g = a->given[S_G] ? a->num[S_G] : vb_physical_default().g;
    if (!ph->have) {
        if (init) return fail("invalid_argument", "init needs --d (the grain diameter), positive");
        if (!(a->given[S_RDIM] || a->given[S_FREQ] || a->given[S_AMP] || a->given[S_G] || a->given[S_HDIM])) return 0;
        if (full) return phys_missing(a);
        return failf("invalid_argument", "%s needs --d (the grain diameter): --d is missing",
                     a->given[S_RDIM] ? "--Rdim" : a->given[S_FREQ] ? "--freq" : a->given[S_G] ? "--g" : "--Hdim");
    }
    if (a->given[S_HDIM]) {
        if (a->given[S_ZTOP]) return fail("invalid_argument", "give either --Hdim (the lid's height) or --ztop, not both");
        if (!(a->num[S_HDIM] > ph->d))
            return fail("invalid_argument", "--Hdim (the lid's height above the base) must exceed the grain diameter --d");
        ph->H = a->num[S_HDIM];
        if ((st = lid_top(ph->H, ph->d, &b->p)) != VB_OK) return fail_status(st);
    }
    /* solve and profile take the base in SI units or not at all (--d alone is a mistake); init may */
    if (full && (!init || a->given[S_RDIM] || a->given[S_FREQ] || a->given[S_AMP])) return phys_base(a, b);
    if (a->given[S_RDIM]) {
        if (a->given[S_R]) return fail("invalid_argument", "give either --R or --Rdim with --d, not both");
        ph->R = a->num[S_RDIM];
        b->p.R = ph->R / ph->d;
    }
    return phys_check(ph);
}

/* Everything a solving command needs; V_free: V* is not an input (target's answer, scaling's grid). */
int build_bed(const cli_args *a, cli_bed *b, int V_free)
{
    vb_params chk;
    const char *why;
    int st;
    memset(b, 0, sizeof *b);
    b->repeat = a->given[S_REPEAT] ? (long)a->num[S_REPEAT] : 1;
    if ((st = model_params(a, &b->p)) != 0) return st;
    if ((st = phys_inputs(a, b)) != 0) return st;
    if (!b->ph.R && b->ph.have) b->ph.R = b->p.R * b->ph.d;
    if (phys_assess(b, NULL) & VB_IMPLAUSIBLE_NO_FIT) return fail("invalid_argument", g_implausible);
    if (b->p.lid && b->p.z_top == VB_ZTOP_OPEN)
        return fail("invalid_argument", "--lid needs a lid height: --ztop Z (or --Hdim H with --d)");
    if (a->given[S_ELID] && !b->p.lid)
        return fail("invalid_argument", "--elid is the restitution of a lid: give --lid with --ztop, or --Hdim");
    if (a->given[S_ELID] && !(a->num[S_ELID] > 0.0 && a->num[S_ELID] <= 1.0))
        return fail("invalid_argument", "--elid (grain-lid restitution) must lie in (0, 1]");
    if ((st = attach_table(&b->p)) != 0) return st;
    chk = b->p;
    if (V_free) chk.V = 1.0;
    if ((why = vb_params_problem(&chk)) != NULL) {
        if (b->ph.have && chk.z_top == VB_ZTOP_OPEN)
            return failf("invalid_argument", "%s (the physical inputs give R* = %g, V* = %g, an open cell)", why, chk.R,
                         chk.V);
        if (b->ph.have)
            return failf("invalid_argument", "%s (the physical inputs give R* = %g, V* = %g, z_top = %g)", why, chk.R,
                         chk.V, chk.z_top);
        return fail("invalid_argument", why);
    }
    return 0;
}

