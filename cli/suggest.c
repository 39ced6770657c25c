/* vibrobed CLI: suggestions for a mistyped word (a command, an option, a Python keyword): the nearest name by
   edit distance, or failing that the longest name that begins the word or that it begins. Shared by the CLI
   (cli/options.c, cli/main.c) and the Python module (python/vibrobed_module.c). C99, no allocation. */
#include "suggest.h"
#include <ctype.h>
#include <string.h>

/* The edit distance of a and b, letter case ignored (optimal string alignment: insertions, deletions,
   substitutions, swaps of neighbours); words longer than 31 letters are far from every name. */
static int edit_distance(const char *a, const char *b)
{
    int d[33][33], i, j, n = (int)strlen(a), m = (int)strlen(b);
    if (n > 31 || m > 31) return 99;
    for (i = 0; i <= n; ++i) d[i][0] = i;
    for (j = 0; j <= m; ++j) d[0][j] = j;
    for (i = 1; i <= n; ++i)
        for (j = 1; j <= m; ++j) {
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]), v = d[i - 1][j - 1] + cost;
            if (d[i - 1][j] + 1 < v) v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 2]) &&
                tolower((unsigned char)a[i - 2]) == tolower((unsigned char)b[j - 1]) && d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[n][m];
}

static const char *undashed(const char *s)
{
    while (*s == '-') ++s;
    return s;
}

/* Does p begin s, letter case ignored? */
static int begins(const char *s, const char *p)
{
    for (; *p; ++s, ++p)
        if (tolower((unsigned char)*s) != tolower((unsigned char)*p)) return 0;
    return 1;
}

const char *closest_word(const char *typed, const char *const *cands, int n)
{
    const char *t = undashed(typed), *best = NULL;
    int i, bestd = 99;
    size_t tl = strlen(t), bestl = 0;
    if (!tl) return NULL;
    for (i = 0; i < n; ++i) {
        const char *c = undashed(cands[i]);
        size_t cl = strlen(c);
        int d = edit_distance(t, c), most = cl < 3 ? 0 : cl < 5 ? 1 : 2;
        if (d <= most && d < (int)tl && d < bestd) {
            best = cands[i];
            bestd = d;
        }
    }
    if (best) return best;
    for (i = 0; i < n; ++i) { /* --frequency for --freq, --lammps for --lammps-in: the longest such name */
        const char *c = undashed(cands[i]);
        size_t cl = strlen(c);
        if (((cl >= 2 && tl == cl + 1 && begins(t, c)) || (cl >= 3 && begins(t, c)) || (tl >= 3 && begins(c, t))) &&
            cl > bestl) {
            best = cands[i];
            bestl = cl;
        }
    }
    return best;
}

