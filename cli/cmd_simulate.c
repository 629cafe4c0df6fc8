/* cmd_simulate.c: `dampspec simulate`: time simulation of the car on a step, a sine sweep or a CSV
 * profile (issue 2). A step reports MATLAB-stepinfo metrics for every body coordinate and wheel plus
 * damper extremes; a sweep or profile reports min / max / RMS of every channel and the share of time
 * spent in each region of the damper curve. --csv writes every channel.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/csv.h>
#include <dampspec/damper_spec.h>
#include <dampspec/json.h>
#include <dampspec/json_doc.h>

#include <dampspec/json_stream.h>
#include <dampspec/stream.h>

#include "args.h"
#include "commands.h"
#include "limits_output.h"
#include "options.h"
#include "ride_output.h"

static void usage(FILE *out)
{
    fprintf(out, "usage: dampspec simulate [MODEL] [DAMPER] INPUT [--duration S] [--rate HZ] [--csv FILE] [--json]\n\n"
                 "Simulates the car from rest, exactly between the damper curve's breakpoints (docs/simulation.md).\n"
                 "A step prints stepinfo metrics (final, peak, overshoot %%, rise 10-90 %%, settling 2 %%) for\n"
                 "body and wheel, peak acceleration and jerk, RMS acceleration, and the extremes of travel,\n"
                 "damper velocity and force. A sweep or profile prints min / max / RMS of every channel and\n"
                 "the share of samples in each damper region (ls/hs x rebound/compression).\n\n");
    cli_help_common(out, 1);
}

static void cell(double x, int width)
{
    if (isfinite(x)) {
        printf(" %*.6g", width, x);
    } else {
        printf(" %*s", width, "-");
    }
}

static void print_metrics(const cli_common *c, const ds_step_metrics *m)
{
    const int w = 14;
    printf("%-32s", "metric");
    for (size_t i = 0; i < m->n_bodies; i++) {
        printf(" %*s", w, m->body[i].name ? m->body[i].name : "?");
    }
    /* u is each column's unit: m for translations, rad for the roll or pitch angle. */
    printf("\n%-32s", "unit u");
    for (size_t i = 0; i < m->n_bodies; i++) {
        printf(" %*s", w, (i < c->model.dof && c->model.angular[i]) ? "rad" : "m");
    }
    printf("\n");
    static const char *const labels[] = {"final [u]",
                                         "peak [u]",
                                         "peak time [s]",
                                         "overshoot [%]",
                                         "undershoot [%]",
                                         "rise time 10-90 % [s]",
                                         "settling time 2 % [s]",
                                         "peak acceleration [u/s^2]",
                                         "peak acceleration time [s]",
                                         "peak jerk [u/s^3]",
                                         "RMS acceleration [u/s^2]"};
    for (size_t r = 0; r < sizeof labels / sizeof labels[0]; r++) {
        printf("%-32s", labels[r]);
        for (size_t i = 0; i < m->n_bodies; i++) {
            const ds_step_body *b = &m->body[i];
            const double x[] = {b->info.final,         b->info.peak,           b->info.peak_time,
                                b->info.overshoot_pct, b->info.undershoot_pct, b->info.rise_time,
                                b->info.settling_time, b->peak_acceleration,   b->peak_acceleration_time,
                                b->peak_jerk,          b->rms_acceleration};
            cell(x[r], w);
        }
        printf("\n");
    }
    printf("\n%-10s %14s %14s %16s %16s %14s %14s\n", "mount", "travel min", "travel max", "damper v min",
           "damper v max", "force min", "force max");
    printf("%-10s %14s %14s %16s %16s %14s %14s\n", "", "[m]", "[m]", "[m/s]", "[m/s]", "[N]", "[N]");
    for (size_t j = 0; j < m->n_mounts; j++) {
        const ds_step_mount *d = &m->mount[j];
        printf("%-10s", (d->name && d->name[0]) ? d->name : "damper");
        cell(d->travel_min, 14);
        cell(d->travel_max, 14);
        cell(d->velocity_min, 16);
        cell(d->velocity_max, 16);
        cell(d->force_min, 14);
        cell(d->force_max, 14);
        printf("\n");
    }
}

