/* jobs.c: the job table of `dampspec serve` (jobs.h). A job is a request copied out of its client's
 * connection and answered in its own detached worker thread; the table is guarded by one mutex, and a
 * job's memory is touched by its worker only until it finishes and by the table afterwards. Cancelling a
 * running job marks it: a DoE or a design asks the mark before each run and stops (DS_ECANCELLED), any
 * other job's one library call finishes; the answer is then dropped and nothing of it is kept but the
 * job's status (state cancelled, stopped, the runs it did), until it is dropped or its slot is needed.
 * SPDX-License-Identifier: MIT */
#include "jobs.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum job_state { JOB_FREE, JOB_RUNNING, JOB_DONE, JOB_FAILED, JOB_CANCELLED };

static const char *const state_names[] = {"free", "running", "done", "failed", "cancelled"};

typedef struct job {
    enum job_state state;
    unsigned id;
    unsigned seq;        /* start order, to drop the oldest finished job */
    char kind[16];
    json_t *req;         /* owned copy of the request */
    size_t done, total;  /* progress */
    int stopped;         /* cancelled: its worker has ended */
    serve_reply result;  /* when finished */
} job;

struct serve_jobs {
    pthread_mutex_t lock;
    pthread_cond_t idle;     /* signalled when a worker ends */
    job jobs[SERVE_MAX_JOBS];
    unsigned next_id;
    unsigned running;        /* workers alive */
    serve_state *state;
};

typedef struct worker_arg {
    struct serve_jobs *j;
    size_t slot;
    unsigned id;
} worker_arg;

struct serve_jobs *serve_jobs_alloc(void)
{
    struct serve_jobs *j = calloc(1, sizeof *j);
    if (j == NULL) {
        return NULL;
    }
    if (pthread_mutex_init(&j->lock, NULL) != 0) {
        free(j);
        return NULL;
    }
    if (pthread_cond_init(&j->idle, NULL) != 0) {
        pthread_mutex_destroy(&j->lock);
        free(j);
        return NULL;
    }
    j->next_id = 1;
    return j;
}

static void clear(job *b)
{
    json_decref(b->req);
    free(b->result.body);
    memset(b, 0, sizeof *b);
}

void serve_jobs_free(struct serve_jobs *j)
{
    if (j == NULL) {
        return;
    }
    pthread_mutex_lock(&j->lock);
    for (size_t i = 0; i < SERVE_MAX_JOBS; i++) {
        if (j->jobs[i].state == JOB_RUNNING) {
            j->jobs[i].state = JOB_CANCELLED;
        }
    }
    while (j->running > 0) {
        pthread_cond_wait(&j->idle, &j->lock);
    }
    for (size_t i = 0; i < SERVE_MAX_JOBS; i++) {
        clear(&j->jobs[i]);
    }
    pthread_mutex_unlock(&j->lock);
    pthread_cond_destroy(&j->idle);
    pthread_mutex_destroy(&j->lock);
    free(j);
}

static void progress(void *user, size_t done, size_t total)
{
    worker_arg *a = user;
    pthread_mutex_lock(&a->j->lock);
    job *b = &a->j->jobs[a->slot];
    if (b->id == a->id && (b->state == JOB_RUNNING || b->state == JOB_CANCELLED)) {
        b->done = done; /* a cancelled job counts on: its status shows where it stopped */
        b->total = total;
    }
    pthread_mutex_unlock(&a->j->lock);
}

/* The watch's cancel question: 1 once the job was cancelled (or dropped). */
static int cancelled(void *user)
{
    worker_arg *a = user;
    pthread_mutex_lock(&a->j->lock);
    const job *b = &a->j->jobs[a->slot];
    const int stop = b->id != a->id || b->state != JOB_RUNNING;
    pthread_mutex_unlock(&a->j->lock);
    return stop;
}

