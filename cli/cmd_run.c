/* cmd_run.c: `dampspec run [STUDY.yaml] [-o DIR]`: run a study file (no file: the built-in thesis study)
 * into an output folder with results.json, report.html, CSV and plots; a progress bar on stderr when it
 * is a terminal and the run takes longer than a second (--quiet turns it off). One run per output folder
 * (a lock beside it); SIGINT / SIGTERM / SIGHUP / SIGQUIT / SIGPIPE remove the unfinished temporary
 * folder and exit 128 + signal; a later run removes what a killed run left.
 * SPDX-License-Identifier: MIT */
#include <dirent.h>
#include <fcntl.h>
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <dampspec/report.h>
#include <dampspec/study.h>

#include "args.h"
#include "commands.h"
#include "options.h"

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec run [STUDY.yaml] [-o DIR] [--quiet] [--histories] [--threads N]\n\n"
                 "Runs every analysis a study file names and writes DIR (default: the study's output.folder,\n"
                 "else dampspec-out): results.json, report.html (self-contained), CSV and PNG/SVG plots.\n"
                 "Without STUDY.yaml it runs the built-in default study: the thesis workflow on its reference\n"
                 "quarter car (modes, frequency response, linear vs asymmetric vs asymmetric-knee step, the\n"
                 "2^3 sweep DoE, matching for 0.7-1.3 x sprung mass). `dampspec init` writes it as a file.\n"
                 "The folder is written under a temporary name and renamed at the end, so a failed run leaves\n"
                 "nothing half-written; an existing DIR is replaced only if it holds a results.json.\n\n"
                 "  -o, --output DIR  output folder\n"
                 "  --quiet           no progress bar\n"
                 "  --histories       also write every run's full-rate channels as CSV (step_<damper>.csv,\n"
                 "                    sweep_<damper>.csv; 18 MB per damper for a 200 s sweep), as the study's\n"
                 "                    output.histories: true does\n"
                 "  --threads N       DoE worker threads (default: every core)\n"
                 "Interrupted (Ctrl-C, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE), it removes its temporary folder and exits\n"
                 "128 + the signal (130, 143, 129, 131, 141). DIR.lock beside DIR is held while a run writes DIR: a\n"
                 "second run on the same DIR at the same time refuses (exit 1). A temporary DIR.tmp-XXXXXX left\n"
                 "by a run that was killed is removed by the next run on DIR, which says so on stderr.\n"
                 "exit status: 0 ok, 1 run failed or DIR in use, 2 bad study file or arguments, 128+N signal N\n");
}

typedef struct bar {
    struct timespec start;
    int shown;
    int last;
} bar;

