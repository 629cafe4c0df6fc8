/* design.c: the design endpoint of `dampspec serve` (design.h): the problem is filled as `dampspec
 * design` fills it from its flags (one INPUT named after its kind; a sweep without a duration records
 * each run's own ring-out), with ds_design_free_parse, ds_design_target_parse and the metric grammar.
 * SPDX-License-Identifier: MIT */
#include "design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/design.h>
#include <dampspec/design_io.h>
#include <dampspec/json.h>
#include <dampspec/metric.h>

#include "request.h"

static int fail(serve_reply *out, const ds_error *err)
{
    serve_reply_error(out, err->code == DS_ENOMEM ? 500 : 400, err->param, err->msg);
    return -1;
}

static int bad(serve_reply *out, const char *field, const char *msg)
{
    serve_reply_error(out, 400, field, msg);
    return -1;
}

/* A key holding one string or a list of strings: how many (at most cap written), -1 for a wrong type. */
static int strings(const json_t *root, const char *key, const char *out[], size_t cap)
{
    const json_t *v = json_object_get(root, key);
    if (v == NULL) {
        return 0;
    }
    if (json_is_string(v)) {
        out[0] = json_string_value(v);
        return 1;
    }
    if (!json_is_array(v) || json_array_size(v) > cap) {
        return -1;
    }
    for (size_t i = 0; i < json_array_size(v); i++) {
        if (!json_is_string(json_array_get(v, i))) {
            return -1;
        }
        out[i] = json_string_value(json_array_get(v, i));
    }
    return (int)json_array_size(v);
}

static int count(const json_t *root, const char *key, size_t lo, size_t hi, size_t *out, serve_reply *o)
{
    const json_t *v = json_object_get(root, key);
    if (v == NULL) {
        return 0;
    }
    double x = json_is_number(v) ? json_number_value(v) : NAN;
    if (!(x >= (double)lo && x <= (double)hi && x == floor(x))) {
        char msg[160];
        snprintf(msg, sizeof msg, "%s: must be a whole number from %zu to %zu", key, lo, hi);
        return bad(o, key, msg);
    }
    *out = (size_t)x;
    return 0;
}