static void *worker(void *arg)
{
    worker_arg *a = arg;
    struct serve_jobs *j = a->j;
    pthread_mutex_lock(&j->lock);
    job *b = &j->jobs[a->slot];
    char kind[16];
    snprintf(kind, sizeof kind, "%s", b->kind);
    json_t *req = b->req; /* the job's own; the table frees it only after this worker ends */
    json_incref(req);
    pthread_mutex_unlock(&j->lock);

    serve_reply r;
    const serve_watch w = {progress, cancelled, a};
    serve_api_job_run(j->state, kind, req, &w, &r);
    json_decref(req);

    pthread_mutex_lock(&j->lock);
    if (b->id == a->id && b->state == JOB_RUNNING) {
        b->result = r;
        b->state = r.status == 200 ? JOB_DONE : JOB_FAILED;
    } else {
        free(r.body); /* cancelled: nothing of it is kept but its status */
        if (b->id == a->id) {
            json_decref(b->req);
            b->req = NULL;
            b->stopped = 1;
        }
    }
    j->running--;
    pthread_cond_broadcast(&j->idle);
    pthread_mutex_unlock(&j->lock);
    free(a);
    return NULL;
}

static json_t *status_json(const job *b)
{
    json_t *o = json_object();
    json_object_set_new(o, "id", json_integer(b->id));
    json_object_set_new(o, "kind", json_string(b->kind));
    json_object_set_new(o, "state", json_string(state_names[b->state]));
    json_object_set_new(o, "done", json_integer((json_int_t)b->done));
    json_object_set_new(o, "total", json_integer((json_int_t)b->total));
    if (b->state == JOB_CANCELLED) {
        json_object_set_new(o, "stopped", json_boolean(b->stopped));
    }
    if (b->state == JOB_FAILED && b->result.body != NULL) {
        json_t *e = json_loads(b->result.body, 0, NULL);
        if (e != NULL) {
            json_object_set(o, "error", json_object_get(e, "error"));
            json_object_set(o, "field", json_object_get(e, "field"));
            json_decref(e);
        }
    }
    return o;
}

static void reply_take(serve_reply *out, json_t *o, unsigned status)
{
    out->status = status;
    out->type = "application/json";
    out->body = ds_json_dumps(o, 2);
    out->len = out->body ? strlen(out->body) : 0;
    json_decref(o);
    if (out->body == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
    }
}

static void start(struct serve_jobs *j, serve_state *s, const json_t *req, serve_reply *out)
{
    const json_t *kind = json_object_get(req, "kind");
    const json_t *body = json_object_get(req, "request");
    const char *key;
    const json_t *v;
    json_object_foreach((json_t *)req, key, v)
    {
        if (strcmp(key, "kind") != 0 && strcmp(key, "request") != 0) {
            char msg[160];
            snprintf(msg, sizeof msg, "unknown field '%.60s' (accepted: kind, request)", key);
            serve_reply_error(out, 400, key, msg);
            return;
        }
    }
    if (!json_is_string(kind) || json_string_length(kind) >= 16) {
        serve_reply_error(out, 400, "kind", "kind: must be the endpoint to run (modes, frf, simulate)");
        return;
    }
    if (body == NULL) {
        body = json_object();
    } else {
        json_incref((json_t *)body);
    }
    if (!json_is_object(body)) {
        json_decref((json_t *)body);
        serve_reply_error(out, 400, "request", "request: must be the endpoint's JSON object");
        return;
    }
    if (serve_api_job_check(s, json_string_value(kind), body, out) != 0) {
        json_decref((json_t *)body);
        return;
    }
    json_t *copy = json_deep_copy(body);
    json_decref((json_t *)body);
    worker_arg *a = malloc(sizeof *a);
    if (copy == NULL || a == NULL) {
        json_decref(copy);
        free(a);
        serve_reply_error(out, 500, NULL, "out of memory");
        return;
    }
    pthread_mutex_lock(&j->lock);
    if (j->running >= SERVE_MAX_RUNNING) {
        pthread_mutex_unlock(&j->lock);
        json_decref(copy);
        free(a);
        serve_reply_error(out, 503, NULL, "busy: 2 jobs are running; try again when one has finished");
        return;
    }
    size_t slot = SERVE_MAX_JOBS, oldest = SERVE_MAX_JOBS;
    for (size_t i = 0; i < SERVE_MAX_JOBS; i++) {
        if (j->jobs[i].state == JOB_FREE) {
            slot = i;
            break;
        }
        if (j->jobs[i].state != JOB_RUNNING && (oldest == SERVE_MAX_JOBS || j->jobs[i].seq < j->jobs[oldest].seq)) {
            oldest = i;
        }
    }
    if (slot == SERVE_MAX_JOBS) {
        slot = oldest;
        clear(&j->jobs[slot]);
    }
    job *b = &j->jobs[slot];
    b->state = JOB_RUNNING;
    b->id = j->next_id++;
    b->seq = b->id;
    snprintf(b->kind, sizeof b->kind, "%s", json_string_value(kind));
    b->req = copy;
    b->total = 1;
    a->j = j;
    a->slot = slot;
    a->id = b->id;
    j->state = s;
    pthread_attr_t attr;
    pthread_t th;
    pthread_attr_init(&attr);
    pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
    if (pthread_create(&th, &attr, worker, a) != 0) {
        pthread_attr_destroy(&attr);
        clear(b);
        pthread_mutex_unlock(&j->lock);
        free(a);
        serve_reply_error(out, 503, NULL, "cannot start a worker thread");
        return;
    }
    pthread_attr_destroy(&attr);
    j->running++;
    json_t *o = status_json(b);
    pthread_mutex_unlock(&j->lock);
    reply_take(out, o, 202);
}

