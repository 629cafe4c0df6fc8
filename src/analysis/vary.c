/* vary.c: parameter studies (thesis Figs. 4.4, 4.5; see include/dampspec/vary.h): modes at every point of
 * a range, optionally with the body pole re-matched (match.h), and the values where a pole pair turns
 * real: every grid interval is probed inside, then bisected on the number of oscillatory modes.
 * SPDX-License-Identifier: MIT */
#include <dampspec/vary.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/batch.h>
#include <dampspec/budget.h>
#include <dampspec/match.h>

#define MAX_POINTS 1000000u /* a range of more points is a typo, not a study */
#define BISECT_RELTOL 1e-13 /* stop bisecting when the bracket is this small relative to |at| */
#define BISECT_MAX_ITER 200 /* a bracket halves each step: 200 is far beyond double resolution */
/* Every grid interval is cut into SUBDIVISIONS parts, and a part whose ends differ (count or labels) again,
 * up to SUB_DEPTH levels: a window where a pair is real down to about 1/512 of the grid step is found
 * (quarter2: the body pair is real for c_s in about 5862..5953 N s/m, between the wheel hop turning real
 * and the masses locking together). */
#define SUBDIVISIONS 8
#define SUB_DEPTH 3

static int skip_space(const char **p)
{
    while (**p == ' ' || **p == '\t') {
        (*p)++;
    }
    return **p;
}

/* A finite C-locale number at *p; advances *p. 0 ok, -1 none. */
static int read_number(const char **p, double *out)
{
    skip_space(p);
    char *end = NULL;
    errno = 0;
    double x = strtod(*p, &end);
    if (end == *p || errno == ERANGE || !isfinite(x)) {
        return -1;
    }
    *p = end;
    skip_space(p);
    *out = x;
    return 0;
}

ds_status ds_vary_parse(const char *text, ds_vary_spec *spec, ds_error *err)
{
    if (text == NULL) {
        return ds_error_set(err, DS_EPARSE, "param", NAN, "no range given: expected NAME=FROM:TO[:POINTS]");
    }
    const char *eq = strchr(text, '=');
    const char *p = text;
    skip_space(&p);
    size_t len = eq != NULL ? (size_t)(eq - p) : 0;
    while (len > 0 && (p[len - 1] == ' ' || p[len - 1] == '\t')) {
        len--;
    }
    if (eq == NULL || len == 0) {
        return ds_error_set(err, DS_EPARSE, "param", NAN, "'%s': expected NAME=FROM:TO[:POINTS], e.g. cs=500:8000:41",
                            text);
    }
    ds_vary_spec s = *spec;
    if (len >= sizeof s.param) {
        return ds_error_set(err, DS_EINVAL, "param", NAN, "parameter name '%.*s' is too long (at most %zu characters)",
                            (int)len, p, sizeof s.param - 1);
    }
    memcpy(s.param, p, len);
    s.param[len] = '\0';
    p = eq + 1;
    double from = 0.0, to = 0.0;
    if (read_number(&p, &from) != 0 || *p != ':') {
        return ds_error_set(err, DS_EPARSE, "param", NAN, "'%s': FROM is not a finite number (NAME=FROM:TO[:POINTS])",
                            text);
    }
    p++;
    if (read_number(&p, &to) != 0 || (*p != ':' && *p != '\0')) {
        return ds_error_set(err, DS_EPARSE, "param", NAN, "'%s': TO is not a finite number (NAME=FROM:TO[:POINTS])",
                            text);
    }
    size_t points = DS_VARY_DEFAULT_POINTS;
    if (*p == ':') {
        p++;
        double x = 0.0;
        if (read_number(&p, &x) != 0 || *p != '\0') {
            return ds_error_set(err, DS_EPARSE, "param", NAN, "'%s': POINTS is not a number (NAME=FROM:TO[:POINTS])",
                                text);
        }
        if (x != floor(x) || x < 2.0 || x > (double)MAX_POINTS) {
            return ds_error_set(err, DS_EINVAL, "points", x, "%s: POINTS = %g: must be a whole number in 2..%u",
                                s.param, x, MAX_POINTS);
        }
        points = (size_t)x;
    }
    if (!(from < to)) {
        return ds_error_set(err, DS_EINVAL, s.param, from, "%s range %g:%g: FROM must be < TO", s.param, from, to);
    }
    s.from = from;
    s.to = to;
    s.points = points;
    *spec = s;
    return DS_OK;
}

