/* json_stream.c: JSON of a streamed simulation (json_stream.h), key for key the stored-channel summary
 * of json.c and the simulate document of json_doc.c.
 * SPDX-License-Identifier: MIT */
#include <dampspec/json_stream.h>

#include <math.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

#include "json_impl.h"

json_t *ds_json_stream_summary(const ds_stream *st)
{
    if (st == NULL) {
        return NULL;
    }
    int ok = 1;
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    for (size_t c = 0; ok && c < ds_stream_channel_count(st); c++) {
        const char *name = ds_stream_channel_name(st, c);
        if (name == NULL || strcmp(name, "time") == 0) {
            continue;
        }
        json_t *o = ds_jput(root, name, json_object(), &ok);
        if (o == NULL) {
            break;
        }
        const size_t len = strlen(name), k = strlen("damper_region");
        if (len >= k && strcmp(name + len - k, "damper_region") == 0) {
            for (size_t r = 0; r < DS_REGION_COUNT; r++) {
                ds_jput(o, ds_region_name((ds_region)r), ds_json_number(ds_stream_region_share(st, c, (ds_region)r)),
                        &ok);
            }
            continue;
        }
        ds_stream_stats s;
        ds_stream_channel(st, c, &s, NULL);
        const char *unit = ds_stream_channel_unit(st, c);
        ds_jput(o, "unit", json_string(unit ? unit : ""), &ok);
        ds_jput(o, "min", ds_json_number(s.min), &ok);
        ds_jput(o, "max", ds_json_number(s.max), &ok);
        ds_jput(o, "rms", ds_json_number(s.rms), &ok);
    }
    return ds_jfinish(root, ok);
}

json_t *ds_json_simulate_stream_doc(const ds_model *model, const ds_damper *damper, const ds_road *road,
                                    const ds_sim_options *sim, const ds_stream *st)
{
    int ok = 1;
    json_t *root = json_object();
    if (root == NULL) {
        return NULL;
    }
    char spec[256];
    ds_damper_spec_format(damper, spec, sizeof spec);
    ds_jput(root, "model", json_string(ds_model_kind_name(model->kind)), &ok);
    ds_jput(root, "damper", json_string(spec), &ok);
    ds_jput(root, "input", ds_json_input(model, road, sim, ds_stream_samples(st)), &ok);
    ds_jput(root, "summary", ds_json_stream_summary(st), &ok);
    return ds_jfinish(root, ok);
}
