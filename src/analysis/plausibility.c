/* plausibility.c: warnings for valid but implausible input (unit slips); see plausibility.h.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dampspec/modes.h>
#include <dampspec/plausibility.h>

#define PI 3.14159265358979323846

static void add(ds_warnings *out, const char *code, const char *param, double value, const char *fmt, double a,
                double b, double c)
{
    if (out->n >= DS_WARNINGS_MAX) {
        return;
    }
    ds_warning *w = &out->w[out->n++];
    snprintf(w->code, sizeof w->code, "%s", code);
    snprintf(w->param, sizeof w->param, "%s", param);
    w->value = value;
    snprintf(w->msg, sizeof w->msg, fmt, a, b, c);
}

static int is_body_label(const char *label)
{
    /* With a damper stiff enough to lock the wheel to the body, the two ride on the tyre together: that
     * mode is then the body's. */
    return strcmp(label, "body") == 0 || strcmp(label, "bounce") == 0 || strcmp(label, "body_and_wheel_on_tyre") == 0 ||
           strcmp(label, "bounce_on_tyres") == 0;
}

/* Natural frequencies and the body damping ratio of the car linearised at v = 0. */
static void check_modes(const ds_modes *modes, ds_warnings *out)
{
    static const char units[] = "check the units: dampspec takes masses in kg and spring and tyre rates in N/m "
                                "(not N/mm)";
    int body_real = 0;
    for (size_t i = 0; i < modes->n; i++) {
        const ds_mode *m = &modes->mode[i];
        if (!m->oscillatory) {
            /* An over-damped body: no oscillatory body mode, two real poles instead. */
            if (!body_real && (strcmp(m->label, "body_real") == 0 || strcmp(m->label, "bounce_real") == 0)) {
                body_real = 1;
                char fmt[256];
                snprintf(fmt, sizeof fmt, "%s: the body is over-damped at v = 0 (a real pole at %%.4g rad/s), "
                         "unlike a road car: %s, damping in N s/m", m->label, units);
                add(out, "body_over_damped", m->label, m->omega_n, fmt, m->omega_n, 0.0, 0.0);
            }
            continue;
        }
        if (is_body_label(m->label)) {
            if (m->f_n < DS_PLAUSIBLE_BODY_FN_MIN_HZ || m->f_n > DS_PLAUSIBLE_BODY_FN_MAX_HZ) {
                char fmt[256];
                snprintf(fmt, sizeof fmt, "%s natural frequency %%.4g Hz is outside the %%g-%%g Hz of a road car: %s",
                         m->label, units);
                add(out, "body_f_n", m->label, m->f_n, fmt, m->f_n, DS_PLAUSIBLE_BODY_FN_MIN_HZ,
                    DS_PLAUSIBLE_BODY_FN_MAX_HZ);
            }
            if (m->zeta < DS_PLAUSIBLE_BODY_ZETA_MIN) {
                char fmt[256];
                snprintf(fmt, sizeof fmt, "%s damping ratio %%.3g at v = 0 is below %%g: is the damping given in "
                         "N s/mm? dampspec takes N s/m", m->label);
                add(out, "body_zeta", m->label, m->zeta, fmt, m->zeta, DS_PLAUSIBLE_BODY_ZETA_MIN, 0.0);
            }
        } else if (ds_modes_is_wheel_label(m->label)) {
            if (m->f_n < DS_PLAUSIBLE_WHEEL_FN_MIN_HZ || m->f_n > DS_PLAUSIBLE_WHEEL_FN_MAX_HZ) {
                char fmt[256];
                snprintf(fmt, sizeof fmt, "%s natural frequency %%.4g Hz is outside the %%g-%%g Hz of a road car's "
                         "wheel: %s", m->label, units);
                add(out, "wheel_f_n", m->label, m->f_n, fmt, m->f_n, DS_PLAUSIBLE_WHEEL_FN_MIN_HZ,
                    DS_PLAUSIBLE_WHEEL_FN_MAX_HZ);
            }
        }
    }
}

