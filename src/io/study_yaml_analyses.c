/* study_yaml_analyses.c: the study file's analyses block (modes, frf, step, compare, sweep, doe,
 * match, vary), with load case and damper references checked against the study.
 * SPDX-License-Identifier: MIT */
#include "study_yaml_impl.h"

#include <dampspec/match.h>

/* ---- analyses ------------------------------------------------------------------------------------- */

/* An empty value: `step:` with nothing after it, `~` or `null` (YAML's null, unquoted). */
static int is_null(const yaml_node_t *n)
{
    if (n->type != YAML_SCALAR_NODE || n->data.scalar.style != YAML_PLAIN_SCALAR_STYLE) {
        return 0;
    }
    const char *v = sy_scalar(n);
    return v[0] == '\0' || strcmp(v, "~") == 0 || strcmp(v, "null") == 0 || strcmp(v, "Null") == 0 ||
           strcmp(v, "NULL") == 0;
}

/* `key: true|false` or `key: {options}`; *on set; *opts the mapping or NULL. required names the field an
 * analysis cannot run without (NULL: true/false is enough); an empty value then reports that field as
 * missing, with an example, rather than a type mismatch. */
static ds_status analysis_switch(const pctx *c, const yaml_node_t *n, const char *path, int *on,
                                 const yaml_node_t **opts, const char *required, const char *example)
{
    int mapping_required = required != NULL;
    *opts = NULL;
    if (mapping_required && is_null(n)) {
        char full[128];
        sy_join(full, sizeof full, path, required);
        return sy_fail(c, DS_EINVAL, n, full, NAN, "missing required field '%s' (the value is empty), e.g. %s",
                       required, example);
    }
    if (!mapping_required && is_null(n)) {
        return sy_fail(c, DS_EINVAL, n, path, NAN, "the value is empty: give true, false or a mapping of options");
    }
    if (n->type == YAML_SCALAR_NODE && !mapping_required) {
        if (!sy_parse_bool(sy_scalar(n), on)) {
            return sy_fail(c, DS_EINVAL, n, path, NAN, "'%s' is not true/false nor a mapping of options", sy_scalar(n));
        }
        return DS_OK;
    }
    if (n->type != YAML_MAPPING_NODE) {
        return sy_fail(c, DS_EINVAL, n, path, NAN, "expected a mapping of options%s, got %s",
                       mapping_required ? " (load_case: NAME, ...)" : " or true/false", sy_type_name(n));
    }
    *on = 1;
    *opts = n;
    return DS_OK;
}

/* load_case key naming an existing case of the wanted kind. */
static ds_status get_case_ref(const pctx *c, const yaml_node_t *m, const char *path, const ds_study *s, int kind,
                              char out[DS_STUDY_NAME_MAX])
{
    const yaml_node_t *where = NULL;
    ds_status st = sy_get_string(c, m, path, "load_case", 1, out, DS_STUDY_NAME_MAX, &where);
    if (st != DS_OK) {
        return st;
    }
    char full[128];
    sy_join(full, sizeof full, path, "load_case");
    const ds_study_case *lc = ds_study_find_case(s, out);
    if (lc == NULL) {
        const char *names[DS_STUDY_MAX_CASES];
        for (size_t i = 0; i < s->n_cases; i++) {
            names[i] = s->cases[i].name;
        }
        if (s->n_cases == 0) {
            return sy_fail(c, DS_EINVAL, where, full, NAN, "no load case '%s': the study has no load_cases", out);
        }
        char tail[440];
        sy_hint(tail, sizeof tail, out, names, s->n_cases, "load cases here");
        return sy_fail(c, DS_EINVAL, where, full, NAN, "no load case '%s'%s", out, tail);
    }
    if (kind >= 0 && (int)lc->road.kind != kind) {
        return sy_fail(c, DS_EINVAL, where, full, NAN, "load case '%s' is not a %s", out,
                       kind == DS_ROAD_STEP ? "step" : (kind == DS_ROAD_RANDOM ? "random road (road:)" : "sweep"));
    }
    return DS_OK;
}

