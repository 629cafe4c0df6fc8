/* test_stream.c: the streaming path against the stored one. The observer sees exactly the samples
 * ds_sim_run stores; the stream's extremes, RMS, means, region shares, band time RMS and band region
 * occupancy equal the same quantities computed from the stored channels (the stored-channel summary's
 * definitions written out here, ds_bandrms_time, ds_bandrms_regions) to the last bit, for a knee curve on a
 * sweep (quarter2, half-roll anti-phase); step metrics from kept channels equal ds_step_metrics_compute;
 * an observer can stop a run; errors name their parameter.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dampspec/dampspec.h>
#include <dampspec/stream.h>

#include "ds_check.h"

/* Same samples, same summation order: identical doubles. */
#define SAME 0.0

static const ds_damper_side REB = {.ls = 3000.0, .hs = 1200.0, .knee = 0.1};
static const ds_damper_side COMP = {.ls = 1500.0, .hs = 600.0, .knee = 0.1};

static void setup_run(ds_model_kind kind, int anti, ds_model *m, ds_damper d[2], ds_road *road, ds_sim_options *opt)
{
    ds_vehicle veh;
    ds_vehicle_default(&veh, kind);
    assert_int_equal(ds_model_build(m, &veh, NULL), DS_OK);
    assert_int_equal(ds_damper_knee(&d[0], &REB, &COMP, NULL), DS_OK);
    d[1] = d[0];
    assert_int_equal(ds_road_sweep(road, 0.3, 17.0, 23.7, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.27, NULL), DS_OK);
    road->anti_phase = anti;
    ds_sim_options_default(opt);
    opt->duration = 26.3;
    opt->rate = 800.0;
}

static void streamed_summary_equals_the_stored_channels(void **state)
{
    (void)state;
    const ds_model_kind kinds[] = {DS_MODEL_QUARTER2, DS_MODEL_HALF_ROLL};
    for (size_t k = 0; k < 2; k++) {
        ds_model m;
        ds_damper d[2];
        ds_road road;
        ds_sim_options opt;
        setup_run(kinds[k], (int)k, &m, d, &road, &opt);
        ds_channels *ch = NULL;
        assert_int_equal(ds_simulate(&m, d, m.n_mounts, &road, &opt, &ch, NULL), DS_OK);
        ds_bands bands;
        ds_bandrms_default_bands(&bands);
        bands.band[0].lo_hz = 0.3; /* the sweep starts at 0.3 Hz: 0:1 becomes 0.3:1 (same samples) */
        const ds_stream_options sopt = {.bands = &bands, .keep_step = 0};
        ds_sim *sim = ds_sim_alloc(&m, d, m.n_mounts, &road, &opt, NULL);
        assert_non_null(sim);
        ds_error err;
        ds_stream *st = ds_stream_alloc(sim, &m, d, m.n_mounts, &road, &opt, &sopt, &err);
        assert_non_null(st);
        assert_int_equal(ds_stream_run(st, sim, &err), DS_OK);
        assert_int_equal(ds_stream_samples(st), ch->n);
        assert_int_equal(ds_stream_channel_count(st), ch->n_ch);
        for (size_t c = 0; c < ch->n_ch; c++) {
            assert_string_equal(ds_stream_channel_name(st, c), ch->name[c]);
            const double *x = ch->data + c * ch->n;
            if (strstr(ch->name[c], "damper_region") != NULL) {
                size_t count[DS_REGION_COUNT] = {0};
                for (size_t i = 0; i < ch->n; i++) {
                    count[(size_t)x[i]]++;
                }
                for (size_t r = 0; r < DS_REGION_COUNT; r++) {
                    ds_check_rel(ds_stream_region_share(st, c, (ds_region)r), (double)count[r] / (double)ch->n, SAME,
                                 "%s share %zu", ch->name[c], r);
                }
                /* Per band: ds_bandrms_regions on the stored damper velocity. */
                const size_t cv = ds_channels_index(ch, strcmp(ch->name[c], "damper_region") == 0
                                                           ? "damper_velocity"
                                                           : (strncmp(ch->name[c], "left", 4) == 0
                                                                  ? "left_damper_velocity"
                                                                  : "right_damper_velocity"));
                ds_band_regions br[DS_BANDS_MAX];
                assert_int_equal(ds_bandrms_regions(&road, opt.rate, ch->data + cv * ch->n, ch->n, &d[0], &bands, br,
                                                    bands.n, NULL),
                                 DS_OK);
                for (size_t b = 0; b < bands.n; b++) {
                    assert_int_equal(ds_stream_band_samples(st, b), br[b].samples);
                    for (size_t r = 0; r < DS_REGION_COUNT; r++) {
                        ds_check_rel(ds_stream_band_region_share(st, c, b, (ds_region)r), br[b].fraction[r], SAME,
                                     "%s band %zu region %zu", ch->name[c], b, r);
                    }
                }
                continue;
            }
            double lo = INFINITY, hi = -INFINITY, ss = 0.0, sum = 0.0;
            size_t ilo = 0, ihi = 0;
            for (size_t i = 0; i < ch->n; i++) {
                if (x[i] < lo) {
                    lo = x[i];
                    ilo = i;
                }
                if (x[i] > hi) {
                    hi = x[i];
                    ihi = i;
                }
                ss += x[i] * x[i];
                sum += x[i];
            }
            ds_stream_stats s;
            assert_int_equal(ds_stream_channel(st, c, &s, NULL), DS_OK);
            ds_check_rel(s.min, lo, SAME, "%s min", ch->name[c]);
            ds_check_rel(s.max, hi, SAME, "%s max", ch->name[c]);
            ds_check_rel(s.t_min, (double)ilo / opt.rate, SAME, "%s t_min", ch->name[c]);
            ds_check_rel(s.t_max, (double)ihi / opt.rate, SAME, "%s t_max", ch->name[c]);
            ds_check_rel(s.rms, sqrt(ss / (double)ch->n), SAME, "%s rms", ch->name[c]);
            ds_check_rel(s.mean, sum / (double)ch->n, SAME, "%s mean", ch->name[c]);
            double rms[DS_BANDS_MAX];
            assert_int_equal(ds_bandrms_time(&road, opt.rate, x, ch->n, &bands, rms, bands.n, NULL), DS_OK);
            for (size_t b = 0; b < bands.n; b++) {
                ds_check_rel(ds_stream_band_rms(st, c, b), rms[b], 1e-15, "%s band %zu", ch->name[c], b);
            }
        }
        ds_stream_free(st);
        ds_sim_free(sim);
        ds_channels_free(ch);
    }
}

