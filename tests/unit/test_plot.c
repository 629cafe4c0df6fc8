/* test_plot.c: the house look (plot.h): PNG of the requested size, SVG with a white background, the axis
 * labels, title and legend texts, long series thinned to a bounded file, and bad figures or paths refused
 * with nothing left behind.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dampspec/plot.h>

#include "ds_check.h"

#define N_LONG 200000 /* a 200 s record at 1 kHz, as the thesis's sweep */
/* Two drawings of the same layout put a legend text at the same SVG position: printing rounds to 1e-6 px. */
#define SAME_POSITION_PX 0.5

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    assert_non_null(s);
    assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
    s[n] = '\0';
    fclose(f);
    if (len != NULL) {
        *len = (size_t)n;
    }
    return s;
}

/* PLplot's SVG writes each character of a text as "&#xHH;": decode them, in order, into one string. */
static char *svg_text(const char *svg)
{
    size_t cap = strlen(svg) + 1, n = 0;
    char *out = malloc(cap);
    assert_non_null(out);
    for (const char *p = strstr(svg, "&#x"); p != NULL; p = strstr(p, "&#x")) {
        unsigned long c = strtoul(p + 3, NULL, 16);
        out[n++] = c < 128 ? (char)c : '?';
        p += 3;
    }
    out[n] = '\0';
    return out;
}

typedef struct sample_figure {
    double t[400], y1[400], y2[400];
    ds_plot_series series[2];
    ds_plot_shade shade;
    ds_plot_refline line;
    ds_plot_panel panel;
    ds_plot_figure fig;
} sample_figure;

static void make_sample(sample_figure *s)
{
    for (size_t i = 0; i < 400; i++) {
        s->t[i] = 0.005 * (double)i;
        s->y1[i] = 0.05 * (1 - exp(-2.0063 * s->t[i]) * cos(6.628 * s->t[i]));
        s->y2[i] = 0.05 * (1 - exp(-3.1 * s->t[i]) * cos(6.1 * s->t[i]));
    }
    s->series[0] = (ds_plot_series){"linear damper", s->t, s->y1, 400, DS_PLOT_LINE, -1};
    s->series[1] = (ds_plot_series){"knee damper", s->t, s->y2, 400, DS_PLOT_DASH, -1};
    s->shade = (ds_plot_shade){-INFINITY, INFINITY, 0.045, 0.055, 2, "settling band"};
    s->line = (ds_plot_refline){0, 0.05, "final value", -1};
    ds_plot_panel_init(&s->panel);
    s->panel.title = "Body displacement on a step";
    s->panel.xlabel = "time t [s]";
    s->panel.ylabel = "body displacement [m]";
    s->panel.series = s->series;
    s->panel.n_series = 2;
    s->panel.shades = &s->shade;
    s->panel.n_shades = 1;
    s->panel.lines = &s->line;
    s->panel.n_lines = 1;
    s->panel.legend = DS_LEGEND_BOTTOM_RIGHT;
    s->fig = (ds_plot_figure){&s->panel, 1, 1, 900, 560};
}

static void scratch_file(char path[128], const char *name)
{
    char dir[64];
    snprintf(dir, sizeof dir, "/tmp/ds_test_plot_%s",
             "XX"
             "XX"
             "XX" /* mkdtemp template */);
    assert_non_null(mkdtemp(dir));
    snprintf(path, 128, "%s/%s", dir, name);
}

static void remove_with_folder(const char *path)
{
    remove(path);
    char dir[128];
    snprintf(dir, sizeof dir, "%s", path);
    *strrchr(dir, '/') = '\0';
    rmdir(dir);
}

static void png_has_the_requested_size(void **state)
{
    (void)state;
    sample_figure s;
    make_sample(&s);
    char path[128];
    scratch_file(path, "step.png");
    ds_error err;
    assert_int_equal(ds_plot_write(&s.fig, path, DS_PLOT_PNG, &err), DS_OK);
    size_t len;
    unsigned char *png = (unsigned char *)slurp(path, &len);
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    assert_true(len > 33);
    assert_memory_equal(png, sig, 8);
    assert_memory_equal(png + 12, "IHDR", 4);
    unsigned w = (unsigned)png[16] << 24 | (unsigned)png[17] << 16 | (unsigned)png[18] << 8 | png[19];
    unsigned h = (unsigned)png[20] << 24 | (unsigned)png[21] << 16 | (unsigned)png[22] << 8 | png[23];
    assert_int_equal(w, 900);
    assert_int_equal(h, 560);
    free(png);
    char tmp[160];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    assert_int_not_equal(access(tmp, F_OK), 0); /* the temporary was renamed */
    remove_with_folder(path);
}

