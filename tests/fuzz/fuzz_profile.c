/* fuzz_profile.c: libFuzzer harness of the road-profile reader (ds_csv_read_profile), through a file.
 * SPDX-License-Identifier: MIT */
#include <dampspec/csv.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file(data, size);
    if (path == NULL) {
        return 0;
    }
    double *t = NULL, *y = NULL;
    size_t n = 0;
    ds_error err;
    ds_error_clear(&err);
    if (ds_csv_read_profile(path, &t, &y, &n, &err) == DS_OK) {
        free(t);
        free(y);
    }
    return 0;
}
