/* test_atomic_file.c: what an output target already is decides how it is written (atomic_file.h): a
 * character device and a FIFO are written through and stay what they were, a symbolic link stays a link
 * whose target gets the new content, "-" is standard output, a folder / socket / dangling link is refused
 * with DS_EINVAL before anything is created, and a write error on a device is reported.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <dampspec/atomic_file.h>
#include <dampspec/csv.h>

#include "ds_check.h"

static char dir[64];

static int setup_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/ds_test_atomic_" "XX" "XX" "XX");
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

static void write_raw(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_true(fputs(text, fp) >= 0);
    assert_int_equal(fclose(fp), 0);
}

static char *read_all(const char *path)
{
    static char buf[4096];
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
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

static void no_tmp_beside(const char *path)
{
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    struct stat sb;
    assert_int_not_equal(lstat(tmp, &sb), 0);
}

static void a_character_device_is_written_through_and_stays_a_device(void **state)
{
    (void)state;
    /* /dev/null: the write succeeds and the node is still the same character device afterwards (renaming
     * "/dev/null.tmp" over it would have made it a regular file). */
    struct stat before, after;
    assert_int_equal(stat("/dev/null", &before), 0);
    ds_error err;
    ds_atomic_mode mode = DS_ATOMIC_RENAME;
    assert_int_equal(ds_atomic_check_target("/dev/null", &mode, &err), DS_OK);
    assert_int_equal(mode, DS_ATOMIC_DIRECT);
    assert_int_equal(ds_atomic_write_text("/dev/null", "time [s],x\n0,1\n", &err), DS_OK);
    assert_int_equal(stat("/dev/null", &after), 0);
    assert_true(S_ISCHR(after.st_mode));
    assert_true(before.st_rdev == after.st_rdev && before.st_ino == after.st_ino);
    no_tmp_beside("/dev/null");
}

static void a_full_device_reports_the_write_error(void **state)
{
    (void)state;
    struct stat sb;
    if (stat("/dev/full", &sb) != 0 || !S_ISCHR(sb.st_mode)) {
        skip();
    }
    const double t[2] = {0, 1};
    const double *cols[1] = {t};
    const char *header[1] = {"time [s]"};
    ds_error err;
    expect_error(ds_csv_write_table("/dev/full", header, 1, cols, 2, &err), DS_EIO, &err, "/dev/full");
    assert_int_equal(stat("/dev/full", &sb), 0);
    assert_true(S_ISCHR(sb.st_mode));
    no_tmp_beside("/dev/full");
}

static void a_fifo_is_written_through_to_its_reader(void **state)
{
    (void)state;
    char fifo[128], got[128];
    in_dir(fifo, sizeof fifo, "pipe");
    in_dir(got, sizeof got, "got");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        /* The reader: copy what arrives into a regular file. */
        FILE *in = fopen(fifo, "rb");
        FILE *out = fopen(got, "wb");
        char buf[256];
        size_t n;
        while (in != NULL && out != NULL && (n = fread(buf, 1, sizeof buf, in)) > 0) {
            fwrite(buf, 1, n, out);
        }
        _exit(in != NULL && out != NULL && fclose(out) == 0 ? 0 : 1);
    }
    ds_error err;
    assert_int_equal(ds_atomic_write_text(fifo, "through the pipe 439.38\n", &err), DS_OK);
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    assert_string_equal(read_all(got), "through the pipe 439.38\n");
    struct stat sb;
    assert_int_equal(lstat(fifo, &sb), 0);
    assert_true(S_ISFIFO(sb.st_mode));
    no_tmp_beside(fifo);
}

