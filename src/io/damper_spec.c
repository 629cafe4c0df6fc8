/* damper_spec.c: the one-line SPEC text of a damper curve (include/dampspec/damper_spec.h): parse
 * "C", "linear:C", "rebound:LS[,HS,KNEE]/compression:LS[,HS,KNEE]", "table:PATH" into a ds_damper
 * through the core constructors, and format a curve back into text that reads back exactly.
 * SPDX-License-Identifier: MIT */
#include <dampspec/damper_spec.h>
#include <dampspec/number_text.h>

#include <dampspec/csv.h>
#include <dampspec/ranges.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SPEC_FORMS "accepted: C | linear:C | rebound:LS[,HS,KNEE]/compression:LS[,HS,KNEE] | table:PATH"
#define SPEC_MAX 512 /* longest SPEC text handled (a table path included) */

/* One direction as written: 1 value (LS) or 3 values (LS,HS,KNEE). */
typedef struct side_text {
    int given;
    size_t count;
    double v[3];
} side_text;

static const char *skip_space(const char *s)
{
    while (*s != '\0' && isspace((unsigned char)*s)) {
        s++;
    }
    return s;
}

/* Copy s without its leading and trailing white space into out (cap bytes); 0 if it does not fit. */
static int trimmed(const char *s, size_t n, char *out, size_t cap)
{
    while (n > 0 && isspace((unsigned char)s[0])) {
        s++;
        n--;
    }
    while (n > 0 && isspace((unsigned char)s[n - 1])) {
        n--;
    }
    if (n + 1 > cap) {
        return 0;
    }
    memcpy(out, s, n);
    out[n] = '\0';
    return 1;
}

/* A whole token as a finite decimal number. */
static int parse_number(const char *token, double *out)
{
    char buf[64];
    if (!trimmed(token, strlen(token), buf, sizeof buf) || buf[0] == '\0') {
        return 0;
    }
    return ds_number_parse(buf, out);
}

static ds_status bad_spec(ds_error *err, const char *text, const char *why)
{
    return ds_error_set(err, DS_EPARSE, "damper", NAN, "damper '%s': %s; " SPEC_FORMS, text, why);
}

/* "LS" or "LS,HS,KNEE" (after the side's "name:"). */
static ds_status parse_side(const char *whole, const char *name, const char *values, side_text *side, ds_error *err)
{
    char buf[SPEC_MAX];
    char why[SPEC_MAX + 80]; /* the longest part of a SPEC and the words around it */
    if (side->given) {
        snprintf(why, sizeof why, "%s is given twice", name);
        return bad_spec(err, whole, why);
    }
    if (!trimmed(values, strlen(values), buf, sizeof buf)) {
        return bad_spec(err, whole, "text too long");
    }
    side->given = 1;
    side->count = 0;
    char *p = buf;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        if (side->count == 3) {
            snprintf(why, sizeof why, "%s takes LS or LS,HS,KNEE (at most 3 numbers)", name);
            return bad_spec(err, whole, why);
        }
        if (!parse_number(p, &side->v[side->count])) {
            snprintf(why, sizeof why, "%s value '%s' is not a finite number", name, p);
            return bad_spec(err, whole, why);
        }
        side->count++;
        if (comma == NULL) {
            break;
        }
        p = comma + 1;
    }
    if (side->count == 2) {
        snprintf(why, sizeof why, "%s takes LS or LS,HS,KNEE (2 numbers given)", name);
        return bad_spec(err, whole, why);
    }
    return DS_OK;
}

/* ds_damper_side of a side as written; an LS-only side is a straight line (HS = LS) whose knee is
 * borrowed from the other side (or 1 m/s): with equal slopes the knee does not change the force. */
static ds_damper_side side_of(const side_text *s, const side_text *other)
{
    ds_damper_side d;
    d.ls = s->v[0];
    if (s->count == 3) {
        d.hs = s->v[1];
        d.knee = s->v[2];
    } else {
        d.hs = s->v[0];
        d.knee = (other != NULL && other->given && other->count == 3) ? other->v[2] : 1.0;
    }
    return d;
}

