/* cmd_damper.c: `dampspec damper`: a damper curve's force and its equivalent linear damping at a list of
 * velocity levels (issue 15): the harmonic equivalent c_eq(V) (same energy per cycle of v = V sin wt) or
 * the Gaussian one c_eq(sigma) = E[F(v) v] / sigma^2, both in closed form (ds_damper_equivalent).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/equiv.h>
#include <dampspec/json.h>

#include "args.h"
#include "commands.h"
#include "options.h"
#include "equiv_args.h"

/* The specification velocities (issue 15), used when --velocity is not given. */
static const double DEFAULT_LEVELS[] = {0.05, 0.1, 0.2, 0.3, 0.5, 1.0};

static void usage(FILE *out)
{
    fprintf(out,
            "usage: dampspec damper [DAMPER] [--equivalent harmonic|gaussian] [--velocity LIST] [--json | --csv FILE]\n\n"
            "The curve's force and its equivalent linear damping coefficient c_eq at each velocity level:\n"
            "  harmonic  c_eq(V) = 1/(pi V) int_0^2pi F(V sin th) sin th dth: the linear damper that dissipates\n"
            "            the same energy per cycle of v = V sin(w t) (describing function; the default);\n"
            "  gaussian  c_eq(sigma) = E[F(v) v] / sigma^2 for a normal velocity of RMS sigma (random roads).\n"
            "Both are exact closed forms over the curve's linear pieces. A linear curve's c_eq is its slope.\n\n"
            "  --equivalent KIND  harmonic (default) or gaussian\n"
            "  --velocity LIST    velocity amplitudes V (harmonic) or RMS sigma (gaussian), m/s, > 0,\n"
            "                     comma-separated (default 0.05,0.1,0.2,0.3,0.5,1)\n\n");
    cli_help_common(out, 0);
    fprintf(out, "OUTPUT:\n"
                 "  --json       {\"damper\", \"kind\", \"equivalent\", \"slope_at_zero\", \"points\":[{\"velocity\", \"c_eq\",\n"
                 "               \"force_rebound\" F(+V), \"force_compression\" F(-V)}]}  (N s/m, N)\n"
                 "  --csv FILE   velocity,c_eq,force_rebound,force_compression\n");
}

/* Flags that describe a car or a road: nothing here uses them. */
static const char *const not_here[] = {"model", "ms", "mu", "ks", "kt", "ct", "m", "ix", "iy", "m1", "m2",
                                       "k", "k1", "k2", "b1", "b2", "kr", "a1", "a2", "speed", "step",
                                       "ramp", "sweep", "sweep-law", "amplitude", "phase", "profile",
                                       "duration", "rate", "substeps", "input-order", NULL};

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "equivalent", .value = "KIND", .kind = CLI_TEXT},
    {.name = "velocity", .value = "LIST", .kind = CLI_TEXT},
};

