/* strbuf_impl.h: a growable text buffer for the io layer's writers (JSON text, the HTML report). Private to
 * src/io: never installed. A failed allocation sets `failed` and makes every later call a no-op, so a writer
 * checks once at the end.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_STRBUF_IMPL_H
#define DAMPSPEC_STRBUF_IMPL_H

#include <stddef.h>

typedef struct ds_strbuf {
    char *s;      /* NUL-terminated text, owned (free it), NULL until the first write */
    size_t len;   /* bytes written */
    size_t cap;   /* bytes allocated */
    int failed;   /* 1 after a failed allocation */
} ds_strbuf;

void ds_strbuf_put(ds_strbuf *b, const char *text, size_t n);
void ds_strbuf_puts(ds_strbuf *b, const char *text);
void ds_strbuf_printf(ds_strbuf *b, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#endif
