/* cmd_sweep.c: `dampspec sweep` (issue 3): a sine-sweep run judged per frequency sector (thesis sections
 * 3.3 and 4.3): transfer-function estimate of every output channel against the road (swept-sine or
 * Welch H1), band RMS in time and over |H|, peaks per band, damper-region occupancy per band and knee
 * crossings (thesis Figs. 4.12-4.13). --json for everything, --csv for the estimate as columns.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/bandrms.h>
#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/metrics.h>
#include <dampspec/spectral.h>
#include <dampspec/sweep.h>

#include "args.h"
#include "commands.h"
#include "options.h"

#define MAX_EST DS_MAX_CHANNELS /* estimated channels at most */
#define MAX_CROSSINGS 100000    /* knee crossings listed per mount (the count is always exact) */

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec sweep [MODEL] [DAMPER] --sweep F0:F1:T [--sweep-law log|linear]\n"
                 "                      (--amplitude A | --velocity V) [--phase in|anti] [--rate 1000]\n"
                 "                      [--duration S] [--estimator sweep|welch] [--nfft 8192] [--overlap 0.5]\n"
                 "                      [--window hann|hamming|rect] [--detrend none|mean|linear]\n"
                 "                      [--bands 0:1,1:3,3:8,8:15] [--json | --csv FILE]\n\n"
                 "Drives the car with a sine sweep from rest and judges the response per frequency sector.\n"
                 "The run continues after the sweep until the response has rung out (default duration: T plus\n"
                 "30 time constants of the slowest linearised mode).\n\n"
                 "ESTIMATE (every displacement, acceleration, travel and tyre force channel against the road\n"
                 "height of the first wheel, on the FFT bins inside F0..F1):\n"
                 "  --estimator sweep   (default) H(f) = Y(f)/U(f), the ratio of the whole records' spectra,\n"
                 "                      with the road's jumps weighted by the trapezoidal rule and the tyre-damping\n"
                 "                      impulse of the sweep's end added; on a linear car within 1e-4 of the\n"
                 "                      analytic response over 0.5-15 Hz. No coherence.\n"
                 "  --estimator welch   MATLAB tfestimate-style H1 = Pxy/Pxx by Welch's method, with coherence:\n"
                 "                      --nfft samples per segment (a power of two <= the record), --overlap\n"
                 "                      fraction in [0, 1), --window (symmetric hann by default), --detrend (none\n"
                 "                      by default, as tfestimate). Short segments smear the body resonance of a\n"
                 "                      log sweep by a few per cent; use it for measured or random data.\n\n"
                 "BANDS (--bands LO:HI,... in Hz, half-open [LO, HI), must not overlap, must meet the sweep and\n"
                 "stay below rate/2). Per band:\n"
                 "  time_rms      RMS of the time signal over the samples whose instantaneous sweep frequency\n"
                 "                lies in the band [channel unit];\n"
                 "  spectral_rms  sqrt(mean |H|^2) over the estimate's frequency bins in the band [channel unit/m];\n"
                 "  peak          the largest |H| on a bin of the band and its frequency;\n"
                 "  damper_regions  share of the band's samples in ls/hs rebound/compression (sums to 1).\n"
                 "Knee crossings: instants (interpolated between samples) where the damper velocity crosses the\n"
                 "rebound or compression knee, with the sweep frequency there, and the first instant the damper\n"
                 "leaves the low-speed region.\n\n"
                 "OUTPUT: text tables (time_rms in the channel's unit, spectral_rms and peak |H| per metre of\n"
                 "road height: unit/m); --json everything; --csv FILE the estimate as columns\n"
                 "\"frequency [Hz]\", \"<channel>_mag [unit/m]\", \"<channel>_phase [deg]\" (and\n"
                 "\"<channel>_coherence [-]\" for welch).\n\n");
    cli_help_common(out, 1);
}

/* Name the CLI option in a library message: "nfft = 1000: ..." becomes "--nfft = 1000: ..."; a message
 * that does not start with the parameter's name gets "--flag: " in front. */
static void name_option(ds_error *err, const char *param, const char *flag)
{
    size_t n = strlen(param);
    if (strncmp(err->msg, param, n) == 0 && (err->msg[n] == ' ' || err->msg[n] == ':')) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s%s", flag, err->msg + n);
        memcpy(err->msg, msg, sizeof msg);
    } else {
        ds_error_prefix(err, flag);
    }
}

