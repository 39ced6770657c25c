/* The options (cli/options.c). One table drives the parser, `CMD --help` and the manual page. An option
   belongs to the commands named in its cmds; the same name may mean different things for different commands
   (scaling's --N is a list), so the first entry for the command wins. Entries without help are accepted for
   compatibility (earlier versions took them there) and have no effect. */
#ifndef VIBROBED_CLI_OPTIONS_H
#define VIBROBED_CLI_OPTIONS_H

#include "suggest.h" /* closest_word: the suggestion for a mistyped command or option */
#include <stddef.h>

#include "vibrobed.h"

#define CLI_MAX_REPEAT 100000 /* --repeat: the median of the times is taken from a fixed array */
#define CLI_MAX_GRID 64       /* scaling: values per axis */
#define CLI_MAX_M 10000000    /* init --M: 10 million grains, ~560 MB of coordinates, velocities and grid */
#define CLI_MAX_ROWS 1e7      /* profile: rows */

typedef enum { K_NUM, K_FLAG, K_CHOICE, K_TEXT } opt_kind;

enum { /* where a parsed value goes in cli_args */
    S_N, S_R, S_V, S_E, S_EW, S_EB, S_ELID, S_FLUX, S_INPUT, S_EOS, S_WALL, S_TOP, S_ZTOP, S_LID, S_RTOL, S_PRESET, S_SECOND,
    S_BRANCH, S_INTEGRATOR, S_GUESS, S_REPEAT, S_BULK, S_D, S_RDIM, S_FREQ, S_AMP, S_G, S_HDIM, S_DZ, S_FORMAT, S_NOHEADER,
    S_T, S_ZM, S_TM, S_OUT, S_FORCE, S_RHO, S_M, S_SEED, S_NLIST, S_VLIST, S_CSV, S_FIT, S_LAMMPS_IN, S_SENS, S_ZM_ERR, S_TM_ERR, S_ZM_M, S_ZM_M_ERR, S_FITP, S_DZ_M, S_FREQLIST, S_AMPLIST, S_SETTLE, S_SAMPLE, S_DUMP_EVERY, S_OVERLAP, S_PROFILE_DATA, S_ETA_ERR, S_T_ERR, S_IGNORED, S_COUNT
};

#define F_POS 1  /* the number must be > 0 */
#define F_INT 2  /* an integer in [lo, hi] */
#define F_AUTO 4 /* "auto" (or "open") is accepted too, as VB_ZTOP_OPEN */

typedef struct cli_option {
    const char *name;
    const char *cmds; /* the commands that take it, space-separated */
    opt_kind kind;
    int slot, flags;
    double lo, hi;                 /* F_INT */
    const char *metavar, *deflt;   /* deflt NULL: no default (see help) */
    const char *help;              /* NULL: accepted, not listed, no effect */
    const char *const *choices;    /* K_CHOICE: NULL-terminated; the index is the value */
} cli_option;

/* The names of the choices, in the order of the library's enums (the index is the value). */
extern const char *const FLUX_NAMES[];
extern const char *const INPUT_NAMES[];
extern const char *const EOS_NAMES[];
extern const char *const WALL_NAMES[];
extern const char *const TOP_NAMES[];
extern const char *const PRESET_NAMES[];
extern const char *const SECOND_NAMES[];
extern const char *const BRANCH_NAMES[];
extern const char *const INTEGRATOR_NAMES[];
extern const char *const FORMAT_NAMES[];

extern const cli_option OPTIONS[]; /* the table, N_OPTIONS entries */
extern const int N_OPTIONS;

/* What the parser found: given[slot] and the value in num, choice or text. */
typedef struct cli_args {
    const char *cmd;
    int given[S_COUNT];
    double num[S_COUNT];
    int choice[S_COUNT];
    const char *text[S_COUNT];
} cli_args;

/* Is word one of the space-separated words of list? */
int has_word(const char *list, const char *word);
/* "a, b, c" from a NULL-terminated list */
void join_names(const char *const *names, char *out, size_t size);
/* Parse argv[1..] of the command argv[0] into a; 0, or the exit code (the error line is printed).
   --opt value or --opt=value; every number finite and fully used; choices by name. */
int parse_args(int argc, char **argv, cli_args *a);
/* --guess ETA0,T0 or ETA0,T0,J00,J01,J10,J11 into p: 1, or 0 when text is not that. */
int parse_guess(const char *text, vb_params *p);
/* A list "a,b,c" or a range "start:stop:count" of positive finite numbers (at most CLI_MAX_GRID): the count, or 0. */
int parse_list(const char *text, double *out);

#endif