static double elapsed(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

/* Draws "[#####.....]  42 %  stage" on stderr, only once the run has taken a second. */
static void on_progress(void *user, double fraction, const char *stage)
{
    bar *b = user;
    int pct = (int)(100 * fraction + 0.5);
    if (!b->shown && elapsed(&b->start) < 1.0) {
        return;
    }
    if (b->shown && pct == b->last && fraction < 1) {
        return;
    }
    b->shown = 1;
    b->last = pct;
    char cells[31];
    int full = (int)(30 * fraction);
    for (int i = 0; i < 30; i++) {
        cells[i] = i < full ? '#' : '.';
    }
    cells[30] = '\0';
    fprintf(stderr, "\r[%s] %3d %%  %-28.28s", cells, pct, stage ? stage : "");
    fflush(stderr);
}

/* An output folder that cannot be made (missing parent, read-only or virtual file system such as /proc)
 * is bad input, exit 2, found before any analysis runs: a probe folder is made where the report's
 * temporary "<dir>.tmp-XXXXXX" will go, and removed at once. 0 when it can be made. */
static int check_output_creatable(const char *dir)
{
    char name[4096];
    if (strlen(dir) + 12 >= sizeof name) {
        return 0; /* too long: ds_report_run names the problem */
    }
    snprintf(name, sizeof name, "%s", dir);
    for (size_t n = strlen(name); n > 1 && name[n - 1] == '/'; n--) {
        name[n - 1] = '\0';
    }
    char probe[4200];
    snprintf(probe, sizeof probe, "%s.tmp-XXXXXX", name);
    if (mkdtemp(probe) != NULL) {
        rmdir(probe);
        return 0;
    }
    int e = errno;
    char parent[4096];
    snprintf(parent, sizeof parent, "%s", name);
    char *slash = strrchr(parent, '/');
    if (slash == NULL) {
        snprintf(parent, sizeof parent, ".");
    } else if (slash == parent) {
        parent[1] = '\0';
    } else {
        *slash = '\0';
    }
    struct stat sb;
    const char *why = stat(parent, &sb) != 0 ? "its parent folder does not exist"
                      : !S_ISDIR(sb.st_mode) ? "its parent is not a folder"
                                             : "nothing can be created in its parent folder";
    fprintf(stderr, "dampspec: error: output folder '%s' cannot be created: %s ('%s': %s); choose another with -o\n",
            name, why, parent, strerror(e));
    return 2;
}

/* ---- one run per output folder, interruption, stale leftovers -----------------------------------------
 * ds_report_run writes "<dir>.tmp-XXXXXX" (and, when replacing an old output, briefly "<dir>.old-XXXXXX")
 * beside dir. Two things guard it here:
 *
 * The lock. "<dir>.lock" beside dir is held with flock() for the whole run and records the owner's pid.
 * A second `dampspec run -o DIR` at the same time finds it held and refuses (exit 1) before it touches
 * anything, so two runs never mix their files in one output. flock, not the pid, is the authority: the
 * kernel releases it when its holder dies however it dies (even SIGKILL), while a pid can be reused by
 * an unrelated process. The file is removed when the run ends; one left by a killed run is simply taken
 * over (the inode check after flock makes that safe against a racing remover).
 *
 * Stale leftovers. A run killed outright (SIGKILL, a power cut) leaves its "<dir>.tmp-XXXXXX". Only a run
 * holding the lock creates those folders, so once a run holds the lock every such sibling belongs to no
 * live process: it is removed, and the run says so on stderr with the pid the lock file recorded.
 *
 * Signals. SIGINT, SIGTERM, SIGHUP (terminal closed), SIGQUIT and SIGPIPE (sent to the process) are
 * blocked in every thread (the DoE workers inherit the mask) and one watcher thread takes them with
 * sigwait: it runs in ordinary thread context, not in a signal handler, so it may read folders. It
 * removes the temporary folders that were not there before the run (a snapshot of the siblings' names),
 * puts a moved-aside old output back if dir is gone, removes the lock and exits 128 + signal. A SIGPIPE
 * raised by our own write to a closed pipe is directed at the writing thread and stays blocked there:
 * the write fails with EPIPE instead and the run ends as a failed write (exit 1), cleaning up the same
 * way ds_report_run cleans up after any failure. */

/* Set by the watcher before it deletes anything: the run's own errors after that (a file vanished under
 * it) are the interruption's doing, so the main thread then waits for the watcher's exit instead. */
static atomic_int interrupted;

typedef struct watch {
    sigset_t set;
    char parent[4096]; /* folder holding dir */
    char base[4096];   /* dir's last component */
    char full[4096];   /* dir without trailing slashes */
    char lock[4200];   /* "<full>.lock" */
    int lock_fd;       /* held lock, or -1 */
    atomic_int armed;  /* 1 once the lock is held and the snapshot taken: the watcher may clean up */
    char *known;       /* names of "<base>.tmp-" / ".old-" siblings before the run, each followed by '\n' */
    size_t known_len;
    int newline; /* a progress bar may be on the line: start the message on a new one */
} watch;

/* "<base>.tmp-XXXXXX" or "<base>.old-XXXXXX": 1 tmp, 2 old, else 0. */
static int our_sibling(const watch *w, const char *name)
{
    size_t lb = strlen(w->base);
    if (strncmp(name, w->base, lb) != 0 || strlen(name) != lb + 11) {
        return 0;
    }
    return strncmp(name + lb, ".tmp-", 5) == 0 ? 1 : strncmp(name + lb, ".old-", 5) == 0 ? 2 : 0;
}

static int was_known(const watch *w, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = w->known; p != NULL && p < w->known + w->known_len;) {
        const char *nl = memchr(p, '\n', (size_t)(w->known + w->known_len - p));
        size_t len = nl ? (size_t)(nl - p) : (size_t)(w->known + w->known_len - p);
        if (len == n && memcmp(p, name, n) == 0) {
            return 1;
        }
        p += len + 1;
    }
    return 0;
}

