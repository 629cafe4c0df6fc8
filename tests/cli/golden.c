/* golden.c: runs one golden CLI case (see the convention at the top of tests/cli/CMakeLists.txt):
 * executes dampspec with the case's argument line, then checks the exit status, the JSON on stdout
 * against <case>.expected.json (trees compared key by key, numbers to a relative tolerance), stderr and
 * stdout substrings, files that must or must not exist, and that no NaN or Inf ever reaches stdout.
 * SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#define DEFAULT_RTOL 1e-9 /* linear results equal an independent computation to 1e-9 (DESIGN 6) */
#define DEFAULT_ATOL 0.0  /* an expected 0 must then be met exactly unless the .tol file says otherwise */
#define MAX_ARGS 256
#define MAX_RULES 64
#define MAX_REPORTED 40 /* mismatches printed before the rest are only counted */

typedef struct rule {
    char path[256]; /* JSON path prefix, e.g. "metrics.body.settling_time" or "modes[1]" */
    double rtol, atol;
} rule;

typedef struct golden {
    const char *name;
    char dir[4096];  /* cases folder */
    char data[4096]; /* tests folder (@DATA@) */
    char out[4096];  /* scratch folder of this case (@OUT@) */
    double rtol, atol;
    rule rules[MAX_RULES];
    size_t n_rules;
    int failures;
    int reported;
} golden;

static void fail_msg(golden *g, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void fail_msg(golden *g, const char *fmt, ...)
{
    g->failures++;
    if (g->reported++ >= MAX_REPORTED) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "FAIL %s: ", g->name);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

/* Whole file into a malloc'd string (NULL if it does not exist). */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 4096, len = 0;
    char *s = malloc(cap);
    size_t k;
    while (s != NULL && (k = fread(s + len, 1, cap - len - 1, f)) > 0) {
        len += k;
        if (len + 1 >= cap) {
            char *t = realloc(s, cap * 2);
            if (t == NULL) {
                free(s);
                s = NULL;
                break;
            }
            s = t;
            cap *= 2;
        }
    }
    fclose(f);
    if (s != NULL) {
        s[len] = '\0';
    }
    return s;
}

static char *case_file(const golden *g, const char *suffix)
{
    char path[4352];
    snprintf(path, sizeof path, "%s/%s%s", g->dir, g->name, suffix);
    return slurp(path);
}

/* Replace @DATA@, @OUT@ and @CASES@ in a token. */
static char *substitute(const golden *g, const char *token)
{
    char buf[8192];
    size_t used = 0;
    for (const char *p = token; *p && used + 1 < sizeof buf;) {
        const char *rep = NULL;
        size_t skip = 0;
        if (strncmp(p, "@DATA@", 6) == 0) {
            rep = g->data;
            skip = 6;
        } else if (strncmp(p, "@OUT@", 5) == 0) {
            rep = g->out;
            skip = 5;
        } else if (strncmp(p, "@CASES@", 7) == 0) {
            rep = g->dir;
            skip = 7;
        }
        if (rep != NULL) {
            used += (size_t)snprintf(buf + used, sizeof buf - used, "%s", rep);
            if (used >= sizeof buf) {
                used = sizeof buf - 1;
            }
            p += skip;
        } else {
            buf[used++] = *p++;
        }
    }
    buf[used] = '\0';
    return strdup(buf);
}

/* Split the argument line into words: white space separates, '...' and "..." quote, # starts a comment
 * line. Returns the count; argv[0] is left for the program. */
static int split_args(const golden *g, const char *text, char *argv[], int cap)
{
    int n = 1;
    const char *p = text;
    while (*p && n < cap - 1) {
        while (*p && isspace((unsigned char)*p)) {
            p++;
        }
        if (*p == '#') {
            while (*p && *p != '\n') {
                p++;
            }
            continue;
        }
        if (!*p) {
            break;
        }
        char word[4096];
        size_t k = 0;
        while (*p && !isspace((unsigned char)*p) && k + 1 < sizeof word) {
            if (*p == '\'' || *p == '"') {
                char q = *p++;
                while (*p && *p != q && k + 1 < sizeof word) {
                    word[k++] = *p++;
                }
                if (*p == q) {
                    p++;
                }
            } else {
                word[k++] = *p++;
            }
        }
        word[k] = '\0';
        argv[n++] = substitute(g, word);
    }
    argv[n] = NULL;
    return n;
}

