/* test_study.c: the study file reader: the default study holds the thesis numbers, every bad-input rule
 * of issue 6 (YAML syntax at file:line:column, unknown key with the closest one, missing field, wrong type,
 * out of range, missing or unparsable table file) names the key's path, and every example study loads.
 * SPDX-License-Identifier: MIT */
#include <dirent.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <dampspec/damper_spec.h>
#include <dampspec/spectral.h>
#include <dampspec/study.h>

#include "ds_check.h"

/* Values typed into the study text come back as the same doubles: strtod of the same decimal. */
#define EXACT 0.0
/* Thesis ratios times c_s computed here in floating point vs the decimals written in the study (each
 * product is correctly rounded once, the decimal once: a few ulps at most). */
#define RATIO_TOL (8 * 2.220446049250313e-16)

static const char minimal_head[] = "vehicle:\n  model: quarter2\n";

static ds_study *parse(const char *text, ds_error *err)
{
    ds_error_clear(err);
    return ds_study_parse(text, strlen(text), "t.yaml", ".", err);
}

/* The study fails with code, param exactly `param`, and msg containing every fragment. */
static void expect_error(const char *text, ds_status code, const char *param, const char *const fragments[])
{
    ds_error err;
    ds_study *s = parse(text, &err);
    if (s != NULL) {
        print_error("study unexpectedly parsed:\n%s\n", text);
    }
    assert_null(s);
    assert_int_equal(err.code, code);
    assert_string_equal(err.param, param);
    for (size_t i = 0; fragments[i] != NULL; i++) {
        if (strstr(err.msg, fragments[i]) == NULL) {
            print_error("message '%s' lacks '%s'\n", err.msg, fragments[i]);
        }
        assert_non_null(strstr(err.msg, fragments[i]));
    }
}

/* As expect_error, and msg contains none of absent[]. */
static void expect_error_without(const char *text, ds_status code, const char *param, const char *const fragments[],
                                 const char *const absent[])
{
    expect_error(text, code, param, fragments);
    ds_error err;
    ds_study *s = parse(text, &err);
    assert_null(s);
    for (size_t i = 0; absent[i] != NULL; i++) {
        if (strstr(err.msg, absent[i]) != NULL) {
            print_error("message '%s' should not contain '%s'\n", err.msg, absent[i]);
        }
        assert_null(strstr(err.msg, absent[i]));
    }
}

static void default_study_holds_the_thesis_reference_car(void **state)
{
    (void)state;
    ds_error err;
    ds_study *s = ds_study_default(&err);
    assert_non_null(s);
    assert_int_equal(s->vehicle.kind, DS_MODEL_QUARTER2);
    /* Thesis Table 3.2. */
    ds_check_rel(s->vehicle.m_s, 439.38, EXACT, "m_s");
    ds_check_rel(s->vehicle.m_u, 42.27, EXACT, "m_u");
    ds_check_rel(s->vehicle.k_s, 22589.2, EXACT, "k_s");
    ds_check_rel(s->vehicle.k_t, 200000.0, EXACT, "k_t");
    ds_check_rel(s->vehicle.c_t, 352.27, EXACT, "c_t");
    assert_string_equal(s->source, "built-in default study");
    assert_string_equal(s->output_folder, "dampspec-out");
    ds_study_free(s);
}

static void default_dampers_are_the_fig_3_13_ratios_applied_to_c_s(void **state)
{
    (void)state;
    const double c_s = 2113.62, unit = c_s / 0.5; /* one thesis slope unit [N s/m] */
    ds_error err;
    ds_study *s = ds_study_default(&err);
    assert_non_null(s);
    assert_int_equal(s->n_dampers, 3);
    const ds_study_damper *lin = ds_study_find_damper(s, "linear");
    const ds_study_damper *asym = ds_study_find_damper(s, "asymmetric");
    const ds_study_damper *knee = ds_study_find_damper(s, "asymmetric_knee");
    assert_non_null(lin);
    assert_non_null(asym);
    assert_non_null(knee);
    assert_int_equal(lin->damper.kind, DS_DAMPER_LINEAR);
    ds_check_rel(lin->damper.rebound.ls, 0.5 * unit, RATIO_TOL, "linear slope = thesis 0.5");
    assert_int_equal(asym->damper.kind, DS_DAMPER_ASYMMETRIC);
    ds_check_rel(asym->damper.rebound.ls, 0.6 * unit, RATIO_TOL, "asymmetric rebound = thesis 0.6");
    ds_check_rel(asym->damper.compression.ls, 0.4 * unit, RATIO_TOL, "asymmetric compression = thesis 0.4");
    assert_int_equal(knee->damper.kind, DS_DAMPER_KNEE);
    ds_check_rel(knee->damper.rebound.ls, 0.6 * unit, RATIO_TOL, "knee rebound LS");
    ds_check_rel(knee->damper.compression.ls, 0.4 * unit, RATIO_TOL, "knee compression LS");
    ds_check_rel(knee->damper.rebound.hs, 0.3 * unit, RATIO_TOL, "knee rebound HS = thesis 0.3");
    ds_check_rel(knee->damper.compression.hs, 0.3 * unit, RATIO_TOL, "knee compression HS = thesis 0.3");
    ds_check_rel(knee->damper.knee_rebound, 0.1, EXACT, "rebound knee");
    ds_check_rel(knee->damper.knee_compression, -0.1, EXACT, "compression knee (signed)");
    /* DoE levels of Table 3.4 in the same unit. */
    const ds_study_analyses *a = &s->analyses;
    assert_true(a->modes && a->frf && a->step && a->sweep && a->doe && a->match);
    ds_check_rel(a->doe_ls[0], 0.3 * unit, RATIO_TOL, "LS low");
    ds_check_rel(a->doe_ls[1], 0.8 * unit, RATIO_TOL, "LS high");
    ds_check_rel(a->doe_hs[0], 0.1 * unit, RATIO_TOL, "HS low");
    ds_check_rel(a->doe_hs[1], 0.5 * unit, RATIO_TOL, "HS high");
    ds_check_rel(a->doe_knee[0], 0.05, EXACT, "knee low");
    ds_check_rel(a->doe_knee[1], 0.15, EXACT, "knee high");
    assert_int_equal(a->n_ratios, 7);
    ds_check_rel(a->ratios[0], 0.7, EXACT, "first mass ratio");
    ds_check_rel(a->ratios[6], 1.3, EXACT, "last mass ratio");
    const ds_study_case *step = ds_study_find_case(s, a->step_case);
    assert_non_null(step);
    assert_int_equal(step->road.kind, DS_ROAD_STEP);
    ds_check_rel(step->road.amplitude, 0.05, EXACT, "thesis step height");
    const ds_study_case *sweep = ds_study_find_case(s, a->sweep_case);
    assert_non_null(sweep);
    ds_check_rel(sweep->road.f0_hz, 0.1, EXACT, "sweep start");
    ds_check_rel(sweep->road.f1_hz, 20.0, EXACT, "sweep end");
    ds_check_rel(sweep->road.sweep_time, 200.0, EXACT, "sweep time");
    ds_study_free(s);
}

