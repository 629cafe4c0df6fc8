/* damper.c: damper force-velocity curves (include/dampspec/damper.h). Every constructor converts its
 * curve into one piecewise-linear form (breakpoints bp, slope and offset per piece) that the force,
 * slope and region queries and the exact integrator share. Thesis ch. 3 (knee curves, eq. 3.9 scaling).
 * SPDX-License-Identifier: MIT */
#include <dampspec/damper.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

/* F(0) of a table must vanish to this fraction of its largest |f| (header contract). */
#define TABLE_ZERO_FORCE_RTOL 1e-9

/* Drop breakpoints between two pieces that are the same line (identical slope and offset), e.g. the
 * v = 0 breakpoint of an asymmetric curve with equal slopes or a knee with ls == hs. The integrator then
 * never splits a step at a kink that is not there. Only exact equality merges: regions are unaffected
 * because they come from knee_rebound / knee_compression, not from the breakpoints. */
static void merge_identical_pieces(ds_damper *d)
{
    size_t out = 0; /* index of the last kept piece */
    for (size_t i = 1; i <= d->n_bp; i++) {
        if (d->slope[i] == d->slope[out] && d->offset[i] == d->offset[out]) {
            continue; /* piece i extends the kept piece: its lower breakpoint bp[i-1] goes */
        }
        d->bp[out] = d->bp[i - 1];
        out++;
        d->slope[out] = d->slope[i];
        d->offset[out] = d->offset[i];
    }
    d->n_bp = out;
}

static ds_status check_slope(double value, const char *param, ds_error *err)
{
    if (!(isfinite(value) && value >= 0.0)) {
        return ds_error_set(err, DS_EINVAL, param, value, "%s = %g N s/m: must be finite and >= 0", param, value);
    }
    return DS_OK;
}

static ds_status check_knee(double value, const char *param, ds_error *err)
{
    if (!(isfinite(value) && value > 0.0)) {
        return ds_error_set(err, DS_EINVAL, param, value, "%s = %g m/s: must be finite and > 0", param, value);
    }
    return DS_OK;
}

static ds_status check_out(const ds_damper *d, ds_error *err)
{
    if (d == NULL) {
        return ds_error_set(err, DS_EINVAL, "d", NAN, "damper pointer d is NULL: must point to storage");
    }
    return DS_OK;
}

ds_status ds_damper_linear(ds_damper *d, double c, ds_error *err)
{
    ds_status s;
    if ((s = check_out(d, err)) != DS_OK || (s = check_slope(c, "c", err)) != DS_OK) {
        return s;
    }
    ds_damper out;
    memset(&out, 0, sizeof out);
    out.kind = DS_DAMPER_LINEAR;
    out.rebound = (ds_damper_side){.ls = c, .hs = c, .knee = INFINITY};
    out.compression = out.rebound;
    out.knee_rebound = INFINITY;
    out.knee_compression = -INFINITY;
    out.n_bp = 0;
    out.slope[0] = c;
    out.offset[0] = 0.0;
    *d = out;
    return DS_OK;
}

ds_status ds_damper_asymmetric(ds_damper *d, double c_rebound, double c_compression, ds_error *err)
{
    ds_status s;
    if ((s = check_out(d, err)) != DS_OK || (s = check_slope(c_rebound, "c_rebound", err)) != DS_OK ||
        (s = check_slope(c_compression, "c_compression", err)) != DS_OK) {
        return s;
    }
    ds_damper out;
    memset(&out, 0, sizeof out);
    out.kind = DS_DAMPER_ASYMMETRIC;
    out.rebound = (ds_damper_side){.ls = c_rebound, .hs = c_rebound, .knee = INFINITY};
    out.compression = (ds_damper_side){.ls = c_compression, .hs = c_compression, .knee = INFINITY};
    out.knee_rebound = INFINITY;
    out.knee_compression = -INFINITY;
    /* Piece 0 is compression (v < 0), piece 1 rebound (v >= 0); both lines pass through the origin. */
    out.n_bp = 1;
    out.bp[0] = 0.0;
    out.slope[0] = c_compression;
    out.slope[1] = c_rebound;
    merge_identical_pieces(&out);
    *d = out;
    return DS_OK;
}

static ds_status check_side(const ds_damper_side *side, const char *name, ds_error *err)
{
    char param[48];
    if (side == NULL) {
        return ds_error_set(err, DS_EINVAL, name, NAN, "%s is NULL: must point to a ds_damper_side", name);
    }
    ds_status s;
    snprintf(param, sizeof param, "%s.ls", name);
    if ((s = check_slope(side->ls, param, err)) != DS_OK) {
        return s;
    }
    snprintf(param, sizeof param, "%s.hs", name);
    if ((s = check_slope(side->hs, param, err)) != DS_OK) {
        return s;
    }
    snprintf(param, sizeof param, "%s.knee", name);
    return check_knee(side->knee, param, err);
}

