/* model_excite.c: what a built model offers beyond its matrices: the sign of each wheel's road input
 * (in phase, anti-phase), the named excitations (bounce, pitch, roll, warp, one wheel), the body at a
 * chosen point, and the damper mounts by name or group (front, rear, left, right).
 * SPDX-License-Identifier: MIT */
#include <dampspec/model.h>
#include <dampspec/road.h>

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

double ds_model_wheel_sign(const ds_model *model, size_t w, int anti_phase)
{
    assert(w < DS_MAX_WHEELS);
    return model->sign[w] * (anti_phase ? model->anti_sign[w] : 1.0);
}

/* Which axle (0 front, 1 rear, -1 none) and side (0 left, 1 right, -1 none) wheel w of the model is on. */
static void wheel_place(const ds_model *model, size_t w, int *axle, int *side)
{
    *axle = -1;
    *side = -1;
    switch (model->kind) {
    case DS_MODEL_HALF_ROLL:
        *side = (int)w;
        break;
    case DS_MODEL_HALF_PITCH:
        *axle = (int)w;
        break;
    case DS_MODEL_FULL:
        *axle = (int)(w / 2);
        *side = (int)(w % 2);
        break;
    default:
        break;
    }
}

/* The road as driven: every wheel in phase, the rear axle delayed by the wheelbase / speed. */
static void road_delays(const ds_model *model, double delay[DS_MAX_WHEELS])
{
    const ds_vehicle *v = &model->vehicle;
    for (size_t w = 0; w < DS_MAX_WHEELS; w++) {
        delay[w] = 0.0;
    }
    if (model->kind == DS_MODEL_HALF_PITCH) {
        delay[1] = (v->a_1 + v->a_2) / v->speed;
    } else if (model->kind == DS_MODEL_FULL) {
        delay[2] = delay[3] = (v->a + v->b) / v->speed;
    }
}

ds_status ds_model_excite(ds_model *model, ds_excitation e, size_t wheel, ds_error *err)
{
    double sign[DS_MAX_WHEELS], delay[DS_MAX_WHEELS];
    road_delays(model, delay);
    int has_axles = model->kind == DS_MODEL_HALF_PITCH || model->kind == DS_MODEL_FULL;
    int has_sides = model->kind == DS_MODEL_HALF_ROLL || model->kind == DS_MODEL_FULL;
    for (size_t w = 0; w < DS_MAX_WHEELS; w++) {
        int axle, side;
        wheel_place(model, w, &axle, &side);
        sign[w] = 1.0;
        switch (e) {
        case DS_EXCITE_ROAD:
        case DS_EXCITE_PITCH:
            break;
        case DS_EXCITE_BOUNCE:
            delay[w] = 0.0;
            break;
        case DS_EXCITE_ROLL:
            sign[w] = side == 1 ? -1.0 : 1.0;
            delay[w] = 0.0;
            break;
        case DS_EXCITE_WARP:
            sign[w] = (side == 1) != (axle == 1) ? -1.0 : 1.0;
            delay[w] = 0.0;
            break;
        case DS_EXCITE_WHEEL:
            sign[w] = w == wheel ? 1.0 : 0.0;
            delay[w] = 0.0;
            break;
        default:
            return ds_error_set(err, DS_EINVAL, "excitation", (double)e, "unknown excitation %d", (int)e);
        }
    }
    if ((e == DS_EXCITE_PITCH && !has_axles) || (e == DS_EXCITE_ROLL && !has_sides) ||
        (e == DS_EXCITE_WARP && !(has_axles && has_sides)) || (e == DS_EXCITE_WHEEL && wheel >= model->n_wheels)) {
        static const char *const names[] = {"road", "bounce", "pitch", "roll", "warp", "wheel"};
        return ds_error_set(err, DS_EINVAL, "excitation", (double)e, "excitation %s does not apply to the %s model",
                            names[e], ds_model_kind_name(model->kind));
    }
    for (size_t w = 0; w < DS_MAX_WHEELS; w++) {
        model->sign[w] = sign[w];
        model->delay[w] = delay[w];
    }
    return DS_OK;
}

const char *ds_excitation_name(const ds_model *model, ds_excitation e, size_t wheel)
{
    static const char *const names[] = {"road", "bounce", "pitch", "roll", "warp"};
    if ((size_t)e < sizeof names / sizeof names[0]) {
        return names[e];
    }
    if (e == DS_EXCITE_WHEEL && model != NULL && wheel < model->n_wheels) {
        return model->wheel[wheel];
    }
    return "";
}

ds_status ds_model_excite_road(ds_model *model, const ds_road *road, ds_error *err)
{
    if (road == NULL || road->excitation == (int)DS_EXCITE_ROAD) {
        return DS_OK;
    }
    return ds_model_excite(model, (ds_excitation)road->excitation, road->excite_wheel, err);
}

