/* The Python module vibrobed: the library's solve, profile, target, sweep and fit with the CLI's option names
   as keywords and the CLI's JSON keys as attributes (cli/options.c, cli/results.c are the reference). The
   library is compiled into this unit (VIBROBED_STATIC: a private copy). Solves run with the GIL released. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#define VIBROBED_STATIC
#define VIBROBED_IMPLEMENTATION
#include "vibrobed.h"

#include <math.h>
#include <stdio.h>
#include <stdarg.h>
#include <string.h>
#include <time.h>
#include <stdint.h>
#include <sys/stat.h>

#include "lammps.h" /* cli/lammps.h: the LAMMPS input of init(lammps_in=...) */
#include "suggest.h" /* cli/suggest.h: "did you mean", as the CLI says it */
#include "fitnote.h" /* cli/fitnote.h: what a fit's warnings say, as the CLI says it */

#define PYVB_PI 3.14159265358979323846
#define PYVB_MAX_ROWS 1e7 /* profile: rows, as the CLI's */

static PyObject *g_error;     /* vibrobed.Error (a ValueError) */
static PyObject *g_result;    /* vibrobed.Result (a types.SimpleNamespace) */

/* ================================================================================================
   KEYWORDS: the CLI's option names (a dash becomes an underscore), each for the functions named in cmds.
   ================================================================================================ */
enum { C_SOLVE = 1, C_PROFILE = 2, C_TARGET = 4, C_FIT = 8, C_SWEEP = 16, C_INIT = 32 };
#define C_MODEL (C_SOLVE | C_PROFILE | C_TARGET | C_FIT | C_SWEEP | C_INIT)
#define C_BASE (C_SOLVE | C_PROFILE | C_FIT | C_INIT) /* the base's SI inputs (init's optional) */

typedef enum { K_NUM, K_FLAG, K_CHOICE, K_TEXT, K_LIST } kw_kind;

enum {
    S_N, S_R, S_V, S_E, S_EW, S_EB, S_ELID, S_FLUX, S_INPUT, S_EOS, S_WALL, S_TOP, S_ZTOP, S_LID, S_RTOL, S_PRESET,
    S_SECOND, S_BRANCH, S_INTEGRATOR, S_GUESS, S_D, S_RDIM, S_FREQ, S_AMP, S_G, S_HDIM, S_DZ, S_ZM, S_TM, S_SENS,
    S_FITP, S_ZM_ERR, S_TM_ERR, S_ZM_M, S_ZM_M_ERR, S_DZ_M, S_ZLIST, S_RHO, S_M, S_SEED, S_OUT, S_LAMMPS_IN, S_FORCE,
    S_SETTLE, S_SAMPLE, S_DUMP_EVERY, S_OVERLAP, S_ETALIST, S_TLIST, S_ETA_ERR, S_T_ERR, S_COUNT
};

static const char *const PRESET_NAMES[] = {"default", "fast", "precise", "paper", NULL};
static const char *const SECOND_NAMES[] = {"auto", "always", "never", NULL};

typedef struct kw {
    const char *name;
    int cmds;
    kw_kind kind;
    int slot;
    int family; /* K_CHOICE: a vb_choice family, or -1 (PRESET_NAMES), -2 (SECOND_NAMES) */
} kw;

static const kw KEYWORDS[] = {
    {"N", C_MODEL, K_NUM, S_N, 0},
    {"R", C_MODEL, K_NUM, S_R, 0},
    {"V", C_MODEL, K_NUM, S_V, 0},
    {"e", C_MODEL, K_NUM, S_E, 0},
    {"ew", C_MODEL, K_NUM, S_EW, 0},
    {"eb", C_MODEL, K_NUM, S_EB, 0},
    {"elid", C_MODEL, K_NUM, S_ELID, 0},
    {"flux", C_MODEL, K_CHOICE, S_FLUX, VB_CHOICE_FLUX},
    {"input", C_MODEL, K_CHOICE, S_INPUT, VB_CHOICE_INPUT},
    {"eos", C_MODEL, K_CHOICE, S_EOS, VB_CHOICE_EOS},
    {"wall_loss", C_MODEL, K_CHOICE, S_WALL, VB_CHOICE_WALL_LOSS},
    {"top", C_MODEL, K_CHOICE, S_TOP, VB_CHOICE_TOP},
    {"ztop", C_MODEL, K_NUM, S_ZTOP, 0},
    {"lid", C_MODEL, K_FLAG, S_LID, 0},
    {"rtol", C_MODEL, K_NUM, S_RTOL, 0},
    {"preset", C_MODEL, K_CHOICE, S_PRESET, -1},
    {"second", C_MODEL, K_CHOICE, S_SECOND, -2},
    {"branch", C_MODEL, K_CHOICE, S_BRANCH, VB_CHOICE_BRANCH},
    {"integrator", C_MODEL, K_CHOICE, S_INTEGRATOR, VB_CHOICE_INTEGRATOR},
    {"guess", C_SOLVE | C_PROFILE | C_TARGET | C_FIT | C_INIT, K_LIST, S_GUESS, 0},
    {"rho", C_INIT, K_NUM, S_RHO, 0},
    {"M", C_INIT, K_NUM, S_M, 0},
    {"seed", C_INIT, K_NUM, S_SEED, 0},
    {"out", C_INIT, K_TEXT, S_OUT, 0},
    {"lammps_in", C_INIT, K_TEXT, S_LAMMPS_IN, 0},
    {"force", C_INIT, K_FLAG, S_FORCE, 0},
    {"settle", C_INIT, K_NUM, S_SETTLE, 0},
    {"sample", C_INIT, K_NUM, S_SAMPLE, 0},
    {"dump_every", C_INIT, K_NUM, S_DUMP_EVERY, 0},
    {"overlap", C_INIT, K_NUM, S_OVERLAP, 0},
    {"d", C_MODEL, K_NUM, S_D, 0},
    {"Rdim", C_MODEL, K_NUM, S_RDIM, 0},
    {"freq", C_BASE | C_TARGET, K_NUM, S_FREQ, 0},
    {"amp", C_BASE, K_NUM, S_AMP, 0},
    {"g", C_MODEL, K_NUM, S_G, 0},
    {"Hdim", C_MODEL, K_NUM, S_HDIM, 0},
    {"dz", C_PROFILE, K_NUM, S_DZ, 0},
    {"dz_m", C_PROFILE, K_NUM, S_DZ_M, 0},
    {"z", C_PROFILE | C_FIT, K_LIST, S_ZLIST, 0}, /* fit: a measured profile's heights */
    {"zm", C_TARGET | C_FIT, K_NUM, S_ZM, 0},
    {"Tm", C_TARGET | C_FIT, K_NUM, S_TM, 0},
    {"sensitivity", C_SOLVE | C_SWEEP, K_TEXT, S_SENS, 0},
    {"fit", C_FIT, K_TEXT, S_FITP, 0},
    {"zm_err", C_FIT, K_NUM, S_ZM_ERR, 0},
    {"Tm_err", C_FIT, K_NUM, S_TM_ERR, 0},
    {"zm_m", C_FIT | C_TARGET, K_NUM, S_ZM_M, 0},
    {"zm_m_err", C_FIT, K_NUM, S_ZM_M_ERR, 0},
    {"eta", C_FIT, K_LIST, S_ETALIST, 0},
    {"T", C_FIT, K_LIST, S_TLIST, 0},
    {"eta_err", C_FIT, K_LIST, S_ETA_ERR, 0}, /* one number for every point, or one per point */
    {"T_err", C_FIT, K_LIST, S_T_ERR, 0},
};
#define N_KEYWORDS ((int)(sizeof KEYWORDS / sizeof KEYWORDS[0]))

/* What the keywords gave. Lists (guess, z, and sweep's N and V) are Python sequences turned into doubles. */
typedef struct args {
    int cmd;
    int given[S_COUNT];
    double num[S_COUNT];
    int choice[S_COUNT];
    char text[S_COUNT][1024];
    double *list[S_COUNT];
    Py_ssize_t nlist[S_COUNT];
} args;

static void args_free(args *a)
{
    int k;
    for (k = 0; k < S_COUNT; ++k) PyMem_Free(a->list[k]);
    memset(a->list, 0, sizeof a->list);
}

/* Raise vibrobed.Error(message) with .status (and .N_max, .err_N_max, .N_max_kind when known). */
static PyObject *raise_error(const char *status, const char *message, const vb_result *r)
{
    PyObject *exc = PyObject_CallFunction(g_error, "s", message);
    if (!exc) return NULL;
    {
        PyObject *s = PyUnicode_FromString(status);
        if (s) PyObject_SetAttrString(exc, "status", s);
        Py_XDECREF(s);
    }
    if (r && r->N_max > 0.0) {
        PyObject *v = PyFloat_FromDouble(r->N_max), *ev = PyFloat_FromDouble(r->err_N_max);
        PyObject *kind = PyUnicode_FromString(r->N_max_kind == VB_CAPACITY_BOUND ? "bound" : "fold");
        if (v) PyObject_SetAttrString(exc, "N_max", v);
        if (ev) PyObject_SetAttrString(exc, "err_N_max", ev);
        if (kind) PyObject_SetAttrString(exc, "N_max_kind", kind);
        Py_XDECREF(v);
        Py_XDECREF(ev);
        Py_XDECREF(kind);
    } else {
        PyObject_SetAttrString(exc, "N_max", Py_None);
    }
    { /* a refusal's warnings (top_unconverged: its capacity moves with the tolerance), as the CLI's key */
        PyObject *w = PyList_New(0);
        int k;
        for (k = 0; w && r && k < 30; ++k)
            if ((r->warnings & (1 << k)) && vb_warning_name(1 << k)) {
                PyObject *s = PyUnicode_FromString(vb_warning_name(1 << k));
                if (s) PyList_Append(w, s);
                Py_XDECREF(s);
            }
        if (w) PyObject_SetAttrString(exc, "warnings", w);
        Py_XDECREF(w);
    }
    PyErr_Clear();
    PyErr_SetObject(g_error, exc);
    Py_DECREF(exc);
    return NULL;
}

static PyObject *raise_invalid(const char *message)
{
    return raise_error("invalid_argument", message, NULL);
}

static PyObject *raise_invalidf(const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return raise_invalid(msg);
}

/* A sequence (or one number) of finite floats into a new array; 0, or -1 with an exception. */
static int to_doubles(PyObject *o, const char *name, double **out, Py_ssize_t *n)
{
    PyObject *seq;
    Py_ssize_t i, len;
    *out = NULL;
    *n = 0;
    if (PyNumber_Check(o) && !PyUnicode_Check(o) && !PySequence_Check(o)) {
        double x = PyFloat_AsDouble(o);
        if (x == -1.0 && PyErr_Occurred()) return -1;
        if (!(*out = PyMem_Malloc(sizeof(double)))) return PyErr_NoMemory(), -1;
        (*out)[0] = x;
        *n = 1;
        return 0;
    }
    seq = PySequence_Fast(o, "");
    if (!seq) {
        PyErr_Format(PyExc_TypeError, "%s: a number or a sequence of numbers is needed", name);
        return -1;
    }
    len = PySequence_Fast_GET_SIZE(seq);
    if (!(*out = PyMem_Malloc(sizeof(double) * (size_t)(len > 0 ? len : 1)))) {
        Py_DECREF(seq);
        PyErr_NoMemory();
        return -1;
    }
    for (i = 0; i < len; ++i) {
        double x = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
        if (x == -1.0 && PyErr_Occurred()) {
            Py_DECREF(seq);
            PyErr_Format(PyExc_TypeError, "%s: item %zd is not a number", name, i);
            return -1;
        }
        (*out)[i] = x;
    }
    Py_DECREF(seq);
    *n = len;
    return 0;
}

/* The words of a choice keyword, ", "-joined, for messages. */
static void choice_words(int family, char *out, size_t size)
{
    size_t n = 0;
    int i, count;
    out[0] = 0;
    if (family < 0) {
        const char *const *names = family == -1 ? PRESET_NAMES : SECOND_NAMES;
        for (i = 0; names[i] && n < size; ++i) n += (size_t)snprintf(out + n, size - n, "%s%s", i ? ", " : "", names[i]);
        return;
    }
    count = vb_choice_count((vb_choice)family);
    for (i = 0; i < count && n < size; ++i)
        n += (size_t)snprintf(out + n, size - n, "%s%s", i ? ", " : "", vb_choice_name((vb_choice)family, i));
}

static int parse_choice(const kw *k, const char *word)
{
    int i;
    if (k->family >= 0) return vb_choice_parse((vb_choice)k->family, word);
    {
        const char *const *names = k->family == -1 ? PRESET_NAMES : SECOND_NAMES;
        for (i = 0; names[i]; ++i)
            if (strcmp(names[i], word) == 0) return i;
    }
    return -1;
}