static void default_text_is_what_the_default_study_parses(void **state)
{
    (void)state;
    ds_error err;
    const char *text = ds_study_default_text();
    ds_study *a = parse(text, &err), *b = ds_study_default(&err);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(a->n_dampers, b->n_dampers);
    assert_int_equal(a->n_cases, b->n_cases);
    assert_memory_equal(&a->analyses, &b->analyses, sizeof a->analyses);
    assert_non_null(strstr(text, "# ")); /* it is commented: init writes it for people */
    ds_study_free(a);
    ds_study_free(b);
}

static void every_form_of_damper_builds_the_right_curve(void **state)
{
    (void)state;
    char text[1024];
    snprintf(text, sizeof text,
             "%sdampers:\n"
             "  a: {cs: 1834.5}\n"
             "  b: {rebound: 2400.5, compression: 1300.25}\n"
             "  c: {rebound: [2400.5, 900.5, 0.12], compression: {ls: 1300.25, hs: 700.75, knee: 0.08}}\n"
             "  d: {rebound: {ls: 2400.5, hs: 900.5, knee: 0.12}}\n"
             "  e: {spec: 'rebound:3000,1200,0.15/compression:1500,800,0.1'}\n"
             "analyses: {modes: true}\n",
             minimal_head);
    ds_error err;
    ds_study *s = parse(text, &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    const ds_damper *a = &ds_study_find_damper(s, "a")->damper, *b = &ds_study_find_damper(s, "b")->damper,
                    *c = &ds_study_find_damper(s, "c")->damper, *d = &ds_study_find_damper(s, "d")->damper,
                    *e = &ds_study_find_damper(s, "e")->damper;
    assert_int_equal(a->kind, DS_DAMPER_LINEAR);
    ds_check_rel(ds_damper_force(a, -0.3), -0.3 * 1834.5, 1e-15, "linear force");
    assert_int_equal(b->kind, DS_DAMPER_ASYMMETRIC);
    ds_check_rel(ds_damper_force(b, -0.2), -0.2 * 1300.25, 1e-15, "asymmetric compression force");
    assert_int_equal(c->kind, DS_DAMPER_KNEE);
    /* Beyond the knee: ls knee + hs (v - knee), compression mirrored. */
    ds_check_rel(ds_damper_force(c, 0.3), 2400.5 * 0.12 + 900.5 * 0.18, 1e-14, "knee rebound force");
    ds_check_rel(ds_damper_force(c, -0.3), -(1300.25 * 0.08 + 700.75 * 0.22), 1e-14, "knee compression force");
    /* One side alone: the same curve both ways. */
    ds_check_rel(ds_damper_force(d, -0.3), -ds_damper_force(d, 0.3), 1e-15, "symmetric from one side");
    ds_check_rel(ds_damper_force(e, 0.25), 3000 * 0.15 + 1200 * 0.1, 1e-14, "SPEC text form");
    ds_study_free(s);
}

/* Review of issue 6: `rebound: "3000,1200,0.1"` (the CLI's --rebound text) was refused. It must build
 * the very curve that the CLI's SPEC parser builds from the same text (the second method), force for
 * force, and the knee closed form. */
static void a_damper_side_in_the_cli_text_form_is_the_cli_curve(void **state)
{
    (void)state;
    ds_error err;
    ds_study *s = parse("vehicle: {model: quarter2}\n"
                        "dampers:\n"
                        "  quoted: {rebound: '3000,1200,0.1', compression: \"1500,800,0.05\"}\n"
                        "  plain:\n"
                        "    rebound: 3000,1200,0.1\n"
                        "    compression: 1500,800,0.05\n"
                        "  ls_only: {rebound: '2500'}\n"
                        "  cs: {cs: 2113.62}\n"
                        "analyses: {modes: true}\n",
                        &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    ds_damper cli;
    assert_int_equal(ds_damper_spec_parse("rebound:3000,1200,0.1/compression:1500,800,0.05", &cli, &err), DS_OK);
    const ds_damper *q = &ds_study_find_damper(s, "quoted")->damper, *p = &ds_study_find_damper(s, "plain")->damper;
    assert_int_equal(q->kind, DS_DAMPER_KNEE);
    assert_int_equal(p->kind, DS_DAMPER_KNEE);
    static const double v[] = {-0.5, -0.05, -0.01, 0, 0.03, 0.1, 0.4};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        ds_check_rel(ds_damper_force(q, v[i]), ds_damper_force(&cli, v[i]), EXACT, "quoted vs CLI at v = %g", v[i]);
        ds_check_rel(ds_damper_force(p, v[i]), ds_damper_force(&cli, v[i]), EXACT, "plain vs CLI at v = %g", v[i]);
    }
    /* Beyond the knee: LS knee + HS (v - knee); the slopes are exact decimals, a few ulps of rounding. */
    ds_check_rel(ds_damper_force(q, 0.4), 3000 * 0.1 + 1200 * 0.3, 1e-14, "rebound beyond the knee");
    ds_check_rel(ds_damper_force(q, -0.5), -(1500 * 0.05 + 800 * 0.45), 1e-14, "compression beyond the knee");
    const ds_damper *l = &ds_study_find_damper(s, "ls_only")->damper;
    ds_check_rel(ds_damper_force(l, -0.2), -0.2 * 2500, 1e-15, "LS text alone: linear both ways");
    ds_check_rel(ds_damper_force(&ds_study_find_damper(s, "cs")->damper, 0.2), 0.2 * 2113.62, 1e-15, "cs as before");
    ds_study_free(s);
    const char *f[] = {"'3000,1200' is not LS or LS,HS,KNEE", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {rebound: '3000,1200'}}\nanalyses: {modes: true}\n",
                 DS_EINVAL, "dampers.a.rebound", f);
    const char *g[] = {"= -0.1 m/s: must be > 0", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {rebound: '3000,1200,-0.1'}}\nanalyses: {modes: true}\n",
                 DS_EINVAL, "dampers.a.rebound.knee", g);
}

