/* doe.c: `dampspec serve`'s DoE endpoint (POST /api/doe and doe jobs): the request's car, base damper and
 * one road input with the DoE's own keys (factor, response, center, threads), read with the library's
 * parsers as `dampspec doe` reads its flags, run with ds_doe_simulate_mounts; the answer is ds_json_doe,
 * what `dampspec doe --json` prints.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/doe.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>
#include <dampspec/metric.h>

#include "design.h"
#include "request.h"

static void reply_err(serve_reply *out, const ds_error *err)
{
    serve_reply_error(out, err->code == DS_ENOMEM ? 500 : 400, err->param, err->msg);
}

/* A DoE request read: what ds_doe_simulate_mounts takes. */
typedef struct doe_args {
    serve_request r;
    ds_doe_factor factors[DS_DOE_MAX_FACTORS];
    size_t n_factors;
    ds_metric *responses; /* DS_METRICS_MAX, malloc'd */
    size_t n_responses;
    ds_doe_options opt;
} doe_args;

static void doe_args_free(doe_args *a)
{
    free(a->responses);
    serve_request_free(&a->r);
}

/* Read req into *a: 0, or -1 after a 400 / 500 reply (nothing left to free). */
static int doe_read(serve_state *s, const json_t *req, doe_args *a, serve_reply *out)
{
    json_t *rest = json_deep_copy(req);
    static const char *const own[] = {"factor", "response", "center", "threads", NULL};
    for (size_t i = 0; own[i] != NULL; i++) {
        json_object_del(rest, own[i]);
    }
    memset(a, 0, sizeof *a);
    ds_error err;
    ds_error_clear(&err);
    ds_status st = serve_request_read(rest, SERVE_KEYS_CAR | SERVE_KEYS_INPUT, s->temp_dir, &a->r, &err);
    json_decref(rest);
    if (st != DS_OK) {
        reply_err(out, &err);
        return -1;
    }
    serve_request *const r = &a->r;
    ds_doe_factor *const factors = a->factors;
    size_t n_factors = 0, n_responses = 0;
    ds_metric *responses = NULL;
    const json_t *fl = json_object_get(req, "factor"), *rl = json_object_get(req, "response");
    const json_t *center = json_object_get(req, "center"), *threads = json_object_get(req, "threads");
    if (!r->road_given) {
        serve_reply_error(out, 400, "step", "a DoE needs a road input: step A (m) | sweep F0:F1:T with amplitude or velocity");
        goto done;
    }
    if (!json_is_array(fl) || json_array_size(fl) == 0 || json_array_size(fl) > DS_DOE_MAX_FACTORS) {
        serve_reply_error(out, 400, "factor", "factor: a list of 1 to 10 factors NAME=LOW:HIGH (ls, hs, knee, ms, ...)");
        goto done;
    }
    for (size_t i = 0; i < json_array_size(fl); i++) {
        const json_t *v = json_array_get(fl, i);
        if (!json_is_string(v) || ds_doe_factor_parse(json_string_value(v), r->vehicle.kind, &factors[i], &err) != DS_OK) {
            if (!json_is_string(v)) {
                ds_error_set(&err, DS_EINVAL, "factor", NAN, "factor[%zu]: must be NAME=LOW:HIGH", i);
            }
            snprintf(err.param, sizeof err.param, "factor");
            reply_err(out, &err);
            goto done;
        }
        n_factors++;
    }
    if (ds_doe_factors_check(factors, n_factors, &err) != DS_OK) {
        snprintf(err.param, sizeof err.param, "factor");
        reply_err(out, &err);
        goto done;
    }
    if (r->road.kind == DS_ROAD_SWEEP && !r->duration_given) {
        r->sim.duration = DS_METRICS_DURATION_AUTO;
    }
    responses = malloc(DS_METRICS_MAX * sizeof *responses);
    if (responses == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
        goto done;
    }
    if (rl == NULL) {
        n_responses = ds_metrics_default(&r->model, &r->road, responses, DS_METRICS_MAX);
        n_responses = n_responses > DS_METRICS_MAX ? DS_METRICS_MAX : n_responses;
    } else if (!json_is_array(rl) || json_array_size(rl) > DS_METRICS_MAX) {
        serve_reply_error(out, 400, "response", "response: a list of metrics CHANNEL.KEY[@LO:HI]");
        goto done;
    } else {
        for (size_t i = 0; i < json_array_size(rl); i++) {
            const json_t *v = json_array_get(rl, i);
            if (!json_is_string(v) ||
                ds_metric_grammar_parse_run(json_string_value(v), &r->model, &r->road, &responses[i], &err) != DS_OK) {
                if (!json_is_string(v)) {
                    ds_error_set(&err, DS_EINVAL, "response", NAN, "response[%zu]: must be a metric's text", i);
                }
                snprintf(err.param, sizeof err.param, "response");
                reply_err(out, &err);
                goto done;
            }
            n_responses++;
        }
    }
    if (n_responses == 0) {
        serve_reply_error(out, 400, "response", "no default response fits this load case; give response");
        goto done;
    }
    for (size_t i = 0; i < n_responses; i++) {
        if (responses[i].has_band && responses[i].hi_hz > 0.5 * r->sim.rate) {
            serve_reply_error(out, 400, "response", "a response's band edge lies above the Nyquist frequency rate / 2");
            goto done;
        }
    }
    ds_doe_options *const o = &a->opt;
    ds_doe_options_default(o);
    if (center != NULL && !json_is_boolean(center)) {
        serve_reply_error(out, 400, "center", "center: true or false");
        goto done;
    }
    o->center = center != NULL && json_is_true(center);
    o->memory_budget = r->sim.max_bytes; /* the request's max-memory (0: the shared default) */
    if (threads != NULL) {
        double x = json_is_number(threads) ? json_number_value(threads) : -1.0;
        if (!(x >= 0.0 && x <= 256.0 && x == floor(x))) {
            serve_reply_error(out, 400, "threads", "threads: a whole number from 0 (every core) to 256");
            goto done;
        }
        o->threads = (unsigned)x;
    }
    a->n_factors = n_factors;
    a->responses = responses;
    a->n_responses = n_responses;
    return 0;
done:
    free(responses);
    serve_request_free(r);
    memset(a, 0, sizeof *a);
    return -1;
}

