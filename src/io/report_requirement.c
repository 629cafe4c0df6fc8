/* report_requirement.c: the report's requirement chart (thesis Fig. 5.1: which way each DoE factor should
 * move per frequency sector).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- requirement chart (thesis Fig. 5.1) ------------------------------------------------------------- */

/* Index of the DoE response CHANNEL.time_rms over [lo, hi), or (size_t)-1. */
static size_t find_response(const ds_doe_result *r, const char *channel, double lo, double hi)
{
    for (size_t j = 0; j < r->n_responses; j++) {
        const ds_metric *m = &r->responses[j];
        if (strcmp(m->channel, channel) == 0 && strcmp(m->key, "time_rms") == 0 && m->has_band && m->lo_hz == lo &&
            m->hi_hz == hi) {
            return j;
        }
    }
    return (size_t)-1;
}

ds_status rp_requirement(rctx *c)
{
    const ds_doe_result *r = c->doe;
    const ds_study_case *lc = ds_study_find_case(c->s, c->s->analyses.doe_case);
    if (r == NULL || lc->road.kind != DS_ROAD_SWEEP) {
        rp_section(c, "requirement", "Damping requirement (thesis Fig. 5.1)",
                   "Needs a DoE on a sweep load case: not part of this study.");
        rp_section_end(c);
        return DS_OK;
    }
    /* Bands of the DoE responses, in order of appearance. */
    double lo[DS_BANDS_MAX], hi[DS_BANDS_MAX];
    size_t nb = 0;
    for (size_t j = 0; j < r->n_responses && nb < DS_BANDS_MAX; j++) {
        const ds_metric *m = &r->responses[j];
        int seen = !m->has_band;
        for (size_t b = 0; b < nb && !seen; b++) {
            seen = lo[b] == m->lo_hz && hi[b] == m->hi_hz;
        }
        if (!seen) {
            lo[nb] = m->lo_hz;
            hi[nb] = m->hi_hz;
            nb++;
        }
    }
    /* Judging rule (thesis 4.3 and 5.6): the body by its displacement RMS below 3 Hz (motion control) and by
     * its acceleration RMS above (isolation); the wheel by its displacement RMS (road holding). In each
     * sector the LS effect says what the low-speed slope should do and the HS effect what the high-speed
     * slope should do: a negative effect (raising the slope lowers the RMS) means that mass wants more. */
    char body_d[48], body_a[48], wheel_d[48];
    snprintf(body_d, sizeof body_d, "%s_displacement", c->model.coord[0]);
    snprintf(body_a, sizeof body_a, "%s_acceleration", c->model.coord[0]);
    int has_wheel = c->model.has_tyre && c->model.dof > 1;
    snprintf(wheel_d, sizeof wheel_d, "%s_displacement", has_wheel ? c->model.coord[c->model.wheel_dof[0]] : "");
    enum { COL_HS = 0, COL_LS = 1 }; /* factor order HS, LS, KP */
    double eff[DS_BANDS_MAX][2][2];  /* [band][body, wheel][LS, HS] */
    json_t *o = json_array();
    for (size_t b = 0; b < nb; b++) {
        size_t jb = find_response(r, hi[b] <= 3 ? body_d : body_a, lo[b], hi[b]);
        size_t jw = has_wheel ? find_response(r, wheel_d, lo[b], hi[b]) : (size_t)-1;
        for (int f = 0; f < 2; f++) {
            size_t col = f == 0 ? COL_LS : COL_HS;
            eff[b][0][f] = jb != (size_t)-1 ? r->effects[jb * r->n_columns + col].effect : NAN;
            eff[b][1][f] = jw != (size_t)-1 ? r->effects[jw * r->n_columns + col].effect : NAN;
        }
        json_t *e = json_object();
        json_object_set_new(e, "band_hz", ds_json_array((double[]){lo[b], hi[b]}, 2));
        static const char *const who[2] = {"body", "wheel"};
        for (int w = 0; w < 2; w++) {
            json_t *x = json_object();
            json_object_set_new(x, "response",
                                w == 0 ? json_string(hi[b] <= 3 ? body_d : body_a)
                                       : (has_wheel ? json_string(wheel_d) : json_null()));
            json_object_set_new(x, "ls_effect", ds_json_number(eff[b][w][0]));
            json_object_set_new(x, "hs_effect", ds_json_number(eff[b][w][1]));
            json_object_set_new(x, "ls_wants",
                                isfinite(eff[b][w][0]) ? json_string(eff[b][w][0] < 0 ? "more" : "less") : json_null());
            json_object_set_new(x, "hs_wants",
                                isfinite(eff[b][w][1]) ? json_string(eff[b][w][1] < 0 ? "more" : "less") : json_null());
            json_object_set_new(e, who[w], x);
        }
        json_array_append_new(o, e);
    }
    json_object_set_new(c->root, "requirement", o);
    rp_section(c, "requirement", "Damping requirement (thesis Fig. 5.1)",
               "Per frequency sector, the F-v curve the body (green) and the wheel (red, dashed) would each prefer "
               "against the DoE centre curve (grey): above it = more damping in that speed range, below = less; "
               "where green and red part, a passive damper must compromise.");
    rp_para(c,
            "Rule: the body is judged by its displacement RMS below 3 Hz and its acceleration RMS above, the wheel by "
            "its displacement RMS; in each sector the DoE effect of the LS slope sets the low-speed part (|v| below "
            "the centre knee) and the effect of the HS slope the high-speed part; a negative effect means more "
            "damping helps. The 30 % change of slope is schematic: only above/below carries meaning.");
    ds_strbuf_printf(&c->html,
                     "<table><tr><th>sector</th><th>body response</th><th>body LS effect</th><th>body HS effect</th>"
                     "<th>body wants (LS / HS)</th><th>wheel LS effect</th><th>wheel HS effect</th>"
                     "<th>wheel wants (LS / HS)</th></tr>\n");
    for (size_t b = 0; b < nb; b++) {
        char t[4][40];
        ds_strbuf_printf(
            &c->html,
            "<tr><td>%g-%g Hz</td><td>%s</td><td>%s</td><td>%s</td><td>%s / %s</td><td>%s</td>"
            "<td>%s</td><td>%s / %s</td></tr>\n",
            lo[b], hi[b], hi[b] <= 3 ? body_d : body_a, rp_cell(eff[b][0][0], t[0]), rp_cell(eff[b][0][1], t[1]),
            isfinite(eff[b][0][0]) ? (eff[b][0][0] < 0 ? "more" : "less") : "-",
            isfinite(eff[b][0][1]) ? (eff[b][0][1] < 0 ? "more" : "less") : "-", rp_cell(eff[b][1][0], t[2]),
            rp_cell(eff[b][1][1], t[3]), isfinite(eff[b][1][0]) ? (eff[b][1][0] < 0 ? "more" : "less") : "-",
            isfinite(eff[b][1][1]) ? (eff[b][1][1] < 0 ? "more" : "less") : "-");
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    /* One F-v panel per sector: the centre curve and each mass's preferred curve, whose low-speed slope is
     * the centre's times 1.3 (more) or 0.7 (less) and whose high-speed slope likewise, continuous at the knee. */
    enum { NV = 241 };
    const ds_damper *mid = &c->doe_mid;
    double knee = c->doe_knee_mid, vmax = 3 * knee;
    double v[NV], fref[NV];
    for (size_t k = 0; k < NV; k++) {
        v[k] = -vmax + 2 * vmax * (double)k / (NV - 1);
        fref[k] = 1e-3 * ds_damper_force(mid, v[k]); /* kN */
    }
    double(*freq)[2][NV] = calloc(nb, sizeof *freq);
    ds_plot_panel *p = calloc(nb, sizeof *p);
    ds_plot_series(*se)[3] = calloc(nb, sizeof *se);
    char(*titles)[48] = calloc(nb, sizeof *titles);
    if (freq == NULL || p == NULL || se == NULL || titles == NULL) {
        free(freq);
        free(p);
        free(se);
        free(titles);
        return rp_oom(c, "requirement");
    }
    ds_plot_refline knees[2] = {{1, knee, "knee", -1}, {1, -knee, "knee", -1}};
    for (size_t b = 0; b < nb; b++) {
        for (int w = 0; w < 2; w++) {
            double g_ls = isfinite(eff[b][w][0]) ? (eff[b][w][0] < 0 ? 1.3 : 0.7) : NAN;
            double g_hs = isfinite(eff[b][w][1]) ? (eff[b][w][1] < 0 ? 1.3 : 0.7) : NAN;
            for (size_t k = 0; k < NV; k++) {
                double a = fabs(v[k]), sgn = v[k] < 0 ? -1 : 1;
                double f = a <= knee ? g_ls * mid->rebound.ls * a
                                     : g_ls * mid->rebound.ls * knee + g_hs * mid->rebound.hs * (a - knee);
                freq[b][w][k] = 1e-3 * sgn * f; /* kN */
            }
        }
        se[b][0] = (ds_plot_series){"DoE centre curve", v, fref, NV, DS_PLOT_LINE, 7};
        se[b][1] = (ds_plot_series){"body wants", v, freq[b][0], NV, DS_PLOT_LINE, 2};
        se[b][2] = (ds_plot_series){"wheel wants", v, freq[b][1], has_wheel ? NV : 0, DS_PLOT_DASH, 1};
        ds_plot_panel_init(&p[b]);
        snprintf(titles[b], sizeof titles[b], "sector %g-%g Hz", lo[b], hi[b]);
        p[b].title = titles[b];
        p[b].xlabel = "damper velocity v [m/s]";
        p[b].ylabel = "damper force F [kN]";
        p[b].series = se[b];
        p[b].n_series = 3;
        p[b].lines = knees;
        p[b].n_lines = 2;
        p[b].legend = b == 0 ? DS_LEGEND_TOP_LEFT : DS_LEGEND_NONE;
    }
    ds_plot_figure fig = {p, nb, nb > 1 ? 2 : 1, FIG_W, 360 * (int)((nb + 1) / 2) + 40};
    ds_status st = rp_figure(c, "requirement", &fig,
                             "Requirement chart per frequency sector: green above the grey curve = the body wants more "
                             "damping in that speed range, below = less; red dashed likewise for the wheel.");
    free(freq);
    free(p);
    free(se);
    free(titles);
    rp_section_end(c);
    rp_progress(c, 1, "requirement");
    return st;
}