static const char *cmd_name(int cmd)
{
    return cmd == C_SOLVE ? "solve" : cmd == C_PROFILE ? "profile" : cmd == C_TARGET ? "target" : cmd == C_FIT ? "fit"
           : cmd == C_INIT ? "init" : "sweep";
}

/* The keywords into a; skip: names the function takes itself (sweep's N and V). 0, or -1 with an exception. */
static int parse_kwargs(PyObject *kwargs, int cmd, args *a, const char *const *skip)
{
    PyObject *key, *value;
    Py_ssize_t pos = 0;
    memset(a, 0, sizeof *a);
    a->cmd = cmd;
    if (!kwargs) return 0;
    while (PyDict_Next(kwargs, &pos, &key, &value)) {
        const char *name = PyUnicode_AsUTF8(key);
        const kw *k = NULL;
        int i, skipped = 0;
        if (!name) return -1;
        for (i = 0; skip && skip[i]; ++i)
            if (strcmp(skip[i], name) == 0) skipped = 1;
        if (skipped) continue;
        for (i = 0; i < N_KEYWORDS; ++i)
            if (strcmp(KEYWORDS[i].name, name) == 0) k = &KEYWORDS[i];
        if (!k || !(k->cmds & cmd)) {
            const char *cands[N_KEYWORDS], *best;
            int nc = 0;
            for (i = 0; i < N_KEYWORDS; ++i)
                if (KEYWORDS[i].cmds & cmd) cands[nc++] = KEYWORDS[i].name;
            best = closest_word(name, cands, nc); /* the CLI's rule (cli/suggest.c) */
            if (k) {
                /* the functions it belongs to, as the CLI names the commands an option belongs to */
                char owners[96] = "";
                int c;
                for (c = 1; c <= C_INIT; c <<= 1)
                    if (k->cmds & c) {
                        size_t l = strlen(owners);
                        snprintf(owners + l, sizeof owners - l, "%s%s()", l ? ", " : "", cmd_name(c));
                    }
                PyErr_Format(PyExc_TypeError, "%s() takes no keyword '%s': it is an argument of %s%s", cmd_name(cmd), name,
                             owners, strcmp(name, "rho") == 0 ? " (the grains' density matters only for the LAMMPS files; "
                                                                "the model does not depend on it)" : "");
            }
            else if (best) PyErr_Format(PyExc_TypeError, "%s() got an unknown keyword '%s' (did you mean '%s'?)", cmd_name(cmd), name, best);
            else PyErr_Format(PyExc_TypeError, "%s() got an unknown keyword '%s'", cmd_name(cmd), name);
            return -1;
        }
        if (value == Py_None) continue; /* None: as if not given */
        a->given[k->slot] = 1;
        switch (k->kind) {
        case K_NUM:
            if (k->slot == S_ZTOP && PyUnicode_Check(value)) {
                const char *w = PyUnicode_AsUTF8(value);
                if (!w) return -1;
                if (strcmp(w, "open") && strcmp(w, "auto")) {
                    raise_invalidf("ztop: '%s' is neither a number nor open (auto)", w);
                    return -1;
                }
                a->num[k->slot] = VB_ZTOP_OPEN;
                break;
            }
            if (PyBool_Check(value) || !PyNumber_Check(value)) {
                PyErr_Format(PyExc_TypeError, "%s must be a number", name);
                return -1;
            }
            a->num[k->slot] = PyFloat_AsDouble(value);
            if (PyErr_Occurred()) return -1;
            if (!isfinite(a->num[k->slot])) {
                raise_invalidf("%s = %g is not a finite number", name, a->num[k->slot]);
                return -1;
            }
            break;
        case K_FLAG:
            a->given[k->slot] = PyObject_IsTrue(value);
            if (a->given[k->slot] < 0) return -1;
            break;
        case K_CHOICE:
        case K_TEXT: {
            const char *w;
            PyObject *joined = NULL;
            if ((k->slot == S_OUT || k->slot == S_LAMMPS_IN) && !PyUnicode_Check(value)) { /* a path */
                if (!(joined = PyOS_FSPath(value))) return -1;
                value = joined;
            } else if (k->kind == K_TEXT && !PyUnicode_Check(value)) { /* a list of words: "V,ew" */
                PyObject *sep = PyUnicode_FromString(",");
                if (!sep) return -1;
                joined = PyUnicode_Join(sep, value);
                Py_DECREF(sep);
                if (!joined) {
                    PyErr_Format(PyExc_TypeError, "%s must be a string or a list of strings", name);
                    return -1;
                }
                value = joined;
            }
            if (!PyUnicode_Check(value)) {
                Py_XDECREF(joined);
                PyErr_Format(PyExc_TypeError, "%s must be a string", name);
                return -1;
            }
            w = PyUnicode_AsUTF8(value);
            if (!w) {
                Py_XDECREF(joined);
                return -1;
            }
            if (k->kind == K_TEXT) {
                if (strlen(w) >= sizeof a->text[0]) {
                    Py_XDECREF(joined);
                    raise_invalidf("%s: '%.40s...' is too long", name, w);
                    return -1;
                }
                strcpy(a->text[k->slot], w);
                Py_XDECREF(joined);
                break;
            }
            if ((a->choice[k->slot] = parse_choice(k, w)) < 0) {
                char words[256];
                choice_words(k->family, words, sizeof words);
                raise_invalidf("%s: '%s' is not one of %s", name, w, words);
                return -1;
            }
            break;
        }
        case K_LIST:
            if (to_doubles(value, name, &a->list[k->slot], &a->nlist[k->slot]) != 0) return -1;
            break;
        }
    }
    return 0;
}

/* ================================================================================================
   THE BED: vb_params from the keywords, as cli/bed.c builds it from the options.
   ================================================================================================ */
typedef struct phys {
    int have, have_base;
    double d, R, freq, amp, g, H;
} phys;

typedef struct bed {
    vb_params p;
    phys ph;
    char implausible[1024];
} bed;

/* The energy-input tables, built once per (kind, e_b) in this process and kept for its life (solves read them
   with the GIL released, so none is ever freed; about 8 KB each). The sine's takes a second or two; it is
   built with the GIL held, so two threads never build the same one. */
typedef struct table_entry {
    vb_ie_table t;
    struct table_entry *next;
} table_entry;
static table_entry *g_tables;

static int attach_table(vb_params *p)
{
    vb_ie_kind kind;
    table_entry *e;
    if (p->input != VB_INPUT_WH_TABLE && p->input != VB_INPUT_SINE) return 0;
    if (!(p->e_b > 0.0 && p->e_b <= 1.0)) return 0; /* the parameter check says so */
    kind = p->input == VB_INPUT_SINE ? VB_IE_SINE : VB_IE_WARR_HUNTLEY;
    for (e = g_tables; e; e = e->next)
        if (e->t.kind == (int)kind && e->t.e_b == p->e_b) {
            p->ie_table = &e->t;
            return 0;
        }
    if (!(e = PyMem_RawMalloc(sizeof *e))) return PyErr_NoMemory(), -1;
    if (vb_ie_table_init(&e->t, kind, p->e_b) != VB_OK) {
        PyMem_RawFree(e);
        raise_invalid("cannot build the energy-input table for this e_b");
        return -1;
    }
    e->next = g_tables;
    g_tables = e;
    p->ie_table = &e->t;
    return 0;
}

static vb_physical phys_of(const bed *b)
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

static int phys_assess(bed *b, vb_result *r)
{
    vb_physical ph;
    b->implausible[0] = 0;
    if (!b->ph.have) return 0;
    ph = phys_of(b);
    return vb_physical_assess(&ph, r, b->implausible, (int)sizeof b->implausible);
}


static int model_params(const args *a, vb_params *p)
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
    if (a->given[S_GUESS]) {
        const double *g = a->list[S_GUESS];
        Py_ssize_t n = a->nlist[S_GUESS];
        if (!((n == 2 || n == 6) && g[0] > 0.0 && g[0] < 0.25 && g[1] > 0.0 && isfinite(g[1]))) {
            raise_invalid("guess needs (eta0, T0) with 0 < eta0 < 1/4, T0 > 0, or (eta0, T0, J00, J01, J10, J11)");
            return -1;
        }
        p->guess_eta0 = g[0];
        p->guess_T0 = g[1];
        if (n == 6) {
            p->guess_jac[0][0] = g[2];
            p->guess_jac[0][1] = g[3];
            p->guess_jac[1][0] = g[4];
            p->guess_jac[1][1] = g[5];
        }
    }
    if (a->given[S_SENS] && (p->sensitivity = vb_param_mask_parse(a->text[S_SENS])) < 0) {
        raise_invalidf("sensitivity needs all, or a comma list of V, N, R, e, ew, eb (got '%s')", a->text[S_SENS]);
        return -1;
    }
    vb_params_preset(p, (vb_preset)a->choice[S_PRESET]);
    if (a->given[S_RTOL]) p->rtol = a->num[S_RTOL];
    if (a->given[S_ZTOP]) p->z_top = a->num[S_ZTOP];
    return 0;
}

static int phys_check(const phys *ph)
{
    double omega = 2.0 * PYVB_PI * ph->freq;
    if (!(ph->g * ph->d > 0.0 && isfinite(ph->g * ph->d)))
        return raise_invalidf("g %g and d %g: g d is not a finite positive number", ph->g, ph->d), -1;
    if (ph->have_base && !(isfinite(omega * omega * ph->amp) && omega * ph->amp > 0.0))
        return raise_invalidf("freq %g and amp %g: the base's peak acceleration A0 omega^2 overflows or vanishes",
                              ph->freq, ph->amp), -1;
    return 0;
}

static int phys_base(const args *a, bed *b)
{
    vb_physical ph = vb_physical_default();
    int st;
    if (a->given[S_R] || a->given[S_V])
        return raise_invalid("give either R/V or the physical d, Rdim, freq, amp [, g], not both"), -1;
    if (!a->given[S_D] || !a->given[S_RDIM] || !a->given[S_FREQ] || !a->given[S_AMP]) {
        char missing[64] = "";
        if (!a->given[S_D]) strcat(missing, " d");
        if (!a->given[S_RDIM]) strcat(missing, " Rdim");
        if (!a->given[S_FREQ]) strcat(missing, " freq");
        if (!a->given[S_AMP]) strcat(missing, " amp");
        return raise_invalidf("physical inputs need all of d, Rdim, freq, amp (and optionally g, Hdim); missing:%s", missing), -1;
    }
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
    if (phys_check(&b->ph) != 0) return -1;
    if (vb_physical_assess(&ph, NULL, b->implausible, (int)sizeof b->implausible) & VB_IMPLAUSIBLE_NO_FIT)
        return raise_invalid(b->implausible), -1;
    st = vb_params_from_physical(&ph, &b->p);
    if (st == VB_ERR_NOT_FLUIDIZED) {
        char msg[300];
        double omega = 2.0 * PYVB_PI * ph.freq;
        snprintf(msg, sizeof msg, "the base's peak acceleration A0 omega^2 = %.4g g does not exceed g: a resting grain "
                 "never leaves it", ph.amp * omega * omega / ph.g);
        return raise_error("not_fluidized", msg, NULL), -1;
    }
    if (st != VB_OK) return raise_error(vb_status_name(st), vb_status_string(st), NULL), -1;
    return 0;
}

static int lid_top(double H, double d, vb_params *p)
{
    vb_physical ph = vb_physical_default();
    vb_params q = *p;
    int st;
    ph.d = d;
    ph.R = d;
    ph.H = H;
    ph.g = 0.0;
    ph.freq = 1.0;
    ph.amp = 1.0;
    if ((st = vb_params_from_physical(&ph, &q)) != VB_OK) return st;
    p->z_top = q.z_top;
    p->lid = q.lid;
    return VB_OK;
}

static double lid_height(const phys *ph, const vb_params *p)
{
    if (ph->H > 0.0) return ph->H;
    return p->lid ? (p->z_top + 1.0) * ph->d : 0.0;
}

