/* cmd_compare.c: `dampspec compare`: N named dampers on the same car and one or several load cases
 * (issue 4; thesis section 3.5): every metric of every case side by side, absolute and relative to the
 * first damper (the baseline), with the best of each row marked (smallest magnitude where lower is
 * better; see --help). Several cases are given as --load NAME=SPEC; their rows read "NAME.metric".
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/compare.h>
#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/metric.h>

#include "args.h"
#include "commands.h"
#include "options.h"


static void usage(FILE *out)
{
    fprintf(
        out,
        "usage: dampspec compare [MODEL] (--step A | --sweep F0:F1:T ... | --load NAME=SPEC ...)\n"
        "                        --damper NAME=SPEC --damper NAME=SPEC ...\n"
        "                        [--response CHANNEL.KEY[@LO:HI]] ... [--threads N] [--json | --csv FILE]\n\n"
        "Simulates each damper (2 to %d; the first is the baseline) at every mount of the same car on the same\n"
        "load case(s) and lists every metric side by side: the value, and in brackets the change relative to the\n"
        "baseline. Where best is the smallest |value| it is the relative change of the magnitude,\n"
        "100 (|value| - |baseline|) / |baseline| %% (a peak of -5 against a baseline of 10 is -50 %%); for the\n"
        "other rows the change of the value, 100 (value - baseline) / |baseline| %%. '*' marks the best damper\n"
        "of a row, every one of them when several tie, none when all are equal.\n"
        "One load case: the INPUT flags below. Several (1 to %d): --load NAME=SPEC each; every metric is\n"
        "then given per case, its row named NAME.metric (e.g. kerb.body.overshoot_pct), and a --response\n"
        "applies to every case it fits (step keys to steps, band keys to sweeps; an error if it fits none).\n"
        "  e.g. --load kerb=step:0.05 --load washboard=sweep:0.5:15:60,velocity=0.1\n\n"
        "  --damper NAME=SPEC     NAME: letters, digits, '_', '.', '-'. SPEC (N s/m, m/s, compression as\n"
        "                         magnitudes): C | linear:C | rebound:LS[,HS,KNEE]/compression:LS[,HS,KNEE]\n"
        "                         | rebound:... alone (symmetric) | table:PATH (CSV velocity,force), e.g.\n"
        "                         asym_knee=rebound:3000,1200,0.1/compression:1500,600,0.1\n"
        "  --response ...         only these rows (grammar as in dampspec doe --help); default every metric:\n"
        "                         step: every stepinfo key of every coordinate and the damper extremes;\n"
        "                         sweep: time_rms, spectral_rms, peak, peak_hz of displacement, acceleration,\n"
        "                         travel and tyre force in each default band (0:1 1:3 3:8 8:15 Hz) it reaches\n"
        "  best: the smallest |value| (values within 1e-12 of the row's largest |value| tie) for RMS,\n"
        "        peaks, overshoot, undershoot, settling time, accelerations,\n"
        "        jerk, travel, damper velocity and force (calmer body, better road holding, less travel);\n"
        "        no best for final value, peak time, rise time, peak_hz (positions and trade-offs).\n"
        "  A sweep without --duration records T + 30 time constants of the slowest mode (the longest over\n"
        "  the dampers) so the response rings out.\n"
        "  --threads N            worker threads (0 = every core); results do not depend on it\n"
        "  --csv FILE             one row per metric: metric, unit, each damper's value, each relative %%, best\n"
        "                         (tied best dampers joined by ';'; with --load the metric column reads\n"
        "                         NAME.metric); the alternative to --json\n"
        "  --json                 {\"model\", \"input\", \"dampers\": [{\"name\", \"spec\"}], \"metrics\": "
        "[{\"name\",\n"
        "                         \"unit\", \"best_rule\": \"lower\"|\"none\", \"relative_of\": "
        "\"magnitude\"|\"value\",\n"
        "                         \"values\": {NAME: v}, \"relative_pct\": {NAME: r}, \"best\": NAME | null (null\n"
        "                         when several tie), \"best_all\": [every tied best NAME]}]}; with --load, grouped\n"
        "                         by load case:\n"
        "                         {\"model\", \"dampers\", \"load_cases\": [{\"name\", \"input\", \"metrics\": "
        "[...]}]}\n"
        "                         (each \"input\" with \"anti_phase\" on the half cars)\n",
        DS_COMPARE_MAX_DAMPERS, DS_COMPARE_MAX_CASES);
    cli_help_load(out);
    fprintf(out, "\n");
    cli_help_common(out, 1);
}

static int append(char **s, size_t *len, size_t *cap, const char *text)
{
    size_t n = strlen(text);
    if (*s == NULL) {
        return -1;
    }
    if (*len + n + 1 > *cap) {
        while (*len + n + 1 > *cap) {
            *cap *= 2;
        }
        char *t = realloc(*s, *cap);
        if (t == NULL) {
            free(*s);
            *s = NULL;
            return -1;
        }
        *s = t;
    }
    memcpy(*s + *len, text, n + 1);
    *len += n;
    return 0;
}

/* A row's name: the metric, "CASE.metric" when the cases are named (--load). */
static void row_label(const ds_compare_result *r, size_t m, int grouped, char *buf, size_t len)
{
    if (grouped) {
        snprintf(buf, len, "%s.%s", r->cases[r->row_case[m]].name, r->metrics[m].name);
    } else {
        snprintf(buf, len, "%s", r->metrics[m].name);
    }
}

