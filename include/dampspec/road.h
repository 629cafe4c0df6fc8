/* road.h: road inputs known in closed form: step (ideal or ramped), sine sweep (log or linear law,
 * constant displacement or constant velocity amplitude), and a sampled profile (time,height), with
 * height, rate and second derivative at any instant and the sweep's instantaneous frequency.
 * Sweep (DESIGN 1): y(t) = A(f(t)) sin(phi(t)), phi(t) = 2 pi int_0^t f, zero after the sweep ends.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_ROAD_H
#define DAMPSPEC_ROAD_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_road_kind { DS_ROAD_STEP, DS_ROAD_SWEEP, DS_ROAD_PROFILE } ds_road_kind;
typedef enum ds_sweep_law { DS_SWEEP_LOG, DS_SWEEP_LINEAR } ds_sweep_law;
typedef enum ds_amplitude_law { DS_AMPLITUDE_DISPLACEMENT, DS_AMPLITUDE_VELOCITY } ds_amplitude_law;

#define DS_ROAD_MAX_EVENTS 4 /* discontinuities of a closed-form input (profiles: every sample) */

/* A plain value. A profile borrows its arrays: they must outlive every use of the road. */
typedef struct ds_road {
    ds_road_kind kind;
    int anti_phase;        /* half cars: second wheel gets -y (roll excitation, thesis Fig. 3.14) */
    /* step */
    double amplitude;      /* step height [m]; sweep displacement amplitude A0 [m] */
    double ramp;           /* step ramp time [s]; 0 = ideal step at t = 0 */
    /* sweep */
    double f0_hz, f1_hz;   /* start and end frequency [Hz], 0 < f0 < f1 */
    double sweep_time;     /* T [s] */
    ds_sweep_law law;
    ds_amplitude_law amplitude_law;
    double velocity;       /* constant-velocity amplitude V [m/s]: A(f) = V / (2 pi f) */
    /* profile: heights y[i] at strictly increasing times t[i], linear between, held outside */
    const double *t;       /* [s], borrowed */
    const double *y;       /* [m], borrowed */
    size_t n;
} ds_road;

/* Height, rate and second derivative of the base signal at one instant. At a discontinuity the
 * value is the right-hand limit (ds_road_eval) or the left-hand limit (ds_road_eval_left). */
typedef struct ds_road_jet {
    double y;     /* [m] */
    double ydot;  /* [m/s] */
    double yddot; /* [m/s^2] */
} ds_road_jet;

/* Step of height amplitude [m] (any sign, != 0), ramp [s] >= 0. */
DS_API ds_status ds_road_step(ds_road *r, double amplitude, double ramp, ds_error *err);

/* Sweep f0 -> f1 [Hz] over T [s]. law: log or linear. amplitude_law DISPLACEMENT uses `amplitude` [m],
 * VELOCITY uses it as V [m/s]. Requires 0 < f0 < f1, T > 0, amplitude > 0. */
DS_API ds_status ds_road_sweep(ds_road *r, double f0_hz, double f1_hz, double sweep_time, ds_sweep_law law,
                               ds_amplitude_law amplitude_law, double amplitude, ds_error *err);

/* Profile from n >= 2 samples (borrowed); t strictly increasing, t[0] >= 0, all finite.
 * Between 0 and t[0] the height is held at y[0] (a jump at t = 0 unless y[0] = 0); t < 0 is rest. */
DS_API ds_status ds_road_profile(ds_road *r, const double t[], const double y[], size_t n, ds_error *err);

/* Base signal at time t [s] (t < 0: at rest, zero). */
DS_API void ds_road_eval(const ds_road *r, double t, ds_road_jet *out);
DS_API void ds_road_eval_left(const ds_road *r, double t, ds_road_jet *out);

/* Instantaneous sweep frequency [Hz] at t (NaN outside 0..T or for other kinds). */
DS_API double ds_road_frequency(const ds_road *r, double t);

/* Inverse: the time [s] at which the sweep passes f_hz (NaN outside f0..f1 or not a sweep). */
DS_API double ds_road_time_at_frequency(const ds_road *r, double f_hz);

/* The instants where the base signal or its derivatives jump, in increasing order, strictly
 * inside (t_from, t_to]; at most cap written, returns how many there are in total. A step has 0 (and the
 * ramp's end), a sweep its end T, a profile each sample time. Also listed: 0 for a sweep (its rate
 * jumps from rest to 2 pi f0 A(f0)) and for a profile with t[0] > 0 (it leaves rest there). */
DS_API size_t ds_road_events(const ds_road *r, double t_from, double t_to, double events[], size_t cap);

#ifdef __cplusplus
}
#endif
#endif