typedef struct stopper {
    size_t stop_at, seen;
    double t_last;
} stopper;

static int stop_early(void *user, size_t i, const double row[], size_t n_ch)
{
    stopper *s = user;
    (void)n_ch;
    s->seen++;
    s->t_last = row[0];
    return i + 1 >= s->stop_at;
}

static void observer_sees_the_stored_samples_and_can_stop(void **state)
{
    (void)state;
    ds_model m;
    ds_damper d[2];
    ds_road road;
    ds_sim_options opt;
    setup_run(DS_MODEL_QUARTER2, 0, &m, d, &road, &opt);
    ds_sim *sim = ds_sim_alloc(&m, d, 1, &road, &opt, NULL);
    assert_non_null(sim);
    stopper s = {.stop_at = 1234};
    size_t done = 0;
    assert_int_equal(ds_sim_run_observed(sim, stop_early, &s, &done, NULL), DS_OK);
    assert_int_equal(done, 1234);
    assert_int_equal(s.seen, 1234);
    ds_check_rel(s.t_last, 1233.0 / opt.rate, 1e-15, "time of the last sample");
    ds_sim_free(sim);
    ds_error err;
    sim = ds_sim_alloc(&m, d, 1, &road, &opt, NULL);
    assert_int_equal(ds_sim_run_observed(sim, NULL, NULL, NULL, &err), DS_EINVAL);
    assert_string_equal(err.param, "observer");
    ds_sim_free(sim);
}

