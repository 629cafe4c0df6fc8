/* design_io.c: a design's outputs (design_io.h): the JSON document, spec.csv for the supplier (read back
 * by --damper-table), the F-v chart with the tolerance band and the Pareto chart.
 * SPDX-License-Identifier: MIT */
#include <dampspec/design_io.h>
#include <dampspec/number_text.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/json.h>

#include "strbuf_impl.h"

static const char *goal_name(ds_design_goal g)
{
    switch (g) {
    case DS_DESIGN_FEASIBLE: return "feasible";
    case DS_DESIGN_MINIMIZE: return "minimize";
    case DS_DESIGN_MAXIMIZE: return "maximize";
    case DS_DESIGN_PARETO: return "pareto";
    }
    return "?";
}

static json_t *free_values(const ds_design_problem *p, const double x[])
{
    json_t *o = json_object();
    for (size_t k = 0; o && k < p->n_free; k++) {
        json_object_set_new(o, p->free[k].name, ds_json_number(x[k]));
    }
    return o;
}

static json_t *damper_json(const ds_damper *d)
{
    char spec[512];
    ds_damper_spec_format(d, spec, sizeof spec);
    return json_pack("{s:s, s:s}", "spec", spec, "kind", ds_damper_kind_name(d->kind));
}

static json_t *force_json(double f, double lo, double hi)
{
    return json_pack("{s:o, s:o, s:o}", "force", ds_json_number(f), "min", ds_json_number(lo), "max",
                     ds_json_number(hi));
}