static int phys_inputs(const args *a, bed *b)
{
    int full = (a->cmd & C_BASE) != 0, st;
    if (a->cmd == C_INIT) full = a->given[S_RDIM] || a->given[S_FREQ] || a->given[S_AMP];
    phys *ph = &b->ph;
    ph->have = a->given[S_D];
    ph->d = a->num[S_D];
    ph->g = a->given[S_G] ? a->num[S_G] : vb_physical_default().g;
    if (!ph->have) {
        if (a->cmd == C_INIT) return raise_invalid("init needs d (the grain diameter, m), positive"), -1;
        if (!(a->given[S_RDIM] || a->given[S_FREQ] || a->given[S_AMP] || a->given[S_G] || a->given[S_HDIM])) return 0;
        if (full) return phys_base(a, b); /* names what is missing */
        return raise_invalid("Rdim, freq, g and Hdim need d (the grain diameter)"), -1;
    }
    if (!(ph->d > 0.0)) return raise_invalid("d (the grain diameter, m) must be positive"), -1;
    if (a->given[S_HDIM]) {
        if (a->given[S_ZTOP]) return raise_invalid("give either Hdim (the lid's height) or ztop, not both"), -1;
        if (!(a->num[S_HDIM] > ph->d))
            return raise_invalid("Hdim (the lid's height above the base) must exceed the grain diameter d"), -1;
        ph->H = a->num[S_HDIM];
        if ((st = lid_top(ph->H, ph->d, &b->p)) != VB_OK) return raise_error(vb_status_name(st), vb_status_string(st), NULL), -1;
    }
    if (full) return phys_base(a, b);
    if (a->given[S_RDIM]) {
        if (a->given[S_R]) return raise_invalid("give either R or Rdim with d, not both"), -1;
        if (!(a->num[S_RDIM] > 0.0)) return raise_invalid("Rdim (the cell radius, m) must be positive"), -1;
        ph->R = a->num[S_RDIM];
        b->p.R = ph->R / ph->d;
    }
    return phys_check(ph);
}

/* V_free: V* is not an input (target's answer, sweep's grid). 0, or -1 with vibrobed.Error set. */
static int build_bed(const args *a, bed *b, int V_free)
{
    vb_params chk;
    const char *why;
    memset(b, 0, sizeof *b);
    if (model_params(a, &b->p) != 0 || phys_inputs(a, b) != 0) return -1;
    if (!b->ph.R && b->ph.have) b->ph.R = b->p.R * b->ph.d;
    if (phys_assess(b, NULL) & VB_IMPLAUSIBLE_NO_FIT) return raise_invalid(b->implausible), -1;
    if (b->p.lid && b->p.z_top == VB_ZTOP_OPEN)
        return raise_invalid("lid needs a lid height: ztop=Z (or Hdim=H with d)"), -1;
    if (a->given[S_ELID] && !b->p.lid)
        return raise_invalid("elid is the restitution of a lid: give lid=True with ztop, or Hdim"), -1;
    if (a->given[S_ELID] && !(a->num[S_ELID] > 0.0 && a->num[S_ELID] <= 1.0))
        return raise_invalid("elid (grain-lid restitution) must lie in (0, 1]"), -1;
    if (attach_table(&b->p) != 0) return -1;
    chk = b->p;
    if (V_free) chk.V = 1.0;
    if ((why = vb_params_problem(&chk)) != NULL) {
        if (b->ph.have && chk.z_top == VB_ZTOP_OPEN)
            return raise_invalidf("%s (the physical inputs give R* = %g, V* = %g, an open cell)", why, chk.R, chk.V), -1;
        if (b->ph.have)
            return raise_invalidf("%s (the physical inputs give R* = %g, V* = %g, z_top = %g)", why, chk.R, chk.V, chk.z_top), -1;
        return raise_invalid(why), -1;
    }
    return 0;
}

/* A failed solve: vibrobed.Error with the CLI's message (cli/results.c fail_result). */
static PyObject *raise_result(const vb_result *r)
{
    char msg[400];
    snprintf(msg, sizeof msg, "%s", vb_status_string(r->status));
    if (r->N_max > 0.0 && r->status == VB_ERR_TOO_DENSE && r->N_max_kind == VB_CAPACITY_BOUND)
        snprintf(msg, sizeof msg, "no solution: the cell holds at most %.6g grains in this model (an upper bound on its "
                 "capacity, from the densest base it allows), fewer than N", r->N_max);
    else if (r->N_max > 0.0 && r->status == VB_ERR_TOO_DENSE)
        snprintf(msg, sizeof msg, "no solution: the cell holds at most %.10g +- %.2g grains in this model (its capacity, "
                 "where the curve of solutions folds), fewer than N", r->N_max, r->err_N_max);
    else if (r->N_max > 0.0 && r->N_max_kind == VB_CAPACITY_FOLD)
        snprintf(msg, sizeof msg, "%s; the bed's capacity is %.10g +- %.2g grains, and within about 1e-4 of it a solve "
                 "can fail", vb_status_string(r->status), r->N_max, r->err_N_max);
    return raise_error(vb_status_name(r->status), msg, r);
}

/* ================================================================================================
   RESULTS: the CLI's keys (cli/results.c) as attributes of a vibrobed.Result.
   ================================================================================================ */
/* d[key] = value, stealing value; -1 on failure */
static int put(PyObject *d, const char *key, PyObject *value)
{
    int st;
    if (!value) return -1;
    st = PyDict_SetItemString(d, key, value);
    Py_DECREF(value);
    return st;
}
#define PUT(d, key, v) \
    do { if (put(d, key, v) != 0) return -1; } while (0)
#define NUM(d, key, x) PUT(d, key, PyFloat_FromDouble(x))
#define INT(d, key, x) PUT(d, key, PyLong_FromLong((long)(x)))
#define BOOL(d, key, x) PUT(d, key, PyBool_FromLong((x) != 0))
#define STR(d, key, s) PUT(d, key, PyUnicode_FromString(s))
#define NONE(d, key) PUT(d, key, Py_NewRef(Py_None))

static vb_params params_in_force(const vb_params *p)
{
    vb_model m;
    if (vb_model_init(&m, p) == VB_ERR_INVALID_ARGUMENT) return *p;
    return m.p;
}

static int put_warnings(PyObject *d, int bits)
{
    PyObject *names = PyList_New(0), *msgs = PyDict_New();
    int k;
    if (!names || !msgs) {
        Py_XDECREF(names);
        Py_XDECREF(msgs);
        return -1;
    }
    for (k = 0; k < 30; ++k)
        if ((bits & (1 << k)) && vb_warning_name(1 << k)) {
            PyObject *s = PyUnicode_FromString(vb_warning_name(1 << k));
            if (!s || PyList_Append(names, s) != 0 || put(msgs, vb_warning_name(1 << k), PyUnicode_FromString(vb_warning_string(1 << k))) != 0) {
                Py_XDECREF(s);
                Py_DECREF(names);
                Py_DECREF(msgs);
                return -1;
            }
            Py_DECREF(s);
        }
    PUT(d, "warnings", names) ;
    PUT(d, "warning_messages", msgs);
    return 0;
}

static int put_solution(PyObject *d, const vb_params *p, const vb_result *r, double t_us, int profile_nodes,
                        const char *implausible)
{
    const vb_params use = params_in_force(p);
    PyObject *sub;
    STR(d, "status", "ok");
    NUM(d, "eta0", r->eta0);
    NUM(d, "T0", r->T0);
    NUM(d, "dT0", r->dT0);
    NUM(d, "zm", r->zm);
    NUM(d, "Tm", r->Tm);
    NUM(d, "N", r->N);
    INT(d, "n_rhs", r->work.n_rhs);
    INT(d, "n_rhs_last", r->n_rhs_last);
    INT(d, "n_shots", r->work.n_shots);
    NUM(d, "time_us", t_us);
    NUM(d, "err_zm", r->err_zm);
    NUM(d, "err_Tm", r->err_Tm);
    NUM(d, "flux_residual", r->flux_residual);
    NUM(d, "number_residual", r->number_residual);
    INT(d, "n_steps", r->work.n_steps);
    INT(d, "n_outer", r->n_outer);
    BOOL(d, "second_solution", r->second_solution);
    NUM(d, "rtol", use.rtol);
    INT(d, "profile_nodes", profile_nodes);
    PUT(d, "jac", Py_BuildValue("[dddd]", r->jac[0][0], r->jac[0][1], r->jac[1][0], r->jac[1][1]));
    PUT(d, "tangent_V", Py_BuildValue("[dd]", r->tangent_V[0], r->tangent_V[1]));
    PUT(d, "curvature_V", Py_BuildValue("[dd]", r->curvature_V[0], r->curvature_V[1]));
    PUT(d, "cubic_V", Py_BuildValue("[dd]", r->cubic_V[0], r->cubic_V[1]));
    PUT(d, "V_before", Py_BuildValue("[dd]", r->V_before[0], r->V_before[1]));
    if (r->has_zc) NUM(d, "zc", r->zc);
    else NONE(d, "zc");
    NUM(d, "eta_max", r->eta_max);
    if (r->second_solution && r->second_eta0 > 0.0) {
        if (!(sub = PyDict_New())) return -1;
        if (put(sub, "eta0", PyFloat_FromDouble(r->second_eta0)) || put(sub, "T0", PyFloat_FromDouble(r->second_T0)) ||
            put(sub, "zm", PyFloat_FromDouble(r->second_zm)) || put(sub, "Tm", PyFloat_FromDouble(r->second_Tm)) ||
            put(sub, "eta_max", PyFloat_FromDouble(r->second_eta_max))) {
            Py_DECREF(sub);
            return -1;
        }
        PUT(d, "second", sub);
    } else {
        NONE(d, "second");
    }
    if (p->z_top == VB_ZTOP_OPEN) STR(d, "ztop", "open");
    else NUM(d, "ztop", p->z_top);
    BOOL(d, "lid", p->lid);
    NUM(d, "top_weight", r->top_weight);
    NUM(d, "z_tail", r->z_tail);
    NUM(d, "trunc_zm", r->trunc_zm);
    NUM(d, "trunc_Tm", r->trunc_Tm);
    if (put_warnings(d, r->warnings) != 0) return -1;
    STR(d, "branch", r->branch == VB_BRANCH_DENSE ? "dense" : "loose");
    if (r->N_max > 0.0) {
        NUM(d, "N_max", r->N_max);
        NUM(d, "err_N_max", r->err_N_max);
    } else {
        NONE(d, "N_max");
    }
    BOOL(d, "second_possible", r->second_possible);
    if (r->N_max > 0.0) STR(d, "N_max_kind", r->N_max_kind == VB_CAPACITY_BOUND ? "bound" : "fold");
    else NONE(d, "N_max_kind");
    NUM(d, "kn_v_base", r->kn_v_base);
    NUM(d, "kn_r_base", r->kn_r_base);
    NUM(d, "kn_v_zm", r->kn_v_zm);
    NUM(d, "kn_r_zm", r->kn_r_zm);
    NUM(d, "mfp_base", r->mfp_base);
    NUM(d, "mfp_base_R", r->mfp_base / p->R);
    if (r->z_kn >= 0.0) NUM(d, "z_kn", r->z_kn);
    else NONE(d, "z_kn");
    NUM(d, "collisionless_share", r->collisionless_share);
    if (p->lid) {
        NUM(d, "e_lid", use.e_lid);
        NUM(d, "lid_loss", r->lid_loss);
    }
    if (implausible && implausible[0]) STR(d, "implausible", implausible);
    return 0;
}

static int put_physical(PyObject *d, const phys *ph, const vb_params *p, const vb_result *r)
{
    double omega = 2.0 * PYVB_PI * ph->freq, gd = ph->g * ph->d;
    PyObject *o;
    if (!ph->have) return 0;
    if (!(o = PyDict_New())) return -1;
#define PNUM(key, x) do { if (put(o, key, PyFloat_FromDouble(x)) != 0) { Py_DECREF(o); return -1; } } while (0)
    PNUM("d_m", ph->d);
    PNUM("R_m", ph->R);
    PNUM("g_m_s2", ph->g);
    if (p->lid) PNUM("H_m", lid_height(ph, p));
    if (ph->have_base) {
        PNUM("freq_Hz", ph->freq);
        PNUM("amp_m", ph->amp);
        PNUM("omega_rad_s", omega);
        PNUM("V_m_s", ph->amp * omega / sqrt(2.0));
        PNUM("v_peak_m_s", ph->amp * omega);
        PNUM("Gamma", ph->amp * omega * omega / ph->g);
    }
    if (r) {
        PNUM("zm_m", r->zm * ph->d);
        PNUM("zm_base_m", (r->zm + 0.5) * ph->d);
        PNUM("err_zm_m", r->err_zm * ph->d);
        PNUM("Tm_m2_s2", r->Tm * gd);
        PNUM("err_Tm_m2_s2", r->err_Tm * gd);
        PNUM("T0_m2_s2", r->T0 * gd);
        PNUM("mfp_base_m", r->mfp_base * ph->d);
    }
#undef PNUM
    PUT(d, "physical", o);
    return 0;
}