int serve_doe_check(serve_state *s, const json_t *req, serve_reply *out)
{
    doe_args *a = malloc(sizeof *a);
    if (a == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
        return -1;
    }
    const int rc = doe_read(s, req, a, out);
    if (rc == 0) {
        doe_args_free(a);
    }
    free(a);
    return rc;
}

void serve_api_doe(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_doe_run(s, req, NULL, out);
}

void serve_doe_run(serve_state *s, const json_t *req, const serve_watch *w, serve_reply *out)
{
    doe_args *a = malloc(sizeof *a);
    if (a == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
        return;
    }
    if (doe_read(s, req, a, out) != 0) {
        free(a);
        return;
    }
    if (w != NULL) {
        a->opt.progress = w->progress;
        a->opt.progress_user = w->user;
        a->opt.cancel = w->cancel;
        a->opt.cancel_user = w->user;
    }
    const serve_request *r = &a->r;
    ds_error err;
    ds_error_clear(&err);
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        dampers[j] = r->dampers[j]; /* the base curve, or a mount-damper's */
    }
    ds_doe_result *res = NULL;
    if (ds_doe_simulate_mounts(a->factors, a->n_factors, &r->vehicle, dampers, r->model.n_mounts, &r->road, &r->sim, a->responses,
                               a->n_responses, &a->opt, &res, &err) != DS_OK) {
        reply_err(out, &err);
        goto done;
    }
    char spec[256];
    ds_damper_spec_format(&r->damper, spec, sizeof spec);
    json_t *root = ds_json_doe(r->model.kind, spec, ds_json_input(NULL, &r->road, &r->sim, 0), res);
    ds_doe_result_free(res);
    char *text = root ? ds_json_dumps(root, 2) : NULL;
    json_decref(root);
    size_t len = text ? strlen(text) : 0;
    char *body = text ? realloc(text, len + 2) : NULL;
    if (body == NULL) {
        free(text);
        serve_reply_error(out, 500, NULL, "out of memory writing JSON");
    } else {
        body[len] = '\n';
        body[len + 1] = '\0';
        out->status = 200;
        out->type = "application/json";
        out->body = body;
        out->len = len + 1;
    }
done:
    doe_args_free(a);
    free(a);
}
