/* bandrms.h: judging a sweep run per frequency sector (thesis sections 3.3 and 4.3: 0-1, 1-3, 3-8,
 * 8-15 Hz): band RMS of a time signal over the part of the sweep whose instantaneous frequency lies in
 * the band, band RMS of an estimated |H(f)|, peaks per band, damper-region occupancy per band (thesis
 * Figs. 4.12-4.13) and the knee-crossing instants of the damper velocity.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_BANDRMS_H
#define DAMPSPEC_BANDRMS_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/road.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_BANDS_MAX 16 /* most frequency sectors in one analysis */

/* One frequency sector, the half-open interval [lo_hz, hi_hz). */
typedef struct ds_band {
    double lo_hz; /* [Hz], >= 0 */
    double hi_hz; /* [Hz], > lo_hz */
} ds_band;

/* A list of sectors, a plain value. Bands must not overlap (touching ends is fine); any order. */
typedef struct ds_bands {
    size_t n; /* 1..DS_BANDS_MAX */
    ds_band band[DS_BANDS_MAX];
} ds_bands;

/* The thesis's sectors 0:1, 1:3, 3:8, 8:15 Hz. */
DS_API void ds_bandrms_default_bands(ds_bands *bands);

/* Parse "LO:HI[,LO:HI...]" in Hz, e.g. "0:1,1:3,3:8,8:15" (no spaces needed; spaces around numbers
 * are accepted). Checks each band is finite, 0 <= lo < hi, at most DS_BANDS_MAX, no two overlap.
 * DS_EPARSE (param "bands") for text that is not that grammar; DS_EINVAL (param "bands", value the
 * offending edge) for an empty, negative or overlapping band. *bands untouched on failure. */
DS_API ds_status ds_bandrms_parse(const char *text, ds_bands *bands, ds_error *err);

/* Check bands against a run: the rules of ds_bandrms_parse, plus every hi_hz <= nyquist_hz (rate / 2)
 * and every band meets the sweep range (lo_hz < f1_hz and hi_hz > f0_hz); pass f0_hz = 0, f1_hz = +inf
 * to skip the sweep test. DS_EINVAL (param "bands", value the offending edge) with a message naming the
 * band and the accepted range. */
DS_API ds_status ds_bandrms_check(const ds_bands *bands, double nyquist_hz, double f0_hz, double f1_hz, ds_error *err);

/* "lo:hi" with the shortest exact numbers, e.g. "0:1", "2.5:8"; returns the length snprintf would. */
DS_API size_t ds_bandrms_format_band(const ds_band *band, char *buf, size_t len);

/* time_rms: OUT rms[b] = sqrt(mean of x[i]^2 over the samples i whose instantaneous sweep frequency
 * ds_road_frequency(road, i / rate) lies in [lo_hz, hi_hz)), x sampled at t_i = i / rate [s] from 0
 * (a channel of ds_simulate). Samples after the sweep (ring-out tail) belong to no band. NaN for a band
 * that holds no sample. The RMS is about zero, not about the band mean (a response from rest).
 * DS_EINVAL naming "road" if road is not a sweep, "rate" if rate <= 0; DS_EBADLEN if n_bands != bands->n.
 * rms untouched on failure. */
DS_API ds_status ds_bandrms_time(const ds_road *road, double rate, const double x[], size_t n, const ds_bands *bands,
                                 double rms[], size_t n_bands, ds_error *err);

/* spectral_rms: OUT rms[b] = sqrt((1/K) sum_k mag[k]^2) over the K estimate bins k with
 * lo_hz <= f_hz[k] < hi_hz (the RMS of |H| over the band's frequency points, equally weighted, i.e. a
 * linear-frequency average for equally spaced FFT bins). NaN if K = 0, or if any mag in the band is NaN.
 * Units: those of mag. DS_EBADLEN if n_bands != bands->n. */
DS_API ds_status ds_bandrms_spectral(const double f_hz[], const double mag[], size_t n_bins, const ds_bands *bands,
                                     double rms[], size_t n_bands, ds_error *err);

