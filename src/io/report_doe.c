/* report_doe.c: the report's DoE section (two-level full factorial): a summary per response (mean, largest
 * effect, Lenth's margin of error), Pareto charts of the absolute effects with their share of the response
 * mean and the significance line, a warning on factors the runs never exercised, the effects and run tables.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

#define NCOL_MAX (DS_DOE_MAX_FACTORS * 8) /* the report's DoE has 3 factors: 7 columns */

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

/* What the section reads off each response: its factorial mean, Lenth's margin and which factors no run
 * exercised (the same for every response). */
typedef struct doe_read {
    char colname[NCOL_MAX][48];
    double mean[DS_METRICS_MAX];
    ds_doe_lenth lenth[DS_METRICS_MAX];
    int has_lenth[DS_METRICS_MAX];
    int unexercised[DS_DOE_MAX_FACTORS];
    int any_unexercised;
} doe_read;

/* Run the 2^3 design of the study's DoE load case into c->doe. Factor order HS, LS, KP as thesis Fig. 3.10,
 * so the columns read HS, LS, HS*LS, KP, ... */
static ds_status doe_simulate(rctx *c, const ds_study_case *lc)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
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
    if (st == DS_OK) {
        c->done += (double)c->doe->n_runs;
    }
    return st;
}

/* Column names, response means, Lenth's margins (where every effect is defined) and unexercised factors. */
static void doe_reads(rctx *c, doe_read *rd)
{
    const ds_doe_result *r = c->doe;
    for (size_t col = 0; col < r->n_columns; col++) {
        ds_doe_column_name(r->factors, r->k, col, rd->colname[col], sizeof rd->colname[col]);
    }
    for (size_t j = 0; j < r->n_responses; j++) { /* <= DS_METRICS_MAX (doe_simulate) */
        double sum = 0, eff[NCOL_MAX];
        for (size_t run = 0; run < r->n_runs; run++) {
            sum += r->values[run * r->n_responses + j];
        }
        rd->mean[j] = sum / (double)r->n_runs;
        for (size_t col = 0; col < r->n_columns; col++) {
            eff[col] = r->effects[j * r->n_columns + col].effect;
        }
        rd->has_lenth[j] = ds_doe_lenth_compute(eff, r->n_columns, &rd->lenth[j], NULL) == DS_OK;
    }
    rd->any_unexercised = 0;
    for (size_t i = 0; i < r->k; i++) {
        rd->unexercised[i] = ds_doe_factor_unexercised(r, i);
        rd->any_unexercised |= rd->unexercised[i];
    }
}

/* 1 when column col involves a factor no run exercised. */
static int column_unexercised(const ds_doe_result *r, const doe_read *rd, size_t col)
{
    for (size_t i = 0; i < r->k; i++) {
        if (rd->unexercised[i] && ((col + 1) >> i) & 1u) {
            return 1;
        }
    }
    return 0;
}

/* Engineering unit of a response for the charts: metres as millimetres. */
static double eng_scale(const char *unit, const char **shown)
{
    if (strcmp(unit, "m") == 0) {
        *shown = "mm";
        return 1e3;
    }
    *shown = unit;
    return 1.0;
}

static void doe_json(rctx *c, const ds_study_case *lc, const doe_read *rd)
{
    const ds_doe_result *r = c->doe;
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
        json_object_set_new(e, "exercised", json_boolean(!rd->unexercised[k]));
        json_array_append_new(jf, e);
    }
    json_object_set_new(o, "factors", jf);
    json_t *jc = json_array();
    for (size_t col = 0; col < r->n_columns; col++) {
        json_array_append_new(jc, json_string(rd->colname[col]));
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
        double eff[NCOL_MAX], nrm[NCOL_MAX];
        json_t *rk = json_array();
        for (size_t col = 0; col < r->n_columns; col++) {
            eff[col] = r->effects[j * r->n_columns + col].effect;
            nrm[col] = r->effects[j * r->n_columns + col].normalised;
            json_array_append_new(rk, json_integer((json_int_t)r->effects[j * r->n_columns + col].rank));
        }
        json_object_set_new(e, "effects", ds_json_array(eff, r->n_columns));
        json_object_set_new(e, "normalised", ds_json_array(nrm, r->n_columns));
        json_object_set_new(e, "rank", rk);
        json_object_set_new(e, "mean", ds_json_number(rd->mean[j]));
        json_object_set_new(e, "lenth_pse", rd->has_lenth[j] ? ds_json_number(rd->lenth[j].pse) : json_null());
        json_object_set_new(e, "lenth_me", rd->has_lenth[j] ? ds_json_number(rd->lenth[j].me) : json_null());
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
}