static void yaml_syntax_error_reports_file_line_and_column(void **state)
{
    (void)state;
    /* The flow list opened on line 3 is never closed: libyaml notices at the start of line 4. */
    const char *f[] = {"t.yaml:4:1:", "YAML syntax error", NULL};
    expect_error("vehicle:\n  model: quarter2\n  ms: [1, 2\n", DS_EPARSE, "study", f);
}

static void unknown_key_names_it_and_the_closest_valid_key(void **state)
{
    (void)state;
    const char *f[] = {"t.yaml:4:5:", "unknown key 'rebond'", "did you mean 'rebound'?", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers:\n  soft:\n    rebond: 2000\nanalyses: {modes: true}\n",
                 DS_EINVAL, "dampers.soft.rebond", f);
    const char *g[] = {"unknown key 'anlyses'", "did you mean 'analyses'?", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanlyses: {modes: true}\n", DS_EINVAL, "anlyses",
                 g);
    const char *h[] = {"unknown key 'ix'", "accepted here: model, ms, mu, ks, kt, ct", NULL};
    expect_error("vehicle: {model: quarter2, ix: 3}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n", DS_EINVAL,
                 "vehicle.ix", h);
}

/* Review of issue 6: `response` was met with "did you mean 'knee'", `window` with 'bands'. A guess is
 * made only when at most a third of the word (1 to 3 edits) differs; otherwise the accepted names are
 * listed without one. */
static void unknown_name_far_from_every_valid_one_lists_them_without_a_guess(void **state)
{
    (void)state;
    static const char *const no_guess[] = {"did you mean", NULL};
    const char *f[] = {"unknown key 'mass'", "(accepted here: model, ms, mu, ks, kt, ct)", NULL};
    expect_error_without("vehicle: {model: quarter2, mass: 400}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n",
                         DS_EINVAL, "vehicle.mass", f, no_guess);
    const char *g[] = {"unknown key 'stiffness'", "accepted here: cs, rebound, compression, table", NULL};
    expect_error_without("vehicle: {model: quarter2}\ndampers: {a: {stiffness: 1}}\nanalyses: {modes: true}\n",
                         DS_EINVAL, "dampers.a.stiffness", g, no_guess);
    const char *h[] = {"unknown key 'report'", "accepted here: modes, frf, step", NULL};
    expect_error_without("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {report: true}\n", DS_EINVAL,
                         "analyses.report", h, no_guess);
    const char *k[] = {"unknown model 'truck'", "(accepted: quarter1, quarter2, half-roll, half-pitch, full)", NULL};
    expect_error_without("vehicle: {model: truck}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n", DS_EINVAL,
                         "vehicle.model", k, no_guess);
    const char *m[] = {"no damper 'stiff'", "(dampers here: linear, asym)", NULL};
    expect_error_without("vehicle: {model: quarter2}\ndampers: {linear: {cs: 1}, asym: {rebound: 2, compression: 1}}\n"
                         "analyses: {match: {damper: stiff}}\n",
                         DS_EINVAL, "analyses.match.damper", m, no_guess);
    const char *n[] = {"'mu2' is not a parameter of quarter2; did you mean 'mu'?", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\n"
                 "analyses: {vary: {param: mu2, from: 1, to: 2}}\n",
                 DS_EINVAL, "analyses.vary.param", n);
    /* A swap of two neighbours is one edit: "fmni" is still a typo of fmin. */
    const char *q[] = {"unknown key 'fmni'; did you mean 'fmin'?", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {frf: {fmni: 1}}\n", DS_EINVAL,
                 "analyses.frf.fmni", q);
}

