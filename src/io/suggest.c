/* suggest.c: the edit distance and the plausible-typo rule behind every "did you mean" (suggest.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/suggest.h>

#include <ctype.h>
#include <string.h>

size_t ds_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) {
        return la > lb ? la : lb;
    }
    /* Optimal string alignment: Levenshtein plus a swap of two neighbours (rows i-2, i-1, i). */
    size_t pp[64], prev[64], cur[64];
    for (size_t j = 0; j <= lb; j++) {
        prev[j] = j;
        pp[j] = j;
    }
    for (size_t i = 1; i <= la; i++) {
        cur[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            int ca = tolower((unsigned char)a[i - 1]), cb = tolower((unsigned char)b[j - 1]);
            size_t sub = prev[j - 1] + (ca != cb);
            size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
            size_t best = sub < del ? sub : del;
            best = best < ins ? best : ins;
            if (i > 1 && j > 1 && ca == tolower((unsigned char)b[j - 2]) && tolower((unsigned char)a[i - 2]) == cb &&
                pp[j - 2] + 1 < best) {
                best = pp[j - 2] + 1;
            }
            cur[j] = best;
        }
        memcpy(pp, prev, (lb + 1) * sizeof prev[0]);
        memcpy(prev, cur, (lb + 1) * sizeof prev[0]);
    }
    return prev[lb];
}

const char *ds_suggest(const char *word, const char *const options[], size_t n)
{
    if (word == NULL || options == NULL) {
        return NULL;
    }
    const char *best = NULL;
    size_t best_d = (size_t)-1;
    for (size_t i = 0; i < n; i++) {
        size_t d = options[i] != NULL ? ds_edit_distance(word, options[i]) : (size_t)-1;
        if (d < best_d) {
            best_d = d;
            best = options[i];
        }
    }
    if (best == NULL) {
        return NULL;
    }
    size_t len = strlen(word);
    size_t limit = len / 3;
    limit = limit < 1 ? 1 : limit > 3 ? 3 : limit;
    return best_d <= limit && best_d < len ? best : NULL;
}
