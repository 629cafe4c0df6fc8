/* plot.c: the house look for every dampspec chart, with PLplot: pngcairo / svg devices, white background
 * (plscolbg before plinit), light grid, labelled axes, boxed legend, Okabe-Ito colour-blind-safe palette,
 * translucent region shading, dotted reference lines and grouped bars. Long lines are thinned to their
 * min/max envelope so a 200 s record stays a small file that still shows every peak.
 * SPDX-License-Identifier: MIT */
#define _XOPEN_SOURCE 700 /* realpath() */
#include <dampspec/plot.h>

#include <dampspec/atomic_file.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <plplot.h>

/* cmap0 layout: 0 background, 1 ink, 2 grid, 3 reference lines, then the palette solid and translucent. */
enum {
    COL_BG = 0,
    COL_INK = 1,
    COL_GRID = 2,
    COL_REF = 3,
    COL_SOLID = 4,
    COL_SHADE = COL_SOLID + DS_PLOT_PALETTE,
    COL_FAINT = COL_SHADE + DS_PLOT_PALETTE, /* lines in a light tint: FAINT_ALPHA */
    COL_COUNT = COL_FAINT + DS_PLOT_PALETTE
};

/* Okabe & Ito (2008) palette, reordered so the first three read apart in grey too. */
static const unsigned char palette[DS_PLOT_PALETTE][3] = {
    {0, 114, 178}, {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
    {230, 159, 0}, {86, 180, 233}, {0, 0, 0},     {120, 120, 120},
};

#define FAINT_ALPHA 0.35 /* a raw estimate under its smoothed curve: seen, not read */
#define SHADE_ALPHA 0.16 /* region shading stays behind the data and lets the grid show */

const char *ds_plot_format_ext(ds_plot_format format)
{
    return format == DS_PLOT_SVG ? "svg" : "png";
}

void ds_plot_panel_init(ds_plot_panel *p)
{
    memset(p, 0, sizeof *p);
    p->xmin = p->xmax = p->ymin = p->ymax = NAN;
    p->legend = DS_LEGEND_TOP_RIGHT;
}

static int color_of(int c, size_t position)
{
    if (c < 0) {
        c = (int)(position % DS_PLOT_PALETTE);
    }
    return c % DS_PLOT_PALETTE;
}

/* World coordinate of a data value on a (log) axis; NaN if it cannot be drawn. */
static double axis_value(double v, int log_axis)
{
    if (!isfinite(v)) {
        return NAN;
    }
    if (log_axis) {
        return v > 0 ? log10(v) : NAN;
    }
    return v;
}

typedef struct range {
    double lo, hi;
} range;

static void range_add(range *r, double v)
{
    if (isfinite(v)) {
        if (v < r->lo) {
            r->lo = v;
        }
        if (v > r->hi) {
            r->hi = v;
        }
    }
}

/* Limits of a panel in world coordinates: the given ones, else the data's with a 4 % margin. */
static void panel_window(const ds_plot_panel *p, double w[4])
{
    range rx = {INFINITY, -INFINITY}, ry = {INFINITY, -INFINITY};
    for (size_t s = 0; s < p->n_series; s++) {
        for (size_t i = 0; i < p->series[s].n; i++) {
            double x = axis_value(p->series[s].x[i], p->logx), y = axis_value(p->series[s].y[i], p->logy);
            if (isfinite(x) && isfinite(y)) {
                range_add(&rx, x);
                range_add(&ry, y);
            }
        }
    }
    if (p->bars != NULL) {
        rx.lo = -0.5;
        rx.hi = (double)p->bars->n_groups - 0.5;
        range_add(&ry, 0);
        for (size_t i = 0; i < p->bars->n_groups * p->bars->n_sets; i++) {
            range_add(&ry, p->bars->value[i]);
        }
    }
    for (size_t i = 0; i < p->n_lines; i++) {
        range_add(p->lines[i].vertical ? &rx : &ry,
                  axis_value(p->lines[i].at, p->lines[i].vertical ? p->logx : p->logy));
    }
    if (!(rx.lo <= rx.hi)) {
        rx.lo = 0;
        rx.hi = 1;
    }
    if (!(ry.lo <= ry.hi)) {
        ry.lo = 0;
        ry.hi = 1;
    }
    double mx = rx.hi > rx.lo ? 0.0 : 0.5 * (fabs(rx.lo) + 1);
    double my = ry.hi > ry.lo ? 0.04 * (ry.hi - ry.lo) : 0.5 * (fabs(ry.lo) + 1);
    if (p->bars != NULL) {
        mx = 0;
    }
    w[0] = rx.lo - mx;
    w[1] = rx.hi + mx;
    w[2] = ry.lo - my;
    w[3] = ry.hi + my;
    if (p->bars != NULL && ry.lo >= 0) {
        w[2] = 0; /* bars stand on zero */
    }
    double given[4] = {p->xmin, p->xmax, p->ymin, p->ymax};
    for (int k = 0; k < 4; k++) {
        double v = axis_value(given[k], k < 2 ? p->logx : p->logy);
        if (isfinite(v)) {
            w[k] = v;
        }
    }
}

/* Draw one run of finite points [from, to) as a line. */
static void draw_run(const double *x, const double *y, size_t n)
{
    if (n >= 2) {
        plline((PLINT)n, x, y);
    }
}

/* Series in world coordinates, thinned to the min/max of each bucket when longer than the limit. */
static ds_status series_points(const ds_plot_series *s, int logx, int logy, double **px, double **py, size_t *pn)
{
    size_t n = s->n, cap = n <= DS_PLOT_MAX_POINTS || s->style == DS_PLOT_MARKERS ? n : DS_PLOT_MAX_POINTS + 2;
    double *x = malloc((cap ? cap : 1) * sizeof *x), *y = malloc((cap ? cap : 1) * sizeof *y);
    if (x == NULL || y == NULL) {
        free(x);
        free(y);
        return DS_ENOMEM;
    }
    size_t m = 0;
    if (cap == n) {
        for (size_t i = 0; i < n; i++) {
            x[m] = axis_value(s->x[i], logx);
            y[m] = axis_value(s->y[i], logy);
            m++;
        }
    } else {
        /* Envelope thinning: each bucket of consecutive samples contributes its minimum and its maximum,
         * in their time order, so oscillations keep their peaks (a plain stride would alias them away).
         * Buckets are equal widths of the x axis as drawn (log or linear) when x only grows, so a log axis
         * over linearly spaced bins keeps every sparse low-frequency bin and thins only where points
         * crowd a pixel; other series are bucketed by index. */
        const size_t buckets = DS_PLOT_MAX_POINTS / 2;
        int by_axis = 1;
        for (size_t i = 1; i < n && by_axis; i++) {
            by_axis = s->x[i] >= s->x[i - 1];
        }
        const double a0 = axis_value(s->x[0], logx), a1 = axis_value(s->x[n - 1], logx);
        by_axis = by_axis && isfinite(a0) && isfinite(a1) && a1 > a0;
        size_t i0 = 0;
        for (size_t b = 0; b < buckets && i0 < n; b++) {
            size_t i1;
            if (by_axis) {
                const double edge = a0 + (a1 - a0) * (double)(b + 1) / (double)buckets;
                i1 = i0;
                while (i1 < n && (b + 1 == buckets || !(axis_value(s->x[i1], logx) >= edge))) {
                    i1++;
                }
            } else {
                i1 = (b + 1) * n / buckets;
            }
            if (i1 == i0) {
                continue; /* an empty stretch of the axis */
            }
            size_t imin = i0, imax = i0;
            for (size_t i = i0; i < i1; i++) {
                if (!(s->y[i] >= s->y[imin])) {
                    imin = i;
                }
                if (!(s->y[i] <= s->y[imax])) {
                    imax = i;
                }
            }
            i0 = i1;
            size_t first = imin < imax ? imin : imax, second = imin < imax ? imax : imin;
            x[m] = axis_value(s->x[first], logx);
            y[m] = axis_value(s->y[first], logy);
            m++;
            if (second != first) {
                x[m] = axis_value(s->x[second], logx);
                y[m] = axis_value(s->y[second], logy);
                m++;
            }
        }
    }
    *px = x;
    *py = y;
    *pn = m;
    return DS_OK;
}

static void clamp_window(double v, const double lo, const double hi, double *out)
{
    *out = v < lo ? lo : (v > hi ? hi : v);
}

static void draw_shades(const ds_plot_panel *p, const double w[4])
{
    for (size_t i = 0; i < p->n_shades; i++) {
        const ds_plot_shade *s = &p->shades[i];
        double x0 = s->x0 == -INFINITY ? w[0] : (s->x0 == INFINITY ? w[1] : axis_value(s->x0, p->logx));
        double x1 = s->x1 == -INFINITY ? w[0] : (s->x1 == INFINITY ? w[1] : axis_value(s->x1, p->logx));
        double y0 = s->y0 == -INFINITY ? w[2] : (s->y0 == INFINITY ? w[3] : axis_value(s->y0, p->logy));
        double y1 = s->y1 == -INFINITY ? w[2] : (s->y1 == INFINITY ? w[3] : axis_value(s->y1, p->logy));
        if (!isfinite(x0) || !isfinite(x1) || !isfinite(y0) || !isfinite(y1)) {
            continue;
        }
        clamp_window(x0, w[0], w[1], &x0);
        clamp_window(x1, w[0], w[1], &x1);
        clamp_window(y0, w[2], w[3], &y0);
        clamp_window(y1, w[2], w[3], &y1);
        PLFLT xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
        plcol0(COL_SHADE + color_of(s->color, i));
        plfill(4, xs, ys);
    }
}

static size_t fig_cols = 1, fig_rows = 1; /* the figure being drawn (PLplot is single-threaded anyway) */

/* The current viewport's size [mm] (0 if unknown) and the default character height [mm]. */
static void viewport_mm(double *vp_w, double *vp_h, double *def_mm)
{
    PLFLT def, ht, sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1;
    plgchr(&def, &ht);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    *vp_w = (vx1 - vx0) * (sx1 - sx0) * (double)fig_cols;
    *vp_h = (vy1 - vy0) * (sy1 - sy0) * (double)fig_rows;
    *def_mm = def;
}

/* 1 when another labelled horizontal reference line lies just above line i (within two label heights):
 * line i then writes its label below itself, so close knees (+-0.1 m/s on a +-2 m/s axis) stay legible. */
static int label_below(const ds_plot_panel *p, size_t i, double gap)
{
    const ds_plot_refline *r = &p->lines[i];
    for (size_t k = 0; k < p->n_lines; k++) {
        const ds_plot_refline *q = &p->lines[k];
        if (k == i || q->vertical || q->label == NULL || q->label[0] == '\0') {
            continue;
        }
        double a = axis_value(r->at, p->logy), b = axis_value(q->at, p->logy);
        if (b > a && b - a < gap) {
            return 1;
        }
    }
    return 0;
}

static void draw_reflines(const ds_plot_panel *p, const double w[4])
{
    double vp_w, vp_h, def_mm;
    viewport_mm(&vp_w, &vp_h, &def_mm);
    double label_h = vp_h > 0 ? 0.6 * def_mm / vp_h * (w[3] - w[2]) : 0.03 * (w[3] - w[2]); /* world units */
    for (size_t i = 0; i < p->n_lines; i++) {
        const ds_plot_refline *r = &p->lines[i];
        double at = axis_value(r->at, r->vertical ? p->logx : p->logy);
        if (!isfinite(at)) {
            continue;
        }
        plcol0(r->color < 0 ? COL_REF : COL_SOLID + color_of(r->color, 0));
        pllsty(3);
        plwidth(1.0);
        PLFLT xs[2], ys[2];
        if (r->vertical) {
            xs[0] = xs[1] = at;
            ys[0] = w[2];
            ys[1] = w[3];
        } else {
            xs[0] = w[0];
            xs[1] = w[1];
            ys[0] = ys[1] = at;
        }
        plline(2, xs, ys);
        pllsty(1);
        if (r->label != NULL && r->label[0] != '\0') {
            plschr(0, 0.6);
            if (r->vertical) {
                plptex(at, w[2] + 0.97 * (w[3] - w[2]), 0, 1, 1.05, r->label); /* along the line, at the top */
            } else if (p->bars != NULL) { /* at the right end, over the smallest bars of a Pareto order */
                plptex(w[1] - 0.01 * (w[1] - w[0]), at + 0.012 * (w[3] - w[2]), 1, 0, 1, r->label);
            } else if (label_below(p, i, 2.5 * label_h + 0.012 * (w[3] - w[2]))) {
                plptex(w[0] + 0.01 * (w[1] - w[0]), at - 0.012 * (w[3] - w[2]) - label_h, 1, 0, 0, r->label);
            } else {
                plptex(w[0] + 0.01 * (w[1] - w[0]), at + 0.012 * (w[3] - w[2]), 1, 0, 0, r->label);
            }
            plschr(0, 0.8);
        }
    }
}

static void draw_bars(const ds_plot_bars *b, const double w[4])
{
    double group_width = 0.8, bar = group_width / (double)b->n_sets;
    for (size_t s = 0; s < b->n_sets; s++) {
        for (size_t g = 0; g < b->n_groups; g++) {
            double v = b->value[s * b->n_groups + g];
            if (!isfinite(v)) {
                continue;
            }
            double x0 = (double)g - group_width / 2 + (double)s * bar, x1 = x0 + bar * 0.92;
            double base = w[2] > 0 ? w[2] : 0;
            PLFLT xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {base, base, v, v, base};
            plcol0(COL_SOLID + color_of(b->color != NULL ? b->color[s * b->n_groups + g] : -1, s));
            plfill(4, xs, ys);
            plcol0(COL_INK);
            plwidth(0.5);
            plline(5, xs, ys);
        }
    }
    plcol0(COL_INK);
    plschr(0, 0.7);
    for (size_t g = 0; g < b->n_groups; g++) {
        double pos = ((double)g + 0.5) / (double)b->n_groups;
        const char *label = b->group_labels != NULL && b->group_labels[g] != NULL ? b->group_labels[g] : "";
        const char *nl = strchr(label, '\n'); /* a second line under the first */
        char first[128];
        snprintf(first, sizeof first, "%.*s", nl != NULL ? (int)(nl - label) : (int)strlen(label), label);
        double disp = 1.4 + (b->n_groups > 8 ? 1.2 * (double)(g % 2) * (nl != NULL ? 2 : 1) : 0);
        plmtex("b", disp, pos, 0.5, first);
        if (nl != NULL) {
            plmtex("b", disp + 1.2, pos, 0.5, nl + 1);
        }
    }
    plschr(0, 0.8);
}

/* Occupancy grid of the viewport (normalized 0..1 both ways) for DS_LEGEND_AUTO: how many drawn samples
 * fall in each cell. Lines are sampled every half cell along their length so a straight line between two
 * far points still counts where it runs. */
enum { OCC_N = 100 };
typedef struct occupancy {
    unsigned cell[OCC_N][OCC_N];
} occupancy;

static void occ_add(occupancy *o, double u, double v)
{
    if (u >= 0 && u < 1 && v >= 0 && v < 1) {
        o->cell[(int)(u * OCC_N)][(int)(v * OCC_N)]++;
    }
}

static void occ_segment(occupancy *o, double u0, double v0, double u1, double v1)
{
    double len = hypot(u1 - u0, v1 - v0);
    int steps = (int)ceil(len * 2 * OCC_N);
    if (steps > 4 * OCC_N) {
        steps = 4 * OCC_N;
    }
    for (int k = 0; k <= steps; k++) {
        double t = steps > 0 ? (double)k / steps : 0;
        occ_add(o, u0 + t * (u1 - u0), v0 + t * (v1 - v0));
    }
}

/* Fill o with what draw_panel draws in window w (world coordinates -> viewport fractions). */
static ds_status occupancy_fill(const ds_plot_panel *p, const double w[4], double char_u, double char_v,
                                occupancy *o)
{
    memset(o, 0, sizeof *o);
    double sx = 1 / (w[1] - w[0]), sy = 1 / (w[3] - w[2]);
    for (size_t s = 0; s < p->n_series; s++) {
        double *x = NULL, *y = NULL;
        size_t n = 0;
        if (series_points(&p->series[s], p->logx, p->logy, &x, &y, &n) != DS_OK) {
            return DS_ENOMEM;
        }
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(x[i]) || !isfinite(y[i])) {
                continue;
            }
            double u = (x[i] - w[0]) * sx, v = (y[i] - w[2]) * sy;
            if (p->series[s].style != DS_PLOT_MARKERS && i + 1 < n && isfinite(x[i + 1]) && isfinite(y[i + 1])) {
                occ_segment(o, u, v, (x[i + 1] - w[0]) * sx, (y[i + 1] - w[2]) * sy);
            } else {
                occ_add(o, u, v);
            }
        }
        free(x);
        free(y);
    }
    if (p->bars != NULL) {
        const ds_plot_bars *b = p->bars;
        double bar = 0.8 / (double)b->n_sets;
        for (size_t s = 0; s < b->n_sets; s++) {
            for (size_t g = 0; g < b->n_groups; g++) {
                double val = b->value[s * b->n_groups + g];
                if (!isfinite(val)) {
                    continue;
                }
                double x0 = (double)g - 0.4 + (double)s * bar, x1 = x0 + bar * 0.92;
                double base = w[2] > 0 ? w[2] : 0;
                double v0 = (fmin(base, val) - w[2]) * sy, v1 = (fmax(base, val) - w[2]) * sy;
                for (double u = (x0 - w[0]) * sx; u < (x1 - w[0]) * sx; u += 0.5 / OCC_N) {
                    occ_segment(o, u, v0, u, v1);
                }
            }
        }
    }
    /* Reference-line labels: vertical ones run down from the top beside the line, horizontal ones sit at
     * the left just above the line. */
    for (size_t i = 0; i < p->n_lines; i++) {
        const ds_plot_refline *r = &p->lines[i];
        double at = axis_value(r->at, r->vertical ? p->logx : p->logy);
        if (r->label == NULL || r->label[0] == '\0' || !isfinite(at)) {
            continue;
        }
        double len = (double)strlen(r->label);
        if (r->vertical) {
            double u = (at - w[0]) * sx;
            for (double du = -1.5 * char_u; du <= 0.5 * char_u; du += 0.5 / OCC_N) {
                occ_segment(o, u + du, 0.97, u + du, 0.97 - len * char_v * 0.8);
            }
        } else {
            double v = (at - w[2]) * sy;
            for (double dv = 0; dv <= char_v; dv += 0.5 / OCC_N) {
                occ_segment(o, 0.01, v + dv, 0.01 + len * char_u * 0.8, v + dv);
            }
        }
    }
    return DS_OK;
}