static void check_knee(double knee, const char *side, size_t mount, size_t n_mounts, ds_warnings *out)
{
    if (!isfinite(knee)) {
        return; /* no knee on this side */
    }
    char param[64];
    if (n_mounts > 1) {
        snprintf(param, sizeof param, "mount %zu %s knee", mount, side);
    } else {
        snprintf(param, sizeof param, "%s knee", side);
    }
    char fmt[256];
    if (knee > DS_PLAUSIBLE_KNEE_MAX) {
        snprintf(fmt, sizeof fmt, "%s at %%g m/s is above %%g m/s: is it given in mm/s? dampspec takes m/s", param);
        add(out, "knee", param, knee, fmt, knee, DS_PLAUSIBLE_KNEE_MAX, 0.0);
    } else if (knee < DS_PLAUSIBLE_KNEE_MIN) {
        snprintf(fmt, sizeof fmt, "%s at %%g m/s is below %%g m/s (1 mm/s): the curve is high-speed almost "
                 "everywhere; dampspec takes m/s", param);
        add(out, "knee", param, knee, fmt, knee, DS_PLAUSIBLE_KNEE_MIN, 0.0);
    }
}

double ds_plausibility_sweep_amplitude(const ds_road *road)
{
    if (road == NULL || road->kind != DS_ROAD_SWEEP) {
        return NAN;
    }
    if (road->amplitude_law == DS_AMPLITUDE_VELOCITY) {
        return road->velocity / (2.0 * PI * road->f0_hz); /* largest at the lowest frequency */
    }
    return road->amplitude;
}

static void check_road(const ds_road *road, ds_warnings *out)
{
    if (road->kind == DS_ROAD_STEP && fabs(road->amplitude) > DS_PLAUSIBLE_STEP_MAX) {
        add(out, "step", "step", road->amplitude,
            "a step of %g m is larger than the %g m a road car's suspension meets: check the unit (m)",
            road->amplitude, DS_PLAUSIBLE_STEP_MAX, 0.0);
    }
    if (road->kind == DS_ROAD_SWEEP) {
        const double a = ds_plausibility_sweep_amplitude(road);
        if (a > DS_PLAUSIBLE_ROAD_AMPLITUDE_MAX) {
            if (road->amplitude_law == DS_AMPLITUDE_VELOCITY) {
                add(out, "sweep_amplitude", "sweep", a,
                    "the sweep asks for a road amplitude of %.3g m at %g Hz (constant velocity %g m/s), more than "
                    "the 0.1 m of a plausible road: start it higher or sweep at constant amplitude",
                    a, road->f0_hz, road->velocity);
            } else {
                add(out, "sweep_amplitude", "sweep", a,
                    "the sweep's road amplitude %.3g m is more than the %g m of a plausible road", a,
                    DS_PLAUSIBLE_ROAD_AMPLITUDE_MAX, 0.0);
            }
        }
    }
}

ds_status ds_plausibility_check(const ds_model *model, const ds_damper dampers[], size_t n_dampers,
                                const ds_road *road, ds_warnings *out, ds_error *err)
{
    if (model == NULL || dampers == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, NULL, NAN, "plausibility: NULL argument");
    }
    if (n_dampers != model->n_mounts) {
        return ds_error_set(err, DS_EBADLEN, "dampers", (double)n_dampers, "plausibility: %zu dampers for %zu mounts",
                            n_dampers, model->n_mounts);
    }
    ds_modes modes;
    const ds_status st = ds_modes_compute(model, dampers, n_dampers, &modes, err);
    if (st != DS_OK) {
        return st;
    }
    ds_warnings w = {0};
    check_modes(&modes, &w);
    for (size_t j = 0; j < n_dampers; j++) {
        if (dampers[j].kind == DS_DAMPER_KNEE) {
            check_knee(dampers[j].rebound.knee, "rebound", j, n_dampers, &w);
            check_knee(dampers[j].compression.knee, "compression", j, n_dampers, &w);
        }
    }
    if (road != NULL) {
        check_road(road, &w);
    }
    *out = w;
    return DS_OK;
}