static ds_status get_damper_ref(const pctx *c, const yaml_node_t *m, const char *path, const ds_study *s,
                                char out[DS_STUDY_NAME_MAX])
{
    const yaml_node_t *where = NULL;
    snprintf(out, DS_STUDY_NAME_MAX, "%s", s->dampers[0].name);
    ds_status st = sy_get_string(c, m, path, "damper", 0, out, DS_STUDY_NAME_MAX, &where);
    if (st == DS_OK && ds_study_find_damper(s, out) == NULL) {
        const char *names[DS_STUDY_MAX_DAMPERS];
        for (size_t i = 0; i < s->n_dampers; i++) {
            names[i] = s->dampers[i].name;
        }
        char full[128];
        sy_join(full, sizeof full, path, "damper");
        char tail[440];
        sy_hint(tail, sizeof tail, out, names, s->n_dampers, "dampers here");
        return sy_fail(c, DS_EINVAL, where, full, NAN, "no damper '%s'%s", out, tail);
    }
    return st;
}

static ds_status get_levels(const pctx *c, const yaml_node_t *m, const char *path, const char *key, bound b,
                            const char *unit, double out[2])
{
    char full[128];
    sy_join(full, sizeof full, path, key);
    yaml_node_t *v = sy_map_find(c, m, key);
    if (v == NULL) {
        return sy_fail(c, DS_EINVAL, m, full, NAN, "missing required field '%s': [low, high] levels in %s", key, unit);
    }
    size_t k;
    ds_status st = sy_get_list(c, v, full, 2, 2, out, &k);
    if (st != DS_OK) {
        return st;
    }
    for (size_t i = 0; i < 2; i++) {
        if ((b == POSITIVE && !(out[i] > 0)) || (b == NONNEG && !(out[i] >= 0))) {
            char item[140];
            snprintf(item, sizeof item, "%s[%zu]", full, i);
            return sy_fail(c, DS_EINVAL, v, item, out[i], "= %g %s: must be %s", out[i], unit,
                           b == POSITIVE ? "> 0" : ">= 0");
        }
    }
    if (!(out[0] < out[1])) {
        return sy_fail(c, DS_EINVAL, v, full, out[0], "levels [%g, %g] %s: low must be below high", out[0], out[1],
                       unit);
    }
    return DS_OK;
}

ds_status sy_get_count(const pctx *c, const yaml_node_t *m, const char *path, const char *key, size_t lo, size_t hi,
                       size_t *out)
{
    double x;
    int given = 0;
    ds_status st = sy_get_number(c, m, path, key, 0, ANY, "points", &x, &given);
    if (st != DS_OK || !given) {
        return st;
    }
    if (!(x == floor(x) && x >= (double)lo && x <= (double)hi)) {
        char full[128];
        sy_join(full, sizeof full, path, key);
        return sy_fail(c, DS_EINVAL, sy_map_find(c, m, key), full, x, "= %g: must be a whole number from %zu to %zu", x,
                       lo, hi);
    }
    *out = (size_t)x;
    return DS_OK;
}

static const char *param_unit(const char *name)
{
    return strcmp(name, "cs") == 0 ? "N s/m" : ds_vehicle_param_unit(name);
}

/* `compare: {load_case: NAME, dampers: [a, b], response: [metric, ...]}`: the metric names are checked
 * against the model and the load case here (metrics.h), so a bad one is reported with its path. */
