/* csv.h: CSV input and output. Input: two numeric columns under a header line (dyno F-v tables
 * `velocity,force`, road profiles `time,height`). Output: recorded channels and generic tables, numbers in
 * the shortest text that reads back exactly, written all-or-nothing through atomic_file.h.
 * Format: fields separated by ',', decimal point '.', whatever the process locale; SI units.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CSV_H
#define DAMPSPEC_CSV_H

#include <stddef.h>

#include <dampspec/damper.h>
#include <dampspec/export.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Read a two-column numeric CSV file.
 * Layout: lines ending in LF or CRLF (a UTF-8 byte-order mark is skipped); '#' starts a comment that runs
 * to the end of the line; blank lines are skipped. The first remaining line is the header: two names,
 * each optionally followed by its unit in brackets ("velocity [m/s]" or "velocity (m/s)").
 * names (may be NULL: any non-numeric header) are matched case-insensitively; units (may be NULL, or
 * an entry NULL) are the only units accepted when a unit is written. Every further line is one row of
 * exactly two numbers in C syntax ("-1.25e-3"; no hex, inf or nan), parsed the same under any locale.
 * A field may be wrapped in one pair of double quotes (spreadsheet exports); quoted commas are not supported.
 * OUT: *col0, *col1 malloc'd arrays of *n >= 1 values each; free both with free(). Untouched on failure.
 * Errors: DS_EIO (cannot open or read; names the file and the reason), DS_EPARSE (bad header or row:
 * "file:line: ..."), DS_ENOMEM, DS_EINVAL (NULL arguments). */
DS_API ds_status ds_csv_read_columns(const char *path, const char *const names[2], const char *const units[2],
                                     double **col0, double **col1, size_t *n, ds_error *err);

/* Read a dyno table (header `velocity,force`, units m/s and N) into a DS_DAMPER_TABLE curve with
 * ds_damper_table's rules; a row that breaks them is named by file and line ("f.csv:7: row 3: ...").
 * A file of more than two columns (a design's spec.csv: velocity, force, force_min, force_max) gives
 * its "velocity" and "force" columns; "PATH:COLUMN" (PATH not itself a file, COLUMN a plain name) its
 * "velocity" and COLUMN columns, e.g. spec.csv:force_max for the band's upper corner curve.
 * *d untouched on failure. */
DS_API ds_status ds_csv_read_damper_table(const char *path, ds_damper *d, ds_error *err);

/* Read a road profile (header `time,height`, units s and m): times strictly increasing, t[0] >= 0, as
 * ds_road_profile requires (a bad row is named by file and line). OUT: *t, *y malloc'd arrays of *n >= 2
 * values; free with free(). Untouched on failure. */
DS_API ds_status ds_csv_read_profile(const char *path, double **t, double **y, size_t *n, ds_error *err);

/* Write every channel of ch as a column: header "name [unit]" ("name" when the unit is empty), then
 * ch->n rows. Numbers: the shortest of %.15g / %.17g that reads back to the same double; NaN is written as
 * an empty field, +-Inf as "inf" / "-inf". Atomic: on failure no file is left at path (an existing file
 * stays as it was). DS_EINVAL for a NULL/empty ch or a name with ',', '"' or a line break; DS_EIO. */
DS_API ds_status ds_csv_write_channels(const char *path, const ds_channels *ch, ds_error *err);

/* Write a table of ncols >= 1 columns cols[c][0..nrows) under header[c] (written as given, e.g.
 * "frequency_hz" or "force [N]"). nrows may be 0 (header only). Numbers, atomicity and errors as
 * ds_csv_write_channels. */
DS_API ds_status ds_csv_write_table(const char *path, const char *const header[], size_t ncols,
                                    const double *const cols[], size_t nrows, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
