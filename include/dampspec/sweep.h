/* sweep.h: one sine-sweep run judged per frequency sector (thesis sections 3.3 and 4.3) in one call:
 * simulate the car from rest, estimate each chosen channel against the road under the first wheel
 * (swept-sine or Welch, spectral.h, with the run's road jumps and impulses), then per band the time RMS,
 * its split into band mean and mean-removed RMS, the spectral RMS and peak of |H| (bandrms.h), and per
 * damper mount the region occupancy, the knee crossings and when the damper first leaves its low-speed
 * region. `dampspec sweep` and the report's sectors section both call it, so their numbers agree.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SWEEP_H
#define DAMPSPEC_SWEEP_H

#include <stddef.h>

#include <dampspec/bandrms.h>
#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/spectral.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_sweep_options {
    /* Estimator, nfft, overlap, window, detrend (spectral.h). rate, fmin_hz and fmax_hz are ignored: the
     * call takes them from the run (rate) and the road (f0_hz, and f1_hz capped at rate / 2). */
    ds_spectral_options spectral;
    ds_bands bands; /* the sectors, checked against the run by ds_bandrms_check */
    /* The channels to estimate and judge, in this order. NULL: every displacement, acceleration, travel and
     * tyre-force channel the run records (not the road, velocities, jerk or damper channels). */
    const char *const *channels;
    size_t n_channels;
    int skip_absent;      /* 1: a named channel the run does not record is left out; 0: DS_EINVAL "channels" */
    size_t max_crossings; /* knee crossings listed per mount (the count is always exact); 0 lists none */
} ds_sweep_options;

/* Defaults: ds_spectral_options_default, the thesis's bands (ds_bandrms_default_bands), every estimate
 * channel, skip_absent 0, max_crossings 0. */
DS_API void ds_sweep_options_default(ds_sweep_options *opt);

/* One estimated channel. Arrays on the result's bins; band arrays [bands.n]. */
typedef struct ds_sweep_channel {
    const char *name, *unit;        /* the run's channel name and unit (owned by the run) */
    double *mag;                    /* |H(f)| against the road height [channel unit / m] */
    double *phase_deg;              /* phase of H [deg], wrapped to (-180, 180] */
    double *coherence;              /* Welch's magnitude-squared coherence [-]; NaN for the swept-sine estimate */
    double time_rms[DS_BANDS_MAX];  /* RMS about zero of the samples in the band [unit] */
    double band_mean[DS_BANDS_MAX]; /* mean of those samples (an asymmetric damper's jacking) [unit] */
    double mean_removed_rms[DS_BANDS_MAX]; /* RMS about that mean: time_rms^2 = mean^2 + this^2 [unit] */
    double spectral_rms[DS_BANDS_MAX];     /* sqrt(mean |H|^2) over the band's bins [unit / m] */
    ds_band_peak peak[DS_BANDS_MAX];       /* largest |H| on a bin of the band and its frequency */
} ds_sweep_channel;

/* One damper mount ("" for quarter cars; "left"/"right" or "front"/"rear" for half cars). */
typedef struct ds_sweep_mount {
    const char *name;                      /* owned by the model */
    ds_band_regions regions[DS_BANDS_MAX]; /* share of each band's samples in each damper region */
    size_t n_crossings;                    /* every knee crossing of the run */
    size_t n_listed;                       /* min(n_crossings, max_crossings) */
    ds_knee_crossing *crossings;           /* the first n_listed of them (NULL when none are listed) */
    double t_leave;                        /* first instant out of the low-speed region [s], NaN if never */
    double f_leave_hz;                     /* the sweep's frequency at t_leave [Hz], NaN if never */
} ds_sweep_mount;

typedef struct ds_sweep_result {
    ds_channels *run;             /* the simulated run (owned: freed with the result) */
    char input[64];               /* the estimate's input channel: "road" or "<wheel>_road" */
    ds_spectral_options spectral; /* the estimate's options as used (rate, fmin_hz, fmax_hz filled in) */
    ds_bands bands;               /* the sectors judged */
    size_t n_bins;
    double *f_hz; /* the estimate's frequencies [Hz], f0_hz..min(f1_hz, rate/2) */
    size_t n_est;
    ds_sweep_channel est[DS_MAX_CHANNELS];
    size_t n_mounts;
    ds_sweep_mount mount[DS_MAX_MOUNTS];
    /* Largest |x| over the record's last second divided by the largest |x| over the record, x the first
     * estimated channel: the swept-sine estimate assumes the response has rung out (say so above 1e-4). */
    double ringout_ratio;
} ds_sweep_result;

/* Run the sweep and judge it. road must be a sweep (DS_EINVAL "road"); dampers one per mount of m
 * (n_dampers == m->n_mounts, DS_EBADLEN otherwise). sim->duration DS_METRICS_DURATION_AUTO (0) records
 * the sweep plus its ring-out (ds_metrics_sweep_duration, metrics.h). The bands are checked first (ds_bandrms_check,
 * param "bands"), then the spectral options on the record length sim implies (params of
 * ds_spectral_alloc: "nfft", "overlap", "window", ...), before the run is paid for; then ds_simulate's
 * errors. On success *out is a new result to free with ds_sweep_result_free; on failure *out is NULL.
 * Reentrant: no global state; FFTW planning is serialised inside spectral.h. */
DS_API ds_status ds_sweep_run(const ds_model *m, const ds_damper dampers[], size_t n_dampers, const ds_road *road,
                              const ds_sim_options *sim, const ds_sweep_options *opt, ds_sweep_result **out,
                              ds_error *err);

/* The estimated channel of that name, or NULL. */
DS_API const ds_sweep_channel *ds_sweep_find(const ds_sweep_result *r, const char *name);

/* Frees r and everything it owns (the run included); NULL is a no-op. */
DS_API void ds_sweep_result_free(ds_sweep_result *r);

#ifdef __cplusplus
}
#endif

#endif