static ds_status parse_compare(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    static const char *const ck[] = {"load_case", "dampers", "response"};
    ds_study_analyses *a = &s->analyses;
    const yaml_node_t *o = NULL;
    ds_status st =
        analysis_switch(c, v, "analyses.compare", &a->compare, &o, "load_case", "`compare: {load_case: NAME}`");
    if (st == DS_OK) {
        st = sy_check_keys(c, o, "analyses.compare", ck, 3);
    }
    if (st == DS_OK) {
        st = get_case_ref(c, o, "analyses.compare", s, -1, a->compare_case);
    }
    yaml_node_t *d = st == DS_OK ? sy_map_find(c, o, "dampers") : NULL;
    if (d != NULL) {
        st = sy_get_names(c, d, "analyses.compare.dampers", DS_STUDY_MAX_DAMPERS, DS_STUDY_NAME_MAX, "name",
                          &a->compare_dampers[0][0], &a->n_compare);
        for (size_t i = 0; st == DS_OK && i < a->n_compare; i++) {
            if (ds_study_find_damper(s, a->compare_dampers[i]) == NULL) {
                char item[64];
                snprintf(item, sizeof item, "analyses.compare.dampers[%zu]", i);
                const char *names[DS_STUDY_MAX_DAMPERS];
                for (size_t k = 0; k < s->n_dampers; k++) {
                    names[k] = s->dampers[k].name;
                }
                char tail[440];
                sy_hint(tail, sizeof tail, a->compare_dampers[i], names, s->n_dampers, "dampers here");
                st = sy_fail(c, DS_EINVAL, d, item, NAN, "no damper '%s'%s", a->compare_dampers[i], tail);
            }
        }
    }
    size_t n_compared = a->n_compare ? a->n_compare : s->n_dampers;
    if (st == DS_OK && n_compared < 2) {
        st = sy_fail(c, DS_EINVAL, o, "analyses.compare.dampers", (double)n_compared,
                     "a comparison needs at least 2 dampers, the study gives %zu", n_compared);
    }
    yaml_node_t *r = st == DS_OK ? sy_map_find(c, o, "response") : NULL;
    if (r != NULL) {
        st = sy_get_names(c, r, "analyses.compare.response", DS_STUDY_MAX_RESPONSES, DS_STUDY_METRIC_MAX, "metric",
                          &a->responses[0][0], &a->n_responses);
        ds_model model;
        ds_error e;
        if (st == DS_OK && ds_model_build(&model, &s->vehicle, &e) != DS_OK) {
            st = sy_fail(c, DS_EINVAL, r, "vehicle", NAN, "%s", e.msg);
        }
        const ds_study_case *lc = ds_study_find_case(s, a->compare_case);
        for (size_t i = 0; st == DS_OK && i < a->n_responses; i++) {
            ds_metric m;
            if (ds_metric_parse(a->responses[i], &model, &lc->road, &m, &e) != DS_OK) {
                char item[64];
                snprintf(item, sizeof item, "analyses.compare.response[%zu]", i);
                st = sy_fail(c, DS_EINVAL, sy_node_at(c, r->data.sequence.items.start[i]), item, NAN, "%s", e.msg);
            }
        }
    }
    return st;
}

/* ---- the analyses, one reader each --------------------------------------------------------------- */

/* `freq: [F, ...]` Hz (> 0, the CLI's --freq), an alternative to fmin/fmax/points. */
static ds_status get_freq_list(const pctx *c, const yaml_node_t *o, ds_study_analyses *a)
{
    const yaml_node_t *fl = sy_map_find(c, o, "freq");
    if (fl == NULL) {
        return DS_OK;
    }
    static const char *const grid[] = {"fmin", "fmax", "points"};
    for (size_t k = 0; k < 3; k++) {
        if (sy_map_find(c, o, grid[k]) != NULL) {
            return sy_fail(c, DS_EINVAL, fl, "analyses.frf.freq", NAN,
                           "freq and fmin/fmax/points are alternatives: give one (as the CLI's --freq)");
        }
    }
    ds_status st = sy_get_list(c, fl, "analyses.frf.freq", 1, DS_STUDY_MAX_FREQ, a->frf_freq, &a->n_frf_freq);
    for (size_t i = 0; st == DS_OK && i < a->n_frf_freq; i++) {
        if (!(a->frf_freq[i] > 0.0)) {
            char item[64];
            snprintf(item, sizeof item, "analyses.frf.freq[%zu]", i);
            st = sy_fail(c, DS_EINVAL, fl, item, a->frf_freq[i], "= %g: must be a number > 0 (Hz)", a->frf_freq[i]);
        }
    }
    return st;
}