static void svg_has_a_white_background_labels_title_and_legend(void **state)
{
    (void)state;
    sample_figure s;
    make_sample(&s);
    char path[128];
    scratch_file(path, "step.svg");
    ds_error err;
    assert_int_equal(ds_plot_write(&s.fig, path, DS_PLOT_SVG, &err), DS_OK);
    char *svg = slurp(path, NULL);
    /* The first thing drawn is a page-sized white rectangle (plscolbg before plinit). */
    const char *rect = strstr(svg, "<rect");
    assert_non_null(rect);
    assert_non_null(strstr(rect, "fill=\"#FFFFFF\""));
    assert_true(strstr(rect, "fill=\"#FFFFFF\"") < strstr(svg, "<polyline"));
    char *text = svg_text(svg);
    static const char *const want[] = {"time t [s]",    "body displacement [m]", "Body displacement on a step",
                                       "linear damper", "knee damper",           "settling band",
                                       "final value"};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        if (strstr(text, want[i]) == NULL) {
            print_error("'%s' not drawn; texts: %s\n", want[i], text);
        }
        assert_non_null(strstr(text, want[i]));
    }
    /* The first two palette colours are the series colours. */
    assert_non_null(strstr(svg, "stroke=\"#0072B2\""));
    assert_non_null(strstr(svg, "stroke=\"#D55E00\""));
    free(text);
    free(svg);
    remove_with_folder(path);
}

static void a_long_record_is_thinned_to_a_bounded_file(void **state)
{
    (void)state;
    double *t = malloc(N_LONG * sizeof *t), *y = malloc(N_LONG * sizeof *y);
    assert_non_null(t);
    assert_non_null(y);
    for (size_t i = 0; i < N_LONG; i++) {
        t[i] = 1e-3 * (double)i;
        y[i] = 0.01 * sin(2 * 3.141592653589793 * (0.1 + 0.05 * t[i]) * t[i]);
    }
    ds_plot_series se = {"sweep response", t, y, N_LONG, DS_PLOT_LINE, -1};
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.xlabel = "time t [s]";
    p.ylabel = "x [m]";
    p.series = &se;
    p.n_series = 1;
    ds_plot_figure fig = {&p, 1, 1, 1000, 400};
    char path[128];
    scratch_file(path, "long.svg");
    ds_error err;
    assert_int_equal(ds_plot_write(&fig, path, DS_PLOT_SVG, &err), DS_OK);
    struct stat sb;
    assert_int_equal(stat(path, &sb), 0);
    /* Each kept point costs about 15 bytes of SVG; 200000 points drawn as given would be ~3 MB. */
    assert_true(sb.st_size < 40 * DS_PLOT_MAX_POINTS + 200000);
    free(t);
    free(y);
    remove_with_folder(path);
}

/* Tick labels are plain numbers: a force axis to 20 000 N and a frequency axis over four decades carry no
 * "(x10^k)" multiplier (PLplot's default for large or small values), and the log axis is labelled by its
 * decades written out (0.1, 1, 10, 100). */
static void ticks_are_plain_numbers_without_a_multiplier(void **state)
{
    (void)state;
    double f[50], force[50];
    for (size_t i = 0; i < 50; i++) {
        f[i] = 0.1 * pow(10.0, 3.0 * (double)i / 49.0);
        force[i] = 400.0 * (double)i;
    }
    ds_plot_series se = {"force", f, force, 50, DS_PLOT_LINE, -1};
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.xlabel = "frequency f [Hz]";
    p.ylabel = "force F [N]";
    p.logx = 1;
    p.series = &se;
    p.n_series = 1;
    ds_plot_figure fig = {&p, 1, 1, 900, 500};
    char path[128];
    scratch_file(path, "ticks.svg");
    ds_error err;
    assert_int_equal(ds_plot_write(&fig, path, DS_PLOT_SVG, &err), DS_OK);
    char *svg = slurp(path, NULL);
    char *text = svg_text(svg);
    assert_null(strstr(text, "x10"));
    assert_non_null(strstr(text, "15000"));
    assert_non_null(strstr(text, "0.1"));
    assert_non_null(strstr(text, "100"));
    free(text);
    free(svg);
    remove_with_folder(path);
}

