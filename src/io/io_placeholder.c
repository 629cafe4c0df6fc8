/* io_placeholder.c: keeps the io layer a non-empty library until its modules land.
 * SPDX-License-Identifier: MIT */
#include <dampspec/status.h>
int ds_io_placeholder_(void);
int ds_io_placeholder_(void) { return DS_OK; }
