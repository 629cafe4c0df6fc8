/* metrics_stream.c: the metrics of a run computed while it runs (metrics.h, ds_metrics_evaluate_streamed):
 * the samples go to a stream (stream.h) that keeps the step metrics, each channel's sums and extremes and
 * the per-band sums of a sweep, so nothing full-rate is stored. The numbers are those of
 * ds_metrics_evaluate on the stored run, bit for bit (same sums in the same order, same predicates). The
 * design's exact evaluations use it for every load case whose metrics allow.
 * SPDX-License-Identifier: MIT */
#include <dampspec/metrics.h>

#include <math.h>
#include <string.h>

#include <dampspec/bandrms.h>
#include <dampspec/stream.h>

static int is_time_rms(const ds_metric *m)
{
    return m->source == DS_METRIC_SWEEP && strcmp(m->key, "time_rms") == 0;
}

/* The distinct time_rms bands of m in order of first use; -1 when two overlap or there are too many. */
static int collect_bands(const ds_metric m[], size_t n, ds_bands *bands, size_t band_of[])
{
    bands->n = 0;
    for (size_t i = 0; i < n; i++) {
        if (!is_time_rms(&m[i])) {
            continue;
        }
        size_t b = 0;
        for (; b < bands->n; b++) {
            if (bands->band[b].lo_hz == m[i].lo_hz && bands->band[b].hi_hz == m[i].hi_hz) {
                break;
            }
            if (m[i].lo_hz < bands->band[b].hi_hz && bands->band[b].lo_hz < m[i].hi_hz) {
                return -1;
            }
        }
        if (b == bands->n) {
            if (bands->n == DS_BANDS_MAX) {
                return -1;
            }
            bands->band[b].lo_hz = m[i].lo_hz;
            bands->band[b].hi_hz = m[i].hi_hz;
            bands->n++;
        }
        band_of[i] = b;
    }
    return 0;
}

int ds_metrics_streamable(const ds_metric m[], size_t n)
{
    if (m == NULL || n == 0 || n > DS_METRICS_MAX) {
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        if (m[i].source == DS_METRIC_RIDE || (m[i].source == DS_METRIC_SWEEP && !is_time_rms(&m[i]))) {
            return 0;
        }
    }
    ds_bands bands;
    size_t band_of[DS_METRICS_MAX];
    return collect_bands(m, n, &bands, band_of) == 0;
}

static ds_status values_of(const ds_stream *st, const ds_model *model, const ds_road *road, const ds_metric m[],
                           size_t n, const size_t band_of[], double out[], ds_error *err)
{
    int need_step = 0;
    for (size_t i = 0; i < n; i++) {
        need_step |= m[i].source == DS_METRIC_STEP;
    }
    ds_step_metrics sm;
    if (need_step) {
        ds_status s = ds_stream_step_metrics(st, model, road->amplitude, &sm, err);
        if (s != DS_OK) {
            return s;
        }
    }
    for (size_t i = 0; i < n; i++) {
        if (m[i].source == DS_METRIC_STEP) {
            int found = 0;
            out[i] = ds_metric_step_value(&sm, model, &m[i], &found);
            if (!found) {
                return ds_error_set(err, DS_EINVAL, "response", NAN, "the step metrics have no '%s'", m[i].name);
            }
            continue;
        }
        const size_t c = ds_stream_channel_index(st, m[i].channel);
        if (c == (size_t)-1) {
            return ds_error_set(err, DS_EINVAL, "response", NAN, "the run has no channel '%s'", m[i].name);
        }
        if (m[i].source == DS_METRIC_RECORD) {
            ds_stream_stats s;
            ds_status r = ds_stream_channel(st, c, &s, err);
            if (r != DS_OK) {
                return r;
            }
            /* ds_metrics_from_channels: max_abs is fmax over |x| from 0, the same as max(|min|, |max|) */
            out[i] = strcmp(m[i].key, "rms") == 0 ? s.rms : fmax(0.0, fmax(fabs(s.min), fabs(s.max)));
        } else {
            out[i] = ds_stream_band_rms(st, c, band_of[i]);
        }
    }
    return DS_OK;
}

ds_status ds_metrics_evaluate_streamed(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                       const ds_road *road, const ds_sim_options *opt, const ds_metric m[], size_t n,
                                       double values[], ds_error *err)
{
    if (model == NULL || road == NULL || opt == NULL || m == NULL || values == NULL) {
        return ds_error_set(err, DS_EINVAL, "metrics", NAN, "ds_metrics_evaluate_streamed: NULL argument");
    }
    if (!ds_metrics_streamable(m, n)) {
        return ds_error_set(err, DS_EINVAL, "metrics", NAN,
                            "these metrics need the stored record (spectral or ride metrics, or overlapping bands)");
    }
    ds_bands bands;
    size_t band_of[DS_METRICS_MAX];
    collect_bands(m, n, &bands, band_of);
    int need_step = 0;
    for (size_t i = 0; i < n; i++) {
        need_step |= m[i].source == DS_METRIC_STEP;
        if ((m[i].source == DS_METRIC_STEP && road->kind != DS_ROAD_STEP) ||
            (m[i].source == DS_METRIC_SWEEP && road->kind != DS_ROAD_SWEEP)) {
            return ds_error_set(err, DS_EINVAL, "response", NAN, "response '%s' needs a %s run", m[i].name,
                                m[i].source == DS_METRIC_STEP ? "step" : "sweep");
        }
        if (m[i].source == DS_METRIC_SWEEP && m[i].hi_hz > 0.5 * opt->rate) {
            return ds_error_set(err, DS_EINVAL, "response", m[i].hi_hz,
                                "response '%s': band edge %g Hz is above the Nyquist frequency %g Hz", m[i].name,
                                m[i].hi_hz, 0.5 * opt->rate);
        }
    }
    ds_error local;
    ds_error_clear(&local);
    if (err == NULL) {
        err = &local; /* the status of a failed allocation is read from it */
    }
    ds_sim_options o = *opt;
    if (road->kind == DS_ROAD_SWEEP && opt->duration == DS_METRICS_DURATION_AUTO) {
        ds_status s = ds_metrics_sweep_record(model, dampers, n_dampers, road, &o.duration, err);
        if (s != DS_OK) {
            return s;
        }
    }
    ds_sim *sim = ds_sim_alloc(model, dampers, n_dampers, road, &o, err);
    if (sim == NULL) {
        return err->code != DS_OK ? err->code : DS_ENOMEM;
    }
    const ds_stream_options so = {.bands = bands.n > 0 ? &bands : NULL, .keep_step = 0, .step_live = need_step};
    ds_stream *st = ds_stream_alloc(sim, model, dampers, n_dampers, road, &o, &so, err);
    if (st == NULL) {
        ds_sim_free(sim);
        return err->code != DS_OK ? err->code : DS_ENOMEM;
    }
    ds_status s = ds_stream_run(st, sim, err);
    double tmp[DS_METRICS_MAX];
    if (s == DS_OK) {
        s = values_of(st, model, road, m, n, band_of, tmp, err);
    }
    if (s == DS_OK) {
        memcpy(values, tmp, n * sizeof *values);
    }
    ds_stream_free(st);
    ds_sim_free(sim);
    return s;
}
