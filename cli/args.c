/* args.c: the flags every dampspec subcommand shares (cli/args.h): model parameters in the thesis's
 * notation, the damper curve, the road input, simulation and output options. Each bad value gets one
 * line naming the flag, the value and what is accepted, and exit status 2.
 * SPDX-License-Identifier: MIT */
#define _XOPEN_SOURCE 700 /* realpath() */
#include "args.h"

#include <dampspec/atomic_file.h>
#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define DEFAULT_CS 2113.62 /* thesis Table 3.2 damping [N s/m] */

/* Accepted range of a number. */
typedef enum rule { POSITIVE, NON_NEGATIVE, NON_ZERO, FINITE } rule;

static const char *rule_text(rule r)
{
    switch (r) {
    case POSITIVE:
        return "> 0";
    case NON_NEGATIVE:
        return ">= 0";
    case FINITE:
        return "(any sign)";
    case NON_ZERO:
    default:
        return "!= 0";
    }
}

static int rule_ok(rule r, double x)
{
    switch (r) {
    case POSITIVE:
        return x > 0.0;
    case NON_NEGATIVE:
        return x >= 0.0;
    case FINITE:
        return 1;
    case NON_ZERO:
    default:
        return x != 0.0;
    }
}

/* strtod over the whole text, finite only. */
static int to_double(const char *text, double *out)
{
    if (text == NULL || text[0] == '\0') {
        return 0;
    }
    /* C decimals only ("-1.25e-3"): strtod would also take hex, "inf" and "nan". */
    if (strspn(text, "0123456789+-.eE") != strlen(text)) {
        return 0;
    }
    char *end = NULL;
    errno = 0;
    double x = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(x)) {
        return 0;
    }
    *out = x;
    return 1;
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

/* A number with a range, the message naming the unit: "--ks = -5: must be a number > 0 (N/m)". */
static int parse_ranged(const char *flag, const char *text, rule r, const char *unit, double *out)
{
    double x;
    if (!to_double(text, &x) || !rule_ok(r, x)) {
        fprintf(stderr, "dampspec: error: %s = %s: must be a number %s%s%s%s\n", flag, text, rule_text(r),
                unit[0] ? " (" : "", unit, unit[0] ? ")" : "");
        return 2;
    }
    *out = x;
    return 0;
}

/* Wide but finite ranges of the inputs (issue 9): beyond them a run loses its digits or means nothing
 * (a 1e300 m step, a 1e-300 m/s knee), so they are refused up front naming the option. --help states
 * them. The vehicle's ranges live with the vehicle (ds_vehicle_param_bounds). */
#define SLOPE_MAX 1e8    /* damper slope [N s/m] */
#define KNEE_MIN 1e-6    /* knee velocity [m/s] */
#define KNEE_MAX 1e2     /* [m/s] */
#define HEIGHT_MIN 1e-9  /* |step|, sweep amplitude [m] */
#define HEIGHT_MAX 10.0  /* [m] */
#define VEL_MIN 1e-9     /* sweep velocity [m/s] */
#define VEL_MAX 1e2      /* [m/s] */
#define FREQ_MIN 1e-4    /* sweep frequencies [Hz] */
#define FREQ_MAX 1e6     /* [Hz] */
#define TIME_MAX 1e7     /* duration, ramp, sweep time [s] (116 days) */
#define RATE_MIN 1e-3    /* recording rate [Hz] */
#define RATE_MAX 1e8     /* [Hz] */

/* |x| within [lo, hi] (0 passes: the rule decides about zero): 0, else 2 after the message. */
static int check_range(const char *flag, const char *text, double x, double lo, double hi, const char *unit)
{
    if (x == 0.0 || (fabs(x) >= lo && fabs(x) <= hi)) {
        return 0;
    }
    fprintf(stderr, "dampspec: error: %s = %s: outside the accepted range %s[%g, %g] %s (see --help)\n", flag, text,
            x < 0.0 ? "|value| " : "", lo, hi, unit);
    return 2;
}