/* Samples of o inside the box [u0, u1] x [v0, v1]. */
static unsigned long occ_count(const occupancy *o, double u0, double u1, double v0, double v1)
{
    unsigned long n = 0;
    for (int i = (int)fmax(0, floor(u0 * OCC_N)); i < OCC_N && i < (int)ceil(u1 * OCC_N); i++) {
        for (int j = (int)fmax(0, floor(v0 * OCC_N)); j < OCC_N && j < (int)ceil(v1 * OCC_N); j++) {
            n += o->cell[i][j];
        }
    }
    return n;
}

/* DS_LEGEND_AUTO: the corner whose (estimated) legend box covers the fewest drawn samples. The box size
 * follows pllegend's layout below: n rows of 1.8 text heights, a 0.07 symbol column, the longest text. */
static PLINT legend_place(const ds_plot_panel *p, PLINT n, const char *const text[])
{
    PLFLT def, ht_mm;
    plgchr(&def, &ht_mm);
    double vp_w, vp_h, def_mm;
    viewport_mm(&vp_w, &vp_h, &def_mm);
    if (!(vp_w > 0) || !(vp_h > 0)) {
        return PL_POSITION_TOP | PL_POSITION_RIGHT;
    }
    double ch = 0.7 * ht_mm; /* text_scale 0.7 of the current height */
    double char_u = 0.62 * ch / vp_w, char_v = ch / vp_h;
    size_t longest = 0;
    for (PLINT i = 0; i < n; i++) {
        size_t len = strlen(text[i]);
        longest = len > longest ? len : longest;
    }
    /* LEGEND_FUDGE: the drawn boxes measure 1.2-1.45 x this estimate (cairo's glyphs are wider than 0.62
     * of their height, and the box pads its rows): err on the large side. */
    const double LEGEND_FUDGE = 1.45;
    double bw = LEGEND_FUDGE * (0.07 + (0.8 + (double)longest) * char_u + 0.02);
    double bh = LEGEND_FUDGE * ((double)n * 1.8 + 0.6) * char_v;
    double w[4];
    panel_window(p, w);
    occupancy *o = malloc(sizeof *o);
    if (o == NULL || occupancy_fill(p, w, 0.62 * 0.6 * def_mm / vp_w, 0.6 * def_mm / vp_h, o) != DS_OK) {
        free(o);
        return -1; /* out of memory: the caller fails, rather than drawing the legend somewhere else */
    }
    /* The four corners first (ties keep the earlier), then the middles of the four sides. */
    static const PLINT place[8] = {
        PL_POSITION_TOP | PL_POSITION_RIGHT, PL_POSITION_TOP | PL_POSITION_LEFT,
        PL_POSITION_BOTTOM | PL_POSITION_RIGHT, PL_POSITION_BOTTOM | PL_POSITION_LEFT,
        PL_POSITION_RIGHT, PL_POSITION_LEFT, PL_POSITION_TOP, PL_POSITION_BOTTOM};
    PLINT best = place[0];
    unsigned long best_n = (unsigned long)-1;
    for (int k = 0; k < 8; k++) {
        PLINT q = place[k];
        double u0 = (q & PL_POSITION_RIGHT) ? 1 - 0.015 - bw : (q & PL_POSITION_LEFT) ? 0.015 : 0.5 - bw / 2;
        double v0 = (q & PL_POSITION_TOP) ? 1 - 0.02 - bh : (q & PL_POSITION_BOTTOM) ? 0.02 : 0.5 - bh / 2;
        unsigned long cnt = occ_count(o, u0, u0 + bw, v0, v0 + bh);
        if (cnt < best_n) {
            best_n = cnt;
            best = q;
        }
    }
    free(o);
    return best;
}

