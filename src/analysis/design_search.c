/* design_search.c: the search of a design (design.h). Variables are scaled to the unit box. A global
 * phase evaluates a scrambled Sobol set (GSL's gsl_qrng_sobol, shifted by a seeded Cranley-Patterson
 * rotation) over the whole box; the best few starts are then refined by NLopt's COBYLA with one
 * inequality constraint per target side. Every candidate is an exact evaluation (ds_design_evaluate).
 * Each start is refined on its own with a fixed budget and every result lands in its own slot, so the
 * outcome depends on the seed, never on the thread count. Pareto mode: the two single-metric optima,
 * then epsilon-constraint points between them (minimise metric 1 with metric 2 <= eps).
 * SPDX-License-Identifier: MIT */
#include "design_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>
#include <nlopt.h>

/* Inequality targets are aimed this far (relative to their scale) inside, so the point COBYLA returns
 * at the boundary is judged feasible by the exact check; `=` targets under an objective aim at 90 % of
 * their tolerance for the same reason. Both are far below any engineering tolerance. */
#define INSIDE_REL 1e-7
#define EQ_AIM 0.9
#define N_STARTS 3
#define FAILED 1e3 /* normalised objective / constraint of a point that could not be evaluated */

/* What a search task minimises. */
typedef struct goal {
    int which;      /* objective index minimised (0, 1), -1 for the `=` residual (FEASIBLE) */
    double sign;    /* +1 minimise, -1 maximise */
    int use_eps;    /* Pareto: objective[1 - which] <= eps */
    double eps;
} goal;

/* Everything one task knows and finds. */
typedef struct task {
    const ds_design_ctx *c;
    goal g;
    double u0[DS_DESIGN_MAX_FREE];
    size_t maxeval;
    /* results */
    ds_design_point best;
    double best_f, best_v;
    int have;
    size_t evals;
    unsigned char met[DS_DESIGN_MAX_TARGETS];
    unsigned char pair[DS_DESIGN_MAX_TARGETS][DS_DESIGN_MAX_TARGETS];
    /* cache of the last evaluation (NLopt asks for objective and constraints at the same x) */
    double last_u[DS_DESIGN_MAX_FREE];
    int last_ok, have_last;
    ds_design_point last;
    nlopt_opt opt; /* while refining: stopped when the run is cancelled */
} task;

static void to_x(const ds_design_problem *p, const double u[], double x[])
{
    for (size_t i = 0; i < p->n_free; i++) {
        double t = fmin(1.0, fmax(0.0, u[i]));
        x[i] = p->free[i].low + t * (p->free[i].high - p->free[i].low);
    }
}

/* Normalised objective of a point for goal g (lower is better). */
static double objective_of(const ds_design_ctx *c, const goal *g, const ds_design_point *pt)
{
    const ds_design_problem *p = c->p;
    if (g->which < 0) {
        double s = 0.0;
        for (size_t i = 0; i < p->n_targets; i++) {
            if (p->targets[i].op == DS_DESIGN_EQ) {
                double a = pt->target_value[i];
                if (!isfinite(a)) {
                    return FAILED;
                }
                s += fabs(a - p->targets[i].value) / c->target_scale[i];
            }
        }
        return s;
    }
    double v = pt->objective_value[g->which];
    return isfinite(v) ? g->sign * v / c->objective_scale[g->which] : FAILED;
}

/* Total violation for goal g: the targets' plus the epsilon constraint's. */
static double violation_of(const ds_design_ctx *c, const goal *g, const ds_design_point *pt)
{
    double v = pt->violation;
    if (g->use_eps) {
        int o = 1 - g->which;
        double a = pt->objective_value[o];
        v += isfinite(a) ? fmax(0.0, (a - g->eps) / c->objective_scale[o]) : FAILED;
    }
    return v;
}

/* a better than b: feasible before infeasible, then the objective, then the violation. */
static int better(double fa, double va, double fb, double vb)
{
    if ((va == 0.0) != (vb == 0.0)) {
        return va == 0.0;
    }
    if (va == 0.0) {
        return fa < fb;
    }
    return va < vb || (va == vb && fa < fb);
}