static void an_unwritable_path_is_an_io_error_and_leaves_nothing(void **state)
{
    (void)state;
    sample_figure s;
    make_sample(&s);
    ds_error err;
    assert_int_equal(ds_plot_write(&s.fig, "/nonexistent/folder/plot.png", DS_PLOT_PNG, &err), DS_EIO);
    assert_non_null(strstr(err.msg, "/nonexistent/folder/plot.png"));
    assert_int_not_equal(access("/nonexistent/folder/plot.png", F_OK), 0);
}

static void bad_figures_are_refused_naming_the_field(void **state)
{
    (void)state;
    sample_figure s;
    make_sample(&s);
    char path[128];
    scratch_file(path, "bad.png");
    ds_error err;
    ds_plot_figure f = s.fig;
    f.n_panels = 0;
    assert_int_equal(ds_plot_write(&f, path, DS_PLOT_PNG, &err), DS_EINVAL);
    assert_string_equal(err.param, "panels");
    f = s.fig;
    f.cols = 0;
    assert_int_equal(ds_plot_write(&f, path, DS_PLOT_PNG, &err), DS_EINVAL);
    assert_string_equal(err.param, "cols");
    f = s.fig;
    f.width = 120;
    assert_int_equal(ds_plot_write(&f, path, DS_PLOT_PNG, &err), DS_EINVAL);
    assert_string_equal(err.param, "width");
    /* Log axis with nothing positive: the step starts at 0 and is positive after, so use negative data. */
    double neg[3] = {-1, -2, -3};
    ds_plot_series ns = {"neg", neg, neg, 3, DS_PLOT_LINE, -1};
    ds_plot_panel lp = s.panel;
    lp.series = &ns;
    lp.n_series = 1;
    lp.logy = 1;
    f = s.fig;
    f.panels = &lp;
    assert_int_equal(ds_plot_write(&f, path, DS_PLOT_PNG, &err), DS_EINVAL);
    assert_string_equal(err.param, "logy");
    ds_plot_bars bars = {3, NULL, 1, NULL, NULL, NULL};
    ds_plot_panel bp = s.panel;
    bp.bars = &bars;
    f.panels = &bp;
    assert_int_equal(ds_plot_write(&f, path, DS_PLOT_PNG, &err), DS_EINVAL);
    assert_string_equal(err.param, "bars");
    assert_int_not_equal(access(path, F_OK), 0); /* nothing was written for any of them */
    remove_with_folder(path);
}

static void grouped_bars_draw_every_group_label(void **state)
{
    (void)state;
    static const char *const groups[] = {"0-1 Hz", "1-3 Hz", "3-8 Hz", "8-15 Hz"};
    static const char *const sets[] = {"linear", "knee"};
    double v[8] = {0.012, 0.034, 0.008, 0.002, 0.011, 0.029, 0.009, 0.003};
    ds_plot_bars bars = {4, groups, 2, sets, v, NULL};
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.title = "band RMS";
    p.ylabel = "band RMS [m]";
    p.bars = &bars;
    ds_plot_figure fig = {&p, 1, 1, 800, 500};
    char path[128];
    scratch_file(path, "bars.svg");
    ds_error err;
    assert_int_equal(ds_plot_write(&fig, path, DS_PLOT_SVG, &err), DS_OK);
    char *svg = slurp(path, NULL);
    char *text = svg_text(svg);
    for (size_t i = 0; i < 4; i++) {
        assert_non_null(strstr(text, groups[i]));
    }
    assert_non_null(strstr(text, "linear"));
    assert_non_null(strstr(text, "knee"));
    free(text);
    free(svg);
    remove_with_folder(path);
}

/* Where the SVG writes text: the translation (tx, ty) of the first <text> whose characters spell label
 * (PLplot writes "&#xHH;" per character). */
