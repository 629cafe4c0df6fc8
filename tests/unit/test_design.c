/* test_design.c: dampspec design (design.h): the linear sanity check against an independent root of the
 * 2-DoF quartic, recovery of a known knee curve from its own metrics, optimality against a grid of exact
 * runs, the spec band's corner curves read back from spec.csv, the robust nominal's band (every corner
 * meets every target, 10 % wider breaks one), thread independence (the JSON for 1 and 2 threads), the watch
 * (progress counts every exact evaluation and changes nothing; a cancel stops the run with nothing
 * allocated), the error paths
 * (bounds, unknown metric with close names, infeasible targets with their conflict, an `=` without a
 * tolerance that cannot be met).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>
#include <gsl/gsl_roots.h>

#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/design.h>
#include <dampspec/design_io.h>
#include <dampspec/metric.h>

#include "ds_check.h"

/* The search drives `=` targets to DS_DESIGN_EQ_DRIVE_REL (1e-7); the bar is 1e-6 relative on c_s. */
#define LINEAR_SANITY_REL 1e-6
/* The independent root is found to far better than this (Brent on the quartic's roots, xtol 1e-13). */
#define ROOT_XTOL 1e-13

/* ---------------------------------------------------------------- independent truth */

/* Body-pole damping ratio of the reference quarter car with a linear damper c, from the roots of the
 * characteristic quartic det(M s^2 + C s + K) (thesis eq. 3.6) by GSL's companion-matrix solver: the
 * complex pair of smaller |p|. */
static double body_zeta_quartic(double c)
{
    const double ms = 439.38, mu = 42.27, ks = 22589.2, kt = 200000.0, ct = 352.27;
    /* (ms s^2 + c s + ks)(mu s^2 + (c + ct) s + ks + kt) - (c s + ks)^2 */
    double a[5];
    a[4] = ms * mu;
    a[3] = ms * (c + ct) + c * mu;
    a[2] = ms * (ks + kt) + c * (c + ct) + ks * mu - c * c;
    a[1] = c * (ks + kt) + ks * (c + ct) - 2.0 * c * ks;
    a[0] = ks * (ks + kt) - ks * ks;
    double z[8];
    gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(5);
    int st = gsl_poly_complex_solve(a, 5, w, z);
    gsl_poly_complex_workspace_free(w);
    assert_int_equal(st, GSL_SUCCESS);
    double best = INFINITY, zeta = NAN;
    for (int i = 0; i < 4; i++) {
        double re = z[2 * i], im = z[2 * i + 1];
        double mag = hypot(re, im);
        if (im > 0.0 && mag < best) {
            best = mag;
            zeta = -re / mag;
        }
    }
    return zeta;
}

static double zeta_minus(double c, void *target)
{
    return body_zeta_quartic(c) - *(double *)target;
}

static double c_for_body_zeta(double zeta)
{
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_function f = {zeta_minus, &zeta};
    gsl_root_fsolver_set(s, &f, 500.0, 8000.0);
    double r = NAN;
    for (int it = 0; it < 200; it++) {
        gsl_root_fsolver_iterate(s);
        r = gsl_root_fsolver_root(s);
        double lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
        if (gsl_root_test_interval(lo, hi, 0.0, ROOT_XTOL) == GSL_SUCCESS) {
            break;
        }
    }
    gsl_root_fsolver_free(s);
    return r;
}

/* ---------------------------------------------------------------- helpers */

static void step_load(ds_design_problem *p, const char *name, double a, double duration)
{
    ds_design_load *l = &p->loads[p->n_loads++];
    snprintf(l->name, sizeof l->name, "%s", name);
    assert_int_equal(ds_road_step(&l->road, a, 0.0, NULL), DS_OK);
    ds_sim_options_default(&l->sim);
    l->sim.duration = duration;
}