json_t *ds_design_json(const ds_design_problem *p, const ds_design_result *r)
{
    if (p == NULL || r == NULL) {
        return NULL;
    }
    json_t *root = json_object();
    json_t *fr = json_array();
    for (size_t k = 0; k < p->n_free; k++) {
        json_array_append_new(fr, json_pack("{s:s, s:s, s:o, s:o, s:o}", "name", p->free[k].name, "unit",
                                            p->free[k].unit, "low", ds_json_number(p->free[k].low), "high",
                                            ds_json_number(p->free[k].high), "value", ds_json_number(r->best.x[k])));
    }
    json_object_set_new(root, "free", fr);
    json_t *tg = json_array();
    for (size_t i = 0; i < p->n_targets; i++) {
        const ds_design_target *t = &p->targets[i];
        json_t *o = json_pack("{s:s, s:s, s:s, s:o}", "metric", t->metric.name, "unit", t->metric.unit, "op",
                              ds_design_op_text(t->op), "value", ds_json_number(t->value));
        if (t->op == DS_DESIGN_EQ) {
            json_object_set_new(o, "tolerance_rel", ds_json_number(t->tol_rel));
        }
        json_object_set_new(o, "achieved", ds_json_number(r->best.target_value[i]));
        json_object_set_new(o, "margin", ds_json_number(r->best.margin[i]));
        json_object_set_new(o, "binding", json_boolean(r->binding[i]));
        json_object_set_new(o, "achieved_optimum", ds_json_number(r->optimum.target_value[i]));
        json_array_append_new(tg, o);
    }
    json_object_set_new(root, "targets", tg);
    json_t *obj = json_pack("{s:s}", "goal", goal_name(p->goal));
    if (p->goal == DS_DESIGN_MINIMIZE || p->goal == DS_DESIGN_MAXIMIZE) {
        json_object_set_new(obj, "metric", json_string(p->objective[0].name));
        json_object_set_new(obj, "unit", json_string(p->objective[0].unit));
        json_object_set_new(obj, "value", ds_json_number(r->best.objective_value[0]));
    } else if (p->goal == DS_DESIGN_PARETO) {
        json_object_set_new(obj, "metric", json_pack("[s, s]", p->objective[0].name, p->objective[1].name));
        json_object_set_new(obj, "value", ds_json_array(r->best.objective_value, 2));
    } else {
        json_object_set_new(obj, "eq_residual", ds_json_number(r->eq_residual));
    }
    json_object_set_new(root, "objective", obj);
    json_object_set_new(root, "damper", damper_json(&r->best.damper));
    json_t *veh = json_object();
    for (size_t k = 0; k < p->n_free; k++) {
        if (p->free[k].target == DS_DOE_VEHICLE) {
            json_object_set_new(veh, p->free[k].name, ds_json_number(r->best.x[k]));
        }
    }
    json_object_set_new(root, "vehicle", veh);
    json_t *spec = json_array();
    for (size_t i = 0; i < r->n_spec; i++) {
        const ds_design_spec_row *s = &r->spec[i];
        json_array_append_new(
            spec, json_pack("{s:o, s:b, s:o, s:o}", "velocity", ds_json_number(s->velocity), "knee", s->is_knee,
                            "rebound", force_json(s->rebound, s->rebound_min, s->rebound_max), "compression",
                            force_json(s->compression, s->compression_min, s->compression_max)));
    }
    json_object_set_new(root, "spec", spec);
    json_t *band = json_pack("{s:o, s:o, s:o, s:o, s:b}", "rebound_softer_rel",
                             ds_json_number(r->band[DS_DESIGN_BAND_REBOUND_SOFT]), "rebound_harder_rel",
                             ds_json_number(r->band[DS_DESIGN_BAND_REBOUND_HARD]), "compression_softer_rel",
                             ds_json_number(r->band[DS_DESIGN_BAND_COMPRESSION_SOFT]), "compression_harder_rel",
                             ds_json_number(r->band[DS_DESIGN_BAND_COMPRESSION_HARD]), "limited", r->band_limited);
    if (band != NULL && r->n_spec > 0) {
        static const char *const side_key[4] = {"rebound_softer", "rebound_harder", "compression_softer",
                                                "compression_harder"};
        json_t *lim = json_object();
        for (int k = 0; lim != NULL && k < 4; k++) {
            json_object_set_new(lim, side_key[k], json_string(ds_design_band_limit_text(p, r, k)));
        }
        json_object_set_new(band, "limited_by", lim);
    }
    json_object_set_new(root, "band", band);
    json_t *nom = json_pack("{s:o, s:o, s:o, s:o}", "rebound_scale", ds_json_number(r->nominal_scale[0]),
                            "compression_scale", ds_json_number(r->nominal_scale[1]), "objective_loss_rel",
                            ds_json_number(r->objective_loss), "max_objective_loss_rel",
                            ds_json_number(DS_DESIGN_ROBUST_LOSS));
    json_object_set_new(root, "nominal", nom);
    json_t *optj = json_pack("{s:o, s:o, s:o}", "free", free_values(p, r->optimum.x), "damper",
                             damper_json(&r->optimum.damper), "achieved",
                             ds_json_array(r->optimum.target_value, p->n_targets));
    if (optj != NULL && p->goal != DS_DESIGN_FEASIBLE) {
        json_object_set_new(optj, "objective",
                            p->goal == DS_DESIGN_PARETO ? ds_json_array(r->optimum.objective_value, 2)
                                                        : ds_json_number(r->optimum.objective_value[0]));
    }
    json_object_set_new(root, "optimum", optj);
    json_t *par = json_array();
    for (size_t k = 0; k < r->n_pareto; k++) {
        const ds_design_point *pt = &r->pareto[k];
        char sp[512];
        ds_damper_spec_format(&pt->damper, sp, sizeof sp);
        json_array_append_new(par, json_pack("{s:o, s:o, s:s, s:b}", "free", free_values(p, pt->x), "objectives",
                                             ds_json_array(pt->objective_value, 2), "damper", sp, "feasible",
                                             pt->feasible));
    }
    json_object_set_new(root, "pareto", par);
    json_object_set_new(root, "solver",
                        json_pack("{s:I, s:I, s:o, s:s, s:I, s:I, s:I}", "evaluations", (json_int_t)r->evaluations,
                                  "band_evaluations", (json_int_t)r->band_evaluations, "wall_s",
                                  ds_json_number(r->wall_s), "algorithm", r->algorithm, "seed", (json_int_t)p->seed,
                                  "budget", (json_int_t)p->budget, "threads", (json_int_t)r->threads_used));
    json_t *corners = json_array();
    static const char *const side[2] = {"min", "max"};
    for (int k = 0; k < 4 && r->n_spec > 0; k++) {
        const ds_design_point *pt = &r->corner[k];
        json_array_append_new(corners, json_pack("{s:s, s:s, s:b, s:o}", "rebound", side[k & 1], "compression",
                                                 side[(k >> 1) & 1], "feasible", pt->feasible, "achieved",
                                                 ds_json_array(pt->target_value, p->n_targets)));
    }
    json_object_set_new(root, "verification",
                        json_pack("{s:b, s:b, s:b, s:o}", "exact", 1, "feasible", r->best.feasible, "corners_ok",
                                  r->corners_ok, "corners", corners));
    if (r->status != DS_OK) {
        json_t *viol = json_array(), *conf = json_array(), *alone = json_array();
        for (size_t i = 0; i < p->n_targets; i++) {
            double m = r->best.margin[i];
            if (!(m >= 0.0)) {
                json_array_append_new(viol, json_pack("{s:s, s:o}", "metric", p->targets[i].metric.name, "violation",
                                                      ds_json_number(isfinite(m) ? -m : NAN)));
            }
            if (r->alone_unmet[i]) {
                json_array_append_new(alone, json_string(p->targets[i].metric.name));
            }
            for (size_t j = i + 1; j < p->n_targets; j++) {
                if (r->conflict[i * p->n_targets + j]) {
                    json_array_append_new(conf,
                                          json_pack("[s, s]", p->targets[i].metric.name, p->targets[j].metric.name));
                }
            }
        }
        json_object_set_new(root, "infeasible",
                            json_pack("{s:o, s:o, s:o}", "violations", viol, "conflicts", conf, "unmet_alone", alone));
    }
    return root;
}

