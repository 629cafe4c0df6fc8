/* main.c: the dampspec command: dispatch to a subcommand, usage, exit codes.
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "commands.h"

typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"modes", cmd_modes, "poles, natural frequencies and damping ratios of the (linearised) car"},
    {"frf", cmd_frf, "frequency response: transmissibility, body acceleration, tyre force, travel"},
    {"simulate", cmd_simulate, "time simulation on a step, sweep or profile, with step metrics"},
    {"sweep", cmd_sweep, "sine-sweep analysis: transfer-function estimate, band RMS, damper regions"},
    {"doe", cmd_doe, "two-level full-factorial design of experiments with Pareto ranking"},
    {"compare", cmd_compare, "several dampers side by side on the same car and load case"},
    {"match", cmd_match, "keep the body's response for a heavier or lighter car"},
    {"vary", cmd_vary, "track every mode while one parameter varies"},
    {"run", cmd_run, "run a study file (no file: the built-in thesis study) into a report"},
    {"init", cmd_init, "write a commented example study file"},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec COMMAND [OPTIONS]   (dampspec COMMAND --help for its options)\n\n");
    fprintf(out, "dampspec gives objective numbers for a damper specification: quarter- and half-car\n"
                 "models with linear, asymmetric and knee-point damper curves (SI units throughout).\n\n"
                 "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        fprintf(out, "  %-9s %s\n", commands[i].name, commands[i].summary);
    }
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc < 2) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++) {
        if (strcmp(argv[1], commands[i].name) == 0) {
            return commands[i].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "dampspec: error: unknown command '%s'; accepted: modes, frf, simulate, sweep, doe, "
                    "compare, match, vary, run, init\n", argv[1]);
    return 2;
}
