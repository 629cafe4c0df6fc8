/* study_yaml_impl.h: internal to the study reader (src/io/study_yaml*.c): the parsing context and the
 * node helpers the parts share (sy_*). Not installed. The parts: study_yaml.c (default study, root,
 * output, public entry points), study_yaml_nodes.c (errors, keys, typed values), study_yaml_dampers.c
 * (vehicle and dampers), study_yaml_cases.c (load cases), study_yaml_analyses.c (the analyses) and
 * study_yaml_design.c (the design analysis).
 * SPDX-License-Identifier: MIT */
#ifndef DS_STUDY_YAML_IMPL_H
#define DS_STUDY_YAML_IMPL_H

#include <dampspec/design.h>
#include <dampspec/design_io.h>
#include <dampspec/metric.h>
#include <dampspec/study.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <yaml.h>

#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/metrics.h>
#include <dampspec/number_text.h>
#include <dampspec/ranges.h>
#include <dampspec/suggest.h>
#include <dampspec/text_input.h>
#include <dampspec/vary.h>

/* The parse of one study document: the YAML document, the file name and directory for messages and
 * relative paths, and where errors go. */
typedef struct pctx {
    yaml_document_t *doc;
    const char *file;
    const char *base_dir;
    ds_error *err;
} pctx;

typedef enum bound { ANY, POSITIVE, NONNEG } bound;

/* Every study error goes out here: "FILE:LINE:COL: PATH: what", param = PATH. */
ds_status sy_fail(const pctx *c, ds_status code, const yaml_node_t *at, const char *path, double value, const char *fmt,
                  ...)
#ifdef __GNUC__
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* An error from a library call (damper constructors, SPEC parser) placed at a node of the study. */
ds_status sy_relay(const pctx *c, const yaml_node_t *at, const char *path, ds_status st);

void sy_join(char *out, size_t cap, const char *path, const char *key);

const char *sy_type_name(const yaml_node_t *n);

const char *sy_scalar(const yaml_node_t *n);

/* The tail of an "unknown name" message: "; did you mean 'X'? (LABEL: a, b, c)" when one option is a
 * plausible typo of word (suggest), else " (LABEL: a, b, c)" without a guess. */
void sy_hint(char *out, size_t cap, const char *word, const char *const options[], size_t n, const char *label);

yaml_node_t *sy_node_at(const pctx *c, int index);

ds_status sy_need_mapping(const pctx *c, const yaml_node_t *n, const char *path);

/* Value node of key in a mapping, or NULL. */
yaml_node_t *sy_map_find(const pctx *c, const yaml_node_t *map, const char *key);

/* Every key of map must be a scalar from allowed[], given once; else name it and the closest valid key. */
ds_status sy_check_keys(const pctx *c, const yaml_node_t *map, const char *path, const char *const allowed[], size_t n);

/* A C-locale decimal number that is the whole scalar, finite. */
int sy_parse_double_text(const char *s, double *out);

ds_status sy_node_number(const pctx *c, const yaml_node_t *n, const char *path, double *out);

/* Number at key of map; *given says whether it was there (required ones fail when absent). */
ds_status sy_get_number(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required, bound b,
                        const char *unit, double *out, int *given);
/* The accepted range of an input (ranges.h, as the CLI checks it): |x| within [lo, hi], zero left to the
 * sign rule; else DS_EINVAL at the node `at` naming path, the value and the range. */
ds_status sy_check_range(const pctx *c, const yaml_node_t *at, const char *path, double x, double lo, double hi,
                         const char *unit);
/* sy_get_number, then sy_check_range on the value when it is given. */
ds_status sy_get_bounded(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required,
                         bound b, double lo, double hi, const char *unit, double *out, int *given);

ds_status sy_get_string(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int required,
                        char *out, size_t cap, const yaml_node_t **where);

/* A YAML boolean: true/false, yes/no, on/off. */
int sy_parse_bool(const char *s, int *out);

ds_status sy_get_bool(const pctx *c, const yaml_node_t *map, const char *path, const char *key, int *out);

/* A list of texts (each a scalar of at most cap - 1 characters), 1..n_max items; what names an item. */
ds_status sy_get_names(const pctx *c, const yaml_node_t *n, const char *path, size_t n_max, size_t cap,
                       const char *what, char *out, size_t *count);

/* A list of numbers; n_min..n_max items. */
ds_status sy_get_list(const pctx *c, const yaml_node_t *n, const char *path, size_t n_min, size_t n_max, double out[],
                      size_t *count);

void sy_resolve_path(const pctx *c, const char *rel, char *out, size_t cap);

ds_status sy_parse_vehicle(const pctx *c, const yaml_node_t *n, ds_vehicle *v);

int sy_good_name(const char *s);

ds_status sy_parse_dampers(const pctx *c, const yaml_node_t *n, ds_study *s);

ds_status sy_parse_cases(const pctx *c, const yaml_node_t *n, ds_study *s);

ds_status sy_get_count(const pctx *c, const yaml_node_t *m, const char *path, const char *key, size_t lo, size_t hi,
                       size_t *out);

ds_status sy_parse_analyses(const pctx *c, const yaml_node_t *n, ds_study *s);

ds_status sy_parse_design(const pctx *c, const yaml_node_t *v, ds_study *s);

#endif
