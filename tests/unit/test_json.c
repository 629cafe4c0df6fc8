/* test_json.c: the JSON output helpers (json.h): numbers read back bit for bit in their shortest form,
 * NaN/Inf become null, key order and escaping survive a round trip through jansson's parser, the domain
 * trees carry exactly the library's numbers (and magnitudes/phases equal hand-computed ones), and the
 * file writer is all-or-nothing.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <dampspec/json.h>
#include <dampspec/model.h>
#include <dampspec/modes.h>

#include "ds_check.h"

#define PI 3.14159265358979323846
/* hypot and atan2 are correctly rounded to within 1 ulp in glibc; the degree conversion adds one more. */
#define MAG_PHASE_RTOL (4 * DBL_EPSILON)

static char *dump(const json_t *v, int indent)
{
    char *s = ds_json_dumps(v, indent);
    assert_non_null(s);
    return s;
}

static void numbers_read_back_bit_for_bit(void **state)
{
    (void)state;
    const double x[] = {0.1,
                        1.0 / 3.0,
                        439.38,
                        2113.62,
                        22589.2,
                        PI,
                        -0.0,
                        5e-324,
                        DBL_MIN,
                        DBL_MAX,
                        -1e-300,
                        6.02214076e23,
                        0.30000000000000004,
                        123456789012345678.0,
                        1e21,
                        2.5e-7};
    const size_t n = sizeof x / sizeof x[0];
    json_t *a = ds_json_array(x, n);
    char *text = dump(a, 0);
    json_error_t jerr;
    json_t *back = json_loads(text, JSON_DECODE_ANY, &jerr);
    assert_non_null(back);
    assert_int_equal(json_array_size(back), n);
    for (size_t i = 0; i < n; i++) {
        double y = json_number_value(json_array_get(back, i));
        assert_memory_equal(&y, &x[i], sizeof y);
    }
    json_decref(back);
    json_decref(a);
    free(text);
}