static void sibling_path(const watch *w, const char *name, char *p, size_t cap)
{
    if (strcmp(w->parent, ".") == 0) {
        snprintf(p, cap, "%s", name);
    } else {
        snprintf(p, cap, "%s/%s", w->parent, name);
    }
}

static void snapshot(watch *w)
{
    DIR *d = opendir(w->parent);
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL) {
        if (our_sibling(w, e->d_name)) {
            size_t n = strlen(e->d_name);
            char *k = realloc(w->known, w->known_len + n + 1);
            if (k == NULL) {
                break;
            }
            w->known = k;
            memcpy(w->known + w->known_len, e->d_name, n);
            w->known[w->known_len + n] = '\n';
            w->known_len += n + 1;
        }
    }
    if (d != NULL) {
        closedir(d);
    }
}

/* The report's folders are flat (files only). Files the run is still creating may appear between the
 * listing and rmdir: list again, a bounded number of times. 1 when the folder is gone. A folder holding
 * a subfolder is not ours: rmdir fails and it stays. */
static int remove_folder(const char *path)
{
    for (int attempt = 0; attempt < 200; attempt++) {
        DIR *d = opendir(path);
        if (d == NULL) {
            return errno == ENOENT;
        }
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
                char f[8192];
                snprintf(f, sizeof f, "%s/%s", path, e->d_name);
                struct stat sb;
                if (lstat(f, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
                    unlink(f);
                }
            }
        }
        closedir(d);
        if (rmdir(path) == 0 || errno == ENOENT) {
            return 1;
        }
        if (errno != ENOTEMPTY && errno != EEXIST) {
            return 0;
        }
    }
    return 0;
}

static const char *signal_name(int sig)
{
    switch (sig) {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    case SIGHUP:
        return "SIGHUP";
    case SIGQUIT:
        return "SIGQUIT";
    case SIGPIPE:
        return "SIGPIPE";
    default:
        return "signal";
    }
}

static void unlock_output(watch *w)
{
    if (w->lock_fd >= 0) {
        /* Unlink while still holding it: a run that opened this inode meanwhile sees it is no longer the
         * lock file's (lock_output's inode check) and tries again on a fresh one. */
        unlink(w->lock);
        close(w->lock_fd);
        w->lock_fd = -1;
    }
}

