/* cmd_run.c: `dampspec run [STUDY.yaml] [-o DIR]`: run a study file (no file: the built-in thesis study)
 * into an output folder with results.json, report.html, CSV and plots; a progress bar on stderr when it
 * is a terminal and the run takes longer than a second (--quiet turns it off).
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <dampspec/report.h>
#include <dampspec/study.h>

#include "args.h"
#include "commands.h"

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec run [STUDY.yaml] [-o DIR] [--quiet] [--threads N]\n\n"
                 "Runs every analysis a study file names and writes DIR (default: the study's output.folder,\n"
                 "else dampspec-out): results.json, report.html (self-contained), CSV and PNG/SVG plots.\n"
                 "Without STUDY.yaml it runs the built-in default study: the thesis workflow on its reference\n"
                 "quarter car (modes, frequency response, linear vs asymmetric vs asymmetric-knee step, the\n"
                 "2^3 sweep DoE, matching for 0.7-1.3 x sprung mass). `dampspec init` writes it as a file.\n"
                 "The folder is written under a temporary name and renamed at the end, so a failed run leaves\n"
                 "nothing half-written; an existing DIR is replaced only if it holds a results.json.\n\n"
                 "  -o, --output DIR  output folder\n"
                 "  --quiet           no progress bar\n"
                 "  --threads N       DoE worker threads (default: every core)\n"
                 "exit status: 0 ok, 1 run failed, 2 bad study file or arguments\n");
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
    const char *why = stat(parent, &sb) != 0          ? "its parent folder does not exist"
                      : !S_ISDIR(sb.st_mode)          ? "its parent is not a folder"
                                                      : "nothing can be created in its parent folder";
    fprintf(stderr, "dampspec: error: output folder '%s' cannot be created: %s ('%s': %s); choose another with -o\n",
            name, why, parent, strerror(e));
    return 2;
}

int cmd_run(int argc, char **argv)
{
    const char *file = NULL, *out = NULL;
    int quiet = 0;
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
    bar b = {{0, 0}, 0, -1};
    clock_gettime(CLOCK_MONOTONIC, &b.start);
    ds_report_options opt;
    ds_report_options_default(&opt);
    opt.threads = (unsigned)threads;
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
    ds_status st = ds_report_run(study, dir, &opt, &err);
    if (b.shown) {
        fprintf(stderr, "\n");
    }
    int rc = 0;
    if (st != DS_OK) {
        rc = cli_error(&err, st == DS_EINVAL || st == DS_EPARSE ? 2 : 1);
    } else {
        printf("dampspec: ran %s into %s (report.html, results.json)\n", study->source, dir);
    }
    ds_study_free(study);
    return rc;
}
