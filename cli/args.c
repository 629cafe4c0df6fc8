/* args.c: the flags every dampspec subcommand shares (cli/args.h): model parameters in the thesis's
 * notation, the damper curve, the road input, simulation and output options. Each bad value gets one
 * line naming the flag, the value and what is accepted, and exit status 2.
 * SPDX-License-Identifier: MIT */
#define _XOPEN_SOURCE 700 /* realpath() */
#include "args.h"
#include "options.h"

#include <dampspec/atomic_file.h>
#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/number_text.h>
#include <dampspec/ranges.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEFAULT_CS 2113.62 /* thesis Table 3.2 damping [N s/m] */

/* The one strict reader of a number's text (number_text.h). */
static int to_double(const char *text, double *out)
{
    return ds_number_parse(text, out);
}

int cli_parse_double(const char *flag, const char *text, double *out)
{
    double x;
    if (!to_double(text, &x)) {
        fprintf(stderr, "dampspec: error: %s = %s: must be a finite number\n", flag, text ? text : "(missing)");
        return 2;
    }
    *out = x;
    return 0;
}

int cli_parse_size(const char *flag, const char *text, size_t *out)
{
    const char *p = text;
    if (p == NULL || *p == '\0') {
        fprintf(stderr, "dampspec: error: %s = %s: must be a whole number >= 0\n", flag, text ? text : "(missing)");
        return 2;
    }
    for (const char *q = p; *q != '\0'; q++) {
        if (*q < '0' || *q > '9') {
            fprintf(stderr, "dampspec: error: %s = %s: must be a whole number >= 0\n", flag, text);
            return 2;
        }
    }
    errno = 0;
    unsigned long long v = strtoull(p, NULL, 10);
    if (errno == ERANGE || v > SIZE_MAX) {
        fprintf(stderr, "dampspec: error: %s = %s: too large\n", flag, text);
        return 2;
    }
    *out = (size_t)v;
    return 0;
}

/* Wide but finite ranges of the inputs (issue 9): beyond them a run loses its digits or means nothing
 * (a 1e300 m step, a 1e-300 m/s knee), so they are refused up front naming the option. --help states
 * them. The vehicle's ranges live with the vehicle (ds_vehicle_param_bounds). */
/* The same numbers as study files check (ranges.h). */
#define SLOPE_MAX DS_RANGE_SLOPE_MAX   /* damper slope [N s/m] */
#define KNEE_MIN DS_RANGE_KNEE_MIN     /* knee velocity [m/s] */
#define KNEE_MAX DS_RANGE_KNEE_MAX     /* [m/s] */
#define HEIGHT_MIN DS_RANGE_HEIGHT_MIN /* |step|, sweep amplitude [m] */
#define HEIGHT_MAX DS_RANGE_HEIGHT_MAX /* [m] */
#define VEL_MIN DS_RANGE_VEL_MIN       /* sweep velocity [m/s] */
#define VEL_MAX DS_RANGE_VEL_MAX       /* [m/s] */
#define FREQ_MIN DS_RANGE_FREQ_MIN     /* sweep frequencies [Hz] */
#define FREQ_MAX DS_RANGE_FREQ_MAX     /* [Hz] */
#define TIME_MAX DS_RANGE_TIME_MAX     /* duration, ramp, sweep time [s] (116 days) */
#define RATE_MIN DS_RANGE_RATE_MIN     /* recording rate [Hz] */
#define RATE_MAX DS_RANGE_RATE_MAX     /* [Hz] */

/* A number with a sign rule and |x| within [lo, hi] (hi = 0: no range), read by the option table's one
 * reader (options.h): "--ks = -5: must be a number > 0 (N/m)". */
static int parse_bounded(const char *flag, const char *text, cli_rule r, double lo, double hi, const char *unit,
                         double *out)
{
    const cli_option o = {.name = flag + 2, .kind = CLI_NUMBER, .unit = unit, .rule = r, .lo = lo, .hi = hi};
    return cli_option_number(&o, text, out);
}

static int parse_ranged(const char *flag, const char *text, cli_rule r, const char *unit, double *out)
{
    return parse_bounded(flag, text, r, 0.0, 0.0, unit, out);
}

/* The flags of the last finished cli_common (cli_common_finish), for naming them when a run turns
 * non-finite far from the input checks. */
static const struct cli_pending *last_flags;

/* 1 if text has "nan" or "inf" as a word (as printf writes a non-finite number). */
static int mentions_non_finite(const char *text)
{
    for (const char *p = text; *p != '\0'; p++) {
        const int start = p == text || !isalnum((unsigned char)p[-1]);
        if (start && (strncasecmp(p, "nan", 3) == 0 || strncasecmp(p, "inf", 3) == 0) &&
            !isalpha((unsigned char)p[3]) && strncasecmp(p, "infinity", 8) != 0) {
            return 1;
        }
    }
    return 0;
}

int cli_error(const ds_error *err, int exit_status)
{
    if (err == NULL) {
        fprintf(stderr, "dampspec: error: unknown failure\n");
    } else if (err->msg[0] != '\0' && (mentions_non_finite(err->msg) || err->code == DS_ENUMERIC) &&
               last_flags != NULL) {
        /* A run turned non-finite inside an analysis: the message names an internal quantity, so name the
         * options given as well, the only thing the user can change. */
        char given[1024] = "";
        size_t used = 0;
        for (size_t k = 0; k < last_flags->n_seen && used + 1 < sizeof given; k++) {
            int w = snprintf(given + used, sizeof given - used, " --%s %s", last_flags->seen[k].name,
                             last_flags->seen[k].value);
            used += w > 0 ? (size_t)w : 0;
        }
        if (used >= sizeof given) {
            used = sizeof given - 1;
        }
        fprintf(stderr, "dampspec: error: %s (the run turned %s; options given:%s; accepted ranges in --help)\n",
                err->msg, mentions_non_finite(err->msg) ? "non-finite" : "numerically singular",
                used > 0 ? given : " none");
    } else if (err->msg[0] != '\0') {
        fprintf(stderr, "dampspec: error: %s\n", err->msg);
    } else {
        fprintf(stderr, "dampspec: error: %s%s%s\n", err->param[0] ? err->param : "", err->param[0] ? ": " : "",
                ds_status_str(err->code));
    }
    return exit_status;
}

void cli_common_init(cli_common *c)
{
    memset(c, 0, sizeof *c);
    ds_vehicle_default(&c->vehicle, DS_MODEL_QUARTER2);
    ds_damper_linear(&c->damper, DEFAULT_CS, NULL);
    ds_sim_options_default(&c->sim);
    c->pending.kind = DS_MODEL_QUARTER2;
    c->pending.law = DS_SWEEP_LOG;
}

void cli_common_free(cli_common *c)
{
    if (c == NULL) {
        return;
    }
    free(c->profile_t);
    free(c->profile_y);
    c->profile_t = NULL;
    c->profile_y = NULL;
    ds_road_lines_free(c->road_lines);
    c->road_lines = NULL;
}

/* The vehicle parameter flags (all models); which apply is checked in cli_common_finish. */
static const char *const vehicle_flags[] = {
    "ms",       "mu",      "ks",        "kt",       "ct",    "m",     "ix",    "iy",    "m1",    "m2",
    "k",        "k1",      "k2",        "b1",       "b2",    "kr",    "a1",    "a2",    "speed", "arb",
    "a",        "b",       "tf",        "tr",       "y-cg",  "k-front", "k-rear", "mu-front", "mu-rear",
    "arb-front", "arb-rear", "k-fl",    "k-fr",     "k-rl",  "k-rr",  "mu-fl", "mu-fr", "mu-rl", "mu-rr"};

