/* api.h: the JSON API of `dampspec serve`, one function per endpoint, each a library call on a request
 * read by request.h, answered with the io layer's serialisers: the body of POST /api/modes is byte for
 * byte what `dampspec modes --json` prints for the same flags (and so on for frf and simulate).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_API_H
#define DAMPSPEC_SERVE_API_H

#include <pthread.h>
#include <stddef.h>

#include <jansson.h>

#include <dampspec/dampspec.h>
#include <dampspec/json.h>

#define DS_SERVE_VERSION "0.1.0"

struct serve_jobs;

/* What the server holds for every request: the study it was started on and its scratch folder. */
typedef struct serve_state {
    ds_study *study;          /* the study (built-in default when none was given); owned */
    char study_dir[4096];     /* the study file's folder ("." for the default) */
    char temp_dir[4096];      /* scratch folder: uploaded dyno tables; removed on exit */
    pthread_mutex_t lock;     /* guards table_seq */
    unsigned table_seq;       /* uploaded tables so far (names t1, t2, ...) */
    struct serve_jobs *jobs;  /* long runs (jobs.h); owned */
} serve_state;

/* The next uploaded table's number (1, 2, ...), thread-safe. */
unsigned serve_state_next_table(serve_state *s);

/* An answer: HTTP status, content type and a malloc'd body (free with free()). */
typedef struct serve_reply {
    unsigned status;
    const char *type;
    char *body;
    size_t len;
} serve_reply;

/* Answer method + path with the request body (len bytes, may be NULL for GET). Always fills *out
 * (a JSON {"error", "field"} with 400 for a bad request, 404 / 405 for an unknown path or method,
 * 500 when the library fails). */
void serve_api(serve_state *s, const char *method, const char *path, const char *body, size_t len,
               serve_reply *out);

/* Jobs (jobs.h): the endpoints that may run as a job ("simulate", "frf", "modes", "doe" where built).
 * check reads the request without running it: 0, or -1 after a 400 / 404 reply in *out. run answers it
 * like the endpoint, calling w->progress(w->user, done, total) as it goes and stopping early when
 * w->cancel says so (w may be NULL). */
typedef void (*serve_progress_fn)(void *user, size_t done, size_t total);
/* A job's watch, handed to the library's long calls (the DoE's batch, the design search): progress as
 * they go, and cancel(user), non-zero once the job was cancelled, which stops them between runs. */
typedef struct serve_watch {
    serve_progress_fn progress; /* may be NULL */
    int (*cancel)(void *user);  /* may be NULL */
    void *user;
} serve_watch;
int serve_api_job_check(serve_state *s, const char *kind, const json_t *req, serve_reply *out);
void serve_api_job_run(serve_state *s, const char *kind, const json_t *req, const serve_watch *w, serve_reply *out);

/* A JSON error reply {"error": msg, "field": param}. */
void serve_reply_error(serve_reply *out, unsigned status, const char *field, const char *msg);

#endif
