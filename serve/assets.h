/* assets.h: the page's files (HTML, JS, CSS, uPlot from npm) embedded in the binary at build time by
 * serve/embed.cmake; the list ends with an entry whose url is NULL.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_ASSETS_H
#define DAMPSPEC_SERVE_ASSETS_H

#include <stddef.h>

typedef struct serve_asset {
    const char *url;            /* "/", "/app.js", ... */
    const char *mime;           /* Content-Type */
    const unsigned char *data;  /* the file's bytes (NUL after the last) */
    size_t size;                /* bytes */
} serve_asset;

extern const serve_asset serve_assets[];

#endif