/* Every tied best damper of row m joined by sep ("a,b"); when there is none, none_text, or "all equal"
   for a smallest-|value| row whose dampers all tie (text only: all_equal_text NULL in CSV). */
/* Room for every damper's name joined by one separator each (the tied best of a row). */
#define DS_COMPARE_NAMES_TEXT (DS_COMPARE_MAX_DAMPERS * DS_COMPARE_NAME_MAX + 16)

static void best_names(const ds_compare_result *r, size_t m, const char *sep, const char *none_text,
                       const char *all_equal_text, char *buf, size_t len)
{
    size_t used = 0;
    int all_finite = 1;
    buf[0] = '\0';
    for (size_t d = 0; d < r->n_dampers; d++) {
        all_finite = all_finite && isfinite(r->values[m * r->n_dampers + d]);
        if (r->is_best[m * r->n_dampers + d] && used < len) {
            int w = snprintf(buf + used, len - used, "%s%s", used ? sep : "", r->dampers[d].name);
            used += w > 0 ? (size_t)w : 0;
        }
    }
    if (used == 0) {
        /* With a rule and every value defined, no best means every damper ties (ds_compare_result). */
        int all_equal = all_equal_text != NULL && r->metrics[m].best == DS_BEST_LOWER && all_finite;
        snprintf(buf, len, "%s", all_equal ? all_equal_text : none_text);
    }
}

static char *result_csv(const ds_compare_result *r, int grouped)
{
    size_t cap = 4096, len = 0;
    char *s = malloc(cap);
    char cell[256], label[DS_COMPARE_NAME_MAX + DS_METRIC_NAME_MAX];
    if (s) {
        s[0] = '\0';
    }
    append(&s, &len, &cap, "metric,unit");
    for (size_t d = 0; d < r->n_dampers; d++) {
        snprintf(cell, sizeof cell, ",%s", r->dampers[d].name);
        append(&s, &len, &cap, cell);
    }
    for (size_t d = 0; d < r->n_dampers; d++) {
        snprintf(cell, sizeof cell, ",%s_relative_pct", r->dampers[d].name);
        append(&s, &len, &cap, cell);
    }
    append(&s, &len, &cap, ",best\n");
    for (size_t m = 0; m < r->n_metrics; m++) {
        row_label(r, m, grouped, label, sizeof label);
        snprintf(cell, sizeof cell, "%s,%s", label, r->metrics[m].unit);
        append(&s, &len, &cap, cell);
        for (size_t k = 0; k < 2 * r->n_dampers; k++) {
            const double x = k < r->n_dampers ? r->values[m * r->n_dampers + k]
                                              : r->relative_pct[m * r->n_dampers + k - r->n_dampers];
            char n[40];
            cli_format_number(n, sizeof n, x, "nan");
            snprintf(cell, sizeof cell, ",%s", n);
            append(&s, &len, &cap, cell);
        }
        char names[DS_COMPARE_NAMES_TEXT];
        best_names(r, m, ";", "", NULL, names, sizeof names);
        append(&s, &len, &cap, ",");
        append(&s, &len, &cap, names);
        append(&s, &len, &cap, "\n");
    }
    return s;
}