/* Make the scratch folder and empty it of regular files from an earlier run. */
static int prepare_out(const char *dir)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        return -1;
    }
    DIR *d = opendir(dir);
    if (d == NULL) {
        return -1;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        char path[4352];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            unlink(path);
        }
    }
    closedir(d);
    return 0;
}

/* Run prog with argv, stdout and stderr to files; returns the exit status or -1. */
static int run(const char *prog, char *argv[], const char *out_path, const char *err_path)
{
    pid_t pid = fork();
    if (pid < 0) {
        return -1;
    }
    if (pid == 0) {
        int fo = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        int fe = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0) {
            _exit(127);
        }
        close(fo);
        close(fe);
        argv[0] = (char *)prog;
        execv(prog, argv);
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            return -1;
        }
    }
    if (WIFSIGNALED(status)) {
        return 128 + WTERMSIG(status);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* A tolerance word as a number: the whole word must read as a finite number >= 0, so a keyword in a
 * number's place ("atol") is an error instead of silently reading as 0. */
static int tol_number(const char *word, double *out)
{
    char *end = NULL;
    double x = strtod(word, &end);
    if (end == word || *end != '\0' || !isfinite(x) || x < 0.0) {
        return 0;
    }
    *out = x;
    return 1;
}

/* One line of a .tol file (comment already cut): "rtol X", "atol X", or "at PATH" followed by one or
 * both of "rtol R" and "atol A" in either order; what a rule leaves out is the case's default at the
 * time of the line. Returns 1 if understood, 0 for a blank line, -1 for a line it cannot read. */
static int parse_tolerance_line(golden *g, const char *line)
{
    char w[7][256];
    int k = sscanf(line, "%255s %255s %255s %255s %255s %255s %255s", w[0], w[1], w[2], w[3], w[4], w[5], w[6]);
    if (k <= 0) {
        return 0;
    }
    if (k == 2 && (strcmp(w[0], "rtol") == 0 || strcmp(w[0], "atol") == 0)) {
        return tol_number(w[1], strcmp(w[0], "rtol") == 0 ? &g->rtol : &g->atol) ? 1 : -1;
    }
    if (strcmp(w[0], "at") != 0 || (k != 4 && k != 6) || g->n_rules >= MAX_RULES) {
        return -1;
    }
    rule r;
    snprintf(r.path, sizeof r.path, "%s", w[1]);
    r.rtol = g->rtol;
    r.atol = g->atol;
    int seen_rtol = 0, seen_atol = 0;
    for (int j = 2; j + 1 < k; j += 2) {
        int is_rtol = strcmp(w[j], "rtol") == 0;
        int is_atol = strcmp(w[j], "atol") == 0;
        if ((!is_rtol && !is_atol) || (is_rtol && seen_rtol) || (is_atol && seen_atol) ||
            !tol_number(w[j + 1], is_rtol ? &r.rtol : &r.atol)) {
            return -1;
        }
        seen_rtol |= is_rtol;
        seen_atol |= is_atol;
    }
    g->rules[g->n_rules++] = r;
    return 1;
}

/* Tolerances of the case's .tol file; '#' starts a comment. */
static void read_tolerances(golden *g)
{
    g->rtol = DEFAULT_RTOL;
    g->atol = DEFAULT_ATOL;
    char *text = case_file(g, ".tol");
    if (text == NULL) {
        return;
    }
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *hash = strchr(line, '#');
        if (hash) {
            *hash = '\0';
        }
        if (parse_tolerance_line(g, line) < 0) {
            fail_msg(g, ".tol: cannot read line '%s' (accepted: rtol X | atol X | at PATH rtol R [atol A] | "
                        "at PATH atol A [rtol R], numbers >= 0)",
                     line);
        }
    }
    free(text);
}

/* The most specific rule whose path is a prefix of path (at a '.' or '[' boundary). */
static void tolerance_for(const golden *g, const char *path, double *rtol, double *atol)
{
    *rtol = g->rtol;
    *atol = g->atol;
    size_t best = 0;
    for (size_t i = 0; i < g->n_rules; i++) {
        size_t n = strlen(g->rules[i].path);
        if (strncmp(path, g->rules[i].path, n) == 0 && (path[n] == '\0' || path[n] == '.' || path[n] == '[') &&
            n >= best) {
            best = n;
            *rtol = g->rules[i].rtol;
            *atol = g->rules[i].atol;
        }
    }
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT:
        return "object";
    case JSON_ARRAY:
        return "array";
    case JSON_STRING:
        return "string";
    case JSON_INTEGER:
    case JSON_REAL:
        return "number";
    case JSON_TRUE:
    case JSON_FALSE:
        return "boolean";
    default:
        return "null";
    }
}

