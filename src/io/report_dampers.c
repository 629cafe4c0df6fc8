/* report_dampers.c: the report's Vehicle and Dampers sections and the F-v chart (drawn last, once the runs
 * have shown which damper velocities the load cases reach).
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- vehicle and dampers ------------------------------------------------------------------------- */

ds_status rp_vehicle(rctx *c)
{
    const ds_vehicle *v = &c->s->vehicle;
    json_t *o = json_object();
    json_object_set_new(o, "model", json_string(ds_model_kind_name(v->kind)));
    rp_section(c, "vehicle", "Vehicle",
               "The car every analysis below uses: model and parameters in thesis notation, SI units.");
    ds_strbuf_printf(&c->html,
                     "<table><tr><th>parameter</th><th>value</th><th>unit</th></tr>\n"
                     "<tr><td>model</td><td>%s</td><td></td></tr>\n",
                     ds_model_kind_name(v->kind));
    const char *names[64];
    size_t n = ds_vehicle_param_names(v->kind, names, 64);
    n = n < 64 ? n : 64; /* the count is the model's, not what fits (a full car has more than 24) */
    for (size_t i = 0; i < n; i++) {
        double x = NAN;
        ds_vehicle_get(v, names[i], &x, NULL);
        json_object_set_new(o, names[i], ds_json_number(x));
        char t[40];
        snprintf(t, sizeof t, "%.10g", x); /* an input: shown as given */
        ds_strbuf_printf(&c->html, "<tr><td>%s</td><td>%s</td><td>%s</td></tr>\n", names[i], t,
                         ds_vehicle_param_unit(names[i]));
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    rp_section_end(c);
    json_object_set_new(c->root, "vehicle", o);
    return DS_OK;
}

/* The dampers' table and results.json entries; the F-v chart follows in fv_figure once the runs have
 * shown which damper velocities the load cases reach. */
ds_status rp_dampers(rctx *c)
{
    const ds_study *s = c->s;
    json_t *arr = json_array();
    json_object_set_new(c->root, "dampers", arr);
    rp_section(c, "dampers", "Dampers",
               "The candidate F-v curves: read the slopes in each region and where the knees sit; the shaded band "
               "is the low-speed region of each knee curve.");
    ds_strbuf_printf(&c->html, "<table><tr><th>damper</th><th>kind</th><th>SPEC (N s/m, m/s)</th>"
                               "<th>linearised at v = 0 [N s/m]</th><th>knees [m/s]</th></tr>\n");
    for (size_t i = 0; i < s->n_dampers; i++) {
        const ds_study_damper *sd = &s->dampers[i];
        const ds_damper *d = &sd->damper;
        char spec[512];
        ds_damper_spec_format(d, spec, sizeof spec);
        json_t *o = json_object();
        json_object_set_new(o, "name", json_string(sd->name));
        json_object_set_new(o, "kind", json_string(ds_damper_kind_name(d->kind)));
        json_object_set_new(o, "spec", json_string(spec));
        json_object_set_new(o, "linearised", ds_json_number(ds_damper_linearised(d)));
        json_t *sides = json_object();
        json_t *rb = json_object(), *cp = json_object();
        json_object_set_new(rb, "ls", ds_json_number(d->rebound.ls));
        json_object_set_new(rb, "hs", ds_json_number(d->rebound.hs));
        json_object_set_new(rb, "knee", ds_json_number(d->knee_rebound));
        json_object_set_new(cp, "ls", ds_json_number(d->compression.ls));
        json_object_set_new(cp, "hs", ds_json_number(d->compression.hs));
        json_object_set_new(cp, "knee", ds_json_number(d->knee_compression));
        json_object_set_new(sides, "rebound", rb);
        json_object_set_new(sides, "compression", cp);
        json_object_set_new(o, "curve", sides);
        json_object_set_new(o, "breakpoints", ds_json_array(d->bp, d->n_bp));
        if (sd->table_path[0] != '\0') {
            json_object_set_new(o, "table", json_string(sd->table_path));
        }
        json_array_append_new(arr, o);
        char t1[40], t2[40], t3[40];
        ds_strbuf_printf(&c->html, "<tr><td>");
        rp_html(&c->html, sd->name);
        ds_strbuf_printf(&c->html, "</td><td>%s</td><td><code>", ds_damper_kind_name(d->kind));
        rp_html(&c->html, spec);
        ds_strbuf_printf(&c->html, "</code></td><td>%s</td><td>%s / %s</td></tr>\n",
                         rp_cell(ds_damper_linearised(d), t1), rp_cell(d->knee_rebound, t2),
                         rp_cell(d->knee_compression, t3));
    }
    ds_strbuf_printf(&c->html, "</table>\n");
    c->fv_at = c->html.len;
    rp_section_end(c);
    return DS_OK;
}

/* The F-v chart and fv_curves.csv, drawn after the runs and spliced into the Dampers section at fv_at.
 * Velocity range: symmetric, covering every table breakpoint, 1.6 x every knee and the extreme damper
 * velocities of the step and sweep runs, rounded up to a nice number (0.5 m/s at least). */
ds_status rp_fv_figure(rctx *c)
{
    const ds_study *s = c->s;
    double vmax = 0.5;
    for (size_t i = 0; i < s->n_dampers; i++) {
        const ds_damper *d = &s->dampers[i].damper;
        if (isfinite(d->knee_rebound) && 1.6 * d->knee_rebound > vmax) {
            vmax = 1.6 * d->knee_rebound;
        }
        if (isfinite(d->knee_compression) && -1.6 * d->knee_compression > vmax) {
            vmax = -1.6 * d->knee_compression;
        }
        for (size_t k = 0; k < d->n_bp; k++) {
            if (isfinite(d->bp[k]) && fabs(d->bp[k]) > vmax) {
                vmax = fabs(d->bp[k]);
            }
        }
        /* A dyno table's outermost rows are no kinks (the curve runs on straight beyond them), so they are
         * not in bp: read the measured velocities back from the file the study loaded. */
        if (s->dampers[i].table_path[0] != '\0') {
            static const char *const names[2] = {"velocity", "force"};
            double *tv = NULL, *tf = NULL;
            size_t n = 0;
            ds_error ignored;
            if (ds_csv_read_columns(s->dampers[i].table_path, names, NULL, &tv, &tf, &n, &ignored) == DS_OK) {
                for (size_t k = 0; k < n; k++) {
                    if (fabs(tv[k]) > vmax) {
                        vmax = fabs(tv[k]);
                    }
                }
                free(tv);
                free(tf);
            }
        }
    }
    if (-c->v_lo > vmax) {
        vmax = -c->v_lo;
    }
    if (c->v_hi > vmax) {
        vmax = c->v_hi;
    }
    vmax = rp_nice_ceil(vmax);
    enum { NV = 801 };
    double *v = malloc(NV * sizeof *v), *f = malloc(NV * s->n_dampers * sizeof *f);
    double *fp = malloc(NV * s->n_dampers * sizeof *fp); /* plotted force [kN] */
    if (v == NULL || f == NULL || fp == NULL) {
        free(v);
        free(f);
        free(fp);
        return rp_oom(c, "dampers");
    }
    ds_plot_series series[DS_STUDY_MAX_DAMPERS * 2];
    ds_plot_shade shades[DS_STUDY_MAX_DAMPERS];
    ds_plot_refline lines[DS_STUDY_MAX_DAMPERS * 2];
    double kx[DS_STUDY_MAX_DAMPERS][2], ky[DS_STUDY_MAX_DAMPERS][2];
    char shade_label[DS_STUDY_MAX_DAMPERS][96], line_label[DS_STUDY_MAX_DAMPERS * 2][48];
    size_t ns = 0, nsh = 0, nl = 0;
    for (size_t k = 0; k < NV; k++) {
        v[k] = -vmax + 2 * vmax * (double)k / (NV - 1);
    }
    for (size_t i = 0; i < s->n_dampers; i++) {
        for (size_t k = 0; k < NV; k++) {
            f[i * NV + k] = ds_damper_force(&s->dampers[i].damper, v[k]);
        }
    }
    const double fscale = 1e-3; /* kN on every F-v chart (the spec band's and the requirement chart's too) */
    for (size_t k = 0; k < NV * s->n_dampers; k++) {
        fp[k] = f[k] * fscale;
    }
    for (size_t i = 0; i < s->n_dampers; i++) {
        const ds_study_damper *sd = &s->dampers[i];
        const ds_damper *d = &sd->damper;
        series[ns++] = (ds_plot_series){sd->name, v, fp + i * NV, NV, DS_PLOT_LINE, (int)i};
        int has_knees = isfinite(d->knee_rebound) && isfinite(d->knee_compression) && d->kind != DS_DAMPER_LINEAR &&
                        d->kind != DS_DAMPER_ASYMMETRIC;
        if (has_knees) {
            kx[i][0] = d->knee_rebound;
            kx[i][1] = d->knee_compression;
            ky[i][0] = ds_damper_force(d, d->knee_rebound) * fscale;
            ky[i][1] = ds_damper_force(d, d->knee_compression) * fscale;
            series[ns++] = (ds_plot_series){NULL, kx[i], ky[i], 2, DS_PLOT_MARKERS, (int)i};
            snprintf(shade_label[nsh], sizeof shade_label[nsh], "low-speed region of %s", sd->name);
            shades[nsh] =
                (ds_plot_shade){d->knee_compression, d->knee_rebound, -INFINITY, INFINITY, (int)i, shade_label[nsh]};
            nsh++;
            snprintf(line_label[nl], sizeof line_label[nl], "knee %.3g m/s", d->knee_rebound);
            lines[nl] = (ds_plot_refline){1, d->knee_rebound, line_label[nl], (int)i};
            nl++;
            snprintf(line_label[nl], sizeof line_label[nl], "knee %.3g m/s", d->knee_compression);
            lines[nl] = (ds_plot_refline){1, d->knee_compression, line_label[nl], (int)i};
            nl++;
        }
    }
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.title = "Damper force-velocity curves (rebound v > 0, force positive in rebound)";
    p.xlabel = "damper velocity v = xdot_s - xdot_u [m/s]";
    p.ylabel = "damper force F [kN]";
    p.xmin = -vmax;
    p.xmax = vmax;
    p.series = series;
    p.n_series = ns;
    p.shades = shades;
    p.n_shades = nsh;
    p.lines = lines;
    p.n_lines = nl;
    p.legend = DS_LEGEND_AUTO; /* the corner the curves and knee labels leave free */
    ds_plot_figure fig = {&p, 1, 1, FIG_W, 640};
    /* Draw into a buffer of its own, then splice it into the page where the Dampers section left room. */
    ds_strbuf page = c->html;
    memset(&c->html, 0, sizeof c->html);
    char cap[300];
    snprintf(cap, sizeof cap,
             "F-v curves of all dampers over +-%g m/s (covering the dyno tables' points, the knees and the damper "
             "velocities the step and sweep runs reach: %.3g to %.3g m/s); dots mark the knees, dotted lines "
             "their velocities.",
             vmax, c->v_lo, c->v_hi);
    ds_status st = rp_figure(c, "fv_curves", &fig, cap);
    ds_strbuf fig_html = c->html;
    c->html = page;
    if (st == DS_OK && !fig_html.failed && fig_html.len > 0) {
        ds_strbuf joined = {0};
        ds_strbuf_put(&joined, c->html.s, c->fv_at);
        ds_strbuf_put(&joined, fig_html.s, fig_html.len);
        ds_strbuf_put(&joined, c->html.s + c->fv_at, c->html.len - c->fv_at);
        free(c->html.s);
        c->html = joined;
    } else if (st == DS_OK) {
        st = rp_oom(c, "report");
    }
    free(fig_html.s);
    if (st == DS_OK) {
        const char *header[1 + DS_STUDY_MAX_DAMPERS];
        const double *cols[1 + DS_STUDY_MAX_DAMPERS];
        char text[DS_STUDY_MAX_DAMPERS][DS_STUDY_NAME_MAX + 8];
        header[0] = "velocity [m/s]";
        cols[0] = v;
        for (size_t i = 0; i < s->n_dampers; i++) {
            snprintf(text[i], sizeof text[i], "%s [N]", s->dampers[i].name);
            header[i + 1] = text[i];
            cols[i + 1] = f + i * NV;
        }
        st = rp_write_csv(c, "fv_curves.csv", header, cols, s->n_dampers + 1, NV);
    }
    free(v);
    free(f);
    free(fp);
    return st;
}
