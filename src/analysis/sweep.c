/* sweep.c: one sine-sweep run judged per frequency sector (sweep.h): simulate, estimate each channel
 * against the road, then band RMS (time, mean and mean-removed, spectral), peaks, damper regions and knee
 * crossings. The pipeline `dampspec sweep` and the report's sectors section share.
 * SPDX-License-Identifier: MIT */
#include <dampspec/sweep.h>

#include <dampspec/metrics.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ds_sweep_options_default(ds_sweep_options *opt)
{
    memset(opt, 0, sizeof *opt);
    ds_spectral_options_default(&opt->spectral);
    ds_bandrms_default_bands(&opt->bands);
}

/* The output channels worth an estimate: coordinates, accelerations, travel, tyre force (not the road,
 * velocities, jerk, damper channels or regions). */
static int is_estimate_channel(const char *name)
{
    static const char *const ends[] = {"_displacement", "_acceleration", "travel", "tyre_force"};
    if (strcmp(name, "roll") == 0 || strcmp(name, "pitch") == 0) {
        return 1;
    }
    size_t n = strlen(name);
    for (size_t k = 0; k < sizeof ends / sizeof ends[0]; k++) {
        size_t m = strlen(ends[k]);
        if (n >= m && strcmp(name + n - m, ends[k]) == 0) {
            return 1;
        }
    }
    return 0;
}

/* Mean and mean-removed RMS of x over the samples of each band (those whose instantaneous sweep frequency
 * lies in [lo, hi), as ds_bandrms_time selects them). An asymmetric damper jacks the car: the band's time
 * RMS about zero then mostly measures that static offset, not the vibration, so the two are reported apart
 * (rms^2 = mean^2 + vibration^2). NaN for a band without samples. */
static void band_mean_vibration(const ds_road *road, double rate, const double x[], size_t n, const ds_bands *bands,
                                double mean[], double vib[])
{
    for (size_t b = 0; b < bands->n; b++) {
        double lo = bands->band[b].lo_hz, hi = bands->band[b].hi_hz, sum = 0.0;
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            double f = ds_road_frequency(road, (double)i / rate);
            if (f >= lo && f < hi) {
                sum += x[i];
                k++;
            }
        }
        double m = k > 0 ? sum / (double)k : NAN, ss = 0.0;
        for (size_t i = 0; i < n && k > 0; i++) {
            double f = ds_road_frequency(road, (double)i / rate);
            if (f >= lo && f < hi) {
                ss += (x[i] - m) * (x[i] - m);
            }
        }
        mean[b] = m;
        vib[b] = k > 0 ? sqrt(ss / (double)k) : NAN;
    }
}

/* Pick the channels of run ch to estimate into r->est (names and units only). */
static ds_status pick_channels(const ds_channels *ch, const ds_sweep_options *opt, ds_sweep_result *r, ds_error *err)
{
    if (opt->channels == NULL) {
        for (size_t k = 0; k < ch->n_ch && r->n_est < DS_MAX_CHANNELS; k++) {
            if (is_estimate_channel(ch->name[k])) {
                r->est[r->n_est].name = ch->name[k];
                r->est[r->n_est].unit = ch->unit[k];
                r->n_est++;
            }
        }
        return DS_OK;
    }
    for (size_t j = 0; j < opt->n_channels && r->n_est < DS_MAX_CHANNELS; j++) {
        size_t k = opt->channels[j] != NULL ? ds_channels_index(ch, opt->channels[j]) : (size_t)-1;
        if (k == (size_t)-1) {
            if (opt->skip_absent) {
                continue;
            }
            return ds_error_set(err, DS_EINVAL, "channels", NAN, "the run records no channel '%s'",
                                opt->channels[j] != NULL ? opt->channels[j] : "(null)");
        }
        r->est[r->n_est].name = ch->name[k];
        r->est[r->n_est].unit = ch->unit[k];
        r->n_est++;
    }
    return DS_OK;
}

