/* metrics.h: the response catalogue: one name per number a run can give ("body.overshoot_pct",
 * "wheel_displacement.time_rms@8:15"), parsed and checked against a model and a load case, then
 * evaluated on a simulation. The DoE (doe.h) and the damper comparison (compare.h) are built on it.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_METRICS_H
#define DAMPSPEC_METRICS_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>
#include <dampspec/stepinfo.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Grammar of a metric name: CHANNEL.KEY[@LO:HI]  (LO, HI in Hz, 0 <= LO < HI).
 *
 * Step metrics (road must be a step; from ds_step_metrics_compute, stepinfo.h):
 *   CHANNEL is a coordinate of the model (quarter2: "body", "wheel"; quarter1: "body";
 *   half-roll: "bounce", "roll", "left_wheel", "right_wheel"; half-pitch: "bounce", "pitch",
 *   "front_wheel", "rear_wheel") with KEY one of
 *     final peak peak_time overshoot_pct undershoot_pct rise_time settling_time
 *     peak_acceleration peak_acceleration_time peak_jerk rms_acceleration
 *   or a damper mount (quarter cars: "damper"; half cars "left_damper", "front_damper", ...) with KEY
 *     travel_min travel_max velocity_min velocity_max force_min force_max
 * Sweep band metrics (road must be a sweep; need a band):
 *   CHANNEL is a recorded channel (sim.h), e.g. "body_acceleration", "wheel_displacement", "roll";
 *   KEY time_rms      RMS of the channel over the samples whose instantaneous sweep frequency lies
 *                     in [LO, HI) (bandrms.h time_rms)
 *       spectral_rms  RMS of the swept-sine estimate |H(f)| of the channel against the road over the
 *                     estimate's bins in [LO, HI) (bandrms.h spectral_rms)
 *       peak          max |H(f)| over the band's bins;  peak_hz  its frequency [Hz]
 * Record metrics (any road; no band):
 *   CHANNEL a recorded channel; KEY rms (over the whole record) or max_abs (largest |value|).
 * Ride metrics (ride.h; over the record after a random road's fade-in; ride.* on any road but a step):
 *   ride.aw, ride.vdv, ride.mtvv, ride.crest  ISO 2631-1 Wk comfort of the body (bounce) acceleration
 *   tyre.dlc, tyre.min_load                   dynamic load coefficient (largest over the wheels) and the
 *                                             smallest total tyre load [N] (static load from gravity)
 *   tyre.lift_offs, tyre.lift_off_share       lift-offs over all wheels and the largest share of the window
 *                                             a wheel spends in flight (ds_sim_options.lift_off; else 0)
 *   travel.rms, travel.min, travel.max        suspension travel RMS [m] (largest over the mounts) and its
 *                                             extremes over all mounts [m] (compare them with the stop gaps)
 *   stops.contacts, stops.time                bump and rebound stop contacts over all mounts and the time
 *                                             spent on them [s] (0 without stops)
 *
 * "Best" (used by compare.h): DS_BEST_LOWER for every RMS, peak, overshoot, undershoot, settling
 * time, acceleration, jerk, travel, damper velocity and force (the smallest |value| is best: a calmer
 * body, a wheel that follows the road, less travel); DS_BEST_NONE for final, peak_time, rise_time,
 * peak_acceleration_time and peak_hz, which are trade-offs or positions, not goods. */

#define DS_METRIC_NAME_MAX 96 /* longest metric name, with the terminating NUL */
#define DS_METRICS_MAX 512    /* most metrics one evaluation takes */

typedef enum ds_metric_source {
    DS_METRIC_STEP,   /* a step-metrics key of a coordinate or a mount */
    DS_METRIC_SWEEP,  /* a band metric of a sweep run */
    DS_METRIC_RECORD, /* a whole-record statistic of a channel */
    DS_METRIC_RIDE    /* a ride figure (ride.h): ride.*, tyre.*, travel.rms|min|max, stops.* */
} ds_metric_source;

typedef enum ds_metric_best {
    DS_BEST_NONE,  /* no value is better than another */
    DS_BEST_LOWER  /* the smallest magnitude |value| is best */
} ds_metric_best;