static int put_sensitivity(PyObject *d, const phys *ph, const vb_params *p, const vb_result *r)
{
    PyObject *o;
    int k;
    if (!p->sensitivity) return 0;
    if (!(o = PyDict_New())) return -1;
    for (k = 0; k < VB_PARAM_COUNT; ++k) {
        if (!(r->sens_mask & (1 << k))) continue;
        if (put(o, vb_choice_name(VB_CHOICE_PARAM, k),
                Py_BuildValue("{sdsdsdsdsdsd}", "zm", r->sens_zm[k], "err_zm", r->err_sens_zm[k], "Tm", r->sens_Tm[k],
                              "err_Tm", r->err_sens_Tm[k], "eta0", r->sens_eta0[k], "T0", r->sens_T0[k])) != 0) {
            Py_DECREF(o);
            return -1;
        }
    }
    PUT(d, "sensitivity", o);
    if (ph->have) {
        double gd = ph->g * ph->d, omega = 2.0 * PYVB_PI * ph->freq, dV_dA = omega / sqrt(2.0 * gd);
        static const char *const names[] = {"amp", "freq", "Rdim", "N", "e", "ew", "eb"};
        static const int from[] = {VB_PARAM_V, VB_PARAM_V, VB_PARAM_R, VB_PARAM_N, VB_PARAM_E, VB_PARAM_EW, VB_PARAM_EB};
        if (!(o = PyDict_New())) return -1;
        for (k = 0; k < 7; ++k) {
            int src = from[k];
            double f;
            if (!(r->sens_mask & (1 << src)) || (k <= 1 && !ph->have_base)) continue;
            f = k == 0 ? dV_dA : k == 1 ? 2.0 * PYVB_PI * ph->amp / sqrt(2.0 * gd) : k == 2 ? 1.0 / ph->d : 1.0;
            if (put(o, names[k],
                    Py_BuildValue("{sdsdsdsd}", "zm_m", r->sens_zm[src] * f * ph->d, "err_zm_m", r->err_sens_zm[src] * f * ph->d,
                                  "Tm_m2_s2", r->sens_Tm[src] * f * gd, "err_Tm_m2_s2", r->err_sens_Tm[src] * f * gd)) != 0) {
                Py_DECREF(o);
                return -1;
            }
        }
        PUT(d, "physical_sensitivity", o);
    }
    return 0;
}

/* vibrobed.Result(**d), consuming d */
static PyObject *make_result(PyObject *d)
{
    PyObject *empty, *r;
    if (!d) return NULL;
    if (!(empty = PyTuple_New(0))) {
        Py_DECREF(d);
        return NULL;
    }
    r = PyObject_Call(g_result, empty, d);
    Py_DECREF(empty);
    Py_DECREF(d);
    return r;
}

/* a list of doubles, or numpy.array of it when numpy imports */
static PyObject *array_of(const double *x, Py_ssize_t n)
{
    PyObject *list = PyList_New(n), *np, *arr;
    Py_ssize_t i;
    if (!list) return NULL;
    for (i = 0; i < n; ++i) {
        PyObject *v = PyFloat_FromDouble(x[i]);
        if (!v) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, i, v);
    }
    if (!(np = PyImport_ImportModule("numpy"))) {
        PyErr_Clear();
        return list;
    }
    arr = PyObject_CallMethod(np, "array", "O", list);
    Py_DECREF(np);
    Py_DECREF(list);
    return arr;
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec * 1e-3;
}

/* a solve with the GIL released */
static int solve_nogil(const vb_params *p, vb_result *r, vb_profile *prof, double *t_us)
{
    int st;
    double t0;
    Py_BEGIN_ALLOW_THREADS
    t0 = now_us();
    st = vb_solve(p, r, prof);
    *t_us = now_us() - t0;
    Py_END_ALLOW_THREADS
    return st;
}

/* ================================================================================================
   THE FUNCTIONS
   ================================================================================================ */
static PyObject *solve_common(PyObject *kwargs, int cmd)
{
    args a;
    bed b;
    vb_result r;
    vb_profile prof;
    vb_profile_node *nodes = NULL;
    double t_us = 0.0;
    PyObject *d = NULL, *out = NULL;
    int st;
    if (parse_kwargs(kwargs, cmd, &a, NULL) != 0 || build_bed(&a, &b, 0) != 0) goto done;
    if (!(nodes = PyMem_RawMalloc(sizeof *nodes * VB_MAX_STEPS))) {
        PyErr_NoMemory();
        goto done;
    }
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    if ((st = solve_nogil(&b.p, &r, &prof, &t_us)) != VB_OK) {
        raise_result(&r);
        goto done;
    }
    phys_assess(&b, &r);
    if (!(d = PyDict_New()) || put_solution(d, &b.p, &r, t_us, prof.count, b.implausible) != 0) goto done;
    if (put(d, "V", PyFloat_FromDouble(b.p.V)) || put(d, "R", PyFloat_FromDouble(b.p.R))) goto done;
    if (put_physical(d, &b.ph, &b.p, &r) != 0) goto done;
    if (cmd == C_SOLVE && put_sensitivity(d, &b.ph, &b.p, &r) != 0) goto done;
    if (cmd == C_PROFILE) {
        /* heights: z (a list), else every dz from 0 to the profile's end as the CLI's rows */
        static const char *const cols[] = {"z", "eta", "T", "kn_v", "kn_r", "mfp", "height_m", "T_m2_s2", "mfp_m"};
        double dz = a.given[S_DZ] ? a.num[S_DZ] : 0.25, zend, *v[9] = {0};
        Py_ssize_t n, i;
        int c, ok = 1, ncol = b.ph.have ? 9 : 6; /* with physical inputs the SI columns too, as the CLI's */
        if (a.given[S_DZ_M]) {
            if (a.given[S_DZ] || !b.ph.have || !(a.num[S_DZ_M] >= 0.01 * b.ph.d)) {
                raise_invalid(a.given[S_DZ] ? "give the step once: dz (in d) or dz_m (in m)"
                              : !b.ph.have ? "dz_m (a step in metres) needs d" : "dz_m is below a hundredth of a grain");
                goto done;
            }
            dz = a.num[S_DZ_M] / b.ph.d;
        } else if (a.given[S_DZ] && b.ph.have && a.num[S_DZ] < 0.01) {
            raise_invalidf("dz %g is in grain diameters (%g m here): for a step in metres give dz_m", a.num[S_DZ],
                           a.num[S_DZ] * b.ph.d);
            goto done;
        }
        zend = !prof.has_tail ? prof.z_top : b.p.z_top == VB_ZTOP_OPEN ? prof.z_c : fmax(b.p.z_top, prof.z_c);
        if (a.given[S_ZLIST]) {
            if (a.given[S_DZ]) {
                raise_invalid("give either z (the heights) or dz (their step), not both");
                goto done;
            }
            n = a.nlist[S_ZLIST];
        } else {
            if (!(dz > 0.0)) {
                raise_invalid("dz must be positive");
                goto done;
            }
            if (!(zend / dz <= PYVB_MAX_ROWS)) {
                raise_invalid("dz is too small for this z_top (over 10^7 rows)");
                goto done;
            }
            n = (Py_ssize_t)floor(zend / dz + 1e-9) + 1;
            if (put(d, "dz", PyFloat_FromDouble(dz))) goto done;
        }
        if (put(d, "n_rows", PyLong_FromSsize_t(n))) goto done;
        for (c = 0; c < ncol; ++c)
            if (!(v[c] = PyMem_Malloc(sizeof(double) * (size_t)(n > 0 ? n : 1)))) ok = 0;
        for (i = 0; ok && i < n; ++i) {
            double z = a.given[S_ZLIST] ? a.list[S_ZLIST][i] : (double)i * dz;
            if (!a.given[S_ZLIST] && z > zend) z = zend;
            v[0][i] = z;
            st = vb_profile_eval(&prof, z, &v[1][i], &v[2][i]);
            if (st != VB_OK) {
                char msg[200];
                snprintf(msg, sizeof msg, "z = %g: %s (the profile covers [0, %g])", z, vb_status_string(st),
                         prof.has_tail ? prof.tail_end : prof.z_top);
                raise_error(vb_status_name(st), msg, NULL);
                ok = 0;
                break;
            }
            v[3][i] = vb_knudsen_v(v[1][i], v[2][i]);
            v[4][i] = vb_knudsen_r(v[1][i], b.p.R);
            v[5][i] = vb_mean_free_path(v[1][i]);
            if (ncol == 9) {
                v[6][i] = z * b.ph.d;
                v[7][i] = v[2][i] * b.ph.g * b.ph.d;
                v[8][i] = v[5][i] * b.ph.d;
            }
        }
        if (!ok && !PyErr_Occurred()) PyErr_NoMemory();
        for (c = 0; ok && c < ncol; ++c)
            if (put(d, cols[c], array_of(v[c], n)) != 0) ok = 0;
        for (c = 0; c < 9; ++c) PyMem_Free(v[c]);
        if (!ok) goto done;
    }
    out = make_result(d);
    d = NULL;
done:
    Py_XDECREF(d);
    PyMem_RawFree(nodes);
    args_free(&a);
    return out;
}

static PyObject *py_solve(PyObject *self, PyObject *pos, PyObject *kwargs)
{
    (void)self;
    if (PyTuple_GET_SIZE(pos)) return PyErr_Format(PyExc_TypeError, "solve() takes keywords only (N=..., V=...)");
    return solve_common(kwargs, C_SOLVE);
}

static PyObject *py_profile(PyObject *self, PyObject *pos, PyObject *kwargs)
{
    (void)self;
    if (PyTuple_GET_SIZE(pos)) return PyErr_Format(PyExc_TypeError, "profile() takes keywords only (N=..., V=...)");
    return solve_common(kwargs, C_PROFILE);
}

