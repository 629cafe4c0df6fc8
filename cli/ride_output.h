/* ride_output.h: the ride block of `dampspec simulate` (cli/ride_output.c).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CLI_RIDE_OUTPUT_H
#define DAMPSPEC_CLI_RIDE_OUTPUT_H

#include <jansson.h>

#include "args.h"

/* 1 when simulate reports ride figures: a random road, a bump, a pothole, or the car's limits. */
int cli_ride_applies(const cli_common *c);
/* First sample of the analysis window (after a random road's fade-in). */
size_t cli_ride_start(const cli_common *c);
/* {"window_start", "comfort", "road_holding", "travel"[, "spectral_route"]}; NULL with err on failure. */
json_t *cli_ride_json(const cli_common *c, const ds_damper dampers[], const ds_channels *ch, ds_error *err);
void cli_ride_print(const json_t *ride);

#endif
