/* sim.h: time simulation of a model with its dampers on a road input, exact where the physics is
 * piecewise linear (docs/simulation.md): between breakpoints of every F-v curve the system is linear and is
 * advanced with its exact transition, with the road represented inside each step by a Hermite
 * polynomial of its closed-form height, rate and acceleration; a step that crosses a breakpoint is
 * split at the crossing instant, found on the region's closed-form (modal) solution.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SIM_H
#define DAMPSPEC_SIM_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/limits.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_MAX_CHANNELS 64

/* Recorded channels: n samples of n_ch named series, sample i at time i / rate.
 * Channel 0 is "time" [s]. Names and units are static strings. Free with ds_channels_free. */
typedef struct ds_channels {
    size_t n;                          /* samples per channel */
    size_t n_ch;                       /* number of channels */
    double rate;                       /* recording rate [Hz] */
    const char *name[DS_MAX_CHANNELS]; /* e.g. "body_displacement", "left_damper_force" */
    const char *unit[DS_MAX_CHANNELS]; /* e.g. "m", "m/s^2", "N", "rad", "" (region index) */
    double *data;                      /* n_ch * n values; channel c starts at data + c * n */
    ds_limit_event *events;            /* tyre contact and stop events of the run, in time order (NULL when
                                          none); owned, freed by ds_channels_free */
    size_t n_events;
} ds_channels;

/* Channel by name, NULL if the run has none of that name. */
DS_API const double *ds_channels_get(const ds_channels *ch, const char *name);
/* Index of a channel by name, or (size_t)-1. */
DS_API size_t ds_channels_index(const ds_channels *ch, const char *name);
DS_API void ds_channels_free(ds_channels *ch);

/* Channels per model (quarter cars; half cars prefix wheel/mount channels with "left_", "right_",
 * "front_", "rear_" and use "bounce_" and "roll"/"pitch" for the body):
 *   time, road, road_velocity, body_displacement, body_velocity, body_acceleration, body_jerk,
 *   wheel_displacement, wheel_velocity, wheel_acceleration, travel, damper_velocity, damper_force,
 *   damper_region (ds_region as a number), tyre_force.
 * half-roll body: bounce_displacement, bounce_velocity, bounce_acceleration, bounce_jerk, roll, roll_rate,
 *   roll_acceleration (half-pitch: pitch, pitch_rate, pitch_acceleration); per wheel <w>_road,
 *   <w>_road_velocity, <w>_wheel_displacement, <w>_wheel_velocity, <w>_wheel_acceleration, <w>_tyre_force;
 *   per mount <m>_travel, <m>_damper_velocity, <m>_damper_force, <m>_damper_region.
 * full: bounce_* as the half cars, pitch*, roll*, and per corner fl fr rl rr the wheel and mount channels. */

typedef struct ds_sim_options {
    double duration;      /* simulated time [s], > 0 */
    double rate;          /* recording rate [Hz], > 0 */
    unsigned substeps;    /* internal steps per recorded sample, >= 1 (1 is exact for piecewise-linear
                             curves; only the road representation depends on it) */
    unsigned input_order; /* road polynomial degree inside a step: 1, 3 or 5 (Hermite from y; y, ydot;
                             y, ydot, yddot at both ends) */
    size_t max_samples;   /* refuse runs of more samples than this with DS_ETOOBIG (0: those whose channels
                             fit max_bytes) */
    double max_bytes;     /* memory budget of the recorded channels [bytes]; 0: DS_BUDGET_DEFAULT_BYTES
                             (budget.h, the budget every command shares) */
    /* The car's limits, all off by default (0), so the thesis's linear tyre and free travel stay as they are.
       Coordinates stay measured from static equilibrium; the static loads are ds_model_static_loads. */
    int gravity;          /* 1: static loads known (callers report the tyre force as total load too) */
    int lift_off;         /* 1: a tyre only pushes: contact is lost where its total load (static load plus
                             k_t (y - x_u) + c_t (ydot - xdot_u)) reaches zero, and comes back where the wheel
                             meets the road again (compression and load both positive); in flight the tyre
                             force variation is -static load. A road jump gives no pulling impulse. Needs a
                             tyre (DS_EINVAL naming "lift_off" for quarter1) */
    double bump_gap;      /* bump stop: a spring bump_k [N/m] engaged when travel < -bump_gap [m] (> 0),
                             force bump_k (travel + bump_gap); bump_k 0 = none */
    double bump_k;
    double rebound_gap;   /* rebound stop: engaged when travel > rebound_gap [m] (> 0), force
                             rebound_k (travel - rebound_gap) [N]; rebound_k 0 = none. Travel is measured from
                             static equilibrium. Each switch is located exactly, as a damper knee is. */
    double rebound_k;
} ds_sim_options;

