/* cmd_design.c: `dampspec design`: from the responses wanted to the damper curve and its specification:
 * free variables in a box, targets METRIC OP VALUE, an objective (or none: every `=` driven to its
 * value, or a Pareto front), searched by NLopt on exact simulations; then the spec rows with their
 * tolerance band, checked on the band's corner curves. Exit 3 when the targets cannot all be met.
 * SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <dampspec/damper_spec.h>
#include <dampspec/design.h>
#include <dampspec/design_io.h>
#include <dampspec/metric.h>

#include "args.h"
#include "commands.h"
#include "options.h"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: dampspec design [MODEL] [--base DAMPER] --free NAME=LO:HI ... --target 'METRIC OP VALUE' ...\n"
            "                       [--minimize METRIC | --maximize METRIC | --pareto METRIC1,METRIC2 [--points N]]\n"
            "                       [--load NAME=CASE ... | INPUT] [--spec-velocities LIST] [--seed N]\n"
            "                       [--budget EVALS] [--threads N] [--json] [-o DIR]\n\n"
            "Finds the damper curve (and vehicle parameters, if free) that meets every target, searched on\n"
            "exact simulations: a scrambled Sobol start set over the box, then NLopt COBYLA from the best\n"
            "starts. Every number reported is the exact simulation of the final curve on every load case.\n\n"
            "  --base DAMPER          the curve the free variables act on, as a SPEC (2113.62,\n"
            "                         rebound:3000,1200,0.1/compression:1500,600,0.1); or --cs/--rebound/...\n"
            "  --free NAME=LO:HI      a free variable in the box [LO, HI]: cs (linear slope), ls, hs, knee\n"
            "                         (both directions), ls_rebound ls_compression hs_rebound hs_compression\n"
            "                         knee_rebound knee_compression, ratio, and every MODEL parameter (ms ks ...)\n"
            "  --target 'M OP V'      OP one of <= >= =; '=' holds within +- 0.5 %% unless '+- X%%' follows\n"
            "                         ('body.zeta = 0.3 +- 1%%'). Without an objective every '=' is driven to its\n"
            "                         value (1e-7 relative) and the residual reported.\n"
            "  metrics M:             [LOAD.]CHANNEL.KEY[@LO:HI] as in dampspec doe --help (step metrics, band\n"
            "                         time_rms / spectral_rms / peak, rms, max_abs), LOAD the --load name (may\n"
            "                         be left out with one load case); MODE.zeta | MODE.f_n | MODE.omega_n of the\n"
            "                         car linearised at v = 0 (body, wheel_hop; half cars bounce, roll, ...)\n"
            "  --minimize M, --maximize M   an objective; --pareto M1,M2 [--points N]: N designs (default 10)\n"
            "                         on the front minimising both (epsilon-constraint)\n"
            "  --load NAME=CASE       a load case (grammar below); or one INPUT (--step / --sweep ...), named\n"
            "                         after its kind (step, sweep, profile). A sweep without duration= records\n"
            "                         T + 30 time constants of each run's slowest mode.\n"
            "  --spec-velocities LIST spec velocities [m/s] (default 0.05,0.1,0.2,0.3,0.5,1.0); the curve's\n"
            "                         knees are added as rows so the table through the rows is the curve\n"
            "  --seed N (default 1), --budget EVALS (default 600 search evaluations), --threads N (0 = every\n"
            "                         core; the result does not depend on it)\n"
            "  -o DIR                 writes DIR/design.json, DIR/spec.csv (velocity, force, force_min,\n"
            "                         force_max; --damper-table DIR/spec.csv reads the nominal curve,\n"
            "                         DIR/spec.csv:force_min and :force_max the band's curves), DIR/spec.png and\n"
            "                         .svg (F-v with the band), and with --pareto DIR/pareto.png/.svg\n"
            "  --json                 one JSON document: free, targets, objective, damper, spec, band, pareto,\n"
            "                         solver, verification (and infeasible when no design meets the targets)\n\n"
            "The band: one relative half-width per direction, the widest for which every target holds on all\n"
            "four corner curves (rebound min|max x compression min|max), each simulated exactly.\n"
            "Exit status 3: the targets cannot all be met; the closest design, each target's violation and the\n"
            "conflicting pairs are printed.\n\n");
    cli_help_common(out, 1);
    cli_help_load(out);
}

/* "METRIC OP VALUE [+- X%]" (design_io.h) */
static int parse_target(const char *text, const ds_metric_context *ctx, ds_design_target *t)
{
    ds_error err;
    ds_error_clear(&err);
    if (ds_design_target_parse("--target", text, ctx, t, &err) != DS_OK) {
        return cli_error(&err, 2);
    }
    return 0;
}

