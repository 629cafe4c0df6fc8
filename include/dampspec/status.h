/* status.h: status codes and the caller-owned error record every fallible call fills.
 * Codes and their one-line texts come from one X-macro list (DS_STATUS_LIST).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_STATUS_H
#define DAMPSPEC_STATUS_H

#include <stddef.h>

#include <dampspec/export.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_STATUS_LIST(X)                                                    \
    X(DS_OK, "success")                                                      \
    X(DS_EINVAL, "invalid argument")                                         \
    X(DS_EBADLEN, "array length does not match the object")                  \
    X(DS_ENOMEM, "out of memory")                                            \
    X(DS_ENUMERIC, "numerical failure")                                      \
    X(DS_EUNREACHABLE, "target cannot be reached")                           \
    X(DS_EIO, "input/output error")                                          \
    X(DS_EPARSE, "cannot parse input")                                       \
    X(DS_ETOOBIG, "run too large for memory")                                \
    X(DS_ECANCELLED, "cancelled by the caller")

typedef enum ds_status {
#define DS_STATUS_ENUM(name, text) name,
    DS_STATUS_LIST(DS_STATUS_ENUM)
#undef DS_STATUS_ENUM
    DS_STATUS_COUNT
} ds_status;

/* Error detail, storage owned by the caller; always the last parameter, NULL allowed.
 * Never allocates, never global. */
typedef struct ds_error {
    ds_status code;  /* DS_OK when nothing failed */
    char param[64];  /* parameter name as the user wrote it ("k_s", "--ks", "dampers.soft.knee") */
    double value;    /* the offending value, if numeric */
    int has_value;   /* 1 if value is meaningful */
    char msg[256];   /* one sentence: "k_s = -5 N/m: must be > 0" */
} ds_error;

/* The one-line text of a status code ("invalid argument"); never NULL. */
DS_API const char *ds_status_str(ds_status code);

/* Clear an error record (code DS_OK, empty strings). NULL is allowed. */
DS_API void ds_error_clear(ds_error *err);

/* The one error funnel: fill err (if not NULL) and return code, so `return ds_error_set(...)` is one line.
 * param may be NULL; value is stored with has_value = 1 unless it is NaN and param is NULL.
 * fmt is a printf format for msg. A message longer than msg holds keeps its head and its tail around
 * "..." (the location's start, then its end, the line and the cause), never only its start. */
DS_API ds_status ds_error_set(ds_error *err, ds_status code, const char *param, double value,
                              const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Prefix the message of err with "prefix: " (used to add context such as a study path); when the whole
 * no longer fits, its middle gives way as in ds_error_set, so the cause at the end stays. */
DS_API void ds_error_prefix(ds_error *err, const char *prefix);

/* The system's text for errno value e in buf (len bytes, "error E" when the system has none), returned:
 * strerror without its shared static buffer (XSI strerror_r), so threads may call it at once. */
DS_API const char *ds_strerror(int e, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
