/* dampspec_mex.c: libdampspec from Octave or MATLAB, one MEX gateway:
 *     r = dampspec('modes', struct('cs', 2113.62))
 *     r = dampspec('frf', struct('model', 'half-roll', 'phase', 'anti', 'fmin', 0.5, 'fmax', 15))
 *     r = dampspec('simulate', struct('step', 0.05, 'rebound', '3000,1200,0.1', 'compression', '1500,800,0.1'))
 *     r = dampspec('sweep', struct('sweep', '0.5:15:30', 'velocity', 0.1))
 *     v = dampspec('version')
 * The fields are the command line's option names (SI units; vehicle parameters by their names: ms, ks,
 * ...; 'sweep-law' is sweep_law); r is what the command prints with --json, built by the same C
 * serialisers, as a struct (JSON objects -> structs, arrays of numbers -> row vectors with null as NaN,
 * other arrays -> cell arrays), so its numbers are the CLI's to the last bit. simulate and sweep add
 * r.channels (one column vector per channel) and r.units. Errors: 'dampspec:PARAM' with the library's
 * message. Octave: mkoctfile --mex; MATLAB: mex; both against libdampspec and jansson.
 * SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mex.h"

#include <dampspec/dampspec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>
#include <dampspec/design_io.h>
#include <dampspec/metric.h>

/* ---- errors ------------------------------------------------------------------------------------------ */

static void fail(const ds_error *err)
{
    char id[96];
    snprintf(id, sizeof id, "dampspec:%s", err->param[0] ? err->param : "error");
    for (char *p = id + 9; *p; p++) {
        if (!isalnum((unsigned char)*p)) {
            *p = '_';
        }
    }
    mexErrMsgIdAndTxt(id, "%s", err->msg[0] ? err->msg : ds_status_str(err->code));
}

static void check(ds_status st, const ds_error *err)
{
    if (st != DS_OK) {
        fail(err);
    }
}

static void usage_error(const char *what)
{
    mexErrMsgIdAndTxt("dampspec:usage", "%s", what);
}

/* ---- JSON -> Octave values ------------------------------------------------------------------------------ */

/* A valid field name for key (as matlab.lang.makeValidName: other characters -> '_', 'x' before a digit). */
static void field_name(const char *key, char out[64])
{
    size_t o = 0;
    if (!isalpha((unsigned char)key[0])) {
        out[o++] = 'x';
    }
    for (const char *p = key; *p && o < 63; p++) {
        out[o++] = isalnum((unsigned char)*p) ? *p : '_';
    }
    out[o] = '\0';
}

static mxArray *from_json(const json_t *v);

static int numeric_array(const json_t *a)
{
    size_t i;
    json_t *e;
    json_array_foreach(a, i, e)
    {
        if (!json_is_number(e) && !json_is_null(e)) {
            return 0;
        }
    }
    return 1;
}

static mxArray *from_json(const json_t *v)
{
    if (json_is_object(v)) {
        mxArray *s = mxCreateStructMatrix(1, 1, 0, NULL);
        const char *key;
        json_t *e;
        json_object_foreach((json_t *)v, key, e)
        {
            char name[64];
            field_name(key, name);
            int k = mxAddField(s, name);
            if (k >= 0) {
                mxSetFieldByNumber(s, 0, k, from_json(e));
            }
        }
        return s;
    }
    if (json_is_array(v)) {
        size_t n = json_array_size(v);
        if (numeric_array(v)) {
            mxArray *m = mxCreateDoubleMatrix(1, n, mxREAL);
            double *x = mxGetPr(m);
            for (size_t i = 0; i < n; i++) {
                const json_t *e = json_array_get(v, i);
                x[i] = json_is_null(e) ? NAN : json_number_value(e);
            }
            return m;
        }
        mxArray *c = mxCreateCellMatrix(1, n);
        for (size_t i = 0; i < n; i++) {
            mxSetCell(c, i, from_json(json_array_get(v, i)));
        }
        return c;
    }
    if (json_is_string(v)) {
        return mxCreateString(json_string_value(v));
    }
    if (json_is_boolean(v)) {
        return mxCreateLogicalScalar(json_is_true(v));
    }
    if (json_is_number(v)) {
        return mxCreateDoubleScalar(json_number_value(v));
    }
    return mxCreateDoubleScalar(NAN); /* null */
}

