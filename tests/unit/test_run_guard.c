/* test_run_guard.c: the dampspec command as a process, where the library cannot be tested alone:
 * SIGHUP / SIGQUIT / SIGPIPE during `dampspec run` clean up like SIGTERM (exit 128 + signal, no temporary
 * folder, no output, no lock left); two runs on one output folder at once: the second refuses (exit 1)
 * and touches nothing; a temporary folder left by a killed run is removed by the next run, which says
 * so, while one guarded by a live lock holder is left alone; a write error on standard output or on a
 * full device is exit 1 and the device stays a device. No clock: every wait is on a folder or a process.
 * SPDX-License-Identifier: MIT */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ds_check.h"

static char exe[PATH_MAX + 16];
static char dir[64];

/* BUILD/dampspec beside BUILD/tests/ (this test's own folder). */
static int setup(void **state)
{
    (void)state;
    char self[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
        return -1;
    }
    self[n] = '\0';
    for (int k = 0; k < 2; k++) {
        char *slash = strrchr(self, '/');
        if (slash == NULL) {
            return -1;
        }
        *slash = '\0';
    }
    snprintf(exe, sizeof exe, "%s/dampspec", self);
    if (access(exe, X_OK) != 0) {
        return -1;
    }
    snprintf(dir, sizeof dir, "/tmp/ds_test_guard_" "XX" "XX" "XX");
    return mkdtemp(dir) == NULL ? -1 : 0;
}

static int teardown(void **state)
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

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static const char *read_text(const char *path)
{
    static char buf[8192];
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (f != NULL) {
        size_t n = fread(buf, 1, sizeof buf - 1, f);
        buf[n] = '\0';
        fclose(f);
    }
    return buf;
}

static int exists(const char *path)
{
    struct stat sb;
    return lstat(path, &sb) == 0;
}

/* A sweep run that takes far longer than reaching its first file, and a quick modes-only run. */
static const char slow_study[] = "vehicle: {model: quarter2}\ndampers: {a: {cs: 2000}, b: {cs: 3000}}\n"
                                 "load_cases: {w: {sweep: 0.1:20:1000, velocity: 0.1, rate: 1000}}\n"
                                 "analyses: {modes: true, sweep: {load_case: w}}\noutput: {formats: [csv]}\n";
static const char quick_study[] = "vehicle: {model: quarter2}\ndampers: {a: {cs: 2113.62}}\n"
                                  "analyses: {modes: true}\noutput: {formats: [csv]}\n";

/* Starts dampspec with argv (NULL-terminated, without the program), stdout and stderr to files. */
static pid_t spawn(const char *const args[], const char *out_path, const char *err_path)
{
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (freopen(out_path, "w", stdout) == NULL || freopen(err_path, "w", stderr) == NULL) {
            _exit(126);
        }
        char *argv[16];
        size_t n = 0;
        argv[n++] = (char *)"dampspec";
        for (size_t k = 0; args[k] != NULL && n < 15; k++) {
            argv[n++] = (char *)args[k];
        }
        argv[n] = NULL;
        execv(exe, argv);
        _exit(127);
    }
    return pid;
}

static int wait_status(pid_t pid)
{
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    return status;
}

static int run(const char *const args[], const char *out_path, const char *err_path)
{
    int status = wait_status(spawn(args, out_path, err_path));
    assert_true(WIFEXITED(status));
    return WEXITSTATUS(status);
}

/* Files in the first "<base>.tmp-<6 random characters>" folder of dir (-1: there is none). */
static int files_in_temporary(const char *base)
{
    DIR *d = opendir(dir);
    int files = -1;
    size_t lb = strlen(base);
    struct dirent *e;
    while (d != NULL && files < 0 && (e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, base, lb) == 0 && strncmp(e->d_name + lb, ".tmp-", 5) == 0) {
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

/* Starts the slow study into DIR/out and waits (on the folder, polling every 2 ms) until its temporary
 * folder holds a file. */
static pid_t start_slow_run(const char *out, const char *err_path)
{
    char study[128], log[128];
    in_dir(study, sizeof study, "slow.yaml");
    in_dir(log, sizeof log, "slow.out");
    write_text(study, slow_study);
    const char *args[] = {"run", study, "-o", out, "--quiet", NULL};
    pid_t pid = spawn(args, log, err_path);
    while (files_in_temporary("out") < 1) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) {
            print_error("the run ended (status %d) before it wrote its first file: %s\n", status, read_text(err_path));
            fail();
        }
        struct timespec nap = {0, 2000000};
        nanosleep(&nap, NULL);
    }
    return pid;
}

