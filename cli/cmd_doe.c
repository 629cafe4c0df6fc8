/* cmd_doe.c: `dampspec doe`: two-level full-factorial Design of Experiments over damper and vehicle
 * parameters on one load case (issue 4; thesis 3.3.5, 4.3.2): the design with every interaction column
 * in Yates order, the run table, effects mean(+1) - mean(-1) per column, Pareto ranks and their signs
 * in words, an optional centre point for curvature. Runs execute on threads; output is thread-independent.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <dampspec/damper_spec.h>
#include <dampspec/doe.h>
#include <dampspec/json.h>
#include <dampspec/metric.h>

#include "args.h"
#include "commands.h"
#include "options.h"

static void usage(FILE *out)
{
    fprintf(
        out,
        "usage: dampspec doe [MODEL] [BASE DAMPER] (--step A | --sweep F0:F1:T ...) --factor NAME=LOW:HIGH ...\n"
        "                    [--center] [--response CHANNEL.KEY[@LO:HI]] ... [--threads N] [--json | --csv FILE]\n\n"
        "Two-level full factorial (2^k runs, 1 <= k <= 10). Runs are in standard (Yates) order: the first\n"
        "factor alternates fastest; columns are every product of factors in the order of the thesis's\n"
        "Fig. 3.10 (HS, LS, HS*LS, KP, HS*KP, LS*KP, HS*LS*KP). Effect of a column = mean(response | +1)\n"
        "- mean(response | -1); Pareto rank by |effect|, normalised by the largest (= 1).\n\n"
        "factors (levels in physical units):\n"
        "  ls hs knee             low-speed slope, high-speed slope [N s/m], knee velocity [m/s], both\n"
        "                         directions; compression = rebound x the base damper's ratio\n"
        "  ls_rebound ls_compression hs_rebound hs_compression knee_rebound knee_compression\n"
        "  ratio                  compression / rebound slopes (LS and HS) [-]\n"
        "  ms mu ks kt ct | m ix m1 m2 k kt ct b1 b2 kr | m iy m1 m2 k1 k2 kt ct a1 a2 speed\n"
        "                         every parameter of the chosen MODEL (flags of the same name)\n"
        "  hs or knee need a base damper with a knee (--rebound LS,HS,KNEE) or a knee factor.\n"
        "  --center               add a centre run (every factor at mid level): curvature = centre\n"
        "                         response - mean of the factorial runs (0 for a response linear in the\n"
        "                         factors and their products)\n\n"
        "responses (default: displacement and acceleration of every coordinate, time_rms in each of the\n"
        "bands 0:1 1:3 3:8 8:15 Hz the sweep reaches; step: peak, overshoot_pct, settling_time,\n"
        "peak_acceleration of every coordinate):\n"
        "  step:  body.KEY wheel.KEY (half cars: bounce roll|pitch left_wheel ...), KEY one of final peak\n"
        "         peak_time overshoot_pct undershoot_pct rise_time settling_time peak_acceleration\n"
        "         peak_acceleration_time peak_jerk rms_acceleration; damper.travel_min|travel_max|\n"
        "         velocity_min|velocity_max|force_min|force_max (half cars: left_damper, ...)\n"
        "  sweep: CHANNEL.time_rms@LO:HI  RMS of the channel over the samples whose sweep frequency is in\n"
        "         [LO, HI) Hz;  CHANNEL.spectral_rms@LO:HI  RMS of the swept-sine estimate |H| (whole-record\n"
        "         spectra, per m of road) over its bins in the band;  CHANNEL.peak@LO:HI, peak_hz@LO:HI\n"
        "  any:   CHANNEL.rms, CHANNEL.max_abs over the whole record\n"
        "  CHANNEL: body_displacement body_acceleration wheel_displacement wheel_acceleration travel\n"
        "  tyre_force damper_force ... (every channel of `dampspec simulate --csv`)\n\n"
        "  --threads N            worker threads (default 0 = every core); results do not depend on it\n"
        "  A sweep without --duration records, in each run, T + 30 time constants of that run's slowest mode\n"
        "  so the response rings out.\n"
        "  --csv FILE             two files: FILE, the run table (run, the sign of every column, factor\n"
        "                         settings, responses; a centre run last), and FILE_effects.csv (FILE's\n"
        "                         .csv ending replaced): response, unit, rank, column, effect, magnitude,\n"
        "                         normalised, reading, one row per response and column in Pareto order\n"
        "  --json                 {\"factors\", \"columns\", \"runs\": [{\"coded\" (one sign per column),\n"
        "                         \"values\" (settings), \"responses\"}], \"center\", \"effects\": {\"<response>\":\n"
        "                         [{\"column\", \"effect\", \"magnitude\", \"normalised\", \"rank\", \"state\":\n"
        "                         \"significant\"|\"below_rounding\"|\"undefined\", \"reading\"}] in Pareto order},\n"
        "                         \"undefined\": {\"<response>\": {\"run\", \"reason\"}}}\n"
        "  A response undefined in some run (e.g. a settling time that never comes) has undefined effects:\n"
        "  '-' in the text, empty CSV cells, null in JSON; the reading names the run and the reason.\n\n");
    cli_help_common(out, 1);
}

static void progress_line(void *user, size_t done, size_t total)
{
    (void)user;
    fprintf(stderr, "\rdoe: %zu/%zu runs done", done, total);
    if (done == total) {
        fprintf(stderr, "\r%40s\r", "");
    }
    fflush(stderr);
}

/* The run table as CSV text (malloc'd). */
static char *result_csv(const ds_doe_result *r)
{
    size_t cap = 4096, len = 0;
    char *s = malloc(cap);
    char col[DS_DOE_MAX_FACTORS * 34], n[40];
#define PUT(...)                                                                                                       \
    do {                                                                                                               \
        int w_ = snprintf(NULL, 0, __VA_ARGS__);                                                                       \
        if (s && len + (size_t)w_ + 1 > cap) {                                                                         \
            while (len + (size_t)w_ + 1 > cap) {                                                                       \
                cap *= 2;                                                                                              \
            }                                                                                                          \
            char *t_ = realloc(s, cap);                                                                                \
            if (t_ == NULL) {                                                                                          \
                free(s);                                                                                               \
            }                                                                                                          \
            s = t_;                                                                                                    \
        }                                                                                                              \
        if (s) {                                                                                                       \
            snprintf(s + len, cap - len, __VA_ARGS__);                                                                 \
            len += (size_t)w_;                                                                                         \
        }                                                                                                              \
    } while (0)
    PUT("run");
    for (size_t c = 0; c < r->n_columns; c++) {
        ds_doe_column_name(r->factors, r->k, c, col, sizeof col);
        PUT(",%s", col);
    }
    for (size_t i = 0; i < r->k; i++) {
        PUT(",%s [%s]", r->factors[i].name, r->factors[i].unit);
    }
    for (size_t j = 0; j < r->n_responses; j++) {
        PUT(",%s [%s]", r->responses[j].name, r->responses[j].unit);
    }
    PUT("\n");
    for (size_t run = 0; run <= r->n_runs; run++) {
        if (run == r->n_runs && !r->has_center) {
            break;
        }
        const int centre = run == r->n_runs;
        if (centre) {
            PUT("centre");
        } else {
            PUT("%zu", run + 1);
        }
        for (size_t c = 0; c < r->n_columns; c++) {
            PUT(",%d", centre ? 0 : ds_doe_sign(run, c));
        }
        for (size_t i = 0; i < r->k; i++) {
            cli_format_number(n, sizeof n, centre ? r->center_settings[i] : r->settings[run * r->k + i], "");
            PUT(",%s", n);
        }
        for (size_t j = 0; j < r->n_responses; j++) {
            cli_format_number(n, sizeof n, centre ? r->center_values[j] : r->values[run * r->n_responses + j], "");
            PUT(",%s", n);
        }
        PUT("\n");
    }
#undef PUT
    return s;
}

