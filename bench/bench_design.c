/* bench_design.c: wall time of a 6-variable design with three targets on the thesis car, a step and a
 * sweep load case (issue 15's aim: under 30 s on two cores), median of 3 runs on 2 threads; then the
 * optimality check of a two-variable problem against a large (21 x 21) grid of exact runs.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dampspec/damper_spec.h>
#include <dampspec/design.h>
#include <dampspec/metric.h>

#include "bench_timer.h"

static void parse_metric(ds_design_problem *p, const char *text, ds_design_metric *m)
{
    ds_model model;
    ds_model_build(&model, &p->vehicle, NULL);
    const char *names[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    for (size_t k = 0; k < p->n_loads; k++) {
        names[k] = p->loads[k].name;
        roads[k] = p->loads[k].road;
    }
    ds_metric_context c = {&model, &p->base, names, roads, p->n_loads, 1, 0};
    ds_error err;
    if (ds_metric_grammar_parse(text, &c, m, &err) != DS_OK) {
        fprintf(stderr, "bench_design: %s\n", err.msg);
        exit(1);
    }
}

static void target(ds_design_problem *p, const char *metric, ds_design_op op, double v, double tol)
{
    ds_design_target *t = &p->targets[p->n_targets++];
    memset(t, 0, sizeof *t);
    parse_metric(p, metric, &t->metric);
    t->op = op;
    t->value = v;
    t->tol_rel = tol > 0.0 ? tol : DS_DESIGN_EQ_TOL_DEFAULT;
    t->tol_given = tol > 0.0;
}

static void free_var(ds_design_problem *p, const char *text)
{
    if (ds_design_free_parse(text, p->vehicle.kind, &p->free[p->n_free++], NULL) != DS_OK) {
        exit(1);
    }
}

int main(void)
{
    ds_design_problem p;
    ds_design_problem_init(&p);
    ds_damper_spec_parse("rebound:3000,1200,0.1/compression:1500,600,0.1", &p.base, NULL);
    free_var(&p, "ls_rebound=1500:6000");
    free_var(&p, "ls_compression=700:3000");
    free_var(&p, "hs_rebound=400:2500");
    free_var(&p, "hs_compression=200:1500");
    free_var(&p, "knee_rebound=0.05:0.2");
    free_var(&p, "knee_compression=0.05:0.2");
    ds_design_load *l = &p.loads[p.n_loads++];
    snprintf(l->name, sizeof l->name, "kerb");
    ds_road_step(&l->road, 0.05, 0.0, NULL);
    ds_sim_options_default(&l->sim);
    l->sim.duration = 3.0;
    l = &p.loads[p.n_loads++];
    snprintf(l->name, sizeof l->name, "sweep");
    ds_road_sweep(&l->road, 0.5, 15.0, 30.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.15, NULL);
    ds_sim_options_default(&l->sim);
    l->sim.duration = DS_METRICS_DURATION_AUTO;
    target(&p, "kerb.body.overshoot_pct", DS_DESIGN_LE, 35.0, 0.0);
    target(&p, "sweep.wheel_displacement.time_rms@8:15", DS_DESIGN_LE, 0.0025, 0.0);
    target(&p, "body.zeta", DS_DESIGN_EQ, 0.3, 0.02);
    p.budget = 600;
    p.threads = 2;
    double t[3], cpu[3];
    ds_design_result *r = NULL;
    for (int k = 0; k < 3; k++) {
        ds_error err;
        struct timespec c0, c1;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
        double t0 = bench_now();
        if (ds_design_run(&p, &r, &err) != DS_OK) {
            fprintf(stderr, "bench_design: %s\n", err.msg);
            return 1;
        }
        t[k] = bench_now() - t0;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
        cpu[k] = (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
        if (k < 2) {
            free(r);
        }
    }
    char spec[512];
    ds_damper_spec_format(&r->best.damper, spec, sizeof spec);
    printf("design, 6 variables, 3 targets (kerb step 3 s, sweep 0.5-15 Hz 30 s at 0.15 m/s), 2 threads:\n");
    printf("  median %.2f s wall of 3 (aim < 30 s), %.2f s CPU (on a loaded machine wall exceeds CPU / 2),\n"
           "  %zu exact evaluations (%zu for the band), %s\n",
           bench_median(t, 3), bench_median(cpu, 3), r->evaluations, r->band_evaluations,
           r->status == DS_OK ? "feasible" : "NOT feasible");
    printf("  curve %s, band rebound -%.3g/+%.3g %%, compression -%.3g/+%.3g %%\n", spec, 100 * r->band[0],
           100 * r->band[1], 100 * r->band[2], 100 * r->band[3]);
    free(r);

    /* Optimality against a large grid: minimise the kerb's peak body acceleration with ls, hs free under
     * overshoot <= 30 %. */
    ds_design_problem q;
    ds_design_problem_init(&q);
    ds_damper_spec_parse("rebound:3000,1200,0.1/compression:1500,600,0.1", &q.base, NULL);
    free_var(&q, "ls=1500:5000");
    free_var(&q, "hs=400:2500");
    q.loads[0] = p.loads[0];
    q.n_loads = 1;
    target(&q, "kerb.body.overshoot_pct", DS_DESIGN_LE, 30.0, 0.0);
    q.goal = DS_DESIGN_MINIMIZE;
    parse_metric(&q, "kerb.body.peak_acceleration", &q.objective[0]);
    q.budget = 240;
    q.threads = 2;
    q.band = 0;
    ds_design_result *s = NULL;
    if (ds_design_run(&q, &s, NULL) != DS_OK) {
        return 1;
    }
    double best = INFINITY;
    const int N = 21;
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) {
            double x[2] = {1500.0 + 3500.0 * i / (N - 1), 400.0 + 2100.0 * j / (N - 1)};
            ds_design_point pt;
            if (ds_design_evaluate(&q, x, &pt, NULL) == DS_OK && pt.target_value[0] <= 30.0) {
                best = fmin(best, pt.objective_value[0]);
            }
        }
    }
    printf("optimality, 2 variables: design %.9g m/s^2 vs best feasible of a %dx%d grid %.9g (design %s)\n",
           s->best.objective_value[0], N, N, best, s->best.objective_value[0] <= best ? "no worse" : "WORSE");
    free(s);
    return 0;
}