/* One line for a load case: "step 0.05 m; 3 s at 100000 Hz". */
static void print_case(const ds_compare_case *lc)
{
    cli_print_input(&lc->road);
    if (lc->road.anti_phase) {
        printf(", wheels in anti-phase");
    }
    printf("; %.6g s at %.6g Hz\n", lc->sim.duration, lc->sim.rate);
}

static void print_text(const cli_common *c, const ds_compare_result *r, char specs[][256], int grouped)
{
    printf("compare: %s, %zu dampers, baseline %s", ds_model_kind_name(c->model.kind), r->n_dampers,
           r->dampers[0].name);
    if (grouped) {
        printf(", %zu load case%s", r->n_cases, r->n_cases == 1 ? "" : "s");
    }
    printf("\n");
    for (size_t d = 0; d < r->n_dampers; d++) {
        printf("  %-16s %s\n", r->dampers[d].name, specs[d]);
    }
    int width = 36; /* the metric column; wider for long "case.metric" labels */
    char label[DS_COMPARE_NAME_MAX + DS_METRIC_NAME_MAX];
    if (grouped) {
        printf("load cases:\n");
        for (size_t k = 0; k < r->n_cases; k++) {
            printf("  %-16s ", r->cases[k].name);
            print_case(&r->cases[k]);
        }
        for (size_t m = 0; m < r->n_metrics; m++) {
            row_label(r, m, grouped, label, sizeof label);
            width = (int)strlen(label) > width ? (int)strlen(label) : width;
        }
    }
    printf("\n%-*s %-8s", width, "metric", "unit");
    for (size_t d = 0; d < r->n_dampers; d++) {
        printf(" %22.22s", r->dampers[d].name);
    }
    printf("  best\n");
    for (size_t m = 0; m < r->n_metrics; m++) {
        row_label(r, m, grouped, label, sizeof label);
        printf("%-*s %-8s", width, label, r->metrics[m].unit);
        for (size_t d = 0; d < r->n_dampers; d++) {
            const double v = r->values[m * r->n_dampers + d];
            const double rel = r->relative_pct[m * r->n_dampers + d];
            char cell[64];
            if (!isfinite(v)) {
                snprintf(cell, sizeof cell, "-");
            } else if (d == 0 || !isfinite(rel)) {
                snprintf(cell, sizeof cell, "%.6g", v);
            } else {
                snprintf(cell, sizeof cell, "%.6g (%+.1f%%)", v, rel);
            }
            printf(" %21s%c", cell, r->is_best[m * r->n_dampers + d] ? '*' : ' ');
        }
        char names[DS_COMPARE_NAMES_TEXT];
        best_names(r, m, ",", "-", "all equal", names, sizeof names);
        printf("  %s\n", names);
    }
}

/* The rows of load case lc: every metric of the catalogue, or each --response that fits its road.
   With one case (old form) a response that does not fit is an error; with several, one that fits no
   case is (checked by the caller through *fits). */
