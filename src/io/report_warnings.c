/* report_warnings.c: the report's "Input checks" section: the study's plausibility warnings (a unit slip,
 * most often), the same ones `dampspec run` prints on stderr, and results.json's "warnings" list.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* {"code", "subject", "value", "message"} of one warning; NULL when out of memory. */
static json_t *warning_json(const ds_warning *w)
{
    json_t *o = json_object();
    if (o == NULL || json_object_set_new(o, "code", json_string(w->code)) != 0 ||
        json_object_set_new(o, "subject", json_string(w->param)) != 0 ||
        json_object_set_new(o, "value", ds_json_number(w->value)) != 0 ||
        json_object_set_new(o, "message", json_string(w->msg)) != 0) {
        json_decref(o);
        return NULL;
    }
    return o;
}

ds_status rp_warnings(rctx *c)
{
    ds_warnings w;
    ds_status st = ds_study_plausibility(c->s, &w, c->err);
    if (st != DS_OK) {
        return st;
    }
    json_t *arr = json_array();
    if (arr == NULL || json_object_set_new(c->root, "warnings", arr) != 0) {
        return rp_oom(c, "warnings");
    }
    for (size_t k = 0; k < w.n; k++) {
        if (json_array_append_new(arr, warning_json(&w.w[k])) != 0) {
            return rp_oom(c, "warnings");
        }
    }
    rp_section(c, "warnings", "Input checks",
               "Values that are valid but unlike a road car, most often a unit slip (N/mm for N/m, mm/s for m/s). "
               "The analyses ran with the values as given.");
    if (w.n == 0) {
        rp_para(c, "Every input is plausible: body and wheel-hop frequencies, damping, knees and load cases lie in "
                   "the ranges of a road car.");
    } else {
        ds_strbuf_printf(&c->html, "<table><tr><th>about</th><th style=\"text-align:left\">warning</th></tr>\n");
        for (size_t k = 0; k < w.n; k++) {
            ds_strbuf_printf(&c->html, "<tr class=\"warning\"><td>");
            rp_html(&c->html, w.w[k].param);
            ds_strbuf_printf(&c->html, "</td><td>");
            rp_html(&c->html, w.w[k].msg);
            ds_strbuf_printf(&c->html, "</td></tr>\n");
        }
        ds_strbuf_printf(&c->html, "</table>\n");
    }
    rp_section_end(c);
    return DS_OK;
}
