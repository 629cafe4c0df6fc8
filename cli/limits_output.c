/* limits_output.c: the car's limits in `dampspec simulate`: with gravity the total tyre load per wheel
 * (static load plus the recorded variation), with --lift-off the flight phases located by the simulator,
 * with stops their contacts, time engaged and peak force; over the whole record, as JSON and as text.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/json.h>
#include <dampspec/limits.h>
#include <dampspec/ride.h>

#include "limits_output.h"

static const char *wheel_key(const ds_model *m, size_t w)
{
    return m->wheel[w][0] ? m->wheel[w] : "tyre";
}

static const char *mount_key(const ds_model *m, size_t j)
{
    return m->mount[j][0] ? m->mount[j] : "damper";
}

static const double *named(const ds_channels *ch, const char *prefix, const char *name)
{
    char buf[64];
    if (prefix[0]) {
        snprintf(buf, sizeof buf, "%s_%s", prefix, name);
    } else {
        snprintf(buf, sizeof buf, "%s", name);
    }
    return ds_channels_get(ch, buf);
}

static json_t *tyre_load_json(const ds_model *m, const ds_channels *ch)
{
    ds_static_state ss;
    ds_model_static_state(m, &ss);
    json_t *o = json_object();
    for (size_t w = 0; w < m->n_wheels; w++) {
        const double *f = named(ch, m->wheel[w], "tyre_force");
        if (f == NULL || ch->n == 0) {
            continue;
        }
        double lo = INFINITY, hi = -INFINITY, s2 = 0.0;
        for (size_t i = 0; i < ch->n; i++) {
            double load = ss.tyre_load[w] + f[i];
            lo = fmin(lo, load);
            hi = fmax(hi, load);
            s2 += load * load;
        }
        json_object_set_new(o, wheel_key(m, w),
                            json_pack("{s:o,s:o,s:o,s:o}", "static", ds_json_number(ss.tyre_load[w]), "min",
                                      ds_json_number(lo), "max", ds_json_number(hi), "rms",
                                      ds_json_number(sqrt(s2 / (double)ch->n))));
    }
    return o;
}

static json_t *lift_off_json(const ds_model *m, const ds_channels *ch, double t_end)
{
    ds_limit_summary ls;
    ds_ride_limit_summary(ch->events, ch->n_events, 0.0, t_end, &ls);
    json_t *phases = json_array();
    for (size_t e = 0; e < ch->n_events; e++) {
        const ds_limit_event *ev = &ch->events[e];
        if (ev->kind != DS_EVENT_LIFT_OFF) {
            continue;
        }
        double end = NAN; /* null: still in flight at the end of the record */
        for (size_t k = e + 1; k < ch->n_events; k++) {
            if (ch->events[k].kind == DS_EVENT_TOUCH_DOWN && ch->events[k].index == ev->index) {
                end = ch->events[k].t;
                break;
            }
        }
        json_array_append_new(phases, json_pack("{s:s,s:o,s:o}", "wheel", wheel_key(m, ev->index), "start",
                                                ds_json_number(ev->t), "end", ds_json_number(end)));
    }
    return json_pack("{s:I,s:o,s:o,s:o}", "count", (json_int_t)ls.total_lift_offs, "time",
                     ds_json_number(ls.total_flight_time), "share", ds_json_number(ls.max_flight_share), "phases",
                     phases);
}

