/* stream_step_impl.h: the step metrics of a run accumulated sample by sample (stream_step.c), used by the
 * stream (stream.h, step_live). Not installed.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_STREAM_STEP_IMPL_H
#define DAMPSPEC_STREAM_STEP_IMPL_H

#include <stddef.h>

#include <dampspec/model.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>
#include <dampspec/stepinfo.h>

typedef struct ds_step_live ds_step_live;

/* Accumulators for the step metrics of sim (a run of model recording at rate [Hz], not yet started) with
 * step height amplitude: the channels found by name as ds_step_metrics_compute finds them (DS_EINVAL
 * naming a missing one), the final values from the road's height under each wheel at the last sample
 * (ds_sim_road_height; the amplitude where no road channel is recorded). NULL and err on failure. */
ds_step_live *ds_step_live_alloc(const ds_sim *sim, const ds_model *model, double amplitude, double rate,
                                 ds_error *err);
void ds_step_live_free(ds_step_live *s);

/* Sample i (0, 1, ...) of the run: row as the simulator records it. */
void ds_step_live_observe(ds_step_live *s, size_t i, const double row[]);

/* The step metrics of the samples seen, equal to ds_step_metrics_compute on the stored run. DS_EINVAL
 * for fewer than 2 samples or a sample that is not finite or not later than the one before,
 * DS_ENUMERIC when the last road sample is not the final height known before the run. */
ds_status ds_step_live_finish(const ds_step_live *s, ds_step_metrics *out, ds_error *err);

#endif