static void numbers_use_the_shortest_exact_text(void **state)
{
    (void)state;
    static const struct {
        double x;
        const char *text;
    } cases[] = {{0.1, "0.1"},
                 {439.38, "439.38"},
                 {2113.62, "2113.62"},
                 {1.0, "1.0"},
                 {-3.0, "-3.0"},
                 {1e21, "1e+21"},
                 {1.0 / 3.0, "0.33333333333333331"},
                 {0.30000000000000004, "0.30000000000000004"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        json_t *v = ds_json_number(cases[i].x);
        char *text = dump(v, 0);
        assert_string_equal(text, cases[i].text);
        free(text);
        json_decref(v);
    }
}

static void nan_and_inf_become_null(void **state)
{
    (void)state;
    const double x[] = {NAN, INFINITY, -INFINITY, 2.5};
    json_t *a = ds_json_array(x, 4);
    char *text = dump(a, 0);
    assert_string_equal(text, "[null, null, null, 2.5]");
    free(text);
    json_decref(a);
    json_t *v = ds_json_number(NAN);
    assert_true(json_is_null(v));
    json_decref(v);
    /* jansson itself refuses non-finite reals, so no NaN can hide in a tree built through it. */
    assert_null(json_real(NAN));
}

static void keys_keep_their_order_and_strings_are_escaped(void **state)
{
    (void)state;
    json_t *o = json_object();
    json_object_set_new(o, "zeta", json_integer(3));
    json_object_set_new(o, "alpha", json_string("quote \" backslash \\ newline \n tab \t"));
    json_object_set_new(o, "m_s [kg]", json_true());
    json_object_set_new(o, "nested", json_pack("{s:[f,f], s:{}}", "xs", 0.5, -0.25, "empty"));
    for (int indent = 0; indent <= 2; indent += 2) {
        char *text = dump(o, indent);
        const char *z = strstr(text, "\"zeta\"");
        const char *a = strstr(text, "\"alpha\"");
        const char *m = strstr(text, "\"m_s [kg]\"");
        assert_true(z != NULL && a != NULL && m != NULL && z < a && a < m);
        json_error_t jerr;
        json_t *back = json_loads(text, 0, &jerr);
        assert_non_null(back);
        assert_true(json_equal(back, o));
        json_decref(back);
        free(text);
    }
    json_decref(o);
}

static void modes_tree_carries_the_library_numbers(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    const double c[1] = {2113.62};
    ds_modes modes;
    assert_int_equal(ds_modes_compute_linear(&model, c, &modes, NULL), DS_OK);
    json_t *root = ds_json_modes(&model, &modes);
    assert_non_null(root);
    char *text = dump(root, 2);
    json_error_t jerr;
    json_t *back = json_loads(text, 0, &jerr);
    assert_non_null(back);
    assert_string_equal(json_string_value(json_object_get(back, "model")), "quarter2");
    assert_true(json_is_false(json_object_get(back, "linearised")));
    json_t *list = json_object_get(back, "modes");
    assert_int_equal(json_array_size(list), modes.n);
    for (size_t i = 0; i < modes.n; i++) {
        json_t *m = json_array_get(list, i);
        assert_string_equal(json_string_value(json_object_get(m, "label")), modes.mode[i].label);
        /* Exactly the library's doubles: the text reads back bit for bit. */
        ds_check_rel(json_real_value(json_object_get(m, "omega_n")), modes.mode[i].omega_n, 0.0, "omega_n %zu", i);
        ds_check_rel(json_real_value(json_object_get(m, "f_n")), modes.mode[i].f_n, 0.0, "f_n %zu", i);
        ds_check_rel(json_real_value(json_object_get(m, "zeta")), modes.mode[i].zeta, 0.0, "zeta %zu", i);
        json_t *pole = json_object_get(m, "pole");
        ds_check_rel(json_real_value(json_object_get(pole, "re")), modes.mode[i].re, 0.0, "re %zu", i);
        ds_check_rel(json_real_value(json_object_get(pole, "im")), modes.mode[i].im, 0.0, "im %zu", i);
        json_t *energy = json_object_get(m, "energy");
        ds_check_rel(json_real_value(json_object_get(energy, "body")), modes.mode[i].energy[0], 0.0, "energy %zu", i);
        ds_check_rel(json_real_value(json_object_get(energy, "wheel")), modes.mode[i].energy[1], 0.0, "energy %zu", i);
    }
    json_decref(back);
    json_decref(root);
    free(text);
}

/* One frequency point with hand-chosen complex values (3 + 4i and friends: magnitudes 5, 13, 25). */
static void fill_point(ds_frf_point *p, double f_hz)
{
    memset(p, 0, sizeof *p);
    p->f_hz = f_hz;
    p->q_re[0] = 3.0;
    p->q_im[0] = 4.0;
    p->q_re[1] = -5.0;
    p->q_im[1] = 12.0;
    p->tyre_re[0] = 7.0;
    p->tyre_im[0] = -24.0;
    p->travel_re[0] = -2.0;
    p->travel_im[0] = 0.0;
}

static double arr(const json_t *root, const char *key, const char *field, size_t i)
{
    const json_t *o = json_object_get(root, key);
    assert_non_null(o);
    return json_real_value(json_array_get(json_object_get(o, field), i));
}

static void frf_tree_gives_magnitude_and_phase_of_each_quantity(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_QUARTER2);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_frf_point pts[2];
    fill_point(&pts[0], 1.37);
    fill_point(&pts[1], 8.9);
    json_t *root = ds_json_frf(&model, pts, 2, 0);
    assert_non_null(root);
    for (size_t i = 0; i < 2; i++) {
        double w = 2.0 * PI * pts[i].f_hz;
        ds_check_rel(arr(root, "transmissibility", "mag", i), 5.0, MAG_PHASE_RTOL, "|3+4i|");
        ds_check_rel(arr(root, "transmissibility", "phase_deg", i), atan(4.0 / 3.0) * 180.0 / PI, MAG_PHASE_RTOL,
                     "arg(3+4i)");
        /* Acceleration -w^2 X: magnitude w^2 |X|, phase shifted by 180 deg into (-180, 180]. */
        ds_check_rel(arr(root, "body_acceleration", "mag", i), w * w * 5.0, MAG_PHASE_RTOL, "|-w^2 (3+4i)|");
        ds_check_rel(arr(root, "body_acceleration", "phase_deg", i), atan(4.0 / 3.0) * 180.0 / PI - 180.0,
                     MAG_PHASE_RTOL, "arg(-w^2 (3+4i))");
        ds_check_rel(arr(root, "wheel", "mag", i), 13.0, MAG_PHASE_RTOL, "|-5+12i|");
        ds_check_rel(arr(root, "tyre_force", "mag", i), 25.0, MAG_PHASE_RTOL, "|7-24i|");
        ds_check_rel(arr(root, "tyre_force", "phase_deg", i), -atan(24.0 / 7.0) * 180.0 / PI, MAG_PHASE_RTOL,
                     "arg(7-24i)");
        ds_check_rel(arr(root, "travel", "mag", i), 2.0, 0.0, "|-2|");
        /* The negative real axis is +180, never -180. */
        ds_check_rel(arr(root, "travel", "phase_deg", i), 180.0, 0.0, "arg(-2)");
    }
    ds_check_rel(json_real_value(json_array_get(json_object_get(root, "frequency_hz"), 1)), 8.9, 0.0, "f");
    json_decref(root);
}

