/* ride.h: ride comfort and road holding on a simulated record, and the same figures by the spectral route
 * for a linear car on a random road.
 * Comfort (ISO 2631-1): the weighted acceleration a_w(t) (weighting.h, applied to the whole record), then
 * over the analysis window: a_w = RMS [m/s^2], VDV = (int a_w^4 dt)^(1/4) [m/s^1.75], crest factor =
 * max |a_w| / a_w, MTVV = the largest running RMS over tau = 1 s (linear integration, ISO 2631-1 eq. 3),
 * and the comfort reactions of its Annex C (overlapping bands: < 0.315 not uncomfortable, 0.315-0.63 a little
 * uncomfortable, 0.5-1 fairly uncomfortable, 0.8-1.6 uncomfortable, 1.25-2.5 very uncomfortable, > 2 extremely
 * uncomfortable, all m/s^2).
 * Road holding: dynamic load coefficient DLC = RMS(tyre force variation) / static load, minimum and maximum
 * total load, and the count and time share of the instants the total load is <= 0.
 * Spectral route: response PSD |H(f)|^2 G(f) with G the road's temporal PSD (ds_road_lines_psd), RMS by
 * integration over the road's band (trapezoid in log f).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_RIDE_H
#define DAMPSPEC_RIDE_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/limits.h>
#include <dampspec/model.h>
#include <dampspec/road.h>
#include <dampspec/status.h>
#include <dampspec/weighting.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_RIDE_MTVV_TAU 1.0 /* running-RMS integration time [s] */

typedef struct ds_comfort {
    double aw;     /* weighted RMS [m/s^2] */
    double vdv;    /* vibration dose value [m/s^1.75] */
    double crest;  /* crest factor [-] */
    double mtvv;   /* maximum transient vibration value [m/s^2] (NaN when the window is shorter than tau) */
    double peak;   /* max |a_w| [m/s^2] */
} ds_comfort;

/* Comfort figures of acceleration a[0..n) [m/s^2] sampled at rate [Hz], weighted with kind over the whole
 * record, evaluated over samples i0..n-1 (i0 skips a start transient; n - i0 >= 2). weighted (may be NULL)
 * receives a_w(t) for all n samples. DS_EINVAL naming "n", "rate" or "i0"; DS_ENOMEM. */
DS_API ds_status ds_ride_comfort(ds_weighting_kind kind, const double a[], size_t n, double rate, size_t i0,
                                 ds_comfort *out, double weighted[], ds_error *err);

/* The ISO 2631-1 Annex C reaction(s) for a_w [m/s^2]: "not uncomfortable", "a little uncomfortable",
 * "a little uncomfortable to fairly uncomfortable" (where bands overlap), ... Static text. */
DS_API const char *ds_ride_comfort_band(double aw);

typedef struct ds_road_holding {
    double static_load;  /* [N] */
    double dlc;          /* RMS tyre force variation / static load [-] */
    double rms_variation;/* [N] */
    double min_load;     /* static + min variation [N] */
    double max_load;     /* [N] */
    double rms_load;     /* RMS of the total load [N] */
    size_t lift_offs;    /* samples where the total load goes from > 0 to <= 0 */
    double time_off;     /* time with total load <= 0 [s] (samples x 1/rate) */
    double share_off;    /* time_off / window length [-] */
} ds_road_holding;

/* Road holding of the tyre force variation f[0..n) [N] over samples i0..n-1, static_load > 0 [N]. */
DS_API ds_status ds_ride_road_holding(const double f[], size_t n, double rate, size_t i0, double static_load,
                                      ds_road_holding *out, ds_error *err);

/* The exactly located tyre contact and stop events of a run (ds_channels.events, sim.h) summed over a
 * window [t0, t_end]: per wheel the lift-offs, the time in flight and its share of the window; per mount
 * and stop (0 bump, 1 rebound) the contacts and the time engaged. A phase open at t0 or at t_end counts
 * its part inside the window (a contact or lift-off that began before t0 is not counted again). */
typedef struct ds_limit_summary {
    size_t lift_offs[DS_MAX_WHEELS];
    double flight_time[DS_MAX_WHEELS];       /* [s] */
    double flight_share[DS_MAX_WHEELS];      /* flight_time / window [-] */
    size_t stop_contacts[DS_MAX_MOUNTS][2];
    double stop_time[DS_MAX_MOUNTS][2];      /* [s] */
    size_t total_lift_offs, total_contacts;  /* over wheels; over mounts and both stops */
    double total_flight_time, max_flight_share, total_stop_time;
} ds_limit_summary;

DS_API void ds_ride_limit_summary(const ds_limit_event events[], size_t n_events, double t0, double t_end,
                                  ds_limit_summary *out);

/* RMS, minimum and maximum of x over samples i0..n-1. */
DS_API void ds_ride_rms_range(const double x[], size_t n, size_t i0, double *rms, double *min, double *max);

/* The spectral route on a linear car (dampers replaced by c_mount[j] N s/m). Body acceleration is the first
 * coordinate's (body, or bounce); half-roll tracks combine in-phase and anti-phase responses with the road's
 * coherence rho (identical 1, independent 0, coherent: its model). */
typedef struct ds_ride_spectral {
    double body_acc_rms;               /* [m/s^2] */
    double aw;                         /* weighted body acceleration RMS [m/s^2] */
    double tyre_rms[DS_MAX_WHEELS];    /* tyre force variation RMS [N] */
    double dlc[DS_MAX_WHEELS];         /* tyre_rms / static load */
    double travel_rms[DS_MAX_MOUNTS];  /* [m] */
    double f_lo, f_hi;                 /* integration band [Hz] */
    size_t points;                     /* frequencies used */
} ds_ride_spectral;

/* points >= 16 log-spaced frequencies over the road's band (0 = 4000). DS_EINVAL, DS_ENOMEM, DS_ENUMERIC. */
DS_API ds_status ds_ride_spectral_route(const ds_model *model, const double c_mount[], const ds_road_lines *lines,
                                        ds_weighting_kind kind, size_t points, ds_ride_spectral *out,
                                        ds_error *err);

/* Weighted and unweighted body acceleration PSD [(m/s^2)^2/Hz] at f_hz[0..n) by the spectral route
 * (either output may be NULL). */
DS_API ds_status ds_ride_spectral_psd(const ds_model *model, const double c_mount[], const ds_road_lines *lines,
                                      ds_weighting_kind kind, const double f_hz[], size_t n, double psd[],
                                      double psd_weighted[], ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
