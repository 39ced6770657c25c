/* A measured profile for fit --profile-data (cli/measured.c): a CSV in the profile command's format. */
#ifndef VIBROBED_CLI_MEASURED_H
#define VIBROBED_CLI_MEASURED_H

#include "bed.h"

#define CLI_MAX_DATA_ROWS 100000

typedef struct cli_measured {
    vb_profile_data d;    /* what vb_fit_profile reads (pointers into the arrays below) */
    double *z, *eta, *err_eta, *T, *err_T; /* one block, freed by measured_free */
    int rows;             /* data rows read */
    int n_eta, n_T;       /* the values that enter the fit (given, with a positive error) */
    int si;               /* heights or temperatures were read in SI (height_m, T_m2_s2) */
} cli_measured;

/* Read path: a header line (after any '#' comment lines) naming the columns, then rows of numbers. Heights
   from z (z*), else height_m (metres, the same origin; needs --d); eta; T* from T, else T_m2_s2 (m^2/s^2,
   needs --d); errors from eta_err and T_err (T*) or T_m2_s2_err, else eta_err_all / T_err_all for every row
   (<= 0: none). Other columns are ignored; an empty field is a value not measured. 0, or the exit code
   (the error line printed). */
int measured_read(const char *path, const cli_phys *ph, double eta_err_all, double T_err_all, cli_measured *m);
void measured_free(cli_measured *m);

#endif