static ds_metric_context context(const ds_design_problem *p, ds_model *model, const char *names[], ds_road roads[])
{
    assert_int_equal(ds_model_build(model, &p->vehicle, NULL), DS_OK);
    for (size_t k = 0; k < p->n_loads; k++) {
        names[k] = p->loads[k].name;
        roads[k] = p->loads[k].road;
    }
    ds_metric_context c = {model, &p->base, names, roads, p->n_loads, 1, 1};
    return c;
}

static void add_target(ds_design_problem *p, const char *metric, ds_design_op op, double value, double tol)
{
    ds_model model;
    const char *names[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    ds_metric_context c = context(p, &model, names, roads);
    ds_design_target *t = &p->targets[p->n_targets++];
    memset(t, 0, sizeof *t);
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_metric_grammar_parse(metric, &c, &t->metric, &err);
    if (st != DS_OK) {
        fprintf(stderr, "%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    t->op = op;
    t->value = value;
    t->tol_rel = tol > 0.0 ? tol : DS_DESIGN_EQ_TOL_DEFAULT;
    t->tol_given = tol > 0.0;
}

static void add_free(ds_design_problem *p, const char *text)
{
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_design_free_parse(text, p->vehicle.kind, &p->free[p->n_free++], &err), DS_OK);
}

static ds_design_result *run_ok(const ds_design_problem *p)
{
    ds_design_result *r = NULL;
    ds_error err;
    ds_error_clear(&err);
    ds_status st = ds_design_run(p, &r, &err);
    if (st != DS_OK) {
        fprintf(stderr, "design failed: %s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    assert_non_null(r);
    return r;
}

/* The knee problem of the recovery and optimality tests: the thesis car on a 0.05 m step, the base
 * rebound:3000,1200,0.1/compression:1500,600,0.1 with ls and hs free (both directions, ratio kept). */
static void knee_problem(ds_design_problem *p)
{
    ds_design_problem_init(p);
    assert_int_equal(ds_damper_spec_parse("rebound:3000,1200,0.1/compression:1500,600,0.1", &p->base, NULL), DS_OK);
    add_free(p, "ls=1500:5000");
    add_free(p, "hs=400:2500");
    step_load(p, "kerb", 0.05, 3.0);
    p->budget = 240;
    p->threads = 2;
}

/* Metrics of a curve on the kerb step, computed directly (not through the design). */
static void kerb_metrics(const ds_damper *d, const char *const names[], size_t n, double out[])
{
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options o;
    ds_sim_options_default(&o);
    o.duration = 3.0;
    ds_metric m[8];
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(ds_metric_parse(names[i], &model, &road, &m[i], NULL), DS_OK);
    }
    ds_damper ds[DS_MAX_MOUNTS] = {*d, *d};
    assert_int_equal(ds_metrics_evaluate(&model, ds, model.n_mounts, &road, &o, m, n, out, NULL), DS_OK);
}

/* ---------------------------------------------------------------- tests */

static void linear_sanity_body_zeta_matches_an_independent_quartic_root(void **state)
{
    (void)state;
    ds_design_problem p;
    ds_design_problem_init(&p);
    add_free(&p, "cs=500:8000");
    add_target(&p, "body.zeta", DS_DESIGN_EQ, 0.3, 0.0);
    ds_design_result *r = run_ok(&p);
    assert_int_equal(r->status, DS_OK);
    const double truth = c_for_body_zeta(0.3);
    ds_check_rel(body_zeta_quartic(truth), 0.3, 1e-12, "the independent root solves zeta = 0.3");
    ds_check_rel(r->best.x[0], truth, LINEAR_SANITY_REL, "design c_s against the quartic's root");
    ds_check_rel(r->best.damper.rebound.ls, truth, LINEAR_SANITY_REL, "the curve is the linear c_s");
    assert_true(r->eq_residual <= 1e-6);
    assert_true(r->binding[0]);
    free(r);
}

static void recovery_of_a_known_knee_curve_from_its_metrics(void **state)
{
    (void)state;
    ds_damper truth;
    assert_int_equal(ds_damper_spec_parse("rebound:3000,1200,0.1/compression:1500,600,0.1", &truth, NULL), DS_OK);
    static const char *const names[] = {"body.overshoot_pct", "body.peak_acceleration"};
    double want[2];
    kerb_metrics(&truth, names, 2, want);
    ds_design_problem p;
    knee_problem(&p);
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_EQ, want[0], 0.01);
    add_target(&p, "kerb.body.peak_acceleration", DS_DESIGN_EQ, want[1], 0.01);
    ds_design_result *r = run_ok(&p);
    assert_int_equal(r->status, DS_OK);
    double got[2];
    kerb_metrics(&r->best.damper, names, 2, got);
    for (int i = 0; i < 2; i++) {
        ds_check_rel(got[i], want[i], 0.01, "recovered curve meets %s within its 1 %% tolerance", names[i]);
        ds_check_rel(got[i], r->best.target_value[i], 1e-12, "reported %s is the exact run's", names[i]);
    }
    free(r);
}

static void optimum_is_no_worse_than_the_best_feasible_grid_point(void **state)
{
    (void)state;
    ds_design_problem p;
    knee_problem(&p);
    const double bound = 30.0;
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_LE, bound, 0.0);
    p.goal = DS_DESIGN_MINIMIZE;
    ds_model model;
    const char *nm[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    ds_metric_context c = context(&p, &model, nm, roads);
    assert_int_equal(ds_metric_grammar_parse("kerb.body.peak_acceleration", &c, &p.objective[0], NULL), DS_OK);
    ds_design_result *r = run_ok(&p);
    assert_int_equal(r->status, DS_OK);
    /* A 7 x 7 grid of exact runs over the same box, each curve built independently of the design. */
    static const char *const names[] = {"body.overshoot_pct", "body.peak_acceleration"};
    double best = INFINITY;
    size_t feasible = 0;
    for (int i = 0; i < 7; i++) {
        for (int j = 0; j < 7; j++) {
            double ls = 1500.0 + 3500.0 * i / 6.0, hs = 400.0 + 2100.0 * j / 6.0;
            ds_damper_side reb = {ls, hs, 0.1}, comp = {0.5 * ls, 0.5 * hs, 0.1};
            ds_damper d;
            assert_int_equal(ds_damper_knee(&d, &reb, &comp, NULL), DS_OK);
            double v[2];
            kerb_metrics(&d, names, 2, v);
            if (v[0] <= bound) {
                feasible++;
                best = fmin(best, v[1]);
            }
        }
    }
    assert_true(feasible > 0 && feasible < 49);
    assert_true(r->optimum.target_value[0] <= bound);
    fprintf(stderr, "design %.9g, best feasible grid point %.9g (%zu of 49 feasible)\n", r->optimum.objective_value[0],
            best, feasible);
    assert_true(r->optimum.objective_value[0] <= best * (1.0 + 1e-12));
    assert_true(r->binding[0]); /* the overshoot bound is what limits the acceleration */
    /* the robust nominal gives up at most DS_DESIGN_ROBUST_LOSS of it and still meets the bound */
    assert_true(r->best.objective_value[0] <= r->optimum.objective_value[0] * (1.0 + DS_DESIGN_ROBUST_LOSS));
    assert_true(r->best.target_value[0] <= bound);
    free(r);
}

static void band_corner_curves_read_back_from_spec_csv_meet_every_target(void **state)
{
    (void)state;
    ds_design_problem p;
    knee_problem(&p);
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_LE, 32.0, 0.0);
    add_target(&p, "kerb.body.peak_acceleration", DS_DESIGN_LE, 7.0, 0.0);
    add_target(&p, "body.zeta", DS_DESIGN_EQ, 0.33, 0.03);
    ds_design_result *r = run_ok(&p);
    assert_int_equal(r->status, DS_OK);
    assert_true(r->corners_ok);
    for (int k = 0; k < 4; k++) {
        assert_true(r->band[k] > 0.0);
    }
    char dir[] = "/tmp/ds_test_design_" "XX" "XX" "XX"; /* mkdtemp template */
    assert_non_null(mkdtemp(dir));
    char path[256], col[300];
    snprintf(path, sizeof path, "%s/spec.csv", dir);
    char *text = ds_design_spec_csv(&p, r);
    assert_non_null(text);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    free(text);
    /* the nominal column is the designed curve */
    ds_damper nominal, lo, hi;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_csv_read_damper_table(path, &nominal, &err), DS_OK);
    for (double v = -1.5; v <= 1.5; v += 0.01) {
        ds_check_abs(ds_damper_force(&nominal, v), ds_damper_force(&r->best.damper, v),
                     1e-9 * fabs(ds_damper_force(&r->best.damper, 1.5)), "table = curve at %g m/s", v);
    }
    snprintf(col, sizeof col, "%s:force_min", path);
    assert_int_equal(ds_csv_read_damper_table(col, &lo, &err), DS_OK);
    snprintf(col, sizeof col, "%s:force_max", path);
    assert_int_equal(ds_csv_read_damper_table(col, &hi, &err), DS_OK);
    /* The four corners from the two columns read back: each direction from either column. */
    for (int k = 0; k < 4; k++) {
        const ds_damper *reb = (k & 1) ? &hi : &lo, *comp = (k & 2) ? &hi : &lo;
        double v[2 * DS_DESIGN_MAX_SPEC + 9], f[2 * DS_DESIGN_MAX_SPEC + 9];
        size_t m = 0;
        for (size_t i = r->n_spec; i-- > 0;) {
            v[m] = -r->spec[i].velocity;
            f[m++] = ds_damper_force(comp, -r->spec[i].velocity);
        }
        v[m] = 0.0;
        f[m++] = 0.0;
        for (size_t i = 0; i < r->n_spec; i++) {
            v[m] = r->spec[i].velocity;
            f[m++] = ds_damper_force(reb, r->spec[i].velocity);
        }
        ds_damper d;
        assert_int_equal(ds_damper_table(&d, v, f, m, NULL), DS_OK);
        ds_design_point pt;
        assert_int_equal(ds_design_evaluate_damper(&p, NULL, &d, &pt, &err), DS_OK);
        for (size_t i = 0; i < p.n_targets; i++) {
            const ds_design_target *t = &p.targets[i];
            double a = pt.target_value[i];
            int holds = t->op == DS_DESIGN_LE   ? a <= t->value
                        : t->op == DS_DESIGN_GE ? a >= t->value
                                                : fabs(a - t->value) <= t->tol_rel * fabs(t->value);
            if (!holds) {
                fprintf(stderr, "corner %d: %s = %.9g misses %s %g\n", k, t->metric.name, a, ds_design_op_text(t->op),
                        t->value);
            }
            assert_true(holds);
        }
    }
    unlink(path);
    rmdir(dir);
    free(r);
}

