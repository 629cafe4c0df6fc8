/* csv.c: CSV reading of two-column numeric files (dyno tables, road profiles) and writing of channels
 * and tables (include/dampspec/csv.h). Numbers are parsed and printed under the "C" locale through a
 * per-thread uselocale() (the process locale is never changed), printed as the shortest of %.15g/%.17g that
 * reads back exactly; output goes through atomic_file so a failure leaves no partial file.
 * SPDX-License-Identifier: MIT */
#include <dampspec/csv.h>
#include <dampspec/number_text.h>

#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <dampspec/atomic_file.h>
#include <dampspec/text_input.h>

#define MAX_FIELD 128 /* longest numeric field accepted [characters] */

/* ---- locale ----------------------------------------------------------------------------------------- */

/* Switch this thread to the "C" numeric rules for the duration of one read or write. */
typedef struct c_numeric {
    locale_t c;
    locale_t old;
} c_numeric;

static ds_status c_numeric_enter(c_numeric *cn, ds_error *err)
{
    cn->old = (locale_t)0;
    cn->c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (cn->c == (locale_t)0) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "cannot create the C numeric locale");
    }
    cn->old = uselocale(cn->c);
    return DS_OK;
}

static void c_numeric_leave(c_numeric *cn)
{
    uselocale(cn->old);
    freelocale(cn->c);
}

/* ---- reading ---------------------------------------------------------------------------------------- */

static char *trim(char *s)
{
    while (*s != '\0' && isspace((unsigned char)*s)) {
        s++;
    }
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) {
        *--e = '\0';
    }
    return s;
}

/* Trimmed field without one pair of surrounding double quotes (spreadsheets quote text and sometimes
 * numbers: "velocity","force"). Quotes inside a field are not unescaped: such a field is simply invalid. */
static char *field_text(char *s)
{
    s = trim(s);
    const size_t len = strlen(s);
    if (len >= 2 && s[0] == '"' && s[len - 1] == '"') {
        s[len - 1] = '\0';
        s = trim(s + 1);
    }
    return s;
}

/* Parse field text under the C locale (already active). 0 on success. */
static int parse_number(const char *s, double *out)
{
    return strlen(s) < MAX_FIELD && ds_number_parse(s, out) ? 0 : -1;
}

/* Split a header field "name [unit]" / "name (unit)" into trimmed name and unit ("" if none). 0 on success. */
static int split_unit(char *field, char **name, char **unit)
{
    char *open = strpbrk(field, "[(");
    *unit = field + strlen(field); /* "" */
    if (open != NULL) {
        const char close = *open == '[' ? ']' : ')';
        char *end = strchr(open + 1, close);
        if (end == NULL || trim(end + 1)[0] != '\0') {
            return -1;
        }
        *end = '\0';
        *open = '\0';
        *unit = trim(open + 1);
    }
    *name = trim(field);
    return 0;
}

static int same_name(const char *a, const char *b)
{
    for (; *a != '\0' && *b != '\0'; a++, b++) {
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) {
            return 0;
        }
    }
    return *a == *b;
}

/* Growable pair of columns with the file line of each row. */
typedef struct columns {
    double *c0, *c1;
    size_t *line;
    size_t n, cap;
} columns;

static void columns_free(columns *c)
{
    free(c->c0);
    free(c->c1);
    free(c->line);
    memset(c, 0, sizeof *c);
}

static int columns_push(columns *c, double a, double b, size_t line)
{
    if (c->n == c->cap) {
        const size_t cap = c->cap == 0 ? 64 : 2 * c->cap;
        double *n0 = realloc(c->c0, cap * sizeof *n0);
        if (n0 == NULL) {
            return -1;
        }
        c->c0 = n0;
        double *n1 = realloc(c->c1, cap * sizeof *n1);
        if (n1 == NULL) {
            return -1;
        }
        c->c1 = n1;
        size_t *nl = realloc(c->line, cap * sizeof *nl);
        if (nl == NULL) {
            return -1;
        }
        c->line = nl;
        c->cap = cap;
    }
    c->c0[c->n] = a;
    c->c1[c->n] = b;
    c->line[c->n] = line;
    c->n++;
    return 0;
}

