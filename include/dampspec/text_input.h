/* text_input.h: the limits every text input shares (dyno and profile tables, study files, and the
 * server's request bodies once it reads them), and a reader that enforces them before a file is read
 * whole: a file larger than DS_INPUT_MAX_BYTES, a line longer than DS_INPUT_LINE_MAX or a NUL byte is
 * refused with a message naming the file, so `--damper-table /dev/zero` fails at once instead of growing
 * without bound.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_TEXT_INPUT_H
#define DAMPSPEC_TEXT_INPUT_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest text input [bytes]: 64 MiB, about 2.5 million rows of a time,height profile. */
#define DS_INPUT_MAX_BYTES ((size_t)64 * 1024 * 1024)
/* Longest line [bytes, without its line feed]: 64 KiB; CSV rows are tens of bytes, YAML lines hundreds. */
#define DS_INPUT_LINE_MAX ((size_t)64 * 1024)

/* Check text[0..len) against the limits: DS_OK, DS_EINVAL (param "size") when len > DS_INPUT_MAX_BYTES,
 * or DS_EPARSE (param "line", value the line number) for a line longer than DS_INPUT_LINE_MAX or a NUL
 * byte. name (a file name, or e.g. "request") starts each message: "NAME:LINE: line of N bytes: ...". */
DS_API ds_status ds_text_check(const char *text, size_t len, const char *name, ds_error *err);

/* Read the whole file at path under the limits, checking as it reads: a regular file over the size limit
 * is refused from its size before a byte is read; any other file (a pipe, a device) is refused as soon
 * as it passes a limit. OUT *text (malloc'd, NUL-terminated, free with free()) and *len (bytes, without
 * the terminator). Returns DS_EINVAL (param "path") for a NULL/empty path, a folder or a file over the
 * size limit, DS_EPARSE as ds_text_check, DS_EIO naming the file and the system's reason, DS_ENOMEM. On
 * failure *text is NULL and *len 0. */
DS_API ds_status ds_text_read_file(const char *path, char **text, size_t *len, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