/* The largest mag in a band and where (the bin itself, no interpolation between bins). */
typedef struct ds_band_peak {
    double mag;  /* max mag[k] over the band's bins; NaN if the band holds no bin */
    double f_hz; /* f_hz[k] of that bin [Hz]; NaN if none */
} ds_band_peak;

/* OUT peaks[b] for every band, over the bins lo_hz <= f_hz[k] < hi_hz (NaN bins skipped).
 * DS_EBADLEN if n_bands != bands->n. */
DS_API ds_status ds_bandrms_peaks(const double f_hz[], const double mag[], size_t n_bins, const ds_bands *bands,
                                  ds_band_peak peaks[], size_t n_bands, ds_error *err);

/* Damper-region occupancy of one band. */
typedef struct ds_band_regions {
    size_t samples;                   /* samples whose sweep frequency lies in the band */
    double fraction[DS_REGION_COUNT]; /* share of those samples in each ds_region (index by ds_region);
                                         the four add to 1; all NaN if samples == 0 */
} ds_band_regions;

/* OUT regions[b]: for the samples of each band (selected as in ds_bandrms_time), the fraction whose damper
 * velocity v[i] [m/s] (the damper_velocity channel) lies in each region of damper d, with the same rule
 * as the knee crossings below: rebound v >= 0 (HS rebound v >= knee_rebound), compression v < 0
 * (HS compression v < knee_compression), so occupancy and crossings always agree.
 * Errors as ds_bandrms_time, plus DS_EINVAL naming "velocity" for a non-finite sample. */
DS_API ds_status ds_bandrms_regions(const ds_road *road, double rate, const double v[], size_t n, const ds_damper *d,
                                    const ds_bands *bands, ds_band_regions regions[], size_t n_bands, ds_error *err);

typedef enum ds_knee_side {
    DS_KNEE_REBOUND,    /* the rebound knee, v = knee_rebound > 0 */
    DS_KNEE_COMPRESSION /* the compression knee, v = knee_compression < 0 */
} ds_knee_side;

/* One crossing of a knee velocity by the recorded damper velocity. */
typedef struct ds_knee_crossing {
    double t;          /* instant [s], linear interpolation between the two samples around the crossing */
    double f_hz;       /* sweep frequency at t [Hz] (ds_road_frequency; NaN in the ring-out tail) */
    ds_knee_side side; /* which knee was crossed */
    int entering;      /* 1: low speed -> high speed (|v| rises past the knee), 0: back to low speed */
} ds_knee_crossing;

/* "rebound", "compression". */
DS_API const char *ds_knee_side_name(ds_knee_side side);

/* Knee crossings of v[0..n) sampled at t_i = i / rate against d's knee_rebound (Kr > 0) and
 * knee_compression (Kc < 0); a curve without knees (linear, asymmetric) has none. A sample is high-speed
 * rebound when v >= Kr and high-speed compression when v < Kc. A crossing of Kr lies between samples i and
 * i+1 when exactly one of them has v >= Kr, at t = (i + (Kr - v_i) / (v_{i+1} - v_i)) / rate; likewise Kc
 * (a sample jumping from beyond one knee to beyond the other gives two crossings, in time order).
 * OUT out[0..min(count, cap)) in increasing t; OUT *count the total number (may exceed cap; out may be
 * NULL when cap == 0). OUT *t_leave_ls (may be NULL): the first instant the damper leaves the low-speed
 * region: 0 if v[0] is already high speed, else the first entering crossing, NaN if it never leaves.
 * road may be a sweep (f_hz filled) or NULL (f_hz NaN). DS_EINVAL naming "rate" if rate <= 0, "velocity"
 * if a sample is not finite; outputs untouched on failure. */
DS_API ds_status ds_bandrms_knee_crossings(const ds_road *road, double rate, const double v[], size_t n,
                                           const ds_damper *d, ds_knee_crossing out[], size_t cap, size_t *count,
                                           double *t_leave_ls, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