typedef struct sweep_args {
    ds_spectral_options spec;
    ds_bands bands;
    int duration_given;
    const char *given[6]; /* the value of each own flag (own_flags order) once given, else NULL */
} sweep_args;

static const char *const own_flags[] = {"--estimator", "--nfft", "--overlap", "--window", "--detrend", "--bands"};

/* "--name V" or "--name=V": 1 and *value set if argv[*i] is that flag (advancing *i past it), -1 if its
 * value is missing, 0 if it is another flag. */
static int take_value(int argc, char **argv, int *i, const char *name, const char **value)
{
    const char *arg = argv[*i];
    size_t n = strlen(name);
    if (strncmp(arg, name, n) != 0) {
        return 0;
    }
    if (arg[n] == '=') {
        *value = arg + n + 1;
        *i += 1;
        return 1;
    }
    if (arg[n] != '\0') {
        return 0;
    }
    if (*i + 1 >= argc) {
        fprintf(stderr, "dampspec: error: %s needs a value; see 'dampspec sweep --help'\n", name);
        return -1;
    }
    *value = argv[*i + 1];
    *i += 2;
    return 1;
}

/* take_value for own flag k, refusing it a second time: 1, 0 or -1 as take_value. */
static int take_once(sweep_args *a, int argc, char **argv, int *i, size_t k, const char **value)
{
    int r = take_value(argc, argv, i, own_flags[k], value);
    if (r == 1) {
        if (a->given[k] != NULL) {
            fprintf(stderr, "dampspec: error: %s given twice (%s, then %s): give each option once\n", own_flags[k],
                    a->given[k], *value);
            return -1;
        }
        a->given[k] = *value;
    }
    return r;
}

/* One of the sweep command's own flags: 1 taken, 0 not one, 2 bad value (message printed). */
static int take_own(sweep_args *a, int argc, char **argv, int *i)
{
    const char *v = NULL;
    int r;
    ds_error err;
    ds_error_clear(&err);
    if ((r = take_once(a, argc, argv, i, 0, &v)) != 0) {
        if (r < 0) {
            return 2;
        }
        if (ds_spectral_method_parse(v, &a->spec.method, &err) != DS_OK) {
            fprintf(stderr, "dampspec: error: --estimator = %s: must be sweep or welch\n", v);
            return 2;
        }
        return 1;
    }
    if ((r = take_once(a, argc, argv, i, 1, &v)) != 0) {
        return r < 0 ? 2 : (cli_parse_size("--nfft", v, &a->spec.nfft) == 0 ? 1 : 2);
    }
    if ((r = take_once(a, argc, argv, i, 2, &v)) != 0) {
        if (r < 0 || cli_parse_double("--overlap", v, &a->spec.overlap) != 0) {
            return 2;
        }
        if (!(a->spec.overlap >= 0.0 && a->spec.overlap < 1.0)) {
            fprintf(stderr, "dampspec: error: --overlap = %s: must lie in [0, 1) (fraction of a segment)\n", v);
            return 2;
        }
        return 1;
    }
    if ((r = take_once(a, argc, argv, i, 3, &v)) != 0) {
        if (r < 0) {
            return 2;
        }
        if (strcmp(v, "hann") == 0) {
            a->spec.window = DS_WINDOW_HANN;
        } else if (strcmp(v, "hamming") == 0) {
            a->spec.window = DS_WINDOW_HAMMING;
        } else if (strcmp(v, "rect") == 0) {
            a->spec.window = DS_WINDOW_RECT;
        } else {
            fprintf(stderr, "dampspec: error: --window = %s: must be hann, hamming or rect\n", v);
            return 2;
        }
        return 1;
    }
    if ((r = take_once(a, argc, argv, i, 4, &v)) != 0) {
        if (r < 0) {
            return 2;
        }
        if (strcmp(v, "none") == 0) {
            a->spec.detrend = DS_DETREND_NONE;
        } else if (strcmp(v, "mean") == 0) {
            a->spec.detrend = DS_DETREND_MEAN;
        } else if (strcmp(v, "linear") == 0) {
            a->spec.detrend = DS_DETREND_LINEAR;
        } else {
            fprintf(stderr, "dampspec: error: --detrend = %s: must be none, mean or linear\n", v);
            return 2;
        }
        return 1;
    }
    if ((r = take_once(a, argc, argv, i, 5, &v)) != 0) {
        if (r < 0) {
            return 2;
        }
        if (ds_bandrms_parse(v, &a->bands, &err) != DS_OK) {
            name_option(&err, "bands", "--bands");
            return cli_error(&err, 2);
        }
        return 1;
    }
    return 0;
}