/* Give a constructor's message ("rebound.knee = 0 m/s: must be finite and > 0") the SPEC it came from. */
static void prefix_spec(ds_error *err, const char *text)
{
    char pre[96];
    snprintf(pre, sizeof pre, "damper '%.80s'", text);
    ds_error_prefix(err, pre);
}

static ds_status parse_sides(const char *whole, const char *body, ds_damper *d, ds_error *err)
{
    side_text rebound = {0, 0, {0, 0, 0}}, compression = {0, 0, {0, 0, 0}};
    char buf[SPEC_MAX];
    if (!trimmed(body, strlen(body), buf, sizeof buf)) {
        return bad_spec(err, whole, "text too long");
    }
    char *p = buf;
    for (;;) {
        char *slash = strchr(p, '/');
        if (slash != NULL) {
            *slash = '\0';
        }
        const char *part = skip_space(p);
        ds_status st;
        if (strncmp(part, "rebound:", 8) == 0) {
            st = parse_side(whole, "rebound", part + 8, &rebound, err);
        } else if (strncmp(part, "compression:", 12) == 0) {
            st = parse_side(whole, "compression", part + 12, &compression, err);
        } else {
            char why[SPEC_MAX + 80];
            snprintf(why, sizeof why, "'%s' is not 'rebound:...' or 'compression:...'", part);
            st = bad_spec(err, whole, why);
        }
        if (st != DS_OK) {
            return st;
        }
        if (slash == NULL) {
            break;
        }
        p = slash + 1;
    }
    ds_damper tmp;
    ds_status st;
    if (rebound.given && compression.given) {
        if (rebound.count == 1 && compression.count == 1) {
            st = ds_damper_asymmetric(&tmp, rebound.v[0], compression.v[0], err);
        } else {
            ds_damper_side r = side_of(&rebound, &compression);
            ds_damper_side c = side_of(&compression, &rebound);
            st = ds_damper_knee(&tmp, &r, &c, err);
        }
    } else {
        /* One side alone: the same curve in both directions. */
        const side_text *s = rebound.given ? &rebound : &compression;
        if (s->count == 1) {
            st = ds_damper_linear(&tmp, s->v[0], err);
        } else {
            ds_damper_side both = side_of(s, NULL);
            st = ds_damper_knee(&tmp, &both, &both, err);
        }
    }
    if (st == DS_OK) {
        *d = tmp;
    } else {
        prefix_spec(err, whole);
    }
    return st;
}

/* The accepted ranges (ranges.h, the CLI's --cs/--rebound/--compression): slopes up to
 * DS_RANGE_SLOPE_MAX, knees within [DS_RANGE_KNEE_MIN, DS_RANGE_KNEE_MAX], for a SPEC given on the
 * command line (--damper), in a study (spec:) or to the server alike. */
static ds_status check_side_ranges(const char *text, const char *name, const ds_damper_side *s, ds_error *err)
{
    char why[160];
    if (s->ls > DS_RANGE_SLOPE_MAX || s->hs > DS_RANGE_SLOPE_MAX) {
        snprintf(why, sizeof why, "%s slope %g N s/m outside the accepted range [0, %g] N s/m", name,
                 s->ls > DS_RANGE_SLOPE_MAX ? s->ls : s->hs, DS_RANGE_SLOPE_MAX);
        return ds_error_set(err, DS_EINVAL, "damper", NAN, "damper '%s': %s", text, why);
    }
    if (isfinite(s->knee) && s->hs != s->ls && (s->knee < DS_RANGE_KNEE_MIN || s->knee > DS_RANGE_KNEE_MAX)) {
        snprintf(why, sizeof why, "%s knee %g m/s outside the accepted range [%g, %g] m/s", name, s->knee,
                 DS_RANGE_KNEE_MIN, DS_RANGE_KNEE_MAX);
        return ds_error_set(err, DS_EINVAL, "damper", NAN, "damper '%s': %s", text, why);
    }
    return DS_OK;
}

