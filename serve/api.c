/* api.c: the endpoints of `dampspec serve` (api.h). Each reads its request with serve_request_read,
 * calls the library function the CLI calls for the same flags, and answers with the io serialiser the
 * CLI prints (json_doc.h), so the two front ends cannot disagree. Endpoints:
 *   GET  /api/info       the study's car, dampers and load cases as request fields; models and limits
 *   POST /api/modes      = dampspec modes --json        POST /api/frf = dampspec frf --json
 *   POST /api/simulate   = dampspec simulate --json     POST /api/channels  recorded channels
 *   POST /api/curve      the damper's F-v curve          POST /api/table     upload a dyno table (CSV)
 *   /api/jobs...         long runs in a worker thread (jobs.c)
 * SPDX-License-Identifier: MIT */
#include "api.h"
#include <dampspec/number_text.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <dampspec/csv.h>
#include <dampspec/equiv.h>
#include <dampspec/equiv_doc.h>
#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>
#include <dampspec/metrics.h>
#include <dampspec/sweep.h>

#include "design.h"
#include "jobs.h"
#include "request.h"

void serve_reply_error(serve_reply *out, unsigned status, const char *field, const char *msg)
{
    json_t *o = json_object();
    json_object_set_new(o, "error", json_string(msg));
    if (field != NULL && field[0] != '\0') {
        json_object_set_new(o, "field", json_string(field));
    }
    out->status = status;
    out->type = "application/json";
    out->body = ds_json_dumps(o, 2);
    json_decref(o);
    out->len = out->body ? strlen(out->body) : 0;
}

/* The CLI's --json output of root: ds_json_dumps(root, indent) and a newline (indent 2, as the CLI prints;
 * answers no command prints are sent on one line, indent 0, a third of the bytes). Takes root. */
static void reply_json_indent(serve_reply *out, json_t *root, int indent)
{
    char *text = root != NULL ? ds_json_dumps(root, indent) : NULL;
    json_decref(root);
    if (text == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory writing JSON");
        return;
    }
    size_t n = strlen(text);
    char *body = realloc(text, n + 2);
    if (body == NULL) {
        free(text);
        serve_reply_error(out, 500, NULL, "out of memory writing JSON");
        return;
    }
    body[n] = '\n';
    body[n + 1] = '\0';
    out->status = 200;
    out->type = "application/json";
    out->body = body;
    out->len = n + 1;
}

static void reply_json(serve_reply *out, json_t *root)
{
    reply_json_indent(out, root, 2);
}

static void reply_status(serve_reply *out, const ds_error *err)
{
    const int bad = err->code == DS_EINVAL || err->code == DS_EPARSE || err->code == DS_ETOOBIG;
    serve_reply_error(out, bad ? 400 : 500, err->param, err->msg[0] ? err->msg : ds_status_str(err->code));
}

/* Parse body as one JSON object (strict: no duplicates, the whole body). NULL after a 400 reply. */
static json_t *parse_body(const char *body, size_t len, serve_reply *out)
{
    if (body == NULL || len == 0) {
        return json_object();
    }
    json_error_t jerr;
    json_t *root = json_loadb(body, len, JSON_REJECT_DUPLICATES | JSON_DECODE_INT_AS_REAL, &jerr);
    if (root == NULL) {
        char msg[300];
        snprintf(msg, sizeof msg, "bad JSON at line %d, column %d: %s", jerr.line, jerr.column, jerr.text);
        serve_reply_error(out, 400, "body", msg);
        return NULL;
    }
    if (!json_is_object(root)) {
        json_decref(root);
        serve_reply_error(out, 400, "body", "the request body must be one JSON object");
        return NULL;
    }
    return root;
}

/* The request's curve at each mount (the base, or its mount-damper). */
static void fill_dampers(const serve_request *r, ds_damper out[DS_MAX_MOUNTS])
{
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        out[j] = r->dampers[j];
    }
}

/* "mount_dampers": {MOUNT: SPEC} when a mount-damper was given, as the CLI adds it (root NULL: nothing). */
static json_t *with_mounts(json_t *root, const serve_request *r)
{
    if (root == NULL || !r->any_mount_given) {
        return root;
    }
    json_t *obj = json_object();
    for (size_t j = 0; obj != NULL && j < r->model.n_mounts; j++) {
        char spec[512];
        ds_damper_spec_format(&r->dampers[j], spec, sizeof spec);
        if (json_object_set_new(obj, r->model.mount[j], json_string(spec)) != 0) {
            json_decref(obj);
            obj = NULL;
        }
    }
    if (obj == NULL || json_object_set_new(root, "mount_dampers", obj) != 0) {
        json_decref(root);
        return NULL;
    }
    return root;
}

/* A copy of req without key (NULL when out of memory: the reply says so). */
static json_t *without(const json_t *req, const char *key, serve_reply *out)
{
    json_t *rest = json_deep_copy(req);
    if (rest == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
        return NULL;
    }
    json_object_del(rest, key);
    return rest;
}