static int case_metrics(const cli_common *c, ds_compare_case *lc, ds_metric *out, const char **response_text,
                        size_t n_resp, int strict, unsigned char *fits, ds_error *first_err)
{
    const size_t cap = n_resp ? n_resp : DS_METRICS_MAX;
    size_t n = 0;
    if (n_resp == 0) {
        n = ds_metrics_all(&c->model, &lc->road, out, cap);
        n = n > cap ? cap : n;
    }
    for (size_t i = 0; i < n_resp; i++) {
        ds_error err;
        ds_error_clear(&err);
        if (ds_metric_grammar_parse_run(response_text[i], &c->model, &lc->road, &out[n], &err) != DS_OK) {
            if (strict) {
                return cli_error(&err, 2);
            }
            if (!fits[i] && first_err->msg[0] == '\0') {
                *first_err = err;
            }
            continue;
        }
        fits[i] = 1;
        n++;
    }
    if (cli_check_nyquist(out, n, lc->sim.rate) != 0) {
        return 2;
    }
    if (strict && (n == 0 || n > DS_METRICS_MAX)) {
        fprintf(stderr, "dampspec: error: %zu metrics: accepted 1 to %d\n", n, DS_METRICS_MAX);
        return 2;
    }
    lc->metrics = out;
    lc->n_metrics = n;
    return 0;
}

/* Record length of a sweep case given without a duration: the library's ring-out rule
 * (ds_metrics_sweep_duration: T + 30 time constants of the slowest mode), the longest over the dampers, so
 * every damper is judged on the same record. */
static int sweep_case_duration(const ds_model *model, const ds_compare_entry entries[], size_t n_dampers,
                               const ds_road *road, double *out)
{
    double longest = 0.0;
    for (size_t d = 0; d < n_dampers; d++) {
        ds_damper at_mounts[DS_MAX_MOUNTS];
        for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
            at_mounts[j] = entries[d].damper;
        }
        double t = 0.0;
        ds_error err;
        ds_error_clear(&err);
        if (ds_metrics_sweep_record(model, at_mounts, model->n_mounts, road, &t, &err) != DS_OK) {
            return cli_error(&err, err.code == DS_EINVAL ? 2 : 1); /* no default length hides a failure */
        }
        longest = t > longest ? t : longest;
    }
    *out = longest;
    return 0;
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "load", .value = "NAME=SPEC", .kind = CLI_TEXT},
    {.name = "damper", .value = "NAME=SPEC", .kind = CLI_TEXT},
    {.name = "response", .value = "CHANNEL.KEY[,...]", .kind = CLI_TEXT},
    {.name = "threads", .value = "N", .kind = CLI_TEXT},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {
    "cs", "rebound", "compression", "damper-table",
    "mount-damper: each candidate (--damper NAME=SPEC) goes on every mount", NULL};