ds_status ds_damper_knee(ds_damper *d, const ds_damper_side *rebound, const ds_damper_side *compression,
                         ds_error *err)
{
    ds_status s;
    if ((s = check_out(d, err)) != DS_OK || (s = check_side(rebound, "rebound", err)) != DS_OK ||
        (s = check_side(compression, "compression", err)) != DS_OK) {
        return s;
    }
    const ds_damper_side r = *rebound;
    const ds_damper_side c = *compression;
    ds_damper out;
    memset(&out, 0, sizeof out);
    out.kind = DS_DAMPER_KNEE;
    out.rebound = r;
    out.compression = c;
    out.knee_rebound = r.knee;
    out.knee_compression = -c.knee;
    /* Rebound beyond the knee: F = ls knee + hs (v - knee) = hs v + (ls - hs) knee, continuous at the knee.
     * Compression mirrors it (F(-v) = -F_rebound-like(v)): below -knee, F = hs v - (ls - hs) knee. */
    out.n_bp = 3;
    out.bp[0] = -c.knee;
    out.bp[1] = 0.0;
    out.bp[2] = r.knee;
    out.slope[0] = c.hs;
    out.offset[0] = -(c.ls - c.hs) * c.knee;
    out.slope[1] = c.ls;
    out.offset[1] = 0.0;
    out.slope[2] = r.ls;
    out.offset[2] = 0.0;
    out.slope[3] = r.hs;
    out.offset[3] = (r.ls - r.hs) * r.knee;
    merge_identical_pieces(&out);
    *d = out;
    return DS_OK;
}

/* Force of the table's interpolant at v = 0, from the segment containing 0 (or the end segment that
 * extrapolates to it). */
static double table_force_at_zero(const double v[], const double f[], size_t n)
{
    size_t i = 1; /* segment [v[i-1], v[i]] */
    while (i < n - 1 && v[i] <= 0.0) {
        i++;
    }
    const double slope = (f[i] - f[i - 1]) / (v[i] - v[i - 1]);
    return f[i - 1] + slope * (0.0 - v[i - 1]);
}

static ds_status table_row_error(size_t *bad_row, size_t row, ds_status code, const char *param, double value,
                                 const char *msg, ds_error *err)
{
    if (bad_row != NULL) {
        *bad_row = row;
    }
    return ds_error_set(err, code, param, value, "%s", msg);
}

ds_status ds_damper_table_locate(ds_damper *d, const double v[], const double f[], size_t n, size_t *bad_row,
                                 ds_error *err)
{
    char msg[200];
    if (d == NULL) {
        if (bad_row != NULL) {
            *bad_row = n;
        }
        return check_out(d, err);
    }
    if (v == NULL || f == NULL) {
        return table_row_error(bad_row, n, DS_EINVAL, v == NULL ? "v" : "f", NAN,
                               "table array is NULL: must point to n values", err);
    }
    if (n < 2 || n > DS_DAMPER_MAX_POINTS) {
        snprintf(msg, sizeof msg, "table has %zu points: must have 2 to %d", n, DS_DAMPER_MAX_POINTS);
        return table_row_error(bad_row, n, DS_EINVAL, "n", (double)n, msg, err);
    }
    double fmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            snprintf(msg, sizeof msg, "row %zu: velocity %g m/s is not finite", i + 1, v[i]);
            return table_row_error(bad_row, i, DS_EINVAL, "v", v[i], msg, err);
        }
        if (!isfinite(f[i])) {
            snprintf(msg, sizeof msg, "row %zu: force %g N is not finite", i + 1, f[i]);
            return table_row_error(bad_row, i, DS_EINVAL, "f", f[i], msg, err);
        }
        if (i > 0 && !(v[i] > v[i - 1])) {
            snprintf(msg, sizeof msg, "row %zu: velocity %g m/s not above the previous %g m/s", i + 1, v[i],
                     v[i - 1]);
            return table_row_error(bad_row, i, DS_EINVAL, "v", v[i], msg, err);
        }
        if (i > 0 && f[i] < f[i - 1]) {
            snprintf(msg, sizeof msg, "row %zu: force %g N below the previous %g N: forces must not decrease", i + 1,
                     f[i], f[i - 1]);
            return table_row_error(bad_row, i, DS_EINVAL, "f", f[i], msg, err);
        }
        fmax = fmax > fabs(f[i]) ? fmax : fabs(f[i]);
    }
    const double f0 = table_force_at_zero(v, f, n);
    if (fabs(f0) > TABLE_ZERO_FORCE_RTOL * fmax) {
        snprintf(msg, sizeof msg, "table force at v = 0 is %g N: must be 0 (within %g of max |f| = %g N)", f0,
                 TABLE_ZERO_FORCE_RTOL, fmax);
        return table_row_error(bad_row, n, DS_EINVAL, "f", f0, msg, err);
    }

    ds_damper out;
    memset(&out, 0, sizeof out);
    out.kind = DS_DAMPER_TABLE;
    /* Segment j joins point j and j+1; the first and last segments extend to -inf and +inf, so the
     * interior points v[1..n-2] are the breakpoints and piece i is segment i. */
    out.n_bp = n - 2;
    for (size_t i = 0; i + 1 < n; i++) {
        const double slope = (f[i + 1] - f[i]) / (v[i + 1] - v[i]);
        out.slope[i] = slope;
        out.offset[i] = f[i] - slope * v[i];
        if (i > 0) {
            out.bp[i - 1] = v[i];
        }
    }
    /* LS/HS boundary per direction: the interior point where the slope drops most going away from
     * v = 0 (a blow-off valve opening); none when the slope never drops in that direction. */
    double best_r = 0.0, best_c = 0.0;
    out.knee_rebound = INFINITY;
    out.knee_compression = -INFINITY;
    for (size_t i = 0; i < out.n_bp; i++) {
        const double below = out.slope[i], above = out.slope[i + 1];
        if (out.bp[i] > 0.0 && below - above > best_r) {
            best_r = below - above;
            out.knee_rebound = out.bp[i];
        }
        if (out.bp[i] < 0.0 && above - below > best_c) {
            best_c = above - below;
            out.knee_compression = out.bp[i];
        }
    }
    /* The sides report the slope next to v = 0 (ls), the outermost slope (hs) and the knee magnitude. */
    const size_t p0 = ds_damper_piece(&out, 0.0);
    const size_t p0c = p0 > 0 && out.bp[p0 - 1] == 0.0 ? p0 - 1 : p0;
    out.rebound = (ds_damper_side){.ls = out.slope[p0], .hs = out.slope[out.n_bp], .knee = out.knee_rebound};
    out.compression = (ds_damper_side){.ls = out.slope[p0c], .hs = out.slope[0], .knee = -out.knee_compression};
    merge_identical_pieces(&out);
    *d = out;
    return DS_OK;
}

