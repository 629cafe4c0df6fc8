/* json_stream.h: JSON of a streamed simulation (stream.h), in the shapes the stored-channel serialisers
 * give, so `dampspec simulate --json` answers the same bytes whichever path computed it.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_JSON_STREAM_H
#define DAMPSPEC_JSON_STREAM_H

#include <jansson.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/stream.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ds_json_channel_summary's object from the stream's accumulators: per channel except time
 * {"unit", "min", "max", "rms"}, per region channel the share in each region. New reference, NULL when
 * out of memory. */
DS_API json_t *ds_json_stream_summary(const ds_stream *st);

/* ds_json_simulate_doc's document for a streamed sweep or profile run: {"model", "damper", "input",
 * "summary"}. New reference, NULL when out of memory. */
DS_API json_t *ds_json_simulate_stream_doc(const ds_model *model, const ds_damper *damper, const ds_road *road,
                                           const ds_sim_options *sim, const ds_stream *st);

#ifdef __cplusplus
}
#endif
#endif
