/* ride.c: ride comfort (ISO 2631-1 a_w, VDV, crest factor, MTVV, comfort bands), road holding (DLC, load
 * extremes, lift-off) on records, and the spectral route |H|^2 x road PSD for linear cars
 * (include/dampspec/ride.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/ride.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/freq.h>
#include <dampspec/limits.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static ds_status check_window(size_t n, double rate, size_t i0, ds_error *err)
{
    if (n < 2) {
        return ds_error_set(err, DS_EINVAL, "n", (double)n, "ride metrics need at least 2 samples (got %zu)", n);
    }
    if (!(rate > 0.0) || !isfinite(rate)) {
        return ds_error_set(err, DS_EINVAL, "rate", rate, "rate = %g Hz: must be a finite number > 0", rate);
    }
    if (i0 + 2 > n) {
        return ds_error_set(err, DS_EINVAL, "i0", (double)i0,
                            "analysis window starts at sample %zu of %zu: it needs at least 2 samples", i0, n);
    }
    return DS_OK;
}

ds_status ds_ride_comfort(ds_weighting_kind kind, const double a[], size_t n, double rate, size_t i0,
                          ds_comfort *out, double weighted[], ds_error *err)
{
    ds_status st = check_window(n, rate, i0, err);
    if (st != DS_OK) {
        return st;
    }
    double *aw = weighted != NULL ? weighted : malloc(n * sizeof *aw);
    if (aw == NULL) {
        return ds_error_set(err, DS_ENOMEM, NULL, NAN, "out of memory for %zu weighted samples", n);
    }
    st = ds_weighting_apply(kind, a, n, rate, aw, err);
    if (st != DS_OK) {
        if (aw != weighted) {
            free(aw);
        }
        return st;
    }
    const size_t m = n - i0;
    const double dt = 1.0 / rate;
    double s2 = 0.0, s4 = 0.0, peak = 0.0;
    for (size_t i = i0; i < n; i++) {
        const double x2 = aw[i] * aw[i];
        s2 += x2;
        s4 += x2 * x2;
        peak = fmax(peak, fabs(aw[i]));
    }
    out->aw = sqrt(s2 / (double)m);
    out->vdv = pow(s4 * dt, 0.25);
    out->peak = peak;
    out->crest = out->aw > 0.0 ? peak / out->aw : NAN;
    /* MTVV: running mean square over the last tau seconds (a window of w samples), its maximum. */
    const size_t w = (size_t)llround(DS_RIDE_MTVV_TAU * rate);
    if (w >= 1 && w <= m) {
        double run = 0.0, best = 0.0;
        for (size_t i = i0; i < n; i++) {
            run += aw[i] * aw[i];
            if (i >= i0 + w) {
                run -= aw[i - w] * aw[i - w];
            }
            if (i + 1 >= i0 + w) {
                best = fmax(best, run);
            }
        }
        out->mtvv = sqrt(fmax(best, 0.0) / (double)w);
    } else {
        out->mtvv = NAN;
    }
    if (aw != weighted) {
        free(aw);
    }
    return DS_OK;
}

const char *ds_ride_comfort_band(double aw)
{
    /* ISO 2631-1 Annex C.2.3: the bands overlap; where two apply, both are named. */
    if (!(aw >= 0.0)) {
        return "-";
    }
    if (aw < 0.315) {
        return "not uncomfortable";
    }
    if (aw < 0.5) {
        return "a little uncomfortable";
    }
    if (aw <= 0.63) {
        return "a little uncomfortable to fairly uncomfortable";
    }
    if (aw < 0.8) {
        return "fairly uncomfortable";
    }
    if (aw <= 1.0) {
        return "fairly uncomfortable to uncomfortable";
    }
    if (aw < 1.25) {
        return "uncomfortable";
    }
    if (aw <= 1.6) {
        return "uncomfortable to very uncomfortable";
    }
    if (aw < 2.0) {
        return "very uncomfortable";
    }
    if (aw <= 2.5) {
        return "very uncomfortable to extremely uncomfortable";
    }
    return "extremely uncomfortable";
}

void ds_ride_rms_range(const double x[], size_t n, size_t i0, double *rms, double *min, double *max)
{
    double s2 = 0.0, lo = INFINITY, hi = -INFINITY;
    for (size_t i = i0; i < n; i++) {
        s2 += x[i] * x[i];
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
    }
    const size_t m = n > i0 ? n - i0 : 0;
    if (rms) {
        *rms = m ? sqrt(s2 / (double)m) : NAN;
    }
    if (min) {
        *min = m ? lo : NAN;
    }
    if (max) {
        *max = m ? hi : NAN;
    }
}

