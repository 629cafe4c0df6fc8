/* serve.c: the `dampspec serve [STUDY] [--port N] [--bind ADDR] [--open]` command: reads the study (the
 * built-in default without one), makes a scratch folder for uploaded tables, binds 127.0.0.1 unless told
 * otherwise, prints the URL and serves until SIGINT or SIGTERM, then stops every connection and job and
 * removes the scratch folder.
 * SPDX-License-Identifier: MIT */
#define _DEFAULT_SOURCE
#include "serve.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <dampspec/dampspec.h>

#include "api.h"
#include "http.h"
#include "jobs.h"

extern char **environ;

static void usage(FILE *out)
{
    fprintf(out,
            "usage: dampspec serve [STUDY] [--port N] [--bind ADDR] [--open]\n\n"
            "The interactive tool: a local web page to change the damper curve and see the car answer,\n"
            "with a JSON API whose answers are the CLI's --json output for the same flags (README).\n"
            "  STUDY        study file whose car, dampers and load cases the page starts from\n"
            "               (default: the built-in thesis study)\n"
            "  --port N     TCP port, 0 to 65535 (default 8080; 0 = any free port, printed)\n"
            "  --bind ADDR  IPv4 address to listen on (default 127.0.0.1, this machine only)\n"
            "  --open       open the page in the desktop's browser (xdg-open)\n"
            "Serves until interrupted (Ctrl-C, SIGTERM); files are read only from the study's folder and\n"
            "written only to a scratch folder that is removed on exit.\n");
}

unsigned serve_state_next_table(serve_state *s)
{
    pthread_mutex_lock(&s->lock);
    unsigned n = ++s->table_seq;
    pthread_mutex_unlock(&s->lock);
    return n;
}

static void remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (d != NULL) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
                continue;
            }
            char path[4400];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
        }
        closedir(d);
    }
    rmdir(dir);
}

/* Copy a study's dyno table into the scratch folder as NAME.csv (so the page can name it). */
static int copy_table(const char *from, const char *dir, const char *name)
{
    char path[4400];
    snprintf(path, sizeof path, "%s/%s.csv", dir, name);
    FILE *in = fopen(from, "rb");
    if (in == NULL) {
        return -1;
    }
    FILE *out = fopen(path, "wb");
    if (out == NULL) {
        fclose(in);
        return -1;
    }
    char buf[8192];
    size_t n;
    int rc = 0;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0) {
        if (fwrite(buf, 1, n, out) != n) {
            rc = -1;
            break;
        }
    }
    fclose(in);
    if (fclose(out) != 0) {
        rc = -1;
    }
    return rc;
}

static void open_browser(const char *url)
{
    char *args[] = {(char *)"xdg-open", (char *)url, NULL};
    pid_t pid;
    if (posix_spawnp(&pid, "xdg-open", NULL, NULL, args, environ) != 0) {
        fprintf(stderr, "dampspec: warning: --open: xdg-open is not available; open %s yourself\n", url);
    }
}