double ds_vary_value(const ds_vary_spec *spec, size_t i)
{
    if (i + 1 >= spec->points) {
        return spec->to; /* the end point exactly, not from + (to - from) rounded */
    }
    double u = (double)i / (double)(spec->points - 1);
    if (spec->spacing == DS_VARY_LOG) {
        return spec->from * pow(spec->to / spec->from, u);
    }
    return spec->from + (spec->to - spec->from) * u;
}

static int is_spring(const char *name)
{
    return strcmp(name, "ks") == 0 || strcmp(name, "k") == 0 || strcmp(name, "k1") == 0 || strcmp(name, "k2") == 0;
}

/* The context a point is evaluated in. */
typedef struct study {
    const ds_vehicle *v;
    const ds_damper *damper;
    const ds_vary_spec *spec;
    int is_cs;    /* the parameter is the linear damping */
    int is_ratio; /* the parameter is the sprung-mass ratio (ds_match_scale_mass) */
    ds_match_options match;
} study;

static ds_status eval_point(const study *s, double value, ds_vary_point *pt, ds_error *err)
{
    ds_vehicle car = *s->v;
    ds_damper d = *s->damper;
    ds_status st;
    if (s->is_cs) {
        if (!(value >= 0.0)) {
            return ds_error_set(err, DS_EINVAL, "cs", value, "cs = %g N s/m: must be >= 0", value);
        }
        st = ds_damper_linear(&d, value, err);
    } else if (s->is_ratio) {
        st = ds_match_scale_mass(s->v, value, &car, err);
    } else {
        st = ds_vehicle_set(&car, s->spec->param, value, err);
        if (st == DS_OK) {
            st = ds_vehicle_check(&car, err);
        }
    }
    if (st != DS_OK) {
        return st;
    }
    pt->value = value;
    pt->iterations = 0;
    pt->residual = 0.0;
    if (s->spec->keep_body) {
        /* Re-match: the reference is the car as given; this point's car supplies masses and tyre. */
        ds_match_result mr;
        st = ds_match_compute(s->v, s->damper, &car, &s->match, &mr, err);
        if (st == DS_EUNREACHABLE && strcmp(s->spec->param, ds_match_mass_name(car.kind)) != 0) {
            char where[48];
            snprintf(where, sizeof where, "%s = %g", s->spec->param, value);
            ds_error_prefix(err, where);
        }
        if (st != DS_OK) {
            return st;
        }
        pt->vehicle = mr.vehicle;
        pt->c_s = mr.c_new;
        pt->modes = mr.new_modes;
        pt->iterations = mr.iterations;
        pt->residual = mr.residual;
        return DS_OK;
    }
    ds_model model;
    st = ds_model_build(&model, &car, err);
    if (st != DS_OK) {
        return st;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = DS_MAX_MOUNTS; j-- > 0;) {
        dampers[j] = d;
    }
    st = ds_modes_compute(&model, dampers, model.n_mounts, &pt->modes, err);
    if (st != DS_OK) {
        return st;
    }
    pt->vehicle = car;
    pt->c_s = ds_damper_linearised(&d);
    return DS_OK;
}

static size_t count_oscillatory(const ds_modes *m)
{
    size_t n = 0;
    for (size_t i = m->n; i-- > 0;) {
        n += m->mode[i].oscillatory != 0;
    }
    return n;
}

/* The pair about to turn real: on the oscillatory side it is the most damped pair (zeta -> 1). */
static const char *most_damped(const ds_modes *m)
{
    const char *label = NULL;
    double zmax = -1.0;
    for (size_t i = 0; i < m->n; i++) {
        if (m->mode[i].oscillatory && m->mode[i].zeta > zmax) {
            zmax = m->mode[i].zeta;
            label = m->mode[i].label;
        }
    }
    return label;
}

/* Every change of the oscillatory count between lo (count n_lo) and hi (count n_hi): bisect to the first
 * change, record it, continue from there. A pair turning real while another turns complex in the same
 * interval leaves the count unchanged and is missed: a finer grid finds it. */
