/* json_compare.c: the JSON shape of a damper comparison (compare.h), as `dampspec compare --json` prints
 * it and the report's results.json holds it; every jansson call checked (json_impl.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/json.h>

#include <dampspec/json_doc.h>

#include "json_impl.h"

json_t *ds_json_compare_rows(const ds_compare_result *r, size_t first, size_t n, int keyed)
{
    if (r == NULL || first + n > r->n_metrics) {
        return NULL;
    }
    int ok = 1;
    json_t *rows = json_array();
    for (size_t m = first; m < first + n; m++) {
        json_t *o = ds_jappend(rows, json_object(), &ok);
        const size_t nd = r->n_dampers;
        ds_jput(o, "name", json_string(r->metrics[m].name), &ok);
        ds_jput(o, "unit", json_string(r->metrics[m].unit), &ok);
        const int lower = r->metrics[m].best == DS_BEST_LOWER;
        ds_jput(o, "best_rule", json_string(lower ? "lower" : "none"), &ok);
        ds_jput(o, "relative_of", json_string(lower ? "magnitude" : "value"), &ok);
        if (keyed) {
            json_t *values = ds_jput(o, "values", json_object(), &ok);
            json_t *rel = ds_jput(o, "relative_pct", json_object(), &ok);
            for (size_t d = 0; d < nd; d++) {
                ds_jput(values, r->dampers[d].name, ds_json_number(r->values[m * nd + d]), &ok);
                ds_jput(rel, r->dampers[d].name, ds_json_number(r->relative_pct[m * nd + d]), &ok);
            }
        } else {
            ds_jput(o, "values", ds_json_array(r->values + m * nd, nd), &ok);
            ds_jput(o, "relative_pct", ds_json_array(r->relative_pct + m * nd, nd), &ok);
        }
        /* "best": the one best damper (null when several tie or none is); "best_all": every tied one. */
        ds_jput(o, "best", r->best[m] == DS_COMPARE_NO_BEST ? json_null() : json_string(r->dampers[r->best[m]].name),
                &ok);
        json_t *all = ds_jput(o, "best_all", json_array(), &ok);
        for (size_t d = 0; d < nd; d++) {
            if (r->is_best[m * nd + d]) {
                ds_jappend(all, json_string(r->dampers[d].name), &ok);
            }
        }
    }
    return ds_jfinish(rows, ok);
}

json_t *ds_json_compare(const ds_model *model, const ds_compare_result *r, const char *const specs[], int grouped)
{
    if (model == NULL || r == NULL || specs == NULL) {
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    ds_jput(root, "model", json_string(ds_model_kind_name(model->kind)), &ok);
    if (!grouped) {
        ds_jput(root, "input", ds_json_input(NULL, &r->cases[0].road, &r->cases[0].sim, 0), &ok);
    }
    json_t *dampers = ds_jput(root, "dampers", json_array(), &ok);
    for (size_t d = 0; d < r->n_dampers; d++) {
        json_t *o = ds_jappend(dampers, json_object(), &ok);
        ds_jput(o, "name", json_string(r->dampers[d].name), &ok);
        ds_jput(o, "spec", json_string(specs[d]), &ok);
    }
    if (!grouped) {
        ds_jput(root, "metrics", ds_json_compare_rows(r, 0, r->n_metrics, 1), &ok);
        return ds_jfinish(root, ok);
    }
    json_t *cases = ds_jput(root, "load_cases", json_array(), &ok);
    for (size_t k = 0; k < r->n_cases; k++) {
        const ds_compare_case *lc = &r->cases[k];
        json_t *o = ds_jappend(cases, json_object(), &ok);
        ds_jput(o, "name", json_string(lc->name), &ok);
        json_t *input = ds_jput(o, "input", ds_json_input(NULL, &lc->road, &lc->sim, 0), &ok);
        if (model->n_wheels > 1) {
            ds_jput(input, "anti_phase", json_boolean(lc->road.anti_phase), &ok);
        }
        ds_jput(o, "metrics", ds_json_compare_rows(r, (size_t)(lc->metrics - r->metrics), lc->n_metrics, 1), &ok);
    }
    return ds_jfinish(root, ok);
}