/* A word of choices[] at key (absent: *out untouched): its index in *out, else the error naming them. */
static ds_status get_choice(const pctx *c, const yaml_node_t *o, const char *path, const char *key,
                            const char *const choices[], size_t n, const char *what, int *out)
{
    char word[32] = "";
    const yaml_node_t *where = NULL;
    ds_status st = sy_get_string(c, o, path, key, 0, word, sizeof word, &where);
    if (st != DS_OK || where == NULL) {
        return st;
    }
    for (size_t k = 0; k < n; k++) {
        if (strcmp(word, choices[k]) == 0) {
            *out = (int)k;
            return DS_OK;
        }
    }
    char full[128], tail[200];
    sy_join(full, sizeof full, path, key);
    sy_hint(tail, sizeof tail, word, choices, n, "accepted");
    return sy_fail(c, DS_EINVAL, where, full, NAN, "'%s' is not %s%s", word, what, tail);
}

/* The Welch options of the sweep analysis, as the CLI's --overlap, --window, --detrend. */
static ds_status get_welch_options(const pctx *c, const yaml_node_t *o, ds_study_analyses *a)
{
    static const char *const windows[] = {"hann", "hamming", "rect"}; /* ds_window_kind order */
    static const char *const detrends[] = {"none", "mean", "linear"}; /* ds_detrend_kind order */
    ds_status st = get_choice(c, o, "analyses.sweep", "window", windows, 3, "a window", &a->sweep_window);
    if (st == DS_OK) {
        st = get_choice(c, o, "analyses.sweep", "detrend", detrends, 3, "a detrending", &a->sweep_detrend);
    }
    int given = 0;
    if (st == DS_OK) {
        st = sy_get_number(c, o, "analyses.sweep", "overlap", 0, NONNEG, "", &a->sweep_overlap, &given);
    }
    if (st == DS_OK && given && !(a->sweep_overlap < 1.0)) {
        st = sy_fail(c, DS_EINVAL, sy_map_find(c, o, "overlap"), "analyses.sweep.overlap", a->sweep_overlap,
                     "= %g: must be a fraction from 0 to below 1", a->sweep_overlap);
    }
    return st;
}

/* `new-ms: M` or a list of masses [kg] (the CLI's --new-ms): the mass ratios M / the study car's sprung
 * mass (half cars: the body mass); refused beside mass-ratio. */
static ds_status get_new_masses(const pctx *c, const yaml_node_t *o, const ds_study *s, ds_study_analyses *a)
{
    const yaml_node_t *r = sy_map_find(c, o, "new-ms");
    if (r == NULL) {
        return DS_OK;
    }
    if (sy_map_find(c, o, "mass-ratio") != NULL) {
        return sy_fail(c, DS_EINVAL, r, "analyses.match.new-ms", NAN,
                       "new-ms and mass-ratio are alternatives: give one (as the CLI's --new-ms, --mass-ratio)");
    }
    ds_status st;
    if (r->type == YAML_SCALAR_NODE) {
        a->n_ratios = 1;
        st = sy_node_number(c, r, "analyses.match.new-ms", &a->ratios[0]);
    } else {
        st = sy_get_list(c, r, "analyses.match.new-ms", 1, DS_STUDY_MAX_RATIOS, a->ratios, &a->n_ratios);
    }
    double m0 = NAN;
    ds_vehicle_get(&s->vehicle, ds_match_mass_name(s->vehicle.kind), &m0, NULL);
    for (size_t i = 0; st == DS_OK && i < a->n_ratios; i++) {
        if (!(a->ratios[i] > 0)) {
            char item[64];
            snprintf(item, sizeof item, "analyses.match.new-ms[%zu]", i);
            st = sy_fail(c, DS_EINVAL, r, item, a->ratios[i], "= %g: must be a number > 0 (kg)", a->ratios[i]);
        }
        a->ratios[i] /= m0;
    }
    return st;
}

/* `modes: true|false` (no options). */
static ds_status parse_modes(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    st = analysis_switch(c, v, "analyses.modes", &a->modes, &o, NULL, NULL);
    if (st == DS_OK && o != NULL) {
        st = sy_check_keys(c, o, "analyses.modes", NULL, 0);
    }
    return st;
}