/* The slot of job id, or SERVE_MAX_JOBS; lock held. */
static size_t find(struct serve_jobs *j, unsigned id)
{
    for (size_t i = 0; i < SERVE_MAX_JOBS; i++) {
        if (j->jobs[i].state != JOB_FREE && j->jobs[i].id == id) {
            return i;
        }
    }
    return SERVE_MAX_JOBS;
}

void serve_jobs_api(serve_state *s, const char *method, const char *path, const json_t *req, serve_reply *out)
{
    struct serve_jobs *j = s->jobs;
    if (strcmp(path, "/api/jobs") == 0) {
        if (strcmp(method, "POST") != 0) {
            serve_reply_error(out, 405, NULL, "POST only");
            return;
        }
        start(j, s, req, out);
        return;
    }
    unsigned id = 0;
    char tail[16] = "";
    int n = sscanf(path, "/api/jobs/%9u%15s", &id, tail);
    if (n < 1 || (n == 2 && strcmp(tail, "/result") != 0) || id == 0) {
        serve_reply_error(out, 404, NULL, "no such endpoint: /api/jobs/ID or /api/jobs/ID/result");
        return;
    }
    const int want_result = n == 2;
    pthread_mutex_lock(&j->lock);
    size_t slot = find(j, id);
    if (slot == SERVE_MAX_JOBS) {
        pthread_mutex_unlock(&j->lock);
        serve_reply_error(out, 404, "id", "no such job (finished jobs are kept until dropped or replaced)");
        return;
    }
    job *b = &j->jobs[slot];
    if (strcmp(method, "DELETE") == 0 && !want_result) {
        json_t *o = status_json(b);
        if (b->state == JOB_RUNNING) {
            b->state = JOB_CANCELLED; /* the library call stops; the worker drops its answer */
        } else {
            clear(b);
        }
        json_object_set_new(o, "state", json_string("cancelled"));
        pthread_mutex_unlock(&j->lock);
        reply_take(out, o, 200);
        return;
    }
    if (strcmp(method, "GET") != 0) {
        pthread_mutex_unlock(&j->lock);
        serve_reply_error(out, 405, NULL, "GET or DELETE");
        return;
    }
    if (!want_result) {
        json_t *o = status_json(b);
        pthread_mutex_unlock(&j->lock);
        reply_take(out, o, 200);
        return;
    }
    if (b->state != JOB_DONE && b->state != JOB_FAILED) {
        pthread_mutex_unlock(&j->lock);
        serve_reply_error(out, 409, "id", "the job has not finished");
        return;
    }
    out->status = b->result.status;
    out->type = b->result.type;
    out->len = b->result.len;
    out->body = malloc(b->result.len + 1);
    if (out->body != NULL) {
        memcpy(out->body, b->result.body, b->result.len + 1);
    }
    pthread_mutex_unlock(&j->lock);
    if (out->body == NULL) {
        serve_reply_error(out, 500, NULL, "out of memory");
    }
}
