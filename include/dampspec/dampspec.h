/* dampspec.h: the whole public API of libdampspec (core, analysis, io).
 * Before the first call, a program calls gsl_set_error_handler_off() once (as the dampspec command and the
 * tests do): the library checks every GSL status and returns its own, but GSL's default handler would
 * abort the process first. The library does not change that global setting itself.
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
#include <dampspec/spectral.h>
#include <dampspec/bandrms.h>
#include <dampspec/metrics.h>
#include <dampspec/doe.h>
#include <dampspec/compare.h>
#include <dampspec/match.h>
#include <dampspec/vary.h>
#include <dampspec/plausibility.h>
#include <dampspec/csv.h>
#include <dampspec/json.h>
#include <dampspec/atomic_file.h>
#include <dampspec/text_input.h>
#include <dampspec/damper_spec.h>
#include <dampspec/study.h>
#include <dampspec/plot.h>
#include <dampspec/report.h>
#include <dampspec/design.h>
#include <dampspec/metric.h>
#include <dampspec/design_io.h>

#endif
