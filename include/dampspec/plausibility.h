/* plausibility.h: warnings for input that is valid but implausible for a road car, most often a unit
 * slip (a spring rate in N/mm, damping in N s/mm, a knee velocity in mm/s). The run goes on; the front
 * ends print the warnings (stderr, the report). The reference car of the thesis raises none.
 * Ranges: body (half cars: bounce) natural frequency 0.5-3 Hz; wheel-hop modes 5-25 Hz; body damping
 * ratio at v = 0 at least 0.05; knee velocities 0.001-2 m/s; a step at most 0.3 m; a sweep's road
 * amplitude at most 0.1 m anywhere along it.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_PLAUSIBILITY_H
#define DAMPSPEC_PLAUSIBILITY_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_WARNINGS_MAX 16

/* The plausible ranges (see the file comment). */
#define DS_PLAUSIBLE_BODY_FN_MIN_HZ 0.5
#define DS_PLAUSIBLE_BODY_FN_MAX_HZ 3.0
#define DS_PLAUSIBLE_WHEEL_FN_MIN_HZ 5.0
#define DS_PLAUSIBLE_WHEEL_FN_MAX_HZ 25.0
#define DS_PLAUSIBLE_BODY_ZETA_MIN 0.05
#define DS_PLAUSIBLE_KNEE_MIN 0.001
#define DS_PLAUSIBLE_KNEE_MAX 2.0
#define DS_PLAUSIBLE_STEP_MAX 0.3
#define DS_PLAUSIBLE_ROAD_AMPLITUDE_MAX 0.1

typedef struct ds_warning {
    char code[32];   /* stable identifier: "body_f_n", "wheel_f_n", "body_zeta", "knee", "step",
                        "sweep_amplitude" */
    char param[80];  /* what it is about: "body", "wheel_hop", "rebound knee", "step", "sweep"; in a
                        study "damper NAME" or "load case NAME" (room for a 63-byte name) */
    double value;    /* the implausible value, in SI units (Hz, -, m/s, m) */
    char msg[256];   /* one sentence with the value, the plausible range and the likely slip */
} ds_warning;

typedef struct ds_warnings {
    size_t n;
    ds_warning w[DS_WARNINGS_MAX];
} ds_warnings;

/* Check a car (model with dampers[j] at mount j; n_dampers == model->n_mounts, else DS_EBADLEN) and,
 * if road is not NULL, its road input. out->n = 0 when everything is plausible. A mode that cannot be
 * computed is the caller's error to report: the status of ds_modes_compute is returned as it is.
 * out untouched on failure. */
DS_API ds_status ds_plausibility_check(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                       const ds_road *road, ds_warnings *out, ds_error *err);

/* The road amplitude [m] a sweep asks for at its largest (the start, for a constant-velocity sweep:
 * V / (2 pi f0)); NaN for a road that is not a sweep. */
DS_API double ds_plausibility_sweep_amplitude(const ds_road *road);

#ifdef __cplusplus
}
#endif
#endif
