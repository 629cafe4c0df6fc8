/* cmd_match.c: `dampspec match`: the spring and damper a heavier or lighter car needs to keep the
 * reference body response (thesis 3.1, 3.3.1, 4.1; issue 5), both cars' modes, the wheel-hop shift, and
 * with --verify the body and wheel displacement differences on a step and a sine sweep.
 * Exit status 3 when the 2-DoF target cannot be reached (distinct from bad flags, 2).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/budget.h>
#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/match.h>

#include "args.h"
#include "commands.h"
#include "options.h"

#define TWO_PI 6.283185307179586
#define VERIFY_STEP 0.05    /* thesis 3.3.1: 0.05 m step */
#define VERIFY_SWEEP_F0 0.1 /* thesis 2.5.2: 0.1 .. 20 Hz over 200 s */
#define VERIFY_SWEEP_F1 20.0
#define VERIFY_SWEEP_T 200.0
#define VERIFY_SWEEP_V 0.1  /* constant road velocity amplitude [m/s]: decaying displacement */
#define VERIFY_RING_OUT 3.0 /* s recorded after the sweep ends */

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec match [MODEL] [DAMPER] (--new-ms M | --mass-ratio R) [--method 1dof|2dof]\n"
                 "                      [--verify [INPUT]] [--json]\n\n"
                 "Spring rate and damping that give a car of another sprung mass the reference body response.\n"
                 "  1dof: k' = k r, c' = c r with r = m'/m (thesis eq. 4.1): exact for quarter1.\n"
                 "  2dof: k', c' such that the body pole pair (half cars: bounce) equals the reference's, solved\n"
                 "        by a root finder from the 1dof answer (default). Half cars scale the body inertia with\n"
                 "        the mass (same radius of gyration) and every spring alike.\n"
                 "  A knee or table curve is scaled by the low-speed gain c_LS'/c_LS, every slope alike (eq. 3.9),\n"
                 "  knees kept.\n\n"
                 "  --new-ms M         new sprung mass [kg] (half cars: the body mass m)\n"
                 "  --mass-ratio R     new sprung mass / reference, > 0\n"
                 "  --method 1dof|2dof (default 2dof)\n"
                 "  --mode bounce|pitch|roll  the body pole pair kept (default bounce; pitch: half-pitch and full,\n"
                 "                     roll: half-roll and full)\n"
                 "  --verify           simulate both cars on a 0.05 m step (--duration, default 5 s) and on a log\n"
                 "                     sweep 0.1..20 Hz over 200 s at 0.1 m/s road velocity (203 s recorded), at\n"
                 "                     --rate; a --step or --sweep given replaces that case, --profile adds one.\n"
                 "                     Reports RMS and peak of x_new(t) - x_ref(t), absolute [m] and relative to\n"
                 "                     the reference's RMS and peak.\n"
                 "  --json             one JSON object on stdout\n\n"
                 "Exit status: 0 ok, 2 bad input, 3 target unreachable (closest reachable pair in the message).\n\n");
    cli_help_common(out, 1);
}

/* The spring parameter names of a kind for output: quarter "ks", half-roll "k", half-pitch "k1", "k2". */
static size_t spring_names(ds_model_kind kind, const char *names[2])
{
    switch (kind) {
    case DS_MODEL_HALF_ROLL:
        names[0] = "k";
        return 1;
    case DS_MODEL_HALF_PITCH:
        names[0] = "k1";
        names[1] = "k2";
        return 2;
    case DS_MODEL_FULL:
        names[0] = "k-front";
        names[1] = "k-rear";
        return 2;
    default:
        names[0] = "ks";
        return 1;
    }
}

static double get_param(const ds_vehicle *v, const char *name)
{
    double x = NAN;
    ds_vehicle_get(v, name, &x, NULL);
    return x;
}

typedef struct verify_case {
    const char *name;
    ds_road road;
    ds_sim_options opt;
    ds_match_verification v;
} verify_case;

