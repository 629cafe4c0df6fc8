/* damper.h: damper force-velocity (F-v) curves: linear, asymmetric linear, piecewise-linear knee
 * curves per direction, and tabulated dyno points. Every curve is stored in one piecewise-linear
 * form (breakpoints, slope and offset per piece), which is what the exact integrator needs.
 * Convention (docs/conventions.md): v = xdot_s - xdot_u, extension (v > 0) is rebound, force positive in rebound.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_DAMPER_H
#define DAMPSPEC_DAMPER_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_DAMPER_MAX_POINTS 256 /* most breakpoints a curve may have (table rows) */

typedef enum ds_damper_kind {
    DS_DAMPER_LINEAR,     /* F = c v */
    DS_DAMPER_ASYMMETRIC, /* F = c_rebound v (v > 0), c_compression v (v < 0) */
    DS_DAMPER_KNEE,       /* per direction: low-speed slope up to the knee, high-speed slope beyond */
    DS_DAMPER_TABLE       /* linear interpolation of dyno points, end slopes extrapolated */
} ds_damper_kind;

/* Where on the curve a velocity falls. Tables use knee_rebound / knee_compression below. */
typedef enum ds_region {
    DS_REGION_LS_REBOUND,
    DS_REGION_HS_REBOUND,
    DS_REGION_LS_COMPRESSION,
    DS_REGION_HS_COMPRESSION,
    DS_REGION_COUNT
} ds_region;

/* One direction of a knee curve. All values are magnitudes (compression given positive too). */
typedef struct ds_damper_side {
    double ls;   /* low-speed slope [N s/m], >= 0 */
    double hs;   /* high-speed slope [N s/m], >= 0 */
    double knee; /* knee velocity [m/s], > 0 */
} ds_damper_side;

/* A plain value: the caller owns it, copies are independent. Fill it with a constructor below;
 * the derived fields are then consistent and must not be edited by hand. */
typedef struct ds_damper {
    ds_damper_kind kind;
    ds_damper_side rebound;     /* as given (linear/asymmetric: hs = ls, knee = +inf) */
    ds_damper_side compression; /* as given, magnitudes */
    double knee_rebound;        /* LS/HS boundary in rebound [m/s] (> 0, +inf if none) */
    double knee_compression;    /* LS/HS boundary in compression [m/s] (< 0, -inf if none) */
    /* Derived piecewise-linear form: piece i (0..n_bp) covers bp[i-1] <= v < bp[i], with
     * bp[-1] = -inf and bp[n_bp] = +inf, and there F(v) = slope[i] v + offset[i]. */
    size_t n_bp;                              /* number of breakpoints */
    double bp[DS_DAMPER_MAX_POINTS];          /* breakpoint velocities [m/s], strictly increasing */
    double slope[DS_DAMPER_MAX_POINTS + 1];   /* slope of each piece [N s/m] */
    double offset[DS_DAMPER_MAX_POINTS + 1];  /* force at v = 0 of each piece's line [N] */
} ds_damper;

/* Every constructor merges neighbouring pieces that are the same line, so a breakpoint is always a kink
 * (asymmetric with equal slopes, or a knee with ls == hs, drops that breakpoint; the regions still use the
 * knees as given). Tables keep their interior points as breakpoints; their sides report ls = the slope next
 * to v = 0, hs = the outermost slope, knee = the detected LS/HS boundary (+inf if none). */

/* Linear damper F = c v. c [N s/m] >= 0. Returns DS_EINVAL (param "c") otherwise; d untouched on failure. */
DS_API ds_status ds_damper_linear(ds_damper *d, double c, ds_error *err);

/* Asymmetric linear damper: c_rebound for v > 0, c_compression for v < 0, both [N s/m] >= 0. */
DS_API ds_status ds_damper_asymmetric(ds_damper *d, double c_rebound, double c_compression, ds_error *err);

/* Piecewise-linear knee curve per direction; force continuous at each knee:
 * rebound F = ls v (0 <= v <= knee), ls knee + hs (v - knee) beyond; compression mirrored.
 * Slopes >= 0, knees > 0 (params "rebound.ls", "compression.knee", ...). */
DS_API ds_status ds_damper_knee(ds_damper *d, const ds_damper_side *rebound, const ds_damper_side *compression,
                                ds_error *err);

/* Tabulated curve from n >= 2 dyno points (v [m/s], f [N]); interpolation is linear between points
 * (monotone by construction) and the end pieces extrapolate. Requires strictly increasing v,
 * non-decreasing f, and F(0) = 0 (|F(0)| <= 1e-9 max|f|). The LS/HS boundary of each direction is the
 * point where the slope drops most (none if the slope never drops). n <= DS_DAMPER_MAX_POINTS. */
DS_API ds_status ds_damper_table(ds_damper *d, const double v[], const double f[], size_t n, ds_error *err);

/* As ds_damper_table, and when the failure concerns one row, *bad_row (may be NULL) is set to its index
 * (0-based; rows are named from 1 in messages: "row 3: ..."); otherwise *bad_row = n. Lets a file reader
 * map the row back to a line of its file. *bad_row is untouched on success. */
DS_API ds_status ds_damper_table_locate(ds_damper *d, const double v[], const double f[], size_t n, size_t *bad_row,
                                        ds_error *err);

/* Force [N] at velocity v [m/s]. */
DS_API double ds_damper_force(const ds_damper *d, double v);

/* Index of the piece containing v (bp[i-1] <= v < bp[i]), 0..n_bp. */
DS_API size_t ds_damper_piece(const ds_damper *d, double v);

/* Slope dF/dv [N s/m] of the piece containing v (at a breakpoint: the piece above it). */
DS_API double ds_damper_slope(const ds_damper *d, double v);

/* The curve's linearisation at v = 0 [N s/m]: the slope there, or the mean of the two slopes
 * when v = 0 is a breakpoint (asymmetric curves). */
DS_API double ds_damper_linearised(const ds_damper *d);

/* 1 if the curve is one straight line through the origin (no breakpoints). */
DS_API int ds_damper_is_linear(const ds_damper *d);

/* Region of velocity v: rebound for v > 0, compression for v < 0 (v = 0 counts as LS rebound). */
DS_API ds_region ds_damper_region(const ds_damper *d, double v);

/* "ls_rebound", "hs_rebound", "ls_compression", "hs_compression". */
DS_API const char *ds_region_name(ds_region r);

/* Multiply every slope by gain > 0 (thesis eq. 3.9), keeping the knees. */
DS_API ds_status ds_damper_scale(ds_damper *d, double gain, ds_error *err);

/* "linear", "asymmetric", "knee", "table". */
DS_API const char *ds_damper_kind_name(ds_damper_kind kind);

#ifdef __cplusplus
}
#endif
#endif