static void missing_required_field_is_named_with_its_path(void **state)
{
    (void)state;
    const char *f[] = {"missing required field 'knee'", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers:\n  soft:\n    rebound: {ls: 2000, hs: 100}\n"
                 "analyses: {modes: true}\n",
                 DS_EINVAL, "dampers.soft.rebound.knee", f);
    const char *g[] = {"missing required field 'dampers'", NULL};
    expect_error("vehicle: {model: quarter2}\nanalyses: {modes: true}\n", DS_EINVAL, "dampers", g);
    const char *h[] = {"missing required field 'load_case'", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {step: {}}\n", DS_EINVAL,
                 "analyses.step.load_case", h);
    const char *k[] = {"needs amplitude [m] or velocity [m/s]", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nload_cases: {s: {sweep: 0.1:20:10}}\n"
                 "analyses: {modes: true}\n",
                 DS_EINVAL, "load_cases.s.amplitude", k);
}

/* Review of issue 6: `analyses.step:` with nothing after it said "expected a mapping ..., got a scalar";
 * the real problem is the missing load_case, so that is what is named (path and field). */
static void empty_analysis_value_names_its_missing_required_field(void **state)
{
    (void)state;
    static const char *const no_type[] = {"got a scalar", NULL};
    const char *f[] = {"t.yaml:4:8:", "missing required field 'load_case' (the value is empty)",
                       "step: {load_case: NAME}", NULL};
    expect_error_without("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses:\n  step:\n", DS_EINVAL,
                         "analyses.step.load_case", f, no_type);
    const char *g[] = {"missing required field 'load_case'", NULL};
    expect_error_without("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {sweep: ~}\n", DS_EINVAL,
                         "analyses.sweep.load_case", g, no_type);
    expect_error_without("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}, b: {cs: 2}}\nanalyses: {compare: null}\n",
                         DS_EINVAL, "analyses.compare.load_case", g, no_type);
    const char *h[] = {"missing required field 'param'", NULL};
    expect_error_without("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses:\n  vary:\n", DS_EINVAL,
                         "analyses.vary.param", h, no_type);
    /* A quoted empty text is a value of the wrong type, not a missing one. */
    const char *k[] = {"expected a mapping of options", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {step: ''}\n", DS_EINVAL,
                 "analyses.step", k);
    const char *m[] = {"the value is empty: give true, false or a mapping", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses:\n  modes:\n", DS_EINVAL,
                 "analyses.modes", m);
}

static void wrong_type_is_named_with_its_path(void **state)
{
    (void)state;
    const char *f[] = {"t.yaml:1:32:", "'heavy' is not a number", NULL};
    expect_error("vehicle: {model: quarter2, ms: heavy}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n", DS_EINVAL,
                 "vehicle.ms", f);
    const char *g[] = {"expected a mapping", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: 2000}\nanalyses: {modes: true}\n", DS_EINVAL, "dampers.a",
                 g);
    const char *h[] = {"'maybe' is not true/false", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {modes: maybe}\n", DS_EINVAL,
                 "analyses.modes", h);
}

static void value_out_of_range_is_named_with_its_path_and_value(void **state)
{
    (void)state;
    const char *f[] = {"t.yaml:4:40:", "= -0.1 m/s: must be > 0", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers:\n  soft:\n    rebound: {ls: 2000, hs: 100, knee: -0.1}\n"
                 "analyses: {modes: true}\n",
                 DS_EINVAL, "dampers.soft.rebound.knee", f);
    ds_error err;
    assert_null(parse("vehicle: {model: quarter2}\ndampers:\n  soft:\n    rebound: {ls: 2000, hs: 100, knee: -0.1}\n"
                      "analyses: {modes: true}\n",
                      &err));
    assert_true(err.has_value);
    ds_check_rel(err.value, -0.1, EXACT, "offending value stored");
    const char *g[] = {"= -22589.2 N/m: must be > 0", NULL};
    expect_error("vehicle: {model: quarter2, ks: -22589.2}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n",
                 DS_EINVAL, "vehicle.ks", g);
    const char *h[] = {"must be above fmin", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {frf: {fmin: 1, fmax: 0.5}}\n",
                 DS_EINVAL, "analyses.frf.fmax", h);
    const char *k[] = {"low must be below high", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nload_cases: {s: {step: 0.05}}\n"
                 "analyses: {doe: {load_case: s, ls: [900, 300], hs: [1, 2], knee: [0.05, 0.15]}}\n",
                 DS_EINVAL, "analyses.doe.ls", k);
}