/* Fill *p from the request: 0, or -1 after the reply. */
static int problem(serve_state *s, const json_t *req, ds_design_problem *p, serve_reply *out)
{
    json_t *rest = json_deep_copy(req);
    static const char *const own[] = {"free",   "target", "minimize", "maximize", "pareto",
                                      "points", "seed",   "budget",   "threads",  NULL};
    for (size_t i = 0; own[i] != NULL; i++) {
        json_object_del(rest, own[i]);
    }
    serve_request r;
    ds_error err;
    ds_error_clear(&err);
    ds_status st = serve_request_read(rest, SERVE_KEYS_CAR | SERVE_KEYS_INPUT, s->temp_dir, &r, &err);
    json_decref(rest);
    if (st != DS_OK) {
        return fail(out, &err);
    }
    if (r.any_mount_given) {
        serve_request_free(&r);
        return bad(out, "mount-damper", "mount-damper does not apply to a design: it keeps one curve at every mount");
    }
    ds_design_problem_init(p);
    p->vehicle = r.vehicle;
    p->base = r.damper;
    if (!r.road_given) {
        serve_request_free(&r);
        return bad(out, "step", "a design needs a road input: step A (m) | sweep F0:F1:T with amplitude or velocity");
    }
    snprintf(p->loads[0].name, sizeof p->loads[0].name, "%s", r.road.kind == DS_ROAD_STEP ? "step" : "sweep");
    p->loads[0].road = r.road;
    p->loads[0].sim = r.sim;
    if (r.road.kind == DS_ROAD_SWEEP && !r.duration_given) {
        p->loads[0].sim.duration = DS_METRICS_DURATION_AUTO;
    }
    p->n_loads = 1;
    const ds_model model = r.model;
    serve_request_free(&r);

    const char *list[DS_DESIGN_MAX_TARGETS + 1];
    int n = strings(req, "free", list, DS_DESIGN_MAX_FREE);
    if (n <= 0) {
        return bad(out, "free", "free: one or a list of up to 10 free variables NAME=LO:HI (ls, hs, knee, ...)");
    }
    for (int k = 0; k < n; k++) {
        if (ds_design_free_parse(list[k], model.kind, &p->free[k], &err) != DS_OK) {
            ds_error_prefix(&err, "free");
            snprintf(err.param, sizeof err.param, "free");
            return fail(out, &err);
        }
    }
    p->n_free = (size_t)n;
    if (ds_doe_factors_check(p->free, p->n_free, &err) != DS_OK) {
        snprintf(err.param, sizeof err.param, "free");
        return fail(out, &err);
    }
    const char *names[1] = {p->loads[0].name};
    ds_road roads[1] = {p->loads[0].road};
    ds_metric_context ctx = {&model, &p->base, names, roads, 1, 1, 1};
    n = strings(req, "target", list, DS_DESIGN_MAX_TARGETS);
    if (n < 0) {
        return bad(out, "target", "target: one or a list of up to 32 targets 'METRIC OP VALUE'");
    }
    for (int k = 0; k < n; k++) {
        if (ds_design_target_parse("target", list[k], &ctx, &p->targets[k], &err) != DS_OK) {
            return fail(out, &err);
        }
    }
    p->n_targets = (size_t)n;
    const json_t *mn = json_object_get(req, "minimize"), *mx = json_object_get(req, "maximize"),
                 *pa = json_object_get(req, "pareto");
    if ((mn != NULL) + (mx != NULL) + (pa != NULL) > 1) {
        return bad(out, "minimize", "minimize, maximize and pareto are alternatives: give one objective");
    }
    const json_t *obj = mn ? mn : mx ? mx : pa;
    const char *key = mn ? "minimize" : mx ? "maximize" : "pareto";
    if (obj != NULL && !json_is_string(obj)) {
        return bad(out, key, "the objective must be a metric's text");
    }
    if (obj != NULL) {
        const char *text = json_string_value(obj);
        p->goal = mn ? DS_DESIGN_MINIMIZE : mx ? DS_DESIGN_MAXIMIZE : DS_DESIGN_PARETO;
        char first[256];
        const char *second = NULL;
        if (pa != NULL) {
            const char *comma = strchr(text, ',');
            if (comma == NULL || comma == text || comma[1] == '\0' || (size_t)(comma - text) >= sizeof first) {
                return bad(out, "pareto", "pareto: expected METRIC1,METRIC2");
            }
            snprintf(first, sizeof first, "%.*s", (int)(comma - text), text);
            second = comma + 1;
        } else {
            snprintf(first, sizeof first, "%s", text);
        }
        if (ds_metric_grammar_parse(first, &ctx, &p->objective[0], &err) != DS_OK ||
            (second != NULL && ds_metric_grammar_parse(second, &ctx, &p->objective[1], &err) != DS_OK)) {
            ds_error_prefix(&err, key);
            snprintf(err.param, sizeof err.param, "%s", key);
            return fail(out, &err);
        }
    }
    size_t seed = 1, threads = 0;
    if (count(req, "points", 2, DS_DESIGN_MAX_PARETO, &p->pareto_points, out) != 0 ||
        count(req, "seed", 0, 4294967295u, &seed, out) != 0 ||
        count(req, "budget", 10, SERVE_DESIGN_MAX_BUDGET, &p->budget, out) != 0 ||
        count(req, "threads", 0, 256, &threads, out) != 0) {
        return -1;
    }
    p->seed = (unsigned long)seed;
    p->threads = (unsigned)threads;
    if (ds_design_check(p, &err) != DS_OK) {
        return fail(out, &err);
    }
    return 0;
}

int serve_design_check(serve_state *s, const json_t *req, serve_reply *out)
{
    ds_design_problem *p = malloc(sizeof *p);
    if (p == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
        return -1;
    }
    int rc = problem(s, req, p, out);
    free(p);
    return rc;
}

void serve_api_design(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_design_run(s, req, NULL, out);
}

void serve_design_run(serve_state *s, const json_t *req, const serve_watch *w, serve_reply *out)
{
    ds_design_problem *p = malloc(sizeof *p);
    if (p == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
        return;
    }
    if (problem(s, req, p, out) != 0) {
        free(p);
        return;
    }
    if (w != NULL) {
        p->progress = w->progress;
        p->cancel = w->cancel;
        p->watch_user = w->user;
    }
    ds_design_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    if (ds_design_run(p, &r, &err) != DS_OK) {
        serve_reply_error(out, (err.code == DS_EINVAL || err.code == DS_ETOOBIG) ? 400 : 500, err.param, err.msg);
    } else {
        /* A design that cannot meet every target is still an answer (the CLI's exit 3): the document says
           so under "infeasible". */
        json_t *root = ds_design_json(p, r);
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
    }
    free(r);
    free(p);
}