static ds_status locate(const study *s, const ds_vary_point *p_lo, const ds_vary_point *p_hi, ds_vary_result *out,
                        ds_error *err)
{
    double lo = p_lo->value, hi_end = p_hi->value;
    ds_modes m_lo = p_lo->modes;
    size_t n_lo = count_oscillatory(&m_lo), n_end = count_oscillatory(&p_hi->modes);
    ds_vary_point mid_pt;
    /* Guard against rounding making the count flicker right at a coalescence. */
    for (size_t guard = 0; n_lo != n_end && guard < 2 * DS_VARY_MAX_CROSSINGS; guard++) {
        double hi = hi_end;
        ds_modes m_hi = p_hi->modes;
        size_t n_hi = n_end;
        for (size_t it = 0; it < BISECT_MAX_ITER; it++) {
            if (hi - lo <= BISECT_RELTOL * fmax(fabs(lo), fabs(hi))) {
                break;
            }
            double mid = 0.5 * (lo + hi);
            if (mid <= lo || mid >= hi) {
                break;
            }
            ds_status st = eval_point(s, mid, &mid_pt, err);
            if (st != DS_OK) {
                return st;
            }
            if (count_oscillatory(&mid_pt.modes) == n_lo) {
                lo = mid;
                m_lo = mid_pt.modes;
            } else {
                hi = mid;
                m_hi = mid_pt.modes;
                n_hi = count_oscillatory(&mid_pt.modes);
            }
        }
        if (out->n_crossings < DS_VARY_MAX_CROSSINGS) {
            ds_vary_crossing *c = &out->crossing[out->n_crossings++];
            c->overdamped_above = n_hi < n_lo;
            c->modes = c->overdamped_above ? m_lo : m_hi;
            c->mode = most_damped(&c->modes);
            c->at = c->overdamped_above ? lo : hi;
        } else {
            out->truncated = 1;
        }
        lo = hi;
        m_lo = m_hi;
        n_lo = n_hi;
    }
    return DS_OK;
}

/* 1 if both have the same oscillatory labels (as a multiset). */
static int same_oscillatory_labels(const ds_modes *a, const ds_modes *b)
{
    if (count_oscillatory(a) != count_oscillatory(b)) {
        return 0;
    }
    for (size_t i = 0; i < a->n; i++) {
        if (!a->mode[i].oscillatory) {
            continue;
        }
        size_t na = 0, nb = 0;
        for (size_t k = 0; k < a->n; k++) {
            na += a->mode[k].oscillatory && strcmp(a->mode[k].label, a->mode[i].label) == 0;
        }
        for (size_t k = 0; k < b->n; k++) {
            nb += b->mode[k].oscillatory && strcmp(b->mode[k].label, a->mode[i].label) == 0;
        }
        if (na != nb) {
            return 0;
        }
    }
    return 1;
}

/* Transitions between neighbouring points. The ends of a grid interval do not tell what happens inside:
 * a pair can turn real and oscillate again, or one pair turn real while another turns complex, and the
 * ends then show the same count (half-roll, cs = 500:20000:8: the bounce pair is real only for cs in
 * about 5872..6003 N s/m, inside a 2786 N s/m step). So every grid interval (depth 0) is looked into at
 * SUBDIVISIONS - 1 interior points; a finer cell is cut again (up to SUB_DEPTH) only where its ends differ
 * in count or in oscillatory labels; a cell that is not cut and whose ends differ in count is bisected. */
static ds_status scan(const study *s, const ds_vary_point *p_lo, const ds_vary_point *p_hi, unsigned depth,
                      ds_vary_result *out, ds_error *err)
{
    int differ = !same_oscillatory_labels(&p_lo->modes, &p_hi->modes);
    if (depth > 0 && (!differ || depth >= SUB_DEPTH)) {
        if (count_oscillatory(&p_lo->modes) != count_oscillatory(&p_hi->modes)) {
            return locate(s, p_lo, p_hi, out, err);
        }
        return DS_OK;
    }
    ds_vary_point sub[SUBDIVISIONS + 1];
    sub[0] = *p_lo;
    sub[SUBDIVISIONS] = *p_hi;
    for (size_t k = 1; k < SUBDIVISIONS; k++) {
        double x = p_lo->value + (p_hi->value - p_lo->value) * (double)k / SUBDIVISIONS;
        ds_status st = eval_point(s, x, &sub[k], err);
        if (st != DS_OK) {
            return st;
        }
    }
    for (size_t k = 0; k < SUBDIVISIONS; k++) {
        ds_status st = scan(s, &sub[k], &sub[k + 1], depth + 1, out, err);
        if (st != DS_OK) {
            return st;
        }
    }
    return DS_OK;
}

/* 1 if the model kind reads parameter name. */
static int model_reads(ds_model_kind kind, const char *name)
{
    const char *names[32];
    size_t n = ds_vehicle_param_names(kind, names, sizeof names / sizeof names[0]);
    for (size_t i = 0; i < n && i < sizeof names / sizeof names[0]; i++) {
        if (strcmp(names[i], name) == 0) {
            return 1;
        }
    }
    return 0;
}

