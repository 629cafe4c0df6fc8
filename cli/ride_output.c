/* ride_output.c: the ride block of `dampspec simulate`: ISO 2631-1 comfort of the body acceleration, road
 * holding per tyre (DLC, total load), travel per mount, and for a linear car on a random road the same
 * figures by the spectral route beside the simulation; as JSON and as text.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/json.h>
#include <dampspec/limits.h>
#include <dampspec/ride.h>

#include "args.h"
#include "ride_output.h"

static const char *prefixed(char *buf, size_t len, const char *prefix, const char *name)
{
    if (prefix == NULL || prefix[0] == '\0') {
        snprintf(buf, len, "%s", name);
    } else {
        snprintf(buf, len, "%s_%s", prefix, name);
    }
    return buf;
}

size_t cli_ride_start(const cli_common *c)
{
    double t0 = 0.0;
    if (c->road.kind == DS_ROAD_RANDOM && c->road.lines != NULL) {
        t0 = c->road.lines->fade; /* metrics start once the road is fully faded in */
    }
    size_t i0 = (size_t)llround(t0 * c->sim.rate);
    return i0;
}

int cli_ride_applies(const cli_common *c)
{
    return c->road.kind == DS_ROAD_RANDOM || c->road.kind == DS_ROAD_BUMP || c->road.kind == DS_ROAD_POTHOLE ||
           c->sim.gravity;
}

json_t *cli_ride_json(const cli_common *c, const ds_damper dampers[], const ds_channels *ch, ds_error *err)
{
    const ds_model *m = &c->model;
    size_t i0 = cli_ride_start(c);
    if (i0 + 2 > ch->n) {
        i0 = 0;
    }
    json_t *ride = json_object();
    json_object_set_new(ride, "window_start", ds_json_number((double)i0 / ch->rate));
    const char *acc_name = m->kind == DS_MODEL_QUARTER1 || m->kind == DS_MODEL_QUARTER2 ? "body_acceleration"
                                                                                          : "bounce_acceleration";
    const double *acc = ds_channels_get(ch, acc_name);
    ds_comfort cf;
    if (acc != NULL && ds_ride_comfort(DS_WEIGHTING_WK, acc, ch->n, ch->rate, i0, &cf, NULL, err) == DS_OK) {
        double rms;
        ds_ride_rms_range(acc, ch->n, i0, &rms, NULL, NULL);
        json_t *o = json_object();
        json_object_set_new(o, "weighting", json_string("wk"));
        json_object_set_new(o, "rms", ds_json_number(rms));
        json_object_set_new(o, "aw", ds_json_number(cf.aw));
        json_object_set_new(o, "vdv", ds_json_number(cf.vdv));
        json_object_set_new(o, "crest", ds_json_number(cf.crest));
        json_object_set_new(o, "mtvv", ds_json_number(cf.mtvv));
        json_object_set_new(o, "peak", ds_json_number(cf.peak));
        json_object_set_new(o, "comfort", json_string(ds_ride_comfort_band(cf.aw)));
        json_object_set_new(ride, "comfort", o);
    } else if (acc != NULL) {
        json_decref(ride);
        return NULL;
    }
    ds_static_state ss;
    ds_model_static_state(m, &ss);
    if (m->has_tyre) {
        json_t *tyres = json_object();
        for (size_t w = 0; w < m->n_wheels; w++) {
            char name[64];
            const double *f = ds_channels_get(ch, prefixed(name, sizeof name, m->wheel[w], "tyre_force"));
            ds_road_holding rh;
            if (f == NULL || ds_ride_road_holding(f, ch->n, ch->rate, i0, ss.tyre_load[w], &rh, err) != DS_OK) {
                continue;
            }
            json_t *o = json_object();
            json_object_set_new(o, "static_load", ds_json_number(rh.static_load));
            json_object_set_new(o, "dlc", ds_json_number(rh.dlc));
            json_object_set_new(o, "min_load", ds_json_number(rh.min_load));
            json_object_set_new(o, "max_load", ds_json_number(rh.max_load));
            json_object_set_new(o, "unloaded_samples_share", ds_json_number(rh.share_off));
            json_object_set_new(tyres, m->wheel[w][0] ? m->wheel[w] : "tyre", o);
        }
        json_object_set_new(ride, "road_holding", tyres);
    }
    json_t *travel = json_object();
    for (size_t j = 0; j < m->n_mounts; j++) {
        char name[64];
        const double *x = ds_channels_get(ch, prefixed(name, sizeof name, m->mount[j], "travel"));
        if (x == NULL) {
            continue;
        }
        double rms, lo, hi;
        ds_ride_rms_range(x, ch->n, i0, &rms, &lo, &hi);
        json_t *o = json_object();
        json_object_set_new(o, "rms", ds_json_number(rms));
        json_object_set_new(o, "min", ds_json_number(lo));
        json_object_set_new(o, "max", ds_json_number(hi));
        if (c->sim.bump_k > 0.0) {
            json_object_set_new(o, "bump_gap", ds_json_number(c->sim.bump_gap));
        }
        if (c->sim.rebound_k > 0.0) {
            json_object_set_new(o, "rebound_gap", ds_json_number(c->sim.rebound_gap));
        }
        json_object_set_new(travel, m->mount[j][0] ? m->mount[j] : "damper", o);
    }
    json_object_set_new(ride, "travel", travel);
    /* The spectral route beside the simulation: linear dampers on a random road, no limits. */
    int linear = 1;
    for (size_t j = 0; j < m->n_mounts; j++) {
        linear &= ds_damper_is_linear(&dampers[j]);
    }
    if (c->road.kind == DS_ROAD_RANDOM && c->road.lines != NULL && linear && !c->sim.lift_off &&
        c->sim.bump_k == 0.0 && c->sim.rebound_k == 0.0) {
        double cm[DS_MAX_MOUNTS];
        for (size_t j = 0; j < m->n_mounts; j++) {
            cm[j] = dampers[j].slope[0];
        }
        ds_ride_spectral sr;
        if (ds_ride_spectral_route(m, cm, c->road.lines, DS_WEIGHTING_WK, 0, &sr, err) != DS_OK) {
            json_decref(ride);
            return NULL;
        }
        json_t *o = json_object();
        json_object_set_new(o, "body_acceleration_rms", ds_json_number(sr.body_acc_rms));
        json_object_set_new(o, "aw", ds_json_number(sr.aw));
        json_t *d = json_object(), *t = json_object();
        for (size_t w = 0; w < m->n_wheels && m->has_tyre; w++) {
            json_object_set_new(d, m->wheel[w][0] ? m->wheel[w] : "tyre", ds_json_number(sr.dlc[w]));
        }
        for (size_t j = 0; j < m->n_mounts; j++) {
            json_object_set_new(t, m->mount[j][0] ? m->mount[j] : "damper", ds_json_number(sr.travel_rms[j]));
        }
        json_object_set_new(o, "dlc", d);
        json_object_set_new(o, "travel_rms", t);
        json_object_set_new(o, "band_hz", json_pack("[o,o]", ds_json_number(sr.f_lo), ds_json_number(sr.f_hi)));
        json_object_set_new(ride, "spectral_route", o);
    }
    return ride;
}

