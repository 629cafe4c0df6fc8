/* study_yaml_design.c: the study file's design analysis (base, free parameters, targets, objective,
 * load cases, spec velocities), checked against the model when the study is read.
 * SPDX-License-Identifier: MIT */
#include "study_yaml_impl.h"

/* The design's problem context for checking its words: the study car, the base damper, the load cases. */
static ds_status design_context(const ds_study *s, const ds_study_analyses *a, ds_model *model, const char *names[],
                                ds_road roads[], ds_metric_context *ctx, ds_error *err)
{
    ds_status st = ds_model_build(model, &s->vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    size_t n = 0;
    for (size_t i = 0; i < s->n_cases; i++) {
        int used = a->n_design_loads == 0;
        for (size_t j = 0; j < a->n_design_loads; j++) {
            used |= strcmp(a->design_loads[j], s->cases[i].name) == 0;
        }
        if (used && n < 8) {
            names[n] = s->cases[i].name;
            roads[n++] = s->cases[i].road;
        }
    }
    const ds_study_damper *b = ds_study_find_damper(s, a->design_base);
    ds_metric_context cx = {model, b ? &b->damper : NULL, names, roads, n, 1, 1};
    *ctx = cx;
    return DS_OK;
}

ds_status sy_parse_design(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    static const char *const dk[] = {"base",   "free",       "targets",         "minimize", "maximize", "pareto",
                                     "points", "load_cases", "spec_velocities", "seed",     "budget"};
    ds_study_analyses *a = &s->analyses;
    ds_status st = sy_need_mapping(c, v, "analyses.design");
    if (st == DS_OK) {
        st = sy_check_keys(c, v, "analyses.design", dk, sizeof dk / sizeof dk[0]);
    }
    if (st != DS_OK) {
        return st;
    }
    a->design = 1;
    a->design_points = 10;
    a->design_seed = 1;
    a->design_budget = 600;
    /* base */
    snprintf(a->design_base, sizeof a->design_base, "%s", s->dampers[0].name);
    const yaml_node_t *where = NULL;
    st = sy_get_string(c, v, "analyses.design", "base", 0, a->design_base, sizeof a->design_base, &where);
    if (st == DS_OK && ds_study_find_damper(s, a->design_base) == NULL) {
        return sy_fail(c, DS_EINVAL, where, "analyses.design.base", NAN, "no damper '%s' in dampers", a->design_base);
    }
    yaml_node_t *x;
    if (st == DS_OK && (x = sy_map_find(c, v, "load_cases")) != NULL) {
        st = sy_get_names(c, x, "analyses.design.load_cases", 8, DS_STUDY_NAME_MAX, "name", &a->design_loads[0][0],
                          &a->n_design_loads);
        for (size_t i = 0; st == DS_OK && i < a->n_design_loads; i++) {
            if (ds_study_find_case(s, a->design_loads[i]) == NULL) {
                st = sy_fail(c, DS_EINVAL, x, "analyses.design.load_cases", NAN, "no load case '%s'",
                             a->design_loads[i]);
            }
        }
    }
    if (st != DS_OK) {
        return st;
    }
    ds_model model;
    const char *names[8];
    ds_road roads[8];
    ds_metric_context ctx;
    ds_error inner;
    ds_error_clear(&inner);
    if (design_context(s, a, &model, names, roads, &ctx, &inner) != DS_OK) {
        return sy_relay(c, v, "analyses.design", inner.code);
    }
    x = sy_map_find(c, v, "free");
    if (x == NULL) {
        return sy_fail(c, DS_EINVAL, v, "analyses.design.free", NAN,
                       "missing required field 'free': a list of NAME=LO:HI (e.g. [cs=500:8000])");
    }
    st =
        sy_get_names(c, x, "analyses.design.free", 10, 64, "parameter range", &a->design_free[0][0], &a->n_design_free);
    for (size_t i = 0; st == DS_OK && i < a->n_design_free; i++) {
        ds_doe_factor f;
        ds_error e;
        ds_error_clear(&e);
        if (ds_design_free_parse(a->design_free[i], s->vehicle.kind, &f, &e) != DS_OK) {
            char item[140];
            snprintf(item, sizeof item, "analyses.design.free[%zu]", i);
            st = sy_fail(c, DS_EINVAL, sy_node_at(c, x->data.sequence.items.start[i]), item, NAN, "%s", e.msg);
        }
    }
    if (st == DS_OK && (x = sy_map_find(c, v, "targets")) != NULL) {
        st = sy_get_names(c, x, "analyses.design.targets", 32, 160, "target", &a->design_targets[0][0],
                          &a->n_design_targets);
        for (size_t i = 0; st == DS_OK && i < a->n_design_targets; i++) {
            ds_design_target t;
            ds_error e;
            ds_error_clear(&e);
            if (ds_design_target_parse("target", a->design_targets[i], &ctx, &t, &e) != DS_OK) {
                char item[140];
                snprintf(item, sizeof item, "analyses.design.targets[%zu]", i);
                st = sy_fail(c, DS_EINVAL, sy_node_at(c, x->data.sequence.items.start[i]), item, NAN, "%s", e.msg);
            }
        }
    }
    static const char *const goals[3] = {"minimize", "maximize", "pareto"};
    for (int g = 0; st == DS_OK && g < 3; g++) {
        if ((x = sy_map_find(c, v, goals[g])) == NULL) {
            continue;
        }
        char path[64];
        snprintf(path, sizeof path, "analyses.design.%s", goals[g]);
        if (a->design_goal != 0) {
            return sy_fail(c, DS_EINVAL, x, path, NAN, "give one objective: minimize, maximize or pareto");
        }
        a->design_goal = g + 1;
        size_t k = 1;
        if (g == 2) {
            st = sy_get_names(c, x, path, 2, sizeof a->design_objective[0], "metric", &a->design_objective[0][0], &k);
            if (st == DS_OK && k != 2) {
                st = sy_fail(c, DS_EINVAL, x, path, NAN, "expected two metrics [M1, M2]");
            }
        } else if (x->type != YAML_SCALAR_NODE || strlen(sy_scalar(x)) >= sizeof a->design_objective[0]) {
            st = sy_fail(c, DS_EINVAL, x, path, NAN, "expected a metric name");
        } else {
            snprintf(a->design_objective[0], sizeof a->design_objective[0], "%s", sy_scalar(x));
        }
        for (size_t i = 0; st == DS_OK && i < k; i++) {
            ds_design_metric m;
            ds_error e;
            ds_error_clear(&e);
            if (ds_metric_grammar_parse(a->design_objective[i], &ctx, &m, &e) != DS_OK) {
                st = sy_fail(c, DS_EINVAL, x, path, NAN, "%s", e.msg);
            }
        }
    }
    if (st == DS_OK && a->n_design_targets == 0 && a->design_goal == 0) {
        st = sy_fail(c, DS_EINVAL, v, "analyses.design.targets", NAN,
                     "a design needs targets ['METRIC OP VALUE', ...] or an objective");
    }
    if (st == DS_OK) {
        st = sy_get_count(c, v, "analyses.design", "points", 2, 64, &a->design_points);
    }
    if (st == DS_OK) {
        st = sy_get_count(c, v, "analyses.design", "budget", 10, 100000000, &a->design_budget);
    }
    if (st == DS_OK) {
        size_t seed = 1;
        st = sy_get_count(c, v, "analyses.design", "seed", 0, 4000000000u, &seed);
        a->design_seed = (unsigned long)seed;
    }
    if (st == DS_OK && (x = sy_map_find(c, v, "spec_velocities")) != NULL) {
        st = sy_get_list(c, x, "analyses.design.spec_velocities", 1, 32, a->design_spec, &a->n_design_spec);
        for (size_t i = 0; st == DS_OK && i < a->n_design_spec; i++) {
            if (!(a->design_spec[i] > 0.0) || (i > 0 && !(a->design_spec[i] > a->design_spec[i - 1]))) {
                st = sy_fail(c, DS_EINVAL, x, "analyses.design.spec_velocities", a->design_spec[i],
                             "= %g m/s: the list must be > 0 and increasing", a->design_spec[i]);
            }
        }
    }
    return st;
}
