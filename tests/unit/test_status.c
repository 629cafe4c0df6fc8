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

/* A message longer than err->msg (a long path before the line and the cause) keeps its head and its whole
 * tail around "...", for a 300- and a 5000-byte path alike; a prefix that no longer fits gives way too. */
static void a_long_message_keeps_its_cause(void **state)
{
    (void)state;
    static char path[5001];
    for (size_t len = 300; len <= 5000; len += 4700) {
        memset(path, 'a', len);
        memcpy(path + len - 7, "/s.yaml", 8);
        ds_error err;
        ds_error_clear(&err);
        ds_error_set(&err, DS_EINVAL, "ms", -5.0, "%s:4:40: vehicle.ms: = -5 kg: must be > 0", path);
        assert_true(strlen(err.msg) == sizeof err.msg - 1);
        const char *cause = "s.yaml:4:40: vehicle.ms: = -5 kg: must be > 0";
        assert_string_equal(err.msg + strlen(err.msg) - strlen(cause), cause);
        assert_memory_equal(err.msg, "aaaa", 4);
        assert_non_null(strstr(err.msg, "..."));
        ds_error_set(&err, DS_EINVAL, "ms", -5.0, "vehicle.ms: = -5 kg: must be > 0");
        ds_error_prefix(&err, path);
        const char *tail = "/s.yaml: vehicle.ms: = -5 kg: must be > 0";
        assert_string_equal(err.msg + strlen(err.msg) - strlen(tail), tail);
    }
    /* Short ones are left alone. */
    ds_error err;
    ds_error_set(&err, DS_EIO, "path", 0.0, "cannot open '%s': %s", "x.csv", "No such file or directory");
    ds_error_prefix(&err, "--damper-table x.csv");
    assert_string_equal(err.msg, "--damper-table x.csv: cannot open 'x.csv': No such file or directory");
}

/* The cut never splits a UTF-8 character: every byte kept is part of a whole one. */
static void a_cut_keeps_utf8_whole(void **state)
{
    (void)state;
    char text[1201];
    for (size_t i = 0; i + 1 < sizeof text; i += 2) {
        memcpy(text + i, "\xc3\xa5", 2); /* U+00E5, two bytes */
    }
    text[sizeof text - 1] = '\0';
    for (int shift = 0; shift < 2; shift++) {
        ds_error err;
        ds_error_set(&err, DS_EINVAL, NULL, 0.0, "%s%s", shift ? "x" : "", text);
        const char *dots = strstr(err.msg, "...");
        assert_non_null(dots);
        size_t head = (size_t)(dots - err.msg) - (size_t)shift;
        assert_int_equal(head % 2, 0);
        assert_int_equal(strlen(dots + 3) % 2, 0);
        assert_int_equal((unsigned char)dots[3], 0xc3);
    }
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(error_set_returns_code_and_names_parameter),
        cmocka_unit_test(error_set_accepts_null),
        cmocka_unit_test(every_status_has_a_text),
        cmocka_unit_test(a_long_message_keeps_its_cause),
        cmocka_unit_test(a_cut_keeps_utf8_whole),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