/* The accepted range of a vehicle flag: the library's, except that a per-corner override given on the
 * command line must be > 0 (the library's 0 means "not overridden"). */
static cli_rule vehicle_rule(const char *pname)
{
    if ((strncmp(pname, "k-", 2) == 0 || strncmp(pname, "mu-", 3) == 0) && strlen(strchr(pname, '-') + 1) == 2) {
        return CLI_POSITIVE;
    }
    switch (ds_vehicle_param_range(pname)) {
    case 1:
        return CLI_NON_NEGATIVE;
    case 2:
        return CLI_ANY;
    default:
        return CLI_POSITIVE;
    }
}

/* "LS" or "LS,HS,KNEE" with slopes >= 0 and knee > 0. */
static int check_side(const char *flag, const char *text)
{
    char buf[256];
    if (strlen(text) >= sizeof buf) {
        fprintf(stderr, "dampspec: error: %s: value too long\n", flag);
        return 2;
    }
    strcpy(buf, text);
    static const char *const what[3] = {"low-speed slope LS", "high-speed slope HS", "knee velocity KNEE"};
    static const char *const unit[3] = {"N s/m", "N s/m", "m/s"};
    size_t count = 0;
    char *p = buf;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        double x;
        if (count >= 3 || !to_double(p, &x)) {
            fprintf(stderr, "dampspec: error: %s = %s: must be LS or LS,HS,KNEE (slopes N s/m >= 0, knee m/s > 0)\n",
                    flag, text);
            return 2;
        }
        cli_rule r = count == 2 ? CLI_POSITIVE : CLI_NON_NEGATIVE;
        if (!cli_rule_ok(r, x)) {
            fprintf(stderr, "dampspec: error: %s = %s: %s = %s must be a number %s (%s)\n", flag, text, what[count], p,
                    cli_rule_text(r), unit[count]);
            return 2;
        }
        const double lo = count == 2 ? KNEE_MIN : 0.0, hi = count == 2 ? KNEE_MAX : SLOPE_MAX;
        if (x > hi || (x != 0.0 && x < lo)) {
            fprintf(stderr, "dampspec: error: %s = %s: %s = %s outside the accepted range [%g, %g] %s (see --help)\n",
                    flag, text, what[count], p, lo, hi, unit[count]);
            return 2;
        }
        count++;
        if (comma == NULL) {
            break;
        }
        p = comma + 1;
    }
    if (count == 2) {
        fprintf(stderr,
                "dampspec: error: %s = %s: must be LS or LS,HS,KNEE (2 numbers given; slopes N s/m, knee m/s)\n", flag,
                text);
        return 2;
    }
    return 0;
}

static int set_input(cli_common *c, const char *flag)
{
    if (c->pending.input_flag != NULL && strcmp(c->pending.input_flag, flag) != 0) {
        fprintf(stderr, "dampspec: error: %s and %s are alternatives: give one road input\n", c->pending.input_flag,
                flag);
        return 2;
    }
    c->pending.input_flag = flag;
    return 0;
}

/* Same damper form given twice in different ways. */
static int damper_conflict(const cli_common *c, const char *flag)
{
    const char *other = NULL;
    int linear = strcmp(flag, "--cs") == 0;
    int sides = strcmp(flag, "--rebound") == 0 || strcmp(flag, "--compression") == 0;
    int table = strcmp(flag, "--damper-table") == 0;
    if (!linear && c->pending.cs_text) {
        other = "--cs";
    } else if (!sides && c->pending.rebound_text) {
        other = "--rebound";
    } else if (!sides && c->pending.compression_text) {
        other = "--compression";
    } else if (!table && c->pending.table_path) {
        other = "--damper-table";
    }
    if (other != NULL) {
        fprintf(stderr,
                "dampspec: error: %s and %s are alternatives: give one damper form "
                "(--cs C | --rebound ... --compression ... | --damper-table FILE)\n",
                other, flag);
        return 2;
    }
    return 0;
}

/* "F0:F1:T" into v[]: 0, -1 if it is not three numbers, -2 unless 0 < F0 < F1 (Hz) and T > 0 (s). */
static int sweep_numbers(const char *text, double v[3])
{
    char buf[128];
    if (strlen(text) >= sizeof buf) {
        return -1;
    }
    strcpy(buf, text);
    char *p = buf;
    size_t count = 0;
    for (;;) {
        char *colon = strchr(p, ':');
        if (colon != NULL) {
            *colon = '\0';
        }
        if (count >= 3 || !to_double(p, &v[count])) {
            return -1;
        }
        count++;
        if (colon == NULL) {
            break;
        }
        p = colon + 1;
    }
    if (count != 3) {
        return -1;
    }
    return (v[0] > 0.0 && v[1] > v[0] && v[2] > 0.0) ? 0 : -2;
}

/* "F0:F1:T" with 0 < F0 < F1 and T > 0. */
static int parse_sweep(cli_common *c, const char *flag, const char *text)
{
    double v[3];
    int k = sweep_numbers(text, v);
    if (k == -1) {
        fprintf(stderr, "dampspec: error: %s = %s: must be F0:F1:T (start and end frequency Hz, duration s)\n", flag,
                text);
        return 2;
    }
    if (k == -2) {
        fprintf(stderr, "dampspec: error: %s = %s: needs 0 < F0 < F1 (Hz) and T > 0 (s)\n", flag, text);
        return 2;
    }
    if (v[0] < FREQ_MIN || v[1] > FREQ_MAX || v[2] > TIME_MAX) {
        fprintf(stderr,
                "dampspec: error: %s = %s: outside the accepted range (F0 >= %g Hz, F1 <= %g Hz, T <= %g s; see --help)\n",
                flag, text, FREQ_MIN, FREQ_MAX, TIME_MAX);
        return 2;
    }
    c->pending.f0 = v[0];
    c->pending.f1 = v[1];
    c->pending.sweep_time = v[2];
    return 0;
}

/* ---- the shared options' table ------------------------------------------------------------------- */

/* The flag text that stays valid after parsing (messages made in cli_common_finish name it). */
static const char *stable_flag(const char *name)
{
    static const char *const stable[] = {"--cs",   "--rebound", "--compression", "--damper-table",
                                         "--step", "--sweep",   "--profile"};
    for (size_t k = 0; k < sizeof stable / sizeof stable[0]; k++) {
        if (strcmp(name, stable[k] + 2) == 0) {
            return stable[k];
        }
    }
    return NULL;
}

static int take_model(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    struct cli_pending *p = &((cli_common *)ctx)->pending;
    ds_error err;
    ds_error_clear(&err);
    if (ds_model_kind_parse(value, &p->kind, &err) != DS_OK) {
        fprintf(stderr, "dampspec: error: --model = %s: must be quarter1, quarter2, half-roll, half-pitch or full\n",
                value);
        return 2;
    }
    p->kind_given = 1;
    return 0;
}

static int take_cs(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    cli_common *c = ctx;
    int rc = damper_conflict(c, stable_flag(o->name));
    if (rc == 0) {
        rc = cli_option_number(o, value, &c->pending.cs);
    }
    (void)flag;
    if (rc == 0) {
        c->pending.cs_text = value;
    }
    return rc;
}

static int take_side(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    cli_common *c = ctx;
    int rc = damper_conflict(c, stable_flag(o->name));
    if (rc == 0) {
        rc = check_side(flag, value);
    }
    if (rc == 0) {
        *(o->name[0] == 'r' ? &c->pending.rebound_text : &c->pending.compression_text) = value;
    }
    return rc;
}

static int take_table(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)flag;
    cli_common *c = ctx;
    int rc = damper_conflict(c, stable_flag(o->name));
    if (rc == 0) {
        c->pending.table_path = value;
    }
    return rc;
}

