/* text_input.c: size, line-length and NUL checks shared by every text input (include/dampspec/
 * text_input.h). The reader checks each chunk as it arrives, so an endless source (/dev/zero, a pipe
 * that never ends) costs at most one line limit of reading before it is refused.
 * SPDX-License-Identifier: MIT */
#include <dampspec/text_input.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define CHUNK ((size_t)64 * 1024)

/* Running state of the line check across chunks. */
typedef struct scan {
    size_t line;     /* 1-based number of the current line */
    size_t line_len; /* bytes of the current line so far */
} scan;

static ds_status scan_bytes(scan *sc, const char *p, size_t n, const char *name, ds_error *err)
{
    for (size_t i = 0; i < n; i++) {
        const char ch = p[i];
        if (ch == '\n') {
            sc->line++;
            sc->line_len = 0;
            continue;
        }
        if (ch == '\0') {
            return ds_error_set(err, DS_EPARSE, "line", (double)sc->line,
                                "%s:%zu: line contains a NUL byte: not a text file", name, sc->line);
        }
        if (++sc->line_len > DS_INPUT_LINE_MAX) {
            return ds_error_set(err, DS_EPARSE, "line", (double)sc->line,
                                "%s:%zu: line longer than %zu bytes (the limit for every text input)", name,
                                sc->line, DS_INPUT_LINE_MAX);
        }
    }
    return DS_OK;
}

static ds_status too_big(const char *name, const char *how, ds_error *err)
{
    return ds_error_set(err, DS_EINVAL, "size", (double)DS_INPUT_MAX_BYTES,
                        "%s: %s than %zu bytes (64 MiB, the limit for every text input)", name, how,
                        DS_INPUT_MAX_BYTES);
}

ds_status ds_text_check(const char *text, size_t len, const char *name, ds_error *err)
{
    if (name == NULL) {
        name = "input";
    }
    if (len > DS_INPUT_MAX_BYTES) {
        return too_big(name, "larger", err);
    }
    if (len > 0 && text == NULL) {
        return ds_error_set(err, DS_EINVAL, "text", NAN, "%s: text is NULL", name);
    }
    scan sc = {1, 0};
    return scan_bytes(&sc, text, len, name, err);
}

ds_status ds_text_read_file(const char *path, char **text, size_t *len, ds_error *err)
{
    if (text == NULL || len == NULL) {
        return ds_error_set(err, DS_EINVAL, "text", NAN, "text input: output pointers must not be NULL");
    }
    *text = NULL;
    *len = 0;
    if (path == NULL || path[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "input path is %s: must name a file",
                            path == NULL ? "NULL" : "empty");
    }
    errno = 0;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        const int e = errno;
        return ds_error_set(err, DS_EIO, "path", NAN, "cannot open '%s': %s", path, ds_strerror(e, (char[128]){0}, 128));
    }
    struct stat sb;
    if (fstat(fileno(fp), &sb) == 0) {
        if (S_ISDIR(sb.st_mode)) {
            fclose(fp);
            return ds_error_set(err, DS_EINVAL, "path", NAN, "'%s' is a folder: must be a text file", path);
        }
        if (S_ISREG(sb.st_mode) && (unsigned long long)sb.st_size > (unsigned long long)DS_INPUT_MAX_BYTES) {
            fclose(fp);
            return too_big(path, "larger", err);
        }
    }
    size_t cap = 0, n = 0;
    char *buf = NULL;
    ds_status st = DS_OK;
    scan sc = {1, 0};
    for (;;) {
        if (cap - n < CHUNK + 1) {
            size_t want = cap == 0 ? CHUNK + 1 : 2 * cap;
            if (want > DS_INPUT_MAX_BYTES + CHUNK + 1) {
                want = DS_INPUT_MAX_BYTES + CHUNK + 1;
            }
            char *b2 = realloc(buf, want);
            if (b2 == NULL) {
                st = ds_error_set(err, DS_ENOMEM, "path", NAN, "%s: out of memory reading %zu bytes", path, n);
                break;
            }
            buf = b2;
            cap = want;
        }
        size_t got = fread(buf + n, 1, CHUNK, fp);
        if (got == 0) {
            if (ferror(fp)) {
                const int e = errno;
                st = ds_error_set(err, DS_EIO, "path", NAN, "cannot read '%s': %s", path,
                                  e != 0 ? ds_strerror(e, (char[128]){0}, 128) : "read error");
            }
            break;
        }
        if ((st = scan_bytes(&sc, buf + n, got, path, err)) != DS_OK) {
            break;
        }
        n += got;
        if (n > DS_INPUT_MAX_BYTES) {
            st = too_big(path, "longer", err);
            break;
        }
    }
    fclose(fp);
    if (st != DS_OK) {
        free(buf);
        return st;
    }
    if (buf == NULL) {
        buf = malloc(1);
        if (buf == NULL) {
            return ds_error_set(err, DS_ENOMEM, "path", NAN, "%s: out of memory", path);
        }
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return DS_OK;
}
