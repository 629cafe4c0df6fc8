/* design.c: the design problem (defaults, free variables, checks) and the exact evaluation of one design
 * point: the free variables applied to the base car and curve (the DoE's rules, doe.h), every load case
 * simulated with its run metrics (streamed, storing no channel, where they allow: step metrics, record
 * statistics, sweep time RMS), the modes computed for the modal metrics, each target judged.
 * SPDX-License-Identifier: MIT */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <dampspec/batch.h>
#include <dampspec/budget.h>
#include <dampspec/compare.h>
#include <dampspec/equiv.h>

const char *ds_design_op_text(ds_design_op op)
{
    switch (op) {
    case DS_DESIGN_LE: return "<=";
    case DS_DESIGN_GE: return ">=";
    case DS_DESIGN_EQ: return "=";
    }
    return "?";
}

void ds_design_problem_init(ds_design_problem *p)
{
    if (p == NULL) {
        return;
    }
    memset(p, 0, sizeof *p);
    ds_vehicle_default(&p->vehicle, DS_MODEL_QUARTER2);
    ds_damper_linear(&p->base, 2113.62, NULL);
    p->goal = DS_DESIGN_FEASIBLE;
    p->pareto_points = 10;
    static const double v[] = {0.05, 0.1, 0.2, 0.3, 0.5, 1.0};
    p->n_spec = sizeof v / sizeof v[0];
    memcpy(p->spec_velocities, v, sizeof v);
    p->seed = 1;
    p->budget = 600;
    p->band = 1;
}

ds_status ds_design_free_parse(const char *text, ds_model_kind kind, ds_doe_factor *f, ds_error *err)
{
    if (text == NULL || f == NULL) {
        return ds_error_set(err, DS_EINVAL, "free", NAN, "free variable text and output must not be NULL");
    }
    /* "cs" is the linear slope of both directions: the DoE's "ls" (on a base without a knee it stays a
     * straight line). */
    if (strncmp(text, "cs=", 3) == 0) {
        char tmp[128];
        snprintf(tmp, sizeof tmp, "ls=%s", text + 3);
        ds_doe_factor g;
        ds_status st = ds_doe_factor_parse(tmp, kind, &g, err);
        if (st != DS_OK) {
            if (err != NULL) {
                /* name the variable as the user wrote it */
                char *hit = strstr(err->msg, "factor ls");
                if (hit != NULL) {
                    char msg[sizeof err->msg];
                    snprintf(msg, sizeof msg, "%.*sfree variable cs%s", (int)(hit - err->msg), err->msg, hit + 9);
                    snprintf(err->msg, sizeof err->msg, "%s", msg);
                }
                snprintf(err->param, sizeof err->param, "cs");
            }
            return st;
        }
        snprintf(g.name, sizeof g.name, "cs");
        snprintf(g.label, sizeof g.label, "CS");
        *f = g;
        return DS_OK;
    }
    ds_status st = ds_doe_factor_parse(text, kind, f, err);
    if (st != DS_OK && err != NULL && strstr(err->msg, "unknown factor") != NULL) {
        size_t n = strlen(err->msg);
        snprintf(err->msg + n, sizeof err->msg - n, ", cs");
    }
    return st;
}

static int name_ok(const char *s)
{
    return ds_compare_case_name_ok(s);
}

/* The shared memory budget (budget.h) before any evaluation: each thread holds one run's record (a
 * sweep's spectral estimate too) of a load case at a time; fewer threads when they do not all fit, and
 * refused, naming the load case, when one run does not. A sweep whose duration is left to the ring-out
 * is estimated on its sweep time (each run is checked again when it is allocated). */
