/* report.h: run a study (study.h) into an output folder: results.json (every number, stable keys, made
 * with the same json.h helpers as the CLI's --json), CSV for every time series and table, PNG/SVG plots
 * (plot.h) and report.html, one self-contained page in the thesis's order (images embedded as data URIs).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_REPORT_H
#define DAMPSPEC_REPORT_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>
#include <dampspec/study.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Progress: fraction in [0, 1] of the whole study done, and what runs now ("step: linear").
 * Never two calls at once; during a DoE the calls come from its worker threads (doe.h progress). */
typedef void (*ds_report_progress_fn)(void *user, double fraction, const char *stage);

typedef struct ds_report_options {
    ds_report_progress_fn progress; /* NULL for none */
    void *progress_user;
    unsigned threads; /* DoE worker threads; 0 = every online core */
    /* Asked once, just before the folder is committed (NULL: never asked): nonzero when something the
     * caller tracks failed while the results were built (the CLI: a jansson allocation, which jansson
     * reports only by dropping a key), so the run fails with DS_ENOMEM instead of committing a folder
     * that may be incomplete. */
    int (*incomplete)(void *user);
    void *incomplete_user;
    /* Called for each warning an analysis finds while it runs (e.g. a DoE factor no run exercised), with
     * the analysis ("doe") and a one-line message; NULL: not told. The report and results.json's
     * "warnings" list them too. */
    void (*warning)(void *user, const char *analysis, const char *msg);
    void *warning_user;
} ds_report_options;

/* No progress, threads 0, no incomplete check, no warning callback. */
DS_API void ds_report_options_default(ds_report_options *opt);

/* Run every analysis the study names and write the folder dir (NULL: study->output_folder).
 * Atomic: everything is written into a fresh sibling folder "<dir>.tmp-XXXXXX" which is renamed to dir
 * only when all of it succeeded; an existing dir is replaced only if it is empty or holds a results.json
 * (a previous dampspec output), so no other folder is ever deleted. On failure nothing named dir is
 * created or changed and the temporary folder is removed.
 * Files: results.json, report.html, and (per study->output_formats) <name>.png / .svg plots and <name>.csv.
 * Statuses: DS_EINVAL (dir exists and is not a dampspec output folder, or is not a folder), DS_EIO
 * (cannot create / write / rename, path named), DS_ENOMEM, and any status of the analyses (message
 * prefixed with the analysis, e.g. "doe: ..."). */
DS_API ds_status ds_report_run(const ds_study *study, const char *dir, const ds_report_options *opt, ds_error *err);

/* Standard base64 (RFC 4648, with padding) of n bytes into out (cap bytes incl. the NUL). Returns the
 * length of the encoding (4 ceil(n / 3)); nothing is written past cap, out is NUL-terminated when the
 * whole encoding fits. */
DS_API size_t ds_report_base64(const unsigned char *data, size_t n, char *out, size_t cap);

#ifdef __cplusplus
}
#endif
#endif