static mxArray *take_tree(json_t *tree)
{
    if (tree == NULL) {
        mexErrMsgIdAndTxt("dampspec:ENOMEM", "out of memory building the result");
    }
    mxArray *r = from_json(tree);
    json_decref(tree);
    return r;
}

/* r.channels (column vectors) and r.units of a run. */
static void add_channels(mxArray *r, const ds_channels *ch)
{
    mxArray *chs = mxCreateStructMatrix(1, 1, 0, NULL), *units = mxCreateStructMatrix(1, 1, 0, NULL);
    for (size_t c = 0; c < ch->n_ch; c++) {
        char name[64];
        field_name(ch->name[c], name);
        mxArray *x = mxCreateDoubleMatrix(ch->n, 1, mxREAL);
        memcpy(mxGetPr(x), ch->data + c * ch->n, ch->n * sizeof(double));
        mxSetFieldByNumber(chs, 0, mxAddField(chs, name), x);
        mxSetFieldByNumber(units, 0, mxAddField(units, name), mxCreateString(ch->unit[c] ? ch->unit[c] : ""));
    }
    mxSetFieldByNumber(r, 0, mxAddField(r, "channels"), chs);
    mxSetFieldByNumber(r, 0, mxAddField(r, "units"), units);
}

/* ---- Octave values -> library values ------------------------------------------------------------------ */

static const mxArray *field(const mxArray *opt, const char *name)
{
    return opt != NULL ? mxGetField(opt, 0, name) : NULL;
}

static int get_text(const mxArray *opt, const char *name, char *buf, size_t len)
{
    const mxArray *f = field(opt, name);
    if (f == NULL) {
        return 0;
    }
    if (!mxIsChar(f) || mxGetString(f, buf, (mwSize)len) != 0) {
        mexErrMsgIdAndTxt("dampspec:usage", "field '%s' must be text (at most %zu characters)", name, len - 1);
    }
    return 1;
}

static int get_number(const mxArray *opt, const char *name, double *x)
{
    const mxArray *f = field(opt, name);
    if (f == NULL) {
        return 0;
    }
    if (!mxIsDouble(f) || mxIsComplex(f) || mxGetNumberOfElements(f) != 1) {
        mexErrMsgIdAndTxt("dampspec:usage", "field '%s' must be a real number", name);
    }
    *x = mxGetScalar(f);
    return 1;
}

/* Fields the gateway reads itself; every other field is a vehicle parameter. */
static const char *const own_fields[] = {"model", "damper", "cs", "rebound", "compression", "step", "ramp",
                                         "sweep", "sweep_law", "amplitude", "velocity", "phase", "duration",
                                         "rate", "fmin", "fmax", "points", "freq", "estimator", "nfft",
                                         "overlap", "bands", "max_crossings", "free", "target", "minimize",
                                         "maximize", "pareto", "seed", "budget", "threads", "spec_velocities"};

