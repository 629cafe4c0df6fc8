/* compare.h: N named dampers side by side on the same vehicle and one or several load cases (thesis
 * section 3.5): every metric of the catalogue (metrics.h) per load case and damper, absolute and
 * relative to the first damper (the baseline), and the best damper of each row where "best" is
 * defined (ds_metric.best).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_COMPARE_H
#define DAMPSPEC_COMPARE_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/metrics.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_COMPARE_MAX_DAMPERS 32
#define DS_COMPARE_NAME_MAX 64
#define DS_COMPARE_MAX_CASES 16
#define DS_COMPARE_NO_BEST ((size_t)-1) /* best[] of a row without a "best" */
/* Two magnitudes of a row tie when they differ by at most this fraction of the row's largest |value|:
 * differences that small are double rounding of the same arithmetic (the simulation itself is accurate
 * to ~1e-9), never a physical difference between dampers. */
#define DS_COMPARE_TIE_REL 1e-12

/* A named candidate: a plain value. */
typedef struct ds_compare_entry {
    char name[DS_COMPARE_NAME_MAX]; /* e.g. "asym_knee"; [A-Za-z0-9_.-]+ */
    ds_damper damper;               /* the damper at every mount */
} ds_compare_entry;

/* A named load case: a plain value. The road's profile arrays and metrics[] are borrowed for the call. */
typedef struct ds_compare_case {
    char name[DS_COMPARE_NAME_MAX]; /* e.g. "bump"; [A-Za-z0-9_-]+ (no '.': rows read "case.metric") */
    ds_road road;                   /* the input at every wheel */
    ds_sim_options sim;             /* duration and rate of this case's runs */
    const ds_metric *metrics;       /* n_metrics metrics parsed for this road (ds_metric_parse) */
    size_t n_metrics;               /* 1 to DS_METRICS_MAX */
} ds_compare_case;

/* Result of a comparison. Allocated by ds_compare_run or ds_compare_run_cases; free with
 * ds_compare_result_free. Rows are the metrics of every load case, case after case in the order given. */
typedef struct ds_compare_result {
    size_t n_dampers;
    ds_compare_entry *dampers;  /* n_dampers copies of the inputs, baseline first */
    size_t n_metrics;
    ds_metric *metrics;         /* n_metrics rows */
    double *values;             /* n_metrics * n_dampers, row-major: values[m n_dampers + d] */
    double *relative_pct;       /* same layout. DS_BEST_LOWER rows (the rule is "smallest |value|"): the
                                   relative change of the magnitude, 100 (|value| - |baseline|) / |baseline|,
                                   so -50 means half the peak whatever its sign; DS_BEST_NONE rows:
                                   100 (value - baseline) / |baseline|. NaN when the baseline is 0 or not
                                   finite or the value is not finite (the baseline's own entry is 0) */
    size_t *best;               /* n_metrics: for DS_BEST_LOWER rows the index of the one damper with the
                                   smallest |value|; DS_COMPARE_NO_BEST when several tie for it (see
                                   is_best), for DS_BEST_NONE rows and for rows where no value is finite */
    unsigned char *is_best;     /* n_metrics * n_dampers, row-major: 1 for every damper whose finite |value|
                                   ties the row's smallest (within DS_COMPARE_TIE_REL of the row's largest
                                   finite |value|); a row where every damper ties (all equal) has none */
    size_t n_cases;             /* 1 for ds_compare_run */
    ds_compare_case *cases;     /* n_cases copies of the inputs; cases[c].metrics points into metrics[]
                                   (the case's first row), cases[c].n_metrics is its row count */
    size_t *row_case;           /* n_metrics: the load case of each row */
} ds_compare_result;

DS_API void ds_compare_result_free(ds_compare_result *r);

/* Split "NAME=SPEC" into a name and its damper SPEC text (the SPEC itself is parsed by the caller with
 * ds_damper_spec_parse, damper_spec.h, in the io layer). Writes the name into e->name and points *spec
 * into text just after '='. DS_EPARSE without '=', or with an empty, too long or invalid name (the
 * message quotes it and says what is accepted). e untouched on failure. */
DS_API ds_status ds_compare_split(const char *text, ds_compare_entry *e, const char **spec, ds_error *err);

/* Simulate each of n dampers (2 <= n <= DS_COMPARE_MAX_DAMPERS; names distinct) on vehicle and road
 * with sim options, evaluate metrics[0..n_metrics) (ds_metrics_evaluate) and fill *out. The runs
 * execute on threads (0 = every online core) into per-damper slots: the result is bit-identical for
 * any thread count. DS_EINVAL names a duplicate name ("dampers") or a bad count; statuses of
 * ds_model_build and ds_metrics_evaluate (the lowest failing damper is reported, its name prefixed).
 * *out is NULL on failure. The result has one load case, named after the road kind ("step", "sweep",
 * "profile"). */
DS_API ds_status ds_compare_run(const ds_vehicle *vehicle, const ds_compare_entry dampers[], size_t n,
                                const ds_road *road, const ds_sim_options *sim, const ds_metric metrics[],
                                size_t n_metrics, unsigned threads, ds_compare_result **out, ds_error *err);

/* The same over n_cases load cases (1 <= n_cases <= DS_COMPARE_MAX_CASES; names valid and distinct):
 * each damper runs on each case with that case's road, sim options and metrics. Every value equals the
 * one ds_compare_run gives for that case alone, bit for bit, for any thread count (the n x n_cases runs
 * share the threads). Relative values and best are per row, against damper 0. DS_EINVAL names a bad
 * count ("dampers", "cases", "metrics"), a duplicate or invalid name; a failing run's status is
 * reported for the first failing case, then damper, prefixed "load case NAME: damper NAME".
 * *out is NULL on failure. */
DS_API ds_status ds_compare_run_cases(const ds_vehicle *vehicle, const ds_compare_entry dampers[], size_t n,
                                      const ds_compare_case cases[], size_t n_cases, unsigned threads,
                                      ds_compare_result **out, ds_error *err);

/* 1 if name is a valid load-case name: 1 to DS_COMPARE_NAME_MAX - 1 characters of [A-Za-z0-9_-]. */
DS_API int ds_compare_case_name_ok(const char *name);

#ifdef __cplusplus
}
#endif
#endif
