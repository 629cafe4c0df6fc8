/* json_sweep.c: the JSON shape of a sweep analysis (sweep.h), as `dampspec sweep --json` prints it.
 * SPDX-License-Identifier: MIT */
#include <dampspec/json.h>

#include <dampspec/damper_spec.h>

#include "json_impl.h"

static json_t *regions_json(const ds_band_regions *r)
{
    int ok = 1;
    json_t *o = json_object();
    for (size_t q = 0; q < DS_REGION_COUNT; q++) {
        ds_jput(o, ds_region_name((ds_region)q), ds_json_number(r->fraction[q]), &ok);
    }
    return ds_jfinish(o, ok);
}

static json_t *crossing_json(const ds_knee_crossing *x, const char *mount)
{
    int ok = 1;
    json_t *o = json_object();
    if (mount[0] != '\0') {
        ds_jput(o, "mount", json_string(mount), &ok);
    }
    ds_jput(o, "t", ds_json_number(x->t), &ok);
    ds_jput(o, "f_hz", ds_json_number(x->f_hz), &ok);
    ds_jput(o, "direction", json_string(ds_knee_side_name(x->side)), &ok);
    ds_jput(o, "into", json_string(x->entering ? "high_speed" : "low_speed"), &ok);
    return ds_jfinish(o, ok);
}

/* "tfestimate": the estimator, its input, the bins and every channel's mag, phase (and coherence). */
static json_t *tfestimate_json(const ds_sweep_result *r, int *ok)
{
    int welch = r->spectral.method == DS_SPECTRAL_WELCH;
    json_t *tf = json_object();
    ds_jput(tf, "estimator", json_string(ds_spectral_method_name(r->spectral.method)), ok);
    ds_jput(tf, "input", json_string(r->input), ok);
    if (welch) {
        ds_jput(tf, "nfft", json_integer((json_int_t)r->spectral.nfft), ok);
        ds_jput(tf, "overlap", ds_json_number(r->spectral.overlap), ok);
    }
    ds_jput(tf, "frequency_hz", ds_json_array(r->f_hz, r->n_bins), ok);
    for (size_t e = 0; e < r->n_est; e++) {
        const ds_sweep_channel *c = &r->est[e];
        json_t *o = ds_jput(tf, c->name, json_object(), ok);
        ds_jput(o, "mag", ds_json_array(c->mag, r->n_bins), ok);
        ds_jput(o, "phase_deg", ds_json_array(c->phase_deg, r->n_bins), ok);
        if (welch) {
            ds_jput(o, "coherence", ds_json_array(c->coherence, r->n_bins), ok);
        }
    }
    return tf;
}

/* "bands": per band its edges, every channel's time and spectral RMS and peak, the damper regions. */
static json_t *bands_json(const ds_sweep_result *r, int half, int *ok)
{
    json_t *bands = json_array();
    for (size_t b = 0; b < r->bands.n; b++) {
        json_t *o = ds_jappend(bands, json_object(), ok);
        ds_jput(o, "lo_hz", ds_json_number(r->bands.band[b].lo_hz), ok);
        ds_jput(o, "hi_hz", ds_json_number(r->bands.band[b].hi_hz), ok);
        json_t *tr = ds_jput(o, "time_rms", json_object(), ok);
        json_t *sr = ds_jput(o, "spectral_rms", json_object(), ok);
        json_t *pk = ds_jput(o, "peak", json_object(), ok);
        for (size_t e = 0; e < r->n_est; e++) {
            const ds_sweep_channel *c = &r->est[e];
            ds_jput(tr, c->name, ds_json_number(c->time_rms[b]), ok);
            ds_jput(sr, c->name, ds_json_number(c->spectral_rms[b]), ok);
            json_t *p = ds_jput(pk, c->name, json_object(), ok);
            ds_jput(p, "mag", ds_json_number(c->peak[b].mag), ok);
            ds_jput(p, "f_hz", ds_json_number(c->peak[b].f_hz), ok);
        }
        ds_jput(o, "samples", json_integer((json_int_t)r->mount[0].regions[b].samples), ok);
        if (half) {
            json_t *dr = ds_jput(o, "damper_regions", json_object(), ok);
            for (size_t m = 0; m < r->n_mounts; m++) {
                ds_jput(dr, r->mount[m].name, regions_json(&r->mount[m].regions[b]), ok);
            }
        } else {
            ds_jput(o, "damper_regions", regions_json(&r->mount[0].regions[b]), ok);
        }
    }
    return bands;
}

json_t *ds_json_sweep(const ds_model *model, const ds_damper *damper, json_t *input, const ds_sweep_result *r)
{
    if (model == NULL || damper == NULL || r == NULL || r->n_mounts == 0) {
        json_decref(input);
        return NULL;
    }
    int half = r->n_mounts > 1 || r->mount[0].name[0] != '\0';
    int ok = 1;
    json_t *root = json_object();
    char spec[256];
    ds_damper_spec_format(damper, spec, sizeof spec);
    ds_jput(root, "model", json_string(ds_model_kind_name(model->kind)), &ok);
    ds_jput(root, "damper", json_string(spec), &ok);
    ds_jput(root, "input", input, &ok);
    ds_jput(root, "tfestimate", tfestimate_json(r, &ok), &ok);
    ds_jput(root, "bands", bands_json(r, half, &ok), &ok);
    json_t *kc = ds_jput(root, "knee_crossings", json_array(), &ok);
    json_t *leave = half ? json_object() : NULL;
    for (size_t m = 0; m < r->n_mounts; m++) {
        const ds_sweep_mount *mr = &r->mount[m];
        for (size_t k = 0; k < mr->n_listed; k++) {
            ds_jappend(kc, crossing_json(&mr->crossings[k], mr->name), &ok);
        }
        json_t *l = json_object();
        ds_jput(l, "t", ds_json_number(mr->t_leave), &ok);
        ds_jput(l, "f_hz", ds_json_number(mr->f_leave_hz), &ok);
        ds_jput(l, "crossings", json_integer((json_int_t)mr->n_crossings), &ok);
        if (half) {
            ds_jput(leave, mr->name, l, &ok);
        } else {
            leave = l;
        }
    }
    ds_jput(root, "leaves_low_speed", leave, &ok);
    return ds_jfinish(root, ok);
}