/* The sweep / profile summary table, read back from its JSON tree (one source of truth). */
static void print_summary(const json_t *summary)
{
    printf("%-30s %10s %14s %14s %14s\n", "channel", "unit", "min", "max", "RMS");
    const char *key;
    json_t *o;
    json_object_foreach((json_t *)summary, key, o)
    {
        const json_t *unit = json_object_get(o, "unit");
        if (unit == NULL) {
            continue;
        }
        printf("%-30s %10s", key, json_string_value(unit));
        static const char *const fields[] = {"min", "max", "rms"};
        for (size_t k = 0; k < 3; k++) {
            const json_t *v = json_object_get(o, fields[k]);
            cell(json_is_number(v) ? json_number_value(v) : NAN, 14);
        }
        printf("\n");
    }
    printf("\n%-30s %14s %14s %14s %14s\n", "share of samples in region", "ls_rebound", "hs_rebound", "ls_compression",
           "hs_compression");
    json_object_foreach((json_t *)summary, key, o)
    {
        if (json_object_get(o, "unit") != NULL) {
            continue;
        }
        printf("%-30s", key);
        for (size_t r = 0; r < DS_REGION_COUNT; r++) {
            const json_t *v = json_object_get(o, ds_region_name((ds_region)r));
            cell(json_is_number(v) ? json_number_value(v) : NAN, 14);
        }
        printf("\n");
    }
}

/* Samples per period of the fastest mode below which the recorded peaks and times are sample values,
 * not the response's: with 10, a peak falling midway between samples is read at cos(pi/10) = 95 % of
 * itself and its time is off by up to half a sample, 1/20 of the period. */
#define SAMPLES_PER_PERIOD_MIN 10.0

/* A warning on stderr when --rate is below SAMPLES_PER_PERIOD_MIN x the highest natural frequency of
   the linearised car (the run is still exact at its samples: only what lies between them is lost). */
static void warn_coarse_rate(const cli_common *c, const ds_damper dampers[])
{
    ds_modes modes;
    ds_error err;
    ds_error_clear(&err);
    if (ds_modes_compute(&c->model, dampers, c->model.n_mounts, &modes, &err) != DS_OK || modes.n == 0) {
        return;
    }
    size_t fast = 0;
    for (size_t k = 1; k < modes.n; k++) {
        if (modes.mode[k].f_n > modes.mode[fast].f_n) {
            fast = k;
        }
    }
    const double f = modes.mode[fast].f_n;
    if (!(c->sim.rate < SAMPLES_PER_PERIOD_MIN * f)) {
        return;
    }
    char label[64];
    snprintf(label, sizeof label, "%s", modes.mode[fast].label ? modes.mode[fast].label : "fastest");
    for (char *p = label; *p; p++) {
        *p = *p == '_' ? '-' : *p;
    }
    fprintf(stderr,
            "dampspec: warning: --rate %g Hz samples the %.3g Hz %s mode too coarsely; peaks and times are sample "
            "values (use --rate >= %.3g Hz)\n",
            c->sim.rate, f, label, ceil(SAMPLES_PER_PERIOD_MIN * f));
}

static int write_channels(const char *path, const ds_channels *ch)
{
    ds_error err;
    ds_error_clear(&err);
    if (ds_csv_write_channels(path, ch, &err) != DS_OK) {
        ds_error_prefix(&err, "--csv");
        return cli_error(&err, 1);
    }
    return 0;
}

/* The ETOOBIG / EINVAL exit status and --duration --rate context of a failed run. */
static int run_failed(const cli_common *c, ds_error *err)
{
    if (err->code == DS_ETOOBIG) {
        char pre[96];
        snprintf(pre, sizeof pre, "--duration %g --rate %g", c->sim.duration, c->sim.rate);
        ds_error_prefix(err, pre);
    }
    return cli_error(err, (err->code == DS_EINVAL || err->code == DS_ETOOBIG) ? 2 : 1);
}

/* A sweep or profile run whose channels are not written: its summary accumulated while it runs
 * (ds_sim_run_observed + ds_stream), the same numbers the stored channels give. */
static int simulate_streamed(const cli_common *c, const ds_damper dampers[])
{
    ds_error err;
    ds_error_clear(&err);
    ds_sim *sim = ds_sim_alloc(&c->model, dampers, c->model.n_mounts, &c->road, &c->sim, &err);
    if (sim == NULL) {
        return run_failed(c, &err);
    }
    ds_stream *st = ds_stream_alloc(sim, &c->model, dampers, c->model.n_mounts, &c->road, &c->sim, NULL, &err);
    int rc = 0;
    if (st == NULL || ds_stream_run(st, sim, &err) != DS_OK) {
        rc = run_failed(c, &err);
    }
    json_t *root = rc == 0 ? ds_json_simulate_stream_doc(&c->model, &c->damper, &c->road, &c->sim, st) : NULL;
    if (rc == 0 && root == NULL) {
        fprintf(stderr, "dampspec: error: out of memory building the response\n");
        rc = 1;
    }
    if (rc == 0) {
        if (c->json) {
            rc = cli_print_json(root);
        } else {
            cli_print_run_header(c, ds_stream_samples(st));
            printf("\n");
            print_summary(json_object_get(root, "summary"));
        }
    }
    json_decref(root);
    ds_stream_free(st);
    ds_sim_free(sim);
    return rc;
}