static void note_met(task *t, const ds_design_point *pt)
{
    const ds_design_problem *p = t->c->p;
    for (size_t i = 0; i < p->n_targets; i++) {
        if (ds_design_target_violation(t->c, i, pt->target_value[i]) == 0.0) {
            t->met[i] = 1;
            for (size_t j = 0; j < p->n_targets; j++) {
                if (ds_design_target_violation(t->c, j, pt->target_value[j]) == 0.0) {
                    t->pair[i][j] = 1;
                }
            }
        }
    }
}

static void consider(task *t, const ds_design_point *pt)
{
    double f = objective_of(t->c, &t->g, pt);
    double v = violation_of(t->c, &t->g, pt);
    if (!t->have || better(f, v, t->best_f, t->best_v)) {
        t->best = *pt;
        t->best_f = f;
        t->best_v = v;
        t->have = 1;
    }
}

/* Evaluate at unit point u (cached). Returns 1 when the point could be evaluated. */
static int eval_u(task *t, const double u[])
{
    const ds_design_problem *p = t->c->p;
    if (t->have_last && memcmp(u, t->last_u, p->n_free * sizeof *u) == 0) {
        return t->last_ok;
    }
    memcpy(t->last_u, u, p->n_free * sizeof *u);
    t->have_last = 1;
    if (ds_design_watch_stop(t->c)) {
        t->last_ok = 0;
        if (t->opt != NULL) {
            nlopt_force_stop(t->opt);
        }
        return 0;
    }
    double x[DS_DESIGN_MAX_FREE];
    to_x(p, u, x);
    ds_error err;
    ds_error_clear(&err);
    t->evals++;
    t->last_ok = ds_design_evaluate(p, x, &t->last, &err) == DS_OK;
    ds_design_watch_done(t->c);
    if (t->last_ok) {
        ds_design_judge(t->c, &t->last);
        note_met(t, &t->last);
        consider(t, &t->last);
    }
    return t->last_ok;
}

static double nl_objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    task *t = data;
    if (!eval_u(t, u)) {
        return FAILED;
    }
    return objective_of(t->c, &t->g, &t->last);
}

/* Number of COBYLA constraints of a goal. */
static unsigned n_constraints(const ds_design_ctx *c, const goal *g)
{
    unsigned m = 0;
    for (size_t i = 0; i < c->p->n_targets; i++) {
        if (c->p->targets[i].op != DS_DESIGN_EQ) {
            m++;
        } else if (g->which >= 0) {
            m += 2;
        }
    }
    return m + (g->use_eps ? 1u : 0u);
}

static void nl_constraints(unsigned m, double *result, unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    task *t = data;
    const ds_design_problem *p = t->c->p;
    int ok = eval_u(t, u);
    unsigned k = 0;
    for (size_t i = 0; i < p->n_targets && k < m; i++) {
        const ds_design_target *tg = &p->targets[i];
        double a = ok ? t->last.target_value[i] : NAN;
        double s = t->c->target_scale[i];
        double r = isfinite(a) ? (a - tg->value) / s : NAN;
        if (tg->op == DS_DESIGN_LE) {
            result[k++] = isfinite(r) ? r + INSIDE_REL : FAILED;
        } else if (tg->op == DS_DESIGN_GE) {
            result[k++] = isfinite(r) ? -r + INSIDE_REL : FAILED;
        } else if (t->g.which >= 0) {
            result[k++] = isfinite(r) ? r - EQ_AIM * tg->tol_rel : FAILED;
            result[k++] = isfinite(r) ? -r - EQ_AIM * tg->tol_rel : FAILED;
        }
    }
    if (t->g.use_eps && k < m) {
        int o = 1 - t->g.which;
        double a = ok ? t->last.objective_value[o] : NAN;
        result[k++] = isfinite(a) ? (a - t->g.eps) / t->c->objective_scale[o] + INSIDE_REL : FAILED;
    }
}

