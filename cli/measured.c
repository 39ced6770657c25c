/* A measured profile for fit --profile-data (cli/measured.h). */
#define _XOPEN_SOURCE 700 /* POSIX.1-2008 with XSI (realpath, S_ISVTX, mkstemp): the same in every unit of cli/ */
#include "measured.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "output.h"

#define CLI_LINE 8192 /* a CSV line, header included */
#define CLI_MAX_COLS 64

enum { C_Z, C_HEIGHT_M, C_ETA, C_T, C_T_SI, C_ERR_ETA, C_ERR_T, C_ERR_T_SI, C_NAMES };
static const char *const COLUMN[C_NAMES] = {"z", "height_m", "eta", "T", "T_m2_s2", "eta_err", "T_err", "T_m2_s2_err"};

void measured_free(cli_measured *m)
{
    free(m->z);
    memset(m, 0, sizeof *m);
}

/* split line (its newline cut) at commas into at most CLI_MAX_COLS fields, spaces around each trimmed */
static int split_fields(char *line, char **field)
{
    int n = 0;
    char *s = line, *end;
    line[strcspn(line, "\r\n")] = 0;
    for (;;) {
        char *c = strchr(s, ',');
        if (c) *c = 0;
        while (*s == ' ' || *s == '\t') ++s;
        for (end = s + strlen(s); end > s && (end[-1] == ' ' || end[-1] == '\t'); --end) end[-1] = 0;
        if (n == CLI_MAX_COLS) return -1;
        field[n++] = s;
        if (!c) return n;
        s = c + 1;
    }
}

/* a field as a number: empty is NaN (not measured); 0 when it is no number */
static int field_number(const char *s, double *v)
{
    char *end;
    if (!*s) {
        *v = NAN;
        return 1;
    }
    errno = 0;
    *v = strtod(s, &end);
    return *end == 0 && errno == 0 && isfinite(*v);
}

