/* stream.c: metrics accumulated while a simulation runs (see include/dampspec/stream.h): extremes, RMS and
 * mean per channel, region shares per damper, and per sweep sector the time RMS, mean and region occupancy
 * over the samples whose instantaneous frequency lies in the sector. The sector of each sample is found
 * once, by bisection on the monotone sweep frequency, the same predicate ds_bandrms_time applies.
 * SPDX-License-Identifier: MIT */
#include <dampspec/stream.h>

#include "stream_step_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ds_stream {
    size_t n_ch;
    const char *name[DS_MAX_CHANNELS];
    const char *unit[DS_MAX_CHANNELS];
    int is_region[DS_MAX_CHANNELS];
    double rate;
    size_t capacity; /* samples the run records */
    size_t n;        /* samples seen */
    double min[DS_MAX_CHANNELS], max[DS_MAX_CHANNELS];
    size_t i_min[DS_MAX_CHANNELS], i_max[DS_MAX_CHANNELS];
    double ss[DS_MAX_CHANNELS], sum[DS_MAX_CHANNELS];
    size_t region_count[DS_MAX_CHANNELS][DS_REGION_COUNT];
    /* sectors: band b holds samples [band_first[b], band_end[b]) */
    size_t n_bands;
    size_t band_first[DS_BANDS_MAX], band_end[DS_BANDS_MAX];
    double *band_ss;   /* n_bands * n_ch */
    double *band_sum;  /* n_bands * n_ch */
    size_t *band_reg;  /* n_bands * n_ch * DS_REGION_COUNT */
    /* kept channels for the step metrics, or the step metrics accumulated as the run goes */
    ds_channels *kept;
    ds_step_live *live;
};

static int region_name(const char *name)
{
    const size_t n = strlen(name), k = strlen("damper_region");
    return n >= k && strcmp(name + n - k, "damper_region") == 0;
}

/* First sample index in [a, b) whose sweep frequency is >= f (frequency rises over the sweep). */
static size_t first_at_or_above(const ds_road *road, double rate, size_t a, size_t b, double f)
{
    while (a < b) {
        const size_t m = a + (b - a) / 2;
        if (ds_road_frequency(road, (double)m / rate) >= f) {
            b = m;
        } else {
            a = m + 1;
        }
    }
    return a;
}

void ds_stream_free(ds_stream *st)
{
    if (st == NULL) {
        return;
    }
    free(st->band_ss);
    free(st->band_sum);
    free(st->band_reg);
    ds_channels_free(st->kept);
    ds_step_live_free(st->live);
    free(st);
}