/* = dampspec modes --json; with "equivalent": "harmonic:V" | "gaussian:SIGMA" = modes --equivalent. */
static void api_modes(serve_state *s, const json_t *req, serve_reply *out)
{
    const json_t *eqv = json_object_get(req, "equivalent");
    ds_equiv_kind kind = DS_EQUIV_HARMONIC;
    double level = NAN;
    ds_error err;
    ds_error_clear(&err);
    if (eqv != NULL && (!json_is_string(eqv) || ds_equiv_level_parse("equivalent", json_string_value(eqv), &kind,
                                                                      &level, &err) != DS_OK)) {
        if (!json_is_string(eqv)) {
            ds_error_set(&err, DS_EINVAL, "equivalent", NAN, "equivalent: must be harmonic:V or gaussian:SIGMA (text)");
        }
        reply_status(out, &err);
        return;
    }
    json_t *rest = without(req, "equivalent", out);
    if (rest == NULL) {
        return;
    }
    serve_request r;
    ds_status st = serve_request_read(rest, SERVE_KEYS_CAR, s->temp_dir, &r, &err);
    json_decref(rest);
    if (st != DS_OK) {
        reply_status(out, &err);
        return;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    fill_dampers(&r, dampers);
    ds_modes modes, at_zero;
    double c_eq[DS_MAX_MOUNTS] = {0};
    if (ds_modes_compute(&r.model, dampers, r.model.n_mounts, &at_zero, &err) != DS_OK ||
        (eqv != NULL &&
         ds_modes_equivalent(&r.model, dampers, r.model.n_mounts, kind, level, &modes, c_eq, &err) != DS_OK)) {
        reply_status(out, &err);
    } else {
        json_t *root = ds_json_modes_doc(&r.model, &r.damper, eqv != NULL ? &modes : &at_zero);
        if (root != NULL && eqv != NULL &&
            ds_json_modes_equivalent(root, &r.model, kind, level, c_eq, &at_zero, &modes) != 0) {
            json_decref(root);
            root = NULL;
        }
        reply_json(out, with_mounts(root, &r));
    }
    serve_request_free(&r);
}

/* = dampspec frf --json; with "quasi-linear": true and velocity V | amplitude A = frf --quasi-linear. */
static void api_frf(serve_state *s, const json_t *req, serve_reply *out)
{
    const json_t *ql = json_object_get(req, "quasi-linear");
    if (ql != NULL && !json_is_boolean(ql)) {
        serve_reply_error(out, 400, "quasi-linear", "quasi-linear: true or false");
        return;
    }
    const int quasi = ql != NULL && json_is_true(ql);
    if (quasi && (json_object_get(req, "velocity") != NULL) == (json_object_get(req, "amplitude") != NULL)) {
        serve_reply_error(out, 400, "quasi-linear",
                          "quasi-linear needs the road: give one of amplitude A (m) or velocity V (m/s)");
        return;
    }
    json_t *rest = without(req, "quasi-linear", out);
    if (rest == NULL) {
        return;
    }
    serve_request r;
    ds_error err;
    ds_error_clear(&err);
    ds_status st = serve_request_read(rest, SERVE_KEYS_CAR | SERVE_KEYS_GRID | (quasi ? SERVE_KEYS_LAW : 0u),
                                      s->temp_dir, &r, &err);
    json_decref(rest);
    if (st != DS_OK) {
        reply_status(out, &err);
        return;
    }
    const size_t nm = r.model.n_mounts;
    ds_frf_point *pts = malloc(r.n_freq * sizeof *pts);
    double *qbuf = quasi ? malloc(2 * r.n_freq * nm * sizeof *qbuf) : NULL;
    ds_damper dampers[DS_MAX_MOUNTS];
    fill_dampers(&r, dampers);
    int linearised = 0;
    if (pts == NULL || (quasi && qbuf == NULL)) {
        serve_reply_error(out, 500, "points", "out of memory");
    } else if ((quasi ? ds_frf_quasilinear(&r.model, dampers, nm, &r.law, r.freq, r.n_freq, pts, qbuf,
                                           qbuf + r.n_freq * nm, &err)
                      : ds_frf_compute(&r.model, dampers, nm, r.anti_phase, r.freq, r.n_freq, pts, &linearised,
                                       &err)) != DS_OK) {
        reply_status(out, &err);
    } else {
        json_t *root = ds_json_frf_doc(&r.model, &r.damper, pts, r.n_freq, linearised, r.anti_phase);
        if (root != NULL && quasi &&
            ds_json_frf_quasilinear(root, &r.model, &r.law, qbuf, qbuf + r.n_freq * nm, r.n_freq) != 0) {
            json_decref(root);
            root = NULL;
        }
        reply_json(out, with_mounts(root, &r));
    }
    free(qbuf);
    free(pts);
    serve_request_free(&r);
}

/* Read a request with a road input and run it: NULL after the error reply. */
static ds_channels *run(serve_state *s, const json_t *req, unsigned extra, serve_request *r, serve_reply *out)
{
    ds_error err;
    ds_error_clear(&err);
    if (serve_request_read(req, SERVE_KEYS_CAR | SERVE_KEYS_INPUT | extra, s->temp_dir, r, &err) != DS_OK) {
        reply_status(out, &err);
        return NULL;
    }
    if (!r->road_given) {
        serve_request_free(r);
        serve_reply_error(out, 400, "step", "needs a road input: step A (m) | sweep F0:F1:T with amplitude or velocity");
        return NULL;
    }
    if (r->road.kind == DS_ROAD_STEP && !(r->sim.duration * r->sim.rate >= 1.0)) {
        serve_request_free(r);
        serve_reply_error(out, 400, "duration", "a step needs duration x rate >= 1 (at least 2 samples)");
        return NULL;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    fill_dampers(r, dampers);
    ds_channels *ch = NULL;
    if (ds_simulate(&r->model, dampers, r->model.n_mounts, &r->road, &r->sim, &ch, &err) != DS_OK) {
        serve_request_free(r);
        reply_status(out, &err);
        return NULL;
    }
    return ch;
}

static void api_simulate(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_request r;
    ds_channels *ch = run(s, req, 0, &r, out);
    if (ch == NULL) {
        return;
    }
    ds_error err;
    ds_error_clear(&err);
    ds_step_metrics metrics;
    const int is_step = r.road.kind == DS_ROAD_STEP;
    if (is_step && ds_step_metrics_compute(&r.model, ch, r.road.amplitude, &metrics, &err) != DS_OK) {
        reply_status(out, &err);
    } else {
        json_t *root = ds_json_simulate_doc(&r.model, &r.damper, &r.road, &r.sim, ch, is_step ? &metrics : NULL);
        reply_json(out, with_mounts(root, &r));
    }
    ds_channels_free(ch);
    serve_request_free(&r);
}

/* {"rate", "samples", "channels": {"<name>": {"unit", "data": [...]}}}: the named channels (default:
 * time, road, body and wheel displacement, body acceleration, travel, damper velocity and force) of the
 * run, every sample; the same numbers `dampspec simulate --csv` writes. */
static void api_channels(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_request r;
    ds_channels *ch = run(s, req, SERVE_KEYS_CHANNELS, &r, out);
    if (ch == NULL) {
        return;
    }
    static const char *const quarter[] = {"time", "road", "body_displacement", "body_acceleration",
                                          "wheel_displacement", "travel", "damper_velocity", "damper_force"};
    const char *names[DS_MAX_CHANNELS];
    size_t n = r.n_channels;
    if (n == 0) {
        for (size_t i = 0; i < sizeof quarter / sizeof quarter[0]; i++) {
            if (ds_channels_index(ch, quarter[i]) != (size_t)-1) {
                names[n++] = quarter[i];
            }
        }
    } else {
        memcpy(names, r.channels, n * sizeof names[0]);
    }
    json_t *root = json_object();
    json_t *chans = json_object();
    json_object_set_new(root, "rate", ds_json_number(ch->rate));
    json_object_set_new(root, "samples", json_integer((json_int_t)ch->n));
    int bad = 0;
    for (size_t i = 0; i < n && !bad; i++) {
        size_t k = ds_channels_index(ch, names[i]);
        if (k == (size_t)-1) {
            char msg[200];
            snprintf(msg, sizeof msg, "channels: this run has no channel '%.80s'", names[i]);
            serve_reply_error(out, 400, "channels", msg);
            bad = 1;
            break;
        }
        json_t *c = json_object();
        json_object_set_new(c, "unit", json_string(ch->unit[k]));
        json_object_set_new(c, "data", ds_json_array(ch->data + k * ch->n, ch->n));
        json_object_set_new(chans, names[i], c);
    }
    json_object_set_new(root, "channels", chans);
    if (bad) {
        json_decref(root);
    } else {
        reply_json_indent(out, root, 0);
    }
    ds_channels_free(ch);
    serve_request_free(&r);
}

/* POST /api/sweep = `dampspec sweep --json`: the sweep run judged per sector (ds_sweep_run), with the
 * CLI's rules: the sweep's end below rate / 2, the bands checked, a record at least the sweep long
 * (without a duration: the sweep plus its ring-out, ds_metrics_sweep_duration). */
#define SWEEP_MAX_CROSSINGS 100000 /* knee crossings listed per mount, as the CLI lists them */
static void api_sweep(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_request r;
    ds_error err;
    ds_error_clear(&err);
    if (serve_request_read(req, SERVE_KEYS_CAR | SERVE_KEYS_INPUT | SERVE_KEYS_SWEEP, s->temp_dir, &r, &err) !=
        DS_OK) {
        reply_status(out, &err);
        return;
    }
    char msg[300];
    const double nyquist = 0.5 * r.sim.rate;
    ds_damper dampers[DS_MAX_MOUNTS];
    fill_dampers(&r, dampers);
    if (!r.road_given || r.road.kind != DS_ROAD_SWEEP) {
        serve_reply_error(out, 400, "sweep", "sweep needs sweep F0:F1:T (Hz, Hz, s) with amplitude A (m) or velocity V (m/s)");
    } else if (!(r.road.f1_hz < nyquist)) {
        snprintf(msg, sizeof msg, "rate = %g Hz: the sweep's end %g Hz must lie below rate/2 = %g Hz", r.sim.rate,
                 r.road.f1_hz, nyquist);
        serve_reply_error(out, 400, "rate", msg);
    } else if (ds_bandrms_check(&r.bands, nyquist, r.road.f0_hz, r.road.f1_hz, &err) != DS_OK) {
        snprintf(err.param, sizeof err.param, "bands");
        reply_status(out, &err);
    } else if (r.duration_given && r.sim.duration < r.road.sweep_time) {
        snprintf(msg, sizeof msg, "duration %g s: must be >= the sweep time T = %g s", r.sim.duration,
                 r.road.sweep_time);
        serve_reply_error(out, 400, "duration", msg);
    } else {
        if (!r.duration_given) {
            r.sim.duration = ds_metrics_sweep_duration(&r.model, dampers, r.model.n_mounts, &r.road);
        }
        const double samples = floor(r.sim.duration * r.sim.rate + 1e-9) + 1.0;
        ds_sweep_options so;
        ds_sweep_options_default(&so);
        so.spectral = r.spectral;
        so.bands = r.bands;
        so.max_crossings = SWEEP_MAX_CROSSINGS;
        ds_sweep_result *res = NULL;
        if (!(samples <= (double)SERVE_MAX_SAMPLES)) {
            snprintf(msg, sizeof msg, "duration %.6g s at rate %.6g Hz records %.6g samples: at most %u per run",
                     r.sim.duration, r.sim.rate, samples, SERVE_MAX_SAMPLES);
            serve_reply_error(out, 400, "duration", msg);
        } else if (ds_sweep_run(&r.model, dampers, r.model.n_mounts, &r.road, &r.sim, &so, &res, &err) != DS_OK) {
            reply_status(out, &err);
        } else {
            json_t *input = ds_json_input(&r.model, &r.road, &r.sim, res->run->n);
            reply_json(out, with_mounts(ds_json_sweep(&r.model, &r.damper, input, res), &r));
            ds_sweep_result_free(res);
        }
    }
    serve_request_free(&r);
}

/* POST /api/equiv: the quasi-linear response of the car on a sweep road law (ds_frf_quasilinear): {"frf":
 * ds_json_frf of the response per unit road height (linearised false), "v_amp" and "c_eq" per frequency
 * (first mount) [m/s, N s/m], "zeta": {"body", "wheel_hop"}: ds_equiv_zeta_compute's effective damping
 * ratio, peak frequency, amplitudes and half-power reading, "modes": ds_json_modes of the car with the
 * harmonic equivalent at the body peak's damper velocity, "c_eq_body": that coefficient [N s/m]}. */
static json_t *zeta_json(const ds_equiv_zeta *z, size_t mounts)
{
    json_t *o = json_object();
    json_object_set_new(o, "zeta", ds_json_number(z->zeta));
    json_object_set_new(o, "f_peak_hz", ds_json_number(z->f_peak_hz));
    json_object_set_new(o, "peak", ds_json_number(z->peak));
    json_object_set_new(o, "zeta_half_power", ds_json_number(z->zeta_half_power));
    json_object_set_new(o, "f_n", ds_json_number(z->mode.f_n));
    json_object_set_new(o, "v_amp", ds_json_array(z->v_amp, mounts));
    json_object_set_new(o, "c_eq", ds_json_array(z->c_eq, mounts));
    return o;
}

static void api_equiv(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_request r;
    ds_error err;
    ds_error_clear(&err);
    if (serve_request_read(req, SERVE_KEYS_CAR | SERVE_KEYS_GRID | SERVE_KEYS_LAW, s->temp_dir, &r, &err) != DS_OK) {
        reply_status(out, &err);
        return;
    }
    const size_t nm = r.model.n_mounts;
    ds_frf_point *pts = malloc(r.n_freq * sizeof *pts);
    double *v_amp = malloc(r.n_freq * nm * sizeof *v_amp);
    double *c_eq = malloc(r.n_freq * nm * sizeof *c_eq);
    ds_damper dampers[DS_MAX_MOUNTS];
    fill_dampers(&r, dampers);
    json_t *root = NULL;
    if (pts == NULL || v_amp == NULL || c_eq == NULL) {
        serve_reply_error(out, 500, "points", "out of memory");
    } else if (ds_frf_quasilinear(&r.model, dampers, nm, &r.law, r.freq, r.n_freq, pts, v_amp, c_eq, &err) != DS_OK) {
        reply_status(out, &err);
    } else {
        root = json_object();
        json_object_set_new(root, "frf", ds_json_frf(&r.model, pts, r.n_freq, 0));
        double *first = malloc(r.n_freq * sizeof *first);
        if (first != NULL) {
            for (size_t i = 0; i < r.n_freq; i++) {
                first[i] = v_amp[i * nm];
            }
            json_object_set_new(root, "v_amp", ds_json_array(first, r.n_freq));
            for (size_t i = 0; i < r.n_freq; i++) {
                first[i] = c_eq[i * nm];
            }
            json_object_set_new(root, "c_eq", ds_json_array(first, r.n_freq));
            free(first);
        }
        json_t *zeta = json_object();
        static const char *const names[2] = {"body", "wheel_hop"};
        for (int w = 0; w < 2; w++) {
            if (w == 1 && !r.model.has_tyre) {
                continue;
            }
            ds_equiv_zeta z;
            ds_error zerr;
            ds_error_clear(&zerr);
            if (ds_equiv_zeta_compute(&r.model, dampers, nm, &r.law, w ? DS_RESONANCE_WHEEL_HOP : DS_RESONANCE_BODY, &z,
                                      &zerr) == DS_OK) {
                json_object_set_new(zeta, names[w], zeta_json(&z, nm));
                if (w == 0) {
                    ds_modes modes;
                    if (ds_modes_equivalent(&r.model, dampers, nm, DS_EQUIV_HARMONIC, z.v_amp[0], &modes, NULL,
                                            &zerr) == DS_OK) {
                        json_object_set_new(root, "modes", ds_json_modes(&r.model, &modes));
                    }
                    json_object_set_new(root, "c_eq_body", ds_json_number(z.c_eq[0]));
                }
            } else {
                /* an over-damped pair has no peak to read: said, not an error of the request */
                json_t *o = json_object();
                json_object_set_new(o, "zeta", json_null());
                json_object_set_new(o, "reason", json_string(zerr.msg));
                json_object_set_new(zeta, names[w], o);
            }
        }
        json_object_set_new(root, "zeta", zeta);
        reply_json_indent(out, root, 0);
    }
    free(pts);
    free(v_amp);
    free(c_eq);
    serve_request_free(&r);
}

/* The F-v curve on points velocities from -vmax to vmax (ds_damper_force), with its knees and the slope at
 * v = 0 (ds_damper_linearised). */
static json_t *curve_json(const ds_damper *d, double vmax, size_t points)
{
    json_t *root = json_object();
    char spec[256];
    ds_damper_spec_format(d, spec, sizeof spec);
    json_object_set_new(root, "damper", json_string(spec));
    json_object_set_new(root, "kind", json_string(ds_damper_kind_name(d->kind)));
    json_object_set_new(root, "linearised_slope", ds_json_number(ds_damper_linearised(d)));
    json_t *sides = json_object();
    const ds_damper_side *side[2] = {&d->rebound, &d->compression};
    static const char *const names[2] = {"rebound", "compression"};
    for (size_t i = 0; i < 2; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "ls", ds_json_number(side[i]->ls));
        json_object_set_new(o, "hs", ds_json_number(side[i]->hs));
        json_object_set_new(o, "knee", ds_json_number(side[i]->knee));
        json_object_set_new(sides, names[i], o);
    }
    json_object_set_new(root, "sides", sides);
    json_t *v = json_array(), *f = json_array();
    for (size_t i = 0; i < points; i++) {
        double x = -vmax + 2.0 * vmax * (double)i / (double)(points - 1);
        json_array_append_new(v, ds_json_number(x));
        json_array_append_new(f, ds_json_number(ds_damper_force(d, x)));
    }
    json_object_set_new(root, "velocity", v);
    json_object_set_new(root, "force", f);
    return root;
}

static void api_curve(serve_state *s, const json_t *req, serve_reply *out)
{
    serve_request r;
    ds_error err;
    ds_error_clear(&err);
    if (serve_request_read(req, SERVE_KEYS_CAR | SERVE_KEYS_CURVE, s->temp_dir, &r, &err) != DS_OK) {
        reply_status(out, &err);
        return;
    }
    reply_json_indent(out, curve_json(&r.damper, r.vmax, r.curve_points), 0);
    serve_request_free(&r);
}

/* POST /api/table: the body is a dyno table CSV (velocity,force); it is checked with the CLI's reader and
 * kept in the scratch folder as tN.csv, named in the answer for "damper-table": "tN". A table that does
 * not read leaves no file. */
static void api_table(serve_state *s, const char *body, size_t len, serve_reply *out)
{
    if (body == NULL || len == 0) {
        serve_reply_error(out, 400, "body", "the body must be a dyno table CSV (header velocity,force)");
        return;
    }
    char name[SERVE_TABLE_NAME_MAX], tmp[4200], path[4200];
    snprintf(name, sizeof name, "t%u", serve_state_next_table(s));
    snprintf(tmp, sizeof tmp, "%s/%s.upload", s->temp_dir, name);
    snprintf(path, sizeof path, "%s/%s.csv", s->temp_dir, name);
    FILE *f = fopen(tmp, "wb");
    if (f == NULL || fwrite(body, 1, len, f) != len) {
        if (f != NULL) {
            fclose(f);
        }
        unlink(tmp);
        serve_reply_error(out, 500, "body", "cannot store the table in the scratch folder");
        return;
    }
    if (fclose(f) != 0) {
        unlink(tmp);
        serve_reply_error(out, 500, "body", "cannot store the table in the scratch folder");
        return;
    }
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    if (ds_csv_read_damper_table(tmp, &d, &err) != DS_OK) {
        unlink(tmp);
        /* The message names the scratch file; the user knows it as the uploaded table. */
        char msg[300];
        const char *m = strstr(err.msg, ".upload");
        snprintf(msg, sizeof msg, "table%s", m ? m + strlen(".upload") : err.msg);
        serve_reply_error(out, 400, "body", msg);
        return;
    }
    if (rename(tmp, path) != 0) {
        unlink(tmp);
        serve_reply_error(out, 500, "body", "cannot store the table in the scratch folder");
        return;
    }
    json_t *root = curve_json(&d, 1.0, 201);
    json_object_set_new(root, "name", json_string(name));
    reply_json(out, root);
}

/* A number as the shortest text that reads back exactly. */
static void exact(char *buf, size_t len, double x)
{
    ds_number_format(buf, len, x);
}

/* The request fields of a damper (cs | rebound, compression | damper-table). */
static json_t *damper_fields(const ds_damper *d, const char *table)
{
    json_t *o = json_object();
    char a[96], b[96], c[96], side[300];
    if (table != NULL) {
        json_object_set_new(o, "damper-table", json_string(table));
    } else if (d->kind == DS_DAMPER_LINEAR) {
        json_object_set_new(o, "cs", ds_json_number(d->rebound.ls));
    } else {
        const ds_damper_side *sd[2] = {&d->rebound, &d->compression};
        static const char *const names[2] = {"rebound", "compression"};
        for (size_t i = 0; i < 2; i++) {
            exact(a, sizeof a, sd[i]->ls);
            if (d->kind == DS_DAMPER_KNEE && isfinite(sd[i]->knee)) {
                exact(b, sizeof b, sd[i]->hs);
                exact(c, sizeof c, sd[i]->knee);
                snprintf(side, sizeof side, "%s,%s,%s", a, b, c);
            } else {
                snprintf(side, sizeof side, "%s", a);
            }
            json_object_set_new(o, names[i], json_string(side));
        }
    }
    return o;
}

static json_t *vehicle_fields(const ds_vehicle *v)
{
    json_t *o = json_object();
    json_object_set_new(o, "model", json_string(ds_model_kind_name(v->kind)));
    const char *names[96];
    size_t n = ds_vehicle_param_names(v->kind, names, 96);
    for (size_t i = 0; i < n && i < 96; i++) {
        double x = NAN;
        ds_vehicle_get(v, names[i], &x, NULL);
        json_object_set_new(o, names[i], ds_json_number(x));
    }
    return o;
}

static json_t *case_fields(const ds_study_case *c, const ds_model_kind kind)
{
    json_t *o = json_object();
    char a[96], b[96], t[96], text[300];
    const ds_road *r = &c->road;
    if (r->kind == DS_ROAD_STEP) {
        json_object_set_new(o, "step", ds_json_number(r->amplitude));
        json_object_set_new(o, "ramp", ds_json_number(r->ramp));
    } else if (r->kind == DS_ROAD_SWEEP) {
        exact(a, sizeof a, r->f0_hz);
        exact(b, sizeof b, r->f1_hz);
        exact(t, sizeof t, r->sweep_time);
        snprintf(text, sizeof text, "%s:%s:%s", a, b, t);
        json_object_set_new(o, "sweep", json_string(text));
        json_object_set_new(o, "sweep-law", json_string(r->law == DS_SWEEP_LOG ? "log" : "linear"));
        if (r->amplitude_law == DS_AMPLITUDE_VELOCITY) {
            json_object_set_new(o, "velocity", ds_json_number(r->velocity));
        } else {
            json_object_set_new(o, "amplitude", ds_json_number(r->amplitude));
        }
    } else {
        json_decref(o);
        return NULL; /* profiles are files: not offered to the page */
    }
    if (kind == DS_MODEL_HALF_ROLL || kind == DS_MODEL_HALF_PITCH) {
        json_object_set_new(o, "phase", json_string(r->anti_phase ? "anti" : "in"));
    }
    json_object_set_new(o, "duration", ds_json_number(c->sim.duration));
    json_object_set_new(o, "rate", ds_json_number(c->sim.rate));
    return o;
}

/* GET /api/info: {"version", "study": {"title", "source", "vehicle": fields, "dampers": [{"name", "fields"}],
 * "load_cases": [{"name", "fields"}]}, "models": {"<kind>": [{"name", "unit", "default"}]}, "limits"}. */
static void api_info(serve_state *s, serve_reply *out)
{
    json_t *root = json_object();
    json_object_set_new(root, "version", json_string(DS_SERVE_VERSION));
    const ds_study *st = s->study;
    json_t *study = json_object();
    json_object_set_new(study, "title", json_string(st->title));
    json_object_set_new(study, "source", json_string(st->source));
    json_object_set_new(study, "vehicle", vehicle_fields(&st->vehicle));
    json_t *dampers = json_array();
    for (size_t i = 0; i < st->n_dampers; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(st->dampers[i].name));
        char table[SERVE_TABLE_NAME_MAX];
        snprintf(table, sizeof table, "study%zu", i);
        json_object_set_new(o, "fields",
                            damper_fields(&st->dampers[i].damper, st->dampers[i].table_path[0] ? table : NULL));
        json_array_append_new(dampers, o);
    }
    json_object_set_new(study, "dampers", dampers);
    json_t *cases = json_array();
    for (size_t i = 0; i < st->n_cases; i++) {
        json_t *f = case_fields(&st->cases[i], st->vehicle.kind);
        if (f == NULL) {
            continue;
        }
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(st->cases[i].name));
        json_object_set_new(o, "fields", f);
        json_array_append_new(cases, o);
    }
    json_object_set_new(study, "load_cases", cases);
    json_object_set_new(root, "study", study);
    json_t *models = json_object();
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        ds_vehicle v;
        ds_vehicle_default(&v, (ds_model_kind)k);
        const char *names[96];
        size_t n = ds_vehicle_param_names((ds_model_kind)k, names, 96);
        json_t *list = json_array();
        for (size_t i = 0; i < n && i < 96; i++) {
            double x = NAN;
            ds_vehicle_get(&v, names[i], &x, NULL);
            json_t *o = json_object();
            json_object_set_new(o, "name", json_string(names[i]));
            json_object_set_new(o, "unit", json_string(ds_vehicle_param_unit(names[i])));
            json_object_set_new(o, "default", ds_json_number(x));
            json_array_append_new(list, o);
        }
        json_object_set_new(models, ds_model_kind_name((ds_model_kind)k), list);
    }
    json_object_set_new(root, "models", models);
    /* Each model's mounts, in the order of its dampers (the names mount-damper takes, with the groups). */
    json_t *mounts = json_object();
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        ds_vehicle v;
        ds_model m;
        ds_vehicle_default(&v, (ds_model_kind)k);
        json_t *list = json_array();
        if (ds_model_build(&m, &v, NULL) == DS_OK) {
            for (size_t j = 0; j < m.n_mounts; j++) {
                json_array_append_new(list, json_string(m.mount[j]));
            }
        }
        json_object_set_new(mounts, ds_model_kind_name((ds_model_kind)k), list);
    }
    json_object_set_new(root, "mounts", mounts);
    json_t *limits = json_object();
    json_object_set_new(limits, "body_bytes", json_integer(SERVE_MAX_BODY));
    json_object_set_new(limits, "samples", json_integer(SERVE_MAX_SAMPLES));
    json_object_set_new(limits, "points", json_integer(SERVE_MAX_POINTS));
    json_object_set_new(root, "limits", limits);
    reply_json(out, root);
}

