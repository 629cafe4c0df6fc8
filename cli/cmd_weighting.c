/* cmd_weighting.c: `dampspec weighting wk|wd --freq LIST`: the ISO 2631-1 comfort weighting |W(f)|.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/json.h>
#include <dampspec/weighting.h>

#include "args.h"
#include "commands.h"
#include "options.h"

#define MAX_FREQ 4096

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec weighting wk|wd --freq F1,F2,... [--json]\n\n"
                 "Prints |W(f)| of the ISO 2631-1 frequency weighting Wk (vertical) or Wd (horizontal), built from\n"
                 "the standard's filter definitions (band limiting 0.4-100 Hz, acceleration-velocity transition,\n"
                 "upward step for Wk). Frequencies in Hz, each > 0. --json prints {\"weighting\", \"frequency_hz\", \"mag\"}.\n");
}

static int parse_freqs(const char *text, double f[], size_t *n)
{
    *n = 0;
    const char *p = text;
    for (;;) {
        char *end = NULL;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(x) || !(x > 0.0) || (*end != ',' && *end != '\0') || *n >= MAX_FREQ) {
            fprintf(stderr, "dampspec: error: --freq %s: must be a comma-separated list of up to %d frequencies > 0 "
                            "(Hz)\n",
                    text, MAX_FREQ);
            return 2;
        }
        f[(*n)++] = x;
        if (*end == '\0') {
            return 0;
        }
        p = end + 1;
    }
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "freq", .value = "F1,F2,...", .kind = CLI_TEXT},
    {.name = "json", .value = NULL, .kind = CLI_SWITCH},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"*", NULL};

int cmd_weighting(int argc, char **argv)
{
    cli_command_begin("weighting", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    const char *which = NULL, *freq = NULL;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (strcmp(a, "--freq") == 0 || strncmp(a, "--freq=", 7) == 0) {
            const char *v = a[6] == '=' ? a + 7 : (i + 1 < argc ? argv[++i] : NULL);
            if (v == NULL) {
                fprintf(stderr, "dampspec: error: --freq needs a value (F1,F2,... Hz)\n");
                return 2;
            }
            if (freq != NULL) {
                fprintf(stderr, "dampspec: error: --freq given twice (%s, then %s): give each option once\n", freq, v);
                return 2;
            }
            freq = v;
        } else if (a[0] != '-' && which == NULL) {
            which = a;
        } else {
            return cli_unknown_flag("weighting", a);
        }
    }
    ds_weighting_kind kind;
    if (which == NULL || ds_weighting_parse(which, &kind, NULL) != DS_OK) {
        fprintf(stderr, "dampspec: error: weighting %s: accepted wk (ISO 2631-1 vertical) or wd (horizontal)\n",
                which ? which : "needs a name:");
        return 2;
    }
    if (freq == NULL) {
        fprintf(stderr, "dampspec: error: weighting needs --freq F1,F2,... (Hz)\n");
        return 2;
    }
    static double f[MAX_FREQ];
    size_t n = 0;
    if (parse_freqs(freq, f, &n) != 0) {
        return 2;
    }
    if (json) {
        json_t *root = json_object(), *jf = json_array(), *jm = json_array();
        for (size_t k = 0; k < n; k++) {
            json_array_append_new(jf, ds_json_number(f[k]));
            json_array_append_new(jm, ds_json_number(ds_weighting_mag(kind, f[k])));
        }
        json_object_set_new(root, "weighting", json_string(ds_weighting_name(kind)));
        json_object_set_new(root, "frequency_hz", jf);
        json_object_set_new(root, "mag", jm);
        int rc = cli_print_json(root);
        json_decref(root);
        return rc;
    }
    printf("ISO 2631-1 weighting %s\n\n%12s %14s\n%12s %14s\n", kind == DS_WEIGHTING_WK ? "Wk (vertical)" : "Wd (horizontal)",
           "f", "|W|", "[Hz]", "[-]");
    for (size_t k = 0; k < n; k++) {
        printf("%12.6g %14.9g\n", f[k], ds_weighting_mag(kind, f[k]));
    }
    return 0;
}
