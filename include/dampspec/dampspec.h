/* dampspec.h: the whole public API of libdampspec (core, analysis, io).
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
#include <dampspec/csv.h>
#include <dampspec/json.h>
#include <dampspec/atomic_file.h>
#include <dampspec/damper_spec.h>
#include <dampspec/study.h>
#include <dampspec/plot.h>
#include <dampspec/report.h>

#endif