/* The per-entry arrays pllegend takes, filled one entry at a time. */
enum { LEGEND_MAX_ENTRIES = 40 };
typedef struct legend_table {
    PLINT n;
    PLINT opt[LEGEND_MAX_ENTRIES], tcol[LEGEND_MAX_ENTRIES], bcol[LEGEND_MAX_ENTRIES], bpat[LEGEND_MAX_ENTRIES],
        lcol[LEGEND_MAX_ENTRIES], lsty[LEGEND_MAX_ENTRIES], scol[LEGEND_MAX_ENTRIES], snum[LEGEND_MAX_ENTRIES];
    PLFLT bscale[LEGEND_MAX_ENTRIES], bwidth[LEGEND_MAX_ENTRIES], lwidth[LEGEND_MAX_ENTRIES],
        sscale[LEGEND_MAX_ENTRIES];
    const char *text[LEGEND_MAX_ENTRIES], *sym[LEGEND_MAX_ENTRIES];
} legend_table;

/* Append a colour-box entry (a shade or a bar set); returns its index, or -1 when the table is full.
 * Line and symbol entries start from it and override what differs. */
static int legend_add_box(legend_table *t, const char *label, PLINT box_color)
{
    if (t->n >= LEGEND_MAX_ENTRIES) {
        return -1;
    }
    PLINT n = t->n++;
    t->opt[n] = PL_LEGEND_COLOR_BOX;
    t->text[n] = label;
    t->tcol[n] = COL_INK;
    t->bcol[n] = box_color;
    t->lcol[n] = t->scol[n] = COL_INK;
    t->lsty[n] = 1;
    t->lwidth[n] = 1;
    t->sym[n] = "";
    t->sscale[n] = 1;
    t->snum[n] = 0;
    t->bpat[n] = 0;
    t->bscale[n] = 0.8;
    t->bwidth[n] = 1;
    return n;
}