static int parse_metric_flag(const char *flag, const char *text, const ds_metric_context *ctx, ds_design_metric *m)
{
    ds_error err;
    ds_error_clear(&err);
    if (ds_metric_grammar_parse(text, ctx, m, &err) != DS_OK) {
        char pre[300];
        snprintf(pre, sizeof pre, "%s %s", flag, text);
        ds_error_prefix(&err, pre);
        return cli_error(&err, 2);
    }
    return 0;
}

static int parse_velocities(const char *text, ds_design_problem *p)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", text);
    size_t n = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        char *end = NULL;
        errno = 0;
        double v = strtod(tok, &end);
        if (end == tok || *end != '\0' || errno == ERANGE || !(v > 0.0) || !isfinite(v) ||
            (n > 0 && !(v > p->spec_velocities[n - 1])) || n == DS_DESIGN_MAX_SPEC) {
            fprintf(stderr,
                    "dampspec: error: --spec-velocities %s: accepted 1 to %d increasing velocities > 0 (m/s), "
                    "separated by ','\n",
                    text, DS_DESIGN_MAX_SPEC);
            return 2;
        }
        p->spec_velocities[n++] = v;
    }
    if (n == 0) {
        fprintf(stderr, "dampspec: error: --spec-velocities '%s': give at least one velocity (m/s)\n", text);
        return 2;
    }
    p->n_spec = n;
    return 0;
}