/* Repeatable: --mount-damper MOUNT=SPEC (resolved against the model in cli_common_finish). */
static int take_mount(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    struct cli_pending *p = &((cli_common *)ctx)->pending;
    if (value == NULL || value[0] == '\0') {
        fprintf(stderr, "dampspec: error: --mount-damper needs MOUNT=SPEC (see --help)\n");
        return 2;
    }
    if (p->n_mount >= sizeof p->mount_text / sizeof p->mount_text[0]) {
        fprintf(stderr, "dampspec: error: --mount-damper given more than %zu times\n",
                sizeof p->mount_text / sizeof p->mount_text[0]);
        return 2;
    }
    p->mount_text[p->n_mount++] = value;
    return 0;
}

/* --step, --sweep, --profile: one road input. */
static int take_input(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    cli_common *c = ctx;
    int rc = set_input(c, stable_flag(o->name));
    if (rc != 0) {
        return rc;
    }
    if (o->name[1] == 't') {
        return cli_option_number(o, value, &c->pending.step);
    }
    if (o->name[1] == 'w') {
        return parse_sweep(c, flag, value);
    }
    c->pending.profile_path = value;
    return 0;
}

/* --ramp, --amplitude, --velocity: a number and that it was given. */
static int take_given(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)flag;
    struct cli_pending *p = &((cli_common *)ctx)->pending;
    int *given = o->name[0] == 'r' ? &p->ramp_given : o->name[0] == 'a' ? &p->amplitude_given : &p->velocity_given;
    double *x = o->name[0] == 'r' ? &p->ramp : o->name[0] == 'a' ? &p->amplitude : &p->velocity;
    int rc = cli_option_number(o, value, x);
    *given = rc == 0;
    return rc;
}

static int take_law(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    struct cli_pending *p = &((cli_common *)ctx)->pending;
    if (strcmp(value, "log") != 0 && strcmp(value, "linear") != 0) {
        fprintf(stderr, "dampspec: error: --sweep-law = %s: must be log or linear\n", value);
        return 2;
    }
    p->law = value[1] == 'o' ? DS_SWEEP_LOG : DS_SWEEP_LINEAR;
    p->law_given = 1;
    return 0;
}

static int take_phase(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    struct cli_pending *p = &((cli_common *)ctx)->pending;
    if (strcmp(value, "in") != 0 && strcmp(value, "anti") != 0) {
        fprintf(stderr, "dampspec: error: --phase = %s: must be in or anti\n", value);
        return 2;
    }
    p->anti_phase = value[0] == 'a';
    p->phase_given = 1;
    return 0;
}

/* --substeps N and --input-order 1|3|5. */
static int take_sim_whole(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    cli_common *c = ctx;
    size_t k = 0;
    int is_order = o->name[0] == 'i';
    int rc = cli_parse_size(flag, value, &k);
    if (rc == 0 && is_order && k != 1 && k != 3 && k != 5) {
        fprintf(stderr, "dampspec: error: --input-order = %s: must be 1, 3 or 5 (road polynomial degree)\n", value);
        rc = 2;
    } else if (rc == 0 && !is_order && (k < 1 || k > 1000000)) {
        fprintf(stderr, "dampspec: error: --substeps = %s: must be a whole number from 1 to 1000000\n", value);
        rc = 2;
    }
    if (rc == 0) {
        *(is_order ? &c->sim.input_order : &c->sim.substeps) = (unsigned)k;
    }
    return rc;
}

static int take_excitation(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    ((cli_common *)ctx)->pending.excitation = value; /* checked against the model in cli_common_finish */
    return 0;
}

static int take_csv(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    if (value[0] == '\0') {
        fprintf(stderr, "dampspec: error: --csv needs a file name\n");
        return 2;
    }
    ((cli_common *)ctx)->csv_path = value;
    return 0;
}

/* One budget for every up-front estimate (budget.h): the recorded channels, FFT buffers, DoE runs. */
static int take_memory(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)flag;
    cli_common *c = ctx;
    int rc = cli_option_number(o, value, &c->max_memory);
    c->sim.max_bytes = c->max_memory;
    return rc;
}

static int take_json(void *ctx, const cli_option *o, const char *flag, const char *value)
{
    (void)o;
    (void)flag;
    (void)value;
    ((cli_common *)ctx)->json = 1;
    return 0;
}

/* Every shared option but the car's parameters (ds_vehicle_param_names); rows with take NULL are read by
 * cli/args_road.c (cli_take_road) and listed by cli_help_road. */
