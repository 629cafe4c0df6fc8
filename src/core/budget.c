/* budget.c: the shared memory budget and the up-front estimates of a run's size (include/dampspec/budget.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/budget.h>

#include <complex.h>
#include <math.h>
#include <unistd.h>

double ds_budget_bytes(double max_bytes)
{
    return max_bytes > 0.0 ? max_bytes : DS_BUDGET_DEFAULT_BYTES;
}

double ds_budget_samples(double duration, double rate)
{
    return floor(duration * rate + 1e-9) + 1.0;
}

double ds_budget_run_bytes(double duration, double rate, size_t n_channels)
{
    return ds_budget_samples(duration, rate) * (double)n_channels * (double)sizeof(double);
}

double ds_budget_spectral_bytes(double n_record)
{
    /* The padded length is the next 7-smooth number, below 8/7 n for every n of interest. */
    double n = n_record * 8.0 / 7.0 + 8.0;
    return n * (double)sizeof(double) + 2.0 * (0.5 * n + 1.0) * (double)sizeof(double complex);
}

ds_status ds_budget_check(double bytes, double max_bytes, const char *param, const char *what, ds_error *err)
{
    double budget = ds_budget_bytes(max_bytes);
    if (bytes <= budget) {
        return DS_OK;
    }
    return ds_error_set(err, DS_ETOOBIG, param, bytes, "%s needs %.3g GB, more than the %.3g GB allowed",
                        what != NULL ? what : "the run", bytes / 1e9, budget / 1e9);
}

double ds_budget_model_run_bytes(ds_model_kind kind, const ds_sim_options *sim, int spectral)
{
    if (sim == NULL) {
        return NAN;
    }
    double bytes = ds_budget_run_bytes(sim->duration, sim->rate, ds_sim_model_channels(kind));
    if (spectral) {
        bytes += ds_budget_spectral_bytes(ds_budget_samples(sim->duration, sim->rate));
    }
    return bytes;
}

ds_status ds_budget_runs(ds_model_kind kind, const ds_sim_options *sim, int spectral, unsigned threads,
                         const char *what, unsigned *fit, ds_error *err)
{
    if (sim == NULL) {
        return ds_error_set(err, DS_EINVAL, "sim", NAN, "ds_budget_runs: no simulation options");
    }
    if (threads == 0) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        threads = cores > 0 ? (unsigned)cores : 1u;
    }
    const double one = ds_budget_model_run_bytes(kind, sim, spectral);
    const double budget = ds_budget_bytes(sim->max_bytes);
    if (!(one <= budget)) { /* NaN (a duration or rate not yet checked) is refused too */
        return ds_error_set(err, DS_ETOOBIG, "duration", sim->duration,
                            "%s: duration %g s at rate %g Hz: one run records %.0f samples of %zu channels%s, "
                            "%.3g GB, more than the %.3g GB allowed; shorten the run, lower the rate or raise "
                            "--max-memory",
                            what != NULL ? what : "the run", sim->duration, sim->rate,
                            ds_budget_samples(sim->duration, sim->rate), ds_sim_model_channels(kind),
                            spectral ? " and its spectral estimate" : "", one / 1e9, budget / 1e9);
    }
    if (fit != NULL) {
        const double n = floor(budget / one);
        *fit = n >= (double)threads ? threads : (n >= 1.0 ? (unsigned)n : 1u);
    }
    return DS_OK;
}
