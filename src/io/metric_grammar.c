/* metric_grammar.c: the one metric grammar (metric.h): an optional load-case prefix, then a modal
 * metric (MODE.zeta, MODE.f_n, MODE.omega_n, MODE.zeta_eq), a run metric of the catalogue (metrics.h,
 * ds_metric_parse), or (extension point) a ride metric. Unknown names get the closest known ones by
 * edit distance.
 * SPDX-License-Identifier: MIT */
#include <dampspec/metric.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/modes.h>
#include <dampspec/suggest.h>

#define NAME_LEN (DS_METRIC_NAME_MAX + 48)

static const char *const modal_keys[] = {"zeta", "f_n", "omega_n"};
#define N_MODAL_KEYS (sizeof modal_keys / sizeof modal_keys[0])

ds_status ds_metric_grammar_parse_run(const char *text, const ds_model *model, const ds_road *road, ds_metric *out,
                                      ds_error *err)
{
    return ds_metric_parse(text, model, road, out, err);
}

/* Oscillatory mode labels of the base car. */
static size_t mode_labels(const ds_metric_context *ctx, const char *labels[], size_t cap)
{
    if (ctx->model == NULL || ctx->base == NULL) {
        return 0;
    }
    ds_damper d[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        d[j] = *ctx->base;
    }
    ds_modes modes;
    if (ds_modes_compute(ctx->model, d, ctx->model->n_mounts, &modes, NULL) != DS_OK) {
        return 0;
    }
    size_t n = 0;
    for (size_t i = 0; i < modes.n && n < cap; i++) {
        if (modes.mode[i].oscillatory) {
            labels[n++] = modes.mode[i].label;
        }
    }
    return n;
}

size_t ds_metric_grammar_names(const ds_metric_context *ctx, char (*names)[NAME_LEN], size_t cap)
{
    size_t total = 0;
    if (ctx == NULL) {
        return 0;
    }
    if (ctx->allow_modal) {
        const char *labels[DS_MAX_STATE];
        size_t nl = mode_labels(ctx, labels, DS_MAX_STATE);
        for (size_t i = 0; i < nl; i++) {
            for (size_t k = 0; k < N_MODAL_KEYS; k++, total++) {
                if (total < cap) {
                    snprintf(names[total], NAME_LEN, "%s.%s", labels[i], modal_keys[k]);
                }
            }
        }
    }
    ds_metric *all = malloc(DS_METRICS_MAX * sizeof *all);
    if (all == NULL) {
        return total;
    }
    for (size_t l = 0; l < ctx->n_loads; l++) {
        size_t n = ds_metrics_all(ctx->model, &ctx->roads[l], all, DS_METRICS_MAX);
        n = n > DS_METRICS_MAX ? DS_METRICS_MAX : n;
        for (size_t i = 0; i < n; i++, total++) {
            /* one load case: the name with and without its (optional) prefix */
            if (ctx->n_loads == 1) {
                if (total < cap) {
                    snprintf(names[total], NAME_LEN, "%s", all[i].name);
                }
                total++;
            }
            if (total < cap) {
                snprintf(names[total], NAME_LEN, "%s.%s", ctx->load_names[l], all[i].name);
            }
        }
    }
    free(all);
    return total;
}


/* "close ones: a, b, c" (the names within a third of the text's length, at most 5, nearest first), or
 * "" when none is close. */
static void close_names(const ds_metric_context *ctx, const char *text, char *buf, size_t len)
{
    buf[0] = '\0';
    const size_t cap = 2048;
    char (*names)[NAME_LEN] = malloc(cap * sizeof *names);
    if (names == NULL) {
        return;
    }
    size_t n = ds_metric_grammar_names(ctx, names, cap);
    n = n > cap ? cap : n;
    size_t limit = strlen(text) / 3 + 1;
    size_t best_i[5], best_d[5], nb = 0;
    for (size_t i = 0; i < n; i++) {
        size_t d = ds_edit_distance(text, names[i]);
        if (d > limit) {
            continue;
        }
        size_t pos = nb;
        while (pos > 0 && best_d[pos - 1] > d) {
            pos--;
        }
        if (pos >= 5) {
            continue;
        }
        size_t end = nb < 5 ? nb : 4;
        for (size_t k = end; k > pos; k--) {
            best_i[k] = best_i[k - 1];
            best_d[k] = best_d[k - 1];
        }
        best_i[pos] = i;
        best_d[pos] = d;
        nb = nb < 5 ? nb + 1 : 5;
    }
    size_t used = 0;
    for (size_t k = 0; k < nb && used < len; k++) {
        used += (size_t)snprintf(buf + used, len - used, "%s%s", k ? ", " : "close ones: ", names[best_i[k]]);
    }
    free(names);
}