/* ds_error from the spectral workspace, renamed to the CLI option it came from. */
static int spectral_error(ds_error *err)
{
    static const struct {
        const char *param, *flag;
    } map[] = {{"nfft", "--nfft"},  {"overlap", "--overlap"}, {"fmax_hz", "--rate"},   {"rate", "--rate"},
               {"bins", "--sweep"}, {"window", "--window"},   {"detrend", "--detrend"}};
    for (size_t k = 0; k < sizeof map / sizeof map[0]; k++) {
        if (strcmp(err->param, map[k].param) == 0) {
            name_option(err, map[k].param, map[k].flag);
            break;
        }
    }
    return cli_error(err, err->code == DS_EINVAL || err->code == DS_EBADLEN ? 2 : 1);
}

/* The unit of |H|: the channel's per metre of road height ("m/m", "m/s^2/m", "N/m"). */
static void per_m(const ds_sweep_channel *e, char out[40])
{
    snprintf(out, 40, "%s/m", e->unit);
}

static void cell(double x, int width)
{
    if (isfinite(x)) {
        printf(" %*.6g", width, x);
    } else {
        printf(" %*s", width, "-");
    }
}

static void print_text(const cli_common *c, size_t samples, const ds_sweep_result *r)
{
    const ds_spectral_options *so = &r->spectral;
    const double *f = r->f_hz;
    size_t nb = r->n_bins;
    char band[64], unit_m[40];
    cli_print_run_header(c, samples);
    if (so->method == DS_SPECTRAL_WELCH) {
        printf("estimate: welch H1 = Pxy/Pxx against %s, nfft %zu, overlap %.6g, %zu bins %.6g-%.6g Hz\n\n", r->input,
               so->nfft, so->overlap, nb, f[0], f[nb - 1]);
    } else {
        printf("estimate: sweep Y(f)/U(f) of the whole records against %s, %zu bins %.6g-%.6g Hz\n\n", r->input, nb,
               f[0], f[nb - 1]);
    }
    /* time_rms is in the channel's unit; spectral_rms and peak |H| are per metre of road height. */
    printf("%-10s %-28s %14s %-8s %14s %14s %-10s %10s\n", "band [Hz]", "channel", "time_rms", "unit", "spectral_rms",
           "peak |H|", "unit/m", "at [Hz]");
    for (size_t b = 0; b < r->bands.n; b++) {
        ds_bandrms_format_band(&r->bands.band[b], band, sizeof band);
        for (size_t e = 0; e < r->n_est; e++) {
            const ds_sweep_channel *est = &r->est[e];
            printf("%-10s %-28s", e == 0 ? band : "", est->name);
            cell(est->time_rms[b], 14);
            printf(" %-8s", est->unit);
            cell(est->spectral_rms[b], 14);
            cell(est->peak[b].mag, 14);
            per_m(est, unit_m);
            printf(" %-10s", unit_m);
            cell(est->peak[b].f_hz, 10);
            printf("\n");
        }
    }
    printf("\n%-10s %-8s %14s %14s %14s %14s\n", "band [Hz]", "mount", "ls_rebound", "hs_rebound", "ls_compression",
           "hs_compression");
    for (size_t b = 0; b < r->bands.n; b++) {
        ds_bandrms_format_band(&r->bands.band[b], band, sizeof band);
        for (size_t m = 0; m < r->n_mounts; m++) {
            const ds_sweep_mount *mr = &r->mount[m];
            printf("%-10s %-8s", m == 0 ? band : "", mr->name[0] ? mr->name : "damper");
            for (size_t q = 0; q < DS_REGION_COUNT; q++) {
                cell(mr->regions[b].fraction[q], 14);
            }
            printf("\n");
        }
    }
    printf("\n");
    for (size_t m = 0; m < r->n_mounts; m++) {
        const ds_sweep_mount *mr = &r->mount[m];
        printf("%s: %zu knee crossings", mr->name[0] ? mr->name : "damper", mr->n_crossings);
        if (isnan(mr->t_leave)) {
            printf("; stays in the low-speed region\n");
        } else {
            printf("; leaves the low-speed region at t = %.6g s (sweep at %.6g Hz)\n", mr->t_leave, mr->f_leave_hz);
        }
    }
}

