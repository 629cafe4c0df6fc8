/* report_design.c: the report's design section (a study's `design:` analysis, design.h): the curve found,
 * every target with its margin, the specification with its tolerance band (spec.csv, the F-v chart with
 * the band), the Pareto chart, and design.json in the output folder.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

#include <dampspec/design.h>
#include <dampspec/design_io.h>
#include <dampspec/metric.h>

/* The study's design problem (its words were checked when the study was read). */
static ds_status problem_of(rctx *c, ds_design_problem *p)
{
    const ds_study *s = c->s;
    const ds_study_analyses *a = &s->analyses;
    ds_design_problem_init(p);
    p->vehicle = s->vehicle;
    const ds_study_damper *b = ds_study_find_damper(s, a->design_base);
    if (b == NULL) {
        return ds_error_set(c->err, DS_EINVAL, "base", NAN, "no damper '%s'", a->design_base);
    }
    p->base = b->damper;
    for (size_t i = 0; i < s->n_cases && p->n_loads < DS_DESIGN_MAX_LOADS; i++) {
        int used = a->n_design_loads == 0;
        for (size_t j = 0; j < a->n_design_loads; j++) {
            used |= strcmp(a->design_loads[j], s->cases[i].name) == 0;
        }
        if (!used) {
            continue;
        }
        ds_design_load *l = &p->loads[p->n_loads++];
        snprintf(l->name, sizeof l->name, "%s", s->cases[i].name);
        l->road = s->cases[i].road;
        l->sim = s->cases[i].sim;
    }
    const char *names[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    for (size_t k = 0; k < p->n_loads; k++) {
        names[k] = p->loads[k].name;
        roads[k] = p->loads[k].road;
    }
    ds_metric_context ctx = {&c->model, &p->base, names, roads, p->n_loads, 1, 1};
    ds_status st = DS_OK;
    for (size_t i = 0; st == DS_OK && i < a->n_design_free; i++) {
        st = ds_design_free_parse(a->design_free[i], s->vehicle.kind, &p->free[p->n_free++], c->err);
    }
    for (size_t i = 0; st == DS_OK && i < a->n_design_targets; i++) {
        st = ds_design_target_parse("analyses.design.targets", a->design_targets[i], &ctx, &p->targets[p->n_targets++], c->err);
    }
    static const ds_design_goal goals[4] = {DS_DESIGN_FEASIBLE, DS_DESIGN_MINIMIZE, DS_DESIGN_MAXIMIZE,
                                            DS_DESIGN_PARETO};
    p->goal = goals[a->design_goal & 3];
    for (size_t k = 0; st == DS_OK && k < (p->goal == DS_DESIGN_PARETO ? 2u : p->goal == DS_DESIGN_FEASIBLE ? 0u : 1u);
         k++) {
        st = ds_metric_grammar_parse(a->design_objective[k], &ctx, &p->objective[k], c->err);
    }
    if (a->n_design_spec > 0) {
        p->n_spec = a->n_design_spec;
        memcpy(p->spec_velocities, a->design_spec, a->n_design_spec * sizeof(double));
    }
    p->pareto_points = a->design_points;
    p->seed = a->design_seed;
    p->budget = a->design_budget;
    p->threads = c->opt ? c->opt->threads : 0;
    return st;
}

ds_status rp_design(rctx *c)
{
    ds_design_problem *p = malloc(sizeof *p);
    if (p == NULL) {
        return rp_oom(c, "design");
    }
    ds_design_result *r = NULL;
    ds_status st = problem_of(c, p);
    if (st == DS_OK) {
        st = ds_design_run(p, &r, c->err);
    }
    if (st != DS_OK) {
        free(p);
        return st;
    }
    json_t *j = ds_design_json(p, r);
    if (j != NULL) {
        json_object_set_new(c->root, "design", json_deep_copy(j));
        char path[4300];
        rp_path_of(c, "design.json", path, sizeof path);
        st = ds_json_dump_file(path, j, c->err);
        json_decref(j);
        if (st == DS_OK) {
            rp_note_file(c, "design.json");
        }
    }
    if (st == DS_OK && r->n_spec > 0) {
        char *text = ds_design_spec_csv(p, r);
        char path[4300];
        rp_path_of(c, "spec.csv", path, sizeof path);
        st = text ? ds_atomic_write_text(path, text, c->err) : rp_oom(c, "spec.csv");
        free(text);
        if (st == DS_OK) {
            rp_note_file(c, "spec.csv");
        }
    }
    if (st == DS_OK) {
        char spec[512], read[1024];
        ds_damper_spec_format(&r->best.damper, spec, sizeof spec);
        snprintf(read, sizeof read,
                 "%s The curve was searched on exact simulations (%s, %zu evaluations, seed %lu); every number "
                 "below is the exact simulation of the final curve. spec.csv is what a supplier gets: the "
                 "force at each spec velocity with the band inside which every target still holds on the "
                 "band's corner curves.",
                 r->status == DS_OK ? "A curve meets every target." : "No curve in the box meets every target: "
                                                                       "the closest one is shown.",
                 r->algorithm, r->evaluations, p->seed);
        rp_section(c, "design", "Design: the curve to order and its specification", read);
        ds_strbuf_printf(&c->html, "<p>Curve: <code>");
        rp_html(&c->html, spec);
        ds_strbuf_printf(&c->html, "</code></p>\n<table><tr><th>target</th><th>op</th><th>value</th>"
                                   "<th>achieved</th><th>margin</th><th>binding at the optimum</th></tr>\n");
        for (size_t i = 0; i < p->n_targets; i++) {
            char a1[40], a2[40], a3[40];
            ds_strbuf_printf(&c->html, "<tr><td>");
            rp_html(&c->html, p->targets[i].metric.name);
            ds_strbuf_printf(&c->html, "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>\n",
                             ds_design_op_text(p->targets[i].op) [0] == '<' ? "&lt;=" :
                             ds_design_op_text(p->targets[i].op)[0] == '>' ? "&gt;=" : "=",
                             rp_cell(p->targets[i].value, a1), rp_cell(r->best.target_value[i], a2),
                             rp_cell(r->best.margin[i], a3), r->binding[i] ? "yes" : "no");
        }
        ds_strbuf_printf(&c->html, "</table>\n");
        if (r->n_spec > 0) {
            ds_strbuf_printf(&c->html,
                             "<p>Band about the nominal: rebound -%.3g/+%.3g %%, compression -%.3g/+%.3g %%; "
                             "corner curves %s. Each side stops where the next wider one breaks a target: "
                             "rebound softer <code>",
                             100.0 * r->band[0], 100.0 * r->band[1], 100.0 * r->band[2], 100.0 * r->band[3],
                             r->corners_ok ? "meet every target (exact simulation)" : "do NOT all meet the targets");
            rp_html(&c->html, ds_design_band_limit_text(p, r, 0));
            ds_strbuf_printf(&c->html, "</code>, harder <code>");
            rp_html(&c->html, ds_design_band_limit_text(p, r, 1));
            ds_strbuf_printf(&c->html, "</code>; compression softer <code>");
            rp_html(&c->html, ds_design_band_limit_text(p, r, 2));
            ds_strbuf_printf(&c->html, "</code>, harder <code>");
            rp_html(&c->html, ds_design_band_limit_text(p, r, 3));
            ds_strbuf_printf(&c->html, "</code>.");
            if (r->nominal_scale[0] != 1.0 || r->nominal_scale[1] != 1.0) {
                char os[512];
                ds_damper_spec_format(&r->optimum.damper, os, sizeof os);
                ds_strbuf_printf(&c->html,
                                 " The nominal is the search's optimum (<code>");
                rp_html(&c->html, os);
                ds_strbuf_printf(&c->html,
                                 "</code>, where a target binds) moved into the band: rebound forces x%.4g, "
                                 "compression x%.4g",
                                 r->nominal_scale[0], r->nominal_scale[1]);
                if (isfinite(r->objective_loss)) {
                    ds_strbuf_printf(&c->html, ", objective %+.3g %% against the optimum (at most +%.3g %%)",
                                     100.0 * r->objective_loss, 100.0 * DS_DESIGN_ROBUST_LOSS);
                }
                ds_strbuf_printf(&c->html, ".");
            }
            ds_strbuf_printf(&c->html, "</p>\n");
        }
        ds_strbuf_printf(&c->html, "<table><tr><th>v [m/s]</th><th>rebound F [N]</th><th>min</th>"
                                   "<th>max</th><th>compression F [N]</th><th>min</th><th>max</th></tr>\n");
        for (size_t i = 0; i < r->n_spec; i++) {
            const ds_design_spec_row *s = &r->spec[i];
            char b[7][40];
            ds_strbuf_printf(&c->html, "<tr><td>%s%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                                       "<td>%s</td></tr>\n",
                             rp_cell(s->velocity, b[0]), s->is_knee ? " (knee)" : "", rp_cell(s->rebound, b[1]),
                             rp_cell(s->rebound_min, b[2]), rp_cell(s->rebound_max, b[3]),
                             rp_cell(s->compression, b[4]), rp_cell(s->compression_min, b[5]),
                             rp_cell(s->compression_max, b[6]));
        }
        ds_strbuf_printf(&c->html, "</table>\n");
    }
    if (st == DS_OK && r->n_spec > 0) {
        char path[4300];
        rp_path_of(c, "design_spec.png", path, sizeof path);
        st = ds_design_plot_band(r, path, DS_PLOT_PNG, c->err);
        if (st == DS_OK) {
            st = rp_embed_png(c, path, "design_spec",
                              "The designed F-v curve, its tolerance band and the spec rows (corner curves simulated "
                              "exactly).");
            rp_note_file(c, "design_spec.png");
        }
    }
    if (st == DS_OK && r->n_pareto > 0) {
        char path[4300];
        rp_path_of(c, "design_pareto.png", path, sizeof path);
        st = ds_design_plot_pareto(p, r, path, DS_PLOT_PNG, c->err);
        if (st == DS_OK) {
            st = rp_embed_png(c, path, "design_pareto", "The Pareto front under the targets (epsilon-constraint).");
            rp_note_file(c, "design_pareto.png");
        }
    }
    if (st == DS_OK) {
        rp_section_end(c);
    }
    free(r);
    free(p);
    return st;
}