static ds_status unknown_param(const ds_vehicle *v, const char *name, ds_error *err)
{
    const char *names[32];
    size_t n = ds_vehicle_param_names(v->kind, names, sizeof names / sizeof names[0]);
    char list[160] = "cs, ratio";
    size_t used = strlen(list);
    for (size_t i = 0; i < n && i < sizeof names / sizeof names[0]; i++) {
        size_t l = strlen(names[i]);
        if (used + l + 3 >= sizeof list) {
            break;
        }
        memcpy(list + used, ", ", 2);
        memcpy(list + used + 2, names[i], l + 1);
        used += l + 2;
    }
    return ds_error_set(err, DS_EINVAL, "param", NAN, "unknown parameter '%s' for %s: accepted %s", name,
                        ds_model_kind_name(v->kind), list);
}

typedef struct vary_jobs {
    const study *s;
    ds_vary_point *points;
} vary_jobs;

static ds_status vary_job(void *user, size_t i, ds_error *err)
{
    const vary_jobs *j = user;
    return eval_point(j->s, ds_vary_value(j->s->spec, i), &j->points[i], err);
}

ds_status ds_vary_run(const ds_vehicle *v, const ds_damper *damper, const ds_vary_spec *spec, ds_vary_point points[],
                      size_t n_points, ds_vary_result *out, ds_error *err)
{
    if (spec->points < 2) {
        return ds_error_set(err, DS_EINVAL, "points", (double)spec->points, "points = %zu: must be >= 2", spec->points);
    }
    if (n_points != spec->points) {
        return ds_error_set(err, DS_EBADLEN, "points", (double)n_points,
                            "%zu points given for a range of %zu: must be equal", n_points, spec->points);
    }
    if (!isfinite(spec->from) || !isfinite(spec->to) || !(spec->from < spec->to)) {
        return ds_error_set(err, DS_EINVAL, spec->param, spec->from, "%s range %g:%g: FROM must be < TO, both finite",
                            spec->param, spec->from, spec->to);
    }
    if (spec->spacing == DS_VARY_LOG && !(spec->from > 0.0)) {
        return ds_error_set(err, DS_EINVAL, spec->param, spec->from, "%s = %g: log spacing needs FROM > 0", spec->param,
                            spec->from);
    }
    study s;
    s.v = v;
    s.damper = damper;
    s.spec = spec;
    s.is_cs = strcmp(spec->param, "cs") == 0;
    s.is_ratio = strcmp(spec->param, "ratio") == 0;
    ds_match_options_default(&s.match);
    if (!s.is_cs && !s.is_ratio && !model_reads(v->kind, spec->param)) {
        return unknown_param(v, spec->param, err);
    }
    if (spec->keep_body && (s.is_cs || is_spring(spec->param))) {
        return ds_error_set(err, DS_EINVAL, "keep_body", NAN,
                            "--keep-body re-matches spring and damping, so it cannot vary '%s': vary a mass, "
                            "the tyre or the geometry",
                            spec->param);
    }
    ds_status st = ds_vehicle_check(v, err);
    if (st != DS_OK) {
        return st;
    }
    memset(out, 0, sizeof *out);
    /* The grid points are independent: on the shared batch runner (batch.h), each into its own slot; the
     * first failing point in grid order is the one reported. */
    vary_jobs jobs = {&s, points};
    st = ds_batch_run(spec->points, vary_job, &jobs, NULL, NULL, err);
    if (st != DS_OK) {
        return st;
    }
    for (size_t i = 0; i + 1 < spec->points; i++) {
        st = scan(&s, &points[i], &points[i + 1], 0, out, err);
        if (st != DS_OK) {
            return st;
        }
    }
    return DS_OK;
}

double ds_vary_bytes(const ds_vary_spec *spec)
{
    return spec == NULL ? NAN : (double)spec->points * ((double)sizeof(ds_vary_point) + DS_VARY_TEXT_BYTES);
}

ds_status ds_vary_budget(const ds_vary_spec *spec, double max_bytes, ds_error *err)
{
    if (spec == NULL) {
        return ds_error_set(err, DS_EINVAL, "points", NAN, "ds_vary_budget: no study");
    }
    const double bytes = ds_vary_bytes(spec), budget = ds_budget_bytes(max_bytes);
    if (bytes <= budget) {
        return DS_OK;
    }
    return ds_error_set(err, DS_ETOOBIG, "points", (double)spec->points,
                        "%zu points hold %.3g GB, more than the %.3g GB allowed; give fewer points or raise "
                        "--max-memory",
                        spec->points, bytes / 1e9, budget / 1e9);
}