static const cli_option shared_options[] = {
    {.name = "model", .value = "quarter1|quarter2|half-roll|half-pitch|full", .kind = CLI_TEXT, .group = CLI_MODEL,
     .study = "vehicle.model", .help = "the car (default quarter2, the thesis reference quarter car)",
     .take = take_model},
    {.name = "cs", .value = "C", .kind = CLI_NUMBER, .unit = "N s/m", .rule = CLI_NON_NEGATIVE, .hi = SLOPE_MAX,
     .group = CLI_DAMPER, .study = "dampers.NAME.cs", .help = "linear, C in N s/m", .take = take_cs},
    {.name = "rebound", .value = "LS[,HS,KNEE]", .kind = CLI_TEXT, .group = CLI_DAMPER,
     .study = "dampers.NAME.rebound",
     .help = "slopes N s/m, knee m/s; LS alone on both sides is an asymmetric linear curve; one side alone is "
             "symmetric",
     .take = take_side},
    {.name = "compression", .value = "LS[,HS,KNEE]", .kind = CLI_TEXT, .group = CLI_DAMPER,
     .study = "dampers.NAME.compression", .help = "the compression side, as --rebound (magnitudes)",
     .take = take_side},
    {.name = "damper-table", .value = "FILE", .kind = CLI_TEXT, .group = CLI_DAMPER, .study = "dampers.NAME.table",
     .help = "CSV velocity,force (m/s, N), e.g. a dyno export", .take = take_table},
    {.name = "mount-damper", .value = "MOUNT=SPEC", .kind = CLI_TEXT, .group = CLI_DAMPER,
     .help = "(repeatable) this curve at one mount or a group, the base curve above at the others; SPEC as "
             "compare's: C, rebound:LS,HS,KNEE/compression:LS,HS,KNEE, table:FILE. MOUNT: half-roll left right; "
             "half-pitch front rear; full fl fr rl rr, groups front rear left right; all",
     .take = take_mount},
    {.name = "step", .value = "A", .kind = CLI_NUMBER, .unit = "m", .rule = CLI_NON_ZERO, .lo = HEIGHT_MIN,
     .hi = HEIGHT_MAX, .group = CLI_INPUT, .study = "load_cases.NAME.step",
     .help = "step of A m (ideal, or ramped over --ramp T s)", .take = take_input},
    {.name = "ramp", .value = "T", .kind = CLI_NUMBER, .unit = "s", .rule = CLI_NON_NEGATIVE, .hi = TIME_MAX,
     .group = CLI_INPUT, .study = "load_cases.NAME.ramp", .help = "the step's rise time", .take = take_given},
    {.name = "sweep", .value = "F0:F1:T", .kind = CLI_TEXT, .group = CLI_INPUT, .study = "load_cases.NAME.sweep",
     .help = "sine sweep F0 -> F1 Hz over T s, with --amplitude A or --velocity V", .take = take_input},
    {.name = "sweep-law", .value = "log|linear", .kind = CLI_TEXT, .group = CLI_INPUT,
     .study = "load_cases.NAME.sweep-law", .help = "the sweep's frequency law (default log)", .take = take_law},
    {.name = "amplitude", .value = "A", .kind = CLI_NUMBER, .unit = "m", .rule = CLI_POSITIVE, .lo = HEIGHT_MIN,
     .hi = HEIGHT_MAX, .group = CLI_INPUT, .study = "load_cases.NAME.amplitude",
     .help = "the sweep at constant displacement A m", .take = take_given},
    {.name = "velocity", .value = "V", .kind = CLI_NUMBER, .unit = "m/s", .rule = CLI_POSITIVE, .lo = VEL_MIN,
     .hi = VEL_MAX, .group = CLI_INPUT, .study = "load_cases.NAME.velocity",
     .help = "the sweep at constant velocity V m/s (A = V / (2 pi f))", .take = take_given},
    {.name = "phase", .value = "in|anti", .kind = CLI_TEXT, .group = CLI_INPUT, .study = "load_cases.NAME.phase",
     .help = "half cars: the second wheel in phase (default) or anti-phase (roll)", .take = take_phase},
    {.name = "profile", .value = "FILE", .kind = CLI_TEXT, .group = CLI_INPUT, .study = "load_cases.NAME.profile",
     .help = "CSV time,height (s, m)", .take = take_input},
    {.name = "excitation", .value = "NAME", .kind = CLI_TEXT, .group = CLI_INPUT,
     .help = "which wheels the input drives: road (default: every wheel, the rear delayed by wheelbase/speed), "
             "bounce, pitch (= road: the front-rear phase is the delay), roll (right side -y), warp (FR, RL -y), "
             "or one wheel (fl fr rl rr, left right, front rear); no delay but road's",
     .take = take_excitation},
    {.name = "road", .value = "SPEC", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "bump", .value = "H,L[,T0]", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "pothole", .value = "D,L[,T0]", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "seed", .value = "N", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "length", .value = "L", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "band", .value = "N_LO,N_HI", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "tracks", .value = "MODE", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "lines", .value = "N", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "fade", .value = "T", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "gravity", .kind = CLI_SWITCH, .group = CLI_INPUT},
    {.name = "lift-off", .kind = CLI_SWITCH, .group = CLI_INPUT},
    {.name = "bump-stop", .value = "GAP,K", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "rebound-stop", .value = "GAP,K", .kind = CLI_TEXT, .group = CLI_INPUT},
    {.name = "duration", .value = "S", .kind = CLI_NUMBER, .unit = "s", .rule = CLI_POSITIVE, .hi = TIME_MAX,
     .group = CLI_SIMULATION, .study = "load_cases.NAME.duration", .help = "simulated time (default 5 s)",
     .take = cli_take_double, .at = offsetof(cli_common, sim.duration)},
    {.name = "rate", .value = "HZ", .kind = CLI_NUMBER, .unit = "Hz", .rule = CLI_POSITIVE, .lo = RATE_MIN,
     .hi = RATE_MAX, .group = CLI_SIMULATION, .study = "load_cases.NAME.rate",
     .help = "recording rate (default 1000 Hz)", .take = cli_take_double, .at = offsetof(cli_common, sim.rate)},
    {.name = "substeps", .value = "N", .kind = CLI_WHOLE, .lo = 1, .hi = 1000000, .group = CLI_SIMULATION,
     .study = "load_cases.NAME.substeps",
     .help = "internal steps per sample (default 1: exact for piecewise-linear curves; more only refines the "
             "road inside a step)",
     .take = take_sim_whole},
    {.name = "input-order", .value = "1|3|5", .kind = CLI_WHOLE, .lo = 1, .hi = 5, .group = CLI_SIMULATION,
     .study = "load_cases.NAME.input-order", .help = "the road polynomial inside a step (default 5)",
     .take = take_sim_whole},
    {.name = "json", .kind = CLI_SWITCH, .group = CLI_OUTPUT, .help = "one JSON object on stdout",
     .take = take_json},
    {.name = "csv", .value = "FILE", .kind = CLI_TEXT, .group = CLI_OUTPUT, .help = "write every channel",
     .take = take_csv},
    {.name = "max-memory", .value = "BYTES", .kind = CLI_NUMBER, .unit = "bytes", .rule = CLI_POSITIVE,
     .group = CLI_LIMITS, .study = "max-memory",
     .help = "budget for the work every command estimates before it starts (recorded channels, FFT buffers, DoE "
             "runs): larger work is refused, exit 2, naming the options that make it large",
     .take = take_memory},
};

const cli_option *cli_shared_options(size_t *n)
{
    *n = sizeof shared_options / sizeof shared_options[0];
    return shared_options;
}

/* A car parameter (--ms, --k-fl, ...): the library's unit and range; the last value given wins. */
static int take_vehicle(cli_common *c, const char *pname, const char *flag, const char *value)
{
    struct cli_pending *p = &c->pending;
    double x;
    if ((strcmp(pname, "a") == 0 || strcmp(pname, "b") == 0) && to_double(value, &x) && !(x > 0.0)) {
        fprintf(stderr,
                "dampspec: error: %s = %s: must be a number > 0 (m): the CoG to the %s axle; the CoG must lie "
                "inside the wheelbase\n",
                flag, value, pname[0] == 'a' ? "front" : "rear");
        return 2;
    }
    int rc = parse_ranged(flag, value, vehicle_rule(pname), ds_vehicle_param_unit(pname), &x);
    if (rc != 0) {
        return rc;
    }
    size_t slot = p->n_params;
    for (size_t k = 0; k < p->n_params; k++) {
        if (strcmp(p->params[k].name, pname) == 0) {
            slot = k;
        }
    }
    if (slot >= sizeof p->params / sizeof p->params[0]) {
        fprintf(stderr, "dampspec: error: too many model parameters\n");
        return 2;
    }
    p->params[slot].name = pname;
    p->params[slot].value = x;
    if (slot == p->n_params) {
        p->n_params++;
    }
    return 0;
}

/* Each valued option once: "--cs 1000 --cs 2000" would otherwise silently keep one of them. 0 or 2. */
static int note_given(cli_common *c, const char *canon, const char *value)
{
    struct cli_pending *p = &c->pending;
    for (size_t k = 0; k < p->n_seen; k++) {
        if (p->seen[k].name == canon) {
            fprintf(stderr, "dampspec: error: --%s given twice (%s, then %s): give each option once\n", canon,
                    p->seen[k].value, value);
            return 2;
        }
    }
    if (p->n_seen < sizeof p->seen / sizeof p->seen[0]) {
        p->seen[p->n_seen].name = canon;
        p->seen[p->n_seen].value = value;
        p->n_seen++;
    }
    return 0;
}

int cli_take_common(cli_common *c, int argc, char **argv, int *i)
{
    const char *arg = argv[*i];
    if (arg == NULL || strncmp(arg, "--", 2) != 0) {
        return 0;
    }
    /* "--flag=value" and "--flag value" both work. */
    char flag[64];
    const char *value = NULL;
    const char *eq = strchr(arg, '=');
    size_t flen = eq ? (size_t)(eq - arg) : strlen(arg);
    if (flen >= sizeof flag) {
        return 0;
    }
    memcpy(flag, arg, flen);
    flag[flen] = '\0';
    int inline_value = eq != NULL;
    if (inline_value) {
        value = eq + 1;
    } else if (*i + 1 < argc) {
        value = argv[*i + 1];
    }
    const char *name = flag + 2;
    if (cli_command_refuses(name)) {
        cli_refuse_option(name, arg);
        return -1;
    }
    const cli_option *o = cli_option_find(shared_options, sizeof shared_options / sizeof shared_options[0], name);
    if (o != NULL && o->take == take_mount) {
        if (take_mount(c, o, flag, value) != 0) {
            return -1;
        }
        *i += inline_value ? 1 : 2;
        return 1;
    }
    if (o != NULL && o->kind == CLI_SWITCH && o->take != NULL) {
        if (inline_value) {
            fprintf(stderr, "dampspec: error: %s takes no value\n", flag);
            return -1;
        }
        o->take(c, o, flag, NULL);
        *i += 1;
        return 1;
    }
    /* Road, bump and car-limit flags (cli/args_road.c). */
    int road_took = cli_take_road(c, name, flag, value, inline_value, i);
    if (road_took != 0) {
        return road_took;
    }
    const char *canon = o != NULL && o->take != NULL ? o->name : NULL; /* static: for the given-twice check */
    for (size_t k = 0; k < sizeof vehicle_flags / sizeof vehicle_flags[0] && canon == NULL; k++) {
        if (strcmp(name, vehicle_flags[k]) == 0) {
            canon = vehicle_flags[k];
            o = NULL;
        }
    }
    if (canon == NULL) {
        return 0;
    }
    if (value == NULL || (!inline_value && strncmp(value, "--", 2) == 0 && !isdigit((unsigned char)value[2]))) {
        fprintf(stderr, "dampspec: error: %s needs a value (see --help)\n", flag);
        return -1;
    }
    if (note_given(c, canon, value) != 0) {
        return -1;
    }
    int rc = o != NULL ? o->take(c, o, flag, value) : take_vehicle(c, canon, flag, value);
    if (rc != 0) {
        return -1;
    }
    *i += inline_value ? 1 : 2;
    return 1;
}