ds_status ds_design_budget(const ds_design_problem *q, unsigned *threads, ds_error *err)
{
    ds_model model;
    ds_status st = ds_model_build(&model, &q->vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    unsigned nt = q->threads;
    for (size_t l = 0; l < q->n_loads; l++) {
        ds_sim_options o = q->loads[l].sim;
        if (o.duration == DS_METRICS_DURATION_AUTO && q->loads[l].road.kind == DS_ROAD_SWEEP) {
            o.duration = q->loads[l].road.sweep_time;
        }
        char what[DS_DESIGN_NAME_MAX + 32];
        snprintf(what, sizeof what, "design load case %s", q->loads[l].name);
        unsigned fit = 0;
        st = ds_budget_runs(model.kind, &o, q->loads[l].road.kind == DS_ROAD_SWEEP, nt, what, &fit, err);
        if (st != DS_OK) {
            return st;
        }
        nt = fit;
    }
    if (threads != NULL) {
        *threads = nt;
    }
    return DS_OK;
}

ds_status ds_design_check(const ds_design_problem *p, ds_error *err)
{
    if (p == NULL) {
        return ds_error_set(err, DS_EINVAL, "design", NAN, "design problem is NULL");
    }
    if (p->n_free < 1 || p->n_free > DS_DESIGN_MAX_FREE) {
        return ds_error_set(err, DS_EINVAL, "free", (double)p->n_free,
                            "%zu free variables: a design takes 1 to %d (--free NAME=LO:HI)", p->n_free,
                            DS_DESIGN_MAX_FREE);
    }
    ds_status st = ds_doe_factors_check(p->free, p->n_free, err);
    if (st != DS_OK) {
        return st;
    }
    if (p->n_loads > DS_DESIGN_MAX_LOADS || p->n_targets > DS_DESIGN_MAX_TARGETS) {
        return ds_error_set(err, DS_EINVAL, p->n_loads > DS_DESIGN_MAX_LOADS ? "load" : "target", NAN,
                            "at most %d load cases and %d targets", DS_DESIGN_MAX_LOADS, DS_DESIGN_MAX_TARGETS);
    }
    for (size_t i = 0; i < p->n_loads; i++) {
        if (!name_ok(p->loads[i].name)) {
            return ds_error_set(err, DS_EINVAL, "load", NAN, "load case name '%s': accepted letters, digits, _ and -",
                                p->loads[i].name);
        }
        for (size_t j = 0; j < i; j++) {
            if (strcmp(p->loads[i].name, p->loads[j].name) == 0) {
                return ds_error_set(err, DS_EINVAL, "load", NAN, "load case '%s' is given twice", p->loads[i].name);
            }
        }
    }
    const size_t n_obj = p->goal == DS_DESIGN_PARETO ? 2 : p->goal == DS_DESIGN_FEASIBLE ? 0 : 1;
    if (p->n_targets == 0 && n_obj == 0) {
        return ds_error_set(err, DS_EINVAL, "target", NAN,
                            "a design needs a target (--target 'METRIC OP VALUE') or an objective");
    }
    for (size_t i = 0; i < p->n_targets + n_obj; i++) {
        const ds_design_metric *m = i < p->n_targets ? &p->targets[i].metric : &p->objective[i - p->n_targets];
        if (m->kind != DS_DMETRIC_MODAL && m->load >= p->n_loads) {
            return ds_error_set(err, DS_EINVAL, "metric", NAN, "metric %s: load case %zu does not exist", m->name,
                                m->load);
        }
        if (m->kind == DS_DMETRIC_EQUIV && p->loads[m->load].road.kind != DS_ROAD_SWEEP) {
            return ds_error_set(err, DS_EINVAL, "metric", NAN, "metric %s needs a sweep load case", m->name);
        }
        if (m->kind == DS_DMETRIC_RIDE) {
            return ds_error_set(err, DS_EINVAL, "metric", NAN, "metric %s cannot be evaluated in this build",
                                m->name);
        }
    }
    for (size_t i = 0; i < p->n_targets; i++) {
        const ds_design_target *t = &p->targets[i];
        if (!isfinite(t->value)) {
            return ds_error_set(err, DS_EINVAL, "target", t->value, "target %s: value must be finite",
                                t->metric.name);
        }
        if (t->op == DS_DESIGN_EQ && !(t->tol_rel > 0.0 && t->tol_rel < 1.0)) {
            return ds_error_set(err, DS_EINVAL, "target", t->tol_rel,
                                "target %s = %g: tolerance %g must be > 0 and < 1 (relative)", t->metric.name,
                                t->value, t->tol_rel);
        }
        if (t->op == DS_DESIGN_EQ && t->value == 0.0) {
            return ds_error_set(err, DS_EINVAL, "target", t->value,
                                "target %s = 0: a relative tolerance needs a non-zero value; use <= and >=",
                                t->metric.name);
        }
    }
    if (p->n_spec < 1 || p->n_spec > DS_DESIGN_MAX_SPEC) {
        return ds_error_set(err, DS_EINVAL, "spec-velocities", (double)p->n_spec, "1 to %d spec velocities",
                            DS_DESIGN_MAX_SPEC);
    }
    for (size_t i = 0; i < p->n_spec; i++) {
        double v = p->spec_velocities[i];
        if (!(v > 0.0) || !isfinite(v) || (i > 0 && !(v > p->spec_velocities[i - 1]))) {
            return ds_error_set(err, DS_EINVAL, "spec-velocities", v,
                                "spec velocity %g m/s: the list must be finite, > 0 and increasing", v);
        }
    }
    if (p->goal == DS_DESIGN_PARETO && (p->pareto_points < 2 || p->pareto_points > DS_DESIGN_MAX_PARETO)) {
        return ds_error_set(err, DS_EINVAL, "points", (double)p->pareto_points, "--points %zu: accepted 2 to %d",
                            p->pareto_points, DS_DESIGN_MAX_PARETO);
    }
    if (p->budget < 10) {
        return ds_error_set(err, DS_EINVAL, "budget", (double)p->budget, "--budget %zu: accepted >= 10 evaluations",
                            p->budget);
    }
    return ds_design_budget(p, NULL, err); /* the memory budget too, before any output folder is made */
}

/* ---------------------------------------------------------------- evaluation */

static ds_status evaluate_with(const ds_design_problem *p, const ds_vehicle *veh, const ds_damper *d,
                               ds_design_point *out, ds_error *err)
{
    ds_model model;
    ds_status st = ds_model_build(&model, veh, err);
    if (st != DS_OK) {
        return st;
    }
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        dampers[j] = *d;
    }
    const size_t n_obj = p->goal == DS_DESIGN_PARETO ? 2 : p->goal == DS_DESIGN_FEASIBLE ? 0 : 1;
    const size_t n_all = p->n_targets + n_obj;
    double value[DS_DESIGN_MAX_TARGETS + 2];
    for (size_t i = 0; i < n_all; i++) {
        value[i] = NAN;
    }
    /* Run metrics, one simulation per load case that has any. */
    for (size_t l = 0; l < p->n_loads; l++) {
        ds_metric ms[DS_DESIGN_MAX_TARGETS + 2];
        size_t idx[DS_DESIGN_MAX_TARGETS + 2];
        size_t n = 0;
        for (size_t i = 0; i < n_all; i++) {
            const ds_design_metric *m = i < p->n_targets ? &p->targets[i].metric : &p->objective[i - p->n_targets];
            if (m->kind == DS_DMETRIC_RUN && m->load == l) {
                ms[n] = m->run;
                idx[n++] = i;
            }
        }
        if (n == 0) {
            continue;
        }
        double v[DS_DESIGN_MAX_TARGETS + 2];
        /* Streamed (nothing stored) where the metrics allow; the same numbers as the stored run's. */
        st = DS_ENUMERIC;
        if (ds_metrics_streamable(ms, n)) {
            ds_error inner;
            ds_error_clear(&inner);
            st = ds_metrics_evaluate_streamed(&model, dampers, model.n_mounts, &p->loads[l].road, &p->loads[l].sim,
                                              ms, n, v, &inner);
            if (st != DS_OK && st != DS_ENUMERIC && err != NULL) {
                *err = inner;
            }
        }
        if (st == DS_ENUMERIC) {
            st = ds_metrics_evaluate(&model, dampers, model.n_mounts, &p->loads[l].road, &p->loads[l].sim, ms, n,
                                     v, err);
        }
        if (st != DS_OK) {
            char pre[96];
            snprintf(pre, sizeof pre, "load case %s", p->loads[l].name);
            ds_error_prefix(err, pre);
            return st;
        }
        for (size_t k = 0; k < n; k++) {
            value[idx[k]] = v[k];
        }
    }
    /* Modal metrics: the car with its dampers linearised at v = 0. */
    int need_modes = 0;
    for (size_t i = 0; i < n_all; i++) {
        const ds_design_metric *m = i < p->n_targets ? &p->targets[i].metric : &p->objective[i - p->n_targets];
        need_modes |= m->kind == DS_DMETRIC_MODAL;
    }
    if (need_modes) {
        ds_modes modes;
        st = ds_modes_compute(&model, dampers, model.n_mounts, &modes, err);
        if (st != DS_OK) {
            return st;
        }
        for (size_t i = 0; i < n_all; i++) {
            const ds_design_metric *m = i < p->n_targets ? &p->targets[i].metric : &p->objective[i - p->n_targets];
            if (m->kind != DS_DMETRIC_MODAL) {
                continue;
            }
            /* A mode that turned real (over-damped) under this design has no zeta < 1 pair: NaN. */
            const ds_mode *md = ds_modes_find(&modes, m->mode);
            if (md == NULL || !md->oscillatory) {
                continue;
            }
            value[i] = strcmp(m->key, "zeta") == 0 ? md->zeta : strcmp(m->key, "f_n") == 0 ? md->f_n : md->omega_n;
        }
    }
    /* Effective zeta of the quasi-linear response under a sweep's road law (equiv.h): the pole pair
     * of the car linearised with c_eq(V) at the self-consistent damper velocity of the resonance. */
    for (size_t i = 0; i < n_all; i++) {
        const ds_design_metric *m = i < p->n_targets ? &p->targets[i].metric : &p->objective[i - p->n_targets];
        if (m->kind != DS_DMETRIC_EQUIV) {
            continue;
        }
        ds_road_law law;
        st = ds_road_law_from_sweep(&law, &p->loads[m->load].road, err);
        if (st != DS_OK) {
            return st;
        }
        ds_equiv_zeta ez;
        ds_error inner;
        ds_error_clear(&inner);
        ds_equiv_resonance which = strcmp(m->mode, "body") == 0 ? DS_RESONANCE_BODY : DS_RESONANCE_WHEEL_HOP;
        /* An over-damped pair or a peak outside its window has no effective zeta: NaN (infeasible). */
        if (ds_equiv_zeta_compute(&model, dampers, model.n_mounts, &law, which, &ez, &inner) == DS_OK) {
            value[i] = ez.zeta;
        } else if (inner.code != DS_ENUMERIC) {
            if (err != NULL) {
                *err = inner;
            }
            return inner.code;
        }
    }
    out->vehicle = *veh;
    out->damper = *d;
    for (size_t i = 0; i < p->n_targets; i++) {
        out->target_value[i] = value[i];
    }
    out->objective_value[0] = n_obj > 0 ? value[p->n_targets] : NAN;
    out->objective_value[1] = n_obj > 1 ? value[p->n_targets + 1] : NAN;
    return DS_OK;
}

