/* request.c: a serve request (JSON object, keys = the CLI's flag names) into library values
 * (request.h). Each value is built by the library constructor the CLI uses for the same flag, so the
 * rules are the library's; this file only adds the request's shape: which keys an endpoint takes,
 * their JSON types, alternatives given together, and the sizes a shared server bounds.
 * SPDX-License-Identifier: MIT */
#include "request.h"
#include <dampspec/number_text.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/budget.h>
#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>

#define MAX_PARAMS 96 /* vehicle parameter names of one model kind */

/* 1 if key is a vehicle parameter of model kind (ds_vehicle_param_names). */
static int kind_reads(ds_model_kind kind, const char *key)
{
    const char *names[MAX_PARAMS];
    size_t n = ds_vehicle_param_names(kind, names, MAX_PARAMS);
    for (size_t i = 0; i < n && i < MAX_PARAMS; i++) {
        if (strcmp(names[i], key) == 0) {
            return 1;
        }
    }
    return 0;
}

/* 1 if key is a vehicle parameter of any model. */
static int is_vehicle_param(const char *key)
{
    for (int k = 0; k < DS_MODEL_COUNT; k++) {
        if (kind_reads((ds_model_kind)k, key)) {
            return 1;
        }
    }
    return 0;
}
static const char *const car_keys[] = {"model", "cs", "rebound", "compression", "damper-table", "mount-damper", NULL};
static const char *const input_keys[] = {"step",     "ramp", "sweep",    "sweep-law",   "amplitude", "velocity",
                                         "duration", "rate", "substeps", "input-order", "max-memory", NULL};
static const char *const grid_keys[] = {"freq", "fmin", "fmax", "points", NULL};
static const char *const curve_keys[] = {"vmax", "points", NULL};
static const char *const channel_keys[] = {"channels", NULL};
static const char *const sweep_keys[] = {"bands", "estimator", "nfft", NULL};

static int in_list(const char *key, const char *const list[])
{
    for (size_t i = 0; list[i] != NULL; i++) {
        if (strcmp(key, list[i]) == 0) {
            return 1;
        }
    }
    return 0;
}

static void append_list(char *buf, size_t len, const char *const list[])
{
    for (size_t i = 0; list[i] != NULL; i++) {
        size_t used = strlen(buf);
        snprintf(buf + used, len > used ? len - used : 0, "%s%s", used ? ", " : "", list[i]);
    }
}

static int key_allowed(const char *key, unsigned keys)
{
    if ((keys & SERVE_KEYS_CAR) && (in_list(key, car_keys) || is_vehicle_param(key))) {
        return 1;
    }
    if ((keys & SERVE_KEYS_INPUT) && in_list(key, input_keys)) {
        return 1;
    }
    if ((keys & (SERVE_KEYS_INPUT | SERVE_KEYS_GRID | SERVE_KEYS_LAW)) && strcmp(key, "phase") == 0) {
        return 1;
    }
    if ((keys & SERVE_KEYS_LAW) && (strcmp(key, "velocity") == 0 || strcmp(key, "amplitude") == 0)) {
        return 1;
    }
    if ((keys & SERVE_KEYS_GRID) && in_list(key, grid_keys)) {
        return 1;
    }
    if ((keys & SERVE_KEYS_CURVE) && in_list(key, curve_keys)) {
        return 1;
    }
    if ((keys & SERVE_KEYS_SWEEP) && in_list(key, sweep_keys)) {
        return 1;
    }
    return (keys & SERVE_KEYS_CHANNELS) && in_list(key, channel_keys);
}