static void nothing_left(const char *out)
{
    char lock[160];
    snprintf(lock, sizeof lock, "%s.lock", out);
    assert_int_equal(files_in_temporary("out"), -1);
    assert_false(exists(out));
    assert_false(exists(lock));
}

static void every_stop_signal_cleans_up_like_sigterm(void **state)
{
    (void)state;
    const int sigs[] = {SIGHUP, SIGQUIT, SIGPIPE, SIGTERM};
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
        char out[128], err[128];
        in_dir(out, sizeof out, "out");
        in_dir(err, sizeof err, "slow.err");
        pid_t pid = start_slow_run(out, err);
        assert_int_equal(kill(pid, sigs[k]), 0);
        int status = wait_status(pid);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 128 + sigs[k]) {
            print_error("signal %d: status %d (expected exit %d); stderr: %s\n", sigs[k], status, 128 + sigs[k],
                        read_text(err));
            fail();
        }
        assert_non_null(strstr(read_text(err), "dampspec: interrupted (SIG"));
        nothing_left(out);
    }
}

static void a_second_run_on_the_same_folder_refuses_and_touches_nothing(void **state)
{
    (void)state;
    char out[128], err[128], study[128], out2[128], err2[128];
    in_dir(out, sizeof out, "out");
    in_dir(err, sizeof err, "slow.err");
    in_dir(study, sizeof study, "quick.yaml");
    in_dir(out2, sizeof out2, "quick.out");
    in_dir(err2, sizeof err2, "quick.err");
    write_text(study, quick_study);
    pid_t pid = start_slow_run(out, err);
    /* The same folder spelled differently ("DIR/./out/") is the same lock. */
    char other[160];
    snprintf(other, sizeof other, "%s/./out/", dir);
    const char *args[] = {"run", study, "-o", other, "--quiet", NULL};
    int rc = run(args, out2, err2);
    assert_int_equal(rc, 1);
    const char *msg = read_text(err2);
    if (strstr(msg, "is being written by another dampspec run") == NULL || strchr(msg, '\n') != strrchr(msg, '\n')) {
        print_error("stderr: %s\n", msg);
        fail();
    }
    /* The first run's work is untouched and no output appeared: nothing mixed. */
    assert_true(files_in_temporary("out") >= 1);
    assert_false(exists(out));
    assert_int_equal(kill(pid, SIGTERM), 0);
    int status = wait_status(pid);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGTERM);
    nothing_left(out);
    /* Free again: the quick run now writes the folder whole. */
    assert_int_equal(run(args, out2, err2), 0);
    char results[200];
    snprintf(results, sizeof results, "%s/results.json", out);
    assert_true(exists(results));
    snprintf(results, sizeof results, "%s.lock", out);
    assert_false(exists(results));
}

static void a_killed_runs_temporary_folder_is_removed_by_the_next_run(void **state)
{
    (void)state;
    char out[128], err[128], study[128], log[128], err2[128];
    in_dir(out, sizeof out, "out");
    in_dir(err, sizeof err, "slow.err");
    in_dir(study, sizeof study, "quick.yaml");
    in_dir(log, sizeof log, "quick.out");
    in_dir(err2, sizeof err2, "quick.err");
    write_text(study, quick_study);
    /* SIGKILL cannot be handled: the folder and the lock file (with the dead pid) stay. */
    pid_t pid = start_slow_run(out, err);
    assert_int_equal(kill(pid, SIGKILL), 0);
    (void)wait_status(pid);
    assert_true(files_in_temporary("out") >= 1);
    char lock[160], pidtext[32];
    snprintf(lock, sizeof lock, "%s.lock", out);
    assert_true(exists(lock));
    snprintf(pidtext, sizeof pidtext, "pid %ld", (long)pid);
    /* A sibling of another output is not this run's business. */
    char foreign[160], foreign_file[200];
    in_dir(foreign, sizeof foreign, "outer.tmp-Ab12Cd");
    assert_int_equal(mkdir(foreign, 0755), 0);
    snprintf(foreign_file, sizeof foreign_file, "%s/keep", foreign);
    write_text(foreign_file, "x");
    const char *args[] = {"run", study, "-o", out, "--quiet", NULL};
    assert_int_equal(run(args, log, err2), 0);
    const char *msg = read_text(err2);
    if (strstr(msg, "removed stale temporary folder") == NULL || strstr(msg, pidtext) == NULL) {
        print_error("stderr: %s (expected the removal, naming %s)\n", msg, pidtext);
        fail();
    }
    assert_int_equal(files_in_temporary("out"), -1);
    assert_true(exists(foreign_file));
    char results[200];
    snprintf(results, sizeof results, "%s/results.json", out);
    assert_true(exists(results));
    assert_false(exists(lock));
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", out, foreign);
    assert_int_equal(system(cmd), 0);
}

