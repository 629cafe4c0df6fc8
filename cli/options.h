/* options.h: the command-line options as a table. One row per option: its name, what its value looks
 * like, how the value is read (kind, unit, sign rule, accepted range), which study-file key takes the same
 * setting, and its help text. The rows drive the parsing and its error text ("--ks = -5: must be a number
 * > 0 (N/m)"), the help pages, and "did you mean" for a mistyped option. The shared options (model,
 * damper, input, simulation, output) are cli_shared_options; each command's own rows are its table.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CLI_OPTIONS_H
#define DAMPSPEC_CLI_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

typedef enum cli_kind {
    CLI_SWITCH, /* no value (--json) */
    CLI_NUMBER, /* a finite decimal number with a sign rule and |x| within [lo, hi] */
    CLI_WHOLE,  /* a whole number from lo to hi */
    CLI_TEXT    /* any text; the command checks it (a file name, a list, a choice) */
} cli_kind;

typedef enum cli_rule { CLI_ANY, CLI_POSITIVE, CLI_NON_NEGATIVE, CLI_NON_ZERO } cli_rule;

/* The help groups of the shared options (dampspec help models|dampers|inputs). */
typedef enum cli_group {
    CLI_OWN,        /* a command's own option */
    CLI_MODEL,      /* --model and the car's parameters */
    CLI_DAMPER,     /* the damper curve */
    CLI_INPUT,      /* the road input */
    CLI_SIMULATION, /* recording and integration */
    CLI_OUTPUT,     /* --json, --csv */
    CLI_LIMITS      /* --max-memory */
} cli_group;

typedef struct cli_option cli_option;

/* Takes the option's value (NULL for a switch) into ctx (a cli_common for the shared options, a command's
 * settings for its own): 0, or 2 after the one error line. flag is the text as given ("--fmin"). */
typedef int (*cli_take_fn)(void *ctx, const cli_option *o, const char *flag, const char *value);

struct cli_option {
    const char *name;  /* without the leading "--" */
    const char *value; /* the value in help ("HZ", "log|linear"); NULL for a switch */
    cli_kind kind;
    const char *unit;  /* SI unit of a number ("" none) */
    cli_rule rule;
    double lo, hi;     /* numbers: |x| within [lo, hi] unless x = 0 (the rule decides about 0); hi = 0: no
                          range. Whole numbers: from lo to hi. */
    cli_group group;
    const char *study; /* the study-file key that takes the same setting ("load_cases.NAME.duration"), or
                          NULL when a study has none */
    const char *help;  /* the help text, wrapped by cli_options_help */
    cli_take_fn take;  /* where the value goes: cli_take_double stores a number at ctx + at */
    size_t at;         /* offset of the double in ctx for cli_take_double (offsetof) */
};

/* cli_option_number, then the number stored at (double *)((char *)ctx + o->at). */
int cli_take_double(void *ctx, const cli_option *o, const char *flag, const char *value);

/* "> 0", ">= 0", "!= 0" or "(any sign)"; and whether x obeys the rule. */
const char *cli_rule_text(cli_rule r);
int cli_rule_ok(cli_rule r, double x);

/* The row named name (without "--") in t[0..n), or NULL. */
const cli_option *cli_option_find(const cli_option t[], size_t n, const char *name);

/* The one reader of a number option's value (CLI_NUMBER: the sign rule, then the range; CLI_WHOLE: a
 * whole number from lo to hi): 0 and *out set, else 2 after one line "dampspec: error: --NAME = TEXT:
 * must be ..." naming the unit and what is accepted. */
int cli_option_number(const cli_option *o, const char *text, double *out);

/* The same checks for a number x already read from text (a list item): 0, or 2 after the message. */
int cli_option_check(const cli_option *o, const char *text, double x);

/* The rows of t[0..n) in group g (CLI_OWN: every row) as help lines: "  --name VALUE" then the help text
 * from column 39, wrapped before column 104. */
void cli_options_help(FILE *out, const cli_option t[], size_t n, cli_group g);

/* The shared options (model, damper, input, simulation, output, limits), without the car's parameters
 * (ds_vehicle_param_names lists those): *n rows. */
const cli_option *cli_shared_options(size_t *n);

/* The closest known option to flag ("--fmx" -> "fmax") among own[0..n_own), the shared options and the
 * car's parameters, when it is a plausible typo (ds_suggest); else NULL. */
const char *cli_option_suggest(const char *flag, const cli_option own[], size_t n_own);

/* Called first by each command: its name, its own option rows (for "did you mean") and the shared options
 * it refuses (NULL-terminated names without "--", each maybe followed by ": why"; "*" all; or NULL): help leaves those out, and cli_take_common
 * refuses them ("--csv does not apply to 'dampspec match'"). */
void cli_command_begin(const char *cmd, const cli_option own[], size_t n_own, const char *const refused[]);
/* The running command's name (cli_command_begin), or NULL. */
const char *cli_command_name(void);
/* 1 if the running command refuses the shared option name. */
int cli_command_refuses(const char *name);
/* "--NAME does not apply to 'dampspec CMD'" with the refused entry's reason ("name: why") or a pointer to
 * the command's help; arg is the option as given. Returns 2. */
int cli_refuse_option(const char *name, const char *arg);
/* `dampspec help TOPIC` for models, dampers, inputs: 0 after printing to out, -1 for another topic. */
int cli_help_topic(const char *topic, FILE *out);

#endif