/* A CSV field: quoted (with "" for ") when it holds a comma, a quote or a line break. */
static void csv_field(char *buf, size_t len, const char *text)
{
    if (strpbrk(text, ",\"\n\r") == NULL) {
        snprintf(buf, len, "%s", text);
        return;
    }
    size_t k = 0;
    if (k + 1 < len) {
        buf[k++] = '"';
    }
    for (const char *p = text; *p && k + 3 < len; p++) {
        if (*p == '"') {
            buf[k++] = '"';
        }
        buf[k++] = *p;
    }
    if (k + 1 < len) {
        buf[k++] = '"';
    }
    buf[k < len ? k : len - 1] = '\0';
}

/* The effects table as CSV text (malloc'd): every response's columns in Pareto order, the same numbers
   as the JSON "effects" and the text table. */
static char *effects_csv(const ds_doe_result *r)
{
    size_t cap = 4096, len = 0;
    char *s = malloc(cap);
    if (s) {
        s[0] = '\0';
    }
    size_t *order = malloc(r->n_columns * sizeof *order);
    if (order == NULL) {
        free(s);
        return NULL;
    }
    /* line: a response name and unit, the column, three numbers and the quoted reading, with room */
    char col[DS_DOE_MAX_FACTORS * 34], reading[320], field[700], e1[40], e2[40], e3[40], line[2048];
    static const char *const header = "response,unit,rank,column,effect,magnitude,normalised,reading\n";
    size_t need = strlen(header);
    for (size_t j = 0; s != NULL && j <= r->n_responses; j++) {
        if (j > 0) {
            ds_doe_pareto_order(r, j - 1, order, r->n_columns, NULL);
        }
        for (size_t p = 0; s != NULL && p < (j == 0 ? 1 : r->n_columns); p++) {
            if (j == 0) {
                snprintf(line, sizeof line, "%s", header);
            } else {
                const size_t c2 = order[p];
                const ds_doe_effect *e = &r->effects[(j - 1) * r->n_columns + c2];
                ds_doe_column_name(r->factors, r->k, c2, col, sizeof col);
                ds_doe_sign_text(r, j - 1, c2, reading, sizeof reading);
                csv_field(field, sizeof field, reading);
                /* An undefined response (NaN in a run) leaves its effects' cells empty. */
                cli_format_number(e1, sizeof e1, e->effect, "");
                cli_format_number(e2, sizeof e2, e->magnitude, "");
                cli_format_number(e3, sizeof e3, e->normalised, "");
                snprintf(line, sizeof line, "%s,%s,%zu,%s,%s,%s,%s,%s\n", r->responses[j - 1].name,
                         r->responses[j - 1].unit, e->rank, col, e1, e2, e3, field);
            }
            need = strlen(line);
            if (len + need + 1 > cap) {
                while (len + need + 1 > cap) {
                    cap *= 2;
                }
                char *t = realloc(s, cap);
                if (t == NULL) {
                    free(s);
                }
                s = t;
            }
            if (s != NULL) {
                memcpy(s + len, line, need + 1);
                len += need;
            }
        }
    }
    free(order);
    return s;
}