static ds_status unknown_key(const char *key, unsigned keys, ds_error *err)
{
    char list[600] = "";
    if (keys & SERVE_KEYS_CAR) {
        append_list(list, sizeof list, car_keys);
        size_t used = strlen(list);
        snprintf(list + used, sizeof list - used, ", the model's parameters (GET /api/info)");
    }
    if (keys & SERVE_KEYS_INPUT) {
        append_list(list, sizeof list, input_keys);
    }
    if (keys & SERVE_KEYS_LAW) {
        static const char *const law[] = {"velocity", "amplitude", NULL};
        append_list(list, sizeof list, law);
    }
    if (keys & (SERVE_KEYS_INPUT | SERVE_KEYS_GRID | SERVE_KEYS_LAW)) {
        static const char *const phase[] = {"phase", NULL};
        append_list(list, sizeof list, phase);
    }
    if (keys & SERVE_KEYS_GRID) {
        append_list(list, sizeof list, grid_keys);
    }
    if (keys & SERVE_KEYS_CURVE) {
        append_list(list, sizeof list, curve_keys);
    }
    if (keys & SERVE_KEYS_CHANNELS) {
        append_list(list, sizeof list, channel_keys);
    }
    if (keys & SERVE_KEYS_SWEEP) {
        append_list(list, sizeof list, sweep_keys);
    }
    return ds_error_set(err, DS_EINVAL, key, NAN, "unknown field '%.60s' (accepted: %.180s)", key, list);
}

/* A number field; 0 when absent (*given 0), else checked to be a JSON number. */
static ds_status get_number(const json_t *root, const char *key, double *out, int *given, ds_error *err)
{
    const json_t *v = json_object_get(root, key);
    *given = v != NULL;
    if (v == NULL) {
        return DS_OK;
    }
    if (!json_is_number(v)) {
        return ds_error_set(err, DS_EINVAL, key, NAN, "%s: must be a number", key);
    }
    *out = json_number_value(v);
    return DS_OK;
}

static ds_status get_count(const json_t *root, const char *key, size_t lo, size_t hi, size_t *out, int *given,
                           ds_error *err)
{
    double x = 0.0;
    ds_status st = get_number(root, key, &x, given, err);
    if (st != DS_OK || !*given) {
        return st;
    }
    if (!(x >= (double)lo && x <= (double)hi && x == floor(x))) {
        return ds_error_set(err, DS_EINVAL, key, x, "%s = %.17g: must be a whole number from %zu to %zu", key, x, lo,
                            hi);
    }
    *out = (size_t)x;
    return DS_OK;
}

/* A string field, or a number given where the CLI takes text (rebound: 2500): its shortest exact text. */
static ds_status get_text(const json_t *root, const char *key, char *out, size_t len, int numbers_ok, int *given,
                          ds_error *err)
{
    const json_t *v = json_object_get(root, key);
    *given = v != NULL;
    if (v == NULL) {
        return DS_OK;
    }
    if (json_is_string(v)) {
        if (json_string_length(v) >= len) {
            return ds_error_set(err, DS_EINVAL, key, NAN, "%s: text longer than %zu characters", key, len - 1);
        }
        snprintf(out, len, "%s", json_string_value(v));
        return DS_OK;
    }
    if (numbers_ok && json_is_number(v)) {
        double x = json_number_value(v);
        ds_number_format(out, len, x);
        return DS_OK;
    }
    return ds_error_set(err, DS_EINVAL, key, NAN, "%s: must be %s", key, numbers_ok ? "text or a number" : "text");
}