static void *watcher(void *arg)
{
    watch *w = arg;
    int sig = 0;
    if (sigwait(&w->set, &sig) != 0) {
        return NULL;
    }
    atomic_store(&interrupted, 1);
    size_t removed = 0, left = 0;
    char first[8192] = "";
    DIR *d = atomic_load(&w->armed) ? opendir(w->parent) : NULL;
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL) {
        int kind = our_sibling(w, e->d_name);
        if (kind == 0 || was_known(w, e->d_name)) {
            continue;
        }
        char p[8192];
        sibling_path(w, e->d_name, p, sizeof p);
        struct stat sb;
        if (kind == 2 && stat(w->full, &sb) != 0 && rename(p, w->full) == 0) {
            continue; /* the old output had been moved aside for the swap: it is back under its name */
        }
        if (remove_folder(p)) {
            removed++;
            if (first[0] == '\0') {
                snprintf(first, sizeof first, "%s", p);
            }
        } else {
            left++;
        }
    }
    if (d != NULL) {
        closedir(d);
    }
    unlock_output(w);
    const char *name = signal_name(sig);
    if (left > 0) {
        fprintf(stderr, "%sdampspec: interrupted (%s): could not remove %zu temporary folder(s) beside '%s'\n",
                w->newline ? "\n" : "", name, left, w->full);
    } else if (removed > 0) {
        fprintf(stderr, "%sdampspec: interrupted (%s): removed the unfinished output '%s'\n", w->newline ? "\n" : "",
                name, first);
    } else {
        fprintf(stderr, "%sdampspec: interrupted (%s)\n", w->newline ? "\n" : "", name);
    }
    fflush(stderr);
    _exit(128 + sig);
}

/* A library below us (PLplot) may call exit() when the watcher has just removed the file it was writing:
 * once interrupted, the exiting thread waits here and the watcher's _exit(128 + signal) ends the process
 * with the right status. */
static void wait_for_watcher(void)
{
    while (atomic_load(&interrupted)) {
        pause();
    }
}

/* Warnings the analyses find while they run (a DoE factor no run exercised), printed after the run. */
typedef struct run_warnings {
    char msg[8][480];
    size_t n;
} run_warnings;

static void on_run_warning(void *user, const char *analysis, const char *msg)
{
    run_warnings *w = user;
    if (w->n < sizeof w->msg / sizeof w->msg[0]) {
        snprintf(w->msg[w->n++], sizeof w->msg[0], "%s: %s", analysis, msg);
    }
}

static int json_incomplete(void *user)
{
    (void)user;
    return cli_json_out_of_memory();
}

/* Fills w's names for dir. */
static void watch_init(watch *w, const char *dir, int newline)
{
    memset(w, 0, sizeof *w);
    w->lock_fd = -1;
    w->newline = newline;
    snprintf(w->full, sizeof w->full, "%s", dir);
    for (size_t n = strlen(w->full); n > 1 && w->full[n - 1] == '/'; n--) {
        w->full[n - 1] = '\0';
    }
    const char *slash = strrchr(w->full, '/');
    if (slash == NULL) {
        snprintf(w->parent, sizeof w->parent, ".");
        snprintf(w->base, sizeof w->base, "%s", w->full);
    } else {
        snprintf(w->parent, sizeof w->parent, "%.*s", slash == w->full ? 1 : (int)(slash - w->full), w->full);
        snprintf(w->base, sizeof w->base, "%s", slash + 1);
    }
    snprintf(w->lock, sizeof w->lock, "%s.lock", w->full);
}

/* Blocks the signals and starts the watcher. On failure the signals keep their default action (a
 * leftover temporary folder is then possible; the next run removes it). */
static void watch_start(watch *w)
{
    sigemptyset(&w->set);
    sigaddset(&w->set, SIGINT);
    sigaddset(&w->set, SIGTERM);
    sigaddset(&w->set, SIGHUP);
    sigaddset(&w->set, SIGQUIT);
    sigaddset(&w->set, SIGPIPE);
    if (pthread_sigmask(SIG_BLOCK, &w->set, NULL) != 0) {
        return;
    }
    pthread_t t;
    pthread_attr_t attr;
    int ok = pthread_attr_init(&attr) == 0;
    ok = ok && pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED) == 0;
    ok = ok && pthread_create(&t, &attr, watcher, w) == 0;
    pthread_attr_destroy(&attr);
    if (!ok) {
        pthread_sigmask(SIG_UNBLOCK, &w->set, NULL);
    } else {
        atexit(wait_for_watcher);
    }
}

