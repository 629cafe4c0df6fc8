/* http.c: libmicrohttpd glue of `dampspec serve` (http.h): collects each request's body (refused past
 * SERVE_MAX_BODY with a 400 naming the limit), routes GET of the page's files to the embedded assets and
 * /api/ to serve_api, and sends every answer with no-store caching and no outside references.
 * SPDX-License-Identifier: MIT */
#define _DEFAULT_SOURCE
#include "http.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#include <microhttpd.h>

#include "assets.h"
#include "request.h"

#define SERVE_CONNECTIONS 64  /* connections at once */
#define SERVE_TIMEOUT_S 60    /* idle connection timeout [s] */

typedef struct conn {
    char *buf;
    size_t len, cap;
    int too_big;
} conn;

static enum MHD_Result send_reply(struct MHD_Connection *c, serve_reply *r)
{
    struct MHD_Response *resp =
        MHD_create_response_from_buffer(r->len, r->body ? r->body : (char *)"", r->body ? MHD_RESPMEM_MUST_FREE
                                                                                        : MHD_RESPMEM_PERSISTENT);
    if (resp == NULL) {
        free(r->body);
        return MHD_NO;
    }
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_TYPE, r->type ? r->type : "application/json");
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store");
    MHD_add_response_header(resp, "X-Content-Type-Options", "nosniff");
    /* The page may load only what this server serves. */
    MHD_add_response_header(resp, "Content-Security-Policy",
                            "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'");
    enum MHD_Result ret = MHD_queue_response(c, r->status, resp);
    MHD_destroy_response(resp);
    return ret;
}

static enum MHD_Result send_asset(struct MHD_Connection *c, const serve_asset *a)
{
    struct MHD_Response *resp =
        MHD_create_response_from_buffer(a->size, (void *)a->data, MHD_RESPMEM_PERSISTENT);
    if (resp == NULL) {
        return MHD_NO;
    }
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CONTENT_TYPE, a->mime);
    MHD_add_response_header(resp, MHD_HTTP_HEADER_CACHE_CONTROL, "no-cache");
    MHD_add_response_header(resp, "Content-Security-Policy",
                            "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'");
    enum MHD_Result ret = MHD_queue_response(c, MHD_HTTP_OK, resp);
    MHD_destroy_response(resp);
    return ret;
}

static enum MHD_Result handle(void *cls, struct MHD_Connection *c, const char *url, const char *method,
                              const char *version, const char *upload_data, size_t *upload_size, void **con_cls)
{
    serve_state *s = cls;
    conn *k = *con_cls;
    if (k == NULL) {
        k = calloc(1, sizeof *k);
        if (k == NULL) {
            return MHD_NO;
        }
        *con_cls = k;
        const char *cl = MHD_lookup_connection_value(c, MHD_HEADER_KIND, MHD_HTTP_HEADER_CONTENT_LENGTH);
        if (cl != NULL && strtoull(cl, NULL, 10) > SERVE_MAX_BODY) {
            k->too_big = 1;
        }
        return MHD_YES;
    }
    if (*upload_size > 0) {
        if (!k->too_big && k->len + *upload_size > SERVE_MAX_BODY) {
            k->too_big = 1;
        }
        if (!k->too_big) {
            if (k->len + *upload_size + 1 > k->cap) {
                size_t cap = k->cap ? k->cap : 4096;
                while (cap < k->len + *upload_size + 1) {
                    cap *= 2;
                }
                char *b = realloc(k->buf, cap);
                if (b == NULL) {
                    return MHD_NO;
                }
                k->buf = b;
                k->cap = cap;
            }
            memcpy(k->buf + k->len, upload_data, *upload_size);
            k->len += *upload_size;
            k->buf[k->len] = '\0';
        }
        *upload_size = 0;
        return MHD_YES;
    }
    serve_reply r;
    memset(&r, 0, sizeof r);
    if (k->too_big) {
        char msg[120];
        snprintf(msg, sizeof msg, "request body over %u bytes (1 MiB): refused", SERVE_MAX_BODY);
        serve_reply_error(&r, 400, "body", msg);
        return send_reply(c, &r);
    }
    if (strncmp(url, "/api/", 5) == 0) {
        serve_api(s, method, url, k->buf, k->len, &r);
        return send_reply(c, &r);
    }
    if (strcmp(method, "GET") == 0 || strcmp(method, "HEAD") == 0) {
        for (const serve_asset *a = serve_assets; a->url != NULL; a++) {
            if (strcmp(url, a->url) == 0 || (strcmp(url, "/index.html") == 0 && strcmp(a->url, "/") == 0)) {
                return send_asset(c, a);
            }
        }
    }
    serve_reply_error(&r, 404, NULL, "not found");
    return send_reply(c, &r);
}

static void completed(void *cls, struct MHD_Connection *c, void **con_cls, enum MHD_RequestTerminationCode toe)
{
    conn *k = *con_cls;
    if (k != NULL) {
        free(k->buf);
        free(k);
        *con_cls = NULL;
    }
}

struct MHD_Daemon *serve_http_start(serve_state *s, const struct sockaddr_in *addr, unsigned *port, char *msg,
                                    size_t len)
{
    struct MHD_Daemon *d = MHD_start_daemon(
        MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_ERROR_LOG, ntohs(addr->sin_port),
        NULL, NULL, handle, s, MHD_OPTION_SOCK_ADDR, (const struct sockaddr *)addr, MHD_OPTION_CONNECTION_LIMIT,
        (unsigned)SERVE_CONNECTIONS, MHD_OPTION_CONNECTION_TIMEOUT, (unsigned)SERVE_TIMEOUT_S,
        MHD_OPTION_NOTIFY_COMPLETED, completed, NULL, MHD_OPTION_END);
    if (d == NULL) {
        snprintf(msg, len, "cannot listen on that address and port (in use, or not an address of this machine)");
        return NULL;
    }
    const union MHD_DaemonInfo *info = MHD_get_daemon_info(d, MHD_DAEMON_INFO_BIND_PORT);
    *port = info != NULL ? info->port : ntohs(addr->sin_port);
    return d;
}

void serve_http_stop(struct MHD_Daemon *d)
{
    if (d != NULL) {
        MHD_stop_daemon(d);
    }
}