typedef struct route {
    const char *path;
    void (*fn)(serve_state *s, const json_t *req, serve_reply *out);
    unsigned keys; /* request keys, for a job's check */
} route;

static const route posts[] = {
    {"/api/modes", api_modes, SERVE_KEYS_CAR},
    {"/api/frf", api_frf, SERVE_KEYS_CAR | SERVE_KEYS_GRID},
    {"/api/simulate", api_simulate, SERVE_KEYS_CAR | SERVE_KEYS_INPUT},
    {"/api/channels", api_channels, SERVE_KEYS_CAR | SERVE_KEYS_INPUT | SERVE_KEYS_CHANNELS},
    {"/api/curve", api_curve, SERVE_KEYS_CAR | SERVE_KEYS_CURVE},
    {"/api/equiv", api_equiv, SERVE_KEYS_CAR | SERVE_KEYS_GRID | SERVE_KEYS_LAW},
    {"/api/sweep", api_sweep, SERVE_KEYS_CAR | SERVE_KEYS_INPUT | SERVE_KEYS_SWEEP},
    {"/api/design", serve_api_design, 0},
    {"/api/doe", serve_api_doe, 0},
};

static const route *job_route(const char *kind)
{
    static const char *const kinds[] = {"/api/modes", "/api/frf", "/api/simulate", "/api/sweep", "/api/design", "/api/doe"};
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        for (size_t k = 0; k < sizeof posts / sizeof posts[0]; k++) {
            if (strcmp(kind, kinds[i] + 5) == 0 && strcmp(posts[k].path, kinds[i]) == 0) {
                return &posts[k];
            }
        }
    }
    return NULL;
}

