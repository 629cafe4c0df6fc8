/* suggest.h: "did you mean" for a mistyped name (a study key, a CLI option, a metric), one rule for all.
 * Reentrant, no allocation.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SUGGEST_H
#define DAMPSPEC_SUGGEST_H

#include <stddef.h>

#include <dampspec/export.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Edits (insert, delete, substitute, swap of two neighbours; letters compared without case) from a to b.
 * Names of 64 characters or more count as the longer length (no guess for them). */
DS_API size_t ds_edit_distance(const char *a, const char *b);

/* The option closest to word when it is a plausible typo: at most a third of the word's letters edited
 * (at least 1 edit allowed, at most 3) and not the whole word; else NULL (so `response` suggests nothing
 * rather than 'knee'). The first of equally close options wins. Returns one of options[] or NULL. */
DS_API const char *ds_suggest(const char *word, const char *const options[], size_t n);

#ifdef __cplusplus
}
#endif
#endif
