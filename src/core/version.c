/* version.c: the loaded library's version (version.h) and the optional set-up ds_init.
 * SPDX-License-Identifier: MIT */
#include <dampspec/version.h>

#include <gsl/gsl_errno.h>

const char *ds_version(int *major, int *minor, int *patch)
{
    if (major != NULL) {
        *major = DS_VERSION_MAJOR;
    }
    if (minor != NULL) {
        *minor = DS_VERSION_MINOR;
    }
    if (patch != NULL) {
        *patch = DS_VERSION_PATCH;
    }
    return DS_VERSION_STRING;
}

ds_status ds_init(ds_error *err)
{
    gsl_set_error_handler_off();
    ds_error_clear(err);
    return DS_OK;
}
