/* design.h: `dampspec serve`'s design endpoint: the request's car, base damper and one road input with
 * the design's own keys (free, target, minimize | maximize | pareto, points, seed, budget, threads),
 * read with the library's parsers and run with ds_design_run; the answer is ds_design_json, what
 * `dampspec design --json` prints for the same flags.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_DESIGN_H
#define DAMPSPEC_SERVE_DESIGN_H

#include <jansson.h>

#include "api.h"

#define SERVE_DESIGN_MAX_BUDGET 5000 /* search evaluations of one design (each is an exact simulation) */

/* Read the request into a problem without running it: 0, or -1 after a 400 reply in *out. */
int serve_design_check(serve_state *s, const json_t *req, serve_reply *out);
/* POST /api/design. */
void serve_api_design(serve_state *s, const json_t *req, serve_reply *out);
/* A design job: the same, watched (progress: evaluations of the budget; cancel between evaluations). */
void serve_design_run(serve_state *s, const json_t *req, const serve_watch *w, serve_reply *out);
/* POST /api/doe (doe.c): = dampspec doe --json (keys factor, response, center, threads). */
void serve_api_doe(serve_state *s, const json_t *req, serve_reply *out);
/* A DoE job: check reads it without running (0, or -1 after a 400 reply); run is the endpoint, watched
 * (progress: runs done; cancel between runs). */
int serve_doe_check(serve_state *s, const json_t *req, serve_reply *out);
void serve_doe_run(serve_state *s, const json_t *req, const serve_watch *w, serve_reply *out);

#endif
