/* test_report.c: `dampspec run`'s engine (report.h): results.json agrees with the CLI's --json for modes and
 * a step (one source of truth), its modes agree with the roots of the characteristic polynomial
 * (independent), the page's tables and the CSVs hold results.json's numbers, band mean + vibration recompose
 * the time RMS, round-off is printed as zero, the F-v range covers what the runs reach, the folder is
 * all-or-nothing, the output formats are honoured, the page is self-contained, base64 follows RFC 4648.
 * SPDX-License-Identifier: MIT */
#include <dirent.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gsl/gsl_poly.h>
#include <jansson.h>

#include <dampspec/report.h>
#include <dampspec/study.h>

#include "ds_check.h"

/* results.json and the CLI call the same library functions on the same doubles (the flags below are
 * printed with %.17g, which reads back exactly) and print through the same json.h: only a last-digit
 * difference in printing could remain. */
#define SAME_PATH_RTOL (4 * DBL_EPSILON)
/* DESIGN 6: on a linear car the swept-sine estimate (whole-record spectra, response rung out) matches the
 * analytic transmissibility within 0.2 % over 0.5-15 Hz. */
#define SWEEP_ESTIMATE_RTOL 2e-3
/* Effects recomputed from the run table in results.json: sums of 8 numbers, a few ulps of the largest. */
#define EFFECT_RTOL 1e-12
/* Eigenvalues of the state matrix vs GSL's companion-matrix roots of the quartic det(M s^2 + C s + K):
 * both backward stable, condition of well-separated simple roots of a scaled quartic ~1e2-1e3. */
#define POLY_ROOT_RTOL 1e-9
/* time RMS^2 = mean^2 + vibration^2 over the same samples: two summation orders of a few thousand doubles
 * (measured 3e-15; a band-edge sample selected differently would show as ~1e-4). */
#define BAND_SPLIT_RTOL 1e-12
/* A linear car has no jacking: its band mean displacement is a residue of the sweep's start transient,
 * well below a tenth of the vibration in every sector above 1 Hz. */
#define LINEAR_MEAN_FRACTION 0.1
/* The report's round-off threshold (report_figures.c ROUND_OFF_FRACTION): roll of a symmetric half car on an
 * in-phase step is exactly zero by construction, the integrator leaves ~1e-15 of the bounce. */
#define ROUND_OFF_FRACTION 1e-12
/* Nice axis limits 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 x 10^k: the widest gap between neighbours is 1.25. */
#define NICE_LIMIT_MAX_RATIO (1.25 + 1e-9)
/* CSV numbers read back the double results.json printed (both shortest round-trip forms). */
#define CSV_JSON_RTOL 0
/* HTML table cells print 5 significant digits (%.5g): half a unit in the 5th digit, <= 5e-5 relative. */
#define CELL_RTOL 5.0001e-5

static const char small_study[] =
    "title: small\n"
    "vehicle: {model: quarter2}\n"
    "dampers:\n"
    "  lin: {cs: 2113.62}\n"
    "  knee: {rebound: [2536.344, 1268.172, 0.1], compression: [1690.896, 1268.172, 0.1]}\n"
    "load_cases:\n"
    "  bump: {step: 0.04, duration: 1.5, rate: 500}\n"
    "analyses:\n"
    "  modes: true\n"
    "  frf: {fmin: 0.5, fmax: 15, points: 60}\n"
    "  step: {load_case: bump}\n";

static void make_scratch(char dir[64])
{
    snprintf(dir, 64, "/tmp/ds_test_report_%s",
             "XX"
             "XX"
             "XX" /* mkdtemp template */);
    assert_non_null(mkdtemp(dir));
}

/* Remove a scratch tree two levels deep (the scratch folder and the output folders in it). */
static void remove_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        char p[1024];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat sb;
        if (stat(p, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            remove_tree(p);
        } else {
            remove(p);
        }
    }
    closedir(d);
    rmdir(dir);
}

static ds_study *study_from(const char *text)
{
    ds_error err;
    ds_study *s = ds_study_parse(text, strlen(text), "test.yaml", ".", &err);
    if (s == NULL) {
        print_error("%s\n", err.msg);
    }
    assert_non_null(s);
    return s;
}

static json_t *load_json(const char *path)
{
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (root == NULL) {
        print_error("%s:%d: %s\n", path, je.line, je.text);
    }
    assert_non_null(root);
    return root;
}

/* Every key of `want` is in `got` with an equal value (numbers to rtol; null where want is null). */
static void check_json(const json_t *got, const json_t *want, double rtol, const char *path)
{
    if (json_is_number(want)) {
        if (!json_is_number(got)) {
            print_error("%s: expected a number\n", path);
        }
        assert_true(json_is_number(got));
        ds_check_rel(json_number_value(got), json_number_value(want), rtol, "%s", path);
    } else if (json_is_object(want)) {
        assert_true(json_is_object(got));
        const char *key;
        json_t *v;
        json_object_foreach((json_t *)want, key, v)
        {
            char sub[256];
            snprintf(sub, sizeof sub, "%s.%s", path, key);
            json_t *g = json_object_get(got, key);
            if (g == NULL) {
                print_error("%s: missing in results.json\n", sub);
            }
            assert_non_null(g);
            check_json(g, v, rtol, sub);
        }
    } else if (json_is_array(want)) {
        assert_true(json_is_array(got));
        assert_int_equal(json_array_size(got), json_array_size(want));
        for (size_t i = 0; i < json_array_size(want); i++) {
            char sub[256];
            snprintf(sub, sizeof sub, "%s[%zu]", path, i);
            check_json(json_array_get(got, i), json_array_get(want, i), rtol, sub);
        }
    } else if (json_is_string(want)) {
        assert_true(json_is_string(got));
        assert_string_equal(json_string_value(got), json_string_value(want));
    } else {
        if (!json_equal((json_t *)got, (json_t *)want)) {
            print_error("%s: values differ\n", path);
        }
        assert_true(json_equal((json_t *)got, (json_t *)want));
    }
}

/* The dampspec executable sits one folder above the unit tests (build/tests/test_report -> build/dampspec). */
static void cli_path(char out[1024])
{
    char self[1024];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    assert_true(n > 0);
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    assert_non_null(slash);
    *slash = '\0';
    assert_true(snprintf(out, 1024, "%s/../dampspec", self) < 1024);
    if (access(out, X_OK) != 0) {
        print_error("the dampspec executable is not at %s: build the 'dampspec' target first\n", out);
    }
    assert_int_equal(access(out, X_OK), 0);
}

