/* report_html.c: the report's HTML text: escaping, sections, paragraphs, embedded PNG figures (base64) and
 * the page head with its style sheet and navigation.
 * SPDX-License-Identifier: MIT */
#include "report_impl.h"

/* ---- HTML text ---------------------------------------------------------------------------------- */

/* Text into HTML: the five characters that matter escaped. */
void rp_html(ds_strbuf *b, const char *text)
{
    for (const char *p = text ? text : ""; *p; p++) {
        switch (*p) {
        case '<':
            ds_strbuf_put(b, "&lt;", 4);
            break;
        case '>':
            ds_strbuf_put(b, "&gt;", 4);
            break;
        case '&':
            ds_strbuf_put(b, "&amp;", 5);
            break;
        case '"':
            ds_strbuf_put(b, "&quot;", 6);
            break;
        case '\'':
            ds_strbuf_put(b, "&#39;", 5);
            break;
        default:
            ds_strbuf_put(b, p, 1);
        }
    }
}

size_t ds_report_base64(const unsigned char *data, size_t n, char *out, size_t cap)
{
    static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    size_t need = 4 * ((n + 2) / 3);
    if (out == NULL || cap < need + 1) {
        if (out != NULL && cap > 0) {
            out[0] = '\0';
        }
        return need;
    }
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)data[i] << 16;
        if (i + 1 < n) {
            v |= (unsigned)data[i + 1] << 8;
        }
        if (i + 2 < n) {
            v |= data[i + 2];
        }
        out[o++] = alphabet[(v >> 18) & 63];
        out[o++] = alphabet[(v >> 12) & 63];
        out[o++] = i + 1 < n ? alphabet[(v >> 6) & 63] : '=';
        out[o++] = i + 2 < n ? alphabet[v & 63] : '=';
    }
    out[o] = '\0';
    return need;
}

ds_status rp_embed_png(rctx *c, const char *path, const char *alt, const char *caption)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return ds_error_set(c->err, DS_EIO, "output", NAN, "cannot read back '%s': %s", path,
                            ds_strerror(errno, (char[128]){0}, 128));
    }
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *data = size > 0 ? malloc((size_t)size) : NULL;
    size_t got = data ? fread(data, 1, (size_t)size, f) : 0;
    fclose(f);
    if (data == NULL && size > 0) {
        return rp_oom(c, "report"); /* the machine's memory, not the file */
    }
    if (data == NULL || got != (size_t)size) {
        free(data);
        return ds_error_set(c->err, DS_EIO, "output", NAN, "cannot read back '%s'", path);
    }
    size_t need = ds_report_base64(data, got, NULL, 0);
    char *b64 = malloc(need + 1);
    if (b64 == NULL) {
        free(data);
        return rp_oom(c, "report");
    }
    ds_report_base64(data, got, b64, need + 1);
    free(data);
    ds_strbuf_printf(&c->html, "<figure><img alt=\"");
    rp_html(&c->html, alt);
    ds_strbuf_printf(&c->html, "\" src=\"data:image/png;base64,");
    ds_strbuf_put(&c->html, b64, need);
    ds_strbuf_printf(&c->html, "\"><figcaption>");
    rp_html(&c->html, caption);
    ds_strbuf_printf(&c->html, "</figcaption></figure>\n");
    free(b64);
    return c->html.failed ? rp_oom(c, "report") : DS_OK;
}

void rp_section(rctx *c, const char *id, const char *title, const char *read)
{
    ds_strbuf_printf(&c->html, "<section id=\"%s\"><h2>", id);
    rp_html(&c->html, title);
    ds_strbuf_printf(&c->html, "</h2>\n<p class=\"read\">");
    rp_html(&c->html, read);
    ds_strbuf_printf(&c->html, "</p>\n");
}

void rp_section_end(rctx *c)
{
    ds_strbuf_printf(&c->html, "</section>\n");
}

void rp_para(rctx *c, const char *text)
{
    ds_strbuf_printf(&c->html, "<p>");
    rp_html(&c->html, text);
    ds_strbuf_printf(&c->html, "</p>\n");
}

/* ---- the page ------------------------------------------------------------------------------------------- */

static const char css[] =
    "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;max-width:1240px;"
    "margin:2em auto;padding:0 1em;color:#1a1a1a;line-height:1.45}"
    "h1{font-size:1.7em;margin-bottom:.2em}h2{border-bottom:2px solid #0072b2;padding-bottom:.2em;margin-top:2em}"
    "p.read{font-style:italic;color:#333;background:#f3f7fb;border-left:4px solid #0072b2;padding:.4em .8em}"
    "table{border-collapse:collapse;margin:.8em 0;font-size:.92em}"
    "th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f0f0f0}"
    "td:first-child,th:first-child{text-align:left}code{font-size:.9em}"
    "figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}"
    "figcaption{font-size:.9em;color:#444}nav a{margin-right:1em}.meta{color:#555}"
    "tr.warning td{background:#fff4e0;text-align:left}"
    ".group{border-left:2px solid #888}";

void rp_page_head(rctx *c)
{
    const ds_study *s = c->s;
    ds_strbuf_printf(&c->html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                               "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>");
    rp_html(&c->html, s->title);
    ds_strbuf_printf(&c->html, "</title><style>%s</style></head><body>\n<h1>", css);
    rp_html(&c->html, s->title);
    ds_strbuf_printf(&c->html, "</h1>\n<p class=\"meta\">dampspec report of ");
    rp_html(&c->html, s->source);
    ds_strbuf_printf(&c->html, ". Every number here is also in results.json; SI units throughout.</p>\n");
    if (s->description[0] != '\0') {
        rp_para(c, s->description);
    }
    const ds_study_analyses *a = &s->analyses;
    ds_strbuf_printf(&c->html, "<nav><a href=\"#vehicle\">vehicle</a><a href=\"#dampers\">dampers</a>"
                               "<a href=\"#warnings\">input checks</a>");
    if (a->modes) {
        ds_strbuf_printf(&c->html, "<a href=\"#modes\">modes</a>");
    }
    if (a->vary) {
        ds_strbuf_printf(&c->html, "<a href=\"#vary\">parameter study</a>");
    }
    if (a->frf) {
        ds_strbuf_printf(&c->html, "<a href=\"#frf\">frequency response</a>");
    }
    if (a->step) {
        ds_strbuf_printf(&c->html, "<a href=\"#step\">step</a>");
    }
    if (a->compare) {
        ds_strbuf_printf(&c->html, "<a href=\"#compare\">comparison</a>");
    }
    if (a->sweep) {
        ds_strbuf_printf(&c->html, "<a href=\"#sectors\">sectors</a>");
    }
    if (a->doe) {
        ds_strbuf_printf(&c->html, "<a href=\"#doe\">DoE</a>");
    }
    if (a->match) {
        ds_strbuf_printf(&c->html, "<a href=\"#match\">matching</a>");
    }
    if (a->doe) {
        ds_strbuf_printf(&c->html, "<a href=\"#requirement\">requirement</a>");
    }
    ds_strbuf_printf(&c->html, "</nav>\n");
}