/* A parsed metric: a plain value. */
typedef struct ds_metric {
    char name[DS_METRIC_NAME_MAX]; /* canonical text, e.g. "wheel_displacement.time_rms@8:15" */
    ds_metric_source source;
    char channel[48];              /* coordinate, mount or channel name as in the grammar above */
    char key[32];                  /* metric key */
    int has_band;                  /* 1 for sweep band metrics */
    double lo_hz, hi_hz;           /* band [Hz] (NaN when has_band = 0) */
    ds_metric_best best;           /* what "best" means for this metric */
    char unit[16];                 /* unit of the value: "m", "m/s^2", "%", "s", "Hz", "N", "" ... */
} ds_metric;

/* Parse text (grammar above) for model on road and check that it exists there: the channel belongs to
 * the model, the key to the source, the band is inside [0, +inf) with LO < HI and overlaps the sweep's
 * [f0, f1], and the source fits the road kind (step metrics need a step, band metrics a sweep).
 * DS_EINVAL names the text and says what is accepted ("unknown channel 'bdy' for quarter2: body,
 * wheel, damper"); DS_EPARSE for text that does not follow the grammar. *m untouched on failure. */
DS_API ds_status ds_metric_parse(const char *text, const ds_model *model, const ds_road *road, ds_metric *m,
                                 ds_error *err);

/* The metric in words, e.g. "wheel displacement time RMS in 8-15 Hz", "body overshoot".
 * Writes at most len bytes (NUL-terminated when len > 0); returns the length it needs. */
DS_API size_t ds_metric_describe(const ds_metric *m, char *buf, size_t len);

/* The default bands of the thesis: 0-1, 1-3, 3-8, 8-15 Hz. Writes lo_hz[i], hi_hz[i] for i < 4
 * (arrays of at least 4), returns 4. */
DS_API size_t ds_metrics_default_bands(double lo_hz[], double hi_hz[]);

/* The thesis's default response set for a model and road (the DoE default):
 * sweep: displacement and acceleration of every coordinate (quarter2: body_displacement,
 *        body_acceleration, wheel_displacement, wheel_acceleration; angles use "roll" and
 *        "roll_acceleration"), time_rms in each default band that overlaps the sweep;
 * step:  every coordinate's peak, overshoot_pct, settling_time and peak_acceleration, except that a
 *        coordinate the step leaves at 0 at rest (static equilibrium K q = Kt y_end: roll under an
 *        in-phase step, bounce under an anti-phase one) gets only peak and peak_acceleration, since its
 *        overshoot and settling time are undefined;
 * profile: rms and max_abs of the same channels.
 * Writes at most cap metrics and returns how many there are in total. */
DS_API size_t ds_metrics_default(const ds_model *model, const ds_road *road, ds_metric out[], size_t cap);

/* Every metric of the catalogue for a model and road (the comparison's rows): step: every key of
 * every coordinate and mount; sweep: time_rms, spectral_rms, peak and peak_hz of the default set's
 * channels plus travel and tyre force in each default band overlapping the sweep; profile: rms and
 * max_abs of those channels. Writes at most cap, returns the total. */
DS_API size_t ds_metrics_all(const ds_model *model, const ds_road *road, ds_metric out[], size_t cap);

/* Why metric m can be undefined (NaN) in a run of model on road, in words for a reading, e.g.
 * "did not settle" (settling_time), "did not rise to 90 % of its final value" (rise_time), "its final
 * value is 0 for this load case" (overshoot, undershoot, rise or settling of a coordinate the step leaves
 * at 0). Writes at most len bytes (NUL-terminated when len > 0); returns the length it needs. */
DS_API size_t ds_metric_undefined_reason(const ds_metric *m, const ds_model *model, const ds_road *road, char *buf,
                                         size_t len);

/* Ring-out of a sweep run (the rule of `dampspec sweep`): the record lasts the sweep's T plus
 * DS_METRICS_RING_OUT_TIME_CONSTANTS time constants 1/|Re p| of the slowest decaying mode of model with
 * dampers linearised as ds_modes_compute does (e^-30 ~ 1e-13 of the response is left), rounded up to
 * whole seconds and at least DS_METRICS_RING_OUT_MIN_S; DS_METRICS_RING_OUT_FALLBACK_S when no mode decays
 * (an undamped car). */