static ds_status apply_x(const ds_design_problem *p, const double x[], ds_vehicle *veh, ds_damper *d, ds_error *err)
{
    return ds_doe_apply(p->free, p->n_free, x, &p->vehicle, &p->base, veh, d, err);
}

ds_status ds_design_evaluate(const ds_design_problem *p, const double x[], ds_design_point *out, ds_error *err)
{
    if (p == NULL || x == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, "design", NAN, "ds_design_evaluate: NULL argument");
    }
    ds_vehicle veh;
    ds_damper d;
    ds_status st = apply_x(p, x, &veh, &d, err);
    if (st != DS_OK) {
        return st;
    }
    ds_design_point pt;
    memset(&pt, 0, sizeof pt);
    memcpy(pt.x, x, p->n_free * sizeof *x);
    st = evaluate_with(p, &veh, &d, &pt, err);
    if (st == DS_OK) {
        *out = pt;
    }
    return st;
}

ds_status ds_design_evaluate_damper(const ds_design_problem *p, const double x[], const ds_damper *d,
                                    ds_design_point *out, ds_error *err)
{
    if (p == NULL || d == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, "design", NAN, "ds_design_evaluate_damper: NULL argument");
    }
    ds_vehicle veh = p->vehicle;
    if (x != NULL) {
        ds_damper ignored;
        ds_status st = apply_x(p, x, &veh, &ignored, err);
        if (st != DS_OK) {
            return st;
        }
    }
    ds_design_point pt;
    memset(&pt, 0, sizeof pt);
    if (x != NULL) {
        memcpy(pt.x, x, p->n_free * sizeof *x);
    }
    ds_status st = evaluate_with(p, &veh, d, &pt, err);
    if (st == DS_OK) {
        *out = pt;
    }
    return st;
}