/* The glyph of a series' markers and its size (character scale). */
static const char *marker_glyph(int marker, double *scale)
{
    static const char *const filled[6] = {"#(850)", "#(851)", "#(852)", "#(854)", "#(853)", "#(855)"};
    static const char *const open[6] = {"#(840)", "#(841)", "#(842)", "#(843)", "#(844)", "#(846)"};
    if (marker == 0) {
        *scale = 0.8;
        return "#(850)";
    }
    int k = (marker > 0 ? marker : -marker) - 1;
    /* Open glyphs large, filled ones smaller, so a filled glyph inside an open one leaves both visible (the
     * disc glyph is drawn small: it needs a larger scale). */
    *scale = marker > 0 ? (k == 0 ? 1.7 : 0.95) : 1.5;
    return marker > 0 ? filled[k % 6] : open[k % 6];
}

static ds_status draw_legend(const ds_plot_panel *p)
{
    if (p->legend == DS_LEGEND_NONE) {
        return DS_OK;
    }
    legend_table t;
    t.n = 0;
    for (size_t s = 0; s < p->n_series; s++) {
        const ds_plot_series *se = &p->series[s];
        if (se->label == NULL || se->label[0] == '\0') {
            continue;
        }
        int c = COL_SOLID + color_of(se->color, s);
        int k = legend_add_box(&t, se->label, c);
        if (k < 0) {
            break;
        }
        t.opt[k] = se->style == DS_PLOT_MARKERS        ? PL_LEGEND_SYMBOL
                   : se->style == DS_PLOT_LINE_MARKERS ? (PL_LEGEND_LINE | PL_LEGEND_SYMBOL)
                                                       : PL_LEGEND_LINE;
        t.lcol[k] = t.scol[k] = c;
        t.lsty[k] = se->style == DS_PLOT_DASH ? 2 : 1;
        t.lwidth[k] = 1.6;
        double scale;
        t.sym[k] = marker_glyph(p->markers != NULL ? p->markers[s] : 0, &scale);
        t.sscale[k] = scale / 0.8 * 0.9;
        t.snum[k] = 1;
    }
    for (size_t i = 0; i < p->n_shades; i++) {
        if (p->shades[i].label != NULL && p->shades[i].label[0] != '\0') {
            legend_add_box(&t, p->shades[i].label, COL_SHADE + color_of(p->shades[i].color, i));
        }
    }
    for (size_t s = 0; p->bars != NULL && s < p->bars->n_sets; s++) {
        if (p->bars->set_labels != NULL && p->bars->set_labels[s] != NULL) {
            legend_add_box(&t, p->bars->set_labels[s], COL_SOLID + color_of(-1, s));
        }
    }
    PLINT n = t.n;
    if (n == 0) {
        return DS_OK;
    }
    PLINT pos = PL_POSITION_INSIDE;
    PLFLT off_x = 0.015, off_y = 0.02;
    if (p->legend == DS_LEGEND_OUTSIDE) {
        pos = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT;
        off_x = 0.02;
        off_y = 0.0;
    } else if (p->legend == DS_LEGEND_AUTO) {
        PLINT place = legend_place(p, n, t.text);
        if (place < 0) {
            return DS_ENOMEM;
        }
        pos |= place;
    } else {
        pos |= (p->legend == DS_LEGEND_TOP_RIGHT || p->legend == DS_LEGEND_TOP_LEFT) ? PL_POSITION_TOP
                                                                                     : PL_POSITION_BOTTOM;
        pos |= (p->legend == DS_LEGEND_TOP_RIGHT || p->legend == DS_LEGEND_BOTTOM_RIGHT) ? PL_POSITION_RIGHT
                                                                                         : PL_POSITION_LEFT;
    }
    PLFLT lw, lh;
    pllsty(1);
    plwidth(1.0);
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, pos, off_x, off_y, 0.07, COL_BG, COL_GRID, 1, 0, 0,
             n, t.opt, 0.8, 0.7, 1.8, 0.0, t.tcol, (const char *const *)t.text, t.bcol, t.bpat, t.bscale, t.bwidth,
             t.lcol, t.lsty, t.lwidth, t.scol, t.sscale, t.snum, (const char *const *)t.sym);
    return DS_OK;
}