static void references_to_cases_and_dampers_are_checked(void **state)
{
    (void)state;
    const char *f[] = {"no load case 'bmp'; did you mean 'bump'?", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nload_cases: {bump: {step: 0.05}}\n"
                 "analyses: {step: {load_case: bmp}}\n",
                 DS_EINVAL, "analyses.step.load_case", f);
    const char *g[] = {"is not a sweep", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nload_cases: {bump: {step: 0.05}}\n"
                 "analyses: {sweep: {load_case: bump}}\n",
                 DS_EINVAL, "analyses.sweep.load_case", g);
    const char *h[] = {"no damper 'lnear'; did you mean 'linear'?", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {linear: {cs: 1}}\nanalyses: {match: {damper: lnear}}\n",
                 DS_EINVAL, "analyses.match.damper", h);
}

static void duplicate_keys_and_unknown_formats_are_refused(void **state)
{
    (void)state;
    const char *f[] = {"key given twice", NULL};
    expect_error("vehicle: {model: quarter2, ms: 1, ms: 2}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n",
                 DS_EINVAL, "vehicle.ms", f);
    const char *g[] = {"'pdf' is not an output format", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n"
                 "output: {formats: [png, pdf]}\n",
                 DS_EINVAL, "output.formats[1]", g);
    const char *h[] = {"unknown model 'quater2'; did you mean 'quarter2'?", NULL};
    expect_error("vehicle: {model: quater2}\ndampers: {a: {cs: 1}}\nanalyses: {modes: true}\n", DS_EINVAL,
                 "vehicle.model", h);
    const char *k[] = {"the study is empty", NULL};
    expect_error("", DS_EINVAL, "", k);
}

static void analysis_options_use_the_cli_names(void **state)
{
    (void)state;
    ds_error err;
    ds_study *s = parse(
        "vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}, b: {damper-table: no.csv}}\nanalyses: {modes: true}\n",
        &err);
    assert_null(s); /* damper-table is the CLI's name for a table file: accepted, and the file is looked for */
    assert_string_equal(err.param, "dampers.b.damper-table");
    s = parse("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}, b: {cs: 3000}}\n"
              "load_cases: {s: {step: 0.05}}\n"
              "analyses:\n"
              "  compare: {load_case: s, dampers: [b, a], response: [body.overshoot_pct, wheel.settling_time]}\n"
              "  match: {mass-ratio: 1.2, method: 1dof}\n"
              "  vary: {param: 'ks=15000:30000:7', spacing: log, keep-body: false}\n",
              &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    const ds_study_analyses *a = &s->analyses;
    assert_int_equal(a->n_compare, 2);
    assert_string_equal(a->compare_dampers[0], "b");
    assert_int_equal(a->n_responses, 2);
    assert_string_equal(a->responses[1], "wheel.settling_time");
    assert_int_equal(a->n_ratios, 1);
    ds_check_rel(a->ratios[0], 1.2, EXACT, "scalar mass-ratio");
    assert_true(a->match_1dof);
    assert_string_equal(a->vary_param, "ks");
    ds_check_rel(a->vary_from, 15000, EXACT, "vary from");
    ds_check_rel(a->vary_to, 30000, EXACT, "vary to");
    assert_int_equal(a->vary_points, 7);
    assert_true(a->vary_log);
    ds_study_free(s);
    const char *f[] = {"unknown coordinate 'bdy'", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}, b: {cs: 3000}}\nload_cases: {s: {step: 0.05}}\n"
                 "analyses: {compare: {load_case: s, response: [body.overshoot_pct, bdy.peak]}}\n",
                 DS_EINVAL, "analyses.compare.response[1]", f);
    const char *g[] = {"'3dof' is not a matching method", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}}\nanalyses: {match: {method: 3dof}}\n", DS_EINVAL,
                 "analyses.match.method", g);
    const char *h[] = {"needs at least 2 dampers", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}}\nload_cases: {s: {step: 0.05}}\n"
                 "analyses: {compare: {load_case: s}}\n",
                 DS_EINVAL, "analyses.compare.dampers", h);
}

/* Study/CLI parity (issue 6): every simulate flag of a load case has its key, with the CLI's name and
 * the CLI's ranges; left out, a case records what the CLI would (ds_sim_options_default). */