/* 1 when the table through rows (rebound column rc, compression column cc: 0 nominal, 1 min, 2 max)
 * meets every target of p on an exact evaluation done here. */
static int corner_meets(const ds_design_problem *p, const ds_design_spec_row rows[], size_t n, int rc, int cc)
{
    ds_damper d;
    assert_int_equal(ds_design_spec_table(rows, n, rc, cc, &d, NULL), DS_OK);
    ds_design_point pt;
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_design_evaluate_damper(p, NULL, &d, &pt, &err), DS_OK);
    int all = 1;
    for (size_t i = 0; i < p->n_targets; i++) {
        const ds_design_target *t = &p->targets[i];
        const double a = pt.target_value[i];
        all &= t->op == DS_DESIGN_LE   ? a <= t->value
               : t->op == DS_DESIGN_GE ? a >= t->value
                                       : fabs(a - t->value) <= t->tol_rel * fabs(t->value);
    }
    return all;
}

/* The thesis example (examples/design_knee.yaml): both targets bind at the optimum, whose band would be
 * -0 % on a side. The robust nominal has a band on every side; its four corners meet every target; the
 * band 10 % wider (about the nominal) breaks one. */
static void robust_nominal_has_a_band_every_corner_meets_and_a_wider_one_breaks(void **state)
{
    (void)state;
    ds_design_problem p;
    ds_design_problem_init(&p);
    assert_int_equal(ds_damper_spec_parse("rebound:3000,1200,0.1/compression:1500,600,0.1", &p.base, NULL), DS_OK);
    add_free(&p, "ls=1500:6000");
    add_free(&p, "hs=400:2500");
    add_free(&p, "knee=0.05:0.2");
    step_load(&p, "kerb", 0.05, 3.0);
    add_target(&p, "body.zeta", DS_DESIGN_EQ, 0.3, 0.02);
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_LE, 35.0, 0.0);
    ds_model model;
    const char *nm[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    ds_metric_context c = context(&p, &model, nm, roads);
    assert_int_equal(ds_metric_grammar_parse("kerb.body.peak_acceleration", &c, &p.objective[0], NULL), DS_OK);
    p.goal = DS_DESIGN_MINIMIZE;
    p.budget = 200;
    p.threads = 2;
    ds_design_result *r = run_ok(&p);
    assert_int_equal(r->status, DS_OK);
    assert_true(r->binding[0] && r->binding[1]); /* the optimum sits on both targets' edges */
    fprintf(stderr, "band: rebound -%.3g/+%.3g %%, compression -%.3g/+%.3g %%, nominal x%.5g, x%.5g, loss %.3g %%\n",
            100.0 * r->band[0], 100.0 * r->band[1], 100.0 * r->band[2], 100.0 * r->band[3], r->nominal_scale[0],
            r->nominal_scale[1], 100.0 * r->objective_loss);
    for (int k = 0; k < 4; k++) {
        assert_true(r->band[k] >= 0.005); /* at least +-0.5 % on every side */
        assert_true(r->band_limit[k] >= 0 && (size_t)r->band_limit[k] < p.n_targets);
    }
    assert_true(r->corners_ok);
    assert_true(r->objective_loss <= DS_DESIGN_ROBUST_LOSS);
    /* every reported number of the nominal is its own exact run */
    static const char *const names[] = {"body.overshoot_pct", "body.peak_acceleration"};
    double got[2];
    kerb_metrics(&r->best.damper, names, 2, got);
    ds_check_rel(got[0], r->best.target_value[1], 1e-12, "nominal overshoot is the exact run's");
    ds_check_rel(got[1], r->best.objective_value[0], 1e-12, "nominal peak acceleration is the exact run's");
    for (size_t i = 0; i < r->n_spec; i++) {
        ds_check_rel(r->spec[i].rebound, ds_damper_force(&r->best.damper, r->spec[i].velocity), 1e-12,
                     "spec row %zu is the nominal curve", i);
    }
    /* the four corners, built here from the rows */
    for (int k = 0; k < 4; k++) {
        assert_true(corner_meets(&p, r->spec, r->n_spec, (k & 1) ? 2 : 1, (k & 2) ? 2 : 1));
    }
    /* 10 % wider about the nominal: some corner breaks a target */
    ds_design_spec_row wide[DS_DESIGN_MAX_SPEC + 4];
    for (size_t i = 0; i < r->n_spec; i++) {
        const ds_design_spec_row *o = &r->spec[i];
        wide[i] = *o;
        wide[i].rebound_min = o->rebound - 1.1 * (o->rebound - o->rebound_min);
        wide[i].rebound_max = o->rebound + 1.1 * (o->rebound_max - o->rebound);
        wide[i].compression_min = o->compression - 1.1 * (o->compression - o->compression_min);
        wide[i].compression_max = o->compression + 1.1 * (o->compression_max - o->compression);
    }
    int broken = 0;
    for (int k = 0; k < 4; k++) {
        broken += !corner_meets(&p, wide, r->n_spec, (k & 1) ? 2 : 1, (k & 2) ? 2 : 1);
    }
    assert_true(broken > 0);
    free(r);
}