static json_t *run_cli_json(const char *cmd)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    json_error_t je;
    json_t *root = json_loadf(p, 0, &je);
    int rc = pclose(p);
    if (root == NULL || rc != 0) {
        print_error("'%s' failed (status %d): %s\n", cmd, rc, je.text);
    }
    assert_non_null(root);
    assert_int_equal(rc, 0);
    return root;
}

/* The CLI's DAMPER flags for a results.json damper entry. */
static void damper_flags(const json_t *d, char *out, size_t cap)
{
    const char *kind = json_string_value(json_object_get(d, "kind"));
    const json_t *rb = json_object_get(json_object_get(d, "curve"), "rebound");
    const json_t *cp = json_object_get(json_object_get(d, "curve"), "compression");
    double rls = json_number_value(json_object_get(rb, "ls")), cls = json_number_value(json_object_get(cp, "ls"));
    if (strcmp(kind, "linear") == 0) {
        snprintf(out, cap, "--cs %.17g", rls);
    } else if (strcmp(kind, "asymmetric") == 0) {
        snprintf(out, cap, "--rebound %.17g --compression %.17g", rls, cls);
    } else {
        assert_string_equal(kind, "knee");
        snprintf(out, cap, "--rebound %.17g,%.17g,%.17g --compression %.17g,%.17g,%.17g", rls,
                 json_number_value(json_object_get(rb, "hs")), json_number_value(json_object_get(rb, "knee")), cls,
                 json_number_value(json_object_get(cp, "hs")), -json_number_value(json_object_get(cp, "knee")));
    }
}

static void default_study_agrees_with_the_cli_for_modes_and_the_step(void **state)
{
    (void)state;
    char dir[64], out[128], file[256], exe[1024];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    cli_path(exe);
    ds_error err;
    ds_study *s = ds_study_default(&err);
    assert_non_null(s);
    ds_report_options opt;
    ds_report_options_default(&opt);
    ds_status st = ds_report_run(s, out, &opt, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    const json_t *dampers = json_object_get(res, "dampers");
    assert_int_equal(json_array_size(dampers), 3);
    const json_t *step = json_object_get(res, "step");
    double amplitude = json_number_value(json_object_get(step, "amplitude"));
    double duration = json_number_value(json_object_get(step, "duration"));
    double rate = json_number_value(json_object_get(step, "rate"));
    ds_check_rel(amplitude, 0.05, 0, "the default step is the thesis's 0.05 m");
    for (size_t i = 0; i < json_array_size(dampers); i++) {
        const json_t *d = json_array_get(dampers, i);
        const char *name = json_string_value(json_object_get(d, "name"));
        char flags[512], cmd[2048];
        damper_flags(d, flags, sizeof flags);
        snprintf(cmd, sizeof cmd, "'%s' modes %s --json", exe, flags);
        json_t *cli = run_cli_json(cmd);
        /* The CLI echoes its damper's SPEC beside the modes; results.json keeps it under dampers[]. */
        json_object_del(cli, "damper");
        assert_non_null(json_object_get(cli, "modes"));
        check_json(json_object_get(json_object_get(res, "modes"), name), cli, SAME_PATH_RTOL, name);
        json_decref(cli);
        snprintf(cmd, sizeof cmd, "'%s' simulate --step %.17g --duration %.17g --rate %.17g %s --json", exe, amplitude,
                 duration, rate, flags);
        cli = run_cli_json(cmd);
        check_json(json_object_get(json_object_get(step, "dampers"), name), json_object_get(cli, "metrics"),
                   SAME_PATH_RTOL, name);
        json_decref(cli);
    }
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

static void modes_are_the_roots_of_the_characteristic_polynomial(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from(small_study);
    ds_error err;
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    /* det(M s^2 + C s + K) of the 2-DoF car, C with the linear damper c between the masses:
     * (m_s s^2 + c s + k)(m_u s^2 + (c + c_t) s + k + k_t) - (c s + k)^2, coefficients in ascending order. */
    const ds_vehicle *v = &s->vehicle;
    double c = 2113.62;
    double a[3] = {v->k_s, c, v->m_s}, b[3] = {v->k_s + v->k_t, c + v->c_t, v->m_u}, q[3] = {v->k_s, c, 0};
    double poly[5] = {0};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            if (i + j < 5) {
                poly[i + j] += a[i] * b[j] - q[i] * q[j];
            }
        }
    }
    double z[8];
    gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(5);
    assert_int_equal(gsl_poly_complex_solve(poly, 5, w, z), 0);
    gsl_poly_complex_workspace_free(w);
    const json_t *modes = json_object_get(json_object_get(json_object_get(res, "modes"), "lin"), "modes");
    assert_int_equal(json_array_size(modes), 2);
    for (size_t m = 0; m < 2; m++) {
        const json_t *pole = json_object_get(json_array_get(modes, m), "pole");
        double re = json_number_value(json_object_get(pole, "re")), im = json_number_value(json_object_get(pole, "im"));
        /* The root with positive imaginary part closest to this pole. */
        double best = INFINITY, bre = NAN, bim = NAN;
        for (int r = 0; r < 4; r++) {
            double d = hypot(z[2 * r] - re, z[2 * r + 1] - im);
            if (z[2 * r + 1] > 0 && d < best) {
                best = d;
                bre = z[2 * r];
                bim = z[2 * r + 1];
            }
        }
        double mag = hypot(bre, bim);
        ds_check_abs(re, bre, POLY_ROOT_RTOL * mag, "Re p of mode %zu", m);
        ds_check_abs(im, bim, POLY_ROOT_RTOL * mag, "Im p of mode %zu", m);
        ds_check_rel(json_number_value(json_object_get(json_array_get(modes, m), "zeta")), -bre / mag, POLY_ROOT_RTOL,
                     "zeta of mode %zu", m);
    }
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

/* |x_s / y| of the 2-DoF car in closed form: X_s/Y = (c s + k)(c_t s + k_t) / det(M s^2 + C s + K), s = i w. */
static double closed_form_transmissibility(const ds_vehicle *v, double c, double f_hz)
{
    double w = 2 * 3.14159265358979323846 * f_hz;
    /* Complex arithmetic by hand: (a + ib). */
    double ar = v->m_s * -w * w + v->k_s, ai = c * w;                     /* m_s s^2 + c s + k */
    double br = v->m_u * -w * w + v->k_s + v->k_t, bi = (c + v->c_t) * w; /* m_u s^2 + (c+c_t) s + k + k_t */
    double qr = v->k_s, qi = c * w;                                       /* c s + k */
    double dr = ar * br - ai * bi - (qr * qr - qi * qi), di = ar * bi + ai * br - 2 * qr * qi;
    double nr = qr * v->k_t - qi * v->c_t * w, ni = qr * v->c_t * w + qi * v->k_t; /* (c s + k)(c_t s + k_t) */
    return hypot(nr, ni) / hypot(dr, di);
}

static void sweep_estimate_of_a_linear_car_matches_the_closed_form(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from("vehicle: {model: quarter2}\n"
                             "dampers: {lin: {cs: 2113.62}}\n"
                             "load_cases: {sw: {sweep: 0.3:18:80, velocity: 0.1, duration: 86, rate: 1000}}\n"
                             "analyses: {sweep: {load_case: sw}}\n"
                             "output: {formats: [csv]}\n");
    ds_error err;
    ds_status st = ds_report_run(s, out, NULL, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    snprintf(file, sizeof file, "%s/sweep_estimate.csv", out);
    FILE *f = fopen(file, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "lin body_displacement estimate"));
    size_t checked = 0;
    double worst = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        double fr, est;
        if (sscanf(line, "%lf,%lf", &fr, &est) != 2 || fr < 0.5 || fr > 15) {
            continue;
        }
        double want = closed_form_transmissibility(&s->vehicle, 2113.62, fr);
        double rel = fabs(est - want) / want;
        if (rel > worst) {
            worst = rel;
        }
        ds_check_rel(est, want, SWEEP_ESTIMATE_RTOL, "swept-sine |x_s/y| at %.4f Hz", fr);
        checked++;
    }
    fclose(f);
    assert_true(checked > 1000);
    print_message("sweep estimate vs closed form over 0.5-15 Hz: %zu bins, worst relative error %.3g\n", checked,
                  worst);
    ds_study_free(s);
    remove_tree(dir);
}