static ds_status read_car(const json_t *root, const char *tables_dir, serve_request *r, ds_error *err)
{
    ds_model_kind kind = DS_MODEL_QUARTER2;
    char text[600]; /* "rebound:" + 255 + "/compression:" + 255 */
    int given = 0;
    ds_status st = get_text(root, "model", text, sizeof text, 0, &given, err);
    if (st == DS_OK && given && ds_model_kind_parse(text, &kind, err) != DS_OK) {
        ds_error_prefix(err, "model");
        snprintf(err->param, sizeof err->param, "model");
        return err->code;
    }
    if (st != DS_OK) {
        return st;
    }
    ds_vehicle_default(&r->vehicle, kind);
    const char *pkey;
    const json_t *jv;
    json_object_foreach((json_t *)root, pkey, jv)
    {
        if (!is_vehicle_param(pkey)) {
            continue;
        }
        const char *key = pkey;
        double x = 0.0;
        if ((st = get_number(root, key, &x, &given, err)) != DS_OK) {
            return st;
        }
        if (!kind_reads(kind, key)) {
            char list[400] = "";
            const char *reads[MAX_PARAMS + 1];
            size_t n_reads = ds_vehicle_param_names(kind, reads, MAX_PARAMS);
            reads[n_reads < MAX_PARAMS ? n_reads : MAX_PARAMS] = NULL;
            append_list(list, sizeof list, reads);
            return ds_error_set(err, DS_EINVAL, key, x, "%s does not apply to model %s (its parameters: %s)", key,
                                ds_model_kind_name(kind), list);
        }
        if (ds_vehicle_set(&r->vehicle, key, x, err) != DS_OK) {
            return err->code;
        }
    }
    if (ds_vehicle_check(&r->vehicle, err) != DS_OK || ds_model_build(&r->model, &r->vehicle, err) != DS_OK) {
        /* The library names the parameter in the thesis's notation ("k_s"); the field is the request's key. */
        json_object_foreach((json_t *)root, pkey, jv)
        {
            if (is_vehicle_param(pkey) && json_is_number(jv) && err->has_value && json_number_value(jv) == err->value) {
                snprintf(err->param, sizeof err->param, "%s", pkey);
                break;
            }
        }
        return err->code;
    }

    /* The damper: one of cs, rebound/compression, damper-table (the CLI's alternatives). */
    const int has_cs = json_object_get(root, "cs") != NULL;
    const int has_sides = json_object_get(root, "rebound") != NULL || json_object_get(root, "compression") != NULL;
    const int has_table = json_object_get(root, "damper-table") != NULL;
    if (has_cs + has_sides + has_table > 1) {
        const char *key = has_table ? "damper-table" : "cs";
        return ds_error_set(err, DS_EINVAL, key, NAN,
                            "%s: cs, rebound/compression and damper-table are alternatives: give one damper form",
                            key);
    }
    if (has_cs) {
        double c = 0.0;
        if ((st = get_number(root, "cs", &c, &given, err)) != DS_OK) {
            return st;
        }
        if (ds_damper_linear(&r->damper, c, err) != DS_OK) {
            ds_error_prefix(err, "cs");
            snprintf(err->param, sizeof err->param, "cs");
            return err->code;
        }
    } else if (has_sides) {
        char reb[256] = "", comp[256] = "";
        int g_reb = 0, g_comp = 0;
        if ((st = get_text(root, "rebound", reb, sizeof reb, 1, &g_reb, err)) != DS_OK ||
            (st = get_text(root, "compression", comp, sizeof comp, 1, &g_comp, err)) != DS_OK) {
            return st;
        }
        /* The sides mean exactly the SPEC grammar's, as --rebound / --compression do. */
        if (g_reb && g_comp) {
            snprintf(text, sizeof text, "rebound:%s/compression:%s", reb, comp);
        } else if (g_reb) {
            snprintf(text, sizeof text, "rebound:%s", reb);
        } else {
            snprintf(text, sizeof text, "compression:%s", comp);
        }
        if (strchr(reb, ':') != NULL || strchr(reb, '/') != NULL || strchr(comp, ':') != NULL ||
            strchr(comp, '/') != NULL) {
            const char *key = (strchr(reb, ':') || strchr(reb, '/')) ? "rebound" : "compression";
            return ds_error_set(err, DS_EINVAL, key, NAN, "%s: must be LS or LS,HS,KNEE (N s/m, N s/m, m/s)", key);
        }
        if (ds_damper_spec_parse(text, &r->damper, err) != DS_OK) {
            const char *key = g_reb ? "rebound" : "compression";
            ds_error_prefix(err, g_reb && g_comp ? "rebound/compression" : key);
            snprintf(err->param, sizeof err->param, "%s", key);
            return err->code;
        }
    } else if (has_table) {
        char name[256];
        if ((st = get_text(root, "damper-table", name, sizeof name, 0, &given, err)) != DS_OK) {
            return st;
        }
        if (!serve_table_name_ok(name)) {
            return ds_error_set(err, DS_EINVAL, "damper-table", NAN,
                                "damper-table '%.40s': must name an uploaded table (POST /api/table)", name);
        }
        char path[1200];
        snprintf(path, sizeof path, "%s/%s.csv", tables_dir, name);
        if (ds_csv_read_damper_table(path, &r->damper, err) != DS_OK) {
            ds_error_clear(err);
            return ds_error_set(err, DS_EINVAL, "damper-table", NAN,
                                "damper-table '%s': no uploaded table of that name", name);
        }
    }
    return DS_OK;
}