/* FILE with its ".csv" ending (if any) replaced by "_effects.csv": runs.csv -> runs_effects.csv. */
static char *effects_path(const char *csv_path)
{
    size_t n = strlen(csv_path);
    const size_t ext = n >= 4 && strcmp(csv_path + n - 4, ".csv") == 0 ? 4 : 0;
    char *p = malloc(n - ext + sizeof "_effects.csv");
    if (p != NULL) {
        memcpy(p, csv_path, n - ext);
        strcpy(p + n - ext, "_effects.csv");
    }
    return p;
}

/* x with printf's %*.*g or %*.*f (conv 'g' or 'f') right-aligned in width, or "-" where it is undefined
   (NaN: e.g. a settling time in a run that never settles, and every effect computed from it). */
static void text_number(double x, int width, int precision, char conv)
{
    if (!isfinite(x)) {
        printf(" %*s", width, "-");
    } else if (conv == 'f') {
        printf(" %*.*f", width, precision, x);
    } else {
        printf(" %*.*g", width, precision, x);
    }
}

static void print_text(const cli_common *c, const ds_doe_result *r, const char *spec)
{
    char col[DS_DOE_MAX_FACTORS * 34], reading[320];
    printf("doe: %s, base damper %s, %zu factors, %zu runs%s\n", ds_model_kind_name(c->model.kind), spec, r->k,
           r->n_runs, r->has_center ? " + centre" : "");
    printf("\nfactors:\n");
    for (size_t i = 0; i < r->k; i++) {
        printf("  %-12s %-18s low %-10.6g high %-10.6g %s\n", r->factors[i].label, r->factors[i].name,
               r->factors[i].low, r->factors[i].high, r->factors[i].unit);
    }
    printf("\nruns (coded levels, then settings):\n  run");
    /* coded columns as wide as the longest label (mount-qualified ones: "FRONT.LS"), at least 5 */
    int cw = 5;
    for (size_t i = 0; i < r->k; i++) {
        cw = (int)strlen(r->factors[i].label) > cw ? (int)strlen(r->factors[i].label) : cw;
    }
    for (size_t i = 0; i < r->k; i++) {
        printf(" %*.*s", cw, cw, r->factors[i].label);
    }
    for (size_t i = 0; i < r->k; i++) {
        printf(" %12.12s", r->factors[i].name);
    }
    printf("\n");
    for (size_t run = 0; run < r->n_runs; run++) {
        printf("  %3zu", run + 1);
        for (size_t i = 0; i < r->k; i++) {
            printf(" %*d", cw, ds_doe_coded(run, i));
        }
        for (size_t i = 0; i < r->k; i++) {
            printf(" %12.6g", r->settings[run * r->k + i]);
        }
        printf("\n");
    }
    if (r->has_center) {
        printf("  ctr");
        for (size_t i = 0; i < r->k; i++) {
            printf(" %*d", cw, 0);
        }
        for (size_t i = 0; i < r->k; i++) {
            printf(" %12.6g", r->center_settings[i]);
        }
        printf("\n");
    }
    size_t *order = malloc(r->n_columns * sizeof *order);
    for (size_t j = 0; order && j < r->n_responses; j++) {
        const ds_metric *m = &r->responses[j];
        printf("\n%s [%s]\n  runs:", m->name, m->unit);
        for (size_t run = 0; run < r->n_runs; run++) {
            text_number(r->values[run * r->n_responses + j], 0, 6, 'g');
        }
        printf("\n");
        if (r->has_center) {
            printf("  centre:");
            text_number(r->center_values[j], 0, 6, 'g');
            printf(", curvature (centre - factorial mean):");
            text_number(r->curvature[j], 0, 6, 'g');
            printf("\n");
        }
        printf("  rank %-16s %13s %10s\n", "column", "effect", "normalised");
        ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
        for (size_t p = 0; p < r->n_columns; p++) {
            const size_t cc = order[p];
            const ds_doe_effect *e = &r->effects[j * r->n_columns + cc];
            ds_doe_column_name(r->factors, r->k, cc, col, sizeof col);
            ds_doe_sign_text(r, j, cc, reading, sizeof reading);
            printf("  %4zu %-16s", e->rank, col);
            text_number(e->effect, 13, 6, 'g');
            text_number(e->normalised, 10, 4, 'f');
            printf("  %s\n", reading);
        }
    }
    free(order);
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "factor", .value = "NAME=LOW:HIGH", .kind = CLI_TEXT},
    {.name = "center", .value = NULL, .kind = CLI_SWITCH},
    {.name = "response", .value = "CHANNEL.KEY[,...]", .kind = CLI_TEXT},
    {.name = "threads", .value = "N", .kind = CLI_TEXT},
};