/* ---------------------------------------------------------------- judging */

double ds_design_target_violation(const ds_design_ctx *c, size_t i, double a)
{
    const ds_design_target *t = &c->p->targets[i];
    if (!isfinite(a)) {
        return 1e3;
    }
    const double s = c->target_scale[i];
    switch (t->op) {
    case DS_DESIGN_LE: return fmax(0.0, (a - t->value) / s);
    case DS_DESIGN_GE: return fmax(0.0, (t->value - a) / s);
    case DS_DESIGN_EQ: return fmax(0.0, fabs(a - t->value) / s - t->tol_rel);
    }
    return 0.0;
}

void ds_design_judge(const ds_design_ctx *c, ds_design_point *pt)
{
    const ds_design_problem *p = c->p;
    double v = 0.0;
    for (size_t i = 0; i < p->n_targets; i++) {
        const ds_design_target *t = &p->targets[i];
        const double a = pt->target_value[i];
        switch (t->op) {
        case DS_DESIGN_LE: pt->margin[i] = t->value - a; break;
        case DS_DESIGN_GE: pt->margin[i] = a - t->value; break;
        case DS_DESIGN_EQ: pt->margin[i] = t->tol_rel * fabs(t->value) - fabs(a - t->value); break;
        }
        v += ds_design_target_violation(c, i, a);
    }
    for (size_t k = 0; k < 2; k++) {
        if ((p->goal == DS_DESIGN_MINIMIZE || p->goal == DS_DESIGN_MAXIMIZE) && k == 0 &&
            !isfinite(pt->objective_value[0])) {
            v += 1e3;
        }
        if (p->goal == DS_DESIGN_PARETO && !isfinite(pt->objective_value[k])) {
            v += 1e3;
        }
    }
    pt->violation = v;
    pt->feasible = v == 0.0;
}