static ds_status read_phase(const json_t *root, serve_request *r, ds_error *err)
{
    char text[16];
    int given = 0;
    ds_status st = get_text(root, "phase", text, sizeof text, 0, &given, err);
    if (st != DS_OK || !given) {
        return st;
    }
    if (strcmp(text, "in") != 0 && strcmp(text, "anti") != 0) {
        return ds_error_set(err, DS_EINVAL, "phase", NAN, "phase = %s: must be in or anti", text);
    }
    if (r->model.n_wheels < 2) {
        return ds_error_set(err, DS_EINVAL, "phase", NAN, "phase applies to the half cars, not to model %s",
                            ds_model_kind_name(r->model.kind));
    }
    r->anti_phase = text[0] == 'a';
    return DS_OK;
}

/* A sweep's road law without the sweep: velocity V [m/s] or amplitude A [m] (default velocity 0.3). */
static ds_status read_law(const json_t *root, serve_request *r, ds_error *err)
{
    double vel = 0.3, amp = 0.0;
    int g_vel = 0, g_amp = 0;
    ds_status st;
    if ((st = get_number(root, "velocity", &vel, &g_vel, err)) != DS_OK ||
        (st = get_number(root, "amplitude", &amp, &g_amp, err)) != DS_OK) {
        return st;
    }
    if (g_vel && g_amp) {
        return ds_error_set(err, DS_EINVAL, "amplitude", NAN, "velocity and amplitude are alternatives: give one");
    }
    const double x = g_amp ? amp : (g_vel ? vel : 0.3);
    if (!(x > 0.0 && x <= 100.0)) {
        const char *key = g_amp ? "amplitude" : "velocity";
        return ds_error_set(err, DS_EINVAL, key, x, "%s = %.17g: must be a number in (0, 100] (%s)", key, x,
                            g_amp ? "m" : "m/s");
    }
    r->law.law = g_amp ? DS_AMPLITUDE_DISPLACEMENT : DS_AMPLITUDE_VELOCITY;
    r->law.amplitude = x;
    r->law.anti_phase = r->anti_phase;
    return DS_OK;
}