/* One COBYLA refinement from t->u0 within t->maxeval evaluations. */
static int run_local(void *user, size_t i)
{
    task *t = (task *)user + i;
    const ds_design_problem *p = t->c->p;
    const unsigned n = (unsigned)p->n_free;
    nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, n);
    if (opt == NULL) {
        return 1;
    }
    double lb[DS_DESIGN_MAX_FREE], ub[DS_DESIGN_MAX_FREE], step[DS_DESIGN_MAX_FREE], u[DS_DESIGN_MAX_FREE];
    double tol[2 * DS_DESIGN_MAX_TARGETS + 1];
    for (unsigned k = 0; k < n; k++) {
        lb[k] = 0.0;
        ub[k] = 1.0;
        u[k] = t->u0[k];
        /* First step: a tenth of the box, pointed inwards near an edge. */
        step[k] = 0.1;
    }
    unsigned m = n_constraints(t->c, &t->g);
    for (unsigned k = 0; k < m; k++) {
        tol[k] = 0.0;
    }
    nlopt_set_lower_bounds(opt, lb);
    nlopt_set_upper_bounds(opt, ub);
    nlopt_set_initial_step(opt, step);
    nlopt_set_min_objective(opt, nl_objective, t);
    if (m > 0) {
        nlopt_add_inequality_mconstraint(opt, m, nl_constraints, t, tol);
    }
    nlopt_set_xtol_abs1(opt, 1e-11);
    nlopt_set_maxeval(opt, (int)(t->maxeval > 0 ? t->maxeval : 1));
    if (t->g.which < 0) {
        /* Every `=` residual at DS_DESIGN_EQ_DRIVE_REL is done. */
        nlopt_set_stopval(opt, 0.1 * DS_DESIGN_EQ_DRIVE_REL);
    }
    double f = 0.0;
    t->opt = opt;
    nlopt_optimize(opt, u, &f); /* the best point is tracked in t; NLopt's own status is not needed */
    t->opt = NULL;
    nlopt_destroy(opt);
    return 0;
}

/* The global start set: Sobol points of the unit box, rotated by a seeded shift. */
static int sobol_points(size_t n_free, size_t count, unsigned long seed, double *u)
{
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)n_free);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    if (q == NULL || r == NULL) {
        gsl_qrng_free(q);
        gsl_rng_free(r);
        return -1;
    }
    gsl_rng_set(r, seed);
    double shift[DS_DESIGN_MAX_FREE];
    for (size_t k = 0; k < n_free; k++) {
        shift[k] = gsl_rng_uniform(r);
    }
    for (size_t i = 0; i < count; i++) {
        double s[DS_DESIGN_MAX_FREE];
        gsl_qrng_get(q, s);
        for (size_t k = 0; k < n_free; k++) {
            double v = s[k] + shift[k];
            u[i * n_free + k] = v - floor(v);
        }
    }
    gsl_qrng_free(q);
    gsl_rng_free(r);
    return 0;
}

typedef struct sample_set {
    const ds_design_ctx *c;
    const double *u;
    ds_design_point *pt;
    int *ok;
} sample_set;

static int eval_sample(void *user, size_t i)
{
    sample_set *s = user;
    if (ds_design_watch_stop(s->c)) {
        s->ok[i] = 0;
        return 1;
    }
    double x[DS_DESIGN_MAX_FREE];
    to_x(s->c->p, s->u + i * s->c->p->n_free, x);
    ds_error err;
    ds_error_clear(&err);
    s->ok[i] = ds_design_evaluate(s->c->p, x, &s->pt[i], &err) == DS_OK;
    ds_design_watch_done(s->c);
    if (s->ok[i]) {
        ds_design_judge(s->c, &s->pt[i]);
    }
    return !s->ok[i];
}

static void unit_of(const ds_design_problem *p, const double x[], double u[])
{
    for (size_t k = 0; k < p->n_free; k++) {
        u[k] = (x[k] - p->free[k].low) / (p->free[k].high - p->free[k].low);
    }
}

/* Index of the best of n candidates for goal g, skipping the first n_skip chosen (distinct starts). */
static size_t pick(const ds_design_ctx *c, const goal *g, const ds_design_point *pt, const int *ok, size_t n,
                   const size_t chosen[], size_t n_chosen)
{
    size_t best = n;
    double bf = 0.0, bv = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!ok[i]) {
            continue;
        }
        int taken = 0;
        for (size_t j = 0; j < n_chosen; j++) {
            taken |= chosen[j] == i;
        }
        if (taken) {
            continue;
        }
        double f = objective_of(c, g, &pt[i]), v = violation_of(c, g, &pt[i]);
        if (best == n || better(f, v, bf, bv)) {
            best = i;
            bf = f;
            bv = v;
        }
    }
    return best;
}

