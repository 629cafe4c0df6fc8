/* limits_output.h: the car's limits in `dampspec simulate` (cli/limits_output.c).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CLI_LIMITS_OUTPUT_H
#define DAMPSPEC_CLI_LIMITS_OUTPUT_H

#include <jansson.h>

#include "args.h"

/* With gravity: "tyre_load" {wheel: {static, min, max, rms}} [N]; with lift-off "lift_off" {count, time,
 * share, phases: [{wheel, start, end}]} (end null while still in flight); with stops "stops" {contacts,
 * time, peak_force: {bump, rebound}, mounts: {mount: {bump|rebound: {gap, rate, contacts, time,
 * peak_force}}}}; added to root. Returns 0. */
int cli_limits_add_json(const cli_common *c, const ds_channels *ch, json_t *root);
void cli_limits_print(const json_t *root);

#endif
