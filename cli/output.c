/* output.c: what several dampspec subcommands print or write the same way (cli/args.h, "output"):
 * the load case as JSON and as words, the run's header line, a number that reads back exactly, one
 * JSON document on stdout and a text file written atomically, each with the same messages everywhere.
 * SPDX-License-Identifier: MIT */
#include "args.h"
#include <dampspec/number_text.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

void cli_format_number(char *buf, size_t len, double x, const char *non_finite)
{
    if (!isfinite(x)) {
        snprintf(buf, len, "%s", non_finite);
        return;
    }
    ds_number_format(buf, len, x); /* 15 significant digits when they read back exactly, else 17 */
}

json_t *cli_input_json(const ds_model *model, const ds_road *r, const ds_sim_options *sim, size_t samples)
{
    return ds_json_input(model, r, sim, samples);
}

void cli_print_input(const ds_road *r)
{
    if (r->kind == DS_ROAD_STEP) {
        printf("step %.6g m", r->amplitude);
        if (r->ramp > 0.0) {
            printf(" ramped over %.6g s", r->ramp);
        }
    } else if (r->kind == DS_ROAD_SWEEP) {
        printf("%s sweep %.6g -> %.6g Hz over %.6g s, ", r->law == DS_SWEEP_LOG ? "log" : "linear", r->f0_hz, r->f1_hz,
               r->sweep_time);
        if (r->amplitude_law == DS_AMPLITUDE_VELOCITY) {
            printf("constant velocity %.6g m/s", r->velocity);
        } else {
            printf("constant amplitude %.6g m", r->amplitude);
        }
    } else if (r->kind == DS_ROAD_RANDOM && r->lines != NULL) {
        printf("random road Gd(0.1) %.6g m^3, w %.6g, %.6g-%.6g cycles/m at %.6g m/s (seed %lu, %zu lines)",
               r->lines->gd0, r->lines->waviness, r->lines->n_lo, r->lines->n_hi, r->lines->speed, r->lines->seed,
               r->lines->n);
    } else if (r->kind == DS_ROAD_BUMP) {
        printf("(1 - cos) bump %.6g m high, %.6g m long at %.6g m/s", r->amplitude, r->length, r->speed);
    } else if (r->kind == DS_ROAD_POTHOLE) {
        printf("pothole %.6g m deep, %.6g m long at %.6g m/s", r->amplitude, r->length, r->speed);
    } else {
        printf("profile of %zu points", r->n);
    }
}

void cli_print_run_header(const cli_common *c, size_t samples)
{
    char text[1200];
    cli_dampers_text(c, text, sizeof text);
    printf("model %s, %s\n", ds_model_kind_name(c->model.kind), text);
    printf("input ");
    cli_print_input(&c->road);
    if (c->excitation_given) {
        printf(", excitation %s", c->pending.excitation);
    }
    if (c->model.n_wheels > 1) {
        printf(c->road.anti_phase ? ", wheels in anti-phase" : ", wheels in phase");
    }
    printf("; %.6g s recorded at %.6g Hz (%zu samples)\n", c->sim.duration, c->sim.rate, samples);
}

int cli_print_json(const json_t *root)
{
    char *text = root != NULL ? ds_json_dumps(root, 2) : NULL;
    if (text == NULL || cli_json_out_of_memory()) {
        free(text);
        fprintf(stderr, "dampspec: error: out of memory writing JSON\n");
        return 1;
    }
    printf("%s\n", text);
    free(text);
    return 0;
}

int cli_write_text(const char *path, char *text)
{
    if (text == NULL || cli_json_out_of_memory()) {
        free(text);
        fprintf(stderr, "dampspec: error: out of memory writing %s\n", path);
        return 1;
    }
    int rc = cli_write_file(path, text);
    free(text);
    return rc;
}

json_t *cli_modes_array(const ds_model *model, const ds_modes *modes)
{
    json_t *obj = ds_json_modes(model, modes);
    if (obj == NULL) {
        return NULL;
    }
    json_t *arr = json_object_get(obj, "modes");
    if (arr != NULL) {
        json_incref(arr);
    }
    json_decref(obj);
    return arr;
}

void cli_fill_dampers(const ds_damper *d, ds_damper out[DS_MAX_MOUNTS])
{
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        out[j] = *d;
    }
}

void cli_display_numbers(const char *text, char *out, size_t len)
{
    if (len == 0) {
        return;
    }
    size_t used = 0;
    out[0] = '\0';
    for (const char *p = text; *p != '\0' && used + 1 < len;) {
        /* A number starts at a digit (or a sign or point before one) that does not continue a word. */
        const int starts = (isdigit((unsigned char)p[0]) ||
                            ((p[0] == '-' || p[0] == '+' || p[0] == '.') && isdigit((unsigned char)p[1]))) &&
                           (p == text || !isalnum((unsigned char)p[-1]));
        char *end = NULL;
        double x = starts ? strtod(p, &end) : 0.0;
        int w;
        if (starts && end != NULL && end > p) {
            w = snprintf(out + used, len - used, "%.10g", x);
            p = end;
        } else {
            w = snprintf(out + used, len - used, "%c", *p);
            p++;
        }
        used += w > 0 ? (size_t)w : 0;
        if (used >= len) {
            used = len - 1;
        }
    }
}