static void task_init(task *t, const ds_design_ctx *c, const goal *g, const double u0[], size_t maxeval)
{
    memset(t, 0, sizeof *t);
    t->c = c;
    t->g = *g;
    memcpy(t->u0, u0, c->p->n_free * sizeof *u0);
    t->maxeval = maxeval;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void merge_met(ds_design_result *r, const task *t, size_t n_targets, unsigned char met[],
                      unsigned char pair[][DS_DESIGN_MAX_TARGETS])
{
    (void)r;
    for (size_t i = 0; i < n_targets; i++) {
        met[i] |= t->met[i];
        for (size_t j = 0; j < n_targets; j++) {
            pair[i][j] |= t->pair[i][j];
        }
    }
}

/* Best of several finished tasks for goal g (lowest index on ties). */
static size_t best_task(const task *ts, size_t n)
{
    size_t b = n;
    for (size_t i = 0; i < n; i++) {
        if (!ts[i].have) {
            continue;
        }
        if (b == n || better(ts[i].best_f, ts[i].best_v, ts[b].best_f, ts[b].best_v)) {
            b = i;
        }
    }
    return b;
}

ds_status ds_design_run(const ds_design_problem *problem, ds_design_result **out, ds_error *err)
{
    if (out == NULL) {
        return ds_error_set(err, DS_EINVAL, "design", NAN, "ds_design_run: NULL output");
    }
    *out = NULL;
    ds_status st = ds_design_check(problem, err);
    if (st != DS_OK) {
        return st;
    }
    ds_design_problem q = *problem; /* the caller's problem, with as many threads as the budget holds */
    st = ds_design_budget(&q, &q.threads, err);
    if (st != DS_OK) {
        return st;
    }
    const ds_design_problem *p = &q;
    const double t0 = now_s();
    ds_design_result *r = calloc(1, sizeof *r);
    if (r == NULL) {
        return ds_error_set(err, DS_ENOMEM, "design", NAN, "out of memory for the design result");
    }
    ds_design_ctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.threads = p->threads;
    ds_design_watch watch = {PTHREAD_MUTEX_INITIALIZER, 0, 0, 0};
    if (p->progress != NULL || p->cancel != NULL) {
        c.watch = &watch;
    }
    const size_t n = p->n_free;

    /* Scales: at the centre of the box (an exact evaluation that must succeed: it also checks that
     * every metric can be computed for this problem). */
    double xc[DS_DESIGN_MAX_FREE];
    for (size_t k = 0; k < n; k++) {
        xc[k] = 0.5 * (p->free[k].low + p->free[k].high);
    }
    ds_design_point centre;
    st = ds_design_watch_stop(&c) ? ds_error_set(err, DS_ECANCELLED, "design", NAN, "design cancelled")
                                  : ds_design_evaluate(p, xc, &centre, err);
    if (st == DS_ECANCELLED) {
        free(r);
        return st;
    }
    ds_design_watch_done(&c);
    if (st != DS_OK) {
        ds_error_prefix(err, "design at the centre of the box");
        free(r);
        return st;
    }
    size_t evals = 1;
    for (size_t i = 0; i < p->n_targets; i++) {
        double s = fabs(p->targets[i].value);
        if (!(s > 0.0)) {
            s = fabs(centre.target_value[i]);
        }
        c.target_scale[i] = s > 0.0 && isfinite(s) ? s : 1.0;
    }
    for (size_t k = 0; k < 2; k++) {
        double s = fabs(centre.objective_value[k]);
        c.objective_scale[k] = s > 0.0 && isfinite(s) ? s : 1.0;
    }
    ds_design_judge(&c, &centre);

    /* Budget: a third for the global phase (at least 8 points, at most 512), the rest for refinement. */
    const size_t n_obj = p->goal == DS_DESIGN_PARETO ? 2 : p->goal == DS_DESIGN_FEASIBLE ? 0 : 1;
    size_t n0 = p->budget / 3;
    n0 = n0 < 8 ? 8 : n0 > 512 ? 512 : n0;
    size_t n_ext = n0 + 1; /* the samples and the centre */
    double *u = malloc(n_ext * n * sizeof *u);
    ds_design_point *pts = malloc(n_ext * sizeof *pts);
    int *ok = calloc(n_ext, sizeof *ok);
    task *ts = NULL;
    if (u == NULL || pts == NULL || ok == NULL || sobol_points(n, n0, p->seed, u) != 0) {
        free(u);
        free(pts);
        free(ok);
        free(r);
        return ds_error_set(err, DS_ENOMEM, "design", NAN, "out of memory for the start set");
    }
    sample_set ss = {&c, u, pts, ok};
    ds_design_parallel(n0, p->threads, eval_sample, &ss);
    if (ds_design_watch_stop(&c)) {
        free(u);
        free(pts);
        free(ok);
        free(r);
        return ds_error_set(err, DS_ECANCELLED, "design", NAN, "design cancelled in its start set");
    }
    evals += n0;
    pts[n0] = centre;
    ok[n0] = 1;
    unit_of(p, xc, u + n0 * n);

    unsigned char met[DS_DESIGN_MAX_TARGETS] = {0};
    unsigned char pair[DS_DESIGN_MAX_TARGETS][DS_DESIGN_MAX_TARGETS];
    memset(pair, 0, sizeof pair);
    {
        task tmp;
        memset(&tmp, 0, sizeof tmp);
        tmp.c = &c;
        for (size_t i = 0; i < n_ext; i++) {
            if (ok[i]) {
                note_met(&tmp, &pts[i]);
            }
        }
        merge_met(r, &tmp, p->n_targets, met, pair);
    }

    size_t left = p->budget > evals ? p->budget - evals : 10;
    size_t n_local = 0;
    if (p->goal != DS_DESIGN_PARETO) {
        goal g = {p->goal == DS_DESIGN_FEASIBLE ? -1 : 0, p->goal == DS_DESIGN_MAXIMIZE ? -1.0 : 1.0, 0, 0.0};
        size_t n_starts = left >= 3 * 20 ? N_STARTS : 1;
        ts = calloc(n_starts, sizeof *ts);
        size_t chosen[N_STARTS];
        size_t n_chosen = 0;
        for (size_t s = 0; ts != NULL && s < n_starts; s++) {
            size_t b = pick(&c, &g, pts, ok, n_ext, chosen, n_chosen);
            if (b == n_ext) {
                break;
            }
            chosen[n_chosen++] = b;
            task_init(&ts[s], &c, &g, u + b * n, left / n_starts);
            consider(&ts[s], &pts[b]);
        }
        n_local = n_chosen;
        ds_design_parallel(n_local, p->threads, run_local, ts);
        size_t b = best_task(ts, n_local);
        for (size_t s = 0; s < n_local; s++) {
            evals += ts[s].evals;
            merge_met(r, &ts[s], p->n_targets, met, pair);
        }
        if (b < n_local) {
            r->best = ts[b].best;
        } else {
            r->best = centre;
        }
    } else {
        /* Anchors: each metric minimised alone under the targets. */
        const size_t npts = p->pareto_points;
        ts = calloc(npts, sizeof *ts);
        const size_t per = left / (npts + 1) > 20 ? left / (npts + 1) : 20;
        if (ts != NULL) {
            for (int k = 0; k < 2; k++) {
                goal g = {k, 1.0, 0, 0.0};
                size_t b = pick(&c, &g, pts, ok, n_ext, NULL, 0);
                task_init(&ts[k == 0 ? 0 : npts - 1], &c, &g, u + b * n, 2 * per);
                consider(&ts[k == 0 ? 0 : npts - 1], &pts[b]);
            }
            task anchors[2] = {ts[0], ts[npts - 1]};
            ds_design_parallel(2, p->threads, run_local, anchors);
            ts[0] = anchors[0];
            ts[npts - 1] = anchors[1];
            double e_hi = ts[0].best.objective_value[1], e_lo = ts[npts - 1].best.objective_value[1];
            /* Inner points: minimise metric 1 with metric 2 <= eps, eps spread evenly from the first
             * anchor's metric 2 down to the second's; each starts from the best known point for it. */
            for (size_t k = 1; k + 1 < npts; k++) {
                double eps = e_hi + (e_lo - e_hi) * (double)k / (double)(npts - 1);
                goal g = {0, 1.0, 1, eps};
                size_t b = pick(&c, &g, pts, ok, n_ext, NULL, 0);
                const double *u0 = u + b * n;
                double ua[DS_DESIGN_MAX_FREE];
                /* An anchor may be a better start than any sample. */
                for (int a = 0; a < 2; a++) {
                    const ds_design_point *ap = &ts[a == 0 ? 0 : npts - 1].best;
                    if (better(objective_of(&c, &g, ap), violation_of(&c, &g, ap), objective_of(&c, &g, &pts[b]),
                               violation_of(&c, &g, &pts[b]))) {
                        unit_of(p, ap->x, ua);
                        u0 = ua;
                    }
                }
                task_init(&ts[k], &c, &g, u0, per);
            }
            if (npts > 2) {
                ds_design_parallel(npts - 2, p->threads, run_local, ts + 1);
            }
            for (size_t k = 0; k < npts; k++) {
                evals += ts[k].evals;
                merge_met(r, &ts[k], p->n_targets, met, pair);
            }
            /* The front, metric 1 increasing; the design is its middle point. */
            size_t m = 0;
            for (size_t k = 0; k < npts; k++) {
                if (ts[k].have) {
                    r->pareto[m++] = ts[k].best;
                }
            }
            for (size_t a = 1; a < m; a++) {
                for (size_t b2 = a; b2 > 0 && r->pareto[b2].objective_value[0] < r->pareto[b2 - 1].objective_value[0];
                     b2--) {
                    ds_design_point tmp = r->pareto[b2];
                    r->pareto[b2] = r->pareto[b2 - 1];
                    r->pareto[b2 - 1] = tmp;
                }
            }
            r->n_pareto = m;
            r->best = m > 0 ? r->pareto[m / 2] : centre;
        }
        n_local = npts;
    }
    free(ts);
    free(u);
    free(pts);
    free(ok);
    if (ds_design_watch_stop(&c)) {
        free(r);
        return ds_error_set(err, DS_ECANCELLED, "design", NAN, "design cancelled while refining");
    }

    ds_design_judge(&c, &r->best);
    r->optimum = r->best;
    r->nominal_scale[0] = r->nominal_scale[1] = 1.0;
    r->objective_loss = ds_design_objective_loss(&c, &r->best, &r->best);
    for (int k = 0; k < 4; k++) {
        r->band_limit[k] = DS_DESIGN_LIMIT_UNKNOWN;
    }
    r->status = r->best.feasible ? DS_OK : DS_EUNREACHABLE;
    r->eq_residual = NAN;
    for (size_t i = 0; i < p->n_targets; i++) {
        const ds_design_target *t = &p->targets[i];
        double scale = c.target_scale[i];
        if (t->op == DS_DESIGN_EQ) {
            r->binding[i] = 1;
            double res = fabs(r->best.target_value[i] - t->value) / fabs(t->value);
            r->eq_residual = isnan(r->eq_residual) || res > r->eq_residual ? res : r->eq_residual;
        } else {
            r->binding[i] = fabs(r->best.margin[i]) <= DS_DESIGN_BINDING_REL * scale;
        }
    }
    if (p->goal != DS_DESIGN_FEASIBLE) {
        r->eq_residual = NAN;
    }
    for (size_t i = 0; i < p->n_targets; i++) {
        r->alone_unmet[i] = !met[i];
        for (size_t j = 0; j < p->n_targets; j++) {
            r->conflict[i * p->n_targets + j] = i != j && met[i] && met[j] && !pair[i][j];
        }
    }
    r->evaluations = evals;
    snprintf(r->algorithm, sizeof r->algorithm, "sobol(%zu) + LN_COBYLA x %zu", n0, n_local);
    r->threads_used = ds_design_threads(p->threads, n0);
    (void)n_obj;

    /* An `=` target given without a tolerance that no design meets is a bad request, not a trade-off. */
    for (size_t i = 0; r->status != DS_OK && i < p->n_targets; i++) {
        const ds_design_target *t = &p->targets[i];
        if (t->op == DS_DESIGN_EQ && !t->tol_given && r->alone_unmet[i]) {
            ds_status e = ds_error_set(err, DS_EINVAL, "target", t->value,
                                       "target '%s = %g' cannot be met inside the box of the free variables "
                                       "(closest %.6g); widen the box, or give a tolerance ('%s = %g +- X%%')",
                                       t->metric.name, t->value, r->best.target_value[i], t->metric.name, t->value);
            free(r);
            return e;
        }
    }
    if (p->band && r->status == DS_OK) {
        c.in_band = 1;
        st = ds_design_band(&c, r, err);
        if (st == DS_OK && ds_design_watch_stop(&c)) {
            st = ds_error_set(err, DS_ECANCELLED, "design", NAN, "design cancelled while sizing the band");
        }
        if (st != DS_OK) {
            free(r);
            return st;
        }
        r->evaluations += r->band_evaluations;
    }
    r->wall_s = now_s() - t0;
    *out = r;
    return DS_OK;
}
