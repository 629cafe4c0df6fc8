/* version.h: the version of libdampspec these headers belong to and of the library actually loaded, and the
 * optional one-time set-up ds_init.
 * Semantic versioning: the major number is the shared library's SONAME (libdampspec.so.0); while it is 0
 * the API may still change between minor versions. CMake reads the numbers below as the project version,
 * so this file is their one source.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_VERSION_H
#define DAMPSPEC_VERSION_H

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_VERSION_MAJOR 0
#define DS_VERSION_MINOR 1
#define DS_VERSION_PATCH 0
#define DS_VERSION_STRING "0.1.0"

/* The loaded library's version as "MAJOR.MINOR.PATCH" (static storage); each pointer that is not NULL gets
 * its number. Differs from DS_VERSION_STRING when a program runs against another build than it was
 * compiled with. Thread-safe. */
DS_API const char *ds_version(int *major, int *minor, int *patch);

/* Optional one-time set-up for a program embedding the library: switches GSL's default error handler off
 * (it would abort the process on a GSL error the library is about to report as a status) with
 * gsl_set_error_handler_off(), a process-wide setting, so call it once before starting threads. Equivalent
 * to calling gsl_set_error_handler_off() yourself; a program that installs its own GSL handler should not
 * call it. Always DS_OK (err may be NULL). */
DS_API ds_status ds_init(ds_error *err);

#ifdef __cplusplus
}
#endif

#endif