/* The cases --verify runs (at most 3). */
static size_t verify_cases(const cli_common *c, verify_case cases[3])
{
    size_t n = 0;
    verify_case *s = &cases[n++];
    memset(s, 0, sizeof *s);
    s->name = "step";
    s->opt = c->sim;
    if (c->road_given && c->road.kind == DS_ROAD_STEP) {
        s->road = c->road;
    } else {
        ds_road_step(&s->road, VERIFY_STEP, 0.0, NULL);
    }
    verify_case *w = &cases[n++];
    memset(w, 0, sizeof *w);
    w->name = "sweep";
    w->opt = c->sim;
    if (c->road_given && c->road.kind == DS_ROAD_SWEEP) {
        w->road = c->road;
    } else {
        ds_road_sweep(&w->road, VERIFY_SWEEP_F0, VERIFY_SWEEP_F1, VERIFY_SWEEP_T, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY,
                      VERIFY_SWEEP_V, NULL);
    }
    /* A sweep is recorded to its end and a little beyond, whatever --duration says. */
    if (w->opt.duration < w->road.sweep_time + VERIFY_RING_OUT) {
        w->opt.duration = w->road.sweep_time + VERIFY_RING_OUT;
    }
    /* --excitation drives the default cases' wheels too. */
    s->road.excitation = w->road.excitation = c->road.excitation;
    s->road.excite_wheel = w->road.excite_wheel = c->road.excite_wheel;
    if (c->road_given && c->road.kind == DS_ROAD_PROFILE) {
        verify_case *p = &cases[n++];
        memset(p, 0, sizeof *p);
        p->name = "profile";
        p->road = c->road;
        p->opt = c->sim;
    }
    return n;
}

static int put(json_t *obj, const char *key, json_t *value)
{
    return value == NULL || json_object_set_new(obj, key, value) != 0;
}

static json_t *diff_json(const char *prefix, const ds_match_diff *d, json_t *obj)
{
    char key[64];
    int bad = 0;
    snprintf(key, sizeof key, "%s_channel", prefix);
    bad |= put(obj, key, json_string(d->channel ? d->channel : ""));
    snprintf(key, sizeof key, "%s_rms_diff", prefix);
    bad |= put(obj, key, ds_json_number(d->rms_diff));
    snprintf(key, sizeof key, "%s_rms_rel", prefix);
    bad |= put(obj, key, ds_json_number(d->rms_rel));
    snprintf(key, sizeof key, "%s_peak_diff", prefix);
    bad |= put(obj, key, ds_json_number(d->peak_diff));
    snprintf(key, sizeof key, "%s_peak_rel", prefix);
    bad |= put(obj, key, ds_json_number(d->peak_rel));
    snprintf(key, sizeof key, "%s_rms_ref", prefix);
    bad |= put(obj, key, ds_json_number(d->rms_ref));
    snprintf(key, sizeof key, "%s_peak_ref", prefix);
    bad |= put(obj, key, ds_json_number(d->peak_ref));
    return bad ? NULL : obj;
}

static json_t *car_json(const ds_vehicle *v, const ds_damper *d, const ds_modes *modes, int with_mass)
{
    json_t *o = json_object();
    if (o == NULL) {
        return NULL;
    }
    ds_model model;
    int bad = ds_model_build(&model, v, NULL) != DS_OK;
    const char *mass = ds_match_mass_name(v->kind);
    if (with_mass) {
        bad |= put(o, mass, ds_json_number(get_param(v, mass)));
    }
    const char *names[2];
    size_t ns = spring_names(v->kind, names);
    for (size_t i = 0; i < ns; i++) {
        bad |= put(o, names[i], ds_json_number(get_param(v, names[i])));
    }
    bad |= put(o, "cs", ds_json_number(ds_damper_linearised(d)));
    if (!bad) {
        bad |= put(o, "modes", cli_modes_array(&model, modes));
    }
    if (bad) {
        json_decref(o);
        return NULL;
    }
    return o;
}