/* The sectors' band mean and mean-removed RMS recompose the library's time RMS, a linear damper shows no
 * mean offset, and the stiffer-in-rebound damper pulls the body down (jacking) in the wheel-hop sector. */
static void band_mean_and_vibration_recompose_the_time_rms_and_show_the_jacking(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from("vehicle: {model: quarter2}\n"
                             "dampers: {lin: {cs: 2113.62}, asym: {rebound: 2536.344, compression: 1690.896}}\n"
                             "load_cases: {sw: {sweep: 0.5:15:30, velocity: 0.1, duration: 32, rate: 400}}\n"
                             "analyses: {sweep: {load_case: sw, bands: [1, 3, 8, 15]}}\n"
                             "output: {formats: [csv]}\n");
    ds_error err;
    ds_status st = ds_report_run(s, out, NULL, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *root = load_json(file);
    json_t *dampers = json_object_get(json_object_get(root, "sweep"), "dampers");
    const char *names[2] = {"lin", "asym"};
    double worst = 0;
    for (int d = 0; d < 2; d++) {
        json_t *dj = json_object_get(dampers, names[d]);
        json_t *tr = json_object_get(dj, "time_rms"), *bm = json_object_get(dj, "band_mean"),
               *vib = json_object_get(dj, "mean_removed_rms");
        assert_non_null(bm);
        assert_non_null(vib);
        const char *key;
        json_t *v;
        json_object_foreach(tr, key, v)
        {
            for (size_t b = 0; b < json_array_size(v); b++) {
                double rms = json_number_value(json_array_get(v, b));
                double m = json_number_value(json_array_get(json_object_get(bm, key), b));
                double a = json_number_value(json_array_get(json_object_get(vib, key), b));
                double back = sqrt(m * m + a * a);
                if (fabs(back - rms) / rms > worst) {
                    worst = fabs(back - rms) / rms;
                }
                ds_check_rel(back, rms, BAND_SPLIT_RTOL, "%s %s band %zu: sqrt(mean^2 + vibration^2)", names[d],
                             key, b);
                if (d == 0 && strstr(key, "displacement") != NULL) {
                    assert_true(fabs(m) < LINEAR_MEAN_FRACTION * a);
                }
            }
        }
    }
    /* Rebound stronger than compression: the damper resists extension more, the body settles lower. */
    double m_asym = json_number_value(
        json_array_get(json_object_get(json_object_get(json_object_get(dampers, "asym"), "band_mean"),
                                       "body_displacement"),
                       2));
    double a_asym = json_number_value(
        json_array_get(json_object_get(json_object_get(json_object_get(dampers, "asym"), "mean_removed_rms"),
                                       "body_displacement"),
                       2));
    print_message("8-15 Hz asym body: mean %.4g m, vibration %.4g m; worst recomposition error %.3g\n", m_asym,
                  a_asym, worst);
    assert_true(m_asym < 0);
    assert_true(fabs(m_asym) > a_asym);
    json_decref(root);
    snprintf(file, sizeof file, "%s/band_rms.csv", out);
    FILE *f = fopen(file, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "asym body_displacement band mean [m]"));
    assert_non_null(strstr(line, "asym body_displacement mean-removed RMS [m]"));
    fclose(f);
    ds_study_free(s);
    remove_tree(dir);
}

static const char half_roll_step[] = "vehicle: {model: half-roll, m: 878.76, ix: 820, m1: 42.27, m2: 42.27, k: 22589.2,"
                                     " kt: 200000, b1: 0.7, b2: 0.7, kr: 0}\n"
                                     "dampers: {lin: {cs: 2113.62}}\n"
                                     "load_cases: {bump: {step: 0.03, duration: 2, rate: 500}}\n"
                                     "analyses: {step: {load_case: bump}}\n"
                                     "output: {formats: [csv]}\n";

/* The cells of the HTML table row that starts with <tr><td>NAME</td> after marker, NUL-separated into
 * cells[] (the damper name first). Returns the number of cells. */
static size_t table_row(const char *html, const char *marker, const char *name, char cells[][64], size_t cap)
{
    const char *from = strstr(html, marker);
    assert_non_null(from);
    char head[128];
    snprintf(head, sizeof head, "<tr><td>%s</td>", name);
    const char *row = strstr(from, head);
    assert_non_null(row);
    const char *end = strstr(row, "</tr>");
    assert_non_null(end);
    size_t n = 0;
    for (const char *q = strstr(row, "<td>"); q != NULL && q < end && n < cap; q = strstr(q + 4, "<td>")) {
        const char *e = strstr(q, "</td>");
        size_t len = (size_t)(e - (q + 4));
        if (len > 63) {
            len = 63;
        }
        memcpy(cells[n], q + 4, len);
        cells[n][len] = '\0';
        n++;
    }
    return n;
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)len + 1);
    assert_non_null(text);
    assert_int_equal(fread(text, 1, (size_t)len, f), (size_t)len);
    text[len] = '\0';
    fclose(f);
    return text;
}

/* An in-phase step on a symmetric half car leaves the roll at rest: results.json keeps the integrator's
 * raw 1e-15, the step table prints the roll's peak acceleration as 0 and its step shape as "-", while the
 * bounce's real numbers stay; the headers carry units (rad/s^2 for the roll). */
