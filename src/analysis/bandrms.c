/* bandrms.c: frequency-sector analysis of a sweep run (see include/dampspec/bandrms.h): band lists,
 * band RMS in time and over an estimated |H|, peaks, damper-region occupancy and knee crossings
 * (thesis sections 3.3, 4.3 and Figs. 4.12-4.13).
 * SPDX-License-Identifier: MIT */
#include <dampspec/bandrms.h>
#include <dampspec/number_text.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ds_bandrms_default_bands(ds_bands *bands)
{
    static const double edges[][2] = {{0.0, 1.0}, {1.0, 3.0}, {3.0, 8.0}, {8.0, 15.0}};
    memset(bands, 0, sizeof *bands);
    bands->n = 4;
    for (size_t b = 0; b < 4; b++) {
        bands->band[b].lo_hz = edges[b][0];
        bands->band[b].hi_hz = edges[b][1];
    }
}

size_t ds_bandrms_format_band(const ds_band *band, char *buf, size_t len)
{
    /* Shortest of %.15g / %.17g that reads back exactly, for each edge. */
    char lo[32], hi[32];
    ds_number_format(lo, sizeof lo, band->lo_hz);
    ds_number_format(hi, sizeof hi, band->hi_hz);
    int w = snprintf(buf, len, "%s:%s", lo, hi);
    return w < 0 ? 0 : (size_t)w;
}

/* The rules that hold for a band list on its own: finite, 0 <= lo < hi, 1..DS_BANDS_MAX, no overlap. */
static ds_status check_list(const ds_bands *bands, ds_error *err)
{
    if (bands->n == 0 || bands->n > DS_BANDS_MAX) {
        return ds_error_set(err, DS_EINVAL, "bands", (double)bands->n, "bands: %zu bands given, must be 1..%d",
                            bands->n, DS_BANDS_MAX);
    }
    char txt[80];
    for (size_t b = 0; b < bands->n; b++) {
        const ds_band *x = &bands->band[b];
        ds_bandrms_format_band(x, txt, sizeof txt);
        if (!isfinite(x->lo_hz) || !isfinite(x->hi_hz) || !(x->lo_hz >= 0.0)) {
            return ds_error_set(err, DS_EINVAL, "bands", x->lo_hz,
                                "bands: band %s Hz: edges must be finite with 0 <= lo", txt);
        }
        if (!(x->hi_hz > x->lo_hz)) {
            return ds_error_set(err, DS_EINVAL, "bands", x->hi_hz, "bands: band %s Hz is empty: needs lo < hi", txt);
        }
    }
    for (size_t b = 0; b < bands->n; b++) {
        for (size_t c = b + 1; c < bands->n; c++) {
            const ds_band *x = &bands->band[b], *y = &bands->band[c];
            double lo = fmax(x->lo_hz, y->lo_hz), hi = fmin(x->hi_hz, y->hi_hz);
            if (lo < hi) {
                char txt2[80];
                ds_bandrms_format_band(x, txt, sizeof txt);
                ds_bandrms_format_band(y, txt2, sizeof txt2);
                return ds_error_set(err, DS_EINVAL, "bands", lo,
                                    "bands: %s and %s Hz overlap on [%g, %g) Hz: bands may touch, not overlap", txt,
                                    txt2, lo, hi);
            }
        }
    }
    return DS_OK;
}

static const char *skip_space(const char *p)
{
    while (*p != '\0' && isspace((unsigned char)*p)) {
        p++;
    }
    return p;
}