static json_t *result_json(const ds_match_result *r, const verify_case cases[], size_t n_cases)
{
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    int bad = put(root, "method", json_string(ds_match_method_name(r->method)));
    bad |= put(root, "model", json_string(ds_model_kind_name(r->reference.kind)));
    bad |= put(root, "mass_ratio", ds_json_number(r->mass_ratio));
    json_t *ref = car_json(&r->reference, &r->reference_damper, &r->reference_modes, 1);
    bad |= put(root, "reference", ref);
    json_t *nw = car_json(&r->vehicle, &r->damper, &r->new_modes, 1);
    if (nw != NULL) {
        char spec[512];
        ds_damper_spec_format(&r->damper, spec, sizeof spec);
        json_t *dj = json_object();
        if (dj == NULL) {
            bad = 1;
        } else {
            bad |= put(dj, "kind", json_string(ds_damper_kind_name(r->damper.kind)));
            bad |= put(dj, "spec", json_string(spec));
            bad |= put(dj, "gain", ds_json_number(r->gain));
            bad |= put(nw, "damper", dj);
        }
        bad |= put(nw, "spring_gain", ds_json_number(r->spring_gain));
    }
    bad |= put(root, "new", nw);

    json_t *pole = json_object();
    if (pole == NULL) {
        bad = 1;
    } else {
        bad |= put(pole, "mode", json_string(r->body_label));
        bad |= put(pole, "target_re", ds_json_number(r->target_re));
        bad |= put(pole, "target_im", ds_json_number(r->target_im));
        bad |= put(pole, "re", ds_json_number(r->pole_re));
        bad |= put(pole, "im", ds_json_number(r->pole_im));
        bad |= put(root, "body_pole", pole);
    }
    json_t *solver = json_object();
    if (solver == NULL) {
        bad = 1;
    } else {
        bad |= put(solver, "iterations", json_integer((json_int_t)r->iterations));
        bad |= put(solver, "residual", ds_json_number(r->residual));
        bad |= put(root, "solver", solver);
    }
    if (r->wheel_label != NULL) {
        json_t *w = json_object();
        if (w == NULL) {
            bad = 1;
        } else {
            bad |= put(w, "mode", json_string(r->wheel_label));
            bad |= put(w, "domega_n", ds_json_number(r->wheel_domega_n));
            bad |= put(w, "df_n", ds_json_number(r->wheel_domega_n / TWO_PI));
            bad |= put(w, "dzeta", ds_json_number(r->wheel_dzeta));
            bad |= put(root, "wheel_shift", w);
        }
    }
    if (n_cases > 0) {
        json_t *ver = json_object();
        if (ver == NULL) {
            bad = 1;
        }
        for (size_t i = 0; i < n_cases && ver != NULL; i++) {
            json_t *cj = json_object();
            if (cj == NULL || diff_json("body", &cases[i].v.body, cj) == NULL) {
                json_decref(cj);
                bad = 1;
                continue;
            }
            if (cases[i].v.has_wheel && diff_json("wheel", &cases[i].v.wheel, cj) == NULL) {
                bad = 1;
            }
            bad |= put(cj, "duration", ds_json_number(cases[i].opt.duration));
            bad |= put(ver, cases[i].name, cj);
        }
        bad |= put(root, "verification", ver);
    }
    if (bad) {
        json_decref(root);
        return NULL;
    }
    return root;
}

static void print_pole(const char *what, double re, double im)
{
    double mag = hypot(re, im);
    printf("  %-9s %.6f %+.6fi rad/s   f_n %.6f Hz   zeta %.6f\n", what, re, im, mag / TWO_PI, -re / mag);
}

static void print_mode_row(const ds_mode *a, const ds_mode *b, const char *label)
{
    char fa[32] = "-", za[32] = "-", fb[32] = "-", zb[32] = "-";
    if (a != NULL) {
        snprintf(fa, sizeof fa, "%.6f", a->f_n);
        snprintf(za, sizeof za, "%.6f", a->zeta);
    }
    if (b != NULL) {
        snprintf(fb, sizeof fb, "%.6f", b->f_n);
        snprintf(zb, sizeof zb, "%.6f", b->zeta);
    }
    printf("  %-24s %14s %10s %14s %10s\n", label, fa, za, fb, zb);
}