static int write_csv(const char *path, const ds_sweep_result *r)
{
    int welch = r->spectral.method == DS_SPECTRAL_WELCH;
    size_t per = welch ? 3 : 2, ncols = 1 + per * r->n_est;
    const char **header = malloc(sizeof(char *) * ncols);
    const double **cols = malloc(sizeof(double *) * ncols);
    char *names = malloc(96 * ncols);
    if (header == NULL || cols == NULL || names == NULL) {
        free(header);
        free(cols);
        free(names);
        fprintf(stderr, "dampspec: error: out of memory writing --csv\n");
        return 1;
    }
    /* "name [unit]" as in simulate's CSV: |H| per metre of road, phase in degrees, coherence unitless. */
    header[0] = "frequency [Hz]";
    cols[0] = r->f_hz;
    for (size_t e = 0; e < r->n_est; e++) {
        static const char *const suffix[] = {"mag", "phase", "coherence"};
        const ds_sweep_channel *est = &r->est[e];
        char unit_m[40];
        per_m(est, unit_m);
        const char *unit[] = {unit_m, "deg", "-"};
        const double *data[] = {est->mag, est->phase_deg, est->coherence};
        for (size_t k = 0; k < per; k++) {
            size_t col = 1 + per * e + k;
            snprintf(names + 96 * col, 96, "%s_%s [%s]", est->name, suffix[k], unit[k]);
            header[col] = names + 96 * col;
            cols[col] = data[k];
        }
    }
    ds_error err;
    ds_error_clear(&err);
    int rc = 0;
    if (ds_csv_write_table(path, header, ncols, cols, r->n_bins, &err) != DS_OK) {
        ds_error_prefix(&err, "--csv");
        rc = cli_error(&err, 1);
    }
    free(header);
    free(cols);
    free(names);
    return rc;
}