/* Tick labels as plain numbers in the axis unit, so PLplot never adds an "x10^k" multiplier beside the
 * axis (callers scale to engineering units such as mm or kN instead). A log axis gets its decades:
 * 0.001 ... 1000 written out, beyond that 10^k. */
static void tick_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data)
{
    (void)axis;
    const int logaxis = data != NULL && ((const int *)data)[axis == PL_X_AXIS ? 0 : 1];
    if (logaxis) {
        const double k = round(value);
        if (fabs(k) <= 3.0) {
            snprintf(label, (size_t)length, "%g", pow(10.0, k));
        } else {
            snprintf(label, (size_t)length, "10#u%d#d", (int)k);
        }
        return;
    }
    double v = value;
    if (fabs(v) < 1e-12 * (fabs(v) + 1.0)) {
        v = 0.0; /* no "-0" or 1e-17 at the origin */
    }
    snprintf(label, (size_t)length, "%.6g", v);
}

/* The longest legend text of a panel (characters). */
static size_t legend_longest(const ds_plot_panel *p)
{
    size_t longest = 0;
    for (size_t s = 0; s < p->n_series; s++) {
        longest = p->series[s].label != NULL && strlen(p->series[s].label) > longest ? strlen(p->series[s].label)
                                                                                     : longest;
    }
    for (size_t i = 0; i < p->n_shades; i++) {
        longest = p->shades[i].label != NULL && strlen(p->shades[i].label) > longest ? strlen(p->shades[i].label)
                                                                                     : longest;
    }
    for (size_t s = 0; p->bars != NULL && p->bars->set_labels != NULL && s < p->bars->n_sets; s++) {
        const char *l = p->bars->set_labels[s];
        longest = l != NULL && strlen(l) > longest ? strlen(l) : longest;
    }
    return longest;
}