/* `frf: true | {fmin, fmax, points, freq, phase}`: the grid, or the CLI's --freq list. */
static ds_status parse_frf(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    static const char *const fk[] = {"fmin", "fmax", "points", "phase", "freq"};
    st = analysis_switch(c, v, "analyses.frf", &a->frf, &o, NULL, NULL);
    if (st == DS_OK && o != NULL) {
        st = sy_check_keys(c, o, "analyses.frf", fk, 5);
        char phase[16] = "in";
        const yaml_node_t *where = NULL;
        if (st == DS_OK) {
            st = sy_get_string(c, o, "analyses.frf", "phase", 0, phase, sizeof phase, &where);
        }
        if (st == DS_OK) {
            if (strcmp(phase, "in") == 0 || strcmp(phase, "anti") == 0) {
                a->frf_anti = strcmp(phase, "anti") == 0;
            } else {
                st = sy_fail(c, DS_EINVAL, where, "analyses.frf.phase", NAN, "'%s' is not a phase (accepted: in, anti)",
                             phase);
            }
        }
        if (st == DS_OK) {
            st = sy_get_number(c, o, "analyses.frf", "fmin", 0, POSITIVE, "Hz", &a->frf_fmin_hz, NULL);
        }
        if (st == DS_OK) {
            st = sy_get_number(c, o, "analyses.frf", "fmax", 0, POSITIVE, "Hz", &a->frf_fmax_hz, NULL);
        }
        if (st == DS_OK) {
            st = sy_get_count(c, o, "analyses.frf", "points", 2, 100000, &a->frf_points);
        }
        if (st == DS_OK) {
            st = get_freq_list(c, o, a);
        }
        if (st == DS_OK && !(a->frf_fmin_hz < a->frf_fmax_hz)) {
            st = sy_fail(c, DS_EINVAL, o, "analyses.frf.fmax", a->frf_fmax_hz, "= %g Hz: must be above fmin = %g Hz",
                         a->frf_fmax_hz, a->frf_fmin_hz);
        }
    }
    return st;
}

/* `step: {load_case: NAME}` naming a step load case. */
static ds_status parse_step(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    static const char *const sk[] = {"load_case"};
    st = analysis_switch(c, v, "analyses.step", &a->step, &o, "load_case",
                         "`step: {load_case: NAME}` naming a step load case");
    if (st == DS_OK) {
        st = sy_check_keys(c, o, "analyses.step", sk, 1);
    }
    if (st == DS_OK) {
        st = get_case_ref(c, o, "analyses.step", s, DS_ROAD_STEP, a->step_case);
    }
    return st;
}

/* `ride: {load_case}`: every damper on a random-road (`road:`) load case. */
static ds_status parse_ride(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    const yaml_node_t *o = NULL;
    static const char *const rk[] = {"load_case"};
    ds_status st = analysis_switch(c, v, "analyses.ride", &a->ride, &o, "load_case",
                                   "`ride: {load_case: NAME}` naming a `road:` load case");
    if (st == DS_OK) {
        st = sy_check_keys(c, o, "analyses.ride", rk, 1);
    }
    if (st == DS_OK) {
        st = get_case_ref(c, o, "analyses.ride", s, DS_ROAD_RANDOM, a->ride_case);
    }
    return st;
}

