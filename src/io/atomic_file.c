/* atomic_file.c: all-or-nothing file output (include/dampspec/atomic_file.h): write "<path>.tmp", check
 * every write and the close, rename() over path; remove the temporary file on any failure. rename() within
 * one directory is atomic on POSIX, so readers never see a half-written output (DESIGN 6). No fsync: the
 * guarantee is against our own failures and crashes of this process, not against power loss.
 * SPDX-License-Identifier: MIT */
#include <dampspec/atomic_file.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The system's text for errno e (XSI strerror_r: thread-safe, no allocation). */
static const char *reason(int e, char *buf, size_t size)
{
    if (strerror_r(e, buf, size) != 0) {
        snprintf(buf, size, "error %d", e);
    }
    return buf;
}

static void release(ds_atomic_file *af)
{
    free(af->path);
    free(af->tmp_path);
    memset(af, 0, sizeof *af);
}

ds_status ds_atomic_open(const char *path, ds_atomic_file *af, ds_error *err)
{
    if (af == NULL) {
        return ds_error_set(err, DS_EINVAL, "af", NAN, "atomic file: af is NULL: must point to storage");
    }
    memset(af, 0, sizeof *af);
    if (path == NULL || path[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "output path is %s: must name a file",
                            path == NULL ? "NULL" : "empty");
    }
    const size_t len = strlen(path);
    char *p = malloc(len + 1);
    char *tmp = malloc(len + sizeof ".tmp");
    if (p == NULL || tmp == NULL) {
        free(p);
        free(tmp);
        return ds_error_set(err, DS_ENOMEM, "path", NAN, "out of memory for the output path '%s'", path);
    }
    memcpy(p, path, len + 1);
    memcpy(tmp, path, len);
    memcpy(tmp + len, ".tmp", sizeof ".tmp");
    errno = 0;
    FILE *fp = fopen(tmp, "w");
    if (fp == NULL) {
        char why[128];
        const int e = errno;
        ds_status st = ds_error_set(err, DS_EIO, "path", NAN, "cannot create '%s': %s", tmp, reason(e, why, sizeof why));
        free(p);
        free(tmp);
        return st;
    }
    af->fp = fp;
    af->path = p;
    af->tmp_path = tmp;
    return DS_OK;
}

ds_status ds_atomic_commit(ds_atomic_file *af, ds_error *err)
{
    if (af == NULL || af->fp == NULL) {
        if (af != NULL) {
            release(af);
        }
        return ds_error_set(err, DS_EINVAL, "af", NAN, "atomic file is not open: call ds_atomic_open first");
    }
    char why[128];
    ds_status st = DS_OK;
    /* A failed write sets the stream's error flag (the buffered tail fails only at fclose): check both. */
    const int write_failed = ferror(af->fp);
    errno = 0;
    const int close_failed = fclose(af->fp) != 0;
    const int e_close = errno;
    af->fp = NULL;
    if (write_failed || close_failed) {
        st = ds_error_set(err, DS_EIO, "path", NAN, "cannot write '%s': %s", af->tmp_path,
                          close_failed && e_close != 0 ? reason(e_close, why, sizeof why) : "write error");
    } else {
        errno = 0;
        if (rename(af->tmp_path, af->path) != 0) {
            const int e = errno;
            st = ds_error_set(err, DS_EIO, "path", NAN, "cannot rename '%s' to '%s': %s", af->tmp_path, af->path,
                              reason(e, why, sizeof why));
        }
    }
    if (st != DS_OK) {
        remove(af->tmp_path);
    }
    release(af);
    return st;
}

void ds_atomic_abort(ds_atomic_file *af)
{
    if (af == NULL) {
        return;
    }
    if (af->fp != NULL) {
        fclose(af->fp);
        af->fp = NULL;
        if (af->tmp_path != NULL) {
            remove(af->tmp_path);
        }
    }
    release(af);
}

ds_status ds_atomic_write_text(const char *path, const char *text, ds_error *err)
{
    if (text == NULL) {
        return ds_error_set(err, DS_EINVAL, "text", NAN, "text to write to '%s' is NULL", path ? path : "(null)");
    }
    ds_atomic_file af;
    ds_status st = ds_atomic_open(path, &af, err);
    if (st != DS_OK) {
        return st;
    }
    const size_t len = strlen(text);
    if (len > 0 && fwrite(text, 1, len, af.fp) != len) {
        char why[128];
        const int e = errno;
        ds_atomic_abort(&af);
        return ds_error_set(err, DS_EIO, "path", NAN, "cannot write '%s.tmp': %s", path, reason(e, why, sizeof why));
    }
    return ds_atomic_commit(&af, err);
}