/* The JSON of a design without the fields that say how it ran (wall time, threads). */
static char *json_without_run(const ds_design_problem *p, const ds_design_result *r)
{
    json_t *j = ds_design_json(p, r);
    assert_non_null(j);
    json_t *solver = json_object_get(j, "solver");
    assert_non_null(solver);
    json_object_del(solver, "wall_s");
    json_object_del(solver, "threads");
    char *text = json_dumps(j, JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
    json_decref(j);
    assert_non_null(text);
    return text;
}

static void json_is_the_same_for_one_and_two_threads(void **state)
{
    (void)state;
    ds_design_problem p;
    knee_problem(&p);
    p.budget = 60;
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_LE, 30.0, 0.0);
    p.goal = DS_DESIGN_MINIMIZE;
    ds_model model;
    const char *nm[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    ds_metric_context c = context(&p, &model, nm, roads);
    assert_int_equal(ds_metric_grammar_parse("kerb.body.peak_acceleration", &c, &p.objective[0], NULL), DS_OK);
    p.threads = 1;
    ds_design_result *a = run_ok(&p);
    p.threads = 2;
    ds_design_result *b = run_ok(&p);
    char *ja = json_without_run(&p, a), *jb = json_without_run(&p, b);
    assert_string_equal(ja, jb);
    assert_true(a->n_spec > 0); /* the band is in it */
    free(ja);
    free(jb);
    free(a);
    free(b);
}

static void result_does_not_depend_on_the_thread_count(void **state)
{
    (void)state;
    ds_design_problem p;
    knee_problem(&p);
    p.budget = 90;
    p.band = 0;
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_EQ, 28.0, 0.0);
    p.threads = 1;
    ds_design_result *a = run_ok(&p);
    p.threads = 3;
    ds_design_result *b = run_ok(&p);
    assert_memory_equal(a->best.x, b->best.x, p.n_free * sizeof(double));
    assert_int_equal(a->evaluations, b->evaluations);
    p.seed = 7;
    ds_design_result *c = run_ok(&p);
    ds_check_rel(c->best.target_value[0], 28.0, 1e-6, "another seed reaches the target too");
    free(a);
    free(b);
    free(c);
}