int cli_take_common_or_fail(cli_common *c, const char *cmd, int argc, char **argv, int *i)
{
    const char *arg = argv[*i];
    int took = cli_take_common(c, argc, argv, i);
    if (took < 0) {
        return 2;
    }
    return took == 0 ? cli_unknown_flag(cmd, arg) : 0;
}

int cli_parse_threads(const char *text, size_t *out)
{
    int rc = cli_parse_size("--threads", text, out);
    if (rc == 0 && *out > 256) {
        fprintf(stderr, "dampspec: error: --threads = %zu: accepted 0 (every core) to 256\n", *out);
        rc = 2;
    }
    return rc;
}

int cli_check_nyquist(const ds_metric m[], size_t n, double rate)
{
    for (size_t j = 0; j < n; j++) {
        if (m[j].has_band && m[j].hi_hz > 0.5 * rate) {
            fprintf(stderr,
                    "dampspec: error: --response %s: band edge %g Hz is above the Nyquist frequency %g Hz "
                    "of --rate %g\n",
                    m[j].name, m[j].hi_hz, 0.5 * rate, rate);
            return 2;
        }
    }
    return 0;
}

/* The list "--ms --mu ..." of the flags a model reads. */
static void model_flags(ds_model_kind kind, char *out, size_t cap)
{
    const char *names[32];
    size_t n = ds_vehicle_param_names(kind, names, 32);
    out[0] = '\0';
    size_t used = 0;
    for (size_t k = 0; k < n && k < 32; k++) {
        int w = snprintf(out + used, cap - used, "%s--%s", k ? " " : "", names[k]);
        if (w < 0 || (size_t)w >= cap - used) {
            break;
        }
        used += (size_t)w;
    }
}

static int model_reads(ds_model_kind kind, const char *pname)
{
    const char *names[32];
    size_t n = ds_vehicle_param_names(kind, names, 32);
    for (size_t k = 0; k < n && k < 32; k++) {
        if (strcmp(names[k], pname) == 0) {
            return 1;
        }
    }
    return 0;
}

static int finish_damper(cli_common *c)
{
    struct cli_pending *p = &c->pending;
    ds_error err;
    ds_error_clear(&err);
    if (p->cs_text != NULL) {
        if (ds_damper_linear(&c->damper, p->cs, &err) != DS_OK) {
            ds_error_prefix(&err, "--cs");
            return cli_error(&err, 2);
        }
        c->damper_given = 1;
    } else if (p->rebound_text != NULL || p->compression_text != NULL) {
        /* The flags mean exactly the SPEC grammar's sides: build its text and parse it once. */
        char spec[600];
        if (p->rebound_text && p->compression_text) {
            snprintf(spec, sizeof spec, "rebound:%s/compression:%s", p->rebound_text, p->compression_text);
        } else if (p->rebound_text) {
            snprintf(spec, sizeof spec, "rebound:%s", p->rebound_text);
        } else {
            snprintf(spec, sizeof spec, "compression:%s", p->compression_text);
        }
        if (ds_damper_spec_parse(spec, &c->damper, &err) != DS_OK) {
            ds_error_prefix(&err, p->rebound_text ? "--rebound/--compression" : "--compression");
            return cli_error(&err, 2);
        }
        c->damper_given = 1;
    } else if (p->table_path != NULL) {
        if (ds_csv_read_damper_table(p->table_path, &c->damper, &err) != DS_OK) {
            char pre[320];
            snprintf(pre, sizeof pre, "--damper-table %s", p->table_path);
            if (strstr(err.msg, p->table_path) != NULL) {
                snprintf(pre, sizeof pre, "--damper-table");
            }
            ds_error_prefix(&err, pre);
            return cli_error(&err, 2);
        }
        c->damper_given = 1;
    }
    return 0;
}

/* --mount-damper MOUNT=SPEC, in the order given (a later one wins on a mount both name: "front=...
 * fl=..." gives FL its own), on top of the base damper at every mount. */
static int finish_mounts(cli_common *c)
{
    struct cli_pending *p = &c->pending;
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        c->dampers[j] = c->damper;
        c->mount_given[j] = 0;
    }
    char names[160];
    ds_model_mount_names(&c->model, names, sizeof names);
    for (size_t k = 0; k < p->n_mount; k++) {
        const char *text = p->mount_text[k];
        const char *eq = strchr(text, '=');
        char mount[32];
        size_t len = eq != NULL ? (size_t)(eq - text) : 0;
        if (eq == NULL || len == 0 || len >= sizeof mount || eq[1] == '\0') {
            fprintf(stderr, "dampspec: error: --mount-damper %s: must be MOUNT=SPEC, MOUNT one of the %s model's: %s\n",
                    text, ds_model_kind_name(c->model.kind), names);
            return 2;
        }
        memcpy(mount, text, len);
        mount[len] = '\0';
        int sel[DS_MAX_MOUNTS];
        if (ds_model_mount_select(&c->model, mount, sel) == 0) {
            fprintf(stderr, "dampspec: error: --mount-damper %s: the %s model has no mount '%s' (its mounts: %s)\n",
                    text, ds_model_kind_name(c->model.kind), mount, names);
            return 2;
        }
        ds_damper d;
        ds_error err;
        ds_error_clear(&err);
        if (ds_damper_spec_parse(eq + 1, &d, &err) != DS_OK) {
            char pre[320];
            snprintf(pre, sizeof pre, "--mount-damper %s", text);
            ds_error_prefix(&err, pre);
            return cli_error(&err, 2);
        }
        for (size_t j = 0; j < c->model.n_mounts; j++) {
            if (sel[j]) {
                c->dampers[j] = d;
                c->mount_given[j] = 1;
                c->any_mount_given = 1;
            }
        }
    }
    if (p->excitation != NULL) {
        ds_excitation e;
        size_t wheel = 0;
        ds_error err;
        ds_error_clear(&err);
        if (ds_model_excitation_parse(&c->model, p->excitation, &e, &wheel, &err) != DS_OK ||
            ds_model_excite(&c->model, e, wheel, &err) != DS_OK) {
            ds_error_prefix(&err, "--excitation");
            return cli_error(&err, 2);
        }
        c->excitation_given = 1;
        c->excitation = (int)e;
        c->excite_wheel = wheel;
    }
    return 0;
}

void cli_mount_dampers(const cli_common *c, ds_damper out[DS_MAX_MOUNTS])
{
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        out[j] = c->dampers[j];
    }
}

