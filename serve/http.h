/* http.h: the HTTP side of `dampspec serve` on GNU libmicrohttpd: one thread per connection (so a long
 * request never blocks another), request bodies capped at SERVE_MAX_BODY, GET of the embedded page and
 * everything under /api/ handed to serve_api.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_HTTP_H
#define DAMPSPEC_SERVE_HTTP_H

#include <netinet/in.h>

#include "api.h"

struct MHD_Daemon;

/* Start serving s on addr (port 0: the system picks a free one). NULL with a message in msg on failure.
 * *port is the port bound. */
struct MHD_Daemon *serve_http_start(serve_state *s, const struct sockaddr_in *addr, unsigned *port, char *msg,
                                    size_t len);
void serve_http_stop(struct MHD_Daemon *d);

#endif