/* `sweep: {load_case, bands, estimator, nfft, overlap, window, detrend}` as the CLI's sweep options. */
static ds_status parse_sweep(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    static const char *const wk[] = {"load_case", "bands", "estimator", "nfft", "overlap", "window", "detrend"};
    st = analysis_switch(c, v, "analyses.sweep", &a->sweep, &o, "load_case",
                         "`sweep: {load_case: NAME}` naming a sweep load case");
    if (st == DS_OK) {
        st = sy_check_keys(c, o, "analyses.sweep", wk, sizeof wk / sizeof wk[0]);
    }
    char est[16] = "sweep";
    const yaml_node_t *where = NULL;
    if (st == DS_OK) {
        st = sy_get_string(c, o, "analyses.sweep", "estimator", 0, est, sizeof est, &where);
    }
    if (st == DS_OK) {
        if (strcmp(est, "sweep") == 0 || strcmp(est, "welch") == 0) {
            a->sweep_welch = strcmp(est, "welch") == 0;
        } else {
            st = sy_fail(c, DS_EINVAL, where, "analyses.sweep.estimator", NAN,
                         "'%s' is not an estimator (accepted: sweep, welch)", est);
        }
    }
    if (st == DS_OK) {
        st = sy_get_count(c, o, "analyses.sweep", "nfft", 2, (size_t)1 << 26, &a->sweep_nfft);
    }
    if (st == DS_OK) {
        st = get_welch_options(c, o, a);
    }
    if (st == DS_OK && a->sweep_nfft != 0 && (a->sweep_nfft & (a->sweep_nfft - 1)) != 0) {
        st = sy_fail(c, DS_EINVAL, sy_map_find(c, o, "nfft"), "analyses.sweep.nfft", (double)a->sweep_nfft,
                     "= %zu: must be a power of two", a->sweep_nfft);
    }
    if (st == DS_OK) {
        st = get_case_ref(c, o, "analyses.sweep", s, DS_ROAD_SWEEP, a->sweep_case);
    }
    yaml_node_t *b = o != NULL ? sy_map_find(c, o, "bands") : NULL;
    if (st == DS_OK && b != NULL) {
        size_t k = 0;
        st = sy_get_list(c, b, "analyses.sweep.bands", 2, DS_STUDY_MAX_BANDS + 1, a->bands, &k);
        for (size_t i = 0; st == DS_OK && i < k; i++) {
            if (!(a->bands[i] >= 0) || (i > 0 && !(a->bands[i] > a->bands[i - 1]))) {
                char item[64];
                snprintf(item, sizeof item, "analyses.sweep.bands[%zu]", i);
                st = sy_fail(c, DS_EINVAL, b, item, a->bands[i],
                             "= %g Hz: band edges must be >= 0 and strictly increasing", a->bands[i]);
            }
        }
        a->n_bands = k - 1;
    }
    return st;
}

/* `doe: {load_case, ls, hs, knee, center}`: the 2^3 knee-curve factorial. */
static ds_status parse_doe(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    static const char *const dk[] = {"load_case", "ls", "hs", "knee", "center"};
    st = analysis_switch(c, v, "analyses.doe", &a->doe, &o, "load_case",
                         "`doe: {load_case: NAME, ls: [LO, HI], hs: [LO, HI], knee: [LO, HI]}`");
    if (st == DS_OK) {
        st = sy_check_keys(c, o, "analyses.doe", dk, 5);
    }
    if (st == DS_OK) {
        st = sy_get_bool(c, o, "analyses.doe", "center", &a->doe_center);
    }
    if (st == DS_OK) {
        st = get_case_ref(c, o, "analyses.doe", s, -1, a->doe_case);
    }
    if (st == DS_OK) {
        st = get_levels(c, o, "analyses.doe", "ls", NONNEG, "N s/m", a->doe_ls);
    }
    if (st == DS_OK) {
        st = get_levels(c, o, "analyses.doe", "hs", NONNEG, "N s/m", a->doe_hs);
    }
    if (st == DS_OK) {
        st = get_levels(c, o, "analyses.doe", "knee", POSITIVE, "m/s", a->doe_knee);
    }
    return st;
}