int cli_refuse_mount_dampers(const cli_common *c, const char *cmd, const char *why)
{
    if (!c->any_mount_given) {
        return 0;
    }
    fprintf(stderr, "dampspec: error: --mount-damper does not apply to 'dampspec %s': %s\n", cmd, why);
    return 2;
}

void cli_add_mount_dampers_json(const cli_common *c, json_t *root)
{
    if (!c->any_mount_given || root == NULL) {
        return;
    }
    json_t *obj = json_object();
    for (size_t j = 0; obj != NULL && j < c->model.n_mounts; j++) {
        char spec[512];
        ds_damper_spec_format(&c->dampers[j], spec, sizeof spec);
        json_object_set_new(obj, c->model.mount[j], json_string(spec));
    }
    json_object_set_new(root, "mount_dampers", obj);
}

void cli_dampers_text(const cli_common *c, char *buf, size_t len)
{
    char spec[512], shown[512];
    if (!c->any_mount_given) {
        ds_damper_spec_format(&c->damper, spec, sizeof spec);
        snprintf(buf, len, "damper %s %s", ds_damper_kind_name(c->damper.kind), spec);
        return;
    }
    size_t used = (size_t)snprintf(buf, len, "dampers");
    for (size_t j = 0; j < c->model.n_mounts && used < len; j++) {
        ds_damper_spec_format(&c->dampers[j], spec, sizeof spec);
        cli_display_numbers(spec, shown, sizeof shown);
        used += (size_t)snprintf(buf + used, len - used, "%s %s %s %s", j ? "," : "", c->model.mount[j],
                                 ds_damper_kind_name(c->dampers[j].kind), shown);
    }
}

static int finish_road(cli_common *c)
{
    struct cli_pending *p = &c->pending;
    ds_error err;
    ds_error_clear(&err);
    const char *in = p->input_flag;
    int is_step = in && strcmp(in, "--step") == 0;
    int is_sweep = in && strcmp(in, "--sweep") == 0;
    int is_profile = in && strcmp(in, "--profile") == 0;
    if (p->ramp_given && !is_step) {
        fprintf(stderr, "dampspec: error: --ramp applies to --step only\n");
        return 2;
    }
    if (!is_sweep && (p->law_given || p->amplitude_given || p->velocity_given)) {
        fprintf(stderr, "dampspec: error: %s applies to --sweep only\n",
                p->law_given         ? "--sweep-law"
                : p->amplitude_given ? "--amplitude"
                                     : "--velocity");
        return 2;
    }
    int half = c->vehicle.kind == DS_MODEL_HALF_ROLL || c->vehicle.kind == DS_MODEL_HALF_PITCH ||
               c->vehicle.kind == DS_MODEL_FULL;
    if (p->phase_given && !half) {
        fprintf(stderr, "dampspec: error: --phase applies to the half and full cars, not to --model %s\n",
                ds_model_kind_name(c->vehicle.kind));
        return 2;
    }
    if (p->phase_given && in == NULL) {
        fprintf(stderr, "dampspec: error: --phase needs a road input (--step, --sweep or --profile)\n");
        return 2;
    }
    ds_status st = DS_OK;
    const char *flag = in;
    if (is_step) {
        st = ds_road_step(&c->road, p->step, p->ramp, &err);
    } else if (is_sweep) {
        if (p->amplitude_given == p->velocity_given) {
            fprintf(stderr, "dampspec: error: --sweep needs exactly one of --amplitude A (m) or --velocity V (m/s)\n");
            return 2;
        }
        ds_amplitude_law al = p->velocity_given ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT;
        double a = p->velocity_given ? p->velocity : p->amplitude;
        st = ds_road_sweep(&c->road, p->f0, p->f1, p->sweep_time, p->law, al, a, &err);
    } else if (is_profile) {
        size_t n = 0;
        st = ds_csv_read_profile(p->profile_path, &c->profile_t, &c->profile_y, &n, &err);
        if (st == DS_OK) {
            st = ds_road_profile(&c->road, c->profile_t, c->profile_y, n, &err);
        }
    } else {
        return 0;
    }
    if (st != DS_OK) {
        ds_error_prefix(&err, flag);
        return cli_error(&err, 2);
    }
    c->road.anti_phase = p->anti_phase;
    c->road_given = 1;
    return 0;
}

static int check_output_folder(const char *flag, const char *path_given, const char *path);

/* An output file must go into an existing folder we may write: a bad path is bad input (exit 2), found
 * before any run is paid for. Errors while writing into a good folder stay I/O failures (exit 1). */
static int check_output_path(const char *flag, const char *path)
{
    /* What the target already is (atomic_file.h): "-", a device or a FIFO is written through; a folder,
     * socket or block device is refused; a symbolic link is resolved (its target's folder is checked). */
    ds_error err;
    ds_error_clear(&err);
    ds_atomic_mode mode = DS_ATOMIC_RENAME;
    if (ds_atomic_check_target(path, &mode, &err) != DS_OK) {
        ds_error_prefix(&err, flag);
        return cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
    }
    if (mode != DS_ATOMIC_RENAME) {
        return 0;
    }
    char *real = NULL;
    struct stat lst;
    if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
        real = realpath(path, NULL);
    }
    int rc = check_output_folder(flag, path, real != NULL ? real : path);
    free(real);
    return rc;
}

/* The folder of target (path itself, or its symbolic link's target) must exist and be writable. */
static int check_output_folder(const char *flag, const char *path_given, const char *path)
{
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (slash == NULL) {
        snprintf(dir, sizeof dir, ".");
    } else if (slash == path) {
        snprintf(dir, sizeof dir, "/");
    } else {
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr,
                "dampspec: error: %s %s: the folder '%s' does not exist (accepted: a file in an existing, "
                "writable folder)\n",
                flag, path_given, dir);
        return 2;
    }
    /* access() answers yes to root even on a read-only or virtual file system (/proc, /sys): a probe file
     * made and removed at once says whether the temporary output can really be created there. */
    char probe[4200];
    snprintf(probe, sizeof probe, "%s/.dampspec-probe-XXXXXX", dir);
    int fd = access(dir, W_OK | X_OK) == 0 ? mkstemp(probe) : -1;
    if (fd < 0) {
        fprintf(stderr,
                "dampspec: error: %s %s: the folder '%s' is not writable (accepted: a file in an existing, "
                "writable folder)\n",
                flag, path_given, dir);
        return 2;
    }
    close(fd);
    unlink(probe);
    return 0;
}

/* Warnings held until the command has finished: a command that then refuses its input (exit 2)
 * prints only its one error line; any other outcome prints them (cli_flush_warnings). */
static ds_warnings pending_warnings;

void cli_flush_warnings(int exit_status)
{
    if (exit_status != 2) {
        for (size_t k = 0; k < pending_warnings.n; k++) {
            fprintf(stderr, "dampspec: warning: %s\n", pending_warnings.w[k].msg);
        }
    }
    pending_warnings.n = 0;
}

/* A sweep that ends above the Nyquist frequency of the recording rate: the recorded channels alias, and
 * the road between samples (a polynomial through them, --input-order) no longer follows the sine unless
 * --substeps refines it. A warning, not a refusal: a run with enough substeps is still right at its
 * samples, and a user may want a short look past the band. `dampspec sweep`, whose product is the
 * spectrum of the record, refuses it outright, and every band edge of a response is checked. */