void cli_ride_print(const json_t *ride)
{
    if (ride == NULL) {
        return;
    }
    printf("\nride (from %.6g s on)\n", json_number_value(json_object_get(ride, "window_start")));
    const json_t *cf = json_object_get(ride, "comfort");
    const json_t *sr = json_object_get(ride, "spectral_route");
    if (cf != NULL) {
        printf("comfort (ISO 2631-1 Wk)       simulated%s\n", sr ? "   spectral route" : "");
        printf("  body acceleration RMS [m/s^2] %10.5g", json_number_value(json_object_get(cf, "rms")));
        if (sr) {
            printf("  %14.5g", json_number_value(json_object_get(sr, "body_acceleration_rms")));
        }
        printf("\n  a_w [m/s^2]                   %10.5g", json_number_value(json_object_get(cf, "aw")));
        if (sr) {
            printf("  %14.5g", json_number_value(json_object_get(sr, "aw")));
        }
        printf("\n  VDV [m/s^1.75]                %10.5g\n", json_number_value(json_object_get(cf, "vdv")));
        printf("  crest factor [-]              %10.5g\n", json_number_value(json_object_get(cf, "crest")));
        printf("  MTVV (1 s) [m/s^2]            %10.5g\n", json_number_value(json_object_get(cf, "mtvv")));
        printf("  comfort reaction              %s\n", json_string_value(json_object_get(cf, "comfort")));
    }
    const json_t *rh = json_object_get(ride, "road_holding");
    if (rh != NULL) {
        const char *key;
        const json_t *o;
        json_object_foreach((json_t *)rh, key, o)
        {
            printf("road holding %-12s DLC %.5g", key, json_number_value(json_object_get(o, "dlc")));
            if (sr) {
                printf(" (spectral %.5g)", json_number_value(json_object_get(json_object_get(sr, "dlc"), key)));
            }
            printf(", total load min %.6g N, max %.6g N (static %.6g N)\n",
                   json_number_value(json_object_get(o, "min_load")), json_number_value(json_object_get(o, "max_load")),
                   json_number_value(json_object_get(o, "static_load")));
        }
    }
    const json_t *tr = json_object_get(ride, "travel");
    if (tr != NULL) {
        const char *key;
        const json_t *o;
        json_object_foreach((json_t *)tr, key, o)
        {
            printf("travel %-18s RMS %.5g m, min %.6g m, max %.6g m\n", key,
                   json_number_value(json_object_get(o, "rms")), json_number_value(json_object_get(o, "min")),
                   json_number_value(json_object_get(o, "max")));
        }
    }
}
