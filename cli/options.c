/* options.c: reading, checking and listing options by their table rows (options.h); the one strict
 * number reader of the command line, and "did you mean" for a mistyped option.
 * SPDX-License-Identifier: MIT */
#include "options.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/model.h>
#include <dampspec/number_text.h>
#include <dampspec/suggest.h>

const cli_option *cli_option_find(const cli_option t[], size_t n, const char *name)
{
    for (size_t k = 0; k < n && name != NULL; k++) {
        if (strcmp(t[k].name, name) == 0) {
            return &t[k];
        }
    }
    return NULL;
}

const char *cli_rule_text(cli_rule r)
{
    switch (r) {
    case CLI_POSITIVE:
        return "> 0";
    case CLI_NON_NEGATIVE:
        return ">= 0";
    case CLI_NON_ZERO:
        return "!= 0";
    case CLI_ANY:
    default:
        return "(any sign)";
    }
}

int cli_rule_ok(cli_rule r, double x)
{
    switch (r) {
    case CLI_POSITIVE:
        return x > 0.0;
    case CLI_NON_NEGATIVE:
        return x >= 0.0;
    case CLI_NON_ZERO:
        return x != 0.0;
    case CLI_ANY:
    default:
        return 1;
    }
}

int cli_option_check(const cli_option *o, const char *text, double x)
{
    const char *unit = o->unit != NULL ? o->unit : "";
    if (o->kind == CLI_WHOLE) {
        if (!(x == floor(x) && x >= o->lo && x <= o->hi)) {
            fprintf(stderr, "dampspec: error: --%s = %s: must be a whole number from %.15g to %.15g%s%s%s\n", o->name,
                    text, o->lo, o->hi, unit[0] ? " (" : "", unit, unit[0] ? ")" : "");
            return 2;
        }
        return 0;
    }
    if (!cli_rule_ok(o->rule, x)) {
        fprintf(stderr, "dampspec: error: --%s = %s: must be a number %s%s%s%s\n", o->name, text, cli_rule_text(o->rule),
                unit[0] ? " (" : "", unit, unit[0] ? ")" : "");
        return 2;
    }
    if (o->hi > 0.0 && x != 0.0 && !(fabs(x) >= o->lo && fabs(x) <= o->hi)) {
        fprintf(stderr, "dampspec: error: --%s = %s: outside the accepted range %s[%g, %g] %s (see --help)\n", o->name,
                text, x < 0.0 ? "|value| " : "", o->lo, o->hi, unit);
        return 2;
    }
    return 0;
}

int cli_option_number(const cli_option *o, const char *text, double *out)
{
    double x;
    if (!ds_number_parse(text, &x)) {
        const char *unit = o->unit != NULL ? o->unit : "";
        if (o->kind == CLI_WHOLE) {
            fprintf(stderr, "dampspec: error: --%s = %s: must be a whole number from %.15g to %.15g\n", o->name,
                    text != NULL ? text : "(missing)", o->lo, o->hi);
        } else {
            fprintf(stderr, "dampspec: error: --%s = %s: must be a number %s%s%s%s\n", o->name,
                    text != NULL ? text : "(missing)", cli_rule_text(o->rule), unit[0] ? " (" : "", unit,
                    unit[0] ? ")" : "");
        }
        return 2;
    }
    int rc = cli_option_check(o, text, x);
    if (rc == 0) {
        *out = x;
    }
    return rc;
}

int cli_take_double(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)flag;
    return cli_option_number(o, value, (double *)((char *)ctx + o->at));
}

/* text wrapped at width from column indent (the first line continues at col). */
static void wrap(FILE *out, const char *text, int col, int indent, int width)
{
    const char *p = text;
    while (*p != '\0') {
        size_t word = strcspn(p, " ");
        if (col > indent && col + 1 + (int)word > width) {
            col = fprintf(out, "\n%*s", indent, "") - 1;
        } else if (col > indent) {
            col += fprintf(out, " ");
        }
        col += fprintf(out, "%.*s", (int)word, p);
        p += word;
        while (*p == ' ') {
            p++;
        }
    }
    fprintf(out, "\n");
}

void cli_options_help(FILE *out, const cli_option t[], size_t n, cli_group g)
{
    for (size_t k = 0; k < n; k++) {
        if (g != CLI_OWN && t[k].group != g) {
            continue;
        }
        int col = fprintf(out, "  --%s%s%s", t[k].name, t[k].value ? " " : "", t[k].value ? t[k].value : "");
        if (t[k].help == NULL || t[k].help[0] == '\0') {
            fprintf(out, "\n");
            continue;
        }
        if (col >= 38) {
            col = fprintf(out, "\n%38s", "");
        } else {
            col += fprintf(out, "%*s", 38 - col, "");
        }
        wrap(out, t[k].help, col, 38, 104);
    }
}

const char *cli_option_suggest(const char *flag, const cli_option own[], size_t n_own)
{
    if (flag == NULL || strncmp(flag, "--", 2) != 0) {
        return NULL;
    }
    char word[64];
    snprintf(word, sizeof word, "%.*s", (int)strcspn(flag + 2, "="), flag + 2);
    size_t n_shared = 0;
    const cli_option *shared = cli_shared_options(&n_shared);
    const char *names[256];
    size_t n = 0;
    for (size_t k = 0; k < n_own && n < 256; k++) {
        names[n++] = own[k].name;
    }
    for (size_t k = 0; k < n_shared && n < 256; k++) {
        if (!cli_command_refuses(shared[k].name)) {
            names[n++] = shared[k].name;
        }
    }
    for (int m = 0; m < (int)DS_MODEL_COUNT && !cli_command_refuses("model"); m++) {
        const char *params[48];
        size_t np = ds_vehicle_param_names((ds_model_kind)m, params, 48);
        for (size_t k = 0; k < np && k < 48 && n < 256; k++) {
            int seen = 0;
            for (size_t j = 0; j < n && !seen; j++) {
                seen = strcmp(names[j], params[k]) == 0;
            }
            if (!seen && !cli_command_refuses(params[k])) {
                names[n++] = params[k];
            }
        }
    }
    return ds_suggest(word, names, n);
}
