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

#include "args.h"
#include "commands.h"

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

/* The output channels worth an estimate: coordinates, accelerations, travel, tyre force (not the road,
 * velocities, jerk, damper channels or regions). */
static int is_estimate_channel(const char *name)
{
    static const char *const ends[] = {"_displacement", "_acceleration", "travel", "tyre_force"};
    if (strcmp(name, "roll") == 0 || strcmp(name, "pitch") == 0) {
        return 1;
    }
    size_t n = strlen(name);
    for (size_t k = 0; k < sizeof ends / sizeof ends[0]; k++) {
        size_t m = strlen(ends[k]);
        if (n >= m && strcmp(name + n - m, ends[k]) == 0) {
            return 1;
        }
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

typedef struct estimate {
    const char *name, *unit;
    char per_m[40]; /* unit of |H|: the channel's per metre of road height, "m/m", "m/s^2/m", "N/m" */
    double *mag, *phase, *coh;
    double time_rms[DS_BANDS_MAX], spectral_rms[DS_BANDS_MAX];
    ds_band_peak peak[DS_BANDS_MAX];
} estimate;

typedef struct mount_result {
    const char *name; /* "" for quarter cars */
    ds_band_regions regions[DS_BANDS_MAX];
    ds_knee_crossing *crossings;
    size_t n_crossings, n_listed;
    double t_leave;
} mount_result;

static json_t *regions_json(const ds_band_regions *r)
{
    json_t *o = json_object();
    for (size_t q = 0; q < DS_REGION_COUNT; q++) {
        json_object_set_new(o, ds_region_name((ds_region)q), ds_json_number(r->fraction[q]));
    }
    return o;
}

static json_t *crossing_json(const ds_knee_crossing *x, const char *mount)
{
    json_t *o = json_object();
    if (mount[0] != '\0') {
        json_object_set_new(o, "mount", json_string(mount));
    }
    json_object_set_new(o, "t", ds_json_number(x->t));
    json_object_set_new(o, "f_hz", ds_json_number(x->f_hz));
    json_object_set_new(o, "direction", json_string(ds_knee_side_name(x->side)));
    json_object_set_new(o, "into", json_string(x->entering ? "high_speed" : "low_speed"));
    return o;
}

static json_t *build_json(const cli_common *c, const sweep_args *a, size_t samples, const char *input_name,
                          const double f[], size_t nb, const estimate est[], size_t n_est, const mount_result mr[],
                          size_t n_mounts)
{
    int half = n_mounts > 1 || mr[0].name[0] != '\0';
    int welch = a->spec.method == DS_SPECTRAL_WELCH;
    json_t *root = json_object();
    char spec[256];
    ds_damper_spec_format(&c->damper, spec, sizeof spec);
    json_object_set_new(root, "model", json_string(ds_model_kind_name(c->model.kind)));
    json_object_set_new(root, "damper", json_string(spec));
    json_object_set_new(root, "input", cli_input_json(&c->model, &c->road, &c->sim, samples));

    json_t *tf = json_object();
    json_object_set_new(tf, "estimator", json_string(ds_spectral_method_name(a->spec.method)));
    json_object_set_new(tf, "input", json_string(input_name));
    if (welch) {
        json_object_set_new(tf, "nfft", json_integer((json_int_t)a->spec.nfft));
        json_object_set_new(tf, "overlap", ds_json_number(a->spec.overlap));
    }
    json_object_set_new(tf, "frequency_hz", ds_json_array(f, nb));
    for (size_t e = 0; e < n_est; e++) {
        json_t *o = json_object();
        json_object_set_new(o, "mag", ds_json_array(est[e].mag, nb));
        json_object_set_new(o, "phase_deg", ds_json_array(est[e].phase, nb));
        if (welch) {
            json_object_set_new(o, "coherence", ds_json_array(est[e].coh, nb));
        }
        json_object_set_new(tf, est[e].name, o);
    }
    json_object_set_new(root, "tfestimate", tf);

    json_t *bands = json_array();
    for (size_t b = 0; b < a->bands.n; b++) {
        json_t *o = json_object();
        json_object_set_new(o, "lo_hz", ds_json_number(a->bands.band[b].lo_hz));
        json_object_set_new(o, "hi_hz", ds_json_number(a->bands.band[b].hi_hz));
        json_t *tr = json_object(), *sr = json_object(), *pk = json_object();
        for (size_t e = 0; e < n_est; e++) {
            json_object_set_new(tr, est[e].name, ds_json_number(est[e].time_rms[b]));
            json_object_set_new(sr, est[e].name, ds_json_number(est[e].spectral_rms[b]));
            json_t *p = json_object();
            json_object_set_new(p, "mag", ds_json_number(est[e].peak[b].mag));
            json_object_set_new(p, "f_hz", ds_json_number(est[e].peak[b].f_hz));
            json_object_set_new(pk, est[e].name, p);
        }
        json_object_set_new(o, "time_rms", tr);
        json_object_set_new(o, "spectral_rms", sr);
        json_object_set_new(o, "peak", pk);
        json_object_set_new(o, "samples", json_integer((json_int_t)mr[0].regions[b].samples));
        if (half) {
            json_t *dr = json_object();
            for (size_t m = 0; m < n_mounts; m++) {
                json_object_set_new(dr, mr[m].name, regions_json(&mr[m].regions[b]));
            }
            json_object_set_new(o, "damper_regions", dr);
        } else {
            json_object_set_new(o, "damper_regions", regions_json(&mr[0].regions[b]));
        }
        json_array_append_new(bands, o);
    }
    json_object_set_new(root, "bands", bands);

    json_t *kc = json_array();
    json_t *leave = json_object();
    for (size_t m = 0; m < n_mounts; m++) {
        for (size_t k = 0; k < mr[m].n_listed; k++) {
            json_array_append_new(kc, crossing_json(&mr[m].crossings[k], mr[m].name));
        }
        json_t *l = json_object();
        json_object_set_new(l, "t", ds_json_number(mr[m].t_leave));
        json_object_set_new(l, "f_hz", ds_json_number(ds_road_frequency(&c->road, mr[m].t_leave)));
        json_object_set_new(l, "crossings", json_integer((json_int_t)mr[m].n_crossings));
        if (half) {
            json_object_set_new(leave, mr[m].name, l);
        } else {
            json_decref(leave);
            leave = l;
        }
    }
    json_object_set_new(root, "knee_crossings", kc);
    json_object_set_new(root, "leaves_low_speed", leave);
    return root;
}

static void cell(double x, int width)
{
    if (isfinite(x)) {
        printf(" %*.6g", width, x);
    } else {
        printf(" %*s", width, "-");
    }
}

static void print_text(const cli_common *c, const sweep_args *a, size_t samples, const char *input_name, size_t nb,
                       const double f[], const estimate est[], size_t n_est, const mount_result mr[], size_t n_mounts)
{
    const ds_road *r = &c->road;
    char band[64];
    cli_print_run_header(c, samples);
    if (a->spec.method == DS_SPECTRAL_WELCH) {
        printf("estimate: welch H1 = Pxy/Pxx against %s, nfft %zu, overlap %.6g, %zu bins %.6g-%.6g Hz\n\n", input_name,
               a->spec.nfft, a->spec.overlap, nb, f[0], f[nb - 1]);
    } else {
        printf("estimate: sweep Y(f)/U(f) of the whole records against %s, %zu bins %.6g-%.6g Hz\n\n", input_name, nb,
               f[0], f[nb - 1]);
    }
    /* time_rms is in the channel's unit; spectral_rms and peak |H| are per metre of road height. */
    printf("%-10s %-28s %14s %-8s %14s %14s %-10s %10s\n", "band [Hz]", "channel", "time_rms", "unit", "spectral_rms",
           "peak |H|", "unit/m", "at [Hz]");
    for (size_t b = 0; b < a->bands.n; b++) {
        ds_bandrms_format_band(&a->bands.band[b], band, sizeof band);
        for (size_t e = 0; e < n_est; e++) {
            printf("%-10s %-28s", e == 0 ? band : "", est[e].name);
            cell(est[e].time_rms[b], 14);
            printf(" %-8s", est[e].unit);
            cell(est[e].spectral_rms[b], 14);
            cell(est[e].peak[b].mag, 14);
            printf(" %-10s", est[e].per_m);
            cell(est[e].peak[b].f_hz, 10);
            printf("\n");
        }
    }
    printf("\n%-10s %-8s %14s %14s %14s %14s\n", "band [Hz]", "mount", "ls_rebound", "hs_rebound", "ls_compression",
           "hs_compression");
    for (size_t b = 0; b < a->bands.n; b++) {
        ds_bandrms_format_band(&a->bands.band[b], band, sizeof band);
        for (size_t m = 0; m < n_mounts; m++) {
            printf("%-10s %-8s", m == 0 ? band : "", mr[m].name[0] ? mr[m].name : "damper");
            for (size_t q = 0; q < DS_REGION_COUNT; q++) {
                cell(mr[m].regions[b].fraction[q], 14);
            }
            printf("\n");
        }
    }
    printf("\n");
    for (size_t m = 0; m < n_mounts; m++) {
        printf("%s: %zu knee crossings", mr[m].name[0] ? mr[m].name : "damper", mr[m].n_crossings);
        if (isnan(mr[m].t_leave)) {
            printf("; stays in the low-speed region\n");
        } else {
            printf("; leaves the low-speed region at t = %.6g s (sweep at %.6g Hz)\n", mr[m].t_leave,
                   ds_road_frequency(r, mr[m].t_leave));
        }
    }
}

static int write_csv(const char *path, const sweep_args *a, const double f[], size_t nb, const estimate est[],
                     size_t n_est)
{
    int welch = a->spec.method == DS_SPECTRAL_WELCH;
    size_t per = welch ? 3 : 2, ncols = 1 + per * n_est;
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
    cols[0] = f;
    for (size_t e = 0; e < n_est; e++) {
        static const char *const suffix[] = {"mag", "phase", "coherence"};
        const char *unit[] = {est[e].per_m, "deg", "-"};
        const double *data[] = {est[e].mag, est[e].phase, est[e].coh};
        for (size_t k = 0; k < per; k++) {
            size_t col = 1 + per * e + k;
            snprintf(names + 96 * col, 96, "%s_%s [%s]", est[e].name, suffix[k], unit[k]);
            header[col] = names + 96 * col;
            cols[col] = data[k];
        }
    }
    ds_error err;
    ds_error_clear(&err);
    int rc = 0;
    if (ds_csv_write_table(path, header, ncols, cols, nb, &err) != DS_OK) {
        ds_error_prefix(&err, "--csv");
        rc = cli_error(&err, 1);
    }
    free(header);
    free(cols);
    free(names);
    return rc;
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
    cli_fill_dampers(&c->damper, dampers);
    if (!a->duration_given) {
        /* T + 30 time constants of the slowest linearised mode (metrics.h): the rule doe and compare use. */
        c->sim.duration = ds_metrics_sweep_duration(&c->model, dampers, c->model.n_mounts, road);
    } else if (c->sim.duration < road->sweep_time) {
        /* A record that stops inside the sweep never saw its upper frequencies: their bins would hold
           leakage, not a response, and the band numbers there would mean nothing. */
        fprintf(stderr,
                "dampspec: error: --duration %g s: must be >= the sweep time T = %g s (the estimate needs the "
                "whole sweep and its ring-out)\n",
                c->sim.duration, road->sweep_time);
        return 2;
    }
    /* The workspace first: a bad --nfft is reported before the run is paid for. */
    size_t n_expected = (size_t)floor(c->sim.duration * c->sim.rate + 1e-9) + 1;
    a->spec.rate = c->sim.rate;
    a->spec.fmin_hz = road->f0_hz;
    a->spec.fmax_hz = road->f1_hz;
    ds_spectral *sp = ds_spectral_alloc(n_expected, &a->spec, &err);
    if (sp == NULL) {
        return spectral_error(&err);
    }
    ds_channels *ch = NULL;
    if (ds_simulate(&c->model, dampers, c->model.n_mounts, road, &c->sim, &ch, &err) != DS_OK) {
        ds_spectral_free(sp);
        return cli_error(&err, (err.code == DS_EINVAL || err.code == DS_ETOOBIG) ? 2 : 1);
    }
    int rc = 0;
    if (ch->n != n_expected) {
        ds_spectral_free(sp);
        sp = ds_spectral_alloc(ch->n, &a->spec, &err);
        if (sp == NULL) {
            ds_channels_free(ch);
            return spectral_error(&err);
        }
    }
    size_t n = ch->n, nb = ds_spectral_bins(sp);

    /* Input: the road height under the first wheel. */
    char input_name[64];
    snprintf(input_name, sizeof input_name, "%s%sroad", c->model.wheel[0], c->model.wheel[0][0] ? "_" : "");
    const double *u = ds_channels_get(ch, input_name);
    double *f = malloc(sizeof(double) * nb);
    estimate est[MAX_EST];
    size_t n_est = 0;
    mount_result mr[DS_MAX_MOUNTS];
    memset(mr, 0, sizeof mr);
    if (u == NULL || f == NULL) {
        fprintf(stderr, "dampspec: error: %s\n", u == NULL ? "the run has no road channel" : "out of memory");
        rc = 1;
        goto done;
    }
    if (ds_spectral_frequencies(sp, f, nb, &err) != DS_OK ||
        ds_spectral_set_run_input(sp, &c->model, road, ch, input_name, &err) != DS_OK) {
        rc = cli_error(&err, 1);
        goto done;
    }
    for (size_t k = 0; k < ch->n_ch && n_est < MAX_EST; k++) {
        if (!is_estimate_channel(ch->name[k])) {
            continue;
        }
        estimate *e = &est[n_est];
        memset(e, 0, sizeof *e);
        e->name = ch->name[k];
        e->unit = ch->unit[k];
        /* |H| is the channel's response per metre of road (the input is the road height). */
        snprintf(e->per_m, sizeof e->per_m, "%s/m", e->unit);
        e->mag = malloc(sizeof(double) * nb);
        e->phase = malloc(sizeof(double) * nb);
        e->coh = malloc(sizeof(double) * nb);
        n_est++;
        const double *y = ch->data + k * n;
        if (e->mag == NULL || e->phase == NULL || e->coh == NULL) {
            fprintf(stderr, "dampspec: error: out of memory for the estimate of %s\n", e->name);
            rc = 1;
            goto done;
        }
        /* With the impulses the run carries (a road-height jump through the tyre damping). */
        if (ds_spectral_estimate_run(sp, &c->model, dampers, road, ch, e->name, e->mag, e->phase, e->coh, nb, &err) !=
                DS_OK ||
            ds_bandrms_time(road, ch->rate, y, n, &a->bands, e->time_rms, a->bands.n, &err) != DS_OK ||
            ds_bandrms_spectral(f, e->mag, nb, &a->bands, e->spectral_rms, a->bands.n, &err) != DS_OK ||
            ds_bandrms_peaks(f, e->mag, nb, &a->bands, e->peak, a->bands.n, &err) != DS_OK) {
            rc = cli_error(&err, 1);
            goto done;
        }
    }
    for (size_t m = 0; m < c->model.n_mounts; m++) {
        char vname[64];
        const char *mount = c->model.mount[m];
        snprintf(vname, sizeof vname, "%s%sdamper_velocity", mount, mount[0] ? "_" : "");
        const double *v = ds_channels_get(ch, vname);
        mr[m].name = mount;
        if (v == NULL) {
            fprintf(stderr, "dampspec: error: the run has no channel %s\n", vname);
            rc = 1;
            goto done;
        }
        if (ds_bandrms_regions(road, ch->rate, v, n, &dampers[m], &a->bands, mr[m].regions, a->bands.n, &err) !=
                DS_OK ||
            ds_bandrms_knee_crossings(road, ch->rate, v, n, &dampers[m], NULL, 0, &mr[m].n_crossings, NULL, &err) !=
                DS_OK) {
            rc = cli_error(&err, 1);
            goto done;
        }
        mr[m].n_listed = mr[m].n_crossings < MAX_CROSSINGS ? mr[m].n_crossings : MAX_CROSSINGS;
        mr[m].crossings = malloc(sizeof(ds_knee_crossing) * (mr[m].n_listed + 1));
        if (mr[m].crossings == NULL ||
            ds_bandrms_knee_crossings(road, ch->rate, v, n, &dampers[m], mr[m].crossings, mr[m].n_listed,
                                      &mr[m].n_crossings, &mr[m].t_leave, &err) != DS_OK) {
            fprintf(stderr, "dampspec: error: out of memory for the knee crossings\n");
            rc = 1;
            goto done;
        }
    }
    if (a->spec.method == DS_SPECTRAL_SWEEP) {
        /* The swept-sine estimate assumes the response has rung out: say so if the body has not. */
        const double *x = ch->data + ds_channels_index(ch, est[0].name) * n;
        double peak = 0.0, last = 0.0;
        size_t tail = (size_t)ch->rate;
        for (size_t i = 0; i < n; i++) {
            peak = fmax(peak, fabs(x[i]));
            if (i + tail >= n) {
                last = fmax(last, fabs(x[i]));
            }
        }
        if (last > 1e-4 * peak) {
            fprintf(stderr,
                    "dampspec: warning: %s has not rung out by the end of the record (last second %.3g of its "
                    "peak); lengthen --duration\n",
                    est[0].name, last / peak);
        }
    }
    if (c->csv_path != NULL) {
        rc = write_csv(c->csv_path, a, f, nb, est, n_est);
    }
    if (rc == 0) {
        if (c->json) {
            json_t *root = build_json(c, a, n, input_name, f, nb, est, n_est, mr, c->model.n_mounts);
            rc = cli_print_json(root);
            json_decref(root);
        } else {
            print_text(c, a, n, input_name, nb, f, est, n_est, mr, c->model.n_mounts);
            if (c->csv_path != NULL) {
                printf("\nwrote the estimate (%zu frequencies x %zu channels) to %s\n", nb, n_est, c->csv_path);
            }
        }
    }
done:
    for (size_t e = 0; e < n_est; e++) {
        free(est[e].mag);
        free(est[e].phase);
        free(est[e].coh);
    }
    for (size_t m = 0; m < DS_MAX_MOUNTS; m++) {
        free(mr[m].crossings);
    }
    free(f);
    ds_spectral_free(sp);
    ds_channels_free(ch);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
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