/* The k-th mode labelled `label` (labels of real poles repeat), or NULL. */
static const ds_mode *nth_mode(const ds_modes *m, const char *label, size_t k)
{
    for (size_t i = 0; i < m->n; i++) {
        if (strcmp(m->mode[i].label, label) == 0 && k-- == 0) {
            return &m->mode[i];
        }
    }
    return NULL;
}

/* How many modes before index i share its label. */
static size_t rank_of(const ds_modes *m, size_t i)
{
    size_t k = 0;
    for (size_t j = 0; j < i; j++) {
        k += strcmp(m->mode[j].label, m->mode[i].label) == 0;
    }
    return k;
}

static void print_text(const ds_match_result *r, const verify_case cases[], size_t n_cases)
{
    const char *mass = ds_match_mass_name(r->reference.kind);
    printf("match %s, method %s: %s %.6g -> %.6g kg (ratio %.6g)\n", ds_model_kind_name(r->reference.kind),
           ds_match_method_name(r->method), mass, get_param(&r->reference, mass), get_param(&r->vehicle, mass),
           r->mass_ratio);
    printf("\n  %-24s %16s %16s\n", "", "reference", "new");
    const char *names[2];
    size_t ns = spring_names(r->reference.kind, names);
    for (size_t i = 0; i < ns; i++) {
        char lab[32];
        snprintf(lab, sizeof lab, "%s [N/m]", names[i]);
        printf("  %-24s %16.8g %16.8g\n", lab, get_param(&r->reference, names[i]), get_param(&r->vehicle, names[i]));
    }
    printf("  %-24s %16.8g %16.8g\n", "cs at v = 0 [N s/m]", r->c_ref, r->c_new);
    char spec0[512], spec1[512], full[512];
    /* The full SPEC (in --json) reads back exactly; here 10 digits are plenty to read. */
    ds_damper_spec_format(&r->reference_damper, full, sizeof full);
    cli_display_numbers(full, spec0, sizeof spec0);
    ds_damper_spec_format(&r->damper, full, sizeof full);
    cli_display_numbers(full, spec1, sizeof spec1);
    printf("  damper (%s): %s -> %s\n  spring gain %.8g, damper gain %.8g (every slope)\n",
           ds_damper_kind_name(r->damper.kind), spec0, spec1, r->spring_gain, r->gain);
    printf("\n%s pole:\n", r->body_label);
    print_pole("target", r->target_re, r->target_im);
    print_pole("achieved", r->pole_re, r->pole_im);
    printf("  residual |p' - p|/|p| = %.3g", r->residual);
    if (r->method == DS_MATCH_2DOF) {
        printf(" after %zu iterations", r->iterations);
    }
    printf("\n\nmodes:\n  %-24s %14s %10s %14s %10s\n", "mode", "f_n ref [Hz]", "zeta ref", "f_n new [Hz]", "zeta new");
    for (size_t i = 0; i < r->reference_modes.n; i++) {
        const ds_mode *a = &r->reference_modes.mode[i];
        print_mode_row(a, nth_mode(&r->new_modes, a->label, rank_of(&r->reference_modes, i)), a->label);
    }
    for (size_t i = 0; i < r->new_modes.n; i++) {
        const ds_mode *b = &r->new_modes.mode[i];
        if (nth_mode(&r->reference_modes, b->label, rank_of(&r->new_modes, i)) == NULL) {
            print_mode_row(NULL, b, b->label);
        }
    }
    printf("  (a real pole shows |p| / 2 pi and zeta 1)\n");
    /* Say when the matched pair carries another label in the new car (its wheel hop over-damped). */
    for (size_t i = 0; i < r->new_modes.n; i++) {
        const ds_mode *b = &r->new_modes.mode[i];
        if (b->oscillatory && b->re == r->pole_re && b->im == r->pole_im && strcmp(b->label, r->body_label) != 0) {
            printf("  the matched %s pair is labelled %s in the new car\n", r->body_label, b->label);
        }
    }
    if (r->wheel_label != NULL) {
        if (isfinite(r->wheel_domega_n)) {
            printf("  %s shift: %+.6f Hz, zeta %+.6f\n", r->wheel_label, r->wheel_domega_n / TWO_PI, r->wheel_dzeta);
        } else {
            printf("  %s is over-damped in %s car: no shift to report\n", r->wheel_label,
                   ds_modes_find(&r->new_modes, r->wheel_label) == NULL ? "the new" : "one");
        }
    }
    if (n_cases > 0) {
        printf("\nverification: x_new(t) - x_ref(t), RMS and peak over the run (rel = / reference RMS, peak)\n");
        printf("  %-7s %-26s %14s %10s %14s %10s\n", "case", "channel", "RMS diff [m]", "RMS rel", "peak diff [m]",
               "peak rel");
        for (size_t i = 0; i < n_cases; i++) {
            const ds_match_diff *d[2] = {&cases[i].v.body, &cases[i].v.wheel};
            for (size_t k = 0; k < (cases[i].v.has_wheel ? 2u : 1u); k++) {
                printf("  %-7s %-26s %14.6g %10.4g %14.6g %10.4g\n", cases[i].name, d[k]->channel, d[k]->rms_diff,
                       d[k]->rms_rel, d[k]->peak_diff, d[k]->peak_rel);
            }
        }
    }
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "new-ms", .value = "M", .kind = CLI_TEXT},
    {.name = "mass-ratio", .value = "R", .kind = CLI_TEXT},
    {.name = "method", .value = "1dof|2dof", .kind = CLI_TEXT},
    {.name = "mode", .value = "bounce|pitch|roll", .kind = CLI_TEXT},
    {.name = "verify", .value = NULL, .kind = CLI_SWITCH},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"csv",
    "mount-damper: matching scales the one curve at every mount", NULL};

