/* design_target.c: the text of a design target, "METRIC OP VALUE [+- X%]" (OP <=, >= or =; the
 * metric in the one grammar of metric.h), read the same by `dampspec design --target` and `dampspec
 * serve`'s design jobs.
 * SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/design_io.h>

ds_status ds_design_target_parse(const char *what, const char *text, const ds_metric_context *ctx, ds_design_target *t,
                                 ds_error *err)
{
    const char *op = strpbrk(text, "<>=");
    if (op == NULL) {
        return ds_error_set(err, DS_EINVAL, what, NAN,
                            "%s '%s': expected 'METRIC OP VALUE' with OP one of <=, >=, = (e.g. "
                            "'body.zeta = 0.3')",
                            what, text);
    }
    memset(t, 0, sizeof *t);
    size_t oplen = 1;
    if (op[0] == '<' || op[0] == '>') {
        if (op[1] != '=') {
            return ds_error_set(err, DS_EINVAL, what, NAN,
                                "%s '%s': operator '%c' is not accepted: use <=, >= or =", what, text, op[0]);
        }
        t->op = op[0] == '<' ? DS_DESIGN_LE : DS_DESIGN_GE;
        oplen = 2;
    } else {
        t->op = DS_DESIGN_EQ;
        if (op[1] == '=') {
            oplen = 2;
        }
    }
    char metric[256];
    size_t ml = (size_t)(op - text);
    while (ml > 0 && isspace((unsigned char)text[ml - 1])) {
        ml--;
    }
    const char *ms = text;
    while (*ms && isspace((unsigned char)*ms)) {
        ms++;
        ml--;
    }
    if (ml == 0 || ml >= sizeof metric) {
        return ds_error_set(err, DS_EINVAL, what, NAN, "%s '%s': no metric before the operator", what, text);
    }
    memcpy(metric, ms, ml);
    metric[ml] = '\0';
    const char *rest = op + oplen;
    char *end = NULL;
    errno = 0;
    double v = strtod(rest, &end);
    if (end == rest || errno == ERANGE || !isfinite(v)) {
        return ds_error_set(err, DS_EINVAL, what, NAN, "%s '%s': the value after '%.*s' must be a finite number", what,
                            text, (int)oplen, op);
    }
    t->value = v;
    t->tol_rel = DS_DESIGN_EQ_TOL_DEFAULT;
    while (*end && isspace((unsigned char)*end)) {
        end++;
    }
    if (strncmp(end, "+-", 2) == 0 || strncmp(end, "\xc2\xb1", 2) == 0) {
        const char *q = end + 2;
        char *e2 = NULL;
        errno = 0;
        double tol = strtod(q, &e2);
        while (e2 && *e2 && isspace((unsigned char)*e2)) {
            e2++;
        }
        if (t->op != DS_DESIGN_EQ || e2 == q || *e2 != '%' || !(tol > 0.0 && tol < 100.0)) {
            return ds_error_set(err, DS_EINVAL, what, NAN,
                                "%s '%s': a tolerance is written '+- X%%' with 0 < X < 100, after an "
                                "'=' target",
                                what, text);
        }
        t->tol_rel = tol / 100.0;
        t->tol_given = 1;
        end = e2 + 1;
        while (*end && isspace((unsigned char)*end)) {
            end++;
        }
    }
    if (*end != '\0') {
        return ds_error_set(err, DS_EINVAL, what, NAN, "%s '%s': unexpected '%s' after the value", what, text, end);
    }
    const ds_status st = ds_metric_grammar_parse(metric, ctx, &t->metric, err);
    if (st != DS_OK) {
        char pre[300];
        snprintf(pre, sizeof pre, "%s '%s'", what, text);
        ds_error_prefix(err, pre);
        return st;
    }
    return DS_OK;
}
