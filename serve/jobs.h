/* jobs.h: long runs of `dampspec serve` (a DoE, a long simulation) in worker threads, so they never
 * block other requests: POST /api/jobs starts one, GET /api/jobs/ID reports its progress, GET
 * /api/jobs/ID/result gives its answer (the CLI's --json bytes), DELETE /api/jobs/ID cancels or drops it.
 * Each job owns its request and its result; clients never share a job's memory.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_JOBS_H
#define DAMPSPEC_SERVE_JOBS_H

#include <jansson.h>

#include "api.h"

#define SERVE_MAX_JOBS 16    /* jobs kept (running or finished); the oldest finished one is dropped */
#define SERVE_MAX_RUNNING 2  /* jobs running at once; more are refused with 503 */

struct serve_jobs *serve_jobs_alloc(void);
/* Cancels every running job, waits for the workers to stop (they finish their current library call),
 * frees every result. NULL does nothing. */
void serve_jobs_free(struct serve_jobs *j);

/* /api/jobs requests (req: the POST body, NULL otherwise). */
void serve_jobs_api(serve_state *s, const char *method, const char *path, const json_t *req, serve_reply *out);

#endif