typedef struct watch_log {
    size_t calls, last, total_min;
    int monotone;
    atomic_size_t done;
    size_t cancel_after; /* 0: never */
} watch_log;

static void watch_progress(void *user, size_t done, size_t total)
{
    watch_log *w = user;
    w->monotone &= done == w->last + 1 && total >= done;
    w->total_min = w->calls == 0 || total < w->total_min ? total : w->total_min;
    w->last = done;
    w->calls++;
    atomic_store(&w->done, done);
}

static int watch_cancel(void *user)
{
    watch_log *w = user;
    return w->cancel_after > 0 && atomic_load(&w->done) >= w->cancel_after;
}

static void a_watched_design_counts_its_evaluations_and_stops_when_cancelled(void **state)
{
    (void)state;
    ds_design_problem p;
    knee_problem(&p);
    p.budget = 60;
    p.band = 0;
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_EQ, 28.0, 0.0);
    ds_design_result *plain = run_ok(&p);
    static watch_log w;
    memset(&w, 0, sizeof w);
    w.monotone = 1;
    atomic_init(&w.done, 0);
    p.progress = watch_progress;
    p.cancel = watch_cancel;
    p.watch_user = &w;
    ds_design_result *watched = run_ok(&p);
    /* One progress call per exact evaluation, counting up by one, against at least the budget. */
    assert_true(w.monotone);
    assert_int_equal(w.calls, watched->evaluations);
    assert_true(w.total_min >= p.budget);
    assert_memory_equal(plain->best.x, watched->best.x, p.n_free * sizeof(double));
    assert_int_equal(plain->evaluations, watched->evaluations);
    /* Cancelled after 10 evaluations: DS_ECANCELLED, nothing allocated, and no more than the evaluations
       already started on the other thread run after the cancel. */
    memset(&w, 0, sizeof w);
    w.monotone = 1;
    atomic_init(&w.done, 0);
    w.cancel_after = 10;
    ds_design_result *r = (ds_design_result *)&w; /* must be overwritten with NULL */
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_design_run(&p, &r, &err), DS_ECANCELLED);
    assert_null(r);
    assert_string_equal(err.param, "design");
    assert_true(w.calls >= 10 && w.calls <= 10 + p.threads);
    free(plain);
    free(watched);
}