double ds_design_objective_loss(const ds_design_ctx *c, const ds_design_point *opt, const ds_design_point *pt)
{
    const ds_design_problem *p = c->p;
    if (p->goal == DS_DESIGN_FEASIBLE) {
        return NAN;
    }
    const size_t n_obj = p->goal == DS_DESIGN_PARETO ? 2 : 1;
    const double sign = p->goal == DS_DESIGN_MAXIMIZE ? -1.0 : 1.0;
    double loss = -INFINITY;
    for (size_t k = 0; k < n_obj; k++) {
        const double a = pt->objective_value[k], o = opt->objective_value[k];
        if (!isfinite(a) || !isfinite(o)) {
            return INFINITY;
        }
        const double s = fabs(o) > 0.0 ? fabs(o) : c->objective_scale[k];
        loss = fmax(loss, sign * (a - o) / s);
    }
    return loss;
}

/* ---------------------------------------------------------------- threads */

unsigned ds_design_threads(unsigned requested, size_t n)
{
    unsigned t = requested;
    if (t == 0) {
        long online = sysconf(_SC_NPROCESSORS_ONLN);
        t = online > 0 ? (unsigned)online : 1u;
    }
    if (t > DS_BATCH_MAX_THREADS) {
        t = DS_BATCH_MAX_THREADS;
    }
    if (n < t) {
        t = n > 0 ? (unsigned)n : 1u;
    }
    return t;
}

int ds_design_watch_stop(const ds_design_ctx *c)
{
    ds_design_watch *w = c->watch;
    if (w == NULL || c->p->cancel == NULL) {
        return 0;
    }
    if (atomic_load(&w->stopped)) {
        return 1;
    }
    if (c->p->cancel(c->p->watch_user) != 0) {
        atomic_store(&w->stopped, 1);
        return 1;
    }
    return 0;
}

void ds_design_watch_done(const ds_design_ctx *c)
{
    ds_design_watch *w = c->watch;
    if (w == NULL) {
        return;
    }
    pthread_mutex_lock(&w->lock);
    w->done++;
    w->band += c->in_band ? 1u : 0u;
    if (c->p->progress != NULL) {
        /* The search may end below its budget, and refinements may overrun it a little. */
        size_t total = c->p->budget + w->band;
        c->p->progress(c->p->watch_user, w->done, w->done > total ? w->done : total);
    }
    pthread_mutex_unlock(&w->lock);
}

typedef struct loop_job {
    int (*fn)(void *, size_t);
    void *user;
} loop_job;

static ds_status loop_one(void *user, size_t i, ds_error *err)
{
    const loop_job *j = user;
    if (j->fn(j->user, i) != 0) {
        return ds_error_set(err, DS_ENUMERIC, "design", (double)i, "design job %zu failed", i);
    }
    return DS_OK;
}

/* The shared batch runner (batch.h) with every job run: a failed candidate is an infeasible point, not
 * a reason to stop the others. */
size_t ds_design_parallel(size_t n, unsigned threads, int (*fn)(void *user, size_t i), void *user)
{
    loop_job j = {fn, user};
    ds_batch_options o;
    ds_batch_options_default(&o);
    o.threads = ds_design_threads(threads, n);
    o.keep_going = 1;
    ds_batch_report rep;
    ds_error err;
    ds_error_clear(&err);
    if (ds_batch_run(n, loop_one, &j, &o, &rep, &err) == DS_ENOMEM && rep.done == 0) {
        return n; /* the runner could not start: every job counts as failed */
    }
    return rep.failed;
}