ds_status ds_model_build_for_road(ds_model *model, const ds_vehicle *v, const ds_road *road, ds_error *err)
{
    ds_status st = ds_model_build(model, v, err);
    if (st != DS_OK) {
        return st;
    }
    return ds_model_excite_road(model, road, err);
}

ds_status ds_model_excitation_parse(const ds_model *model, const char *text, ds_excitation *e, size_t *wheel,
                                    ds_error *err)
{
    static const char *const names[] = {"road", "bounce", "pitch", "roll", "warp"};
    for (size_t k = 0; text != NULL && k < sizeof names / sizeof names[0]; k++) {
        if (strcmp(text, names[k]) == 0) {
            ds_model probe = *model;
            ds_status st = ds_model_excite(&probe, (ds_excitation)k, 0, err);
            if (st != DS_OK) {
                return st;
            }
            *e = (ds_excitation)k;
            *wheel = 0;
            return DS_OK;
        }
    }
    for (size_t w = 0; text != NULL && w < model->n_wheels; w++) {
        if (model->wheel[w][0] != '\0' && strcmp(text, model->wheel[w]) == 0) {
            *e = DS_EXCITE_WHEEL;
            *wheel = w;
            return DS_OK;
        }
    }
    char list[128] = "road bounce";
    if (model->kind == DS_MODEL_HALF_PITCH || model->kind == DS_MODEL_FULL) {
        strcat(list, " pitch");
    }
    if (model->kind == DS_MODEL_HALF_ROLL || model->kind == DS_MODEL_FULL) {
        strcat(list, " roll");
    }
    if (model->kind == DS_MODEL_FULL) {
        strcat(list, " warp");
    }
    for (size_t w = 0; w < model->n_wheels; w++) {
        if (model->wheel[w][0] != '\0') {
            strcat(list, " ");
            strcat(list, model->wheel[w]);
        }
    }
    return ds_error_set(err, DS_EINVAL, "excitation", NAN, "excitation '%s' is not one of the %s model's: %s",
                        text != NULL ? text : "(null)", ds_model_kind_name(model->kind), list);
}

void ds_model_point(const ds_model *model, double x_p, double y_p, double r[DS_MAX_DOF])
{
    for (size_t i = 0; i < DS_MAX_DOF; i++) {
        r[i] = 0.0;
    }
    r[0] = 1.0;
    switch (model->kind) {
    case DS_MODEL_HALF_ROLL:
        r[1] = y_p; /* left point x + b_1 phi */
        break;
    case DS_MODEL_HALF_PITCH:
        r[1] = -x_p; /* front point x - a_1 theta */
        break;
    case DS_MODEL_FULL:
        r[1] = -x_p;
        r[2] = y_p;
        break;
    default:
        break;
    }
}

/* The mount groups: name and the mounts (bit j for mount j) per model. */
typedef struct mount_group {
    const char *name;
    unsigned bits;
} mount_group;

static size_t groups_of(const ds_model *model, mount_group out[12])
{
    size_t n = 0;
    for (size_t j = 0; j < model->n_mounts; j++) {
        if (model->mount[j] != NULL && model->mount[j][0] != '\0') {
            out[n].name = model->mount[j];
            out[n++].bits = 1u << j;
        }
    }
    if (model->kind == DS_MODEL_FULL) {
        out[n++] = (mount_group){"front", 0x3u};
        out[n++] = (mount_group){"rear", 0xCu};
        out[n++] = (mount_group){"left", 0x5u};
        out[n++] = (mount_group){"right", 0xAu};
    }
    out[n].name = "all";
    out[n++].bits = (1u << model->n_mounts) - 1u;
    return n;
}

size_t ds_model_mount_select(const ds_model *model, const char *name, int sel[DS_MAX_MOUNTS])
{
    mount_group g[12];
    size_t ng = groups_of(model, g);
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        sel[j] = 0;
    }
    for (size_t k = 0; name != NULL && k < ng; k++) {
        if (strcmp(name, g[k].name) == 0) {
            size_t count = 0;
            for (size_t j = 0; j < model->n_mounts; j++) {
                sel[j] = (g[k].bits >> j) & 1u;
                count += (size_t)sel[j];
            }
            return count;
        }
    }
    return 0;
}

size_t ds_model_mount_names(const ds_model *model, char *buf, size_t len)
{
    mount_group g[12];
    size_t ng = groups_of(model, g);
    size_t used = 0;
    if (len > 0) {
        buf[0] = '\0';
    }
    for (size_t k = 0; k < ng; k++) {
        int w = snprintf(len > used ? buf + used : NULL, len > used ? len - used : 0, "%s%s", k ? " " : "",
                         g[k].name);
        used += w > 0 ? (size_t)w : 0;
    }
    return used;
}