/* Estimate and band numbers of every picked channel. */
static ds_status judge_channels(ds_spectral *sp, const ds_model *m, const ds_damper dampers[], const ds_road *road,
                                ds_sweep_result *r, ds_error *err)
{
    const ds_channels *ch = r->run;
    const ds_bands *bands = &r->bands;
    size_t nb = r->n_bins;
    ds_status st = DS_OK;
    for (size_t e = 0; e < r->n_est && st == DS_OK; e++) {
        ds_sweep_channel *c = &r->est[e];
        c->mag = malloc(sizeof(double) * (nb ? nb : 1));
        c->phase_deg = malloc(sizeof(double) * (nb ? nb : 1));
        c->coherence = malloc(sizeof(double) * (nb ? nb : 1));
        if (c->mag == NULL || c->phase_deg == NULL || c->coherence == NULL) {
            return ds_error_set(err, DS_ENOMEM, "sweep", NAN, "out of memory for the estimate of %s", c->name);
        }
        const double *y = ds_channels_get(ch, c->name);
        /* With the impulses the run carries (a road-height jump through the tyre damping). */
        st = ds_spectral_estimate_run(sp, m, dampers, road, ch, c->name, c->mag, c->phase_deg, c->coherence, nb, err);
        if (st == DS_OK) {
            st = ds_bandrms_time(road, ch->rate, y, ch->n, bands, c->time_rms, bands->n, err);
        }
        if (st == DS_OK) {
            band_mean_vibration(road, ch->rate, y, ch->n, bands, c->band_mean, c->mean_removed_rms);
            st = ds_bandrms_spectral(r->f_hz, c->mag, nb, bands, c->spectral_rms, bands->n, err);
        }
        if (st == DS_OK) {
            st = ds_bandrms_peaks(r->f_hz, c->mag, nb, bands, c->peak, bands->n, err);
        }
    }
    return st;
}

/* Regions, knee crossings and the low-speed exit of every mount's damper. */
static ds_status judge_mounts(const ds_model *m, const ds_damper dampers[], const ds_road *road, size_t max_crossings,
                              ds_sweep_result *r, ds_error *err)
{
    const ds_channels *ch = r->run;
    r->n_mounts = m->n_mounts;
    for (size_t j = 0; j < m->n_mounts; j++) {
        ds_sweep_mount *mr = &r->mount[j];
        const char *mount = m->mount[j] != NULL ? m->mount[j] : "";
        char vname[64];
        snprintf(vname, sizeof vname, "%s%sdamper_velocity", mount, mount[0] ? "_" : "");
        const double *v = ds_channels_get(ch, vname);
        mr->name = mount;
        mr->t_leave = NAN;
        if (v == NULL) {
            return ds_error_set(err, DS_EINVAL, "channels", NAN, "the run has no channel %s", vname);
        }
        ds_status st =
            ds_bandrms_regions(road, ch->rate, v, ch->n, &dampers[j], &r->bands, mr->regions, r->bands.n, err);
        if (st == DS_OK) {
            st = ds_bandrms_knee_crossings(road, ch->rate, v, ch->n, &dampers[j], NULL, 0, &mr->n_crossings,
                                           &mr->t_leave, err);
        }
        if (st != DS_OK) {
            return st;
        }
        mr->n_listed = mr->n_crossings < max_crossings ? mr->n_crossings : max_crossings;
        if (mr->n_listed > 0) {
            mr->crossings = malloc(sizeof(ds_knee_crossing) * mr->n_listed);
            if (mr->crossings == NULL) {
                return ds_error_set(err, DS_ENOMEM, "sweep", NAN, "out of memory for the knee crossings");
            }
            st = ds_bandrms_knee_crossings(road, ch->rate, v, ch->n, &dampers[j], mr->crossings, mr->n_listed,
                                           &mr->n_crossings, &mr->t_leave, err);
            if (st != DS_OK) {
                return st;
            }
        }
        mr->f_leave_hz = ds_road_frequency(road, mr->t_leave);
    }
    return DS_OK;
}

/* Largest |x| over the last second over the largest |x| over the record. */
static double ringout_ratio(const ds_channels *ch, const char *name)
{
    const double *x = name != NULL ? ds_channels_get(ch, name) : NULL;
    if (x == NULL) {
        return NAN;
    }
    double peak = 0.0, last = 0.0;
    size_t tail = (size_t)ch->rate;
    for (size_t i = 0; i < ch->n; i++) {
        peak = fmax(peak, fabs(x[i]));
        if (i + tail >= ch->n) {
            last = fmax(last, fabs(x[i]));
        }
    }
    return peak > 0 ? last / peak : 0.0;
}

