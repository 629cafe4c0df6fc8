/* ds_check.h: tolerance assertions over cmocka. NaN and Inf are handled explicitly; a failure prints
 * both values with %.17g and the caller's description. Never use cmocka's assert_float_equal (it casts
 * to float in cmocka 1.1.5).
 * SPDX-License-Identifier: MIT */
#ifndef DS_CHECK_H
#define DS_CHECK_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

/* |actual - expected| <= rtol |expected| (expected == 0: actual == 0). */
#define ds_check_rel(actual, expected, rtol, ...) \
    ds_check_rel_at((actual), (expected), (rtol), __FILE__, __LINE__, __VA_ARGS__)
/* |actual - expected| <= atol. */
#define ds_check_abs(actual, expected, atol, ...) \
    ds_check_abs_at((actual), (expected), (atol), __FILE__, __LINE__, __VA_ARGS__)
/* |a - r| / (rtol |r| + atol) < 1. */
#define ds_check_weighted(actual, ref, rtol, atol, ...) \
    ds_check_weighted_at((actual), (ref), (rtol), (atol), __FILE__, __LINE__, __VA_ARGS__)

void ds_check_rel_at(double actual, double expected, double rtol, const char *file, int line, const char *fmt, ...);
void ds_check_abs_at(double actual, double expected, double atol, const char *file, int line, const char *fmt, ...);
void ds_check_weighted_at(double actual, double ref, double rtol, double atol, const char *file, int line,
                          const char *fmt, ...);

/* Turn GSL's aborting error handler off (each test's setup calls it). */
void ds_check_setup(void);

#endif