static PyObject *py_target(PyObject *self, PyObject *pos, PyObject *kwargs)
{
    args a;
    bed b;
    vb_params op;
    vb_result r;
    PyObject *d = NULL, *out = NULL;
    double value, omega, t0 = 0.0, t_us = 0.0;
    int st, zm;
    (void)self;
    if (PyTuple_GET_SIZE(pos)) return PyErr_Format(PyExc_TypeError, "target() takes keywords only (zm=... or Tm=...)");
    if (parse_kwargs(kwargs, C_TARGET, &a, NULL) != 0) goto done;
    zm = a.given[S_ZM] || a.given[S_ZM_M];
    if (zm == a.given[S_TM] || (a.given[S_ZM] && a.given[S_ZM_M])) {
        raise_invalid("target needs exactly one of zm (or zm_m, in metres) and Tm");
        goto done;
    }
    if (a.given[S_ZM_M] && !(a.given[S_D] && a.num[S_D] > 0.0)) {
        raise_invalid("zm_m (a height in metres) needs d");
        goto done;
    }
    value = a.given[S_ZM_M] ? a.num[S_ZM_M] / a.num[S_D] : zm ? a.num[S_ZM] : a.num[S_TM];
    if (!(value > 0.0)) {
        raise_invalidf("%s must be positive", zm ? "zm" : "Tm");
        goto done;
    }
    if (a.given[S_FREQ] && !a.given[S_D]) {
        raise_invalid("the amplitude needs freq and d, both positive");
        goto done;
    }
    if (a.given[S_V] && !(a.num[S_V] > 0.0)) {
        raise_invalid("V (where the search starts) must be positive");
        goto done;
    }
    if (build_bed(&a, &b, 1) != 0) goto done;
    omega = 2.0 * PYVB_PI * a.num[S_FREQ];
    if (zm && b.p.lid && !(value < b.p.z_top)) {
        raise_invalidf("zm %g is at or above the lid (z_top %g): a bed's centre of mass lies below its lid", value, b.p.z_top);
        goto done;
    }
    if (a.given[S_FREQ]) {
        double lo, hi;
        if (!(a.num[S_FREQ] > 0.0)) {
            raise_invalid("freq must be positive");
            goto done;
        }
        lo = vb_amplitude_from_V(VB_TARGET_V_MIN, a.num[S_FREQ], b.ph.d, b.ph.g);
        hi = vb_amplitude_from_V(VB_TARGET_V_MAX, a.num[S_FREQ], b.ph.d, b.ph.g);
        if (!(lo > 0.0) || !isfinite(hi * omega * omega) || !isfinite(omega * hi)) {
            raise_invalidf("freq %g and d %g: the base amplitude A0 (or A0 omega^2) for V* in [%g, %g] overflows or vanishes",
                           a.num[S_FREQ], b.ph.d, VB_TARGET_V_MIN, VB_TARGET_V_MAX);
            goto done;
        }
    }
    op = b.p;
    Py_BEGIN_ALLOW_THREADS
    t0 = now_us();
    st = vb_solve_target(&b.p, zm ? VB_TARGET_ZM : VB_TARGET_TM, value, a.given[S_V] ? b.p.V : 0.0, &op, &r);
    t_us = now_us() - t0;
    Py_END_ALLOW_THREADS
    if (st == VB_ERR_TARGET_OUT_OF_REACH) {
        char msg[400];
        PyObject *exc, *type, *tb, *near;
        vb_result rn;
        int have_near, have_range;
        double V_lo = 0.0, lo = 0.0, V_hi = 0.0, hi = 0.0;
        Py_BEGIN_ALLOW_THREADS
        have_near = vb_solve(&op, &rn, NULL) == VB_OK;
        have_range = vb_target_range(&b.p, zm ? VB_TARGET_ZM : VB_TARGET_TM, &V_lo, &lo, &V_hi, &hi) == VB_OK;
        Py_END_ALLOW_THREADS
        if (have_near) {
            int n = snprintf(msg, sizeof msg, "the target %s %.6g is %s than any this bed reaches for V* in [1e-3, 1e3]: "
                             "the nearest reachable is %.6g, at V* = %.6g (z_m* = %.6g, T_m* = %.6g)", zm ? "z_m*" : "T_m*",
                             value, value < (zm ? rn.zm : rn.Tm) ? "lower" : "higher", zm ? rn.zm : rn.Tm, op.V, rn.zm, rn.Tm);
            if (have_range && n > 0 && (size_t)n < sizeof msg)
                snprintf(msg + n, sizeof msg - (size_t)n, "; reachable: %.6g (V* %.6g) to %.6g (V* %.6g)", lo, V_lo, hi, V_hi);
        } else
            snprintf(msg, sizeof msg, "%s (nearest reachable: V* = %.6g)", vb_status_string(st), op.V);
        raise_error(vb_status_name(st), msg, NULL);
        PyErr_Fetch(&type, &exc, &tb); /* the nearest reachable bed as attributes too, as the CLI's keys */
        PyErr_NormalizeException(&type, &exc, &tb);
        if (exc && (near = PyFloat_FromDouble(op.V))) {
            PyObject_SetAttrString(exc, "V_nearest", near);
            Py_DECREF(near);
        }
        if (exc && have_near) {
            PyObject *o;
            if ((o = PyFloat_FromDouble(rn.zm))) { PyObject_SetAttrString(exc, "zm_nearest", o); Py_DECREF(o); }
            if ((o = PyFloat_FromDouble(rn.Tm))) { PyObject_SetAttrString(exc, "Tm_nearest", o); Py_DECREF(o); }
            if (b.ph.have && (o = PyFloat_FromDouble(rn.zm * b.ph.d))) {
                PyObject_SetAttrString(exc, "zm_nearest_m", o);
                Py_DECREF(o);
            }
            if ((o = PyUnicode_FromString(value < (zm ? rn.zm : rn.Tm) ? "below" : "above"))) {
                PyObject_SetAttrString(exc, "side", o);
                Py_DECREF(o);
            }
            if (a.given[S_FREQ] && (o = PyFloat_FromDouble(vb_amplitude_from_V(op.V, a.num[S_FREQ], b.ph.d, b.ph.g)))) {
                PyObject_SetAttrString(exc, "amp_nearest", o);
                Py_DECREF(o);
            }
        }
        if (exc && have_range) { /* the reachable range, as the CLI's keys (amp_ with freq, zm_ in m with d) */
            const char *names[8];
            double vals[8];
            int i, nv = 4;
            names[0] = zm ? "zm_min" : "Tm_min";
            names[1] = zm ? "zm_max" : "Tm_max";
            names[2] = "V_min";
            names[3] = "V_max";
            vals[0] = lo;
            vals[1] = hi;
            vals[2] = V_lo;
            vals[3] = V_hi;
            if (a.given[S_FREQ]) {
                names[nv] = "amp_min";
                vals[nv++] = vb_amplitude_from_V(V_lo, a.num[S_FREQ], b.ph.d, b.ph.g);
                names[nv] = "amp_max";
                vals[nv++] = vb_amplitude_from_V(V_hi, a.num[S_FREQ], b.ph.d, b.ph.g);
            }
            if (zm && b.ph.have) {
                names[nv] = "zm_min_m";
                vals[nv++] = lo * b.ph.d;
                names[nv] = "zm_max_m";
                vals[nv++] = hi * b.ph.d;
            }
            for (i = 0; i < nv; ++i) {
                PyObject *o = PyFloat_FromDouble(vals[i]);
                if (o) {
                    PyObject_SetAttrString(exc, names[i], o);
                    Py_DECREF(o);
                }
            }
        }
        PyErr_Restore(type, exc, tb);
        goto done;
    }
    if (st != VB_OK) {
        raise_result(&r);
        goto done;
    }
    b.p = op;
    if (a.given[S_FREQ]) {
        b.ph.freq = a.num[S_FREQ];
        b.ph.amp = vb_amplitude_from_V(op.V, b.ph.freq, b.ph.d, b.ph.g);
        b.ph.have_base = 1;
        if (!(b.ph.amp * omega * omega > b.ph.g)) {
            char msg[400];
            snprintf(msg, sizeof msg, "V* = %.6g needs amplitude %.6g at %g Hz, whose peak acceleration A0 omega^2 = %.4g g "
                     "does not exceed g: a sinusoidal base cannot fluidize the bed there",
                     op.V, b.ph.amp, b.ph.freq, b.ph.amp * omega * omega / b.ph.g);
            raise_error("not_fluidized", msg, NULL);
            goto done;
        }
    }
    phys_assess(&b, &r);
    if (!(d = PyDict_New())) goto done;
    if (put(d, "target", PyUnicode_FromString(zm ? "zm" : "Tm")) || put(d, "value", PyFloat_FromDouble(value)) ||
        put(d, "V", PyFloat_FromDouble(op.V)))
        goto done;
    if (a.given[S_FREQ] && put(d, "amp", PyFloat_FromDouble(b.ph.amp))) goto done;
    if (put_solution(d, &op, &r, t_us, 0, b.implausible) != 0) goto done;
    if (put(d, "R", PyFloat_FromDouble(op.R)) || put_physical(d, &b.ph, &op, &r) != 0) goto done;
    out = make_result(d);
    d = NULL;
done:
    Py_XDECREF(d);
    args_free(&a);
    return out;
}

/* fit(fit='ew', zm=..., zm_err=..., Tm=..., Tm_err=...) to the bulk numbers (vb_fit), or fit(fit='e,ew', z=[...],
   eta=[...], eta_err=..., T=[...], T_err=...) to a measured profile (vb_fit_profile; an error is one number for
   every point or one per point), as `vibrobed fit`. */
static PyObject *py_fit(PyObject *self, PyObject *pos, PyObject *kwargs)
{
    args a;
    bed b;
    vb_params fitted;
    vb_fit_result fr;
    PyObject *d = NULL, *out = NULL, *o;
    double zm = 0.0, ezm = 0.0, Tm = 0.0, eTm = 0.0, t0 = 0.0, t_us = 0.0, *perr[2] = {NULL, NULL};
    vb_profile_node *nodes = NULL;
    vb_profile_data pd;
    int st, mask, k, nfit = 0, nmeas = 0, profile;
    (void)self;
    memset(&pd, 0, sizeof pd);
    if (PyTuple_GET_SIZE(pos)) return PyErr_Format(PyExc_TypeError, "fit() takes keywords only (fit='ew', zm=..., ...)");
    if (parse_kwargs(kwargs, C_FIT, &a, NULL) != 0) goto done;
    if (!a.given[S_FITP] || (mask = vb_param_mask_parse(a.text[S_FITP])) < 0) {
        raise_invalid("fit needs fit= with a comma list of V, N, R, e, ew, eb (the inputs to fit)");
        goto done;
    }
    for (k = 0; k < VB_PARAM_COUNT; ++k) nfit += (mask >> k) & 1;
    profile = a.given[S_ZLIST] || a.given[S_ETALIST] || a.given[S_TLIST] || a.given[S_ETA_ERR] || a.given[S_T_ERR];
    if (profile && (a.given[S_ZM] || a.given[S_ZM_M] || a.given[S_TM] || a.given[S_ZM_ERR] || a.given[S_ZM_M_ERR] || a.given[S_TM_ERR])) {
        raise_invalid("give the measurements once: a profile (z, eta, T) or the bulk numbers (zm, Tm)");
        goto done;
    }
    if (build_bed(&a, &b, 0) != 0) goto done;
    if (profile) {
        Py_ssize_t n = a.nlist[S_ZLIST], i;
        static const int val[2] = {S_ETALIST, S_TLIST}, err[2] = {S_ETA_ERR, S_T_ERR};
        static const char *const names[2] = {"eta", "T"};
        if (!a.given[S_ZLIST] || n == 0) {
            raise_invalid("a measured profile needs z= (its heights z*, from a resting grain's centre)");
            goto done;
        }
        if (nfit > 3) {
            raise_invalidf("fit=%s names %d inputs: a profile fits at most three", a.text[S_FITP], nfit);
            goto done;
        }
        for (k = 0; k < 2; ++k) {
            if (a.given[val[k]] != a.given[err[k]]) {
                raise_invalidf("%s needs its standard error %s_err (one number, or one per point), and %s_err needs %s",
                               names[k], names[k], names[k], names[k]);
                goto done;
            }
            if (!a.given[val[k]]) continue;
            if (a.nlist[val[k]] != n || (a.nlist[err[k]] != 1 && a.nlist[err[k]] != n)) {
                raise_invalidf("%s has %zd values and %s_err %zd for %zd heights: give one per height (the error may "
                               "be one number)", names[k], a.nlist[val[k]], names[k], a.nlist[err[k]], n);
                goto done;
            }
            if (!(perr[k] = PyMem_Malloc(sizeof(double) * (size_t)n))) {
                PyErr_NoMemory();
                goto done;
            }
            for (i = 0; i < n; ++i) {
                perr[k][i] = a.list[err[k]][a.nlist[err[k]] == 1 ? 0 : i];
                if (isfinite(a.list[val[k]][i]) && isfinite(perr[k][i]) && perr[k][i] > 0.0) ++nmeas; /* as the library */
            }
        }
        for (i = 0; i < n; ++i) {
            int used = 0;
            for (k = 0; k < 2; ++k)
                used |= perr[k] && isfinite(a.list[val[k]][i]) && isfinite(perr[k][i]) && perr[k][i] > 0.0;
            if (used && (!isfinite(a.list[S_ZLIST][i]) || a.list[S_ZLIST][i] < 0.0 || (b.p.z_top > 0.0 && a.list[S_ZLIST][i] > b.p.z_top))) {
                raise_invalidf("z[%zd] = %g is outside the cell's [0, %g] (z* = 0 is a resting grain's centre)", i,
                               a.list[S_ZLIST][i], b.p.z_top > 0.0 ? b.p.z_top : HUGE_VAL);
                goto done;
            }
        }
        if (nmeas == 0) {
            raise_invalid("a measured profile needs eta= and/or T= with their errors (eta_err, T_err > 0)");
            goto done;
        }
        pd.n = (int)n;
        pd.z = a.list[S_ZLIST];
        pd.eta = a.list[S_ETALIST];
        pd.err_eta = perr[0];
        pd.T = a.list[S_TLIST];
        pd.err_T = perr[1];
        /* 1 + fitted profiles, each of a shot's steps at most: always enough (calloc: pages touched as used) */
        if (!(nodes = (vb_profile_node *)PyMem_Calloc((size_t)(nfit + 1) * VB_MAX_STEPS, sizeof *nodes))) {
            PyErr_NoMemory();
            goto done;
        }
    } else {
        if (a.given[S_ZM] && a.given[S_ZM_M]) {
            raise_invalid("give the height once: zm (in d) or zm_m (in m)");
            goto done;
        }
        if (a.given[S_ZM_M] && !b.ph.have) {
            raise_invalid("zm_m (a height in metres) needs d");
            goto done;
        }
        if (a.given[S_ZM] != a.given[S_ZM_ERR] && !a.given[S_ZM_M]) {
            raise_invalid("zm needs its standard error zm_err (and zm_err a zm)");
            goto done;
        }
        if (a.given[S_ZM_M] != a.given[S_ZM_M_ERR]) {
            raise_invalid("zm_m needs its standard error zm_m_err");
            goto done;
        }
        if (a.given[S_TM] != a.given[S_TM_ERR]) {
            raise_invalid("Tm needs its standard error Tm_err");
            goto done;
        }
        if (a.given[S_ZM]) zm = a.num[S_ZM], ezm = a.num[S_ZM_ERR];
        if (a.given[S_ZM_M]) zm = a.num[S_ZM_M] / b.ph.d, ezm = a.num[S_ZM_M_ERR] / b.ph.d;
        if (a.given[S_TM]) Tm = a.num[S_TM], eTm = a.num[S_TM_ERR];
        if (!(ezm > 0.0) && !(eTm > 0.0)) {
            raise_invalid("fit needs a measurement: zm (or zm_m) and/or Tm, each with its error, or a profile (z, eta, T)");
            goto done;
        }
        nmeas = (ezm > 0.0) + (eTm > 0.0);
    }
    if (nfit > nmeas) {
        raise_invalidf("fit=%s names %d inputs but there %s %d measurement%s: at most as many inputs as measurements "
                       "can be fitted", a.text[S_FITP], nfit, nmeas == 1 ? "is" : "are", nmeas, nmeas == 1 ? "" : "s");
        goto done;
    }
    Py_BEGIN_ALLOW_THREADS
    t0 = now_us();
    st = profile ? vb_fit_profile(&b.p, mask, &pd, nodes, (int)((nfit + 1) * VB_MAX_STEPS), &fitted, &fr)
                 : vb_fit(&b.p, mask, zm, ezm, Tm, eTm, &fitted, &fr);
    t_us = now_us() - t0;
    Py_END_ALLOW_THREADS
    if (st == VB_ERR_TARGET_OUT_OF_REACH || (st != VB_OK && fr.solve.status == VB_OK && st != VB_ERR_INVALID_ARGUMENT)) {
        char msg[1024]; /* the CLI's messages (cli/fitnote.c) */
        if (st == VB_ERR_TARGET_OUT_OF_REACH) fit_out_of_reach_message(&fr, profile, msg, sizeof msg);
        else fit_failure_message(st, &fr, msg, sizeof msg);
        raise_error(vb_status_name(st), msg, NULL);
        goto done;
    }
    if (st != VB_OK) {
        if (fr.solve.status != VB_OK) raise_result(&fr.solve);
        else raise_error(vb_status_name(st), vb_status_string(st), NULL);
        goto done;
    }
    b.p = fitted;
    /* the fitted bed in SI: the amplitude that gives the fitted V* at the given frequency, the fitted radius */
    if (b.ph.have && b.ph.have_base && (mask & (1 << VB_PARAM_V))) b.ph.amp = vb_amplitude_from_V(fitted.V, b.ph.freq, b.ph.d, b.ph.g);
    if (b.ph.have && (mask & (1 << VB_PARAM_R))) b.ph.R = fitted.R * b.ph.d;
    phys_assess(&b, &fr.solve);
    if (!(d = PyDict_New())) goto done;
    if (!(o = PyList_New(0)) || put(d, "fit", o)) goto done;
    for (k = 0; k < VB_PARAM_COUNT; ++k)
        if (mask & (1 << k)) {
            PyObject *s = PyUnicode_FromString(vb_choice_name(VB_CHOICE_PARAM, k));
            if (!s || PyList_Append(o, s)) {
                Py_XDECREF(s);
                goto done;
            }
            Py_DECREF(s);
        }
    {
        PyObject *val = PyDict_New(), *sig = PyDict_New(), *fw = PyList_New(0);
        if (put(d, "value", val) || put(d, "sigma", sig) || !fw) {
            Py_XDECREF(fw);
            goto done;
        }
        for (k = 0; k < VB_PARAM_COUNT; ++k)
            if (mask & (1 << k)) {
                if (put(val, vb_choice_name(VB_CHOICE_PARAM, k), PyFloat_FromDouble(fr.value[k])) ||
                    put(sig, vb_choice_name(VB_CHOICE_PARAM, k), PyFloat_FromDouble(fr.sigma[k]))) {
                    Py_DECREF(fw);
                    goto done;
                }
            }
        for (k = 0; k < FIT_WARNING_BITS; ++k)
            if (fr.warnings & (1 << k)) {
                PyObject *s = PyUnicode_FromString(fit_warning_word(k));
                if (!s || PyList_Append(fw, s)) {
                    Py_XDECREF(s);
                    Py_DECREF(fw);
                    goto done;
                }
                Py_DECREF(s);
            }
        if (put(d, "fit_warnings", fw)) goto done;
    }
    if (b.ph.have && (((mask & (1 << VB_PARAM_V)) && b.ph.have_base) || (mask & (1 << VB_PARAM_R)))) {
        /* A0 and R in metres are linear in V*, R*: sigma scales alike (the CLI's value_physical) */
        PyObject *val = PyDict_New(), *sig = PyDict_New();
        if (put(d, "value_physical", val) || put(d, "sigma_physical", sig)) goto done;
        if ((mask & (1 << VB_PARAM_V)) && b.ph.have_base &&
            (put(val, "amp_m", PyFloat_FromDouble(b.ph.amp)) ||
             put(sig, "amp_m", PyFloat_FromDouble(b.ph.amp * fr.sigma[VB_PARAM_V] / fr.value[VB_PARAM_V]))))
            goto done;
        if ((mask & (1 << VB_PARAM_R)) && (put(val, "R_m", PyFloat_FromDouble(b.ph.R)) ||
                                          put(sig, "R_m", PyFloat_FromDouble(fr.sigma[VB_PARAM_R] * b.ph.d))))
            goto done;
    }
    if (put(d, "correlation", PyFloat_FromDouble(fr.correlation)) || put(d, "condition", PyFloat_FromDouble(fr.condition)) ||
        put(d, "chi2", PyFloat_FromDouble(fr.chi2)) || put(d, "measurements", PyLong_FromLong(fr.measurements)) ||
        put(d, "dof", PyLong_FromLong(fr.dof)) || put(d, "iterations", PyLong_FromLong(fr.iterations)))
        goto done;
    if ((fr.warnings & VB_FIT_WARN_COLLISIONLESS) && put(d, "collisionless_measurements", PyLong_FromLong(fr.collisionless)))
        goto done;
    if (fr.warnings) {
        char msg[1024];
        fit_warning_message(&fr, profile ? "the profile" : "z_m* and T_m*", msg, sizeof msg);
        if (put(d, "fit_warning_message", PyUnicode_FromString(msg))) goto done;
    }
    {
        vb_params solved = fitted; /* the fit's solves ran at rtol min(rtol, 1e-10): the solution's rtol */
        solved.rtol = fmin(fitted.rtol > 0.0 ? fitted.rtol : 1e-8, 1e-10);
        if (put_solution(d, &solved, &fr.solve, t_us, 0, b.implausible) != 0) goto done;
    }
    if (put(d, "V", PyFloat_FromDouble(fitted.V)) || put(d, "R", PyFloat_FromDouble(fitted.R))) goto done;
    if (put_physical(d, &b.ph, &fitted, &fr.solve) != 0) goto done;
    out = make_result(d);
    d = NULL;
done:
    Py_XDECREF(d);
    PyMem_Free(nodes);
    PyMem_Free(perr[0]);
    PyMem_Free(perr[1]);
    args_free(&a);
    return out;
}

