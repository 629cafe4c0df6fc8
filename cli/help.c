/* help.c: the help pages drawn from the option tables (options.h): each command's short listing of the
 * shared options it takes, the topics `dampspec help models|dampers|inputs` with every shared option in
 * full, and the "unknown option" error with its "did you mean".
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <string.h>

#include "args.h"
#include "options.h"

/* The running command's own options and the shared ones it refuses (cli_command_begin). */
static struct {
    const char *cmd;
    const cli_option *own;
    size_t n_own;
    const char *const *refused;
} current;

void cli_command_begin(const char *cmd, const cli_option own[], size_t n_own, const char *const refused[])
{
    current.cmd = cmd;
    current.own = own;
    current.n_own = n_own;
    current.refused = refused;
}

const char *cli_command_name(void)
{
    return current.cmd;
}

/* The refused entry for name ("name" or "name: why"), or NULL. */
static const char *refused_entry(const char *name)
{
    for (size_t k = 0; current.refused != NULL && current.refused[k] != NULL; k++) {
        const char *e = current.refused[k];
        size_t len = strcspn(e, ":");
        if (strcmp(e, "*") == 0 || (strlen(name) == len && strncmp(e, name, len) == 0)) {
            return e;
        }
        for (size_t j = 0; strcmp(e, "@input") == 0 && cli_input_flags[j] != NULL; j++) {
            if (strcmp(cli_input_flags[j], name) == 0) {
                return e; /* every road input and simulation option (cli_input_flags) */
            }
        }
    }
    return NULL;
}

int cli_command_refuses(const char *name)
{
    return refused_entry(name) != NULL;
}

int cli_refuse_option(const char *name, const char *arg)
{
    const char *e = refused_entry(name);
    const char *cmd = current.cmd != NULL ? current.cmd : "this command";
    const char *why = e != NULL ? strchr(e, ':') : NULL;
    if (why != NULL) {
        fprintf(stderr, "dampspec: error: --%s does not apply to 'dampspec %s':%s\n", name, cmd, why + 1);
        return 2;
    }
    return cli_not_applicable(cmd, arg);
}

int cli_unknown_flag(const char *cmd, const char *flag)
{
    if (flag != NULL && flag[0] == '-') {
        const char *guess = current.cmd != NULL && strcmp(current.cmd, cmd) == 0
                                ? cli_option_suggest(flag, current.own, current.n_own)
                                : cli_option_suggest(flag, NULL, 0);
        if (guess != NULL) {
            fprintf(stderr,
                    "dampspec: error: unknown option '%s' for 'dampspec %s'; did you mean '--%s'? "
                    "(see 'dampspec %s --help')\n",
                    flag, cmd, guess, cmd);
        } else {
            fprintf(stderr, "dampspec: error: unknown option '%s' for 'dampspec %s'; see 'dampspec %s --help'\n", flag,
                    cmd, cmd);
        }
    } else {
        fprintf(stderr,
                "dampspec: error: unexpected argument '%s' for 'dampspec %s' (options start with --); "
                "see 'dampspec %s --help'\n",
                flag ? flag : "", cmd, cmd);
    }
    return 2;
}

/* "  LABEL  --a A --b B ..." for the shared rows of group g the running command takes, wrapped; nothing
 * when it takes none. */
static void group_line(FILE *out, const char *label, cli_group g, const char *tail)
{
    size_t n = 0;
    const cli_option *t = cli_shared_options(&n);
    int col = 0;
    for (size_t k = 0; k < n; k++) {
        if (t[k].group != g || cli_command_refuses(t[k].name)) {
            continue;
        }
        char item[96];
        snprintf(item, sizeof item, " --%s%s%s", t[k].name, t[k].value ? " " : "", t[k].value ? t[k].value : "");
        if (col == 0) {
            col = fprintf(out, "  %-11s", label);
        } else if (col + (int)strlen(item) > 104) {
            col = fprintf(out, "\n%13s", "");
        }
        col += fprintf(out, "%s", item);
    }
    if (col > 0) {
        if (tail != NULL) {
            if (col + 1 + (int)strlen(tail) > 104) {
                fprintf(out, "\n%13s", "");
            }
            fprintf(out, " %s", tail);
        }
        fprintf(out, "\n");
    }
}

void cli_help_common(FILE *out, int with_input)
{
    fprintf(out, "SHARED OPTIONS (in full, with units, defaults and accepted ranges: dampspec help models,\n"
                 "dampspec help dampers, dampspec help inputs):\n");
    group_line(out, "MODEL", CLI_MODEL, "and the car's parameters (--ms --mu --ks --kt --ct ...)");
    group_line(out, "DAMPER", CLI_DAMPER, NULL);
    if (with_input) {
        group_line(out, "INPUT", CLI_INPUT, NULL);
        group_line(out, "SIMULATION", CLI_SIMULATION, NULL);
        group_line(out, "OUTPUT", CLI_OUTPUT, NULL);
    }
    group_line(out, "LIMITS", CLI_LIMITS, NULL);
    fprintf(out, "Every option also takes the form --name=value.\n");
}