static void load_cases_take_every_input_flag_of_the_cli(void **state)
{
    (void)state;
    ds_error err;
    ds_study *s = parse("vehicle: {model: half-roll}\ndampers: {a: {cs: 2000}}\n"
                        "load_cases:\n"
                        "  kerb: {step: 0.04, ramp: 0.02, duration: 3, rate: 2000, substeps: 4, input-order: 3}\n"
                        "  wash: {sweep: 0.5:15:60, sweep-law: linear, velocity: 0.1, phase: anti, input-order: 1}\n"
                        "  plain: {sweep: [1, 10, 20], amplitude: 0.01}\n"
                        "analyses: {modes: true}\n",
                        &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    ds_sim_options cli;
    ds_sim_options_default(&cli);
    const ds_study_case *k = ds_study_find_case(s, "kerb"), *w = ds_study_find_case(s, "wash"),
                        *p = ds_study_find_case(s, "plain");
    assert_int_equal(k->road.kind, DS_ROAD_STEP);
    ds_check_rel(k->sim.duration, 3, EXACT, "duration");
    ds_check_rel(k->sim.rate, 2000, EXACT, "rate");
    assert_int_equal(k->sim.substeps, 4);
    assert_int_equal(k->sim.input_order, 3);
    assert_int_equal(w->road.kind, DS_ROAD_SWEEP);
    assert_int_equal(w->road.law, DS_SWEEP_LINEAR);
    assert_true(w->road.anti_phase);
    assert_int_equal(w->sim.input_order, 1);
    assert_int_equal(w->sim.substeps, cli.substeps);
    assert_int_equal(p->sim.substeps, cli.substeps);
    assert_int_equal(p->sim.input_order, cli.input_order);
    ds_check_rel(p->sim.rate, cli.rate, EXACT, "default rate is the CLI's");
    ds_study_free(s);
    const char *f[] = {"= 2: must be 1, 3 or 5", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nload_cases: {s: {step: 0.05, input-order: 2}}\n"
                 "analyses: {modes: true}\n",
                 DS_EINVAL, "load_cases.s.input-order", f);
    const char *g[] = {"= 0: must be a whole number from 1 to 1000000", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {a: {cs: 1}}\nload_cases: {s: {step: 0.05, substeps: 0}}\n"
                 "analyses: {modes: true}\n",
                 DS_EINVAL, "load_cases.s.substeps", g);
    /* vary's `ratio` (sprung mass / the car's, vary.h) is a study parameter as it is a CLI one. */
    s = parse("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}}\n"
              "analyses: {vary: {param: 'ratio=0.7:1.3:7', keep-body: true}}\n",
              &err);
    assert_non_null(s);
    assert_string_equal(s->analyses.vary_param, "ratio");
    ds_check_rel(s->analyses.vary_to, 1.3, EXACT, "ratio range");
    ds_study_free(s);
}

/* CLI options the study model has no field for yet are named as such, with the command line to use,
 * and never met with a guess at some other key. */
static void cli_options_without_a_study_field_point_to_the_command_line(void **state)
{
    (void)state;
    static const char *const no_guess[] = {"did you mean", NULL};
    static const struct {
        const char *analysis, *body, *cmd;
    } cases[] = {
        {"doe", "{load_case: w, factor: 'ls=1:2'}", "dampspec doe --factor"},
        {"doe", "{load_case: w, response: [body.rms]}", "dampspec doe --response"},
        {"compare", "{load_case: w, load: [k]}", "dampspec compare --load"},
        {"match", "{verify: true}", "dampspec match --verify"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[512], path[64], key[96];
        snprintf(text, sizeof text,
                 "vehicle: {model: quarter2}\ndampers: {a: {cs: 1}, b: {cs: 2}}\n"
                 "load_cases: {w: {sweep: 0.5:15:60, velocity: 0.1}}\nanalyses: {%s: %s}\n",
                 cases[i].analysis, cases[i].body);
        const char *flag = strstr(cases[i].cmd, "--") + 2;
        snprintf(key, sizeof key, "'%s' is not yet supported in study files", flag);
        snprintf(path, sizeof path, "analyses.%s.%s", cases[i].analysis, flag);
        const char *f[] = {key, cases[i].cmd, NULL};
        expect_error_without(text, DS_EINVAL, path, f, no_guess);
    }
}

/* The CLI options that study files now take, each with the CLI's meaning: frf --freq, sweep --window,
 * --overlap, --detrend, match --new-ms (a mass, read as the ratio to the study car's sprung mass). */
static void study_files_take_the_cli_analysis_options(void **state)
{
    (void)state;
    ds_error err;
    ds_study *s = parse("vehicle: {model: quarter2, ms: 400}\ndampers: {a: {cs: 2000}}\n"
                        "load_cases: {w: {sweep: 0.5:15:60, velocity: 0.1}}\n"
                        "analyses:\n"
                        "  frf: {freq: [0.5, 1.25, 10]}\n"
                        "  sweep: {load_case: w, estimator: welch, nfft: 4096, window: hamming, overlap: 0.75,"
                        " detrend: linear}\n"
                        "  match: {new-ms: [300, 500]}\n",
                        &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    const ds_study_analyses *a = &s->analyses;
    assert_int_equal(a->n_frf_freq, 3);
    ds_check_rel(a->frf_freq[1], 1.25, EXACT, "freq[1]");
    assert_int_equal(a->sweep_window, DS_WINDOW_HAMMING);
    assert_int_equal(a->sweep_detrend, DS_DETREND_LINEAR);
    ds_check_rel(a->sweep_overlap, 0.75, EXACT, "overlap");
    assert_int_equal(a->n_ratios, 2);
    ds_check_rel(a->ratios[0], 300.0 / 400.0, EXACT, "new-ms 300 kg on a 400 kg car");
    ds_check_rel(a->ratios[1], 500.0 / 400.0, EXACT, "new-ms 500 kg");
    ds_study_free(s);
    /* left out: the spectral defaults (Hann, 50 %, no detrending), the log grid */
    s = parse("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}}\nanalyses: {frf: true}\n", &err);
    assert_non_null(s);
    assert_int_equal(s->analyses.n_frf_freq, 0);
    assert_int_equal(s->analyses.sweep_window, DS_WINDOW_HANN);
    assert_int_equal(s->analyses.sweep_detrend, DS_DETREND_NONE);
    ds_check_rel(s->analyses.sweep_overlap, 0.5, EXACT, "default overlap");
    ds_study_free(s);
    static const struct {
        const char *analysis, *body, *param, *fragment;
    } bad[] = {
        {"frf", "{freq: [1, 2], fmin: 0.5}", "analyses.frf.freq", "alternatives"},
        {"frf", "{freq: [1, -2]}", "analyses.frf.freq[1]", "must be a number > 0 (Hz)"},
        {"sweep", "{load_case: w, window: hanning}", "analyses.sweep.window", "did you mean 'hamming'?"},
        {"sweep", "{load_case: w, detrend: quadratic}", "analyses.sweep.detrend", "accepted: none, mean, linear"},
        {"sweep", "{load_case: w, overlap: 1}", "analyses.sweep.overlap", "from 0 to below 1"},
        {"match", "{new-ms: 500, mass-ratio: 1.1}", "analyses.match.new-ms", "alternatives"},
        {"match", "{new-ms: [500, 0]}", "analyses.match.new-ms[1]", "must be a number > 0 (kg)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "vehicle: {model: quarter2}\ndampers: {a: {cs: 1}, b: {cs: 2}}\n"
                 "load_cases: {w: {sweep: 0.5:15:60, velocity: 0.1}}\nanalyses: {%s: %s}\n",
                 bad[i].analysis, bad[i].body);
        const char *f[] = {bad[i].fragment, NULL};
        expect_error(text, DS_EINVAL, bad[i].param, f);
    }
}

/* A scratch folder for files next to a study. */
static void scratch(char dir[64])
{
    snprintf(dir, 64, "/tmp/ds_test_study_%s",
             "XX"
             "XX"
             "XX" /* mkdtemp template */);
    assert_non_null(mkdtemp(dir));
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void table_file_that_does_not_exist_is_named(void **state)
{
    (void)state;
    const char *f[] = {"no_such_dyno.csv", NULL};
    expect_error("vehicle: {model: quarter2}\ndampers: {dyno: {table: no_such_dyno.csv}}\nanalyses: {modes: true}\n",
                 DS_EIO, "dampers.dyno.table", f);
}

static void table_file_that_does_not_parse_is_named(void **state)
{
    (void)state;
    char dir[64], csv[128], yaml[128];
    scratch(dir);
    snprintf(csv, sizeof csv, "%s/dyno.csv", dir);
    snprintf(yaml, sizeof yaml, "%s/study.yaml", dir);
    write_text(csv, "velocity,force\n-0.5,-700\nfast,10\n");
    write_text(yaml, "vehicle: {model: quarter2}\ndampers: {dyno: {table: dyno.csv}}\nanalyses: {modes: true}\n");
    ds_error err;
    ds_study *s = ds_study_load(yaml, &err);
    assert_null(s);
    assert_int_equal(err.code, DS_EPARSE);
    assert_string_equal(err.param, "dampers.dyno.table");
    assert_non_null(strstr(err.msg, "dyno.csv"));
    remove(csv);
    remove(yaml);
    rmdir(dir);
}

static void table_and_profile_paths_resolve_next_to_the_study(void **state)
{
    (void)state;
    char dir[64], csv[128], prof[128], yaml[128];
    scratch(dir);
    snprintf(csv, sizeof csv, "%s/dyno.csv", dir);
    snprintf(prof, sizeof prof, "%s/bump.csv", dir);
    snprintf(yaml, sizeof yaml, "%s/study.yaml", dir);
    write_text(csv, "velocity [m/s],force [N]\n-0.5,-700\n-0.1,-210\n0,0\n0.1,260\n0.5,820\n");
    write_text(prof, "time [s],height [m]\n0,0\n0.5,0\n0.6,0.04\n0.7,0\n2,0\n");
    write_text(yaml, "vehicle: {model: quarter2}\ndampers: {dyno: {table: dyno.csv}}\n"
                     "load_cases: {bump: {profile: bump.csv}}\nanalyses: {modes: true}\n");
    ds_error err;
    ds_study *s = ds_study_load(yaml, &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    const ds_damper *d = &s->dampers[0].damper;
    assert_int_equal(d->kind, DS_DAMPER_TABLE);
    /* Linear interpolation between the dyno points (0.1, 260) and (0.5, 820). */
    ds_check_rel(ds_damper_force(d, 0.3), 260 + (820 - 260) * 0.5, 1e-14, "table force between points");
    assert_int_equal(s->cases[0].road.kind, DS_ROAD_PROFILE);
    assert_int_equal(s->cases[0].road.n, 5);
    ds_check_rel(s->cases[0].sim.duration, 2.0, EXACT, "profile duration defaults to its last time");
    ds_study_free(s);
    remove(csv);
    remove(prof);
    remove(yaml);
    rmdir(dir);
}

static void a_study_file_that_cannot_be_read_is_an_io_error(void **state)
{
    (void)state;
    ds_error err;
    assert_null(ds_study_load("/nonexistent/dampspec/study.yaml", &err));
    assert_int_equal(err.code, DS_EIO);
    assert_non_null(strstr(err.msg, "/nonexistent/dampspec/study.yaml"));
}

static void every_example_study_loads(void **state)
{
    (void)state;
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/../examples", DS_TEST_DATA_DIR);
    DIR *d = opendir(dir);
    assert_non_null(d);
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".yaml") != 0) {
            continue;
        }
        char path[2048];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        ds_error err;
        ds_study *s = ds_study_load(path, &err);
        if (s == NULL) {
            print_error("%s: %s\n", path, err.msg);
        }
        assert_non_null(s);
        assert_true(s->n_dampers >= 1);
        ds_study_free(s);
        n++;
    }
    closedir(d);
    assert_true(n >= 2);
}

/* Files in the first "out.tmp-<random>" folder of dir (-1: there is none). */
static int files_in_temporary(const char *dir)
{
    DIR *d = opendir(dir);
    int files = -1;
    struct dirent *e;
    while (d != NULL && files < 0 && (e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, "out.tmp-", 8) == 0) {
            char p[512];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            DIR *t = opendir(p);
            files = 0;
            struct dirent *f;
            while (t != NULL && (f = readdir(t)) != NULL) {
                files += f->d_name[0] != '.';
            }
            if (t != NULL) {
                closedir(t);
            }
        }
    }
    if (d != NULL) {
        closedir(d);
    }
    return files;
}

/* Review of issue 6: an interrupted `dampspec run` left OUT.tmp-<random> behind. The study's run command
 * (the dampspec binary built beside this test) is stopped with SIGTERM once its temporary folder holds
 * a file; it must exit 143 and leave neither the temporary folder nor OUT. No clock: the run's sweep
 * takes far longer than reaching its first file, and the test waits on the folder, not on time. */
static void an_interrupted_run_removes_its_temporary_folder(void **state)
{
    (void)state;
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        skip();
    }
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    *slash = '\0'; /* BUILD/tests */
    slash = strrchr(self, '/');
    if (slash == NULL) {
        skip();
    }
    *slash = '\0';
    char exe[PATH_MAX + 16];
    snprintf(exe, sizeof exe, "%s/dampspec", self);
    if (access(exe, X_OK) != 0) {
        skip(); /* not the build layout this test knows: BUILD/dampspec beside BUILD/tests/ */
    }
    char dir[64], study[128], out[128];
    scratch(dir);
    snprintf(study, sizeof study, "%s/slow.yaml", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    write_text(study, "vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}, b: {cs: 3000}}\n"
                      "load_cases: {w: {sweep: 0.1:20:1000, velocity: 0.1, rate: 1000}}\n"
                      "analyses: {modes: true, sweep: {load_case: w}}\noutput: {formats: [csv]}\n");
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/dev/null", "w", stdout);
        freopen("/dev/null", "w", stderr);
        execl(exe, "dampspec", "run", study, "-o", out, "--quiet", (char *)NULL);
        _exit(127);
    }
    int status = 0, exited = 0;
    while (files_in_temporary(dir) < 1) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            exited = 1;
            break;
        }
        struct timespec nap = {0, 2000000}; /* poll every 2 ms */
        nanosleep(&nap, NULL);
    }
    if (exited) {
        print_error("the run ended (status %d) before it wrote its first file\n", status);
    }
    assert_false(exited);
    assert_int_equal(kill(pid, SIGTERM), 0);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 128 + SIGTERM);
    assert_int_equal(files_in_temporary(dir), -1);
    struct stat sb;
    assert_int_not_equal(stat(out, &sb), 0);
    unlink(study);
    rmdir(dir);
}