/* sweep(N=[...], V=[...], **bed), or with a sinusoidal base sweep(N=[...], freq=F, amp=[...], d=D, ...) (one of
   freq and amp a list, as the CLI's scaling): vb_sweep over the grid, the GIL released while it solves. */
static PyObject *py_sweep(PyObject *self, PyObject *pos, PyObject *kwargs)
{
    static const char *const own[] = {"N", "V", "freq", "amp", NULL};
    args a;
    bed b;
    double *N = NULL, *V = NULL, *F = NULL, *A = NULL, t0 = 0.0, t_us = 0.0;
    Py_ssize_t nN = 0, nV = 0, nF = 0, nA = 0, i, j;
    vb_result *grid = NULL;
    PyObject *d = NULL, *out = NULL, *points = NULL, *tables[8] = {0};
    static const char *const table_names[] = {"zm", "Tm", "eta0", "T0", "err_zm", "err_Tm", "eta_max", "status"};
    int t;
    (void)self;
    if (PyTuple_GET_SIZE(pos)) return PyErr_Format(PyExc_TypeError, "sweep() takes keywords only (N=[...], V=[...])");
    if (parse_kwargs(kwargs, C_SWEEP, &a, own) != 0) goto done;
    {
        PyObject *oN = kwargs ? PyDict_GetItemString(kwargs, "N") : NULL, *oV = kwargs ? PyDict_GetItemString(kwargs, "V") : NULL;
        PyObject *oF = kwargs ? PyDict_GetItemString(kwargs, "freq") : NULL, *oA = kwargs ? PyDict_GetItemString(kwargs, "amp") : NULL;
        int sine = (oF && oF != Py_None) || (oA && oA != Py_None);
        if (!oN || oN == Py_None || (!sine && (!oV || oV == Py_None))) {
            raise_invalid("sweep needs N (a list of grain numbers) and V (a list of base velocities V*), or freq and amp "
                          "with d (a sinusoidal base, one of them a list)");
            goto done;
        }
        if (to_doubles(oN, "N", &N, &nN) != 0) goto done;
        if (sine) {
            /* the grid's V* from the sinusoid: A0 omega / sqrt(2 g d), as the CLI's scaling --freq --amp */
            double g = a.given[S_G] ? a.num[S_G] : 9.81;
            if (oV && oV != Py_None) {
                raise_invalid("give the base as V, or as freq and amp (with d), not both");
                goto done;
            }
            if (!oF || oF == Py_None || !oA || oA == Py_None || !a.given[S_D]) {
                raise_invalid("a sinusoidal base needs freq, amp and d (the grain diameter): one is missing");
                goto done;
            }
            if (to_doubles(oF, "freq", &F, &nF) != 0 || to_doubles(oA, "amp", &A, &nA) != 0) goto done;
            if (nF < 1 || nA < 1 || (nF > 1 && nA > 1)) {
                raise_invalid("one of freq and amp may be a list, not both (the grid is N by V*)");
                goto done;
            }
            nV = nF > nA ? nF : nA;
            if (!(V = PyMem_Malloc(sizeof(double) * (size_t)nV))) {
                PyErr_NoMemory();
                goto done;
            }
            for (j = 0; j < nV; ++j) {
                double f = F[nF > 1 ? j : 0], A0 = A[nA > 1 ? j : 0], w = 2.0 * 3.14159265358979323846 * f;
                if (!(f > 0.0 && A0 > 0.0 && isfinite(f) && isfinite(A0))) {
                    raise_invalidf("freq %g, amp %g: a frequency and an amplitude must be positive", f, A0);
                    goto done;
                }
                if (!(A0 * w * w > g)) {
                    raise_error("not_fluidized", "the peak acceleration A0 omega^2 does not exceed g: a sinusoidal base "
                                "never lifts a grain", NULL);
                    goto done;
                }
                V[j] = A0 * w / sqrt(2.0 * g * a.num[S_D]);
            }
        } else if (to_doubles(oV, "V", &V, &nV) != 0) {
            goto done;
        }
    }
    if (nN < 1 || nV < 1 || nN * nV > 1000000) {
        raise_invalid("sweep needs at least one N and one V, at most 10^6 points");
        goto done;
    }
    for (i = 0; i < nN; ++i)
        if (!(N[i] > 0.0 && isfinite(N[i]))) {
            raise_invalidf("N[%zd] = %g: a number of grains must be positive", i, N[i]);
            goto done;
        }
    for (j = 0; j < nV; ++j)
        if (!(V[j] > 0.0 && isfinite(V[j]))) {
            raise_invalidf("V[%zd] = %g: a base velocity V* must be positive", j, V[j]);
            goto done;
        }
    if (build_bed(&a, &b, 1) != 0) goto done;
    {
        vb_params chk = b.p;
        const char *why;
        for (i = 0; i < nN; ++i) {
            chk.N = N[i];
            if ((why = vb_params_problem(&chk)) != NULL) {
                raise_invalidf("N = %g: %s", N[i], why);
                goto done;
            }
        }
        chk.N = N[0];
        for (j = 0; j < nV; ++j) {
            chk.V = V[j];
            if ((why = vb_params_problem(&chk)) != NULL) {
                raise_invalidf("V = %g: %s", V[j], why);
                goto done;
            }
        }
    }
    if (!(grid = PyMem_RawMalloc(sizeof *grid * (size_t)(nN * nV)))) {
        PyErr_NoMemory();
        goto done;
    }
    Py_BEGIN_ALLOW_THREADS
    t0 = now_us();
    (void)vb_sweep(&b.p, N, (int)nN, V, (int)nV, grid);
    t_us = now_us() - t0;
    Py_END_ALLOW_THREADS
    if (!(d = PyDict_New()) || !(points = PyList_New(nN))) goto done;
    for (t = 0; t < 8; ++t)
        if (!(tables[t] = PyList_New(nN))) goto done;
    for (i = 0; i < nN; ++i) {
        PyObject *row = PyList_New(nV), *cols[8] = {0};
        double *vals[7] = {0};
        if (!row) goto done;
        PyList_SET_ITEM(points, i, row);
        for (t = 0; t < 7; ++t)
            if (!(vals[t] = PyMem_Malloc(sizeof(double) * (size_t)nV))) {
                for (t = 0; t < 7; ++t) PyMem_Free(vals[t]);
                PyErr_NoMemory();
                goto done;
            }
        if (!(cols[7] = PyList_New(nV))) {
            for (t = 0; t < 7; ++t) PyMem_Free(vals[t]);
            goto done;
        }
        PyList_SET_ITEM(tables[7], i, cols[7]);
        for (j = 0; j < nV; ++j) {
            const vb_result *r = &grid[i * nV + j];
            vb_params p = b.p;
            PyObject *pd = PyDict_New(), *pr;
            int ok;
            p.N = N[i];
            p.V = V[j];
            if (!pd) ok = -1;
            else if (r->status == VB_OK) ok = put_solution(pd, &p, r, 0.0, 0, NULL) || put_sensitivity(pd, &b.ph, &p, r);
            else {
                ok = put(pd, "status", PyUnicode_FromString(vb_status_name(r->status))) ||
                     put(pd, "error", PyUnicode_FromString(vb_status_string(r->status))) ||
                     put(pd, "N_max", r->N_max > 0.0 ? PyFloat_FromDouble(r->N_max) : Py_NewRef(Py_None));
            }
            if (!ok) ok = put(pd, "V", PyFloat_FromDouble(p.V)) || put(pd, "R", PyFloat_FromDouble(p.R));
            pr = ok ? (Py_XDECREF(pd), (PyObject *)NULL) : make_result(pd);
            if (!pr) {
                for (t = 0; t < 7; ++t) PyMem_Free(vals[t]);
                goto done;
            }
            PyList_SET_ITEM(row, j, pr);
            PyList_SET_ITEM(cols[7], j, PyUnicode_FromString(vb_status_name(r->status)));
            {
                double nan = (double)NAN;
                int okp = r->status == VB_OK;
                vals[0][j] = okp ? r->zm : nan;
                vals[1][j] = okp ? r->Tm : nan;
                vals[2][j] = okp ? r->eta0 : nan;
                vals[3][j] = okp ? r->T0 : nan;
                vals[4][j] = okp ? r->err_zm : nan;
                vals[5][j] = okp ? r->err_Tm : nan;
                vals[6][j] = okp ? r->eta_max : nan;
            }
        }
        for (t = 0; t < 7; ++t) {
            PyObject *arr = array_of(vals[t], nV);
            PyMem_Free(vals[t]);
            vals[t] = NULL;
            if (!arr) {
                for (; t < 7; ++t) PyMem_Free(vals[t]);
                goto done;
            }
            PyList_SET_ITEM(tables[t], i, arr);
        }
    }
    if (put(d, "N", array_of(N, nN)) || put(d, "V", array_of(V, nV)) || put(d, "R", PyFloat_FromDouble(b.p.R))) goto done;
    if (F) { /* the sinusoid per V*, and z_m* in m (from a resting grain's centre, as zm_m) */
        double *fv = PyMem_Malloc(sizeof(double) * (size_t)nV), *av = PyMem_Malloc(sizeof(double) * (size_t)nV);
        int bad = !fv || !av;
        for (j = 0; !bad && j < nV; ++j) {
            fv[j] = F[nF > 1 ? j : 0];
            av[j] = A[nA > 1 ? j : 0];
        }
        bad = bad || put(d, "freq_Hz", array_of(fv, nV)) || put(d, "amp_m", array_of(av, nV));
        PyMem_Free(fv);
        PyMem_Free(av);
        if (bad) goto done;
    }
    if (put(d, "time_us", PyFloat_FromDouble(t_us))) goto done;
    for (t = 0; t < 8; ++t) {
        PyObject *v = tables[t];
        tables[t] = NULL;
        if (t < 7) { /* numpy: one 2-D array */
            PyObject *np = PyImport_ImportModule("numpy");
            if (np) {
                PyObject *arr = PyObject_CallMethod(np, "array", "O", v);
                Py_DECREF(np);
                Py_DECREF(v);
                if (!(v = arr)) goto done;
            } else {
                PyErr_Clear();
            }
        }
        if (put(d, table_names[t], v)) goto done;
    }
    if (PyDict_SetItemString(d, "points", points)) goto done;
    out = make_result(d);
    d = NULL;
done:
    for (t = 0; t < 8; ++t) Py_XDECREF(tables[t]);
    Py_XDECREF(points);
    Py_XDECREF(d);
    PyMem_RawFree(grid);
    PyMem_Free(N);
    PyMem_Free(V);
    PyMem_Free(F);
    PyMem_Free(A);
    args_free(&a);
    return out;
}

