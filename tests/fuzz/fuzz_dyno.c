/* fuzz_dyno.c: libFuzzer harness of the dyno-table reader (ds_csv_read_damper_table: header, units,
 * rows, monotonicity), fed through a file as the CLI does.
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
    ds_damper d;
    ds_error err;
    ds_error_clear(&err);
    (void)ds_csv_read_damper_table(path, &d, &err);
    return 0;
}