/* DS_LEGEND_OUTSIDE: narrow the standard viewport from the right by the legend's estimated width (as
 * legend_place estimates it: a 0.07 symbol column, the longest text at 0.7 x 0.8 of the default height). */
static void viewport_for_outside_legend(const ds_plot_panel *p)
{
    size_t longest = legend_longest(p);
    if (longest == 0) {
        return;
    }
    PLFLT sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1;
    double vp_w, vp_h, def_mm;
    viewport_mm(&vp_w, &vp_h, &def_mm);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    const double page_w = (sx1 - sx0) * (double)fig_cols, page_h = (sy1 - sy0) * (double)fig_rows;
    const double ch = 0.7 * 0.8 * def_mm;
    const double legend_mm = 1.25 * (0.8 + (double)longest) * 0.62 * ch + 0.12 * vp_w + 3.0;
    double x0 = vx0 * page_w - sx0, x1 = vx1 * page_w - sx0, y0 = vy0 * page_h - sy0, y1 = vy1 * page_h - sy0;
    if (x1 - legend_mm > x0 + 0.4 * (x1 - x0)) {
        x1 -= legend_mm;
    }
    plsvpa(x0, x1, y0, y1);
}

static ds_status draw_panel(const ds_plot_panel *p)
{
    double w[4];
    panel_window(p, w);
    pladv(0);
    plvsta();
    if (p->legend == DS_LEGEND_OUTSIDE) {
        viewport_for_outside_legend(p);
    }
    plwind(w[0], w[1], w[2], w[3]);
    draw_shades(p, w);
    /* Grid first, in light grey, so the data and the frame draw over it. */
    char xo[16], yo[16];
    snprintf(xo, sizeof xo, "g%s%s", p->logx ? "hl" : "", p->bars != NULL ? "" : "");
    snprintf(yo, sizeof yo, "g%s", p->logy ? "hl" : "");
    plcol0(COL_GRID);
    plwidth(0.5);
    if (p->bars == NULL) {
        plbox(xo, 0, 0, yo, 0, 0);
    } else {
        plbox("", 0, 0, yo, 0, 0);
    }
    if (p->bars != NULL) {
        draw_bars(p->bars, w);
    }
    draw_reflines(p, w); /* over the bars: a significance line stays visible */
    for (size_t s = 0; s < p->n_series; s++) {
        const ds_plot_series *se = &p->series[s];
        double *x = NULL, *y = NULL;
        size_t n = 0;
        if (series_points(se, p->logx, p->logy, &x, &y, &n) != DS_OK) {
            return DS_ENOMEM;
        }
        const int faint = p->faint != NULL && p->faint[s];
        plcol0((faint ? COL_FAINT : COL_SOLID) + color_of(se->color, s));
        plwidth(faint ? 0.8 : 1.6);
        pllsty(se->style == DS_PLOT_DASH ? 2 : 1);
        if (se->style != DS_PLOT_MARKERS) {
            size_t start = 0;
            for (size_t i = 0; i <= n; i++) {
                if (i == n || !isfinite(x[i]) || !isfinite(y[i])) {
                    draw_run(x + start, y + start, i - start);
                    start = i + 1;
                }
            }
        }
        if (se->style == DS_PLOT_MARKERS || se->style == DS_PLOT_LINE_MARKERS) {
            double scale;
            const char *glyph = marker_glyph(p->markers != NULL ? p->markers[s] : 0, &scale);
            plschr(0, scale);
            for (size_t i = 0; i < n; i++) {
                if (isfinite(x[i]) && isfinite(y[i])) {
                    plstring(1, &x[i], &y[i], glyph);
                }
            }
            plschr(0, 0.8);
        }
        pllsty(1);
        free(x);
        free(y);
    }
    plcol0(COL_INK);
    plschr(0, 0.65);
    for (size_t i = 0; i < p->n_notes; i++) {
        double x = axis_value(p->notes[i].x, p->logx), y = axis_value(p->notes[i].y, p->logy);
        if (isfinite(x) && isfinite(y) && p->notes[i].text != NULL) {
            plptex(x, y, 1, 0, p->notes[i].just, p->notes[i].text);
        }
    }
    plschr(0, 0.8);
    plwidth(1.0);
    char xb[16], yb[16];
    snprintf(xb, sizeof xb, "bc%s%s", p->bars != NULL ? "" : "nsto", p->logx ? "l" : "");
    snprintf(yb, sizeof yb, "bcnstvo%s", p->logy ? "l" : "");
    int logs[2] = {p->logx, p->logy};
    plslabelfunc(tick_label, logs);
    plbox(xb, 0, 0, yb, 0, 0);
    plslabelfunc(NULL, NULL);
    plschr(0, 0.85);
    pllab(p->xlabel ? p->xlabel : "", p->ylabel ? p->ylabel : "", "");
    plschr(0, 1.0);
    if (p->title != NULL) {
        plmtex("t", 1.2, 0.5, 0.5, p->title);
    }
    plschr(0, 0.8);
    return draw_legend(p);
}