static void print_text(const ds_design_problem *p, const ds_design_result *r, const char *dir)
{
    char spec[512], shown[512];
    ds_damper_spec_format(&r->best.damper, spec, sizeof spec);
    cli_display_numbers(spec, shown, sizeof shown);
    printf("design %s: %s\n", r->status == DS_OK ? "found" : "NOT FEASIBLE (closest design below)", shown);
    printf("\nfree variable             low            high  value (optimum)\n");
    for (size_t k = 0; k < p->n_free; k++) {
        char name[64];
        snprintf(name, sizeof name, "%s [%s]", p->free[k].name, p->free[k].unit[0] ? p->free[k].unit : "-");
        printf("%-20s %12.6g %15.6g %15.10g\n", name, p->free[k].low, p->free[k].high, r->best.x[k]);
    }
    if (p->n_targets > 0) {
        printf("\ntarget (achieved and margin of the design; binding at the optimum)\n");
        printf("                                            op        value        achieved          margin  binding\n");
        for (size_t i = 0; i < p->n_targets; i++) {
            const ds_design_target *t = &p->targets[i];
            char opv[32];
            if (t->op == DS_DESIGN_EQ) {
                snprintf(opv, sizeof opv, "= (+-%.3g%%)", 100.0 * t->tol_rel);
            } else {
                snprintf(opv, sizeof opv, "%s", ds_design_op_text(t->op));
            }
            char name[160];
            snprintf(name, sizeof name, "%s%s%s%s", t->metric.name, t->metric.unit[0] ? " [" : "", t->metric.unit,
                     t->metric.unit[0] ? "]" : "");
            printf("%-43s %-11s %10.6g %15.10g %15.6g  %s%s\n", name, opv, t->value, r->best.target_value[i],
                   r->best.margin[i], r->binding[i] ? "yes" : "no", r->best.margin[i] >= 0.0 ? "" : "  VIOLATED");
        }
    }
    if (p->goal == DS_DESIGN_MINIMIZE || p->goal == DS_DESIGN_MAXIMIZE) {
        printf("\nobjective: %s %s = %.10g %s\n", p->goal == DS_DESIGN_MINIMIZE ? "minimize" : "maximize",
               p->objective[0].name, r->best.objective_value[0], p->objective[0].unit);
    } else if (p->goal == DS_DESIGN_FEASIBLE && isfinite(r->eq_residual)) {
        printf("\n'=' targets driven to their values: largest relative residual %.3g\n", r->eq_residual);
    }
    if (p->goal == DS_DESIGN_PARETO) {
        printf("\nPareto front (%zu points; the design above is the middle one):\n", r->n_pareto);
        printf("  %-28s %-28s %s\n", p->objective[0].name, p->objective[1].name, "damper");
        for (size_t k = 0; k < r->n_pareto; k++) {
            char sp[512], sh[512];
            ds_damper_spec_format(&r->pareto[k].damper, sp, sizeof sp);
            cli_display_numbers(sp, sh, sizeof sh);
            printf("  %-28.8g %-28.8g %s%s\n", r->pareto[k].objective_value[0], r->pareto[k].objective_value[1], sh,
                   r->pareto[k].feasible ? "" : "  (infeasible)");
        }
    }
    if (r->status != DS_OK) {
        printf("\n");
        for (size_t i = 0; i < p->n_targets; i++) {
            if (r->alone_unmet[i]) {
                printf("no design in the box meets %s %s %g even alone\n", p->targets[i].metric.name,
                       ds_design_op_text(p->targets[i].op), p->targets[i].value);
            }
            for (size_t j = i + 1; j < p->n_targets; j++) {
                if (r->conflict[i * p->n_targets + j]) {
                    printf("conflict: %s and %s are each met by some design, never both\n", p->targets[i].metric.name,
                           p->targets[j].metric.name);
                }
            }
        }
    }
    if (r->n_spec > 0) {
        printf("\nspecification (force band: rebound -%.3g/+%.3g %%, compression -%.3g/+%.3g %%%s; corner curves %s):\n",
               100.0 * r->band[0], 100.0 * r->band[1], 100.0 * r->band[2], 100.0 * r->band[3],
               r->band_limited ? "" : ", the search's cap",
               r->corners_ok ? "meet every target (exact simulation)" : "DO NOT all meet the targets");
        printf("  limited by: rebound softer %s, harder %s; compression softer %s, harder %s\n",
               ds_design_band_limit_text(p, r, 0), ds_design_band_limit_text(p, r, 1),
               ds_design_band_limit_text(p, r, 2), ds_design_band_limit_text(p, r, 3));
        if (r->nominal_scale[0] != 1.0 || r->nominal_scale[1] != 1.0) {
            char os[512], osh[512];
            ds_damper_spec_format(&r->optimum.damper, os, sizeof os);
            cli_display_numbers(os, osh, sizeof osh);
            printf("  nominal: the optimum %s moved into the band (rebound forces x%.5g, compression x%.5g", osh,
                   r->nominal_scale[0], r->nominal_scale[1]);
            if (isfinite(r->objective_loss)) {
                printf("; objective %+.3g %% against the optimum, at most +%.3g %%", 100.0 * r->objective_loss,
                       100.0 * DS_DESIGN_ROBUST_LOSS);
            }
            printf(")\n");
        }
        printf("  v [m/s]    rebound F [N]        min        max   compression F [N]        min        max\n");
        for (size_t i = 0; i < r->n_spec; i++) {
            const ds_design_spec_row *s = &r->spec[i];
            printf("  %-8.4g %14.6g %10.6g %10.6g %19.6g %10.6g %10.6g%s\n", s->velocity, s->rebound, s->rebound_min,
                   s->rebound_max, s->compression, s->compression_min, s->compression_max,
                   s->is_knee ? "  (knee)" : "");
        }
    }
    printf("\nsolver: %s, %zu exact evaluations (%zu for the band), %.3g s, seed %lu\n", r->algorithm, r->evaluations,
           r->band_evaluations, r->wall_s, p->seed);
    if (dir != NULL) {
        printf("wrote %s/design.json, %s/spec.csv, %s/spec.png, %s/spec.svg%s\n", dir, dir, dir, dir,
               p->goal == DS_DESIGN_PARETO ? ", pareto.png, pareto.svg" : "");
    }
}