static ds_status read_input(const json_t *root, serve_request *r, ds_error *err)
{
    ds_sim_options_default(&r->sim);
    r->sim.max_samples = SERVE_MAX_SAMPLES;
    int given = 0;
    double x = 0.0;
    ds_status st;
    if ((st = get_number(root, "duration", &x, &given, err)) != DS_OK) {
        return st;
    }
    if (given) {
        if (!(x > 0.0)) {
            return ds_error_set(err, DS_EINVAL, "duration", x, "duration = %.17g: must be a number > 0 (s)", x);
        }
        r->sim.duration = x;
        r->duration_given = 1;
    }
    if ((st = get_number(root, "rate", &x, &given, err)) != DS_OK) {
        return st;
    }
    if (given) {
        if (!(x > 0.0)) {
            return ds_error_set(err, DS_EINVAL, "rate", x, "rate = %.17g: must be a number > 0 (Hz)", x);
        }
        r->sim.rate = x;
    }
    /* The CLI's --max-memory: the budget of the shared estimate (budget.h), checked below. */
    if ((st = get_number(root, "max-memory", &x, &given, err)) != DS_OK) {
        return st;
    }
    if (given) {
        if (!(x > 0.0) || !isfinite(x)) {
            return ds_error_set(err, DS_EINVAL, "max-memory", x, "max-memory = %.17g: must be a number > 0 (bytes)", x);
        }
        r->sim.max_bytes = x;
    }
    size_t n = 0;
    if ((st = get_count(root, "substeps", 1, 1000, &n, &given, err)) != DS_OK) {
        return st;
    }
    if (given) {
        r->sim.substeps = (unsigned)n;
    }
    if ((st = get_count(root, "input-order", 1, 5, &n, &given, err)) != DS_OK) {
        return st;
    }
    if (given) {
        if (n != 1 && n != 3 && n != 5) {
            return ds_error_set(err, DS_EINVAL, "input-order", (double)n, "input-order = %zu: must be 1, 3 or 5", n);
        }
        r->sim.input_order = (unsigned)n;
    }
    const int is_step = json_object_get(root, "step") != NULL;
    const int is_sweep = json_object_get(root, "sweep") != NULL;
    if (is_step && is_sweep) {
        return ds_error_set(err, DS_EINVAL, "sweep", NAN, "step and sweep are alternatives: give one road input");
    }
    if (!is_step && json_object_get(root, "ramp") != NULL) {
        return ds_error_set(err, DS_EINVAL, "ramp", NAN, "ramp applies to step only");
    }
    static const char *const sweep_only[] = {"sweep-law", "amplitude", "velocity", NULL};
    for (size_t i = 0; !is_sweep && sweep_only[i] != NULL; i++) {
        if (json_object_get(root, sweep_only[i]) != NULL) {
            return ds_error_set(err, DS_EINVAL, sweep_only[i], NAN, "%s applies to sweep only", sweep_only[i]);
        }
    }
    if (is_step) {
        double a = 0.0, ramp = 0.0;
        if ((st = get_number(root, "step", &a, &given, err)) != DS_OK ||
            (st = get_number(root, "ramp", &ramp, &given, err)) != DS_OK) {
            return st;
        }
        if (ds_road_step(&r->road, a, ramp, err) != DS_OK) {
            ds_error_prefix(err, "step");
            snprintf(err->param, sizeof err->param, "step");
            return err->code;
        }
        r->road_given = 1;
    } else if (is_sweep) {
        char text[128];
        if ((st = get_text(root, "sweep", text, sizeof text, 0, &given, err)) != DS_OK) {
            return st;
        }
        double f0 = 0.0, f1 = 0.0, t = 0.0;
        char tail = 0;
        if (sscanf(text, "%lf:%lf:%lf%c", &f0, &f1, &t, &tail) != 3 || !isfinite(f0) || !isfinite(f1) ||
            !isfinite(t)) {
            return ds_error_set(err, DS_EINVAL, "sweep", NAN, "sweep = %s: must be F0:F1:T (Hz, Hz, s)", text);
        }
        ds_sweep_law law = DS_SWEEP_LOG;
        char lawtext[16];
        if ((st = get_text(root, "sweep-law", lawtext, sizeof lawtext, 0, &given, err)) != DS_OK) {
            return st;
        }
        if (given) {
            if (strcmp(lawtext, "log") != 0 && strcmp(lawtext, "linear") != 0) {
                return ds_error_set(err, DS_EINVAL, "sweep-law", NAN, "sweep-law = %s: must be log or linear",
                                    lawtext);
            }
            law = lawtext[1] == 'o' ? DS_SWEEP_LOG : DS_SWEEP_LINEAR;
        }
        double amp = 0.0, vel = 0.0;
        int g_amp = 0, g_vel = 0;
        if ((st = get_number(root, "amplitude", &amp, &g_amp, err)) != DS_OK ||
            (st = get_number(root, "velocity", &vel, &g_vel, err)) != DS_OK) {
            return st;
        }
        if (g_amp == g_vel) {
            return ds_error_set(err, DS_EINVAL, "amplitude", NAN,
                                "sweep needs exactly one of amplitude A (m) or velocity V (m/s)");
        }
        if (ds_road_sweep(&r->road, f0, f1, t, law, g_vel ? DS_AMPLITUDE_VELOCITY : DS_AMPLITUDE_DISPLACEMENT,
                          g_vel ? vel : amp, err) != DS_OK) {
            ds_error_prefix(err, "sweep");
            snprintf(err->param, sizeof err->param, "sweep");
            return err->code;
        }
        r->road_given = 1;
    }
    if (r->road_given) {
        r->road.anti_phase = r->anti_phase;
        /* The run's size before any memory is taken (the library refuses it too, later). */
        const double samples = floor(r->sim.duration * r->sim.rate + 1e-9) + 1.0;
        if (!(samples <= (double)SERVE_MAX_SAMPLES)) {
            return ds_error_set(err, DS_ETOOBIG, "duration", r->sim.duration,
                                "duration %.6g s at rate %.6g Hz records %.6g samples: at most %u per run", r->sim.duration,
                                r->sim.rate, samples, SERVE_MAX_SAMPLES);
        }
        /* The one budget every front end shares (a 400 naming "duration" when over it). */
        ds_status b = ds_budget_runs(r->model.kind, &r->sim, r->road.kind == DS_ROAD_SWEEP, 1, "the job", NULL, err);
        if (b != DS_OK) {
            return b;
        }
    }
    return DS_OK;
}