/* PLplot reports recoverable problems through plabort; keep the last one instead of printing it. */
static char plot_problem[256];
static void on_abort(PLCHAR_VECTOR msg)
{
    snprintf(plot_problem, sizeof plot_problem, "%s", msg ? msg : "");
}

static ds_status check_figure(const ds_plot_figure *fig, ds_error *err)
{
    if (fig == NULL || fig->panels == NULL || fig->n_panels == 0) {
        return ds_error_set(err, DS_EINVAL, "panels", 0, "plot: a figure needs at least one panel");
    }
    if (fig->cols == 0 || fig->cols > fig->n_panels) {
        return ds_error_set(err, DS_EINVAL, "cols", (double)fig->cols, "plot: cols = %zu: must be 1 to %zu", fig->cols,
                            fig->n_panels);
    }
    if (fig->width < 200 || fig->width > 6000 || fig->height < 200 || fig->height > 6000) {
        return ds_error_set(err, DS_EINVAL, "width", fig->width, "plot: size %d x %d px: each side must be 200 to 6000",
                            fig->width, fig->height);
    }
    for (size_t i = 0; i < fig->n_panels; i++) {
        const ds_plot_panel *p = &fig->panels[i];
        if (p->bars != NULL && (p->bars->value == NULL || p->bars->n_groups == 0 || p->bars->n_sets == 0)) {
            return ds_error_set(err, DS_EINVAL, "bars", (double)i, "plot: panel %zu has a bars block without values",
                                i);
        }
        for (size_t s = 0; s < p->n_series; s++) {
            if (p->series[s].n > 0 && (p->series[s].x == NULL || p->series[s].y == NULL)) {
                return ds_error_set(err, DS_EINVAL, "series", (double)s, "plot: panel %zu series %zu has no data", i,
                                    s);
            }
        }
        if (p->logx || p->logy) {
            int any = p->n_series == 0;
            for (size_t s = 0; s < p->n_series && !any; s++) {
                for (size_t k = 0; k < p->series[s].n && !any; k++) {
                    any = (!p->logx || p->series[s].x[k] > 0) && (!p->logy || p->series[s].y[k] > 0);
                }
            }
            if (!any) {
                return ds_error_set(err, DS_EINVAL, p->logx ? "logx" : "logy", (double)i,
                                    "plot: panel %zu has a log axis but no positive data", i);
            }
        }
    }
    return DS_OK;
}