int serve_api_job_check(serve_state *s, const char *kind, const json_t *req, serve_reply *out)
{
    const route *r = job_route(kind);
    if (r == NULL) {
        char msg[160];
        snprintf(msg, sizeof msg, "kind = %.40s: accepted: modes, frf, simulate, sweep, design, doe", kind);
        serve_reply_error(out, 400, "kind", msg);
        return -1;
    }
    if (strcmp(kind, "design") == 0) {
        return serve_design_check(s, req, out);
    }
    if (strcmp(kind, "doe") == 0) {
        return serve_doe_check(s, req, out);
    }
    if (strcmp(kind, "modes") == 0 || strcmp(kind, "frf") == 0) {
        /* Answered in milliseconds (at most SERVE_MAX_POINTS frequencies): checked by answering it, so
           equivalent and quasi-linear are read exactly as the endpoint reads them. */
        serve_reply tmp;
        memset(&tmp, 0, sizeof tmp);
        r->fn(s, req, &tmp);
        if (tmp.status != 200) {
            *out = tmp;
            return -1;
        }
        free(tmp.body);
        return 0;
    }
    serve_request q;
    ds_error err;
    ds_error_clear(&err);
    if (serve_request_read(req, r->keys, s->temp_dir, &q, &err) != DS_OK) {
        reply_status(out, &err);
        return -1;
    }
    const int needs_road = (r->keys & SERVE_KEYS_INPUT) && !q.road_given;
    int oversized = 0;
    if (strcmp(kind, "sweep") == 0 && q.road_given && q.road.kind == DS_ROAD_SWEEP && !q.duration_given) {
        /* The record the run will take: the sweep and its ring-out, as api_sweep sizes it. */
        ds_damper dampers[DS_MAX_MOUNTS];
        fill_dampers(&q, dampers);
        const double t = ds_metrics_sweep_duration(&q.model, dampers, q.model.n_mounts, &q.road);
        oversized = !(floor(t * q.sim.rate + 1e-9) + 1.0 <= (double)SERVE_MAX_SAMPLES);
    }
    serve_request_free(&q);
    if (needs_road) {
        serve_reply_error(out, 400, "step", "needs a road input: step A (m) | sweep F0:F1:T with amplitude or velocity");
        return -1;
    }
    if (oversized) {
        serve_reply_error(out, 400, "duration", "the sweep and its ring-out record more than 1000000 samples: shorten the sweep or lower the rate");
        return -1;
    }
    return 0;
}

