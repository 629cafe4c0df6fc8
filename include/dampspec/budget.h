/* budget.h: one memory budget for the work a command is about to do, estimated before any of it
 * starts, so a run too large for the machine is refused at once (DS_ETOOBIG, bad input) instead of
 * running for seconds and then failing an allocation. Every front end shares the same default and the
 * same estimates; the CLI raises the budget with --max-memory BYTES (study files: max-memory).
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_BUDGET_H
#define DAMPSPEC_BUDGET_H

#include <stddef.h>

#include <dampspec/export.h>
#include <dampspec/model.h>
#include <dampspec/sim.h>
#include <dampspec/status.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DS_BUDGET_DEFAULT_BYTES 3.2e9 /* [bytes] budget when none is given (about an eighth of 24 GB) */

/* The budget in force: max_bytes when > 0, else DS_BUDGET_DEFAULT_BYTES. */
DS_API double ds_budget_bytes(double max_bytes);

/* Samples of a run of duration [s] recorded at rate [Hz]: floor(duration rate) + 1 (as ds_sim_run). */
DS_API double ds_budget_samples(double duration, double rate);

/* Bytes of one recorded run: samples x n_channels doubles. */
DS_API double ds_budget_run_bytes(double duration, double rate, size_t n_channels);

/* Bytes of a whole-record spectral estimate of n_record samples (the sweep method): the FFT input
 * (n doubles), its half spectrum (n/2 + 1 complex) and the cached input spectrum per bin (n/2 + 1
 * complex), with n the padded FFT length (at most 8/7 of n_record above it). */
DS_API double ds_budget_spectral_bytes(double n_record);

/* DS_OK when bytes <= ds_budget_bytes(max_bytes); else DS_ETOOBIG naming param (with bytes as its value)
 * and saying "<what> needs X GB, more than the Y GB allowed". bytes NaN or infinite is refused too. */
DS_API ds_status ds_budget_check(double bytes, double max_bytes, const char *param, const char *what,
                                 ds_error *err);

/* Bytes of one run of a model of this kind with these options: its recorded channels
 * (ds_sim_model_channels) and, when spectral is nonzero (a sweep analysed from its whole record), the
 * spectral estimate's buffers. */
DS_API double ds_budget_model_run_bytes(ds_model_kind kind, const ds_sim_options *sim, int spectral);

/* The shared up-front check of a command that holds up to `threads` such runs at once (0 = one per
 * core), against the budget sim->max_bytes (0: the default): DS_OK with *fit (may be NULL) the number of
 * threads whose runs all fit (1 to threads; threads lowered rather than refused), or DS_ETOOBIG naming
 * "duration" when one run alone does not fit: "<what>: duration D s at rate R Hz: one run records N
 * samples of C channels, X GB, more than the Y GB allowed; shorten the run, lower the rate or raise
 * --max-memory". */
DS_API ds_status ds_budget_runs(ds_model_kind kind, const ds_sim_options *sim, int spectral, unsigned threads,
                                const char *what, unsigned *fit, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
