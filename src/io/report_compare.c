/* report_compare.c: the report's damper comparison section (every metric of a load case, damper by damper).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

#include <string.h>

/* ---- damper comparison ------------------------------------------------------------------------------ */

ds_status rp_compare(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    const ds_study_case *lc = ds_study_find_case(s, a->compare_case);
    size_t nd = a->n_compare ? a->n_compare : s->n_dampers;
    ds_compare_entry *e = calloc(nd, sizeof *e);
    ds_metric *m = malloc(DS_METRICS_MAX * sizeof *m);
    if (e == NULL || m == NULL) {
        free(e);
        free(m);
        return rp_oom(c, "compare");
    }
    for (size_t i = 0; i < nd; i++) {
        const ds_study_damper *sd = a->n_compare ? ds_study_find_damper(s, a->compare_dampers[i]) : &s->dampers[i];
        _Static_assert(sizeof e[i].name == sizeof sd->name, "a study's damper names fit a comparison's");
        memcpy(e[i].name, sd->name, sizeof e[i].name);
        e[i].damper = sd->damper;
    }
    ds_status st = DS_OK;
    size_t nm = 0;
    if (a->n_responses > 0) {
        for (size_t i = 0; i < a->n_responses && st == DS_OK; i++) {
            st = ds_metric_parse(a->responses[i], &c->model, &lc->road, &m[nm++], c->err);
        }
    } else {
        nm = ds_metrics_all(&c->model, &lc->road, m, DS_METRICS_MAX);
        if (nm > DS_METRICS_MAX) {
            nm = DS_METRICS_MAX;
        }
    }
    ds_compare_result *r = NULL;
    if (st == DS_OK) {
        st = ds_compare_run(&s->vehicle, e, nd, &lc->road, &lc->sim, m, nm, c->opt ? c->opt->threads : 0, &r, c->err);
    }
    free(m);
    free(e);
    if (st != DS_OK) {
        return st;
    }
    json_t *o = json_object();
    json_object_set_new(c->root, "compare", o);
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_object_set_new(o, "baseline", json_string(r->dampers[0].name));
    json_t *jd = json_array();
    for (size_t i = 0; i < r->n_dampers; i++) {
        json_array_append_new(jd, json_string(r->dampers[i].name));
    }
    json_object_set_new(o, "dampers", jd);
    json_object_set_new(o, "metrics", ds_json_compare_rows(r, 0, r->n_metrics, 0));
    char read[512]; /* the sentence below (about 250 bytes) and two names of up to 63 */
    snprintf(read, sizeof read,
             "Every metric of load case '%s' for each damper, with its change against the baseline '%s' in %%; "
             "the best value of a row (smallest magnitude, where smaller is better; every tied one) is in bold; "
             "the %% is the change of the magnitude there.",
             lc->name, r->dampers[0].name);
    rp_section(c, "compare", "Damper comparison", read);
    ds_strbuf_printf(&c->html, "<table><tr><th>metric</th><th>unit</th>");
    for (size_t i = 0; i < r->n_dampers; i++) {
        ds_strbuf_printf(&c->html, "<th>");
        rp_html(&c->html, r->dampers[i].name);
        ds_strbuf_printf(&c->html, i ? " (%% vs baseline)</th>" : " (baseline)</th>");
    }
    ds_strbuf_printf(&c->html, "</tr>\n");
    for (size_t k = 0; k < r->n_metrics; k++) {
        char desc[160];
        ds_metric_describe(&r->metrics[k], desc, sizeof desc);
        ds_strbuf_printf(&c->html, "<tr><td title=\"%s\">", r->metrics[k].name);
        rp_html(&c->html, desc);
        ds_strbuf_printf(&c->html, "</td><td>%s</td>", r->metrics[k].unit);
        for (size_t i = 0; i < r->n_dampers; i++) {
            char v[40], pct[40];
            int best = r->is_best[k * r->n_dampers + i]; /* every damper tied for best is bold */
            rp_cell(r->values[k * r->n_dampers + i], v);
            if (i == 0 || !isfinite(r->relative_pct[k * r->n_dampers + i])) {
                ds_strbuf_printf(&c->html, "<td>%s%s%s</td>", best ? "<b>" : "", v, best ? "</b>" : "");
            } else {
                snprintf(pct, sizeof pct, "%+.1f %%", r->relative_pct[k * r->n_dampers + i]);
                ds_strbuf_printf(&c->html, "<td>%s%s (%s)%s</td>", best ? "<b>" : "", v, pct, best ? "</b>" : "");
            }
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* CSV: one row per metric, values then relative changes. */
    size_t nr = r->n_metrics, ndm = r->n_dampers;
    double *cols = malloc((1 + 2 * ndm) * (nr ? nr : 1) * sizeof *cols);
    const char **header = malloc((1 + 2 * ndm) * sizeof *header);
    char(*text)[DS_STUDY_NAME_MAX + 24] = malloc(2 * ndm * sizeof *text);
    const double **cp = malloc((1 + 2 * ndm) * sizeof *cp);
    if (cols == NULL || header == NULL || text == NULL || cp == NULL) {
        st = rp_oom(c, "compare");
    } else {
        header[0] = NULL; /* the metric name column comes first, as text */
        for (size_t k = 0; k < nr; k++) {
            cols[k] = (double)k;
        }
        cp[0] = cols;
        for (size_t i = 0; i < ndm; i++) {
            snprintf(text[2 * i], sizeof text[0], "%s", r->dampers[i].name);
            snprintf(text[2 * i + 1], sizeof text[0], "%s relative [%%]", r->dampers[i].name);
            header[1 + i] = text[2 * i];
            header[1 + ndm + i] = text[2 * i + 1];
            for (size_t k = 0; k < nr; k++) {
                cols[(1 + i) * nr + k] = r->values[k * ndm + i];
                cols[(1 + ndm + i) * nr + k] = r->relative_pct[k * ndm + i];
            }
            cp[1 + i] = cols + (1 + i) * nr;
            cp[1 + ndm + i] = cols + (1 + ndm + i) * nr;
        }
        const char **labels = malloc(2 * (nr ? nr : 1) * sizeof *labels);
        if (labels == NULL) {
            st = rp_oom(c, "compare");
        } else {
            for (size_t k = 0; k < nr; k++) {
                labels[2 * k] = r->metrics[k].name;
                labels[2 * k + 1] = r->metrics[k].unit;
            }
            static const char *const lab_header[] = {"metric", "unit"};
            st = rp_write_labelled_csv(c, "compare.csv", 2, lab_header, labels, header + 1, cp + 1, 2 * ndm, nr);
            free(labels);
        }
    }
    free(cols);
    free(header);
    free(text);
    free(cp);
    rp_section_end(c);
    ds_compare_result_free(r);
    rp_progress(c, 1, "compare");
    return st;
}