/* ================================================================================================
   INIT: grains placed in the bed's steady state (vb_dem_init), as `vibrobed init` (cli/commands_init.c):
   the same random numbers for the same seed, the same LAMMPS data file, and the LAMMPS input of
   cli/lammps.c.
   ================================================================================================ */
/* splitmix64, the CLI's generator for --seed */
static double init_uniform(void *user)
{
    uint64_t *s = (uint64_t *)user, z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* the base's amplitude A0 [m] and frequency (with only V*, at 50 Hz: the LAMMPS input's default) */
static double init_amp(const bed *b, double *freq)
{
    double f = b->ph.have_base ? b->ph.freq : 50.0;
    if (freq) *freq = f;
    return b->ph.have_base ? b->ph.amp : vb_amplitude_from_V(b->p.V, f, b->ph.d, b->ph.g);
}

/* the data file, the CLI's own writer (cli/lammps.c): 0, or -1 with errno */
static int write_data(const char *path, const bed *b, double rho, const vb_result *r, const vb_profile *prof, int M,
                      uint64_t seed, const double *xyz, const double *vel)
{
    const vb_params *p = &b->p;
    struct cli_lammps_data dd;
    FILE *f = fopen(path, "w");
    int bad;
    if (!f) return -1;
    dd.version = vb_version();
    dd.N = p->N, dd.R_star = p->R, dd.V = p->V, dd.e = p->e, dd.e_w = p->e_w, dd.e_b = p->e_b;
    dd.zm = r->zm, dd.Tm = r->Tm;
    dd.d = b->ph.d, dd.rho = rho, dd.g = b->ph.g, dd.amp = init_amp(b, NULL);
    dd.R = p->R * b->ph.d, dd.z_top = (prof->z_top + 1.0) * b->ph.d;
    dd.seed = (unsigned long long)seed;
    dd.M = M, dd.xyz = xyz, dd.vel = vel;
    cli_write_lammps_data(f, &dd);
    bad = ferror(f);
    return (fclose(f) != 0 || bad) ? -1 : 0;
}

static const char *lammps_bed(struct cli_lammps_bed *lb, const bed *b, const args *run, double rho, int M,
                              const vb_result *r, const char *data, uint64_t seed)
{
    cli_lammps_bed_default(lb);
    lb->d = b->ph.d;
    lb->rho = rho;
    lb->N = M;
    lb->R = b->p.R * b->ph.d;
    lb->g = b->ph.g;
    lb->amp = init_amp(b, &lb->freq);
    lb->e = b->p.e;
    lb->e_w = b->p.e_w;
    lb->e_b = b->p.e_b;
    lb->H = lid_height(&b->ph, &b->p);
    lb->e_lid = lb->H > 0.0 ? b->p.e_lid : 0.0; /* 0: e_w, as the model */
    lb->t_settle = run->given[S_SETTLE] ? run->num[S_SETTLE] : 0.0;
    lb->t_sample = run->given[S_SAMPLE] ? run->num[S_SAMPLE] : 0.0;
    lb->sample_dt = run->given[S_DUMP_EVERY] ? run->num[S_DUMP_EVERY] : 0.0;
    lb->overlap_max = run->given[S_OVERLAP] ? run->num[S_OVERLAP] : 0.0;
    lb->data_file = data;
    lb->T_ref = r ? r->T0 : 0.0;
    lb->seed = (unsigned long)seed;
    return cli_lammps_problem(lb);
}

/* an output that may be written: not there, or a regular file with force */
static int output_ok(const char *opt, const char *path, int force)
{
    struct stat st;
    if (!path[0]) return raise_invalidf("%s: an empty path", opt), -1;
    if (lstat(path, &st) != 0) return 0;
    if (!S_ISREG(st.st_mode)) return raise_invalidf("%s '%s' exists and is not a regular file: not replaced", opt, path), -1;
    if (!force) return raise_invalidf("%s '%s' exists: give force=True to replace it", opt, path), -1;
    return 0;
}

static PyObject *py_init(PyObject *self, PyObject *pos, PyObject *kwargs)
{
    args a;
    bed b;
    vb_result r;
    vb_profile prof;
    vb_profile_node *nodes = NULL;
    double *xyz = NULL, *vel = NULL, zsum = 0.0, v2sum = 0.0, seed_d, rho;
    int *work = NULL, M, st = VB_OK, i, c;
    uint64_t seed, rng;
    struct cli_lammps_bed lb;
    const char *why;
    PyObject *d = NULL, *out = NULL;
    (void)self;
    if (PyTuple_GET_SIZE(pos)) return PyErr_Format(PyExc_TypeError, "init() takes keywords only (d=..., rho=..., ...)");
    if (parse_kwargs(kwargs, C_INIT, &a, NULL) != 0) goto done;
    if (!a.given[S_RHO] || !(a.num[S_RHO] > 0.0)) {
        raise_invalid("init needs rho (the grain density, kg/m^3), positive");
        goto done;
    }
    rho = a.num[S_RHO];
    if (!a.given[S_LAMMPS_IN] && (a.given[S_SETTLE] || a.given[S_SAMPLE] || a.given[S_DUMP_EVERY] || a.given[S_OVERLAP])) {
        raise_invalid("settle, sample, dump_every and overlap are the LAMMPS input's: give lammps_in");
        goto done;
    }
    if ((a.given[S_SETTLE] && !(a.num[S_SETTLE] > 0.0)) || (a.given[S_SAMPLE] && !(a.num[S_SAMPLE] > 0.0)) ||
        (a.given[S_DUMP_EVERY] && !(a.num[S_DUMP_EVERY] > 0.0)) || (a.given[S_OVERLAP] && !(a.num[S_OVERLAP] > 0.0))) {
        raise_invalid("settle, sample, dump_every and overlap must be positive");
        goto done;
    }
    if (a.given[S_LAMMPS_IN] && !a.given[S_OUT]) {
        raise_invalid("lammps_in reads the data file by name: give out too");
        goto done;
    }
    if (a.given[S_OUT] && output_ok("out", a.text[S_OUT], a.given[S_FORCE]) != 0) goto done;
    if (a.given[S_LAMMPS_IN] && output_ok("lammps_in", a.text[S_LAMMPS_IN], a.given[S_FORCE]) != 0) goto done;
    if (a.given[S_LAMMPS_IN] && strcmp(a.text[S_OUT], a.text[S_LAMMPS_IN]) == 0) {
        raise_invalid("out and lammps_in name the same file");
        goto done;
    }
    if (build_bed(&a, &b, 0) != 0) goto done;
    seed_d = a.given[S_SEED] ? a.num[S_SEED] : 1.0;
    if (!(seed_d >= 0.0 && seed_d <= 9007199254740992.0 && seed_d == floor(seed_d))) {
        raise_invalid("seed must be an integer in [0, 2^53]");
        goto done;
    }
    seed = (uint64_t)seed_d;
    if (a.given[S_M]) {
        if (!(a.num[S_M] >= 1.0 && a.num[S_M] <= 1e7 && a.num[S_M] == floor(a.num[S_M]))) {
            raise_invalid("M (grains to place) must be an integer in [1, 10^7]");
            goto done;
        }
        M = (int)a.num[S_M];
    } else if (b.p.N >= 1.0 && b.p.N <= 1e7) {
        M = (int)floor(b.p.N + 0.5);
    } else {
        raise_invalid("N is not a usable M: give M");
        goto done;
    }
    if (a.given[S_LAMMPS_IN] && (why = lammps_bed(&lb, &b, &a, rho, M, NULL, a.text[S_OUT], seed)) != NULL) {
        raise_invalid(why);
        goto done;
    }
    nodes = PyMem_RawMalloc(sizeof *nodes * VB_MAX_STEPS);
    xyz = PyMem_RawMalloc(sizeof(double) * 3 * (size_t)M);
    vel = PyMem_RawMalloc(sizeof(double) * 3 * (size_t)M);
    work = PyMem_RawMalloc(sizeof(int) * 2 * (size_t)M);
    if (!nodes || !xyz || !vel || !work) {
        PyErr_NoMemory();
        goto done;
    }
    vb_profile_init(&prof, nodes, VB_MAX_STEPS);
    rng = seed;
    {
        int dem = VB_OK;
        Py_BEGIN_ALLOW_THREADS
        st = vb_solve(&b.p, &r, &prof);
        if (st == VB_OK) dem = vb_dem_init(&prof, &b.p, b.ph.d, b.ph.g, M, init_uniform, &rng, xyz, vel, work);
        Py_END_ALLOW_THREADS
        if (st != VB_OK) {
            raise_result(&r);
            goto done;
        }
        if (dem != VB_OK) {
            raise_error(vb_status_name(dem), vb_status_string(dem), NULL);
            goto done;
        }
    }
    for (i = 0; i < 3 * M; ++i)
        if (!isfinite(xyz[i] + b.ph.d) || !isfinite(vel[i])) break;
    if (i < 3 * M || !isfinite((prof.z_top + 1.0) * b.ph.d) || !isfinite(b.p.R * b.ph.d)) {
        raise_invalid("the bed's coordinates or velocities overflow in these units (d, g)");
        goto done;
    }
    phys_assess(&b, &r);
    if (a.given[S_LAMMPS_IN] && (why = lammps_bed(&lb, &b, &a, rho, M, &r, a.text[S_OUT], seed)) != NULL) {
        raise_invalid(why);
        goto done;
    }
    if (a.given[S_OUT] && write_data(a.text[S_OUT], &b, rho, &r, &prof, M, seed, xyz, vel) != 0) {
        PyErr_SetFromErrnoWithFilename(PyExc_OSError, a.text[S_OUT]);
        goto done;
    }
    if (a.given[S_LAMMPS_IN]) {
        FILE *f = fopen(a.text[S_LAMMPS_IN], "w");
        int w = f ? cli_write_lammps_input(f, &lb) : 2;
        if (f && fclose(f) != 0) w = 2;
        if (w != 0) {
            if (w == 1) raise_invalid(cli_lammps_problem(&lb));
            else PyErr_SetFromErrnoWithFilename(PyExc_OSError, a.text[S_LAMMPS_IN]);
            goto done;
        }
    }
    for (i = 0; i < M; ++i) {
        zsum += xyz[3 * i + 2] / b.ph.d - 0.5;
        v2sum += (vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] + vel[3 * i + 2] * vel[3 * i + 2]) / (b.ph.g * b.ph.d);
    }
    if (!(d = PyDict_New())) goto done;
    if (put(d, "status", PyUnicode_FromString("ok"))) goto done;
    if (a.given[S_OUT] && put(d, "out", PyUnicode_FromString(a.text[S_OUT]))) goto done;
    if (put(d, "M", PyLong_FromLong(M)) || put(d, "seed", PyLong_FromUnsignedLongLong((unsigned long long)seed)) ||
        put(d, "d", PyFloat_FromDouble(b.ph.d)) || put(d, "rho", PyFloat_FromDouble(rho)) ||
        put(d, "g", PyFloat_FromDouble(b.ph.g)) || put(d, "V", PyFloat_FromDouble(b.p.V)) ||
        put(d, "zm", PyFloat_FromDouble(r.zm)) || put(d, "Tm", PyFloat_FromDouble(r.Tm)) ||
        put(d, "zm_sample", PyFloat_FromDouble(zsum / M)) || put(d, "Tm_sample", PyFloat_FromDouble(v2sum / (3.0 * M))) ||
        put(d, "R", PyFloat_FromDouble(b.p.R)))
        goto done;
    if (put(d, "ztop", b.p.z_top == VB_ZTOP_OPEN ? PyUnicode_FromString("open") : PyFloat_FromDouble(b.p.z_top))) goto done;
    if (put_warnings(d, r.warnings) != 0) goto done;
    if (b.implausible[0] && put(d, "implausible", PyUnicode_FromString(b.implausible))) goto done;
    if (put_physical(d, &b.ph, &b.p, &r) != 0) goto done;
    if (a.given[S_LAMMPS_IN]) { /* the input's run: what it costs and what it writes (the CLI's "lammps") */
        struct cli_lammps_derived dv;
        cli_lammps_derive(&lb, &dv);
        if (put(d, "lammps",
                Py_BuildValue("{sssdsdsdsdslslslsdsssdsd}", "input", a.text[S_LAMMPS_IN], "kn", dv.kn, "dt", dv.dt,
                              "tc_pp", dv.tc_pp, "T_ref", dv.T_ref, "settle_steps", dv.settle_steps, "sample_steps",
                              dv.sample_steps, "dump_every", dv.dump_every, "z_floor", dv.z_floor, "processors",
                              dv.tall ? "1 1 *" : "* * 1", "est_wall_s_one_core", dv.wall_s, "dump_bytes", dv.dump_bytes)))
            goto done;
    }
    {
        static const char *const cols[] = {"x", "y", "z", "vx", "vy", "vz"};
        double *col = PyMem_Malloc(sizeof(double) * (size_t)M);
        if (!col) {
            PyErr_NoMemory();
            goto done;
        }
        for (c = 0; c < 6; ++c) {
            const double *src = c < 3 ? xyz : vel;
            for (i = 0; i < M; ++i) col[i] = src[3 * i + c % 3];
            if (put(d, cols[c], array_of(col, M)) != 0) break;
        }
        PyMem_Free(col);
        if (c < 6) goto done;
    }
    out = make_result(d);
    d = NULL;