static void svg_text_position(const char *svg, const char *label, double *tx, double *ty)
{
    char enc[256] = "";
    for (const char *c = label; *c != '\0'; c++) {
        char one[8];
        snprintf(one, sizeof one, "&#x%02x;", (unsigned char)*c);
        strcat(enc, one);
    }
    const char *hit = strstr(svg, enc);
    assert_non_null(hit);
    const char *m = NULL;
    for (const char *q = strstr(svg, "transform=\"matrix("); q != NULL && q < hit;
         q = strstr(q + 1, "transform=\"matrix(")) {
        m = q;
    }
    assert_non_null(m);
    double a, b, c2, d;
    assert_int_equal(sscanf(m, "transform=\"matrix(%lf %lf %lf %lf %lf %lf", &a, &b, &c2, &d, tx, ty), 6);
}

/* Legend text position of a two-line panel drawn with legend `where`: a full-width line at one height
 * and a short one at the other, so exactly one corner is free. */
static void legend_probe(int full_at_top, ds_plot_legend where, double *tx, double *ty)
{
    double x[50], y_full[50], xs[50], y_short[50];
    for (int i = 0; i < 50; i++) {
        x[i] = i / 49.0;
        y_full[i] = full_at_top ? 1.0 : 0.0;
        xs[i] = (full_at_top ? 0.0 : 0.7) + 0.3 * i / 49.0; /* top case: bottom left; else top right */
        y_short[i] = full_at_top ? 0.0 : 1.0;
    }
    ds_plot_series se[2] = {{"legend-probe", x, y_full, 50, DS_PLOT_LINE, 0},
                            {"other", xs, y_short, 50, DS_PLOT_LINE, 1}};
    ds_plot_panel p;
    ds_plot_panel_init(&p);
    p.title = "probe";
    p.series = se;
    p.n_series = 2;
    p.legend = where;
    ds_plot_figure fig = {&p, 1, 1, 800, 500};
    char path[128];
    scratch_file(path, "legend.svg");
    ds_error err;
    assert_int_equal(ds_plot_write(&fig, path, DS_PLOT_SVG, &err), DS_OK);
    char *svg = slurp(path, NULL);
    svg_text_position(svg, "legend-probe", tx, ty);
    free(svg);
    remove_with_folder(path);
}

/* DS_LEGEND_AUTO takes the one free corner: bottom right when a line runs along the top and another
 * fills the bottom left; top left when a line runs along the bottom and another fills the top right. */
static void auto_legend_takes_the_corner_the_data_leave_free(void **state)
{
    (void)state;
    double ax, ay, bx, by, tx, ty;
    legend_probe(1, DS_LEGEND_AUTO, &ax, &ay);
    legend_probe(1, DS_LEGEND_BOTTOM_RIGHT, &bx, &by);
    legend_probe(1, DS_LEGEND_TOP_RIGHT, &tx, &ty);
    print_message("top line: auto (%.1f, %.1f), bottom right (%.1f, %.1f), top right (%.1f, %.1f)\n", ax, ay, bx,
                  by, tx, ty);
    ds_check_abs(ax, bx, SAME_POSITION_PX, "auto legend x = bottom right's");
    ds_check_abs(ay, by, SAME_POSITION_PX, "auto legend y = bottom right's");
    assert_true(fabs(by - ty) > 100); /* the two corners are apart: the test can tell them */
    legend_probe(0, DS_LEGEND_AUTO, &ax, &ay);
    legend_probe(0, DS_LEGEND_TOP_LEFT, &bx, &by);
    ds_check_abs(ax, bx, SAME_POSITION_PX, "auto legend x = top left's");
    ds_check_abs(ay, by, SAME_POSITION_PX, "auto legend y = top left's");
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(png_has_the_requested_size),
        cmocka_unit_test(svg_has_a_white_background_labels_title_and_legend),
        cmocka_unit_test(a_long_record_is_thinned_to_a_bounded_file),
        cmocka_unit_test(ticks_are_plain_numbers_without_a_multiplier),
        cmocka_unit_test(an_unwritable_path_is_an_io_error_and_leaves_nothing),
        cmocka_unit_test(bad_figures_are_refused_naming_the_field),
        cmocka_unit_test(grouped_bars_draw_every_group_label),
        cmocka_unit_test(auto_legend_takes_the_corner_the_data_leave_free),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