static void round_off_roll_of_an_in_phase_step_prints_as_zero(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from(half_roll_step);
    ds_error err;
    ds_status st = ds_report_run(s, out, NULL, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *root = load_json(file);
    json_t *lin = json_object_get(json_object_get(json_object_get(root, "step"), "dampers"), "lin");
    double roll_acc = json_number_value(json_object_get(json_object_get(lin, "roll"), "peak_acceleration"));
    double bounce_acc = json_number_value(json_object_get(json_object_get(lin, "bounce"), "peak_acceleration"));
    print_message("roll peak acc %.3g rad/s^2 vs bounce %.5g m/s^2\n", roll_acc, bounce_acc);
    assert_true(fabs(roll_acc) < ROUND_OFF_FRACTION * fabs(bounce_acc));
    snprintf(file, sizeof file, "%s/report.html", out);
    char *html = read_text(file);
    assert_non_null(strstr(html, "<th>roll peak acc. [rad/s^2]</th>"));
    assert_non_null(strstr(html, "<th>bounce peak acc. [m/s^2]</th>"));
    char cells[24][64];
    size_t n = table_row(html, "id=\"step\"", "lin", cells, 24);
    assert_true(n >= 7);
    /* cells: damper, bounce overshoot, settling, peak acc., roll overshoot, settling, peak acc. */
    assert_string_equal(cells[4], "-");
    assert_string_equal(cells[5], "-");
    assert_string_equal(cells[6], "0");
    ds_check_rel(strtod(cells[3], NULL), bounce_acc, 1e-4, "bounce peak acc. cell (5 significant digits)");
    free(html);
    json_decref(root);
    ds_study_free(s);
    remove_tree(dir);
}

/* The F-v chart covers the damper velocities the step reaches (results.json's damper_velocity min/max)
 * and every point of a dyno-table curve beyond them, on a nice round limit at most 1.25 x what it must
 * cover. */
static void fv_range_covers_the_step_velocities_and_the_table_breakpoints(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    /* A table curve with breakpoints out to +-3 m/s, beyond what a 4 cm step reaches (~1.9 m/s). */
    char table[128], text[1024];
    snprintf(table, sizeof table, "%s/dyno.csv", dir);
    FILE *tf = fopen(table, "w");
    assert_non_null(tf);
    fputs("velocity,force\n-3,-4000\n-0.1,-200\n0,0\n0.1,300\n3,6000\n", tf);
    fclose(tf);
    snprintf(text, sizeof text,
             "vehicle: {model: quarter2}\n"
             "dampers:\n"
             "  lin: {cs: 2113.62}\n"
             "  dyno: {table: %s}\n"
             "load_cases: {bump: {step: 0.04, duration: 1.5, rate: 500}}\n"
             "analyses: {step: {load_case: bump}}\n"
             "output: {formats: [csv, svg]}\n",
             table);
    ds_study *s = study_from(text);
    ds_error err;
    ds_status st = ds_report_run(s, out, NULL, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *root = load_json(file);
    double need = 0;
    const char *key;
    json_t *d;
    json_object_foreach(json_object_get(json_object_get(root, "step"), "dampers"), key, d)
    {
        json_t *dv = json_object_get(d, "damper_velocity");
        need = fmax(need, fmax(-json_number_value(json_object_get(dv, "min")),
                               json_number_value(json_object_get(dv, "max"))));
    }
    size_t i;
    json_t *o;
    json_array_foreach(json_object_get(root, "dampers"), i, o)
    {
        size_t k;
        json_t *bp;
        json_array_foreach(json_object_get(o, "breakpoints"), k, bp)
        {
            need = fmax(need, fabs(json_number_value(bp)));
        }
    }
    need = fmax(need, 3.0); /* the table's outermost rows (no kinks, so not among the breakpoints) */
    json_decref(root);
    snprintf(file, sizeof file, "%s/fv_curves.csv", out);
    FILE *f = fopen(file, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    double vmin = INFINITY, vmax = -INFINITY, v;
    while (fgets(line, sizeof line, f) != NULL) {
        if (sscanf(line, "%lf", &v) == 1) {
            vmin = fmin(vmin, v);
            vmax = fmax(vmax, v);
        }
    }
    fclose(f);
    print_message("F-v range +-%g m/s for a need of %.4g m/s\n", vmax, need);
    assert_true(vmax >= need && -vmin >= need);
    assert_true(vmax <= NICE_LIMIT_MAX_RATIO * need);
    double mant = vmax / pow(10, floor(log10(vmax)));
    static const double nice[] = {1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8};
    int is_nice = 0;
    for (size_t k = 0; k < sizeof nice / sizeof nice[0]; k++) {
        is_nice = is_nice || fabs(mant - nice[k]) < 1e-9;
    }
    assert_true(is_nice);
    /* Forces up to 6 kN: the force axis is labelled in kN (PLplot's SVG writes "&#xHH;" per character). */
    snprintf(file, sizeof file, "%s/fv_curves.svg", out);
    char *svg = read_text(file);
    assert_non_null(strstr(svg, "&#x5b;&#x6b;&#x4e;&#x5d;")); /* "[kN]" */
    free(svg);
    ds_study_free(s);
    remove_tree(dir);
}

/* Split a CSV line (no quoted fields) into at most cap fields, in place. */
static size_t csv_fields(char *line, char *field[], size_t cap)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < cap;) {
        field[n++] = p;
        char *comma = strchr(p, ',');
        if (comma == NULL) {
            break;
        }
        *comma = '\0';
        p = comma + 1;
    }
    return n;
}


/* compare.csv, modes.csv and doe_effects.csv name their rows (metric and unit; damper and mode label;
 * response and unit), and every named row holds results.json's numbers for that name. */
static void table_csvs_name_their_rows_as_results_json_does(void **state)
{
    (void)state;
    char dir[64], out[128], file[256], line[8192];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_error err;
    ds_study *s = ds_study_default(&err);
    assert_non_null(s);
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    char *f[64];
    size_t checked = 0;

    snprintf(file, sizeof file, "%s/compare.csv", out);
    FILE *fp = fopen(file, "r");
    assert_non_null(fp);
    assert_non_null(fgets(line, sizeof line, fp));
    assert_int_equal(strncmp(line, "metric,unit,linear,", 19), 0);
    json_t *metrics = json_object_get(json_object_get(res, "compare"), "metrics");
    for (size_t k = 0; fgets(line, sizeof line, fp) != NULL; k++) {
        size_t n = csv_fields(line, f, 64);
        json_t *m = json_array_get(metrics, k);
        assert_non_null(m);
        assert_string_equal(f[0], json_string_value(json_object_get(m, "name")));
        assert_string_equal(f[1], json_string_value(json_object_get(m, "unit")));
        json_t *vals = json_object_get(m, "values");
        assert_int_equal(n, 2 + 2 * json_array_size(vals));
        for (size_t i = 0; i < json_array_size(vals); i++) {
            json_t *v = json_array_get(vals, i);
            if (json_is_number(v)) {
                ds_check_rel(strtod(f[2 + i], NULL), json_number_value(v), CSV_JSON_RTOL, "compare %s", f[0]);
                checked++;
            } else {
                assert_string_equal(f[2 + i], "");
            }
        }
    }
    fclose(fp);

    snprintf(file, sizeof file, "%s/modes.csv", out);
    fp = fopen(file, "r");
    assert_non_null(fp);
    assert_non_null(fgets(line, sizeof line, fp));
    assert_int_equal(strncmp(line, "damper,mode,f_n [Hz]", 20), 0);
    size_t rows = 0;
    while (fgets(line, sizeof line, fp) != NULL) {
        csv_fields(line, f, 64);
        json_t *modes = json_object_get(json_object_get(json_object_get(res, "modes"), f[0]), "modes");
        assert_non_null(modes);
        size_t i;
        json_t *m, *found = NULL;
        json_array_foreach(modes, i, m)
        {
            if (strcmp(json_string_value(json_object_get(m, "label")), f[1]) == 0) {
                found = m;
            }
        }
        assert_non_null(found);
        ds_check_rel(strtod(f[2], NULL), json_number_value(json_object_get(found, "f_n")), CSV_JSON_RTOL, "%s %s f_n",
                     f[0], f[1]);
        ds_check_rel(strtod(f[3], NULL), json_number_value(json_object_get(found, "zeta")), CSV_JSON_RTOL,
                     "%s %s zeta", f[0], f[1]);
        rows++;
        checked += 2;
    }
    fclose(fp);
    assert_int_equal(rows, 6);

    snprintf(file, sizeof file, "%s/doe_effects.csv", out);
    fp = fopen(file, "r");
    assert_non_null(fp);
    assert_non_null(fgets(line, sizeof line, fp));
    assert_int_equal(strncmp(line, "response,unit", 13), 0);
    json_t *responses = json_object_get(json_object_get(res, "doe"), "responses");
    for (size_t k = 0; fgets(line, sizeof line, fp) != NULL; k++) {
        size_t n = csv_fields(line, f, 64);
        json_t *r = json_array_get(responses, k);
        assert_non_null(r);
        assert_string_equal(f[0], json_string_value(json_object_get(r, "name")));
        assert_string_equal(f[1], json_string_value(json_object_get(r, "unit")));
        json_t *eff = json_object_get(r, "effects");
        assert_int_equal(n, 2 + json_array_size(eff));
        for (size_t i = 0; i < json_array_size(eff); i++) {
            json_t *e = json_array_get(eff, i);
            double want = json_is_object(e) ? json_number_value(json_object_get(e, "effect")) : json_number_value(e);
            ds_check_rel(strtod(f[2 + i], NULL), want, CSV_JSON_RTOL, "effect of column %zu on %s", i, f[0]);
            checked++;
        }
    }
    fclose(fp);
    print_message("%zu CSV numbers equal to results.json's\n", checked);
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

enum { MAX_ROWS = 64, MAX_CELLS = 24 };
typedef char table_cells[MAX_ROWS][MAX_CELLS][64];

/* The data rows (<tr> with <td> cells) of the first table after marker: cells[row][col]. Returns the
 * number of rows; ncols[row] their cell counts. */
static size_t table_rows(const char *html, const char *marker, table_cells cells, size_t ncols[MAX_ROWS])
{
    const char *from = strstr(html, marker);
    assert_non_null(from);
    const char *tab = strstr(from, "<table>");
    assert_non_null(tab);
    const char *end = strstr(tab, "</table>");
    size_t n = 0;
    for (const char *row = strstr(tab, "<tr><td>"); row != NULL && row < end && n < MAX_ROWS;
         row = strstr(row + 1, "<tr><td>")) {
        const char *rend = strstr(row, "</tr>");
        size_t k = 0;
        for (const char *q = strstr(row, "<td>"); q != NULL && q < rend && k < MAX_CELLS; q = strstr(q + 4, "<td>")) {
            const char *e = strstr(q, "</td>");
            size_t len = (size_t)(e - (q + 4));
            len = len > 63 ? 63 : len;
            memcpy(cells[n][k], q + 4, len);
            cells[n][k][len] = '\0';
            k++;
        }
        ncols[n++] = k;
    }
    return n;
}

static double jnum(const json_t *o, const char *key)
{
    const json_t *v = json_object_get(o, key);
    if (!json_is_number(v)) {
        print_error("results.json: '%s' is not a number\n", key);
    }
    assert_true(json_is_number(v));
    return json_number_value(v);
}

/* The page's matching and modes tables print, cell by cell, the numbers results.json holds for the same
 * row (to the cells' 5 significant digits), so a table that shows another column's or row's value (the
 * shared-buffer bug of 35ede91) cannot pass. */
static void html_matching_and_modes_tables_show_results_json_numbers(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_error err;
    ds_study *s = ds_study_default(&err);
    assert_non_null(s);
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    snprintf(file, sizeof file, "%s/report.html", out);
    char *html = read_text(file);
    static table_cells cells;
    size_t ncols[MAX_ROWS], checked = 0;

    /* Matching: m_s'/m_s, k', c', gain, body zeta, wheel-hop zeta ref / new, body and wheel RMS diff. */
    json_t *points = json_object_get(json_object_get(res, "match"), "points");
    const json_t *ref_modes = json_object_get(json_object_get(json_object_get(res, "modes"), "linear"), "modes");
    double ref_wheel_zeta = NAN;
    for (size_t k = 0; k < json_array_size(ref_modes); k++) {
        const json_t *m = json_array_get(ref_modes, k);
        if (strcmp(json_string_value(json_object_get(m, "label")), "wheel_hop") == 0) {
            ref_wheel_zeta = jnum(m, "zeta");
        }
    }
    size_t n = table_rows(html, "<section id=\"match\"", cells, ncols);
    assert_int_equal(n, json_array_size(points));
    for (size_t r = 0; r < n; r++) {
        const json_t *pt = json_array_get(points, r);
        const json_t *ver = json_object_get(pt, "verification");
        assert_int_equal(ncols[r], 8);
        double want[8] = {jnum(pt, "mass_ratio"), jnum(pt, "k_new"),     jnum(pt, "c_new"),
                          jnum(pt, "gain"),       jnum(pt, "body_zeta"), ref_wheel_zeta + jnum(pt, "wheel_dzeta"),
                          jnum(ver, "body_rms_rel"), jnum(ver, "wheel_rms_rel")};
        for (size_t k = 0; k < 8; k++) {
            const char *txt = cells[r][k];
            if (k == 5) { /* "ref / new" */
                ds_check_rel(strtod(txt, NULL), ref_wheel_zeta, CELL_RTOL, "matching row %zu wheel zeta ref", r);
                txt = strstr(txt, " / ");
                assert_non_null(txt);
                txt += 3;
            }
            double got = strtod(txt, NULL);
            if (want[k] == 0) {
                assert_true(got == 0);
            } else {
                ds_check_rel(got, want[k], CELL_RTOL, "matching row %zu column %zu", r, k);
            }
            checked++;
        }
    }

    /* Modes: damper, mode, f_n, zeta, omega_n, pole "re &plusmn; imi". */
    n = table_rows(html, "<section id=\"modes\"", cells, ncols);
    size_t rows = 0;
    for (size_t r = 0; r < n; r++) {
        const json_t *modes = json_object_get(json_object_get(json_object_get(res, "modes"), cells[r][0]), "modes");
        assert_non_null(modes);
        const json_t *m = NULL;
        for (size_t k = 0; k < json_array_size(modes); k++) {
            if (strcmp(json_string_value(json_object_get(json_array_get(modes, k), "label")), cells[r][1]) == 0) {
                m = json_array_get(modes, k);
            }
        }
        assert_non_null(m);
        ds_check_rel(strtod(cells[r][2], NULL), jnum(m, "f_n"), CELL_RTOL, "%s %s f_n", cells[r][0], cells[r][1]);
        ds_check_rel(strtod(cells[r][3], NULL), jnum(m, "zeta"), CELL_RTOL, "%s %s zeta", cells[r][0], cells[r][1]);
        ds_check_rel(strtod(cells[r][4], NULL), jnum(m, "omega_n"), CELL_RTOL, "%s %s omega_n", cells[r][0],
                     cells[r][1]);
        const json_t *pole = json_object_get(m, "pole");
        ds_check_rel(strtod(cells[r][5], NULL), jnum(pole, "re"), CELL_RTOL, "%s %s Re p", cells[r][0], cells[r][1]);
        const char *im = strstr(cells[r][5], "&plusmn; ");
        assert_non_null(im);
        ds_check_rel(strtod(im + 9, NULL), fabs(jnum(pole, "im")), CELL_RTOL, "%s %s Im p", cells[r][0],
                     cells[r][1]);
        checked += 5;
        rows++;
    }
    assert_int_equal(rows, 6);
    print_message("%zu HTML cells equal to results.json to 5 significant digits\n", checked);
    free(html);
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

/* keep-body: results.json's vary records keep_body and spacing, and the reading says the damping is
 * re-matched (not "the same damper controls that mode less"); the page's table is modes_vary's. */
static void keep_body_parameter_study_says_so_and_records_it(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from("vehicle: {model: quarter2}\n"
                             "dampers: {lin: {cs: 2113.62}}\n"
                             "analyses: {vary: {param: ms, from: 300, to: 600, points: 5, damper: lin,"
                             " spacing: log, keep-body: true}}\n"
                             "output: {formats: [csv]}\n");
    ds_error err;
    ds_status st = ds_report_run(s, out, NULL, &err);
    if (st != DS_OK) {
        print_error("%s\n", err.msg);
    }
    assert_int_equal(st, DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    json_t *vary = json_object_get(res, "vary");
    assert_true(json_is_true(json_object_get(vary, "keep_body")));
    assert_string_equal(json_string_value(json_object_get(vary, "spacing")), "log");
    snprintf(file, sizeof file, "%s/report.html", out);
    char *html = read_text(file);
    const char *sec = strstr(html, "<section id=\"vary\"");
    assert_non_null(sec);
    const char *sec_end = strstr(sec, "</section>");
    const char *re = strstr(sec, "re-matched at every point");
    assert_true(re != NULL && re < sec_end);
    const char *old = strstr(sec, "the same damper controls that mode less");
    assert_true(old == NULL || old > sec_end);
    static table_cells cells;
    size_t ncols[MAX_ROWS];
    size_t n = table_rows(html, "<section id=\"vary\"", cells, ncols);
    assert_int_equal(n, 5);
    json_t *vals = json_object_get(vary, "values"), *cs = json_object_get(vary, "c_s");
    json_t *body_zeta = json_object_get(json_object_get(json_object_get(vary, "modes"), "body"), "zeta");
    for (size_t r = 0; r < n; r++) {
        ds_check_rel(strtod(cells[r][0], NULL), json_number_value(json_array_get(vals, r)), CELL_RTOL, "ms row %zu",
                     r);
        ds_check_rel(strtod(cells[r][1], NULL), json_number_value(json_array_get(cs, r)), CELL_RTOL, "c_s row %zu",
                     r);
        ds_check_rel(strtod(cells[r][3], NULL), json_number_value(json_array_get(body_zeta, r)), CELL_RTOL,
                     "body zeta row %zu", r);
    }
    free(html);
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

static void doe_effects_in_results_json_follow_from_its_run_table(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from("vehicle: {model: quarter2}\n"
                             "dampers: {lin: {cs: 2113.62}}\n"
                             "load_cases: {bump: {step: 0.05, duration: 2, rate: 500}}\n"
                             "analyses: {doe: {load_case: bump, ls: [1268.172, 3381.792], hs: [422.724, 2113.62], "
                             "knee: [0.05, 0.15]}}\n"
                             "output: {formats: []}\n");
    ds_error err;
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    const json_t *doe = json_object_get(res, "doe");
    const json_t *runs = json_object_get(doe, "runs"), *resp = json_object_get(doe, "responses");
    const json_t *cols = json_object_get(doe, "columns");
    assert_int_equal(json_array_size(runs), 8);
    assert_int_equal(json_array_size(cols), 7);
    assert_string_equal(json_string_value(json_array_get(cols, 0)), "HS"); /* thesis Fig. 3.10 order */
    assert_string_equal(json_string_value(json_array_get(cols, 1)), "LS");
    assert_string_equal(json_string_value(json_array_get(cols, 6)), "HS*LS*KP");
    for (size_t j = 0; j < json_array_size(resp); j++) {
        for (size_t col = 0; col < 7; col++) {
            /* Column col is the product of the factors whose bits are set in col + 1; a factor's sign in a
             * run is read from its setting (high level = +1), so this uses only the run table. */
            double plus = 0, minus = 0;
            for (size_t r = 0; r < 8; r++) {
                const json_t *set = json_object_get(json_array_get(runs, r), "settings");
                int sign = 1;
                for (size_t k = 0; k < 3; k++) {
                    if ((col + 1) >> k & 1) {
                        const json_t *fk = json_array_get(json_object_get(doe, "factors"), k);
                        double mid = 0.5 * (json_number_value(json_object_get(fk, "low")) +
                                            json_number_value(json_object_get(fk, "high")));
                        sign *= json_number_value(json_array_get(set, k)) > mid ? 1 : -1;
                    }
                }
                double y = json_number_value(json_array_get(json_object_get(json_array_get(runs, r), "values"), j));
                if (sign > 0) {
                    plus += y;
                } else {
                    minus += y;
                }
            }
            double want = plus / 4 - minus / 4;
            const json_t *eff = json_array_get(json_object_get(json_array_get(resp, j), "effects"), col);
            if (json_is_null(eff)) {
                continue; /* an undefined response (NaN) has no effect */
            }
            ds_check_weighted(json_number_value(eff), want, EFFECT_RTOL, 1e-15 * (fabs(plus) + fabs(minus)),
                              "effect of column %zu on response %zu", col, j);
        }
    }
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

static void count_warning(void *user, const char *analysis, const char *msg)
{
    (void)msg;
    *(int *)user += strcmp(analysis, "doe") == 0;
}

/* A 5 mm step keeps the damper far below knees at 1.2 / 1.8 m/s: the knee and the slope above it are never
 * exercised (warned on the page, in results.json and to the caller); the low-speed slope is. Lenth's margin
 * in results.json equals its definition recomputed from the listed effects. */
static void doe_warns_of_factors_no_run_exercised_and_lists_lenths_margin(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from("vehicle: {model: quarter2}\n"
                             "dampers: {lin: {cs: 2113.62}}\n"
                             "load_cases: {bump: {step: 0.005, duration: 2, rate: 500}}\n"
                             "analyses: {doe: {load_case: bump, ls: [1268.172, 3381.792], hs: [422.724, 2113.62], "
                             "knee: [1.2, 1.8]}}\n"
                             "output: {formats: []}\n");
    ds_error err;
    ds_report_options opt;
    ds_report_options_default(&opt);
    int told = 0;
    opt.warning = count_warning;
    opt.warning_user = &told;
    assert_int_equal(ds_report_run(s, out, &opt, &err), DS_OK);
    assert_int_equal(told, 2); /* HS and KP */
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    const json_t *doe = json_object_get(res, "doe"), *factors = json_object_get(doe, "factors");
    const char *names[3] = {"hs", "ls", "knee"};
    const int exercised[3] = {0, 1, 0};
    for (size_t k = 0; k < 3; k++) {
        const json_t *fk = json_array_get(factors, k);
        assert_string_equal(json_string_value(json_object_get(fk, "name")), names[k]);
        assert_int_equal(json_is_true(json_object_get(fk, "exercised")), exercised[k]);
    }
    size_t n_warn = 0;
    const json_t *warnings = json_object_get(res, "warnings");
    for (size_t i = 0; i < json_array_size(warnings); i++) {
        const char *code = json_string_value(json_object_get(json_array_get(warnings, i), "code"));
        n_warn += code != NULL && strcmp(code, "doe_factor_unexercised") == 0;
    }
    assert_int_equal(n_warn, 2);
    const json_t *resp = json_object_get(doe, "responses");
    size_t checked = 0;
    for (size_t j = 0; j < json_array_size(resp); j++) {
        const json_t *e = json_array_get(resp, j);
        const json_t *eff = json_object_get(e, "effects"), *me = json_object_get(e, "lenth_me");
        if (json_is_null(me)) {
            continue;
        }
        /* By hand: sorted |effects|, median, trim at 2.5 s0, median again. */
        double a[7], t[7];
        for (size_t col = 0; col < 7; col++) {
            a[col] = fabs(json_number_value(json_array_get(eff, col)));
        }
        for (size_t i = 1; i < 7; i++) { /* insertion sort */
            double v = a[i];
            size_t k = i;
            for (; k > 0 && a[k - 1] > v; k--) {
                a[k] = a[k - 1];
            }
            a[k] = v;
        }
        double s0 = 1.5 * a[3];
        size_t n = 0;
        for (size_t i = 0; i < 7; i++) {
            if (a[i] < 2.5 * s0) {
                t[n++] = a[i];
            }
        }
        double pse = n == 0 ? 0 : 1.5 * (n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]));
        ds_check_weighted(json_number_value(json_object_get(e, "lenth_pse")), pse, 1e-15, 1e-300, "PSE %zu", j);
        ds_check_weighted(json_number_value(me), 3.7636 * pse, 1e-4, 1e-300, "ME %zu (t from Lenth's table)", j);
        checked++;
    }
    assert_true(checked > 0);
    snprintf(file, sizeof file, "%s/report.html", out);
    char *html = read_text(file);
    assert_non_null(strstr(html, "never exercised KP"));
    assert_non_null(strstr(html, "never exercised HS"));
    free(html);
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

/* Names in dir that start with prefix. */
static size_t count_prefixed(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    size_t n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    }
    closedir(d);
    return n;
}

static void a_failed_run_leaves_no_folder_and_no_temporary(void **state)
{
    (void)state;
    char dir[64], out[128];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    /* Modes and the first sweep run succeed and write files; then the sector check fails (15 Hz is past
     * the 10 Hz Nyquist frequency of a 20 Hz recording). */
    ds_study *s = study_from("vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}}\n"
                             "load_cases: {s: {sweep: 0.5:5:10, velocity: 0.1, rate: 20}}\n"
                             "analyses: {modes: true, sweep: {load_case: s, bands: [0, 1, 3, 8, 15]}}\n");
    ds_error err;
    ds_status st = ds_report_run(s, out, NULL, &err);
    assert_int_equal(st, DS_EINVAL);
    assert_non_null(strstr(err.msg, "sweep"));
    struct stat sb;
    assert_int_not_equal(stat(out, &sb), 0);
    assert_int_equal(count_prefixed(dir, "out"), 0); /* neither out nor its temporary sibling */
    ds_study_free(s);
    remove_tree(dir);
}

static void only_an_empty_or_dampspec_folder_is_replaced(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    assert_int_equal(mkdir(out, 0755), 0);
    snprintf(file, sizeof file, "%s/thesis.tex", out);
    FILE *f = fopen(file, "w");
    assert_non_null(f);
    fputs("precious\n", f);
    fclose(f);
    ds_study *s = study_from(small_study);
    ds_error err;
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_EINVAL);
    assert_non_null(strstr(err.msg, "not a dampspec output"));
    struct stat sb;
    assert_int_equal(stat(file, &sb), 0); /* untouched */
    /* A previous output (it has results.json) is replaced whole, with nothing left beside it. */
    char marker[256];
    snprintf(marker, sizeof marker, "%s/results.json", out);
    rename(file, marker);
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    json_t *res = load_json(marker);
    assert_non_null(json_object_get(res, "modes"));
    json_decref(res);
    assert_int_equal(count_prefixed(dir, "out."), 0);
    assert_int_equal(count_prefixed(dir, "out"), 1);
    ds_study_free(s);
    remove_tree(dir);
}

/* Whole file into a malloc'd string. */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    assert_non_null(s);
    assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
    s[n] = '\0';
    fclose(f);
    return s;
}

static size_t count_text(const char *hay, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(hay, needle); p != NULL; p = strstr(p + 1, needle)) {
        n++;
    }
    return n;
}

static void every_listed_file_exists_and_the_page_is_self_contained(void **state)
{
    (void)state;
    char dir[64], out[128], file[256];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from(small_study);
    ds_error err;
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    snprintf(file, sizeof file, "%s/results.json", out);
    json_t *res = load_json(file);
    const json_t *files = json_object_get(res, "files");
    size_t png = 0;
    for (size_t i = 0; i < json_array_size(files); i++) {
        const char *name = json_string_value(json_array_get(files, i));
        char p[512];
        snprintf(p, sizeof p, "%s/%s", out, name);
        struct stat sb;
        if (stat(p, &sb) != 0) {
            print_error("listed file %s is missing\n", p);
        }
        assert_int_equal(stat(p, &sb), 0);
        assert_true(sb.st_size > 0);
        png += strstr(name, ".png") != NULL;
    }
    assert_true(png >= 5); /* F-v, pole map, Bode, step histories, damper velocity */
    snprintf(file, sizeof file, "%s/report.html", out);
    char *html = slurp(file);
    /* One embedded image per plot, and nothing that points outside the page. */
    assert_int_equal(count_text(html, "<img "), png);
    assert_int_equal(count_text(html, "src=\"data:image/png;base64,"), png);
    assert_int_equal(count_text(html, "http://"), 0);
    assert_int_equal(count_text(html, "https://"), 0);
    assert_int_equal(count_text(html, "src=\"/"), 0);
    assert_int_equal(count_text(html, "url("), 0);
    /* The sections come in the thesis's order. */
    const char *order[] = {"id=\"vehicle\"", "id=\"dampers\"", "id=\"modes\"", "id=\"frf\"", "id=\"step\""};
    const char *last = html;
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
        const char *p = strstr(html, order[i]);
        assert_non_null(p);
        assert_true(p > last);
        last = p;
    }
    free(html);
    json_decref(res);
    ds_study_free(s);
    remove_tree(dir);
}