static void frf_tree_of_a_half_car_keys_tyres_and_travel_by_name(void **state)
{
    (void)state;
    ds_vehicle v;
    ds_vehicle_default(&v, DS_MODEL_HALF_ROLL);
    ds_model model;
    assert_int_equal(ds_model_build(&model, &v, NULL), DS_OK);
    ds_frf_point p;
    fill_point(&p, 2.0);
    p.tyre_re[1] = 0.0;
    p.tyre_im[1] = -9.5;
    p.travel_re[1] = 0.6;
    p.travel_im[1] = 0.8;
    json_t *root = ds_json_frf(&model, &p, 1, 1);
    assert_true(json_is_true(json_object_get(root, "linearised")));
    const json_t *right = json_object_get(json_object_get(root, "tyre_force"), model.wheel[1]);
    assert_non_null(right);
    ds_check_rel(json_real_value(json_array_get(json_object_get(right, "mag"), 0)), 9.5, 0.0, "|-9.5i|");
    ds_check_rel(json_real_value(json_array_get(json_object_get(right, "phase_deg"), 0)), -90.0, MAG_PHASE_RTOL,
                 "arg(-9.5i)");
    const json_t *tr = json_object_get(json_object_get(root, "travel"), model.mount[1]);
    ds_check_rel(json_real_value(json_array_get(json_object_get(tr, "mag"), 0)), 1.0, MAG_PHASE_RTOL, "|0.6+0.8i|");
    /* Coordinate 1 (roll) appears under its channel stem, in rad per m of road. */
    assert_non_null(json_object_get(root, model.coord[1]));
    json_decref(root);
}

static void step_metrics_tree_writes_missing_values_as_null(void **state)
{
    (void)state;
    ds_step_metrics m;
    memset(&m, 0, sizeof m);
    m.n_bodies = 2;
    m.body[0].name = "body";
    m.body[0].info = (ds_stepinfo){0.05, 0.0687, 0.44, 37.4, 0.0, 0.1848, 1.9928, 1};
    m.body[0].peak_acceleration = 5.93;
    m.body[0].peak_jerk = -462.5;
    m.body[0].rms_acceleration = 0.716;
    m.body[1].name = "wheel";
    m.body[1].info = (ds_stepinfo){0.05, 0.072, 0.042, 43.9, 0.0, 0.0174, NAN, 0};
    m.body[1].peak_jerk = NAN;
    m.n_mounts = 1;
    m.mount[0] = (ds_step_mount){"", -0.0685, 0.0167, -2.53, 1.48, -1705.6, 1829.1};
    json_t *root = ds_json_step_metrics(&m);
    char *text = dump(root, 2);
    json_error_t jerr;
    json_t *back = json_loads(text, 0, &jerr);
    assert_non_null(back);
    json_t *wheel = json_object_get(back, "wheel");
    assert_true(json_is_null(json_object_get(wheel, "peak_jerk")));
    assert_true(json_is_null(json_object_get(wheel, "settling_time")));
    assert_true(json_is_false(json_object_get(wheel, "settled")));
    json_t *body = json_object_get(back, "body");
    ds_check_rel(json_real_value(json_object_get(body, "overshoot_pct")), 37.4, 0.0, "overshoot");
    ds_check_rel(json_real_value(json_object_get(body, "peak_jerk")), -462.5, 0.0, "jerk");
    ds_check_rel(json_real_value(json_object_get(json_object_get(back, "damper_force"), "max")), 1829.1, 0.0, "F max");
    ds_check_rel(json_real_value(json_object_get(json_object_get(back, "travel"), "min")), -0.0685, 0.0, "travel");
    assert_null(strstr(text, "nan"));
    json_decref(back);
    json_decref(root);
    free(text);
}

