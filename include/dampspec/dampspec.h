/* dampspec.h: the whole public API of libdampspec.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DAMPSPEC_H
#define DAMPSPEC_DAMPSPEC_H

#include <dampspec/status.h>
#include <dampspec/damper.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/modes.h>
#include <dampspec/freq.h>
#include <dampspec/stepinfo.h>

#endif