/* The pid recorded in the lock file open at fd (0 if none). */
static long lock_owner(int fd)
{
    char buf[32] = "";
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) {
        return 0;
    }
    buf[n] = '\0';
    return strtol(buf, NULL, 10);
}

/* Takes "<dir>.lock": 0, or 1 after the message when another run holds it (or it cannot be made).
 * *previous gets the pid a stale lock file recorded (0: none). */
static int lock_output(watch *w, long *previous)
{
    *previous = 0;
    for (int attempt = 0; attempt < 20; attempt++) {
        int fd = open(w->lock, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) {
            fprintf(stderr, "dampspec: error: cannot create the lock file '%s' for output folder '%s': %s\n", w->lock,
                    w->full, strerror(errno));
            return 1;
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            int e = errno;
            long owner = lock_owner(fd);
            close(fd);
            if (e == EWOULDBLOCK) {
                char who[64] = "";
                if (owner > 0) {
                    snprintf(who, sizeof who, "pid %ld, ", owner);
                }
                fprintf(stderr,
                        "dampspec: error: output folder '%s' is being written by another dampspec run (%slock '%s'): "
                        "wait for it to finish or choose another folder with -o\n",
                        w->full, who, w->lock);
            } else {
                fprintf(stderr, "dampspec: error: cannot lock '%s' for output folder '%s': %s\n", w->lock, w->full,
                        strerror(e));
            }
            return 1;
        }
        /* The holder before us may have removed the file between our open and flock: then we hold a lock on
         * a name nobody else sees. Keep it only if the path still names this inode. */
        struct stat a, b;
        if (fstat(fd, &a) == 0 && stat(w->lock, &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev) {
            *previous = lock_owner(fd);
            char pid[32];
            int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)n, 0) != n) {
                /* The pid is for people reading the file; the flock is what counts. */
            }
            w->lock_fd = fd;
            return 0;
        }
        close(fd);
    }
    fprintf(stderr, "dampspec: error: cannot take the lock '%s' for output folder '%s': it keeps being replaced\n",
            w->lock, w->full);
    return 1;
}

/* With the lock held: every "<base>.tmp-XXXXXX" sibling is a dead run's (only the lock holder makes
 * them) and is removed; a "<base>.old-XXXXXX" is put back as dir when dir is missing (a run died during
 * its final swap), else removed. Each is named on stderr. */