static int write_outputs(const char *dir, const ds_design_problem *p, const ds_design_result *r)
{
    char path[1024];
    json_t *root = ds_design_json(p, r);
    char *text = root ? json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(root);
    snprintf(path, sizeof path, "%s/design.json", dir);
    if (text == NULL) {
        fprintf(stderr, "dampspec: error: out of memory writing %s\n", path);
        return 1;
    }
    size_t tl = strlen(text);
    char *with_nl = realloc(text, tl + 2);
    if (with_nl != NULL) {
        with_nl[tl] = '\n';
        with_nl[tl + 1] = '\0';
        text = with_nl;
    }
    int rc = cli_write_text(path, text);
    if (rc == 0 && r->n_spec > 0) {
        snprintf(path, sizeof path, "%s/spec.csv", dir);
        rc = cli_write_text(path, ds_design_spec_csv(p, r));
    }
    ds_error err;
    ds_error_clear(&err);
    for (int f = 0; rc == 0 && f < 2 && r->n_spec > 0; f++) {
        ds_plot_format fmt = f == 0 ? DS_PLOT_PNG : DS_PLOT_SVG;
        snprintf(path, sizeof path, "%s/spec.%s", dir, ds_plot_format_ext(fmt));
        if (ds_design_plot_band(r, path, fmt, &err) != DS_OK) {
            rc = cli_error(&err, 1);
        }
    }
    for (int f = 0; rc == 0 && f < 2 && r->n_pareto > 0; f++) {
        ds_plot_format fmt = f == 0 ? DS_PLOT_PNG : DS_PLOT_SVG;
        snprintf(path, sizeof path, "%s/pareto.%s", dir, ds_plot_format_ext(fmt));
        if (ds_design_plot_pareto(p, r, path, fmt, &err) != DS_OK) {
            rc = cli_error(&err, 1);
        }
    }
    return rc;
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "base", .value = "DAMPER", .kind = CLI_TEXT},
    {.name = "free", .value = "NAME=LO:HI", .kind = CLI_TEXT},
    {.name = "target", .value = "'METRIC OP VALUE'", .kind = CLI_TEXT},
    {.name = "minimize", .value = "METRIC", .kind = CLI_TEXT},
    {.name = "maximize", .value = "METRIC", .kind = CLI_TEXT},
    {.name = "pareto", .value = "METRIC1,METRIC2", .kind = CLI_TEXT},
    {.name = "points", .value = "N", .kind = CLI_TEXT},
    {.name = "load", .value = "NAME=CASE", .kind = CLI_TEXT},
    {.name = "seed", .value = "N", .kind = CLI_TEXT},
    {.name = "spec-velocities", .value = "LIST", .kind = CLI_TEXT},
    {.name = "budget", .value = "EVALS", .kind = CLI_TEXT},
    {.name = "threads", .value = "N", .kind = CLI_TEXT},
};

