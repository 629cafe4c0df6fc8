/* atomic_file.h: all-or-nothing file output. Text goes to "<path>.tmp"; commit closes it (checking every
 * write and the close) and renames it over path, so a reader sees the old file or the complete new one,
 * never half of it. On any failure the temporary file is removed and path is left as it was.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_ATOMIC_FILE_H
#define DAMPSPEC_ATOMIC_FILE_H

#include <stdio.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* An open atomic write. Caller-owned storage; the fields are valid between a successful ds_atomic_open
 * and the one ds_atomic_commit or ds_atomic_abort that must follow it. */
typedef struct ds_atomic_file {
    FILE *fp;       /* write here (fprintf, fputs, fwrite) */
    char *path;     /* final path (owned; freed by commit/abort) */
    char *tmp_path; /* path + ".tmp" (owned; freed by commit/abort) */
} ds_atomic_file;

/* Create "<path>.tmp" for writing (truncating a stale one). OUT af. Returns DS_EINVAL (param "path") for a
 * NULL or empty path, DS_ENOMEM, or DS_EIO naming the file and the system's reason (e.g. the directory
 * does not exist); af is zeroed on failure and nothing is created. */
DS_API ds_status ds_atomic_open(const char *path, ds_atomic_file *af, ds_error *err);

/* Finish: check that no write failed, close, rename "<path>.tmp" to path. On success path holds exactly
 * what was written. On failure (DS_EIO naming the file and the reason) the temporary file is removed and
 * path is unchanged. Either way af is released (fields zeroed); af with fp == NULL returns DS_EINVAL. */
DS_API ds_status ds_atomic_commit(ds_atomic_file *af, ds_error *err);

/* Give up: close and remove the temporary file; path is unchanged. Safe on a zeroed af. */
DS_API void ds_atomic_abort(ds_atomic_file *af);

/* Write text (NUL-terminated, written as is) to path atomically: open, write, commit. */
DS_API ds_status ds_atomic_write_text(const char *path, const char *text, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
