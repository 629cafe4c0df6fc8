/* json_impl.h: internal to the JSON serialisers (src/io/json*.c): building a jansson tree with every
 * return value checked. A builder sets keys with ds_jput / appends with ds_jappend, which record a failure
 * in *ok instead of dropping the key, and hands the tree back through ds_jfinish, which discards it when
 * any step failed, so a caller gets the whole object or NULL, never one with keys silently missing.
 * SPDX-License-Identifier: MIT */
#ifndef DS_JSON_IMPL_H
#define DS_JSON_IMPL_H

#include <jansson.h>

/* Set key of obj to value (a new reference, stolen; NULL counts as a failure). On failure *ok = 0. Returns
 * value when it is now owned by obj (so the caller may fill it further), else NULL. obj NULL: a failure. */
json_t *ds_jput(json_t *obj, const char *key, json_t *value, int *ok);

/* Append value (stolen) to arr; as ds_jput. */
json_t *ds_jappend(json_t *arr, json_t *value, int *ok);

/* root when ok, else NULL (root released). */
json_t *ds_jfinish(json_t *root, int ok);

#endif