static void a_folder_guarded_by_a_live_lock_is_left_alone(void **state)
{
    (void)state;
    char out[128], tmp[160], inner[200], lock[160], study[128], log[128], err[128];
    in_dir(out, sizeof out, "out");
    in_dir(tmp, sizeof tmp, "out.tmp-Zz99Yy");
    in_dir(study, sizeof study, "quick.yaml");
    in_dir(log, sizeof log, "quick.out");
    in_dir(err, sizeof err, "quick.err");
    write_text(study, quick_study);
    assert_int_equal(mkdir(tmp, 0755), 0);
    snprintf(inner, sizeof inner, "%s/results.json", tmp);
    write_text(inner, "{}");
    snprintf(lock, sizeof lock, "%s.lock", out);
    /* This test process plays the live run: it holds the lock. */
    int fd = open(lock, O_RDWR | O_CREAT, 0644);
    assert_true(fd >= 0);
    assert_int_equal(flock(fd, LOCK_EX), 0);
    const char *args[] = {"run", study, "-o", out, "--quiet", NULL};
    assert_int_equal(run(args, log, err), 1);
    assert_non_null(strstr(read_text(err), "being written by another dampspec run"));
    assert_true(exists(inner));
    assert_false(exists(out));
    close(fd);
    unlink(lock);
    unlink(inner);
    rmdir(tmp);
}

static void a_write_error_on_stdout_or_a_device_is_exit_1(void **state)
{
    (void)state;
    struct stat sb;
    if (stat("/dev/full", &sb) != 0 || !S_ISCHR(sb.st_mode)) {
        skip();
    }
    char err[128];
    in_dir(err, sizeof err, "full.err");
    const char *modes[] = {"modes", "--json", NULL};
    assert_int_equal(run(modes, "/dev/full", err), 1);
    assert_non_null(strstr(read_text(err), "dampspec: error: cannot write standard output: No space left on device"));
    const char *help[] = {"--help", NULL};
    assert_int_equal(run(help, "/dev/full", err), 1);
    const char *frf[] = {"frf", "--fmin", "1", "--fmax", "20", "--points", "50", "--csv", "/dev/full", NULL};
    char out[128];
    in_dir(out, sizeof out, "frf.out");
    assert_int_equal(run(frf, out, err), 1);
    assert_non_null(strstr(read_text(err), "--csv"));
    assert_int_equal(stat("/dev/full", &sb), 0);
    assert_true(S_ISCHR(sb.st_mode)); /* still the device, not a regular file renamed over it */
    assert_false(exists("/dev/full.tmp"));
}

static void a_numerical_failure_names_the_options_given(void **state)
{
    (void)state;
    /* Every value within its range, but together singular (a 1e13 N/m spring on a 1e-9 N/m tyre): the
     * library's message names an internal step, so the CLI adds the options the user gave. */
    char out[128], err[128];
    in_dir(out, sizeof out, "sing.out");
    in_dir(err, sizeof err, "sing.err");
    const char *args[] = {"simulate", "--ms", "1e-3", "--ks", "1e13", "--mu", "1e7", "--kt", "1e-9",
                          "--step", "0.05", "--duration", "1", NULL};
    assert_int_equal(run(args, out, err), 1);
    const char *msg = read_text(err);
    if (strstr(msg, "options given: --ms 1e-3 --ks 1e13 --mu 1e7 --kt 1e-9 --step 0.05 --duration 1") == NULL) {
        print_error("stderr: %s\n", msg);
        fail();
    }
    /* An absurd value never gets that far: refused up front naming the option. */
    const char *absurd[] = {"simulate", "--ms", "1e-300", "--step", "0.05", NULL};
    assert_int_equal(run(absurd, out, err), 2);
    assert_non_null(strstr(read_text(err), "dampspec: error: --ms: m_s = 1e-300 kg: outside the physical range"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_stop_signal_cleans_up_like_sigterm),
        cmocka_unit_test(a_second_run_on_the_same_folder_refuses_and_touches_nothing),
        cmocka_unit_test(a_killed_runs_temporary_folder_is_removed_by_the_next_run),
        cmocka_unit_test(a_folder_guarded_by_a_live_lock_is_left_alone),
        cmocka_unit_test(a_write_error_on_stdout_or_a_device_is_exit_1),
        cmocka_unit_test(a_numerical_failure_names_the_options_given),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