ds_status ds_bandrms_parse(const char *text, ds_bands *bands, ds_error *err)
{
    if (text == NULL) {
        return ds_error_set(err, DS_EPARSE, "bands", NAN, "bands: no text given; expected LO:HI[,LO:HI...] in Hz");
    }
    ds_bands out;
    memset(&out, 0, sizeof out);
    const char *p = text;
    for (;;) {
        if (out.n == DS_BANDS_MAX) {
            return ds_error_set(err, DS_EINVAL, "bands", (double)(out.n + 1), "bands = '%s': more than %d bands", text,
                                DS_BANDS_MAX);
        }
        char *end;
        double lo = strtod(p, &end);
        if (end == p) {
            return ds_error_set(err, DS_EPARSE, "bands", NAN,
                                "bands = '%s': expected a number at '%s' (format LO:HI[,LO:HI...] in Hz)", text, p);
        }
        p = skip_space(end);
        if (*p != ':') {
            return ds_error_set(err, DS_EPARSE, "bands", lo,
                                "bands = '%s': expected ':' after %g (format LO:HI[,LO:HI...] in Hz)", text, lo);
        }
        p++;
        double hi = strtod(p, &end);
        if (end == p) {
            return ds_error_set(err, DS_EPARSE, "bands", NAN,
                                "bands = '%s': expected a number at '%s' (format LO:HI[,LO:HI...] in Hz)", text, p);
        }
        out.band[out.n].lo_hz = lo;
        out.band[out.n].hi_hz = hi;
        out.n++;
        p = skip_space(end);
        if (*p == '\0') {
            break;
        }
        if (*p != ',') {
            return ds_error_set(err, DS_EPARSE, "bands", hi,
                                "bands = '%s': expected ',' or the end after %g (format LO:HI[,LO:HI...] in Hz)", text,
                                hi);
        }
        p++;
    }
    ds_status st = check_list(&out, err);
    if (st != DS_OK) {
        return st;
    }
    *bands = out;
    return DS_OK;
}

ds_status ds_bandrms_check(const ds_bands *bands, double nyquist_hz, double f0_hz, double f1_hz, ds_error *err)
{
    ds_status st = check_list(bands, err);
    if (st != DS_OK) {
        return st;
    }
    char txt[80];
    for (size_t b = 0; b < bands->n; b++) {
        const ds_band *x = &bands->band[b];
        ds_bandrms_format_band(x, txt, sizeof txt);
        if (x->hi_hz > nyquist_hz) {
            return ds_error_set(err, DS_EINVAL, "bands", x->hi_hz,
                                "bands: band %s Hz reaches above the Nyquist frequency %g Hz (rate/2)", txt,
                                nyquist_hz);
        }
        if (!(x->lo_hz < f1_hz && x->hi_hz > f0_hz)) {
            return ds_error_set(err, DS_EINVAL, "bands", x->lo_hz < f1_hz ? x->hi_hz : x->lo_hz,
                                "bands: band %s Hz lies outside the sweep %g..%g Hz: every band must meet it", txt,
                                f0_hz, f1_hz);
        }
    }
    return DS_OK;
}

/* Sweep frequency of sample i (t = i / rate), NaN outside the sweep. */
static double sample_frequency(const ds_road *road, double rate, size_t i)
{
    return ds_road_frequency(road, (double)i / rate);
}

/* First index i in [a, b) with pred(i) true, for a predicate false..false true..true over [a, b); b if none. */
static size_t first_at_or_above(const ds_road *road, double rate, size_t a, size_t b, double f_hz)
{
    while (a < b) {
        size_t m = a + (b - a) / 2;
        if (sample_frequency(road, rate, m) >= f_hz) {
            b = m;
        } else {
            a = m + 1;
        }
    }
    return a;
}

/* The sweep frequency rises monotonically over 0..T (both laws have f0 < f1), so each band's samples are
 * one contiguous run [*i0, *i1): found by bisection on the samples themselves, which makes the selection
 * exactly "lo <= ds_road_frequency(road, i / rate) < hi" without evaluating every sample. Samples of the
 * sweep are i = 0 .. n_sweep - 1 (the frequency is defined there), the tail beyond belongs to no band. */
static size_t sweep_samples(const ds_road *road, double rate, size_t n)
{
    size_t a = 0, b = n;
    while (a < b) {
        size_t m = a + (b - a) / 2;
        if (isnan(sample_frequency(road, rate, m))) {
            b = m;
        } else {
            a = m + 1;
        }
    }
    return a;
}