/* parse_ranged, then check_range. */
static int parse_bounded(const char *flag, const char *text, rule r, double lo, double hi, const char *unit,
                         double *out)
{
    int rc = parse_ranged(flag, text, r, unit, out);
    return rc != 0 ? rc : check_range(flag, text, *out, lo, hi, unit);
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

int cli_unknown_flag(const char *cmd, const char *flag)
{
    if (flag != NULL && flag[0] == '-') {
        fprintf(stderr, "dampspec: error: unknown option '%s' for 'dampspec %s'; see 'dampspec %s --help'\n", flag, cmd,
                cmd);
    } else {
        fprintf(stderr,
                "dampspec: error: unexpected argument '%s' for 'dampspec %s' (options start with --); "
                "see 'dampspec %s --help'\n",
                flag ? flag : "", cmd, cmd);
    }
    return 2;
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

void cli_help_common(FILE *out, int with_input)
{
    fprintf(out, "MODEL (SI units; shown with the thesis reference values that every parameter left out takes):\n"
                 "  --model quarter1|quarter2|half-roll|half-pitch|full (default quarter2)\n");
    for (int k = 0; k < (int)DS_MODEL_COUNT; k++) {
        help_model(out, (ds_model_kind)k);
    }
    fprintf(out, "  (half cars: k is per side, b1/b2 the CoG to the left/right wheel, kr the anti-roll bar,\n"
                 "  a1/a2 the CoG to the front/rear axle, speed sets the rear wheel's delay (a1 + a2)/speed;\n"
                 "  arb: anti-roll bar on body roll relative to the wheels' roll (x1 - x2)/(b1 + b2), N m/rad.\n"
                 "  full: a/b the CoG to the front/rear axle, tf/tr the tracks, y-cg the CoG left of the centre\n"
                 "  line; k-front/k-rear, mu-front/mu-rear per corner; arb-front/arb-rear per axle; per-corner\n"
                 "  overrides --k-fl --k-fr --k-rl --k-rr --mu-fl --mu-fr --mu-rl --mu-rr (default: the axle's))\n"
                 "DAMPER (the same curve at every mount; default linear 2113.62 N s/m):\n"
                 "  --cs C                               linear, C in N s/m\n"
                 "  --rebound LS[,HS,KNEE] --compression LS[,HS,KNEE]\n"
                 "                                       slopes N s/m, knee m/s; LS alone on both sides is an\n"
                 "                                       asymmetric linear curve; one side alone is symmetric\n"
                 "  --damper-table FILE                  CSV velocity,force (m/s, N), e.g. a dyno export\n"
                 "  --mount-damper MOUNT=SPEC            (repeatable) this curve at one mount or a group, the base\n"
                 "                                       curve above at the others; SPEC as compare's: C,\n"
                 "                                       rebound:LS,HS,KNEE/compression:LS,HS,KNEE, table:FILE.\n"
                 "                                       MOUNT: half-roll left right; half-pitch front rear;\n"
                 "                                       full fl fr rl rr, groups front rear left right; all\n");
    if (with_input) {
        fprintf(out, "INPUT (road height at every wheel, m, positive up):\n"
                     "  --step A [--ramp T]                  step of A m (ideal, or ramped over T s)\n"
                     "  --sweep F0:F1:T [--sweep-law log|linear] (--amplitude A | --velocity V) [--phase in|anti]\n"
                     "                                       sine sweep F0 -> F1 Hz over T s (default log), constant\n"
                     "                                       displacement A m or constant velocity V m/s; half cars:\n"
                     "                                       second wheel in phase or anti-phase (roll)\n"
                     "  --profile FILE                       CSV time,height (s, m)\n"
                     "  --excitation NAME                    which wheels the input drives: road (default: every\n"
                     "                                       wheel, the rear delayed by wheelbase/speed), bounce,\n"
                     "                                       pitch (= road: the front-rear phase is the delay),\n"
                     "                                       roll (right side -y), warp (FR, RL -y), or one wheel\n"
                     "                                       (fl fr rl rr, left right, front rear); no delay but road's\n"
                     );
        cli_help_road(out);
        fprintf(out, "SIMULATION AND OUTPUT:\n"
                     "  --duration S (s, default 5)  --rate HZ (recording rate, default 1000)\n"
                     "  --substeps N (internal steps per sample, default 1: exact for piecewise-linear curves;\n"
                     "  more only refines the road inside a step)  --input-order 1|3|5 (road polynomial, default 5)\n"
                     "  --json (one JSON object on stdout)  --csv FILE (write every channel)\n");
    }
    fprintf(out, "ACCEPTED RANGES (wide but finite; beyond them a run loses its digits): masses 1e-3..1e7 kg,\n"
                 "  inertias 1e-3..1e8 kg m^2, springs and tyres 1e-9..1e13 N/m, ct 0..1e9 N s/m, kr 0..1e13 N m/rad,\n"
                 "  lengths 1e-3..1e3 m, speed 1e-2..1e3 m/s; damper slopes 0..1e8 N s/m, knees 1e-6..100 m/s;\n"
                 "  |step| and sweep amplitude 1e-9..10 m, sweep velocity 1e-9..100 m/s, sweep 1e-4..1e6 Hz;\n"
                 "  duration, ramp and sweep time up to 1e7 s; rate 1e-3..1e8 Hz.\n");
    fprintf(out, "LIMITS:\n"
                 "  --max-memory BYTES  budget for the work every command estimates before it starts (recorded\n"
                 "                      channels, FFT buffers, DoE runs; default %.3g): larger work is refused,\n"
                 "                      exit 2, naming the options that make it large\n",
            DS_BUDGET_DEFAULT_BYTES);
    fprintf(out, "Every option also takes the form --name=value.\n");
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
static rule vehicle_rule(const char *pname)
{
    if ((strncmp(pname, "k-", 2) == 0 || strncmp(pname, "mu-", 3) == 0) && strlen(strchr(pname, '-') + 1) == 2) {
        return POSITIVE;
    }
    switch (ds_vehicle_param_range(pname)) {
    case 1:
        return NON_NEGATIVE;
    case 2:
        return FINITE;
    default:
        return POSITIVE;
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
        rule r = count == 2 ? POSITIVE : NON_NEGATIVE;
        if (!rule_ok(r, x)) {
            fprintf(stderr, "dampspec: error: %s = %s: %s = %s must be a number %s (%s)\n", flag, text, what[count], p,
                    rule_text(r), unit[count]);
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

    /* Repeatable: --mount-damper MOUNT=SPEC (resolved against the model in cli_common_finish). */
    if (strcmp(name, "mount-damper") == 0) {
        if (value == NULL || value[0] == '\0') {
            fprintf(stderr, "dampspec: error: --mount-damper needs MOUNT=SPEC (see --help)\n");
            return -1;
        }
        if (c->pending.n_mount >= sizeof c->pending.mount_text / sizeof c->pending.mount_text[0]) {
            fprintf(stderr, "dampspec: error: --mount-damper given more than %zu times\n",
                    sizeof c->pending.mount_text / sizeof c->pending.mount_text[0]);
            return -1;
        }
        c->pending.mount_text[c->pending.n_mount++] = value;
        *i += inline_value ? 1 : 2;
        return 1;
    }

    /* Flags without a value. */
    if (strcmp(name, "json") == 0) {
        if (inline_value) {
            fprintf(stderr, "dampspec: error: --json takes no value\n");
            return -1;
        }
        c->json = 1;
        *i += 1;
        return 1;
    }

    /* Road, bump and car-limit flags (cli/args_road.c). */
    int road_took = cli_take_road(c, name, flag, value, inline_value, i);
    if (road_took != 0) {
        return road_took;
    }

    /* Every other common flag takes a value: recognise it first, then demand the value. */
    int known = 0;
    static const char *const valued[] = {
        "model",     "cs",       "rebound", "compression", "damper-table", "step", "ramp", "sweep",    "sweep-law",
        "amplitude", "velocity", "phase",   "profile",     "duration",     "rate", "csv",  "substeps", "input-order",
        "excitation", "max-memory"};
    for (size_t k = 0; k < sizeof valued / sizeof valued[0] && !known; k++) {
        known = strcmp(name, valued[k]) == 0;
    }
    const char *canon = NULL; /* the flag's name in a static table, for the given-twice check */
    for (size_t k = 0; k < sizeof valued / sizeof valued[0]; k++) {
        if (strcmp(name, valued[k]) == 0) {
            canon = valued[k];
        }
    }
    size_t vf = SIZE_MAX;
    for (size_t k = 0; k < sizeof vehicle_flags / sizeof vehicle_flags[0]; k++) {
        if (strcmp(name, vehicle_flags[k]) == 0) {
            vf = k;
            known = 1;
            canon = vehicle_flags[k];
        }
    }
    if (!known) {
        return 0;
    }
    if (value == NULL || (!inline_value && strncmp(value, "--", 2) == 0 && !isdigit((unsigned char)value[2]))) {
        fprintf(stderr, "dampspec: error: %s needs a value (see --help)\n", flag);
        return -1;
    }
    /* Each option once: "--cs 1000 --cs 2000" would otherwise silently keep one of them. */
    for (size_t k = 0; k < c->pending.n_seen; k++) {
        if (c->pending.seen[k].name == canon) {
            fprintf(stderr, "dampspec: error: --%s given twice (%s, then %s): give each option once\n", canon,
                    c->pending.seen[k].value, value);
            return -1;
        }
    }
    if (c->pending.n_seen < sizeof c->pending.seen / sizeof c->pending.seen[0]) {
        c->pending.seen[c->pending.n_seen].name = canon;
        c->pending.seen[c->pending.n_seen].value = value;
        c->pending.n_seen++;
    }
    /* The flag text stays valid (it points into argv) for messages made after parsing. */
    const char *flag_stable = NULL;
    static const char *const stable[] = {"--model",        "--cs",        "--rebound",  "--compression",
                                         "--damper-table", "--step",      "--ramp",     "--sweep",
                                         "--sweep-law",    "--amplitude", "--velocity", "--phase",
                                         "--profile",      "--duration",  "--rate",     "--csv"};
    for (size_t k = 0; k < sizeof stable / sizeof stable[0]; k++) {
        if (strcmp(flag, stable[k]) == 0) {
            flag_stable = stable[k];
        }
    }
    int rc = 0;
    struct cli_pending *p = &c->pending;

    if (vf != SIZE_MAX) {
        const char *pname = vehicle_flags[vf];
        double x;
        if ((strcmp(pname, "a") == 0 || strcmp(pname, "b") == 0) && to_double(value, &x) && !(x > 0.0)) {
            fprintf(stderr,
                    "dampspec: error: %s = %s: must be a number > 0 (m): the CoG to the %s axle; the CoG must lie "
                    "inside the wheelbase\n",
                    flag, value, pname[0] == 'a' ? "front" : "rear");
            return -1;
        }
        rc = parse_ranged(flag, value, vehicle_rule(pname), ds_vehicle_param_unit(pname), &x);
        if (rc == 0) {
            size_t slot = p->n_params;
            for (size_t k = 0; k < p->n_params; k++) {
                if (strcmp(p->params[k].name, pname) == 0) {
                    slot = k; /* the last value given wins */
                }
            }
            if (slot >= sizeof p->params / sizeof p->params[0]) {
                fprintf(stderr, "dampspec: error: too many model parameters\n");
                return -1;
            }
            p->params[slot].name = pname;
            p->params[slot].value = x;
            if (slot == p->n_params) {
                p->n_params++;
            }
        }
    } else if (strcmp(name, "model") == 0) {
        ds_error err;
        ds_error_clear(&err);
        if (ds_model_kind_parse(value, &p->kind, &err) != DS_OK) {
            fprintf(stderr,
                    "dampspec: error: --model = %s: must be quarter1, quarter2, half-roll, half-pitch or full\n",
                    value);
            rc = 2;
        } else {
            p->kind_given = 1;
        }
    } else if (strcmp(name, "cs") == 0) {
        rc = damper_conflict(c, flag_stable);
        if (rc == 0) {
            rc = parse_bounded(flag, value, NON_NEGATIVE, 0.0, SLOPE_MAX, "N s/m", &p->cs);
        }
        if (rc == 0) {
            p->cs_text = value;
        }
    } else if (strcmp(name, "rebound") == 0 || strcmp(name, "compression") == 0) {
        rc = damper_conflict(c, flag_stable);
        if (rc == 0) {
            rc = check_side(flag, value);
        }
        if (rc == 0) {
            if (name[0] == 'r') {
                p->rebound_text = value;
            } else {
                p->compression_text = value;
            }
        }
    } else if (strcmp(name, "damper-table") == 0) {
        rc = damper_conflict(c, flag_stable);
        if (rc == 0) {
            p->table_path = value;
        }
    } else if (strcmp(name, "step") == 0) {
        rc = set_input(c, flag_stable);
        if (rc == 0) {
            rc = parse_bounded(flag, value, NON_ZERO, HEIGHT_MIN, HEIGHT_MAX, "m", &p->step);
        }
    } else if (strcmp(name, "ramp") == 0) {
        rc = parse_bounded(flag, value, NON_NEGATIVE, 0.0, TIME_MAX, "s", &p->ramp);
        p->ramp_given = rc == 0;
    } else if (strcmp(name, "sweep") == 0) {
        rc = set_input(c, flag_stable);
        if (rc == 0) {
            rc = parse_sweep(c, flag, value);
        }
    } else if (strcmp(name, "sweep-law") == 0) {
        if (strcmp(value, "log") == 0) {
            p->law = DS_SWEEP_LOG;
        } else if (strcmp(value, "linear") == 0) {
            p->law = DS_SWEEP_LINEAR;
        } else {
            fprintf(stderr, "dampspec: error: --sweep-law = %s: must be log or linear\n", value);
            rc = 2;
        }
        p->law_given = rc == 0;
    } else if (strcmp(name, "amplitude") == 0) {
        rc = parse_bounded(flag, value, POSITIVE, HEIGHT_MIN, HEIGHT_MAX, "m", &p->amplitude);
        p->amplitude_given = rc == 0;
    } else if (strcmp(name, "velocity") == 0) {
        rc = parse_bounded(flag, value, POSITIVE, VEL_MIN, VEL_MAX, "m/s", &p->velocity);
        p->velocity_given = rc == 0;
    } else if (strcmp(name, "phase") == 0) {
        if (strcmp(value, "in") == 0) {
            p->anti_phase = 0;
        } else if (strcmp(value, "anti") == 0) {
            p->anti_phase = 1;
        } else {
            fprintf(stderr, "dampspec: error: --phase = %s: must be in or anti\n", value);
            rc = 2;
        }
        p->phase_given = rc == 0;
    } else if (strcmp(name, "profile") == 0) {
        rc = set_input(c, flag_stable);
        if (rc == 0) {
            p->profile_path = value;
        }
    } else if (strcmp(name, "duration") == 0) {
        rc = parse_bounded(flag, value, POSITIVE, 0.0, TIME_MAX, "s", &c->sim.duration);
    } else if (strcmp(name, "rate") == 0) {
        rc = parse_bounded(flag, value, POSITIVE, RATE_MIN, RATE_MAX, "Hz", &c->sim.rate);
    } else if (strcmp(name, "max-memory") == 0) {
        /* One budget for every up-front estimate (budget.h): the recorded channels, FFT buffers, DoE runs. */
        rc = parse_ranged(flag, value, POSITIVE, "bytes", &c->max_memory);
        c->sim.max_bytes = c->max_memory;
    } else if (strcmp(name, "substeps") == 0 || strcmp(name, "input-order") == 0) {
        size_t k = 0;
        int is_order = name[0] == 'i';
        rc = cli_parse_size(flag, value, &k);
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
    } else if (strcmp(name, "excitation") == 0) {
        p->excitation = value; /* checked against the model in cli_common_finish */
    } else if (strcmp(name, "csv") == 0) {
        if (value[0] == '\0') {
            fprintf(stderr, "dampspec: error: --csv needs a file name\n");
            rc = 2;
        } else {
            c->csv_path = value;
        }
    }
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
static int load_number(const char *text, const char *key, const char *value, rule r, const char *unit, double *out)
{
    if (!to_double(value, out) || !rule_ok(r, *out)) {
        return load_error(text, "%s = %s: must be a number %s (%s)", key, value, rule_text(r), unit);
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
    if (is_step && load_number(text, "A", main_value, NON_ZERO, "m", &a) != 0) {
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
            rc = load_number(text, "duration", v, POSITIVE, "s", &l->sim.duration);
            l->duration_given = 1;
        } else if (strcmp(opt, "rate") == 0) {
            rc = load_number(text, "rate", v, POSITIVE, "Hz", &l->sim.rate);
        } else if (is_step && strcmp(opt, "ramp") == 0) {
            rc = load_number(text, "ramp", v, NON_NEGATIVE, "s", &ramp);
        } else if (is_sweep && strcmp(opt, "amplitude") == 0) {
            rc = load_number(text, "amplitude", v, POSITIVE, "m", &amplitude);
            amplitude_given = 1;
        } else if (is_sweep && strcmp(opt, "velocity") == 0) {
            rc = load_number(text, "velocity", v, POSITIVE, "m/s", &velocity);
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
