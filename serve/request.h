/* request.h: a JSON request of `dampspec serve` read into the library's values (vehicle, model, damper,
 * road, simulation options, frequency grid). The keys are the CLI's flag names without "--" ("ms",
 * "rebound", "step", "fmin"), so a request means what the same flags mean on the command line, and every
 * value goes through the library's own constructors and checks (ds_vehicle_check, ds_damper_spec_parse,
 * ds_road_step, ...). A refused request fills a ds_error whose param names the field.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_SERVE_REQUEST_H
#define DAMPSPEC_SERVE_REQUEST_H

#include <stddef.h>

#include <jansson.h>

#include <dampspec/dampspec.h>
#include <dampspec/equiv.h>

/* Limits of one request (the CLI's rules, plus sizes a shared server must bound). */
#define SERVE_MAX_BODY (1024u * 1024u)  /* request body [bytes] */
#define SERVE_MAX_SAMPLES 1000000u      /* recorded samples of one run (about 120 MB of channels) */
#define SERVE_MAX_POINTS 10000u         /* frequencies of one response */
#define SERVE_TABLE_NAME_MAX 32         /* uploaded dyno table name, with the NUL */

/* Which groups of keys an endpoint takes. */
enum {
    SERVE_KEYS_CAR = 1,     /* model, vehicle parameters, cs / rebound / compression / damper-table, mount-damper */
    SERVE_KEYS_INPUT = 2,   /* step ramp sweep sweep-law amplitude velocity phase duration rate substeps input-order */
    SERVE_KEYS_GRID = 4,    /* freq | fmin fmax points, phase */
    SERVE_KEYS_CURVE = 8,   /* vmax, points: the F-v curve */
    SERVE_KEYS_CHANNELS = 16, /* channels: names of recorded channels */
    SERVE_KEYS_LAW = 32,      /* velocity | amplitude (a sweep's road law, for the quasi-linear response), phase */
    SERVE_KEYS_SWEEP = 64     /* bands, estimator, nfft: the sweep analysis (dampspec sweep) */
};

typedef struct serve_request {
    ds_vehicle vehicle;
    ds_model model;
    ds_damper damper;          /* the base curve (default linear 2113.62 N s/m) */
    ds_damper dampers[DS_MAX_MOUNTS]; /* per mount: the base, then "mount-damper": ["MOUNT=SPEC", ...] in
                                         order (a later one wins on a mount both name), as the CLI's flag */
    int any_mount_given;       /* 1 when a mount-damper was given */
    int road_given;
    ds_road road;
    ds_sim_options sim;
    int duration_given;        /* 1 if "duration" was given */
    ds_bands bands;            /* SERVE_KEYS_SWEEP: sectors (default the thesis's 0:1,1:3,3:8,8:15) */
    ds_spectral_options spectral; /* SERVE_KEYS_SWEEP: estimator (default sweep) and nfft */
    int anti_phase;            /* "phase": "anti" */
    double *freq;              /* frequency grid [Hz], malloc'd */
    size_t n_freq;
    double vmax;               /* F-v curve: |v| range [m/s] (default 1) */
    size_t curve_points;       /* F-v curve points (default 201) */
    ds_road_law law;           /* SERVE_KEYS_LAW: the road law (default constant velocity 0.3 m/s) */
    const char *channels[DS_MAX_CHANNELS]; /* borrowed from the JSON tree */
    size_t n_channels;
} serve_request;

/* Read root (a JSON object) taking the key groups in `keys`; tables_dir is the folder of uploaded dyno
 * tables ("damper-table": NAME reads tables_dir/NAME.csv). Unknown keys, wrong types and bad values are
 * DS_EINVAL with err->param the key. On success free with serve_request_free. */
ds_status serve_request_read(const json_t *root, unsigned keys, const char *tables_dir, serve_request *r,
                             ds_error *err);
void serve_request_free(serve_request *r);

/* 1 if name is a valid uploaded-table name: 1..31 of [a-z0-9_-], starting with a letter or digit. */
int serve_table_name_ok(const char *name);

#endif
