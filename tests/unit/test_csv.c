/* test_csv.c: CSV and atomic file output: numbers round-trip bit for bit and are written shortest, headers
 * carry units, the reader takes comments/blank lines/CRLF/BOM and names a bad row by file:line, and a failed
 * write leaves no file (nor a stray .tmp) and an existing output unchanged.
 * SPDX-License-Identifier: MIT */
#include <float.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dampspec/atomic_file.h>
#include <dampspec/csv.h>

#include "ds_check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static char dir[64];

static int setup_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/ds_test_csv_" "XX" "XX" "XX");
    return mkdtemp(dir) == NULL ? -1 : 0;
}

static int teardown_dir(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *in_dir(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", dir, name);
    return buf;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

static void write_raw(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fputs(text, fp) >= 0, 1);
    assert_int_equal(fclose(fp), 0);
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    static char buf[1 << 16];
    const size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    return buf;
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

/* xorshift64: reproducible bit patterns spread over every exponent. */
static uint64_t next_bits(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static void numbers_round_trip_bit_for_bit(void **state)
{
    (void)state;
    enum { N = 4000 };
    static double a[N], b[N];
    const double special[] = {0.1, 1.0 / 3.0, M_PI, -0.0, 0.0, 1e-300, 4.9406564584124654e-324, DBL_MAX, -DBL_MIN,
                              123456789012345678.0, 2113.62, 439.38, 9007199254740993.0, 1e21, 0.30000000000000004};
    const size_t ns = sizeof special / sizeof special[0];
    uint64_t s = 0x9e3779b97f4a7c15u;
    for (size_t i = 0; i < N; i++) {
        if (i < ns) {
            a[i] = special[i];
        } else {
            double x;
            do {
                const uint64_t bits = next_bits(&s);
                memcpy(&x, &bits, sizeof x);
            } while (!isfinite(x));
            a[i] = x;
        }
        b[i] = (double)i * 0.001 - 1.7; /* decimal-looking values */
    }
    char path[128];
    in_dir(path, sizeof path, "round.csv");
    const char *header[] = {"a", "b [m]"};
    const double *cols[] = {a, b};
    ds_error err;
    assert_int_equal(ds_csv_write_table(path, header, 2, cols, N, &err), DS_OK);
    assert_false(exists(in_dir((char[128]){0}, 128, "round.csv.tmp")));
    double *ra = NULL, *rb = NULL;
    size_t n = 0;
    assert_int_equal(ds_csv_read_columns(path, NULL, NULL, &ra, &rb, &n, &err), DS_OK);
    assert_int_equal(n, N);
    for (size_t i = 0; i < N; i++) {
        if (memcmp(&ra[i], &a[i], sizeof a[i]) != 0 || memcmp(&rb[i], &b[i], sizeof b[i]) != 0) {
            print_error("row %zu: wrote %.17g, %.17g; read %.17g, %.17g\n", i, a[i], b[i], ra[i], rb[i]);
            fail();
        }
    }
    free(ra);
    free(rb);
    /* Shortest text: 0.1 is "0.1" (15 digits suffice), 0.1 + 0.2 needs all 17. */
    const char *text = slurp(path);
    assert_non_null(strstr(text, "a,b [m]\n0.1,-1.7\n"));
    assert_non_null(strstr(text, "\n0.30000000000000004,"));
    assert_non_null(strstr(text, "\n-0,"));
}

static void channels_header_carries_units_and_nan_is_empty(void **state)
{
    (void)state;
    double data[3 * 3] = {0.0, 0.001, 0.002, /* time */
                          1.0, NAN, 3.0,     /* region */
                          -9.81, INFINITY, -INFINITY};
    ds_channels ch;
    memset(&ch, 0, sizeof ch);
    ch.n = 3;
    ch.n_ch = 3;
    ch.rate = 1000.0;
    ch.name[0] = "time";
    ch.unit[0] = "s";
    ch.name[1] = "damper_region";
    ch.unit[1] = "";
    ch.name[2] = "body_acceleration";
    ch.unit[2] = "m/s^2";
    ch.data = data;
    char path[128];
    in_dir(path, sizeof path, "ch.csv");
    ds_error err;
    assert_int_equal(ds_csv_write_channels(path, &ch, &err), DS_OK);
    assert_string_equal(slurp(path), "time [s],damper_region,body_acceleration [m/s^2]\n"
                                     "0,1,-9.81\n"
                                     "0.001,,inf\n"
                                     "0.002,3,-inf\n");
    ch.name[1] = "bad,name";
    expect_error(ds_csv_write_channels(path, &ch, &err), DS_EINVAL, &err, "bad,name");
    assert_string_equal(err.param, "header");
}

static void reader_takes_comments_blank_lines_crlf_bom_quotes_and_units(void **state)
{
    (void)state;
    char path[128];
    in_dir(path, sizeof path, "dyno.csv");
    write_raw(path, "\xEF\xBB\xBF# dyno run 17, 2026-03-02\r\n"
                    "\r\n"
                    "\"Velocity [m/s]\" , \"Force (N)\"\r\n"
                    "-0.52,-1650.3   # compression\r\n"
                    "\"0\", 0\r\n"
                    "\r\n"
                    "  0.052 ,260.1\r\n"
                    "0.164,701.9\r\n"
                    "1.5e0,1.8110e3");
    ds_damper d;
    ds_error err;
    assert_int_equal(ds_csv_read_damper_table(path, &d, &err), DS_OK);
    assert_int_equal(d.kind, DS_DAMPER_TABLE);
    assert_int_equal(d.n_bp, 3);
    ds_check_rel(ds_damper_force(&d, 0.164), 701.9, 4 * DBL_EPSILON, "F at a table point");
    ds_check_rel(ds_damper_force(&d, 1.5), 1811.0, 4 * DBL_EPSILON, "F at the last row (no newline)");
    ds_check_rel(ds_damper_force(&d, -0.52), -1650.3, 4 * DBL_EPSILON, "F at the first row");
}

static void bad_rows_are_named_by_file_and_line(void **state)
{
    (void)state;
    char path[128];
    ds_error err;
    ds_damper d;
    in_dir(path, sizeof path, "bad.csv");
    char needle[200];

    write_raw(path, "# header next\nvelocity,force\n0,0\n0.1,100\n\n0.2,abc\n");
    snprintf(needle, sizeof needle, "%s:6: field 2 'abc' is not a finite number", path);
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, needle);

    write_raw(path, "velocity,force\n0,0\n0.1,100,7\n");
    snprintf(needle, sizeof needle, "%s:3: 3 fields, expected 2", path);
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, needle);

    write_raw(path, "velocity,force\n0;0\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, ":2: 1 field, expected 2");

    write_raw(path, "velocity,force\n0,0\n0x10,5\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, ":3: field 1 '0x10'");

    write_raw(path, "velocity,force\n0,0\n1,nan\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, ":3: field 2 'nan'");

    write_raw(path, "velocity,force\n0,0\n1,1e999\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, ":3: field 2 '1e999'");

    /* A table rule broken at data row 3, which is line 7 of the file (comments and blanks count). */
    write_raw(path, "# a\n\nvelocity,force\n-0.1,-50\n# b\n0,0\n-0.05,20\n");
    snprintf(needle, sizeof needle, "%s:7: row 3: velocity -0.05 m/s not above the previous 0 m/s", path);
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EINVAL, &err, needle);
    assert_string_equal(err.param, "v");

    write_raw(path, "velocity,force\n0.1,100\n0.2,150\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EINVAL, &err, "force at v = 0 is 50 N");
}

static void headers_must_name_the_columns_in_si_units(void **state)
{
    (void)state;
    char path[128];
    ds_error err;
    ds_damper d;
    in_dir(path, sizeof path, "hdr.csv");
    write_raw(path, "force,velocity\n0,0\n1,100\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err,
                 ":1: header column 1 is 'force': expected 'velocity,force'");
    write_raw(path, "velocity [mm/s],force [N]\n0,0\n1,100\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, "is in mm/s: values must be in m/s");
    write_raw(path, "0,0\n1,100\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, ":1: expected a header line");
    write_raw(path, "# nothing\n\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, "no header line");
    write_raw(path, "velocity,force\n# no rows\n");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EPARSE, &err, "no data rows");
    in_dir(path, sizeof path, "does-not-exist.csv");
    expect_error(ds_csv_read_damper_table(path, &d, &err), DS_EIO, &err, "No such file");
    assert_string_equal(err.param, "path");
}

static void profile_reads_times_and_names_a_bad_line(void **state)
{
    (void)state;
    char path[128];
    ds_error err;
    in_dir(path, sizeof path, "profile.csv");
    write_raw(path, "time [s],height [m]\n0,0\n0.25,0.0123\n0.5,-0.004\n");
    double *t = NULL, *y = NULL;
    size_t n = 0;
    assert_int_equal(ds_csv_read_profile(path, &t, &y, &n, &err), DS_OK);
    assert_int_equal(n, 3);
    ds_check_rel(t[1], 0.25, 0.0, "t[1]");
    ds_check_rel(y[2], -0.004, 0.0, "y[2]");
    free(t);
    free(y);
    t = y = NULL;
    write_raw(path, "time,height\n0,0\n0.25,0.01\n# gap\n0.25,0.02\n");
    expect_error(ds_csv_read_profile(path, &t, &y, &n, &err), DS_EPARSE, &err,
                 ":5: time 0.25 s not above the previous 0.25 s");
    write_raw(path, "time,height\n-0.5,0\n0.25,0.01\n");
    expect_error(ds_csv_read_profile(path, &t, &y, &n, &err), DS_EPARSE, &err, ":2: time -0.5 s: must be >= 0");
    write_raw(path, "time,height\n0,0\n");
    expect_error(ds_csv_read_profile(path, &t, &y, &n, &err), DS_EPARSE, &err, "need at least 2");
    assert_null(t);
    assert_null(y);
}

static void failed_write_leaves_no_file(void **state)
{
    (void)state;
    char path[160];
    snprintf(path, sizeof path, "%s/no/such/dir/out.csv", dir);
    const double x[] = {1.0, 2.0};
    const double *cols[] = {x};
    const char *header[] = {"x"};
    ds_error err;
    expect_error(ds_csv_write_table(path, header, 1, cols, 2, &err), DS_EIO, &err, "cannot create");
    assert_non_null(strstr(err.msg, "No such file or directory"));
    assert_false(exists(path));
    char tmp[200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    assert_false(exists(tmp));
}

static void a_folder_target_is_refused_before_writing(void **state)
{
    (void)state;
    /* The target is a non-empty directory: refused up front (atomic_file.h), nothing written, no .tmp. */
    char target[128], inner[160], tmp[160];
    in_dir(target, sizeof target, "occupied");
    assert_int_equal(mkdir(target, 0700), 0);
    snprintf(inner, sizeof inner, "%s/keep", target);
    write_raw(inner, "x");
    ds_error err;
    expect_error(ds_atomic_write_text(target, "hello\n", &err), DS_EINVAL, &err, "is a folder");
    snprintf(tmp, sizeof tmp, "%s.tmp", target);
    assert_false(exists(tmp));
    assert_true(exists(inner));
}

static void existing_output_survives_a_failed_write(void **state)
{
    (void)state;
    char path[128], tmpdir[160];
    in_dir(path, sizeof path, "keep.csv");
    ds_error err;
    assert_int_equal(ds_atomic_write_text(path, "old,content\n", &err), DS_OK);
    /* Block the temporary name with a directory: opening it for writing fails. */
    snprintf(tmpdir, sizeof tmpdir, "%s.tmp", path);
    assert_int_equal(mkdir(tmpdir, 0700), 0);
    const double x[] = {1.0};
    const double *cols[] = {x};
    const char *header[] = {"x"};
    expect_error(ds_csv_write_table(path, header, 1, cols, 1, &err), DS_EIO, &err, "cannot create");
    assert_string_equal(slurp(path), "old,content\n");
    assert_int_equal(rmdir(tmpdir), 0);
    /* Abort keeps the old content and removes the temporary file. */
    ds_atomic_file af;
    assert_int_equal(ds_atomic_open(path, &af, &err), DS_OK);
    fputs("half a fi", af.fp);
    ds_atomic_abort(&af);
    assert_false(exists(tmpdir));
    assert_string_equal(slurp(path), "old,content\n");
    /* Commit replaces it whole. */
    assert_int_equal(ds_atomic_open(path, &af, &err), DS_OK);
    fputs("new\n", af.fp);
    assert_int_equal(ds_atomic_commit(&af, &err), DS_OK);
    assert_null(af.fp);
    assert_string_equal(slurp(path), "new\n");
    assert_false(exists(tmpdir));
    /* Commit of an unopened file is a bad call, not a crash. */
    expect_error(ds_atomic_commit(&af, &err), DS_EINVAL, &err, "not open");
    expect_error(ds_atomic_open("", &af, &err), DS_EINVAL, &err, "empty");
    ds_atomic_abort(&af); /* zeroed: nothing to do */
}

static void header_only_table_and_bad_table_arguments(void **state)
{
    (void)state;
    char path[128];
    in_dir(path, sizeof path, "empty.csv");
    const char *header[] = {"frequency_hz", "gain"};
    const double *cols[] = {NULL, NULL};
    ds_error err;
    assert_int_equal(ds_csv_write_table(path, header, 2, cols, 0, &err), DS_OK);
    assert_string_equal(slurp(path), "frequency_hz,gain\n");
    expect_error(ds_csv_write_table(path, header, 2, cols, 3, &err), DS_EINVAL, &err, "column 0 ('frequency_hz')");
    expect_error(ds_csv_write_table(path, header, 0, cols, 0, &err), DS_EINVAL, &err, "ncols >= 1");
    const char *quoted[] = {"say \"hi\""};
    expect_error(ds_csv_write_table(path, quoted, 1, cols, 0, &err), DS_EINVAL, &err, "not allowed");
    assert_string_equal(slurp(path), "frequency_hz,gain\n"); /* untouched by the refused calls */
}

static void reference_dyno_table_equals_its_knee_curve(void **state)
{
    (void)state;
    ds_damper table, knee;
    ds_error err;
    assert_int_equal(ds_csv_read_damper_table(DS_TEST_DATA_DIR "/ref/damper_knee_dyno.csv", &table, &err), DS_OK);
    const ds_damper_side r = {.ls = 3000.0, .hs = 1200.0, .knee = 0.15};
    const ds_damper_side c = {.ls = 1500.0, .hs = 800.0, .knee = 0.1};
    assert_int_equal(ds_damper_knee(&knee, &r, &c, &err), DS_OK);
    /* Both knees are samples and the end slopes are the HS slopes: the curves agree everywhere, to the
     * rounding of the decimal samples (a few ulps of the force). */
    for (double v = -1.5; v <= 1.5; v += 0.00937) {
        ds_check_weighted(ds_damper_force(&table, v), ds_damper_force(&knee, v), 16 * DBL_EPSILON, 1e-12, "F(%g)", v);
    }
    ds_check_rel(table.knee_rebound, 0.15, 0.0, "detected rebound knee");
    ds_check_rel(table.knee_compression, -0.1, 0.0, "detected compression knee");
}

static void reference_profile_matches_its_formula(void **state)
{
    (void)state;
    double *t = NULL, *y = NULL;
    size_t n = 0;
    ds_error err;
    assert_int_equal(ds_csv_read_profile(DS_TEST_DATA_DIR "/ref/profile_bump.csv", &t, &y, &n, &err), DS_OK);
    assert_int_equal(n, 101);
    const double h = 0.05, t0 = 0.2, len = 0.5;
    for (size_t i = 0; i < n; i++) {
        ds_check_rel(t[i], (double)i / 100.0, DBL_EPSILON, "t[%zu]", i);
        const double ref = t[i] >= t0 && t[i] <= t0 + len ? 0.5 * h * (1.0 - cos(2.0 * M_PI * (t[i] - t0) / len)) : 0.0;
        /* Python's and C's cos may differ by an ulp: 4 eps of the bump height. */
        ds_check_abs(y[i], ref, 4 * DBL_EPSILON * h, "y[%zu]", i);
    }
    free(t);
    free(y);
}

static void numbers_ignore_a_comma_decimal_locale(void **state)
{
    (void)state;
    /* The library must read and write '.' whatever the process locale (it never calls setlocale itself; a
     * caller may). Needs a locale whose decimal point is ',': skipped where none is installed (to run it,
     * `localedef -i de_DE -f UTF-8 DIR/de_DE.UTF-8` and set LOCPATH=DIR). */
    const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8"};
    const char *got = NULL;
    for (size_t i = 0; i < sizeof names / sizeof names[0] && got == NULL; i++) {
        got = setlocale(LC_NUMERIC, names[i]);
    }
    if (got == NULL || localeconv()->decimal_point[0] != ',') {
        setlocale(LC_NUMERIC, "C");
        skip();
    }
    char path[128];
    in_dir(path, sizeof path, "locale.csv");
    const double a[] = {0.1, -2113.62, 1e-300}, b[] = {439.38, 0.5, -3.25e7};
    const double *cols[] = {a, b};
    const char *header[] = {"velocity", "force"};
    ds_error err;
    const ds_status ws = ds_csv_write_table(path, header, 2, cols, 3, &err);
    double *ra = NULL, *rb = NULL;
    size_t n = 0;
    const ds_status rs = ds_csv_read_columns(path, NULL, NULL, &ra, &rb, &n, &err);
    char text[256];
    snprintf(text, sizeof text, "%s", slurp(path));
    setlocale(LC_NUMERIC, "C");
    assert_int_equal(ws, DS_OK);
    assert_string_equal(text, "velocity,force\n0.1,439.38\n-2113.62,0.5\n1e-300,-32500000\n");
    assert_int_equal(rs, DS_OK);
    assert_int_equal(n, 3);
    for (size_t i = 0; i < 3; i++) {
        ds_check_rel(ra[i], a[i], 0.0, "a[%zu] read back", i);
        ds_check_rel(rb[i], b[i], 0.0, "b[%zu] read back", i);
    }
    free(ra);
    free(rb);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(numbers_round_trip_bit_for_bit),
        cmocka_unit_test(channels_header_carries_units_and_nan_is_empty),
        cmocka_unit_test(reader_takes_comments_blank_lines_crlf_bom_quotes_and_units),
        cmocka_unit_test(bad_rows_are_named_by_file_and_line),
        cmocka_unit_test(headers_must_name_the_columns_in_si_units),
        cmocka_unit_test(profile_reads_times_and_names_a_bad_line),
        cmocka_unit_test(failed_write_leaves_no_file),
        cmocka_unit_test(a_folder_target_is_refused_before_writing),
        cmocka_unit_test(existing_output_survives_a_failed_write),
        cmocka_unit_test(header_only_table_and_bad_table_arguments),
        cmocka_unit_test(reference_dyno_table_equals_its_knee_curve),
        cmocka_unit_test(reference_profile_matches_its_formula),
        cmocka_unit_test(numbers_ignore_a_comma_decimal_locale),
    };
    return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
