/* compare.c: N named dampers on one vehicle and one or several load cases (thesis section 3.5): every
 * metric per case and damper, relative to the first damper (the baseline), with the best of each row.
 * The (case, damper) runs execute on the shared batch runner (batch.h) into per-run slots, so the table is
 * bit-identical for any thread count and equal to one case run alone.
 * SPDX-License-Identifier: MIT */
#include <dampspec/compare.h>

#include <dampspec/batch.h>
#include <dampspec/budget.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void ds_compare_result_free(ds_compare_result *r)
{
    if (r == NULL) {
        return;
    }
    free(r->dampers);
    free(r->metrics);
    free(r->values);
    free(r->relative_pct);
    free(r->best);
    free(r->is_best);
    free(r->cases);
    free(r->row_case);
    free(r);
}

static int valid_name_char(char c)
{
    return isalnum((unsigned char)c) || c == '_' || c == '.' || c == '-';
}

ds_status ds_compare_split(const char *text, ds_compare_entry *e, const char **spec, ds_error *err)
{
    if (text == NULL || e == NULL || spec == NULL) {
        return ds_error_set(err, DS_EINVAL, "damper", NAN, "ds_compare_split: NULL argument");
    }
    const char *eq = strchr(text, '=');
    if (eq == NULL) {
        return ds_error_set(err, DS_EPARSE, "damper", NAN,
                            "damper '%s': expected NAME=SPEC, e.g. soft=rebound:3000,1200,0.1/compression:1500,600,0.1",
                            text);
    }
    size_t len = (size_t)(eq - text);
    if (len == 0 || len >= DS_COMPARE_NAME_MAX) {
        return ds_error_set(err, DS_EPARSE, "damper", (double)len,
                            "damper '%s': the name before '=' must have 1 to %d characters", text,
                            DS_COMPARE_NAME_MAX - 1);
    }
    for (size_t i = 0; i < len; i++) {
        if (!valid_name_char(text[i])) {
            return ds_error_set(err, DS_EPARSE, "damper", NAN,
                                "damper '%s': the name may hold letters, digits, '_', '.', '-' only", text);
        }
    }
    memcpy(e->name, text, len);
    e->name[len] = '\0';
    *spec = eq + 1;
    return DS_OK;
}

int ds_compare_case_name_ok(const char *name)
{
    if (name == NULL) {
        return 0;
    }
    size_t len = strnlen(name, DS_COMPARE_NAME_MAX);
    if (len == 0 || len >= DS_COMPARE_NAME_MAX) {
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        if (!isalnum((unsigned char)name[i]) && name[i] != '_' && name[i] != '-') {
            return 0;
        }
    }
    return 1;
}

/* One run is one (load case, damper) pair; job j is case j / n, damper j % n. */
typedef struct compare_pool {
    const ds_model *model;
    const ds_compare_entry *dampers;
    size_t n;
    const ds_compare_case *cases;
    const size_t *row0; /* first row of each case */
    size_t n_jobs;
    double *slot_values; /* case c, damper d: n row0[c] + d cases[c].n_metrics, n_metrics values */
    ds_error *errs;
    ds_status *status;
} compare_pool;

/* One batch job (batch.h): load case j / n, damper j % n, into its own slot. */
static ds_status compare_job(void *user, size_t j, ds_error *err)
{
    compare_pool *p = user;
    const size_t c = j / p->n, d = j % p->n;
    const ds_compare_case *lc = &p->cases[c];
    ds_damper at[DS_MAX_MOUNTS];
    for (size_t k = 0; k < DS_MAX_MOUNTS; k++) {
        at[k] = p->dampers[d].damper;
    }
    p->status[j] = ds_metrics_evaluate(p->model, at, p->model->n_mounts, &lc->road, &lc->sim, lc->metrics,
                                       lc->n_metrics, p->slot_values + p->n * p->row0[c] + d * lc->n_metrics, err);
    p->errs[j] = *err;
    return p->status[j];
}

ds_status ds_compare_run(const ds_vehicle *vehicle, const ds_compare_entry dampers[], size_t n, const ds_road *road,
                         const ds_sim_options *sim, const ds_metric metrics[], size_t n_metrics, unsigned threads,
                         ds_compare_result **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "output pointer must not be NULL");
    }
    *out = NULL;
    if (vehicle == NULL || dampers == NULL || road == NULL || sim == NULL || metrics == NULL) {
        return ds_error_set(err, DS_EINVAL, "compare", NAN, "ds_compare_run: NULL argument");
    }
    ds_compare_case one;
    memset(&one, 0, sizeof one);
    snprintf(one.name, sizeof one.name, "%s",
             road->kind == DS_ROAD_STEP    ? "step"
             : road->kind == DS_ROAD_SWEEP ? "sweep"
                                           : "profile");
    one.road = *road;
    one.sim = *sim;
    one.metrics = metrics;
    one.n_metrics = n_metrics;
    return ds_compare_run_cases(vehicle, dampers, n, &one, 1, threads, out, err);
}

