/* json_doc.h: the whole JSON documents that `dampspec modes`, `frf` and `simulate` print with --json,
 * built in one place so the CLI and `dampspec serve` give a request one answer, byte for byte.
 * Numbers follow json.h's policy. Every function returns a new reference, NULL when out of memory
 * (a partly built tree is released, never returned).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_JSON_DOC_H
#define DAMPSPEC_JSON_DOC_H

#include <stddef.h>

#include <jansson.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/freq.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/stepinfo.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The load case: {"kind", step: "amplitude", "ramp" | sweep: "f0_hz", "f1_hz", "sweep_time", "law",
 * "velocity" or "amplitude" | profile: "points"; "duration" [s], "rate" [Hz]}. With a model (a recorded
 * run) also "anti_phase" (half cars, before "duration") and "samples" (last); NULL model: neither. */
DS_API json_t *ds_json_input(const ds_model *model, const ds_road *r, const ds_sim_options *sim, size_t samples);

/* `dampspec modes --json`: ds_json_modes plus "damper" (its SPEC text, ds_damper_spec_format) and, for a
 * quarter1 car with an oscillatory mode, "zero_free": {"overshoot_pct", "peak_time", "settling_time"} of
 * the zero-free second-order form (ds_modes_second_order). */
DS_API json_t *ds_json_modes_doc(const ds_model *model, const ds_damper *damper, const ds_modes *modes);

/* `dampspec frf --json`: ds_json_frf plus "damper" (SPEC text) and "anti_phase" (bool). */
DS_API json_t *ds_json_frf_doc(const ds_model *model, const ds_damper *damper, const ds_frf_point pts[], size_t n,
                               int linearised, int anti_phase);

/* `dampspec simulate --json`: {"model", "damper", "input" (ds_json_input with the run's samples), then
 * "metrics" (ds_json_step_metrics of *metrics) when metrics is not NULL (a step), else "summary"
 * (ds_json_channel_summary of ch)}. */
DS_API json_t *ds_json_simulate_doc(const ds_model *model, const ds_damper *damper, const ds_road *road,
                                    const ds_sim_options *sim, const ds_channels *ch, const ds_step_metrics *metrics);

#ifdef __cplusplus
}
#endif
#endif
