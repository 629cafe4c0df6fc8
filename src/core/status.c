/* status.c: status texts and the error funnel (see include/dampspec/status.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/status.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *ds_status_str(ds_status code)
{
    switch (code) {
#define DS_STATUS_CASE(name, text)                                                                                     \
    case name:                                                                                                         \
        return text;
        DS_STATUS_LIST(DS_STATUS_CASE)
#undef DS_STATUS_CASE
    default:
        return "unknown status";
    }
}

void ds_error_clear(ds_error *err)
{
    if (err == NULL) {
        return;
    }
    memset(err, 0, sizeof *err);
    err->code = DS_OK;
}

/* Messages longer than a ds_error holds (a long file path before its line and cause) lose their
 * middle, not their end: the head (where the location starts) and the tail (the line, column and the
 * cause, which come last) are kept around "...". The cut steps back to a UTF-8 character boundary. */
#define DS_MSG_FULL 8192 /* [bytes] the longest message formatted whole before it is shortened */

static size_t utf8_back(const char *s, size_t i)
{
    while (i > 0 && ((unsigned char)s[i] & 0xC0u) == 0x80u) {
        i--;
    }
    return i;
}

static void fit_message(char *dst, size_t cap, const char *full, size_t len)
{
    if (len < cap) {
        memcpy(dst, full, len + 1);
        return;
    }
    const size_t room = cap - 1 - 3;         /* characters around the "..." */
    size_t head = utf8_back(full, room / 4); /* a quarter for the head, the rest for the tail */
    size_t tail_at = len - (room - head);
    while (tail_at < len && ((unsigned char)full[tail_at] & 0xC0u) == 0x80u) {
        tail_at++;
    }
    memcpy(dst, full, head);
    memcpy(dst + head, "...", 3);
    memcpy(dst + head + 3, full + tail_at, len - tail_at + 1);
}

ds_status ds_error_set(ds_error *err, ds_status code, const char *param, double value, const char *fmt, ...)
{
    if (err == NULL) {
        return code;
    }
    err->code = code;
    err->param[0] = '\0';
    if (param != NULL) {
        size_t n = strnlen(param, sizeof err->param - 1);
        memcpy(err->param, param, n); /* a parameter name longer than 63 bytes keeps its first 63 */
        err->param[n] = '\0';
    }
    err->value = value;
    err->has_value = !isnan(value);
    char full[DS_MSG_FULL];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(full, sizeof full, fmt, ap);
    va_end(ap);
    if (n < 0) {
        snprintf(err->msg, sizeof err->msg, "%s", ds_status_str(code));
        return code;
    }
    size_t len = (size_t)n < sizeof full ? (size_t)n : sizeof full - 1;
    fit_message(err->msg, sizeof err->msg, full, len);
    return code;
}

void ds_error_prefix(ds_error *err, const char *prefix)
{
    if (err == NULL || prefix == NULL || prefix[0] == '\0') {
        return;
    }
    char full[DS_MSG_FULL];
    int n = snprintf(full, sizeof full, "%s: %s", prefix, err->msg);
    if (n < 0) {
        return;
    }
    size_t len = (size_t)n < sizeof full ? (size_t)n : sizeof full - 1;
    fit_message(err->msg, sizeof err->msg, full, len);
}

const char *ds_strerror(int e, char *buf, size_t len)
{
    if (buf == NULL || len == 0) {
        return "";
    }
    if (strerror_r(e, buf, len) != 0) {
        snprintf(buf, len, "error %d", e);
    }
    return buf;
}