/* One model's flags with their units and reference values, wrapped at about 100 columns. */
static void help_model(FILE *out, ds_model_kind kind)
{
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    const char *names[32];
    size_t n = ds_vehicle_param_names(kind, names, 32);
    int col = fprintf(out, "  %-11s", ds_model_kind_name(kind));
    for (size_t k = 0; k < n && k < 32; k++) {
        double x = 0.0;
        ds_vehicle_get(&v, names[k], &x, NULL);
        char item[96];
        snprintf(item, sizeof item, " --%s %g %s", names[k], x, ds_vehicle_param_unit(names[k]));
        if (col + (int)strlen(item) > 100) {
            col = fprintf(out, "\n%13s", "");
        }
        col += fprintf(out, "%s", item);
    }
    fprintf(out, "\n");
}

static void help_models(FILE *out)
{
    size_t n = 0;
    const cli_option *t = cli_shared_options(&n);
    fprintf(out, "MODEL (SI units; shown with the thesis reference values that every parameter left out takes):\n");
    cli_options_help(out, t, n, CLI_MODEL);
    for (int k = 0; k < (int)DS_MODEL_COUNT; k++) {
        help_model(out, (ds_model_kind)k);
    }
    fprintf(out, "  (half cars: k is per side, b1/b2 the CoG to the left/right wheel, kr the anti-roll bar,\n"
                 "  a1/a2 the CoG to the front/rear axle, speed sets the rear wheel's delay (a1 + a2)/speed;\n"
                 "  arb: anti-roll bar on body roll relative to the wheels' roll (x1 - x2)/(b1 + b2), N m/rad.\n"
                 "  full: a/b the CoG to the front/rear axle, tf/tr the tracks, y-cg the CoG left of the centre\n"
                 "  line; k-front/k-rear, mu-front/mu-rear per corner; arb-front/arb-rear per axle; per-corner\n"
                 "  overrides --k-fl --k-fr --k-rl --k-rr --mu-fl --mu-fr --mu-rl --mu-rr (default: the axle's))\n"
                 "ACCEPTED RANGES (wide but finite; beyond them a run loses its digits): masses 1e-3..1e7 kg,\n"
                 "  inertias 1e-3..1e8 kg m^2, springs and tyres 1e-9..1e13 N/m, ct 0..1e9 N s/m, kr 0..1e13 N m/rad,\n"
                 "  lengths 1e-3..1e3 m, speed 1e-2..1e3 m/s.\n"
                 "In a study file these are the keys of vehicle: (model: and the same names).\n");
}

static void help_dampers(FILE *out)
{
    size_t n = 0;
    const cli_option *t = cli_shared_options(&n);
    fprintf(out, "DAMPER (the same curve at every mount; default linear 2113.62 N s/m):\n");
    cli_options_help(out, t, n, CLI_DAMPER);
    fprintf(out, "ACCEPTED RANGES: damper slopes 0..1e8 N s/m, knees 1e-6..100 m/s.\n"
                 "In a study file each named damper under dampers: takes cs:, rebound: and compression: (LS or\n"
                 "{ls, hs, knee}), table: FILE or spec: TEXT.\n");
}

static void help_inputs(FILE *out)
{
    size_t n = 0;
    const cli_option *t = cli_shared_options(&n);
    fprintf(out, "INPUT (road height at every wheel, m, positive up):\n");
    cli_options_help(out, t, n, CLI_INPUT);
    cli_help_road(out);
    fprintf(out, "SIMULATION:\n");
    cli_options_help(out, t, n, CLI_SIMULATION);
    fprintf(out, "OUTPUT:\n");
    cli_options_help(out, t, n, CLI_OUTPUT);
    fprintf(out, "LIMITS:\n");
    cli_options_help(out, t, n, CLI_LIMITS);
    fprintf(out, "ACCEPTED RANGES: |step| and sweep amplitude 1e-9..10 m, sweep velocity 1e-9..100 m/s, sweep\n"
                 "  1e-4..1e6 Hz; duration, ramp and sweep time up to 1e7 s; rate 1e-3..1e8 Hz.\n"
                 "In a study file each named load case under load_cases: takes the same names (step:, ramp:,\n"
                 "sweep:, sweep-law:, amplitude:, velocity:, phase:, profile:, duration:, rate:, substeps:,\n"
                 "input-order:).\n");
}

int cli_help_topic(const char *topic, FILE *out)
{
    if (strcmp(topic, "models") == 0 || strcmp(topic, "model") == 0) {
        help_models(out);
    } else if (strcmp(topic, "dampers") == 0) {
        help_dampers(out);
    } else if (strcmp(topic, "inputs") == 0 || strcmp(topic, "input") == 0) {
        help_inputs(out);
    } else {
        return -1;
    }
    return 0;
}