static void remove_stale(const watch *w, long previous)
{
    DIR *d = opendir(w->parent);
    struct dirent *e;
    char owner[64] = "";
    if (previous > 0 && previous != (long)getpid()) {
        snprintf(owner, sizeof owner, ", pid %ld", previous);
    }
    while (d != NULL && (e = readdir(d)) != NULL) {
        int kind = our_sibling(w, e->d_name);
        if (kind == 0) {
            continue;
        }
        char p[8192];
        sibling_path(w, e->d_name, p, sizeof p);
        struct stat sb;
        if (lstat(p, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
            continue;
        }
        if (kind == 2 && stat(w->full, &sb) != 0 && rename(p, w->full) == 0) {
            fprintf(stderr, "dampspec: restored '%s' from '%s', left by an earlier run that did not finish%s\n",
                    w->full, p, owner);
            continue;
        }
        if (remove_folder(p)) {
            fprintf(stderr, "dampspec: removed stale temporary folder '%s' (left by an earlier run that no longer "
                            "runs%s)\n", p, owner);
        } else {
            fprintf(stderr, "dampspec: warning: could not remove stale temporary folder '%s'\n", p);
        }
    }
    if (d != NULL) {
        closedir(d);
    }
}

/* This command's own options (options.h): their names for "did you mean"; the usage text above
 * describes them. */
static const cli_option own_options[] = {
    {.name = "output", .value = "DIR", .kind = CLI_TEXT},
    {.name = "threads", .value = "N", .kind = CLI_TEXT},
    {.name = "quiet", .value = NULL, .kind = CLI_SWITCH},
    {.name = "histories", .value = NULL, .kind = CLI_SWITCH},
};
/* The shared options it refuses ("*": every one): help leaves them out. */
static const char *const refused_options[] = {"*", NULL};

int cmd_run(int argc, char **argv)
{
    cli_command_begin("run", own_options, sizeof own_options / sizeof own_options[0], refused_options);
    const char *file = NULL, *out = NULL;
    int quiet = 0;
    int histories = 0;
    size_t threads = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            if (i + 1 >= argc || argv[i + 1][0] == '\0') {
                fprintf(stderr, "dampspec: error: %s needs a folder name\n", a);
                return 2;
            }
            out = argv[++i];
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            quiet = 1;
        } else if (strcmp(a, "--histories") == 0) {
            histories = 1;
        } else if (strcmp(a, "--threads") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "dampspec: error: --threads needs a number\n");
                return 2;
            }
            int rc = cli_parse_size("--threads", argv[++i], &threads);
            if (rc != 0) {
                return rc;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            return cli_unknown_flag("run", a);
        } else if (file == NULL) {
            file = a;
        } else {
            fprintf(stderr, "dampspec: error: 'dampspec run' takes one study file, got '%s' and '%s'\n", file, a);
            return 2;
        }
    }
    ds_error err;
    ds_error_clear(&err);
    ds_study *study = file != NULL ? ds_study_load(file, &err) : ds_study_default(&err);
    if (study == NULL) {
        return cli_error(&err, err.code == DS_ENOMEM ? 1 : 2);
    }
    if (histories) {
        study->output_histories = 1;
    }
    ds_warnings warnings = {0}; /* printed once the run has finished; the report lists them too */
    if (ds_study_plausibility(study, &warnings, &err) == DS_ENOMEM) {
        ds_study_free(study);
        return cli_error(&err, 1);
    }
    bar b = {{0, 0}, 0, -1};
    clock_gettime(CLOCK_MONOTONIC, &b.start);
    ds_report_options opt;
    ds_report_options_default(&opt);
    opt.threads = (unsigned)threads;
    opt.incomplete = json_incomplete; /* a failed jansson allocation: no folder that may lack a key */
    run_warnings later = {0};
    opt.warning = on_run_warning;
    opt.warning_user = &later;
    if (!quiet && isatty(2)) {
        opt.progress = on_progress;
        opt.progress_user = &b;
    }
    const char *dir = out != NULL ? out : study->output_folder;
    int bad_dir = check_output_creatable(dir);
    if (bad_dir != 0) {
        ds_study_free(study);
        return bad_dir;
    }
    static watch w; /* lives until the process exits: the watcher may still read it */
    watch_init(&w, dir, opt.progress != NULL);
    watch_start(&w);
    long previous = 0;
    int locked = lock_output(&w, &previous);
    if (locked != 0) {
        ds_study_free(study);
        return locked;
    }
    remove_stale(&w, previous);
    snapshot(&w);
    atomic_store(&w.armed, 1);
    ds_status st = ds_report_run(study, dir, &opt, &err);
    wait_for_watcher(); /* interrupted: the watcher is cleaning up and ends the process */
    unlock_output(&w);
    if (b.shown) {
        fprintf(stderr, "\n");
    }
    int rc = 0;
    if (st != DS_OK) {
        rc = cli_error(&err, st == DS_EINVAL || st == DS_EPARSE || st == DS_ETOOBIG ? 2 : 1);
    } else {
        printf("dampspec: ran %s into %s (report.html, results.json)\n", study->source, dir);
    }
    for (size_t k = 0; rc != 2 && k < warnings.n; k++) {
        fprintf(stderr, "dampspec: warning: %s: %s\n", warnings.w[k].param, warnings.w[k].msg);
    }
    for (size_t k = 0; rc == 0 && k < later.n; k++) {
        fprintf(stderr, "dampspec: warning: %s\n", later.msg[k]);
    }
    ds_study_free(study);
    return rc;
}