/* Every key of expected must be in actual with an equal value: objects key by key (actual may have
 * more keys; expected keys starting with '_' are notes and skipped), arrays element by element with
 * equal lengths, numbers to |a - e| <= rtol |e| + atol, everything else exactly. */
static void compare(golden *g, const char *path, const json_t *exp, const json_t *act)
{
    if (act == NULL) {
        fail_msg(g, "%s: missing in the output", path);
        return;
    }
    if (json_is_number(exp) && json_is_number(act)) {
        double e = json_number_value(exp), a = json_number_value(act);
        double rtol, atol;
        tolerance_for(g, path, &rtol, &atol);
        double diff = fabs(a - e);
        if (!(diff <= rtol * fabs(e) + atol)) {
            fail_msg(g, "%s: %.17g, expected %.17g (relative difference %.3g > rtol %.3g, atol %.3g)", path, a, e,
                     e != 0.0 ? diff / fabs(e) : diff, rtol, atol);
        }
        return;
    }
    if (type_name(exp) != type_name(act)) { /* the same static text for the same kind */
        fail_msg(g, "%s: a %s, expected a %s", path, type_name(act), type_name(exp));
        return;
    }
    char sub[1024];
    if (json_is_object(exp)) {
        const char *key;
        json_t *v;
        json_object_foreach((json_t *)exp, key, v)
        {
            if (key[0] == '_') {
                continue;
            }
            snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", key);
            compare(g, sub, v, json_object_get(act, key));
        }
    } else if (json_is_array(exp)) {
        size_t n = json_array_size(exp), m = json_array_size(act);
        if (n != m) {
            fail_msg(g, "%s: %zu elements, expected %zu", path, m, n);
            return;
        }
        for (size_t i = 0; i < n; i++) {
            snprintf(sub, sizeof sub, "%s[%zu]", path, i);
            compare(g, sub, json_array_get(exp, i), json_array_get(act, i));
        }
    } else if (json_is_string(exp)) {
        if (strcmp(json_string_value(exp), json_string_value(act)) != 0) {
            fail_msg(g, "%s: \"%s\", expected \"%s\"", path, json_string_value(act), json_string_value(exp));
        }
    } else if (!json_equal((json_t *)exp, (json_t *)act)) {
        fail_msg(g, "%s: %s differs", path, type_name(exp));
    }
}