int cmd_damper(int argc, char **argv)
{
    cli_command_begin("damper", own_options, sizeof own_options / sizeof own_options[0], not_here);
    static const char *const once[] = {"--equivalent", "--velocity", NULL};
    cli_common c;
    cli_common_init(&c);
    int rc = cli_refuse_repeats(argc, argv, once);
    ds_equiv_kind kind = DS_EQUIV_HARMONIC;
    double *levels = NULL;
    size_t n = 0;
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            free(levels);
            cli_common_free(&c);
            return 0;
        }
        const char *eq = strchr(arg, '=');
        const size_t flen = eq ? (size_t)(eq - arg) : strlen(arg);
        const int is_equiv = flen == 12 && strncmp(arg, "--equivalent", 12) == 0;
        const int is_vel = flen == 10 && strncmp(arg, "--velocity", 10) == 0;
        if (is_equiv || is_vel) {
            const char *value = eq ? eq + 1 : (i + 1 < argc ? argv[i + 1] : NULL);
            if (value == NULL) {
                fprintf(stderr, "dampspec: error: %.*s needs a value (see --help)\n", (int)flen, arg);
                rc = 2;
                break;
            }
            if (is_equiv) {
                ds_error err;
                if (ds_equiv_kind_parse(value, &kind, &err) != DS_OK) {
                    fprintf(stderr, "dampspec: error: --equivalent = %s: must be harmonic or gaussian\n", value);
                    rc = 2;
                }
            } else {
                rc = cli_parse_levels("--velocity", value, &levels, &n);
            }
            i += eq ? 1 : 2;
            continue;
        }
        if (cli_flag_in(arg, not_here)) {
            rc = cli_not_applicable("damper", arg);
            break;
        }
        rc = cli_take_common_or_fail(&c, "damper", argc, argv, &i);
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc == 0 && levels == NULL) {
        n = sizeof DEFAULT_LEVELS / sizeof DEFAULT_LEVELS[0];
        levels = malloc(sizeof DEFAULT_LEVELS);
        if (levels == NULL) {
            fprintf(stderr, "dampspec: error: out of memory\n");
            rc = 1;
        } else {
            memcpy(levels, DEFAULT_LEVELS, sizeof DEFAULT_LEVELS);
        }
    }
    double *col = NULL;
    if (rc == 0) {
        col = malloc(3 * n * sizeof *col);
        if (col == NULL) {
            fprintf(stderr, "dampspec: error: out of memory\n");
            rc = 1;
        }
    }
    ds_error err;
    ds_error_clear(&err);
    for (size_t i = 0; i < n && rc == 0; i++) {
        if (ds_damper_equivalent(&c.damper, kind, levels[i], &col[i], &err) != DS_OK) {
            rc = cli_error(&err, 2);
        }
        col[n + i] = ds_damper_force(&c.damper, levels[i]);
        col[2 * n + i] = ds_damper_force(&c.damper, -levels[i]);
    }
    char spec[512];
    ds_damper_spec_format(&c.damper, spec, sizeof spec);
    if (rc == 0 && c.json) {
        json_t *root = json_object(), *pts = json_array();
        int ok = root != NULL && pts != NULL;
        ok = ok && json_object_set_new(root, "damper", json_string(spec)) == 0;
        ok = ok && json_object_set_new(root, "kind", json_string(ds_damper_kind_name(c.damper.kind))) == 0;
        ok = ok && json_object_set_new(root, "equivalent", json_string(ds_equiv_kind_name(kind))) == 0;
        ok = ok && json_object_set_new(root, "slope_at_zero", ds_json_number(ds_damper_linearised(&c.damper))) == 0;
        for (size_t i = 0; i < n && ok; i++) {
            json_t *p = json_object();
            ok = p != NULL && json_object_set_new(p, "velocity", ds_json_number(levels[i])) == 0 &&
                 json_object_set_new(p, "c_eq", ds_json_number(col[i])) == 0 &&
                 json_object_set_new(p, "force_rebound", ds_json_number(col[n + i])) == 0 &&
                 json_object_set_new(p, "force_compression", ds_json_number(col[2 * n + i])) == 0 &&
                 json_array_append_new(pts, p) == 0;
        }
        ok = ok && json_object_set(root, "points", pts) == 0;
        json_decref(pts);
        rc = cli_print_json(ok ? root : NULL);
        json_decref(root);
    } else if (rc == 0 && c.csv_path != NULL) {
        const char *header[] = {"velocity", "c_eq", "force_rebound", "force_compression"};
        const double *cols[] = {levels, col, col + n, col + 2 * n};
        if (ds_csv_write_table(c.csv_path, header, 4, cols, n, &err) != DS_OK) {
            ds_error_prefix(&err, "--csv");
            rc = cli_error(&err, 1);
        }
    } else if (rc == 0) {
        char shown[512];
        cli_display_numbers(spec, shown, sizeof shown);
        printf("damper %s %s\n", ds_damper_kind_name(c.damper.kind), shown);
        if (kind == DS_EQUIV_HARMONIC) {
            printf("harmonic equivalent: the linear damper dissipating the same energy per cycle of v = V sin(w t)\n");
        } else {
            printf("gaussian equivalent: E[F(v) v] / sigma^2 for a normal damper velocity of RMS sigma\n");
        }
        printf("slope at v = 0: %.10g N s/m\n\n", ds_damper_linearised(&c.damper));
        const int h = kind == DS_EQUIV_HARMONIC;
        printf("%16s %16s %16s %18s\n", h ? "V" : "sigma", "c_eq", h ? "F(+V)" : "F(+sigma)", h ? "F(-V)" : "F(-sigma)");
        printf("%16s %16s %16s %18s\n", "[m/s]", "[N s/m]", "[N]", "[N]");
        for (size_t i = 0; i < n; i++) {
            printf("%16.6g %16.10g %16.10g %18.10g\n", levels[i], col[i], col[n + i], col[2 * n + i]);
        }
    }
    free(col);
    free(levels);
    cli_common_free(&c);
    return rc;
}
