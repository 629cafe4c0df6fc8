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

ds_status ds_error_set(ds_error *err, ds_status code, const char *param, double value, const char *fmt, ...)
{
    if (err == NULL) {
        return code;
    }
    err->code = code;
    err->param[0] = '\0';
    if (param != NULL) {
        snprintf(err->param, sizeof err->param, "%s", param);
    }
    err->value = value;
    err->has_value = !isnan(value);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    return code;
}

void ds_error_prefix(ds_error *err, const char *prefix)
{
    if (err == NULL || prefix == NULL || prefix[0] == '\0') {
        return;
    }
    char buf[sizeof err->msg];
    snprintf(buf, sizeof buf, "%s: %s", prefix, err->msg);
    memcpy(err->msg, buf, sizeof buf);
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