ds_status ds_ride_road_holding(const double f[], size_t n, double rate, size_t i0, double static_load,
                               ds_road_holding *out, ds_error *err)
{
    ds_status st = check_window(n, rate, i0, err);
    if (st != DS_OK) {
        return st;
    }
    if (!(static_load > 0.0) || !isfinite(static_load)) {
        return ds_error_set(err, DS_EINVAL, "static_load", static_load, "static load = %g N: must be > 0",
                            static_load);
    }
    double rms, lo, hi;
    ds_ride_rms_range(f, n, i0, &rms, &lo, &hi);
    double s2 = 0.0;
    size_t off = 0, count = 0;
    int was_on = 1;
    for (size_t i = i0; i < n; i++) {
        const double load = static_load + f[i];
        s2 += load * load;
        const int on = load > 0.0;
        if (!on) {
            off++;
            if (was_on) {
                count++;
            }
        }
        was_on = on;
    }
    const size_t m = n - i0;
    out->static_load = static_load;
    out->rms_variation = rms;
    out->dlc = rms / static_load;
    out->min_load = static_load + lo;
    out->max_load = static_load + hi;
    out->rms_load = sqrt(s2 / (double)m);
    out->lift_offs = count;
    out->time_off = (double)off / rate;
    out->share_off = (double)off / (double)m;
    return DS_OK;
}

void ds_ride_limit_summary(const ds_limit_event events[], size_t n_events, double t0, double t_end,
                           ds_limit_summary *out)
{
    memset(out, 0, sizeof *out);
    double since_w[DS_MAX_WHEELS], since_s[DS_MAX_MOUNTS][2];
    int on_w[DS_MAX_WHEELS] = {0}, on_s[DS_MAX_MOUNTS][2] = {{0}};
    for (size_t e = 0; e < n_events && events != NULL; e++) {
        const ds_limit_event *ev = &events[e];
        if (ev->t > t_end) {
            break;
        }
        const double t = fmax(ev->t, t0);
        const size_t i = ev->index;
        const int r = ev->rebound ? 1 : 0;
        if ((ev->kind == DS_EVENT_LIFT_OFF || ev->kind == DS_EVENT_TOUCH_DOWN) && i >= DS_MAX_WHEELS) {
            continue;
        }
        if ((ev->kind == DS_EVENT_STOP_ENGAGE || ev->kind == DS_EVENT_STOP_RELEASE) && i >= DS_MAX_MOUNTS) {
            continue;
        }
        switch (ev->kind) {
        case DS_EVENT_LIFT_OFF:
            on_w[i] = 1;
            since_w[i] = t;
            out->lift_offs[i] += ev->t >= t0;
            break;
        case DS_EVENT_TOUCH_DOWN:
            if (on_w[i]) {
                out->flight_time[i] += t - since_w[i];
            }
            on_w[i] = 0;
            break;
        case DS_EVENT_STOP_ENGAGE:
            on_s[i][r] = 1;
            since_s[i][r] = t;
            out->stop_contacts[i][r] += ev->t >= t0;
            break;
        case DS_EVENT_STOP_RELEASE:
            if (on_s[i][r]) {
                out->stop_time[i][r] += t - since_s[i][r];
            }
            on_s[i][r] = 0;
            break;
        }
    }
    const double window = t_end - t0;
    for (size_t w = 0; w < DS_MAX_WHEELS; w++) {
        if (on_w[w]) {
            out->flight_time[w] += t_end - since_w[w];
        }
        out->flight_share[w] = window > 0.0 ? out->flight_time[w] / window : 0.0;
        out->total_lift_offs += out->lift_offs[w];
        out->total_flight_time += out->flight_time[w];
        out->max_flight_share = fmax(out->max_flight_share, out->flight_share[w]);
    }
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        for (int r = 0; r < 2; r++) {
            if (on_s[j][r]) {
                out->stop_time[j][r] += t_end - since_s[j][r];
            }
            out->total_contacts += out->stop_contacts[j][r];
            out->total_stop_time += out->stop_time[j][r];
        }
    }
}

/* Cross-spectrum over auto-spectrum of the two tracks at f [Hz]. */
static double track_coherence(const ds_road_lines *l, double f_hz)
{
    return ds_road_track_coherence(l, f_hz / l->speed);
}

/* Per-frequency power of every response for unit road PSD: |H|^2, combining half-roll tracks. */
typedef struct spectral_point {
    double body_acc2, tyre2[DS_MAX_WHEELS], travel2[DS_MAX_MOUNTS];
} spectral_point;

