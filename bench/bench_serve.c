/* bench_serve.c: latency of `dampspec serve` (issue 14), medians of repeated requests, each with a new
 * rebound low-speed slope as a slider move sends it. Server time: serve_api called directly (request
 * parsing, the library call, the JSON answer). Round trip: the same requests over HTTP on 127.0.0.1 to
 * the server started in this process, one connection each. Bars: a slider move to updated linear and
 * quasi-linear plots (modes, frf 300 points, F-v curve, quasi-linear frf 300 points) under 50 ms; an exact
 * 5 s step (metrics and the recorded channels) under 100 ms of server time.
 * SPDX-License-Identifier: MIT */
#define _DEFAULT_SOURCE
#include <arpa/inet.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "api.h"
#include "bench_timer.h"
#include "http.h"
#include "jobs.h"

#define REPEATS 21

/* CPU time of the calling thread [s]: the server's own work, whatever else the machine runs. */
static double thread_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct req {
    const char *path;
    const char *extra; /* fields after the damper */
} req;

static const req plots[] = {
    {"/api/modes", ""},
    {"/api/frf", ",\"fmin\":0.1,\"fmax\":30,\"points\":300"},
    {"/api/curve", ",\"vmax\":0.6,\"points\":241"},
    {"/api/equiv", ",\"velocity\":0.3,\"fmin\":0.1,\"fmax\":30,\"points\":300"},
};
static const req step[] = {
    {"/api/simulate", ",\"step\":0.05,\"duration\":5"},
    {"/api/channels", ",\"step\":0.05,\"duration\":5,\"channels\":[\"time\",\"body_displacement\",\"body_acceleration\"]"},
};

static void body_of(char *buf, size_t len, int k, const req *r)
{
    snprintf(buf, len, "{\"rebound\":\"%d,1268.17,0.1\",\"compression\":\"1690.9,1268.17,0.1\"%s}", 2000 + 37 * k,
             r->extra);
}

/* One POST over a fresh loopback connection: the seconds until the whole answer is read, -1 on failure. */
static double http_post(unsigned port, const char *path, const char *body)
{
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((unsigned short)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    double t0 = bench_now();
    if (fd < 0 || connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        if (fd >= 0) {
            close(fd);
        }
        return -1.0;
    }
    char head[512];
    int n = snprintf(head, sizeof head,
                     "POST %s HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: %zu\r\nConnection: close\r\n\r\n", path,
                     strlen(body));
    if (write(fd, head, (size_t)n) != n || write(fd, body, strlen(body)) != (ssize_t)strlen(body)) {
        close(fd);
        return -1.0;
    }
    char buf[65536];
    ssize_t got;
    size_t total = 0;
    int ok = 0;
    while ((got = read(fd, buf, sizeof buf)) > 0) {
        if (total == 0 && got > 12 && strncmp(buf + 9, "200", 3) == 0) {
            ok = 1;
        }
        total += (size_t)got;
    }
    close(fd);
    double t = bench_now() - t0;
    return ok ? t : -1.0;
}

/* Median over REPEATS of the summed wall time of the requests r[0..n), in process or over HTTP (port != 0);
 * in process also the median CPU time (*cpu_out). */
static double measure(serve_state *s, unsigned port, const req r[], size_t n, size_t *bytes, double *cpu_out)
{
    double t[REPEATS], c[REPEATS];
    for (int k = 0; k < REPEATS; k++) {
        double sum = 0.0, csum = 0.0;
        for (size_t i = 0; i < n; i++) {
            char body[512];
            body_of(body, sizeof body, k, &r[i]);
            if (port != 0) {
                double dt = http_post(port, r[i].path, body);
                if (dt < 0.0) {
                    fprintf(stderr, "bench_serve: %s failed over HTTP\n", r[i].path);
                    exit(1);
                }
                sum += dt;
            } else {
                serve_reply out;
                double t0 = bench_now(), c0 = thread_cpu();
                serve_api(s, "POST", r[i].path, body, strlen(body), &out);
                sum += bench_now() - t0;
                csum += thread_cpu() - c0;
                if (out.status != 200) {
                    fprintf(stderr, "bench_serve: %s: %s\n", r[i].path, out.body ? out.body : "?");
                    exit(1);
                }
                if (bytes != NULL && k == 0) {
                    *bytes += out.len;
                }
                free(out.body);
            }
        }
        t[k] = sum;
        c[k] = csum;
    }
    if (cpu_out != NULL) {
        *cpu_out = bench_median(c, REPEATS);
    }
    return bench_median(t, REPEATS);
}

int main(void)
{
    gsl_set_error_handler_off();
    serve_state *s = calloc(1, sizeof *s);
    ds_error err;
    ds_error_clear(&err);
    s->study = ds_study_default(&err);
    snprintf(s->temp_dir, sizeof s->temp_dir, "/tmp/dampspec-bench-serve-XXXXXX");
    if (s->study == NULL || mkdtemp(s->temp_dir) == NULL) {
        fprintf(stderr, "bench_serve: cannot set up the server state\n");
        return 1;
    }
    pthread_mutex_init(&s->lock, NULL);
    s->jobs = serve_jobs_alloc();

    size_t plot_bytes = 0, step_bytes = 0;
    double plots_cpu = 0.0, step_cpu = 0.0;
    const double plots_server = measure(s, 0, plots, 4, &plot_bytes, &plots_cpu);
    const double step_server = measure(s, 0, step, 2, &step_bytes, &step_cpu);

    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    unsigned port = 0;
    char msg[200];
    struct MHD_Daemon *d = serve_http_start(s, &a, &port, msg, sizeof msg);
    if (d == NULL) {
        fprintf(stderr, "bench_serve: %s\n", msg);
        return 1;
    }
    const double plots_http = measure(s, port, plots, 4, NULL, NULL);
    const double step_http = measure(s, port, step, 2, NULL, NULL);
    serve_http_stop(d);

    printf("dampspec serve latency, medians of %d requests each (a new rebound LS slope every time):\n", REPEATS);
    printf("  %-56s %11s %11s %9s %6s\n", "", "server CPU", "server wall", "HTTP wall", "bar");
    printf("  %-56s %8.1f ms %8.1f ms %6.1f ms %3.0f ms  (%zu kB of JSON)\n",
           "slider move -> linear + quasi-linear plots (4 requests)", 1e3 * plots_cpu, 1e3 * plots_server,
           1e3 * plots_http, 50.0, plot_bytes / 1000);
    printf("  %-56s %8.1f ms %8.1f ms %6.1f ms %3.0f ms  (%zu kB of JSON)\n",
           "exact 5 s step: metrics + channels (2 requests)", 1e3 * step_cpu, 1e3 * step_server, 1e3 * step_http,
           100.0, step_bytes / 1000);
    double load[1] = {0.0};
    if (getloadavg(load, 1) == 1) {
        printf("  (machine load average %.1f on %ld cores while measuring: wall times include the wait for a core)\n",
               load[0], sysconf(_SC_NPROCESSORS_ONLN));
    }

    serve_jobs_free(s->jobs);
    rmdir(s->temp_dir);
    pthread_mutex_destroy(&s->lock);
    ds_study_free(s->study);
    free(s);
    return 0;
}