static void band_range(const ds_road *road, double rate, size_t n_sweep, const ds_band *band, size_t *i0, size_t *i1)
{
    *i0 = first_at_or_above(road, rate, 0, n_sweep, band->lo_hz);
    *i1 = first_at_or_above(road, rate, *i0, n_sweep, band->hi_hz);
}

static ds_status check_run(const ds_road *road, double rate, const ds_bands *bands, size_t n_bands, ds_error *err)
{
    if (road == NULL || road->kind != DS_ROAD_SWEEP) {
        return ds_error_set(err, DS_EINVAL, "road", NAN,
                            "road: band analysis needs a sweep input (the band of a sample is its sweep frequency)");
    }
    if (!(rate > 0.0) || !isfinite(rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", rate, "rate = %g Hz: must be finite and > 0", rate);
    }
    if (n_bands != bands->n) {
        return ds_error_set(err, DS_EBADLEN, "n_bands", (double)n_bands,
                            "output array of %zu bands: the band list has %zu", n_bands, bands->n);
    }
    return DS_OK;
}

ds_status ds_bandrms_time(const ds_road *road, double rate, const double x[], size_t n, const ds_bands *bands,
                          double rms[], size_t n_bands, ds_error *err)
{
    ds_status st = check_run(road, rate, bands, n_bands, err);
    if (st != DS_OK) {
        return st;
    }
    size_t n_sweep = sweep_samples(road, rate, n);
    for (size_t b = 0; b < n_bands; b++) {
        size_t i0, i1;
        band_range(road, rate, n_sweep, &bands->band[b], &i0, &i1);
        double ss = 0.0;
        for (size_t i = i0; i < i1; i++) {
            ss += x[i] * x[i];
        }
        rms[b] = i1 > i0 ? sqrt(ss / (double)(i1 - i0)) : NAN;
    }
    return DS_OK;
}

ds_status ds_bandrms_spectral(const double f_hz[], const double mag[], size_t n_bins, const ds_bands *bands,
                              double rms[], size_t n_bands, ds_error *err)
{
    if (n_bands != bands->n) {
        return ds_error_set(err, DS_EBADLEN, "n_bands", (double)n_bands,
                            "output array of %zu bands: the band list has %zu", n_bands, bands->n);
    }
    for (size_t b = 0; b < n_bands; b++) {
        double ss = 0.0;
        size_t count = 0;
        for (size_t k = 0; k < n_bins; k++) {
            if (f_hz[k] >= bands->band[b].lo_hz && f_hz[k] < bands->band[b].hi_hz) {
                ss += mag[k] * mag[k]; /* a NaN bin makes the band NaN, as documented */
                count++;
            }
        }
        rms[b] = count > 0 ? sqrt(ss / (double)count) : NAN;
    }
    return DS_OK;
}

ds_status ds_bandrms_peaks(const double f_hz[], const double mag[], size_t n_bins, const ds_bands *bands,
                           ds_band_peak peaks[], size_t n_bands, ds_error *err)
{
    if (n_bands != bands->n) {
        return ds_error_set(err, DS_EBADLEN, "n_bands", (double)n_bands,
                            "output array of %zu bands: the band list has %zu", n_bands, bands->n);
    }
    for (size_t b = 0; b < n_bands; b++) {
        ds_band_peak p = {NAN, NAN};
        for (size_t k = 0; k < n_bins; k++) {
            if (f_hz[k] >= bands->band[b].lo_hz && f_hz[k] < bands->band[b].hi_hz && !isnan(mag[k]) &&
                (isnan(p.mag) || mag[k] > p.mag)) {
                p.mag = mag[k];
                p.f_hz = f_hz[k];
            }
        }
        peaks[b] = p;
    }
    return DS_OK;
}

/* Region of a recorded damper velocity: ds_damper_region's rule (a knee belongs to the piece above it:
 * HS rebound from v >= Kr, HS compression for v < Kc), the same rule the knee crossings use below. */
static ds_region classify(const ds_damper *d, double v)
{
    return ds_damper_region(d, v);
}

static ds_status check_velocity(const double v[], size_t n, ds_error *err)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            return ds_error_set(err, DS_EINVAL, "velocity", v[i],
                                "damper velocity sample %zu = %g m/s: every sample must be finite", i, v[i]);
        }
    }
    return DS_OK;
}

