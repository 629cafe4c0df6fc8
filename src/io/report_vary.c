/* report_vary.c: the report's parameter study section (modes as one vehicle parameter varies).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- parameter study ------------------------------------------------------------------------------ */

ds_status rp_vary(rctx *c)
{
    const ds_study_analyses *a = &c->s->analyses;
    const ds_study_damper *sd = ds_study_find_damper(c->s, a->vary_damper);
    ds_vary_spec spec;
    memset(&spec, 0, sizeof spec);
    snprintf(spec.param, sizeof spec.param, "%s", a->vary_param);
    spec.from = a->vary_from;
    spec.to = a->vary_to;
    spec.points = a->vary_points;
    spec.spacing = a->vary_log ? DS_VARY_LOG : DS_VARY_LINEAR;
    spec.keep_body = a->vary_keep_body;
    ds_status st = ds_vary_budget(&spec, c->s->max_memory, c->err); /* before the points are allocated */
    if (st != DS_OK) {
        ds_error_prefix(c->err, "analyses.vary");
        return st;
    }
    ds_vary_point *pts = calloc(spec.points, sizeof *pts);
    if (pts == NULL) {
        return rp_oom(c, "vary");
    }
    ds_vary_result res;
    st = ds_vary_run(&c->s->vehicle, &sd->damper, &spec, pts, spec.points, &res, c->err);
    if (st != DS_OK) {
        free(pts);
        return st;
    }
    /* Collect modes by label across the range (a pair that turns real changes label: NaN elsewhere). */
    enum { MAXL = 16 };
    const char *labels[MAXL];
    size_t nl = 0;
    for (size_t i = 0; i < spec.points; i++) {
        for (size_t k = 0; k < pts[i].modes.n; k++) {
            const char *l = pts[i].modes.mode[k].label;
            size_t j = 0;
            while (j < nl && strcmp(labels[j], l) != 0) {
                j++;
            }
            if (j == nl && nl < MAXL) {
                labels[nl++] = l;
            }
        }
    }
    double *x = malloc(spec.points * sizeof *x), *fn = malloc(nl * spec.points * sizeof *fn),
           *zt = malloc(nl * spec.points * sizeof *zt);
    if (x == NULL || fn == NULL || zt == NULL) {
        free(x);
        free(fn);
        free(zt);
        free(pts);
        return rp_oom(c, "vary");
    }
    for (size_t i = 0; i < spec.points; i++) {
        x[i] = pts[i].value;
        for (size_t j = 0; j < nl; j++) {
            const ds_mode *m = ds_modes_find(&pts[i].modes, labels[j]);
            fn[j * spec.points + i] = m ? m->f_n : NAN;
            zt[j * spec.points + i] = m ? m->zeta : NAN;
        }
    }
    json_t *o = json_object();
    json_object_set_new(o, "param", json_string(spec.param));
    json_object_set_new(o, "unit", json_string(rp_param_unit(spec.param)));
    json_object_set_new(o, "damper", json_string(sd->name));
    json_object_set_new(o, "values", ds_json_array(x, spec.points));
    json_t *mo = json_object();
    for (size_t j = 0; j < nl; j++) {
        json_t *e = json_object();
        json_object_set_new(e, "f_n", ds_json_array(fn + j * spec.points, spec.points));
        json_object_set_new(e, "zeta", ds_json_array(zt + j * spec.points, spec.points));
        json_object_set_new(mo, labels[j], e);
    }
    json_object_set_new(o, "modes", mo);
    json_t *cr = json_array();
    for (size_t i = 0; i < res.n_crossings; i++) {
        json_t *e = json_object();
        json_object_set_new(e, "mode", json_string(res.crossing[i].mode));
        json_object_set_new(e, "at", ds_json_number(res.crossing[i].at));
        json_object_set_new(e, "overdamped_above", json_boolean(res.crossing[i].overdamped_above));
        json_array_append_new(cr, e);
    }
    json_object_set_new(o, "overdamped_at", cr);
    json_object_set_new(o, "keep_body", json_boolean(spec.keep_body));
    json_object_set_new(o, "spacing", json_string(spec.spacing == DS_VARY_LOG ? "log" : "linear"));
    if (spec.keep_body) {
        double *cs = malloc(spec.points * sizeof *cs);
        for (size_t i = 0; cs != NULL && i < spec.points; i++) {
            cs[i] = pts[i].c_s;
        }
        if (cs != NULL) {
            json_object_set_new(o, "c_s", ds_json_array(cs, spec.points)); /* the re-matched damping */
        }
        free(cs);
    }
    json_object_set_new(c->root, "vary", o);

    char title[160], read[480], xl[64];
    snprintf(title, sizeof title, "Modes against %s", spec.param);
    if (spec.keep_body) {
        /* keep-body: spring rate and damping are re-matched at every point so the body pole stays the
         * reference car's; the body curves are flat by construction and the wheel curves show what that
         * re-matched spring and damper do to the wheel modes. */
        snprintf(read, sizeof read,
                 "How each mode's frequency and damping ratio move as %s goes from %g to %g %s (%s spacing), "
                 "starting from damper %s, with spring rate and damping re-matched at every point to keep the "
                 "body mode's pole: the body curves stay flat by construction, and a falling wheel zeta means the "
                 "re-matched damper controls the wheel less.",
                 spec.param, spec.from, spec.to, rp_param_unit(spec.param),
                 spec.spacing == DS_VARY_LOG ? "log" : "linear", sd->name);
    } else {
        snprintf(read, sizeof read,
                 "How each mode's frequency and damping ratio move as %s goes from %g to %g %s (%s spacing) with "
                 "damper %s unchanged: a falling zeta means the same damper controls that mode less.",
                 spec.param, spec.from, spec.to, rp_param_unit(spec.param),
                 spec.spacing == DS_VARY_LOG ? "log" : "linear", sd->name);
    }
    rp_section(c, "vary", title, read);
    for (size_t i = 0; i < res.n_crossings; i++) {
        char t[200];
        snprintf(t, sizeof t, "The %s pair turns real (over-damped) at %s = %.6g %s.", res.crossing[i].mode, spec.param,
                 res.crossing[i].at, rp_param_unit(spec.param));
        rp_para(c, t);
    }
    snprintf(xl, sizeof xl, "%s [%s]", spec.param, rp_param_unit(spec.param));
    ds_plot_series sf[MAXL], sz[MAXL];
    for (size_t j = 0; j < nl; j++) {
        sf[j] = (ds_plot_series){labels[j], x, fn + j * spec.points, spec.points, DS_PLOT_LINE_MARKERS, (int)j};
        sz[j] = (ds_plot_series){labels[j], x, zt + j * spec.points, spec.points, DS_PLOT_LINE_MARKERS, (int)j};
    }
    ds_plot_panel p[2];
    ds_plot_panel_init(&p[0]);
    ds_plot_panel_init(&p[1]);
    p[0].title = "Natural frequency";
    p[0].xlabel = xl;
    p[0].ylabel = "f_n [Hz]";
    p[0].logy = 1;
    p[0].series = sf;
    p[0].n_series = nl;
    p[1].title = "Damping ratio";
    p[1].xlabel = xl;
    p[1].ylabel = "zeta [-]";
    p[1].series = sz;
    p[1].n_series = nl;
    p[0].legend = DS_LEGEND_AUTO;
    p[1].legend = DS_LEGEND_AUTO;
    ds_plot_figure fig = {p, 2, 2, FIG_W, 520};
    st = rp_figure(c, "modes_vary", &fig, "Every mode's f_n and zeta over the parameter range.");
    if (st == DS_OK) {
        const char *header[1 + 2 * MAXL];
        const double *cols[1 + 2 * MAXL];
        char text[2 * MAXL][64];
        header[0] = xl;
        cols[0] = x;
        for (size_t j = 0; j < nl; j++) {
            snprintf(text[2 * j], sizeof text[0], "%s f_n [Hz]", labels[j]);
            snprintf(text[2 * j + 1], sizeof text[0], "%s zeta [-]", labels[j]);
            header[1 + 2 * j] = text[2 * j];
            header[2 + 2 * j] = text[2 * j + 1];
            cols[1 + 2 * j] = fn + j * spec.points;
            cols[2 + 2 * j] = zt + j * spec.points;
        }
        st = rp_write_csv(c, "modes_vary.csv", header, cols, 1 + 2 * nl, spec.points);
        /* The same table on the page (modes_vary.csv), one row per point. */
        ds_strbuf_printf(&c->html, "<table><tr><th>");
        rp_html(&c->html, xl);
        ds_strbuf_printf(&c->html, "</th>");
        if (spec.keep_body) {
            ds_strbuf_printf(&c->html, "<th>re-matched c_s [N s/m]</th>");
        }
        for (size_t j = 0; j < nl; j++) {
            ds_strbuf_printf(&c->html, "<th>");
            rp_html(&c->html, text[2 * j]);
            ds_strbuf_printf(&c->html, "</th><th>");
            rp_html(&c->html, text[2 * j + 1]);
            ds_strbuf_printf(&c->html, "</th>");
        }
        ds_strbuf_printf(&c->html, "</tr>\n");
        for (size_t i = 0; i < spec.points; i++) {
            char t1[40], t2[40];
            ds_strbuf_printf(&c->html, "<tr><td>%s</td>", rp_cell(x[i], t1));
            if (spec.keep_body) {
                ds_strbuf_printf(&c->html, "<td>%s</td>", rp_cell(pts[i].c_s, t1));
            }
            for (size_t j = 0; j < nl; j++) {
                ds_strbuf_printf(&c->html, "<td>%s</td><td>%s</td>", rp_cell(fn[j * spec.points + i], t1),
                                 rp_cell(zt[j * spec.points + i], t2));
            }
            ds_strbuf_printf(&c->html, "</tr>\n");
        }
        ds_strbuf_printf(&c->html, "</table>\n");
    }
    rp_section_end(c);
    free(x);
    free(fn);
    free(zt);
    free(pts);
    rp_progress(c, 1, "vary");
    return st;
}
