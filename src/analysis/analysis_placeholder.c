/* analysis_placeholder.c: keeps the analysis layer a non-empty library until its modules land.
 * SPDX-License-Identifier: MIT */
#include <dampspec/status.h>
int ds_analysis_placeholder_(void);
int ds_analysis_placeholder_(void) { return DS_OK; }