static ds_status read_grid(const json_t *root, serve_request *r, ds_error *err)
{
    const json_t *list = json_object_get(root, "freq");
    double fmin = 0.1, fmax = 20.0;
    size_t points = 400;
    int g_min = 0, g_max = 0, g_points = 0;
    ds_status st;
    if ((st = get_number(root, "fmin", &fmin, &g_min, err)) != DS_OK ||
        (st = get_number(root, "fmax", &fmax, &g_max, err)) != DS_OK ||
        (st = get_count(root, "points", 2, SERVE_MAX_POINTS, &points, &g_points, err)) != DS_OK) {
        return st;
    }
    if (list != NULL) {
        if (g_min || g_max || g_points) {
            return ds_error_set(err, DS_EINVAL, "freq", NAN, "freq and fmin/fmax/points are alternatives: give one");
        }
        if (!json_is_array(list) || json_array_size(list) == 0 || json_array_size(list) > SERVE_MAX_POINTS) {
            return ds_error_set(err, DS_EINVAL, "freq", NAN, "freq: must be a list of 1 to %u frequencies (Hz)",
                                SERVE_MAX_POINTS);
        }
        r->n_freq = json_array_size(list);
        r->freq = malloc(r->n_freq * sizeof *r->freq);
        if (r->freq == NULL) {
            return ds_error_set(err, DS_ENOMEM, "freq", NAN, "freq: out of memory");
        }
        for (size_t i = 0; i < r->n_freq; i++) {
            const json_t *v = json_array_get(list, i);
            double f = json_is_number(v) ? json_number_value(v) : NAN;
            if (!(f > 0.0) || !isfinite(f)) {
                return ds_error_set(err, DS_EINVAL, "freq", f, "freq[%zu]: must be a number > 0 (Hz)", i);
            }
            r->freq[i] = f;
        }
        return DS_OK;
    }
    if (!(fmin > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "fmin", fmin, "fmin = %.17g: must be a number > 0 (Hz)", fmin);
    }
    if (!(fmax > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "fmax", fmax, "fmax = %.17g: must be a number > 0 (Hz)", fmax);
    }
    if (!(fmin < fmax)) {
        return ds_error_set(err, DS_EINVAL, "fmin", fmin, "fmin = %g Hz must be below fmax = %g Hz", fmin, fmax);
    }
    r->freq = malloc(points * sizeof *r->freq);
    if (r->freq == NULL) {
        return ds_error_set(err, DS_ENOMEM, "points", NAN, "points: out of memory");
    }
    r->n_freq = points;
    return ds_frf_log_grid(fmin, fmax, points, r->freq, err);
}

