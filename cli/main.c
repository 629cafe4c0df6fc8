/* main.c: the dampspec command: dispatch to a subcommand, usage, exit codes
 * (0 ok, 1 runtime failure, 2 bad input, 3 unreachable target; see commands.h).
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "args.h"
#include "commands.h"
#include "options.h"
#include "serve.h"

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
    {"design", cmd_design, "find the damper curve that meets targets, and its specification with a tolerance band"},
    {"run", cmd_run, "run a study file (no file: the built-in thesis study) into a report"},
    {"init", cmd_init, "write a commented example study file"},
    {"serve", serve_command, "the interactive tool: a local web page and JSON API (dampspec serve --help)"},
    {"damper", cmd_damper, "a damper curve's force and equivalent linear damping at velocity levels"},
    {"road", cmd_road, "write a road (ISO 8608 random road, bump, pothole, any input) as time,height"},
    {"weighting", cmd_weighting, "ISO 2631-1 comfort weighting |W(f)| (wk vertical, wd horizontal)"},
};

#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec COMMAND [OPTIONS]   (dampspec COMMAND --help for its options)\n\n");
    fprintf(out, "dampspec gives objective numbers for a damper specification: quarter- and half-car\n"
                 "models with linear, asymmetric and knee-point damper curves.\n\n"
                 "commands:\n");
    for (size_t i = 0; i < N_COMMANDS; i++) {
        fprintf(out, "  %-9s %s\n", commands[i].name, commands[i].summary);
    }
    fprintf(out, "\nunits: SI throughout: m, s, kg, N, N/m, N s/m (damping), m/s (damper velocity, positive in\n"
                 "rebound), rad, Hz. Displacements are positive up, from static equilibrium.\n"
                 "common options: --model quarter1|quarter2|half-roll|half-pitch (default quarter2, the thesis\n"
                 "reference car), --ms kg --ks N/m ..., --cs N s/m | --rebound LS[,HS,KNEE] --compression\n"
                 "LS[,HS,KNEE] | --damper-table FILE, --json.\n"
                 "example: dampspec modes --rebound 3000,1200,0.15 --compression 1500,800,0.1\n"
                 "exit status: 0 ok, 1 runtime failure, 2 bad input, 3 target cannot be reached.\n"
                 "dampspec help models|dampers|inputs lists the shared options in full.\n"
                 "dampspec --version prints the version.\n");
}

static const command *find(const char *name)
{
    for (size_t i = 0; i < N_COMMANDS; i++) {
        if (strcmp(name, commands[i].name) == 0) {
            return &commands[i];
        }
    }
    return NULL;
}

/* Every command's text and JSON goes to stdout through stdio: a failed write (a full disk, /dev/full, a
 * closed terminal) sets the stream's error flag and the buffered tail fails only at the flush, so the flag,
 * the final flush and the close are checked once here for every command. A command that succeeded then
 * exits 1 with one message; one that already failed keeps its status (its message came first). */
static int finish_stdout(int rc)
{
    errno = 0;
    int failed = fflush(stdout) != 0;
    int e = errno;
    failed = ferror(stdout) || failed;
    if (fclose(stdout) != 0 && !failed) {
        failed = 1;
        e = errno;
    }
    if (failed && rc == 0) {
        fprintf(stderr, "dampspec: error: cannot write standard output: %s\n",
                e != 0 ? strerror(e) : "write error");
        return 1;
    }
    return rc;
}

static int dispatch(int argc, char **argv);

int main(int argc, char **argv)
{
    return finish_stdout(dispatch(argc, argv));
}

static int dispatch(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc < 2 || strcmp(argv[1], "serve") != 0) {
        cli_json_track_memory(); /* one result per process (the server answers each request itself) */
    }
    if (argc < 2) {
        usage(stdout);
        return 0;
    }
    const char *name = argv[1];
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(name, "--version") == 0) {
        /* The library's version as loaded (version.h), so a mismatched build shows. */
        printf("dampspec %s\n", ds_version(NULL, NULL, NULL));
        return 0;
    }
    if (strcmp(name, "help") == 0) {
        /* "dampspec help CMD" is "dampspec CMD --help". */
        if (argc < 3) {
            usage(stdout);
            return 0;
        }
        if (cli_help_topic(argv[2], stdout) == 0) {
            return 0; /* models, dampers, inputs: the shared options in full */
        }
        const command *cmd = find(argv[2]);
        if (cmd != NULL) {
            char help[] = "--help";
            char *args[] = {argv[2], help, NULL};
            return cmd->run(2, args);
        }
        name = argv[2];
    } else {
        const command *cmd = find(name);
        if (cmd != NULL) {
            int rc = cmd->run(argc - 1, argv + 1);
            if (rc == 0 && cli_json_out_of_memory()) {
                /* A result was built while an allocation failed: it may be incomplete. */
                fprintf(stderr, "dampspec: error: out of memory: the results may be incomplete\n");
                rc = 1;
            }
            cli_flush_warnings(rc);
            return rc;
        }
    }
    fprintf(stderr, "dampspec: error: unknown command '%s'; accepted:", name);
    for (size_t i = 0; i < N_COMMANDS; i++) {
        fprintf(stderr, "%s %s", i ? "," : "", commands[i].name);
    }
    fprintf(stderr, " (dampspec --help lists them)\n");
    return 2;
}