static void channel_summary_gives_extremes_rms_and_region_shares(void **state)
{
    (void)state;
    ds_channels ch;
    memset(&ch, 0, sizeof ch);
    double data[3 * 4] = {0.0, 0.001, 0.002, 0.003, /* time */
                          1.0, -2.0,  3.0,   0.5,   /* body_displacement */
                          0.0, 0.0,   1.0,   3.0};  /* damper_region */
    ch.n = 4;
    ch.n_ch = 3;
    ch.rate = 1000.0;
    ch.name[0] = "time";
    ch.unit[0] = "s";
    ch.name[1] = "body_displacement";
    ch.unit[1] = "m";
    ch.name[2] = "damper_region";
    ch.unit[2] = "";
    ch.data = data;
    json_t *root = ds_json_channel_summary(&ch);
    assert_null(json_object_get(root, "time"));
    json_t *x = json_object_get(root, "body_displacement");
    ds_check_rel(json_real_value(json_object_get(x, "min")), -2.0, 0.0, "min");
    ds_check_rel(json_real_value(json_object_get(x, "max")), 3.0, 0.0, "max");
    ds_check_rel(json_real_value(json_object_get(x, "rms")), sqrt((1.0 + 4.0 + 9.0 + 0.25) / 4.0), DBL_EPSILON, "rms");
    assert_string_equal(json_string_value(json_object_get(x, "unit")), "m");
    json_t *r = json_object_get(root, "damper_region");
    ds_check_rel(json_real_value(json_object_get(r, ds_region_name(DS_REGION_LS_REBOUND))), 0.5, 0.0, "LS rebound");
    ds_check_rel(json_real_value(json_object_get(r, ds_region_name(DS_REGION_HS_REBOUND))), 0.25, 0.0, "HS rebound");
    ds_check_rel(json_real_value(json_object_get(r, ds_region_name(DS_REGION_LS_COMPRESSION))), 0.0, 0.0, "LS comp");
    ds_check_rel(json_real_value(json_object_get(r, ds_region_name(DS_REGION_HS_COMPRESSION))), 0.25, 0.0, "HS comp");
    json_decref(root);
}

static void dump_file_writes_all_or_nothing(void **state)
{
    (void)state;
    char dir[] = "/tmp/ds_test_json_" "XX" "XX" "XX"; /* mkdtemp template */
    assert_non_null(mkdtemp(dir));
    char path[128], tmp[140];
    snprintf(path, sizeof path, "%s/out.json", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    json_t *o = json_pack("{s:f, s:[i,i]}", "c_s", 2113.62, "n", 1, 2);
    ds_error err;
    ds_error_clear(&err);
    assert_int_equal(ds_json_dump_file(path, o, &err), DS_OK);
    json_error_t jerr;
    json_t *back = json_load_file(path, 0, &jerr);
    assert_non_null(back);
    assert_true(json_equal(back, o));
    json_decref(back);
    assert_int_equal(access(tmp, F_OK), -1);

    char missing[160];
    snprintf(missing, sizeof missing, "%s/no/such/folder/out.json", dir);
    ds_error_clear(&err);
    assert_int_equal(ds_json_dump_file(missing, o, &err), DS_EIO);
    assert_non_null(strstr(err.msg, "no/such/folder"));
    assert_int_equal(access(missing, F_OK), -1);
    ds_error_clear(&err);
    assert_int_equal(ds_json_dump_file("", o, &err), DS_EINVAL);
    assert_string_equal(err.param, "path");
    json_decref(o);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(numbers_read_back_bit_for_bit),
        cmocka_unit_test(numbers_use_the_shortest_exact_text),
        cmocka_unit_test(nan_and_inf_become_null),
        cmocka_unit_test(keys_keep_their_order_and_strings_are_escaped),
        cmocka_unit_test(modes_tree_carries_the_library_numbers),
        cmocka_unit_test(frf_tree_gives_magnitude_and_phase_of_each_quantity),
        cmocka_unit_test(frf_tree_of_a_half_car_keys_tyres_and_travel_by_name),
        cmocka_unit_test(step_metrics_tree_writes_missing_values_as_null),
        cmocka_unit_test(channel_summary_gives_extremes_rms_and_region_shares),
        cmocka_unit_test(dump_file_writes_all_or_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
