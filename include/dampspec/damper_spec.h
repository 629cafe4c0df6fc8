/* damper_spec.h: the one-line text form of a damper curve (SPEC), shared by `compare --damper NAME=SPEC`,
 * study files and the CLI. Units: slopes N s/m, knee velocities m/s, compression given as magnitudes.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DAMPER_SPEC_H
#define DAMPSPEC_DAMPER_SPEC_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Grammar (spaces around tokens are allowed):
 *   C | linear:C                                  linear, F = C v
 *   rebound:LS[,HS,KNEE]/compression:LS[,HS,KNEE] both sides; asymmetric linear when both give only LS,
 *                                                 knee curve otherwise (a side given as LS alone is a
 *                                                 straight line: HS = LS, no knee)
 *   rebound:LS[,HS,KNEE]  or  compression:...     one side alone: the same curve in both directions
 *   table:PATH                                    CSV velocity,force (a dyno export), read from PATH
 * Sides may come in either order. Numbers are C-locale decimals; NaN and Inf are rejected.
 * Fills *d on success; *d untouched on failure. DS_EPARSE for text that does not follow the grammar
 * (param "damper", msg quoting the text and the accepted forms); DS_EINVAL from the damper constructors
 * (param "c", "c_rebound", "rebound.ls", "compression.knee", ..., msg prefixed "damper '<text>': ");
 * DS_EIO / DS_EPARSE / DS_EINVAL from the table reader (ds_csv_read_damper_table, names file and line). */
DS_API ds_status ds_damper_spec_parse(const char *text, ds_damper *d, ds_error *err);

/* The SPEC text of d into buf (len bytes, always NUL-terminated when len > 0), numbers printed so they
 * read back exactly ("2113.62", "rebound:3000,1200,0.15/compression:1500,800,0.1"; a knee-curve side with
 * equal slopes is written as LS alone), so ds_damper_spec_parse gives back a curve with the same forces.
 * A table is written for display as its piecewise-linear form, one line, 6 significant digits:
 * "table (3 pieces): slopes 1500 | 3000 | 1200 N s/m, kinks at 0 | 0.1 m/s (F 0 | 300 N)" (slopes from
 * the most negative velocity up; kinks are where the slope changes, dyno rows on one line are one piece;
 * a list longer than 5 keeps its first and last two around "..."). It is not read back (tables come
 * from files); when buf is too small it holds whole words only, then "...".
 * Returns the length the full text needs (like snprintf), so a result >= len means it was truncated.
 * d NULL: returns 0 and writes "". */
DS_API size_t ds_damper_spec_format(const ds_damper *d, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