int measured_read(const char *path, const cli_phys *ph, double eta_err_all, double T_err_all, cli_measured *m)
{
    char line[CLI_LINE], *field[CLI_MAX_COLS];
    int col[C_NAMES], ncol = 0, k, lineno = 0, cap = 0, st = 0, zc = C_Z, Tc = C_T, eTc;
    FILE *f;
    memset(m, 0, sizeof *m);
    for (k = 0; k < C_NAMES; ++k) col[k] = -1;
    if (!(f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r")))
        return failf("io_error", "--profile-data %s: cannot read it (%s)", shown(path), strerror(errno));
    while (fgets(line, sizeof line, f)) {
        double v[C_NAMES], gd = ph->have ? ph->g * ph->d : 0.0;
        int n;
        ++lineno;
        if (!strchr(line, '\n') && !feof(f)) {
            st = failf("invalid_argument", "--profile-data %s: line %d is longer than %d bytes", shown(path), lineno, CLI_LINE - 1);
            break;
        }
        if (ncol == 0 && (unsigned char)line[0] == 0xef && (unsigned char)line[1] == 0xbb && (unsigned char)line[2] == 0xbf)
            memmove(line, line + 3, strlen(line + 3) + 1); /* a UTF-8 byte-order mark before the header */
        if (line[0] == '#' || line[strspn(line, " \t\r\n")] == 0) continue;
        n = split_fields(line, field);
        if (n < 0) {
            st = failf("invalid_argument", "--profile-data %s: line %d has more than %d columns", shown(path), lineno, CLI_MAX_COLS);
            break;
        }
        if (ncol == 0) { /* the header */
            int j;
            ncol = n;
            for (j = 0; j < n; ++j)
                for (k = 0; k < C_NAMES; ++k)
                    if (strcmp(field[j], COLUMN[k]) == 0 && col[k] < 0) col[k] = j;
            zc = col[C_Z] >= 0 ? C_Z : C_HEIGHT_M;
            Tc = col[C_T] >= 0 ? C_T : C_T_SI;
            m->si = (col[C_Z] < 0 && col[C_HEIGHT_M] >= 0) || (col[C_T] < 0 && col[C_T_SI] >= 0);
            if (col[zc] < 0) {
                st = failf("invalid_argument", "--profile-data %s: its header (line %d, '%s') names no height column: z "
                           "(z*) or height_m (metres); names are lower case as profile writes them, separated by commas",
                           shown(path), lineno, shown(field[0]));
                break;
            }
            if (col[C_ETA] < 0 && col[Tc] < 0) {
                st = failf("invalid_argument", "--profile-data %s: its header (line %d) names neither eta nor T (or "
                           "T_m2_s2): nothing measured", shown(path), lineno);
                break;
            }
            m->si = m->si || (col[C_ERR_T] < 0 && col[C_ERR_T_SI] >= 0);
            if (m->si && !ph->have) {
                st = failf("invalid_argument", "--profile-data %s: the column %s is in SI: give --d (and --g if not "
                           "9.81)", shown(path), col[C_Z] < 0 && col[C_HEIGHT_M] >= 0 ? "height_m" :
                           col[C_T] < 0 && col[C_T_SI] >= 0 ? "T_m2_s2" : "T_m2_s2_err");
                break;
            }
            continue;
        }
        if (n != ncol) {
            st = failf("invalid_argument", "--profile-data %s: line %d has %d fields, the header %d", shown(path), lineno, n, ncol);
            break;
        }
        for (k = 0; k < C_NAMES; ++k) {
            v[k] = NAN;
            if (col[k] >= 0 && !field_number(field[col[k]], &v[k])) {
                st = failf("invalid_argument", "--profile-data %s: line %d, column %s: '%s' is not a finite number",
                           shown(path), lineno, COLUMN[k], shown(field[col[k]]));
                break;
            }
        }
        if (st) break;
        if (m->rows == cap) {
            double *block;
            int ncap = cap ? (cap > CLI_MAX_DATA_ROWS / 2 ? CLI_MAX_DATA_ROWS : 2 * cap) : 256, j;
            if (cap >= CLI_MAX_DATA_ROWS) {
                st = failf("invalid_argument", "--profile-data %s: more than %d rows", shown(path), CLI_MAX_DATA_ROWS);
                break;
            }
            if (!(block = (double *)malloc(5 * sizeof(double) * ncap))) {
                st = failf("out_of_memory", "--profile-data %s: no memory for %d rows", shown(path), ncap);
                break;
            }
            for (j = 0; j < m->rows; ++j) {
                block[j] = m->z[j];
                block[ncap + j] = m->eta[j];
                block[2 * ncap + j] = m->err_eta[j];
                block[3 * ncap + j] = m->T[j];
                block[4 * ncap + j] = m->err_T[j];
            }
            free(m->z);
            m->z = block;
            m->eta = block + ncap;
            m->err_eta = block + 2 * ncap;
            m->T = block + 3 * ncap;
            m->err_T = block + 4 * ncap;
            cap = ncap;
        }
        k = m->rows++;
        m->z[k] = zc == C_Z ? v[C_Z] : v[C_HEIGHT_M] / ph->d;
        if (!isfinite(m->z[k])) {
            st = failf("invalid_argument", "--profile-data %s: line %d has no height", shown(path), lineno);
            break;
        }
        m->eta[k] = v[C_ETA];
        /* a row's own error, else (no column, or an empty field) the one for every row */
        m->err_eta[k] = isfinite(v[C_ERR_ETA]) ? v[C_ERR_ETA] : eta_err_all;
        m->T[k] = Tc == C_T ? v[C_T] : v[C_T_SI] / gd;
        eTc = col[C_ERR_T] >= 0 ? C_ERR_T : C_ERR_T_SI;
        m->err_T[k] = isfinite(v[eTc]) ? (eTc == C_ERR_T ? v[C_ERR_T] : v[C_ERR_T_SI] / gd) : T_err_all;
        m->n_eta += isfinite(m->eta[k]) && m->err_eta[k] > 0.0;
        m->n_T += isfinite(m->T[k]) && m->err_T[k] > 0.0;
    }
    if (!st && ferror(f)) st = failf("io_error", "--profile-data %s: a read failed (%s)", shown(path), strerror(errno));
    if (f != stdin) fclose(f);
    if (!st && ncol == 0) st = failf("invalid_argument", "--profile-data %s: no header line (and no data)", shown(path));
    if (!st && m->n_eta + m->n_T == 0)
        st = failf("invalid_argument", "--profile-data %s: %d rows but no value with an error: give eta_err, T_err "
                   "columns or --eta-err, --T-err", shown(path), m->rows);
    if (st) {
        measured_free(m);
        return st;
    }
    m->d.n = m->rows;
    m->d.z = m->z;
    m->d.eta = m->eta;
    m->d.err_eta = m->err_eta;
    m->d.T = m->T;
    m->d.err_T = m->err_T;
    return 0;
}
