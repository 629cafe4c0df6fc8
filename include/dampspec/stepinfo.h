/* stepinfo.h: step-response metrics with MATLAB stepinfo definitions (docs/metrics.md): rise time 10 % -> 90 %
 * of the final value, settling time = last instant outside a +-2 % band of the final value, overshoot in
 * % of the final value, peak and peak time; and the run-level metrics of a step simulation.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_STEPINFO_H
#define DAMPSPEC_STEPINFO_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_stepinfo {
    double final;          /* final (steady-state) value used */
    double peak;           /* max |y| (signed value at that instant) */
    double peak_time;      /* [s] */
    double overshoot_pct;  /* 100 (max y - final)/|final|, >= 0 (for final < 0: mirrored) */
    double undershoot_pct; /* 100 (-min y relative to the start)/|final|, >= 0 */
    double rise_time;      /* [s] 10 % -> 90 % of final, interpolated between samples; NaN if never */
    double settling_time;  /* [s] last time |y - final| > 2 % |final|, interpolated; NaN if never inside */
    int settled;           /* 1 if the record ends inside the band */
} ds_stepinfo;

/* Metrics of y[0..n) sampled at t[0..n) against the final value y_final (!= 0). n >= 2. */
DS_API ds_status ds_stepinfo_compute(const double t[], const double y[], size_t n, double y_final,
                                     ds_stepinfo *out, ds_error *err);

/* Metrics of one body coordinate or wheel in a step run. */
typedef struct ds_step_body {
    const char *name;              /* "body", "wheel"; "bounce", "roll", "pitch", "left_wheel", ... */
    ds_stepinfo info;
    double peak_acceleration;      /* max |acceleration| (signed) [m/s^2 or rad/s^2] */
    double peak_acceleration_time; /* [s] */
    double peak_jerk;              /* max |jerk| (signed) [m/s^3]; NaN where no jerk channel */
    double rms_acceleration;       /* over the record [m/s^2] */
} ds_step_body;

typedef struct ds_step_mount {
    const char *name;                  /* "" for quarter cars, else "left", "front", ... */
    double travel_min, travel_max;     /* [m] */
    double velocity_min, velocity_max; /* damper velocity [m/s] */
    double force_min, force_max;       /* damper force [N] */
} ds_step_mount;

typedef struct ds_step_metrics {
    size_t n_bodies;
    ds_step_body body[DS_MAX_DOF];     /* per coordinate: quarter2 body, wheel; half cars bounce, roll/pitch,
                                          then each wheel */
    size_t n_mounts;
    ds_step_mount mount[DS_MAX_MOUNTS];
} ds_step_metrics;

/* Metrics of a step run of model with step height amplitude (the final value of every translational
 * coordinate; angles use the settled value of a ramp-free static analysis: 0 for symmetric steps, then
 * overshoot etc. are NaN and the peak is reported). */
/* The final values are the static equilibrium K q = Kt y_end of the model, with y_end each wheel's last
 * recorded road height (channels "road" / "<w>_road"; amplitude where none is recorded): amplitude for
 * every translational coordinate of an in-phase step, and the rigid-body roll 2A/(b_1+b_2) of an anti-phase
 * one. A coordinate whose final is ~0 (|q| <= 1e-9 max|q|) gets final 0, NaN overshoot/rise/settling and its
 * peak. A missing channel is DS_EINVAL naming it; a singular K is DS_ENUMERIC. out untouched on failure. */
DS_API ds_status ds_step_metrics_compute(const ds_model *model, const ds_channels *ch, double amplitude,
                                         ds_step_metrics *out, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
