/* test_text_input.c: the shared text-input limits (text_input.h): a line of exactly DS_INPUT_LINE_MAX
 * bytes is read and one byte more is refused naming the line, a NUL byte is refused, a regular file over
 * DS_INPUT_MAX_BYTES is refused from its size (a sparse file: nothing is read), an endless device is
 * refused at its first chunk, and the CSV readers and the study loader use these limits.
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dampspec/csv.h>
#include <dampspec/study.h>
#include <dampspec/text_input.h>

#include "ds_check.h"

static char dir[64];

static int setup_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/ds_test_text_" "XX" "XX" "XX");
    return mkdtemp(dir) == NULL ? -1 : 0;
}

static int teardown_dir(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void expect_error(ds_status s, ds_status code, const ds_error *err, const char *needle)
{
    assert_int_equal(s, code);
    assert_int_equal(err->code, code);
    if (strstr(err->msg, needle) == NULL) {
        print_error("message '%s' lacks '%s'\n", err->msg, needle);
        fail();
    }
}

/* A file of a header line and then one line of `fill` bytes 'x' (no digits: the limit is what is tested). */
static void write_long_line(const char *path, size_t fill)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs("velocity [m/s],force [N]\n", fp);
    for (size_t i = 0; i < fill; i++) {
        fputc('x', fp);
    }
    fputc('\n', fp);
    assert_int_equal(fclose(fp), 0);
}

static void a_line_at_the_limit_is_read_and_one_byte_more_is_refused(void **state)
{
    (void)state;
    char path[128];
    snprintf(path, sizeof path, "%s/long.csv", dir);
    char *text = NULL;
    size_t len = 0;
    ds_error err;
    write_long_line(path, DS_INPUT_LINE_MAX);
    assert_int_equal(ds_text_read_file(path, &text, &len, &err), DS_OK);
    assert_int_equal(len, strlen("velocity [m/s],force [N]\n") + DS_INPUT_LINE_MAX + 1);
    free(text);
    write_long_line(path, DS_INPUT_LINE_MAX + 1);
    expect_error(ds_text_read_file(path, &text, &len, &err), DS_EPARSE, &err, ":2: line longer than 65536 bytes");
    assert_null(text);
    assert_int_equal(len, 0);
    /* The dyno reader says the same, before any row is parsed. */
    ds_damper d;
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, "line longer than");
}

static void a_nul_byte_is_refused_naming_its_line(void **state)
{
    (void)state;
    const char text[] = "time [s],height [m]\n0,0\n0.1,\0" "0.01\n";
    ds_error err;
    expect_error(ds_text_check(text, sizeof text - 1, "p.csv", &err), DS_EPARSE, &err, "p.csv:3: line contains a NUL");
    assert_int_equal(ds_text_check(text, 24, "p.csv", &err), DS_OK); /* the first two lines alone are fine */
}

static void a_regular_file_over_the_size_limit_is_refused_from_its_size(void **state)
{
    (void)state;
    char path[128];
    snprintf(path, sizeof path, "%s/huge.csv", dir);
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fclose(fp);
    /* Sparse: DS_INPUT_MAX_BYTES + 1 bytes of zeros that take no disk. Read, it would fail at its first
     * NUL byte instead; the size message shows the file was refused unread. */
    assert_int_equal(truncate(path, (off_t)DS_INPUT_MAX_BYTES + 1), 0);
    char *text = NULL;
    size_t len = 0;
    ds_error err;
    expect_error(ds_text_read_file(path, &text, &len, &err), DS_EINVAL, &err, "larger than 67108864 bytes");
    assert_int_equal(truncate(path, (off_t)DS_INPUT_MAX_BYTES), 0);
    expect_error(ds_text_read_file(path, &text, &len, &err), DS_EPARSE, &err, "NUL byte");
    /* ds_text_check refuses by length alone (the text is never looked at). */
    expect_error(ds_text_check("", DS_INPUT_MAX_BYTES + 1, "request", &err), DS_EINVAL, &err, "request: larger");
    ds_study *s = ds_study_parse("", DS_INPUT_MAX_BYTES + 1, "big.yaml", ".", &err);
    assert_null(s);
    assert_non_null(strstr(err.msg, "big.yaml: larger than"));
    unlink(path);
}

static void an_endless_device_is_refused_at_once(void **state)
{
    (void)state;
    struct stat sb;
    if (stat("/dev/zero", &sb) != 0) {
        skip();
    }
    char *text = NULL;
    size_t len = 0;
    ds_error err;
    expect_error(ds_text_read_file("/dev/zero", &text, &len, &err), DS_EPARSE, &err, "/dev/zero:1: line contains a NUL");
    double *t = NULL, *y = NULL;
    size_t n = 0;
    expect_error(ds_csv_read_profile("/dev/zero", &t, &y, &n, &err), DS_EPARSE, &err, "NUL");
    assert_null(ds_study_load("/dev/zero", &err));
    assert_non_null(strstr(err.msg, "NUL byte"));
}

static void a_folder_is_not_a_text_input(void **state)
{
    (void)state;
    char *text = NULL;
    size_t len = 0;
    ds_error err;
    expect_error(ds_text_read_file(dir, &text, &len, &err), DS_EINVAL, &err, "is a folder");
    expect_error(ds_text_read_file("", &text, &len, &err), DS_EINVAL, &err, "empty");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_line_at_the_limit_is_read_and_one_byte_more_is_refused),
        cmocka_unit_test(a_nul_byte_is_refused_naming_its_line),
        cmocka_unit_test(a_regular_file_over_the_size_limit_is_refused_from_its_size),
        cmocka_unit_test(an_endless_device_is_refused_at_once),
        cmocka_unit_test(a_folder_is_not_a_text_input),
    };
    return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