/* Each non-empty, non-comment line of the case file must occur in text. */
static void check_substrings(golden *g, const char *suffix, const char *text, const char *what)
{
    char *lines = case_file(g, suffix);
    if (lines == NULL) {
        return;
    }
    char *save = NULL;
    for (char *line = strtok_r(lines, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (line[0] == '#' || line[0] == '\0') {
            continue;
        }
        char *want = substitute(g, line);
        if (strstr(text ? text : "", want) == NULL) {
            fail_msg(g, "%s does not contain \"%s\"; it was:\n%s", what, want, text ? text : "");
        }
        free(want);
    }
    free(lines);
}

/* Paths listed in the case file must (want = 1) or must not (want = 0) exist after the run. */
static void check_files(golden *g, const char *suffix, int want)
{
    char *lines = case_file(g, suffix);
    if (lines == NULL) {
        return;
    }
    char *save = NULL;
    for (char *line = strtok_r(lines, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (line[0] == '#' || line[0] == '\0') {
            continue;
        }
        char *path = substitute(g, line);
        struct stat st;
        int exists = stat(path, &st) == 0;
        if (exists != want) {
            fail_msg(g, "%s %s", path, want ? "was not written" : "exists but must not");
        }
        free(path);
    }
    free(lines);
}

/* Lines "PATH :: TEXT": the file at PATH (with @OUT@ etc.) must contain TEXT (e.g. a CSV header). */
static void check_file_contents(golden *g)
{
    char *lines = case_file(g, ".contains");
    if (lines == NULL) {
        return;
    }
    char *save = NULL;
    for (char *line = strtok_r(lines, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (line[0] == '#' || line[0] == '\0') {
            continue;
        }
        char *sep = strstr(line, " :: ");
        if (sep == NULL) {
            fail_msg(g, ".contains: line '%s' is not 'PATH :: TEXT'", line);
            continue;
        }
        *sep = '\0';
        char *path = substitute(g, line);
        char *text = slurp(path);
        if (text == NULL) {
            fail_msg(g, "%s was not written", path);
        } else if (strstr(text, sep + 4) == NULL) {
            fail_msg(g, "%s does not contain \"%s\"; it starts:\n%.500s", path, sep + 4, text);
        }
        free(text);
        free(path);
    }
    free(lines);
}

/* "nan" or "inf" as a word of their own (any case) means a NaN or Inf leaked into the output. */
static void check_no_nan(golden *g, const char *text)
{
    if (text == NULL) {
        return;
    }
    for (const char *p = text; *p; p++) {
        if ((strncasecmp(p, "nan", 3) == 0 || strncasecmp(p, "inf", 3) == 0) &&
            (p == text || !isalnum((unsigned char)p[-1])) && !isalnum((unsigned char)p[3]) && p[3] != '_') {
            const char *ctx = p > text + 40 ? p - 40 : text;
            fail_msg(g, "stdout contains '%.3s' near \"%.80s\"", p, ctx);
            return;
        }
    }
}

/* golden --self-test: the .tol grammar as documented in tests/cli/CMakeLists.txt, line by line, and a
 * number that only the atol of an "at PATH rtol R atol A" rule lets pass (an earlier parser read the
 * word "atol" as the number, so that atol became 0 without a word). Exit 0 when every check holds. */
static void expect_rule(golden *g, size_t i, const char *path, double rtol, double atol)
{
    if (i >= g->n_rules) {
        fail_msg(g, "rule %zu missing (%zu rules)", i, g->n_rules);
        return;
    }
    const rule *r = &g->rules[i];
    /* The numbers are parsed from short decimal text: exact equality with the same literal is right. */
    if (strcmp(r->path, path) != 0 || r->rtol != rtol || r->atol != atol) {
        fail_msg(g, "rule %zu: at %s rtol %.17g atol %.17g, expected at %s rtol %.17g atol %.17g", i, r->path, r->rtol,
                 r->atol, path, rtol, atol);
    }
}

static int self_test(void)
{
    golden g;
    memset(&g, 0, sizeof g);
    g.name = "self-test";
    g.rtol = DEFAULT_RTOL;
    g.atol = DEFAULT_ATOL;
    static const char *const good[] = {"rtol 1e-8",
                                       "at metrics[0].relative_pct rtol 2e-8 atol 1e-7",
                                       "at metrics[1] atol 3e-7",
                                       "at runs rtol 4e-6",
                                       "at effects atol 5e-11 rtol 6e-9",
                                       "atol 1e-12",
                                       "at modes[1] rtol 7e-9",
                                       "   "};
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        if (parse_tolerance_line(&g, good[i]) < 0) {
            fail_msg(&g, "'%s' is documented but was refused", good[i]);
        }
    }
    if (g.rtol != 1e-8 || g.atol != 1e-12) {
        fail_msg(&g, "defaults rtol %.17g atol %.17g, expected 1e-8 and 1e-12", g.rtol, g.atol);
    }
    expect_rule(&g, 0, "metrics[0].relative_pct", 2e-8, 1e-7);
    expect_rule(&g, 1, "metrics[1]", 1e-8, 3e-7);
    expect_rule(&g, 2, "runs", 4e-6, 0.0);
    expect_rule(&g, 3, "effects", 6e-9, 5e-11);
    expect_rule(&g, 4, "modes[1]", 7e-9, 1e-12);
    if (g.n_rules != 5) {
        fail_msg(&g, "%zu rules, expected 5", g.n_rules);
    }
    static const char *const bad[] = {"at p rtol 1e-8 atol",  "at p rtol atol 1e-7", "at p rtol 1e-8 rtol 1e-7",
                                      "at p rtol -1",         "at p rtol 1e-8x",     "rtol",
                                      "atol 1 2",             "at p",                "at p tol 1e-8",
                                      "at p rtol 1e-8 atol 1e-7 extra"};
    const size_t n_good = g.n_rules;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (parse_tolerance_line(&g, bad[i]) >= 0) {
            fail_msg(&g, "'%s' is not in the grammar but was accepted", bad[i]);
        }
    }
    if (g.n_rules != n_good) {
        fail_msg(&g, "a refused line added a rule");
    }
    /* End to end: expected 0, actual 5e-8 passes only through the rule's atol 1e-7. */
    json_t *exp = json_loads("{\"metrics\": [{\"relative_pct\": {\"a\": 0.0}}]}", 0, NULL);
    json_t *act = json_loads("{\"metrics\": [{\"relative_pct\": {\"a\": 5e-8}}]}", 0, NULL);
    const int before = g.failures;
    compare(&g, "", exp, act);
    if (g.failures != before) {
        fprintf(stderr, "self-test: the atol of 'at PATH rtol R atol A' was not applied\n");
    }
    json_decref(exp);
    json_decref(act);
    if (g.failures > 0) {
        fprintf(stderr, "self-test: %d check(s) failed\n", g.failures);
        return 1;
    }
    printf("self-test: ok\n");
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--self-test") == 0) {
        return self_test();
    }
    if (argc != 6) {
        fprintf(stderr, "usage: golden DAMPSPEC CASES_DIR CASE DATA_DIR OUT_DIR | golden --self-test\n");
        return 2;
    }
    golden g;
    memset(&g, 0, sizeof g);
    const char *prog = argv[1];
    snprintf(g.dir, sizeof g.dir, "%s", argv[2]);
    g.name = argv[3];
    snprintf(g.data, sizeof g.data, "%s", argv[4]);
    snprintf(g.out, sizeof g.out, "%s", argv[5]);
    char *args_text = case_file(&g, ".args");
    if (args_text == NULL) {
        fprintf(stderr, "FAIL %s: %s/%s.args is missing\n", g.name, g.dir, g.name);
        return 1;
    }
    read_tolerances(&g);
    if (prepare_out(g.out) != 0) {
        fprintf(stderr, "FAIL %s: cannot prepare %s: %s\n", g.name, g.out, strerror(errno));
        return 1;
    }
    char *cargv[MAX_ARGS];
    int cargc = split_args(&g, args_text, cargv, MAX_ARGS);
    free(args_text);

    char out_path[4352], err_path[4352];
    snprintf(out_path, sizeof out_path, "%s/stdout.txt", g.out);
    snprintf(err_path, sizeof err_path, "%s/stderr.txt", g.out);
    int status = run(prog, cargv, out_path, err_path);
    char *out = slurp(out_path);
    char *err = slurp(err_path);

    int want_status = 0;
    char *st_text = case_file(&g, ".status");
    if (st_text != NULL) {
        want_status = atoi(st_text);
        free(st_text);
    }
    if (status != want_status) {
        fail_msg(&g, "exit status %d, expected %d; stderr:\n%s", status, want_status, err ? err : "");
    }
    if (want_status == 0 && status == 0 && err != NULL && err[0] != '\0') {
        /* Successful runs print nothing on stderr unless the case says what. */
        char *allowed = case_file(&g, ".stderr");
        if (allowed == NULL) {
            fail_msg(&g, "stderr is not empty:\n%s", err);
        }
        free(allowed);
    }
    if (want_status != 0) {
        size_t lines = 0;
        for (const char *p = err ? err : ""; *p; p++) {
            lines += *p == '\n';
        }
        if (lines != 1 || strncmp(err, "dampspec: error: ", 17) != 0) {
            fail_msg(&g, "a failure must print one line starting \"dampspec: error: \"; stderr was:\n%s",
                     err ? err : "");
        }
    }
    char *expected = case_file(&g, ".expected.json");
    if (expected != NULL) {
        json_error_t jerr;
        json_t *exp = json_loads(expected, 0, &jerr);
        json_t *act = out ? json_loads(out, 0, &jerr) : NULL;
        if (exp == NULL) {
            fail_msg(&g, "%s.expected.json is not JSON", g.name);
        } else if (act == NULL) {
            fail_msg(&g, "stdout is not one JSON value (%s at line %d); it was:\n%.2000s", jerr.text, jerr.line,
                     out ? out : "");
        } else {
            compare(&g, "", exp, act);
        }
        json_decref(exp);
        json_decref(act);
        free(expected);
    }
    check_substrings(&g, ".stderr", err, "stderr");
    check_substrings(&g, ".stdout", out, "stdout");
    check_files(&g, ".exists", 1);
    check_files(&g, ".absent", 0);
    check_file_contents(&g);
    check_no_nan(&g, out);
    for (int i = 1; i < cargc; i++) {
        free(cargv[i]);
    }
    free(out);
    free(err);
    if (g.failures > 0) {
        fprintf(stderr, "%s: %d check(s) failed\n", g.name, g.failures);
        return 1;
    }
    printf("%s: ok\n", g.name);
    return 0;
}