int cmd_compare(int argc, char **argv)
{
    cli_command_begin("compare", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    cli_common c;
    cli_common_init(&c);
    const char *damper_text[DS_COMPARE_MAX_DAMPERS + 1];
    const char *load_text[DS_COMPARE_MAX_CASES + 1];
    size_t n_dampers = 0, n_loads = 0;
    const char **response_text = calloc((size_t)argc + 1, sizeof *response_text);
    size_t n_resp_text = 0, threads = 0;
    int duration_given = 0;
    int rc = response_text ? 0 : 1;
    if (rc != 0) {
        fprintf(stderr, "dampspec: error: out of memory for the command line\n");
    }
    /* Each of these once: a second value would otherwise silently replace the first. */
    static const char *const once[] = {"--threads", NULL};
    if (rc == 0) {
        rc = cli_refuse_repeats(argc, argv, once);
    }
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            free(response_text);
            return 0;
        }
        if (strcmp(arg, "--damper") == 0 || strcmp(arg, "--response") == 0 || strcmp(arg, "--threads") == 0 ||
            strcmp(arg, "--load") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "dampspec: error: %s needs a value (see dampspec compare --help)\n", arg);
                rc = 2;
                break;
            }
            const char *value = argv[i + 1];
            if (strcmp(arg, "--damper") == 0) {
                if (n_dampers == DS_COMPARE_MAX_DAMPERS) {
                    fprintf(stderr, "dampspec: error: --damper %s: more than %d dampers\n", value,
                            DS_COMPARE_MAX_DAMPERS);
                    rc = 2;
                    break;
                }
                damper_text[n_dampers++] = value;
            } else if (strcmp(arg, "--load") == 0) {
                if (n_loads == DS_COMPARE_MAX_CASES) {
                    fprintf(stderr, "dampspec: error: --load %s: more than %d load cases\n", value,
                            DS_COMPARE_MAX_CASES);
                    rc = 2;
                    break;
                }
                load_text[n_loads++] = value;
            } else if (strcmp(arg, "--response") == 0) {
                response_text[n_resp_text++] = value;
            } else {
                rc = cli_parse_threads(value, &threads);
            }
            i += 2;
            continue;
        }
        static const char *const damper_flags[] = {"cs", "rebound", "compression", "damper-table", NULL};
        if (cli_flag_in(arg, damper_flags)) {
            size_t n = strcspn(arg, "=");
            fprintf(stderr,
                    "dampspec: error: %.*s does not apply to 'dampspec compare': give each candidate as "
                    "--damper NAME=SPEC\n",
                    (int)n, arg);
            rc = 2;
            break;
        }
        static const char *const duration_flag[] = {"duration", NULL};
        duration_given |= cli_flag_in(arg, duration_flag);
        rc = cli_take_common_or_fail(&c, "compare", argc, argv, &i);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
        if (rc == 0) {
            rc = cli_refuse_mount_dampers(&c, "compare", "each candidate (--damper NAME=SPEC) goes on every mount");
        }
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0 && n_loads > 0 && c.road_given) {
        fprintf(stderr, "dampspec: error: --load and --step/--sweep/--profile are alternatives: give every load case "
                        "as --load NAME=SPEC, or one INPUT\n");
        rc = 2;
    }
    if (rc == 0 && !c.road_given && n_loads == 0) {
        fprintf(stderr, "dampspec: error: compare needs a load case: --step A (m) | --sweep F0:F1:T (Hz, Hz, s) "
                        "with --amplitude A or --velocity V | --profile FILE | --load NAME=SPEC ...\n");
        rc = 2;
    }
    if (rc == 0 && n_dampers < 2) {
        fprintf(stderr,
                "dampspec: error: compare needs at least 2 dampers, got %zu: --damper NAME=SPEC "
                "--damper NAME=SPEC ...\n",
                n_dampers);
        rc = 2;
    }
    ds_error err;
    ds_error_clear(&err);
    ds_compare_entry entries[DS_COMPARE_MAX_DAMPERS];
    static char specs[DS_COMPARE_MAX_DAMPERS][256];
    for (size_t d = 0; rc == 0 && d < n_dampers; d++) {
        const char *spec = NULL;
        if (ds_compare_split(damper_text[d], &entries[d], &spec, &err) != DS_OK ||
            ds_damper_spec_parse(spec, &entries[d].damper, &err) != DS_OK) {
            char prefix[300];
            snprintf(prefix, sizeof prefix, "--damper %s", damper_text[d]);
            ds_error_prefix(&err, prefix);
            rc = cli_error(&err, 2);
            break;
        }
        ds_damper_spec_format(&entries[d].damper, specs[d], sizeof specs[d]);
        for (size_t e = 0; e < d; e++) {
            if (strcmp(entries[e].name, entries[d].name) == 0) {
                fprintf(stderr, "dampspec: error: --damper %s: the name '%s' is given twice\n", damper_text[d],
                        entries[d].name);
                rc = 2;
            }
        }
    }
    /* The load cases: the one INPUT (named after its kind, printed as before), or each --load. */
    const int grouped = n_loads > 0;
    const size_t n_cases = grouped ? n_loads : 1;
    static cli_load loads[DS_COMPARE_MAX_CASES];
    ds_compare_case cases[DS_COMPARE_MAX_CASES];
    memset(cases, 0, sizeof cases);
    size_t n_parsed = 0;
    if (rc == 0 && !grouped) {
        if (c.road.kind == DS_ROAD_SWEEP && !duration_given) {
            rc = sweep_case_duration(&c.model, entries, n_dampers, &c.road, &c.sim.duration);
        }
        snprintf(cases[0].name, sizeof cases[0].name, "%s",
                 c.road.kind == DS_ROAD_STEP    ? "step"
                 : c.road.kind == DS_ROAD_SWEEP ? "sweep"
                                                : "profile");
        cases[0].road = c.road;
        cases[0].sim = c.sim;
    }
    for (size_t k = 0; rc == 0 && grouped && k < n_loads; k++) {
        rc = cli_parse_load(&c, load_text[k], &loads[k]);
        if (rc != 0) {
            break;
        }
        n_parsed++;
        for (size_t e = 0; e < k; e++) {
            if (strcmp(loads[e].name, loads[k].name) == 0) {
                fprintf(stderr, "dampspec: error: --load %s: the name '%s' is given twice\n", load_text[k],
                        loads[k].name);
                rc = 2;
            }
        }
        _Static_assert(sizeof cases[k].name == sizeof loads[k].name, "load-case names of one size");
        memcpy(cases[k].name, loads[k].name, sizeof cases[k].name);
        cases[k].road = loads[k].road;
        cases[k].sim = loads[k].sim;
        if (loads[k].road.kind == DS_ROAD_SWEEP && !loads[k].duration_given && !duration_given) {
            rc = sweep_case_duration(&c.model, entries, n_dampers, &loads[k].road, &cases[k].sim.duration);
        }
    }
    const size_t cap = n_resp_text ? n_resp_text : DS_METRICS_MAX;
    ds_metric *metrics = NULL;
    unsigned char *fits = NULL;
    if (rc == 0) {
        metrics = malloc(n_cases * cap * sizeof *metrics);
        fits = calloc(n_resp_text + 1, 1);
        if (metrics == NULL || fits == NULL) {
            fprintf(stderr, "dampspec: error: out of memory\n");
            rc = 1;
        }
    }
    ds_error first_err;
    ds_error_clear(&first_err);
    for (size_t k = 0; rc == 0 && k < n_cases; k++) {
        rc = case_metrics(&c, &cases[k], metrics + k * cap, response_text, n_resp_text, !grouped, fits, &first_err);
    }
    for (size_t i = 0; rc == 0 && i < n_resp_text; i++) {
        if (!fits[i]) {
            char pre[400];
            snprintf(pre, sizeof pre, "--response %s fits none of the load cases; load case %s", response_text[i],
                     cases[0].name);
            ds_error_prefix(&first_err, pre);
            rc = cli_error(&first_err, 2);
        }
    }
    for (size_t k = 0; rc == 0 && k < n_cases; k++) {
        if (cases[k].n_metrics == 0) {
            fprintf(stderr, "dampspec: error: --load %s: none of the --response metrics fits this load case\n",
                    load_text[k]);
            rc = 2;
        }
    }
    ds_compare_result *r = NULL;
    if (rc == 0) {
        ds_status st =
            ds_compare_run_cases(&c.vehicle, entries, n_dampers, cases, n_cases, (unsigned)threads, &r, &err);
        if (st != DS_OK) {
            rc = cli_error(&err, (st == DS_EINVAL || st == DS_ETOOBIG) ? 2 : 1);
        }
    }
    if (rc == 0 && c.csv_path != NULL) {
        rc = cli_write_text(c.csv_path, result_csv(r, grouped));
    }
    if (rc == 0 && c.json) {
        const char *spec_ptr[DS_COMPARE_MAX_DAMPERS];
        for (size_t d = 0; d < r->n_dampers && d < DS_COMPARE_MAX_DAMPERS; d++) {
            spec_ptr[d] = specs[d];
        }
        json_t *root = ds_json_compare(&c.model, r, spec_ptr, grouped);
        rc = cli_print_json(root);
        json_decref(root);
    } else if (rc == 0) {
        print_text(&c, r, specs, grouped);
        if (c.csv_path != NULL) {
            printf("\nwrote %zu metrics x %zu dampers to %s\n", r->n_metrics, r->n_dampers, c.csv_path);
        }
    }
    ds_compare_result_free(r);
    for (size_t k = 0; k < n_parsed; k++) {
        cli_load_free(&loads[k]);
    }
    free(fits);
    free(metrics);
    free(response_text);
    cli_common_free(&c);
    return rc;
}
