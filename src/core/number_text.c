/* number_text.c: the strict C-decimal reader and the shortest round-trip writer (number_text.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/number_text.h>

#include <ctype.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FIELD_MAX 128 /* longest number text read: far beyond the 17 digits and exponent a double needs */

/* Length of the C decimal at the start of s[0..len), or 0 when there is none. */
static size_t c_decimal(const char *s, size_t len)
{
    size_t i = 0, digits = 0;
    if (i < len && (s[i] == '+' || s[i] == '-')) {
        i++;
    }
    while (i < len && isdigit((unsigned char)s[i])) {
        i++;
        digits++;
    }
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && isdigit((unsigned char)s[i])) {
            i++;
            digits++;
        }
    }
    if (digits == 0) {
        return 0;
    }
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < len && (s[i] == '+' || s[i] == '-')) {
            i++;
        }
        size_t exp_digits = 0;
        while (i < len && isdigit((unsigned char)s[i])) {
            i++;
            exp_digits++;
        }
        if (exp_digits == 0) {
            return 0;
        }
    }
    return i;
}

/* The locale's decimal point where it is not '.' (strtod and printf follow LC_NUMERIC), else NULL. */
static const char *foreign_point(void)
{
    const char *dp = localeconv()->decimal_point;
    return dp != NULL && dp[0] != '\0' && strcmp(dp, ".") != 0 ? dp : NULL;
}

int ds_number_parse_n(const char *text, size_t len, double *out)
{
    if (text == NULL || len == 0 || len >= FIELD_MAX || c_decimal(text, len) != len) {
        return 0;
    }
    char buf[FIELD_MAX + 8];
    memcpy(buf, text, len);
    buf[len] = '\0';
    const char *dp = foreign_point();
    char *point = strchr(buf, '.');
    if (dp != NULL && point != NULL && strlen(buf) + strlen(dp) < sizeof buf) {
        /* Under a locale with a decimal comma strtod stops at '.': give it the locale's point. */
        size_t k = strlen(dp);
        memmove(point + k, point + 1, strlen(point + 1) + 1);
        memcpy(point, dp, k);
    }
    char *end = NULL;
    double x = strtod(buf, &end);
    if (end == buf || *end != '\0' || !isfinite(x)) {
        return 0; /* overflow to inf */
    }
    *out = x;
    return 1;
}

int ds_number_parse(const char *text, double *out)
{
    return text != NULL && ds_number_parse_n(text, strlen(text), out);
}

char *ds_number_format(char *buf, size_t len, double x)
{
    if (buf == NULL || len == 0) {
        return buf;
    }
    if (!isfinite(x)) {
        snprintf(buf, len, "%s", isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
        return buf;
    }
    char tmp[48];
    snprintf(tmp, sizeof tmp, "%.15g", x);
    if (strtod(tmp, NULL) != x) {
        snprintf(tmp, sizeof tmp, "%.17g", x);
    }
    const char *dp = foreign_point();
    char *p = dp != NULL ? strstr(tmp, dp) : NULL;
    if (p != NULL) {
        /* The locale's decimal point (possibly several bytes) becomes '.'. */
        size_t k = strlen(dp);
        *p = '.';
        memmove(p + 1, p + k, strlen(p + k) + 1);
    }
    snprintf(buf, len, "%s", tmp);
    return buf;
}