ds_status ds_bandrms_regions(const ds_road *road, double rate, const double v[], size_t n, const ds_damper *d,
                             const ds_bands *bands, ds_band_regions regions[], size_t n_bands, ds_error *err)
{
    ds_status st = check_run(road, rate, bands, n_bands, err);
    if (st == DS_OK) {
        st = check_velocity(v, n, err);
    }
    if (st != DS_OK) {
        return st;
    }
    size_t n_sweep = sweep_samples(road, rate, n);
    for (size_t b = 0; b < n_bands; b++) {
        size_t i0, i1;
        band_range(road, rate, n_sweep, &bands->band[b], &i0, &i1);
        size_t count[DS_REGION_COUNT] = {0};
        for (size_t i = i0; i < i1; i++) {
            count[classify(d, v[i])]++;
        }
        regions[b].samples = i1 - i0;
        for (size_t r = 0; r < DS_REGION_COUNT; r++) {
            regions[b].fraction[r] = i1 > i0 ? (double)count[r] / (double)(i1 - i0) : NAN;
        }
    }
    return DS_OK;
}

const char *ds_knee_side_name(ds_knee_side side)
{
    return side == DS_KNEE_COMPRESSION ? "compression" : "rebound";
}

ds_status ds_bandrms_knee_crossings(const ds_road *road, double rate, const double v[], size_t n, const ds_damper *d,
                                    ds_knee_crossing out[], size_t cap, size_t *count, double *t_leave_ls,
                                    ds_error *err)
{
    if (!(rate > 0.0) || !isfinite(rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", rate, "rate = %g Hz: must be finite and > 0", rate);
    }
    ds_status st = check_velocity(v, n, err);
    if (st != DS_OK) {
        return st;
    }
    int is_sweep = road != NULL && road->kind == DS_ROAD_SWEEP;
    double kr = d->knee_rebound, kc = d->knee_compression;
    int has_r = isfinite(kr), has_c = isfinite(kc);
    size_t total = 0;
    double t_leave = NAN;
    if (n > 0 && classify(d, v[0]) != DS_REGION_LS_REBOUND && classify(d, v[0]) != DS_REGION_LS_COMPRESSION) {
        t_leave = 0.0;
    }
    for (size_t i = 0; i + 1 < n; i++) {
        ds_knee_crossing c[2] = {{0}};
        size_t m = 0;
        /* The instant is where the straight line through the two samples meets the knee velocity. */
        if (has_r && ((v[i] >= kr) != (v[i + 1] >= kr))) {
            double frac = (kr - v[i]) / (v[i + 1] - v[i]);
            c[m].t = ((double)i + frac) / rate;
            c[m].side = DS_KNEE_REBOUND;
            c[m].entering = v[i + 1] >= kr;
            m++;
        }
        if (has_c && ((v[i] < kc) != (v[i + 1] < kc))) {
            double frac = (kc - v[i]) / (v[i + 1] - v[i]);
            c[m].t = ((double)i + frac) / rate;
            c[m].side = DS_KNEE_COMPRESSION;
            c[m].entering = v[i + 1] < kc;
            m++;
        }
        if (m == 2 && c[1].t < c[0].t) {
            ds_knee_crossing tmp = c[0];
            c[0] = c[1];
            c[1] = tmp;
        }
        for (size_t j = 0; j < m; j++) {
            c[j].f_hz = is_sweep ? ds_road_frequency(road, c[j].t) : NAN;
            if (isnan(t_leave) && c[j].entering) {
                t_leave = c[j].t;
            }
            if (total < cap) {
                out[total] = c[j];
            }
            total++;
        }
    }
    if (count != NULL) {
        *count = total;
    }
    if (t_leave_ls != NULL) {
        *t_leave_ls = t_leave;
    }
    return DS_OK;
}