const char *ds_design_band_limit_text(const ds_design_problem *p, const ds_design_result *r, int side)
{
    if (p == NULL || r == NULL || side < 0 || side > 3) {
        return "unknown";
    }
    const int k = r->band_limit[side];
    if (k == DS_DESIGN_LIMIT_CAP) {
        return "cap";
    }
    if (k >= 0 && (size_t)k < p->n_targets) {
        return p->targets[k].metric.name;
    }
    return "unknown";
}

static void put_number(ds_strbuf *b, double x)
{
    char t[40];
    ds_strbuf_puts(b, ds_number_format(t, sizeof t, x));
}

char *ds_design_spec_csv(const ds_design_problem *p, const ds_design_result *r)
{
    if (p == NULL || r == NULL) {
        return NULL;
    }
    ds_strbuf b = {NULL, 0, 0, 0};
    char line[1024]; /* the header below (about 300 bytes) with a spec of up to 511 */
    char spec[512];
    ds_damper_spec_format(&r->best.damper, spec, sizeof spec);
    snprintf(line, sizeof line,
             "# dampspec design: damper specification, nominal curve %s\n"
             "# band of the force magnitude about the nominal: rebound -%.4g/+%.4g %%, compression -%.4g/+%.4g %%;\n"
             "# every target holds on the four corner curves (simulated exactly). Rows: compression (negative\n"
             "# velocity and force), 0, rebound.\n",
             spec, 100.0 * r->band[0], 100.0 * r->band[1], 100.0 * r->band[2], 100.0 * r->band[3]);
    ds_strbuf_puts(&b, line);
    snprintf(line, sizeof line,
             "# limited by: rebound softer %s, harder %s; compression softer %s, harder %s\n",
             ds_design_band_limit_text(p, r, 0), ds_design_band_limit_text(p, r, 1), ds_design_band_limit_text(p, r, 2),
             ds_design_band_limit_text(p, r, 3));
    ds_strbuf_puts(&b, line);
    ds_strbuf_puts(&b, "# read back: --damper-table spec.csv (nominal), spec.csv:force_min, spec.csv:force_max\n");
    ds_strbuf_puts(&b, "velocity [m/s],force [N],force_min [N],force_max [N]\n");
    for (size_t i = r->n_spec; i-- > 0;) {
        const ds_design_spec_row *s = &r->spec[i];
        put_number(&b, -s->velocity);
        ds_strbuf_puts(&b, ",");
        put_number(&b, s->compression);
        ds_strbuf_puts(&b, ",");
        put_number(&b, s->compression_min);
        ds_strbuf_puts(&b, ",");
        put_number(&b, s->compression_max);
        ds_strbuf_puts(&b, "\n");
    }
    ds_strbuf_puts(&b, "0,0,0,0\n");
    for (size_t i = 0; i < r->n_spec; i++) {
        const ds_design_spec_row *s = &r->spec[i];
        put_number(&b, s->velocity);
        ds_strbuf_puts(&b, ",");
        put_number(&b, s->rebound);
        ds_strbuf_puts(&b, ",");
        put_number(&b, s->rebound_min);
        ds_strbuf_puts(&b, ",");
        put_number(&b, s->rebound_max);
        ds_strbuf_puts(&b, "\n");
    }
    if (b.failed) {
        free(b.s);
        return NULL;
    }
    return b.s;
}

