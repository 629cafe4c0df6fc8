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
        cmocka_unit_test(bad_streams_name_their_parameter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