int cmd_match(int argc, char **argv)
{
    cli_command_begin("match", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    static const char *const not_here[] = {"csv", NULL};
    cli_common c;
    cli_common_init(&c);
    int rc = 0, verify = 0, have_ms = 0, have_ratio = 0;
    double new_ms = 0.0, ratio = 0.0;
    ds_match_options opt;
    ds_match_options_default(&opt);
    ds_error err;
    ds_error_clear(&err);
    /* Each of these once: a second value would otherwise silently replace the first. */
    static const char *const once[] = {"--new-ms", "--mass-ratio", "--method", "--mode", NULL};
    if (rc == 0) {
        rc = cli_refuse_repeats(argc, argv, once);
    }
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        const char *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            return 0;
        }
        if (strcmp(arg, "--verify") == 0) {
            verify = 1;
            i++;
        } else if (strcmp(arg, "--mode") == 0) {
            if (next == NULL || (strcmp(next, "bounce") != 0 && strcmp(next, "pitch") != 0 && strcmp(next, "roll") != 0)) {
                fprintf(stderr, "dampspec: error: --mode = %s: must be bounce, pitch or roll (the body pair kept)\n",
                        next ? next : "(missing)");
                rc = 2;
            } else {
                opt.mode = next; /* argv outlives the match */
            }
            i += 2;
        } else if (strcmp(arg, "--new-ms") == 0 || strcmp(arg, "--mass-ratio") == 0 || strcmp(arg, "--method") == 0) {
            if (next == NULL) {
                fprintf(stderr, "dampspec: error: %s needs a value\n", arg);
                rc = 2;
            } else if (strcmp(arg, "--new-ms") == 0) {
                rc = cli_parse_double(arg, next, &new_ms);
                if (rc == 0 && !(new_ms > 0.0)) {
                    fprintf(stderr, "dampspec: error: --new-ms = %s: must be a number > 0 (kg)\n", next);
                    rc = 2;
                }
                have_ms = 1;
            } else if (strcmp(arg, "--mass-ratio") == 0) {
                rc = cli_parse_double(arg, next, &ratio);
                if (rc == 0 && !(ratio > 0.0)) {
                    fprintf(stderr,
                            "dampspec: error: --mass-ratio = %s: must be a number > 0 "
                            "(new sprung mass / reference)\n",
                            next);
                    rc = 2;
                }
                have_ratio = 1;
            } else {
                if (ds_match_method_parse(next, &opt.method, &err) != DS_OK) {
                    ds_error_prefix(&err, "--method");
                    rc = cli_error(&err, 2);
                }
            }
            i += 2;
        } else if (cli_flag_in(arg, not_here)) {
            rc = cli_not_applicable("match", arg);
        } else {
            rc = cli_take_common_or_fail(&c, "match", argc, argv, &i);
        }
    }
    if (rc == 0 && have_ms == have_ratio) {
        fprintf(stderr, "dampspec: error: match needs exactly one of --new-ms M (kg) or --mass-ratio R\n");
        rc = 2;
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
        if (rc == 0) {
            rc = cli_refuse_mount_dampers(&c, "match", "matching scales the one curve at every mount");
        }
    }
    if (rc == 0 && c.road_given && !verify) {
        fprintf(stderr, "dampspec: error: a road input (--step, --sweep, --profile) applies to 'match' only "
                        "with --verify\n");
        rc = 2;
    }
    if (rc != 0) {
        cli_common_free(&c);
        return rc;
    }

    const char *mass = ds_match_mass_name(c.vehicle.kind);
    if (have_ms) {
        double m0 = NAN;
        ds_vehicle_get(&c.vehicle, mass, &m0, NULL);
        ratio = new_ms / m0;
    }
    ds_vehicle target;
    ds_match_result r;
    if (ds_match_scale_mass(&c.vehicle, ratio, &target, &err) != DS_OK) {
        ds_error_prefix(&err, have_ms ? "--new-ms" : "--mass-ratio");
        cli_common_free(&c);
        return cli_error(&err, 2);
    }
    verify_case cases[3];
    size_t n_cases = verify ? verify_cases(&c, cases) : 0;
    /* The shared budget (budget.h) before any work: a verification holds both cars' records at once. */
    for (size_t i = 0; i < n_cases; i++) {
        double bytes = 2.0 * ds_budget_model_run_bytes(c.model.kind, &cases[i].opt, 0);
        if (ds_budget_check(bytes, c.max_memory, "duration", "the verification (both cars' records)", &err) != DS_OK) {
            char pre[96];
            snprintf(pre, sizeof pre, "--verify %s: %g s at %g Hz", cases[i].name, cases[i].opt.duration,
                     cases[i].opt.rate);
            ds_error_prefix(&err, pre);
            fprintf(stderr, "dampspec: error: %s; shorten --duration, lower --rate or raise --max-memory\n",
                    err.msg);
            cli_common_free(&c);
            return 2;
        }
    }
    ds_status st = ds_match_compute(&c.vehicle, &c.damper, &target, &opt, &r, &err);
    if (st != DS_OK) {
        cli_common_free(&c);
        return cli_error(&err, st == DS_EUNREACHABLE ? 3 : st == DS_EINVAL ? 2 : 1);
    }

    for (size_t i = 0; i < n_cases; i++) {
        st = ds_match_verify(&r, &cases[i].road, &cases[i].opt, &cases[i].v, &err);
        if (st != DS_OK) {
            char pre[48];
            snprintf(pre, sizeof pre, "--verify %s", cases[i].name);
            ds_error_prefix(&err, pre);
            cli_common_free(&c);
            return cli_error(&err, st == DS_EINVAL || st == DS_ETOOBIG ? 2 : 1);
        }
    }

    if (c.json) {
        json_t *root = result_json(&r, cases, n_cases);
        int rc_json = cli_print_json(root);
        json_decref(root);
        if (rc_json != 0) {
            cli_common_free(&c);
            return rc_json;
        }
    } else {
        print_text(&r, cases, n_cases);
    }
    cli_common_free(&c);
    return 0;
}