static void warn_above_nyquist(const cli_common *c)
{
    if (!c->road_given || c->road.kind != DS_ROAD_SWEEP || !(c->road.f1_hz > 0.5 * c->sim.rate) ||
        pending_warnings.n >= DS_WARNINGS_MAX) {
        return;
    }
    ds_warning *w = &pending_warnings.w[pending_warnings.n++];
    memset(w, 0, sizeof *w);
    snprintf(w->code, sizeof w->code, "sweep_nyquist");
    snprintf(w->param, sizeof w->param, "--sweep");
    w->value = c->road.f1_hz;
    snprintf(w->msg, sizeof w->msg,
             "--sweep ends at %g Hz, above the Nyquist frequency %g Hz of --rate %g: the recorded channels alias "
             "there and the road between samples is only interpolated; raise --rate above %g Hz",
             c->road.f1_hz, 0.5 * c->sim.rate, c->sim.rate, 2.0 * c->road.f1_hz);
}

/* Valid but implausible input (a unit slip, most often) is said on stderr; the run goes on. */
static int warn_implausible(const cli_common *c)
{
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = 0; j < c->model.n_mounts; j++) {
        dampers[j] = c->damper;
    }
    ds_warnings w;
    ds_error err;
    ds_error_clear(&err);
    const ds_status st = ds_plausibility_check(&c->model, dampers, c->model.n_mounts, c->road_given ? &c->road : NULL,
                                               &w, &err);
    if (st == DS_ENOMEM) {
        return cli_error(&err, 1);
    }
    if (st != DS_OK) {
        return 0; /* the modes cannot be computed: the command's own analysis reports why */
    }
    for (size_t k = 0; k < w.n && pending_warnings.n < DS_WARNINGS_MAX; k++) {
        pending_warnings.w[pending_warnings.n++] = w.w[k];
    }
    return 0;
}

int cli_common_finish(cli_common *c)
{
    struct cli_pending *p = &c->pending;
    last_flags = p;
    ds_error err;
    ds_error_clear(&err);

    /* Vehicle: the reference car of the chosen kind, then the parameters given. */
    ds_vehicle_default(&c->vehicle, p->kind);
    for (size_t k = 0; k < p->n_params; k++) {
        const char *pname = p->params[k].name;
        if (strcmp(pname, "speed") == 0 && cli_road_uses_speed(c) && !model_reads(p->kind, pname)) {
            continue; /* the road's speed (cli/args_road.c) */
        }
        if (!model_reads(p->kind, pname)) {
            char list[256];
            model_flags(p->kind, list, sizeof list);
            fprintf(stderr, "dampspec: error: --%s does not apply to --model %s (its parameters: %s)\n", pname,
                    ds_model_kind_name(p->kind), list);
            return 2;
        }
        if (ds_vehicle_set(&c->vehicle, pname, p->params[k].value, &err) != DS_OK) {
            return cli_error(&err, 2);
        }
    }
    if (ds_vehicle_check(&c->vehicle, &err) != DS_OK) {
        /* Name the option: the field "m_s" is the flag --ms, "k_front" is --k-front (a short name is the
         * field with its underscores dashed, else dropped). */
        char dashed[64], dropped[64], opt[80];
        size_t nd = 0;
        for (const char *q = err.param; *q != '\0' && nd + 1 < sizeof dropped; q++) {
            if (*q != '_') {
                dropped[nd++] = *q;
            }
        }
        dropped[nd] = '\0';
        snprintf(dashed, sizeof dashed, "%s", err.param);
        for (char *q = dashed; *q != '\0'; q++) {
            *q = *q == '_' ? '-' : *q;
        }
        snprintf(opt, sizeof opt, "--%s", model_reads(p->kind, dashed) ? dashed : dropped);
        if (err.param[0] != '\0') {
            ds_error_prefix(&err, opt);
        }
        return cli_error(&err, 2);
    }
    if (ds_model_build(&c->model, &c->vehicle, &err) != DS_OK) {
        return cli_error(&err, 2);
    }
    int rc = finish_damper(c);
    if (rc == 0) {
        rc = finish_mounts(c);
    }
    if (rc == 0) {
        rc = finish_road(c);
    }
    if (rc == 0) {
        rc = cli_finish_road_extra(c);
    }
    if (rc == 0 && c->excitation_given) {
        /* The pattern travels with the road, so every model a command builds for it (DoE runs, matched and
         * compared cars) drives the same wheels as c->model. */
        c->road.excitation = c->excitation;
        c->road.excite_wheel = c->excite_wheel;
    }
    if (rc == 0 && c->csv_path != NULL) {
        rc = check_output_path("--csv", c->csv_path);
    }
    if (rc == 0) {
        rc = warn_implausible(c);
    }
    if (rc == 0) {
        warn_above_nyquist(c);
    }
    return rc;
}

int cli_write_file(const char *path, const char *text)
{
    if (path == NULL || path[0] == '\0') {
        fprintf(stderr, "dampspec: error: output file name is empty\n");
        return 1;
    }
    ds_error err;
    ds_error_clear(&err);
    if (ds_atomic_write_text(path, text ? text : "", &err) != DS_OK) {
        return cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
    }
    return 0;
}

const char *const cli_input_flags[] = {"step",    "ramp",     "sweep", "sweep-law", "amplitude",   "velocity", "phase",
                                       "profile", "duration", "rate",  "substeps",  "input-order",
                                       /* cli/args_road.c */
                                       "road", "bump", "pothole", "seed", "length", "band", "tracks", "lines", "fade",
                                       "gravity", "lift-off", "bump-stop", "rebound-stop", NULL};

int cli_flag_in(const char *arg, const char *const names[])
{
    if (arg == NULL || strncmp(arg, "--", 2) != 0) {
        return 0;
    }
    const char *name = arg + 2;
    size_t n = strcspn(name, "=");
    for (size_t k = 0; names[k] != NULL; k++) {
        if (strlen(names[k]) == n && strncmp(name, names[k], n) == 0) {
            return 1;
        }
    }
    return 0;
}

int cli_not_applicable(const char *cmd, const char *arg)
{
    size_t n = strcspn(arg, "=");
    fprintf(stderr, "dampspec: error: %.*s does not apply to 'dampspec %s'; see 'dampspec %s --help'\n", (int)n, arg,
            cmd, cmd);
    return 2;
}

int cli_json_or_csv(const cli_common *c)
{
    if (c->json && c->csv_path != NULL) {
        fprintf(stderr, "dampspec: error: --json and --csv are alternatives: give one\n");
        return 2;
    }
    return 0;
}

void cli_help_load(FILE *out)
{
    fprintf(out,
            "  --load NAME=SPEC       a named load case (repeat for several; instead of --step/--sweep/--profile):\n"
            "                         step:A[,ramp=T]  step of A m, ramped over T s\n"
            "                         sweep:F0:F1:T,amplitude=A|velocity=V[,law=log|linear]\n"
            "                         profile:FILE     CSV time,height (s, m), FILE without commas\n"
            "                         each may add ,phase=in|anti (half cars), ,duration=S (s; default\n"
            "                         --duration, a sweep T + ring-out) and ,rate=HZ (default --rate);\n"
            "                         NAME: letters, digits, '_', '-'\n");
}

void cli_load_free(cli_load *l)
{
    if (l == NULL) {
        return;
    }
    free(l->profile_t);
    free(l->profile_y);
    l->profile_t = NULL;
    l->profile_y = NULL;
}