int serve_command(int argc, char **argv)
{
    const char *study_path = NULL, *bind_text = "127.0.0.1";
    long port = 8080;
    int open_page = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--open") == 0) {
            open_page = 1;
        } else if (strcmp(a, "--port") == 0 || strcmp(a, "--bind") == 0) {
            if (i + 1 >= argc) {
                fprintf(stderr, "dampspec: error: %s needs a value\n", a);
                return 2;
            }
            const char *v = argv[++i];
            if (a[2] == 'p') {
                char *end = NULL;
                errno = 0;
                port = strtol(v, &end, 10);
                if (errno != 0 || end == v || *end != '\0' || port < 0 || port > 65535) {
                    fprintf(stderr, "dampspec: error: --port = %s: must be a whole number from 0 to 65535\n", v);
                    return 2;
                }
            } else {
                bind_text = v;
            }
        } else if (a[0] == '-') {
            fprintf(stderr, "dampspec: error: unknown option '%s' for 'dampspec serve' (accepted: --port, --bind, "
                            "--open, --help)\n",
                    a);
            return 2;
        } else if (study_path == NULL) {
            study_path = a;
        } else {
            fprintf(stderr, "dampspec: error: dampspec serve takes one STUDY file, got '%s' and '%s'\n", study_path,
                    a);
            return 2;
        }
    }
    struct sockaddr_in addr;
    memset(&addr, 0, sizeof addr);
    addr.sin_family = AF_INET;
    addr.sin_port = htons((unsigned short)port);
    if (strcmp(bind_text, "localhost") == 0) {
        bind_text = "127.0.0.1";
    }
    if (inet_pton(AF_INET, bind_text, &addr.sin_addr) != 1) {
        fprintf(stderr, "dampspec: error: --bind = %s: must be an IPv4 address such as 127.0.0.1\n", bind_text);
        return 2;
    }

    serve_state *s = calloc(1, sizeof *s);
    if (s == NULL) {
        fprintf(stderr, "dampspec: error: out of memory\n");
        return 1;
    }
    ds_error err;
    ds_error_clear(&err);
    s->study = study_path ? ds_study_load(study_path, &err) : ds_study_default(&err);
    if (s->study == NULL) {
        fprintf(stderr, "dampspec: error: %s\n", err.msg);
        free(s);
        return err.code == DS_ENOMEM ? 1 : 2;
    }
    snprintf(s->study_dir, sizeof s->study_dir, ".");
    if (study_path != NULL && strrchr(study_path, '/') != NULL) {
        snprintf(s->study_dir, sizeof s->study_dir, "%.*s", (int)(strrchr(study_path, '/') - study_path),
                 study_path);
    }
    const char *tmp = getenv("TMPDIR");
    snprintf(s->temp_dir, sizeof s->temp_dir, "%s/dampspec-serve-XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
    if (mkdtemp(s->temp_dir) == NULL) {
        fprintf(stderr, "dampspec: error: cannot make a scratch folder %s: %s\n", s->temp_dir, strerror(errno));
        ds_study_free(s->study);
        free(s);
        return 1;
    }
    pthread_mutex_init(&s->lock, NULL);
    int rc = 0;
    for (size_t i = 0; i < s->study->n_dampers && rc == 0; i++) {
        if (s->study->dampers[i].table_path[0] != '\0') {
            char name[32];
            snprintf(name, sizeof name, "study%zu", i);
            if (copy_table(s->study->dampers[i].table_path, s->temp_dir, name) != 0) {
                fprintf(stderr, "dampspec: error: cannot copy the dyno table %s into the scratch folder\n",
                        s->study->dampers[i].table_path);
                rc = 1;
            }
        }
    }
    s->jobs = rc == 0 ? serve_jobs_alloc() : NULL;
    if (rc == 0 && s->jobs == NULL) {
        fprintf(stderr, "dampspec: error: out of memory\n");
        rc = 1;
    }

    /* Every thread the server starts inherits this mask, so only sigwait below sees the signals. */
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, NULL);
    signal(SIGPIPE, SIG_IGN);

    struct MHD_Daemon *d = NULL;
    unsigned bound = 0;
    if (rc == 0) {
        char msg[200];
        d = serve_http_start(s, &addr, &bound, msg, sizeof msg);
        if (d == NULL) {
            fprintf(stderr, "dampspec: error: --bind %s --port %ld: %s\n", bind_text, port, msg);
            rc = 1;
        }
    }
    if (rc == 0) {
        char url[96];
        snprintf(url, sizeof url, "http://%s:%u/", bind_text, bound);
        if (strcmp(bind_text, "127.0.0.1") != 0) {
            printf("dampspec serve: listening on %s, not only on this machine: anyone who can reach that address "
                   "can use the tool\n",
                   bind_text);
        }
        printf("dampspec serve: %s (study: %s; Ctrl-C stops)\n", url, s->study->source);
        fflush(stdout);
        if (open_page) {
            open_browser(url);
        }
        int sig = 0;
        sigwait(&set, &sig);
        printf("dampspec serve: stopping (%s)\n", sig == SIGINT ? "SIGINT" : "SIGTERM");
        fflush(stdout);
    }
    serve_http_stop(d);
    serve_jobs_free(s->jobs);
    remove_dir(s->temp_dir);
    pthread_mutex_destroy(&s->lock);
    ds_study_free(s->study);
    free(s);
    return rc;
}