static ds_status check_ranges(const char *text, const ds_damper *d, ds_error *err)
{
    if (d->kind == DS_DAMPER_TABLE) {
        return DS_OK; /* a dyno table is measured data, read under its own checks */
    }
    if (d->kind == DS_DAMPER_LINEAR) {
        return check_side_ranges(text, "linear", &d->rebound, err);
    }
    ds_status st = check_side_ranges(text, "rebound", &d->rebound, err);
    return st != DS_OK ? st : check_side_ranges(text, "compression", &d->compression, err);
}

ds_status ds_damper_spec_parse(const char *text, ds_damper *d, ds_error *err)
{
    if (text == NULL || d == NULL) {
        return ds_error_set(err, DS_EINVAL, "damper", NAN, "damper SPEC: no text given; " SPEC_FORMS);
    }
    const char *s = skip_space(text);
    if (strlen(s) >= SPEC_MAX) {
        return ds_error_set(err, DS_EPARSE, "damper", NAN, "damper SPEC of %zu characters is too long (at most %d)",
                            strlen(s), SPEC_MAX - 1);
    }
    if (*s == '\0') {
        return bad_spec(err, text, "empty");
    }
    if (strncmp(s, "table:", 6) == 0) {
        char path[SPEC_MAX];
        if (!trimmed(s + 6, strlen(s + 6), path, sizeof path) || path[0] == '\0') {
            return bad_spec(err, text, "table: needs a file path");
        }
        ds_damper tmp;
        ds_status st = ds_csv_read_damper_table(path, &tmp, err);
        if (st == DS_OK) {
            *d = tmp;
        }
        return st;
    }
    if (strstr(s, "rebound:") != NULL || strstr(s, "compression:") != NULL) {
        ds_damper tmp;
        ds_status st = parse_sides(text, s, &tmp, err);
        if (st == DS_OK) {
            st = check_ranges(text, &tmp, err);
        }
        if (st == DS_OK) {
            *d = tmp;
        }
        return st;
    }
    const char *num = s;
    if (strncmp(s, "linear:", 7) == 0) {
        num = s + 7;
    }
    double c;
    if (!parse_number(num, &c)) {
        return bad_spec(err, text, "not a finite number nor a known form");
    }
    ds_damper tmp;
    ds_status st = ds_damper_linear(&tmp, c, err);
    if (st == DS_OK) {
        st = check_ranges(text, &tmp, err);
        if (st == DS_OK) {
            *d = tmp;
        }
    } else {
        prefix_spec(err, text);
    }
    return st;
}

/* ---- formatting ---------------------------------------------------------------------------- */

/* Shortest of 15 / 17 significant digits that reads back exactly. */
static void fmt_num(double x, char out[32])
{
    ds_number_format(out, 32, x);
}

/* Append text at *used if it fits in buf (len bytes with the NUL); count its length either way. */
static void put_text(char *buf, size_t len, size_t *used, const char *text)
{
    size_t n = strlen(text);
    if (*used < len) {
        size_t room = len - *used - 1;
        size_t copy = n < room ? n : room;
        memcpy(buf + *used, text, copy);
        buf[*used + copy] = '\0';
    }
    *used += n;
}

/* "name:LS" for a straight side (equal slopes), else "name:LS,HS,KNEE". */
static void put_side(char *buf, size_t len, size_t *used, const char *name, const ds_damper_side *side)
{
    char ls[32], hs[32], knee[32], text[128];
    fmt_num(side->ls, ls);
    if (side->hs == side->ls || !isfinite(side->knee)) {
        snprintf(text, sizeof text, "%s:%s", name, ls);
    } else {
        fmt_num(side->hs, hs);
        fmt_num(side->knee, knee);
        snprintf(text, sizeof text, "%s:%s,%s,%s", name, ls, hs, knee);
    }
    put_text(buf, len, used, text);
}

/* Display numbers of a table: 6 significant digits (the text is not read back). */
static void disp_num(double x, char out[32])
{
    snprintf(out, 32, "%.6g", x == 0.0 ? 0.0 : x); /* no "-0" */
}

/* Append the " | "-joined list of n values get(d, i) to out (cap bytes), the middle elided as "..." when
 * the list is longer than TABLE_LIST_FULL, so the line stays short whatever the table's size. */