int cmd_simulate(int argc, char **argv)
{
    cli_command_begin("simulate", NULL, 0, NULL);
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
        rc = cli_take_common_or_fail(&c, "simulate", argc, argv, &i);
    }
    if (rc == 0) {
        rc = cli_common_finish(&c);
    }
    if (rc == 0 && !c.road_given) {
        fprintf(stderr, "dampspec: error: simulate needs an INPUT: --step A (m) | --sweep F0:F1:T (Hz, Hz, s) "
                        "with --amplitude A or --velocity V | --profile FILE | --road iso8608:CLASS | --bump H,L | "
                        "--pothole D,L\n");
        rc = 2;
    }
    if (rc == 0 && c.road.kind == DS_ROAD_STEP && !(c.sim.duration * c.sim.rate >= 1.0)) {
        /* Step metrics interpolate between samples: they need the sample at 0 and at least one more. */
        fprintf(stderr,
                "dampspec: error: --duration %g s at --rate %g Hz records 1 sample: a step needs "
                "duration x rate >= 1 (at least 2 samples)\n",
                c.sim.duration, c.sim.rate);
        rc = 2;
    }
    if (rc != 0) {
        cli_common_free(&c);
        return rc;
    }

    ds_damper dampers[DS_MAX_MOUNTS];
    cli_mount_dampers(&c, dampers);
    warn_coarse_rate(&c, dampers);
    ds_error err;
    ds_error_clear(&err);
    if (c.road.kind != DS_ROAD_STEP && c.csv_path == NULL && !cli_ride_applies(&c)) {
        /* Only the summary is asked for: stream it, store nothing (issue 15). The ride block (a random road,
           a bump, a pothole, the car's limits) weights the whole record, so those runs keep it. */
        rc = simulate_streamed(&c, dampers);
        cli_common_free(&c);
        return rc;
    }
    ds_channels *ch = NULL;
    if (ds_simulate(&c.model, dampers, c.model.n_mounts, &c.road, &c.sim, &ch, &err) != DS_OK) {
        if (err.code == DS_ETOOBIG) {
            char pre[96];
            snprintf(pre, sizeof pre, "--duration %g --rate %g", c.sim.duration, c.sim.rate);
            ds_error_prefix(&err, pre);
        }
        cli_common_free(&c);
        return cli_error(&err, (err.code == DS_EINVAL || err.code == DS_ETOOBIG) ? 2 : 1);
    }

    ds_step_metrics metrics;
    int is_step = c.road.kind == DS_ROAD_STEP;
    if (is_step && ds_step_metrics_compute(&c.model, ch, c.road.amplitude, &metrics, &err) != DS_OK) {
        rc = cli_error(&err, err.code == DS_EINVAL ? 2 : 1);
    }
    json_t *root = rc == 0 ? ds_json_simulate_doc(&c.model, &c.damper, &c.road, &c.sim, ch, is_step ? &metrics : NULL)
                           : NULL;
    if (rc == 0 && root == NULL) {
        fprintf(stderr, "dampspec: error: out of memory building the response\n");
        rc = 1;
    }
    cli_add_mount_dampers_json(&c, root);
    json_t *ride = NULL;
    if (rc == 0 && cli_ride_applies(&c)) {
        ride = cli_ride_json(&c, dampers, ch, &err);
        if (ride == NULL) {
            rc = cli_error(&err, 1);
        } else {
            json_object_set_new(root, "ride", ride);
        }
    }
    if (rc == 0) {
        cli_limits_add_json(&c, ch, root);
    }
    /* The JSON text before the CSV, so running out of memory making it leaves no CSV behind. */
    char *json_text = NULL;
    if (rc == 0 && c.json) {
        json_text = ds_json_dumps(root, 2);
    }
    if (rc == 0 && ((c.json && json_text == NULL) || cli_json_out_of_memory())) {
        fprintf(stderr, "dampspec: error: out of memory writing the results\n");
        rc = 1;
    }
    /* The CSV first: if it cannot be written, nothing is printed as if the run had succeeded. */
    if (rc == 0 && c.csv_path != NULL) {
        rc = write_channels(c.csv_path, ch);
    }
    if (rc == 0) {
        if (c.json) {
            printf("%s\n", json_text);
        } else {
            cli_print_run_header(&c, ch->n);
            printf("\n");
            if (is_step) {
                print_metrics(&c, &metrics);
            } else {
                print_summary(json_object_get(root, "summary"));
            }
            cli_ride_print(ride);
            cli_limits_print(root);
            if (c.csv_path != NULL) {
                printf("\nwrote %zu channels x %zu samples to %s\n", ch->n_ch, ch->n, c.csv_path);
            }
        }
    }
    free(json_text);
    json_decref(root);
    ds_channels_free(ch);
    cli_common_free(&c);
    return rc;
}
