/* number_text.h: numbers as text, the one way every part of dampspec reads and writes them. Reading is
 * strict: a C decimal ([+-] digits [. digits] [e|E [+-] digits], at least one mantissa digit) that is the
 * whole text and finite, so hex, "inf", "nan", a locale's decimal comma and trailing words are refused
 * (strtod alone takes them). Writing is the shortest text that reads back to the same double (15
 * significant digits when they do, else 17), with '.' as the decimal point whatever the locale.
 * Both are reentrant (no state; strtod and snprintf under the C library's thread safety).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_NUMBER_TEXT_H
#define DAMPSPEC_NUMBER_TEXT_H

#include <stddef.h>

#include <dampspec/export.h>

#ifdef __cplusplus
extern "C" {
#endif

/* text as one finite C decimal: 1 and *out set, or 0 (text NULL, empty, not a C decimal, or beyond the
 * double range; *out untouched). An underflow reads as the nearest double (a subnormal or 0). */
DS_API int ds_number_parse(const char *text, double *out);

/* Like ds_number_parse for the first len bytes of text (a field of a list such as "0.5,1,10"). */
DS_API int ds_number_parse_n(const char *text, size_t len, double *out);

/* x as the shortest decimal that reads back exactly ("%.15g" if it round-trips, else "%.17g"), '.' as
 * the decimal point in any locale; non-finite x as "nan", "inf" or "-inf". buf needs 32 bytes for every
 * finite double; a smaller len truncates (snprintf's rule). Returns buf. */
DS_API char *ds_number_format(char *buf, size_t len, double x);

#ifdef __cplusplus
}
#endif
#endif