static ds_status read_curve(const json_t *root, serve_request *r, ds_error *err)
{
    r->vmax = 1.0;
    r->curve_points = 201;
    int given = 0;
    ds_status st = get_number(root, "vmax", &r->vmax, &given, err);
    if (st == DS_OK && !(r->vmax > 0.0 && r->vmax <= 100.0)) {
        return ds_error_set(err, DS_EINVAL, "vmax", r->vmax, "vmax = %.17g: must be a number in (0, 100] (m/s)",
                            r->vmax);
    }
    if (st == DS_OK) {
        st = get_count(root, "points", 2, SERVE_MAX_POINTS, &r->curve_points, &given, err);
    }
    return st;
}

/* The sweep analysis' own keys, as `dampspec sweep` takes them (--bands, --estimator, --nfft). */
static ds_status read_sweep(const json_t *root, serve_request *r, ds_error *err)
{
    char text[512];
    int given = 0;
    ds_status st = get_text(root, "bands", text, sizeof text, 0, &given, err);
    if (st != DS_OK) {
        return st;
    }
    if (given && ds_bandrms_parse(text, &r->bands, err) != DS_OK) {
        ds_error_prefix(err, "bands");
        snprintf(err->param, sizeof err->param, "bands");
        return err->code;
    }
    if ((st = get_text(root, "estimator", text, sizeof text, 0, &given, err)) != DS_OK) {
        return st;
    }
    if (given && ds_spectral_method_parse(text, &r->spectral.method, err) != DS_OK) {
        ds_error_prefix(err, "estimator");
        snprintf(err->param, sizeof err->param, "estimator");
        return err->code;
    }
    size_t nfft = 0;
    if ((st = get_count(root, "nfft", 2, SERVE_MAX_SAMPLES, &nfft, &given, err)) != DS_OK) {
        return st;
    }
    if (given) {
        if (r->spectral.method != DS_SPECTRAL_WELCH) {
            return ds_error_set(err, DS_EINVAL, "nfft", (double)nfft, "nfft applies to estimator welch only");
        }
        r->spectral.nfft = nfft;
    }
    return DS_OK;
}

/* "mount-damper": "MOUNT=SPEC" or a list of them, over the base curve at every mount (the CLI's
 * --mount-damper: same names, same order rule, same messages). */
static ds_status read_mounts(const json_t *root, serve_request *r, ds_error *err)
{
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        r->dampers[j] = r->damper;
    }
    const json_t *v = json_object_get(root, "mount-damper");
    if (v == NULL) {
        return DS_OK;
    }
    const size_t n = json_is_array(v) ? json_array_size(v) : 1;
    if (!(json_is_string(v) || json_is_array(v)) || n > 4 * DS_MAX_MOUNTS) {
        return ds_error_set(err, DS_EINVAL, "mount-damper", NAN,
                            "mount-damper: must be MOUNT=SPEC or a list of at most %d of them", 4 * DS_MAX_MOUNTS);
    }
    char names[160];
    ds_model_mount_names(&r->model, names, sizeof names);
    for (size_t k = 0; k < n; k++) {
        const json_t *item = json_is_array(v) ? json_array_get(v, k) : v;
        if (!json_is_string(item)) {
            return ds_error_set(err, DS_EINVAL, "mount-damper", NAN, "mount-damper[%zu]: must be MOUNT=SPEC", k);
        }
        const char *text = json_string_value(item);
        const char *eq = strchr(text, '=');
        char mount[32];
        const size_t len = eq != NULL ? (size_t)(eq - text) : 0;
        if (eq == NULL || len == 0 || len >= sizeof mount || eq[1] == '\0') {
            return ds_error_set(err, DS_EINVAL, "mount-damper", NAN,
                                "mount-damper %.60s: must be MOUNT=SPEC, MOUNT one of the %s model's: %s", text,
                                ds_model_kind_name(r->model.kind), names);
        }
        memcpy(mount, text, len);
        mount[len] = '\0';
        int sel[DS_MAX_MOUNTS];
        if (ds_model_mount_select(&r->model, mount, sel) == 0) {
            return ds_error_set(err, DS_EINVAL, "mount-damper", NAN,
                                "mount-damper %.60s: the %s model has no mount '%s' (its mounts: %s)", text,
                                ds_model_kind_name(r->model.kind), mount, names);
        }
        ds_damper d;
        if (ds_damper_spec_parse(eq + 1, &d, err) != DS_OK) {
            char pre[96];
            snprintf(pre, sizeof pre, "mount-damper %.60s", text);
            ds_error_prefix(err, pre);
            snprintf(err->param, sizeof err->param, "mount-damper");
            return err->code;
        }
        for (size_t j = 0; j < r->model.n_mounts; j++) {
            if (sel[j]) {
                r->dampers[j] = d;
                r->any_mount_given = 1;
            }
        }
    }
    return DS_OK;
}