static void step_metrics_from_kept_channels_equal_the_stored_run(void **state)
{
    (void)state;
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_knee(&d, &REB, &COMP, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.0473, 0.013, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    opt.duration = 3.1;
    ds_channels *ch = NULL;
    assert_int_equal(ds_simulate(&m, &d, 1, &road, &opt, &ch, NULL), DS_OK);
    ds_step_metrics ref, got;
    assert_int_equal(ds_step_metrics_compute(&m, ch, road.amplitude, &ref, NULL), DS_OK);
    ds_sim *sim = ds_sim_alloc(&m, &d, 1, &road, &opt, NULL);
    const ds_stream_options sopt = {.bands = NULL, .keep_step = 1};
    ds_stream *st = ds_stream_alloc(sim, &m, &d, 1, &road, &opt, &sopt, NULL);
    assert_non_null(st);
    assert_int_equal(ds_stream_run(st, sim, NULL), DS_OK);
    assert_int_equal(ds_stream_step_metrics(st, &m, road.amplitude, &got, NULL), DS_OK);
    assert_int_equal(got.n_bodies, ref.n_bodies);
    for (size_t b = 0; b < ref.n_bodies; b++) {
        ds_check_rel(got.body[b].info.settling_time, ref.body[b].info.settling_time, SAME, "settling %zu", b);
        ds_check_rel(got.body[b].info.rise_time, ref.body[b].info.rise_time, SAME, "rise %zu", b);
        ds_check_rel(got.body[b].peak_acceleration, ref.body[b].peak_acceleration, SAME, "peak acc %zu", b);
    }
    ds_stream_free(st);
    ds_sim_free(sim);
    ds_channels_free(ch);
}

/* Bit for bit, or both NaN. */
static void same(double got, double want, const char *what, size_t k)
{
    if (isnan(want)) {
        if (!isnan(got)) {
            fprintf(stderr, "%s %zu: %.17g, stored NaN\n", what, k, got);
        }
        assert_true(isnan(got));
        return;
    }
    if (got != want) {
        fprintf(stderr, "%s %zu: streamed %.17g, stored %.17g\n", what, k, got, want);
    }
    assert_true(got == want);
}

/* The step metrics accumulated while the run goes (step_live: no channel stored) equal those of the
 * stored run, field by field and bit for bit, on every model (the half-pitch car's rear wheel delayed, the
 * half-roll car's anti-phase step), a ramped and an instant step, a run that ends before it settles. */
static void step_metrics_streamed_live_equal_the_stored_run(void **state)
{
    (void)state;
    static const struct {
        ds_model_kind kind;
        double amplitude, ramp, duration;
        int anti;
    } cases[] = {
        {DS_MODEL_QUARTER2, 0.0473, 0.013, 3.1, 0}, {DS_MODEL_QUARTER2, 0.05, 0.0, 0.4, 0},
        {DS_MODEL_QUARTER1, -0.03, 0.0, 2.0, 0},    {DS_MODEL_HALF_PITCH, 0.05, 0.01, 3.0, 0},
        {DS_MODEL_HALF_ROLL, 0.04, 0.0, 3.0, 1},    {DS_MODEL_HALF_ROLL, 0.04, 0.0, 3.0, 0},
        {DS_MODEL_FULL, 0.05, 0.005, 2.5, 0},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        ds_vehicle veh;
        ds_vehicle_default(&veh, cases[k].kind);
        ds_model m;
        assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
        ds_damper d[DS_MAX_MOUNTS];
        for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
            assert_int_equal(ds_damper_knee(&d[j], &REB, &COMP, NULL), DS_OK);
        }
        ds_road road;
        assert_int_equal(ds_road_step(&road, cases[k].amplitude, cases[k].ramp, NULL), DS_OK);
        road.anti_phase = cases[k].anti;
        ds_sim_options opt;
        ds_sim_options_default(&opt);
        opt.duration = cases[k].duration;
        ds_channels *ch = NULL;
        assert_int_equal(ds_simulate(&m, d, m.n_mounts, &road, &opt, &ch, NULL), DS_OK);
        ds_step_metrics ref, got;
        assert_int_equal(ds_step_metrics_compute(&m, ch, road.amplitude, &ref, NULL), DS_OK);
        ds_sim *sim = ds_sim_alloc(&m, d, m.n_mounts, &road, &opt, NULL);
        assert_non_null(sim);
        const ds_stream_options sopt = {.bands = NULL, .keep_step = 0, .step_live = 1};
        ds_error err;
        ds_error_clear(&err);
        ds_stream *st = ds_stream_alloc(sim, &m, d, m.n_mounts, &road, &opt, &sopt, &err);
        if (st == NULL) {
            fprintf(stderr, "case %zu: %s\n", k, err.msg);
        }
        assert_non_null(st);
        assert_int_equal(ds_stream_run(st, sim, NULL), DS_OK);
        assert_int_equal(ds_stream_step_metrics(st, &m, road.amplitude, &got, &err), DS_OK);
        assert_int_equal(got.n_bodies, ref.n_bodies);
        assert_int_equal(got.n_mounts, ref.n_mounts);
        int unsettled = 0;
        for (size_t b = 0; b < ref.n_bodies; b++) {
            const ds_step_body *g = &got.body[b], *r = &ref.body[b];
            assert_string_equal(g->name, r->name);
            same(g->info.final, r->info.final, "final", b);
            same(g->info.peak, r->info.peak, "peak", b);
            same(g->info.peak_time, r->info.peak_time, "peak_time", b);
            same(g->info.overshoot_pct, r->info.overshoot_pct, "overshoot", b);
            same(g->info.undershoot_pct, r->info.undershoot_pct, "undershoot", b);
            same(g->info.rise_time, r->info.rise_time, "rise", b);
            same(g->info.settling_time, r->info.settling_time, "settling", b);
            assert_int_equal(g->info.settled, r->info.settled);
            unsettled |= !r->info.settled && r->info.final != 0.0;
            same(g->peak_acceleration, r->peak_acceleration, "peak_acceleration", b);
            same(g->peak_acceleration_time, r->peak_acceleration_time, "peak_acceleration_time", b);
            same(g->peak_jerk, r->peak_jerk, "peak_jerk", b);
            same(g->rms_acceleration, r->rms_acceleration, "rms_acceleration", b);
        }
        if (k == 1) {
            assert_true(unsettled); /* the 0.4 s run ends before the body settles */
        }
        for (size_t j = 0; j < ref.n_mounts; j++) {
            const ds_step_mount *g = &got.mount[j], *r = &ref.mount[j];
            assert_string_equal(g->name, r->name);
            same(g->travel_min, r->travel_min, "travel_min", j);
            same(g->travel_max, r->travel_max, "travel_max", j);
            same(g->velocity_min, r->velocity_min, "velocity_min", j);
            same(g->velocity_max, r->velocity_max, "velocity_max", j);
            same(g->force_min, r->force_min, "force_min", j);
            same(g->force_max, r->force_max, "force_max", j);
        }
        ds_stream_free(st);
        ds_sim_free(sim);
        ds_channels_free(ch);
    }
}

