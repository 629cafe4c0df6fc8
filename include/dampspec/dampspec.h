/* dampspec.h: the public API of libdampspec (core, analysis, io) in one include, without the JSON
 * serialisers: those return jansson trees, so they sit in their own opt-in headers, <dampspec/json.h> and
 * <dampspec/json_doc.h>, and this header compiles with no jansson headers installed.
 *
 * Set-up: before the first call a program calls ds_init() (version.h) or gsl_set_error_handler_off() once:
 * the library checks every GSL status and returns its own, but GSL's default handler would abort the
 * process first. The library never changes that process-wide setting behind the caller's back.
 *
 * Thread safety: every function of core and analysis (damper curves, models, roads, ds_simulate, modes,
 * frequency response, step metrics, spectral estimates, band RMS, sweep, DoE, compare, match, vary) is
 * reentrant: no global state, results go into caller-owned or newly allocated objects, so different
 * threads may call them at once on different objects; a const object may be shared by reading threads.
 * FFTW planning, which FFTW does not allow concurrently, is serialised inside the library. DoE and compare
 * run their own worker threads. Reading study files and writing CSV or JSON is reentrant too (numbers are
 * printed and parsed under a per-thread "C" locale; the process locale is never changed). Not reentrant:
 * the plots (plot.h: PLplot keeps one global drawing state), and so the report (report.h), which draws
 * them: call ds_plot_write and ds_report_run from one thread at a time. ds_init changes process-wide
 * GSL state: call it before starting threads.
 *
 * Errors: every fallible call returns a ds_status and fills the caller's ds_error (status.h) when one is
 * given; the status alone says what failed when err is NULL.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DAMPSPEC_H
#define DAMPSPEC_DAMPSPEC_H

#include <dampspec/status.h>
#include <dampspec/version.h>
#include <dampspec/number_text.h>

#include <dampspec/budget.h>
#include <dampspec/lu.h>
#include <dampspec/damper.h>
#include <dampspec/model.h>
#include <dampspec/equilibrium.h>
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
#include <dampspec/equiv.h>
#include <dampspec/stream.h>
#include <dampspec/batch.h>
#include <dampspec/sweep.h>
#include <dampspec/plausibility.h>
#include <dampspec/csv.h>
#include <dampspec/atomic_file.h>
#include <dampspec/text_input.h>
#include <dampspec/damper_spec.h>
#include <dampspec/study.h>
#include <dampspec/plot.h>
#include <dampspec/report.h>
#include <dampspec/weighting.h>
#include <dampspec/ride.h>
#include <dampspec/limits.h>
#include <dampspec/ranges.h>
#include <dampspec/design.h>
#include <dampspec/metric.h>
/* design_io.h, json.h, json_doc.h and json_stream.h name jansson types: include them yourself (opt-in). */

#endif
