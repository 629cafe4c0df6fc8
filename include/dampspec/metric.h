/* metric.h: the one metric grammar of dampspec, read by `doe --response`, `compare --response`,
 * `design --target/--minimize/--pareto` and the study files:
 *
 *   [LOAD.]CHANNEL.KEY[@LO:HI]   a run metric of load case LOAD (metrics.h: step metrics, band
 *                                time_rms / spectral_rms / peak / peak_hz, record rms / max_abs);
 *                                LOAD may be left out when there is one load case
 *   MODE.zeta | MODE.f_n | MODE.omega_n
 *                                a mode of the car with its dampers linearised at v = 0 (modes.h):
 *                                body, wheel_hop (quarter cars), bounce, roll / pitch, hop, tramp, ...
 *   [LOAD.]MODE.zeta_eq          the effective damping ratio of body or wheel_hop read from the
 *                                quasi-linear response under sweep load case LOAD (equiv.h)
 *   [LOAD.]ride.aw|vdv|mtvv|crest, [LOAD.]tyre.dlc|min_load, [LOAD.]travel.rms
 *                                the ride metrics (ISO 2631-1 comfort, road holding, travel): run metrics of
 *                                the catalogue (metrics.h, DS_METRIC_RIDE) on any load case but a step
 *
 * Names are matched exactly; an unknown name is a DS_EINVAL whose message lists the closest known
 * names (edit distance) when the context asks for suggestions.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_METRIC_H
#define DAMPSPEC_METRIC_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/design.h>
#include <dampspec/export.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Where a metric is read: plain values borrowed for the call. */
typedef struct ds_metric_context {
    const ds_model *model;          /* the car */
    const ds_damper *base;          /* the base damper (its modes name the modal metrics); may be NULL
                                       when modal metrics are not allowed */
    const char *const *load_names;  /* n_loads names */
    const ds_road *roads;           /* n_loads roads */
    size_t n_loads;
    int allow_modal;                /* 1: MODE.KEY and zeta_eq are metrics here (design); 0: run metrics
                                       only (doe, compare), whose messages stay those of ds_metric_parse */
    int suggest;                    /* 1: an unknown name lists the close ones */
} ds_metric_context;

/* Parse text for ctx into *out. DS_EPARSE / DS_EINVAL name the text ("metric" or "response" param) and
 * say what is accepted; a metric that needs a load case when there are several says to prefix it.
 * *out untouched on failure. */
DS_API ds_status ds_metric_grammar_parse(const char *text, const ds_metric_context *ctx, ds_design_metric *out,
                                         ds_error *err);

/* A run metric for one load case (the doe and compare form: CHANNEL.KEY[@LO:HI], no load prefix and no
 * modal metrics): ds_metric_parse's rules and messages. */
DS_API ds_status ds_metric_grammar_parse_run(const char *text, const ds_model *model, const ds_road *road,
                                             ds_metric *out, ds_error *err);

/* Every name the grammar accepts in ctx for messages and completion (run metrics of the catalogue per
 * load case, with default bands; modal names): writes at most cap names (each DS_METRIC_NAME_MAX + 48
 * bytes) and returns the total. */
DS_API size_t ds_metric_grammar_names(const ds_metric_context *ctx, char (*names)[DS_METRIC_NAME_MAX + 48],
                                      size_t cap);

#ifdef __cplusplus
}
#endif
#endif
