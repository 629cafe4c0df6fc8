/* compare.c: N named dampers on one vehicle and load case (thesis section 3.5): every metric per damper,
 * relative to the first (the baseline), with the best of each row. The runs execute on pthreads into
 * per-damper slots, so the table is bit-identical for any thread count.
 * SPDX-License-Identifier: MIT */
#include <dampspec/compare.h>

#include <ctype.h>
#include <math.h>
#include <pthread.h>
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

typedef struct compare_pool {
    const ds_model *model;
    const ds_compare_entry *dampers;
    size_t n;
    const ds_road *road;
    const ds_sim_options *sim;
    const ds_metric *metrics;
    size_t n_metrics;
    double *slot_values; /* n * n_metrics, damper-major, one slot per damper */
    ds_error *errs;
    ds_status *status;
    pthread_mutex_t lock;
    size_t next;
} compare_pool;

static void *compare_worker(void *arg)
{
    compare_pool *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        size_t d = p->next < p->n ? p->next++ : p->n;
        pthread_mutex_unlock(&p->lock);
        if (d >= p->n) {
            return NULL;
        }
        ds_damper at[DS_MAX_MOUNTS];
        for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
            at[j] = p->dampers[d].damper;
        }
        ds_error_clear(&p->errs[d]);
        p->status[d] = ds_metrics_evaluate(p->model, at, p->model->n_mounts, p->road, p->sim, p->metrics,
                                           p->n_metrics, p->slot_values + d * p->n_metrics, &p->errs[d]);
    }
}

ds_status ds_compare_run(const ds_vehicle *vehicle, const ds_compare_entry dampers[], size_t n,
                         const ds_road *road, const ds_sim_options *sim, const ds_metric metrics[],
                         size_t n_metrics, unsigned threads, ds_compare_result **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "out", NAN, "output pointer must not be NULL");
    }
    *out = NULL;
    if (vehicle == NULL || dampers == NULL || road == NULL || sim == NULL || metrics == NULL) {
        return ds_error_set(err, DS_EINVAL, "compare", NAN, "ds_compare_run: NULL argument");
    }
    if (n < 2 || n > DS_COMPARE_MAX_DAMPERS) {
        return ds_error_set(err, DS_EINVAL, "dampers", (double)n, "%zu dampers: a comparison takes 2 to %d", n,
                            DS_COMPARE_MAX_DAMPERS);
    }
    if (n_metrics == 0 || n_metrics > DS_METRICS_MAX) {
        return ds_error_set(err, DS_EINVAL, "metrics", (double)n_metrics, "%zu metrics: accepted 1 to %d",
                            n_metrics, DS_METRICS_MAX);
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < i; j++) {
            if (strcmp(dampers[i].name, dampers[j].name) == 0) {
                return ds_error_set(err, DS_EINVAL, "dampers", NAN, "damper name '%s' is given twice",
                                    dampers[i].name);
            }
        }
    }
    ds_model model;
    ds_status st = ds_model_build(&model, vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    ds_compare_result *r = calloc(1, sizeof *r);
    compare_pool p;
    memset(&p, 0, sizeof p);
    if (r) {
        r->n_dampers = n;
        r->n_metrics = n_metrics;
        r->dampers = malloc(n * sizeof *r->dampers);
        r->metrics = malloc(n_metrics * sizeof *r->metrics);
        r->values = malloc(n * n_metrics * sizeof *r->values);
        r->relative_pct = malloc(n * n_metrics * sizeof *r->relative_pct);
        r->best = malloc(n_metrics * sizeof *r->best);
    }
    p.slot_values = malloc(n * n_metrics * sizeof *p.slot_values);
    p.errs = calloc(n, sizeof *p.errs);
    p.status = calloc(n, sizeof *p.status);
    if (!r || !r->dampers || !r->metrics || !r->values || !r->relative_pct || !r->best || !p.slot_values ||
        !p.errs || !p.status) {
        ds_compare_result_free(r);
        free(p.slot_values);
        free(p.errs);
        free(p.status);
        return ds_error_set(err, DS_ENOMEM, "dampers", (double)n, "out of memory comparing %zu dampers", n);
    }
    memcpy(r->dampers, dampers, n * sizeof *dampers);
    memcpy(r->metrics, metrics, n_metrics * sizeof *metrics);
    p.model = &model;
    p.dampers = dampers;
    p.n = n;
    p.road = road;
    p.sim = sim;
    p.metrics = metrics;
    p.n_metrics = n_metrics;
    pthread_mutex_init(&p.lock, NULL);
    unsigned nt = threads;
    if (nt == 0) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        nt = cores > 0 ? (unsigned)cores : 1u;
    }
    if (nt > n) {
        nt = (unsigned)n;
    }
    pthread_t tid[DS_COMPARE_MAX_DAMPERS];
    unsigned started = 0;
    for (unsigned t = 0; t + 1 < nt; t++) {
        if (pthread_create(&tid[t], NULL, compare_worker, &p) != 0) {
            break;
        }
        started++;
    }
    compare_worker(&p);
    for (unsigned t = 0; t < started; t++) {
        pthread_join(tid[t], NULL);
    }
    pthread_mutex_destroy(&p.lock);
    for (size_t d = 0; d < n; d++) {
        if (p.status[d] != DS_OK) {
            st = p.status[d];
            if (err) {
                *err = p.errs[d];
                char prefix[DS_COMPARE_NAME_MAX + 16];
                snprintf(prefix, sizeof prefix, "damper %s", dampers[d].name);
                ds_error_prefix(err, prefix);
            }
            break;
        }
    }
    if (st == DS_OK) {
        for (size_t m = 0; m < n_metrics; m++) {
            const double base = p.slot_values[m];
            size_t best = DS_COMPARE_NO_BEST;
            for (size_t d = 0; d < n; d++) {
                const double v = p.slot_values[d * n_metrics + m];
                r->values[m * n + d] = v;
                r->relative_pct[m * n + d] =
                    (base != 0.0 && isfinite(base) && isfinite(v)) ? 100.0 * (v - base) / fabs(base) : NAN;
                /* Smallest magnitude wins: calmer body, less travel, lower force; ties go to the first. */
                if (metrics[m].best == DS_BEST_LOWER && isfinite(v) &&
                    (best == DS_COMPARE_NO_BEST || fabs(v) < fabs(p.slot_values[best * n_metrics + m]))) {
                    best = d;
                }
            }
            if (isfinite(base)) {
                r->relative_pct[m * n] = 0.0;
            }
            r->best[m] = best;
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