ds_status ds_sweep_run(const ds_model *m, const ds_damper dampers[], size_t n_dampers, const ds_road *road,
                       const ds_sim_options *sim, const ds_sweep_options *opt, ds_sweep_result **out, ds_error *err)
{
    /* The status must say why even when the caller keeps no error object: the allocating calls below
     * report through err, so give them one. */
    ds_error own;
    if (err == NULL) {
        ds_error_clear(&own);
        err = &own;
    }
    if (out != NULL) {
        *out = NULL;
    }
    if (m == NULL || dampers == NULL || road == NULL || sim == NULL || opt == NULL || out == NULL) {
        return ds_error_set(err, DS_EINVAL, NULL, NAN,
                            "ds_sweep_run: model, dampers, road, options and out are required");
    }
    if (road->kind != DS_ROAD_SWEEP) {
        return ds_error_set(err, DS_EINVAL, "road", NAN, "a sweep analysis needs a sine-sweep road");
    }
    ds_model excited; /* the road's wheel pattern (road.h excitation) for the run and its estimates alike */
    if (road->excitation != 0) {
        excited = *m;
        ds_status est = ds_model_excite_road(&excited, road, err);
        if (est != DS_OK) {
            return est;
        }
        m = &excited;
    }
    if (n_dampers != m->n_mounts) {
        return ds_error_set(err, DS_EBADLEN, "dampers", (double)n_dampers, "%zu dampers for a model with %zu mounts",
                            n_dampers, m->n_mounts);
    }
    ds_status st = ds_bandrms_check(&opt->bands, sim->rate / 2, road->f0_hz, road->f1_hz, err);
    if (st != DS_OK) {
        return st;
    }
    ds_sim_options so_sim = *sim;
    if (so_sim.duration == DS_METRICS_DURATION_AUTO) {
        st = ds_metrics_sweep_record(m, dampers, n_dampers, road, &so_sim.duration, err); /* no default hides a failure */
        if (st != DS_OK) {
            return st;
        }
    }
    sim = &so_sim;
    ds_spectral_options so = opt->spectral;
    if (so.max_bytes == 0.0) {
        so.max_bytes = sim->max_bytes; /* the run's budget covers its estimate too (budget.h) */
    }
    so.rate = sim->rate;
    so.fmin_hz = road->f0_hz;
    so.fmax_hz = road->f1_hz < sim->rate / 2 ? road->f1_hz : sim->rate / 2;
    /* The workspace first, on the record length sim implies: bad spectral options are reported before the
     * run is paid for. */
    size_t n_expected = (size_t)floor(sim->duration * sim->rate + 1e-9) + 1;
    ds_spectral *sp = ds_spectral_alloc(n_expected, &so, err);
    if (sp == NULL) {
        return err->code != DS_OK ? err->code : DS_ENOMEM;
    }
    ds_sweep_result *r = calloc(1, sizeof *r);
    if (r == NULL) {
        ds_spectral_free(sp);
        return ds_error_set(err, DS_ENOMEM, "sweep", NAN, "out of memory for the sweep result");
    }
    r->bands = opt->bands;
    r->spectral = so;
    r->ringout_ratio = NAN;
    st = ds_simulate(m, dampers, n_dampers, road, sim, &r->run, err);
    if (st == DS_OK && r->run->n != n_expected) {
        ds_spectral_free(sp);
        sp = ds_spectral_alloc(r->run->n, &so, err);
        if (sp == NULL) {
            st = err->code != DS_OK ? err->code : DS_ENOMEM;
        }
    }
    if (st == DS_OK) {
        r->n_bins = ds_spectral_bins(sp);
        r->f_hz = malloc(sizeof(double) * (r->n_bins ? r->n_bins : 1));
        if (r->f_hz == NULL) {
            st = ds_error_set(err, DS_ENOMEM, "sweep", NAN, "out of memory for the sweep's frequencies");
        }
    }
    /* Input: the road height under the first wheel. */
    const char *wheel = m->wheel[0] != NULL ? m->wheel[0] : "";
    snprintf(r->input, sizeof r->input, "%s%sroad", wheel, wheel[0] ? "_" : "");
    if (st == DS_OK) {
        st = ds_spectral_frequencies(sp, r->f_hz, r->n_bins, err);
    }
    if (st == DS_OK) {
        st = ds_spectral_set_run_input(sp, m, road, r->run, r->input, err); /* road jumps declared */
    }
    if (st == DS_OK) {
        st = pick_channels(r->run, opt, r, err);
    }
    if (st == DS_OK) {
        st = judge_channels(sp, m, dampers, road, r, err);
    }
    if (st == DS_OK) {
        st = judge_mounts(m, dampers, road, opt->max_crossings, r, err);
    }
    ds_spectral_free(sp);
    if (st != DS_OK) {
        ds_sweep_result_free(r);
        return st;
    }
    r->ringout_ratio = ringout_ratio(r->run, r->n_est > 0 ? r->est[0].name : NULL);
    *out = r;
    return DS_OK;
}

const ds_sweep_channel *ds_sweep_find(const ds_sweep_result *r, const char *name)
{
    for (size_t e = 0; r != NULL && name != NULL && e < r->n_est; e++) {
        if (strcmp(r->est[e].name, name) == 0) {
            return &r->est[e];
        }
    }
    return NULL;
}

void ds_sweep_result_free(ds_sweep_result *r)
{
    if (r == NULL) {
        return;
    }
    for (size_t e = 0; e < r->n_est; e++) {
        free(r->est[e].mag);
        free(r->est[e].phase_deg);
        free(r->est[e].coherence);
    }
    for (size_t j = 0; j < DS_MAX_MOUNTS; j++) {
        free(r->mount[j].crossings);
    }
    ds_channels_free(r->run);
    free(r->f_hz);
    free(r);
}
