/* test_ranges.c: the physical ranges of the vehicle parameters (ds_vehicle_param_bounds, checked by
 * ds_vehicle_check): for every parameter of every model kind its two bounds pass and a value just
 * outside each fails naming the parameter; the issue's absurd values (1e-300 and 1e308 kg) fail; the
 * ranges are the documented ones.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/model.h>

#include "ds_check.h"

/* A factor that moves a bound clearly outside (and stays finite). */
#define OUTSIDE 1.5

static void every_bound_passes_and_just_outside_fails(void **state)
{
    (void)state;
    size_t checked = 0;
    for (int k = 0; k < (int)DS_MODEL_COUNT; k++) {
        const char *names[32];
        size_t n = ds_vehicle_param_names((ds_model_kind)k, names, 32);
        for (size_t i = 0; i < n; i++) {
            if (ds_vehicle_param_range(names[i]) == 2) {
                continue; /* any finite value (the full car's y-cg): its range is the geometry's */
            }
            double lo = NAN, hi = NAN;
            assert_int_equal(ds_vehicle_param_bounds(names[i], &lo, &hi), DS_OK);
            assert_true(lo >= 0.0 && hi > lo && isfinite(hi));
            const double inside[2] = {lo > 0.0 ? lo : 0.0, hi};
            const double outside[2] = {lo > 0.0 ? lo / OUTSIDE : -1.0, hi * OUTSIDE};
            for (int b = 0; b < 2; b++) {
                ds_vehicle v;
                ds_error err;
                ds_vehicle_default(&v, (ds_model_kind)k);
                assert_int_equal(ds_vehicle_set(&v, names[i], inside[b], &err), DS_OK);
                if (ds_vehicle_check(&v, &err) != DS_OK) {
                    print_error("%s = %g (bound) refused: %s\n", names[i], inside[b], err.msg);
                    fail();
                }
                assert_int_equal(ds_vehicle_set(&v, names[i], outside[b], &err), DS_OK);
                assert_int_equal(ds_vehicle_check(&v, &err), DS_EINVAL);
                /* The message names the field: "m_s" for "ms", "k_front" for "k-front" (the underscores
                 * dropped or dashed). */
                char dropped[40] = "", dashed[40] = "";
                size_t m = 0;
                for (const char *q = err.param; *q != '\0' && m + 1 < sizeof dropped; q++) {
                    if (*q != '_') {
                        dropped[m++] = *q;
                    }
                }
                dropped[m] = '\0';
                assert_true(snprintf(dashed, sizeof dashed, "%s", err.param) < (int)sizeof dashed);
                for (char *q = dashed; *q != '\0'; q++) {
                    *q = *q == '_' ? '-' : *q;
                }
                if (strcmp(dropped, names[i]) != 0 && strcmp(dashed, names[i]) != 0) {
                    print_error("%s: the error names '%s'\n", names[i], err.param);
                    fail();
                }
                assert_non_null(strstr(err.msg, err.param));
                checked++;
            }
        }
    }
    assert_true(checked >= 2 * (2 + 5 + 10 + 11));
}

static void absurd_masses_of_the_issue_are_refused(void **state)
{
    (void)state;
    const double absurd[] = {1e-300, 1e308, 1e-4, 1e8};
    for (size_t i = 0; i < sizeof absurd / sizeof absurd[0]; i++) {
        ds_vehicle v;
        ds_error err;
        ds_vehicle_default(&v, DS_MODEL_QUARTER2);
        v.m_s = absurd[i];
        assert_int_equal(ds_vehicle_check(&v, &err), DS_EINVAL);
        assert_non_null(strstr(err.msg, "outside the physical range [0.001, 1e+07] kg"));
        ds_model model;
        assert_int_equal(ds_model_build(&model, &v, &err), DS_EINVAL);
    }
}

static void the_ranges_are_the_documented_ones(void **state)
{
    (void)state;
    static const struct {
        const char *name;
        double lo, hi;
    } doc[] = {{"ms", 1e-3, 1e7},  {"ix", 1e-3, 1e8},  {"ks", 1e-9, 1e13}, {"kt", 1e-9, 1e13}, {"ct", 0.0, 1e9},
               {"kr", 0.0, 1e13},  {"b1", 1e-3, 1e3},  {"speed", 1e-2, 1e3}, {"m_u", 1e-3, 1e7}};
    for (size_t i = 0; i < sizeof doc / sizeof doc[0]; i++) {
        double lo = NAN, hi = NAN;
        assert_int_equal(ds_vehicle_param_bounds(doc[i].name, &lo, &hi), DS_OK);
        ds_check_rel(lo, doc[i].lo, 0.0, "%s lower bound", doc[i].name);
        ds_check_rel(hi, doc[i].hi, 0.0, "%s upper bound", doc[i].name);
    }
    double lo = 1.0, hi = 2.0;
    assert_int_equal(ds_vehicle_param_bounds("mass", &lo, &hi), DS_EINVAL);
    assert_true(lo == 1.0 && hi == 2.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_bound_passes_and_just_outside_fails),
        cmocka_unit_test(absurd_masses_of_the_issue_are_refused),
        cmocka_unit_test(the_ranges_are_the_documented_ones),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
