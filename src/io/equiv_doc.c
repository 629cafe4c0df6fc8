/* equiv_doc.c: the equivalent-damping level parser and the JSON parts of `modes --equivalent` and
 * `frf --quasi-linear` (equiv_doc.h), for the CLI and `dampspec serve` alike.
 * SPDX-License-Identifier: MIT */
#include <dampspec/equiv_doc.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/json.h>

/* A whole item of text as a finite number > 0. */
static int positive(const char *p, double *x)
{
    char *end = NULL;
    if (*p == '\0' || strchr(" \t", *p) != NULL) {
        return 0;
    }
    *x = strtod(p, &end);
    return end != p && *end == '\0' && isfinite(*x) && *x > 0.0;
}

ds_status ds_equiv_level_parse(const char *param, const char *text, ds_equiv_kind *kind, double *level, ds_error *err)
{
    if (param == NULL || text == NULL || kind == NULL || level == NULL) {
        return ds_error_set(err, DS_EINVAL, param, NAN, "equivalent level: NULL argument");
    }
    const char *colon = strchr(text, ':');
    char word[16];
    size_t len = colon ? (size_t)(colon - text) : strlen(text);
    if (len < sizeof word) {
        memcpy(word, text, len);
        word[len] = '\0';
    } else {
        word[0] = '\0';
    }
    ds_equiv_kind k;
    double x = NAN;
    if (ds_equiv_kind_parse(word, &k, NULL) != DS_OK || colon == NULL || !positive(colon + 1, &x)) {
        return ds_error_set(err, DS_EINVAL, param, NAN,
                            "%s = %.60s: must be harmonic:V (velocity amplitude V > 0 m/s) or gaussian:SIGMA "
                            "(RMS velocity SIGMA > 0 m/s), e.g. harmonic:0.3",
                            param, text);
    }
    *kind = k;
    *level = x;
    return DS_OK;
}

int ds_json_modes_equivalent(json_t *root, const ds_model *model, ds_equiv_kind kind, double level,
                             const double c_eq[], const ds_modes *at_zero, const ds_modes *modes)
{
    json_t *eq = json_object();
    json_t *list = json_object_get(root, "modes");
    int ok = eq != NULL && json_object_set_new(eq, "kind", json_string(ds_equiv_kind_name(kind))) == 0 &&
             json_object_set_new(eq, "level", ds_json_number(level)) == 0 &&
             json_object_set_new(eq, "c_eq", ds_json_array(c_eq, model->n_mounts)) == 0 &&
             json_object_set_new(eq, "slope_at_zero", ds_json_array(at_zero->c_mount, model->n_mounts)) == 0;
    ok = ok && json_object_set_new(root, "equivalent", eq) == 0;
    if (!ok) {
        return -1;
    }
    for (size_t i = 0; i < modes->n; i++) {
        const ds_mode *m0 = ds_modes_find(at_zero, modes->mode[i].label);
        if (json_object_set_new(json_array_get(list, i), "zeta_at_zero", ds_json_number(m0 != NULL ? m0->zeta : NAN)) !=
            0) {
            return -1;
        }
    }
    return 0;
}

int ds_json_frf_quasilinear(json_t *root, const ds_model *model, const ds_road_law *law, const double v_amp[],
                            const double c_eq[], size_t n)
{
    const int vel = law->law == DS_AMPLITUDE_VELOCITY;
    json_t *q = json_object();
    if (q == NULL || json_object_set_new(q, "law", json_string(vel ? "velocity" : "amplitude")) != 0 ||
        json_object_set_new(q, vel ? "velocity" : "amplitude", ds_json_number(law->amplitude)) != 0 ||
        json_object_set_new(root, "quasi_linear", q) != 0) {
        return -1;
    }
    const size_t nm = model->n_mounts;
    for (size_t k = 0; k < 2; k++) {
        const double *src = k == 0 ? v_amp : c_eq;
        json_t *val;
        if (nm == 1) {
            val = ds_json_array(src, n);
        } else {
            /* Half and full cars: one array per mount, keyed by the mount's name as travel is. */
            val = json_object();
            double *tmp = malloc((n > 0 ? n : 1) * sizeof *tmp);
            if (tmp == NULL) {
                json_decref(val);
                return -1;
            }
            for (size_t j = 0; j < nm && val != NULL; j++) {
                for (size_t i = 0; i < n; i++) {
                    tmp[i] = src[i * nm + j];
                }
                if (json_object_set_new(val, model->mount[j], ds_json_array(tmp, n)) != 0) {
                    json_decref(val);
                    val = NULL;
                }
            }
            free(tmp);
        }
        if (val == NULL || json_object_set_new(root, k == 0 ? "damper_velocity_amplitude" : "c_eq", val) != 0) {
            return -1;
        }
    }
    return 0;
}
