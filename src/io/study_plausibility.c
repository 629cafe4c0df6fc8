/* study_plausibility.c: the plausibility warnings of a whole study (every damper, every load case),
 * shared by `dampspec run` (stderr) and the report (its warnings section and results.json).
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <string.h>

#include <dampspec/plausibility.h>
#include <dampspec/study.h>

/* Append w to out with param = subject, unless the same warning (code and value) is there already. */
static void merge(ds_warnings *out, const ds_warning *w, const char *subject)
{
    for (size_t k = 0; k < out->n; k++) {
        if (strcmp(out->w[k].code, w->code) == 0 && out->w[k].value == w->value) {
            return;
        }
    }
    if (out->n < DS_WARNINGS_MAX) {
        ds_warning *x = &out->w[out->n++];
        *x = *w;
        snprintf(x->param, sizeof x->param, "%s", subject);
    }
}

ds_status ds_study_plausibility(const ds_study *study, ds_warnings *out, ds_error *err)
{
    if (study == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, NULL, 0.0, "study plausibility: NULL argument");
    }
    ds_model model;
    ds_status st = ds_model_build(&model, &study->vehicle, err);
    if (st != DS_OK) {
        return st;
    }
    ds_warnings all = {0};
    char subject[sizeof all.w[0].param];
    ds_damper dampers[DS_MAX_MOUNTS];
    for (size_t i = 0; i < study->n_dampers; i++) {
        for (size_t j = 0; j < model.n_mounts; j++) {
            dampers[j] = study->dampers[i].damper;
        }
        ds_warnings w;
        st = ds_plausibility_check(&model, dampers, model.n_mounts, NULL, &w, err);
        if (st != DS_OK) {
            return st;
        }
        snprintf(subject, sizeof subject, "damper %s", study->dampers[i].name);
        for (size_t k = 0; k < w.n; k++) {
            merge(&all, &w.w[k], subject);
        }
    }
    /* The roads alone: judged with the first damper (their checks do not depend on it). */
    for (size_t i = 0; i < study->n_cases && study->n_dampers > 0; i++) {
        for (size_t j = 0; j < model.n_mounts; j++) {
            dampers[j] = study->dampers[0].damper;
        }
        ds_warnings w;
        st = ds_plausibility_check(&model, dampers, model.n_mounts, &study->cases[i].road, &w, err);
        if (st != DS_OK) {
            return st;
        }
        snprintf(subject, sizeof subject, "load case %s", study->cases[i].name);
        for (size_t k = 0; k < w.n; k++) {
            if (strcmp(w.w[k].code, "step") == 0 || strcmp(w.w[k].code, "sweep_amplitude") == 0) {
                merge(&all, &w.w[k], subject);
            }
        }
    }
    *out = all;
    return DS_OK;
}
