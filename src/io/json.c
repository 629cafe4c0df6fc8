/* json.c: JSON output helpers (include/dampspec/json.h): jansson trees for modes, frequency response,
 * step metrics and channel summaries, and a serialiser whose numbers are the shortest text that reads
 * back exactly (15 significant digits when they round-trip through strtod, else 17), NaN/Inf -> null.
 * SPDX-License-Identifier: MIT */
#include <dampspec/json.h>
#include <dampspec/number_text.h>

#include <dampspec/atomic_file.h>
#include <dampspec/damper.h>

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_impl.h"
#include "strbuf_impl.h"

#define PI 3.14159265358979323846

json_t *ds_json_number(double x)
{
    if (!isfinite(x)) {
        return json_null();
    }
    return json_real(x);
}

json_t *ds_json_array(const double x[], size_t n)
{
    json_t *a = json_array();
    if (a == NULL) {
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        if (json_array_append_new(a, ds_json_number(x[i])) != 0) {
            json_decref(a);
            return NULL;
        }
    }
    return a;
}

/* ---- serialiser ---------------------------------------------------------------------------- */

static void sb_indent(ds_strbuf *b, int indent, int depth)
{
    ds_strbuf_put(b, "\n", 1);
    for (int i = 0; i < indent * depth; i++) {
        ds_strbuf_put(b, " ", 1);
    }
}

/* The shortest of %.15g / %.17g that strtod reads back to exactly x, with '.' as the decimal point
 * whatever the locale, and ".0" appended to integral values so a reader keeps them real. */
static void format_real(double x, char out[40])
{
    ds_number_format(out, 40, x);
    if (strpbrk(out, ".eE") == NULL) {
        strcat(out, ".0");
    }
}

static int is_scalar(const json_t *v)
{
    return !json_is_object(v) && !json_is_array(v);
}

static void dump_value(ds_strbuf *b, const json_t *v, int indent, int depth);

static void dump_string(ds_strbuf *b, const char *s)
{
    /* jansson does the escaping (UTF-8 validation, control characters). */
    json_t *str = json_string(s);
    char *text = str ? json_dumps(str, JSON_ENCODE_ANY) : NULL;
    if (text == NULL) {
        b->failed = 1;
    } else {
        ds_strbuf_puts(b, text);
    }
    free(text);
    json_decref(str);
}

static void dump_value(ds_strbuf *b, const json_t *v, int indent, int depth)
{
    char num[48];
    switch (json_typeof(v)) {
    case JSON_OBJECT: {
        if (json_object_size(v) == 0) {
            ds_strbuf_puts(b, "{}");
            break;
        }
        ds_strbuf_puts(b, "{");
        const char *key;
        json_t *item;
        int first = 1;
        /* json_object_foreach takes a non-const object but does not modify it. */
        json_t *obj = (json_t *)v;
        json_object_foreach(obj, key, item)
        {
            if (!first) {
                ds_strbuf_puts(b, indent ? "," : ", ");
            }
            first = 0;
            if (indent) {
                sb_indent(b, indent, depth + 1);
            }
            dump_string(b, key);
            ds_strbuf_puts(b, ": ");
            dump_value(b, item, indent, depth + 1);
        }
        if (indent) {
            sb_indent(b, indent, depth);
        }
        ds_strbuf_puts(b, "}");
        break;
    }
    case JSON_ARRAY: {
        size_t n = json_array_size(v);
        if (n == 0) {
            ds_strbuf_puts(b, "[]");
            break;
        }
        /* Arrays of scalars (number lists) stay on one line even when pretty-printing. */
        int flat = 1;
        for (size_t i = 0; i < n; i++) {
            flat = flat && is_scalar(json_array_get(v, i));
        }
        ds_strbuf_puts(b, "[");
        for (size_t i = 0; i < n; i++) {
            if (i > 0) {
                ds_strbuf_puts(b, (indent && !flat) ? "," : ", ");
            }
            if (indent && !flat) {
                sb_indent(b, indent, depth + 1);
            }
            dump_value(b, json_array_get(v, i), indent, depth + 1);
        }
        if (indent && !flat) {
            sb_indent(b, indent, depth);
        }
        ds_strbuf_puts(b, "]");
        break;
    }
    case JSON_STRING:
        dump_string(b, json_string_value(v));
        break;
    case JSON_INTEGER:
        snprintf(num, sizeof num, "%" JSON_INTEGER_FORMAT, json_integer_value(v));
        ds_strbuf_puts(b, num);
        break;
    case JSON_REAL: {
        double x = json_real_value(v);
        if (!isfinite(x)) {
            ds_strbuf_puts(b, "null");
        } else {
            format_real(x, num);
            ds_strbuf_puts(b, num);
        }
        break;
    }
    case JSON_TRUE:
        ds_strbuf_puts(b, "true");
        break;
    case JSON_FALSE:
        ds_strbuf_puts(b, "false");
        break;
    case JSON_NULL:
    default:
        ds_strbuf_puts(b, "null");
        break;
    }
}

