/* vibrobed CLI: suggestions for a mistyped word (cli/suggest.c). */
#ifndef VIBROBED_CLI_SUGGEST_H
#define VIBROBED_CLI_SUGGEST_H

/* The candidate nearest to a mistyped word, or NULL: the same word in other letter case, else the one at
   the least edit distance (insertions, deletions, substitutions and swaps of neighbours; at most 1 for a
   name of 3 or 4 letters, 2 for longer, none for shorter), else one whose name begins the word or the word
   begins (3 letters at least). Leading dashes do not count. */
const char *closest_word(const char *typed, const char *const *cands, int n);

#endif