static int is_own(const char *name)
{
    for (size_t k = 0; k < sizeof own_fields / sizeof own_fields[0]; k++) {
        if (strcmp(name, own_fields[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

typedef struct car {
    ds_vehicle vehicle;
    ds_model model;
    ds_damper dampers[DS_MAX_MOUNTS];
} car;

/* The number as text that reads back to the same double. */
static void exact_text(double x, char out[40])
{
    snprintf(out, 40, "%.17g", x);
}

static void read_car(const mxArray *opt, car *c, ds_error *err)
{
    char text[512];
    ds_model_kind kind = DS_MODEL_QUARTER2;
    if (get_text(opt, "model", text, sizeof text)) {
        check(ds_model_kind_parse(text, &kind, err), err);
    }
    ds_vehicle v;
    ds_vehicle_default(&v, kind);
    int nf = opt != NULL ? mxGetNumberOfFields(opt) : 0;
    for (int k = 0; k < nf; k++) {
        const char *name = mxGetFieldNameByNumber(opt, k);
        double x;
        if (!is_own(name) && get_number(opt, name, &x)) {
            check(ds_vehicle_set(&v, name, x, err), err);
        }
    }
    c->vehicle = v;
    check(ds_model_build(&c->model, &v, err), err);
    char spec[1100] = "2113.62"; /* the CLI's default: thesis Table 3.2 */
    char rb[512], cp[512];
    double cs;
    int has_rb = get_text(opt, "rebound", rb, sizeof rb), has_cp = get_text(opt, "compression", cp, sizeof cp);
    if (get_text(opt, "damper", text, sizeof text)) {
        snprintf(spec, sizeof spec, "%s", text);
    } else if (has_rb || has_cp) {
        snprintf(spec, sizeof spec, "%s%s%s%s%s", has_rb ? "rebound:" : "", has_rb ? rb : "",
                 has_rb && has_cp ? "/" : "", has_cp ? "compression:" : "", has_cp ? cp : "");
    } else if (get_number(opt, "cs", &cs)) {
        exact_text(cs, spec);
    }
    check(ds_damper_spec_parse(spec, &c->dampers[0], err), err);
    for (size_t j = 1; j < DS_MAX_MOUNTS; j++) {
        c->dampers[j] = c->dampers[0];
    }
}

static void read_road(const mxArray *opt, ds_road *road, int need_sweep, ds_error *err)
{
    char text[128];
    double a = NAN, vel = NAN, ramp = 0.0;
    int has_a = get_number(opt, "amplitude", &a), has_v = get_number(opt, "velocity", &vel);
    double step;
    if (!need_sweep && get_number(opt, "step", &step)) {
        get_number(opt, "ramp", &ramp);
        check(ds_road_step(road, step, ramp, err), err);
    } else {
        double f0, f1, t;
        const mxArray *s = field(opt, "sweep");
        if (s != NULL && mxIsDouble(s) && mxGetNumberOfElements(s) == 3) {
            f0 = mxGetPr(s)[0];
            f1 = mxGetPr(s)[1];
            t = mxGetPr(s)[2];
        } else if (get_text(opt, "sweep", text, sizeof text)) {
            char *end;
            f0 = strtod(text, &end);
            f1 = *end == ':' ? strtod(end + 1, &end) : NAN;
            t = *end == ':' ? strtod(end + 1, &end) : NAN;
            if (*end != '\0' || !isfinite(f0 + f1 + t)) {
                usage_error("field 'sweep' must be 'F0:F1:T' (Hz:Hz:s) or [F0 F1 T]");
            }
        } else {
            usage_error(need_sweep ? "sweep needs field 'sweep' ('F0:F1:T' or [F0 F1 T])"
                                   : "give field 'step' (m) or 'sweep' ('F0:F1:T')");
            return;
        }
        if (has_a == has_v) {
            usage_error("a sweep needs field 'amplitude' (m) or 'velocity' (m/s)");
        }
        ds_sweep_law law = DS_SWEEP_LOG;
        if (get_text(opt, "sweep_law", text, sizeof text)) {
            if (strcmp(text, "linear") == 0) {
                law = DS_SWEEP_LINEAR;
            } else if (strcmp(text, "log") != 0) {
                usage_error("field 'sweep_law' must be 'log' or 'linear'");
            }
        }
        check(ds_road_sweep(road, f0, f1, t, law, has_v ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT,
                            has_v ? vel : a, err),
              err);
    }
    if (get_text(opt, "phase", text, sizeof text)) {
        if (strcmp(text, "anti") != 0 && strcmp(text, "in") != 0) {
            usage_error("field 'phase' must be 'in' or 'anti'");
        }
        road->anti_phase = strcmp(text, "anti") == 0;
    }
}

static void read_sim(const mxArray *opt, ds_sim_options *sim)
{
    ds_sim_options_default(sim);
    get_number(opt, "duration", &sim->duration);
    get_number(opt, "rate", &sim->rate);
}

/* ---- commands ------------------------------------------------------------------------------------------ */

static mxArray *do_modes(const mxArray *opt, ds_error *err)
{
    car c;
    read_car(opt, &c, err);
    ds_modes modes;
    check(ds_modes_compute(&c.model, c.dampers, c.model.n_mounts, &modes, err), err);
    return take_tree(ds_json_modes_doc(&c.model, c.dampers, &modes));
}

static mxArray *do_frf(const mxArray *opt, ds_error *err)
{
    car c;
    read_car(opt, &c, err);
    double fmin = 0.1, fmax = 20.0, points = 400;
    get_number(opt, "fmin", &fmin);
    get_number(opt, "fmax", &fmax);
    get_number(opt, "points", &points);
    char text[16];
    int anti = get_text(opt, "phase", text, sizeof text) && strcmp(text, "anti") == 0;
    const mxArray *fr = field(opt, "freq");
    size_t n = fr != NULL ? mxGetNumberOfElements(fr) : (size_t)points;
    if (!(n >= 1 && n <= 100000) || (fr != NULL && !mxIsDouble(fr))) {
        usage_error("frf: 'points' from 2 to 100000, or 'freq' a vector of frequencies [Hz]");
    }
    double *f = mxMalloc(n * sizeof *f);
    ds_frf_point *pts = mxMalloc(n * sizeof *pts);
    if (fr != NULL) {
        memcpy(f, mxGetPr(fr), n * sizeof *f);
    } else {
        check(ds_frf_log_grid(fmin, fmax, n, f, err), err);
    }
    int linearised = 0;
    check(ds_frf_compute(&c.model, c.dampers, c.model.n_mounts, anti, f, n, pts, &linearised, err), err);
    mxArray *r = take_tree(ds_json_frf_doc(&c.model, c.dampers, pts, n, linearised, anti));
    mxFree(f);
    mxFree(pts);
    return r;
}

static mxArray *do_simulate(const mxArray *opt, ds_error *err)
{
    car c;
    read_car(opt, &c, err);
    ds_road road;
    read_road(opt, &road, 0, err);
    ds_sim_options sim;
    read_sim(opt, &sim);
    ds_channels *ch = NULL;
    check(ds_simulate(&c.model, c.dampers, c.model.n_mounts, &road, &sim, &ch, err), err);
    ds_step_metrics metrics;
    ds_status st = DS_OK;
    if (road.kind == DS_ROAD_STEP) {
        st = ds_step_metrics_compute(&c.model, ch, road.amplitude, &metrics, err);
    }
    if (st != DS_OK) {
        ds_channels_free(ch);
        fail(err);
    }
    json_t *tree = ds_json_simulate_doc(&c.model, c.dampers, &road, &sim, ch, road.kind == DS_ROAD_STEP ? &metrics : NULL);
    if (tree == NULL) {
        ds_channels_free(ch);
    }
    mxArray *r = take_tree(tree);
    add_channels(r, ch);
    ds_channels_free(ch);
    return r;
}

static mxArray *do_sweep(const mxArray *opt, ds_error *err)
{
    car c;
    read_car(opt, &c, err);
    ds_road road;
    read_road(opt, &road, 1, err);
    ds_sim_options sim;
    read_sim(opt, &sim);
    if (field(opt, "duration") == NULL) {
        sim.duration = ds_metrics_sweep_duration(&c.model, c.dampers, c.model.n_mounts, &road);
    }
    ds_sweep_options so;
    ds_sweep_options_default(&so);
    so.max_crossings = 100000;
    char text[512];
    if (get_text(opt, "estimator", text, sizeof text)) {
        check(ds_spectral_method_parse(text, &so.spectral.method, err), err);
    }
    double x;
    if (get_number(opt, "nfft", &x)) {
        so.spectral.nfft = (size_t)x;
    }
    get_number(opt, "overlap", &so.spectral.overlap);
    if (get_text(opt, "bands", text, sizeof text)) {
        check(ds_bandrms_parse(text, &so.bands, err), err);
    }
    if (get_number(opt, "max_crossings", &x)) {
        so.max_crossings = (size_t)x;
    }
    ds_sweep_result *res = NULL;
    check(ds_sweep_run(&c.model, c.dampers, c.model.n_mounts, &road, &sim, &so, &res, err), err);
    json_t *tree = ds_json_sweep(&c.model, c.dampers, ds_json_input(&c.model, &road, &sim, res->run->n), res);
    if (tree == NULL) {
        ds_sweep_result_free(res);
    }
    mxArray *r = take_tree(tree);
    add_channels(r, res->run);
    ds_sweep_result_free(res);
    return r;
}

/* Field name as a list of texts: one char row, or a cell of them; at most cap, each under 256 bytes. */
static size_t get_texts(const mxArray *opt, const char *name, char (*out)[256], size_t cap)
{
    const mxArray *f = field(opt, name);
    if (f == NULL) {
        return 0;
    }
    if (mxIsChar(f)) {
        get_text(opt, name, out[0], 256);
        return 1;
    }
    size_t n = mxIsCell(f) ? mxGetNumberOfElements(f) : cap + 1;
    if (n > cap) {
        mexErrMsgIdAndTxt("dampspec:usage", "field '%s' must be text or a cell of at most %zu texts", name, cap);
    }
    for (size_t k = 0; k < n; k++) {
        const mxArray *e = mxGetCell(f, (mwIndex)k);
        if (e == NULL || !mxIsChar(e) || mxGetString(e, out[k], 256) != 0) {
            mexErrMsgIdAndTxt("dampspec:usage", "field '%s' must be text or a cell of texts", name);
        }
    }
    return n;
}

/* dampspec('design', struct('free', {...}, 'target', {...}, 'minimize', M, ...)): `dampspec design --json`
 * on one step or sweep load case; the base damper is the car's (damper, cs, rebound/compression). */
static mxArray *do_design(const mxArray *opt, ds_error *err)
{
    car c;
    read_car(opt, &c, err);
    /* mxCalloc: Octave frees it when a check below raises the error (mexErrMsgIdAndTxt does not return) */
    ds_design_problem *pp = mxCalloc(1, sizeof *pp);
    char(*texts)[256] = mxCalloc(DS_DESIGN_MAX_TARGETS + 1, sizeof *texts);
    ds_design_problem_init(pp);
#define p (*pp)
    p.vehicle = c.vehicle;
    p.base = c.dampers[0];
    p.n_free = get_texts(opt, "free", texts, DS_DESIGN_MAX_FREE);
    if (p.n_free == 0) {
        usage_error("design needs field 'free' (text 'NAME=LO:HI' or a cell of them)");
    }
    for (size_t k = 0; k < p.n_free; k++) {
        check(ds_design_free_parse(texts[k], c.model.kind, &p.free[k], err), err);
    }
    check(ds_doe_factors_check(p.free, p.n_free, err), err);
    ds_design_load *load = &p.loads[0];
    read_road(opt, &load->road, 0, err);
    read_sim(opt, &load->sim);
    if (load->road.kind == DS_ROAD_SWEEP && field(opt, "duration") == NULL) {
        load->sim.duration = DS_METRICS_DURATION_AUTO; /* each run records its own ring-out */
    }
    snprintf(load->name, sizeof load->name, "%s", load->road.kind == DS_ROAD_STEP ? "step" : "sweep");
    p.n_loads = 1;
    const char *names[1] = {load->name};
    ds_metric_context ctx = {&c.model, &p.base, names, &load->road, 1, 1, 1};
    p.n_targets = get_texts(opt, "target", texts, DS_DESIGN_MAX_TARGETS);
    for (size_t i = 0; i < p.n_targets; i++) {
        check(ds_design_target_parse("target", texts[i], &ctx, &p.targets[i], err), err);
    }
    static const char *const goals[] = {"minimize", "maximize", "pareto"};
    for (int g = 0; g < 3; g++) {
        size_t n = get_texts(opt, goals[g], texts, 2);
        if (n == 0) {
            continue;
        }
        if (p.goal != DS_DESIGN_FEASIBLE) {
            usage_error("give one objective: field 'minimize', 'maximize' or 'pareto'");
        }
        p.goal = g == 0 ? DS_DESIGN_MINIMIZE : g == 1 ? DS_DESIGN_MAXIMIZE : DS_DESIGN_PARETO;
        char *comma = g == 2 && n == 1 ? strchr(texts[0], ',') : NULL;
        if (comma != NULL) { /* 'M1,M2' as the CLI's --pareto */
            *comma = '\0';
            snprintf(texts[1], sizeof texts[1], "%s", comma + 1);
            n = 2;
        }
        if (n != (g == 2 ? 2u : 1u)) {
            usage_error(g == 2 ? "field 'pareto' needs two metrics ({M1, M2} or 'M1,M2')"
                               : "field 'minimize' / 'maximize' is one metric");
        }
        for (size_t j = 0; j < n; j++) {
            check(ds_metric_grammar_parse(texts[j], &ctx, &p.objective[j], err), err);
        }
    }
    double x;
    if (get_number(opt, "points", &x)) {
        p.pareto_points = (size_t)x;
    }
    if (get_number(opt, "seed", &x)) {
        p.seed = (unsigned long)x;
    }
    if (get_number(opt, "budget", &x)) {
        p.budget = (size_t)x;
    }
    if (get_number(opt, "threads", &x)) {
        p.threads = (unsigned)x;
    }
    const mxArray *sv = field(opt, "spec_velocities");
    if (sv != NULL) {
        if (!mxIsDouble(sv) || mxIsComplex(sv) || mxGetNumberOfElements(sv) < 1 ||
            mxGetNumberOfElements(sv) > DS_DESIGN_MAX_SPEC) {
            usage_error("field 'spec_velocities' must be a real vector of 1 to 32 velocities (m/s)");
        }
        p.n_spec = mxGetNumberOfElements(sv);
        memcpy(p.spec_velocities, mxGetPr(sv), p.n_spec * sizeof(double));
    }
    check(ds_design_check(&p, err), err);
    ds_design_result *r = NULL;
    check(ds_design_run(&p, &r, err), err);
    json_t *tree = ds_design_json(&p, r);
    free(r);
#undef p
    mxFree(texts);
    mxFree(pp);
    return take_tree(tree);
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    static int ready = 0;
    if (!ready) {
        ds_init(NULL);
        ready = 1;
    }
    char cmd[32];
    if (nrhs < 1 || !mxIsChar(prhs[0]) || mxGetString(prhs[0], cmd, sizeof cmd) != 0) {
        usage_error("usage: r = dampspec(COMMAND, struct(...)), COMMAND one of modes, frf, simulate, sweep, "
                    "design, version");
    }
    const mxArray *opt = nrhs > 1 ? prhs[1] : NULL;
    if (opt != NULL && (!mxIsStruct(opt) || mxGetNumberOfElements(opt) != 1)) {
        usage_error("the options must be one struct, e.g. struct('cs', 2113.62)");
    }
    ds_error err;
    ds_error_clear(&err);
    (void)nlhs;
    if (strcmp(cmd, "version") == 0) {
        plhs[0] = mxCreateString(ds_version(NULL, NULL, NULL));
    } else if (strcmp(cmd, "modes") == 0) {
        plhs[0] = do_modes(opt, &err);
    } else if (strcmp(cmd, "frf") == 0) {
        plhs[0] = do_frf(opt, &err);
    } else if (strcmp(cmd, "simulate") == 0) {
        plhs[0] = do_simulate(opt, &err);
    } else if (strcmp(cmd, "sweep") == 0) {
        plhs[0] = do_sweep(opt, &err);
    } else if (strcmp(cmd, "design") == 0) {
        plhs[0] = do_design(opt, &err);
    } else {
        mexErrMsgIdAndTxt("dampspec:usage",
                          "unknown command '%s': accepted modes, frf, simulate, sweep, design, version", cmd);
    }
}