static ds_status plot_to(const ds_plot_figure *fig, const char *path, ds_plot_format format, ds_error *err);

ds_status ds_plot_write(const ds_plot_figure *fig, const char *path, ds_plot_format format, ds_error *err)
{
    ds_status st = check_figure(fig, err);
    if (st != DS_OK) {
        return st;
    }
    if (path == NULL || path[0] == '\0') {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "plot: no output path given");
    }
    /* Special targets (atomic_file.h): a folder, socket or block device is refused as for every output;
     * PLplot opens the file itself, so a device, FIFO or "-" is refused too (a plot goes to a file). A
     * symbolic link is kept and its target replaced. */
    ds_atomic_mode mode = DS_ATOMIC_RENAME;
    st = ds_atomic_check_target(path, &mode, err);
    if (st != DS_OK) {
        return st;
    }
    if (mode != DS_ATOMIC_RENAME) {
        return ds_error_set(err, DS_EINVAL, "path", NAN,
                            "plot: output '%s' is %s: plots are written to regular files only", path,
                            mode == DS_ATOMIC_STDOUT ? "standard output" : "a device or FIFO");
    }
    char *resolved = NULL;
    struct stat lst;
    if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
        resolved = realpath(path, NULL);
        if (resolved == NULL) {
            return ds_error_set(err, DS_EIO, "path", NAN, "plot: cannot resolve the symbolic link '%s': %s", path,
                                ds_strerror(errno, (char[128]){0}, 128));
        }
    }
    ds_status written = plot_to(fig, resolved != NULL ? resolved : path, format, err);
    free(resolved);
    return written;
}

/* Render fig into "<path>.tmp" and rename it over path (a regular file or none). */
static ds_status plot_to(const ds_plot_figure *fig, const char *path, ds_plot_format format, ds_error *err)
{
    ds_status st = DS_OK;
    char tmp[4096];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp) {
        return ds_error_set(err, DS_EINVAL, "path", NAN, "plot: path '%s' is too long", path);
    }
    /* PLplot would only warn about an unwritable file; find out first, so the error names the path. */
    FILE *probe = fopen(tmp, "wb");
    if (probe == NULL) {
        return ds_error_set(err, DS_EIO, "path", NAN, "plot: cannot write '%s': %s", tmp, ds_strerror(errno, (char[128]){0}, 128));
    }
    fclose(probe);

    PLINT old_stream = 0, stream = 0;
    plgstrm(&old_stream);
    plmkstrm(&stream);
    plot_problem[0] = '\0';
    plsabort(on_abort);
    plsdev(format == DS_PLOT_SVG ? "svg" : "pngcairo");
    plsfnam(tmp);
    plspage(0, 0, fig->width, fig->height, 0, 0);
    plscmap0n(COL_COUNT);
    plscolbg(255, 255, 255);
    plscol0(COL_INK, 20, 20, 20);
    plscol0(COL_GRID, 215, 215, 215);
    plscol0(COL_REF, 110, 110, 110);
    for (int i = 0; i < DS_PLOT_PALETTE; i++) {
        plscol0(COL_SOLID + i, palette[i][0], palette[i][1], palette[i][2]);
        plscol0a(COL_SHADE + i, palette[i][0], palette[i][1], palette[i][2], SHADE_ALPHA);
        plscol0a(COL_FAINT + i, palette[i][0], palette[i][1], palette[i][2], FAINT_ALPHA);
    }
    size_t rows = (fig->n_panels + fig->cols - 1) / fig->cols;
    fig_cols = fig->cols;
    fig_rows = rows;
    plssub((PLINT)fig->cols, (PLINT)rows);
    plinit();
    plfontld(1);
    plschr(0, 0.8);
    for (size_t i = 0; i < fig->n_panels && st == DS_OK; i++) {
        st = draw_panel(&fig->panels[i]);
    }
    plend1();
    plsstrm(old_stream);
    if (st != DS_OK) {
        remove(tmp);
        return ds_error_set(err, st, "plot", NAN, "plot: out of memory drawing '%s'", path);
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return ds_error_set(err, DS_EIO, "path", NAN, "plot: cannot rename '%s' to '%s': %s", tmp, path, ds_strerror(e, (char[128]){0}, 128));
    }
    return DS_OK;
}
