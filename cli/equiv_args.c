/* equiv_args.c: parsers for the equivalent-damping words of the command line (see equiv_args.h).
 * SPDX-License-Identifier: MIT */
#include "equiv_args.h"

#include <dampspec/equiv_doc.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A whole item of text as a finite number > 0. */
static int positive(const char *p, double *x)
{
    char *end = NULL;
    if (*p == '\0' || strchr(" \t", *p) != NULL) {
        return 0;
    }
    *x = strtod(p, &end);
    return end != p && *end == '\0' && isfinite(*x) && *x > 0.0;
}

int cli_parse_levels(const char *flag, const char *text, double **out, size_t *n)
{
    size_t cap = 1;
    for (const char *p = text; *p; p++) {
        cap += *p == ',';
    }
    if (cap > CLI_MAX_LEVELS) {
        fprintf(stderr, "dampspec: error: %s: %zu velocities: at most %d accepted\n", flag, cap, CLI_MAX_LEVELS);
        return 2;
    }
    double *v = malloc(cap * sizeof *v);
    char *buf = malloc(strlen(text) + 1);
    if (v == NULL || buf == NULL) {
        free(v);
        free(buf);
        fprintf(stderr, "dampspec: error: %s: out of memory\n", flag);
        return 1;
    }
    strcpy(buf, text);
    size_t k = 0;
    for (char *p = buf;;) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        if (!positive(p, &v[k])) {
            fprintf(stderr,
                    "dampspec: error: %s = %s: '%s' must be a number > 0 (m/s); accepted: a comma-separated "
                    "list such as 0.05,0.1,0.3\n",
                    flag, text, p);
            free(v);
            free(buf);
            return 2;
        }
        k++;
        if (comma == NULL) {
            break;
        }
        p = comma + 1;
    }
    free(buf);
    *out = v;
    *n = k;
    return 0;
}

int cli_parse_equivalent(const char *flag, const char *text, ds_equiv_kind *kind, double *level)
{
    ds_error err;
    ds_error_clear(&err);
    if (ds_equiv_level_parse(flag, text, kind, level, &err) != DS_OK) {
        fprintf(stderr, "dampspec: error: %s\n", err.msg);
        return 2;
    }
    return 0;
}
