/* limits.h: the car's optional limits: static equilibrium under gravity (tyre loads, spring loads and
 * deflections), tyre lift-off and bump / rebound stops (enabled through ds_sim_options), and the contact
 * and stop events a simulation located. Coordinates stay measured from static equilibrium: a tyre's total
 * load is its static load plus the recorded tyre force variation.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_LIMITS_H
#define DAMPSPEC_LIMITS_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_GRAVITY 9.80665 /* standard gravity [m/s^2] */

/* Static equilibrium of a model under gravity DS_GRAVITY. Half-roll: the body's weight splits over the
 * left and right springs as b_2 : b_1; half-pitch: front and rear as a_2 : a_1; full car (four tyres, one
 * more than statics needs): the elastic equilibrium K q0 = -g M e, each tyre carrying k_t times its
 * compression. */
typedef struct ds_static_state {
    double tyre_load[DS_MAX_WHEELS];        /* [N], 0 for quarter1 (no tyre) */
    double tyre_deflection[DS_MAX_WHEELS];  /* [m] compression at rest, 0 for quarter1 */
    double spring_load[DS_MAX_MOUNTS];      /* [N] */
    double spring_deflection[DS_MAX_MOUNTS];/* [m] compression at rest */
} ds_static_state;

DS_API void ds_model_static_state(const ds_model *model, ds_static_state *out);

/* An instant where a tyre or a stop switched, located exactly as a damper knee (sim.c). */
typedef enum ds_limit_event_kind {
    DS_EVENT_LIFT_OFF,      /* tyre total load reached zero: the wheel leaves the road */
    DS_EVENT_TOUCH_DOWN,    /* the wheel meets the road again */
    DS_EVENT_STOP_ENGAGE,   /* travel passed the stop's gap */
    DS_EVENT_STOP_RELEASE   /* travel came back inside the gap */
} ds_limit_event_kind;

typedef struct ds_limit_event {
    double t;                 /* [s] */
    ds_limit_event_kind kind;
    size_t index;             /* wheel (lift-off, touch-down) or mount (stops) */
    int rebound;              /* stops: 0 bump stop, 1 rebound stop */
    double x, xdot;           /* at the instant: tyre events the wheel's coordinate [m] and rate [m/s]; stop
                                 events the mount's travel [m] and its rate [m/s] */
    double y, ydot;           /* tyre events: the wheel's road height [m] and rate [m/s]; stop events 0 */
} ds_limit_event;

#ifdef __cplusplus
}
#endif
#endif
