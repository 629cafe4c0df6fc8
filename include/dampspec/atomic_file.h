/* atomic_file.h: all-or-nothing file output. Text for a regular file goes to "<file>.tmp" beside it;
 * commit closes it (checking every write and the close) and renames it over the file, so a reader sees
 * the old file or the complete new one, never half of it. On any failure the temporary file is removed
 * and the file is left as it was. What the target already is decides how it is written:
 *   missing or a regular file   "<path>.tmp", then rename() over path;
 *   a symbolic link             kept: its final target (resolved through every link) is replaced as
 *                               above, by a temporary file beside the target, so the link still points
 *                               at the new content; a link to a missing file is refused (we do not
 *                               create files at a place the link names but the user did not);
 *   a character device or FIFO  written through in place (/dev/null, /dev/stdout, a pipe): no temporary
 *                               file, no rename, so the device node is never replaced by a regular file;
 *                               a failure cannot be undone there, but it is still reported;
 *   "-"                         standard output (flushed, checked, not closed);
 *   anything else               refused with DS_EINVAL: a folder, a socket, a block device.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_ATOMIC_FILE_H
#define DAMPSPEC_ATOMIC_FILE_H

#include <stdio.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* How an open atomic file reaches its target. */
typedef enum ds_atomic_mode {
    DS_ATOMIC_RENAME = 0, /* temporary file renamed over the (resolved) target at commit */
    DS_ATOMIC_DIRECT = 1, /* written in place: a character device or a FIFO */
    DS_ATOMIC_STDOUT = 2  /* "-": standard output */
} ds_atomic_mode;

/* An open atomic write. Caller-owned storage; the fields are valid between a successful ds_atomic_open
 * and the one ds_atomic_commit or ds_atomic_abort that must follow it. */
typedef struct ds_atomic_file {
    FILE *fp;            /* write here (fprintf, fputs, fwrite) */
    char *path;          /* final path: the link's resolved target for a symlink (owned; freed by commit/abort) */
    char *tmp_path;      /* path + ".tmp" (DS_ATOMIC_RENAME only, else NULL; owned; freed by commit/abort) */
    ds_atomic_mode mode; /* how commit finishes */
} ds_atomic_file;

/* What ds_atomic_open would do with path, without creating anything: DS_OK (OUT mode, may be NULL), or
 * DS_EINVAL (param "path") naming the path and what it is ("is a folder", "is a socket", "is a block
 * device", "is a symbolic link to a missing file") and what is accepted. Front ends call it before a
 * run so a bad output is bad input found up front. */
DS_API ds_status ds_atomic_check_target(const char *path, ds_atomic_mode *mode, ds_error *err);

/* Open path for writing as the header comment says. OUT af. Returns DS_EINVAL (param "path") for a NULL
 * or empty path or a refused target (see ds_atomic_check_target), DS_ENOMEM, or DS_EIO naming the file
 * and the system's reason (e.g. the directory does not exist); af is zeroed on failure and nothing is
 * created. */
DS_API ds_status ds_atomic_open(const char *path, ds_atomic_file *af, ds_error *err);

/* Finish: check that no write failed, then close and rename (DS_ATOMIC_RENAME), close (DS_ATOMIC_DIRECT)
 * or flush (DS_ATOMIC_STDOUT). On success the target holds exactly what was written. On failure (DS_EIO
 * naming the file and the reason) the temporary file is removed and a regular target is unchanged. Either
 * way af is released (fields zeroed); af with fp == NULL returns DS_EINVAL. */
DS_API ds_status ds_atomic_commit(ds_atomic_file *af, ds_error *err);

/* Give up: close and remove the temporary file; a regular target is unchanged (a device or FIFO may have
 * received part of the text already). Safe on a zeroed af. */
DS_API void ds_atomic_abort(ds_atomic_file *af);

/* Write text (NUL-terminated, written as is) to path atomically: open, write, commit. */
DS_API ds_status ds_atomic_write_text(const char *path, const char *text, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
