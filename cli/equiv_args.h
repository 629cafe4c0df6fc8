/* equiv_args.h: command-line words of equivalent damping shared by damper, modes and frf: a list of
 * velocity levels and an "harmonic:V" / "gaussian:SIGMA" equivalent. Each parser prints its one-line
 * "dampspec: error: ..." itself and returns 2 on bad input.
 * SPDX-License-Identifier: MIT */
#ifndef DAMPSPEC_CLI_EQUIV_ARGS_H
#define DAMPSPEC_CLI_EQUIV_ARGS_H

#include <stddef.h>

#include <dampspec/equiv.h>

#define CLI_MAX_LEVELS 10000 /* most velocities in one --velocity list */

/* Comma-separated velocities > 0 [m/s] (flag names the option in messages) into a malloc'd array.
   0, 2 (bad value: names the flag, the list and the bad item) or 1 (out of memory). */
int cli_parse_levels(const char *flag, const char *text, double **out, size_t *n);

/* "harmonic:V" or "gaussian:SIGMA" (V, SIGMA > 0 m/s): 0 or 2 after the message. */
int cli_parse_equivalent(const char *flag, const char *text, ds_equiv_kind *kind, double *level);

#endif