/* duration 5 s, rate 1000 Hz, substeps 1, input_order 5, max_samples 0, max_bytes 0, no limits. */
DS_API void ds_sim_options_default(ds_sim_options *opt);

typedef struct ds_sim_stats {
    size_t steps;      /* internal steps taken */
    size_t crossings;  /* breakpoint crossings located (steps split) */
    size_t events;     /* road discontinuities stepped to */
    size_t regions;    /* linear regions whose transitions were built (a region rebuilt after a flush
                          counts again) */
    size_t region_flushes; /* times the region cache (4096 regions) was full and started afresh */
    size_t limit_events; /* tyre contact and stop events located (ds_sim_limit_events) */
} ds_sim_stats;

typedef struct ds_sim ds_sim; /* opaque: workspace, region cache, state */

/* The number of channels a simulation of a model of this kind records (ds_sim_channel_count), known
 * before any run: what the memory estimates of budget.h multiply by. */
DS_API size_t ds_sim_model_channels(ds_model_kind kind);

/* A simulation of model with dampers[j] at mount j (n_dampers == model->n_mounts, else DS_EBADLEN),
 * on road (copied; a profile's arrays stay borrowed), starting at rest at t = 0. Returns NULL and fills
 * err on bad options (DS_EINVAL naming "duration", "rate", ...), DS_ETOOBIG, DS_ENOMEM, DS_ENUMERIC. */
DS_API ds_sim *ds_sim_alloc(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                            const ds_road *road, const ds_sim_options *opt, ds_error *err);
DS_API void ds_sim_free(ds_sim *sim);

/* Advance by one recording interval 1/rate. The caller owns the loop. */
DS_API ds_status ds_sim_step(ds_sim *sim, ds_error *err);

/* Current time [s] and state: q and qdot each of model->dof values (caller's arrays). */
DS_API double ds_sim_time(const ds_sim *sim);
DS_API void ds_sim_state(const ds_sim *sim, double q[], double qdot[]);

/* Run from the current state to opt->duration, recording every channel at opt->rate (the sample at the
 * current time included). *out is allocated; free with ds_channels_free. *out untouched on failure. */
DS_API ds_status ds_sim_run(ds_sim *sim, ds_channels **out, ds_error *err);

DS_API void ds_sim_get_stats(const ds_sim *sim, ds_sim_stats *stats);

/* The tyre contact and stop events located so far (lift-off, touch-down, stop engage and release), in time
 * order; *n (OUT) their count. Borrowed: valid until the next step or ds_sim_free. NULL when none. */
DS_API const ds_limit_event *ds_sim_limit_events(const ds_sim *sim, size_t *n);

/* The streaming path: every recorded sample handed to a callback instead of stored (issue 15).
 * The channels a run records (the columns of ds_sim_run, in its order: channel 0 is "time"): their count,
 * and the static name and unit of channel c (NULL for c out of range). */
DS_API size_t ds_sim_channel_count(const ds_sim *sim);
DS_API const char *ds_sim_channel_name(const ds_sim *sim, size_t c);
DS_API const char *ds_sim_channel_unit(const ds_sim *sim, size_t c);

/* Samples a run from the current state to opt->duration records (the current instant included). */
DS_API size_t ds_sim_samples_left(const ds_sim *sim);

/* Called once per recorded sample i (0 = the current instant when the run starts) with row[c] the value
 * of channel c, n_ch = ds_sim_channel_count values, exactly the values ds_sim_run would store in column
 * i. row is valid during the call only. Return 0 to go on; any other value stops the run after this
 * sample (not an error). */
typedef int (*ds_sim_observer)(void *user, size_t i, const double row[], size_t n_ch);

/* Run from the current state to opt->duration like ds_sim_run, handing each sample to observer instead
 * of storing it: no allocation. OUT *n_done (may be NULL): samples handed over. Statuses as ds_sim_step,
 * and DS_EINVAL for a NULL observer. */
DS_API ds_status ds_sim_run_observed(ds_sim *sim, ds_sim_observer observer, void *user, size_t *n_done,
                                     ds_error *err);

/* Road height [m] under wheel w at time t [s] as the simulation sees it (the wheel's sign, track and
 * wheelbase delay applied; the right limit at a jump): what its "road" / "<w>_road" channel records at a
 * sample at t. NaN for a wheel out of range. */
DS_API double ds_sim_road_height(const ds_sim *sim, size_t w, double t);

/* One call: alloc, run, free. */
DS_API ds_status ds_simulate(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                             const ds_road *road, const ds_sim_options *opt, ds_channels **out,
                             ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
