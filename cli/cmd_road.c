/* cmd_road.c: `dampspec road`: writes a road input (random road, bump, pothole, step, sweep or profile) as
 * time,height samples, to a CSV that --profile reads back or as JSON, so a road can be checked or reused.
 * SPDX-License-Identifier: MIT */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/csv.h>
#include <dampspec/json.h>

#include "args.h"
#include "commands.h"
#include "options.h"

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec road INPUT [--speed V] [--duration S | --length L] [--seed N] [--rate HZ]\n"
                 "                    (--csv FILE | --json) [--model half-roll --tracks ...]\n\n"
                 "Writes the road height of any INPUT at every sample i / rate, 0 <= t <= duration: a CSV with\n"
                 "columns time,height (s, m) that --profile reads back, or JSON {\"time\", \"height\"}. A half-roll car\n"
                 "with two different tracks writes time,left,right (JSON \"left\", \"right\").\n\n");
    cli_help_common(out, 1);
}

int cmd_road(int argc, char **argv)
{
    cli_command_begin("road", NULL, 0, NULL);
    cli_common c;
    cli_common_init(&c);
    int rc = 0;
    for (int i = 1; i < argc && rc == 0;) {
        const char *arg = argv[i];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            usage(stdout);
            cli_common_free(&c);
            return 0;
        }
        rc = cli_take_common_or_fail(&c, "road", argc, argv, &i);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc == 0 && !c.road_given) {
        fprintf(stderr, "dampspec: error: road needs an INPUT: --road iso8608:CLASS | --bump H,L | --pothole D,L | "
                        "--step A | --sweep F0:F1:T ... | --profile FILE\n");
        rc = 2;
    }
    if (rc == 0) {
        rc = cli_json_or_csv(&c);
    }
    if (rc == 0 && c.csv_path == NULL && !c.json) {
        fprintf(stderr, "dampspec: error: road needs --csv FILE or --json (where to write the road)\n");
        rc = 2;
    }
    if (rc != 0) {
        cli_common_free(&c);
        return rc;
    }
    size_t n = (size_t)(c.sim.duration * c.sim.rate + 1e-9) + 1;
    if (n > 20000000) {
        fprintf(stderr, "dampspec: error: --duration %g s at --rate %g Hz is %zu samples: more than 2e7\n",
                c.sim.duration, c.sim.rate, n);
        cli_common_free(&c);
        return 2;
    }
    int two = c.model.kind == DS_MODEL_HALF_ROLL && c.road.kind == DS_ROAD_RANDOM && c.road_lines != NULL &&
              c.road_lines->tracks != DS_TRACKS_IDENTICAL;
    double *t = malloc(n * sizeof *t), *y0 = malloc(n * sizeof *y0), *y1 = two ? malloc(n * sizeof *y1) : NULL;
    if (t == NULL || y0 == NULL || (two && y1 == NULL)) {
        free(t);
        free(y0);
        free(y1);
        cli_common_free(&c);
        fprintf(stderr, "dampspec: error: out of memory for %zu road samples\n", n);
        return 1;
    }
    double sign = c.road.anti_phase ? -1.0 : 1.0;
    for (size_t k = 0; k < n; k++) {
        t[k] = (double)k / c.sim.rate;
        ds_road_jet j;
        ds_road_eval_track(&c.road, 0, t[k], 0, &j);
        y0[k] = j.y;
        if (two) {
            ds_road_eval_track(&c.road, 1, t[k], 0, &j);
            y1[k] = sign * j.y;
        }
    }
    if (c.csv_path != NULL) {
        const char *h1[] = {"time", "height"};
        const char *h2[] = {"time", "left", "right"};
        const double *cols[] = {t, y0, y1};
        ds_error err;
        ds_error_clear(&err);
        if (ds_csv_write_table(c.csv_path, two ? h2 : h1, two ? 3 : 2, cols, n, &err) != DS_OK) {
            ds_error_prefix(&err, "--csv");
            rc = cli_error(&err, 1);
        }
    }
    if (rc == 0 && c.json) {
        json_t *root = json_object();
        json_object_set_new(root, "input", cli_input_json(NULL, &c.road, &c.sim, n));
        json_t *jt = json_array(), *j0 = json_array(), *j1 = two ? json_array() : NULL;
        for (size_t k = 0; k < n; k++) {
            json_array_append_new(jt, ds_json_number(t[k]));
            json_array_append_new(j0, ds_json_number(y0[k]));
            if (two) {
                json_array_append_new(j1, ds_json_number(y1[k]));
            }
        }
        json_object_set_new(root, "time", jt);
        json_object_set_new(root, two ? "left" : "height", j0);
        if (two) {
            json_object_set_new(root, "right", j1);
        }
        rc = cli_print_json(root);
        json_decref(root);
    } else if (rc == 0) {
        printf("wrote %zu road samples (%g s at %g Hz) to %s\n", n, c.sim.duration, c.sim.rate, c.csv_path);
    }
    free(t);
    free(y0);
    free(y1);
    cli_common_free(&c);
    return rc;
}