static json_t *stops_json(const ds_model *m, const ds_sim_options *o, const ds_channels *ch, double t_end)
{
    ds_limit_summary ls;
    ds_ride_limit_summary(ch->events, ch->n_events, 0.0, t_end, &ls);
    json_t *mounts = json_object();
    double peak_all[2] = {0.0, 0.0};
    for (size_t j = 0; j < m->n_mounts; j++) {
        const double *x = named(ch, m->mount[j], "travel");
        json_t *mo = json_object();
        for (int r = 0; r < 2; r++) {
            double k = r ? o->rebound_k : o->bump_k, gap = r ? o->rebound_gap : o->bump_gap;
            if (!(k > 0.0)) {
                continue;
            }
            /* Stop force at the recorded samples: k times the travel past the gap. */
            double peak = 0.0;
            for (size_t i = 0; x != NULL && i < ch->n; i++) {
                double past = r ? x[i] - gap : -gap - x[i];
                peak = fmax(peak, k * past);
            }
            peak_all[r] = fmax(peak_all[r], peak);
            json_object_set_new(mo, r ? "rebound" : "bump",
                                json_pack("{s:o,s:o,s:I,s:o,s:o}", "gap", ds_json_number(gap), "rate",
                                          ds_json_number(k), "contacts", (json_int_t)ls.stop_contacts[j][r],
                                          "time", ds_json_number(ls.stop_time[j][r]), "peak_force",
                                          ds_json_number(peak)));
        }
        json_object_set_new(mounts, mount_key(m, j), mo);
    }
    json_t *peak = json_object();
    if (o->bump_k > 0.0) {
        json_object_set_new(peak, "bump", ds_json_number(peak_all[0]));
    }
    if (o->rebound_k > 0.0) {
        json_object_set_new(peak, "rebound", ds_json_number(peak_all[1]));
    }
    return json_pack("{s:I,s:o,s:o,s:o}", "contacts", (json_int_t)ls.total_contacts, "time",
                     ds_json_number(ls.total_stop_time), "peak_force", peak, "mounts", mounts);
}

int cli_limits_add_json(const cli_common *c, const ds_channels *ch, json_t *root)
{
    if (!c->sim.gravity || root == NULL || ch == NULL || ch->n == 0) {
        return 0;
    }
    const ds_model *m = &c->model;
    const double t_end = (double)(ch->n - 1) / ch->rate;
    if (m->has_tyre) {
        json_object_set_new(root, "tyre_load", tyre_load_json(m, ch));
    }
    if (c->sim.lift_off) {
        json_object_set_new(root, "lift_off", lift_off_json(m, ch, t_end));
    }
    if (c->sim.bump_k > 0.0 || c->sim.rebound_k > 0.0) {
        json_object_set_new(root, "stops", stops_json(m, &c->sim, ch, t_end));
    }
    return 0;
}

void cli_limits_print(const json_t *root)
{
    const json_t *tl = json_object_get(root, "tyre_load");
    if (tl != NULL) {
        const char *key;
        const json_t *o;
        printf("\ntotal tyre load (static + variation, whole record)\n");
        json_object_foreach((json_t *)tl, key, o)
        {
            printf("  %-8s static %10.6g N  min %10.6g N  max %10.6g N  rms %10.6g N\n", key,
                   json_number_value(json_object_get(o, "static")), json_number_value(json_object_get(o, "min")),
                   json_number_value(json_object_get(o, "max")), json_number_value(json_object_get(o, "rms")));
        }
    }
    const json_t *lo = json_object_get(root, "lift_off");
    if (lo != NULL) {
        printf("lift-off: %lld phase(s), %.6g s in flight in all\n",
               (long long)json_integer_value(json_object_get(lo, "count")),
               json_number_value(json_object_get(lo, "time")));
        size_t i;
        const json_t *ph;
        json_array_foreach(json_object_get(lo, "phases"), i, ph)
        {
            const json_t *end = json_object_get(ph, "end");
            printf("  %-8s leaves the road at %.9g s, lands %s%.9g%s\n", json_string_value(json_object_get(ph, "wheel")),
                   json_number_value(json_object_get(ph, "start")), json_is_number(end) ? "at " : "",
                   json_is_number(end) ? json_number_value(end) : NAN,
                   json_is_number(end) ? " s" : " (not before the end of the record)");
        }
    }
    const json_t *st = json_object_get(root, "stops");
    if (st != NULL) {
        printf("stops: %lld contact(s), %.6g s engaged in all\n",
               (long long)json_integer_value(json_object_get(st, "contacts")),
               json_number_value(json_object_get(st, "time")));
        const char *mk;
        const json_t *mo;
        json_object_foreach(json_object_get(st, "mounts"), mk, mo)
        {
            const char *sk;
            const json_t *so;
            json_object_foreach((json_t *)mo, sk, so)
            {
                printf("  %-8s %-7s gap %.4g m: %lld contact(s), %.6g s, peak force %.6g N\n", mk, sk,
                       json_number_value(json_object_get(so, "gap")),
                       (long long)json_integer_value(json_object_get(so, "contacts")),
                       json_number_value(json_object_get(so, "time")),
                       json_number_value(json_object_get(so, "peak_force")));
            }
        }
    }
}