ds_status ds_design_plot_band(const ds_design_result *r, const char *path, ds_plot_format format, ds_error *err)
{
    if (r == NULL || r->n_spec == 0) {
        return ds_error_set(err, DS_EINVAL, "spec", NAN, "no spec rows to plot");
    }
    const double vmax = r->spec[r->n_spec - 1].velocity;
    enum { NC = 401 };
    double v[NC], f[NC], fo[NC];
    double lo_v[2 * DS_DESIGN_MAX_SPEC + 9], lo_f[2 * DS_DESIGN_MAX_SPEC + 9], hi_f[2 * DS_DESIGN_MAX_SPEC + 9];
    double nom_f[2 * DS_DESIGN_MAX_SPEC + 9];
    size_t m = 0;
    for (size_t i = r->n_spec; i-- > 0;) {
        lo_v[m] = -r->spec[i].velocity;
        nom_f[m] = 1e-3 * r->spec[i].compression; /* kN */
        lo_f[m] = 1e-3 * r->spec[i].compression_min;
        hi_f[m++] = 1e-3 * r->spec[i].compression_max;
    }
    lo_v[m] = 0.0;
    nom_f[m] = lo_f[m] = hi_f[m] = 0.0;
    m++;
    for (size_t i = 0; i < r->n_spec; i++) {
        lo_v[m] = r->spec[i].velocity;
        nom_f[m] = 1e-3 * r->spec[i].rebound;
        lo_f[m] = 1e-3 * r->spec[i].rebound_min;
        hi_f[m++] = 1e-3 * r->spec[i].rebound_max;
    }
    for (size_t i = 0; i < NC; i++) {
        v[i] = -vmax + 2.0 * vmax * (double)i / (NC - 1);
        f[i] = 1e-3 * ds_damper_force(&r->best.damper, v[i]);
        fo[i] = 1e-3 * ds_damper_force(&r->optimum.damper, v[i]);
    }
    const int moved = r->nominal_scale[0] != 1.0 || r->nominal_scale[1] != 1.0;
    char title[160];
    snprintf(title, sizeof title, "designed damper and its band (rebound -%.3g/+%.3g %%, compression -%.3g/+%.3g %%)",
             100.0 * r->band[0], 100.0 * r->band[1], 100.0 * r->band[2], 100.0 * r->band[3]);
    ds_plot_series s[5] = {
        {"designed curve (nominal)", v, f, NC, DS_PLOT_LINE, 0},
        {"band: lower force", lo_v, lo_f, m, DS_PLOT_DASH, 1},
        {"band: upper force", lo_v, hi_f, m, DS_PLOT_DASH, 2},
        {"spec rows", lo_v, nom_f, m, DS_PLOT_MARKERS, 3},
        {"search optimum (on a target's edge)", v, fo, NC, DS_PLOT_LINE, 4},
    };
    ds_plot_refline zero[2] = {{1, 0.0, NULL, -1}, {0, 0.0, NULL, -1}};
    ds_plot_panel pn;
    ds_plot_panel_init(&pn);
    pn.title = title;
    pn.xlabel = "damper velocity v [m/s] (rebound > 0)";
    pn.ylabel = "damper force F [kN]";
    pn.series = s;
    pn.n_series = moved ? 5 : 4;
    pn.lines = zero;
    pn.n_lines = 2;
    pn.legend = DS_LEGEND_AUTO;
    ds_plot_figure fig = {&pn, 1, 1, 1000, 640};
    return ds_plot_write(&fig, path, format, err);
}

ds_status ds_design_plot_pareto(const ds_design_problem *p, const ds_design_result *r, const char *path,
                                ds_plot_format format, ds_error *err)
{
    if (p == NULL || r == NULL || r->n_pareto == 0) {
        return ds_error_set(err, DS_EINVAL, "pareto", NAN, "no Pareto points to plot");
    }
    double x[DS_DESIGN_MAX_PARETO], y[DS_DESIGN_MAX_PARETO], bx[1], by[1];
    for (size_t k = 0; k < r->n_pareto; k++) {
        x[k] = r->pareto[k].objective_value[0];
        y[k] = r->pareto[k].objective_value[1];
    }
    bx[0] = r->best.objective_value[0];
    by[0] = r->best.objective_value[1];
    char xl[200], yl[200];
    snprintf(xl, sizeof xl, "%s [%s]", p->objective[0].name, p->objective[0].unit);
    snprintf(yl, sizeof yl, "%s [%s]", p->objective[1].name, p->objective[1].unit);
    ds_plot_series s[2] = {
        {"Pareto front (each point a curve meeting every target)", x, y, r->n_pareto, DS_PLOT_LINE_MARKERS, 0},
        {"the reported design", bx, by, 1, DS_PLOT_MARKERS, 1},
    };
    ds_plot_panel pn;
    ds_plot_panel_init(&pn);
    pn.title = "trade-off between the two metrics under the targets";
    pn.xlabel = xl;
    pn.ylabel = yl;
    pn.series = s;
    pn.n_series = 2;
    pn.legend = DS_LEGEND_AUTO;
    ds_plot_figure fig = {&pn, 1, 1, 900, 640};
    return ds_plot_write(&fig, path, format, err);
}
