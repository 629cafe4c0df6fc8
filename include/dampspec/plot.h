/* plot.h: charts with the dampspec house look, drawn with PLplot into PNG (pngcairo) and SVG (svg):
 * white background, grid, labelled axes with units, legend, a colour-blind-safe palette. A figure is a
 * grid of panels; a panel holds line/marker series, shaded rectangles, reference lines, or grouped bars.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_PLOT_H
#define DAMPSPEC_PLOT_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_PLOT_PALETTE 8       /* distinct series colours before they repeat */
#define DS_PLOT_MAX_POINTS 2400 /* longer line series are thinned by min/max per bucket (envelope kept):
                                   1200 buckets, about one per pixel column of a full-width figure */

typedef enum ds_plot_format { DS_PLOT_PNG, DS_PLOT_SVG } ds_plot_format;

typedef enum ds_plot_style {
    DS_PLOT_LINE,    /* solid line */
    DS_PLOT_DASH,    /* dashed line */
    DS_PLOT_MARKERS, /* markers only */
    DS_PLOT_LINE_MARKERS
} ds_plot_style;

/* One data series; arrays are borrowed for the call. Non-finite points are skipped (a line breaks there). */
typedef struct ds_plot_series {
    const char *label;   /* legend text; NULL or "" = no legend entry */
    const double *x, *y; /* n points */
    size_t n;
    ds_plot_style style;
    int color; /* palette index >= 0 (mod DS_PLOT_PALETTE), or -1 = the series' position */
} ds_plot_series;

/* A translucent rectangle behind the data, e.g. a damper region or a frequency sector.
 * Use -INFINITY / +INFINITY for "to the edge of the axis". */
typedef struct ds_plot_shade {
    double x0, x1, y0, y1;
    int color;         /* palette index */
    const char *label; /* legend text or NULL */
} ds_plot_shade;

/* A thin dotted reference line across the panel (a knee velocity, a band edge), with an optional label. */
typedef struct ds_plot_refline {
    int vertical; /* 1: x = at; 0: y = at */
    double at;
    const char *label; /* written beside the line, or NULL */
    int color;         /* palette index, or -1 for grey */
} ds_plot_refline;

/* A short text at a data point (x, y), e.g. "zeta = 0.3" beside a constant-damping ray. */
typedef struct ds_plot_note {
    double x, y;
    const char *text;
    double just; /* 0 = text starts at x, 0.5 centred, 1 ends at x */
} ds_plot_note;

/* Grouped bars: for each group g (a category on the x axis) one bar per set s, value[s * n_groups + g]. */
typedef struct ds_plot_bars {
    size_t n_groups;
    const char *const *group_labels; /* n_groups short labels under the axis; a '\n' starts a second line */
    size_t n_sets;
    const char *const *set_labels; /* legend text per set (NULL allowed) */
    const double *value;           /* n_sets * n_groups */
    const int *color;              /* NULL: colour by set; else a palette index per value (same layout) */
} ds_plot_bars;

typedef enum ds_plot_legend {
    DS_LEGEND_TOP_RIGHT,
    DS_LEGEND_TOP_LEFT,
    DS_LEGEND_BOTTOM_RIGHT,
    DS_LEGEND_BOTTOM_LEFT,
    DS_LEGEND_NONE,
    DS_LEGEND_AUTO, /* inside, where its box covers the fewest drawn points (lines sampled along their
                      length, bars, reference-line labels): a corner (ties: top right, top left, bottom
                      right, bottom left) or, if all four cover more, the middle of a side */
    DS_LEGEND_OUTSIDE /* to the right of the plot area, top aligned: the plot area narrows to make room, so
                         the legend never covers data */
} ds_plot_legend;

/* One chart. Axis limits NaN = from the data (with a small margin). Log axes need positive data. */
typedef struct ds_plot_panel {
    const char *title;
    const char *xlabel; /* with the unit, e.g. "damper velocity v [m/s]" */
    const char *ylabel;
    int logx, logy;
    double xmin, xmax, ymin, ymax;
    const ds_plot_series *series;
    size_t n_series;
    const ds_plot_shade *shades;
    size_t n_shades;
    const ds_plot_refline *lines;
    size_t n_lines;
    const ds_plot_note *notes;
    size_t n_notes;
    const ds_plot_bars *bars; /* non-NULL: a bar chart (series still drawn over it) */
    const int *markers; /* NULL: markers are small dots; else one per series: 0 a small dot, k >= 1 a
                           filled glyph (1 disc, 2 square, 3 triangle, 4 down, 5 left, 6 right triangle, then
                           again), -k the larger open glyph of slot k (circle, square, triangle, diamond, star,
                           cross): open glyphs at one point all stay visible, and a filled one fits inside */
    const unsigned char *faint; /* NULL, or one per series: nonzero draws that line thin in a light tint of its
                                   colour (a raw estimate under its smoothed curve) */
    ds_plot_legend legend;
} ds_plot_panel;

/* Panels on a grid of cols columns, filled row by row; size in pixels (PNG; SVG uses the same aspect). */
typedef struct ds_plot_figure {
    const ds_plot_panel *panels;
    size_t n_panels;
    size_t cols;       /* >= 1 */
    int width, height; /* [px], each 200..6000 */
} ds_plot_figure;

/* A panel with every field empty and the limits NaN: fill what you need. */
DS_API void ds_plot_panel_init(ds_plot_panel *p);

/* Draw fig into path (the file is replaced; written to path.tmp first, then renamed).
 * DS_EINVAL for an empty figure, bad size, a bars block without values, or log axes without positive data
 * (param names the panel field); DS_EIO when the file cannot be written (path named); DS_ENOMEM.
 * Not thread-safe (PLplot keeps global state): call from one thread at a time. */
DS_API ds_status ds_plot_write(const ds_plot_figure *fig, const char *path, ds_plot_format format, ds_error *err);

/* "png" / "svg". */
DS_API const char *ds_plot_format_ext(ds_plot_format format);

#ifdef __cplusplus
}
#endif
#endif