/* ds_metrics_evaluate_streamed gives ds_metrics_evaluate's numbers bit for bit: every step metric of the
 * catalogue on a step; time RMS in the default bands and record statistics on a sweep (its own ring-out);
 * the swept-sine metrics are not streamable. */
static void streamed_metrics_equal_the_stored_run(void **state)
{
    (void)state;
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    ds_damper d[2];
    for (int j = 0; j < 2; j++) {
        assert_int_equal(ds_damper_knee(&d[j], &REB, &COMP, NULL), DS_OK);
    }
    ds_road roads[2];
    assert_int_equal(ds_road_step(&roads[0], 0.05, 0.01, NULL), DS_OK);
    assert_int_equal(ds_road_sweep(&roads[1], 0.5, 15.0, 20.0, DS_SWEEP_LOG, DS_AMPLITUDE_VELOCITY, 0.15, NULL), DS_OK);
    for (int k = 0; k < 2; k++) {
        ds_sim_options opt;
        ds_sim_options_default(&opt);
        opt.duration = k == 0 ? 3.0 : DS_METRICS_DURATION_AUTO;
        static ds_metric all[DS_METRICS_MAX];
        ds_metric ms[64];
        size_t n = 0;
        const size_t total = ds_metrics_all(&m, &roads[k], all, DS_METRICS_MAX);
        for (size_t i = 0; i < total && i < DS_METRICS_MAX && n < 60; i++) {
            if (ds_metrics_streamable(&all[i], 1) && (k == 0 || all[i].lo_hz < 1.0 || all[i].lo_hz >= 3.0)) {
                ms[n++] = all[i];
            }
        }
        if (k == 1) {
            /* keep one band layout: 0-1, 3-8, 8-15 Hz (disjoint) and the record statistics */
            static const char *const rec[] = {"body_acceleration.rms", "wheel_displacement.max_abs",
                                              "damper_velocity.rms"};
            for (int r = 0; r < 3; r++) {
                assert_int_equal(ds_metric_parse(rec[r], &m, &roads[k], &ms[n++], NULL), DS_OK);
            }
        }
        assert_true(n > 10);
        assert_true(ds_metrics_streamable(ms, n));
        double want[64], got[64];
        ds_error e1;
        ds_error_clear(&e1);
        ds_status s1 = ds_metrics_evaluate(&m, d, m.n_mounts, &roads[k], &opt, ms, n, want, &e1);
        if (s1 != DS_OK) {
            fprintf(stderr, "stored, case %d: %s\n", k, e1.msg);
        }
        assert_int_equal(s1, DS_OK);
        s1 = ds_metrics_evaluate_streamed(&m, d, m.n_mounts, &roads[k], &opt, ms, n, got, &e1);
        if (s1 != DS_OK) {
            fprintf(stderr, "streamed, case %d: %s\n", k, e1.msg);
        }
        assert_int_equal(s1, DS_OK);
        for (size_t i = 0; i < n; i++) {
            same(got[i], want[i], ms[i].name, i);
        }
    }
    ds_metric spec;
    assert_int_equal(ds_metric_parse("body_acceleration.spectral_rms@1:3", &m, &roads[1], &spec, NULL), DS_OK);
    assert_false(ds_metrics_streamable(&spec, 1));
    double v;
    ds_error err;
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    assert_int_equal(ds_metrics_evaluate_streamed(&m, d, m.n_mounts, &roads[1], &opt, &spec, 1, &v, &err), DS_EINVAL);
}