/* `match: {damper, mass-ratio | new-ms, method}` as the CLI's match options. */
static ds_status parse_match(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    static const char *const mk[] = {"damper", "mass-ratio", "method", "new-ms"};
    st = analysis_switch(c, v, "analyses.match", &a->match, &o, NULL, NULL);
    if (st == DS_OK && o != NULL) {
        st = sy_check_keys(c, o, "analyses.match", mk, 4);
    }
    if (st == DS_OK && a->match) {
        st = o ? get_damper_ref(c, o, "analyses.match", s, a->match_damper) : DS_OK;
        if (o == NULL) {
            snprintf(a->match_damper, sizeof a->match_damper, "%s", s->dampers[0].name);
        }
    }
    char method[16] = "2dof";
    const yaml_node_t *where = NULL;
    if (st == DS_OK && o != NULL) {
        st = sy_get_string(c, o, "analyses.match", "method", 0, method, sizeof method, &where);
    }
    if (st == DS_OK) {
        if (strcmp(method, "1dof") == 0 || strcmp(method, "2dof") == 0) {
            a->match_1dof = strcmp(method, "1dof") == 0;
        } else {
            st = sy_fail(c, DS_EINVAL, where, "analyses.match.method", NAN,
                         "'%s' is not a matching method (accepted: 1dof, 2dof)", method);
        }
    }
    /* `mass-ratio: R` or a list of ratios, as the CLI's --mass-ratio. */
    yaml_node_t *r = o != NULL ? sy_map_find(c, o, "mass-ratio") : NULL;
    if (st == DS_OK && r != NULL) {
        if (r->type == YAML_SCALAR_NODE) {
            a->n_ratios = 1;
            st = sy_node_number(c, r, "analyses.match.mass-ratio", &a->ratios[0]);
        } else {
            st = sy_get_list(c, r, "analyses.match.mass-ratio", 1, DS_STUDY_MAX_RATIOS, a->ratios, &a->n_ratios);
        }
        for (size_t i = 0; st == DS_OK && i < a->n_ratios; i++) {
            if (!(a->ratios[i] > 0)) {
                char item[64];
                snprintf(item, sizeof item, "analyses.match.mass-ratio[%zu]", i);
                st = sy_fail(c, DS_EINVAL, r, item, a->ratios[i], "= %g: a mass ratio must be > 0", a->ratios[i]);
            }
        }
    }
    if (st == DS_OK && o != NULL) {
        st = get_new_masses(c, o, s, a);
    }
    return st;
}