done:
    Py_XDECREF(d);
    PyMem_RawFree(nodes);
    PyMem_RawFree(xyz);
    PyMem_RawFree(vel);
    PyMem_RawFree(work);
    args_free(&a);
    return out;
}

/* ================================================================================================
   THE MODULE
   ================================================================================================ */
PyDoc_STRVAR(solve_doc,
             "solve(**bed) -> Result\n\n"
             "Solve one bed. Keywords are the CLI's options (vibrobed solve --help), a dash written as an underscore:\n"
             "N, R, V, e, ew, eb, elid, flux, input, eos, wall_loss, top, ztop ('open' or a height), lid (bool), rtol,\n"
             "preset, second, branch, integrator, guess=(eta0, T0[, J00, J01, J10, J11]), sensitivity ('V,ew', 'all' or\n"
             "a list), and the physical inputs d, Rdim, freq, amp, g, Hdim (SI) instead of R and V.\n"
             "The result's attributes are the CLI's JSON keys (zm, Tm, err_zm, eta0, T0, warnings, N_max, kn_v_base,\n"
             "sensitivity, physical, ...); vars(result) is the dict. An invalid bed, or one without a solution,\n"
             "raises vibrobed.Error (a ValueError) with .status ('too_dense', ...) and .N_max.");
PyDoc_STRVAR(profile_doc,
             "profile(**bed, dz=0.25 | z=[...]) -> Result\n\n"
             "solve()'s keys plus the profile: z, eta, T, kn_v, kn_r, mfp (lists, or numpy arrays when numpy imports)\n"
             "every dz grain diameters from the base to the profile's end (as `vibrobed profile`), or at the heights z.");
PyDoc_STRVAR(target_doc,
             "target(zm=... | Tm=..., V=start, freq=..., d=..., **bed) -> Result\n\n"
             "The base velocity V* that gives the centre-of-mass height zm (or mean temperature Tm), in grain\n"
             "diameters (T* units), other inputs fixed; with freq and d also the amplitude amp [m]. Out of reach:\n"
             "vibrobed.Error with status 'target_out_of_reach' and .V_nearest, the nearest reachable V*.");
PyDoc_STRVAR(sweep_doc,
             "sweep(N=[...], V=[...], **bed) -> Result\n\n"
             "Solve the grid of N x V beds, each warm-started from its solved neighbours (vb_sweep), with the GIL\n"
             "released. Attributes: N, V, points (rows of Results, one per N; a failed point has its status and\n"
             "error), and zm, Tm, eta0, T0, err_zm, err_Tm, eta_max as rows (NaN where a point failed; one 2-D numpy\n"
             "array each when numpy imports), status as rows of names.");
PyDoc_STRVAR(fit_doc,
             "fit(fit='ew', zm=..., zm_err=... [, Tm=..., Tm_err=...] | zm_m=..., zm_m_err=..., **bed) -> Result\n"
             "fit(fit='e,ew', z=[...], eta=[...], eta_err=E, T=[...], T_err=E, **bed) -> Result\n\n"
             "The inputs named by fit (a comma list of V, N, R, e, ew, eb) that bring the model's z_m*, T_m* (vb_fit)\n"
             "or its profile (vb_fit_profile: eta and/or T* at the heights z*, from a resting grain's centre; each\n"
             "error one number for every point or one per point; up to three inputs) to the measured ones: value,\n"
             "sigma (value_physical, sigma_physical: amp_m, R_m with SI inputs), correlation, condition, chi2,\n"
             "measurements, dof, iterations, fit_warnings, and the solve at the fit (solve()'s keys).");

PyDoc_STRVAR(init_doc,
             "init(d=..., rho=..., M=N, seed=1, out=None, lammps_in=None, force=False, settle=, sample=, dump_every=,\n"
             "overlap=, **bed) -> Result\n\n"
             "Grains placed in the bed's steady state (as `vibrobed init`): the arrays x, y, z, vx, vy, vz (SI: m, m/s;\n"
             "z from the base plane, in the model's frame), the sample's zm_sample, Tm_sample beside the model's zm, Tm. With out, the LAMMPS\n"
             "data file (the CLI's, byte for byte, for the same seed); with lammps_in also a LAMMPS input that simulates\n"
             "it. An existing file is replaced only with force=True. d and rho are required; the bed as solve() takes it\n"
             "(R, V, or the physical Rdim, freq, amp).");

static PyMethodDef methods[] = {
    {"solve", (PyCFunction)(void (*)(void))py_solve, METH_VARARGS | METH_KEYWORDS, solve_doc},
    {"profile", (PyCFunction)(void (*)(void))py_profile, METH_VARARGS | METH_KEYWORDS, profile_doc},
    {"target", (PyCFunction)(void (*)(void))py_target, METH_VARARGS | METH_KEYWORDS, target_doc},
    {"sweep", (PyCFunction)(void (*)(void))py_sweep, METH_VARARGS | METH_KEYWORDS, sweep_doc},
    {"fit", (PyCFunction)(void (*)(void))py_fit, METH_VARARGS | METH_KEYWORDS, fit_doc},
    {"init", (PyCFunction)(void (*)(void))py_init, METH_VARARGS | METH_KEYWORDS, init_doc},
    {NULL, NULL, 0, NULL},
};

PyDoc_STRVAR(module_doc,
             "vibrobed: the steady state of a vibrofluidized granular bed (Martin, Huntley & Wildman, J. Fluid Mech.\n"
             "535, 2005), from the header-only C library vibrobed.h. solve, profile, target, sweep and fit take the\n"
             "command line's option names as keywords and return its JSON keys as attributes; docs/python.md is the\n"
             "tutorial.");

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "vibrobed", module_doc, -1, methods, NULL, NULL, NULL, NULL};

static int add_list(PyObject *m, const char *name, vb_choice family)
{
    int i, n = vb_choice_count(family);
    PyObject *t = PyTuple_New(n);
    if (!t) return -1;
    for (i = 0; i < n; ++i) {
        PyObject *s = PyUnicode_FromString(vb_choice_name(family, i));
        if (!s) {
            Py_DECREF(t);
            return -1;
        }
        PyTuple_SET_ITEM(t, i, s);
    }
    return PyModule_AddObject(m, name, t) ? (Py_DECREF(t), -1) : 0;
}

PyMODINIT_FUNC PyInit_vibrobed(void)
{
    PyObject *m = PyModule_Create(&module), *types = NULL, *ns = NULL, *dict = NULL;
    if (!m) return NULL;
    g_error = PyErr_NewExceptionWithDoc("vibrobed.Error",
                                        "A bed the library refuses or cannot solve: str(e) is the library's message, "
                                        "e.status its status name ('too_dense', 'invalid_argument', ...), e.N_max the "
                                        "capacity where it is known (else None).",
                                        PyExc_ValueError, NULL);
    if (!g_error || PyModule_AddObjectRef(m, "Error", g_error)) goto fail;
    if (!(types = PyImport_ImportModule("types")) || !(ns = PyObject_GetAttrString(types, "SimpleNamespace"))) goto fail;
    if (!(dict = Py_BuildValue("{ssss}", "__module__", "vibrobed", "__doc__",
                               "A result: the CLI's JSON keys as attributes (vars(r) is the dict).")))
        goto fail;
    if (!(g_result = PyObject_CallFunction((PyObject *)&PyType_Type, "s(O)O", "Result", ns, dict))) goto fail;
    if (PyModule_AddObjectRef(m, "Result", g_result)) goto fail;
    if (PyModule_AddStringConstant(m, "__version__", VB_VERSION_STRING) || PyModule_AddStringConstant(m, "version", vb_version()))
        goto fail;
    if (add_list(m, "FLUX_LAWS", VB_CHOICE_FLUX) || add_list(m, "ENERGY_INPUTS", VB_CHOICE_INPUT) ||
        add_list(m, "EOS", VB_CHOICE_EOS) || add_list(m, "TOPS", VB_CHOICE_TOP) || add_list(m, "WALL_LOSSES", VB_CHOICE_WALL_LOSS) ||
        add_list(m, "PARAMS", VB_CHOICE_PARAM))
        goto fail;
    Py_DECREF(types);
    Py_DECREF(ns);
    Py_DECREF(dict);
    return m;
fail:
    Py_XDECREF(types);
    Py_XDECREF(ns);
    Py_XDECREF(dict);
    Py_DECREF(m);
    return NULL;
}