static void bad_streams_name_their_parameter(void **state)
{
    (void)state;
    ds_vehicle veh;
    ds_vehicle_default(&veh, DS_MODEL_QUARTER2);
    ds_model m;
    assert_int_equal(ds_model_build(&m, &veh, NULL), DS_OK);
    ds_damper d;
    assert_int_equal(ds_damper_linear(&d, 2113.62, NULL), DS_OK);
    ds_road road;
    assert_int_equal(ds_road_step(&road, 0.05, 0.0, NULL), DS_OK);
    ds_sim_options opt;
    ds_sim_options_default(&opt);
    ds_sim *sim = ds_sim_alloc(&m, &d, 1, &road, &opt, NULL);
    ds_bands bands;
    ds_bandrms_default_bands(&bands);
    const ds_stream_options sopt = {.bands = &bands, .keep_step = 0};
    ds_error err;
    assert_null(ds_stream_alloc(sim, &m, &d, 1, &road, &opt, &sopt, &err));
    assert_string_equal(err.param, "road");
    ds_stream *st = ds_stream_alloc(sim, &m, &d, 1, &road, &opt, NULL, &err);
    assert_non_null(st);
    ds_step_metrics sm;
    assert_int_equal(ds_stream_step_metrics(st, &m, 0.05, &sm, &err), DS_EINVAL);
    assert_string_equal(err.param, "keep_step");
    ds_stream_stats s;
    assert_int_equal(ds_stream_channel(st, 99, &s, &err), DS_EINVAL);
    assert_true(isnan(ds_stream_band_rms(st, 1, 0)));
    ds_stream_free(st);
    ds_stream_free(NULL);
    ds_sim_free(sim);
}

int main(void)
{
    ds_check_setup();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(streamed_summary_equals_the_stored_channels),
        cmocka_unit_test(observer_sees_the_stored_samples_and_can_stop),
        cmocka_unit_test(step_metrics_from_kept_channels_equal_the_stored_run),
        cmocka_unit_test(step_metrics_streamed_live_equal_the_stored_run),
        cmocka_unit_test(streamed_metrics_equal_the_stored_run),
        cmocka_unit_test(bad_streams_name_their_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