#define TABLE_LIST_FULL 5 /* lists up to this long are written whole; longer ones keep 2 + 2 ends */
static void put_list(char *out, size_t cap, const ds_damper *d, size_t n, double (*get)(const ds_damper *, size_t))
{
    size_t used = strlen(out);
    for (size_t i = 0; i < n && used < cap; i++) {
        if (n > TABLE_LIST_FULL && i == 2) {
            used += (size_t)snprintf(out + used, cap - used, " | ...");
            i = n - 3; /* the loop goes on with the last two */
            continue;
        }
        char num[32];
        disp_num(get(d, i), num);
        used += (size_t)snprintf(out + used, cap - used, "%s%s", i ? " | " : "", num);
    }
}

static double table_slope(const ds_damper *d, size_t i)
{
    return d->slope[i];
}

static double table_kink(const ds_damper *d, size_t i)
{
    return d->bp[i];
}

static double table_kink_force(const ds_damper *d, size_t i)
{
    return ds_damper_force(d, d->bp[i]);
}

/* A table as its piecewise-linear form, one line for display, e.g.
 * "table (3 pieces): slopes 1500 | 3000 | 1200 N s/m, kinks at 0 | 0.1 m/s (F 0 | 300 N)":
 * the slope of each piece from the most negative velocity up, then the velocities and forces where the
 * slope changes. Dyno rows on one straight line are one piece (the constructor merges them), so the
 * text says what the curve does, not how many rows the file had. A buffer too small gets whole words,
 * then "...". */
static void format_table(const ds_damper *d, char *buf, size_t len, size_t *used)
{
    char text[640];
    size_t n_bp = d->n_bp < DS_DAMPER_MAX_POINTS ? d->n_bp : DS_DAMPER_MAX_POINTS;
    size_t pieces = n_bp + 1;
    snprintf(text, sizeof text, "table (%zu piece%s): slope%s ", pieces, pieces == 1 ? "" : "s",
             pieces == 1 ? "" : "s");
    put_list(text, sizeof text, d, pieces, table_slope);
    size_t k = strlen(text);
    snprintf(text + k, sizeof text - k, " N s/m");
    if (n_bp > 0) {
        k = strlen(text);
        snprintf(text + k, sizeof text - k, ", kink%s at ", n_bp == 1 ? "" : "s");
        put_list(text, sizeof text, d, n_bp, table_kink);
        k = strlen(text);
        snprintf(text + k, sizeof text - k, " m/s (F ");
        put_list(text, sizeof text, d, n_bp, table_kink_force);
        k = strlen(text);
        snprintf(text + k, sizeof text - k, " N)");
    }
    size_t n = strlen(text);
    if (len > 0 && n + 1 > len) {
        /* Cut at a space so no number is left half written, and mark the cut with "...": the kept
         * words, the dots and the NUL fit in len. */
        size_t keep = len >= 4 ? len - 4 : 0;
        while (keep > 0 && text[keep] != ' ') {
            keep--;
        }
        if (len >= 4) {
            memcpy(text + keep, "...", 4);
            put_text(buf, len, used, text);
        }
        *used = n; /* the length the whole text needs */
        return;
    }
    put_text(buf, len, used, text);
}

size_t ds_damper_spec_format(const ds_damper *d, char *buf, size_t len)
{
    size_t used = 0;
    if (buf != NULL && len > 0) {
        buf[0] = '\0';
    } else {
        len = 0;
    }
    if (d == NULL) {
        return 0;
    }
    char num[32];
    switch (d->kind) {
    case DS_DAMPER_LINEAR:
        fmt_num(d->rebound.ls, num);
        put_text(buf, len, &used, num);
        break;
    case DS_DAMPER_ASYMMETRIC:
    case DS_DAMPER_KNEE:
        /* A knee-curve side whose two slopes are equal is a straight line: written as LS alone, as given. */
        put_side(buf, len, &used, "rebound", &d->rebound);
        put_text(buf, len, &used, "/");
        put_side(buf, len, &used, "compression", &d->compression);
        break;
    case DS_DAMPER_TABLE:
    default:
        format_table(d, buf, len, &used);
        break;
    }
    return used;
}