#define DS_METRICS_RING_OUT_TIME_CONSTANTS 30.0
#define DS_METRICS_RING_OUT_MIN_S 2.0      /* [s] */
#define DS_METRICS_RING_OUT_FALLBACK_S 10.0 /* [s] */

/* Record length [s] a sweep run of model with dampers[0..n_dampers) on road needs so its response has
 * rung out: *duration (OUT) = road->sweep_time + the tail above. Statuses: DS_EINVAL for a NULL argument
 * or a road that is not a sweep; those of ds_modes_compute (DS_ENOMEM, DS_ENUMERIC, DS_EBADLEN), never
 * hidden behind a default length. *duration is untouched on failure. */
DS_API ds_status ds_metrics_sweep_record(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                         const ds_road *road, double *duration, ds_error *err);

/* ds_metrics_sweep_record's length, or NaN when it fails (use the status form where a failure must be
 * reported). */
DS_API double ds_metrics_sweep_duration(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                        const ds_road *road);

/* ds_sim_options.duration value asking ds_metrics_evaluate (and so ds_doe_simulate and the comparison)
 * to record each sweep run for ds_metrics_sweep_duration of its own dampers. Only for sweeps: any other
 * road with duration 0 is refused by the simulator (DS_EINVAL naming "duration"). */
#define DS_METRICS_DURATION_AUTO 0.0

/* Values of n metrics from a finished run ch of model with dampers[] on road (the run the metrics were
 * parsed for). values[i] is written for every i < n (NaN where the quantity is undefined, e.g. the
 * overshoot of an angle with final value 0). n <= DS_METRICS_MAX. Thread-safe (no shared state; the
 * spectral estimate's FFTW planning is serialised inside spectral.c).
 * DS_EINVAL when a metric does not fit the run (channel missing, wrong road kind), DS_ENOMEM, and the
 * statuses of the step-metric and band-RMS analyses. values untouched on failure. */
DS_API ds_status ds_metrics_from_channels(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                          const ds_road *road, const ds_channels *ch, const ds_metric m[],
                                          size_t n, double values[], ds_error *err);

/* The value of step metric m (source DS_METRIC_STEP) in the step metrics sm of a run of model; *found = 0
 * (and NaN) when sm has no such coordinate or mount. */
DS_API double ds_metric_step_value(const ds_step_metrics *sm, const ds_model *model, const ds_metric *m,
                                   int *found);

/* 1 when every metric of m[0..n) can be computed on a streamed run (ds_metrics_evaluate_streamed): step
 * metrics, record rms / max_abs, and sweep time_rms whose bands are equal or disjoint (at most
 * DS_BANDS_MAX of them); 0 when one needs the stored record (the swept-sine estimate, ride metrics). */
DS_API int ds_metrics_streamable(const ds_metric m[], size_t n);

/* ds_metrics_evaluate without storing a channel: the run's samples go to a stream (stream.h) that keeps
 * the step metrics (step_live), the record statistics and the band sums as it goes. The same values as
 * ds_metrics_evaluate, bit for bit. DS_EINVAL when ds_metrics_streamable(m, n) is 0 or a metric does not
 * fit the road; the statuses of ds_sim_alloc, the stream and the step metrics (DS_ENUMERIC when the last
 * road sample is not the final height predicted before the run: call ds_metrics_evaluate then). */
DS_API ds_status ds_metrics_evaluate_streamed(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                              const ds_road *road, const ds_sim_options *opt, const ds_metric m[],
                                              size_t n, double values[], ds_error *err);

/* Simulate (ds_simulate, sim.h) and evaluate: the values of n metrics for model with dampers[] on road
 * with options opt; a sweep with opt->duration == DS_METRICS_DURATION_AUTO is recorded for
 * ds_metrics_sweep_duration. Same contract as ds_metrics_from_channels plus every status of ds_simulate. */
DS_API ds_status ds_metrics_evaluate(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                     const ds_road *road, const ds_sim_options *opt, const ds_metric m[],
                                     size_t n, double values[], ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
