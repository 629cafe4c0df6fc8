/* json_doc.c: the whole --json documents of `dampspec modes`, `frf` and `simulate` (json_doc.h), shared
 * by the CLI and `dampspec serve`. Any failed jansson call releases the tree and returns NULL.
 * SPDX-License-Identifier: MIT */
#include <dampspec/json_doc.h>

#include <dampspec/damper_spec.h>
#include <dampspec/json.h>

/* Set key to a new reference v (NULL counts as failure); on failure release root and return 0. */
static int put(json_t **root, const char *key, json_t *v)
{
    if (*root == NULL) {
        json_decref(v);
        return 0;
    }
    if (v == NULL || json_object_set_new(*root, key, v) != 0) {
        json_decref(*root);
        *root = NULL;
        return 0;
    }
    return 1;
}

static json_t *spec_string(const ds_damper *damper)
{
    char spec[256];
    ds_damper_spec_format(damper, spec, sizeof spec);
    return json_string(spec);
}

json_t *ds_json_input(const ds_model *model, const ds_road *r, const ds_sim_options *sim, size_t samples)
{
    json_t *o = json_object();
    switch (r->kind) {
    case DS_ROAD_STEP:
        put(&o, "kind", json_string("step"));
        put(&o, "amplitude", ds_json_number(r->amplitude));
        put(&o, "ramp", ds_json_number(r->ramp));
        break;
    case DS_ROAD_SWEEP:
        put(&o, "kind", json_string("sweep"));
        put(&o, "f0_hz", ds_json_number(r->f0_hz));
        put(&o, "f1_hz", ds_json_number(r->f1_hz));
        put(&o, "sweep_time", ds_json_number(r->sweep_time));
        put(&o, "law", json_string(r->law == DS_SWEEP_LOG ? "log" : "linear"));
        if (r->amplitude_law == DS_AMPLITUDE_VELOCITY) {
            put(&o, "velocity", ds_json_number(r->velocity));
        } else {
            put(&o, "amplitude", ds_json_number(r->amplitude));
        }
        break;
    case DS_ROAD_RANDOM:
        put(&o, "kind", json_string("random"));
        if (r->lines != NULL) {
            static const char *const tracks[] = {"identical", "independent", "coherent"};
            put(&o, "gd0", ds_json_number(r->lines->gd0));
            put(&o, "waviness", ds_json_number(r->lines->waviness));
            put(&o, "band", json_pack("[o,o]", ds_json_number(r->lines->n_lo), ds_json_number(r->lines->n_hi)));
            put(&o, "speed", ds_json_number(r->lines->speed));
            put(&o, "seed", json_integer((json_int_t)r->lines->seed));
            put(&o, "lines", json_integer((json_int_t)r->lines->n));
            put(&o, "fade", ds_json_number(r->lines->fade));
            put(&o, "tracks", json_string(tracks[r->lines->tracks]));
        }
        break;
    case DS_ROAD_BUMP:
    case DS_ROAD_POTHOLE:
        put(&o, "kind", json_string(r->kind == DS_ROAD_BUMP ? "bump" : "pothole"));
        put(&o, r->kind == DS_ROAD_BUMP ? "height" : "depth", ds_json_number(r->amplitude));
        put(&o, "length", ds_json_number(r->length));
        put(&o, "speed", ds_json_number(r->speed));
        put(&o, "start", ds_json_number(r->start));
        break;
    case DS_ROAD_PROFILE:
    default:
        put(&o, "kind", json_string("profile"));
        put(&o, "points", json_integer((json_int_t)r->n));
        break;
    }
    if (model != NULL && model->n_wheels > 1) {
        put(&o, "anti_phase", json_boolean(r->anti_phase));
    }
    if (r->excitation != 0) {
        put(&o, "excitation", json_string(ds_excitation_name(model, (ds_excitation)r->excitation, r->excite_wheel)));
    }
    put(&o, "duration", ds_json_number(sim->duration));
    put(&o, "rate", ds_json_number(sim->rate));
    if (model != NULL) {
        put(&o, "samples", json_integer((json_int_t)samples));
    }
    return o;
}

json_t *ds_json_modes_doc(const ds_model *model, const ds_damper *damper, const ds_modes *modes)
{
    json_t *root = ds_json_modes(model, modes);
    put(&root, "damper", spec_string(damper));
    if (model->kind == DS_MODEL_QUARTER1 && modes->n > 0 && modes->mode[0].oscillatory) {
        ds_second_order so;
        ds_modes_second_order(modes->mode[0].omega_n, modes->mode[0].zeta, &so);
        json_t *zf = json_object();
        put(&zf, "overshoot_pct", ds_json_number(so.overshoot_pct));
        put(&zf, "peak_time", ds_json_number(so.peak_time));
        put(&zf, "settling_time", ds_json_number(so.settling_time));
        put(&root, "zero_free", zf);
    }
    return root;
}

json_t *ds_json_frf_doc(const ds_model *model, const ds_damper *damper, const ds_frf_point pts[], size_t n,
                        int linearised, int anti_phase)
{
    json_t *root = ds_json_frf(model, pts, n, linearised);
    put(&root, "damper", spec_string(damper));
    put(&root, "anti_phase", json_boolean(anti_phase));
    return root;
}

json_t *ds_json_simulate_doc(const ds_model *model, const ds_damper *damper, const ds_road *road,
                             const ds_sim_options *sim, const ds_channels *ch, const ds_step_metrics *metrics)
{
    json_t *root = json_object();
    put(&root, "model", json_string(ds_model_kind_name(model->kind)));
    put(&root, "damper", spec_string(damper));
    put(&root, "input", ds_json_input(model, road, sim, ch->n));
    if (metrics != NULL) {
        put(&root, "metrics", ds_json_step_metrics(metrics));
    } else {
        put(&root, "summary", ds_json_channel_summary(ch));
    }
    return root;
}