static void infeasible_targets_report_the_closest_design_and_the_conflict(void **state)
{
    (void)state;
    ds_design_problem p;
    ds_design_problem_init(&p);
    add_free(&p, "cs=500:8000");
    /* A soft car has low zeta, a firm one little overshoot: these two cannot hold together. */
    step_load(&p, "kerb", 0.05, 3.0);
    add_target(&p, "body.zeta", DS_DESIGN_LE, 0.15, 0.0);
    add_target(&p, "kerb.body.overshoot_pct", DS_DESIGN_LE, 40.0, 0.0);
    p.budget = 60;
    p.band = 0;
    ds_design_result *r = run_ok(&p);
    assert_int_equal(r->status, DS_EUNREACHABLE);
    assert_false(r->best.feasible);
    assert_true(r->conflict[0 * 2 + 1] && r->conflict[1 * 2 + 0]);
    assert_false(r->alone_unmet[0] || r->alone_unmet[1]);
    assert_true(r->best.margin[0] < 0.0 || r->best.margin[1] < 0.0);
    free(r);
}

static void errors_name_the_bad_input(void **state)
{
    (void)state;
    ds_error err;
    ds_doe_factor f;
    ds_error_clear(&err);
    assert_int_equal(ds_design_free_parse("cs=800:500", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "cs"));
    ds_error_clear(&err);
    assert_int_equal(ds_design_free_parse("cz=500:800", DS_MODEL_QUARTER2, &f, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "cz"));
    /* unknown metric: the close ones are listed */
    ds_design_problem p;
    ds_design_problem_init(&p);
    step_load(&p, "kerb", 0.05, 3.0);
    ds_model model;
    const char *names[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    ds_metric_context c = context(&p, &model, names, roads);
    ds_design_metric m;
    ds_error_clear(&err);
    assert_int_equal(ds_metric_grammar_parse("body.zeat", &c, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "body.zeta"));
    ds_error_clear(&err);
    assert_int_equal(ds_metric_grammar_parse("kerb.body.overshot_pct", &c, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "body.overshoot_pct"));
    ds_error_clear(&err);
    assert_int_equal(ds_metric_grammar_parse("kerb.ride.aw", &c, &m, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "ride"));
    /* `=` with no tolerance that no design in the box meets: DS_EINVAL naming it */
    ds_design_problem q;
    ds_design_problem_init(&q);
    add_free(&q, "cs=500:1000");
    add_target(&q, "body.zeta", DS_DESIGN_EQ, 0.6, 0.0);
    q.budget = 30;
    ds_design_result *r = NULL;
    ds_error_clear(&err);
    assert_int_equal(ds_design_run(&q, &r, &err), DS_EINVAL);
    assert_null(r);
    assert_non_null(strstr(err.msg, "body.zeta = 0.6"));
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_sanity_body_zeta_matches_an_independent_quartic_root),
        cmocka_unit_test(recovery_of_a_known_knee_curve_from_its_metrics),
        cmocka_unit_test(optimum_is_no_worse_than_the_best_feasible_grid_point),
        cmocka_unit_test(band_corner_curves_read_back_from_spec_csv_meet_every_target),
        cmocka_unit_test(robust_nominal_has_a_band_every_corner_meets_and_a_wider_one_breaks),
        cmocka_unit_test(json_is_the_same_for_one_and_two_threads),
        cmocka_unit_test(result_does_not_depend_on_the_thread_count),
        cmocka_unit_test(a_watched_design_counts_its_evaluations_and_stops_when_cancelled),
        cmocka_unit_test(infeasible_targets_report_the_closest_design_and_the_conflict),
        cmocka_unit_test(errors_name_the_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
