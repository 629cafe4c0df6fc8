/* test_status.c: the error funnel fills the caller's record and returns the code.
 * SPDX-License-Identifier: MIT */
#include <string.h>

#include <dampspec/status.h>

#include "ds_check.h"

static void error_set_returns_code_and_names_parameter(void **state)
{
    (void)state;
    ds_error err;
    ds_error_clear(&err);
    ds_status s = ds_error_set(&err, DS_EINVAL, "k_s", -5.0, "k_s = %g N/m: must be > 0", -5.0);
    assert_int_equal(s, DS_EINVAL);
    assert_int_equal(err.code, DS_EINVAL);
    assert_string_equal(err.param, "k_s");
    assert_string_equal(err.msg, "k_s = -5 N/m: must be > 0");
    ds_check_rel(err.value, -5.0, 0.0, "stored value");
}

static void error_set_accepts_null(void **state)
{
    (void)state;
    assert_int_equal(ds_error_set(NULL, DS_ENOMEM, NULL, 0.0, "x"), DS_ENOMEM);
    ds_error_clear(NULL);
}

static void every_status_has_a_text(void **state)
{
    (void)state;
    for (int c = 0; c < DS_STATUS_COUNT; c++) {
        assert_true(strlen(ds_status_str((ds_status)c)) > 0);
        assert_string_not_equal(ds_status_str((ds_status)c), "unknown status");
    }
    assert_string_equal(ds_status_str(DS_STATUS_COUNT), "unknown status");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(error_set_returns_code_and_names_parameter),
        cmocka_unit_test(error_set_accepts_null),
        cmocka_unit_test(every_status_has_a_text),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