ds_stream *ds_stream_alloc(const ds_sim *sim, const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                           const ds_road *road, const ds_sim_options *opt, const ds_stream_options *sopt,
                           ds_error *err)
{
    (void)dampers;
    (void)n_dampers;
    if (sim == NULL || road == NULL || opt == NULL) {
        ds_error_set(err, DS_EINVAL, sim == NULL ? "sim" : road == NULL ? "road" : "opt", NAN, "%s is NULL",
                     sim == NULL ? "sim" : road == NULL ? "road" : "opt");
        return NULL;
    }
    ds_stream *st = calloc(1, sizeof *st);
    if (st == NULL) {
        ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the stream accumulators");
        return NULL;
    }
    st->n_ch = ds_sim_channel_count(sim);
    st->rate = opt->rate;
    st->capacity = ds_sim_samples_left(sim);
    for (size_t c = 0; c < st->n_ch; c++) {
        st->name[c] = ds_sim_channel_name(sim, c);
        st->unit[c] = ds_sim_channel_unit(sim, c);
        st->is_region[c] = region_name(st->name[c]);
        st->min[c] = INFINITY;
        st->max[c] = -INFINITY;
    }
    const ds_bands *bands = sopt != NULL ? sopt->bands : NULL;
    if (bands != NULL) {
        if (road->kind != DS_ROAD_SWEEP) {
            ds_error_set(err, DS_EINVAL, "road", NAN,
                         "road: band analysis needs a sweep input (the band of a sample is its sweep frequency)");
            ds_stream_free(st);
            return NULL;
        }
        if (ds_bandrms_check(bands, 0.5 * opt->rate, 0.0, INFINITY, err) != DS_OK) {
            ds_stream_free(st);
            return NULL;
        }
        /* The sweep's samples are those with a defined frequency: 0 .. n_sweep - 1. */
        size_t a = 0, b = st->capacity;
        while (a < b) {
            const size_t m = a + (b - a) / 2;
            if (isnan(ds_road_frequency(road, (double)m / opt->rate))) {
                b = m;
            } else {
                a = m + 1;
            }
        }
        const size_t n_sweep = a;
        st->n_bands = bands->n;
        for (size_t k = 0; k < bands->n; k++) {
            st->band_first[k] = first_at_or_above(road, opt->rate, 0, n_sweep, bands->band[k].lo_hz);
            st->band_end[k] = first_at_or_above(road, opt->rate, 0, n_sweep, bands->band[k].hi_hz);
        }
        st->band_ss = calloc(bands->n * st->n_ch, sizeof *st->band_ss);
        st->band_sum = calloc(bands->n * st->n_ch, sizeof *st->band_sum);
        st->band_reg = calloc(bands->n * st->n_ch * DS_REGION_COUNT, sizeof *st->band_reg);
        if (st->band_ss == NULL || st->band_sum == NULL || st->band_reg == NULL) {
            ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for the band accumulators");
            ds_stream_free(st);
            return NULL;
        }
    }
    if (sopt != NULL && sopt->step_live) {
        if (model == NULL || road->kind != DS_ROAD_STEP) {
            ds_error_set(err, DS_EINVAL, model == NULL ? "model" : "road", NAN,
                         "step_live: step metrics need %s", model == NULL ? "the model" : "a step road");
            ds_stream_free(st);
            return NULL;
        }
        st->live = ds_step_live_alloc(sim, model, road->amplitude, opt->rate, err);
        if (st->live == NULL) {
            ds_stream_free(st);
            return NULL;
        }
    }
    if (sopt != NULL && sopt->keep_step) {
        st->kept = calloc(1, sizeof *st->kept);
        if (st->kept != NULL) {
            st->kept->data = malloc(st->capacity * st->n_ch * sizeof *st->kept->data);
        }
        if (st->kept == NULL || st->kept->data == NULL) {
            ds_error_set(err, DS_ETOOBIG, "duration", opt->duration, "cannot keep %zu samples of %zu channels",
                         st->capacity, st->n_ch);
            ds_stream_free(st);
            return NULL;
        }
        st->kept->n_ch = st->n_ch;
        st->kept->rate = opt->rate;
        for (size_t c = 0; c < st->n_ch; c++) {
            st->kept->name[c] = st->name[c];
            st->kept->unit[c] = st->unit[c];
        }
    }
    return st;
}

int ds_stream_observe(void *user, size_t i, const double row[], size_t n_ch)
{
    ds_stream *st = user;
    if (n_ch != st->n_ch || st->n >= st->capacity) {
        return 1;
    }
    for (size_t c = 0; c < n_ch; c++) {
        const double x = row[c];
        if (st->is_region[c]) {
            if (x >= 0.0 && x < (double)DS_REGION_COUNT) {
                st->region_count[c][(size_t)x]++;
            }
            continue;
        }
        /* The extremes as fmin(min, x) / fmax(max, x) of the stored-channel summary give them for samples
         * that are never NaN (glibc: min < x ? min : x, so a -0 after a +0 replaces it), written as compares
         * so the hot loop makes no library call; the index is that of the first extreme. */
        if (x < st->min[c]) {
            st->i_min[c] = i;
        }
        if (x > st->max[c]) {
            st->i_max[c] = i;
        }
        st->min[c] = st->min[c] < x ? st->min[c] : x;
        st->max[c] = st->max[c] > x ? st->max[c] : x;
        st->ss[c] += x * x;
        st->sum[c] += x;
    }
    for (size_t b = 0; b < st->n_bands; b++) {
        if (i < st->band_first[b] || i >= st->band_end[b]) {
            continue;
        }
        double *bss = st->band_ss + b * n_ch, *bsum = st->band_sum + b * n_ch;
        size_t *breg = st->band_reg + b * n_ch * DS_REGION_COUNT;
        for (size_t c = 0; c < n_ch; c++) {
            const double x = row[c];
            if (st->is_region[c]) {
                if (x >= 0.0 && x < (double)DS_REGION_COUNT) {
                    breg[c * DS_REGION_COUNT + (size_t)x]++;
                }
            } else {
                bss[c] += x * x;
                bsum[c] += x;
            }
        }
    }
    if (st->live != NULL) {
        ds_step_live_observe(st->live, i, row);
    }
    if (st->kept != NULL) {
        double *col = st->kept->data + st->n;
        for (size_t c = 0; c < n_ch; c++, col += st->capacity) {
            *col = row[c];
        }
    }
    st->n++;
    return 0;
}