/* The ride family: LOAD.ride.KEY, LOAD.tyre.KEY. The random-road ride metrics plug in here (parse the
 * key, set out->kind = DS_DMETRIC_RIDE, out->key, out->unit; design.c evaluates DS_DMETRIC_RIDE).
 * Returns 1 when text belongs to the family (then *st is the outcome), else 0. */
static int family_ride(const char *rest, const ds_metric_context *ctx, const char *text, ds_design_metric *out,
                       ds_status *st, ds_error *err)
{
    /* The ride metrics (ride.aw, ride.vdv, ride.mtvv, ride.crest, tyre.dlc, tyre.min_load, travel.rms) are run
     * metrics of the catalogue (metrics.h, DS_METRIC_RIDE): they go the run-metric way. */
    (void)rest;
    (void)ctx;
    (void)text;
    (void)out;
    (void)st;
    (void)err;
    return 0;
}

static int find_load(const ds_metric_context *ctx, const char *text, size_t *load, const char **rest)
{
    for (size_t l = 0; l < ctx->n_loads; l++) {
        size_t n = strlen(ctx->load_names[l]);
        if (n > 0 && strncmp(text, ctx->load_names[l], n) == 0 && text[n] == '.' && text[n + 1] != '\0') {
            *load = l;
            *rest = text + n + 1;
            return 1;
        }
    }
    return 0;
}

/* MODE.KEY with KEY a modal key: 1 and fills out (kind, mode, key); 0 when not modal. */
static int modal_form(const char *rest, const char **key_out, char *mode, size_t mode_len)
{
    const char *dot = strrchr(rest, '.');
    if (dot == NULL || dot == rest || strchr(rest, '@') != NULL) {
        return 0;
    }
    const char *key = dot + 1;
    int known = strcmp(key, "zeta_eq") == 0;
    for (size_t k = 0; k < N_MODAL_KEYS; k++) {
        known |= strcmp(key, modal_keys[k]) == 0;
    }
    if (!known || (size_t)(dot - rest) >= mode_len || memchr(rest, '.', (size_t)(dot - rest)) != NULL) {
        return 0;
    }
    memcpy(mode, rest, (size_t)(dot - rest));
    mode[dot - rest] = '\0';
    *key_out = key;
    return 1;
}

