/* fuzz_grammars.c: libFuzzer harness of the library's small text grammars, the first byte choosing
 * which: DoE factors (NAME=LOW:HIGH, per model kind), metrics and responses (CHANNEL.KEY[@LO:HI], on a
 * step and on a sweep), bands (LO:HI,...), vary ranges (NAME=FROM:TO[:POINTS]), and the model, spectral
 * method, match method and equivalent-damping names.
 * SPDX-License-Identifier: MIT */
#include <dampspec/dampspec.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) {
        return 0;
    }
    const unsigned which = data[0];
    char *s = fuzz_string(data + 1, size - 1);
    if (s == NULL) {
        return 0;
    }
    ds_error err;
    ds_error_clear(&err);
    static const ds_model_kind kinds[] = {DS_MODEL_QUARTER1, DS_MODEL_QUARTER2, DS_MODEL_HALF_ROLL,
                                          DS_MODEL_HALF_PITCH};
    const ds_model_kind kind = kinds[(which >> 4) % 4];
    switch (which % 8) {
    case 0: {
        ds_doe_factor f;
        (void)ds_doe_factor_parse(s, kind, &f, &err);
        break;
    }
    case 1:
    case 2: {
        ds_vehicle v;
        ds_vehicle_default(&v, kind);
        ds_model model;
        ds_road road;
        if (ds_model_build(&model, &v, NULL) == DS_OK) {
            if (which % 8 == 1) {
                ds_road_step(&road, 0.05, 0.0, NULL);
            } else {
                ds_road_sweep(&road, 0.5, 15.0, 60.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.1, NULL);
            }
            ds_metric m;
            if (ds_metric_parse(s, &model, &road, &m, &err) == DS_OK) {
                char buf[256];
                ds_metric_describe(&m, buf, sizeof buf);
            }
        }
        break;
    }
    case 3: {
        ds_bands b;
        (void)ds_bandrms_parse(s, &b, &err);
        break;
    }
    case 4: {
        ds_vary_spec spec;
        memset(&spec, 0, sizeof spec);
        if (ds_vary_parse(s, &spec, &err) == DS_OK && spec.points > 0) {
            (void)ds_vary_value(&spec, spec.points - 1);
        }
        break;
    }
    case 5: {
        ds_model_kind k;
        (void)ds_model_kind_parse(s, &k, &err);
        break;
    }
    case 6: {
        ds_spectral_method m;
        (void)ds_spectral_method_parse(s, &m, &err);
        ds_match_method mm;
        (void)ds_match_method_parse(s, &mm, &err);
        break;
    }
    default: {
        ds_equiv_kind e;
        (void)ds_equiv_kind_parse(s, &e, &err);
        break;
    }
    }
    free(s);
    return 0;
}