/* The spectral options' parameters, as ds_spectral_alloc names them in an error. */
static int is_spectral_param(const char *param)
{
    static const char *const names[] = {"nfft",    "overlap",  "fmax_hz",   "fmin_hz", "bins",    "window",
                                        "detrend", "n_record", "estimator", "method",  "options", "n_dft"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        if (strcmp(param, names[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

static int run(cli_common *c, sweep_args *a)
{
    const ds_road *road = &c->road;
    double nyquist = 0.5 * c->sim.rate;
    ds_error err;
    ds_error_clear(&err);
    if (!(road->f1_hz < nyquist)) {
        fprintf(stderr, "dampspec: error: --rate = %g Hz: the sweep's end %g Hz must lie below rate/2 = %g Hz\n",
                c->sim.rate, road->f1_hz, nyquist);
        return 2;
    }
    if (ds_bandrms_check(&a->bands, nyquist, road->f0_hz, road->f1_hz, &err) != DS_OK) {
        name_option(&err, "bands", "--bands");
        return cli_error(&err, 2);
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    cli_mount_dampers(c, dampers);
    if (!a->duration_given) {
        /* T + 30 time constants of the slowest linearised mode (metrics.h): the rule doe and compare use. */
        if (ds_metrics_sweep_record(&c->model, dampers, c->model.n_mounts, road, &c->sim.duration, &err) != DS_OK) {
            return cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
        }
    } else if (c->sim.duration < road->sweep_time) {
        /* A record that stops inside the sweep never saw its upper frequencies: their bins would hold
           leakage, not a response, and the band numbers there would mean nothing. */
        fprintf(stderr,
                "dampspec: error: --duration %g s: must be >= the sweep time T = %g s (the estimate needs the "
                "whole sweep and its ring-out)\n",
                c->sim.duration, road->sweep_time);
        return 2;
    }
    /* The work up front (budget.h): the recorded channels and the whole-record FFT, against the one
       budget every command shares; refused before seconds of setup and an allocation that cannot work. */
    const double samples = ds_budget_samples(c->sim.duration, c->sim.rate);
    const double bytes = ds_budget_run_bytes(c->sim.duration, c->sim.rate, DS_MAX_CHANNELS / 3) +
                         ds_budget_spectral_bytes(samples);
    if (ds_budget_check(bytes, c->max_memory, "duration", "the sweep", &err) != DS_OK) {
        fprintf(stderr,
                "dampspec: error: --sweep %g:%g:%g --duration %g --rate %g: %.0f samples; %s; shorten the sweep, "
                "lower --rate or raise --max-memory BYTES\n",
                road->f0_hz, road->f1_hz, road->sweep_time, c->sim.duration, c->sim.rate, samples, err.msg);
        return 2;
    }
    a->spec.max_bytes = c->max_memory;
    /* One analysis call (sweep.h): the spectral options are checked before the run is paid for. */
    ds_sweep_options so;
    ds_sweep_options_default(&so);
    so.spectral = a->spec;
    so.bands = a->bands;
    so.max_crossings = MAX_CROSSINGS;
    ds_sweep_result *r = NULL;
    if (ds_sweep_run(&c->model, dampers, c->model.n_mounts, road, &c->sim, &so, &r, &err) != DS_OK) {
        if (is_spectral_param(err.param) || (strcmp(err.param, "rate") == 0 && err.code != DS_ETOOBIG)) {
            return spectral_error(&err);
        }
        return cli_error(&err, (err.code == DS_EINVAL || err.code == DS_ETOOBIG) ? 2 : 1);
    }
    int rc = 0;
    if (r->spectral.method == DS_SPECTRAL_SWEEP && r->ringout_ratio > 1e-4) {
        /* The swept-sine estimate assumes the response has rung out: say so if the body has not. */
        fprintf(stderr,
                "dampspec: warning: %s has not rung out by the end of the record (last second %.3g of its "
                "peak); lengthen --duration\n",
                r->est[0].name, r->ringout_ratio);
    }
    if (c->csv_path != NULL) {
        rc = write_csv(c->csv_path, r);
    }
    if (rc == 0) {
        if (c->json) {
            json_t *input = cli_input_json(&c->model, &c->road, &c->sim, r->run->n);
            json_t *root = ds_json_sweep(&c->model, &c->damper, input, r);
            if (root == NULL) {
                fprintf(stderr, "dampspec: error: out of memory building the JSON output\n");
                rc = 1;
            } else {
                cli_add_mount_dampers_json(c, root);
                rc = cli_print_json(root);
            }
            json_decref(root);
        } else {
            print_text(c, r->run->n, r);
            if (c->csv_path != NULL) {
                printf("\nwrote the estimate (%zu frequencies x %zu channels) to %s\n", r->n_bins, r->n_est,
                       c->csv_path);
            }
        }
    }
    ds_sweep_result_free(r);
    return rc;
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "estimator", .value = "sweep|welch", .kind = CLI_TEXT},
    {.name = "nfft", .value = "N", .kind = CLI_TEXT},
    {.name = "overlap", .value = "F", .kind = CLI_TEXT},
    {.name = "window", .value = "hann|hamming|rect", .kind = CLI_TEXT},
    {.name = "detrend", .value = "none|mean|linear", .kind = CLI_TEXT},
    {.name = "bands", .value = "LO:HI,...", .kind = CLI_TEXT},
};

int cmd_sweep(int argc, char **argv)
{
    cli_command_begin("sweep", own_options, sizeof own_options / sizeof own_options[0], NULL);
    cli_common c;
    cli_common_init(&c);
    sweep_args a;
    memset(&a, 0, sizeof a);
    ds_spectral_options_default(&a.spec);
    ds_bandrms_default_bands(&a.bands);
    a.duration_given = 0;
    static const char *const duration_flag[] = {"duration", NULL};
    int rc = 0;
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            return 0;
        }
        if (cli_flag_in(arg, duration_flag)) {
            a.duration_given = 1;
        }
        int took = take_own(&a, argc, argv, &i);
        if (took == 2) {
            rc = 2;
            break;
        }
        if (took == 1) {
            continue;
        }
        rc = cli_take_common_or_fail(&c, "sweep", argc, argv, &i);
    }
    /* --nfft, --overlap, --window and --detrend shape Welch's segments; the swept-sine estimate would
       silently ignore them. */
    for (size_t k = 1; rc == 0 && k <= 4 && a.spec.method == DS_SPECTRAL_SWEEP; k++) {
        if (a.given[k] != NULL) {
            fprintf(stderr,
                    "dampspec: error: %s %s applies to --estimator welch only: the swept-sine estimate (the default) "
                    "takes the whole record in one transform, with no segments, window or detrending\n",
                    own_flags[k], a.given[k]);
            rc = 2;
        }
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc == 0 && (!c.road_given || c.road.kind != DS_ROAD_SWEEP)) {
        fprintf(stderr, "dampspec: error: sweep needs --sweep F0:F1:T (Hz, Hz, s) with --amplitude A (m) or "
                        "--velocity V (m/s)\n");
        rc = 2;
    }
    if (rc == 0) {
        rc = run(&c, &a);
    }
    cli_common_free(&c);
    return rc;
}
