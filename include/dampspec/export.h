/* export.h: DS_API marks the public symbols of libdampspec (built with -fvisibility=hidden).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_EXPORT_H
#define DAMPSPEC_EXPORT_H

#if defined(DS_BUILDING) && defined(__GNUC__)
#define DS_API __attribute__((visibility("default")))
#else
#define DS_API
#endif

#endif