/* The warning on factors no run exercised: on the page, in results.json's warnings and to the caller. */
static void doe_unexercised_warning(rctx *c, const doe_read *rd)
{
    const ds_doe_result *r = c->doe;
    for (size_t i = 0; i < r->k; i++) {
        if (!rd->unexercised[i]) {
            continue;
        }
        char msg[400];
        snprintf(msg, sizeof msg,
                 "the DoE never exercised %s (%s %g / %g %s): every pair of runs that differ only in it gives the "
                 "same responses (a knee the damper reaches at neither level leaves the knee and the slope above "
                 "it without effect), so its effects are zero by construction, not a finding; widen the load case "
                 "or move the levels",
                 r->factors[i].label, r->factors[i].name, r->factors[i].low, r->factors[i].high, r->factors[i].unit);
        ds_strbuf_printf(&c->html, "<p class=\"warning\">Warning: ");
        rp_html(&c->html, msg);
        ds_strbuf_printf(&c->html, ".</p>\n");
        json_t *w = json_object(), *arr = json_object_get(c->root, "warnings");
        json_object_set_new(w, "code", json_string("doe_factor_unexercised"));
        json_object_set_new(w, "subject", json_string(r->factors[i].name));
        json_object_set_new(w, "value", json_null());
        json_object_set_new(w, "message", json_string(msg));
        if (json_is_array(arr)) {
            json_array_append_new(arr, w);
        } else {
            json_decref(w);
        }
        if (c->opt != NULL && c->opt->warning != NULL) {
            c->opt->warning(c->opt->warning_user, "doe", msg);
        }
    }
}