static void free_accepts_null(void **state)
{
    (void)state;
    ds_study_free(NULL);
    assert_null(ds_study_find_case(NULL, "x"));
    assert_null(ds_study_find_damper(NULL, "x"));
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(default_study_holds_the_thesis_reference_car),
        cmocka_unit_test(default_dampers_are_the_fig_3_13_ratios_applied_to_c_s),
        cmocka_unit_test(default_text_is_what_the_default_study_parses),
        cmocka_unit_test(every_form_of_damper_builds_the_right_curve),
        cmocka_unit_test(a_damper_side_in_the_cli_text_form_is_the_cli_curve),
        cmocka_unit_test(yaml_syntax_error_reports_file_line_and_column),
        cmocka_unit_test(unknown_key_names_it_and_the_closest_valid_key),
        cmocka_unit_test(unknown_name_far_from_every_valid_one_lists_them_without_a_guess),
        cmocka_unit_test(missing_required_field_is_named_with_its_path),
        cmocka_unit_test(empty_analysis_value_names_its_missing_required_field),
        cmocka_unit_test(wrong_type_is_named_with_its_path),
        cmocka_unit_test(value_out_of_range_is_named_with_its_path_and_value),
        cmocka_unit_test(references_to_cases_and_dampers_are_checked),
        cmocka_unit_test(duplicate_keys_and_unknown_formats_are_refused),
        cmocka_unit_test(analysis_options_use_the_cli_names),
        cmocka_unit_test(load_cases_take_every_input_flag_of_the_cli),
        cmocka_unit_test(cli_options_without_a_study_field_point_to_the_command_line),
        cmocka_unit_test(table_file_that_does_not_exist_is_named),
        cmocka_unit_test(table_file_that_does_not_parse_is_named),
        cmocka_unit_test(table_and_profile_paths_resolve_next_to_the_study),
        cmocka_unit_test(a_study_file_that_cannot_be_read_is_an_io_error),
        cmocka_unit_test(every_example_study_loads),
        cmocka_unit_test(an_interrupted_run_removes_its_temporary_folder),
        cmocka_unit_test(free_accepts_null),
        cmocka_unit_test(study_files_take_the_cli_analysis_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