static ds_status read_channels(const json_t *root, serve_request *r, ds_error *err)
{
    const json_t *list = json_object_get(root, "channels");
    if (list == NULL) {
        return DS_OK;
    }
    if (!json_is_array(list) || json_array_size(list) > DS_MAX_CHANNELS) {
        return ds_error_set(err, DS_EINVAL, "channels", NAN, "channels: must be a list of at most %d channel names",
                            DS_MAX_CHANNELS);
    }
    for (size_t i = 0; i < json_array_size(list); i++) {
        const json_t *v = json_array_get(list, i);
        if (!json_is_string(v)) {
            return ds_error_set(err, DS_EINVAL, "channels", NAN, "channels[%zu]: must be a channel name", i);
        }
        r->channels[r->n_channels++] = json_string_value(v);
    }
    return DS_OK;
}

ds_status serve_request_read(const json_t *root, unsigned keys, const char *tables_dir, serve_request *r,
                             ds_error *err)
{
    memset(r, 0, sizeof *r);
    ds_vehicle_default(&r->vehicle, DS_MODEL_QUARTER2);
    ds_damper_linear(&r->damper, 2113.62, NULL);
    ds_sim_options_default(&r->sim);
    ds_bandrms_default_bands(&r->bands);
    ds_spectral_options_default(&r->spectral);
    if (!json_is_object(root)) {
        return ds_error_set(err, DS_EINVAL, "body", NAN, "the request body must be one JSON object");
    }
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)root, key, v)
    {
        if (!key_allowed(key, keys)) {
            return unknown_key(key, keys, err);
        }
    }
    ds_status st = read_car(root, tables_dir, r, err);
    if (st == DS_OK) {
        st = read_mounts(root, r, err);
    }
    if (st == DS_OK && (keys & (SERVE_KEYS_INPUT | SERVE_KEYS_GRID | SERVE_KEYS_LAW))) {
        st = read_phase(root, r, err);
    }
    if (st == DS_OK && (keys & SERVE_KEYS_LAW)) {
        st = read_law(root, r, err);
    }
    if (st == DS_OK && (keys & SERVE_KEYS_INPUT)) {
        st = read_input(root, r, err);
    }
    if (st == DS_OK && (keys & SERVE_KEYS_GRID)) {
        st = read_grid(root, r, err);
    }
    if (st == DS_OK && (keys & SERVE_KEYS_CURVE)) {
        st = read_curve(root, r, err);
    }
    if (st == DS_OK && (keys & SERVE_KEYS_CHANNELS)) {
        st = read_channels(root, r, err);
    }
    if (st == DS_OK && (keys & SERVE_KEYS_SWEEP)) {
        st = read_sweep(root, r, err);
    }
    if (st != DS_OK) {
        serve_request_free(r);
    }
    return st;
}

void serve_request_free(serve_request *r)
{
    free(r->freq);
    r->freq = NULL;
    r->n_freq = 0;
}

int serve_table_name_ok(const char *name)
{
    size_t n = strlen(name);
    if (n == 0 || n >= SERVE_TABLE_NAME_MAX || name[0] == '-' || name[0] == '_') {
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        char c = name[i];
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) {
            return 0;
        }
    }
    return 1;
}