static ds_status spectral_at(const ds_model *model, const double c_mount[], const ds_road_lines *l, double f,
                             spectral_point *sp, ds_error *err)
{
    memset(sp, 0, sizeof *sp);
    const double w2 = (2.0 * M_PI * f) * (2.0 * M_PI * f);
    double rho = model->kind == DS_MODEL_HALF_ROLL ? track_coherence(l, f) : 1.0;
    /* In phase and (half-roll) anti-phase: tracks with coherence rho give
     * |H1 + H2|^2 (1 + rho)/2 + |H1 - H2|^2 (1 - rho)/2 per unit PSD. */
    for (int anti = 0; anti < 2; anti++) {
        double weight = anti ? 0.5 * (1.0 - rho) : (model->kind == DS_MODEL_HALF_ROLL ? 0.5 * (1.0 + rho) : 1.0);
        if (weight == 0.0) {
            continue;
        }
        ds_frf_point p;
        ds_status st = ds_frf_compute_linear(model, c_mount, anti, &f, 1, &p, err);
        if (st != DS_OK) {
            return st;
        }
        sp->body_acc2 += weight * w2 * w2 * (p.q_re[0] * p.q_re[0] + p.q_im[0] * p.q_im[0]);
        for (size_t w = 0; w < model->n_wheels; w++) {
            sp->tyre2[w] += weight * (p.tyre_re[w] * p.tyre_re[w] + p.tyre_im[w] * p.tyre_im[w]);
        }
        for (size_t j = 0; j < model->n_mounts; j++) {
            sp->travel2[j] += weight * (p.travel_re[j] * p.travel_re[j] + p.travel_im[j] * p.travel_im[j]);
        }
        if (model->kind != DS_MODEL_HALF_ROLL) {
            break;
        }
    }
    return DS_OK;
}

ds_status ds_ride_spectral_psd(const ds_model *model, const double c_mount[], const ds_road_lines *lines,
                               ds_weighting_kind kind, const double f_hz[], size_t n, double psd[],
                               double psd_weighted[], ds_error *err)
{
    if (model == NULL || c_mount == NULL || lines == NULL || f_hz == NULL) {
        return ds_error_set(err, DS_EINVAL, NULL, NAN, "spectral route: model, dampers, road and frequencies needed");
    }
    for (size_t i = 0; i < n; i++) {
        spectral_point sp;
        ds_status st = spectral_at(model, c_mount, lines, f_hz[i], &sp, err);
        if (st != DS_OK) {
            return st;
        }
        const double g = ds_road_lines_psd(lines, f_hz[i]);
        const double wm = ds_weighting_mag(kind, f_hz[i]);
        if (psd) {
            psd[i] = sp.body_acc2 * g;
        }
        if (psd_weighted) {
            psd_weighted[i] = wm * wm * sp.body_acc2 * g;
        }
    }
    return DS_OK;
}

ds_status ds_ride_spectral_route(const ds_model *model, const double c_mount[], const ds_road_lines *lines,
                                 ds_weighting_kind kind, size_t points, ds_ride_spectral *out, ds_error *err)
{
    if (model == NULL || c_mount == NULL || lines == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, NULL, NAN, "spectral route: model, dampers and a random road needed");
    }
    if (points == 0) {
        points = 4000;
    }
    if (points < 16) {
        return ds_error_set(err, DS_EINVAL, "points", (double)points, "spectral route: %zu points: need >= 16",
                            points);
    }
    memset(out, 0, sizeof *out);
    const double f_lo = lines->n_lo * lines->speed, f_hi = lines->n_hi * lines->speed;
    const double L = log(f_hi / f_lo);
    double acc = 0.0, aw = 0.0, tyre[DS_MAX_WHEELS] = {0}, travel[DS_MAX_MOUNTS] = {0};
    for (size_t i = 0; i < points; i++) {
        /* Trapezoid in u = ln f: int g(f) df = int g(f) f du; the ends just inside the band. */
        const double u = L * (double)i / (double)(points - 1);
        double f = f_lo * exp(u);
        if (i == 0) {
            f = f_lo * (1.0 + 1e-12);
        } else if (i + 1 == points) {
            f = f_hi * (1.0 - 1e-12);
        }
        const double du = L / (double)(points - 1) * ((i == 0 || i + 1 == points) ? 0.5 : 1.0);
        spectral_point sp;
        ds_status st = spectral_at(model, c_mount, lines, f, &sp, err);
        if (st != DS_OK) {
            return st;
        }
        const double g = ds_road_lines_psd(lines, f) * f * du;
        const double wm = ds_weighting_mag(kind, f);
        acc += sp.body_acc2 * g;
        aw += wm * wm * sp.body_acc2 * g;
        for (size_t w = 0; w < model->n_wheels; w++) {
            tyre[w] += sp.tyre2[w] * g;
        }
        for (size_t j = 0; j < model->n_mounts; j++) {
            travel[j] += sp.travel2[j] * g;
        }
    }
    ds_static_state ss;
    ds_model_static_state(model, &ss);
    out->body_acc_rms = sqrt(acc);
    out->aw = sqrt(aw);
    for (size_t w = 0; w < model->n_wheels; w++) {
        out->tyre_rms[w] = sqrt(tyre[w]);
        out->dlc[w] = ss.tyre_load[w] > 0.0 ? out->tyre_rms[w] / ss.tyre_load[w] : NAN;
    }
    for (size_t j = 0; j < model->n_mounts; j++) {
        out->travel_rms[j] = sqrt(travel[j]);
    }
    out->f_lo = f_lo;
    out->f_hi = f_hi;
    out->points = points;
    return DS_OK;
}