int cmd_design(int argc, char **argv)
{
    cli_command_begin("design", own_options, sizeof own_options / sizeof own_options[0], NULL);
    cli_common c;
    cli_common_init(&c);
    static ds_design_problem p;
    ds_design_problem_init(&p);
    const char **free_text = calloc((size_t)argc + 1, sizeof *free_text);
    const char **target_text = calloc((size_t)argc + 1, sizeof *target_text);
    const char **load_text = calloc((size_t)argc + 1, sizeof *load_text);
    size_t n_free = 0, n_targets = 0, n_loads = 0;
    const char *base_text = NULL, *objective_text = NULL, *objective_flag = NULL, *vel_text = NULL, *dir = NULL;
    size_t threads = 0, seed = 1, budget = p.budget, points = p.pareto_points;
    int duration_given = 0;
    int rc = free_text && target_text && load_text ? 0 : 1;
    if (rc != 0) {
        fprintf(stderr, "dampspec: error: out of memory for the command line\n");
    }
    static const char *const once[] = {"--base",    "--minimize", "--maximize", "--pareto", "--points", "--seed",
                                       "--budget",  "--threads",  "--spec-velocities", "-o", NULL};
    if (rc == 0) {
        rc = cli_refuse_repeats(argc, argv, once);
    }
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            free(free_text);
            free(target_text);
            free(load_text);
            return 0;
        }
        static const char *const own[] = {"--free",   "--target", "--load",   "--base",   "--minimize",
                                          "--maximize", "--pareto", "--points", "--seed",   "--budget",
                                          "--threads", "--spec-velocities", "-o", NULL};
        int is_own = 0;
        for (size_t k = 0; own[k]; k++) {
            is_own |= strcmp(arg, own[k]) == 0;
        }
        if (is_own) {
            if (i + 1 >= argc) {
                fprintf(stderr, "dampspec: error: %s needs a value (see dampspec design --help)\n", arg);
                rc = 2;
                break;
            }
            const char *value = argv[i + 1];
            if (strcmp(arg, "--free") == 0) {
                free_text[n_free++] = value;
            } else if (strcmp(arg, "--target") == 0) {
                target_text[n_targets++] = value;
            } else if (strcmp(arg, "--load") == 0) {
                load_text[n_loads++] = value;
            } else if (strcmp(arg, "--base") == 0) {
                base_text = value;
            } else if (strcmp(arg, "--minimize") == 0 || strcmp(arg, "--maximize") == 0 ||
                       strcmp(arg, "--pareto") == 0) {
                if (objective_flag != NULL) {
                    fprintf(stderr,
                            "dampspec: error: %s and %s are alternatives: give one objective (--minimize, "
                            "--maximize or --pareto)\n",
                            objective_flag, arg);
                    rc = 2;
                    break;
                }
                objective_flag = arg;
                objective_text = value;
            } else if (strcmp(arg, "--points") == 0) {
                rc = cli_parse_size("--points", value, &points);
            } else if (strcmp(arg, "--seed") == 0) {
                rc = cli_parse_size("--seed", value, &seed);
            } else if (strcmp(arg, "--budget") == 0) {
                rc = cli_parse_size("--budget", value, &budget);
            } else if (strcmp(arg, "--threads") == 0) {
                rc = cli_parse_threads(value, &threads);
            } else if (strcmp(arg, "--spec-velocities") == 0) {
                vel_text = value;
            } else {
                dir = value;
            }
            i += 2;
            continue;
        }
        static const char *const duration_flag[] = {"duration", NULL};
        duration_given |= cli_flag_in(arg, duration_flag);
        rc = cli_take_common_or_fail(&c, "design", argc, argv, &i);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    ds_error err;
    ds_error_clear(&err);
    /* base damper */
    p.vehicle = c.vehicle;
    p.base = c.damper;
    if (rc == 0 && base_text != NULL) {
        if (c.damper_given) {
            fprintf(stderr, "dampspec: error: --base and --cs/--rebound/--compression/--damper-table are alternatives: "
                            "give the base damper once\n");
            rc = 2;
        } else if (ds_damper_spec_parse(base_text, &p.base, &err) != DS_OK) {
            char pre[300];
            snprintf(pre, sizeof pre, "--base %s", base_text);
            ds_error_prefix(&err, pre);
            rc = cli_error(&err, 2);
        }
    }
    if (rc == 0 && n_free == 0) {
        fprintf(stderr, "dampspec: error: design needs at least one --free NAME=LO:HI (e.g. --free cs=500:8000)\n");
        rc = 2;
    }
    if (rc == 0 && n_free > DS_DESIGN_MAX_FREE) {
        fprintf(stderr, "dampspec: error: %zu --free variables: accepted 1 to %d\n", n_free, DS_DESIGN_MAX_FREE);
        rc = 2;
    }
    for (size_t k = 0; rc == 0 && k < n_free; k++) {
        if (ds_design_free_parse(free_text[k], c.vehicle.kind, &p.free[k], &err) != DS_OK) {
            char pre[300];
            snprintf(pre, sizeof pre, "--free %s", free_text[k]);
            ds_error_prefix(&err, pre);
            rc = cli_error(&err, 2);
        }
    }
    p.n_free = n_free;
    if (rc == 0 && ds_doe_factors_check(p.free, p.n_free, &err) != DS_OK) {
        ds_error_prefix(&err, "--free");
        rc = cli_error(&err, 2);
    }
    if (rc == 0) {
        /* the base must accept the free variables */
        double x[DS_DESIGN_MAX_FREE];
        ds_vehicle v;
        ds_damper d;
        for (size_t k = 0; k < p.n_free; k++) {
            x[k] = 0.5 * (p.free[k].low + p.free[k].high);
        }
        if (ds_doe_apply(p.free, p.n_free, x, &p.vehicle, &p.base, &v, &d, &err) != DS_OK) {
            ds_error_prefix(&err, "--free");
            rc = cli_error(&err, 2);
        }
    }
    /* load cases */
    static cli_load loads[DS_DESIGN_MAX_LOADS];
    size_t n_parsed = 0;
    if (rc == 0 && n_loads > 0 && c.road_given) {
        fprintf(stderr, "dampspec: error: --load and --step/--sweep/--profile are alternatives: give every load case "
                        "as --load NAME=CASE, or one INPUT\n");
        rc = 2;
    }
    if (rc == 0 && n_loads > DS_DESIGN_MAX_LOADS) {
        fprintf(stderr, "dampspec: error: %zu load cases: accepted at most %d\n", n_loads, DS_DESIGN_MAX_LOADS);
        rc = 2;
    }
    if (rc == 0 && c.road_given) {
        snprintf(p.loads[0].name, sizeof p.loads[0].name, "%s",
                 c.road.kind == DS_ROAD_STEP ? "step" : c.road.kind == DS_ROAD_SWEEP ? "sweep" : "profile");
        p.loads[0].road = c.road;
        p.loads[0].sim = c.sim;
        if (c.road.kind == DS_ROAD_SWEEP && !duration_given) {
            p.loads[0].sim.duration = DS_METRICS_DURATION_AUTO;
        }
        p.n_loads = 1;
    }
    for (size_t k = 0; rc == 0 && k < n_loads; k++) {
        rc = cli_parse_load(&c, load_text[k], &loads[k]);
        if (rc != 0) {
            break;
        }
        n_parsed++;
        for (size_t e = 0; e < k; e++) {
            if (strcmp(loads[e].name, loads[k].name) == 0) {
                fprintf(stderr, "dampspec: error: --load %s: the name '%s' is given twice\n", load_text[k],
                        loads[k].name);
                rc = 2;
            }
        }
        _Static_assert(sizeof p.loads[k].name == sizeof loads[k].name, "load-case names of one size");
        memcpy(p.loads[k].name, loads[k].name, sizeof p.loads[k].name);
        p.loads[k].road = loads[k].road;
        p.loads[k].sim = loads[k].sim;
        if (loads[k].road.kind == DS_ROAD_SWEEP && !loads[k].duration_given && !duration_given) {
            p.loads[k].sim.duration = DS_METRICS_DURATION_AUTO;
        }
        p.n_loads = k + 1;
    }
    /* metrics */
    const char *names[DS_DESIGN_MAX_LOADS];
    ds_road roads[DS_DESIGN_MAX_LOADS];
    for (size_t k = 0; k < p.n_loads; k++) {
        names[k] = p.loads[k].name;
        roads[k] = p.loads[k].road;
    }
    ds_metric_context ctx = {&c.model, &p.base, names, roads, p.n_loads, 1, 1};
    if (rc == 0 && n_targets > DS_DESIGN_MAX_TARGETS) {
        fprintf(stderr, "dampspec: error: %zu targets: accepted at most %d\n", n_targets, DS_DESIGN_MAX_TARGETS);
        rc = 2;
    }
    for (size_t i = 0; rc == 0 && i < n_targets; i++) {
        rc = parse_target(target_text[i], &ctx, &p.targets[i]);
    }
    p.n_targets = n_targets;
    if (rc == 0 && objective_flag != NULL) {
        if (strcmp(objective_flag, "--pareto") == 0) {
            p.goal = DS_DESIGN_PARETO;
            const char *comma = strchr(objective_text, ',');
            char first[256];
            if (comma == NULL || comma == objective_text || comma[1] == '\0' ||
                (size_t)(comma - objective_text) >= sizeof first) {
                fprintf(stderr, "dampspec: error: --pareto %s: expected METRIC1,METRIC2\n", objective_text);
                rc = 2;
            } else {
                memcpy(first, objective_text, (size_t)(comma - objective_text));
                first[comma - objective_text] = '\0';
                rc = parse_metric_flag("--pareto", first, &ctx, &p.objective[0]);
                if (rc == 0) {
                    rc = parse_metric_flag("--pareto", comma + 1, &ctx, &p.objective[1]);
                }
            }
        } else {
            p.goal = strcmp(objective_flag, "--minimize") == 0 ? DS_DESIGN_MINIMIZE : DS_DESIGN_MAXIMIZE;
            rc = parse_metric_flag(objective_flag, objective_text, &ctx, &p.objective[0]);
        }
    }
    if (rc == 0 && vel_text != NULL) {
        rc = parse_velocities(vel_text, &p);
    }
    for (size_t i = 0; rc == 0 && i < p.n_targets; i++) {
        if (p.targets[i].metric.kind == DS_DMETRIC_RUN) {
            rc = cli_check_nyquist(&p.targets[i].metric.run, 1, p.loads[p.targets[i].metric.load].sim.rate);
        }
    }
    p.seed = (unsigned long)seed;
    p.budget = budget;
    p.threads = (unsigned)threads;
    p.pareto_points = points;
    if (rc == 0 && ds_design_check(&p, &err) != DS_OK) {
        rc = cli_error(&err, 2);
    }
    if (rc == 0 && dir != NULL) {
        struct stat sb;
        if (stat(dir, &sb) != 0) {
            if (mkdir(dir, 0777) != 0) {
                fprintf(stderr, "dampspec: error: -o %s: the folder cannot be created: %s\n", dir, strerror(errno));
                rc = 2;
            }
        } else if (!S_ISDIR(sb.st_mode)) {
            fprintf(stderr, "dampspec: error: -o %s: not a folder\n", dir);
            rc = 2;
        }
    }
    ds_design_result *r = NULL;
    if (rc == 0) {
        ds_status st = ds_design_run(&p, &r, &err);
        if (st != DS_OK) {
            rc = cli_error(&err, (st == DS_EINVAL || st == DS_ETOOBIG) ? 2 : 1);
        }
    }
    if (rc == 0 && dir != NULL) {
        rc = write_outputs(dir, &p, r);
    }
    if (rc == 0) {
        if (c.json) {
            json_t *root = ds_design_json(&p, r);
            rc = cli_print_json(root);
            json_decref(root);
        } else {
            print_text(&p, r, dir);
        }
        if (rc == 0 && r->status != DS_OK) {
            fprintf(stderr, "dampspec: error: the targets cannot all be met: the closest design, the violations and the conflicts are shown (exit 3)\n");
            rc = 3;
        }
    }
    free(r);
    for (size_t k = 0; k < n_parsed; k++) {
        cli_load_free(&loads[k]);
    }
    free(free_text);
    free(target_text);
    free(load_text);
    cli_common_free(&c);
    return rc;
}
