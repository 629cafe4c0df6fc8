/* stream.h: metrics of a simulation computed while it runs (issue 15), so that a run that needs only its
 * numbers never stores its channels: per channel the extremes (and when), the RMS and the mean; per damper
 * the share of samples in each region of its curve; and for a sweep, per frequency sector, each channel's
 * time RMS and mean and each damper's region occupancy, over the samples whose instantaneous sweep
 * frequency lies in the sector (the definitions of bandrms.h, sample for sample). Step metrics (stepinfo)
 * are accumulated too (step_live: the final values come from the road before the run, so the settling
 * time is the last sample outside the band so far), or computed from kept channels (keep_step); either
 * way call ds_stream_step_metrics at the end.
 * A ds_stream is the observer of ds_sim_run_observed (sim.h).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_STREAM_H
#define DAMPSPEC_STREAM_H

#include <stddef.h>

#include <dampspec/bandrms.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>
#include <dampspec/stepinfo.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_stream_options {
    const ds_bands *bands; /* sweep sectors to accumulate (NULL: none); needs a sweep road */
    int keep_step;         /* 1: keep the channels ds_step_metrics_compute reads, for ds_stream_step_metrics */
    int step_live;         /* 1: accumulate the step metrics while the run goes, storing nothing (needs a
                              step road and the model; the final values from the road's height at the last
                              sample, known before the run); ds_stream_step_metrics then gives the same
                              numbers as ds_step_metrics_compute on the stored run */
} ds_stream_options;

/* Per-channel summary over every sample seen. */
typedef struct ds_stream_stats {
    size_t n;           /* samples */
    double min, max;    /* extremes [channel unit] (the first sample of each when tied) */
    double t_min, t_max;/* when [s] */
    double rms;         /* sqrt(mean of x^2), summed in sample order (as ds_json_channel_summary) */
    double mean;
} ds_stream_stats;

typedef struct ds_stream ds_stream; /* opaque: accumulators sized for one simulation's channels */

/* Accumulators for the channels of sim (ds_sim_channel_count, names, units; copied) on road (copied;
 * used for the sweep's instantaneous frequency at t = i / rate, rate = the recording rate). With bands,
 * the road must be a sweep (DS_EINVAL naming "road") and the bands valid (ds_bandrms_check rules against
 * the Nyquist frequency, DS_EINVAL naming "bands"). The samples of each band are found once here, by
 * bisection on the monotone sweep frequency, so the per-sample cost is a few adds per channel.
 * keep_step allocates the kept channels for the whole run (DS_ENOMEM). NULL and err filled on failure. */
DS_API ds_stream *ds_stream_alloc(const ds_sim *sim, const ds_model *model, const ds_damper dampers[],
                                  size_t n_dampers, const ds_road *road, const ds_sim_options *opt,
                                  const ds_stream_options *sopt, ds_error *err);
DS_API void ds_stream_free(ds_stream *st);

/* The observer (a ds_sim_observer): user is the ds_stream. Returns 1 (stop) if more samples arrive than
 * the run was sized for or n_ch does not match; else 0. */
DS_API int ds_stream_observe(void *user, size_t i, const double row[], size_t n_ch);

/* alloc, ds_sim_run_observed, and nothing stored unless keep_step: the whole streaming run in one call. */
DS_API ds_status ds_stream_run(ds_stream *st, ds_sim *sim, ds_error *err);

/* Samples seen; channel count, names and units (as the simulator's). */
DS_API size_t ds_stream_samples(const ds_stream *st);
DS_API size_t ds_stream_channel_count(const ds_stream *st);
DS_API const char *ds_stream_channel_name(const ds_stream *st, size_t c);
DS_API const char *ds_stream_channel_unit(const ds_stream *st, size_t c);
/* Index of a channel by name, or (size_t)-1. */
DS_API size_t ds_stream_channel_index(const ds_stream *st, const char *name);

/* Summary of channel c (NaN fields when no sample was seen). DS_EINVAL for c out of range. */
DS_API ds_status ds_stream_channel(const ds_stream *st, size_t c, ds_stream_stats *out, ds_error *err);

/* Share of samples of region channel c ("damper_region", "<m>_damper_region") in region r; NaN for a
 * channel that is not a region channel or no samples. */
DS_API double ds_stream_region_share(const ds_stream *st, size_t c, ds_region r);

/* Band b of the options' bands: channel c's time RMS / mean over the band's samples (NaN for none; the
 * RMS equals ds_bandrms_time on the stored channel), the band's sample count, and for a region channel the
 * share of the band's samples in region r (ds_bandrms_regions). NaN / 0 for a bad index or no bands. */
DS_API double ds_stream_band_rms(const ds_stream *st, size_t c, size_t b);
DS_API double ds_stream_band_mean(const ds_stream *st, size_t c, size_t b);
DS_API size_t ds_stream_band_samples(const ds_stream *st, size_t b);
DS_API double ds_stream_band_region_share(const ds_stream *st, size_t c, size_t b, ds_region r);

/* Step metrics (ds_step_metrics_compute with the road's amplitude) from the channels kept (keep_step), or
 * the accumulated ones (step_live, without keep_step; model and amplitude are then those given at alloc):
 * DS_EINVAL naming "keep_step" if neither was asked, else the statuses of ds_step_metrics_compute or
 * DS_ENUMERIC when the last road sample is not the final height predicted before the run. */
DS_API ds_status ds_stream_step_metrics(const ds_stream *st, const ds_model *model, double amplitude,
                                        ds_step_metrics *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