/* The summary table: one row per response. */
static void doe_summary(rctx *c, const doe_read *rd)
{
    const ds_doe_result *r = c->doe;
    ds_strbuf_printf(&c->html, "<table><tr><th>response</th><th>unit</th><th>mean</th><th>largest effect</th>"
                               "<th>share of mean</th><th>Lenth ME</th><th>above ME</th><th>in words</th></tr>\n");
    for (size_t j = 0; j < r->n_responses; j++) {
        size_t order[NCOL_MAX];
        ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
        char words_buf[256], x[40], mn[40], sh[40], me[40];
        const double e0 = r->effects[j * r->n_columns + order[0]].effect;
        size_t above = 0;
        for (size_t col = 0; rd->has_lenth[j] && col < r->n_columns; col++) {
            above += r->effects[j * r->n_columns + col].magnitude > rd->lenth[j].me;
        }
        ds_doe_sign_text(r, j, order[0], words_buf, sizeof words_buf);
        ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td><td>%s</td><td>%s = %s%s</td><td>%s %%</td><td>%s</td>",
                         r->responses[j].name, r->responses[j].unit, rp_cell(rd->mean[j], mn), rd->colname[order[0]],
                         rp_cell(e0, x), column_unexercised(r, rd, order[0]) ? " (not exercised)" : "",
                         rp_cell(100 * fabs(e0) / fabs(rd->mean[j]), sh),
                         rd->has_lenth[j] ? rp_cell(rd->lenth[j].me, me) : "-");
        if (rd->has_lenth[j]) {
            ds_strbuf_printf(&c->html, "<td>%zu of %zu</td><td>", above, r->n_columns);
        } else {
            ds_strbuf_printf(&c->html, "<td>-</td><td>");
        }
        rp_html(&c->html, words_buf);
        ds_strbuf_printf(&c->html, "</td></tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
}

/* One Pareto panel: |effect| per column in the response's engineering unit, bars coloured by sign (grey for
 * a column with an unexercised factor), labelled with the share of the response mean; Lenth's ME as a line. */
typedef struct pareto_panel {
    ds_plot_bars bars;
    double vals[NCOL_MAX];
    char glab[NCOL_MAX][64];
    const char *gptr[NCOL_MAX];
    int bcol[NCOL_MAX];
    char title[128], ylabel[64], me_label[64];
    ds_plot_refline line;
} pareto_panel;

static void pareto_fill(const ds_doe_result *r, const doe_read *rd, size_t j, pareto_panel *q, ds_plot_panel *p)
{
    size_t order[NCOL_MAX];
    ds_doe_pareto_order(r, j, order, r->n_columns, NULL);
    const char *unit;
    const double scale = eng_scale(r->responses[j].unit, &unit);
    double top = 0;
    for (size_t col = 0; col < r->n_columns; col++) {
        const ds_doe_effect *e = &r->effects[j * r->n_columns + order[col]];
        const int idle = column_unexercised(r, rd, order[col]);
        q->vals[col] = scale * e->magnitude;
        top = fmax(top, q->vals[col]);
        q->bcol[col] = idle ? 7 : e->effect > 0 ? 1 : 0; /* raises the response: orange; lowers it: blue */
        snprintf(q->glab[col], sizeof q->glab[col], "%s%s %s\n%.2g%%", rd->colname[order[col]], idle ? "*" : "",
                 e->effect > 0 ? "+" : "-", 100 * e->magnitude / fabs(rd->mean[j]));
        q->gptr[col] = q->glab[col];
    }
    q->bars = (ds_plot_bars){r->n_columns, q->gptr, 1, NULL, q->vals, q->bcol};
    ds_plot_panel_init(p);
    ds_metric_describe(&r->responses[j], q->title, sizeof q->title);
    snprintf(q->ylabel, sizeof q->ylabel, "|effect| [%s]", unit[0] ? unit : "-");
    p->title = q->title;
    p->ylabel = q->ylabel;
    p->xlabel = "";
    p->bars = &q->bars;
    p->legend = DS_LEGEND_NONE;
    if (rd->has_lenth[j] && rd->lenth[j].me > 0) {
        snprintf(q->me_label, sizeof q->me_label, "Lenth ME %.3g", scale * rd->lenth[j].me);
        q->line = (ds_plot_refline){0, scale * rd->lenth[j].me, q->me_label, -1};
        p->lines = &q->line;
        p->n_lines = 1;
        top = fmax(top, q->line.at);
    }
    p->ymin = 0;
    p->ymax = top > 0 ? 1.12 * top : 1;
}

/* Pareto charts: one figure per response channel, one panel per band (or per key for steps). */
static ds_status doe_pareto(rctx *c, const doe_read *rd)
{
    const ds_doe_result *r = c->doe;
    pareto_panel *q = malloc(6 * sizeof *q);
    if (q == NULL) {
        return rp_oom(c, "doe");
    }
    ds_status st = DS_OK;
    size_t j0 = 0;
    while (j0 < r->n_responses && st == DS_OK) {
        size_t j1 = j0;
        while (j1 < r->n_responses && strcmp(r->responses[j1].channel, r->responses[j0].channel) == 0 && j1 - j0 < 6) {
            j1++;
        }
        size_t np = j1 - j0;
        ds_plot_panel p[6];
        for (size_t k = 0; k < np; k++) {
            pareto_fill(r, rd, j0 + k, &q[k], &p[k]);
        }
        char name[96], cap[600];
        snprintf(name, sizeof name, "pareto_%s", r->responses[j0].channel);
        snprintf(cap, sizeof cap,
                 "Pareto charts of %s: |effect| = |mean(response | +1) - mean(response | -1)| per column, largest "
                 "first; under each bar the column, its sign (orange +: raising it raises the response; blue -: "
                 "lowers it) and its share of the response's mean over the runs. Dotted: Lenth's margin of error "
                 "(5 %%); bars below it are within the noise the small effects make.%s",
                 r->responses[j0].channel,
                 rd->any_unexercised ? " Grey bars marked *: the column holds a factor no run exercised." : "");
        ds_plot_figure fig = {p, np, np > 1 ? 2 : 1, FIG_W, 330 * (int)((np + 1) / 2) + 40};
        st = rp_figure(c, name, &fig, cap);
        j0 = j1;
    }
    free(q);
    return st;
}

/* doe_effects.csv and the same table on the page: every column's effect per response. */
static ds_status doe_effects_table(rctx *c, const doe_read *rd)
{
    const ds_doe_result *r = c->doe;
    size_t nr = r->n_responses, ncol = r->n_columns;
    double *cols = malloc(ncol * (nr ? nr : 1) * sizeof *cols);
    const char **labels = malloc(2 * (nr ? nr : 1) * sizeof *labels);
    if (cols == NULL || labels == NULL) {
        free(cols);
        free(labels);
        return rp_oom(c, "doe");
    }
    const char *header[NCOL_MAX];
    const double *cp[NCOL_MAX];
    for (size_t j = 0; j < nr; j++) {
        labels[2 * j] = r->responses != NULL ? r->responses[j].name : "";
        labels[2 * j + 1] = r->responses != NULL ? r->responses[j].unit : "";
        for (size_t col = 0; col < ncol; col++) {
            cols[col * nr + j] = r->effects[j * ncol + col].effect;
        }
    }
    for (size_t col = 0; col < ncol; col++) {
        cp[col] = cols + col * nr;
        header[col] = rd->colname[col];
    }
    static const char *const lab_header[] = {"response", "unit (of the response and its effects)"};
    ds_status st = rp_write_labelled_csv(c, "doe_effects.csv", 2, lab_header, labels, header, cp, ncol, nr);
    rp_para(c, "Every effect (doe_effects.csv): mean(response | +1) - mean(response | -1) per design column, in "
               "the response's unit.");
    ds_strbuf_printf(&c->html, "<table><tr><th>response</th><th>unit</th>");
    for (size_t col = 0; col < ncol; col++) {
        ds_strbuf_printf(&c->html, "<th>%s%s</th>", rd->colname[col],
                         column_unexercised(r, rd, col) ? " (not exercised)" : "");
    }
    ds_strbuf_printf(&c->html, "</tr>\n");
    for (size_t j = 0; j < nr; j++) {
        ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td>", labels[2 * j], labels[2 * j + 1]);
        for (size_t col = 0; col < ncol; col++) {
            char x[40];
            ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(cols[col * nr + j], x));
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    free(labels);
    free(cols);
    return st;
}

/* The run table: the factor settings, their coded levels, then every response, one row per run in Yates
 * order; doe_runs.csv and, transposed to fit, on the page. */
static ds_status doe_run_table(rctx *c)
{
    const ds_doe_result *r = c->doe;
    size_t nc = 2 * r->k + r->n_responses, nrun = r->n_runs;
    double *cols = malloc(nc * nrun * sizeof *cols);
    const char **header = malloc(nc * sizeof *header);
    const double **cp = malloc(nc * sizeof *cp);
    char(*heads)[DS_METRIC_NAME_MAX + 40] = malloc(nc * sizeof *heads);
    ds_status st = DS_OK;
    if (cols == NULL || header == NULL || cp == NULL || heads == NULL) {
        st = rp_oom(c, "doe");
    }
    for (size_t j = 0; j < nc && st == DS_OK; j++) {
        const size_t i = j < r->k ? j : j - r->k, m = j - 2 * r->k;
        if (j < r->k) {
            snprintf(heads[j], sizeof heads[j], "%s [%s]", r->factors[i].name, r->factors[i].unit);
        } else if (j < 2 * r->k) {
            snprintf(heads[j], sizeof heads[j], "%s coded [-]", r->factors[i].name);
        } else {
            snprintf(heads[j], sizeof heads[j], "%s [%s]", r->responses[m].name, r->responses[m].unit);
        }
        header[j] = heads[j];
        for (size_t run = 0; run < nrun; run++) {
            cols[j * nrun + run] = j < r->k       ? r->settings[run * r->k + i]
                                   : j < 2 * r->k ? (double)ds_doe_coded(run, i)
                                                  : r->values[run * r->n_responses + m];
        }
        cp[j] = cols + j * nrun;
    }
    if (st == DS_OK) {
        st = rp_write_csv(c, "doe_runs.csv", header, cp, nc, nrun);
    }
    if (st == DS_OK) {
        rp_para(c, "Run table (doe_runs.csv): the factor settings, their coded levels and every response of each "
                   "run, in Yates order.");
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
    return st;
}

ds_status rp_doe(rctx *c)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    const ds_study_case *lc = ds_study_find_case(s, a->doe_case);
    ds_status st = doe_simulate(c, lc);
    if (st != DS_OK) {
        return st;
    }
    doe_read *rd = calloc(1, sizeof *rd);
    if (rd == NULL) {
        return rp_oom(c, "doe");
    }
    doe_reads(c, rd);
    doe_json(c, lc, rd);
    rp_section(c, "doe", "Design of experiments (2^3 full factorial)",
               "Which damper parameter moves each response most, per sector: the longest bar is the factor to tune; "
               "'+' means raising it raises the response (worse for RMS values), '-' that it lowers it; a bar "
               "below the dotted line is not told apart from noise.");
    char t[700];
    snprintf(t, sizeof t,
             "Factors: HS slope %g / %g N s/m, LS slope %g / %g N s/m, knee %g / %g m/s (symmetric knee curves), "
             "on load case '%s'. Effect = mean(response | +1) - mean(response | -1); share of mean = |effect| / "
             "the response's mean over the runs. Lenth's margin of error ME = t(0.975; 7/3) x PSE, with the "
             "pseudo standard error PSE = 1.5 x the median of the |effects| below 2.5 x 1.5 x their median: the "
             "noise the small effects of an unreplicated design make.",
             a->doe_hs[0], a->doe_hs[1], a->doe_ls[0], a->doe_ls[1], a->doe_knee[0], a->doe_knee[1], lc->name);
    rp_para(c, t);
    doe_unexercised_warning(c, rd);
    doe_summary(c, rd);
    st = doe_pareto(c, rd);
    if (st == DS_OK) {
        st = doe_effects_table(c, rd);
    }
    if (st == DS_OK) {
        st = doe_run_table(c);
    }
    free(rd);
    rp_section_end(c);
    return st;
}