/* `vary: {param, from, to, points, damper, spacing, keep-body}` as the CLI's vary options. */
static ds_status parse_vary(const pctx *c, const yaml_node_t *v, ds_study *s)
{
    ds_study_analyses *a = &s->analyses;
    ds_status st = DS_OK;
    const yaml_node_t *o = NULL;
    static const char *const vk[] = {"param", "from", "to", "points", "damper", "spacing", "keep-body"};
    st = analysis_switch(c, v, "analyses.vary", &a->vary, &o, "param", "`vary: {param: ms, from: 300, to: 600}`");
    if (st == DS_OK) {
        st = sy_check_keys(c, o, "analyses.vary", vk, 7);
    }
    const yaml_node_t *where = NULL;
    char ptext[96] = "";
    if (st == DS_OK) {
        st = sy_get_string(c, o, "analyses.vary", "param", 1, ptext, sizeof ptext, &where);
    }
    /* `param: ms=300:600:13` is the CLI's --param; then from/to/points must not be given too. */
    int inline_range = strchr(ptext, '=') != NULL;
    if (st == DS_OK && inline_range) {
        ds_vary_spec vs;
        ds_error e;
        memset(&vs, 0, sizeof vs);
        if (sy_map_find(c, o, "from") || sy_map_find(c, o, "to") || sy_map_find(c, o, "points")) {
            st = sy_fail(c, DS_EINVAL, where, "analyses.vary.param", NAN,
                         "give the range either in param (NAME=FROM:TO[:POINTS]) or as from/to/points, not both");
        } else if (ds_vary_parse(ptext, &vs, &e) != DS_OK) {
            st = sy_fail(c, DS_EINVAL, where, "analyses.vary.param", NAN, "%s", e.msg);
        } else {
            snprintf(a->vary_param, sizeof a->vary_param, "%s", vs.param);
            a->vary_from = vs.from;
            a->vary_to = vs.to;
            a->vary_points = vs.points;
        }
    } else if (st == DS_OK && strlen(ptext) >= sizeof a->vary_param) {
        st =
            sy_fail(c, DS_EINVAL, where, "analyses.vary.param", NAN,
                    "'%s' is longer than any parameter name (at most %zu characters)", ptext, sizeof a->vary_param - 1);
    } else if (st == DS_OK) {
        memcpy(a->vary_param, ptext, strlen(ptext) + 1);
    }
    if (st == DS_OK) {
        st = sy_get_bool(c, o, "analyses.vary", "keep-body", &a->vary_keep_body);
    }
    char spacing[16] = "linear";
    const yaml_node_t *sw = NULL;
    if (st == DS_OK) {
        st = sy_get_string(c, o, "analyses.vary", "spacing", 0, spacing, sizeof spacing, &sw);
    }
    if (st == DS_OK) {
        if (strcmp(spacing, "linear") == 0 || strcmp(spacing, "log") == 0) {
            a->vary_log = strcmp(spacing, "log") == 0;
        } else {
            st = sy_fail(c, DS_EINVAL, sw, "analyses.vary.spacing", NAN,
                         "'%s' is not a spacing (accepted: linear, log)", spacing);
        }
    }
    if (st == DS_OK) {
        const char *names[66];
        size_t np = ds_vehicle_param_names(s->vehicle.kind, names, 64);
        np = np < 64 ? np : 64; /* the model's count, not what fits */
        names[np++] = "cs";     /* the linear damping at every mount (vary.h) */
        names[np++] = "ratio";  /* sprung mass / the study car's, as the CLI's --param ratio=... */
        int known = 0;
        for (size_t i = 0; i < np; i++) {
            known |= strcmp(names[i], a->vary_param) == 0;
        }
        if (!known) {
            char tail[440];
            sy_hint(tail, sizeof tail, a->vary_param, names, np, "accepted");
            st = sy_fail(c, DS_EINVAL, where, "analyses.vary.param", NAN, "'%s' is not a parameter of %s%s",
                         a->vary_param, ds_model_kind_name(s->vehicle.kind), tail);
        }
    }
    if (st == DS_OK && !inline_range) {
        st = sy_get_number(c, o, "analyses.vary", "from", 1, POSITIVE, param_unit(a->vary_param), &a->vary_from, NULL);
    }
    if (st == DS_OK && !inline_range) {
        st = sy_get_number(c, o, "analyses.vary", "to", 1, POSITIVE, param_unit(a->vary_param), &a->vary_to, NULL);
    }
    if (st == DS_OK && !(a->vary_from < a->vary_to)) {
        st = sy_fail(c, DS_EINVAL, sy_map_find(c, o, "to"), "analyses.vary.to", a->vary_to,
                     "= %g: must be above from = %g", a->vary_to, a->vary_from);
    }
    if (st == DS_OK && !inline_range) {
        st = sy_get_count(c, o, "analyses.vary", "points", 2, 10000, &a->vary_points);
    }
    if (st == DS_OK) {
        st = get_damper_ref(c, o, "analyses.vary", s, a->vary_damper);
    }
    return st;
}

ds_status sy_parse_analyses(const pctx *c, const yaml_node_t *n, ds_study *s)
{
    /* Each analysis key and its reader, in the order they run. */
    static const struct {
        const char *key;
        ds_status (*parse)(const pctx *c, const yaml_node_t *v, ds_study *s);
    } parts[] = {{"modes", parse_modes},      {"frf", parse_frf},  {"step", parse_step},   {"sweep", parse_sweep},
                 {"compare", parse_compare},  {"doe", parse_doe},  {"match", parse_match}, {"vary", parse_vary},
                 {"design", sy_parse_design}, {"ride", parse_ride}};
    const char *keys[sizeof parts / sizeof parts[0]];
    for (size_t k = 0; k < sizeof parts / sizeof parts[0]; k++) {
        keys[k] = parts[k].key;
    }
    ds_status st = sy_need_mapping(c, n, "analyses");
    if (st == DS_OK) {
        st = sy_check_keys(c, n, "analyses", keys, sizeof keys / sizeof keys[0]);
    }
    for (size_t k = 0; k < sizeof parts / sizeof parts[0] && st == DS_OK; k++) {
        const yaml_node_t *v = sy_map_find(c, n, parts[k].key);
        if (v != NULL) {
            st = parts[k].parse(c, v, s);
        }
    }
    return st;
}