static ds_status check_header(const char *path, size_t lineno, char *f[2], const char *const names[2],
                              const char *const units[2], ds_error *err)
{
    char expected[160] = "";
    if (names != NULL) {
        snprintf(expected, sizeof expected, "'%s,%s'", names[0], names[1]);
    }
    double dummy;
    f[0] = field_text(f[0]);
    f[1] = field_text(f[1]);
    if (parse_number(f[0], &dummy) == 0 && parse_number(f[1], &dummy) == 0) {
        return ds_error_set(err, DS_EPARSE, "path", (double)lineno, "%s:%zu: expected a header line%s%s, found numbers",
                            path, lineno, names != NULL ? " " : "", expected);
    }
    for (size_t k = 0; k < 2; k++) {
        char *name, *unit;
        if (split_unit(f[k], &name, &unit) != 0) {
            return ds_error_set(err, DS_EPARSE, "path", (double)lineno,
                                "%s:%zu: header field %zu: unit must be written 'name [unit]'", path, lineno, k + 1);
        }
        if (names != NULL && names[k] != NULL && !same_name(name, names[k])) {
            return ds_error_set(err, DS_EPARSE, "path", (double)lineno,
                                "%s:%zu: header column %zu is '%s': expected %s", path, lineno, k + 1, name, expected);
        }
        if (unit[0] != '\0' && units != NULL && units[k] != NULL && strcmp(unit, units[k]) != 0) {
            return ds_error_set(err, DS_EPARSE, "path", (double)lineno,
                                "%s:%zu: column '%s' is in %s: values must be in %s (SI units)", path, lineno, name,
                                unit, units[k]);
        }
    }
    return DS_OK;
}

/* Read the file into c (rows with their line numbers). C locale must be active. The file is read whole
 * under the shared text-input limits (text_input.h: size, line length, no NUL byte), then split into
 * lines in place. */
