/* ds_check.c: tolerance assertions for the unit tests (see ds_check.h).
 * SPDX-License-Identifier: MIT */
#include "ds_check.h"

#include <math.h>
#include <stdio.h>

#include <gsl/gsl_errno.h>

static void report_failure(const char *file, int line, const char *what, double a, double e, double tol, const char *fmt,
                 va_list ap)
{
    char desc[512];
    vsnprintf(desc, sizeof desc, fmt, ap);
    print_error("%s:%d: %s: actual %.17g, expected %.17g, tolerance %.3g (%s)\n", file, line, desc, a, e, tol,
                what);
    _fail(file, line);
}

static int same_special(double a, double e)
{
    if (isnan(a) || isnan(e)) {
        return isnan(a) && isnan(e);
    }
    return a == e; /* both infinite with the same sign, or both equal */
}

void ds_check_rel_at(double actual, double expected, double rtol, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok;
    if (!isfinite(actual) || !isfinite(expected)) {
        ok = same_special(actual, expected);
    } else if (expected == 0.0) {
        ok = actual == 0.0;
    } else {
        ok = fabs(actual - expected) <= rtol * fabs(expected);
    }
    if (!ok) {
        report_failure(file, line, "relative", actual, expected, rtol, fmt, ap);
    }
    va_end(ap);
}

void ds_check_abs_at(double actual, double expected, double atol, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok;
    if (!isfinite(actual) || !isfinite(expected)) {
        ok = same_special(actual, expected);
    } else {
        ok = fabs(actual - expected) <= atol;
    }
    if (!ok) {
        report_failure(file, line, "absolute", actual, expected, atol, fmt, ap);
    }
    va_end(ap);
}

void ds_check_weighted_at(double actual, double ref, double rtol, double atol, const char *file, int line,
                          const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int ok;
    if (!isfinite(actual) || !isfinite(ref)) {
        ok = same_special(actual, ref);
    } else {
        ok = fabs(actual - ref) / (rtol * fabs(ref) + atol) < 1.0;
    }
    if (!ok) {
        report_failure(file, line, "weighted", actual, ref, rtol, fmt, ap);
    }
    va_end(ap);
}

void ds_check_setup(void)
{
    gsl_set_error_handler_off();
}
