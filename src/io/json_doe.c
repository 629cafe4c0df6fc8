/* json_doe.c: the JSON shape of a two-level full factorial (doe.h), as `dampspec doe --json` prints it.
 * SPDX-License-Identifier: MIT */
#include <dampspec/json.h>

#include <stdlib.h>

#include "json_impl.h"

/* "significant", "below_rounding" or "undefined" (doe.h ds_doe_effect_state). */
static const char *effect_state_name(ds_doe_effect_state st)
{
    switch (st) {
    case DS_DOE_EFFECT_BELOW_ROUNDING:
        return "below_rounding";
    case DS_DOE_EFFECT_UNDEFINED:
        return "undefined";
    case DS_DOE_EFFECT_SIGNIFICANT:
    default:
        return "significant";
    }
}

json_t *ds_json_doe(ds_model_kind kind, const char *base_damper, json_t *input, const ds_doe_result *r)
{
    if (r == NULL || base_damper == NULL) {
        json_decref(input);
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    ds_jput(root, "model", json_string(ds_model_kind_name(kind)), &ok);
    ds_jput(root, "base_damper", json_string(base_damper), &ok);
    ds_jput(root, "input", input, &ok);
    json_t *factors = json_array();
    for (size_t i = 0; i < r->k; i++) {
        json_t *f = json_object();
        ds_jput(f, "name", json_string(r->factors[i].name), &ok);
        ds_jput(f, "label", json_string(r->factors[i].label), &ok);
        ds_jput(f, "low", ds_json_number(r->factors[i].low), &ok);
        ds_jput(f, "high", ds_json_number(r->factors[i].high), &ok);
        ds_jput(f, "unit", json_string(r->factors[i].unit), &ok);
        ds_jappend(factors, f, &ok);
    }
    ds_jput(root, "factors", factors, &ok);
    char col[DS_DOE_MAX_FACTORS * 34];
    json_t *columns = json_array();
    for (size_t c2 = 0; c2 < r->n_columns; c2++) {
        ds_doe_column_name(r->factors, r->k, c2, col, sizeof col);
        ds_jappend(columns, json_string(col), &ok);
    }
    ds_jput(root, "columns", columns, &ok);
    json_t *runs = json_array();
    for (size_t run = 0; run < r->n_runs; run++) {
        json_t *o = json_object();
        json_t *coded = json_array();
        for (size_t c2 = 0; c2 < r->n_columns; c2++) {
            ds_jappend(coded, json_integer(ds_doe_sign(run, c2)), &ok);
        }
        ds_jput(o, "coded", coded, &ok);
        json_t *values = json_object();
        for (size_t i = 0; i < r->k; i++) {
            ds_jput(values, r->factors[i].name, ds_json_number(r->settings[run * r->k + i]), &ok);
        }
        ds_jput(o, "values", values, &ok);
        json_t *resp = json_object();
        for (size_t j = 0; j < r->n_responses; j++) {
            ds_jput(resp, r->responses[j].name, ds_json_number(r->values[run * r->n_responses + j]), &ok);
        }
        ds_jput(o, "responses", resp, &ok);
        ds_jappend(runs, o, &ok);
    }
    ds_jput(root, "runs", runs, &ok);
    if (r->has_center) {
        json_t *o = json_object();
        json_t *values = json_object();
        for (size_t i = 0; i < r->k; i++) {
            ds_jput(values, r->factors[i].name, ds_json_number(r->center_settings[i]), &ok);
        }
        ds_jput(o, "values", values, &ok);
        json_t *resp = json_object(), *curv = json_object();
        for (size_t j = 0; j < r->n_responses; j++) {
            ds_jput(resp, r->responses[j].name, ds_json_number(r->center_values[j]), &ok);
            ds_jput(curv, r->responses[j].name, ds_json_number(r->curvature[j]), &ok);
        }
        ds_jput(o, "responses", resp, &ok);
        ds_jput(o, "curvature", curv, &ok);
        ds_jput(root, "center", o, &ok);
    }
    json_t *effects = json_object();
    size_t *order = malloc((r->n_columns ? r->n_columns : 1) * sizeof *order);
    if (order == NULL) {
        ok = 0;
    }
    for (size_t j = 0; order && j < r->n_responses; j++) {
        ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
        json_t *list = json_array();
        for (size_t p = 0; p < r->n_columns; p++) {
            const size_t c2 = order[p];
            const ds_doe_effect *e = &r->effects[j * r->n_columns + c2];
            char reading[320];
            ds_doe_column_name(r->factors, r->k, c2, col, sizeof col);
            ds_doe_sign_text(r, j, c2, reading, sizeof reading);
            json_t *o = json_object();
            ds_jput(o, "column", json_string(col), &ok);
            ds_jput(o, "effect", ds_json_number(e->effect), &ok);
            ds_jput(o, "magnitude", ds_json_number(e->magnitude), &ok);
            ds_jput(o, "normalised", ds_json_number(e->normalised), &ok);
            ds_jput(o, "rank", json_integer((json_int_t)e->rank), &ok);
            ds_jput(o, "state", json_string(effect_state_name(e->state)), &ok);
            ds_jput(o, "reading", json_string(reading), &ok);
            ds_jappend(list, o, &ok);
        }
        ds_jput(effects, r->responses[j].name, list, &ok);
    }
    free(order);
    ds_jput(root, "effects", effects, &ok);
    /* Responses some run leaves undefined: the first such run (from 1) and why. */
    json_t *undefined = json_object();
    for (size_t j = 0; r->undefined_run != NULL && j < r->n_responses; j++) {
        if (r->undefined_run[j] < r->n_runs) {
            json_t *o = json_object();
            ds_jput(o, "run", json_integer((json_int_t)r->undefined_run[j] + 1), &ok);
            ds_jput(o, "reason", json_string(r->undefined_reason ? r->undefined_reason[j] : ""), &ok);
            ds_jput(undefined, r->responses[j].name, o, &ok);
        }
    }
    ds_jput(root, "undefined", undefined, &ok);
    return ds_jfinish(root, ok);
}
