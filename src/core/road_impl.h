/* road_impl.h: private helpers shared by road.c and road_random.c.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_ROAD_IMPL_H
#define DAMPSPEC_ROAD_IMPL_H

#include <dampspec/road.h>

/* Height, rate and acceleration of track 0 or 1 of a random road at t >= 0 (fade-in included). */
void ds_road_lines_eval(const ds_road_lines *l, size_t track, double t, ds_road_jet *out);

#endif