static ds_status check_cases(const ds_compare_case cases[], size_t n_cases, size_t *total, ds_error *err)
{
    if (n_cases < 1 || n_cases > DS_COMPARE_MAX_CASES) {
        return ds_error_set(err, DS_EINVAL, "cases", (double)n_cases, "%zu load cases: a comparison takes 1 to %d",
                            n_cases, DS_COMPARE_MAX_CASES);
    }
    *total = 0;
    for (size_t c = 0; c < n_cases; c++) {
        if (!ds_compare_case_name_ok(cases[c].name)) {
            return ds_error_set(err, DS_EINVAL, "cases", (double)c,
                                "load case %zu name '%.*s': must have 1 to %d of letters, digits, '_', '-'", c,
                                DS_COMPARE_NAME_MAX - 1, cases[c].name, DS_COMPARE_NAME_MAX - 1);
        }
        for (size_t e = 0; e < c; e++) {
            if (strcmp(cases[c].name, cases[e].name) == 0) {
                return ds_error_set(err, DS_EINVAL, "cases", NAN, "load case name '%s' is given twice", cases[c].name);
            }
        }
        if (cases[c].metrics == NULL || cases[c].n_metrics == 0 || cases[c].n_metrics > DS_METRICS_MAX) {
            return ds_error_set(err, DS_EINVAL, "metrics", (double)cases[c].n_metrics,
                                "load case %s: %zu metrics: accepted 1 to %d", cases[c].name, cases[c].n_metrics,
                                DS_METRICS_MAX);
        }
        *total += cases[c].n_metrics;
    }
    return DS_OK;
}

/* Relative values and best of one row v[0..n) (damper 0 the baseline). Where "best" is the smallest
 * |value| (DS_BEST_LOWER) the relative change is that of the magnitude: a peak jerk of -504 against a
 * baseline of 1033 is a 51 % smaller jerk (-51 %, not -149 %), and a travel of -0.0554 against -0.0514
 * grew (+8 %).
 * Rows without a rule keep the signed change of the value (a final value or a peak time moving). */
static void fill_row(ds_metric_best rule, const double v[], size_t n, double rel[], unsigned char is_best[],
                     size_t *best)
{
    const double base = v[0];
    const int magnitude = rule == DS_BEST_LOWER;
    for (size_t d = 0; d < n; d++) {
        const int ok = base != 0.0 && isfinite(base) && isfinite(v[d]);
        const double dv = magnitude ? fabs(v[d]) - fabs(base) : v[d] - base;
        rel[d] = ok ? 100.0 * dv / fabs(base) : NAN;
        is_best[d] = 0;
    }
    if (isfinite(base)) {
        rel[0] = 0.0;
    }
    *best = DS_COMPARE_NO_BEST;
    if (!magnitude) {
        return;
    }
    /* Smallest magnitude wins: calmer body, less travel, lower force. Every damper within the tie
       tolerance of the smallest is marked; when all of them tie, nothing distinguishes them. */
    double lo = INFINITY, hi = 0.0;
    size_t finite = 0;
    for (size_t d = 0; d < n; d++) {
        if (isfinite(v[d])) {
            lo = fmin(lo, fabs(v[d]));
            hi = fmax(hi, fabs(v[d]));
            finite++;
        }
    }
    if (finite == 0) {
        return;
    }
    const double tie = DS_COMPARE_TIE_REL * hi;
    size_t n_best = 0, first = DS_COMPARE_NO_BEST;
    for (size_t d = 0; d < n; d++) {
        if (isfinite(v[d]) && fabs(v[d]) - lo <= tie) {
            is_best[d] = 1;
            n_best++;
            first = first == DS_COMPARE_NO_BEST ? d : first;
        }
    }
    if (n_best == n) {
        memset(is_best, 0, n * sizeof *is_best);
        return;
    }
    *best = n_best == 1 ? first : DS_COMPARE_NO_BEST;
}