static void output_formats_decide_which_files_are_written(void **state)
{
    (void)state;
    char dir[64], out[128], text[2048];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    snprintf(text, sizeof text, "%soutput: {formats: [svg]}\n", small_study);
    ds_study *s = study_from(text);
    ds_error err;
    assert_int_equal(ds_report_run(s, out, NULL, &err), DS_OK);
    assert_int_equal(count_prefixed(out, "fv_curves.svg"), 1);
    assert_int_equal(count_prefixed(out, "fv_curves.png"), 0); /* drawn for the page, then removed */
    assert_int_equal(count_prefixed(out, "step_lin.csv"), 0);
    char file[256];
    snprintf(file, sizeof file, "%s/report.html", out);
    char *html = slurp(file);
    assert_true(count_text(html, "data:image/png;base64,") >= 5); /* the page still has every plot */
    free(html);
    ds_study_free(s);
    remove_tree(dir);
}

typedef struct progress_log {
    size_t calls;
    double last;
    int went_back;
} progress_log;

static void record_progress(void *user, double fraction, const char *stage)
{
    progress_log *log = user;
    if (log->calls > 0 && fraction < log->last) {
        log->went_back = 1;
    }
    assert_non_null(stage);
    log->last = fraction;
    log->calls++;
}

static void progress_reaches_one_and_never_goes_back(void **state)
{
    (void)state;
    char dir[64], out[128];
    make_scratch(dir);
    snprintf(out, sizeof out, "%s/out", dir);
    ds_study *s = study_from(small_study);
    progress_log log = {0, 0, 0};
    ds_report_options opt;
    ds_report_options_default(&opt);
    opt.progress = record_progress;
    opt.progress_user = &log;
    ds_error err;
    assert_int_equal(ds_report_run(s, out, &opt, &err), DS_OK);
    assert_true(log.calls >= 4);
    assert_int_equal(log.went_back, 0);
    ds_check_rel(log.last, 1.0, 0, "final progress");
    ds_study_free(s);
    remove_tree(dir);
}