ds_status ds_damper_table(ds_damper *d, const double v[], const double f[], size_t n, ds_error *err)
{
    return ds_damper_table_locate(d, v, f, n, NULL, err);
}

size_t ds_damper_piece(const ds_damper *d, double v)
{
    /* Binary search for the number of breakpoints <= v: that count is the piece index. */
    size_t lo = 0, hi = d->n_bp;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (d->bp[mid] <= v) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return lo;
}

double ds_damper_force(const ds_damper *d, double v)
{
    const size_t i = ds_damper_piece(d, v);
    return d->slope[i] * v + d->offset[i];
}

double ds_damper_slope(const ds_damper *d, double v)
{
    return d->slope[ds_damper_piece(d, v)];
}

double ds_damper_linearised(const ds_damper *d)
{
    const size_t i = ds_damper_piece(d, 0.0);
    if (i > 0 && d->bp[i - 1] == 0.0) {
        return 0.5 * (d->slope[i - 1] + d->slope[i]);
    }
    return d->slope[i];
}

int ds_damper_is_linear(const ds_damper *d)
{
    return d->n_bp == 0 && d->offset[0] == 0.0;
}

ds_region ds_damper_region(const ds_damper *d, double v)
{
    /* Same convention as the pieces: a knee belongs to the piece above it (rebound HS at v = knee,
     * compression LS at v = -knee). */
    if (v >= 0.0) {
        return v >= d->knee_rebound ? DS_REGION_HS_REBOUND : DS_REGION_LS_REBOUND;
    }
    return v < d->knee_compression ? DS_REGION_HS_COMPRESSION : DS_REGION_LS_COMPRESSION;
}

const char *ds_region_name(ds_region r)
{
    switch (r) {
    case DS_REGION_LS_REBOUND:
        return "ls_rebound";
    case DS_REGION_HS_REBOUND:
        return "hs_rebound";
    case DS_REGION_LS_COMPRESSION:
        return "ls_compression";
    case DS_REGION_HS_COMPRESSION:
        return "hs_compression";
    default:
        return "unknown";
    }
}

ds_status ds_damper_scale(ds_damper *d, double gain, ds_error *err)
{
    ds_status s;
    if ((s = check_out(d, err)) != DS_OK) {
        return s;
    }
    if (!(isfinite(gain) && gain > 0.0)) {
        return ds_error_set(err, DS_EINVAL, "gain", gain, "gain = %g: must be finite and > 0", gain);
    }
    /* Thesis eq. 3.9: every slope times the low-speed gain; offsets are slope x knee products, so they
     * scale too and the curve stays continuous with the same knees. */
    for (size_t i = 0; i <= d->n_bp; i++) {
        d->slope[i] *= gain;
        d->offset[i] *= gain;
    }
    d->rebound.ls *= gain;
    d->rebound.hs *= gain;
    d->compression.ls *= gain;
    d->compression.hs *= gain;
    return DS_OK;
}

const char *ds_damper_kind_name(ds_damper_kind kind)
{
    switch (kind) {
    case DS_DAMPER_LINEAR:
        return "linear";
    case DS_DAMPER_ASYMMETRIC:
        return "asymmetric";
    case DS_DAMPER_KNEE:
        return "knee";
    case DS_DAMPER_TABLE:
        return "table";
    default:
        return "unknown";
    }
}