ds_status ds_compare_run_cases(const ds_vehicle *vehicle, const ds_compare_entry dampers[], size_t n,
                               const ds_compare_case cases[], size_t n_cases, unsigned threads, ds_compare_result **out,
                               ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "output pointer must not be NULL");
    }
    *out = NULL;
    if (vehicle == NULL || dampers == NULL || cases == NULL) {
        return ds_error_set(err, DS_EINVAL, "compare", NAN, "ds_compare_run_cases: NULL argument");
    }
    if (n < 2 || n > DS_COMPARE_MAX_DAMPERS) {
        return ds_error_set(err, DS_EINVAL, "dampers", (double)n, "%zu dampers: a comparison takes 2 to %d", n,
                            DS_COMPARE_MAX_DAMPERS);
    }
    size_t n_metrics = 0;
    ds_status st = check_cases(cases, n_cases, &n_metrics, err);
    if (st != DS_OK) {
        return st;
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < i; j++) {
            if (strcmp(dampers[i].name, dampers[j].name) == 0) {
                return ds_error_set(err, DS_EINVAL, "dampers", NAN, "damper name '%s' is given twice", dampers[i].name);
            }
        }
    }
    ds_model model;
    st = ds_model_build(&model, vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    /* The shared memory budget (budget.h), before any run: each thread holds one run's record (and a
     * sweep's spectral estimate); fewer threads when they do not all fit, refused when one does not. */
    unsigned nt = threads > DS_COMPARE_MAX_DAMPERS ? DS_COMPARE_MAX_DAMPERS : threads;
    for (size_t c = 0; c < n_cases; c++) {
        unsigned fit = 0;
        char what[DS_COMPARE_NAME_MAX + 16];
        snprintf(what, sizeof what, n_cases > 1 ? "load case %s" : "the comparison", cases[c].name);
        st = ds_budget_runs(model.kind, &cases[c].sim, cases[c].road.kind == DS_ROAD_SWEEP, nt, what, &fit, err);
        if (st != DS_OK) {
            return st;
        }
        nt = fit;
    }
    const size_t n_jobs = n * n_cases;
    ds_compare_result *r = calloc(1, sizeof *r);
    compare_pool p;
    memset(&p, 0, sizeof p);
    if (r) {
        r->n_dampers = n;
        r->n_metrics = n_metrics;
        r->n_cases = n_cases;
        r->dampers = malloc(n * sizeof *r->dampers);
        r->metrics = malloc(n_metrics * sizeof *r->metrics);
        r->values = malloc(n * n_metrics * sizeof *r->values);
        r->relative_pct = malloc(n * n_metrics * sizeof *r->relative_pct);
        r->best = malloc(n_metrics * sizeof *r->best);
        r->is_best = calloc(n * n_metrics, sizeof *r->is_best);
        r->cases = malloc(n_cases * sizeof *r->cases);
        r->row_case = malloc(n_metrics * sizeof *r->row_case);
    }
    size_t row0[DS_COMPARE_MAX_CASES];
    p.slot_values = malloc(n * n_metrics * sizeof *p.slot_values);
    p.errs = calloc(n_jobs, sizeof *p.errs);
    p.status = calloc(n_jobs, sizeof *p.status);
    if (!r || !r->dampers || !r->metrics || !r->values || !r->relative_pct || !r->best || !r->is_best || !r->cases ||
        !r->row_case || !p.slot_values || !p.errs || !p.status) {
        ds_compare_result_free(r);
        free(p.slot_values);
        free(p.errs);
        free(p.status);
        return ds_error_set(err, DS_ENOMEM, "dampers", (double)n, "out of memory comparing %zu dampers on %zu cases", n,
                            n_cases);
    }
    memcpy(r->dampers, dampers, n * sizeof *dampers);
    for (size_t c = 0, row = 0; c < n_cases; c++) {
        row0[c] = row;
        r->cases[c] = cases[c];
        r->cases[c].metrics = r->metrics + row;
        memcpy(r->metrics + row, cases[c].metrics, cases[c].n_metrics * sizeof *r->metrics);
        for (size_t m = 0; m < cases[c].n_metrics; m++) {
            r->row_case[row + m] = c;
        }
        row += cases[c].n_metrics;
    }
    p.model = &model;
    p.dampers = dampers;
    p.n = n;
    p.cases = cases;
    p.row0 = row0;
    p.n_jobs = n_jobs;
    /* Every run on the shared batch runner (each into its own slot), all of them even after a failure, so
     * the first failure in (case, damper) order is reported whatever the thread count. */
    ds_batch_options bo;
    ds_batch_options_default(&bo);
    bo.threads = nt;
    bo.keep_going = 1;
    (void)ds_batch_run(n_jobs, compare_job, &p, &bo, NULL, NULL);
    for (size_t j = 0; j < n_jobs; j++) {
        if (p.status[j] != DS_OK) {
            st = p.status[j];
            if (err) {
                *err = p.errs[j];
                char prefix[2 * DS_COMPARE_NAME_MAX + 32];
                if (n_cases > 1) {
                    snprintf(prefix, sizeof prefix, "load case %s: damper %s", cases[j / n].name, dampers[j % n].name);
                } else {
                    snprintf(prefix, sizeof prefix, "damper %s", dampers[j % n].name);
                }
                ds_error_prefix(err, prefix);
            }
            break;
        }
    }
    if (st == DS_OK) {
        for (size_t m = 0; m < n_metrics; m++) {
            const size_t c = r->row_case[m], k = m - row0[c], nm = cases[c].n_metrics;
            const double *slot = p.slot_values + n * row0[c] + k; /* damper d's value at slot[d nm] */
            for (size_t d = 0; d < n; d++) {
                r->values[m * n + d] = slot[d * nm];
            }
            fill_row(r->metrics[m].best, r->values + m * n, n, r->relative_pct + m * n, r->is_best + m * n,
                     &r->best[m]);
        }
    }
    free(p.slot_values);
    free(p.errs);
    free(p.status);
    if (st != DS_OK) {
        ds_compare_result_free(r);
        return st;
    }
    *out = r;
    return DS_OK;
}