int cmd_doe(int argc, char **argv)
{
    cli_command_begin("doe", own_options, sizeof own_options / sizeof own_options[0], NULL);
    cli_common c;
    cli_common_init(&c);
    const char *factor_text[DS_DOE_MAX_FACTORS + 1];
    size_t n_factors = 0;
    const char **response_text = calloc((size_t)argc + 1, sizeof *response_text);
    size_t n_resp_text = 0;
    int center = 0, duration_given = 0;
    size_t threads = 0;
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
        if (strcmp(arg, "--center") == 0 || strcmp(arg, "--centre") == 0) {
            center = 1;
            i++;
            continue;
        }
        if (strcmp(arg, "--factor") == 0 || strcmp(arg, "--response") == 0 || strcmp(arg, "--threads") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "dampspec: error: %s needs a value (see dampspec doe --help)\n", arg);
                rc = 2;
                break;
            }
            const char *value = argv[i + 1];
            if (strcmp(arg, "--factor") == 0) {
                if (n_factors == DS_DOE_MAX_FACTORS) {
                    fprintf(stderr,
                            "dampspec: error: --factor %s: more than %d factors (2^%d runs); accepted 1 to %d\n", value,
                            DS_DOE_MAX_FACTORS, DS_DOE_MAX_FACTORS + 1, DS_DOE_MAX_FACTORS);
                    rc = 2;
                    break;
                }
                factor_text[n_factors++] = value;
            } else if (strcmp(arg, "--response") == 0) {
                response_text[n_resp_text++] = value;
            } else {
                rc = cli_parse_threads(value, &threads);
            }
            i += 2;
            continue;
        }
        static const char *const duration_flag[] = {"duration", NULL};
        duration_given |= cli_flag_in(arg, duration_flag);
        rc = cli_take_common_or_fail(&c, "doe", argc, argv, &i);
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc == 0 && !c.road_given) {
        fprintf(stderr, "dampspec: error: doe needs a load case: --step A (m) | --sweep F0:F1:T (Hz, Hz, s) with "
                        "--amplitude A or --velocity V | --profile FILE\n");
        rc = 2;
    }
    if (rc == 0 && n_factors == 0) {
        fprintf(stderr, "dampspec: error: doe needs at least one --factor NAME=LOW:HIGH (e.g. --factor hs=500:2000)\n");
        rc = 2;
    }
    ds_error err;
    ds_error_clear(&err);
    ds_doe_factor factors[DS_DOE_MAX_FACTORS];
    for (size_t i = 0; rc == 0 && i < n_factors; i++) {
        if (ds_doe_factor_parse(factor_text[i], c.vehicle.kind, &factors[i], &err) != DS_OK) {
            char prefix[160];
            snprintf(prefix, sizeof prefix, "--factor %s", factor_text[i]);
            ds_error_prefix(&err, prefix);
            rc = cli_error(&err, 2);
        }
    }
    if (rc == 0 && ds_doe_factors_check(factors, n_factors, &err) != DS_OK) {
        ds_error_prefix(&err, "--factor");
        rc = cli_error(&err, 2);
    }
    if (rc == 0 && c.road.kind == DS_ROAD_SWEEP && !duration_given) {
        c.sim.duration = DS_METRICS_DURATION_AUTO; /* each run: T + 30 time constants of its slowest mode */
    }
    ds_metric *responses = NULL;
    size_t n_responses = 0;
    if (rc == 0) {
        size_t cap = n_resp_text ? n_resp_text : DS_METRICS_MAX;
        responses = malloc(cap * sizeof *responses);
        if (responses == NULL) {
            fprintf(stderr, "dampspec: error: out of memory\n");
            rc = 1;
        } else if (n_resp_text == 0) {
            n_responses = ds_metrics_default(&c.model, &c.road, responses, cap);
            n_responses = n_responses > cap ? cap : n_responses;
        } else {
            for (size_t i = 0; rc == 0 && i < n_resp_text; i++) {
                if (ds_metric_grammar_parse_run(response_text[i], &c.model, &c.road, &responses[i], &err) != DS_OK) {
                    rc = cli_error(&err, 2);
                    break;
                }
                for (size_t j = 0; j < i; j++) {
                    if (strcmp(responses[j].name, responses[i].name) == 0) {
                        fprintf(stderr, "dampspec: error: --response %s is given twice\n", response_text[i]);
                        rc = 2;
                    }
                }
                n_responses++;
            }
            if (rc == 0 && n_responses > DS_METRICS_MAX) {
                fprintf(stderr, "dampspec: error: %zu responses: accepted at most %d\n", n_responses, DS_METRICS_MAX);
                rc = 2;
            }
        }
    }
    if (rc == 0) {
        rc = cli_check_nyquist(responses, n_responses, c.sim.rate);
    }
    if (rc == 0 && n_responses == 0) {
        fprintf(stderr, "dampspec: error: no default response fits this load case; give --response CHANNEL.KEY\n");
        rc = 2;
    }
    ds_doe_result *r = NULL;
    if (rc == 0) {
        ds_doe_options opt;
        ds_doe_options_default(&opt);
        opt.center = center;
        opt.threads = (unsigned)threads;
        opt.memory_budget = c.max_memory; /* --max-memory: the budget every command shares */
        if (isatty(2)) {
            opt.progress = progress_line;
        }
        ds_status st = ds_doe_simulate_mounts(factors, n_factors, &c.vehicle, c.dampers, c.model.n_mounts, &c.road,
                                              &c.sim, responses, n_responses, &opt, &r, &err);
        if (st != DS_OK) {
            if (err.param[0] != '\0' && strcmp(err.param, "response") != 0 && strcmp(err.param, "run") != 0 &&
                st == DS_EINVAL) {
                ds_error_prefix(&err, "--factor");
            }
            rc = cli_error(&err, (st == DS_EINVAL || st == DS_ETOOBIG) ? 2 : 1);
        }
    }
    if (rc == 0) {
        char spec[256];
        ds_damper_spec_format(&c.damper, spec, sizeof spec);
        char *effects_file = NULL;
        if (c.csv_path != NULL) {
            /* Both texts first, so that no file is written when either cannot be made. */
            char *text = result_csv(r), *effects = effects_csv(r);
            effects_file = effects_path(c.csv_path);
            if (text == NULL || effects == NULL || effects_file == NULL) {
                free(text);
                free(effects);
                text = effects = NULL;
            }
            rc = cli_write_text(c.csv_path, text);
            if (rc == 0) {
                rc = cli_write_text(effects_file, effects);
            } else {
                free(effects);
            }
        }
        if (rc == 0 && c.json) {
            json_t *root = ds_json_doe(c.model.kind, spec, cli_input_json(NULL, &c.road, &c.sim, 0), r);
            rc = cli_print_json(root);
            json_decref(root);
        } else if (rc == 0) {
            print_text(&c, r, spec);
            if (c.csv_path != NULL) {
                printf("\nwrote the run table (%zu runs x %zu responses) to %s\n", r->n_runs + (size_t)r->has_center,
                       r->n_responses, c.csv_path);
                printf("wrote the effects (%zu responses x %zu columns, Pareto order) to %s\n", r->n_responses,
                       r->n_columns, effects_file);
            }
        }
        free(effects_file);
        for (size_t i = 0; rc == 0 && i < r->k; i++) {
            if (ds_doe_factor_unexercised(r, i)) {
                fprintf(stderr,
                        "dampspec: warning: doe: no run exercised %s (%g / %g %s): the runs that differ only in it "
                        "are identical (a knee reached at neither level leaves it and the slope above it without "
                        "effect), so its effects are zero by construction\n",
                        r->factors[i].name, r->factors[i].low, r->factors[i].high, r->factors[i].unit);
            }
        }
    }
    ds_doe_result_free(r);
    free(responses);
    free(response_text);
    cli_common_free(&c);
    return rc;
}