void serve_api_job_run(serve_state *s, const char *kind, const json_t *req, const serve_watch *w, serve_reply *out)
{
    memset(out, 0, sizeof *out);
    const route *r = job_route(kind);
    if (r == NULL) {
        serve_reply_error(out, 400, "kind", "unknown job kind");
        return;
    }
    const int watched = strcmp(kind, "design") == 0 || strcmp(kind, "doe") == 0;
    if (w != NULL && w->progress != NULL && !watched) {
        w->progress(w->user, 0, 1);
    }
    if (strcmp(kind, "design") == 0) {
        serve_design_run(s, req, w, out); /* progress: evaluations; cancel between them */
    } else if (strcmp(kind, "doe") == 0) {
        serve_doe_run(s, req, w, out); /* progress: runs; cancel between them */
    } else {
        r->fn(s, req, out); /* one library call: a cancel drops its answer when it returns */
    }
    if (w != NULL && w->progress != NULL && !watched) {
        w->progress(w->user, 1, 1);
    }
}

void serve_api(serve_state *s, const char *method, const char *path, const char *body, size_t len,
               serve_reply *out)
{
    memset(out, 0, sizeof *out);
    const int is_get = strcmp(method, "GET") == 0, is_post = strcmp(method, "POST") == 0;
    if (strcmp(path, "/api/info") == 0) {
        if (!is_get) {
            serve_reply_error(out, 405, NULL, "GET only");
        } else {
            api_info(s, out);
        }
        return;
    }
    if (strcmp(path, "/api/table") == 0) {
        if (!is_post) {
            serve_reply_error(out, 405, NULL, "POST only");
        } else {
            api_table(s, body, len, out);
        }
        return;
    }
    if (strncmp(path, "/api/jobs", 9) == 0) {
        json_t *req = NULL;
        if (is_post && (req = parse_body(body, len, out)) == NULL) {
            return;
        }
        serve_jobs_api(s, method, path, req, out);
        json_decref(req);
        return;
    }
    for (size_t i = 0; i < sizeof posts / sizeof posts[0]; i++) {
        if (strcmp(path, posts[i].path) == 0) {
            if (!is_post) {
                serve_reply_error(out, 405, NULL, "POST only: the request is a JSON object in the body");
                return;
            }
            json_t *req = parse_body(body, len, out);
            if (req != NULL) {
                posts[i].fn(s, req, out);
                json_decref(req);
            }
            return;
        }
    }
    serve_reply_error(out, 404, NULL, "no such endpoint (the README lists them)");
}