/* One "--load TEXT: <what>" line; returns 2. */
static int load_error(const char *text, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static int load_error(const char *text, const char *fmt, ...)
{
    char what[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    fprintf(stderr, "dampspec: error: --load %s: %s\n", text, what);
    return 2;
}

/* A key=value option's number with its range, "ramp = -1: must be a number >= 0 (s)". */
static int load_number(const char *text, const char *key, const char *value, cli_rule r, const char *unit, double *out)
{
    if (!to_double(value, out) || !cli_rule_ok(r, *out)) {
        return load_error(text, "%s = %s: must be a number %s (%s)", key, value, cli_rule_text(r), unit);
    }
    return 0;
}

int cli_parse_load(const cli_common *c, const char *text, cli_load *l)
{
    memset(l, 0, sizeof *l);
    static const char *const grammar =
        "expected NAME=step:A[,ramp=T] | NAME=sweep:F0:F1:T,amplitude=A|velocity=V"
        "[,law=log|linear] | NAME=profile:FILE, each [,phase=in|anti][,duration=S][,rate=HZ]";
    const char *eq = strchr(text, '=');
    if (eq == NULL) {
        return load_error(text, "%s", grammar);
    }
    size_t len = (size_t)(eq - text);
    if (len == 0 || len >= sizeof l->name) {
        return load_error(text, "the name before '=' must have 1 to %zu characters", sizeof l->name - 1);
    }
    memcpy(l->name, text, len);
    l->name[len] = '\0';
    if (!ds_compare_case_name_ok(l->name)) {
        return load_error(text, "the name '%s' may hold letters, digits, '_', '-' only", l->name);
    }
    char body[512];
    if (strlen(eq + 1) >= sizeof body) {
        return load_error(text, "value too long");
    }
    strcpy(body, eq + 1);
    char *colon = strchr(body, ':');
    if (colon == NULL) {
        return load_error(text, "%s", grammar);
    }
    *colon = '\0';
    const char *kind = body;
    char *main_value = colon + 1;
    char *opts = strchr(main_value, ',');
    if (opts != NULL) {
        *opts++ = '\0';
    }
    int is_step = strcmp(kind, "step") == 0, is_sweep = strcmp(kind, "sweep") == 0;
    int is_profile = strcmp(kind, "profile") == 0;
    if (!is_step && !is_sweep && !is_profile) {
        return load_error(text, "kind '%s': must be step, sweep or profile", kind);
    }
    double a = 0.0, ramp = 0.0, amplitude = 0.0, velocity = 0.0, sweep[3] = {0.0, 0.0, 0.0};
    int amplitude_given = 0, velocity_given = 0, phase_given = 0, anti = 0;
    ds_sweep_law law = DS_SWEEP_LOG;
    l->sim = c->sim;
    if (is_step && load_number(text, "A", main_value, CLI_NON_ZERO, "m", &a) != 0) {
        return 2;
    }
    if (is_sweep) {
        int k = sweep_numbers(main_value, sweep);
        if (k != 0) {
            return load_error(text, "%s: %s", main_value,
                              k == -1 ? "must be F0:F1:T (start and end frequency Hz, duration s)"
                                      : "needs 0 < F0 < F1 (Hz) and T > 0 (s)");
        }
    }
    if (is_profile && main_value[0] == '\0') {
        return load_error(text, "profile: needs a file name");
    }
    /* The options, key=value separated by ','. */
    for (char *opt = opts; opt != NULL;) {
        char *next = strchr(opt, ',');
        if (next != NULL) {
            *next++ = '\0';
        }
        char *v = strchr(opt, '=');
        if (v == NULL) {
            return load_error(text, "option '%s': expected KEY=VALUE", opt);
        }
        *v++ = '\0';
        int rc = 0;
        if (strcmp(opt, "duration") == 0) {
            rc = load_number(text, "duration", v, CLI_POSITIVE, "s", &l->sim.duration);
            l->duration_given = 1;
        } else if (strcmp(opt, "rate") == 0) {
            rc = load_number(text, "rate", v, CLI_POSITIVE, "Hz", &l->sim.rate);
        } else if (is_step && strcmp(opt, "ramp") == 0) {
            rc = load_number(text, "ramp", v, CLI_NON_NEGATIVE, "s", &ramp);
        } else if (is_sweep && strcmp(opt, "amplitude") == 0) {
            rc = load_number(text, "amplitude", v, CLI_POSITIVE, "m", &amplitude);
            amplitude_given = 1;
        } else if (is_sweep && strcmp(opt, "velocity") == 0) {
            rc = load_number(text, "velocity", v, CLI_POSITIVE, "m/s", &velocity);
            velocity_given = 1;
        } else if (is_sweep && strcmp(opt, "law") == 0) {
            if (strcmp(v, "log") != 0 && strcmp(v, "linear") != 0) {
                return load_error(text, "law = %s: must be log or linear", v);
            }
            law = strcmp(v, "log") == 0 ? DS_SWEEP_LOG : DS_SWEEP_LINEAR;
        } else if (strcmp(opt, "phase") == 0) {
            if (strcmp(v, "in") != 0 && strcmp(v, "anti") != 0) {
                return load_error(text, "phase = %s: must be in or anti", v);
            }
            anti = strcmp(v, "anti") == 0;
            phase_given = 1;
        } else {
            return load_error(text, "unknown option '%s' for a %s case (accepted: %s)", opt, kind,
                              is_step    ? "ramp, phase, duration, rate"
                              : is_sweep ? "amplitude, velocity, law, phase, duration, rate"
                                         : "phase, duration, rate");
        }
        if (rc != 0) {
            return rc;
        }
        opt = next;
    }
    int half = c->vehicle.kind == DS_MODEL_HALF_ROLL || c->vehicle.kind == DS_MODEL_HALF_PITCH ||
               c->vehicle.kind == DS_MODEL_FULL;
    if (phase_given && !half) {
        return load_error(text, "phase applies to the half and full cars, not to --model %s",
                          ds_model_kind_name(c->vehicle.kind));
    }
    ds_error err;
    ds_error_clear(&err);
    ds_status st = DS_OK;
    if (is_step) {
        st = ds_road_step(&l->road, a, ramp, &err);
    } else if (is_sweep) {
        if (amplitude_given == velocity_given) {
            return load_error(text, "a sweep needs exactly one of amplitude=A (m) or velocity=V (m/s)");
        }
        st = ds_road_sweep(&l->road, sweep[0], sweep[1], sweep[2], law,
                           velocity_given ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT,
                           velocity_given ? velocity : amplitude, &err);
    } else {
        size_t n = 0;
        st = ds_csv_read_profile(main_value, &l->profile_t, &l->profile_y, &n, &err);
        if (st == DS_OK) {
            st = ds_road_profile(&l->road, l->profile_t, l->profile_y, n, &err);
        }
    }
    if (st != DS_OK) {
        char pre[600];
        snprintf(pre, sizeof pre, "--load %s", text);
        ds_error_prefix(&err, pre);
        cli_load_free(l);
        return cli_error(&err, 2);
    }
    /* As --phase: the second wheel of a half car gets -y (roll or pitch excitation). */
    l->road.anti_phase = anti;
    return 0;
}

/* The value of argv[i] when it is flag ("--name V" or "--name=V"), else NULL. */
static const char *flag_value(int argc, char **argv, int i, const char *flag)
{
    size_t n = strlen(flag);
    if (strncmp(argv[i], flag, n) != 0) {
        return NULL;
    }
    if (argv[i][n] == '=') {
        return argv[i] + n + 1;
    }
    if (argv[i][n] == '\0') {
        return i + 1 < argc ? argv[i + 1] : "";
    }
    return NULL;
}

int cli_refuse_repeats(int argc, char **argv, const char *const once[])
{
    for (size_t k = 0; once[k] != NULL; k++) {
        const char *first = NULL;
        for (int i = 1; i < argc; i++) {
            const char *v = flag_value(argc, argv, i, once[k]);
            if (v == NULL) {
                continue;
            }
            if (first != NULL) {
                fprintf(stderr, "dampspec: error: %s given twice (%s, then %s): give each option once\n", once[k],
                        first, v);
                return 2;
            }
            first = v;
            i += argv[i][strlen(once[k])] == '\0'; /* skip the value */
        }
    }
    return 0;
}