static void a_symbolic_link_is_kept_and_its_target_replaced(void **state)
{
    (void)state;
    char real[128], link[128], sub[128];
    in_dir(sub, sizeof sub, "elsewhere");
    assert_int_equal(mkdir(sub, 0700), 0);
    assert_true(snprintf(real, sizeof real, "%s/real.csv", sub) < (int)sizeof real);
    in_dir(link, sizeof link, "link.csv");
    write_raw(real, "old\n");
    assert_int_equal(chmod(real, 0640), 0);
    assert_int_equal(symlink(real, link), 0);
    ds_error err;
    assert_int_equal(ds_atomic_write_text(link, "new 2113.62\n", &err), DS_OK);
    struct stat sb;
    assert_int_equal(lstat(link, &sb), 0);
    assert_true(S_ISLNK(sb.st_mode));
    assert_string_equal(read_all(real), "new 2113.62\n");
    assert_int_equal(stat(real, &sb), 0);
    assert_int_equal(sb.st_mode & 0777, 0640); /* the replaced file keeps its permission bits */
    no_tmp_beside(link);
    no_tmp_beside(real);
}

static void a_dangling_link_is_refused(void **state)
{
    (void)state;
    char link[128], missing[128];
    in_dir(link, sizeof link, "dangling.csv");
    in_dir(missing, sizeof missing, "missing.csv");
    assert_int_equal(symlink(missing, link), 0);
    ds_error err;
    expect_error(ds_atomic_write_text(link, "x\n", &err), DS_EINVAL, &err, "symbolic link to a missing file");
    struct stat sb;
    assert_int_not_equal(stat(missing, &sb), 0);
    assert_int_equal(lstat(link, &sb), 0);
    assert_true(S_ISLNK(sb.st_mode));
    no_tmp_beside(link);
}

static void a_socket_and_a_folder_are_refused(void **state)
{
    (void)state;
    char sock[128], folder[128];
    in_dir(sock, sizeof sock, "sock");
    in_dir(folder, sizeof folder, "folder");
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    assert_true(fd >= 0);
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    assert_true(snprintf(a.sun_path, sizeof a.sun_path, "%s", sock) < (int)sizeof a.sun_path);
    assert_int_equal(bind(fd, (struct sockaddr *)&a, sizeof a), 0);
    ds_error err;
    ds_atomic_file af;
    expect_error(ds_atomic_open(sock, &af, &err), DS_EINVAL, &err, "is a socket");
    assert_null(af.fp);
    close(fd);
    struct stat sb;
    assert_int_equal(lstat(sock, &sb), 0);
    assert_true(S_ISSOCK(sb.st_mode));
    no_tmp_beside(sock);
    assert_int_equal(mkdir(folder, 0700), 0);
    expect_error(ds_atomic_check_target(folder, NULL, &err), DS_EINVAL, &err, "is a folder");
    no_tmp_beside(folder);
}

static void a_dash_is_standard_output(void **state)
{
    (void)state;
    /* Standard output goes to a file here, so what "-" wrote can be read back. */
    char out[128];
    in_dir(out, sizeof out, "stdout.txt");
    fflush(stdout);
    int saved = dup(1);
    assert_true(saved >= 0);
    FILE *fp = fopen(out, "wb");
    assert_non_null(fp);
    assert_true(dup2(fileno(fp), 1) >= 0);
    fclose(fp);
    ds_error err;
    ds_status st = ds_atomic_write_text("-", "to stdout 0.745\n", &err);
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    assert_int_equal(st, DS_OK);
    assert_string_equal(read_all(out), "to stdout 0.745\n");
    struct stat sb;
    assert_int_not_equal(lstat("-", &sb), 0); /* no file named "-" */
    assert_int_not_equal(lstat("-.tmp", &sb), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_character_device_is_written_through_and_stays_a_device),
        cmocka_unit_test(a_full_device_reports_the_write_error),
        cmocka_unit_test(a_fifo_is_written_through_to_its_reader),
        cmocka_unit_test(a_symbolic_link_is_kept_and_its_target_replaced),
        cmocka_unit_test(a_dangling_link_is_refused),
        cmocka_unit_test(a_socket_and_a_folder_are_refused),
        cmocka_unit_test(a_dash_is_standard_output),
    };
    return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