ds_status ds_stream_run(ds_stream *st, ds_sim *sim, ds_error *err)
{
    if (st == NULL || sim == NULL) {
        return ds_error_set(err, DS_EINVAL, st == NULL ? "stream" : "sim", NAN, "%s is NULL",
                            st == NULL ? "stream" : "sim");
    }
    ds_status s = ds_sim_run_observed(sim, ds_stream_observe, st, NULL, err);
    if (s == DS_OK && st->kept != NULL) {
        st->kept->n = st->n;
        if (st->n < st->capacity) {
            /* Columns were laid out for the full run; close the gaps so column c starts at c * n. */
            for (size_t c = 1; c < st->n_ch; c++) {
                memmove(st->kept->data + c * st->n, st->kept->data + c * st->capacity, st->n * sizeof(double));
            }
        }
    }
    return s;
}

size_t ds_stream_samples(const ds_stream *st)
{
    return st->n;
}

size_t ds_stream_channel_count(const ds_stream *st)
{
    return st->n_ch;
}

const char *ds_stream_channel_name(const ds_stream *st, size_t c)
{
    return c < st->n_ch ? st->name[c] : NULL;
}

const char *ds_stream_channel_unit(const ds_stream *st, size_t c)
{
    return c < st->n_ch ? st->unit[c] : NULL;
}

size_t ds_stream_channel_index(const ds_stream *st, const char *name)
{
    for (size_t c = 0; name != NULL && c < st->n_ch; c++) {
        if (strcmp(st->name[c], name) == 0) {
            return c;
        }
    }
    return (size_t)-1;
}

ds_status ds_stream_channel(const ds_stream *st, size_t c, ds_stream_stats *out, ds_error *err)
{
    if (st == NULL || out == NULL || c >= st->n_ch) {
        return ds_error_set(err, DS_EINVAL, "channel", (double)c, "channel %zu: must be below %zu", c,
                            st ? st->n_ch : 0);
    }
    const double n = (double)st->n;
    out->n = st->n;
    out->min = st->n ? st->min[c] : NAN;
    out->max = st->n ? st->max[c] : NAN;
    out->t_min = st->n ? (double)st->i_min[c] / st->rate : NAN;
    out->t_max = st->n ? (double)st->i_max[c] / st->rate : NAN;
    out->rms = st->n ? sqrt(st->ss[c] / n) : NAN;
    out->mean = st->n ? st->sum[c] / n : NAN;
    return DS_OK;
}

double ds_stream_region_share(const ds_stream *st, size_t c, ds_region r)
{
    if (c >= st->n_ch || !st->is_region[c] || (size_t)r >= DS_REGION_COUNT || st->n == 0) {
        return NAN;
    }
    return (double)st->region_count[c][r] / (double)st->n;
}

size_t ds_stream_band_samples(const ds_stream *st, size_t b)
{
    if (b >= st->n_bands) {
        return 0;
    }
    /* The samples of the band that were seen (a run stopped early sees fewer). */
    const size_t end = st->band_end[b] < st->n ? st->band_end[b] : st->n;
    return end > st->band_first[b] ? end - st->band_first[b] : 0;
}

double ds_stream_band_rms(const ds_stream *st, size_t c, size_t b)
{
    const size_t k = ds_stream_band_samples(st, b);
    if (c >= st->n_ch || st->is_region[c] || k == 0) {
        return NAN;
    }
    return sqrt(st->band_ss[b * st->n_ch + c] / (double)k);
}

double ds_stream_band_mean(const ds_stream *st, size_t c, size_t b)
{
    const size_t k = ds_stream_band_samples(st, b);
    if (c >= st->n_ch || st->is_region[c] || k == 0) {
        return NAN;
    }
    return st->band_sum[b * st->n_ch + c] / (double)k;
}

double ds_stream_band_region_share(const ds_stream *st, size_t c, size_t b, ds_region r)
{
    const size_t k = ds_stream_band_samples(st, b);
    if (c >= st->n_ch || !st->is_region[c] || k == 0 || (size_t)r >= DS_REGION_COUNT) {
        return NAN;
    }
    return (double)st->band_reg[(b * st->n_ch + c) * DS_REGION_COUNT + r] / (double)k;
}

ds_status ds_stream_step_metrics(const ds_stream *st, const ds_model *model, double amplitude, ds_step_metrics *out,
                                 ds_error *err)
{
    if (st != NULL && st->kept == NULL && st->live != NULL) {
        return ds_step_live_finish(st->live, out, err);
    }
    if (st == NULL || st->kept == NULL) {
        return ds_error_set(err, DS_EINVAL, "keep_step", 0.0,
                            "step metrics need the run's channels or step_live: allocate the stream with keep_step = 1 "
                            "or step_live = 1");
    }
    return ds_step_metrics_compute(model, st->kept, amplitude, out, err);
}
