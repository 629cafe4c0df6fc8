/* budget.c: the shared memory budget and the up-front estimates of a run's size (include/dampspec/budget.h).
 * SPDX-License-Identifier: MIT */
#include <dampspec/budget.h>

#include <complex.h>
#include <math.h>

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
