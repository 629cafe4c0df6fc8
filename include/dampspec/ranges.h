/* ranges.h: the accepted ranges of the inputs that are not vehicle parameters (those live with the
 * vehicle, ds_vehicle_param_bounds): wide but finite, so a value beyond them (a 1e300 m step, a 1e-300 m/s
 * knee) is refused up front naming where it came from, instead of failing far away or losing its digits.
 * The CLI (its --help states them) and study files check the same numbers. A magnitude |x| is checked,
 * and zero is left to each input's own sign rule (a zero slope is allowed, a zero rate is not).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_RANGES_H
#define DAMPSPEC_RANGES_H

#define DS_RANGE_SLOPE_MAX 1e8  /* damper slopes cs, ls, hs [N s/m] */
#define DS_RANGE_KNEE_MIN 1e-6  /* knee velocity [m/s] */
#define DS_RANGE_KNEE_MAX 1e2   /* [m/s] */
#define DS_RANGE_HEIGHT_MIN 1e-9 /* |step|, sweep amplitude [m] */
#define DS_RANGE_HEIGHT_MAX 10.0 /* [m] */
#define DS_RANGE_VEL_MIN 1e-9   /* sweep velocity [m/s] */
#define DS_RANGE_VEL_MAX 1e2    /* [m/s] */
#define DS_RANGE_FREQ_MIN 1e-4  /* sweep frequencies [Hz] */
#define DS_RANGE_FREQ_MAX 1e6   /* [Hz] */
#define DS_RANGE_TIME_MAX 1e7   /* duration, ramp, sweep time [s] (116 days) */
#define DS_RANGE_RATE_MIN 1e-3  /* recording rate [Hz] */
#define DS_RANGE_RATE_MAX 1e8   /* [Hz] */

#endif