char *ds_json_dumps(const json_t *root, int indent)
{
    ds_strbuf b = {NULL, 0, 0, 0};
    if (root == NULL) {
        return NULL;
    }
    if (indent < 0) {
        indent = 0;
    }
    dump_value(&b, root, indent, 0);
    if (b.failed) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

ds_status ds_json_dump_file(const char *path, const json_t *root, ds_error *err)
{
    if (path == NULL || path[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "JSON output path is empty: a file name is required");
    }
    if (root == NULL) {
        return ds_error_set(err, DS_EINVAL, "root", NAN, "%s: no JSON value to write", path);
    }
    char *text = ds_json_dumps(root, 2);
    if (text == NULL) {
        return ds_error_set(err, DS_ENOMEM, "path", NAN, "%s: out of memory serialising JSON", path);
    }
    size_t n = strlen(text);
    char *line = realloc(text, n + 2);
    if (line == NULL) {
        free(text);
        return ds_error_set(err, DS_ENOMEM, "path", NAN, "%s: out of memory serialising JSON", path);
    }
    line[n] = '\n';
    line[n + 1] = '\0';
    ds_status st = ds_atomic_write_text(path, line, err);
    free(line);
    return st;
}

/* ---- domain objects ------------------------------------------------------------------------ */

json_t *ds_jput(json_t *obj, const char *key, json_t *value, int *ok)
{
    if (obj == NULL || value == NULL) {
        json_decref(value);
        *ok = 0;
        return NULL;
    }
    if (json_object_set_new(obj, key, value) != 0) { /* jansson released value */
        *ok = 0;
        return NULL;
    }
    return value;
}

json_t *ds_jappend(json_t *arr, json_t *value, int *ok)
{
    if (arr == NULL || value == NULL) {
        json_decref(value);
        *ok = 0;
        return NULL;
    }
    if (json_array_append_new(arr, value) != 0) {
        *ok = 0;
        return NULL;
    }
    return value;
}

json_t *ds_jfinish(json_t *root, int ok)
{
    if (!ok) {
        json_decref(root);
        return NULL;
    }
    return root;
}

json_t *ds_json_modes(const ds_model *model, const ds_modes *modes)
{
    if (modes == NULL) {
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    size_t dof = model ? model->dof : DS_MAX_DOF;
    size_t n_mounts = model ? model->n_mounts : DS_MAX_MOUNTS;
    if (model != NULL) {
        ds_jput(root, "model", json_string(ds_model_kind_name(model->kind)), &ok);
    }
    ds_jput(root, "linearised", json_boolean(modes->linearised), &ok);
    ds_jput(root, "damping", ds_json_array(modes->c_mount, n_mounts), &ok);
    json_t *list = ds_jput(root, "modes", json_array(), &ok);
    for (size_t i = 0; ok && i < modes->n; i++) {
        const ds_mode *m = &modes->mode[i];
        json_t *o = ds_jappend(list, json_object(), &ok);
        if (o == NULL) {
            break;
        }
        ds_jput(o, "label", json_string(m->label ? m->label : ""), &ok);
        ds_jput(o, "omega_n", ds_json_number(m->omega_n), &ok);
        ds_jput(o, "f_n", ds_json_number(m->f_n), &ok);
        ds_jput(o, "zeta", ds_json_number(m->zeta), &ok);
        ds_jput(o, "oscillatory", json_boolean(m->oscillatory), &ok);
        json_t *pole = ds_jput(o, "pole", json_object(), &ok);
        if (pole != NULL) {
            ds_jput(pole, "re", ds_json_number(m->re), &ok);
            ds_jput(pole, "im", ds_json_number(m->im), &ok);
        }
        if (model != NULL) {
            json_t *e = ds_jput(o, "energy", json_object(), &ok);
            for (size_t k = 0; e != NULL && k < dof; k++) {
                ds_jput(e, model->coord[k] ? model->coord[k] : "?", ds_json_number(m->energy[k]), &ok);
            }
        } else {
            ds_jput(o, "energy", ds_json_array(m->energy, dof), &ok);
        }
    }
    return ds_jfinish(root, ok);
}

/* Reads one complex quantity (coordinate, acceleration, tyre force, travel) of a point, so that one
 * helper builds the {"mag": [...], "phase_deg": [...]} series of every quantity. */
typedef void (*frf_get)(const ds_frf_point *p, size_t index, double *re, double *im);

static void get_q(const ds_frf_point *p, size_t k, double *re, double *im)
{
    *re = p->q_re[k];
    *im = p->q_im[k];
}

/* Acceleration -w^2 X, w = 2 pi f. */
static void get_acc(const ds_frf_point *p, size_t k, double *re, double *im)
{
    double w = 2.0 * PI * p->f_hz;
    *re = -w * w * p->q_re[k];
    *im = -w * w * p->q_im[k];
}

static void get_tyre(const ds_frf_point *p, size_t w, double *re, double *im)
{
    *re = p->tyre_re[w];
    *im = p->tyre_im[w];
}

static void get_travel(const ds_frf_point *p, size_t j, double *re, double *im)
{
    *re = p->travel_re[j];
    *im = p->travel_im[j];
}

static json_t *frf_series(const ds_frf_point pts[], size_t n, frf_get get, size_t index)
{
    json_t *o = json_object();
    json_t *mag = json_array();
    json_t *ph = json_array();
    int ok = o && mag && ph;
    for (size_t i = 0; ok && i < n; i++) {
        double re, im;
        get(&pts[i], index, &re, &im);
        /* Magnitude and phase by the analysis layer's definitions, the phase folded into (-180, 180]
         * (atan2 gives -180 on the negative real axis when the imaginary part is -0). */
        double phase = ds_frf_phase_deg(re, im);
        if (phase == -180.0) {
            phase = 180.0;
        }
        ok = json_array_append_new(mag, ds_json_number(ds_frf_mag(re, im))) == 0 &&
             json_array_append_new(ph, ds_json_number(phase)) == 0;
    }
    if (o != NULL) {
        ds_jput(o, "mag", mag, &ok);
        ds_jput(o, "phase_deg", ph, &ok);
    } else {
        json_decref(mag);
        json_decref(ph);
    }
    return ds_jfinish(o, ok);
}

json_t *ds_json_frf(const ds_model *model, const ds_frf_point pts[], size_t n, int linearised)
{
    if (model == NULL || (pts == NULL && n > 0)) {
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    ds_jput(root, "model", json_string(ds_model_kind_name(model->kind)), &ok);
    ds_jput(root, "linearised", json_boolean(linearised), &ok);
    json_t *f = ds_jput(root, "frequency_hz", json_array(), &ok);
    for (size_t i = 0; ok && i < n; i++) {
        ok = json_array_append_new(f, ds_json_number(pts[i].f_hz)) == 0;
    }
    ds_jput(root, "transmissibility", frf_series(pts, n, get_q, 0), &ok);
    ds_jput(root, "body_acceleration", frf_series(pts, n, get_acc, 0), &ok);
    int half = model->n_mounts > 1 || model->n_wheels > 1;
    if (model->has_tyre) {
        if (!half) {
            ds_jput(root, "tyre_force", frf_series(pts, n, get_tyre, 0), &ok);
        } else {
            json_t *t = ds_jput(root, "tyre_force", json_object(), &ok);
            for (size_t w = 0; t != NULL && w < model->n_wheels; w++) {
                ds_jput(t, model->wheel[w], frf_series(pts, n, get_tyre, w), &ok);
            }
        }
    }
    if (!half) {
        ds_jput(root, "travel", frf_series(pts, n, get_travel, 0), &ok);
    } else {
        json_t *t = ds_jput(root, "travel", json_object(), &ok);
        for (size_t j = 0; t != NULL && j < model->n_mounts; j++) {
            ds_jput(t, model->mount[j], frf_series(pts, n, get_travel, j), &ok);
        }
    }
    /* Every other coordinate by its channel stem, with its acceleration. */
    for (size_t k = 1; ok && k < model->dof; k++) {
        char key[96];
        ds_jput(root, model->coord[k], frf_series(pts, n, get_q, k), &ok);
        snprintf(key, sizeof key, "%s_acceleration", model->coord[k]);
        ds_jput(root, key, frf_series(pts, n, get_acc, k), &ok);
    }
    return ds_jfinish(root, ok);
}

static json_t *min_max(double lo, double hi)
{
    json_t *o = json_object();
    int ok = o != NULL;
    if (o != NULL) {
        ds_jput(o, "min", ds_json_number(lo), &ok);
        ds_jput(o, "max", ds_json_number(hi), &ok);
    }
    return ds_jfinish(o, ok);
}

json_t *ds_json_step_metrics(const ds_step_metrics *m)
{
    if (m == NULL) {
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    for (size_t i = 0; i < m->n_bodies && i < DS_MAX_DOF; i++) {
        const ds_step_body *b = &m->body[i];
        json_t *o = ds_jput(root, b->name ? b->name : "?", json_object(), &ok);
        if (o == NULL) {
            break;
        }
        ds_jput(o, "final", ds_json_number(b->info.final), &ok);
        ds_jput(o, "peak", ds_json_number(b->info.peak), &ok);
        ds_jput(o, "peak_time", ds_json_number(b->info.peak_time), &ok);
        ds_jput(o, "overshoot_pct", ds_json_number(b->info.overshoot_pct), &ok);
        ds_jput(o, "undershoot_pct", ds_json_number(b->info.undershoot_pct), &ok);
        ds_jput(o, "rise_time", ds_json_number(b->info.rise_time), &ok);
        ds_jput(o, "settling_time", ds_json_number(b->info.settling_time), &ok);
        ds_jput(o, "settled", json_boolean(b->info.settled), &ok);
        ds_jput(o, "peak_acceleration", ds_json_number(b->peak_acceleration), &ok);
        ds_jput(o, "peak_acceleration_time", ds_json_number(b->peak_acceleration_time), &ok);
        ds_jput(o, "peak_jerk", ds_json_number(b->peak_jerk), &ok);
        ds_jput(o, "rms_acceleration", ds_json_number(b->rms_acceleration), &ok);
    }
    size_t nm = m->n_mounts < DS_MAX_MOUNTS ? m->n_mounts : DS_MAX_MOUNTS;
    if (nm == 1 && (m->mount[0].name == NULL || m->mount[0].name[0] == '\0')) {
        const ds_step_mount *d = &m->mount[0];
        ds_jput(root, "travel", min_max(d->travel_min, d->travel_max), &ok);
        ds_jput(root, "damper_velocity", min_max(d->velocity_min, d->velocity_max), &ok);
        ds_jput(root, "damper_force", min_max(d->force_min, d->force_max), &ok);
    } else {
        json_t *tr = ds_jput(root, "travel", json_object(), &ok);
        json_t *ve = ds_jput(root, "damper_velocity", json_object(), &ok);
        json_t *fo = ds_jput(root, "damper_force", json_object(), &ok);
        for (size_t j = 0; ok && j < nm; j++) {
            const ds_step_mount *d = &m->mount[j];
            const char *name = d->name ? d->name : "?";
            ds_jput(tr, name, min_max(d->travel_min, d->travel_max), &ok);
            ds_jput(ve, name, min_max(d->velocity_min, d->velocity_max), &ok);
            ds_jput(fo, name, min_max(d->force_min, d->force_max), &ok);
        }
    }
    return ds_jfinish(root, ok);
}

static int is_region_channel(const char *name)
{
    size_t n = strlen(name);
    const char *suffix = "damper_region";
    size_t k = strlen(suffix);
    return n >= k && strcmp(name + n - k, suffix) == 0;
}

json_t *ds_json_channel_summary(const ds_channels *ch)
{
    if (ch == NULL) {
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    for (size_t c = 0; ok && c < ch->n_ch; c++) {
        const char *name = ch->name[c];
        const double *x = ch->data + c * ch->n;
        if (name == NULL || strcmp(name, "time") == 0) {
            continue;
        }
        json_t *o = ds_jput(root, name, json_object(), &ok);
        if (o == NULL) {
            break;
        }
        if (is_region_channel(name)) {
            /* Fraction of the recorded samples spent in each region of the curve. */
            size_t count[DS_REGION_COUNT] = {0};
            for (size_t i = 0; i < ch->n; i++) {
                double r = x[i];
                if (r >= 0.0 && r < (double)DS_REGION_COUNT) {
                    count[(size_t)r]++;
                }
            }
            for (size_t r = 0; r < DS_REGION_COUNT; r++) {
                double share = ch->n ? (double)count[r] / (double)ch->n : NAN;
                ds_jput(o, ds_region_name((ds_region)r), ds_json_number(share), &ok);
            }
            continue;
        }
        double lo = INFINITY, hi = -INFINITY, ss = 0.0;
        for (size_t i = 0; i < ch->n; i++) {
            lo = fmin(lo, x[i]);
            hi = fmax(hi, x[i]);
            ss += x[i] * x[i];
        }
        double rms = ch->n ? sqrt(ss / (double)ch->n) : NAN;
        ds_jput(o, "unit", json_string(ch->unit[c] ? ch->unit[c] : ""), &ok);
        ds_jput(o, "min", ds_json_number(ch->n ? lo : NAN), &ok);
        ds_jput(o, "max", ds_json_number(ch->n ? hi : NAN), &ok);
        ds_jput(o, "rms", ds_json_number(rms), &ok);
    }
    return ds_jfinish(root, ok);
}