static void base64_matches_rfc_4648_vectors(void **state)
{
    (void)state;
    static const char *const in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
    static const char *const want[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
    for (size_t i = 0; i < 7; i++) {
        char out[16];
        size_t n = ds_report_base64((const unsigned char *)in[i], strlen(in[i]), out, sizeof out);
        assert_int_equal(n, strlen(want[i]));
        assert_string_equal(out, want[i]);
    }
    char small[4];
    assert_int_equal(ds_report_base64((const unsigned char *)"foo", 3, small, sizeof small), 4);
    assert_string_equal(small, ""); /* does not fit with its NUL: nothing written */
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(base64_matches_rfc_4648_vectors),
        cmocka_unit_test(modes_are_the_roots_of_the_characteristic_polynomial),
        cmocka_unit_test(default_study_agrees_with_the_cli_for_modes_and_the_step),
        cmocka_unit_test(sweep_estimate_of_a_linear_car_matches_the_closed_form),
        cmocka_unit_test(band_mean_and_vibration_recompose_the_time_rms_and_show_the_jacking),
        cmocka_unit_test(round_off_roll_of_an_in_phase_step_prints_as_zero),
        cmocka_unit_test(fv_range_covers_the_step_velocities_and_the_table_breakpoints),
        cmocka_unit_test(table_csvs_name_their_rows_as_results_json_does),
        cmocka_unit_test(html_matching_and_modes_tables_show_results_json_numbers),
        cmocka_unit_test(keep_body_parameter_study_says_so_and_records_it),
        cmocka_unit_test(doe_effects_in_results_json_follow_from_its_run_table),
        cmocka_unit_test(doe_warns_of_factors_no_run_exercised_and_lists_lenths_margin),
        cmocka_unit_test(a_failed_run_leaves_no_folder_and_no_temporary),
        cmocka_unit_test(only_an_empty_or_dampspec_folder_is_replaced),
        cmocka_unit_test(every_listed_file_exists_and_the_page_is_self_contained),
        cmocka_unit_test(output_formats_decide_which_files_are_written),
        cmocka_unit_test(progress_reaches_one_and_never_goes_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