static ds_status read_two(const char *path, const char *const names[2], const char *const units[2], columns *c,
                          ds_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    ds_status st = ds_text_read_file(path, &buf, &len, err);
    if (st != DS_OK) {
        return st;
    }
    size_t lineno = 0;
    int have_header = 0;
    char *next = buf;
    while (next != NULL && next < buf + len) {
        lineno++;
        char *s = next;
        char *nl = strchr(s, '\n');
        if (nl != NULL) {
            *nl = '\0';
            next = nl + 1;
        } else {
            next = NULL;
        }
        if (lineno == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) {
            s += 3; /* UTF-8 byte-order mark written by spreadsheet exports */
        }
        char *hash = strchr(s, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        s = trim(s); /* also drops the LF and a CRLF's CR */
        if (s[0] == '\0') {
            continue;
        }
        char *f[2];
        size_t nf = 1;
        f[0] = s;
        for (char *p = s; *p != '\0'; p++) {
            if (*p == ',') {
                *p = '\0';
                if (nf < 2) {
                    f[nf] = p + 1;
                }
                nf++;
            }
        }
        if (nf != 2) {
            st = ds_error_set(err, DS_EPARSE, "path", (double)lineno,
                              "%s:%zu: %zu field%s, expected 2 separated by ','", path, lineno, nf, nf == 1 ? "" : "s");
            break;
        }
        if (!have_header) {
            if ((st = check_header(path, lineno, f, names, units, err)) != DS_OK) {
                break;
            }
            have_header = 1;
            continue;
        }
        double x[2];
        int bad = -1;
        for (int k = 0; k < 2 && bad < 0; k++) {
            f[k] = field_text(f[k]);
            if (parse_number(f[k], &x[k]) != 0) {
                bad = k;
            }
        }
        if (bad >= 0) {
            st = ds_error_set(err, DS_EPARSE, "path", (double)lineno, "%s:%zu: field %d '%s' is not a finite number%s",
                              path, lineno, bad + 1, f[bad],
                              strchr(f[bad], ';') != NULL ? " (fields are separated by ',')" : "");
            break;
        }
        if (columns_push(c, x[0], x[1], lineno) != 0) {
            st = ds_error_set(err, DS_ENOMEM, "path", NAN, "%s: out of memory at line %zu", path, lineno);
            break;
        }
    }
    if (st == DS_OK && !have_header) {
        st = ds_error_set(err, DS_EPARSE, "path", NAN, "%s: no header line: the file is empty", path);
    }
    if (st == DS_OK && c->n == 0) {
        st = ds_error_set(err, DS_EPARSE, "path", NAN, "%s: no data rows after the header", path);
    }
    free(buf);
    return st;
}

static ds_status read_columns(const char *path, const char *const names[2], const char *const units[2],
                              columns *c, ds_error *err)
{
    memset(c, 0, sizeof *c);
    if (path == NULL || path[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "input path is %s: must name a file",
                            path == NULL ? "NULL" : "empty");
    }
    c_numeric cn = {(locale_t)0, (locale_t)0};
    ds_status st = c_numeric_enter(&cn, err);
    if (st != DS_OK) {
        return st;
    }
    st = read_two(path, names, units, c, err);
    c_numeric_leave(&cn);
    if (st != DS_OK) {
        columns_free(c);
    }
    return st;
}

ds_status ds_csv_read_columns(const char *path, const char *const names[2], const char *const units[2],
                              double **col0, double **col1, size_t *n, ds_error *err)
{
    if (col0 == NULL || col1 == NULL || n == NULL) {
        return ds_error_set(err, DS_EINVAL, "col0", NAN, "csv: output pointers must not be NULL");
    }
    columns c;
    ds_status st = read_columns(path, names, units, &c, err);
    if (st != DS_OK) {
        return st;
    }
    free(c.line);
    *col0 = c.c0;
    *col1 = c.c1;
    *n = c.n;
    return DS_OK;
}

/* A file of more than two columns (a design's spec.csv: velocity, force, force_min, force_max): the
 * column named "velocity" and the column named col, under a header of named fields; every row has as
 * many fields as the header. C locale must be active. */
static ds_status read_picked(const char *path, const char *col, columns *c, ds_error *err)
{
    errno = 0;
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        const int e = errno;
        char why[128];
        if (strerror_r(e, why, sizeof why) != 0) {
            snprintf(why, sizeof why, "error %d", e);
        }
        return ds_error_set(err, DS_EIO, "path", NAN, "cannot open '%s': %s", path, why);
    }
    char *buf = NULL;
    size_t bufsize = 0, lineno = 0, nf_header = 0;
    long iv = -1, ic = -1;
    ds_status st = DS_OK;
    while (st == DS_OK && getline(&buf, &bufsize, fp) >= 0) {
        lineno++;
        char *s = buf;
        if (lineno == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) {
            s += 3;
        }
        char *hash = strchr(s, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        s = trim(s);
        if (s[0] == '\0') {
            continue;
        }
        char *f[16];
        size_t nf = 0;
        char *start = s;
        for (char *p = s;; p++) {
            if (*p == ',' || *p == '\0') {
                int end = *p == '\0';
                *p = '\0';
                if (nf < 16) {
                    f[nf] = field_text(start);
                }
                nf++;
                start = p + 1;
                if (end) {
                    break;
                }
            }
        }
        if (nf > 16) {
            st = ds_error_set(err, DS_EPARSE, "path", (double)lineno, "%s:%zu: %zu fields, at most 16", path, lineno, nf);
            break;
        }
        if (nf_header == 0) {
            nf_header = nf;
            for (size_t k = 0; k < nf; k++) {
                char *name, *unit;
                if (split_unit(f[k], &name, &unit) != 0) {
                    st = ds_error_set(err, DS_EPARSE, "path", (double)lineno,
                                      "%s:%zu: header field %zu: unit must be written 'name [unit]'", path, lineno, k + 1);
                    break;
                }
                if (same_name(name, "velocity")) {
                    iv = (long)k;
                } else if (same_name(name, col)) {
                    ic = (long)k;
                }
            }
            if (st == DS_OK && (iv < 0 || ic < 0)) {
                st = ds_error_set(err, DS_EPARSE, "path", (double)lineno,
                                  "%s:%zu: the header has no '%s' column (needed: velocity and %s)", path, lineno,
                                  iv < 0 ? "velocity" : col, col);
            }
            continue;
        }
        if (nf != nf_header) {
            st = ds_error_set(err, DS_EPARSE, "path", (double)lineno, "%s:%zu: %zu fields, expected %zu as the header",
                              path, lineno, nf, nf_header);
            break;
        }
        double a, b;
        if (parse_number(f[iv], &a) != 0 || parse_number(f[ic], &b) != 0) {
            st = ds_error_set(err, DS_EPARSE, "path", (double)lineno, "%s:%zu: a field is not a finite number", path,
                              lineno);
            break;
        }
        if (columns_push(c, a, b, lineno) != 0) {
            st = ds_error_set(err, DS_ENOMEM, "path", NAN, "%s: out of memory at line %zu", path, lineno);
        }
    }
    if (st == DS_OK && nf_header == 0) {
        st = ds_error_set(err, DS_EPARSE, "path", NAN, "%s: no header line: the file is empty", path);
    }
    if (st == DS_OK && c->n == 0) {
        st = ds_error_set(err, DS_EPARSE, "path", NAN, "%s: no data rows after the header", path);
    }
    free(buf);
    fclose(fp);
    return st;
}

/* Fields in the first line that is not blank or a comment (0 when none can be read). */
static size_t header_fields(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        return 0;
    }
    char *buf = NULL;
    size_t bufsize = 0, nf = 0;
    while (getline(&buf, &bufsize, fp) >= 0) {
        char *hash = strchr(buf, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        char *s = trim(buf);
        if (s[0] == '\0') {
            continue;
        }
        nf = 1;
        for (char *p = s; *p; p++) {
            nf += *p == ',';
        }
        break;
    }
    free(buf);
    fclose(fp);
    return nf;
}

/* PATH:COLUMN (a column of a many-column table such as a design's spec.csv) when PATH itself is not a
 * file and COLUMN is a plain name: splits into file and column. */
static int split_column(const char *path, char *file, size_t len, const char **col)
{
    const char *colon = strrchr(path, ':');
    if (colon == NULL || colon == path || colon[1] == '\0' || access(path, F_OK) == 0) {
        return 0;
    }
    for (const char *q = colon + 1; *q; q++) {
        if (!(*q == '_' || (*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z') || (*q >= '0' && *q <= '9'))) {
            return 0;
        }
    }
    if ((size_t)(colon - path) >= len) {
        return 0;
    }
    memcpy(file, path, (size_t)(colon - path));
    file[colon - path] = '\0';
    *col = colon + 1;
    return 1;
}

ds_status ds_csv_read_damper_table(const char *path, ds_damper *d, ds_error *err)
{
    static const char *const names[2] = {"velocity", "force"};
    static const char *const units[2] = {"m/s", "N"};
    if (d == NULL) {
        return ds_error_set(err, DS_EINVAL, "d", NAN, "csv: damper pointer d is NULL");
    }
    columns c;
    ds_status st;
    char file[1024];
    const char *col = NULL;
    if (path != NULL && split_column(path, file, sizeof file, &col)) {
        path = file;
    }
    if (path != NULL) {
        /* The shared text-input limits first (text_input.h): the many-column reader below goes line by
         * line, and an endless or binary file (/dev/zero) must be refused before any of it. */
        char *text = NULL;
        size_t len = 0;
        st = ds_text_read_file(path, &text, &len, err);
        free(text);
        if (st != DS_OK) {
            return st;
        }
    }
    if (path != NULL && (col != NULL || header_fields(path) > 2)) {
        /* A many-column table: velocity and the chosen column ("force" when none is named). */
        memset(&c, 0, sizeof c);
        c_numeric cn = {(locale_t)0, (locale_t)0};
        st = c_numeric_enter(&cn, err);
        if (st == DS_OK) {
            st = read_picked(path, col != NULL ? col : "force", &c, err);
            c_numeric_leave(&cn);
        }
        if (st != DS_OK) {
            columns_free(&c);
        }
    } else {
        st = read_columns(path, names, units, &c, err);
    }
    if (st != DS_OK) {
        return st;
    }
    size_t bad_row = c.n;
    ds_damper tmp;
    st = ds_damper_table_locate(&tmp, c.c0, c.c1, c.n, &bad_row, err);
    if (st != DS_OK) {
        /* The location in front of the cause; ds_error_prefix shortens a long path, never the cause. */
        if (bad_row < c.n) {
            char where[4096 + 32];
            int w = snprintf(where, sizeof where, "%s:%zu", path, c.line[bad_row]);
            ds_error_prefix(err, w >= 0 && (size_t)w < sizeof where ? where : path);
        } else {
            ds_error_prefix(err, path);
        }
    } else {
        *d = tmp;
    }
    columns_free(&c);
    return st;
}

ds_status ds_csv_read_profile(const char *path, double **t, double **y, size_t *n, ds_error *err)
{
    static const char *const names[2] = {"time", "height"};
    static const char *const units[2] = {"s", "m"};
    if (t == NULL || y == NULL || n == NULL) {
        return ds_error_set(err, DS_EINVAL, "t", NAN, "csv: output pointers must not be NULL");
    }
    columns c;
    ds_status st = read_columns(path, names, units, &c, err);
    if (st != DS_OK) {
        return st;
    }
    /* The rules of ds_road_profile, checked here so the message can name the line. */
    if (c.n < 2) {
        st = ds_error_set(err, DS_EPARSE, "path", NAN, "%s: %zu profile sample: need at least 2", path, c.n);
    } else if (c.c0[0] < 0.0) {
        st = ds_error_set(err, DS_EPARSE, "path", c.c0[0], "%s:%zu: time %g s: must be >= 0", path, c.line[0],
                          c.c0[0]);
    }
    for (size_t i = 1; st == DS_OK && i < c.n; i++) {
        if (!(c.c0[i] > c.c0[i - 1])) {
            st = ds_error_set(err, DS_EPARSE, "path", c.c0[i], "%s:%zu: time %g s not above the previous %g s", path,
                              c.line[i], c.c0[i], c.c0[i - 1]);
        }
    }
    if (st != DS_OK) {
        columns_free(&c);
        return st;
    }
    free(c.line);
    *t = c.c0;
    *y = c.c1;
    *n = c.n;
    return DS_OK;
}

/* ---- writing ---------------------------------------------------------------------------------------- */

/* Shortest round-trip text of x (C locale active): %.15g if it reads back to x, else %.17g, which always
 * does for IEEE doubles. NaN -> "" (an empty field), +-Inf -> "inf" / "-inf". */
static void format_number(double x, char buf[32])
{
    if (isnan(x)) {
        buf[0] = '\0';
        return;
    }
    if (isinf(x)) {
        strcpy(buf, x > 0 ? "inf" : "-inf");
        return;
    }
    ds_number_format(buf, 32, x);
}

static ds_status check_header_text(const char *h, size_t c, ds_error *err)
{
    if (h == NULL || h[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "header", (double)c, "csv: column %zu has no name", c);
    }
    if (strpbrk(h, ",\"\r\n") != NULL) {
        return ds_error_set(err, DS_EINVAL, "header", (double)c,
                            "csv: column %zu name '%s' contains ',', '\"' or a line break: not allowed", c, h);
    }
    return DS_OK;
}

/* Write header and rows; value(c, i) is column c at row i. */
typedef double (*cell_fn)(const void *src, size_t c, size_t i);

static ds_status write_csv(const char *path, size_t ncols, size_t nrows, const char *const header[],
                           const char *const units[], cell_fn cell, const void *src, ds_error *err)
{
    c_numeric cn = {(locale_t)0, (locale_t)0};
    ds_status st = c_numeric_enter(&cn, err);
    if (st != DS_OK) {
        return st;
    }
    ds_atomic_file af;
    st = ds_atomic_open(path, &af, err);
    if (st != DS_OK) {
        c_numeric_leave(&cn);
        return st;
    }
    /* A large buffer: channel files run to millions of numbers. Failure to set it is harmless. */
    setvbuf(af.fp, NULL, _IOFBF, 1 << 16);
    for (size_t c = 0; c < ncols; c++) {
        fputs(header[c], af.fp);
        if (units != NULL && units[c] != NULL && units[c][0] != '\0') {
            fprintf(af.fp, " [%s]", units[c]);
        }
        fputc(c + 1 < ncols ? ',' : '\n', af.fp);
    }
    char num[32];
    for (size_t i = 0; i < nrows && !ferror(af.fp); i++) {
        for (size_t c = 0; c < ncols; c++) {
            format_number(cell(src, c, i), num);
            fputs(num, af.fp);
            fputc(c + 1 < ncols ? ',' : '\n', af.fp);
        }
    }
    st = ds_atomic_commit(&af, err);
    c_numeric_leave(&cn);
    return st;
}

static double channel_cell(const void *src, size_t c, size_t i)
{
    const ds_channels *ch = src;
    return ch->data[c * ch->n + i];
}

static double table_cell(const void *src, size_t c, size_t i)
{
    const double *const *cols = src;
    return cols[c][i];
}

ds_status ds_csv_write_channels(const char *path, const ds_channels *ch, ds_error *err)
{
    if (ch == NULL || ch->n_ch == 0 || ch->n_ch > DS_MAX_CHANNELS || (ch->n > 0 && ch->data == NULL)) {
        return ds_error_set(err, DS_EINVAL, "ch", ch != NULL ? (double)ch->n_ch : NAN,
                            "csv: channels are %s: need 1 to %d channels with data", ch == NULL ? "NULL" : "empty",
                            DS_MAX_CHANNELS);
    }
    ds_status st;
    for (size_t c = 0; c < ch->n_ch; c++) {
        if ((st = check_header_text(ch->name[c], c, err)) != DS_OK) {
            return st;
        }
        if (ch->unit[c] != NULL && strpbrk(ch->unit[c], ",\"\r\n[]") != NULL) {
            return ds_error_set(err, DS_EINVAL, "unit", (double)c, "csv: unit '%s' of channel '%s' is not writable",
                                ch->unit[c], ch->name[c]);
        }
    }
    return write_csv(path, ch->n_ch, ch->n, ch->name, ch->unit, channel_cell, ch, err);
}

ds_status ds_csv_write_table(const char *path, const char *const header[], size_t ncols, const double *const cols[],
                             size_t nrows, ds_error *err)
{
    if (header == NULL || cols == NULL || ncols == 0) {
        return ds_error_set(err, DS_EINVAL, "ncols", (double)ncols,
                            "csv: table needs ncols >= 1 (got %zu) with a header and a column array each", ncols);
    }
    ds_status st;
    for (size_t c = 0; c < ncols; c++) {
        if ((st = check_header_text(header[c], c, err)) != DS_OK) {
            return st;
        }
        if (nrows > 0 && cols[c] == NULL) {
            return ds_error_set(err, DS_EINVAL, "cols", (double)c, "csv: column %zu ('%s') has no data", c, header[c]);
        }
    }
    return write_csv(path, ncols, nrows, header, NULL, table_cell, cols, err);
}
