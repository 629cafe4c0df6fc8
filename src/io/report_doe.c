/* report_doe.c: the report's DoE section (two-level full factorial: run table, effects, Pareto charts).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- DoE -------------------------------------------------------------------------------------------- */

typedef struct doe_relay {
    rctx *c;
    double base;
} doe_relay;

static void doe_progress(void *user, size_t done, size_t total)
{
    doe_relay *r = user;
    if (r->c->opt != NULL && r->c->opt->progress != NULL) {
        double f = (r->base + (double)done) / r->c->total;
        r->c->opt->progress(r->c->opt->progress_user, f > 1 ? 1 : f, "doe");
    }
    (void)total;
}

ds_status rp_doe(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    const ds_study_case *lc = ds_study_find_case(s, a->doe_case);
    /* Factor order HS, LS, KP as thesis Fig. 3.10, so the columns read HS, LS, HS*LS, KP, ... */
    ds_doe_factor f[3];
    char text[3][128];
    snprintf(text[0], sizeof text[0], "hs=%.17g:%.17g", a->doe_hs[0], a->doe_hs[1]);
    snprintf(text[1], sizeof text[1], "ls=%.17g:%.17g", a->doe_ls[0], a->doe_ls[1]);
    snprintf(text[2], sizeof text[2], "knee=%.17g:%.17g", a->doe_knee[0], a->doe_knee[1]);
    ds_status st = DS_OK;
    for (int k = 0; k < 3 && st == DS_OK; k++) {
        st = ds_doe_factor_parse(text[k], s->vehicle.kind, &f[k], c->err);
    }
    /* Base curve: symmetric knee curve at the middle levels (its rebound/compression ratio, 1, is kept). */
    ds_damper_side mid = {0.5 * (a->doe_ls[0] + a->doe_ls[1]), 0.5 * (a->doe_hs[0] + a->doe_hs[1]),
                          0.5 * (a->doe_knee[0] + a->doe_knee[1])};
    if (st == DS_OK) {
        st = ds_damper_knee(&c->doe_mid, &mid, &mid, c->err);
    }
    c->doe_knee_mid = mid.knee;
    ds_metric *m = malloc(DS_METRICS_MAX * sizeof *m);
    if (m == NULL) {
        return rp_oom(c, "doe");
    }
    size_t nm = st == DS_OK ? ds_metrics_default(&c->model, &lc->road, m, DS_METRICS_MAX) : 0;
    if (nm > DS_METRICS_MAX) {
        nm = DS_METRICS_MAX;
    }
    ds_doe_options dopt;
    ds_doe_options_default(&dopt);
    dopt.threads = c->opt ? c->opt->threads : 0;
    dopt.center = a->doe_center;
    dopt.memory_budget = s->max_memory; /* the study's max-memory (0: the shared default) */
    doe_relay relay = {c, c->done};
    dopt.progress = doe_progress;
    dopt.progress_user = &relay;
    if (st == DS_OK) {
        st = ds_doe_simulate(f, 3, &s->vehicle, &c->doe_mid, &lc->road, &lc->sim, m, nm, &dopt, &c->doe, c->err);
    }
    free(m);
    if (st != DS_OK) {
        return st;
    }
    c->done += (double)c->doe->n_runs;
    const ds_doe_result *r = c->doe;
    char colname[DS_DOE_MAX_FACTORS * 8][48];
    json_t *o = json_object();
    json_object_set_new(c->root, "doe", o);
    json_object_set_new(o, "load_case", json_string(lc->name));
    json_t *jf = json_array();
    for (size_t k = 0; k < r->k; k++) {
        json_t *e = json_object();
        json_object_set_new(e, "name", json_string(r->factors[k].name));
        json_object_set_new(e, "label", json_string(r->factors[k].label));
        json_object_set_new(e, "low", ds_json_number(r->factors[k].low));
        json_object_set_new(e, "high", ds_json_number(r->factors[k].high));
        json_object_set_new(e, "unit", json_string(r->factors[k].unit));
        json_array_append_new(jf, e);
    }
    json_object_set_new(o, "factors", jf);
    json_t *jc = json_array();
    for (size_t col = 0; col < r->n_columns; col++) {
        ds_doe_column_name(r->factors, r->k, col, colname[col], sizeof colname[col]);
        json_array_append_new(jc, json_string(colname[col]));
    }
    json_object_set_new(o, "columns", jc);
    json_t *jr = json_array();
    for (size_t run = 0; run < r->n_runs; run++) {
        json_t *e = json_object();
        json_object_set_new(e, "settings", ds_json_array(r->settings + run * r->k, r->k));
        json_object_set_new(e, "values", ds_json_array(r->values + run * r->n_responses, r->n_responses));
        json_array_append_new(jr, e);
    }
    json_object_set_new(o, "runs", jr);
    json_t *jresp = json_array();
    for (size_t j = 0; j < r->n_responses; j++) {
        json_t *e = json_object();
        json_object_set_new(e, "name", json_string(r->responses[j].name));
        json_object_set_new(e, "unit", json_string(r->responses[j].unit));
        double eff[DS_DOE_MAX_FACTORS * 8], nrm[DS_DOE_MAX_FACTORS * 8];
        json_t *rk = json_array();
        for (size_t col = 0; col < r->n_columns; col++) {
            eff[col] = r->effects[j * r->n_columns + col].effect;
            nrm[col] = r->effects[j * r->n_columns + col].normalised;
            json_array_append_new(rk, json_integer((json_int_t)r->effects[j * r->n_columns + col].rank));
        }
        json_object_set_new(e, "effects", ds_json_array(eff, r->n_columns));
        json_object_set_new(e, "normalised", ds_json_array(nrm, r->n_columns));
        json_object_set_new(e, "rank", rk);
        json_array_append_new(jresp, e);
    }
    json_object_set_new(o, "responses", jresp);
    if (r->has_center) {
        json_t *ce = json_object();
        json_object_set_new(ce, "settings", ds_json_array(r->center_settings, r->k));
        json_object_set_new(ce, "values", ds_json_array(r->center_values, r->n_responses));
        json_object_set_new(ce, "curvature", ds_json_array(r->curvature, r->n_responses));
        json_object_set_new(o, "center", ce);
    }

    rp_section(c, "doe", "Design of experiments (2^3 full factorial)",
               "Which damper parameter moves each response most, per sector: the longest bar is the factor to tune; "
               "'+' means raising it raises the response (worse for RMS values), '-' that it lowers it.");
    char t[600];
    snprintf(t, sizeof t,
             "Factors: HS slope %g / %g N s/m, LS slope %g / %g N s/m, knee %g / %g m/s (symmetric knee curves), "
             "on load case '%s'. Effect = mean(response | +1) - mean(response | -1); bars are |effect| divided "
             "by the largest of that response, in Pareto order.",
             a->doe_hs[0], a->doe_hs[1], a->doe_ls[0], a->doe_ls[1], a->doe_knee[0], a->doe_knee[1], lc->name);
    rp_para(c, t);
    ds_strbuf_printf(&c->html,
                     "<table><tr><th>response</th><th>unit</th><th>largest effect</th><th>in words</th></tr>\n");
    for (size_t j = 0; j < r->n_responses; j++) {
        size_t order[DS_DOE_MAX_FACTORS * 8];
        ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
        char words_buf[256], x[40];
        ds_doe_sign_text(r, j, order[0], words_buf, sizeof words_buf);
        ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td><td>%s = %s</td><td>", r->responses[j].name,
                         r->responses[j].unit, colname[order[0]],
                         rp_cell(r->effects[j * r->n_columns + order[0]].effect, x));
        rp_html(&c->html, words_buf);
        ds_strbuf_printf(&c->html, "</td></tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* Pareto charts: one figure per response channel, one panel per band (or per key for steps). */
    size_t j0 = 0;
    while (j0 < r->n_responses && st == DS_OK) {
        size_t j1 = j0;
        while (j1 < r->n_responses && strcmp(r->responses[j1].channel, r->responses[j0].channel) == 0 && j1 - j0 < 6) {
            j1++;
        }
        size_t np = j1 - j0;
        ds_plot_panel p[6];
        ds_plot_bars bars[6];
        double vals[6][DS_DOE_MAX_FACTORS * 8];
        char glab[6][DS_DOE_MAX_FACTORS * 8][56];
        const char *gptr[6][DS_DOE_MAX_FACTORS * 8];
        int bcol[6][DS_DOE_MAX_FACTORS * 8];
        char titles[6][128];
        for (size_t q = 0; q < np; q++) {
            size_t j = j0 + q;
            size_t order[DS_DOE_MAX_FACTORS * 8];
            ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
            for (size_t col = 0; col < r->n_columns; col++) {
                const ds_doe_effect *e = &r->effects[j * r->n_columns + order[col]];
                vals[q][col] = e->normalised;
                bcol[q][col] = e->effect > 0 ? 1 : 0; /* raises the response: orange; lowers it: blue */
                snprintf(glab[q][col], sizeof glab[q][col], "%s %s", colname[order[col]], e->effect > 0 ? "+" : "-");
                gptr[q][col] = glab[q][col];
            }
            bars[q] = (ds_plot_bars){r->n_columns, gptr[q], 1, NULL, vals[q], bcol[q]};
            ds_plot_panel_init(&p[q]);
            ds_metric_describe(&r->responses[j], titles[q], sizeof titles[q]);
            p[q].title = titles[q];
            p[q].ylabel = "|effect| / largest [-]";
            p[q].xlabel = "";
            p[q].bars = &bars[q];
            p[q].ymax = 1.05;
            p[q].legend = DS_LEGEND_NONE;
        }
        char name[96], cap[200];
        snprintf(name, sizeof name, "pareto_%s", r->responses[j0].channel);
        snprintf(cap, sizeof cap,
                 "Pareto charts of %s: normalised |effect| per column; orange bars (+) raise the "
                 "response, blue bars (-) lower it.",
                 r->responses[j0].channel);
        ds_plot_figure fig = {p, np, np > 1 ? 2 : 1, FIG_W, 330 * (int)((np + 1) / 2) + 40};
        st = rp_figure(c, name, &fig, cap);
        j0 = j1;
    }
    if (st == DS_OK) {
        /* Effects table as CSV: one row per response, one column per design column. */
        size_t nr = r->n_responses, ncol = r->n_columns;
        double *cols = malloc((ncol + 1) * (nr ? nr : 1) * sizeof *cols);
        if (cols == NULL) {
            return rp_oom(c, "doe");
        }
        const char *header[DS_DOE_MAX_FACTORS * 8 + 1];
        const double *cp[DS_DOE_MAX_FACTORS * 8 + 1];
        header[0] = NULL; /* the response name column comes first, as text */
        const char **labels = malloc(2 * (nr ? nr : 1) * sizeof *labels);
        if (labels == NULL) {
            free(cols);
            return rp_oom(c, "doe");
        }
        for (size_t j = 0; j < nr; j++) {
            labels[2 * j] = r->responses != NULL ? r->responses[j].name : "";
            labels[2 * j + 1] = r->responses != NULL ? r->responses[j].unit : "";
            cols[j] = (double)j;
            for (size_t col = 0; col < ncol; col++) {
                cols[(col + 1) * nr + j] = r->effects[j * ncol + col].effect;
            }
        }
        for (size_t col = 0; col <= ncol; col++) {
            cp[col] = cols + col * nr;
            if (col > 0) {
                header[col] = colname[col - 1];
            }
        }
        static const char *const lab_header[] = {"response", "unit (of the response and its effects)"};
        st = rp_write_labelled_csv(c, "doe_effects.csv", 2, lab_header, labels, header + 1, cp + 1, ncol, nr);
        /* The full effects table on the page too (doe_effects.csv): every column's effect per response. */
        rp_para(c, "Every effect (doe_effects.csv): mean(response | +1) - mean(response | -1) per design column, in "
                   "the response's unit.");
        ds_strbuf_printf(&c->html, "<table><tr><th>response</th><th>unit</th>");
        for (size_t col = 0; col < ncol; col++) {
            ds_strbuf_printf(&c->html, "<th>%s</th>", colname[col]);
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
        for (size_t j = 0; j < nr; j++) {
            ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td>", labels[2 * j], labels[2 * j + 1]);
            for (size_t col = 0; col < ncol; col++) {
                char x[40];
                ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(cols[(col + 1) * nr + j], x));
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        free(labels);
        free(cols);
    }
    if (st == DS_OK) {
        /* The run table: factor settings then every response, one row per run in Yates order. */
        size_t nc = r->k + r->n_responses, nrun = r->n_runs;
        double *cols = malloc(nc * nrun * sizeof *cols);
        const char **header = malloc(nc * sizeof *header);
        const double **cp = malloc(nc * sizeof *cp);
        char(*heads)[DS_METRIC_NAME_MAX + 40] = malloc(nc * sizeof *heads);
        if (cols == NULL || header == NULL || cp == NULL || heads == NULL) {
            st = rp_oom(c, "doe");
        }
        for (size_t j = 0; j < nc && st == DS_OK; j++) {
            if (j < r->k) {
                snprintf(heads[j], sizeof heads[j], "%s [%s]", r->factors[j].name, r->factors[j].unit);
            } else {
                snprintf(heads[j], sizeof heads[j], "%s [%s]", r->responses[j - r->k].name,
                         r->responses[j - r->k].unit);
            }
            header[j] = heads[j];
            for (size_t run = 0; run < nrun; run++) {
                cols[j * nrun + run] =
                    j < r->k ? r->settings[run * r->k + j] : r->values[run * r->n_responses + (j - r->k)];
            }
            cp[j] = cols + j * nrun;
        }
        if (st == DS_OK) {
            st = rp_write_csv(c, "doe_runs.csv", header, cp, nc, nrun);
        }
        if (st == DS_OK) {
            /* The run table on the page (doe_runs.csv), transposed to fit: one column per run. */
            rp_para(c, "Run table (doe_runs.csv): the factor settings and every response of each run, in Yates order.");
            ds_strbuf_printf(&c->html, "<table><tr><th>factor / response</th>");
            for (size_t run = 0; run < nrun; run++) {
                ds_strbuf_printf(&c->html, "<th>run %zu</th>", run + 1);
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
            for (size_t j = 0; j < nc; j++) {
                ds_strbuf_printf(&c->html, "<tr><td>");
                rp_html(&c->html, heads[j]);
                ds_strbuf_printf(&c->html, "</td>");
                for (size_t run = 0; run < nrun; run++) {
                    char x[40];
                    ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(cols[j * nrun + run], x));
                }
                ds_strbuf_printf(&c->html, "</tr>\n");
            }
            ds_strbuf_printf(&c->html, "</table>\n");
        }
        free(cols);
        free(header);
        free(cp);
        free(heads);
    }
    rp_section_end(c);
    return st;
}