ds_status ds_metric_grammar_parse(const char *text, const ds_metric_context *ctx, ds_design_metric *out,
                                  ds_error *err)
{
    if (text == NULL || ctx == NULL || out == NULL || ctx->model == NULL) {
        return ds_error_set(err, DS_EINVAL, "metric", NAN, "ds_metric_grammar_parse: NULL argument");
    }
    ds_design_metric m;
    memset(&m, 0, sizeof m);
    size_t load = 0;
    const char *rest = text;
    int prefixed = find_load(ctx, text, &load, &rest);
    ds_status st = DS_OK;
    if (family_ride(rest, ctx, text, &m, &st, err)) {
        return st;
    }
    char mode[32];
    const char *key = NULL;
    if (ctx->allow_modal && modal_form(rest, &key, mode, sizeof mode)) {
        const char *labels[DS_MAX_STATE];
        size_t nl = mode_labels(ctx, labels, DS_MAX_STATE);
        int found = 0;
        char list[256] = "";
        size_t used = 0;
        for (size_t i = 0; i < nl; i++) {
            found |= strcmp(labels[i], mode) == 0;
            used += (size_t)snprintf(list + used, used < sizeof list ? sizeof list - used : 0, "%s%s", i ? ", " : "",
                                     labels[i]);
        }
        if (!found) {
            return ds_error_set(err, DS_EINVAL, "metric", NAN, "metric '%s': unknown mode '%s' for %s; accepted: %s",
                                text, mode, ds_model_kind_name(ctx->model->kind), list);
        }
        if (strcmp(key, "zeta_eq") == 0) {
            /* The effective zeta needs a sweep load case: the one named, or the only sweep. */
            if (!prefixed) {
                size_t sweeps = 0;
                for (size_t l = 0; l < ctx->n_loads; l++) {
                    if (ctx->roads[l].kind == DS_ROAD_SWEEP) {
                        load = l;
                        sweeps++;
                    }
                }
                if (sweeps != 1) {
                    return ds_error_set(err, DS_EINVAL, "metric", NAN,
                                        "metric '%s': the effective zeta is read from a sweep load case; %s", text,
                                        sweeps == 0 ? "add one (--load NAME=sweep:F0:F1:T,velocity=V)"
                                                    : "name it: LOAD.MODE.zeta_eq");
                }
            } else if (ctx->roads[load].kind != DS_ROAD_SWEEP) {
                return ds_error_set(err, DS_EINVAL, "metric", NAN,
                                    "metric '%s': load case %s is not a sweep; the effective zeta needs one", text,
                                    ctx->load_names[load]);
            }
            if (strcmp(mode, "body") != 0 && strcmp(mode, "wheel_hop") != 0) {
                return ds_error_set(err, DS_EINVAL, "metric", NAN,
                                    "metric '%s': zeta_eq is defined for body and wheel_hop", text);
            }
            m.kind = DS_DMETRIC_EQUIV;
            m.load = load;
            snprintf(m.name, sizeof m.name, "%s.%s.zeta_eq", ctx->load_names[load], mode);
        } else {
            if (prefixed) {
                return ds_error_set(err, DS_EINVAL, "metric", NAN,
                                    "metric '%s': a modal metric belongs to the car, not to a load case; write %s",
                                    text, rest);
            }
            m.kind = DS_DMETRIC_MODAL;
            snprintf(m.name, sizeof m.name, "%s.%s", mode, key);
            snprintf(m.unit, sizeof m.unit, "%s",
                     strcmp(key, "f_n") == 0 ? "Hz" : strcmp(key, "omega_n") == 0 ? "rad/s" : "");
        }
        snprintf(m.mode, sizeof m.mode, "%s", mode);
        snprintf(m.key, sizeof m.key, "%s", key);
        *out = m;
        return DS_OK;
    }
    if (!prefixed && ctx->n_loads != 1) {
        char hint[512];
        close_names(ctx, text, hint, sizeof hint);
        if (ctx->n_loads == 0) {
            return ds_error_set(err, DS_EINVAL, "metric", NAN,
                                "metric '%s' is not a modal metric and there is no load case for it (--load "
                                "NAME=CASE)%s%s",
                                text, hint[0] ? "; " : "", hint);
        }
        return ds_error_set(err, DS_EINVAL, "metric", NAN, "metric '%s': name its load case (LOAD.%s)%s%s", text, text,
                            hint[0] ? "; " : "", hint);
    }
    ds_error inner;
    ds_error_clear(&inner);
    st = ds_metric_parse(rest, ctx->model, &ctx->roads[load], &m.run, &inner);
    if (st != DS_OK) {
        if (ctx->suggest) {
            char hint[512];
            close_names(ctx, text, hint, sizeof hint);
            if (hint[0] != '\0') {
                return ds_error_set(err, DS_EINVAL, "metric", NAN, "unknown metric '%s'; %s", text, hint);
            }
        }
        if (err != NULL) {
            *err = inner;
        }
        return st;
    }
    m.kind = DS_DMETRIC_RUN;
    m.load = load;
    if (ctx->n_loads > 1 || prefixed) {
        snprintf(m.name, sizeof m.name, "%s.%s", ctx->load_names[load], m.run.name);
    } else {
        snprintf(m.name, sizeof m.name, "%s", m.run.name);
    }
    snprintf(m.unit, sizeof m.unit, "%s", m.run.unit);
    *out = m;
    return DS_OK;
}

